// SPDX-License-Identifier: MIT
// Body physics (issue 5, SPEC §7): particles never inside a body over whole scene runs, drag, Magnus
// deflection, a spinning sphere swirling the fluid, buoyancy (heavy sinks, light rises, neutral stays in
// its layer of a stratified fluid), and a host-driven kinematic body that behaves like the dynamic one.
// Each bound is justified where it is asserted; the measured values are printed as VALIDATION lines.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Still fluid: zero-vorticity vortons (the boundary layer needs vortons to shed into) and tracers filling
// the same box; the tracer volume is the box volume over their count (the fluid mass they stand for).
std::unique_ptr<Simulation> StillFluid(Vec3 mn, Vec3 mx, int vortons, int tracers, Settings s) {
    NoiseBoxDesc d;
    d.min = mn;
    d.max = mx;
    d.count = vortons;
    d.magnitude = 0.0f;
    std::vector<VortonDesc> v;
    EXPECT_TRUE(MakeNoiseBox(d, &v).ok());
    std::vector<Vec3> t;
    if (tracers > 0) {
        EXPECT_TRUE(MakeTracerBox(mn, mx, tracers, &t).ok());
    }
    const Vec3 e = mx - mn;
    if (tracers > 0) s.tracerVolume = e.x * e.y * e.z / float(t.size());
    return test::MakeSim(s, v, t);
}

Settings Quiet(int threads = 2) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid, threads);
    s.gravity = {0, 0, 0};
    return s;
}

double Norm(Vec3 v) {
    return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
}

// Minimum over bodies and particles of |x - c| - R (spheres), in double.
double MinClearance(const Simulation& sim) {
    double m = 1e300;
    for (const BodyInfo& b : sim.Bodies())
        for (const Vec3Span& s : {sim.VortonPositions(), sim.TracerPositions()})
            for (std::size_t i = 0; i < s.size(); ++i) {
                const Vec3 x = s[i];
                const double d[3] = {double(x.x) - b.desc.position.x, double(x.y) - b.desc.position.y,
                                     double(x.z) - b.desc.position.z};
                m = std::min(m, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) - b.desc.radius);
            }
    return m;
}

void NothingInsideOverRun(const std::string& name, long vortons, long tracers, int steps) {
    io::Scene scene;
    Status st = io::LoadScene(name, &scene);
    ASSERT_TRUE(st.ok()) << st.message;
    scene.settings.threads = 2;
    auto sim = io::CreateSimulation(scene, vortons, tracers, &st);
    ASSERT_TRUE(sim) << st.message;
    double worst = 1e300;
    std::uint64_t contacts = 0;
    for (int k = 0; k < steps; ++k) {
        const StepStatus ss = sim->Step(scene.dt);
        ASSERT_TRUE(ss.ok()) << ss.status.message;
        const double c = MinClearance(*sim);
        // Strictly outside: centres are kept at least a clearance (1e-4 R) beyond the surface.
        ASSERT_GT(c, 0.0) << name << ": a particle centre is inside the body after step " << k + 1;
        worst = std::min(worst, c);
        for (const BodyInfo& b : sim->Bodies())
            contacts += b.impulse.vortonContacts + b.impulse.tracerContacts;
    }
    EXPECT_GT(contacts, 10u) << "the run must actually push particles";
    std::printf("VALIDATION case=%s_nothing_inside steps=%d min_clearance=%.3g contacts=%llu\n", name.c_str(),
                steps, worst, static_cast<unsigned long long>(contacts));
}

}  // namespace

TEST(BodyPhysics, NoParticleInsideOverTheProjectileRun) {
    NothingInsideOverRun("projectile", 1000, 6000, 150);
}

TEST(BodyPhysics, NoParticleInsideOverTheFlowPastBallRun) {
    NothingInsideOverRun("flow-past-ball", -1, -1, 150);
}

