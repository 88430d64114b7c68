// Helpers shared by the render, golden and parity tests.
#pragma once

#include <filesystem>
#include <string>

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
inline std::filesystem::path sceneFile(const std::string& name) {
    return sourceDir() / "tests" / "scenes" / (name + ".json");
}

// A test scene with its asset (tests/data/small.btf), ready to render.
inline Frame loadFrame(const std::string& name, Scene* out = nullptr) {
    Scene s = readScene(sceneFile(name));
    if (out) *out = s;
    return prepareFrame(s, loadAsset(s.grass.btf));
}

// The scenes that have golden images in reference_images/.
inline const char* const kGoldenScenes[] = {
    "flat_top",         "grazing",       "crest",       "occluders",        "walking_height",
    "hillside_low_sun", "ball_close_up", "tall_shadow", "parallax_samples", "pyramid_far"};

}  // namespace turf::test
