// SPDX-License-Identifier: MIT
// Bodies (issue 5, SPEC §7): API and validation, geometry, the exact bookkeeping of the exchange
// (impulse, angular impulse and heat are minus what the fluid received, to round-off), particles never
// left inside a body, buoyancy of the first step, scene files and --stats.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "simulation/simulation_impl.h"
#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

constexpr double kPi = 3.14159265358979323846;

Settings QuietSettings(int threads = 2) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid, threads);
    s.gravity = {0, 0, 0};
    return s;
}

std::vector<VortonDesc> Slab(Vec3 mn, Vec3 mx, int count, float magnitude, std::uint64_t seed = 1) {
    NoiseBoxDesc d;
    d.min = mn;
    d.max = mx;
    d.count = count;
    d.magnitude = magnitude;
    d.seed = seed;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeNoiseBox(d, &v).ok());
    return v;
}

std::vector<Vec3> Tracers(Vec3 mn, Vec3 mx, int count) {
    std::vector<Vec3> t;
    EXPECT_TRUE(MakeTracerBox(mn, mx, count, &t).ok());
    return t;
}

// Signed distance to the body in double (the test's own geometry, independent of the library's).
double Distance(const BodyDesc& b, Vec3 x) {
    const double d[3] = {double(x.x) - b.position.x, double(x.y) - b.position.y, double(x.z) - b.position.z};
    if (b.shape == BodyShape::Sphere) return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - b.radius;
    const Vec3 p = detail::RotateInverse(b.orientation, x - b.position);
    double out = 0, in = -1e300;
    for (int a = 0; a < 3; ++a) {
        const double e = std::fabs(double(p[a])) - b.halfExtents[a];
        out += e > 0 ? e * e : 0;
        in = std::max(in, e);
    }
    return in > 0 ? std::sqrt(out) : in;
}

// No vorton or tracer centre strictly inside any body.
void ExpectNothingInside(const Simulation& sim, const char* where) {
    for (const BodyInfo& b : sim.Bodies()) {
        const Vec3Span v = sim.VortonPositions(), t = sim.TracerPositions();
        for (std::size_t i = 0; i < v.size(); ++i)
            ASSERT_GE(Distance(b.desc, v[i]), 0.0) << where << ": vorton " << i;
        for (std::size_t i = 0; i < t.size(); ++i)
            ASSERT_GE(Distance(b.desc, t[i]), 0.0) << where << ": tracer " << i;
    }
}

}  // namespace

TEST(Bodies, ValidationNamesFieldAndValue) {
    auto sim = test::MakeSim(QuietSettings(), {});
    struct Case {
        BodyDesc d;
        const char* expect;
    };
    std::vector<Case> cases;
    BodyDesc d;
    d.radius = -1;
    cases.push_back({d, "body.radius = -1"});
    d = BodyDesc{};
    d.mass = 0;
    cases.push_back({d, "body.mass = 0"});
    d = BodyDesc{};
    d.position.y = std::nanf("");
    cases.push_back({d, "body.position[1]"});
    d = BodyDesc{};
    d.shape = BodyShape::Box;
    d.halfExtents.z = 0;
    cases.push_back({d, "body.halfExtents[2] = 0"});
    d = BodyDesc{};
    d.orientation = Quat{0, 0, 0, 0};
    cases.push_back({d, "body.orientation"});
    d = BodyDesc{};
    d.boundaryGain = 2;
    cases.push_back({d, "body.boundaryGain = 2"});
    d = BodyDesc{};
    d.boundaryThickness = 0;
    cases.push_back({d, "body.boundaryThickness = 0"});
    d = BodyDesc{};
    d.conductivity = -1;
    cases.push_back({d, "body.conductivity = -1"});
    d = BodyDesc{};
    d.mode = BodyMode::Fixed;
    d.velocity = {1, 0, 0};
    cases.push_back({d, "body.velocity"});
    for (const Case& c : cases) {
        BodyHandle h;
        const Status st = sim->AddBody(c.d, &h);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << c.expect;
        EXPECT_NE(st.message.find(c.expect), std::string::npos) << st.message;
        EXPECT_FALSE(h.valid());
    }
    EXPECT_EQ(sim->BodyCount(), 0u);  // nothing half-added
}

