// libFuzzer: the scene parser. Any input is either a scene or an InputError.
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    return turf::fuzz::fuzzOne(turf::fuzz::scene, data, size);
}
