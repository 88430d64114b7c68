// The ground truth (docs/design.md §6): a scene ray-traced with the full blade
// geometry instead of a BTF on a proxy. The bake's tile is repeated over the
// terrain, every blade bent into the terrain's local frame (its points keep
// their tile coordinates and rise along the interpolated terrain normal, the
// same frame the grass proxy uses), so a curved field has no holes; the soil
// and the occluders are the scene's own meshes; the sun, the sky and the
// light-transport effects are the bake's, through the same light path
// (bake/light_path.h). Deterministic (random numbers keyed by pixel and
// sample) and interruptible between batches of rows.
#pragma once

#include <cstdint>

#include "bake/bake_config.h"
#include "base/float_image.h"
#include "scene/frame.h"

namespace turf {

struct TruthOptions {
    int samplesPerPixel = 16;
    std::uint64_t seed = 1;
    bool progress = true;  // a progress line on a terminal
};

struct TruthStats {
    std::uint64_t blades = 0, triangles = 0, rays = 0;
    double buildSeconds = 0, traceSeconds = 0;
};

// Linear RGB, top row first, frame.scene.camera's size. `bake` is the
// config the frame's BTF was baked with (its tile, effects and sky).
FloatImage renderGroundTruth(const Frame& frame, const BakeConfig& bake, const TruthOptions& options,
                             TruthStats* stats = nullptr);

}  // namespace turf
