// SPDX-License-Identifier: MIT
// Adaptive sub-stepping (Settings::adaptiveSubsteps; docs/robustness.md). A step of dt is split into n
// equal sub-steps of dt/n, n the smallest count with
//
//   CFL      = U (dt/n) / h       <= substepCfl,        U = max |u_p - u_ambient| over vortons (and body
//                                                        surfaces: |v_b - u_ambient| + |Omega_b| R_b),
//   gradient = G (dt/n)           <= substepGradient,   G = max |grad u|_F,
//
// capped at maxSubsteps. h is the smallest non-collapsed grid cell edge (the smallest vorton core when the
// grid is degenerate: one vorton, or all at one point). U and G come from this step's first velocity
// evaluation (which the first sub-step reuses, so the estimate costs no extra velocity solve): the decision
// is a function of the state only, hence deterministic and reproduced by a restored snapshot.
//
// G is the largest of (a) the central-difference Jacobian of the node velocity, max over grid nodes (grid
// methods, and every method with tracers or stretching), and (b) each vorton's own mollified core: the plug
// kernel is a solid rotation of vorticity 2 a / rho^3 inside rho (a = omega r^3 / 3), whose Jacobian has
// Frobenius norm sqrt(2) |omega| r^3 / (3 rho^3); this is what neighbours inside the core rotate with, and
// it is the only gradient a degenerate grid or a direct method without node velocity can see.
#pragma once

#include "simulation/simulation_impl.h"

namespace vorton::detail {

struct SubstepEstimate {
    double cell = 0.0;      ///< h (m).
    double speed = 0.0;     ///< U (m/s).
    double gradient = 0.0;  ///< G (1/s).
    double cfl = 0.0;       ///< U dt / h for the whole step.
    double gradientNumber = 0.0;  ///< G dt for the whole step.
    int substeps = 1;       ///< n, in [1, maxSubsteps].
    bool capped = false;    ///< The limits asked for more than maxSubsteps.
};

/// The estimate for a step of dt from the current velocity evaluation (sim.vel, sim.velocity). Read-only
/// on the state; must run inside the simulation's arena. n = 1 without vortons.
SubstepEstimate EstimateSubsteps(const Simulation::Impl& sim, float dt);

}  // namespace vorton::detail
