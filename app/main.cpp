// turf: a thin command line over the libraries (parse, call, report).
// Every user error, on the command line or in a file, is one line
// "turf: file: field: what is wrong" and exit 1; an interrupt exits 130.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "base/error.h"
#include "base/interrupt.h"
#include "base/json_reader.h"
#include "btf/asset.h"

namespace {

// "turf rendr": the nearest command by edit distance, as for scene keys.
bool unknownCommand(const CLI::App& app, int argc, char** argv) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("-", 0) == 0) {
            if ((a == "--threads" || a == "--gl-device") && i + 1 < argc) ++i;  // its value
            continue;
        }
        std::vector<std::string> names;
        for (const CLI::App* sub : app.get_subcommands({})) {
            if (sub->get_name() == a) return false;
            names.push_back(sub->get_name());
        }
        const std::string best = turf::nearestWord(a, names, 3);  // 3 edits, as before
        std::string hint = best.empty() ? "" : "; did you mean \"" + best + "\"?";
        std::fprintf(stderr, "turf: %s: unknown command%s (turf --help lists them)\n", a.c_str(),
                     hint.c_str());
        return true;
    }
    return false;
}

// "--ouput": the nearest option of the command given (or of turf itself).
std::string optionHint(const CLI::App& app, int argc, char** argv, const std::string& message) {
    const CLI::App* cmd = &app;
    for (int i = 1; i < argc; ++i)
        for (const CLI::App* sub : app.get_subcommands({}))
            if (sub->get_name() == argv[i]) cmd = sub;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--", 0) != 0 || message.find(a) == std::string::npos) continue;
        // A flag typed right whose value is wrong needs no suggestion.
        const std::string name = a.substr(0, a.find('='));
        std::vector<std::string> flags;
        for (const CLI::App* owner : {cmd, &app})
            for (const CLI::Option* o : owner->get_options())
                for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
        if (std::find(flags.begin(), flags.end(), name) != flags.end()) continue;
        const std::string best = turf::nearestWord(name, flags, 3);
        if (!best.empty()) return "; did you mean " + best + "?";
    }
    return "";
}

}  // namespace

int main(int argc, char** argv) {
    turf::installInterruptHandlers();  // first: a signal during start-up is handled too
    CLI::App app{"turf: real-time grass rendering with a BTF (Shah, Kontkanen, Pattanaik 2005)"};
    app.require_subcommand(1);
    // Global options are accepted before or after the command: subcommands
    // made after this inherit fallthrough to the parent's options.
    app.fallthrough();
    int threads = 0;
    app.add_option("--threads", threads,
                   "worker threads, any command (0 = all cores; the bits do not depend on it)")
        ->check(CLI::Validator(
            [](std::string& v) -> std::string {
                char* end = nullptr;
                const long n = std::strtol(v.c_str(), &end, 10);
                if (v.empty() || *end != '\0' || n < 0 || n > 1024)
                    return "must be a whole number from 0 to 1024, got \"" + v + "\"";
                return "";
            },
            "0..1024"))
        ->capture_default_str();
    int glDevice = -1;
    app.add_option("--gl-device", glDevice,
                   "the EGL device off-screen GL uses, any command (default: $TURF_GL_DEVICE, else 0)")
        ->check(CLI::Range(0, 64));
    app.set_version_flag("--version", std::string("turf ") + TURF_VERSION + " (BTF asset format " +
                                          turf::kAssetFormat + " version " +
                                          std::to_string(turf::kAssetVersion) + ")");
    std::function<int()> run;
    auto setRun = [&](std::function<int()> f) { run = std::move(f); };
    turf::addBakeCommands(app, setRun);
    turf::addRenderCommands(app, setRun);
    turf::addParityCommand(app, setRun);
    turf::addTruthCommand(app, setRun);
    turf::addLabCommands(app, setRun);
    turf::addCompareCommands(app, setRun);
    for (CLI::App* sub : app.get_subcommands({}))
        sub->footer(
            "Global options, before or after the command:\n  --threads N   worker threads (0 = all cores; "
            "the output bits do not depend on N)\n  --gl-device N the EGL device for off-screen GL (default "
            "$TURF_GL_DEVICE, else 0)\n  --version     turf's version");
    if (unknownCommand(app, argc, argv)) return 1;
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every command-line error exits 1, as
        // every other user error does.
        if (e.get_exit_code() == 0) return app.exit(e);
        std::fprintf(stderr, "turf: %s%s (--help lists the options)\n", e.what(),
                     optionHint(app, argc, argv, e.what()).c_str());
        return 1;
    }
    // gpu/gl_context.cpp reads the device from the environment.
    if (glDevice >= 0) setenv("TURF_GL_DEVICE", std::to_string(glDevice).c_str(), 1);
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(threads));
    try {
        return run ? run() : 0;
    } catch (const turf::InputError& e) {
        std::fprintf(stderr, "turf: %s\n", e.what());
        return 1;
    } catch (const turf::Interrupted& e) {
        std::fprintf(stderr, "\nturf: interrupted; %s\n", e.what());
        return 130;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "turf: %s\n", e.what());
        return 1;
    }
}
