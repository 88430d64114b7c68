#include "truth/ground_truth.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <unistd.h>

#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "bake/light_path.h"
#include "bake/tile.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "base/measure.h"
#include "base/progress.h"
#include "btf/tile_turn.h"

namespace turf {

namespace {

// The terrain as a height field over (x, y): which triangle lies under a
// point, and the position and normal interpolated there, linearly, as the
// rasterizer interpolates the proxy's attributes.
class TerrainSurface {
public:
    explicit TerrainSurface(const Mesh& m) : m_(m) {
        TURF_CHECK(m.triangleCount() > 0, "the terrain has no triangles");
        lo_ = hi_ = glm::vec2(m.positions[0]);
        for (const glm::vec3& p : m.positions) {
            lo_ = glm::min(lo_, glm::vec2(p));
            hi_ = glm::max(hi_, glm::vec2(p));
        }
        n_ = std::clamp(int(std::sqrt(double(m.triangleCount()) / 2)), 1, 1024);
        cells_.resize(std::size_t(n_) * n_);
        for (std::uint32_t t = 0; t < m.triangleCount(); ++t) {
            glm::vec2 a = corner(t, 0), b = corner(t, 1), c = corner(t, 2);
            glm::ivec2 c0 = cell(glm::min(a, glm::min(b, c))), c1 = cell(glm::max(a, glm::max(b, c)));
            for (int j = c0.y; j <= c1.y; ++j)
                for (int i = c0.x; i <= c1.x; ++i) cells_[std::size_t(j) * n_ + i].push_back(t);
        }
    }
    glm::vec2 lo() const { return lo_; }
    glm::vec2 hi() const { return hi_; }

    // False where no triangle lies under (x, y).
    bool locate(glm::vec2 q, glm::vec3& position, glm::vec3& normal) const {
        if (!(q.x >= lo_.x && q.y >= lo_.y && q.x <= hi_.x && q.y <= hi_.y)) return false;  // NaN too
        glm::ivec2 c = cell(q);
        for (std::uint32_t t : cells_[std::size_t(c.y) * n_ + c.x]) {
            glm::vec2 a = corner(t, 0), b = corner(t, 1), d = corner(t, 2);
            float det = (b.x - a.x) * (d.y - a.y) - (d.x - a.x) * (b.y - a.y);
            if (std::abs(det) < 1e-20f) continue;  // vertical in plan view
            float w1 = ((q.x - a.x) * (d.y - a.y) - (d.x - a.x) * (q.y - a.y)) / det;
            float w2 = ((b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y)) / det;
            float w0 = 1 - w1 - w2;
            const float eps = -1e-5f;
            if (w0 < eps || w1 < eps || w2 < eps) continue;
            const std::uint32_t* v = &m_.indices[3 * t];
            position = m_.positions[v[0]] * w0 + m_.positions[v[1]] * w1 + m_.positions[v[2]] * w2;
            normal = glm::normalize(m_.normals[v[0]] * w0 + m_.normals[v[1]] * w1 + m_.normals[v[2]] * w2);
            return true;
        }
        return false;
    }

private:
    glm::vec2 corner(std::uint32_t t, int k) const { return glm::vec2(m_.positions[m_.indices[3 * t + k]]); }
    glm::ivec2 cell(glm::vec2 p) const {
        glm::vec2 f = (p - lo_) / glm::max(hi_ - lo_, glm::vec2(1e-6f)) * float(n_);
        return glm::clamp(glm::ivec2(glm::floor(f)), glm::ivec2(0), glm::ivec2(n_ - 1));
    }

