// The grass stage's plumbing (docs/design.md §1.4): the vertex stage, which
// turns the view and light into the vertex's tangent frame (paper §3.3), the
// fragment stage's inputs from its varyings, and the capture layout that
// fragment replay, `turf trace` and `turf explain` keep per pixel. The
// fragment stage itself is grass.glsl. Needs interface.glsl and
// btf_common.glsl first (the order: grass_stage.glsl).

// Up to 256 coefficients per channel. A preprocessor constant, as every
// array size in the subset: the wide oracle's `int` is a lane type, which no
// array can be sized by (raster/wide_shaders.h).
#define MAX_GROUPS 64

struct GrassVarying {
    vec4 position;      // clip space
    vec2 uv;            // tile coordinates
    vec3 viewLocal;     // toward the eye, in the local frame (T, B, N)
    vec3 lightLocal;    // toward the sun, in the local frame
    vec3 worldPos;
    vec3 curvature;     // the soil's normal curvature tensor in (T, B): kTT, kTB, kBB
};

// Vertex stage: the view and light directions go into the vertex's tangent
// frame here and are interpolated (paper §3.3: "performed per vertex").
GrassVarying grassVertex(vec3 position, vec3 normal, vec3 tangent, vec2 uv, vec3 curvature,
                         GrassParams p) {
    vec3 n = normalize3(normal);
    vec3 t = normalize3(tangent);
    vec3 b = cross3(n, t);
    vec3 v = normalize3(p.eye - position);
    vec3 l = p.sunDirection;
    GrassVarying o;
    o.position = transformPoint(p.viewProj, position);
    o.uv = uv;
    o.viewLocal = vec3(dot3(v, t), dot3(v, b), dot3(v, n));
    o.lightLocal = vec3(dot3(l, t), dot3(l, b), dot3(l, n));
    o.worldPos = position;
    o.curvature = curvature;
    return o;
}

// The fragment stage's inputs from the vertex stage's varyings (interpolated)
// and gl_FragCoord.z.
GrassInputs grassInputs(GrassVarying v, float fragCoordZ) {
    GrassInputs i;
    i.uv = v.uv;
    i.viewLocal = v.viewLocal;
    i.lightLocal = v.lightLocal;
    i.worldPos = v.worldPos;
    i.curvature = v.curvature;
    i.fragCoordZ = fragCoordZ;
    return i;
}

// The capture layout, the one pack and the one unpack. The varyings come
// first in the order the CPU vertex stage interpolates them and
// gl_FragCoord.z last (the rasterizer appends it); a test holds that.
GrassCapture packGrassInputs(GrassInputs i) {
    GrassCapture c;
    c.t0 = vec4(i.uv.x, i.uv.y, i.viewLocal.x, i.viewLocal.y);
    c.t1 = vec4(i.viewLocal.z, i.lightLocal.x, i.lightLocal.y, i.lightLocal.z);
    c.t2 = vec4(i.worldPos.x, i.worldPos.y, i.worldPos.z, i.curvature.x);
    c.t3 = vec4(i.curvature.y, i.curvature.z, 0.0f, i.fragCoordZ);
    return c;
}

GrassInputs unpackGrassInputs(GrassCapture c) {
    GrassInputs i;
    i.uv = vec2(c.t0.x, c.t0.y);
    i.viewLocal = vec3(c.t0.z, c.t0.w, c.t1.x);
    i.lightLocal = vec3(c.t1.y, c.t1.z, c.t1.w);
    i.worldPos = vec3(c.t2.x, c.t2.y, c.t2.z);
    i.curvature = vec3(c.t2.w, c.t3.x, c.t3.y);
    i.fragCoordZ = c.t3.w;
    return i;
}
