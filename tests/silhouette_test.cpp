// Silhouettes from the layer's own geometry (docs/design.md §1.4): the soil's
// curvature, the exit rule of shaders/grass.glsl layerExit against ray and
// sphere, and what the rule does to whole frames.
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "bake/bake_config.h"
#include "base/image_metrics.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "scene/effect_plan.h"
#include "scene/mesh.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

// A UV sphere of radius R (normals exact), with the terrain's tangents.
Mesh sphere(float R, int rings, int segments) {
    Mesh m;
    for (int i = 0; i <= rings; ++i)
        for (int j = 0; j <= segments; ++j) {
            const float th = 0.15f + 2.8f * float(i) / float(rings),
                        ph = 6.2831853f * float(j) / float(segments);
            const glm::vec3 n(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
            m.positions.push_back(R * n);
            m.normals.push_back(n);
            glm::vec3 t = glm::vec3(1, 0, 0) - n * n.x;
            if (glm::length(t) < 1e-4f) t = glm::vec3(0, 1, 0) - n * n.y;
            m.tangents.push_back(glm::normalize(t));
        }
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
            std::uint32_t a = i * (segments + 1) + j, b = a + 1, c = a + segments + 1, d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

// The distance along a ray from p (|p| = R + h) in direction d until it
// leaves the sphere of radius R + h again, or -1 if it meets radius R first.
double exitBySphere(glm::dvec3 p, glm::dvec3 d, double R, double h) {
    const double b = glm::dot(p, d), c = glm::dot(p, p) - R * R, disc = b * b - c;
    if (disc >= 0 && -b - std::sqrt(disc) > 0) return -1;     // meets the soil
    const double outer = glm::dot(p, p) - (R + h) * (R + h);  // 0: p is on the outer sphere
    return 2 * std::sqrt(b * b - outer);                      // between its two roots
}

}  // namespace

// On a sphere every direction has curvature 1/R; the estimate from the
// normals recovers it at every vertex away from the poles.
TEST(Curvature, FromNormalsOfASphereIsOneOverTheRadius) {
    const float R = 3.0f;
    Mesh m = sphere(R, 40, 80);
    const auto k = curvaturesFromNormals(m);
    for (std::size_t v = 0; v < k.size(); ++v) {
        EXPECT_NEAR(k[v].x, 1.0f / R, 0.02f / R) << v;
        EXPECT_NEAR(k[v].y, 0.0f, 0.02f / R) << v;
        EXPECT_NEAR(k[v].z, 1.0f / R, 0.02f / R) << v;
    }
}

// Hills carry the analytic second derivatives; the normals' estimate on
// the same mesh agrees with them, and a plane is flat.
TEST(Curvature, HillsAnalyticAgreesWithTheNormalsEstimate) {
    Scene s = readScene(test::sceneFile("crest"));
    Mesh m = buildTerrain(s.terrain, s.grass.tileSize);
    ASSERT_EQ(m.curvatures.size(), m.positions.size());
    const auto est = curvaturesFromNormals(m);
    double err = 0, scale = 0;
    const int n = s.terrain.resolution[0] + 1;
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        const int i = int(v) % n, j = int(v) / n;
        if (i == 0 || j == 0 || i == n - 1 || j == n - 1) continue;  // edge vertices see one side
        err += double(glm::length(est[v] - m.curvatures[v]));
        scale += double(glm::length(m.curvatures[v]));
    }
    EXPECT_LT(err / scale, 0.1) << "mean relative difference";
    Scene flat = readScene(test::sceneFile("flat_top"));
    for (glm::vec3 k : buildTerrain(flat.terrain, flat.grass.tileSize).curvatures) EXPECT_EQ(k, glm::vec3(0));
}

