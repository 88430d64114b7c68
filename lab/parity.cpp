#include "lab/parity.h"
#include "lab/pixel_verdict.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <tbb/parallel_for.h>

#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/picture_text.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "gpu/replay_frame.h"
#include "gpu/replay_kit.h"
#include "lab/asset_cache.h"
#include "raster/cpu_shaders.h"
#include "raster/interval_grass.h"
#include "raster/renderer.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

int bucket(std::uint32_t ulp) {
    if (ulp == 0) return 0;
    if (ulp == 1) return 1;
    if (ulp < 4) return 2;
    if (ulp < 16) return 3;
    if (ulp < 256) return 4;
    return 5;
}

// A fragment whose bits differ by 0 ULP (+0 against -0, two NaNs) is in the
// first bucket that differs, not in "identical".
int bucket(const gpu::FragmentDifference& d) {
    return d.bits ? std::max(1, bucket(d.ulp)) : 0;
}

// The pipeline heat-map's colours for a differing pixel, and the replay
// heat-map's for a pixel with no grass fragment to replay.
const glm::vec3 kClipped{1, 0.5f, 0}, kEdge{0, 0.6f, 1}, kOther{1, 0, 1}, kNotReplayed{0.05f};

// Heat-map colour for a bucket: black = identical, then blue .. red .. white.
glm::vec3 heat(int b) {
    static const glm::vec3 c[6] = {{0, 0, 0}, {0, 0.2f, 1}, {0, 0.8f, 0.8f},
                                   {1, 1, 0}, {1, 0.3f, 0}, {1, 1, 1}};
    return c[b];
}

// One colour of a heat-map and what it means.
struct LegendEntry {
    glm::vec3 colour;
    std::string name;
};

// The heat-map, top row first, above a white legend strip: `title`, then a
// swatch and the name of each colour, wrapped to the frame's width, drawn
// with the built-in font (lab/explain.h).
void writeHeatmap(const fs::path& p, int W, int H, const std::vector<glm::vec3>& px, const std::string& title,
                  const std::vector<LegendEntry>& legend) {
    const int s = std::clamp(W / 320, 1, 3);
    const int pad = 4 * s, rowH = (kLineHeight + 4) * s, swatch = 7 * s;
    // Lay the items out first (x, row), to know the strip's height.
    struct Item {
        int x, row;
        const LegendEntry* entry;  // null: the title
    };
    std::vector<Item> items;
    int x = pad, row = 0;
    auto place = [&](int width, const LegendEntry* e) {
        if (x > pad && x + width > W - pad) x = pad, ++row;
        items.push_back({x, row, e});
        x += width + 8 * s;
    };
    place(labelWidth(title, s), nullptr);
    for (const LegendEntry& e : legend) place(swatch + 3 * s + labelWidth(e.name, s), &e);
    const int strip = 2 * pad + (row + 1) * rowH;

    FloatImage img{W, H + strip, {"R", "G", "B"}, {}};
    img.pixels.assign(std::size_t(W) * img.height * 3, 1.0f);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c)
                img.pixels[(std::size_t(y) * W + x) * 3 + c] = px[std::size_t(H - 1 - y) * W + x][c];
    fillRect(img, 0, H, W, s, {0.5f, 0.5f, 0.5f});  // a rule between the frame and its legend
    for (const Item& it : items) {
        const int y = H + pad + it.row * rowH + 2 * s;
        if (!it.entry) {
            drawLabel(img, it.x, y, title, {0, 0, 0}, s);
            continue;
        }
        const glm::vec3 c = it.entry->colour;
        fillRect(img, it.x, y, swatch, swatch, {0.5f, 0.5f, 0.5f});  // a grey rim: black and white show
        fillRect(img, it.x + s, y + s, swatch - 2 * s, swatch - 2 * s, {c.r, c.g, c.b});
        drawLabel(img, it.x + swatch + 3 * s, y, it.entry->name, {0, 0, 0}, s);
    }
    writePngSrgb(p, img);
}

// The grass fragments of a frame as fragment replay's grid: fragment k at
// grid pixel k (row-major from the bottom row, kReplayGridWidth wide), the
// oracle's captured inputs and its outputs, and the frame pixel it came
// from. Only grass fragments are replayed (a kit holds nothing else).
constexpr int kReplayGridWidth = 256;
constexpr std::uint64_t kKitStepSample = 4096;

struct ReplayCapture {
    int width = 1, height = 1;
    std::vector<float> inputs;               // shader::kCaptureFloats per grid pixel
    std::vector<std::uint32_t> pixels;       // per fragment
    std::vector<std::vector<float>> oracle;  // colour; (depth, keep, 0, 1): RGBA per grid pixel
};

ReplayCapture captureReplay(const Frame& frame, const raster::RenderOutput& cpu, const GrassUniforms& u) {
    ReplayCapture c;
    const int drawId = raster::grassDrawIndex(frame);
    for (std::size_t i = 0; i < cpu.coverage.draw.size(); ++i)
        if (cpu.coverage.draw[i] == drawId) c.pixels.push_back(std::uint32_t(i));
    const std::size_t n = c.pixels.size();
    c.width = int(std::clamp<std::size_t>(n, 1, kReplayGridWidth));
    c.height = int(std::max<std::size_t>(1, (n + kReplayGridWidth - 1) / kReplayGridWidth));
    const std::size_t cells = std::size_t(c.width) * c.height;
    c.inputs.assign(cells * shader::kCaptureFloats, 0.0f);
    c.oracle.assign(2, std::vector<float>(cells * 4, 0.0f));
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = c.pixels[k];
        std::copy_n(&cpu.fb.capture[i * shader::kCaptureFloats], shader::kCaptureFloats,
                    &c.inputs[k * shader::kCaptureFloats]);
        const shader::GrassFragment o =
            raster::shadeGrass(frame, cpu.shadowMap, u, raster::capturedInputs(cpu.fb, i));
        for (int j = 0; j < 4; ++j) c.oracle[0][4 * k + std::size_t(j)] = o.color[j];
        c.oracle[1][4 * k] = o.depth;
        c.oracle[1][4 * k + 1] = o.keep ? 1.0f : 0.0f;
        c.oracle[1][4 * k + 3] = 1.0f;
    }
    return c;
}

// Fragments of a capture again, each alone in a 2x2 quad of its own (four
// copies of its inputs and of the oracle's outputs). A fragment shader
// invocation's outputs depend on its own inputs alone: the only values GL
// shares across a quad are derivatives, and turf's stage takes none. So a
// fragment that differs beside its neighbours but not alone was changed by
// them: the implementation's fault, not rounding.
ReplayCapture aloneInQuads(const ReplayCapture& c, const std::vector<std::size_t>& fragments) {
    constexpr std::size_t kPerRow = kReplayGridWidth / 2;
    ReplayCapture a;
    const std::size_t n = fragments.size();
    a.width = int(2 * std::clamp<std::size_t>(n, 1, kPerRow));
    a.height = int(2 * std::max<std::size_t>(1, (n + kPerRow - 1) / kPerRow));
    const std::size_t W = std::size_t(a.width), cells = W * std::size_t(a.height);
    a.inputs.assign(cells * shader::kCaptureFloats, 0.0f);
    a.oracle.assign(2, std::vector<float>(cells * 4, 0.0f));
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = fragments[q], x = 2 * (q % kPerRow), y = 2 * (q / kPerRow);
        a.pixels.push_back(c.pixels[k]);
        for (std::size_t cell : {y * W + x, y * W + x + 1, (y + 1) * W + x, (y + 1) * W + x + 1}) {
            std::copy_n(&c.inputs[k * shader::kCaptureFloats], shader::kCaptureFloats,
                        &a.inputs[cell * shader::kCaptureFloats]);
            for (std::size_t m = 0; m < 2; ++m) std::copy_n(&c.oracle[m][k * 4], 4, &a.oracle[m][cell * 4]);
        }
    }
    return a;
}

