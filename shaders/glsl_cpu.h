// The C++ side of the shared shader subset (docs/design.md §3): maps GLSL names
// onto GLM and onto CPU texture objects, so that the files in shaders/ compile
// unchanged as C++. Only integer fetches exist (texelFetch); filtering is done
// in the shader itself, so both back ends do the same arithmetic.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

namespace turf::glsl {

using glm::ivec2;
using glm::ivec3;
using glm::ivec4;
using glm::mat4;
using glm::vec2;
using glm::vec3;
using glm::vec4;

// The builtins the subset allows. sqrt and division are correctly rounded in
// IEEE float on both sides; nothing transcendental is used.
using glm::abs;
using glm::ceil;
using glm::floor;
using glm::max;
using glm::min;
using std::sqrt;
inline float clamp(float x, float lo, float hi) {
    return min(max(x, lo), hi);
}
inline int clamp(int x, int lo, int hi) {
    return min(max(x, lo), hi);
}

// The lane vocabulary (shaders/lanes.glsl): one fragment is one lane.
inline bool anyLane(bool c) {
    return c;
}
template <class T>
inline T pick(bool c, T a, T b) {
    return c ? a : b;
}
// A loop counter the same for the whole group (shaders/lanes.glsl).
using uniformInt = int;

// GLSL's `precise` forbids contraction; the CPU build already compiles with
// -ffp-contract=off, so the qualifier has nothing to do here.
#define precise

// A float texture read by integer coordinates: 2D or 3D (depth = layers),
// 1 to 4 channels; missing channels read as (0, 0, 0, 1) as in GL.
// layersInnermost: the CPU's own copy with a texel's layers next to each
// other (the eigen-textures: a texel's sum streams through memory); the
// values are the GL layout's, only their order in memory differs.
struct FloatTexture {
    const float* texels = nullptr;
    int width = 0, height = 0, depth = 1, channels = 4;
    bool layersInnermost = false;
};
struct IntTexture {
    const std::int32_t* texels = nullptr;
    int width = 0, height = 0, depth = 1, channels = 4;
    bool layersInnermost = false;
};

template <class Texture>
[[gnu::always_inline]] inline std::size_t texelIndex(const Texture& t, int x, int y, int z) {
    return t.layersInnermost ? (std::size_t(y) * t.width + x) * t.depth + z
                             : (std::size_t(z) * t.height + y) * t.width + x;
}
using sampler2D = FloatTexture;
using sampler3D = FloatTexture;
using isampler2D = IntTexture;

template <class Texel, class Vec, class Texture>
inline Vec fetchTexel(const Texture& t, int x, int y, int z) {
    Vec v(0);
    v[3] = 1;
    // Out-of-range fetches are undefined in GL; here they read as zero so a
    // bug shows as black rather than as a crash. Tests assert none happen.
    if (x < 0 || y < 0 || z < 0 || x >= t.width || y >= t.height || z >= t.depth) return Vec(0);
    const Texel* p = t.texels + texelIndex(t, x, y, z) * t.channels;
    for (int c = 0; c < t.channels; ++c) v[c] = p[c];
    return v;
}
// The RGBA fast path is the same values without the per-channel loop (the
// oracle spends most of its time here); bits are unchanged.
[[gnu::always_inline]] inline vec4 fetchRgba(const FloatTexture& t, int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= t.width || y >= t.height || z >= t.depth)
        return fetchTexel<float, vec4>(t, x, y, z);
    if (t.channels == 4) {
        const float* p = t.texels + texelIndex(t, x, y, z) * 4;
        return vec4(p[0], p[1], p[2], p[3]);
    }
    if (t.channels == 2) {  // the depth maps (distance, coverage): GL's RG fetch, (r, g, 0, 1)
        const float* p = t.texels + texelIndex(t, x, y, z) * 2;
        return vec4(p[0], p[1], 0.0f, 1.0f);
    }
    return fetchTexel<float, vec4>(t, x, y, z);
}
[[gnu::always_inline]] inline vec4 texelFetch(const FloatTexture& t, ivec2 p, int) {
    return fetchRgba(t, p.x, p.y, 0);
}
[[gnu::always_inline]] inline vec4 texelFetch(const FloatTexture& t, ivec3 p, int) {
    return fetchRgba(t, p.x, p.y, p.z);
}
[[gnu::always_inline]] inline ivec4 texelFetch(const IntTexture& t, ivec2 p, int) {
    if (t.channels != 4 || p.x < 0 || p.y < 0 || p.x >= t.width || p.y >= t.height)
        return fetchTexel<std::int32_t, ivec4>(t, p.x, p.y, 0);
    const std::int32_t* q = t.texels + texelIndex(t, p.x, p.y, 0) * 4;
    return ivec4(q[0], q[1], q[2], q[3]);
}

}  // namespace turf::glsl
