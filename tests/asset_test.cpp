// The asset: round trip, determinism across thread counts and resumption,
// and validation that names the broken file and field.
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "bake_test_support.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"
#include "btf/asset.h"

using namespace turf;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratchPath("turf_asset_test", name);
}
BakeOptions quiet() {
    return test::quietBake();
}
// Every file of the asset that loading reads (timing.json is informational).
std::vector<std::string> assetFiles(const fs::path& dir) {
    return test::filesButTiming(dir);
}

void expectSameBytes(const fs::path& a, const fs::path& b) {
    auto fa = assetFiles(a), fb = assetFiles(b);
    ASSERT_EQ(fa, fb);
    for (const auto& f : fa) EXPECT_TRUE(readFileBytes(a / f) == readFileBytes(b / f)) << f << " differs";
}

std::string loadError(const fs::path& dir) {
    try {
        loadAsset(dir, true);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

fs::path testAssetDir() {
    return fs::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf";
}

// A copy of tests/data/small.btf with `manifest` as its manifest.json.
fs::path assetWithManifest(const std::string& name, const std::string& manifest) {
    fs::path dir = scratch(name);
    fs::copy(testAssetDir(), dir);
    std::ofstream(dir / "manifest.json", std::ios::binary | std::ios::trunc) << manifest;
    return dir;
}

// What loadAssetUnchecked (the fuzz targets' loader: checksums off, so an
// edited manifest reaches the checks behind them) refuses, if anything.
std::optional<InputError> uncheckedRefusal(const fs::path& dir) {
    try {
        loadAssetUnchecked(dir);
    } catch (const InputError& e) {
        return e;
    }
    return std::nullopt;
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "/views/grid/cells/167/0" -> "views.grid.cells[167][0]", as the errors name fields.
std::string fieldOf(const std::string& pointer) {
    std::string out, token;
    auto flush = [&] {
        bool index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
        out += index ? "[" + token + "]" : (out.empty() ? "" : ".") + token;
        token.clear();
    };
    for (std::size_t i = 1; i <= pointer.size(); ++i) {
        if (i == pointer.size() || pointer[i] == '/')
            flush();
        else
            token += pointer[i];
    }
    return out;
}

nlohmann::json testManifest() {
    return nlohmann::json::parse(readFileBytes(testAssetDir() / "manifest.json"));
}

}  // namespace

TEST(Asset, RoundTripKeepsEveryValue) {
    fs::path dir = scratch("rt.btf");
    BakeConfig c = presetConfig("test");
    BtfAsset a = bakeInMemory(c);
    saveAsset(a, dir);
    BtfAsset b = loadAsset(dir, true);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.depth, b.depth);
    EXPECT_EQ(a.images, b.images);
    for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(a.channels[k].eigen, b.channels[k].eigen);
        EXPECT_EQ(a.channels[k].weights, b.channels[k].weights);
        EXPECT_EQ(a.channels[k].spectrum, b.channels[k].spectrum);
    }
    EXPECT_EQ(a.views.triangles, b.views.triangles);
    EXPECT_EQ(a.lights.grid.list, b.lights.grid.list);
    // The typed record: filled by the bake, read by loadAsset, the same values.
    ASSERT_TRUE(b.record.has_value());
    ASSERT_TRUE(a.record.has_value());
    BakeRecord ra = bakeRecordOf(a), rb = *b.record;
    EXPECT_EQ(ra.layerHeight, c.tile.layerHeight);
    EXPECT_EQ(rb.layerHeight, c.tile.layerHeight);
    EXPECT_EQ(rb.blades, c.tile.blades);
    EXPECT_EQ(rb.samplesPerTexel, c.samplesPerTexel);
    EXPECT_EQ(rb.sky, c.effects.sky);
    EXPECT_EQ(rb.bounces, c.effects.bounces);
    EXPECT_EQ(ra.skyRadiance, rb.skyRadiance);
    EXPECT_EQ(rb.skyRadiance, c.effects.sky ? c.skyRadiance : (std::array<float, 3>{0, 0, 0}));
    // The depth map holds the first hit, blade or soil: never the sentinel
    // without a travel limit, never past the soil (h / cos(view)), and
    // blades well before it somewhere.
    const int T = b.texels();
    int blades = 0;
    for (int v = 0; v < b.views.size(); ++v) {
        const float soil = c.tile.layerHeight / b.views.directions[v].z;
        for (int t = 0; t < T; ++t) {
            const float d = b.depth[std::size_t(v) * T + t];
            EXPECT_GE(d, 0.0f) << "view " << v << " texel " << t;
            EXPECT_LE(d, soil * 1.0001f) << "view " << v << " texel " << t;
            blades += d < 0.99f * soil;
        }
    }
    EXPECT_GT(blades, int(b.depth.size()) / 4);
}

