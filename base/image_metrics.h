// How far one picture is from another: RMSE and PSNR of linear RGB through
// OpenImageIO's comparison, and SSIM (Wang, Bovik, Sheikh and Simoncelli
// 2004) of display luma. OpenImageIO 2.4 has no SSIM and OpenCV's quality
// module pulls in 118 Debian packages, so SSIM is the paper's formula here,
// tested against its closed forms (tests/image_metrics_test.cpp).
#pragma once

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

}  // namespace turf
