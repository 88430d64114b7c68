// `turf study`: what accuracy costs in time (docs/design.md §6). Every knob —
// coefficient counts, BTF resolution, direction sets, interpolation, seam
// blending, bake samples, level of detail — on three scenes, each row timed
// on the CPU oracle and GL and compared with the ground truth and with the
// uncompressed BTF; plus render time against blade count, a Pareto plot and
// the paper's Figure 5 strip.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "bake/bake_config.h"

namespace turf {

// The study's base bake (and the budget's): the demo tile with the test
// direction sets (23 views x 9 lights), 64^2 texels at 16 samples (quick:
// 32^2 at 2).
BakeConfig studyBaseConfig(bool quick);

// `repeats` 0: 3 (quick) or 9; `scenes` empty: flat_top, crest, occluders,
// walking_height, hillside_low_sun, ball_close_up; `knobs` empty: every
// row and section, else only the rows of those knobs (and only their
// bakes), without the blade-count, scaling and shadow-free sections.
int runStudy(bool quick, const std::filesystem::path& dir, int repeats = 0,
             std::vector<std::string> scenes = {}, const std::vector<std::string>& knobs = {});

}  // namespace turf
