// Shadows (docs/design.md §5): the sun's shadow map and its filter, the bias
// rule, light from below the local horizon, the casters' planning, and the
// shadow of a tall occluder against the ground truth's.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/bake_config.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

// A 16 x 16 map looking straight down on [-1, 1]^2 (x, y) with depth z in
// [0, 1] -> window depth z: the caster occupies the left half at depth 0.25.
struct TestMap {
    int size = 16;
    std::vector<float> depth;
    glm::mat4 viewProj{1.0f};  // clip = (x, y, 2 z - 1, 1)
    TestMap() {
        depth.assign(std::size_t(size) * size, 1.0f);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size / 2; ++x) depth[std::size_t(y) * size + x] = 0.25f;
        viewProj[2][2] = 2.0f;
        viewProj[3][2] = -1.0f;
    }
    float visibility(glm::vec3 p) const {
        const glsl::sampler2D s{depth.data(), size, size, 1, 1};
        // Sun straight "up" the depth axis; a tiny texel size so the bias is negligible.
        return sh::sunVisibility(p, 1.0f, glm::vec3(0, 0, -1), viewProj, size, 1e-6f, s);
    }
};

// The ground truth of a frame whose BTF is `a`, at `spp` paths per pixel.
FloatImage truthOf(const Frame& f, const BtfAsset& a, int spp) {
    TruthOptions t;
    t.samplesPerPixel = spp;
    t.progress = false;
    return renderGroundTruth(f, bakeConfigFromJson(a.bake, "test asset", BakeConfig{}), t);
}

}  // namespace

TEST(Shadow, FilterIsExactlyLitOrShadowedAwayFromTheEdgeAndBetweenAcrossIt) {
    TestMap m;
    // Receivers deeper than the caster (z = 0.5 > 0.25).
    EXPECT_EQ(m.visibility(glm::vec3(-0.6f, 0.0f, 0.5f)), 0.0f) << "under the caster";
    EXPECT_EQ(m.visibility(glm::vec3(0.6f, 0.0f, 0.5f)), 1.0f) << "beside it";
    EXPECT_EQ(m.visibility(glm::vec3(-0.6f, 0.0f, 0.1f)), 1.0f) << "in front of it";
    EXPECT_EQ(m.visibility(glm::vec3(5.0f, 5.0f, 0.5f)), 1.0f) << "outside the map: no caster";
    // Across the edge (x = 0) the filter rises monotonically from 0 to 1.
    float last = -1;
    for (float x = -0.5f; x <= 0.5f; x += 0.01f) {
        const float v = m.visibility(glm::vec3(x, 0.1f, 0.5f));
        EXPECT_GE(v, last) << x;
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
        last = v;
    }
    EXPECT_EQ(m.visibility(glm::vec3(0.0f, 0.1f, 0.5f)), 0.5f) << "on the edge: half way";
}

TEST(Shadow, BiasGrowsWithTheAngleToTheSunAndStopsAtFourTexels) {
    const float texel = 0.01f;
    EXPECT_FLOAT_EQ(sh::shadowBias(1.0f, texel), texel);
    float last = 0;
    for (float c = 1.0f; c >= 0.0f; c -= 0.05f) {
        const float b = sh::shadowBias(c, texel);
        EXPECT_GE(b, last);
        last = b;
    }
    EXPECT_NEAR(sh::shadowBias(0.0f, texel), 9.0f * texel, 1e-6f) << "tan theta at most 4";
    EXPECT_EQ(sh::shadowBias(0.0f, texel), sh::shadowBias(0.1f, texel));
}

TEST(Horizon, DirectSunFadesToNothingBelowTheLowestSampledLight) {
    const float lowest = 0.26f;
    EXPECT_EQ(sh::sunAboveHorizon(1.0f, lowest), 1.0f);
    EXPECT_EQ(sh::sunAboveHorizon(lowest, lowest), 1.0f);
    EXPECT_FLOAT_EQ(sh::sunAboveHorizon(0.13f, lowest), 0.5f);
    EXPECT_EQ(sh::sunAboveHorizon(0.0f, lowest), 0.0f);
    EXPECT_EQ(sh::sunAboveHorizon(-0.5f, lowest), 0.0f);
    EXPECT_EQ(sh::sunAboveHorizon(std::nanf(""), lowest), 0.0f);
}

