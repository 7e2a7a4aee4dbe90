// SPDX-License-Identifier: MIT
// Issue 8: no allocation inside a step after warm-up. This executable replaces the global operator new to
// count allocations (from any thread) while a warmed-up simulation steps: tree-grid with tracers,
// stretching and PSE; the Poisson path (splat, multigrid, free-space boundary); and fire with two dynamic
// bodies (tracer scalars, body flows, contacts). The warm-up lets the scratch buffers reach the sizes the
// scene needs (contact lists grow while the ring moves into the bodies; the remeshed population grows to
// its cap, remeshGrowth x the first count, in about 100 steps); after it the count must be 0. Measured
// with the defaults: 61 allocations in 10 steps after a 10-step warm-up, 17 after 50, 0 after 150 (fire
// with bodies: 13 after 60, 0 after 150).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "vorton/vorton.h"

namespace {
std::atomic<long> gAllocations{0};
std::atomic<bool> gCounting{false};
}  // namespace

void* operator new(std::size_t n) {
    if (gCounting.load(std::memory_order_relaxed)) gAllocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace vorton {
namespace {

long AllocationsInSteps(const Settings& s, bool fire, int warm, int steps) {
    RingDesc ring;
    ring.count = 1000;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeRing(ring, s.ambientTemperature, &v).ok());
    if (fire)
        for (auto& d : v) {
            d.fuel = 0.5f;
            d.temperature = 600.0f;
        }
    std::vector<Vec3> t;
    EXPECT_TRUE(MakeTracerBox({-1.5f, -1.5f, -0.5f}, {1.5f, 1.5f, 0.5f}, 20000, &t).ok());
    Status st;
    auto sim = Simulation::Create(s, &st);
    EXPECT_TRUE(sim) << st.message;
    if (!sim) return -1;
    EXPECT_TRUE(sim->AddVortons(v).ok());
    EXPECT_TRUE(sim->AddTracers(t).ok());
    if (fire)
        for (float x : {-0.6f, 0.6f}) {
            BodyDesc b;
            b.position = {x, 0.0f, 0.5f};
            b.radius = 0.2f;
            b.mass = 0.05f;
            EXPECT_TRUE(sim->AddBody(b).ok());
        }
    for (int k = 0; k < warm; ++k) EXPECT_TRUE(sim->Step(1.0f / 30).ok());
    gAllocations = 0;
    gCounting = true;
    for (int k = 0; k < steps; ++k) sim->Step(1.0f / 30);
    gCounting = false;
    return gAllocations.load();
}

constexpr int kWarm = 150;  // steps (5 s): the population has reached the remesh's growth cap

Settings Base() {
    Settings s;
    s.threads = 2;
    s.viscosity = 0.01f;
    s.stretching = true;
    s.mollify = 2.0f;
    return s;
}

TEST(NoAllocation, WarmTreeGridStepWithTracers) {
    EXPECT_EQ(AllocationsInSteps(Base(), false, kWarm, 10), 0);
}

TEST(NoAllocation, WarmPoissonStep) {
    Settings s = Base();
    s.velocityMethod = VelocityMethod::Poisson;
    s.poissonBoundary = PoissonBoundary::FreeSpace;
    EXPECT_EQ(AllocationsInSteps(s, false, kWarm, 10), 0);
}

TEST(NoAllocation, WarmFireStepWithTwoBodies) {
    Settings s = Base();
    s.heat = true;
    s.buoyancy = true;
    s.combustion = true;
    EXPECT_EQ(AllocationsInSteps(s, true, kWarm, 10), 0);
}

}  // namespace
}  // namespace vorton
