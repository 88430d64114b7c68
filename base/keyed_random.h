// Counter-based random numbers (docs/style.md §5): a value is a pure function
// of what it belongs to — (seed, texel, image, sample, dimension) — never of
// the thread or the order in which work ran.
#pragma once

#include <cstdint>

namespace turf {

inline std::uint64_t mix64(std::uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

class KeyedRandom {
public:
    KeyedRandom(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0)
        : key_(mix64(mix64(mix64(seed + 0x9e3779b97f4a7c15ULL) ^ a) ^ (b * 0x632be59bd9b4e019ULL)) ^ c) {}
    // The next uniform number in [0, 1).
    float next() {
        std::uint64_t r = mix64(key_ + 0x9e3779b97f4a7c15ULL * ++counter_);
        return float(r >> 40) * (1.0f / 16777216.0f);
    }

private:
    std::uint64_t key_;
    std::uint64_t counter_ = 0;
};

}  // namespace turf
