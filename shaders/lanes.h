// Lanes: the value types of the wide oracle (docs/design.md §3, the wide
// fragment stage). A Float, Int or Bool holds one value per fragment of a
// group of kLanes fragments; every operation is the scalar operation on each
// lane (IEEE add, subtract, multiply, divide, sqrt, each correctly rounded;
// comparisons and selects exactly as GLM's scalar code writes them), so a
// lane computes the bits the scalar oracle computes. Built on the
// compiler's generic vectors (GCC and Clang `vector_size`), which lower to
// whatever SIMD the target has and never reassociate or contract.
//
// Control flow stays scalar: `if`, `for`, `?:` and array subscripts take
// one decision for the whole group. Where every lane agrees (a uniform, a
// loop counter, a branch all fragments take) that is each lane's own
// decision. Where lanes disagree the group has diverged: the decision is
// lane 0's, `divergence()` records it, and the caller shades that group
// again lane by lane with the scalar path. The shader avoids divergence
// where it costs (pick() and anyLane(), shaders/glsl_wide.h).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
// The instruction set the lane code may use: the object's own target
// (the 16-lane build is compiled for AVX-512, raster/CMakeLists.txt).
#if defined(__AVX512F__)
#define TURF_LANES_HAVE_AVX512 1
#endif
// (the 8-lane build for AVX2, x86-64-v3; the 16-lane one has it too)
#if defined(__AVX2__)
#define TURF_LANES_HAVE_AVX2 1
#endif

// The width is the build's: raster/ compiles the wide stage once per width
// (TURF_LANES 4 for any x86-64, 8 for AVX2, 16 for AVX-512;
// raster/wide_grass.cpp),
// each in its own inline namespace, so that no two widths ever share a
// symbol.
#ifndef TURF_LANES
#define TURF_LANES 4
#endif
#define TURF_LANES_NAMESPACE_OF(n) width##n
#define TURF_LANES_NAMESPACE_EXPAND(n) TURF_LANES_NAMESPACE_OF(n)
#define TURF_LANES_NAMESPACE TURF_LANES_NAMESPACE_EXPAND(TURF_LANES)

