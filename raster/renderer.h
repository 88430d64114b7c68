// The CPU oracle's frame: vertex stage, rasterization, fragment stage — the
// shared shaders driven by raster/rasterizer.h.
#pragma once

#include <string>

#include "raster/framebuffer.h"
#include "raster/rasterizer.h"
#include "scene/frame.h"

namespace turf::raster {

// Varyings of the grass draw, in order (also the G-buffer layout).
inline constexpr int kGrassVaryings = 11;  // uv(2) viewLocal(3) lightLocal(3) worldPos(3)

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
struct GrassInputs {
    float uv[2], viewLocal[3], lightLocal[3], worldPos[3], fragCoordZ;
};
struct GrassOutput {
    float color[4];
    float depth;
    bool keep;
};
GrassOutput shadeGrass(const Frame& frame, const GrassInputs& in, bool backstop = false);

// Draw order of a frame, the same in both back ends: occluders 0 .. n-1,
// then the grass proxy (n), then the backstop (n + 1) when there is one.
inline int grassDrawIndex(const Frame& f) {
    return int(f.occluders.size());
}
inline int backstopDrawIndex(const Frame& f) {
    return int(f.occluders.size()) + 1;
}

// The filtered depth-map distance (tile units) the grass stage uses for these
// inputs, or -1 where no sample hit a blade (depthCoverage in grass.glsl).
double traceDepthDistance(const Frame& frame, const GrassInputs& in);

// `turf trace`: the fragment stage of one pixel, step by step, as text.
std::string tracePixel(const Frame& frame, int x, int y);

}  // namespace turf::raster
