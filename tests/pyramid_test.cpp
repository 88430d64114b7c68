// The BTF pyramid (btf/btf_textures.cpp, shaders/grass_additions.glsl pyramidLod and
// pyramidFootprint; docs/design.md §1.4): exact box-filtered levels, the
// level from the footprint, the coefficient level of detail that follows
// it, and what it is for.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <set>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

const BtfAsset& smallAsset() {
    static const BtfAsset a = loadAsset(test::sourceDir() / "tests" / "data" / "small.btf");
    return a;
}

FloatImage rgb(const raster::Framebuffer& fb) {
    return firstChannels(raster::toImage(fb), 3);
}

}  // namespace

TEST(Pyramid, LevelsTileTheAtlasWithoutOverlap) {
    EXPECT_EQ(pyramidLevelCount(32, 32), 6);
    EXPECT_EQ(pyramidLevelCount(128, 128), 8);
    EXPECT_EQ(pyramidLevelCount(48, 32), 5);  // 48 = 3 x 16: down to 3 x 2
    EXPECT_EQ(pyramidLevelCount(33, 32), 1);
    const int W = 64, H = 32, levels = pyramidLevelCount(W, H), atlasW = W + W / 2;
    std::set<std::pair<int, int>> used;
    for (int k = 0; k < levels; ++k) {
        const glm::ivec2 o = sh::levelOrigin(k, W, H);
        for (int y = 0; y < (H >> k); ++y)
            for (int x = 0; x < (W >> k); ++x) {
                ASSERT_LT(o.x + x, atlasW);
                ASSERT_LT(o.y + y, H);
                EXPECT_TRUE(used.insert({o.x + x, o.y + y}).second) << "level " << k << " overlaps";
            }
    }
}

// Every level's texel is the mean of the level-0 texels under it — the mean
// image, every eigen-texture, the sky maps — and level 0 keeps its bits.
// Depth: the fraction of samples holding a distance and their mean.
TEST(Pyramid, EachLevelIsTheBoxFilterOfLevelZero) {
    const BtfAsset& a = smallAsset();
    const BtfTextures flat = packBtf(a), p = packBtf(a, true);
    const int W = a.width, H = a.height, T = a.texels();
    ASSERT_EQ(p.levels, pyramidLevelCount(W, H));
    ASSERT_GT(p.levels, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            ASSERT_EQ(sh::texelFetch(flat.meanSampler(), glm::ivec2(x, y), 0),
                      sh::texelFetch(p.meanSampler(), glm::ivec2(x, y), 0));
            ASSERT_EQ(sh::texelFetch(flat.depthSampler(), glm::ivec3(x, y, 3), 0),
                      sh::texelFetch(p.depthSampler(), glm::ivec3(x, y, 3), 0));
        }
    const int view = 5;
    for (int k = 1; k < p.levels; ++k) {
        const int s = 1 << k;
        const glm::ivec2 o = sh::levelOrigin(k, W, H);
        for (int j = 0; j < (H >> k); j += 3)
            for (int i = 0; i < (W >> k); i += 2) {
                double mean = 0, eig = 0, sky = 0, reached = 0, dist = 0;
                for (int y = j * s; y < (j + 1) * s; ++y)
                    for (int x = i * s; x < (i + 1) * s; ++x) {
                        const std::size_t t = std::size_t(y) * W + x;
                        mean += double(a.mean[t * 3]);
                        eig += double(a.channels[0].eigen[std::size_t(2) * T + t]);  // eigen-texture 2
                        sky += double(a.sky[(std::size_t(view) * T + t) * 3]);
                        const float d = a.depth[std::size_t(view) * T + t];
                        if (d >= 0) reached += 1, dist += double(d);
                    }
                const double n = double(s) * s;
                const glm::ivec2 at(o.x + i, o.y + j);
                EXPECT_NEAR(sh::texelFetch(p.meanSampler(), at, 0).x, mean / n, 1e-6);
                EXPECT_NEAR(sh::texelFetch(p.eigenSampler(0), glm::ivec3(at.x, at.y, 0), 0).z, eig / n, 1e-7);
                EXPECT_NEAR(sh::texelFetch(p.skySampler(), glm::ivec3(at.x, at.y, view), 0).x, sky / n, 1e-6);
                const glm::vec4 dc = sh::texelFetch(p.depthSampler(), glm::ivec3(at.x, at.y, view), 0);
                EXPECT_NEAR(dc.y, reached / n, 1e-7);
                EXPECT_NEAR(dc.x, reached > 0 ? dist / reached : -1.0, 1e-5);
            }
    }
}

