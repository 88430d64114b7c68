// The shared shader source compiled as C++ for the oracle (DESIGN.md §3):
// btf_common, grass and lambert inside one namespace with internal linkage.
// Include it in the one translation unit that runs the shaders.
#pragma once

#include "shaders/glsl_cpu.h"

namespace turf::raster::glsl_src {
namespace {
using namespace turf::glsl;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "shaders/btf_common.glsl"
#include "shaders/grass.glsl"
#include "shaders/lambert.glsl"
#pragma GCC diagnostic pop
}  // namespace
}  // namespace turf::raster::glsl_src
