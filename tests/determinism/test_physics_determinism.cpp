// SPDX-License-Identifier: MIT
// Determinism of the physics stages (SPEC §5, §12): stretching (analytic and grid Jacobian), baroclinic,
// combustion and PSE of vorticity and heat give bit-identical states after every step for thread counts
// 1, 2, 3, 4, 8, 16. PSE runs on >= 16k vortons so that many tasks share the cells of the partition.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "simulation/simulation_impl.h"
#include "physics/pse.h"
#include "test_util.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

const int kThreads[] = {1, 2, 3, 4, 8, 16};

bool SameFloats(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
}

// A hot, burning, buoyant blob with noise: every stage active.
std::vector<VortonDesc> FireBlob(int count, float t0) {
    GaussianBlobDesc d;
    d.radius = 0.5f;
    d.count = count;
    d.vorticity = {0.5f, -1.0f, 2.0f};
    d.temperatureExcess = 200.0f;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeGaussianBlob(d, t0, &v).ok());
    NoiseBoxDesc n;
    n.min = {-1.5f, -1.5f, -1.5f};
    n.max = {1.5f, 1.5f, 1.5f};
    n.count = count / 4;
    n.magnitude = 1.0f;
    n.seed = 3;
    EXPECT_TRUE(MakeNoiseBox(n, &v).ok());
    for (std::size_t i = 0; i < v.size(); ++i) {
        v[i].fuel = 0.3f + 0.4f * float(i % 7) / 7.0f;
        v[i].flame = 0.05f;
        if (v[i].temperature == 0.0f) v[i].temperature = t0 + float(i % 13);
    }
    return v;
}

Settings AllOn(VelocityMethod m, int threads) {
    Settings s = test::BasicSettings(m, threads);
    s.stretching = true;
    s.viscosity = 0.02f;
    s.heat = true;
    s.diffusivity = 0.01f;
    s.buoyancy = true;
    s.combustion = true;
    return s;
}

void SweepFullSteps(VelocityMethod m, int count, int steps) {
    const auto v = FireBlob(count, 300.0f);
    auto ref = test::MakeSim(AllOn(m, 1), v);
    std::vector<std::unique_ptr<Simulation>> others;
    for (int t : kThreads) others.push_back(test::MakeSim(AllOn(m, t), v));
    for (int k = 0; k < steps; ++k) {
        ASSERT_TRUE(ref->Step(1.0f / 30.0f).ok());
        for (std::size_t o = 0; o < others.size(); ++o) {
            ASSERT_TRUE(others[o]->Step(1.0f / 30.0f).ok());
            std::string where;
            ASSERT_TRUE(test::SameState(*ref, *others[o], &where))
                << ToString(m) << " threads " << kThreads[o] << " step " << k + 1 << ": " << where;
            const Simulation::Impl& a = ref->GetImpl();
            const Simulation::Impl& b = others[o]->GetImpl();
            ASSERT_TRUE(SameFloats(a.vortons.temperature, b.vortons.temperature)) << "temperature, threads " << kThreads[o];
            ASSERT_TRUE(SameFloats(a.vortons.fuel, b.vortons.fuel)) << "fuel, threads " << kThreads[o];
            ASSERT_TRUE(SameFloats(a.vortons.flame, b.vortons.flame)) << "flame, threads " << kThreads[o];
        }
    }
    std::printf("%s all physics: %zu vortons, final hash %016llx\n", ToString(m), ref->VortonCount(),
                (unsigned long long)ref->StateHash());
}

}  // namespace

// Whole steps with every stage on; direct-vortons exercises the analytic stretching kernel, tree-grid
// the grid Jacobian and the density grid.
TEST(PhysicsDeterminism, AllStagesDirectVortonsEveryStep) { SweepFullSteps(VelocityMethod::DirectVortons, 2000, 4); }
TEST(PhysicsDeterminism, AllStagesTreeGridEveryStep) { SweepFullSteps(VelocityMethod::TreeGrid, 3000, 4); }

// PSE alone at >= 16k vortons (vorticity and heat), compared after every pass. The blob lattice is
// jittered by up to +-0.3 spacing (a fixed hash of the index) so the partition cells hold uneven counts.
TEST(PhysicsDeterminism, PseAtSixteenThousandVortons) {
    GaussianBlobDesc d;
    d.radius = 0.5f;
    d.count = 17000;
    d.vorticity = {0.5f, -1.0f, 2.0f};
    d.temperatureExcess = 200.0f;
    std::vector<VortonDesc> v;
    ASSERT_TRUE(MakeGaussianBlob(d, 300.0f, &v).ok());
    ASSERT_GE(v.size(), 16000u);
    const float h = v[0].radius * 1.612f;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const std::uint32_t k = std::uint32_t(i) * 2654435761u;
        v[i].position.x += h * 0.3f * (float((k >> 8) & 255) / 127.5f - 1.0f);
        v[i].position.y += h * 0.3f * (float((k >> 16) & 255) / 127.5f - 1.0f);
        v[i].position.z += h * 0.3f * (float((k >> 24) & 255) / 127.5f - 1.0f);
    }
    std::vector<std::unique_ptr<Simulation>> sims;
    for (int t : kThreads) sims.push_back(test::MakeSim(AllOn(VelocityMethod::TreeGrid, t), v));
    for (int pass = 0; pass < 3; ++pass) {
        for (auto& sim : sims) {
            Simulation::Impl& impl = sim->GetImpl();
            impl.arena->execute([&] {
                DiffuseVorticity(impl.settings, impl.vortons, impl.physics, 1.0f / 30.0f);
                DiffuseHeat(impl.settings, impl.vortons, impl.physics, 1.0f / 30.0f, true);
            });
        }
        const Simulation::Impl& a = sims[0]->GetImpl();
        ASSERT_GT(a.physics.pse.cellKey.size(), 64u);  // many cells: tasks really share the partition
        for (std::size_t o = 1; o < sims.size(); ++o) {
            const Simulation::Impl& b = sims[o]->GetImpl();
            ASSERT_TRUE(SameFloats(a.vortons.vort.x, b.vortons.vort.x) && SameFloats(a.vortons.vort.y, b.vortons.vort.y) && SameFloats(a.vortons.vort.z, b.vortons.vort.z))
                << "vorticity, threads " << kThreads[o] << " pass " << pass;
            ASSERT_TRUE(SameFloats(a.vortons.temperature, b.vortons.temperature)) << "temperature, threads " << kThreads[o];
            ASSERT_TRUE(SameFloats(a.vortons.heatResidual, b.vortons.heatResidual));
        }
    }
    std::printf("PSE determinism: %zu vortons, %zu cells\n", v.size(), sims[0]->GetImpl().physics.pse.cellKey.size());
}
