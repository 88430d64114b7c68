// The precision verdict (raster/interval_grass.h, shaders/interval.h,
// docs/design.md §3): each operation's range holds what GLSL allows and no
// more than it allows; the shader compiled over ranges computes the
// oracle's own bits as its value, inside every range, on every fragment of
// every test scene.
#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "base/denormals.h"
#include "raster/interval_grass.h"
#include "raster/renderer.h"
#include "shaders/interval.h"
#include "test_support.h"

using namespace turf;
namespace sh = turf::shader;
using interval::Float;

namespace {

float steps(float f, int n) {
    for (; n > 0; --n) f = std::nextafter(f, INFINITY);
    for (; n < 0; ++n) f = std::nextafter(f, -INFINITY);
    return f;
}

// Floats over many binades, both signs.
std::vector<float> samples(unsigned seed, int n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> m(1.0f, 2.0f);
    std::uniform_int_distribution<int> e(-40, 40);
    std::vector<float> v;
    for (int i = 0; i < n; ++i) v.push_back(std::ldexp(m(rng), e(rng)) * (rng() % 2 ? 1.0f : -1.0f));
    return v;
}

}  // namespace

// a + b, a - b, a * b: both roundings of the exact result and nothing
// further; a * b + c holds both the fused and the unfused result.
TEST(Precision, CorrectlyRoundedOperationsAndContraction) {
    const auto a = samples(1, 4000), b = samples(2, 4000), c = samples(3, 4000);
    int checked = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Float s = Float(a[i]) + Float(b[i]), p = Float(a[i]) * Float(b[i]);
        const float rs = a[i] + b[i], rp = a[i] * b[i];
        ASSERT_TRUE(s.allows(rs) && p.allows(rp)) << a[i] << " " << b[i];
        EXPECT_FALSE(s.allows(steps(rs, 2)) || s.allows(steps(rs, -2))) << a[i] << " + " << b[i];
        EXPECT_FALSE(p.allows(steps(rp, 2)) || p.allows(steps(rp, -2))) << a[i] << " * " << b[i];
        // At most the two roundings.
        EXPECT_LE(std::abs(std::bit_cast<std::int32_t>(s.hi) - std::bit_cast<std::int32_t>(s.lo)), 1);
        const Float madd = Float(a[i]) * Float(b[i]) + Float(c[i]);
        EXPECT_TRUE(madd.allows(std::fma(a[i], b[i], c[i]))) << a[i] << " " << b[i] << " " << c[i];
        EXPECT_TRUE(madd.allows(rp + c[i]));
        EXPECT_EQ(madd.v, rp + c[i]);
        ++checked;
    }
    EXPECT_EQ(checked, 4000);
}

// a / b: 2.5 ULP of the exact quotient (so the correctly rounded one and
// two ULP either side of it), never 4; sqrt: 1 / inversesqrt, each with
// its allowance (so a few ULP, never 16).
TEST(Precision, DivisionAndSquareRootAllowances) {
    const auto a = samples(4, 4000), b = samples(5, 4000);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Float q = Float(a[i]) / Float(b[i]);
        const float rq = a[i] / b[i];
        EXPECT_EQ(q.v, rq);
        EXPECT_TRUE(q.allows(rq) && q.allows(steps(rq, 2)) && q.allows(steps(rq, -2)))
            << a[i] << " / " << b[i];
        EXPECT_FALSE(q.allows(steps(rq, 4)) || q.allows(steps(rq, -4))) << a[i] << " / " << b[i];
        // Exactly 2.5 ULP of the exact quotient e: the floats inside
        // [e - 2.5 ULP, e + 2.5 ULP] are allowed, the next ones out are not.
        const double e = double(a[i]) / double(b[i]), u = interval::ulpOf(e);
        EXPECT_TRUE(q.allows(interval::roundUp(e - 2.5 * u)) && q.allows(interval::roundDown(e + 2.5 * u)))
            << a[i] << " / " << b[i];
        EXPECT_FALSE(q.allows(interval::nextDown(interval::roundDown(e - 2.5 * u))) ||
                     q.allows(interval::nextUp(interval::roundUp(e + 2.5 * u))))
            << a[i] << " / " << b[i];
        const float x = std::fabs(a[i]);
        const Float r = interval::sqrt(Float(x));
        const float rr = std::sqrt(x);
        // What a GPU computes: the reciprocal of an inversesqrt 2 ULP off,
        // itself rounded either way.
        const float isq = float(1.0 / std::sqrt(double(x)));
        for (int e = -2; e <= 2; ++e) EXPECT_TRUE(r.allows(1.0f / steps(isq, e))) << x << " " << e;
        EXPECT_TRUE(r.allows(rr));
        EXPECT_FALSE(r.allows(steps(rr, 16)) || r.allows(steps(rr, -16))) << x;
    }
    // Outside [2^-126, 2^126] division is undefined: anything.
    EXPECT_TRUE((Float(1.0f) / Float(0.0f)).nan);
    EXPECT_TRUE((Float(1.0f) / Float(0x1p127f)).allows(-5.0f));
}

