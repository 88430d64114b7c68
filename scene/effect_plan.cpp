#include "scene/effect_plan.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "base/error.h"
#include "scene/pixel_samples.h"
#include "scene/sun_shadow.h"

namespace turf {

namespace {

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

// All of the points lie outside one clip plane of `vp`: none of their convex
// hull is in view.
bool outsideView(const glm::mat4& vp, const std::vector<glm::vec3>& points) {
    std::vector<glm::vec4> c;
    for (const glm::vec3& q : points) c.push_back(vp * glm::vec4(q, 1.0f));
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {-1.0f, 1.0f}) {
            bool all = true;
            for (const glm::vec4& k : c) all = all && sign * k[axis] > k.w;
            if (all) return true;
        }
    return false;
}

}  // namespace

std::string EffectPlan::summary() const {
    std::string s = "effects:";
    for (std::size_t i = 0; i < reasons.size(); ++i) s += (i ? "; " : " ") + reasons[i];
    for (const std::string& w : warnings) s += "\nwarning: " + w;
    return s;
}

namespace {

// Whether a point lies inside a closed mesh: a ray from it crosses the
// surface an odd number of times. The ray leans in a direction no mesh
// turf builds has an edge or a vertex along (a sphere's pole sits right
// above its centre), and each crossing is Moller and Trumbore's test.
bool insideClosedMesh(const Mesh& m, glm::vec3 p) {
    const glm::vec3 d = glm::normalize(glm::vec3(0.2113249f, 0.1547005f, 0.9651491f));
    int crossings = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                        c = m.positions[m.indices[3 * t + 2]];
        const glm::vec3 e1 = b - a, e2 = c - a, q = glm::cross(d, e2);
        const float det = glm::dot(e1, q);
        if (!(std::abs(det) > 0.0f)) continue;
        const glm::vec3 s = p - a;
        const float u = glm::dot(s, q) / det;
        const glm::vec3 r = glm::cross(s, e1);
        const float v = glm::dot(d, r) / det;
        if (u < 0.0f || v < 0.0f || u + v > 1.0f) continue;
        crossings += glm::dot(e2, r) / det > 0.0f;
    }
    return crossings % 2 == 1;
}

std::string metres(float m) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g m", double(m));
    return buf;
}

// The soil's border vertices (a plane's or hills' grid: those on its
// bounding rectangle), raised to the top of the blade layer, that lie in
// view: where the ground ends in the picture. Linear in the vertices.
std::size_t borderVerticesInView(const Mesh& soil, float layerHeight, const glm::mat4& vp) {
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const glm::vec3& p : soil.positions)
        lo = glm::min(lo, glm::vec2(p)), hi = glm::max(hi, glm::vec2(p));
    std::size_t n = 0;
    for (const glm::vec3& p : soil.positions) {
        if (!(p.x == lo.x || p.x == hi.x || p.y == lo.y || p.y == hi.y)) continue;
        const glm::vec4 c = vp * glm::vec4(p.x, p.y, p.z + layerHeight, 1.0f);
        n += c.w > 0 && std::abs(c.x) < c.w && std::abs(c.y) < c.w && c.z > -c.w && c.z < c.w;
    }
    return n;
}

// Whether every edge of the mesh is shared by exactly two triangles: only
// then has it an inside (an open mesh, a roof or a post without its foot,
// has none).
bool closedMesh(const Mesh& m) {
    // Vertices by position, to a millionth of the mesh's size: a sphere's
    // seam and poles repeat a position under other indices (its sin and cos
    // of 0 and 2 pi differ in the last bits), and a pole's triangles have an
    // edge of length 0.
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const glm::vec3& p : m.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    const double cell = std::max(1e-30, 1e-6 * double(glm::length(hi - lo)));
    std::map<std::array<long long, 3>, std::uint32_t> byPosition;
    std::vector<std::uint32_t> same(m.positions.size());
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const glm::vec3 q = m.positions[v] - lo;
        const std::array<long long, 3> key = {std::llround(double(q.x) / cell),
                                              std::llround(double(q.y) / cell),
                                              std::llround(double(q.z) / cell)};
        same[v] = byPosition.try_emplace(key, std::uint32_t(v)).first->second;
    }
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t a = same[m.indices[3 * t + k]], b = same[m.indices[3 * t + (k + 1) % 3]];
            if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
        }
    for (const auto& [edge, count] : uses)
        if (count != 2) return false;
    return !uses.empty();
}

}  // namespace

