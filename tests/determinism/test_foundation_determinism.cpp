// SPDX-License-Identifier: MIT
// Determinism contract (SPEC §12): the ring scene with >= 4000 vortons and tracers gives bit-identical
// state after every step for thread counts 1, 2, 3, 4, 8, 16 and three repeats; hashes agree; FTZ/DAZ set
// by the host does not change the bits.
#include <gtest/gtest.h>

#include "core/fp_env.h"
#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

std::unique_ptr<Simulation> RingScene(VelocityMethod m, Integrator integrator, int threads) {
    io::Scene scene;
    const Status st = io::LoadScene("ring", &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    scene.settings.velocityMethod = m;
    scene.settings.integrator = integrator;
    scene.settings.threads = threads;
    Status cs;
    auto sim = io::CreateSimulation(scene, 4000, 6000, &cs);
    EXPECT_TRUE(sim) << cs.message;
    return sim;
}

void SweepThreads(VelocityMethod m, Integrator integrator, int steps) {
    auto ref = RingScene(m, integrator, 1);
    ASSERT_GE(ref->VortonCount(), 4000u);
    ASSERT_GE(ref->TracerCount(), 4000u);
    std::vector<std::unique_ptr<Simulation>> others;
    for (int repeat = 0; repeat < 3; ++repeat)
        for (int t : {1, 2, 3, 4, 8, 16}) others.push_back(RingScene(m, integrator, t));
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(ref->Step(1.0f / 30).ok());
        for (std::size_t o = 0; o < others.size(); ++o) {
            ASSERT_TRUE(others[o]->Step(1.0f / 30).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << ToString(m) << " run " << o << " step " << k + 1 << ": " << where << " hash " << std::hex
                << ref->StateHash() << " vs " << others[o]->StateHash();
        }
    }
    std::printf("%s/%s final hash %016llx\n", ToString(m), ToString(integrator), (unsigned long long)ref->StateHash());
}

}  // namespace

TEST(Determinism, DirectVortonsEveryStepAllThreadCounts) { SweepThreads(VelocityMethod::DirectVortons, Integrator::Euler, 4); }
TEST(Determinism, DirectGridEveryStepAllThreadCounts) { SweepThreads(VelocityMethod::DirectGrid, Integrator::Euler, 4); }
TEST(Determinism, MidpointEveryStepAllThreadCounts) { SweepThreads(VelocityMethod::DirectGrid, Integrator::Midpoint, 3); }

TEST(Determinism, HostFlushToZeroDoesNotChangeBits) {
    // The library installs the IEEE default environment for every step; a host running with FTZ/DAZ
    // (common in games) must get the same bits. Tiny vorticity makes denormals likely.
    const auto ring = test::StandardRing(2000, 0.2f, 1e-36f);
    auto run = [&](bool ftz) {
        const std::uint64_t saved = detail::ReadFpControl();
        // FTZ | DAZ (x86-64) or FPCR.FZ (ARM64), set before the simulation and its arena exist.
        if (ftz) detail::WriteFpControl(saved | detail::kFlushToZeroBits);
        Settings s = test::BasicSettings(VelocityMethod::DirectGrid, 2);
        auto sim = test::MakeSim(s, ring);
        for (int k = 0; k < 3; ++k) sim->Step(0.01f);
        const std::uint64_t h = sim->StateHash();
        detail::WriteFpControl(saved);
        return h;
    };
    EXPECT_EQ(run(false), run(true));
}
