// The wide fragment stage of the grass (docs/design.md §3): up to
// kGrassLanes fragments shaded at once by the shared shader compiled over
// lanes (raster/wide_shaders.h), each lane the scalar arithmetic in the
// scalar order. A group whose lanes take different branches is shaded again
// lane by lane with the scalar path, so the bits never depend on which
// fragments were grouped.
#pragma once

#include <array>

#include "raster/renderer.h"

namespace turf::raster {

inline constexpr int kGrassLanes = 4;

// out[i] for in[i], i < n <= kGrassLanes: shadeGrass's result, bit for bit.
// Returns false where the group diverged (out then comes from the scalar
// path).
bool shadeGrassGroup(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                     const shader::GrassInputs* in, int n, shader::GrassFragment* out);

// shadeGrassSteps of each input, wide; false where the group diverged (out
// is then left unwritten: the caller decides).
bool shadeGrassStepsGroup(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                          const shader::GrassInputs* in, int n,
                          std::array<float, shader::kGrassStepValues>* out);

}  // namespace turf::raster