TEST(Bodies, HandlesAddRemoveAndState) {
    auto sim = test::MakeSim(QuietSettings(), {});
    BodyHandle a, b, c;
    ASSERT_TRUE(sim->AddBody(BodyDesc{}, &a).ok());
    BodyDesc box;
    box.shape = BodyShape::Box;
    box.orientation = Quat{2, 0, 0, 0};  // normalised on add
    ASSERT_TRUE(sim->AddBody(box, &b).ok());
    EXPECT_EQ(a.id, 1u);
    EXPECT_EQ(b.id, 2u);
    ASSERT_TRUE(sim->RemoveBody(a).ok());
    EXPECT_EQ(sim->RemoveBody(a).code, StatusCode::InvalidArgument);  // unknown now
    ASSERT_TRUE(sim->AddBody(BodyDesc{}, &c).ok());
    EXPECT_EQ(c.id, 3u);  // ids are never reused
    ASSERT_EQ(sim->BodyCount(), 2u);
    EXPECT_EQ(sim->Bodies()[0].handle.id, 2u);  // id order
    EXPECT_EQ(sim->Bodies()[0].desc.orientation.w, 1.0f);
    EXPECT_EQ(sim->Bodies()[0].desc.temperature, 300.0f);  // 0 = ambient
    BodyState s;
    EXPECT_EQ(sim->GetBodyState(a, &s).code, StatusCode::InvalidArgument);
    EXPECT_EQ(sim->GetBodyState(BodyHandle{}, &s).code, StatusCode::InvalidArgument);
    s.position = {1, 2, 3};
    s.temperature = 0;
    const Status bad = sim->SetBodyState(b, s);
    EXPECT_NE(bad.message.find("body.temperature = 0"), std::string::npos) << bad.message;
    s.temperature = 310;
    s.velocity = {1, 0, 0};
    ASSERT_TRUE(sim->SetBodyState(b, s).ok());
    BodyState back;
    ASSERT_TRUE(sim->GetBodyState(b, &back).ok());
    EXPECT_EQ(back.position, (Vec3{1, 2, 3}));
    EXPECT_EQ(back.temperature, 310.0f);
}

TEST(Bodies, SurfaceQueries) {
    BodyDesc s;
    s.position = {1, 0, 0};
    s.radius = 0.5f;
    detail::SurfacePoint p = detail::QuerySurface(s, {1, 0, 1});
    EXPECT_FLOAT_EQ(p.distance, 0.5f);
    EXPECT_EQ(p.normal, (Vec3{0, 0, 1}));
    EXPECT_EQ(p.contact, (Vec3{1, 0, 0.5f}));
    EXPECT_FLOAT_EQ(detail::QuerySurface(s, {1.25f, 0, 0}).distance, -0.25f);
    // Box rotated 90 degrees about z: its local x axis points along world y.
    BodyDesc b;
    b.shape = BodyShape::Box;
    b.halfExtents = {1.0f, 0.25f, 0.5f};
    b.orientation = detail::Normalized(Quat{std::sqrt(0.5f), 0, 0, std::sqrt(0.5f)});
    p = detail::QuerySurface(b, {0, 2, 0});  // 1 beyond the end face (local +x)
    EXPECT_NEAR(p.distance, 1.0f, 1e-6f);
    EXPECT_NEAR(p.normal.y, 1.0f, 1e-6f);
    p = detail::QuerySurface(b, {0.2f, 0, 0});  // inside, nearest face is local -y = world +x side
    EXPECT_NEAR(p.distance, -0.05f, 1e-6f);
    EXPECT_NEAR(p.normal.x, 1.0f, 1e-6f);
    EXPECT_NEAR(p.contact.x, 0.25f, 1e-6f);
    p = detail::QuerySurface(b, {1, 2, 0});  // beyond an edge: distance to the edge
    EXPECT_NEAR(p.distance, std::sqrt(0.75f * 0.75f + 1.0f), 1e-5f);
    EXPECT_NEAR(BodyVolume(b), 8.0 * 1.0 * 0.25 * 0.5, 1e-12);
}

