// The procedural grass tile (docs/design.md §1.1): blades as cubic Hermite ribbons
// rooted in [0,1)^2, soil at z = 0, the layer's top at z = h. A blade that
// hangs over an edge exists across the opposite edge because the tracer
// tiles the plane with copies (bake/tile_tracer.h).
#pragma once

#include <array>
#include <vector>

#include <glm/vec3.hpp>

#include "bake/bake_config.h"

namespace turf {

struct Blade {
    glm::vec3 root, tip;  // tip.z <= layer height
    glm::vec3 rootTangent, tipTangent;
    glm::vec3 side;  // unit, horizontal: the ribbon's width direction
    float width = 0;
    glm::vec3 albedo;  // linear RGB
};

struct TileMesh {
    std::vector<Blade> blades;
    std::vector<glm::vec3> vertices;
    std::vector<std::array<unsigned, 3>> triangles;
    std::vector<unsigned> triangleBlade;  // blade id of each triangle
    float layerHeight = 0;
    float reach = 0;  // largest horizontal distance of any vertex from its blade's root
};

std::vector<Blade> makeBlades(const TileParams& p);
// Point on the blade's centre line at s in [0,1] (cubic Hermite).
glm::vec3 bladeCenter(const Blade& b, float s);
// Triangulates every blade into `segments` quads along its length, tapering to
// a single tip vertex (zero width at the tip).
TileMesh makeTileMesh(const TileParams& p);

// Each blade's triangles and vertices, contiguous in the mesh
// (makeTileMesh lays them out so): where a blade is copied on its own.
struct BladeRange {
    unsigned firstTriangle = 0, triangles = 0, firstVertex = ~0u, lastVertex = 0;
};
std::vector<BladeRange> bladeRanges(const TileMesh& mesh);

}  // namespace turf
