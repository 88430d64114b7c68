// `turf explain` (lab/explain.h): the walk-through page, one section per step
// of the algorithm, each with the paper's section and the turf function that
// implements it, on a tile baked in memory and the scene rendered by the oracle.
#include "lab/explain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <glm/geometric.hpp>

#include "bake/bake.h"
#include "base/error.h"
#include "base/files.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "base/picture_text.h"
#include "btf/direction_textures.h"
#include "btf/shader_cpu.h"
#include "btf/ycbcr.h"
#include "lab/asset_cache.h"
#include "raster/renderer.h"
#include "scene/frame.h"
#include "truth/ground_truth.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

// An RGB image, top row first.
struct Rgb {
    int w = 0, h = 0;
    std::vector<float> px;
    Rgb(int w_, int h_) : w(w_), h(h_), px(std::size_t(w_) * h_ * 3, 0.0f) {}
    float* at(int x, int y) { return &px[(std::size_t(y) * w + x) * 3]; }
};

void save(const fs::path& dir, const std::string& name, const Rgb& img, float exposure = 1.0f) {
    FloatImage f{img.w, img.h, {"R", "G", "B"}, img.px};
    for (float& v : f.pixels) v *= exposure;
    writePngSrgb(dir / name, f);
}

// Signed values as red (positive) and blue (negative), scaled to the largest.
Rgb signedImage(const float* v, int w, int h) {
    float m = 1e-12f;
    for (int i = 0; i < w * h; ++i) m = std::max(m, std::abs(v[i]));
    Rgb out(w, h);
    for (int i = 0; i < w * h; ++i) {
        float s = v[i] / m;
        float* p = &out.px[std::size_t(i) * 3];
        p[0] = s > 0 ? s : 0;
        p[2] = s < 0 ? -s : 0;
        p[1] = 0.15f * std::abs(s);
    }
    return out;
}

Rgb btfImage(const BtfAsset& a, int m) {
    Rgb out(a.width, a.height);
    const std::size_t T = std::size_t(a.texels());
    std::copy(a.images.begin() + std::ptrdiff_t(m * T * 3),
              a.images.begin() + std::ptrdiff_t((m + 1) * T * 3), out.px.begin());
    return out;
}

// Reconstruction of image m from c luminance coefficients and every chroma
// coefficient the asset has (eq. 4), back to RGB.
Rgb reconstruct(const BtfAsset& a, int m, int c) {
    const int T = a.texels();
    Rgb out(a.width, a.height);
    std::vector<float> ycc(std::size_t(T) * 3);
    for (int ch = 0; ch < 3; ++ch) {
        const ChannelBasis& b = a.channels[ch];
        const int n = ch == 0 ? std::min(c, b.count) : b.count;
        for (int t = 0; t < T; ++t) {
            double v = double(a.mean[std::size_t(t) * 3 + ch]);
            for (int i = 0; i < n; ++i)
                v +=
                    double(b.eigen[std::size_t(i) * T + t]) * double(b.weights[std::size_t(m) * b.count + i]);
            ycc[std::size_t(t) * 3 + ch] = float(v);
        }
    }
    for (int t = 0; t < T; ++t) {
        // The one inverse of btf/ycbcr.h: the shader's own function.
        glm::vec3 rgb = shader::ycbcrToRgb(ycc[t * 3], ycc[t * 3 + 1], ycc[t * 3 + 2]);
        std::copy_n(&rgb.x, 3, &out.px[std::size_t(t) * 3]);
    }
    return out;
}

Rgb mosaic(const std::vector<Rgb>& tiles, int cols, int gap = 2) {
    const int w = tiles[0].w, h = tiles[0].h, rows = int((tiles.size() + cols - 1) / cols);
    Rgb out(cols * (w + gap) - gap, rows * (h + gap) - gap);
    for (float& v : out.px) v = 1.0f;
    for (std::size_t k = 0; k < tiles.size(); ++k) {
        int ox = int(k % cols) * (w + gap), oy = int(k / cols) * (h + gap);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                std::copy_n(&tiles[k].px[(std::size_t(y) * w + x) * 3], 3, out.at(ox + x, oy + y));
    }
    return out;
}

std::string esc(const std::string& s) {
    std::string o;
    for (char c : s) {
        if (c == '<')
            o += "&lt;";
        else if (c == '>')
            o += "&gt;";
        else if (c == '&')
            o += "&amp;";
        else
            o += c;
    }
    return o;
}

