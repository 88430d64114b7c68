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

TileTracer::TileTracer(const TileMesh& mesh, bool turnedContext)
    : h_(mesh.layerHeight), period_(turnedContext ? kContextCells : 1), mesh_(mesh) {
    TURF_CHECK(mesh.reach < 0.99f, "blades reach further than one tile from their roots");
    device_ = rtcNewDevice(nullptr);
    TURF_CHECK(device_ != nullptr, "rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device_, embreeError, nullptr);
    tile_ = rtcNewScene(device_);
    // Triangulated ribbons rather than normal-oriented curves: the same blades
    // traced about 2.3x faster here (1.4 vs 0.6 Mrays/s per thread, measured
    // on a dense tile), and triangles are one-sided-agnostic with a plain Ng.
    if (!mesh.triangles.empty()) {
        RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float), mesh.vertices.size()));
        for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
            for (int c = 0; c < 3; ++c) v[3 * i + c] = mesh.vertices[i][c];
        auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
            g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.triangles.size()));
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
            for (int c = 0; c < 3; ++c) idx[3 * i + c] = mesh.triangles[i][c];
        rtcCommitGeometry(g);
        rtcAttachGeometry(tile_, g);
        rtcReleaseGeometry(g);
    }
    rtcSetSceneBuildQuality(tile_, RTC_BUILD_QUALITY_HIGH);
    rtcCommitScene(tile_);
    turns_.assign(std::size_t(period_) * period_, 0);
    if (turnedContext)
        for (int b = 0; b < period_; ++b)
            for (int a = 0; a < period_; ++a) turns_[std::size_t(b * period_ + a)] = cellTurnOf(a, b);
    world_ = rtcNewScene(device_);
    for (int j = -kRings; j < period_ + kRings; ++j)
        for (int i = -kRings; i < period_ + kRings; ++i) {
            RTCGeometry inst = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_INSTANCE);
            rtcSetGeometryInstancedScene(inst, tile_);
            // The cell's turn as an affine map of the tile (btf/tile_turn.h):
            // its columns are the images of the axes, its origin the image of 0.
            const int turn =
                turnOfCell(((i % period_) + period_) % period_, ((j % period_) + period_) % period_);
            const glm::vec3 o = tileToCellPoint(glm::vec3(0), turn);
            const glm::vec3 ex = tileToCellDirection(glm::vec3(1, 0, 0), turn),
                            ey = tileToCellDirection(glm::vec3(0, 1, 0), turn);
            float xfm[12] = {ex.x, ex.y, 0, ey.x, ey.y, 0, 0, 0, 1, o.x + float(i), o.y + float(j), 0};
            rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
            rtcCommitGeometry(inst);
            instanceTurns_.push_back(turn);
            TURF_CHECK(rtcAttachGeometry(world_, inst) == instanceTurns_.size() - 1, "instance IDs in order");
            rtcReleaseGeometry(inst);
        }
    rtcCommitScene(world_);
}

TileTracer::~TileTracer() {
    rtcReleaseScene(world_);
    rtcReleaseScene(tile_);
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
                    // Embree's Ng is the tile's (object space): turned into the cell's.
                    glm::vec3 n = glm::normalize(glm::vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z));
                    if (period_ > 1) n = tileToCellDirection(n, instanceTurns_[rh.hit.instID[0]]);
                    // Face-forward: blades are two-sided.
                    h.normal = glm::dot(n, d) > 0 ? -n : n;
                    h.blade = mesh_.triangleBlade[rh.hit.primID];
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
