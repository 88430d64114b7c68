// The scene -> asset -> frame sequence every command runs, in one place.
// A scene's grass.btf is a path (loaded) or preset:NAME (baked once into a
// cache folder: $TURF_CACHE, else $XDG_CACHE_HOME/turf, else ~/.cache/turf,
// keyed by the preset's config, and reused after that).
#pragma once

#include <string>

#include "bake/bake_config.h"
#include "btf/asset.h"
#include "scene/frame.h"
#include "scene/scene.h"

namespace turf {

// An error in the asset names the scene file and its grass.btf first, then
// what is wrong inside the asset: "scene.json: grass.btf: <asset error>".
BtfAsset loadGrassAsset(const Scene& scene, bool quiet = false);
BtfAsset loadGrassAsset(const std::string& btf, bool quiet = false);
std::string cacheFolder();
// The asset baked from `config`, from the cache folder when an earlier run
// baked it (the folder is named by `label`, the asset version and a
// checksum of the config), else baked there once; `what` names it in the
// line that says so ("preset \"demo\"").
BtfAsset cachedBake(const BakeConfig& config, const std::string& label, const std::string& what,
                    bool quiet = false);

// The scene's asset and the frame prepared from it; `asset` (optional)
// receives the asset too (the ground truth needs its bake config).
Frame loadFrame(const Scene& scene, BtfAsset* asset = nullptr, bool quiet = false);

}  // namespace turf
