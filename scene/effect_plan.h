// Only the effects a scene calls for (docs/design.md §5). Each effect is on, off
// or auto; auto is decided here from the scene itself, once, for both back
// ends, with the reason in words.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "scene/geometry.h"
#include "scene/mesh.h"
#include "scene/scene.h"

namespace turf {

struct EffectPlan {
    bool silhouettes = false, externalOcclusion = false, seamBlending = true, chroma = true, lod = false;
    bool shadows = false;              // the sun's shadow map of occluders (and soil) on everything
    bool terrainCastsShadows = false;  // with shadows on: the soil is drawn into the shadow map
    bool grassShadows = false;         // the blades shade the occluders standing in them
    bool selfShadows = false;          // the blades shade each other at run time (paper §5)
    bool pyramid = false;              // the BTF's box-filtered levels, chosen by the footprint
    bool fractionalCoverage = false;   // silhouettes by the reached share, in two grass passes
    // One per effect, "name: on|off (why)", why saying where the decision
    // came from: "scene" (the scene's value, one the default does not have),
    // "default" (the value Effects{} starts with; the Scene cannot tell
    // whether its file also named it) or "auto: REASON" (decided here).
    std::vector<std::string> reasons;
    // Where the method itself cannot show the scene (a camera under the
    // terrain, inside an occluder, in or grazing the blade layer): what the
    // picture will be, why, and what to do. Printed after the effects line
    // by render and trace as "warning: ...".
    std::vector<std::string> warnings;
    std::string summary() const;  // the effects line, then one line per warning
};

// The warnings above for a camera at `eye` (exposed for tests).
std::vector<std::string> cameraWarnings(glm::vec3 eye, const SceneGeometry& geometry, float layerHeight);

// What `auto` needs to know of the BTF.
struct BtfTraits {
    bool chroma = true;          // some chroma value (mean, eigen-texture, weight, sky map) is not zero
    std::size_t emptyDepth = 0;  // depth samples holding the sentinel -1 (nothing within the travel limit)
    float maxOffset = 0;         // metres: the largest depth-map distance times the tile size
    bool bakedShadows = true;    // the bake traced the blades' shadows (bake.effects.shadows)
};

// The contract of auto (docs/design.md §5): it turns an effect off only
// where off cannot change a bit of the picture. `geometry` holds the grass
// proxy surface (with the soil's curvatures), the soil and the occluders;
// `layerHeight` in metres.
EffectPlan planEffects(const Scene& scene, const SceneGeometry& geometry, float layerHeight,
                       const BtfTraits& btf);

// Can a fragment of proxy triangle `t` (its three vertices) see its view ray
// leave the layer (layerExit in shaders/grass.glsl)? Conservative: false
// only where no point of the triangle can. Exposed for tests.
bool triangleMayExitLayer(const Mesh& proxy, std::size_t t, glm::vec3 eye, float layerHeight);
// ... or meet the field's end wall (layerEnd) before it gets as deep as the
// soil, the terrain being a graph over [lo, hi] and the layer h metres deep?
// `shortfall` (metres) lengthens the depth to reach: how much less deep
// than the centre ray a ray of its pixel may get (triangleMayHoldPartial).
bool triangleMayReachLayerEnd(const Mesh& proxy, std::size_t t, glm::vec3 eye, glm::vec2 lo, glm::vec2 hi,
                              float layerHeight, float shortfall = 0.0f);
// Can a fragment of triangle `t` be partial with fractional coverage, some
// ray of its pixel leaving the layer before the soil (mayBePartial in
// shaders/grass.glsl)? Conservative as the two above, the pixel's footprint
// included (`pixelAngle` radians per pixel; `field` null where the terrain
// has no rectangle).
bool triangleMayHoldPartial(const Mesh& proxy, std::size_t t, glm::vec3 eye, const glm::vec2 field[2],
                            float layerHeight, float pixelAngle);

}  // namespace turf