// Of the replayed fragments that differ, those that are the oracle's bits
// when each is alone in its quad (aloneInQuads; all four copies must agree):
// how many were checked, and how many were.
struct AloneInQuads {
    std::uint64_t checked = 0, identical = 0;
};
AloneInQuads checkAloneInQuads(const Frame& frame, const raster::RenderOutput& cpu, const GrassUniforms& u,
                               const ReplayCapture& c, const std::vector<std::vector<float>>& gl) {
    AloneInQuads r;
    const std::vector<gpu::FragmentDifference> diff = gpu::fragmentDifferences(c.oracle, gl, c.pixels.size());
    std::vector<std::size_t> differing;
    for (std::size_t k = 0; k < diff.size(); ++k)
        if (diff[k].bits) differing.push_back(k);
    if (differing.empty()) return r;
    const ReplayCapture a = aloneInQuads(c, differing);
    const gpu::ReplayResult rep = gpu::runReplayJob(
        gpu::makeReplayJob(frame, u, a.inputs, a.width, a.height, cpu.shadowMap.depth, cpu.shadowMap.size));
    const std::size_t W = std::size_t(a.width), cells = W * std::size_t(a.height), perRow = W / 2;
    const std::vector<gpu::FragmentDifference> alone = gpu::fragmentDifferences(a.oracle, rep.outputs, cells);
    r.checked = differing.size();
    for (std::size_t q = 0; q < differing.size(); ++q) {
        const std::size_t x = 2 * (q % perRow), y = 2 * (q / perRow);
        bool same = true;
        for (std::size_t cell : {y * W + x, y * W + x + 1, (y + 1) * W + x, (y + 1) * W + x + 1})
            same = same && !alone[cell].bits;
        r.identical += same;
    }
    return r;
}

// The oracle's values of every step on every `stride`-th fragment of a
// capture, and those fragments' inputs on a grid of their own; with the
// precision verdict's allowance of each value (raster/interval_grass.h)
// where asked for.
struct StepsCapture {
    int width = 1, height = 1;
    std::uint64_t fragments = 0;
    std::vector<float> inputs, oracle;
    std::vector<std::uint32_t> pixels;     // the frame pixel of each
    std::vector<std::uint16_t> allowance;  // 2 per value per fragment
};

constexpr std::size_t kAllowancePerFragment = 2 * shader::kGrassStepValues;

StepsCapture captureSteps(const Frame& frame, const raster::RenderOutput& cpu, const GrassUniforms& u,
                          const ReplayCapture& c, std::uint32_t stride) {
    StepsCapture st;
    const std::size_t n = (c.pixels.size() + stride - 1) / stride;
    st.fragments = n;
    st.width = int(std::clamp<std::size_t>(n, 1, kReplayGridWidth));
    st.height = int(std::max<std::size_t>(1, (n + kReplayGridWidth - 1) / kReplayGridWidth));
    const std::size_t cells = std::size_t(st.width) * st.height;
    st.inputs.assign(cells * shader::kCaptureFloats, 0.0f);
    st.oracle.assign(cells * shader::kGrassStepValues, 0.0f);
    st.pixels.resize(n);
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t k) {
        const std::size_t f = k * stride;
        st.pixels[k] = c.pixels[f];
        std::copy_n(&c.inputs[f * shader::kCaptureFloats], shader::kCaptureFloats,
                    &st.inputs[k * shader::kCaptureFloats]);
        const auto v =
            raster::shadeGrassSteps(frame, cpu.shadowMap, u, raster::capturedInputs(cpu.fb, c.pixels[f]));
        std::copy(v.begin(), v.end(), &st.oracle[k * shader::kGrassStepValues]);
    });
    return st;
}

// The allowance of the fragments `which` (indices into st), the others'
// left as no verdict: the verdict costs 1 to 16 runs of the shader over
// intervals, so in process only the fragments that differ get one.
void addAllowance(const Frame& frame, const raster::RenderOutput& cpu, const GrassUniforms& u,
                  StepsCapture& st, const std::vector<std::size_t>& which) {
    st.allowance.resize(st.fragments * kAllowancePerFragment);
    for (std::size_t k = 0; k < st.fragments; ++k)
        raster::encodeNoVerdict(&st.allowance[k * kAllowancePerFragment]);
    tbb::parallel_for(std::size_t(0), which.size(), [&](std::size_t i) {
        const std::size_t k = which[i];
        const raster::GrassStepBounds b = raster::shadeGrassStepBounds(
            frame, cpu.shadowMap, u, raster::capturedInputs(cpu.fb, st.pixels[k]));
        std::uint16_t* out = &st.allowance[k * kAllowancePerFragment];
        if (b.certain)
            raster::encodeAllowance(b, out);
        else
            raster::encodeNoVerdict(out);
    });
}

// The fragments whose steps differ anywhere.
std::vector<std::size_t> differingFragments(const std::vector<float>& oracle, const std::vector<float>& gl,
                                            std::uint64_t n) {
    std::vector<std::size_t> out;
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t j = 0; j < std::size_t(shader::kGrassStepValues); ++j) {
            const std::size_t i = k * shader::kGrassStepValues + j;
            if (bitsDiffer(oracle[i], gl[i])) {
                out.push_back(k);
                break;
            }
        }
    return out;
}

// The per-step report: for each fragment, the first stage whose values
// differ, and whether every difference lies within what GLSL allows.
void addSteps(ParityReport& r, const std::vector<float>& oracle, const std::vector<float>& gl,
              const std::vector<std::uint16_t>& allowance, std::uint64_t n, std::uint32_t stride) {
    const auto& names = raster::grassStepValues();
    r.stepFragments = n;
    r.stepStride = stride;
    r.stepValueMaxUlp.assign(names.size(), 0);
    r.stepValueOutside.assign(names.size(), 0);
    r.stepsSame = 0;
    r.stepFirstDivergence.clear();
    r.stepMaxUlp.clear();
    for (const auto& v : names) {
        r.stepFirstDivergence[v.step] = 0;
        r.stepMaxUlp[v.step] = 0;
    }
    for (std::size_t k = 0; k < n; ++k) {
        const char* first = nullptr;
        bool outside = false, noVerdict = false;
        for (std::size_t j = 0; j < names.size(); ++j) {
            const std::size_t i = k * names.size() + j;
            const std::uint32_t u = ulpDistance(oracle[i], gl[i]);
            std::uint32_t& stepMax = r.stepMaxUlp[names[j].step];
            stepMax = std::max(stepMax, u);
            r.stepValueMaxUlp[j] = std::max(r.stepValueMaxUlp[j], u);
            if (!bitsDiffer(oracle[i], gl[i])) continue;
            if (!first) first = names[j].step;  // the list is in the order computed
            switch (raster::stepVerdict(oracle[i], gl[i], &allowance[k * kAllowancePerFragment + 2 * j])) {
                case raster::StepVerdict::Outside:
                    outside = true;
                    ++r.stepValueOutside[j];
                    break;
                case raster::StepVerdict::NoVerdict:
                    noVerdict = true;
                    break;
                default:
                    break;
            }
        }
        if (!first) {
            ++r.stepsSame;
            continue;
        }
        ++r.stepFirstDivergence[first];
        if (outside)
            ++r.stepOutsideGlsl;
        else if (noVerdict)
            ++r.stepNoVerdict;
        else
            ++r.stepWithinGlsl;
    }
}

