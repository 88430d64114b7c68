// One width of the wide fragment stage (raster/wide_grass.h): compiled once
// per width, with TURF_LANES set (raster/CMakeLists.txt). Its entry points
// live in turf::raster::widthN, the lane code in lanes::widthN and
// wide::widthN.
//
// The 16-lane object is compiled for AVX-512 (-march=x86-64-v4), so it must
// hold nothing that runs before the choice of width (no dynamic
// initialisation) and nothing another object could take in its place (no
// weak symbol outside its own namespaces: the linker keeps one copy of an
// inline function, perhaps this one). tests/wide_isa_test.sh checks both.
// That is why nothing here builds a std::string, and why the checks call
// out to grass_lanes.cpp.
#include "raster/wide_grass.h"

#include "base/denormals.h"
#include "raster/wide_shaders.h"

#ifdef TURF_LANES_TRACE
#include <cstdio>
#include <map>
#include <mutex>

// Where groups diverge (shaders/lanes.h): each divergent decision's return
// address and count, printed at exit for `addr2line -i -e BINARY ADDRESS`
// (a -no-pie build names them directly).
namespace turf::lanes {
inline namespace TURF_LANES_NAMESPACE {
namespace {
struct DivergenceLog {
    std::mutex mutex;
    std::map<void*, long> count;
    ~DivergenceLog() {
        for (const auto& [where, n] : count) std::fprintf(stderr, "lanes diverged at %p: %ld\n", where, n);
    }
};
DivergenceLog& divergenceLog() {
    static DivergenceLog log;
    return log;
}
}  // namespace
void traceDivergence(void* where) {
    DivergenceLog& log = divergenceLog();
    std::lock_guard<std::mutex> lock(log.mutex);
    ++log.count[where];
}
}  // namespace TURF_LANES_NAMESPACE
}  // namespace turf::lanes
#endif

namespace turf::raster {
namespace TURF_LANES_NAMESPACE {

namespace sh = turf::shader;
namespace wd = turf::wide;

constexpr int kGrassLanes = lanes::kLanes;
static_assert(kGrassLanes <= kMaxGrassLanes, "raster/wide_grass.h: kMaxGrassLanes");

namespace {

// The lanes' inputs through the one pack (scalar) and the one unpack (wide):
// lane l holds in[l], the lanes past n repeat in[0] so that they take its
// branches and never make a group diverge.
wd::GrassInputs laneInputs(const sh::GrassInputs* in, int n) {
    wd::GrassCapture c;
    for (int l = 0; l < kGrassLanes; ++l) {
        float f[sh::kCaptureFloats];
        sh::captureToFloats(sh::packGrassInputs(in[l < n ? l : 0]), f);
        for (int k = 0; k < 4; ++k) {
            c.t0[k].setLane(l, f[k]);
            c.t1[k].setLane(l, f[4 + k]);
            c.t2[k].setLane(l, f[8 + k]);
            c.t3[k].setLane(l, f[12 + k]);
        }
    }
    return wd::unpackGrassInputs(c);
}

wd::GrassSteps runSteps(const Frame& fr, const ShadowMap& sm, const sh::GrassParams& p,
                        const wd::GrassInputs& in) {
    return wd::grassSteps(in, p, sh::grassTextures(fr.btf, sm.sampler()));
}

[[gnu::flatten]] wd::GrassFragment runFragment(const Frame& fr, const ShadowMap& sm, const sh::GrassParams& p,
                                               const wd::GrassInputs& in) {
    return wd::grassFragment(in, p, sh::grassTextures(fr.btf, sm.sampler()));
}

}  // namespace

bool shadeGrassGroup(const Frame& fr, const ShadowMap& sm, const GrassUniforms& u, const sh::GrassInputs* in,
                     int n, sh::GrassFragment* out) {
    if (n < 1 || n > kGrassLanes) grassGroupSizeInvalid(n, kGrassLanes);
    DenormalsFlushed denormals;
    lanes::divergence() = false;
    const wd::GrassFragment w = runFragment(fr, sm, u, laneInputs(in, n));
    if (lanes::divergence()) {
        for (int l = 0; l < n; ++l) out[l] = shadeGrass(fr, sm, u, in[l]);
        return false;
    }
    for (int l = 0; l < n; ++l) {
        out[l].color = glm::vec4(w.color.x.lane(l), w.color.y.lane(l), w.color.z.lane(l), w.color.w.lane(l));
        out[l].depth = w.depth.lane(l);
        out[l].keep = w.keep.lane(l);
    }
    return true;
}

bool shadeGrassStepsGroup(const Frame& fr, const ShadowMap& sm, const GrassUniforms& u,
                          const sh::GrassInputs* in, int n, std::array<float, sh::kGrassStepValues>* out) {
    if (n < 1 || n > kGrassLanes) grassGroupSizeInvalid(n, kGrassLanes);
    DenormalsFlushed denormals;
    lanes::divergence() = false;
    const wd::GrassSteps s = runSteps(fr, sm, u, laneInputs(in, n));
    if (lanes::divergence()) return false;
    // The list's values are shader expressions (float(...) of ints and
    // bools): lane expressions here.
    lanes::Float v[sh::kGrassStepValues];
    int k = 0;
#define float ::turf::lanes::Float
#define TURF_STEP_VALUE(step, name, value) v[k++] = value;
    TURF_GRASS_STEP_VALUES(TURF_STEP_VALUE)
#undef TURF_STEP_VALUE
#undef float
    for (int l = 0; l < n; ++l)
        for (int j = 0; j < sh::kGrassStepValues; ++j) out[l][std::size_t(j)] = v[j].lane(l);
    return true;
}

}  // namespace TURF_LANES_NAMESPACE
}  // namespace turf::raster
