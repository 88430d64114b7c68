// turf: a thin command line over the libraries (STYLE.md habit 12).
#include <cstdio>
#include <memory>

#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "base/error.h"
#include "base/interrupt.h"

int main(int argc, char** argv) {
    turf::installInterruptHandlers();  // first: a signal during start-up is handled too
    CLI::App app{"turf: real-time grass rendering with a BTF (Shah, Kontkanen, Pattanaik 2005)"};
    app.require_subcommand(1);
    int threads = 0;
    app.add_option("--threads", threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 1024));
    std::function<int()> run;
    auto setRun = [&](std::function<int()> f) { run = std::move(f); };
    turf::addBakeCommands(app, setRun);
    turf::addRenderCommands(app, setRun);
    app.fallthrough();
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      std::size_t(threads));
    try {
        return run ? run() : 0;
    } catch (const turf::InputError& e) {
        std::fprintf(stderr, "turf: %s\n", e.what());
        return 1;
    } catch (const turf::Interrupted&) {
        std::fprintf(stderr, "\nturf: interrupted; nothing was written (a bake resumes with --resume)\n");
        return 130;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "turf: %s\n", e.what());
        return 1;
    }
}
