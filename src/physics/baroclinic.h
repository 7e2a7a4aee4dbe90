// SPDX-License-Identifier: MIT
// Stage 4a of the step (SPEC §6): baroclinic generation of vorticity by buoyancy (Boussinesq, hydrostatic),
//
//   d omega / dt += gain (grad rho x g) / rho0,   rho = rho0 T0 / T,
//
// with grad rho from a density grid. See baroclinic.cpp.
#pragma once

#include <vector>

#include "core/particle_sets.h"
#include "grid/uniform_grid.h"
#include "physics/physics_scratch.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Density deviation of an ideal gas at fixed pressure: rho' = rho - rho0 = rho0 (T0 / T - 1).
inline float DensityDeviation(float temperature, float rho0, float t0) { return rho0 * (t0 / temperature - 1.0f); }

/// Integrated buoyancy force per unit ambient density, gain g Sum rho'_p V_p / rho0 (m^4/s^2): the exact
/// rate of change of the linear impulse I = 1/2 Sum x cross alpha under the baroclinic term (SPEC §6).
/// Summed in double, serially in id order (tests and diagnostics). Zero without heat.
void BuoyancyForceIntegral(const Settings& settings, const VortonSet& vortons, double out[3]);

/// The stage: splat rho' V / V_cell to the nodes of this step's grid (even/odd z-slab phases), central
/// differences for grad rho (one-sided at the faces), trilinear interpolation to the vortons, explicit
/// update of their vorticity. Vortons outside the grid (outliers) neither contribute nor receive.
void Baroclinic(const Settings& settings, const UniformGrid& grid, VortonSet& vortons, PhysicsScratch& ps, float dt);

}  // namespace vorton::detail
