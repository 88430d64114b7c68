// Shared by the libFuzzer targets: a private scratch folder per process.
#pragma once

#include <filesystem>
#include <string>
#include <unistd.h>

namespace turf::fuzz {

inline std::filesystem::path scratch(const std::string& name) {
    auto p = std::filesystem::temp_directory_path() / ("turf_fuzz_" + std::to_string(::getpid())) / name;
    std::filesystem::create_directories(p.parent_path());
    return p;
}

}  // namespace turf::fuzz
