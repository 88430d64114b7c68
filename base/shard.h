// Shard I of N of some work (docs/cluster.md): which items a shard owns is a
// pure function of the item's index, never of the process or machine that
// runs it, so any split gives the same bytes once the parts are merged.
#pragma once

#include <string>
#include <utility>

namespace turf {

struct Shard {
    int index = 0, count = 1;
    // Round-robin (a bake's views: every shard gets a share of every ring).
    bool holds(int item) const { return item % count == index; }
    // A contiguous band [begin, end) of n rows (a ground truth's part).
    std::pair<int, int> band(int n) const {
        return {int(static_cast<long long>(n) * index / count),
                int(static_cast<long long>(n) * (index + 1) / count)};
    }
    std::string name() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// The items of [0, n) that `present` does not hold: how many, and the first
// eight as "1, 4, 7" (", ..." after them): a merge's error message.
struct MissingItems {
    int count = 0;
    std::string first;
};
template <class Present>
MissingItems missingItems(int n, Present present) {
    MissingItems m;
    for (int i = 0; i < n; ++i)
        if (!present(i) && ++m.count <= 8) m.first += (m.first.empty() ? "" : ", ") + std::to_string(i);
    if (m.count > 8) m.first += ", ...";
    return m;
}

// Parses "I/N", 0 <= I < N <= 1000000; `field` names the option in errors.
Shard parseShard(const std::string& text, const std::string& field);

}  // namespace turf