// A sun below every surface's horizon: the grass keeps the sky's part alone
// (the sky maps), the occluders their sky term; both are darker than in sun
// and neither is black (the bake had a sky).
TEST(Horizon, SunBelowTheHorizonLeavesTheSkyOnGrassAndRocksAlike) {
    Scene s = readScene(test::sceneFile("occluders"));
    const BtfAsset a = loadAsset(s.grass.btf);
    const Frame day = prepareFrame(s, a);
    s.sunDirection = glm::normalize(glm::vec3(0.5f, -0.4f, -0.2f));
    const Frame night = prepareFrame(s, a);
    EXPECT_NE(night.effects.summary().find("below the horizon"), std::string::npos)
        << night.effects.summary();
    raster::RenderOptions opt;
    opt.coverage = true;
    const auto rd = raster::renderCpu(day, opt), rn = raster::renderCpu(night, opt);
    double grassDay = 0, grassNight = 0, rockDay = 0, rockNight = 0;
    std::size_t grass = 0, rock = 0;
    for (std::size_t i = 0; i < rn.fb.color.size(); ++i) {
        const int d = rn.coverage.draw[i];
        if (d < 0 || rd.coverage.draw[i] != d) continue;
        const double ld = double(rd.fb.color[i].y), ln = double(rn.fb.color[i].y);
        if (d == raster::grassDrawIndex(night)) {
            grassDay += ld, grassNight += ln, ++grass;
        } else {
            rockDay += ld, rockNight += ln, ++rock;
        }
    }
    ASSERT_GT(grass, 1000u);
    ASSERT_GT(rock, 100u);
    std::printf("grass night/day %.3f, rocks %.3f\n", grassNight / grassDay, rockNight / rockDay);
    EXPECT_GT(grassNight, 0.0);
    EXPECT_GT(rockNight, 0.0);
    EXPECT_LT(grassNight / grassDay, 0.6) << "the grass no longer glows under a sun below the horizon";
    EXPECT_LT(rockNight / rockDay, 0.6);
    // Both keep about the sky's share: neither goes dark while the other stays lit.
    const double ratio = (grassNight / grassDay) / (rockNight / rockDay);
    EXPECT_GT(ratio, 0.3);
    EXPECT_LT(ratio, 3.0);
    // With no direct sun on flat ground the grass no longer depends on where
    // the sun is: another direction below the horizon gives the same bits.
    // (A rock's face turned down toward such a sun may still catch it where
    // the soil does not hide it, so the rocks are left out.)
    s.sunDirection = glm::normalize(glm::vec3(-0.7f, 0.3f, -0.05f));
    const auto rn2 = raster::renderCpu(prepareFrame(s, a), opt);
    std::size_t differ = 0, compared = 0;
    for (std::size_t i = 0; i < rn.fb.color.size(); ++i) {
        if (rn.coverage.draw[i] != raster::grassDrawIndex(night) ||
            rn2.coverage.draw[i] != rn.coverage.draw[i])
            continue;
        ++compared;
        differ += !(rn.fb.color[i] == rn2.fb.color[i]);
    }
    EXPECT_GT(compared, 1000u);
    EXPECT_EQ(differ, 0u);
}

TEST(Shadow, TheTerrainCastsOnlyWhereItCanShadowItself) {
    Scene s = readScene(test::sceneFile("hillside_low_sun"));
    const SceneGeometry hills = buildGeometry(s, 0.06f);
    EXPECT_TRUE(terrainMayShadowItself(hills.soil, s.sunDirection)) << "a low sun over hills";
    EXPECT_FALSE(terrainMayShadowItself(hills.soil, glm::vec3(0, 0, 1))) << "the sun overhead";
    s.terrain.kind = "plane";
    const SceneGeometry plane = buildGeometry(s, 0.06f);
    EXPECT_FALSE(terrainMayShadowItself(plane.soil, s.sunDirection));
    EXPECT_TRUE(terrainMayShadowItself(plane.soil, glm::normalize(glm::vec3(1, 0, -0.1f))))
        << "a sun below the horizon: the plane's far side shadows its near side (all of it)";
    // Not a graph (a triangle facing down): it may shadow itself under any sun.
    Mesh folded = plane.soil;
    std::swap(folded.indices[0], folded.indices[1]);
    EXPECT_TRUE(terrainMayShadowItself(folded, glm::vec3(0, 0, 1)));
}

