// A Frame's fragment replay as a ReplayJob (gpu/replay_job.h): the grass
// program's textures from btf's one packer, the frame's (or a pass's)
// uniforms, the oracle's shadow map and the captured inputs.
#pragma once

#include <vector>

#include "gpu/replay_job.h"
#include "scene/frame.h"

namespace turf::gpu {

// The grass fragment stage's samplers, unit i for entry i: the view and
// light sets, the mean, eigen-textures and weights, depth and sky maps, the
// depth maps' share table (spec.data points into the frame). The renderer and replay upload these.
std::vector<ReplayTexture> grassTextures(const Frame& frame);

// The GrassParams fields as uniforms "u_grass.NAME", from the one field list,
// and the LambertParams fields as "u_lambert.NAME".
std::vector<ReplayUniform> grassUniforms(const GrassUniforms& u);
std::vector<ReplayUniform> lambertUniforms(const LambertUniforms& u);
// Back from such a list (a kit's): every field by name and type, or a
// std::invalid_argument naming the first one missing or of another type.
GrassUniforms grassUniformsFrom(const std::vector<ReplayUniform>& v);
LambertUniforms lambertUniformsFrom(const std::vector<ReplayUniform>& v);

// `inputs`: 16 floats per grid pixel (shader::kCaptureFloats, the oracle's
// capture layout), bottom row first; `shadowMap` the oracle's
// (shadowSize^2 floats, 1 x 1 without shadows). The job owns its inputs
// and shadow map; the BTF's textures point into `frame`.
// With `steps`, the job runs replay_steps.frag instead: every step's values
// (TURF_GRASS_STEP_VALUES in shaders/grass_steps.glsl) into a storage buffer,
// kGrassStepValues floats per grid pixel, and the colour alone to attachment 0.
ReplayJob makeReplayJob(const Frame& frame, const GrassUniforms& uniforms, const std::vector<float>& inputs,
                        int width, int height, const std::vector<float>& shadowMap, int shadowSize,
                        bool steps = false);

}  // namespace turf::gpu
