// A set of sampled directions on the upper hemisphere, its Delaunay
// triangulation in the paraboloid map and the lookup grid that finds a
// query's triangle (docs/design.md §2). Built once at bake time, shipped in the
// asset, and read by both renderers through btf/direction_textures.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <nlohmann/json_fwd.hpp>

namespace turf {

// One ring of a ring layout: `count` azimuths at polar angle theta, the first
// at phi = 0.
struct DirectionRing {
    float thetaDeg = 0;
    int count = 1;
};

struct LookupGrid {
    int size = 0;                                    // size x size cells over [-1,1]^2
    std::vector<std::array<std::int32_t, 2>> cells;  // (first, count) into list
    std::vector<std::int32_t> list;                  // triangle ids
};

struct DirectionSet {
    std::vector<DirectionRing> rings;
    std::vector<glm::vec3> directions;  // unit, z >= 0
    std::vector<glm::vec2> points;      // paraboloid map of directions (float, as the shader)
    std::vector<std::array<std::int32_t, 3>> triangles;  // counter-clockwise in the map
    std::vector<std::int32_t> hull;                      // counter-clockwise boundary loop
    LookupGrid grid;

    int size() const { return int(directions.size()); }
};

// The default view set: the 81 directions of the Bonn BTF measurements.
std::vector<DirectionRing> bonnViewRings();
// The default light set: 21 directions, theta 0/25/50/75 with 1/4/8/8 azimuths.
std::vector<DirectionRing> defaultLightRings();

// Directions of a ring layout, triangulated, with a lookup grid.
DirectionSet makeDirectionSet(const std::vector<DirectionRing>& rings, int gridSize = 16);

// Delaunay triangulation (Bowyer-Watson, in double) of 2D points; the result
// covers the convex hull exactly. Ties between cocircular points are broken by
// insertion order, so the result is deterministic.
std::vector<std::array<std::int32_t, 3>> delaunay(const std::vector<glm::vec2>& points);
std::vector<std::int32_t> convexHull(const std::vector<glm::vec2>& points);
LookupGrid buildLookupGrid(const std::vector<glm::vec2>& points,
                           const std::vector<std::array<std::int32_t, 3>>& triangles, int size);

// The paraboloid point of a direction, computed by the shader's own function.
glm::vec2 paraboloidPoint(glm::vec3 d);

// JSON form in the asset manifest. fromJson validates everything it reads and
// throws InputError naming `file` and the field.
nlohmann::json toJson(const DirectionSet& set);
DirectionSet directionSetFromJson(const nlohmann::json& j, const std::string& file, const std::string& field);

}  // namespace turf
