// The whole bake: tile -> acquisition (per view, checkpointed) -> PCA per
// channel -> the asset folder. Interruptible (SIGINT/SIGTERM) and resumable:
// each finished view is kept in DIR.partial/ and a resumed bake reuses them,
// giving the same bytes as an uninterrupted one.
//
// Sharded (docs/design.md §1.5): shard I of N traces the views v with
// v mod N = I into a part folder (view files and a manifest, no
// compression); the merge checks that the parts are one bake, every view
// exactly once and none corrupt, and compresses them, streaming the view
// files. A one-process bake is shard 0 of 1 and that merge, so a merged
// asset has the same bytes as a one-process bake for any N.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bake/bake_config.h"
#include "base/shard.h"
#include "btf/asset.h"

namespace turf {

struct BakeOptions {
    bool resume = false;
    bool progress = true;  // a progress line with rate and ETA (base/progress.h)
    // Tests: behave as if a signal arrived after this many views (-1: never).
    int interruptAfterViews = -1;
};

struct BakeStats {
    double acquisitionSeconds = 0, compressionSeconds = 0;
    std::uint64_t rays = 0;
    int viewsTraced = 0, viewsReused = 0;
};

// Bakes into `dir` (written atomically). Throws Interrupted when a signal
// arrived; the checkpoints stay for --resume.
BakeStats bakeAsset(const BakeConfig& config, const std::filesystem::path& dir, const BakeOptions& options);

// Traces one shard's views into the folder `part` (created; a folder that
// holds anything but a part's files is refused). The part's files are the
// same bytes on every run; with options.resume the views it already holds
// are kept. Throws Interrupted (the finished views stay).
BakeStats bakeShard(const BakeConfig& config, Shard shard, const std::filesystem::path& part,
                    const BakeOptions& options);

// Checks the parts and compresses them into `dir` (written atomically).
// Every problem is an InputError naming the part and what is wrong.
BakeStats mergeShards(const std::vector<std::filesystem::path>& parts, const std::filesystem::path& dir,
                      const BakeOptions& options);

// The asset in memory, without checkpoints (tests and presets in scenes).
BtfAsset bakeInMemory(const BakeConfig& config, BakeStats* stats = nullptr);

}  // namespace turf
