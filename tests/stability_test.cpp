// The stability suite (docs/stability.md): hard inputs that must stay
// numerically stable, each with a defined result.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "bake/bake.h"
#include "bake/bake_config.h"
#include "base/denormals.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/json_reader.h"
#include "raster/cpu_shaders.h"
#include "raster/rasterizer.h"
#include "raster/renderer.h"
#include "test_support.h"
#include "tests/fuzz/fuzz_support.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

sh::GrassParams footprintParams(int w, int h, bool blend = true) {
    sh::GrassParams p{};
    p.btfWidth = w;
    p.btfHeight = h;
    p.seamBlending = blend ? 1 : 0;
    return p;
}

// Where the footprint's weights put the sample, in texels (wrap-aware).
double footprintCentre(const sh::TexelFootprint& f, int w) {
    double x = double(f.texel[0].x + f.w[1] + f.w[3]);  // x0 + ax
    return std::fmod(x + 0.5 + w, double(w));
}

}  // namespace

TEST(TextureCoordinates, ExactlyZeroOneNegativeAndFarFromTheOrigin) {
    flushDenormals();
    const int W = 128;
    auto p = footprintParams(W, W);
    for (float u : {0.0f, 1.0f, -1.0f, 0.5f / W, 1.0f - 0.5f / W, -0.25f, -1e-7f, 1e-7f}) {
        sh::TexelFootprint f = sh::texelFootprint(glm::vec2(u, u), p);
        float sum = 0;
        for (int k = 0; k < 4; ++k) {
            EXPECT_GE(f.texel[k].x, 0);
            EXPECT_LT(f.texel[k].x, W);
            EXPECT_GE(f.w[k], 0.0f);
            sum += f.w[k];
        }
        EXPECT_NEAR(sum, 1.0f, 1e-6f) << u;
        double want = std::fmod(double(u) * W + 1000.0 * W, double(W));
        double got = footprintCentre(f, W);
        double err = std::min(std::abs(got - want), W - std::abs(got - want));
        EXPECT_LT(err, 1e-3) << u;
    }
    // A terrain of kilometres at 0.25 m tiles: tile coordinates up to 4000.
    // Float keeps the sample within 0.07 texels of where it should be (128
    // texels a tile): bounded, and the weights still sum to 1.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> frac(0, 1);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
        double exact = 4000.0 + frac(rng);
        float u = float(exact);
        sh::TexelFootprint f = sh::texelFootprint(glm::vec2(u, 0.5f), p);
        double want = std::fmod(double(u) * W, double(W));  // where the float coordinate points
        double got = footprintCentre(f, W);
        worst = std::max(worst, std::min(std::abs(got - want), W - std::abs(got - want)));
        double wantExact = std::fmod(exact * W, double(W));
        EXPECT_LT(std::min(std::abs(got - wantExact), W - std::abs(got - wantExact)), 0.07);
    }
    EXPECT_LT(worst, 0.07);
}

TEST(Rasterization, VerticesApproachingTheEyeStayFinite) {
    const int W = 64, H = 64;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 3000; ++i) {
        raster::ClipVertex v[3];
        for (auto& x : v) {
            float w = std::pow(10.0f, -8.0f * std::abs(u(rng)));  // w from 1 down to 1e-8
            if (u(rng) < -0.8f) w = -w;                           // some behind the eye
            x.position = glm::vec4(u(rng) * 2, u(rng) * 2, u(rng) * w, w);
            x.varyings[0] = u(rng);
        }
        std::vector<raster::SetupTriangle> st;
        raster::setupTriangle(v[0], v[1], v[2], 1, W, H, 0, st);
        for (const auto& s : st)
            for (int k = 0; k < s.numPlanes; ++k) {
                ASSERT_TRUE(std::isfinite(s.a0[k]) && std::isfinite(s.dadx[k]) && std::isfinite(s.dady[k]));
            }
    }
}

