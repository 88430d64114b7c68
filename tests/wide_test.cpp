// The wide fragment stage (raster/wide_grass.h, docs/design.md §3): the
// shared shader compiled over lanes gives the scalar oracle's bits on every
// step value of every fragment, and whole renders are unchanged.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/denormals.h"
#include "base/error.h"
#include "raster/renderer.h"
#include "raster/wide_grass.h"
#include "shaders/glsl_wide.h"
#include "test_support.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

struct WideCheck {
    std::size_t fragments = 0, groups = 0, diverged = 0, valuesDiffering = 0;
};

// One test per width built (4, 8, 16). A width this CPU cannot run is a
// visible skip, with why (a 16-lane build on a CPU without AVX-512); with
// TURF_REQUIRE_LANES="8 16" (scripts/test names the widths /proc/cpuinfo
// shows the CPU runs) that skip is a failure, so a CPU check that wrongly says no
// cannot pass unseen.
class Width : public testing::TestWithParam<int> {
protected:
    void SetUp() override {
        std::string why;
        if (raster::grassLanesRun(GetParam(), &why)) return;
        const char* required = std::getenv("TURF_REQUIRE_LANES");
        if (required && namesWidth(required, GetParam()))
            FAIL() << GetParam() << " lanes are required here (TURF_REQUIRE_LANES=" << required
                   << ") but do not run: " << why;
        GTEST_SKIP() << GetParam() << " lanes: not run here: " << why;
    }
    // Whether the space-separated list names the width.
    static bool namesWidth(const std::string& list, int lanes) {
        std::istringstream ss(list);
        int w = 0;
        while (ss >> w)
            if (w == lanes) return true;
        return false;
    }
};

std::string widthName(const testing::TestParamInfo<int>& info) {
    return std::to_string(info.param) + "lanes";
}

// Every captured grass fragment, in groups of `lanes` in pixel order.
WideCheck checkSteps(const Frame& f, int lanes) {
    raster::RenderOptions o;
    o.captureGrass = true;
    const raster::RenderOutput r = raster::renderCpu(f, o);
    std::vector<sh::GrassInputs> in;
    const std::size_t pixels = std::size_t(r.fb.width) * r.fb.height;
    for (std::size_t p = 0; p < pixels; ++p)
        if (r.fb.capture[p * sh::kCaptureFloats + sh::kCaptureFloats - 1] != 0.0f)
            in.push_back(raster::capturedInputs(r.fb, p));
    WideCheck c;
    c.fragments = in.size();
    std::array<float, sh::kGrassStepValues> wide[raster::kMaxGrassLanes];
    for (std::size_t i = 0; i < in.size(); i += std::size_t(lanes)) {
        const int n = int(std::min<std::size_t>(std::size_t(lanes), in.size() - i));
        ++c.groups;
        if (!raster::shadeGrassStepsGroup(lanes, f, r.shadowMap, r.captureUniforms, &in[i], n, wide)) {
            ++c.diverged;
            continue;
        }
        for (int l = 0; l < n; ++l) {
            const auto scalar = raster::shadeGrassSteps(f, r.shadowMap, r.captureUniforms, in[i + l]);
            for (int k = 0; k < sh::kGrassStepValues; ++k)
                if (!test::sameBits(scalar[k], wide[l][k])) {
                    if (c.valuesDiffering++ < 5)
                        std::printf("%d lanes, fragment %zu: %s scalar %a wide %a\n", lanes, i + l,
                                    raster::grassStepValues()[k].name, double(scalar[k]), double(wide[l][k]));
                }
        }
    }
    return c;
}

}  // namespace

// The 4-lane width runs on every x86-64; 8 lanes where AVX2 does, 16 where
// AVX-512 does; no other width is built.
TEST(Wide, TheBaselineWidthRunsEverywhere) {
    EXPECT_TRUE(raster::grassLanesRun(1));
    EXPECT_TRUE(raster::grassLanesRun(4));
    EXPECT_FALSE(raster::grassLanesRun(2));
    EXPECT_FALSE(raster::grassLanesRun(32));
    const int lanes = raster::autoGrassLanes();
    EXPECT_TRUE(lanes == 1 || lanes == 8 || lanes == 16) << lanes;
    EXPECT_TRUE(raster::grassLanesRun(lanes));
}

