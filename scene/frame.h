// Everything one frame needs, prepared once and identical for both back ends:
// the packed BTF, the meshes, the effect plan and the uniform values. The
// back ends only copy these into their shader parameters.
#pragma once

#include <optional>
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
    // (its indices, in its order): those that may hold a partial fragment
    // (triangleMayHoldPartial). The others' fragments would all stop
    // undrawn (mayBePartial), so the bits are the same. Unset: every
    // triangle (a replay kit's frame).
    std::optional<std::vector<std::uint32_t>> partialPassIndices;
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
// Frame::partialPassIndices for the frame's camera and effects.
void refreshPartialPass(Frame& frame);
// The shadow map's projection and uniforms from frame.effects and the sun.
void refreshShadow(Frame& frame);

}  // namespace turf
