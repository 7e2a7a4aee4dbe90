// SPDX-License-Identifier: MIT
// Every built-in scene parses and runs without non-finite values; emitter and distribution keys are
// validated with messages naming the JSON path (docs/scene-format.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

bool AllFinite(Span<const float> s) {
    return std::all_of(s.begin(), s.end(), [](float v) { return std::isfinite(v); });
}
bool AllFinite(const Vec3Span& s) {
    return AllFinite(s.x) && AllFinite(s.y) && AllFinite(s.z);
}

Status Parse(const std::string& text) {
    io::Scene scene;
    return io::ParseScene(text, "test.json", &scene);
}

const std::set<std::string> kIssueScenes = {"jet-ring",      "vortex-sheet", "vortex-tube",
                                            "crossed-tubes", "heavy-ball",   "light-under-heavy",
                                            "plume",         "candle",       "large-flame"};

}  // namespace

TEST(Scenes, TheIssueScenesExist) {
    const std::vector<std::string> names = io::BuiltinScenes();
    const std::set<std::string> have(names.begin(), names.end());
    for (const std::string& n : kIssueScenes) EXPECT_TRUE(have.count(n)) << n;
    EXPECT_TRUE(have.count("ring"));
}

TEST(Scenes, EveryBuiltinSceneParsesAndRuns) {
    for (const std::string& name : io::BuiltinScenes()) {
        SCOPED_TRACE(name);
        io::Scene scene;
        const Status st = io::LoadScene(name, &scene);
        ASSERT_TRUE(st.ok()) << st.message;
        EXPECT_EQ(scene.name, name);  // the file's "name" matches its built-in name
        EXPECT_GT(scene.steps, 0);
        Status cs;
        auto sim = io::CreateSimulation(scene, -1, -1, &cs);
        ASSERT_TRUE(sim) << cs.message;
        // Emitter scenes start (nearly) empty: run long enough that the emitters have produced particles.
        const int steps = scene.emitters.empty() ? 4 : 12;
        for (int k = 0; k < steps; ++k) {
            const StepStatus ss = sim->Step(scene.dt);
            ASSERT_TRUE(ss.ok()) << "step " << k + 1 << ": " << ss.status.message;
        }
        EXPECT_TRUE(AllFinite(sim->VortonPositions()));
        EXPECT_TRUE(AllFinite(sim->VortonVorticity()));
        EXPECT_TRUE(AllFinite(sim->TracerPositions()));
        EXPECT_TRUE(AllFinite(sim->TracerVelocities()));
        EXPECT_GT(sim->VortonCount(), 0u);
        EXPECT_GT(sim->TracerCount(), 0u);
        // The issue-4 scenes stay within its budget (about 1000-4000 vortons, up to 50k tracers).
        if (kIssueScenes.count(name)) {
            EXPECT_LE(sim->VortonCount(), 4200u);
            EXPECT_LE(sim->TracerCount(), 50000u);
        }
        const TracerScalarSpans ts = sim->TracerScalars();
        EXPECT_EQ(ts.temperature.size(), scene.settings.heat ? sim->TracerCount() : 0u);
        EXPECT_EQ(ts.smoke.size(), scene.settings.combustion ? sim->TracerCount() : 0u);
        for (float t : ts.temperature) ASSERT_TRUE(std::isfinite(t) && t > 0) << t;
        for (auto s : {ts.fuel, ts.flame, ts.smoke})
            for (float v : s) ASSERT_TRUE(v >= 0.0f && v <= 1.0f + 1e-5f) << v;
    }
}

