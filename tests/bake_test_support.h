// Helpers of the tests that bake into folders (asset_test, shard_test).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "bake/bake.h"

namespace turf::test {

// A fresh path `name` in this process's scratch folder `prefix_PID`.
inline std::filesystem::path scratchPath(const std::string& prefix, const std::string& name) {
    namespace fs = std::filesystem;
    fs::path p = fs::temp_directory_path() / (prefix + "_" + std::to_string(::getpid())) / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p;
}

inline BakeOptions quietBake() {
    BakeOptions o;
    o.progress = false;
    return o;
}

// Every file of a folder but timing.json (wall-clock times, informational),
// sorted: what loading an asset reads, or a part's files.
inline std::vector<std::string> filesButTiming(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().filename() != "timing.json") names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

}  // namespace turf::test
