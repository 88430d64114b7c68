// The ground truth (truth/ground_truth.h): it agrees with the bake where the
// two must agree, plants a field without holes on curved terrain, and gives
// the same bits on any thread count.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "test_support.h"
#include "truth/ground_truth.h"
#include "truth/tile_truth.h"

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

TruthStats trace(const Scene& s, int spp, FloatImage* img = nullptr, TruthOptions o = {}) {
    Frame f = prepareFrame(s, testAsset());
    BakeConfig bake = bakeConfigFromJson(testAsset().bake, "test asset", BakeConfig{});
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
            truth += double(img.pixels[std::size_t(p) * 4 + c]) / 2.0;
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
    TruthOptions all;
    all.cull = false;
    TruthStats plane = trace(
        sceneFrom(cam, sun, R"({ "kind": "plane", "size": [2, 2], "resolution": [8, 8] })"), 1, nullptr, all);
    TruthStats hills =
        trace(sceneFrom(cam, sun,
                        R"({ "kind": "hills", "size": [2, 2], "resolution": [40, 40], "amplitude": 0.8 })"),
              1, nullptr, all);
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
    if (std::memcmp(one.pixels.data(), two.pixels.data(), one.pixels.size() * sizeof(float)) != 0)
        ADD_FAILURE() << "two threads differ from one; images in "
                      << test::writeFailureImages("truth", "threads", two, one);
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

namespace {

double maxAbsDifference(const FloatImage& a, const FloatImage& b) {
    double m = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        m = std::max(m, double(std::abs(a.pixels[i] - b.pixels[i])));
    return m;
}

const std::string kCornerCamera =
    R"({ "position": [2.0, 2.0, 0.7], "look_at": [3.2, 3.2, 0], "fov_y_deg": 40, "width": 48, "height": 32 })";
// Low enough that a blade's shadow reaches three tiles: outside the view, the
// culling margin must keep the blades that cast it.
const std::string kLowSun = R"({ "direction": [0.6, -0.8, 0.08], "radiance": [3, 3, 3] })";

}  // namespace

// Culling plants only the tiles the camera can see (with the shadow margin):
// looking at one corner of an 8 m field, most tiles go, and with the test
// bake (no bounces) the picture keeps every bit, low sun and all.
TEST(Truth, CullingDropsUnseenTilesAndKeepsThePicture) {
    Scene s = sceneFrom(kCornerCamera, kLowSun, R"({ "kind": "hills", "size": [8, 8], "resolution": [32, 32],
                                                     "amplitude": 0.2 })");
    TruthOptions all;
    all.cull = false;
    FloatImage culled, full;
    TruthStats c = trace(s, 2, &culled), f = trace(s, 2, &full, all);
    EXPECT_LT(c.estimate.tilesPlanted * 4, f.estimate.tilesPlanted) << "most tiles are out of view";
    EXPECT_EQ(c.estimate.tilesOverTerrain, f.estimate.tilesOverTerrain);
    if (maxAbsDifference(culled, full) != 0.0)
        ADD_FAILURE() << "culling changed the picture by up to " << maxAbsDifference(culled, full)
                      << "; images in " << test::writeFailureImages("truth", "culled", culled, full);
}

// On level ground every tile is the same blades shifted: blocks of tiles
// are one instanced scene, the same surface, so the same picture to float
// rounding of the vertex positions, at a fraction of the memory.
TEST(Truth, LevelBlocksAreInstancedWithTheSamePicture) {
    Scene s =
        sceneFrom(kCornerCamera, kLowSun, R"({ "kind": "plane", "size": [8, 8], "resolution": [4, 4] })");
    TruthOptions instanced, explicitBlades;
    instanced.cull = explicitBlades.cull = false;
    explicitBlades.instance = false;
    FloatImage inst, expl;
    TruthStats a = trace(s, 2, &inst, instanced), b = trace(s, 2, &expl, explicitBlades);
    EXPECT_GT(a.estimate.tilesInstanced, 0u);
    EXPECT_EQ(a.blades, b.blades) << "instancing plants the same field";
    EXPECT_LT(a.triangles * 4, b.triangles) << "but stores a fraction of it";
    test::expectTheSamePictureToRounding(inst, expl);
}