// With a travel limit a grazing ray may meet nothing within it: the sentinel
// -1 (docs/design.md §1.2), and only there.
TEST(Asset, TheSentinelMarksNothingWithinTheTravelLimit) {
    BakeConfig c = presetConfig("test");
    c.depthTravelLimit = 1.5f;  // 1.5 h of travel: the soil is further at views past 48 degrees
    BtfAsset a = bakeInMemory(c);
    const int T = a.texels();
    int sentinel = 0;
    for (int v = 0; v < a.views.size(); ++v)
        for (int t = 0; t < T; ++t) {
            const float d = a.depth[std::size_t(v) * T + t];
            if (d == -1.0f) {
                ++sentinel;
                EXPECT_LT(a.views.directions[v].z, 1.0f / 1.5f) << "only where the soil lies past the limit";
            } else {
                EXPECT_LE(d, 1.5f * c.tile.layerHeight);
            }
        }
    EXPECT_GT(sentinel, 0);
}

TEST(Asset, ByteIdenticalAcrossThreadCounts) {
    fs::path one = scratch("t1.btf"), two = scratch("t2.btf");
    BakeConfig c = presetConfig("test");
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        bakeAsset(c, one, quiet());
    }
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
        bakeAsset(c, two, quiet());
    }
    expectSameBytes(one, two);
}

// The turned context draws each path's cell from numbers keyed by the
// texel, the view and the sample: the same bytes on any thread count too,
// an asset that is not the periodic one, and a record that says so (a
// scene's grass.tiling "auto" reads it).
TEST(Asset, TurnedContextIsByteIdenticalAcrossThreadCounts) {
    fs::path one = scratch("u1.btf"), two = scratch("u2.btf"), periodic = scratch("p.btf");
    BakeConfig c = presetConfig("test");
    bakeAsset(c, periodic, quiet());
    c.turnedContext = true;
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
        bakeAsset(c, one, quiet());
    }
    {
        tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
        bakeAsset(c, two, quiet());
    }
    expectSameBytes(one, two);
    const BtfAsset turned = loadAsset(one), plain = loadAsset(periodic);
    EXPECT_TRUE(bakeRecordOf(turned).turnedContext);
    EXPECT_FALSE(bakeRecordOf(plain).turnedContext);
    EXPECT_NE(turned.mean, plain.mean) << "the turned context changes what the texels saw";
}

TEST(Asset, InterruptedThenResumedGivesTheSameBytes) {
    fs::path whole = scratch("whole.btf"), resumed = scratch("resumed.btf");
    BakeConfig c = presetConfig("test");
    bakeAsset(c, whole, quiet());
    BakeOptions stop = quiet();
    stop.interruptAfterViews = 9;
    EXPECT_THROW(bakeAsset(c, resumed, stop), Interrupted);
    EXPECT_FALSE(fs::exists(resumed)) << "an interrupted bake must leave no asset";
    EXPECT_TRUE(fs::exists(resumed.string() + ".partial/view_0008.bin"));
    BakeOptions again = quiet();
    again.resume = true;
    BakeStats s = bakeAsset(c, resumed, again);
    EXPECT_EQ(s.viewsReused, 9);
    expectSameBytes(whole, resumed);
    EXPECT_FALSE(fs::exists(resumed.string() + ".partial"));
}

TEST(Asset, ChangingOneByteOfAnyFileFailsNamingThatFile) {
    fs::path dir = scratch("tamper.btf");
    saveAsset(bakeInMemory(presetConfig("test")), dir);
    ASSERT_EQ(loadError(dir), "");
    for (const std::string& name : assetFiles(dir)) {
        fs::path t = scratch("tampered.btf");
        fs::copy(dir, t);
        std::string bytes = readFileBytes(t / name);
        for (std::size_t pos : {std::size_t(0), bytes.size() / 2, bytes.size() - 2}) {
            std::string changed = bytes;
            changed[pos] = char(changed[pos] ^ 0x01);
            std::ofstream(t / name, std::ios::binary) << changed;
            std::string err = loadError(t);
            EXPECT_NE(err.find(name), std::string::npos) << name << " @" << pos << ": " << err;
        }
        fs::remove_all(t);
    }
}

