// The shader interface (shaders/interface.glsl) as C++ types: GrassParams,
// LambertParams, GrassInputs and GrassCapture in turf::shader, with the GLSL
// names mapped onto GLM by the prelude. Unlike the shader functions (internal
// linkage, btf/shader_cpu.h), these plain structs have external linkage, so
// they may cross library interfaces: the frame's uniforms are these structs.
#pragma once

#include "shaders/glsl_cpu.h"

namespace turf::shader {
using namespace turf::glsl;
#include "shaders/interface.glsl"

// The capture as floats, in GrassCapture's order (t0.x .. t3.w): how the
// rasterizer's G-buffer and the replay textures store it. Which input goes
// to which float is decided by packGrassInputs alone.
inline constexpr int kCaptureFloats = 16;
// The values of every step of the grass fragment stage (TURF_GRASS_STEP_VALUES
// in shaders/grass_steps.glsl; raster/renderer.cpp checks the count).
inline constexpr int kGrassStepValues = 51;
inline void captureToFloats(const GrassCapture& c, float* out) {
    for (int k = 0; k < 4; ++k) {
        out[k] = c.t0[k];
        out[4 + k] = c.t1[k];
        out[8 + k] = c.t2[k];
        out[12 + k] = c.t3[k];
    }
}
inline GrassCapture captureFromFloats(const float* in) {
    GrassCapture c;
    c.t0 = vec4(in[0], in[1], in[2], in[3]);
    c.t1 = vec4(in[4], in[5], in[6], in[7]);
    c.t2 = vec4(in[8], in[9], in[10], in[11]);
    c.t3 = vec4(in[12], in[13], in[14], in[15]);
    return c;
}
}  // namespace turf::shader