TEST(Rasterization, DepthKeepsItsOrderNearTheFarPlane) {
    // Two parallel quads at 99 % and 99.5 % of the far distance: the nearer
    // wins on every pixel.
    const float n = 0.05f, f = 500.0f;
    glm::mat4 proj = glm::mat4(1);
    proj[2][2] = -(f + n) / (f - n);
    proj[2][3] = -1;
    proj[3][2] = -2 * f * n / (f - n);
    proj[3][3] = 0;
    auto quad = [&](float z, const raster::FragmentProgram* prog) {
        raster::Draw d;
        d.program = prog;
        for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
            raster::ClipVertex v;
            v.position = proj * glm::vec4(c.x * -z, c.y * -z, z, 1);
            d.vertices.push_back(v);
        }
        d.indices = {0, 1, 2, 0, 2, 3};
        return d;
    };
    struct Solid : raster::FragmentProgram {
        glm::vec4 c;
        explicit Solid(glm::vec4 col) : c(col) {}
        bool shade(raster::FragmentContext& fc) const override {
            fc.fragColor = c;
            return true;
        }
        bool writesDepth() const override { return false; }
    };
    Solid nearer({1, 0, 0, 1}), farther({0, 1, 0, 1});
    for (bool nearFirst : {true, false}) {
        raster::Framebuffer fb(32, 32, glm::vec4(0));
        std::vector<raster::Draw> draws;
        draws.push_back(quad(nearFirst ? -0.99f * f : -0.995f * f, nearFirst ? &nearer : &farther));
        draws.push_back(quad(nearFirst ? -0.995f * f : -0.99f * f, nearFirst ? &farther : &nearer));
        raster::rasterize(fb, draws);
        for (const auto& c : fb.color) ASSERT_EQ(c, glm::vec4(1, 0, 0, 1));
        for (float d : fb.depth) ASSERT_LT(d, 1.0f);
    }
}

TEST(DepthOffset, NearTheNearPlaneAndBeyondTheFarPlaneIsDefined) {
    flushDenormals();
    Frame fr = test::loadFrame("occluders");
    sh::GrassParams p{};
    p.viewProj = fr.grass.viewProj;
    p.eye = fr.grass.eye;
    p.tileSize = fr.grass.tileSize;
    p.layerHeight = fr.grass.layerHeight;
    p.depthOffset = 1;
    const glm::vec3 forward = glm::normalize(fr.scene.camera.lookAt - fr.scene.camera.position);
    for (float dist : {fr.scene.camera.nearPlane * 1.001f, 1.0f, 0.999f * fr.scene.camera.farPlane,
                       2.0f * fr.scene.camera.farPlane}) {
        glm::vec3 wp = fr.grass.eye + forward * dist;
        glm::vec4 c = p.viewProj * glm::vec4(wp, 1);
        float z = c.z / c.w * 0.5f + 0.5f;
        const glm::vec2 cd(1.0f, 0.3f);
        float d = sh::offsetDepth(sh::bladePoint(wp, glm::vec3(0, 0, 1), cd, p), cd, z, p);
        EXPECT_TRUE(std::isfinite(d)) << dist;
        EXPECT_GE(d, z) << "the offset only moves away from the eye";
    }
    // No coverage (every sample -1), or a zero view vector: the fragment
    // keeps its own depth.
    const glm::vec2 none(0.0f, 0.0f), half(1.0f, 0.5f);
    EXPECT_EQ(
        sh::offsetDepth(sh::bladePoint(glm::vec3(1, 1, 0), glm::vec3(0, 0, 1), none, p), none, 0.25f, p),
        0.25f);
    float d = sh::offsetDepth(sh::bladePoint(fr.grass.eye + forward, glm::vec3(0), half, p), half, 0.3f, p);
    EXPECT_TRUE(std::isfinite(d));
}

