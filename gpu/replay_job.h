// Fragment replay as plain data (docs/design.md §4.1): the complete shader
// sources, the textures (unit i holds textures[i]), the uniform values as
// bits, and the grid to shade — everything the GL side needs and nothing of
// turf's scene or BTF types. turf builds a job from a Frame
// (gpu/replay_frame.h) and runs it in process or writes it as a kit
// (gpu/replay_kit.h) that turf-replay runs on another machine. Running a job
// needs a current GL 4.5 context and nothing else.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gpu/gl_objects.h"

namespace turf::gpu {

struct ReplayTexture {
    std::string sampler;  // the sampler uniform set to this unit, e.g. "u_textures.mean"
    TextureSpec spec;     // spec.data points into `storage` or into the Frame the job was made from
    std::shared_ptr<const std::vector<std::uint8_t>> storage;
};

// One uniform: its GLSL type ("float", "int", "vec3", "ivec4", "mat4") and
// its components' bits (floats as IEEE-754 binary32, ints as two's complement).
struct ReplayUniform {
    std::string name, type;
    std::vector<std::uint32_t> bits;
};

struct ReplayJob {
    std::string vertexSource, fragmentSource;  // complete, as given to the driver
    std::vector<ReplayTexture> textures;
    std::vector<ReplayUniform> uniforms;
    int width = 0, height = 0;  // the grid: one fragment at each pixel centre
    int outputs = 2;            // RGBA32F colour attachments read back
    int storageFloats = 0;      // > 0: a storage buffer at binding 0 of this many floats per grid pixel
};

// Components of a uniform type (0: not one of the five).
int uniformComponents(const std::string& type);

struct ReplayResult {
    std::vector<std::vector<float>> outputs;  // per attachment, RGBA floats, bottom row first
    std::vector<float> storage;               // the storage buffer, when the job has one
    double milliseconds = 0;                  // the draw and its glFinish
};

// Uploads, draws a quad over the grid, reads back; throws std::runtime_error
// naming what failed (a shader's log, a texture's size).
ReplayResult runReplayJob(const ReplayJob& job);

}  // namespace turf::gpu
