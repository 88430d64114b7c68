// The tile truth (docs/design.md §6): the BTF without any sampling. For each
// grass pixel of a render, the bake's own path tracer runs on the flat
// infinite tile at that pixel's tile coordinates, with the exact local view
// and light directions the fragment stage interpolated: what a BTF with
// infinitely many directions and texels would give there. Two resolutions:
//   - per pixel: origins jittered over the pixel's footprint on the tile
//     (the render's uv derivatives), a pixel filter like the truth's;
//   - per texel: the bake's texel averages (stratified origins in each
//     texel) blended bilinearly at uv with the footprint the shader uses,
//     i.e. the baked BTF at exact directions.
// The error budget (lab/budget.h) compares renders with both and with the
// full truth. Deterministic: random numbers keyed by pixel and sample.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "bake/bake_config.h"

namespace turf {

// One sampled (view, light) pair of the BTF with its interpolation weight
// (the nine pairs of eq. 5 for one fragment).
struct DirectionPair {
    glm::vec3 view{}, light{};
    float weight = 0;
};

struct TilePixel {
    glm::vec2 uv{};                       // tile coordinates at the pixel centre
    glm::vec2 duvdx{}, duvdy{};           // per pixel, window x and y
    glm::vec3 viewLocal{}, lightLocal{};  // (T, B, N), need not be unit
    // With numPairs > 0 the directions are not the exact ones but the BTF's
    // sampled pairs, blended by their weights: each path picks pair j with
    // probability weight_j (an unbiased estimate of the blend), so the tile
    // truth reproduces what the BTF interpolates, at any resolution.
    std::array<DirectionPair, 9> pairs{};
    int numPairs = 0;
    // The share of the direct sun the render let through here (its shadow
    // map, and with sampled pairs its horizon rule: grass_additions.glsl grassSun):
    // each path keeps its sky part and this share of the rest, so the tile
    // truth sees the render's shadows and the steps between them do not.
    float sunShare = 1.0f;
};

struct TileTruthOptions {
    int samples = 16;  // paths per pixel (per texel at texel resolution)
    std::uint64_t seed = 1;
    bool texelResolution = false;
    bool seamBlending = true;  // texel resolution: bilinear (on) or the nearest texel (off)
};

// Linear RGB per pixel, scaled by sunRadiance as a render is; the sky the
// bake saw comes from `bake`. Interruptible (throws Interrupted).
std::vector<glm::vec3> renderTileTruth(const BakeConfig& bake, const std::vector<TilePixel>& pixels,
                                       glm::vec3 sunRadiance, const TileTruthOptions& options);

}  // namespace turf
