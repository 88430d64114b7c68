#include "base/image_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "base/error.h"
#include "base/keyed_random.h"

namespace turf {

namespace {

OIIO::ImageBuf rgbBuffer(const FloatImage& img) {
    const int nc = int(img.channels.size());
    TURF_CHECK(nc >= 3, "an image to compare needs three channels");
    OIIO::ImageBuf buf(OIIO::ImageSpec(img.width, img.height, 3, OIIO::TypeDesc::FLOAT));
    std::vector<float> rgb(std::size_t(img.width) * img.height * 3);
    for (std::size_t p = 0; p < rgb.size() / 3; ++p)
        for (int c = 0; c < 3; ++c) rgb[p * 3 + c] = img.pixels[p * nc + c];
    buf.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, rgb.data());
    return buf;
}

// What a viewer sees: sRGB-encoded Rec. 709 luma, clamped to [0, 1].
std::vector<float> displayLuma(const FloatImage& img) {
    const int nc = int(img.channels.size());
    std::vector<float> y(std::size_t(img.width) * img.height);
    for (std::size_t p = 0; p < y.size(); ++p) {
        float e[3];
        for (int c = 0; c < 3; ++c) e[c] = float(encodeSrgb8(img.pixels[p * nc + c])) / 255.0f;
        y[p] = 0.2126f * e[0] + 0.7152f * e[1] + 0.0722f * e[2];
    }
    return y;
}

// Separable Gaussian filter, "valid" region only (no padding).
std::vector<double> blur(const std::vector<double>& v, int w, int h, const std::vector<double>& k) {
    const int r = int(k.size()) / 2, ow = w - 2 * r, oh = h - 2 * r;
    std::vector<double> rows(std::size_t(ow) * h), out(std::size_t(ow) * oh);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int i = 0; i < int(k.size()); ++i) s += k[i] * v[std::size_t(y) * w + x + i];
            rows[std::size_t(y) * ow + x] = s;
        }
    for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0;
            for (int i = 0; i < int(k.size()); ++i) s += k[i] * rows[std::size_t(y + i) * ow + x];
            out[std::size_t(y) * ow + x] = s;
        }
    return out;
}

}  // namespace

double ssim(const std::vector<float>& xs, const std::vector<float>& ys, int w, int h) {
    TURF_CHECK(xs.size() == std::size_t(w) * h && ys.size() == xs.size(),
               "SSIM of images of different sizes");
    const int radius = 5;  // 11 x 11
    TURF_CHECK(w > 2 * radius && h > 2 * radius, "SSIM needs images larger than its 11 x 11 window");
    std::vector<double> k(2 * radius + 1);
    double sum = 0;
    for (int i = -radius; i <= radius; ++i) sum += k[i + radius] = std::exp(-double(i * i) / (2 * 1.5 * 1.5));
    for (double& v : k) v /= sum;
    std::vector<double> x(xs.begin(), xs.end()), y(ys.begin(), ys.end()), xx(x.size()), yy(x.size()),
        xy(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        xx[i] = x[i] * x[i];
        yy[i] = y[i] * y[i];
        xy[i] = x[i] * y[i];
    }
    auto mx = blur(x, w, h, k), my = blur(y, w, h, k), sxx = blur(xx, w, h, k), syy = blur(yy, w, h, k),
         sxy = blur(xy, w, h, k);
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double total = 0;
    for (std::size_t i = 0; i < mx.size(); ++i) {
        double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i], cxy = sxy[i] - mx[i] * my[i];
        total += ((2 * mx[i] * my[i] + c1) * (2 * cxy + c2)) /
                 ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
    }
    return total / double(mx.size());
}

ImageError compareImages(const FloatImage& a, const FloatImage& b) {
    TURF_CHECK(a.width == b.width && a.height == b.height, "comparing images of different sizes");
    ImageError e;
    auto cmp = OIIO::ImageBufAlgo::compare(rgbBuffer(a), rgbBuffer(b), 1e-6f, 1e-6f);
    e.rmse = cmp.rms_error;
    e.psnr = cmp.PSNR;
    e.ssim = ssim(displayLuma(a), displayLuma(b), a.width, a.height);
    return e;
}

