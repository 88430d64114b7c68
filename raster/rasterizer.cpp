#include "raster/rasterizer.h"

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>

#include <tbb/parallel_for.h>
#include "base/denormals.h"
#include "base/error.h"
#include "base/interrupt.h"

namespace turf::raster {

namespace {

constexpr int kTile = 64;  // screen tile edge in pixels

// Guard band: window coordinates stay within this many pixels outside the
// viewport, so fixed-point edge arithmetic never overflows.
constexpr float kGuardPixels = 16384.0f;

std::int64_t floorDiv(std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
}
std::int64_t ceilDiv(std::int64_t a, std::int64_t b) {
    return -floorDiv(-a, b);
}

// Signed distances to the clip planes; >= 0 is inside.
struct ClipPlanes {
    float gx, gy;
    float distance(int plane, const glm::vec4& p) const {
        switch (plane) {
            case 0:
                return p.z + p.w;  // near
            case 1:
                return p.w - p.z;  // far
            case 2:
                return gx * p.w - p.x;  // guard band, right
            case 3:
                return gx * p.w + p.x;  // left
            case 4:
                return gy * p.w - p.y;  // top
            default:
                return gy * p.w + p.y;  // bottom
        }
    }
};

ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t, int n) {
    ClipVertex v;
    v.position = a.position + (b.position - a.position) * t;
    for (int i = 0; i < n; ++i) v.varyings[i] = a.varyings[i] + (b.varyings[i] - a.varyings[i]) * t;
    return v;
}

// A vertex as setup sees it: window coordinates, 1/w and the varyings.
struct WindowVertex {
    glm::vec3 window;
    float oow;
    const float* varyings;
};

WindowVertex windowVertex(const ClipVertex& v, int width, int height) {
    return {toWindow(v.position, width, height), 1.0f / v.position.w, v.varyings.data()};
}

void setupWindow(const WindowVertex* v[3], int n, int width, int height, int draw, bool clipped,
                 std::vector<SetupTriangle>& out) {
    float x[3], y[3], z[3], oow[3];
    std::int64_t X[3], Y[3];
    for (int i = 0; i < 3; ++i) {
        x[i] = v[i]->window.x;
        y[i] = v[i]->window.y;
        z[i] = v[i]->window.z;
        oow[i] = v[i]->oow;
        X[i] = snap(x[i]);
        Y[i] = snap(y[i]);
    }
    // Orientation from the unsnapped positions, as llvmpipe decides it; a
    // clockwise triangle is reordered to (v1, v0, v2). The fixed-point area of
    // the result must then be positive, else the triangle is dropped.
    const float det = (x[0] - x[2]) * (y[1] - y[2]) - (y[0] - y[2]) * (x[1] - x[2]);
    if (det == 0.0f || !std::isfinite(det)) return;
    int order[3] = {0, 1, 2};
    if (det > 0) std::swap(order[0], order[1]);
    {
        const int a = order[0], b = order[1], c = order[2];
        std::int64_t area = (X[a] - X[b]) * (Y[c] - Y[a]) - (X[c] - X[a]) * (Y[a] - Y[b]);
        if (area <= 0) return;
    }

    SetupTriangle t;
    t.draw = draw;
    t.clipped = clipped;
    std::int64_t minX = INT64_MAX, maxX = INT64_MIN, minY = INT64_MAX, maxY = INT64_MIN;
    for (int e = 0; e < 3; ++e) {
        int i = order[e], j = order[(e + 1) % 3];
        t.dcdx[e] = Y[i] - Y[j];
        t.dcdy[e] = X[i] - X[j];
        t.c[e] = t.dcdx[e] * X[i] - t.dcdy[e] * Y[i];
        // The fill rule: pixel centres on left and bottom edges are in.
        if (t.dcdx[e] < 0 || (t.dcdx[e] == 0 && t.dcdy[e] > 0)) t.c[e] += 1;
        minX = std::min(minX, X[i]);
        maxX = std::max(maxX, X[i]);
        minY = std::min(minY, Y[i]);
        maxY = std::max(maxY, Y[i]);
    }
    t.minX = int(std::max<std::int64_t>(0, ceilDiv(minX, 256)));
    t.maxX = int(std::min<std::int64_t>(width - 1, floorDiv(maxX, 256)));
    t.minY = int(std::max<std::int64_t>(0, ceilDiv(minY, 256)));
    t.maxY = int(std::min<std::int64_t>(height - 1, floorDiv(maxY, 256)));
    if (t.minX > t.maxX || t.minY > t.maxY) return;

    // Plane equations from the unsnapped positions, origin at the centre of
    // pixel (0, 0), exactly as llvmpipe's setup computes them.
    const int i0 = order[0], i1 = order[1], i2 = order[2];
    const float dx01 = x[i0] - x[i1], dy01 = y[i0] - y[i1];
    const float dx20 = x[i2] - x[i0], dy20 = y[i2] - y[i0];
    const float ooa = 1.0f / (dx01 * dy20 - dx20 * dy01);
    // The products with 1/area come first, once per triangle (as llvmpipe's
    // setup does): dadx = da01 (dy20 ooa) - da20 (dy01 ooa).
    const float dy20ooa = dy20 * ooa, dy01ooa = dy01 * ooa;
    const float dx20ooa = dx20 * ooa, dx01ooa = dx01 * ooa;
    t.numPlanes = n + 2;
    auto plane = [&](int k, float a0v, float a1v, float a2v) {
        float da01 = a0v - a1v, da20 = a2v - a0v;
        float dadx = da01 * dy20ooa - da20 * dy01ooa;
        float dady = da20 * dx01ooa - da01 * dx20ooa;
        t.dadx[k] = dadx;
        t.dady[k] = dady;
        t.a0[k] = a0v - (dadx * (x[i0] - 0.5f) + dady * (y[i0] - 0.5f));
    };
    // Perspective-correct varyings: attribute / w is linear in screen space.
    for (int k = 0; k < n; ++k)
        plane(k, v[i0]->varyings[k] * oow[i0], v[i1]->varyings[k] * oow[i1], v[i2]->varyings[k] * oow[i2]);
    plane(n, oow[i0], oow[i1], oow[i2]);
    plane(n + 1, z[i0], z[i1], z[i2]);
    out.push_back(t);
}

void setupClipped(const ClipVertex* c[3], int n, int width, int height, int draw, bool clipped,
                  std::vector<SetupTriangle>& out) {
    const WindowVertex w[3] = {windowVertex(*c[0], width, height), windowVertex(*c[1], width, height),
                               windowVertex(*c[2], width, height)};
    const WindowVertex* v[3] = {&w[0], &w[1], &w[2]};
    setupWindow(v, n, width, height, draw, clipped, out);
}

// ---- llvmpipe's clipper (ClipMode::Llvmpipe): Mesa's draw module clips
// every triangle with a vertex outside the view volume before llvmpipe's
// setup sees it. Reproduced operation for operation: the vertex stage's clip
// mask, the planes in ascending order, the choice of which end of an edge
// the interpolation starts from (the nearer the plane), the C code's viewport transform of a new
// vertex (no multiply-add: it is not LLVM's), and the fan the polygon is
// sent as (provoking vertex last, GL's default).

// The view volume's planes as draw's dot products take them: inside when
// dot(clip, plane) >= 0 (x <= w, x >= -w, y <= w, y >= -w, z >= -w, z <= w).
constexpr float kVolumePlanes[6][4] = {{-1, 0, 0, 1}, {1, 0, 0, 1}, {0, -1, 0, 1},
                                       {0, 1, 0, 1},  {0, 0, 1, 1}, {0, 0, -1, 1}};

float planeDistance(const glm::vec4& p, int plane) {
    const float* q = kVolumePlanes[plane];
    return p.x * q[0] + p.y * q[1] + p.z * q[2] + p.w * q[3];
}

// The vertex stage's mask: bit i when the vertex is outside plane i, by the
// comparisons draw's generated code makes.
unsigned clipMask(const glm::vec4& p) {
    unsigned m = 0;
    m |= unsigned(p.x > p.w) << 0;
    m |= unsigned(0.0f > p.x + p.w) << 1;
    m |= unsigned(p.y > p.w) << 2;
    m |= unsigned(0.0f > p.y + p.w) << 3;
    m |= unsigned(0.0f > p.z + p.w) << 4;
    m |= unsigned(p.z > p.w) << 5;
    return m;
}

struct PolyVertex {
    glm::vec4 clip;
    WindowVertex w;
    std::array<float, kMaxVaryings> varyings;
};

// A vertex on the edge from `out` toward `in`: out + t (in - out), in clip
// space and for every (perspective) varying; then the divide and viewport.
PolyVertex interpolate(float t, const PolyVertex& out, const PolyVertex& in, int n, int width, int height) {
    PolyVertex v;
    for (int k = 0; k < 4; ++k) v.clip[k] = out.clip[k] + t * (in.clip[k] - out.clip[k]);
    for (int k = 0; k < n; ++k) v.varyings[k] = out.varyings[k] + t * (in.varyings[k] - out.varyings[k]);
    const float oow = 1.0f / v.clip.w;
    const float hw = float(width) * 0.5f, hh = float(height) * 0.5f;
    v.w.window = {v.clip.x * oow * hw + hw, v.clip.y * oow * hh + hh, v.clip.z * oow * 0.5f + 0.5f};
    v.w.oow = oow;
    return v;
}

void setupLlvmpipeClipped(const ClipVertex* in[3], int n, int width, int height, int draw,
                          std::vector<SetupTriangle>& out) {
    const unsigned m0 = clipMask(in[0]->position), m1 = clipMask(in[1]->position),
                   m2 = clipMask(in[2]->position);
    if ((m0 | m1 | m2) == 0) return setupClipped(in, n, width, height, draw, false, out);
    if ((m0 & m1 & m2) != 0) return;  // wholly outside one plane
    std::vector<PolyVertex> poly, next;
    for (int i = 0; i < 3; ++i) {
        PolyVertex v{in[i]->position, windowVertex(*in[i], width, height), in[i]->varyings};
        poly.push_back(v);
    }
    unsigned mask = m0 | m1 | m2;
    while (mask && poly.size() >= 3) {
        const int plane = std::countr_zero(mask);
        mask &= mask - 1;
        next.clear();
        const std::size_t count = poly.size();
        std::size_t prev = 0;
        float dpPrev = planeDistance(poly[0].clip, plane);
        if (!std::isfinite(dpPrev)) return;  // a NaN or infinite distance drops the triangle
        for (std::size_t i = 1; i <= count; ++i) {
            const std::size_t cur = i % count;
            const float dp = planeDistance(poly[cur].clip, plane);
            if (!std::isfinite(dp)) return;
            bool crosses;
            if (dpPrev >= 0.0f) {
                next.push_back(poly[prev]);
                crosses = dp < 0.0f;
            } else {
                crosses = !(dp < 0.0f);
            }
            if (crosses) {
                // Interpolate from the end nearer the plane (t < 1/2), as
                // draw does; the choice decides the new vertex's bits.
                const float denom = dp - dpPrev;
                if (dp < 0.0f) {
                    if (-dp < dpPrev)
                        next.push_back(interpolate(dp / denom, poly[cur], poly[prev], n, width, height));
                    else
                        next.push_back(interpolate(-dpPrev / denom, poly[prev], poly[cur], n, width, height));
                } else {
                    if (-dpPrev < dp)
                        next.push_back(interpolate(-dpPrev / denom, poly[prev], poly[cur], n, width, height));
                    else
                        next.push_back(interpolate(dp / denom, poly[cur], poly[prev], n, width, height));
                }
            }
            prev = cur;
            dpPrev = dp;
        }
        std::swap(poly, next);
    }
    if (poly.size() < 3) return;
    for (PolyVertex& v : poly) v.w.varyings = v.varyings.data();
    // The fan with the provoking vertex (the polygon's first) last.
    for (std::size_t i = 2; i < poly.size(); ++i) {
        const WindowVertex* tri[3] = {&poly[i - 1].w, &poly[i].w, &poly[0].w};
        setupWindow(tri, n, width, height, draw, true, out);
    }
}

}  // namespace