    const Mesh& m_;
    glm::vec2 lo_, hi_;
    int n_ = 1;
    std::vector<std::vector<std::uint32_t>> cells_;
};

// Every blade of the field, in tile units (metres / tile size), so that the
// light path's offsets mean the same as in the bake.
struct FieldBlades {
    std::vector<glm::vec3> vertices;
    std::vector<std::array<unsigned, 3>> triangles;
    std::vector<std::uint32_t> triangleBlade;  // blade of the tile (its albedo)
    std::uint64_t blades = 0;
};

// The tiles of the field the truth plants: every tile over the terrain whose
// blades the camera can see, or that can shadow or light what it sees.
// A tile is culled when its box — the tile square and the blade layer over
// the terrain beneath it, grown by `margin` — lies wholly outside one plane
// of the view frustum (the far plane is the distance cull). The margin keeps
// the blades just outside the view that cast sun shadows into it (a blade
// shadows at most layer height x cot(sun elevation) away) and the nearest
// bounce light; farther blades outside the view are left out, so bounce
// rays that leave the view meet the soil instead: that is the approximation.
//
// Where the terrain is level (a plane, or a level part of a mesh), every
// tile is the same blades shifted: blocks of kBlock x kBlock such tiles are
// one instanced Embree scene, placed by translation alone (exact: the same
// surface, the normals unchanged), so a meadow of any size costs one block
// of triangles. Tiles on slopes, curves or the terrain's edge are planted
// blade by blade, bent into the terrain's frame. With turned tiling
// (grass.tiling) each cell shows the tile under its own turn and shift
// (btf/tile_turn.h), so a level cell is instead one instance of the tile
// planted under that cell's turn and shift, one scene per variant the
// field uses (8 turns x 8 x 8 shifts at most).
constexpr int kBlock = 8;
constexpr int kCellVariants = 8 * 64;

int variantOf(const CellTiling& c) {
    return c.turn * 64 + int(c.shift.x * 8.0f) * 8 + int(c.shift.y * 8.0f);
}

struct FieldPlan {
    std::vector<glm::ivec2> tiles;  // planted blade by blade, in row order
    std::vector<glm::vec3> blocks;  // instanced blocks: first tile (i, j) and the level height (metres)
    std::vector<glm::vec3> cells;   // instanced cells of turned tiling: tile (i, j) and the level height
    std::vector<bool> variantUsed = std::vector<bool>(kCellVariants, false);
    std::uint64_t variants = 0;  // variants the cells use, one planted tile each
    std::uint64_t tilesOverTerrain = 0, tilesInBlocks = 0;
    std::uint64_t bladesPerTile = 0, trianglesPerTile = 0, verticesPerTile = 0;
    std::uint64_t blades() const { return (tiles.size() + tilesInBlocks) * bladesPerTile; }
    // Triangles in memory: the explicit tiles, one block (shared by every
    // instance) and one tile per cell variant.
    std::uint64_t storedTriangles() const {
        return (tiles.size() + (blocks.empty() ? 0 : std::uint64_t(kBlock) * kBlock) + variants) *
               trianglesPerTile;
    }
    // Resident bytes: kTruthBytesPerTriangle per stored triangle (arrays and
    // BVH) and about 256 bytes per instance.
    std::uint64_t bytes() const {
        return storedTriangles() * kTruthBytesPerTriangle + (blocks.size() + cells.size()) * 256;
    }
};

// The tiles a truth examines one by one, at most: planning costs about
// 0.1 us a tile here, so this bounds it to a few seconds. Past it the truth
// is refused at once, with the estimate and what to change.
constexpr double kMaxPlannedTiles = double(1 << 24);

// Tile indices [lo, hi] along one axis, as 64-bit integers checked before
// the conversion (a float index out of range is undefined behaviour).
struct TileSpan {
    std::int64_t lo = 0, hi = -1;
    double count() const { return hi >= lo ? double(hi - lo + 1) : 0.0; }
};

// Indices stay within 2^24, where a float (the planted blades' positions)
// still holds every whole tile.
TileSpan tileSpan(double from, double to, double T) {
    const double lo = std::floor(from / T), hi = std::ceil(to / T) - 1;
    constexpr double kLimit = 0x1p24;
    if (!(std::abs(lo) < kLimit && std::abs(hi) < kLimit)) {
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "the terrain reaches %g m from the origin, more than 2^24 tiles of %g m: raise "
                      "grass.tile_size or bring the terrain nearer the origin",
                      std::max(std::abs(from), std::abs(to)), T);
        throw InputError("truth", "grass.tile_size", buf);
    }
    return {std::int64_t(lo), std::int64_t(hi)};
}

// The box in plan view (x, y) of the view frustum's part in the slab
// zLo <= z <= zHi: the frustum's corners inside the slab and its twelve
// edges' crossings of the slab's planes are the vertices of that part.
// False when the frustum misses the slab.
bool frustumFootprint(const glm::mat4& viewProjection, double zLo, double zHi, glm::dvec2& lo,
                      glm::dvec2& hi) {
    const glm::dmat4 inv = glm::inverse(glm::dmat4(viewProjection));
    glm::dvec3 corner[8];
    for (int c = 0; c < 8; ++c) {
        const glm::dvec4 p = inv * glm::dvec4(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1, 1);
        corner[c] = glm::dvec3(p) / p.w;
    }
    lo = glm::dvec2(std::numeric_limits<double>::infinity());
    hi = -lo;
    auto add = [&](glm::dvec3 p) {
        lo = glm::min(lo, glm::dvec2(p));
        hi = glm::max(hi, glm::dvec2(p));
    };
    for (const glm::dvec3& p : corner)
        if (p.z >= zLo && p.z <= zHi) add(p);
    for (int a = 0; a < 8; ++a)
        for (int bit = 1; bit < 8; bit <<= 1) {
            if (a & bit) continue;
            const glm::dvec3 p = corner[a], q = corner[a | bit];
            for (double z : {zLo, zHi})
                if ((p.z - z) * (q.z - z) < 0) add(p + (q - p) * ((z - p.z) / (q.z - p.z)));
        }
    return lo.x <= hi.x && std::isfinite(lo.x) && std::isfinite(hi.x) && std::isfinite(lo.y) &&
           std::isfinite(hi.y);
}

// Whether a box may be in view: false only where one plane of the view
// frustum leaves all eight corners outside (conservative).
bool boxMayBeInView(const glm::mat4& vp, glm::vec3 lo, glm::vec3 hi) {
    int outside[6] = {0, 0, 0, 0, 0, 0};
    for (int c = 0; c < 8; ++c) {
        const glm::vec4 v =
            vp * glm::vec4(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z, 1.0f);
        outside[0] += (v.x < -v.w);
        outside[1] += (v.x > v.w);
        outside[2] += (v.y < -v.w);
        outside[3] += (v.y > v.w);
        outside[4] += (v.z < -v.w);
        outside[5] += (v.z > v.w);
    }
    return std::find(std::begin(outside), std::end(outside), 8) == std::end(outside);
}

// The terrain's height range beneath tile (i, j): its corners and centre;
// the whole terrain's range where all of them miss a non-rectangular mesh.
glm::vec2 tileHeights(const TerrainSurface& surface, std::int64_t i, std::int64_t j, float T, float terrainLo,
                      float terrainHi) {
    float zlo = std::numeric_limits<float>::infinity(), zhi = -zlo;
    for (glm::vec2 c : {glm::vec2(0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(1), glm::vec2(0.5f)}) {
        glm::vec3 p, n;
        const glm::vec2 q = (glm::vec2(float(i), float(j)) + c) * T;
        if (surface.locate(q, p, n) || surface.locate(glm::clamp(q, surface.lo(), surface.hi()), p, n))
            zlo = std::min(zlo, p.z), zhi = std::max(zhi, p.z);
    }
    return zlo <= zhi ? glm::vec2(zlo, zhi) : glm::vec2(terrainLo, terrainHi);
}

// More tiles to examine than kMaxPlannedTiles: refused at once, with the
// estimate and what to change.
[[noreturn]] void refuseToPlan(const TileSpan& x, const TileSpan& y, float T, std::uint64_t bladesPerTile,
                               bool cull) {
    const double examined = x.count() * y.count();
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "the truth would examine %.3g tiles of %g m (%s %.4g x %.4g m, about %.3g blades); "
                  "turf truth plans at most %.3g: %s",
                  examined, double(T), cull ? "the view's footprint," : "the whole terrain,",
                  x.count() * double(T), y.count() * double(T), examined * double(bladesPerTile),
                  kMaxPlannedTiles,
                  cull ? "bring camera.far nearer, raise grass.tile_size, or shrink the terrain"
                       : "leave out --no-cull, raise grass.tile_size, or shrink the terrain");
    throw InputError("truth", "the field", buf);
}

FieldPlan planField(const TileMesh& tile, const TerrainSurface& surface, const Frame& frame, bool cull,
                    bool instance, bool turned) {
    FieldPlan plan;
    std::vector<bool> bladeUsed(tile.blades.size(), false);
    for (unsigned t = 0; t < tile.triangles.size(); ++t) bladeUsed[tile.triangleBlade[t]] = true;
    plan.bladesPerTile = std::uint64_t(std::count(bladeUsed.begin(), bladeUsed.end(), true));
    plan.trianglesPerTile = tile.triangles.size();
    plan.verticesPerTile = tile.vertices.size();
    const float T = frame.scene.grass.tileSize, h = frame.layerHeight;
    const glm::vec3 sun = glm::normalize(frame.scene.sunDirection);
    const float sinElevation = std::max(sun.z, 0.05f);
    const float cotElevation = std::sqrt(std::max(0.0f, 1.0f - sinElevation * sinElevation)) / sinElevation;
    const float margin = T + h * std::min(cotElevation, 20.0f);
    const glm::mat4 vp = frame.scene.camera.viewProjection();
    // The terrain's height range: the box of a tile whose samples all miss a
    // non-rectangular mesh.
    float terrainLo = std::numeric_limits<float>::infinity(), terrainHi = -terrainLo;
    for (const glm::vec3& p : frame.geometry.soil.positions)
        terrainLo = std::min(terrainLo, p.z), terrainHi = std::max(terrainHi, p.z);
    const glm::vec2 lo = surface.lo(), hi = surface.hi();
    // Every tile whose open square meets the terrain's extent, counted (a
    // tile that only touches its edge roots no blade).
    const TileSpan overX = tileSpan(double(lo.x), double(hi.x), double(T)),
                   overY = tileSpan(double(lo.y), double(hi.y), double(T));
    plan.tilesOverTerrain = std::uint64_t(std::min(overX.count() * overY.count(), 0x1p63));
    // The tiles examined: those over the terrain, and with culling only
    // those under the frustum's footprint in the blade layer's slab, grown
    // by two boxes of the cull test below. Every tile box that meets the
    // frustum is among them; a box the per-plane test keeps though it
    // misses the frustum (near its edges) may not be, which plants fewer
    // unseen tiles than before and changes no visible blade.
    glm::dvec2 from(lo), to(hi);
    if (cull) {
        glm::dvec2 flo, fhi;
        const double zLo = double(terrainLo) - double(margin),
                     zHi = double(terrainHi) + double(h) + double(margin);
        if (!frustumFootprint(vp, zLo, zHi, flo, fhi)) return plan;
        const double grow = 2.0 * (double(T) + 2.0 * double(margin) + (zHi - zLo));
        from = glm::max(from, flo - grow);
        to = glm::min(to, fhi + grow);
        if (!(from.x < to.x && from.y < to.y)) return plan;
    }
    const TileSpan spanX = tileSpan(from.x, to.x, double(T)), spanY = tileSpan(from.y, to.y, double(T));
    const double examined = spanX.count() * spanY.count();
    if (examined > kMaxPlannedTiles) refuseToPlan(spanX, spanY, T, plan.bladesPerTile, cull);
    // Tiles in whole blocks, aligned to multiples of kBlock (floor division).
    auto blockOf = [](std::int64_t i) { return i >= 0 ? i / kBlock : -((-i + kBlock - 1) / kBlock); };
    const std::int64_t b0x = blockOf(spanX.lo), b1x = blockOf(spanX.hi), b0y = blockOf(spanY.lo),
                       b1y = blockOf(spanY.hi);
    struct TileInfo {
        bool over = false, level = false, visible = false;
        float z = 0;
    };
    std::vector<TileInfo> info(std::size_t(kBlock) * kBlock);
    // Only a plane is level everywhere; a mesh may hide a bump between any
    // samples, so its tiles are always planted blade by blade.
    const bool plane = frame.scene.terrain.kind == "plane";
    for (std::int64_t bj = b0y; bj <= b1y; ++bj) {
        throwIfInterrupted();  // a row of blocks takes milliseconds
        for (std::int64_t bi = b0x; bi <= b1x; ++bi) {
            bool blockLevel = true, blockVisible = false;
            int over = 0;
            for (int k = 0; k < kBlock * kBlock; ++k) {
                const std::int64_t i = bi * kBlock + k % kBlock, j = bj * kBlock + k / kBlock;
                TileInfo& ti = info[std::size_t(k)];
                ti = TileInfo{};
                // Over the terrain: the tile's open square meets the
                // terrain's extent. Blades whose roots miss the mesh are
                // skipped when planting, so this is never too few.
                if (i < overX.lo || i > overX.hi || j < overY.lo || j > overY.hi) {
                    blockLevel = false;
                    continue;
                }
                const glm::vec2 heights = tileHeights(surface, i, j, T, terrainLo, terrainHi);
                const float zlo = heights.x, zhi = heights.y;
                ti.over = true;
                ++over;
                ti.level = plane && zlo == zhi;
                ti.z = zlo;
                ti.visible = true;
                if (cull)
                    ti.visible = boxMayBeInView(
                        vp, glm::vec3(glm::vec2(float(i), float(j)) * T - margin, zlo - margin),
                        glm::vec3(glm::vec2(float(i + 1), float(j + 1)) * T + margin, zhi + h + margin));
                blockLevel = blockLevel && ti.level && ti.z == info[0].z;
                blockVisible = blockVisible || ti.visible;
            }
            if (!blockVisible) continue;
            if (blockLevel && instance && !turned) {
                plan.blocks.push_back({float(bi * kBlock), float(bj * kBlock), info[0].z});
                plan.tilesInBlocks += std::uint64_t(kBlock) * kBlock;
                continue;
            }
            for (int k = 0; k < kBlock * kBlock; ++k) {
                const TileInfo& ti = info[std::size_t(k)];
                if (!ti.over || !ti.visible) continue;
                const int i = int(bi * kBlock + k % kBlock), j = int(bj * kBlock + k / kBlock);
                // Only a cell wholly over the terrain: at its edge blades
                // rooted off the terrain are left out, blade by blade.
                const bool inside = float(i) * T >= surface.lo().x && float(i + 1) * T <= surface.hi().x &&
                                    float(j) * T >= surface.lo().y && float(j + 1) * T <= surface.hi().y;
                if (turned && instance && ti.level && inside) {
                    plan.cells.push_back({float(i), float(j), ti.z});
                    const int variant = variantOf(CellTiling::of(i, j));
                    if (!plan.variantUsed[std::size_t(variant)]) ++plan.variants;
                    plan.variantUsed[std::size_t(variant)] = true;
                    ++plan.tilesInBlocks;
                    continue;
                }
                plan.tiles.push_back({i, j});
            }
        }
    }
    std::sort(plan.tiles.begin(), plan.tiles.end(),
              [](glm::ivec2 a, glm::ivec2 b) { return a.y != b.y ? a.y < b.y : a.x < b.x; });
    return plan;
}

std::uint64_t defaultMaxMemory() {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? std::uint64_t(pages) * std::uint64_t(size) / 2 : std::uint64_t(4) << 30;
}

TruthEstimate estimateOf(const FieldPlan& plan, const TruthOptions& opt) {
    TruthEstimate e;
    e.tilesOverTerrain = plan.tilesOverTerrain;
    e.tilesPlanted = plan.tiles.size() + plan.tilesInBlocks;
    e.tilesInstanced = plan.tilesInBlocks;
    e.blades = plan.blades();
    e.triangles = plan.storedTriangles();
    e.bytes = plan.bytes();
    e.maxMemoryBytes = opt.maxMemoryBytes ? opt.maxMemoryBytes : defaultMaxMemory();
    return e;
}

// `turned`: each tile as its cell of turned tiling shows it; `variant` >= 0:
// every tile as that cell variant (variantOf) shows it.
FieldBlades plantField(const TileMesh& tile, const TerrainSurface& surface, const FieldPlan& plan,
                       float tileSize, float layerMetres, bool turned, int variant = -1) {
    FieldBlades f;
    f.vertices.reserve(plan.tiles.size() * plan.verticesPerTile + 1);
    f.triangles.reserve(plan.tiles.size() * plan.trianglesPerTile);
    f.triangleBlade.reserve(plan.tiles.size() * plan.trianglesPerTile);
    const std::vector<BladeRange> ranges = bladeRanges(tile);
    const float rise = layerMetres / tile.layerHeight;  // metres per tile unit of height
    std::vector<glm::vec3> placed;
    for (std::size_t at = 0; at < plan.tiles.size(); ++at) {
        if (at % 64 == 0) throwIfInterrupted();
        const int i = plan.tiles[at].x, j = plan.tiles[at].y;
        // The cell shows the tile turned and shifted as the render does (aperiodic tiling).
        CellTiling cell = turned ? CellTiling::of(i, j) : CellTiling{};
        if (variant >= 0)
            cell = CellTiling{variant / 64, glm::vec2(float(variant / 8 % 8), float(variant % 8)) * 0.125f};
        for (std::size_t b = 0; b < tile.blades.size(); ++b) {
            const BladeRange& r = ranges[b];
            if (r.triangles == 0) continue;
            glm::vec3 p, n;
            const glm::vec2 offset = cell.bladeOffset(tile.blades[b].root);
            const glm::vec3 root = cell.inCell(tile.blades[b].root, offset);
            if (!surface.locate((glm::vec2(i, j) + glm::vec2(root)) * tileSize, p, n)) continue;
            placed.clear();
            bool ok = true;
            for (unsigned v = r.firstVertex; v <= r.lastVertex && ok; ++v) {
                const glm::vec3 t = cell.inCell(tile.vertices[v], offset);
                glm::vec2 q = (glm::vec2(i, j) + glm::vec2(t)) * tileSize;
                // A blade leaning over the terrain's edge keeps the edge's
                // frame (height and normal) at its own x, y: on level ground
                // exactly where an instanced block puts it.
                ok = surface.locate(q, p, n);
                if (!ok && surface.locate(glm::clamp(q, surface.lo(), surface.hi()), p, n)) {
                    ok = true;
                    p = glm::vec3(q.x, q.y, p.z);
                }
                if (ok) placed.push_back((p + n * (t.z * rise)) / tileSize);
            }
            if (!ok) continue;
            const unsigned base = unsigned(f.vertices.size());
            f.vertices.insert(f.vertices.end(), placed.begin(), placed.end());
            for (unsigned t = r.firstTriangle; t < r.firstTriangle + r.triangles; ++t) {
                std::array<unsigned, 3> tri = tile.triangles[t];
                for (unsigned& v : tri) v = v - r.firstVertex + base;
                f.triangles.push_back(tri);
                f.triangleBlade.push_back(unsigned(b));
            }
            ++f.blades;
        }
    }
    return f;
}

void embreeError(void*, RTCError code, const char* str) {
    invariantFailed("embree", __FILE__, __LINE__,
                    "error " + std::to_string(int(code)) + ": " + (str ? str : ""));
}

// The field, the soil and the occluders in one Embree scene, tile units.
class FieldWorld {
public:
    FieldWorld(const Frame& frame, const BakeConfig& bake, const TileMesh& tile,
               const TerrainSurface& surface, const FieldPlan& plan)
        : tile_(tile), bake_(bake) {
        const float T = frame.scene.grass.tileSize;
        blades_ = plantField(tile, surface, plan, T, frame.layerHeight, frame.grass.tiling != 0);
        device_ = rtcNewDevice(nullptr);
        TURF_CHECK(device_ != nullptr, "rtcNewDevice failed");
        rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
        scene_ = rtcNewScene(device_);
        blades_.vertices.push_back(glm::vec3(0));  // padding (see addTriangles)
        addTriangles(blades_.vertices, blades_.triangles.data(), blades_.triangles.size());  // geometry 0
        soil_ = scaled(frame.geometry.soil, T);
        addMesh(soil_);  // geometry 1
        occluders_.reserve(frame.geometry.occluders.size());
        for (std::size_t k = 0; k < frame.geometry.occluders.size(); ++k) {
            occluders_.push_back(scaled(frame.geometry.occluders[k], T));
            occluderAlbedo_.push_back(frame.occluders[k].albedo);
            addMesh(occluders_.back());  // geometry 2 + k
        }
        if (!plan.blocks.empty()) {
            // One block of level tiles, in tile units with its first tile at
            // the origin, instanced by translation over every level block.
            Mesh level;
            const float e = float(kBlock + 2) * T;
            level.positions = {{-T, -T, 0}, {e, -T, 0}, {e, e, 0}, {-T, e, 0}};
            level.normals.assign(4, glm::vec3(0, 0, 1));
            level.indices = {0, 1, 2, 0, 2, 3};
            FieldPlan one;
            for (int k = 0; k < kBlock * kBlock; ++k) one.tiles.push_back({k % kBlock, k / kBlock});
            block_ = plantField(tile, TerrainSurface(level), one, T, frame.layerHeight, false);
            block_.vertices.push_back(glm::vec3(0));
            blockScene_ = rtcNewScene(device_);
            RTCScene top = scene_;
            scene_ = blockScene_;
            addTriangles(block_.vertices, block_.triangles.data(), block_.triangles.size());
            scene_ = top;
            rtcCommitScene(blockScene_);
            for (const glm::vec3& b : plan.blocks) {
                if ((&b - plan.blocks.data()) % 4096 == 0) throwIfInterrupted();
                RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
                rtcSetGeometryInstancedScene(g, blockScene_);
                const float xfm[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, b.x, b.y, b.z / T};  // column-major 3x4
                rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
                commit(g);
            }
        }
        if (!plan.cells.empty()) {
            // One tile per cell variant the field uses, planted at the origin
            // on level ground as that variant shows it; each level cell is an
            // instance of its variant's scene, placed by translation.
            Mesh level;
            level.positions = {{-T, -T, 0}, {2 * T, -T, 0}, {2 * T, 2 * T, 0}, {-T, 2 * T, 0}};
            level.normals.assign(4, glm::vec3(0, 0, 1));
            level.indices = {0, 1, 2, 0, 2, 3};
            FieldPlan one;
            one.tiles.push_back({0, 0});
            variants_.resize(kCellVariants);
            variantScenes_.assign(kCellVariants, nullptr);
            for (int v = 0; v < kCellVariants; ++v) {
                if (!plan.variantUsed[std::size_t(v)]) continue;
                throwIfInterrupted();
                variants_[std::size_t(v)] =
                    plantField(tile, TerrainSurface(level), one, T, frame.layerHeight, true, v);
                variants_[std::size_t(v)].vertices.push_back(glm::vec3(0));
                variantScenes_[std::size_t(v)] = rtcNewScene(device_);
                RTCScene top = scene_;
                scene_ = variantScenes_[std::size_t(v)];
                addTriangles(variants_[std::size_t(v)].vertices, variants_[std::size_t(v)].triangles.data(),
                             variants_[std::size_t(v)].triangles.size());
                scene_ = top;
                rtcCommitScene(variantScenes_[std::size_t(v)]);
                variantBlades_ += variants_[std::size_t(v)].blades;
                variantTriangles_ += variants_[std::size_t(v)].triangles.size();
            }
            for (const glm::vec3& c : plan.cells) {
                if ((&c - plan.cells.data()) % 4096 == 0) throwIfInterrupted();
                const int v = variantOf(CellTiling::of(int(c.x), int(c.y)));
                RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
                rtcSetGeometryInstancedScene(g, variantScenes_[std::size_t(v)]);
                const float xfm[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, c.x, c.y, c.z / T};  // column-major 3x4
                rtcSetGeometryTransform(g, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
                const unsigned id = commit(g);
                if (instanceVariant_.size() <= id) instanceVariant_.resize(id + 1, -1);
                instanceVariant_[id] = v;
                cellBlades_ += variants_[std::size_t(v)].blades;
            }
        }
        rtcCommitScene(scene_);
    }
    ~FieldWorld() {
        rtcReleaseScene(scene_);
        if (blockScene_) rtcReleaseScene(blockScene_);
        for (RTCScene v : variantScenes_)
            if (v) rtcReleaseScene(v);
        rtcReleaseDevice(device_);
    }
    FieldWorld(const FieldWorld&) = delete;
    FieldWorld& operator=(const FieldWorld&) = delete;

    const FieldBlades& blades() const { return blades_; }
    std::uint64_t instancedTriangles() const { return block_.triangles.size() + variantTriangles_; }
    std::uint64_t blockBlades() const { return block_.blades; }
    std::uint64_t cellBlades() const { return cellBlades_; }

    PathHit intersect(glm::vec3 o, glm::vec3 d, float tnear,
                      float tfar = std::numeric_limits<float>::infinity()) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray.org_x = o.x, rh.ray.org_y = o.y, rh.ray.org_z = o.z;
        rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
        rh.ray.tnear = tnear;
        rh.ray.tfar = tfar;
        rh.ray.mask = 0xFFFFFFFFu;  // Debian's Embree is built with ray masks
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene_, &ctx, &rh);
        PathHit h;
        if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) {
            h.kind = PathHit::Sky;
            return h;
        }
        h.kind = PathHit::Surface;
        h.position = o + d * rh.ray.tfar;
        glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
        h.normal = glm::dot(n, d) > 0 ? -n : n;             // every surface is two-sided
        if (rh.hit.instID[0] != RTC_INVALID_GEOMETRY_ID) {  // a blade of an instanced level block or cell
            const unsigned inst = rh.hit.instID[0];
            const int v = inst < instanceVariant_.size() ? instanceVariant_[inst] : -1;
            const FieldBlades& of = v >= 0 ? variants_[std::size_t(v)] : block_;
            h.albedo = tile_.blades[of.triangleBlade[rh.hit.primID]].albedo;
            h.transmits = true;
            h.translucency = bake_.tile.translucency;
        } else if (rh.hit.geomID == 0) {
            h.albedo = tile_.blades[blades_.triangleBlade[rh.hit.primID]].albedo;
            h.transmits = true;
            h.translucency = bake_.tile.translucency;
        } else if (rh.hit.geomID == 1) {
            const auto& s = bake_.tile.soilColor;
            h.albedo = glm::vec3(s[0], s[1], s[2]);
            h.soil = true;
        } else {
            h.albedo = occluderAlbedo_[rh.hit.geomID - 2];
        }
        return h;
    }
    bool occluded(glm::vec3 o, glm::vec3 d, float tnear) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay r{};
        r.org_x = o.x, r.org_y = o.y, r.org_z = o.z;
        r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
        r.tnear = tnear;
        r.tfar = std::numeric_limits<float>::infinity();
        r.mask = 0xFFFFFFFFu;
        rtcOccluded1(scene_, &ctx, &r);
        return r.tfar == -std::numeric_limits<float>::infinity();
    }

