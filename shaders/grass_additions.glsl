// turf's additions to the paper's fragment stage (grass.glsl), in the steps
// where grassSteps (grass_steps.glsl) calls them (docs/design.md §1.4, §5):
//   footprint     the BTF pyramid: a level and its footprint from the sample's size
//   directions    nearest-direction interpolation, the study's alternative
//   coefficients  level of detail (fewer luma coefficients far away, the paper's §6)
//   coefficients, colour  parallax: each sampled view looked up where it saw the point
//   sun           the sun's shadow map, the blades' own shade, the sky's part alone
//   output        the clamp at zero of a truncated reconstruction
//   cell          aperiodic tiling: the fragment's inputs in the frame of its cell's turn
// Each is off, and changes no bit of the paper's stage, when the scene turns
// it off (docs/design.md §5, the effect plan).

// Aperiodic tiling (docs/design.md §1.4, tiling): a cell shows the one tile
// turned and shifted (cellHash, btf_common.glsl), so every later step reads
// the tile at the cell's point and directions in the tile's frame. The
// proxy's geometry (its world position, window depth) is the cell's and
// stays. Periodic tiling returns the inputs as they are (the same bits as
// without it).
struct TileCell {
    ivec2 cell;  // the integer part of the tile coordinates
    int turn;    // 0..7 (cellTurn); 0 with periodic tiling
    vec2 shift;  // tile units, multiples of 1/8 (cellShift); 0 with periodic tiling
};

TileCell tileCellOf(vec2 uv, GrassParams p) {
    TileCell c;
    c.cell = ivec2(0, 0);
    c.turn = 0;
    c.shift = vec2(0.0f, 0.0f);
    if (p.tiling != 0) {
        c.cell = cellIndex(uv);
        int hash = cellHash(c.cell.x, c.cell.y);
        c.turn = cellTurn(hash);
        c.shift = cellShift(hash);
    }
    return c;
}

GrassInputs inCellFrame(GrassInputs i, TileCell c, GrassParams p) {
    if (p.tiling == 0) return i;
    GrassInputs t = i;
    t.uv = cellPointInTile(i.uv, c.turn, c.shift);
    t.viewLocal = turnedDirection(i.viewLocal, c.turn);
    t.lightLocal = turnedDirection(i.lightLocal, c.turn);
    t.curvature = turnedCurvature(i.curvature, c.turn);
    return t;
}

// The BTF pyramid (docs/design.md §1.4, filtering): eq. 4 is linear in the
// eigen-textures, so box-filtered levels of the mean and of every
// eigen-texture reconstruct the box-filtered images exactly; the depth and
// sky maps are filtered alike (btf/btf_textures.cpp). The level comes from
// the sample's footprint on the tile, without derivatives so that both back
// ends do the same arithmetic: `across` texels across the view ray (its
// distance x radians per sample), 1 / cos(theta) times that along it; the
// filter's side is their geometric mean. Level k covers 2^k texels; between
// 2^k and 2^(k+1) the two levels blend linearly in the side (no log2: a
// transcendental, which the shared subset avoids).
struct PyramidLod {
    int level;   // the finer level
    float frac;  // the weight of level + 1
};

PyramidLod pyramidLod(vec3 worldPos, vec3 viewLocal, GrassParams p) {
    PyramidLod l;
    l.level = 0;
    l.frac = 0.0f;
    if (p.pyramidLevels <= 1) return l;
    vec3 d = worldPos - p.eye;
    float across = sqrt(dot3(d, d)) * p.pixelAngle * float(p.btfWidth) / p.tileSize;
    float vz = normalize3(viewLocal).z;
    float cosView = pick(vz > 0.01f, vz, 0.01f);  // a select: NaN gives 0.01 on both back ends
    float side = across / sqrt(cosView);
    float lo = 1.0f;
    bool climbs = !(side < 2.0f * lo);  // pyramidLevels > 1: level 1 exists
    while (anyLane(climbs)) {
        l.level = pick(climbs, l.level + 1, l.level);
        lo = pick(climbs, 2.0f * lo, lo);
        climbs = climbs && l.level + 1 < p.pyramidLevels && !(side < 2.0f * lo);
    }
    l.frac = pick(l.level + 1 < p.pyramidLevels && side > lo, min((side - lo) / lo, 1.0f), l.frac);
    return l;
}

