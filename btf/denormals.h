// llvmpipe flushes denormals to zero on input and output in every render
// thread (NOTES-llvmpipe.md). The CPU oracle does the same: each thread that
// runs shader code calls this first.
#pragma once

#include <xmmintrin.h>

namespace turf {

inline void flushDenormals() {
    // FTZ (bit 15) and DAZ (bit 6) of MXCSR.
    _mm_setcsr(_mm_getcsr() | 0x8040u);
}

}  // namespace turf
