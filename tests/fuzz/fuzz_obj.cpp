// libFuzzer: the OBJ loader (tinyobjloader behind turf's checks).
#include <cstdint>
#include <fstream>

#include "base/error.h"
#include "fuzz_support.h"
#include "scene/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static auto path = turf::fuzz::scratch("input.obj");
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
    try {
        turf::loadObj(path);
    } catch (const turf::InputError&) {
    }
    return 0;
}
