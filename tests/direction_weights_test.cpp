// Property tests of the three-direction interpolation (docs/design.md §2), run
// through the shader's own code compiled as C++.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "base/denormals.h"
#include "btf/direction_set.h"
#include "btf/direction_textures.h"
#include "btf/shader_cpu.h"

using namespace turf;

namespace {

struct Sets : ::testing::Test {
    void SetUp() override { flushDenormals(); }
    DirectionSet views = makeDirectionSet(bonnViewRings());
    DirectionSet lights = makeDirectionSet(defaultLightRings());
    DirectionTextures viewTex = packDirectionSet(views);
    DirectionTextures lightTex = packDirectionSet(lights);
};

// Expands weights to a dense vector over the set.
std::vector<double> dense(const DirectionSample& w, int n) {
    std::vector<double> v(n, 0.0);
    for (int k = 0; k < 3; ++k) v[w.ids[k]] += double(w.w[k]);
    return v;
}

void expectValid(const DirectionSample& w, int n) {
    float sum = 0;
    for (int k = 0; k < 3; ++k) {
        EXPECT_GE(w.ids[k], 0);
        EXPECT_LT(w.ids[k], n);
        EXPECT_TRUE(std::isfinite(w.w[k]));
        EXPECT_GE(w.w[k], 0.0f);
        sum += w.w[k];
    }
    EXPECT_NEAR(sum, 1.0f, 2e-7f);
}

glm::vec3 fromAngles(double thetaDeg, double phiDeg) {
    double t = thetaDeg * M_PI / 180, p = phiDeg * M_PI / 180;
    return glm::vec3(float(std::sin(t) * std::cos(p)), float(std::sin(t) * std::sin(p)), float(std::cos(t)));
}

}  // namespace

TEST_F(Sets, SizesAndTriangulationCoverTheHull) {
    EXPECT_EQ(views.size(), 81);
    EXPECT_EQ(lights.size(), 21);
    // Euler: a triangulation of n points with h on the hull has 2n - h - 2 triangles.
    EXPECT_EQ(int(views.triangles.size()), 2 * 81 - int(views.hull.size()) - 2);
    EXPECT_EQ(views.hull.size(), 24u);
    EXPECT_EQ(int(lights.triangles.size()), 2 * 21 - int(lights.hull.size()) - 2);
}

TEST_F(Sets, OneHotAtEverySample) {
    for (const auto* s : {&views, &lights}) {
        const DirectionTextures& tex = s == &views ? viewTex : lightTex;
        for (int i = 0; i < s->size(); ++i) {
            auto w = directionWeights(tex, s->directions[i]);
            auto d = dense(w, s->size());
            for (int j = 0; j < s->size(); ++j) EXPECT_EQ(d[j], i == j ? 1.0 : 0.0) << i << " " << j;
        }
    }
}

TEST_F(Sets, WeightsAreNonNegativeAndSumToOne) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 20000; ++i) {
        glm::vec3 d(u(rng), u(rng), u(rng));
        expectValid(directionWeights(viewTex, d), views.size());
        expectValid(directionWeights(lightTex, d), lights.size());
    }
}

TEST_F(Sets, ReproducesDirectionsInsideTheHull) {
    // Barycentric weights reproduce the paraboloid point exactly (to rounding).
    // The hull is the 24-gon of the 75 degree ring: its chords dip to 74.5
    // degrees, so points up to 74 are inside it.
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> th(0, 74.0), ph(0, 360);
    for (int i = 0; i < 5000; ++i) {
        glm::vec3 d = fromAngles(th(rng), ph(rng));
        auto w = directionWeights(viewTex, d);
        glm::vec2 p = paraboloidPoint(d), q(0);
        for (int k = 0; k < 3; ++k) q += views.points[w.ids[k]] * w.w[k];
        EXPECT_NEAR(p.x, q.x, 1e-6);
        EXPECT_NEAR(p.y, q.y, 1e-6);
    }
}

TEST_F(Sets, ContinuousInFineSweeps) {
    // Azimuth sweeps at many polar angles, including beyond the last ring and
    // below the horizon: no weight jumps by more than a step's worth.
    for (double theta :
         {0.5, 7.5, 15.0, 22.0, 44.99, 45.0, 60.0, 74.99, 75.0, 75.01, 82.0, 89.9, 90.0, 100.0}) {
        std::vector<double> prev;
        for (int k = 0; k <= 7200; ++k) {
            auto d = dense(directionWeights(viewTex, fromAngles(theta, k * 0.05)), views.size());
            if (!prev.empty()) {
                double jump = 0;
                for (int j = 0; j < views.size(); ++j) jump = std::max(jump, std::abs(d[j] - prev[j]));
                ASSERT_LT(jump, 0.02) << "theta " << theta << " phi " << k * 0.05;
            }
            prev = d;
        }
    }
    // Polar sweeps through the pole, across every ring and the hull.
    for (double phi : {0.0, 7.0, 10.0, 33.3, 90.0, 181.0}) {
        std::vector<double> prev;
        for (int k = -1800; k <= 1800; ++k) {
            double t = k * 0.05;
            auto d = dense(directionWeights(viewTex, fromAngles(std::abs(t), t < 0 ? phi + 180 : phi)),
                           views.size());
            if (!prev.empty()) {
                double jump = 0;
                for (int j = 0; j < views.size(); ++j) jump = std::max(jump, std::abs(d[j] - prev[j]));
                ASSERT_LT(jump, 0.02) << "phi " << phi << " theta " << t;
            }
            prev = d;
        }
    }
}