// A dense ball (15x the fluid) shot through still fluid slows down at every step. The drag coefficient
// C_d = 2 m |dv/dt| / (rho0 A v^2) is printed.
TEST(BodyPhysics, ProjectileSlowsMonotonicallyThroughStillFluid) {
    auto sim = StillFluid({-1.0f, -0.8f, -0.8f}, {3.0f, 0.8f, 0.8f}, 4000, 20000, Quiet());
    BodyDesc b;
    b.radius = 0.2f;
    b.mass = 0.5f;
    b.position = {-0.6f, 0, 0};
    b.velocity = {4, 0, 0};
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(b, &h).ok());
    const float dt = 1.0f / 60;
    double prev = 4.0, cdSum = 0;
    int n = 0;
    for (int k = 0; k < 45; ++k) {
        ASSERT_TRUE(sim->Step(dt).ok());
        BodyState s;
        sim->GetBodyState(h, &s);
        const double v = Norm(s.velocity);
        if (s.position.x > 2.7f) break;          // leaving the fluid box
        EXPECT_LT(v, prev) << "step " << k + 1;  // drag: strictly slower every step
        const double vm = 0.5 * (v + prev);
        cdSum += 2.0 * b.mass * (prev - v) / dt / (1.0 * kPi * b.radius * b.radius * vm * vm);
        ++n;
        prev = v;
    }
    ASSERT_GT(n, 20);
    const double cd = cdSum / n;
    // A real sphere at high Re has C_d ~ 0.5 (subcritical); the scheme's drag is the impulse of the shed
    // vorticity (the displacement flow carries the tracers around the ball, so they add little). Bounds: a
    // factor 8 either side of 1 (measured 2.1 here and 1.2 in flow past a fixed ball).
    EXPECT_GT(cd, 0.125);
    EXPECT_LT(cd, 8.0);
    std::printf("VALIDATION case=projectile_drag measured_cd=%.3f steps=%d final_speed=%.3f (from 4)\n", cd,
                n, prev);
}

namespace {

// Lateral position (along e) of a ball shot along +x through still fluid with spin Omega_z.
double ShotDeflection(float spinZ, Vec3* finalVelocity) {
    auto sim = StillFluid({-1.0f, -1.0f, -1.0f}, {3.0f, 1.0f, 1.0f}, 4000, 20000, Quiet());
    BodyDesc b;
    b.radius = 0.2f;
    b.mass = 0.2f;
    b.position = {-0.6f, 0, 0};
    b.velocity = {4, 0, 0};
    b.angularVelocity = {0, 0, spinZ};
    BodyHandle h;
    EXPECT_TRUE(sim->AddBody(b, &h).ok());
    for (int k = 0; k < 45; ++k) EXPECT_TRUE(sim->Step(1.0f / 60).ok());
    BodyState s;
    sim->GetBodyState(h, &s);
    *finalVelocity = s.velocity;
    return s.position.y;
}

}  // namespace

// Magnus: a ball moving along +x with spin +z is deflected along Omega x v = +y, with spin -z along -y. The
// lift comes from the impulse of the shed vorticity (impulse theorem); tracer friction alone would push the
// other way. Bounds: the mirrored runs agree in magnitude within 30 % (the vorton seeds are not mirror
// symmetric) and the deflection exceeds 5x that of the spin-free shot (the noise of the random seeds).
TEST(BodyPhysics, TransverseSpinDeflectsInTheMagnusDirection) {
    Vec3 vp, vm, v0;
    const double yp = ShotDeflection(20.0f, &vp), ym = ShotDeflection(-20.0f, &vm),
                 y0 = ShotDeflection(0.0f, &v0);
    EXPECT_GT(yp, 0.0);
    EXPECT_LT(ym, 0.0);
    EXPECT_GT(yp - ym, 10.0 * std::fabs(y0));
    EXPECT_NEAR(yp, -ym, 0.3 * (yp - ym) / 2);
    EXPECT_GT(vp.y, 0.0f);
    EXPECT_LT(vm.y, 0.0f);
    std::printf(
        "VALIDATION case=magnus_deflection spin=+-20rad/s v0=4m/s t=0.75s y_plus=%.4f y_minus=%.4f "
        "y_nospin=%.4f vy_plus=%.4f vy_minus=%.4f\n",
        yp, ym, y0, vp.y, vm.y);
}

