// Which width of the wide fragment stage runs (raster/wide_grass.h): the
// choice by CPU, made here in the build's own instruction set, before any
// code of a wider one runs.
#include <cstdlib>
#include <string>

#include "base/error.h"
#include "raster/wide_grass.h"

namespace turf::raster {

namespace {

// TURF_LANES_BASELINE=1 answers as a CPU without AVX-512 would (16 lanes
// do not run, whatever they were compiled for): how the tests check, on
// any machine, what such a CPU gets.
bool playingBaseline() {
    const char* e = std::getenv("TURF_LANES_BASELINE");
    return e && *e && std::string(e) != "0";
}

// Whether this CPU (and its OS, which must save the wider registers) runs
// code compiled for `isa`, an -march level; "" is the build's own.
bool cpuRuns(const std::string& isa) {
    if (isa.empty()) return true;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    __builtin_cpu_init();
    if (isa == "x86-64-v4") return __builtin_cpu_supports("x86-64-v4");
#endif
    return false;
}

// The instruction set each width was compiled for, from the build
// (raster/CMakeLists.txt), so that nothing of a wider object is called to
// learn it.
const char* instructionSetOf(int lanes) {
    return lanes == 16 ? TURF_WIDTH16_ISA : "";
}

}  // namespace

void grassGroupSizeInvalid(int n, int lanes) {
    TURF_CHECK(false, "a grass group of " + std::to_string(n) + " fragments for " + std::to_string(lanes) +
                          " lanes (1 to the width)");
    std::abort();  // not reached (invariantFailed aborts); for [[noreturn]]
}

bool grassLanesRun(int lanes, std::string* why) {
    if (lanes == 1) return true;
    if (lanes != 4 && lanes != 16) {
        if (why) *why = "the widths built are 1, 4 and 16 lanes";
        return false;
    }
    if (lanes == 16 && playingBaseline()) {
        if (why) *why = "16 lanes are not run: TURF_LANES_BASELINE plays a CPU without AVX-512";
        return false;
    }
    const std::string isa = instructionSetOf(lanes);
    if (cpuRuns(isa)) return true;
    if (why)
        *why = std::to_string(lanes) + " lanes are compiled for " + isa + " (AVX-512), which this CPU lacks";
    return false;
}

int autoGrassLanes() {
    // 16 lanes on AVX-512 measured faster than one fragment at a time; 4
    // lanes (SSE2) slower (docs/performance.md).
    static const int lanes = std::string(instructionSetOf(16)) == "x86-64-v4" && grassLanesRun(16) ? 16 : 1;
    return lanes;
}

bool shadeGrassGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                     const shader::GrassInputs* in, int n, shader::GrassFragment* out) {
    TURF_CHECK(lanes == 4 || lanes == 16, "the wide fragment stage's widths are 4 and 16");
    return lanes == 16 ? width16::shadeGrassGroup(frame, shadowMap, u, in, n, out)
                       : width4::shadeGrassGroup(frame, shadowMap, u, in, n, out);
}

bool shadeGrassStepsGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                          const shader::GrassInputs* in, int n,
                          std::array<float, shader::kGrassStepValues>* out) {
    TURF_CHECK(lanes == 4 || lanes == 16, "the wide fragment stage's widths are 4 and 16");
    return lanes == 16 ? width16::shadeGrassStepsGroup(frame, shadowMap, u, in, n, out)
                       : width4::shadeGrassStepsGroup(frame, shadowMap, u, in, n, out);
}

}  // namespace turf::raster
