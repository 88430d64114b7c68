// Ray queries against the infinite periodic tiling of one grass tile, through
// Embree. A ray is traced in chunks of at most one tile of horizontal travel;
// before each chunk its origin is wrapped back into the home tile, so a
// fixed 5 x 5 ring of instances is enough for any direction, grazing ones
// included (docs/design.md §8: at 75 degrees a ray crosses 3.7 x h sideways).
//
// The turned context (bake config "tiling": "turned", docs/design.md §1.4,
// tiling): a repeating arrangement of kContextCells x kContextCells cells,
// each cell showing the tile turned and shifted as a field's cell does
// (btf/tile_turn.h; balancedCells: every turn and shift equally often), wrapped back into the
// arrangement instead of the home tile. Positions and normals are the
// arrangement's; a path traced in one of its cells (TileWorld's frame) sees
// differently turned neighbours on every side.
#pragma once

#include <array>
#include <vector>

#include <embree3/rtcore.h>
#include <glm/vec3.hpp>

#include "bake/tile.h"
#include "btf/tile_turn.h"

namespace turf {

struct SlabHit {
    enum Kind { Blade, Soil, Sky, Limit } kind = Limit;
    float t = 0;           // distance from the ray origin
    glm::vec3 position{};  // in the home tile (wrapped)
    glm::vec3 normal{};    // unit, faced toward the incoming ray (blades) or +z (soil)
    unsigned blade = 0;
};

// Cells along each side of the turned context: 64 cells, so a texel's paths
// average 64 neighbourhoods, and every turn occurs in it.
inline constexpr int kContextCells = 8;

// The turned context's n x n cells (n = kContextCells), row by row: every
// turn and every shift step of u and of v equally often, in a fixed
// shuffled order, so that a texel's average over the cells is over what a
// field's cells draw evenly (the field's own hash is not even over 64).
std::vector<CellTiling> balancedCells(int n);

class TileTracer {
public:
    explicit TileTracer(const TileMesh& mesh, bool turnedContext = false);
    ~TileTracer();
    TileTracer(const TileTracer&) = delete;
    TileTracer& operator=(const TileTracer&) = delete;

    // First surface along o + t d, t in [tnear, maxTravel]: a blade, the soil
    // (z = 0), the sky (leaving z = h upward) or the travel limit.
    SlabHit intersect(glm::vec3 o, glm::vec3 d, float tnear, float maxTravel) const;
    // True when anything blocks o + t d before the ray leaves the layer.
    bool occluded(glm::vec3 o, glm::vec3 d, float tnear) const;

    float layerHeight() const { return h_; }
    // 1 (periodic) or kContextCells (the turned context): the arrangement repeats after it.
    int period() const { return period_; }
    // How the turned context's cell (a, b) shows the tile, a and b in [0, period()).
    const CellTiling& cellAt(int a, int b) const { return cells_[std::size_t(b * period_ + a)]; }

    // The benchmark's reference: `count` primary rays along `dir` from
    // random points of the top plane, plain rtcIntersect1 into the same
    // instanced scene, no wrapping and no shading. Returns rays per second.
    double barePrimaryRaysPerSecond(std::size_t count, glm::vec3 dir) const;

private:
    void wrap(glm::vec3& q) const;
    void attachInstance(RTCScene to, RTCScene scene, float x, float y);
    void attachTriangles(RTCScene to, const std::vector<glm::vec3>& vertices,
                         const std::vector<std::array<unsigned, 3>>& triangles);
    template <bool AnyHit>
    SlabHit trace(glm::vec3 o, glm::vec3 d, float tnear, float maxTravel) const;

    RTCDevice device_ = nullptr;
    RTCScene tile_ = nullptr, world_ = nullptr;
    float h_ = 0;
    RTCScene arrangement_ = nullptr;  // the turned context's cells, blade by blade
    int period_ = 1;
    std::vector<CellTiling> cells_;           // the turned context's, row by row
    std::vector<unsigned> arrangementBlade_;  // the tile's blade of each arrangement triangle
    const TileMesh& mesh_;
};

}  // namespace turf
