// SPDX-License-Identifier: MIT
// End-to-end trajectory regressions (issue 14), with vorton-demo's defaults (bench/trajectory_measure.h):
//   * ring (R = 1, Gaussian delta = 0.2, Gamma = 4, nu = 0): centroid speed over 0.5-10 s within 3 % of
//     Saffman's 0.997 m/s and energy within 3 % over that window — issue 14's targets;
//   * thin ring (delta/R = 0.15, 8000 vortons): within 3 % of Saffman — issue 14's target;
//   * leapfrog: at least 3 pass-throughs (issue 14's target) and the period 2 (t_2 - t_1) within 5 % of
//     the converged reference (direct-vortons, midpoint, dt = 1/120) that `vorton-bench trajectory --quick`
//     measured (docs/results/trajectory_before.csv, role=reference row). The issue names no bound for the
//     period; 5 % is the ring's 3 % speed target widened for the two-ring interaction (the reference
//     itself moves 0.2 % from dt 1/120 to 1/240) — to be re-measured with the stability devices.
// These fail with the classic pipeline (ring -31 %, thin ring -35 %, leapfrog period -45 %) and still with
// the defaults (the long-run configuration: ring -8.2 %, thin ring -7.6 %, 2 pass-throughs; its regressions
// are test_trajectory_long_run.cpp), so they stay DISABLED in tests/CMakeLists.txt (VORTON_SOAK_DISABLED).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "trajectory_measure.h"

using namespace vorton;

namespace {

// Leapfrog reference period in s: 2 (t_2 - t_1) of the reference run (direct-vortons, midpoint, dt 1/120:
// passes at 0.35157 and 1.4647 s; docs/results/trajectory_before.csv, role=reference row). Converged in dt:
// at 1/240 the passes are at 0.351 and 1.463 s (0.2 %). Re-measure with the stability devices.
constexpr double kLeapfrogReferencePeriod = 2.0 * (1.4647 - 0.35157);

io::Scene Prepared(const char* name) {
    io::Scene scene;
    const Status st = bench::PrepareTrajectoryScene(name, 2, &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    return scene;
}

void CheckRing(const char* name, double coreRadius) {
    const io::Scene scene = Prepared(name);
    const bench::TrajectoryRun r = bench::MeasureRing(scene, -1, scene.dt, 0.5, 10.0);
    const double u = bench::SaffmanSpeed(4.0, 1.0, coreRadius);
    std::printf(
        "TRAJECTORY %s status=%s steps=%d speed=%.4f saffman=%.4f error=%+.2f%% energy_drift=%.2f%%\n", name,
        r.status.c_str(), r.steps, r.speed, u, 100 * (r.speed / u - 1), 100 * r.energyDrift);
    ASSERT_EQ(r.status, "ok");
    EXPECT_NEAR(r.speed, u, 0.03 * u);  // issue 14: within 3 % of Saffman over 0.5-10 s
    if (coreRadius == 0.2) {
        EXPECT_LE(r.energyDrift, 0.03);  // issue 14: energy within 3 % over that window
    }
}

}  // namespace

TEST(TrajectoryRegression, RingSpeedAndEnergyWithinThreePercent) {
    CheckRing("ring", 0.2);
}

TEST(TrajectoryRegression, ThinRingSpeedWithinThreePercent) {
    CheckRing("thin-ring", 0.15);
}

TEST(TrajectoryRegression, LeapfrogPassesThreeTimesAtTheReferencePeriod) {
    const io::Scene scene = Prepared("leapfrog");
    const bench::TrajectoryRun r = bench::MeasureLeapfrog(scene, scene.dt, 30.0, 3);
    std::printf("TRAJECTORY leapfrog status=%s steps=%d passes=%zu period=%.4f reference=%.4f\n",
                r.status.c_str(), r.steps, r.passTimes.size(), r.period, kLeapfrogReferencePeriod);
    EXPECT_EQ(r.status, "ok");
    ASSERT_GE(r.passTimes.size(), 3u);  // issue 14: at least 3 pass-throughs
    EXPECT_NEAR(r.period, kLeapfrogReferencePeriod, 0.05 * kLeapfrogReferencePeriod);
}
