// SPDX-License-Identifier: MIT
// Emission, kill by age, the capacity stop and the tracer scalars give bit-identical state after every
// step for thread counts 1, 2, 3, 4, 8, 16 (and a repeat): every random number is a pure function of
// (seed, step, emission index), emission chunks are fixed-size, and the scalar splat runs in even/odd
// z-slab phases.
#include <gtest/gtest.h>

#include <cstring>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

bool SameFloats(Span<const float> a, Span<const float> b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// > 512 tracers emitted per step (several emission chunks), vortons with every template and spread, kills
// every step once warm, and a tracer cap that is hit from step ~10 on.
std::unique_ptr<Simulation> EmitterScene(int threads) {
    Settings s = test::BasicSettings(VelocityMethod::DirectGrid, threads);
    s.heat = true;
    s.combustion = true;  // all four tracer scalar channels
    s.diffusivity = 0.0f;
    s.maxTracers = 12000;
    auto sim = test::MakeSim(s, test::StandardRing(1000), {});
    std::vector<Vec3> box;
    EXPECT_TRUE(MakeTracerBox({-1.2f, -1.2f, -0.3f}, {1.2f, 1.2f, 0.3f}, 3000, &box).ok());
    EXPECT_TRUE(sim->AddTracers(box).ok());

    EmitterDesc v;
    v.type = EmitterType::Vorton;
    v.shape = EmitterShape::Ring;
    v.center = {0, 0, -0.5f};
    v.ringRadius = 0.6f;
    v.ringWidth = 0.2f;
    v.ringHeight = 0.1f;
    v.rate = 900.0f;  // 30 per step
    v.maxAge = 0.5f;
    v.vorticity = {8, 0, 1};
    v.vorticitySpread = {2, 1, 1};
    v.velocity = {0, 0, 0.5f};
    v.velocitySpread = {0.1f, 0.1f, 0.1f};
    v.radius = 0.05f;
    v.temperature = 500.0f;
    v.temperatureSpread = 50.0f;
    v.fuel = 0.7f;
    v.fuelSpread = 0.2f;
    v.flame = 0.05f;
    v.flameSpread = 0.05f;
    v.seed = 11;
    EmitterDesc t;
    t.type = EmitterType::Tracer;
    t.min = {-0.8f, -0.8f, -0.7f};
    t.max = {0.8f, 0.8f, -0.3f};
    t.rate = 31000.0f;  // 1033.3 per step: three chunks, and a fractional carry
    t.maxAge = 0.4f;
    t.velocity = {0, 0, 1};
    t.velocitySpread = {0.3f, 0.3f, 0.3f};
    t.seed = 12;
    EmitterDesc p = t;
    p.shape = EmitterShape::Ring;
    p.center = {0, 0, 0.5f};
    p.ringRadius = 0.4f;
    p.ringWidth = 0.3f;
    p.rate = 6000.0f;
    p.period = 0.3f;
    p.duty = 0.5f;
    p.maxAge = 0.0f;  // these live forever and fill the cap
    p.seed = 13;
    EXPECT_TRUE(sim->AddEmitter(v).ok());
    EXPECT_TRUE(sim->AddEmitter(t).ok());
    EXPECT_TRUE(sim->AddEmitter(p).ok());
    return sim;
}

}  // namespace

TEST(EmitterDeterminism, EveryStepAllThreadCounts) {
    auto ref = EmitterScene(1);
    std::vector<std::unique_ptr<Simulation>> others;
    std::vector<int> threads = {1, 2, 3, 4, 8, 16};
    for (int t : threads) others.push_back(EmitterScene(t));
    int capped = 0;
    std::size_t maxVortons = 0;
    const std::size_t ring = ref->VortonCount();
    for (int k = 0; k < 30; ++k) {
        const StepStatus rs = ref->Step(1.0f / 30);
        ASSERT_TRUE(rs.ok()) << rs.status.message;
        capped += rs.capacityReached;
        maxVortons = std::max(maxVortons, ref->VortonCount());
        for (std::size_t o = 0; o < others.size(); ++o) {
            const StepStatus os = others[o]->Step(1.0f / 30);
            ASSERT_TRUE(os.ok()) << os.status.message;
            ASSERT_EQ(rs.capacityReached, os.capacityReached)
                << "threads " << threads[o] << " step " << k + 1;
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << "threads " << threads[o] << " step " << k + 1 << ": " << where << " hash " << std::hex
                << ref->StateHash() << " vs " << others[o]->StateHash();
            const TracerScalarSpans a = ref->TracerScalars(), b = others[o]->TracerScalars();
            ASSERT_TRUE(SameFloats(a.temperature, b.temperature) && SameFloats(a.fuel, b.fuel) &&
                        SameFloats(a.flame, b.flame) && SameFloats(a.smoke, b.smoke))
                << "tracer scalars, threads " << threads[o] << " step " << k + 1;
            ASSERT_TRUE(SameFloats(ref->TracerAges(), others[o]->TracerAges()));
            ASSERT_TRUE(SameFloats(ref->VortonAges(), others[o]->VortonAges()));
        }
    }
    // The scenario really exercised what it claims: kills (emitted vortons live 15 steps, so at most 15 * 30
    // of them are alive), the tracer cap, and hot tracers (sampled near the emitted 450-550 K vortons).
    EXPECT_LE(ref->VortonCount(), ring + 15u * 30u);
    EXPECT_GT(maxVortons, ring + 13u * 30u);
    EXPECT_GT(capped, 5);
    EXPECT_EQ(ref->TracerCount(), 12000u);
    float tmax = 0;
    for (float x : ref->TracerScalars().temperature) tmax = std::max(tmax, x);
    EXPECT_GT(tmax, 350.0f);
    std::printf(
        "emitter scene final hash %016llx, %zu vortons, %zu tracers, capped %d steps, max tracer T %.1f K\n",
        (unsigned long long)ref->StateHash(), ref->VortonCount(), ref->TracerCount(), capped, tmax);
}

TEST(EmitterDeterminism, FlameSceneAllThreadCounts) {
    // The built-in large flame end to end (all physics stages of the scene plus emitters and scalars).
    auto make = [](int threads) {
        io::Scene scene;
        const Status st = io::LoadScene("large-flame", &scene);
        EXPECT_TRUE(st.ok()) << st.message;
        scene.settings.threads = threads;
        Status cs;
        auto sim = io::CreateSimulation(scene, -1, -1, &cs);
        EXPECT_TRUE(sim) << cs.message;
        return sim;
    };
    auto ref = make(1);
    std::vector<std::unique_ptr<Simulation>> others;
    for (int t : {2, 3, 4, 8, 16}) others.push_back(make(t));
    for (int k = 0; k < 20; ++k) {
        ASSERT_TRUE(ref->Step(1.0f / 30).ok());
        for (std::size_t o = 0; o < others.size(); ++o) {
            ASSERT_TRUE(others[o]->Step(1.0f / 30).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << "run " << o << " step " << k + 1 << ": " << where;
        }
    }
    EXPECT_GT(ref->VortonCount(), 300u);  // 600/s for 2/3 s
}
