#include "lab/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "bake/bake.h"
#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "base/interrupt.h"
#include "base/measure.h"
#include "base/picture_text.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "lab/gnuplot.h"
#include "lab/scene_library.h"
#include "lab/uncompressed.h"
#include "raster/renderer.h"
#include "scene/frame.h"
#include "scene/render_knobs.h"
#include "truth/ground_truth.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

struct Times {
    Spread cpu, gl;
};

// Every frame timed `reps` times, round-robin (ABAB...: one run of each
// frame per round, after one warm-up run each), so that drift in the
// machine's speed falls on every frame alike; CPU oracle and GL alternate
// within a round. GL: -1 without a context.
std::vector<Times> timeInterleaved(const std::vector<const Frame*>& frames, int reps, bool gl) {
    std::vector<std::unique_ptr<gpu::GlRenderer>> renderers;
    for (const Frame* f : frames) {
        raster::renderCpu(*f);
        if (gl) {
            renderers.push_back(std::make_unique<gpu::GlRenderer>(*f));
            renderers.back()->render(false);
        }
    }
    std::vector<std::vector<double>> cpu(frames.size()), glMs(frames.size());
    for (int k = 0; k < reps; ++k)
        for (std::size_t i = 0; i < frames.size(); ++i) {
            throwIfInterrupted();
            cpu[i].push_back(raster::renderCpu(*frames[i]).milliseconds);
            if (gl) glMs[i].push_back(renderers[i]->render(false).milliseconds);
        }
    std::vector<Times> t(frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) t[i] = {spreadOf(cpu[i]), spreadOf(glMs[i])};
    return t;
}

std::string spreadText(const Spread& s) {
    if (s.median < 0) return "-";
    char b[64];
    std::snprintf(b, sizeof b, "%.1f (%.1f-%.1f)", s.median, s.q1, s.q3);
    return b;
}

// Against a reference timing: a saving (or a cost) only where the two
// interquartile ranges do not overlap; otherwise the difference is inside
// the spread.
std::string againstReference(const Spread& s, const Spread& ref) {
    if (s.median < 0 || ref.median < 0) return "-";
    char b[64];
    const double pct = 100.0 * (s.median / ref.median - 1.0);
    const char* verdict = s.q3 < ref.q1 ? "saving" : s.q1 > ref.q3 ? "costs more" : "within spread";
    std::snprintf(b, sizeof b, "%+.0f %% (%s)", pct, verdict);
    return b;
}

// One bake of the study and the coefficient count that reproduces it
// exactly (its "uncompressed" BTF) when the shader can take that many.
struct StudyBake {
    BakeConfig config;
    BtfAsset asset;
    int all = 0;            // coefficients stored per channel (= min(texels, images, 256))
    bool fullRank = false;  // all == min(texels, images): the PCA reproduces F exactly
    // The uncompressed BTF rebuilt from the baked images without the PCA
    // (identityAsset), when the shader can sum that many images; otherwise
    // empty, and "uncompressed" is the asset with every coefficient it has.
    std::optional<BtfAsset> uncompressed;
};

struct Row {
    std::string scene, knob, value, bake = "base";
    // What the row changes from the study's base configuration (140 luma
    // and 6 chroma coefficients, seams blended, the rest the paper's, its
    // discard at silhouettes included); coefficients < 0: all the bake has.
    RenderKnobs knobs{.lumaCoefficients = 140,
                      .chromaCoefficients = 6,
                      .seamBlending = Toggle::On,
                      .lod = Toggle::Off,
                      .pyramid = Toggle::Off,
                      .shadows = Toggle::Auto,
                      .selfShadows = Toggle::Auto,
                      .nearestDirection = false,
                      .parallax = false,
                      .samples = 1,
                      .coverage = std::string("discard")};
    // Measured.
    int usedY = 0, usedC = 0;
    double cpuMs = 0, glMs = -1, memoryMiB = 0;  // medians
    Spread cpu, gl;
    ImageError vsTruth, vsUncompressed;
    EdgeBandError edges;  // against the truth: the edge band and the interior apart, and where the edge lies
};

// Bytes of the textures a renderer needs for these counts, as packBtf lays
// them out (btf/btf_textures.h): the mean, the eigen-textures and weights
// of each channel in groups of four, the depth maps (distance, coverage) and
// the sky maps; with the pyramid, the tile's textures are atlases 1.5 times
// as wide.
double memoryMiB(const BtfAsset& a, int cy, int cc, bool pyramid) {
    const double T = a.texels() * (pyramid && pyramidLevelCount(a.width, a.height) > 1 ? 1.5 : 1.0);
    const double M = a.numImages(), V = a.views.size();
    const double groups = std::ceil(cy / 4.0) + 2.0 * std::ceil(cc / 4.0);
    const double floats = T * 4 + (T + M) * 4 * groups + T * V * (2 + 4);
    return floats * 4 / (1024.0 * 1024.0);
}

// Coefficients stored per channel by bakeFor (= min(texels, images, 256)).
int allCoefficients(const BakeConfig& c) {
    const int T = c.width * c.height;
    const int M = makeDirectionSet(c.viewRings).size() * makeDirectionSet(c.lightRings).size();
    return std::min({kShaderMaxCoefficients, T, M});
}

StudyBake bakeFor(BakeConfig c) {
    const int T = c.width * c.height;
    const int M = makeDirectionSet(c.viewRings).size() * makeDirectionSet(c.lightRings).size();
    StudyBake b;
    b.all = allCoefficients(c);
    b.fullRank = b.all == std::min(T, M);
    c.coefficients = {b.all, b.all, b.all};
    c.storeImages = true;
    auto t0 = Clock::now();
    b.asset = bakeInMemory(c);
    b.config = c;
    if (M <= kShaderMaxCoefficients) b.uncompressed = identityAsset(b.asset);
    std::printf("  baked %dx%d, %d views x %d lights, %d spp, %d blades in %.1f s\n", c.width, c.height,
                b.asset.views.size(), b.asset.lights.size(), c.samplesPerTexel, c.tile.blades,
                std::chrono::duration<double>(Clock::now() - t0).count());
    std::fflush(stdout);
    return b;
}

FloatImage rgbOf(const raster::Framebuffer& fb) {
    FloatImage img = raster::toImage(fb);
    FloatImage rgb{img.width, img.height, {"R", "G", "B"}, {}};
    rgb.pixels.resize(std::size_t(img.width) * img.height * 3);
    for (std::size_t p = 0; p < rgb.pixels.size() / 3; ++p)
        for (int c = 0; c < 3; ++c) rgb.pixels[p * 3 + c] = img.pixels[p * 4 + c];
    return rgb;
}

