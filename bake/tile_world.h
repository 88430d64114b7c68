// The periodic tile as the light path sees it (bake/light_path.h World):
// TileTracer's hits turned into PathHits with the tile's albedos. The bake's
// acquisition and the tile truth (truth/tile_truth.h) trace through it, so
// both see the same tile.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "bake/bake_config.h"
#include "bake/light_path.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"
#include "btf/tile_turn.h"

namespace turf {

// Where in the tracer's arrangement a path runs: the tile's frame placed in
// cell (x, y) of the turned context (bake/tile_tracer.h), turned and shifted
// as that cell shows the tile, moved by the whole tiles that bring the
// path's start into the cell. The path itself stays in the tile's frame:
// rays go out through the map and hits come back through its inverse, so
// its directions, lights included, are the tile's.
struct CellFrame {
    bool placed = false;  // false: the periodic tile, no map
    int x = 0, y = 0;
    CellTiling cell{};
    glm::vec2 offset{0.0f};

    // A cell of the tracer's arrangement, drawn from `u` in [0, 1), for a
    // path that starts at `start` (the tile's frame).
    static CellFrame drawn(const TileTracer& tracer, float u, glm::vec3 start) {
        const int n = tracer.period();
        return at(tracer, std::min(int(u * float(n * n)), n * n - 1), start);
    }
    // Cell k (row by row) of the tracer's arrangement.
    static CellFrame at(const TileTracer& tracer, int k, glm::vec3 start) {
        CellFrame f;
        if (tracer.period() == 1) return f;
        const int n = tracer.period();
        f.placed = true;
        f.x = k % n, f.y = k / n;
        f.cell = tracer.cellAt(f.x, f.y);
        f.offset = f.cell.bladeOffset(start);
        return f;
    }
    glm::vec3 pointOut(glm::vec3 t) const {
        return placed ? cell.inCell(t, offset) + glm::vec3(float(x), float(y), 0) : t;
    }
    glm::vec3 directionOut(glm::vec3 d) const { return placed ? tileToCellDirection(d, cell.turn) : d; }
    glm::vec3 pointBack(glm::vec3 p) const {
        return placed ? cell.inTile(p - glm::vec3(float(x), float(y), 0), offset) : p;
    }
    glm::vec3 directionBack(glm::vec3 d) const { return placed ? cellToTileDirection(d, cell.turn) : d; }
};

// The draw of sample k of a texel's n in CellFrame::drawn: a lattice of n
// points turned by the texel's own u0, so that its n paths see n different
// cells of the arrangement (up to its 64), evenly spread: the average over
// the cells then costs the bake little noise.
inline float stratifiedCellDraw(float u0, int k, int n) {
    const float u = u0 + (float(k) + 0.5f) / float(n);
    return u - std::floor(u);
}

struct TileWorld {
    const TileTracer& tracer;
    const TileMesh& mesh;
    const TileParams& tile;
    CellFrame frame{};

    PathHit toPathHit(const SlabHit& s) const {
        PathHit h;
        switch (s.kind) {
            case SlabHit::Blade:
                h.kind = PathHit::Surface;
                h.albedo = mesh.blades[s.blade].albedo;
                h.transmits = true;
                h.translucency = tile.translucency;
                break;
            case SlabHit::Soil:
                h.kind = PathHit::Surface;
                h.albedo = glm::vec3(tile.soilColor[0], tile.soilColor[1], tile.soilColor[2]);
                h.soil = true;
                break;
            case SlabHit::Sky:
                h.kind = PathHit::Sky;
                break;
            case SlabHit::Limit:
                h.kind = PathHit::None;
                break;
        }
        h.position = frame.pointBack(s.position);
        h.normal = frame.directionBack(s.normal);
        return h;
    }
    PathHit intersect(glm::vec3 o, glm::vec3 d, float tnear) const {
        return toPathHit(tracer.intersect(frame.pointOut(o), frame.directionOut(d), tnear,
                                          std::numeric_limits<float>::infinity()));
    }
    bool occluded(glm::vec3 o, glm::vec3 d, float tnear) const {
        return tracer.occluded(frame.pointOut(o), frame.directionOut(d), tnear);
    }
};

}  // namespace turf
