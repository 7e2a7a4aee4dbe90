// SPDX-License-Identifier: MIT
// Long runs (issue 14): every built-in scene for >= 3000 steps (100 s at 1/30 s) with vorton-demo's
// defaults at reduced counts, checked against the targets (bench/soak_checks.h):
//   * no NonFinite (or any other failed step) — issue 14, "Targets";
//   * max speed never above 5x its maximum over the first 10 s — issue 14;
//   * unforced scenes (no bodies, emitters, buoyancy or combustion): energy never above 1.1x the initial
//     value (after the first step) — issue 14.
// The bounds are the targets as they stand (SoakBounds' defaults); margins are to be re-measured
// once the stability devices exist. Counts are reduced (as vorton-demo --vortons/--tracers) so that the
// label stays within the CI budget of 5 minutes on 2 cores (Release, ctest -j2, one thread per scene);
// emitter-only scenes have nothing to rescale. Tune here: one row per scene.
// The defaults are the long-run configuration now, and every scene completes; four scenes still break a
// bound (the exceptions of test_soak_long_run.cpp, which runs the same scenes with them), so these strict
// targets stay DISABLED in tests/CMakeLists.txt (VORTON_SOAK_DISABLED).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <set>
#include <string>

#include "soak_cases.h"
#include "soak_checks.h"

using namespace vorton;

namespace {

using SoakCase = soak::SoakCase;
const auto& kCases = soak::kCases;

class Soak : public ::testing::TestWithParam<SoakCase> {};

}  // namespace

TEST_P(Soak, MeetsTheLongRunTargets) {
    const SoakCase& c = GetParam();
    bench::SoakRun run;
    run.steps = c.steps;
    run.vortons = c.vortons;
    run.tracers = c.tracers;
    run.threads = 1;
    const bench::SoakResult r = bench::RunSoak(c.scene, run);
    std::printf("SOAK %s\nSOAK %s\n", bench::SoakCsvHeader(), bench::SoakCsvLine(r).c_str());
    ASSERT_NE(r.status, "Invalid(0)") << r.message;
    for (const std::string& f : bench::CheckSoak(r)) ADD_FAILURE() << c.scene << ": " << f;
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, Soak, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<SoakCase>& p) {
                             std::string n = p.param.scene;
                             std::replace(n.begin(), n.end(), '-', '_');
                             return n;
                         });

// A new scene must get a row (the issue: "every built-in scene").
TEST(SoakTable, CoversEveryBuiltinScene) {
    std::set<std::string> table;
    for (const SoakCase& c : kCases) {
        table.insert(c.scene);
        EXPECT_GE(c.steps, 3000) << c.scene;
    }
    for (const std::string& s : io::BuiltinScenes())
        EXPECT_TRUE(table.count(s)) << s << " has no row in kCases";
}
