// Helpers shared by the render, golden and parity tests.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/float_image.h"
#include "btf/asset.h"
#include "scene/frame.h"
#include "scene/scene.h"

namespace turf::test {

inline std::filesystem::path sourceDir() {
    return TURF_SOURCE_DIR;
}
// Where a failing test writes its images: under the build tree, never the
// source tree (the folder is created; the path goes into the message).
inline std::filesystem::path failureDir(const std::string& what) {
    const std::filesystem::path d = std::filesystem::path(TURF_BINARY_DIR) / "test-failures" / what;
    std::filesystem::create_directories(d);
    return d;
}
// A failing image comparison leaves its pictures there (docs/style.md §17):
// `name`_actual and _expected as EXR (the values) and sRGB PNG (to look at),
// and _diff.png, white where any channel's bits differ. The images are top
// row first, of the same size. Returns the folder, for the failure message.
inline std::string writeFailureImages(const std::string& what, const std::string& name,
                                      const FloatImage& actual, const FloatImage& expected) {
    const std::filesystem::path d = failureDir(what);
    writeExr(d / (name + "_actual.exr"), actual);
    writeExr(d / (name + "_expected.exr"), expected);
    writePngSrgb(d / (name + "_actual.png"), firstChannels(actual, 3));
    writePngSrgb(d / (name + "_expected.png"), firstChannels(expected, 3));
    FloatImage diff{actual.width, actual.height, {"R", "G", "B"}, {}};
    diff.pixels.assign(std::size_t(actual.width) * actual.height * 3, 0.0f);
    const std::size_t n = std::size_t(actual.width) * actual.height, ca = actual.channels.size(),
                      ce = expected.channels.size();
    for (std::size_t p = 0; p < n && p * ce < expected.pixels.size(); ++p)
        for (std::size_t c = 0; c < std::min(ca, ce); ++c)
            if (std::bit_cast<std::uint32_t>(actual.pixels[p * ca + c]) !=
                std::bit_cast<std::uint32_t>(expected.pixels[p * ce + c]))
                diff.pixels[p * 3] = diff.pixels[p * 3 + 1] = diff.pixels[p * 3 + 2] = 1.0f;
    writePngSrgb(d / (name + "_diff.png"), diff);
    return d.string();
}

// A single-channel buffer (a depth or shadow map), bottom row first as GL
// reads it, as a grey image top row first: for writeFailureImages.
inline FloatImage greyImage(int width, int height, const std::vector<float>& v) {
    FloatImage img{width, height, {"R", "G", "B"}, {}};
    img.pixels.resize(std::size_t(width) * height * 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < 3; ++c)
                img.pixels[(std::size_t(height - 1 - y) * width + x) * 3 + c] = v[std::size_t(y) * width + x];
    return img;
}

inline std::filesystem::path sceneFile(const std::string& name) {
    return sourceDir() / "tests" / "scenes" / (name + ".json");
}

// A test scene with its asset (tests/data/small.btf), ready to render.
inline Frame loadFrame(const std::string& name, Scene* out = nullptr) {
    Scene s = readScene(sceneFile(name));
    if (out) *out = s;
    return prepareFrame(s, loadAsset(s.grass.btf));
}

// A test scene with effects.coverage set ("fractional", the default, or
// the paper's "discard"; docs/design.md §1.4), at width x height where both
// are given (0: the scene's own size).
inline Frame coverageFrame(const std::string& name, const std::string& coverage, int width = 0,
                           int height = 0, Scene* out = nullptr) {
    Scene s = readScene(sceneFile(name));
    if (width > 0 && height > 0) s.camera.width = width, s.camera.height = height;
    s.effects.coverage = coverage;
    if (out) *out = s;
    return prepareFrame(s, loadAsset(s.grass.btf));
}
inline Frame fractionalFrame(const std::string& name, int width = 0, int height = 0) {
    return coverageFrame(name, "fractional", width, height);
}
// The paper's silhouettes: a fragment kept at half its samples reached, or
// discarded; for the tests of that rule.
inline Frame discardFrame(const std::string& name, Scene* out = nullptr) {
    return coverageFrame(name, "discard", 0, 0, out);
}

// Every scene of tests/scenes, by name, sorted.
inline std::vector<std::string> allScenes() {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(sourceDir() / "tests" / "scenes"))
        if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    return names;
}

// The same float bits, signed zeros included; any NaN equals any NaN: for
// the oracle against itself (the wide stage, thread counts), where the
// compiler may commute the operands of + and *, which picks another NaN's
// sign and payload. Parity against a GPU counts such a pair as differing
// bits (base/ulp.h bitsDiffer) that GLSL's precision allows.
inline bool sameBits(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b) ||
           (std::isnan(a) && std::isnan(b));
}

// Every float of two buffers (float, glm::vec4, ...) the same bits, as
// sameBits: the check for "bit-identical", never vector ==, which takes
// -0 for +0.
template <class V>
bool sameBits(const std::vector<V>& a, const std::vector<V>& b) {
    static_assert(sizeof(V) % sizeof(float) == 0);
    if (a.size() != b.size()) return false;
    const std::size_t n = a.size() * (sizeof(V) / sizeof(float));
    const float* x = reinterpret_cast<const float*>(a.data());
    const float* y = reinterpret_cast<const float*>(b.data());
    for (std::size_t i = 0; i < n; ++i)
        if (!sameBits(x[i], y[i])) return false;
    return true;
}

// The scenes that have golden images in reference_images/.
// Two truths of one field planted two ways (instanced and blade by blade):
// the same picture to the rounding of the vertex positions. A path that
// grazes a blade's edge may go either way after a rounding difference
// (measured: 6 of 4608 values past 1e-3, mean 3e-4, on truth_test's field).
inline void expectTheSamePictureToRounding(const FloatImage& a, const FloatImage& b) {
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    double sum = 0;
    int differ = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        sum += double(std::abs(a.pixels[i] - b.pixels[i]));
        differ += std::abs(a.pixels[i] - b.pixels[i]) > 1e-3f;
    }
    EXPECT_LT(sum / double(a.pixels.size()), 1e-3);
    EXPECT_LT(differ, int(a.pixels.size() / 100));
}

inline const char* const kGoldenScenes[] = {
    "flat_top",         "grazing",       "crest",       "occluders",        "walking_height",
    "hillside_low_sun", "ball_close_up", "tall_shadow", "parallax_samples", "pyramid_far",
    "lawn_fractional",  "lawn_outside",  "lawn_turned", "crest_discard"};

}  // namespace turf::test
