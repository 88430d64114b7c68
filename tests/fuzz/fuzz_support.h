// Shared by the libFuzzer targets: a private scratch folder per process.
#pragma once

#include <unistd.h>
#include <filesystem>
#include <string>

namespace turf::fuzz {

inline std::filesystem::path scratch(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("turf_fuzz_" + std::to_string(::getpid())) / name;
    std::filesystem::create_directories(p.parent_path());
    return p;
}

// A private copy of tests/data/small.btf to mutate.
inline std::filesystem::path copyOfTestAsset(const std::string& name) {
    std::filesystem::path d = scratch(name);
    std::filesystem::remove_all(d);
    std::filesystem::copy(std::filesystem::path(TURF_SOURCE_DIR) / "tests" / "data" / "small.btf", d);
    return d;
}

}  // namespace turf::fuzz