// A Figure 5 panel with its caption in a dark band beneath it, drawn with
// the built-in font (lab/explain.h): the strip names what each panel shows.
FloatImage captioned(const FloatImage& panel, const std::string& text) {
    int scale = std::clamp(panel.width / 200, 1, 3);
    while (scale > 1 && labelWidth(text, scale) > panel.width - 8) --scale;
    const int pad = 3 * scale, band = kLineHeight * scale + 2 * pad;
    FloatImage out{panel.width, panel.height + band, {"R", "G", "B"}, {}};
    out.pixels.assign(std::size_t(out.width) * out.height * 3, 0.02f);
    std::copy(panel.pixels.begin(), panel.pixels.end(), out.pixels.begin());
    drawLabel(out, std::max(0, (panel.width - labelWidth(text, scale)) / 2), panel.height + pad, text,
              {1.0f, 1.0f, 1.0f}, scale);
    return out;
}

// Images side by side (the same height), for the Figure 5 strip.
FloatImage sideBySide(const std::vector<FloatImage>& parts) {
    FloatImage out{0, parts.front().height, {"R", "G", "B"}, {}};
    for (const FloatImage& p : parts) out.width += p.width;
    out.pixels.assign(std::size_t(out.width) * out.height * 3, 0.0f);
    int x0 = 0;
    for (const FloatImage& p : parts) {
        for (int y = 0; y < p.height; ++y)
            for (int x = 0; x < p.width; ++x)
                for (int c = 0; c < 3; ++c)
                    out.pixels[(std::size_t(y) * out.width + x0 + x) * 3 + c] =
                        p.pixels[(std::size_t(y) * p.width + x) * 3 + c];
        x0 += p.width;
    }
    return out;
}

// The row's scene: its knobs, the coefficients within what its bake has.
Scene rowScene(const Scene& s, const Row& r, const StudyBake& b) {
    RenderKnobs k = r.knobs;
    for (std::optional<int>* c : {&k.lumaCoefficients, &k.chromaCoefficients})
        *c = **c < 0 ? b.all : std::min(**c, b.all);
    return withKnobs(s, k);
}

bool on(const std::optional<Toggle>& t) {
    return t == Toggle::On;
}

std::string fmt(const char* f, double v) {
    return formatNumber(f, v);
}

std::string psnrText(double p) {
    return std::isfinite(p) ? fmt("%.1f", p) : "exact";
}

// Every knob of the study, in the order of study.md's tables.
const std::vector<std::string> kKnobs = {
    std::string("luma"),           std::string("chroma"),
    std::string("seam_blending"),  std::string("direction_interpolation"),
    std::string("samples"),        std::string("lod"),
    std::string("coverage"),       std::string("pyramid"),
    std::string("btf_resolution"), std::string("btf_resolution_pyramid"),
    std::string("direction_set"),  std::string("bake_samples"),
    std::string("shadows"),        std::string("shadow_map"),
    std::string("self_shadowing"), std::string("luma_shadow_free"),
    std::string("combined")};

}  // namespace

// The study's tile is the demo's (400 blades, one bounce); the base bake
// samples 23 views x 9 lights, so that all its coefficients fit the shader
// and "uncompressed" is exact. Quick: 32^2 texels, 2 samples; full: 64^2,
// 16, where the bake's noise is below a third of the rest of the error on
// every study scene (docs/study/budget.md: 0.0065-0.0098 against
// 0.028-0.063).
BakeConfig studyBaseConfig(bool quick) {
    BakeConfig c = presetConfig("demo");
    const BakeConfig test = presetConfig("test");
    c.name = "study";
    c.viewRings = test.viewRings;
    c.lightRings = test.lightRings;
    c.width = c.height = quick ? 32 : 64;
    c.samplesPerTexel = quick ? 2 : 16;
    c.turnedContext = false;  // the paper's periodic tile; `turf budget --turned` turns it
    return c;
}

namespace {

// Render time against blade count (the paper's central claim): the BTF
// costs the same whatever the tile holds; the full geometry does not.
struct BladeRow {
    int blades;
    double cpuMs, glMs = -1, truthBuildS, truthTraceS;
    Spread cpu, gl;
};

std::vector<BladeRow> studyBladeCounts(const std::map<std::string, Scene>& sceneByName,
                                       const std::vector<std::string>& scenes, bool quick, int reps,
                                       bool gl) {
    std::vector<BladeRow> bladeRows;
    Scene s = sceneByName.at(scenes.front());
    if (!quick) s.camera.width *= 2, s.camera.height *= 2;
    s.grass.lumaCoefficients = 40;
    s.grass.chromaCoefficients = 6;
    std::printf("study: render time against blades per tile (%s, 40/6/6 coefficients)\n",
                scenes.front().c_str());
    const std::vector<int> counts =
        quick ? std::vector<int>{100, 400, 1600} : std::vector<int>{100, 200, 400, 800, 1600, 3200};
    std::vector<Frame> frames;
    frames.reserve(counts.size());
    for (int n : counts) {
        throwIfInterrupted();
        BakeConfig c = studyBaseConfig(true);  // 32^2: the count of texels does not change the render cost
        c.tile.blades = n;
        StudyBake b = bakeFor(c);
        frames.push_back(prepareFrame(s, b.asset));
        const Frame& f = frames.back();
        BladeRow br{n, 0, -1, 0, 0, {}, {}};
        TruthOptions topt;
        topt.samplesPerPixel = quick ? 4 : 16;
        topt.progress = false;
        TruthStats tst;
        renderGroundTruth(f, b.config, topt, &tst);
        br.truthBuildS = tst.buildSeconds;
        br.truthTraceS = tst.traceSeconds;
        bladeRows.push_back(br);
    }
    std::vector<const Frame*> timed;
    for (const Frame& f : frames) timed.push_back(&f);
    const std::vector<Times> times = timeInterleaved(timed, reps, gl);
    for (std::size_t i = 0; i < bladeRows.size(); ++i) {
        BladeRow& br = bladeRows[i];
        br.cpu = times[i].cpu, br.gl = times[i].gl;
        br.cpuMs = br.cpu.median, br.glMs = br.gl.median;
        std::printf("  %5d blades: cpu %7.1f ms  gl %7.1f ms  truth %.2f s planting + %.2f s tracing\n",
                    br.blades, br.cpuMs, br.glMs, br.truthBuildS, br.truthTraceS);
    }
    std::fflush(stdout);
    return bladeRows;
}

// Render time against pixels x coefficients: the fragment stage's work
// is (fragments) x 13 x (cY + cCb + cCr) multiply-adds (docs/performance.md).
struct ScaleRow {
    int width, height, coefY;
    double fragments, products, cpuMs;
    Spread cpu;
};

std::vector<ScaleRow> studyPixelsAndCoefficients(const std::map<std::string, Scene>& sceneByName,
                                                 const std::vector<std::string>& scenes, const StudyBake& b0,
                                                 int reps) {
    std::vector<ScaleRow> scaleRows;
    Scene s = sceneByName.at(scenes.front());
    std::printf("study: render time against pixels x coefficients (%s)\n", scenes.front().c_str());
    const int w0 = s.camera.width, h0 = s.camera.height;
    std::vector<Frame> frames;
    frames.reserve(9);
    for (int scale : {1, 2, 4})
        for (int c : {4, 40, 140}) {
            throwIfInterrupted();
            s.camera.width = w0 * scale;
            s.camera.height = h0 * scale;
            s.grass.lumaCoefficients = std::min(c, b0.all);
            s.grass.chromaCoefficients = 6;
            frames.push_back(prepareFrame(s, b0.asset));
            const Frame& f = frames.back();
            raster::RenderOutput out = raster::renderCpu(f);
            ScaleRow sr{s.camera.width, s.camera.height, f.grass.coefY, double(out.grassFragments), 0, 0, {}};
            sr.products = sr.fragments * 13.0 * (f.grass.coefY + f.grass.coefCb + f.grass.coefCr);
            scaleRows.push_back(sr);
        }
    std::vector<const Frame*> timed;
    for (const Frame& f : frames) timed.push_back(&f);
    const std::vector<Times> times = timeInterleaved(timed, reps, false);  // CPU only
    for (std::size_t i = 0; i < scaleRows.size(); ++i) {
        ScaleRow& sr = scaleRows[i];
        sr.cpu = times[i].cpu;
        sr.cpuMs = sr.cpu.median;
        std::printf("  %4dx%-4d luma %3d: %8.0f fragments, %6.2f G products, cpu %7.1f ms\n", sr.width,
                    sr.height, sr.coefY, sr.fragments, sr.products * 1e-9, sr.cpuMs);
    }
    std::fflush(stdout);
    return scaleRows;
}

}  // namespace

