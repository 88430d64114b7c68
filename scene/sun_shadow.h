// The sun's shadow map (docs/design.md §5, shadows): which meshes cast, and
// the orthographic projection along the sun that covers them. Prepared once
// per frame, the same for both back ends; the lookup is shaders/sun.glsl.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "scene/geometry.h"

namespace turf {

struct SunShadow {
    glm::mat4 viewProj{1.0f};  // world -> clip, orthographic (w = 1)
    int size = 0;              // texels per side
    float texelMeters = 0;     // the larger of a texel's two sides, metres
    // The casters, in draw order: every occluder, then the soil when
    // terrainCasts. None: nothing to draw, the map holds 1 everywhere.
    bool terrainCasts = false;
    std::size_t casterCount = 0;
};

// Can the soil shadow itself under a sun toward `sun`? Along the horizontal
// line toward the sun the soil rises at most by its steepest slope in that
// azimuth; if that is below the sun's elevation, no soil point rises above
// the ray of another. Conservative: true unless provably not.
bool terrainMayShadowItself(const Mesh& soil, glm::vec3 sun);

// The projection: x and y cover the casters' footprint seen from the sun
// (a receiver in shadow lies behind its caster, so at the same x, y) plus
// the filter's reach; depth covers every mesh of the scene, so that no
// receiver falls beyond the far plane.
SunShadow fitSunShadow(const SceneGeometry& g, glm::vec3 sun, int size, bool terrainCasts);

// Points of the volume in which `mesh` can darken anything under `sun`:
// its bounding box and that box swept along -sun down to `floorZ` (the
// lowest point of the scene), grown by `margin` metres. Their convex hull
// holds every point the mesh can shadow.
std::vector<glm::vec3> shadowVolumeCorners(const Mesh& mesh, glm::vec3 sun, float floorZ, float margin);

}  // namespace turf
