// The asset: round trip, determinism across thread counts and resumption,
// and validation that names the broken file and field.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "btf/asset.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"

using namespace turf;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    fs::path p = fs::temp_directory_path() / ("turf_asset_test_" + std::to_string(::getpid())) / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p;
}

BakeOptions quiet() {
    BakeOptions o;
    o.progress = false;
    return o;
}

// Every file of the asset that loading reads (timing.json is informational).
std::vector<std::string> assetFiles(const fs::path& dir) {
    std::vector<std::string> names;
    for (auto& e : fs::directory_iterator(dir))
        if (e.path().filename() != "timing.json") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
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
    // The depth map holds real distances and the sentinel.
    int sentinel = 0;
    for (float d : b.depth) sentinel += d == -1.0f;
    EXPECT_GT(sentinel, 0);
    EXPECT_LT(sentinel, int(b.depth.size()));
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
    EXPECT_NE(loadError(scratch("nothing.btf")).find("is not a BTF asset folder"), std::string::npos);
}