// A pick of footprints (shaders/lanes.glsl), field by field.
TexelFootprint pickFootprint(bool c, TexelFootprint a, TexelFootprint b) {
    TexelFootprint f;
    for (uniformInt i = 0; i < 8; ++i) {
        f.texel[i] = pick(c, a.texel[i], b.texel[i]);
        f.w[i] = pick(c, a.w[i], b.w[i]);
    }
    f.count = pick(c, a.count, b.count);
    return f;
}

// Level k's footprint of uv, in atlas coordinates (levelOrigin).
TexelFootprint levelFootprint(vec2 uv, int k, GrassParams p) {
    TexelFootprint f = texelFootprintOf(uv, p.btfWidth >> k, p.btfHeight >> k, p.seamBlending);
    ivec2 o = levelOrigin(k, p.btfWidth, p.btfHeight);
    for (uniformInt i = 0; i < f.count; ++i) f.texel[i] = ivec2(f.texel[i].x + o.x, f.texel[i].y + o.y);
    return f;
}

// The footprint every filtered lookup uses: without a pyramid texelFootprint;
// with one, level `level`'s texels at weight (1 - frac) and level + 1's at
// frac. At level 0 with frac 0 it is texelFootprint's, bit for bit.
TexelFootprint pyramidFootprint(vec2 uv, PyramidLod l, GrassParams p) {
    if (p.pyramidLevels <= 1) return texelFootprint(uv, p);
    TexelFootprint a = levelFootprint(uv, l.level, p);
    bool blends = l.frac > 0.0f;
    if (!anyLane(blends)) return a;
    TexelFootprint b = levelFootprint(uv, l.level + 1, p);
    TexelFootprint f = a;
    for (uniformInt i = 0; i < a.count; ++i) f.w[i] = a.w[i] * (1.0f - l.frac);
    for (uniformInt i = 0; i < b.count; ++i) {
        f.texel[a.count + i] = b.texel[i];
        f.w[a.count + i] = b.w[i] * l.frac;
    }
    f.count = a.count + b.count;
    return pickFootprint(blends, f, a);
}

// Nearest-direction interpolation, the study's alternative to three
// directions: the largest weight takes everything (the first on a tie).
DirectionWeights nearestOnly(DirectionWeights d) {
    bool second = d.w[1] > d.w[0];
    float bestW = pick(second, d.w[1], d.w[0]);
    int best = pick(second, d.ids[1], d.ids[0]);
    best = pick(d.w[2] > bestW, d.ids[2], best);
    DirectionWeights o;
    o.ids = ivec3(best, best, best);
    o.w = vec3(1.0f, 0.0f, 0.0f);
    return o;
}

// Distance-based level of detail (the paper's future work, §6): where one
// pixel covers n x n BTF texels, the finer eigen-textures average away, so
// the luminance sum keeps coefY / n^2 of them (at least 4).
int lodCoefficients(GrassInputs inputs, GrassParams p) {
    if (!(p.lodPixelAngle > 0.0f)) return p.coefY;
    if (p.pyramidLevels > 1) {
        // With the pyramid the count follows its level: the coefficients whose
        // energy at that level is no more than what coefY drops at level 0
        // are left out (scene/frame.cpp levelCoefficients).
        // (A uniform array read at each fragment's own level: picks.)
        int k = pyramidLod(inputs.worldPos, inputs.viewLocal, p).level;
        int n = p.levelCoefY0.x;
        for (uniformInt i = 1; i < 4; ++i) n = pick(k == i, p.levelCoefY0[i], n);
        for (uniformInt i = 0; i < 4; ++i) n = pick(k == 4 + i, p.levelCoefY1[i], n);
        return n;
    }
    vec3 worldPos = inputs.worldPos;
    vec3 d = worldPos - p.eye;
    float texelsPerPixel = sqrt(dot3(d, d)) * p.lodPixelAngle * float(p.btfWidth) / p.tileSize;
    // At most one texel per pixel (or NaN) keeps coefY: q = 1 gives it,
    // and no quotient then overflows an int.
    float q = pick(texelsPerPixel > 1.0f, texelsPerPixel, 1.0f);
    int c = int(ceil(float(p.coefY) / (q * q)));
    return clamp(c, min(4, p.coefY), p.coefY);
}

