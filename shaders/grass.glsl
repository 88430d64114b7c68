// The grass: vertex and fragment stages of the BTF proxy surface (paper §3.3,
// docs/design.md §1.4), one source for both back ends; needs interface.glsl,
// btf_common.glsl and sun.glsl first.
//
// The paper's fragment stage. A BTF image of light l and view v is, per
// channel Y, Cb, Cr and texel t (eq. 4), the mean plus c eigen-textures:
//     F(t; l, v) = mean(t) + sum_k U_k(t) F'_k(l, v)
// and the fragment's own directions get coefficients interpolated from the
// three sampled lights a and views b around them (eq. 5):
//     g_k = sum_a sum_b wl_a wv_b F'_k(l_a, v_b),   colour(t) = mean(t) + sum_k U_k(t) g_k
// The steps, by name, in the order grassSteps runs them (grassFragment at
// the end of the file; `turf trace`, `turf explain` and the parity reports
// use the same names and call the same functions):
//   directions    the three sampled views and lights and their weights (§3.3)
//   footprint     the texels around uv and their bilinear weights, wrapped (§3.3)
//   depth         silhouette and depth offset from the view's depth maps (§3.3)
//   coefficients  g_k (eq. 5) and the eigen-texture sums per texel (eq. 4)
//   colour        the texels blended with the footprint's weights
//   sun           how much direct sun arrives (turf's: shadows, docs/design.md §5)
//   output        YCbCr -> linear RGB under the sun, with the depth step's verdict
// turf's additions beside the paper: the pyramid (footprint), parallax
// (coefficients and colour per view), level of detail, shadows (sun).
//
// Reading the lanes (lanes.glsl): pick(c, a, b) is c ? a : b, and anyLane(c)
// is c; the oracle also runs the stage over groups of fragments, where they
// select per fragment and ask whether any fragment of the group needs c.
//
// Textures (packed by btf/btf_textures.cpp, the one packer):
//   mean            sampler2D  W x H, RGBA32F: (Y, Cb, Cr, 0) per texel
//   eigenY/Cb/Cr    sampler3D  W x H x groups, RGBA32F: eigen-textures 4k..4k+3
//   weightsY/Cb/Cr  sampler2D  groups x images, RGBA32F: F' of image m
//   depthMaps       sampler3D  W x H x views, R32F: distance to the first hit
//                   (blade or soil), or -1: nothing within the travel limit
//   skyMaps         sampler3D  W x H x views, RGBA32F: (Y, Cb, Cr, 0) with the
//                   sun hidden, the sky's part alone
//   shadowMap       sampler2D  the sun's shadow map (sun.glsl)

// Up to 256 coefficients per channel. A preprocessor constant, as every
// array size in the subset: the wide oracle's `int` is a lane type, which no
// array can be sized by (raster/wide_shaders.h).
#define MAX_GROUPS 64
const float PI = 3.14159265f;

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

// The nine (light, view) pairs of eq. 5 for one fragment, light a outer,
// view b inner: the weight wl_a wv_b and the index of image (l_a, v_b).
struct ImagePairs {
    float w[9];
    int image[9];
};

ImagePairs imagePairs(DirectionWeights lw, DirectionWeights vw, int numViews) {
    ImagePairs q;
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            q.w[3 * a + b] = lw.w[a] * vw.w[b];
            q.image[3 * a + b] = lw.ids[a] * numViews + vw.ids[b];
        }
    }
    return q;
}

// Eq. 5 with the three-direction interpolation folded in: the coefficient
// group k (coefficients 4k..4k+3) of the interpolated image,
//   g = sum over the nine pairs j of  w_j F'(image_j),
// summed in pair order. Coefficients at or beyond `count` are zero. A zero
// weight adds exactly nothing (the weights are finite), so skipping it
// changes no bit and saves the fetch.
vec4 coefficientGroup(sampler2D weights, int k, ImagePairs q, int count) {
    vec4 acc = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int j = 0; j < 9; ++j) {
        bool weighs = q.w[j] != 0.0f;
        if (anyLane(weighs)) acc = pick(weighs, acc + texelFetch(weights, ivec2(k, q.image[j]), 0) * q.w[j], acc);
    }
    int c = 4 * k;
    vec4 mask = vec4(pick(c < count, 1.0f, 0.0f), pick(c + 1 < count, 1.0f, 0.0f),
                     pick(c + 2 < count, 1.0f, 0.0f), pick(c + 3 < count, 1.0f, 0.0f));
    return acc * mask;
}

