// Fragment replay: the oracle's per-fragment inputs in (the capture layout of
// shaders/grass.glsl, one RGBA32F texture per GrassCapture texel), the grass
// fragment stage's outputs out, bit for bit comparable.
uniform sampler2D u_in0;
uniform sampler2D u_in1;
uniform sampler2D u_in2;
uniform sampler2D u_in3;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_depthKeep;  // (depth, keep, 0, 1)
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    GrassCapture c = GrassCapture(texelFetch(u_in0, p, 0), texelFetch(u_in1, p, 0), texelFetch(u_in2, p, 0),
                                  texelFetch(u_in3, p, 0));
    precise GrassFragment f = shadeGrass(unpackGrassInputs(c));
    o_color = f.color;
    o_depthKeep = vec4(f.depth, f.keep ? 1.0f : 0.0f, 0.0f, 1.0f);
}