// layerExit against the ray and the two spheres, over many angles: the same
// chord where the ray misses the soil, -1 where it meets it.
TEST(LayerExit, MatchesARayThroughTwoSpheres) {
    const double R = 2.5, h = 0.06;
    int exits = 0, meets = 0;
    for (int a = 0; a <= 2000; ++a) {
        const double theta = 1.2 + (1.5707 - 1.2) * a / 2000.0;  // 69 to 90 degrees from the normal
        const glm::dvec3 p(0, 0, R + h), d(std::sin(theta), 0, -std::cos(theta));
        const double truth = exitBySphere(p, d, R, h);
        const float k = float(1.0 / R);
        const sh::vec3 view(float(-d.x), 0.0f, float(-d.z));  // toward the eye, local frame
        const float got = sh::layerExit(view, sh::vec3(k, 0.0f, k), float(h));
        if (truth < 0) {
            ++meets;
            // At the threshold itself rounding may go either way.
            if (std::abs((R + h) * std::sin(theta) - R) > 1e-5) {
                EXPECT_EQ(got, -1.0f) << theta;
            }
        } else {
            ++exits;
            if (std::abs((R + h) * std::sin(theta) - R) > 1e-5) {
                EXPECT_GE(got, 0.0f) << theta << ": the ray leaves the layer";
            }
            if (got >= 0) {
                EXPECT_NEAR(got, truth, 1e-4 * R) << theta;
            }
        }
    }
    EXPECT_GT(exits, 100);
    EXPECT_GT(meets, 100);
    // Flat and concave never let the ray out, not even a view from below the
    // tangent plane (an eye inside the layer keeps its grass); on convex
    // ground such a view (past the crest) reaches nothing.
    EXPECT_EQ(sh::layerExit(sh::vec3(0.999f, 0.0f, 0.01f), sh::vec3(0.0f), 0.06f), -1.0f);
    EXPECT_EQ(sh::layerExit(sh::vec3(0.999f, 0.0f, 0.01f), sh::vec3(-1.0f, 0.0f, -1.0f), 0.06f), -1.0f);
    EXPECT_EQ(sh::layerExit(sh::vec3(0.0f, 0.0f, 1.0f), sh::vec3(5.0f, 0.0f, 5.0f), 0.06f), -1.0f);
    EXPECT_EQ(sh::layerExit(sh::vec3(1.0f, 0.0f, -0.1f), sh::vec3(0.0f), 0.06f), -1.0f);
    EXPECT_EQ(sh::layerExit(sh::vec3(1.0f, 0.0f, -0.1f), sh::vec3(0.4f, 0.0f, 0.4f), 0.06f), 0.0f);
    // Only the curvature along the view counts: a ridge along y is flat for
    // a view along y.
    EXPECT_EQ(sh::layerExit(sh::vec3(0.0f, 0.9999f, 0.01f), sh::vec3(1.0f, 0.0f, 0.0f), 0.06f), -1.0f);
    EXPECT_GE(sh::layerExit(sh::vec3(0.9999f, 0.0f, 0.01f), sh::vec3(1.0f, 0.0f, 0.0f), 0.06f), 0.0f);
}

// Whether a pixel of the silhouettes-off frame lies within `rows` rows
// below the proxy's outline: a pixel that shows no grass in the column or
// either neighbour, up to that many rows above.
bool nearOutline(const raster::RenderOutput& off, const Frame& f, std::size_t i, int rows) {
    const int W = f.scene.camera.width, H = f.scene.camera.height;
    const int x = int(i % std::size_t(W)), y = int(i / std::size_t(W));  // GL rows, bottom first
    for (int dy = 1; dy <= rows; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || xx >= W || yy >= H) continue;
            if (off.coverage.draw[std::size_t(yy) * std::size_t(W) + std::size_t(xx)] !=
                raster::grassDrawIndex(f))
                return true;
        }
    return false;
}

// On flat ground the ray never leaves through the top (layerExit -1): with
// silhouettes forced on the picture changes only where the ray meets the
// field's end wall before it gets as deep as the soil (layerEnd,
// reachDepth), which is the far edge, within a few rows of the outline.
// flat_top, whose end is out of view, is bit-identical (the old rule's
// false holes: 26,349 of 38,400 proxy fragments).
TEST(Silhouettes, FlatGroundDiscardsOnlyAtTheFieldsEnd) {
    for (const char* name : {"flat_top", "grazing", "walking_height"}) {
        Frame on = test::discardFrame(name), off = on;
        on.grass.silhouettes = 1;
        off.grass.silhouettes = 0;
        raster::RenderOptions opt;
        opt.captureGrass = true;
        opt.coverage = true;
        auto a = raster::renderCpu(on), b = raster::renderCpu(off, opt);
        std::size_t changed = 0;
        for (std::size_t i = 0; i < a.fb.color.size(); ++i) {
            if (std::memcmp(&a.fb.color[i], &b.fb.color[i], sizeof(glm::vec4)) == 0) continue;
            ++changed;
            ASSERT_EQ(b.coverage.draw[i], raster::grassDrawIndex(off)) << name;
            const sh::GrassInputs in = raster::capturedInputs(b.fb, i);
            const float exit = sh::layerExit(in.viewLocal, in.curvature, on.grass.layerHeight);
            const float end =
                sh::layerEnd(exit, in.worldPos, sh::normalize3(in.worldPos - on.grass.eye), on.grass);
            EXPECT_EQ(exit, -1.0f) << name << " " << i;
            EXPECT_GE(end, 0.0f) << name << " " << i << ": the ray meets the field's end";
            EXPECT_LT(sh::reachDepth(exit, end, in.viewLocal), on.grass.layerHeight) << name << " " << i;
            EXPECT_TRUE(nearOutline(b, off, i, 3)) << name << " " << i << ": at the far edge";
        }
        std::printf("%s: silhouettes change %zu pixels, all at the field's end\n", name, changed);
        if (std::string(name) == "flat_top") {
            EXPECT_EQ(changed, 0u);
            EXPECT_TRUE(test::sameBits(a.fb.depth, b.fb.depth));
            EXPECT_EQ(a.grassFragments, b.grassFragments);
        }
    }
}

