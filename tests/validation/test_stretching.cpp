// SPDX-License-Identifier: MIT
// Stretching and tilting (SPEC §4): the transpose form (grad u)^T omega at the true rate, the analytic
// kernel gradient used by direct-vortons, the grid Jacobian used by grid methods, conservation of total
// vorticity, and the stability cap Settings::stretchLimit.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "simulation/simulation_impl.h"
#include "physics/stretching.h"
#include "test_util.h"
#include "velocity/direct.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

// A prescribed linear flow u = A x: a strain with rotation (trace 0 so it is incompressible).
const double kA[9] = {0.8, 0.3, -0.2,  //
                      -0.5, -0.3, 0.6,  //
                      0.4, 0.1, -0.5};

// (grad u)^T omega in double: rate_a = Sum_b omega_b A[b][a].
void TransposeRate(const double* A, Vec3 w, double out[3]) {
    for (int a = 0; a < 3; ++a) out[a] = w.x * A[0 * 3 + a] + w.y * A[1 * 3 + a] + w.z * A[2 * 3 + a];
}

double RelErr(const double m[3], const double e[3]) {
    double d = 0, n = 0;
    for (int a = 0; a < 3; ++a) {
        d += (m[a] - e[a]) * (m[a] - e[a]);
        n += e[a] * e[a];
    }
    return std::sqrt(d / n);
}

// A grid-method simulation whose velocity context is replaced by the prescribed flow u = A x.
std::unique_ptr<Simulation> PrescribedFlowSim(float limit, std::vector<VortonDesc>* vortons) {
    Settings s = test::BasicSettings(VelocityMethod::DirectGrid, 2);
    s.stretching = true;
    s.stretchLimit = limit;
    NoiseBoxDesc box;
    box.min = {-1, -1, -1};
    box.max = {1, 1, 1};
    box.count = 500;
    box.magnitude = 2.0f;
    box.seed = 7;
    EXPECT_TRUE(MakeNoiseBox(box, vortons).ok());
    auto sim = test::MakeSim(s, *vortons);
    Simulation::Impl& impl = sim->GetImpl();
    VelocityContext& vc = impl.velocity;
    vc.grid = FitGrid(impl.vortons.pos, nullptr, impl.vortons.pos.size(), 0.1f);
    vc.velocityGrid = vc.grid;
    vc.grid.NodePositions(&vc.nodePositions);
    vc.nodeVelocity.resize(vc.nodePositions.size());
    for (std::size_t i = 0; i < vc.nodePositions.size(); ++i) {
        const Vec3 x = vc.nodePositions.get(i);
        vc.nodeVelocity.set(i, {float(kA[0] * x.x + kA[1] * x.y + kA[2] * x.z), float(kA[3] * x.x + kA[4] * x.y + kA[5] * x.z),
                                float(kA[6] * x.x + kA[7] * x.y + kA[8] * x.z)});
    }
    vc.hasNodeVelocity = true;
    BuildSources(impl.vortons.pos, impl.vortons.vort, impl.vortons.radius, 0.0f, &vc.sources);
    return sim;
}

}  // namespace

// The stage function on a prescribed linear strain flow: central differences and trilinear interpolation
// are exact on linear fields, so d omega / dt must equal A^T omega up to float round-off.
TEST(Stretching, LinearStrainFlowMatchesTransposeForm) {
    std::vector<VortonDesc> v;
    auto sim = PrescribedFlowSim(0.0f, &v);
    Simulation::Impl& impl = sim->GetImpl();
    const float dt = 0.01f;
    impl.arena->execute([&] { Stretch(impl.settings, impl.velocity, impl.vortons, impl.physics, dt); });
    double worst = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        double e[3], m[3];
        TransposeRate(kA, v[i].vorticity, e);
        const Vec3 w = impl.vortons.vort.get(i);
        for (int a = 0; a < 3; ++a) m[a] = (double(w[a]) - v[i].vorticity[a]) / dt;
        worst = std::max(worst, RelErr(m, e));
    }
    // 1e-3 relative (issue 4). The float update omega + dt rate loses ~1e-7 |omega| / (dt |rate|) ~ 1e-5.
    test::ReportValidation("stretching_linear_strain_rate_rel_error", 0.0, worst, 1e-3);
    EXPECT_LT(worst, 1e-3);
    EXPECT_EQ(impl.physics.stretchCapped, 0u);
}

// The same rate with the transpose (correct) vs the non-transposed product differs: guards the index order.
TEST(Stretching, TransposeNotPlainProduct) {
    const float jac[9] = {0, 1, 0, 0, 0, 0, 0, 0, 0};  // du_x/dy = 1 (simple shear)
    const Vec3 r = StretchRate(jac, {1, 0, 0});
    // (grad u)^T omega: rate_y = omega_x du_x/dy = 1; the plain product (omega . grad) u would give 0.
    EXPECT_EQ(r.x, 0.0f);
    EXPECT_EQ(r.y, 1.0f);
    EXPECT_EQ(r.z, 0.0f);
}

