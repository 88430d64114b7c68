#include "base/measure.h"

#include <algorithm>
#include <cstdio>

namespace turf {

Spread spreadOf(std::vector<double> v) {
    Spread s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto at = [&](double q) {
        const double i = q * double(v.size() - 1);
        const std::size_t lo = std::size_t(i);
        return lo + 1 < v.size() ? v[lo] + (i - double(lo)) * (v[lo + 1] - v[lo]) : v[lo];
    };
    s.median = at(0.5), s.q1 = at(0.25), s.q3 = at(0.75);
    return s;
}

std::string formatNumber(const char* format, double v) {
    char b[64];
    std::snprintf(b, sizeof b, format, v);
    return b;
}

}  // namespace turf