TEST_F(Sets, NeighbouringTrianglesAgreeOnSharedEdges) {
    // Points on every interior edge, evaluated in both triangles' barycentric
    // coordinates, give the same weights to within a few ULP.
    for (std::size_t a = 0; a < views.triangles.size(); ++a)
        for (std::size_t b = a + 1; b < views.triangles.size(); ++b) {
            std::vector<int> shared;
            for (int i : views.triangles[a])
                for (int j : views.triangles[b])
                    if (i == j) shared.push_back(i);
            if (shared.size() != 2) continue;
            for (float t : {0.1f, 0.37f, 0.5f, 0.81f}) {
                glm::vec2 p = views.points[shared[0]] * (1 - t) + views.points[shared[1]] * t;
                for (std::size_t tri : {a, b}) {
                    auto T = views.triangles[tri];
                    auto w =
                        shader::barycentric(p, views.points[T[0]], views.points[T[1]], views.points[T[2]]);
                    std::vector<double> d(views.size(), 0.0);
                    for (int k = 0; k < 3; ++k) d[T[k]] += double(w[k]);
                    EXPECT_NEAR(d[shared[0]], 1 - t, 2e-6);
                    EXPECT_NEAR(d[shared[1]], t, 2e-6);
                }
            }
        }
}

TEST_F(Sets, BeyondTheLastRingUsesTheHullEdge) {
    // Steeper than 75 degrees and below the horizon: only last-ring samples,
    // two of them, with the weights of the nearest hull point.
    for (double theta : {76.0, 80.0, 89.0, 90.0, 120.0, 179.0}) {
        for (double phi : {0.0, 5.0, 7.5, 200.0}) {
            auto w = directionWeights(viewTex, fromAngles(theta, phi));
            expectValid(w, views.size());
            for (int k = 0; k < 3; ++k) {
                if (w.w[k] > 0) {
                    EXPECT_GE(w.ids[k], 81 - 24) << theta << " " << phi;
                }
            }
        }
    }
    // At an azimuth of a last-ring sample: that sample alone.
    auto w = directionWeights(viewTex, fromAngles(85, 15));
    auto d = dense(w, views.size());
    EXPECT_NEAR(d[81 - 24 + 1], 1.0, 1e-6);
}

TEST_F(Sets, DefinedForNonFiniteZeroAndDenormalInput) {
    const float inf = std::numeric_limits<float>::infinity(), nan = std::nanf("");
    const float den = std::numeric_limits<float>::denorm_min();
    for (glm::vec3 d : {glm::vec3(nan, 0, 1), glm::vec3(0, 0, nan), glm::vec3(inf, 0, 1),
                        glm::vec3(-inf, inf, 0), glm::vec3(0), glm::vec3(den, den, den), glm::vec3(0, 0, -1),
                        glm::vec3(1e-30f, 0, 1e-30f), glm::vec3(3e38f, 3e38f, 3e38f)}) {
        auto w = directionWeights(viewTex, d);
        expectValid(w, views.size());
    }
    // Non-finite, zero and straight-down vectors all mean the pole.
    auto d = dense(directionWeights(viewTex, glm::vec3(nan, 0, 1)), views.size());
    EXPECT_EQ(d[0], 1.0);
}

TEST(Triangulation, GridListsEveryContainingTriangle) {
    DirectionSet s = makeDirectionSet(bonnViewRings());
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-0.76f, 0.76f);
    for (int i = 0; i < 20000; ++i) {
        glm::vec2 p(u(rng), u(rng));
        int g = s.grid.size;
        int cx = std::clamp(int(std::floor((p.x + 1) * 0.5f * g)), 0, g - 1);
        int cy = std::clamp(int(std::floor((p.y + 1) * 0.5f * g)), 0, g - 1);
        auto cell = s.grid.cells[cy * g + cx];
        for (std::size_t t = 0; t < s.triangles.size(); ++t) {
            auto T = s.triangles[t];
            auto b = shader::barycentric(p, s.points[T[0]], s.points[T[1]], s.points[T[2]]);
            if (std::min({b.x, b.y, b.z}) < 1e-4f) continue;
            bool listed = false;
            for (int k = 0; k < cell[1]; ++k) listed |= s.grid.list[cell[0] + k] == int(t);
            EXPECT_TRUE(listed) << "triangle " << t << " missing from cell " << cx << "," << cy;
        }
    }
}
