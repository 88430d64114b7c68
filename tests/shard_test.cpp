// Sharded bakes and truths (bake/bake.h, truth/truth_parts.h): the merge of
// any split has the same bytes as one process, a shard re-run or resumed
// gives the same part, and the merge names every way parts can be wrong.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "bake/bake.h"
#include "bake_test_support.h"
#include "base/error.h"
#include "base/files.h"
#include "base/interrupt.h"
#include "scene/frame.h"
#include "test_support.h"
#include "truth/ground_truth.h"
#include "truth/truth_parts.h"

using namespace turf;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratchPath("turf_shard_test", name);
}
BakeOptions quiet() {
    return test::quietBake();
}
std::vector<std::string> filesOf(const fs::path& dir) {
    return test::filesButTiming(dir);
}

::testing::AssertionResult sameBytes(const fs::path& a, const fs::path& b) {
    const auto fa = filesOf(a), fb = filesOf(b);
    if (fa != fb) return ::testing::AssertionFailure() << a << " and " << b << " hold different files";
    for (const auto& f : fa)
        if (readFileBytes(a / f) != readFileBytes(b / f))
            return ::testing::AssertionFailure() << f << " differs";
    return ::testing::AssertionSuccess();
}

std::vector<fs::path> bakeParts(const BakeConfig& c, int n, const std::string& tag) {
    std::vector<fs::path> parts;
    for (int i = 0; i < n; ++i) {
        parts.push_back(scratch(tag + "_part" + std::to_string(i)));
        bakeShard(c, Shard{i, n}, parts.back(), quiet());
    }
    return parts;
}

std::string mergeError(const std::vector<fs::path>& parts) {
    const fs::path out = scratch("refused.btf");
    try {
        mergeShards(parts, out, quiet());
    } catch (const InputError& e) {
        EXPECT_FALSE(fs::exists(out)) << "a refused merge must leave no asset";
        return e.what();
    }
    return "";
}

// The test preset has 207 images of 1024 texels (the Gram matrix is images
// x images, read by texel rows; every channel iterated); at 8 x 8 texels it
// is texels x texels, read by view columns (every channel solved fully); at
// 16 x 16 with 17 lights, 391 images of 256 texels, by view columns with
// every channel iterated (4 (c + 16) < 256).
BakeConfig columnsConfig() {
    BakeConfig c = presetConfig("test");
    c.width = c.height = 8;
    c.coefficients = {12, 4, 4};
    return c;
}
BakeConfig iteratedColumnsConfig() {
    BakeConfig c = presetConfig("test");
    c.width = c.height = 16;
    c.lightRings = {{0, 1}, {45, 8}, {75, 8}};
    c.coefficients = {16, 4, 4};
    return c;
}

}  // namespace

TEST(ShardedBake, MergedPartsAreByteIdenticalToOneProcessForAnySplit) {
    for (const BakeConfig& c : {presetConfig("test"), columnsConfig(), iteratedColumnsConfig()}) {
        const fs::path whole = scratch("whole.btf");
        bakeAsset(c, whole, quiet());
        for (int n : {1, 2, 3, 7}) {
            SCOPED_TRACE("N = " + std::to_string(n) + ", " + std::to_string(c.width) + "^2 texels");
            const fs::path merged = scratch("merged.btf");
            std::vector<fs::path> parts = bakeParts(c, n, "split");
            std::reverse(parts.begin(), parts.end());  // the order of the parts does not matter
            mergeShards(parts, merged, quiet());
            EXPECT_TRUE(sameBytes(whole, merged));
        }
    }
}

TEST(ShardedBake, TheBitsDoNotDependOnEachShardsThreadCount) {
    for (const BakeConfig& c : {columnsConfig(), iteratedColumnsConfig()}) {
        const fs::path whole = scratch("whole1.btf"), merged = scratch("merged2.btf");
        {
            tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
            bakeAsset(c, whole, quiet());
        }
        std::vector<fs::path> parts;
        for (int i = 0; i < 2; ++i) {
            tbb::global_control g(tbb::global_control::max_allowed_parallelism, std::size_t(i + 1));
            parts.push_back(scratch("threads_part" + std::to_string(i)));
            bakeShard(c, Shard{i, 2}, parts.back(), quiet());
        }
        mergeShards(parts, merged, quiet());
        EXPECT_TRUE(sameBytes(whole, merged));
        // And the in-memory bake (tests, presets) is the same asset.
        const fs::path memory = scratch("memory.btf");
        saveAsset(bakeInMemory(c), memory);
        EXPECT_TRUE(sameBytes(whole, memory));
    }
}

