// BTF acquisition (paper §3.1, docs/design.md §1.2): for one view direction, the
// images under every light direction and the view's depth map, rendered by a
// small path tracer over the real blade geometry. The primary hit and the
// whole path of a (texel, view, sample) serve all lights: only the next-event
// estimate toward each light differs.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "bake/bake_config.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"

namespace turf {

struct ViewImages {
    std::vector<float> rgb;    // lights x texels x 3, linear
    std::vector<float> depth;  // texels; -1 where nothing is met within the travel limit
    std::vector<float> sky;    // texels x 3, linear: the sky's part alone (no direct sun)
};

class Acquisition {
public:
    Acquisition(const BakeConfig& config, const TileMesh& mesh, const DirectionSet& views,
                const DirectionSet& lights);
    // Renders view `v` (texels in parallel; bits independent of thread count).
    ViewImages renderView(int v);
    std::uint64_t raysTraced() const { return rays_.load(); }

private:
    void radianceSample(int texel, int view, int sample, glm::vec3 viewDir, float* perLight, float* skyOnly,
                        std::uint64_t& rays) const;
    float centreDepth(glm::vec3 o, glm::vec3 viewDir, float limit, std::uint64_t& rays) const;

    const BakeConfig& c_;
    const TileMesh& mesh_;
    const DirectionSet& views_;
    const DirectionSet& lights_;
    TileTracer tracer_;
    std::atomic<std::uint64_t> rays_{0};
};

}  // namespace turf
