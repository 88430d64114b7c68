// libFuzzer: the scene parser. Any input is either a scene or an InputError.
#include <cstdint>
#include <string>

#include "base/error.h"
#include "scene/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        turf::sceneFromJsonText(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json",
                                "/nonexistent");
    } catch (const turf::InputError&) {
    }
    return 0;
}