// Denormals may be flushed: a range that holds one holds 0; with the
// oracle's flushing on, its value stays inside.
TEST(Precision, DenormalsMayFlushToZero) {
    DenormalsFlushed flushed;
    const float tiny = 0x1p-140f;
    const Float t(tiny);
    EXPECT_TRUE(t.allows(0.0f) && t.allows(tiny));
    const Float big = t * Float(0x1p100f);
    EXPECT_TRUE(big.allows(0.0f)) << "a flushed input";
    EXPECT_TRUE(big.allows(0x1p-40f)) << "a kept one";
    EXPECT_TRUE(big.allows(big.v));
    const Float small = Float(0x1p-100f) * Float(0x1p-30f);
    EXPECT_TRUE(small.allows(0.0f) && small.allows(0x1p-130f));
    EXPECT_TRUE(small.allows(small.v));
}

// A condition some allowed value decides otherwise: a pick takes both
// sides, an `if` voids the verdict.
TEST(Precision, UncertainDecisions) {
    const Float x = Float(1.0f) / Float(3.0f);  // 2.5 ULP either way
    const interval::Bool c = x < Float(x.v);
    EXPECT_FALSE(c.certain());
    const Float p = interval::select(c, Float(1.0f), Float(2.0f));
    EXPECT_TRUE(p.allows(1.0f) && p.allows(2.0f));
    EXPECT_EQ(p.v, 2.0f);  // the oracle's choice
    // An `if` is a choice: the oracle's way on its own path.
    interval::Choices& ch = interval::choices();
    ch = {};
    EXPECT_FALSE(bool(c));
    ASSERT_EQ(ch.taken.size(), 1u);
    EXPECT_EQ(ch.taken[0], std::make_pair(2, 1));
    ch = {};
    ch.forced = {0};
    EXPECT_TRUE(bool(c)) << "the other path";
    EXPECT_FALSE(bool(Float(1.0f) < Float(0.5f)));
    EXPECT_EQ(ch.taken.size(), 1u) << "a certain condition is no choice";
    // int() of a range that straddles an integer: one path per integer.
    ch = {};
    const Float nearTwo = Float(2.0f) - Float(1e-7f) * Float(x.v);  // rounds to 2 or just below
    const interval::Int i(nearTwo);
    ASSERT_EQ(ch.taken.size(), 1u);
    EXPECT_EQ(ch.taken[0].first, 2);
    EXPECT_EQ(i.v, int(nearTwo.v));
    ch = {};
}

