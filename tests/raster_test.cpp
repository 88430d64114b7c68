// Rasterization rules (docs/design.md §8): fill rule, watertight coverage,
// degenerate input, clipping, perspective-correct interpolation.
#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include <gtest/gtest.h>

#include <glm/vec2.hpp>

#include "raster/rasterizer.h"

using namespace turf::raster;

namespace {

// A clip-space vertex from window coordinates (w = 1, so no perspective).
ClipVertex win(float x, float y, int W, int H, float z = 0.0f, float w = 1.0f) {
    ClipVertex v;
    v.position = glm::vec4((2.0f * x / float(W) - 1.0f) * w, (2.0f * y / float(H) - 1.0f) * w, z * w, w);
    return v;
}

// How many of the given triangles cover each pixel.
std::vector<int> coverageCount(const std::vector<std::array<ClipVertex, 3>>& tris, int W, int H,
                               int* dropped = nullptr) {
    std::vector<int> count(std::size_t(W) * H, 0);
    int nDropped = 0;
    for (const auto& t : tris) {
        std::vector<SetupTriangle> st;
        setupTriangle(t[0], t[1], t[2], 0, W, H, 0, st);
        if (st.empty()) ++nDropped;
        for (const SetupTriangle& s : st)
            for (int y = s.minY; y <= s.maxY; ++y)
                for (int x = s.minX; x <= s.maxX; ++x)
                    if (s.covers(x, y)) ++count[std::size_t(y) * W + x];
    }
    if (dropped) *dropped = nDropped;
    return count;
}

}  // namespace

TEST(Raster, SnapRoundsHalfToEvenWithPixelCentresOnIntegers) {
    EXPECT_EQ(snap(0.5f), 0);  // the centre of pixel 0
    EXPECT_EQ(snap(1.5f), 256);
    EXPECT_EQ(snap(0.5f + 1.0f / 512), 0);  // exactly half a step: to even
    EXPECT_EQ(snap(0.5f + 3.0f / 512), 2);
    EXPECT_EQ(snap(-0.5f), -256);
}

TEST(Raster, FillRuleLeftAndBottomEdgesIn) {
    const int W = 8, H = 8;
    // A square from pixel centre (1,1) to (5,5) as two triangles: centres on
    // its left and bottom edges are in, on its right and top edges out.
    auto c = coverageCount({{win(1.5f, 1.5f, W, H), win(5.5f, 1.5f, W, H), win(5.5f, 5.5f, W, H)},
                            {win(1.5f, 1.5f, W, H), win(5.5f, 5.5f, W, H), win(1.5f, 5.5f, W, H)}},
                           W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            bool inside = x >= 1 && x < 5 && y >= 1 && y < 5;
            EXPECT_EQ(c[std::size_t(y) * W + x], inside ? 1 : 0) << x << "," << y;
        }
}

TEST(Raster, JitteredGridCoversEveryPixelExactlyOnce) {
    const int W = 97, H = 61, N = 23;
    std::mt19937 rng(5);
    // Small enough that every quad stays convex, so both diagonals are valid.
    std::uniform_real_distribution<float> jitter(-0.2f, 0.2f);
    // Grid points beyond the viewport so that every pixel is inside the mesh;
    // interior points jittered, some exactly on pixel centres.
    std::vector<glm::vec2> p((N + 1) * (N + 1));
    for (int j = 0; j <= N; ++j)
        for (int i = 0; i <= N; ++i) {
            float x = -3.0f + (W + 6.0f) * float(i) / N, y = -3.0f + (H + 6.0f) * float(j) / N;
            if (i > 0 && i < N && j > 0 && j < N) {
                if ((i + j) % 5 == 0)
                    x = std::floor(x) + 0.5f, y = std::floor(y) + 0.5f;
                else
                    x += jitter(rng) * (W / float(N)), y += jitter(rng) * (H / float(N));
            }
            p[j * (N + 1) + i] = {x, y};
        }
    std::vector<std::array<ClipVertex, 3>> tris;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
            auto v = [&](int a, int b) { return win(p[b * (N + 1) + a].x, p[b * (N + 1) + a].y, W, H); };
            // Alternate the diagonal and the winding: both orientations must work.
            if ((i + j) % 2) {
                tris.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
                tris.push_back({v(i, j), v(i, j + 1), v(i + 1, j + 1)});
            } else {
                tris.push_back({v(i, j), v(i + 1, j), v(i, j + 1)});
                tris.push_back({v(i + 1, j), v(i + 1, j + 1), v(i, j + 1)});
            }
        }
    auto c = coverageCount(tris, W, H);
    for (std::size_t k = 0; k < c.size(); ++k) ASSERT_EQ(c[k], 1) << "pixel " << k % W << "," << k / W;
}