namespace {

// study.csv: every row's configuration, times and errors.
void writeStudyCsv(const std::vector<Row>& rows, const std::map<std::string, StudyBake>& bakes,
                   const std::map<std::string, double>& truthNoise, const fs::path& dir) {
    std::ostringstream csv;
    csv << "scene,knob,value,btf_resolution,views,lights,bake_samples,luma_coefficients,chroma_coefficients,"
           "seam_blending,direction_interpolation,lod,cpu_ms,gl_ms,memory_mib,rmse_vs_truth,psnr_vs_truth,"
           "ssim_vs_truth,rmse_vs_uncompressed,psnr_vs_uncompressed,ssim_vs_uncompressed,uncompressed_exact,"
           "truth_noise_rmse,cpu_q1_ms,cpu_q3_ms,gl_q1_ms,gl_q3_ms,samples,pyramid,edge_pixels,edge_rmse_vs_"
           "truth,"
           "interior_rmse_vs_truth,edge_position_px,edge_signed_px\n";
    for (const Row& r : rows) {
        const StudyBake& b = bakes.at(r.bake);
        char line[768];
        std::snprintf(line, sizeof line,
                      "%s,%s,%s,%d,%d,%d,%d,%d,%d,%d,%s,%d,%.3f,%.3f,%.4f,%.6g,%.3f,%.5f,%.6g,%.3f,%.5f,%d,%."
                      "6g,%.3f,%.3f,%.3f,"
                      "%.3f,%d,%d,%zu,%.6g,%.6g,%.4f,%.4f\n",
                      r.scene.c_str(), r.knob.c_str(), r.value.c_str(), b.config.width, b.asset.views.size(),
                      b.asset.lights.size(), b.config.samplesPerTexel, r.usedY, r.usedC,
                      on(r.knobs.seamBlending),
                      *r.knobs.nearestDirection ? "nearest"
                      : *r.knobs.parallax       ? "parallax"
                                                : "three",
                      on(r.knobs.lod), r.cpuMs, r.glMs, r.memoryMiB, r.vsTruth.rmse, r.vsTruth.psnr,
                      r.vsTruth.ssim, r.vsUncompressed.rmse, r.vsUncompressed.psnr, r.vsUncompressed.ssim,
                      b.uncompressed ? 1 : 0, truthNoise.at(r.scene), r.cpu.q1, r.cpu.q3, r.gl.q1, r.gl.q3,
                      *r.knobs.samples, on(r.knobs.pyramid), r.edges.bandPixels, r.edges.bandRmse,
                      r.edges.interiorRmse, r.edges.positionError, r.edges.signedPositionError);
        csv << line;
    }
    writeFileAtomic(dir / "study.csv", csv.str());
}

}  // namespace