// Impulse and angular impulse from the vortons equal minus the change of the fluid's vortical impulse
// rho0/2 Sum s' x dalpha and angular impulse rho0/3 Sum s' x (s' x dalpha) at every step (s' from the body
// centre, dalpha the vorticity change). With stretching, PSE and heat off the boundary condition is the only
// stage that changes vorticity, so both sides come from the public spans. Bound: the reported float values
// carry float round-off (6e-8 relative) of sums of terms that partly cancel: 1e-6 of the sum of |terms|.
TEST(Bodies, VortonExchangeConservesImpulseAndAngularImpulse) {
    for (BodyShape shape : {BodyShape::Sphere, BodyShape::Box}) {
        SCOPED_TRACE(ToString(shape));
        Settings set = QuietSettings();
        auto sim = test::MakeSim(set, Slab({-0.6f, -0.8f, -0.8f}, {0.6f, 0.8f, 0.8f}, 1500, 2.0f));
        BodyDesc d;
        d.shape = shape;
        d.position = {-1.0f, 0.05f, 0.0f};
        d.halfExtents = {0.2f, 0.15f, 0.25f};
        d.orientation = detail::Normalized(Quat{0.9f, 0.1f, 0.3f, -0.2f});
        d.mass = 0.1f;
        d.velocity = {5, 0, 0};
        d.angularVelocity = {0, 10, 20};
        BodyHandle h;
        ASSERT_TRUE(sim->AddBody(d, &h).ok());
        double worst = 0;
        int active = 0;
        for (int k = 0; k < 20; ++k) {
            const Vec3Span w0 = sim->VortonVorticity();
            const std::vector<Vec3> before = [&] {
                std::vector<Vec3> v(w0.size());
                for (std::size_t i = 0; i < v.size(); ++i) v[i] = w0[i];
                return v;
            }();
            ASSERT_TRUE(sim->Step(1.0f / 60).ok());
            BodyState st;
            BodyImpulse imp;
            ASSERT_TRUE(sim->GetBodyState(h, &st).ok());
            ASSERT_TRUE(sim->GetBodyImpulse(h, &imp).ok());
            const Vec3Span x = sim->VortonPositions(), w = sim->VortonVorticity();
            const Span<const float> r = sim->VortonRadii();
            double I[3] = {0, 0, 0}, A[3] = {0, 0, 0}, scaleI = 0, scaleA = 0;
            for (std::size_t i = 0; i < x.size(); ++i) {
                const double vol = 4.0 / 3.0 * kPi * double(r[i]) * r[i] * r[i];
                const double s[3] = {double(x[i].x) - st.position.x, double(x[i].y) - st.position.y,
                                     double(x[i].z) - st.position.z};
                const double da[3] = {(double(w[i].x) - before[i].x) * vol,
                                      (double(w[i].y) - before[i].y) * vol,
                                      (double(w[i].z) - before[i].z) * vol};
                const double c[3] = {s[1] * da[2] - s[2] * da[1], s[2] * da[0] - s[0] * da[2],
                                     s[0] * da[1] - s[1] * da[0]};
                const double cc[3] = {s[1] * c[2] - s[2] * c[1], s[2] * c[0] - s[0] * c[2],
                                      s[0] * c[1] - s[1] * c[0]};
                for (int a = 0; a < 3; ++a) {
                    I[a] += 0.5 * c[a];
                    A[a] += cc[a] / 3.0;
                    scaleI += std::fabs(0.5 * c[a]);
                    scaleA += std::fabs(cc[a] / 3.0);
                }
            }
            if (imp.vortonContacts == 0) continue;
            ++active;
            for (int a = 0; a < 3; ++a) {
                EXPECT_NEAR(imp.linearFromVortons[a], -I[a], 1e-6 * scaleI + 1e-30) << "step " << k + 1;
                EXPECT_NEAR(imp.angularFromVortons[a], -A[a], 1e-6 * scaleA + 1e-30) << "step " << k + 1;
                worst = std::max({worst, std::fabs(imp.angularFromVortons[a] + A[a]) / scaleA,
                                  std::fabs(imp.linearFromVortons[a] + I[a]) / scaleI});
            }
        }
        EXPECT_GT(active, 5);  // the body really went through the vortons
        std::printf("VALIDATION case=vorton_exchange_%s max_relative_error=%.3g steps_in_contact=%d\n",
                    ToString(shape), worst, active);
    }
}