// TURF_LANES_CPU plays an older CPU: x86-64-v3 (AVX2) runs 8 lanes and not
// 16, x86-64 neither, and a level turf does not know is an error that names
// the variable. (autoGrassLanes decides once per process: the CLI test
// checks what auto picks under each.)
TEST(Wide, APlayedCpuRunsOnlyItsWidths) {
    const bool real8 = raster::grassLanesRun(8), real16 = raster::grassLanesRun(16);
    std::string why;
    ASSERT_EQ(setenv("TURF_LANES_CPU", "x86-64-v3", 1), 0);
    EXPECT_FALSE(raster::grassLanesRun(16, &why));
    EXPECT_NE(why.find("plays a CPU without AVX-512"), std::string::npos) << why;
    EXPECT_EQ(raster::grassLanesRun(8), real8);
    EXPECT_TRUE(raster::grassLanesRun(4));
    ASSERT_EQ(setenv("TURF_LANES_CPU", "x86-64", 1), 0);
    EXPECT_FALSE(raster::grassLanesRun(8, &why));
    EXPECT_NE(why.find("plays a CPU without AVX2"), std::string::npos) << why;
    EXPECT_FALSE(raster::grassLanesRun(16));
    EXPECT_TRUE(raster::grassLanesRun(4));
    ASSERT_EQ(setenv("TURF_LANES_CPU", "pentium", 1), 0);
    try {
        raster::grassLanesRun(8);
        ADD_FAILURE() << "an unknown level was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("TURF_LANES_CPU"), std::string::npos) << e.what();
    }
    unsetenv("TURF_LANES_CPU");
    EXPECT_EQ(raster::grassLanesRun(8), real8);
    EXPECT_EQ(raster::grassLanesRun(16), real16);
}

// Every test scene's captured fragments, grouped at each width in pixel
// order: all 46 step values to the bit. No group diverges on these scenes:
// a lane-varying `if` added to the shader without pick() shows here (it
// costs speed, not bits).
TEST_P(Width, EveryStepValueOfEveryFragmentIsTheScalarBits) {
    {
        const int lanes = GetParam();
        for (const std::string& name : test::allScenes()) {
            const Frame f = test::loadFrame(name);
            const WideCheck c = checkSteps(f, lanes);
            std::printf("%2d lanes %-18s %7zu fragments, %5zu groups, %5zu diverged (%.1f %%)\n", lanes,
                        name.c_str(), c.fragments, c.groups, c.diverged,
                        c.groups ? 100.0 * c.diverged / c.groups : 0.0);
            EXPECT_EQ(c.valuesDiffering, 0u) << name << ", " << lanes << " lanes";
            EXPECT_GT(c.fragments, 0u) << name;
            EXPECT_EQ(c.diverged, 0u) << name << ", " << lanes
                                      << " lanes: a lane-varying branch in the shader (shaders/lanes.glsl)";
        }
    }
}

// The whole render, wide against one fragment at a time: the same bytes,
// and the counts say the wide stage ran.
TEST_P(Width, RendersAreByteIdenticalToOneFragmentAtATime) {
    {
        const int lanes = GetParam();
        for (const std::string& name : test::allScenes()) {
            const Frame f = test::loadFrame(name);
            raster::RenderOptions wide, scalar;
            wide.lanes = lanes;
            scalar.lanes = 1;
            const raster::RenderOutput a = raster::renderCpu(f, wide);
            const raster::RenderOutput b = raster::renderCpu(f, scalar);
            ASSERT_EQ(a.fb.color.size(), b.fb.color.size());
            if (std::memcmp(a.fb.color.data(), b.fb.color.data(), a.fb.color.size() * sizeof(glm::vec4)) != 0)
                ADD_FAILURE() << name << ", " << lanes << " lanes: the colour differs; images in "
                              << test::writeFailureImages("wide", name + "_" + std::to_string(lanes),
                                                          raster::toImage(a.fb), raster::toImage(b.fb));
            EXPECT_EQ(std::memcmp(a.fb.depth.data(), b.fb.depth.data(), a.fb.depth.size() * sizeof(float)), 0)
                << name << ", " << lanes << " lanes";
            EXPECT_GE(a.grassGroups.groups * std::uint64_t(lanes), a.grassFragments) << name;
            EXPECT_GT(a.grassGroups.groups, 0u) << name;
            EXPECT_EQ(b.grassGroups.groups, 0u) << name;
        }
    }
}

