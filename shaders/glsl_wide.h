// The wide prelude of the shared shader subset (docs/design.md §3): the GLSL
// names over lanes (shaders/lanes.h), so that the files in shaders/ compile
// unchanged as C++ that shades kLanes fragments at once. Scalars stay
// scalars where the shader's own types are scalar by nature: the uniform
// structs (GrassParams, shaders/interface.h) and mat4. Texture fetches read
// each lane's texel with the scalar prelude's own fetch (shaders/glsl_cpu.h),
// so out-of-range reads are zero on both paths alike.
//
// The three scalar keywords the shader declares values with, `float`, `int`
// and `bool`, name lane types only between TURF_SHADER_BEGIN and
// TURF_SHADER_END (raster/wide_shaders.h), around the shader files alone.
#pragma once

#include <cstring>
#include <type_traits>

#include <glm/glm.hpp>

#include "shaders/glsl_cpu.h"
#include "shaders/glsl_vectors.h"
#include "shaders/lanes.h"

namespace turf::glsl_vectors {
template <>
struct IsVarying<lanes::Float> : std::true_type {};
template <>
struct IsVarying<lanes::Int> : std::true_type {};
}  // namespace turf::glsl_vectors

namespace turf::wide {
inline namespace TURF_LANES_NAMESPACE {

using glm::mat4;
using glsl::isampler2D;
using glsl::sampler2D;
using glsl::sampler3D;
using lanes::Bool;
using lanes::Float;
using lanes::Int;
using lanes::kLanes;

// The vector types and their component-wise builtins: shaders/glsl_vectors.h
// over lanes.
using vec2 = glsl_vectors::Vec2<Float>;
using vec3 = glsl_vectors::Vec3<Float>;
using vec4 = glsl_vectors::Vec4<Float>;
using ivec2 = glsl_vectors::IVec2<Int>;
using ivec3 = glsl_vectors::IVec3<Int>;
using ivec4 = glsl_vectors::IVec4<Int>;
TURF_VECTOR_OPERATORS(vec2, Float)
TURF_VECTOR_OPERATORS(vec3, Float)
TURF_VECTOR_OPERATORS(vec4, Float)

// The builtins the subset allows, lane by lane.
// Uniform operands keep the scalar builtins (shaders/glsl_cpu.h).
using glm::max;
using glm::min;
using glsl::clamp;
// The lane vocabulary: pick is a select per lane, anyLane true where any
// lane is.
TURF_PRELUDE_BUILTINS(lanes)
// A loop counter the same for the whole group (shaders/lanes.glsl): a
// scalar, whose loop condition and subscripts need no agreement check.
using uniformInt = int;

// texelFetch: each lane's texel, the scalar prelude's values
// (glsl::fetchRgba). The common case — every lane inside the texture, RGBA
// or RG texels, indices that fit an int — computes the indices lane-wise
// and loads each lane's texel whole; anything else goes lane by lane
// through the scalar fetch itself.
[[gnu::always_inline]] inline bool fetchFast(const glsl::FloatTexture& t, const ivec3& p,
                                             lanes::IntBits& index) {
    using lanes::IntBits;
    const IntBits x = p.x.v, y = p.y.v, z = p.z.v;
    const IntBits inside = (x >= 0) & (y >= 0) & (z >= 0) & (x < t.width) & (y < t.height) & (z < t.depth);
    if (lanes::lanesDiffer(inside) || inside[0] == 0 || (t.channels != 4 && t.channels != 2)) return false;
    if (std::size_t(t.width) * std::size_t(t.height) * std::size_t(t.depth) > std::size_t(0x7fffffff))
        return false;
    index = t.layersInnermost ? (y * t.width + x) * t.depth + z : (z * t.height + y) * t.width + x;
    return true;
}

// Four lanes' texels loaded whole and transposed into lanes.
#if defined(__SSE2__)
[[gnu::always_inline]] inline void transposeInto(__m128 a, __m128 b, __m128 c, __m128 d, void* x, void* y,
                                                 void* z, void* w) {
    _MM_TRANSPOSE4_PS(a, b, c, d);
    std::memcpy(x, &a, 16);
    std::memcpy(y, &b, 16);
    std::memcpy(z, &c, 16);
    std::memcpy(w, &d, 16);
}
#endif

// A texel every lane reads: its four channels in every lane.
template <class V, class Texel>
[[gnu::always_inline]] inline V broadcast(const Texel& v) {
    V r;
    r.x = v.x;
    r.y = v.y;
    r.z = v.z;
    r.w = v.w;
    return r;
}

// One channel of every lane's texel: base[offset[l]], gathered where the
// lanes fill one AVX-512 or AVX2 register; false where they do not.
template <class Bits, class Element>
[[gnu::always_inline]] inline bool gatherChannel(const Element* base, const lanes::IntBits& offset,
                                                 Bits& out) {
    static_assert(sizeof(Bits) == sizeof(offset) && sizeof(Element) == 4);
#if defined(TURF_LANES_HAVE_AVX512)
    if constexpr (sizeof(Bits) == 64) {
        __m512i o;
        std::memcpy(&o, &offset, 64);
        const __m512i v = _mm512_i32gather_epi32(o, base, 4);
        std::memcpy(&out, &v, 64);
        return true;
    }
#endif
#if defined(TURF_LANES_HAVE_AVX2)
    if constexpr (sizeof(Bits) == 32) {
        __m256i o;
        std::memcpy(&o, &offset, 32);
        const __m256i v = _mm256_i32gather_epi32(reinterpret_cast<const int*>(base), o, 4);
        std::memcpy(&out, &v, 32);
        return true;
    }
#endif
    (void)base;
    (void)out;
    return false;
}

#if defined(TURF_LANES_HAVE_AVX512)
// Sixteen lanes' 4-channel texels (q + 4 index[l], floats or ints, moved as
// bits): sixteen 128-bit loads and a transposition, cheaper than four
// gathers. The loads are placed so that no lane needs moving across
// 128-bit lanes: register a holds texels 0, 4, 8, 12, b 1, 5, 9, 13, ...,
// so each 128-bit lane i transposes texels 4i .. 4i+3 in place.
template <class Bits>
[[gnu::always_inline]] inline void loadTransposed16(const void* texels, const lanes::IntBits& index, Bits& x,
                                                    Bits& y, Bits& z, Bits& w) {
    static_assert(sizeof(Bits) == 64);
    const float* q = static_cast<const float*>(texels);
    auto at = [&](int l) { return _mm_loadu_ps(q + std::size_t(index[l]) * 4); };
    auto four = [&](int first) {
        __m512 v = _mm512_castps128_ps512(at(first));
        v = _mm512_insertf32x4(v, at(first + 4), 1);
        v = _mm512_insertf32x4(v, at(first + 8), 2);
        return _mm512_insertf32x4(v, at(first + 12), 3);
    };
    const __m512 a = four(0), b = four(1), c = four(2), d = four(3);
    const __m512 ab0 = _mm512_unpacklo_ps(a, b), ab1 = _mm512_unpackhi_ps(a, b);  // a.x b.x a.y b.y | z, w
    const __m512 cd0 = _mm512_unpacklo_ps(c, d), cd1 = _mm512_unpackhi_ps(c, d);
    const __m512 xs = _mm512_shuffle_ps(ab0, cd0, _MM_SHUFFLE(1, 0, 1, 0));  // a.x b.x c.x d.x
    const __m512 ys = _mm512_shuffle_ps(ab0, cd0, _MM_SHUFFLE(3, 2, 3, 2));
    const __m512 zs = _mm512_shuffle_ps(ab1, cd1, _MM_SHUFFLE(1, 0, 1, 0));
    const __m512 ws = _mm512_shuffle_ps(ab1, cd1, _MM_SHUFFLE(3, 2, 3, 2));
    std::memcpy(&x, &xs, 64);
    std::memcpy(&y, &ys, 64);
    std::memcpy(&z, &zs, 64);
    std::memcpy(&w, &ws, 64);
}
#endif

#if defined(TURF_LANES_HAVE_AVX2)
// Eight lanes' 4-channel texels: eight 128-bit loads and a transposition,
// placed as in loadTransposed16 (register a holds texels 0 and 4, b 1 and 5,
// ...), so each 128-bit lane transposes in place.
template <class Bits>
[[gnu::always_inline]] inline void loadTransposed8(const void* texels, const lanes::IntBits& index, Bits& x,
                                                   Bits& y, Bits& z, Bits& w) {
    static_assert(sizeof(Bits) == 32);
    const float* q = static_cast<const float*>(texels);
    auto at = [&](int l) { return _mm_loadu_ps(q + std::size_t(index[l]) * 4); };
    auto two = [&](int first) {
        return _mm256_insertf128_ps(_mm256_castps128_ps256(at(first)), at(first + 4), 1);
    };
    const __m256 a = two(0), b = two(1), c = two(2), d = two(3);
    const __m256 ab0 = _mm256_unpacklo_ps(a, b), ab1 = _mm256_unpackhi_ps(a, b);
    const __m256 cd0 = _mm256_unpacklo_ps(c, d), cd1 = _mm256_unpackhi_ps(c, d);
    const __m256 xs = _mm256_shuffle_ps(ab0, cd0, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 ys = _mm256_shuffle_ps(ab0, cd0, _MM_SHUFFLE(3, 2, 3, 2));
    const __m256 zs = _mm256_shuffle_ps(ab1, cd1, _MM_SHUFFLE(1, 0, 1, 0));
    const __m256 ws = _mm256_shuffle_ps(ab1, cd1, _MM_SHUFFLE(3, 2, 3, 2));
    std::memcpy(&x, &xs, 32);
    std::memcpy(&y, &ys, 32);
    std::memcpy(&z, &zs, 32);
    std::memcpy(&w, &ws, 32);
}
#endif

inline vec4 texelFetch(const glsl::FloatTexture& t, const ivec3& p, int) {
    lanes::IntBits index;
    if (fetchFast(t, p, index)) {
        vec4 r;
#if defined(__SSE2__)
        if constexpr (kLanes == 4) {
            const float* q = t.texels;
            if (t.channels == 4) {
                transposeInto(_mm_loadu_ps(q + std::size_t(index[0]) * 4),
                              _mm_loadu_ps(q + std::size_t(index[1]) * 4),
                              _mm_loadu_ps(q + std::size_t(index[2]) * 4),
                              _mm_loadu_ps(q + std::size_t(index[3]) * 4), &r.x.v, &r.y.v, &r.z.v, &r.w.v);
                return r;
            }
            // RG: (r, g, 0, 1), as GL reads it.
            __m128 lo = _mm_setzero_ps(), hi = _mm_setzero_ps();
            lo = _mm_loadl_pi(lo, reinterpret_cast<const __m64*>(q + std::size_t(index[0]) * 2));
            lo = _mm_loadh_pi(lo, reinterpret_cast<const __m64*>(q + std::size_t(index[1]) * 2));
            hi = _mm_loadl_pi(hi, reinterpret_cast<const __m64*>(q + std::size_t(index[2]) * 2));
            hi = _mm_loadh_pi(hi, reinterpret_cast<const __m64*>(q + std::size_t(index[3]) * 2));
            const __m128 xs = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(2, 0, 2, 0));
            const __m128 ys = _mm_shuffle_ps(lo, hi, _MM_SHUFFLE(3, 1, 3, 1));
            std::memcpy(&r.x.v, &xs, 16);
            std::memcpy(&r.y.v, &ys, 16);
            r.z = Float(0.0f);
            r.w = Float(1.0f);
            return r;
        }
#endif
        // Every lane the same texel (a coefficient row that the group's
        // directions share): one load, broadcast.
        if (!lanes::lanesDiffer(index))
            return broadcast<vec4>(glsl::fetchRgba(t, p.x.lane(0), p.y.lane(0), p.z.lane(0)));
#if defined(TURF_LANES_HAVE_AVX512)
        if constexpr (kLanes == 16) {
            if (t.channels == 4) {
                loadTransposed16(t.texels, index, r.x.v, r.y.v, r.z.v, r.w.v);
                return r;
            }
        }
#endif
#if defined(TURF_LANES_HAVE_AVX2)
        if constexpr (kLanes == 8) {
            if (t.channels == 4) {
                loadTransposed8(t.texels, index, r.x.v, r.y.v, r.z.v, r.w.v);
                return r;
            }
        }
#endif
#if defined(TURF_LANES_HAVE_AVX512) || defined(TURF_LANES_HAVE_AVX2)
        // A gather per channel (the RG depth maps), by 32-bit float offsets
        // where they fit.
        if (std::size_t(t.width) * std::size_t(t.height) * std::size_t(t.depth) * std::size_t(t.channels) <=
            std::size_t(0x7fffffff)) {
            const lanes::IntBits offset = index * t.channels;
            if (gatherChannel(t.texels, offset, r.x.v) && gatherChannel(t.texels + 1, offset, r.y.v)) {
                if (t.channels == 4) {
                    gatherChannel(t.texels + 2, offset, r.z.v);
                    gatherChannel(t.texels + 3, offset, r.w.v);
                } else {  // RG: (r, g, 0, 1), as GL reads it
                    r.z = Float(0.0f);
                    r.w = Float(1.0f);
                }
                return r;
            }
        }
#endif
        alignas(64) float c[4][kLanes];
        for (int l = 0; l < kLanes; ++l) {
            const float* q = t.texels + std::size_t(index[l]) * std::size_t(t.channels);
            c[0][l] = q[0];
            c[1][l] = q[1];
            c[2][l] = t.channels == 4 ? q[2] : 0.0f;  // RG: (r, g, 0, 1), as GL reads it
            c[3][l] = t.channels == 4 ? q[3] : 1.0f;
        }
        std::memcpy(&r.x.v, c[0], sizeof r.x.v);
        std::memcpy(&r.y.v, c[1], sizeof r.y.v);
        std::memcpy(&r.z.v, c[2], sizeof r.z.v);
        std::memcpy(&r.w.v, c[3], sizeof r.w.v);
        return r;
    }
    vec4 r;
    for (int l = 0; l < kLanes; ++l) {
        const glm::vec4 v = glsl::fetchRgba(t, p.x.lane(l), p.y.lane(l), p.z.lane(l));
        r.x.setLane(l, v.x);
        r.y.setLane(l, v.y);
        r.z.setLane(l, v.z);
        r.w.setLane(l, v.w);
    }
    return r;
}
inline vec4 texelFetch(const glsl::FloatTexture& t, const ivec2& p, int) {
    return texelFetch(t, ivec3(p.x, p.y, 0), 0);
}
// An integer fetch's common case: every lane inside the texture, RGBA
// texels in the GL layout, offsets that fit an int.
[[gnu::always_inline]] inline bool intFetchFast(const glsl::IntTexture& t, const lanes::IntBits& x,
                                                const lanes::IntBits& y) {
    const lanes::IntBits inside = (x >= 0) & (y >= 0) & (x < t.width) & (y < t.height);
    return t.channels == 4 && !t.layersInnermost && !lanes::lanesDiffer(inside) && inside[0] != 0 &&
           std::size_t(t.width) * std::size_t(t.height) * 4 <= std::size_t(0x7fffffff);
}

inline ivec4 texelFetch(const glsl::IntTexture& t, const ivec2& p, int) {
    ivec4 r;
#if defined(__SSE2__)
    if constexpr (kLanes == 4) {
        using lanes::IntBits;
        const IntBits x = p.x.v, y = p.y.v;
        if (intFetchFast(t, x, y)) {
            const IntBits index = y * t.width + x;
            const std::int32_t* q = t.texels;
            auto load = [&](int l) {
                return _mm_castsi128_ps(
                    _mm_loadu_si128(reinterpret_cast<const __m128i*>(q + std::size_t(index[l]) * 4)));
            };
            transposeInto(load(0), load(1), load(2), load(3), &r.x.v, &r.y.v, &r.z.v, &r.w.v);
            return r;
        }
    }
#endif
#if defined(TURF_LANES_HAVE_AVX512)
    if constexpr (kLanes == 16) {
        using lanes::IntBits;
        const IntBits x = p.x.v, y = p.y.v;
        if (intFetchFast(t, x, y)) {
            if (!lanes::lanesDiffer(x) && !lanes::lanesDiffer(y))  // one texel: a load, broadcast
                return broadcast<ivec4>(glsl::texelFetch(t, glm::ivec2(x[0], y[0]), 0));
            loadTransposed16(t.texels, y * t.width + x, r.x.v, r.y.v, r.z.v, r.w.v);
            return r;
        }
    }
#endif
#if defined(TURF_LANES_HAVE_AVX2)
    if constexpr (kLanes == 8) {
        using lanes::IntBits;
        const IntBits x = p.x.v, y = p.y.v;
        if (intFetchFast(t, x, y)) {
            if (!lanes::lanesDiffer(x) && !lanes::lanesDiffer(y))  // one texel: a load, broadcast
                return broadcast<ivec4>(glsl::texelFetch(t, glm::ivec2(x[0], y[0]), 0));
            loadTransposed8(t.texels, y * t.width + x, r.x.v, r.y.v, r.z.v, r.w.v);
            return r;
        }
    }
#endif
    for (int l = 0; l < kLanes; ++l) {
        const glm::ivec4 v = glsl::texelFetch(t, glm::ivec2(p.x.lane(l), p.y.lane(l)), 0);
        r.x.setLane(l, v.x);
        r.y.setLane(l, v.y);
        r.z.setLane(l, v.z);
        r.w.setLane(l, v.w);
    }
    return r;
}

}  // namespace TURF_LANES_NAMESPACE
}  // namespace turf::wide