// The analytic gradient of the mollified plug kernel against central differences of the kernel velocity
// itself (double precision, step 1e-4), inside and outside the core.
TEST(Stretching, AnalyticKernelGradientMatchesFiniteDifferences) {
    Vec3Array spos, svort, tpos, tvort, rate;
    std::vector<float> radius, scale;
    const Vec3 srcs[3] = {{0.1f, -0.2f, 0.05f}, {-0.4f, 0.3f, 0.2f}, {0.2f, 0.25f, -0.3f}};
    const Vec3 sw[3] = {{1.0f, 2.0f, -0.5f}, {-1.5f, 0.5f, 1.0f}, {0.3f, -0.7f, 2.0f}};
    for (int j = 0; j < 3; ++j) {
        spos.push_back(srcs[j]);
        svort.push_back(sw[j]);
        radius.push_back(0.15f);
        scale.push_back(0.15f * 0.15f * 0.15f / 3.0f);
    }
    SourceSet src;
    BuildSources(spos, svort, radius, 0.3f, &src);  // core 0.3: some targets are inside
    const Vec3 targets[4] = {{0.0f, 0.0f, 0.0f}, {0.9f, -0.6f, 0.4f}, {-0.3f, 0.35f, 0.1f}, {1.5f, 1.2f, -1.0f}};
    const Vec3 tw{0.7f, -1.1f, 0.4f};
    for (const Vec3& t : targets) {
        tpos.push_back(t);
        tvort.push_back(tw);
    }
    KernelStretchRate(src, svort, scale, tpos, tvort, &rate);
    double worst = 0;
    for (std::size_t t = 0; t < tpos.size(); ++t) {
        // Jacobian by central differences of Sum_j KernelVelocity (evaluated in double from the same formula).
        auto vel = [&](const double x[3], double u[3]) {
            u[0] = u[1] = u[2] = 0;
            for (std::size_t j = 0; j < src.size(); ++j) {
                const double d[3] = {x[0] - src.x[j], x[1] - src.y[j], x[2] - src.z[j]};
                const double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                const double k = d2 < src.rho2[j] ? src.invRho3[j] : 1.0 / (d2 * std::sqrt(d2));
                const double a[3] = {src.ax[j], src.ay[j], src.az[j]};
                u[0] += (a[1] * d[2] - a[2] * d[1]) * k;
                u[1] += (a[2] * d[0] - a[0] * d[2]) * k;
                u[2] += (a[0] * d[1] - a[1] * d[0]) * k;
            }
        };
        double J[9];
        const double h = 1e-4;
        for (int b = 0; b < 3; ++b) {
            double xp[3] = {tpos.x[t], tpos.y[t], tpos.z[t]}, xm[3] = {tpos.x[t], tpos.y[t], tpos.z[t]};
            xp[b] += h;
            xm[b] -= h;
            double up[3], um[3];
            vel(xp, up);
            vel(xm, um);
            for (int a = 0; a < 3; ++a) J[a * 3 + b] = (up[a] - um[a]) / (2 * h);
        }
        double e[3], m[3] = {rate.x[t], rate.y[t], rate.z[t]};
        TransposeRate(J, tw, e);
        worst = std::max(worst, RelErr(m, e));
    }
    // Float kernel vs double finite differences (truncation h^2 |u'''| ~ 1e-7): 1e-4 leaves margin.
    EXPECT_LT(worst, 1e-4) << worst;
}

// A vorton alone is not stretched (omega x omega = 0 exactly), and equal-radius vortons conserve total
// vorticity Sum V (grad u)^T omega = 0 to round-off (antisymmetric pair terms).
TEST(Stretching, AnalyticSumConservesTotalVorticity) {
    std::vector<VortonDesc> v;
    NoiseBoxDesc box;
    box.count = 2000;
    box.magnitude = 3.0f;
    box.seed = 11;
    ASSERT_TRUE(MakeNoiseBox(box, &v).ok());
    Vec3Array pos, vort, rate;
    std::vector<float> radius, scale;
    for (const VortonDesc& d : v) {
        pos.push_back(d.position);
        vort.push_back(d.vorticity);
        radius.push_back(d.radius);
        scale.push_back(d.radius * d.radius * d.radius / 3.0f);
    }
    SourceSet src;
    BuildSources(pos, vort, radius, 0.2f, &src);
    KernelStretchRate(src, vort, scale, pos, vort, &rate);
    double sum[3] = {0, 0, 0}, mag = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        for (int a = 0; a < 3; ++a) sum[a] += rate.get(i)[a];
        mag += Length(rate.get(i));
    }
    const double rel = std::sqrt(sum[0] * sum[0] + sum[1] * sum[1] + sum[2] * sum[2]) / mag;
    // Round-off of 2000-term float sums: ~1e-7 * sqrt(N) relative; 1e-5 would catch a non-symmetric term.
    test::ReportValidation("stretching_total_vorticity_rate_rel", 0.0, rel, 1e-5);
    EXPECT_LT(rel, 1e-5);

    Vec3Array one, oneW, oneRate;
    one.push_back({0.3f, 0.1f, -0.2f});
    oneW.push_back({1.3f, -2.1f, 0.7f});
    SourceSet s1;
    BuildSources(one, oneW, {0.1f}, 0.2f, &s1);
    KernelStretchRate(s1, oneW, {0.1f * 0.1f * 0.1f / 3.0f}, one, oneW, &oneRate);
    EXPECT_EQ(oneRate.get(0), (Vec3{0, 0, 0}));
}

