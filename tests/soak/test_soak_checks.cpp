// SPDX-License-Identifier: MIT
// The soak/trajectory measures themselves (bench/soak_checks.h, bench/trajectory_measure.h): fast, and
// enabled even while the long runs of this label are DISABLED (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "soak_checks.h"
#include "trajectory_measure.h"

using namespace vorton;

TEST(SoakChecks, SaffmanSpeedOfTheRingScene) {
    // Issue 14: Gamma/(4 pi R)(ln(8R/delta) - 0.558) = 0.997 m/s for R = 1, delta = 0.2, Gamma = 4.
    EXPECT_NEAR(bench::SaffmanSpeed(4.0, 1.0, 0.2), 0.997, 0.0005);
}

TEST(SoakChecks, BoundsAreTheIssueTargets) {
    bench::SoakResult r;
    r.stepsRequested = r.stepsCompleted = 18000;
    r.maxSpeedRatio = 5.0;  // at the bound: passes (never *above* 5x)
    r.energyRatio = 1.1;
    EXPECT_TRUE(bench::CheckSoak(r).empty());
    r.maxSpeedRatio = 5.01;
    EXPECT_EQ(bench::CheckSoak(r).size(), 1u);
    r.maxSpeedRatio = 1.0;
    r.energyRatio = 1.2;
    EXPECT_EQ(bench::CheckSoak(r).size(), 1u);
    r.forced = true;  // the energy bound applies to unforced scenes only
    EXPECT_TRUE(bench::CheckSoak(r).empty());
    r.status = "NonFinite(432)";
    r.stepsCompleted = 431;
    EXPECT_EQ(bench::CheckSoak(r).size(), 1u);
    r.status = "ok";
    EXPECT_EQ(bench::CheckSoak(r).size(), 1u) << "a short run fails";
    r.stepsCompleted = 18000;
    r.maxSpeedRatio = std::nan("");
    EXPECT_EQ(bench::CheckSoak(r).size(), 1u) << "an unmeasurable ratio fails";
}

TEST(SoakChecks, ForcedScenesAreThoseWithBodiesEmittersBuoyancyOrCombustion) {
    std::set<std::string> forced;
    for (const std::string& name : io::BuiltinScenes()) {
        io::Scene s;
        ASSERT_TRUE(bench::PrepareDemoScene(name, 1, &s).ok()) << name;
        EXPECT_TRUE(s.settings.adaptiveSubsteps) << name << ": the demo's default";
        if (bench::IsForced(s)) forced.insert(name);
    }
    // The unforced built-in scenes (scenes/*.json: no bodies, emitters, heat-driven buoyancy or combustion).
    for (const char* n : {"crossed-tubes", "leapfrog", "ring", "vortex-sheet", "vortex-tube"})
        EXPECT_FALSE(forced.count(n)) << n;
    for (const char* n : {"candle", "hot-ball", "heavy-ball", "jet-ring", "projectile", "plume"})
        EXPECT_TRUE(forced.count(n)) << n;
}
