#include "lab/uncompressed.h"

#include "base/error.h"
#include "btf/ycbcr.h"

namespace turf {

BtfAsset identityAsset(const BtfAsset& a) {
    const int T = a.texels(), M = a.numImages();
    TURF_CHECK(a.images.size() == std::size_t(M) * T * 3, "the bake kept no images");
    BtfAsset u = a;
    u.mean.assign(std::size_t(T) * 3, 0.0f);
    for (int c = 0; c < 3; ++c) {
        ChannelBasis& b = u.channels[c];
        b.count = M;
        b.eigen.assign(std::size_t(T) * M, 0.0f);
        b.weights.assign(std::size_t(M) * M, 0.0f);
        for (int m = 0; m < M; ++m) {
            b.weights[std::size_t(m) * M + m] = 1.0f;
            for (int t = 0; t < T; ++t) {
                const float* rgb = &a.images[(std::size_t(m) * T + t) * 3];
                b.eigen[std::size_t(m) * T + t] = rgbToYcbcr(rgb[0], rgb[1], rgb[2])[c];
            }
        }
    }
    return u;
}

}  // namespace turf
