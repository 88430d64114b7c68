#include "lab/pixel_verdict.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "base/ulp.h"
#include "raster/interval_grass.h"

namespace turf {
namespace {

// The capture layout's floats by name (packGrassInputs, grass_inputs.glsl);
// float 14 is spare.
constexpr std::array<const char*, 16> kInputNames = {
    "uv.x",         "uv.y",         "viewLocal.x",  "viewLocal.y", "viewLocal.z",
    "lightLocal.x", "lightLocal.y", "lightLocal.z", "worldPos.x",  "worldPos.y",
    "worldPos.z",   "curvature.x",  "curvature.y",  "curvature.z", "",
    "fragCoord.z"};

double ulpOf(float v) {
    const float a = std::abs(v);
    return double(std::nextafter(a, INFINITY)) - double(a);
}

struct Judge {
    const Frame& frame;
    const raster::Framebuffer& oracleFb;  // the oracle's pass: its colour, depth and capture
    const raster::CoverageIds& coverage;  // ... and which draw won each pixel
    const gpu::GlImage& gl;
    const gpu::GlCapture& capture;
    raster::ShadowMap glShadow;
    const GrassUniforms& u;
    int W, H, grassDraw;
    double delta;              // how far GL may move the sample point, per axis, in pixels
    bool partialPass = false;  // fractional coverage's pass 2: its fragments lie over pass 1's frame

    bool oracleGrass(int x, int y) const {
        return x >= 0 && y >= 0 && x < W && y < H && coverage.draw[std::size_t(y) * W + x] == grassDraw;
    }
    float oracleInput(int x, int y, int k) const {
        return oracleFb.capture[(std::size_t(y) * W + x) * shader::kCaptureFloats + std::size_t(k)];
    }

    // The interpolation allowance of input k at (x, y): the sample point
    // anywhere within `delta` of the centre on each axis (dEQP's rasterization
    // verifier: a square of side 2 / 2^subpixelBits), times the input's
    // change per pixel there (the oracle's neighbours in its draw), plus GL's
    // "1 part in 10^5" of the input's size around the pixel.
    double allowance(int x, int y, int k) const {
        const double a = oracleInput(x, y, k);
        double slope[2] = {0, 0}, size = std::abs(a);
        for (int axis = 0; axis < 2; ++axis)
            for (int s : {-1, 1}) {
                const int xx = x + (axis == 0 ? s : 0), yy = y + (axis == 1 ? s : 0);
                if (!oracleGrass(xx, yy)) continue;
                const double b = oracleInput(xx, yy, k);
                slope[axis] = std::max(slope[axis], std::abs(b - a));
                size = std::max(size, std::abs(b));
            }
        return delta * (slope[0] + slope[1]) + 1e-5 * size;
    }

    // The grass proxy's triangle edges in window coordinates (pixels, from
    // the bottom left), built on the first coverage question; triangles
    // with a vertex behind the eye are left out (clipped: no verdict).
    mutable std::vector<std::array<glm::dvec2, 2>> edges{};
    mutable bool edgesBuilt = false, anyClipped = false;
    void buildEdges() const {
        edgesBuilt = true;
        const Mesh& m = frame.geometry.proxy;
        auto window = [&](std::uint32_t k, bool& behind) {
            const glm::dvec4 c = glm::dmat4(u.viewProj) * glm::dvec4(glm::dvec3(m.positions[k]), 1.0);
            // Clipped: behind the eye, or past the near or far plane.
            behind = behind || !(c.w > 0) || !(c.z >= -c.w) || !(c.z <= c.w);
            return glm::dvec2((c.x / c.w * 0.5 + 0.5) * W, (c.y / c.w * 0.5 + 0.5) * H);
        };
        // The proxy's outline only: an edge two triangles share is no
        // boundary of the grass, and a gap along it is a fault.
        std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
        for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3)
            for (int e = 0; e < 3; ++e) {
                const std::uint32_t i = m.indices[t + std::size_t(e)],
                                    k = m.indices[t + std::size_t(e + 1) % 3];
                ++uses[{std::min(i, k), std::max(i, k)}];
            }
        for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            bool behind = false;
            for (int e = 0; e < 3; ++e) window(m.indices[t + std::size_t(e)], behind);
            if (behind) {
                anyClipped = true;
                continue;
            }
            for (int e = 0; e < 3; ++e) {
                const std::uint32_t i = m.indices[t + std::size_t(e)],
                                    k = m.indices[t + std::size_t(e + 1) % 3];
                if (uses[{std::min(i, k), std::max(i, k)}] != 1) continue;
                bool unused = false;
                edges.push_back({window(i, unused), window(k, unused)});
            }
        }
    }
    // Whether a grass edge passes within the sample square around the
    // pixel centre (half-side delta; tested as its circumscribed circle):
    // there GL's rules let the sample fall on either side of the edge.
    bool nearGrassEdge(int x, int y) const {
        if (!edgesBuilt) buildEdges();
        const glm::dvec2 p(x + 0.5, y + 0.5);
        const double reach = delta * std::sqrt(2.0);
        for (const auto& e : edges) {
            const glm::dvec2 d = e[1] - e[0];
            const double len2 = glm::dot(d, d);
            const double t = len2 > 0 ? std::clamp(glm::dot(p - e[0], d) / len2, 0.0, 1.0) : 0.0;
            if (glm::length(p - (e[0] + t * d)) <= reach) return true;
        }
        return false;
    }

