// `turf explain`: a self-contained HTML page that walks through the paper's
// algorithm on real data from turf itself (images beside it, no network).
#pragma once

#include <filesystem>
#include <string>

namespace turf {

// `scenePath` empty: the default scene. The tile is baked in memory from
// `preset` with its uncompressed images kept.
int runExplain(const std::string& scenePath, const std::string& preset, const std::filesystem::path& dir);

}  // namespace turf
