// The wide fragment stage of the grass (docs/design.md §3): up to
// kMaxGrassLanes fragments shaded at once by the shared shader compiled over
// lanes (raster/wide_shaders.h), each lane the scalar arithmetic in the
// scalar order. A group whose lanes take different branches is shaded again
// lane by lane with the scalar path, so the bits never depend on which
// fragments were grouped, nor on the width.
//
// Three widths are built from the one source (raster/CMakeLists.txt): 4
// lanes for any x86-64 (SSE2), 8 lanes for AVX2 (x86-64-v3) and 16 lanes for
// AVX-512 (x86-64-v4), each run only where the CPU has it (grassLanesRun). Every width gives the same bits
// (tests/wide_test.cpp checks each one this machine runs).
#pragma once

#include <array>

#include "raster/renderer.h"

namespace turf::raster {

inline constexpr int kMaxGrassLanes = 16;
static_assert(kMaxGrassLanes <= kFragmentGroup, "a rasterizer group fills the widest lanes");

// The widths built, narrowest first.
inline constexpr std::array<int, 3> kGrassLaneWidths = {4, 8, 16};

// Whether this machine runs the width `lanes` (1, one fragment at a time,
// always), and if not, why not.
bool grassLanesRun(int lanes, std::string* why = nullptr);

// The lanes a render uses when asked for `auto` (RenderOptions::lanes = 0):
// the widest this machine runs where that was measured faster than one
// fragment at a time (docs/performance.md), else 1.
int autoGrassLanes();

// out[i] for in[i], i < n <= lanes (a width grassLanesRun accepts):
// shadeGrass's result, bit for bit. Returns false where the group diverged
// (out then comes from the scalar path).
bool shadeGrassGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                     const shader::GrassInputs* in, int n, shader::GrassFragment* out);

// shadeGrassSteps of each input, wide; false where the group diverged (out
// is then left unwritten: the caller decides).
bool shadeGrassStepsGroup(int lanes, const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,
                          const shader::GrassInputs* in, int n,
                          std::array<float, shader::kGrassStepValues>* out);

// A group of n fragments handed to a width of `lanes`: a bug, reported
// (defined in raster/grass_lanes.cpp, outside the wide objects).
[[noreturn]] void grassGroupSizeInvalid(int n, int lanes);

// One width's entry points, raster/wide_grass.cpp compiled for it.
#define TURF_DECLARE_GRASS_WIDTH(ns)                                                                  \
    namespace ns {                                                                                    \
    bool shadeGrassGroup(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u,      \
                         const shader::GrassInputs* in, int n, shader::GrassFragment* out);           \
    bool shadeGrassStepsGroup(const Frame& frame, const ShadowMap& shadowMap, const GrassUniforms& u, \
                              const shader::GrassInputs* in, int n,                                   \
                              std::array<float, shader::kGrassStepValues>* out);                      \
    }
TURF_DECLARE_GRASS_WIDTH(width4)
TURF_DECLARE_GRASS_WIDTH(width8)
TURF_DECLARE_GRASS_WIDTH(width16)
#undef TURF_DECLARE_GRASS_WIDTH

}  // namespace turf::raster
