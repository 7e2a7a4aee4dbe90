// SPDX-License-Identifier: MIT
// Invariants of the inviscid vortex ring without bodies (SPEC §9): the linear impulse I = 1/2 Sum x cross alpha
// and the total vorticity Sum alpha are constant while the ring travels two diameters with transpose
// stretching; a single vorton stays put; disabled stages cost nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/simulation_impl.h"
#include "test_util.h"

using namespace vorton;

namespace {

struct Drift {
    double impulse = 0;    // max |I(t) - I(0)| / |I(0)|
    double vorticity = 0;  // max |Sum alpha(t) - Sum alpha(0)| / Sum |alpha|
    double travel = 0;     // centroid displacement along the axis (m)
    int steps = 0;
};

// Runs the standard ring (R = 1, delta = 0.2, Gamma = 4, U ~ 1 m/s) until it has travelled `distance`.
Drift RunRing(VelocityMethod m, Integrator integrator, float dt, double distance, int count = 2000) {
    Settings s = test::BasicSettings(m, 2);
    s.stretching = true;
    s.integrator = integrator;
    const auto ring = test::StandardRing(count);
    auto sim = test::MakeSim(s, ring);
    double absAlpha = 0;
    for (const VortonDesc& v : ring) absAlpha += Length(v.vorticity) * 4.0 / 3.0 * M_PI * std::pow(v.radius, 3);
    const Diagnostics d0 = sim->ComputeDiagnostics();
    const double i0 = std::sqrt(d0.linearImpulse[0] * d0.linearImpulse[0] + d0.linearImpulse[1] * d0.linearImpulse[1] +
                                d0.linearImpulse[2] * d0.linearImpulse[2]);
    Drift r;
    while (r.travel < distance && r.steps < 1000) {
        const StepStatus st = sim->Step(dt);
        EXPECT_TRUE(st.ok()) << st.status.message;
        if (!st.ok()) break;
        ++r.steps;
        const Diagnostics d = sim->ComputeDiagnostics();
        double di = 0, dw = 0;
        for (int a = 0; a < 3; ++a) {
            di += std::pow(d.linearImpulse[a] - d0.linearImpulse[a], 2);
            dw += std::pow(d.totalVorticity[a] - d0.totalVorticity[a], 2);
        }
        r.impulse = std::max(r.impulse, std::sqrt(di) / i0);
        r.vorticity = std::max(r.vorticity, std::sqrt(dw) / absAlpha);
        r.travel = d.centroid[2] - d0.centroid[2];
    }
    return r;
}

}  // namespace

// Two diameters (4 m, ~140 steps) with the second-order integrator: I within 1 %, Sum alpha within 1e-4
// (issue 4). Direct-vortons uses the analytic kernel gradient, whose pair terms cancel exactly in
// Sum alpha (measured 2e-8: round-off); direct-grid the grid Jacobian of the exact node velocity (measured
// 2e-8 as well). Tree-grid adds the treecode's approximation (theta = 0.5, ~1 % velocity error), which is
// not antisymmetric: measured 2.6e-4 (6.7e-5 at theta = 0.2), bounded here at 1e-3.
TEST(Invariants, InviscidRingImpulseAndVorticityOverTwoDiameters) {
    const Drift d = RunRing(VelocityMethod::DirectVortons, Integrator::Midpoint, 1.0f / 30.0f, 4.0);
    EXPECT_GE(d.travel, 4.0);
    test::ReportValidation("ring_linear_impulse_drift_2D_midpoint", 0.0, d.impulse, 0.01);
    test::ReportValidation("ring_total_vorticity_drift_2D_direct_vortons", 0.0, d.vorticity, 1e-4);
    EXPECT_LT(d.impulse, 0.01);
    EXPECT_LT(d.vorticity, 1e-4);
    const Drift g = RunRing(VelocityMethod::DirectGrid, Integrator::Midpoint, 1.0f / 30.0f, 4.0);
    EXPECT_GE(g.travel, 4.0);
    test::ReportValidation("ring_linear_impulse_drift_2D_direct_grid", 0.0, g.impulse, 0.01);
    test::ReportValidation("ring_total_vorticity_drift_2D_direct_grid", 0.0, g.vorticity, 1e-4);
    EXPECT_LT(g.impulse, 0.01);
    EXPECT_LT(g.vorticity, 1e-4);
    const Drift t = RunRing(VelocityMethod::TreeGrid, Integrator::Midpoint, 1.0f / 30.0f, 4.0);
    test::ReportValidation("ring_total_vorticity_drift_2D_tree_grid_theta05", 0.0, t.vorticity, 1e-3);
    test::ReportValidation("ring_linear_impulse_drift_2D_tree_grid_theta05", 0.0, t.impulse, 0.01);
    EXPECT_LT(t.vorticity, 1e-3);
    EXPECT_LT(t.impulse, 0.01);
}

