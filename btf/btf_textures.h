// The asset packed into the textures the grass shader reads (layouts in
// shaders/interface.glsl, TURF_GRASS_TEXTURES). The one packer: the CPU oracle samples these arrays
// and the GL back end uploads them unchanged, so both see the same bits.
#pragma once

#include <array>
#include <vector>

#include "btf/asset.h"
#include "btf/direction_textures.h"

namespace turf {

struct BtfTextures {
    int width = 0, height = 0, numViews = 0, numImages = 0;
    // The pyramid (docs/design.md §1.4, filtering): `levels` box-filtered
    // levels in an atlas `atlasWidth` texels wide (shaders/btf_common.glsl
    // levelOrigin); 1 level and atlasWidth = width without one.
    int levels = 1, atlasWidth = 0;
    std::array<int, 3> counts{};                     // stored coefficients per channel
    std::array<int, 3> groups{};                     // ceil(count / 4)
    std::vector<float> mean;                         // atlas x H x RGBA
    std::array<std::vector<float>, 3> eigen;         // atlas x H x groups x RGBA (layer = group), for GL
    std::array<std::vector<float>, 3> eigenByTexel;  // the same values, groups innermost (the CPU's)
    std::array<std::vector<float>, 3> weights;       // groups x images x RGBA
    // atlas x H x views x RG: (distance, coverage). Level 0: the depth map's
    // distance (-1: the sentinel) and 1 (0 at the sentinel); level k: the
    // mean distance of the reached samples below the texel (-1: none) and
    // the fraction reached.
    std::vector<float> depth;
    std::vector<float> sky;  // atlas x H x views x RGBA: (Y, Cb, Cr, 0), sun hidden
    // views x (DEPTH_SHARE_BINS + 1): knot k, the share of the view's
    // level-0 samples holding a distance whose blade lies less than k / BINS
    // of the layer below the top (its depth d z, z the view's); 0 where none
    // holds one. What a long skimming ray meets away from its own texels
    // (grass.glsl pathShare, tileShare). depthShareScale: bins per tile unit
    // of depth.
    std::vector<float> depthShares;
    int depthShareKnots = 0;  // DEPTH_SHARE_BINS + 1 (shaders/btf_common.glsl)
    float depthShareScale = 0;
    // The texture: views x DEPTH_SHARE_BINS x RG, texel k = knots k, k + 1.
    std::vector<float> depthShareTexels;
    // The luminance eigen-textures' energy per level: [level * counts[0] + c]
    // = sum over images of F'_c^2 times the mean square of eigen-texture c
    // at that level (level 0: its mean square, 1 / texels). What the
    // coefficient level of detail reads (scene/frame.cpp).
    std::vector<double> lumaLevelEnergy;
    DirectionTextures views, lights;

    glsl::sampler2D meanSampler() const { return {mean.data(), atlasWidth, height, 1, 4}; }
    glsl::sampler3D eigenSampler(int c) const {
        return {eigenByTexel[c].data(), atlasWidth, height, groups[c], 4, true};
    }
    glsl::sampler2D weightSampler(int c) const { return {weights[c].data(), groups[c], numImages, 1, 4}; }
    glsl::sampler3D depthSampler() const { return {depth.data(), atlasWidth, height, numViews, 2}; }
    glsl::sampler3D skySampler() const { return {sky.data(), atlasWidth, height, numViews, 4}; }
    glsl::sampler2D depthShareSampler() const {
        return {depthShareTexels.data(), depthShareKnots - 1, numViews, 1, 2};
    }
};

// Levels a W x H tile can be halved into exactly: 1 + the largest k with
// 2^k dividing both (at most down to 1 x 1).
int pyramidLevelCount(int width, int height);

// Packs the asset; at most 256 coefficients per channel (MAX_GROUPS). With
// `pyramid`, every level pyramidLevelCount allows, box-filtered exactly
// (eq. 4 is linear: the filtered eigen-textures reconstruct the filtered
// images).
BtfTextures packBtf(const BtfAsset& asset, bool pyramid = false);

}  // namespace turf
