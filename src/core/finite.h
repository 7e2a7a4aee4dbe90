// SPDX-License-Identifier: MIT
// Finiteness checks of the state (issue 7): the step checks what each stage wrote before the next stage
// runs, so a NaN or inf is reported where it appears (step, sub-step, stage) and never propagates;
// RestoreSnapshot checks the whole restored state. The check of a whole state is in simulation/diagnostics.h.
#pragma once

#include <cstddef>
#include <vector>

#include "core/arrays.h"

namespace vorton::detail {

/// Groups of state a stage writes. A stage checks only what it wrote: with 256k tracers each group of
/// tracer arrays is 3 MB to read, and a check of everything after every stage cost 1.5 ms per step. Each
/// particle channel names its group (core/particle_sets.h).
enum CheckGroup : unsigned {
    kCheckMotion = 1,     ///< Vorton position and velocity.
    kCheckStrength = 2,   ///< Vorton vorticity, temperature, fuel, flame.
    kCheckTracerPos = 4,  ///< Tracer position.
    kCheckAges = 8,       ///< Vorton and tracer ages and lifetimes.
    kCheckScalars = 16,   ///< Tracer temperature, fuel, flame, smoke.
    kCheckBodies = 32,    ///< Body pose, velocities, temperature and last impulse.
    kCheckTracerVel = 64, ///< Tracer velocity.
    kCheckAll = 127,
};

/// Index of the first non-finite item (or SIZE_MAX). Deterministic and parallel.
std::size_t FirstNonFinite(const Vec3Array& a);
std::size_t FirstNonFinite(const std::vector<float>& a);

}  // namespace vorton::detail
