// `turf study`: what accuracy costs in time (DESIGN.md §6). This version
// sweeps the coefficient counts and seam blending on three scenes and
// measures each row against the uncompressed BTF rendered the same way.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace turf {

// `repeats` 0: 3 (quick) or 5; `scenes` empty: flat_top, crest, occluders.
int runStudy(bool quick, const std::filesystem::path& dir, int repeats = 0,
             std::vector<std::string> scenes = {});

}  // namespace turf
