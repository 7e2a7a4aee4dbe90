// SPDX-License-Identifier: MIT
// Stage 3 of the step (SPEC §4): vortex stretching and tilting in the transpose form at the true rate,
//
//   d omega_a / dt = Sum_b omega_b d u_b / d x_a = ((grad u)^T omega)_a,
//
// with a stability cap (Settings::stretchLimit). See stretching.cpp for the Jacobian sources.
#pragma once

#include <cstddef>
#include <vector>

#include "core/particle_sets.h"
#include "physics/physics_scratch.h"
#include "velocity/velocity_stage.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Transpose-form rate for the Jacobian jac[a*3+b] = d u_a / d x_b: rate_a = Sum_b omega_b jac[b*3+a].
inline Vec3 StretchRate(const float jac[9], Vec3 w) {
    return {w.x * jac[0] + w.y * jac[3] + w.z * jac[6], w.x * jac[1] + w.y * jac[4] + w.z * jac[7],
            w.x * jac[2] + w.y * jac[5] + w.z * jac[8]};
}

/// One explicit step omega + rate dt. With limit > 0 the change is capped at |delta| <= limit |omega|
/// (direction kept), so |omega| changes by at most the fraction `limit` per step; *capped tells whether
/// the cap acted. limit = 0 applies the exact rate.
Vec3 StretchUpdate(Vec3 omega, Vec3 rate, float dt, float limit, bool* capped);

/// Analytic stretching rate at targets (tpos, tvort) induced by the sources `src` (mollified plug kernel
/// of SPEC §3) whose vorticity is svort and strength scale sscale = r^3/3: the exact gradient of the
/// kernel the velocity stage sums, (grad u)^T omega = Sum_j s_j [K (omega x omega_j) + K' (omega . (omega_j x d)) d/|d|],
/// K' = -3/|d|^4 outside the core and 0 inside. Parallel over fixed chunks of targets, SIMD across
/// targets; bit-identical for any thread count and ISA. Overwrites *rate.
void KernelStretchRate(const SourceSet& src, const Vec3Array& svort, const std::vector<float>& sscale,
                       const Vec3Array& tpos, const Vec3Array& tvort, Vec3Array* rate);

/// The stage: rate from the analytic kernel gradient (direct-vortons) or from the grid Jacobian of the
/// node velocity (grid methods and tree-vortons; vortons outside the grid use the analytic sum), then
/// the capped explicit update of the vortons' vorticity. Records the count of capped vortons in ps.
void Stretch(const Settings& settings, VelocityContext& vc, VortonSet& vortons, PhysicsScratch& ps, float dt);

}  // namespace vorton::detail