// The uniforms the fragment replay runs the captured fragments with: the
// frame's, and with fractional coverage pass 1's (docs/parity.md; pass 2's
// are replayed as well by runParity).
GrassUniforms replayUniforms(const Frame& frame, const raster::RenderOutput& cpu) {
    GrassUniforms u = cpu.captureUniforms;
    if (frame.effects.fractionalCoverage) u.coveragePass = 1;
    return u;
}

raster::RenderOutput renderForParity(const Frame& frame,
                                     raster::ClipMode clip = raster::ClipMode::GuardBand) {
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    opt.clip = clip;
    opt.keepPasses = true;  // fractional coverage: each grass pass for the per-pixel verdict
    return raster::renderCpu(frame, opt);
}

// Fractional coverage's pass 2 replayed on the same fragments (its oracle
// and GL outputs; pass 1's to compare each fragment's bucket): counted in
// replayPass2*, the heat-map keeping each pixel's larger difference.
void addReplayPass2(ParityReport& r, const std::vector<std::vector<float>>& oracle2,
                    const std::vector<std::vector<float>>& gl2,
                    const std::vector<std::vector<float>>& oracle1,
                    const std::vector<std::vector<float>>& gl1, const std::vector<std::uint32_t>& pixels,
                    std::vector<glm::vec3>& heatmap) {
    const auto diff = gpu::fragmentDifferences(oracle2, gl2, pixels.size());
    const auto diff1 = gpu::fragmentDifferences(oracle1, gl1, pixels.size());
    for (std::size_t k = 0; k < diff.size(); ++k) {
        ++r.replayPass2Pixels;
        r.replayPass2Kept += oracle2[1][4 * k + 1] != 0.0f;  // the oracle's keep
        r.replayPass2Differing += diff[k].bits;
        r.replayPass2MaxUlp = std::max(r.replayPass2MaxUlp, diff[k].ulp);
        if (bucket(diff[k]) > bucket(diff1[k])) heatmap[pixels[k]] = heat(bucket(diff[k]));
    }
}

// Replay's statistics and heat-map: each fragment's worst ULP, and its
// largest difference in 8-bit sRGB (what a viewer of the picture sees).
void addReplay(ParityReport& r, const std::vector<std::vector<float>>& oracle,
               const std::vector<std::vector<float>>& gl, const std::vector<std::uint32_t>& pixels,
               std::vector<glm::vec3>& heatmap) {
    const std::vector<gpu::FragmentDifference> diff = gpu::fragmentDifferences(oracle, gl, pixels.size());
    std::vector<int> srgb(diff.size(), 0);
    for (std::size_t k = 0; k < diff.size(); ++k) {
        ++r.replayPixels;
        r.replayDiffering += diff[k].bits;
        r.replayMaxUlp = std::max(r.replayMaxUlp, diff[k].ulp);
        r.replayUlpHistogram[std::size_t(bucket(diff[k]))]++;
        heatmap[pixels[k]] = heat(bucket(diff[k]));
        for (std::size_t c = 0; c < 3; ++c)
            srgb[k] = std::max(srgb[k], std::abs(int(encodeSrgb8(oracle[0][4 * k + c])) -
                                                 int(encodeSrgb8(gl[0][4 * k + c]))));
    }
    if (!srgb.empty()) {
        r.replayMaxSrgb8 = *std::max_element(srgb.begin(), srgb.end());
        const std::size_t q = std::size_t(0.999 * double(srgb.size() - 1));
        std::nth_element(srgb.begin(), srgb.begin() + std::ptrdiff_t(q), srgb.end());
        r.replayP999Srgb8 = srgb[q];
    }
}

glm::vec3 verdictColour(PixelVerdict v) {
    switch (v) {
        case PixelVerdict::Same:
            return glm::vec3(0);
        case PixelVerdict::Interpolation:
            return glm::vec3(0.1f, 0.45f, 0.1f);
        case PixelVerdict::Stage:
            return glm::vec3(0.2f, 0.5f, 0.9f);
        case PixelVerdict::Coverage:
            return glm::vec3(0.6f, 0.3f, 0.8f);
        case PixelVerdict::Outside:
            return glm::vec3(1.0f, 0.1f, 0.1f);
        case PixelVerdict::NoVerdict:
            break;
    }
    return glm::vec3(0.9f, 0.8f, 0.1f);
}

void writeReplayHeatmap(const fs::path& p, int W, int H, const std::vector<glm::vec3>& heatmap) {
    writeHeatmap(p, W, H, heatmap, "ULP, GL against the oracle:",
                 {{kNotReplayed, "not grass"},
                  {heat(0), "0"},
                  {heat(1), "1 (or 0: +0 / -0, NaNs)"},
                  {heat(2), "2-3"},
                  {heat(3), "4-15"},
                  {heat(4), "16-255"},
                  {heat(5), ">=256"}});
}

