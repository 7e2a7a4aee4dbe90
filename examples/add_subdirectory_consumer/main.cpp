// SPDX-License-Identifier: MIT
// A "game" that builds Vorton from source (add_subdirectory or FetchContent) and runs it in its own
// two-thread arena. Exit code 0 when the ring moved along its axis.
#include <cinttypes>
#include <cstdio>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include <vorton/vorton.h>

int main() {
    tbb::task_arena arena(2);  // The game's threads for the fluid.
    vorton::Settings settings;
    vorton::Status st;
    auto sim = vorton::Simulation::Create(settings, &st, &arena);
    std::vector<vorton::VortonDesc> ring;
    vorton::RingDesc desc;
    desc.count = 500;
    if (sim && (st = vorton::MakeRing(desc, settings.ambientTemperature, &ring)).ok()) st = sim->AddVortons(ring);
    if (!sim || !st.ok()) {
        std::fprintf(stderr, "game: %s\n", st.message.c_str());
        return 1;
    }
    for (int k = 0; k < 10; ++k) {
        const vorton::StepStatus ss = sim->Step(1.0f / 30.0f);
        if (!ss.ok()) {
            std::fprintf(stderr, "game: step %d: %s\n", k + 1, ss.status.message.c_str());
            return 1;
        }
    }
    const double z = sim->ComputeDiagnostics().centroid[2];
    std::printf("game (%s): %zu vortons, ring z = %.3f m, state-hash %016" PRIx64 "\n", CONSUMER_HOW, sim->VortonCount(),
                z, sim->StateHash());
    return z > 0.1 ? 0 : 1;  // 10 steps of 1/30 s at ~1 m/s: ~0.33 m.
}
