// The whole pipeline's grass, with its own inputs kept: grass.frag's colour
// and depth at location 0, and at locations 1-4 the fragment's inputs as GL
// interpolated them, in the capture layout (packGrassInputs), its spare
// float t3.z set to 1 to mark grass. What parity's per-pixel verdict judges
// the stage on (docs/parity.md, "The whole pipeline, pixel by pixel").
in vec2 v_uv;
in vec3 v_viewLocal;
in vec3 v_lightLocal;
in vec3 v_worldPos;
in vec3 v_curvature;
layout(location = 0) out vec4 o_color;
layout(location = 1) out vec4 o_t0;
layout(location = 2) out vec4 o_t1;
layout(location = 3) out vec4 o_t2;
layout(location = 4) out vec4 o_t3;
void main() {
    precise GrassInputs inputs = GrassInputs(v_uv, v_viewLocal, v_lightLocal, v_worldPos, v_curvature, gl_FragCoord.z);
    precise GrassFragment f = shadeGrass(inputs);
    if (!f.keep) discard;
    o_color = f.color;
    precise GrassCapture c = packGrassInputs(inputs);
    o_t0 = c.t0;
    o_t1 = c.t1;
    o_t2 = c.t2;
    o_t3 = vec4(c.t3.x, c.t3.y, 1.0f, c.t3.w);
#ifdef TURF_WRITES_DEPTH
    gl_FragDepth = f.depth;
#endif
}
