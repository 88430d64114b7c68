#include "btf/btf_textures.h"

#include <algorithm>
#include <cmath>

#include "base/error.h"
#include "btf/shader_cpu.h"

namespace turf {

namespace {

// One W x H image of `ch` channels and its box-filtered levels, in double:
// level k's texel (x, y) is the mean of level k-1's 2 x 2 block (2x..2x+1,
// 2y..2y+1), so it is the mean of the 2^k x 2^k level-0 texels under it.
struct Pyramid {
    int width, height, ch;
    std::vector<std::vector<double>> level;  // [k][(y * (W >> k) + x) * ch + c]
};

Pyramid pyramidOf(std::vector<double> level0, int W, int H, int ch, int levels) {
    Pyramid p{W, H, ch, {std::move(level0)}};
    for (int k = 1; k < levels; ++k) {
        const int w = W >> k, h = H >> k, fw = W >> (k - 1);
        const std::vector<double>& f = p.level[std::size_t(k - 1)];
        std::vector<double> l(std::size_t(w) * h * ch);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < ch; ++c) {
                    auto at = [&](int xx, int yy) { return f[(std::size_t(yy) * fw + xx) * ch + c]; };
                    l[(std::size_t(y) * w + x) * ch + c] =
                        ((at(2 * x, 2 * y) + at(2 * x + 1, 2 * y)) +
                         (at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1))) *
                        0.25;
                }
        p.level.push_back(std::move(l));
    }
    return p;
}

// Atlas texel (x, y) of level k, texel (i, j) of that level.
struct Atlas {
    int width, height, levels;
    std::size_t index(int k, int i, int j) const {
        const glm::ivec2 o = shader::levelOrigin(k, width0, height);
        return std::size_t(o.y + j) * std::size_t(width) + std::size_t(o.x + i);
    }
    int width0;
};

// The depth maps' share table (BtfTextures::depthShares): per view, the
// share of the level-0 samples holding a distance whose blade lies less
// than k / BINS of the layer below the top, k = 0 .. BINS, counted exactly
// in double (the same bits on every machine); texel k holds knots k and
// k + 1.
void packDepthShares(const BtfAsset& a, BtfTextures& t) {
    const std::size_t T = std::size_t(a.texels());
    const int knots = DEPTH_SHARE_BINS + 1;
    const double h = double(bakeRecordOf(a).layerHeight);  // tile units
    t.depthShareKnots = knots;
    t.depthShareScale = float(double(DEPTH_SHARE_BINS) / h);
    t.depthShares.assign(std::size_t(t.numViews) * knots, 0.0f);
    t.depthShareTexels.assign(std::size_t(t.numViews) * DEPTH_SHARE_BINS * 2, 0.0f);
    for (int v = 0; v < t.numViews; ++v) {
        const double z = double(a.views.directions[std::size_t(v)].z);
        // in[b]: the samples whose depth lies in bin b, [b, b + 1) / BINS of
        // the layer; the last also holds the deeper (the soil's).
        std::vector<long> in(DEPTH_SHARE_BINS + 1, 0);
        long holding = 0;
        for (std::size_t i = 0; i < T; ++i) {
            const float d = a.depth[std::size_t(v) * T + i];
            if (!(d >= 0)) continue;
            ++holding;
            const double bin = std::floor(double(d) * z / h * DEPTH_SHARE_BINS);
            in[std::size_t(std::clamp(bin, 0.0, double(DEPTH_SHARE_BINS)))] += 1;
        }
        long above = 0;  // the samples above knot k
        for (int k = 0; k < knots; ++k) {
            t.depthShares[std::size_t(v) * knots + k] =
                holding > 0 ? float(double(above) / double(holding)) : 0.0f;
            above += in[std::size_t(k)];
        }
        for (int k = 0; k < DEPTH_SHARE_BINS; ++k)
            for (int c = 0; c < 2; ++c)
                t.depthShareTexels[(std::size_t(v) * DEPTH_SHARE_BINS + k) * 2 + c] =
                    t.depthShares[std::size_t(v) * knots + k + c];
    }
}

}  // namespace

int pyramidLevelCount(int width, int height) {
    int levels = 1;
    while (width % (1 << levels) == 0 && height % (1 << levels) == 0 && (width >> levels) >= 1 &&
           (height >> levels) >= 1)
        ++levels;
    return levels;
}

