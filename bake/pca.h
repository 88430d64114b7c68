// Truncated PCA of the colour channels of the BTF matrix (paper §3.2, eq.
// 2-4; docs/design.md §1.3): F (texels x images) ~ mean + U F', U the first c
// eigen-textures. Computed through the eigen-decomposition of the smaller
// Gram matrix G in double, not a dense SVD of F: for 16384 x 1701 that is
// seconds instead of minutes. G is a sum over blocks X of F (texel rows when
// images <= texels, image columns otherwise): G = sum X^T X. So F is read in
// blocks and never held whole: the merge of a sharded bake streams it from
// disk (docs/cluster.md states the peak memory). The blocks are fixed by the
// sizes alone, so the bits depend on nothing else.
// Two branches (bake/pca.cpp solvedFully): when c + 16 is at least a
// quarter of G's size, G is formed and solved fully (exact to double
// rounding, every singular value); otherwise by six steps of subspace
// iteration on c + 16 vectors from a keyed random start, G applied as
// sum X^T (X Q) one pass at a time and never formed. That is deterministic
// but approximate: within a fraction of a percent of the optimal truncated
// error (Pca tests), and only the leading c + 16 singular values are
// computed.
#pragma once

#include <functional>
#include <vector>

namespace turf {

struct PcaResult {
    std::vector<float> mean;       // texels
    std::vector<float> eigen;      // texels x c, eigen-texture k at [k * texels]
    std::vector<float> weights;    // images x c, F' of image m at [m * c]
    std::vector<double> spectrum;  // singular values of F - mean, descending: all of them when
                                   // solved fully, the leading c + 16 under subspace iteration
    double rmse = 0;               // sqrt((trace - kept sigma^2) / (texels images)): exact either
                                   // way, since the trace of the Gram matrix is exact
    double energy = 0;             // kept variance / total variance
};

// F of `channels` channels, read in blocks. Both readers fill one buffer per
// channel and are called from one thread at a time.
struct BtfMatrixBlocks {
    int texels = 0, images = 0, channels = 1;
    // Rows [t0, t0 + n): block[k][i * images + m] = F_k(t0 + i, m).
    std::function<void(int t0, int n, std::vector<std::vector<float>>& block)> rows;
    // The images in `groups` fixed groups (a bake: one view's lights each):
    // group g's image indices, and block[k][j * texels + t] = F_k(t, images[j]).
    int groups = 0;
    std::function<void(int g, std::vector<int>& images, std::vector<std::vector<float>>& block)> columns;
};

// Texel rows per block of the row passes (fixed: it shapes the sums' order).
inline constexpr int kPcaRowBlock = 512;

// One result per channel, c = counts[k] coefficients. c may exceed the rank:
// the extra eigen-textures are an orthonormal completion with zero weights.
// Sign convention: each eigen-texture's largest-magnitude entry (the first
// one on ties) is positive, so a re-bake gives the same bytes. `progress`
// (optional) is told (blocks done, blocks in all) as the passes go.
// Interruptible between blocks (throws Interrupted).
std::vector<PcaResult> computePca(const BtfMatrixBlocks& F, const std::vector<int>& counts,
                                  const std::function<void(int, int)>& progress = {});

// One channel held in memory, column-major: image m's texels at [m * texels].
PcaResult computePca(const std::vector<float>& F, int texels, int images, int c);

}  // namespace turf
