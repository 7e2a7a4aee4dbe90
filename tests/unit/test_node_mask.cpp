// SPDX-License-Identifier: MIT
// Nodes the particles read (grid/node_mask.h) and the treecode restricted to them (issue 16): the mask holds
// every node a trilinear stencil or a Jacobian difference reads, no more than needed on a compact cloud,
// and the masked treecode gives the unmasked bits at every needed node for any thread count.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <oneapi/tbb/task_arena.h>

#include "grid/node_mask.h"
#include "test_util.h"
#include "velocity/treecode.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

// Points in a ball of radius r about c (a compact cloud: most of a grid around a larger box stays unread).
Vec3Array Ball(std::size_t n, Vec3 c, float r, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Vec3Array p;
    while (p.size() < n) {
        const Vec3 d{u(rng), u(rng), u(rng)};
        if (Dot(d, d) <= 1.0f) p.push_back(c + d * r);
    }
    return p;
}

// Checks that need holds every stencil node of the points, and with `jacobian` every node NodeJacobian
// differences at those stencil nodes.
void ExpectCovers(const UniformGrid& g, const Vec3Array& p, bool jacobian, const std::vector<std::uint8_t>& need) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Stencil s = g.StencilAt(p.get(i));
        for (int c = 0; c < 8; ++c) {
            const std::size_t n = s.index[c];
            ASSERT_TRUE(need[n]) << "point " << i << " corner " << c;
            if (!jacobian) continue;
            const int idx[3] = {int(n % std::size_t(g.nodes[0])), int(n / std::size_t(g.nodes[0]) % std::size_t(g.nodes[1])),
                                int(n / (std::size_t(g.nodes[0]) * std::size_t(g.nodes[1])))};
            for (int b = 0; b < 3; ++b)
                for (int d : {-1, 1}) {
                    int q[3] = {idx[0], idx[1], idx[2]};
                    q[b] = std::min(std::max(q[b] + d, 0), g.nodes[b] - 1);
                    ASSERT_TRUE(need[g.Index(q[0], q[1], q[2])]) << "point " << i << " corner " << c << " axis " << b;
                }
        }
    }
}

}  // namespace

TEST(NodeMask, HoldsEveryStencilAndJacobianNodeAndLittleElse) {
    tbb::task_arena arena(2);
    // A 3-D cloud and a planar one (collapsed z axis), inside a grid fitted around a larger box.
    for (bool planar : {false, true}) {
        Vec3Array sampled = Ball(3000, {0.2f, -0.1f, 0.0f}, 0.5f, 3);
        Vec3Array tracers = Ball(2000, {-0.6f, 0.4f, 0.0f}, 0.3f, 4);
        Vec3Array box = Ball(4000, {0, 0, 0}, 1.5f, 5);
        if (planar)
            for (Vec3Array* a : {&sampled, &tracers, &box}) std::fill(a->z.begin(), a->z.end(), 0.0f);
        const UniformGrid g = FitGrid(box, nullptr, box.size(), 0.05f);
        ASSERT_EQ(g.Collapsed(2), planar);
        NodeMask mask;
        std::vector<std::uint8_t> need;
        arena.execute([&] {
            mask.Reset(g);
            mask.Mark(sampled, true);
            mask.Mark(tracers, false);
            mask.Finish(&need);
        });
        ASSERT_EQ(need.size(), g.NodeCount());
        ExpectCovers(g, sampled, true, need);
        ExpectCovers(g, tracers, false, need);
        std::size_t count = 0;
        for (std::uint8_t f : need) count += f;
        // The clouds fill (0.5^3 + 0.3^3) / 1.5^3 = 4.5 % of the fitted ball's cube (3-D), or
        // (0.5^2 + 0.3^2) / 1.5^2 = 15 % of its square (planar), plus a shell of about two cells: the mask
        // must stay well below the whole grid (measured 8.3 % / 15 %; bounds 2x that).
        std::printf("%s: %zu of %zu nodes read\n", planar ? "planar" : "3-D", count, g.NodeCount());
        EXPECT_LT(double(count), (planar ? 0.30 : 0.17) * double(g.NodeCount()));
        // Reset clears the marks.
        arena.execute([&] {
            mask.Reset(g);
            mask.Finish(&need);
        });
        for (std::uint8_t f : need) ASSERT_EQ(f, 0);
    }
}

TEST(NodeMask, MaskedTreecodeGivesTheUnmaskedBitsAtTheNodesRead) {
    const auto ring = test::StandardRing(4000);
    Vec3Array pos, vort;
    std::vector<float> radius;
    for (const VortonDesc& d : ring) {
        pos.push_back(d.position);
        vort.push_back(d.vorticity);
        radius.push_back(d.radius);
    }
    const UniformGrid g = FitGrid(pos, nullptr, pos.size(), radius[0]);
    Vec3Array nodes;
    g.NodePositions(&nodes);
    SourceSet src;
    BuildSources(pos, vort, radius, 0.1f, &src);
    Vec3Array full, masked;
    std::vector<std::uint8_t> need;
    std::size_t count = 0;
    for (int threads : {1, 2, 3}) {
        tbb::task_arena arena(threads);
        arena.execute([&] {
            auto tree = CreateTreeCode();
            BuildTree(*tree, src, g, LeafMode::Super);
            TreeVelocity(*tree, src, 0.5f, nodes, &full);
            NodeMask mask;
            mask.Reset(g);
            mask.Mark(pos, true);
            mask.Finish(&need);
            // Stale values in the output must not survive: every unread node is written 0.
            masked.assign(nodes.size(), 1.0f);
            TreeVelocity(*tree, src, 0.5f, nodes, &masked, need.data(), &g);
        });
        count = 0;
        for (std::size_t n = 0; n < nodes.size(); ++n) {
            const Vec3 a = full.get(n), b = masked.get(n);
            if (need[n]) {
                ++count;
                ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "node " << n << " threads " << threads;
            } else {
                ASSERT_EQ(b, (Vec3{0, 0, 0})) << "node " << n;
            }
        }
    }
    std::printf("ring of 4000: %zu of %zu nodes read\n", count, nodes.size());
    EXPECT_LT(count, nodes.size() * 4 / 5);  // measured 67 % of the ring's nodes; bound 80 %
}
