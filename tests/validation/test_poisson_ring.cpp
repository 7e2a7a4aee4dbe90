// SPDX-License-Identifier: MIT
// Poisson path on the vortex ring (SPEC §3, §9; seed article part 12, Figure 8): with free-space boundary
// values the grid velocity matches direct summation (same auto-mollification, L = 2) and the ring moves at
// the direct speed; with A = 0 on the tight box the ring is "in a box" and barely moves, and the expanded
// box (grown by half its size per side, the seed's remedy) is in between.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "simulation/simulation_impl.h"
#include "test_util.h"

using namespace vorton;

namespace {

constexpr float kDt = 1.0f / 30.0f;

std::unique_ptr<Simulation> RingSim(VelocityMethod m, PoissonBoundary bc, const std::vector<VortonDesc>& ring) {
    Settings s = test::BasicSettings(m, 2);
    s.poissonBoundary = bc;  // Default mollify (L = 2) on every method.
    return test::MakeSim(s, ring);
}

// RMS over vortons of |u - u_ref| / RMS |u_ref| of the velocities that advected the last step.
double RelativeRms(const Simulation& a, const Simulation& ref) {
    const Vec3Span u = a.VortonVelocities(), r = ref.VortonVelocities();
    double d2 = 0, r2 = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
        const double dx = u.x[i] - r.x[i], dy = u.y[i] - r.y[i], dz = u.z[i] - r.z[i];
        d2 += dx * dx + dy * dy + dz * dz;
        r2 += double(r.x[i]) * r.x[i] + double(r.y[i]) * r.y[i] + double(r.z[i]) * r.z[i];
    }
    return std::sqrt(d2 / r2);
}

// Ring speed: displacement of the |omega|-weighted centroid along the axis (z) over `steps` steps.
double RingSpeed(Simulation& sim, int steps) {
    const double z0 = sim.ComputeDiagnostics().centroid[2];
    for (int k = 0; k < steps; ++k) EXPECT_TRUE(sim.Step(kDt).ok());
    return (sim.ComputeDiagnostics().centroid[2] - z0) / (steps * double(kDt));
}

}  // namespace

TEST(PoissonRing, FreeSpaceVelocityMatchesDirect) {
    // Issue 3 target: within 5 % rms of direct-vortons (measured 3.0 % at 4k vortons on the fitted
    // 33x33x17 grid, 1.9 % at 16k, 0.9 % at 64k: the grid error falls with h). Direct-grid, the same
    // direct sum sampled on the grid like the Poisson velocity, isolates the interpolation part (1.7 %).
    const auto ring = test::StandardRing(4000);
    auto direct = RingSim(VelocityMethod::DirectVortons, PoissonBoundary::FreeSpace, ring);
    auto grid = RingSim(VelocityMethod::DirectGrid, PoissonBoundary::FreeSpace, ring);
    auto poisson = RingSim(VelocityMethod::Poisson, PoissonBoundary::FreeSpace, ring);
    ASSERT_TRUE(direct->Step(kDt).ok());
    ASSERT_TRUE(grid->Step(kDt).ok());
    ASSERT_TRUE(poisson->Step(kDt).ok());
    const detail::PoissonReport& rep = poisson->GetImpl().velocity.poissonReport;
    EXPECT_TRUE(rep.converged);
    EXPECT_LT(rep.residual, poisson->GetSettings().poissonTolerance);
    const double errPoisson = RelativeRms(*poisson, *direct);
    const double errGrid = RelativeRms(*grid, *direct);
    std::printf("ring %zu vortons: poisson free-space vs direct-vortons %.4f, direct-grid vs direct-vortons %.4f, "
                "cycles %d residual %.2e\n",
                ring.size(), errPoisson, errGrid, rep.cycles, rep.residual);
    test::ReportValidation("poisson_free_space_ring_velocity_rms_rel_error", 0.0, errPoisson, 0.05);
    EXPECT_LT(errPoisson, 0.05);
    // And the Poisson error is of the grid's own order (not a wrong constant): measured 1.8x direct-grid's.
    EXPECT_LT(errPoisson, 3.0 * errGrid);
}

TEST(PoissonRing, FreeSpaceRingMovesAtDirectSpeedTightBoxBarelyMoves) {
    // Speed over 20 steps (0.67 s). Measured at 4k vortons: free-space 0.7493 m/s against direct-vortons
    // 0.7498 (0.07 %); expanded 0.80x and tight 0.25x of free-space (the seed's Figure 8: "with tight
    // boundaries the vortex ring barely moves"). Bounds: 3 % for free-space (the Poisson velocity error
    // budget; an A = 0 box anywhere near the ring costs > 20 %), tight < 0.6x (issue: "markedly slower"),
    // expanded strictly between.
    const auto ring = test::StandardRing(4000);
    const int steps = 20;
    auto direct = RingSim(VelocityMethod::DirectVortons, PoissonBoundary::FreeSpace, ring);
    auto free = RingSim(VelocityMethod::Poisson, PoissonBoundary::FreeSpace, ring);
    auto expanded = RingSim(VelocityMethod::Poisson, PoissonBoundary::Expanded, ring);
    auto tight = RingSim(VelocityMethod::Poisson, PoissonBoundary::Tight, ring);
    const double uDirect = RingSpeed(*direct, steps);
    const double uFree = RingSpeed(*free, steps);
    const double uExpanded = RingSpeed(*expanded, steps);
    const double uTight = RingSpeed(*tight, steps);
    std::printf("ring speed (m/s): direct-vortons %.4f, poisson free-space %.4f, expanded %.4f, tight %.4f\n", uDirect,
                uFree, uExpanded, uTight);
    test::ReportValidation("poisson_free_space_ring_speed_vs_direct", uDirect, uFree, 0.03);
    std::printf("speed / free-space speed: expanded %.3f, tight %.3f (bound < 0.6)\n", uExpanded / uFree,
                uTight / uFree);
    ASSERT_GT(uDirect, 0.5);  // The ring moves along +z at ~0.8 m/s.
    EXPECT_NEAR(uFree / uDirect, 1.0, 0.03);
    EXPECT_LT(uTight, 0.6 * uFree);
    EXPECT_GT(uExpanded, uTight);
    EXPECT_LT(uExpanded, uFree);
}
