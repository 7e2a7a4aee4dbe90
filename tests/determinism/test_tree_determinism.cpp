// SPDX-License-Identifier: MIT
// Determinism of the treecode methods (SPEC §12): tree-grid, tree-vortons with both leaf modes and the PIC
// regrid give bit-identical state after every step for thread counts 1, 2, 3, 4, 8, 16, three repeats each,
// on the ring scene (>= 4000 vortons and tracers). The tree is rebuilt every step (stable radix sort by
// leaf cell, fixed-order reductions, fixed chunks of target blocks), so no bit may depend on scheduling.
#include <gtest/gtest.h>

#include <cstdio>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

struct Config {
    VelocityMethod method;
    LeafMode leaf;
    Regrid regrid;
};

std::unique_ptr<Simulation> RingScene(const Config& c, int threads) {
    io::Scene scene;
    const Status st = io::LoadScene("ring", &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    scene.settings.velocityMethod = c.method;
    scene.settings.leaf = c.leaf;
    scene.settings.regrid = c.regrid;
    scene.settings.threads = threads;
    Status cs;
    auto sim = io::CreateSimulation(scene, 4000, 6000, &cs);
    EXPECT_TRUE(sim) << cs.message;
    return sim;
}

void SweepThreads(const Config& c, int steps) {
    auto ref = RingScene(c, 1);
    ASSERT_TRUE(ref);
    ASSERT_GE(ref->VortonCount(), 4000u);
    ASSERT_GE(ref->TracerCount(), 4000u);
    std::vector<std::unique_ptr<Simulation>> others;
    for (int repeat = 0; repeat < 3; ++repeat)
        for (int t : {1, 2, 3, 4, 8, 16}) others.push_back(RingScene(c, t));
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(ref->Step(1.0f / 30).ok());
        for (std::size_t o = 0; o < others.size(); ++o) {
            ASSERT_TRUE(others[o]->Step(1.0f / 30).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << ToString(c.method) << " leaf " << ToString(c.leaf) << " regrid " << ToString(c.regrid) << " run " << o
                << " step " << k + 1 << ": " << where << " hash " << std::hex << ref->StateHash() << " vs "
                << others[o]->StateHash();
        }
    }
    std::printf("%s leaf=%s regrid=%s final hash %016llx\n", ToString(c.method), ToString(c.leaf), ToString(c.regrid),
                (unsigned long long)ref->StateHash());
}

}  // namespace

TEST(TreeDeterminism, TreeGridSuperLeaves) { SweepThreads({VelocityMethod::TreeGrid, LeafMode::Super, Regrid::None}, 10); }
TEST(TreeDeterminism, TreeGridOriginalLeaves) {
    SweepThreads({VelocityMethod::TreeGrid, LeafMode::Original, Regrid::None}, 10);
}
TEST(TreeDeterminism, TreeVortonsSuperLeaves) {
    SweepThreads({VelocityMethod::TreeVortons, LeafMode::Super, Regrid::None}, 10);
}
TEST(TreeDeterminism, TreeVortonsOriginalLeaves) {
    SweepThreads({VelocityMethod::TreeVortons, LeafMode::Original, Regrid::None}, 10);
}
TEST(TreeDeterminism, TreeGridPicRegrid) { SweepThreads({VelocityMethod::TreeGrid, LeafMode::Super, Regrid::Pic}, 10); }
