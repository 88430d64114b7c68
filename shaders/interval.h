// Intervals: the value types of the precision verdict (docs/design.md §3, the
// precision verdict; issue: where a GPU first diverges). The shared shader
// compiled over them (raster/interval_shaders.h) carries, for every value,
//   v       the oracle's own value, computed exactly as the scalar oracle
//           computes it (same float operations, same order), and
//   lo, hi  the range every conforming GLSL implementation may produce for
//           it, given the same inputs and uniforms.
// GLSL 4.50 §4.7.1 (and ARB_shader_precision) allow, per operation:
//   a + b, a - b, a * b   correctly rounded in a rounding mode the shader
//                         cannot set: [round down, round up] of the exact
//                         result. Since a product's range holds its exact
//                         value, a * b + c contracted into one fma is inside
//                         too (the contraction `precise` forbids elsewhere).
//   a / b                 2.5 ULP of the exact quotient for |b| in
//                         [2^-126, 2^126]; undefined (any value) outside.
//   inversesqrt(x)        2 ULP; sqrt(x) "inherited from 1.0 / inversesqrt(x)".
//   conversions, min, max, abs, floor, ceil, comparisons: exact.
//   denormals             "may be flushed to zero" wherever one is input or
//                         produced: a range that holds one also holds 0.
// Decisions follow v, the oracle's path, so every subscript and fetch is the
// oracle's own. Where the range would decide differently (an `if` on a
// condition that is true for some allowed values and false for others, a
// subscript whose range is not one index), the verdict for this fragment is
// void: `uncertain()` records it. A pick over such a condition takes the
// hull of both sides instead, and anyLane() runs the work either side may
// need: the shader's SPMD form (shaders/lanes.glsl) is what keeps most
// fragments certain.
#pragma once

#include <algorithm>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

