// User errors versus broken invariants (docs/style.md §6). Bad input — a scene,
// a bake config, an asset — raises InputError, whose message is one line:
// "file: field: what is wrong". The command line prints it and exits 1.
#pragma once

#include <stdexcept>
#include <string>

namespace turf {

class InputError : public std::runtime_error {
public:
    InputError(const std::string& file, const std::string& field, const std::string& what)
        : std::runtime_error(file + ": " + field + ": " + what), file_(file), field_(field) {}
    const std::string& file() const { return file_; }
    const std::string& field() const { return field_; }

private:
    std::string file_, field_;
};

// A broken invariant inside turf (not the user's fault): prints both sides.
[[noreturn]] void invariantFailed(const char* expr, const char* file, int line, const std::string& detail);

#define TURF_CHECK(cond, detail)                                                 \
    do {                                                                         \
        if (!(cond)) ::turf::invariantFailed(#cond, __FILE__, __LINE__, detail); \
    } while (0)

}  // namespace turf
