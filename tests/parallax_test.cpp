// Parallax-corrected view interpolation (shaders/grass_additions.glsl viewFootprints,
// grassViewTexels; docs/design.md §1.4): each sampled view is looked up
// where it saw the point the view ray meets.
#include <cmath>
#include <cstdio>
#include <cstring>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "raster/cpu_shaders.h"
#include "raster/renderer.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

sh::GrassDirections directionsOf(const Frame& f, const sh::GrassInputs& in) {
    const BtfTextures& t = f.btf;
    return sh::grassDirections(in, f.grass, t.views.topologySampler(), t.views.pointSampler(),
                               t.lights.topologySampler(), t.lights.pointSampler());
}

sh::GrassInputs inputsAt(glm::vec3 viewLocal) {
    sh::GrassInputs in{};
    in.uv = glm::vec2(0.3f, 0.6f);
    in.viewLocal = viewLocal;
    in.lightLocal = glm::normalize(glm::vec3(0.2f, -0.3f, 0.9f));
    in.worldPos = glm::vec3(0.075f, 0.15f, 0.06f);
    in.curvature = glm::vec3(0.0f);
    in.fragCoordZ = 0.5f;
    return in;
}

FloatImage rgb(const raster::Framebuffer& fb) {
    return firstChannels(raster::toImage(fb), 3);
}

}  // namespace

// By hand: the point lies t along the view ray, below = v.z t under the top
// at uv - v.xy t; view b saw it through the top at that point + vb.xy below / vb.z.
TEST(Parallax, EachViewIsLookedUpWhereItSawThePoint) {
    Frame f = test::loadFrame("flat_top");
    f.grass.parallax = 1;
    const sh::GrassInputs in = inputsAt(glm::normalize(glm::vec3(0.5f, 0.2f, 0.8f)));
    const sh::GrassDirections d = directionsOf(f, in);
    sh::GrassDepth z{};
    z.coverage = 0.3f;  // parallax reads the mean of the reached samples, not the coverage
    z.reached = 0.8f;
    z.distanceSum = 0.8f * 0.1f;  // 0.1 tile units along the ray (the mean of the reached samples)
    const sh::TexelFootprint own = sh::texelFootprint(in.uv, f.grass);
    const sh::PyramidLod level0{0, 0.0f};
    const sh::ViewFootprints vf =
        sh::viewFootprints(d, own, level0, in, z, f.grass, f.btf.views.pointSampler());
    const glm::dvec3 v = glm::normalize(glm::dvec3(in.viewLocal));
    const double h = double(f.grass.layerHeight) / double(f.grass.tileSize);
    const double t = std::min(0.1, 0.999 * h / v.z), below = v.z * t;
    int moved = 0;
    for (int b = 0; b < 3; ++b) {
        ASSERT_NE(d.view.w[b], 0.0f);
        const glm::dvec3 vb(f.views.directions[d.view.ids[b]]);
        const double u = double(in.uv.x) - v.x * t + vb.x * below / vb.z;
        const double w = double(in.uv.y) - v.y * t + vb.y * below / vb.z;
        EXPECT_NEAR(vf.uv[b].x, u, 2e-6) << "view " << d.view.ids[b];
        EXPECT_NEAR(vf.uv[b].y, w, 2e-6) << "view " << d.view.ids[b];
        const sh::TexelFootprint expect = sh::texelFootprint(vf.uv[b], f.grass);
        for (int k = 0; k < 4; ++k) EXPECT_EQ(vf.view[b].texel[k], expect.texel[k]);
        moved += std::abs(u - double(in.uv.x)) > 1e-3;
    }
    EXPECT_GE(moved, 2);  // the views do not see the point at uv

    // Off, or nothing reached: every view at the fragment's own footprint.
    for (int off = 0; off < 2; ++off) {
        sh::GrassParams p = f.grass;
        sh::GrassDepth none = z;
        if (off == 0)
            p.parallax = 0;
        else
            none.reached = 0.0f;
        const sh::ViewFootprints same =
            sh::viewFootprints(d, own, level0, in, none, p, f.btf.views.pointSampler());
        for (int b = 0; b < 3; ++b) {
            EXPECT_EQ(same.uv[b], in.uv);
            for (int k = 0; k < 4; ++k) EXPECT_EQ(same.view[b].texel[k], own.texel[k]);
        }
    }
}

// At a sampled view the point is seen where the fragment is: straight down
// (the zenith view, weight exactly 1) parallax changes no bit; off the
// sampled views it changes the colour.
TEST(Parallax, AtASampledViewItChangesNoBit) {
    Frame f = test::loadFrame("flat_top");
    raster::ShadowMap none;
    for (glm::vec3 v : {glm::vec3(0, 0, 1), glm::normalize(glm::vec3(0.5f, 0.2f, 0.8f))}) {
        const sh::GrassInputs in = inputsAt(v);
        f.grass.parallax = 0;
        const sh::GrassFragment off = raster::shadeGrass(f, none, in);
        f.grass.parallax = 1;
        const sh::GrassFragment on = raster::shadeGrass(f, none, in);
        const bool same = std::memcmp(&off.color, &on.color, sizeof off.color) == 0;
        if (v.z == 1.0f)
            EXPECT_TRUE(same) << "zenith: " << off.color.x << " vs " << on.color.x;
        else
            EXPECT_FALSE(same) << "an oblique view must move the lookups";
        EXPECT_EQ(off.depth, on.depth);  // the depth step is the same
    }
}

// What it is for: blending three views 30 degrees apart ghosts the blades;
// aligned, the picture is closer to the truth's (structure: SSIM).
TEST(Parallax, CloserToTheTruthOnAFlatField) {
    BakeConfig c = presetConfig("demo");           // the demo's tile, 64^2 texels: fine enough to show blades
    c.viewRings = presetConfig("test").viewRings;  // 0, 30, 60, 75 degrees
    c.lightRings = presetConfig("test").lightRings;
    c.samplesPerTexel = 4;
    c.turnedContext = false;  // the periodic tile the measurements below were made with
    const BtfAsset asset = bakeInMemory(c);
    Scene s = readScene(test::sceneFile("flat_top"));
    s.grass.btf = "preset:demo";
    TruthOptions o;
    o.samplesPerPixel = 16;
    o.progress = false;
    const FloatImage truth = renderGroundTruth(prepareFrame(s, asset), c, o);
    ImageError e[2];
    for (int k = 0; k < 2; ++k) {
        s.grass.parallax = k == 1;
        e[k] = compareImages(rgb(raster::renderCpu(prepareFrame(s, asset)).fb), truth);
    }
    std::printf(
        "flat_top against a 16-path truth: parallax off rmse %.4f ssim %.3f, on rmse %.4f ssim %.3f\n",
        e[0].rmse, e[0].ssim, e[1].rmse, e[1].ssim);
    EXPECT_GT(e[1].ssim, e[0].ssim + 0.02);
    EXPECT_LT(e[1].rmse, e[0].rmse);
}