// With the cap off the exact rate is applied even for |grad u| dt >> 1; with the cap on, the relative
// change of |omega| per step never exceeds stretchLimit, and the cap counts the vortons it acted on.
TEST(Stretching, LimitCapsRelativeChange) {
    const float jac[9] = {40, 0, 0, 0, -20, 0, 0, 0, -20};  // strong axial strain, |grad u| dt = 4 at dt 0.1
    const Vec3 w{1.0f, 0.5f, -0.25f};
    const float dt = 0.1f;
    bool capped = true;
    const Vec3 exact = StretchUpdate(w, StretchRate(jac, w), dt, 0.0f, &capped);
    EXPECT_FALSE(capped);
    EXPECT_FLOAT_EQ(exact.x, 1.0f + 4.0f);
    EXPECT_FLOAT_EQ(exact.y, 0.5f - 0.5f * 2.0f);
    const Vec3 limited = StretchUpdate(w, StretchRate(jac, w), dt, 0.5f, &capped);
    EXPECT_TRUE(capped);
    EXPECT_NEAR(Length(limited - w) / Length(w), 0.5, 1e-6);
    // Below the limit the cap does nothing: bit-identical to the uncapped update.
    const Vec3 small = StretchUpdate(w, StretchRate(jac, w), 0.001f, 0.5f, &capped);
    EXPECT_FALSE(capped);
    EXPECT_EQ(small, StretchUpdate(w, StretchRate(jac, w), 0.001f, 0.0f, nullptr));
}

// Through the stage: the prescribed flow with |A| dt ~ 6 would multiply |omega| by up to ~7 per step; the
// cap holds every vorton to the limit, and without it the exact (explosive) Euler factor is applied.
TEST(Stretching, LimitInStagePreventsOverAmplification) {
    const float dt = 5.0f;
    for (float limit : {0.0f, 0.5f}) {
        std::vector<VortonDesc> v;
        auto sim = PrescribedFlowSim(limit, &v);
        Simulation::Impl& impl = sim->GetImpl();
        impl.arena->execute([&] { Stretch(impl.settings, impl.velocity, impl.vortons, impl.physics, dt); });
        double maxGrowth = 0;
        for (std::size_t i = 0; i < v.size(); ++i)
            maxGrowth = std::max(maxGrowth, double(Length(impl.vortons.vort.get(i))) / Length(v[i].vorticity));
        if (limit > 0) {
            EXPECT_LE(maxGrowth, 1.5 + 1e-5);
            EXPECT_GT(impl.physics.stretchCapped, v.size() / 2);
        } else {
            EXPECT_GT(maxGrowth, 4.0);  // the exact Euler factor |1 + A^T dt| reaches > 4 for some omega
            EXPECT_EQ(impl.physics.stretchCapped, 0u);
        }
    }
}

// In a whole simulation: a ring without mollification (core = vorton radius, under-resolved) is unstable
// under stretching. Without the cap the vorticity overflows (non-finite, reported after stage
// 'stretching', measured at step 138); with stretchLimit = 0.1 the run stays finite and the enstrophy
// bounded (measured 6.5x the initial value after 150 steps; a healthy mollified ring changes |omega| by at
// most 5.4 % per step at dt = 1/30, so a 0.1 cap leaves it alone).
TEST(Stretching, LimitPreventsBlowUpOfUnderResolvedRing) {
    auto run = [](float limit, double* growth) {
        Settings s = test::BasicSettings(VelocityMethod::DirectVortons, 2);
        s.stretching = true;
        s.mollify = 0.0f;
        s.stretchLimit = limit;
        auto sim = test::MakeSim(s, test::StandardRing(1000));
        const double e0 = sim->ComputeDiagnostics().enstrophy;
        for (int i = 0; i < 150; ++i) {
            const StepStatus st = sim->Step(1.0f / 30.0f);
            if (!st.ok()) {
                EXPECT_NE(st.status.message.find("stretching"), std::string::npos) << st.status.message;
                *growth = INFINITY;
                return;
            }
        }
        *growth = sim->ComputeDiagnostics().enstrophy / e0;
    };
    double off = 0, on = 0;
    run(0.0f, &off);
    run(0.1f, &on);
    std::printf("enstrophy growth over 150 steps: cap off %g, cap 0.1 %g\n", off, on);
    // Printed as relative change from 1 (no growth): growth < 20 means error < 19.
    test::ReportValidation("stretch_limit_enstrophy_growth_underresolved_ring", 1.0, on, 19.0);
    EXPECT_GT(off, 1e6);  // blow-up (or non-finite)
    EXPECT_LT(on, 20.0);
}
