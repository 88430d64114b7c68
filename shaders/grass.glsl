// The grass fragment stage as the paper gives it (Shah, Kontkanen and
// Pattanaik 2005, §3.3; docs/design.md §1.4). A BTF image of light l and
// view v is, per channel Y, Cb, Cr and texel t (eq. 4), the mean plus c
// eigen-textures:
//     F(t; l, v) = mean(t) + sum_k U_k(t) F'_k(l, v)
// and the fragment's own directions get coefficients interpolated from the
// three sampled lights a and views b around them (eq. 5):
//     g_k = sum_a sum_b wl_a wv_b F'_k(l_a, v_b),   colour(t) = mean(t) + sum_k U_k(t) g_k
//
// The steps, by name, in the order grassSteps runs them (grass_steps.glsl).
// `turf trace`, `turf explain` and every parity report use these names and
// call these functions:
//   cell          tileCellOf       the turn and shift of the tile the fragment's cell shows, and
//                 inCellFrame      its inputs in the tile's frame (turf's, aperiodic tiling:
//                                  grass_additions.glsl; periodic tiling leaves them as they are)
//   directions    grassDirections  the three sampled views and lights and their weights
//   footprint     texelFootprint   the texels around uv and their bilinear weights, wrapped
//   depth         grassDepth       silhouette and depth offset from the view's depth maps
//   coefficients  grassTexels      g_k (eq. 5) and the eigen-texture sums per texel (eq. 4)
//   colour        blendTexels      the texels blended with the footprint's weights
//   sun           grassSun         how much direct sun arrives (turf's: grass_additions.glsl)
//   output        grassOutput      YCbCr -> linear RGB under the sun, with the depth's verdict
//
// Reading the lanes (lanes.glsl): pick(c, a, b) is c ? a : b, and anyLane(c)
// is c, and a uniformInt is an int. The oracle also runs the stage over
// groups of fragments, where pick selects per fragment, anyLane asks whether
// any fragment needs c, and a uniformInt (every loop counter) is one number
// for the whole group.
//
// This file is the paper's part. turf's additions are in grass_additions.glsl
// (the pyramid, parallax, level of detail, shadows, the clamp at zero); the
// three the paper's steps call are declared below. The vertex stage and the
// capture layout are in grass_inputs.glsl, the file order in grass_stage.glsl,
// and the textures, with their layouts, in interface.glsl (TURF_GRASS_TEXTURES).

// turf's additions that the paper's steps call (defined in grass_additions.glsl).
DirectionWeights nearestOnly(DirectionWeights d);        // directions: the study's nearest-direction rule
int lodCoefficients(GrassInputs inputs, GrassParams p);  // coefficients: level of detail
float nonNegative(float x);                              // output: the clamp at zero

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

// Step footprint (§3.3): the four texels around uv and their bilinear
// weights, wrapped across tiles. The footprint itself (wrapTexel,
// TexelFootprint, texelFootprintOf) is in btf_common.glsl: the tile truth
// (truth/tile_truth.cpp) reads the same texels.
TexelFootprint texelFootprint(vec2 uv, GrassParams p) {
    return texelFootprintOf(uv, p.btfWidth, p.btfHeight, p.seamBlending);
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
    // The cross term grouped as llvmpipe computes it, (2 kTB)(v.x v.y): left
    // to right ((2 kTB) v.x) v.y it gave 1 to 4 ULP other exits (docs/parity.md).
    float k = (curvature.x * v.x * v.x + 2.0f * curvature.y * (v.x * v.y) + curvature.z * v.y * v.y) / sin2;
    float g = 1.0f + layerHeight * k;
    // The tests in the order they decide, the last outermost.
    float exit = pick(sin2 * g * g < 1.0f, -1.0f, 2.0f * v.z * g / k);
    exit = pick(!(v.z > 0.0f), 0.0f, exit);
    exit = pick(!(k > 0.0f), -1.0f, exit);
    return pick(!(sin2 > 0.0f), -1.0f, exit);
}

