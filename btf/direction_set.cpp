#include "btf/direction_set.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "btf/shader_cpu.h"

namespace turf {

std::vector<DirectionRing> bonnViewRings() {
    return {{0, 1}, {15, 6}, {30, 12}, {45, 18}, {60, 20}, {75, 24}};
}

std::vector<DirectionRing> defaultLightRings() {
    return {{0, 1}, {25, 4}, {50, 8}, {75, 8}};
}

glm::vec2 paraboloidPoint(glm::vec3 d) {
    return shader::paraboloidPoint(d);
}

namespace {

using Tri = std::array<std::int32_t, 3>;

double orient(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// > 0 when d lies strictly inside the circumcircle of the ccw triangle abc.
double inCircle(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c, const glm::dvec2& d) {
    double adx = a.x - d.x, ady = a.y - d.y;
    double bdx = b.x - d.x, bdy = b.y - d.y;
    double cdx = c.x - d.x, cdy = c.y - d.y;
    double ad = adx * adx + ady * ady, bd = bdx * bdx + bdy * bdy, cd = cdx * cdx + cdy * cdy;
    return adx * (bdy * cd - bd * cdy) - ady * (bdx * cd - bd * cdx) + ad * (bdx * cdy - bdy * cdx);
}

}  // namespace

std::vector<Tri> delaunay(const std::vector<glm::vec2>& pts) {
    const int n = int(pts.size());
    std::vector<glm::dvec2> p(pts.begin(), pts.end());
    if (n < 3) return {};
    // A super-triangle far outside the unit disk; its vertices are n, n+1, n+2.
    const double big = 1.0e4;
    p.push_back({-big, -big});
    p.push_back({big, -big});
    p.push_back({0.0, big});
    std::vector<Tri> tris{{n, n + 1, n + 2}};
    const double eps = 1e-12;
    for (int i = 0; i < n; ++i) {
        std::vector<Tri> keep;
        std::map<std::pair<int, int>, int> edgeUse;  // directed edges of the cavity
        std::vector<std::pair<int, int>> edges;
        for (const Tri& t : tris) {
            if (inCircle(p[t[0]], p[t[1]], p[t[2]], p[i]) > eps) {
                for (int e = 0; e < 3; ++e) {
                    int a = t[e], b = t[(e + 1) % 3];
                    edges.push_back({a, b});
                    edgeUse[{std::min(a, b), std::max(a, b)}]++;
                }
            } else {
                keep.push_back(t);
            }
        }
        for (auto [a, b] : edges)
            if (edgeUse[{std::min(a, b), std::max(a, b)}] == 1) keep.push_back({a, b, i});
        tris = std::move(keep);
    }
    std::vector<Tri> out;
    for (const Tri& t : tris)
        if (t[0] < n && t[1] < n && t[2] < n) out.push_back(t);
    // Canonical order: smallest index first (rotation keeps orientation), then sorted.
    for (Tri& t : out) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<std::int32_t> convexHull(const std::vector<glm::vec2>& pts) {
    const int n = int(pts.size());
    std::vector<int> idx(n);
    for (int i = 0; i < n; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](int a, int b) {
        return pts[a].x < pts[b].x || (pts[a].x == pts[b].x && pts[a].y < pts[b].y);
    });
    std::vector<int> h(2 * n);
    int k = 0;
    auto cw = [&](int a, int b, int c) {
        return orient(glm::dvec2(pts[a]), glm::dvec2(pts[b]), glm::dvec2(pts[c])) <= 0;
    };
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && cw(h[k - 2], h[k - 1], idx[i])) --k;
        h[k++] = idx[i];
    }
    for (int i = n - 2, t = k + 1; i >= 0; --i) {
        while (k >= t && cw(h[k - 2], h[k - 1], idx[i])) --k;
        h[k++] = idx[i];
    }
    h.resize(std::max(k - 1, 0));
    return {h.begin(), h.end()};
}

LookupGrid buildLookupGrid(const std::vector<glm::vec2>& pts, const std::vector<Tri>& tris, int size) {
    LookupGrid g;
    g.size = size;
    g.cells.resize(std::size_t(size) * size);
    const double cell = 2.0 / size, pad = 1e-4;
    for (int cy = 0; cy < size; ++cy)
        for (int cx = 0; cx < size; ++cx) {
            double x0 = -1.0 + cx * cell - pad, x1 = -1.0 + (cx + 1) * cell + pad;
            double y0 = -1.0 + cy * cell - pad, y1 = -1.0 + (cy + 1) * cell + pad;
            // Edge cells also own everything beyond the grid, as the clamp in
            // the shader does.
            if (cx == 0) x0 = -1e30;
            if (cy == 0) y0 = -1e30;
            if (cx == size - 1) x1 = 1e30;
            if (cy == size - 1) y1 = 1e30;
            auto& c = g.cells[std::size_t(cy) * size + cx];
            c[0] = std::int32_t(g.list.size());
            for (int t = 0; t < int(tris.size()); ++t) {
                double bx0 = 1e30, bx1 = -1e30, by0 = 1e30, by1 = -1e30;
                for (int v : tris[t]) {
                    bx0 = std::min(bx0, double(pts[v].x));
                    bx1 = std::max(bx1, double(pts[v].x));
                    by0 = std::min(by0, double(pts[v].y));
                    by1 = std::max(by1, double(pts[v].y));
                }
                if (bx1 >= x0 && bx0 <= x1 && by1 >= y0 && by0 <= y1) g.list.push_back(t);
            }
            c[1] = std::int32_t(g.list.size()) - c[0];
        }
    return g;
}