// 2. The whole pipeline against the oracle's render `cpu`, pixel by pixel,
// and 3. the verdict of every differing pixel from GL's own inputs
// (`capture`; null with several samples per pixel: no verdict); the
// heat-maps and both frames into `dir` when it is not empty. `llvmpipe`: the
// oracle clipped as llvmpipe does, so the render's default is judged too.
void addPipeline(ParityReport& r, const Frame& frame, const raster::RenderOutput& cpu, bool llvmpipe,
                 const gpu::GlImage& img, const std::vector<gpu::GlCapture>& captures,
                 const std::vector<float>& glShadow, const fs::path& dir) {
    // One capture of the frame's grass pass, or fractional coverage's two.
    const gpu::GlCapture* capture = captures.empty() ? nullptr : &captures[0];
    const bool fractional = captures.size() == 2;
    // The verdict of every differing pixel against an oracle's render.
    auto judge = [&](const raster::RenderOutput& oracle) {
        return fractional ? judgeFractionalPixels(frame, oracle, img, captures[0], captures[1], glShadow)
                          : judgePixels(frame, oracle, img, *capture, glShadow, oracle.captureUniforms);
    };
    const int W = frame.scene.camera.width, H = frame.scene.camera.height;
    const std::size_t N = std::size_t(W) * H;
    std::vector<glm::vec3> pipeHeat(N, glm::vec3(0));
    std::vector<double> colorErrors;
    for (std::size_t i = 0; i < N; ++i) {
        ++r.pixels;
        glm::vec4 a = cpu.fb.color[i], b = img.color[i];
        bool cov = cpu.fb.depth[i] < 1.0f, covGl = img.depth[i] < 1.0f;
        double err = 0;
        std::uint32_t ulp = 0;
        bool colorBits = false;
        for (int k = 0; k < 4; ++k) {  // R, G, B and the coverage, alpha (toImageWithCoverage)
            err = std::max(err, double(std::abs(a[k] - b[k])));
            ulp = std::max(ulp, ulpDistance(a[k], b[k]));
            colorBits = colorBits || bitsDiffer(a[k], b[k]);
        }
        double derr = std::abs(double(cpu.fb.depth[i]) - double(img.depth[i]));
        const bool depthBits = bitsDiffer(cpu.fb.depth[i], img.depth[i]);
        bool differs = cov != covGl || colorBits || depthBits;
        r.coveredPixels += cov;
        // With the guard band, pixels of triangles llvmpipe clips cannot
        // match its bits and are excused; with its clipper, none is.
        r.comparedPixels += cov && (llvmpipe || !cpu.coverage.clipped[i]);
        r.coverageDiffering += cov != covGl;
        r.colorDiffering += colorBits;
        r.depthDiffering += depthBits;
        r.maxColorError = std::max(r.maxColorError, err);
        r.maxDepthError = std::max(r.maxDepthError, derr);
        colorErrors.push_back(err);
        if (!differs) continue;
        // Classify: a clipped triangle wrote the oracle's pixel; a neighbour
        // belongs to another triangle (a triangle edge); or neither.
        int x = int(i % W), y = int(i / W);
        std::int32_t tri = cpu.coverage.triangle[i];
        bool edge = false;
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                int xx = x + dx, yy = y + dy;
                if (xx < 0 || yy < 0 || xx >= W || yy >= H) continue;
                edge |= cpu.coverage.triangle[std::size_t(yy) * W + xx] != tri;
            }
        if (cpu.coverage.clipped[i]) {
            ++r.differingClipped;
            pipeHeat[i] = kClipped;
        } else if (edge) {
            ++r.differingEdge;
            pipeHeat[i] = kEdge;
        } else {
            ++r.differingOther;
            pipeHeat[i] = kOther;
        }
    }
    // 3. A verdict for every differing pixel, from GL's own inputs (lab/pixel_verdict.h).
    std::vector<glm::vec3> verdictHeat(N, glm::vec3(0));
    if (capture) {
        const auto verdictStart = std::chrono::steady_clock::now();
        // The capture's colour is the render's: with fractional coverage
        // the composite of its two passes (coverageOver, the oracle's).
        for (std::size_t i = 0; i < N; ++i) {
            glm::vec4 c = capture->color[i];
            if (fractional && captures[1].color[i].w > 0.0f) {
                const glm::vec4 p = captures[1].color[i];
                const shader::vec4 o =
                    shader::coverageOver(shader::vec4(p.x, p.y, p.z, p.w), shader::vec4(c.x, c.y, c.z, c.w));
                c = glm::vec4(o.x, o.y, o.z, o.w);
            }
            for (int k = 0; k < 4; ++k) r.captureUnlikeRender += bitsDiffer(c[k], img.color[i][k]);
        }
        const PixelVerdicts v = judge(cpu);
        r.hasVerdict = true;
        r.verdictDiffering = v.differing;
        r.verdictInterpolation = v.interpolation;
        r.verdictStage = v.stage;
        r.verdictOutside = v.outside;
        r.verdictNoCoverageRule = v.coverage;
        r.verdictCoverage = v.coverageEdge;
        r.verdictOutsideCoverage = v.outsideCoverage;
        r.verdictDepthOrder = v.depthOrder;
        r.verdictSilhouette = v.silhouette;
        r.verdictUnexplained = v.unexplained;
        r.verdictOccluder = v.notGrass;
        r.verdictStageUnknown = v.stageUnknown;
        r.firstOutsideX = v.firstX, r.firstOutsideY = v.firstY;
        r.firstOutsideWhat = v.firstWhat;
        r.firstOutsideBy = v.firstBy;
        r.subpixelBits = v.subpixelBits;
        r.verdictMs = v.milliseconds;
        for (std::size_t i = 0; i < N; ++i) verdictHeat[i] = verdictColour(v.pixel[i]);
        // With llvmpipe's clipper every pixel is compared to the bit; what
        // `turf render` gives by default (the guard band) is judged too, so
        // a user who renders on both back ends learns why the two differ.
        if (llvmpipe) {
            const raster::RenderOutput byDefault = renderForParity(frame, raster::ClipMode::GuardBand);
            const PixelVerdicts d = judge(byDefault);
            r.hasRenderDefault = true;
            r.renderDefaultDiffering = d.differing;
            r.renderDefaultWithin = d.interpolation + d.stage + d.coverageEdge;
            r.renderDefaultOutside = d.outside;
            r.renderDefaultNone =
                d.coverage + d.depthOrder + d.silhouette + d.unexplained + d.notGrass + d.stageUnknown;
            r.renderDefaultSilhouette = d.silhouette;
        }
        // What the verdict adds to `turf parity`: the judging, and on
        // llvmpipe the render's default and its judging (runParity adds
        // the capture pass).
        r.verdictAllMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - verdictStart)
                .count();
    }
    if (!colorErrors.empty()) {
        std::size_t k = std::size_t(0.999 * double(colorErrors.size() - 1));
        std::nth_element(colorErrors.begin(), colorErrors.begin() + std::ptrdiff_t(k), colorErrors.end());
        r.p999ColorError = colorErrors[k];
    }
    if (!dir.empty()) {
        fs::create_directories(dir);
        writeHeatmap(dir / "pipeline_diff.png", W, H, pipeHeat, "pixels, GL against the oracle:",
                     {{glm::vec3(0), "same bits"},
                      {kClipped, "clipped triangle"},
                      {kEdge, "triangle edge"},
                      {kOther, "other"}});
        if (r.hasVerdict)
            writeHeatmap(dir / "pipeline_verdict.png", W, H, verdictHeat, "pixels, by verdict:",
                         {{verdictColour(PixelVerdict::Same), "same bits"},
                          {verdictColour(PixelVerdict::Interpolation), "within: interpolation"},
                          {verdictColour(PixelVerdict::Stage), "within: GLSL precision"},
                          {verdictColour(PixelVerdict::Coverage), "within: coverage at an edge"},
                          {verdictColour(PixelVerdict::Outside), "OUTSIDE"},
                          {verdictColour(PixelVerdict::NoVerdict), "no verdict"}});
        // The two frames themselves, to look at beside the heat-maps.
        writePngSrgb(dir / "oracle.png", raster::toImage(cpu.fb));
        raster::Framebuffer glFrame(W, H, glm::vec4(0));
        glFrame.color = img.color;
        glFrame.depth = img.depth;
        writePngSrgb(dir / "gl.png", raster::toImage(glFrame));
    }
}

}  // namespace