std::string img(const std::string& file, const std::string& caption, int width = 256) {
    return "<figure><img src=\"" + file + "\" width=\"" + std::to_string(width) + "\" alt=\"" + esc(caption) +
           "\"><figcaption>" + esc(caption) + "</figcaption></figure>";
}

struct Page {
    std::string body;
    int step = 0;
    void section(const std::string& title, const std::string& paper, const std::string& code,
                 const std::string& text, const std::string& content) {
        ++step;
        body += "<section><h2>" + std::to_string(step) + ". " + esc(title) +
                "</h2><p class=\"refs\">Paper: " + esc(paper) + " &middot; turf: <code>" + esc(code) +
                "</code></p><p>" + text + "</p>" + content + "</section>\n";
    }
};

// The spectrum as an inline SVG line plot, log scale.
std::string spectrumSvg(const BtfAsset& a) {
    const int W = 640, H = 260, L = 50, B = 30;
    double top = 1e-9, bottom = 1e30;
    std::size_t n = 0;
    for (const auto& ch : a.channels)
        for (double s : ch.spectrum)
            if (s > 0)
                top = std::max(top, s), bottom = std::min(bottom, s), n = std::max(n, ch.spectrum.size());
    const double lt = std::log10(top), lb = std::log10(std::max(bottom, top * 1e-6));
    std::ostringstream o;
    o << "<svg width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W << " " << H
      << "\" xmlns=\"http://www.w3.org/2000/svg\"><rect width=\"100%\" height=\"100%\" fill=\"white\"/>";
    o << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - 10 << "\" y2=\"" << H - B
      << "\" stroke=\"black\"/><line x1=\"" << L << "\" y1=\"10\" x2=\"" << L << "\" y2=\"" << H - B
      << "\" stroke=\"black\"/>";
    const char* colors[3] = {"#333", "#1f6fd0", "#d0341f"};
    for (int ch = 0; ch < 3; ++ch) {
        o << "<polyline fill=\"none\" stroke=\"" << colors[ch] << "\" stroke-width=\"1.5\" points=\"";
        const auto& s = a.channels[ch].spectrum;
        for (std::size_t k = 0; k < s.size(); ++k) {
            if (!(s[k] > 0)) continue;
            double x = L + (W - 10 - L) * double(k) / double(std::max<std::size_t>(n - 1, 1));
            double y = 10 + (H - B - 10) * (lt - std::log10(s[k])) / std::max(lt - lb, 1e-9);
            o << x << "," << std::min(y, double(H - B)) << " ";
        }
        o << "\"/><text x=\"" << W - 120 << "\" y=\"" << 24 + 16 * ch << "\" fill=\"" << colors[ch]
          << "\" font-size=\"13\">" << kChannelNames[ch] << " (" << a.channels[ch].count << " kept)</text>";
    }
    o << "<text x=\"" << L << "\" y=\"" << H - 8 << "\" font-size=\"12\">singular value index (0 .. " << n - 1
      << ")</text><text x=\"4\" y=\"20\" font-size=\"12\">log</text></svg>";
    return o.str();
}

// The view set's triangulation in the paraboloid map, one query drawn on it.
std::string triangulationSvg(const DirectionSet& s, glm::vec3 query, const DirectionSample& w) {
    const double S = 180, C = 200;
    auto X = [&](glm::vec2 p) { return C + S * double(p.x); };
    auto Y = [&](glm::vec2 p) { return C - S * double(p.y); };
    std::ostringstream o;
    o << "<svg width=\"400\" height=\"400\" viewBox=\"0 0 400 400\" xmlns=\"http://www.w3.org/2000/svg\">"
         "<rect width=\"100%\" height=\"100%\" fill=\"white\"/><circle cx=\"200\" cy=\"200\" r=\"180\" "
         "fill=\"none\" stroke=\"#bbb\" stroke-dasharray=\"4\"/>";
    for (const auto& t : s.triangles) {
        o << "<polygon fill=\"none\" stroke=\"#999\" stroke-width=\"0.7\" points=\"";
        for (int v : t) o << X(s.points[v]) << "," << Y(s.points[v]) << " ";
        o << "\"/>";
    }
    for (int k = 0; k < 3; ++k) {
        glm::vec2 p = s.points[w.ids[k]];
        o << "<circle cx=\"" << X(p) << "\" cy=\"" << Y(p) << "\" r=\"" << 3 + 9 * w.w[k]
          << "\" fill=\"#1f6fd0\" fill-opacity=\"0.6\"/><text x=\"" << X(p) + 8 << "\" y=\"" << Y(p) - 6
          << "\" font-size=\"12\" fill=\"#1f6fd0\">" << w.ids[k] << ": " << std::round(w.w[k] * 1000) / 1000
          << "</text>";
    }
    for (glm::vec2 p : s.points)
        o << "<circle cx=\"" << X(p) << "\" cy=\"" << Y(p) << "\" r=\"1.8\" fill=\"black\"/>";
    glm::vec2 q = paraboloidPoint(query);
    o << "<circle cx=\"" << X(q) << "\" cy=\"" << Y(q) << "\" r=\"4\" fill=\"#d0341f\"/>"
      << "<text x=\"8\" y=\"392\" font-size=\"12\">dashed: the horizon; red: the query; blue: its three "
         "views</text></svg>";
    return o.str();
}

