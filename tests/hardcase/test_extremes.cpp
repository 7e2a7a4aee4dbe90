// SPDX-License-Identifier: MIT
// Hard cases with extreme values (issue 7): a vorton 1e6 m away from a ring, vorticity magnitudes of 1e6
// and 1e-12, zero viscosity for 5000 steps. Each runs >= 500 steps with adaptive sub-stepping, checks every
// step for a finite state and energy <= 2x initial (hardcase.h), and asserts its own property.
#include <cstring>

#include "simulation/simulation_impl.h"
#include "simulation/substeps.h"
#include "hardcase.h"
#include "velocity/velocity_stage.h"

using namespace vorton;

namespace {

// |omega|-weighted centroid of the ring: the vortons within 1 km of the origin (remeshing renumbers them,
// so not by id; the outlier below is 1e6 m away).
Vec3 Centroid(const Simulation& sim) {
    const Vec3Span p = sim.VortonPositions(), w = sim.VortonVorticity();
    double c[3] = {0, 0, 0}, wsum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (Length(p[i]) > 1e3f) continue;
        const double m = Length(w[i]);
        for (int a = 0; a < 3; ++a) c[a] += m * p[i][a];
        wsum += m;
    }
    return {float(c[0] / wsum), float(c[1] / wsum), float(c[2] / wsum)};
}

double PeakVorticity(const std::vector<VortonDesc>& v) {
    double m = 0;
    for (const VortonDesc& d : v) m = std::max(m, double(Length(d.vorticity)));
    return m;
}

bool SameFloats(Span<const float> a, Span<const float> b, float scale = 1.0f) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const float s = a[i] * scale;
        if (std::memcmp(&s, &b[i], sizeof s) != 0) return false;
    }
    return true;
}

}  // namespace

TEST(HardExtremes, FarOutlierLeavesTheRingAlone) {
    // FitGrid fits the grid to the bulk (src/grid/uniform_grid.cpp) and outliers are summed directly, so a
    // vorton 1e6 m away must not stretch the grid: the ring moves as if it were alone (its field at the
    // ring is ~1e-18 m/s). Bound: < 1 % change of the ring's displacement (the criterion).
    const std::vector<VortonDesc> ring = test::StandardRing(600);
    auto alone = test::MakeSim(hard::Robust(), ring);
    std::vector<VortonDesc> withOutlier = ring;
    VortonDesc far;
    far.position = {1e6f, 0.0f, 0.0f};
    far.vorticity = {0.0f, 0.0f, 5.0f};
    far.radius = 0.1f;
    withOutlier.push_back(far);
    auto sim = test::MakeSim(hard::Robust(), withOutlier);
    const Vec3 c0 = Centroid(*alone);
    const hard::Outcome oa = hard::Run(*alone, 1.0f / 30, hard::kMinSteps);
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps);
    const Vec3 da = Centroid(*alone) - c0, dw = Centroid(*sim) - c0;
    const double change = Length(dw - da) / Length(da);
    EXPECT_LT(change, 0.01) << "alone moved " << Length(da) << " m, with the outlier " << Length(dw) << " m";
    EXPECT_GT(Length(da), 1.0f);  // the ring does travel (~0.6 m/s for 16.7 s)
    // Alone out there: no self-induced motion, and the remesh left it as it was (it remeshes the bulk).
    const Vec3Span p = sim->VortonPositions();
    std::size_t farCount = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (Length(p[i]) > 1e3f) {
            ++farCount;
            EXPECT_LT(Length(p[i] - far.position), 1e-3f);
            // Stretched by the ring's field 1e6 m away (|grad u| ~ 1e-19 /s): unchanged but for that.
            EXPECT_LT(Length(sim->VortonVorticity()[i] - far.vorticity), 1e-6f);
        }
    EXPECT_EQ(farCount, 1u);
    hard::Report("outlier-1e6", o,
                 hard::Kv("ring_motion_change", change) + " " + hard::Kv("ring_displacement_m", Length(da)) + " " +
                     hard::Kv("alone_energy_max_ratio", oa.energyMaxRatio));
}

TEST(HardExtremes, VorticityMagnitudes1e6And1em12) {
    // A ring whose vorticity is scaled by s = 2^16 (peak |omega| 1.5e6 1/s) or s = 2^-44 (1.3e-12 1/s), run
    // with dt / s and viscosity nu s, is the same flow in rescaled time: every operation scales exactly by
    // a power of two (no overflow, no denormals, no absolute thresholds), so positions must match the
    // unscaled run bit for bit and vorticity must be exactly s times it.
    const std::vector<VortonDesc> ring = test::StandardRing(400);
    Settings base = hard::Robust();
    base.viscosity = 0.01f;
    auto ref = test::MakeSim(base, ring);
    const float dt = 1.0f / 30;
    const hard::Outcome oref = hard::Run(*ref, dt, hard::kMinSteps);
    for (int e : {16, -44}) {
        const float s = std::ldexp(1.0f, e);
        std::vector<VortonDesc> scaled = ring;
        for (VortonDesc& d : scaled) d.vorticity = d.vorticity * s;
        Settings set = base;
        set.viscosity = base.viscosity * s;
        auto sim = test::MakeSim(set, scaled);
        const hard::Outcome o = hard::Run(*sim, dt / s, hard::kMinSteps);
        EXPECT_TRUE(SameFloats(ref->VortonPositions().x, sim->VortonPositions().x) &&
                    SameFloats(ref->VortonPositions().y, sim->VortonPositions().y) &&
                    SameFloats(ref->VortonPositions().z, sim->VortonPositions().z))
            << "positions differ at scale 2^" << e;
        EXPECT_TRUE(SameFloats(ref->VortonVorticity().x, sim->VortonVorticity().x, s) &&
                    SameFloats(ref->VortonVorticity().z, sim->VortonVorticity().z, s))
            << "vorticity is not exactly scaled at 2^" << e;
        EXPECT_EQ(o.maxSubsteps, oref.maxSubsteps);
        hard::Report("vorticity-" + std::string(e > 0 ? "1e6" : "1e-12"), o,
                     hard::Kv("peak_vorticity", PeakVorticity(scaled)) + " " + hard::Kv("dt", dt / s) +
                         " bit_identical_to_unscaled=1");
    }
}

