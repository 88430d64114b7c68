#include "btf/direction_textures.h"

#include "base/error.h"
#include "btf/shader_cpu.h"

namespace turf {

DirectionTextures packDirectionSet(const DirectionSet& s) {
    DirectionTextures t;
    TURF_CHECK(t.width == shader::TOPOLOGY_WIDTH, "packer and shader disagree on the width");
    std::vector<std::array<std::int32_t, 4>> e;
    const int triOffset = 2;
    const int hullOffset = triOffset + int(s.triangles.size());
    const int cellOffset = hullOffset + int(s.hull.size());
    const int listOffset = cellOffset + int(s.grid.cells.size());
    e.push_back({int(s.triangles.size()), int(s.hull.size()), s.grid.size, 0});
    e.push_back({triOffset, hullOffset, cellOffset, listOffset});
    for (auto tri : s.triangles) e.push_back({tri[0], tri[1], tri[2], 0});
    for (auto v : s.hull) e.push_back({v, 0, 0, 0});
    for (auto c : s.grid.cells) e.push_back({c[0], c[1], 0, 0});
    for (auto id : s.grid.list) e.push_back({id, 0, 0, 0});
    t.topologyRows = int((e.size() + t.width - 1) / t.width);
    t.topology.assign(std::size_t(t.topologyRows) * t.width * 4, 0);
    for (std::size_t i = 0; i < e.size(); ++i)
        for (int c = 0; c < 4; ++c) t.topology[i * 4 + c] = e[i][c];
    t.pointRows = int((s.points.size() + t.width - 1) / t.width);
    t.points.assign(std::size_t(t.pointRows) * t.width * 4, 0.0f);
    for (std::size_t i = 0; i < s.points.size(); ++i) {
        t.points[i * 4 + 0] = s.points[i].x;
        t.points[i * 4 + 1] = s.points[i].y;
    }
    return t;
}

DirectionSample directionWeights(const DirectionTextures& tex, glm::vec3 d) {
    shader::DirectionWeights w = shader::directionWeights(d, tex.topologySampler(), tex.pointSampler());
    return {{w.ids.x, w.ids.y, w.ids.z}, {w.w.x, w.w.y, w.w.z}};
}

}  // namespace turf