// The layer's end (docs/design.md §1.4): over a terrain that ends at a
// rectangle, a view ray that enters the top leaves through the field's end
// wall after the distance to the rectangle's edge along it, whatever the
// curvature says. Returns the nearer of that and `exit` (layerExit's; -1:
// never). `ray` is the world view ray, normalised. A ray along an axis never
// meets that axis's walls.
float layerEnd(float exit, vec3 worldPos, vec3 ray, GrassParams p) {
    if (p.layerBounded == 0) return exit;
    bool alongX = abs(ray.x) > 1.0e-6f, alongY = abs(ray.y) > 1.0e-6f;
    float wallX = pick(ray.x > 0.0f, p.layerMax.x, p.layerMin.x);
    float wallY = pick(ray.y > 0.0f, p.layerMax.y, p.layerMin.y);
    float tx = pick(alongX, (wallX - worldPos.x) / pick(alongX, ray.x, 1.0f), 3.0e38f);
    float ty = pick(alongY, (wallY - worldPos.y) / pick(alongY, ray.y, 1.0f), 3.0e38f);
    float wall = max(min(tx, ty), 0.0f);
    return pick(wall >= 3.0e38f, exit, pick(exit < 0.0f, wall, min(exit, wall)));
}

// The field's walls from the apron (docs/design.md §1.4). A fragment of the
// proxy's apron, outside the rectangle, lies on a view ray that crosses the
// rectangle's edge ahead of it or behind it. Ahead, where the ray heads
// back: it enters the layer through that side wall (`entryDistance`, the
// distance along the ray to the wall, metres). Behind, where it heads away:
// it passed over the wall on its way (`passedAbove`, and `aboveDistance`
// back along the ray to where it crossed into the rectangle); its pixel's
// footprint may still reach into the field, through those of its sub-rays
// that pass below the wall's top (depthCoverage). A fragment inside the
// rectangle: entry 0 (the same bits everywhere there), not passed; a ray
// that passes the field by: entry 3e38, not passed. A flag, not a distance
// tested against 0: the precision verdict allows a zero its denormal
// neighbours, which no comparison with 0 decides.
struct LayerWalls {
    float entryDistance;
    bool passedAbove;
    float aboveDistance;
};

LayerWalls layerWalls(vec3 worldPos, vec3 ray, GrassParams p) {
    LayerWalls w;
    w.entryDistance = 0.0f;
    w.passedAbove = false;
    w.aboveDistance = 0.0f;
    if (p.layerBounded == 0) return w;
    bool belowX = worldPos.x < p.layerMin.x, aboveX = worldPos.x > p.layerMax.x;
    bool belowY = worldPos.y < p.layerMin.y, aboveY = worldPos.y > p.layerMax.y;
    bool beyondX = belowX || aboveX, beyondY = belowY || aboveY;
    bool outside = beyondX || beyondY;
    if (!anyLane(outside)) return w;
    float wallX = pick(belowX, p.layerMin.x, p.layerMax.x);
    float wallY = pick(belowY, p.layerMin.y, p.layerMax.y);
    // Per axis beyond its wall: the signed distance along the ray to it,
    // ahead where the ray heads back, behind where it heads away.
    bool headsX = pick(belowX, ray.x > 0.0f, ray.x < 0.0f), headsY = pick(belowY, ray.y > 0.0f, ray.y < 0.0f);
    bool awayX = pick(belowX, ray.x < 0.0f, ray.x > 0.0f), awayY = pick(belowY, ray.y < 0.0f, ray.y > 0.0f);
    float dx = (wallX - worldPos.x) / pick(headsX || awayX, ray.x, 1.0f);
    float dy = (wallY - worldPos.y) / pick(headsY || awayY, ray.y, 1.0f);
    // Ahead: the last wall it reaches heading back on every axis it lies
    // beyond (3e38 where it heads away on one: it never comes back).
    float t = max(pick(beyondX, pick(headsX, dx, 3.0e38f), 0.0f), pick(beyondY, pick(headsY, dy, 3.0e38f), 0.0f));
    // Behind: the last wall it crossed heading away on every axis.
    bool back = (beyondX && !awayX) || (beyondY && !awayY);
    float s = max(pick(beyondX && awayX, -dx, 0.0f), pick(beyondY && awayY, -dy, 0.0f));
    // Inside on the other axis there, else it passes the field by.
    vec3 q = worldPos + ray * pick(t < 3.0e38f, t, -s);
    float margin = 1.0e-4f;
    bool within = q.x >= p.layerMin.x - margin && q.x <= p.layerMax.x + margin && q.y >= p.layerMin.y - margin &&
                  q.y <= p.layerMax.y + margin;
    w.entryDistance = pick(!outside, 0.0f, pick(t < 3.0e38f && within, t, 3.0e38f));
    w.passedAbove = outside && !back && within;
    w.aboveDistance = pick(w.passedAbove, s, 0.0f);
    return w;
}

