// SSIM against its closed forms, and the comparison the study reports.
#include <bit>
#include <cmath>

#include <gtest/gtest.h>

#include "base/error.h"
#include "base/image_metrics.h"
#include "base/keyed_random.h"
#include "base/measure.h"
#include "base/ulp.h"

using namespace turf;

namespace {
std::vector<float> noise(int n, std::uint64_t seed, float lo, float hi) {
    std::vector<float> v(n);
    for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * KeyedRandom(seed, std::uint64_t(i)).next();
    return v;
}
}  // namespace

TEST(Ssim, IdenticalImagesScoreOne) {
    auto x = noise(40 * 30, 1, 0, 1);
    EXPECT_NEAR(ssim(x, x, 40, 30), 1.0, 1e-12);
}

// Two constant images a and b: the variances vanish and SSIM is the
// luminance term alone, (2ab + C1) / (a^2 + b^2 + C1).
TEST(Ssim, ConstantImagesGiveTheLuminanceTerm) {
    const float a = 0.3f, b = 0.6f;
    std::vector<float> x(32 * 32, a), y(32 * 32, b);
    const double da = double(a), db = double(b), c1 = 1e-4,
                 want = (2.0 * da * db + c1) / (da * da + db * db + c1);
    EXPECT_NEAR(ssim(x, y, 32, 32), want, 1e-9);
}

// Same mean, y = mean + s (x - mean): luminance 1, and the rest is
// (2 s var + C2) / ((1 + s^2) var + C2) window by window.
TEST(Ssim, ScaledContrastFallsAsTheScaleGrowsAndIsSymmetric) {
    auto x = noise(48 * 48, 2, 0.3f, 0.7f);
    auto scaled = [&](float s) {
        std::vector<float> y(x.size());
        for (std::size_t i = 0; i < x.size(); ++i) y[i] = 0.5f + s * (x[i] - 0.5f);
        return y;
    };
    double prev = 1.0;
    for (float s : {0.9f, 0.6f, 0.3f, 0.0f}) {
        double v = ssim(x, scaled(s), 48, 48);
        EXPECT_LT(v, prev);
        prev = v;
    }
    EXPECT_NEAR(ssim(x, scaled(0.5f), 48, 48), ssim(scaled(0.5f), x, 48, 48), 1e-12);
}

TEST(CompareImages, RmseAndPsnrOfAConstantOffset) {
    FloatImage a{24, 16, {"R", "G", "B"}, std::vector<float>(24 * 16 * 3, 0.25f)}, b = a;
    for (float& v : b.pixels) v += 0.1f;
    ImageError e = compareImages(a, b);
    EXPECT_NEAR(e.rmse, 0.1, 1e-6);
    EXPECT_NEAR(e.psnr, 20.0, 1e-3);  // 20 log10(1 / 0.1)
    EXPECT_LT(e.ssim, 1.0);
    EXPECT_NEAR(compareImages(a, a).ssim, 1.0, 1e-12);
}

