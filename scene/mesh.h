// Triangle meshes of the scene: the terrain (and the grass proxy above it)
// and the occluders. World space, metres, +z up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "scene/scene.h"

namespace turf {

struct Mesh {
    std::vector<glm::vec3> positions, normals, tangents;
    std::vector<glm::vec2> uvs;  // tile coordinates (terrain only)
    // Terrain only: the soil's normal curvature tensor in the vertex's
    // (T, B) frame, (kTT, kTB, kBB) in 1/m, convex > 0; the curvature along
    // a unit tangent (c, s) is kTT c^2 + 2 kTB c s + kBB s^2 (docs/design.md §1.4).
    std::vector<glm::vec3> curvatures;
    // Occluders only: the soil straight below each vertex (soilBelow in
    // scene/geometry.h): its normal and tangent, tile coordinates in `uvs`,
    // and the vertex's height above it along the normal, metres.
    std::vector<glm::vec3> soilNormals, soilTangents;
    std::vector<float> soilHeights;
    std::vector<std::uint32_t> indices;
    std::size_t triangleCount() const { return indices.size() / 3; }
};

// Height of the terrain surface at (x, y) (plane and hills; mesh: 0).
float terrainHeight(const Terrain& t, float x, float y);
// The terrain surface with normals, tangents and tile coordinates that repeat
// every tileSize metres.
Mesh buildTerrain(const Terrain& t, float tileSize);
// Where the blade layer ends (docs/design.md §1.4): a plane or hills is a
// graph over the rectangle [lo, hi] (x, y), so the layer ends at its walls;
// false for a mesh, whose boundary turf does not know.
bool terrainRectangle(const Terrain& t, glm::vec2& lo, glm::vec2& hi);
// The curvature tensor of each vertex from the normals of its neighbours
// (per edge ij, (n_i - n_j) . (p_i - p_j) / |p_i - p_j|^2 along the edge,
// fitted by least squares in (T, B)); needs normals and tangents.
std::vector<glm::vec3> curvaturesFromNormals(const Mesh& m);
// The proxy of a plane or hills with an apron `width` metres wide around
// its rectangle (docs/design.md §1.4, the field's walls): a view ray that
// enters the layer through a side wall came through the proxy's plane
// outside the field, so the proxy reaches out that far and the depth step
// (layerWalls in shaders/grass.glsl) keeps only what lies inside. A mesh
// terrain gets none.
Mesh withApron(const Mesh& proxy, const Terrain& t, float tileSize, float width);
// The same surface lifted by `height` along its normals: the grass proxy
// (it keeps the soil's curvatures).
Mesh liftAlongNormals(const Mesh& m, float height);
Mesh buildOccluder(const Occluder& o, const Terrain& t);
// OBJ through tinyobjloader; counts and indices validated, errors name the file.
Mesh loadObj(const std::filesystem::path& path);
// Area-weighted vertex normals (for meshes that come without them).
void computeNormals(Mesh& m);

}  // namespace turf
