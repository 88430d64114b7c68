// Turned tiling (docs/design.md §1.4, tiling): the cell hash is uniform and
// shows no short period, the turns are the square's eight symmetries with
// exact inverses, the bake's turned context traces each cell's turned and
// shifted tile, and the truth plants the cells the render draws.
#include <array>
#include <cmath>
#include <cstdio>
#include <set>

#include <gtest/gtest.h>

#include "bake/bake.h"
#include "bake/tile.h"
#include "bake/tile_tracer.h"
#include "base/float_image.h"
#include "base/image_metrics.h"
#include "base/keyed_random.h"
#include "btf/tile_turn.h"
#include "raster/renderer.h"
#include "test_support.h"
#include "truth/ground_truth.h"

using namespace turf;

namespace {

// Cells [-256, 256)^2: negative indices too, where & of a negative int is
// two's complement.
constexpr int kLo = -256, kHi = 256;

}  // namespace

// Each turn in 1/8 of the cells and each shift step in 1/8, and a cell's
// turn and shift say nothing about its neighbour's or about the cell a
// period P further on, for every P up to 64 tiles: the pattern has no
// repeat a viewer could see.
TEST(Tiling, CellsAreUniformAndShowNoShortPeriod) {
    std::array<double, 8> turns{};
    std::array<double, 8> shiftsU{}, shiftsV{};
    double cells = 0;
    for (int j = kLo; j < kHi; ++j)
        for (int i = kLo; i < kHi; ++i) {
            const CellTiling c = CellTiling::of(i, j);
            ASSERT_GE(c.turn, 0);
            ASSERT_LT(c.turn, 8);
            ASSERT_TRUE(c.shift.x >= 0 && c.shift.x < 1 && c.shift.y >= 0 && c.shift.y < 1);
            turns[std::size_t(c.turn)] += 1;
            shiftsU[std::size_t(c.shift.x * 8)] += 1;
            shiftsV[std::size_t(c.shift.y * 8)] += 1;
            cells += 1;
        }
    for (int t = 0; t < 8; ++t) EXPECT_NEAR(turns[std::size_t(t)] / cells, 0.125, 0.004) << "turn " << t;
    for (int k = 0; k < 8; ++k) {
        EXPECT_NEAR(shiftsU[std::size_t(k)] / cells, 0.125, 0.004) << "shift step " << k << " in u";
        EXPECT_NEAR(shiftsV[std::size_t(k)] / cells, 0.125, 0.004) << "shift step " << k << " in v";
    }
    auto same = [](int i, int j, int k, int l) {
        const CellTiling a = CellTiling::of(i, j), b = CellTiling::of(k, l);
        return std::array<double, 2>{double(a.turn == b.turn), double(a.shift.x == b.shift.x)};
    };
    for (int period = 1; period <= 64; ++period) {
        std::array<double, 2> sameX{}, sameY{}, sameDiagonal{};
        double n = 0;
        for (int j = kLo; j < kHi - period; ++j)
            for (int i = kLo; i < kHi - period; ++i) {
                const auto x = same(i, j, i + period, j), y = same(i, j, i, j + period),
                           d = same(i, j, i + period, j + period);
                for (int k = 0; k < 2; ++k) sameX[k] += x[k], sameY[k] += y[k], sameDiagonal[k] += d[k];
                n += 1;
            }
        EXPECT_NEAR(sameX[0] / n, 0.125, 0.006) << "turns, period " << period << " along x";
        EXPECT_NEAR(sameY[0] / n, 0.125, 0.006) << "turns, period " << period << " along y";
        EXPECT_NEAR(sameDiagonal[0] / n, 0.125, 0.006) << "turns, period " << period << " along the diagonal";
        EXPECT_NEAR(sameX[1] / n, 0.125, 0.006) << "shifts, period " << period << " along x";
        EXPECT_NEAR(sameY[1] / n, 0.125, 0.006) << "shifts, period " << period << " along y";
        EXPECT_NEAR(sameDiagonal[1] / n, 0.125, 0.006)
            << "shifts, period " << period << " along the diagonal";
    }
    // The stated period: 32768 cells (15-bit operands).
    EXPECT_EQ(shader::cellHash(5, 9), shader::cellHash(5 + 32768, 9 - 32768));
}

