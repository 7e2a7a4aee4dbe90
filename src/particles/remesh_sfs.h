// SPDX-License-Identifier: MIT
// Subgrid-scale (SFS) eddy viscosity on the remesh lattice (Smagorinsky 1963; the eddy-viscosity family of
// SFS models of vortex particle methods, Winckelmans 1995, Alvarez & Ning 2022): at each remesh, for the
// time dt_r since the last one,
//
//   omega_n += dt_r div(nu_t grad omega),    nu_t = (C_s h)^2 |S|,   |S| = sqrt(2 S_ij S_ij),
//
// S the resolved strain rate (symmetric part of the node Jacobian the stretching stage uses, interpolated
// at the lattice node; |omega| where no Jacobian exists), h the lattice spacing, C_s = Settings::smagorinsky.
// Discretised conservatively over the 6 lattice neighbours, nu on a face the mean of its two nodes, no flux
// to an absent node (total vorticity is kept to rounding). Explicit: each face coefficient nu dt_r / h^2 is
// capped at 1/12 (the update then stays a convex combination); the cap, when it acts, is a limiter.
//
// The scalars the vortons carry (heat above ambient, fuel, flame) get the eddy diffusivity nu_t / Pr_t
// (turbulent Prandtl number Pr_t = 0.7), the same face coefficients divided by Pr_t and capped alike: the
// resolved flow folds a temperature front as it folds vorticity, and the baroclinic term (grad rho x g)
// then makes vorticity from a gradient sharpened to the lattice scale; without it a stratified or
// buoyant scene went unbounded within 30 s even with the vorticity model on (docs/robustness.md).
//
// Why: at nu = 0 (and at the small viscosities of the built-in scenes) the vortons carry the enstrophy
// cascade down to the lattice scale with nothing to remove it; the transpose-scheme stretching of the
// disordered, not exactly divergence-free particle field then feeds energy into it, and runs of a minute
// went unbounded (docs/robustness.md). The eddy viscosity grows with the resolved strain, so it acts where
// the flow is being torn into small scales and little in a laminar core.
#pragma once

#include <cstdint>
#include <vector>

#include "particles/remesh.h"

namespace vorton::detail {

/// Applies the eddy viscosity to rs.sums[*].a (vorticity strengths of the lattice nodes rs.nodeKey, keys
/// of the box `span` as remesh.cpp builds them), with rs.strain[q] = |S| at node q. h: lattice spacing (m),
/// dtr: time since the last remesh (s). scalars: also the heat, fuel and flame sums, with the eddy
/// diffusivity nu_t / Pr_t (Pr_t = 0.7). smallScales (SfsModel::Vms): the fluxes diffuse the small-scale
/// part v - F v of each channel instead of v (F: the (1, 2, 1) / 4 lattice filter per axis).
void SubgridDiffusion(RemeshScratch& rs, const std::uint64_t span[3], double h, double dtr, double cs, bool scalars,
                      bool smallScales);

}  // namespace vorton::detail
