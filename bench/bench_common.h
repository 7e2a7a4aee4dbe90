// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace vorton::bench {

void PrintConfiguration();
/// method,vortons,threads,ms_velocity,ms_step,interactions_per_s for the direct methods.
int RunDirect(bool quick);

}  // namespace vorton::bench
