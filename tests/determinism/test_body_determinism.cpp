// SPDX-License-Identifier: MIT
// Determinism with bodies (issue 5, SPEC §12): the body stage's parallel loops write only their own
// particles and its sums (impulse, angular impulse, heat, the implicit-coupling matrix, the buoyancy
// density) are recursive-halving reductions, so every thread count gives the same bits after every step.
// Scenes: the spinning projectile plus a dynamic rotated box, a kinematic sphere driven by the host and a
// fixed spinning sphere (every mode and both shapes at once); the hot ball (heat exchange, buoyancy);
// flow past a ball (emitters feeding the boundary layer).
#include <gtest/gtest.h>

#include <cinttypes>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

struct Run {
    std::unique_ptr<Simulation> sim;
    std::vector<BodyHandle> kinematic;
};

Run Make(const std::string& name, int threads, long vortons, long tracers) {
    Run run;
    io::Scene scene;
    Status st = io::LoadScene(name, &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    scene.settings.threads = threads;
    run.sim = io::CreateSimulation(scene, vortons, tracers, &st);
    EXPECT_TRUE(run.sim) << st.message;
    if (name == "projectile-spiral") {
        BodyDesc box;
        box.shape = BodyShape::Box;
        box.position = {0.6f, 0.3f, -0.2f};
        box.halfExtents = {0.15f, 0.25f, 0.1f};
        box.orientation = Quat{0.9f, 0.2f, -0.3f, 0.1f};
        box.mass = 0.05f;
        box.velocity = {-1, 0, 0.5f};
        box.angularVelocity = {3, -2, 1};
        EXPECT_TRUE(run.sim->AddBody(box).ok());
        BodyDesc kin;
        kin.mode = BodyMode::Kinematic;
        kin.position = {0, -0.8f, 0};
        kin.radius = 0.15f;
        BodyHandle h;
        EXPECT_TRUE(run.sim->AddBody(kin, &h).ok());
        run.kinematic.push_back(h);
        BodyDesc fixed;
        fixed.mode = BodyMode::Fixed;
        fixed.position = {0, 0.8f, 0.3f};
        fixed.radius = 0.2f;
        fixed.angularVelocity = {0, 0, -15};
        EXPECT_TRUE(run.sim->AddBody(fixed).ok());
    }
    return run;
}

// The host drives the kinematic sphere along a circle (the same calls in every run).
void Drive(Run& run, int step) {
    for (BodyHandle h : run.kinematic) {
        BodyState s;
        run.sim->GetBodyState(h, &s);
        const float a = 0.2f * float(step);
        s.velocity = {2.0f * std::cos(a), 0.0f, 2.0f * std::sin(a)};
        ASSERT_TRUE(run.sim->SetBodyState(h, s).ok());
    }
}

bool SameBodies(const Simulation& a, const Simulation& b, std::string* where) {
    const Span<const BodyInfo> x = a.Bodies(), y = b.Bodies();
    if (x.size() != y.size()) {
        *where = "body count";
        return false;
    }
    for (std::size_t i = 0; i < x.size(); ++i) {
        const BodyDesc &p = x[i].desc, &q = y[i].desc;
        const float u[] = {p.position.x,          p.position.y,          p.position.z,
                           p.velocity.x,          p.velocity.y,          p.velocity.z,
                           p.angularVelocity.x,   p.angularVelocity.y,   p.angularVelocity.z,
                           p.orientation.w,       p.orientation.x,       p.temperature,
                           x[i].impulse.linear.x, x[i].impulse.angular.y};
        const float v[] = {q.position.x,          q.position.y,          q.position.z,
                           q.velocity.x,          q.velocity.y,          q.velocity.z,
                           q.angularVelocity.x,   q.angularVelocity.y,   q.angularVelocity.z,
                           q.orientation.w,       q.orientation.x,       q.temperature,
                           y[i].impulse.linear.x, y[i].impulse.angular.y};
        if (std::memcmp(u, v, sizeof u) != 0) {
            *where = "body #" + std::to_string(x[i].handle.id) + " state";
            return false;
        }
    }
    return true;
}

void SweepThreads(const std::string& name, int steps, long vortons, long tracers) {
    SCOPED_TRACE(name);
    Run ref = Make(name, 1, vortons, tracers);
    ASSERT_TRUE(ref.sim);
    std::vector<Run> runs;
    for (int t : {2, 3, 4, 8, 16}) runs.push_back(Make(name, t, vortons, tracers));
    runs.push_back(Make(name, 2, vortons, tracers));  // a repeat of the same thread count
    io::Scene scene;
    io::LoadScene(name, &scene);
    std::uint32_t contacts = 0;
    for (int k = 0; k < steps; ++k) {
        Drive(ref, k);
        ASSERT_TRUE(ref.sim->Step(scene.dt).ok());
        for (const BodyInfo& b : ref.sim->Bodies())
            contacts += b.impulse.vortonContacts + b.impulse.tracerContacts;
        for (std::size_t r = 0; r < runs.size(); ++r) {
            Drive(runs[r], k);
            ASSERT_TRUE(runs[r].sim->Step(scene.dt).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref.sim, *runs[r].sim, &where) &&
                        SameBodies(*ref.sim, *runs[r].sim, &where))
                << "run " << r << " differs at step " << k + 1 << ": " << where << " (hash " << std::hex
                << ref.sim->StateHash() << " vs " << runs[r].sim->StateHash() << ")";
        }
    }
    EXPECT_GT(contacts, 100u);  // the bodies really interacted
    std::printf("state-hash %s after %d steps: %016" PRIx64 "\n", name.c_str(), steps, ref.sim->StateHash());
}

}  // namespace

TEST(BodyDeterminism, AllModesAndShapesEveryStepAnyThreadCount) {
    SweepThreads("projectile-spiral", 40, 1500, 8000);
}

TEST(BodyDeterminism, HeatExchangeAndBuoyancy) {
    SweepThreads("hot-ball", 25, 1500, 5000);
}

TEST(BodyDeterminism, FlowPastBallWithEmitters) {
    SweepThreads("flow-past-ball", 60, -1, -1);
}
