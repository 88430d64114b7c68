// The CPU oracle's frame: vertex stage, rasterization, fragment stage — the
// shared shaders driven by raster/rasterizer.h.
#pragma once

#include <string>

#include "raster/framebuffer.h"
#include "raster/rasterizer.h"
#include "scene/frame.h"

namespace turf::raster {

// Varyings of the grass draw: the capture layout (shaders/grass.glsl
// packGrassInputs) less gl_FragCoord.z, its last float.
inline constexpr int kGrassVaryings = shader::kCaptureFloats - 1;

struct RenderOptions {
    bool captureGrass = false;  // keep the grass fragments' inputs (fragment replay, trace)
    bool coverage = false;      // keep which triangle wrote each pixel
};

struct RenderOutput {
    Framebuffer fb;
    RasterStats stats;
    CoverageIds coverage;
    double milliseconds = 0;
    std::uint64_t grassFragments = 0;
};

RenderOutput renderCpu(const Frame& frame, const RenderOptions& options = {});

// The fragment stage of the grass alone on given inputs (fragment replay).
shader::GrassFragment shadeGrass(const Frame& frame, const shader::GrassInputs& in);
// The grass inputs the render captured at a pixel (RenderOptions::captureGrass).
shader::GrassInputs capturedInputs(const Framebuffer& fb, std::size_t pixel);

// Draw order of a frame, the same in both back ends: occluders 0 .. n-1,
// then the grass proxy (n).
inline int grassDrawIndex(const Frame& f) {
    return int(f.occluders.size());
}

// The filtered depth-map distance (tile units) the grass stage uses for these
// inputs, or -1 where no sample was reached (depthCoverage in grass.glsl).
double traceDepthDistance(const Frame& frame, const shader::GrassInputs& in);

// `turf trace`: the fragment stage of one pixel, step by step, as text.
std::string tracePixel(const Frame& frame, int x, int y);

}  // namespace turf::raster
