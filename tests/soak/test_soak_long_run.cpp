// SPDX-License-Identifier: MIT
// Long runs with the long-run configuration, the library defaults (vorton::UseLongRunDevices; issue 14):
// every built-in scene for >= 3000 steps (100 s at 1/30 s) at the soak label's reduced counts
// (soak_cases.h), vorton-demo's defaults otherwise. Asserted for every scene:
//   * the run completes without a non-finite value (or any other failed step) — issue 14, "Targets";
// and, except for the measured exceptions in kKnown (each with its reason; docs/robustness.md):
//   * max speed never above 5x its maximum over the first 10 s — issue 14;
//   * unforced scenes: energy never above 1.1x the initial value — issue 14.
// The strict soak without exceptions (test_soak.cpp) stays DISABLED: four scenes do not meet it yet.
// An exception that starts to pass is reported (remove its row); a new violation fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <ostream>
#include <string>

#include "soak_cases.h"
#include "soak_checks.h"

using namespace vorton;

namespace {

// Bounds this configuration does not meet yet on a scene, by the prefix of bench::CheckSoak's message.
struct Known {
    const char* scene;
    const char* check;  // "max speed" or "energy"
    const char* why;
};
const Known kKnown[] = {
    // The neutral dynamic ball leaves its layer within 3 s (it rides the flow up out of the fluid) and
    // spins up far from the vortons; without the ball the scene stays within 1.1x (measured: max speed
    // 0.8-1.1 m/s over 30 s). Body coupling, not the devices: open in issue 14's note.
    {"stratified-ball", "max speed", "dynamic ball leaves the fluid and spins up"},
    // Open vortex lines (a finite sheet, finite tubes): Saffman's energy E = Sum u . (x x alpha) assumes
    // closed lines (div omega = 0 with compact support); here it starts negative and its "rise" is no
    // kinetic energy: the flows decay (enstrophy ratio 1, max speed ratio 1 in the same runs).
    {"vortex-sheet", "energy", "open vortex lines: Saffman's energy formula does not apply"},
    {"crossed-tubes", "energy", "open vortex lines: Saffman's energy formula does not apply"},
    {"vortex-tube", "energy", "open vortex lines: Saffman's energy formula does not apply"},
};

// Scenes run at their own counts here (measured at the reduced counts of soak_cases.h: the coarser flow
// breaks a bound that the scene's own resolution meets): hot-ball max speed 7.8x at 1000 vortons, 4.2x at
// its 4000; leapfrog energy 2.7x at 2000, 1.001x at its 8388; sphere-in-tube max speed 32x at 1000, 1.0x at
// its own. Together about 2 CPU minutes more.
const char* const kOwnCounts[] = {"hot-ball", "leapfrog", "sphere-in-tube"};

bool OwnCounts(const std::string& scene) {
    return std::any_of(std::begin(kOwnCounts), std::end(kOwnCounts), [&](const char* s) { return scene == s; });
}

const Known* FindKnown(const std::string& scene, const std::string& failure) {
    for (const Known& k : kKnown)
        if (scene == k.scene && failure.compare(0, std::strlen(k.check), k.check) == 0) return &k;
    return nullptr;
}

class LongRunSoak : public ::testing::TestWithParam<soak::SoakCase> {};

}  // namespace

TEST_P(LongRunSoak, MeetsTheLongRunTargets) {
    const soak::SoakCase& c = GetParam();
    bench::SoakRun run;
    run.steps = c.steps;
    run.vortons = OwnCounts(c.scene) ? -1 : c.vortons;
    run.tracers = OwnCounts(c.scene) ? -1 : c.tracers;
    run.threads = 1;
    run.settings = "long-run";
    const bench::SoakResult r = bench::RunSoak(c.scene, run);
    std::printf("SOAK %s\nSOAK %s\n", bench::SoakCsvHeader(), bench::SoakCsvLine(r).c_str());
    ASSERT_NE(r.status, "Invalid(0)") << r.message;
    EXPECT_EQ(r.status, "ok") << r.message;
    EXPECT_EQ(r.stepsCompleted, c.steps);
    bool knownSeen[sizeof kKnown / sizeof kKnown[0]] = {};
    for (const std::string& f : bench::CheckSoak(r)) {
        if (f.rfind("status", 0) == 0 || f.rfind("completed", 0) == 0) continue;  // asserted above
        if (const Known* k = FindKnown(c.scene, f)) {
            knownSeen[k - kKnown] = true;
            std::printf("KNOWN %s: %s (%s)\n", c.scene, f.c_str(), k->why);
        } else {
            ADD_FAILURE() << c.scene << ": " << f;
        }
    }
    for (const Known& k : kKnown)
        if (c.scene == std::string(k.scene) && !knownSeen[&k - kKnown])
            std::printf("NOW PASSES %s: %s; remove its kKnown row\n", k.scene, k.check);
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, LongRunSoak, ::testing::ValuesIn(soak::kCases),
                         [](const ::testing::TestParamInfo<soak::SoakCase>& p) {
                             std::string n = p.param.scene;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });
