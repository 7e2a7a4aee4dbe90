// SPDX-License-Identifier: MIT
// Stage 7 of the step (SPEC §2, §7): fluid-body interaction, then body update. One sub-stage per file:
//   body_dynamics.cpp    buoyancy F = g (m - rho_bar V), semi-implicit Euler pose advance, impulse update
//   body_flow.cpp        the flow the body induces by its motion (displacement dipole, rotation)
//   vorton_boundary.cpp  no-through / no-slip boundary condition on vortons, angular impulse to the body
//   tracer_collision.cpp tracers projected to the surface, momentum change to the body
//   body_heat.cpp        conduction between body and touching vortons
//   body_stage.cpp       the order of the above (StepBodies)
// The public API (AddBody, RemoveBody, SetBodyState, ...) and validation are in
// src/simulation/simulation_bodies.cpp.
//
// Order within the stage (for every body in id order): the pose is advanced first (dynamic: gravity and
// buoyancy, then x += v dt; kinematic: x += v dt with the host's velocities), the particles advected this
// step are made consistent with the new pose (so that after every step no particle centre lies inside a
// body), and the impulses the fluid gave then update the velocities of dynamic bodies. Bodies are treated
// one after the other; within a body every parallel loop writes only its own particles and the impulse
// sums are deterministic reductions by recursive halving (core/parallel.h).
#pragma once

#include <cstdint>
#include <vector>

#include "bodies/body_scratch.h"
#include "core/particle_sets.h"
#include "core/timer.h"
#include "velocity/velocity_stage.h"
#include "vorton/body.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// What the body stage reads and writes: the bodies (in id order), this step's velocity field, the particles,
/// the stage's scratch, the automatic tracer volume (fixed at the first step with tracers) and the log.
struct BodyStage {
    const Settings& settings;
    const VelocityContext& velocity;
    VortonSet& vortons;
    TracerSet& tracers;
    std::vector<BodyInfo>& bodies;
    BodyScratch& bodyScratch;
    float& tracerVolumeAuto;
    StageLog& log;
    std::uint64_t step;  ///< Index of the step being computed (messages).
};

/// Sums of one body's interaction with the vortons or the tracers (double: exact bookkeeping).
struct BodyExchange {
    double linear[3] = {0, 0, 0};   ///< Impulse on the body (N s).
    double angular[3] = {0, 0, 0};  ///< Angular impulse on the body about its centre (N m s).
    double heat = 0;                ///< Heat into the fluid (J).
    double capacity = 0;            ///< Sum of the touching vortons' heat capacities (J/K), heat stage only.
    std::uint32_t contacts = 0;
    bool nonFinite = false;         ///< A tracer value written was not finite (tracer collisions only).
};
BodyExchange Combine(const BodyExchange& a, const BodyExchange& b);

/// The whole stage. Returns NonFinite naming the body when its state stops being finite.
Status StepBodies(BodyStage& sim, float dt);

// --- Sub-stages (exposed for the unit tests) ---------------------------------------------------------------
/// Density of the fluid the body displaces (kg/m^3): rho' = rho0 (T0/T - 1) of the vortons spread with the
/// tent kernel of one grid cell (the density grid's construction), sampled one cell beyond the surface on
/// both sides of every axis; rho0 without heat.
double SampleBodyDensity(const BodyStage& sim, const BodyDesc& body);
/// Dynamic: v += dt g (m - rho_bar V) / m, then x += v dt, q integrated with Omega. Kinematic: x += v dt.
void AdvanceBody(const BodyStage& sim, BodyDesc* body, float dt);
/// Biot-Savart strength (V_b / 4 pi) 2 Omega spin of the body's own solid-rotation vorticity (m^3/s).
Vec3 BodySpinStrength(const BodyDesc& body);
/// The flow the body induces at x by its own motion (m/s): the displacement dipole of its velocity relative
/// to the ambient flow plus the flow of its rotation (body_flow.cpp).
Vec3 BodyFlowVelocity(const BodyDesc& body, Vec3 ambient, Vec3 x);
/// Moves every vorton and tracer by the flows of all bodies, body after body, u dt, and adds u to their
/// velocities (operator splitting; a body at rest relative to the ambient flow without spin has none), in
/// one pass over the particles. Also marks each tracer's contact candidates among the first
/// kMaskedBodies bodies (BodyScratch::tracerMask) for PrepareTracerContacts.
void AdvectByBodyFlows(BodyStage& sim, float dt);
/// Finds the vortons touching the body (distance to the surface < boundaryThickness * r) and the fluid
/// velocity at their contact points (this step's field plus the flow the bodies induce by their motion). Must
/// run before LinearizeVortonBoundary / ApplyVortonBoundary for this body.
void PrepareVortonContacts(BodyStage& sim, const BodyDesc& body);
/// Adds the linear response of the vortons' impulse on the body to its velocities (placements held fixed).
void LinearizeVortonBoundary(const BodyStage& sim, const BodyDesc& body, BodyLinearization* lin);
/// Boundary condition on the prepared vortons, with the body's velocities in `body`. Returns the impulse
/// the vortons gave the body, -rho0/2 Sum s' x (alpha' - alpha), and the angular impulse about its
/// centre, -rho0/3 Sum s' x (s' x (alpha' - alpha)), s' = x' - c (x' the vorton's new position).
BodyExchange ApplyVortonBoundary(BodyStage& sim, const BodyDesc& body);
/// Finds the tracers inside or on body number `index` (in id order): among its candidates from
/// AdvectByBodyFlows and the tracers earlier bodies moved this step (index < kMaskedBodies), or by a sweep
/// over all tracers. CollideTracers records the tracers it moves for the bodies after it.
void PrepareTracerContacts(BodyStage& sim, const BodyDesc& body, std::size_t index);
/// Adds the linear response of the tracers' impulse on the body to its velocities.
void LinearizeTracerCollisions(const BodyStage& sim, const BodyDesc& body, float tracerMass,
                               BodyLinearization* lin);
/// Tracer collisions for the prepared tracers. Returns -Sum dp and -Sum (x' - c) x dp,
/// dp = m_t (v_surface - u), with the body's velocities in `body`.
BodyExchange CollideTracers(BodyStage& sim, const BodyDesc& body, float tracerMass);
/// Implicit coupling of a dynamic body: solves (M - A) X = M X* + c, M = diag(m I, I_world), for the
/// end-of-step velocities X = (v, Omega) given the velocities X* before the fluid's impulse. Returns false
/// (and leaves X*) when the system is singular.
bool SolveCoupledVelocities(const BodyDesc& body, const BodyLinearization& lin, Vec3* v, Vec3* omega);
/// Heat exchange with the touching vortons for one body; returns the heat into the fluid. Needs heat.
BodyExchange ExchangeHeat(BodyStage& sim, const BodyDesc& body, float dt);
/// Tracer mass (kg) used by the collisions: rho0 * tracerVolume (automatic volume when 0, fixed at the
/// first call with tracers).
float TracerMass(BodyStage& sim);

}  // namespace vorton::detail
