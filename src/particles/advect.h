// SPDX-License-Identifier: MIT
// Advection (SPEC §2 step 6): x += u dt for vortons and tracers; Euler or explicit midpoint.
#pragma once

#include "core/simulation_impl.h"

namespace vorton::detail {

/// Evaluates velocity and moves vortons and tracers by dt with the selected integrator. Leaves the
/// velocity used for the move in sim.vel / sim.tracerVel. Physics stages run between the first
/// evaluation (EvaluateVelocity at the start of the step) and this call.
void Advect(Simulation::Impl& sim, float dt);

/// The two halves of Euler advection: vortons, and tracers with their bounding box (for the next grid
/// fit); AdvectTracers returns true when every position written is finite and adds its time to *ms.
/// Simulation::Step runs the tracers' half alongside the vorton stages.
void AdvectVortons(Simulation::Impl& sim, float dt);
bool AdvectTracers(Simulation::Impl& sim, float dt, double* ms);

/// out = x + u * s over all items (parallel, fixed chunks); true when every value written is finite. With
/// `box`, also the bounding box of the values written (lo xyz, hi xyz).
bool Axpy(const Vec3Array& x, const Vec3Array& u, float s, Vec3Array* out, float* box = nullptr);

}  // namespace vorton::detail
