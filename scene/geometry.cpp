#include "scene/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace turf {

namespace {

// The cell of a coordinate in cells, clamped to [0, n - 1] before it is
// converted to an integer (NaN to 0).
int cellOf(float f, int n) {
    return f >= 0.0f ? int(std::min(std::floor(f), float(n - 1))) : 0;
}

}  // namespace

SoilLocator::SoilLocator(const Mesh& soil) : soil_(soil) {
    glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
    for (const glm::vec3& p : soil.positions) {
        lo = glm::min(lo, glm::vec2(p));
        hi = glm::max(hi, glm::vec2(p));
    }
    if (!(lo.x <= hi.x)) return;
    const std::size_t n = soil.triangleCount();
    const int side = std::clamp(int(std::sqrt(double(n) / 4.0)), 1, 256);
    nx_ = ny_ = side;
    lo_ = lo;
    cell_ = glm::max((hi - lo) / float(side), glm::vec2(1e-6f));
    cells_.assign(std::size_t(nx_) * ny_, {});
    for (std::size_t t = 0; t < n; ++t) {
        glm::vec2 a(std::numeric_limits<float>::infinity()), b(-std::numeric_limits<float>::infinity());
        for (int k = 0; k < 3; ++k) {
            const glm::vec2 q(soil.positions[soil.indices[3 * t + k]]);
            a = glm::min(a, q);
            b = glm::max(b, q);
        }
        const int x0 = cellOf((a.x - lo_.x) / cell_.x, nx_), x1 = cellOf((b.x - lo_.x) / cell_.x, nx_);
        const int y0 = cellOf((a.y - lo_.y) / cell_.y, ny_), y1 = cellOf((b.y - lo_.y) / cell_.y, ny_);
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) cells_[std::size_t(y) * nx_ + x].push_back(std::uint32_t(t));
    }
}

SoilPoint SoilLocator::below(glm::vec3 p) const {
    SoilPoint out;
    out.height = std::numeric_limits<float>::infinity();
    if (cells_.empty()) return out;
    // Compared as floats before any conversion: a point far outside (or NaN)
    // has no cell, and converting its index would be undefined behaviour.
    const float fx = std::floor((p.x - lo_.x) / cell_.x), fy = std::floor((p.y - lo_.y) / cell_.y);
    // On the far border (cx == nx_) the last cell still holds the edge's triangles.
    if (!(fx >= 0.0f && fy >= 0.0f && fx <= float(nx_) && fy <= float(ny_))) return out;
    const int cx = int(fx), cy = int(fy);
    const auto& cell = cells_[std::size_t(std::min(cy, ny_ - 1)) * nx_ + std::min(cx, nx_ - 1)];
    float best = std::numeric_limits<float>::infinity();
    for (std::uint32_t t : cell) {
        const std::uint32_t* i = &soil_.indices[3 * t];
        const glm::vec3 a = soil_.positions[i[0]], b = soil_.positions[i[1]], c = soil_.positions[i[2]];
        // Barycentric coordinates of p's vertical line in the triangle's xy.
        const float den = (b.y - c.y) * (a.x - c.x) + (c.x - b.x) * (a.y - c.y);
        if (!(std::abs(den) > 0.0f)) continue;
        const float w0 = ((b.y - c.y) * (p.x - c.x) + (c.x - b.x) * (p.y - c.y)) / den;
        const float w1 = ((c.y - a.y) * (p.x - c.x) + (a.x - c.x) * (p.y - c.y)) / den;
        const float w2 = 1.0f - w0 - w1;
        const float eps = -1e-5f;
        if (w0 < eps || w1 < eps || w2 < eps) continue;
        const float z = w0 * a.z + w1 * b.z + w2 * c.z;
        if (!(std::abs(p.z - z) < best)) continue;
        best = std::abs(p.z - z);
        auto mix = [&](const auto& v) { return v[i[0]] * w0 + v[i[1]] * w1 + v[i[2]] * w2; };
        out.normal = glm::normalize(mix(soil_.normals));
        glm::vec3 tangent = mix(soil_.tangents);
        tangent -= out.normal * glm::dot(out.normal, tangent);
        out.tangent = glm::length(tangent) > 1e-6f ? glm::normalize(tangent) : glm::vec3(1, 0, 0);
        out.uv = mix(soil_.uvs);
        out.height = (p.z - z) * out.normal.z;  // to the tangent plane
    }
    return out;
}

SceneGeometry buildGeometry(const Scene& s, float layerHeight) {
    SceneGeometry g;
    g.soil = buildTerrain(s.terrain, s.grass.tileSize);
    // The apron reaches the rays that enter a side wall at up to 80.5 deg
    // from the normal (tan = 6); a steeper wall is a sliver of a pixel.
    g.proxy = liftAlongNormals(g.soil, layerHeight);
    g.fieldTriangles = g.proxy.triangleCount();
    g.proxy = withApron(g.proxy, s.terrain, s.grass.tileSize, 6.0f * layerHeight);
    const SoilLocator soil(g.soil);
    for (const Occluder& o : s.occluders) {
        Mesh m = buildOccluder(o, s.terrain);
        m.soilNormals.resize(m.positions.size());
        m.soilTangents.resize(m.positions.size());
        m.soilHeights.resize(m.positions.size());
        m.uvs.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            const SoilPoint q = soil.below(m.positions[v]);
            m.soilNormals[v] = q.normal;
            m.soilTangents[v] = q.tangent;
            // Nothing below: far above any layer. A kilometre, not more: the
            // height is interpolated, and beside a vertex in the layer a huge
            // value would swamp its float precision (one ulp of 1e6 is 6 cm).
            m.soilHeights[v] = std::isfinite(q.height) ? q.height : 1000.0f;
            m.uvs[v] = q.uv;
        }
        g.occluders.push_back(std::move(m));
    }
    return g;
}

}  // namespace turf
