// The rasterizer of the CPU oracle (docs/design.md §4.2, docs/design.md §8):
// clipping, fixed-point snapping with 8 sub-pixel bits, llvmpipe's edge
// functions and fill rule, its plane equations for varyings, perspective
// correction, binning into screen tiles, depth test, discard and fragment
// depth. Tiles run in parallel (TBB); inside a tile every pixel sees its
// triangles in submission order, so any thread count gives the same bits.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/framebuffer.h"

namespace turf::raster {

constexpr int kMaxVaryings = 16;

struct ClipVertex {
    glm::vec4 position;  // clip space, as the vertex stage wrote gl_Position
    std::array<float, kMaxVaryings> varyings{};
};

// One fragment's inputs and outputs, named after GL.
struct FragmentContext {
    int x = 0, y = 0;      // pixel (gl_FragCoord.xy - 0.5)
    float fragCoordZ = 0;  // interpolated window depth
    const float* varyings = nullptr;
    glm::vec4 fragColor{0};
    float fragDepth = 0;  // written by programs with writesDepth()
};

// The most fragments the rasterizer hands a program at once (shadeGroup).
inline constexpr int kFragmentGroup = 16;

class FragmentProgram {
public:
    virtual ~FragmentProgram() = default;
    // Returns false to discard.
    virtual bool shade(FragmentContext& f) const = 0;
    // n <= kFragmentGroup fragments of one triangle, each at its own pixel:
    // keep[i] = shade(f[i]), with the same bits; a program may shade them
    // together (the wide oracle, raster/wide_grass.h).
    virtual void shadeGroup(FragmentContext* f, int n, bool* keep) const {
        for (int i = 0; i < n; ++i) keep[i] = shade(f[i]);
    }
    // A program that writes gl_FragDepth cannot use early depth rejection.
    virtual bool writesDepth() const = 0;
};

struct Draw {
    std::vector<ClipVertex> vertices;
    std::vector<std::uint32_t> indices;
    int numVaryings = 0;
    const FragmentProgram* program = nullptr;
    bool capture = false;  // write this draw's fragment inputs to fb.capture
};

struct RasterStats {
    std::uint64_t triangles = 0, clippedTriangles = 0, droppedTriangles = 0;
    std::uint64_t fragmentsShaded = 0, fragmentsEarlyRejected = 0;
    std::vector<std::uint64_t> shadedPerDraw;  // fragments shaded, by draw
};

// Per pixel: which triangle wrote it (for parity classification), or -1.
struct CoverageIds {
    std::vector<std::int32_t> triangle;  // index into the setup order
    std::vector<std::int32_t> source;    // that triangle's index in its draw's mesh
    std::vector<std::uint8_t> clipped;   // 1 when that triangle was clipped
    std::vector<std::int16_t> draw;      // which draw wrote it, or -1
};

// How triangles that leave the view volume are clipped (docs/design.md §4.2).
enum class ClipMode {
    // Only at near, far and a 16384-pixel guard band: what a GPU does, so
    // every triangle keeps its own vertices and plane equations.
    GuardBand,
    // As llvmpipe: Mesa's draw module clips every triangle with a vertex
    // outside the view volume, with its arithmetic, into a fan of new
    // triangles; the whole pipeline is then llvmpipe's to the bit.
    Llvmpipe,
};

void rasterize(Framebuffer& fb, const std::vector<Draw>& draws, RasterStats* stats = nullptr,
               CoverageIds* coverage = nullptr, ClipMode mode = ClipMode::GuardBand);

// ---- The pieces, exposed for tests ------------------------------------------

// Window coordinates of a clip-space position, as llvmpipe computes them.
glm::vec3 toWindow(glm::vec4 clip, int width, int height);
// 8-bit sub-pixel snapping with the -0.5 that puts pixel centres on integers.
std::int64_t snap(float windowCoord);

// A triangle after setup, ready to be scanned.
struct SetupTriangle {
    int draw = 0;
    std::int32_t source = 0;  // the triangle's index in its draw
    bool clipped = false;     // clipped here, or by llvmpipe's rule (a vertex outside the volume)
    std::array<std::int64_t, 3> c{}, dcdx{}, dcdy{};
    int minX = 0, maxX = -1, minY = 0, maxY = -1;  // pixel bounds, inclusive
    int numPlanes = 0;                             // varyings + 1/w + z
    std::array<float, kMaxVaryings + 2> a0{}, dadx{}, dady{};

    bool covers(int px, int py) const {
        for (int e = 0; e < 3; ++e)
            if (c[e] + dcdy[e] * (std::int64_t(py) * 256) - dcdx[e] * (std::int64_t(px) * 256) <= 0)
                return false;
        return true;
    }
};

// Clips (by `mode`) and sets up one triangle; appends 0 or more SetupTriangles.
void setupTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, int numVaryings,
                   int width, int height, int draw, std::vector<SetupTriangle>& out,
                   ClipMode mode = ClipMode::GuardBand);

}  // namespace turf::raster
