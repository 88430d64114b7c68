// llvmpipe flushes denormals to zero on input and output in every render
// thread (docs/design.md §8). The CPU oracle does the same: each thread that
// runs shader code holds a DenormalsFlushed for the duration.
#pragma once

#include <xmmintrin.h>

namespace turf {

inline void flushDenormals() {
    // FTZ (bit 15) and DAZ (bit 6) of MXCSR.
    _mm_setcsr(_mm_getcsr() | 0x8040u);
}

// Sets FTZ and DAZ and restores the previous mode on scope exit.
class DenormalsFlushed {
public:
    DenormalsFlushed() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040u); }
    ~DenormalsFlushed() { _mm_setcsr(saved_); }
    DenormalsFlushed(const DenormalsFlushed&) = delete;
    DenormalsFlushed& operator=(const DenormalsFlushed&) = delete;

private:
    unsigned saved_;
};

}  // namespace turf
