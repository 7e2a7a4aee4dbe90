// SPDX-License-Identifier: MIT
// Emit/kill stage (SPEC §2 step 8): particle ages, kill by age with stable compaction (id order kept),
// emission with fractional carry-over, counter-based random numbers keyed by (seed, step, emission index).
#pragma once

#include <cstdint>
#include <vector>

#include "vorton/emitter.h"
#include "vorton/simulation.h"

namespace vorton::detail {

/// One emitter of a simulation: its description and the deterministic running state.
struct EmitterState {
    std::uint32_t id = 0;
    EmitterDesc desc;
    double carry = 0.0;         ///< Fraction of a particle carried to the next step, in [0, 1).
    std::uint64_t emitted = 0;  ///< Particles emitted so far = the next emission index (RNG key).
};

/// Allocates the age channels (age 0, lifetime 0 = never dies) for all current particles; a no-op when
/// they exist. Called when the first emitter is added (pay for what you use).
void EnsureAgeChannels(Simulation::Impl& sim);

/// Appends age 0 / lifetime 0 for `count` newly added vortons or tracers, when the age channels exist.
void AppendAges(Simulation::Impl& sim, std::size_t vortons, std::size_t tracers);

/// The stage: ages += dt, removes particles whose age reached their lifetime, then runs every emitter
/// in the order they were added. Sets *capacityReached when settings.maxVortons / maxTracers stopped
/// an emitter this step. Runs inside the simulation's arena. `time` is the time at the step's start.
void EmitAndKill(Simulation::Impl& sim, float dt, bool* capacityReached);

}  // namespace vorton::detail
