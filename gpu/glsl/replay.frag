// Fragment replay: the oracle's per-fragment inputs in, the grass fragment
// stage's outputs out, bit for bit comparable.
uniform sampler2D u_in0;  // uv.x uv.y view.x view.y
uniform sampler2D u_in1;  // view.z light.x light.y light.z
uniform sampler2D u_in2;  // world.x world.y world.z fragCoord.z
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_depthKeep;  // (depth, keep, 0, 1)
void main() {
    ivec2 p = ivec2(int(gl_FragCoord.x), int(gl_FragCoord.y));
    vec4 a = texelFetch(u_in0, p, 0);
    vec4 b = texelFetch(u_in1, p, 0);
    vec4 c = texelFetch(u_in2, p, 0);
    precise GrassFragment f = shadeGrass(vec2(a.x, a.y), vec3(a.z, a.w, b.x), vec3(b.y, b.z, b.w),
                                 vec3(c.x, c.y, c.z), c.w);
    o_color = f.color;
    o_depthKeep = vec4(f.depth, f.keep ? 1.0f : 0.0f, 0.0f, 1.0f);
}
