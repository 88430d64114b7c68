#include "lab/parity.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>

#include "base/files.h"
#include "base/float_image.h"
#include "base/picture_text.h"
#include "gpu/gl_context.h"
#include "gpu/gl_renderer.h"
#include "raster/renderer.h"

namespace turf {

namespace fs = std::filesystem;

std::uint32_t ulpDistance(float a, float b) {
    if (std::isnan(a) && std::isnan(b)) return 0;
    if (std::isnan(a) || std::isnan(b)) return 0xFFFFFFFFu;
    auto key = [](float f) {
        std::int64_t i = std::bit_cast<std::int32_t>(f);
        return i < 0 ? std::int64_t(0x80000000LL) - i : std::int64_t(0x80000000LL) + i;
    };
    std::int64_t d = key(a) - key(b);
    d = d < 0 ? -d : d;
    return std::uint32_t(std::min<std::int64_t>(d, 0xFFFFFFFFLL));
}

namespace {

int bucket(std::uint32_t ulp) {
    if (ulp == 0) return 0;
    if (ulp == 1) return 1;
    if (ulp < 4) return 2;
    if (ulp < 16) return 3;
    if (ulp < 256) return 4;
    return 5;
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

}  // namespace

ParityReport runParity(const Frame& frame, const fs::path& dir) {
    ParityReport r;
    const int W = frame.scene.camera.width, H = frame.scene.camera.height;
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    raster::RenderOutput cpu = raster::renderCpu(frame, opt);
    r.cpuMs = cpu.milliseconds;

    gpu::GlContext ctx(W, H);
    r.renderer = ctx.renderer();
    r.context = ctx.description();
    gpu::GlRenderer gl(frame);
    gpu::GlImage img = gl.render();
    r.glMs = img.milliseconds;

    // 1. Fragment replay: the oracle's grass inputs through the GL fragment
    //    stage.
    const std::size_t N = std::size_t(W) * H;
    std::vector<glm::vec3> replayHeat(N, kNotReplayed);
    {
        const int drawId = raster::grassDrawIndex(frame);
        gpu::ReplayOutput rep = gl.replay(cpu.fb.capture, W, H, cpu.shadowMap.depth, cpu.shadowMap.size,
                                             &cpu.captureUniforms);
        for (std::size_t i = 0; i < N; ++i) {
            if (cpu.coverage.draw[i] != drawId) continue;
            const shader::GrassFragment o =
                raster::shadeGrass(frame, cpu.shadowMap, cpu.captureUniforms, raster::capturedInputs(cpu.fb, i));
            std::uint32_t worst = o.keep == bool(rep.keep[i]) ? 0 : 0xFFFFFFFFu;
            for (int k = 0; k < 4; ++k) worst = std::max(worst, ulpDistance(o.color[k], rep.color[i][k]));
            worst = std::max(worst, ulpDistance(o.depth, rep.depth[i]));
            ++r.replayPixels;
            r.replayDiffering += worst != 0;
            r.replayMaxUlp = std::max(r.replayMaxUlp, worst);
            r.replayUlpHistogram[bucket(worst)]++;
            replayHeat[i] = heat(bucket(worst));
        }
    }

    // 2. Whole pipeline.
    std::vector<glm::vec3> pipeHeat(N, glm::vec3(0));
    std::vector<double> colorErrors;
    for (std::size_t i = 0; i < N; ++i) {
        ++r.pixels;
        glm::vec4 a = cpu.fb.color[i], b = img.color[i];
        bool cov = cpu.fb.depth[i] < 1.0f, covGl = img.depth[i] < 1.0f;
        double err = 0;
        std::uint32_t ulp = 0;
        for (int k = 0; k < 3; ++k) {
            err = std::max(err, double(std::abs(a[k] - b[k])));
            ulp = std::max(ulp, ulpDistance(a[k], b[k]));
        }
        double derr = std::abs(double(cpu.fb.depth[i]) - double(img.depth[i]));
        bool differs = cov != covGl || ulp != 0 || cpu.fb.depth[i] != img.depth[i];
        r.coveredPixels += cov;
        r.comparedPixels += cov && !cpu.coverage.clipped[i];
        r.coverageDiffering += cov != covGl;
        r.colorDiffering += ulp != 0;
        r.depthDiffering += cpu.fb.depth[i] != img.depth[i];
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
    if (!colorErrors.empty()) {
        std::size_t k = std::size_t(0.999 * double(colorErrors.size() - 1));
        std::nth_element(colorErrors.begin(), colorErrors.begin() + std::ptrdiff_t(k), colorErrors.end());
        r.p999ColorError = colorErrors[k];
    }
    if (!dir.empty()) {
        fs::create_directories(dir);
        writeHeatmap(dir / "replay_ulp.png", W, H, replayHeat, "ULP, GL against the oracle:",
                     {{kNotReplayed, "not grass"},
                      {heat(0), "0"},
                      {heat(1), "1"},
                      {heat(2), "2-3"},
                      {heat(3), "4-15"},
                      {heat(4), "16-255"},
                      {heat(5), ">=256"}});
        writeHeatmap(dir / "pipeline_diff.png", W, H, pipeHeat, "pixels, GL against the oracle:",
                     {{glm::vec3(0), "same bits"},
                      {kClipped, "clipped triangle"},
                      {kEdge, "triangle edge"},
                      {kOther, "other"}});
        writeFileAtomic(dir / "summary.json", r.toJson().dump(2) + "\n");
    }
    return r;
}

nlohmann::json ParityReport::toJson() const {
    return {{"renderer", renderer},
            {"context", context},
            {"replay",
             {{"pixels", replayPixels},
              {"differing", replayDiffering},
              {"max_ulp", replayMaxUlp},
              {"ulp_histogram",
               {{"0", replayUlpHistogram[0]},
                {"1", replayUlpHistogram[1]},
                {"2-3", replayUlpHistogram[2]},
                {"4-15", replayUlpHistogram[3]},
                {"16-255", replayUlpHistogram[4]},
                {">=256", replayUlpHistogram[5]}}}}},
            {"pipeline",
             {{"pixels", pixels},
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
              {"max_depth_error", maxDepthError}}},
            {"cpu_ms", cpuMs},
            {"gl_ms", glMs}};
}

std::string ParityReport::summary() const {
    char buf[768];
    std::snprintf(
        buf, sizeof buf,
        "parity on %s: replay %llu/%llu pixels differ (max %u ULP); pipeline %llu coverage, %llu colour, "
        "%llu depth of %llu pixels differ (%llu clipped, %llu edge, %llu other; max colour error %.3g, "
        "99.9th %.3g); %llu of %llu covered pixels on unclipped triangles (%.0f %%) compared to the bit",
        renderer.c_str(), (unsigned long long)replayDiffering, (unsigned long long)replayPixels, replayMaxUlp,
        (unsigned long long)coverageDiffering, (unsigned long long)colorDiffering,
        (unsigned long long)depthDiffering, (unsigned long long)pixels, (unsigned long long)differingClipped,
        (unsigned long long)differingEdge, (unsigned long long)differingOther, maxColorError, p999ColorError,
        (unsigned long long)comparedPixels, (unsigned long long)coveredPixels,
        coveredPixels ? 100.0 * double(comparedPixels) / double(coveredPixels) : 0.0);
    return buf;
}

}  // namespace turf
