// The portable replay kit (docs/parity.md): a ReplayJob, the oracle's
// outputs and the frame's pixel of each fragment as plain files in one
// folder, with turf-replay beside them. Written by `turf parity --kit`, run
// by turf-replay on any machine with a GL 4.5 driver, compared by
// `turf parity --compare`. The layout is in the kit's own README.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gpu/gl_renderer.h"
#include "gpu/replay_job.h"
#include "scene/frame.h"

namespace turf::gpu {

// A kit that cannot be read: the message names the file and the field.
struct KitError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

inline constexpr const char* kKitFormat = "turf-replay-kit";
inline constexpr int kKitVersion =
    7;  // 2: the steps carry their allowance; 3: the whole frame;
        // 4: the depth step's reach; 5: the cell step, the tiling uniform;
        // 6: the depth maps' share table, its uniform depthShareScale;
        // 7: fractional coverage: pass 2's replay, the whole frame's two passes
// The outputs of replay.frag, attachment i named kKitOutputs[i].
inline constexpr const char* kKitOutputs[] = {"color", "depth_keep"};
// Values per fragment of the steps' replay (replay_steps.frag writes
// GRASS_STEP_VALUES: shaders/interface.h kGrassStepValues).
inline constexpr int kKitStepValues = 51;

struct ReplayKit {
    ReplayJob job;
    std::uint64_t fragments = 0;  // the grid's first `fragments` pixels hold one each
    int frameWidth = 0, frameHeight = 0;
    std::vector<std::uint32_t> pixels;  // the frame pixel (y * width + x, bottom row first) of each fragment
    std::vector<std::vector<float>> oracle;  // per output: RGBA floats over the grid
    nlohmann::json about;                    // scene, turf version, how the oracle ran: for people
    // The replay of every step (replay_steps.frag) on a sample of the
    // fragments: every `stepStride`-th, `stepFragments` of them, on their
    // own grid; the same textures but u_inputs, and u_gridWidth.
    bool hasSteps = false;
    ReplayJob stepsJob;
    std::uint64_t stepFragments = 0;
    std::uint32_t stepStride = 1;
    int stepValues = 0;              // floats per fragment
    std::vector<float> oracleSteps;  // stepValues per grid pixel of stepsJob
    // The precision verdict's allowance of each step value of each of the
    // stepFragments (turf's raster/interval_grass.h): 2 per value, the ULP
    // GLSL allows below and above the oracle's value.
    std::vector<std::uint16_t> stepAllowance;
    // Fractional coverage (docs/design.md §1.4): pass 2's stage replayed on
    // the same fragments, the job's program and inputs with these uniforms
    // (coveragePass 2), and the oracle's outputs of it; else both empty.
    std::vector<ReplayUniform> pass2Uniforms;
    std::vector<std::vector<float>> oraclePass2;
    bool hasPass2() const { return !oraclePass2.empty(); }
    // The whole frame (docs/parity.md, "the verdict on a machine you never
    // see"): what turf's GL renderer draws, so that the runner draws it with
    // that renderer and captures its own grass inputs. `pipeline` holds the
    // camera's size, effects.shadows and fractionalCoverage, the shadow's projection, the meshes,
    // both uniform sets and the background; its BTF is the job's textures.
    bool hasPipeline = false;
    Frame pipeline;
    std::string sceneJson;  // the scene, for `--compare` to prepare the oracle's frame again
    std::string sceneBase;  // the folder the scene's relative paths were read from
};

// What the runner's GL drew of a kit's whole frame: the render, the capture
// pass with its inputs (with fractional coverage pass 1's, and pass 2's
// in `partial`; else `partial` is empty), and the shadow map (empty
// without shadows).
struct GpuPipeline {
    GlImage render;
    GlCapture capture, partial;
    std::vector<float> shadowMap;
};

// Writes the kit into `dir` (which must not exist, or be an earlier kit) and
// copies `runner` (turf-replay) into it; nothing is left on failure.
void writeReplayKit(const std::filesystem::path& dir, const ReplayKit& kit,
                    const std::filesystem::path& runner);
// Reads and checks every file and field; throws KitError.
ReplayKit readReplayKit(const std::filesystem::path& dir);

// turf-replay's outputs: DIR/gpu/<output>.f32 and DIR/gpu/run.json.
// `steps`: the steps job's storage (empty when the kit has none); `pass2`:
// pass 2's replay, DIR/gpu/pass2_<output>.f32 (empty when the kit has none).
void writeGpuOutputs(const std::filesystem::path& dir, const std::vector<std::vector<float>>& outputs,
                     const std::vector<float>& steps, const nlohmann::json& run,
                     const std::vector<std::vector<float>>& pass2 = {});
// The runner's whole frame: DIR/gpu/pipeline/ (written before run.json).
void writeGpuPipeline(const std::filesystem::path& dir, const GpuPipeline& p);
GpuPipeline readGpuPipeline(const std::filesystem::path& dir, const ReplayKit& kit);
// The kit's frame with the kit's textures, as turf-replay draws it.
std::vector<ReplayTexture> pipelineTextures(const ReplayKit& kit);
// The first field in which two frames' drawn parts differ ("" if none):
// `--compare` checks that the scene still gives the kit's frame.
std::string pipelineDifference(const Frame& a, const Frame& b);

std::vector<std::vector<float>> readGpuOutputs(const std::filesystem::path& dir, const ReplayKit& kit,
                                               nlohmann::json* run = nullptr,
                                               std::vector<float>* steps = nullptr,
                                               std::vector<std::vector<float>>* pass2 = nullptr);

// How each fragment differs between two sets of outputs (colour's four
// channels, depth, and keep): whether any bit does (base/ulp.h), and the
// worst ULP distance (0xFFFFFFFF when keep differs).
struct FragmentDifference {
    bool bits = false;
    std::uint32_t ulp = 0;
};
std::vector<FragmentDifference> fragmentDifferences(const std::vector<std::vector<float>>& oracle,
                                                    const std::vector<std::vector<float>>& gpu,
                                                    std::uint64_t fragments);

}  // namespace turf::gpu
