// The lab's commands: bench, explain, study and budget, each a call into
// lab/. Errors are reported by main().
#include <string>
#include <vector>

#include "app/commands.h"
#include "lab/bench.h"
#include "lab/budget.h"
#include "lab/explain.h"
#include "lab/study.h"

namespace turf {

void addLabCommands(CLI::App& app, SetRun setRun) {
    auto* bench = app.add_subcommand("bench", "Speed figures, each against its reference, as ratios");
    static bool quick = false;
    static std::string benchJson;
    bench->add_flag("--quick", quick, "small sizes and few repeats");
    bench->add_option("--json", benchJson, "also write the figures as JSON");
    bench->callback([=] { setRun([] { return runBench(quick, benchJson); }); });

    auto* explain = app.add_subcommand("explain", "Write an HTML walk-through of the algorithm on real data");
    static std::string explainScene, explainDir, explainPreset = "demo";
    explain->add_option("scene", explainScene, "scene JSON (empty: the default scene)");
    explain->add_option("--preset", explainPreset, "the tile to bake and explain")->capture_default_str();
    explain->add_option("-o,--output", explainDir, "output folder (index.html and its images)")->required();
    static int explainSpp = 16;
    explain->add_option("--spp", explainSpp, "paths per pixel of the ground truth in the last step")
        ->check(CLI::Range(1, 1 << 16))
        ->capture_default_str();
    explain->callback(
        [=] { setRun([] { return runExplain(explainScene, explainPreset, explainDir, explainSpp); }); });

    auto* study =
        app.add_subcommand("study", "What accuracy costs in time: every knob against the ground truth");
    static bool studyQuick = false;
    static std::string studyDir;
    static int studyRepeats = 0;
    static std::vector<std::string> studyScenes, studyKnobs;
    study->add_flag("--quick", studyQuick, "the test tile, small frames, few repeats");
    study
        ->add_option("--repeats", studyRepeats,
                     "timed runs per row, the median kept (default: 3 quick, 5 full)")
        ->check(CLI::Range(1, 100));
    study->add_option("--scene", studyScenes, "a scene file, or a built-in scene by name (repeatable)");
    study->add_option(
        "--knob", studyKnobs,
        "only this knob's rows, e.g. combined or pyramid (repeatable; the sections beyond the rows "
        "are left out)");
    study->add_option("-o,--output", studyDir, "output folder (study.csv, study.md)")->required();
    study->callback([=] {
        setRun([] { return runStudy(studyQuick, studyDir, studyRepeats, studyScenes, studyKnobs); });
    });

    auto* budget = app.add_subcommand(
        "budget",
        "Where the error against the truth comes from: each approximation alone (docs/design.md §6)");
    static BudgetOptions budgetOpt;
    static std::string budgetDir;
    budget->add_flag("--quick", budgetOpt.quick, "a small bake and few samples (the test)");
    budget->add_option("--scene", budgetOpt.scenes, "a scene file, or a built-in scene by name (repeatable)");
    budget->add_flag("--turned", budgetOpt.turnedTiles,
                     "turned tiling: the bakes' turned context, every scene's grass.tiling \"turned\"");
    budget->add_option("-o,--output", budgetDir, "output folder (budget.md, budget.csv, budget.png)")
        ->required();
    budget->callback([=] {
        setRun([] {
            budgetOpt.dir = budgetDir;
            return runBudget(budgetOpt);
        });
    });
}

}  // namespace turf
