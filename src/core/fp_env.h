// SPDX-License-Identifier: MIT
// Floating-point environment (SPEC §12, third source of non-determinism). The library computes with the
// IEEE default environment: round to nearest, no flush-to-zero, no denormals-are-zero, whatever the host
// has set. ScopedFpEnv installs it for the calling thread and restores the host's on exit; the arena the
// simulation owns is initialised under it, and oneTBB applies an arena's captured FP settings to its
// workers, so every thread of a step sees the same environment.
#pragma once

#if defined(__SSE__) || defined(__x86_64__)
#include <xmmintrin.h>
#define VORTON_HAS_MXCSR 1
#endif

namespace vorton::detail {

class ScopedFpEnv {
public:
    ScopedFpEnv() {
#ifdef VORTON_HAS_MXCSR
        mSaved = _mm_getcsr();
        // 0x1F80: all exceptions masked, round to nearest, FTZ and DAZ off (the power-on default).
        _mm_setcsr(0x1F80u);
#endif
    }
    ~ScopedFpEnv() {
#ifdef VORTON_HAS_MXCSR
        _mm_setcsr(mSaved);
#endif
    }
    ScopedFpEnv(const ScopedFpEnv&) = delete;
    ScopedFpEnv& operator=(const ScopedFpEnv&) = delete;

private:
    unsigned mSaved = 0;
};

}  // namespace vorton::detail
