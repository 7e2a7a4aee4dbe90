// SPDX-License-Identifier: MIT
// Finiteness checks of the state (issue 7): Simulation::Step checks what each stage wrote before the next
// stage runs, so a NaN or inf is reported where it appears (step, sub-step, stage) and never propagates;
// RestoreSnapshot checks the whole restored state.
#pragma once

#include <string>

#include "core/simulation_impl.h"

namespace vorton::detail {

/// Groups of state a stage writes. A stage checks only what it wrote: with 256k tracers each group of
/// tracer arrays is 3 MB to read, and a check of everything after every stage cost 1.5 ms per step.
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

/// The first non-finite value in `groups` ("vorton vorticity #3", "body #1 state"), or "" when finite.
std::string FirstNonFiniteItem(const Simulation::Impl& sim, unsigned groups);

}  // namespace vorton::detail
