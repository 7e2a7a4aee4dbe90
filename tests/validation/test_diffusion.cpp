// SPDX-License-Identifier: MIT
// PSE diffusion (SPEC §5, §9) against the analytic heat-equation solution of an isolated Gaussian blob,
//   f(x, t) = f0 (delta0^2 / delta^2)^(3/2) exp(-|x|^2 / delta^2),   delta^2 = delta0^2 + 4 nu t,
// for vorticity (nu) and temperature excess (kappa), and conservation of total circulation and heat.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/simulation_impl.h"
#include "physics/pse.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Blob {
    double delta0 = 0.5;  // m
    double peak = 1.0;    // 1/s (vorticity) or K (heat, x 100: see RunBlob)
    int count = 60000;
    // The lattice reaches kLatticeCut delta0 so the diffused tails stay on particles (MakeGaussianBlob cuts
    // its lattice at 3 x its radius): at the end, delta = 1.22 delta0, the edge is at 3.7 delta and holds
    // 1e-4 of the second moment.
    static constexpr double kLatticeCut = 4.5;
};

// Vortons of a Gaussian blob: MakeGaussianBlob gives the lattice (radius 1.5 delta0, cut at 4.5 delta0),
// the profile is then set with delta0.
std::vector<VortonDesc> MakeBlob(const Blob& b, bool heat, float t0) {
    GaussianBlobDesc d;
    d.radius = float(b.delta0 * Blob::kLatticeCut / 3.0);
    d.count = b.count;
    d.vorticity = {0, 0, 1};
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeGaussianBlob(d, t0, &v).ok());
    for (VortonDesc& p : v) {
        const double r2 = Dot(p.position, p.position);
        const double f = b.peak * std::exp(-r2 / (b.delta0 * b.delta0));
        if (heat) {
            p.vorticity = {0, 0, 0};
            p.temperature = float(t0 + f);
        } else {
            p.vorticity = {0, 0, float(f)};
        }
    }
    return v;
}

struct Moments {
    double total = 0, delta2 = 0;
};

// delta^2 from the second moment about the centroid: for exp(-r^2/delta^2), <|x - c|^2> = 3/2 delta^2.
Moments Measure(const Simulation::Impl& s, bool heat) {
    double m0 = 0, m1[3] = {0, 0, 0};
    auto value = [&](std::size_t i) {
        return heat ? double(s.vortons.temperature[i]) - s.settings.ambientTemperature : double(s.vortons.vort.z[i]);
    };
    for (std::size_t i = 0; i < s.vortons.pos.size(); ++i) {
        const double r = s.vortons.radius[i];
        const double w = value(i) * 4.0 / 3.0 * kPi * r * r * r;
        m0 += w;
        for (int a = 0; a < 3; ++a) m1[a] += w * s.vortons.pos.get(i)[a];
    }
    double m2 = 0;
    for (std::size_t i = 0; i < s.vortons.pos.size(); ++i) {
        const double r = s.vortons.radius[i];
        const double w = value(i) * 4.0 / 3.0 * kPi * r * r * r;
        double d2 = 0;
        for (int a = 0; a < 3; ++a) {
            const double d = s.vortons.pos.get(i)[a] - m1[a] / m0;
            d2 += d * d;
        }
        m2 += w * d2;
    }
    return {m0, (2.0 / 3.0) * m2 / m0};
}