// Parallax-corrected view interpolation (docs/design.md §1.4): the three
// sampled views saw the blades from directions up to a ring apart, so the
// same (u, v) in their images shows different blades, and blending them
// ghosts the blades. The point the current view ray meets (the depth step's
// filtered distance t along it, clamped to the layer as bladePoint clamps
// it) lies `below` = v.z t under the top at uv - v.xy t; sampled view b saw
// it through the top at that point + vb.xy below / vb.z. Each view is looked
// up there: three footprints instead of one. Where no depth sample was
// reached, or with parallax off, all three are the fragment's own footprint.
// Lights do not move blades in the image, so the light interpolation is
// unchanged. A view at a sampled direction looks itself up at uv exactly.
struct ViewFootprints {
    vec2 uv[3];               // tile coordinates looked up in sampled view b
    TexelFootprint view[3];   // texelFootprint of uv[b]
};

ViewFootprints viewFootprints(GrassDirections d, TexelFootprint f, PyramidLod lod, GrassInputs inputs,
                              GrassDepth z, GrassParams p, sampler2D viewPoints) {
    ViewFootprints o;
    for (uniformInt b = 0; b < 3; ++b) {
        o.uv[b] = inputs.uv;
        o.view[b] = f;
    }
    vec3 v = normalize3(inputs.viewLocal);
    bool moves = z.reached > 0.0f && v.z > 0.0f;
    if (p.parallax == 0 || !anyLane(moves)) return o;
    float h = p.layerHeight / p.tileSize;  // tile units
    float t = min(z.distanceSum / z.reached, 0.999f * h / max(v.z, 0.001f));
    float below = v.z * t;
    vec2 hit = vec2(inputs.uv.x - v.x * t, inputs.uv.y - v.y * t);
    for (uniformInt b = 0; b < 3; ++b) {
        bool moved = moves && d.view.w[b] != 0.0f;
        if (anyLane(moved)) {
            vec3 vb = directionOfPoint(pointAt(viewPoints, d.view.ids[b]));
            float s = below / max(vb.z, 0.01f);
            vec2 uv = vec2(hit.x + vb.x * s, hit.y + vb.y * s);
            o.view[b] = pickFootprint(moved, pyramidFootprint(uv, lod, p), o.view[b]);
            o.uv[b] = pick(moved, uv, o.uv[b]);
        }
    }
    return o;
}

// Steps coefficients and colour with parallax: per sampled view b, the coefficients of its
// three (light, view b) pairs, g_b = sum over a of wl_a wv_b F'(l_a, v_b)
// (eq. 5 split by view), and at each texel of view b's own footprint the
// mean (weighted wv_b) plus U g_b, blended with that footprint's weights.
// The three views' colours sum to the fragment's (eq. 4 is linear: with
// equal footprints this is the nine-pair sum, up to rounding). Three
// footprints: three times the eigen-texture sums of the coefficients step.
struct GrassViewTexels {
    int count[3];   // coefficients used: Y, Cb, Cr
    vec3 view[3];   // (Y, Cb, Cr) contributed by sampled view b
};

