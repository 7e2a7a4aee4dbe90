// SPDX-License-Identifier: MIT
// Vorticity relaxation towards curl u (formula and sources in relaxation.h).
#include "physics/relaxation.h"

#include "core/parallel.h"
#include "physics/stretching.h"

namespace vorton::detail {

void RelaxVorticity(const Settings& settings, VelocityContext& vc, VortonSet& vortons, PhysicsScratch& ps) {
    const std::size_t n = vortons.Count();
    // The curl the stretching pass of this sub-step interpolated, when it did (the same values: the
    // positions and the node Jacobian have not changed since).
    const bool reuse = ps.curlValid && ps.curl.size() == n && ps.outsideFlag.size() == n;
    ps.curlValid = false;
    if (n == 0 || !vc.hasNodeVelocity) return;
    if (!reuse && !vc.hasNodeJacobian) {
        NodeJacobian(vc.velocityGrid, vc.nodeVelocity, vc.nodeJacobian);
        vc.hasNodeJacobian = true;
    }
    const float f = settings.relaxation;
    ParallelChunks(n, kParticleChunk, [&](std::size_t b, std::size_t e) {
        float jac[9];  // jac[3 a + b] = d u_a / d x_b
        for (std::size_t i = b; i < e; ++i) {
            Vec3 curl;
            if (reuse) {
                if (ps.outsideFlag[i]) continue;
                curl = ps.curl.get(i);
            } else {
                const Vec3 x = vortons.pos.get(i);
                if (!vc.velocityGrid.Contains(x)) continue;
                InterpolateJacobian(vc.velocityGrid, vc.nodeJacobian, x, jac);
                curl = {jac[7] - jac[5], jac[2] - jac[6], jac[3] - jac[1]};
            }
            // Magnitude-preserving (FLOWVPM's corrected Pedrizzetti): the direction is relaxed towards the
            // field's, |omega| kept, so the relaxation does not diffuse the core the grid smooths.
            const Vec3 w = vortons.vort.get(i);
            const float lw = Length(w), lc = Length(curl);
            if (!(lw > 0.0f) || !(lc > 0.0f)) continue;
            const Vec3 d = w * ((1.0f - f) / lw) + curl * (f / lc);
            const float ld = Length(d);
            if (ld > 0.0f) vortons.vort.set(i, d * (lw / ld));
        }
    });
}

}  // namespace vorton::detail
