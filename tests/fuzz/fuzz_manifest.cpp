// libFuzzer: the asset manifest and everything validated behind it. The
// input replaces manifest.json of a copy of tests/data/small.btf; checksums
// are off so that malformed sizes, direction sets and grids are reached.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return turf::fuzz::fuzzOne(turf::fuzz::manifest, data, size);
}
