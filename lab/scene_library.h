// Scenes the lab finds by name: the built-in scenes (tests/scenes/, copied
// beside the binary at build time and installed with it) or any scene file
// given by path. Never the source tree at run time.
#pragma once

#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace turf {

// The folder of built-in scenes: $TURF_DATA_DIR/scenes when set, else
// share/turf/scenes beside the executable's bin/ (the build tree and an
// installed prefix have the same shape).
std::filesystem::path builtinSceneFolder();

struct NamedScene {
    std::string name;  // the built-in name, or the file's stem
    Scene scene;
};

// A path (ends in .json or names an existing file) or a built-in name;
// an unknown name is an InputError that lists the built-in ones.
NamedScene findScene(const std::string& nameOrPath, const std::string& what = "--scene");

}  // namespace turf