// Every kStride-th grass fragment of every test scene (all of them take
// minutes: a fragment with a verdict runs 1 to kGrassPathBudget paths): the
// value of each step is the oracle's bits, inside its own range; most
// fragments get a verdict.
#ifndef TURF_PRECISION_STRIDE
#define TURF_PRECISION_STRIDE 8
#endif
constexpr std::size_t kStride = TURF_PRECISION_STRIDE;
TEST(Precision, OracleBitsInsideTheRangesOnEveryScene) {
    for (const std::string& name : test::allScenes()) {
        const Frame f = test::loadFrame(name);
        raster::RenderOptions o;
        o.captureGrass = true;
        const raster::RenderOutput r = raster::renderCpu(f, o);
        std::size_t fragments = 0, certain = 0, differing = 0, outside = 0, paths = 0, maxPaths = 0;
        double widest = 0;
        const char* widestName = "";
        const std::size_t pixels = std::size_t(r.fb.width) * r.fb.height;
        std::size_t seen = 0;
        for (std::size_t px = 0; px < pixels; ++px) {
            if (r.fb.capture[px * sh::kCaptureFloats + sh::kCaptureFloats - 1] == 0.0f) continue;
            if (seen++ % kStride != 0) continue;
            const sh::GrassInputs in = raster::capturedInputs(r.fb, px);
            const auto oracle = raster::shadeGrassSteps(f, r.shadowMap, r.captureUniforms, in);
            const raster::GrassStepBounds b =
                raster::shadeGrassStepBounds(f, r.shadowMap, r.captureUniforms, in);
            ++fragments;
            certain += b.certain;
            paths += std::size_t(b.paths);
            maxPaths = std::max(maxPaths, std::size_t(b.paths));
            for (int k = 0; k < sh::kGrassStepValues; ++k) {
                if (!test::sameBits(oracle[k], b.value[k]) && differing++ < 5)
                    std::printf("%s px %zu %s: oracle %a, interval's value %a\n", name.c_str(), px,
                                raster::grassStepValues()[k].name, double(oracle[k]), double(b.value[k]));
                if (!b.allows(k, oracle[k]) && outside++ < 5)
                    std::printf("%s px %zu %s: %a outside [%a, %a]\n", name.c_str(), px,
                                raster::grassStepValues()[k].name, double(oracle[k]), double(b.lo[k]),
                                double(b.hi[k]));
                if (b.certain && !b.nan[k] && std::isfinite(b.lo[k]) && std::isfinite(b.hi[k]))
                    if (double(b.hi[k]) - double(b.lo[k]) > widest) {
                        widest = double(b.hi[k]) - double(b.lo[k]);
                        widestName = raster::grassStepValues()[k].name;
                    }
            }
        }
        std::printf(
            "%-18s %6zu fragments, %6zu with a verdict (%.2f %%), paths %.2f per fragment (at most %zu), "
            "widest range %.3g (%s)\n",
            name.c_str(), fragments, certain, 100.0 * certain / std::max<std::size_t>(fragments, 1),
            double(paths) / std::max<std::size_t>(fragments, 1), maxPaths, widest, widestName);
        EXPECT_GT(fragments, 0u) << name;
        EXPECT_EQ(differing, 0u) << name;
        EXPECT_EQ(outside, 0u) << name;
        // The sun on the light set's pole (pole) and in its plane x = 0
        // (shadow_behind) lies on the lookup grid's cell edges and on
        // sample directions shared by many triangles: every fragment's light
        // lookup has more ways than kGrassPathBudget. Elsewhere such edges
        // are met by few fragments.
        // They are held to the bits and the ranges above, and to no share
        // of verdicts, so that a better verdict there fails nothing.
        if (name != "pole" && name != "shadow_behind") {
            EXPECT_GE(certain, fragments * 9 / 10) << name;
        }
    }
}

// What a GPU could compute that GLSL 4.50 §4.7.1 does not allow comes out
// outside: a quotient 3 ULP off (division is allowed 2.5), a sum
// reassociated where the shader's order is fixed (GLSL allows no
// reassociation: only contraction into fma), a term of a sum dropped. The
// values a GPU may give come out within beside each.
TEST(Precision, WhatGlslForbidsIsOutside) {
    // 1/3 rounds 1/3 ULP up: 2 ULP either side is within 2.5 ULP of the
    // exact quotient, 3 either side is not.
    const Float third = Float(1.0f) / Float(3.0f);
    const float q = 1.0f / 3.0f;
    EXPECT_TRUE(third.allows(steps(q, 2)) && third.allows(steps(q, -2)));
    EXPECT_FALSE(third.allows(steps(q, 3)));
    EXPECT_FALSE(third.allows(steps(q, -3)));
    // (a + b) + c against a + (b + c): 1 against 0.
    const float a = 1e8f, b = -1e8f, c = 1.0f;
    const Float ordered = (Float(a) + Float(b)) + Float(c);
    EXPECT_TRUE(ordered.allows((a + b) + c));
    EXPECT_FALSE(ordered.allows(a + (b + c))) << a + (b + c);
    // A weighted sum of four eigen-texture terms (eq. 4) with its last term
    // dropped; the sum contracted into fmas is allowed.
    const float w[4] = {0.61f, 0.27f, 0.09f, 0.03f}, t[4] = {0.8f, -0.35f, 1.7f, 0.52f};
    Float sum(0.0f);
    float contracted = 0.0f, dropped = 0.0f;
    for (int k = 0; k < 4; ++k) {
        sum = Float(w[k]) * Float(t[k]) + sum;
        contracted = std::fma(w[k], t[k], contracted);
        if (k < 3) dropped = w[k] * t[k] + dropped;
    }
    EXPECT_TRUE(sum.allows(contracted));
    EXPECT_FALSE(sum.allows(dropped)) << dropped;
    // Through the stored allowance, as parity judges a GPU: 3 ULP past the
    // quotient's own allowance is outside.
    raster::GrassStepBounds bounds;
    bounds.value.fill(q);
    bounds.lo.fill(third.lo);
    bounds.hi.fill(third.hi);
    std::uint16_t allowance[2 * sh::kGrassStepValues];
    raster::encodeAllowance(bounds, allowance);
    EXPECT_EQ(raster::stepVerdict(q, steps(q, 2), allowance), raster::StepVerdict::Within);
    EXPECT_EQ(raster::stepVerdict(q, steps(q, 3), allowance), raster::StepVerdict::Outside);
    // Bits, not ULP: +0 against -0 is a difference (within: 0 ULP), never
    // "the same".
    EXPECT_EQ(raster::stepVerdict(0.0f, -0.0f, allowance), raster::StepVerdict::Within);
}

