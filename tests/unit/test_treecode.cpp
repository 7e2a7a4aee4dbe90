// SPDX-License-Identifier: MIT
// Treecode (SPEC §3): theta = 0 is direct summation, the error falls monotonically as theta tightens, the
// leaf modes differ as the seed describes, supervorton moments, empty/single/outlier/planar source sets, and
// bit-identical results for any thread count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include <oneapi/tbb/task_arena.h>

#include "test_util.h"
#include "velocity/direct.h"
#include "velocity/treecode.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

struct TreeSetup {
    Vec3Array pos, vort;
    std::vector<float> radius;
    UniformGrid grid;
    SourceSet src;
    Vec3Array nodes;
};

// The ring with the simulation's grid (~1 cell per vorton, margin one radius) and core L * h.
TreeSetup MakeTreeSetup(const std::vector<VortonDesc>& v, float mollify, std::size_t cells = 0) {
    TreeSetup s;
    for (const VortonDesc& d : v) {
        s.pos.push_back(d.position);
        s.vort.push_back(d.vorticity);
        s.radius.push_back(d.radius);
    }
    s.grid = FitGrid(s.pos, nullptr, cells ? cells : s.pos.size(), s.radius.empty() ? 0.0f : s.radius[0]);
    int active = 0;
    const double measure = s.grid.CellMeasure(&active);
    const double h = active ? std::pow(measure, 1.0 / active) : 0.0;
    BuildSources(s.pos, s.vort, s.radius, float(mollify * h), &s.src);
    s.grid.NodePositions(&s.nodes);
    return s;
}

// Direct sum in double (the error reference), same kernel and cores as the float code.
std::vector<double> Reference(const SourceSet& s, const Vec3Array& t) {
    std::vector<double> u(3 * t.size(), 0.0);
    for (std::size_t i = 0; i < t.size(); ++i) {
        double ux = 0, uy = 0, uz = 0;
        for (std::size_t j = 0; j < s.size(); ++j) {
            const double dx = double(t.x[i]) - s.x[j], dy = double(t.y[i]) - s.y[j], dz = double(t.z[i]) - s.z[j];
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double r2 = s.rho2[j];
            const double k = d2 < r2 ? 1.0 / (r2 * std::sqrt(r2)) : (d2 > 0 ? 1.0 / (d2 * std::sqrt(d2)) : 0.0);
            ux += (s.ay[j] * dz - s.az[j] * dy) * k;
            uy += (s.az[j] * dx - s.ax[j] * dz) * k;
            uz += (s.ax[j] * dy - s.ay[j] * dx) * k;
        }
        u[3 * i] = ux;
        u[3 * i + 1] = uy;
        u[3 * i + 2] = uz;
    }
    return u;
}

// RMS |u - ref| / RMS |ref|.
double RelRms(const Vec3Array& u, const std::vector<double>& ref) {
    double e = 0, n = 0;
    for (std::size_t i = 0; i < u.size(); ++i)
        for (int a = 0; a < 3; ++a) {
            const double v = a == 0 ? u.x[i] : a == 1 ? u.y[i] : u.z[i];
            e += (v - ref[3 * i + a]) * (v - ref[3 * i + a]);
            n += ref[3 * i + a] * ref[3 * i + a];
        }
    return std::sqrt(e / n);
}

std::vector<double> AsDouble(const Vec3Array& u) {
    std::vector<double> r(3 * u.size());
    for (std::size_t i = 0; i < u.size(); ++i) {
        r[3 * i] = u.x[i];
        r[3 * i + 1] = u.y[i];
        r[3 * i + 2] = u.z[i];
    }
    return r;
}

Vec3Array Tree(const TreeSetup& s, LeafMode leaf, float theta, const Vec3Array& targets, bool dipole = false) {
    auto tree = CreateTreeCode();
    SetTreeDipole(*tree, dipole);
    BuildTree(*tree, s.src, s.grid, leaf);
    Vec3Array u;
    TreeVelocity(*tree, s.src, theta, targets, &u);
    return u;
}

}  // namespace

