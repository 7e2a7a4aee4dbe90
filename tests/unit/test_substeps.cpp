// SPDX-License-Identifier: MIT
// Adaptive sub-stepping (Settings::adaptiveSubsteps, src/simulation/substeps.h): the decision follows the
// documented limits, a split step equals the same sub-steps taken by hand, bodies report the summed
// impulse, the cap holds, the result does not depend on the thread count, and the demo turns it on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "simulation/simulation_impl.h"
#include "simulation/substeps.h"
#include "test_util.h"
#include "velocity/velocity_stage.h"

using namespace vorton;

namespace {

Settings RingSettings(int threads = 1) {
    Settings s;  // tree-grid, mollify 2, stretching on: the library defaults
    s.viscosity = 0.0f;
    s.threads = threads;
    return s;
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// Particle arrays bit for bit (StateHash also covers step and time, which differ between the runs below).
bool SameParticles(const Simulation& a, const Simulation& b) {
    auto same = [](Span<const float> x, Span<const float> y) {
        if (x.size() != y.size()) return false;
        for (std::size_t i = 0; i < x.size(); ++i)
            if (std::memcmp(&x[i], &y[i], sizeof(float)) != 0) return false;
        return true;
    };
    auto same3 = [&](Vec3Span x, Vec3Span y) { return same(x.x, y.x) && same(x.y, y.y) && same(x.z, y.z); };
    return same3(a.VortonPositions(), b.VortonPositions()) && same3(a.VortonVorticity(), b.VortonVorticity()) &&
           same3(a.TracerPositions(), b.TracerPositions()) && same3(a.VortonVelocities(), b.VortonVelocities());
}

// The estimate a step of dt would use from the current state (first velocity evaluation, as Step does).
detail::SubstepEstimate Estimate(Simulation& sim, float dt) {
    Simulation::Impl& s = sim.GetImpl();
    return s.arena->execute([&] {
        detail::EvaluateVelocity(s);
        return detail::EstimateSubsteps(s, dt);
    });
}

}  // namespace

TEST(Substeps, OffByDefaultAndOneWhenWithinTheLimits) {
    EXPECT_FALSE(Settings{}.adaptiveSubsteps);
    // dt 10x the ring's limit: without the option the step is never split.
    auto off = test::MakeSim(RingSettings(), test::StandardRing(400));
    EXPECT_EQ(off->Step(1.0f).substeps, 1);
    // Within the limits the adaptive run is bit-identical to the plain one (same code path, n = 1).
    Settings on = RingSettings();
    on.adaptiveSubsteps = true;
    auto a = test::MakeSim(on, test::StandardRing(400));
    auto b = test::MakeSim(RingSettings(), test::StandardRing(400));
    for (int k = 0; k < 5; ++k) {
        const StepStatus sa = a->Step(0.005f), sb = b->Step(0.005f);
        ASSERT_TRUE(sa.ok() && sb.ok());
        EXPECT_EQ(sa.substeps, 1);
    }
    EXPECT_EQ(a->StateHash(), b->StateHash());
}

TEST(Substeps, CountFollowsTheDocumentedLimits) {
    Settings s = RingSettings();
    s.adaptiveSubsteps = true;
    s.maxSubsteps = 1024;
    auto sim = test::MakeSim(s, test::StandardRing(400));
    const float dt = 0.2f;
    const detail::SubstepEstimate e = Estimate(*sim, dt);
    // The ring (Gamma = 4, core 0.2) swirls at about Gamma / (2 pi a) = 3.2 m/s in its core; the grid cell
    // of 400 vortons is ~0.15 m. Bounds: measured U 2.2, G 8.4 (wide margins, they only guard the units).
    EXPECT_GT(e.speed, 1.0);
    EXPECT_LT(e.speed, 5.0);
    EXPECT_GT(e.gradient, 2.0);
    EXPECT_LT(e.gradient, 40.0);
    EXPECT_GT(e.cell, 0.05);
    EXPECT_LT(e.cell, 0.5);
    const double need = std::max(e.cfl / s.substepCfl, e.gradientNumber / s.substepGradient);
    EXPECT_EQ(e.substeps, int(std::ceil(need)));
    EXPECT_NEAR(e.cfl, e.speed * dt / e.cell, 1e-9 * e.cfl);
    EXPECT_NEAR(e.gradientNumber, e.gradient * dt, 1e-12 * e.gradientNumber);
    std::printf("SUBSTEPS ring400 dt=%.2f h=%.4f U=%.4f G=%.4f CFL=%.3f Gdt=%.3f n=%d\n", dt, e.cell, e.speed,
                e.gradient, e.cfl, e.gradientNumber, e.substeps);
    // The step reports the estimate's count.
    EXPECT_EQ(sim->Step(dt).substeps, e.substeps);
    // Halving a limit (at least) doubles the need.
    Settings tight = s;
    tight.substepCfl *= 0.5f;
    tight.substepGradient *= 0.5f;
    auto sim2 = test::MakeSim(tight, test::StandardRing(400));
    EXPECT_GE(Estimate(*sim2, dt).substeps, 2 * e.substeps - 1);
    // The cap.
    Settings capped = s;
    capped.maxSubsteps = 3;
    auto sim3 = test::MakeSim(capped, test::StandardRing(400));
    const StepStatus st = sim3->Step(1.0f);
    ASSERT_TRUE(st.ok()) << st.status.message;
    EXPECT_EQ(st.substeps, 3);
    // No vortons: nothing to limit.
    auto empty = test::MakeSim(s, {});
    EXPECT_EQ(empty->Step(10.0f).substeps, 1);
}

TEST(Substeps, SplitStepEqualsTheSubStepsTakenByHand) {
    // Stages 1-7 run n times with dt/n; the first sub-step reuses the step's first evaluation, which is
    // what a plain step of dt/n computes too. So the particles match n plain steps bit for bit (jerk and
    // emission, once per step, do not move particles here; nor does the remesh, once per step after the
    // sub-steps, which by hand would run at every sub-step: off here).
    for (Integrator integ : {Integrator::Euler, Integrator::Midpoint, Integrator::VortonMidpoint}) {
        Settings s = RingSettings();
        s.integrator = integ;
        s.remeshInterval = 0;
        s.viscosity = 0.01f;
        s.adaptiveSubsteps = true;
        std::vector<Vec3> tracers;
        for (int i = 0; i < 50; ++i) tracers.push_back({-1.0f + 0.04f * i, 0.1f, 0.05f});
        auto split = test::MakeSim(s, test::StandardRing(300), tracers);
        Settings plain = s;
        plain.adaptiveSubsteps = false;
        auto byHand = test::MakeSim(plain, test::StandardRing(300), tracers);
        const float dt = 0.25f;
        int total = 0;
        for (int k = 0; k < 3; ++k) {
            const StepStatus st = split->Step(dt);
            ASSERT_TRUE(st.ok()) << st.status.message;
            ASSERT_GT(st.substeps, 1);
            total += st.substeps;
            for (int j = 0; j < st.substeps; ++j) ASSERT_TRUE(byHand->Step(dt / float(st.substeps)).ok());
            EXPECT_TRUE(SameParticles(*split, *byHand)) << ToString(integ) << " step " << k + 1;
        }
        EXPECT_EQ(split->StepIndex(), 3u);
        EXPECT_EQ(byHand->StepIndex(), std::uint64_t(total));
    }
}

TEST(Substeps, BodiesReportTheImpulseSummedOverSubSteps) {
    Settings s = RingSettings();
    s.adaptiveSubsteps = true;
    BodyDesc ball;
    ball.mode = BodyMode::Kinematic;
    ball.radius = 0.3f;
    ball.position = {1.0f, 0.0f, 0.6f};  // through the ring's core
    ball.velocity = {0.0f, 0.0f, -4.0f};  // into the ring: 4 m/s at dt 0.2 crosses ~5 cells
    auto split = test::MakeSim(s, test::StandardRing(300));
    Settings plain = s;
    plain.adaptiveSubsteps = false;
    auto byHand = test::MakeSim(plain, test::StandardRing(300));
    BodyHandle h1, h2;
    ASSERT_TRUE(split->AddBody(ball, &h1).ok());
    ASSERT_TRUE(byHand->AddBody(ball, &h2).ok());
    const StepStatus st = split->Step(0.2f);
    ASSERT_TRUE(st.ok()) << st.status.message;
    ASSERT_GT(st.substeps, 1);
    Vec3 linear, angular;
    std::uint32_t contacts = 0;
    for (int j = 0; j < st.substeps; ++j) {
        ASSERT_TRUE(byHand->Step(0.2f / float(st.substeps)).ok());
        BodyImpulse i;
        ASSERT_TRUE(byHand->GetBodyImpulse(h2, &i).ok());
        linear = linear + i.linear;
        angular = angular + i.angular;
        contacts += i.vortonContacts;
    }
    BodyImpulse got;
    ASSERT_TRUE(split->GetBodyImpulse(h1, &got).ok());
    EXPECT_TRUE(SameParticles(*split, *byHand));
    EXPECT_EQ(got.linear, linear);  // the same float additions in the same order
    EXPECT_EQ(got.angular, angular);
    EXPECT_EQ(got.vortonContacts, contacts);
    EXPECT_GT(contacts, 0u);
    BodyState a, b;
    ASSERT_TRUE(split->GetBodyState(h1, &a).ok());
    ASSERT_TRUE(byHand->GetBodyState(h2, &b).ok());
    EXPECT_EQ(a.position, b.position);
}

TEST(Substeps, SameForEveryThreadCount) {
    std::uint64_t ref = 0;
    std::vector<int> counts;
    for (int threads : {1, 2, 3, 8}) {
        Settings s = RingSettings(threads);
        s.adaptiveSubsteps = true;
        auto sim = test::MakeSim(s, test::StandardRing(600));
        std::vector<int> c;
        for (int k = 0; k < 4; ++k) {
            const StepStatus st = sim->Step(0.15f);
            ASSERT_TRUE(st.ok()) << st.status.message;
            c.push_back(st.substeps);
        }
        if (threads == 1) {
            ref = sim->StateHash();
            counts = c;
        }
        EXPECT_EQ(sim->StateHash(), ref) << threads << " threads";
        EXPECT_EQ(c, counts) << threads << " threads";
    }
    EXPECT_GT(counts[0], 1);
}

TEST(Substeps, SettingsAreValidated) {
    struct Case {
        void (*set)(Settings&);
        const char* field;
    };
    const Case cases[] = {
        {[](Settings& s) { s.substepCfl = 0.0f; }, "substepCfl = 0"},
        {[](Settings& s) { s.substepCfl = std::nanf(""); }, "substepCfl = nan"},
        {[](Settings& s) { s.substepGradient = -1.0f; }, "substepGradient = -1"},
        {[](Settings& s) { s.maxSubsteps = 0; }, "maxSubsteps = 0"},
        {[](Settings& s) { s.maxSubsteps = 5000; }, "maxSubsteps = 5000"},
    };
    for (const Case& c : cases) {
        Settings s;
        c.set(s);
        Status st;
        EXPECT_EQ(Simulation::Create(s, &st), nullptr) << c.field;
        EXPECT_EQ(st.code, StatusCode::InvalidArgument);
        EXPECT_TRUE(Contains(st.message, c.field)) << st.message;
    }
}

TEST(Substeps, DemoSubStepsByDefaultAndReportsIt) {
    const std::string stats = "/tmp/vorton_test_substeps_" + std::to_string(::getpid()) + ".jsonl";
    auto lastLine = [&](const std::string& extra, int* code) {
        const test::CliResult r = test::RunCli("--scene ring --vortons 400 --tracers 0 --steps 2 --dt 0.3 --no-render "
                                               "--quiet --stats " + stats + " " + extra);
        *code = r.exitCode;
        std::ifstream f(stats);
        std::string line, last;
        while (std::getline(f, line)) last = line;
        std::remove(stats.c_str());
        return last + r.err;
    };
    int code = 0;
    const std::string on = lastLine("", &code);
    if (code == -1) GTEST_SKIP() << "vorton-demo not built";
    ASSERT_EQ(code, 0) << on;
    EXPECT_FALSE(Contains(on, "\"substeps\":1,")) << on;  // dt 0.3 is ~5x the ring's limit
    const std::string off = lastLine("--substeps off", &code);
    ASSERT_EQ(code, 0) << off;
    EXPECT_TRUE(Contains(off, "\"substeps\":1,")) << off;
    const std::string capped = lastLine("--substeps 2", &code);
    ASSERT_EQ(code, 0) << capped;
    EXPECT_TRUE(Contains(capped, "\"substeps\":2,")) << capped;
    for (const char* bad : {"--substeps 0", "--substeps never", "--substeps 2000"}) {
        const test::CliResult r = test::RunCli(std::string("--scene ring --steps 1 --no-render ") + bad);
        EXPECT_EQ(r.exitCode, 2) << bad;
        EXPECT_TRUE(Contains(r.err, "--substeps")) << r.err;
    }
}
