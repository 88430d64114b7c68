// `turf explain`: a self-contained HTML page that walks through the paper's
// algorithm on real data from turf itself (images beside it, no network).
#pragma once

#include <filesystem>
#include <string>

namespace turf {

// `scenePath` empty: the default scene. The tile is `preset` baked with its
// uncompressed images kept, from the cache after the first run
// (lab/asset_cache.h); the ground truth traces `truthSpp` paths per pixel.
int runExplain(const std::string& scenePath, const std::string& preset, const std::filesystem::path& dir,
               int truthSpp = 16);

}  // namespace turf