// The eight turns are eight different symmetries of the square; each
// inverse undoes its turn (directions exactly, points to the rounding of
// 1 - x); the shader's turnedUv is cellToTilePoint to the bit; the normal
// curvature along a direction is the same in both frames.
TEST(Tiling, TurnsAreTheSquaresSymmetriesWithExactInverses) {
    std::set<std::array<float, 4>> images;
    KeyedRandom rng(0x7171, 1);
    for (int turn = 0; turn < 8; ++turn) {
        const glm::vec3 ex = tileToCellDirection({1, 0, 0}, turn), ey = tileToCellDirection({0, 1, 0}, turn);
        images.insert({ex.x, ex.y, ey.x, ey.y});
        for (int n = 0; n < 200; ++n) {
            const glm::vec3 p(rng.next(), rng.next(), rng.next());
            const glm::vec3 c = tileToCellPoint(p, turn);
            EXPECT_TRUE(c.x >= 0 && c.x <= 1 && c.y >= 0 && c.y <= 1) << "turn " << turn;
            const glm::vec3 back = cellToTilePoint(c, turn);
            EXPECT_NEAR(back.x, p.x, 1e-7f);
            EXPECT_NEAR(back.y, p.y, 1e-7f);
            EXPECT_EQ(back.z, p.z);
            const shader::vec2 uv = shader::turnedUv(shader::vec2(p.x, p.y), turn);
            const glm::vec3 q = cellToTilePoint(p, turn);
            EXPECT_EQ(uv.x, q.x);
            EXPECT_EQ(uv.y, q.y);
            const glm::vec3 d = glm::vec3(rng.next(), rng.next(), rng.next()) - 0.5f;
            EXPECT_EQ(cellToTileDirection(tileToCellDirection(d, turn), turn), d);
            EXPECT_EQ(tileToCellDirection(cellToTileDirection(d, turn), turn), d);
            // k(v) = kTT vx^2 + 2 kTB vx vy + kBB vy^2, in either frame.
            const glm::vec3 k = glm::vec3(rng.next(), rng.next(), rng.next()) - 0.5f;
            const shader::vec3 kt = shader::turnedCurvature(k, turn);
            const glm::vec3 dt = cellToTileDirection(d, turn);
            auto along = [](glm::dvec3 c, glm::dvec3 v) {
                return c.x * v.x * v.x + 2.0 * c.y * v.x * v.y + c.z * v.y * v.y;
            };
            const double inCell = along(glm::dvec3(k), glm::dvec3(d));
            const double inTile = along(glm::dvec3(kt), glm::dvec3(dt));
            EXPECT_NEAR(inTile, inCell, 1e-6) << "turn " << turn;
        }
    }
    EXPECT_EQ(images.size(), 8u);
}