std::vector<std::string> cameraWarnings(glm::vec3 eye, const SceneGeometry& geometry, float layerHeight) {
    std::vector<std::string> out;
    const SoilPoint soil = SoilLocator(geometry.soil).below(eye);
    if (std::isfinite(soil.height)) {
        if (soil.height < 0.0f) {
            out.push_back(
                "camera.position is " + metres(-soil.height) +
                " under the terrain: the frame shows the soil from below (sky above and below a dark "
                "band); move the camera above the terrain");
        } else if (soil.height < 2.0f * layerHeight) {
            // The BTF holds the layer as seen from above its top (paper §3):
            // from inside it, or grazing it, there are no blades to show.
            out.push_back("camera.position is " + metres(soil.height) + " above the soil, " +
                          (soil.height < layerHeight ? "inside" : "grazing") + " the " + metres(layerHeight) +
                          " blade layer: the BTF shows the layer from above its top only (paper §3), so "
                          "the grass is a smeared carpet under a straight horizon where the truth has "
                          "blades against the sky; raise the camera above " +
                          metres(2.0f * layerHeight) + " or see the blades with turf truth");
        }
    }
    for (std::size_t k = 0; k < geometry.occluders.size(); ++k)
        if (closedMesh(geometry.occluders[k]) && insideClosedMesh(geometry.occluders[k], eye))
            out.push_back("camera.position is inside occluders[" + std::to_string(k) +
                          "]: the frame shows its inside faces (a grey smear); move the camera out of it");
    return out;
}

// The largest principal curvature of a (kTT, kTB, kBB) tensor.
float maxPrincipal(glm::vec3 k) {
    const float mid = 0.5f * (k.x + k.z), half = 0.5f * (k.x - k.z);
    return mid + std::sqrt(half * half + k.y * k.y);
}

// A fragment's view ray leaves the layer only if sin^2(theta) (1 + h k)^2 >=
// 1 for its own k and theta (layerExit). Over a triangle k is at most the
// largest principal curvature of its vertices (the largest eigenvalue of an
// interpolated tensor is at most the largest of theirs) and cos(theta) at
// least the smallest of the vertices' (the normalised blend of unit vectors
// has at least their smallest z), so the bound uses both. A margin of 1e-3
// covers float rounding in the shader.
bool triangleMayExitLayer(const Mesh& proxy, std::size_t t, glm::vec3 eye, float h) {
    float kMax = -std::numeric_limits<float>::infinity(), cosMin = 1.0f;
    for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = proxy.indices[3 * t + c];
        kMax = std::max(kMax, maxPrincipal(proxy.curvatures[v]));
        cosMin = std::min(cosMin, glm::dot(glm::normalize(eye - proxy.positions[v]), proxy.normals[v]));
    }
    if (!(kMax > 0.0f)) return false;    // flat or concave: the ray never leaves
    if (!(cosMin > 1e-5f)) return true;  // convex, seen edge-on or from below: the rule discards there
    const float g = 1.0f + h * kMax;
    return (1.0f - cosMin * cosMin) * g * g >= 1.0f - 1e-3f;
}

// The layer's end (layerEnd): a ray entering the top at angle theta from
// the normal gets as deep as the soil after h / cos(theta) along it (no
// more than that horizontally, whatever the slope); where the end wall is
// farther than that it meets every sample (reachDepth >= h, depthCoverage
// in shaders/grass.glsl). On a planar triangle cos(theta) is least at a
// vertex (the eye's height over the plane over the distance, which is
// convex), so the vertices bound it; 1 % and 1e-3 m cover the interpolated
// normals and float rounding. An apron vertex lies outside: always.
bool triangleMayReachLayerEnd(const Mesh& proxy, std::size_t t, glm::vec3 eye, glm::vec2 lo, glm::vec2 hi,
                              float h, float shortfall) {
    float cosMin = 1.0f;
    for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = proxy.indices[3 * t + c];
        cosMin = std::min(cosMin, glm::dot(glm::normalize(eye - proxy.positions[v]), proxy.normals[v]));
    }
    if (!(cosMin > 1e-4f)) return true;  // seen edge-on or from below
    const float reach = 1.01f * (h + shortfall) / cosMin + 1e-3f;
    for (int c = 0; c < 3; ++c) {
        const glm::vec3 p = proxy.positions[proxy.indices[3 * t + c]];
        if (p.x - lo.x < reach || hi.x - p.x < reach || p.y - lo.y < reach || hi.y - p.y < reach) return true;
    }
    return false;
}

