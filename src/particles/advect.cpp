// SPDX-License-Identifier: MIT
// Advection of vortons and tracers. Euler uses the velocity of the step's first evaluation; midpoint
// evaluates again at x + u dt/2 (second order) and moves with that velocity.
#include "particles/advect.h"

#include <cstdint>

#include "core/finite.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "velocity/velocity_stage.h"

namespace vorton::detail {

bool Axpy(const Vec3Array& x, const Vec3Array& u, float s, Vec3Array* out) {
    const std::size_t n = x.size();
    out->resize(n);
    // The finiteness of what is written is checked in the same pass (NonFiniteBit): the values are in
    // registers, a separate scan would read the arrays again.
    auto leaf = [&](std::size_t b, std::size_t e) {
        std::uint32_t bad = 0;
        for (std::size_t i = b; i < e; ++i) {
            const float px = x.x[i] + u.x[i] * s, py = x.y[i] + u.y[i] * s, pz = x.z[i] + u.z[i] * s;
            out->x[i] = px;
            out->y[i] = py;
            out->z[i] = pz;
            bad |= NonFiniteBit(px) | NonFiniteBit(py) | NonFiniteBit(pz);
        }
        return bad;
    };
    return ReduceHalving<std::uint32_t>(0, n, 8192, leaf, [](std::uint32_t l, std::uint32_t r) { return l | r; }) == 0;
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
    const bool finite = Axpy(sim.tracerPos, sim.tracerVel, dt, &sim.tracerPos);
    sim.times.ms[kPhaseAdvectTracers] += timer.Lap();
    sim.verifiedFinite = finite ? unsigned(kCheckTracerPos) : 0u;
}

}  // namespace vorton::detail