// A fixed sphere spinning about +z in still fluid: the fluid next to it (tracers within 1.5 vorton radii of
// the surface near the equator) moves with the spin, and the body's angular impulse opposes the spin
// (friction). Bounds: the shell moves at >= 10 % of the surface speed Omega R and below it (measured ~50 %;
// the no-slip layer is at most the surface speed).
TEST(BodyPhysics, SpinningFixedSphereSwirlsTheFluidInItsSense) {
    io::Scene scene;
    Status st = io::LoadScene("spinning-sphere", &scene);
    ASSERT_TRUE(st.ok()) << st.message;
    scene.settings.threads = 2;
    auto sim = io::CreateSimulation(scene, -1, -1, &st);
    ASSERT_TRUE(sim) << st.message;
    const BodyDesc body = sim->Bodies()[0].desc;
    const double R = body.radius, omega = body.angularVelocity.z, band = 1.5 * sim->VortonRadii()[0];
    double swirl = 0, lz = 0;
    int samples = 0;
    for (int k = 0; k < 60; ++k) {
        ASSERT_TRUE(sim->Step(scene.dt).ok());
        lz += sim->Bodies()[0].impulse.angular.z;
        if (k < 10) continue;
        const Vec3Span x = sim->TracerPositions(), u = sim->TracerVelocities();
        for (std::size_t i = 0; i < x.size(); ++i) {
            const double rho = std::hypot(double(x[i].x), double(x[i].y));
            if (rho < R || rho > R + band || std::fabs(x[i].z) > band) continue;
            swirl += (double(x[i].x) * u[i].y - double(x[i].y) * u[i].x) / rho / (omega * R);
            ++samples;
        }
    }
    ASSERT_GT(samples, 1000);
    swirl /= samples;
    EXPECT_GT(swirl, 0.1);
    EXPECT_LT(swirl, 1.0);
    EXPECT_LT(lz, 0.0);  // the fluid brakes the spin
    std::printf(
        "VALIDATION case=spinning_sphere_swirl shell_speed_over_surface_speed=%.3f "
        "body_angular_impulse_z=%.4g\n",
        swirl, lz);
}

// Heavy ball sinks, light ball rises: F = g (m - rho0 V) with the fluid at rest. Each step moves it further
// the same way; the distance after 0.5 s lies between 20 % of the drag-free value a t^2 / 2 (drag and the
// shed layer's added mass slow it: measured 46 % heavy, 26 % light) and that value (+5 % for the
// semi-implicit Euler overshoot), a = g (1 - rho0 V / m).
TEST(BodyPhysics, HeavyBallSinksLightBallRises) {
    Settings s = Quiet();
    s.gravity = {0, 0, -10};
    for (double ratio : {2.0, 0.5}) {
        SCOPED_TRACE(ratio);
        auto sim = StillFluid({-1.0f, -1.0f, -2.0f}, {1.0f, 1.0f, 2.0f}, 3000, 12000, s);
        BodyDesc b;
        b.radius = 0.2f;
        b.mass = float(ratio * BodyVolume(b));
        BodyHandle h;
        ASSERT_TRUE(sim->AddBody(b, &h).ok());
        const double a = -10.0 * (1.0 - 1.0 / ratio);
        const float dt = 1.0f / 30;
        double prev = 0;
        for (int k = 0; k < 15; ++k) {
            ASSERT_TRUE(sim->Step(dt).ok());
            BodyState st;
            sim->GetBodyState(h, &st);
            if (a < 0)
                EXPECT_LT(st.position.z, prev) << "sinks at step " << k + 1;
            else
                EXPECT_GT(st.position.z, prev) << "rises at step " << k + 1;
            prev = st.position.z;
        }
        const double t = 15 * dt, free = 0.5 * a * t * t;
        EXPECT_GT(prev / free, 0.2);
        EXPECT_LT(prev / free, 1.05);
        std::printf("VALIDATION case=%s_ball density_ratio=%.1f displacement=%.4f drag_free=%.4f\n",
                    a < 0 ? "heavy" : "light", ratio, prev, free);
    }
}