ParityReport runParity(const Frame& frame, const fs::path& dir, ParityClipper clipper) {
    ParityReport r;
    const int W = frame.scene.camera.width, H = frame.scene.camera.height;
    gpu::GlContext ctx(W, H);
    r.renderer = ctx.renderer();
    r.context = ctx.description();
    // The oracle clips as llvmpipe does when it is compared with llvmpipe:
    // then every pixel of the whole pipeline is compared to the bit.
    const bool llvmpipe =
        clipper == ParityClipper::Llvmpipe ||
        (clipper == ParityClipper::Auto && r.renderer.find("llvmpipe") != std::string::npos);
    r.clipper = llvmpipe ? "llvmpipe" : "guard band";
    raster::RenderOutput cpu =
        renderForParity(frame, llvmpipe ? raster::ClipMode::Llvmpipe : raster::ClipMode::GuardBand);
    r.cpuMs = cpu.milliseconds;
    gpu::GlRenderer gl(frame);
    gpu::GlImage img = gl.render();
    r.glMs = img.milliseconds;

    // 1. Fragment replay: the oracle's grass inputs through the GL fragment
    //    stage, the same job a kit holds (gpu/replay_job.h).
    const std::size_t N = std::size_t(W) * H;
    std::vector<glm::vec3> replayHeat(N, kNotReplayed);
    {
        // Fractional coverage (docs/design.md §1.4): the capture holds pass
        // 1's fragments and, where it drew, pass 2's; pass 1's stage runs on
        // all of them here, and pass 2's below.
        const GrassUniforms first = replayUniforms(frame, cpu);
        const ReplayCapture c = captureReplay(frame, cpu, first);
        const gpu::ReplayResult rep = gpu::runReplayJob(gpu::makeReplayJob(
            frame, first, c.inputs, c.width, c.height, cpu.shadowMap.depth, cpu.shadowMap.size));
        addReplay(r, c.oracle, rep.outputs, c.pixels, replayHeat);
        const AloneInQuads alone = checkAloneInQuads(frame, cpu, first, c, rep.outputs);
        r.replayAloneChecked = alone.checked;
        r.replayAloneIdentical = alone.identical;
        // Every step of every fragment.
        StepsCapture st = captureSteps(frame, cpu, first, c, 1);
        const gpu::ReplayResult steps = gpu::runReplayJob(gpu::makeReplayJob(
            frame, first, st.inputs, st.width, st.height, cpu.shadowMap.depth, cpu.shadowMap.size, true));
        addAllowance(frame, cpu, first, st, differingFragments(st.oracle, steps.storage, st.fragments));
        addSteps(r, st.oracle, steps.storage, st.allowance, st.fragments, 1);
        if (frame.effects.fractionalCoverage) {
            GrassUniforms second = cpu.captureUniforms;
            second.coveragePass = 2;
            const ReplayCapture c2 = captureReplay(frame, cpu, second);
            const gpu::ReplayResult rep2 = gpu::runReplayJob(gpu::makeReplayJob(
                frame, second, c2.inputs, c2.width, c2.height, cpu.shadowMap.depth, cpu.shadowMap.size));
            addReplayPass2(r, c2.oracle, rep2.outputs, c.oracle, rep.outputs, c2.pixels, replayHeat);
            const AloneInQuads alone2 = checkAloneInQuads(frame, cpu, second, c2, rep2.outputs);
            r.replayPass2AloneChecked = alone2.checked;
            r.replayPass2AloneIdentical = alone2.identical;
        }
    }

    // 2. and 3. The whole pipeline, and a verdict for every differing pixel.
    const auto captureStart = std::chrono::steady_clock::now();
    // A capture is one grass pass of one sample: no verdict for a
    // supersampled frame; fractional coverage's two passes, a capture each.
    const bool capturable = frame.scene.camera.samples == 1;
    std::vector<gpu::GlCapture> captures;
    if (capturable) captures.push_back(gl.renderCapture());
    if (capturable && frame.effects.fractionalCoverage)
        captures.push_back(gl.renderCapture(gpu::GlRenderer::CapturedPass::Partial));
    const double captureMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - captureStart).count();
    addPipeline(r, frame, cpu, llvmpipe, img, captures, gl.shadowMap(), dir);
    if (r.hasVerdict) r.verdictAllMs += captureMs;
    if (!capturable) r.noVerdictWhy = "supersampled: its passes are resolved, and no pass is captured";
    if (!dir.empty()) {
        fs::create_directories(dir);
        writeReplayHeatmap(dir / "replay_ulp.png", W, H, replayHeat);
        writeFileAtomic(dir / "summary.json", r.toJson().dump(2) + "\n");
        writeFileAtomic(dir / "report.md", r.reportMarkdown());
    }
    return r;
}

std::uint64_t writeParityKit(const Frame& frame, const fs::path& dir, const fs::path& runner,
                             const nlohmann::json& about, const KitScene& scene) {
    const raster::RenderOutput cpu = renderForParity(frame);
    // With fractional coverage the job is pass 1's stage, and pass 2's
    // replay rides along below (kit.pass2Uniforms), as in runParity.
    const GrassUniforms u = replayUniforms(frame, cpu);
    ReplayCapture c = captureReplay(frame, cpu, u);
    gpu::ReplayKit kit;
    kit.job =
        gpu::makeReplayJob(frame, u, c.inputs, c.width, c.height, cpu.shadowMap.depth, cpu.shadowMap.size);
    kit.fragments = c.pixels.size();
    kit.frameWidth = frame.scene.camera.width;
    kit.frameHeight = frame.scene.camera.height;
    // The steps of a sample (every stride-th fragment, at most
    // kKitStepSample): all of them would multiply the kit's size by four.
    const std::uint32_t stride =
        std::uint32_t(std::max<std::uint64_t>(1, (kit.fragments + kKitStepSample - 1) / kKitStepSample));
    StepsCapture st = captureSteps(frame, cpu, u, c, stride);
    // A kit does not know which fragments a GPU will change: all get their
    // allowance.
    std::vector<std::size_t> all(st.fragments);
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    addAllowance(frame, cpu, u, st, all);
    kit.hasSteps = true;
    kit.stepsJob = gpu::makeReplayJob(frame, cpu.captureUniforms, st.inputs, st.width, st.height,
                                      cpu.shadowMap.depth, cpu.shadowMap.size, true);
    kit.stepFragments = st.fragments;
    kit.stepStride = stride;
    kit.stepValues = shader::kGrassStepValues;
    kit.oracleSteps = std::move(st.oracle);
    kit.stepAllowance = std::move(st.allowance);
    if (frame.effects.fractionalCoverage) {
        // Pass 2's stage on the same fragments (runParity's second replay).
        GrassUniforms second = cpu.captureUniforms;
        second.coveragePass = 2;
        ReplayCapture c2 = captureReplay(frame, cpu, second);
        kit.pass2Uniforms = gpu::makeReplayJob(frame, second, c2.inputs, c2.width, c2.height,
                                               cpu.shadowMap.depth, cpu.shadowMap.size)
                                .uniforms;
        kit.oraclePass2 = std::move(c2.oracle);
    }
    kit.pixels = std::move(c.pixels);
    kit.oracle = std::move(c.oracle);
    kit.about = about;
    // The whole frame, for the per-pixel verdict (one sample per pixel,
    // as the capture pass takes).
    if (frame.scene.camera.samples == 1) {
        kit.hasPipeline = true;
        kit.pipeline.scene.camera = frame.scene.camera;
        kit.pipeline.effects.shadows = frame.effects.shadows;
        kit.pipeline.effects.fractionalCoverage = frame.effects.fractionalCoverage;
        kit.pipeline.shadow = frame.shadow;
        kit.pipeline.geometry = frame.geometry;
        kit.pipeline.grass = frame.grass;
        kit.pipeline.occluders = frame.occluders;
        kit.pipeline.background = frame.background;
        kit.sceneJson = scene.json;
        kit.sceneBase = scene.base.string();
    }
    gpu::writeReplayKit(dir, kit, runner);
    return kit.fragments;
}