// How deep below the proxy's top the view ray gets before it leaves the
// layer (docs/design.md §1.4), metres. Under the curved top (radius R + h)
// the chord's depth at distance s is v.z s (1 - s / exit), deepest at
// exit / 2 (the sagitta, v.z exit / 4); a field's end wall cuts the ray at
// `end` (layerEnd's, the nearer of the two). Without a curved exit the depth
// grows as v.z s: exact on flat ground, the least it reaches on concave.
// -1: the ray never leaves, or an eye inside the layer over flat or concave
// ground (v.z <= 0) looks along it, which keeps its grass as layerExit does.
float reachDepth(float curvedExit, float end, vec3 viewLocal) {
    float vz = normalize3(viewLocal).z;
    bool curved = curvedExit > 0.0f;
    float s = pick(curved, min(end, 0.5f * curvedExit), end);
    float depth = pick(curved, vz * s * (1.0f - s / pick(curved, curvedExit, 1.0f)), vz * s);
    bool inside = curvedExit < 0.0f && !(vz > 0.0f);
    return pick(end < 0.0f || inside, -1.0f, max(depth, 0.0f));
}

// base^m for base in [0, 1] and m in [0, 127]: base^floor(m) by squaring,
// then linear in m's fraction to the next integer power. Multiplications
// alone, so both back ends round it alike (no exp2 or log2).
float powerOfMiss(float base, float m) {
    float n = floor(m);
    float r = 1.0f;
    float square = base;
    float rest = n;
    for (uniformInt i = 0; i < 7; ++i) {
        float halved = floor(rest * 0.5f);
        r = pick(rest - 2.0f * halved > 0.5f, r * square, r);
        square = square * square;
        rest = halved;
    }
    return r * (1.0f - (m - n) * (1.0f - base));
}

// Silhouettes and depth from the view-dependent depth map (§3.3), filtered
// with the same view and texel weights as the colour. A sample holds a
// distance d (tile units) where its ray met a blade or the flat tile's soil,
// or the sentinel -1; a pyramid texel holds the mean distance of the samples
// under it that hold one, and their fraction, and counts as that mean with
// that fraction's weight. `open` is the weight of the samples that hold a
// distance: the coverage had the layer no end.
//
// Where the view ray leaves the layer (reachTiles >= 0, the deepest it gets
// below the top, tile units) a sample is reached when the blade it met lies
// no deeper than that: d cos(theta_s) < reach, theta_s its sampled view's
// angle. The sampled ray went straight down to that depth; the view's ray
// skims the same depths for longer, `along` (its horizontal path to the
// exit, tile units) against the sample's reach tan(theta_s). Blades stand
// upright, so the chance to meet one grows with the horizontal path: a
// share q of the sampled rays reached becomes 1 - (1 - q)^m for the view's
// ray, m = along / (reach tan(theta_s)), up to 64 (docs/design.md §1.4:
// the grazing views past the last sampled ring, a crest's top). A ray that
// gets as deep as the soil (reach >= the layer's height) or never leaves
// meets a blade or the soil for sure: its coverage is `open` to the bit
// (with fractional coverage, where every ray of the pixel does).
// A ray from the apron (entryTiles > 0, the depth at which it enters the
// field through a side wall, layerWalls) meets only the samples whose blade
// lies deeper than that, and the share grows with its path inside. The
// distance is the weighted mean of the reached samples alone. With
// fractional coverage the path's later lengths meet what the tile holds
// (pathShare below), and the coverage is the mean over the pixel's four
// sub-rays (ReachFootprint below), each with its own reach.
struct DepthCoverage {
    float coverage;     // the share of the weight the view's ray meets blades in
    float reached;      // the weight of the reached samples
    float distanceSum;  // their weighted distance sum
    float open;         // the weight of the samples that hold a distance
};

// The skimming ray's multiplicity m (above): how many of the sampled view's
// rays, each `range` deep, its horizontal path `along` holds, up to 64.
float pathMultiplicity(float range, float along, float tanSampled) {
    // No path inside (past a crest, heading out): m = 0, nothing met.
    return pick(along > 0.0f, min(along / max(range * tanSampled, along / 64.0f), 64.0f), 0.0f);
}

// One view's share of its samples met (the skimming ray's 1 - (1 - q)^m
// above; the paper's discard) for a ray that gets `range` deeper than where
// it enters, `along` its horizontal path inside: `reached` of the `inside`
// weight reached. Fractional coverage takes pathShare.
float metShare(float reached, float inside, float range, float along, float tanSampled) {
    float m = pathMultiplicity(range, along, tanSampled);
    float q = reached / pick(inside > 0.0f, inside, 1.0f);
    return 1.0f - powerOfMiss(1.0f - q, m);
}

