#include "lab/scene_library.h"

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "base/error.h"

namespace turf {

namespace fs = std::filesystem;

fs::path builtinSceneFolder() {
    if (const char* d = std::getenv("TURF_DATA_DIR"); d && *d) return fs::path(d) / "scenes";
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return {};
    return exe.parent_path().parent_path() / "share" / "turf" / "scenes";
}

NamedScene findScene(const std::string& nameOrPath, const std::string& what) {
    const fs::path p(nameOrPath);
    if (p.extension() == ".json" || nameOrPath.find('/') != std::string::npos || fs::exists(p))
        return {p.stem().string(), readScene(p)};
    const fs::path folder = builtinSceneFolder();
    const fs::path file = folder / (nameOrPath + ".json");
    if (fs::is_regular_file(file)) return {nameOrPath, readScene(file)};
    std::vector<std::string> known;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(folder, ec))
        if (e.path().extension() == ".json") known.push_back(e.path().stem().string());
    std::sort(known.begin(), known.end());
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw InputError(what, nameOrPath,
                     known.empty() ? "is not a scene file, and no built-in scenes were found in " +
                                         folder.string() + " (set TURF_DATA_DIR)"
                                   : "is neither a scene file nor a built-in scene (" + list + ")");
}

}  // namespace turf