TEST(Scenes, IssueScenesStayBoundedOverTheirDefaultRun) {
    // The physics of every issue-4 scene over its full default run, without the (passive) tracers to keep
    // the test short. Measured peaks (2 threads): |u| 0.5-3.4 m/s, enstrophy 80-6740. A numerical blow-up
    // (stretching of a distorted particle set, explicit PSE beyond its limit) passed 1e6 within a few
    // seconds in the scene variants that were tuned away; the bounds, 3x the largest speed and 7x the
    // largest enstrophy measured, catch that while allowing the chaotic spread between builds.
    for (const std::string& name : kIssueScenes) {
        SCOPED_TRACE(name);
        io::Scene scene;
        ASSERT_TRUE(io::LoadScene(name, &scene).ok());
        scene.tracers.clear();
        std::vector<EmitterDesc> vortonEmitters;
        for (const EmitterDesc& e : scene.emitters)
            if (e.type == EmitterType::Vorton) vortonEmitters.push_back(e);
        scene.emitters = vortonEmitters;
        Status cs;
        auto sim = io::CreateSimulation(scene, -1, -1, &cs);
        ASSERT_TRUE(sim) << cs.message;
        double umax = 0, ens = 0;
        for (int k = 0; k < scene.steps; ++k) {
            const StepStatus ss = sim->Step(scene.dt);
            ASSERT_TRUE(ss.ok()) << "step " << k + 1 << ": " << ss.status.message;
            const Diagnostics d = sim->ComputeDiagnostics();
            umax = std::max(umax, d.maxSpeed);
            ens = std::max(ens, d.enstrophy);
        }
        std::printf("%-18s %4zu vortons after %d steps: peak |u| %.2f m/s, peak enstrophy %.0f\n",
                    name.c_str(), sim->VortonCount(), scene.steps, umax, ens);
        EXPECT_LT(umax, 10.0);
        EXPECT_LT(ens, 5e4);
    }
}

TEST(Scenes, DistributionsOfTheNewScenes) {
    // Sheet: Sum omega V = n x dU * length * width exactly (lattice of equal vortons).
    SheetDesc sh;
    sh.velocityJump = {2, 0, 0.5f};  // the normal part (0.5 along z) is dropped
    sh.length = 3;
    sh.width = 1;
    sh.thickness = 0.1f;
    sh.perturbation = 0.05f;
    sh.count = 1500;
    std::vector<VortonDesc> v;
    ASSERT_TRUE(MakeSheet(sh, 300, &v).ok());
    EXPECT_NEAR(double(v.size()), 1500.0, 150.0);  // count is approximate (lattice rounding), within 10 %
    double sum[3] = {0, 0, 0};
    for (const VortonDesc& d : v)
        for (int a = 0; a < 3; ++a)
            sum[a] += d.vorticity[a] * 4.18879020 * double(d.radius) * d.radius * d.radius;
    // n x dU = z x (2, 0, 0) = (0, 2, 0); times the area 3: 6 (float radii: 1e-5 relative).
    EXPECT_NEAR(sum[1], 6.0, 6e-5);
    EXPECT_NEAR(sum[0], 0.0, 1e-9);
    EXPECT_NEAR(sum[2], 0.0, 1e-9);

    // Tube: the circulation of the column is Gamma: Sum omega_axial V = Gamma * length.
    TubeDesc t;
    t.axis = {0, 1, 0};
    t.length = 2;
    t.circulation = 3;
    t.count = 2000;
    std::vector<VortonDesc> u;
    ASSERT_TRUE(MakeTube(t, 300, &u).ok());
    double ax = 0;
    for (const VortonDesc& d : u) ax += d.vorticity.y * 4.18879020 * double(d.radius) * d.radius * d.radius;
    EXPECT_NEAR(ax, 6.0, 6e-5);

    // Density blob: rho = rho0 T0 / T, so a peak excess of +0.5 is T = 200 K at the centre.
    GaussianBlobDesc b;
    b.densityExcess = 0.5f;
    b.count = 500;
    std::vector<VortonDesc> w;
    ASSERT_TRUE(MakeGaussianBlob(b, 300, &w).ok());
    ASSERT_FALSE(w.empty());
    for (const VortonDesc& d : w) {
        const double f = std::exp(-double(Dot(d.position, d.position)) / (double(b.radius) * b.radius));
        ASSERT_NEAR(d.temperature, 300.0 / (1.0 + 0.5 * f), 1e-3) << "f = " << f;  // float round-off only
        ASSERT_GT(d.temperature, 200.0f);
    }
}

