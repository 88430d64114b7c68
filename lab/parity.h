// `turf parity` (docs/design.md §4): the oracle against the GL back end at two
// levels — fragment replay (bit for bit, ULP histogram) and the whole
// pipeline (coverage, colour, depth; every differing pixel classified).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "scene/frame.h"

namespace turf {

struct ParityReport {
    // Fragment replay.
    std::uint64_t replayPixels = 0, replayDiffering = 0;
    std::uint32_t replayMaxUlp = 0;
    std::array<std::uint64_t, 6> replayUlpHistogram{};  // 0, 1, 2-3, 4-15, 16-255, >= 256
    // Whole pipeline.
    std::uint64_t pixels = 0, coverageDiffering = 0, colorDiffering = 0, depthDiffering = 0;
    // Pixels the oracle covered, and those of them whose triangle llvmpipe
    // does not clip: where bits are promised and compared (docs/design.md §4.2).
    std::uint64_t coveredPixels = 0, comparedPixels = 0;
    std::uint64_t differingClipped = 0, differingEdge = 0, differingOther = 0;
    double maxColorError = 0, p999ColorError = 0, maxDepthError = 0;
    std::string renderer;
    std::string context;  // how the GL context was made (GlContext::description)
    double cpuMs = 0, glMs = 0;
    nlohmann::json toJson() const;
    std::string summary() const;  // one line
};

// Runs both levels; writes heat-maps (replay_ulp.png, pipeline_diff.png)
// and summary.json into `dir` when it is not empty.
ParityReport runParity(const Frame& frame, const std::filesystem::path& dir);

// Distance in units in the last place between two floats (0 for equal bits,
// for +0/-0, and for two NaNs).
std::uint32_t ulpDistance(float a, float b);

}  // namespace turf