// The coefficient counts the reconstruction section shows, for an asset that keeps
// `kept` per channel: 4 (the paper's fewest; fewer if the asset has fewer),
// the geometric middle between that and `kept`, and `kept`; ascending, no
// count twice.
std::vector<int> explainCounts(int kept) {
    std::vector<int> c;
    if (kept < 1) return c;
    const int lo = std::min(4, kept);
    c = {lo, int(std::lround(std::sqrt(double(lo) * double(kept)))), kept};
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
}

// The image the YCbCr and reconstruction sections show: the second light,
// a middle view.
int shownImage(const BtfAsset& a) {
    return a.imageIndex(std::min(1, a.lights.size() - 1), std::min(a.views.size() - 1, a.views.size() / 2));
}

// What every section of the walk-through reads: the output folder, the
// bake, its asset, the frame, the page the sections go into.
struct Rendered;

struct Walk {
    const fs::path& dir;
    const BakeConfig& cfg;
    const BtfAsset& a;
    const Frame& frame;
    Page& page;
    int nV, nL;
    int truthSpp;
    void explainTile() const;
    void explainAcquisition() const;
    void explainYcbcr() const;
    void explainSpectrum() const;
    void explainReconstruction() const;
    void explainDirectionsAndPixel(const Rendered& r) const;
    void explainDepth(const Rendered& r) const;
    void explainFrame(const Rendered& r) const;
};

// The oracle's render of the frame, and the grass pixel the trace follows.
struct Rendered {
    const raster::RenderOutput& out;
    int W, H, px, py;
};

// Section: the tile (§3.1, Figure 2).
void Walk::explainTile() const {
    int oblique = 0;
    for (int v = 0; v < nV; ++v)
        if (a.views.directions[v].z < 0.55f) {
            oblique = v;
            break;
        }
    save(dir, "tile_top.png", btfImage(a, a.imageIndex(0, 0)), 3.0f);
    save(dir, "tile_oblique.png", btfImage(a, a.imageIndex(0, oblique)), 3.0f);
    page.section(
        "The tile", "§3.1, Figure 2", "bake/tile.cpp makeTileMesh",
        "A square tile of " + std::to_string(cfg.tile.blades) +
            " procedural blades: cubic Hermite ribbons with random facing, lean, height and colour, "
            "periodic across its edges. Here it is as the bake's own path tracer sees it, from above "
            "and from 60 degrees, with the sun overhead.",
        img("tile_top.png", "from above") + img("tile_oblique.png", "from 60 degrees"));
}

