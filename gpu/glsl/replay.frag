// Fragment replay: the oracle's per-fragment inputs in (the capture layout of
// shaders/grass_inputs.glsl: one RGBA32F array texture, layer k the GrassCapture's
// texel k), the grass fragment stage's outputs out, bit for bit comparable.
uniform sampler2DArray u_inputs;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_depthKeep;  // (depth, keep, 0, 1)
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    GrassCapture c = GrassCapture(texelFetch(u_inputs, ivec3(p.x, p.y, 0), 0), texelFetch(u_inputs, ivec3(p.x, p.y, 1), 0),
                                  texelFetch(u_inputs, ivec3(p.x, p.y, 2), 0), texelFetch(u_inputs, ivec3(p.x, p.y, 3), 0));
    precise GrassFragment f = shadeGrass(unpackGrassInputs(c));
    o_color = f.color;
    o_depthKeep = vec4(f.depth, f.keep ? 1.0f : 0.0f, 0.0f, 1.0f);
}
