// `turf parity` (docs/design.md §4): the oracle against the GL back end at two
// levels — fragment replay (bit for bit, ULP histogram) and the whole
// pipeline (coverage, colour, depth; every differing pixel classified).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "base/ulp.h"

#include "scene/frame.h"

namespace turf {

struct ParityReport {
    // Fragment replay.
    std::uint64_t replayPixels = 0, replayDiffering = 0;
    std::uint32_t replayMaxUlp = 0;
    int replayMaxSrgb8 = 0, replayP999Srgb8 = 0;  // colour, in 8-bit sRGB levels
    // The differing fragments replayed again, each alone in a 2x2 quad, and
    // those that are the oracle's bits then: changed by their neighbours.
    std::uint64_t replayAloneChecked = 0, replayAloneIdentical = 0;
    // Fractional coverage: pass 2's stage on the same fragments (the replay
    // above runs pass 1's; the capture holds each pixel's drawn fragment).
    std::uint64_t replayPass2Pixels = 0, replayPass2Kept = 0,
                  replayPass2Differing = 0;  // kept: pass 2 draws it
    std::uint32_t replayPass2MaxUlp = 0;
    std::uint64_t replayPass2AloneChecked = 0, replayPass2AloneIdentical = 0;
    // Replay of every step (raster::grassStepValues) on every stepStride-th
    // fragment: the fragments whose every value is the oracle's bits; per
    // step name (raster::kGrassSteps), the fragments whose first differing
    // value is that step's, and each step's largest difference in ULP.
    std::uint64_t stepFragments = 0, stepsSame = 0;
    std::uint32_t stepStride = 1;
    std::map<std::string, std::uint64_t> stepFirstDivergence;
    std::map<std::string, std::uint32_t> stepMaxUlp;
    std::vector<std::uint32_t> stepValueMaxUlp;  // per value of raster::grassStepValues
    // The precision verdict of each fragment whose steps differ
    // (raster/interval_grass.h): every difference within what GLSL allows,
    // some outside it, or no verdict; and per value, the fragments where it
    // lies outside.
    std::uint64_t stepWithinGlsl = 0, stepOutsideGlsl = 0, stepNoVerdict = 0;
    std::vector<std::uint64_t> stepValueOutside;
    std::array<std::uint64_t, 6> replayUlpHistogram{};  // 0, 1, 2-3, 4-15, 16-255, >= 256
    // Whole pipeline.
    std::uint64_t pixels = 0, coverageDiffering = 0, colorDiffering = 0, depthDiffering = 0;
    // Pixels the oracle covered, and those of them whose triangle llvmpipe
    // does not clip: where bits are promised and compared (docs/design.md §4.2).
    std::uint64_t coveredPixels = 0, comparedPixels = 0;
    std::uint64_t differingClipped = 0, differingEdge = 0, differingOther = 0;
    double maxColorError = 0, p999ColorError = 0, maxDepthError = 0;
    // The verdict of every differing pixel (lab/pixel_verdict.h), on GL's own
    // inputs: within the rules by interpolation or by GLSL's precision of the
    // stage; outside; without a verdict by reason. The first outside pixel.
    bool hasVerdict = false;   // one sample per pixel, a pipeline run
    std::string noVerdictWhy;  // without the verdict: why (supersampled)
    std::uint64_t verdictDiffering = 0, verdictInterpolation = 0, verdictStage = 0, verdictOutside = 0;
    std::uint64_t verdictCoverage = 0;         // within: grass on one side only, at a grass edge
    std::uint64_t verdictOutsideCoverage = 0;  // of verdictOutside: the same with no grass edge near
    std::uint64_t verdictNoCoverageRule = 0, verdictDepthOrder = 0, verdictOccluder = 0,
                  verdictStageUnknown = 0;
    std::uint64_t verdictSilhouette = 0, verdictUnexplained = 0;
    std::uint64_t captureUnlikeRender = 0;  // capture pass colour floats unlike the render's (should be 0)
    int firstOutsideX = -1, firstOutsideY = -1, subpixelBits = 0;
    std::string firstOutsideWhat;
    double firstOutsideBy = 0, verdictMs = 0;
    double verdictAllMs = 0;  // capture pass + judging (+ on llvmpipe the render's default)
    // On llvmpipe: what `turf render` gives by default (the guard band)
    // against llvmpipe, judged pixel by pixel the same way.
    bool hasRenderDefault = false;
    std::uint64_t renderDefaultDiffering = 0, renderDefaultWithin = 0, renderDefaultOutside = 0,
                  renderDefaultNone = 0;
    // Of renderDefaultNone: grass on one side only, off any proxy edge,
    // where a silhouette's test decided (the discard's half, or pass 2's
    // partial share) on inputs the two clippers interpolate apart; no rule
    // here judges a keep that flips within the interpolation allowance.
    std::uint64_t renderDefaultSilhouette = 0;
    std::uint64_t verdictNone() const {
        return verdictNoCoverageRule + verdictDepthOrder + verdictSilhouette + verdictUnexplained +
               verdictOccluder + verdictStageUnknown;
    }
    std::string renderer;
    std::string context;  // how the GL context was made (GlContext::description)
    std::string clipper;  // the oracle's clipping: "llvmpipe" or "guard band"
    double cpuMs = 0, glMs = 0;
    bool hasPipeline = true;  // false for a kit's comparison: replay only
    nlohmann::json toJson() const;
    std::string summary() const;         // one line
    std::string reportMarkdown() const;  // report.md: the verdict in words
    bool passes() const;                 // the verdict `turf parity` exits by (0 pass, 2 fail)
};

// How the oracle clips for the whole-pipeline comparison: Auto is
// llvmpipe's clipper when the GL renderer is llvmpipe (every pixel then
// compared to the bit), a GPU's guard band otherwise.
enum class ParityClipper { Auto, GuardBand, Llvmpipe };

// Runs both levels; writes heat-maps (replay_ulp.png, pipeline_diff.png)
// and summary.json into `dir` when it is not empty.
ParityReport runParity(const Frame& frame, const std::filesystem::path& dir,
                       ParityClipper clipper = ParityClipper::Auto);

// `turf parity SCENE --kit DIR`: the oracle's side of fragment replay as a
// portable kit (gpu/replay_kit.h) with `runner` (turf-replay) copied in;
// needs no GL. Returns the number of grass fragments in it.
// `scene` is the scene's text and the folder its paths are relative to:
// `--compare` prepares the oracle's frame from them again.
struct KitScene {
    std::string json;
    std::filesystem::path base;
};
std::uint64_t writeParityKit(const Frame& frame, const std::filesystem::path& dir,
                             const std::filesystem::path& runner, const nlohmann::json& about,
                             const KitScene& scene);

// `turf parity --compare DIR`: turf-replay's outputs in DIR/gpu against the
// kit's oracle; writes replay_ulp.png and summary.json into `out`.
ParityReport compareParityKit(const std::filesystem::path& kitDir, const std::filesystem::path& out);

}  // namespace turf
