// SPDX-License-Identifier: MIT
// Hard cases with degenerate geometry (issue 7): a single vorton, coincident vortons (2 and 1000 at one
// point), an empty scene, a flat (2-D) domain. Each runs >= 500 steps with adaptive sub-stepping, checks
// every step for a finite state and energy <= 2x initial (hardcase.h), and asserts its own property.
#include <cstring>

#include "hardcase.h"

using namespace vorton;

namespace {

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Vortons at one point with vorticity of unit-ish magnitude in many directions (golden-angle spiral).
std::vector<VortonDesc> Coincident(int n) {
    std::vector<VortonDesc> v(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const float a = 2.39996323f * float(i);
        v[std::size_t(i)].position = {0.1f, 0.2f, 0.3f};
        v[std::size_t(i)].vorticity = {std::cos(a), std::sin(a), float(i % 7) / 7.0f - 0.5f};
        v[std::size_t(i)].radius = 0.1f;
    }
    return v;
}

double MaxVorticity(const Simulation& sim) {
    double m = 0;
    const Vec3Span w = sim.VortonVorticity();
    for (std::size_t i = 0; i < w.size(); ++i) m = std::max(m, double(Length(w[i])));
    return m;
}

}  // namespace

TEST(HardDegenerate, SingleVortonStaysExactlyWhereItIs) {
    // Self-influence is exactly zero (s = 0 in the kernel; on the grid, the node velocities around a lone
    // vorton are symmetric and interpolate to 0), so position and vorticity keep their bits: every method,
    // with stretching and PSE (nothing to exchange with) on. Poisson is the exception: the trilinear splat
    // of a vorton off the nodes is not symmetric about it, so the solved field has a small self-velocity.
    // The classic pipeline: a remesh (the defaults) keeps a lone vorton where it is (every axis is flat for
    // the lattice) but gives it the lattice's radius, its strength kept, so its vorticity's bits change
    // (below).
    const VortonDesc v{{0.3f, -0.2f, 0.1f}, {1.0f, 2.0f, 3.0f}, 0.1f};
    for (VelocityMethod m : {VelocityMethod::DirectVortons, VelocityMethod::DirectGrid, VelocityMethod::TreeGrid,
                             VelocityMethod::TreeVortons, VelocityMethod::Poisson}) {
        Settings s = hard::Robust(1);
        UseClassicDevices(&s);
        s.velocityMethod = m;
        auto sim = test::MakeSim(s, {v}, {{0.5f, 0.5f, 0.5f}});
        const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps);
        const Vec3 p = sim->VortonPositions()[0], w = sim->VortonVorticity()[0];
        const double drift = Length(p - v.position);
        if (m == VelocityMethod::Poisson) {
            // Measured 4.4e-3 m over 500 steps (16.7 s), 4 % of the radius; the bound keeps a 10x margin.
            EXPECT_LT(drift, 0.05) << ToString(m);
        } else {
            EXPECT_TRUE(SameBits(p.x, v.position.x) && SameBits(p.y, v.position.y) && SameBits(p.z, v.position.z))
                << ToString(m) << " moved by " << drift;
        }
        EXPECT_TRUE(w == v.vorticity) << ToString(m);
        hard::Report(std::string("single-vorton/") + ToString(m), o, hard::Kv("drift_m", drift));
    }
    // The defaults: the remesh keeps the lone vorton in place with its strength (its radius becomes the
    // lattice's), so it goes nowhere and keeps its total vorticity.
    auto sim = test::MakeSim(hard::Robust(1), {v});
    const Diagnostics d0 = sim->ComputeDiagnostics();
    for (int k = 0; k < hard::kMinSteps; ++k) ASSERT_TRUE(sim->Step(1.0f / 30).ok()) << k;
    const Diagnostics d1 = sim->ComputeDiagnostics();
    double dw = 0, w0 = 0;
    for (int a = 0; a < 3; ++a) {
        dw += std::pow(d1.totalVorticity[a] - d0.totalVorticity[a], 2);
        w0 += std::pow(d0.totalVorticity[a], 2);
    }
    const double centroid = Length(Vec3{float(d1.centroid[0]), float(d1.centroid[1]), float(d1.centroid[2])} - v.position);
    EXPECT_LT(centroid, 1e-3);  // measured 0
    EXPECT_LT(std::sqrt(dw / w0), 1e-5);  // measured 0
    std::printf("HARDCASE case=single-vorton/defaults vortons=%zu centroid_drift_m=%.3g vorticity_drift=%.3g\n",
                sim->VortonCount(), centroid, std::sqrt(dw / w0));
}