// `auto` turns shadows off only where no caster's shadow can reach the view:
// an occluder behind the camera casts away from it.
TEST(Shadow, AutoSkipsTheMapWhenNoShadowCanReachTheView) {
    Scene s = readScene(test::sceneFile("tall_shadow"));
    const BtfAsset a = loadAsset(s.grass.btf);
    EXPECT_TRUE(prepareFrame(s, a).effects.shadows);
    s.occluders[0].translate = glm::vec3(0.0f, -3.5f, 0.0f);       // behind the camera
    s.sunDirection = glm::normalize(glm::vec3(0.0f, 0.8f, 0.3f));  // casts toward -y, away from the view
    const Frame f = prepareFrame(s, a);
    EXPECT_FALSE(f.effects.shadows) << f.effects.summary();
    EXPECT_EQ(raster::renderShadowMap(f).size, 1);
    // And on gives the same bits: the map is drawn, nothing in view reads a caster.
    s.effects.shadows = Toggle::On;
    const Frame on = prepareFrame(s, a);
    ASSERT_TRUE(on.effects.shadows);
    EXPECT_GT(raster::renderShadowMap(on).size, 1);
    const auto ra = raster::renderCpu(f), rb = raster::renderCpu(on);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ra.fb.color.size(); ++i) differ += !(ra.fb.color[i] == rb.fb.color[i]);
    EXPECT_EQ(differ, 0u);
    // The same occluder in front of the camera: auto keeps them.
    s.effects.shadows = Toggle::Auto;
    s.occluders[0].translate = glm::vec3(0.5f, 0.5f, 0.0f);
    EXPECT_TRUE(prepareFrame(s, a).effects.shadows);
}