// A range holds what each of its points allows: division and sqrt over
// ranges that cross a power of two, where a ULP doubles (the lowest
// allowed value then lies under that power, not under the range's end).
TEST(Precision, RangesHoldWhatTheirEndsAllow) {
    auto holds = [](const Float& range, const Float& point) {
        return interval::toDouble(range.lo) <= interval::toDouble(point.lo) &&
               interval::toDouble(point.hi) <= interval::toDouble(range.hi);
    };
    const auto a = samples(7, 2000);
    std::mt19937 rng(8);
    for (std::size_t i = 0; i < a.size(); ++i) {
        const int e = int(rng() % 40) - 20;
        const float b0 = steps(std::ldexp(1.0f, e), -int(rng() % 3) - 1), b1 = steps(b0, 4);  // across 2^e
        const Float b = Float::of(b0, b0, b1, false);
        for (const float n : {a[i], 1.0f, -1.0f}) {
            const Float q = Float(n) / b;
            EXPECT_TRUE(holds(q, Float(n) / Float(b0)) && holds(q, Float(n) / Float(b1))) << n << " / " << b0;
        }
        const Float r = interval::sqrt(b);
        EXPECT_TRUE(holds(r, interval::sqrt(Float(b0))) && holds(r, interval::sqrt(Float(b1)))) << b0;
    }
    // The case a review found: 1 / [1, 1 + 2^-23] allows 1 - 5 * 2^-24, which
    // is 2.5 ULP under 1 / 1.
    const Float q = Float(1.0f) / Float::of(1.0f, 1.0f, steps(1.0f, 1), false);
    EXPECT_TRUE(q.allows(std::bit_cast<float>(0x3F7FFFFBu)));
    EXPECT_FALSE(q.allows(std::bit_cast<float>(0x3F7FFFFAu)));
    // Past the largest float: the largest float or the infinity.
    const Float big = Float(0x1p100f) / Float(0x1p-30f);
    EXPECT_TRUE(big.allows(INFINITY) && big.allows(FLT_MAX));
}

// The compact allowance a kit stores: the side of a difference is found
// exactly (with denormals flushed, as the tests run), and a bound too far
// to count is no verdict, never "within".
TEST(Precision, AllowanceSidesAndSaturation) {
    DenormalsFlushed flushed;
    const float den = std::bit_cast<float>(0x80000001u);  // -1 denormal ULP
    const std::uint16_t below1[2] = {1, 0};
    EXPECT_EQ(raster::stepVerdict(-0.0f, den, below1), raster::StepVerdict::Within);
    const std::uint16_t above1[2] = {0, 1};
    EXPECT_EQ(raster::stepVerdict(-0.0f, den, above1), raster::StepVerdict::Outside);
    raster::GrassStepBounds b;
    b.value.fill(0.0f);
    b.lo.fill(-1e-9f);
    b.hi.fill(1e-9f);
    b.value[1] = 1.0f;
    b.lo[1] = steps(1.0f, -3);
    b.hi[1] = steps(1.0f, 2);
    std::uint16_t out[2 * sh::kGrassStepValues];
    raster::encodeAllowance(b, out);
    EXPECT_EQ(raster::stepVerdict(0.0f, 5.0f, &out[0]), raster::StepVerdict::NoVerdict);
    EXPECT_EQ(out[2], 3);
    EXPECT_EQ(out[3], 2);
    EXPECT_EQ(raster::stepVerdict(1.0f, steps(1.0f, 2), &out[2]), raster::StepVerdict::Within);
    EXPECT_EQ(raster::stepVerdict(1.0f, steps(1.0f, 3), &out[2]), raster::StepVerdict::Outside);
    EXPECT_EQ(raster::stepVerdict(1.0f, NAN, &out[2]), raster::StepVerdict::Outside);
}