// With forward Euler (the reference integrator) the impulse drift over two diameters is a first-order
// time-stepping error, not a flaw of the spatial scheme: it halves with dt (measured 4.4 % at 1/30 s,
// 2.6 % at 1/60 s; without stretching it is 3e-8, since then Sum u x alpha = 0 pairwise).
TEST(Invariants, EulerImpulseDriftIsFirstOrderInDt) {
    const Drift a = RunRing(VelocityMethod::DirectVortons, Integrator::Euler, 1.0f / 30.0f, 4.0);
    const Drift b = RunRing(VelocityMethod::DirectVortons, Integrator::Euler, 1.0f / 60.0f, 4.0);
    test::ReportValidation("ring_linear_impulse_drift_2D_euler_dt30", 0.0, a.impulse, 0.06);
    test::ReportValidation("ring_linear_impulse_drift_2D_euler_dt60", 0.0, b.impulse, 0.06);
    EXPECT_LT(a.impulse, 0.06);  // measured 0.044
    const double ratio = a.impulse / b.impulse;
    EXPECT_GT(ratio, 1.4);  // first order: 2 in the limit; measured 1.65
    EXPECT_LT(ratio, 2.6);
    EXPECT_LT(a.vorticity, 1e-4);
}

// SPEC §9: a single vorton stays put, with every vorton stage on (self-velocity, self-stretching and
// self-exchange are exactly zero), bit for bit.
TEST(Invariants, SingleVortonStaysPutWithAllStagesOn) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
    s.stretching = true;
    s.viscosity = 0.05f;
    s.heat = true;
    VortonDesc v;
    v.position = {0.3f, -0.2f, 0.1f};
    v.vorticity = {1.5f, -2.0f, 0.7f};
    v.radius = 0.1f;
    v.temperature = 350.0f;
    auto sim = test::MakeSim(s, {v});
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(sim->Step(1.0f / 30.0f).ok());
    EXPECT_EQ(sim->VortonPositions().x[0], v.position.x);
    EXPECT_EQ(sim->VortonPositions().z[0], v.position.z);
    EXPECT_EQ(sim->VortonVorticity().x[0], v.vorticity.x);
    EXPECT_EQ(sim->VortonVorticity().y[0], v.vorticity.y);
    EXPECT_EQ(sim->VortonVorticity().z[0], v.vorticity.z);
    EXPECT_EQ(sim->GetImpl().vortons.temperature[0], v.temperature);
}

// Pay for what you use (issue 4 item 7): with every physics option off, no physics stage takes time and
// no physics buffer or channel is allocated; with them on, every stage reports time.
TEST(Invariants, DisabledStagesCostNothingEnabledOnesRun) {
    Settings off = test::BasicSettings(VelocityMethod::TreeGrid, 2);
    auto a = test::MakeSim(off, test::StandardRing(800));
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(a->Step(0.03f).ok());
    const Simulation::Impl& ia = a->GetImpl();
    for (int p : {kPhaseStretching, kPhaseBaroclinic, kPhaseCombustion, kPhasePse, kPhaseHeat})
        EXPECT_EQ(a->LastPhaseTimes().ms[p], 0.0) << PhaseTimes::Name(p);
    EXPECT_EQ(ia.physics.stretchRate.x.capacity(), 0u);
    EXPECT_EQ(ia.physics.pse.order.capacity(), 0u);
    EXPECT_EQ(ia.physics.density.capacity(), 0u);
    EXPECT_EQ(ia.vortons.heatResidual.capacity(), 0u);
    EXPECT_TRUE(ia.vortons.temperature.empty());
    EXPECT_TRUE(ia.vortons.fuel.empty());
    EXPECT_TRUE(ia.vortons.flame.empty());
    const Diagnostics da = a->ComputeDiagnostics();
    EXPECT_FALSE(da.hasHeat);
    EXPECT_FALSE(da.hasFuel);

    Settings on = off;
    on.stretching = true;
    on.viscosity = 0.01f;
    on.heat = true;
    on.buoyancy = true;
    on.combustion = true;
    std::vector<VortonDesc> ring = test::StandardRing(800);
    for (VortonDesc& v : ring) {
        v.temperature = 400.0f;
        v.fuel = 0.5f;
    }
    auto b = test::MakeSim(on, ring);
    ASSERT_TRUE(b->Step(0.03f).ok());
    for (int p : {kPhaseStretching, kPhaseBaroclinic, kPhaseCombustion, kPhasePse, kPhaseHeat})
        EXPECT_GT(b->LastPhaseTimes().ms[p], 0.0) << PhaseTimes::Name(p);
    EXPECT_TRUE(b->ComputeDiagnostics().hasFuel);
}
