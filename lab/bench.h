// `turf bench`: every speed figure in one process, each next to what it is
// compared with, as a ratio, medians of repeated runs (docs/performance.md).
#pragma once

#include <string>

namespace turf {

int runBench(bool quick, const std::string& jsonPath);

}  // namespace turf
