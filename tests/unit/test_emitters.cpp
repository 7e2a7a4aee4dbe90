// SPDX-License-Identifier: MIT
// Emitters (SPEC §2 step 8): fractional carry-over, kill by age with stable compaction, capacity stop,
// templates and spreads, validation; tracer scalars sampled from the grid (SPEC §6).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "test_util.h"

using namespace vorton;

namespace {

// Tracer emitter in a small box, no vortons: the flow is at rest, so only the emitter acts.
std::unique_ptr<Simulation> TracerOnlySim(Settings s = test::BasicSettings(VelocityMethod::DirectVortons)) {
    return test::MakeSim(s, {});
}

EmitterDesc TracerEmitter(float rate, float maxAge = 0.0f) {
    EmitterDesc e;
    e.type = EmitterType::Tracer;
    e.rate = rate;
    e.maxAge = maxAge;
    e.min = {-0.5f, -0.5f, -0.5f};
    e.max = {0.5f, 0.5f, 0.5f};
    return e;
}

}  // namespace

TEST(Emitters, FractionalCarryOverIsExact) {
    // rate 75/s at dt = 0.1 s is 7.5 per step: floor of the running carry gives 7 or 8 per step and exactly
    // 75 after 10 steps (0.1f is slightly above 0.1, so the carry reaches 75 + 1e-6, never 74.99...).
    auto sim = TracerOnlySim();
    ASSERT_TRUE(sim->AddEmitter(TracerEmitter(75.0f)).ok());
    std::size_t before = 0;
    for (int k = 0; k < 10; ++k) {
        ASSERT_TRUE(sim->Step(0.1f).ok());
        const std::size_t n = sim->TracerCount() - before;
        EXPECT_TRUE(n == 7 || n == 8) << "step " << k + 1 << " emitted " << n;
        before = sim->TracerCount();
    }
    EXPECT_EQ(sim->TracerCount(), 75u);

    // rate 7.5/s: 0.75 per step -> 0 or 1 per step, 7 after 10 steps (carry 0.5 left), 75 after 100.
    auto slow = TracerOnlySim();
    ASSERT_TRUE(slow->AddEmitter(TracerEmitter(7.5f)).ok());
    before = 0;
    for (int k = 0; k < 100; ++k) {
        ASSERT_TRUE(slow->Step(0.1f).ok());
        EXPECT_LE(slow->TracerCount() - before, 1u);
        before = slow->TracerCount();
        if (k == 9) {
            EXPECT_EQ(slow->TracerCount(), 7u);
        }
    }
    EXPECT_EQ(slow->TracerCount(), 75u);
}

TEST(Emitters, PositionsInsideTheBoxAndAgesInBirthOrder) {
    auto sim = TracerOnlySim();
    EmitterDesc e = TracerEmitter(3000.0f);
    e.min = {1, 2, 3};
    e.max = {2, 2.5f, 3};  // zero extent in z: a plane
    ASSERT_TRUE(sim->AddEmitter(e).ok());
    ASSERT_TRUE(sim->Step(0.1f).ok());
    ASSERT_TRUE(sim->Step(0.1f).ok());
    ASSERT_EQ(sim->TracerCount(), 600u);
    const Vec3Span p = sim->TracerPositions();
    const Span<const float> age = sim->TracerAges();
    ASSERT_EQ(age.size(), 600u);
    double mean[2] = {0, 0};
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_TRUE(p[i].x >= 1 && p[i].x <= 2 && p[i].y >= 2 && p[i].y <= 2.5f && p[i].z == 3.0f) << i;
        mean[0] += p[i].x / 600.0;
        mean[1] += p[i].y / 600.0;
        // Ids are emission order and births are spread over the step oldest first: ages never increase.
        if (i > 0) {
            EXPECT_LE(age[i], age[i - 1]) << i;
        }
        EXPECT_GT(age[i], 0.0f);
        EXPECT_LE(age[i], 0.2f + 1e-6f);
    }
    // Uniform in the box: the mean of 600 samples is within 4 standard errors (0.29 w / sqrt(600)).
    EXPECT_NEAR(mean[0], 1.5, 4 * 0.289 / std::sqrt(600.0));
    EXPECT_NEAR(mean[1], 2.25, 4 * 0.5 * 0.289 / std::sqrt(600.0));
}

