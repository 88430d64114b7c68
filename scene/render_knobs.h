// The render-side choices of the method (docs/design.md §1.4, §5) as one
// value: what the study, the budget and the bench turn, each knob set on a
// scene before its frame is prepared. An unset knob leaves the scene's own
// setting.
#pragma once

#include <optional>
#include <string>

#include "scene/scene.h"

namespace turf {

struct RenderKnobs {
    // ({}: unset; designated initializers name the knobs they set.)
    std::optional<int> lumaCoefficients{}, chromaCoefficients{};  // per channel; < 0: all the asset has
    std::optional<Toggle> seamBlending{}, lod{}, pyramid{}, shadows{}, selfShadows{};
    std::optional<bool> nearestDirection{};  // the nearest sampled view and light alone
    std::optional<bool> parallax{};          // parallax-corrected view interpolation
    std::optional<int> shadowMapSize{};      // sun.shadow_map_size
    std::optional<int> samples{};            // camera.samples
    std::optional<std::string> coverage{};   // effects.coverage: "discard" or "fractional"
};

// The scene with every set knob applied.
Scene withKnobs(Scene s, const RenderKnobs& k);

}  // namespace turf
