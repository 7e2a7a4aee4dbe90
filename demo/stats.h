// SPDX-License-Identifier: MIT
// --stats: one JSON object per step (JSON Lines).
#pragma once

#include <cstdio>
#include <string>

#include "vorton/vorton.h"

namespace vorton::demo {

/// Formats the stats line of the simulation's current state (no trailing newline).
std::string StatsLine(const Simulation& sim, const StepStatus& status, double msStep);

}  // namespace vorton::demo