// Eq. 4 is linear: a level's mean plus its eigen-textures times an image's
// coefficients is the box filter of that image's level-0 reconstruction.
TEST(Pyramid, LevelsReconstructTheFilteredImages) {
    const BtfAsset& a = smallAsset();
    const BtfTextures p = packBtf(a, true);
    const int W = a.width, H = a.height, T = a.texels(), n = a.channels[0].count, m = 7;
    auto reconstruct = [&](int x, int y) {
        double v = double(a.mean[(std::size_t(y) * W + x) * 3]);
        for (int c = 0; c < n; ++c)
            v += double(a.channels[0].eigen[std::size_t(c) * T + std::size_t(y) * W + x]) *
                 double(a.channels[0].weights[std::size_t(m) * n + c]);
        return v;
    };
    const int k = 2, s = 4;
    const glm::ivec2 o = sh::levelOrigin(k, W, H);
    double worst = 0;
    for (int j = 0; j < (H >> k); ++j)
        for (int i = 0; i < (W >> k); ++i) {
            double filtered = 0;
            for (int y = j * s; y < (j + 1) * s; ++y)
                for (int x = i * s; x < (i + 1) * s; ++x) filtered += reconstruct(x, y);
            filtered /= double(s * s);
            double level = double(sh::texelFetch(p.meanSampler(), glm::ivec2(o.x + i, o.y + j), 0).x);
            for (int c = 0; c < n; ++c)
                level +=
                    double(sh::texelFetch(p.eigenSampler(0), glm::ivec3(o.x + i, o.y + j, c / 4), 0)[c % 4]) *
                    double(a.channels[0].weights[std::size_t(m) * n + c]);
            worst = std::max(worst, std::abs(level - filtered));
        }
    EXPECT_LT(worst, 1e-5);
}

// The level follows the footprint: near, level 0 alone (and the very bits
// of no pyramid); twice as far, one level up; between, a linear blend that
// meets both ends.
TEST(Pyramid, TheLevelFollowsTheFootprintContinuously) {
    Scene s;
    test::loadFrame("flat_top", &s);
    s.effects.pyramid = Toggle::On;
    const Frame f = prepareFrame(s, smallAsset());
    const sh::GrassParams& p = f.grass;
    ASSERT_GT(p.pyramidLevels, 1);
    const glm::vec3 up(0, 0, 1);
    // Straight down from height z: the side is z * pixelAngle * W / tileSize texels.
    auto at = [&](float side) {
        const float z = side * p.tileSize / (p.pixelAngle * float(p.btfWidth));
        return sh::pyramidLod(p.eye - glm::vec3(0, 0, z), up, p);
    };
    EXPECT_EQ(at(0.5f).level, 0);
    EXPECT_EQ(at(0.5f).frac, 0.0f);
    EXPECT_EQ(at(1.5f).level, 0);
    EXPECT_NEAR(at(1.5f).frac, 0.5f, 1e-4);
    EXPECT_EQ(at(2.01f).level, 1);
    EXPECT_NEAR(at(1.999f).frac, 1.0f, 2e-3);  // meets level 1 at weight 1 from below
    EXPECT_NEAR(at(2.01f).frac, 0.0f, 1e-2);
    EXPECT_EQ(at(5.0f).level, 2);
    EXPECT_EQ(at(1e6f).level, p.pyramidLevels - 1);
    EXPECT_EQ(at(1e6f).frac, 0.0f);
    // Grazing stretches the footprint along the view: a higher level.
    const glm::vec3 grazing = glm::normalize(glm::vec3(0.0f, 0.97f, 0.25f));
    const glm::vec3 mid = p.eye - glm::vec3(0, 0, 1.5f * p.tileSize / (p.pixelAngle * float(p.btfWidth)));
    EXPECT_EQ(sh::pyramidLod(mid, up, p).level, 0);
    EXPECT_EQ(sh::pyramidLod(mid, grazing, p).level, 1);  // side x 1 / sqrt(0.25)

    // A close-up scene at level 0 everywhere renders the same bits as no pyramid.
    Scene close = s;
    close.camera.position = glm::vec3(0.1f, -0.05f, 0.3f);
    close.camera.lookAt = glm::vec3(0.1f, 0.0f, 0.0f);
    close.effects.pyramid = Toggle::On;
    const Frame on = prepareFrame(close, smallAsset());
    close.effects.pyramid = Toggle::Off;
    const Frame off = prepareFrame(close, smallAsset());
    const auto a = raster::renderCpu(on).fb.color, b = raster::renderCpu(off).fb.color;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)), 0);
}