namespace {

// A study plan under construction: add() appends a row of one knob's value.
struct PlanRows {
    const std::string& scene;
    std::vector<Row> rows;
    RenderKnobs& add(const std::string& knob, const std::string& value, const std::string& bake = "base") {
        Row r;
        r.scene = scene;
        r.knob = knob;
        r.value = value;
        r.bake = bake;
        return rows.emplace_back(r).knobs;
    }
};

// The render-side knobs' rows: coefficients, seams, shadows, directions,
// samples, level of detail.
void addRenderRows(PlanRows& p, int all, int shadowFreeAll, int many) {
    for (int c : {1, 2, 4, 8, 16, 40, 80, 140})
        if (c < all) {
            RenderKnobs& k = p.add("luma", std::to_string(c));
            k.lumaCoefficients = c;
            k.chromaCoefficients = -1;  // the luma sweep keeps every chroma coefficient
        }
    {
        RenderKnobs& k = p.add("luma", "all");
        k.lumaCoefficients = k.chromaCoefficients = -1;
    }
    for (int c : {1, 2, 6, 16, 40}) {
        RenderKnobs& k = p.add("chroma", std::to_string(c));
        k.lumaCoefficients = -1;
        k.chromaCoefficients = c;
    }
    {
        RenderKnobs& k = p.add("chroma", "all");
        k.lumaCoefficients = k.chromaCoefficients = -1;
    }
    p.add("seam_blending", "off").seamBlending = Toggle::Off;
    // Shadows: off and on (the base row is auto), the shadow map's size,
    // and self-shadowing baked against at run time.
    p.add("shadows", "off").shadows = Toggle::Off;
    p.add("shadows", "on").shadows = Toggle::On;
    for (int size : {512, 1024, 2048, 4096}) {
        RenderKnobs& k = p.add("shadow_map", std::to_string(size));
        k.shadows = Toggle::On;
        k.shadowMapSize = size;
    }
    p.add("self_shadowing", "baked");
    p.add("self_shadowing", "run time", "shadow-free");
    p.add("self_shadowing", "none", "shadow-free").selfShadows = Toggle::Off;
    for (int c : {1, 2, 4, 8, 16, 40, 80, 140})
        if (c < shadowFreeAll) {
            RenderKnobs& k = p.add("luma_shadow_free", std::to_string(c), "shadow-free");
            k.lumaCoefficients = c;
            k.chromaCoefficients = -1;
        }
    p.add("direction_interpolation", "nearest").nearestDirection = true;
    const std::string manyText = " + " + std::to_string(many) + " samples";
    p.add("direction_interpolation", "parallax").parallax = true;
    {
        RenderKnobs& k = p.add("direction_interpolation", "parallax" + manyText);
        k.parallax = true;
        k.samples = many;
    }
    // Supersampling: the truth's pixel filter (a box), 1 is the base.
    p.add("samples", "1");
    for (int n : {4, 16})
        if (n <= many) p.add("samples", std::to_string(n)).samples = n;
    p.add("lod", "on").lod = Toggle::On;
    // Where silhouettes cut (docs/design.md §1.4): the paper's discard at
    // half the samples reached, or the share reached, composited (its
    // edge band is what it changes).
    p.add("coverage", "discard");
    p.add("coverage", "fractional").coverage = std::string("fractional");
}

// Filtering, the bake-side knobs and the knobs together.
void addFilterAndBakeRows(PlanRows& p, const std::string (&baseValue)[3],
                          const std::vector<std::pair<std::string, std::string>>& bakeRows, int many) {
    const std::string manyText = " + " + std::to_string(many) + " samples";
    // Filtering: the BTF pyramid, alone, with its level of detail, and
    // with parallax and 16 samples (everything this study can turn on).
    p.add("pyramid", "off");
    p.add("pyramid", "on").pyramid = Toggle::On;
    {
        RenderKnobs& k = p.add("pyramid", "on + lod");
        k.pyramid = k.lod = Toggle::On;
    }
    {
        RenderKnobs& k = p.add("pyramid", "on + parallax");
        k.pyramid = Toggle::On;
        k.parallax = true;
    }
    {
        RenderKnobs& k = p.add("pyramid", "on + parallax" + manyText);
        k.pyramid = Toggle::On;
        k.parallax = true;
        k.samples = many;
    }
    // The bake-side knobs: the base value, then the variants.
    const char* bakeKnobs[] = {"btf_resolution", "direction_set", "bake_samples"};
    for (int k = 0; k < 3; ++k) {
        p.add(bakeKnobs[k], baseValue[k]);
        for (const auto& [knob, value] : bakeRows)
            if (knob == bakeKnobs[k]) p.add(knob, value, knob + "=" + value);
    }
    // The resolutions again, filtered: the pyramid makes a finer BTF no worse.
    p.add("btf_resolution_pyramid", baseValue[0]).pyramid = Toggle::On;
    for (const auto& [knob, value] : bakeRows)
        if (knob == "btf_resolution")
            p.add("btf_resolution_pyramid", value, knob + "=" + value).pyramid = Toggle::On;
    // The knobs together: the densest direction set with the pyramid,
    // then parallax (about 2x the paper's time), then the most samples,
    // against the paper's configuration (its 81 x 21 directions, the
    // rest as the paper).
    p.add("combined", "paper (81x21)", "direction_set=81x21");
    for (int k = 0; k < 3; ++k) {
        RenderKnobs& r =
            p.add("combined",
                  std::string("137x43 + pyramid") + (k > 0 ? " + parallax" : "") + (k > 1 ? manyText : ""),
                  "direction_set=137x43");
        r.pyramid = Toggle::On;
        r.parallax = k > 0;
        r.samples = k > 1 ? many : 1;
    }
}

// The rows a scene is measured with, in order: every knob's values, each a
// Row of what it changes from the base configuration; with --knob only
// those knobs' rows.
std::vector<Row> studyPlan(const std::string& name, int all, int shadowFreeAll,
                           const std::string (&baseValue)[3],
                           const std::vector<std::pair<std::string, std::string>>& bakeRows, bool quick,
                           const std::vector<std::string>& knobs, bool everything) {
    PlanRows p{name, {}};
    // The most samples per pixel a row takes: 16, 4 in the quick study
    // (16 passes per timed run cost the test more than the rest together).
    const int many = quick ? 4 : 16;
    addRenderRows(p, all, shadowFreeAll, many);
    addFilterAndBakeRows(p, baseValue, bakeRows, many);
    std::vector<Row>& plan = p.rows;
    if (!everything)
        plan.erase(std::remove_if(plan.begin(), plan.end(),
                                  [&](const Row& r) {
                                      return std::find(knobs.begin(), knobs.end(), r.knob) == knobs.end();
                                  }),
                   plan.end());
    return plan;
}

}  // namespace

namespace {

// A scene's planned rows measured: each row's picture against the truth
// and against its uncompressed BTF (the paper's Figure 5 panels collected
// into `strip` on the first scene), then every row's frame timed
// round-robin. The rows are appended to `rows`.
void measureRows(const std::vector<Row>& plan, const Scene& s, const std::string& name, bool firstScene,
                 const FloatImage& truth, int truthSpp, int reps, bool gl,
                 const std::function<const StudyBake&(const std::string&)>& bakeOf, std::vector<Row>& rows,
                 FloatImage& strip) {
    // First the pictures and their errors, then the times: every row's
    // frame timed round-robin (timeInterleaved).
    std::vector<Frame> frames;
    frames.reserve(plan.size());
    const std::size_t firstRow = rows.size();
    for (Row r : plan) {
        throwIfInterrupted();
        const StudyBake& b = bakeOf(r.bake);
        frames.push_back(prepareFrame(rowScene(s, r, b), b.asset));
        const Frame& f = frames.back();
        r.usedY = f.grass.coefY;
        r.usedC = f.grass.coefCb;
        raster::RenderOutput out = raster::renderCpu(f);
        // The same bake, rendered the same way, from its uncompressed
        // images (or, past the shader's limit, with every coefficient).
        Row full = r;
        full.knobs.lumaCoefficients = full.knobs.chromaCoefficients = -1;
        FloatImage img = rgbOf(out.fb);
        FloatImage uncompressed = rgbOf(
            raster::renderCpu(prepareFrame(rowScene(s, full, b), b.uncompressed ? *b.uncompressed : b.asset))
                .fb);
        r.vsTruth = compareImages(img, truth);
        r.edges = compareEdgeBand(img, coverageOf(raster::toImageWithCoverage(out.fb), "the render"), truth,
                                  coverageOf(truth, "the truth"));
        r.vsUncompressed = compareImages(img, uncompressed);
        r.memoryMiB = memoryMiB(b.asset, r.usedY, r.usedC, on(r.knobs.pyramid));
        rows.push_back(r);
        std::printf(
            "  %-10s %-23s %-7s %7.2f MiB  truth rmse %.4f (edges %.4f, interior %.4f, edge %.2f px) ssim "
            "%.3f  "
            "uncompressed rmse %.2g\n",
            r.scene.c_str(), r.knob.c_str(), r.value.c_str(), r.memoryMiB, r.vsTruth.rmse, r.edges.bandRmse,
            r.edges.interiorRmse, r.edges.positionError, r.vsTruth.ssim, r.vsUncompressed.rmse);
        std::fflush(stdout);
        // The paper's Figure 5: 4, 40 and 140 luminance coefficients
        // beside the ground truth, on the first scene, each panel named.
        if (firstScene && r.knob == "luma" && (r.value == "4" || r.value == "40" || r.value == "140")) {
            FloatImage panel = captioned(img, std::to_string(r.usedY) + " luma coefficients");
            strip = strip.width == 0 ? panel : sideBySide({strip, panel});
            if (r.value == "140")
                strip = sideBySide(
                    {strip, captioned(firstChannels(truth, 3),
                                      "ground truth (" + std::to_string(truthSpp) + " paths/pixel)")});
        }
    }
    std::printf("  %s: timing %zu rows, %d rounds, interleaved\n", name.c_str(), frames.size(), reps);
    std::fflush(stdout);
    std::vector<const Frame*> timed;
    for (const Frame& f : frames) timed.push_back(&f);
    const std::vector<Times> times = timeInterleaved(timed, reps, gl);
    for (std::size_t i = 0; i < times.size(); ++i) {
        Row& r = rows[firstRow + i];
        r.cpu = times[i].cpu;
        r.gl = times[i].gl;
        r.cpuMs = r.cpu.median;
        r.glMs = r.gl.median;
    }
}

}  // namespace