// Fractional coverage's share met (docs/design.md §1.4, the path's
// share): metShare's m lengths are not all the fragment's own. The first
// starts at its texels and meets what they hold (the share q of `inside`
// reached); the other m - 1 start further along the path, at texels the
// fragment's footprint does not know, and meet what the tile holds:
// tileQ, the tile's share of its samples inside the field reached
// (tileShare). 1 - (1 - q)^min(m, 1) (1 - tileQ)^max(m - 1, 0). metShare
// raised the fragment's own q to the m-th power, and a q of 0 or 1 (a
// footprint of about one texel) stays 0 or 1 at any m: a skimming ray
// whose own texel's blade lies deeper than its reach met nothing however
// long its path.
float pathShare(float reached, float inside, float tileQ, float range, float along, float tanSampled) {
    float m = pathMultiplicity(range, along, tanSampled);
    float q = reached / pick(inside > 0.0f, inside, 1.0f);
    return 1.0f - powerOfMiss(1.0f - q, min(m, 1.0f)) * powerOfMiss(1.0f - tileQ, max(m - 1.0f, 0.0f));
}

// The ray's reach over the pixel (docs/design.md §1.4, the pixel's footprint).
// A ray moved sideways by x metres across the pixel gets x deeper or less
// deep under the curved top (the reach is the top's radius less the ray's
// distance from the centre of curvature), and x / sin(theta) at an end wall
// (the depth where it meets the wall moves with the ray's height there,
// theta the view's angle from the normal). So the pixel's rays reach
// reach + u w, w the pixel's width in metres at the fragment (over
// sin(theta) at a wall), u uniform in [-1/2, 1/2]; four of them, at u = -3/8, -1/8, 1/8, 3/8, carry the partial
// coverage of an outline pixel, where the reach goes from nothing to the
// soil across one pixel (a crest's or a field end's first row). A sub-ray
// reaching no deeper than it enters meets nothing; one as deep as the soil
// meets its samples for sure. Its horizontal path grows with its reach
// like the chord under a curved top (as its square root) and in proportion
// at a wall. widthTiles 0: the pixel's centre ray alone.
struct ReachFootprint {
    float widthTiles;  // the pixel's width at the fragment, tile units; 0: its centre ray alone
    bool curved;       // the curved top ends the ray, not an end wall
};

// The pixel's footprint at a fragment: how far its rays' reach spreads, its
// width there (the distance times the angle one sample spans; over
// sin(theta), at least 0.1, where an end wall ends the ray) with fractional
// coverage, 0 (the centre ray alone) with the paper's discard; and whether
// the curved top ends the ray (reachDepth's choice between it and a wall).
ReachFootprint reachFootprint(vec3 worldPos, vec3 viewLocal, float curvedExit, float exitDistance,
                              GrassParams p) {
    ReachFootprint px;
    vec3 toFragment = worldPos - p.eye;
    vec3 v = normalize3(viewLocal);
    px.curved = curvedExit > 0.0f && !(exitDistance < 0.5f * curvedExit);
    float sinView = max(sqrt(v.x * v.x + v.y * v.y), 0.1f);
    float width = sqrt(dot3(toFragment, toFragment)) * p.pixelAngle / p.tileSize;
    width = pick(px.curved, width, width / sinView);
    px.widthTiles = pick(p.coveragePass != 0, width, 0.0f);
    return px;
}

// The tile's share of view `view`'s samples whose blade lies above `depth`
// (tile units): linear between the knots about that depth (texel k of
// depthShares holds knots k and k + 1: one fetch), so continuous in it; 0
// above the top, the deepest knot's past the layer. The bin is chosen by
// comparisons, so a NaN depth takes bin 0 (int() sees a whole number).
float tileShare(sampler2D depthShares, int view, float depth, GrassParams p) {
    float x = depth * p.depthShareScale;
    float k = pick(x >= 1.0f, min(floor(x), float(DEPTH_SHARE_BINS - 1)), 0.0f);
    float t = min(max(x - k, 0.0f), 1.0f);
    vec4 knots = texelFetch(depthShares, ivec2(int(k), view), 0);
    return knots.x + (knots.y - knots.x) * t;
}

// The tile's samples inside the field, for a ray that enters `entryTiles`
// deep (from the apron; 0 inside): their blade lies deeper than that, a
// share 1 - entered of them; toShare = 1 / that share.
struct TileEntry {
    float entered;
    float toShare;
};

TileEntry tileEntry(sampler2D depthShares, int view, float entryTiles, GrassParams p) {
    TileEntry e;
    e.entered = pick(entryTiles > 0.0f, tileShare(depthShares, view, entryTiles, p), 0.0f);
    float insideTile = 1.0f - e.entered;
    e.toShare = 1.0f / pick(insideTile > 0.0f, insideTile, 1.0f);
    return e;
}

