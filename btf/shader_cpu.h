// The shared shader source compiled as C++ (DESIGN.md §3). Everything in
// shaders/*.glsl becomes a function in turf::shader; the GL back end compiles
// the very same files as GLSL.
#pragma once

#include "shaders/glsl_cpu.h"

namespace turf::shader {
using namespace turf::glsl;
#include "shaders/btf_common.glsl"
}  // namespace turf::shader
