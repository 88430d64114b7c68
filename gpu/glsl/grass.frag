// GL wrapper of the grass fragment stage. TURF_WRITES_DEPTH is defined when
// the depth offset is on; otherwise gl_FragDepth is never written and the
// driver keeps early depth rejection.
in vec2 v_uv;
in vec3 v_viewLocal;
in vec3 v_lightLocal;
in vec3 v_worldPos;
in vec3 v_curvature;
layout(location = 0) out vec4 o_color;
void main() {
    // precise: the whole computation keeps its stated order (no reassociation).
    precise GrassFragment f =
        shadeGrass(GrassInputs(v_uv, v_viewLocal, v_lightLocal, v_worldPos, v_curvature, gl_FragCoord.z));
    if (!f.keep) discard;
    o_color = f.color;
#ifdef TURF_WRITES_DEPTH
    gl_FragDepth = f.depth;
#endif
}
