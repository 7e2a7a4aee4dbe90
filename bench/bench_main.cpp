// SPDX-License-Identifier: MIT
// vorton-bench: prints the build configuration, then CSV. Subcommands:
//   direct (default)            direct methods at N = 1k, 4k, 16k and 1, 2 threads
//   speed-error [--quick] [--csv FILE]   every method/setting: cost against velocity error and jerk
//   jerk [--quick] [--csv FILE]          jerk over time per method and per L (seed Figures 9, 10)
//   perf [--quick]                        machine ratios and ms/step of the reference and scale loads
#include <cstdio>
#include <cstring>
#include <string>

#include "bench_common.h"

int main(int argc, char** argv) {
    using namespace vorton::bench;
    const std::string cmd = argc > 1 ? argv[1] : "direct";
    bool quick = false;
    std::string csv;
    for (int i = 2; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--quick")) quick = true;
        else if (!std::strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
        else {
            std::fprintf(stderr, "vorton-bench: %s: unknown option\n", argv[i]);
            return 2;
        }
    }
    PrintConfiguration();
    if (cmd == "direct") return RunDirect(quick);
    if (cmd == "speed-error") return RunSpeedError(quick, csv);
    if (cmd == "jerk") return RunJerkSeries(quick, csv);
    if (cmd == "perf") return RunPerf(quick);
    std::fprintf(stderr, "vorton-bench: %s: unknown subcommand (direct, speed-error, jerk, perf)\n", cmd.c_str());
    return 2;
}