TEST(Raster, FanAroundASharedVertexIsWatertight) {
    // 64 slivers meeting at one pixel centre: every pixel of the disc once.
    const int W = 64, H = 64;
    std::vector<std::array<ClipVertex, 3>> tris;
    const glm::vec2 c(32.5f, 32.5f);
    for (int k = 0; k < 64; ++k) {
        double a0 = 2 * M_PI * k / 64, a1 = 2 * M_PI * (k + 1) / 64;
        tris.push_back({win(c.x, c.y, W, H),
                        win(c.x + 40 * float(std::cos(a0)), c.y + 40 * float(std::sin(a0)), W, H),
                        win(c.x + 40 * float(std::cos(a1)), c.y + 40 * float(std::sin(a1)), W, H)});
    }
    auto cnt = coverageCount(tris, W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            double r = std::hypot(x + 0.5 - double(c.x), y + 0.5 - double(c.y));
            if (r < 38) {
                EXPECT_EQ(cnt[std::size_t(y) * W + x], 1) << x << "," << y;
            }
        }
}

TEST(Raster, DegenerateTrianglesCoverNothing) {
    const int W = 16, H = 16;
    int dropped = 0;
    auto c = coverageCount({{win(2, 2, W, H), win(10, 10, W, H), win(6, 6, W, H)},            // collinear
                            {win(3, 3, W, H), win(3, 3, W, H), win(3, 3, W, H)},              // a point
                            {win(1, 1, W, H), win(14, 1.001f, W, H), win(1, 1.002f, W, H)}},  // sliver
                           W, H, &dropped);
    EXPECT_GE(dropped, 2);
    for (int v : c) EXPECT_EQ(v, 0);
}

TEST(Raster, HugeCoordinatesAreClippedToTheGuardBandAndStayWatertight) {
    const int W = 32, H = 32;
    const float big = 1e9f;
    auto c = coverageCount({{win(-big, -big, W, H), win(big, -big, W, H), win(big, big, W, H)},
                            {win(-big, -big, W, H), win(big, big, W, H), win(-big, big, W, H)}},
                           W, H);
    for (int v : c) EXPECT_EQ(v, 1);
}

TEST(Raster, TrianglesCrossingTheNearPlaneAreClippedNotDropped) {
    // A floor plane seen by a camera: one vertex behind the eye (w < 0).
    const int W = 32, H = 32;
    ClipVertex a, b, cc;
    a.position = {-1, -1, -0.5f, 1};  // in front
    b.position = {1, -1, -0.5f, 1};
    cc.position = {0, 2, 3, -1};  // behind the eye
    std::vector<SetupTriangle> st;
    setupTriangle(a, b, cc, 0, W, H, 0, st);
    ASSERT_FALSE(st.empty());
    for (const auto& s : st) EXPECT_TRUE(s.clipped);
    int covered = 0;
    for (const auto& s : st)
        for (int y = s.minY; y <= s.maxY; ++y)
            for (int x = s.minX; x <= s.maxX; ++x) covered += s.covers(x, y);
    EXPECT_GT(covered, 0);
    // Entirely behind: nothing.
    a.position.w = b.position.w = -1;
    a.position.z = b.position.z = 2;
    st.clear();
    setupTriangle(a, b, cc, 0, W, H, 0, st);
    EXPECT_TRUE(st.empty());
}

TEST(Raster, PerspectiveCorrectInterpolationMatchesTheAnalyticValue) {
    // A quad receding in depth: the interpolated attribute (a world
    // coordinate) must match the ray-plane intersection at each pixel centre.
    const int W = 64, H = 64;
    const float n = 0.1f;
    auto project = [&](glm::vec3 p) {  // simple perspective, fov 90 degrees
        ClipVertex v;
        v.position = glm::vec4(p.x, p.y, (p.z * -1.0f) * 1.0f - 2 * n, -p.z);
        v.varyings[0] = p.y;
        return v;
    };
    // Floor y = -1 from z = -1 to z = -20.
    ClipVertex v0 = project({-2, -1, -1}), v1 = project({2, -1, -1}), v2 = project({2, -1, -20}),
               v3 = project({-2, -1, -20});
    for (auto* v : {&v0, &v1, &v2, &v3}) v->varyings[0] = -v->position.w;  // attribute: world z
    std::vector<SetupTriangle> st;
    setupTriangle(v0, v1, v2, 1, W, H, 0, st);
    setupTriangle(v0, v2, v3, 1, W, H, 0, st);
    int checked = 0;
    for (const auto& s : st)
        for (int y = s.minY; y <= s.maxY; ++y)
            for (int x = s.minX; x <= s.maxX; ++x) {
                if (!s.covers(x, y)) continue;
                float ow = std::fma(s.dady[1], float(y), std::fma(s.dadx[1], float(x), s.a0[1]));
                float a = std::fma(s.dady[0], float(y), std::fma(s.dadx[0], float(x), s.a0[0])) * (1.0f / ow);
                // Pixel centre -> ndc y -> the floor y = -1 is hit at z = 1 / ndc_y.
                double ndcY = (y + 0.5) / H * 2 - 1;
                double z = 1.0 / ndcY;  // negative
                EXPECT_NEAR(a, z, 2e-5 * std::abs(z)) << x << "," << y;
                ++checked;
            }
    EXPECT_GT(checked, 300);
}

