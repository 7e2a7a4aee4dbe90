// SPDX-License-Identifier: MIT
// Biot-Savart kernel (SPEC §3): self-velocity, far-field law, mollification, circulation.
#include <gtest/gtest.h>

#include <cmath>

#include "test_util.h"
#include "velocity/direct.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

// Singular Biot-Savart law for one vorton: u = V/(4 pi) omega x s / |s|^3, in double.
Vec3 Singular(Vec3 x, Vec3 p, Vec3 w, double r) {
    const double V = 4.0 / 3.0 * M_PI * r * r * r;
    const double s[3] = {double(x.x) - p.x, double(x.y) - p.y, double(x.z) - p.z};
    const double d = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const double k = V / (4.0 * M_PI * d * d * d);
    return {float(k * (w.y * s[2] - w.z * s[1])), float(k * (w.z * s[0] - w.x * s[2])),
            float(k * (w.x * s[1] - w.y * s[0]))};
}

SourceSet One(Vec3 p, Vec3 w, float r, float core) {
    Vec3Array pos, vort;
    pos.push_back(p);
    vort.push_back(w);
    SourceSet s;
    BuildSources(pos, vort, {r}, core, &s);
    return s;
}

}  // namespace

TEST(Kernel, SelfVelocityIsExactlyZero) {
    const Vec3 p{0.3f, -0.2f, 1.7f};
    for (float core : {0.0f, 0.5f}) {
        SourceSet s = One(p, {1.f, 2.f, 3.f}, 0.1f, core);
        Vec3Array t, u;
        t.push_back(p);
        DirectVelocity(s, t, &u);
        EXPECT_EQ(u.x[0], 0.0f);
        EXPECT_EQ(u.y[0], 0.0f);
        EXPECT_EQ(u.z[0], 0.0f);
    }
}

TEST(Kernel, FarFieldMatchesSingularLaw) {
    // Beyond the core the kernel is the singular law; float round-off bounds the error (~1e-7 relative),
    // so 1e-6 catches any change of formula or constant.
    const Vec3 p{0.1f, 0.2f, 0.3f}, w{0.5f, -1.0f, 2.0f};
    const float r = 0.1f;
    SourceSet s = One(p, w, r, 0.0f);
    for (Vec3 x : {Vec3{1, 0, 0}, Vec3{0.3f, 0.4f, -0.5f}, Vec3{-3, 2, 5}, Vec3{0.25f, 0.2f, 0.3f}}) {
        const Vec3 u = KernelVelocity(x, p, {s.ax[0], s.ay[0], s.az[0]}, s.rho2[0], s.invRho3[0]);
        const Vec3 e = Singular(x, p, w, r);
        EXPECT_LT(Length(u - e), 1e-6f * Length(e)) << x.x << "," << x.y << "," << x.z;
    }
}

TEST(Kernel, MollifiedAgreesBeyondSpreadCore) {
    const Vec3 p{0, 0, 0}, w{0, 0, 1};
    SourceSet plain = One(p, w, 0.1f, 0.0f), spread = One(p, w, 0.1f, 0.4f);
    Vec3Array t, u1, u2;
    for (float d : {0.41f, 0.8f, 2.0f, 10.0f}) t.push_back({d, 0.0f, 0.0f});
    DirectVelocity(plain, t, &u1);
    DirectVelocity(spread, t, &u2);
    for (std::size_t i = 0; i < t.size(); ++i) {
        EXPECT_EQ(u1.x[i], u2.x[i]);
        EXPECT_EQ(u1.y[i], u2.y[i]);
        EXPECT_EQ(u1.z[i], u2.z[i]);
    }
    // Inside the spread core the velocity is solid-body like (linear in distance) and smaller.
    Vec3Array tin, v1, v2;
    tin.push_back({0.2f, 0, 0});
    DirectVelocity(plain, tin, &v1);
    DirectVelocity(spread, tin, &v2);
    EXPECT_LT(std::fabs(v2.y[0]), std::fabs(v1.y[0]));
    EXPECT_NEAR(v2.y[0], (0.1f * 0.1f * 0.1f / 3.0f) * 0.2f / (0.4f * 0.4f * 0.4f), 1e-7);
}

TEST(Kernel, MollificationLeavesCirculationUnchanged) {
    // Sources keep V_p: the strength a = omega r^3 / 3 does not depend on the spread core radius.
    SourceSet plain = One({0, 0, 0}, {1, 2, 3}, 0.1f, 0.0f), spread = One({0, 0, 0}, {1, 2, 3}, 0.1f, 0.7f);
    EXPECT_EQ(plain.ax[0], spread.ax[0]);
    EXPECT_EQ(plain.ay[0], spread.ay[0]);
    EXPECT_EQ(plain.az[0], spread.az[0]);
    // And through a simulation: total vorticity is identical with and without mollification.
    auto ring = test::StandardRing(500);
    for (float L : {0.0f, 2.0f, 5.0f}) {
        Settings s = test::BasicSettings(VelocityMethod::DirectGrid);
        s.mollify = L;
        auto sim = test::MakeSim(s, ring);
        sim->Step(0.01f);
        const Diagnostics d = sim->ComputeDiagnostics();
        auto ref = test::MakeSim(test::BasicSettings(VelocityMethod::DirectGrid), ring)->ComputeDiagnostics();
        for (int a = 0; a < 3; ++a) EXPECT_EQ(d.totalVorticity[a], ref.totalVorticity[a]);
    }
}

TEST(Kernel, SimdMatchesScalarBitForBit) {
    // 37 targets (not a multiple of 16) against 100 sources: every lane equals the scalar loop.
    auto ring = test::StandardRing(100);
    Vec3Array pos, vort;
    std::vector<float> rad;
    for (auto& v : ring) {
        pos.push_back(v.position);
        vort.push_back(v.vorticity);
        rad.push_back(v.radius);
    }
    SourceSet s;
    BuildSources(pos, vort, rad, 0.05f, &s);
    Vec3Array t, u;
    for (int i = 0; i < 37; ++i) t.push_back({0.05f * i - 0.9f, 0.03f * i, 0.01f * i - 0.1f});
    DirectVelocity(s, t, &u);
    for (std::size_t i = 0; i < t.size(); ++i) {
        Vec3 e{0, 0, 0};
        for (std::size_t j = 0; j < s.size(); ++j) {
            const Vec3 c = KernelVelocity(t.get(i), {s.x[j], s.y[j], s.z[j]}, {s.ax[j], s.ay[j], s.az[j]}, s.rho2[j],
                                          s.invRho3[j]);
            e.x += c.x;
            e.y += c.y;
            e.z += c.z;
        }
        EXPECT_EQ(u.get(i), e) << i;
    }
}
