// The CPU oracle's frame: vertex stage, rasterization, fragment stage — the
// shared shaders driven by raster/rasterizer.h.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "raster/framebuffer.h"
#include "raster/rasterizer.h"
#include "scene/frame.h"

namespace turf::raster {

// Varyings of the grass draw: the capture layout (shaders/grass_inputs.glsl
// packGrassInputs) less gl_FragCoord.z, its last float.
inline constexpr int kGrassVaryings = shader::kCaptureFloats - 1;

struct RenderOptions {
    bool captureGrass = false;  // keep the grass fragments' inputs (fragment replay, trace)
    bool coverage = false;      // keep which triangle wrote each pixel
    // Clipping (raster/rasterizer.h): a GPU's guard band, or llvmpipe's
    // clipper when the oracle is compared with llvmpipe pixel for pixel.
    ClipMode clip = ClipMode::GuardBand;
    // The grass fragment stage's lanes (raster/wide_grass.h): 1, one
    // fragment at a time (as trace does); 4 or 16, that many at once; 0,
    // the fastest this machine runs (autoGrassLanes). The bits are the same.
    int lanes = 0;
    // Fractional coverage with one sample: keep each grass pass as it drew
    // (RenderOutput::grassPasses), for parity's per-pixel verdict.
    bool keepPasses = false;
};

// Groups the wide fragment stage shaded, and those it shaded again lane by
// lane because their lanes took different branches.
struct GrassGroupCounts {
    std::uint64_t groups = 0;
    std::uint64_t diverged = 0;
};

// The sun's shadow map (shaders/sun.glsl): window depth of the nearest
// caster per texel, bottom row first; 1 x 1 holding 1 when shadows are off.
struct ShadowMap {
    int size = 1;
    std::vector<float> depth{1.0f};
    double milliseconds = 0;
    glsl::sampler2D sampler() const { return {depth.data(), size, size, 1, 1}; }
};

// The casters of frame.shadow drawn from the sun with the main pass's rules.
ShadowMap renderShadowMap(const Frame& frame, ClipMode clip = ClipMode::GuardBand);

// One of fractional coverage's grass passes as it drew (docs/design.md
// §1.4): pass 1's frame before the composite, or pass 2's partial fragments
// alone over pass 1's depth (colour 0, and pass 1's depth, where it drew
// none), with the capture and coverage RenderOptions asked for (pass 2's
// triangles in its own setup order, its draw the grass's index) and the
// pass's uniforms.
struct GrassPassOutput {
    Framebuffer fb;
    CoverageIds coverage;
    GrassUniforms uniforms;
};

struct RenderOutput {
    ShadowMap shadowMap;  // the frame's, drawn first
    Framebuffer fb;       // supersampled: the resolved colour, the nearest depth
    RasterStats stats;    // summed over the passes
    CoverageIds coverage;
    // The grass uniforms of the pass fb.capture holds: the frame's (with
    // fractional coverage each pixel's fragment is pass 1's or pass 2's, as
    // coveragePass 1 or 2 of these).
    GrassUniforms captureUniforms;
    double milliseconds = 0;
    std::uint64_t grassFragments = 0;
    GrassGroupCounts grassGroups;  // the wide stage (RenderOptions::lanes > 1)
    // Fractional coverage, with captureGrass and one sample: pass 1's colour
    // where pass 2 drew (what its fragment was composited over), else empty.
    std::vector<glm::vec4> behindPartial;
    // Fractional coverage with RenderOptions::keepPasses and one sample:
    // pass 1's and pass 2's outputs, in that order; else empty.
    std::vector<GrassPassOutput> grassPasses;
};

RenderOutput renderCpu(const Frame& frame, const RenderOptions& options = {});

// The fragment stage of the grass alone on given inputs (fragment replay),
// with the frame's shadow map (renderShadowMap).
shader::GrassFragment shadeGrass(const Frame& frame, const ShadowMap& shadowMap,
                                 const shader::GrassInputs& in);
// The same with given uniforms (a supersampling pass's: RenderOutput::captureUniforms).
shader::GrassFragment shadeGrass(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                                 const shader::GrassInputs& in);
// Every step's values of the fragment stage on given inputs, in the order of
// TURF_GRASS_STEP_VALUES (shaders/grass_steps.glsl): what GL's replay of the steps
// writes, for the per-step parity report.
std::array<float, shader::kGrassStepValues> shadeGrassSteps(const Frame& frame, const ShadowMap& shadowMap,
                                                            const GrassUniforms& u,
                                                            const shader::GrassInputs& in);
// The fragment stage's steps by name, in the order grassSteps runs them
// (shaders/grass_steps.glsl): the one naming that the shader's comments, the
// STEP list, `turf trace`, `turf explain` and the parity reports share.
// The footprint step has no value of its own in the list.
inline constexpr const char* kGrassSteps[] = {"cell",         "directions", "footprint", "depth",
                                              "coefficients", "colour",     "sun",       "output"};
inline constexpr std::size_t kGrassStepCount = sizeof kGrassSteps / sizeof kGrassSteps[0];
// The position of a step's name in kGrassSteps (kGrassStepCount for none).
constexpr std::size_t stepIndex(std::string_view step) {
    for (std::size_t i = 0; i < kGrassStepCount; ++i)
        if (step == kGrassSteps[i]) return i;
    return kGrassStepCount;
}
// Each value's step and its own name.
struct GrassStepValue {
    std::size_t stepIndex;  // into kGrassSteps
    const char* step;
    const char* name;
};
const std::array<GrassStepValue, shader::kGrassStepValues>& grassStepValues();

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
