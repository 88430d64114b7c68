// The shared shader source compiled as C++ for the oracle (DESIGN.md §3):
// btf/shader_cpu.h brings btf_common.glsl into turf::shader; grass and
// lambert join it here, in the same namespace with internal linkage.
// Include it in the translation units that run the shaders.
#pragma once

#include "btf/shader_cpu.h"
#include "scene/frame.h"

namespace turf::shader {
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "shaders/grass.glsl"
#include "shaders/lambert.glsl"
#pragma GCC diagnostic pop

// The uniforms as the shader sees them, field by field (clang 14 has no
// parenthesised aggregate initialisation; GrassUniforms mirrors GrassParams).
[[maybe_unused]] GrassParams toGrassParams(const GrassUniforms& u) {
    GrassParams p;
    p.viewProj = u.viewProj;
    p.eye = u.eye;
    p.sunDirection = u.sunDirection;
    p.sunRadiance = u.sunRadiance;
    p.tileSize = u.tileSize;
    p.layerHeight = u.layerHeight;
    p.viewHullRadius = u.viewHullRadius;
    p.lodPixelAngle = u.lodPixelAngle;
    p.btfWidth = u.btfWidth;
    p.btfHeight = u.btfHeight;
    p.numViews = u.numViews;
    p.coefY = u.coefY;
    p.coefCb = u.coefCb;
    p.coefCr = u.coefCr;
    p.silhouettes = u.silhouettes;
    p.depthOffset = u.depthOffset;
    p.seamBlending = u.seamBlending;
    p.chroma = u.chroma;
    p.nearestDirection = u.nearestDirection;
    return p;
}
}  // namespace
}  // namespace turf::shader
