#include "app/study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "bake/bake.h"
#include "btf/files.h"
#include "btf/float_image.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "raster/renderer.h"
#include "scene/frame.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

struct Row {
    std::string scene, knob, value;
    int coefY = 0, coefC = 0, seams = 1;
    double cpuMs = 0, glMs = -1, memoryMiB = 0, rmse = 0, psnr = 0;
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

OIIO::ImageBuf toBuf(const raster::Framebuffer& fb) {
    FloatImage img = raster::toImage(fb);
    OIIO::ImageSpec spec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    std::vector<float> rgb(std::size_t(img.width) * img.height * 3);
    for (std::size_t p = 0; p < rgb.size() / 3; ++p)
        for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = img.pixels[p * 4 + c];
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    return buf;
}

// Bytes of the textures a renderer needs for these counts (eigen-textures
// and weights of each channel, the mean, the depth maps).
double memoryMiB(const BtfAsset& a, int cy, int cc) {
    double T = a.texels(), M = a.numImages();
    double floats = T * 4 + T * a.views.size() + (T + M) * (cy + 2.0 * cc);
    return floats * 4 / (1024.0 * 1024.0);
}

}  // namespace

int runStudy(bool quick, const fs::path& dir, int repeats, std::vector<std::string> scenes) {
    fs::create_directories(dir);
    // One bake with every coefficient the renderers can take, so that "all"
    // is the uncompressed BTF (a full-rank PCA reproduces F exactly).
    BakeConfig cfg = presetConfig("test");
    if (!quick) {
        cfg.width = cfg.height = 64;
        cfg.samplesPerTexel = 2;
    }
    const int all =
        std::min(256, std::min(cfg.width * cfg.height, makeDirectionSet(cfg.viewRings).size() *
                                                           makeDirectionSet(cfg.lightRings).size()));
    cfg.coefficients = {all, std::min(6, all), std::min(6, all)};
    std::printf("study: baking the %s tile with %d luminance coefficients (all)\n", quick ? "test" : "64x64",
                all);
    BtfAsset asset = bakeInMemory(cfg);
    const int reps = repeats > 0 ? repeats : quick ? 3 : 5;
    if (scenes.empty()) scenes = {"flat_top", "crest", "occluders"};
    std::vector<Row> rows;
    std::string why;
    const bool gl = gpu::GlContext::available(&why);
    std::unique_ptr<gpu::GlContext> ctx;
    for (const std::string& name : scenes) {
        Scene s = readScene(fs::path(TURF_SOURCE_DIR) / "tests" / "scenes" / (name + ".json"));
        if (!quick) s.camera.width *= 2, s.camera.height *= 2;
        Frame base = prepareFrame(s, asset);
        base.grass.coefY = all;
        base.grass.coefCb = base.grass.coefCr = cfg.coefficients[1];
        OIIO::ImageBuf reference = toBuf(raster::renderCpu(base).fb);
        if (gl && !ctx) ctx = std::make_unique<gpu::GlContext>(s.camera.width, s.camera.height, false);
        std::vector<Row> plan;
        for (int c : {1, 2, 4, 8, 16, 40, 80, 140, all})
            if (c <= all)
                plan.push_back(
                    {name, "luma", c == all ? "all" : std::to_string(c), c, cfg.coefficients[1], 1});
        for (int c : {1, 2, 6}) plan.push_back({name, "chroma", std::to_string(c), all, c, 1});
        plan.push_back({name, "seam_blending", "off", all, cfg.coefficients[1], 0});
        for (Row r : plan) {
            Frame f = base;
            f.grass.coefY = f.backstop.coefY = r.coefY;
            f.grass.coefCb = f.grass.coefCr = f.backstop.coefCb = f.backstop.coefCr = r.coefC;
            f.grass.seamBlending = f.backstop.seamBlending = r.seams;
            std::vector<double> t;
            raster::RenderOutput out = raster::renderCpu(f);
            for (int k = 0; k < reps; ++k) t.push_back(raster::renderCpu(f).milliseconds);
            r.cpuMs = median(t);
            if (gl) {
                gpu::GlRenderer renderer(f);
                renderer.render(false);
                std::vector<double> g;
                for (int k = 0; k < reps; ++k) g.push_back(renderer.render(false).milliseconds);
                r.glMs = median(g);
            }
            OIIO::ImageBuf img = toBuf(out.fb);
            auto cmp = OIIO::ImageBufAlgo::compare(img, reference, 1e-6f, 1e-6f);
            r.rmse = cmp.rms_error;
            r.psnr = cmp.PSNR;
            r.memoryMiB = memoryMiB(asset, r.coefY, r.coefC);
            rows.push_back(r);
            std::printf("  %-10s %-14s %-4s  cpu %7.1f ms  gl %7.1f ms  %6.2f MiB  rmse %.3g  psnr %.1f\n",
                        r.scene.c_str(), r.knob.c_str(), r.value.c_str(), r.cpuMs, r.glMs, r.memoryMiB,
                        r.rmse, r.psnr);
        }
    }
    std::ostringstream csv, md;
    csv << "scene,knob,value,luma_coefficients,chroma_coefficients,seam_blending,cpu_ms,gl_ms,memory_mib,"
           "rmse_vs_uncompressed,psnr_vs_uncompressed\n";
    md << "| scene | knob | value | CPU ms | GL ms | memory MiB | RMSE vs uncompressed | PSNR dB |\n"
          "|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
        char line[512];
        std::snprintf(line, sizeof line, "%s,%s,%s,%d,%d,%d,%.3f,%.3f,%.4f,%.6g,%.3f\n", r.scene.c_str(),
                      r.knob.c_str(), r.value.c_str(), r.coefY, r.coefC, r.seams, r.cpuMs, r.glMs,
                      r.memoryMiB, r.rmse, r.psnr);
        csv << line;
        std::snprintf(
            line, sizeof line, "| %s | %s | %s | %.1f | %s | %.2f | %.4g | %s |\n", r.scene.c_str(),
            r.knob.c_str(), r.value.c_str(), r.cpuMs,
            r.glMs >= 0 ? std::to_string(int(r.glMs + 0.5)).c_str() : "-", r.memoryMiB, r.rmse,
            std::isfinite(r.psnr) ? std::to_string(int(r.psnr * 10) / 10.0).substr(0, 5).c_str() : "exact");
        md << line;
    }
    writeFileAtomic(dir / "study.csv", csv.str());
    writeFileAtomic(dir / "study.md", md.str());
    std::printf("wrote %s and %s\n", (dir / "study.csv").c_str(), (dir / "study.md").c_str());
    return 0;
}

}  // namespace turf
