// SPDX-License-Identifier: MIT
// Remeshing (particles/remesh.h): the M4' redistribution conserves the moments 0, 1 and 2 of the vorticity
// (circulation, linear impulse, the second moment that sets a core's size), is the identity on a lattice-
// aligned population, keeps the scalar channels' totals, drops only negligible nodes, gives the same bits
// for any thread count, and a remeshing run restores bit-exactly from a snapshot taken between remeshes.
#include <gtest/gtest.h>

#include <cmath>

#include <oneapi/tbb/task_arena.h>

#include "particles/remesh.h"
#include "test_util.h"
#include "vorton/distributions.h"
#include "vorton/simulation.h"
#include "vorton/snapshot.h"

using namespace vorton;

namespace {

struct Moments {
    double m0[3] = {0, 0, 0}, m1[3] = {0, 0, 0}, m2 = 0;  // Sum alpha, Sum x alpha_z, Sum |x|^2 |alpha|
    double heat = 0;
};

Moments Measure(const detail::VortonSet& v, float T0) {
    Moments m;
    for (std::size_t i = 0; i < v.Count(); ++i) {
        const double r = v.radius[i], vol = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
        const Vec3 x = v.pos.get(i), w = v.vort.get(i);
        for (int a = 0; a < 3; ++a) m.m0[a] += vol * w[a];
        for (int a = 0; a < 3; ++a) m.m1[a] += vol * w.z * x[a];
        m.m2 += vol * w.z * (double(x.x) * x.x + double(x.y) * x.y + double(x.z) * x.z);
        if (v.Has(detail::VortonSet::kTemperature)) m.heat += vol * (v.temperature[i] - T0);
    }
    return m;
}

// A blob of z-vorticity and heat at off-lattice positions (a jittered lattice).
void Blob(detail::VortonSet& v, const Settings& s) {
    v.Configure(s);
    const int n = 6;
    v.Reset(std::size_t(n * n * n));
    std::size_t i = 0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < n; ++c, ++i) {
                const float x = 0.1f * a + 0.013f * float((a * 7 + b * 3 + c) % 5), y = 0.1f * b + 0.021f * float((b + 2 * c) % 3),
                            z = 0.1f * c - 0.017f * float((a + c) % 4);
                v.pos.set(i, {x, y, z});
                const float d2 = (x - 0.25f) * (x - 0.25f) + (y - 0.25f) * (y - 0.25f) + (z - 0.25f) * (z - 0.25f);
                v.vort.set(i, {0.0f, 0.0f, 10.0f * std::exp(-d2 / 0.02f)});
                v.radius[i] = 0.062f;
                v.temperature[i] = 300.0f + 50.0f * std::exp(-d2 / 0.02f);
            }
}

// Heat on, every node kept, no filter: the moments are then exact up to rounding.
Settings KeepEveryNode() {
    Settings s;
    s.heat = true;
    s.remeshThreshold = 0.0f;
    s.remeshDropFraction = 0.0f;
    s.remeshFilter = 0.0f;
    return s;
}

TEST(Remesh, M4PrimeIsAnInterpolatingPartitionOfUnity) {
    // M4'(0) = 1, M4'(+-1) = M4'(+-2) = 0, and the weights of any offset sum to 1 with first moment 0 and
    // second moment 0 (exact in real arithmetic; float rounding bound 1e-6).
    EXPECT_EQ(detail::M4Prime(0.0f), 1.0f);
    EXPECT_EQ(detail::M4Prime(1.0f), 0.0f);
    EXPECT_EQ(detail::M4Prime(2.0f), 0.0f);
    for (float t = 0.0f; t < 1.0f; t += 0.0625f) {
        double s0 = 0, s1 = 0, s2 = 0;
        for (int k = -1; k <= 2; ++k) {
            const double w = detail::M4Prime(float(k) - t), d = double(k) - t;
            s0 += w;
            s1 += w * d;
            s2 += w * d * d;
        }
        EXPECT_NEAR(s0, 1.0, 1e-6) << t;
        EXPECT_NEAR(s1, 0.0, 1e-6) << t;
        EXPECT_NEAR(s2, 0.0, 1e-6) << t;
    }
}

