// Supersampling (scene/pixel_samples.h): the ordered grid, the jittered
// projection, the box resolve, and what it is for — the pixel filter of the
// ground truth.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "raster/renderer.h"
#include "scene/pixel_samples.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;

namespace {

bool sameBits(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)) == 0;
}

FloatImage rgb(const raster::Framebuffer& fb) {
    return firstChannels(raster::toImage(fb), 3);
}

}  // namespace

TEST(PixelSamples, AnOrderedGridOfBinaryFractionsCentredOnThePixel) {
    EXPECT_EQ(sampleOffset(1, 0), glm::vec2(0.0f, 0.0f));
    for (int n : {4, 16}) {
        const int side = samplesPerSide(n);
        EXPECT_EQ(side * side, n);
        glm::vec2 sum(0.0f);
        for (int s = 0; s < n; ++s) {
            const glm::vec2 o = sampleOffset(n, s);
            // Row-major from the bottom-left, one per cell of the n x n grid.
            EXPECT_EQ(o.x, (float(s % side) + 0.5f) / float(side) - 0.5f);
            EXPECT_EQ(o.y, (float(s / side) + 0.5f) / float(side) - 0.5f);
            EXPECT_LT(std::abs(o.x), 0.5f);
            EXPECT_EQ(o.x * float(2 * side), std::round(o.x * float(2 * side)));  // an exact binary fraction
            sum += o;
        }
        EXPECT_EQ(sum, glm::vec2(0.0f, 0.0f));
    }
    EXPECT_THROW(samplesPerSide(2), std::invalid_argument);
    EXPECT_THROW(sampleOffset(4, 4), std::invalid_argument);
}

// The jittered projection puts a point where the pixel grid, moved by the
// offset, would see it: in window pixels it moves by -offset.
TEST(PixelSamples, TheJitteredProjectionMovesTheImageAgainstTheOffset) {
    Scene s = readScene(test::sceneFile("occluders"));
    const glm::mat4 vp = s.camera.viewProjection();
    const int W = s.camera.width, H = s.camera.height;
    const glm::vec2 offset(0.375f, -0.125f);
    const glm::mat4 j = jitteredViewProj(vp, offset, W, H);
    for (glm::vec3 p : {glm::vec3(0, 0, 0), glm::vec3(0.3f, 0.4f, 0.1f), glm::vec3(-0.5f, 1.0f, 0.0f)}) {
        const glm::vec4 a = vp * glm::vec4(p, 1.0f), b = j * glm::vec4(p, 1.0f);
        const double ax = (double(a.x / a.w) * 0.5 + 0.5) * W, ay = (double(a.y / a.w) * 0.5 + 0.5) * H;
        const double bx = (double(b.x / b.w) * 0.5 + 0.5) * W, by = (double(b.y / b.w) * 0.5 + 0.5) * H;
        EXPECT_NEAR(bx - ax, -double(offset.x), 1e-3);
        EXPECT_NEAR(by - ay, -double(offset.y), 1e-3);
        EXPECT_EQ(a.z, b.z);  // depth untouched
        EXPECT_EQ(a.w, b.w);
    }
    EXPECT_EQ(std::memcmp(&vp, &static_cast<const glm::mat4&>(jitteredViewProj(vp, {0, 0}, W, H)), sizeof vp),
              0);
}

TEST(PixelSamples, TheResolveIsTheMeanSummedInSampleOrder) {
    std::vector<glm::vec4> sum;
    const float v[4] = {1.0f, 1e-8f, -1.0f, 3.0f};
    for (float x : v) addSample(sum, {glm::vec4(x, 2 * x, 0.0f, 1.0f)});
    finishResolve(sum, 4);
    // ((1 + 1e-8) - 1) + 3 in float is 3 (1e-8 is lost to the first add); any
    // other order keeps it.
    EXPECT_EQ(sum[0].x, (((1.0f + 1e-8f) - 1.0f) + 3.0f) * 0.25f);
    EXPECT_EQ(sum[0].w, 1.0f);
    std::vector<glm::vec4> wrong(2);
    EXPECT_THROW(addSample(wrong, {glm::vec4(0)}), std::invalid_argument);
}

// The oracle's resolved pixel is the mean of its passes, each an ordinary
// render with that sample's uniforms; the capture is the first pass's.
TEST(Supersampling, TheResolvedPixelIsTheMeanOfItsPasses) {
    Scene s;
    test::loadFrame("occluders", &s);
    s.camera.samples = 4;
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    raster::RenderOptions opt;
    opt.captureGrass = true;
    const raster::RenderOutput r = raster::renderCpu(f, opt);
    std::vector<glm::vec4> sum;
    std::vector<float> nearest;
    std::vector<glm::vec4> first;
    for (int k = 0; k < 4; ++k) {
        Frame pass = f;
        pass.scene.camera.samples = 1;
        const PassUniforms u = samplePass(f, k);
        pass.grass = u.grass;
        pass.occluders = u.occluders;
        const raster::RenderOutput one = raster::renderCpu(pass, opt);
        addSample(sum, one.fb.color);
        if (k == 0) {
            first = one.fb.color;
            nearest = one.fb.depth;
            EXPECT_EQ(one.fb.capture, r.fb.capture);
            EXPECT_EQ(std::memcmp(&u.grass.viewProj, &r.captureUniforms.viewProj, sizeof(glm::mat4)), 0);
        }
        for (std::size_t i = 0; i < nearest.size(); ++i) nearest[i] = std::min(nearest[i], one.fb.depth[i]);
        // Each pass differs from the first (the jitter reached the draws).
        if (k > 0) {
            EXPECT_FALSE(sameBits(one.fb.color, first));
        }
    }
    finishResolve(sum, 4);
    EXPECT_TRUE(sameBits(sum, r.fb.color));
    EXPECT_EQ(nearest, r.fb.depth);
}

TEST(Supersampling, SameBitsOnOneAndTwoThreads) {
    Scene s;
    test::loadFrame("crest", &s);
    s.camera.samples = 4;
    const Frame f = prepareFrame(s, loadAsset(s.grass.btf));
    std::vector<glm::vec4> one, two;
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        one = raster::renderCpu(f).fb.color;
    }
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
        two = raster::renderCpu(f).fb.color;
    }
    EXPECT_TRUE(sameBits(one, two));
}

// What it is for: the truth filters each pixel with a box (a stratified
// grid of paths); with the same filter the render's edges stop aliasing
// against it. On the occluders scene, 16 samples beat 1 against the truth.
TEST(Supersampling, SixteenSamplesAreCloserToTheTruthThanOne) {
    BakeConfig c = presetConfig("test");
    const BtfAsset asset = bakeInMemory(c);
    Scene s = readScene(test::sceneFile("occluders"));
    s.grass.btf = "preset:test";
    s.camera.width = 120;
    s.camera.height = 80;
    TruthOptions o;
    o.samplesPerPixel = 16;
    o.progress = false;
    const FloatImage truth = renderGroundTruth(prepareFrame(s, asset), c, o);
    double err[2];
    int k = 0;
    for (int n : {1, 16}) {
        s.camera.samples = n;
        err[k++] = compareImages(rgb(raster::renderCpu(prepareFrame(s, asset)).fb), truth).rmse;
    }
    std::printf("against a 16-path truth: rmse 1 sample %.4f, 16 samples %.4f\n", err[0], err[1]);
    EXPECT_LT(err[1], 0.95 * err[0]);
}
