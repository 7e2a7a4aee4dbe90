// SPDX-License-Identifier: MIT
// Hard cases with bodies, capacities and many tracers (issue 7): a body enclosing all vortons, a body
// moving at 100 m/s, emitters at capacity (no reallocation), 1M tracers. Each runs >= 500 steps with
// adaptive sub-stepping, checks every step for a finite state (and energy <= 2x initial where the scene
// does not inject energy; hardcase.h), and asserts its own property.
#include "hardcase.h"

using namespace vorton;

namespace {

// Smallest distance of a vorton centre from the sphere's centre.
double MinDistance(const Simulation& sim, Vec3 c) {
    const Vec3Span p = sim.VortonPositions();
    double m = 1e30;
    for (std::size_t i = 0; i < p.size(); ++i) m = std::min(m, double(Length(p[i] - c)));
    return m;
}

}  // namespace

TEST(HardBodies, BodyEnclosingAllVortons) {
    // A fixed sphere of radius 2 around a ring of radius 1: every vorton starts inside. The body stage moves
    // particles out to one radius beyond the surface (src/bodies/vorton_boundary.cpp), so after every step
    // no vorton centre may lie inside, and the state must stay finite and the energy bounded.
    auto sim = test::MakeSim(hard::Robust(), test::StandardRing(500));
    BodyDesc ball;
    ball.mode = BodyMode::Fixed;
    ball.radius = 2.0f;
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(ball, &h).ok());
    double minDist = 1e30;
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, false, [&](int k) {
        const double d = MinDistance(*sim, ball.position);
        minDist = std::min(minDist, d);
        ASSERT_GE(d, ball.radius) << "a vorton is inside the body after step " << k;
    });
    BodyImpulse imp;
    ASSERT_TRUE(sim->GetBodyImpulse(h, &imp).ok());
    hard::Report("body-enclosing-all", o, hard::Kv("min_distance_over_radius", minDist / ball.radius));
}

TEST(HardBodies, BodyMovingAt100MetresPerSecond) {
    // A kinematic ball driven by the host at 100 m/s back and forth through a ring (3.3 m per 1/30 s step,
    // ~20 cells: sub-stepping splits each step so the surface crosses <= 2 cells per sub-step). The body
    // injects energy, so instead of the energy bound: finite, no vorton inside the ball after any step, and
    // induced speeds within 10x the body's speed (measured peak in the report).
    auto sim = test::MakeSim(hard::Robust(), test::StandardRing(500));
    BodyDesc ball;
    ball.mode = BodyMode::Kinematic;
    ball.radius = 0.3f;
    ball.position = {-3.0f, 0.0f, 0.0f};
    ball.velocity = {100.0f, 0.0f, 0.0f};
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(ball, &h).ok());
    BodyState state;
    state.position = ball.position;
    state.velocity = ball.velocity;
    state.temperature = 300.0f;
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, true, [&](int k) {
        BodyState now;
        ASSERT_TRUE(sim->GetBodyState(h, &now).ok());
        ASSERT_GE(MinDistance(*sim, now.position), ball.radius) << "step " << k;
        // The host's drive: reverse at |x| > 3 m.
        state.position = now.position;
        if (now.position.x > 3.0f) state.velocity.x = -100.0f;
        if (now.position.x < -3.0f) state.velocity.x = 100.0f;
        ASSERT_TRUE(sim->SetBodyState(h, state).ok());
    });
    EXPECT_GE(o.maxSubsteps, 8);          // 100 m/s * (1/30) s / (2 cells of ~0.2 m) ~ 8-11 sub-steps
    EXPECT_LT(o.maxSpeed, 10 * 100.0);  // bounded by the driving speed
    hard::Report("body-100mps", o, hard::Kv("max_speed_over_body_speed", o.maxSpeed / 100.0));
}