// A field that does not fit is refused before planting, with the estimate.
TEST(Truth, RefusesAFieldThatDoesNotFitBeforePlanting) {
    Scene s =
        sceneFrom(kCornerCamera, kLowSun, R"({ "kind": "hills", "size": [8, 8], "resolution": [32, 32] })");
    TruthOptions tiny;
    tiny.maxMemoryBytes = 1 << 20;
    try {
        trace(s, 1, nullptr, tiny);
        FAIL() << "a 1 MB limit must refuse the field";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--max-memory"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos) << "names the estimate: " << e.what();
    }
}

// A 4 km and a 1,000 km plane (issue 31): planned from the view's
// footprint, not from every tile of the terrain, so a near view plants a
// few thousand tiles of trillions at once; a view (or --no-cull) that takes
// in more tiles than turf plans is refused at once with the estimate.
// Before this, the 4 km plane did not finish planning in 90 s.
TEST(Truth, HugeFieldsArePlannedFromTheViewOrRefusedAtOnce) {
    BakeConfig bake = bakeConfigFromJson(testAsset().bake, "test asset", BakeConfig{});
    for (const char* size : {"4000", "1000000"}) {
        const std::string plane = std::string(R"({ "kind": "plane", "size": [)") + size + ", " + size +
                                  R"(], "resolution": [4, 4] })";
        SCOPED_TRACE(size);
        const Scene nearView = sceneFrom(kCornerCamera, kLowSun, plane);
        const Frame f = prepareFrame(nearView, testAsset());
        TruthOptions o;
        const auto t0 = std::chrono::steady_clock::now();
        const TruthEstimate e = estimateGroundTruth(f, bake, o);
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
        const double side = std::atof(size) / 0.25;
        EXPECT_EQ(double(e.tilesOverTerrain), side * side);
        EXPECT_GT(e.tilesPlanted, 0u);
        EXPECT_LT(e.tilesPlanted, 20000u);
        Scene farView = nearView;
        farView.camera.farPlane = 5000;
        farView.camera.lookAt = farView.camera.position + glm::vec3(1, 1, 0);
        for (bool cull : {true, false}) {
            TruthOptions c;
            c.cull = cull;
            const Frame ff = prepareFrame(cull ? farView : nearView, testAsset());
            const auto t1 = std::chrono::steady_clock::now();
            try {
                estimateGroundTruth(ff, bake, c);
                ADD_FAILURE() << "the far view" << (cull ? "" : " without culling") << " is planned";
            } catch (const InputError& err) {
                const std::string what = err.what();
                EXPECT_NE(what.find("would examine"), std::string::npos) << what;
                EXPECT_NE(what.find("blades"), std::string::npos) << "the estimate: " << what;
                EXPECT_NE(what.find(cull ? "camera.far" : "--no-cull"), std::string::npos) << what;
            }
            EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 2.0);
        }
    }
}

// Tiles too far from the origin for a float to hold their index are
// refused, not converted out of range.
TEST(Truth, TileIndicesPastAFloatAreRefused) {
    const Scene s = sceneFromJsonText(
        R"({ "camera": { "position": [0, -3, 1], "look_at": [0, 0, 0] },
             "terrain": { "kind": "plane", "size": [1000000, 1000000], "resolution": [2, 2] },
             "grass": { "btf": "preset:test", "tile_size": 0.01 } })",
        "truth_test", ".");
    BakeConfig bake = bakeConfigFromJson(testAsset().bake, "test asset", BakeConfig{});
    try {
        estimateGroundTruth(prepareFrame(s, testAsset()), bake, TruthOptions{});
        FAIL() << "no error";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("grass.tile_size"), std::string::npos) << e.what();
    }
}

// The newcomer's 200 m meadow seen from eye height: 160 M blades, planted
// as instanced level blocks, fits in well under a gigabyte and renders.
TEST(Truth, A200MetreMeadowFitsAndRenders) {
    Scene s = sceneFrom(R"({ "position": [0, -95, 1.7], "look_at": [0, 0, 1.2], "fov_y_deg": 50, "far": 500,
                             "width": 64, "height": 48 })",
                        kLowSun, R"({ "kind": "plane", "size": [200, 200], "resolution": [50, 50] })");
    FloatImage img;
    TruthStats st = trace(s, 1, &img);
    EXPECT_GT(st.blades, 50'000'000u);
    EXPECT_LT(st.estimate.bytes, std::uint64_t(1) << 30);
    double sum = 0;
    for (float v : img.pixels) sum += double(v);
    EXPECT_GT(sum, 0);
}