private:
    // Embree reads a shared vertex buffer 16 bytes at a time, so each one
    // ends in a padding vertex that no triangle uses.
    static Mesh scaled(const Mesh& m, float T) {
        Mesh s = m;
        for (glm::vec3& p : s.positions) p /= T;
        s.positions.push_back(glm::vec3(0));
        return s;
    }
    void addMesh(Mesh& m) { addTriangles(m.positions, m.indices.data(), m.triangleCount()); }
    void addTriangles(const std::vector<glm::vec3>& paddedVertices, const void* indices, std::size_t count) {
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, paddedVertices.data(), 0,
                                   sizeof(glm::vec3), paddedVertices.size() - 1);
        rtcSetSharedGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, indices, 0,
                                   3 * sizeof(std::uint32_t), count);
        commit(g);
    }
    unsigned commit(RTCGeometry g) {
        rtcCommitGeometry(g);
        const unsigned id = rtcAttachGeometry(scene_, g);
        rtcReleaseGeometry(g);
        return id;
    }

    const TileMesh& tile_;
    const BakeConfig& bake_;
    FieldBlades blades_;
    FieldBlades block_;  // one level block, instanced
    RTCScene blockScene_ = nullptr;
    std::vector<FieldBlades> variants_;    // turned tiling: one tile per cell variant, instanced
    std::vector<RTCScene> variantScenes_;  // their scenes (null where no cell uses one)
    std::vector<int> instanceVariant_;     // per geometry of the top scene: its variant, -1 a block
    std::uint64_t variantBlades_ = 0, variantTriangles_ = 0, cellBlades_ = 0;
    Mesh soil_;
    std::vector<Mesh> occluders_;
    std::vector<glm::vec3> occluderAlbedo_;
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
};

}  // namespace

