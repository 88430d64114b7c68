// turf-replay: runs a replay kit (gpu/replay_kit.h) on this machine's GL
// driver and writes its outputs beside the kit's inputs. Built to run where
// nothing of turf is installed: static libstdc++, libEGL.so.1 opened at run
// time, GL entry points through eglGetProcAddress (gpu/gl_loader.h).
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "gpu/egl_headless.h"
#include "gpu/gl_renderer.h"
#include "gpu/replay_kit.h"

namespace fs = std::filesystem;
using namespace turf::gpu;

namespace {

const char* kUsage =
    "usage: turf-replay [KIT] [--gl-device N] [--quiet]\n"
    "  Runs the replay kit KIT (default: the folder holding turf-replay) on this machine's\n"
    "  OpenGL driver through EGL, writes KIT/gpu/ and prints one line. TURF_GL_DEVICE also\n"
    "  picks the EGL device.\n";

fs::path selfFolder() {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::current_path() : exe.parent_path();
}

std::string glString(GLenum name) {
    const GLubyte* s = glGetString(name);
    return s ? reinterpret_cast<const char*>(s) : "";
}

std::string grouped(std::uint64_t v) {
    std::string s = std::to_string(v);
    for (int i = int(s.size()) - 3; i > 0; i -= 3) s.insert(std::size_t(i), ",");
    return s;
}

}  // namespace

int main(int argc, char** argv) {
    fs::path kitDir;
    std::string device;
    bool quiet = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "-h" || a == "--help") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--gl-device" && i + 1 < argc) {
            device = argv[++i];
        } else if (a == "--quiet") {
            quiet = true;
        } else if (!a.empty() && a[0] != '-' && kitDir.empty()) {
            kitDir = a;
        } else {
            std::fprintf(stderr, "turf-replay: unknown argument \"%s\"\n%s", a.c_str(), kUsage);
            return 2;
        }
    }
    if (kitDir.empty()) kitDir = selfFolder();
    try {
        const ReplayKit kit = readReplayKit(kitDir);
        const EglHeadless ctx = makeEglHeadlessContext(device.empty() ? nullptr : device.c_str());
        if (!ctx.context) throw std::runtime_error("no OpenGL context: " + ctx.error);
        struct Release {
            void* c;
            ~Release() { destroyEglHeadlessContext(c); }
        } release{ctx.context};
        const std::string missing = loadGl(eglProc);
        if (!missing.empty()) throw std::runtime_error("the GL driver lacks " + missing);
        const ReplayResult r = runReplayJob(kit.job);
        const ReplayResult steps = kit.hasSteps ? runReplayJob(kit.stepsJob) : ReplayResult{};
        // Fractional coverage: pass 2's stage on the same fragments.
        ReplayResult pass2;
        if (kit.hasPass2()) {
            ReplayJob second = kit.job;
            second.uniforms = kit.pass2Uniforms;
            pass2 = runReplayJob(second);
        }
        std::uint64_t differing = 0;
        std::uint32_t maxUlp = 0;
        for (const FragmentDifference& d : fragmentDifferences(kit.oracle, r.outputs, kit.fragments))
            differing += d.bits, maxUlp = std::max(maxUlp, d.ulp);
        const std::string renderer = glString(GL_RENDERER);
        const nlohmann::json run = {{"renderer", renderer},
                                    {"vendor", glString(GL_VENDOR)},
                                    {"version", glString(GL_VERSION)},
                                    {"glsl_version", glString(GL_SHADING_LANGUAGE_VERSION)},
                                    {"context", ctx.description},
                                    {"milliseconds", r.milliseconds},
                                    {"fragments", kit.fragments},
                                    {"differing", differing},
                                    {"max_ulp", maxUlp}};
        // The whole frame through turf's own GL renderer, and its grass
        // inputs (the per-pixel verdict of `turf parity --compare`).
        std::string pipeline;
        if (kit.hasPipeline) {
            std::error_code ec;
            fs::remove(kitDir / "gpu" / "run.json", ec);  // written last: the outputs are complete
            const std::vector<ReplayTexture> textures = pipelineTextures(kit);
            GlRenderer gl(kit.pipeline, &textures);
            GpuPipeline g;
            g.render = gl.render();
            g.capture = gl.renderCapture();
            if (kit.pipeline.effects.fractionalCoverage)
                g.partial = gl.renderCapture(GlRenderer::CapturedPass::Partial);
            g.shadowMap = gl.shadowMap();
            writeGpuPipeline(kitDir, g);
            char line[160];
            std::snprintf(line, sizeof line, "; the whole %d x %d frame drawn and captured (%.1f ms)",
                          g.render.width, g.render.height, g.render.milliseconds);
            pipeline = line;
        }
        nlohmann::json withPipeline = run;
        withPipeline["pipeline"] = kit.hasPipeline;
        if (kit.hasPass2()) {
            std::uint64_t differing2 = 0;
            for (const FragmentDifference& d :
                 fragmentDifferences(kit.oraclePass2, pass2.outputs, kit.fragments))
                differing2 += d.bits;
            withPipeline["pass2_differing"] = differing2;
            char line[96];
            std::snprintf(line, sizeof line, "; pass 2's stage: %s differ", grouped(differing2).c_str());
            pipeline = line + pipeline;
        }
        writeGpuOutputs(kitDir, r.outputs, steps.storage, withPipeline, pass2.outputs);
        if (!quiet)
            std::printf(
                "turf-replay: %s (%s): %s of %s fragments differ from the oracle's bits (max %u ULP), "
                "%.1f ms%s; outputs in %s; report: turf parity --compare %s\n",
                renderer.c_str(), ctx.description.c_str(), grouped(differing).c_str(),
                grouped(kit.fragments).c_str(), maxUlp, r.milliseconds, pipeline.c_str(),
                (kitDir / "gpu").c_str(), kitDir.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "turf-replay: %s\n", e.what());
        return 1;
    }
}
