// The shared shader source compiled a second time, over lanes, for the wide
// oracle (docs/design.md §3): btf_common, sun and grass in turf::wide, where
// `float`, `int` and `bool` name the lane types of shaders/lanes.h and every
// other GLSL name is shaders/glsl_wide.h's. The uniform structs stay the
// frame's own scalars (shaders/interface.h). The same files, the same
// arithmetic in the same order per lane: the scalar oracle's bits, which
// tests/wide_test.cpp holds.
#pragma once

#include "raster/cpu_shaders.h"
#include "shaders/glsl_wide.h"

namespace turf::wide {
namespace {
using GrassParams = ::turf::shader::GrassParams;
using LambertParams = ::turf::shader::LambertParams;
using GrassTextures = ::turf::shader::GrassTextures;
TURF_SHADER_BEGIN
#define TURF_UNIFORM_STRUCTS_DECLARED
#define float ::turf::lanes::Float
#define int ::turf::lanes::Int
#define bool ::turf::lanes::Bool
#define TURF_TEXTURE_STRUCT_DECLARED
// clang-format off
#include "shaders/interface.glsl"
#include "shaders/btf_common.glsl"
#include "shaders/grass_stage.glsl"
// clang-format on
#undef TURF_TEXTURE_STRUCT_DECLARED
#undef bool
#undef int
#undef float
#undef TURF_UNIFORM_STRUCTS_DECLARED
TURF_SHADER_END
}  // namespace
}  // namespace turf::wide
