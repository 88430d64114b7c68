#include "bake/acquisition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "bake/light_path.h"
#include "bake/tile_world.h"
#include "base/interrupt.h"
#include "base/keyed_random.h"

namespace turf {

namespace {
// Keys the turned context's cell draws apart from the paths' own numbers.
constexpr std::uint64_t kCellStream = 0xce11'7a7eULL;
}  // namespace

Acquisition::Acquisition(const BakeConfig& c, const TileMesh& mesh, const DirectionSet& views,
                         const DirectionSet& lights)
    : c_(c), mesh_(mesh), views_(views), lights_(lights), tracer_(mesh, c.turnedContext) {}

// Adds, for every light, the radiance toward -d of one path; returns nothing
// else (the sum lands in perLight, 3 floats per light, and its sky part in
// skyOnly, 3 floats).
void Acquisition::radianceSample(int texel, int view, int sample, glm::vec3 viewDir, float* perLight,
                                 float* skyOnly, std::uint64_t& rays) const {
    const float h = tracer_.layerHeight();
    KeyedRandom rng(c_.seed, std::uint64_t(texel), std::uint64_t(view), std::uint64_t(sample));
    // Stratified position inside the texel.
    int nx = int(std::ceil(std::sqrt(float(c_.samplesPerTexel))));
    int sx = sample % nx, sy = sample / nx;
    int ny = (c_.samplesPerTexel + nx - 1) / nx;
    float jx = (float(sx) + rng.next()) / float(nx);
    float jy = (float(sy) + rng.next()) / float(ny);
    int x = texel % c_.width, y = texel / c_.width;
    glm::vec3 o((float(x) + jx) / float(c_.width), (float(y) + jy) / float(c_.height), h);
    // The turned context's cell of this path, from numbers of its own: the
    // path's stream is the periodic bake's.
    const CellFrame frame = CellFrame::drawn(
        tracer_,
        stratifiedCellDraw(
            KeyedRandom(c_.seed ^ kCellStream, std::uint64_t(texel), std::uint64_t(view)).next(), sample,
            c_.samplesPerTexel),
        o);
    TileWorld world{tracer_, mesh_, c_.tile, frame};
    PathHit first = world.intersect(o, -viewDir, 0.0f);
    ++rays;
    const glm::vec3 sky(c_.skyRadiance[0], c_.skyRadiance[1], c_.skyRadiance[2]);
    addPathRadiance(world, first, c_.effects, lights_.directions, sky, rng, perLight, rays, skyOnly);
}

// The depth map's texel (docs/design.md §1.2): the centre ray's distance to
// its first hit, or -1 where nothing is met within `limit`. In the turned
// context the ray is traced in every cell of the arrangement and the median
// kept (-1 counting as farther than any hit): a depth a random cell would
// give is the silhouettes' noise, and a mean is no distance any ray has.
float Acquisition::centreDepth(glm::vec3 o, glm::vec3 viewDir, float limit, std::uint64_t& rays) const {
    auto depthIn = [&](const CellFrame& frame) {
        const SlabHit hit = tracer_.intersect(frame.pointOut(o), frame.directionOut(-viewDir), 0.0f, limit);
        ++rays;
        return hit.kind == SlabHit::Blade || hit.kind == SlabHit::Soil ? hit.t : -1.0f;
    };
    const int cells = tracer_.period() * tracer_.period();
    if (cells == 1) return depthIn(CellFrame{});
    std::vector<float> d(static_cast<std::size_t>(cells));
    for (int k = 0; k < cells; ++k) {
        const float t = depthIn(CellFrame::at(tracer_, k, o));
        d[std::size_t(k)] = t < 0 ? std::numeric_limits<float>::infinity() : t;
    }
    std::nth_element(d.begin(), d.begin() + cells / 2, d.end());
    const float m = d[std::size_t(cells / 2)];
    return std::isinf(m) ? -1.0f : m;
}

ViewImages Acquisition::renderView(int v) {
    const int T = c_.width * c_.height, nL = lights_.size();
    ViewImages out;
    out.rgb.assign(std::size_t(nL) * T * 3, 0.0f);
    out.depth.assign(T, -1.0f);
    out.sky.assign(std::size_t(T) * 3, 0.0f);
    const glm::vec3 viewDir = views_.directions[v];
    const float h = tracer_.layerHeight();
    tbb::parallel_for(0, c_.height, [&](int y) {
        if (interruptRequested()) return;
        std::uint64_t rays = 0;
        std::vector<float> acc(std::size_t(nL) * 3);
        for (int x = 0; x < c_.width; ++x) {
            int texel = y * c_.width + x;
            std::fill(acc.begin(), acc.end(), 0.0f);
            float skyAcc[3] = {0, 0, 0};
            for (int s = 0; s < c_.samplesPerTexel; ++s)
                radianceSample(texel, v, s, viewDir, acc.data(), skyAcc, rays);
            float inv = 1.0f / float(c_.samplesPerTexel);
            for (int k = 0; k < 3; ++k) out.sky[std::size_t(texel) * 3 + k] = skyAcc[k] * inv;
            for (int l = 0; l < nL; ++l)
                for (int k = 0; k < 3; ++k)
                    out.rgb[(std::size_t(l) * T + texel) * 3 + k] = acc[3 * l + k] * inv;
            // Depth map: the centre ray, distance from the top plane to the
            // first hit, blade or soil (docs/design.md §1.2); the sentinel -1
            // only where nothing is met within the travel limit.
            glm::vec3 o((float(x) + 0.5f) / float(c_.width), (float(y) + 0.5f) / float(c_.height), h);
            const float limit =
                c_.depthTravelLimit > 0 ? c_.depthTravelLimit * h : std::numeric_limits<float>::infinity();
            out.depth[texel] = centreDepth(o, viewDir, limit, rays);
        }
        rays_ += rays;
    });
    return out;
}

}  // namespace turf
