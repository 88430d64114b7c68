// The lab's plots: a gnuplot script in `dir` run to `png` (Debian
// gnuplot-nox). The script sees `out`, the PNG's temporary name; the PNG is
// renamed into place only when gnuplot succeeded.
#pragma once

#include <filesystem>
#include <string>

namespace turf {

void gnuplot(const std::filesystem::path& dir, const std::string& script, const std::string& png);

}  // namespace turf
