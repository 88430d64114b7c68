// Truncated PCA of one colour channel of the BTF matrix (paper §3.2, eq. 2-4;
// docs/design.md §1.3): F (texels x images) ~ mean + U F', U the first c
// eigen-textures. Computed through the eigen-decomposition of the smaller
// Gram matrix in double, not a dense SVD of F: for 16384 x 1701 that is
// seconds instead of minutes. Two branches (bake/pca.cpp topEigenvectors):
// when c + 16 is at least a quarter of the Gram matrix's size it is solved
// fully (exact to double rounding, every singular value); otherwise by six
// steps of subspace iteration on c + 16 vectors from a keyed random start,
// which is deterministic but approximate: within a fraction of a percent of
// the optimal truncated error (Pca tests), and only the leading c + 16
// singular values are computed.
#pragma once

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

// F is column-major: image m's texels at [m * texels]. c may exceed the rank:
// the extra eigen-textures are an orthonormal completion with zero weights.
// Sign convention: each eigen-texture's largest-magnitude entry (the first
// one on ties) is positive, so a re-bake gives the same bytes.
PcaResult computePca(const std::vector<float>& F, int texels, int images, int c);

}  // namespace turf
