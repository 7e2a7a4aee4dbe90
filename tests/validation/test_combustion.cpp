// SPDX-License-Identifier: MIT
// Combustion (SPEC §6): fuel -> flame (Arrhenius A_c exp(-T_a/T)), flame -> smoke (A_s exp(-(T/T_s)^2)),
// heat release dT = G dY_f / c_p, smoke = 1 - fuel - flame, with and without gravity.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/simulation_impl.h"
#include "physics/combustion.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

Settings FireSettings(Vec3 gravity) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid, 2);
    s.heat = true;
    s.combustion = true;
    s.buoyancy = gravity != Vec3{0, 0, 0};
    s.gravity = gravity;
    s.viscosity = 0.01f;
    return s;
}

// A ball of fuel (0.6) and some flame (0.1) in a blob that is 100 K hot at the centre.
std::vector<VortonDesc> FuelBall(float t0) {
    GaussianBlobDesc d;
    d.radius = 0.4f;
    d.count = 1500;
    d.temperatureExcess = 100.0f;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeGaussianBlob(d, t0, &v).ok());
    for (VortonDesc& p : v) {
        p.fuel = 0.6f;
        p.flame = 0.1f;
    }
    return v;
}

}  // namespace

// Through the whole step with gravity on and off: fuel falls monotonically in every vorton, the fractions
// stay in [0, 1] with smoke = 1 - fuel - flame >= 0 never decreasing, and the heat content rises by exactly
// the released heat G dY / c_p (up to the PSE round-off).
TEST(Combustion, FuelBurnsMonotonicallyWithAndWithoutGravity) {
    for (Vec3 g : {Vec3{0, 0, -10}, Vec3{0, 0, 0}}) {
        const Settings s = FireSettings(g);
        auto sim = test::MakeSim(s, FuelBall(s.ambientTemperature));
        const Simulation::Impl& impl = sim->GetImpl();
        const CombustionSettings& k = s.combustionConstants;
        std::vector<float> fuel = impl.vortons.fuel, flame = impl.vortons.flame;
        const Diagnostics d0 = sim->ComputeDiagnostics();
        ASSERT_TRUE(d0.hasFuel);
        double released = 0;  // rho0 c_p Sum V dT = rho0 G Sum V dY_f
        double worstSum = 0;
        for (int step = 0; step < 30; ++step) {
            ASSERT_TRUE(sim->Step(1.0f / 30.0f).ok());
            for (std::size_t i = 0; i < fuel.size(); ++i) {
                ASSERT_LE(impl.vortons.fuel[i], fuel[i]) << "fuel must never increase, vorton " << i;
                ASSERT_GE(impl.vortons.fuel[i], 0.0f);
                ASSERT_GE(impl.vortons.flame[i], 0.0f);
                const float smoke = 1.0f - impl.vortons.fuel[i] - impl.vortons.flame[i];
                const float smokeBefore = 1.0f - fuel[i] - flame[i];
                ASSERT_GE(smoke, 0.0f);
                ASSERT_LE(smoke, 1.0f);
                ASSERT_GE(smoke, smokeBefore) << "smoke must never decrease";
                worstSum = std::max(worstSum, std::fabs(double(impl.vortons.fuel[i]) + impl.vortons.flame[i] + smoke - 1.0));
                const double r = impl.vortons.radius[i];
                released += double(s.ambientDensity) * k.heatOfCombustion * (double(fuel[i]) - impl.vortons.fuel[i]) *
                            (4.0 / 3.0 * M_PI * r * r * r);
            }
            fuel = impl.vortons.fuel;
            flame = impl.vortons.flame;
        }
        const Diagnostics d1 = sim->ComputeDiagnostics();
        EXPECT_LT(d1.fuelMass, 0.9 * d0.fuelMass) << "a 400 K core burns fuel within a second";
        EXPECT_GT(d1.maxTemperature, d0.maxTemperature);
        // fuel + flame + smoke = 1 to round-off (smoke is implicit: 1 - fuel - flame in float).
        test::ReportValidation(g.z == 0 ? "combustion_fraction_sum_g0" : "combustion_fraction_sum", 0.0, worstSum,
                               2.5e-7);
        EXPECT_LE(worstSum, 2.5e-7);
        // Heat content: Delta(rho0 c_p Sum (T - T0) V) = released heat (heat PSE conserves it).
        const double gained = d1.totalHeat - d0.totalHeat;
        const std::string name = g.z == 0 ? "combustion_heat_release_g0" : "combustion_heat_release";
        test::ReportValidation(name, released, gained, 1e-4);
        EXPECT_NEAR(gained / released, 1.0, 1e-4);
    }
}