// Section: the acquisition, images over views and lights, and the depth maps (§3.1).
void Walk::explainAcquisition() const {
    std::vector<int> views, lights;
    for (std::size_t r = 0, base = 0; r < a.views.rings.size(); base += a.views.rings[r].count, ++r)
        views.push_back(int(base));
    for (std::size_t r = 0, base = 0; r < a.lights.rings.size(); base += a.lights.rings[r].count, ++r)
        lights.push_back(int(base));
    std::vector<Rgb> grid, depth;
    for (int l : lights)
        for (int v : views) grid.push_back(btfImage(a, a.imageIndex(l, v)));
    for (int v : views) {
        Rgb d(a.width, a.height);
        float maxD = 1e-6f;
        for (int t = 0; t < a.texels(); ++t) maxD = std::max(maxD, a.depth[std::size_t(v) * a.texels() + t]);
        for (int t = 0; t < a.texels(); ++t) {
            float x = a.depth[std::size_t(v) * a.texels() + t];
            float* p = &d.px[std::size_t(t) * 3];
            if (x < 0)
                p[0] = 1, p[1] = 0, p[2] = 0;
            else
                p[0] = p[1] = p[2] = 1.0f - 0.85f * x / maxD;
        }
        depth.push_back(d);
    }
    save(dir, "acquisition.png", mosaic(grid, int(views.size())), 3.0f);
    save(dir, "depth.png", mosaic(depth, int(views.size())));
    // Whether the views shown hold the sentinel: the caption says what red is only where red is.
    std::size_t sentinels = 0;
    for (int v : views)
        for (int t = 0; t < a.texels(); ++t) sentinels += a.depth[std::size_t(v) * a.texels() + t] < 0;
    const std::string sentinelText =
        sentinels > 0 ? "<b>red is the sentinel -1</b> (" + std::to_string(sentinels) +
                            " texels: the ray left the tile's layer within its travel limit without "
                            "meeting a blade or the soil)"
                      : "no texel holds the sentinel -1 here (every ray meets a blade or the soil within its "
                        "travel limit; a texel that did not would be red)";
    page.section(
        "Acquisition", "§3.1, eq. 1", "bake/acquisition.cpp Acquisition::renderView",
        "One image per (light, view) pair: " + std::to_string(nV) + " views x " + std::to_string(nL) +
            " lights of " + std::to_string(a.width) + "x" + std::to_string(a.height) +
            " texels, parallel rays entering the top of the layer at each texel. Columns: the first "
            "view of each ring (0 to 75 degrees); rows: the first light of each ring. Below, each "
            "view's depth map: dark is far, " +
            sentinelText + ".",
        img("acquisition.png", "images over views (columns) x lights (rows)", 720) +
            img("depth.png", sentinels > 0 ? "depth maps; red = -1" : "depth maps (dark is far)", 720));
}

// Section: one image in YCbCr (§3.2).
void Walk::explainYcbcr() const {
    const int m = shownImage(a);
    Rgb rgb = btfImage(a, m);
    std::vector<float> ch[3];
    for (int t = 0; t < a.texels(); ++t) {
        auto y = rgbToYcbcr(rgb.px[t * 3], rgb.px[t * 3 + 1], rgb.px[t * 3 + 2]);
        for (int k = 0; k < 3; ++k) ch[k].push_back(y[k]);
    }
    Rgb yimg(a.width, a.height);
    for (int t = 0; t < a.texels(); ++t) yimg.px[t * 3] = yimg.px[t * 3 + 1] = yimg.px[t * 3 + 2] = ch[0][t];
    save(dir, "y.png", yimg, 4.0f);
    save(dir, "cb.png", signedImage(ch[1].data(), a.width, a.height));
    save(dir, "cr.png", signedImage(ch[2].data(), a.width, a.height));
    page.section("YCbCr", "§3.2", "btf/ycbcr.h rgbToYcbcr",
                 "Each image is split into luminance and two chroma channels (BT.709 weights, linear). Grass "
                 "is green everywhere, so chroma varies little and compresses far better than luminance.",
                 img("y.png", "Y") + img("cb.png", "Cb (red +, blue -)") + img("cr.png", "Cr"));
}

// Section: the PCA spectrum and the first eigen-textures (§3.2).
void Walk::explainSpectrum() const {
    std::string eig;
    for (int k = 0; k < std::min(4, a.channels[0].count); ++k) {
        std::string name = "eigen" + std::to_string(k) + ".png";
        save(dir, name, signedImage(&a.channels[0].eigen[std::size_t(k) * a.texels()], a.width, a.height));
        eig += img(name, "Y eigen-texture " + std::to_string(k), 160);
    }
    char energy[160];
    std::snprintf(energy, sizeof energy,
                  "The kept coefficients hold %.1f %% (Y), %.1f %% (Cb), %.1f %% (Cr) of the variance.",
                  100 * a.channels[0].energy, 100 * a.channels[1].energy, 100 * a.channels[2].energy);
    page.section(
        "PCA: the spectrum and the eigen-textures", "§3.2, eq. 2-4", "bake/pca.cpp computePca",
        "Each channel's images form a matrix F (texels x images); after subtracting the per-texel "
        "mean, its leading singular vectors U are the eigen-textures and F' = U<sup>T</sup>(F - mean) "
        "their weights per image. " +
            std::string(energy),
        spectrumSvg(a) + "<div>" + eig + "</div>");
}

