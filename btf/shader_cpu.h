// The shared shader source compiled as C++ (docs/design.md §3). Everything in
// shaders/btf_common.glsl becomes a function in turf::shader; the GL back end
// compiles the very same file as GLSL. The functions have internal linkage
// (each translation unit that includes this gets its own copy, as each GL
// program does), so shader types never cross a library interface.
#pragma once

#include "shaders/glsl_cpu.h"

namespace turf::shader {
namespace {
using namespace turf::glsl;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "shaders/btf_common.glsl"
#pragma GCC diagnostic pop
}  // namespace
}  // namespace turf::shader
