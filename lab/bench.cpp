#include "lab/bench.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <vector>

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "bake/bake.h"
#include "bake/pca.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"
#include "base/files.h"
#include "base/measure.h"
#include "btf/ycbcr.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "lab/asset_cache.h"
#include "lab/scene_library.h"
#include "raster/renderer.h"
#include "raster/wide_grass.h"
#include "scene/render_knobs.h"

namespace turf {

namespace {

// The interquartile range: the spread quoted beside a median.
double iqr(std::vector<double> v) {
    return v.size() < 2 ? 0 : spreadOf(std::move(v)).iqr();
}

double timeMs(const std::function<void()>& f) {
    auto t0 = Clock::now();
    f();
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Row {
    std::string what, measured, against, ratio;
};

std::string fmt(const char* f, double v) {
    return formatNumber(f, v);
}

// The arithmetic floor: separate multiply and add (what a bit-exact oracle
// matching llvmpipe does), vectorised across 32 independent lanes, data in
// L1, on every core. Compiled with the oracle's flags. Multiply-adds per s.
double multiplyAddFloor(double seconds) {
    constexpr int kLanes = 32, kTerms = 152;
    std::atomic<std::uint64_t> total{0};
    auto t0 = Clock::now();
    const int chunks = 64;
    std::atomic<bool> stop{false};
    tbb::parallel_for(0, chunks, [&](int c) {
        std::vector<float> u(kTerms * kLanes), g(kTerms);
        for (int i = 0; i < kTerms * kLanes; ++i) u[i] = float((i * 7 + c) % 13) * 0.01f;
        for (int k = 0; k < kTerms; ++k) g[k] = float(k % 5) * 0.1f;
        alignas(64) float acc[kLanes] = {};
        std::uint64_t n = 0;
        while (!stop.load(std::memory_order_relaxed)) {
            for (int rep = 0; rep < 64; ++rep)
                for (int k = 0; k < kTerms; ++k) {
                    const float gk = g[k];
                    const float* uk = &u[std::size_t(k) * kLanes];
                    for (int p = 0; p < kLanes; ++p) acc[p] = acc[p] + uk[p] * gk;
                }
            n += std::uint64_t(64) * kTerms * kLanes;
            if (std::chrono::duration<double>(Clock::now() - t0).count() > seconds) stop = true;
        }
        volatile float sink = acc[c % kLanes];
        (void)sink;
        total += n;
    });
    return double(total.load()) / std::chrono::duration<double>(Clock::now() - t0).count();
}

// The default scene in the paper's configuration (its discard at
// silhouettes; fractional coverage is a knob row, benchKnobs), so that
// the figures measure the paper's method.
Scene paperScene() {
    Scene s = defaultScene();
    s.effects.coverage = "discard";
    return s;
}

Frame benchFrame(const BtfAsset& asset, int w, int h) {
    Scene s = paperScene();
    s.camera.width = w;
    s.camera.height = h;
    return prepareFrame(s, asset);
}

// Multiply-adds of the grass fragment stage per shaded fragment (eq. 5):
// 9 (light, view) pairs per coefficient for the coefficients, 4 texels per
// coefficient for the sums.
double productsPerFragment(const Frame& f) {
    int c = f.grass.coefY + (f.grass.chroma ? f.grass.coefCb + f.grass.coefCr : 0);
    return 13.0 * c;
}

// What every part of the bench reads and adds to: its size, the asset it
// renders, the JSON figures and the table's rows.
struct BenchRun {
    bool quick;
    int reps;
    const BtfAsset& asset;
    nlohmann::json& j;
    std::vector<Row>& rows;
    void benchOracleAndLlvmpipe() const;
    void benchAutoSkips() const;
    void benchShadows() const;
    void benchKnobs() const;
    void benchFloor() const;
    void benchBakeAndCompression() const;
};

// 1. The oracle and llvmpipe on the default scene, interleaved: each
//    round renders on the oracle with 1 thread, with 2 threads, with 2
//    threads one fragment at a time (RenderOptions::lanes = 1, against the
//    lanes auto picks for the other two), with 2 threads at every other
//    width the CPU runs, then on llvmpipe (LP_NUM_THREADS=2), so that the
//    machine's drift falls on all of them alike. Each ratio is the median
//    of the rounds' own ratios, with its interquartile range.
void BenchRun::benchOracleAndLlvmpipe() const {
    std::vector<std::pair<int, int>> sizes = {{640, 480}};
    if (!quick) sizes.push_back({1920, 1080});
    const int rounds = quick ? 3 : 9;
    for (auto [w, h] : sizes) {
        Frame f = benchFrame(asset, w, h);
        const std::string tag = std::to_string(w) + "x" + std::to_string(h);
        std::string why;
        std::unique_ptr<gpu::GlContext> ctx;
        std::unique_ptr<gpu::GlRenderer> gl;
        if (gpu::GlContext::available(&why)) {
            ctx = std::make_unique<gpu::GlContext>(w, h);
            gl = std::make_unique<gpu::GlRenderer>(f);
            gl->render(false);  // warm: shader compilation
        }
        double fragments = 0;
        auto oracle = [&](int threads, int lanes) {
            tbb::global_control g(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
            raster::RenderOptions o;
            o.lanes = lanes;
            const raster::RenderOutput out = raster::renderCpu(f, o);
            fragments = double(out.grassFragments);
            return out.milliseconds;
        };
        const int lanes = raster::autoGrassLanes();
        // Every other width this CPU runs (raster/wide_grass.h), each against
        // one fragment at a time in the same round.
        std::vector<int> widths;
        for (int w : raster::kGrassLaneWidths)
            if (w != lanes && raster::grassLanesRun(w)) widths.push_back(w);
        oracle(2, 0);  // warm
        oracle(2, 1);
        for (int w : widths) oracle(2, w);
        std::vector<double> t1, t2, t2one, tgl, scaling, wideGain, vsGl;
        std::vector<std::vector<double>> tw(widths.size()), widthGain(widths.size());
        for (int r = 0; r < rounds; ++r) {
            t1.push_back(oracle(1, 0));
            t2.push_back(oracle(2, 0));
            t2one.push_back(oracle(2, 1));
            for (std::size_t i = 0; i < widths.size(); ++i) {
                tw[i].push_back(oracle(2, widths[i]));
                widthGain[i].push_back(t2one.back() / tw[i].back());
            }
            scaling.push_back(t1.back() / t2.back());
            wideGain.push_back(t2one.back() / t2.back());
            if (gl) {
                tgl.push_back(gl->render(false).milliseconds);
                vsGl.push_back(tgl.back() / t2.back());
            }
        }
        auto spread = [](const std::vector<double>& v) { return fmt(" (IQR %.2f)", iqr(v)); };
        for (int threads : {1, 2}) {
            const std::vector<double>& t = threads == 1 ? t1 : t2;
            const double ms = median(t), products = fragments * productsPerFragment(f) / (ms * 1e-3);
            j["oracle_ms_" + tag + "_t" + std::to_string(threads)] = ms;
            j["oracle_products_per_s_" + tag + "_t" + std::to_string(threads)] = products;
            Row row{"oracle " + tag + ", " + std::to_string(threads) + " thread(s)",
                    fmt("%.1f ms", ms) + fmt(" (IQR %.1f)", iqr(t)),
                    fmt("%.2f G fragment-coefficient products/s", products * 1e-9), ""};
            if (threads == 2) {
                j["oracle_scaling_" + tag] = median(scaling);
                row.against = fmt("1 thread %.1f ms", median(t1));
                row.ratio = fmt("scaling %.2fx", median(scaling)) + spread(scaling);
            }
            rows.push_back(row);
        }
        j["oracle_lanes"] = lanes;
        j["oracle_one_at_a_time_ms_" + tag + "_t2"] = median(t2one);
        j["oracle_wide_vs_scalar_" + tag] = median(wideGain);
        rows.push_back(
            {"oracle " + tag + ", 2 threads, one fragment at a time",
             fmt("%.1f ms", median(t2one)) + fmt(" (IQR %.1f)", iqr(t2one)),
             std::to_string(lanes) + fmt(" lanes (auto) %.1f ms", median(t2)),
             std::to_string(lanes) + fmt(" lanes %.2fx faster", median(wideGain)) + spread(wideGain)});
        for (std::size_t i = 0; i < widths.size(); ++i) {
            const std::string w = std::to_string(widths[i]);
            j["oracle_lanes" + w + "_ms_" + tag + "_t2"] = median(tw[i]);
            j["oracle_lanes" + w + "_vs_scalar_" + tag] = median(widthGain[i]);
            rows.push_back({"oracle " + tag + ", 2 threads, " + w + " lanes",
                            fmt("%.1f ms", median(tw[i])) + fmt(" (IQR %.1f)", iqr(tw[i])),
                            fmt("one fragment at a time %.1f ms", median(t2one)),
                            w + fmt(" lanes %.2fx faster", median(widthGain[i])) + spread(widthGain[i])});
        }
        if (gl) {
            const double ms = median(tgl), ratio = median(vsGl);
            j["llvmpipe_ms_" + tag] = ms;
            j["oracle_vs_llvmpipe_" + tag] = ratio;
            rows.push_back({"GL " + tag + " (" + ctx->renderer() + ", LP_NUM_THREADS=2)",
                            fmt("%.1f ms", ms) + fmt(" (IQR %.1f)", iqr(tgl)),
                            fmt("oracle on 2 threads %.1f ms", median(t2)),
                            fmt("oracle %.2fx faster", ratio) + spread(vsGl)});
            if (w == 640) {
                j["llvmpipe_ms"] = ms;
                j["oracle_ms"] = median(t2);
                j["oracle_vs_llvmpipe"] = ratio;
            }
        } else {
            rows.push_back({"GL " + tag, "no GL context", why, ""});
        }
    }
}

// 1b. What auto's skips save (docs/design.md §5): on every built-in
//     scene, each effect auto turned off, timed against the same frame
//     with it forced on, interleaved (ABAB...), medians with their
//     interquartile ranges. A skip changes no bit of the colour
//     (Auto.NeverChangesTheColourOfAnyTestScene), so this is its whole
//     effect.
void BenchRun::benchAutoSkips() const {
    const int skipReps = std::max(reps, 9);
    for (const char* name : {"flat_top", "grazing", "walking_height", "occluders", "ball_close_up", "crest",
                             "hillside_low_sun"}) {
        NamedScene ns = findScene(name);
        ns.scene.effects.coverage = "discard";  // the paper's configuration, as paperScene
        BtfAsset sceneAsset = loadGrassAsset(ns.scene, true);
        struct Knob {
            const char* what;
            Toggle Effects::*toggle;
            bool EffectPlan::*decided;
        };
        for (const Knob& k :
             {Knob{"silhouettes", &Effects::silhouettes, &EffectPlan::silhouettes},
              Knob{"external occlusion", &Effects::externalOcclusion, &EffectPlan::externalOcclusion},
              Knob{"chroma", &Effects::chroma, &EffectPlan::chroma}}) {
            Scene autoScene = ns.scene, onScene = ns.scene;
            autoScene.effects.*k.toggle = Toggle::Auto;
            onScene.effects.*k.toggle = Toggle::On;
            const Frame skipped = prepareFrame(autoScene, sceneAsset),
                        forced = prepareFrame(onScene, sceneAsset);
            if (skipped.effects.*k.decided) continue;  // auto kept it: nothing skipped
            std::vector<double> a, b;
            raster::renderCpu(skipped);
            raster::renderCpu(forced);
            for (int r = 0; r < skipReps; ++r) {
                a.push_back(raster::renderCpu(skipped).milliseconds);
                b.push_back(raster::renderCpu(forced).milliseconds);
            }
            const double ma = median(a), mb = median(b);
            const std::string key = std::string("skip_") + k.what + "_" + name;
            j[key + "_ms"] = ma;
            j[key + "_forced_ms"] = mb;
            const bool beyond = std::abs(mb - ma) > 0.5 * (iqr(a) + iqr(b));
            rows.push_back(
                {std::string(name) + ": " + k.what + " auto (off)",
                 fmt("%.2f ms", ma) + fmt(" (IQR %.2f)", iqr(a)),
                 fmt("forced on %.2f ms", mb) + fmt(" (IQR %.2f)", iqr(b)),
                 fmt("saves %.0f %%", 100.0 * (1.0 - ma / mb)) + (beyond ? "" : " (within the spread)")});
        }
    }
}

// 1c. What shadows cost on the default scene at 640 x 480: the shadow
//     pass alone as a fraction of the frame, and the frame with shadows
//     on against off (pass and lookups together), interleaved, on the
//     CPU oracle and on GL.
void BenchRun::benchShadows() const {
    Scene s = paperScene();
    s.camera.width = 640;
    s.camera.height = 480;
    s.effects.shadows = Toggle::On;
    const Frame on = prepareFrame(s, asset);
    s.effects.shadows = Toggle::Off;
    const Frame off = prepareFrame(s, asset);
    const int shadowReps = std::max(reps, 9);
    std::vector<double> pass, frameOn, frameOff;
    raster::renderCpu(on);
    raster::renderCpu(off);
    for (int r = 0; r < shadowReps; ++r) {
        const raster::RenderOutput o = raster::renderCpu(on);
        pass.push_back(o.shadowMap.milliseconds);
        frameOn.push_back(o.milliseconds);
        frameOff.push_back(raster::renderCpu(off).milliseconds);
    }
    auto addRows = [&](const std::string& who, const std::vector<double>& p, const std::vector<double>& a,
                       const std::vector<double>& b) {
        const double mp = median(p), ma = median(a), mb = median(b);
        const bool beyond = std::abs(ma - mb) > 0.5 * (iqr(a) + iqr(b));
        j["shadow_pass_ms_" + who] = mp;
        j["shadows_on_ms_" + who] = ma;
        j["shadows_off_ms_" + who] = mb;
        rows.push_back(
            {who + ": shadow pass, default scene 640x480 (" + std::to_string(on.shadow.size) + "^2 map)",
             fmt("%.2f ms", mp) + fmt(" (IQR %.2f)", iqr(p)),
             fmt("of a %.1f ms frame", ma) + fmt(" (IQR %.1f)", iqr(a)),
             fmt("%.1f %% of the frame", 100.0 * mp / ma)});
        rows.push_back(
            {who + ": shadows on against off (pass and lookups)",
             fmt("%.1f ms", ma) + fmt(" (IQR %.1f)", iqr(a)),
             fmt("off %.1f ms", mb) + fmt(" (IQR %.1f)", iqr(b)),
             fmt("costs %+.0f %%", 100.0 * (ma / mb - 1.0)) + (beyond ? "" : " (within the spread)")});
    };
    addRows("oracle", pass, frameOn, frameOff);
    std::string why;
    if (gpu::GlContext::available(&why)) {
        gpu::GlContext ctx(640, 480);
        gpu::GlRenderer glOn(on), glOff(off);
        glOn.render(false);
        glOff.render(false);
        std::vector<double> gp, ga, gb;
        for (int r = 0; r < shadowReps; ++r) {
            const gpu::GlImage img = glOn.render(false);
            gp.push_back(img.shadowMilliseconds);
            ga.push_back(img.milliseconds);
            gb.push_back(glOff.render(false).milliseconds);
        }
        addRows("GL (" + ctx.renderer() + ")", gp, ga, gb);
    }
}

// 1d. What the knobs closer to the truth cost (docs/design.md §1.4) on
//     the default scene at 640 x 480: each against the paper's frame,
//     interleaved (ABAB...), medians with their interquartile ranges,
//     on the CPU oracle and on GL.
void BenchRun::benchKnobs() const {
    Scene base = paperScene();
    base.camera.width = 640;
    base.camera.height = 480;
    struct Knob {
        const char* what;
        RenderKnobs knobs;
    };
    const Knob knobs[] = {
        {"parallax-corrected view interpolation", {.parallax = true}},
        {"the BTF pyramid", {.pyramid = Toggle::On}},
        {"4 samples per pixel", {.samples = 4}},
        {"fractional coverage", {.coverage = std::string("fractional")}},
        {"pyramid + parallax + 4 samples", {.pyramid = Toggle::On, .parallax = true, .samples = 4}},
    };
    const Frame paper = prepareFrame(base, asset);
    const int knobReps = quick ? 3 : std::max(reps, 9);  // quick: the test of the table
    std::string why;
    const bool gl = gpu::GlContext::available(&why);
    std::unique_ptr<gpu::GlContext> ctx;
    if (gl) ctx = std::make_unique<gpu::GlContext>(640, 480);
    for (const Knob& k : knobs) {
        const Frame on = prepareFrame(withKnobs(base, k.knobs), asset);
        auto addRow = [&](const std::string& who, const std::vector<double>& a,
                          const std::vector<double>& b) {
            const double ma = median(a), mb = median(b);
            const bool beyond = std::abs(ma - mb) > 0.5 * (iqr(a) + iqr(b));
            j[std::string("knob_") + k.what + "_ms_" + who] = ma;
            j[std::string("knob_") + k.what + "_paper_ms_" + who] = mb;
            rows.push_back({who + ": " + k.what, fmt("%.1f ms", ma) + fmt(" (IQR %.1f)", iqr(a)),
                            fmt("paper's frame %.1f ms", mb) + fmt(" (IQR %.1f)", iqr(b)),
                            fmt("%.2fx", ma / mb) + (beyond ? "" : " (within the spread)")});
        };
        std::vector<double> a, b;
        raster::renderCpu(on);
        raster::renderCpu(paper);
        for (int r = 0; r < knobReps; ++r) {
            a.push_back(raster::renderCpu(on).milliseconds);
            b.push_back(raster::renderCpu(paper).milliseconds);
        }
        addRow("oracle", a, b);
        // Quick (the test of the table) leaves the slowest GL row out.
        const bool last = &k == &knobs[std::size(knobs) - 1];
        if (gl && !(quick && last)) {
            gpu::GlRenderer glOn(on), glPaper(paper);
            glOn.render(false);
            glPaper.render(false);
            std::vector<double> ga, gb;
            for (int r = 0; r < knobReps; ++r) {
                ga.push_back(glOn.render(false).milliseconds);
                gb.push_back(glPaper.render(false).milliseconds);
            }
            addRow("GL", ga, gb);
        }
    }
}

// 2. The oracle against the arithmetic floor: renders and floor loops
//    interleaved (ABAB...), the ratio of the two medians.
void BenchRun::benchFloor() const {
    Frame f = benchFrame(asset, 640, 480);
    raster::renderCpu(f);  // warm
    std::vector<double> products, floors;
    for (int r = 0; r < std::max(reps, 5); ++r) {
        raster::RenderOutput out = raster::renderCpu(f);
        products.push_back(double(out.grassFragments) * productsPerFragment(f) / (out.milliseconds * 1e-3));
        floors.push_back(multiplyAddFloor(quick ? 0.1 : 0.3));
    }
    const double p = median(products), floor = median(floors);
    j["floor_products_per_s"] = floor;
    j["oracle_products_per_s"] = p;
    j["fraction_of_floor"] = p / floor;
    rows.push_back(
        {"oracle fragment-coefficient products/s",
         fmt("%.3f G/s", p * 1e-9) + fmt(" (IQR %.3f)", iqr(products) * 1e-9),
         fmt("bare multiply-add loop %.2f G/s", floor * 1e-9) + fmt(" (IQR %.2f)", iqr(floors) * 1e-9),
         fmt("%.3f of the floor (medians)", p / floor)});
}

// 3. Bake throughput against a bare Embree loop over the same tile.
void BenchRun::benchBakeAndCompression() const {
    BakeConfig c = presetConfig(quick ? "test" : "demo");
    c.turnedContext = false;  // the periodic tile, as the bare loop's tracer (a turned bake: 3.4x its time)
    c.storeImages = true;
    BakeStats stats;
    BtfAsset baked = bakeInMemory(c, &stats);
    double bakeRate = double(stats.rays) / stats.acquisitionSeconds;
    TileMesh mesh = makeTileMesh(c.tile);
    TileTracer tracer(mesh);
    std::vector<double> bare;
    for (int r = 0; r < 3; ++r)
        bare.push_back(tracer.barePrimaryRaysPerSecond(quick ? 400000 : 2000000,
                                                       glm::normalize(glm::vec3(-0.6f, -0.35f, -0.7f))));
    double embree = median(bare);
    j["bake_rays_per_s"] = bakeRate;
    j["embree_rays_per_s"] = embree;
    j["bake_vs_embree"] = bakeRate / embree;
    rows.push_back({"bake (" + c.name + " preset) rays/s", fmt("%.2f Mrays/s", bakeRate * 1e-6),
                    fmt("bare Embree primary loop %.2f Mrays/s", embree * 1e-6),
                    fmt("%.2f", bakeRate / embree)});

    // 4. Compression against Eigen's BDCSVD on the same matrix (Y).
    const int T = baked.texels(), M = baked.numImages(), k = c.coefficients[0];
    std::vector<float> F(std::size_t(T) * M);
    for (int m = 0; m < M; ++m)
        for (int t = 0; t < T; ++t) {
            const float* rgb = &baked.images[(std::size_t(m) * T + t) * 3];
            F[std::size_t(m) * T + t] = rgbToYcbcr(rgb[0], rgb[1], rgb[2])[0];
        }
    PcaResult pca;
    std::vector<double> tp;
    for (int r = 0; r < 3; ++r) tp.push_back(timeMs([&] { pca = computePca(F, T, M, k); }));
    double pcaMs = median(tp);
    Eigen::MatrixXd A(T, M);
    for (int m = 0; m < M; ++m)
        for (int t = 0; t < T; ++t) A(t, m) = double(F[std::size_t(m) * T + t]) - double(pca.mean[t]);
    Eigen::VectorXd sv;
    double svdMs =
        timeMs([&] { sv = Eigen::BDCSVD<Eigen::MatrixXd>(A, Eigen::ComputeThinU).singularValues(); });
    double optimal = 0;
    for (int i = k; i < sv.size(); ++i) optimal += sv[i] * sv[i];
    optimal = std::sqrt(optimal / (double(T) * M));
    double ours = 0;
    for (int m = 0; m < M; ++m)
        for (int t = 0; t < T; ++t) {
            double v = double(pca.mean[t]);
            for (int i = 0; i < k; ++i)
                v += double(pca.eigen[std::size_t(i) * T + t]) * double(pca.weights[std::size_t(m) * k + i]);
            double d = v - double(F[std::size_t(m) * T + t]);
            ours += d * d;
        }
    ours = std::sqrt(ours / (double(T) * M));
    j["compress_ms"] = pcaMs;
    j["bdcsvd_ms"] = svdMs;
    j["compress_vs_bdcsvd"] = svdMs / pcaMs;
    j["compress_error_vs_optimal"] = ours / optimal;
    rows.push_back({"compression " + std::to_string(T) + "x" + std::to_string(M) + ", c=" + std::to_string(k),
                    fmt("%.0f ms", pcaMs), fmt("BDCSVD %.0f ms (one run)", svdMs),
                    fmt("%.1fx faster", svdMs / pcaMs)});
    rows.push_back({"compression error (RMSE)", fmt("%.5g", ours), fmt("optimal rank-c %.5g", optimal),
                    fmt("%.4f of optimal", ours / optimal)});
}

}  // namespace

int runBench(bool quick, const std::string& jsonPath) {
    // llvmpipe reads its thread count once, when the first context is made.
    setenv("LP_NUM_THREADS", "2", 1);
    nlohmann::json j;
    std::vector<Row> rows;
    const int reps = quick ? 3 : 7;
    const std::string preset = quick ? "demo" : "paper";
    std::printf("bench: %s, medians of %d runs; preset %s for rendering\n", quick ? "quick" : "full", reps,
                preset.c_str());
    BtfAsset asset = loadGrassAsset("preset:" + preset);

    const BenchRun run{quick, reps, asset, j, rows};
    run.benchOracleAndLlvmpipe();
    run.benchAutoSkips();
    run.benchShadows();
    run.benchKnobs();
    run.benchFloor();
    run.benchBakeAndCompression();

    // The table: each column as wide as its widest cell (the GL row's renderer
    // string is as long as the driver makes it), two spaces between columns,
    // no trailing blanks.
    {
        const Row header{"figure", "measured", "compared with", "ratio"};
        std::vector<const Row*> table = {&header};
        for (const Row& r : rows) table.push_back(&r);
        std::size_t width[3] = {0, 0, 0};
        for (const Row* r : table) {
            width[0] = std::max(width[0], r->what.size());
            width[1] = std::max(width[1], r->measured.size());
            width[2] = std::max(width[2], r->against.size());
        }
        auto line = [&](const Row& r) {
            std::string l = r.what + std::string(width[0] - r.what.size() + 2, ' ') + r.measured +
                            std::string(width[1] - r.measured.size() + 2, ' ') + r.against +
                            std::string(width[2] - r.against.size() + 2, ' ') + r.ratio;
            l.erase(l.find_last_not_of(' ') + 1);
            std::printf("%s\n", l.c_str());
        };
        std::printf("\n");
        for (const Row* r : table) line(*r);
    }
    if (!jsonPath.empty()) {
        writeFileAtomic(jsonPath, j.dump(2) + "\n");
        std::printf("\nwrote %s\n", jsonPath.c_str());
    }
    return 0;
}

}  // namespace turf
