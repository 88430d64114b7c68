// The commands that render a scene: render, demo, parity, view, bench,
// explain, study, budget, truth and trace. Each parses its options and calls lab/
// or a renderer; errors are reported by main().
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/shard.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "gpu/viewer.h"
#include "lab/asset_cache.h"
#include "lab/bench.h"
#include "lab/budget.h"
#include "lab/explain.h"
#include "lab/parity.h"
#include "lab/study.h"
#include "raster/renderer.h"
#include "raster/wide_grass.h"
#include "scene/frame.h"
#include "truth/ground_truth.h"
#include "truth/truth_parts.h"

namespace turf {

namespace {

Scene sceneOrDefault(const std::string& path) {
    return path.empty() ? defaultScene() : readScene(path);
}

// `-o` is PNG or EXR by its extension; `--exr` (kept for scripts) is always
// EXR. Both are checked before any work, so a bad path costs nothing.
void writeOutputs(const raster::Framebuffer& fb, const std::string& out, const std::string& exr) {
    FloatImage img = raster::toImage(fb);
    if (!out.empty()) writeImage(out, img, "-o");
    if (!exr.empty()) writeExr(exr, img);
}

int renderScene(const Scene& scene, const std::string& out, const std::string& exr,
                const std::string& backend = "cpu", int lanes = 0) {
    if (!out.empty()) checkImageOutput(out, "-o");
    if (!exr.empty() && checkImageOutput(exr, "--exr") != ImageFormat::Exr)
        throw InputError(exr, "--exr", "must end in .exr");
    Frame frame = loadFrame(scene);
    std::printf("%s\n", frame.effects.summary().c_str());
    std::fflush(stdout);
    if (backend == "gl") {
        gpu::GlContext ctx(scene.camera.width, scene.camera.height);
        const auto t0 = std::chrono::steady_clock::now();
        gpu::GlRenderer gl(frame);
        const double setupMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        // A driver may compile its shader variants at the first draw: the
        // first frame's time holds that, the second's is the frame alone.
        const double firstMs = gl.render(false).milliseconds;
        gpu::GlImage img = gl.render();
        raster::Framebuffer fb(img.width, img.height, glm::vec4(0));
        if (scene.camera.samples > 1) std::printf("%d samples per pixel\n", scene.camera.samples);
        fb.color = img.color;
        fb.depth = img.depth;
        writeOutputs(fb, out, exr);
        std::printf(
            "rendered %dx%d on %s (%s) in %.1f ms (the first frame, with the driver's shader compilation, "
            "%.1f "
            "ms; compiling, linking and uploading before it %.1f ms)\n",
            img.width, img.height, ctx.renderer().c_str(), ctx.description().c_str(), img.milliseconds,
            firstMs, setupMs);
    } else {
        raster::RenderOptions o;
        o.lanes = lanes;
        raster::RenderOutput r = raster::renderCpu(frame, o);
        writeOutputs(r.fb, out, exr);
        if (scene.camera.samples > 1) std::printf("%d samples per pixel\n", scene.camera.samples);
        std::printf(
            "rendered %dx%d in %.1f ms (%llu triangles, %llu fragments shaded, %llu rejected early)\n",
            r.fb.width, r.fb.height, r.milliseconds, (unsigned long long)r.stats.triangles,
            (unsigned long long)r.stats.fragmentsShaded, (unsigned long long)r.stats.fragmentsEarlyRejected);
        const int used = lanes == 0 ? raster::autoGrassLanes() : lanes;
        if (used > 1)
            std::printf(
                "grass fragment stage: %llu groups of up to %d lanes, %llu shaded again lane by lane\n",
                (unsigned long long)r.grassGroups.groups, used, (unsigned long long)r.grassGroups.diverged);
    }
    for (const std::string& p : {out, exr})
        if (!p.empty()) std::printf("wrote %s\n", std::filesystem::absolute(p).c_str());
    return 0;
}

}  // namespace

void addRenderCommands(CLI::App& app, SetRun setRun) {
    auto* render =
        app.add_subcommand("render", "Render a scene with the CPU oracle (default) or the GL back end");
    static std::string scene, png, exr, backend = "cpu";
    static int samples = 0;
    static std::string lanes = "auto";
    render->add_option("scene", scene, "scene JSON")->required();
    render
        ->add_option("--lanes", lanes,
                     "grass fragments the oracle shades at once: 1 (as trace does), 4 (SSE2), 16 (AVX-512) "
                     "or auto (the fastest this CPU runs); the bits are the same")
        ->check(CLI::IsMember({"auto", "1", "4", "16"}))
        ->capture_default_str();
    render
        ->add_option("--samples", samples,
                     "samples per pixel, 1, 4 or 16 (default: the scene's camera.samples)")
        ->check(CLI::IsMember({1, 4, 16}));
    render->add_option("-o,--output", png, "the picture: out.png (8-bit sRGB) or out.exr (linear float + Z)");
    render->add_option("--exr", exr, "also linear float RGB + depth (Z) EXR");
    render->add_option("--backend", backend, "cpu (the oracle) or gl")
        ->check(CLI::IsMember({"cpu", "gl"}))
        ->capture_default_str();
    render->callback([=] {
        setRun([] {
            if (png.empty() && exr.empty())
                throw InputError("render", "-o", "give -o out.png and/or --exr out.exr");
            Scene s = readScene(scene);
            if (samples > 0) s.camera.samples = samples;
            if (backend == "gl" && lanes != "auto" && lanes != "1")
                throw InputError("render", "--lanes", "is the CPU oracle's; GL shades as the driver does");
            const int n = lanes == "auto" ? 0 : std::stoi(lanes);
            std::string why;
            if (n != 0 && !raster::grassLanesRun(n, &why)) throw InputError("render", "--lanes", why);
            return renderScene(s, png, exr, backend, n);
        });
    });

    auto* demo = app.add_subcommand("demo", "Render the built-in default scene");
    static std::string demoPng = "demo.png";
    demo->add_option("-o,--output", demoPng, ".png (8-bit sRGB) or .exr (linear float + Z)")
        ->capture_default_str();
    demo->callback([=] { setRun([] { return renderScene(defaultScene(), demoPng, ""); }); });

    auto* parity = app.add_subcommand(
        "parity", "Compare the oracle with the GL back end (docs/design.md §4, docs/parity.md)");
    static std::string parityScene, parityDir, kitDir, compareDir, clipper = "auto";
    parity->add_option("scene", parityScene, "scene JSON (empty: the default scene)");
    parity->add_option("-o,--output", parityDir, "folder for heat-maps and summary.json");
    parity->add_option(
        "--kit", kitDir,
        "write the scene's fragment replay as a portable kit into this folder (with turf-replay; "
        "needs no GL here)");
    parity
        ->add_option(
            "--clipper", clipper,
            "how the oracle clips for the whole pipeline: auto (llvmpipe's clipper on llvmpipe, so every "
            "pixel is compared; a GPU's guard band elsewhere), llvmpipe, guard-band")
        ->check(CLI::IsMember({"auto", "llvmpipe", "guard-band"}))
        ->capture_default_str();
    parity->add_option(
        "--compare", compareDir,
        "read a kit that turf-replay ran: heat-map and summary.json into -o (default KIT/report)");
    parity->callback([=] {
        setRun([] {
            namespace fs = std::filesystem;
            if (!compareDir.empty()) {
                if (!kitDir.empty() || !parityScene.empty())
                    throw InputError("turf parity", "--compare", "takes a kit alone (no scene, no --kit)");
                const fs::path out =
                    parityDir.empty() ? fs::path(compareDir) / "report" : fs::path(parityDir);
                ParityReport r = compareParityKit(compareDir, out);
                std::printf("%s\nwrote %s\n", r.summary().c_str(), (out / "summary.json").c_str());
                return r.replayDiffering == 0 ? 0 : 2;
            }
            if (kitDir.empty() && parityDir.empty())
                throw InputError("turf parity", "-o",
                                 "give -o DIR (compare here), --kit DIR or --compare KIT");
            Scene s = sceneOrDefault(parityScene);
            Frame frame = loadFrame(s);
            if (!kitDir.empty()) {
                std::error_code ec;
                const fs::path runner = fs::read_symlink("/proc/self/exe", ec).parent_path() / "turf-replay";
                const nlohmann::json about = {
                    {"scene", parityScene.empty() ? "(default)" : parityScene},
                    {"turf_version", TURF_VERSION},
                    {"frame", {{"width", s.camera.width}, {"height", s.camera.height}}}};
                const std::uint64_t n = writeParityKit(frame, kitDir, runner, about);
                std::printf(
                    "wrote the replay kit %s (%llu grass fragments); run %s/turf-replay there, then "
                    "turf parity --compare %s\n",
                    kitDir.c_str(), (unsigned long long)n, kitDir.c_str(), kitDir.c_str());
                if (parityDir.empty()) return 0;
            }
            const ParityClipper c = clipper == "llvmpipe"     ? ParityClipper::Llvmpipe
                                    : clipper == "guard-band" ? ParityClipper::GuardBand
                                                              : ParityClipper::Auto;
            ParityReport r = runParity(frame, parityDir, c);
            std::printf("%s\nwrote %s\n", r.summary().c_str(),
                        (std::filesystem::path(parityDir) / "summary.json").c_str());
            // Fragment replay must be bit-identical; with llvmpipe's clipper
            // the whole pipeline too, with the guard band except on the
            // triangles llvmpipe clips.
            const bool pipelineOk = r.clipper == "llvmpipe"
                                        ? r.coverageDiffering + r.colorDiffering + r.depthDiffering == 0
                                        : r.differingEdge + r.differingOther == 0;
            return (r.replayDiffering == 0 && pipelineOk) ? 0 : 2;
        });
    });

    auto* view = app.add_subcommand("view", "Interactive GL viewer (orbit, fly, sun, effects, coefficients)");
    static std::string viewScene, screenshot;
    static int frames = 0;
    view->add_option("scene", viewScene, "scene JSON (empty: the default scene)");
    view->add_option("--frames", frames,
                     "run a scripted orbit of N frames without input, then exit (0: interactive)")
        ->check(CLI::Range(0, 1000000))
        ->capture_default_str();
    view->add_option("--screenshot", screenshot,
                     ".png or .exr written at the end of --frames, or on P (default: view.png)");
    view->callback([=] {
        setRun([] {
            gpu::ViewerOptions opt;
            opt.frames = frames;
            opt.screenshot = screenshot.empty() && frames == 0 ? "view.png" : screenshot;
            if (!opt.screenshot.empty()) checkImageOutput(opt.screenshot, "--screenshot");
            Scene s = sceneOrDefault(viewScene);
            // The camera and the sun move here, so auto cannot know what
            // will come into view: the effects whose auto depends on them
            // are on (the keys still toggle them).
            for (Toggle* t : {&s.effects.silhouettes, &s.effects.externalOcclusion, &s.effects.shadows})
                if (*t == Toggle::Auto) *t = Toggle::On;
            // Interactive: one pass per frame (supersampling is for renders).
            const int askedSamples = s.camera.samples;
            s.camera.samples = 1;
            Frame frame = loadFrame(s);
            if (askedSamples > 1)
                std::printf("(view: camera.samples %d is for render; the viewer draws 1 sample per pixel)\n",
                            askedSamples);
            std::printf(
                "%s\n(view: auto silhouettes, external occlusion and shadows are on, since the camera "
                "and the sun move)\n",
                frame.effects.summary().c_str());
            return gpu::runViewer(frame, opt);
        });
    });

    auto* bench = app.add_subcommand("bench", "Speed figures, each against its reference, as ratios");
    static bool quick = false;
    static std::string benchJson;
    bench->add_flag("--quick", quick, "small sizes and few repeats");
    bench->add_option("--json", benchJson, "also write the figures as JSON");
    bench->callback([=] { setRun([] { return runBench(quick, benchJson); }); });

    auto* explain = app.add_subcommand("explain", "Write an HTML walk-through of the algorithm on real data");
    static std::string explainScene, explainDir, explainPreset = "demo";
    explain->add_option("scene", explainScene, "scene JSON (empty: the default scene)");
    explain->add_option("--preset", explainPreset, "the tile to bake and explain")->capture_default_str();
    explain->add_option("-o,--output", explainDir, "output folder (index.html and its images)")->required();
    static int explainSpp = 16;
    explain->add_option("--spp", explainSpp, "paths per pixel of the ground truth in the last step")
        ->check(CLI::Range(1, 1 << 16))
        ->capture_default_str();
    explain->callback(
        [=] { setRun([] { return runExplain(explainScene, explainPreset, explainDir, explainSpp); }); });

    auto* study =
        app.add_subcommand("study", "What accuracy costs in time: every knob against the ground truth");
    static bool studyQuick = false;
    static std::string studyDir;
    static int studyRepeats = 0;
    static std::vector<std::string> studyScenes, studyKnobs;
    study->add_flag("--quick", studyQuick, "the test tile, small frames, few repeats");
    study
        ->add_option("--repeats", studyRepeats,
                     "timed runs per row, the median kept (default: 3 quick, 5 full)")
        ->check(CLI::Range(1, 100));
    study->add_option("--scene", studyScenes, "a scene file, or a built-in scene by name (repeatable)");
    study->add_option(
        "--knob", studyKnobs,
        "only this knob's rows, e.g. combined or pyramid (repeatable; the sections beyond the rows "
        "are left out)");
    study->add_option("-o,--output", studyDir, "output folder (study.csv, study.md)")->required();
    study->callback([=] {
        setRun([] { return runStudy(studyQuick, studyDir, studyRepeats, studyScenes, studyKnobs); });
    });

    auto* budget = app.add_subcommand(
        "budget",
        "Where the error against the truth comes from: each approximation alone (docs/design.md §6)");
    static BudgetOptions budgetOpt;
    static std::string budgetDir;
    budget->add_flag("--quick", budgetOpt.quick, "a small bake and few samples (the test)");
    budget->add_option("--scene", budgetOpt.scenes, "a scene file, or a built-in scene by name (repeatable)");
    budget->add_option("-o,--output", budgetDir, "output folder (budget.md, budget.csv, budget.png)")
        ->required();
    budget->callback([=] {
        setRun([] {
            budgetOpt.dir = budgetDir;
            return runBudget(budgetOpt);
        });
    });

    auto* truth =
        app.add_subcommand("truth", "Ray-trace the scene with the full blade geometry (ground truth)");
    static std::string truthScene, truthOut;
    static int truthSpp = 16;
    static std::uint64_t truthSeed = 1;
    truth->add_option("scene", truthScene, "scene JSON (empty: the default scene)");
    truth->add_option("-o,--output", truthOut, "truth.exr (linear) or truth.png (sRGB)")->required();
    truth->add_option("--spp", truthSpp, "paths per pixel")
        ->check(CLI::Range(1, 1 << 16))
        ->capture_default_str();
    truth->add_option("--seed", truthSeed, "keys every random number with (pixel, sample)")
        ->capture_default_str();
    static double truthMaxMemoryGb = 0;
    static bool truthNoCull = false;
    truth
        ->add_option(
            "--max-memory", truthMaxMemoryGb,
            "GB the planted field may use (0: half of this machine's memory); refused before planting")
        ->check(CLI::Range(0.0, 1e6))
        ->capture_default_str();
    truth->add_flag("--no-cull", truthNoCull, "plant every tile, also those the camera cannot see");
    static std::string truthShard;
    static std::vector<std::string> truthMerge;
    auto* truthShardOpt = truth->add_option(
        "--shard", truthShard,
        "I/N: trace only shard I's band of rows into the EXR part -o; join with --merge (docs/cluster.md)");
    truth
        ->add_option("--merge", truthMerge, "PART.exr...: check the parts of a sharded truth and assemble -o")
        ->expected(1, -1)
        ->check(mergeParts())
        ->excludes(truthShardOpt);
    truth->callback([=] {
        setRun([truth] {
            const std::filesystem::path out(truthOut);
            const ImageFormat format = checkImageOutput(out, "-o");
            if (!truthMerge.empty()) {
                if (!truthScene.empty())
                    throw InputError("truth", "--merge", "takes no scene: the parts carry what they are");
                for (const char* o : {"--spp", "--seed", "--max-memory", "--no-cull"})
                    if (truth->count(o) > 0)
                        throw InputError(
                            "truth", "--merge",
                            std::string("takes no ") + o + ": the parts were rendered with theirs");
                std::vector<std::filesystem::path> parts(truthMerge.begin(), truthMerge.end());
                std::error_code ec;
                for (const auto& p : parts)
                    if (std::filesystem::equivalent(p, out, ec))
                        throw InputError(truthOut, "-o", "is one of the parts; write the image elsewhere");
                FloatImage img = mergeTruthParts(parts);
                writeImage(out, img, "-o");
                std::printf("merged %zu parts: %dx%d\nwrote %s\n", parts.size(), img.width, img.height,
                            std::filesystem::absolute(out).c_str());
                return 0;
            }
            Scene s = sceneOrDefault(truthScene);
            // The text a part's key is made of, read now: the key is of what is rendered.
            const std::string sceneText =
                truthScene.empty() ? std::string(defaultSceneJson()) : readFileBytes(truthScene);
            Shard shard;
            if (!truthShard.empty()) {
                shard = parseShard(truthShard, "--shard");
                if (format != ImageFormat::Exr)
                    throw InputError(truthOut, "-o",
                                     "a shard's part is an EXR (its data window is the band)");
                if (shard.count > s.camera.height)
                    throw InputError(
                        "--shard", truthShard,
                        "N is more than the image's " + std::to_string(s.camera.height) + " rows");
            }
            BtfAsset asset;
            Frame frame = loadFrame(s, &asset);
            BakeConfig bake = bakeConfigFromJson(asset.bake, s.grass.btf + " (manifest bake)", BakeConfig{});
            // A first line before the long work (and for a watcher to know it began).
            const auto [rowBegin, rowEnd] = shard.band(s.camera.height);
            if (shard.count > 1)
                std::printf("truth: shard %s, rows %d to %d of %d\n", shard.name().c_str(), rowBegin,
                            rowEnd - 1, s.camera.height);
            std::printf("truth: %dx%d at %d paths per pixel, planting the field\n", s.camera.width,
                        s.camera.height, truthSpp);
            std::fflush(stdout);
            TruthOptions opt;
            opt.samplesPerPixel = truthSpp;
            opt.seed = truthSeed;
            opt.cull = !truthNoCull;
            // 0 means "half of this machine's memory"; a tiny positive limit stays positive.
            opt.maxMemoryBytes =
                truthMaxMemoryGb > 0
                    ? std::max<std::uint64_t>(1, std::uint64_t(truthMaxMemoryGb * double(1ull << 30)))
                    : 0;
            std::printf("truth: %s\n", estimateGroundTruth(frame, bake, opt).summary().c_str());
            std::fflush(stdout);
            opt.rowBegin = rowBegin;
            opt.rowEnd = rowEnd;
            TruthStats st;
            FloatImage img = renderGroundTruth(frame, bake, opt, &st);
            if (truthShard.empty()) {
                writeImage(out, img, "-o");
            } else {
                writeTruthPart(out, img, shard, s.camera.height,
                               truthKey(sceneText, asset.bake.dump(), s.camera.width, s.camera.height,
                                        truthSpp, truthSeed, opt.cull));
            }
            std::printf(
                "traced %dx%d at %d spp: %llu blades (%llu triangles) planted in %.1f s, %.1f Mrays in %.1f "
                "s\n"
                "wrote %s\n",
                img.width, img.height, truthSpp, (unsigned long long)st.blades,
                (unsigned long long)st.triangles, st.buildSeconds, double(st.rays) * 1e-6, st.traceSeconds,
                std::filesystem::absolute(out).c_str());
            return 0;
        });
    });

    auto* trace = app.add_subcommand("trace", "The fragment stage of one pixel, step by step");
    static std::string traceScene, pixel;
    trace->add_option("scene", traceScene, "scene JSON (empty: the default scene)");
    trace->add_option("--pixel", pixel, "X,Y (from the top-left, as in the PNG)")->required();
    trace->callback([=] {
        setRun([] {
            int x = -1, y = -1;
            if (std::sscanf(pixel.c_str(), "%d,%d", &x, &y) != 2)
                throw InputError("--pixel", pixel, "must be X,Y");
            Scene s = sceneOrDefault(traceScene);
            if (x < 0 || y < 0 || x >= s.camera.width || y >= s.camera.height)
                throw InputError("--pixel", pixel,
                                 "is outside the " + std::to_string(s.camera.width) + " x " +
                                     std::to_string(s.camera.height) + " image (X from 0 to " +
                                     std::to_string(s.camera.width - 1) + ", Y from 0 to " +
                                     std::to_string(s.camera.height - 1) + ")");
            // A trace follows one fragment: the pixel's centre, one sample.
            if (s.camera.samples > 1)
                std::printf("(trace: camera.samples %d; traced with 1 sample, at the pixel's centre)\n",
                            s.camera.samples);
            s.camera.samples = 1;
            Frame frame = loadFrame(s);
            std::fputs(raster::tracePixel(frame, x, y).c_str(), stdout);
            return 0;
        });
    });
}

}  // namespace turf
