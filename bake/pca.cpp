#include "bake/pca.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <Eigen/Dense>

#include "base/error.h"
#include "base/interrupt.h"
#include "base/keyed_random.h"

namespace turf {

using Eigen::MatrixXd;

namespace {

constexpr int kTile = 128;  // Gram tiles: one Eigen product of fixed shape each

// The lower-triangle tiles (i >= j) of an n x n matrix.
std::vector<std::pair<int, int>> lowerTiles(int n) {
    const int nb = (n + kTile - 1) / kTile;
    std::vector<std::pair<int, int>> tiles;
    for (int j = 0; j < nb; ++j)
        for (int i = j; i < nb; ++i) tiles.push_back({i, j});
    return tiles;
}

// G[k] += X[k]^T X[k] on the lower tiles, for the listed channels, every
// tile in parallel. Each tile is one product of a shape fixed by the sizes,
// and the blocks are added in a fixed order, so the bits do not depend on
// the thread count.
void addGram(std::vector<MatrixXd>& G, const std::vector<MatrixXd>& X, const std::vector<int>& channels,
             const std::vector<std::pair<int, int>>& tiles) {
    if (channels.empty()) return;
    const int n = int(X[channels[0]].cols());
    tbb::parallel_for(std::size_t(0), channels.size() * tiles.size(), [&](std::size_t job) {
        const int k = channels[job / tiles.size()];
        auto [bi, bj] = tiles[job % tiles.size()];
        const int i0 = bi * kTile, j0 = bj * kTile;
        const int ni = std::min(kTile, n - i0), nj = std::min(kTile, n - j0);
        G[k].block(i0, j0, ni, nj).noalias() += X[k].middleCols(i0, ni).transpose() * X[k].middleCols(j0, nj);
    });
}

// Z += X^T (X Q) for the listed channels: the Gram matrix applied to Q
// without forming it. Both products are split into chunks of fixed shape
// (rows of X Q, rows of Z), so again the bits do not depend on threads.
void addGramTimes(std::vector<MatrixXd>& Z, const std::vector<MatrixXd>& X, const std::vector<MatrixXd>& Q,
                  const std::vector<int>& channels) {
    tbb::parallel_for(std::size_t(0), channels.size(), [&](std::size_t i) {
        const int k = channels[i];
        const int rows = int(X[k].rows()), n = int(X[k].cols()), q = int(Q[k].cols());
        MatrixXd Y(rows, q);
        tbb::parallel_for(0, (rows + 63) / 64, [&](int c) {
            const int r0 = c * 64, nr = std::min(64, rows - r0);
            Y.middleRows(r0, nr).noalias() = X[k].middleRows(r0, nr) * Q[k];
        });
        tbb::parallel_for(0, (n + kTile - 1) / kTile, [&](int c) {
            const int j0 = c * kTile, nj = std::min(kTile, n - j0);
            Z[k].middleRows(j0, nj).noalias() += X[k].middleCols(j0, nj).transpose() * Y;
        });
    });
}

void symmetrizeFromLower(MatrixXd& G) {
    for (Eigen::Index j = 0; j < G.cols(); ++j)
        for (Eigen::Index i = j + 1; i < G.rows(); ++i) G(j, i) = G(i, j);
}

// Subspace iteration (when 4 (c + 16) < n) keeps c + 16 vectors: the
// oversampling that, with 6 iterations of G (a power of 13 in terms of F),
// lands within a fraction of a percent of the optimal truncated error.
constexpr int kOversampling = 16, kIterations = 6;

bool solvedFully(int n, int c) {
    return 4 * std::min(n, c + kOversampling) >= n;
}

// The c leading eigenvectors of the symmetric positive semi-definite G and
// all its eigenvalues, descending.
MatrixXd fullEigenvectors(const MatrixXd& G, int c, std::vector<double>& lambda) {
    Eigen::SelfAdjointEigenSolver<MatrixXd> es(G);
    lambda.clear();
    for (Eigen::Index i = G.rows() - 1; i >= 0; --i) lambda.push_back(std::max(0.0, es.eigenvalues()[i]));
    return es.eigenvectors().rightCols(c).rowwise().reverse();
}

MatrixXd orthonormalBasis(const MatrixXd& Y) {
    Eigen::HouseholderQR<MatrixXd> qr(Y);
    return MatrixXd(qr.householderQ() * MatrixXd::Identity(Y.rows(), Y.cols()));
}

// The keyed random start of subspace iteration (deterministic).
MatrixXd randomStart(int n, int k) {
    MatrixXd Q(n, k);
    for (int j = 0; j < k; ++j)
        for (int i = 0; i < n; ++i) {
            KeyedRandom rng(0x70ca, std::uint64_t(i), std::uint64_t(j));
            Q(i, j) = double(rng.next()) - 0.5;
        }
    return orthonormalBasis(Q);
}

void fixSign(Eigen::Ref<Eigen::VectorXd> u) {
    Eigen::Index best = 0;
    for (Eigen::Index i = 1; i < u.size(); ++i)
        if (std::abs(u[i]) > std::abs(u[best])) best = i;
    if (u[best] < 0) u = -u;
}

// Directions with no variance (c above the rank) are replaced by a
// deterministic orthonormal completion; every column is re-orthogonalised
// (modified Gram-Schmidt, twice) so U^T U = I to double rounding.
void completeBasis(MatrixXd& U, const std::vector<double>& lambda) {
    const int T = int(U.rows()), c = int(U.cols());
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
}

// Reads F in blocks and centres them: rows (n x M, for the row passes) or
// one group's columns transposed (images x T, for the column passes).
class CentredBlocks {
public:
    CentredBlocks(const BtfMatrixBlocks& F, const std::function<void(int, int)>& progress)
        : F_(F), progress_(progress), rowBlocks_((F.texels + kPcaRowBlock - 1) / kPcaRowBlock) {}
    int rowBlocks() const { return rowBlocks_; }
    void setTotal(int total) { total_ = total; }

