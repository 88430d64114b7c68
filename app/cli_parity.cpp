// turf parity: the oracle against the GL back end, in process or through a
// replay kit (docs/parity.md). Errors are reported by main().
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "base/error.h"
#include "base/files.h"
#include "lab/asset_cache.h"
#include "lab/parity.h"
#include "lab/run.h"
#include "scene/frame.h"

namespace turf {

// turf parity SCENE -o DIR, --kit KIT, --compare KIT.
void addParityCommand(CLI::App& app, SetRun setRun) {
    auto* parity = app.add_subcommand(
        "parity", "Compare the oracle with the GL back end (docs/design.md §4, docs/parity.md)");
    static std::string parityScene, parityDir, kitDir, compareDir, clipper = "auto";
    parity->add_option("scene", parityScene, "scene JSON (empty: the default scene)");
    parity->add_option("-o,--output", parityDir, "folder for heat-maps and summary.json");
    parity->add_option(
        "--kit", kitDir,
        "write the scene's fragment replay as a portable kit into this folder (with turf-replay; "
        "needs no GL here)");
    parity
        ->add_option(
            "--clipper", clipper,
            "how the oracle clips for the whole pipeline: auto (llvmpipe's clipper on llvmpipe, so every "
            "pixel is compared; a GPU's guard band elsewhere), llvmpipe, guard-band")
        ->check(CLI::IsMember({"auto", "llvmpipe", "guard-band"}))
        ->capture_default_str();
    parity->add_option(
        "--compare", compareDir,
        "read a kit that turf-replay ran: heat-map and summary.json into -o (default KIT/report)");
    parity->callback([=] {
        setRun([] {
            namespace fs = std::filesystem;
            if (!compareDir.empty()) {
                if (!kitDir.empty() || !parityScene.empty())
                    throw InputError("parity", "--compare", "takes a kit alone (no scene, no --kit)");
                const fs::path out =
                    parityDir.empty() ? fs::path(compareDir) / "report" : fs::path(parityDir);
                ParityReport r = compareParityKit(compareDir, out);
                std::printf("%s\nwrote %s\n", r.summary().c_str(), (out / "summary.json").c_str());
                return r.passes() ? 0 : 2;
            }
            if (kitDir.empty() && parityDir.empty())
                throw InputError("parity", "-o", "give -o DIR (compare here), --kit DIR or --compare KIT");
            Scene s = sceneOrDefault(parityScene);
            Frame frame = loadFrame(s);
            if (!kitDir.empty()) {
                std::error_code ec;
                const fs::path runner = fs::read_symlink("/proc/self/exe", ec).parent_path() / "turf-replay";
                const nlohmann::json about = {
                    {"scene", parityScene.empty() ? "(default)" : parityScene},
                    {"turf_version", TURF_VERSION},
                    {"frame", {{"width", s.camera.width}, {"height", s.camera.height}}}};
                KitScene text{defaultSceneJson(), fs::current_path()};
                if (!parityScene.empty()) {
                    text.json = readFileBytes(parityScene);
                    text.base = fs::absolute(parityScene).parent_path();
                }
                const std::uint64_t n = writeParityKit(frame, kitDir, runner, about, text);
                std::printf(
                    "wrote the replay kit %s (%llu grass fragments); run %s/turf-replay there, then "
                    "turf parity --compare %s\n",
                    kitDir.c_str(), (unsigned long long)n, kitDir.c_str(), kitDir.c_str());
                if (parityDir.empty()) return 0;
            }
            const ParityClipper c = clipper == "llvmpipe"     ? ParityClipper::Llvmpipe
                                    : clipper == "guard-band" ? ParityClipper::GuardBand
                                                              : ParityClipper::Auto;
            ParityReport r = runParity(frame, parityDir, c);
            std::printf("%s\nwrote %s\n", r.summary().c_str(),
                        (std::filesystem::path(parityDir) / "summary.json").c_str());
            return r.passes() ? 0 : 2;  // lab/parity.h says what passes
        });
    });
}

}  // namespace turf
