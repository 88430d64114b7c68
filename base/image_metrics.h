// How far one picture is from another: RMSE and PSNR of linear RGB through
// OpenImageIO's comparison, and SSIM (Wang, Bovik, Sheikh and Simoncelli
// 2004) of display luma. OpenImageIO 2.4 has no SSIM and OpenCV's quality
// module pulls in 118 Debian packages, so SSIM is the paper's formula here,
// tested against its closed forms (tests/image_metrics_test.cpp).
#pragma once

#include <string>
#include <vector>

#include "base/float_image.h"

namespace turf {

struct ImageError {
    double rmse = 0;  // linear RGB, all channels
    double psnr = 0;  // dB against a peak of 1 (infinite when identical)
    double ssim = 1;  // mean SSIM of sRGB-encoded luma in [0, 1]
};

// Compares the first three channels of two images of the same size.
ImageError compareImages(const FloatImage& a, const FloatImage& b);

// SSIM of two single-channel images (values in [0, 1], row-major, w x h):
// an 11 x 11 Gaussian window of sigma 1.5, K1 = 0.01, K2 = 0.03, L = 1,
// averaged over the windows that fit inside the image.
double ssim(const std::vector<float>& x, const std::vector<float>& y, int w, int h);

// Silhouettes (docs/design.md §6): how well two coverage masks agree. A
// coverage is per pixel in [0, 1]: the truth's A channel (the fraction of
// its paths that met geometry), a render's A (its framebuffer's alpha:
// raster/framebuffer.h toImageWithCoverage), or an older render's Z < 1.
// Only a band is scored: the pixels within `bandRadius` (Chebyshev) of a
// mask edge (coverage >= 0.5 next to < 0.5) in either image, so that a
// false hole far from the true edge counts too; bandRadius < 0 scores every
// pixel.
struct CoverageAgreement {
    double iou = 1;                // |A and B| / |A or B| of the >= 0.5 masks
    double meanAbsDifference = 0;  // mean |a - b| of the coverages
    std::size_t pixels = 0;        // pixels scored
};
CoverageAgreement compareCoverage(const std::vector<float>& a, const std::vector<float>& b, int w, int h,
                                  int bandRadius);
// Edges apart from the rest (docs/design.md §6): the colour error in the
// edge band — the reference's partial coverage (0 < A < 1: some of its
// paths missed), grown by `grow` pixels (Chebyshev) — and in the interior,
// every other pixel; and where the edge lies. The edge's position error is
// the area between the two coverages (every pixel) per pixel of the
// reference's edge length, in pixels: a straight edge moved by d pixels
// gives d. The length is the total variation of the reference's coverage
// after a 3 x 3 box filter, which keeps a clean edge's and calms a noisy
// truth's. Signed: positive where `a` covers more than the reference.
struct EdgeBandError {
    std::size_t bandPixels = 0, interiorPixels = 0;
    double bandRmse = 0, interiorRmse = 0;  // linear RGB, all three channels
    double edgeLength = 0;                  // pixels
    double positionError = 0, signedPositionError = 0;
};
EdgeBandError compareEdgeBand(const FloatImage& a, const std::vector<float>& coverageA, const FloatImage& ref,
                              const std::vector<float>& coverageRef, int grow = 2);

// How much of an image repeats with the tile (docs/design.md §6, tiling):
// its values grouped by where each pixel lies in its tile cell (the
// fraction of its tile coordinates, in bins x bins groups), and the
// one-way analysis of variance's F: the variance between the groups' means
// per degree of freedom over the variance within them. F is the image's
// power at the tile's frequency and all its harmonics over the noise
// floor: about 1 where nothing repeats with the tile, large where the one
// tile shows. Pixels of any view, perspective included: the grouping is
// in the tile's coordinates, not the screen's. Neighbouring pixels that
// see the same blade raise F too where a bin is a few pixels wide, so the
// same pixels are grouped again with each cell's fraction moved by a
// random amount keyed by the cell (fScattered): that scatters what repeats
// with the tile and keeps what neighbours share. What changes over many
// cells is taken out first (each value less the mean of the 3 x 3 cells
// around its own): a row of a flat field seen level has one fraction of
// the tile's v, so the light's fall with distance would otherwise group by
// v as if it repeated.
struct TilePeriodicity {
    double f = 0;            // F of the groups (1: no periodic part beyond noise)
    double fScattered = 0;   // F of the groups after a random move per cell
    double share = 0;        // the variance between the groups' means over all the variance
    std::size_t pixels = 0;  // values grouped (the groups with at least two)
};
TilePeriodicity tilePeriodicity(const std::vector<double>& values, const std::vector<float>& u,
                                const std::vector<float>& v, int bins = 16);

// The coverage of an image: its "A" channel, else Z < 1, else it has none
// (InputError naming `what`).
std::vector<float> coverageOf(const FloatImage& img, const std::string& what);

}  // namespace turf
