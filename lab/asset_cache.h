// Resolves a scene's grass.btf: a path is loaded; preset:NAME is baked once
// into a cache folder ($TURF_CACHE, else $XDG_CACHE_HOME/turf, else
// ~/.cache/turf) keyed by the preset's config, and reused after that.
#pragma once

#include <string>

#include "btf/asset.h"

namespace turf {

BtfAsset loadGrassAsset(const std::string& btf, bool quiet = false);
std::string cacheFolder();

}  // namespace turf