TEST(Raster, FramebufferDepthTestAndDiscard) {
    // Two overlapping triangles: the nearer wins whatever the order; a
    // program that discards leaves the pixel untouched.
    struct Solid : FragmentProgram {
        glm::vec4 c;
        bool discard;
        Solid(glm::vec4 col, bool d) : c(col), discard(d) {}
        bool shade(FragmentContext& f) const override {
            f.fragColor = c;
            return !discard;
        }
        bool writesDepth() const override { return false; }
    };
    Solid red({1, 0, 0, 1}, false), green({0, 1, 0, 1}, false), nothing({0, 0, 1, 1}, true);
    const int W = 8, H = 8;
    auto quad = [&](float z, const FragmentProgram* prog) {
        Draw d;
        d.program = prog;
        d.vertices = {win(0, 0, W, H, z), win(8, 0, W, H, z), win(8, 8, W, H, z), win(0, 8, W, H, z)};
        d.indices = {0, 1, 2, 0, 2, 3};
        return d;
    };
    for (bool nearFirst : {true, false}) {
        Framebuffer fb(W, H, glm::vec4(0));
        std::vector<Draw> draws;
        if (nearFirst) {
            draws.push_back(quad(-0.5f, &red));
            draws.push_back(quad(0.5f, &green));
        } else {
            draws.push_back(quad(0.5f, &green));
            draws.push_back(quad(-0.5f, &red));
        }
        draws.push_back(quad(-0.9f, &nothing));
        rasterize(fb, draws);
        for (const auto& c : fb.color) EXPECT_EQ(c, glm::vec4(1, 0, 0, 1));
        for (float d : fb.depth) EXPECT_FLOAT_EQ(d, 0.25f);
    }
}

TEST(Raster, GroupsSpanTrianglesAndEachPixelSeesItsFragmentsInOrder) {
    // One draw: a near 3 x 3 quad, the same quad farther, then one beside
    // them. Groups run across triangles (the near quad's two triangles are
    // shaded together), but a fragment at a pixel the group holds sends it
    // on first, so the far quad meets the near one's depth and is rejected
    // early, every fragment of it, as one fragment at a time would be.
    struct Counting : FragmentProgram {
        mutable int shaded = 0, largestGroup = 0;
        bool shade(FragmentContext& f) const override {
            f.fragColor = glm::vec4(1);
            ++shaded;
            return true;
        }
        void shadeGroup(FragmentContext* f, int n, bool* keep) const override {
            largestGroup = std::max(largestGroup, n);
            FragmentProgram::shadeGroup(f, n, keep);
        }
        bool writesDepth() const override { return false; }
    };
    const int W = 16, H = 16;
    Counting prog;
    Draw d;
    d.program = &prog;
    auto quad = [&](float x0, float z) {
        const auto base = std::uint32_t(d.vertices.size());
        for (auto [x, y] : {std::pair{x0, 0.0f}, {x0 + 3, 0.0f}, {x0 + 3, 3.0f}, {x0, 3.0f}})
            d.vertices.push_back(win(x, y, W, H, z));
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) d.indices.push_back(base + i);
    };
    quad(0, -0.5f);
    quad(0, 0.5f);
    quad(8, 0.5f);
    Framebuffer fb(W, H, glm::vec4(0));
    RasterStats stats;
    rasterize(fb, {d}, &stats);
    EXPECT_EQ(stats.fragmentsShaded, 18u);
    EXPECT_EQ(stats.fragmentsEarlyRejected, 9u);
    EXPECT_EQ(prog.shaded, 18);
    EXPECT_GE(prog.largestGroup, 9);  // both triangles of a quad in one group
    EXPECT_FLOAT_EQ(fb.depth[0], 0.25f);
}
