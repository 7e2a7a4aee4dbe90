// SPDX-License-Identifier: MIT
// Invariants (SPEC §9), jerk (SPEC §8), the state hash and finiteness checks.
#pragma once

#include <cstdint>

#include "core/simulation_impl.h"

namespace vorton::detail {

Diagnostics ComputeDiagnostics(const Simulation::Impl& sim);
/// After the move: jerk from the new positions and the three previous ones, then shifts the history.
void UpdateJerk(Simulation::Impl& sim, float dt);
std::uint64_t HashState(const Simulation::Impl& sim);
/// Index of the first non-finite item (or SIZE_MAX). Deterministic and parallel.
std::size_t FirstNonFinite(const Vec3Array& a);
std::size_t FirstNonFinite(const std::vector<float>& a);

}  // namespace vorton::detail