TEST(Emitters, KillByAgeKeepsIdOrder) {
    // dt = 0.125 s (exact in binary), maxAge 1 s: a particle is born with age tau in (0, dt] and removed at
    // the first step end where its age reaches 1 s, i.e. after 7 or 8 further steps (8 unless tau is within
    // round-off of dt).
    auto sim = TracerOnlySim();
    ASSERT_TRUE(sim->AddEmitter(TracerEmitter(40.0f, 1.0f)).ok());  // 5 per step
    std::vector<std::size_t> emittedPerStep;
    std::size_t totalEmitted = 0;
    for (int k = 0; k < 40; ++k) {
        ASSERT_TRUE(sim->Step(0.125f).ok());
        const Span<const float> age = sim->TracerAges();
        ASSERT_EQ(age.size(), sim->TracerCount());
        for (std::size_t i = 0; i < age.size(); ++i) {
            EXPECT_LT(age[i], 1.0f) << "step " << k + 1 << " tracer " << i;
            if (i > 0) {
                EXPECT_LE(age[i], age[i - 1]);  // survivors keep emission order
            }
        }
        emittedPerStep.push_back(5);
        totalEmitted += 5;
        // Alive = emitted in the last 8 steps (7 when the oldest batch died a step early).
        const std::size_t last8 = std::min<std::size_t>(8, emittedPerStep.size()) * 5;
        const std::size_t last7 = std::min<std::size_t>(7, emittedPerStep.size()) * 5;
        EXPECT_LE(sim->TracerCount(), last8) << "step " << k + 1;
        EXPECT_GE(sim->TracerCount(), last7) << "step " << k + 1;
    }
    EXPECT_EQ(totalEmitted, 200u);

    // Vortons die the same way; initial vortons (lifetime 0) never die.
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    auto vs = test::MakeSim(s, test::StandardRing(200));
    const std::size_t initial = vs->VortonCount();
    EmitterDesc e;
    e.type = EmitterType::Vorton;
    e.rate = 80.0f;  // 10 per step
    e.maxAge = 0.5f;
    e.min = {-0.2f, -0.2f, 2.0f};
    e.max = {0.2f, 0.2f, 2.2f};
    e.vorticity = {0, 0, 1};
    e.radius = 0.05f;
    ASSERT_TRUE(vs->AddEmitter(e).ok());
    for (int k = 0; k < 12; ++k) {
        ASSERT_TRUE(vs->Step(0.125f).ok());
        // 0.5 s = 4 steps: alive emitted in the last 3 or 4 steps.
        const std::size_t alive = vs->VortonCount() - initial;
        EXPECT_LE(alive, std::min(k + 1, 4) * 10u) << k;
        EXPECT_GE(alive, std::min(k + 1, 3) * 10u) << k;
        const Span<const float> age = vs->VortonAges();
        for (std::size_t i = 0; i < initial; ++i) ASSERT_FLOAT_EQ(age[i], 0.125f * (k + 1));
    }
    // The first `initial` vortons are still the ring, in order: its radii are untouched.
    const Span<const float> r = vs->VortonRadii();
    EXPECT_NE(r[0], 0.05f);
    EXPECT_EQ(r[vs->VortonCount() - 1], 0.05f);
}

