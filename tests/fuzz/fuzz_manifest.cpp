// libFuzzer: the asset manifest and everything validated behind it. The
// input replaces manifest.json of a copy of tests/data/small.btf; checksums
// are off so that malformed sizes, direction sets and grids are reached.
#include <cstdint>
#include <filesystem>
#include <fstream>

#include "btf/asset.h"
#include "base/error.h"
#include "fuzz_support.h"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static fs::path dir = turf::fuzz::copyOfTestAsset("manifest.btf");
    std::ofstream(dir / "manifest.json", std::ios::binary)
        .write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        turf::loadAssetUnchecked(dir);
    } catch (const turf::InputError&) {
    }
    return 0;
}