// Linear and angular impulse from tracers equal minus the tracers' momentum change m_t (v' - u). In the
// first step the flow is the same with and without the body (velocity is evaluated before stage 7, and a
// fixed body with spin term 0 induces no flow of its own while its surface still moves at Omega x r), so a
// body-free twin gives each tracer's pre-collision velocity u exactly.
TEST(Bodies, TracerExchangeIsMinusTheirMomentumChange) {
    for (BodyShape shape : {BodyShape::Sphere, BodyShape::Box}) {
        SCOPED_TRACE(ToString(shape));
        Settings set = QuietSettings();
        set.tracerVolume = 2e-4f;
        const auto vortons = Slab({-1, -1, -1}, {1, 1, 1}, 800, 3.0f);
        const auto tracers = Tracers({-0.6f, -0.6f, -0.6f}, {0.6f, 0.6f, 0.6f}, 20000);
        auto a = test::MakeSim(set, vortons, tracers);
        auto twin = test::MakeSim(set, vortons, tracers);
        BodyDesc d;
        d.shape = shape;
        d.halfExtents = {0.3f, 0.2f, 0.25f};
        d.orientation = detail::Normalized(Quat{0.8f, 0.3f, -0.1f, 0.4f});
        d.radius = 0.3f;
        d.mode = BodyMode::Fixed;
        d.angularVelocity = {4, -2, 6};
        d.spin = 0.0f;
        BodyHandle h;
        ASSERT_TRUE(a->AddBody(d, &h).ok());
        ASSERT_TRUE(a->Step(1.0f / 30).ok());
        ASSERT_TRUE(twin->Step(1.0f / 30).ok());
        BodyState st;
        BodyImpulse imp;
        a->GetBodyState(h, &st);
        a->GetBodyImpulse(h, &imp);
        const Vec3Span x = a->TracerPositions(), v = a->TracerVelocities(), u = twin->TracerVelocities();
        double P[3] = {0, 0, 0}, L[3] = {0, 0, 0}, scale = 0, scaleL = 0;
        std::size_t moved = 0;
        const double m = double(set.ambientDensity) * set.tracerVolume;
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double dp[3] = {m * (double(v[i].x) - u[i].x), m * (double(v[i].y) - u[i].y),
                                  m * (double(v[i].z) - u[i].z)};
            if (dp[0] == 0 && dp[1] == 0 && dp[2] == 0) continue;
            ++moved;
            const double s[3] = {double(x[i].x) - st.position.x, double(x[i].y) - st.position.y,
                                 double(x[i].z) - st.position.z};
            const double c[3] = {s[1] * dp[2] - s[2] * dp[1], s[2] * dp[0] - s[0] * dp[2],
                                 s[0] * dp[1] - s[1] * dp[0]};
            for (int k = 0; k < 3; ++k) {
                P[k] += dp[k];
                L[k] += c[k];
                scale += std::fabs(dp[k]);
                scaleL += std::fabs(c[k]);
            }
        }
        EXPECT_EQ(moved, imp.tracerContacts);
        EXPECT_GT(moved, 1000u);
        const Vec3 jt = imp.linear - imp.linearFromVortons, lt = imp.angular - imp.angularFromVortons;
        for (int k = 0; k < 3; ++k) {
            // Float report of a double sum, minus a float: 1e-6 of the sum of |terms| (measured ~1e-8).
            EXPECT_NEAR(jt[k], -P[k], 1e-6 * scale);
            EXPECT_NEAR(lt[k], -L[k], 1e-6 * scaleL);
        }
        std::printf(
            "VALIDATION case=tracer_exchange_%s impulse=[%.6g %.6g %.6g] minus_tracer_dp=[%.6g %.6g %.6g]\n",
            ToString(shape), jt.x, jt.y, jt.z, -P[0], -P[1], -P[2]);
        ExpectNothingInside(*a, "after the step");
    }
}

