#include "bake/pca.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <Eigen/Dense>

#include "base/error.h"
#include "base/keyed_random.h"

namespace turf {

using Eigen::MatrixXd;

namespace {

// Gram matrix A^T A, block by block in parallel. Each block is one Eigen
// product of fixed shape, so the bits do not depend on the thread count.
MatrixXd gram(const MatrixXd& A) {
    const int n = int(A.cols()), bs = 128;
    const int nb = (n + bs - 1) / bs;
    MatrixXd G(n, n);
    std::vector<std::pair<int, int>> blocks;
    for (int j = 0; j < nb; ++j)
        for (int i = j; i < nb; ++i) blocks.push_back({i, j});
    tbb::parallel_for(std::size_t(0), blocks.size(), [&](std::size_t b) {
        auto [bi, bj] = blocks[b];
        int i0 = bi * bs, j0 = bj * bs;
        int ni = std::min(bs, n - i0), nj = std::min(bs, n - j0);
        MatrixXd blk = A.middleCols(i0, ni).transpose() * A.middleCols(j0, nj);
        G.block(i0, j0, ni, nj) = blk;
        G.block(j0, i0, nj, ni) = blk.transpose();
    });
    return G;
}

// The c leading eigenvectors of the symmetric positive semi-definite G, and
// its eigenvalues in descending order (all of them when solved fully, the
// leading c + oversampling otherwise). Subspace iteration with a keyed random
// start is deterministic and, with 6 iterations of G (a power of 13 in terms
// of F), lands within a fraction of a percent of the optimal truncated error.
MatrixXd topEigenvectors(const MatrixXd& G, int c, std::vector<double>& lambda) {
    const int n = int(G.rows());
    const int k = std::min(n, c + 16);
    lambda.clear();
    if (4 * k >= n) {
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(G);
        for (int i = n - 1; i >= 0; --i) lambda.push_back(std::max(0.0, es.eigenvalues()[i]));
        return es.eigenvectors().rightCols(c).rowwise().reverse();
    }
    MatrixXd Q(n, k);
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < n; ++i) {
            KeyedRandom rng(0x70ca, std::uint64_t(i), std::uint64_t(j));
            Q(i, j) = double(rng.next()) - 0.5;
        }
    auto orth = [&](const MatrixXd& Y) {
        Eigen::HouseholderQR<MatrixXd> qr(Y);
        return MatrixXd(qr.householderQ() * MatrixXd::Identity(n, k));
    };
    Q = orth(Q);
    for (int it = 0; it < 6; ++it) Q = orth(G * Q);
    MatrixXd B = Q.transpose() * G * Q;
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(B);
    for (int i = k - 1; i >= 0; --i) lambda.push_back(std::max(0.0, es.eigenvalues()[i]));
    return Q * es.eigenvectors().rightCols(c).rowwise().reverse();
}

void fixSign(Eigen::Ref<Eigen::VectorXd> u) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < u.size(); ++i)
        if (std::abs(u[i]) > std::abs(u[best])) best = i;
    if (u[best] < 0) u = -u;
}

}  // namespace

PcaResult computePca(const std::vector<float>& F, int T, int M, int c) {
    TURF_CHECK(std::size_t(T) * M == F.size(), "F has the wrong size");
    TURF_CHECK(c >= 1 && c <= std::min(T, M), "coefficient count outside [1, min(T, M)]");
    PcaResult r;
    MatrixXd A(T, M);
    r.mean.resize(T);
    tbb::parallel_for(0, T, [&](int t) {
        double s = 0;
        for (int m = 0; m < M; ++m) s += double(F[std::size_t(m) * T + t]);
        double mean = s / M;
        r.mean[t] = float(mean);
        // Subtract the stored (float) mean, so reconstruction from the asset
        // is exactly what the PCA modelled.
        for (int m = 0; m < M; ++m) A(t, m) = double(F[std::size_t(m) * T + t]) - double(r.mean[t]);
    });

    // Eigen-decompose the smaller Gram matrix: fully when many components are
    // wanted, by subspace iteration when few are.
    MatrixXd U(T, c);
    std::vector<double> lambda;
    double total = 0;
    if (M <= T) {
        MatrixXd G = gram(A);
        total = G.trace();
        MatrixXd V = topEigenvectors(G, c, lambda);
        U = A * V;
        for (int k = 0; k < c; ++k) U.col(k) /= std::max(std::sqrt(lambda[k]), 1e-300);
    } else {
        MatrixXd At = A.transpose();
        MatrixXd G = gram(At);
        total = G.trace();
        U = topEigenvectors(G, c, lambda);
    }
    // Directions with no variance (c above the rank) are replaced by a
    // deterministic orthonormal completion; every column is re-orthogonalised
    // (modified Gram-Schmidt, twice) so U^T U = I to double rounding.
    const double tiny = std::max(lambda[0], 1e-300) * 1e-20;
    int nextUnit = 0;
    for (int k = 0; k < c; ++k) {
        bool degenerate = !(lambda[k] > tiny) || !U.col(k).allFinite();
        for (int attempt = 0;; ++attempt) {
            if (degenerate) {
                U.col(k).setZero();
                U(nextUnit++ % T, k) = 1.0;
            }
            for (int pass = 0; pass < 2; ++pass)
                for (int j = 0; j < k; ++j) U.col(k) -= U.col(j).dot(U.col(k)) * U.col(j);
            double n = U.col(k).norm();
            if (n > 1e-6) {
                U.col(k) /= n;
                break;
            }
            degenerate = true;
            TURF_CHECK(attempt < T + 1, "cannot complete the eigen-texture basis");
        }
        fixSign(U.col(k));
    }
    MatrixXd W = U.transpose() * A;  // c x M

    double kept = 0;
    for (std::size_t k = 0; k < lambda.size(); ++k) {
        if (int(k) < c) kept += lambda[k];
        r.spectrum.push_back(std::sqrt(lambda[k]));
    }
    r.energy = total > 0 ? kept / total : 1.0;
    r.rmse = std::sqrt(std::max(0.0, total - kept) / (double(T) * M));
    r.eigen.resize(std::size_t(T) * c);
    for (int k = 0; k < c; ++k)
        for (int t = 0; t < T; ++t) r.eigen[std::size_t(k) * T + t] = float(U(t, k));
    r.weights.resize(std::size_t(M) * c);
    for (int m = 0; m < M; ++m)
        for (int k = 0; k < c; ++k) r.weights[std::size_t(m) * c + k] = float(W(k, m));
    return r;
}

}  // namespace turf
