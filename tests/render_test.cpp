// Whole renders of the CPU oracle: golden images (to the bit), thread-count
// invariance, effects that a scene cannot show, and trace.
#include <algorithm>
#include <bit>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "base/float_image.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "test_support.h"

using namespace turf;
namespace fs = std::filesystem;

namespace {

std::vector<float> renderPixels(const Frame& f) {
    return raster::toImage(raster::renderCpu(f).fb).pixels;
}

bool sameBits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace

class Golden : public ::testing::TestWithParam<const char*> {};

// Regenerate with scripts/update-goldens (see reference_images/README.md).
TEST_P(Golden, MatchesReferenceToTheBit) {
    const std::string name = GetParam();
    Frame f = test::loadFrame(name);
    FloatImage actual = raster::toImage(raster::renderCpu(f).fb);
    const fs::path ref = test::sourceDir() / "reference_images" / (name + ".exr");
    if (const char* u = std::getenv("TURF_UPDATE_GOLDENS"); u && std::string(u) == "1") {
        writeExr(ref, actual);
        GTEST_SKIP() << "regenerated " << ref;
    }
    ASSERT_TRUE(fs::exists(ref)) << ref << " is missing: run scripts/update-goldens";
    FloatImage expected = readExr(ref, actual.width, actual.height, 4, name);
    std::size_t differing = 0;
    double maxErr = 0;
    for (std::size_t p = 0; p < std::size_t(actual.width) * actual.height; ++p) {
        bool d = false;
        for (int c = 0; c < 4; ++c) {
            float a = actual.pixels[p * 4 + c], e = expected.pixels[p * 4 + c];
            if (std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(e)) d = true;
            maxErr = std::max(maxErr, double(std::abs(a - e)));
        }
        differing += d;
    }
    const std::string out = differing ? test::writeFailureImages("golden", name, actual, expected) : "";
    EXPECT_EQ(differing, 0u) << name << ": " << differing << " pixels differ (max " << maxErr
                             << "); actual, expected and difference images in " << out;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Golden, ::testing::ValuesIn(test::kGoldenScenes));

TEST(Render, SameBitsOnOneTwoAndEightThreads) {
    for (const char* name : {"crest", "occluders"}) {
        Frame f = test::loadFrame(name);
        std::vector<float> ref;
        for (int threads : {1, 2, 8}) {
            tbb::global_control g(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
            auto px = renderPixels(f);
            if (ref.empty()) ref = px;
            EXPECT_TRUE(sameBits(ref, px)) << name << " on " << threads << " threads";
        }
        EXPECT_TRUE(sameBits(ref, renderPixels(f))) << "a second run differs";
    }
}

// What auto may skip: tests/auto_test.cpp; silhouettes: tests/silhouette_test.cpp.

TEST(Render, ChromaOffGivesGrey) {
    Frame f = test::loadFrame("flat_top");
    f.grass.chroma = 0;
    f.grass.sunRadiance = glm::vec3(1.0f);
    f.background = glm::vec3(0.3f);
    auto r = raster::renderCpu(f);
    for (const auto& c : r.fb.color) {
        EXPECT_FLOAT_EQ(c.x, c.y);
        EXPECT_FLOAT_EQ(c.y, c.z);
    }
}

TEST(Trace, EndsInTheValueRenderWrote) {
    for (const char* name : {"occluders", "crest", "grazing", "far_field_lod", "nearest"}) {
        Frame f = test::loadFrame(name);
        int grassPixels = 0;
        for (int y = 10; y < 160; y += 37)
            for (int x = 7; x < 240; x += 53) {
                std::string t = raster::tracePixel(f, x, y);
                if (t.find("no grass fragment") != std::string::npos) continue;
                ++grassPixels;
                EXPECT_NE(t.find("the same bits"), std::string::npos) << name << " " << x << "," << y << "\n"
                                                                      << t;
            }
        EXPECT_GT(grassPixels, 3) << name;
    }
}

// With fractional coverage a partial pixel is pass 2's fragment composited
// over pass 1's pixel: trace follows the pass that drew it and ends in the
// composite's bits, alpha included (it compared pass 0's colour before).
TEST(Trace, EndsInTheCompositeWithFractionalCoverage) {
    Frame f = test::loadFrame("crest");
    f.effects.fractionalCoverage = true;
    const raster::RenderOutput r = raster::renderCpu(f);
    const int W = r.fb.width, H = r.fb.height;
    int partial = 0, whole = 0;
    for (int yTop = 0; yTop < H; ++yTop)
        for (int x = 0; x < W; x += 3) {
            const float a = r.fb.color[r.fb.index(x, H - 1 - yTop)].w;
            const bool isPartial = a > 0.0f && a < 1.0f;
            if (isPartial ? partial >= 12 : (a != 1.0f || whole >= 6 || (x + yTop) % 29 != 0)) continue;
            const std::string t = raster::tracePixel(f, x, yTop);
            if (t.find("no grass fragment") != std::string::npos) continue;
            (isPartial ? partial : whole) += 1;
            EXPECT_NE(t.find("the same bits"), std::string::npos) << x << "," << yTop << "\n" << t;
            EXPECT_NE(t.find(isPartial ? "pass 2 draws it" : "pass 1 draws it whole"), std::string::npos)
                << x << "," << yTop << "\n"
                << t;
        }
    EXPECT_GE(partial, 12);
    EXPECT_GE(whole, 3);
}

// A sky pixel where the grass was cut as a silhouette: trace shows the
// fragment silhouettes off would draw and the depth step that discarded it;
// a sky pixel no proxy covers says so.
TEST(Trace, ShowsTheFragmentASilhouetteCut) {
    Frame on = test::discardFrame("crest");  // the paper's cut; fractional's trace is below
    ASSERT_EQ(on.grass.silhouettes, 1);
    Frame off = on;
    off.grass.silhouettes = 0;
    raster::RenderOptions opt;
    opt.coverage = true;
    const auto a = raster::renderCpu(on, opt), b = raster::renderCpu(off, opt);
    const int W = on.scene.camera.width, H = on.scene.camera.height;
    int cut = 0;
    for (std::size_t i = 0; i < a.coverage.draw.size() && cut < 3; ++i) {
        if (a.coverage.draw[i] >= 0 || b.coverage.draw[i] != raster::grassDrawIndex(off)) continue;
        const int x = int(i % std::size_t(W)), yTop = H - 1 - int(i / std::size_t(W));
        const std::string t = raster::tracePixel(on, x, yTop);
        EXPECT_NE(t.find("the grass was a silhouette"), std::string::npos) << x << "," << yTop << "\n" << t;
        EXPECT_NE(t.find("discarded (coverage below 0.5)"), std::string::npos) << x << "," << yTop << "\n"
                                                                               << t;
        ++cut;
    }
    EXPECT_EQ(cut, 3) << "crest has cut pixels";
    EXPECT_NE(raster::tracePixel(on, 120, 2).find("no proxy triangle covers"), std::string::npos);
}

// The depth offset against a hand computation in double: the fragment moves
// along the view ray by the depth-map distance (clamped to the layer) and is
// projected with the camera's matrix (docs/design.md §2).
TEST(DepthOffset, MatchesAHandComputation) {
    Frame f = test::loadFrame("occluders");
    ASSERT_EQ(f.grass.depthOffset, 1);
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    auto r = raster::renderCpu(f, opt);
    int checked = 0;
    for (std::size_t i = 0; i < r.fb.depth.size(); i += 97) {
        if (r.coverage.draw[i] != raster::grassDrawIndex(f)) continue;
        const shader::GrassInputs in = raster::capturedInputs(r.fb, i);
        const shader::GrassFragment o = raster::shadeGrass(f, r.shadowMap, in);
        double dist = raster::traceDepthDistance(f, in);  // the filtered depth-map distance, tile units
        if (!(dist >= 0)) continue;
        glm::dvec3 p(in.worldPos), eye(f.grass.eye);
        glm::dvec3 ray = glm::normalize(p - eye);
        glm::dvec3 vl(in.viewLocal);
        double cosView = std::max(glm::normalize(vl).z, 0.001);
        double meters =
            std::min(dist * double(f.grass.tileSize), 0.999 * double(f.grass.layerHeight) / cosView);
        glm::dvec4 clip = glm::dmat4(f.grass.viewProj) * glm::dvec4(p + ray * meters, 1.0);
        double expected = clip.z / clip.w * 0.5 + 0.5;
        EXPECT_NEAR(o.depth, expected, 2e-6) << "pixel " << i;
        EXPECT_GT(o.depth, in.fragCoordZ) << "the offset moves fragments away from the eye";
        ++checked;
    }
    EXPECT_GT(checked, 50);
}

// Distance-based level of detail keeps every eigen-texture where a pixel is
// no larger than a texel (bits unchanged there) and drops the fine ones far
// away (the picture changes only there).
TEST(Effects, LevelOfDetailChangesOnlyTheFarField) {
    Frame lod = test::loadFrame("far_field_lod");
    ASSERT_GT(lod.grass.lodPixelAngle, 0.0f);
    Frame full = lod;
    full.grass.lodPixelAngle = 0;
    raster::RenderOutput a = raster::renderCpu(lod), b = raster::renderCpu(full);
    const int W = a.fb.width, H = a.fb.height;
    std::size_t nearDiffering = 0, farDiffering = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            std::size_t i = a.fb.index(x, y);
            bool d = std::memcmp(&a.fb.color[i], &b.fb.color[i], sizeof(glm::vec4)) != 0;
            (y < 12 ? nearDiffering : farDiffering) += d;  // GL rows: y = 0 is the bottom, the nearest grass
        }
    EXPECT_EQ(nearDiffering, 0u);
    EXPECT_GT(farDiffering, std::size_t(W * H / 10));
}

// The capture layout (shaders/grass_inputs.glsl packGrassInputs) round-trips every
// input exactly, uses each float once, and keeps gl_FragCoord.z last:
// raster/renderer.cpp interpolates the first kGrassVaryings floats of the
// packed vertex and the rasterizer appends z, which holds only if z is last.
TEST(Capture, RoundTripsAndKeepsFragCoordZLast) {
    shader::GrassInputs in;
    in.uv = {1.5f, -2.25f};
    in.viewLocal = {0.1f, 0.2f, 0.3f};
    in.lightLocal = {0.4f, 0.5f, 0.6f};
    in.worldPos = {7.0f, 8.0f, 9.0f};
    in.curvature = {0.125f, -0.0625f, 0.25f};
    in.fragCoordZ = 0.75f;
    float f[shader::kCaptureFloats];
    shader::captureToFloats(shader::packGrassInputs(in), f);
    EXPECT_EQ(f[shader::kCaptureFloats - 1], in.fragCoordZ);
    const shader::GrassInputs back = shader::unpackGrassInputs(shader::captureFromFloats(f));
    EXPECT_EQ(back.uv, in.uv);
    EXPECT_EQ(back.viewLocal, in.viewLocal);
    EXPECT_EQ(back.lightLocal, in.lightLocal);
    EXPECT_EQ(back.worldPos, in.worldPos);
    EXPECT_EQ(back.curvature, in.curvature);
    EXPECT_EQ(back.fragCoordZ, in.fragCoordZ);
    // Each float is used once (and the one pad is zero): no input is dropped
    // or doubled.
    std::vector<float> sorted(f, f + shader::kCaptureFloats);
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end());
}

