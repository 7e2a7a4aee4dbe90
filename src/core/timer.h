// SPDX-License-Identifier: MIT
// Wall-clock phase timer for profiling (never influences results), and what a stage reports besides its
// results (StageLog).
#pragma once

#include <chrono>

#include "vorton/simulation.h"

namespace vorton {

/// Indices into PhaseTimes::ms (names in simulation/simulation.cpp).
enum Phase : int {
    kPhaseGrid = 0,
    kPhaseTree,
    kPhaseVelocity,
    kPhaseStretching,
    kPhaseBaroclinic,
    kPhaseCombustion,
    kPhasePse,
    kPhaseHeat,
    kPhaseAdvectVortons,
    kPhaseAdvectTracers,
    kPhaseBodies,
    kPhaseEmit,
    kPhaseRemesh,
};

}  // namespace vorton

namespace vorton::detail {

/// Written by the stages, read by the step: the time of each phase this step, and the check groups
/// (core/finite.h) the last stage verified in its own pass over what it wrote (tracer sampling, tracer
/// advection); the finiteness check after the stage skips them, then clears verifiedFinite.
struct StageLog {
    PhaseTimes times;
    unsigned verifiedFinite = 0;
};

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