// Heat: Sum C_p dT_p equals the reported heat, and C_b dT_b = -heat, and nothing overshoots.
TEST(Bodies, HeatBookkeeping) {
    Settings set = QuietSettings();
    set.heat = true;
    set.diffusivity = 0.0f;  // heat PSE off: the body is the only heat source
    auto sim = test::MakeSim(set, Slab({-0.7f, -0.7f, -0.7f}, {0.7f, 0.7f, 0.7f}, 1500, 0.0f));
    BodyDesc d;
    d.mode = BodyMode::Fixed;
    d.radius = 0.35f;
    d.temperature = 600;
    d.heatCapacity = 5.0f;  // small: the no-crossing limit takes over
    d.conductivity = 50.0f;
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(d, &h).ok());
    const float cp = set.combustionConstants.specificHeat;
    double total = 0;
    for (int k = 0; k < 10; ++k) {
        const std::vector<float> t0 = sim->GetImpl().vortons.temperature;
        BodyState b0;
        sim->GetBodyState(h, &b0);
        ASSERT_TRUE(sim->Step(1.0f / 30).ok());
        BodyState b1;
        BodyImpulse imp;
        sim->GetBodyState(h, &b1);
        sim->GetBodyImpulse(h, &imp);
        const std::vector<float> t1 = sim->GetImpl().vortons.temperature;
        const Span<const float> r = sim->VortonRadii();
        double q = 0;
        float hottest = 0;
        for (std::size_t i = 0; i < t1.size(); ++i) {
            q += double(set.ambientDensity) * cp * 4.0 / 3.0 * kPi * double(r[i]) * r[i] * r[i] *
                 (double(t1[i]) - t0[i]);
            hottest = std::max(hottest, t1[i]);
        }
        EXPECT_NEAR(imp.heat, q, 1e-9 * std::fabs(q) + 1e-12);
        // The body's float temperature: C_b dT_b = -Q to the float spacing of T_b (600 K: 6e-5 K).
        EXPECT_NEAR(d.heatCapacity * (double(b1.temperature) - b0.temperature), -q, d.heatCapacity * 1.2e-4);
        EXPECT_GE(b1.temperature, hottest);  // no crossing
        total += q;
    }
    EXPECT_GT(total, 0.0);
    EXPECT_NEAR(sim->Bodies()[0].heatTotal, total, 1e-9 * total);
}

// A vorton and tracer lattice that starts partly inside a sphere and a rotated box: after one step nothing
// is inside; in the first step of a dynamic body in empty fluid v = g (m - rho0 V) / m dt exactly.
TEST(Bodies, ParticlesPushedOutAndFirstStepBuoyancy) {
    Settings set = QuietSettings();
    auto sim =
        test::MakeSim(set, Slab({-1, -1, -1}, {1, 1, 1}, 2000, 1.0f), Tracers({-1, -1, -1}, {1, 1, 1}, 8000));
    BodyDesc s;
    s.position = {-0.4f, 0, 0};
    s.radius = 0.3f;
    s.mode = BodyMode::Fixed;
    BodyDesc b = s;
    b.shape = BodyShape::Box;
    b.position = {0.5f, 0.1f, 0};
    b.halfExtents = {0.2f, 0.35f, 0.15f};
    b.orientation = detail::Normalized(Quat{0.7f, 0.2f, 0.5f, 0.1f});
    ASSERT_TRUE(sim->AddBody(s).ok());
    ASSERT_TRUE(sim->AddBody(b).ok());
    for (int k = 0; k < 3; ++k) {
        ASSERT_TRUE(sim->Step(1.0f / 30).ok());
        ExpectNothingInside(*sim, "pushed out");
    }
    Settings g = test::BasicSettings(VelocityMethod::DirectVortons, 1);
    for (float m : {0.1f, 0.01f}) {
        auto empty = test::MakeSim(g, {});
        BodyDesc d;
        d.mass = m;
        BodyHandle h;
        ASSERT_TRUE(empty->AddBody(d, &h).ok());
        ASSERT_TRUE(empty->Step(0.1f).ok());
        BodyState st;
        empty->GetBodyState(h, &st);
        const double expect = -10.0 * (m - g.ambientDensity * BodyVolume(d)) / m * 0.1;  // analytic
        EXPECT_NEAR(st.velocity.z, expect, 1e-6 * std::fabs(expect)) << "mass " << m;
        EXPECT_NEAR(st.position.z, expect * 0.1, 1e-6 * std::fabs(expect)) << "semi-implicit: x += v(new) dt";
    }
}

// The density the buoyancy samples: a lattice of vortons at 250 K gives rho0 T0 / T at the body's centre.
TEST(Bodies, BuoyancySamplesVortonDensity) {
    Settings set = QuietSettings();
    set.heat = true;
    set.diffusivity = 0;
    auto sim = test::MakeSim(set, {});
    std::vector<VortonDesc> v;
    const float h = 0.1f;
    for (int k = -8; k < 8; ++k)
        for (int j = -8; j < 8; ++j)
            for (int i = -8; i < 8; ++i) {
                VortonDesc d;
                d.position = {(i + 0.5f) * h, (j + 0.5f) * h, (k + 0.5f) * h};
                d.radius = h * float(std::cbrt(3.0 / (4.0 * kPi)));
                d.temperature = 250.0f;
                v.push_back(d);
            }
    ASSERT_TRUE(sim->AddVortons(v).ok());
    ASSERT_TRUE(sim->Step(1e-4f).ok());  // fits the grid
    BodyDesc b;
    b.radius = 0.2f;
    const double rho = detail::SampleBodyDensity(detail::BodyStageOf(sim->GetImpl()), b);
    // Expected 1.2 kg/m^3 (rho0 T0 / T); the tent-kernel sum over a lattice of the grid's spacing is a
    // partition of unity up to the lattice/grid offset: a few percent.
    EXPECT_NEAR(rho, 1.2, 0.05);
    Settings noHeat = QuietSettings();
    auto plain = test::MakeSim(noHeat, {});
    EXPECT_EQ(detail::SampleBodyDensity(detail::BodyStageOf(plain->GetImpl()), b), 1.0);
}

