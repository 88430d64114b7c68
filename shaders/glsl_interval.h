// The interval prelude of the shared shader subset (docs/design.md §3, the
// precision verdict): the GLSL names over shaders/interval.h, so that the
// files in shaders/ compile unchanged as C++ that computes, for every value
// of one fragment, the oracle's value and the range GLSL's precision rules
// allow. Unlike the wide prelude, the uniforms are ranges too (a GPU
// computes with them under the same rules), and so is mat4.
//
// The three scalar keywords `float`, `int` and `bool` name interval types
// only between TURF_SHADER_BEGIN and TURF_SHADER_END (raster/interval_shaders.h),
// around the shader files alone.
#pragma once

#include <cstddef>
#include <type_traits>

#include <glm/glm.hpp>

#include "shaders/glsl_cpu.h"
#include "shaders/glsl_vectors.h"
#include "shaders/interval.h"

namespace turf::glsl_vectors {
template <>
struct IsVarying<interval::Float> : std::true_type {};
template <>
struct IsVarying<interval::Int> : std::true_type {};
}  // namespace turf::glsl_vectors

namespace turf::bounds {

using glsl::isampler2D;
using glsl::sampler2D;
using glsl::sampler3D;
using interval::Bool;
using interval::Float;
using interval::Int;

using vec2 = glsl_vectors::Vec2<Float>;
using vec3 = glsl_vectors::Vec3<Float>;
using vec4 = glsl_vectors::Vec4<Float>;
using ivec2 = glsl_vectors::IVec2<Int>;
using ivec3 = glsl_vectors::IVec3<Int>;
using ivec4 = glsl_vectors::IVec4<Int>;
TURF_VECTOR_OPERATORS(vec2, Float)
TURF_VECTOR_OPERATORS(vec3, Float)
TURF_VECTOR_OPERATORS(vec4, Float)

// Four columns, as GLM's (m[c] is column c).
struct mat4 {
    vec4 column[4];
    mat4() = default;
    mat4(const glm::mat4& m) {  // NOLINT: a uniform
        for (int c = 0; c < 4; ++c) column[c] = vec4(m[c]);
    }
    vec4& operator[](std::ptrdiff_t c) { return column[c]; }
    const vec4& operator[](std::ptrdiff_t c) const { return column[c]; }
};

// pick over an uncertain condition: the hull; anyLane: runs what either
// side may need (shaders/interval.h).
TURF_PRELUDE_BUILTINS(interval)
// A loop counter the same for the whole group (shaders/lanes.glsl): an
// exact scalar.
using uniformInt = int;

// texelFetch is exact in GLSL: the texel itself (integers are one value per
// path, shaders/interval.h). A texel outside the texture is undefined in GL:
// the verdict is void there (the oracle reads 0).
inline bool insideTexture(int x, int y, int z, int width, int height, int depth) {
    if (x >= 0 && y >= 0 && z >= 0 && x < width && y < height && z < depth) return true;
    interval::markUncertain();
    return false;
}
inline vec4 texelFetch(const glsl::FloatTexture& t, const ivec3& p, int) {
    insideTexture(p.x.v, p.y.v, p.z.v, t.width, t.height, t.depth);
    return vec4(glsl::fetchRgba(t, p.x.v, p.y.v, p.z.v));
}
inline vec4 texelFetch(const glsl::FloatTexture& t, const ivec2& p, int) {
    return texelFetch(t, ivec3(p.x, p.y, Int(0)), 0);
}
inline ivec4 texelFetch(const glsl::IntTexture& t, const ivec2& p, int) {
    insideTexture(p.x.v, p.y.v, 0, t.width, t.height, 1);
    return ivec4(glsl::texelFetch(t, glm::ivec2(p.x.v, p.y.v), 0));
}

}  // namespace turf::bounds