    void outside(PixelVerdicts& v, int x, int y, const std::string& what, double by) const {
        ++v.outside;
        if (v.firstX >= 0) return;
        v.firstX = x, v.firstY = y, v.firstWhat = what, v.firstBy = by;
    }

    PixelVerdict judgeGrass(PixelVerdicts& v, int x, int y) const {
        const std::size_t i = std::size_t(y) * W + x;
        const shader::GrassInputs in = raster::capturedInputs(glFrame(), i);
        const shader::GrassFragment f = raster::shadeGrass(frame, glShadow, u, in);
        bool same = !bitsDiffer(f.depth, gl.depth[i]);
        for (int c = 0; c < 4; ++c)
            same = same && !bitsDiffer(f.color[c], gl.color[i][c]);  // and the coverage
        if (same) {
            // The stage gives GL's bits on GL's inputs: the difference is in
            // the inputs. Each within its allowance, or the worst past it.
            double worst = 0;
            int worstK = -1;
            bool anyInputDiffers = false;
            for (int k = 0; k < shader::kCaptureFloats; ++k) {
                if (k == 14) continue;
                const float g = capture.inputs[i * shader::kCaptureFloats + std::size_t(k)];
                const float o = oracleInput(x, y, k);
                if (!bitsDiffer(g, o)) continue;
                anyInputDiffers = true;
                double past = (std::abs(double(g) - double(o)) - allowance(x, y, k)) / ulpOf(o);
                if (std::isnan(past)) past = INFINITY;  // a non-finite input or allowance: outside
                if (!(past <= 0) && (worstK < 0 || past > worst)) worst = past, worstK = k;
            }
            // Same inputs, same stage, other output: the shadow map or the
            // uniforms differ, which nothing here judges.
            if (!anyInputDiffers) return ++v.unexplained, PixelVerdict::NoVerdict;
            if (worstK < 0) return ++v.interpolation, PixelVerdict::Interpolation;
            // Another grass fragment won the pixel at an edge of the proxy:
            // its inputs are another triangle's, which the coverage rule allows.
            if (nearGrassEdge(x, y)) return ++v.coverageEdge, PixelVerdict::Coverage;
            outside(v, x, y, std::string("input ") + kInputNames[std::size_t(worstK)], worst);
            return PixelVerdict::Outside;
        }
        // The stage differs on GL's own inputs: GLSL's precision decides.
        const raster::GrassStepBounds b = raster::shadeGrassStepBounds(frame, glShadow, u, in);
        if (!b.certain) return ++v.stageUnknown, PixelVerdict::NoVerdict;
        const auto& values = raster::grassStepValues();
        // GL kept the fragment: keep = 1 must be allowed too.
        const float glValue[6] = {gl.color[i][0], gl.color[i][1], gl.color[i][2],
                                  gl.color[i][3], gl.depth[i],    1.0f};
        const char* names[6] = {"red", "green", "blue", "alpha", "depth", "keep"};
        for (int c = 0; c < 6; ++c)
            for (int k = 0; k < shader::kGrassStepValues; ++k)
                if (std::string_view(values[std::size_t(k)].name) == names[c] && !b.allows(k, glValue[c])) {
                    outside(v, x, y, std::string("stage value ") + names[c],
                            double(ulpDistance(glValue[c], glValue[c] < b.lo[std::size_t(k)]
                                                               ? b.lo[std::size_t(k)]
                                                               : b.hi[std::size_t(k)])));
                    return PixelVerdict::Outside;
                }
        return ++v.stage, PixelVerdict::Stage;
    }

    // GL's capture as a framebuffer, for raster::capturedInputs.
    const raster::Framebuffer& glFrame() const {
        if (!glFb) {
            glFb = std::make_shared<raster::Framebuffer>(0, 0, glm::vec4(0));
            glFb->width = W, glFb->height = H;
            glFb->captureStride = shader::kCaptureFloats;
            glFb->capture = capture.inputs;
        }
        return *glFb;
    }
    mutable std::shared_ptr<raster::Framebuffer> glFb{};

