#include "scene/effect_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "base/error.h"

namespace turf {

namespace {

// Views steeper than this from the normal are "grazing": beyond it the
// depth map's sentinel starts to carve a silhouette (paper §3.3, Fig. 3).
constexpr float kGrazingCos = 0.34f;  // about 70 degrees

std::string onOff(bool b) {
    return b ? "on" : "off";
}

// The reason for an effect fixed on or off (not auto): "(scene)" or
// "(default)". The Scene keeps only the value, not whether its file named
// the key (scene/scene_file.cpp falls back to Effects{}'s value), so a value
// equal to the default is called the default, true whether or not the file
// repeated it; only a value the default does not have came from the scene.
std::string fixedReason(const std::string& name, Toggle t, Toggle byDefault) {
    return name + ": " + onOff(t == Toggle::On) + (t == byDefault ? " (default)" : " (scene)");
}

}  // namespace

std::string EffectPlan::summary() const {
    std::string s = "effects:";
    for (std::size_t i = 0; i < reasons.size(); ++i) s += (i ? "; " : " ") + reasons[i];
    return s;
}

EffectPlan planEffects(const Scene& scene, const Mesh& proxy, double chromaEnergy) {
    EffectPlan p;
    const Effects& fx = scene.effects;
    const Effects byDefault;
    const glm::mat4 vp = scene.camera.viewProjection();

    // Silhouettes: is any visible part of the proxy seen at a grazing angle?
    if (fx.silhouettes == Toggle::Auto) {
        float minCos = 1.0f;
        std::size_t visible = 0;
        for (std::size_t v = 0; v < proxy.positions.size(); ++v) {
            glm::vec4 c = vp * glm::vec4(proxy.positions[v], 1.0f);
            if (!(c.w > 0) || std::abs(c.x) > c.w || std::abs(c.y) > c.w || std::abs(c.z) > c.w) continue;
            ++visible;
            glm::vec3 toEye = glm::normalize(scene.camera.position - proxy.positions[v]);
            minCos = std::min(minCos, glm::dot(toEye, proxy.normals[v]));
        }
        p.silhouettes = minCos < kGrazingCos;
        char buf[160];
        std::snprintf(
            buf, sizeof buf,
            "silhouettes: %s (auto: steepest visible view %.0f deg from the normal, grazing from %.0f)",
            onOff(p.silhouettes).c_str(), double(std::acos(std::clamp(minCos, -1.0f, 1.0f)) * 57.29578f),
            double(std::acos(kGrazingCos) * 57.29578f));
        p.reasons.push_back(visible ? buf : "silhouettes: off (auto: no grass in view)");
    } else {
        p.silhouettes = fx.silhouettes == Toggle::On;
        p.reasons.push_back(fixedReason("silhouettes", fx.silhouettes, byDefault.silhouettes));
    }

    if (fx.externalOcclusion == Toggle::Auto) {
        p.externalOcclusion = !scene.occluders.empty();
        p.reasons.push_back("external occlusion: " + onOff(p.externalOcclusion) +
                            " (auto: " + std::to_string(scene.occluders.size()) + " occluders" +
                            (p.externalOcclusion ? ")" : "; early depth rejection stays on)"));
    } else {
        p.externalOcclusion = fx.externalOcclusion == Toggle::On;
        p.reasons.push_back(
            fixedReason("external occlusion", fx.externalOcclusion, byDefault.externalOcclusion));
    }

    if (fx.seamBlending == Toggle::Auto) {
        p.seamBlending = true;
        p.reasons.push_back("seam blending: on (auto: tiles repeat across the terrain)");
    } else {
        p.seamBlending = fx.seamBlending == Toggle::On;
        p.reasons.push_back(fixedReason("seam blending", fx.seamBlending, byDefault.seamBlending));
    }

    if (fx.chroma == Toggle::Auto) {
        p.chroma = chromaEnergy > 1e-6;
        p.reasons.push_back(std::string("chroma: ") + onOff(p.chroma) +
                            (p.chroma ? " (auto: the BTF has colour)" : " (auto: the BTF is grey)"));
    } else {
        p.chroma = fx.chroma == Toggle::On;
        p.reasons.push_back(fixedReason("chroma", fx.chroma, byDefault.chroma));
    }

    // Level of detail changes the picture (fewer eigen-textures far away), so
    // it is the scene's choice: auto is off.
    p.lod = fx.lod == Toggle::On;
    p.reasons.push_back(fx.lod == Toggle::Auto
                            ? "lod: off (auto: lod changes the picture, so only the scene turns it on)"
                            : fixedReason("lod", fx.lod, byDefault.lod));
    return p;
}

}  // namespace turf