// The truth's shadow and the render's fall in the same place: on the scene
// with one tall post and a low sun, the grass pixels that the post darkens
// by more than a quarter (each image against the same image without the
// post, 3 x 3 box-filtered; pixels within 2 of the post left out) are about
// as many and overlap to within a pixel (measured at 16 paths per pixel:
// 956 against 927 pixels, IoU 0.59 strict, 0.95 within 1 pixel, centroids
// 5.7 pixels apart along a band 140 pixels long).
TEST(Shadow, TallOccludersShadowFallsWhereTheTruthsDoes) {
    Scene with = readScene(test::sceneFile("tall_shadow"));
    Scene without = with;
    without.occluders.clear();
    const BtfAsset a = loadAsset(with.grass.btf);
    const Frame fw = prepareFrame(with, a), fo = prepareFrame(without, a);
    ASSERT_TRUE(fw.effects.shadows);
    raster::RenderOptions opt;
    opt.coverage = true;
    const auto rw = raster::renderCpu(fw, opt), ro = raster::renderCpu(fo, opt);
    const FloatImage tw = truthOf(fw, a, 16), to = truthOf(fo, a, 16);
    const int W = with.camera.width, H = with.camera.height;
    // Top row first for all four images (the framebuffer is bottom row first).
    auto lum = [&](auto get) {
        std::vector<double> l(std::size_t(W) * H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const glm::vec3 c = get(x, y);
                l[std::size_t(y) * W + x] =
                    0.2126 * double(c.x) + 0.7152 * double(c.y) + 0.0722 * double(c.z);
            }
        return l;
    };
    auto fromFb = [&](const raster::Framebuffer& fb) {
        return lum([&](int x, int y) { return glm::vec3(fb.color[fb.index(x, H - 1 - y)]); });
    };
    auto fromTruth = [&](const FloatImage& img) {
        const int n = int(img.channels.size());
        return lum([&](int x, int y) {
            const float* p = &img.pixels[(std::size_t(y) * W + x) * n];
            return glm::vec3(p[0], p[1], p[2]);
        });
    };
    const auto lrw = fromFb(rw.fb), lro = fromFb(ro.fb), ltw = fromTruth(tw), lto = fromTruth(to);
    auto drawAt = [&](int x, int y) { return rw.coverage.draw[rw.fb.index(x, H - 1 - y)]; };
    auto box = [&](const std::vector<double>& l, int x, int y) {
        double s = 0;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) s += l[std::size_t(y + dy) * W + x + dx];
        return s;
    };
    // Per pixel (3 x 3 box-filtered): shadowed where the luminance with the
    // post is below 3/4 of it without.
    std::vector<std::uint8_t> inR(std::size_t(W) * H, 0), inT(std::size_t(W) * H, 0),
        valid(std::size_t(W) * H, 0);
    for (int y = 3; y < H - 3; ++y)
        for (int x = 3; x < W - 3; ++x) {
            bool grass = true;
            for (int dy = -2; dy <= 2; ++dy)
                for (int dx = -2; dx <= 2; ++dx)
                    grass = grass && drawAt(x + dx, y + dy) == raster::grassDrawIndex(fw);
            const std::size_t i = std::size_t(y) * W + x;
            valid[i] = grass;
            inR[i] = grass && box(lrw, x, y) < 0.75 * box(lro, x, y);
            inT[i] = grass && box(ltw, x, y) < 0.75 * box(lto, x, y);
        }
    // The strict IoU, and one that forgives a pixel: a shadow pixel of one
    // mask matches when the other has one within 1 pixel (the band is a few
    // pixels tall, so one pixel of offset alone would halve a strict IoU).
    auto near = [&](const std::vector<std::uint8_t>& m, int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (m[std::size_t(y + dy) * W + x + dx]) return true;
        return false;
    };
    std::size_t both = 0, either = 0, nR = 0, nT = 0, matchedR = 0, matchedT = 0;
    double cxR = 0, cyR = 0, cxT = 0, cyT = 0;
    for (int y = 3; y < H - 3; ++y)
        for (int x = 3; x < W - 3; ++x) {
            const std::size_t i = std::size_t(y) * W + x;
            both += inR[i] && inT[i];
            either += inR[i] || inT[i];
            if (inR[i]) ++nR, matchedR += near(inT, x, y), cxR += x, cyR += y;
            if (inT[i]) ++nT, matchedT += near(inR, x, y), cxT += x, cyT += y;
        }
    ASSERT_GT(nT, 100u) << "the truth shows the post's shadow";
    ASSERT_GT(nR, 0u) << "the render shows none";
    const double iou = double(both) / double(either);
    const double tolerant = double(matchedR + matchedT) / double(nR + nT);
    const double shift = std::hypot(cxR / double(nR) - cxT / double(nT), cyR / double(nR) - cyT / double(nT));
    std::printf("centroids: render (%.1f, %.1f), truth (%.1f, %.1f)\n", cxR / double(nR), cyR / double(nR),
                cxT / double(nT), cyT / double(nT));
    std::printf(
        "shadow mask: render %zu px, truth %zu px; IoU %.3f, within 1 px %.3f; centroids %.2f px apart\n", nR,
        nT, iou, tolerant, shift);
    EXPECT_GT(tolerant, 0.85);
    // The truth's band starts nearer the post's foot, where the post also
    // hides the sky (not modelled: the sky maps know no occluders).
    EXPECT_LT(shift, 8.0);
    EXPECT_GT(double(nR), 0.7 * double(nT));
    EXPECT_LT(double(nR), 1.4 * double(nT));
}

