// SPDX-License-Identifier: MIT
// Stage 1-2 of the step (SPEC §2): fit the grid, mollify, and evaluate velocity from vorticity with the
// selected method at the vortons, at the grid nodes (for tracers and stretching) and at the tracers.
#pragma once

#include "core/simulation_impl.h"

namespace vorton::detail {

/// Evaluates the velocity induced by the vortons at positions `vpos` (the vortons, possibly moved by a
/// predictor step) into *uv, and at tracers `tpos` into *ut (may be null). Updates sim.velocity. With
/// deferTracers the grid still covers `tpos` but the tracers are not sampled: SampleTracerVelocity does that
/// later (Simulation::Step runs it alongside the vorton stages).
void EvaluateVelocity(Simulation::Impl& sim, const Vec3Array& vpos, const Vec3Array* tpos, Vec3Array* uv,
                      Vec3Array* ut, bool deferTracers = false);

/// Step 5 of EvaluateVelocity: the node velocity of the last evaluation sampled at the tracers `tpos` into
/// *ut (outside the grid: direct summation), timed as the velocity phase into *ms. Returns true when every
/// value written is finite. Reads only the velocity context and the tracers, so it may run concurrently
/// with the vorton stages (stretching, baroclinic, combustion, PSE, heat).
bool SampleTracerVelocity(Simulation::Impl& sim, const Vec3Array& tpos, Vec3Array* ut, double* ms);

}  // namespace vorton::detail