namespace {

// Fragment inputs no render makes: special values in every field,
// directions on the direction sets' hull vertices, between them and on the
// lookup grid's cell edges, uv on texel and tile edges. Seeded.
std::vector<sh::GrassInputs> fuzzedInputs(const Frame& f, unsigned seed, int count) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const float special[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 1e-30f, -1e-30f, 1e-45f, 3e38f, inf, -inf, nan};
    auto pick = [&](float normal) {
        return (rng() % 5 == 0) ? special[rng() % (sizeof special / sizeof special[0])] : normal;
    };
    // The sampled directions' paraboloid points (hull vertices among them).
    const glsl::sampler2D pts = f.btf.views.pointSampler();
    const int points = f.btf.views.topology[1 * 4 + 0] >= 0 ? int(f.btf.views.points.size() / 4) : 0;
    auto directionOf = [](float qx, float qy) {
        const float r2 = qx * qx + qy * qy, k = 1.0f / (1.0f + r2);
        return glm::vec3(2.0f * qx * k, 2.0f * qy * k, (1.0f - r2) * k);
    };
    const int grid = f.btf.views.topology[2];
    std::vector<sh::GrassInputs> out;
    for (int i = 0; i < count; ++i) {
        sh::GrassInputs in{};
        const int kind = int(rng() % 6);
        glm::vec3 v(u(rng), u(rng), std::abs(u(rng)));
        if (kind == 1 && points > 0) {  // a sampled direction, or halfway to the next
            const int a = int(rng() % unsigned(points)), b = (a + 1) % points;
            const float t = rng() % 2 ? 0.0f : 0.5f;
            v = directionOf(pts.texels[4 * a] + t * (pts.texels[4 * b] - pts.texels[4 * a]),
                            pts.texels[4 * a + 1] + t * (pts.texels[4 * b + 1] - pts.texels[4 * a + 1]));
        } else if (kind == 2 && grid > 0) {  // on a grid cell's edge
            const float e = -1.0f + 2.0f * float(rng() % unsigned(grid + 1)) / float(grid);
            v = rng() % 2 ? directionOf(e, 0.3f * u(rng)) : directionOf(0.3f * u(rng), e);
        } else if (kind == 3) {  // below the horizon, or along it
            v.z = rng() % 2 ? -std::abs(v.z) : 0.0f;
        }
        in.viewLocal = glm::vec3(pick(v.x), pick(v.y), pick(v.z));
        glm::vec3 l(u(rng), u(rng), std::abs(u(rng)) + (kind == 4 ? -1.0f : 0.0f));
        in.lightLocal = glm::vec3(pick(l.x), pick(l.y), pick(l.z));
        const float texel = 1.0f / float(f.grass.btfWidth);
        in.uv = kind == 5 ? glm::vec2(float(rng() % 9) * texel * 0.5f, 1.0f - float(rng() % 3) * texel)
                          : glm::vec2(pick(u(rng) * 3.0f), pick(u(rng) * 3.0f));
        in.worldPos = glm::vec3(pick(u(rng) * 4.0f), pick(u(rng) * 4.0f), pick(u(rng) * 0.2f));
        in.curvature = glm::vec3(pick(u(rng) * 2.0f), pick(u(rng)), pick(u(rng) * 2.0f));
        in.fragCoordZ = pick(std::abs(u(rng)));
        out.push_back(in);
    }
    return out;
}

}  // namespace