TEST(TreeCode, ThetaZeroReproducesDirectSummation) {
    // theta = 0 never uses a cell whole and opens every leaf down to its original vortons (in either leaf
    // mode), so only the order of the float sum differs from direct summation: ~1e-7 relative, bound 1e-5.
    const auto ring = test::StandardRing(4000);
    for (float mollify : {0.0f, 2.0f}) {
        const TreeSetup s = MakeTreeSetup(ring, mollify);
        for (const Vec3Array* targets : {&s.pos, &s.nodes}) {
            Vec3Array direct;
            DirectVelocity(s.src, *targets, &direct);
            for (LeafMode leaf : {LeafMode::Super, LeafMode::Original}) {
                const double e = RelRms(Tree(s, leaf, 0.0f, *targets), AsDouble(direct));
                std::printf("theta=0 mollify=%g leaf=%s targets=%zu: rel rms vs direct %.3g\n", mollify, ToString(leaf),
                            targets->size(), e);
                EXPECT_LE(e, 1e-5);
            }
        }
    }
}

TEST(TreeCode, ErrorFallsMonotonicallyAsThetaTightens) {
    // Ring of 4000 vortons, core L = 2 (the default), error against the double direct sum at the vortons
    // and at the grid nodes. Measured (rel rms, vortons / nodes, default tree without dipole): theta 1:
    // 1.5 % / 2.3 %, 0.5: 0.33 % / 0.66 %, 0.15: 0.034 % / 0.078 %; with the dipole correction 0.21 % /
    // 0.53 % at 0.5. The bounds leave about 2x margin.
    const auto ring = test::StandardRing(4000);
    const TreeSetup s = MakeTreeSetup(ring, 2.0f);
    const std::vector<double> refV = Reference(s.src, s.pos), refN = Reference(s.src, s.nodes);
    const float thetas[] = {1.0f, 0.7f, 0.5f, 0.3f, 0.15f};
    struct Variant {
        LeafMode leaf;
        bool dipole;
    };
    for (const Variant& v : {Variant{LeafMode::Original, false}, Variant{LeafMode::Super, false},
                             Variant{LeafMode::Original, true}}) {
        double prevV = 1e30, prevN = 1e30;
        for (float th : thetas) {
            const double eV = RelRms(Tree(s, v.leaf, th, s.pos, v.dipole), refV);
            const double eN = RelRms(Tree(s, v.leaf, th, s.nodes, v.dipole), refN);
            std::printf("leaf=%s dipole=%d theta=%.2f: rel rms at vortons %.4g, at nodes %.4g\n", ToString(v.leaf),
                        int(v.dipole), th, eV, eN);
            EXPECT_LT(eV, prevV) << "theta " << th;
            EXPECT_LT(eN, prevN) << "theta " << th;
            prevV = eV;
            prevN = eN;
            if (th == 0.5f) {
                EXPECT_LT(eV, 0.007);
                EXPECT_LT(eN, 0.013);
            }
            if (th == 0.15f) {
                EXPECT_LT(eV, 7e-4);
                EXPECT_LT(eN, 1.6e-3);
            }
        }
    }
}

TEST(TreeCode, OriginalLeavesRemoveTheSupervortonNearField) {
    // With a coarse leaf grid (~32 vortons per leaf cell, no mollification) a target's own leaf acts on it
    // as one supervorton in the reference mode: that near-field error does not go away as theta tightens,
    // while original leaves converge to the direct sum. Measured at theta 0.1: super 0.68, original 1e-6.
    const auto ring = test::StandardRing(4000);
    const TreeSetup s = MakeTreeSetup(ring, 0.0f, 4000 / 32);
    const std::vector<double> ref = Reference(s.src, s.pos);
    const double sup = RelRms(Tree(s, LeafMode::Super, 0.1f, s.pos), ref);
    const double orig = RelRms(Tree(s, LeafMode::Original, 0.1f, s.pos), ref);
    std::printf("coarse leaves, theta 0.1: super %.4g, original %.4g\n", sup, orig);
    EXPECT_GT(sup, 10.0 * orig);
    EXPECT_LT(orig, 2e-3);
    EXPECT_GT(sup, 5e-3);
}