// The weighted eigen-texture sum at one texel: four running partial sums
// (one per vec4 lane, k = 0 .. groups-1 in order) reduced as (x+y)+(z+w).
float eigenSum(sampler3D eigen, ivec2 texel, vec4 g[MAX_GROUPS], int groups) {
    vec4 acc = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    for (int k = 0; anyLane(k < groups); ++k) {
        acc = pick(k < groups, acc + texelFetch(eigen, ivec3(texel.x, texel.y, k), 0) * g[k], acc);
    }
    return (acc.x + acc.y) + (acc.z + acc.w);
}

// The texel footprint (wrapTexel, TexelFootprint, texelFootprintOf) is in
// btf_common.glsl: the tile truth (truth/tile_truth.cpp) reads the same texels.
TexelFootprint texelFootprint(vec2 uv, GrassParams p) {
    return texelFootprintOf(uv, p.btfWidth, p.btfHeight, p.seamBlending);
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
    for (int i = 0; i < 8; ++i) {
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
    for (int i = 0; i < f.count; ++i) f.texel[i] = ivec2(f.texel[i].x + o.x, f.texel[i].y + o.y);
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
    for (int i = 0; i < a.count; ++i) f.w[i] = a.w[i] * (1.0f - l.frac);
    for (int i = 0; i < b.count; ++i) {
        f.texel[a.count + i] = b.texel[i];
        f.w[a.count + i] = b.w[i] * l.frac;
    }
    f.count = a.count + b.count;
    return pickFootprint(blends, f, a);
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
    for (int b = 0; b < 3; ++b) {
        for (int t = 0; t < 4; ++t) {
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

// The sampled direction of a direction set's point (the inverse of
// paraboloidPoint).
vec3 directionOfPoint(vec2 q) {
    float r2 = q.x * q.x + q.y * q.y;
    float k = 1.0f / (1.0f + r2);
    return vec3(2.0f * q.x * k, 2.0f * q.y * k, (1.0f - r2) * k);
}

// Where the view ray leaves the blade layer (docs/design.md §1.4). The
// layer is the shell between the soil, radius R = 1 / k, and the proxy,
// radius R + h, where k is the soil's normal curvature along the view (k > 0
// convex). A ray entering the top at angle theta from the normal passes the
// centre at (R + h) sin(theta): when that is at least R it misses the soil
// and leaves the layer again after the chord 2 (R + h) cos(theta). Flat or
// concave ground (k <= 0) never lets it out, nor does a ray that meets the
// soil. With g = (R + h) / R = 1 + h k, the test is sin^2(theta) g^2 >= 1 and
// the chord 2 cos(theta) g / k: no trigonometry. Returns the chord in
// metres, or -1 where the ray never leaves; on convex ground a view from
// below the proxy's tangent plane (past the crest) reaches nothing (0). On
// flat or concave ground such a view (an eye inside the layer) keeps its
// fragment: the BTF is all there is to show there.
float layerExit(vec3 viewLocal, vec3 curvature, float layerHeight) {
    vec3 v = normalize3(viewLocal);
    float sin2 = v.x * v.x + v.y * v.y;
    float k = (curvature.x * v.x * v.x + 2.0f * curvature.y * v.x * v.y + curvature.z * v.y * v.y) / sin2;
    float g = 1.0f + layerHeight * k;
    // The tests in the order they decide, the last outermost.
    float exit = pick(sin2 * g * g < 1.0f, -1.0f, 2.0f * v.z * g / k);
    exit = pick(!(v.z > 0.0f), 0.0f, exit);
    exit = pick(!(k > 0.0f), -1.0f, exit);
    return pick(!(sin2 > 0.0f), -1.0f, exit);
}

// Silhouettes and depth from the view-dependent depth map (§3.3), filtered
// with the same view and texel weights as the colour. The one rule for the
// depth samples: a sample is reached when it holds a distance (not the
// sentinel -1) that the ray travels before it leaves the layer (`exitTiles`,
// tile units; < 0: it never leaves). A flat-tile soil hit counts like a
// blade: on a grazing ray the last view ring's soil hits say little of
// where that ray meets a blade, and counting them as unreached was measured
// worse against the truth (docs/design.md §1.4). Coverage is the weight of
// the reached samples, the distance their weighted mean; a sample not
// reached is never averaged into a distance. A pyramid texel holds the mean
// distance of the samples under it that hold one, and their fraction: it
// counts as reached by that mean, with that fraction's weight. Returns
// (coverage, weighted distance sum).
vec2 depthCoverage(TexelFootprint f, DirectionWeights vw, sampler3D depthMaps, float exitTiles) {
    float coverage = 0.0f;
    float dist = 0.0f;
    for (int b = 0; b < 3; ++b) {
        for (int t = 0; anyLane(t < f.count); ++t) {
            float w = vw.w[b] * f.w[t];
            vec4 s = texelFetch(depthMaps, ivec3(f.texel[t].x, f.texel[t].y, vw.ids[b]), 0);
            float d = s.x;  // a level-0 texel: the distance and 1 (the same bits as w and w d)
            bool reached = t < f.count && d >= 0.0f && (exitTiles < 0.0f || d < exitTiles);
            coverage = pick(reached, coverage + w * s.y, coverage);
            dist = pick(reached, dist + w * (s.y * d), dist);
        }
    }
    return vec2(coverage, dist);
}

// Where the view ray meets the blades (§3.3): the fragment moved along the
// world view ray by the filtered depth-map distance, or the proxy top where
// no sample was reached. The distance is a filtered mean over neighbouring
// views, some steeper than this one, so it is clamped to the layer: a blade
// never lies below the soil (without the clamp the offset pushed grass
// behind its own soil). The depth offset projects this point; the shadow
// lookup starts from it, so blade tips rise out of a rock's shadow.
vec3 bladePoint(vec3 worldPos, vec3 viewLocal, vec2 coverageDist, GrassParams p) {
    bool reached = coverageDist.x > 0.0f;
    if (!anyLane(reached)) return worldPos;
    float cosView = max(normalize3(viewLocal).z, 0.001f);
    float meters = min((coverageDist.y / coverageDist.x) * p.tileSize,
                       0.999f * p.layerHeight / cosView);
    vec3 ray = normalize3(worldPos - p.eye);
    return pick(reached, worldPos + ray * meters, worldPos);
}

// External occlusion (§3.3), done geometrically (docs/design.md §2): the
// window depth of the blade point.
float offsetDepth(vec3 point, vec2 coverageDist, float fragCoordZ, GrassParams p) {
    bool reached = coverageDist.x > 0.0f;
    if (p.depthOffset == 0 || !anyLane(reached)) return fragCoordZ;
    vec4 clip = transformPoint(p.viewProj, point);
    return pick(reached, (clip.z / clip.w) * 0.5f + 0.5f, fragCoordZ);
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
        for (int i = 1; i < 4; ++i) n = pick(k == i, p.levelCoefY0[i], n);
        for (int i = 0; i < 4; ++i) n = pick(k == 4 + i, p.levelCoefY1[i], n);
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

// The coefficients a fragment uses per channel (Y, Cb, Cr): the level of
// detail may lower the luma count, chroma off uses none.
ivec3 coefficientCounts(GrassInputs inputs, GrassParams p) {
    return ivec3(lodCoefficients(inputs, p), pick(p.chroma != 0, p.coefCb, 0), pick(p.chroma != 0, p.coefCr, 0));
}

// ---- The fragment stage, step by step ---------------------------------------

// Step directions (§3.3): the three sampled views and lights around the local
// directions, with their barycentric weights; directionWeights renormalises
// the interpolated vectors itself. Nearest-direction interpolation (the
// study's alternative) keeps the largest weight alone.
struct GrassDirections {
    DirectionWeights view;
    DirectionWeights light;
};

GrassDirections grassDirections(GrassInputs inputs, GrassParams p, isampler2D viewTopology,
                                sampler2D viewPoints, isampler2D lightTopology, sampler2D lightPoints) {
    GrassDirections d;
    d.view = directionWeights(inputs.viewLocal, viewTopology, viewPoints);
    d.light = directionWeights(inputs.lightLocal, lightTopology, lightPoints);
    if (p.nearestDirection != 0) {
        d.view = nearestOnly(d.view);
        d.light = nearestOnly(d.light);
    }
    return d;
}

// Step footprint (§3.3): the four texels around uv and their bilinear weights
// (texelFootprint above).

// Step coefficients (eq. 5, then eq. 4): the interpolated coefficients of each channel,
// g = sum over the nine (light, view) pairs of wl wv F', and at each texel of
// the footprint the mean and the weighted eigen-texture sum U g. The counts
// are what this fragment uses: the level of detail may lower the luminance
// count, chroma off uses none. `first` keeps the first four coefficients of
// each channel for `turf trace` (dead code in a render).
struct GrassTexels {
    int count[3];   // coefficients used: Y, Cb, Cr
    vec4 first[3];  // coefficients 0..3 of each channel
    vec3 mean[8];   // (Y, Cb, Cr) of the mean image at each texel
    vec3 sum[8];    // (Y, Cb, Cr) eigen-texture sums at each texel
};

GrassTexels grassTexels(GrassDirections d, TexelFootprint f, GrassInputs inputs, GrassParams p,
                        sampler2D mean, sampler3D eigenY, sampler3D eigenCb, sampler3D eigenCr,
                        sampler2D weightsY, sampler2D weightsCb, sampler2D weightsCr) {
    GrassTexels t;
    ivec3 n = coefficientCounts(inputs, p);
    t.count[0] = n.x;
    t.count[1] = n.y;
    t.count[2] = n.z;
    int groupsY = (t.count[0] + 3) / 4;
    int groupsCb = (t.count[1] + 3) / 4;
    int groupsCr = (t.count[2] + 3) / 4;
    vec4 gY[MAX_GROUPS];
    vec4 gCb[MAX_GROUPS];
    vec4 gCr[MAX_GROUPS];
    ImagePairs q = imagePairs(d.light, d.view, p.numViews);
    // (Lanes past their own group count compute groups that weigh nothing,
    // which eigenSum leaves out.)
    for (int k = 0; anyLane(k < groupsY); ++k) gY[k] = coefficientGroup(weightsY, k, q, t.count[0]);
    for (int k = 0; anyLane(k < groupsCb); ++k) gCb[k] = coefficientGroup(weightsCb, k, q, t.count[1]);
    for (int k = 0; anyLane(k < groupsCr); ++k) gCr[k] = coefficientGroup(weightsCr, k, q, t.count[2]);
    vec4 zero = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    t.first[0] = zero;
    t.first[1] = zero;
    t.first[2] = zero;
    if (anyLane(groupsY > 0)) t.first[0] = pick(groupsY > 0, gY[0], zero);
    if (anyLane(groupsCb > 0)) t.first[1] = pick(groupsCb > 0, gCb[0], zero);
    if (anyLane(groupsCr > 0)) t.first[2] = pick(groupsCr > 0, gCr[0], zero);
    for (int k = 0; k < 8; ++k) {  // the unused texels are defined too: zero
        bool used = k < f.count;
        t.mean[k] = vec3(0.0f, 0.0f, 0.0f);
        t.sum[k] = vec3(0.0f, 0.0f, 0.0f);
        if (anyLane(used)) {
            vec4 m = texelFetch(mean, f.texel[k], 0);
            vec3 sum = vec3(eigenSum(eigenY, f.texel[k], gY, groupsY), 0.0f, 0.0f);
            if (p.chroma != 0) {
                sum.y = eigenSum(eigenCb, f.texel[k], gCb, groupsCb);
                sum.z = eigenSum(eigenCr, f.texel[k], gCr, groupsCr);
            }
            t.mean[k] = pick(used, vec3(m.x, m.y, m.z), t.mean[k]);
            t.sum[k] = pick(used, sum, t.sum[k]);
        }
    }
    return t;
}

// Step colour (§3.3): the reconstructed texels blended with the footprint's
// weights, in texel order: (Y, Cb, Cr). Chroma off leaves Cb = Cr = 0.
vec3 blendTexels(GrassTexels t, TexelFootprint f, GrassParams p) {
    float y = 0.0f;
    float cb = 0.0f;
    float cr = 0.0f;
    for (int k = 0; anyLane(k < f.count); ++k) {
        bool used = k < f.count;
        y = pick(used, y + f.w[k] * (t.mean[k].x + t.sum[k].x), y);
        if (p.chroma != 0) {
            cb = pick(used, cb + f.w[k] * (t.mean[k].y + t.sum[k].y), cb);
            cr = pick(used, cr + f.w[k] * (t.mean[k].z + t.sum[k].z), cr);
        }
    }
    return vec3(y, cb, cr);
}

// Step depth (§3.3): silhouette and depth from the depth maps, filtered with the
// same view and texel weights. With silhouettes on, a sample is reached only
// before the view ray leaves the curved layer (layerExit), and a fragment
// where less than half the weight is reached is a silhouette; the depth
// offset moves the kept fragment back by the filtered distance.
struct GrassDepth {
    float exitDistance;  // layerExit, metres; -1: the ray never leaves (or silhouettes off)
    float coverage;      // weight of the reached samples
    float distanceSum;   // their weighted distance sum, tile units
    bool keep;           // false: a silhouette, discarded
    float depth;         // window depth to write
    vec3 point;          // where the view ray meets the blades (bladePoint), world
};

GrassDepth grassDepth(GrassDirections d, TexelFootprint f, GrassInputs inputs, GrassParams p,
                      sampler3D depthMaps) {
    GrassDepth z;
    z.exitDistance = p.silhouettes != 0 ? layerExit(inputs.viewLocal, inputs.curvature, p.layerHeight) : -1.0f;
    float exitTiles = pick(z.exitDistance < 0.0f, -1.0f, z.exitDistance / p.tileSize);
    vec2 cd = depthCoverage(f, d.view, depthMaps, exitTiles);
    z.coverage = cd.x;
    z.distanceSum = cd.y;
    z.keep = p.silhouettes == 0 || cd.x >= 0.5f;
    z.point = bladePoint(inputs.worldPos, inputs.viewLocal, cd, p);
    z.depth = offsetDepth(z.point, cd, inputs.fragCoordZ, p);
    return z;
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
    for (int b = 0; b < 3; ++b) {
        o.uv[b] = inputs.uv;
        o.view[b] = f;
    }
    vec3 v = normalize3(inputs.viewLocal);
    bool moves = z.coverage > 0.0f && v.z > 0.0f;
    if (p.parallax == 0 || !anyLane(moves)) return o;
    float h = p.layerHeight / p.tileSize;  // tile units
    float t = min(z.distanceSum / z.coverage, 0.999f * h / max(v.z, 0.001f));
    float below = v.z * t;
    vec2 hit = vec2(inputs.uv.x - v.x * t, inputs.uv.y - v.y * t);
    for (int b = 0; b < 3; ++b) {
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
    for (int b = 0; b < 3; ++b) {
        t.view[b] = vec3(0.0f, 0.0f, 0.0f);
        float wv = d.view.w[b];
        bool weighs = wv != 0.0f;
        if (anyLane(weighs)) {
            ImagePairs q = all;  // view b's three pairs; the others weigh 0 (skipped, exact)
            for (int j = 0; j < 9; ++j) {
                if (j % 3 != b) q.w[j] = 0.0f;
            }
            for (int k = 0; anyLane(k < groupsY); ++k) gY[k] = coefficientGroup(weightsY, k, q, t.count[0]);
            for (int k = 0; anyLane(k < groupsCb); ++k) gCb[k] = coefficientGroup(weightsCb, k, q, t.count[1]);
            for (int k = 0; anyLane(k < groupsCr); ++k) gCr[k] = coefficientGroup(weightsCr, k, q, t.count[2]);
            TexelFootprint f = vf.view[b];
            for (int k = 0; anyLane(k < f.count); ++k) {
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

// Radiance is never negative, but a truncated PCA reconstruction can
// undershoot (eq. 4 sums signed eigen-textures): 7.9 % of a meadow's pixels
// had a channel below zero, down to -0.093. The policy: clamp at zero here,
// in the one shader, so both back ends and every output agree. Against the
// ground truth this is never worse per channel (the truth is >= 0) and
// measured better: RMSE crest 0.0709 -> 0.0702, occluders 0.0930 -> 0.0924,
// flat_top 0.03718 -> 0.03713 (docs/stability.md). A select, not max():
// -0 and NaN give +0 on both back ends alike.
float nonNegative(float x) { return pick(x > 0.0f, x, 0.0f); }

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
    for (int b = 0; b < 3; ++b) {
        bool weighs = vw.w[b] != 0.0f;
        if (anyLane(weighs)) {
            vec3 v = directionOfPoint(pointAt(viewPoints, vw.ids[b]));
            for (int t = 0; anyLane(t < f.count); ++t) {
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
        for (int b = 0; b < 3; ++b) {
            TexelFootprint fb = vf.view[b];  // the colour's footprint of view b (parallax)
            for (int t = 0; anyLane(t < fb.count); ++t) {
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

// Step output: YCbCr -> linear RGB under this scene's sun, with the depth step's verdict.
GrassFragment grassOutput(vec3 ycbcr, GrassDepth z, GrassParams p) {
    vec3 linear = ycbcrToRgb(ycbcr.x, ycbcr.y, ycbcr.z) * p.sunRadiance;
    vec3 rgb = vec3(nonNegative(linear.x), nonNegative(linear.y), nonNegative(linear.z));
    GrassFragment frag;
    frag.color = vec4(rgb.x, rgb.y, rgb.z, 1.0f);
    frag.depth = z.depth;
    frag.keep = z.keep;
    return frag;
}

// The intermediates of every step, in the order they are computed: what
// `turf parity` compares step by step to say where a GPU's arithmetic first
// leaves the oracle's (docs/parity.md). A render keeps only `fragment`; the
// rest is dead code there.
struct GrassSteps {
    GrassDirections directions;  // step directions
    GrassDepth depth;            // step depth (computed before the colour)
    vec4 coefficients[3];        // step coefficients: 0..3 of Y, Cb, Cr (zero with parallax: a set per view)
    vec3 ycbcr;                  // step colour: the blended texels, before the sun
    GrassSun sun;                // step sun
    GrassFragment fragment;      // step output
};

// The steps' values as one list: STEP(step, name, value of a GrassSteps s),
// expanded by the GL replay of the steps (gpu/glsl/replay_steps.frag) and by
// the oracle (raster/renderer.h grassStepValues), in the order they are
// computed; `step` is the step's name (the footprint step has no value of
// its own here: its texels and weights show in what follows). Only /* */
// comments inside the list.
#define TURF_GRASS_STEP_VALUES(STEP)                              \
    STEP(directions, view_weight_0, s.directions.view.w.x)        \
    STEP(directions, view_weight_1, s.directions.view.w.y)        \
    STEP(directions, view_weight_2, s.directions.view.w.z)        \
    STEP(directions, view_id_0, float(s.directions.view.ids.x))   \
    STEP(directions, view_id_1, float(s.directions.view.ids.y))   \
    STEP(directions, view_id_2, float(s.directions.view.ids.z))   \
    STEP(directions, light_weight_0, s.directions.light.w.x)      \
    STEP(directions, light_weight_1, s.directions.light.w.y)      \
    STEP(directions, light_weight_2, s.directions.light.w.z)      \
    STEP(directions, light_id_0, float(s.directions.light.ids.x)) \
    STEP(directions, light_id_1, float(s.directions.light.ids.y)) \
    STEP(directions, light_id_2, float(s.directions.light.ids.z)) \
    STEP(depth, exit_distance, s.depth.exitDistance)              \
    STEP(depth, coverage, s.depth.coverage)                       \
    STEP(depth, distance_sum, s.depth.distanceSum)                \
    STEP(depth, keep, float(s.depth.keep))                        \
    STEP(depth, depth, s.depth.depth)                             \
    STEP(depth, point_x, s.depth.point.x)                         \
    STEP(depth, point_y, s.depth.point.y)                         \
    STEP(depth, point_z, s.depth.point.z)                         \
    STEP(coefficients, coefficient_y0, s.coefficients[0].x)       \
    STEP(coefficients, coefficient_y1, s.coefficients[0].y)       \
    STEP(coefficients, coefficient_y2, s.coefficients[0].z)       \
    STEP(coefficients, coefficient_y3, s.coefficients[0].w)       \
    STEP(coefficients, coefficient_cb0, s.coefficients[1].x)      \
    STEP(coefficients, coefficient_cb1, s.coefficients[1].y)      \
    STEP(coefficients, coefficient_cb2, s.coefficients[1].z)      \
    STEP(coefficients, coefficient_cb3, s.coefficients[1].w)      \
    STEP(coefficients, coefficient_cr0, s.coefficients[2].x)      \
    STEP(coefficients, coefficient_cr1, s.coefficients[2].y)      \
    STEP(coefficients, coefficient_cr2, s.coefficients[2].z)      \
    STEP(coefficients, coefficient_cr3, s.coefficients[2].w)      \
    STEP(colour, y, s.ycbcr.x)                                    \
    STEP(colour, cb, s.ycbcr.y)                                   \
    STEP(colour, cr, s.ycbcr.z)                                   \
    STEP(sun, horizon, s.sun.horizon)                             \
    STEP(sun, visibility, s.sun.visibility)                       \
    STEP(sun, self_shadow, s.sun.selfShadow)                      \
    STEP(sun, direct, s.sun.direct)                               \
    STEP(sun, sky_y, s.sun.sky.x)                                 \
    STEP(sun, sky_cb, s.sun.sky.y)                                \
    STEP(sun, sky_cr, s.sun.sky.z)                                \
    STEP(output, red, s.fragment.color.x)                         \
    STEP(output, green, s.fragment.color.y)                       \
    STEP(output, blue, s.fragment.color.z)                        \
    STEP(output, alpha, s.fragment.color.w)

#define TURF_COUNT_STEP(step, name, value) +1
const int GRASS_STEP_VALUES = 0 TURF_GRASS_STEP_VALUES(TURF_COUNT_STEP);

// The fragment stage: the seven steps (depth before colour; parallax
// between them).
GrassSteps grassSteps(GrassInputs inputs, GrassParams p, isampler2D viewTopology, sampler2D viewPoints,
                      isampler2D lightTopology, sampler2D lightPoints, sampler2D mean, sampler3D eigenY,
                      sampler3D eigenCb, sampler3D eigenCr, sampler2D weightsY, sampler2D weightsCb,
                      sampler2D weightsCr, sampler3D depthMaps, sampler3D skyMaps, sampler2D shadowMap) {
    GrassDirections d = grassDirections(inputs, p, viewTopology, viewPoints, lightTopology, lightPoints);
    PyramidLod lod = pyramidLod(inputs.worldPos, inputs.viewLocal, p);
    TexelFootprint f = pyramidFootprint(inputs.uv, lod, p);
    // The depth step first: its distance places parallax's footprints (the
    // coefficients and colour steps do not feed it, so the order changes no bit).
    GrassDepth z = grassDepth(d, f, inputs, p, depthMaps);
    ViewFootprints vf = viewFootprints(d, f, lod, inputs, z, p, viewPoints);
    GrassSteps st;
    vec3 ycbcr;
    vec4 zero = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.coefficients[0] = zero;
    st.coefficients[1] = zero;
    st.coefficients[2] = zero;
    if (p.parallax != 0) {
        ycbcr = blendViews(grassViewTexels(d, vf, inputs, p, mean, eigenY, eigenCb, eigenCr, weightsY,
                                           weightsCb, weightsCr));
    } else {
        GrassTexels t = grassTexels(d, f, inputs, p, mean, eigenY, eigenCb, eigenCr, weightsY, weightsCb,
                                    weightsCr);
        ycbcr = blendTexels(t, f, p);
        st.coefficients[0] = t.first[0];
        st.coefficients[1] = t.first[1];
        st.coefficients[2] = t.first[2];
    }
    // Run-time self-shadowing follows the bake's rays: level 0's texels.
    GrassSun s = grassSun(d, texelFootprint(inputs.uv, p), vf, inputs, z, p, viewTopology, viewPoints,
                          depthMaps, skyMaps, shadowMap);
    st.directions = d;
    st.depth = z;
    st.ycbcr = ycbcr;
    st.sun = s;
    st.fragment = grassOutput(sunlit(ycbcr, s, p), z, p);
    return st;
}

// The fragment stage's output alone (what a render keeps).
GrassFragment grassFragment(GrassInputs inputs, GrassParams p, isampler2D viewTopology,
                            sampler2D viewPoints, isampler2D lightTopology, sampler2D lightPoints,
                            sampler2D mean, sampler3D eigenY, sampler3D eigenCb, sampler3D eigenCr,
                            sampler2D weightsY, sampler2D weightsCb, sampler2D weightsCr,
                            sampler3D depthMaps, sampler3D skyMaps, sampler2D shadowMap) {
    return grassSteps(inputs, p, viewTopology, viewPoints, lightTopology, lightPoints, mean, eigenY, eigenCb,
                      eigenCr, weightsY, weightsCb, weightsCr, depthMaps, skyMaps, shadowMap)
        .fragment;
}