// Section: reconstructions with the luminance counts the asset has (§3.2, eq. 4).
void Walk::explainReconstruction() const {
    const int m = shownImage(a);
    Rgb orig = btfImage(a, m);
    save(dir, "original.png", orig, 3.0f);
    const int kept = a.channels[0].count;
    const std::vector<int> counts = explainCounts(kept);
    std::string row = img("original.png", "original", 180), err, list;
    for (std::size_t k = 0; k < counts.size(); ++k) {
        const int c = counts[k];
        Rgb r = reconstruct(a, m, c);
        Rgb e(a.width, a.height);
        for (std::size_t i = 0; i < e.px.size(); ++i) e.px[i] = std::abs(r.px[i] - orig.px[i]) * 10.0f;
        std::string n = std::to_string(c);
        save(dir, "rec" + n + ".png", r, 3.0f);
        save(dir, "err" + n + ".png", e);
        std::string label = n + " Y coefficients" + (c == kept ? " (all this bake has)" : "");
        row += img("rec" + n + ".png", label, 180);
        err += img("err" + n + ".png", "error x10, " + label, 180);
        list += (k == 0 ? "" : k + 1 == counts.size() ? " and " : ", ") + n;
    }
    std::string why =
        "This bake keeps " + std::to_string(kept) + " luminance coefficients, so the panels show ";
    if (counts.size() == 1)
        why += "only " + list + ", all of them.";
    else
        why += std::to_string(counts.front()) + " (" +
               (counts.front() == 4 ? "the paper's fewest" : "the fewest there are") + ")" +
               (counts.size() == 3 ? ", " + std::to_string(counts[1]) + " (the geometric middle)" : "") +
               " and " + std::to_string(kept) + " (every one it has).";
    page.section("Reconstruction with " + list + " coefficients", "§3.2 eq. 4, §4, Figure 5",
                 "shaders/grass.glsl eigenSum",
                 "The image rebuilt from the first c eigen-textures (chroma with all it has), next to the "
                 "original, with the absolute error ten times brighter. Few coefficients blur the blades. " +
                     why +
                     " The paper's Figure 5 used 4, 40 and 140 for luminance; the paper preset keeps 140.",
                 "<div>" + row + "</div><div>" + err + "</div>");
}

// Sections: the directions step on the traced pixel, and that pixel through every step (§3.3, eq. 5).
void Walk::explainDirectionsAndPixel(const Rendered& r) const {
    auto& out = r.out;
    auto& H = r.H;
    auto& px = r.px;
    auto& py = r.py;
    const glm::vec3 vl = px >= 0 ? raster::capturedInputs(out.fb, out.fb.index(px, H - 1 - py)).viewLocal
                                 : glm::vec3(0.3f, 0.2f, 0.9f);
    DirectionSample w = directionWeights(frame.btf.views, vl);
    page.section("The directions step: three-direction interpolation", "§3.3",
                 "shaders/btf_common.glsl directionWeights",
                 "The view set triangulated in the paraboloid map (x, y)/(1 + z): rings stay round and no "
                 "trigonometry is needed. A fragment's local view direction (red) falls in one triangle; its "
                 "barycentric weights pick and blend three sampled views (blue, sized by weight). Lights are "
                 "done the same way, and the nine (light, view) pairs are blended.",
                 triangulationSvg(a.views, vl, w));
    std::string trace = px >= 0 ? raster::tracePixel(frame, px, py) : "no grass pixel found";
    page.section("One pixel through every step", "§3.3, eq. 5", "raster/trace.cpp (turf trace)",
                 "The whole fragment stage for pixel (" + std::to_string(px) + ", " + std::to_string(py) +
                     ") of the frame below, printed by <code>turf trace</code> from the very functions the "
                     "renderers run; it ends in the bits <code>turf render</code> wrote.",
                 "<pre>" + esc(trace) + "</pre>");
}

