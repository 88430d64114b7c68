#include <cmath>

#include <glm/geometric.hpp>

#include "base/error.h"
#include "base/keyed_random.h"
#include "scene/mesh.h"

namespace turf {

namespace {

// Hills: a few broad Gaussian bumps, seeded, placed in the terrain's extent.
struct Bump {
    float x, y, sigma, height;
};

std::vector<Bump> bumps(const Terrain& t) {
    std::vector<Bump> b;
    for (int k = 0; k < 6; ++k) {
        KeyedRandom r(t.seed, std::uint64_t(k), 0x4111);
        float sx = t.size[0], sy = t.size[1];
        b.push_back({(r.next() - 0.5f) * sx, (r.next() - 0.5f) * sy,
                     (0.12f + 0.2f * r.next()) * std::min(sx, sy), 0.4f + 0.6f * r.next()});
    }
    return b;
}

// Height and gradient.
glm::vec3 hillsSample(const std::vector<Bump>& bs, float amplitude, float x, float y) {
    float h = 0, hx = 0, hy = 0;
    for (const Bump& b : bs) {
        float dx = x - b.x, dy = y - b.y, s2 = b.sigma * b.sigma;
        float g = amplitude * b.height * std::exp(-(dx * dx + dy * dy) / (2 * s2));
        h += g;
        hx += -g * dx / s2;
        hy += -g * dy / s2;
    }
    return {h, hx, hy};
}

}  // namespace

float terrainHeight(const Terrain& t, float x, float y) {
    if (t.kind == "hills") return hillsSample(bumps(t), t.amplitude, x, y).x;
    return 0.0f;
}

Mesh buildTerrain(const Terrain& t, float tileSize) {
    Mesh m;
    if (t.kind == "mesh") {
        m = loadObj(t.path);
    } else {
        const int nx = t.resolution[0], ny = t.resolution[1];
        auto bs = bumps(t);
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                float x = (float(i) / nx - 0.5f) * t.size[0];
                float y = (float(j) / ny - 0.5f) * t.size[1];
                glm::vec3 s = t.kind == "hills" ? hillsSample(bs, t.amplitude, x, y) : glm::vec3(0);
                m.positions.push_back({x, y, s.x});
                m.normals.push_back(glm::normalize(glm::vec3(-s.y, -s.z, 1)));
            }
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                std::uint32_t a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
                m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
            }
    }
    // Tile coordinates are planar in world x, y; the tangent follows +u
    // (world x) projected onto the surface.
    m.uvs.clear();
    m.tangents.clear();
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        glm::vec3 p = m.positions[v], n = m.normals[v];
        // Offsetting by a whole number of tiles keeps tile coordinates small
        // near the origin; far from it float precision is the limit.
        m.uvs.push_back({p.x / tileSize, p.y / tileSize});
        glm::vec3 tx = glm::vec3(1, 0, 0) - n * n.x;
        if (glm::length(tx) < 1e-4f) tx = glm::vec3(0, 1, 0) - n * n.y;
        m.tangents.push_back(glm::normalize(tx));
    }
    return m;
}

Mesh liftAlongNormals(const Mesh& m, float height) {
    Mesh out = m;
    for (std::size_t v = 0; v < out.positions.size(); ++v) out.positions[v] += out.normals[v] * height;
    return out;
}

void computeNormals(Mesh& m) {
    m.normals.assign(m.positions.size(), glm::vec3(0));
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        auto a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        glm::vec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
        m.normals[a] += n;
        m.normals[b] += n;
        m.normals[c] += n;
    }
    for (auto& n : m.normals) n = glm::length(n) > 0 ? glm::normalize(n) : glm::vec3(0, 0, 1);
}

}  // namespace turf