// On hills the rule discards, and only fragments whose ray leaves the
// layer: every pixel that silhouettes change had layerEnd >= 0, its ray
// got less deep than the soil before it left, it lies within a few rows of
// the proxy's outline (the crest or the field's end), and its triangle was
// one auto keeps the test for.
TEST(Silhouettes, HillsDiscardOnlyWhereTheRayLeavesTheLayer) {
    for (const char* name : {"crest", "hillside_low_sun"}) {
        Frame on = test::discardFrame(name), off = on;
        on.grass.silhouettes = 1;
        off.grass.silhouettes = 0;
        raster::RenderOptions opt;
        opt.captureGrass = true;
        opt.coverage = true;
        auto a = raster::renderCpu(on), b = raster::renderCpu(off, opt);
        std::size_t changed = 0, atCrest = 0;
        for (std::size_t i = 0; i < a.fb.color.size(); ++i) {
            if (std::memcmp(&a.fb.color[i], &b.fb.color[i], sizeof(glm::vec4)) == 0) continue;
            ++changed;
            ASSERT_EQ(b.coverage.draw[i], raster::grassDrawIndex(off)) << name;
            sh::GrassInputs in = raster::capturedInputs(b.fb, i);
            const float exit = sh::layerExit(in.viewLocal, in.curvature, on.grass.layerHeight);
            const float end =
                sh::layerEnd(exit, in.worldPos, sh::normalize3(in.worldPos - on.grass.eye), on.grass);
            EXPECT_GE(end, 0.0f) << name << " " << i;
            EXPECT_LT(sh::reachDepth(exit, end, in.viewLocal), on.grass.layerHeight) << name << " " << i;
            EXPECT_TRUE(nearOutline(b, off, i, 3)) << name << " " << i << ": at the outline";
            const std::size_t t = std::size_t(b.coverage.source[i]);
            glm::vec2 lo, hi;
            ASSERT_TRUE(terrainRectangle(on.scene.terrain, lo, hi));
            EXPECT_TRUE(
                triangleMayExitLayer(on.geometry.proxy, t, on.scene.camera.position, on.layerHeight) ||
                triangleMayReachLayerEnd(on.geometry.proxy, t, on.scene.camera.position, lo, hi,
                                         on.layerHeight))
                << name << " " << i;
            atCrest += exit >= 0.0f;
        }
        // Measured: the crest's top row, 133 (crest) and 93
        // (hillside_low_sun) of 38,400 pixels where the ray leaves the
        // curved layer; the rest at the field's end (layerEnd).
        EXPECT_GE(atCrest, 40u) << name << " has a silhouette along its crest";
        std::printf("%s: silhouettes change %zu pixels, %zu where the ray leaves the curved layer\n", name,
                    changed, atCrest);
    }
}

// A frame's edges against its scene's 16-path truth (compareEdgeBand): the
// truth traced once, each frame rendered by the oracle.
struct EdgesAgainstTruth {
    FloatImage truth;
    std::vector<float> truthCoverage;
    EdgesAgainstTruth(const Frame& f, const Scene& s) {
        TruthOptions t;
        t.samplesPerPixel = 16;
        t.progress = false;
        truth =
            renderGroundTruth(f, bakeConfigFromJson(loadAsset(s.grass.btf).bake, "asset", BakeConfig{}), t);
        truthCoverage = coverageOf(truth, "truth");
    }
    EdgeBandError operator()(const Frame& f) const {
        const FloatImage img = raster::toImageWithCoverage(raster::renderCpu(f).fb);
        return compareEdgeBand(img, coverageOf(img, "render"), truth, truthCoverage);
    }
};

// The layer's end (layerEnd): on a lawn whose far end and sides are in
// view, auto turns silhouettes on for the field's end alone, and the edge
// lands where the truth's blades end. Measured against this 16-path truth
// (compareEdgeBand): the edge 0.72 px above the truth's without the end
// wall, 0.08 px below it with it; the edge band's RMSE 0.272 against 0.107.
TEST(Silhouettes, TheFieldEndsWhereTheTerrainDoes) {
    Scene s;
    const Frame on = test::discardFrame("lawn_standing", &s);
    ASSERT_TRUE(on.effects.silhouettes) << "auto must see the field's end";
    ASSERT_EQ(on.grass.layerBounded, 1);
    Frame open = on;  // the same frame with a layer that never ends
    open.grass.layerBounded = 0;
    const EdgesAgainstTruth edges(on, s);
    const EdgeBandError withEnd = edges(on), without = edges(open);
    std::printf(
        "the far edge against the truth: %+.3f px with the end wall, %+.3f px without; band RMSE %.4f, "
        "%.4f; interior %.4f, %.4f\n",
        withEnd.signedPositionError, without.signedPositionError, withEnd.bandRmse, without.bandRmse,
        withEnd.interiorRmse, without.interiorRmse);
    EXPECT_GT(without.signedPositionError, 0.5) << "the proxy's top stands above the blades";
    EXPECT_LT(std::abs(withEnd.signedPositionError), 0.3);
    EXPECT_LT(withEnd.bandRmse, 0.6 * without.bandRmse);
    EXPECT_EQ(withEnd.interiorRmse, without.interiorRmse) << "the end wall changes the edge alone";
    // Fractional coverage (two grass passes and their composite) softens
    // that edge: measured band RMSE 0.107 -> 0.089 here, the interior the
    // same bits.
    Frame fractional = on;
    fractional.effects.fractionalCoverage = true;
    const EdgeBandError soft = edges(fractional);
    std::printf("fractional coverage: band RMSE %.4f, interior %.4f\n", soft.bandRmse, soft.interiorRmse);
    EXPECT_LT(soft.bandRmse, 0.95 * withEnd.bandRmse);
    EXPECT_EQ(soft.interiorRmse, withEnd.interiorRmse);
}

