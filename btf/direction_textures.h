// The one packer of a direction set into the two textures the shader reads
// (layout documented in shaders/btf_common.glsl). Both back ends upload these
// arrays unchanged.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "btf/direction_set.h"
#include "shaders/glsl_cpu.h"

namespace turf {

struct DirectionTextures {
    int width = 1024;  // TOPOLOGY_WIDTH in shaders/btf_common.glsl
    int topologyRows = 0, pointRows = 0;
    std::vector<std::int32_t> topology;  // RGBA32I, width x topologyRows
    std::vector<float> points;           // RGBA32F, width x pointRows

    glsl::isampler2D topologySampler() const { return {topology.data(), width, topologyRows, 1, 4}; }
    glsl::sampler2D pointSampler() const { return {points.data(), width, pointRows, 1, 4}; }
};

DirectionTextures packDirectionSet(const DirectionSet& set);

// Three sample ids and their weights (shaders/btf_common.glsl).
struct DirectionSample {
    std::array<int, 3> ids;
    std::array<float, 3> w;
};
// Three-direction weights of d in the set, through the shader's own code.
DirectionSample directionWeights(const DirectionTextures& tex, glm::vec3 d);

}  // namespace turf