namespace {

// A kit's whole frame (gpu/replay_kit.h): the scene prepared again, checked
// to give the frame the kit holds, then compared and judged as `turf parity`
// does (the runner's renderer picks the clipper, as --clipper auto).
void addKitPipeline(ParityReport& r, const fs::path& kitDir, const gpu::ReplayKit& kit, const fs::path& out) {
    gpu::GpuPipeline g;
    try {
        g = gpu::readGpuPipeline(kitDir, kit);
    } catch (const gpu::KitError& e) {
        throw InputError(kitDir.string(), "--compare", e.what());
    }
    const fs::path sceneFile = kitDir / "pipeline" / "scene.json";
    const Frame frame = loadFrame(sceneFromJsonText(kit.sceneJson, sceneFile.string(), kit.sceneBase));
    std::string differs = gpu::pipelineDifference(frame, kit.pipeline);
    // The BTF the GPU drew with is the kit's: the one here must be it, byte for byte.
    const std::vector<gpu::ReplayTexture> here = gpu::grassTextures(frame),
                                          there = gpu::pipelineTextures(kit);
    for (std::size_t i = 0; differs.empty() && i < here.size(); ++i)
        if (i >= there.size() || here[i].spec.bytes != there[i].spec.bytes ||
            std::memcmp(here[i].spec.data, there[i].spec.data, here[i].spec.bytes) != 0)
            differs = "the BTF's " + here[i].sampler;
    if (!differs.empty())
        throw InputError(sceneFile.string(), "pipeline",
                         "this turf prepares the scene into another frame than the kit's (" + differs +
                             " differs): a kit of another turf version, or another BTF asset");
    const bool llvmpipe = r.renderer.find("llvmpipe") != std::string::npos;
    r.hasPipeline = true;
    r.clipper = llvmpipe ? "llvmpipe" : "guard band";
    const raster::RenderOutput cpu =
        renderForParity(frame, llvmpipe ? raster::ClipMode::Llvmpipe : raster::ClipMode::GuardBand);
    r.cpuMs = cpu.milliseconds;
    r.glMs = g.render.milliseconds;
    std::vector<gpu::GlCapture> captures = {g.capture};
    if (frame.effects.fractionalCoverage) captures.push_back(g.partial);
    addPipeline(r, frame, cpu, llvmpipe, g.render, captures, g.shadowMap, out);
}

}  // namespace

ParityReport compareParityKit(const fs::path& kitDir, const fs::path& out) {
    gpu::ReplayKit kit;
    nlohmann::json run;
    std::vector<std::vector<float>> gpuOut;
    std::vector<float> gpuSteps;
    std::vector<std::vector<float>> gpuPass2;
    try {
        kit = gpu::readReplayKit(kitDir);
        gpuOut = gpu::readGpuOutputs(kitDir, kit, &run, &gpuSteps, &gpuPass2);
    } catch (const gpu::KitError& e) {
        throw InputError(kitDir.string(), "--compare", e.what());
    }
    ParityReport r;
    r.hasPipeline = false;
    try {
        r.renderer = run.value("renderer", std::string("(unknown)"));
        r.context = run.value("context", std::string("(unknown)"));
        r.glMs = run.value("milliseconds", 0.0);
    } catch (const nlohmann::json::exception& e) {
        throw InputError((kitDir / "gpu" / "run.json").string(), "renderer",
                         std::string("malformed: ") + e.what());
    }
    const int W = kit.frameWidth, H = kit.frameHeight;
    std::vector<glm::vec3> heatmap(std::size_t(W) * H, kNotReplayed);
    addReplay(r, kit.oracle, gpuOut, kit.pixels, heatmap);
    if (kit.hasPass2()) addReplayPass2(r, kit.oraclePass2, gpuPass2, kit.oracle, gpuOut, kit.pixels, heatmap);
    if (kit.hasSteps) {
        if (kit.stepValues != shader::kGrassStepValues)
            throw InputError(kitDir.string(), "--compare",
                             "the kit's steps have " + std::to_string(kit.stepValues) +
                                 " values, this turf's " + std::to_string(shader::kGrassStepValues));
        addSteps(r, kit.oracleSteps, gpuSteps, kit.stepAllowance, kit.stepFragments, kit.stepStride);
    }
    fs::create_directories(out);
    // The whole frame the runner drew, judged pixel by pixel against the
    // oracle's frame, prepared here again from the kit's scene.
    if (kit.hasPipeline)
        addKitPipeline(r, kitDir, kit, out);
    else
        r.noVerdictWhy = "the kit carries no whole frame (supersampled)";
    writeReplayHeatmap(out / "replay_ulp.png", W, H, heatmap);
    nlohmann::json j = r.toJson();
    j["kit"] = kit.about;
    writeFileAtomic(out / "summary.json", j.dump(2) + "\n");
    writeFileAtomic(out / "report.md", r.reportMarkdown());
    return r;
}