TEST(Bodies, KinematicMovesWithItsVelocityFixedStays) {
    auto sim = test::MakeSim(QuietSettings(), Slab({-1, -1, -1}, {1, 1, 1}, 500, 1.0f));
    BodyDesc k;
    k.mode = BodyMode::Kinematic;
    k.velocity = {1, 2, 3};
    k.angularVelocity = {0, 0, 5};
    BodyDesc f;
    f.mode = BodyMode::Fixed;
    f.position = {0.5f, 0, 0};
    f.angularVelocity = {0, 0, 5};
    BodyHandle hk, hf;
    ASSERT_TRUE(sim->AddBody(k, &hk).ok());
    ASSERT_TRUE(sim->AddBody(f, &hf).ok());
    ASSERT_TRUE(sim->Step(0.1f).ok());
    BodyState sk, sf;
    sim->GetBodyState(hk, &sk);
    sim->GetBodyState(hf, &sf);
    EXPECT_EQ(sk.position, (Vec3{0.1f, 0.2f, 0.3f}));
    EXPECT_EQ(sk.velocity, (Vec3{1, 2, 3}));  // never changed by the fluid
    EXPECT_GT(sk.orientation.z, 0.2f);        // rotated by 5 rad/s * 0.1 s about z
    EXPECT_EQ(sf.position, (Vec3{0.5f, 0, 0}));
    EXPECT_EQ(sf.orientation.w, 1.0f);
    EXPECT_EQ(sf.angularVelocity, (Vec3{0, 0, 5}));
}

TEST(Bodies, SceneFileBodiesAndErrors) {
    const char* good = R"({"bodies": [{"shape": "box", "center": [1, 2, 3], "half_extents": [0.1, 0.2, 0.3],
        "orientation": [1, 0, 0, 1], "mode": "kinematic", "mass": 2, "velocity": [1, 0, 0],
        "angular_velocity": [0, 1, 0], "temperature": 350, "boundary_gain": 0.2, "spin": 0.5}]})";
    io::Scene scene;
    Status st = io::ParseScene(good, "good.json", &scene);
    ASSERT_TRUE(st.ok()) << st.message;
    ASSERT_EQ(scene.bodies.size(), 1u);
    EXPECT_EQ(scene.bodies[0].shape, BodyShape::Box);
    EXPECT_EQ(scene.bodies[0].mode, BodyMode::Kinematic);
    EXPECT_EQ(scene.bodies[0].halfExtents.z, 0.3f);
    EXPECT_EQ(scene.bodies[0].orientation.z, 1.0f);
    EXPECT_EQ(scene.bodies[0].boundaryGain, 0.2f);
    const std::pair<const char*, const char*> bad[] = {
        {R"({"bodies": [{"shape": "cone"}]})", "$.bodies[0].shape"},
        {R"({"bodies": [{"colour": "red"}]})", "$.bodies[0].colour: unknown key"},
        {R"({"bodies": [{"radius": -1}]})", "$.bodies[0].radius"},
        {R"({"bodies": [{"shape": "box", "radius": 1}]})", "$.bodies[0].radius"},
        {R"({"bodies": [{"half_extents": [1, 1, 1]}]})", "$.bodies[0].half_extents"},
        {R"({"bodies": [{"shape": "box", "orientation": [0, 0, 0, 0]}]})", "$.bodies[0].orientation"},
        {R"({"bodies": [{"mode": "fixed", "velocity": [1, 0, 0]}]})", "$.bodies[0].velocity"},
        {R"({"bodies": [{}, {"mode": "floating"}]})", "$.bodies[1].mode"},
        {R"({"bodies": [{"boundary_gain": 1.5}]})", "$.bodies[0].boundary_gain"},
        {R"({"bodies": {"shape": "sphere"}})", "$.bodies"},
    };
    for (const auto& b : bad) {
        io::Scene s;
        st = io::ParseScene(b.first, "bad.json", &s);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << b.first;
        EXPECT_NE(st.message.find(b.second), std::string::npos) << st.message;
    }
    // Every body scene parses, creates its bodies and derives the tracer volume from its boxes.
    for (const char* name : {"projectile", "projectile-spiral", "spinning-sphere", "sphere-in-tube",
                             "flow-past-ball", "stratified-ball", "hot-ball", "fire-lifts-ball"}) {
        io::Scene s;
        st = io::LoadScene(name, &s);
        ASSERT_TRUE(st.ok()) << st.message;
        auto sim = io::CreateSimulation(s, 500, 2000, &st);
        ASSERT_TRUE(sim) << st.message;
        EXPECT_EQ(sim->BodyCount(), 1u) << name;
        if (s.tracers.size() && s.settings.tracerVolume == 0) {
            EXPECT_GT(sim->GetSettings().tracerVolume, 0.0f) << name;
        }
    }
}

