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
#include <functional>
#include <string>

#include "bake/bake_config.h"
#include "base/float_image.h"
#include "scene/frame.h"

namespace turf {

// Resident bytes per stored triangle (vertices, indices, blade ids, Embree's
// BVH and the process around them), measured on the default scene: 6.81 M
// triangles, 1.07 GB resident = 160 bytes; rounded up so the limit holds.
inline constexpr std::uint64_t kTruthBytesPerTriangle = 170;

// What planting will cost, known before it starts.
struct TruthEstimate {
    std::uint64_t tilesOverTerrain = 0, tilesPlanted = 0, tilesInstanced = 0;
    std::uint64_t blades = 0;     // in the field, instanced ones included
    std::uint64_t triangles = 0;  // stored (an instanced block counts once)
    std::uint64_t bytes = 0;
    std::uint64_t maxMemoryBytes = 0;  // the limit it is held to
    std::string summary() const;       // one line: blades, triangles, GB, tiles kept
};

struct TruthOptions {
    int samplesPerPixel = 16;
    std::uint64_t seed = 1;
    bool progress = true;  // a progress line on a terminal
    // Plant only the tiles the camera can see, or that shadow or light what
    // it sees (frustum and far-plane culling of whole tiles, with a margin).
    bool cull = true;
    // Level tiles in blocks of one instanced Embree scene (exact surface, the
    // same picture to float rounding); off: every blade stored.
    bool instance = true;
    // The memory the field may use; 0: half of this machine's memory.
    std::uint64_t maxMemoryBytes = 0;
    // Only rows [rowBegin, rowEnd) (a shard's band; -1: to the last row).
    // Their pixels are the same bits as in the whole image.
    int rowBegin = 0, rowEnd = -1;
    // Called with the estimate once the field is planned, before the memory
    // check and the planting (the command line prints it): one plan, not two.
    std::function<void(const TruthEstimate&)> onEstimate;
};

struct TruthStats {
    TruthEstimate estimate;
    std::uint64_t blades = 0;     // in the field, instanced ones included
    std::uint64_t triangles = 0;  // stored: the explicit blades and one instanced block
    std::uint64_t rays = 0;
    double buildSeconds = 0, traceSeconds = 0;
};

// The estimate alone (cheap: one test per tile, nothing planted).
TruthEstimate estimateGroundTruth(const Frame& frame, const BakeConfig& bake, const TruthOptions& options);

// Linear RGB and coverage A (the fraction of paths that hit geometry), top
// row first, frame.scene.camera's width and options' rows. `bake` is the
// config the frame's BTF was baked with (its tile, effects and sky). Refuses
// (InputError naming --max-memory, with the estimate) before planting when
// the field would need more than options.maxMemoryBytes.
FloatImage renderGroundTruth(const Frame& frame, const BakeConfig& bake, const TruthOptions& options,
                             TruthStats* stats = nullptr);

}  // namespace turf