// Fuzzed fragment inputs (NaN, infinities, +-0, values denormals flush to
// zero, hull vertices and edges, grid cell edges, texel and tile edges)
// under every effect the fragment stage has: the wide stage, and the
// scalar path it falls back to where a group diverges, give the scalar
// bits on every output; where it stays wide, every step value too.
TEST_P(Width, FuzzedInputsUnderEveryEffectAreTheScalarBits) {
    struct Variant {
        const char* scene;
        void (*tweak)(GrassUniforms&);
    };
    const Variant variants[] = {
        {"flat_top", [](GrassUniforms&) {}},
        {"crest", [](GrassUniforms&) {}},
        {"shadow_behind", [](GrassUniforms& p) { p.selfShadows = 1; }},
        {"pyramid_far", [](GrassUniforms& p) { p.parallax = 1; }},
        {"far_field_lod", [](GrassUniforms& p) { p.nearestDirection = 1; }},
        {"parallax_samples",
         [](GrassUniforms& p) {
             p.seamBlending = 0;
             p.chroma = 0;
         }},
    };
    std::size_t groups = 0, diverged = 0;
    {
        const int lanes = GetParam();
        for (const Variant& v : variants) {
            const Frame f = test::loadFrame(v.scene);
            const raster::ShadowMap sm = raster::renderShadowMap(f);
            GrassUniforms p = f.grass;
            v.tweak(p);
            const std::vector<sh::GrassInputs> in = fuzzedInputs(f, 17u, 2048);
            std::array<float, sh::kGrassStepValues> wide[raster::kMaxGrassLanes];
            sh::GrassFragment out[raster::kMaxGrassLanes];
            std::size_t differing = 0;
            for (std::size_t i = 0; i < in.size(); i += std::size_t(lanes)) {
                const int n = int(std::min<std::size_t>(std::size_t(lanes), in.size() - i));
                ++groups;
                if (!raster::shadeGrassGroup(lanes, f, sm, p, &in[i], n, out)) ++diverged;
                const bool stepsWide = raster::shadeGrassStepsGroup(lanes, f, sm, p, &in[i], n, wide);
                for (int l = 0; l < n; ++l) {
                    const sh::GrassFragment s = raster::shadeGrass(f, sm, p, in[i + l]);
                    for (int k = 0; k < 4; ++k) differing += !test::sameBits(s.color[k], out[l].color[k]);
                    differing += !test::sameBits(s.depth, out[l].depth);
                    differing += s.keep != out[l].keep;
                    if (!stepsWide) continue;
                    const auto steps = raster::shadeGrassSteps(f, sm, p, in[i + l]);
                    for (int k = 0; k < sh::kGrassStepValues; ++k) {
                        if (test::sameBits(steps[k], wide[l][k])) continue;
                        if (differing++ < 5)
                            std::printf("%d lanes, %s fragment %zu: %s scalar %a wide %a\n", lanes, v.scene,
                                        i + l, raster::grassStepValues()[k].name, double(steps[k]),
                                        double(wide[l][k]));
                    }
                }
            }
            EXPECT_EQ(differing, 0u) << v.scene << ", " << lanes << " lanes";
        }
    }
    std::printf("%zu fuzzed groups, %zu diverged\n", groups, diverged);
    // The shader decides per group (shaders/lanes.glsl): fuzzed values that
    // disagree on a branch would only cost speed, but none does, and
    // docs/design.md §3 says so.
    EXPECT_EQ(diverged, 0u) << GetParam() << " lanes";
}

INSTANTIATE_TEST_SUITE_P(Wide, Width, testing::ValuesIn(raster::kGrassLaneWidths), widthName);