// A ball neutrally buoyant in the middle layer of a three-layer stratified fluid (270 K / 300 K / 330 K,
// rho = rho0 T0 / T: 1.111 / 1 / 0.909 kg/m^3) released at rest 0.25 m inside the light top layer. It is
// heavier than the light fluid, sinks through the middle layer and is pushed back by the heavy bottom
// layer. Band: energy conservation for a ball starting at rest gives the deepest point where the work in
// the heavy layer cancels the work gained in the light one: 0.25 * 0.0909 / 0.111 = 0.20 m below the lower
// interface (-0.6); drag only shortens it; the density is smoothed over ~R/2 + one cell at each interface,
// so the band is [-0.6 - 0.20 - 0.10, z0 + 0.02]. The fluid's own buoyancy is off here so that the layers
// stay put (a finite stack in ambient fluid would rise and sink at its edges).
TEST(BodyPhysics, NeutralBallStaysInItsLayerOfAStratifiedFluid) {
    Settings s = Quiet();
    s.gravity = {0, 0, -10};
    s.heat = true;
    s.diffusivity = 0.0f;
    std::vector<VortonDesc> v;
    const struct {
        float z0, z1, t;
        int count;
    } layers[] = {{-1.6f, -0.6f, 270.0f, 1200}, {-0.6f, 0.6f, 300.0f, 1440}, {0.6f, 1.6f, 330.0f, 1200}};
    for (const auto& l : layers) {
        NoiseBoxDesc d;
        d.min = {-1.0f, -1.0f, l.z0};
        d.max = {1.0f, 1.0f, l.z1};
        d.count = l.count;
        d.magnitude = 0.0f;
        d.temperature = l.t;
        d.seed = std::uint64_t(l.count) + std::uint64_t(l.t);
        ASSERT_TRUE(MakeNoiseBox(d, &v).ok());
    }
    std::vector<Vec3> t;
    ASSERT_TRUE(MakeTracerBox({-1.0f, -1.0f, -1.6f}, {1.0f, 1.0f, 1.6f}, 8000, &t).ok());
    s.tracerVolume = 2.0f * 2.0f * 3.2f / float(t.size());
    auto sim = test::MakeSim(s, v, t);
    BodyDesc b;
    b.radius = 0.2f;
    b.mass = float(BodyVolume(b));  // neutral at rho0 (the middle layer)
    const float z0 = 0.85f;
    b.position = {0, 0, z0};
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(b, &h).ok());
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 120; ++k) {
        ASSERT_TRUE(sim->Step(1.0f / 30).ok());
        BodyState st;
        sim->GetBodyState(h, &st);
        lo = std::min(lo, double(st.position.z));
        hi = std::max(hi, double(st.position.z));
        ASSERT_GT(st.position.z, -0.9f) << "below the band at step " << k + 1;
        ASSERT_LT(st.position.z, z0 + 0.02f) << "above the band at step " << k + 1;
    }
    EXPECT_LT(lo, 0.58);  // it left the light layer (lower interface 0.6) for the middle one (measured 0.53)
    std::printf("VALIDATION case=stratified_neutral_ball z0=%.2f band=[-0.90,%.2f] visited=[%.3f,%.3f]\n", z0,
                z0 + 0.02, lo, hi);
}