DirectionSet makeDirectionSet(const std::vector<DirectionRing>& rings, int gridSize) {
    DirectionSet s;
    s.rings = rings;
    for (const DirectionRing& r : rings) {
        double theta = double(r.thetaDeg) * std::numbers::pi / 180.0;
        for (int k = 0; k < r.count; ++k) {
            double phi = 2.0 * std::numbers::pi * k / r.count;
            glm::dvec3 d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
            if (r.thetaDeg == 0) d = {0, 0, 1};
            s.directions.push_back(glm::vec3(d));
        }
    }
    for (glm::vec3 d : s.directions) s.points.push_back(paraboloidPoint(d));
    s.triangles = delaunay(s.points);
    s.hull = convexHull(s.points);
    s.grid = buildLookupGrid(s.points, s.triangles, gridSize);
    return s;
}

nlohmann::json toJson(const DirectionSet& s) {
    nlohmann::json j;
    for (const DirectionRing& r : s.rings) j["rings"].push_back({r.thetaDeg, r.count});
    for (glm::vec3 d : s.directions) j["directions"].push_back({d.x, d.y, d.z});
    j["triangles"] = s.triangles;
    j["hull"] = s.hull;
    j["grid"]["size"] = s.grid.size;
    j["grid"]["cells"] = s.grid.cells;
    j["grid"]["list"] = s.grid.list;
    return j;
}

namespace {

template <class T>
T jsonGet(const nlohmann::json& j, const char* key, const std::string& file, const std::string& field) {
    if (!j.is_object() || !j.contains(key)) throw InputError(file, field + "." + key, "missing");
    try {
        return j.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
        throw InputError(file, field + "." + key, "has the wrong type");
    }
}

}  // namespace

DirectionSet directionSetFromJson(const nlohmann::json& j, const std::string& file,
                                  const std::string& field) {
    DirectionSet s;
    auto rings = jsonGet<std::vector<std::pair<float, int>>>(j, "rings", file, field);
    for (auto [t, c] : rings) s.rings.push_back({t, c});
    auto dirs = jsonGet<std::vector<std::array<float, 3>>>(j, "directions", file, field);
    if (dirs.size() < 3 || dirs.size() > 4096)
        throw InputError(file, field + ".directions",
                         "needs 3 to 4096 directions, has " + std::to_string(dirs.size()));
    for (std::size_t i = 0; i < dirs.size(); ++i) {
        glm::vec3 d(dirs[i][0], dirs[i][1], dirs[i][2]);
        float len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
        if (!std::isfinite(len) || std::abs(len - 1.0f) > 1e-4f || d.z < 0)
            throw InputError(file, field + ".directions[" + std::to_string(i) + "]",
                             "is not a unit vector on the upper hemisphere");
        s.directions.push_back(d);
        s.points.push_back(paraboloidPoint(d));
    }
    const int n = s.size();
    s.triangles = jsonGet<std::vector<Tri>>(j, "triangles", file, field);
    s.hull = jsonGet<std::vector<std::int32_t>>(j, "hull", file, field);
    const nlohmann::json& gj = j.contains("grid") ? j["grid"] : nlohmann::json();
    s.grid.size = jsonGet<int>(gj, "size", file, field + ".grid");
    s.grid.cells = jsonGet<std::vector<std::array<std::int32_t, 2>>>(gj, "cells", file, field + ".grid");
    s.grid.list = jsonGet<std::vector<std::int32_t>>(gj, "list", file, field + ".grid");

    double area = 0;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
        for (int v : s.triangles[t])
            if (v < 0 || v >= n)
                throw InputError(file, field + ".triangles[" + std::to_string(t) + "]",
                                 "vertex index " + std::to_string(v) + " out of range");
        double o = orient(glm::dvec2(s.points[s.triangles[t][0]]), glm::dvec2(s.points[s.triangles[t][1]]),
                          glm::dvec2(s.points[s.triangles[t][2]]));
        if (!(o > 0))
            throw InputError(file, field + ".triangles[" + std::to_string(t) + "]",
                             "is degenerate or clockwise");
        area += o * 0.5;
    }
    if (s.hull.size() < 3) throw InputError(file, field + ".hull", "needs at least 3 vertices");
    double hullArea = 0;
    for (std::size_t k = 0; k < s.hull.size(); ++k) {
        int a = s.hull[k], b = s.hull[(k + 1) % s.hull.size()];
        if (a < 0 || a >= n || b < 0 || b >= n)
            throw InputError(file, field + ".hull", "vertex index out of range");
        hullArea += 0.5 * (double(s.points[a].x) * double(s.points[b].y) -
                           double(s.points[b].x) * double(s.points[a].y));
    }
    if (std::abs(area - hullArea) > 1e-6 * std::max(1e-3, hullArea))
        throw InputError(file, field + ".triangles", "do not cover the hull exactly");
    if (s.grid.size < 1 || s.grid.size > 256 || s.grid.cells.size() != std::size_t(s.grid.size) * s.grid.size)
        throw InputError(file, field + ".grid.cells", "size does not match grid.size");
    for (auto c : s.grid.cells)
        if (c[0] < 0 || c[1] < 0 || std::size_t(c[0]) + c[1] > s.grid.list.size())
            throw InputError(file, field + ".grid.cells", "range outside grid.list");
    for (auto t : s.grid.list)
        if (t < 0 || std::size_t(t) >= s.triangles.size())
            throw InputError(file, field + ".grid.list", "triangle id out of range");
    return s;
}

}  // namespace turf