TEST(Emitters, CapacityStopsTheEmitterAndSetsTheFlag) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    s.maxTracers = 50;
    auto sim = TracerOnlySim(s);
    ASSERT_TRUE(sim->AddEmitter(TracerEmitter(100.0f, 0.75f)).ok());  // 10 per step at dt 0.1; live 0.75 s
    int flagged = 0;
    for (int k = 0; k < 30; ++k) {
        const StepStatus st = sim->Step(0.1f);
        ASSERT_TRUE(st.ok()) << st.status.message;  // capacity is not an error
        ASSERT_LE(sim->TracerCount(), 50u);
        // Steps 1-5 fill 50 exactly; from step 6 on the emitter wants 10 with at most ~10 freed by kills.
        if (k < 5) {
            EXPECT_FALSE(st.capacityReached) << k;
        }
        if (k == 5) {
            EXPECT_TRUE(st.capacityReached);
        }
        flagged += st.capacityReached;
    }
    EXPECT_GT(flagged, 5);
    // At capacity each step refills what the kills freed (<= 10 wanted): the count stays near the cap.
    EXPECT_GE(sim->TracerCount(), 40u);

    // Vorton capacity: a full simulation emits nothing and says so.
    Settings v = test::BasicSettings(VelocityMethod::DirectVortons);
    v.maxVortons = 25;
    auto vs = test::MakeSim(v, {});
    EmitterDesc e;
    e.type = EmitterType::Vorton;
    e.rate = 300.0f;
    e.vorticity = {0, 0, 1};
    ASSERT_TRUE(vs->AddEmitter(e).ok());
    const StepStatus a = vs->Step(0.05f);  // 15
    EXPECT_FALSE(a.capacityReached);
    const StepStatus b = vs->Step(0.05f);  // 15 wanted, 10 fit
    EXPECT_TRUE(b.capacityReached);
    EXPECT_TRUE(b.ok());
    EXPECT_EQ(vs->VortonCount(), 25u);
}

TEST(Emitters, VortonTemplatesAndSpreads) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    s.heat = true;
    s.combustion = true;
    auto sim = test::MakeSim(s, {});
    EmitterDesc e;
    e.type = EmitterType::Vorton;
    e.shape = EmitterShape::Ring;
    e.center = {0, 0, 1};
    e.axis = {0, 0, 2};
    e.ringRadius = 0.5f;
    e.ringWidth = 0.1f;
    e.ringHeight = 0.05f;
    e.rate = 2000.0f;
    e.vorticity = {10, 0, 0};  // tangential
    e.vorticitySpread = {1, 0, 0};
    e.radius = 0.03f;
    e.temperature = 500.0f;
    e.temperatureSpread = 20.0f;
    e.fuel = 0.6f;
    e.fuelSpread = 0.1f;
    e.flame = 0.1f;
    e.flameSpread = 0.05f;
    ASSERT_TRUE(sim->AddEmitter(e).ok());
    // One step of 1 ms: the particles barely move, so the templates can be checked at birth. (The
    // physics stages run too; over 1 ms they change these values by far less than the tolerances.)
    ASSERT_TRUE(sim->Step(0.001f).ok());
    ASSERT_EQ(sim->VortonCount(), 2u);
    ASSERT_TRUE(sim->Step(0.05f).ok());
    ASSERT_EQ(sim->VortonCount(), 102u);
    const Vec3Span p = sim->VortonPositions();
    const Vec3Span w = sim->VortonVorticity();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const float rho = std::hypot(p[i].x, p[i].y);
        // 5 mm: the young ring's self-induced motion over 0.05 s is about 1 mm.
        EXPECT_GE(rho, 0.45f - 5e-3f);
        EXPECT_LE(rho, 0.55f + 5e-3f);
        EXPECT_NEAR(p[i].z, 1.0f, 0.025f + 5e-3f);
        // Tangential: omega . (radial) = 0, omega . z = 0, |omega| in [9, 11] (stretching is off).
        EXPECT_NEAR((w[i].x * p[i].x + w[i].y * p[i].y) / rho, 0.0f, 1e-3f);
        EXPECT_NEAR(w[i].z, 0.0f, 1e-4f);
        const float mag = Length(w[i]);
        EXPECT_GE(mag, 9.0f - 1e-3f);
        EXPECT_LE(mag, 11.0f + 1e-3f);
        // Counter-clockwise about +z (the direction MakeRing uses): (x, y) x omega has +z.
        EXPECT_GT(p[i].x * w[i].y - p[i].y * w[i].x, 0.0f);
        EXPECT_FLOAT_EQ(sim->VortonRadii()[i], 0.03f);
    }
}

