// RGB -> YCbCr, the forward half of the one colour matrix (paper §3.2). The
// inverse lives only in shaders/btf_common.glsl (ycbcrToRgb), so both
// renderers decode with the same arithmetic. Linear float, no offsets.
#pragma once

#include <array>

namespace turf {

inline constexpr float kYcbcrKr = 0.2126f;
inline constexpr float kYcbcrKb = 0.0722f;
inline constexpr float kYcbcrKg = 0.7152f;

inline std::array<float, 3> rgbToYcbcr(float r, float g, float b) {
    float y = kYcbcrKr * r + kYcbcrKg * g + kYcbcrKb * b;
    float cb = (b - y) / (2.0f - 2.0f * kYcbcrKb);
    float cr = (r - y) / (2.0f - 2.0f * kYcbcrKr);
    return {y, cb, cr};
}

}  // namespace turf
