// The render target of the CPU oracle: float RGBA colour and float depth,
// stored bottom row first as GL does (window y up).
#pragma once

#include <vector>

#include <glm/vec4.hpp>

#include "base/float_image.h"

namespace turf::raster {

struct Framebuffer {
    int width = 0, height = 0;
    std::vector<glm::vec4> color;
    std::vector<float> depth;
    // Optional per-pixel capture of the winning fragment's inputs (the
    // G-buffer of fragment replay, docs/design.md §4.1); `captureStride` floats.
    int captureStride = 0;
    std::vector<float> capture;

    Framebuffer(int w, int h, glm::vec4 clearColor, float clearDepth = 1.0f)
        : width(w), height(h), color(std::size_t(w) * h, clearColor), depth(std::size_t(w) * h, clearDepth) {}
    std::size_t index(int x, int y) const { return std::size_t(y) * width + x; }
    // A depth target alone (the sun's shadow map): no colour is kept.
    static Framebuffer depthOnly(int w, int h) {
        Framebuffer fb(0, 0, glm::vec4(0));
        fb.width = w;
        fb.height = h;
        fb.depth.assign(std::size_t(w) * h, 1.0f);
        return fb;
    }
};

// RGB plus depth as a top-row-first image: channels R, G, B, Z.
FloatImage toImage(const Framebuffer& fb);

// The same with the coverage, the framebuffer's alpha: channels R, G, B, A,
// Z. A is the share of the pixel the scene covers (0 where only the
// background shows, 1 under opaque geometry, fractional coverage's share
// at a partial edge; the samples' mean when supersampled), the channel a
// truth's A is compared with (`turf compare`, docs/design.md §6).
FloatImage toImageWithCoverage(const Framebuffer& fb);

}  // namespace turf::raster