GrassViewTexels grassViewTexels(GrassDirections d, ViewFootprints vf, GrassInputs inputs, GrassParams p,
                                sampler2D mean, sampler3D eigenY, sampler3D eigenCb, sampler3D eigenCr,
                                sampler2D weightsY, sampler2D weightsCb, sampler2D weightsCr) {
    GrassViewTexels t;
    ivec3 n = coefficientCounts(inputs, p);
    t.count[0] = n.x;
    t.count[1] = n.y;
    t.count[2] = n.z;
    int groupsY = (t.count[0] + 3) / 4;
    int groupsCb = (t.count[1] + 3) / 4;
    int groupsCr = (t.count[2] + 3) / 4;
    ImagePairs all = imagePairs(d.light, d.view, p.numViews);
    vec4 gY[MAX_GROUPS];
    vec4 gCb[MAX_GROUPS];
    vec4 gCr[MAX_GROUPS];
    for (uniformInt b = 0; b < 3; ++b) {
        t.view[b] = vec3(0.0f, 0.0f, 0.0f);
        float wv = d.view.w[b];
        bool weighs = wv != 0.0f;
        if (anyLane(weighs)) {
            ImagePairs q = all;  // view b's three pairs; the others weigh 0 (skipped, exact)
            for (uniformInt j = 0; j < 9; ++j) {
                if (j % 3 != b) q.w[j] = 0.0f;
            }
            for (uniformInt k = 0; anyLane(k < groupsY); ++k) gY[k] = coefficientGroup(weightsY, k, q, t.count[0]);
            for (uniformInt k = 0; anyLane(k < groupsCb); ++k) gCb[k] = coefficientGroup(weightsCb, k, q, t.count[1]);
            for (uniformInt k = 0; anyLane(k < groupsCr); ++k) gCr[k] = coefficientGroup(weightsCr, k, q, t.count[2]);
            TexelFootprint f = vf.view[b];
            for (uniformInt k = 0; anyLane(k < f.count); ++k) {
                bool used = weighs && k < f.count;
                vec4 m = texelFetch(mean, f.texel[k], 0);
                vec3 sum = t.view[b];
                sum.x = sum.x + f.w[k] * (m.x * wv + eigenSum(eigenY, f.texel[k], gY, groupsY));
                if (p.chroma != 0) {
                    sum.y = sum.y + f.w[k] * (m.y * wv + eigenSum(eigenCb, f.texel[k], gCb, groupsCb));
                    sum.z = sum.z + f.w[k] * (m.z * wv + eigenSum(eigenCr, f.texel[k], gCr, groupsCr));
                }
                t.view[b] = pick(used, sum, t.view[b]);
            }
        }
    }
    return t;
}

vec3 blendViews(GrassViewTexels t) {
    return (t.view[0] + t.view[1]) + t.view[2];
}

// Grass shadows on what stands in it (docs/design.md §5): the fraction of
// the sun that reaches a point `height` metres above the soil through the
// blades above it. The sun's path from the point up to the proxy top is the
// view ray of the direction `lightLocal` run backwards: it enters the top at
// `s` metres from the point, and the depth maps, looked up for that
// direction as a view at the entry texel, say where a ray from there meets
// its first blade. The sun arrives where that is no nearer than the point
// less one texel (or never: the sentinel): the depth rays are a texel apart,
// so the blade a point lies on shows up to a texel before it (without the
// slack a shadow-free BTF's run-time self-shadowing shadowed every blade's
// sunny side: flat_top mean 0.082 against the truth's 0.120; with a half,
// one and two texels RMSE 0.0303, 0.0301, 0.0300, walking_height 0.0321,
// 0.0324, 0.0324). Filtered with the light's view weights and the entry's
// texel weights like the grass's own depth; 1 above the layer or with no sun.
float sunPathClear(vec3 l, DirectionWeights lw, vec2 uv, float height, float layerHeight, float tileSize,
                   int btfWidth, int btfHeight, sampler3D depthMaps) {
    float s = (layerHeight - max(height, 0.0f)) / l.z;
    float sTiles = s / tileSize;
    vec2 entry = vec2(uv.x + l.x * sTiles, uv.y + l.y * sTiles);
    TexelFootprint f = texelFootprintOf(entry, btfWidth, btfHeight, 1);
    float passed = 0.0f;
    for (uniformInt b = 0; b < 3; ++b) {
        for (uniformInt t = 0; t < 4; ++t) {
            float d = texelFetch(depthMaps, ivec3(f.texel[t].x, f.texel[t].y, lw.ids[b]), 0).x;
            passed = pick(d < 0.0f || !(d < sTiles - 1.0f / float(btfWidth)), passed + lw.w[b] * f.w[t], passed);
        }
    }
    return min(passed, 1.0f);
}