    // Whether the oracle's pass and GL's differ at pixel i (colour, the
    // coverage in alpha, or depth), as parity counts them.
    bool differs(std::size_t i) const {
        bool d = bitsDiffer(oracleFb.depth[i], gl.depth[i]);
        for (int c = 0; c < 4; ++c) d = d || bitsDiffer(oracleFb.color[i][c], gl.color[i][c]);
        return d;
    }

    // The verdict of a differing pixel, counted in v.
    PixelVerdict judgePixel(PixelVerdicts& v, int x, int y) const {
        const std::size_t i = std::size_t(y) * W + x;
        const bool og = oracleGrass(x, y), gg = capture.grass[i] != 0;
        if (og != gg && partialPass) {
            // A partial fragment on one side only: at a triangle's edge the
            // coverage rule allows it; elsewhere the silhouette's test of
            // pass 2 (coverage above 0 and below the open coverage) decided
            // otherwise, or its depth test against pass 1's, which no rule
            // here judges (counted with the discard's, as a silhouette).
            if (nearGrassEdge(x, y)) return ++v.coverageEdge, PixelVerdict::Coverage;
            return ++v.silhouette, PixelVerdict::NoVerdict;
        }
        if (og != gg) {
            // Grass on one side only. Against an occluder it is the depth
            // test that differs (no verdict); against the background
            // the coverage rule decides.
            const bool occluderThere = og ? gl.depth[i] < 1.0f : oracleFb.depth[i] < 1.0f;
            if (occluderThere) return ++v.depthOrder, PixelVerdict::NoVerdict;
            if (nearGrassEdge(x, y)) return ++v.coverageEdge, PixelVerdict::Coverage;
            // Inside the proxy a silhouette discards: the depth maps'
            // coverage crossed 0.5 on one side only (no rule here).
            if (u.silhouettes != 0) return ++v.silhouette, PixelVerdict::NoVerdict;
            // A triangle behind the eye: its edges are not known here.
            if (anyClipped) return ++v.coverage, PixelVerdict::NoVerdict;
            ++v.outsideCoverage;
            outside(v, x, y,
                    og ? "coverage: the oracle's grass, GL's background, no edge near"
                       : "coverage: GL's grass, the oracle's background, no edge near",
                    0);
            return PixelVerdict::Outside;
        }
        if (!og) return ++v.notGrass, PixelVerdict::NoVerdict;
        return judgeGrass(v, x, y);
    }
};

// From least to most telling: the freedoms within GL's rules, no verdict,
// outside them; a pixel whose two passes differ takes the later.
constexpr std::array kBySeverity = {PixelVerdict::Same,  PixelVerdict::Interpolation, PixelVerdict::Coverage,
                                    PixelVerdict::Stage, PixelVerdict::NoVerdict,     PixelVerdict::Outside};

int severity(PixelVerdict p) {
    return int(std::find(kBySeverity.begin(), kBySeverity.end(), p) - kBySeverity.begin());
}

// One pixel's counts (judgePixel's, into a PixelVerdicts of its own) added
// to the frame's; an outside pixel's `what` names its pass.
void addCounts(PixelVerdicts& to, const PixelVerdicts& from, const char* pass) {
    to.interpolation += from.interpolation;
    to.stage += from.stage;
    to.coverageEdge += from.coverageEdge;
    to.outside += from.outside;
    to.outsideCoverage += from.outsideCoverage;
    to.coverage += from.coverage;
    to.depthOrder += from.depthOrder;
    to.silhouette += from.silhouette;
    to.unexplained += from.unexplained;
    to.notGrass += from.notGrass;
    to.stageUnknown += from.stageUnknown;
    if (to.firstX < 0 && from.firstX >= 0) {
        to.firstX = from.firstX, to.firstY = from.firstY, to.firstBy = from.firstBy;
        to.firstWhat = std::string(pass) + ": " + from.firstWhat;
    }
}

raster::ShadowMap shadowMapOf(const std::vector<float>& glShadow) {
    raster::ShadowMap sm;
    if (!glShadow.empty()) {
        sm.size = int(std::lround(std::sqrt(double(glShadow.size()))));
        sm.depth = glShadow;
    }
    return sm;
}

}  // namespace

PixelVerdicts judgePixels(const Frame& frame, const raster::RenderOutput& oracle, const gpu::GlImage& gl,
                          const gpu::GlCapture& capture, const std::vector<float>& glShadow,
                          const GrassUniforms& u) {
    const auto t0 = std::chrono::steady_clock::now();
    const int W = frame.scene.camera.width, H = frame.scene.camera.height;
    Judge j{frame,
            oracle.fb,
            oracle.coverage,
            gl,
            capture,
            shadowMapOf(glShadow),
            u,
            W,
            H,
            raster::grassDrawIndex(frame),
            std::ldexp(1.0, -capture.subpixelBits)};
    PixelVerdicts v;
    v.subpixelBits = capture.subpixelBits;
    v.pixel.assign(std::size_t(W) * H, PixelVerdict::Same);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y) * W + x;
            if (!j.differs(i)) continue;
            ++v.differing;
            v.pixel[i] = j.judgePixel(v, x, y);
        }
    v.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return v;
}