BtfTextures packBtf(const BtfAsset& a, bool pyramid) {
    BtfTextures t;
    t.width = a.width;
    t.height = a.height;
    t.numViews = a.views.size();
    t.numImages = a.numImages();
    t.levels = pyramid ? pyramidLevelCount(a.width, a.height) : 1;
    t.atlasWidth = t.levels > 1 ? a.width + a.width / 2 : a.width;
    const int W = a.width, H = a.height;
    const std::size_t T = std::size_t(a.texels());
    const Atlas atlas{t.atlasWidth, H, t.levels, W};
    const std::size_t A = std::size_t(t.atlasWidth) * std::size_t(H);  // atlas texels per layer

    // Writes one layer's pyramid (ch channels of `stride` per texel,
    // starting at `first`) into an atlas array laid out layer-major.
    auto place = [&](const Pyramid& p, std::vector<float>& out, std::size_t layerOffset, int stride) {
        for (int k = 0; k < int(p.level.size()); ++k) {
            const int w = W >> k, h = H >> k;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i)
                    for (int c = 0; c < p.ch; ++c)
                        out[(layerOffset + atlas.index(k, i, j)) * std::size_t(stride) + std::size_t(c)] =
                            float(p.level[std::size_t(k)][(std::size_t(j) * w + i) * p.ch + c]);
        }
    };
    // Level 0 exactly as stored; the levels above from doubles.
    auto pyramidFrom = [&](const float* src, std::size_t srcStride, int ch) {
        std::vector<double> l0(T * std::size_t(ch));
        for (std::size_t i = 0; i < T; ++i)
            for (int c = 0; c < ch; ++c) l0[i * ch + c] = double(src[i * srcStride + std::size_t(c)]);
        return pyramidOf(std::move(l0), W, H, ch, t.levels);
    };

    t.mean.assign(A * 4, 0.0f);
    place(pyramidFrom(a.mean.data(), 3, 3), t.mean, 0, 4);
    for (int c = 0; c < 3; ++c) {
        const ChannelBasis& b = a.channels[c];
        if (b.count > 256)
            throw InputError("asset", std::string("channels.") + kChannelNames[c] + ".coefficients",
                             "is " + std::to_string(b.count) + "; the renderers take at most 256");
        t.counts[c] = b.count;
        t.groups[c] = (b.count + 3) / 4;
        // Padding coefficients are zero in both U and F', so they add +0.
        t.eigen[c].assign(A * std::size_t(t.groups[c]) * 4, 0.0f);
        for (int k = 0; k < b.count; ++k) {
            const Pyramid p = pyramidFrom(&b.eigen[std::size_t(k) * T], 1, 1);
            const std::size_t layer = std::size_t(k / 4) * A;
            for (int lv = 0; lv < t.levels; ++lv) {
                const int w = W >> lv, h = H >> lv;
                for (int j = 0; j < h; ++j)
                    for (int i = 0; i < w; ++i)
                        t.eigen[c][(layer + atlas.index(lv, i, j)) * 4 + std::size_t(k % 4)] =
                            float(p.level[std::size_t(lv)][std::size_t(j) * w + i]);
            }
            if (c == 0) {
                double s = 0;  // sum over images of F'_k^2
                for (int m = 0; m < t.numImages; ++m) {
                    const double f = double(b.weights[std::size_t(m) * b.count + k]);
                    s += f * f;
                }
                t.lumaLevelEnergy.resize(std::size_t(t.levels) * b.count, 0.0);
                for (int lv = 0; lv < t.levels; ++lv) {
                    double sq = 0;
                    for (double u : p.level[std::size_t(lv)]) sq += u * u;
                    t.lumaLevelEnergy[std::size_t(lv) * b.count + k] =
                        s * sq / double(p.level[std::size_t(lv)].size());
                }
            }
        }
        t.eigenByTexel[c].assign(t.eigen[c].size(), 0.0f);
        for (int g = 0; g < t.groups[c]; ++g)
            for (std::size_t i = 0; i < A; ++i)
                for (int l = 0; l < 4; ++l)
                    t.eigenByTexel[c][(i * t.groups[c] + g) * 4 + l] =
                        t.eigen[c][(std::size_t(g) * A + i) * 4 + l];
        t.weights[c].assign(std::size_t(t.numImages) * t.groups[c] * 4, 0.0f);
        for (int m = 0; m < t.numImages; ++m)
            for (int k = 0; k < b.count; ++k)
                t.weights[c][(std::size_t(m) * t.groups[c] + k / 4) * 4 + k % 4] =
                    b.weights[std::size_t(m) * b.count + k];
    }
    TURF_CHECK(a.sky.size() == std::size_t(a.views.size()) * std::size_t(a.texels()) * 3,
               "the asset has no sky maps (views x texels x 3)");
    t.depth.assign(A * std::size_t(t.numViews) * 2, 0.0f);
    t.sky.assign(A * std::size_t(t.numViews) * 4, 0.0f);
    for (int v = 0; v < t.numViews; ++v) {
        // Depth: level 0 as stored, (d, 1) or (-1, 0); above it the reached
        // fraction and the mean distance of the reached samples.
        std::vector<double> l0(T * 2);
        for (std::size_t i = 0; i < T; ++i) {
            const float d = a.depth[std::size_t(v) * T + i];
            l0[i * 2] = d >= 0 ? double(d) : 0.0;  // distance sum of the reached
            l0[i * 2 + 1] = d >= 0 ? 1.0 : 0.0;
        }
        const Pyramid p = pyramidOf(std::move(l0), W, H, 2, t.levels);
        const std::size_t layer = std::size_t(v) * A;
        for (int lv = 0; lv < t.levels; ++lv) {
            const int w = W >> lv, h = H >> lv;
            for (int j = 0; j < h; ++j)
                for (int i = 0; i < w; ++i) {
                    const std::size_t src = std::size_t(j) * w + i, dst = (layer + atlas.index(lv, i, j)) * 2;
                    const double sum = p.level[std::size_t(lv)][src * 2],
                                 cov = p.level[std::size_t(lv)][src * 2 + 1];
                    if (lv == 0) {
                        t.depth[dst] =
                            a.depth[std::size_t(v) * T + src];  // the stored bits, sentinel included
                        t.depth[dst + 1] = float(cov);
                    } else {
                        t.depth[dst] = cov > 0 ? float(sum / cov) : -1.0f;
                        t.depth[dst + 1] = float(cov);
                    }
                }
        }
        place(pyramidFrom(&a.sky[std::size_t(v) * T * 3], 3, 3), t.sky, layer, 4);
    }
    packDepthShares(a, t);
    t.views = packDirectionSet(a.views);
    t.lights = packDirectionSet(a.lights);
    return t;
}

}  // namespace turf
