// Shared by both back ends (docs/design.md §3): written in the GLSL subset that also
// compiles as C++ over shaders/glsl_cpu.h. Rules: explicit evaluation order,
// no swizzles beyond one component, no transcendental functions, float
// literals with an f suffix, array parameters read-only, structs filled field
// by field (no constructor syntax: C++20's parenthesised aggregate
// initialisation is missing from clang 14, which builds the fuzzers).

// The depth maps' share table (TURF_GRASS_TEXTURES depthShares, packed by
// btf/btf_textures.cpp): knot k = 0 .. BINS of view v is the share of the
// tile's level-0 samples holding a distance whose blade lies less than
// k / BINS of the asset's layer below the top (grass.glsl tileShare).
#define DEPTH_SHARE_BINS 64

// ---- Small vector helpers with a fixed evaluation order -------------------
// GLSL's dot() and normalize() leave the order of operations to the driver;
// these spell it out so the CPU oracle can reproduce every bit.
float dot3(vec3 a, vec3 b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }

vec3 normalize3(vec3 v) { return v * (1.0f / sqrt(dot3(v, v))); }

vec3 cross3(vec3 a, vec3 b) {
    return vec3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

// m * (p, 1), column by column, in this order.
vec4 transformPoint(mat4 m, vec3 p) {
    return ((m[0] * p.x + m[1] * p.y) + m[2] * p.z) + m[3];
}

// ---- YCbCr (docs/design.md §1.3; paper §3.2) ------------------------------------
// BT.709 luma weights on linear RGB, no offsets: Y = Kr R + Kg G + Kb B,
// Cb = (B - Y) / (2 (1 - Kb)), Cr = (R - Y) / (2 (1 - Kr)) with Kr = 0.2126,
// Kb = 0.0722. The forward matrix lives in btf/ycbcr.h; this is its inverse,
// the only one in turf. Its coefficients are literals, not expressions of Kr
// and Kb: GLSL compilers fold constant expressions in their own way (Mesa's
// result differed from C++ by 1 ULP), literals are read the same everywhere.
vec3 ycbcrToRgb(float y, float cb, float cr) {
    float r = y + 1.5748f * cr;
    float g = (y - 0.187324273f * cb) - 0.468124273f * cr;
    float b = y + 1.8556f * cb;
    return vec3(r, g, b);
}

// ---- The BTF pyramid's atlas (docs/design.md §1.4, filtering) -----------------
// Every texture of the tile (mean, eigen-textures, depth maps, sky maps)
// holds its box-filtered levels side by side: level 0 (W x H) at the
// origin, level k >= 1 ((W >> k) x (H >> k)) in a column to its right at
// (W, H - (H >> (k - 1))). Level 0's coordinates are those without a
// pyramid. Written by btf/btf_textures.cpp, the one packer.
ivec2 levelOrigin(int k, int width, int height) {
    return pick(k == 0, ivec2(0, 0), ivec2(width, height - (height >> max(k - 1, 0))));
}

// ---- Three-direction interpolation (docs/design.md §2; paper §3.3) --------------
// A direction set ships as two textures, both TOPOLOGY_WIDTH texels wide:
//   points   (RGBA32F): sample i -> its paraboloid point (px, py, 0, 0)
//   topology (RGBA32I): [0] = (triangles, hull vertices, grid size, 0)
//                       [1] = (triangle, hull, cell, list offsets)
//                       triangles (i0, i1, i2, 0), hull loop (v, 0, 0, 0),
//                       grid cells (first, count, 0, 0), cell lists (tri, ...)
// The layout is written by btf/direction_textures.cpp, the one packer.
const int TOPOLOGY_WIDTH = 1024;
// A point counts as inside its best triangle down to this barycentric.
const float HULL_EPSILON = 1.0e-6f;

struct DirectionWeights {
    ivec3 ids;
    vec3 w;
};

ivec4 topologyAt(isampler2D topology, int i) {
    return texelFetch(topology, ivec2(i % TOPOLOGY_WIDTH, i / TOPOLOGY_WIDTH), 0);
}

vec2 pointAt(sampler2D points, int i) {
    vec4 t = texelFetch(points, ivec2(i % TOPOLOGY_WIDTH, i / TOPOLOGY_WIDTH), 0);
    return vec2(t.x, t.y);
}

// The paraboloid map (x, y) / (1 + z) of a direction. Defined for every
// input: non-finite or zero vectors map to the pole; directions below the
// horizon map to the horizon circle at their azimuth (straight down: the
// pole). Scaling by the largest component first keeps tiny vectors exact.
vec2 paraboloidPoint(vec3 d) {
    float m = max(abs(d.x), max(abs(d.y), abs(d.z)));
    vec3 u = d / m;
    vec3 n = normalize3(u);
    float k = 1.0f / (1.0f + n.z);
    vec2 q = vec2(n.x * k, n.y * k);
    bool below = n.z < 0.0f;
    if (anyLane(below)) {
        float h2 = n.x * n.x + n.y * n.y;
        float s = 1.0f / sqrt(h2);
        q = pick(below, pick(h2 > 0.0f, vec2(n.x * s, n.y * s), vec2(0.0f, 0.0f)), q);
    }
    // Every component is tested: GLM's max lets a NaN through only in its
    // first operand, so m alone missed (0.3, NaN, 0.9), whose NaN point
    // then reached int() in directionWeights.
    bool finite = m > 0.0f && abs(d.x) <= 3.0e38f && abs(d.y) <= 3.0e38f && abs(d.z) <= 3.0e38f;
    return pick(finite, q, vec2(0.0f, 0.0f));
}

// The sampled direction of a direction set's point (the inverse of
// paraboloidPoint).
vec3 directionOfPoint(vec2 q) {
    float r2 = q.x * q.x + q.y * q.y;
    float k = 1.0f / (1.0f + r2);
    return vec3(2.0f * q.x * k, 2.0f * q.y * k, (1.0f - r2) * k);
}

vec3 barycentric(vec2 p, vec2 a, vec2 b, vec2 c) {
    float den = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
    float w0 = ((b.y - c.y) * (p.x - c.x) + (c.x - b.x) * (p.y - c.y)) / den;
    float w1 = ((c.y - a.y) * (p.x - c.x) + (a.x - c.x) * (p.y - c.y)) / den;
    return vec3(w0, w1, 1.0f - w0 - w1);
}

// Barycentric weights of d in the enclosing triangle of the set's Delaunay
// triangulation. Outside the hull (steeper than the last ring, below the
// horizon) the point is projected onto the nearest hull edge and gets the
// edge's two linear weights: this meets the inside rule on the hull, so the
// weights stay continuous everywhere. Weights are >= 0 and sum to 1.
DirectionWeights directionWeights(vec3 d, isampler2D topology, sampler2D points) {
    vec2 p = paraboloidPoint(d);
    ivec4 head = topologyAt(topology, 0);
    ivec4 offsets = topologyAt(topology, 1);
    int g = head.z;
    int cx = clamp(int(floor((p.x + 1.0f) * 0.5f * float(g))), 0, g - 1);
    int cy = clamp(int(floor((p.y + 1.0f) * 0.5f * float(g))), 0, g - 1);
    ivec4 cell = topologyAt(topology, offsets.z + cy * g + cx);

    // The triangle in which p is deepest: near a shared edge either neighbour
    // gives the same weights to within rounding, so the choice is harmless.
    // (The cells' lists differ in length: the loop runs while any lane's
    // list goes on, and a lane past its own end keeps what it has.)
    float bestMin = -3.0e38f;
    ivec3 bestIds = ivec3(0, 0, 0);
    vec3 bestW = vec3(1.0f, 0.0f, 0.0f);
    for (uniformInt k = 0; anyLane(k < cell.y); ++k) {
        int t = topologyAt(topology, offsets.w + cell.x + k).x;
        ivec4 tri = topologyAt(topology, offsets.x + t);
        vec3 b = barycentric(p, pointAt(points, tri.x), pointAt(points, tri.y),
                             pointAt(points, tri.z));
        float m = min(b.x, min(b.y, b.z));
        bool better = k < cell.y && m > bestMin;
        bestMin = pick(better, m, bestMin);
        bestIds = pick(better, ivec3(tri.x, tri.y, tri.z), bestIds);
        bestW = pick(better, b, bestW);
    }
    bool inside = bestMin >= -HULL_EPSILON;
    vec3 w = max(bestW, vec3(0.0f, 0.0f, 0.0f));
    float s = (w.x + w.y) + w.z;
    DirectionWeights weights;
    weights.ids = bestIds;
    weights.w = w / s;
    if (!anyLane(!inside)) return weights;

    // Outside the hull: nearest point on the hull boundary.
    float bestD2 = 3.0e38f;
    ivec3 edgeIds = ivec3(0, 0, 0);
    float edgeT = 0.0f;
    int n = head.y;
    for (uniformInt j = 0; j < n; ++j) {
        int ia = topologyAt(topology, offsets.y + j).x;
        int ib = topologyAt(topology, offsets.y + (j + 1) % n).x;
        vec2 a = pointAt(points, ia);
        vec2 b = pointAt(points, ib);
        float ex = b.x - a.x;
        float ey = b.y - a.y;
        float t = clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / (ex * ex + ey * ey), 0.0f, 1.0f);
        float qx = p.x - (a.x + t * ex);
        float qy = p.y - (a.y + t * ey);
        float d2 = qx * qx + qy * qy;
        bool nearer = d2 < bestD2;
        bestD2 = pick(nearer, d2, bestD2);
        edgeIds = pick(nearer, ivec3(ia, ib, ib), edgeIds);
        edgeT = pick(nearer, t, edgeT);
    }
    weights.ids = pick(inside, weights.ids, edgeIds);
    weights.w = pick(inside, weights.w, vec3(1.0f - edgeT, edgeT, 0.0f));
    return weights;
}

