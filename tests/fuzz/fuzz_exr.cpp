// libFuzzer: an asset data file. The input replaces eigen_Y.exr of a copy of
// tests/data/small.btf (the manifest's byte count follows it; checksums are
// off), so OpenImageIO's reader and turf's size and value checks see it.
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "btf/asset.h"
#include "base/error.h"
#include "base/files.h"
#include "fuzz_support.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static fs::path dir = turf::fuzz::copyOfTestAsset("exr.btf");
    static nlohmann::json manifest = nlohmann::json::parse(turf::readFileBytes(dir / "manifest.json"));
    manifest["files"]["eigen_Y.exr"]["bytes"] = size;
    std::ofstream(dir / "manifest.json") << manifest.dump(2) << "\n";
    std::ofstream(dir / "eigen_Y.exr", std::ios::binary)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        turf::loadAssetUnchecked(dir);
    } catch (const turf::InputError&) {
    }
    return 0;
}
