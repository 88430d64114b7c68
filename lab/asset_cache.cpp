#include "lab/asset_cache.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "bake/bake.h"
#include "base/error.h"
#include "base/files.h"
#include "scene/frame.h"

namespace turf {

namespace fs = std::filesystem;

std::string cacheFolder() {
    if (const char* c = std::getenv("TURF_CACHE"); c && *c) return c;
    if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/turf";
    if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/turf";
    return ".turf-cache";
}

BtfAsset cachedBake(const BakeConfig& c, const std::string& label, const std::string& what, bool quiet) {
    std::string cfg = toJson(c).dump();
    // The asset version is in the name: a cache from an older turf is
    // rebaked, not refused.
    fs::path dir = fs::path(cacheFolder()) / (label + "-v" + std::to_string(kAssetVersion) + "-" +
                                              checksumHex(cfg.data(), cfg.size()) + ".btf");
    if (!fs::exists(dir / "manifest.json")) {
        if (!quiet) std::fprintf(stderr, "turf: baking %s into %s (once)\n", what.c_str(), dir.c_str());
        fs::create_directories(dir.parent_path());
        BakeOptions opt;
        opt.resume = true;
        opt.progress = !quiet;
        bakeAsset(c, dir, opt);
    }
    return loadAsset(dir, c.storeImages);
}

BtfAsset loadGrassAsset(const std::string& btf, bool quiet) {
    if (btf.rfind("preset:", 0) != 0) return loadAsset(btf);
    const std::string name = btf.substr(7);
    return cachedBake(presetConfig(name), "preset-" + name, "preset \"" + name + "\"", quiet);
}

BtfAsset loadGrassAsset(const Scene& scene, bool quiet) {
    const std::string sceneName = scene.file.empty() ? "(built-in scene)" : scene.file.string();
    const std::string& btf = scene.grass.btf;
    if (btf.rfind("preset:", 0) == 0) {
        // Checked before any work, in the scene's terms (not the --preset flag's).
        try {
            presetConfig(btf.substr(7));
        } catch (const InputError& e) {
            // The bake's message names its --preset flag; keep only its verdict.
            const std::string what = e.what();
            const std::size_t verdict = what.find("unknown preset");
            throw InputError(
                sceneName, "grass.btf",
                "\"" + btf + "\": " + (verdict == std::string::npos ? what : what.substr(verdict)));
        }
    }
    try {
        return loadGrassAsset(btf, quiet);
    } catch (const InputError& e) {
        throw InputError(sceneName, "grass.btf", e.what());
    }
}

Frame loadFrame(const Scene& scene, BtfAsset* assetOut, bool quiet) {
    BtfAsset asset = loadGrassAsset(scene, quiet);
    Frame frame = prepareFrame(scene, asset);
    if (assetOut) *assetOut = std::move(asset);
    return frame;
}

}  // namespace turf
