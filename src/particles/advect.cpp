// SPDX-License-Identifier: MIT
// Advection of vortons and tracers. Euler uses the velocity of the step's first evaluation; midpoint
// evaluates again at x + u dt/2 (second order) and moves with that velocity.
#include "particles/advect.h"

#include "core/parallel.h"
#include "core/timer.h"
#include "velocity/velocity_stage.h"

namespace vorton::detail {

void Axpy(const Vec3Array& x, const Vec3Array& u, float s, Vec3Array* out) {
    const std::size_t n = x.size();
    out->resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            out->x[i] = x.x[i] + u.x[i] * s;
            out->y[i] = x.y[i] + u.y[i] * s;
            out->z[i] = x.z[i] + u.z[i] * s;
        }
    });
}

void Advect(Simulation::Impl& sim, float dt) {
    if (sim.settings.integrator == Integrator::Midpoint) {
        // Predictor to the half step, then velocity there (vorticity as updated by this step's physics).
        Axpy(sim.pos, sim.vel, 0.5f * dt, &sim.midPos);
        Axpy(sim.tracerPos, sim.tracerVel, 0.5f * dt, &sim.midTracerPos);
        EvaluateVelocity(sim, sim.midPos, &sim.midTracerPos, &sim.vel, &sim.tracerVel);
    }
    PhaseTimer timer;
    Axpy(sim.pos, sim.vel, dt, &sim.pos);
    sim.times.ms[kPhaseAdvectVortons] += timer.Lap();
    Axpy(sim.tracerPos, sim.tracerVel, dt, &sim.tracerPos);
    sim.times.ms[kPhaseAdvectTracers] += timer.Lap();
}

}  // namespace vorton::detail
