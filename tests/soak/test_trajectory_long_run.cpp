// SPDX-License-Identifier: MIT
// End-to-end trajectory regressions of the long-run configuration, the library defaults (`--set long-run`,
// cores accounted; issue 14), the rows `vorton-bench trajectory --quick` measures (docs/results/trajectory_devices_quick.csv):
// ring and thin ring over 0.5-3 s at dt 1/30, leapfrog pass-throughs and period 2 (t_2 - t_1) against the
// converged reference. Bounds are the measured values with a margin, set so that losing a device shows:
//   * ring: measured -8.2 % of Saffman (-11.5 % without core accounting): error in [-10 %, +3 %]; energy
//     drift measured 12.3 %: at most 15 %;
//   * thin ring: measured -7.6 % (-12.8 % without accounting): error in [-10 %, +3 %];
//   * leapfrog: the period within 10 % of the reference (measured +5.7 %; the classic pipeline's Euler: -45 %) and at
//     least the 2 pass-throughs measured within 30 s. Issue 14 asks for 3: the configuration's dissipation
//     lets the rings merge after the second (its DISABLED target stays in test_trajectory_regression.cpp).
// The issue's own 3 % targets (test_trajectory_regression.cpp) are not met yet and stay DISABLED.
#include <gtest/gtest.h>

#include <cstdio>

#include "soak_checks.h"
#include "trajectory_measure.h"

using namespace vorton;

namespace {

// Leapfrog reference period (direct-vortons, midpoint, dt 1/120; docs/results/trajectory_devices_quick.csv,
// role=reference row: passes at 0.35157 and 1.4647 s).
constexpr double kLeapfrogReferencePeriod = 2.0 * (1.4647 - 0.35157);

io::Scene LongRun(const char* name) {
    io::Scene scene;
    Status st = bench::PrepareTrajectoryScene(name, 2, &scene);
    if (st.ok()) st = bench::ApplySettings("long-run", &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    return scene;
}

bench::TrajectoryRun Ring(const char* name, double coreRadius, double* error) {
    const io::Scene scene = LongRun(name);
    const bench::TrajectoryRun r = bench::MeasureRing(scene, -1, 1.0f / 30.0f, 0.5, 3.0);
    const double u = bench::SaffmanSpeed(4.0, 1.0, coreRadius);
    *error = r.speed / u - 1.0;
    std::printf("TRAJECTORY long-run %s status=%s speed=%.4f saffman=%.4f error=%+.2f%% energy_drift=%.2f%%\n",
                name, r.status.c_str(), r.speed, u, 100 * *error, 100 * r.energyDrift);
    return r;
}

}  // namespace

TEST(TrajectoryLongRun, RingWithinTenPercentOfSaffman) {
    double error = 0;
    const bench::TrajectoryRun r = Ring("ring", 0.2, &error);
    ASSERT_EQ(r.status, "ok");
    EXPECT_GE(error, -0.10);
    EXPECT_LE(error, 0.03);
    EXPECT_LE(r.energyDrift, 0.15);
}

TEST(TrajectoryLongRun, ThinRingWithinTenPercentOfSaffman) {
    double error = 0;
    const bench::TrajectoryRun r = Ring("thin-ring", 0.15, &error);
    ASSERT_EQ(r.status, "ok");
    EXPECT_GE(error, -0.10);
    EXPECT_LE(error, 0.03);
}

TEST(TrajectoryLongRun, LeapfrogPassesTwiceNearTheReferencePeriod) {
    const io::Scene scene = LongRun("leapfrog");
    const bench::TrajectoryRun r = bench::MeasureLeapfrog(scene, 1.0f / 30.0f, 30.0, 3);
    std::printf("TRAJECTORY long-run leapfrog status=%s steps=%d passes=%zu period=%.4f reference=%.4f\n",
                r.status.c_str(), r.steps, r.passTimes.size(), r.period, kLeapfrogReferencePeriod);
    EXPECT_EQ(r.status, "ok");
    ASSERT_GE(r.passTimes.size(), 2u);  // measured 2 (issue 14's 3 not reached)
    EXPECT_NEAR(r.period, kLeapfrogReferencePeriod, 0.10 * kLeapfrogReferencePeriod);
}
