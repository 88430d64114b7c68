#include "bake/tile.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "base/keyed_random.h"

namespace turf {

std::vector<Blade> makeBlades(const TileParams& p) {
    std::vector<Blade> blades;
    const float h = p.layerHeight;
    for (int i = 0; i < p.blades; ++i) {
        KeyedRandom rng(p.seed, std::uint64_t(i), 0xb1ade);
        Blade b;
        b.root = {rng.next(), rng.next(), 0.0f};
        b.root.x += p.offset[0];
        b.root.y += p.offset[1];
        b.root.x -= std::floor(b.root.x);
        b.root.y -= std::floor(b.root.y);
        float height = h * (p.height[0] + (p.height[1] - p.height[0]) * rng.next());
        float facing = 2.0f * std::numbers::pi_v<float> * rng.next();
        float lean = p.lean[0] + (p.lean[1] - p.lean[0]) * rng.next();
        // The blade leans over its face: along the face normal, horizontally.
        glm::vec3 side(std::cos(facing), std::sin(facing), 0.0f);
        glm::vec3 leanDir(-side.y, side.x, 0.0f);
        float up = height * std::sqrt(1.0f - lean * lean);
        b.tip = b.root + leanDir * (lean * height) + glm::vec3(0, 0, up);
        b.tip.z = std::min(b.tip.z, 0.999f * h);
        // Hermite tangents: straight up at the root, bending over at the tip.
        b.rootTangent = glm::vec3(0, 0, height * (1.0f + p.curvature));
        b.tipTangent = leanDir * (lean * height * (1.0f + 2.0f * p.curvature)) +
                       glm::vec3(0, 0, up * (1.0f - p.curvature));
        b.side = side;
        b.width = p.width * (0.75f + 0.5f * rng.next());
        float t = rng.next();
        for (int c = 0; c < 3; ++c) b.albedo[c] = p.colorDark[c] + (p.colorLight[c] - p.colorDark[c]) * t;
        blades.push_back(b);
    }
    return blades;
}

glm::vec3 bladeCenter(const Blade& b, float s) {
    float s2 = s * s, s3 = s2 * s;
    float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    float h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    glm::vec3 c = b.root * h00 + b.rootTangent * h10 + b.tip * h01 + b.tipTangent * h11;
    // The curve must stay inside the layer: no vertex below the soil or above h.
    c.z = std::max(c.z, 0.0f);
    c.z = std::min(c.z, std::max(b.tip.z, b.root.z));
    return c;
}

TileMesh makeTileMesh(const TileParams& p) {
    TileMesh m;
    m.layerHeight = p.layerHeight;
    m.blades = makeBlades(p);
    const int n = p.segments;
    for (unsigned bi = 0; bi < m.blades.size(); ++bi) {
        const Blade& b = m.blades[bi];
        unsigned base = unsigned(m.vertices.size());
        // Two vertices per ring for s = 0 .. (n-1)/n, one tip vertex at s = 1.
        for (int k = 0; k < n; ++k) {
            float s = float(k) / float(n);
            float w = b.width * 0.5f * std::pow(1.0f - s, 0.6f);
            glm::vec3 c = bladeCenter(b, s);
            m.vertices.push_back(c - b.side * w);
            m.vertices.push_back(c + b.side * w);
        }
        m.vertices.push_back(bladeCenter(b, 1.0f));
        for (int k = 0; k + 1 < n; ++k) {
            unsigned a = base + 2 * k, c = a + 2;
            m.triangles.push_back({a, a + 1, c + 1});
            m.triangles.push_back({a, c + 1, c});
            m.triangleBlade.push_back(bi);
            m.triangleBlade.push_back(bi);
        }
        unsigned last = base + 2 * (n - 1), tip = base + 2 * n;
        m.triangles.push_back({last, last + 1, tip});
        m.triangleBlade.push_back(bi);
        for (unsigned v = base; v <= tip; ++v) {
            glm::vec3 d = m.vertices[v] - b.root;
            m.reach = std::max(m.reach, std::sqrt(d.x * d.x + d.y * d.y));
        }
    }
    return m;
}

std::vector<BladeRange> bladeRanges(const TileMesh& mesh) {
    std::vector<BladeRange> ranges(mesh.blades.size());
    for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
        BladeRange& r = ranges[mesh.triangleBlade[t]];
        if (r.triangles++ == 0) r.firstTriangle = t;
        for (unsigned v : mesh.triangles[t]) {
            r.firstVertex = std::min(r.firstVertex, v);
            r.lastVertex = std::max(r.lastVertex, v);
        }
    }
    return ranges;
}

}  // namespace turf
