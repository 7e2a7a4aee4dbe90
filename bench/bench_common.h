// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace vorton::bench {

void PrintConfiguration();
/// method,vortons,threads,ms_velocity,ms_step,interactions_per_s for the direct methods.
int RunDirect(bool quick);
/// speed-error: method,params sweep against a double-precision direct reference (issue 3).
int RunSpeedError(bool quick, const std::string& csvPath);
/// jerk: jerk over time per method and per mollification length (seed Figures 9 and 10).
int RunJerkSeries(bool quick, const std::string& csvPath);
/// perf: ratios against the machine (FLOP peak, copy bandwidth, 2-thread speed-up) and ms/step loads.
int RunPerf(bool quick);

}  // namespace vorton::bench
