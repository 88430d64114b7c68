// PCA (paper §3.2): analytic cases first (docs/style.md §10), then the error
// against Eigen's exact BDCSVD on the same matrix.
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "bake/pca.h"

using namespace turf;

namespace {

std::vector<float> randomLowRank(int T, int M, int rank, unsigned seed, double noise = 0) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, 1);
    Eigen::MatrixXd A(T, rank), B(rank, M);
    for (int i = 0; i < T; ++i)
        for (int k = 0; k < rank; ++k) A(i, k) = n(rng) / (1 + k);
    for (int k = 0; k < rank; ++k)
        for (int j = 0; j < M; ++j) B(k, j) = n(rng);
    Eigen::MatrixXd F = A * B;
    std::vector<float> f(std::size_t(T) * M);
    for (int j = 0; j < M; ++j)
        for (int i = 0; i < T; ++i) f[std::size_t(j) * T + i] = float(F(i, j) + 0.5 + noise * n(rng));
    return f;
}

double reconstructionRmse(const std::vector<float>& F, const PcaResult& r, int T, int M, int c) {
    double e = 0;
    for (int m = 0; m < M; ++m)
        for (int t = 0; t < T; ++t) {
            double v = double(r.mean[t]);
            for (int k = 0; k < c; ++k)
                v += double(r.eigen[std::size_t(k) * T + t]) * double(r.weights[std::size_t(m) * c + k]);
            double d = v - double(F[std::size_t(m) * T + t]);
            e += d * d;
        }
    return std::sqrt(e / (double(T) * M));
}

double maxOrthonormalityError(const PcaResult& r, int T, int c) {
    double worst = 0;
    for (int a = 0; a < c; ++a)
        for (int b = 0; b < c; ++b) {
            double d = 0;
            for (int t = 0; t < T; ++t)
                d += double(r.eigen[std::size_t(a) * T + t]) * double(r.eigen[std::size_t(b) * T + t]);
            worst = std::max(worst, std::abs(d - (a == b ? 1.0 : 0.0)));
        }
    return worst;
}

}  // namespace

TEST(Pca, RankKMatrixIsReconstructedExactly) {
    const int T = 300, M = 80, rank = 5;
    auto F = randomLowRank(T, M, rank, 1);
    PcaResult r = computePca(F, T, M, rank);
    EXPECT_LT(reconstructionRmse(F, r, T, M, rank), 1e-5);
    EXPECT_LT(maxOrthonormalityError(r, T, rank), 1e-5);
    EXPECT_GT(r.energy, 1 - 1e-9);
}

TEST(Pca, MoreComponentsThanTheRankGetAnOrthonormalCompletion) {
    const int T = 200, M = 60, rank = 3, c = 12;
    auto F = randomLowRank(T, M, rank, 2);
    PcaResult r = computePca(F, T, M, c);
    EXPECT_LT(maxOrthonormalityError(r, T, c), 1e-5);
    EXPECT_LT(reconstructionRmse(F, r, T, M, c), 1e-5);
    for (int m = 0; m < M; ++m)
        for (int k = rank; k < c; ++k) EXPECT_NEAR(r.weights[std::size_t(m) * c + k], 0.0f, 1e-4f);
}

TEST(Pca, ConstantAndAllBlackImagesHaveZeroWeights) {
    for (float value : {0.0f, 0.25f}) {
        const int T = 64, M = 30, c = 4;
        std::vector<float> F(std::size_t(T) * M, value);
        PcaResult r = computePca(F, T, M, c);
        for (float w : r.weights) EXPECT_EQ(w, 0.0f);
        for (float m : r.mean) EXPECT_FLOAT_EQ(m, value);
        EXPECT_LT(maxOrthonormalityError(r, T, c), 1e-6);
        EXPECT_EQ(r.rmse, 0.0);
    }
}

TEST(Pca, DuplicatedImagesChangeNothingButTheCount) {
    const int T = 120, M = 20, c = 4;
    auto F = randomLowRank(T, M, 4, 3);
    std::vector<float> F2 = F;
    F2.insert(F2.end(), F.begin(), F.end());
    PcaResult a = computePca(F, T, M, c), b = computePca(F2, T, 2 * M, c);
    for (int k = 0; k < c; ++k)
        EXPECT_NEAR(a.spectrum[k] * std::sqrt(2.0), b.spectrum[k], 1e-3 * a.spectrum[0]);
    EXPECT_LT(reconstructionRmse(F2, b, T, 2 * M, c), 1e-5);
}

TEST(Pca, SignConventionAndBitReproducibility) {
    const int T = 256, M = 90, c = 6;
    auto F = randomLowRank(T, M, 10, 4, 0.01);
    PcaResult a = computePca(F, T, M, c), b = computePca(F, T, M, c);
    EXPECT_EQ(a.eigen, b.eigen);
    EXPECT_EQ(a.weights, b.weights);
    for (int k = 0; k < c; ++k) {
        int best = 0;
        for (int t = 1; t < T; ++t)
            if (std::abs(a.eigen[std::size_t(k) * T + t]) > std::abs(a.eigen[std::size_t(k) * T + best]))
                best = t;
        EXPECT_GT(a.eigen[std::size_t(k) * T + best], 0.0f);
    }
}

TEST(Pca, TruncatedErrorWithinOnePercentOfBdcsvd) {
    // Both the full solver (c large) and subspace iteration (c small).
    for (int c : {4, 12, 40}) {
        const int T = 900, M = 150;
        auto F = randomLowRank(T, M, 60, 5, 0.02);
        PcaResult r = computePca(F, T, M, c);
        Eigen::MatrixXd A(T, M);
        for (int m = 0; m < M; ++m)
            for (int t = 0; t < T; ++t) A(t, m) = double(F[std::size_t(m) * T + t]) - double(r.mean[t]);
        Eigen::BDCSVD<Eigen::MatrixXd> svd(A);
        double optimal = 0;
        for (int k = c; k < svd.singularValues().size(); ++k)
            optimal += svd.singularValues()[k] * svd.singularValues()[k];
        optimal = std::sqrt(optimal / (double(T) * M));
        double ours = reconstructionRmse(F, r, T, M, c);
        EXPECT_LE(ours, optimal * 1.01) << "c = " << c;
        EXPECT_NEAR(r.rmse, optimal, optimal * 0.01) << "c = " << c;
        EXPECT_LT(maxOrthonormalityError(r, T, c), 1e-5);
    }
}
