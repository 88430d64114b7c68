// The GL back end: uploads a Frame (the same packed textures, meshes and
// uniform values the oracle uses), draws it into float colour and depth
// targets and reads it back. Fragment replay (docs/design.md §4.1) is
// gpu/replay_job.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "gpu/replay_job.h"
#include "scene/frame.h"

namespace turf::gpu {

struct GlImage {
    int width = 0, height = 0;
    std::vector<glm::vec4> color;  // bottom row first, as glReadPixels
    std::vector<float> depth;
    double milliseconds =
        0;  // draw + finish of every pass, without upload or read-back (shadow pass included)
    double shadowMilliseconds = 0;  // the shadow pass alone
};

// One pass of the whole pipeline with the grass's own inputs kept (parity's
// per-pixel verdict, docs/parity.md): the colour, and per pixel the inputs GL
// interpolated for the grass fragment that won it, in the capture layout
// (shader::kCaptureFloats each), where `grass` is 1.
struct GlCapture {
    int width = 0, height = 0;
    std::vector<glm::vec4> color;  // bottom row first
    std::vector<float> depth;      // the depth buffer after the pass
    std::vector<float> inputs;
    std::vector<std::uint8_t> grass;
    int subpixelBits = 0;  // GL_SUBPIXEL_BITS of the context
};

class GlRenderer {
public:
    // Needs a current GL 4.5 context (gpu/gl_context.h). The grass's
    // textures are the frame's BTF (gpu/replay_frame.h grassTextures), or
    // `textures` where given, in that order (a kit's, which turf-replay
    // draws with a Frame that holds no BTF).
    explicit GlRenderer(const Frame& frame, const std::vector<ReplayTexture>* textures = nullptr);
    ~GlRenderer();
    GlRenderer(const GlRenderer&) = delete;
    GlRenderer& operator=(const GlRenderer&) = delete;

    // Draws the frame; reads it back unless told not to, and blits it to the
    // current window's framebuffer when a window size is given.
    GlImage render(bool readBack = true, int windowWidth = 0, int windowHeight = 0);
    // Which grass pass a capture keeps: the frame's (with fractional
    // coverage its pass 1, the frame before the composite), or fractional
    // coverage's pass 2 alone over pass 1's depth (colour 0 where it draws
    // nothing; docs/design.md §1.4).
    enum class CapturedPass { Frame, Partial };
    // The pass again through the capture program (one sample per pixel).
    GlCapture renderCapture(CapturedPass pass = CapturedPass::Frame);
    // The GrassParams fields as the C++ side sets them, and the ones the
    // linked GL program has (sorted): a test holds the two equal.
    static std::vector<std::string> grassUniformNames();
    std::vector<std::string> activeGrassUniforms() const;
    // The sun's shadow map the last render drew, bottom row first (empty
    // when shadows were off); the oracle's is raster::renderShadowMap.
    std::vector<float> shadowMap() const;
    // Re-reads the uniforms (the viewer changes the camera, sun, counts).
    void updateUniforms(const Frame& frame);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace turf::gpu
