// Everything one frame needs, prepared once and identical for both back ends:
// the packed BTF, the meshes, the effect plan and the uniform values. The
// back ends only copy these into their shader parameters.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

#include <glm/mat4x4.hpp>

#include "btf/asset.h"
#include "btf/btf_textures.h"
#include "scene/effect_plan.h"
#include "scene/geometry.h"
#include "scene/scene.h"
#include "scene/sun_shadow.h"
#include "shaders/interface.h"

namespace turf {

// The uniforms are the shader's own structs (shaders/interface.glsl, one
// field list for both back ends).
using GrassUniforms = shader::GrassParams;
using LambertUniforms = shader::LambertParams;

// The proxy's triangles that may hold a partial fragment with fractional
// coverage (triangleMayHoldPartial), for the eye and pixel angle they were
// chosen for. Pass 2 keeps no fragment of the others (mayBePartial stops
// them, or in a group that runs on, keeps none of them), so drawing these
// alone gives the same bits.
struct PartialPass {
    std::vector<std::uint32_t> triangles;  // the proxy's triangle numbers, ascending
    std::vector<std::uint32_t> indices;    // their vertices, three each: pass 2's draw
    glm::vec3 eye{0.0f};
    float pixelAngle = 0.0f;
};

struct Frame {
    Scene scene;
    BtfTextures btf;
    DirectionSet views, lights;  // the sampled directions (for trace and explain)
    float layerHeight = 0;       // metres
    SceneGeometry geometry;
    EffectPlan effects;
    GrassUniforms grass{};  // the proxy surface at the top of the blade layer
    std::vector<LambertUniforms> occluders;
    glm::vec3 background{0};  // the sky behind everything
    SunShadow shadow;         // with effects.shadows: the casters and the sun's projection
    // Fractional coverage's pass 2 draws these triangles of the proxy alone
    // (PartialPass). Unset: every triangle (a replay kit's frame).
    std::optional<PartialPass> partialPass;
};

Frame prepareFrame(const Scene& scene, const BtfAsset& asset);

// The luma coefficients the level of detail keeps at each pyramid level
// (levels beyond the pyramid repeat coefY): at level k, the last of the
// coefY are left out while their energy there (BtfTextures::lumaLevelEnergy),
// with what coefY already leaves out at level k, stays within what it leaves
// out at level 0 — the truncation error the scene chose, at every distance.
std::array<int, 8> levelCoefficients(const BtfTextures& t, int coefY);

// The uniforms of one supersampling pass (scene/pixel_samples.h): the
// frame's, with both draws' viewProj jittered to sample s of
// scene.camera.samples. With one sample, the frame's own.
struct PassUniforms {
    GrassUniforms grass{};
    std::vector<LambertUniforms> occluders;
};
PassUniforms samplePass(const Frame& frame, int s);
// After the camera or the sun of frame.scene changed (the viewer): recompute
// the uniforms that depend on them; effects and coefficient counts stay.
void refreshCameraAndSun(Frame& frame);
// Frame::partialPass for the frame's camera and effects.
void refreshPartialPass(Frame& frame);
// The list pass 2 draws, or null for every triangle; throws
// std::logic_error where it was chosen for another eye or pixel angle than
// `grass`'s (a camera changed without refreshPartialPass).
// (Inline: turf-replay's GL renderer links no more of scene/ than this.)
inline const PartialPass* partialPassFor(const Frame& frame, const GrassUniforms& grass) {
    if (!frame.partialPass) return nullptr;
    if (frame.partialPass->eye != grass.eye || frame.partialPass->pixelAngle != grass.pixelAngle)
        throw std::logic_error(
            "fractional coverage's pass 2: its triangles were chosen for another camera "
            "(refreshPartialPass after a change of the camera)");
    return &*frame.partialPass;
}
// The shadow map's projection and uniforms from frame.effects and the sun.
void refreshShadow(Frame& frame);

}  // namespace turf
