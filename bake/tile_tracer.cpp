#include "bake/tile_tracer.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <glm/geometric.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "base/error.h"
#include "base/keyed_random.h"
#include "btf/tile_turn.h"

namespace turf {

namespace {

void embreeError(void*, RTCError code, const char* str) {
    // Fail fast (docs/style.md §9): an Embree error is a bug in turf.
    invariantFailed("embree", __FILE__, __LINE__,
                    "error " + std::to_string(int(code)) + ": " + (str ? str : ""));
}

constexpr int kRings = 2;  // instances from -2 to +2 tiles: 1 tile of travel + blade reach

}  // namespace

std::vector<CellTiling> balancedCells(int n) {
    TURF_CHECK(n == 8, "the turned context is 8 x 8 cells: 8 turns and 8 shift steps each");
    // Every turn 8 times and every shift step of u and of v 8 times (k's
    // three octal digits, v's mixed so that no two of the three repeat
    // together), placed by a fixed shuffle so that neighbours are unrelated.
    std::vector<CellTiling> cells(64);
    std::vector<int> order(64);
    for (int k = 0; k < 64; ++k) order[std::size_t(k)] = k;
    KeyedRandom shuffle(0xa11a9e, 1);
    for (int k = 63; k > 0; --k)
        std::swap(order[std::size_t(k)], order[std::size_t(int(shuffle.next() * float(k + 1)) % (k + 1))]);
    for (int k = 0; k < 64; ++k) {
        const int turn = k & 7, u = k >> 3, v = (turn + 3 * u) & 7;
        cells[std::size_t(order[std::size_t(k)])] = CellTiling{turn, glm::vec2(float(u), float(v)) * 0.125f};
    }
    return cells;
}

TileTracer::TileTracer(const TileMesh& mesh, bool turnedContext)
    : h_(mesh.layerHeight), period_(turnedContext ? kContextCells : 1), mesh_(mesh) {
    TURF_CHECK(mesh.reach < 0.99f, "blades reach further than one tile from their roots");
    device_ = rtcNewDevice(nullptr);
    TURF_CHECK(device_ != nullptr, "rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
    // Triangulated ribbons rather than normal-oriented curves: the same blades
    // traced about 2.3x faster here (1.4 vs 0.6 Mrays/s per thread, measured
    // on a dense tile), and triangles are one-sided-agnostic with a plain Ng.
    world_ = rtcNewScene(device_);
    if (!turnedContext) {
        tile_ = rtcNewScene(device_);
        attachTriangles(tile_, mesh.vertices, mesh.triangles);
        rtcSetSceneBuildQuality(tile_, RTC_BUILD_QUALITY_HIGH);
        rtcCommitScene(tile_);
        for (int j = -kRings; j <= kRings; ++j)
            for (int i = -kRings; i <= kRings; ++i) attachInstance(world_, tile_, float(i), float(j));
    } else {
        // The turned context: its cells' blades placed one by one (a cell's
        // shift wraps blades around, which no instance transform does), the
        // arrangement instanced 3 x 3 so that the ring of two cells around it
        // is there for any ray of one chunk.
        cells_ = balancedCells(period_);
        arrangement_ = rtcNewScene(device_);
        std::vector<glm::vec3> vertices;
        std::vector<std::array<unsigned, 3>> triangles;
        const std::vector<BladeRange> ranges = bladeRanges(mesh);
        for (int b = 0; b < period_; ++b)
            for (int a = 0; a < period_; ++a) {
                const CellTiling& cell = cellAt(a, b);
                for (std::size_t k = 0; k < mesh.blades.size(); ++k) {
                    const BladeRange& r = ranges[k];
                    if (r.triangles == 0) continue;
                    const glm::vec2 offset = cell.bladeOffset(mesh.blades[k].root);
                    const unsigned base = unsigned(vertices.size());
                    for (unsigned v = r.firstVertex; v <= r.lastVertex; ++v)
                        vertices.push_back(cell.inCell(mesh.vertices[v], offset) +
                                           glm::vec3(float(a), float(b), 0));
                    for (unsigned t = r.firstTriangle; t < r.firstTriangle + r.triangles; ++t) {
                        std::array<unsigned, 3> tri = mesh.triangles[t];
                        for (unsigned& v : tri) v = v - r.firstVertex + base;
                        triangles.push_back(tri);
                        arrangementBlade_.push_back(mesh.triangleBlade[t]);
                    }
                }
            }
        attachTriangles(arrangement_, vertices, triangles);
        rtcSetSceneBuildQuality(arrangement_, RTC_BUILD_QUALITY_HIGH);
        rtcCommitScene(arrangement_);
        for (int j = -1; j <= 1; ++j)
            for (int i = -1; i <= 1; ++i)
                attachInstance(world_, arrangement_, float(i * period_), float(j * period_));
    }
    rtcCommitScene(world_);
}

void TileTracer::attachInstance(RTCScene to, RTCScene scene, float x, float y) {
    RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, scene);
    float xfm[12] = {1, 0, 0, 0, 1, 0, 0, 0, 1, x, y, 0};
    rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(inst);
    rtcAttachGeometry(to, inst);
    rtcReleaseGeometry(inst);
}

void TileTracer::attachTriangles(RTCScene to, const std::vector<glm::vec3>& vertices,
                                 const std::vector<std::array<unsigned, 3>>& triangles) {
    if (triangles.empty()) return;
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                          3 * sizeof(float), vertices.size()));
    for (std::size_t i = 0; i < vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) v[3 * i + c] = vertices[i][c];
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                               3 * sizeof(unsigned), triangles.size()));
    for (std::size_t i = 0; i < triangles.size(); ++i)
        for (int c = 0; c < 3; ++c) idx[3 * i + c] = triangles[i][c];
    rtcCommitGeometry(g);
    rtcAttachGeometry(to, g);
    rtcReleaseGeometry(g);
}

