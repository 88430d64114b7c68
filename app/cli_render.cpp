// The commands that render a scene and look at it: render, demo, view and
// trace. Each parses its options and calls lab/run.h or a renderer; errors
// are reported by main().
#include <cstdio>
#include <string>

#include "app/commands.h"
#include "base/error.h"
#include "base/files.h"
#include "gpu/viewer.h"
#include "lab/asset_cache.h"
#include "lab/run.h"
#include "raster/renderer.h"
#include "raster/wide_grass.h"
#include "scene/frame.h"

namespace turf {

namespace {

// turf render SCENE -o out.png|out.exr: the oracle, or --backend gl.
void addRender(CLI::App& app, SetRun setRun) {
    auto* render =
        app.add_subcommand("render", "Render a scene with the CPU oracle (default) or the GL back end");
    static std::string scene, png, exr, backend = "cpu";
    static int samples = 0;
    static std::string lanes = "auto";
    render->add_option("scene", scene, "scene JSON")->required();
    render
        ->add_option("--lanes", lanes,
                     "grass fragments the oracle shades at once: 1 (as trace does), 4 (SSE2), 8 (AVX2), "
                     "16 (AVX-512) or auto (the fastest this CPU runs); the bits are the same")
        ->check(CLI::IsMember({"auto", "1", "4", "8", "16"}))
        ->capture_default_str();
    render
        ->add_option("--samples", samples,
                     "samples per pixel, 1, 4 or 16 (default: the scene's camera.samples)")
        ->check(CLI::IsMember({1, 4, 16}));
    render->add_option("-o,--output", png,
                       "the picture: out.png (8-bit sRGB) or out.exr (linear float + coverage A + Z)");
    render->add_option("--exr", exr, "also linear float RGB + coverage (A) + depth (Z) EXR");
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
            return renderSceneTo(s, png, exr, backend, n);
        });
    });
}

// turf demo: the built-in default scene.
void addDemo(CLI::App& app, SetRun setRun) {
    auto* demo = app.add_subcommand("demo", "Render the built-in default scene");
    static std::string demoPng = "demo.png";
    demo->add_option("-o,--output", demoPng, ".png (8-bit sRGB) or .exr (linear float + coverage A + Z)")
        ->capture_default_str();
    demo->callback([=] { setRun([] { return renderSceneTo(defaultScene(), demoPng, ""); }); });
}

// turf view: the GL back end in a window.
void addView(CLI::App& app, SetRun setRun) {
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
}

// turf trace --pixel X,Y: one pixel through every step of the fragment stage.
void addTrace(CLI::App& app, SetRun setRun) {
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

}  // namespace

void addRenderCommands(CLI::App& app, SetRun setRun) {
    addRender(app, setRun);
    addDemo(app, setRun);
    addView(app, setRun);
    addTrace(app, setRun);
}

}  // namespace turf