glm::vec3 toWindow(glm::vec4 clip, int width, int height) {
    float oow = 1.0f / clip.w;
    float hw = float(width) * 0.5f, hh = float(height) * 0.5f;
    // llvmpipe's viewport transform is a multiply-add that LLVM fuses on a
    // CPU with FMA (docs/design.md §8): std::fma reproduces it exactly.
    return {std::fma(clip.x * oow, hw, hw), std::fma(clip.y * oow, hh, hh),
            std::fma(clip.z * oow, 0.5f, 0.5f)};
}

std::int64_t snap(float w) {
    return std::int64_t(std::nearbyint((w - 0.5f) * 256.0f));
}

void setupTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int n, int width,
                   int height, int draw, std::vector<SetupTriangle>& out, ClipMode mode) {
    if (mode == ClipMode::Llvmpipe) {
        const ClipVertex* in[3] = {&v0, &v1, &v2};
        return setupLlvmpipeClipped(in, n, width, height, draw, out);
    }
    ClipPlanes planes{1.0f + kGuardPixels / (float(width) * 0.5f),
                      1.0f + kGuardPixels / (float(height) * 0.5f)};
    const ClipVertex* in[3] = {&v0, &v1, &v2};
    bool inside = true;
    for (const ClipVertex* v : in) {
        if (!(v->position.w > 0)) inside = false;
        for (int p = 0; p < 6; ++p)
            if (!(planes.distance(p, v->position) >= 0)) inside = false;
    }
    if (inside) {
        // llvmpipe clips every triangle with a vertex outside the clip volume
        // (no guard band for float targets); the oracle does not need to, but
        // marks them, because their varyings cannot match llvmpipe's bits.
        bool outsideVolume = false;
        for (const ClipVertex* v : in) {
            const glm::vec4& p = v->position;
            outsideVolume |= std::abs(p.x) > p.w || std::abs(p.y) > p.w || std::abs(p.z) > p.w;
        }
        setupClipped(in, n, width, height, draw, outsideVolume, out);
        return;
    }
    // Sutherland-Hodgman against near, far and the guard band; never dropped
    // or wrapped, however the triangle crosses the planes.
    std::vector<ClipVertex> poly{v0, v1, v2}, next;
    for (int p = 0; p < 6 && !poly.empty(); ++p) {
        next.clear();
        for (std::size_t i = 0; i < poly.size(); ++i) {
            const ClipVertex& a = poly[i];
            const ClipVertex& b = poly[(i + 1) % poly.size()];
            float da = planes.distance(p, a.position), db = planes.distance(p, b.position);
            if (!std::isfinite(da) || !std::isfinite(db)) continue;
            if (da >= 0) next.push_back(a);
            if ((da >= 0) != (db >= 0)) next.push_back(lerp(a, b, da / (da - db), n));
        }
        std::swap(poly, next);
    }
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        const ClipVertex* tri[3] = {&poly[0], &poly[i], &poly[i + 1]};
        if (!(tri[0]->position.w > 0 && tri[1]->position.w > 0 && tri[2]->position.w > 0)) continue;
        setupClipped(tri, n, width, height, draw, true, out);
    }
}

