// SPDX-License-Identifier: MIT
// Smallest C++ program against the installed package: a vortex ring, a few steps, the state hash.
// Exit code 0 when the ring moved along its axis (it must: U ~ 1 m/s for this ring, SPEC §9).
#include <cinttypes>
#include <cstdio>
#include <vector>

#include <vorton/vorton.h>

int main() {
    vorton::Settings settings;
    settings.threads = 2;
    vorton::Status st;
    auto sim = vorton::Simulation::Create(settings, &st);
    if (!sim) {
        std::fprintf(stderr, "consumer: %s\n", st.message.c_str());
        return 1;
    }
    std::vector<vorton::VortonDesc> ring;
    vorton::RingDesc desc;
    desc.count = 500;
    if (!(st = vorton::MakeRing(desc, settings.ambientTemperature, &ring)).ok() || !(st = sim->AddVortons(ring)).ok()) {
        std::fprintf(stderr, "consumer: %s\n", st.message.c_str());
        return 1;
    }
    for (int k = 0; k < 10; ++k) {
        const vorton::StepStatus ss = sim->Step(1.0f / 30.0f);
        if (!ss.ok()) {
            std::fprintf(stderr, "consumer: step %d: %s\n", k + 1, ss.status.message.c_str());
            return 1;
        }
    }
    const double z = sim->ComputeDiagnostics().centroid[2];
    std::printf("consumer: %zu vortons, 10 steps, ring z = %.3f m, state-hash %016" PRIx64 "\n", sim->VortonCount(), z,
                sim->StateHash());
    return z > 0.1 ? 0 : 1;  // 10 steps of 1/30 s at ~1 m/s: ~0.33 m.
}
