// SPDX-License-Identifier: MIT
// Private state of a Simulation: structure-of-arrays particles, the per-step grid and the scratch
// buffers of every stage (kept across steps so that a step allocates nothing after warm-up).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include "bodies/body_scratch.h"
#include "core/arrays.h"
#include "grid/uniform_grid.h"
#include "physics/physics_scratch.h"
#include "particles/emitters.h"
#include "particles/tracer_scalars.h"
#include "velocity/kernel.h"
#include "velocity/poisson.h"
#include "velocity/treecode.h"
#include "vorton/simulation.h"

namespace vorton {

/// Indices into PhaseTimes::ms (names in simulation.cpp).
enum Phase : int {
    kPhaseGrid = 0,
    kPhaseTree,
    kPhaseVelocity,
    kPhaseStretching,
    kPhaseBaroclinic,
    kPhaseCombustion,
    kPhasePse,
    kPhaseHeat,
    kPhaseAdvectVortons,
    kPhaseAdvectTracers,
    kPhaseBodies,
    kPhaseEmit,
};

/// Everything the velocity stage produces in one evaluation and the later stages reuse.
struct VelocityContext {
    detail::UniformGrid grid;          ///< Grid fitted this step (partition grid for PSE, sampling grid).
    detail::UniformGrid velocityGrid;  ///< Grid the node velocity lives on (== grid except Poisson expanded).
    float coreLength = 0.0f;           ///< Mollified core radius L*h this step (0 when mollify is off).
    detail::SourceSet sources;
    detail::SourceSet picSources;      ///< One temporary source per grid node (regrid pic).
    detail::Vec3Array picAlpha, picNodeAlpha;  ///< Scratch of the PIC splat.
    detail::SlabBins splatBins;                ///< Scratch of the PIC splat.
    detail::Vec3Array nodePositions;
    detail::Vec3Array nodeVelocity;    ///< Valid when hasNodeVelocity.
    bool hasNodeVelocity = false;
    detail::PackedField packedVelocity;  ///< nodeVelocity packed for sampling (grid methods, tracers).
    std::vector<float> nodeJacobian[9];  ///< d u_a / d x_b at nodes (stretching), when computed.
    bool hasNodeJacobian = false;
    detail::TreeCodePtr tree;
    detail::PoissonSolverPtr poisson;
    detail::PoissonReport poissonReport;
    detail::Vec3Array scratchTargets, scratchVelocity;
    std::vector<std::uint32_t> outsideIndex;  ///< Particles outside the grid (evaluated directly).
    std::vector<std::uint8_t> outsideFlags;   ///< Per particle: 1 = outside the grid (scratch, reused).
};

struct Simulation::Impl {
    Settings settings;
    std::unique_ptr<tbb::task_arena> ownArena;
    tbb::task_arena* arena = nullptr;

    // Vortons (id = index; removal compacts stably so id order is preserved).
    detail::Vec3Array pos, vort, vel;
    std::vector<float> radius;
    std::vector<float> temperature;  ///< Allocated only when settings.heat (K).
    std::vector<float> fuel, flame;  ///< Allocated only when settings.combustion.

    // Jerk history: positions after the previous three steps (hist[0] newest).
    detail::Vec3Array hist[3];
    int histCount = 0;
    Diagnostics jerk;

    // Tracers.
    detail::Vec3Array tracerPos, tracerVel;

    // Emitters and particle ages (particles/emitters.cpp). The age channels exist once an emitter has been
    // added (hasAges): age in s since birth, lifetime in s (0 = never dies). Killing compacts every
    // per-vorton / per-tracer array stably: a new per-particle array must be added to CompactVortons /
    // CompactTracers there.
    std::vector<detail::EmitterState> emitters;
    std::uint32_t nextEmitterId = 1;
    bool hasAges = false;
    std::vector<float> vortonAge, vortonLifetime, tracerAge, tracerLifetime;
    std::vector<std::uint8_t> killScratch;  ///< Per-particle "dies this step" flags.

    // Tracer scalars for rendering (particles/tracer_scalars.cpp), sampled from grids at the end of each
    // step: temperature only when settings.heat, fuel/flame/smoke only when settings.combustion.
    std::vector<float> tracerTemperature, tracerFuel, tracerFlame, tracerSmoke;
    detail::TracerScalarGrid tracerScalarGrid;

    // Rigid bodies (src/bodies), in id order; ids are never reused. tracerVolumeAuto is the automatic
    // Settings::tracerVolume (0 until the first body step with tracers fixes it).
    std::vector<BodyInfo> bodies;
    std::uint32_t nextBodyId = 1;
    float tracerVolumeAuto = 0.0f;
    detail::BodyScratch bodyScratch;

    std::uint64_t step = 0;
    double time = 0.0;
    /// Status of the step that left the state unusable (NonFinite values, or CapacityReached: out of memory
    /// mid-step); Ok while the state is sound. Step refuses to run until RestoreSnapshot replaces the state.
    /// Every field that influences future steps must also be saved by the snapshot (src/core/snapshot.cpp).
    Status failed;

    VelocityContext velocity;
    detail::Vec3Array midPos, midTracerPos, vel0, tracerVel0;  ///< Midpoint integrator scratch.
    PhaseTimes times;
    /// Box of all tracer positions as the tracer advection wrote them (lo xyz, hi xyz), valid until anything
    /// else moves, adds or removes a tracer (bodies, emitters, AddTracers, RestoreSnapshot clear it); the next
    /// grid fit uses it instead of reading the tracers again, and clears it.
    struct TracerBox {
        bool valid = false;
        float box[6] = {};
    } tracerBox;
    /// Check groups (core/finite.h) the last stage verified in its own pass over what it wrote (tracer
    /// sampling, tracer advection); the finiteness check after the stage skips them, then clears this.
    unsigned verifiedFinite = 0;
    detail::PhysicsScratch physics;  ///< Scratch of stretching, baroclinic, combustion, PSE (src/physics).
};

}  // namespace vorton