nlohmann::json ParityReport::toJson() const {
    nlohmann::json j = {
        {"renderer", renderer},
        {"context", context},
        {"replay",
         {{"pixels", replayPixels},
          {"differing", replayDiffering},
          {"max_ulp", replayMaxUlp},
          {"max_srgb8_error", replayMaxSrgb8},
          {"p999_srgb8_error", replayP999Srgb8},
          {"ulp_histogram",
           {{"0", replayUlpHistogram[0]},
            {"1", replayUlpHistogram[1]},
            {"2-3", replayUlpHistogram[2]},
            {"4-15", replayUlpHistogram[3]},
            {"16-255", replayUlpHistogram[4]},
            {">=256", replayUlpHistogram[5]}}},
          // The differing fragments replayed again, each alone in a 2x2 quad.
          {"alone_in_quad", {{"checked", replayAloneChecked}, {"identical", replayAloneIdentical}}}}},
        {"gl_ms", glMs}};
    if (replayPass2Pixels > 0)  // fractional coverage: pass 2's stage on the same fragments
        j["replay_pass2"] = {
            {"pixels", replayPass2Pixels},
            {"kept", replayPass2Kept},
            {"alone_in_quad",
             {{"checked", replayPass2AloneChecked}, {"identical", replayPass2AloneIdentical}}},
            {"differing", replayPass2Differing},
            {"max_ulp", replayPass2MaxUlp}};
    if (hasPipeline) {  // a kit's comparison ran no oracle and no clipper here
        j["clipper"] = clipper;
        j["cpu_ms"] = cpuMs;
    }
    if (!noVerdictWhy.empty()) j["pipeline_verdict_absent"] = noVerdictWhy;
    if (hasVerdict)
        j["pipeline_verdict"] = {{"differing", verdictDiffering},
                                 {"within_interpolation", verdictInterpolation},
                                 {"within_stage_precision", verdictStage},
                                 {"within_coverage_at_an_edge", verdictCoverage},
                                 {"outside_coverage", verdictOutsideCoverage},
                                 {"outside", verdictOutside},
                                 {"no_verdict",
                                  {{"coverage_of_a_clipped_triangle", verdictNoCoverageRule},
                                   {"depth_order_against_an_occluder", verdictDepthOrder},
                                   {"silhouette_discard", verdictSilhouette},
                                   {"same_inputs_other_output", verdictUnexplained},
                                   {"occluder", verdictOccluder},
                                   {"stage_without_verdict", verdictStageUnknown}}},
                                 {"first_outside",
                                  {{"x", firstOutsideX},
                                   {"y", firstOutsideY},
                                   {"what", firstOutsideWhat},
                                   {"ulp_past_allowance", firstOutsideBy}}},
                                 {"subpixel_bits", subpixelBits},
                                 {"capture_unlike_render", captureUnlikeRender},
                                 {"ms", verdictMs},
                                 {"ms_with_capture", verdictAllMs}};
    if (hasRenderDefault)
        j["render_default_guard_band"] = {{"differing", renderDefaultDiffering},
                                          {"within", renderDefaultWithin},
                                          {"outside", renderDefaultOutside},
                                          {"no_verdict", renderDefaultNone},
                                          {"no_verdict_silhouette", renderDefaultSilhouette}};
    if (stepFragments > 0) {
        nlohmann::json first = {{"none", stepsSame}}, maxUlp;
        for (const char* step : raster::kGrassSteps) {  // the steps with values, in their order
            if (!stepFirstDivergence.count(step)) continue;
            first[step] = stepFirstDivergence.at(step);
            maxUlp[step] = stepMaxUlp.at(step);
        }
        nlohmann::json byValue = nlohmann::json::object();  // the values that differ anywhere
        for (std::size_t k = 0; k < stepValueMaxUlp.size(); ++k)
            if (stepValueMaxUlp[k] != 0) byValue[raster::grassStepValues()[k].name] = stepValueMaxUlp[k];
        nlohmann::json outsideByValue = nlohmann::json::object();
        for (std::size_t k = 0; k < stepValueOutside.size(); ++k)
            if (stepValueOutside[k] != 0)
                outsideByValue[raster::grassStepValues()[k].name] = stepValueOutside[k];
        j["steps"] = {{"fragments", stepFragments},
                      {"stride", stepStride},
                      {"first_divergence", first},
                      {"max_ulp", maxUlp},
                      {"max_ulp_by_value", byValue},
                      {"precision",
                       {{"within_glsl", stepWithinGlsl},
                        {"outside_glsl", stepOutsideGlsl},
                        {"no_verdict", stepNoVerdict},
                        {"outside_by_value", outsideByValue}}}};
    }
    if (hasPipeline)
        j["pipeline"] = {{"pixels", pixels},
                         {"coverage_differing", coverageDiffering},
                         {"color_differing", colorDiffering},
                         {"depth_differing", depthDiffering},
                         {"covered", coveredPixels},
                         {"compared", comparedPixels},
                         {"differing_clipped_triangle", differingClipped},
                         {"differing_triangle_edge", differingEdge},
                         {"differing_other", differingOther},
                         {"max_color_error", maxColorError},
                         {"p999_color_error", p999ColorError},
                         {"max_depth_error", maxDepthError}};
    return j;
}

bool ParityReport::passes() const {
    if (replayDiffering + replayPass2Differing != 0) return false;
    if (!hasPipeline) return true;  // a kit's comparison: replay alone
    // With llvmpipe's clipper the whole pipeline to the bit, and the
    // render's default within GL's rules; elsewhere no pixel outside them
    // (a supersampled frame, which has no verdict: only the triangles
    // llvmpipe clips may differ).
    if (clipper == "llvmpipe")
        return coverageDiffering + colorDiffering + depthDiffering == 0 && renderDefaultOutside == 0;
    // The verdict holds only where the capture pass drew what the render did.
    return hasVerdict ? verdictOutside == 0 && captureUnlikeRender == 0 : differingEdge + differingOther == 0;
}

// report.md: the verdict in words, then the counts behind it, for a reader
// without docs/parity.md open.
std::string ParityReport::reportMarkdown() const {
    auto n = [](std::uint64_t v) { return std::to_string(v); };
    const bool pass = passes();
    std::string md = "# turf parity on " + renderer + "\n\n";
    md += pass ? "**Pass.** Nothing this run compared lies outside what GL allows an implementation.\n\n"
               : "**Fail.** Something lies outside what GL allows; the first case is named below.\n\n";
    md +=
        "- Fragment replay (the oracle's inputs through this GL's fragment stage): " +
        (replayDiffering == 0 ? "all " + n(replayPixels) + " grass fragments give the oracle's bits."
                              : n(replayDiffering) + " of " + n(replayPixels) +
                                    " fragments differ, by up to " + std::to_string(replayMaxUlp) + " ULP.") +
        "\n";
    if (replayAloneIdentical > 0)
        md +=
            "- Of those, " + n(replayAloneIdentical) +
            " give the oracle's bits when each is alone in a 2x2 quad: their neighbours changed them, which "
            "GL does not allow a stage without derivatives. That is this implementation's fault.\n";
    else if (replayAloneChecked > 0)
        md +=
            "- None of them gives the oracle's bits alone in a 2x2 quad either: each difference is the "
            "fragment's own.\n";
    if (replayPass2Pixels > 0)
        md += "- Fractional coverage's pass 2 (its stage on the same fragments; the above ran pass 1's): " +
              (replayPass2Differing == 0
                   ? "all give the oracle's bits."
                   : n(replayPass2Differing) + " of " + n(replayPass2Pixels) + " differ, by up to " +
                         std::to_string(replayPass2MaxUlp) + " ULP.") +
              "\n";
    if (hasVerdict) {
        md += "- The whole pipeline: " + n(verdictDiffering) + " of " + n(pixels) +
              " pixels differ from the oracle. ";
        md += "Within GL's rules: " + n(verdictInterpolation) +
              " by interpolation (the stage gives this GL's bits "
              "on its own inputs, which lie within the sample point's and interpolation's freedom), " +
              n(verdictStage) + " by GLSL's precision of the stage, " + n(verdictCoverage) +
              " by coverage at a grass edge. Outside: " + n(verdictOutside) +
              ". Without a verdict: " + n(verdictNone()) +
              " (coverage where a grass triangle is behind the eye " + n(verdictNoCoverageRule) +
              ", grass against an occluder " + n(verdictDepthOrder) +
              ", a silhouette's test (the discard's half, or fractional coverage's partial share) " +
              n(verdictSilhouette) + ", the same inputs with another output " + n(verdictUnexplained) +
              ", occluder pixels " + n(verdictOccluder) + ", the stage's precision unknown " +
              n(verdictStageUnknown) + ").\n";
        if (verdictOutside > 0)
            md += "- The first pixel outside: (" + std::to_string(firstOutsideX) + ", " +
                  std::to_string(firstOutsideY) + "), " + firstOutsideWhat +
                  (firstOutsideWhat.rfind("coverage", 0) == 0
                       ? std::string()
                       : ", " + std::to_string(std::llround(firstOutsideBy)) + " ULP past its allowance") +
                  ". pipeline_verdict.png shows every pixel's verdict.\n";
    } else if (hasPipeline) {
        md += "- The whole pipeline: " + n(colorDiffering) + " colour and " + n(depthDiffering) +
              " depth pixels of " + n(pixels) + " differ; this frame has no per-pixel verdict (" +
              (noVerdictWhy.empty() ? "none captured" : noVerdictWhy) + ").\n";
    }
    if (hasRenderDefault)
        md += "- What `turf render` gives by default (the guard band) against this GL: " +
              n(renderDefaultDiffering) + " pixels differ, " + n(renderDefaultWithin) +
              " within GL's rules, " + n(renderDefaultOutside) + " outside, " + n(renderDefaultNone) +
              " without a verdict.\n";
    md += "\nThe line `turf parity` printed:\n\n    " + summary() +
          "\n\nFiles: summary.json (every count), replay_ulp.png, pipeline_diff.png, pipeline_verdict.png, "
          "oracle.png, gl.png. How each verdict is reached: docs/parity.md in turf's repository.\n";
    return md;
}