// ---- Aperiodic tiling: the one tile turned and shifted per cell (docs/design.md §1.4, tiling) ----
// With grass.tiling "turned" each cell of the tile grid (the integer part of
// the tile coordinates) shows the one tile under one of the square's eight
// symmetries, its turn, and shifted by a multiple of 1/8 of the tile along
// each axis. From the cell's frame to the tile's: bit 2 of the turn swaps
// the axes, then bit 0 mirrors u and bit 1 mirrors v, then the shift is
// added. A turn maps the square onto itself and a shift wraps the tile
// around, so every blade stays rooted in its cell (the truth plants the
// same, btf/tile_turn.h): the field is the periodic tiling within a cell
// and changes only across a cell's edge.
//
// Turn and shift come from an integer hash of the cell that every back end
// computes to the bit: operands of 15 bits, so that no product overflows an
// int, and only +, *, &, ^, >> (GLSL leaves % of negative numbers
// undefined). Bits 0-2 are the turn, 3-5 and 6-8 the shift in u and v
// (eighths: 512 variants of a cell, so that the truth can instance a level
// field's cells, truth/ground_truth.cpp; finer shifts measured no better).
// The period is 32768 cells along each axis, 16384 along a diagonal.
int cellHash(int i, int j) {
    int a = i & 32767;
    int b = j & 32767;
    int h = ((a * 20173) ^ (b * 11311)) & 32767;
    h = ((h ^ (h >> 7)) * 27705) & 32767;
    h = ((h ^ (h >> 9)) * 18233) & 32767;
    h = ((h ^ (h >> 6)) * 21211) & 32767;
    return h ^ (h >> 8);
}

