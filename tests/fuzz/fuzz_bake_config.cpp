// libFuzzer: the bake config parser.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "bake/bake_config.h"
#include "base/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
    if (j.is_discarded()) return 0;
    try {
        turf::BakeConfig c = turf::bakeConfigFromJson(j, "fuzz.json", turf::presetConfig("test"));
        (void)turf::toJson(c);
    } catch (const turf::InputError&) {
    }
    return 0;
}
