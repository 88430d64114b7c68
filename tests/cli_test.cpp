// The command line as a user meets it: global options after the command,
// outputs that are what their names say, one exit code for every user error,
// did-you-mean for commands and options, --version, messages that name the
// scene file and field that led to a bad asset. Each runs the real binary.
#include <sys/wait.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "raster/wide_grass.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
    int status = -1;
    std::string output;  // stdout and stderr together
};

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

Outcome runTurf(const std::vector<std::string>& args) {
    std::string cmd = quote(TURF_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd += " 2>&1";
    Outcome r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
    int st = pclose(p);
    r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return r;
}

fs::path scratch(const std::string& name) {
    fs::path d = fs::temp_directory_path() / ("turf_cli_" + std::to_string(::getpid()));
    fs::create_directories(d);
    fs::remove_all(d / name);
    return d / name;
}

std::string scene(const std::string& name) {
    return turf::test::sceneFile(name).string();
}

bool isPng(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    char magic[4] = {};
    f.read(magic, 4);
    return magic[1] == 'P' && magic[2] == 'N' && magic[3] == 'G';
}
bool isExr(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    unsigned char magic[4] = {};
    f.read(reinterpret_cast<char*>(magic), 4);
    return magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01;
}

}  // namespace

TEST(Cli, GlobalOptionsWorkAfterTheCommand) {
    const fs::path out = scratch("after.png");
    Outcome r = runTurf({"render", scene("flat_top"), "--threads", "2", "-o", out.string()});
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_TRUE(isPng(out));
    const fs::path before = scratch("before.png");
    EXPECT_EQ(runTurf({"--threads", "1", "render", scene("flat_top"), "-o", before.string()}).status, 0);
}

TEST(Cli, OutputsAreWhatTheirNamesSay) {
    const fs::path exr = scratch("out.exr"), png = scratch("OUT.PNG");
    EXPECT_EQ(runTurf({"render", scene("flat_top"), "-o", exr.string()}).status, 0);
    EXPECT_TRUE(isExr(exr)) << "-o out.exr must write an EXR";
    EXPECT_EQ(runTurf({"render", scene("flat_top"), "-o", png.string()}).status, 0);
    EXPECT_TRUE(isPng(png));
    for (const char* bad : {"out.jpg", "out", "out.exr.tmp"}) {
        const fs::path p = scratch(bad);
        Outcome r = runTurf({"render", scene("flat_top"), "-o", p.string()});
        EXPECT_EQ(r.status, 1) << bad;
        EXPECT_NE(r.output.find(".png"), std::string::npos)
            << "names the extensions turf writes: " << r.output;
        EXPECT_FALSE(fs::exists(p)) << bad;
    }
    Outcome v =
        runTurf({"view", scene("flat_top"), "--frames", "1", "--screenshot", scratch("v.bmp").string()});
    EXPECT_EQ(v.status, 1) << "the viewer's screenshot follows the same rule: " << v.output;
    EXPECT_EQ(v.output.find("effects:"), std::string::npos)
        << "refused before loading the scene: " << v.output;
    Outcome t = runTurf({"truth", scene("flat_top"), "-o", scratch("truth.tif").string()});
    EXPECT_EQ(t.status, 1) << "truth follows the same rule";
    EXPECT_EQ(t.output.find("planting"), std::string::npos) << "refused before any work: " << t.output;
}

TEST(Cli, EveryUserErrorExitsOne) {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"rendr", scene("flat_top")},
             {},
             {"render"},
             {"render", scene("flat_top"), "--frobnicate"},
             {"--threads", "abc", "render", scene("flat_top"), "-o", "x.png"},
             {"render", scene("flat_top"), "--backend", "vulkan", "-o", "x.png"}}) {
        Outcome r = runTurf(args);
        EXPECT_EQ(r.status, 1) << r.output;
        EXPECT_EQ(r.output.rfind("turf: ", 0), 0u) << "one line starting turf: " << r.output;
    }
}