float bladeTransmittance(vec3 lightLocal, vec2 uv, float height, float layerHeight, float tileSize,
                         int btfWidth, int btfHeight, isampler2D viewTopology, sampler2D viewPoints,
                         sampler3D depthMaps) {
    if (!(height < layerHeight)) return 1.0f;
    vec3 l = normalize3(lightLocal);
    if (!(l.z > 0.0f)) return 1.0f;
    DirectionWeights lw = directionWeights(l, viewTopology, viewPoints);
    return sunPathClear(l, lw, uv, height, layerHeight, tileSize, btfWidth, btfHeight, depthMaps);
}

// Step sun (docs/design.md §5, shadows): how much direct sun reaches the
// blade point — the local horizon (sunAboveHorizon), then the shadow map —
// and, where not all of it does, the sky's part alone from the sky maps,
// filtered with the same view and texel weights as the colour. The colour
// keeps the sky and `direct` of the rest: sky + direct (btf - sky).
struct GrassSun {
    float horizon;     // sunAboveHorizon of the local light direction
    float visibility;  // the shadow map's verdict (1 with shadows off or no sun)
    float selfShadow;  // run-time self-shadowing of a shadow-free BTF (1 when off)
    float direct;      // horizon x visibility x selfShadow
    vec3 sky;          // (Y, Cb, Cr) with the sun hidden; zero where direct = 1 (not fetched)
};

// The paper's §5, self-shadowing at run time for a BTF baked without it:
// each depth sample the colour blends (three sampled views, four texels) is
// the first hit of a ray the bake traced, from that texel's centre along
// that view; the hit sees the sun unless a blade lies between it and the
// sun, which sunPathClear tells from the depth maps seen along the light.
// The samples' verdicts are blended with their weights (a sample that hit
// nothing sees the sun). Testing one point at the samples' mean distance
// instead was measured worse: it floats between blade tips and soil.
float runtimeSelfShadow(DirectionWeights vw, TexelFootprint f, GrassInputs inputs, GrassParams p,
                        isampler2D viewTopology, sampler2D viewPoints, sampler3D depthMaps) {
    vec3 l = normalize3(inputs.lightLocal);
    bool sunUp = l.z > 0.0f;
    if (!anyLane(sunUp)) return 1.0f;
    DirectionWeights lw = directionWeights(l, viewTopology, viewPoints);
    float lit = 0.0f;
    for (uniformInt b = 0; b < 3; ++b) {
        bool weighs = vw.w[b] != 0.0f;
        if (anyLane(weighs)) {
            vec3 v = directionOfPoint(pointAt(viewPoints, vw.ids[b]));
            for (uniformInt t = 0; anyLane(t < f.count); ++t) {
                bool used = weighs && t < f.count;
                float w = vw.w[b] * f.w[t];
                float d = texelFetch(depthMaps, ivec3(f.texel[t].x, f.texel[t].y, vw.ids[b]), 0).x;
                float clear = 1.0f;
                bool hits = used && d >= 0.0f && w != 0.0f;
                if (anyLane(hits)) {
                    vec2 centre = vec2((float(f.texel[t].x) + 0.5f) / float(p.btfWidth),
                                       (float(f.texel[t].y) + 0.5f) / float(p.btfHeight));
                    vec2 hit = vec2(centre.x - v.x * d, centre.y - v.y * d);
                    float height = p.layerHeight - v.z * d * p.tileSize;
                    clear = pick(hits, sunPathClear(l, lw, hit, height, p.layerHeight, p.tileSize, p.btfWidth,
                                                    p.btfHeight, depthMaps), clear);
                }
                lit = pick(used, lit + w * clear, lit);
            }
        }
    }
    return pick(sunUp, min(lit, 1.0f), 1.0f);
}

