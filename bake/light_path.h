// One light path of the small path tracer that both the bake (through the
// periodic tile, paper §3.1) and the ground truth (through the whole field,
// docs/design.md §6) run, so the two see the same light transport: next-event
// estimation toward every light with shadow rays, light through translucent
// blades, a constant sky and cosine-weighted inter-reflection bounces.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "bake/bake_config.h"
#include "base/keyed_random.h"

namespace turf {

// What a ray met, in the terms the path needs.
struct PathHit {
    enum Kind { Surface, Sky, None } kind = None;  // None: the ray ended (a travel limit)
    glm::vec3 position{}, normal{};                // normal faces the incoming ray
    glm::vec3 albedo{};
    bool soil = false;       // BakeEffects::soil switches it off (black soil)
    bool transmits = false;  // a blade: light passes through it
    float translucency = 0;  // the fraction of the albedo transmitted
};

namespace path {
// Offsets that stop secondary rays re-hitting their own blade (docs/design.md §8),
// in tile units (a tile is 1 x 1).
inline constexpr float kNormalOffset = 2e-4f;
inline constexpr float kTnear = 1e-5f;
inline constexpr float kInvPi = 1.0f / std::numbers::pi_v<float>;

inline glm::vec3 cosineSample(glm::vec3 n, float u1, float u2) {
    float r = std::sqrt(u1), phi = 2.0f * std::numbers::pi_v<float> * u2;
    glm::vec3 a = std::abs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    glm::vec3 t = glm::normalize(glm::cross(a, n));
    glm::vec3 b = glm::cross(n, t);
    return glm::normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) +
                          n * std::sqrt(std::max(0.0f, 1.0f - u1)));
}
}  // namespace path

// Adds, for every light l (unit irradiance from lights[l]), the radiance that
// leaves `hit` toward the ray that found it into perLight[3 l .. 3 l + 2].
// World provides
//   PathHit intersect(glm::vec3 o, glm::vec3 d, float tnear) const;
//   bool occluded(glm::vec3 o, glm::vec3 d, float tnear) const;
// `rays` counts the rays traced. `skyOnly` (3 floats, optional) receives the
// sky's part alone, the radiance with the sun hidden: the same for every
// light, and what a point in shadow keeps (docs/design.md §5, shadows). It
// is taken from the same path, so it costs no ray and changes no other bit.
template <class World>
void addPathRadiance(const World& world, PathHit hit, const BakeEffects& fx,
                     std::span<const glm::vec3> lights, glm::vec3 sky, KeyedRandom& rng, float* perLight,
                     std::uint64_t& rays, float* skyOnly = nullptr) {
    using namespace path;
    const int nL = int(lights.size());
    glm::vec3 throughput(1.0f);
    for (int bounce = 0;; ++bounce) {
        if (hit.kind != PathHit::Surface) break;  // the first ray's sky is the caller's
        if (hit.soil && !fx.soil) break;          // black soil ends the path
        const glm::vec3 albedo = hit.albedo;
        const glm::vec3 n = hit.normal;
        if (fx.sun) {
            for (int l = 0; l < nL; ++l) {
                glm::vec3 L = lights[l];
                float cosL = glm::dot(n, L);
                glm::vec3 f;
                glm::vec3 start;
                if (cosL > 0) {
                    f = albedo * (kInvPi * cosL);
                    start = hit.position + n * kNormalOffset;
                } else if (hit.transmits && fx.translucency) {
                    // Light through the blade from its other side.
                    f = albedo * (hit.translucency * kInvPi * -cosL);
                    start = hit.position - n * kNormalOffset;
                } else {
                    continue;
                }
                if (fx.shadows) {
                    ++rays;
                    if (world.occluded(start, L, kTnear)) continue;
                }
                glm::vec3 add = throughput * f;
                for (int k = 0; k < 3; ++k) perLight[3 * l + k] += add[k];
            }
        }
        bool more = bounce < fx.bounces;
        if (!more && !fx.sky) break;
        // One cosine-weighted direction serves the sky estimate and the next
        // bounce: BRDF x cos / pdf = albedo.
        // Two statements: the order in which function arguments are
        // evaluated is unspecified (gcc and clang differ).
        const float u1 = rng.next();
        const float u2 = rng.next();
        glm::vec3 nd = cosineSample(n, u1, u2);
        throughput *= albedo;
        PathHit next = world.intersect(hit.position + n * kNormalOffset, nd, kTnear);
        ++rays;
        if (next.kind == PathHit::Sky) {
            if (fx.sky) {
                glm::vec3 add = throughput * sky;
                for (int l = 0; l < nL; ++l)
                    for (int k = 0; k < 3; ++k) perLight[3 * l + k] += add[k];
                if (skyOnly)
                    for (int k = 0; k < 3; ++k) skyOnly[k] += add[k];
            }
            break;
        }
        if (!more) break;
        hit = next;
    }
}

}  // namespace turf