// The lanes: a width the CPU lacks is refused by name before any work, and
// auto falls back to the widest the CPU runs, the same bytes
// (TURF_LANES_CPU plays an older CPU: x86-64-v3 one with AVX2 and without
// AVX-512, x86-64 one with neither).
TEST(Cli, LanesTheCpuLacksAreRefusedAndAutoFallsBack) {
    const fs::path a = scratch("lanes_auto.png"), b = scratch("lanes_baseline.png"),
                   v3 = scratch("lanes_v3.png"), c = scratch("lanes_16.png");
    Outcome fast = runTurf({"render", scene("flat_top"), "-o", a.string()});
    ASSERT_EQ(fast.status, 0) << fast.output;
    ASSERT_EQ(setenv("TURF_LANES_CPU", "x86-64", 1), 0);
    Outcome slow = runTurf({"render", scene("flat_top"), "-o", b.string()});
    Outcome refused8 = runTurf({"render", scene("flat_top"), "--lanes", "8", "-o", c.string()});
    ASSERT_EQ(setenv("TURF_LANES_CPU", "x86-64-v3", 1), 0);
    Outcome avx2 = runTurf({"render", scene("flat_top"), "-o", v3.string()});
    Outcome refused = runTurf({"render", scene("flat_top"), "--lanes", "16", "-o", c.string()});
    unsetenv("TURF_LANES_CPU");
    ASSERT_EQ(slow.status, 0) << slow.output;
    EXPECT_EQ(slow.output.find("lanes,"), std::string::npos) << "one fragment at a time: " << slow.output;
    ASSERT_EQ(avx2.status, 0) << avx2.output;
    if (turf::raster::grassLanesRun(8) && turf::raster::autoGrassLanes() >= 8) {
        EXPECT_NE(avx2.output.find("up to 8 lanes"), std::string::npos) << "AVX2: 8 lanes: " << avx2.output;
    }
    auto bytes = [](const fs::path& p) {
        std::ifstream f(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(f)), {});
    };
    EXPECT_FALSE(bytes(a).empty());
    EXPECT_EQ(bytes(a), bytes(b)) << "auto's width changes no byte";
    EXPECT_EQ(bytes(a), bytes(v3)) << "auto's width changes no byte";
    EXPECT_EQ(refused.status, 1) << refused.output;
    EXPECT_NE(refused.output.find("--lanes"), std::string::npos) << refused.output;
    EXPECT_NE(refused.output.find("AVX-512"), std::string::npos) << refused.output;
    EXPECT_EQ(refused8.status, 1) << refused8.output;
    EXPECT_NE(refused8.output.find("AVX2"), std::string::npos) << refused8.output;
    EXPECT_FALSE(fs::exists(c)) << "nothing written";
    Outcome odd = runTurf({"render", scene("flat_top"), "--lanes", "2", "-o", c.string()});
    EXPECT_EQ(odd.status, 1) << odd.output;
}

TEST(Cli, DidYouMeanForCommandsAndOptions) {
    Outcome c = runTurf({"rendr", scene("flat_top")});
    EXPECT_NE(c.output.find("did you mean \"render\""), std::string::npos) << c.output;
    Outcome o = runTurf({"render", scene("flat_top"), "--ouput", "x.png"});
    EXPECT_NE(o.output.find("did you mean --output"), std::string::npos) << o.output;
    Outcome t = runTurf({"--threads", "abc", "demo"});
    EXPECT_NE(t.output.find("whole number"), std::string::npos) << t.output;
}

// Errors that point at the fix (issue 31, item 8): a wrong value of a flag
// typed right suggests no flag; a preset typo gets the preset; --merge
// with no part before the next option says so; --spp is refused before any
// planting, without "turf: turf truth:"; a pixel outside the image gives
// the image's size.
TEST(Cli, ErrorsPointAtTheFix) {
    Outcome samples = runTurf({"render", scene("flat_top"), "--samples", "8", "-o", "x.png"});
    EXPECT_EQ(samples.status, 1) << samples.output;
    EXPECT_NE(samples.output.find("--samples"), std::string::npos) << samples.output;
    EXPECT_EQ(samples.output.find("did you mean"), std::string::npos) << samples.output;
    Outcome preset = runTurf({"bake", "--preset", "dmeo", "-o", scratch("p.btf").string()});
    EXPECT_EQ(preset.status, 1) << preset.output;
    EXPECT_NE(preset.output.find("did you mean \"demo\""), std::string::npos) << preset.output;
    for (const char* cmd : {"bake", "truth"}) {
        Outcome merge = runTurf({cmd, "--merge", "-o", scratch("m.exr").string()});
        EXPECT_EQ(merge.status, 1) << merge.output;
        EXPECT_NE(merge.output.find("--merge: names no part before -o"), std::string::npos) << merge.output;
    }
    Outcome spp = runTurf({"truth", scene("flat_top"), "--spp", "0", "-o", scratch("t.exr").string()});
    EXPECT_EQ(spp.status, 1) << spp.output;
    EXPECT_NE(spp.output.find("--spp"), std::string::npos) << spp.output;
    EXPECT_EQ(spp.output.find("planting"), std::string::npos) << "refused before any work: " << spp.output;
    EXPECT_EQ(spp.output.find("turf: turf"), std::string::npos) << spp.output;
    Outcome pixel = runTurf({"trace", scene("flat_top"), "--pixel", "5000,3"});
    EXPECT_EQ(pixel.status, 1) << pixel.output;
    EXPECT_NE(pixel.output.find(" x "), std::string::npos) << "the image's size: " << pixel.output;
}