TEST(ShardedBake, ARerunOrAResumedShardWritesTheSamePart) {
    const BakeConfig c = presetConfig("test");
    const fs::path first = scratch("first"), again = scratch("again");
    bakeShard(c, Shard{1, 3}, first, quiet());
    bakeShard(c, Shard{1, 3}, again, quiet());
    EXPECT_TRUE(sameBytes(first, again));
    bakeShard(c, Shard{1, 3}, again, quiet());  // over itself: a retry
    EXPECT_TRUE(sameBytes(first, again));

    const fs::path cut = scratch("cut");
    BakeOptions stop = quiet();
    stop.interruptAfterViews = 3;
    EXPECT_THROW(bakeShard(c, Shard{1, 3}, cut, stop), Interrupted);
    EXPECT_FALSE(fs::exists(cut / "manifest.json")) << "an unfinished part has no manifest";
    EXPECT_TRUE(fs::exists(cut / "view_0007.bin"));  // its third view: 1, 4, 7
    const std::vector<fs::path> parts = {scratch("p0"), cut, scratch("p2")};
    bakeShard(c, Shard{0, 3}, parts[0], quiet());
    bakeShard(c, Shard{2, 3}, parts[2], quiet());
    EXPECT_NE(mergeError(parts).find("manifest.json: missing: the shard has not finished"), std::string::npos)
        << mergeError(parts);
    BakeOptions resume = quiet();
    resume.resume = true;
    const BakeStats s = bakeShard(c, Shard{1, 3}, cut, resume);
    EXPECT_EQ(s.viewsReused, 3);
    EXPECT_EQ(s.viewsTraced, 5);
    EXPECT_TRUE(sameBytes(first, cut));
}

TEST(ShardedBake, TheMergeNamesWhatIsWrongWithTheParts) {
    const BakeConfig c = presetConfig("test");
    const std::vector<fs::path> parts = bakeParts(c, 3, "bad");
    auto contains = [](const std::string& s, const std::string& what) {
        return s.find(what) != std::string::npos ? ::testing::AssertionSuccess()
                                                 : ::testing::AssertionFailure() << s;
    };
    EXPECT_TRUE(
        contains(mergeError({parts[0], parts[2]}),
                 "--merge: 8 of the bake's 23 views are in no part (views 1, 4, 7, 10, 13, 16, 19, 22)"));
    EXPECT_TRUE(contains(mergeError({parts[0], parts[1], parts[1], parts[2]}), "--merge: is given twice"));
    // A part of another bake (another seed).
    BakeConfig other = c;
    other.seed = 8;
    const fs::path foreign = scratch("foreign");
    bakeShard(other, Shard{1, 3}, foreign, quiet());
    EXPECT_TRUE(contains(mergeError({parts[0], foreign, parts[2]}), "config: belongs to another bake"));
    // One changed byte in a view, and a view swapped for another part's file.
    const fs::path broken = scratch("broken");
    fs::copy(parts[2], broken);
    {
        std::fstream f(broken / "view_0005.bin", std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(100);
        f.put('x');
    }
    EXPECT_TRUE(contains(mergeError({parts[0], parts[1], broken}),
                         "view_0005.bin: view 5: its checksum does not match"));
    fs::remove_all(broken);
    fs::copy(parts[2], broken);
    fs::copy_file(parts[2] / "view_0008.bin", broken / "view_0005.bin", fs::copy_options::overwrite_existing);
    EXPECT_TRUE(contains(mergeError({parts[0], parts[1], broken}), "view 5: holds view 8, not 5"));
    fs::remove(broken / "view_0005.bin");
    EXPECT_TRUE(contains(mergeError({parts[0], parts[1], broken}), "view_0005.bin: view 5: missing"));
    // A manifest whose config was edited after the shard ran.
    fs::remove_all(broken);
    fs::copy(parts[2], broken);
    std::string m = readFileBytes(broken / "manifest.json");
    const std::size_t at = m.find("\"samples_per_texel\": 1");
    ASSERT_NE(at, std::string::npos) << m.substr(0, 400);
    m.replace(at, 22, "\"samples_per_texel\": 2");
    writeFileAtomic(broken / "manifest.json", m);
    EXPECT_TRUE(
        contains(mergeError({parts[0], parts[1], broken}), "config_checksum: does not match its config"));
    // Fields of the wrong type, and a view entry that is not one.
    for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
             {"\"version\": 1", "\"version\": \"1\""},
             {"\"view\": 2", "\"view\": \"2\""},
             {"\"format\": \"turf-bake-part\"", "\"format\": 7"}}) {
        fs::remove_all(broken);
        fs::copy(parts[2], broken);
        std::string text = readFileBytes(broken / "manifest.json");
        const std::size_t pos = text.find(from);
        ASSERT_NE(pos, std::string::npos) << from;
        text.replace(pos, from.size(), to);
        writeFileAtomic(broken / "manifest.json", text);
        const std::string e = mergeError({parts[0], parts[1], broken});
        EXPECT_NE(e.find((broken / "manifest.json").string()), std::string::npos) << e;
        EXPECT_TRUE(e.find("not a string") != std::string::npos ||
                    e.find("not an integer") != std::string::npos ||
                    e.find("not a view of this bake") != std::string::npos)
            << e;
    }
    // The merge never writes over a part or a folder that is not an asset.
    const fs::path user = scratch("user");
    fs::create_directories(user);
    std::ofstream(user / "notes.txt") << "mine";
    for (const fs::path& out : {parts[1], parts[1].parent_path(), user}) {
        try {
            mergeShards(parts, out, quiet());
            ADD_FAILURE() << "merged into " << out;
        } catch (const InputError& e) {
            EXPECT_EQ(std::string(e.field()), "-o") << e.what();
        }
    }
    EXPECT_TRUE(fs::exists(parts[1] / "manifest.json"));
    EXPECT_TRUE(fs::exists(user / "notes.txt"));
    // More shards than views is refused (a shard would be empty).
    EXPECT_THROW(bakeShard(c, Shard{0, 24}, scratch("empty"), quiet()), InputError);
    // A folder of something else is never cleared by a shard.
    EXPECT_THROW(bakeShard(c, Shard{0, 3}, user, quiet()), InputError);
    EXPECT_TRUE(fs::exists(user / "notes.txt"));
}