// The host drives a kinematic ball along the trajectory of a dynamic one, the way a game engine that owns
// the rigid body would: before every step it sets the velocity the dynamic ball ends that step with (what
// its surface moves at during the implicit exchange) and the start pose that this velocity carries to the
// dynamic ball's end pose. The kinematic ball receives the reaction (its accumulated impulse opposes the
// motion and equals the dynamic ball's momentum change) and the fluid responds the same. The residual
// difference: the dynamic ball's own displacement flow uses its velocity before the fluid's impulse, the
// kinematic one the host's, which differ by the per-step velocity change (~2 % of the speed here). Bounds:
// accumulated impulses within 10 %, RMS difference of all vorton and tracer positions within 3 % of the
// ball's travel (measured 2-5 % and 1.3 %).
TEST(BodyPhysics, KinematicBodyFeelsTheReactionAndMatchesTheDynamicOne) {
    const Vec3 mn{-1.0f, -0.8f, -0.8f}, mx{2.0f, 0.8f, 0.8f};
    auto dyn = StillFluid(mn, mx, 3000, 12000, Quiet());
    auto kin = StillFluid(mn, mx, 3000, 12000, Quiet());
    BodyDesc b;
    b.radius = 0.2f;
    b.mass = 0.2f;
    b.position = {-0.5f, 0, 0};
    b.velocity = {3, 0, 0};
    b.angularVelocity = {0, 0, 10};
    BodyHandle hd, hk;
    ASSERT_TRUE(dyn->AddBody(b, &hd).ok());
    b.mode = BodyMode::Kinematic;
    ASSERT_TRUE(kin->AddBody(b, &hk).ok());
    const float dt = 1.0f / 60;
    Vec3 sumD{0, 0, 0}, sumK{0, 0, 0};
    double travel = 0, rms = 0;
    BodyState start, end;
    dyn->GetBodyState(hd, &start);
    for (int k = 0; k < 30; ++k) {
        BodyState d0, dn;
        dyn->GetBodyState(hd, &d0);
        ASSERT_TRUE(dyn->Step(dt).ok());
        dyn->GetBodyState(hd, &dn);
        BodyState k0 = dn;
        k0.position = d0.position + (d0.velocity - dn.velocity) * dt;
        k0.orientation = d0.orientation;
        ASSERT_TRUE(kin->SetBodyState(hk, k0).ok());
        ASSERT_TRUE(kin->Step(dt).ok());
        BodyImpulse jd, jk;
        dyn->GetBodyImpulse(hd, &jd);
        kin->GetBodyImpulse(hk, &jk);
        sumD += jd.linear;
        sumK += jk.linear;
        BodyState d1, k1;
        dyn->GetBodyState(hd, &d1);
        kin->GetBodyState(hk, &k1);
        EXPECT_LT(Norm(d1.position - k1.position), 1e-5)
            << "same pose at the end of the step (float round-off)";
        travel += Norm(d1.position - d0.position);
        double s2 = 0;
        std::size_t n = 0;
        for (const auto& pair : {std::make_pair(dyn->VortonPositions(), kin->VortonPositions()),
                                 std::make_pair(dyn->TracerPositions(), kin->TracerPositions())})
            for (std::size_t i = 0; i < pair.first.size(); ++i, ++n)
                s2 += std::pow(Norm(pair.first[i] - pair.second[i]), 2);
        rms = std::sqrt(s2 / double(n));
    }
    dyn->GetBodyState(hd, &end);
    const Vec3 dp = (end.velocity - start.velocity) * b.mass;
    EXPECT_LT(Dot(sumK, start.velocity), 0.0f) << "the reaction brakes the host's body";
    EXPECT_LT(Norm(sumK - sumD), 0.1 * Norm(sumD));
    EXPECT_LT(Norm(sumD - dp), 1e-3 * Norm(dp) + 1e-6)
        << "the dynamic ball's impulses are its momentum change";
    EXPECT_LT(rms, 0.03 * travel);
    std::printf(
        "VALIDATION case=kinematic_vs_dynamic impulse_kinematic=[%.4f %.4f %.4f] impulse_dynamic=[%.4f %.4f "
        "%.4f] "
        "rms_particle_diff=%.3g travel=%.3f\n",
        sumK.x, sumK.y, sumK.z, sumD.x, sumD.y, sumD.z, rms, travel);
}
