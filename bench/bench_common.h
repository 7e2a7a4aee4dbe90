// SPDX-License-Identifier: MIT
#pragma once

#include <string>

namespace vorton::bench {

/// Options of the subcommands (bench_main.cpp parses them; each subcommand reads the ones it documents).
struct BenchArgs {
    bool quick = false;
    std::string csv;     ///< --csv FILE: the CSV also goes to FILE.
    int steps = -1;      ///< --steps N (-1 = the subcommand's default).
    std::string scenes;  ///< --scenes a,b,... (empty = every built-in scene).
    std::string series;  ///< --series DIR: per-scene time series (soak).
    int threads = -1;    ///< --threads T (-1 = the subcommand's default).
    std::string set;     ///< --set "key=value;key=value": vorton-demo setting flags on top (soak).
};

void PrintConfiguration();
/// method,vortons,threads,ms_velocity,ms_step,interactions_per_s for the direct methods.
int RunDirect(bool quick);
/// speed-error: method,params sweep against a double-precision direct reference (issue 3).
int RunSpeedError(bool quick, const std::string& csvPath);
/// jerk: jerk over time per method and per mollification length (seed Figures 9 and 10).
int RunJerkSeries(bool quick, const std::string& csvPath);
/// perf: ratios against the machine (FLOP peak, copy bandwidth, 2-thread speed-up) and ms/step loads.
int RunPerf(bool quick);
/// soak: every built-in scene for N steps with the demo's defaults, issue 14's long-run checks.
int RunSoakBench(const BenchArgs& args);
/// trajectory: end-to-end ring speed, energy drift and leapfrog period error against cost (issue 14).
int RunTrajectory(const BenchArgs& args);

}  // namespace vorton::bench
