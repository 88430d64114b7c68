#include "raster/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <sstream>

#include <tbb/parallel_for.h>

#include "base/denormals.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "raster/cpu_shaders.h"
#include "raster/wide_grass.h"
#include "scene/pixel_samples.h"

namespace turf::raster {

namespace sh = turf::shader;

namespace {

// Flattened: the whole fragment stage inlined into one function, so the
// texture fetches and the per-group loops compile as one body (measured in
// docs/performance.md); inlining changes no arithmetic.
[[gnu::flatten]] sh::GrassFragment runGrass(const Frame& fr, const ShadowMap& sm, const sh::GrassParams& p,
                                            const sh::GrassInputs& in) {
    return sh::grassFragment(in, p, sh::grassTextures(fr.btf, sm.sampler()));
}

// The rasterizer's varyings of the grass draw and its G-buffer are the
// capture layout (packGrassInputs in shaders/grass_inputs.glsl) less its last float,
// gl_FragCoord.z, which the rasterizer appends.
sh::GrassInputs grassInputsAt(const float* varyings, float fragCoordZ) {
    float c[sh::kCaptureFloats];
    for (int k = 0; k < kGrassVaryings; ++k) c[k] = varyings[k];
    c[kGrassVaryings] = fragCoordZ;
    return sh::unpackGrassInputs(sh::captureFromFloats(c));
}

class GrassProgram final : public FragmentProgram {
public:
    GrassProgram(const Frame& f, const ShadowMap& sm, const GrassUniforms& u, int lanes)
        : frame_(f), map_(sm), p_(u), lanes_(lanes) {}
    bool writesDepth() const override { return p_.depthOffset != 0; }
    bool shade(FragmentContext& f) const override {
        sh::GrassFragment r = runGrass(frame_, map_, p_, grassInputsAt(f.varyings, f.fragCoordZ));
        f.fragColor = r.color;
        f.fragDepth = r.depth;
        return r.keep;
    }
    // The wide fragment stage (raster/wide_grass.h), the same bits: the
    // rasterizer's group in groups of the program's width.
    void shadeGroup(FragmentContext* f, int n, bool* keep) const override {
        if (lanes_ == 1) return FragmentProgram::shadeGroup(f, n, keep);
        sh::GrassInputs in[kFragmentGroup]{};
        sh::GrassFragment out[kFragmentGroup];
        for (int i = 0; i < n; ++i) in[i] = grassInputsAt(f[i].varyings, f[i].fragCoordZ);
        for (int first = 0; first < n; first += lanes_) {
            const int m = std::min(lanes_, n - first);
            const bool wide = shadeGrassGroup(lanes_, frame_, map_, p_, in + first, m, out + first);
            ++groups_;
            if (!wide) ++diverged_;
        }
        for (int i = 0; i < n; ++i) {
            f[i].fragColor = out[i].color;
            f[i].fragDepth = out[i].depth;
            keep[i] = out[i].keep;
        }
    }
    GrassGroupCounts counts() const { return {groups_.load(), diverged_.load()}; }

private:
    const Frame& frame_;
    const ShadowMap& map_;
    sh::GrassParams p_;
    int lanes_;
    mutable std::atomic<std::uint64_t> groups_{0}, diverged_{0};
};

class LambertProgram final : public FragmentProgram {
public:
    LambertProgram(const Frame& fr, const LambertUniforms& u, const ShadowMap& sm)
        : frame_(fr), p_(u), map_(sm) {}
    bool writesDepth() const override { return false; }
    bool shade(FragmentContext& f) const override {
        const float* a = f.varyings;
        sh::LambertVarying v;
        v.position = glm::vec4(0, 0, 0, 1);
        v.normal = glm::vec3(a[0], a[1], a[2]);
        v.worldPos = glm::vec3(a[3], a[4], a[5]);
        v.soilLight = glm::vec3(a[6], a[7], a[8]);
        v.soilUv = glm::vec2(a[9], a[10]);
        v.soilHeight = a[11];
        const BtfTextures& t = frame_.btf;
        f.fragColor = sh::lambertFragment(v, p_, map_.sampler(), t.views.topologySampler(),
                                          t.views.pointSampler(), t.depthSampler());
        return true;
    }

private:
    const Frame& frame_;
    sh::LambertParams p_;
    const ShadowMap& map_;
};

// The shadow map's draws keep the depth alone.
class ShadowCasterProgram final : public FragmentProgram {
public:
    bool writesDepth() const override { return false; }
    bool shade(FragmentContext&) const override { return true; }
};

Draw casterDraw(const Mesh& m, const glm::mat4& sunViewProj, const FragmentProgram* prog) {
    Draw d;
    d.numVaryings = 0;
    d.program = prog;
    d.indices = m.indices;
    d.vertices.resize(m.positions.size());
    tbb::parallel_for(std::size_t(0), m.positions.size(), [&](std::size_t i) {
        d.vertices[i].position = sh::shadowCasterVertex(m.positions[i], sunViewProj);
    });
    return d;
}

Draw lambertDraw(const Mesh& m, const LambertUniforms& u, const FragmentProgram* prog) {
    Draw d;
    d.numVaryings = 12;  // normal, world position, soil light, soil uv, soil height
    d.program = prog;
    d.indices = m.indices;
    d.vertices.resize(m.positions.size());
    const sh::LambertParams& p = u;
    tbb::parallel_for(std::size_t(0), m.positions.size(), [&](std::size_t i) {
        sh::LambertVarying o = sh::lambertVertex(m.positions[i], m.normals[i], m.soilNormals[i],
                                                 m.soilTangents[i], m.uvs[i], m.soilHeights[i], p);
        float* v = d.vertices[i].varyings.data();
        d.vertices[i].position = o.position;
        for (int k = 0; k < 3; ++k) v[k] = o.normal[k];
        for (int k = 0; k < 3; ++k) v[3 + k] = o.worldPos[k];
        for (int k = 0; k < 3; ++k) v[6 + k] = o.soilLight[k];
        v[9] = o.soilUv.x;
        v[10] = o.soilUv.y;
        v[11] = o.soilHeight;
    });
    return d;
}

Draw grassDraw(const Mesh& m, const GrassUniforms& u, const FragmentProgram* prog) {
    Draw d;
    d.numVaryings = kGrassVaryings;
    d.program = prog;
    d.indices = m.indices;
    d.vertices.resize(m.positions.size());
    tbb::parallel_for(std::size_t(0), m.positions.size(), [&](std::size_t i) {
        sh::GrassVarying o =
            sh::grassVertex(m.positions[i], m.normals[i], m.tangents[i], m.uvs[i], m.curvatures[i], u);
        ClipVertex& c = d.vertices[i];
        c.position = o.position;
        float packed[sh::kCaptureFloats];
        sh::captureToFloats(sh::packGrassInputs(sh::grassInputs(o, 0.0f)), packed);
        for (int k = 0; k < kGrassVaryings; ++k) c.varyings[k] = packed[k];
    });
    return d;
}

}  // namespace

ShadowMap renderShadowMap(const Frame& fr, ClipMode clip) {
    ShadowMap sm;
    if (!fr.effects.shadows || fr.shadow.casterCount == 0) return sm;
    DenormalsFlushed denormals;
    auto t0 = std::chrono::steady_clock::now();
    Framebuffer fb = Framebuffer::depthOnly(fr.shadow.size, fr.shadow.size);
    ShadowCasterProgram caster;
    // Occluders, then the soil: the GL back end's order.
    std::vector<Draw> draws;
    for (const Mesh& m : fr.geometry.occluders) draws.push_back(casterDraw(m, fr.shadow.viewProj, &caster));
    if (fr.shadow.terrainCasts) draws.push_back(casterDraw(fr.geometry.soil, fr.shadow.viewProj, &caster));
    rasterize(fb, draws, nullptr, nullptr, clip);
    sm.size = fr.shadow.size;
    sm.depth = std::move(fb.depth);
    sm.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return sm;
}

namespace {

// Fractional coverage's pass 2 (docs/design.md §1.4): the partial grass
// fragments into their own target over pass 1's depth, each pixel it drew
// then composited over pass 1's (coverageOver, the GL back end's order), its
// depth, capture and coverage ids kept there.
GrassGroupCounts partialPass(const Frame& fr, const RenderOptions& opt, const PassUniforms& u,
                             RenderOutput& out) {
    GrassUniforms second = u.grass;
    second.coveragePass = 2;
    GrassProgram grass(fr, out.shadowMap, second, opt.lanes == 0 ? autoGrassLanes() : opt.lanes);
    Framebuffer fb(out.fb.width, out.fb.height, glm::vec4(0.0f));
    fb.depth = out.fb.depth;
    fb.captureStride = out.fb.captureStride;
    fb.capture.assign(out.fb.capture.size(), 0.0f);
    std::vector<Draw> draws{grassDraw(fr.geometry.proxy, second, &grass)};
    // The triangles that may hold a partial fragment (the same bits).
    const PartialPass* only = partialPassFor(fr, second);
    if (only) draws.back().indices = only->indices;
    draws.back().capture = opt.captureGrass;
    RasterStats stats;
    CoverageIds ids;
    rasterize(fb, draws, &stats, opt.coverage ? &ids : nullptr, opt.clip);
    const int grassDraw = int(u.occluders.size());
    if (opt.keepPasses && fr.scene.camera.samples == 1) {
        GrassPassOutput kept{fb, ids, second};
        for (std::int16_t& d : kept.coverage.draw)
            if (d == 0) d = std::int16_t(grassDraw);  // its one draw, the frame's grass draw
        out.grassPasses.push_back(std::move(kept));
    }
    out.grassFragments += stats.shadedPerDraw[0];
    out.stats.fragmentsShaded += stats.fragmentsShaded;
    out.stats.fragmentsEarlyRejected += stats.fragmentsEarlyRejected;
    if (opt.captureGrass) out.behindPartial.assign(fb.color.size(), glm::vec4(0.0f));
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        const glm::vec4 p = fb.color[i], b = out.fb.color[i];
        if (!(p.w > 0.0f)) continue;
        if (opt.captureGrass) out.behindPartial[i] = b;
        const sh::vec4 o = sh::coverageOver(sh::vec4(p.x, p.y, p.z, p.w), sh::vec4(b.x, b.y, b.z, b.w));
        out.fb.color[i] = glm::vec4(o.x, o.y, o.z, o.w);
        out.fb.depth[i] = fb.depth[i];
        if (opt.captureGrass)
            std::copy_n(&fb.capture[i * std::size_t(fb.captureStride)], fb.captureStride,
                        &out.fb.capture[i * std::size_t(fb.captureStride)]);
        if (opt.coverage) {
            // Pass 2's triangles after pass 1's in the ids (their own setup
            // order); the source is the proxy's own triangle number.
            out.coverage.triangle[i] = ids.triangle[i] + (1 << 24);
            out.coverage.source[i] =
                only ? std::int32_t(only->triangles[std::size_t(ids.source[i])]) : ids.source[i];
            out.coverage.clipped[i] = ids.clipped[i];
            out.coverage.draw[i] = std::int16_t(grassDraw);
        }
    }
    return grass.counts();
}

// One pass of the main pipeline with these uniforms (a supersampling
// sample's, or the frame's own) into `out.fb`.
void renderPass(const Frame& fr, const RenderOptions& opt, const PassUniforms& u, RenderOutput& out) {
    const Camera& cam = fr.scene.camera;
    // Alpha 0: the background covers nothing (toImageWithCoverage's A).
    out.fb = Framebuffer(cam.width, cam.height, glm::vec4(fr.background, 0.0f));
    if (opt.captureGrass) {
        out.fb.captureStride = sh::kCaptureFloats;
        out.fb.capture.assign(std::size_t(cam.width) * cam.height * out.fb.captureStride, 0.0f);
    }
    std::vector<LambertProgram> occluders;
    occluders.reserve(u.occluders.size());
    for (const auto& o : u.occluders) occluders.emplace_back(fr, o, out.shadowMap);
    std::string why;
    TURF_CHECK(grassLanesRun(opt.lanes == 0 ? 1 : opt.lanes, &why), why.c_str());
    // Occluders first, then the grass: its depth offset must see them in the
    // depth buffer (paper §3.3, external occlusion). Draw indices:
    // grassDrawIndex in renderer.h.
    // With fractional coverage (docs/design.md §1.4) this is its pass 1:
    // the grass whose rays reach every sample.
    GrassUniforms first = u.grass;
    if (fr.effects.fractionalCoverage) first.coveragePass = 1;
    GrassProgram grass(fr, out.shadowMap, first, opt.lanes == 0 ? autoGrassLanes() : opt.lanes);
    std::vector<Draw> draws;
    for (std::size_t i = 0; i < u.occluders.size(); ++i)
        draws.push_back(lambertDraw(fr.geometry.occluders[i], u.occluders[i], &occluders[i]));
    draws.push_back(grassDraw(fr.geometry.proxy, first, &grass));
    draws.back().capture = opt.captureGrass;
    out.stats = {};
    rasterize(out.fb, draws, &out.stats, opt.coverage ? &out.coverage : nullptr, opt.clip);
    out.grassFragments += out.stats.shadedPerDraw[u.occluders.size()];
    GrassGroupCounts c = grass.counts();
    if (fr.effects.fractionalCoverage && opt.keepPasses && fr.scene.camera.samples == 1)
        out.grassPasses.push_back({out.fb, out.coverage, first});
    if (fr.effects.fractionalCoverage) {
        const GrassGroupCounts c2 = partialPass(fr, opt, u, out);
        c.groups += c2.groups;
        c.diverged += c2.diverged;
    }
    out.grassGroups.groups += c.groups;
    out.grassGroups.diverged += c.diverged;
}

}  // namespace