// Section: silhouettes and the depth offset (§3.3).
void Walk::explainDepth(const Rendered& r) const {
    auto& out = r.out;
    auto& W = r.W;
    auto& H = r.H;
    Frame flat = frame;
    flat.grass.depthOffset = 0;
    raster::RenderOutput noOffset = raster::renderCpu(flat);
    // Silhouettes: what the proxy draws without the test and not with it.
    Frame solid = frame;
    solid.grass.silhouettes = 0;
    raster::RenderOptions ids;
    ids.coverage = true;
    raster::RenderOutput noSilhouettes = raster::renderCpu(solid, ids);
    Rgb mask(W, H), offs(W, H);
    float maxOff = 1e-9f;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            std::size_t i = out.fb.index(x, H - 1 - y);
            maxOff = std::max(maxOff, std::abs(out.fb.depth[i] - noOffset.fb.depth[i]));
        }
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            std::size_t i = out.fb.index(x, H - 1 - y);
            int d = out.coverage.draw[i];
            float* p = mask.at(x, y);
            bool discarded = d < 0 && noSilhouettes.coverage.draw[i] == raster::grassDrawIndex(frame);
            bool sky = d < 0 && !discarded;
            // Fractional coverage: a pixel drawn at its share (alpha below 1).
            const float alpha = out.fb.color[i].w;
            bool partial = !discarded && !sky && alpha > 0.0f && alpha < 1.0f;
            p[0] = discarded ? 1.0f : partial ? 1.0f : sky ? 0.8f : 0.1f;
            p[1] = discarded ? 0.2f : partial ? 0.85f : sky ? 0.85f : 0.35f;
            p[2] = discarded ? 0.1f : partial ? 0.2f : sky ? 0.95f : 0.1f;
            float o = std::abs(out.fb.depth[i] - noOffset.fb.depth[i]) / maxOff;
            offs.at(x, y)[0] = offs.at(x, y)[1] = offs.at(x, y)[2] = std::sqrt(o);
        }
    save(dir, "silhouettes.png", mask);
    save(dir, "depth_offset.png", offs);
    page.section(
        "The depth step: silhouettes and the depth offset", "§3.3",
        "shaders/grass.glsl layerExit, layerEnd, layerWalls, reachDepth, reachFootprint, "
        "depthCoverage, "
        "pathShare, "
        "offsetDepth",
        "A view ray may leave the blade layer: through the curved layer's top (grass.glsl layerExit: "
        "only past a convex crest, seen grazing) or through the field's end (layerEnd: the terrain's "
        "edge ends the layer). Before it leaves it gets only so deep below the top (reachDepth), and a "
        "depth-map sample is reached when the blade it met lies no deeper; a ray that skims the top "
        "for longer than the sampled one meets more, so the share reached grows with its path "
        "(depthCoverage). The paper (effects.coverage \"discard\") discards the proxy's fragment where the "
        "coverage is under half, and what lies behind shows: the crest's ragged edge against the sky, and "
        "the far end of a field where its blades end, below the proxy's top. Flat ground inside the field "
        "never discards. With fractional coverage, turf's default, such a fragment is drawn in a second "
        "pass at the share of its samples reached (yellow), over what lies behind (grass_additions.glsl "
        "coverageOver), and only one that reaches none is gone (orange); that share is the mean over four "
        "sub-rays across the pixel, each reaching as "
        "much deeper or less deep as it lies sideways of the centre (grass.glsl reachFootprint), since "
        "at a crest's outline one pixel spans rays from above the top to the soil; and a long skimming "
        "path meets what its own texels hold over its first length only, what the tile holds over the "
        "rest (grass.glsl pathShare, from the depth maps' share table). The second pass draws only the "
        "proxy's triangles where some pixel may be partial (scene/effect_plan.cpp triangleMayHoldPartial): "
        "the others' fragments would all come out whole. "
        "Everywhere else the fragment's "
        "depth moves back along the view ray by the depth-map distance (brighter: moved further).",
        img("silhouettes.png",
            "orange: cut by the silhouette test; yellow: drawn at its share (fractional coverage)", 480) +
            img("depth_offset.png", "depth offset (square root of the change)", 480));
}