// A render's captured inputs are the fragment's own: shading them again
// gives the pixel render wrote, bit for bit, on every grass pixel.
TEST(Capture, ShadingTheCaptureGivesThePixel) {
    // The paper's discard: with fractional coverage an outline pixel is
    // pass 2's composite, not pass 1's fragment alone.
    Frame f = test::discardFrame("occluders");
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    auto r = raster::renderCpu(f, opt);
    int checked = 0;
    for (std::size_t i = 0; i < r.fb.color.size(); ++i) {
        if (r.coverage.draw[i] != raster::grassDrawIndex(f)) continue;
        const shader::GrassFragment o = raster::shadeGrass(f, r.shadowMap, raster::capturedInputs(r.fb, i));
        for (int c = 0; c < 4; ++c)
            ASSERT_TRUE(test::sameBits(o.color[c], r.fb.color[i][c])) << "pixel " << i;
        ++checked;
    }
    EXPECT_GT(checked, 1000);
}

// The policy for values the method can make negative (shaders/grass_additions.glsl
// nonNegative): linear output is never below zero, on any test scene. The
// truncated PCA undershoots on every one of them without it.
TEST(Render, LinearOutputIsNeverNegative) {
    for (const char* name :
         {"flat_top", "grazing", "crest", "occluders", "pole", "low_sun", "far_field_lod", "nearest"}) {
        Frame f = test::loadFrame(name);
        f.grass.coefY = std::min(f.grass.coefY, 4);  // few coefficients: the deepest undershoot
        std::size_t negative = 0;
        for (const auto& c : raster::renderCpu(f).fb.color)
            for (int k = 0; k < 3; ++k) negative += !(c[k] >= 0.0f) || std::signbit(c[k]);
        EXPECT_EQ(negative, 0u) << name;
    }
}
