// The whole pipeline judged pixel by pixel (docs/parity.md, "The whole
// pipeline, pixel by pixel"): for every pixel whose colour or depth differs
// between the oracle and a GL implementation, a verdict — within GL's
// rules, and by which freedom; outside them, and what first left its
// allowance; or no verdict, and why. It uses the implementation's own
// grass inputs (gpu::GlRenderer::renderCapture), not the oracle's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "gpu/gl_renderer.h"
#include "raster/renderer.h"

namespace turf {

enum class PixelVerdict : std::uint8_t {
    Same,           // colour and depth bits equal
    Interpolation,  // within: the stage gives GL's bits on GL's own inputs, and those are within the
                    // interpolation allowance of the oracle's
    Stage,          // within: on GL's own inputs the stage differs, within GLSL's precision
    Coverage,       // within: grass on one side only, a grass edge within the sample point's freedom
    Outside,        // outside: an input past its allowance, or the stage outside GLSL's precision
    NoVerdict,      // see PixelVerdicts::why
};

struct PixelVerdicts {
    std::vector<PixelVerdict> pixel;
    std::uint64_t differing = 0, interpolation = 0, stage = 0, coverageEdge = 0, outside = 0;
    std::uint64_t outsideCoverage = 0;  // of `outside`: grass against the background with no edge near
    // Without a verdict, by reason.
    std::uint64_t coverage = 0;    // grass against the background where a grass triangle is clipped
    std::uint64_t depthOrder = 0;  // grass on one side, an occluder on the other: the depth test
    // Grass on one side off any proxy edge, silhouettes on: the silhouette's
    // test decided otherwise (the discard's half, or pass 2's partial share).
    std::uint64_t silhouette = 0;
    // The same inputs and stage bits, other output: the shadow map or the
    // uniforms; with fractional coverage also both passes the oracle's bits
    // and the frame not (the composite).
    std::uint64_t unexplained = 0;
    std::uint64_t notGrass = 0;      // an occluder on both sides: Lambert's inputs are not captured
    std::uint64_t stageUnknown = 0;  // the stage differs and the precision verdict has none
    // The first outside pixel (row-major from the bottom row): where, what, by how much.
    int firstX = -1, firstY = -1;
    std::string firstWhat;
    double firstBy = 0;  // ULP past the allowance
    int subpixelBits = 0;
    double milliseconds = 0;
};

// `oracle` the oracle's render with its capture and coverage (the
// clipper parity chose), `gl` the implementation's render of the same
// frame, `capture` its pass with inputs, `glShadow` its shadow map (empty:
// shadows off), `u` the pass's uniforms (RenderOutput::captureUniforms).
PixelVerdicts judgePixels(const Frame& frame, const raster::RenderOutput& oracle, const gpu::GlImage& gl,
                          const gpu::GlCapture& capture, const std::vector<float>& glShadow,
                          const GrassUniforms& u);

// The same for a frame of fractional coverage (docs/design.md §1.4), whose
// pixels are pass 2's partial fragments composited over pass 1's frame:
// `oracle` rendered with RenderOptions::keepPasses (and its capture and
// coverage), `first` and `partial` GL's captures of pass 1 and pass 2
// (GlRenderer::CapturedPass). Each pass is judged on its own capture with
// its own uniforms; a pixel of the frame that differs takes the verdict of
// the pass that tells most (outside, then no verdict, then the freedoms),
// and one whose passes both hold the oracle's bits is unexplained (the
// composite). Throws std::invalid_argument where a pass or capture is
// missing or of another size than the frame.
PixelVerdicts judgeFractionalPixels(const Frame& frame, const raster::RenderOutput& oracle,
                                    const gpu::GlImage& gl, const gpu::GlCapture& first,
                                    const gpu::GlCapture& partial, const std::vector<float>& glShadow);

}  // namespace turf
