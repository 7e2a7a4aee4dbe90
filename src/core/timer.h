// SPDX-License-Identifier: MIT
// Wall-clock phase timer for profiling (never influences results).
#pragma once

#include <chrono>

namespace vorton::detail {

class PhaseTimer {
public:
    PhaseTimer() : mStart(std::chrono::steady_clock::now()) {}
    /// Milliseconds since construction or the last Lap().
    double Lap() {
        const auto now = std::chrono::steady_clock::now();
        const double ms = std::chrono::duration<double, std::milli>(now - mStart).count();
        mStart = now;
        return ms;
    }

private:
    std::chrono::steady_clock::time_point mStart;
};

}  // namespace vorton::detail