TEST(Remesh, ConservesCirculationImpulseSecondMomentAndHeat) {
    const Settings s = KeepEveryNode();
    detail::VortonSet v;
    Blob(v, s);
    const Moments before = Measure(v, s.ambientTemperature);
    detail::RemeshScratch rs;
    const detail::RemeshReport r = detail::Remesh(s, v, rs);
    ASSERT_TRUE(r.ran);
    EXPECT_GT(r.after, r.before);  // the support spreads by up to two spacings
    const Moments after = Measure(v, s.ambientTemperature);
    // Relative bound 1e-5: float positions and vorticity (7 digits) summed over ~1000 nodes in double.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(after.m0[a], before.m0[a], 1e-5 * std::fabs(before.m0[2])) << a;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(after.m1[a], before.m1[a], 1e-5 * std::fabs(before.m0[2])) << a;
    EXPECT_NEAR(after.m2, before.m2, 1e-5 * std::fabs(before.m2));
    EXPECT_NEAR(after.heat, before.heat, 1e-4 * std::fabs(before.heat));  // T stored absolute: ulp 3e-5 K
}

TEST(Remesh, LatticeAlignedPopulationIsUnchanged) {
    Settings s;
    s.remeshThreshold = 0.0f;
    s.remeshDropFraction = 0.0f;
    s.remeshFilter = 0.0f;
    detail::VortonSet v;
    v.Configure(s);
    detail::RemeshScratch rs;
    // Vortons exactly on the nodes of spacing h: M4' is interpolating, so the remesh reproduces them.
    const float h = 0.125f, r = float(h * std::cbrt(3.0 / (4.0 * 3.14159265358979323846)));
    v.Reset(8);
    for (std::size_t i = 0; i < 8; ++i) {
        v.pos.set(i, {h * float(i), 2 * h, -3 * h});
        v.vort.set(i, {1.0f + float(i), 0.5f, -2.0f});
        v.radius[i] = r;
    }
    s.remeshSpacing = h;
    detail::Remesh(s, v, rs);
    ASSERT_EQ(v.Count(), 8u);
    for (std::size_t i = 0; i < 8; ++i) {
        EXPECT_EQ(v.pos.get(i).x, h * float(i));
        EXPECT_NEAR(v.vort.get(i).x, 1.0f + float(i), 1e-5f * (1.0f + float(i)));
        EXPECT_NEAR(v.vort.get(i).z, -2.0f, 1e-5f);
    }
}

TEST(Remesh, ThresholdDropsOnlyTheFaintHalo) {
    Settings s;
    s.heat = true;
    s.remeshFilter = 0.0f;
    s.remeshThreshold = 1e-2f;
    s.remeshDropFraction = 0.0f;
    detail::VortonSet v;
    Blob(v, s);
    const Moments before = Measure(v, s.ambientTemperature);
    detail::RemeshScratch rs;
    const detail::RemeshReport r = detail::Remesh(s, v, rs);
    EXPECT_LT(r.after, r.nodes);  // something was dropped
    // Nodes below 1 % of the typical value carry little: measured 0.1 % of the circulation here; bound 1 %.
    EXPECT_NEAR(Measure(v, s.ambientTemperature).m0[2], before.m0[2], 1e-2 * before.m0[2]);
}

