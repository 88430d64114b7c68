// The ground truth (truth/ground_truth.h): it agrees with the bake where the
// two must agree, plants a field without holes on curved terrain, and gives
// the same bits on any thread count.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "truth/ground_truth.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "test_support.h"

using namespace turf;

namespace {

const BtfAsset& testAsset() {
    static const BtfAsset a = [] {
        BakeConfig c = presetConfig("test");
        c.storeImages = true;
        c.viewRings = {{0, 1}, {30, 6}};
        c.samplesPerTexel = 16;
        return bakeInMemory(c);
    }();
    return a;
}

Scene sceneFrom(const std::string& camera, const std::string& sun, const std::string& terrain) {
    return sceneFromJsonText(R"({ "camera": )" + camera + R"(, "sun": )" + sun + R"(, "terrain": )" +
                                 terrain + R"(, "grass": { "btf": "preset:test", "tile_size": 0.25 } })",
                             "truth_test", ".");
}

TruthStats trace(const Scene& s, int spp, FloatImage* img = nullptr) {
    Frame f = prepareFrame(s, testAsset());
    BakeConfig bake = bakeConfigFromJson(testAsset().bake, "test asset", BakeConfig{});
    TruthOptions o;
    o.samplesPerPixel = spp;
    o.progress = false;
    TruthStats st;
    FloatImage out = renderGroundTruth(f, bake, o, &st);
    if (img) *img = std::move(out);
    return st;
}

}  // namespace

// Straight down on a flat field with the sun at a baked light direction, the
// truth sees what the bake's zenith view saw under that light: the same
// tile, the same light path, so the same mean radiance up to sampling noise
// (measured: within 0.3 % per channel with this 16-sample bake).
TEST(Truth, FlatFieldFromAboveHasTheBakedImagesMeanRadiance) {
    const BtfAsset& a = testAsset();
    ASSERT_FALSE(a.images.empty());
    const int light = 1;  // theta 45
    const glm::vec3 L = a.lights.directions[light];
    char sun[160];
    std::snprintf(sun, sizeof sun, R"({ "direction": [%.9g, %.9g, %.9g], "radiance": [2, 2, 2] })",
                  double(L.x), double(L.y), double(L.z));
    Scene s = sceneFrom(R"({ "position": [0.05, 0.07, 24], "look_at": [0.05, 0.07, 0], "up": [0, 1, 0],
                             "fov_y_deg": 2, "near": 1, "far": 40, "width": 96, "height": 96 })",
                        sun, R"({ "kind": "plane", "size": [4, 4], "resolution": [4, 4] })");
    FloatImage img;
    trace(s, 4, &img);
    ASSERT_EQ(a.views.directions[0].z, 1.0f);  // view 0 is the zenith
    const int m = a.imageIndex(light, 0), T = a.texels();
    for (int c = 0; c < 3; ++c) {
        double baked = 0, truth = 0;
        for (int t = 0; t < T; ++t) baked += double(a.images[(std::size_t(m) * T + t) * 3 + c]);
        for (int p = 0; p < img.width * img.height; ++p)
            truth += double(img.pixels[std::size_t(p) * 3 + c]) / 2.0;
        baked /= T;
        truth /= img.width * img.height;
        EXPECT_NEAR(truth / baked, 1.0, 0.01)
            << "channel " << c << ": truth " << truth << ", baked " << baked;
    }
}

// Every tile whose roots lie on the terrain gets all its blades, flat or
// hilly: bending blades into the terrain's frame leaves no holes.
TEST(Truth, HillsPlantAsManyBladesAsAPlane) {
    const std::string cam = R"({ "position": [0, -3, 2], "look_at": [0, 0, 0], "width": 16, "height": 12 })";
    const std::string sun = R"({ "direction": [0.3, -0.4, 0.8], "radiance": [3, 3, 3] })";
    const int perTile = presetConfig("test").tile.blades;
    TruthStats plane =
        trace(sceneFrom(cam, sun, R"({ "kind": "plane", "size": [2, 2], "resolution": [8, 8] })"), 1);
    TruthStats hills =
        trace(sceneFrom(cam, sun,
                        R"({ "kind": "hills", "size": [2, 2], "resolution": [40, 40], "amplitude": 0.8 })"),
              1);
    EXPECT_EQ(plane.blades, std::uint64_t(64 * perTile));  // (2 m / 0.25 m)^2 tiles
    EXPECT_EQ(hills.blades, plane.blades);
    EXPECT_EQ(hills.triangles, plane.triangles);
}

TEST(Truth, SameBitsOnOneAndTwoThreads) {
    Scene s = readScene(test::sceneFile("occluders"));
    s.camera.width = 64;
    s.camera.height = 40;
    FloatImage one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        trace(s, 2, &one);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        trace(s, 2, &two);
    }
    ASSERT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_EQ(std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(float)), 0);
    double sum = 0;
    for (float v : one.pixels) {
        ASSERT_TRUE(std::isfinite(v));
        sum += double(v);
    }
    EXPECT_GT(sum, 0);
}

TEST(Truth, InterruptedLeavesNoImage) {
    Scene s = readScene(test::sceneFile("flat_top"));
    requestInterrupt();
    EXPECT_THROW(trace(s, 1), Interrupted);
    clearInterrupt();
}

TEST(Truth, AbsurdSamplesPerPixelIsAnInputError) {
    Scene s = readScene(test::sceneFile("flat_top"));
    EXPECT_THROW(trace(s, 0), InputError);
    EXPECT_THROW(trace(s, 1 << 20), InputError);
}