// The lane types' own rules: each operation is GLM's scalar one per lane,
// signed zeros and NaN included; a decision the lanes disagree on is
// recorded; integer division in a discarded lane never traps.
TEST(Wide, LaneOperationsAreGlmsScalarOnes) {
    using lanes::Bool;
    using lanes::Float;
    using lanes::Int;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float values[] = {0.0f, -0.0f, 1.0f, -2.5f, nan, -nan, std::numeric_limits<float>::infinity(),
                            3e38f};
    const int n = int(sizeof values / sizeof values[0]);
    // Read through a volatile, so that no compiler folds the lanes' NaNs at
    // compile time (clang's folding gives 0 / 0 the positive NaN, x86's
    // division the negative one: the TSan build saw the two).
    const volatile float* src = values;
    Float a, b;
    for (int l = 0; l < lanes::kLanes; ++l) {
        a.setLane(l, src[l % n]);
        b.setLane(l, src[(l / n + l * 3) % n]);
    }
    const Float mn = wide::min(a, b), mx = wide::max(a, b), ab = wide::abs(a), q = a / b;
    const Float sel = wide::pick(a < b, a, b);
    for (int l = 0; l < lanes::kLanes; ++l) {
        const float x = a.lane(l), y = b.lane(l);
        EXPECT_EQ(std::bit_cast<std::uint32_t>(mn.lane(l)), std::bit_cast<std::uint32_t>(glm::min(x, y)))
            << l;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(mx.lane(l)), std::bit_cast<std::uint32_t>(glm::max(x, y)))
            << l;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(ab.lane(l)), std::bit_cast<std::uint32_t>(glm::abs(x))) << l;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(q.lane(l)), std::bit_cast<std::uint32_t>(x / y)) << l;
        EXPECT_EQ(std::bit_cast<std::uint32_t>(sel.lane(l)), std::bit_cast<std::uint32_t>(x < y ? x : y))
            << l;
    }
    lanes::divergence() = false;
    Int same(7);
    if (same == 7) {
        EXPECT_FALSE(lanes::divergence());
    }
    Int mixed(0);
    mixed.setLane(3, 1);
    if (mixed > 0) {
        ADD_FAILURE() << "lane 0's decision is false";
    }
    EXPECT_TRUE(lanes::divergence());
    lanes::divergence() = false;
    const float arr[2] = {1.0f, 2.0f};
    EXPECT_EQ(arr[mixed], 1.0f);  // a subscript the lanes disagree on: lane 0's, recorded
    EXPECT_TRUE(lanes::divergence());
    lanes::divergence() = false;
    const Int quotient = Int(12) / mixed;  // lanes dividing by zero are discarded, never trap
    EXPECT_EQ(quotient.lane(3), 12);
    EXPECT_FALSE(lanes::divergence());
    // Division by one power of two for the whole group is a shift and a
    // mask where no lane is negative; C++'s truncation where one is.
    const int dividends[] = {0, 1, 1023, 1024, 1025, 70000, -1, -1025};
    for (int d : {1, 2, 64, 1024, 3, 100}) {
        for (int first = 0; first < 2; ++first) {
            Int a;
            for (int l = 0; l < lanes::kLanes; ++l) a.setLane(l, dividends[(first * 4 + l) % 8]);
            const Int div = a / d, rem = a % d, wrapped = (a + d) % Int(d);
            for (int l = 0; l < lanes::kLanes; ++l) {
                EXPECT_EQ(div.lane(l), a.lane(l) / d) << a.lane(l) << " / " << d;
                EXPECT_EQ(rem.lane(l), a.lane(l) % d) << a.lane(l) << " % " << d;
                EXPECT_EQ(wrapped.lane(l), (a.lane(l) + d) % d) << a.lane(l) << " wrapped by " << d;
            }
        }
    }
    // A uniform in lane form is its bits in every lane: -0 stays -0, and a
    // denormal stays itself even with denormals flushed (a broadcast texel
    // is one, and the scalar path reads it as it is).
    DenormalsFlushed flushed;
    const float denormal = std::numeric_limits<float>::denorm_min();
    for (float u : {-0.0f, denormal, -denormal, nan}) {
        volatile float v = u;  // not a constant the compiler folds
        const Float splat(v);
        for (int l = 0; l < lanes::kLanes; ++l)
            EXPECT_EQ(std::bit_cast<std::uint32_t>(splat.lane(l)), std::bit_cast<std::uint32_t>(u)) << u;
    }
}