// The field's near wall seen from outside (layerWalls, the proxy's apron):
// rays that enter the layer through the side walls meet the blades there,
// and the near edge lies where the truth's does instead of a strip of blade
// sides short. Measured against this 16-path truth: the edge +0.13 px from
// the truth's with the apron, -1.85 px without it; the band RMSE 0.152
// against 0.416 (against 32 paths: +0.12 and -1.64 px, 0.135 and 0.433; the
// frame 0.045 against 0.134).
TEST(Silhouettes, TheFieldsNearWallShowsItsBlades) {
    Scene s;
    // The paper's discard, as measured: with fractional coverage the
    // apron's partial fragments composite over pixels the bare proxy drew.
    const Frame on = test::discardFrame("lawn_outside", &s);
    ASSERT_TRUE(on.effects.silhouettes);
    Frame bare = on;  // the proxy without its apron
    bare.geometry.proxy = liftAlongNormals(on.geometry.soil, on.layerHeight);
    ASSERT_LT(bare.geometry.proxy.triangleCount(), on.geometry.proxy.triangleCount());
    const EdgesAgainstTruth edges(on, s);
    const EdgeBandError a = edges(on), b = edges(bare);
    std::printf(
        "lawn_outside against the truth: %+.3f px with the apron, %+.3f px without; band RMSE %.4f, %.4f\n",
        a.signedPositionError, b.signedPositionError, a.bandRmse, b.bandRmse);
    EXPECT_LT(b.signedPositionError, -1.0) << "without the apron the near wall's blades are missing";
    EXPECT_LT(std::abs(a.signedPositionError), 0.3);
    // 0.43 before a ray from the wall down to the soil counted as covered.
    EXPECT_LT(a.bandRmse, 0.4 * b.bandRmse);
    // Inside the field the apron changes no bit: only pixels whose winner
    // lies outside the rectangle, or was drawn over what the bare proxy left.
    raster::RenderOptions opt;
    opt.captureGrass = true;
    opt.coverage = true;
    const auto ra = raster::renderCpu(on, opt), rb = raster::renderCpu(bare, opt);
    glm::vec2 lo, hi;
    ASSERT_TRUE(terrainRectangle(on.scene.terrain, lo, hi));
    std::size_t changed = 0;
    for (std::size_t i = 0; i < ra.fb.color.size(); ++i) {
        if (std::memcmp(&ra.fb.color[i], &rb.fb.color[i], sizeof(glm::vec4)) == 0) continue;
        ++changed;
        if (rb.coverage.draw[i] == raster::grassDrawIndex(bare)) {
            ADD_FAILURE() << i << ": a pixel the bare proxy drew changed";
            continue;
        }
        ASSERT_EQ(ra.coverage.draw[i], raster::grassDrawIndex(on));
        const glm::vec3 w = raster::capturedInputs(ra.fb, i).worldPos;
        EXPECT_TRUE(w.x < lo.x || w.x > hi.x || w.y < lo.y || w.y > hi.y) << i << ": drawn from the apron";
    }
    EXPECT_GT(changed, 200u);
}

// A crest against the sky (reachDepth): the grazing ray dips a centimetre
// into the layer, so it meets only the tallest blades, and the edge lands
// where the truth's blades end instead of at the proxy's top; fractional
// coverage takes it over the pixel's footprint (ReachFootprint). Measured
// against this 16-path truth with the render's A (below).
TEST(Silhouettes, TheCrestStandsWhereTheBladesEnd) {
    Scene s;
    Frame paper = test::loadFrame("crest", &s);
    ASSERT_TRUE(paper.effects.silhouettes);
    paper.effects.fractionalCoverage = false;
    Frame fractional = paper;
    fractional.effects.fractionalCoverage = true;
    const EdgesAgainstTruth edges(paper, s);
    const EdgeBandError a = edges(paper), b = edges(fractional);
    std::printf("crest against the truth: discard %+.3f px, band RMSE %.4f; fractional %+.3f px, %.4f\n",
                a.signedPositionError, a.bandRmse, b.signedPositionError, b.bandRmse);
    // Measured with the render's A (toImageWithCoverage): discard -0.24 px,
    // 0.152; fractional -0.02 px, 0.048. Before the path's share (pathShare:
    // the fragment's own texels alone for the whole path) -0.21 px, 0.101;
    // with the pixel's centre ray alone too (no footprint) -0.24 px, 0.132.
    EXPECT_LT(std::abs(a.signedPositionError), 0.3);
    EXPECT_LT(std::abs(b.signedPositionError), 0.1) << "the edge where the truth's is";
    EXPECT_LT(b.bandRmse, 0.07);
    EXPECT_LT(b.bandRmse, 0.45 * a.bandRmse)
        << "the pixel's footprint and the path's share carry the outline's partial coverage";
    EXPECT_EQ(a.interiorRmse, b.interiorRmse);
}

