#include "lab/budget.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "bake/bake.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"
#include "base/denormals.h"
#include "base/error.h"
#include "base/files.h"
#include "base/image_metrics.h"
#include "base/keyed_random.h"
#include "lab/gnuplot.h"
#include "lab/scene_library.h"
#include "lab/study.h"
#include "lab/uncompressed.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "scene/frame.h"
#include "scene/render_knobs.h"
#include "truth/ground_truth.h"
#include "truth/tile_truth.h"

namespace turf {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
namespace sh = turf::shader;
using Pixels = std::vector<glm::vec3>;  // one colour per grass pixel of the chain

// The budget's bake: the study's (studyBaseConfig: its tile and 23 x 9
// directions, so every coefficient fits the shader and the uncompressed BTF
// renders exactly), with its images and every coefficient, seeded.
BakeConfig budgetBake(bool quick, std::uint64_t seed, bool turned) {
    BakeConfig c = studyBaseConfig(quick);
    c.name = "budget";
    c.seed = seed;
    c.turnedContext = turned;
    const int M = makeDirectionSet(c.viewRings).size() * makeDirectionSet(c.lightRings).size();
    const int all = std::min({kShaderMaxCoefficients, c.width * c.height, M});
    c.coefficients = {all, all, all};
    c.storeImages = true;
    return c;
}

// The render-side knobs of docs/design.md §1.4, the budget's second table.
struct NamedKnobs {
    const char* name;
    RenderKnobs knobs;
};
const NamedKnobs kRenderKnobs[] = {
    {"parallax", {.pyramid = Toggle::Off, .parallax = true, .samples = 1}},
    {"pyramid", {.pyramid = Toggle::On, .parallax = false, .samples = 1}},
    {"pyramid + parallax", {.pyramid = Toggle::On, .parallax = true, .samples = 1}},
    {"pyramid + parallax + 16 samples", {.pyramid = Toggle::On, .parallax = true, .samples = 16}},
    // Fractional coverage (docs/design.md §1.4): the edge band's term.
    {"fractional", {.pyramid = Toggle::Off, .parallax = false, .samples = 1, .coverage = "fractional"}},
    {"pyramid + parallax + fractional",
     {.pyramid = Toggle::On, .parallax = true, .samples = 1, .coverage = "fractional"}}};

double rmse(const Pixels& a, const Pixels& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        for (int c = 0; c < 3; ++c) s += double(a[i][c] - b[i][c]) * double(a[i][c] - b[i][c]);
    return a.empty() ? 0.0 : std::sqrt(s / (3.0 * double(a.size())));
}

Pixels mean(const Pixels& a, const Pixels& b) {
    Pixels m(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) m[i] = 0.5f * (a[i] + b[i]);
    return m;
}

// What remains of a measured RMSE once independent noise is taken out.
double withoutNoise(double measured, std::initializer_list<double> noise) {
    double v = measured * measured;
    for (double n : noise) v -= n * n;
    return std::sqrt(std::max(0.0, v));
}

// Bins of the angle from the nearest tile axis, degrees: the profile of the
// line along the axes, each bin's mean luminance relative to the last bin's.
constexpr double kAxisBins[] = {0, 0.25, 0.5, 1, 2, 4, 8};
constexpr int kAxisBinCount = 6;

struct AxisProfile {
    std::array<std::size_t, kAxisBinCount> pixels{};
    std::array<double, kAxisBinCount> relative{};  // mean luminance / the 4-8 degree bin's, minus 1
};

AxisProfile axisProfile(const Pixels& img, const std::vector<double>& fromAxis) {
    std::array<double, kAxisBinCount> sum{};
    AxisProfile p;
    for (std::size_t i = 0; i < img.size(); ++i)
        for (int k = 0; k < kAxisBinCount; ++k)
            if (fromAxis[i] >= kAxisBins[k] && fromAxis[i] < kAxisBins[k + 1]) {
                sum[k] += 0.2126 * double(img[i].x) + 0.7152 * double(img[i].y) + 0.0722 * double(img[i].z);
                ++p.pixels[k];
            }
    const double ref = p.pixels.back() ? sum.back() / double(p.pixels.back()) : 0.0;
    for (int k = 0; k < kAxisBinCount; ++k)
        p.relative[k] = p.pixels[k] && ref > 0 ? sum[k] / double(p.pixels[k]) / ref - 1.0 : std::nan("");
    return p;
}

std::string fmt(const char* f, double v) {
    char b[32];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

struct SceneBudget {
    std::string scene;
    std::size_t pixels = 0;
    // Noise of the images the terms compare (per image, RMS).
    double truthNoise = 0, bakeNoise = 0, bakeNoiseUncompressed = 0, sampledTruthNoise = 0,
           exactTruthNoise = 0;
    double pcaNoise = 0, pcaSys = 0;  // the PCA step's bake noise, and the step without it
    // The BTF against the tile truth at its own samples and texels: noise
    // alone if the two agree (the registration check), and its noise.
    double consistency = 0, consistencySys = 0, texelTruthNoise = 0;
    // The largest correlation between two terms' error images (the terms
    // add up in quadrature only where these are near zero).
    double worstCorrelation = 0;
    std::string worstPair;
    // Measured RMSE of each step, and with the noise removed.
    double pca = 0, directions = 0, texels = 0, proxy = 0, total = 0;
    double directionsSys = 0, texelsSys = 0, proxySys = 0, totalSys = 0;
    double iou = 0, coverageDifference = 0;
    // The whole frame against the truth, the edge band and the interior
    // apart (base/image_metrics.h compareEdgeBand), and the frame's RMSE.
    EdgeBandError edges;
    double frameRmse = 0, frameSsim = 0;
    // The line along the tile axes: luminance against the angle of the
    // local view azimuth from the nearest tile axis, in the render, the
    // exact tile truth and the truth.
    AxisProfile axisRender, axisTile, axisTruth;
    // What repeats with the tile (base/image_metrics.h tilePeriodicity: F of
    // the luminance grouped by where a pixel lies in its cell; about 1:
    // nothing), in the render and the truth; and the band along the cells'
    // edges (within a blade's reach of one, where a neighbour's blades lean
    // over and a turned cell's seam lies) against the rest, render against
    // truth.
    TilePeriodicity periodicRender, periodicTruth;
    std::size_t seamPixels = 0;
    double seamRmse = 0, awayFromSeamRmse = 0;
    // The render knobs closer to the truth (kRenderKnobs), each with the
    // same bake, pixels and truth: the total, and the texel term (the
    // uncompressed BTF rendered so against the sampled tile truth, the
    // pixel's footprint through the nine sampled pairs).
    std::vector<double> knobTotal, knobTexels;
    double seconds = 0;
    double budget() const {
        return std::sqrt(pcaSys * pcaSys + directionsSys * directionsSys + texelsSys * texelsSys +
                         proxySys * proxySys + bakeNoise * bakeNoise + truthNoise * truthNoise);
    }
    double budgetSys() const {
        return std::sqrt(pcaSys * pcaSys + directionsSys * directionsSys + texelsSys * texelsSys +
                         proxySys * proxySys);
    }
    std::string dominant() const {
        const std::pair<double, const char*> t[] = {{pcaSys, "PCA truncation"},
                                                    {texelsSys, "texel resolution"},
                                                    {directionsSys, "direction sampling"},
                                                    {proxySys, "proxy approximation"}};
        return std::max_element(std::begin(t), std::end(t))->second;
    }
};

// The grass pixels of a render (window rows from the bottom, as the
// framebuffer) and their tile-truth inputs, with uv derivatives from the
// neighbouring grass pixels (central where both are grass, else one-sided).
struct GrassPixels {
    std::vector<std::size_t> index;
    std::vector<TilePixel> exact;    // the exact local directions
    std::vector<TilePixel> sampled;  // the same pixels through the BTF's nine sampled pairs
};

GrassPixels grassPixels(const Frame& f, const raster::RenderOutput& r) {
    const int W = r.fb.width, H = r.fb.height, grass = raster::grassDrawIndex(f);
    auto isGrass = [&](int x, int y) {
        return x >= 0 && y >= 0 && x < W && y < H && r.coverage.draw[r.fb.index(x, y)] == grass;
    };
    auto uvAt = [&](int x, int y) { return raster::capturedInputs(r.fb, r.fb.index(x, y)).uv; };
    auto derivative = [&](int x, int y, int dx, int dy) {
        const bool fwd = isGrass(x + dx, y + dy), back = isGrass(x - dx, y - dy);
        if (fwd && back) return (uvAt(x + dx, y + dy) - uvAt(x - dx, y - dy)) * 0.5f;
        if (fwd) return uvAt(x + dx, y + dy) - uvAt(x, y);
        if (back) return uvAt(x, y) - uvAt(x - dx, y - dy);
        return glm::vec2(0);
    };
    GrassPixels g;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!isGrass(x, y)) continue;
            const shader::GrassInputs in = raster::capturedInputs(r.fb, r.fb.index(x, y));
            // The tile truths trace the tile itself: the cell's point and
            // directions in the tile's frame (aperiodic tiling), the
            // derivatives turned alike (grass_additions.glsl inCellFrame).
            const sh::TileCell cell = sh::tileCellOf(in.uv, f.grass);
            const sh::GrassInputs tin = sh::inCellFrame(in, cell, f.grass);
            auto turned = [&](glm::vec2 d) {
                const sh::vec3 e = sh::turnedDirection(sh::vec3(d.x, d.y, 0.0f), cell.turn);
                return glm::vec2(e.x, e.y);
            };
            TilePixel t;
            t.uv = tin.uv;
            t.duvdx = turned(derivative(x, y, 1, 0));
            t.duvdy = turned(derivative(x, y, 0, 1));
            t.viewLocal = tin.viewLocal;
            t.lightLocal = tin.lightLocal;
            // The render's own steps (grass_steps.glsl grassSteps, called, not
            // re-assembled): its directions pick the pairs and weights, so the
            // sampled tile truth blends what the render blends, and its sun
            // step says how much sun the render let through: both tile truths
            // keep the shadow map's share, the sampled one the horizon rule's
            // too (the exact one meets the horizon in its own light path).
            DenormalsFlushed denormals;  // as the render runs the stage
            const sh::GrassSteps steps =
                sh::grassSteps(in, f.grass, sh::grassTextures(f.btf, r.shadowMap.sampler()));
            const sh::GrassDirections& d = steps.directions;
            const sh::GrassSun& sun = steps.sun;
            t.sunShare = sun.visibility;
            g.index.push_back(r.fb.index(x, y));
            g.exact.push_back(t);
            t.sunShare = sun.horizon * sun.visibility;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    t.pairs[3 * a + b] = {f.views.directions[d.view.ids[b]],
                                          f.lights.directions[d.light.ids[a]], d.light.w[a] * d.view.w[b]};
            t.numPairs = 9;
            g.sampled.push_back(t);
        }
    return g;
}

