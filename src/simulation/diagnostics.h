// SPDX-License-Identifier: MIT
// Invariants (SPEC §9), jerk (SPEC §8), the state hash and the finiteness check of a whole state.
#pragma once

#include <cstdint>
#include <string>

#include "simulation/simulation_impl.h"

namespace vorton::detail {

Diagnostics ComputeDiagnostics(const Simulation::Impl& sim);
/// After the move: jerk from the new positions and the three previous ones, then shifts the history.
void UpdateJerk(Simulation::Impl& sim, float dt);
/// FNV-1a over the clock, every hashed particle channel (per particle in id order), emitters and bodies.
std::uint64_t HashState(const Simulation::Impl& sim);
/// The first non-finite value in the check groups `groups` (core/finite.h), e.g. "vorton vorticity #3" or
/// "body #1 state", or "" when finite.
std::string FirstNonFiniteItem(const Simulation::Impl& sim, unsigned groups);

}  // namespace vorton::detail
