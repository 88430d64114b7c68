// Which width of the wide fragment stage runs (raster/wide_grass.h): the
// choice by CPU, made here in the build's own instruction set, before any
// code of a wider one runs.
#include <cstdlib>
#include <string>

#include "base/error.h"
#include "raster/wide_grass.h"

namespace turf::raster {

namespace {

// The x86-64 level a width's extension belongs to: 3 for AVX2 (8 lanes),
// 4 for AVX-512 (16 lanes), 1 for the baseline (4 lanes).
int levelOf(int lanes) {
    return lanes == 16 ? 4 : lanes == 8 ? 3 : 1;
}

// TURF_LANES_CPU=x86-64 | x86-64-v3 answers as a CPU of that level would
// (a wider width does not run, whatever it was compiled for): how the
// tests check, on any machine, what an older CPU gets. Unset: this CPU.
int playedLevel() {
    const char* e = std::getenv("TURF_LANES_CPU");
    if (!e || !*e) return 4;
    const std::string v = e;
    if (v == "x86-64") return 1;
    if (v == "x86-64-v3") return 3;
    if (v == "x86-64-v4") return 4;
    throw InputError("the environment", "TURF_LANES_CPU",
                     "'" + v + "' is not a CPU level turf plays (x86-64, x86-64-v3 or x86-64-v4)");
}

// Whether this CPU (and its OS, which must save the wider registers) runs
// code compiled for `isa`, an -march level; "" is the build's own.
bool cpuRuns(const std::string& isa) {
    if (isa.empty()) return true;
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
    __builtin_cpu_init();
    if (isa == "x86-64-v3") return __builtin_cpu_supports("x86-64-v3");
    if (isa == "x86-64-v4") return __builtin_cpu_supports("x86-64-v4");
#endif
    return false;
}

// The instruction set each width was compiled for, from the build
// (raster/CMakeLists.txt), so that nothing of a wider object is called to
// learn it.
const char* instructionSetOf(int lanes) {
    return lanes == 16 ? TURF_WIDTH16_ISA : lanes == 8 ? TURF_WIDTH8_ISA : "";
}

const char* extensionOf(int lanes) {
    return lanes == 16 ? "AVX-512" : "AVX2";
}

}  // namespace

void grassGroupSizeInvalid(int n, int lanes) {
    TURF_CHECK(false, "a grass group of " + std::to_string(n) + " fragments for " + std::to_string(lanes) +
                          " lanes (1 to the width)");
    std::abort();  // not reached (invariantFailed aborts); for [[noreturn]]
}

bool grassLanesRun(int lanes, std::string* why) {
    if (lanes == 1) return true;
    if (lanes != 4 && lanes != 8 && lanes != 16) {
        if (why) *why = "the widths built are 1, 4, 8 and 16 lanes";
        return false;
    }
    const std::string isa = instructionSetOf(lanes);
    // The width's own extension, whatever it was compiled for (a clang build
    // compiles every width for the baseline): what such a CPU gets.
    if (levelOf(lanes) > playedLevel()) {
        if (why)
            *why = std::to_string(lanes) +
                   " lanes are not run: TURF_LANES_CPU=" + std::getenv("TURF_LANES_CPU") +
                   " plays a CPU without " + extensionOf(lanes);
        return false;
    }
    if (cpuRuns(isa)) return true;
    if (why)
        *why = std::to_string(lanes) + " lanes are compiled for " + isa + " (" + extensionOf(lanes) +
               "), which this CPU lacks";
    return false;
}

int autoGrassLanes() {
    // The widest compiled for its extension that runs here (docs/performance.md:
    // 16 lanes on AVX-512 and 8 on AVX2 measured faster than one fragment at a
    // time; 4 lanes, SSE2, slower).
    static const int lanes = [] {
        for (int w : {16, 8})
            if (*instructionSetOf(w) && grassLanesRun(w)) return w;
        return 1;
    }();
    return lanes;
}

bool shadeGrassGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                     const shader::GrassInputs* in, int n, shader::GrassFragment* out) {
    TURF_CHECK(lanes == 4 || lanes == 8 || lanes == 16, "the wide fragment stage's widths are 4, 8 and 16");
    return lanes == 16  ? width16::shadeGrassGroup(frame, shadowMap, u, in, n, out)
           : lanes == 8 ? width8::shadeGrassGroup(frame, shadowMap, u, in, n, out)
                        : width4::shadeGrassGroup(frame, shadowMap, u, in, n, out);
}

bool shadeGrassStepsGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                          const shader::GrassInputs* in, int n,
                          std::array<float, shader::kGrassStepValues>* out) {
    TURF_CHECK(lanes == 4 || lanes == 8 || lanes == 16, "the wide fragment stage's widths are 4, 8 and 16");
    return lanes == 16  ? width16::shadeGrassStepsGroup(frame, shadowMap, u, in, n, out)
           : lanes == 8 ? width8::shadeGrassStepsGroup(frame, shadowMap, u, in, n, out)
                        : width4::shadeGrassStepsGroup(frame, shadowMap, u, in, n, out);
}

}  // namespace turf::raster