// The field's end seen from beyond its wall (grass.glsl layerWalls):
// at 480 x 320 the pixel that straddles walking_height's far wall has its
// centre on the apron, whose ray never enters the layer. Its footprint
// still reaches into the field, so it is partial: before, the row came out
// empty, the edge a staircase (band 0.094 against a 32-path truth, edge
// 0.23 px below the truth's; with the footprint from beyond, 0.044 and
// +0.06 px).
TEST(Silhouettes, TheFieldsEndIsPartialFromBeyondItsWall) {
    const Frame f = test::fractionalFrame("walking_height", 480, 320);
    ASSERT_TRUE(f.effects.fractionalCoverage);
    const FloatImage img = raster::toImageWithCoverage(raster::renderCpu(f).fb);
    const std::vector<float> a = coverageOf(img, "render");
    int partial = 0;
    for (float c : a) partial += c > 0.0f && c < 1.0f;
    EXPECT_GE(partial, 400) << "the far end's row, across the frame";
    Frame paper = f;
    paper.effects.fractionalCoverage = false;
    const EdgesAgainstTruth edges(paper, f.scene);
    const EdgeBandError d = edges(paper), b = edges(f);
    std::printf(
        "walking_height 480x320 against the truth: discard %+.3f px, band %.4f; fractional %+.3f px, %.4f\n",
        d.signedPositionError, d.bandRmse, b.signedPositionError, b.bandRmse);
    EXPECT_LT(b.bandRmse, 0.6 * d.bandRmse);
    EXPECT_LT(std::abs(b.signedPositionError), 0.12);
    EXPECT_EQ(d.interiorRmse, b.interiorRmse);
}

// Fractional coverage's share met along a path (grass.glsl pathShare): the
// first of its m lengths meets what the fragment's texels hold, the other
// m - 1 what the tile holds.
TEST(Silhouettes, ThePathShareMeetsWhatTheTileHolds) {
    const float tanSampled = 2.0f, range = 0.05f;  // one length: 0.1 along
    auto share = [&](float q, float tileQ, float along) {
        return sh::pathShare(q, 1.0f, tileQ, range, along, tanSampled);
    };
    // Up to one length, the fragment's texels alone: the paper's metShare.
    for (float tileQ : {0.0f, 0.5f, 1.0f})
        EXPECT_EQ(share(0.3f, tileQ, 0.07f), sh::metShare(0.3f, 1.0f, range, 0.07f, tanSampled));
    // A texel whose blade lies deeper than the reach, on a path eleven
    // lengths long through a tile a fifth of whose blades it reaches:
    // 1 - 0.8^10, where metShare meets nothing.
    EXPECT_NEAR(share(0.0f, 0.2f, 1.1f), 1.0 - std::pow(0.8, 10.0), 1e-5);
    EXPECT_EQ(sh::metShare(0.0f, 1.0f, range, 1.1f, tanSampled), 0.0f);
    EXPECT_EQ(share(0.0f, 0.0f, 1.1f), 0.0f) << "a tile with nothing that high";
    EXPECT_EQ(share(1.0f, 0.0f, 1.1f), 1.0f) << "its own texel's blade, met first";
    // Where the tile is the fragment's texels (q = tileQ), metShare's power.
    for (float q : {0.1f, 0.4f, 0.9f})
        EXPECT_NEAR(share(q, q, 0.5f), sh::metShare(q, 1.0f, range, 0.5f, tanSampled), 1e-6) << q;
    // More of the tile reached, or a longer path, never meets less.
    float last = 0.0f;
    for (int k = 0; k <= 20; ++k) {
        const float s = share(0.2f, float(k) / 20.0f, 0.8f);
        EXPECT_GE(s, last) << k;
        last = s;
    }
    last = 0.0f;
    for (int k = 1; k <= 40; ++k) {
        const float s = share(0.2f, 0.3f, 0.05f * float(k));
        EXPECT_GE(s, last) << k;
        last = s;
    }
}

