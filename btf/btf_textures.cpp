#include "btf/btf_textures.h"

#include "base/error.h"

namespace turf {

BtfTextures packBtf(const BtfAsset& a) {
    BtfTextures t;
    t.width = a.width;
    t.height = a.height;
    t.numViews = a.views.size();
    t.numImages = a.numImages();
    const std::size_t T = std::size_t(a.texels());
    t.mean.assign(T * 4, 0.0f);
    for (std::size_t i = 0; i < T; ++i)
        for (int k = 0; k < 3; ++k) t.mean[i * 4 + k] = a.mean[i * 3 + k];
    for (int c = 0; c < 3; ++c) {
        const ChannelBasis& b = a.channels[c];
        if (b.count > 256)
            throw InputError("asset", std::string("channels.") + kChannelNames[c] + ".coefficients",
                             "is " + std::to_string(b.count) + "; the renderers take at most 256");
        t.counts[c] = b.count;
        t.groups[c] = (b.count + 3) / 4;
        // Padding coefficients are zero in both U and F', so they add +0.
        t.eigen[c].assign(T * t.groups[c] * 4, 0.0f);
        for (int k = 0; k < b.count; ++k)
            for (std::size_t i = 0; i < T; ++i)
                t.eigen[c][((std::size_t(k / 4) * T) + i) * 4 + k % 4] = b.eigen[std::size_t(k) * T + i];
        t.eigenByTexel[c].assign(t.eigen[c].size(), 0.0f);
        for (int g = 0; g < t.groups[c]; ++g)
            for (std::size_t i = 0; i < T; ++i)
                for (int l = 0; l < 4; ++l)
                    t.eigenByTexel[c][(i * t.groups[c] + g) * 4 + l] =
                        t.eigen[c][(std::size_t(g) * T + i) * 4 + l];
        t.weights[c].assign(std::size_t(t.numImages) * t.groups[c] * 4, 0.0f);
        for (int m = 0; m < t.numImages; ++m)
            for (int k = 0; k < b.count; ++k)
                t.weights[c][(std::size_t(m) * t.groups[c] + k / 4) * 4 + k % 4] =
                    b.weights[std::size_t(m) * b.count + k];
    }
    t.depth = a.depth;  // already views x texels
    TURF_CHECK(a.sky.size() == std::size_t(a.views.size()) * std::size_t(a.texels()) * 3,
               "the asset has no sky maps (views x texels x 3)");
    t.sky.assign(a.sky.size() / 3 * 4, 0.0f);
    for (std::size_t i = 0; i < a.sky.size() / 3; ++i)
        for (int k = 0; k < 3; ++k) t.sky[i * 4 + k] = a.sky[i * 3 + k];
    t.views = packDirectionSet(a.views);
    t.lights = packDirectionSet(a.lights);
    return t;
}

}  // namespace turf