namespace {

// The paper's §5 hypothesis: a BTF without shadows compresses better.
// Against its own uncompressed images the luma error of c coefficients
// is the PCA's tail, sqrt(sum of sigma_k^2 for k >= c over T M), when the
// spectrum holds every singular value (the full eigen-decomposition; the
// randomized one keeps c + 16 and is left out); against the truth, the
// `luma` and `luma_shadow_free` rows of the first scene.
void studyShadowFree(const StudyBake& b0, const StudyBake& free, const std::vector<Row>& rows,
                     const std::vector<std::string>& scenes, const fs::path& dir, std::ostringstream& md) {
    auto tail = [](const BtfAsset& a, int c) {
        const std::vector<double>& sv = a.channels[0].spectrum;
        double t = 0;
        for (std::size_t k = std::size_t(c); k < sv.size(); ++k) t += sv[k] * sv[k];
        return std::sqrt(t / (double(a.texels()) * double(a.numImages())));
    };
    auto rmsY = [](const BtfAsset& a) {  // of the baked images, luma
        double s2 = 0;
        for (std::size_t i = 0; i < a.images.size(); i += 3) {
            const double y = 0.2126 * double(a.images[i]) + 0.7152 * double(a.images[i + 1]) +
                             0.0722 * double(a.images[i + 2]);
            s2 += y * y;
        }
        return std::sqrt(s2 / double(std::max<std::size_t>(1, a.images.size() / 3)));
    };
    const double rmsBaked = rmsY(b0.asset), rmsFree = rmsY(free.asset);
    auto complete = [](const BtfAsset& a) {
        return a.channels[0].spectrum.size() == std::size_t(std::min(a.texels(), a.numImages()));
    };
    if (!complete(b0.asset) || !complete(free.asset))
        md << "### shadow-free BTF (the paper's §5)\n\nThe PCA kept only part of the spectrum (a "
              "randomized "
              "decomposition): the coefficients-for-an-error table needs the whole of it.\n\n";
    std::ostringstream fcsv;
    fcsv << "coefficients,pca_rmse_shadowed,pca_rmse_shadow_free,pca_relative_shadowed,pca_relative_"
            "shadow_free\n";
    const int n = std::min(b0.all, free.all);
    for (int c = 1; c <= n; ++c)
        fcsv << c << "," << fmt("%.6g", tail(b0.asset, c)) << "," << fmt("%.6g", tail(free.asset, c)) << ","
             << fmt("%.6g", tail(b0.asset, c) / rmsBaked) << "," << fmt("%.6g", tail(free.asset, c) / rmsFree)
             << "\n";
    writeFileAtomic(dir / "shadow_free.csv", fcsv.str());
    auto needed = [&](const BtfAsset& a, double rms, double target) {
        for (int c = 1; c <= n; ++c)
            if (tail(a, c) / rms <= target) return std::to_string(c);
        return std::string("> ") + std::to_string(n);
    };
    if (complete(b0.asset) && complete(free.asset)) {
        md << "### shadow-free BTF (the paper's §5)\n\nLuma coefficients a BTF needs to reach a relative "
              "error against its own uncompressed images (the PCA's tail over the RMS of the images' "
              "luma: "
              "shadowed "
           << fmt("%.4f", rmsBaked) << ", shadow-free " << fmt("%.4f", rmsFree)
           << "); the same bake settings, the blades' shadows traced or not. The error against the truth "
              "of "
              "each, the shadow-free one shadowed at run time, is in the `luma` and `luma_shadow_free` "
              "tables "
              "above; `shadow_free.png` plots both.\n\n| relative error | shadowed | shadow-free "
              "|\n|---|---|---|\n";
        for (double target : {0.2, 0.1, 0.05, 0.02, 0.01})
            md << "| " << fmt("%.2f", target) << " | " << needed(b0.asset, rmsBaked, target) << " | "
               << needed(free.asset, rmsFree, target) << " |\n";
        md << "\n";
    }
    std::ostringstream truthDat;
    for (const char* k : {"luma", "luma_shadow_free"}) {
        truthDat << "# " << k << "\n";
        for (const Row& r : rows)
            if (r.scene == scenes.front() && r.knob == k)
                truthDat << r.usedY << "," << fmt("%.6g", r.vsTruth.rmse) << "\n";
        truthDat << "\n\n";
    }
    writeFileAtomic(dir / "shadow_free_truth.dat", truthDat.str());
    std::ostringstream fgp;
    fgp << "set terminal pngcairo noenhanced size 900,560\nset output out\nset logscale x\n"
           "set datafile separator ','\nset xlabel 'luma coefficients (log scale)'\n"
           "set ylabel 'RMSE'\nset key right center box opaque\nset xrange [1:256]\nset grid\n"
           "set title 'shadowed against shadow-free BTF: error against coefficients'\n"
           "plot 'shadow_free.csv' every ::1 using 1:2 with lines lw 2 title 'shadowed, against its own "
           "images', "
           "'shadow_free.csv' every ::1 using 1:3 with lines lw 2 title 'shadow-free, against its own "
           "images', "
           "'shadow_free_truth.dat' index 0 using 1:2 with linespoints pt 7 title 'shadowed, against the "
           "truth ("
        << scenes.front()
        << ")', 'shadow_free_truth.dat' index 1 using 1:2 with linespoints pt 5 title 'shadow-free + "
           "run-time "
           "shadows, against the truth ("
        << scenes.front() << ")'\n";
    writeFileAtomic(dir / "shadow_free.gp", fgp.str());
}

// The plots' data and scripts: error against time (pareto), time against
// blades per tile, time against pixels x coefficients.
void writeStudyPlots(const std::vector<Row>& rows, const std::vector<std::string>& scenes,
                     const std::vector<ScaleRow>& scaleRows, bool gl, const fs::path& dir) {
    // Pareto: error against the truth over CPU time, one series per scene:
    // every row; the front (no row both faster and better) of the paper's
    // own methods (no parallax, pyramid or supersampling) dashed, the front
    // of every row solid; the paper's configuration (its 81 x 21 directions)
    // marked.
    std::ostringstream dat;
    auto paperMethods = [](const Row* r) {
        return !*r->knobs.parallax && !on(r->knobs.pyramid) && *r->knobs.samples == 1;
    };
    auto front = [&](std::vector<const Row*> rs, const std::string& title) {
        std::sort(rs.begin(), rs.end(), [](const Row* a, const Row* b) { return a->cpuMs < b->cpuMs; });
        dat << "# " << title << "\n";
        double best = 1e30;
        for (const Row* r : rs)
            if (r->vsTruth.rmse < best) {
                best = r->vsTruth.rmse;
                dat << fmt("%.3f", r->cpuMs) << " " << fmt("%.6g", r->vsTruth.rmse) << "\n";
            }
        dat << "\n\n";
    };
    for (const std::string& name : scenes) {
        std::vector<const Row*> rs, old;
        for (const Row& r : rows)
            if (r.scene == name) {
                rs.push_back(&r);
                if (paperMethods(&r)) old.push_back(&r);
            }
        dat << "# " << name << "\n";
        for (const Row* r : rs) dat << fmt("%.3f", r->cpuMs) << " " << fmt("%.6g", r->vsTruth.rmse) << "\n";
        dat << "\n\n";
        front(old, name + " front, the paper's methods");
        front(rs, name + " front, every row");
        dat << "# " << name << " the paper's configuration\n";
        for (const Row* r : rs)
            if (r->knob == "direction_set" && r->value == "81x21")
                dat << fmt("%.3f", r->cpuMs) << " " << fmt("%.6g", r->vsTruth.rmse) << "\n";
        dat << "\n\n";
    }
    writeFileAtomic(dir / "pareto.dat", dat.str());
    std::ostringstream gp;
    gp << "set terminal pngcairo noenhanced size 1000,640\nset output out\nset logscale x\n"
          "set xlabel 'CPU oracle render time (ms, median, log scale)'\n"
          "set ylabel 'RMSE against the ground truth'\n"
          "set title 'error against time: dashed, the front of the paper''s methods; solid, of every row'\n"
          "set key outside right top box font ',8' title 'scene'\nset grid\nplot ";
    for (std::size_t i = 0; i < scenes.size(); ++i)
        gp << (i ? ", " : "") << "'pareto.dat' index " << 4 * i << " with points pt 7 ps 0.6 lc " << i + 1
           << " title '" << scenes[i] << "', 'pareto.dat' index " << 4 * i + 1 << " with lines dt 2 lc "
           << i + 1 << " title '" << scenes[i] << ": front, the paper''s methods', 'pareto.dat' index "
           << 4 * i + 2 << " with lines lw 2 lc " << i + 1 << " title '" << scenes[i]
           << ": front, every row', 'pareto.dat' index " << 4 * i + 3 << " with points pt 3 ps 2.5 lw 2 lc "
           << i + 1 << " title '" << scenes[i] << ": the paper''s 81 x 21'";
    gp << "\n";
    writeFileAtomic(dir / "pareto.gp", gp.str());
    if (scaleRows.empty()) return;  // --knob: no scaling sections, so no plots of them
    std::ostringstream bgp;
    bgp << "set terminal pngcairo noenhanced size 900,560\nset output out\nset logscale xy\nset datafile "
           "separator ','\n"
           "set xlabel 'blades per tile (log scale)'\n"
           "set ylabel 'seconds per frame (log scale)'\n"
           "set key top left\nset grid\n"
           "set title 'render time against blade count ("
        << scenes.front()
        << ")'\n"
           "plot 'blades.csv' every ::1 using 1:($2/1000) with linespoints pt 7 "
           "title 'turf, CPU oracle (median)', "
           "'blades.csv' every ::1 using 1:($3 > 0 ? $3/1000 : 1/0) with linespoints pt 5 "
           "title 'turf, GL (median)"
        << (gl ? "" : " (no GL context: no points)")
        << "', "
           "'blades.csv' every ::1 using 1:($4+$5) with linespoints pt 9 title 'ground truth (plant + "
           "trace, one run)'\n";
    writeFileAtomic(dir / "blades.gp", bgp.str());
    // Time per grass fragment against the coefficients: linear in the
    // coefficients, and the same line at every size (linear in pixels).
    std::ostringstream sgp;
    sgp << "set terminal pngcairo noenhanced size 900,560\nset output out\nset datafile separator ','\n"
           "set xlabel 'coefficients per fragment (luma + 2 x 6 chroma)'\n"
           "set ylabel 'CPU oracle microseconds per grass fragment'\n"
           "set key top left\nset grid\nset title 'render time against pixels x coefficients ("
        << scenes.front()
        << ")'\nset fit quiet\nset fit logfile '/dev/null'\nf(x) = a * x + b\n"
           "fit f(x) 'scaling.csv' every ::1 using ($3+12):($6*1000/$4) via a, b\nplot ";
    for (std::size_t i = 0; i < scaleRows.size(); i += 3)
        sgp << "'scaling.csv' every ::" << i + 1 << "::" << i + 3
            << " using ($3+12):($6*1000/$4) with linespoints pt 7 ps 1.2 title '" << scaleRows[i].width << "x"
            << scaleRows[i].height << " pixels', ";
    sgp << "f(x) with lines dt 2 lc rgb 'black' title sprintf('fit: %.3f us + %.4f us per coefficient', b, "
           "a)\n";
    writeFileAtomic(dir / "scaling.gp", sgp.str());
}

}  // namespace