TEST(Cli, VersionAndHelpExitZero) {
    Outcome v = runTurf({"--version"});
    EXPECT_EQ(v.status, 0);
    EXPECT_EQ(v.output.rfind("turf ", 0), 0u) << v.output;
    EXPECT_NE(v.output.find("format turf-btf version"), std::string::npos) << v.output;
    Outcome h = runTurf({"render", "--help"});
    EXPECT_EQ(h.status, 0);
    EXPECT_NE(h.output.find("--threads"), std::string::npos) << "help lists the global options";
    EXPECT_NE(h.output.find("=cpu"), std::string::npos) << "help shows defaults";
}

TEST(Cli, AFolderWhereAFileIsExpectedSaysSo) {
    Outcome r = runTurf({"render", fs::temp_directory_path().string(), "-o", scratch("x.png").string()});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("folder"), std::string::npos) << r.output;
}

TEST(Cli, AssetErrorsNameTheSceneFileAndField) {
    // A scene whose grass.btf is missing, not an asset, or a preset typo.
    const fs::path dir = scratch("assets");
    fs::create_directories(dir / "empty.btf");
    for (const std::string& btf :
         {std::string("missing.btf"), std::string("empty.btf"), std::string("preset:papr")}) {
        const fs::path s = dir / "scene.json";
        std::ofstream(s)
            << R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0], "width": 32, "height": 24},
                               "grass": {"btf": ")"
            << btf << R"("}})";
        Outcome r = runTurf({"render", s.string(), "-o", (dir / "x.png").string()});
        EXPECT_EQ(r.status, 1) << btf;
        EXPECT_NE(r.output.find(s.string() + ": grass.btf: "), std::string::npos) << btf << ": " << r.output;
        if (btf == "missing.btf") {
            EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
        }
        if (btf == "empty.btf") {
            EXPECT_NE(r.output.find("has no manifest.json"), std::string::npos) << r.output;
        }
        if (btf == "preset:papr") {
            EXPECT_NE(r.output.find("test, demo, paper, best"), std::string::npos) << r.output;
            EXPECT_EQ(r.output.find("--preset"), std::string::npos) << "no --preset was given: " << r.output;
        }
        EXPECT_FALSE(fs::exists(dir / "x.png"));
    }
}

// `turf compare`: an image against itself is exact, with the silhouettes in
// agreement; against a truth it names both scores; a size mismatch or a
// file without colour is one line and exit 1.
TEST(Cli, CompareScoresColourAndSilhouettes) {
    const fs::path a = scratch("cmp_a.exr"), small = scratch("cmp_small.exr");
    ASSERT_EQ(runTurf({"render", scene("crest"), "-o", a.string()}).status, 0);
    Outcome same = runTurf({"compare", a.string(), a.string()});
    EXPECT_EQ(same.status, 0) << same.output;
    EXPECT_NE(same.output.find("colour: rmse 0.00000"), std::string::npos) << same.output;
    EXPECT_NE(same.output.find("iou 1.0000"), std::string::npos) << same.output;
    // A smaller frame of the same scene: refused, naming the file and the size.
    const fs::path json = scratch("small.json");
    {
        std::ifstream in(scene("crest"));
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string from = "\"width\": 240, \"height\": 160";
        ASSERT_NE(text.find(from), std::string::npos);
        text.replace(text.find(from), from.size(), "\"width\": 120, \"height\": 80");
        const std::string btf = "\"../data/small.btf\"";
        text.replace(text.find(btf), btf.size(),
                     "\"" + (turf::test::sourceDir() / "tests/data/small.btf").string() + "\"");
        std::ofstream(json) << text;
    }
    ASSERT_EQ(runTurf({"render", json.string(), "-o", small.string()}).status, 0);
    Outcome mismatch = runTurf({"compare", a.string(), small.string()});
    EXPECT_EQ(mismatch.status, 1) << mismatch.output;
    EXPECT_NE(mismatch.output.find("size"), std::string::npos) << mismatch.output;
    Outcome missing = runTurf({"compare", a.string(), scratch("nothing.exr").string()});
    EXPECT_EQ(missing.status, 1) << missing.output;
}