namespace turf::lanes {
inline namespace TURF_LANES_NAMESPACE {

inline constexpr int kLanes = TURF_LANES;

using FloatBits = float __attribute__((vector_size(4 * kLanes)));
using IntBits = std::int32_t __attribute__((vector_size(4 * kLanes)));

// Set when a group's lanes took different decisions (see above); the
// shading loop clears it before a group and reads it after.
inline bool& divergence() {
    thread_local bool diverged = false;
    return diverged;
}

struct Bool;
struct Int;

#ifdef TURF_LANES_TRACE
// A debugging build (-g -DTURF_LANES_TRACE) names the places groups diverge:
// each divergent decision's return address, for addr2line -i.
void traceDivergence(void* where);
#endif

static_assert(kLanes % 2 == 0, "lanes are reduced two at a time");

// Whether any lane has a bit set: the lanes OR-ed as 64-bit words.
[[gnu::always_inline]] inline bool anyBits(IntBits v) {
    std::uint64_t w[kLanes / 2];
    std::memcpy(w, &v, sizeof v);
    std::uint64_t any = 0;
    for (int i = 0; i < kLanes / 2; ++i) any |= w[i];
    return any != 0;
}

// Whether the lanes differ from lane 0.
[[gnu::always_inline]] inline bool lanesDiffer(IntBits v) {
    return anyBits(v ^ (IntBits{} + v[0]));
}

// A decision the lanes disagree on (see the top of this file).
#ifdef TURF_LANES_TRACE
[[gnu::noinline]] inline void recordDivergence() {
    divergence() = true;
    traceDivergence(__builtin_return_address(0));
}
#else
inline void recordDivergence() {
    divergence() = true;
}
#endif

// One decision for the group: lane 0's, with divergence recorded.
inline bool groupDecision(IntBits m) {
    if (lanesDiffer(m)) recordDivergence();
    return m[0] != 0;
}

struct Bool {
    IntBits m;  // all ones (true) or zero per lane
    Bool() : m{} {}
    Bool(bool b) : m(IntBits{} + (b ? -1 : 0)) {}  // NOLINT: a uniform in lane form
    explicit Bool(IntBits bits) : m(bits) {}
    explicit operator bool() const { return groupDecision(m); }
    bool lane(int l) const { return m[l] != 0; }
    void setLane(int l, bool b) { m[l] = b ? -1 : 0; }
    friend Bool operator!(Bool a) { return Bool(~a.m); }
    friend Bool operator&&(Bool a, Bool b) { return Bool(a.m & b.m); }
    friend Bool operator||(Bool a, Bool b) { return Bool(a.m | b.m); }
    friend Bool operator&&(bool a, Bool b) { return Bool(a) && b; }
    friend Bool operator&&(Bool a, bool b) { return a && Bool(b); }
    friend Bool operator||(bool a, Bool b) { return Bool(a) || b; }
    friend Bool operator||(Bool a, bool b) { return a || Bool(b); }
    friend Bool operator==(Bool a, Bool b) { return Bool(IntBits(a.m == b.m)); }
    friend Bool operator!=(Bool a, Bool b) { return Bool(IntBits(a.m != b.m)); }
};

// True where any lane is: a branch that skips work no lane needs.
inline bool anyLaneOf(Bool b) {
    return anyBits(b.m);
}

struct Float {
    FloatBits v;
    template <std::size_t... I>
    static constexpr FloatBits splat(float f, std::index_sequence<I...>) {
        return FloatBits{((void)I, f)...};
    }
    constexpr Float() : v{} {}
    // A uniform or a literal in lane form: its bits in every lane (a splat,
    // not `FloatBits{} + f`, which would turn -0 into +0 and, under DAZ, a
    // denormal into 0).
    constexpr Float(float f) : v(splat(f, std::make_index_sequence<kLanes>{})) {}  // NOLINT
    explicit Float(FloatBits bits) : v(bits) {}
    explicit Float(Int i);
    explicit Float(Bool b);
    float lane(int l) const { return v[l]; }
    void setLane(int l, float f) { v[l] = f; }
    Float operator-() const { return Float(-v); }
};

struct Int {
    IntBits v;
    constexpr Int() : v{} {}
    constexpr Int(int i) : v(IntBits{} + i) {}  // NOLINT: a uniform or a literal in lane form
    explicit Int(IntBits bits) : v(bits) {}
    // GLSL's int(x): truncation toward zero, lane by lane as the scalar cast.
    explicit Int(Float f) : v(__builtin_convertvector(f.v, IntBits)) {}
    // An array subscript or a loop bound: one value for the group.
    // Constant where the shader's constants are (array sizes).
    constexpr operator std::ptrdiff_t() const {  // NOLINT: subscripts need it implicit
        if (!std::is_constant_evaluated() && lanesDiffer(v)) recordDivergence();
        return v[0];
    }
    int lane(int l) const { return v[l]; }
    void setLane(int l, int i) { v[l] = i; }
    Int operator-() const { return Int(-v); }
    Int& operator++() {
        v += 1;
        return *this;
    }
};

inline Float::Float(Int i) : v(__builtin_convertvector(i.v, FloatBits)) {}
inline Float::Float(Bool b) : v(__builtin_convertvector(b.m & 1, FloatBits)) {}

// Lane-wise select: where c, a; elsewhere b. No arithmetic, so every bit
// (signed zeros, NaN payloads) is carried as it is.
inline Float select(Bool c, Float a, Float b) {
    IntBits ai, bi;
    std::memcpy(&ai, &a.v, sizeof ai);
    std::memcpy(&bi, &b.v, sizeof bi);
    const IntBits r = (c.m & ai) | (~c.m & bi);
    Float out;
    std::memcpy(&out.v, &r, sizeof r);
    return out;
}
inline Int select(Bool c, Int a, Int b) {
    return Int((c.m & a.v) | (~c.m & b.v));
}
inline Bool select(Bool c, Bool a, Bool b) {
    return Bool((c.m & a.m) | (~c.m & b.m));
}

// Arithmetic, comparisons: one overload per mix of lane and scalar operand,
// so that no conversion is ambiguous.
#define TURF_LANE_ARITH(T, S, OP)         \
    inline T operator OP(T a, T b) {      \
        return T(a.v OP b.v);             \
    }                                     \
    inline T operator OP(T a, S b) {      \
        return T(a.v OP b);               \
    }                                     \
    inline T operator OP(S a, T b) {      \
        return T(a OP b.v);               \
    }                                     \
    inline T& operator OP##=(T& a, T b) { \
        return a = a OP b;                \
    }
#define TURF_LANE_COMPARE(T, S, OP)       \
    inline Bool operator OP(T a, T b) {   \
        return Bool(IntBits(a.v OP b.v)); \
    }                                     \
    inline Bool operator OP(T a, S b) {   \
        return Bool(IntBits(a.v OP b));   \
    }                                     \
    inline Bool operator OP(S a, T b) {   \
        return Bool(IntBits(a OP b.v));   \
    }
#define TURF_LANE_OPS(T, S)     \
    TURF_LANE_ARITH(T, S, +)    \
    TURF_LANE_ARITH(T, S, -)    \
    TURF_LANE_ARITH(T, S, *)    \
    TURF_LANE_COMPARE(T, S, <)  \
    TURF_LANE_COMPARE(T, S, <=) \
    TURF_LANE_COMPARE(T, S, >)  \
    TURF_LANE_COMPARE(T, S, >=) \
    TURF_LANE_COMPARE(T, S, ==) \
    TURF_LANE_COMPARE(T, S, !=)
TURF_LANE_OPS(Float, float)
TURF_LANE_ARITH(Float, float, /)
TURF_LANE_OPS(Int, int)
TURF_LANE_ARITH(Int, int, >>)
TURF_LANE_ARITH(Int, int, <<)
TURF_LANE_ARITH(Int, int, &)
TURF_LANE_ARITH(Int, int, ^)
#undef TURF_LANE_OPS
#undef TURF_LANE_COMPARE
#undef TURF_LANE_ARITH

// Integer division and remainder. A lane a pick discards may divide by
// zero (the scalar path never runs that code): its divisor counts as 1
// there, so no group traps; every lane the scalar path would divide in
// gets its scalar result.
inline IntBits safeDivisor(IntBits b) {
    return b - IntBits(b == 0);
}
// SIMD has no integer division: the lanes divide one at a time. The
// shader's divisors are mostly one power of two for the group
// (TOPOLOGY_WIDTH, the BTF's size), and there, with no lane negative, a
// shift and a mask give exactly the quotient and the remainder.
inline int uniformPowerOfTwoShift(IntBits a, IntBits b) {
    const int d = b[0];
    if (d <= 0 || (d & (d - 1)) != 0 || lanesDiffer(b) || anyBits(IntBits(a < 0))) return -1;
    return __builtin_ctz(unsigned(d));
}
inline Int operator/(Int a, Int b) {
    const int shift = uniformPowerOfTwoShift(a.v, b.v);
    if (shift >= 0) return Int(a.v >> shift);
    return Int(a.v / safeDivisor(b.v));
}
inline Int operator%(Int a, Int b) {
    const int shift = uniformPowerOfTwoShift(a.v, b.v);
    if (shift >= 0) return Int(a.v & ((1 << shift) - 1));
    return Int(a.v % safeDivisor(b.v));
}
inline Int operator/(Int a, int b) {
    return a / Int(b);
}
inline Int operator%(Int a, int b) {
    return a % Int(b);
}
inline Int operator/(int a, Int b) {
    return Int(a) / b;
}
inline Int operator%(int a, Int b) {
    return Int(a) % b;
}

// GLM's scalar min, max and abs, lane by lane, in their own words:
// min = (y < x) ? y : x, max = (x < y) ? y : x, abs = x >= 0 ? x : -x.
inline Float min(Float x, Float y) {
    return select(y < x, y, x);
}
inline Float max(Float x, Float y) {
    return select(x < y, y, x);
}
inline Int min(Int x, Int y) {
    return select(y < x, y, x);
}
inline Int max(Int x, Int y) {
    return select(x < y, y, x);
}
inline Float abs(Float x) {
    return select(x >= 0.0f, x, -x);
}

// One packed instruction over every lane: the lanes' bits moved into the
// register type Reg (as wide as the lanes), op, and back.
template <class Reg, class Op>
[[gnu::always_inline]] inline Float packedLanes(Float x, Op op) {
    static_assert(sizeof(Reg) == sizeof(x.v));
    Reg q;
    std::memcpy(&q, &x.v, sizeof q);
    q = op(q);
    Float r;
    std::memcpy(&r.v, &q, sizeof q);
    return r;
}

// sqrt is correctly rounded in IEEE arithmetic, the packed instruction as
// the scalar one.
inline Float sqrt(Float x) {
#if defined(TURF_LANES_HAVE_AVX512)
    if constexpr (kLanes == 16) return packedLanes<__m512>(x, [](__m512 q) { return _mm512_sqrt_ps(q); });
#endif
#if defined(TURF_LANES_HAVE_AVX2)
    if constexpr (kLanes == 8) return packedLanes<__m256>(x, [](__m256 q) { return _mm256_sqrt_ps(q); });
#endif
    Float r;
#if defined(__SSE__)
    if constexpr (kLanes % 4 == 0) {
        for (int l = 0; l < kLanes; l += 4) {
            __m128 q;
            std::memcpy(&q, reinterpret_cast<const float*>(&x.v) + l, sizeof q);
            q = _mm_sqrt_ps(q);
            std::memcpy(reinterpret_cast<float*>(&r.v) + l, &q, sizeof q);
        }
        return r;
    }
#endif
    for (int l = 0; l < kLanes; ++l) r.v[l] = std::sqrt(x.v[l]);
    return r;
}
// floor and ceil round exactly (no result is ever inexact), NaN stays NaN:
// the packed rounding (mode: _MM_FROUND_TO_NEG_INF or _POS_INF) is the
// scalar function's.
template <int Mode>
inline Float roundedLanes(Float x, float (*scalar)(float)) {
#if defined(TURF_LANES_HAVE_AVX512)
    if constexpr (kLanes == 16)
        return packedLanes<__m512>(
            x, [](__m512 q) { return _mm512_roundscale_ps(q, Mode | _MM_FROUND_NO_EXC); });
#endif
#if defined(TURF_LANES_HAVE_AVX2)
    if constexpr (kLanes == 8)
        return packedLanes<__m256>(x, [](__m256 q) { return _mm256_round_ps(q, Mode | _MM_FROUND_NO_EXC); });
#endif
    Float r;
    for (int l = 0; l < kLanes; ++l) r.v[l] = scalar(x.v[l]);
    return r;
}
#if defined(__SSE2__)
inline Float floor(Float x) {
    return roundedLanes<_MM_FROUND_TO_NEG_INF>(x, [](float f) { return std::floor(f); });
}
inline Float ceil(Float x) {
    return roundedLanes<_MM_FROUND_TO_POS_INF>(x, [](float f) { return std::ceil(f); });
}
#else
inline Float floor(Float x) {
    return roundedLanes<0>(x, [](float f) { return std::floor(f); });
}
inline Float ceil(Float x) {
    return roundedLanes<0>(x, [](float f) { return std::ceil(f); });
}
#endif

}  // namespace TURF_LANES_NAMESPACE
}  // namespace turf::lanes