// Two discs, one shifted by a pixel: the band holds both edges and nothing
// far from them, and the IoU falls as the shift grows.
TEST(Coverage, BandScoresOnlyNearAnEdgeOfEitherMask) {
    const int w = 64, h = 64;
    auto disc = [&](float cx) {
        std::vector<float> m(std::size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                m[std::size_t(y) * w + x] =
                    (float(x) - cx) * (float(x) - cx) + (float(y) - 32.f) * (float(y) - 32.f) < 20.f * 20.f
                        ? 1.0f
                        : 0.0f;
        return m;
    };
    const auto a = disc(32), b = disc(33), c = disc(36);
    CoverageAgreement same = compareCoverage(a, a, w, h, 3);
    EXPECT_EQ(same.iou, 1.0);
    EXPECT_EQ(same.meanAbsDifference, 0.0);
    CoverageAgreement one = compareCoverage(a, b, w, h, 3), four = compareCoverage(a, c, w, h, 3);
    EXPECT_LT(one.pixels, std::size_t(w) * h / 2) << "the band is a ring, not the image";
    EXPECT_GT(one.iou, four.iou);
    EXPECT_LT(one.meanAbsDifference, four.meanAbsDifference);
    EXPECT_EQ(compareCoverage(a, b, w, h, -1).pixels, std::size_t(w) * h);
    // A false hole far from the disc's edge is an edge of its own: scored.
    auto holed = a;
    holed[std::size_t(32) * w + 32] = 0.0f;
    EXPECT_LT(compareCoverage(a, holed, w, h, 3).iou, 1.0);
}

// A field's far edge, straight and slanted (one pixel up per eight across):
// the reference's coverage exact per pixel, a binary render's edge moved by
// d pixels. The position error is d within a tenth of a pixel, signed by
// who covers more; the colour error splits into the band and the rest.
TEST(EdgeBand, PositionErrorIsTheShiftInPixels) {
    const int w = 96, h = 64;
    auto field = [&](double edge, bool binary) {  // covered below the line y = edge + x / 8
        FloatImage img{w, h, {"R", "G", "B"}, std::vector<float>(std::size_t(w) * h * 3, 0.8f)};
        std::vector<float> cov(std::size_t(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                // The covered share of pixel (x, y), sampled 64 x 64.
                int in = 0;
                for (int sy = 0; sy < 64; ++sy)
                    for (int sx = 0; sx < 64; ++sx)
                        in += y + (sy + 0.5) / 64 > edge + (x + (sx + 0.5) / 64) / 8;
                double c = in / 4096.0;
                if (binary) c = c >= 0.5 ? 1.0 : 0.0;
                cov[std::size_t(y) * w + x] = float(c);
                for (int k = 0; k < 3; ++k)
                    img.pixels[(std::size_t(y) * w + x) * 3 + k] = float(0.2 * c + 0.8 * (1 - c));
            }
        return std::pair{img, cov};
    };
    const auto [truth, truthCov] = field(20.3, false);
    for (double d : {0.0, 0.5, 2.0, -3.0}) {
        const auto [render, renderCov] = field(20.3 - d, true);  // its edge d pixels higher: covers more
        const EdgeBandError e = compareEdgeBand(render, renderCov, truth, truthCov);
        EXPECT_NEAR(e.signedPositionError, d, 0.1) << d;
        EXPECT_NEAR(e.positionError, std::max(std::abs(d), 0.0), d == 0.0 ? 0.3 : 0.1) << d;
        EXPECT_NEAR(e.edgeLength, std::hypot(96.0, 12.0), 3.0);
        EXPECT_GT(e.bandPixels, 5u * w / 2);
        EXPECT_LT(e.bandPixels, 7u * w);
        EXPECT_EQ(e.bandPixels + e.interiorPixels, std::size_t(w) * h);
        if (std::abs(d) <= 2.0) {
            EXPECT_EQ(e.interiorRmse, 0.0) << d;  // every change within the band
        }
        EXPECT_GT(e.bandRmse, 0.0);
    }
}

TEST(Coverage, ComesFromAlphaElseFromDepth) {
    FloatImage truth{2, 1, {"R", "G", "B", "A"}, {0, 0, 0, 0.25f, 0, 0, 0, 1}};
    FloatImage render{2, 1, {"R", "G", "B", "Z"}, {0, 0, 0, 0.3f, 0, 0, 0, 1}};
    EXPECT_EQ(coverageOf(truth, "t"), (std::vector<float>{0.25f, 1.0f}));
    EXPECT_EQ(coverageOf(render, "r"), (std::vector<float>{1.0f, 0.0f}));
    FloatImage rgb{1, 1, {"R", "G", "B"}, {0, 0, 0}};
    EXPECT_THROW(coverageOf(rgb, "rgb"), InputError);
}

// Bits are bits (base/ulp.h): +0 and -0 differ, and so do two NaNs of
// different payloads, though their ULP distance is 0.
TEST(Ulp, BitsDifferWhereTheDistanceIsZero) {
    EXPECT_TRUE(turf::bitsDiffer(0.0f, -0.0f));
    EXPECT_EQ(turf::ulpDistance(0.0f, -0.0f), 0u);
    const float nanA = std::bit_cast<float>(0x7FC00000u), nanB = std::bit_cast<float>(0x7FC00001u);
    EXPECT_TRUE(turf::bitsDiffer(nanA, nanB));
    EXPECT_FALSE(turf::bitsDiffer(nanA, nanA));
    EXPECT_FALSE(turf::bitsDiffer(1.0f, 1.0f));
}

// ULP distance (base/ulp.h): a line through zero, signs on either side.
TEST(Ulp, DistanceIsContinuousThroughZero) {
    const float tiny = std::nextafter(0.0f, 1.0f);
    EXPECT_EQ(turf::ulpDistance(0.0f, -0.0f), 0u);
    EXPECT_EQ(turf::ulpDistance(tiny, -tiny), 2u);
    EXPECT_EQ(turf::ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
    EXPECT_EQ(turf::ulpDistance(-1.0f, std::nextafter(-1.0f, -2.0f)), 1u);
    EXPECT_EQ(turf::ulpDistance(std::nanf(""), std::nanf("")), 0u);
    EXPECT_EQ(turf::ulpDistance(1.0f, std::nanf("")), 0xFFFFFFFFu);
    EXPECT_EQ(turf::ulpDistance(-1.0f, 1.0f), 2u * 0x3F800000u);
}

// The statistics quoted beside a measurement (base/measure.h), one
// definition for bench, study and budget: quartiles by linear
// interpolation between order statistics, whatever the order of the runs.
TEST(Measure, MedianAndQuartilesInterpolate) {
    const turf::Spread s = turf::spreadOf({4, 1, 3, 2});
    EXPECT_DOUBLE_EQ(s.median, 2.5);
    EXPECT_DOUBLE_EQ(s.q1, 1.75);
    EXPECT_DOUBLE_EQ(s.q3, 3.25);
    EXPECT_DOUBLE_EQ(s.iqr(), 1.5);
    EXPECT_DOUBLE_EQ(turf::median({5, 1, 9}), 5);
    EXPECT_DOUBLE_EQ(turf::spreadOf({7}).iqr(), 0);
    EXPECT_EQ(turf::spreadOf({}).median, -1);
    EXPECT_EQ(turf::formatNumber("%.2f ms", 3.14159), "3.14 ms");
}

// A pattern that repeats with the tile stands out of noise however the
// pixels sample the tile; noise alone, or the pattern shifted per cell by a
// random amount, gives F near 1.
TEST(TilePeriodicity, FindsWhatRepeatsWithTheTileAndNothingElse) {
    KeyedRandom rng(0x7e71, 3);
    const std::size_t n = 40000;
    std::vector<double> periodic(n), noise(n), shifted(n);
    std::vector<float> u(n), v(n);
    for (std::size_t i = 0; i < n; ++i) {
        u[i] = 40.0f * rng.next() - 20.0f;  // cells on both sides of 0
        v[i] = 40.0f * rng.next() - 20.0f;
        auto pattern = [](double a, double b) { return std::sin(6.2831853 * a) * std::cos(12.566371 * b); };
        const double e = double(rng.next()) - 0.5;
        periodic[i] = 0.3 * pattern(double(u[i]), double(v[i])) + e;
        noise[i] = e;
        // A shift per cell keyed by the cell: no part of the pattern repeats.
        const double cu = std::floor(double(u[i])), cv = std::floor(double(v[i]));
        KeyedRandom cell(0x5e11, std::uint64_t(cu + 100), std::uint64_t(cv + 100));
        shifted[i] = 0.3 * pattern(double(u[i] + cell.next()), double(v[i] + cell.next())) + e;
    }
    const TilePeriodicity p = tilePeriodicity(periodic, u, v), z = tilePeriodicity(noise, u, v),
                          s = tilePeriodicity(shifted, u, v);
    EXPECT_EQ(p.pixels, n);
    EXPECT_GT(p.f, 30.0);      // 1 + (n / 256) x 0.0225 / (1 / 12) = 43
    EXPECT_GT(p.share, 0.15);  // 0.0225 / (0.0225 + 1 / 12) = 0.21
    EXPECT_NEAR(z.f, 1.0, 0.15);
    EXPECT_NEAR(s.f, 1.0, 0.35);
    EXPECT_LT(z.share, 0.01);
    // Scattered, the periodic pattern is gone; noise and the shifted
    // pattern stay where they were.
    EXPECT_NEAR(p.fScattered, 1.0, 0.35);
    EXPECT_NEAR(z.fScattered, z.f, 0.3);
    EXPECT_NEAR(s.fScattered, s.f, 0.5);
}

// A flat field seen level: each image row has one fraction of v, and the
// light changes from row to row. That is no repetition: taken out over the
// cells around each value, it leaves F near 1.
TEST(TilePeriodicity, ALightGradientAlongRowsIsNoRepetition) {
    KeyedRandom rng(0x7e72, 4);
    std::vector<double> values;
    std::vector<float> u, v;
    for (int row = 0; row < 400; ++row)
        for (int k = 0; k < 100; ++k) {
            u.push_back(40.0f * rng.next());
            v.push_back(0.37f * float(row));
            values.push_back(0.002 * row + 0.3 * (double(rng.next()) - 0.5));
        }
    const TilePeriodicity t = tilePeriodicity(values, u, v);
    EXPECT_NEAR(t.f, 1.0, 0.3);
    EXPECT_NEAR(t.fScattered, 1.0, 0.3);
}
