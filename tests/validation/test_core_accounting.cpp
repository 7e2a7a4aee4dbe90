// SPDX-License-Identifier: MIT
// Core accounting (RingDesc/TubeDesc::accountCore, scene key core_accounting): the velocity kernel spreads
// each vorton over a ball of radius rho (kernel.h), which adds (2/5) rho^2 to a core's second moment; the
// distributions sample a Gaussian core delta on delta_s^2 = delta^2 - (2/5) rho^2 so the induced field has
// core delta.
//   1. The sampled distribution's circulation-weighted second moment about the core centre is delta_s^2
//      (lattice sampling error ~1 %: 2 % bound), and delta^2 without accounting.
//   2. The built-in ring (R 1, delta 0.2, Gamma 4, 4000 vortons, no tracers, tree-grid, mollify 2, midpoint:
//      rho = 0.17) moves at Saffman's speed over its first 0.1 s within 3 % with accounting (the issue's
//      bound; measured -1.8 %), and without it the mollified core is thicker and the ring slower (measured
//      -5.2 %; Saffman's formula at the core sqrt(delta^2 + (2/5) rho^2) = 0.227 gives -4.1 %): accounting
//      must gain at least 2 points (measured 3.4).
#include <gtest/gtest.h>

#include <cmath>

#include "scene.h"
#include "test_util.h"
#include "vorton/distributions.h"

using namespace vorton;

namespace {

// Circulation-weighted mean of (rho - R)^2 + z^2 over a ring about the z axis (a ring of core delta: delta^2).
double CoreSecondMoment(const std::vector<VortonDesc>& v, double R) {
    double g = 0, g2 = 0;
    for (const VortonDesc& p : v) {
        const double x = p.position.x, y = p.position.y, z = p.position.z, rho = std::sqrt(x * x + y * y);
        const double wTheta = (x * p.vorticity.y - y * p.vorticity.x) / rho;
        const double c = wTheta * double(p.radius) * p.radius * p.radius / rho;  // circulation element, up to a constant
        g += c;
        g2 += c * ((rho - R) * (rho - R) + z * z);
    }
    return g2 / g;
}

double EarlyRingSpeed(bool accounting, float* core) {
    io::Scene scene;
    EXPECT_TRUE(io::LoadScene("ring", &scene).ok());
    scene.tracers.clear();
    scene.coreAccounting = accounting ? io::Scene::CoreAccounting::On : io::Scene::CoreAccounting::Off;
    scene.settings.integrator = Integrator::Midpoint;
    scene.settings.threads = 2;
    Status st;
    auto sim = io::CreateSimulation(scene, -1, -1, &st);
    EXPECT_TRUE(sim) << st.message;
    if (!sim) return 0;
    *core = sim->KernelCoreLength();
    double u = 0;
    const int steps = 10;
    for (int k = 0; k < steps; ++k) {
        EXPECT_TRUE(sim->Step(0.01f).ok());
        u += test::RingSpeed(*sim) / steps;
    }
    return u;
}

}  // namespace

TEST(CoreAccounting, SampledCoreIsNarrowerByTheKernelsSecondMoment) {
    RingDesc d;
    d.radius = 1.0f;
    d.coreRadius = 0.2f;
    d.count = 4000;
    std::vector<VortonDesc> plain, accounted;
    ASSERT_TRUE(MakeRing(d, 300.0f, &plain).ok());
    d.accountCore = true;
    d.kernelCore = 0.15f;
    ASSERT_TRUE(MakeRing(d, 300.0f, &accounted).ok());
    ASSERT_EQ(plain.size(), accounted.size());  // the same lattice
    const double delta2 = 0.04, sampled2 = delta2 - 0.4 * 0.15 * 0.15;
    EXPECT_NEAR(CoreSecondMoment(plain, 1.0), delta2, 0.02 * delta2);
    EXPECT_NEAR(CoreSecondMoment(accounted, 1.0), sampled2, 0.02 * sampled2);
    // A kernel wider than the core can account for: the sampled core stops at 1.5 lattice spacings
    // (hs = cbrt(2 pi^2 R (2.5 delta)^2 / count), the ring's lattice; here above delta / 2).
    d.kernelCore = 1.0f;
    std::vector<VortonDesc> floor;
    ASSERT_TRUE(MakeRing(d, 300.0f, &floor).ok());
    const double hs = std::cbrt(2 * M_PI * M_PI * 0.25 / 4000), floor2 = 2.25 * hs * hs;
    EXPECT_NEAR(CoreSecondMoment(floor, 1.0), floor2, 0.03 * floor2);
    d.kernelCore = -1.0f;
    std::vector<VortonDesc> none;
    const Status bad = MakeRing(d, 300.0f, &none);
    EXPECT_FALSE(bad.ok());
    EXPECT_NE(bad.message.find("ring.kernel_core = -1"), std::string::npos) << bad.message;
}

TEST(CoreAccounting, BuiltinRingMovesAtSaffmansSpeedWithIt) {
    const double expected = 4.0 / (4 * M_PI) * (std::log(8 / 0.2) - 0.558);
    float coreOn = 0, coreOff = 0;
    const double on = EarlyRingSpeed(true, &coreOn), off = EarlyRingSpeed(false, &coreOff);
    test::ReportValidation("ring_speed_core_accounted_0.1s", expected, on, 0.03);
    test::ReportValidation("ring_speed_core_not_accounted_0.1s", expected, off, 0.05);
    EXPECT_FLOAT_EQ(coreOn, coreOff);  // the second build keeps the lattice, so the kernel core
    EXPECT_GT(coreOn, 0.1f);           // a kernel core comparable to the ring's (0.17 against 0.2)
    EXPECT_NEAR(on, expected, 0.03 * expected);
    EXPECT_GT(on - off, 0.02 * expected);
}