RenderOutput renderCpu(const Frame& fr, const RenderOptions& opt) {
    DenormalsFlushed denormals;  // the vertex stage too
    auto t0 = std::chrono::steady_clock::now();
    const int samples = fr.scene.camera.samples;
    RenderOutput out{
        renderShadowMap(fr, opt.clip), Framebuffer(0, 0, glm::vec4(0)), {}, {}, {}, 0, 0, {}, {}, {}};
    if (samples == 1) {
        out.captureUniforms = samplePass(fr, 0).grass;
        renderPass(fr, opt, samplePass(fr, 0), out);
    } else {
        // Supersampling (scene/pixel_samples.h): a pass per sample; the
        // capture and the coverage are the first pass's (its uniforms in
        // captureUniforms), a pixel counts as clipped when any pass's
        // winner was; the depth is the nearest of the samples.
        std::vector<glm::vec4> sum;
        std::vector<float> depth;
        std::vector<std::uint8_t> clipped;
        RasterStats total;
        for (int s = 0; s < samples; ++s) {
            throwIfInterrupted();  // between passes: a long supersampled render stops cleanly
            RenderOptions o = opt;
            o.captureGrass = opt.captureGrass && s == 0;
            RenderOutput pass{{}, Framebuffer(0, 0, glm::vec4(0)), {}, {}, {}, 0, 0, {}, {}, {}};
            pass.shadowMap = std::move(out.shadowMap);
            const PassUniforms u = samplePass(fr, s);
            renderPass(fr, o, u, pass);
            out.shadowMap = std::move(pass.shadowMap);
            addSample(sum, pass.fb.color);
            if (s == 0) {
                out.fb = std::move(pass.fb);
                out.captureUniforms = u.grass;
                out.coverage = std::move(pass.coverage);
                depth = out.fb.depth;
                clipped = out.coverage.clipped;
            } else {
                for (std::size_t i = 0; i < depth.size(); ++i)
                    depth[i] = std::min(depth[i], pass.fb.depth[i]);
                for (std::size_t i = 0; i < clipped.size(); ++i) clipped[i] |= pass.coverage.clipped[i];
            }
            total.triangles += pass.stats.triangles;
            total.clippedTriangles += pass.stats.clippedTriangles;
            total.droppedTriangles += pass.stats.droppedTriangles;
            total.fragmentsShaded += pass.stats.fragmentsShaded;
            total.fragmentsEarlyRejected += pass.stats.fragmentsEarlyRejected;
            total.shadedPerDraw.resize(pass.stats.shadedPerDraw.size(), 0);
            for (std::size_t d = 0; d < pass.stats.shadedPerDraw.size(); ++d)
                total.shadedPerDraw[d] += pass.stats.shadedPerDraw[d];
            out.grassFragments += pass.grassFragments;
            out.grassGroups.groups += pass.grassGroups.groups;
            out.grassGroups.diverged += pass.grassGroups.diverged;
        }
        finishResolve(sum, samples);
        out.fb.color = std::move(sum);
        out.fb.depth = std::move(depth);
        out.coverage.clipped = std::move(clipped);
        out.stats = std::move(total);
    }
    out.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

sh::GrassFragment shadeGrass(const Frame& fr, const ShadowMap& sm, const sh::GrassInputs& in) {
    return shadeGrass(fr, sm, fr.grass, in);
}

sh::GrassFragment shadeGrass(const Frame& fr, const ShadowMap& sm, const GrassUniforms& u,
                             const sh::GrassInputs& in) {
    DenormalsFlushed denormals;
    return runGrass(fr, sm, u, in);
}

static_assert(sh::GRASS_STEP_VALUES == sh::kGrassStepValues, "shaders/interface.h: kGrassStepValues");

std::array<float, sh::kGrassStepValues> shadeGrassSteps(const Frame& fr, const ShadowMap& sm,
                                                        const GrassUniforms& p, const sh::GrassInputs& in) {
    DenormalsFlushed denormals;
    const sh::GrassSteps s = sh::grassSteps(in, p, sh::grassTextures(fr.btf, sm.sampler()));
    std::array<float, sh::kGrassStepValues> v{};
    int k = 0;
#define TURF_STEP_VALUE(step, name, value) v[std::size_t(k++)] = value;
    TURF_GRASS_STEP_VALUES(TURF_STEP_VALUE)
#undef TURF_STEP_VALUE
    return v;
}

const std::array<GrassStepValue, sh::kGrassStepValues>& grassStepValues() {
#define TURF_STEP_NAME(step, name, value) GrassStepValue{stepIndex(#step), #step, #name},
    static const std::array<GrassStepValue, sh::kGrassStepValues> names = {
        TURF_GRASS_STEP_VALUES(TURF_STEP_NAME)};
#undef TURF_STEP_NAME
    return names;
}

sh::GrassInputs capturedInputs(const Framebuffer& fb, std::size_t pixel) {
    return sh::unpackGrassInputs(sh::captureFromFloats(&fb.capture[pixel * sh::kCaptureFloats]));
}

}  // namespace turf::raster