// The depth maps' share table (btf/btf_textures.cpp packDepthShares; grass.glsl
// tileShare): knot k of view v is the share of v's level-0 samples holding a
// distance whose blade lies less than k / BINS of the layer below the top,
// and tileShare is linear between the knots.
TEST(Silhouettes, TheDepthSharesCountTheTilesBladesAboveEachKnot) {
    Scene s;
    const Frame f = test::loadFrame("crest", &s);
    const BtfAsset a = loadAsset(s.grass.btf);
    const BtfTextures& t = f.btf;
    const int knots = DEPTH_SHARE_BINS + 1, T = a.texels();
    ASSERT_EQ(t.depthShareKnots, knots);
    ASSERT_EQ(t.depthShares.size(), std::size_t(a.views.size()) * knots);
    const double h = double(bakeRecordOf(a).layerHeight);
    EXPECT_FLOAT_EQ(t.depthShareScale, float(DEPTH_SHARE_BINS / h));
    const sh::sampler2D table = t.depthShareSampler();
    for (int v = 0; v < a.views.size(); ++v) {
        const double z = double(a.views.directions[std::size_t(v)].z);
        for (int k = 0; k < knots; ++k) {
            const double depth = double(k) / DEPTH_SHARE_BINS * h;
            long holding = 0, above = 0;
            for (int i = 0; i < T; ++i) {
                const float d = a.depth[std::size_t(v) * T + i];
                if (!(d >= 0)) continue;
                ++holding;
                above += double(d) * z < depth - 1e-9 * h;
            }
            const float want = holding > 0 ? float(double(above) / double(holding)) : 0.0f;
            ASSERT_NEAR(t.depthShares[std::size_t(v) * knots + k], want, 1.5 / double(T)) << v << " " << k;
        }
        // Linear between the knots: halfway between knots 10 and 11, and
        // the deepest knot's past the layer.
        const float k10 = t.depthShares[std::size_t(v) * knots + 10],
                    k11 = t.depthShares[std::size_t(v) * knots + 11];
        const float mid = sh::tileShare(table, v, float(10.5 * h / DEPTH_SHARE_BINS), f.grass);
        EXPECT_NEAR(mid, 0.5f * (k10 + k11), 1e-6f) << v;
        EXPECT_EQ(sh::tileShare(table, v, float(3.0 * h), f.grass),
                  t.depthShares[std::size_t(v) * knots + knots - 1]);
        EXPECT_EQ(sh::tileShare(table, v, -1.0f, f.grass), 0.0f) << "nothing above the top";
    }
}

// The render's coverage channel (toImageWithCoverage's A): 0 where only the
// background shows, 1 under what pass 1 drew, and fractional coverage's
// share where a partial fragment won; the colour is toImage's, and a
// supersampled pixel's A is its samples' mean.
TEST(Silhouettes, TheCoverageChannelIsTheShareOfThePixelCovered) {
    Scene s;
    Frame f = test::loadFrame("lawn_fractional", &s);
    ASSERT_TRUE(f.effects.fractionalCoverage);
    const raster::RenderOutput out = raster::renderCpu(f);
    const FloatImage a = raster::toImageWithCoverage(out.fb), rgbz = raster::toImage(out.fb);
    ASSERT_EQ(a.channels, (std::vector<std::string>{"R", "G", "B", "A", "Z"}));
    std::size_t sky = 0, whole = 0, partial = 0;
    for (std::size_t p = 0; p < std::size_t(a.width) * a.height; ++p) {
        const float alpha = a.pixels[p * 5 + 3], z = a.pixels[p * 5 + 4];
        for (int c = 0; c < 3; ++c) ASSERT_EQ(a.pixels[p * 5 + c], rgbz.pixels[p * 4 + c]);
        ASSERT_EQ(z, rgbz.pixels[p * 4 + 3]);
        if (z == 1.0f) {
            EXPECT_EQ(alpha, 0.0f) << p;
            ++sky;
        } else {
            EXPECT_TRUE(alpha > 0.0f && alpha <= 1.0f) << p << " " << alpha;
            (alpha == 1.0f ? whole : partial) += 1;
        }
    }
    std::printf("coverage: %zu background, %zu whole, %zu partial pixels\n", sky, whole, partial);
    EXPECT_GT(sky, 1000u);
    EXPECT_GT(whole, 1000u);
    EXPECT_GT(partial, 20u) << "the field's end is partly covered";
    Frame paper = f;
    paper.effects.fractionalCoverage = false;
    const FloatImage d = raster::toImageWithCoverage(raster::renderCpu(paper).fb);
    for (std::size_t p = 0; p < std::size_t(d.width) * d.height; ++p)
        ASSERT_EQ(d.pixels[p * 5 + 3], d.pixels[p * 5 + 4] < 1.0f ? 1.0f : 0.0f)
            << "the discard: all or nothing";
    s.camera.samples = 4;
    const raster::RenderOutput ss = raster::renderCpu(prepareFrame(s, loadAsset(s.grass.btf)));
    std::size_t between = 0;
    for (const glm::vec4& c : ss.fb.color) {
        ASSERT_TRUE(c.w >= 0.0f && c.w <= 1.0f);
        between += c.w > 0.0f && c.w < 1.0f;
    }
    EXPECT_GT(between, partial) << "supersampled: the samples' mean";
}