int cellTurn(int hash) { return hash & 7; }

// The cell of tile coordinates uv: their integer parts, as ints. int() of
// NaN or of a float past an int's range is undefined (in GLSL and in C++),
// so such a coordinate counts as cell 0: the hash needs only its low 15 bits.
ivec2 cellIndex(vec2 uv) {
    float fu = floor(uv.x);
    float fv = floor(uv.y);
    fu = pick(fu >= -1.0e9f && fu <= 1.0e9f, fu, 0.0f);
    fv = pick(fv >= -1.0e9f && fv <= 1.0e9f, fv, 0.0f);
    return ivec2(int(fu), int(fv));
}

vec2 cellShift(int hash) {
    return vec2(float((hash >> 3) & 7) * 0.125f, float((hash >> 6) & 7) * 0.125f);
}

// The cell's point f (its fractional tile coordinates, in [0, 1)) in the
// tile's frame, before the shift. 1 - f is exact for f >= 1/2 and rounds
// alike on both back ends below.
vec2 turnedUv(vec2 f, int turn) {
    vec2 g = pick((turn & 4) != 0, vec2(f.y, f.x), f);
    g.x = pick((turn & 1) != 0, 1.0f - g.x, g.x);
    g.y = pick((turn & 2) != 0, 1.0f - g.y, g.y);
    return g;
}