TEST(Bake, TheTilingIsPeriodicAcrossTheTileEdge) {
    // Shift every blade by exactly one texel: the depth maps (centre rays,
    // no jitter) shift by one texel with wrap-around, blades on and across
    // the tile edge included.
    BakeConfig c = presetConfig("test");
    c.width = c.height = 32;
    c.storeImages = false;
    BakeConfig s = c;
    s.tile.offset = {1.0f / 32.0f, 0.0f};
    BtfAsset a = bakeInMemory(c), b = bakeInMemory(s);
    const int W = 32, T = W * W;
    std::size_t same = 0, total = 0;
    for (int v = 0; v < a.views.size(); ++v)
        for (int y = 0; y < W; ++y)
            for (int x = 0; x < W; ++x) {
                float da = a.depth[std::size_t(v) * T + y * W + x];
                float db = b.depth[std::size_t(v) * T + y * W + (x + 1) % W];
                ++total;
                same += (da == -1.0f && db == -1.0f) || std::abs(da - db) < 1e-4f;
            }
    EXPECT_GT(double(same) / double(total), 0.998) << same << " of " << total;
    for (float d : a.depth) ASSERT_TRUE(d == -1.0f || (d >= 0 && std::isfinite(d)));
}

TEST(Bake, GrazingRaysAtTheLastRingAndZeroWidthTipsStayFinite) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {60, 6}, {89, 8}};  // almost horizontal views
    c.lightRings = {{0, 1}, {89.5f, 6}};
    c.tile.segments = 1;  // one triangle per blade, down to its tip
    c.coefficients = {8, 2, 2};
    c.storeImages = true;
    BtfAsset a = bakeInMemory(c);
    for (float v : a.images) ASSERT_TRUE(std::isfinite(v) && v >= 0);
    for (float d : a.depth) ASSERT_TRUE(d == -1.0f || (d >= 0 && std::isfinite(d)));
    for (const auto& ch : a.channels)
        for (float w : ch.weights) ASSERT_TRUE(std::isfinite(w));
}

// Bad input (docs/stability.md, "Bad input"): every number narrowed from JSON
// is checked first, and every input a fuzz run found stays a test.

