#include "raster/interval_grass.h"

#include <algorithm>
#include <cmath>

#include "base/denormals.h"
#include "base/ulp.h"
#include "raster/interval_shaders.h"

namespace turf::raster {

namespace sh = turf::shader;
namespace bd = turf::bounds;

bool GrassStepBounds::allows(int k, float gpu) const {
    interval::Float r = interval::Float::of(value[std::size_t(k)], lo[std::size_t(k)], hi[std::size_t(k)],
                                            nan[std::size_t(k)]);
    return r.allows(gpu);
}

void encodeAllowance(const GrassStepBounds& b, std::uint16_t* out) {
    // An infinite end bounds nothing on its side; a finite one too far to
    // count in 16 bits (a range across zero: 2^23 ULP per binade there)
    // leaves that value without a verdict rather than claim either way.
    constexpr std::uint32_t kTooFar = 0x10000;
    auto side = [](float from, float to) -> std::uint32_t {
        if (std::isinf(to)) return kAnyValue;
        const std::uint32_t d = ulpDistance(from, to);
        return d >= kNoVerdict ? kTooFar : d;
    };
    for (std::size_t j = 0; j < b.value.size(); ++j) {
        std::uint32_t below = kAnyValue, above = kAnyValue;  // NaN allowed: any value
        if (!b.nan[j] && !std::isnan(b.value[j])) {
            below = side(b.value[j], b.lo[j]);
            above = side(b.value[j], b.hi[j]);
        }
        if (below == kTooFar || above == kTooFar) below = above = kNoVerdict;
        out[2 * j] = std::uint16_t(below);
        out[2 * j + 1] = std::uint16_t(above);
    }
}

void encodeNoVerdict(std::uint16_t* out) {
    std::fill(out, out + 2 * sh::kGrassStepValues, kNoVerdict);
}

StepVerdict stepVerdict(float oracle, float gpu, const std::uint16_t* allowance) {
    if (!bitsDiffer(oracle, gpu)) return StepVerdict::Same;
    const std::uint16_t below = allowance[0], above = allowance[1];
    if (below == kNoVerdict || above == kNoVerdict) return StepVerdict::NoVerdict;
    // GLSL gives NaN no payload: two NaNs are the same value.
    if (std::isnan(gpu) && std::isnan(oracle)) return StepVerdict::Within;
    if (std::isnan(gpu) || std::isnan(oracle))
        return below == kAnyValue && above == kAnyValue ? StepVerdict::Within : StepVerdict::Outside;
    // Which side, compared exactly (a float comparison under DAZ takes a
    // denormal for 0).
    const std::uint16_t side = interval::toDouble(gpu) < interval::toDouble(oracle) ? below : above;
    return side == kAnyValue || ulpDistance(oracle, gpu) <= side ? StepVerdict::Within : StepVerdict::Outside;
}

namespace {

// One path (shaders/interval.h): every step value's interval.
void runPath(const Frame& fr, const ShadowMap& sm, const bd::GrassParams& p, const bd::GrassInputs& in,
             interval::Float* v) {
    const bd::GrassSteps s = bd::grassSteps(in, p, sh::grassTextures(fr.btf, sm.sampler()));
    int k = 0;
    // The list's values are shader expressions (float(...) of ints and
    // bools): interval expressions here.
#define float ::turf::interval::Float
#define TURF_STEP_VALUE(step, name, value) v[k++] = value;
    TURF_GRASS_STEP_VALUES(TURF_STEP_VALUE)
#undef TURF_STEP_VALUE
#undef float
}

}  // namespace

GrassStepBounds shadeGrassStepBounds(const Frame& fr, const ShadowMap& sm, const GrassUniforms& u,
                                     const sh::GrassInputs& in) {
    DenormalsFlushed denormals;  // v is the oracle's arithmetic, flushes included
    // The inputs as the GPU reads them: the capture's floats, unpacked by
    // the shader's own unpackGrassInputs.
    float f[sh::kCaptureFloats];
    sh::captureToFloats(sh::packGrassInputs(in), f);
    bd::GrassCapture c;
    for (int k = 0; k < 4; ++k) {
        c.t0[k] = interval::Float(f[k]);
        c.t1[k] = interval::Float(f[4 + k]);
        c.t2[k] = interval::Float(f[8 + k]);
        c.t3[k] = interval::Float(f[12 + k]);
    }
    const bd::GrassParams p = bd::uniformsOf(u);

    // Every path, depth first from the oracle's: after a path, each choice
    // it made past its forced prefix is tried the other ways.
    GrassStepBounds b;
    std::vector<std::vector<int>> pending = {{}};
    interval::Choices& choices = interval::choices();
    while (!pending.empty()) {
        if (b.paths + int(pending.size()) > kGrassPathBudget) {
            b.certain = false;
            break;
        }
        choices.forced = std::move(pending.back());
        pending.pop_back();
        choices.next = 0;
        choices.taken.clear();
        interval::uncertain() = false;
        interval::uncertainDecisions() = 0;
        interval::Float v[sh::kGrassStepValues];
        runPath(fr, sm, p, bd::unpackGrassInputs(c), v);
        if (interval::uncertain()) b.certain = false;
        for (int j = 0; j < sh::kGrassStepValues; ++j) {
            const std::size_t i = std::size_t(j);
            if (b.paths == 0) {
                b.value[i] = v[j].v;
                b.lo[i] = v[j].lo;
                b.hi[i] = v[j].hi;
                b.nan[i] = v[j].nan;
            } else {
                b.lo[i] = interval::lower(b.lo[i], v[j].lo);
                b.hi[i] = interval::upper(b.hi[i], v[j].hi);
                b.nan[i] = b.nan[i] || v[j].nan;
            }
        }
        ++b.paths;
        std::vector<int> prefix;
        for (std::size_t i = 0; i < choices.taken.size(); ++i) {
            const auto [alternatives, taken] = choices.taken[i];
            if (i >= choices.forced.size())
                for (int a = 0; a < alternatives; ++a)
                    if (a != taken) {
                        prefix.push_back(a);
                        pending.push_back(prefix);
                        prefix.pop_back();
                    }
            prefix.push_back(taken);
        }
    }
    return b;
}

}  // namespace turf::raster
