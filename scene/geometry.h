// The meshes of a scene, built once and drawn by either back end in this
// order: soil (the terrain), occluders, then the grass proxy above the soil.
#pragma once

#include "scene/mesh.h"
#include "scene/scene.h"

namespace turf {

struct SceneGeometry {
    Mesh soil, proxy;
    std::vector<Mesh> occluders;
};

SceneGeometry buildGeometry(const Scene& scene, float layerHeight);

}  // namespace turf