Pixels renderedAt(const raster::RenderOutput& r, const GrassPixels& g) {
    Pixels p;
    for (std::size_t i : g.index) p.push_back(glm::vec3(r.fb.color[i]));
    return p;
}

// The truth image is top row first; the framebuffer bottom row first.
Pixels truthAt(const FloatImage& t, const GrassPixels& g) {
    Pixels p;
    const int nc = int(t.channels.size());
    for (std::size_t i : g.index) {
        const std::size_t x = i % std::size_t(t.width),
                          y = std::size_t(t.height) - 1 - i / std::size_t(t.width);
        const float* v = &t.pixels[(y * t.width + x) * nc];
        p.push_back({v[0], v[1], v[2]});
    }
    return p;
}

std::vector<float> renderCoverage(const raster::RenderOutput& r) {
    return coverageOf(raster::toImageWithCoverage(r.fb), "the render");
}

// The azimuth of a local view direction from the nearest tile axis, degrees.
double degreesFromAxis(glm::vec3 v) {
    if (!(v.x * v.x + v.y * v.y > 0)) return 45.0;
    const double phi = std::atan2(double(v.y), double(v.x)) * 180.0 / 3.14159265358979;
    const double m = std::fmod(std::abs(phi), 90.0);
    return std::min(m, 90.0 - m);
}

