// The run library: what the commands that render a scene do, once, for
// app/ and lab/ alike: load the frame, render it on a back end, write and
// report the result.
#pragma once

#include <string>

#include "scene/scene.h"

namespace turf {

// The scene file, or the built-in default scene for an empty path.
Scene sceneOrDefault(const std::string& path);

// Renders `scene` on "cpu" (the oracle; `lanes` 0 = auto) or "gl", writes
// `out` (PNG or EXR by its extension) and/or `exr` (always EXR), both checked
// before any work, and prints the effects line, the timings and what it
// wrote. Returns the exit status.
int renderSceneTo(const Scene& scene, const std::string& out, const std::string& exr,
                  const std::string& backend = "cpu", int lanes = 0);

}  // namespace turf