// Sections: external occlusion, shadows, and the frame beside its ground truth (§3.3, §4).
void Walk::explainFrame(const Rendered& r) const {
    auto& out = r.out;
    auto& W = r.W;
    auto& H = r.H;
    FloatImage full = raster::toImage(out.fb);
    writePngSrgb(dir / "frame.png", full);
    std::string crop = "<p>(The scene has no occluders.)</p>";
    if (!frame.geometry.occluders.empty()) {
        glm::vec3 c(0);
        for (glm::vec3 p : frame.geometry.occluders[0].positions) c += p;
        c /= float(frame.geometry.occluders[0].positions.size());
        glm::vec4 clip = frame.grass.viewProj * glm::vec4(c, 1.0f);
        // Clamped as floats before the conversion: an occluder behind
        // the camera (w <= 0) would put its centre anywhere, NaN included.
        const float px = clip.w > 0 ? (clip.x / clip.w * 0.5f + 0.5f) * float(W) : 0.0f,
                    py = clip.w > 0 ? (0.5f - clip.y / clip.w * 0.5f) * float(H) : 0.0f;
        const int cx = px >= 0.0f ? int(std::min(px, float(W - 1))) : 0,
                  cy = py >= 0.0f ? int(std::min(py, float(H - 1))) : 0;
        const int R = 40;
        Rgb z(2 * R, 2 * R);
        for (int y = 0; y < 2 * R; ++y)
            for (int x = 0; x < 2 * R; ++x) {
                int sx = std::clamp(cx - R + x, 0, W - 1), sy = std::clamp(cy - R + y, 0, H - 1);
                std::copy_n(&full.pixels[(std::size_t(sy) * W + sx) * 4], 3, z.at(x, y));
            }
        save(dir, "occluder.png", z);
        crop = img("occluder.png", "blades in front of the first occluder (4x)", 320);
    }
    page.section(
        "External occlusion", "§3.3, Figure 4", "raster/renderer.cpp renderCpu (draw order)",
        "Occluders are drawn first; the grass then writes its offset depth, so blades whose depth-map "
        "distance puts them in front of a rock cover it, and the rock covers the rest.",
        crop);
    // Shadows: the sun's shadow map, and where the frame loses sun to it.
    {
        Frame unshadowed = frame;
        unshadowed.effects.shadows = unshadowed.effects.grassShadows = false;
        refreshShadow(unshadowed);
        const raster::RenderOutput lit = raster::renderCpu(unshadowed);
        std::string body;
        const raster::ShadowMap& sm = out.shadowMap;
        if (sm.size > 1) {
            // The map, nearest caster dark, no caster white; at most 480 texels a side.
            const int step = std::max(1, sm.size / 480), n = sm.size / step;
            float lo = 1.0f, hi = 0.0f;
            for (float d : sm.depth) {
                lo = std::min(lo, d);
                if (d < 1.0f) hi = std::max(hi, d);
            }
            Rgb map(n, n);
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const float d = sm.depth[std::size_t(sm.size - 1 - y * step) * sm.size + x * step];
                    const float v = d >= 1.0f ? 1.0f : 0.1f + 0.7f * (d - lo) / std::max(1e-6f, hi - lo);
                    map.at(x, y)[0] = map.at(x, y)[1] = map.at(x, y)[2] = v;
                }
            save(dir, "shadow_map.png", map);
            body +=
                img("shadow_map.png",
                    "the sun's shadow map (" + std::to_string(sm.size) + "^2): the casters seen from the sun",
                    320);
        }
        Rgb lost(W, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = out.fb.index(x, H - 1 - y);
                const float a = lit.fb.color[i].y, b = out.fb.color[i].y;
                const float f = a > 0.0f ? std::clamp(1.0f - b / a, 0.0f, 1.0f) : 0.0f;
                float* q = lost.at(x, y);
                q[0] = 0.1f + 0.9f * f;
                q[1] = 0.1f + 0.4f * f;
                q[2] = 0.15f;
            }
        save(dir, "shadows.png", lost);
        body += img("shadows.png", "the light the shadows take (brighter: more)", 480);
        page.section(
            "The sun step: shadows", "§5 (future work); docs/design.md §5",
            "shaders/sun.glsl sunVisibility; grass_additions.glsl grassSun, bladeTransmittance",
            "The BTF knows nothing of the rocks, so a rock's shadow is drawn at run time: a depth-only "
            "pass from the sun (the same rasterizer) records the nearest caster, and each grass "
            "fragment looks itself up there at the point where its view ray meets the blades, through "
            "a fixed 4 x 4 filter. In shadow a fragment keeps the sky's part alone, which the bake "
            "stores beside the images. The part of a rock inside the blade layer is shaded by the "
            "blades: the depth maps, looked up along the sun as if it were a view, say how many sun "
            "rays reach it. " +
                esc(frame.effects.summary()),
            body);
    }
    // The ground truth: the same scene with every blade ray-traced.
    TruthOptions topt;
    topt.samplesPerPixel = truthSpp;
    topt.progress = false;
    TruthStats tst;
    std::printf("explain: tracing the ground truth (%d paths per pixel)\n", truthSpp);
    std::fflush(stdout);
    FloatImage truth = renderGroundTruth(frame, cfg, topt, &tst);
    writePngSrgb(dir / "truth.png", truth);
    ImageError err = compareImages(full, truth);
    char numbers[512];
    std::snprintf(numbers, sizeof numbers,
                  "<p>%s</p><p>The truth planted %llu blades (%llu triangles) in %.1f s and traced them in "
                  "%.1f s; the BTF frame took %.0f ms. Against the truth: RMSE %.4f, PSNR %.1f dB, SSIM "
                  "%.3f.</p>",
                  esc(frame.effects.summary()).c_str(), (unsigned long long)tst.blades,
                  (unsigned long long)tst.triangles, tst.buildSeconds, tst.traceSeconds, out.milliseconds,
                  err.rmse, err.psnr, err.ssim);
    page.section(
        "The frame and the ground truth", "§4, Figure 1; docs/design.md §6",
        "turf render / turf demo; truth/ground_truth.cpp renderGroundTruth",
        "The whole frame from the CPU oracle (the GL back end gives the same bits on every pixel of "
        "an unclipped triangle: <code>turf parity</code>), beside the ground truth: the same scene "
        "ray-traced by the bake's own path tracer with every blade of the field planted on the terrain. "
        "The BTF costs the same whatever the tile holds; the truth's cost grows with the blades "
        "(<code>turf study</code> measures both).",
        img("frame.png", "the frame (BTF, CPU oracle)", 480) +
            img("truth.png",
                "the ground truth (full geometry, " + std::to_string(truthSpp) + " paths per pixel)", 480) +
            numbers);
}

}  // namespace

