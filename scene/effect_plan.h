// Only the effects a scene calls for (docs/design.md §5). Each effect is on, off
// or auto; auto is decided here from the scene itself, once, for both back
// ends, with the reason in words.
#pragma once

#include <string>
#include <vector>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace turf {

struct EffectPlan {
    bool silhouettes = false, externalOcclusion = false, seamBlending = true, chroma = true, lod = false;
    // One per effect, "name: on|off (why)", why saying where the decision
    // came from: "scene" (the scene's value, one the default does not have),
    // "default" (the value Effects{} starts with; the Scene cannot tell
    // whether its file also named it) or "auto: REASON" (decided here).
    std::vector<std::string> reasons;
    std::string summary() const;  // one line
};

// `proxy` is the grass proxy surface; `chromaEnergy` the largest chroma
// singular value of the asset (0 for a grey BTF).
EffectPlan planEffects(const Scene& scene, const Mesh& proxy, double chromaEnergy);

}  // namespace turf
