#include "scene/frame.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <glm/trigonometric.hpp>

#include "base/error.h"
#include "scene/pixel_samples.h"

namespace turf {

Frame prepareFrame(const Scene& s, const BtfAsset& a) {
    Frame f;
    f.scene = s;
    // Packed after planning: the pyramid is built only when the plan uses it.
    f.views = a.views;
    f.lights = a.lights;
    const float h = bakeRecordOf(a).layerHeight;  // tile units, validated by loadAsset
    f.layerHeight = s.grass.layerHeight >= 0 ? s.grass.layerHeight : h * s.grass.tileSize;
    f.geometry = buildGeometry(s, f.layerHeight);
    BtfTraits traits;
    traits.chroma = false;
    for (std::size_t t = 0; t < a.mean.size(); t += 3)
        traits.chroma = traits.chroma || a.mean[t + 1] != 0 || a.mean[t + 2] != 0;
    for (std::size_t t = 0; t < a.sky.size(); t += 3)
        traits.chroma = traits.chroma || a.sky[t + 1] != 0 || a.sky[t + 2] != 0;
    for (int c = 1; c < 3; ++c) {
        for (float v : a.channels[c].eigen) traits.chroma = traits.chroma || v != 0;
        for (float v : a.channels[c].weights) traits.chroma = traits.chroma || v != 0;
    }
    float maxDepth = 0;
    for (float d : a.depth) {
        traits.emptyDepth += d < 0;
        maxDepth = std::max(maxDepth, d);
    }
    traits.maxOffset = maxDepth * s.grass.tileSize;
    traits.bakedShadows = bakeRecordOf(a).shadows;
    f.effects = planEffects(s, f.geometry, f.layerHeight, traits);
    // Without silhouettes nothing cuts the apron's fragments to the field:
    // the proxy ends at the rectangle, the paper's.
    if (!f.effects.silhouettes) f.geometry.proxy.indices.resize(3 * f.geometry.fieldTriangles);
    f.btf = packBtf(a, f.effects.pyramid);

    auto coef = [&](int wanted, int stored, const char* field) {
        if (wanted < 0) return stored;
        if (wanted > stored)
            throw InputError(s.file.string(), std::string("grass.") + field,
                             "asks for " + std::to_string(wanted) + " coefficients; the asset has " +
                                 std::to_string(stored));
        return wanted;
    };
    GrassUniforms& g = f.grass;
    g.viewProj = s.camera.viewProjection();
    g.eye = s.camera.position;
    g.sunDirection = s.sunDirection;
    g.sunRadiance = s.sunRadiance;
    g.tileSize = s.grass.tileSize;
    g.layerHeight = f.layerHeight;
    g.depthShareScale = f.btf.depthShareScale;
    g.btfWidth = a.width;
    g.btfHeight = a.height;
    g.numViews = a.views.size();
    g.coefY = coef(s.grass.lumaCoefficients, a.channels[0].count, "luma_coefficients");
    g.coefCb = coef(s.grass.chromaCoefficients, a.channels[1].count, "chroma_coefficients");
    g.coefCr = coef(s.grass.chromaCoefficients, a.channels[2].count, "chroma_coefficients");
    g.silhouettes = f.effects.silhouettes;
    g.depthOffset = f.effects.externalOcclusion;
    g.seamBlending = f.effects.seamBlending;
    g.chroma = f.effects.chroma;
    g.nearestDirection = s.grass.nearestDirection ? 1 : 0;
    g.parallax = s.grass.parallax ? 1 : 0;
    // auto: as the asset was baked (its texels saw turned neighbours or the tile's own copies).
    g.tiling =
        s.grass.tiling == "turned" || (s.grass.tiling == "auto" && bakeRecordOf(a).turnedContext) ? 1 : 0;
    g.selfShadows = f.effects.selfShadows ? 1 : 0;
    g.lowestLightZ = 1.0f;
    for (const glm::vec3& l : a.lights.directions) g.lowestLightZ = std::min(g.lowestLightZ, l.z);
    // Radians per pixel at the image centre: the footprint the LoD rule
    // reads. Supersampled, a sample stands for 1/n of the pixel's side.
    g.pixelAngle = pixelAngle(s.camera.fovYDeg, s.camera.height, s.camera.samples);
    if (f.effects.lod) g.lodPixelAngle = g.pixelAngle;
    g.pyramidLevels = f.btf.levels > 1 ? f.btf.levels : 0;
    glm::vec2 lo, hi;
    g.layerBounded = terrainRectangle(s.terrain, lo, hi) ? 1 : 0;
    g.layerMin = g.layerBounded ? glm::vec3(lo, 0.0f) : glm::vec3(0.0f);
    g.layerMax = g.layerBounded ? glm::vec3(hi, 0.0f) : glm::vec3(0.0f);
    g.coveragePass = 0;  // the renderers set 1 and 2 for fractional coverage's passes
    const std::array<int, 8> perLevel = levelCoefficients(f.btf, g.coefY);
    g.levelCoefY0 = glm::ivec4(perLevel[0], perLevel[1], perLevel[2], perLevel[3]);
    g.levelCoefY1 = glm::ivec4(perLevel[4], perLevel[5], perLevel[6], perLevel[7]);

    // The sky the BTF was baked under, scaled by this scene's sun, lights the
    // occluders too, so they match the grass.
    const std::array<float, 3> sky = bakeRecordOf(a).skyRadiance;  // (0, 0, 0) when the bake had no sky
    glm::vec3 bakeSky(sky[0], sky[1], sky[2]);
    glm::vec3 ambient = bakeSky * s.sunRadiance;
    f.background = s.skyGiven ? s.skyRadiance : (glm::length(ambient) > 0 ? ambient : s.skyRadiance);
    LambertUniforms base{};
    base.viewProj = g.viewProj;
    base.sunDirection = s.sunDirection;
    base.sunRadiance = s.sunRadiance;
    base.skyRadiance = ambient;
    base.layerHeight = f.layerHeight;
    base.tileSize = s.grass.tileSize;
    base.btfWidth = a.width;
    base.btfHeight = a.height;
    base.tiling = g.tiling;
    for (const Occluder& o : s.occluders) {
        LambertUniforms u = base;
        u.albedo = o.color;
        f.occluders.push_back(u);
    }
    refreshShadow(f);
    refreshPartialPass(f);
    return f;
}

std::array<int, 8> levelCoefficients(const BtfTextures& t, int coefY) {
    std::array<int, 8> n;
    n.fill(coefY);
    const int stored = t.counts[0];
    if (t.lumaLevelEnergy.empty() || coefY > stored) return n;
    // What coefY leaves out at full resolution: the energy of coefficients
    // coefY .. stored-1 at level 0.
    double dropped0 = 0;
    for (int c = coefY; c < stored; ++c) dropped0 += t.lumaLevelEnergy[std::size_t(c)];
    for (int k = 1; k < std::min(t.levels, 8); ++k) {
        const double* e = &t.lumaLevelEnergy[std::size_t(k) * std::size_t(stored)];
        // Leave out the last coefficients kept while their energy at level k,
        // with what level k already leaves out, stays within dropped0.
        double dropped = 0;
        for (int c = coefY; c < stored; ++c) dropped += e[c];
        int count = coefY;
        while (count > std::min(4, coefY) && dropped + e[count - 1] <= dropped0) dropped += e[--count];
        n[std::size_t(k)] = count;
    }
    return n;
}

void refreshShadow(Frame& f) {
    // The soil casts where it can shadow itself under this sun (planEffects).
    f.effects.terrainCastsShadows = terrainMayShadowItself(f.geometry.soil, f.scene.sunDirection);
    if (f.effects.shadows)
        f.shadow = fitSunShadow(f.geometry, f.scene.sunDirection, f.scene.shadowMapSize,
                                f.effects.terrainCastsShadows);
    else
        f.shadow = SunShadow{};
    // On with nothing to cast: every lookup would find no caster (1), so none is made.
    const int on = f.effects.shadows && f.shadow.casterCount > 0 ? 1 : 0;
    f.grass.shadows = on;
    f.grass.sunViewProj = f.shadow.viewProj;
    f.grass.shadowMapSize = f.shadow.size;
    f.grass.shadowTexelMeters = f.shadow.texelMeters;
    for (auto& o : f.occluders) {
        o.shadows = on;
        o.sunViewProj = f.shadow.viewProj;
        o.shadowMapSize = f.shadow.size;
        o.shadowTexelMeters = f.shadow.texelMeters;
        o.grassShadows = f.effects.grassShadows ? 1 : 0;
    }
}

void refreshPartialPass(Frame& f) {
    f.partialPass.reset();
    if (!f.effects.fractionalCoverage) return;
    const Mesh& proxy = f.geometry.proxy;
    const GrassUniforms& g = f.grass;
    // The field the shader's layerEnd and layerWalls read.
    const glm::vec2 field[2] = {glm::vec2(g.layerMin), glm::vec2(g.layerMax)};
    PartialPass pass;
    pass.eye = g.eye;
    pass.pixelAngle = g.pixelAngle;
    for (std::size_t t = 0; t < proxy.indices.size() / 3; ++t)
        if (triangleMayHoldPartial(proxy, t, g.eye, g.layerBounded ? field : nullptr, f.layerHeight,
                                   g.pixelAngle)) {
            pass.triangles.push_back(std::uint32_t(t));
            pass.indices.insert(pass.indices.end(), &proxy.indices[3 * t], &proxy.indices[3 * t] + 3);
        }
    f.partialPass = std::move(pass);
}

void refreshCameraAndSun(Frame& f) {
    const Scene& s = f.scene;
    const glm::mat4 vp = s.camera.viewProjection();
    f.grass.viewProj = vp;
    f.grass.eye = s.camera.position;
    f.grass.sunDirection = s.sunDirection;
    for (auto& o : f.occluders) {
        o.viewProj = vp;
        o.sunDirection = s.sunDirection;
    }
    refreshShadow(f);
    refreshPartialPass(f);
}

}  // namespace turf