FloatImage renderGroundTruth(const Frame& frame, const BakeConfig& bake, const TruthOptions& opt,
                             TruthStats* stats) {
    const Scene& s = frame.scene;
    const int W = s.camera.width, H = s.camera.height, spp = opt.samplesPerPixel;
    if (spp < 1 || spp > 1 << 16)
        throw InputError("--spp", std::to_string(spp), "give 1 to 65536 paths per pixel");
    const int rowBegin = opt.rowBegin, rowEnd = opt.rowEnd < 0 ? H : opt.rowEnd;
    TURF_CHECK(rowBegin >= 0 && rowBegin <= rowEnd && rowEnd <= H, "rows outside the image");
    throwIfInterrupted();
    auto t0 = Clock::now();
    const TileMesh tile = makeTileMesh(bake.tile);
    const TerrainSurface surface(frame.geometry.soil);
    const FieldPlan plan = planField(tile, surface, frame, opt.cull, opt.instance, frame.grass.tiling != 0);
    TruthStats st;
    st.estimate = estimateOf(plan, opt);
    if (opt.onEstimate) opt.onEstimate(st.estimate);
    if (st.estimate.bytes > st.estimate.maxMemoryBytes)
        throw InputError("truth", "--max-memory",
                         "the field does not fit: " + st.estimate.summary() +
                             "; raise --max-memory, or shrink the terrain or the view");
    FieldWorld world(frame, bake, tile, surface, plan);
    st.blades = world.blades().blades + plan.blocks.size() * world.blockBlades() + world.cellBlades();
    st.triangles = world.blades().triangles.size() + world.instancedTriangles();
    st.buildSeconds = secondsSince(t0);

    const float T = s.grass.tileSize;
    const glm::dmat4 inv = glm::inverse(glm::dmat4(s.camera.viewProjection()));
    auto unproject = [&](double x, double y, double z) {
        glm::dvec4 p = inv * glm::dvec4(x, y, z, 1.0);
        return glm::dvec3(p) / p.w;
    };
    const glm::vec3 sun = glm::normalize(s.sunDirection);
    const glm::vec3 sky(bake.skyRadiance[0], bake.skyRadiance[1], bake.skyRadiance[2]);
    const int nx = int(std::ceil(std::sqrt(double(spp)))), ny = (spp + nx - 1) / nx;

    FloatImage img;
    img.width = W;
    img.height = rowEnd - rowBegin;
    // A: the fraction of the pixel's paths that met geometry (blade, soil or
    // occluder) before the far plane, the truth's silhouette mask.
    img.channels = {"R", "G", "B", "A"};
    img.pixels.assign(std::size_t(W) * img.height * 4, 0.0f);
    std::atomic<std::uint64_t> rays{0};
    auto t1 = Clock::now();
    Progress progress(opt.progress, img.height, "truth", "row");
    const int batch = 8;
    for (int y0 = rowBegin; y0 < rowEnd; y0 += batch) {
        throwIfInterrupted();
        tbb::parallel_for(y0, std::min(rowEnd, y0 + batch), [&](int y) {
            std::uint64_t n = 0;
            for (int x = 0; x < W; ++x) {
                if (interruptRequested()) return;  // thrown below, once the batch has stopped
                const std::uint64_t pixel = std::uint64_t(y) * W + x;
                glm::vec3 sum(0);
                int hits = 0;
                for (int k = 0; k < spp; ++k) {
                    KeyedRandom rng(opt.seed, pixel, std::uint64_t(k), 0x7207);
                    const float jx = (float(k % nx) + rng.next()) / float(nx);
                    const float jy = (float(k / nx) + rng.next()) / float(ny);
                    // Rows count from the top, as in the written image.
                    const double ndcX = 2.0 * (double(x) + double(jx)) / W - 1.0,
                                 ndcY = 1.0 - 2.0 * (double(y) + double(jy)) / H;
                    const glm::dvec3 nearP = unproject(ndcX, ndcY, -1.0), farP = unproject(ndcX, ndcY, 1.0);
                    const glm::vec3 o(nearP / double(T));
                    const glm::vec3 d(glm::normalize(farP - nearP));
                    // A camera ray ends at the far plane, as the render's
                    // clipping does (and what lies past it is culled).
                    PathHit first = world.intersect(o, d, 0.0f, float(glm::length(farP - nearP) / double(T)));
                    ++n;
                    if (first.kind == PathHit::Sky) {
                        sum += frame.background;
                        continue;
                    }
                    ++hits;
                    float lit[3] = {0, 0, 0};
                    addPathRadiance(world, first, bake.effects, std::span<const glm::vec3>(&sun, 1), sky, rng,
                                    lit, n);
                    // The bake's lights have unit irradiance; the scene's sun scales them
                    // (and the sky, which the bake gives relative to the sun).
                    sum += glm::vec3(lit[0], lit[1], lit[2]) * s.sunRadiance;
                }
                const std::size_t at = (std::size_t(y - rowBegin) * W + x) * 4;
                for (int c = 0; c < 3; ++c) img.pixels[at + c] = sum[c] / float(spp);
                img.pixels[at + 3] = float(hits) / float(spp);
            }
            rays += n;
        });
        throwIfInterrupted();
        progress.update(std::min(rowEnd, y0 + batch) - rowBegin, rays.load());
    }
    progress.finish();
    throwIfInterrupted();
    st.rays = rays.load();
    st.traceSeconds = secondsSince(t1);
    if (stats) *stats = st;
    return img;
}

TruthEstimate estimateGroundTruth(const Frame& frame, const BakeConfig& bake, const TruthOptions& opt) {
    const TileMesh tile = makeTileMesh(bake.tile);
    const TerrainSurface surface(frame.geometry.soil);
    return estimateOf(planField(tile, surface, frame, opt.cull, opt.instance, frame.grass.tiling != 0), opt);
}

std::string TruthEstimate::summary() const {
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "about %.3g M blades (%.3g M triangles, %.2f GB) in %llu of the %llu tiles over the terrain; "
        "limit %.2f GB",
        double(blades) * 1e-6, double(triangles) * 1e-6, double(bytes) / double(1 << 30),
        (unsigned long long)tilesPlanted, (unsigned long long)tilesOverTerrain,
        double(maxMemoryBytes) / double(1 << 30));
    return buf;
}

}  // namespace turf