namespace turf::interval {

// Set when the fragment's verdict is void (see above); cleared before each
// path, read after it.
inline bool& uncertain() {
    thread_local bool u = false;
    return u;
}
// Where a verdict is voided (one place, for a debugger's breakpoint).
[[gnu::noinline]] inline void markUncertain() {
    uncertain() = true;
}
// anyLane() over a condition that may go either way runs the work; a loop
// that would never settle (a range that keeps both outcomes possible) gives
// up after this many such decisions per path, and its verdict is void.
inline constexpr int kUncertainLoopBudget = 256;
inline int& uncertainDecisions() {
    thread_local int n = 0;
    return n;
}

// The paths of one fragment: at each choice (an `if` some allowed value
// decides otherwise, an int() that may truncate to neighbouring integers,
// a pick of two integers over an uncertain condition) a path takes one
// alternative. The driver (raster/interval_grass.cpp) runs the oracle's
// path first (every choice its own), then each other path by forcing a
// prefix of choices.
inline constexpr int kChoiceAlternatives = 4;
struct Choices {
    std::vector<int> forced;  // the alternatives this path takes first
    std::size_t next = 0;
    std::vector<std::pair<int, int>> taken;  // (alternatives, the one taken) per choice
};
inline Choices& choices() {
    thread_local Choices c;
    return c;
}
// One of `alternatives` ways (0 .. alternatives - 1); `oracle` is the
// oracle's own.
inline int choose(int alternatives, int oracle) {
    Choices& c = choices();
    const int k = c.next < c.forced.size() ? c.forced[c.next] : oracle;
    ++c.next;
    c.taken.emplace_back(alternatives, k);
    return k;
}

// ---- Exact float <-> double, independent of the FTZ/DAZ mode ---------------
// The oracle runs with denormals flushed (base/denormals.h), and so does v
// here; the bounds must not be: a denormal float reaches a double by its
// bits, and a double leaves as the float just below or above it by bits.

inline double toDouble(float f) {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(f);
    if ((b & 0x7F800000u) == 0 && (b & 0x007FFFFFu) != 0) {
        const double m = double(b & 0x007FFFFFu) * 0x1p-149;  // normal in double
        return (b & 0x80000000u) ? -m : m;
    }
    return double(f);
}

// The next float toward -inf / +inf, by bits (+0 and -0 alike).
inline float nextDown(float f) {
    if (std::isnan(f) || f == -std::numeric_limits<float>::infinity()) return f;
    const std::uint32_t b = std::bit_cast<std::uint32_t>(f);
    if ((b & 0x7FFFFFFFu) == 0) return std::bit_cast<float>(0x80000001u);
    return std::bit_cast<float>((b & 0x80000000u) ? b + 1 : b - 1);
}
inline float nextUp(float f) {
    return -nextDown(-f);
}

// The largest float <= d + err and the smallest >= d + err, where d + err is
// the exact value (err: the residual of a two-sum, 0 where d is exact).
inline float roundDown(double d, double err = 0.0) {
    if (std::isnan(d)) return std::numeric_limits<float>::quiet_NaN();
    if (d != 0.0 && std::fabs(d) < double(FLT_MIN)) {  // a denormal: by bits
        const double m = d * 0x1p149;
        double k = std::floor(m);
        if (k == m && err < 0.0) k -= 1.0;
        const std::uint32_t mag = std::uint32_t(std::fabs(k));
        return std::bit_cast<float>(k < 0.0 ? (0x80000000u | mag) : mag);
    }
    float f = float(d);  // nearest, never a denormal here
    const double back = toDouble(f);
    if (back > d || (back == d && err < 0.0)) f = nextDown(f);
    return f;
}
inline float roundUp(double d, double err = 0.0) {
    return -roundDown(-d, -err);
}

// The exact residual of a + b in double (Knuth's two-sum): a + b = s + err.
inline double twoSumError(double a, double b, double s) {
    if (!std::isfinite(s)) return 0.0;
    const double bv = s - a;
    const double av = s - bv;
    return (a - av) + (b - bv);
}

// The smaller and the larger of two ends, compared exactly (a float
// comparison would take a denormal for 0 under DAZ).
inline float lower(float a, float b) {
    return toDouble(b) < toDouble(a) ? b : a;
}
inline float upper(float a, float b) {
    return toDouble(a) < toDouble(b) ? b : a;
}

// One unit in the last place of a float near x (x a double): the spacing
// of the floats in x's binade.
inline double ulpOf(double x) {
    const double a = std::fabs(x);
    if (!(a >= double(FLT_MIN))) return 0x1p-149;
    if (!std::isfinite(a)) return std::numeric_limits<double>::infinity();
    return std::ldexp(1.0, std::ilogb(a) - 23);
}

// The lowest and the highest real within `ulps` ULP of some exact result in
// [lo, hi] (lo <= hi, finite), a hair wider for the double arithmetic
// (2^-50 relative). Not simply at the ends: a ULP doubles at each power of
// two, so below a positive range the lowest may lie under the first power
// of two inside it (above a negative one, symmetrically).
inline double lowestWithin(double lo, double hi, double ulps) {
    double best = lo - ulps * ulpOf(lo) - std::fabs(lo) * 0x1p-50;
    if (lo > 0.0) {
        const double p = std::ldexp(1.0, std::ilogb(lo) + 1);
        if (p <= hi) best = std::min(best, p - ulps * ulpOf(p) - p * 0x1p-50);
    }
    return best;
}
inline double highestWithin(double lo, double hi, double ulps) {
    return -lowestWithin(-hi, -lo, ulps);
}
// The floats in [lo, hi] (reals): rounded inward, since an allowance of so
// many ULP is already on the float result. Beyond the largest float the
// result may be that float or the infinity.
inline float floatAtOrAbove(double x) {
    if (x > double(FLT_MAX)) return FLT_MAX;
    return roundUp(x);
}
inline float floatAtOrBelow(double x) {
    return -floatAtOrAbove(-x);
}

// ---- Float ------------------------------------------------------------------

struct Bool;
struct Int;

struct Float {
    float v = 0.0f;   // the oracle's value
    float lo = 0.0f;  // every allowed value lies in [lo, hi] ...
    float hi = 0.0f;
    bool nan = false;  // ... or is NaN where this is set