TEST(Scenes, BadEmitterInputNamesTheJsonPath) {
    struct Case {
        const char* json;
        const char* path;
    };
    const Case cases[] = {
        {R"({"emitters": {"type": "tracer"}})", "$.emitters: expected a list"},
        {R"({"emitters": [{"rate": 5}]})", "$.emitters[0].type: missing emitter type"},
        {R"({"emitters": [{"type": "smoke"}]})", "$.emitters[0].type: unknown emitter type"},
        {R"({"emitters": [{"type": "tracer"}, {"type": "tracer", "rate": -3}]})",
         "$.emitters[1].rate: value -3 out of range"},
        {R"({"emitters": [{"type": "tracer", "max_age": "long"}]})",
         "$.emitters[0].max_age: expected a number"},
        {R"({"emitters": [{"type": "tracer", "vorticity": [1, 0, 0]}]})",
         "$.emitters[0].vorticity: unknown key"},
        {R"({"emitters": [{"type": "tracer", "min": [0, 0, 0], "max": [1, -1, 1]}]})",
         "$.emitters[0].max: must be >= min"},
        {R"({"emitters": [{"type": "tracer", "shape": "cone"}]})", "$.emitters[0].shape: unknown shape"},
        {R"({"emitters": [{"type": "tracer", "shape": "ring", "ring_radius": 0.5, "ring_width": 1.0}]})",
         "$.emitters[0].ring_width: must be < 2 ring_radius"},
        {R"({"emitters": [{"type": "tracer", "shape": "box", "ring_radius": 0.5}]})",
         "$.emitters[0].ring_radius: unknown key"},
        {R"({"emitters": [{"type": "tracer", "velocity_spread": [0, -1, 0]}]})",
         "$.emitters[0].velocity_spread[1]: a spread must be >= 0"},
        {R"({"emitters": [{"type": "tracer", "duty": 0}]})", "$.emitters[0].duty: must be > 0"},
        {R"({"emitters": [{"type": "vorton", "radius": 0}]})", "$.emitters[0].radius: value 0 out of range"},
        {R"({"emitters": [{"type": "vorton", "fuel": 0.9, "fuel_spread": 0.2}]})",
         "$.emitters[0].fuel_spread: fuel +- fuel_spread"},
        {R"({"emitters": [{"type": "vorton", "fuel": 0.7, "flame": 0.4}]})",
         "$.emitters[0].flame_spread: flame - flame_spread"},
        {R"({"emitters": [{"type": "vorton", "temperature": 100, "temperature_spread": 100}]})",
         "$.emitters[0].temperature_spread: must be < temperature"},
        {R"({"emitters": [{"type": "vorton", "vorticity": [1, "x", 0]}]})",
         "$.emitters[0].vorticity[1]: expected a finite number"},
        {R"({"vortons": [{"type": "gaussian-blob", "density": 0.2, "temperature": 10}]})",
         "$.vortons[0].density: give temperature or density"},
        {R"({"vortons": [{"type": "gaussian-blob", "density": -1}]})",
         "$.vortons[0].density: value -1 out of range"},
        {R"({"vortons": [{"type": "sheet", "normal": [0, 0, 1], "velocity_jump": [0, 0, 2]}]})",
         "$.vortons[0].velocity_jump: must have a non-zero component"},
        {R"({"vortons": [{"type": "sheet", "thickness": 0}]})",
         "$.vortons[0].thickness: value 0 out of range"},
        {R"({"vortons": [{"type": "tube", "axis": [0, 0, 0]}]})", "$.vortons[0].axis: must be non-zero"},
        {R"({"vortons": [{"type": "tube", "profile": "hollow"}]})", "$.vortons[0].profile: unknown profile"},
        {R"({"vortons": [{"type": "tube", "count": 0}]})", "$.vortons[0].count: value 0 out of range"},
    };
    for (const Case& c : cases) {
        const Status st = Parse(c.json);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << c.json;
        EXPECT_NE(st.message.find(std::string("test.json: ") + c.path), std::string::npos)
            << c.json << "\n  expected: " << c.path << "\n  got: " << st.message;
    }
    // A good emitter list parses into descriptions, seeds defaulting to the list index + 1.
    io::Scene scene;
    const Status ok = io::ParseScene(
        R"({"emitters": [{"type": "tracer", "rate": 12.5}, {"type": "vorton", "shape": "ring", "ring_radius": 0.3,
            "vorticity": [5, 0, 0], "max_age": 2, "period": 1, "duty": 0.5, "seed": 7}]})",
        "good.json", &scene);
    ASSERT_TRUE(ok.ok()) << ok.message;
    ASSERT_EQ(scene.emitters.size(), 2u);
    EXPECT_EQ(scene.emitters[0].type, EmitterType::Tracer);
    EXPECT_EQ(scene.emitters[0].rate, 12.5f);
    EXPECT_EQ(scene.emitters[0].seed, 1u);
    EXPECT_EQ(scene.emitters[1].shape, EmitterShape::Ring);
    EXPECT_EQ(scene.emitters[1].seed, 7u);
    EXPECT_EQ(scene.emitters[1].temperature, 300.0f);  // default: ambient
    EXPECT_EQ(scene.emitters[1].maxAge, 2.0f);
}

