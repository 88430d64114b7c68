// libFuzzer: the bake config parser.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return turf::fuzz::fuzzOne(turf::fuzz::bakeConfig, data, size);
}
