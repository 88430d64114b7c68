#include "bake/acquisition.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "btf/interrupt.h"
#include "btf/keyed_random.h"

namespace turf {

namespace {

constexpr float kInvPi = 1.0f / std::numbers::pi_v<float>;
// Offsets that stop secondary rays re-hitting their own blade (DESIGN.md §8).
constexpr float kNormalOffset = 2e-4f;
constexpr float kTnear = 1e-5f;

glm::vec3 cosineSample(glm::vec3 n, float u1, float u2) {
    float r = std::sqrt(u1), phi = 2.0f * std::numbers::pi_v<float> * u2;
    glm::vec3 a = std::abs(n.x) > 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    glm::vec3 t = glm::normalize(glm::cross(a, n));
    glm::vec3 b = glm::cross(n, t);
    return glm::normalize(t * (r * std::cos(phi)) + b * (r * std::sin(phi)) +
                          n * std::sqrt(std::max(0.0f, 1.0f - u1)));
}

}  // namespace

Acquisition::Acquisition(const BakeConfig& c, const TileMesh& mesh, const DirectionSet& views,
                         const DirectionSet& lights)
    : c_(c), mesh_(mesh), views_(views), lights_(lights), tracer_(mesh) {}

// Adds, for every light, the radiance toward -d of one path; returns nothing
// else (the sum lands in perLight, 3 floats per light).
void Acquisition::radianceSample(int texel, int view, int sample, glm::vec3 viewDir, float* perLight,
                                 std::uint64_t& rays) const {
    const BakeEffects& fx = c_.effects;
    const int nL = lights_.size();
    const float h = tracer_.layerHeight();
    KeyedRandom rng(c_.seed, std::uint64_t(texel), std::uint64_t(view), std::uint64_t(sample));
    // Stratified position inside the texel.
    int nx = int(std::ceil(std::sqrt(float(c_.samplesPerTexel))));
    int sx = sample % nx, sy = sample / nx;
    int ny = (c_.samplesPerTexel + nx - 1) / nx;
    float jx = (float(sx) + rng.next()) / float(nx);
    float jy = (float(sy) + rng.next()) / float(ny);
    int x = texel % c_.width, y = texel / c_.width;
    glm::vec3 o((float(x) + jx) / float(c_.width), (float(y) + jy) / float(c_.height), h);
    glm::vec3 d = -viewDir;
    glm::vec3 throughput(1.0f);
    const float inf = std::numeric_limits<float>::infinity();
    SlabHit hit = tracer_.intersect(o, d, 0.0f, inf);
    ++rays;
    for (int bounce = 0;; ++bounce) {
        if (hit.kind == SlabHit::Sky || hit.kind == SlabHit::Limit) break;  // handled by the caller
        bool isSoil = hit.kind == SlabHit::Soil;
        if (isSoil && !fx.soil) break;  // black soil ends the path
        glm::vec3 albedo = isSoil
                               ? glm::vec3(c_.tile.soilColor[0], c_.tile.soilColor[1], c_.tile.soilColor[2])
                               : mesh_.blades[hit.blade].albedo;
        glm::vec3 n = hit.normal;
        if (fx.sun) {
            for (int l = 0; l < nL; ++l) {
                glm::vec3 L = lights_.directions[l];
                float cosL = glm::dot(n, L);
                glm::vec3 f;
                glm::vec3 start;
                if (cosL > 0) {
                    f = albedo * (kInvPi * cosL);
                    start = hit.position + n * kNormalOffset;
                } else if (!isSoil && fx.translucency) {
                    // Light through the blade from its other side.
                    f = albedo * (c_.tile.translucency * kInvPi * -cosL);
                    start = hit.position - n * kNormalOffset;
                } else {
                    continue;
                }
                if (fx.shadows) {
                    ++rays;
                    if (tracer_.occluded(start, L, kTnear)) continue;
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
        SlabHit next = tracer_.intersect(hit.position + n * kNormalOffset, nd, kTnear, inf);
        ++rays;
        if (next.kind == SlabHit::Sky) {
            if (fx.sky) {
                glm::vec3 add =
                    throughput * glm::vec3(c_.skyRadiance[0], c_.skyRadiance[1], c_.skyRadiance[2]);
                for (int l = 0; l < nL; ++l)
                    for (int k = 0; k < 3; ++k) perLight[3 * l + k] += add[k];
            }
            break;
        }
        if (!more) break;
        hit = next;
    }
}

ViewImages Acquisition::renderView(int v) {
    const int T = c_.width * c_.height, nL = lights_.size();
    ViewImages out;
    out.rgb.assign(std::size_t(nL) * T * 3, 0.0f);
    out.depth.assign(T, -1.0f);
    const glm::vec3 viewDir = views_.directions[v];
    const float h = tracer_.layerHeight();
    tbb::parallel_for(0, c_.height, [&](int y) {
        if (interruptRequested()) return;
        std::uint64_t rays = 0;
        std::vector<float> acc(std::size_t(nL) * 3);
        for (int x = 0; x < c_.width; ++x) {
            int texel = y * c_.width + x;
            std::fill(acc.begin(), acc.end(), 0.0f);
            for (int s = 0; s < c_.samplesPerTexel; ++s)
                radianceSample(texel, v, s, viewDir, acc.data(), rays);
            float inv = 1.0f / float(c_.samplesPerTexel);
            for (int l = 0; l < nL; ++l)
                for (int k = 0; k < 3; ++k)
                    out.rgb[(std::size_t(l) * T + texel) * 3 + k] = acc[3 * l + k] * inv;
            // Depth map: the centre ray, distance from the top plane to the
            // first blade (DESIGN.md §1.2); the soil gives the sentinel -1.
            glm::vec3 o((float(x) + 0.5f) / float(c_.width), (float(y) + 0.5f) / float(c_.height), h);
            const float limit =
                c_.depthTravelLimit > 0 ? c_.depthTravelLimit * h : std::numeric_limits<float>::infinity();
            SlabHit hit = tracer_.intersect(o, -viewDir, 0.0f, limit);
            ++rays;
            out.depth[texel] = hit.kind == SlabHit::Blade ? hit.t : -1.0f;
        }
        rays_ += rays;
    });
    return out;
}

}  // namespace turf