// The reaction of one vorton against the exact solution of the linear ODEs with rates frozen at T
// (T_a = 301.5 K, A_c = 2, T_s = 2000 K, A_s = 5, G = 1e4, c_p = 1000), and the no-fuel case.
TEST(Combustion, SingleVortonMatchesExactRatesAndZeroFuelIsInert) {
    CombustionSettings k;
    const Reactants in{0.5f, 0.2f, 600.0f};
    const float dt = 0.01f;
    const Reactants out = React(in, k, dt);
    const double kc = 2.0 * std::exp(-301.5 / 600.0), ks = 5.0 * std::exp(-0.09);
    const double fuel = 0.5 * std::exp(-kc * dt);
    const double flame = 0.2 * std::exp(-ks * dt) + 0.5 * kc * (std::exp(-kc * dt) - std::exp(-ks * dt)) / (ks - kc);
    EXPECT_NEAR(out.fuel, fuel, 1e-7);
    // Strang split of the flame decay: second order in dt, error ~ (ks dt)^2 kc dt Y_f / 12 ~ 1e-7.
    EXPECT_NEAR(out.flame, flame, 2e-6);
    EXPECT_NEAR(out.temperature, 600.0 + 1e4 * (0.5 - fuel) / 1000.0, 1e-4);
    // No fuel: the flame only decays, no heat is released.
    const Reactants inert = React({0.0f, 0.0f, 600.0f}, k, dt);
    EXPECT_EQ(inert.fuel, 0.0f);
    EXPECT_EQ(inert.flame, 0.0f);
    EXPECT_EQ(inert.temperature, 600.0f);
    // Any dt keeps the fractions in range (exponential factors, not an Euler step).
    const Reactants big = React({0.9f, 0.1f, 2500.0f}, k, 100.0f);
    EXPECT_GE(big.fuel, 0.0f);
    EXPECT_GE(big.flame, 0.0f);
    EXPECT_LE(big.fuel + big.flame, 1.0f);
}

// A scene with combustion but no fuel anywhere: nothing reacts, temperature and the state stay as with
// combustion off (bit-identical vorticity and temperature).
TEST(Combustion, NoFuelNoReaction) {
    std::vector<VortonDesc> v = FuelBall(300.0f);
    for (VortonDesc& p : v) p.fuel = p.flame = 0.0f;
    Settings on = FireSettings({0, 0, -10});
    Settings off = on;
    off.combustion = false;
    auto a = test::MakeSim(on, v);
    auto b = test::MakeSim(off, v);
    for (int i = 0; i < 5; ++i) {
        ASSERT_TRUE(a->Step(1.0f / 30.0f).ok());
        ASSERT_TRUE(b->Step(1.0f / 30.0f).ok());
    }
    const Simulation::Impl& ia = a->GetImpl();
    const Simulation::Impl& ib = b->GetImpl();
    EXPECT_EQ(ia.vortons.temperature, ib.vortons.temperature);
    EXPECT_EQ(ia.vortons.vort.x, ib.vortons.vort.x);
    EXPECT_EQ(ia.vortons.vort.z, ib.vortons.vort.z);
    for (float f : ia.vortons.fuel) EXPECT_EQ(f, 0.0f);
    // Pay for what you use: without combustion the fuel/flame channels do not exist.
    EXPECT_TRUE(ib.vortons.fuel.empty());
    EXPECT_TRUE(ib.vortons.flame.empty());
    EXPECT_EQ(b->LastPhaseTimes().ms[kPhaseCombustion], 0.0);
}
