// The contract of `auto` (docs/design.md §5): it may skip an effect only
// where skipping cannot change a bit of the colour. Every test scene is
// rendered with each effect on `auto` and on `on`, and the two must agree.
#include <filesystem>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "raster/renderer.h"
#include "test_support.h"

using namespace turf;

namespace {

struct Knob {
    const char* name;
    Toggle Effects::*toggle;
};
const Knob kKnobs[] = {{"silhouettes", &Effects::silhouettes},
                       {"external_occlusion", &Effects::externalOcclusion},
                       {"seam_blending", &Effects::seamBlending},
                       {"chroma", &Effects::chroma},
                       {"shadows", &Effects::shadows}};

std::vector<std::filesystem::path> testScenes() {
    std::vector<std::filesystem::path> out;
    for (const auto& e : std::filesystem::directory_iterator(test::sourceDir() / "tests" / "scenes"))
        if (e.path().extension() == ".json") out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

bool decidedOn(const EffectPlan& p, const Knob& k) {
    const std::string n = k.name;
    return n == "silhouettes"          ? p.silhouettes
           : n == "external_occlusion" ? p.externalOcclusion
           : n == "seam_blending"      ? p.seamBlending
           : n == "shadows"            ? p.shadows && p.grassShadows
                                       : p.chroma;
}

// Renders `s` with knob k on auto and on; returns whether auto chose off.
bool expectAutoKeepsTheColour(Scene s, const BtfAsset& asset, const Knob& k, const std::string& what) {
    s.effects.*k.toggle = Toggle::Auto;
    Frame a = prepareFrame(s, asset);
    s.effects.*k.toggle = Toggle::On;
    Frame b = prepareFrame(s, asset);
    EXPECT_TRUE(decidedOn(b.effects, k));
    const auto ra = raster::renderCpu(a), rb = raster::renderCpu(b);
    // Bits, not float ==: -0 against +0 is a change.
    std::size_t differ = 0;
    for (std::size_t i = 0; i < ra.fb.color.size(); ++i)
        for (int c = 0; c < 4; ++c) {
            if (test::sameBits(ra.fb.color[i][c], rb.fb.color[i][c])) continue;
            ++differ;
            break;
        }
    if (differ != 0)
        ADD_FAILURE() << what << ": " << k.name << " auto (" << a.effects.summary() << ") changed " << differ
                      << " pixels; auto's picture, on's and the difference in "
                      << test::writeFailureImages("auto", what + "_" + k.name, raster::toImage(ra.fb),
                                                  raster::toImage(rb.fb));
    return !decidedOn(a.effects, k);
}

}  // namespace

TEST(Auto, NeverChangesTheColourOfAnyTestScene) {
    std::map<std::string, BtfAsset> assets;
    std::map<std::string, int> skipped;
    for (const auto& path : testScenes()) {
        const Scene s = readScene(path);
        if (!assets.count(s.grass.btf)) assets.emplace(s.grass.btf, loadAsset(s.grass.btf));
        for (const Knob& k : kKnobs)
            skipped[k.name] +=
                expectAutoKeepsTheColour(s, assets.at(s.grass.btf), k, path.filename().string());
    }
    // Not vacuous: auto does skip silhouettes and the depth offset somewhere.
    EXPECT_GT(skipped["silhouettes"], 0);
    EXPECT_GT(skipped["external_occlusion"], 0);
    EXPECT_LT(skipped["external_occlusion"], int(testScenes().size())) << "the occluder scenes keep it";
    EXPECT_GT(skipped["shadows"], 0);
    EXPECT_LT(skipped["shadows"], int(testScenes().size())) << "the occluder scenes keep them";
}

// Shadows: where the terrain can shadow itself, an occluder in view is
// reason enough to keep them on, whether or not grass is in view; the
// reason says which.
TEST(Auto, TheTerrainsShadowOnAnOccluderKeepsShadowsOn) {
    Scene s = readScene(test::sceneFile("hillside_low_sun"));
    const BtfAsset a = loadAsset(s.grass.btf);
    s.effects.shadows = Toggle::Auto;
    s.occluders.clear();
    Occluder ball;
    ball.kind = "sphere";
    ball.radius = 0.3f;
    ball.center = s.camera.position + glm::vec3(0, 0, 3);
    s.occluders.push_back(ball);
    // Looking straight up at the ball: no grass in view.
    s.camera.lookAt = ball.center;
    s.camera.up = glm::vec3(0, 1, 0);
    const Frame f = prepareFrame(s, a);
    ASSERT_TRUE(f.effects.terrainCastsShadows) << f.effects.summary();
    EXPECT_TRUE(f.effects.shadows) << f.effects.summary();
    EXPECT_NE(f.effects.summary().find("the terrain can shadow the 1 occluders in view"), std::string::npos)
        << f.effects.summary();
}

// Chroma: auto turns it off only for a BTF whose chroma is all zeros, and
// then the colour is the same bits as with it on.
TEST(Auto, ChromaOffOnlyForAGreyBtf) {
    Scene s = readScene(test::sceneFile("flat_top"));
    BtfAsset grey = loadAsset(s.grass.btf);
    for (std::size_t t = 0; t < grey.mean.size(); t += 3) grey.mean[t + 1] = grey.mean[t + 2] = 0;
    for (std::size_t t = 0; t < grey.sky.size(); t += 3) grey.sky[t + 1] = grey.sky[t + 2] = 0;
    for (int c = 1; c < 3; ++c) {
        std::fill(grey.channels[c].eigen.begin(), grey.channels[c].eigen.end(), 0.0f);
        std::fill(grey.channels[c].weights.begin(), grey.channels[c].weights.end(), 0.0f);
    }
    EXPECT_TRUE(expectAutoKeepsTheColour(s, grey, kKnobs[3], "flat_top, grey BTF"));
    // One chroma value not zero: auto keeps chroma on.
    BtfAsset skyColour = grey;
    grey.channels[1].weights[0] = 1e-7f;
    EXPECT_FALSE(expectAutoKeepsTheColour(s, grey, kKnobs[3], "flat_top, almost grey BTF"));
    // Grey images but a coloured sky: shadowed grass shows the sky's chroma.
    skyColour.sky[1] = 1e-3f;
    const Scene shadowed = readScene(test::sceneFile("tall_shadow"));
    EXPECT_FALSE(
        expectAutoKeepsTheColour(shadowed, skyColour, kKnobs[3], "tall_shadow, grey BTF, coloured sky"));
}

// The depth maps' sentinel (a bake with a travel limit) can carve a hole
// anywhere: auto keeps silhouettes on for such an asset even on flat ground.
TEST(Auto, SilhouettesStayOnWhenTheDepthMapsHoldTheSentinel) {
    Scene s = readScene(test::sceneFile("flat_top"));
    BtfAsset a = loadAsset(s.grass.btf);
    s.effects.silhouettes = Toggle::Auto;
    EXPECT_FALSE(prepareFrame(s, a).effects.silhouettes);
    a.depth[a.depth.size() / 2] = -1.0f;
    EXPECT_TRUE(prepareFrame(s, a).effects.silhouettes);
}
