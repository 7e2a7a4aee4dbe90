// SPDX-License-Identifier: MIT
// The flow induced by a body's own rotation (the "spin term" of the boundary condition, SPEC §7).
//
// A rigid body spinning at Omega carries the vorticity of solid rotation, 2 Omega, over its volume V_b. The
// vortons only hold the fluid's vorticity, so without this term a spinning body could only shed the
// counter-rotating vorticity of its boundary layer, and the fluid would swirl against the spin (the
// velocity jump across the boundary layer needs the body's vorticity on its inner side; Biot-Savart of the
// layer alone is the field of a non-solenoidal sheet). The body's vorticity induces, by Biot-Savart,
//
//   u_B(x) = spin (V_b / 4 pi) 2 Omega x s / |s|^3   outside (|s| >= R_e, s = x - c),
//   u_B(x) = spin (V_b / 4 pi) 2 Omega x s / R_e^3   inside  (solid-body-like, continuous at R_e),
//
// exact for a sphere (R_e = R: the field of a uniformly vortical ball; with the impulsively started
// boundary layer it gives the viscous rotlet R^3 Omega x s / |s|^3 in the steady state), and the
// equal-volume sphere for a box (R_e = (3 V_b / 4 pi)^(1/3); exact far field). The stage applies it by
// operator splitting after the advection: every vorton and tracer moves by u_B dt and u_B is added to the
// velocity it reports, before the boundary condition reads that velocity.
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

void Apply(const BodyDesc& body, Vec3 strength, float re3, Vec3Array& pos, Vec3Array* vel, float dt) {
    const std::size_t n = pos.size();
    const bool haveVel = vel && vel->size() == n;
    const Vec3 c = body.position;
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3 s = pos.get(i) - c;
            const float d2 = Dot(s, s);
            const float k = d2 * std::sqrt(d2) > re3 ? 1.0f / (d2 * std::sqrt(d2)) : 1.0f / re3;
            const Vec3 u = Cross(strength, s) * k;
            pos.add(i, u * dt);
            if (haveVel) vel->add(i, u);
        }
    });
}

}  // namespace

Vec3 BodySpinStrength(const BodyDesc& body) {
    // (V_b / 4 pi) 2 Omega spin.
    return body.angularVelocity * float(BodyVolume(body) / (4.0 * kPi) * 2.0 * body.spin);
}

Vec3 BodySpinVelocity(const BodyDesc& body, Vec3 x) {
    if (!(body.spin > 0.0f)) return {};
    const Vec3 s = x - body.position;
    const float d2 = Dot(s, s);
    const float re3 = float(3.0 * BodyVolume(body) / (4.0 * kPi));
    const float k = d2 * std::sqrt(d2) > re3 ? 1.0f / (d2 * std::sqrt(d2)) : 1.0f / re3;
    return Cross(BodySpinStrength(body), s) * k;
}

void AdvectByBodySpin(Simulation::Impl& sim, const BodyDesc& body, float dt) {
    if (!(body.spin > 0.0f) || body.angularVelocity == Vec3{0, 0, 0}) return;
    const Vec3 strength = BodySpinStrength(body);
    const float re3 = float(3.0 * BodyVolume(body) / (4.0 * kPi));
    Apply(body, strength, re3, sim.pos, &sim.vel, dt);
    Apply(body, strength, re3, sim.tracerPos, &sim.tracerVel, dt);
}

}  // namespace vorton::detail