TEST(Emitters, PulsedEmission) {
    auto sim = TracerOnlySim();
    EmitterDesc e = TracerEmitter(100.0f);
    e.period = 1.0f;
    e.duty = 0.25f;  // on for t mod 1 in [0, 0.25)
    ASSERT_TRUE(sim->AddEmitter(e).ok());
    std::vector<std::size_t> counts;
    for (int k = 0; k < 20; ++k) {
        ASSERT_TRUE(sim->Step(0.1f).ok());
        counts.push_back(sim->TracerCount());
    }
    // Steps starting at t = 0, 0.1, 0.2 (and 1.0, 1.1, 1.2) emit 10 each; the rest emit nothing.
    EXPECT_EQ(counts[2], 30u);
    EXPECT_EQ(counts[9], 30u);
    EXPECT_EQ(counts[12], 60u);
    EXPECT_EQ(counts[19], 60u);
}

TEST(Emitters, RemoveAndValidation) {
    auto sim = TracerOnlySim();
    EmitterHandle h;
    ASSERT_TRUE(sim->AddEmitter(TracerEmitter(100.0f), &h).ok());
    ASSERT_TRUE(h.valid());
    EXPECT_EQ(sim->EmitterCount(), 1u);
    ASSERT_TRUE(sim->Step(0.1f).ok());
    EXPECT_EQ(sim->TracerCount(), 10u);
    ASSERT_TRUE(sim->RemoveEmitter(h).ok());
    EXPECT_EQ(sim->EmitterCount(), 0u);
    ASSERT_TRUE(sim->Step(0.1f).ok());
    EXPECT_EQ(sim->TracerCount(), 10u);  // emitted tracers stay
    const Status again = sim->RemoveEmitter(h);
    EXPECT_EQ(again.code, StatusCode::InvalidArgument);
    EXPECT_NE(again.message.find("no such emitter"), std::string::npos) << again.message;

    struct Case {
        const char* field;
        void (*mutate)(EmitterDesc&);
    };
    const Case cases[] = {
        {"emitter.rate", [](EmitterDesc& d) { d.rate = -1; }},
        {"emitter.rate", [](EmitterDesc& d) { d.rate = NAN; }},
        {"emitter.maxAge", [](EmitterDesc& d) { d.maxAge = -2; }},
        {"emitter.duty", [](EmitterDesc& d) { d.duty = 0; }},
        {"emitter.max[1]", [](EmitterDesc& d) { d.max.y = -1; }},
        {"emitter.radius", [](EmitterDesc& d) { d.radius = 0; }},
        {"emitter.fuel", [](EmitterDesc& d) { d.fuel = 0.95f, d.fuelSpread = 0.1f; }},
        {"emitter.flame", [](EmitterDesc& d) { d.fuel = 0.6f, d.flame = 0.5f; }},
        {"emitter.temperatureSpread", [](EmitterDesc& d) { d.temperature = 300, d.temperatureSpread = 400; }},
        {"emitter.velocitySpread[2]", [](EmitterDesc& d) { d.velocitySpread.z = -1; }},
        {"emitter.ringWidth",
         [](EmitterDesc& d) { d.shape = EmitterShape::Ring, d.ringWidth = 2 * d.ringRadius; }},
    };
    for (const Case& c : cases) {
        EmitterDesc d;
        c.mutate(d);
        const Status st = sim->AddEmitter(d);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << c.field;
        EXPECT_EQ(st.message.rfind(c.field, 0), 0u) << "expected '" << c.field << "', got: " << st.message;
    }
    EXPECT_EQ(sim->EmitterCount(), 0u);  // rejected emitters are not added
}