    // Rows [t0, t0 + n) of every channel minus their means (double).
    void rows(int b, std::vector<float>* meanOut, const std::vector<std::vector<float>>* means,
              std::vector<MatrixXd>& X) {
        throwIfInterrupted();
        const int M = F_.images, t0 = b * kPcaRowBlock, n = std::min(kPcaRowBlock, F_.texels - t0);
        F_.rows(t0, n, buf_);
        TURF_CHECK(int(buf_.size()) == F_.channels, "a row block with the wrong channel count");
        X.resize(F_.channels);
        for (int k = 0; k < F_.channels; ++k) {
            TURF_CHECK(buf_[k].size() == std::size_t(n) * M, "a row block of the wrong size");
            if (meanOut) {
                // Mean in image order, in double (the stored mean is its float).
                tbb::parallel_for(0, n, [&](int i) {
                    double s = 0;
                    for (int m = 0; m < M; ++m) s += double(buf_[k][std::size_t(i) * M + m]);
                    meanOut[k][t0 + i] = float(s / M);
                });
                continue;
            }
            X[k].resize(n, M);
            const std::vector<float>& mu = (*means)[k];
            tbb::parallel_for(0, n, [&](int i) {
                // Subtract the stored (float) mean, so reconstruction from the
                // asset is exactly what the PCA modelled.
                const double mt = double(mu[t0 + i]);
                for (int m = 0; m < M; ++m) X[k](i, m) = double(buf_[k][std::size_t(i) * M + m]) - mt;
            });
        }
        step();
    }