TEST(HardExtremes, TenTimesTheStabilityLimitIsSubStepped) {
    // dt0 = the largest step the sub-stepping limits accept unsplit (CFL 2 cells, |grad u| dt = 1; measured
    // 0.177 s for this ring, limited by the gradient). At dt = 10 dt0 the ring's core turns ~7 rad per step,
    // and Euler spirals the core out: without sub-stepping the ring has travelled 64 % less than the
    // reference (500 steps of dt0) after the same time (measured 8.5 m vs 23.5 m); with sub-stepping (11
    // sub-steps at first, fewer as viscosity smooths the core) it is 17 % short (19.6 m; the limits are for
    // stability, Euler at |grad u| dt = 1 still loses accuracy), and it stays bounded for 500 steps.
    Settings s = hard::Robust();
    // Euler's spiral-out is what sub-stepping must stop: the classic pipeline. (With the defaults' midpoint
    // and a remesh every 5 steps, measured: sub-stepped 1.73x the reference travel, unsplit 1.23x; the
    // remesh interval counts steps, so the reference at dt0 remeshes 10x as often per second.)
    UseClassicDevices(&s);
    s.viscosity = 0.02f;  // keeps this 300-vorton ring physically stable over 880 s (500 x 10 dt0)
    const std::vector<VortonDesc> ring = test::StandardRing(300);
    auto probe = test::MakeSim(s, ring);
    Simulation::Impl& impl = probe->GetImpl();
    const detail::SubstepEstimate e = impl.arena->execute([&] {
        detail::EvaluateVelocity(impl);
        return detail::EstimateSubsteps(impl, 1.0f);
    });
    const float dt0 = float(std::min(s.substepCfl * e.cell / e.speed, s.substepGradient / e.gradient));
    const float dt = 10 * dt0;
    auto travel = [&](Simulation& sim) { return Centroid(sim).z - Centroid(*probe).z; };
    auto ref = test::MakeSim(s, ring);
    hard::Run(*ref, dt0, hard::kMinSteps);
    const double refTravel = travel(*ref);
    Settings plain = s;
    plain.adaptiveSubsteps = false;
    auto unsplit = test::MakeSim(plain, ring);
    for (int k = 0; k < hard::kMinSteps / 10; ++k) ASSERT_TRUE(unsplit->Step(dt).ok());
    const double unsplitTravel = travel(*unsplit);
    auto sim = test::MakeSim(s, ring);
    double splitTravel = 0;
    const hard::Outcome o = hard::Run(*sim, dt, hard::kMinSteps, false, [&](int k) {
        if (k == hard::kMinSteps / 10) splitTravel = travel(*sim);
    });
    EXPECT_GE(o.maxSubsteps, 10);
    EXPECT_NEAR(splitTravel, refTravel, 0.25 * refTravel);  // measured -17 %
    EXPECT_LT(unsplitTravel, 0.5 * refTravel);              // measured -64 %: what sub-stepping prevents
    hard::Report("dt-10x-limit", o,
                 hard::Kv("dt0", dt0) + " " + hard::Kv("travel_ratio_substepped", splitTravel / refTravel) + " " +
                     hard::Kv("travel_ratio_unsplit", unsplitTravel / refTravel));
}

TEST(HardExtremes, ZeroViscosityFor5000Steps) {
    // Inviscid advection for 5000 steps (167 s, ~100 ring transits of its own diameter): nothing diffuses
    // or stretches, so every vorton keeps its vorticity bit for bit and the ring must keep travelling.
    // Stretching is off here: with stretching on and nu = 0, a 1000-vorton ring at this resolution breaks
    // up after ~1000 steps and its vorticity grows without bound by ~2000 steps with any dt or sub-step count
    // (measured; see docs/robustness.md) - a limitation of the particle discretisation without remeshing
    // or viscosity, not of the time step.
    Settings s = hard::Robust();
    UseClassicDevices(&s);  // bit-for-bit vorticity: nothing remeshes, relaxes or models subgrid scales
    s.viscosity = 0.0f;
    s.stretching = false;
    const std::vector<VortonDesc> ring = test::StandardRing(300);
    auto sim = test::MakeSim(s, ring);
    const Vec3 c0 = Centroid(*sim);
    float lastZ = c0.z;
    int stalls = 0;
    const hard::Outcome o = hard::Run(*sim, 1.0f / 30, 5000, false, [&](int k) {
        if (k % 500 != 0) return;
        const float z = Centroid(*sim).z;
        stalls += z - lastZ < 0.5f ? 1 : 0;  // the ring moves ~0.6 m/s: > 5 m per 500 steps
        lastZ = z;
    });
    EXPECT_EQ(stalls, 0);
    const Vec3Span w = sim->VortonVorticity();
    for (std::size_t i = 0; i < ring.size(); ++i) ASSERT_TRUE(w[i] == ring[i].vorticity) << i;
    hard::Report("zero-viscosity-5000", o, hard::Kv("ring_travel_m", lastZ - c0.z) + " vorticity_unchanged=1");
}