TEST(Scenes, CliRunsAnEmitterScene) {
    const std::string stats = "/tmp/vorton_test_scenes_" + std::to_string(::getpid()) + ".jsonl";
    const test::CliResult r =
        test::RunCli("--scene candle --steps 6 --remesh 0 --no-render --quiet --hash --stats " + stats);  // emission only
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
    EXPECT_EQ(lines, 6);
    // 260 vortons/s and 5000 tracers/s for 6 steps of 1/30 s: 52 and 1000 (carry-over exact; the scene's
    // dt 0.033333335 rounds to the float just above 1/30, so the running carry reaches 52 + 3e-6).
    EXPECT_NE(last.find("\"vortons\":52,"), std::string::npos) << last;
    EXPECT_NE(last.find("\"tracers\":1000,"), std::string::npos) << last;
    EXPECT_NE(last.find("\"capacity_reached\":false"), std::string::npos) << last;

    // A scene file with a tracer cap: the stats report when the emitter is stopped.
    const std::string scene = "/tmp/vorton_test_scenes_cap_" + std::to_string(::getpid()) + ".json";
    {
        std::ofstream s(scene);
        s << R"({"name": "cap", "simulation": {"dt": 0.1, "max_tracers": 25},
                 "vortons": [{"type": "ring", "count": 200}],
                 "emitters": [{"type": "tracer", "rate": 100}]})";
    }
    const test::CliResult c =
        test::RunCli("--scene " + scene + " --steps 3 --no-render --quiet --stats " + stats);
    std::remove(scene.c_str());
    ASSERT_EQ(c.exitCode, 0) << c.err;  // capacity is not an error
    std::ifstream g(stats);
    std::vector<std::string> rows;
    while (std::getline(g, line)) rows.push_back(line);
    std::remove(stats.c_str());
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_NE(rows[1].find("\"capacity_reached\":false"), std::string::npos) << rows[1];  // 20 of 25
    EXPECT_NE(rows[2].find("\"capacity_reached\":true"), std::string::npos) << rows[2];   // 10 wanted, 5 fit
    EXPECT_NE(rows[2].find("\"tracers\":25,"), std::string::npos) << rows[2];
}

