// The periodic tile as the light path sees it (bake/light_path.h World):
// TileTracer's hits turned into PathHits with the tile's albedos. The bake's
// acquisition and the tile truth (truth/tile_truth.h) trace through it, so
// both see the same tile.
#pragma once

#include <limits>

#include "bake/bake_config.h"
#include "bake/light_path.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"

namespace turf {

struct TileWorld {
    const TileTracer& tracer;
    const TileMesh& mesh;
    const TileParams& tile;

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
        h.position = s.position;
        h.normal = s.normal;
        return h;
    }
    PathHit intersect(glm::vec3 o, glm::vec3 d, float tnear) const {
        return toPathHit(tracer.intersect(o, d, tnear, std::numeric_limits<float>::infinity()));
    }
    bool occluded(glm::vec3 o, glm::vec3 d, float tnear) const { return tracer.occluded(o, d, tnear); }
};

}  // namespace turf
