// What a measurement is quoted with: the median of repeated runs and its
// interquartile range, seconds since a start, one number printed with a
// format. One module for bench, study and budget, so that the same timings
// give the same figures wherever they are quoted.
#pragma once

#include <chrono>
#include <string>
#include <vector>

namespace turf {

// A sample's median and quartiles, each by linear interpolation between
// order statistics (the usual definition, numpy's default); all -1 for an
// empty sample.
struct Spread {
    double median = -1, q1 = -1, q3 = -1;
    double iqr() const { return q3 - q1; }
};
Spread spreadOf(std::vector<double> v);
inline double median(std::vector<double> v) {
    return spreadOf(std::move(v)).median;
}

using Clock = std::chrono::steady_clock;
inline double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// `format` (one printf conversion) applied to v.
std::string formatNumber(const char* format, double v);

}  // namespace turf
