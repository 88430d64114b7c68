#include "base/shard.h"

#include <cstdio>

#include "base/error.h"

namespace turf {

Shard parseShard(const std::string& text, const std::string& field) {
    Shard s;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%d/%d%c", &s.index, &s.count, &tail) != 2)
        throw InputError(field, text, "must be I/N (shard I of N, counting from 0)");
    if (s.count < 1 || s.count > 1000000) throw InputError(field, text, "N must be 1 to 1000000");
    if (s.index < 0 || s.index >= s.count)
        throw InputError(field, text, "I must be 0 to N - 1 (" + std::to_string(s.count - 1) + ")");
    return s;
}

}  // namespace turf
