// The shared shader source compiled as C++ for the oracle (docs/design.md §3):
// btf/shader_cpu.h brings btf_common.glsl into turf::shader; grass and
// lambert join it here, in the same namespace with internal linkage. Their
// parameter structs are the frame's own (shaders/interface.h).
// Include it in the translation units that run the shaders.
#pragma once

#include "btf/shader_cpu.h"
#include "scene/frame.h"

namespace turf::shader {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
// clang-format off
#include "shaders/grass_stage.glsl"
#include "shaders/lambert.glsl"
// clang-format on
#pragma GCC diagnostic pop

}  // namespace
}  // namespace turf::shader

namespace turf::shader {
// The frame's textures as the grass fragment stage takes them
// (TURF_GRASS_TEXTURES, shaders/interface.glsl), for the scalar and the wide
// oracle and the precision verdict alike.
inline GrassTextures grassTextures(const BtfTextures& btf, sampler2D shadowMap) {
    return {btf.views.topologySampler(),
            btf.views.pointSampler(),
            btf.lights.topologySampler(),
            btf.lights.pointSampler(),
            btf.meanSampler(),
            btf.eigenSampler(0),
            btf.eigenSampler(1),
            btf.eigenSampler(2),
            btf.weightSampler(0),
            btf.weightSampler(1),
            btf.weightSampler(2),
            btf.depthSampler(),
            btf.skySampler(),
            btf.depthShareSampler(),
            shadowMap};
}
}  // namespace turf::shader
