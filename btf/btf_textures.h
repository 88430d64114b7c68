// The asset packed into the textures the grass shader reads (layouts in
// shaders/grass.glsl). The one packer: the CPU oracle samples these arrays
// and the GL back end uploads them unchanged, so both see the same bits.
#pragma once

#include <array>
#include <vector>

#include "btf/asset.h"
#include "btf/direction_textures.h"

namespace turf {

struct BtfTextures {
    int width = 0, height = 0, numViews = 0, numImages = 0;
    std::array<int, 3> counts{};                     // stored coefficients per channel
    std::array<int, 3> groups{};                     // ceil(count / 4)
    std::vector<float> mean;                         // W x H x RGBA
    std::array<std::vector<float>, 3> eigen;         // W x H x groups x RGBA (layer = group), for GL
    std::array<std::vector<float>, 3> eigenByTexel;  // the same values, groups innermost (the CPU's)
    std::array<std::vector<float>, 3> weights;       // groups x images x RGBA
    std::vector<float> depth;                        // W x H x views x R
    std::vector<float> sky;                          // W x H x views x RGBA: (Y, Cb, Cr, 0), sun hidden
    DirectionTextures views, lights;

    glsl::sampler2D meanSampler() const { return {mean.data(), width, height, 1, 4}; }
    glsl::sampler3D eigenSampler(int c) const {
        return {eigenByTexel[c].data(), width, height, groups[c], 4, true};
    }
    glsl::sampler2D weightSampler(int c) const { return {weights[c].data(), groups[c], numImages, 1, 4}; }
    glsl::sampler3D depthSampler() const { return {depth.data(), width, height, numViews, 1}; }
    glsl::sampler3D skySampler() const { return {sky.data(), width, height, numViews, 4}; }
};

// Packs the asset; at most 256 coefficients per channel (MAX_GROUPS).
BtfTextures packBtf(const BtfAsset& asset);

}  // namespace turf
