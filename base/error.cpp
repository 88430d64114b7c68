#include "base/error.h"

#include <cstdio>
#include <cstdlib>

namespace turf {

void invariantFailed(const char* expr, const char* file, int line, const std::string& detail) {
    std::fprintf(stderr, "turf: internal error at %s:%d: check '%s' failed: %s\n", file, line, expr,
                 detail.c_str());
    std::abort();
}

}  // namespace turf