    Float() = default;
    Float(float f) : v(f), lo(f), hi(f), nan(std::isnan(f)) {  // NOLINT: a literal or a uniform
        if (nan) widenToAll();
        flushAllowance();
    }
    static Float of(float v, float lo, float hi, bool nan) {
        Float r;
        r.v = v;
        r.lo = lo;
        r.hi = hi;
        r.nan = nan || std::isnan(lo) || std::isnan(hi);
        if (r.nan) r.widenToAll();
        r.flushAllowance();
        return r;
    }
    explicit Float(Int i);
    explicit Float(Bool b);
    Float operator-() const { return of(-v, -hi, -lo, nan); }

    bool isPoint() const {
        return !nan && lo == hi && std::bit_cast<std::uint32_t>(lo) == std::bit_cast<std::uint32_t>(hi);
    }
    // Whether f is one of the allowed values (NaN only where NaN is).
    bool allows(float f) const {
        if (std::isnan(f)) return nan;
        const double d = toDouble(f);
        return toDouble(lo) <= d && d <= toDouble(hi);
    }

private:
    void widenToAll() {
        lo = -std::numeric_limits<float>::infinity();
        hi = std::numeric_limits<float>::infinity();
    }
    // A range that holds a denormal also holds 0 (GLSL may flush it).
    void flushAllowance() {
        const std::uint32_t l = std::bit_cast<std::uint32_t>(lo), h = std::bit_cast<std::uint32_t>(hi);
        if (l - 1u < 0x007FFFFFu) lo = 0.0f;            // a positive denormal
        if (h - 0x80000001u < 0x007FFFFFu) hi = -0.0f;  // a negative one
    }
};

// Bounds of an exact result known at its two ends (dlo <= dhi, with their
// residuals), rounded outward.
inline Float fromExact(float v, double dlo, double elo, double dhi, double ehi, bool nan) {
    return Float::of(v, roundDown(dlo, elo), roundUp(dhi, ehi), nan);
}

inline Float operator+(Float a, Float b) {
    const double al = toDouble(a.lo), ah = toDouble(a.hi), bl = toDouble(b.lo), bh = toDouble(b.hi);
    const double sl = al + bl, sh = ah + bh;
    const bool nan = a.nan || b.nan || std::isnan(sl) || std::isnan(sh) ||
                     (std::isinf(al) && std::isinf(bh) && al != bh) ||
                     (std::isinf(ah) && std::isinf(bl) && ah != bl);
    return fromExact(a.v + b.v, sl, twoSumError(al, bl, sl), sh, twoSumError(ah, bh, sh), nan);
}
inline Float operator-(Float a, Float b) {
    const Float r = a + (-b);
    return Float::of(a.v - b.v, r.lo, r.hi, r.nan);
}
inline Float operator*(Float a, Float b) {
    const double al = toDouble(a.lo), ah = toDouble(a.hi), bl = toDouble(b.lo), bh = toDouble(b.hi);
    // Products of two floats are exact in double.
    const double p[4] = {al * bl, al * bh, ah * bl, ah * bh};
    bool nan = a.nan || b.nan;
    double lo = p[0], hi = p[0];
    for (double q : p) {
        nan = nan || std::isnan(q);
        lo = std::min(lo, q);
        hi = std::max(hi, q);
    }
    // 0 * inf inside the ranges (not only at their ends).
    const bool aZero = al <= 0.0 && ah >= 0.0, bZero = bl <= 0.0 && bh >= 0.0;
    const bool aInf = std::isinf(al) || std::isinf(ah), bInf = std::isinf(bl) || std::isinf(bh);
    nan = nan || (aZero && bInf) || (bZero && aInf);
    return fromExact(a.v * b.v, lo, 0.0, hi, 0.0, nan);
}
// 2.5 ULP of the exact quotient, for |b| in [2^-126, 2^126]; any value
// where b's range reaches outside that.
inline Float operator/(Float a, Float b) {
    const float v = a.v / b.v;
    const double al = toDouble(a.lo), ah = toDouble(a.hi), bl = toDouble(b.lo), bh = toDouble(b.hi);
    const bool bInRange = (bl >= 0x1p-126 && bh <= 0x1p126) || (bh <= -0x1p-126 && bl >= -0x1p126);
    if (a.nan || b.nan || !bInRange || !std::isfinite(al) || !std::isfinite(ah))
        return Float::of(v, -INFINITY, INFINITY, true);
    const double q[4] = {al / bl, al / bh, ah / bl, ah / bh};
    double lo = std::min(std::min(q[0], q[1]), std::min(q[2], q[3]));
    double hi = std::max(std::max(q[0], q[1]), std::max(q[2], q[3]));
    // The floats within 2.5 ULP of an exact quotient.
    const float l = std::isfinite(lo) ? floatAtOrAbove(lowestWithin(lo, hi, 2.5)) : -INFINITY;
    const float h = std::isfinite(hi) ? floatAtOrBelow(highestWithin(lo, hi, 2.5)) : INFINITY;
    return Float::of(v, l, std::isfinite(hi) && hi > double(FLT_MAX) ? INFINITY : h, false);
}
inline Float operator+(Float a, float b) {
    return a + Float(b);
}
inline Float operator+(float a, Float b) {
    return Float(a) + b;
}
inline Float operator-(Float a, float b) {
    return a - Float(b);
}
inline Float operator-(float a, Float b) {
    return Float(a) - b;
}
inline Float operator*(Float a, float b) {
    return a * Float(b);
}
inline Float operator*(float a, Float b) {
    return Float(a) * b;
}
inline Float operator/(Float a, float b) {
    return a / Float(b);
}
inline Float operator/(float a, Float b) {
    return Float(a) / b;
}
inline Float& operator+=(Float& a, Float b) {
    return a = a + b;
}
inline Float& operator-=(Float& a, Float b) {
    return a = a - b;
}
inline Float& operator*=(Float& a, Float b) {
    return a = a * b;
}
inline Float& operator/=(Float& a, Float b) {
    return a = a / b;
}

// sqrt(x) = 1 / inversesqrt(x): a float r within 2 ULP of the exact
// inversesqrt, then a float within 2.5 ULP of the exact 1 / r (GLSL's
// "inherited" precision). r ranges over the floats within 2 ULP of
// [1/sqrt(h), 1/sqrt(l)], and the result over the floats within 2.5 ULP of
// their reciprocals.
inline Float sqrt(Float x) {
    const float v = std::sqrt(x.v);
    const double l = toDouble(x.lo), h = toDouble(x.hi);
    if (x.nan || l < 0.0) return Float::of(v, -INFINITY, INFINITY, true);
    if (std::isinf(h)) return Float::of(v, l == h ? INFINITY : 0.0f, INFINITY, false);
    if (h == 0.0) return Float::of(v, 0.0f, 0.0f, false);
    // The exact inversesqrt over [l, h] (l = 0: no upper end).
    const double rLow = 1.0 / std::sqrt(h);
    const double rHigh = l > 0.0 ? 1.0 / std::sqrt(l) : std::numeric_limits<double>::infinity();
    const double rMin =
        toDouble(floatAtOrAbove(lowestWithin(rLow, std::isinf(rHigh) ? DBL_MAX : rHigh, 2.0)));
    float lo = 0.0f;
    if (std::isfinite(rHigh)) {
        const double rMax = toDouble(floatAtOrBelow(highestWithin(rLow, rHigh, 2.0)));
        lo = floatAtOrAbove(lowestWithin(1.0 / rMax, 1.0 / rMin, 2.5));
    }
    if (!(rMin > 0.0)) return Float::of(v, lo, INFINITY, false);
    const float hi = floatAtOrBelow(highestWithin(1.0 / rMin, 1.0 / rMin, 2.5));  // positive: at the top
    return Float::of(v, lo, hi, false);
}

// Exact operations: on both ends.
// GLM's min and max (y < x ? y : x, x < y ? y : x) for v; for the range,
// min and max of the ends, any value where NaN may take part.
inline Float min(Float x, Float y) {
    const float v = (y.v < x.v) ? y.v : x.v;
    if (x.nan || y.nan) return Float::of(v, lower(x.lo, y.lo), upper(x.hi, y.hi), true);
    return Float::of(v, lower(x.lo, y.lo), lower(x.hi, y.hi), false);
}
inline Float max(Float x, Float y) {
    const float v = (x.v < y.v) ? y.v : x.v;
    if (x.nan || y.nan) return Float::of(v, lower(x.lo, y.lo), upper(x.hi, y.hi), true);
    return Float::of(v, upper(x.lo, y.lo), upper(x.hi, y.hi), false);
}
inline Float abs(Float x) {
    const float v = x.v >= 0.0f ? x.v : -x.v;
    const double l = toDouble(x.lo), h = toDouble(x.hi);
    if (l >= 0.0) return Float::of(v, x.lo, x.hi, x.nan);
    if (h <= 0.0) return Float::of(v, -x.hi, -x.lo, x.nan);
    return Float::of(v, 0.0f, upper(-x.lo, x.hi), x.nan);
}
inline Float floor(Float x) {
    return fromExact(std::floor(x.v), std::floor(toDouble(x.lo)), 0.0, std::floor(toDouble(x.hi)), 0.0,
                     x.nan);
}
inline Float ceil(Float x) {
    return fromExact(std::ceil(x.v), std::ceil(toDouble(x.lo)), 0.0, std::ceil(toDouble(x.hi)), 0.0, x.nan);
}

// ---- Bool -------------------------------------------------------------------

struct Bool {
    bool v = false;        // the oracle's decision
    bool canTrue = false;  // whether some allowed evaluation gives true
    bool canFalse = true;  // ... or false
    Bool() = default;
    Bool(bool b) : v(b), canTrue(b), canFalse(!b) {}  // NOLINT: a literal or a uniform
    static Bool of(bool v, bool canTrue, bool canFalse) {
        Bool r;
        r.v = v;
        r.canTrue = canTrue || v;
        r.canFalse = canFalse || !v;
        return r;
    }
    bool certain() const { return canTrue != canFalse; }
    // An `if`, `?:` or loop condition: where allowed evaluations decide both
    // ways, a choice (the oracle's decision on its own path).
    explicit operator bool() const {
        if (certain()) return canTrue;
        return choose(2, v ? 0 : 1) == 0;
    }
    friend Bool operator!(Bool a) { return of(!a.v, a.canFalse, a.canTrue); }
    friend Bool operator&&(Bool a, Bool b) {
        return of(a.v && b.v, a.canTrue && b.canTrue, a.canFalse || b.canFalse);
    }
    friend Bool operator||(Bool a, Bool b) {
        return of(a.v || b.v, a.canTrue || b.canTrue, a.canFalse && b.canFalse);
    }
    friend Bool operator&&(bool a, Bool b) { return Bool(a) && b; }
    friend Bool operator&&(Bool a, bool b) { return a && Bool(b); }
    friend Bool operator||(bool a, Bool b) { return Bool(a) || b; }
    friend Bool operator||(Bool a, bool b) { return a || Bool(b); }
    friend Bool operator==(Bool a, Bool b) {
        return of(a.v == b.v, (a.canTrue && b.canTrue) || (a.canFalse && b.canFalse),
                  (a.canTrue && b.canFalse) || (a.canFalse && b.canTrue));
    }
    friend Bool operator!=(Bool a, Bool b) { return !(a == b); }
};

// Comparisons: true or false for some pair of allowed values. NaN compares
// false (all but !=).
inline Bool operator<(Float a, Float b) {
    const bool nan = a.nan || b.nan;
    return Bool::of(a.v < b.v, toDouble(a.lo) < toDouble(b.hi), !(toDouble(a.hi) < toDouble(b.lo)) || nan);
}
inline Bool operator>(Float a, Float b) {
    return b < a;
}
inline Bool operator<=(Float a, Float b) {
    const bool nan = a.nan || b.nan;
    return Bool::of(a.v <= b.v, toDouble(a.lo) <= toDouble(b.hi), !(toDouble(a.hi) <= toDouble(b.lo)) || nan);
}
inline Bool operator>=(Float a, Float b) {
    return b <= a;
}
inline Bool operator==(Float a, Float b) {
    const bool nan = a.nan || b.nan;
    const bool meet = toDouble(a.lo) <= toDouble(b.hi) && toDouble(b.lo) <= toDouble(a.hi);
    const bool same = a.isPoint() && b.isPoint() && toDouble(a.lo) == toDouble(b.lo);
    return Bool::of(a.v == b.v, meet, !same || nan);
}
inline Bool operator!=(Float a, Float b) {
    return !(a == b);
}
#define TURF_INTERVAL_MIXED_COMPARE(OP)         \
    inline Bool operator OP(Float a, float b) { \
        return a OP Float(b);                   \
    }                                           \
    inline Bool operator OP(float a, Float b) { \
        return Float(a) OP b;                   \
    }
TURF_INTERVAL_MIXED_COMPARE(<)
TURF_INTERVAL_MIXED_COMPARE(<=)
TURF_INTERVAL_MIXED_COMPARE(>)
TURF_INTERVAL_MIXED_COMPARE(>=)
TURF_INTERVAL_MIXED_COMPARE(==)
TURF_INTERVAL_MIXED_COMPARE(!=)
#undef TURF_INTERVAL_MIXED_COMPARE

// ---- Int: one value per path ----------------------------------------------
// An integer in the shader is an index, a count or a texel coordinate:
// discrete, so a range of them means nothing. Where allowed evaluations may
// give different integers (int(floor(x)) with x near an integer, a pick of
// two ids over an uncertain condition), that is a choice: each path takes
// one, and the verdict runs every path (raster/interval_grass.cpp) and
// takes the hull of what they allow. So an Int is always one value, and
// integer arithmetic is exact.

struct Int {
    int v = 0;
    constexpr Int() = default;
    constexpr Int(int i) : v(i) {}  // NOLINT: a literal or a uniform
    // GLSL's int(x): truncation; each integer x's range truncates to is a
    // path (up to kChoiceAlternatives of them).
    explicit Int(Float f);
    // A subscript or a loop bound.
    constexpr operator std::ptrdiff_t() const { return v; }  // NOLINT: subscripts need it implicit
    Int operator-() const { return Int(-v); }
    Int& operator++() {
        ++v;
        return *this;
    }
};

// A divisor of 0 (on a path a pick discards) counts as 1, as on the wide path.
inline int safeDivisor(int b) {
    return b == 0 ? 1 : b;
}
inline Int operator+(Int a, Int b) {
    return Int(a.v + b.v);
}
inline Int operator-(Int a, Int b) {
    return Int(a.v - b.v);
}
inline Int operator*(Int a, Int b) {
    return Int(a.v * b.v);
}
inline Int operator/(Int a, Int b) {
    return Int(a.v / safeDivisor(b.v));
}
inline Int operator%(Int a, Int b) {
    return Int(a.v % safeDivisor(b.v));
}
inline Int operator>>(Int a, Int b) {
    return Int(a.v >> b.v);
}
inline Int operator<<(Int a, Int b) {
    return Int(a.v << b.v);
}
inline Int operator&(Int a, Int b) {
    return Int(a.v & b.v);
}
inline Int operator^(Int a, Int b) {
    return Int(a.v ^ b.v);
}
#define TURF_INTERVAL_INT_MIXED(OP)        \
    inline Int operator OP(Int a, int b) { \
        return a OP Int(b);                \
    }                                      \
    inline Int operator OP(int a, Int b) { \
        return Int(a) OP b;                \
    }
TURF_INTERVAL_INT_MIXED(+)
TURF_INTERVAL_INT_MIXED(-)
TURF_INTERVAL_INT_MIXED(*)
TURF_INTERVAL_INT_MIXED(/)
TURF_INTERVAL_INT_MIXED(%)
TURF_INTERVAL_INT_MIXED(>>)
TURF_INTERVAL_INT_MIXED(<<)
TURF_INTERVAL_INT_MIXED(&)
TURF_INTERVAL_INT_MIXED(^)
#undef TURF_INTERVAL_INT_MIXED
inline Int& operator+=(Int& a, Int b) {
    return a = a + b;
}
inline Int& operator-=(Int& a, Int b) {
    return a = a - b;
}
#define TURF_INTERVAL_INT_COMPARE(OP)       \
    inline Bool operator OP(Int a, Int b) { \
        return Bool(a.v OP b.v);            \
    }                                       \
    inline Bool operator OP(Int a, int b) { \
        return Bool(a.v OP b);              \
    }                                       \
    inline Bool operator OP(int a, Int b) { \
        return Bool(a OP b.v);              \
    }
TURF_INTERVAL_INT_COMPARE(<)
TURF_INTERVAL_INT_COMPARE(<=)
TURF_INTERVAL_INT_COMPARE(>)
TURF_INTERVAL_INT_COMPARE(>=)
TURF_INTERVAL_INT_COMPARE(==)
TURF_INTERVAL_INT_COMPARE(!=)
#undef TURF_INTERVAL_INT_COMPARE

inline Int min(Int x, Int y) {
    return Int((y.v < x.v) ? y.v : x.v);
}
inline Int max(Int x, Int y) {
    return Int((x.v < y.v) ? y.v : x.v);
}

// float(i): correctly rounded, exact below 2^24.
inline Float::Float(Int i) {
    v = float(i.v);
    lo = roundDown(double(i.v));
    hi = roundUp(double(i.v));
    nan = false;
}
inline Int::Int(Float f) : v(int(f.v)) {
    const double l = std::trunc(toDouble(f.lo)), h = std::trunc(toDouble(f.hi));
    if (f.nan || !(l >= -2147483648.0) || !(h <= 2147483647.0)) {
        markUncertain();  // outside int: undefined in GLSL
        return;
    }
    if (l == h) {
        v = int(l);
        return;
    }
    const double n = h - l + 1.0;
    if (n > kChoiceAlternatives) {
        markUncertain();
        return;
    }
    v = int(l) + choose(int(n), int(double(v) - l));
}
inline Float::Float(Bool b) {
    v = b.v ? 1.0f : 0.0f;
    lo = b.canFalse ? 0.0f : 1.0f;
    hi = b.canTrue ? 1.0f : 0.0f;
    nan = false;
}

// ---- The lane vocabulary (shaders/lanes.glsl) over ranges -------------------

// pick(c, a, b): the oracle's choice for v; the chosen side's range where c
// is certain, the hull of both where it is not.
inline Float select(Bool c, Float a, Float b) {
    const float v = c.v ? a.v : b.v;
    if (c.certain()) {
        const Float& s = c.canTrue ? a : b;
        return Float::of(v, s.lo, s.hi, s.nan);
    }
    return Float::of(v, lower(a.lo, b.lo), upper(a.hi, b.hi), a.nan || b.nan);
}
inline Int select(Bool c, Int a, Int b) {
    if (c.certain()) return c.canTrue ? a : b;
    if (a.v == b.v) return a;
    return choose(2, c.v ? 0 : 1) == 0 ? a : b;
}
inline Bool select(Bool c, Bool a, Bool b) {
    const bool v = c.v ? a.v : b.v;
    if (c.certain())
        return c.canTrue ? Bool::of(v, a.canTrue, a.canFalse) : Bool::of(v, b.canTrue, b.canFalse);
    return Bool::of(v, a.canTrue || b.canTrue, a.canFalse || b.canFalse);
}

// anyLane(c): whether work some allowed evaluation needs must run (see the
// top of this file for the budget).
inline bool anyLaneOf(Bool c) {
    if (c.certain()) return c.canTrue;
    if (++uncertainDecisions() > kUncertainLoopBudget) {
        markUncertain();
        return c.v;
    }
    return true;
}

}  // namespace turf::interval