TEST(Remesh, GrowthCapCoarsensTheLatticeAndKeepsTheMoments) {
    // The blob spreads onto ~4x as many nodes as it has vortons (ConservesCirculation... above). With
    // remeshGrowth = 1 the lattice must coarsen until at most as many vortons remain, and, nothing being
    // dropped, circulation, impulse and heat stay conserved at the coarser spacing.
    Settings s = KeepEveryNode();
    s.remeshGrowth = 1.0f;
    detail::VortonSet v;
    Blob(v, s);
    const Moments before = Measure(v, s.ambientTemperature);
    detail::RemeshScratch rs;
    detail::RemeshState state;
    const detail::RemeshReport r = detail::Remesh(s, v, rs, 0.0f, nullptr, &state);
    EXPECT_EQ(state.budget, r.before);  // g N at the first remesh
    EXPECT_EQ(float(state.spacing), r.spacing);  // the coarser spacing is kept (r.spacing: float)
    ASSERT_TRUE(r.ran);
    EXPECT_GE(r.coarsened, 1);
    EXPECT_LE(r.after, r.before);
    // The spacing of one vorton volume (4/3 pi 0.062^3)^(1/3) = 0.1: it must have grown.
    EXPECT_GT(r.spacing, 0.11f);
    const Moments after = Measure(v, s.ambientTemperature);
    // Rounding bounds as in ConservesCirculation...: moments 0 and 1 need no drop at the final spacing;
    // a node dropped by the last-resort cap would show here.
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(after.m0[a], before.m0[a], 1e-5 * std::fabs(before.m0[2])) << a;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(after.m1[a], before.m1[a], 1e-5 * std::fabs(before.m0[2])) << a;
    EXPECT_NEAR(after.heat, before.heat, 1e-4 * std::fabs(before.heat));
    // A second remesh stays within the budget, which the remesh itself never raises.
    const detail::RemeshReport again = detail::Remesh(s, v, rs, 0.0f, nullptr, &state);
    EXPECT_LE(again.after, r.before);
    EXPECT_EQ(state.budget, r.before);
    EXPECT_GE(again.spacing, r.spacing);
    // An emitter's natural population E raises the allowance by g E: 1000 more allowed, none coarsening.
    detail::VortonSet w;
    Blob(w, s);
    detail::RemeshState fresh;
    const detail::RemeshReport e = detail::Remesh(s, w, rs, 0.0f, nullptr, &fresh, 1000.0);
    EXPECT_EQ(e.coarsened, 0);
    EXPECT_GT(e.after, e.before);
}

// A ring with remeshing every 2 steps (and relaxation, vorton-midpoint): the state hash after 12 steps for
// several thread counts, and a snapshot taken after step 5 (between remeshes) continued to step 12.
std::uint64_t RingHash(int threads, int steps, int snapshotAt, std::uint64_t* restored) {
    Settings s;
    s.threads = threads;
    s.remeshInterval = 2;
    s.remeshGrowth = 1.0f;  // the cap binds from the first remesh: the restore must bring the budget back
    s.viscosity = 0.0f;
    std::vector<VortonDesc> vortons;
    RingDesc ring;
    ring.count = 1500;
    MakeRing(ring, s.ambientTemperature, &vortons);
    auto sim = Simulation::Create(s, nullptr);
    EXPECT_TRUE(sim->AddVortons(vortons).ok());
    std::vector<std::uint8_t> snap;
    for (int i = 0; i < steps; ++i) {
        EXPECT_TRUE(sim->Step(1.0f / 30.0f).ok());
        if (i + 1 == snapshotAt) {
            EXPECT_TRUE(sim->SaveSnapshot(&snap).ok());
        }
    }
    if (restored) {
        auto again = Simulation::Create(s, nullptr);
        EXPECT_TRUE(again->RestoreSnapshot(snap.data(), snap.size()).ok());
        for (int i = snapshotAt; i < steps; ++i) EXPECT_TRUE(again->Step(1.0f / 30.0f).ok());
        *restored = again->StateHash();
    }
    return sim->StateHash();
}

TEST(Remesh, SameBitsForAnyThreadCountAndAfterRestore) {
    std::uint64_t restored = 0;
    const std::uint64_t ref = RingHash(1, 12, 5, &restored);
    EXPECT_EQ(restored, ref) << std::hex << restored << " vs " << ref;
    for (int t : {2, 3, 8}) EXPECT_EQ(RingHash(t, 12, 5, nullptr), ref) << t << " threads";
}

}  // namespace