namespace {

// ---- The named levels of a frame: setup -> binning -> per tile -> per fragment.

// Setup in parallel over chunks of triangles; the chunks' results are joined
// in submission order, so the triangle list (and every tie the depth test
// breaks by order) is the serial one on any thread count.
std::vector<SetupTriangle> setupTriangles(const std::vector<Draw>& draws, int W, int H,
                                          std::uint64_t& submitted, ClipMode mode) {
    struct Chunk {
        int draw;
        std::size_t first, last;  // triangle indices [first, last)
        std::vector<SetupTriangle> out;
    };
    constexpr std::size_t kChunk = 2048;
    std::vector<Chunk> chunks;
    for (int d = 0; d < int(draws.size()); ++d) {
        const Draw& dr = draws[d];
        TURF_CHECK(dr.numVaryings <= kMaxVaryings, "too many varyings");
        TURF_CHECK(dr.indices.size() % 3 == 0, "index count is not a multiple of 3");
        const std::size_t n = dr.indices.size() / 3;
        submitted += n;
        for (std::size_t f = 0; f < n; f += kChunk) chunks.push_back({d, f, std::min(n, f + kChunk), {}});
    }
    tbb::parallel_for(std::size_t(0), chunks.size(), [&](std::size_t c) {
        DenormalsFlushed workerDenormals;
        Chunk& ch = chunks[c];
        const Draw& dr = draws[ch.draw];
        for (std::size_t t = ch.first; t < ch.last; ++t) {
            const std::size_t before = ch.out.size();
            setupTriangle(dr.vertices[dr.indices[3 * t]], dr.vertices[dr.indices[3 * t + 1]],
                          dr.vertices[dr.indices[3 * t + 2]], dr.numVaryings, W, H, ch.draw, ch.out, mode);
            for (std::size_t k = before; k < ch.out.size(); ++k) ch.out[k].source = std::int32_t(t);
        }
    });
    std::size_t total = 0;
    for (const Chunk& ch : chunks) total += ch.out.size();
    std::vector<SetupTriangle> tris;
    tris.reserve(total);
    for (Chunk& ch : chunks) {
        tris.insert(tris.end(), ch.out.begin(), ch.out.end());
        std::vector<SetupTriangle>().swap(ch.out);
    }
    return tris;
}

// Binning: each screen tile lists the triangles whose bounds touch it, in
// submission order.
std::vector<std::vector<std::uint32_t>> binTriangles(const std::vector<SetupTriangle>& tris, int tilesX,
                                                     int tilesY) {
    std::vector<std::vector<std::uint32_t>> bins(std::size_t(tilesX) * tilesY);
    for (std::uint32_t t = 0; t < tris.size(); ++t) {
        const SetupTriangle& s = tris[t];
        for (int ty = s.minY / kTile; ty <= s.maxY / kTile; ++ty)
            for (int tx = s.minX / kTile; tx <= s.maxX / kTile; ++tx)
                bins[std::size_t(ty) * tilesX + tx].push_back(t);
    }
    return bins;
}

// What one tile's work counts.
struct TileCounts {
    std::uint64_t shaded = 0, rejected = 0;
    std::vector<std::uint64_t> perDraw;
};

// Fragments of one draw that passed early depth rejection, waiting to be
// shaded together (FragmentProgram::shadeGroup), from one triangle or from
// several of the tile's in a row. They lie at distinct pixels: a fragment
// at a pixel the group already holds first sends the group on. So each
// pixel still sees its fragments tested and written in submission order,
// and shading them in a group gives the bits of one at a time.
struct FragmentGroup {
    std::array<FragmentContext, kFragmentGroup> f;
    std::array<std::array<float, kMaxVaryings>, kFragmentGroup> var;
    std::array<std::size_t, kFragmentGroup> pix;
    std::array<std::uint32_t, kFragmentGroup> tri;  // the fragment's triangle (index into the setup list)
    const Draw* draw = nullptr;
    int n = 0;
    // The tile's pixels the group holds, one bit each (kTile x kTile).
    std::array<std::uint64_t, kTile * kTile / 64> held{};
    static int bit(int px, int py) { return (py % kTile) * kTile + px % kTile; }
    bool holds(int px, int py) const {
        const int b = bit(px, py);
        return (held[std::size_t(b / 64)] >> (b % 64)) & 1u;
    }
};

// Per fragment: interpolation at the pixel centre (llvmpipe's fused
// multiply-adds) and early depth rejection where the program leaves depth
// alone; a fragment that goes on joins the group.
void startFragment(const Framebuffer& fb, const SetupTriangle& s, std::uint32_t ti, const Draw& dr, int px,
                   int py, TileCounts& counts, FragmentGroup& g) {
    const int n = dr.numVaryings;
    const bool early = !dr.program->writesDepth();
    const float fx = float(px), fy = float(py);
    auto interp = [&](int k) { return std::fma(s.dady[k], fy, std::fma(s.dadx[k], fx, s.a0[k])); };
    float z = std::clamp(interp(n + 1), 0.0f, 1.0f);
    const std::size_t pix = fb.index(px, py);
    if (early && !(z < fb.depth[pix])) {
        ++counts.rejected;
        return;
    }
    std::array<float, kMaxVaryings>& var = g.var[std::size_t(g.n)];
    float w = 1.0f / interp(n);
    for (int k = 0; k < n; ++k) var[k] = interp(k) * w;
    FragmentContext& f = g.f[std::size_t(g.n)];
    f = FragmentContext{};
    f.x = px;
    f.y = py;
    f.fragCoordZ = z;
    f.varyings = var.data();
    g.pix[std::size_t(g.n)] = pix;
    g.tri[std::size_t(g.n)] = ti;
    g.draw = &dr;
    const int b = FragmentGroup::bit(px, py);
    g.held[std::size_t(b / 64)] |= std::uint64_t(1) << (b % 64);
    ++g.n;
    ++counts.shaded;
    ++counts.perDraw[s.draw];
}

// The group's fragment program, then per fragment in order the depth test
// and the writes.
void finishGroup(Framebuffer& fb, const std::vector<SetupTriangle>& tris, FragmentGroup& g,
                 CoverageIds* coverage) {
    if (g.n == 0) return;
    const Draw& dr = *g.draw;
    bool keep[kFragmentGroup];
    dr.program->shadeGroup(g.f.data(), g.n, keep);
    const bool early = !dr.program->writesDepth();
    const int n = dr.numVaryings;
    for (int i = 0; i < g.n; ++i) {
        const FragmentContext& f = g.f[std::size_t(i)];
        const int b = FragmentGroup::bit(f.x, f.y);
        g.held[std::size_t(b / 64)] &= ~(std::uint64_t(1) << (b % 64));
        if (!keep[i]) continue;
        const std::size_t pix = g.pix[std::size_t(i)];
        float depth = early ? f.fragCoordZ : std::clamp(f.fragDepth, 0.0f, 1.0f);
        if (!(depth < fb.depth[pix])) continue;
        if (!fb.color.empty()) fb.color[pix] = f.fragColor;
        fb.depth[pix] = depth;
        if (dr.capture && fb.captureStride > 0) {
            float* c = &fb.capture[pix * fb.captureStride];
            for (int k = 0; k < n && k + 1 < fb.captureStride; ++k) c[k] = f.varyings[k];
            c[fb.captureStride - 1] = f.fragCoordZ;
        }
        if (coverage) {
            const std::uint32_t ti = g.tri[std::size_t(i)];
            const SetupTriangle& s = tris[ti];
            coverage->triangle[pix] = std::int32_t(ti);
            coverage->clipped[pix] = s.clipped;
            coverage->source[pix] = s.source;
            coverage->draw[pix] = std::int16_t(s.draw);
        }
    }
    g.n = 0;
}

// Per tile: the tile's triangles in submission order, each over the pixels
// of the tile it covers, in groups of up to kFragmentGroup fragments of one
// draw. A tile's pixels belong to it alone, so tiles run in parallel and
// every pixel sees its fragments in the serial order.
void shadeTile(Framebuffer& fb, const std::vector<Draw>& draws, const std::vector<SetupTriangle>& tris,
               const std::vector<std::uint32_t>& bin, int tx0, int ty0, TileCounts& counts,
               CoverageIds* coverage) {
    const int tx1 = std::min(tx0 + kTile, fb.width) - 1, ty1 = std::min(ty0 + kTile, fb.height) - 1;
    FragmentGroup g;
    for (std::uint32_t ti : bin) {
        const SetupTriangle& s = tris[ti];
        const Draw& dr = draws[s.draw];
        if (g.n > 0 && g.draw != &dr) finishGroup(fb, tris, g, coverage);
        for (int py = std::max(s.minY, ty0); py <= std::min(s.maxY, ty1); ++py)
            for (int px = std::max(s.minX, tx0); px <= std::min(s.maxX, tx1); ++px)
                if (s.covers(px, py)) {
                    // An earlier fragment here must be tested and written first.
                    if (g.holds(px, py)) finishGroup(fb, tris, g, coverage);
                    startFragment(fb, s, ti, dr, px, py, counts, g);
                    if (g.n == kFragmentGroup) finishGroup(fb, tris, g, coverage);
                }
    }
    finishGroup(fb, tris, g, coverage);
}

}  // namespace

