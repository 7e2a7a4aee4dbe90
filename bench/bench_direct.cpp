// SPDX-License-Identifier: MIT
// Direct-summation throughput: interactions per second of the vectorised kernel at 1 and 2 threads.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <thread>

#include "bench_common.h"
#include "core/simd.h"
#include "simulation/simulation_impl.h"
#include "vorton/vorton.h"

namespace vorton::bench {

void PrintConfiguration() {
    std::string cpu = "unknown";
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("model name", 0) == 0) {
            cpu = line.substr(line.find(':') + 2);
            break;
        }
    std::printf("# vorton-bench %s, compiler %s, build %s, flags -O2/-O3 -ffp-contract=off, target_clones %s%s\n",
                "0.1.0", __VERSION__,
#ifdef NDEBUG
                "Release",
#else
                "Debug",
#endif
                VORTON_SIMD_CLONES_NAME, "");
    std::printf("# cpu: %s, hardware threads: %u\n", cpu.c_str(), std::thread::hardware_concurrency());
}

int RunDirect(bool quick) {
    std::printf("method,vortons,threads,ms_velocity,ms_step,interactions_per_s\n");
    const int sizes[] = {1000, 4000, 16000};
    for (VelocityMethod m : {VelocityMethod::DirectVortons, VelocityMethod::DirectGrid})
        for (int n : sizes)
            for (int threads : {1, 2}) {
                Settings s;
                s.velocityMethod = m;
                s.viscosity = 0;
                s.stretching = false;
                s.threads = threads;
                s.trackJerk = false;
                RingDesc ring;
                ring.count = n;
                std::vector<VortonDesc> v;
                MakeRing(ring, 300, &v);
                Status st;
                auto sim = Simulation::Create(s, &st);
                sim->AddVortons(v);
                sim->Step(0.01f);  // warm-up
                const int reps = quick ? 2 : std::max(2, int(4e8 / (double(v.size()) * v.size())));
                double msStep = 0, msVel = 0;
                for (int r = 0; r < reps; ++r) {
                    const auto t0 = std::chrono::steady_clock::now();
                    sim->Step(0.01f);
                    msStep += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                    msVel += sim->LastPhaseTimes().ms[2];
                }
                msStep /= reps;
                msVel /= reps;
                // Interactions per step: sources x (vortons evaluated directly + grid nodes evaluated).
                const auto& vc = sim->GetImpl().velocity;
                const double targets = (m == VelocityMethod::DirectVortons ? double(v.size()) : 0.0) +
                                       (vc.hasNodeVelocity ? double(vc.grid.NodeCount()) : 0.0);
                const double inter = double(v.size()) * targets;
                std::printf("%s,%zu,%d,%.3f,%.3f,%.4g\n", ToString(m), v.size(), threads, msVel, msStep,
                            inter / (msVel * 1e-3));
            }
    return 0;
}

}  // namespace vorton::bench