int runExplain(const std::string& scenePath, const std::string& preset, const fs::path& dir, int truthSpp) {
    BakeConfig cfg = presetConfig(preset);
    if (truthSpp < 1 || truthSpp > 1 << 16)
        throw InputError("--spp", std::to_string(truthSpp), "give 1 to 65536 paths per pixel");
    Scene scene = scenePath.empty() ? defaultScene() : readScene(scenePath);
    fs::create_directories(dir);
    cfg.storeImages = true;
    std::printf("explain: preset %s with its images (baked once into the cache)\n", preset.c_str());
    std::fflush(stdout);
    BtfAsset a = cachedBake(cfg, "explain-" + preset, "preset \"" + preset + "\" with its images");
    scene.camera.width = std::min(scene.camera.width, 960);
    scene.camera.height = std::min(scene.camera.height, 540);
    Frame frame = prepareFrame(scene, a);
    const int nV = a.views.size(), nL = a.lights.size();
    Page page;

    const Walk walk{dir, cfg, a, frame, page, nV, nL, truthSpp};
    walk.explainTile();
    walk.explainAcquisition();
    walk.explainYcbcr();
    walk.explainSpectrum();
    walk.explainReconstruction();
    // The frame, rendered once by the oracle, and a grass pixel to trace.
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    raster::RenderOutput out = raster::renderCpu(frame, opt);
    const int W = out.fb.width, H = out.fb.height;
    int px = -1, py = -1;
    for (int y = H * 3 / 4; y > 0 && px < 0; y -= 7)
        for (int x = W / 3; x < W && px < 0; x += 11)
            if (out.coverage.draw[out.fb.index(x, H - 1 - y)] == raster::grassDrawIndex(frame))
                px = x, py = y;
    const Rendered r{out, W, H, px, py};
    walk.explainDirectionsAndPixel(r);
    walk.explainDepth(r);
    walk.explainFrame(r);

    std::string html = R"(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>turf: the algorithm, step by step</title>
<style>
body { font-family: sans-serif; max-width: 1000px; margin: 2em auto; line-height: 1.45; color: #222; }
figure { display: inline-block; margin: 0 12px 12px 0; vertical-align: top; }
figure img { image-rendering: pixelated; border: 1px solid #ccc; }
figcaption { font-size: 12px; color: #555; }
.refs { font-size: 13px; color: #666; }
pre { background: #f6f6f6; padding: 10px; font-size: 11px; overflow-x: auto; }
section { border-top: 1px solid #ddd; padding-top: 0.5em; }
</style>
<script>
window.turfErrors = 0;
window.addEventListener('error', function () { window.turfErrors++; });
window.addEventListener('load', function () {
  var imgs = Array.prototype.slice.call(document.images);
  var broken = imgs.filter(function (i) { return !i.complete || i.naturalWidth === 0; }).length;
  document.body.setAttribute('data-check', 'images ' + imgs.length + ' broken ' + broken + ' errors ' + window.turfErrors);
});
</script></head><body>
<h1>Real-time grass with a BTF, step by step</h1>
<p>Shah, Kontkanen and Pattanaik, <i>Real-time Rendering of Realistic-looking Grass</i> (GRAPHITE 2005),
on real data from turf: the )" +
                       preset + R"( preset and )" + esc(scenePath.empty() ? "the default scene" : scenePath) +
                       R"(. Every picture on this page was made by turf itself.</p>
)" + page.body + "</body></html>\n";
    writeFileAtomic(dir / "index.html", html);
    std::printf("wrote %s\n", (fs::absolute(dir) / "index.html").c_str());
    return 0;
}

}  // namespace turf