namespace {

// The study's bakes: the base and one per value of the bake-side knobs,
// registered at once and baked when a row first needs one (a knob filter
// bakes only its rows').
struct StudyBakes {
    BakeConfig base;
    std::map<std::string, BakeConfig> configs;
    std::map<std::string, StudyBake> baked;
    std::vector<std::pair<std::string, std::string>> bakeRows;  // (knob, value) -> bake key

    explicit StudyBakes(bool quick);
    const StudyBake& of(const std::string& key) {
        auto it = baked.find(key);
        if (it == baked.end()) it = baked.emplace(key, bakeFor(configs.at(key))).first;
        return it->second;
    }
    void variant(const std::string& knob, const std::string& value, const BakeConfig& c) {
        configs[knob + "=" + value] = c;
        bakeRows.push_back({knob, value});
    }
};

StudyBakes::StudyBakes(bool quick) : base(studyBaseConfig(quick)) {
    configs["base"] = base;
    for (int res : quick ? std::vector<int>{64, 128} : std::vector<int>{32, 128}) {
        BakeConfig c = base;
        c.width = c.height = res;
        variant("btf_resolution", std::to_string(res), c);
    }
    {
        BakeConfig coarse = base, paper = base, dense = base;
        coarse.viewRings = {{0, 1}, {40, 6}, {75, 8}};
        coarse.lightRings = {{0, 1}, {50, 4}};
        paper.viewRings = bonnViewRings();
        paper.lightRings = defaultLightRings();
        dense.viewRings = {{0, 1}, {12, 8}, {25, 12}, {38, 16}, {50, 20}, {62, 24}, {75, 28}, {85, 28}};
        dense.lightRings = {{0, 1}, {20, 6}, {40, 10}, {60, 12}, {80, 14}};
        variant("direction_set", "15x5", coarse);
        variant("direction_set", "81x21", paper);
        variant("direction_set", "137x43", dense);
    }
    for (int spp : quick ? std::vector<int>{4} : std::vector<int>{2, 4, 64}) {
        BakeConfig c = base;
        c.samplesPerTexel = spp;
        variant("bake_samples", std::to_string(spp), c);
    }
    // The paper's §5: the same bake without the blades' shadows, shadowed at
    // run time (grass_additions.glsl runtimeSelfShadow).
    BakeConfig c = base;
    c.effects.shadows = false;
    configs["shadow-free"] = c;
}

// What study.md says of the rows, the blade counts and the scaling; the
// blade and scaling tables also as CSV.
struct StudyTables {
    std::string md, bladesCsv, scalingCsv;
};

StudyTables studyTables(bool quick, const fs::path& dir, const std::vector<std::string>& knobs, int reps,
                        int truthSpp, const std::vector<std::string>& scenes, const std::vector<Row>& rows,
                        const std::map<std::string, StudyBake>& bakes,
                        std::map<std::string, double>& truthNoise, const std::vector<BladeRow>& bladeRows,
                        const std::vector<ScaleRow>& scaleRows) {
    std::ostringstream md;
    // The command: the knobs chosen and the folder as named (not --scene or --repeats).
    md << "Made by `turf study" << (quick ? " --quick" : "");
    for (const std::string& k : knobs) md << " --knob " << k;
    md << " -o " << dir.string() << "`: " << scenes.size() << " scenes, " << reps
       << " timed runs per row, interleaved (one run of every row of a scene per round), median with the "
          "interquartile range in brackets; ground truth at "
       << truthSpp
       << " paths per pixel. Error against the truth is the whole error; against the uncompressed BTF (the "
          "same bake with every coefficient, rendered the same way) it is the compression alone. The luma "
          "sweep "
          "keeps every chroma coefficient and the chroma sweep every luma one; every other row uses the "
          "paper's "
          "140 luma and 6 chroma coefficients.\n\nThe truth's own noise (RMSE between two truths with "
          "different "
          "seeds): ";
    for (const std::string& name : scenes) md << name << " " << fmt("%.4f", truthNoise[name]) << "; ";
    md << "no render can score much below it.\n\n";
    std::map<std::string, Spread> baseCpu;
    for (const Row& r : rows)
        if (r.knob == "btf_resolution" && r.bake == "base") baseCpu[r.scene] = r.cpu;
    if (!baseCpu.empty())  // --knob without btf_resolution: no base row, the column is all "-"
        md << "*vs base* compares a row's CPU time with the base row of its scene (the base bake, 140/6 "
              "coefficients, seams on, three directions: the first `btf_resolution` row): a saving, or a "
              "cost, only where the two interquartile ranges do not overlap.\n\n";
    md << "*RMSE edges "
          "/ "
          "interior* splits the RMSE against the truth into the edge band (the truth's partial coverage "
          "grown "
          "by 2 px) and every other pixel; *edge px* is where the render's edge lies against the truth's, in "
          "pixels, + where the render covers more (`compareEdgeBand`, base/image_metrics.h).\n\n";
    std::string knob;
    for (const std::string& k : kKnobs) {
        // With --knob, the sections of the knobs chosen alone.
        if (!knobs.empty() && std::find(knobs.begin(), knobs.end(), k) == knobs.end()) continue;
        md << "### " << k
           << "\n\n| scene | value | Y/C coeffs | CPU ms | CPU vs base | GL ms | MiB | RMSE truth | RMSE "
              "edges / "
              "interior | edge px | PSNR truth | SSIM truth | RMSE uncompressed | PSNR uncompressed "
              "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const Row& r : rows) {
            if (r.knob != k) continue;
            const StudyBake& b = bakes.at(r.bake);
            md << "| " << r.scene << " | " << r.value << " | " << r.usedY << "/" << r.usedC << " | "
               << spreadText(r.cpu) << " | " << againstReference(r.cpu, baseCpu[r.scene]) << " | "
               << spreadText(r.gl) << " | " << fmt("%.2f", r.memoryMiB) << " | "
               << fmt("%.4f", r.vsTruth.rmse) << " | " << fmt("%.4f", r.edges.bandRmse) << " / "
               << fmt("%.4f", r.edges.interiorRmse) << " | " << fmt("%+.2f", r.edges.signedPositionError)
               << " | " << psnrText(r.vsTruth.psnr) << " | " << fmt("%.3f", r.vsTruth.ssim) << " | "
               << fmt("%.2g", r.vsUncompressed.rmse) << (b.uncompressed ? "" : " (vs all coefficients)")
               << " | " << psnrText(r.vsUncompressed.psnr) << " |\n";
        }
        md << "\n";
    }
    // The two scaling sections are the whole study's (none with --knob).
    if (!bladeRows.empty())
        md << "### render time against blades per tile (" << scenes.front()
           << ", 40/6/6)\n\n| blades | CPU ms | GL ms | truth planting s | truth tracing s "
              "|\n|---|---|---|---|---|\n";
    std::ostringstream bcsv;
    bcsv << "blades,cpu_ms,gl_ms,truth_build_s,truth_trace_s\n";
    for (const BladeRow& br : bladeRows) {
        md << "| " << br.blades << " | " << spreadText(br.cpu) << " | " << spreadText(br.gl) << " | "
           << fmt("%.2f", br.truthBuildS) << " | " << fmt("%.2f", br.truthTraceS) << " |\n";
        bcsv << br.blades << "," << fmt("%.3f", br.cpuMs) << "," << fmt("%.3f", br.glMs) << ","
             << fmt("%.4f", br.truthBuildS) << "," << fmt("%.4f", br.truthTraceS) << "\n";
    }
    if (!scaleRows.empty())
        md << "\n### render time against pixels x coefficients (" << scenes.front()
           << ", chroma 6)\n\n| size | luma | grass fragments | G multiply-adds | CPU ms | us per fragment "
              "|\n|---|---|---|---|---|---|\n";
    std::ostringstream scsv;
    scsv << "width,height,luma_coefficients,fragments,products,cpu_ms\n";
    for (const ScaleRow& sr : scaleRows) {
        md << "| " << sr.width << "x" << sr.height << " | " << sr.coefY << " | " << fmt("%.0f", sr.fragments)
           << " | " << fmt("%.3f", sr.products * 1e-9) << " | " << spreadText(sr.cpu) << " | "
           << fmt("%.3f", sr.cpuMs * 1e3 / std::max(1.0, sr.fragments)) << " |\n";
        scsv << sr.width << "," << sr.height << "," << sr.coefY << "," << fmt("%.0f", sr.fragments) << ","
             << fmt("%.0f", sr.products) << "," << fmt("%.3f", sr.cpuMs) << "\n";
    }
    return {md.str(), bcsv.str(), scsv.str()};
}

}  // namespace

