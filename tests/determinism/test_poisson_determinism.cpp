// SPDX-License-Identifier: MIT
// Determinism of the Poisson path (SPEC §12): the ring scene (>= 4000 vortons, tracers, stretching on)
// with each boundary mode gives bit-identical state after every step for thread counts 1, 2, 3, 4, 8, 16.
// Sources of risk covered: the parallel splat (even/odd slabs), red-black smoothing over row chunks, the
// chunked residual norms (which decide the cycle count), the boundary treecode, the filter and the curl.
#include <gtest/gtest.h>

#include "simulation/simulation_impl.h"
#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

std::unique_ptr<Simulation> RingScene(PoissonBoundary bc, int threads) {
    io::Scene scene;
    const Status st = io::LoadScene("ring", &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    scene.settings.velocityMethod = VelocityMethod::Poisson;
    scene.settings.poissonBoundary = bc;
    scene.settings.stretching = true;
    scene.settings.threads = threads;
    Status cs;
    auto sim = io::CreateSimulation(scene, 4000, 6000, &cs);
    EXPECT_TRUE(sim) << cs.message;
    return sim;
}

void SweepThreads(PoissonBoundary bc, int steps) {
    auto ref = RingScene(bc, 1);
    ASSERT_GE(ref->VortonCount(), 4000u);
    ASSERT_GE(ref->TracerCount(), 4000u);
    std::vector<std::unique_ptr<Simulation>> others;
    for (int t : {1, 2, 3, 4, 8, 16}) others.push_back(RingScene(bc, t));
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(ref->Step(1.0f / 30).ok());
        const detail::PoissonReport& rep = ref->GetImpl().velocity.poissonReport;
        EXPECT_TRUE(rep.converged) << "step " << k + 1 << " residual " << rep.residual;
        for (std::size_t o = 0; o < others.size(); ++o) {
            ASSERT_TRUE(others[o]->Step(1.0f / 30).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << ToString(bc) << " run " << o << " step " << k + 1 << ": " << where << " hash " << std::hex
                << ref->StateHash() << " vs " << others[o]->StateHash();
            EXPECT_EQ(rep.cycles, others[o]->GetImpl().velocity.poissonReport.cycles);
        }
    }
    std::printf("poisson/%s final hash %016llx\n", ToString(bc), (unsigned long long)ref->StateHash());
}

}  // namespace

TEST(PoissonDeterminism, TightEveryStepAllThreadCounts) { SweepThreads(PoissonBoundary::Tight, 10); }
TEST(PoissonDeterminism, ExpandedEveryStepAllThreadCounts) { SweepThreads(PoissonBoundary::Expanded, 10); }
TEST(PoissonDeterminism, FreeSpaceEveryStepAllThreadCounts) { SweepThreads(PoissonBoundary::FreeSpace, 10); }