GrassSun grassSun(GrassDirections d, TexelFootprint f, ViewFootprints vf, GrassInputs inputs, GrassDepth z,
                  GrassParams p, isampler2D viewTopology, sampler2D viewPoints, sampler3D depthMaps,
                  sampler3D skyMaps, sampler2D shadowMap) {
    GrassSun s;
    float lightZ = normalize3(inputs.lightLocal).z;
    s.horizon = sunAboveHorizon(lightZ, p.lowestLightZ);
    s.visibility = 1.0f;
    bool sunUp = s.horizon > 0.0f;
    if (p.shadows != 0 && anyLane(sunUp))
        s.visibility = pick(sunUp, sunVisibility(z.point, lightZ, p.sunDirection, p.sunViewProj, p.shadowMapSize,
                                                 p.shadowTexelMeters, shadowMap), 1.0f);
    s.selfShadow = 1.0f;
    bool sunReaches = sunUp && s.visibility > 0.0f;
    if (p.selfShadows != 0 && anyLane(sunReaches))
        s.selfShadow = pick(sunReaches, runtimeSelfShadow(d.view, f, inputs, p, viewTopology, viewPoints, depthMaps),
                            1.0f);
    s.direct = (s.horizon * s.visibility) * s.selfShadow;
    s.sky = vec3(0.0f, 0.0f, 0.0f);
    bool shaded = s.direct < 1.0f;
    if (anyLane(shaded)) {
        for (uniformInt b = 0; b < 3; ++b) {
            TexelFootprint fb = vf.view[b];  // the colour's footprint of view b (parallax)
            for (uniformInt t = 0; anyLane(t < fb.count); ++t) {
                float w = d.view.w[b] * fb.w[t];
                bool adds = shaded && t < fb.count && w != 0.0f;
                if (anyLane(adds)) {
                    vec4 q = texelFetch(skyMaps, ivec3(fb.texel[t].x, fb.texel[t].y, d.view.ids[b]), 0);
                    s.sky = pick(adds, s.sky + vec3(q.x, q.y, q.z) * w, s.sky);
                }
            }
        }
    }
    return s;
}

// The colour with the sun step's sun: unchanged (every bit) where all of it arrives.
vec3 sunlit(vec3 ycbcr, GrassSun s, GrassParams p) {
    if (!anyLane(s.direct < 1.0f)) return ycbcr;
    vec3 sky = p.chroma != 0 ? s.sky : vec3(s.sky.x, 0.0f, 0.0f);
    return pick(s.direct < 1.0f, sky + (ycbcr - sky) * s.direct, ycbcr);
}

// Radiance is never negative, but a truncated PCA reconstruction can
// undershoot (eq. 4 sums signed eigen-textures): 7.9 % of a meadow's pixels
// had a channel below zero, down to -0.093. The policy: clamp at zero here,
// in the one shader, so both back ends and every output agree. Against the
// ground truth this is never worse per channel (the truth is >= 0) and
// measured better: RMSE crest 0.0709 -> 0.0702, occluders 0.0930 -> 0.0924,
// flat_top 0.03718 -> 0.03713 (docs/stability.md). A select, not max():
// -0 and NaN give +0 on both back ends alike.
float nonNegative(float x) { return pick(x > 0.0f, x, 0.0f); }

// Fractional coverage's composite (docs/design.md §1.4): pass 2's partial
// fragment, alpha its reached share, over pass 1's picture behind it, in
// this order on both back ends; where pass 2 drew nothing (alpha 0), pass
// 1's pixel unchanged. The alpha is the pixel's coverage: behind is opaque
// geometry (alpha 1) or the background (alpha 0, which covers nothing).
vec4 coverageOver(vec4 partial, vec4 behind) {
    vec3 over = vec3(partial.x, partial.y, partial.z) * partial.w +
                vec3(behind.x, behind.y, behind.z) * (1.0f - partial.w);
    float alpha = pick(behind.w > 0.0f, 1.0f, partial.w);
    return pick(partial.w > 0.0f, vec4(over.x, over.y, over.z, alpha), behind);
}
