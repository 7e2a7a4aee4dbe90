// SPDX-License-Identifier: MIT
// vorton-bench: prints the build configuration, then CSV. Subcommands:
//   direct (default)            direct methods at N = 1k, 4k, 16k and 1, 2 threads
//   speed-error [--quick] [--csv FILE]   every method/setting: cost against velocity error and jerk
//   jerk [--quick] [--csv FILE]          jerk over time per method and per L (seed Figures 9, 10)
//   perf [--quick]                        machine ratios and ms/step of the reference and scale loads
//   soak [--steps N] [--csv FILE] [--scenes a,b] [--series DIR] [--threads T] [--set "k=v;k=v"]
//                                         every built-in scene for N steps (18000): issue 14's checks;
//                                         --set: vorton-demo setting flags on top of the defaults
//   trajectory [--quick] [--csv FILE] [--threads T]
//                                         ring speed / energy drift / leapfrog period error against cost
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "bench_common.h"

namespace {

bool ParsePositive(const char* flag, const char* v, int* out) {
    char* end = nullptr;
    errno = 0;
    const long n = std::strtol(v, &end, 10);
    if (*v == '\0' || *end != '\0' || errno == ERANGE || n < 1 || n > 100000000) {
        std::fprintf(stderr, "vorton-bench: %s %s: expected an integer in [1, 100000000]\n", flag, v);
        return false;
    }
    *out = int(n);
    return true;
}

}  // namespace

int main(int argc, char** argv) {
    using namespace vorton::bench;
    const std::string cmd = argc > 1 ? argv[1] : "direct";
    BenchArgs a;
    for (int i = 2; i < argc; ++i) {
        const bool hasValue = i + 1 < argc;
        if (!std::strcmp(argv[i], "--quick")) a.quick = true;
        else if (!std::strcmp(argv[i], "--csv") && hasValue) a.csv = argv[++i];
        else if (!std::strcmp(argv[i], "--scenes") && hasValue) a.scenes = argv[++i];
        else if (!std::strcmp(argv[i], "--series") && hasValue) a.series = argv[++i];
        else if (!std::strcmp(argv[i], "--set") && hasValue) a.set = argv[++i];
        else if (!std::strcmp(argv[i], "--steps") && hasValue) {
            if (!ParsePositive("--steps", argv[++i], &a.steps)) return 2;
        } else if (!std::strcmp(argv[i], "--threads") && hasValue) {
            if (!ParsePositive("--threads", argv[++i], &a.threads)) return 2;
        } else {
            std::fprintf(stderr, "vorton-bench: %s: unknown option%s\n", argv[i], hasValue ? "" : " or missing value");
            return 2;
        }
    }
    PrintConfiguration();
    if (cmd == "direct") return RunDirect(a.quick);
    if (cmd == "speed-error") return RunSpeedError(a.quick, a.csv);
    if (cmd == "jerk") return RunJerkSeries(a.quick, a.csv);
    if (cmd == "perf") return RunPerf(a.quick);
    if (cmd == "soak") return RunSoakBench(a);
    if (cmd == "trajectory") return RunTrajectory(a);
    std::fprintf(stderr, "vorton-bench: %s: unknown subcommand (direct, speed-error, jerk, perf, soak, trajectory)\n",
                 cmd.c_str());
    return 2;
}
