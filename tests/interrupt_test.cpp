// SIGINT and SIGTERM in the middle of real work: the command exits 130,
// leaves no output and no temporary file, and a bake resumes to the same
// bytes as one that was never interrupted.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <thread>

#include <gtest/gtest.h>

#include "base/files.h"

namespace fs = std::filesystem;

namespace {

// Runs turf with `args`. With `sig`, sends it `delayMs` after turf printed
// its first line (it has started real work by then); `answered` gets the
// seconds from the signal to the exit. Returns the exit status (128 +
// signal when killed).
int runTurf(const std::vector<std::string>& args, int sig = 0, int delayMs = 0, double* answered = nullptr) {
    int out[2];
    if (pipe(out) != 0) return -1;
    pid_t pid = fork();
    if (pid == 0) {
        std::vector<char*> argv;
        std::string bin = TURF_BINARY;
        argv.push_back(bin.data());
        std::vector<std::string> copy = args;
        for (auto& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        int devnull = ::open("/dev/null", O_WRONLY);
        dup2(out[1], 1);
        dup2(devnull, 2);
        close(out[0]);
        execv(bin.c_str(), argv.data());
        _exit(127);
    }
    close(out[1]);
    if (sig) {
        char c;
        while (read(out[0], &c, 1) == 1 && c != '\n') {
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
        kill(pid, sig);
    }
    const auto signalled = std::chrono::steady_clock::now();
    char buf[256];
    while (read(out[0], buf, sizeof buf) > 0) {
    }
    close(out[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (answered)
        *answered = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

fs::path scratch(const std::string& name) {
    fs::path p = fs::temp_directory_path() / ("turf_interrupt_" + std::to_string(::getpid())) / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p;
}

// Every long loop polls between units short enough that a signal is
// answered within a second (issue 31); sanitized builds run several times
// slower.
#ifdef TURF_SANITIZED_BUILD
constexpr double kAnswerSeconds = 3.0;
#else
constexpr double kAnswerSeconds = 1.0;
#endif

bool noTemporaries(const fs::path& dir) {
    for (auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos) return false;
    return true;
}

}  // namespace

TEST(Interrupt, BakeLeavesNoAssetAndResumesToTheSameBytes) {
    // The test preset with more samples: long enough (~2 s) to interrupt.
    fs::path cfg = scratch("slow.json");
    std::ofstream(cfg) << R"({"samples_per_texel": 24, "effects": {"bounces": 1}})";
    fs::path whole = scratch("whole.btf"), cut = scratch("cut.btf");
    ASSERT_EQ(runTurf({"bake", "--preset", "test", "--config", cfg, "-o", whole}), 0);
    for (int sig : {SIGINT, SIGTERM}) {
        fs::remove_all(cut);
        fs::remove_all(cut.string() + ".partial");
        double answered = 0;
        EXPECT_EQ(runTurf({"bake", "--preset", "test", "--config", cfg, "-o", cut}, sig, 300, &answered), 130)
            << sig;
        EXPECT_LT(answered, kAnswerSeconds) << sig;
        EXPECT_FALSE(fs::exists(cut)) << "an interrupted bake must leave no asset";
        EXPECT_TRUE(noTemporaries(cut.parent_path()));
        EXPECT_TRUE(fs::exists(cut.string() + ".partial")) << "its finished views stay for --resume";
    }
    ASSERT_EQ(runTurf({"bake", "--preset", "test", "--config", cfg, "--resume", "-o", cut}), 0);
    for (auto& e : fs::directory_iterator(whole)) {
        if (e.path().filename() == "timing.json") continue;
        EXPECT_TRUE(turf::readFileBytes(e.path()) == turf::readFileBytes(cut / e.path().filename()))
            << e.path().filename();
    }
}

TEST(Interrupt, RenderWritesNothing) {
    // A large frame of a test scene: a few seconds of work.
    fs::path scene = scratch("big.json");
    std::string src = turf::readFileBytes(fs::path(TURF_SOURCE_DIR) / "tests" / "scenes" / "crest.json");
    src.replace(src.find("\"width\": 240"), 12, "\"width\": 4000");
    src.replace(src.find("\"height\": 160"), 13, "\"height\": 3000");
    auto data = fs::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf";
    src.replace(src.find("../data/small.btf"), 17, data.string());
    std::ofstream(scene) << src;
    fs::path png = scratch("big.png");
    double answered = 0;
    EXPECT_EQ(runTurf({"render", scene, "-o", png}, SIGTERM, 200, &answered), 130);
    EXPECT_LT(answered, kAnswerSeconds);
    EXPECT_FALSE(fs::exists(png));
    EXPECT_TRUE(noTemporaries(png.parent_path()));
}

TEST(Interrupt, TruthWritesNothing) {
    // The occluders scene at 64 paths per pixel: tens of seconds of tracing.
    fs::path scene = scratch("truth.json");
    std::string src = turf::readFileBytes(fs::path(TURF_SOURCE_DIR) / "tests" / "scenes" / "occluders.json");
    auto data = fs::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf";
    src.replace(src.find("../data/small.btf"), 17, data.string());
    std::ofstream(scene) << src;
    fs::path exr = scratch("truth.exr");
    double answered = 0;
    EXPECT_EQ(runTurf({"truth", scene, "-o", exr, "--spp", "64"}, SIGINT, 300, &answered), 130);
    EXPECT_LT(answered, kAnswerSeconds);
    EXPECT_FALSE(fs::exists(exr));
    EXPECT_TRUE(noTemporaries(exr.parent_path()));
}

// Planning a field of 16 million tiles takes seconds: SIGTERM during it is
// answered within a second (it took 50 s before the planner polled).
TEST(Interrupt, TruthPlanningAnswersWithinASecond) {
    fs::path scene = scratch("meadow.json");
    auto data = fs::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf";
    std::ofstream(scene) << R"({ "camera": { "position": [0, -3, 1.5], "look_at": [0, 0, 1.4], "far": 800 },
        "terrain": { "kind": "plane", "size": [4000, 4000], "resolution": [4, 4] },
        "grass": { "btf": ")"
                         << data.string() << R"(", "tile_size": 0.25 } })";
    fs::path exr = scratch("meadow.exr");
    double answered = 0;
    EXPECT_EQ(runTurf({"truth", scene, "-o", exr, "--spp", "1"}, SIGTERM, 300, &answered), 130);
    EXPECT_LT(answered, kAnswerSeconds);
    EXPECT_FALSE(fs::exists(exr));
}

TEST(BadInput, ExitOneWithOneLineAndNoOutput) {
    fs::path scene = scratch("bad.json");
    std::ofstream(scene) << R"({"camera": {"position": [0, -3, 1], "look_at": [0, 0, 0], "near": "close"}})";
    fs::path png = scratch("never.png");
    EXPECT_EQ(runTurf({"render", scene, "-o", png}), 1);
    EXPECT_FALSE(fs::exists(png));
    fs::path asset = scratch("notanasset.btf");
    fs::create_directories(asset);
    EXPECT_EQ(runTurf({"info", asset}), 1);
    EXPECT_EQ(runTurf({"bake", "--preset", "enormous", "-o", scratch("x.btf")}), 1);
}
