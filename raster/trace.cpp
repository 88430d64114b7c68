#include <sstream>

#include "raster/renderer.h"

namespace turf::raster {

std::string tracePixel(const Frame&, int, int) { return "trace: not yet\n"; }

}  // namespace turf::raster
