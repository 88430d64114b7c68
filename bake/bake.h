// The whole bake: tile -> acquisition (per view, checkpointed) -> PCA per
// channel -> the asset folder. Interruptible (SIGINT/SIGTERM) and resumable:
// each finished view is kept in DIR.partial/ and a resumed bake reuses them,
// giving the same bytes as an uninterrupted one.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

#include "bake/bake_config.h"
#include "btf/asset.h"

namespace turf {

struct BakeOptions {
    bool resume = false;
    bool progress = true;  // a progress line with rate and ETA on a terminal
    // Tests: behave as if a signal arrived after this many views (-1: never).
    int interruptAfterViews = -1;
};

struct BakeStats {
    double acquisitionSeconds = 0, compressionSeconds = 0;
    std::uint64_t rays = 0;
    int viewsReused = 0;
};

// Bakes into `dir` (written atomically). Throws Interrupted when a signal
// arrived; the checkpoints stay for --resume.
BakeStats bakeAsset(const BakeConfig& config, const std::filesystem::path& dir, const BakeOptions& options);

// The asset in memory, without checkpoints (tests and presets in scenes).
BtfAsset bakeInMemory(const BakeConfig& config, BakeStats* stats = nullptr);

}  // namespace turf