CoverageAgreement compareCoverage(const std::vector<float>& a, const std::vector<float>& b, int w, int h,
                                  int r) {
    const std::size_t n = std::size_t(w) * std::size_t(h);
    TURF_CHECK(a.size() == n && b.size() == n, "coverages of different sizes");
    // Edges of either mask, then the band: within r of an edge, by a
    // summed-area table of the edge pixels.
    auto in = [](float c) { return c >= 0.5f; };
    std::vector<std::uint32_t> sat((std::size_t(w) + 1) * (std::size_t(h) + 1), 0);
    auto at = [&](int x, int y) -> std::uint32_t& { return sat[std::size_t(y) * (w + 1) + x]; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            bool edge = false;
            for (const std::vector<float>* m : {&a, &b}) {
                const bool c = in((*m)[std::size_t(y) * w + x]);
                if (x + 1 < w && in((*m)[std::size_t(y) * w + x + 1]) != c) edge = true;
                if (y + 1 < h && in((*m)[std::size_t(y + 1) * w + x]) != c) edge = true;
            }
            at(x + 1, y + 1) = (edge ? 1u : 0u) + at(x, y + 1) + at(x + 1, y) - at(x, y);
        }
    CoverageAgreement g;
    std::size_t both = 0, either = 0;
    double diff = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (r >= 0) {
                const int x0 = std::max(0, x - r), x1 = std::min(w, x + r + 1), y0 = std::max(0, y - r),
                          y1 = std::min(h, y + r + 1);
                if (at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0) == 0) continue;
            }
            const std::size_t i = std::size_t(y) * w + x;
            ++g.pixels;
            both += in(a[i]) && in(b[i]);
            either += in(a[i]) || in(b[i]);
            diff += std::abs(double(a[i]) - double(b[i]));
        }
    g.iou = either ? double(both) / double(either) : 1.0;
    g.meanAbsDifference = g.pixels ? diff / double(g.pixels) : 0.0;
    return g;
}

EdgeBandError compareEdgeBand(const FloatImage& a, const std::vector<float>& ca, const FloatImage& ref,
                              const std::vector<float>& cr, int grow) {
    const int w = ref.width, h = ref.height;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    TURF_CHECK(a.width == w && a.height == h && ca.size() == n && cr.size() == n,
               "images of different sizes");
    TURF_CHECK(a.channels.size() >= 3 && ref.channels.size() >= 3, "images without RGB");
    // The band: the reference's partial pixels, grown by a summed-area table.
    std::vector<std::uint32_t> sat((std::size_t(w) + 1) * (std::size_t(h) + 1), 0);
    auto at = [&](int x, int y) -> std::uint32_t& { return sat[std::size_t(y) * (w + 1) + x]; };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float c = cr[std::size_t(y) * w + x];
            at(x + 1, y + 1) = (c > 0.0f && c < 1.0f ? 1u : 0u) + at(x, y + 1) + at(x + 1, y) - at(x, y);
        }
    EdgeBandError e;
    double band = 0, interior = 0, area = 0, signedArea = 0;
    const std::size_t sa = a.channels.size(), sr = ref.channels.size();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * w + x;
            const int x0 = std::max(0, x - grow), x1 = std::min(w, x + grow + 1), y0 = std::max(0, y - grow),
                      y1 = std::min(h, y + grow + 1);
            const bool inBand = at(x1, y1) - at(x0, y1) - at(x1, y0) + at(x0, y0) > 0;
            double sq = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const double d = double(a.pixels[i * sa + k]) - double(ref.pixels[i * sr + k]);
                sq += d * d;
            }
            (inBand ? band : interior) += sq;
            (inBand ? e.bandPixels : e.interiorPixels) += 1;
            area += std::abs(double(ca[i]) - double(cr[i]));
            signedArea += double(ca[i]) - double(cr[i]);
        }
    e.bandRmse = e.bandPixels ? std::sqrt(band / (3.0 * double(e.bandPixels))) : 0.0;
    e.interiorRmse = e.interiorPixels ? std::sqrt(interior / (3.0 * double(e.interiorPixels))) : 0.0;
    // The edge's length: the total variation of the box-filtered reference.
    std::vector<double> box(n, 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double s = 0;
            int count = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    s += double(cr[std::size_t(yy) * w + xx]);
                    ++count;
                }
            box[std::size_t(y) * w + x] = s / count;
        }
    for (int y = 0; y + 1 < h; ++y)
        for (int x = 0; x + 1 < w; ++x) {
            const double c = box[std::size_t(y) * w + x];
            e.edgeLength +=
                std::hypot(box[std::size_t(y) * w + x + 1] - c, box[std::size_t(y + 1) * w + x] - c);
        }
    if (e.edgeLength > 0) {
        e.positionError = area / e.edgeLength;
        e.signedPositionError = signedArea / e.edgeLength;
    }
    return e;
}

std::vector<float> coverageOf(const FloatImage& img, const std::string& what) {
    const int nc = int(img.channels.size());
    for (const char* name : {"A", "Z"})
        for (int c = 0; c < nc; ++c)
            if (img.channels[c] == name) {
                std::vector<float> cov(std::size_t(img.width) * img.height);
                for (std::size_t p = 0; p < cov.size(); ++p) {
                    const float v = img.pixels[p * nc + c];
                    cov[p] = name[0] == 'A' ? std::clamp(v, 0.0f, 1.0f) : (v < 1.0f ? 1.0f : 0.0f);
                }
                return cov;
            }
    throw InputError(what, "channels", "has neither an A (coverage) nor a Z (depth) channel");
}