    // Group g's columns, transposed and centred: X[k] is images x T.
    void columns(int g, const std::vector<std::vector<float>>& means, std::vector<int>& images,
                 std::vector<MatrixXd>& X) {
        throwIfInterrupted();
        const int T = F_.texels;
        F_.columns(g, images, buf_);
        TURF_CHECK(int(buf_.size()) == F_.channels, "a column group with the wrong channel count");
        const int n = int(images.size());
        X.resize(F_.channels);
        for (int k = 0; k < F_.channels; ++k) {
            TURF_CHECK(buf_[k].size() == std::size_t(n) * T, "a column group of the wrong size");
            X[k].resize(n, T);
            for (int j = 0; j < n; ++j)
                for (int t = 0; t < T; ++t)
                    X[k](j, t) = double(buf_[k][std::size_t(j) * T + t]) - double(means[k][t]);
        }
        step();
    }

private:
    void step() {
        ++done_;
        if (progress_) progress_(done_, total_);
    }
    const BtfMatrixBlocks& F_;
    const std::function<void(int, int)>& progress_;
    std::vector<std::vector<float>> buf_;
    int rowBlocks_ = 0, total_ = 0, done_ = 0;
};

// One channel's result: its mean, the spectrum, the energy the c
// eigen-textures keep and the RMSE they leave, and U and F' as floats.
PcaResult channelResult(std::vector<float> mean, const std::vector<double>& lambda, double total,
                        const MatrixXd& U, const MatrixXd& W, int c) {
    const Eigen::Index T = U.rows(), M = W.cols();
    PcaResult p;
    p.mean = std::move(mean);
    double kept = 0;
    for (std::size_t i = 0; i < lambda.size(); ++i) {
        if (int(i) < c) kept += lambda[i];
        p.spectrum.push_back(std::sqrt(lambda[i]));
    }
    p.energy = total > 0 ? kept / total : 1.0;
    p.rmse = std::sqrt(std::max(0.0, total - kept) / (double(T) * double(M)));
    p.eigen.resize(std::size_t(T) * std::size_t(c));
    for (int j = 0; j < c; ++j)
        for (Eigen::Index t = 0; t < T; ++t)
            p.eigen[std::size_t(j) * std::size_t(T) + std::size_t(t)] = float(U(t, j));
    p.weights.resize(std::size_t(M) * std::size_t(c));
    for (Eigen::Index m = 0; m < M; ++m)
        for (int j = 0; j < c; ++j)
            p.weights[std::size_t(m) * std::size_t(c) + std::size_t(j)] = float(W(j, m));
    return p;
}

}  // namespace

std::vector<PcaResult> computePca(const BtfMatrixBlocks& F, const std::vector<int>& counts,
                                  const std::function<void(int, int)>& progress) {
    const int T = F.texels, M = F.images, C = F.channels;
    TURF_CHECK(T > 0 && M > 0 && C > 0 && int(counts.size()) == C, "an empty BTF matrix");
    for (int c : counts)
        TURF_CHECK(c >= 1 && c <= std::min(T, M), "coefficient count outside [1, min(T, M)]");
    // Texel rows when the Gram matrix is images x images, image columns when
    // it is texels x texels: the passes that read F.
    const bool byRows = M <= T;
    TURF_CHECK(byRows || F.groups > 0, "a column reader is needed when images > texels");
    CentredBlocks blocks(F, progress);
    const int R = blocks.rowBlocks(), P = byRows ? R : F.groups;  // blocks per Gram pass
    const int n = byRows ? M : T;
    std::vector<int> full, iterated;
    for (int k = 0; k < C; ++k) (solvedFully(n, counts[k]) ? full : iterated).push_back(k);
    blocks.setTotal(R + P + (iterated.empty() ? 0 : (kIterations + 1) * P) + (byRows ? R : 0) + P);

    std::vector<PcaResult> r(C);
    std::vector<std::vector<float>> means(C, std::vector<float>(T));
    std::vector<MatrixXd> X;
    for (int b = 0; b < R; ++b) blocks.rows(b, means.data(), nullptr, X);

    // A pass over the blocks X whose X^T X sum to the Gram matrix: texel rows
    // (G = A^T A, images x images), or each group's columns (G = A A^T).
    std::vector<int> images;
    auto gramPass = [&](const std::function<void()>& use) {
        for (int b = 0; b < P; ++b) {
            if (byRows)
                blocks.rows(b, nullptr, &means, X);
            else
                blocks.columns(b, means, images, X);
            use();
        }
    };

    // The total variance (trace of G) of every channel, and G itself for the
    // channels solved fully.
    const auto tiles = lowerTiles(n);
    std::vector<MatrixXd> G(C);
    for (int k : full) G[k] = MatrixXd::Zero(n, n);
    std::vector<double> total(C, 0.0);
    gramPass([&] {
        for (int k = 0; k < C; ++k) total[k] += X[k].squaredNorm();
        addGram(G, X, full, tiles);
    });
    // E: G's leading eigenvectors, V (images x c) by rows, U (texels x c) by columns.
    std::vector<MatrixXd> E(C);
    std::vector<std::vector<double>> lambda(C);
    for (int k : full) {
        symmetrizeFromLower(G[k]);
        E[k] = fullEigenvectors(G[k], counts[k], lambda[k]);
        G[k].resize(0, 0);
    }
    // The others by subspace iteration, G applied a pass at a time (never
    // formed: 2 T M (c + 16) multiply-adds a pass instead of T M^2 / 2 for G).
    if (!iterated.empty()) {
        std::vector<MatrixXd> Q(C), Z(C);
        for (int k : iterated) Q[k] = randomStart(n, std::min(n, counts[k] + kOversampling));
        auto applyGram = [&] {
            for (int k : iterated) Z[k] = MatrixXd::Zero(n, Q[k].cols());
            gramPass([&] { addGramTimes(Z, X, Q, iterated); });
        };
        for (int it = 0; it < kIterations; ++it) {
            applyGram();
            for (int k : iterated) Q[k] = orthonormalBasis(Z[k]);
        }
        applyGram();  // Rayleigh-Ritz: the eigenvectors of Q^T G Q
        for (int k : iterated) {
            const MatrixXd B = Q[k].transpose() * Z[k];
            Eigen::SelfAdjointEigenSolver<MatrixXd> es(B);
            for (Eigen::Index i = B.rows() - 1; i >= 0; --i)
                lambda[k].push_back(std::max(0.0, es.eigenvalues()[i]));
            E[k] = Q[k] * es.eigenvectors().rightCols(counts[k]).rowwise().reverse();
        }
    }
    std::vector<MatrixXd> U = std::move(E);
    if (byRows) {
        // U = A V / sigma, a block of rows at a time.
        const std::vector<MatrixXd> V = std::move(U);
        U.assign(C, MatrixXd());
        for (int k = 0; k < C; ++k) U[k].resize(T, counts[k]);
        for (int b = 0; b < R; ++b) {
            blocks.rows(b, nullptr, &means, X);
            const int t0 = b * kPcaRowBlock;
            tbb::parallel_for(0, C, [&](int k) { U[k].middleRows(t0, X[k].rows()).noalias() = X[k] * V[k]; });
        }
        for (int k = 0; k < C; ++k)
            for (int j = 0; j < counts[k]; ++j) U[k].col(j) /= std::max(std::sqrt(lambda[k][j]), 1e-300);
    }
    for (int k = 0; k < C; ++k) completeBasis(U[k], lambda[k]);

    // F' = U^T A: by rows a sum over blocks, by columns one group at a time.
    std::vector<MatrixXd> W(C);
    for (int k = 0; k < C; ++k) W[k] = MatrixXd::Zero(counts[k], M);
    if (byRows)
        for (int b = 0; b < R; ++b) {
            blocks.rows(b, nullptr, &means, X);
            const int t0 = b * kPcaRowBlock;
            tbb::parallel_for(
                0, C, [&](int k) { W[k].noalias() += U[k].middleRows(t0, X[k].rows()).transpose() * X[k]; });
        }
    else
        for (int g = 0; g < P; ++g) {
            blocks.columns(g, means, images, X);
            tbb::parallel_for(0, C, [&](int k) {
                MatrixXd w = U[k].transpose() * X[k].transpose();
                for (std::size_t j = 0; j < images.size(); ++j) W[k].col(images[j]) = w.col(Eigen::Index(j));
            });
        }

    for (int k = 0; k < C; ++k)
        r[k] = channelResult(std::move(means[k]), lambda[k], total[k], U[k], W[k], counts[k]);
    return r;
}

PcaResult computePca(const std::vector<float>& F, int T, int M, int c) {
    TURF_CHECK(std::size_t(T) * M == F.size(), "F has the wrong size");
    constexpr int kGroup = 64;  // images per column group
    BtfMatrixBlocks blocks;
    blocks.texels = T;
    blocks.images = M;
    blocks.channels = 1;
    blocks.rows = [&](int t0, int n, std::vector<std::vector<float>>& out) {
        out.resize(1);
        out[0].resize(std::size_t(n) * M);
        for (int i = 0; i < n; ++i)
            for (int m = 0; m < M; ++m) out[0][std::size_t(i) * M + m] = F[std::size_t(m) * T + t0 + i];
    };
    blocks.groups = (M + kGroup - 1) / kGroup;
    blocks.columns = [&](int g, std::vector<int>& images, std::vector<std::vector<float>>& out) {
        const int m0 = g * kGroup, n = std::min(kGroup, M - m0);
        images.resize(n);
        out.resize(1);
        out[0].assign(F.begin() + std::ptrdiff_t(m0) * T, F.begin() + std::ptrdiff_t(m0 + n) * T);
        for (int j = 0; j < n; ++j) images[j] = m0 + j;
    };
    return std::move(computePca(blocks, {c}).front());
}

}  // namespace turf