// Fractional coverage's two passes change only pixels a partial fragment
// won, and each by the composite of the paper's fragment over what lies
// behind: no pixel outside the discard's partial fragments moves, and with
// silhouettes off (nothing cut) every bit is the paper's.
TEST(Silhouettes, FractionalCoverageChangesOnlyThePartialPixels) {
    Frame paper = test::loadFrame("lawn_fractional");
    ASSERT_TRUE(paper.effects.fractionalCoverage);
    paper.effects.fractionalCoverage = false;
    Frame fractional = paper;
    fractional.effects.fractionalCoverage = true;
    raster::RenderOptions opt;
    opt.captureGrass = true;
    const auto a = raster::renderCpu(paper, opt), b = raster::renderCpu(fractional, opt);
    // Pass 1 alone: what lies behind a partial fragment.
    Frame firstPass = paper;
    firstPass.grass.coveragePass = 1;
    const auto behind = raster::renderCpu(firstPass);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < a.fb.color.size(); ++i) {
        if (std::memcmp(&a.fb.color[i], &b.fb.color[i], sizeof(glm::vec4)) == 0) continue;
        ++changed;
        // The pixel's winner in the fractional frame reached only part of its samples.
        const sh::GrassInputs in = raster::capturedInputs(b.fb, i);
        GrassUniforms u = fractional.grass;
        u.coveragePass = 2;
        const sh::GrassFragment f = raster::shadeGrass(fractional, b.shadowMap, u, in);
        EXPECT_TRUE(f.keep && f.color.w > 0.0f && f.color.w < 1.0f) << i << " alpha " << f.color.w;
        // ... and the pixel is its composite over pass 1's, to the bit.
        const glm::vec4 p = behind.fb.color[i];
        const sh::vec4 want = sh::coverageOver(f.color, sh::vec4(p.x, p.y, p.z, p.w));
        EXPECT_EQ(0, std::memcmp(&want, &b.fb.color[i], sizeof(glm::vec4))) << i;
    }
    std::printf("fractional coverage changes %zu of %zu pixels\n", changed, a.fb.color.size());
    EXPECT_GT(changed, 20u);  // measured 56
    EXPECT_LT(changed, a.fb.color.size() / 20) << "only at the field's end";
    Frame off = fractional, offPaper = paper;
    off.grass.silhouettes = offPaper.grass.silhouettes = 0;
    EXPECT_EQ(raster::renderCpu(off).fb.color, raster::renderCpu(offPaper).fb.color);
}

// The pixel's footprint (grass.glsl reachFootprint): its width at the
// fragment, the distance times the angle a sample spans, over sin(theta) at
// an end wall (at least 0.1), and none with the paper's discard.
TEST(Silhouettes, TheFootprintIsThePixelsWidthAtTheFragment) {
    GrassUniforms p{};
    p.eye = sh::vec3(0.0f, 0.0f, 0.0f);
    p.pixelAngle = 0.001f;
    p.tileSize = 0.25f;
    p.coveragePass = 1;
    const sh::vec3 at(3.0f, 4.0f, 0.0f);  // 5 m away: 5 mm wide, 0.02 tile units
    const float s60 = std::sqrt(3.0f) / 2.0f;
    const sh::vec3 sixty(s60, 0.0f, 0.5f);  // 60 degrees from the normal
    const sh::ReachFootprint curved = sh::reachFootprint(at, sixty, 1.0f, 2.0f, p);
    EXPECT_TRUE(curved.curved);
    EXPECT_NEAR(curved.widthTiles, 0.02f, 1e-6f);
    const sh::ReachFootprint wall =
        sh::reachFootprint(at, sixty, 1.0f, 0.4f, p);  // the wall before the sagitta
    EXPECT_FALSE(wall.curved);
    EXPECT_NEAR(wall.widthTiles, 0.02f / s60, 1e-6f);
    EXPECT_FALSE(sh::reachFootprint(at, sixty, -1.0f, 0.4f, p).curved) << "flat ground: a wall";
    EXPECT_NEAR(sh::reachFootprint(at, sh::vec3(0.0f, 0.0f, 1.0f), -1.0f, 0.4f, p).widthTiles, 0.2f, 1e-6f)
        << "sin(theta) at least 0.1";
    p.coveragePass = 0;
    EXPECT_EQ(sh::reachFootprint(at, sixty, 1.0f, 2.0f, p).widthTiles, 0.0f) << "the discard: the centre ray";
}