// Fuzzing regression (fuzz_scene): a tracer box 6.7e17 m long and ~1 m thin asked the lattice for ~1e12
// points along its length (15 GB and minutes for count = 200). The spacing now comes from the axes that hold
// one: the lattice has about `count` points for any aspect ratio. Bounds: rounding each axis count to the
// nearest integer gives at most 1.5^3 = 3.4x and at least count / 3.4 points; a cube is within 30 %.
TEST(Scenes, TracerBoxLatticeHasAboutCountPointsForAnyAspectRatio) {
    struct Case {
        Vec3 mn, mx;
        int count;
    };
    const Case cases[] = {{{-6.7e17f, -1.5f, -0.4f}, {1.5f, 1.5f, 0.4f}, 200},
                          {{0, 0, 0}, {1e6f, 1e-3f, 1e-3f}, 1000},
                          {{0, 0, 0}, {10, 10, 1e-4f}, 5000},
                          {{-1, -1, -1}, {1, 1, 1}, 8000},
                          {{0, 0, 0}, {1, 0, 0}, 50}};
    for (const Case& c : cases) {
        std::vector<Vec3> t;
        ASSERT_TRUE(MakeTracerBox(c.mn, c.mx, c.count, &t).ok());
        SCOPED_TRACE(c.count);
        EXPECT_GE(double(t.size()), c.count / 3.4);
        EXPECT_LE(double(t.size()), c.count * 3.4);
        for (const Vec3& p : t)
            for (int a = 0; a < 3; ++a) ASSERT_TRUE(p[a] >= c.mn[a] && p[a] <= c.mx[a]);
    }
    std::vector<Vec3> cube;
    ASSERT_TRUE(MakeTracerBox({-1, -1, -1}, {1, 1, 1}, 8000, &cube).ok());
    EXPECT_NEAR(double(cube.size()), 8000.0, 0.3 * 8000.0);
}

// The vorton generators place their lattice with the spacing volume / count. A ring or tube far thinner,
// shorter or longer than that spacing used to run for minutes (ring core 1e-5 of its radius: 1.5e8 lattice
// cells; 1e-9: 3e13), return no vortons without a word (ring core 1e-4, tube 1e5 long) or 580x the count (a
// tube 1e-5 long): now an error that names the fields, returned at once; ordinary shapes are unchanged.
TEST(Scenes, ExtremeShapesAreRefusedWithTheirFieldsNamedInsteadOfHangingOrComingOutEmpty) {
    auto ring = [](float core) {
        RingDesc r;
        r.radius = 1.0f;
        r.coreRadius = core;
        r.count = 1000;
        std::vector<VortonDesc> v;
        const Status st = MakeRing(r, 300.0f, &v);
        EXPECT_TRUE(st.ok() || v.empty()) << "nothing is appended on error";
        return st;
    };
    auto tube = [](float length) {
        TubeDesc t;
        t.length = length;
        t.coreRadius = 1.0f;
        t.count = 1000;
        std::vector<VortonDesc> v;
        const Status st = MakeTube(t, 300.0f, &v);
        EXPECT_TRUE(st.ok() || v.empty());
        return st;
    };
    for (float core : {1e-4f, 1e-5f, 1e-9f, 1e-30f}) {
        const Status st = ring(core);
        EXPECT_FALSE(st.ok()) << core;
        EXPECT_NE(st.message.find("ring.core_radius"), std::string::npos) << st.message;
    }
    for (float length : {1e5f, 1e-5f, 1e-30f, 1e30f}) {
        const Status st = tube(length);
        EXPECT_FALSE(st.ok()) << length;
        EXPECT_NE(st.message.find("tube.core_radius"), std::string::npos) << st.message;
    }
    SheetDesc sheet;
    sheet.length = 1e-10f;
    sheet.width = 1e-10f;
    sheet.thickness = 1e10f;
    sheet.count = 1000;
    std::vector<VortonDesc> v;
    const Status st = MakeSheet(sheet, 300.0f, &v);
    EXPECT_FALSE(st.ok());
    EXPECT_NE(st.message.find("sheet.thickness"), std::string::npos) << st.message;
    // Ordinary shapes still give about their count (the lattice's rounding: within 2x here).
    EXPECT_TRUE(ring(0.1f).ok());
    EXPECT_TRUE(tube(2.0f).ok());
    RingDesc thin;
    thin.radius = 1.0f;
    thin.coreRadius = 0.02f;
    thin.count = 4000;
    std::vector<VortonDesc> rv;
    ASSERT_TRUE(MakeRing(thin, 300.0f, &rv).ok());
    EXPECT_GT(double(rv.size()), 4000 / 2.0);
    EXPECT_LT(double(rv.size()), 4000 * 2.0);
}