// The tile truth at texel resolution, at every texel centre with a baked
// view and light, is the bake's own estimate of that texel (the same tile,
// the same path, other random numbers): the means agree, and texel by texel
// the difference is the two estimates' noise. Per pixel with no footprint it
// samples points, not texel areas: the same mean, more spread.
TEST(TileTruth, AtTheSampledDirectionsItIsTheBake) {
    const BtfAsset& a = testAsset();
    const BakeConfig bake = bakeConfigFromJson(a.bake, "test asset", BakeConfig{});
    const int W = a.width, H = a.height, T = a.texels();
    for (const auto& [view, light] : {std::pair{0, 0}, std::pair{4, 3}}) {
        std::vector<TilePixel> px;
        for (int t = 0; t < T; ++t) {
            TilePixel p;
            p.uv = {(float(t % W) + 0.5f) / float(W) + 3.0f, (float(t / W) + 0.5f) / float(H) - 2.0f};
            p.viewLocal = a.views.directions[view] * 2.0f;  // need not be unit
            p.lightLocal = a.lights.directions[light];
            px.push_back(p);
        }
        TileTruthOptions o;
        o.samples = 16;
        o.texelResolution = true;
        const auto texel = renderTileTruth(bake, px, glm::vec3(1.0f), o);
        o.texelResolution = false;
        const auto point = renderTileTruth(bake, px, glm::vec3(1.0f), o);
        const int m = a.imageIndex(light, view);
        for (int c = 0; c < 3; ++c) {
            auto bakedAt = [&](int t) { return double(a.images[(std::size_t(m) * T + t) * 3 + c]); };
            double baked = 0, tt = 0, pt = 0;
            for (int t = 0; t < T; ++t) {
                baked += bakedAt(t);
                tt += double(texel[t][c]);
                pt += double(point[t][c]);
            }
            EXPECT_NEAR(tt / baked, 1.0, 0.03) << "view " << view << " light " << light << " channel " << c;
            EXPECT_NEAR(pt / baked, 1.0, 0.05) << "view " << view << " light " << light << " channel " << c;
            // Registered texel by texel: the mean square difference against
            // the bake is under the bake's variance (not its second moment,
            // which a constant image would satisfy; the rest is the two
            // estimates' noise), and clearly smaller than against the bake
            // shifted by one texel in any direction, or mirrored.
            const double mean = baked / T;
            double variance = 0;
            for (int t = 0; t < T; ++t) variance += (bakedAt(t) - mean) * (bakedAt(t) - mean);
            variance /= T;
            auto meanSquare = [&](int dx, int dy, bool mirror) {
                double d2 = 0;
                for (int t = 0; t < T; ++t) {
                    int x = t % W, y = t / W;
                    if (mirror) x = W - 1 - x;
                    x = (x + dx + W) % W;
                    y = (y + dy + H) % H;
                    const double d = double(texel[t][c]) - bakedAt(y * W + x);
                    d2 += d * d;
                }
                return d2 / T;
            };
            const double registered = meanSquare(0, 0, false);
            double nearestShift = 1e30;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx)
                    for (bool mirror : {false, true})
                        if (dx != 0 || dy != 0 || mirror)
                            nearestShift = std::min(nearestShift, meanSquare(dx, dy, mirror));
            std::printf(
                "view %d light %d channel %d: mean square difference / variance %.3f registered, %.3f "
                "at the nearest shift or mirror\n",
                view, light, c, registered / variance, nearestShift / variance);
            // Measured (seeded): 0.32 to 0.47 of the variance registered, the
            // nearest shift 0.80 to 1.69, the ratio of the two at most 0.59.
            EXPECT_LT(registered, 0.6 * variance) << "view " << view << " channel " << c;
            EXPECT_LT(registered, 0.7 * nearestShift) << "view " << view << " channel " << c;
        }
    }
}