std::string ParityReport::summary() const {
    auto n = [](std::uint64_t v) { return std::to_string(v); };
    // The fragment stage on the oracle's inputs, said as a verdict.
    // With fractional coverage: pass 1's stage, then pass 2's on the same fragments.
    const bool twoPasses = replayPass2Pixels > 0;
    const std::string stage = twoPasses ? "pass 1's stage" : "the fragment stage";
    std::string text = replayDiffering == 0
                           ? stage + " gives the oracle's bits on all " + n(replayPixels) + " grass fragments"
                           : n(replayDiffering) + "/" + n(replayPixels) + " fragments differ (max " +
                                 std::to_string(replayMaxUlp) + " ULP) from the oracle's bits" +
                                 (twoPasses ? " in pass 1's stage" : "");
    if (replayAloneIdentical > 0)
        text += " (" + n(replayAloneIdentical) + " of the " + n(replayAloneChecked) +
                " are the oracle's bits when each is alone in a 2x2 quad: their neighbours changed them, "
                "which GL "
                "does not allow in a stage without derivatives, a fault of this implementation)";
    if (twoPasses)
        text += replayPass2Differing == 0
                    ? "; pass 2's stage gives the oracle's bits on all of them"
                    : "; pass 2's stage on them: " + n(replayPass2Differing) + " differ (max " +
                          std::to_string(replayPass2MaxUlp) + " ULP" +
                          // A kit's runner replays no fragment alone.
                          (replayPass2AloneChecked > 0 ? "; " + n(replayPass2AloneIdentical) +
                                                             " of them the oracle's bits alone in a 2x2 quad"
                                                       : std::string()) +
                          ")";
    // Every step: how many fragments leave the oracle's bits, where first,
    // and whether GLSL allows it.
    if (stepFragments > 0) {
        const std::uint64_t diverging = stepFragments - stepsSame;
        if (diverging == 0) {
            text += "; every step of " + n(stepFragments) + " fragments is the oracle's to the bit";
        } else {
            std::string where;
            for (const char* step : raster::kGrassSteps)
                if (stepFirstDivergence.count(step) && stepFirstDivergence.at(step))
                    where += (where.empty() ? "" : ", ") + n(stepFirstDivergence.at(step)) + " at the " +
                             step + " step";
            text += "; the steps of " + n(diverging) + " of " + n(stepFragments) +
                    " fragments differ (first: " + where + "): ";
            text += stepOutsideGlsl + stepNoVerdict == 0
                        ? "all within GLSL's precision"
                        : n(stepWithinGlsl) + " within GLSL's precision, " + n(stepOutsideGlsl) +
                              " outside it, " + n(stepNoVerdict) + " without a verdict";
        }
    }
    if (!hasPipeline) return "replay on " + renderer + ": " + text;
    char buf[640];
    if (coverageDiffering + colorDiffering + depthDiffering == 0)
        std::snprintf(buf, sizeof buf,
                      "; the whole pipeline (oracle clipping: %s) is identical on all %llu pixels",
                      clipper.c_str(), (unsigned long long)pixels);
    else
        std::snprintf(
            buf, sizeof buf,
            "; the whole pipeline (oracle clipping: %s) differs: coverage on %llu, colour on %llu, depth "
            "on %llu of %llu pixels (%llu on triangles llvmpipe clips, %llu at triangle edges, %llu "
            "elsewhere; max colour error %.3g, 99.9th percentile %.3g); %llu of %llu covered pixels (%.0f "
            "%%) compared to the bit",
            clipper.c_str(), (unsigned long long)coverageDiffering, (unsigned long long)colorDiffering,
            (unsigned long long)depthDiffering, (unsigned long long)pixels,
            (unsigned long long)differingClipped, (unsigned long long)differingEdge,
            (unsigned long long)differingOther, maxColorError, p999ColorError,
            (unsigned long long)comparedPixels, (unsigned long long)coveredPixels,
            coveredPixels ? 100.0 * double(comparedPixels) / double(coveredPixels) : 0.0);
    std::string verdict;
    if (hasVerdict && verdictDiffering > 0) {
        verdict = verdictOutside == 0
                      ? "; of the " + n(verdictDiffering) + " differing pixels, " +
                            n(verdictInterpolation + verdictStage + verdictCoverage) +
                            " are within GL's rules (interpolation: " + n(verdictInterpolation) +
                            ", stage: " + n(verdictStage) + ", coverage at edges: " + n(verdictCoverage) + ")"
                      : "; " + n(verdictOutside) + " of the " + n(verdictDiffering) +
                            " differing pixels are OUTSIDE GL's rules: the first at pixel (" +
                            std::to_string(firstOutsideX) + ", " + std::to_string(firstOutsideY) + "), " +
                            firstOutsideWhat +
                            (firstOutsideWhat.rfind("coverage", 0) == 0
                                 ? std::string()
                                 : ", by " + std::to_string(std::llround(firstOutsideBy)) +
                                       " ULP past its allowance");
        if (captureUnlikeRender > 0)
            verdict += "; the capture pass drew " + n(captureUnlikeRender) +
                       " colour floats unlike the render: the verdict does not hold";
        if (verdictNone() > 0)
            verdict += "; " + n(verdictNone()) +
                       " without a verdict (coverage of clipped triangles: " + n(verdictNoCoverageRule) +
                       ", depth order against occluders: " + n(verdictDepthOrder) +
                       ", silhouette tests: " + n(verdictSilhouette) +
                       ", same inputs, other output: " + n(verdictUnexplained) +
                       ", occluders: " + n(verdictOccluder) + ", stage: " + n(verdictStageUnknown) + ")";
    }
    if (!hasVerdict && !noVerdictWhy.empty() && coverageDiffering + colorDiffering + depthDiffering > 0)
        verdict += "; no per-pixel verdict (" + noVerdictWhy + ")";
    if (hasRenderDefault)
        verdict += "; `turf render`'s default (the guard band) against it: " + n(renderDefaultDiffering) +
                   " pixels differ, " +
                   (renderDefaultOutside + renderDefaultNone == 0
                        ? std::string("all within GL's rules")
                        : n(renderDefaultWithin) + " within GL's rules, " + n(renderDefaultOutside) +
                              " outside, " + n(renderDefaultNone) + " without a verdict");
    return "parity on " + renderer + ": " + text + buf + verdict;
}

}  // namespace turf
