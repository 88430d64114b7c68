#include <array>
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

// The Hessian of the height, (h_xx, h_xy, h_yy).
glm::vec3 hillsHessian(const std::vector<Bump>& bs, float amplitude, float x, float y) {
    glm::vec3 H(0);
    for (const Bump& b : bs) {
        float dx = x - b.x, dy = y - b.y, s2 = b.sigma * b.sigma;
        float g = amplitude * b.height * std::exp(-(dx * dx + dy * dy) / (2 * s2));
        H += g * glm::vec3(dx * dx / (s2 * s2) - 1 / s2, dx * dy / (s2 * s2), dy * dy / (s2 * s2) - 1 / s2);
    }
    return H;
}

// The normal curvature of the graph z = f(x, y) along a unit tangent w whose
// (x, y) components are the coordinates of w: the second fundamental form
// II(w, w) = w_xy^T Hess(f) w_xy / sqrt(1 + |grad f|^2), sign flipped so
// that a hilltop (Hessian negative) is convex, > 0.
float graphCurvature(glm::vec3 hessian, glm::vec3 gradient, glm::vec3 a, glm::vec3 b) {
    const float q = a.x * (hessian.x * b.x + hessian.y * b.y) + a.y * (hessian.y * b.x + hessian.z * b.y);
    return -q / std::sqrt(1 + gradient.y * gradient.y + gradient.z * gradient.z);
}

}  // namespace

std::vector<glm::vec3> curvaturesFromNormals(const Mesh& m) {
    const std::size_t n = m.positions.size();
    // Normal equations of  k_ij = kTT c^2 + 2 kTB c s + kBB s^2  per vertex.
    std::vector<std::array<double, 9>> ata(n, std::array<double, 9>{});
    std::vector<std::array<double, 3>> atb(n, std::array<double, 3>{});
    std::vector<double> mean(n, 0.0);
    std::vector<int> edges(n, 0);
    auto add = [&](std::uint32_t i, std::uint32_t j) {
        const glm::vec3 e = m.positions[j] - m.positions[i];
        const float len2 = glm::dot(e, e);
        if (!(len2 > 0)) return;
        const double k = double(glm::dot(m.normals[i] - m.normals[j], -e)) / double(len2);
        const glm::vec3 t = m.tangents[i], b = glm::cross(m.normals[i], t);
        double c = double(glm::dot(e, t)), s = double(glm::dot(e, b)), r = std::sqrt(c * c + s * s);
        if (!(r > 0)) return;
        c /= r, s /= r;
        const double row[3] = {c * c, 2 * c * s, s * s};
        for (int p = 0; p < 3; ++p) {
            for (int q = 0; q < 3; ++q) ata[i][3 * p + q] += row[p] * row[q];
            atb[i][p] += row[p] * k;
        }
        mean[i] += k;
        ++edges[i];
    };
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        for (int e = 0; e < 3; ++e) {
            // Each directed edge once per triangle it bounds: shared edges
            // count twice, as both triangles see them; a boundary edge once.
            const std::uint32_t i = m.indices[3 * t + e], j = m.indices[3 * t + (e + 1) % 3];
            add(i, j);
            add(j, i);
        }
    std::vector<glm::vec3> out(n, glm::vec3(0));
    for (std::size_t v = 0; v < n; ++v) {
        if (edges[v] == 0) continue;
        const auto& A = ata[v];
        const double det = A[0] * (A[4] * A[8] - A[5] * A[7]) - A[1] * (A[3] * A[8] - A[5] * A[6]) +
                           A[2] * (A[3] * A[7] - A[4] * A[6]);
        const double scale = A[0] + A[4] + A[8];
        if (!(std::abs(det) > 1e-9 * scale * scale * scale)) {
            // Too few directions to fit a tensor: the mean, the same each way.
            const double k = mean[v] / edges[v];
            out[v] = glm::vec3(float(k), 0.0f, float(k));
            continue;
        }
        // Cramer's rule on the 3 x 3 system.
        auto solve = [&](int col) {
            std::array<double, 9> M = A;
            for (int r = 0; r < 3; ++r) M[3 * r + col] = atb[v][r];
            return (M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
                    M[2] * (M[3] * M[7] - M[4] * M[6])) /
                   det;
        };
        out[v] = glm::vec3(float(solve(0)), float(solve(1)), float(solve(2)));
    }
    return out;
}

float terrainHeight(const Terrain& t, float x, float y) {
    if (t.kind == "hills") return hillsSample(bumps(t), t.amplitude, x, y).x;
    return 0.0f;
}

