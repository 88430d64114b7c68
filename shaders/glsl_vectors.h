// GLSL's vector types and the builtins that apply to them component by
// component, over a number type of the prelude's choosing (docs/design.md §3):
// the wide oracle's lanes (shaders/glsl_wide.h) and the precision verdict's
// intervals (shaders/glsl_interval.h) share this one definition. Every
// operation is the scalar one per component, in GLM's order; the number
// type decides what a scalar operation is (unqualified calls: min, max,
// select are found next to the number type).
#pragma once

#include <cstddef>
#include <type_traits>
#include <utility>

#include <glm/glm.hpp>

namespace turf::glsl_vectors {

// Which types are a prelude's varying numbers (its Float and Int): each
// prelude says so for its own.
template <class T>
struct IsVarying : std::false_type {};
template <class T>
concept Varying = IsVarying<T>::value;

template <class F>
struct Vec2 {
    using Component = F;
    static constexpr int kComponents = 2;
    F x, y;
    Vec2() = default;
    Vec2(F a) : x(a), y(a) {}  // NOLINT
    Vec2(F a, F b) : x(a), y(b) {}
    Vec2(const glm::vec2& v) : x(v.x), y(v.y) {}  // NOLINT: a uniform
    F& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const F& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};
template <class F>
struct Vec3 {
    using Component = F;
    static constexpr int kComponents = 3;
    F x, y, z;
    Vec3() = default;
    Vec3(F a) : x(a), y(a), z(a) {}  // NOLINT
    Vec3(F a, F b, F c) : x(a), y(b), z(c) {}
    Vec3(const glm::vec3& v) : x(v.x), y(v.y), z(v.z) {}  // NOLINT: a uniform
    F& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const F& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};
template <class F>
struct Vec4 {
    using Component = F;
    static constexpr int kComponents = 4;
    F x, y, z, w;
    Vec4() = default;
    Vec4(F a) : x(a), y(a), z(a), w(a) {}  // NOLINT
    Vec4(F a, F b, F c, F d) : x(a), y(b), z(c), w(d) {}
    Vec4(const glm::vec4& v) : x(v.x), y(v.y), z(v.z), w(v.w) {}  // NOLINT: a uniform
    F& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const F& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};
template <class I>
struct IVec2 {
    using Component = I;
    static constexpr int kComponents = 2;
    I x, y;
    IVec2() = default;
    IVec2(I a, I b) : x(a), y(b) {}
    I& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const I& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};
template <class I>
struct IVec3 {
    using Component = I;
    static constexpr int kComponents = 3;
    I x, y, z;
    IVec3() = default;
    IVec3(I a, I b, I c) : x(a), y(b), z(c) {}
    I& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const I& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};
template <class I>
struct IVec4 {
    using Component = I;
    static constexpr int kComponents = 4;
    I x, y, z, w;
    IVec4() = default;
    IVec4(I a, I b, I c, I d) : x(a), y(b), z(c), w(d) {}
    IVec4(const glm::ivec4& v) : x(v.x), y(v.y), z(v.z), w(v.w) {}  // NOLINT: a uniform
    I& operator[](std::ptrdiff_t i) { return (&x)[i]; }
    const I& operator[](std::ptrdiff_t i) const { return (&x)[i]; }
};

template <class V>
concept FloatVector = std::is_same_v<V, Vec2<typename V::Component>> ||
    std::is_same_v<V, Vec3<typename V::Component>> || std::is_same_v<V, Vec4<typename V::Component>>;
template <class V>
concept AnyVector = FloatVector<V> || std::is_same_v<V, IVec2<typename V::Component>> ||
    std::is_same_v<V, IVec3<typename V::Component>> || std::is_same_v<V, IVec4<typename V::Component>>;

// Component I of a vector, by name (no pointer arithmetic over the members,
// so that the compiler keeps a vector's components in registers).
template <std::size_t I, class V>
constexpr auto& component(V& v) {
    static_assert(I < std::remove_const_t<V>::kComponents);
    if constexpr (I == 0)
        return v.x;
    else if constexpr (I == 1)
        return v.y;
    else if constexpr (I == 2)
        return v.z;
    else
        return v.w;
}

// The vector whose component I is f(I) (I as a std::integral_constant),
// built whole: no default-initialised vector overwritten a component at a
// time, which the compiler leaves in memory.
template <class V, class Fn>
inline V componentwise(Fn&& f) {
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
        return V{f(std::integral_constant<std::size_t, I>{})...};
    }
    (std::make_index_sequence<V::kComponents>{});
}

// Component-wise arithmetic, as GLM's: vector with vector, vector with
// scalar (either side), unary minus, min and max. A prelude expands this in
// its own namespace for each of its vector types, so that they are plain
// functions there (a uniform glm::vec3 or a column of a glm::mat4 converts
// to the operand type, as in GLSL).
#define TURF_VECTOR_OP(V, F, OP)                                                                           \
    inline V operator OP(const V& a, const V& b) {                                                         \
        return glsl_vectors::componentwise<V>(                                                             \
            [&](auto i) { return glsl_vectors::component<i>(a) OP glsl_vectors::component<i>(b); });       \
    }                                                                                                      \
    inline V operator OP(const V& a, F b) {                                                                \
        return glsl_vectors::componentwise<V>([&](auto i) { return glsl_vectors::component<i>(a) OP b; }); \
    }                                                                                                      \
    inline V operator OP(F a, const V& b) {                                                                \
        return glsl_vectors::componentwise<V>([&](auto i) { return a OP glsl_vectors::component<i>(b); }); \
    }