namespace {

// F and the between-groups share of values grouped into bins x bins by
// (u, v)'s fraction, each cell's fraction first moved by `move(cell)`.
template <class Move>
void groupedF(const std::vector<double>& values, const std::vector<float>& u, const std::vector<float>& v,
              int bins, Move move, double& f, double& share, std::size_t& pixels) {
    const std::size_t groups = std::size_t(bins) * std::size_t(bins);
    std::vector<double> sum(groups, 0.0), sumSq(groups, 0.0);
    std::vector<std::size_t> count(groups, 0);
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(values[i]) || !std::isfinite(u[i]) || !std::isfinite(v[i])) continue;
        const double cu = std::floor(double(u[i])), cv = std::floor(double(v[i]));
        const std::array<double, 2> m = move(cu, cv);
        double fu = double(u[i]) - cu + m[0], fv = double(v[i]) - cv + m[1];
        fu -= std::floor(fu);
        fv -= std::floor(fv);
        const std::size_t gu = std::min(std::size_t(fu * bins), std::size_t(bins - 1)),
                          gv = std::min(std::size_t(fv * bins), std::size_t(bins - 1));
        const std::size_t g = gv * std::size_t(bins) + gu;
        sum[g] += values[i];
        sumSq[g] += values[i] * values[i];
        ++count[g];
    }
    double total = 0, n = 0, k = 0;
    for (std::size_t g = 0; g < groups; ++g)
        if (count[g] >= 2) total += sum[g], n += double(count[g]), k += 1;
    pixels = std::size_t(n);
    f = share = 0;
    if (k < 2 || n <= k) return;
    const double mean = total / n;
    double between = 0, within = 0;
    for (std::size_t g = 0; g < groups; ++g) {
        if (count[g] < 2) continue;
        const double c = double(count[g]), m = sum[g] / c;
        between += c * (m - mean) * (m - mean);
        within += sumSq[g] - c * m * m;
    }
    within = std::max(within, 0.0);
    share = between + within > 0 ? between / (between + within) : 0.0;
    f = within > 0 ? (between / (k - 1)) / (within / (n - k)) : 0.0;
}

}  // namespace

TilePeriodicity tilePeriodicity(const std::vector<double>& values, const std::vector<float>& u,
                                const std::vector<float>& v, int bins) {
    TURF_CHECK(values.size() == u.size() && values.size() == v.size() && bins >= 1,
               "tilePeriodicity's inputs");
    // Each value less the mean of the 3 x 3 cells around its own (pixels
    // weighted alike): what changes over many cells (the light over a
    // field's distance, the sky's share toward the horizon) goes; the
    // pattern inside a cell, whose mean is a cell's mean, stays.
    using Cell = std::pair<std::int64_t, std::int64_t>;
    std::map<Cell, std::pair<double, double>> cells;  // sum, count
    auto usable = [&](std::size_t i) {
        return std::isfinite(values[i]) && std::isfinite(u[i]) && std::isfinite(v[i]);
    };
    auto cellOf = [&](std::size_t i) {
        return Cell(std::int64_t(std::floor(double(u[i]))), std::int64_t(std::floor(double(v[i]))));
    };
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!usable(i)) continue;
        auto& c = cells[cellOf(i)];
        c.first += values[i];
        c.second += 1;
    }
    std::vector<double> residual(values.size(), std::nan(""));
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (!usable(i)) continue;
        const Cell c = cellOf(i);
        double sum = 0, count = 0;
        for (std::int64_t dv = -1; dv <= 1; ++dv)
            for (std::int64_t du = -1; du <= 1; ++du) {
                const auto it = cells.find({c.first + du, c.second + dv});
                if (it != cells.end()) sum += it->second.first, count += it->second.second;
            }
        residual[i] = values[i] - sum / count;
    }
    TilePeriodicity t;
    groupedF(
        residual, u, v, bins,
        [](double, double) {
            return std::array<double, 2>{0.0, 0.0};
        },
        t.f, t.share, t.pixels);
    // The same pixels grouped after a random shift per cell, keyed by the
    // cell: whatever repeats with the tile is scattered, what neighbouring
    // pixels share is not.
    double share = 0;
    std::size_t pixels = 0;
    groupedF(
        residual, u, v, bins,
        [](double cu, double cv) {
            KeyedRandom r(0x5c4a, std::uint64_t(std::int64_t(cu)), std::uint64_t(std::int64_t(cv)));
            const double a = double(r.next());
            return std::array<double, 2>{a, double(r.next())};
        },
        t.fScattered, share, pixels);
    return t;
}

}  // namespace turf
