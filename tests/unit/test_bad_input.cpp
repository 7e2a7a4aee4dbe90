// SPDX-License-Identifier: MIT
// Bad input gets a clear error naming the field and the value, through the API, scene files and the CLI
// (exit 2); nothing is half-applied.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST(BadInput, SettingsNameTheField) {
    Settings s;
    s.mollify = kNaN;
    Status st = Validate(s);
    EXPECT_FALSE(st.ok());
    EXPECT_TRUE(Contains(st.message, "mollify")) << st.message;
    s = Settings{};
    s.viscosity = -1;
    st = Validate(s);
    EXPECT_TRUE(Contains(st.message, "viscosity") && Contains(st.message, "-1")) << st.message;
    s = Settings{};
    s.velocityMethod = VelocityMethod(42);
    EXPECT_FALSE(Validate(s).ok());
    s = Settings{};
    s.gravity.y = kInf;
    st = Validate(s);
    EXPECT_TRUE(Contains(st.message, "gravity[1]")) << st.message;
    Status cs;
    EXPECT_EQ(Simulation::Create(s, &cs), nullptr);
    EXPECT_EQ(cs.code, StatusCode::InvalidArgument);
}

TEST(BadInput, VortonsAreAllOrNothing) {
    auto sim = test::MakeSim(test::BasicSettings(VelocityMethod::DirectVortons), {});
    std::vector<VortonDesc> v(3);
    v[1].position.x = kNaN;
    Status st = sim->AddVortons(v);
    EXPECT_EQ(st.code, StatusCode::InvalidArgument);
    EXPECT_TRUE(Contains(st.message, "vortons[1].position")) << st.message;
    EXPECT_EQ(sim->VortonCount(), 0u);
    v[1].position.x = 0;
    v[2].radius = -0.5f;
    st = sim->AddVortons(v);
    EXPECT_TRUE(Contains(st.message, "vortons[2].radius = -0.5")) << st.message;
    EXPECT_EQ(sim->VortonCount(), 0u);
    v[2].radius = 0.1f;
    v[0].vorticity.z = kInf;
    EXPECT_FALSE(sim->AddVortons(v).ok());
    std::vector<Vec3> t = {{0, 0, 0}, {kInf, 0, 0}};
    st = sim->AddTracers(t);
    EXPECT_TRUE(Contains(st.message, "tracers[1]")) << st.message;
    EXPECT_EQ(sim->TracerCount(), 0u);
}

TEST(BadInput, StepRejectsBadDtAndLeavesStateUnchanged) {
    auto sim = test::MakeSim(test::BasicSettings(VelocityMethod::DirectVortons), test::StandardRing(200));
    const std::uint64_t h = sim->StateHash();
    for (float dt : {0.0f, -0.1f, kNaN, kInf}) {
        const StepStatus st = sim->Step(dt);
        EXPECT_EQ(st.status.code, StatusCode::InvalidArgument);
        EXPECT_TRUE(Contains(st.status.message, "dt")) << st.status.message;
        EXPECT_EQ(sim->StateHash(), h);
    }
}

TEST(BadInput, DistributionsNameTheField) {
    std::vector<VortonDesc> v;
    RingDesc r;
    r.count = -5;
    EXPECT_TRUE(Contains(MakeRing(r, 300, &v).message, "ring.count = -5"));
    r = RingDesc{};
    r.coreRadius = 2.0f;
    EXPECT_TRUE(Contains(MakeRing(r, 300, &v).message, "core_radius"));
    EXPECT_TRUE(v.empty());
}

TEST(BadInput, SceneFilesNameTheJsonPath) {
    struct Case {
        const char* json;
        const char* expect;
    };
    const Case cases[] = {
        {"{\"vortons\": [ {\"type\": \"ring\", \"count\": -3} ]}", "$.vortons[0].count"},
        {"{\"vortons\": [ {\"type\": \"ring\", \"radius\": \"big\"} ]}", "$.vortons[0].radius"},
        {"{\"vortons\": [ {\"type\": \"donut\"} ]}", "$.vortons[0].type"},
        {"{\"simulation\": {\"velocity\": \"magic\"}}", "$.simulation.velocity"},
        {"{\"simulation\": {\"dt\": -1}}", "$.simulation.dt"},
        {"{\"simulation\": {\"viscostiy\": 0.1}}", "$.simulation.viscostiy: unknown key"},
        {"{\"vortons\": [ {\"type\": \"single\", \"vortons\": [{\"position\": [0, 0], \"vorticity\": [0,0,1]}]} ]}",
         "$.vortons[0].vortons[0].position"},
        {"{\"vortons\": [ {\"type\": \"ring\", \"center\": [0, 1e999, 0]} ]}", "'1e999'"},
        {"{\"vortons\": [ ", "malformed JSON"},
        {"[1, 2]", "expected an object"},
    };
    for (const Case& c : cases) {
        io::Scene scene;
        const Status st = io::ParseScene(c.json, "test.json", &scene);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << c.json;
        EXPECT_TRUE(Contains(st.message, c.expect)) << c.json << " -> " << st.message;
    }
    // A file holding only vortons is valid: every other key has a default.
    io::Scene scene;
    EXPECT_TRUE(io::ParseScene("{\"vortons\": [{\"type\": \"ring\"}]}", "min.json", &scene).ok());
}

TEST(BadInput, CliExitsTwoWithAMessageNamingTheFlag) {
    struct Case {
        const char* args;
        const char* expect;
    };
    const Case cases[] = {
        {"--dt 0", "--dt 0"},
        {"--dt -1", "--dt -1"},
        {"--dt nan", "--dt nan"},
        {"--velocity warp", "--velocity warp"},
        {"--vortons -4", "--vortons -4"},
        {"--mollify banana", "--mollify banana"},
        {"--threads x", "--threads x"},
        {"--scene no-such-scene", "no-such-scene"},
        {"--frobnicate", "--frobnicate"},
        {"--steps", "--steps"},
        {"--scene /tmp/vorton_bad_scene.json", "$.vortons[0].radius"},
    };
    {
        std::ofstream f("/tmp/vorton_bad_scene.json");
        f << "{\"vortons\": [{\"type\": \"ring\", \"radius\": -1}]}";
    }
    for (const Case& c : cases) {
        const test::CliResult r = test::RunCli(std::string(c.args) + " --no-render --steps 1");
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.err;
        EXPECT_TRUE(Contains(r.err, c.expect)) << c.args << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one-line message: " << r.err;
    }
}

TEST(Cli, HashIsTheLastLine) {
    const test::CliResult r = test::RunCli("--scene ring --steps 3 --vortons 500 --tracers 100 --no-render --hash --quiet");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string last = test::LastLine(r.out);
    ASSERT_EQ(last.size(), 12u + 16u) << last;
    EXPECT_EQ(last.substr(0, 12), "state-hash: ");
    for (char c : last.substr(12)) EXPECT_TRUE((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')) << last;
}