// The pixel's footprint (grass.glsl ReachFootprint): fractional coverage
// averages four sub-rays whose reach spreads over the pixel's width. It
// matters at the outline alone, and it is continuous: a footprint a
// thousandth as wide gives the centre ray's coverage back.
TEST(Silhouettes, TheFootprintSpreadsTheReachOverThePixel) {
    // A crest (the curved top ends the rays) and a field's end (a wall does).
    for (const char* scene : {"crest", "lawn_standing"}) {
        Frame f = test::loadFrame(scene);
        ASSERT_TRUE(f.effects.silhouettes) << scene;
        f.effects.fractionalCoverage = true;  // pass 2's pixels are captured too
        raster::RenderOptions opt;
        opt.captureGrass = true;
        opt.coverage = true;
        const raster::RenderOutput out = raster::renderCpu(f, opt);
        const int W = out.fb.width, H = out.fb.height;
        const auto& values = raster::grassStepValues();
        std::size_t coverageAt = values.size();
        for (std::size_t k = 0; k < values.size(); ++k)
            if (std::string_view(values[k].name) == "coverage") coverageAt = k;
        ASSERT_LT(coverageAt, values.size());
        GrassUniforms centre = f.grass, wide = f.grass, thin = f.grass;
        // Fractional coverage's (pass 1 shades every fragment); the centre
        // ray alone where the pixel has no width.
        centre.coveragePass = wide.coveragePass = thin.coveragePass = 1;
        centre.pixelAngle = 0.0f;
        thin.pixelAngle = wide.pixelAngle * 1e-3f;
        const bool wantCurved = std::string_view(scene) == "crest";
        std::size_t grass = 0, moved = 0, thinMoved = 0, otherExit = 0, inside = 0;
        double worstThin = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = out.fb.index(x, y);
                if (out.coverage.draw[i] != raster::grassDrawIndex(f)) continue;
                ++grass;
                const sh::GrassInputs in = raster::capturedInputs(out.fb, i);
                const float c = raster::shadeGrassSteps(f, out.shadowMap, centre, in)[coverageAt];
                const float w = raster::shadeGrassSteps(f, out.shadowMap, wide, in)[coverageAt];
                const float t = raster::shadeGrassSteps(f, out.shadowMap, thin, in)[coverageAt];
                ASSERT_TRUE(w >= 0.0f && w <= 1.0f + 1e-6f) << scene << " " << i << " " << w;
                thinMoved += std::abs(t - c) > 0.02f;
                worstThin = std::max(worstThin, double(std::abs(t - c)));
                if (!(std::abs(w - c) > 0.05f)) continue;
                ++moved;
                otherExit += sh::layerRay(in, wide).px.curved != wantCurved;
                // Within three pixels of the outline: a pixel not wholly covered.
                bool nearOutline = false;
                for (int dy = -3; dy <= 3; ++dy)
                    for (int dx = -3; dx <= 3; ++dx) {
                        const int xx = x + dx, yy = y + dy;
                        nearOutline = nearOutline || xx < 0 || yy < 0 || xx >= W || yy >= H ||
                                      out.fb.color[out.fb.index(xx, yy)].w < 1.0f;
                    }
                inside += !nearOutline;
            }
        std::printf(
            "%s footprint: %zu of %zu grass pixels move by more than 0.05 (%zu ended otherwise, %zu off "
            "the outline); a thousandth as wide, %zu by more than 0.02 (worst %.4f)\n",
            scene, moved, grass, otherExit, inside, thinMoved, worstThin);
        EXPECT_GT(moved, 20u) << scene << ": the outline's pixels";
        EXPECT_EQ(otherExit, 0u) << scene
                                 << (wantCurved ? ": the curved top ends them" : ": the end wall does");
        EXPECT_EQ(inside, 0u) << scene << ": the outline alone";
        EXPECT_EQ(thinMoved, 0u) << scene << ": continuous in the pixel's width";
    }
}

// Fractional coverage's pass 2 draws only the proxy's triangles that may
// hold a partial fragment (Frame::partialPass, triangleMayHoldPartial): on
// every test scene, at its own size and at 480 x 320, the frame's colour,
// depth, draw and source triangle ids are the bits of pass 2 over every
// triangle, some triangles are left out, and on occluders (the depth offset
// on) most of pass 2's fragments with them. A camera moved without
// refreshPartialPass is refused, not drawn with a stale list.
TEST(Silhouettes, PassTwoDrawsOnlyTrianglesThatMayHoldAPartialFragment) {
    std::size_t kept = 0, total = 0;
#ifdef TURF_SANITIZED_BUILD
    const int sizes = 1;  // under the sanitizers each scene at its own size (the 480 x 320 frames: a minute)
#else
    const int sizes = 2;
#endif
    for (const std::string& name : test::allScenes())
        for (int size = 0; size < sizes; ++size) {
            Frame f = size ? test::fractionalFrame(name, 480, 320) : test::fractionalFrame(name);
            if (!f.effects.fractionalCoverage) continue;
            ASSERT_TRUE(f.partialPass) << name;
            Frame every = f;
            every.partialPass.reset();
            raster::RenderOptions opt;
            opt.coverage = true;
            const raster::RenderOutput a = raster::renderCpu(f, opt), b = raster::renderCpu(every, opt);
            const std::string at = name + (size ? " 480x320" : "");
            EXPECT_EQ(
                std::memcmp(a.fb.color.data(), b.fb.color.data(), a.fb.color.size() * sizeof(glm::vec4)), 0)
                << at;
            EXPECT_TRUE(test::sameBits(a.fb.depth, b.fb.depth)) << at;
            EXPECT_EQ(a.coverage.draw, b.coverage.draw) << at;
            EXPECT_EQ(a.coverage.source, b.coverage.source) << at;
            const std::size_t k = f.partialPass->triangles.size(), n = f.geometry.proxy.indices.size() / 3;
            std::printf(
                "%s: pass 2 draws %zu of %zu triangles; the frame shades %llu fragments, %llu with all\n",
                at.c_str(), k, n, (unsigned long long)a.stats.fragmentsShaded,
                (unsigned long long)b.stats.fragmentsShaded);
            kept += k;
            total += n;
            // With the depth offset every pass-2 fragment is shaded: there
            // the left-out triangles were most of the frame's work (31439
            // fragments against 58320 at 240 x 160).
            if (name == "occluders") {
                EXPECT_LT(double(a.stats.fragmentsShaded), 0.6 * double(b.stats.fragmentsShaded));
            }
        }
    EXPECT_LT(kept, total);
    Frame moved = test::fractionalFrame("crest");
    moved.scene.camera.position += glm::vec3(0.5f, 0.0f, 0.0f);
    refreshCameraAndSun(moved);
    EXPECT_NO_THROW(raster::renderCpu(moved));
    moved.grass.eye += glm::vec3(0.5f, 0.0f, 0.0f);
    EXPECT_THROW(raster::renderCpu(moved), std::logic_error);
}