void rasterize(Framebuffer& fb, const std::vector<Draw>& draws, RasterStats* stats, CoverageIds* coverage,
               ClipMode mode) {
    DenormalsFlushed denormals;  // FTZ | DAZ, as llvmpipe
    const int W = fb.width, H = fb.height;
    std::uint64_t submitted = 0;
    const std::vector<SetupTriangle> tris = setupTriangles(draws, W, H, submitted, mode);
    const int tilesX = (W + kTile - 1) / kTile, tilesY = (H + kTile - 1) / kTile;
    const auto bins = binTriangles(tris, tilesX, tilesY);
    if (coverage) {
        coverage->triangle.assign(std::size_t(W) * H, -1);
        coverage->source.assign(std::size_t(W) * H, -1);
        coverage->clipped.assign(std::size_t(W) * H, 0);
        coverage->draw.assign(std::size_t(W) * H, -1);
    }
    std::atomic<std::uint64_t> shaded{0}, rejected{0};
    std::vector<std::atomic<std::uint64_t>> perDraw(draws.size());
    tbb::parallel_for(0, tilesX * tilesY, [&](int tile) {
        if (interruptRequested()) return;  // the frame is thrown away below
        DenormalsFlushed workerDenormals;
        TileCounts counts;
        counts.perDraw.assign(draws.size(), 0);
        shadeTile(fb, draws, tris, bins[tile], (tile % tilesX) * kTile, (tile / tilesX) * kTile, counts,
                  coverage);
        shaded += counts.shaded;
        rejected += counts.rejected;
        for (std::size_t d = 0; d < draws.size(); ++d) perDraw[d] += counts.perDraw[d];
    });
    throwIfInterrupted();
    if (stats) {
        stats->triangles += submitted;
        std::uint64_t clipped = 0;
        for (const auto& t : tris) clipped += t.clipped;
        stats->clippedTriangles += clipped;
        stats->fragmentsShaded += shaded;
        stats->fragmentsEarlyRejected += rejected;
        stats->shadedPerDraw.resize(std::max(stats->shadedPerDraw.size(), draws.size()), 0);
        for (std::size_t d = 0; d < draws.size(); ++d) stats->shadedPerDraw[d] += perDraw[d];
    }
}

}  // namespace turf::raster