TileTracer::~TileTracer() {
    rtcReleaseScene(world_);
    if (arrangement_) rtcReleaseScene(arrangement_);
    if (tile_) rtcReleaseScene(tile_);
    rtcReleaseDevice(device_);
}

// Into the home tile, or the turned context's arrangement.
void TileTracer::wrap(glm::vec3& q) const {
    if (period_ == 1) {
        q.x -= std::floor(q.x);
        q.y -= std::floor(q.y);
        return;
    }
    const float n = float(period_);
    q.x -= n * std::floor(q.x / n);
    q.y -= n * std::floor(q.y / n);
}

template <bool AnyHit>
SlabHit TileTracer::trace(glm::vec3 o, glm::vec3 d, float tnear, float maxTravel) const {
    const float inf = std::numeric_limits<float>::infinity();
    float tSoil = d.z < 0 ? -o.z / d.z : inf;
    float tTop = d.z > 0 ? (h_ - o.z) / d.z : inf;
    float tEnd = std::min({tSoil, tTop, maxTravel});
    float horizontal = std::sqrt(d.x * d.x + d.y * d.y);
    float chunk = horizontal > 0 ? 1.0f / horizontal : inf;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    float t0 = 0;
    // A ray near the horizontal can take many chunks; the travel limit and
    // the layer's top bound them.
    for (int iter = 0; iter < 100000 && t0 < tEnd; ++iter) {
        float t1 = std::min(t0 + chunk, tEnd);
        glm::vec3 q = o + d * t0;
        wrap(q);
        float near = iter == 0 ? tnear : 0.0f;
        if (near < t1 - t0) {
            if constexpr (AnyHit) {
                RTCRay r{};
                r.org_x = q.x, r.org_y = q.y, r.org_z = q.z;
                r.dir_x = d.x, r.dir_y = d.y, r.dir_z = d.z;
                r.tnear = near;
                r.tfar = t1 - t0;
                r.mask = 0xFFFFFFFFu;  // Debian's Embree is built with ray masks
                rtcOccluded1(world_, &ctx, &r);
                if (r.tfar == -inf) return SlabHit{SlabHit::Blade, t0, q, {}, 0};
            } else {
                RTCRayHit rh{};
                rh.ray.org_x = q.x, rh.ray.org_y = q.y, rh.ray.org_z = q.z;
                rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
                rh.ray.tnear = near;
                rh.ray.tfar = t1 - t0;
                rh.ray.mask = 0xFFFFFFFFu;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(world_, &ctx, &rh);
                if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
                    SlabHit h;
                    h.kind = SlabHit::Blade;
                    h.t = t0 + rh.ray.tfar;
                    h.position = q + d * rh.ray.tfar;
                    // Embree's Ng is in object space: instances here only translate.
                    glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
                    // Face-forward: blades are two-sided.
                    h.normal = glm::dot(n, d) > 0 ? -n : n;
                    h.blade =
                        period_ == 1 ? mesh_.triangleBlade[rh.hit.primID] : arrangementBlade_[rh.hit.primID];
                    return h;
                }
            }
        }
        t0 = t1;
    }
    SlabHit h;
    if (tEnd == tSoil && tSoil <= maxTravel) {
        h.kind = SlabHit::Soil;
        h.t = tSoil;
        h.position = o + d * tSoil;
        wrap(h.position);
        h.position.z = 0;
        h.normal = {0, 0, 1};
    } else if (tEnd == tTop && tTop <= maxTravel) {
        h.kind = SlabHit::Sky;
        h.t = tTop;
    } else {
        h.kind = SlabHit::Limit;
        h.t = maxTravel;
    }
    return h;
}

double TileTracer::barePrimaryRaysPerSecond(std::size_t count, glm::vec3 d) const {
    std::atomic<std::uint64_t> hits{0};
    auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 4096),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          RTCIntersectContext ctx;
                          rtcInitIntersectContext(&ctx);
                          KeyedRandom rng(0xbe7c4, r.begin());
                          std::uint64_t n = 0;
                          for (std::size_t i = r.begin(); i < r.end(); ++i) {
                              RTCRayHit rh{};
                              rh.ray.org_x = rng.next(), rh.ray.org_y = rng.next(), rh.ray.org_z = h_;
                              rh.ray.dir_x = d.x, rh.ray.dir_y = d.y, rh.ray.dir_z = d.z;
                              rh.ray.tfar = std::numeric_limits<float>::infinity();
                              rh.ray.mask = 0xFFFFFFFFu;
                              rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                              rtcIntersect1(world_, &ctx, &rh);
                              n += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                          }
                          hits += n;
                      });
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return double(count) / s;
}

SlabHit TileTracer::intersect(glm::vec3 o, glm::vec3 d, float tnear, float maxTravel) const {
    return trace<false>(o, d, tnear, maxTravel);
}

bool TileTracer::occluded(glm::vec3 o, glm::vec3 d, float tnear) const {
    SlabHit h = trace<true>(o, d, tnear, std::numeric_limits<float>::infinity());
    return h.kind == SlabHit::Blade || h.kind == SlabHit::Soil;
}

}  // namespace turf