TEST(HardCapacity, EmittersAtCapacityNeverReallocate) {
    // Fixed capacities are reserved by Create, so no per-particle array moves: every span's data pointer is
    // the same after every step, while emitters fill the simulation, stop at the capacity (reported by
    // StepStatus::capacityReached) and resume as particles die of age. Emitters inject energy.
    Settings s = hard::Robust();
    s.maxVortons = 400;
    s.maxTracers = 4000;
    auto sim = test::MakeSim(s, test::StandardRing(200));
    EmitterDesc jet;
    jet.type = EmitterType::Vorton;
    jet.rate = 600.0f;  // 900 alive at steady state with maxAge 1.5 s: far above the capacity
    jet.maxAge = 1.5f;
    jet.shape = EmitterShape::Ring;
    jet.center = {0.0f, 0.0f, -0.5f};
    jet.ringRadius = 0.4f;
    jet.ringWidth = 0.1f;
    jet.vorticity = {4.0f, 0.0f, 0.0f};  // tangential: a train of rings
    jet.velocity = {0.0f, 0.0f, 0.5f};
    jet.radius = 0.06f;
    EmitterDesc smoke;
    smoke.type = EmitterType::Tracer;
    smoke.rate = 8000.0f;
    smoke.maxAge = 1.0f;
    smoke.min = {-0.5f, -0.5f, -0.6f};
    smoke.max = {0.5f, 0.5f, -0.4f};
    ASSERT_TRUE(sim->AddEmitter(jet).ok());
    ASSERT_TRUE(sim->AddEmitter(smoke).ok());
    const void* ptrs[] = {sim->VortonPositions().x.data(), sim->VortonPositions().z.data(),
                          sim->VortonVorticity().y.data(), sim->VortonVelocities().x.data(),
                          sim->VortonRadii().data(),       sim->VortonAges().data(),
                          sim->TracerPositions().x.data(), sim->TracerVelocities().z.data(),
                          sim->TracerAges().data()};
    std::size_t maxV = 0, maxT = 0;
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, true, [&](int k) {
        maxV = std::max(maxV, sim->VortonCount());
        maxT = std::max(maxT, sim->TracerCount());
        const void* now[] = {sim->VortonPositions().x.data(), sim->VortonPositions().z.data(),
                             sim->VortonVorticity().y.data(), sim->VortonVelocities().x.data(),
                             sim->VortonRadii().data(),       sim->VortonAges().data(),
                             sim->TracerPositions().x.data(), sim->TracerVelocities().z.data(),
                             sim->TracerAges().data()};
        for (std::size_t i = 0; i < sizeof ptrs / sizeof ptrs[0]; ++i) ASSERT_EQ(now[i], ptrs[i]) << "span " << i << " step " << k;
    });
    EXPECT_EQ(maxV, 400u);
    EXPECT_EQ(maxT, 4000u);
    EXPECT_GT(o.capacitySteps, 100);  // full most of the time
    EXPECT_LT(o.capacitySteps, hard::kMinSteps);  // and free again now and then (kills by age)
    EXPECT_LT(o.maxSpeed, 50.0);
    hard::Report("emitters-at-capacity", o, "max_vortons=400 max_tracers=4000 reallocations=0");
}

TEST(HardTracers, OneMillionTracers) {
    // 1M tracers in a box around a 300-vorton ring: the grid covers them, the tracers sample its velocity
    // (those outside are summed directly). Checked: all finite, none lost, and sampled tracers agree with the
    // direct (mollified) Biot-Savart sum at their positions within 20 % of the peak speed: the ~300 cells
    // of the grid over the 3 x 3 x 1 m box are 0.3 m, wider than the 0.2 m core, and trilinear
    // interpolation misses 11 % near the core (measured); a wrong field would miss ~100 %.
    std::vector<Vec3> t;
    t.reserve(1000000);
    for (int i = 0; i < 1000000; ++i) {
        const float a = float(i % 1000) / 1000.0f, b = float((i / 1000) % 100) / 100.0f, c = float(i / 100000) / 10.0f;
        t.push_back({-1.5f + 3.0f * a, -1.5f + 3.0f * b, -0.5f + 1.0f * c});
    }
    auto sim = test::MakeSim(hard::Robust(), test::StandardRing(300), t);
    double worst = 0;
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, false, [&](int k) {
        ASSERT_EQ(sim->TracerCount(), 1000000u);
        if (k % 100 != 0) return;
        // The velocity a tracer moved with this step was sampled at its previous position: compare at a
        // fresh sample instead, the next step's (the state is unchanged in between).
        std::vector<Vec3> pts, direct(64);
        const Vec3Span p = sim->TracerPositions();
        for (std::size_t i = 0; i < 64; ++i) pts.push_back(p[(i * 15607) % p.size()]);
        sim->SampleVelocity(pts.data(), pts.size(), direct.data());
        const StepStatus st = sim->Step(1.0f / 30);
        ASSERT_TRUE(st.ok());
        const Vec3Span u = sim->TracerVelocities();
        double peak = 0;
        for (std::size_t i = 0; i < u.size(); i += 97) peak = std::max(peak, double(Length(u[i])));
        for (std::size_t i = 0; i < 64; ++i) {
            const std::size_t id = (i * 15607) % p.size();
            worst = std::max(worst, double(Length(u[id] - direct[i])) / peak);
        }
    });
    EXPECT_LT(worst, 0.2);
    hard::Report("tracers-1M", o, hard::Kv("worst_sampled_error_over_peak", worst));
}
