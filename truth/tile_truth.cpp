#include "truth/tile_truth.h"

#include <cmath>
#include <limits>
#include <span>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "bake/light_path.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"
#include "bake/tile_world.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "base/keyed_random.h"
#include "btf/shader_cpu.h"

namespace turf {

namespace {

// One path from the top plane at (u, v) along -view, lit by `light` (unit
// irradiance): the bake's radianceSample for one light; `sunShare` of the
// part that is not the sky's.
glm::vec3 pathRadiance(const TileWorld& tileWorld, const BakeConfig& bake, float h, glm::vec2 uv,
                       glm::vec3 view, glm::vec3 light, float sunShare, KeyedRandom& rng, float cellDraw) {
    const glm::vec3 o(uv.x - std::floor(uv.x), uv.y - std::floor(uv.y), h);
    // A turned context's cell for the path, as the bake draws one (bake/acquisition.cpp).
    TileWorld world = tileWorld;
    world.frame = CellFrame::drawn(world.tracer, cellDraw, o);
    PathHit first = world.intersect(o, -view, 0.0f);
    const glm::vec3 sky(bake.skyRadiance[0], bake.skyRadiance[1], bake.skyRadiance[2]);
    float lit[3] = {0, 0, 0}, skyPart[3] = {0, 0, 0};
    std::uint64_t rays = 0;
    addPathRadiance(world, first, bake.effects, std::span<const glm::vec3>(&light, 1), sky, rng, lit, rays,
                    skyPart);
    const glm::vec3 all(lit[0], lit[1], lit[2]);
    if (sunShare == 1.0f) return all;
    const glm::vec3 skyOnly(skyPart[0], skyPart[1], skyPart[2]);
    return skyOnly + (all - skyOnly) * sunShare;
}

}  // namespace

std::vector<glm::vec3> renderTileTruth(const BakeConfig& bake, const std::vector<TilePixel>& pixels,
                                       glm::vec3 sunRadiance, const TileTruthOptions& opt) {
    TURF_CHECK(opt.samples >= 1, "a tile truth needs at least one path");
    const TileMesh mesh = makeTileMesh(bake.tile);
    const TileTracer tracer(mesh, bake.turnedContext);
    const TileWorld world{tracer, mesh, bake.tile};
    const float h = tracer.layerHeight();
    const int W = bake.width, H = bake.height, S = opt.samples;
    const int nx = int(std::ceil(std::sqrt(double(S)))), ny = (S + nx - 1) / nx;
    std::vector<glm::vec3> out(pixels.size(), glm::vec3(0));
    tbb::parallel_for(std::size_t(0), pixels.size(), [&](std::size_t p) {
        if (interruptRequested()) return;
        const TilePixel& px = pixels[p];
        const glm::vec3 exactView = glm::normalize(px.viewLocal), exactLight = glm::normalize(px.lightLocal);
        // The directions of one path: exact, or one sampled pair drawn by weight.
        auto directions = [&](KeyedRandom& rng, glm::vec3& v, glm::vec3& l) {
            v = exactView, l = exactLight;
            if (px.numPairs == 0) return;
            float total = 0;
            for (int j = 0; j < px.numPairs; ++j) total += px.pairs[j].weight;
            float u = rng.next() * total;
            int j = 0;
            while (j + 1 < px.numPairs && !(u < px.pairs[j].weight)) u -= px.pairs[j++].weight;
            v = glm::normalize(px.pairs[j].view), l = glm::normalize(px.pairs[j].light);
        };
        glm::vec3 v, l;
        glm::vec3 sum(0);
        if (!opt.texelResolution) {
            for (int k = 0; k < S; ++k) {
                KeyedRandom rng(opt.seed, std::uint64_t(p), std::uint64_t(k), 0x711e);
                directions(rng, v, l);
                const float jx = (float(k % nx) + rng.next()) / float(nx) - 0.5f;
                const float jy = (float(k / nx) + rng.next()) / float(ny) - 0.5f;
                sum += pathRadiance(
                    world, bake, h, px.uv + px.duvdx * jx + px.duvdy * jy, v, l, px.sunShare, rng,
                    stratifiedCellDraw(KeyedRandom(opt.seed ^ 0xce11, std::uint64_t(p)).next(), k, S));
            }
            out[p] = sum / float(S) * sunRadiance;
            return;
        }
        // The shader's own footprint (btf_common.glsl texelFootprintOf, called,
        // not copied): the texels around uv and their bilinear weights, wrapped,
        // the very texels the render blends.
        const shader::TexelFootprint foot = shader::texelFootprintOf(px.uv, W, H, opt.seamBlending ? 1 : 0);
        for (int t = 0; t < foot.count; ++t) {
            if (foot.w[t] == 0.0f) continue;
            const int tx = foot.texel[t].x, ty = foot.texel[t].y;
            glm::vec3 texel(0);
            for (int k = 0; k < S; ++k) {
                KeyedRandom rng(opt.seed, std::uint64_t(p), std::uint64_t(t), std::uint64_t(k));
                directions(rng, v, l);
                // Stratified in the texel, as the bake's radianceSample.
                const float jx = (float(k % nx) + rng.next()) / float(nx);
                const float jy = (float(k / nx) + rng.next()) / float(ny);
                texel += pathRadiance(
                    world, bake, h, glm::vec2((float(tx) + jx) / float(W), (float(ty) + jy) / float(H)), v, l,
                    px.sunShare, rng,
                    stratifiedCellDraw(
                        KeyedRandom(opt.seed ^ 0xce11, std::uint64_t(p), std::uint64_t(t)).next(), k, S));
            }
            sum += texel / float(S) * foot.w[t];
        }
        out[p] = sum * sunRadiance;
    });
    throwIfInterrupted();
    return out;
}

}  // namespace turf
