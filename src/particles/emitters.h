// SPDX-License-Identifier: MIT
// Emit/kill stage (SPEC §2 step 8): particle ages, kill by age with stable compaction (id order kept),
// emission with fractional carry-over, counter-based random numbers keyed by (seed, step, emission index).
#pragma once

#include <cstdint>
#include <vector>

#include "core/particle_sets.h"
#include "vorton/emitter.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// One emitter of a simulation: its description and the deterministic running state.
struct EmitterState {
    std::uint32_t id = 0;
    EmitterDesc desc;
    double carry = 0.0;         ///< Fraction of a particle carried to the next step, in [0, 1).
    std::uint64_t emitted = 0;  ///< Particles emitted so far = the next emission index (RNG key).
};

/// The emitters of a simulation in the order they were added (the order they run), and the kill scratch.
struct EmitterList {
    std::vector<EmitterState> items;
    std::uint32_t nextId = 1;
    std::vector<std::uint8_t> dead;  ///< Per-particle "dies this step" flags.
};

/// The stage: ages += dt, removes particles whose age reached their lifetime, then runs every emitter
/// in the order they were added. Sets *capacityReached when settings.maxVortons / maxTracers stopped
/// an emitter this step. Runs inside the simulation's arena. `time` is the time at the step's start,
/// `step` its index (the random key). A no-op until an emitter was added (the age channels exist).
void EmitAndKill(const Settings& settings, std::uint64_t step, double time, EmitterList& emitters,
                 VortonSet& vortons, TracerSet& tracers, float dt, bool* capacityReached);

/// The vortons the vorton emitters keep alive at time t (s since the start), without remeshing:
/// Sum rate x duty x min(maxAge, t) (t alone for maxAge 0, immortal vortons). The remesh's growth cap
/// budgets for them (particles/remesh.h).
double NaturalPopulation(const EmitterList& emitters, double time);

}  // namespace vorton::detail