TEST(ShardedTruth, MergedBandsAreByteIdenticalToOneProcess) {
    Scene s = readScene(test::sceneFile("flat_top"));
    s.camera.width = 48;
    s.camera.height = 31;  // not a multiple of 2, 3 or 7
    const BtfAsset asset = loadAsset(s.grass.btf);
    const Frame frame = prepareFrame(s, asset);
    const BakeConfig bake = bakeConfigFromJson(asset.bake, "asset", BakeConfig{});
    TruthOptions opt;
    opt.samplesPerPixel = 2;
    opt.progress = false;
    const fs::path whole = scratch("truth.exr");
    writeExr(whole, renderGroundTruth(frame, bake, opt));
    const std::string key = truthKey("scene", asset.bake.dump(), 48, 31, 2, opt.seed, opt.cull);
    for (int n : {1, 2, 3, 7}) {
        SCOPED_TRACE("N = " + std::to_string(n));
        std::vector<fs::path> parts;
        for (int i = n - 1; i >= 0; --i) {
            const Shard shard{i, n};
            TruthOptions o = opt;
            std::tie(o.rowBegin, o.rowEnd) = shard.band(s.camera.height);
            parts.push_back(scratch("band" + std::to_string(i) + ".exr"));
            writeTruthPart(parts.back(), renderGroundTruth(frame, bake, o), shard, s.camera.height, key);
        }
        const fs::path merged = scratch("merged.exr");
        writeExr(merged, mergeTruthParts(parts));
        EXPECT_EQ(readFileBytes(merged), readFileBytes(whole));
        if (n == 3) {
            auto error = [&](std::vector<fs::path> p) {
                try {
                    mergeTruthParts(p);
                } catch (const InputError& e) {
                    return std::string(e.what());
                }
                return std::string();
            };
            EXPECT_NE(error({parts[0], parts[2]})
                          .find("1 of the 3 shards missing: shard 1 (the first holds rows 10 to 19)"),
                      std::string::npos);
            EXPECT_NE(error({parts[0], parts[1], parts[1], parts[2]}).find("shard 1/3 is also"),
                      std::string::npos);
            const fs::path other = scratch("other.exr");
            writeTruthPart(other, readExrBand(parts[1], "t").rows, Shard{1, 3}, 31, key + "x");
            EXPECT_NE(error({parts[0], other, parts[2]}).find("belongs to another truth"), std::string::npos);
            EXPECT_NE(error({whole}).find("missing: not a part of a sharded truth"), std::string::npos);
        }
    }
}
