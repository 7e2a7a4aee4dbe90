// SPDX-License-Identifier: MIT
// The flow a body induces by its own motion, applied to every vorton and tracer by operator splitting
// (after the advection of stage 6, before the boundary condition reads the velocities; SPEC §7):
//
// 1. Displacement (potential) flow of the body moving at U relative to the ambient flow: the dipole
//      u_D(x) = (R_e^3 / 2) (3 (U . e) e - U) / |s|^3,   s = x - c, e = s / |s|,   |s| >= R_e,
//    exact for a sphere in ideal flow (R_e = R; its normal velocity at the surface is U . n, so the fluid
//    goes around the body instead of into it), the equal-volume sphere for a box (R_e = (3 V / 4 pi)^(1/3),
//    exact far field); inside R_e its surface value along e. Without it the vortons' field does not know
//    that the body displaces fluid: tracers pile up on the front of a moving body and are stopped again
//    every step (a spurious drag ~ (tracer mass in contact) / dt), and the boundary layer has to supply the
//    no-through condition too. The boundary condition then enforces the no-slip part.
// 2. Rotation (the "spin term", weight `spin`): a rigid body spinning at Omega carries the vorticity of
//    solid rotation, 2 Omega, over its volume V_b. The vortons only hold the fluid's vorticity, so without
//    this term a spinning body could only shed the counter-rotating vorticity of its boundary layer and the
//    fluid would swirl against the spin (the velocity jump across the boundary layer needs the body's
//    vorticity on its inner side; Biot-Savart of the layer alone is the field of a non-solenoidal sheet).
//    The body's vorticity induces, by Biot-Savart,
//      u_B(x) = spin (V_b / 4 pi) 2 Omega x s / |s|^3   outside (|s| >= R_e),
//      u_B(x) = spin (V_b / 4 pi) 2 Omega x s / R_e^3   inside  (solid-body-like, continuous at R_e),
//    exact for a sphere (the field of a uniformly vortical ball; with the shed boundary layer it becomes the
//    viscous rotlet R^3 Omega x s / |s|^3), the equal-volume sphere for a box.
// Every particle moves by (u_D + u_B) dt and the velocity it reports gains u_D + u_B.
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct FlowParams {
    Vec3 c, strength, relative;  // centre, (V/4pi) 2 Omega spin, U - ambient
    float re = 0.0f, re3 = 0.0f;
    bool spin = false, displace = false;
};

FlowParams Params(const BodyDesc& body, Vec3 ambient) {
    FlowParams p;
    p.c = body.position;
    p.re3 = float(3.0 * BodyVolume(body) / (4.0 * kPi));
    p.re = float(Cbrt(p.re3));
    p.spin = body.spin > 0.0f && !(body.angularVelocity == Vec3{0, 0, 0});
    p.strength = BodySpinStrength(body);
    p.relative = body.velocity - ambient;
    p.displace = !(p.relative == Vec3{0, 0, 0});
    return p;
}

Vec3 Flow(const FlowParams& p, Vec3 x) {
    const Vec3 s = x - p.c;
    const float d2 = s.x * s.x + s.y * s.y + s.z * s.z;
    const float d3 = d2 * std::sqrt(d2);
    const float inv = 1.0f / (d3 > p.re3 ? d3 : p.re3);
    const float ks = (p.spin ? 1.0f : 0.0f) * inv, kd = (p.displace ? 1.0f : 0.0f) * (0.5f * p.re3) * inv;
    const float q =
        3.0f * (p.relative.x * s.x + p.relative.y * s.y + p.relative.z * s.z) / (d2 > 1e-30f ? d2 : 1e-30f);
    return Cross(p.strength, s) * ks + (s * q - p.relative) * kd;
}

// The same formulas as Flow(), written branch-free over plain arrays so that the loop vectorises (the
// per-particle cost is what the stage pays for every body and every particle); the constants of one body
// are a BodyFlowConstants (body_scratch.h).
using FlowConstants = BodyFlowConstants;

// Returns 1 when a value written is not finite (checked as it is written: see NonFiniteBit). Cloned per ISA
// like the velocity kernels (per-lane IEEE operations in the same order: the same bits on every machine).
VORTON_SIMD_CLONES std::uint32_t FlowRange(
    const FlowConstants k, float dt, std::size_t count, float* __restrict px, float* __restrict py,
    float* __restrict pz, float* __restrict vx, float* __restrict vy, float* __restrict vz) {
    std::uint32_t bad = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const float sx = px[i] - k.cx, sy = py[i] - k.cy, sz = pz[i] - k.cz;
        const float d2 = sx * sx + sy * sy + sz * sz;
        // max(|s|, R_e)^3 = max(|s|^3, R_e^3): one division serves both terms.
        const float d3 = d2 * std::sqrt(d2);
        const float inv = 1.0f / (d3 > k.re3 ? d3 : k.re3);
        const float ks = k.spin * inv, kd = k.displace * k.half * inv;
        const float q =
            3.0f * (k.ux0 * sx + k.uy0 * sy + k.uz0 * sz) / (d2 > 1e-30f ? d2 : 1e-30f);  // 3 (U.e)/|s|
        const float ux = (k.sy0 * sz - k.sz0 * sy) * ks + (sx * q - k.ux0) * kd;
        const float uy = (k.sz0 * sx - k.sx0 * sz) * ks + (sy * q - k.uy0) * kd;
        const float uz = (k.sx0 * sy - k.sy0 * sx) * ks + (sz * q - k.uz0) * kd;
        px[i] += ux * dt;
        py[i] += uy * dt;
        pz[i] += uz * dt;
        vx[i] += ux;
        vy[i] += uy;
        vz[i] += uz;
        bad |= NonFiniteBit(px[i]) | NonFiniteBit(py[i]) | NonFiniteBit(pz[i]) | NonFiniteBit(vx[i]) |
               NonFiniteBit(vy[i]) | NonFiniteBit(vz[i]);
    }
    return bad;
}

