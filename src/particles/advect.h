// SPDX-License-Identifier: MIT
// Advection (SPEC §2 step 6): x += u dt for vortons and tracers; Euler or explicit midpoint.
#pragma once

#include "core/particle_sets.h"
#include "core/timer.h"
#include "velocity/velocity_stage.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Moves vortons and tracers by dt with the selected integrator (midpoint: evaluates the velocity again at
/// the predictor positions, the sets' midpoint scratch). Leaves the velocity used for the move in the sets'
/// velocity channels. Physics stages run between the first evaluation (at the start of the step) and this.
void Advect(const Settings& settings, VelocityContext& vc, StageLog& log, VortonSet& vortons, TracerSet& tracers,
            float dt);

/// The vortons' move: with Integrator::VortonMidpoint the predictor to the half step and a second velocity
/// evaluation at the vortons (the tracers keep the first one: Euler), then AdvectVortons.
void MoveVortons(const Settings& settings, VelocityContext& vc, StageLog& log, VortonSet& vortons,
                 TracerSet& tracers, float dt);

/// The two halves of Euler advection: vortons, and tracers with their bounding box (tracers.box, for the
/// next grid fit); AdvectTracers returns true when every position written is finite and adds its time to
/// *ms. The step runs the tracers' half alongside the vorton stages.
void AdvectVortons(VortonSet& vortons, float dt, StageLog& log);
bool AdvectTracers(TracerSet& tracers, float dt, double* ms);

/// out = x + u * s over all items (parallel, fixed chunks); true when every value written is finite. With
/// `box`, also the bounding box of the values written (lo xyz, hi xyz).
bool Axpy(const Vec3Array& x, const Vec3Array& u, float s, Vec3Array* out, float* box = nullptr);

}  // namespace vorton::detail