int runStudy(bool quick, const fs::path& dir, int repeats, std::vector<std::string> scenes,
             const std::vector<std::string>& knobs) {
    const bool everything = knobs.empty();  // a knob filter skips the sections beyond the rows
    for (const std::string& k : knobs)
        if (std::find(kKnobs.begin(), kKnobs.end(), k) == kKnobs.end()) {
            std::string known;
            for (const std::string& n : kKnobs) known += (known.empty() ? "" : ", ") + n;
            throw InputError("--knob", k, "is not a knob of the study (known: " + known + ")");
        }
    const int reps = repeats > 0 ? repeats : quick ? 3 : 9;
    const int truthSpp = quick ? 16 : 64;
    if (scenes.empty())
        scenes = {"flat_top",         "crest",         "occluders",     "walking_height",
                  "hillside_low_sun", "ball_close_up", "lawn_standing", "lawn_sitting"};
    // Every scene is found and read before any work: a typo costs nothing.
    std::map<std::string, Scene> sceneByName;
    for (std::string& n : scenes) {
        NamedScene found = findScene(n);
        n = found.name;
        sceneByName.emplace(n, std::move(found.scene));
    }
    fs::create_directories(dir);
    auto started = Clock::now();

    // The bakes: the base and one per value of the bake-side knobs.
    std::printf("study: %s, %d timed runs per row, truth at %d spp\n", quick ? "quick" : "full", reps,
                truthSpp);
    StudyBakes bakes(quick);
    const BakeConfig& base = bakes.base;
    auto bakeOf = [&](const std::string& key) -> const StudyBake& { return bakes.of(key); };
    const std::vector<std::pair<std::string, std::string>>& bakeRows = bakes.bakeRows;
    const StudyBake& b0 = bakeOf("base");
    const std::string baseValue[] = {std::to_string(base.width), "23x9",
                                     std::to_string(base.samplesPerTexel)};

    std::string why;
    const bool gl = gpu::GlContext::available(&why);
    if (!gl) std::printf("study: no GL context (%s): GL times are left out\n", why.c_str());
    std::unique_ptr<gpu::GlContext> ctx;
    std::vector<Row> rows;
    std::map<std::string, double> truthNoise;  // RMSE between two truths of a scene
    FloatImage strip;

    for (const std::string& name : scenes) {
        Scene s = sceneByName.at(name);
        if (!quick) s.camera.width *= 2, s.camera.height *= 2;
        if (gl && !ctx) ctx = std::make_unique<gpu::GlContext>(s.camera.width, s.camera.height);

        // The ground truth: the same tile, the full blade geometry.
        TruthOptions topt;
        topt.samplesPerPixel = truthSpp;
        topt.progress = false;
        TruthStats tst;
        FloatImage truth = renderGroundTruth(prepareFrame(s, b0.asset), b0.config, topt, &tst);
        writePngSrgb(dir / ("truth_" + name + ".png"), truth);
        // The truth's own noise: a second truth with other random numbers.
        // No render can score much below this against it.
        topt.seed = 2;
        const double noise =
            compareImages(truth, renderGroundTruth(prepareFrame(s, b0.asset), b0.config, topt)).rmse;
        truthNoise[name] = noise;
        std::printf("  %s: ground truth %dx%d, %llu blades, %.1f s; two truths differ by rmse %.4f\n",
                    name.c_str(), truth.width, truth.height, (unsigned long long)tst.blades,
                    tst.buildSeconds + tst.traceSeconds, noise);

        const std::vector<Row> plan =
            studyPlan(name, b0.all, allCoefficients(bakes.configs.at("shadow-free")), baseValue, bakeRows,
                      quick, knobs, everything);

        measureRows(plan, s, name, name == scenes.front(), truth, truthSpp, reps, gl, bakeOf, rows, strip);
    }

    // Render time against blade count, and against pixels x coefficients.
    const std::vector<BladeRow> bladeRows =
        everything ? studyBladeCounts(sceneByName, scenes, quick, reps, gl) : std::vector<BladeRow>{};
    const std::vector<ScaleRow> scaleRows =
        everything ? studyPixelsAndCoefficients(sceneByName, scenes, b0, reps) : std::vector<ScaleRow>{};

    // Outputs: CSV, Markdown, plots, the strip.
    writeStudyCsv(rows, bakes.baked, truthNoise, dir);

    StudyTables tables = studyTables(quick, dir, knobs, reps, truthSpp, scenes, rows, bakes.baked, truthNoise,
                                     bladeRows, scaleRows);
    std::ostringstream md;
    md << tables.md;
    if (everything) studyShadowFree(b0, bakeOf("shadow-free"), rows, scenes, dir, md);

    writeFileAtomic(dir / "study.md", md.str());
    if (everything) {  // a knob filter leaves the scaling sections out
        writeFileAtomic(dir / "scaling.csv", tables.scalingCsv);
        writeFileAtomic(dir / "blades.csv", tables.bladesCsv);
    }

    writeStudyPlots(rows, scenes, scaleRows, gl, dir);
    gnuplot(dir, "pareto.gp", "pareto.png");
    if (everything) {  // a knob filter leaves these sections out
        gnuplot(dir, "blades.gp", "blades.png");
        gnuplot(dir, "scaling.gp", "scaling.png");
        gnuplot(dir, "shadow_free.gp", "shadow_free.png");
    }
    if (strip.width > 0) writePngSrgb(dir / "figure5.png", strip);
    std::printf("study: %.0f s; wrote %s (study.csv, study.md, pareto.png%s%s)\n",
                std::chrono::duration<double>(Clock::now() - started).count(), dir.c_str(),
                everything ? ", blades.png, scaling.png, shadow_free.png" : "",
                strip.width > 0 ? ", figure5.png" : "");
    return 0;
}

}  // namespace turf