TEST(TreeCode, SupervortonIsWeightedCentroidWithSummedStrength) {
    // Two sources in one leaf seen from far away by the plain supervorton (dipole off): the cell acts as
    // one vorton of strength a1 + a2 at the |a|-weighted centroid (SPEC §3).
    Vec3Array pos, vort;
    pos.push_back({0.0f, 0.0f, 0.0f});
    pos.push_back({0.1f, 0.0f, 0.0f});
    vort.push_back({0.0f, 0.0f, 3.0f});
    vort.push_back({1.0f, 0.0f, 0.0f});
    TreeSetup s;
    s.pos = pos;
    s.grid = FitGrid(pos, nullptr, 1, 0.0f);
    BuildSources(pos, vort, {0.05f, 0.05f}, 0.0f, &s.src);
    Vec3Array far;
    far.push_back({0.0f, 50.0f, 7.0f});
    const Vec3Array u = Tree(s, LeafMode::Super, 1.0f, far, false);
    // a = omega r^3 / 3; |a|-weighted centroid x = (3 * 0 + 1 * 0.1) / 4 = 0.025.
    const double k = 0.05 * 0.05 * 0.05 / 3.0;
    const double A[3] = {1.0 * k, 0.0, 3.0 * k}, sv[3] = {0.0 - 0.025, 50.0, 7.0};
    const double d = std::sqrt(sv[0] * sv[0] + sv[1] * sv[1] + sv[2] * sv[2]), d3 = d * d * d;
    const double e[3] = {(A[1] * sv[2] - A[2] * sv[1]) / d3, (A[2] * sv[0] - A[0] * sv[2]) / d3,
                         (A[0] * sv[1] - A[1] * sv[0]) / d3};
    for (int c = 0; c < 3; ++c) {
        const double got = c == 0 ? u.x[0] : c == 1 ? u.y[0] : u.z[0];
        EXPECT_NEAR(got, e[c], 1e-5 * std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])) << c;
    }
    // The dipole correction removes most of the remaining (first-order) error of the far field.
    Vec3Array exact;
    DirectVelocity(s.src, far, &exact);
    const Vec3Array ud = Tree(s, LeafMode::Super, 1.0f, far, true);
    const float monoErr = Length(u.get(0) - exact.get(0)), dipErr = Length(ud.get(0) - exact.get(0));
    std::printf("far field of two sources: monopole error %.3g, with dipole %.3g\n", monoErr, dipErr);
    EXPECT_LT(dipErr, 0.1f * monoErr);
}

TEST(TreeCode, EmptyAndSingleSourceTrees) {
    TreeSetup empty;
    Vec3Array targets;
    targets.push_back({0.0f, 0.0f, 0.0f});
    targets.push_back({1.0f, 2.0f, 3.0f});
    const Vec3Array u0 = Tree(empty, LeafMode::Super, 0.5f, targets);
    ASSERT_EQ(u0.size(), 2u);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(Length(u0.get(i)), 0.0f);
    // No targets: nothing to do, no crash.
    EXPECT_EQ(Tree(empty, LeafMode::Super, 0.5f, Vec3Array{}).size(), 0u);

    // One source: its cell is that source exactly, so the bits equal direct summation; zero at itself.
    TreeSetup one;
    one.pos.push_back({0.3f, -0.2f, 0.1f});
    one.vort.push_back({1.0f, 2.0f, 3.0f});
    one.radius = {0.1f};
    one.grid = FitGrid(one.pos, nullptr, 1, 0.1f);
    BuildSources(one.pos, one.vort, one.radius, 0.0f, &one.src);
    Vec3Array t;
    t.push_back(one.pos.get(0));
    t.push_back({0.35f, -0.2f, 0.1f});
    t.push_back({5.0f, 1.0f, -2.0f});
    Vec3Array direct;
    DirectVelocity(one.src, t, &direct);
    for (LeafMode leaf : {LeafMode::Super, LeafMode::Original})
        for (float th : {0.0f, 0.5f, 1.0f}) {
            const Vec3Array u = Tree(one, leaf, th, t);
            for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(u.get(i), direct.get(i)) << i;
            EXPECT_EQ(Length(u.get(0)), 0.0f);
        }
}

