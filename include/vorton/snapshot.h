// SPDX-License-Identifier: MIT
// Snapshots and replay (docs/robustness.md "Snapshots"): the complete state of a simulation as a
// versioned binary blob. Simulation::SaveSnapshot / RestoreSnapshot work on memory; these helpers put a
// snapshot in a file (vorton-demo --save-every K DIR writes DIR/snapshot_<step>.vsnap, --restore FILE).
//
// Contract: a snapshot restored into a simulation created with the same settings (the thread count may
// differ) continues bit-identically to the uninterrupted run. A truncated, corrupted, foreign-version or
// incompatible snapshot is rejected with a message naming the problem, and the simulation is unchanged.
#pragma once

#include <cstdint>
#include <string>

#include "vorton/simulation.h"
#include "vorton/status.h"

namespace vorton {

/// Snapshot format version written by this build (restore accepts exactly this version).
constexpr std::uint32_t kSnapshotVersion = 1;

/// Saves sim's snapshot to `path` (written to path + ".tmp", then renamed, so a crash never leaves a
/// partial file under the final name). IoError when the file cannot be written.
Status SaveSnapshotFile(const Simulation& sim, const std::string& path);

/// Restores a snapshot file into sim (see Simulation::RestoreSnapshot). IoError when it cannot be read.
Status RestoreSnapshotFile(Simulation* sim, const std::string& path);

}  // namespace vorton