// A ray straight down stays in its cell: in the turned context it meets, in
// any cell, what the periodic tile's ray meets at the point the cell's turn
// and shift take it to, at the same distance, with the normal turned.
TEST(Tiling, TheTurnedContextTracesEachCellsTurnedTile) {
    const TileMesh mesh = makeTileMesh(presetConfig("test").tile);
    const TileTracer periodic(mesh), turned(mesh, true);
    ASSERT_EQ(turned.period(), kContextCells);
    const float h = periodic.layerHeight();
    KeyedRandom rng(0x7172, 2);
    int blades = 0;
    std::set<int> turnsSeen;
    for (int k = 0; k < 400; ++k) {
        const int a = int(rng.next() * kContextCells) % kContextCells,
                  b = int(rng.next() * kContextCells) % kContextCells;
        const CellTiling& cell = turned.cellAt(a, b);
        turnsSeen.insert(cell.turn);
        // Inside the cell by more than a blade's reach: no neighbour's blade
        // leans over the point (the neighbours differ by design).
        const float m = mesh.reach + 1e-3f;
        const glm::vec3 p(cell.shift.x + m + (1 - 2 * m) * rng.next(),
                          cell.shift.y + m + (1 - 2 * m) * rng.next(), h);
        const glm::vec3 down(0, 0, -1);
        const SlabHit want =
            periodic.intersect(p - glm::vec3(glm::floor(glm::vec2(p)), 0), down, 0.0f, 1e30f);
        const glm::vec3 o = cell.inCell(p, cell.bladeOffset(p)) + glm::vec3(float(a), float(b), 0);
        const SlabHit got = turned.intersect(o, down, 0.0f, 1e30f);
        ASSERT_EQ(got.kind, want.kind) << "cell (" << a << ", " << b << ")";
        EXPECT_NEAR(got.t, want.t, 1e-4f);
        if (want.kind != SlabHit::Blade) continue;
        ++blades;
        EXPECT_EQ(got.blade, want.blade);
        // The arrangement's vertices lie up to 8 tiles out, so their floats
        // round coarser than the home tile's: a narrow blade's normal to 1e-4.
        const glm::vec3 n = tileToCellDirection(want.normal, cell.turn);
        EXPECT_NEAR(got.normal.x, n.x, 1e-4f);
        EXPECT_NEAR(got.normal.y, n.y, 1e-4f);
        EXPECT_NEAR(got.normal.z, n.z, 1e-4f);
    }
    EXPECT_GT(blades, 40);
    EXPECT_EQ(turnsSeen.size(), 8u);
    // The arrangement is balanced: every turn and shift step 8 times.
    std::array<int, 8> turns{}, us{}, vs{};
    for (int b = 0; b < kContextCells; ++b)
        for (int a = 0; a < kContextCells; ++a) {
            const CellTiling& c = turned.cellAt(a, b);
            ++turns[std::size_t(c.turn)];
            ++us[std::size_t(c.shift.x * 8)];
            ++vs[std::size_t(c.shift.y * 8)];
        }
    for (int k = 0; k < 8; ++k) {
        EXPECT_EQ(turns[std::size_t(k)], 8);
        EXPECT_EQ(us[std::size_t(k)], 8);
        EXPECT_EQ(vs[std::size_t(k)], 8);
    }
}

// From straight above, the render reads the bake's zenith image in each
// cell's turn; the truth must plant the blades under the same turn. Against
// a truth planted in the same turns each render is closer than against the
// other truth (measured RMSE: turned 0.0197 against 0.0247, periodic 0.0193
// against 0.0250; the rest is the truth's and the bake's noise).
TEST(Tiling, TheTruthPlantsTheTurnsTheRenderDraws) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {30, 6}};
    c.samplesPerTexel = 16;
    const BtfAsset asset = bakeInMemory(c);
    const glm::vec3 L = asset.lights.directions[1];
    char text[1024];
    auto scene = [&](const char* tiling) {
        std::snprintf(text, sizeof text,
                      R"({ "camera": { "position": [0.5, 0.5, 24], "look_at": [0.5, 0.5, 0], "up": [0, 1, 0],
                                       "fov_y_deg": 2.4, "near": 1, "far": 40, "width": 96, "height": 96 },
                           "sun": { "direction": [%.9g, %.9g, %.9g], "radiance": [2, 2, 2] },
                           "terrain": { "kind": "plane", "size": [4, 4], "resolution": [4, 4] },
                           "grass": { "btf": "preset:test", "tile_size": 0.25, "tiling": "%s" } })",
                      double(L.x), double(L.y), double(L.z), tiling);
        return sceneFromJsonText(text, "tiling_test", ".");
    };
    const BakeConfig bake = bakeConfigFromJson(asset.bake, "test asset", BakeConfig{});
    auto truth = [&](const Scene& s) {
        TruthOptions o;
        o.samplesPerPixel = 8;
        o.progress = false;
        return firstChannels(renderGroundTruth(prepareFrame(s, asset), bake, o, nullptr), 3);
    };
    const Scene turned = scene("turned"), periodic = scene("periodic");
    const FloatImage render =
        firstChannels(raster::toImage(raster::renderCpu(prepareFrame(turned, asset)).fb), 3);
    const FloatImage same = truth(turned), other = truth(periodic);
    const FloatImage renderPeriodic =
        firstChannels(raster::toImage(raster::renderCpu(prepareFrame(periodic, asset)).fb), 3);
    const double near = compareImages(render, same).rmse, far = compareImages(render, other).rmse;
    const double nearPeriodic = compareImages(renderPeriodic, other).rmse,
                 farPeriodic = compareImages(renderPeriodic, same).rmse;
    std::printf(
        "RMSE: turned render against the turned truth %.4f, the periodic one %.4f; periodic render "
        "against the periodic truth %.4f, the turned one %.4f\n",
        near, far, nearPeriodic, farPeriodic);
    EXPECT_LT(near, 0.9 * far);
    EXPECT_LT(nearPeriodic, 0.9 * farPeriodic);
    if (!(near < 0.9 * far))
        ADD_FAILURE() << "images in " << test::writeFailureImages("tiling", "truth_turns", same, render);
}