// The fraction of rays from random points of the top plane that reach the
// soil, along one direction of the periodic tile (the tile's own property,
// which the bake samples and the truth repeats).
double soilFraction(const TileTracer& tracer, double thetaDeg, double phiDeg) {
    const double th = thetaDeg * 3.14159265358979 / 180.0, ph = phiDeg * 3.14159265358979 / 180.0;
    const glm::vec3 d(float(-std::sin(th) * std::cos(ph)), float(-std::sin(th) * std::sin(ph)),
                      float(-std::cos(th)));
    const int n = 20000;
    int soil = 0;
    for (int k = 0; k < n; ++k) {
        KeyedRandom r(0x5011, std::uint64_t(k));
        const float x = r.next();
        const float y = r.next();
        soil += tracer.intersect(glm::vec3(x, y, tracer.layerHeight()), d, 0.0f, 1e30f).kind == SlabHit::Soil;
    }
    return double(soil) / n;
}

std::string f4(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", v);
    return b;
}

// The error images telescope: total = the sum of the steps, exactly,
// and the intermediate images' noise cancels in it. So total^2 =
// the terms^2 + the render's and the truth's noise^2 + twice the
// terms' cross products: what quadrature leaves out is the terms'
// correlation. Two neighbouring steps share an image whose noise
// enters them with opposite signs (-sigma^2 in their product); that
// is taken out, so r is the correlation of the systematic parts.
void addWorstCorrelation(SceneBudget& b, const std::array<const Pixels*, 5>& chain) {
    const Pixels& pca = *chain[0];
    const char* names[4] = {"PCA", "texels", "directions", "proxy"};
    const double sys[4] = {b.pcaSys, b.texelsSys, b.directionsSys, b.proxySys};
    // Noise of the image steps i and i + 1 share (the PCA render and
    // the uncompressed one come from one bake: not independent).
    const double shared[3] = {0.0, b.sampledTruthNoise, b.exactTruthNoise};
    const double n = 3.0 * double(pca.size());
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) {
            double dot = 0;
            for (std::size_t p = 0; p < pca.size(); ++p)
                for (int c = 0; c < 3; ++c)
                    dot += double((*chain[i])[p][c] - (*chain[i + 1])[p][c]) *
                           double((*chain[j])[p][c] - (*chain[j + 1])[p][c]);
            double cross = dot / n;
            if (j == i + 1) cross += shared[i] * shared[i];
            const double r = sys[i] > 0 && sys[j] > 0 ? cross / (sys[i] * sys[j]) : 0.0;
            if (std::abs(r) > std::abs(b.worstCorrelation)) {
                b.worstCorrelation = r;
                b.worstPair = std::string(names[i]) + " / " + names[j];
            }
        }
}

// What every scene's budget reads: the options, the scenes, the two bakes
// (seeds 1 and 2), their assets and their uncompressed assets, and the
// samples.
struct BudgetRun {
    const BudgetOptions& opt;
    const std::map<std::string, Scene>& sceneByName;
    const BakeConfig &bakeA, &bakeB;
    const BtfAsset &assetA, &assetB, &fullA, &fullB;
    int all, truthSpp, tileSamples;
    SceneBudget budgetScene(const std::string& name) const;
    void writeBudgetReport(const std::vector<SceneBudget>& rows) const;
};

