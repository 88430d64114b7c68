// The precision verdict of the grass fragment stage (docs/design.md §3):
// for one fragment, every step value (TURF_GRASS_STEP_VALUES) as the oracle
// computes it and the range of values GLSL's precision rules allow a
// conforming GPU for it, from the same inputs and uniforms
// (shaders/interval.h says which rules). A GPU value outside its range is a
// difference GLSL does not allow (or a rule turf does not model); inside,
// the difference is the GPU's right.
#pragma once

#include <array>
#include <cstdint>

#include "raster/renderer.h"

namespace turf::raster {

inline constexpr int kGrassPathBudget = 16;

struct GrassStepBounds {
    std::array<float, shader::kGrassStepValues> value{};  // the oracle's, bit for bit
    std::array<float, shader::kGrassStepValues> lo{}, hi{};
    std::array<bool, shader::kGrassStepValues> nan{};  // NaN is allowed too
    // The paths run: where allowed evaluations may take another branch or
    // another integer than the oracle's, each way is a path, and the ranges
    // are the hull over all of them (shaders/interval.h).
    int paths = 0;
    // False where the paths were more than kGrassPathBudget, or one of them
    // left what GLSL defines (a texel outside its texture, an int() out of
    // range, a loop that never settles): no verdict for this fragment.
    bool certain = true;
    bool allows(int k, float gpu) const;
};

// A step value's allowance in a compact form (what `turf parity` compares
// with and a kit stores, oracle/steps_allowance.u16): how many ULP below and
// above the oracle's value GLSL allows, two per value. kAnyValue on a side:
// no bound there (on both: NaN is allowed too); kNoVerdict on both sides of
// a value whose bound is too far to count in 16 bits (a range across zero),
// and on every value of a fragment without a verdict.
inline constexpr std::uint16_t kAnyValue = 0xFFFF, kNoVerdict = 0xFFFE;
void encodeAllowance(const GrassStepBounds& b, std::uint16_t* out);
void encodeNoVerdict(std::uint16_t* out);

// A GPU's value of a step against the oracle's and its allowance.
enum class StepVerdict { Same, Within, Outside, NoVerdict };
StepVerdict stepVerdict(float oracle, float gpu, const std::uint16_t* allowance);

GrassStepBounds shadeGrassStepBounds(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                                     const shader::GrassInputs& in);

}  // namespace turf::raster