#define TURF_VECTOR_OPERATORS(V, F)                                                                     \
    TURF_VECTOR_OP(V, F, +)                                                                             \
    TURF_VECTOR_OP(V, F, -)                                                                             \
    TURF_VECTOR_OP(V, F, *)                                                                             \
    TURF_VECTOR_OP(V, F, /)                                                                             \
    inline V operator-(const V& a) {                                                                    \
        return glsl_vectors::componentwise<V>([&](auto i) { return -glsl_vectors::component<i>(a); });  \
    }                                                                                                   \
    inline V max(const V& a, const V& b) {                                                              \
        return glsl_vectors::componentwise<V>(                                                          \
            [&](auto i) { return max(glsl_vectors::component<i>(a), glsl_vectors::component<i>(b)); }); \
    }                                                                                                   \
    inline V min(const V& a, const V& b) {                                                              \
        return glsl_vectors::componentwise<V>(                                                          \
            [&](auto i) { return min(glsl_vectors::component<i>(a), glsl_vectors::component<i>(b)); }); \
    }

// clamp = min(max(x, lo), hi), GLM's order.
template <Varying T>
inline T clamp(T x, T lo, T hi) {
    return min(max(x, lo), hi);
}

// A varying operand mixed with scalars: the varying form, by exact match (an
// Int also converts to a scalar index, which would make the plain
// overloads ambiguous).
template <class A, class B>
concept MixedVarying = (Varying<A> || Varying<B>)&&!std::is_same_v<A, B>;
template <class A, class B>
using VaryingOf = std::conditional_t<Varying<A>, A, B>;
template <class A, class B>
requires MixedVarying<A, B>
inline VaryingOf<A, B> min(A x, B y) {
    return min(VaryingOf<A, B>(x), VaryingOf<A, B>(y));
}
template <class A, class B>
requires MixedVarying<A, B>
inline VaryingOf<A, B> max(A x, B y) {
    return max(VaryingOf<A, B>(x), VaryingOf<A, B>(y));
}
template <class A, class B, class C>
requires(Varying<A> || Varying<B> || Varying<C>) &&
    (!(std::is_same_v<A, B> && std::is_same_v<B, C>)) inline auto clamp(A x, B lo, C hi) {
    using L = std::conditional_t<Varying<A>, A, std::conditional_t<Varying<B>, B, C>>;
    return clamp(L(x), L(lo), L(hi));
}

// A pick of vectors: the number type's select, component by component.
template <class Condition, AnyVector V>
inline V selectVector(Condition c, const V& a, const V& b) {
    return componentwise<V>([&](auto i) { return select(c, component<i>(a), component<i>(b)); });
}

// The varying type a pick's operand belongs to: a literal or a uniform joins
// the varying numbers of its kind (exact matches only, as above).
template <class Family, class T>
struct KindOf {
    using type = T;
};
template <class Family>
struct KindOf<Family, float> {
    using type = typename Family::Float;
};
template <class Family>
struct KindOf<Family, int> {
    using type = typename Family::Int;
};
template <class Family>
struct KindOf<Family, bool> {
    using type = typename Family::Bool;
};

// pick(c, a, b) for a prelude whose numbers are Family's: both operands in
// one kind, then the select.
template <class Family, class A, class B>
requires std::is_same_v < typename KindOf<Family, A>::type,
typename KindOf<Family, B>::type >
    inline typename KindOf<Family, A>::type pickOf(typename Family::Bool c, const A& a, const B& b) {
    using K = typename KindOf<Family, A>::type;
    if constexpr (AnyVector<K>)
        return selectVector(c, K(a), K(b));
    else
        return select(c, K(a), K(b));
}

}  // namespace turf::glsl_vectors

// The builtins and the lane vocabulary (shaders/lanes.glsl) of a prelude
// whose number types are NS::Float, NS::Int and NS::Bool, with NS::select
// and NS::anyLaneOf: expanded in the prelude's own namespace, so that the
// wide and the interval preludes say it once.
#define TURF_PRELUDE_BUILTINS(NS)                                                                           \
    using glsl_vectors::clamp;                                                                              \
    using glsl_vectors::max;                                                                                \
    using glsl_vectors::min;                                                                                \
    using NS::abs;                                                                                          \
    using NS::ceil;                                                                                         \
    using NS::floor;                                                                                        \
    using NS::max;                                                                                          \
    using NS::min;                                                                                          \
    using NS::sqrt;                                                                                         \
    struct Family {                                                                                         \
        using Float = NS::Float;                                                                            \
        using Int = NS::Int;                                                                                \
        using Bool = NS::Bool;                                                                              \
    };                                                                                                      \
    inline bool anyLane(NS::Bool c) {                                                                       \
        return NS::anyLaneOf(c);                                                                            \
    }                                                                                                       \
    template <class A, class B>                                                                             \
    inline auto pick(NS::Bool c, const A& a, const B& b)->decltype(glsl_vectors::pickOf<Family>(c, a, b)) { \
        return glsl_vectors::pickOf<Family>(c, a, b);                                                       \
    }

// Around the shader files of a second instantiation only (a prelude's
// `float`, `int`, `bool` macros live between these): the shader's helper
// functions need not all be used there.
#define TURF_SHADER_BEGIN \
    _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wunused-function\"")
#define TURF_SHADER_END _Pragma("GCC diagnostic pop")