// A point of the cell that holds tile coordinates uv, in the tile's frame:
// its fractional part turned, then shifted by the cell's shift (tile units),
// which the later steps wrap.
vec2 cellPointInTile(vec2 uv, int turn, vec2 shift) {
    vec2 g = turnedUv(vec2(uv.x - floor(uv.x), uv.y - floor(uv.y)), turn);
    return vec2(g.x + shift.x, g.y + shift.y);
}

// A direction in the cell's local frame (T, B, N) in the tile's: the same
// swap and mirrors, no rounding.
vec3 turnedDirection(vec3 d, int turn) {
    vec3 e = pick((turn & 4) != 0, vec3(d.y, d.x, d.z), d);
    e.x = pick((turn & 1) != 0, -e.x, e.x);
    e.y = pick((turn & 2) != 0, -e.y, e.y);
    return e;
}

// The soil's curvature tensor (kTT, kTB, kBB) in the tile's frame: the swap
// exchanges kTT and kBB, a single mirror negates kTB.
vec3 turnedCurvature(vec3 k, int turn) {
    vec3 c = pick((turn & 4) != 0, vec3(k.z, k.y, k.x), k);
    bool oneMirror = ((turn ^ (turn >> 1)) & 1) != 0;
    c.y = pick(oneMirror, -c.y, c.y);
    return c;
}

// i in [-n, n]: GLSL leaves % of negative numbers undefined, so shift first.
int wrapTexel(int i, int n) { return (i + n) % n; }

// The four texels around uv and their bilinear weights, wrapping across tile
// edges so that neighbouring tiles blend without a seam (paper §3.3). With
// seam blending off: the nearest texel alone (weight 1).
struct TexelFootprint {
    ivec2 texel[8];
    float w[8];
    int count;  // texels the later steps fetch: 4, or 1 with seam blending off; twice that between
                // two pyramid levels (pyramidFootprint)
};

TexelFootprint texelFootprintOf(vec2 uv, int btfWidth, int btfHeight, int seamBlending) {
    float fu = uv.x - floor(uv.x);
    float fv = uv.y - floor(uv.y);
    float sx = fu * float(btfWidth) - 0.5f;
    float sy = fv * float(btfHeight) - 0.5f;
    float x0f = floor(sx);
    float y0f = floor(sy);
    float ax = sx - x0f;
    float ay = sy - y0f;
    if (seamBlending == 0) {
        x0f = floor(sx + 0.5f);
        y0f = floor(sy + 0.5f);
        ax = 0.0f;
        ay = 0.0f;
    }
    // x0f, y0f lie in [-1, size] for every finite uv; a non-finite uv reads
    // texel 0 rather than converting NaN to int (undefined in C++ and GLSL).
    int x0 = wrapTexel(int(pick(x0f >= -1.0f && x0f <= float(btfWidth), x0f, 0.0f)), btfWidth);
    int y0 = wrapTexel(int(pick(y0f >= -1.0f && y0f <= float(btfHeight), y0f, 0.0f)), btfHeight);
    int x1 = wrapTexel(x0 + 1, btfWidth);
    int y1 = wrapTexel(y0 + 1, btfHeight);
    TexelFootprint f;
    f.texel[0] = ivec2(x0, y0);
    f.texel[1] = ivec2(x1, y0);
    f.texel[2] = ivec2(x0, y1);
    f.texel[3] = ivec2(x1, y1);
    f.w[0] = (1.0f - ax) * (1.0f - ay);
    f.w[1] = ax * (1.0f - ay);
    f.w[2] = (1.0f - ax) * ay;
    f.w[3] = ax * ay;
    f.count = seamBlending != 0 ? 4 : 1;
    for (uniformInt k = 4; k < 8; ++k) {  // unused, but defined
        f.texel[k] = ivec2(0, 0);
        f.w[k] = 0.0f;
    }
    return f;
}