// Runs the PSE stage alone (no velocity, no advection: "diffusion alone") and compares with the analytic
// solution. Returns {growth error, peak error}.
void RunBlob(bool heat, const char* name) {
    Blob b;
    // Temperature is stored absolute in float (ulp 3e-5 K at 300 K): a 100 K excess keeps the rounding of
    // the tails far below the measured moments (a 1 K excess measured 1 % growth error, 3e-4 heat drift).
    if (heat) b.peak = 100.0;
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
    const double nu = b.delta0 * b.delta0 / 16.0;  // 4 nu T = delta0^2 / 2 at T = 2 s
    s.viscosity = heat ? 0.0f : float(nu);
    s.heat = heat;
    s.diffusivity = float(nu);
    auto sim = test::MakeSim(s, MakeBlob(b, heat, s.ambientTemperature));
    Simulation::Impl& impl = sim->GetImpl();
    const float dt = 1.0f / 30.0f;
    const int steps = 60;
    const Moments m0 = Measure(impl, heat);
    impl.arena->execute([&] {
        for (int i = 0; i < steps; ++i) {
            if (heat)
                DiffuseHeat(impl.settings, impl.vortons, impl.physics, dt, false);
            else
                DiffuseVorticity(impl.settings, impl.vortons, impl.physics, dt);
        }
    });
    const double t = steps * double(dt);
    const Moments m1 = Measure(impl, heat);
    // Core growth: delta^2(t) - delta^2(0) = 4 nu t (exact for the continuous PSE operator).
    const double growthExpected = 4.0 * nu * t;
    const double growth = m1.delta2 - m0.delta2;
    test::ReportValidation(std::string(name) + "_core_growth_4nut", growthExpected, growth, 0.03);
    EXPECT_NEAR(growth / growthExpected, 1.0, 0.03);
    // delta^2 itself against delta0^2 + 4 nu t.
    const double d2 = b.delta0 * b.delta0 + growthExpected;
    test::ReportValidation(std::string(name) + "_core_delta2", d2, m1.delta2, 0.03);
    EXPECT_NEAR(m1.delta2 / d2, 1.0, 0.03);
    // Peak: the largest value against the analytic solution at that vorton.
    std::size_t imax = 0;
    double fmax = -1;
    for (std::size_t i = 0; i < impl.vortons.pos.size(); ++i) {
        const double f = heat ? double(impl.vortons.temperature[i]) - s.ambientTemperature : double(impl.vortons.vort.z[i]);
        if (f > fmax) {
            fmax = f;
            imax = i;
        }
    }
    const double r2 = Dot(impl.vortons.pos.get(imax), impl.vortons.pos.get(imax));
    const double analytic = b.peak * std::pow(b.delta0 * b.delta0 / d2, 1.5) * std::exp(-r2 / d2);
    test::ReportValidation(std::string(name) + "_peak", analytic, fmax, 0.03);
    EXPECT_NEAR(fmax / analytic, 1.0, 0.03);
    // Conservation of the diffused total (the exchange is antisymmetric): round-off only.
    const double drift = std::fabs(m1.total - m0.total) / std::fabs(m0.total);
    test::ReportValidation(std::string("pse_blob_total_drift_") + (heat ? "heat" : "vorticity"), 0.0, drift, 1e-6);
    EXPECT_LT(drift, 1e-6);
}

}  // namespace

TEST(Diffusion, GaussianBlobOfVorticity) { RunBlob(false, "pse_vorticity_blob"); }
TEST(Diffusion, GaussianBlobOfHeat) { RunBlob(true, "pse_heat_blob"); }

// The full step (velocity, advection and PSE of both channels) over 200 steps: total circulation Sum alpha
// and total heat Sum (T - T0) V are conserved to round-off (issue 4: <= 1e-6 relative).
TEST(Diffusion, PseConservesCirculationAndHeatOver200Steps) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
    s.viscosity = 0.01f;
    s.heat = true;
    s.diffusivity = 0.01f;
    GaussianBlobDesc d;
    d.radius = 0.4f;
    d.count = 2000;
    d.vorticity = {0.2f, -0.1f, 0.5f};
    d.temperatureExcess = 300.0f;
    std::vector<VortonDesc> v;
    ASSERT_TRUE(MakeGaussianBlob(d, s.ambientTemperature, &v).ok());
    auto sim = test::MakeSim(s, v);
    const Diagnostics d0 = sim->ComputeDiagnostics();
    ASSERT_TRUE(d0.hasHeat);
    double worstW = 0, worstH = 0;
    const double w0 = std::sqrt(d0.totalVorticity[0] * d0.totalVorticity[0] + d0.totalVorticity[1] * d0.totalVorticity[1] +
                                d0.totalVorticity[2] * d0.totalVorticity[2]);
    for (int i = 0; i < 200; ++i) {
        ASSERT_TRUE(sim->Step(1.0f / 30.0f).ok());
        const Diagnostics di = sim->ComputeDiagnostics();
        double dw = 0;
        for (int a = 0; a < 3; ++a) dw += std::pow(di.totalVorticity[a] - d0.totalVorticity[a], 2);
        worstW = std::max(worstW, std::sqrt(dw) / w0);
        worstH = std::max(worstH, std::fabs(di.totalHeat - d0.totalHeat) / std::fabs(d0.totalHeat));
    }
    test::ReportValidation("pse_circulation_drift_200_steps", 0.0, worstW, 1e-6);
    test::ReportValidation("pse_heat_drift_200_steps", 0.0, worstH, 1e-6);
    EXPECT_LT(worstW, 1e-6);
    EXPECT_LT(worstH, 1e-6);
    // And it did diffuse: the peak temperature fell.
    EXPECT_LT(sim->ComputeDiagnostics().maxTemperature, s.ambientTemperature + 0.9 * d.temperatureExcess);
}

// Pay for what you use: viscosity 0 and no heat leave the PSE untouched (no time, no buffers).
TEST(Diffusion, DisabledPseCostsNothing) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
    auto sim = test::MakeSim(s, test::StandardRing(500));
    ASSERT_TRUE(sim->Step(0.03f).ok());
    const Simulation::Impl& impl = sim->GetImpl();
    EXPECT_EQ(impl.physics.pse.order.capacity(), 0u);
    EXPECT_EQ(impl.physics.pse.x.capacity(), 0u);
    EXPECT_EQ(sim->LastPhaseTimes().ms[kPhasePse], 0.0);
    EXPECT_EQ(sim->LastPhaseTimes().ms[kPhaseHeat], 0.0);
    EXPECT_TRUE(impl.vortons.temperature.empty());
}
