// SPDX-License-Identifier: MIT
// Stage 7 of the step (SPEC §2, §7): fluid-body interaction, then body update, for every body in id order.
//
//   1. pose advance (body_dynamics.cpp): dynamic bodies by gravity and buoyancy, v* = v + dt F/m, then
//      x += v* dt; kinematic bodies by the host's velocities; fixed bodies stay;
//   2. the flow the body induces by its motion (displacement dipole, rotation) moves the particles;
//   3. contacts: vortons within the boundary band, tracers inside or on the body;
//   4. dynamic bodies, implicit coupling: the fluid's impulse is linear in the body's velocities X,
//      (J, L) = c + A X, so the end-of-step velocities solve (M - A) X = M X* + c with M = diag(m, I);
//   5. vorton boundary condition (vorton_boundary.cpp) and tracer collisions (tracer_collision.cpp) with the
//      body moving at X: impulse J = J_v + J_t, angular impulse L = L_v + L_t, both exactly minus what the
//      fluid received;
//   6. heat exchange (body_heat.cpp): heat Q into the fluid, T_b -= Q / C_b (finite capacity);
//   7. dynamic bodies: v = v* + J / m, Omega += R I^-1 R^T L (= X up to the placement's nonlinearity).
// Step 4 is what keeps light bodies stable: with explicit coupling a body lighter than the fluid it drags
// along (the 0.02 kg projectile, a neutrally buoyant ball) receives more impulse per step than it has
// momentum and the exchange oscillates with growing amplitude (the added-mass instability of partitioned
// fluid-structure coupling). The particles are made consistent with the body's pose at the end of the step,
// so after every step no vorton or tracer centre lies inside a body (for bodies that do not overlap).
#include <cmath>
#include <string>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/finite.h"
#include "core/timer.h"

namespace vorton::detail {

BodyExchange Combine(const BodyExchange& a, const BodyExchange& b) {
    BodyExchange r;
    for (int k = 0; k < 3; ++k) {
        r.linear[k] = a.linear[k] + b.linear[k];
        r.angular[k] = a.angular[k] + b.angular[k];
    }
    r.heat = a.heat + b.heat;
    r.capacity = a.capacity + b.capacity;
    r.contacts = a.contacts + b.contacts;
    r.nonFinite = a.nonFinite || b.nonFinite;
    return r;
}

bool SolveCoupledVelocities(const BodyDesc& body, const BodyLinearization& lin, Vec3* v, Vec3* omega) {
    // M = diag(m I, R diag(I) R^T).
    double M[6][6] = {};
    for (int a = 0; a < 3; ++a) M[a][a] = body.mass;
    const Vec3 inertia = PrincipalInertia(body);
    Vec3 axis[3];
    for (int a = 0; a < 3; ++a) {
        Vec3 e{0, 0, 0};
        e[a] = 1.0f;
        axis[a] = Rotate(body.orientation, e);  // column a of R
    }
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
            double sum = 0;
            for (int a = 0; a < 3; ++a) sum += double(axis[a][r]) * inertia[a] * axis[a][c];
            M[3 + r][3 + c] = sum;
        }
    const double x0[6] = {v->x, v->y, v->z, omega->x, omega->y, omega->z};
    double K[6][7];
    for (int r = 0; r < 6; ++r) {
        double rhs = lin.c[r];
        for (int c = 0; c < 6; ++c) {
            K[r][c] = M[r][c] - lin.A[r][c];
            rhs += M[r][c] * x0[c];
        }
        K[r][6] = rhs;
    }
    // Gaussian elimination with partial pivoting (serial, fixed order: deterministic).
    for (int col = 0; col < 6; ++col) {
        int piv = col;
        for (int r = col + 1; r < 6; ++r)
            if (std::fabs(K[r][col]) > std::fabs(K[piv][col])) piv = r;
        if (!(std::fabs(K[piv][col]) > 1e-300)) return false;
        if (piv != col)
            for (int c = 0; c < 7; ++c) std::swap(K[piv][c], K[col][c]);
        for (int r = col + 1; r < 6; ++r) {
            const double f = K[r][col] / K[col][col];
            for (int c = col; c < 7; ++c) K[r][c] -= f * K[col][c];
        }
    }
    double x[6];
    for (int r = 5; r >= 0; --r) {
        double s = K[r][6];
        for (int c = r + 1; c < 6; ++c) s -= K[r][c] * x[c];
        x[r] = s / K[r][r];
    }
    for (double e : x)
        if (!std::isfinite(e)) return false;
    *v = Vec3{float(x[0]), float(x[1]), float(x[2])};
    *omega = Vec3{float(x[3]), float(x[4]), float(x[5])};
    return true;
}