// One scene's budget: its renders, tile truths and truths, each twice, the
// chain's terms with their noise, the knobs, the silhouettes and the axis
// profiles.
SceneBudget BudgetRun::budgetScene(const std::string& name) const {
    const auto t0 = Clock::now();
    Scene s = sceneByName.at(name);
    s.grass.layerHeight = -1;  // the layer of the budget's bake
    s.grass.lumaCoefficients = std::min(140, all);
    s.grass.chromaCoefficients = std::min(6, all);
    s.grass.tiling = opt.turnedTiles ? "turned" : "periodic";
    s.effects.coverage = "discard";  // the paper's chain; fractional coverage is a knob below
    Scene full = s;
    full.grass.lumaCoefficients = full.grass.chromaCoefficients = all;

    raster::RenderOptions capture;
    capture.captureGrass = true;
    capture.coverage = true;
    const Frame frameA = prepareFrame(s, assetA);
    const raster::RenderOutput renderA = raster::renderCpu(frameA, capture);
    const GrassPixels g = grassPixels(frameA, renderA);
    if (g.index.empty()) throw InputError(name, "camera", "sees no grass: nothing to budget");

    SceneBudget b;
    b.scene = name;
    b.pixels = g.index.size();
    const Pixels pca = renderedAt(renderA, g);
    const Pixels pcaB = renderedAt(raster::renderCpu(prepareFrame(s, assetB)), g);
    const Pixels unc = renderedAt(raster::renderCpu(prepareFrame(full, fullA)), g);
    const Pixels uncB = renderedAt(raster::renderCpu(prepareFrame(full, fullB)), g);

    TileTruthOptions tt;
    tt.samples = tileSamples;
    tt.seamBlending = frameA.grass.seamBlending != 0;
    auto tileTruth = [&](const std::vector<TilePixel>& px, bool texels, std::uint64_t seed) {
        tt.texelResolution = texels;
        tt.seed = seed;
        return renderTileTruth(bakeA, px, s.sunRadiance, tt);
    };
    const Pixels checkA = tileTruth(g.sampled, true, 1), checkB = tileTruth(g.sampled, true, 2);
    const Pixels sampledA = tileTruth(g.sampled, false, 1), sampledB = tileTruth(g.sampled, false, 2);
    const Pixels exactA = tileTruth(g.exact, false, 1), exactB = tileTruth(g.exact, false, 2);

    TruthOptions to;
    to.samplesPerPixel = truthSpp;
    to.progress = false;
    const FloatImage truth1 = renderGroundTruth(frameA, bakeA, to);
    to.seed = 2;
    const FloatImage truth2 = renderGroundTruth(frameA, bakeA, to);
    const Pixels tA = truthAt(truth1, g), tB = truthAt(truth2, g);

    // Noise per image: two independent estimates differ by sqrt(2) sigma;
    // the mean of the two has sigma / sqrt(2), i.e. half their difference.
    const Pixels check = mean(checkA, checkB), sampled = mean(sampledA, sampledB),
                 exact = mean(exactA, exactB), truth = mean(tA, tB);
    b.bakeNoise = rmse(pca, pcaB) / std::sqrt(2.0);
    b.bakeNoiseUncompressed = rmse(unc, uncB) / std::sqrt(2.0);
    b.texelTruthNoise = rmse(checkA, checkB) / 2;
    b.sampledTruthNoise = rmse(sampledA, sampledB) / 2;
    b.exactTruthNoise = rmse(exactA, exactB) / 2;
    b.truthNoise = rmse(tA, tB) / 2;
    b.consistency = rmse(unc, check);
    b.consistencySys = withoutNoise(b.consistency, {b.bakeNoiseUncompressed, b.texelTruthNoise});
    // The chain, one approximation per step.
    b.pca = rmse(pca, unc);
    // The PCA's own difference carries the bake's noise too (the basis
    // and what truncation removes change with the seed): the two bakes'
    // differences differ by sqrt(2) times that noise.
    {
        Pixels dA(pca.size()), dB(pca.size());
        for (std::size_t i = 0; i < pca.size(); ++i) dA[i] = pca[i] - unc[i], dB[i] = pcaB[i] - uncB[i];
        b.pcaNoise = rmse(dA, dB) / std::sqrt(2.0);
        b.pcaSys = withoutNoise(b.pca, {b.pcaNoise});
    }
    b.texels = rmse(unc, sampled);
    b.directions = rmse(sampled, exact);
    b.proxy = rmse(exact, truth);
    b.total = rmse(pca, truth);
    b.texelsSys = withoutNoise(b.texels, {b.bakeNoiseUncompressed, b.sampledTruthNoise});
    b.directionsSys = withoutNoise(b.directions, {b.sampledTruthNoise, b.exactTruthNoise});
    b.proxySys = withoutNoise(b.proxy, {b.exactTruthNoise, b.truthNoise});
    b.totalSys = withoutNoise(b.total, {b.bakeNoise, b.truthNoise});
    addWorstCorrelation(b, {&pca, &unc, &sampled, &exact, &truth});

    for (const NamedKnobs& k : kRenderKnobs) {
        const Pixels withK = renderedAt(raster::renderCpu(prepareFrame(withKnobs(s, k.knobs), assetA)), g);
        const Pixels uncK = renderedAt(raster::renderCpu(prepareFrame(withKnobs(full, k.knobs), fullA)), g);
        b.knobTotal.push_back(rmse(withK, truth));
        b.knobTexels.push_back(rmse(uncK, sampled));
    }

    std::vector<float> truthCoverage = coverageOf(truth1, name + " truth");
    const std::vector<float> c2 = coverageOf(truth2, name + " truth");
    for (std::size_t i = 0; i < truthCoverage.size(); ++i)
        truthCoverage[i] = 0.5f * (truthCoverage[i] + c2[i]);
    const CoverageAgreement ca =
        compareCoverage(renderCoverage(renderA), truthCoverage, renderA.fb.width, renderA.fb.height, 8);
    b.iou = ca.iou;
    {
        const FloatImage frame = raster::toImageWithCoverage(renderA.fb);
        b.edges = compareEdgeBand(frame, coverageOf(frame, name + " render"), truth1, truthCoverage);
        const ImageError e = compareImages(frame, truth1);
        b.frameRmse = e.rmse;
        b.frameSsim = e.ssim;
    }
    std::vector<double> fromAxis;
    for (const TilePixel& t : g.exact) fromAxis.push_back(degreesFromAxis(t.viewLocal));
    b.axisRender = axisProfile(pca, fromAxis);
    b.axisTile = axisProfile(exact, fromAxis);
    b.axisTruth = axisProfile(truth, fromAxis);
    b.coverageDifference = ca.meanAbsDifference;
    {
        // The cells as the viewer sees them: the tile coordinates' own
        // fraction (not the tile frame's), per grass pixel of the interior
        // (the truth covers it whole): at a field's end the truth shows sky
        // where the render shows grass, all at one fraction of the tile, the
        // end's.
        std::vector<float> u, v;
        std::vector<double> yRender, yTruth;
        const float reach = makeTileMesh(bakeA.tile).reach;
        double seamSq = 0, awaySq = 0;
        std::size_t away = 0;
        for (std::size_t k = 0; k < g.index.size(); ++k) {
            const std::size_t W = std::size_t(renderA.fb.width), H = std::size_t(renderA.fb.height);
            const std::size_t x = g.index[k] % W, y = H - 1 - g.index[k] / W;  // the image's rows top first
            if (truthCoverage[y * W + x] < 1.0f) continue;
            const glm::vec2 uv = raster::capturedInputs(renderA.fb, g.index[k]).uv;
            u.push_back(uv.x);
            v.push_back(uv.y);
            auto luma = [](glm::vec3 c) {
                return 0.2126 * double(c.x) + 0.7152 * double(c.y) + 0.0722 * double(c.z);
            };
            yRender.push_back(luma(pca[k]));
            yTruth.push_back(luma(truth[k]));
            const glm::vec2 f = uv - glm::floor(uv);
            const float toEdge = std::min({f.x, 1.0f - f.x, f.y, 1.0f - f.y});
            const glm::vec3 d = pca[k] - truth[k];
            const double sq = double(glm::dot(d, d)) / 3.0;
            if (toEdge < reach) {
                seamSq += sq;
                ++b.seamPixels;
            } else {
                awaySq += sq;
                ++away;
            }
        }
        b.periodicRender = tilePeriodicity(yRender, u, v);
        b.periodicTruth = tilePeriodicity(yTruth, u, v);
        b.seamRmse = b.seamPixels ? std::sqrt(seamSq / double(b.seamPixels)) : 0.0;
        b.awayFromSeamRmse = away ? std::sqrt(awaySq / double(away)) : 0.0;
    }
    b.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    std::printf(
        "  %-16s %6zu px  pca %.4f  texels %.4f  directions %.4f  proxy %.4f  | noise bake %.4f truth "
        "%.4f"
        "  | total %.4f, budget %.4f (%.0f %%), worst r %+.2f (%s), check %.4f  %.0f s\n",
        name.c_str(), b.pixels, b.pcaSys, b.texelsSys, b.directionsSys, b.proxySys, b.bakeNoise, b.truthNoise,
        b.total, b.budget(), 100.0 * b.budget() / b.total, b.worstCorrelation, b.worstPair.c_str(),
        b.consistencySys, b.seconds);
    std::fflush(stdout);
    return b;
}