// Of the tile's samples inside the field (TileEntry), the share a ray
// reaching `reach` reaches: pathShare's tileQ.
float tileShareInside(sampler2D depthShares, int view, float reach, TileEntry e, GrassParams p) {
    return min(max(tileShare(depthShares, view, reach, p) - e.entered, 0.0f) * e.toShare, 1.0f);
}

// tan(theta_s) of a sampled view direction (metShare's m), at most 100.
float tanOfSampled(vec3 sampled) {
    return sqrt(sampled.x * sampled.x + sampled.y * sampled.y) / max(sampled.z, 0.01f);
}

// One sub-ray's share met: nothing where it reaches no deeper than it
// enters, its samples for sure where it reaches the soil, else pathShare
// with its horizontal path scaled to its reach (ReachFootprint).
float subRayShare(float reach, float reached, float tileQ, float inside, float entryTiles, float centreRange,
                  float along, bool curved, float tanSampled, float layerTiles) {
    float range = reach - entryTiles;
    // (Over a wall passed above, centreRange and along are both negative.)
    float ratio = range / pick(centreRange > 0.0f || centreRange < 0.0f, centreRange, 1.0f);
    float alongHere = along * pick(curved, sqrt(max(ratio, 0.0f)), ratio);
    float share = pathShare(reached, inside, tileQ, range, alongHere, tanSampled);
    return pick(reach >= layerTiles, 1.0f, pick(range > 0.0f, share, 0.0f));
}

// The view ray's path through the layer, before any depth sample is read:
// where it leaves (layerExit, layerEnd) and how deep it gets (reachDepth),
// where it enters from the apron (layerWalls), its horizontal path inside,
// and the pixel's footprint (reachFootprint). Tile units but the first three.
struct LayerRay {
    float exitDistance;   // GrassDepth's, metres
    float reachDepth;     // GrassDepth's, metres
    float entryDistance;  // GrassDepth's, metres
    float entryTiles;     // how deep it enters (0 inside the field, or where it never enters)
    float reachTiles;     // how deep it gets; -1: it never leaves; 0: it never enters
    float along;          // its horizontal path inside
    ReachFootprint px;
    float layerTiles;  // the layer's height
    // From beyond a wall (layerWalls): whether the ray passed over the
    // field's wall, and how far above its top, tile units (0 where it did not).
    bool passedAbove;
    float aboveTiles;
    float centreTiles;      // the reach its pixel's footprint is centred on: reachTiles, or -aboveTiles
    float shallowestTiles;  // how deep its pixel's shallowest sub-ray gets (depthCoverage's reach0)
    bool spreads;           // its pixel's four sub-rays decide the coverage, not the centre ray alone
};

LayerRay layerRay(GrassInputs inputs, GrassParams p) {
    LayerRay r;
    // The world view ray, for the field's walls alone (unbounded: unused).
    vec3 ray = p.layerBounded != 0 ? normalize3(inputs.worldPos - p.eye) : vec3(0.0f, 0.0f, 1.0f);
    float curvedExit = p.silhouettes != 0 ? layerExit(inputs.viewLocal, inputs.curvature, p.layerHeight) : -1.0f;
    r.exitDistance = p.silhouettes != 0 ? layerEnd(curvedExit, inputs.worldPos, ray, p) : -1.0f;
    r.reachDepth = reachDepth(curvedExit, r.exitDistance, inputs.viewLocal);
    vec3 v = normalize3(inputs.viewLocal);
    // From the apron (outside the field) the ray enters through a side wall,
    // as deep as v.z t there: the samples met before lie outside the field.
    LayerWalls walls = layerWalls(inputs.worldPos, ray, p);
    r.entryDistance = walls.entryDistance;
    float entryTiles = max(v.z, 0.0f) * pick(r.entryDistance < 3.0e38f, r.entryDistance, 0.0f) / p.tileSize;
    // It enters where it reaches the wall above the soil, before it leaves.
    bool enters = r.entryDistance < 3.0e38f && !(r.exitDistance >= 0.0f && r.entryDistance >= r.exitDistance) &&
                  entryTiles < p.layerHeight / p.tileSize;
    r.entryTiles = pick(enters, entryTiles, 0.0f);
    r.along = sqrt(v.x * v.x + v.y * v.y) * (r.exitDistance - pick(enters, r.entryDistance, 0.0f)) / p.tileSize;
    float reachTiles = pick(r.reachDepth < 0.0f, -1.0f, r.reachDepth / p.tileSize);
    r.reachTiles = pick(enters, reachTiles, 0.0f);  // it never enters: nothing is reached
    r.px = reachFootprint(inputs.worldPos, inputs.viewLocal, curvedExit, r.exitDistance, p);
    // A ray that never enters because it passed over the field's wall: its
    // reach is negative, that far above the wall's top, and its horizontal
    // path with it (the wall's proportion, tan theta: a sub-ray reaching
    // depth x below the top there has a path x tan theta long inside).
    r.passedAbove = v.z > 0.0f && walls.passedAbove;
    r.aboveTiles = pick(r.passedAbove, v.z * walls.aboveDistance / p.tileSize, 0.0f);
    r.along = pick(r.passedAbove, -sqrt(v.x * v.x + v.y * v.y) * walls.aboveDistance / p.tileSize, r.along);
    r.layerTiles = p.layerHeight / p.tileSize;
    // The pixel's footprint: its sub-rays' reach, centred on the centre
    // ray's (above the wall's top where it passed over it), spreads where
    // the centre ray reaches past where it enters and some sub-ray does not
    // reach the soil, or where it passed over the wall and its deepest
    // sub-ray passes below the wall's top.
    r.centreTiles = pick(r.passedAbove, -r.aboveTiles, r.reachTiles);
    r.shallowestTiles = r.centreTiles - 0.375f * r.px.widthTiles;
    r.spreads = r.px.widthTiles > 0.0f && r.shallowestTiles < r.layerTiles &&
                ((!(r.reachTiles < 0.0f) && r.centreTiles - r.entryTiles > 0.0f) ||
                 (r.passedAbove && r.centreTiles + 0.375f * r.px.widthTiles > 0.0f));
    return r;
}