bool terrainRectangle(const Terrain& t, glm::vec2& lo, glm::vec2& hi) {
    if (t.kind == "mesh") return false;
    // The grid's own corner coordinates (buildTerrain), to the bit.
    lo = {-0.5f * t.size[0], -0.5f * t.size[1]};
    hi = {(1.0f - 0.5f) * t.size[0], (1.0f - 0.5f) * t.size[1]};
    return true;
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
    // The soil's curvature: the hills' analytic second derivatives, a mesh's
    // from its normals, a plane's zero.
    if (t.kind == "hills") {
        auto bs = bumps(t);
        m.curvatures.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) {
            const glm::vec3 p = m.positions[v], g = hillsSample(bs, t.amplitude, p.x, p.y),
                            H = hillsHessian(bs, t.amplitude, p.x, p.y);
            const glm::vec3 T = m.tangents[v], B = glm::cross(m.normals[v], T);
            m.curvatures[v] = {graphCurvature(H, g, T, T), graphCurvature(H, g, T, B),
                               graphCurvature(H, g, B, B)};
        }
    } else if (t.kind == "mesh") {
        m.curvatures = curvaturesFromNormals(m);
    } else {
        m.curvatures.assign(m.positions.size(), glm::vec3(0));
    }
    return m;
}

Mesh withApron(const Mesh& proxy, const Terrain& t, float tileSize, float width) {
    Mesh out = proxy;
    if (t.kind == "mesh" || !(width > 0)) return out;
    const int nx = t.resolution[0], ny = t.resolution[1];
    auto at = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
    // A copy of vertex v moved `width` outward horizontally, along the
    // surface's tangent plane (a plane: in it), keeping its frame and
    // curvature; tile coordinates continue.
    auto moved = [&](std::uint32_t v, glm::vec2 outward) {
        const glm::vec3 n = proxy.normals[v], o(outward, 0.0f);
        glm::vec3 d = o - n * glm::dot(n, o);
        const float horizontal = glm::length(glm::vec2(d));
        d *= width / horizontal;
        const glm::vec3 q = proxy.positions[v] + d;
        out.positions.push_back(q);
        out.normals.push_back(n);
        out.tangents.push_back(proxy.tangents[v]);
        out.uvs.push_back(proxy.uvs[v] + glm::vec2(d) / tileSize);  // the proxy's own (the soil's)
        out.curvatures.push_back(proxy.curvatures[v]);
        return std::uint32_t(out.positions.size() - 1);
    };
    // One side: the boundary vertices in order and their copies, a quad per
    // edge, wound as the grid's (counter-clockwise seen from above).
    auto side = [&](std::vector<std::uint32_t> edge, glm::vec2 outward, bool flip) {
        std::vector<std::uint32_t> far;
        for (std::uint32_t v : edge) far.push_back(moved(v, outward));
        for (std::size_t k = 0; k + 1 < edge.size(); ++k) {
            std::uint32_t a = edge[k], b = edge[k + 1], c = far[k], d = far[k + 1];
            if (flip) std::swap(a, c), std::swap(b, d);
            out.indices.insert(out.indices.end(), {a, c, d, a, d, b});
        }
        return far;
    };
    std::vector<std::uint32_t> south, north, west, east;
    for (int i = 0; i <= nx; ++i) south.push_back(at(i, 0)), north.push_back(at(i, ny));
    for (int j = 0; j <= ny; ++j) west.push_back(at(0, j)), east.push_back(at(nx, j));
    const auto s = side(south, {0, -1}, false), n = side(north, {0, 1}, true);
    const auto w = side(west, {-1, 0}, true), e = side(east, {1, 0}, false);
    // The corners: the corner vertex, its two side copies and a diagonal copy.
    auto corner = [&](std::uint32_t v, std::uint32_t a, std::uint32_t b, glm::vec2 diagonal, bool flip) {
        const std::uint32_t d = moved(v, diagonal);
        const float f = glm::length(glm::vec2(out.positions[d]) - glm::vec2(proxy.positions[v]));
        out.positions[d] =
            proxy.positions[v] + (out.positions[d] - proxy.positions[v]) * (1.41421356f * width / f);
        out.uvs[d] = proxy.uvs[v] + glm::vec2(out.positions[d] - proxy.positions[v]) / tileSize;
        if (flip) std::swap(a, b);
        out.indices.insert(out.indices.end(), {v, a, d, v, d, b});
    };
    corner(at(0, 0), w.front(), s.front(), {-1, -1}, false);
    corner(at(nx, 0), s.back(), e.front(), {1, -1}, false);
    corner(at(nx, ny), e.back(), n.back(), {1, 1}, false);
    corner(at(0, ny), n.front(), w.back(), {-1, 1}, false);
    return out;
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