namespace {

std::string readerError(const nlohmann::json& j, const std::function<void(JsonReader&)>& read) {
    try {
        JsonReader r(j, "f.json", "");
        read(r);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(BadInput, JsonReaderNarrowsOnlyCheckedNumbers) {
    using nlohmann::json;
    auto integer = [](JsonReader& r) { r.requiredInteger("n", 0, 100); };
    // nlohmann keeps an integer literal beyond 2^64 as a float, and get<int>()
    // of a float casts; both are refused here, naming what was found.
    EXPECT_EQ(readerError(json::parse(R"({"n": 404444444444444444444444444444444444443})"), integer),
              "f.json: n: is 4.04444e+38, outside [0, 100]");
    EXPECT_EQ(readerError({{"n", 2.5}}, integer), "f.json: n: must be an integer, found 2.5");
    EXPECT_EQ(readerError({{"n", 7.0}}, integer), "f.json: n: must be an integer, found 7.0 (a real number)");
    EXPECT_EQ(readerError({{"n", "7"}}, integer), "f.json: n: must be an integer, found a string");
    EXPECT_EQ(readerError({{"n", true}}, integer), "f.json: n: must be an integer, found a boolean");
    EXPECT_EQ(readerError({{"n", 18446744073709551615ULL}}, integer),
              "f.json: n: is 18446744073709551615, outside [0, 100]");
    EXPECT_EQ(readerError({{"n", std::numeric_limits<std::int64_t>::min()}}, integer),
              "f.json: n: is -9223372036854775808, outside [0, 100]");
    EXPECT_EQ(readerError({}, integer), "f.json: n: missing");
    EXPECT_EQ(readerError({{"n", 100}}, integer), "");
    // A real number beyond float's range never reaches a float.
    EXPECT_EQ(readerError({{"x", 1e300}}, [](JsonReader& r) { r.number("x", 0, -1e30, 1e30); }),
              "f.json: x: is 1e+300, outside [-1e+30, 1e+30]");
    // Lists and tuples name the entry.
    auto tuples = [](JsonReader& r) { r.integerTuples<2>("t", 0, 9, 1, 3); };
    EXPECT_EQ(readerError({{"t", {{1, 2}, {3, 4.5}}}}, tuples),
              "f.json: t[1][1]: must be an integer, found 4.5");
    EXPECT_EQ(readerError({{"t", {{1, 2}, {3}}}}, tuples), "f.json: t[1]: must be an array of 2 integers");
    EXPECT_EQ(readerError({{"t", json::array()}}, tuples), "f.json: t: has 0 entries, expected 1 to 3");
    EXPECT_EQ(readerError({{"t", {{"a", 1}}}}, tuples), "f.json: t: must be an array");
    EXPECT_EQ(readerError({{"t", {{0, 1}, {2, 3}}}}, tuples), "");
    EXPECT_EQ(readerError({{"l", {1, -2}}}, [](JsonReader& r) { r.integerList("l", 0, 9, 2, 2); }),
              "f.json: l[1]: is -2, outside [0, 9]");
    EXPECT_EQ(readerError({{"l", {0.5, 1e39}}}, [](JsonReader& r) { r.numberList("l", 0, 1e30, 0, 8); }),
              "f.json: l[1]: is 1e+39, outside [0, 1e+30]");
    EXPECT_EQ(
        readerError({{"v", {{0.1, 0.2, 1e300}}}}, [](JsonReader& r) { r.numberTuples<3>("v", -2, 2, 1, 1); }),
        "f.json: v[0][2]: is 1e+300, outside [-2, 2]");
}

TEST(BadInput, BakeConfigRingsAreCheckedBeforeNarrowing) {
    // A ring count beyond int's range used to wrap (get<int>() of 4294967302
    // is 6, a valid ring); a theta beyond float's range was cast.
    auto errorOf = [](const nlohmann::json& rings) {
        try {
            bakeConfigFromJson({{"views", {{"rings", rings}}}}, "cfg.json", presetConfig("test"));
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(errorOf({{0, 1}, {30, 4294967302LL}}),
              "cfg.json: views.rings[1][1]: is 4294967302, outside [1, 360]");
    EXPECT_EQ(errorOf({{0, 1}, {1e300, 6}}), "cfg.json: views.rings[1][0]: is 1e+300, outside [0, 90]");
    EXPECT_EQ(errorOf({{0, 1}, {30, 6}}), "");
}

TEST(BadInput, EveryFuzzRegressionInputIsRefusedOrRead) {
    // tests/data/regressions/<target>/: every input a fuzz run found, run
    // through the same harness as that fuzz target (tests/fuzz/fuzz_support.h).
    // Each is read or refused with an InputError; under the sanitizer build
    // (scripts/test) also without a sanitizer report.
    namespace fs = std::filesystem;
    const fs::path root = test::sourceDir() / "tests" / "data" / "regressions";
    ASSERT_TRUE(fs::is_directory(root)) << root;
    std::vector<fs::path> inputs;
    for (const auto& t : fs::directory_iterator(root)) {
        ASSERT_TRUE(t.is_directory()) << t.path() << ": inputs go in a folder named after their fuzz target";
        for (const auto& f : fs::directory_iterator(t.path())) inputs.push_back(f.path());
    }
    std::sort(inputs.begin(), inputs.end());
    ASSERT_FALSE(inputs.empty());
    for (const fs::path& p : inputs) {
        const std::string target = p.parent_path().filename().string();
        try {
            EXPECT_TRUE(fuzz::run(target, readFileBytes(p))) << p << ": no fuzz target \"" << target << "\"";
        } catch (const InputError&) {
        } catch (const std::exception& e) {
            ADD_FAILURE() << p << ": not an InputError: " << e.what();
        }
    }
    std::printf("%zu regression inputs\n", inputs.size());
}

// fuzz_exr found a 272-byte EXR whose first header attribute claims 1.9 GB:
// OpenEXR took 12 s and 2 GB to give up. The header walk in readExr
// (base/float_image.cpp checkExrHeader) refuses it at once, naming it.
TEST(BadInput, ExrHeaderClaimingMoreThanTheFileIsRefusedAtOnce) {
    const auto p = test::sourceDir() / "tests" / "data" / "regressions" / "exr" /
                   "exr-header-attribute-larger-than-file.exr";
    const auto t0 = std::chrono::steady_clock::now();
    try {
        readExr(p, 4, 4, 1, "mean");
        FAIL() << "a header attribute past the end of the file must be refused";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("claims 1869181811 bytes"), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}
