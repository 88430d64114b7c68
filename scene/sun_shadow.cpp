#include "scene/sun_shadow.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace turf {

bool terrainMayShadowItself(const Mesh& soil, glm::vec3 sun) {
    for (std::size_t t = 0; t < soil.triangleCount(); ++t) {
        const glm::vec3 a = soil.positions[soil.indices[3 * t]], b = soil.positions[soil.indices[3 * t + 1]],
                        c = soil.positions[soil.indices[3 * t + 2]];
        if (!(glm::cross(b - a, c - a).z > 0.0f))
            return true;  // not a graph over the ground: anything may happen
    }
    const float horizontal = std::sqrt(sun.x * sun.x + sun.y * sun.y);
    if (!(horizontal > 1e-6f)) return sun.z < 0.0f;  // overhead: a graph never shadows itself
    const glm::vec2 toward(sun.x / horizontal, sun.y / horizontal);
    const float tanElevation = sun.z / horizontal;
    float steepest = -std::numeric_limits<float>::infinity();
    for (std::size_t t = 0; t < soil.triangleCount(); ++t) {
        const glm::vec3 a = soil.positions[soil.indices[3 * t]], b = soil.positions[soil.indices[3 * t + 1]],
                        c = soil.positions[soil.indices[3 * t + 2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        // The slope of the plane z = z0 - (n.x x + n.y y) / n.z along `toward`.
        steepest = std::max(steepest, -(n.x * toward.x + n.y * toward.y) / n.z);
    }
    // A margin for rounding: equal slopes mean grazing light, shadow or not.
    return steepest >= tanElevation - 1e-4f;
}

namespace {

glm::mat4 sunView(glm::vec3 sun) {
    const glm::vec3 up = std::abs(sun.z) < 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
    return glm::lookAt(glm::vec3(0.0f), -sun, up);
}

struct Bounds {
    glm::vec3 lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
    void add(glm::vec3 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    bool empty() const { return !(lo.x <= hi.x); }
};

}  // namespace

SunShadow fitSunShadow(const SceneGeometry& g, glm::vec3 sun, int size, bool terrainCasts) {
    SunShadow s;
    s.size = size;
    s.terrainCasts = terrainCasts;
    std::vector<const Mesh*> casterMeshes;
    for (const Mesh& o : g.occluders) casterMeshes.push_back(&o);
    if (terrainCasts) casterMeshes.push_back(&g.soil);
    s.casterCount = casterMeshes.size();
    const glm::mat4 view = sunView(sun);
    Bounds casters, all;
    for (const Mesh* m : casterMeshes)
        for (const glm::vec3& p : m->positions) casters.add(glm::vec3(view * glm::vec4(p, 1.0f)));
    for (const Mesh* m : {&g.soil, &g.proxy})
        for (const glm::vec3& p : m->positions) all.add(glm::vec3(view * glm::vec4(p, 1.0f)));
    for (const Mesh& o : g.occluders)
        for (const glm::vec3& p : o.positions) all.add(glm::vec3(view * glm::vec4(p, 1.0f)));
    if (casters.empty() || all.empty()) {
        s.casterCount = 0;
        return s;
    }
    // The filter reaches two texels past a receiver and the bias moves it
    // toward the sun; three texels of margin on each side, so that the
    // map's border holds no caster.
    float ex = std::max(casters.hi.x - casters.lo.x, 1e-3f),
          ey = std::max(casters.hi.y - casters.lo.y, 1e-3f);
    const float texel = std::max(ex, ey) / float(std::max(size - 6, 1));
    const float margin = 3.0f * texel;
    ex += 2 * margin;
    ey += 2 * margin;
    s.texelMeters = std::max(ex, ey) / float(size);
    // View space looks down -z: depth is -z, from the nearest point to the
    // farthest, with a margin of the largest bias (9 texels) on either side.
    const float depthMargin = 10.0f * s.texelMeters + 1e-3f * (all.hi.z - all.lo.z);
    const glm::mat4 proj =
        glm::ortho(casters.lo.x - margin, casters.hi.x + margin, casters.lo.y - margin, casters.hi.y + margin,
                   -all.hi.z - depthMargin, -all.lo.z + depthMargin);
    s.viewProj = proj * view;
    return s;
}

std::vector<glm::vec3> shadowVolumeCorners(const Mesh& mesh, glm::vec3 sun, float floorZ, float margin) {
    Bounds b;
    for (const glm::vec3& p : mesh.positions) b.add(p);
    std::vector<glm::vec3> out;
    if (b.empty()) return out;
    b.lo -= glm::vec3(margin);
    b.hi += glm::vec3(margin);
    for (int k = 0; k < 8; ++k) {
        const glm::vec3 c((k & 1) ? b.hi.x : b.lo.x, (k & 2) ? b.hi.y : b.lo.y, (k & 4) ? b.hi.z : b.lo.z);
        out.push_back(c);
        // Down the light's path to the floor; a sun at or below the horizon
        // sweeps without end: far enough to leave any view.
        const float drop = c.z - (floorZ - margin);
        const float along = sun.z > 1e-3f ? std::max(drop, 0.0f) / sun.z : 1e6f;
        out.push_back(c - sun * along);
    }
    return out;
}

}  // namespace turf
