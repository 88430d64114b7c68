// libFuzzer: one asset data file through the asset's EXR reader (readExr:
// OpenImageIO behind turf's size and value checks), expected to be 4 x 207 x 1
// as weights_Cb.exr of tests/data/small.btf. Decoding one file instead of
// loading a whole asset per input gives the fuzzer far more executions.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return turf::fuzz::fuzzOne(turf::fuzz::exr, data, size);
}