// On level ground a turned field's cells are instances of the variants
// they show: the same field as planted blade by blade, the same picture to
// float rounding, at a fraction of the memory.
TEST(Tiling, InstancedCellsAreTheFieldPlantedBladeByBlade) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {30, 6}};
    const BtfAsset asset = bakeInMemory(c);
    const Scene s = sceneFromJsonText(
        R"({ "camera": { "position": [-0.4, -0.5, 0.35], "look_at": [1.2, 1.4, 0.0], "up": [0, 0, 1],
                         "fov_y_deg": 60, "near": 0.05, "far": 40, "width": 48, "height": 32 },
             "sun": { "direction": [0.3, -0.2, 0.5], "radiance": [3, 3, 3] },
             "terrain": { "kind": "plane", "size": [16, 16], "resolution": [4, 4] },
             "grass": { "btf": "preset:test", "tile_size": 0.25, "tiling": "turned" } })",
        "tiling_test", ".");
    const Frame f = prepareFrame(s, asset);
    const BakeConfig bake = bakeConfigFromJson(asset.bake, "test asset", BakeConfig{});
    TruthOptions instanced, explicitBlades;
    instanced.cull = explicitBlades.cull = false;
    instanced.samplesPerPixel = explicitBlades.samplesPerPixel = 2;
    instanced.progress = explicitBlades.progress = false;
    explicitBlades.instance = false;
    TruthStats a, b;
    const FloatImage inst = renderGroundTruth(f, bake, instanced, &a),
                     expl = renderGroundTruth(f, bake, explicitBlades, &b);
    EXPECT_EQ(a.estimate.tilesInstanced, 4096u) << "every cell of the 16 m field";
    EXPECT_EQ(a.blades, b.blades) << "instancing plants the same field";
    EXPECT_LT(a.triangles * 4, b.triangles) << "but stores a fraction of it (at most 512 tiles)";
    test::expectTheSamePictureToRounding(inst, expl);
}

// grass.tiling "auto", the default, turns the cells where the asset was
// baked in the turned context and repeats the tile where it was not; a
// scene's own choice wins either way.
TEST(Tiling, AutoFollowsTheAssetsContext) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {30, 6}};
    const BtfAsset periodic = bakeInMemory(c);
    c.turnedContext = true;
    const BtfAsset turned = bakeInMemory(c);
    auto tilingOf = [](const char* tiling, const BtfAsset& a) {
        const std::string text =
            std::string(
                R"({ "camera": { "position": [0, -3, 1], "look_at": [0, 0, 0], "width": 16, "height": 12 },
            "terrain": { "kind": "plane", "size": [4, 4], "resolution": [4, 4] },
            "grass": { "btf": "preset:test", "tile_size": 0.25)") +
            (tiling ? std::string(R"(, "tiling": ")") + tiling + "\"" : std::string()) + " } }";
        return prepareFrame(sceneFromJsonText(text, "tiling_test", "."), a).grass.tiling;
    };
    EXPECT_EQ(tilingOf(nullptr, turned), 1);
    EXPECT_EQ(tilingOf(nullptr, periodic), 0);
    EXPECT_EQ(tilingOf("auto", turned), 1);
    EXPECT_EQ(tilingOf("periodic", turned), 0);
    EXPECT_EQ(tilingOf("turned", periodic), 1);
}

// The turned bake's depth map is the median over every cell of its
// arrangement: no random number enters it, so two seeds give the same
// depths (their images differ).
TEST(Tiling, TheTurnedDepthMapDoesNotDependOnTheSeed) {
    BakeConfig c = presetConfig("test");
    c.viewRings = {{0, 1}, {30, 6}, {75, 8}};
    c.turnedContext = true;
    const BtfAsset one = bakeInMemory(c);
    c.seed = 8;
    const BtfAsset two = bakeInMemory(c);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_NE(one.mean, two.mean);
}