TEST(TracerScalars, OnlyWhenTheChannelsExist) {
    auto plain = test::MakeSim(test::BasicSettings(VelocityMethod::DirectVortons), test::StandardRing(500),
                               {{0, 0, 0}, {1, 0, 0}});
    ASSERT_TRUE(plain->Step(0.05f).ok());
    const TracerScalarSpans none = plain->TracerScalars();
    EXPECT_TRUE(none.temperature.empty() && none.fuel.empty() && none.flame.empty() && none.smoke.empty());
    EXPECT_TRUE(plain->TracerAges().empty());  // no emitter: no age channels

    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    s.heat = true;
    auto heat = test::MakeSim(s, test::StandardRing(500), {{0, 0, 0}, {1, 0, 0}});
    EXPECT_EQ(heat->TracerScalars().temperature.size(), 2u);  // ambient until the first step
    EXPECT_EQ(heat->TracerScalars().temperature[0], 300.0f);
    ASSERT_TRUE(heat->Step(0.05f).ok());
    EXPECT_EQ(heat->TracerScalars().temperature.size(), 2u);
    EXPECT_TRUE(heat->TracerScalars().fuel.empty());
}

TEST(TracerScalars, SampleTheVortonFields) {
    // A uniform block of vortons at T = 400 K filling [-0.5, 0.5]^3 (lattice, V = spacing^3, so the volume
    // fraction is 1 inside): interior tracers read 400 K; tracers far outside read ambient exactly.
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    s.heat = true;
    s.combustion = true;
    s.combustionConstants.combustionRate = 0.0f;  // keep fuel/flame fixed: only the sampling is tested
    s.combustionConstants.smokeRate = 0.0f;
    s.diffusivity = 0.0f;
    std::vector<VortonDesc> block;
    const int n = 12;
    const float h = 1.0f / n;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                VortonDesc v;
                v.position = {-0.5f + (i + 0.5f) * h, -0.5f + (j + 0.5f) * h, -0.5f + (k + 0.5f) * h};
                v.radius = h * 0.6203505f;  // (3/4pi)^(1/3) h: V = h^3
                v.temperature = 400.0f;
                v.fuel = 0.5f;
                v.flame = 0.2f;
                block.push_back(v);
            }
    auto sim =
        test::MakeSim(s, block, {{0, 0, 0}, {0.1f, -0.2f, 0.15f}, {3, 0, 0}, {0, 0, -5}, {0.5f, 0.5f, 0.5f}});
    ASSERT_TRUE(sim->Step(0.01f).ok());
    const TracerScalarSpans t = sim->TracerScalars();
    ASSERT_EQ(t.temperature.size(), 5u);
    ASSERT_EQ(t.smoke.size(), 5u);
    for (int i = 0; i < 2; ++i) {
        std::printf("interior tracer %d: T %.6g fuel %.6g flame %.6g smoke %.6g\n", i, t.temperature[i],
                    t.fuel[i], t.flame[i], t.smoke[i]);
        // Interior: the volume-weighted mean; 0.5 % covers splat aliasing of the lattice on the fitted grid
        // (a normalisation by the full cell volume read 374 K at the centre).
        EXPECT_NEAR(t.temperature[i], 400.0f, 0.5f) << i;
        EXPECT_NEAR(t.fuel[i], 0.5f, 0.0025f) << i;
        EXPECT_NEAR(t.flame[i], 0.2f, 0.001f) << i;
        EXPECT_NEAR(t.smoke[i], 0.3f, 0.0015f) << i;
    }
    for (int i = 2; i < 4; ++i) {
        EXPECT_EQ(t.temperature[i], 300.0f) << i;
        EXPECT_EQ(t.fuel[i], 0.0f);
        EXPECT_EQ(t.smoke[i], 0.0f);
    }
    // At the corner the block fills only part of the neighbouring cells: between ambient and the block.
    EXPECT_GT(t.temperature[4], 300.0f);
    EXPECT_LT(t.temperature[4], 400.0f);
    EXPECT_LE(t.fuel[4] + t.flame[4] + t.smoke[4], 1.0f + 1e-6f);
}
