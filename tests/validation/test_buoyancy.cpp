// SPDX-License-Identifier: MIT
// Buoyancy (SPEC §6): baroclinic generation d omega/dt = gain (grad rho x g) / rho0 with rho = rho0 T0 / T.
// Exact budget: the linear impulse I = 1/2 Sum x cross alpha obeys dI/dt = Int b dV, b = gain rho' g / rho0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/simulation_impl.h"
#include "physics/baroclinic.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

Settings HotSettings(float gain, Vec3 gravity) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid, 2);
    s.heat = true;
    s.buoyancy = true;
    s.buoyancyGain = gain;
    s.gravity = gravity;
    return s;
}

// A hot Gaussian blob at rest: 30 K excess at the centre (rho' = -0.09 rho0 there), delta = 0.5 m.
std::vector<VortonDesc> HotBlob(float t0, int count = 4000) {
    GaussianBlobDesc d;
    d.radius = 0.5f;
    d.count = count;
    d.temperatureExcess = 30.0f;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeGaussianBlob(d, t0, &v).ok());
    return v;
}

}  // namespace

// dI/dt = Int b dV over the first second (30 steps): I(1 s) - I(0) against the time integral of the
// buoyancy force (evaluated at the start of each step, as the explicit update uses it).
TEST(Buoyancy, ImpulseBudgetMatchesIntegratedForce) {
    for (Vec3 g : {Vec3{0, 0, -10}, Vec3{3, 0, -4}}) {
        const Settings s = HotSettings(1.0f, g);
        auto sim = test::MakeSim(s, HotBlob(s.ambientTemperature));
        const float dt = 1.0f / 30.0f;
        const Diagnostics d0 = sim->ComputeDiagnostics();
        double expected[3] = {0, 0, 0};
        for (int i = 0; i < 30; ++i) {
            double f[3];
            BuoyancyForceIntegral(sim->GetSettings(), sim->GetImpl().vortons, f);
            for (int a = 0; a < 3; ++a) expected[a] += f[a] * dt;
            ASSERT_TRUE(sim->Step(dt).ok());
        }
        const Diagnostics d1 = sim->ComputeDiagnostics();
        double num = 0, den = 0, meas[3];
        for (int a = 0; a < 3; ++a) {
            meas[a] = d1.linearImpulse[a] - d0.linearImpulse[a];
            num += (meas[a] - expected[a]) * (meas[a] - expected[a]);
            den += expected[a] * expected[a];
        }
        const double err = std::sqrt(num / den);
        const double em = std::sqrt(den);
        const double mm = std::sqrt(meas[0] * meas[0] + meas[1] * meas[1] + meas[2] * meas[2]);
        const std::string name = g.x == 0 ? "buoyancy_impulse_budget_1s" : "buoyancy_impulse_budget_1s_tilted_g";
        // The test prints |Delta I| against |Int b dV dt|; the error is the vector error over |expected|.
        std::printf("VALIDATION case=%s expected=%.6g measured=%.6g error=%.4g tolerance=%.4g\n", name.c_str(), em, mm,
                    err, 0.05);
        // 5 % (issue 4). The hot fluid rises: I points against g.
        EXPECT_LT(err, 0.05);
        EXPECT_LT(meas[0] * g.x + meas[1] * g.y + meas[2] * g.z, 0.0);
    }
}

// The gain is explicit and linear; zero gravity or zero gain generate nothing (SPEC Fix: no hidden 10x).
TEST(Buoyancy, GainIsLinearAndGravityZeroGeneratesNothing) {
    double first[3] = {0, 0, 0};
    for (float gain : {1.0f, 2.0f}) {
        const Settings s = HotSettings(gain, {0, 0, -10});
        auto sim = test::MakeSim(s, HotBlob(s.ambientTemperature, 1000));
        const Diagnostics d0 = sim->ComputeDiagnostics();
        ASSERT_TRUE(sim->Step(0.02f).ok());
        const Diagnostics d1 = sim->ComputeDiagnostics();
        const double dz = d1.linearImpulse[2] - d0.linearImpulse[2];
        if (gain == 1.0f) {
            first[2] = dz;
            EXPECT_GT(dz, 0.0);
        } else {
            // One step from rest: the generated vorticity is exactly linear in the gain (up to float rounding).
            EXPECT_NEAR(dz / first[2], 2.0, 1e-5);
        }
    }
    const Settings s = HotSettings(1.0f, {0, 0, 0});
    auto sim = test::MakeSim(s, HotBlob(s.ambientTemperature, 1000));
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(sim->Step(0.03f).ok());
    for (float w : sim->VortonVorticity().z) EXPECT_EQ(w, 0.0f);
    const Diagnostics d = sim->ComputeDiagnostics();
    EXPECT_EQ(d.enstrophy, 0.0);
}

// A hot blob rises and a heavy (cold) one sinks: the sign of rho = rho0 T0 / T and of the baroclinic term.
TEST(Buoyancy, HotRisesColdSinks) {
    for (float excess : {40.0f, -40.0f}) {
        Settings s = HotSettings(1.0f, {0, 0, -10});
        GaussianBlobDesc d;
        d.radius = 0.5f;
        d.count = 1500;
        d.temperatureExcess = excess;
        std::vector<VortonDesc> v;
        ASSERT_TRUE(MakeGaussianBlob(d, s.ambientTemperature, &v).ok());
        auto sim = test::MakeSim(s, v);
        for (int i = 0; i < 20; ++i) ASSERT_TRUE(sim->Step(1.0f / 30.0f).ok());
        // Mean vertical velocity of the vortons near the centre (the blob core moves with the fluid).
        double uz = 0;
        int n = 0;
        const Vec3Span p = sim->VortonPositions(), u = sim->VortonVelocities();
        for (std::size_t i = 0; i < p.size(); ++i)
            if (p.x[i] * p.x[i] + p.y[i] * p.y[i] < 0.04f) {
                uz += u.z[i];
                ++n;
            }
        ASSERT_GT(n, 0);
        uz /= n;
        if (excess > 0)
            EXPECT_GT(uz, 0.05) << "hot blob must rise";
        else
            EXPECT_LT(uz, -0.05) << "cold blob must sink";
    }
}

// Pay for what you use: without buoyancy no density grid is allocated and the phase costs nothing.
TEST(Buoyancy, DisabledCostsNothing) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid, 2);
    s.heat = true;
    auto sim = test::MakeSim(s, HotBlob(s.ambientTemperature, 500));
    ASSERT_TRUE(sim->Step(0.03f).ok());
    EXPECT_EQ(sim->GetImpl().physics.density.capacity(), 0u);
    EXPECT_EQ(sim->LastPhaseTimes().ms[kPhaseBaroclinic], 0.0);
}
