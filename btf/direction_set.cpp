#include "btf/direction_set.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <nlohmann/json.hpp>

#include "base/error.h"
#include "base/json_reader.h"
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

DirectionSet directionSetFromJson(const nlohmann::json& j, const std::string& file,
                                  const std::string& field) {
    // Every number is checked as an integer or a finite value in range before
    // it is narrowed (base/json_reader.h); the checks after that are geometric.
    JsonReader r(j, file, field);
    DirectionSet s;
    const nlohmann::json& rings = r.list("rings", 1, 4096);
    for (std::size_t i = 0; i < rings.size(); ++i) {
        const nlohmann::json& e = r.tuple("rings", rings, i, 2, "values [theta_deg, count]");
        const std::string at = r.field(JsonReader::entry("rings", i));
        float theta = float(checkedNumber(e[0], 0, 90, file, at + "[0]"));
        int count = int(checkedInteger(e[1], 1, 4096, file, at + "[1]"));
        s.rings.push_back({theta, count});
    }
    // Components of unit vectors; the length is checked below.
    auto dirs = r.numberTuples<3>("directions", -2.0, 2.0, 3, 4096);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
        const glm::vec3 d{float(dirs[i][0]), float(dirs[i][1]), float(dirs[i][2])};
        float len = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
        if (!std::isfinite(len) || std::abs(len - 1.0f) > 1e-4f || d.z < 0)
            throw InputError(file, field + ".directions[" + std::to_string(i) + "]",
                             "is not a unit vector on the upper hemisphere");
        s.directions.push_back(d);
        s.points.push_back(paraboloidPoint(d));
    }
    const int n = s.size();
    // A triangulation of n points has at most 2n - 5 triangles.
    s.triangles = r.integerTuples<3>("triangles", 0, n - 1, 1, std::size_t(2 * n));
    s.hull = r.integerList("hull", 0, n - 1, 3, std::size_t(n));
    JsonReader g = r.object("grid");
    s.grid.size = g.requiredInteger("size", 1, 256);
    const std::size_t cells = std::size_t(s.grid.size) * std::size_t(s.grid.size);
    s.grid.cells = g.integerTuples<2>("cells", 0, std::numeric_limits<std::int32_t>::max(), cells, cells);
    s.grid.list = g.integerList("list", 0, int(s.triangles.size()) - 1, 0, std::size_t(1) << 24);
    g.finish();
    r.finish();

    double area = 0;
    for (std::size_t t = 0; t < s.triangles.size(); ++t) {
        double o = orient(glm::dvec2(s.points[s.triangles[t][0]]), glm::dvec2(s.points[s.triangles[t][1]]),
                          glm::dvec2(s.points[s.triangles[t][2]]));
        if (!(o > 0))
            throw InputError(file, field + ".triangles[" + std::to_string(t) + "]",
                             "is degenerate or clockwise");
        area += o * 0.5;
    }
    double hullArea = 0;
    for (std::size_t k = 0; k < s.hull.size(); ++k) {
        int a = s.hull[k], b = s.hull[(k + 1) % s.hull.size()];
        hullArea += 0.5 * (double(s.points[a].x) * double(s.points[b].y) -
                           double(s.points[b].x) * double(s.points[a].y));
    }
    if (std::abs(area - hullArea) > 1e-6 * std::max(1e-3, hullArea))
        throw InputError(file, field + ".triangles", "do not cover the hull exactly");
    for (std::size_t i = 0; i < s.grid.cells.size(); ++i) {
        auto c = s.grid.cells[i];
        if (std::size_t(c[0]) + std::size_t(c[1]) > s.grid.list.size())
            throw InputError(file, field + ".grid.cells[" + std::to_string(i) + "]",
                             "range outside grid.list");
    }
    return s;
}

}  // namespace turf
