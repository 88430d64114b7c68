#include "lab/asset_cache.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bake/bake.h"
#include "base/error.h"
#include "base/files.h"

namespace turf {

namespace fs = std::filesystem;

std::string cacheFolder() {
    if (const char* c = std::getenv("TURF_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/turf";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/turf";
    return ".turf-cache";
}

BtfAsset loadGrassAsset(const std::string& btf, bool quiet) {
    if (btf.rfind("preset:", 0) != 0) return loadAsset(btf);
    std::string name = btf.substr(7);
    BakeConfig c = presetConfig(name);
    std::string cfg = toJson(c).dump();
    fs::path dir =
        fs::path(cacheFolder()) / ("preset-" + name + "-" + checksumHex(cfg.data(), cfg.size()) + ".btf");
    if (!fs::exists(dir / "manifest.json")) {
        if (!quiet)
            std::fprintf(stderr, "turf: baking preset \"%s\" into %s (once)\n", name.c_str(), dir.c_str());
        fs::create_directories(dir.parent_path());
        BakeOptions opt;
        opt.resume = true;
        opt.progress = !quiet;
        bakeAsset(c, dir, opt);
    }
    return loadAsset(dir);
}

}  // namespace turf