// Grass shadows on what stands in it: the half-sunk ball of ball_close_up
// under a low sun. Some of its pixels change, none gets brighter, not all
// change (most of the ball stands above the layer), and closer to the ground truth (measured at 32
// paths per pixel: 489 of the ball's 3235 pixels change, none brighter;
// RMSE over the ball 0.0585 without, 0.0502 with).
TEST(Shadow, BladesShadeTheOccluderInsideTheLayerTowardTheTruth) {
    Scene s = readScene(test::sceneFile("ball_close_up"));
    s.sunDirection = glm::normalize(glm::vec3(0.6f, -0.2f, 0.35f));
    const BtfAsset a = loadAsset(s.grass.btf);
    Frame on = prepareFrame(s, a);
    ASSERT_TRUE(on.effects.grassShadows) << on.effects.summary();
    Frame off = on;
    off.effects.grassShadows = false;
    refreshShadow(off);
    raster::RenderOptions opt;
    opt.coverage = true;
    const auto ron = raster::renderCpu(on, opt), roff = raster::renderCpu(off, opt);
    const FloatImage truth = truthOf(on, a, 32);
    const int W = s.camera.width, H = s.camera.height, n = int(truth.channels.size());
    std::size_t ball = 0, brighter = 0, changed = 0;
    double seOn = 0, seOff = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = ron.fb.index(x, y);
            if (ron.coverage.draw[i] != 0 || roff.coverage.draw[i] != 0) continue;
            ++ball;
            const glm::vec4 c1 = ron.fb.color[i], c0 = roff.fb.color[i];
            changed += !(c1 == c0);
            brighter += c1.x > c0.x || c1.y > c0.y || c1.z > c0.z;
            const float* tp = &truth.pixels[(std::size_t(H - 1 - y) * W + x) * n];
            for (int k = 0; k < 3; ++k) {
                seOn += std::pow(double(c1[k]) - double(tp[k]), 2);
                seOff += std::pow(double(c0[k]) - double(tp[k]), 2);
            }
        }
    const double rmseOn = std::sqrt(seOn / double(3 * ball)), rmseOff = std::sqrt(seOff / double(3 * ball));
    std::printf("ball: %zu px, %zu changed (%zu brighter); RMSE against the truth %.4f without, %.4f with\n",
                ball, changed, brighter, rmseOff, rmseOn);
    ASSERT_GT(ball, 500u);
    EXPECT_GT(changed, 50u);
    EXPECT_EQ(brighter, 0u) << "the blades only take sun away";
    EXPECT_LT(changed, ball) << "above the layer nothing changes";
    EXPECT_LT(rmseOn, rmseOff);
}

// The paper's §5: a BTF baked without the blades' shadows, shadowed at run
// time from its depth maps, against the truth (which has real shadows) and
// against the same BTF left unshadowed. Measured: RMSE 0.0302 baked,
// 0.0306 shadow-free with the run-time term, 0.0383 without it; mean green
// 0.0904 / 0.1014 / 0.1274 (16-spp truth, 4-spp bakes of the test tile).
TEST(Shadow, RuntimeSelfShadowingOfAShadowFreeBtfApproachesTheTruth) {
    BakeConfig shadowed = presetConfig("test");
    shadowed.samplesPerTexel = 4;
    BakeConfig free = shadowed;
    free.effects.shadows = false;
    const BtfAsset a = bakeInMemory(shadowed), b = bakeInMemory(free);
    Scene s = sceneFromJsonText(
        R"({ "camera": { "position": [0, -1.4, 1.0], "look_at": [0, 0, 0], "fov_y_deg": 40, "width": 160, "height": 120 },
             "sun": { "direction": [0.6, 0.5, 0.45] }, "terrain": { "kind": "plane", "size": [8, 8], "resolution": [8, 8] },
             "grass": { "btf": "preset:test", "tile_size": 0.25 } })",
        "self-shadow test", ".");
    const Frame fa = prepareFrame(s, a), fb = prepareFrame(s, b);
    EXPECT_FALSE(fa.effects.selfShadows);
    ASSERT_TRUE(fb.effects.selfShadows) << fb.effects.summary();
    Frame fbOff = fb;
    fbOff.grass.selfShadows = 0;
    const FloatImage truth = truthOf(fa, a, 16);
    auto rmse = [&](const Frame& f) {
        const auto r = raster::renderCpu(f);
        const int W = s.camera.width, H = s.camera.height, n = int(truth.channels.size());
        double se = 0, mean = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const glm::vec4 c = r.fb.color[r.fb.index(x, H - 1 - y)];
                const float* tp = &truth.pixels[(std::size_t(y) * W + x) * n];
                for (int k = 0; k < 3; ++k) se += std::pow(double(c[k]) - double(tp[k]), 2);
                mean += double(c.y);
            }
        return std::make_pair(std::sqrt(se / (3.0 * W * H)), mean / double(W * H));
    };
    const auto baked = rmse(fa), runtime = rmse(fb), none = rmse(fbOff);
    std::printf(
        "RMSE against the truth: shadows baked %.4f, shadow-free + run time %.4f, shadow-free alone %.4f; "
        "mean green %.4f / %.4f / %.4f\n",
        baked.first, runtime.first, none.first, baked.second, runtime.second, none.second);
    EXPECT_LT(runtime.first, none.first);
    EXPECT_LT(runtime.second, none.second) << "the run-time shadows darken";
}
