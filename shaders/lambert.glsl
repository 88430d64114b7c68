// Opaque surfaces that are not grass: the occluders (rocks, a ball; the soil
// is part of the grass BTF). Lambert under the same sun, plus a sky term
// weighted by how much of the sky the normal sees; the sun's part is what
// the shadow map lets through (sun.glsl) and, where the surface stands in the
// blade layer, what the grass lets through (bladeTransmittance, grass_additions.glsl).
// Needs interface.glsl, btf_common.glsl and the grass stage (grass_stage.glsl).

struct LambertVarying {
    vec4 position;
    vec3 normal;
    vec3 worldPos;
    vec3 soilLight;   // toward the sun in the frame of the soil below (T, B, N)
    vec2 soilUv;      // tile coordinates of the soil below
    float soilHeight; // metres above it
};

// The soil below the vertex (scene/geometry.cpp SoilLocator) gives the
// frame in which the grass around it sees the sun, as the grass vertex
// stage computes it.
LambertVarying lambertVertex(vec3 position, vec3 normal, vec3 soilNormal, vec3 soilTangent, vec2 soilUv,
                             float soilHeight, LambertParams p) {
    LambertVarying o;
    o.position = transformPoint(p.viewProj, position);
    o.normal = normal;
    o.worldPos = position;
    vec3 n = normalize3(soilNormal);
    vec3 t = normalize3(soilTangent);
    vec3 b = cross3(n, t);
    vec3 l = p.sunDirection;
    o.soilLight = vec3(dot3(l, t), dot3(l, b), dot3(l, n));
    o.soilUv = soilUv;
    o.soilHeight = soilHeight;
    return o;
}

vec4 lambertFragment(LambertVarying v, LambertParams p, sampler2D shadowMap, isampler2D viewTopology,
                     sampler2D viewPoints, sampler3D depthMaps) {
    vec3 n = normalize3(v.normal);
    float c = max(dot3(n, p.sunDirection), 0.0f);
    if (p.shadows != 0 && c > 0.0f)
        c = c * sunVisibility(v.worldPos, c, p.sunDirection, p.sunViewProj, p.shadowMapSize,
                              p.shadowTexelMeters, shadowMap);
    if (p.grassShadows != 0 && c > 0.0f) {
        // In the frame of the tile the soil's cell shows (aperiodic tiling, grass_additions.glsl).
        vec2 uv = v.soilUv;
        vec3 light = v.soilLight;
        if (p.tiling != 0) {
            ivec2 cell = cellIndex(uv);
            int hash = cellHash(cell.x, cell.y);
            uv = cellPointInTile(uv, cellTurn(hash), cellShift(hash));
            light = turnedDirection(light, cellTurn(hash));
        }
        c = c * bladeTransmittance(light, uv, v.soilHeight, p.layerHeight, p.tileSize, p.btfWidth, p.btfHeight,
                                   viewTopology, viewPoints, depthMaps);
    }
    float skyView = 0.5f + 0.5f * n.z;
    vec3 rgb = p.albedo * (p.sunRadiance * (c * 0.31830988f) + p.skyRadiance * skyView);
    return vec4(rgb.x, rgb.y, rgb.z, 1.0f);
}
