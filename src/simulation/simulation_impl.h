// SPDX-License-Identifier: MIT
// Private state of a Simulation: structure-of-arrays particles, the per-step grid and the scratch
// buffers of every stage (kept across steps so that a step allocates nothing after warm-up).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include "bodies/bodies.h"
#include "bodies/body_scratch.h"
#include "core/particle_sets.h"
#include "core/timer.h"
#include "particles/emitters.h"
#include "particles/remesh.h"
#include "particles/tracer_scalars.h"
#include "physics/physics_scratch.h"
#include "velocity/velocity_stage.h"
#include "vorton/simulation.h"

namespace vorton {

struct Simulation::Impl {
    Settings settings;
    std::unique_ptr<tbb::task_arena> ownArena;
    tbb::task_arena* arena = nullptr;

    // The particles: every per-particle channel lives in its set (core/particle_sets.h), which adds, kills,
    // reorders, replaces, reserves, saves and hashes them all.
    detail::VortonSet vortons;
    detail::TracerSet tracers;
    Diagnostics jerk;  ///< The last jerk (SPEC §8) from the vortons' history channels.

    // Emitters (particles/emitters.h): descriptions, running state and the kill scratch.
    detail::EmitterList emitters;
    detail::TracerScalarGrid tracerScalarGrid;  ///< Scratch of the tracer scalars (particles/tracer_scalars.h).

    // Rigid bodies (src/bodies), in id order; ids are never reused. tracerVolumeAuto is the automatic
    // Settings::tracerVolume (0 until the first body step with tracers fixes it).
    std::vector<BodyInfo> bodies;
    std::uint32_t nextBodyId = 1;
    float tracerVolumeAuto = 0.0f;
    detail::BodyScratch bodyScratch;

    std::uint64_t step = 0;
    double time = 0.0;
    /// State of the remesh's growth cap (Settings::remeshGrowth, particles/remesh.h).
    detail::RemeshState remeshState;
    /// Status of the step that left the state unusable (NonFinite values, or CapacityReached: out of memory
    /// mid-step); Ok while the state is sound. Step refuses to run until RestoreSnapshot replaces the state.
    /// Every field that influences future steps must also be saved by the snapshot (src/simulation/snapshot.cpp).
    Status failed;

    detail::VelocityContext velocity;
    detail::StageLog log;  ///< Phase times and self-verified check groups of the stages (core/timer.h).
    detail::RemeshScratch remesh;    ///< Scratch and replacement population of the remesh (particles/remesh.h).
    detail::PhysicsScratch physics;  ///< Scratch of stretching, baroclinic, combustion, PSE (src/physics).
};

namespace detail {

/// What the body stage reads and writes, from the simulation's state.
inline BodyStage BodyStageOf(Simulation::Impl& s) {
    return {s.settings, s.velocity, s.vortons, s.tracers, s.bodies, s.bodyScratch, s.tracerVolumeAuto, s.log, s.step};
}

/// The velocity stage at the vortons and tracers themselves (the step's first evaluation).
inline void EvaluateVelocity(Simulation::Impl& s, bool deferTracers = false) {
    EvaluateVelocity(s.settings, s.vortons, {s.vortons.pos, &s.vortons.vel, &s.tracers.pos, &s.tracers.vel, &s.tracers.box},
                     s.velocity, s.log, deferTracers);
}

}  // namespace detail

}  // namespace vorton