// budget.csv, budget_knobs.csv, budget.dat and the stacked bar plot.
void writeBudgetData(const std::vector<SceneBudget>& rows, const fs::path& dir) {
    // budget.csv: every number; budget.dat: the squared terms for the plot.
    std::ostringstream csv, dat, gp;
    // clang-format off
    csv << "scene,pixels,truth_noise,bake_noise,bake_noise_uncompressed,texel_truth_noise,sampled_truth_noise,"
           "exact_truth_noise,consistency,consistency_sys,pca,texels,directions,proxy,texels_sys,directions_sys,"
           "proxy_sys,total,total_sys,budget,budget_sys,worst_correlation,silhouette_iou,coverage_difference,"
           "seconds,pca_noise,pca_sys,frame_rmse,edge_pixels,edge_rmse,interior_rmse,edge_position_px,"
           "edge_signed_px,tile_f_render,tile_f_render_scattered,tile_f_truth,tile_f_truth_scattered,seam_pixels,seam_rmse,away_from_seam_rmse,frame_ssim,worst_pair\n";
    for (const SceneBudget& b : rows) {
        csv << b.scene << ',' << b.pixels;
        for (double v : {b.truthNoise, b.bakeNoise, b.bakeNoiseUncompressed, b.texelTruthNoise,
                         b.sampledTruthNoise, b.exactTruthNoise, b.consistency, b.consistencySys, b.pca, b.texels,
                         b.directions, b.proxy, b.texelsSys, b.directionsSys, b.proxySys, b.total, b.totalSys,
                         b.budget(), b.budgetSys(), b.worstCorrelation, b.iou, b.coverageDifference, b.seconds,
                         b.pcaNoise, b.pcaSys, b.frameRmse, double(b.edges.bandPixels), b.edges.bandRmse,
                         b.edges.interiorRmse, b.edges.positionError, b.edges.signedPositionError,
                         b.periodicRender.f, b.periodicRender.fScattered, b.periodicTruth.f,
                         b.periodicTruth.fScattered, double(b.seamPixels), b.seamRmse,
                         b.awayFromSeamRmse, b.frameSsim})
            csv << ',' << v;
        csv << ',' << b.worstPair << '\n';
        dat << b.scene;
        for (double v : {b.pcaSys, b.texelsSys, b.directionsSys, b.proxySys, b.bakeNoise, b.truthNoise, b.total})
            dat << ' ' << v * v * 1e3;
        dat << '\n';
    }
    // clang-format on
    writeFileAtomic(dir / "budget.csv", csv.str());
    {
        std::ostringstream kcsv;
        kcsv << "scene,knob,total,texels\n";
        for (const SceneBudget& b : rows) {
            kcsv << b.scene << ",paper," << b.total << ',' << b.texels << '\n';
            for (std::size_t k = 0; k < b.knobTotal.size(); ++k)
                kcsv << b.scene << ',' << kRenderKnobs[k].name << ',' << b.knobTotal[k] << ','
                     << b.knobTexels[k] << '\n';
        }
        writeFileAtomic(dir / "budget_knobs.csv", kcsv.str());
    }
    writeFileAtomic(dir / "budget.dat", dat.str());
    gp << "set terminal pngcairo noenhanced size 960,540\nset output out\n"
          "set style data histograms\nset style histogram rowstacked\nset style fill solid 0.85 border -1\n"
          "set boxwidth 0.6\nset key outside right top\nset grid ytics\nset xtics rotate by -20\n"
          "set ylabel 'squared RMSE against the truth (x 1e-3), linear RGB'\n"
          "set title 'error budget: each source alone, stacked in quadrature; dots: the measured total'\n"
          "plot 'budget.dat' using 2:xtic(1) title 'PCA truncation', '' using 3 title 'texel resolution', "
          "'' using 4 title 'direction sampling', '' using 5 title 'proxy approximation', "
          "'' using 6 title 'bake noise', '' using 7 title 'truth noise', "
          "'' using 0:8 with points pt 7 ps 2 lc rgb 'black' title 'measured total'\n";
    writeFileAtomic(dir / "budget.gp", gp.str());
    gnuplot(dir, "budget.gp", "budget.png");
}

