// Fragment replay: the oracle's per-fragment inputs in (the capture layout of
// shaders/grass.glsl: one RGBA32F texture four texels wide per pixel, the
// GrassCapture texels side by side), the grass fragment stage's outputs out,
// bit for bit comparable.
uniform sampler2D u_inputs;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_depthKeep;  // (depth, keep, 0, 1)
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    int x = 4 * p.x;
    GrassCapture c = GrassCapture(texelFetch(u_inputs, ivec2(x, p.y), 0), texelFetch(u_inputs, ivec2(x + 1, p.y), 0),
                                  texelFetch(u_inputs, ivec2(x + 2, p.y), 0), texelFetch(u_inputs, ivec2(x + 3, p.y), 0));
    precise GrassFragment f = shadeGrass(unpackGrassInputs(c));
    o_color = f.color;
    o_depthKeep = vec4(f.depth, f.keep ? 1.0f : 0.0f, 0.0f, 1.0f);
}