// mask[i] bit q: particle i in the sphere (centre[q], reach2[q]): Dot(x - c, x - c) <= reach^2, the same
// floats as PrepareTracerContacts' test. Vectorised over the particles, one body after the other.
VORTON_SIMD_CLONES void MaskRange(
    const std::vector<Vec3>& centre, const std::vector<float>& reach2, std::size_t count, const float* __restrict px,
    const float* __restrict py, const float* __restrict pz, std::uint8_t* __restrict mask) {
    for (std::size_t i = 0; i < count; ++i) mask[i] = 0;
    for (std::size_t q = 0; q < centre.size(); ++q) {
        const float cx = centre[q].x, cy = centre[q].y, cz = centre[q].z, r2 = reach2[q];
        const std::uint8_t bit = std::uint8_t(1u << q);
        for (std::size_t i = 0; i < count; ++i) {
            const float dx = px[i] - cx, dy = py[i] - cy, dz = pz[i] - cz;
            mask[i] |= dx * dx + dy * dy + dz * dz <= r2 ? bit : std::uint8_t(0);
        }
    }
}

FlowConstants Constants(const FlowParams& p) {
    return {p.strength.x, p.strength.y, p.strength.z, p.relative.x, p.relative.y, p.relative.z,
            p.spin ? 1.0f : 0.0f, p.displace ? 1.0f : 0.0f, p.c.x, p.c.y, p.c.z, p.re3, 0.5f * p.re3};
}

// The flows of all bodies, body after body on every particle (the arithmetic of one body at a time), in one
// pass: each chunk of particles stays in cache while the bodies are applied to it, so the particle arrays
// cross memory once instead of once per body. With `mask`, also the contact candidates: bit b of mask[i] is
// set when the moved particle lies in body b's bounding sphere plus clearance (the test
// PrepareTracerContacts makes, on the same floats).
// Returns true when every value written is finite.
bool ApplyAll(const std::vector<FlowConstants>& flows, const std::vector<Vec3>& centre,
              const std::vector<float>& reach2, Vec3Array& pos, Vec3Array* vel, float dt, std::uint8_t* mask) {
    const std::size_t n = pos.size();
    if (vel->size() != n) vel->resize(n);
    if (flows.empty() && !mask) return true;
    auto leaf = [&](std::size_t b, std::size_t e) {
        float* px = pos.x.data() + b;
        float* py = pos.y.data() + b;
        float* pz = pos.z.data() + b;
        std::uint32_t bad = 0;
        for (const FlowConstants& k : flows)
            bad |= FlowRange(k, dt, e - b, px, py, pz, vel->x.data() + b, vel->y.data() + b, vel->z.data() + b);
        if (!mask) return bad;
        MaskRange(centre, reach2, e - b, px, py, pz, mask + b);
        return bad;
    };
    auto combine = [](std::uint32_t l, std::uint32_t r) { return l | r; };
    return ReduceHalving<std::uint32_t>(0, n, 4096, leaf, combine) == 0;
}

}  // namespace

void AdvectByBodyFlows(BodyStage& sim, float dt) {
    BodyScratch& bs = sim.bodyScratch;
    std::vector<FlowConstants>& flows = bs.flows;
    std::vector<Vec3>& centre = bs.flowCentre;
    std::vector<float>& reach2 = bs.flowReach2;
    flows.clear();
    centre.clear();
    reach2.clear();
    for (const BodyInfo& info : sim.bodies) {
        const FlowParams p = Params(info.desc, sim.settings.ambientVelocity);
        if (p.spin || p.displace) flows.push_back(Constants(p));
        if (centre.size() < kMaskedBodies) {
            const float reach = BoundingRadius(info.desc) + Clearance(info.desc);
            centre.push_back(info.desc.position);
            reach2.push_back(reach * reach);
        }
    }
    ApplyAll(flows, centre, reach2, sim.vortons.pos, &sim.vortons.vel, dt, nullptr);
    bs.tracerMask.resize(sim.tracers.pos.size());
    bs.tracersFinite = ApplyAll(flows, centre, reach2, sim.tracers.pos, &sim.tracers.vel, dt, bs.tracerMask.data());
    bs.movedTracers.clear();
}

Vec3 BodySpinStrength(const BodyDesc& body) {
    // (V_b / 4 pi) 2 Omega spin.
    return body.angularVelocity * float(BodyVolume(body) / (4.0 * kPi) * 2.0 * body.spin);
}

Vec3 BodyFlowVelocity(const BodyDesc& body, Vec3 ambient, Vec3 x) {
    return Flow(Params(body, ambient), x);
}

}  // namespace vorton::detail
