// The stability suite (docs/stability.md): hard inputs that must stay
// numerically stable, each with a defined result.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "bake/bake.h"
#include "base/denormals.h"
#include "raster/cpu_shaders.h"
#include "raster/rasterizer.h"
#include "raster/renderer.h"
#include "test_support.h"

using namespace turf;
namespace sh = turf::shader;

namespace {

sh::GrassParams footprintParams(int w, int h, bool blend = true) {
    sh::GrassParams p{};
    p.btfWidth = w;
    p.btfHeight = h;
    p.seamBlending = blend ? 1 : 0;
    return p;
}

// Where the footprint's weights put the sample, in texels (wrap-aware).
double footprintCentre(const sh::TexelFootprint& f, int w) {
    double x = double(f.texel[0].x + f.w[1] + f.w[3]);  // x0 + ax
    return std::fmod(x + 0.5 + w, double(w));
}

}  // namespace

TEST(TextureCoordinates, ExactlyZeroOneNegativeAndFarFromTheOrigin) {
    flushDenormals();
    const int W = 128;
    auto p = footprintParams(W, W);
    for (float u : {0.0f, 1.0f, -1.0f, 0.5f / W, 1.0f - 0.5f / W, -0.25f, -1e-7f, 1e-7f}) {
        sh::TexelFootprint f = sh::texelFootprint(glm::vec2(u, u), p);
        float sum = 0;
        for (int k = 0; k < 4; ++k) {
            EXPECT_GE(f.texel[k].x, 0);
            EXPECT_LT(f.texel[k].x, W);
            EXPECT_GE(f.w[k], 0.0f);
            sum += f.w[k];
        }
        EXPECT_NEAR(sum, 1.0f, 1e-6f) << u;
        double want = std::fmod(double(u) * W + 1000.0 * W, double(W));
        double got = footprintCentre(f, W);
        double err = std::min(std::abs(got - want), W - std::abs(got - want));
        EXPECT_LT(err, 1e-3) << u;
    }
    // A terrain of kilometres at 0.25 m tiles: tile coordinates up to 4000.
    // Float keeps the sample within 0.07 texels of where it should be (128
    // texels a tile): bounded, and the weights still sum to 1.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> frac(0, 1);
    double worst = 0;
    for (int i = 0; i < 2000; ++i) {
        double exact = 4000.0 + frac(rng);
        float u = float(exact);
        sh::TexelFootprint f = sh::texelFootprint(glm::vec2(u, 0.5f), p);
        double want = std::fmod(double(u) * W, double(W));  // where the float coordinate points
        double got = footprintCentre(f, W);
        worst = std::max(worst, std::min(std::abs(got - want), W - std::abs(got - want)));
        double wantExact = std::fmod(exact * W, double(W));
        EXPECT_LT(std::min(std::abs(got - wantExact), W - std::abs(got - wantExact)), 0.07);
    }
    EXPECT_LT(worst, 0.07);
}

TEST(Rasterization, VerticesApproachingTheEyeStayFinite) {
    const int W = 64, H = 64;
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 3000; ++i) {
        raster::ClipVertex v[3];
        for (auto& x : v) {
            float w = std::pow(10.0f, -8.0f * std::abs(u(rng)));  // w from 1 down to 1e-8
            if (u(rng) < -0.8f) w = -w;                           // some behind the eye
            x.position = glm::vec4(u(rng) * 2, u(rng) * 2, u(rng) * w, w);
            x.varyings[0] = u(rng);
        }
        std::vector<raster::SetupTriangle> st;
        raster::setupTriangle(v[0], v[1], v[2], 1, W, H, 0, st);
        for (const auto& s : st)
            for (int k = 0; k < s.numPlanes; ++k) {
                ASSERT_TRUE(std::isfinite(s.a0[k]) && std::isfinite(s.dadx[k]) && std::isfinite(s.dady[k]));
            }
    }
}