TEST(Bodies, StatsLineReportsBodies) {
    const std::string stats = "/tmp/vorton_test_bodies_" + std::to_string(::getpid()) + ".jsonl";
    const test::CliResult r = test::RunCli(
        "--scene projectile --steps 5 --vortons 300 --tracers 2000 --no-render --quiet --stats " + stats);
    if (r.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream f(stats);
    std::string line, last;
    int lines = 0;
    while (std::getline(f, line)) {
        last = line;
        ++lines;
    }
    std::remove(stats.c_str());
    EXPECT_EQ(lines, 5);
    for (const char* key : {"\"bodies\":[{\"id\":1", "\"position\":[", "\"velocity\":[",
                            "\"angular_velocity\":[", "\"impulse\":[", "\"angular_impulse\":["})
        EXPECT_NE(last.find(key), std::string::npos) << key << " in " << last;
}

// The body stage finds each body's touching tracers among candidates marked by the flow pass plus the
// tracers earlier bodies moved; that must be exactly the full sweep's answer. Two overlapping bodies (a
// tracer the first projects out can land inside the second) and a moving one (so there is a flow).
TEST(Bodies, TracerContactCandidatesEqualTheFullSweep) {
    Settings set = QuietSettings();
    const auto vortons = Slab({-1, -1, -1}, {1, 1, 1}, 400, 3.0f);
    const auto tracers = Tracers({-0.7f, -0.7f, -0.7f}, {0.7f, 0.7f, 0.7f}, 30000);
    auto sim = test::MakeSim(set, vortons, tracers);
    BodyDesc a, b;
    a.radius = 0.35f;
    a.position = {-0.15f, 0.0f, 0.0f};
    a.velocity = {0.5f, 0.0f, 0.0f};
    a.mode = BodyMode::Kinematic;
    // The box overlaps the sphere's +x cap, but its bounding sphere misses the sphere's centre: tracers
    // near that centre are no candidates of the box, yet the sphere projects some of them into it.
    b.shape = BodyShape::Box;
    b.halfExtents = {0.3f, 0.1f, 0.1f};
    b.position = {0.45f, 0.0f, 0.0f};
    b.mode = BodyMode::Fixed;
    ASSERT_TRUE(sim->AddBody(a).ok());
    ASSERT_TRUE(sim->AddBody(b).ok());
    detail::BodyStage s = detail::BodyStageOf(sim->GetImpl());  // the stage's sub-steps by hand, before any step
    detail::AdvectByBodyFlows(s, 1.0f / 30);
    const float mass = detail::TracerMass(s);
    std::size_t total = 0;
    for (std::size_t k = 0; k < s.bodies.size(); ++k) {
        const BodyDesc& body = s.bodies[k].desc;
        detail::PrepareTracerContacts(s, body, detail::kMaskedBodies);  // index beyond the mask: full sweep
        const std::vector<std::uint32_t> sweep = s.bodyScratch.tracerContacts;
        detail::PrepareTracerContacts(s, body, k);
        EXPECT_EQ(s.bodyScratch.tracerContacts, sweep) << "body " << k;
        total += sweep.size();
        detail::CollideTracers(s, body, mass);
    }
    EXPECT_GT(total, 500u);  // both bodies have contacts
}