// The coefficient level of detail follows the level: never more than the
// scene's count, fewer at coarser levels, and what it leaves out at a level
// stays within what that count leaves out at level 0.
TEST(Pyramid, CoefficientCountsFollowTheLevelsEnergy) {
    const BtfTextures p = packBtf(smallAsset(), true);
    const int stored = p.counts[0];
    ASSERT_EQ(p.lumaLevelEnergy.size(), std::size_t(p.levels) * stored);
    // Level 0: each eigen-texture is a unit vector, so its energy is sum F'^2 / texels.
    for (int k = 1; k < p.levels; ++k)
        for (int c = 0; c < stored; ++c)
            EXPECT_LE(p.lumaLevelEnergy[std::size_t(k) * stored + c],
                      p.lumaLevelEnergy[std::size_t(c)] * (1 + 1e-9));
    const std::array<int, 8> all = levelCoefficients(p, stored);
    for (int n : all) EXPECT_EQ(n, stored);  // nothing is left out at level 0, so nothing anywhere
    const int coefY = stored / 2;
    const std::array<int, 8> n = levelCoefficients(p, coefY);
    EXPECT_EQ(n[0], coefY);
    double dropped0 = 0;
    for (int c = coefY; c < stored; ++c) dropped0 += p.lumaLevelEnergy[std::size_t(c)];
    for (int k = 1; k < p.levels; ++k) {
        EXPECT_LE(n[std::size_t(k)], n[std::size_t(k - 1)]);
        EXPECT_GE(n[std::size_t(k)], std::min(4, coefY));
        double dropped = 0;
        for (int c = n[std::size_t(k)]; c < stored; ++c)
            dropped += p.lumaLevelEnergy[std::size_t(k) * stored + c];
        EXPECT_LE(dropped, dropped0 * (1 + 1e-12)) << "level " << k;
    }
    EXPECT_LT(n[std::size_t(p.levels - 1)], coefY);  // the coarsest level needs fewer
}

// What it is for: a far pixel covers many texels; point-sampled, a finer
// BTF aliases more (the study: 128^2 worse than 64^2). Filtered, the finer
// BTF is no worse at any distance, and neither is worse than unfiltered:
// the far field, and flat_top seen straight down from 0.6, 2.2 and 6 m.
TEST(Pyramid, FinerTexelsAreNoLongerWorseAtAnyDistance) {
    BtfAsset assets[2];
    BakeConfig configs[2];
    for (int r = 0; r < 2; ++r) {
        BakeConfig c = presetConfig("demo");
        c.viewRings = presetConfig("test").viewRings;
        c.lightRings = presetConfig("test").lightRings;
        // The same paths per unit of tile (4x the texels, 4x the samples):
        // else the finer bake is the noisier, and up close, where nothing
        // is filtered, that alone makes it worse (measured: 0.0498 against
        // 0.0491 at 0.6 m with 2 samples each).
        c.width = c.height = r == 0 ? 32 : 64;
        c.samplesPerTexel = r == 0 ? 2 : 8;
        c.turnedContext = false;  // the periodic tile the measurements above were made with
        configs[r] = c;
        assets[r] = bakeInMemory(c);
    }
    std::vector<Scene> views;
    {
        Scene far = readScene(test::sceneFile("far_field_lod"));
        far.effects.lod = Toggle::Off;
        views.push_back(far);
        for (float z : {0.6f, 2.2f, 6.0f}) {
            Scene s = readScene(test::sceneFile("flat_top"));
            s.camera.position.z = z;
            views.push_back(s);
        }
    }
    for (Scene s : views) {
        s.grass.btf = "preset:demo";
        double err[2][2];
        // The truth traces the tile's blades: one for both resolutions.
        TruthOptions o;
        o.samplesPerPixel = 16;
        o.progress = false;
        s.effects.pyramid = Toggle::Off;
        const FloatImage truth = renderGroundTruth(prepareFrame(s, assets[0]), configs[0], o);
        for (int r = 0; r < 2; ++r) {
            for (int on = 0; on < 2; ++on) {
                s.effects.pyramid = on ? Toggle::On : Toggle::Off;
                err[r][on] = compareImages(rgb(raster::renderCpu(prepareFrame(s, assets[r])).fb), truth).rmse;
            }
        }
        std::printf("camera at (%.1f, %.1f, %.1f): rmse 32^2 %.4f -> %.4f filtered, 64^2 %.4f -> %.4f\n",
                    double(s.camera.position.x), double(s.camera.position.y), double(s.camera.position.z),
                    err[0][0], err[0][1], err[1][0], err[1][1]);
        EXPECT_LE(err[0][1], err[0][0] + 0.0005);
        EXPECT_LE(err[1][1], err[1][0] + 0.0005);
        EXPECT_LE(err[1][1], err[0][1] + 0.0005);  // the finer BTF filtered: no worse than the coarser
    }
}