TEST(Rasterization, DepthKeepsItsOrderNearTheFarPlane) {
    // Two parallel quads at 99 % and 99.5 % of the far distance: the nearer
    // wins on every pixel.
    const float n = 0.05f, f = 500.0f;
    glm::mat4 proj = glm::mat4(1);
    proj[2][2] = -(f + n) / (f - n);
    proj[2][3] = -1;
    proj[3][2] = -2 * f * n / (f - n);
    proj[3][3] = 0;
    auto quad = [&](float z, const raster::FragmentProgram* prog) {
        raster::Draw d;
        d.program = prog;
        for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)}) {
            raster::ClipVertex v;
            v.position = proj * glm::vec4(c.x * -z, c.y * -z, z, 1);
            d.vertices.push_back(v);
        }
        d.indices = {0, 1, 2, 0, 2, 3};
        return d;
    };
    struct Solid : raster::FragmentProgram {
        glm::vec4 c;
        explicit Solid(glm::vec4 col) : c(col) {}
        bool shade(raster::FragmentContext& fc) const override {
            fc.fragColor = c;
            return true;
        }
        bool writesDepth() const override { return false; }
    };
    Solid nearer({1, 0, 0, 1}), farther({0, 1, 0, 1});
    for (bool nearFirst : {true, false}) {
        raster::Framebuffer fb(32, 32, glm::vec4(0));
        std::vector<raster::Draw> draws;
        draws.push_back(quad(nearFirst ? -0.99f * f : -0.995f * f, nearFirst ? &nearer : &farther));
        draws.push_back(quad(nearFirst ? -0.995f * f : -0.99f * f, nearFirst ? &farther : &nearer));
        raster::rasterize(fb, draws);
        for (const auto& c : fb.color) ASSERT_EQ(c, glm::vec4(1, 0, 0, 1));
        for (float d : fb.depth) ASSERT_LT(d, 1.0f);
    }
}

TEST(DepthOffset, NearTheNearPlaneAndBeyondTheFarPlaneIsDefined) {
    flushDenormals();
    Frame fr = test::loadFrame("occluders");
    sh::GrassParams p{};
    p.viewProj = fr.grass.viewProj;
    p.eye = fr.grass.eye;
    p.tileSize = fr.grass.tileSize;
    p.layerHeight = fr.grass.layerHeight;
    p.depthOffset = 1;
    const glm::vec3 forward = glm::normalize(fr.scene.camera.lookAt - fr.scene.camera.position);
    for (float dist : {fr.scene.camera.nearPlane * 1.001f, 1.0f, 0.999f * fr.scene.camera.farPlane,
                       2.0f * fr.scene.camera.farPlane}) {
        glm::vec3 wp = fr.grass.eye + forward * dist;
        glm::vec4 c = p.viewProj * glm::vec4(wp, 1);
        float z = c.z / c.w * 0.5f + 0.5f;
        float d = sh::offsetDepth(wp, glm::vec3(0, 0, 1), glm::vec2(1.0f, 0.3f), z, p);
        EXPECT_TRUE(std::isfinite(d)) << dist;
        EXPECT_GE(d, z) << "the offset only moves away from the eye";
    }
    // No coverage (every sample -1), or a zero view vector: the fragment
    // keeps its own depth.
    EXPECT_EQ(sh::offsetDepth(glm::vec3(1, 1, 0), glm::vec3(0, 0, 1), glm::vec2(0.0f, 0.0f), 0.25f, p),
              0.25f);
    float d = sh::offsetDepth(fr.grass.eye + forward, glm::vec3(0), glm::vec2(1.0f, 0.5f), 0.3f, p);
    EXPECT_TRUE(std::isfinite(d));
}

TEST(Bake, TheTilingIsPeriodicAcrossTheTileEdge) {
    // Shift every blade by exactly one texel: the depth maps (centre rays,
    // no jitter) shift by one texel with wrap-around, blades on and across
    // the tile edge included.
    BakeConfig c = presetConfig("test");
    c.width = c.height = 32;
    c.storeImages = false;
    BakeConfig s = c;
    s.tile.offset = {1.0f / 32.0f, 0.0f};
    BtfAsset a = bakeInMemory(c), b = bakeInMemory(s);
    const int W = 32, T = W * W;
    std::size_t same = 0, total = 0;
    for (int v = 0; v < a.views.size(); ++v)
        for (int y = 0; y < W; ++y)
            for (int x = 0; x < W; ++x) {
                float da = a.depth[std::size_t(v) * T + y * W + x];
                float db = b.depth[std::size_t(v) * T + y * W + (x + 1) % W];
                ++total;
                same += (da == -1.0f && db == -1.0f) || std::abs(da - db) < 1e-4f;
            }
    EXPECT_GT(double(same) / double(total), 0.998) << same << " of " << total;
    for (float d : a.depth) ASSERT_TRUE(d == -1.0f || (d >= 0 && std::isfinite(d)));
}

TEST(Bake, GrazingRaysAtTheLastRingAndZeroWidthTipsStayFinite) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {60, 6}, {89, 8}};  // almost horizontal views
    c.lightRings = {{0, 1}, {89.5f, 6}};
    c.tile.segments = 1;  // one triangle per blade, down to its tip
    c.coefficients = {8, 2, 2};
    c.storeImages = true;
    BtfAsset a = bakeInMemory(c);
    for (float v : a.images) ASSERT_TRUE(std::isfinite(v) && v >= 0);
    for (float d : a.depth) ASSERT_TRUE(d == -1.0f || (d >= 0 && std::isfinite(d)));
    for (const auto& ch : a.channels)
        for (float w : ch.weights) ASSERT_TRUE(std::isfinite(w));
}
