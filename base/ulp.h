// Two measures of how two floats differ. bitsDiffer is what "bit-identical"
// means in every count and claim (replay, the steps, the whole pipeline):
// +0 and -0 differ, and so do NaNs of different payloads. ulpDistance is
// the size of a difference, reported beside the count: 0 for equal bits,
// for +0 and -0, and for two NaNs; the largest value when one only is NaN.
// Header-only, so that turf-replay (which links none of turf's libraries)
// counts differences the same way.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace turf {

inline bool bitsDiffer(float a, float b) {
    return std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(b);
}

inline std::uint32_t ulpDistance(float a, float b) {
    if (std::isnan(a) && std::isnan(b)) return 0;
    if (std::isnan(a) || std::isnan(b)) return 0xFFFFFFFFu;
    // Signed magnitude to a line: -0 and +0 both 0, the smallest
    // denormals -1 and 1.
    auto key = [](float f) {
        const std::uint32_t u = std::bit_cast<std::uint32_t>(f);
        const std::int64_t magnitude = std::int64_t(u & 0x7FFFFFFFu);
        return (u & 0x80000000u) ? -magnitude : magnitude;
    };
    std::int64_t d = key(a) - key(b);
    d = d < 0 ? -d : d;
    return std::uint32_t(std::min<std::int64_t>(d, 0xFFFFFFFFLL));
}

}  // namespace turf
