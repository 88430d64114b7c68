#include "lab/run.h"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "lab/asset_cache.h"
#include "raster/renderer.h"
#include "raster/wide_grass.h"
#include "scene/frame.h"

namespace turf {

Scene sceneOrDefault(const std::string& path) {
    return path.empty() ? defaultScene() : readScene(path);
}

namespace {

// `-o` is PNG or EXR by its extension; `--exr` (kept for scripts) is always
// EXR. Both are checked before any work, so a bad path costs nothing.
void writeOutputs(const raster::Framebuffer& fb, const std::string& out, const std::string& exr) {
    FloatImage img = raster::toImageWithCoverage(fb);
    if (!out.empty()) writeImage(out, img, "-o");
    if (!exr.empty()) writeExr(exr, img);
}

}  // namespace

int renderSceneTo(const Scene& scene, const std::string& out, const std::string& exr,
                  const std::string& backend, int lanes) {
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

}  // namespace turf
