// Opaque surfaces that are not grass: the occluders (rocks, a ball; the soil
// is part of the grass BTF). Lambert under the same sun, plus a sky term
// weighted by how much of the sky the normal sees; the sun's part is what
// the shadow map lets through (sun.glsl). Needs interface.glsl,
// btf_common.glsl and sun.glsl.

struct LambertVarying {
    vec4 position;
    vec3 normal;
    vec3 worldPos;
};

LambertVarying lambertVertex(vec3 position, vec3 normal, LambertParams p) {
    LambertVarying o;
    o.position = transformPoint(p.viewProj, position);
    o.normal = normal;
    o.worldPos = position;
    return o;
}

vec4 lambertFragment(vec3 normal, vec3 worldPos, LambertParams p, sampler2D shadowMap) {
    vec3 n = normalize3(normal);
    float c = max(dot3(n, p.sunDirection), 0.0f);
    if (p.shadows != 0 && c > 0.0f)
        c = c * sunVisibility(worldPos, c, p.sunDirection, p.sunViewProj, p.shadowMapSize,
                              p.shadowTexelMeters, shadowMap);
    float skyView = 0.5f + 0.5f * n.z;
    vec3 rgb = p.albedo * (p.sunRadiance * (c * 0.31830988f) + p.skyRadiance * skyView);
    return vec4(rgb.x, rgb.y, rgb.z, 1.0f);
}