// budget.md: the tables, what each term means, the knobs, the tile axes.
void BudgetRun::writeBudgetReport(const std::vector<SceneBudget>& rows) const {
    std::ostringstream md;
    md << "# The error budget\n\n"
       << "Written by `turf budget" << (opt.quick ? " --quick" : "")
       << "` (lab/budget.cpp; docs/design.md §6). "
       << "Bake: the study's tile, " << bakeA.width << "² texels, 23 views × 9 lights, "
       << bakeA.samplesPerTexel
       << " samples per texel, seeds 1 and 2; renders with 140 / 6 / 6 coefficients (the first bake); tile "
          "truths with "
       << tileSamples << " paths per pixel or texel, the full truth with " << truthSpp
       << " paths per pixel, each twice (seeds 1 and 2, averaged). RMSE of linear RGB over the pixels where "
          "the render shows grass.\n\n"
       << "The chain, one approximation per step: render (PCA) → uncompressed BTF → *sampled tile truth* "
          "(the "
          "bake's path tracer per pixel over the pixel's footprint on the tile, through the nine sampled "
          "(view, light) pairs the shader blends, one drawn by weight per path) → *exact tile truth* (the "
          "same "
          "at the exact local directions) → full truth. So: **PCA truncation**; **texel resolution and "
          "resampling** (the bilinear blend of texel averages at the pixel centre against the pixel's "
          "footprint); **direction sampling and interpolation** (23 × 9 sampled directions against the exact "
          "ones: the per-vertex interpolated local directions the fragment stage takes, paper §3.3, so their "
          "own interpolation error falls in the next term); **the proxy approximation** (what the flat "
          "periodic tile lacks: curvature, silhouettes, "
          "occlusion, the occluders). Noise is per image, from the two seeds, and removed from each term in "
          "quadrature (*sys*). *Budget* adds the four terms and the render's and the truth's noise in "
          "quadrature; *budget / total* says how well that matches the measured total. The error images "
          "telescope (their sum is the total exactly), so what quadrature misses is their correlation: "
          "*worst r* is the largest one, with its pair. *Check*: the uncompressed BTF against the tile truth "
          "at its own texels and sampled directions, noise removed — zero when the BTF and the tile truth "
          "are the same function.\n\n"
       << "| scene | pixels | PCA | texels | directions | proxy | bake noise | truth noise | total | total "
          "sys "
          "| budget | budget / total | worst r (pair) | dominant | check | silhouette IoU |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const SceneBudget& b : rows)
        md << "| " << b.scene << " | " << b.pixels << " | " << f4(b.pcaSys) << " | " << f4(b.texelsSys)
           << " | " << f4(b.directionsSys) << " | " << f4(b.proxySys) << " | " << f4(b.bakeNoise) << " | "
           << f4(b.truthNoise) << " | " << f4(b.total) << " | " << f4(b.totalSys) << " | " << f4(b.budget())
           << " | " << f4(b.budget() / b.total) << " | " << f4(b.worstCorrelation) << " (" << b.worstPair
           << ") | " << b.dominant() << " | " << f4(b.consistencySys) << " | " << f4(b.iou) << " |\n";
    md << "\nRaw (noise included) step RMSEs and every noise estimate: "
          "budget.csv.\n\n![budget](budget.png)\n";
    md << "\n## Edges and interior\n\n"
       << "The whole frame against the truth (sky included), split into the edge band — the truth's partial "
          "coverage (some of its paths missed) grown by 2 px — and every other pixel, with where the "
          "render's edge lies against the truth's: the area between the two coverages per pixel of edge "
          "length, signed + where the render covers more (`compareEdgeBand`, base/image_metrics.h). "
          "*band share*: the band's part of the frame's squared error.\n\n"
          "| scene | frame RMSE | band pixels | band RMSE | interior RMSE | band share | edge position px | "
          "signed px |\n|---|---|---|---|---|---|---|---|\n";
    for (const SceneBudget& b : rows) {
        const double bandSq = b.edges.bandRmse * b.edges.bandRmse * double(b.edges.bandPixels);
        const double allSq =
            bandSq + b.edges.interiorRmse * b.edges.interiorRmse * double(b.edges.interiorPixels);
        md << "| " << b.scene << " | " << f4(b.frameRmse) << " | " << b.edges.bandPixels << " | "
           << f4(b.edges.bandRmse) << " | " << f4(b.edges.interiorRmse) << " | "
           << fmt("%.0f %%", allSq > 0 ? 100.0 * bandSq / allSq : 0.0) << " | "
           << fmt("%.2f", b.edges.positionError) << " | " << fmt("%+.2f", b.edges.signedPositionError)
           << " |\n";
    }
    md << "\n## The render knobs closer to the truth\n\n"
       << "The same bake, pixels and truth, rendered with parallax-corrected view interpolation, the BTF "
          "pyramid, supersampling and fractional coverage (docs/design.md §1.4). *total*: against the truth, "
          "noise included (the "
          "paper's configuration is the table above's total); *texels*: the uncompressed BTF rendered so "
          "against the sampled tile truth — the term the pyramid and the samples address (the sampled tile "
          "truth averages the pixel's footprint through the nine pairs the paper blends, so parallax, which "
          "departs from that blend, moves this term while it lowers the total).\n\n| scene | paper total "
          "| paper texels |";
    for (const NamedKnobs& k : kRenderKnobs) md << " " << k.name << " total | texels |";
    md << "\n|---|---|---|";
    for (std::size_t k = 0; k < std::size(kRenderKnobs); ++k) md << "---|---|";
    md << "\n";
    for (const SceneBudget& b : rows) {
        md << "| " << b.scene << " | " << f4(b.total) << " | " << f4(b.texels) << " |";
        for (std::size_t k = 0; k < b.knobTotal.size(); ++k)
            md << " " << f4(b.knobTotal[k]) << " | " << f4(b.knobTexels[k]) << " |";
        md << "\n";
    }
    md << "\n## The line along the tile axes\n\n"
       << "Mean luminance of the grass pixels by the angle between their local view azimuth and the nearest "
          "tile axis, relative to the pixels 4° to 8° off an axis (negative: darker), with each bin's pixel "
          "count. A ray along an axis of the periodic tiling crosses the same blades in every tile, so "
          "through a gap it travels on to soil far away.\n\n"
       << "| scene | image |";
    for (int k = 0; k < kAxisBinCount; ++k) md << " " << kAxisBins[k] << "–" << kAxisBins[k + 1] << "° |";
    md << "\n|---|---|";
    for (int k = 0; k < kAxisBinCount; ++k) md << "---|";
    md << "\n";
    for (const SceneBudget& b : rows) {
        const std::pair<const char*, const AxisProfile*> images[] = {
            {"render", &b.axisRender}, {"exact tile truth", &b.axisTile}, {"truth", &b.axisTruth}};
        for (const auto& [what, prof] : images) {
            md << "| " << b.scene << " | " << what << " |";
            for (int k = 0; k < kAxisBinCount; ++k)
                md << " "
                   << (std::isfinite(prof->relative[k]) ? fmt("%+.3f", prof->relative[k]) : std::string("—"))
                   << " (" << prof->pixels[k] << ") |";
            md << "\n";
        }
    }
    {
        // The tile itself: the soil fraction along directions near the axes.
        const TileMesh mesh = makeTileMesh(bakeA.tile);
        const TileTracer tracer(mesh);
        const double phis[] = {0, 0.5, 2, 10, 45, 80, 88, 89.5, 90};
        md << "\nThe budget's tile alone (the bake's tracer, 20,000 rays from random points of the top plane "
              "per direction): the fraction that reaches the soil, by azimuth φ (0° and 90° are the tile's "
              "axes) and angle θ from the normal.\n\n| θ |";
        for (double p : phis) md << " φ " << p << "° |";
        md << "\n|---|";
        for (std::size_t k = 0; k < std::size(phis); ++k) md << "---|";
        md << "\n";
        for (double theta : {60.0, 75.0, 80.0}) {
            md << "| " << theta << "° |";
            for (double p : phis) md << " " << fmt("%+.3f", soilFraction(tracer, theta, p)).substr(1) << " |";
            md << "\n";
        }
    }
    md << "\n## What repeats with the tile\n\n"
       << "Tiling: "
       << (opt.turnedTiles ? "turned (each cell the tile under one of its eight turns; the bakes' "
                             "turned context)"
                           : "periodic (the one tile)")
       << ", docs/design.md §1.4. *F*: the luminance of the grass pixels grouped by where each lies in its "
          "cell (16 × 16 groups of the tile coordinates' fraction), the variance between the groups per "
          "degree of freedom over the variance within them (base/image_metrics.h tilePeriodicity): the "
          "power at the tile's frequency and its harmonics over the noise floor, about 1 where nothing "
          "repeats with the tile (the interior only: pixels the truth covers whole); *scattered*: the same "
          "after a random move of each cell's fraction, which "
          "scatters "
          "what repeats and keeps what neighbouring pixels share (what repeats is F less that). *seam band*: "
          "the pixels within a blade's reach of a cell's edge (where a "
          "neighbour's blades lean over), render against truth, and the rest; the whole frame's RMSE and "
          "SSIM "
          "against the truth.\n\n"
       << "| scene | F render | scattered | F truth | scattered | periodic share render | truth | seam band "
          "pixels | seam band RMSE | elsewhere RMSE | frame RMSE | frame SSIM |\n"
          "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const SceneBudget& b : rows)
        md << "| " << b.scene << " | " << fmt("%.2f", b.periodicRender.f) << " | "
           << fmt("%.2f", b.periodicRender.fScattered) << " | " << fmt("%.2f", b.periodicTruth.f) << " | "
           << fmt("%.2f", b.periodicTruth.fScattered) << " | " << fmt("%.4f", b.periodicRender.share) << " | "
           << fmt("%.4f", b.periodicTruth.share) << " | " << b.seamPixels << " | " << f4(b.seamRmse) << " | "
           << f4(b.awayFromSeamRmse) << " | " << f4(b.frameRmse) << " | " << f4(b.frameSsim) << " |\n";
    writeFileAtomic(opt.dir / "budget.md", md.str());
}

}  // namespace