// Whether fractional coverage's pass 2 may draw the fragment: false where
// every ray of its pixel meets every sample (it never leaves the layer, or
// reaches the soil over the whole footprint), whose coverage is the open
// coverage to the bit (depthCoverage): not partial, so pass 2 never draws
// it. A test on the ray alone, before any texel is read (grassSteps stops
// there), on the values depthCoverage decides by (no arithmetic of its own,
// so GL cannot round it otherwise than the full path's).
bool mayBePartial(LayerRay r, GrassParams p) {
    bool whole = r.reachTiles < 0.0f || r.shallowestTiles >= r.layerTiles;
    return p.silhouettes != 0 && !whole;
}

// The coverage of the samples the view ray's path r meets (the comment
// above DepthCoverage), from the depth maps of the view set vw.
DepthCoverage depthCoverage(TexelFootprint f, DirectionWeights vw, sampler3D depthMaps, sampler2D depthShares,
                            sampler2D viewPoints, LayerRay r, GrassParams p) {
    float entryTiles = r.entryTiles;
    float reachTiles = r.reachTiles;
    float along = r.along;
    float layerTiles = r.layerTiles;
    ReachFootprint px = r.px;
    DepthCoverage c;
    c.coverage = 0.0f;
    c.reached = 0.0f;
    c.distanceSum = 0.0f;
    c.open = 0.0f;
    bool everything = reachTiles < 0.0f || reachTiles >= layerTiles;
    // The pixel's four sub-rays (ReachFootprint), where they spread (layerRay).
    float centre = r.centreTiles;
    float range = centre - entryTiles;
    bool spread = r.spreads;
    float reach0 = r.shallowestTiles;  // the shallowest
    float reach3 = centre + 0.375f * px.widthTiles;
    float reach1 = centre - 0.125f * px.widthTiles;
    float reach2 = centre + 0.125f * px.widthTiles;
    bool anySpread = anyLane(spread);
    for (uniformInt b = 0; b < 3; ++b) {
        vec3 sampled = directionOfPoint(pointAt(viewPoints, vw.ids[b]));
        float openB = 0.0f;
        float insideB = 0.0f;
        float reachedB = 0.0f;
        vec4 reachedSub = vec4(0.0f, 0.0f, 0.0f, 0.0f);
        for (uniformInt t = 0; anyLane(t < f.count); ++t) {
            float w = vw.w[b] * f.w[t];
            vec4 s = texelFetch(depthMaps, ivec3(f.texel[t].x, f.texel[t].y, vw.ids[b]), 0);
            float d = s.x;  // a level-0 texel: the distance and 1 (the same bits as w and w d)
            bool holds = t < f.count && d >= 0.0f;
            float depth = d * sampled.z;
            bool inside = holds && !(depth < entryTiles);  // its blade lies inside the field
            bool reached = inside && (everything || depth < reachTiles);
            c.reached = pick(reached, c.reached + w * s.y, c.reached);
            c.distanceSum = pick(reached, c.distanceSum + w * (s.y * d), c.distanceSum);
            c.open = pick(holds, c.open + w * s.y, c.open);
            openB = pick(holds, openB + f.w[t] * s.y, openB);
            insideB = pick(inside, insideB + f.w[t] * s.y, insideB);
            reachedB = pick(reached, reachedB + f.w[t] * s.y, reachedB);
            if (anySpread) {
                float ws = f.w[t] * s.y;
                reachedSub = vec4(pick(inside && depth < reach0, reachedSub.x + ws, reachedSub.x),
                                  pick(inside && depth < reach1, reachedSub.y + ws, reachedSub.y),
                                  pick(inside && depth < reach2, reachedSub.z + ws, reachedSub.z),
                                  pick(inside && depth < reach3, reachedSub.w + ws, reachedSub.w));
            }
        }
        float tanSampled = tanOfSampled(sampled);
        float share = metShare(reachedB, insideB, range, along, tanSampled);
        // Fractional coverage: the path's share (pathShare), the tile's
        // shares of the samples inside the field (deeper than the entry).
        // Not where every ray of the pixel meets every sample (the coverage
        // is `open` then, below: the same bits without the fetches).
        if (p.coveragePass != 0 && anyLane(!everything || spread)) {
            int view = vw.ids[b];
            TileEntry entry = tileEntry(depthShares, view, entryTiles, p);
            float tileQ = tileShareInside(depthShares, view, reachTiles, entry, p);
            // A ray no deeper than it enters meets nothing (as a sub-ray).
            share = pick(range > 0.0f, pathShare(reachedB, insideB, tileQ, range, along, tanSampled), 0.0f);
            if (anySpread) {
                vec4 tileSub = vec4(tileShareInside(depthShares, view, reach0, entry, p),
                                    tileShareInside(depthShares, view, reach1, entry, p),
                                    tileShareInside(depthShares, view, reach2, entry, p),
                                    tileShareInside(depthShares, view, reach3, entry, p));
                float sum = subRayShare(reach0, reachedSub.x, tileSub.x, insideB, entryTiles, range, along,
                                        px.curved, tanSampled, layerTiles);
                sum = sum + subRayShare(reach1, reachedSub.y, tileSub.y, insideB, entryTiles, range, along,
                                        px.curved, tanSampled, layerTiles);
                sum = sum + subRayShare(reach2, reachedSub.z, tileSub.z, insideB, entryTiles, range, along,
                                        px.curved, tanSampled, layerTiles);
                sum = sum + subRayShare(reach3, reachedSub.w, tileSub.w, insideB, entryTiles, range, along,
                                        px.curved, tanSampled, layerTiles);
                share = pick(spread, 0.25f * sum, share);
            }
        }
        c.coverage = c.coverage + vw.w[b] * (openB * share);
    }
    c.coverage = pick(everything && !spread, c.open, c.coverage);
    return c;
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

// Step depth (§3.3): silhouette and depth from the depth maps, filtered with the
// same view and texel weights. With silhouettes on, the view ray's reach
// below the top (layerExit, layerEnd, reachDepth) decides which samples it
// meets and its coverage (depthCoverage), and a fragment covered less than
// half is a silhouette (the paper's discard, p.coveragePass 0); the depth
// offset moves the kept fragment back by the filtered distance. Fractional
// coverage (docs/design.md §1.4) draws the grass twice instead: pass 1 keeps
// the fragments whose ray meets every sample (coverage = open coverage),
// pass 2 the others that meet some, with alpha the share met, composited
// over pass 1's picture (coverageOver, grass_additions.glsl).
struct GrassDepth {
    float exitDistance;  // layerExit or layerEnd, metres; -1: the ray never leaves (or silhouettes off)
    float reachDepth;    // how deep below the top it gets before that, metres (reachDepth); -1: never leaves
    float entryDistance; // from the apron: the distance to the side wall it enters by (layerWalls); 0 inside
    float coverage;      // the share of the weight its ray meets blades in (depthCoverage)
    float reached;       // the weight of the samples it reaches
    float distanceSum;   // their weighted distance sum, tile units
    bool keep;           // false: a silhouette, discarded (or not this pass's)
    float depth;         // window depth to write
    vec3 point;          // where the view ray meets the blades (bladePoint), world
    float alpha;         // the share of the open coverage reached (pass 2); 1 otherwise
};

GrassDepth grassDepth(GrassDirections d, TexelFootprint f, GrassInputs inputs, LayerRay r, GrassParams p,
                      sampler3D depthMaps, sampler2D depthShares, sampler2D viewPoints) {
    GrassDepth z;
    z.exitDistance = r.exitDistance;
    z.reachDepth = r.reachDepth;
    z.entryDistance = r.entryDistance;
    DepthCoverage c = depthCoverage(f, d.view, depthMaps, depthShares, viewPoints, r, p);
    vec2 cd = vec2(c.reached, c.distanceSum);
    z.coverage = c.coverage;
    z.reached = c.reached;
    z.distanceSum = c.distanceSum;
    bool paperKeep = p.silhouettes == 0 || c.coverage >= 0.5f;  // the paper's test (no apron without it)
    bool partial = p.silhouettes != 0 && c.coverage < c.open && c.coverage > 0.0f;
    z.keep = pick(p.coveragePass == 1, paperKeep && !partial, pick(p.coveragePass == 2, partial, paperKeep));
    z.alpha = pick(p.coveragePass == 2 && partial, c.coverage / pick(partial, c.open, 1.0f), 1.0f);
    z.point = bladePoint(inputs.worldPos, inputs.viewLocal, cd, p);
    z.depth = offsetDepth(z.point, cd, inputs.fragCoordZ, p);
    return z;
}

// The nine (light, view) pairs of eq. 5 for one fragment, light a outer,
// view b inner: the weight wl_a wv_b and the index of image (l_a, v_b).
struct ImagePairs {
    float w[9];
    int image[9];
};

ImagePairs imagePairs(DirectionWeights lw, DirectionWeights vw, int numViews) {
    ImagePairs q;
    for (uniformInt a = 0; a < 3; ++a) {
        for (uniformInt b = 0; b < 3; ++b) {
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
vec4 coefficientGroup(sampler2D weights, uniformInt k, ImagePairs q, int count) {
    vec4 acc = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    for (uniformInt j = 0; j < 9; ++j) {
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
    for (uniformInt k = 0; anyLane(k < groups); ++k) {
        acc = pick(k < groups, acc + texelFetch(eigen, ivec3(texel.x, texel.y, k), 0) * g[k], acc);
    }
    return (acc.x + acc.y) + (acc.z + acc.w);
}

// The coefficients a fragment uses per channel (Y, Cb, Cr): the level of
// detail may lower the luma count, chroma off uses none.
ivec3 coefficientCounts(GrassInputs inputs, GrassParams p) {
    return ivec3(lodCoefficients(inputs, p), pick(p.chroma != 0, p.coefCb, 0), pick(p.chroma != 0, p.coefCr, 0));
}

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
    for (uniformInt k = 0; anyLane(k < groupsY); ++k) gY[k] = coefficientGroup(weightsY, k, q, t.count[0]);
    for (uniformInt k = 0; anyLane(k < groupsCb); ++k) gCb[k] = coefficientGroup(weightsCb, k, q, t.count[1]);
    for (uniformInt k = 0; anyLane(k < groupsCr); ++k) gCr[k] = coefficientGroup(weightsCr, k, q, t.count[2]);
    vec4 zero = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    t.first[0] = zero;
    t.first[1] = zero;
    t.first[2] = zero;
    if (anyLane(groupsY > 0)) t.first[0] = pick(groupsY > 0, gY[0], zero);
    if (anyLane(groupsCb > 0)) t.first[1] = pick(groupsCb > 0, gCb[0], zero);
    if (anyLane(groupsCr > 0)) t.first[2] = pick(groupsCr > 0, gCr[0], zero);
    for (uniformInt k = 0; k < 8; ++k) {  // the unused texels are defined too: zero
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
    for (uniformInt k = 0; anyLane(k < f.count); ++k) {
        bool used = k < f.count;
        y = pick(used, y + f.w[k] * (t.mean[k].x + t.sum[k].x), y);
        if (p.chroma != 0) {
            cb = pick(used, cb + f.w[k] * (t.mean[k].y + t.sum[k].y), cb);
            cr = pick(used, cr + f.w[k] * (t.mean[k].z + t.sum[k].z), cr);
        }
    }
    return vec3(y, cb, cr);
}

// Step output: YCbCr -> linear RGB under this scene's sun, with the depth step's verdict.
GrassFragment grassOutput(vec3 ycbcr, GrassDepth z, GrassParams p) {
    vec3 linear = ycbcrToRgb(ycbcr.x, ycbcr.y, ycbcr.z) * p.sunRadiance;
    vec3 rgb = vec3(nonNegative(linear.x), nonNegative(linear.y), nonNegative(linear.z));
    GrassFragment frag;
    frag.color = vec4(rgb.x, rgb.y, rgb.z, z.alpha);
    frag.depth = z.depth;
    frag.keep = z.keep;
    return frag;
}
