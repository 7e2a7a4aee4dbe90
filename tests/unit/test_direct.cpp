// SPDX-License-Identifier: MIT
// direct-grid against direct-vortons on a smooth (mollified) field, and the ring's translation speed.
#include <gtest/gtest.h>

#include <cmath>

#include "simulation/simulation_impl.h"
#include "test_util.h"

using namespace vorton;

TEST(Direct, GridAgreesWithVortonsWithinInterpolationError) {
    // Both methods with the same mollified core (L = 2) induce the same smooth field; direct-grid only adds
    // trilinear interpolation error, bounded by (1/8) Sum_a h_a^2 max|d^2u/dx_a^2| (per component). The
    // second derivatives are estimated from the node velocity by second differences.
    const auto ring = test::StandardRing(4000);
    Settings s = test::BasicSettings(VelocityMethod::DirectGrid, 2);
    s.mollify = 2.0f;
    auto grid = test::MakeSim(s, ring);
    s.velocityMethod = VelocityMethod::DirectVortons;
    auto vort = test::MakeSim(s, ring);
    grid->Step(1e-6f);
    vort->Step(1e-6f);
    const auto& vc = grid->GetImpl().velocity;
    const auto& g = vc.velocityGrid;
    const auto& u = vc.nodeVelocity;
    double bound = 0;
    for (int a = 0; a < 3; ++a) {
        double m = 0;
        for (int k = 1; k + 1 < g.nodes[2]; ++k)
            for (int j = 1; j + 1 < g.nodes[1]; ++j)
                for (int i = 1; i + 1 < g.nodes[0]; ++i) {
                    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
                    lo[a] -= 1;
                    hi[a] += 1;
                    const std::size_t c = g.Index(i, j, k), l = g.Index(lo[0], lo[1], lo[2]), h = g.Index(hi[0], hi[1], hi[2]);
                    for (const auto* comp : {&u.x, &u.y, &u.z})
                        m = std::max(m, std::fabs(double((*comp)[h]) - 2.0 * (*comp)[c] + (*comp)[l]));
                }
        bound += m / 8.0;  // h^2 * |u''| = |second difference|
    }
    const Vec3Span a = grid->VortonVelocities(), b = vort->VortonVelocities();
    double maxErr = 0, rmsErr = 0, rmsRef = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const double e = Length(a[i] - b[i]);
        maxErr = std::max(maxErr, e);
        rmsErr += e * e;
        rmsRef += double(Dot(b[i], b[i]));
    }
    rmsErr = std::sqrt(rmsErr / a.size());
    rmsRef = std::sqrt(rmsRef / a.size());
    std::printf("direct-grid vs direct-vortons: max %.4g, rms %.4g (rel %.4g), per-component bound %.4g\n", maxErr, rmsErr,
                rmsErr / rmsRef, bound);
    // |error vector| <= sqrt(3) * per-component bound; x1.5 for second differences underestimating the peak.
    EXPECT_LT(maxErr, 1.5 * std::sqrt(3.0) * bound);
    EXPECT_GT(maxErr, 0.0);  // the methods really differ (interpolation happens)
}

TEST(Direct, RingTranslatesAlongItsAxisNearTheThinRingSpeed) {
    // Gaussian core omega ~ exp(-d^2/delta^2): U = Gamma/(4 pi R) [ln(8R/delta) - 0.558] (SPEC §9).
    // Foundation bound 10 % (the validation suite tightens it to 3 %); no mollification, direct at vortons.
    // Measured on this discretisation: 1 % low at 4000 vortons, 0.0 % at 32000.
    const float R = 1.0f, delta = 0.2f, gamma = 4.0f;
    const auto ring = test::StandardRing(4000, delta, gamma);
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
    s.mollify = 0.0f;
    auto sim = test::MakeSim(s, ring);
    const Diagnostics d0 = sim->ComputeDiagnostics();
    const float dt = 0.02f;
    const int steps = 25;
    double speed = 0;
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(sim->Step(dt).ok());
        speed += test::RingSpeed(*sim) / steps;
    }
    const double expected = gamma / (4 * M_PI * R) * (std::log(8 * R / delta) - 0.558);
    test::ReportValidation("ring_speed_foundation", expected, speed, 0.10);
    EXPECT_NEAR(speed, expected, 0.10 * expected);
    // The ring moved forward along +z and not sideways (lateral drift is round-off).
    const Diagnostics d1 = sim->ComputeDiagnostics();
    EXPECT_GT(d1.centroid[2] - d0.centroid[2], 0.5 * expected * steps * dt);
    EXPECT_LT(std::fabs(d1.centroid[0] - d0.centroid[0]), 1e-4);
    EXPECT_LT(std::fabs(d1.centroid[1] - d0.centroid[1]), 1e-4);
}