namespace {

Vec3 ToVec(const double (&v)[3]) {
    return {float(v[0]), float(v[1]), float(v[2])};
}

bool FiniteBody(const BodyDesc& d) {
    const Quat& q = d.orientation;
    return IsFinite(d.position) && IsFinite(d.velocity) && IsFinite(d.angularVelocity) &&
           std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) &&
           std::isfinite(d.temperature);
}

}  // namespace

Status StepBodies(BodyStage& sim, float dt) {
    if (sim.bodies.empty()) return {};
    sim.tracers.box.valid = false;  // the body flows and collisions move tracers
    PhaseTimer timer;
    const float tracerMass = sim.tracers.pos.size() > 0 ? TracerMass(sim) : 0.0f;
    const bool heat = sim.settings.heat && sim.vortons.temperature.size() == sim.vortons.pos.size();
    // Every body moves, then the flows of all bodies move the particles (one pass), then each body in turn
    // exchanges momentum and heat with the fluid at its contacts.
    for (BodyInfo& info : sim.bodies) AdvanceBody(sim, &info.desc, dt);
    AdvectByBodyFlows(sim, dt);
    for (std::size_t index = 0; index < sim.bodies.size(); ++index) {
        BodyInfo& info = sim.bodies[index];
        BodyDesc& b = info.desc;
        PrepareVortonContacts(sim, b);
        PrepareTracerContacts(sim, b, index);
        // The velocities the surface moves with during the exchange: the body's own for kinematic and fixed
        // bodies, the implicit end-of-step velocities for dynamic ones.
        BodyDesc moving = b;
        if (b.mode == BodyMode::Dynamic) {
            BodyLinearization lin;
            LinearizeVortonBoundary(sim, b, &lin);
            LinearizeTracerCollisions(sim, b, tracerMass, &lin);
            SolveCoupledVelocities(b, lin, &moving.velocity, &moving.angularVelocity);
        }
        const BodyExchange v = ApplyVortonBoundary(sim, moving);
        const BodyExchange t = CollideTracers(sim, moving, tracerMass);
        const BodyExchange h = heat ? ExchangeHeat(sim, b, dt) : BodyExchange{};

        BodyImpulse& imp = info.impulse;
        imp = BodyImpulse{};
        const double linear[3] = {v.linear[0] + t.linear[0], v.linear[1] + t.linear[1],
                                  v.linear[2] + t.linear[2]};
        const double angular[3] = {v.angular[0] + t.angular[0], v.angular[1] + t.angular[1],
                                   v.angular[2] + t.angular[2]};
        imp.linear = ToVec(linear);
        imp.angular = ToVec(angular);
        imp.linearFromVortons = ToVec(v.linear);
        imp.angularFromVortons = ToVec(v.angular);
        imp.heat = h.heat;
        imp.vortonContacts = v.contacts;
        imp.tracerContacts = t.contacts;
        info.heatTotal += h.heat;
        if (b.heatCapacity > 0.0f && h.heat != 0.0)
            b.temperature = float(double(b.temperature) - h.heat / double(b.heatCapacity));
        if (b.mode == BodyMode::Dynamic) {
            b.velocity = b.velocity + imp.linear * (1.0f / b.mass);
            b.angularVelocity = b.angularVelocity + AngularVelocityChange(b, imp.angular);
        }
    }
    sim.log.times.ms[kPhaseBodies] += timer.Lap();
    // The tracer arrays were finite after advection; the flow pass and the collisions checked what they
    // wrote, so the stage's finiteness check need not scan them again.
    if (sim.bodyScratch.tracersFinite) sim.log.verifiedFinite = kCheckTracerPos | kCheckTracerVel;
    for (const BodyInfo& info : sim.bodies)
        if (!FiniteBody(info.desc))
            return {StatusCode::NonFinite, "non-finite body #" + std::to_string(info.handle.id) +
                                               " state at step " + std::to_string(sim.step + 1) +
                                               " after stage 'bodies'"};
    return {};
}

}  // namespace vorton::detail
