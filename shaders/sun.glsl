// How much direct sunlight reaches a point (docs/design.md §5, shadows):
// the local horizon, and the sun's shadow map of the casters (occluders, and
// the soil where hills can shadow each other). Shared by the grass and the
// occluders; needs btf_common.glsl.
//
// The shadow map: an orthographic view along the sun (sunViewProj, w = 1),
// size x size texels of window depth of the nearest caster, cleared to 1
// (no caster). Its texels are texelMeters wide in the world. It is drawn
// by both back ends with the main pass's rasterization rules
// (shadowCasterVertex, then the depth alone).

vec4 shadowCasterVertex(vec3 position, mat4 sunViewProj) { return transformPoint(sunViewProj, position); }

// Light from below the local horizon (lightZ <= 0: the local light
// direction's z, normalised) is no direct sun. Between the light set's lowest
// sampled elevation (lowestLightZ) and the horizon the BTF has no image, so
// the direct part fades linearly in z to zero instead of taking the last
// ring's image at full strength; at and above lowestLightZ it is 1 exactly.
float sunAboveHorizon(float lightZ, float lowestLightZ) {
    return pick(!(lightZ > 0.0f), 0.0f, pick(!(lightZ < lowestLightZ), 1.0f, lightZ / lowestLightZ));
}

// The bias rule, written once: the receiver moves toward the sun by one
// texel plus the depth a surface at angle theta to the sun gains across the
// filter's reach of two texels, texelMeters (1 + 2 tan theta), with tan theta
// at most 4 (past it the surface is nearly unlit anyway).
float shadowBias(float cosTheta, float texelMeters) {
    float c = clamp(cosTheta, 0.2425356f, 1.0f);
    float tanTheta = sqrt(1.0f - c * c) / c;
    return texelMeters * (1.0f + 2.0f * tanTheta);
}

// The fraction of the sun that reaches `point` past the casters: a fixed
// percentage-closer filter, the 3 x 3 bilinear taps around the point, which
// is the 4 x 4 texels with separable weights (1 - f, 1, 1, f) / 3. A texel
// outside the map holds no caster. Exactly 1 when every texel is passed,
// exactly 0 when none is.
float sunVisibility(vec3 point, float cosTheta, vec3 sunDirection, mat4 sunViewProj, int size,
                    float texelMeters, sampler2D shadowMap) {
    vec3 q = point + sunDirection * shadowBias(cosTheta, texelMeters);
    vec4 c = transformPoint(sunViewProj, q);
    float z = (c.z / c.w) * 0.5f + 0.5f;
    float sx = ((c.x / c.w) * 0.5f + 0.5f) * float(size) - 0.5f;
    float sy = ((c.y / c.w) * 0.5f + 0.5f) * float(size) - 0.5f;
    float x0f = floor(sx);
    float y0f = floor(sy);
    float fx = sx - x0f;
    float fy = sy - y0f;
    vec4 wx = vec4(1.0f - fx, 1.0f, 1.0f, fx);
    vec4 wy = vec4(1.0f - fy, 1.0f, 1.0f, fy);
    // A point more than two texels off the map has every tap off it (no
    // caster): its corner is moved to -3, which keeps that, so that no
    // far or non-finite coordinate converts to int out of range.
    int x0 = int(pick(x0f >= -3.0f && x0f <= float(size + 1), x0f, -3.0f)) - 1;
    int y0 = int(pick(y0f >= -3.0f && y0f <= float(size + 1), y0f, -3.0f)) - 1;
    float lit = 0.0f;
    int passed = 0;
    for (uniformInt j = 0; j < 4; ++j) {
        for (uniformInt i = 0; i < 4; ++i) {
            int x = x0 + i;
            int y = y0 + j;
            float d = 1.0f;
            bool onMap = x >= 0 && y >= 0 && x < size && y < size;
            if (anyLane(onMap)) d = pick(onMap, texelFetch(shadowMap, ivec2(x, y), 0).x, d);
            bool passes = z <= d;
            lit = pick(passes, lit + wx[i] * wy[j], lit);
            passed = pick(passes, passed + 1, passed);
        }
    }
    return pick(passed == 16, 1.0f, pick(passed == 0, 0.0f, min(lit / 9.0f, 1.0f)));
}
