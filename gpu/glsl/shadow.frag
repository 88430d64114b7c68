// The shadow map keeps the window depth as the fragment stage sees it
// (gl_FragCoord.z, the value fragment replay showed bit-identical to the
// oracle's), in an R32F colour target; the depth buffer only orders.
layout(location = 0) out vec4 o_depth;
void main() { o_depth = vec4(gl_FragCoord.z, 0.0f, 0.0f, 1.0f); }