PixelVerdicts judgeFractionalPixels(const Frame& frame, const raster::RenderOutput& oracle,
                                    const gpu::GlImage& gl, const gpu::GlCapture& first,
                                    const gpu::GlCapture& partial, const std::vector<float>& glShadow) {
    const auto t0 = std::chrono::steady_clock::now();
    const int W = frame.scene.camera.width, H = frame.scene.camera.height;
    const std::size_t N = std::size_t(W) * H;
    // Every pass and capture of the frame's size (a caller's mistake, not input).
    if (oracle.grassPasses.size() != 2)
        throw std::invalid_argument("the oracle's render kept no grass passes (RenderOptions::keepPasses)");
    for (const raster::GrassPassOutput& o : oracle.grassPasses)
        if (o.fb.color.size() != N || o.fb.depth.size() != N || o.coverage.draw.size() != N ||
            o.fb.capture.size() != N * shader::kCaptureFloats)
            throw std::invalid_argument("the oracle's grass passes lack their capture or coverage");
    for (const gpu::GlCapture* c : {&first, &partial})
        if (c->color.size() != N || c->depth.size() != N || c->grass.size() != N ||
            c->inputs.size() != N * shader::kCaptureFloats)
            throw std::invalid_argument("a GL capture is not of the frame's size");
    if (gl.color.size() != N || gl.depth.size() != N || oracle.fb.color.size() != N ||
        oracle.fb.depth.size() != N)
        throw std::invalid_argument("a frame is not of the camera's size");
    const std::array<const gpu::GlCapture*, 2> passes = {&first, &partial};
    const raster::ShadowMap sm = shadowMapOf(glShadow);
    // Each pass's GL image is its capture's colour and depth.
    std::array<gpu::GlImage, 2> glPass;
    for (int k = 0; k < 2; ++k) {
        glPass[std::size_t(k)].width = W, glPass[std::size_t(k)].height = H;
        glPass[std::size_t(k)].color = passes[std::size_t(k)]->color;
        glPass[std::size_t(k)].depth = passes[std::size_t(k)]->depth;
    }
    auto judge = [&](int k) {
        const raster::GrassPassOutput& o = oracle.grassPasses[std::size_t(k)];
        return Judge{frame,
                     o.fb,
                     o.coverage,
                     glPass[std::size_t(k)],
                     *passes[std::size_t(k)],
                     sm,
                     o.uniforms,
                     W,
                     H,
                     raster::grassDrawIndex(frame),
                     std::ldexp(1.0, -passes[std::size_t(k)]->subpixelBits),
                     k == 1};
    };
    const std::array<Judge, 2> j = {judge(0), judge(1)};
    const char* names[2] = {"pass 1", "pass 2"};
    PixelVerdicts v;
    v.subpixelBits = first.subpixelBits;
    v.pixel.assign(N, PixelVerdict::Same);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y) * W + x;
            bool differs = bitsDiffer(oracle.fb.depth[i], gl.depth[i]);
            for (int c = 0; c < 4; ++c)
                differs = differs || bitsDiffer(oracle.fb.color[i][c], gl.color[i][c]);
            if (!differs) continue;
            ++v.differing;
            std::array<PixelVerdicts, 2> own;
            std::array<PixelVerdict, 2> p = {PixelVerdict::Same, PixelVerdict::Same};
            for (int k = 0; k < 2; ++k) {
                const Judge& pass = j[std::size_t(k)];
                // Where neither side's pass 2 drew, its depth is pass 1's:
                // any difference there is pass 1's.
                const bool drew = k == 0 || pass.oracleGrass(x, y) || partial.grass[i] != 0;
                if (drew && pass.differs(i)) p[std::size_t(k)] = pass.judgePixel(own[std::size_t(k)], x, y);
            }
            const int worse = severity(p[1]) > severity(p[0]) ? 1 : 0;
            if (p[std::size_t(worse)] == PixelVerdict::Same) {
                // Both passes the oracle's bits, the frame not: the composite.
                ++v.unexplained;
                v.pixel[i] = PixelVerdict::NoVerdict;
                continue;
            }
            addCounts(v, own[std::size_t(worse)], names[worse]);
            v.pixel[i] = p[std::size_t(worse)];
        }
    v.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return v;
}

}  // namespace turf