TEST(HardDegenerate, CoincidentVortonsStayFiniteAndBounded) {
    // At s = 0 the kernel's cross product is exactly zero: coincident vortons induce no velocity on each
    // other (finite, in fact zero) and stay put. PSE (nu = 0.01) mixes their vorticity towards the mean, so
    // no magnitude may grow and total vorticity is conserved. 1000 at one point is ~100x denser than a
    // lattice: before the PSE crowding fix (pse.cpp) the explicit exchange overshot and |omega| grew 4.8 ->
    // 260 in 500 steps while oscillating.
    // The classic pipeline: a remesh (the defaults) merges vortons that share a position into one (every
    // axis is flat for the lattice), strengths summed.
    Settings s = hard::Robust();
    UseClassicDevices(&s);
    for (int n : {2, 1000}) {
        auto sim = test::MakeSim(s, Coincident(n));
        const double w0 = MaxVorticity(*sim);
        const Diagnostics d0 = sim->ComputeDiagnostics();
        double wmax = 0;
        const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, false, [&](int) {
            wmax = std::max(wmax, MaxVorticity(*sim));
            const Vec3Span u = sim->VortonVelocities();
            for (std::size_t i = 0; i < u.size(); ++i) ASSERT_EQ(Length(u[i]), 0.0f) << "vorton " << i;
        });
        const Diagnostics d1 = sim->ComputeDiagnostics();
        EXPECT_LE(wmax, w0 * (1 + 1e-5)) << n;  // mixing only: no magnitude above the initial maximum
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(d1.totalVorticity[a], d0.totalVorticity[a], 1e-5 * n * 4.2e-3) << n;  // |alpha| ~ 4.2e-3
        EXPECT_EQ(sim->VortonPositions()[0], (Vec3{0.1f, 0.2f, 0.3f}));
        hard::Report("coincident-" + std::to_string(n), o,
                     hard::Kv("max_vorticity_ratio", wmax / w0) + " " + hard::Kv("max_velocity", 0.0));
    }
}

TEST(HardDegenerate, EmptyScene) {
    // Nothing at all: every stage copes with zero particles.
    auto empty = test::MakeSim(hard::Robust(), {});
    const hard::Outcome o = hard::Run(*empty, 1.0f / 30, hard::kMinSteps);
    EXPECT_EQ(empty->StepIndex(), std::uint64_t(hard::kMinSteps));
    EXPECT_EQ(empty->VortonCount(), 0u);
    hard::Report("empty", o, "vortons=0");
    // Tracers only, in a wind: they move with the ambient velocity, bit for bit x += u dt.
    Settings s = hard::Robust();
    s.ambientVelocity = {1.5f, 0.0f, -0.25f};
    std::vector<Vec3> t = {{0, 0, 0}, {1, 2, 3}, {-5, 0.5f, 1e3f}};
    auto wind = test::MakeSim(s, {}, t);
    const hard::Outcome ow = hard::Run(*wind, 1.0f / 30, hard::kMinSteps, false, [&](int) {
        for (Vec3& p : t) p = p + s.ambientVelocity * (1.0f / 30);
    });
    for (std::size_t i = 0; i < t.size(); ++i) EXPECT_EQ(wind->TracerPositions()[i], t[i]) << i;
    hard::Report("empty-tracers-in-wind", ow, "tracers_exact=1");
}

TEST(HardDegenerate, FlatDomain) {
    // A Gaussian vortex patch in the plane z = 0 with vorticity along z: the grid collapses its z axis.
    // Everything stays planar bit for bit: u_z = a_x s_y - a_y s_x = 0 exactly, so positions keep z = 0, the
    // stretching (grad u)^T omega = omega_z du_z/dx_a = 0 and PSE only exchanges omega_z; the remesh sees a
    // flat axis and keeps the sheet in its plane (remesh.cpp). With the classic pipeline (no remeshing) the
    // total circulation is conserved by PSE to round-off; the defaults' population control drops the
    // diffusing patch's faint rim at each remesh (measured: 42 % of the circulation in 500 steps, 17 s).
    std::vector<VortonDesc> v;
    const float spacing = 0.05f, delta = 0.3f;
    for (int i = -18; i <= 18; ++i)
        for (int j = -18; j <= 18; ++j) {
            const float x = spacing * i, y = spacing * j, r2 = x * x + y * y;
            if (r2 > 9 * delta * delta) continue;
            VortonDesc d;
            d.position = {x, y, 0.0f};
            d.vorticity = {0.0f, 0.0f, 10.0f * std::exp(-r2 / (delta * delta))};
            d.radius = 0.62f * spacing;
            v.push_back(d);
        }
    for (bool classic : {false, true}) {
        Settings s = hard::Robust();
        if (classic) UseClassicDevices(&s);
        auto sim = test::MakeSim(s, v);
        const Diagnostics d0 = sim->ComputeDiagnostics();
        const hard::Outcome o = hard::Run(*sim, 1.0f / 30, hard::kMinSteps, false, [&](int) {
            const Vec3Span p = sim->VortonPositions(), w = sim->VortonVorticity(), u = sim->VortonVelocities();
            for (std::size_t i = 0; i < p.size(); ++i) {
                ASSERT_EQ(p.z[i], 0.0f) << i;
                ASSERT_EQ(u.z[i], 0.0f) << i;
                ASSERT_TRUE(w.x[i] == 0.0f && w.y[i] == 0.0f) << i;
            }
        });
        const Diagnostics d1 = sim->ComputeDiagnostics();
        const double rel = std::fabs(d1.totalVorticity[2] - d0.totalVorticity[2]) / std::fabs(d0.totalVorticity[2]);
        if (classic)
            EXPECT_LT(rel, 1e-5);  // float sums of ~900 exchanges per step; measured ~1e-7
        else
            EXPECT_LT(rel, 0.6);  // the population control's loss, measured 0.42
        hard::Report(classic ? "flat-2d-classic" : "flat-2d", o,
                     "vortons=" + std::to_string(sim->VortonCount()) + " " + hard::Kv("circulation_drift", rel));
    }
}