int runBudget(const BudgetOptions& opt) {
    std::vector<std::string> scenes = opt.scenes;
    if (scenes.empty())
        scenes = {"flat_top",         "crest",         "occluders",     "walking_height",
                  "hillside_low_sun", "ball_close_up", "lawn_standing", "lawn_sitting"};
    std::map<std::string, Scene> sceneByName;
    for (std::string& n : scenes) {  // every scene found before any work
        NamedScene found = findScene(n);
        n = found.name;
        sceneByName.emplace(n, std::move(found.scene));
    }
    fs::create_directories(opt.dir);
    const auto started = Clock::now();
    const int truthSpp = opt.quick ? 8 : 64, tileSamples = opt.quick ? 4 : 32;
    const BakeConfig bakeA = budgetBake(opt.quick, 1, opt.turnedTiles),
                     bakeB = budgetBake(opt.quick, 2, opt.turnedTiles);
    std::printf("budget: two bakes of %dx%d texels, %d samples per texel (seeds 1 and 2)\n", bakeA.width,
                bakeA.height, bakeA.samplesPerTexel);
    std::fflush(stdout);
    const BtfAsset assetA = bakeInMemory(bakeA), assetB = bakeInMemory(bakeB);
    const BtfAsset fullA = identityAsset(assetA), fullB = identityAsset(assetB);
    const int all = bakeA.coefficients[0];

    std::vector<SceneBudget> rows;
    const BudgetRun run{opt,   sceneByName, bakeA, bakeB,    assetA,     assetB,
                        fullA, fullB,       all,   truthSpp, tileSamples};
    for (const std::string& name : scenes) rows.push_back(run.budgetScene(name));

    writeBudgetData(rows, opt.dir);
    run.writeBudgetReport(rows);
    std::printf("budget: %.0f s; wrote %s (budget.md, budget.csv, budget_knobs.csv, budget.png)\n",
                std::chrono::duration<double>(Clock::now() - started).count(), opt.dir.c_str());
    return 0;
}

}  // namespace turf
