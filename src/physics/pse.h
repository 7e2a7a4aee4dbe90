// SPDX-License-Identifier: MIT
// Stage 5 of the step (SPEC §5): particle strength exchange (PSE) diffusion of vorticity and of heat,
//
//   d alpha_p / dt = (2 nu / sigma^2) Sum_q (V_p alpha_q - V_q alpha_p) eta_sigma(x_p - x_q),
//   eta_sigma(x) = sigma^-3 (2 pi)^(-3/2) exp(-|x|^2 / (2 sigma^2))   (tapered to 0 at 3 sigma, pse.cpp),
//
// and the same operator with kappa on the temperature T (conserving Sum (T - T0) V). See pse.cpp.
#pragma once

#include <cstddef>
#include <vector>

#include "core/particle_sets.h"
#include "physics/physics_scratch.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// sigma = kPseSigmaPerSpacing * (largest vorton volume)^(1/3): the kernel width is tied to the vorton
/// spacing (a lattice of spacing h has V = h^3). Chosen with the diffusion validation test (pse.cpp).
constexpr float kPseSigmaPerSpacing = 1.0f;
/// Neighbours are exchanged within kPseCutoff * sigma (kernel tapered to zero there, second moment
/// renormalised). ExpNeg in pse.cpp is accurate for kPseCutoff <= 3.
constexpr float kPseCutoff = 3.0f;
/// Explicit stability: sub-steps keep dt * 2 nu / sigma^2 <= this per sub-step.
constexpr float kPseMaxStep = 0.5f;

/// Kernel width sigma for the current vortons (m); 0 without vortons.
float PseSigma(const std::vector<float>& radius);
/// Per-axis second moment, in units of sigma^2, of the tapered kernel
/// (2 pi)^(-3/2) exp(-rho^2/2) (1 - rho^2/c^2)^2 on rho < c; the operator is divided by it so that the
/// diffusion coefficient is exact.
double PseSecondMoment(double cutoff);

/// PSE of the vorticity with Settings::viscosity (no-op when 0). Builds the partition.
void DiffuseVorticity(const Settings& settings, VortonSet& vortons, PhysicsScratch& ps, float dt);
/// PSE of the temperature with Settings::diffusivity (no-op without heat or with kappa = 0), carrying the
/// vortons' heat residual channel. Reuses the partition of DiffuseVorticity when `reusePartition` (same
/// positions, same step).
void DiffuseHeat(const Settings& settings, VortonSet& vortons, PhysicsScratch& ps, float dt, bool reusePartition);

}  // namespace vorton::detail
