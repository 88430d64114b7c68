#include "lab/gnuplot.h"

#include <cstdlib>

#include "base/error.h"
#include "base/files.h"

namespace turf {

namespace fs = std::filesystem;

// gnuplot (Debian gnuplot-nox) draws the plots; the PNG is written to a
// temporary name and renamed, like every output of turf.
// gnuplot reads the data files its script names relative to its working
// directory: the script starts with `cd` into the study folder, so the
// process's own directory never changes.
void gnuplot(const fs::path& dir, const std::string& script, const std::string& png) {
    const fs::path abs = fs::absolute(dir);
    const fs::path tmp = temporarySibling(abs / png);
    std::string cmd = "gnuplot -e \"cd '" + abs.string() + "'; out='" + tmp.string() + "'\" '" +
                      (abs / script).string() + "' 2>&1";
    int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::exists(tmp)) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw InputError(
            (dir / script).string(), "(gnuplot)",
            "failed (exit " + std::to_string(rc) + "); is gnuplot installed (apt-get install gnuplot-nox)?");
    }
    commitPath(tmp, abs / png);
}

}  // namespace turf
