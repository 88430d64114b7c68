#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "base/keyed_random.h"
#include "scene/mesh.h"

namespace turf {

namespace {

// A UV sphere of unit radius, its radius per vertex given by `radius(dir)`.
template <class RadiusFn>
Mesh sphereMesh(glm::vec3 center, int rings, int segments, RadiusFn radius) {
    Mesh m;
    const float pi = std::numbers::pi_v<float>;
    for (int r = 0; r <= rings; ++r) {
        float th = pi * float(r) / float(rings);
        for (int s = 0; s <= segments; ++s) {
            float ph = 2 * pi * float(s) / float(segments);
            glm::vec3 d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
            m.positions.push_back(center + d * radius(d));
        }
    }
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            std::uint32_t a = r * (segments + 1) + s, b = a + 1, c = a + segments + 1, d = c + 1;
            if (r > 0) m.indices.insert(m.indices.end(), {a, c, b});
            if (r + 1 < rings) m.indices.insert(m.indices.end(), {b, c, d});
        }
    return m;
}

}  // namespace

Mesh buildOccluder(const Occluder& o, const Terrain& t) {
    glm::vec3 c = o.kind == "mesh" ? o.translate : o.center;
    if (o.onTerrain) c.z += terrainHeight(t, c.x, c.y);
    Mesh m;
    if (o.kind == "sphere") {
        m = sphereMesh(c, 24, 48, [&](glm::vec3) { return o.radius; });
        for (auto& p : m.positions) m.normals.push_back(glm::normalize(p - c));
        return m;
    }
    if (o.kind == "rock") {
        // A displaced sphere: a few seeded lobes, flattened a little so it sits.
        std::vector<glm::vec4> lobes;
        for (int k = 0; k < 7; ++k) {
            KeyedRandom r(o.seed, std::uint64_t(k), 0x70c);
            // Braces: their elements are evaluated in order (parentheses
            // would leave it to the compiler, and gcc and clang differ).
            glm::vec3 d{r.next() - 0.5f, r.next() - 0.5f, r.next() - 0.5f};
            lobes.push_back(glm::vec4(glm::normalize(d + glm::vec3(1e-3f)), 0.1f + 0.25f * r.next()));
        }
        m = sphereMesh(c, 20, 40, [&](glm::vec3 d) {
            float rr = 1.0f;
            // x*x*x, not pow(x, 3): compilers lower pow differently, and the
            // rock's geometry must be the same bits for gcc and clang builds.
            for (auto l : lobes) {
                float c = std::max(0.0f, glm::dot(d, glm::vec3(l)));
                rr += l.w * (c * c * c);
            }
            rr *= d.z < 0 ? 1.0f + 0.4f * d.z : 1.0f - 0.25f * d.z;
            return 0.5f * o.size * rr;
        });
        computeNormals(m);
        return m;
    }
    m = loadObj(o.path);
    for (auto& p : m.positions) p = p * o.scale + c;
    return m;
}

}  // namespace turf
