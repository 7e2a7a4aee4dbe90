// SPDX-License-Identifier: MIT
// Vorticity relaxation (Pedrizzetti 1992; the magnitude-preserving "corrected" variant of FLOWVPM, Alvarez
// & Ning 2022): each step the direction of the particle vorticity is pulled towards the vorticity of the
// velocity field it induces, its magnitude kept,
//
//   omega_p <- |omega_p| d / |d|,   d = (1 - f) omega_p / |omega_p| + f c / |c|,   c = (curl u)(x_p),
//
// f = Settings::relaxation. It removes the misalignment between the particles' vorticity and the field's
// (and with it the divergence the particle discretisation accumulates: curl u is divergence-free), the
// seed of the stretching blow-up of long runs (docs/robustness.md). The plain Pedrizzetti form
// (1 - f) omega + f c was measured and dropped: the grid's curl u is the mollified field, |c| ~ 0.7 |omega|
// at the default resolution, so the plain form is a strong diffusion (the leapfrog's energy -80 % in
// 10 s at f = 0.05). curl u comes from the same central-difference Jacobian of the
// node velocity that the stretching stage uses, interpolated trilinearly to the vortons; vortons without
// a node velocity (direct-vortons, vortons outside the grid) keep their vorticity.
#pragma once

#include "core/particle_sets.h"
#include "physics/physics_scratch.h"
#include "velocity/velocity_stage.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// The stage (runs when Settings::relaxation > 0 and the velocity method has node velocities). Reads curl u
/// from ps when the stretching pass of the same sub-step left it there (PhysicsScratch::curl).
void RelaxVorticity(const Settings& settings, VelocityContext& vc, VortonSet& vortons, PhysicsScratch& ps);

}  // namespace vorton::detail
