// SPDX-License-Identifier: MIT
// Floating-point environment (SPEC §12, third source of non-determinism). The library computes with the
// IEEE default environment: round to nearest, no flush-to-zero, no denormals-are-zero, whatever the host
// has set. ScopedFpEnv installs it for the calling thread and restores the host's on exit; the arena the
// simulation owns is initialised under it, and oneTBB applies an arena's captured FP settings to its
// workers, so every thread of a step sees the same environment.
//
// x86-64 (SSE): MXCSR = 0x1F80, all exceptions masked, round to nearest, FTZ and DAZ off (power-on value).
// ARM64: FPCR = 0, round to nearest (RMode 00), no flush-to-zero (FZ, FZ16, FIZ off), IEEE NaN propagation
// (DN off), no trapped exceptions (the Linux and macOS default). Other targets: the environment is left
// as it is (documented in docs/determinism.md: no such target is tested).
#pragma once

#include <cstdint>

#if defined(__SSE__) || defined(__x86_64__) || defined(_M_X64)
#include <xmmintrin.h>
#define VORTON_HAS_MXCSR 1
#elif defined(__aarch64__)
#define VORTON_HAS_FPCR 1
#endif

namespace vorton::detail {

#if defined(VORTON_HAS_MXCSR)
constexpr std::uint64_t kIeeeFpControl = 0x1F80u;
constexpr std::uint64_t kFlushToZeroBits = 0x8040u;  // FTZ (bit 15) | DAZ (bit 6)
inline std::uint64_t ReadFpControl() {
    return _mm_getcsr();
}
inline void WriteFpControl(std::uint64_t v) {
    _mm_setcsr(unsigned(v));
}
#elif defined(VORTON_HAS_FPCR)
constexpr std::uint64_t kIeeeFpControl = 0;
constexpr std::uint64_t kFlushToZeroBits = std::uint64_t(1) << 24;  // FPCR.FZ
inline std::uint64_t ReadFpControl() {
    std::uint64_t v;
    __asm__ __volatile__("mrs %0, fpcr" : "=r"(v));
    return v;
}
inline void WriteFpControl(std::uint64_t v) {
    __asm__ __volatile__("msr fpcr, %0" : : "r"(v) : "memory");
}
#else
constexpr std::uint64_t kIeeeFpControl = 0;
constexpr std::uint64_t kFlushToZeroBits = 0;  // unknown target: no control word, FTZ cannot be set
inline std::uint64_t ReadFpControl() {
    return 0;
}
inline void WriteFpControl(std::uint64_t) {}
#endif

class ScopedFpEnv {
public:
    ScopedFpEnv() : mSaved(ReadFpControl()) {
        if (mSaved != kIeeeFpControl) WriteFpControl(kIeeeFpControl);
    }
    ~ScopedFpEnv() {
        if (mSaved != kIeeeFpControl) WriteFpControl(mSaved);
    }
    ScopedFpEnv(const ScopedFpEnv&) = delete;
    ScopedFpEnv& operator=(const ScopedFpEnv&) = delete;

private:
    std::uint64_t mSaved;
};

}  // namespace vorton::detail
