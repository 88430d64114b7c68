// The shared shader source compiled a third time, over intervals, for the
// precision verdict (docs/design.md §3): interface, btf_common, sun and
// grass in turf::bounds, where `float`, `int` and `bool` name the interval
// types of shaders/interval.h and every other GLSL name is
// shaders/glsl_interval.h's. The uniform structs are declared here over
// intervals too (a GPU computes with its uniforms under the same rules);
// uniformsOf converts the frame's, field by field from the one field list.
#pragma once

#include "raster/cpu_shaders.h"
#include "shaders/glsl_interval.h"

namespace turf::bounds {
namespace {
using GrassTextures = ::turf::shader::GrassTextures;
TURF_SHADER_BEGIN
#define float ::turf::interval::Float
#define int ::turf::interval::Int
#define bool ::turf::interval::Bool
#define TURF_TEXTURE_STRUCT_DECLARED
// clang-format off
#include "shaders/interface.glsl"
#include "shaders/btf_common.glsl"
#include "shaders/grass_stage.glsl"
// clang-format on
#undef TURF_TEXTURE_STRUCT_DECLARED

GrassParams uniformsOf(const ::turf::shader::GrassParams& p) {
    GrassParams r;
#define TURF_UNIFORM_OF(type, name) r.name = type(p.name);
    TURF_GRASS_PARAMS(TURF_UNIFORM_OF)
#undef TURF_UNIFORM_OF
    return r;
}
#undef bool
#undef int
#undef float
TURF_SHADER_END
}  // namespace
}  // namespace turf::bounds
