// The meshes of a scene, built once and drawn by either back end in this
// order: soil (the terrain), occluders, then the grass proxy above the soil.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

namespace turf {

struct SceneGeometry {
    Mesh soil, proxy;
    // The proxy's triangles over the field; those after them are its apron
    // (withApron, scene/mesh.h), drawn only with silhouettes on.
    std::size_t fieldTriangles = 0;
    std::vector<Mesh> occluders;
};

SceneGeometry buildGeometry(const Scene& scene, float layerHeight);

// The soil straight below (or above) a point: the soil triangle its vertical
// line meets nearest to it, with the soil's normal, tangent and tile
// coordinates interpolated there. Where no soil triangle lies under the
// point, height is +infinity (nothing below: no grass around it).
struct SoilPoint {
    float height = 0;  // the point's height above the soil's tangent plane, metres (< 0: sunk)
    glm::vec3 normal{0, 0, 1}, tangent{1, 0, 0};
    glm::vec2 uv{0};
};
class SoilLocator {
public:
    explicit SoilLocator(const Mesh& soil);
    SoilPoint below(glm::vec3 p) const;

private:
    const Mesh& soil_;
    glm::vec2 lo_{0}, cell_{1};
    int nx_ = 1, ny_ = 1;
    std::vector<std::vector<std::uint32_t>> cells_;  // soil triangles whose box overlaps each cell
};

}  // namespace turf