TEST(Asset, TruncatedAndMissingFilesAreNamed) {
    fs::path dir = scratch("trunc.btf");
    saveAsset(bakeInMemory(presetConfig("test")), dir);
    std::string bytes = readFileBytes(dir / "eigen_Y.exr");
    std::ofstream(dir / "eigen_Y.exr", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
    EXPECT_NE(loadError(dir).find("eigen_Y.exr: (file): is "), std::string::npos) << loadError(dir);
    fs::remove(dir / "eigen_Y.exr");
    EXPECT_NE(loadError(dir).find("eigen_Y.exr: (file): missing"), std::string::npos) << loadError(dir);
    EXPECT_NE(loadError(scratch("nothing.btf")).find("does not exist"), std::string::npos);
}

TEST(Asset, TheCommittedTestAssetLoadsUnchangedWithItsRecord) {
    // tests/data/small.btf, baked before the typed record existed, loads with
    // every check on, and saving what was loaded gives the same bytes: the
    // format did not change.
    BtfAsset a = loadAsset(testAssetDir());
    ASSERT_TRUE(a.record.has_value());
    const BakeRecord& r = *a.record;
    EXPECT_EQ(r.layerHeight, 0.24f);
    EXPECT_EQ(r.blades, 400);
    EXPECT_EQ(r.samplesPerTexel, 1);
    EXPECT_TRUE(r.sun && r.shadows && r.translucency && r.soil && r.sky);
    EXPECT_EQ(r.bounces, 0);
    EXPECT_EQ(r.skyRadiance, (std::array<float, 3>{0.25f, 0.30f, 0.38f}));
    fs::path again = scratch("resaved.btf");
    saveAsset(a, again);
    expectSameBytes(testAssetDir(), again);
}

TEST(Asset, FuzzFoundFloatInAnIntegerFieldIsNamed) {
    // tests/data/regressions/manifest/manifest-float-to-int.json: a 10-minute
    // run of fuzz_manifest ended in UBSan ("4.04444e+68 is outside the range
    // of representable values of type 'int'", nlohmann's get<int>() of a
    // grid cell). Now an InputError naming the entry, before any conversion.
    std::string input = readFileBytes(fs::path(TURF_SOURCE_DIR) / "tests" / "data" / "regressions" /
                                      "manifest" / "manifest-float-to-int.json");
    fs::path dir = assetWithManifest("float_to_int.btf", input);
    auto e = uncheckedRefusal(dir);
    ASSERT_TRUE(e.has_value()) << "loaded";
    EXPECT_EQ(e->file(), (dir / "manifest.json").string());
    EXPECT_EQ(e->field(), "views.grid.cells[167][0]");
    EXPECT_TRUE(endsWith(e->what(),
                         "manifest.json: views.grid.cells[167][0]: is 4.04444e+68, outside [0, 2147483647]"))
        << e->what();
}

TEST(Asset, EveryNarrowedManifestNumberIsCheckedBeforeConversion) {
    // One bad value at a time in each kind of number the loader narrows (to
    // int, float, a byte count): integers given as floats, huge, negative,
    // strings; reals beyond float's range. Each is an InputError naming the
    // entry; under the sanitizer build (scripts/test), without UB.
    struct Case {
        const char* pointer;
        nlohmann::json value;
        const char* what;  // the end of the message
    };
    const Case cases[] = {
        {"/width", 4.04e68, "is 4.04e+68, outside [1, 4096]"},
        {"/width", 32.5, "must be an integer, found 32.5"},
        {"/height", "32", "must be an integer, found a string"},
        {"/views/rings/1/1", 4294967302LL, "is 4294967302, outside [1, 4096]"},
        {"/views/rings/1/0", 1e300, "is 1e+300, outside [0, 90]"},
        {"/views/directions/0/2", 1e300, "is 1e+300, outside [-2, 2]"},
        {"/views/triangles/0/1", -1, "is -1, outside [0, 22]"},
        {"/views/hull/0", 1e10, "is 1e+10, outside [0, 22]"},
        {"/views/grid/size", 16.0, "must be an integer, found 16.0 (a real number)"},
        {"/views/grid/cells/3/1", -5, "is -5, outside [0, 2147483647]"},
        {"/views/grid/cells/3/0", 18446744073709551615ULL,
         "is 18446744073709551615, outside [0, 2147483647]"},
        {"/views/grid/list/0", "10", "must be an integer, found a string"},
        {"/lights/grid/cells/0/0", 2.5, "must be an integer, found 2.5"},
        {"/channels/Y/coefficients", 1e20, "is 1e+20, outside [1, 207]"},
        {"/channels/Cb/spectrum/0", "x", "must be a number, found a string"},
        {"/channels/Cr/rmse", -1, "is -1, outside [0, 1e+30]"},
        {"/files/mean.exr/width", 32.0, "must be an integer, found 32.0 (a real number)"},
        {"/files/depth.exr/bytes", 1.8e19, "is 1.8e+19, outside [0, 1125899906842624]"},
        {"/files/depth.exr/bytes", -1, "is -1, outside [0, 1125899906842624]"},
        {"/tile/layer_height", 1e300, "is 1e+300, outside [0.01, 4]"},
        {"/tile/blades", 2.5, "must be an integer, found 2.5"},
        {"/bake/samples_per_texel", 4.04e68, "is 4.04e+68, outside [1, 1024]"},
        {"/bake/effects/bounces", "two", "must be an integer, found a string"},
        {"/bake/effects/sky", 1, "must be true or false"},
        {"/bake/sky_radiance/0", 1e300, "is 1e+300, outside [0, 100]"},
    };
    const nlohmann::json base = testManifest();
    for (const Case& c : cases) {
        nlohmann::json m = base;
        m[nlohmann::json::json_pointer(c.pointer)] = c.value;
        fs::path dir = assetWithManifest("narrowed.btf", m.dump(2) + "\n");
        auto e = uncheckedRefusal(dir);
        ASSERT_TRUE(e.has_value()) << c.pointer << " = " << c.value.dump() << " loaded";
        EXPECT_EQ(e->field(), fieldOf(c.pointer)) << e->what();
        EXPECT_TRUE(endsWith(e->what(), std::string(": ") + c.what)) << c.pointer << ": " << e->what();
    }
}

TEST(Asset, TheBakeRecordIsRequiredAndTyped) {
    // frame.cpp and `turf info` read tile and bake through BakeRecord: a
    // missing or malformed field is refused at load, not defaulted.
    const nlohmann::json base = testManifest();
    auto refusal = [&](const std::function<void(nlohmann::json&)>& edit) {
        nlohmann::json m = base;
        edit(m);
        auto e = uncheckedRefusal(assetWithManifest("record.btf", m.dump(2) + "\n"));
        return e ? std::string(e->what()) : std::string("(loaded)");
    };
    auto expectEnd = [](const std::string& what, const std::string& tail) {
        EXPECT_TRUE(endsWith(what, tail)) << what;
    };
    expectEnd(refusal([](nlohmann::json& m) { m["tile"].erase("layer_height"); }),
              "manifest.json: tile.layer_height: missing");
    expectEnd(refusal([](nlohmann::json& m) { m.erase("tile"); }),
              "manifest.json: tile.layer_height: missing");
    expectEnd(refusal([](nlohmann::json& m) { m["tile"] = 0.24; }),
              "manifest.json: tile: must be a JSON object");
    expectEnd(refusal([](nlohmann::json& m) { m["tile"]["layer_height"] = "0.24"; }),
              "manifest.json: tile.layer_height: must be a number, found a string");
    expectEnd(refusal([](nlohmann::json& m) { m["tile"]["layer_height"] = 0; }),
              "manifest.json: tile.layer_height: is 0, outside [0.01, 4]");
    expectEnd(refusal([](nlohmann::json& m) { m["tile"].erase("blades"); }),
              "manifest.json: tile.blades: missing");
    expectEnd(refusal([](nlohmann::json& m) { m["bake"].erase("samples_per_texel"); }),
              "manifest.json: bake.samples_per_texel: missing");
    expectEnd(refusal([](nlohmann::json& m) { m["bake"]["effects"].erase("sky"); }),
              "manifest.json: bake.effects.sky: missing");
    expectEnd(refusal([](nlohmann::json& m) { m["bake"].erase("effects"); }),
              "manifest.json: bake.effects.sun: missing");
    // The sky radiance is required when the bake had a sky ...
    expectEnd(refusal([](nlohmann::json& m) { m["bake"].erase("sky_radiance"); }),
              "manifest.json: bake.sky_radiance: missing");
    expectEnd(refusal([](nlohmann::json& m) {
                  m["bake"]["sky_radiance"] = {0.25, 0.3};
              }),
              "manifest.json: bake.sky_radiance: must be an array of 3 numbers");
    // ... and zero when it had none.
    nlohmann::json m = base;
    m["bake"]["effects"]["sky"] = false;
    m["bake"].erase("sky_radiance");
    fs::path dir = assetWithManifest("no_sky.btf", m.dump(2) + "\n");
    BtfAsset a = loadAssetUnchecked(dir);
    ASSERT_TRUE(a.record.has_value());
    EXPECT_FALSE(a.record->sky);
    EXPECT_EQ(a.record->skyRadiance, (std::array<float, 3>{0, 0, 0}));
}