TEST(TreeCode, OutlierSourcesOutsideTheGridAreSummedExactly) {
    // The robust grid fit leaves a stray vorton far outside; the tree sums it directly for every target.
    auto ring = test::StandardRing(2000);
    VortonDesc stray = ring[0];
    stray.position = {500.0f, 0.0f, 0.0f};
    stray.vorticity = {0.0f, 0.0f, 50.0f};
    ring.push_back(stray);
    const TreeSetup s = MakeTreeSetup(ring, 2.0f);
    ASSERT_FALSE(s.grid.Contains(stray.position));
    Vec3Array t;
    t.push_back({500.5f, 0.0f, 0.0f});  // next to the stray: its field dominates
    t.push_back({0.0f, 0.0f, 0.3f});
    const std::vector<double> ref = Reference(s.src, t);
    for (float th : {0.0f, 0.5f}) {
        const Vec3Array u = Tree(s, LeafMode::Super, th, t);
        const double e0 = std::sqrt(std::pow(u.x[0] - ref[0], 2) + std::pow(u.y[0] - ref[1], 2) + std::pow(u.z[0] - ref[2], 2));
        EXPECT_LT(e0, 1e-5 * std::sqrt(ref[0] * ref[0] + ref[1] * ref[1] + ref[2] * ref[2])) << th;
    }
    EXPECT_LE(RelRms(Tree(s, LeafMode::Super, 0.0f, s.pos), Reference(s.src, s.pos)), 1e-5);
}

TEST(TreeCode, EverySourceAnOutlierIsDirectSummation) {
    // A grid that holds none of the sources: the pyramid is empty and every source is summed directly, in
    // both walks (the default and original leaves): float round-off of the order only, bound 1e-5.
    const TreeSetup s = MakeTreeSetup(test::StandardRing(500), 2.0f);
    UniformGrid far = s.grid;
    far.min = far.min + Vec3{1000.0f, 0.0f, 0.0f};
    ASSERT_FALSE(far.Contains(s.pos.get(0)));
    for (LeafMode leaf : {LeafMode::Super, LeafMode::Original}) {
        auto tree = CreateTreeCode();
        BuildTree(*tree, s.src, far, leaf);
        Vec3Array u;
        TreeVelocity(*tree, s.src, 0.5f, s.pos, &u);
        EXPECT_LE(RelRms(u, Reference(s.src, s.pos)), 1e-5) << ToString(leaf);
    }
}

TEST(TreeCode, PlanarSourcesOnACollapsedAxis) {
    // A vortex sheet in z = 0: the grid collapses z, the pyramid halves x and y only. On the sheet the
    // velocity is a near-cancelling sum, so the relative error at theta 0.5 is larger than for the ring
    // (measured 1.5 %); bound 3 %.
    Vec3Array pos, vort;
    for (int j = 0; j < 40; ++j)
        for (int i = 0; i < 40; ++i) {
            pos.push_back({0.05f * i, 0.05f * j, 0.0f});
            vort.push_back({std::sin(0.3f * i), 1.0f, 0.0f});
        }
    TreeSetup s;
    s.pos = pos;
    s.radius.assign(pos.size(), 0.03f);
    s.grid = FitGrid(pos, nullptr, pos.size(), 0.03f);
    ASSERT_TRUE(s.grid.Collapsed(2));
    BuildSources(pos, vort, s.radius, 0.0f, &s.src);
    Vec3Array t = pos;
    for (std::size_t i = 0; i < t.size(); i += 7) t.z[i] = 0.1f;  // some targets off the plane
    const std::vector<double> ref = Reference(s.src, t);
    const double e0 = RelRms(Tree(s, LeafMode::Original, 0.0f, t), ref);
    const double e5 = RelRms(Tree(s, LeafMode::Original, 0.5f, t), ref);
    std::printf("planar: theta 0 %.3g, theta 0.5 %.3g\n", e0, e5);
    EXPECT_LE(e0, 1e-5);
    EXPECT_LT(e5, 0.03);
}

TEST(TreeCode, BitIdenticalForAnyThreadCount) {
    const auto ring = test::StandardRing(4000);
    const TreeSetup s = MakeTreeSetup(ring, 2.0f);
    auto run = [&](int threads, LeafMode leaf, const Vec3Array& targets) {
        tbb::task_arena arena(threads);
        Vec3Array u;
        arena.execute([&] { u = Tree(s, leaf, 0.5f, targets); });
        return u;
    };
    for (LeafMode leaf : {LeafMode::Super, LeafMode::Original})
        for (const Vec3Array* targets : {&s.pos, &s.nodes}) {
            const Vec3Array a = run(1, leaf, *targets);
            for (int threads : {2, 3, 8}) {
                const Vec3Array b = run(threads, leaf, *targets);
                EXPECT_TRUE(a.x == b.x && a.y == b.y && a.z == b.z) << threads << " threads";
            }
        }
}
