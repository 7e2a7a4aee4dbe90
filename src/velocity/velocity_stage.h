// SPDX-License-Identifier: MIT
// Stage 1-2 of the step (SPEC §2): fit the grid, mollify, and evaluate velocity from vorticity with the
// selected method at the vortons, at the grid nodes (for tracers and stretching) and at the tracers.
#pragma once

#include "core/simulation_impl.h"

namespace vorton::detail {

/// Evaluates the velocity induced by the vortons at positions `vpos` (the vortons, possibly moved by a
/// predictor step) into *uv, and at tracers `tpos` into *ut (may be null). Updates sim.velocity.
void EvaluateVelocity(Simulation::Impl& sim, const Vec3Array& vpos, const Vec3Array* tpos, Vec3Array* uv,
                      Vec3Array* ut);

}  // namespace vorton::detail
