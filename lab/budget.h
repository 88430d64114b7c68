// `turf budget`: where the error against the ground truth comes from
// (docs/design.md §6). Per scene, a chain of images from the render to the
// truth, each one approximation closer:
//   render (PCA)  ->  uncompressed BTF  ->  tile truth at the BTF's texels
//   ->  tile truth per pixel  ->  full truth
// (truth/tile_truth.h). Each step's RMSE is one term: PCA truncation,
// direction sampling and interpolation, texel resolution and resampling, the
// proxy approximation (curvature, silhouettes, occlusion, what the tile does
// not have). The noise of each image (two seeds of the truth, the bake and
// the tile truths) is measured and removed in quadrature, and the terms,
// added in quadrature, are set against the measured total. Writes
// budget.md, budget.csv, budget.gp and budget.png into `dir`.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace turf {

struct BudgetOptions {
    bool quick = false;  // small bake and few samples (the test)
    std::filesystem::path dir = "docs/study";
    std::vector<std::string> scenes;  // empty: the study scenes
    // Turned tiling (docs/design.md §1.4): the bakes' turned context and
    // every scene's grass.tiling "turned"; the truth plants the same turns.
    bool turnedTiles = false;
};

int runBudget(const BudgetOptions& options);

}  // namespace turf