// Fractional coverage's pass 2 draws a fragment only where some ray of its
// pixel may leave the layer before the soil (mayBePartial): the centre ray
// through a curved exit (triangleMayExitLayer), or a ray of its footprint
// at the field's end. The footprint's shallowest sub-ray gets 3/8 of the
// pixel's width less deep than the centre ray (reachFootprint: the
// distance times the pixel's angle, over sin(theta) at a wall, sin(theta)
// taken as at least 0.1), the distance at most a vertex's (it is convex).
bool triangleMayHoldPartial(const Mesh& proxy, std::size_t t, glm::vec3 eye, const glm::vec2 field[2],
                            float h, float pixelAngle) {
    if (triangleMayExitLayer(proxy, t, eye, h)) return true;
    if (!field) return false;
    float distance = 0.0f;
    for (int c = 0; c < 3; ++c)
        distance = std::max(distance, glm::length(proxy.positions[proxy.indices[3 * t + c]] - eye));
    const float shortfall = 0.375f * distance * pixelAngle / 0.1f;
    return triangleMayReachLayerEnd(proxy, t, eye, field[0], field[1], h, shortfall);
}

namespace {

// What each decision of planEffects reads: the scene, its geometry, the
// BTF's traits, the effects as the scene set them and as Effects{} starts,
// the camera's matrix and the proxy triangles in view.
struct PlanInputs {
    const Scene& scene;
    const SceneGeometry& geometry;
    float layerHeight;
    const BtfTraits& btf;
    const Mesh& proxy;
    const Effects& fx;
    const Effects& byDefault;
    const glm::mat4& vp;
    const std::vector<std::size_t>& inViewTriangles;
    void planSilhouettes(EffectPlan& p) const;
    void planExternalOcclusion(EffectPlan& p) const;
    void planTilesAndColour(EffectPlan& p) const;
    void planShadowMap(EffectPlan& p) const;
    void planGrassShadows(EffectPlan& p) const;
    void planSelfShadows(EffectPlan& p) const;
    void planSunAndCamera(EffectPlan& p) const;
};

// Silhouettes: with them off every fragment is kept. With them on a
// fragment is discarded only where its ray leaves the layer or meets the
// sentinel, so off changes nothing where no triangle in view can do either.
void PlanInputs::planSilhouettes(EffectPlan& p) const {
    if (fx.silhouettes == Toggle::Auto) {
        const std::size_t inView = inViewTriangles.size();
        std::size_t mayExit = 0;
        glm::vec2 field[2];
        const bool bounded = terrainRectangle(scene.terrain, field[0], field[1]);
        // With fractional coverage a pixel is partial where any ray of its
        // footprint leaves the layer before the soil, not its centre's alone.
        const bool fractional = fx.coverage == "fractional";
        const Camera& c = scene.camera;
        const float angle = pixelAngle(c.fovYDeg, c.height, c.samples);
        for (std::size_t t : inViewTriangles)
            mayExit += fractional ? triangleMayHoldPartial(proxy, t, c.position, bounded ? field : nullptr,
                                                           layerHeight, angle)
                                  : triangleMayExitLayer(proxy, t, c.position, layerHeight) ||
                                        (bounded && triangleMayReachLayerEnd(proxy, t, c.position, field[0],
                                                                             field[1], layerHeight));
        p.silhouettes = inView > 0 && (mayExit > 0 || btf.emptyDepth > 0);
        std::string why;
        if (inView == 0)
            why = "no grass in view";
        else if (mayExit > 0)
            why = std::to_string(mayExit) + " of " + std::to_string(inView) +
                  " triangles in view can see the ray leave the layer (a crest, or the field's end)";
        else if (btf.emptyDepth > 0)
            why = "the depth maps hold " + std::to_string(btf.emptyDepth) + " empty samples";
        else
            why = "no ray in view can leave the layer (flat, concave or not grazing)";
        p.reasons.push_back("silhouettes: " + onOff(p.silhouettes) + " (auto: " + why + ")");
    } else {
        p.silhouettes = fx.silhouettes == Toggle::On;
        p.reasons.push_back(fixedReason("silhouettes", fx.silhouettes, byDefault.silhouettes));
    }
    // Fractional coverage acts where silhouettes cut; with them off there
    // is nothing to cut.
    p.fractionalCoverage = p.silhouettes && fx.coverage == "fractional";
    p.reasons.push_back("coverage: " + fx.coverage + " (" +
                        (fx.coverage == byDefault.coverage ? "default" : "scene") +
                        (p.silhouettes ? "" : "; silhouettes off: nothing to cut") + ")");
}

// External occlusion: the offset depth decides which of two fragments
// in a pixel wins, and can push one past the far plane. Off keeps every
// bit of the colour (the depth buffer, Z, differs) only where no pixel
// holds two fragments — no occluders, and a proxy that cannot overlap
// itself on screen — and no grass lies within the largest offset of the
// far plane. A graph over a rectangle (plane, hills) overlaps itself
// only where a triangle in view faces away from the eye.
void PlanInputs::planExternalOcclusion(EffectPlan& p) const {
    if (fx.externalOcclusion == Toggle::Auto) {
        std::string why;
        if (!scene.occluders.empty()) {
            why = std::to_string(scene.occluders.size()) + " occluders";
        } else if (scene.terrain.kind == "mesh") {
            why = "a mesh terrain may hide grass behind grass";
        } else {
            std::size_t away = 0, nearFar = 0;
            const glm::mat4 view = scene.camera.view();
            for (std::size_t t = 0; t < inViewTriangles.size(); ++t) {
                const std::uint32_t* i = &proxy.indices[3 * inViewTriangles[t]];
                const glm::vec3 a = proxy.positions[i[0]], b = proxy.positions[i[1]],
                                c = proxy.positions[i[2]];
                const glm::vec3 n = glm::cross(b - a, c - a);
                // Front-facing and not folded over (a fold, where the lifted
                // proxy turns upside down, overlaps itself too).
                away += !(n.z > 0.0f && glm::dot(n, scene.camera.position - a) > 0.0f);
                float depth = 0;
                for (const glm::vec3& q : {a, b, c}) depth = std::max(depth, -(view * glm::vec4(q, 1.0f)).z);
                nearFar += depth + btf.maxOffset >= scene.camera.farPlane;
            }
            if (away > 0)
                why = std::to_string(away) + " triangles in view face away (grass may hide grass)";
            else if (nearFar > 0)
                why = std::to_string(nearFar) +
                      " triangles in view are within the largest depth offset of the far plane";
        }
        p.externalOcclusion = !why.empty();
        p.reasons.push_back("external occlusion: " + onOff(p.externalOcclusion) + " (auto: " +
                            (why.empty()
                                 ? "no occluders, and no grass can hide grass; early depth rejection stays on"
                                 : why) +
                            ")");
    } else {
        p.externalOcclusion = fx.externalOcclusion == Toggle::On;
        p.reasons.push_back(
            fixedReason("external occlusion", fx.externalOcclusion, byDefault.externalOcclusion));
    }
}

// Seam blending, chroma, level of detail and the pyramid.
void PlanInputs::planTilesAndColour(EffectPlan& p) const {
    if (fx.seamBlending == Toggle::Auto) {
        p.seamBlending = true;
        p.reasons.push_back("seam blending: on (auto: tiles repeat across the terrain)");
    } else {
        p.seamBlending = fx.seamBlending == Toggle::On;
        p.reasons.push_back(fixedReason("seam blending", fx.seamBlending, byDefault.seamBlending));
    }

    // Chroma off adds exact zeros instead of the chroma sums: the same bits
    // only where every chroma value is zero.
    if (fx.chroma == Toggle::Auto) {
        p.chroma = btf.chroma;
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

    // The pyramid filters what a sample covers: it changes the picture
    // wherever a sample covers more than a texel, so it is the scene's choice.
    p.pyramid = fx.pyramid == Toggle::On;
    p.reasons.push_back(
        fx.pyramid == Toggle::Auto
            ? "pyramid: off (auto: filtering changes the picture, so only the scene turns it on)"
            : fixedReason("pyramid", fx.pyramid, byDefault.pyramid));
}

// Shadows: with them on, a fragment's direct sun is what the sun's
// shadow map lets through (shaders/sun.glsl). Off gives the same bits
// where that is all of it for every fragment in view: where no caster's
// shadow volume (its box swept along the sun, grown by the filter's
// reach and the largest bias) reaches the view. The soil casts only
// where it can shadow itself (terrainMayShadowItself), with shadows on
// or auto alike, since otherwise it darkens nothing.
void PlanInputs::planShadowMap(EffectPlan& p) const {
    const glm::vec3 sun = scene.sunDirection;
    p.terrainCastsShadows = terrainMayShadowItself(geometry.soil, sun);
    if (fx.shadows == Toggle::Auto) {
        const SunShadow fit = fitSunShadow(geometry, sun, scene.shadowMapSize, p.terrainCastsShadows);
        std::size_t occludersInView = 0;
        for (const Mesh& o : geometry.occluders) occludersInView += !outsideView(vp, o.positions);
        std::string why;
        bool on = false;
        if (fit.casterCount == 0) {
            why = "nothing casts: no occluders, and the terrain cannot shadow itself under this sun";
        } else if (p.terrainCastsShadows && (!inViewTriangles.empty() || occludersInView > 0)) {
            // The soil's shadow falls on the grass and on the occluders
            // standing on it alike.
            on = true;
            why = !inViewTriangles.empty() ? "the terrain can shadow itself under this sun"
                                           : "the terrain can shadow the " + std::to_string(occludersInView) +
                                                 " occluders in view under this sun";
        } else {
            float floorZ = std::numeric_limits<float>::infinity();
            for (const glm::vec3& q : geometry.soil.positions) floorZ = std::min(floorZ, q.z);
            const float margin = 12.0f * fit.texelMeters;
            // A grass fragment looks its shadow up at its blade point, up to
            // the largest depth offset behind the proxy: the far plane moves
            // back by that much.
            Camera deeper = scene.camera;
            deeper.farPlane += btf.maxOffset;
            const glm::mat4 vpDeeper = deeper.viewProjection();
            std::size_t reaching = 0;
            for (const Mesh& o : geometry.occluders)
                reaching += !outsideView(vpDeeper, shadowVolumeCorners(o, sun, floorZ, margin));
            on = reaching > 0;
            why = on ? std::to_string(reaching) + " of " + std::to_string(geometry.occluders.size()) +
                           " occluders can shadow what is in view"
                     : "no occluder's shadow can reach the view";
        }
        p.shadows = on;
        p.reasons.push_back("shadows: " + onOff(p.shadows) + " (auto: " + why + ")");
    } else {
        p.shadows = fx.shadows == Toggle::On;
        p.reasons.push_back(fixedReason("shadows", fx.shadows, byDefault.shadows));
    }
}

// Grass shadows on occluders, the same toggle: off is the same bits where
// no occluder in view reaches into the blade layer (bladeTransmittance
// is 1 above it; a millimetre of margin for the interpolated height).
void PlanInputs::planGrassShadows(EffectPlan& p) const {
    if (fx.shadows == Toggle::Auto) {
        std::size_t inLayer = 0, inView = 0;
        for (const Mesh& o : geometry.occluders) {
            if (outsideView(vp, o.positions)) continue;
            ++inView;
            float lowest = std::numeric_limits<float>::infinity();
            for (float h : o.soilHeights) lowest = std::min(lowest, h);
            inLayer += lowest < layerHeight + 1e-3f;
        }
        p.grassShadows = inLayer > 0;
        p.reasons.push_back("grass shadows on occluders: " + onOff(p.grassShadows) + " (auto: " +
                            (inLayer > 0 ? std::to_string(inLayer) + " of " + std::to_string(inView) +
                                               " occluders in view stand in the blade layer"
                                         : std::string("no occluder in view stands in the blade layer")) +
                            ")");
    } else {
        p.grassShadows = fx.shadows == Toggle::On;
        p.reasons.push_back(fixedReason("grass shadows on occluders", fx.shadows, byDefault.shadows));
    }
}

// Self-shadowing at run time (the paper's §5): for a BTF baked without
// the blades' shadows. It changes the picture, so auto follows the
// asset: on exactly when the bake left the shadows out.
void PlanInputs::planSelfShadows(EffectPlan& p) const {
    if (fx.selfShadows == Toggle::Auto) {
        p.selfShadows = !btf.bakedShadows;
        p.reasons.push_back(std::string("self-shadows at run time: ") + onOff(p.selfShadows) +
                            (p.selfShadows ? " (auto: the BTF was baked without shadows)"
                                           : " (auto: the BTF has its shadows baked in)"));
    } else {
        p.selfShadows = fx.selfShadows == Toggle::On;
        p.reasons.push_back(fixedReason("self-shadows at run time", fx.selfShadows, byDefault.selfShadows));
    }
}

// A sun below the world horizon is a sunset: no direct sun where the
// ground faces away from it (sunAboveHorizon), the sky everywhere.
void PlanInputs::planSunAndCamera(EffectPlan& p) const {
    const glm::vec3 sun = scene.sunDirection;
    if (!(sun.z > 0.0f))
        p.reasons.push_back(
            "sun: below the horizon (z = " + std::to_string(sun.z).substr(0, 6) +
            "): direct sun only on slopes that face it, the sky's part elsewhere; the sky "
            "itself stays the bake's daylight sky x sun.radiance: for a dusk set sky.radiance "
            "(the background) and lower sun.radiance (the sky light on grass and occluders)");
    p.warnings = cameraWarnings(scene.camera.position, geometry, layerHeight);
    // The default terrain is small (8 m): a camera that sees its edge sees
    // the world end, which nobody who left terrain.size out expects. A
    // scene that sets the size has chosen its field.
    if (scene.terrain.kind != "mesh" && !scene.terrain.sizeGiven)
        if (const std::size_t edges = borderVerticesInView(geometry.soil, layerHeight, vp); edges > 0) {
            char size[64];
            std::snprintf(size, sizeof size, "%g x %g m", double(scene.terrain.size[0]),
                          double(scene.terrain.size[1]));
            p.warnings.push_back(std::string("the default terrain (") + size + ") ends in view (" +
                                 std::to_string(edges) +
                                 " of its border points): the background shows where the ground ends; set "
                                 "terrain.size (and terrain.resolution with it, about 8 cells a metre)");
        }
}

}  // namespace

EffectPlan planEffects(const Scene& scene, const SceneGeometry& geometry, float layerHeight,
                       const BtfTraits& btf) {
    const Mesh& proxy = geometry.proxy;
    EffectPlan p;
    const Effects& fx = scene.effects;
    const Effects byDefault;
    const glm::mat4 vp = scene.camera.viewProjection();

    // The proxy triangles in view: all but those whose three vertices lie
    // outside one clip plane.
    std::vector<std::size_t> inViewTriangles;
    for (std::size_t t = 0; t < proxy.triangleCount(); ++t) {
        std::vector<glm::vec3> corners;
        for (int k = 0; k < 3; ++k) corners.push_back(proxy.positions[proxy.indices[3 * t + k]]);
        if (!outsideView(vp, corners)) inViewTriangles.push_back(t);
    }

    const PlanInputs in{scene, geometry, layerHeight, btf, proxy, fx, byDefault, vp, inViewTriangles};
    in.planSilhouettes(p);
    in.planExternalOcclusion(p);
    in.planTilesAndColour(p);
    in.planShadowMap(p);
    in.planGrassShadows(p);
    in.planSelfShadows(p);
    in.planSunAndCamera(p);
    return p;
}

}  // namespace turf
