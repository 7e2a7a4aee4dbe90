// SPDX-License-Identifier: MIT
// Failure modes (issue 7 items 1-3): a forced NaN is reported as NonFinite naming the step and the stage
// and never propagates (the CLI exits 3); absurd time steps neither hang nor crash; every rejected call,
// scene key and flag names the field and the value and leaves the simulation unchanged (CLI exit 2).
#include <fstream>
#include <limits>

#include "hardcase.h"
#include "scene.h"

using namespace vorton;

namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string WriteScene(const std::string& name, const std::string& json) {
    const std::string path = "/tmp/vorton_hard_" + std::to_string(::getpid()) + "_" + name + ".json";
    std::ofstream(path) << json;
    return path;
}

// Two vortons close enough to stretch each other; |omega| = 1e30 squares to inf in float.
const char* kHotScene = R"({"simulation": {"stretch_limit": 0, "viscosity": 0, "steps": 5},
  "vortons": [{"type": "single", "vortons": [
     {"position": [0, 0, 0], "vorticity": [1e30, 0, 1e30], "radius": 0.1},
     {"position": [0.05, 0.02, 0], "vorticity": [0, 1e30, 0], "radius": 0.1}]}]})";

// The state saves, restores and keeps its hash (the fuzz findings below made one of these fail).
void ExpectSnapshotRoundTrip(Simulation& sim) {
    std::vector<std::uint8_t> snap;
    ASSERT_TRUE(sim.SaveSnapshot(&snap).ok());
    const std::uint64_t hash = sim.StateHash();
    const Status restored = sim.RestoreSnapshot(snap.data(), snap.size());
    ASSERT_TRUE(restored.ok()) << restored.message;
    EXPECT_EQ(sim.StateHash(), hash);
}

}  // namespace

TEST(HardFailure, ForcedNaNIsReportedWhereItAppears) {
    // Vorticity 1e30 with the stretch limit off: the stretching rate overflows to inf; the check after the
    // stage reports it and the state is refused from then on (no stage ever computes with a NaN input).
    io::Scene scene;
    ASSERT_TRUE(io::ParseScene(kHotScene, "hot.json", &scene).ok());
    Status st;
    auto sim = io::CreateSimulation(scene, -1, -1, &st);
    ASSERT_TRUE(sim) << st.message;
    const StepStatus bad = sim->Step(1.0f / 30);
    ASSERT_EQ(bad.status.code, StatusCode::NonFinite);
    EXPECT_TRUE(Contains(bad.status.message, "non-finite vorton vorticity #")) << bad.status.message;
    EXPECT_TRUE(Contains(bad.status.message, "at step 1 after stage 'stretching'")) << bad.status.message;
    const std::uint64_t h = sim->StateHash();
    const StepStatus again = sim->Step(1.0f / 30);
    EXPECT_EQ(again.status.code, StatusCode::NonFinite);
    EXPECT_TRUE(Contains(again.status.message, "unusable since an earlier step")) << again.status.message;
    EXPECT_EQ(sim->StateHash(), h);  // refused: nothing ran
    std::vector<std::uint8_t> snap;
    EXPECT_EQ(sim->SaveSnapshot(&snap).code, StatusCode::NonFinite);
    // With sub-stepping the message names the sub-step too.
    Settings s = scene.settings;
    s.adaptiveSubsteps = true;
    auto split = test::MakeSim(s, {scene.vortons[0].singles.begin(), scene.vortons[0].singles.end()});
    const StepStatus sb = split->Step(1.0f / 30);
    ASSERT_EQ(sb.status.code, StatusCode::NonFinite);
    EXPECT_TRUE(Contains(sb.status.message, "(sub-step 1 of ")) << sb.status.message;
}

TEST(HardFailure, CliExitsThreeOnNonFinite) {
    const std::string path = WriteScene("hot", kHotScene);
    const test::CliResult r = test::RunCli("--scene " + path + " --no-render --quiet");
    if (r.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_TRUE(Contains(r.err, "non-finite") && Contains(r.err, "after stage 'stretching'")) << r.err;
    std::remove(path.c_str());
}

TEST(HardFailure, AbsurdTimeStepsNeitherHangNorCrash) {
    // Any finite dt is valid input. A huge one moves particles far or overflows: each step must return Ok
    // with a finite state or NonFinite, in bounded time (PSE sub-steps are capped at 1024 and the emitter
    // count is bounded by the capacity, src/physics/pse.cpp, src/particles/emitters.cpp).
    for (float dt : {1e3f, 1e10f, 1e30f, std::numeric_limits<float>::max()}) {
        Settings s = hard::Robust();
        s.heat = true;
        s.maxTracers = 5000;
        std::vector<VortonDesc> ring = test::StandardRing(200);
        auto sim = test::MakeSim(s, ring, {{0.1f, 0.1f, 0.1f}});
        EmitterDesc e;
        e.rate = 1e9f;  // rate * dt particles wanted: the capacity stops it
        ASSERT_TRUE(sim->AddEmitter(e).ok());
        for (int k = 0; k < 3; ++k) {
            const StepStatus st = sim->Step(dt);
            ASSERT_TRUE(st.ok() || st.status.code == StatusCode::NonFinite) << dt << ": " << st.status.message;
            if (!st.ok()) break;
            EXPECT_TRUE(hard::StateFinite(*sim)) << dt;
            EXPECT_LE(sim->TracerCount(), 5000u);
            EXPECT_TRUE(st.capacityReached);
        }
    }
}

TEST(HardFailure, RejectedCallsChangeNothing) {
    Settings s = hard::Robust();
    s.maxVortons = 300;
    s.maxTracers = 100;
    auto sim = test::MakeSim(s, test::StandardRing(250), std::vector<Vec3>(50, Vec3{0.2f, 0.0f, 0.1f}));
    EmitterHandle em;
    ASSERT_TRUE(sim->AddEmitter(EmitterDesc{}, &em).ok());
    BodyHandle body;
    BodyDesc bd;
    bd.position = {0, 0, 2};
    ASSERT_TRUE(sim->AddBody(bd, &body).ok());
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(sim->Step(1.0f / 30).ok());
    const std::uint64_t h = sim->StateHash();
    const std::size_t nv = sim->VortonCount(), nt = sim->TracerCount();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<VortonDesc> many(100);
    std::vector<VortonDesc> oneBad(3);
    oneBad[2].radius = 0.0f;
    BodyDesc badBody;
    badBody.mass = 0.0f;
    EmitterDesc badEmitter;
    badEmitter.rate = -1.0f;
    BodyState badState;
    badState.position.y = nan;
    badState.temperature = 300.0f;
    const std::uint8_t junk[64] = {1, 2, 3};
    struct Case {
        const char* what;
        Status st;
        const char* expect;
    };
    const Case cases[] = {
        {"null vortons", sim->AddVortons(nullptr, 5), "vortons: null pointer with count 5"},
        {"bad radius", sim->AddVortons(oneBad), "vortons[2].radius = 0"},
        {"over capacity", sim->AddVortons(many), "exceed settings.maxVortons = 300"},
        {"null tracers", sim->AddTracers(nullptr, 2), "tracers: null pointer"},
        {"tracers over capacity", sim->AddTracers(std::vector<Vec3>(60)), "exceed settings.maxTracers = 100"},
        {"emitter", sim->AddEmitter(badEmitter), "emitter.rate = -1"},
        {"body", sim->AddBody(badBody), "body.mass = 0"},
        {"body state", sim->SetBodyState(body, badState), "body.position[1] = nan"},
        {"unknown body", sim->SetBodyState(BodyHandle{99}, BodyState{}), "body handle 99"},
        {"remove body", sim->RemoveBody(BodyHandle{99}), "body handle 99"},
        {"remove emitter", sim->RemoveEmitter(EmitterHandle{77}), "emitter handle 77"},
        {"dt 0", sim->Step(0.0f).status, "dt = 0"},
        {"dt nan", sim->Step(nan).status, "dt = nan"},
        {"snapshot", sim->RestoreSnapshot(junk, sizeof junk), "snapshot: bad magic"},
    };
    for (const Case& c : cases) {
        EXPECT_FALSE(c.st.ok()) << c.what;
        EXPECT_TRUE(Contains(c.st.message, c.expect)) << c.what << ": " << c.st.message;
    }
    EXPECT_EQ(sim->StateHash(), h);
    EXPECT_EQ(sim->VortonCount(), nv);
    EXPECT_EQ(sim->TracerCount(), nt);
    EXPECT_EQ(sim->EmitterCount(), 1u);
    EXPECT_EQ(sim->BodyCount(), 1u);
}

TEST(HardFailure, SettingsAndSceneKeysNameFieldAndValue) {
    struct SettingsCase {
        void (*set)(Settings&);
        const char* expect;
    };
    const SettingsCase sc[] = {
        {[](Settings& s) { s.maxVortons = 3000000000u; }, "settings.maxVortons = 3e+09"},
        {[](Settings& s) { s.maxTracers = (1u << 30) + 1; }, "settings.maxTracers"},
        {[](Settings& s) { s.buoyancy = true; }, "settings.buoyancy"},  // contradictory: needs heat
        {[](Settings& s) { s.ambientDensity = 0.0f; }, "settings.ambientDensity = 0"},
        {[](Settings& s) { s.threads = -1; }, "settings.threads = -1"},
    };
    for (const SettingsCase& c : sc) {
        Settings s;
        c.set(s);
        const Status st = Validate(s);
        EXPECT_TRUE(Contains(st.message, c.expect)) << st.message;
    }
    struct SceneCase {
        const char* json;
        const char* expect;
    };
    const SceneCase cases[] = {
        {R"({"simulation": {"max_substeps": 0}})", "$.simulation.max_substeps"},
        {R"({"simulation": {"substep_cfl": -1}})", "$.simulation.substep_cfl"},
        {R"({"simulation": {"substep_gradient": 1e999}})", "1e999"},
        {R"({"simulation": {"adaptive_substeps": "yes"}})", "$.simulation.adaptive_substeps: expected true or false"},
        {R"({"simulation": {"max_vortons": 3000000000}})", "$.simulation.max_vortons"},
        {R"({"simulation": {"buoyancy": true, "heat": false}})", "$.simulation.heat: false contradicts"},
        {R"({"emitters": [{"type": "vorton", "rate": -5}]})", "$.emitters[0].rate"},
        {R"({"bodies": [{"shape": "cone"}]})", "$.bodies[0].shape"},
    };
    for (const SceneCase& c : cases) {
        io::Scene scene;
        const Status st = io::ParseScene(c.json, "t.json", &scene);
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << c.json;
        EXPECT_TRUE(Contains(st.message, c.expect)) << c.json << " -> " << st.message;
    }
    // Counts above the scene's capacity fail to load (nothing half-built is returned).
    io::Scene scene;
    ASSERT_TRUE(io::ParseScene(R"({"simulation": {"max_vortons": 100}, "vortons": [{"type": "ring", "count": 400}]})",
                               "cap.json", &scene)
                    .ok());
    Status st;
    EXPECT_EQ(io::CreateSimulation(scene, -1, -1, &st), nullptr);
    EXPECT_EQ(st.code, StatusCode::CapacityReached);
    EXPECT_TRUE(Contains(st.message, "exceed settings.maxVortons = 100")) << st.message;
}

TEST(HardFailure, CliFlagsNameFlagAndValue) {
    const std::string cap = WriteScene("cap", R"({"simulation": {"max_vortons": 100}, "vortons": [{"type": "ring", "count": 50}]})");
    struct Case {
        std::string args, expect;
    };
    const Case cases[] = {
        {"--theta nan", "--theta nan"},         {"--viscosity inf", "--viscosity inf"},
        {"--gravity 1,nan,0", "--gravity 1,nan,0"}, {"--buoyancy 1e40", "--buoyancy 1e40"},
        {"--diffusivity -1", "--diffusivity -1"}, {"--size 0x10", "--size 0x10"},
        {"--tracers -1", "--tracers -1"},       {"--every 0", "--every 0"},
        {"--pathlines -2", "--pathlines -2"},   {"--camera sideways", "--camera sideways"},
        {"--leaf huge", "--leaf huge"},         {"--poisson-bc open", "--poisson-bc open"},
        {"--integrator rk4", "--integrator rk4"}, {"--substeps -3", "--substeps -3"},
        {"--save-every 0 /tmp/x", "--save-every 0"}, {"--restore /nonexistent.vsnap", "--restore"},
        {"--scene " + cap + " --vortons 500", "exceed settings.maxVortons = 100"},
    };
    for (const Case& c : cases) {
        const test::CliResult r = test::RunCli(c.args + " --no-render --steps 1");
        if (r.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
        EXPECT_EQ(r.exitCode, 2) << c.args << ": " << r.err;
        EXPECT_TRUE(Contains(r.err, c.expect)) << c.args << " -> " << r.err;
    }
    std::remove(cap.c_str());
}

// Fuzzing regression (fuzz_api, UBSan): a vorton radius of 3e19 m is valid, but its core squared
// overflows float, so the Poisson solver's mollification width became t = inf and ceil(3 sqrt(t)) was
// converted to int (undefined behaviour). Every method must step such a state to a finite result or
// report it; the sanitizer build (tools/ci-sanitize.sh) checks there is no UB on the way.
TEST(HardFailure, HugeVortonRadiusStaysDefinedForEveryMethod) {
    for (VelocityMethod m : {VelocityMethod::Poisson, VelocityMethod::TreeGrid, VelocityMethod::DirectGrid,
                             VelocityMethod::TreeVortons, VelocityMethod::DirectVortons}) {
        Settings s;
        s.velocityMethod = m;
        s.threads = 1;
        s.adaptiveSubsteps = true;
        std::vector<VortonDesc> v;
        RingDesc ring;
        ring.count = 200;
        MakeRing(ring, s.ambientTemperature, &v);
        VortonDesc huge;
        huge.position = {0.5f, 0.0f, 0.0f};
        huge.vorticity = {0.0f, 1.0f, 0.0f};
        huge.radius = 3e19f;
        v.push_back(huge);
        Status st;
        auto sim = Simulation::Create(s, &st);
        ASSERT_TRUE(sim) << st.message;
        ASSERT_TRUE(sim->AddVortons(v).ok());
        for (int k = 0; k < 3; ++k) {
            const StepStatus r = sim->Step(1.0f / 30);
            ASSERT_TRUE(r.ok() || r.status.code == StatusCode::NonFinite) << ToString(m) << ": " << r.status.message;
            if (!r.ok()) break;
            for (float x : sim->VortonPositions().x) ASSERT_TRUE(std::isfinite(x)) << ToString(m);
        }
    }
}

// Fuzzing regression (fuzz_api): a dynamic body spinning at 1e25 rad/s overflowed the squares in the
// quaternion normalisation, the orientation became exactly zero (finite, so no check fired) and the
// snapshot of that state was refused on restore. Now normalised by the largest component first.
TEST(HardFailure, HugeBodySpinKeepsAUnitOrientationAndARestorableSnapshot) {
    Settings s;
    s.threads = 1;
    std::vector<VortonDesc> v;
    RingDesc ring;
    ring.count = 100;
    MakeRing(ring, s.ambientTemperature, &v);
    Status st;
    auto sim = Simulation::Create(s, &st);
    ASSERT_TRUE(sim) << st.message;
    ASSERT_TRUE(sim->AddVortons(v).ok());
    BodyDesc b;
    b.position = {3.0f, 0.0f, 0.0f};
    b.angularVelocity = {1e25f, -3e24f, 2e25f};
    BodyHandle h;
    ASSERT_TRUE(sim->AddBody(b, &h).ok());
    const StepStatus r = sim->Step(1.0f / 30);
    if (!r.ok()) {
        EXPECT_EQ(r.status.code, StatusCode::NonFinite) << r.status.message;  // reported, not hidden
        return;
    }
    BodyState state;
    ASSERT_TRUE(sim->GetBodyState(h, &state).ok());
    const Quat q = state.orientation;
    EXPECT_NEAR(double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z, 1.0, 1e-5);
    ExpectSnapshotRoundTrip(*sim);
}

// Fuzzing regression (fuzz_api): particles spread over 1e37 m saturate two derived scalars — the mollified
// core L·h (L = 100) and the automatic tracer volume with a body present — to inf. The step was fine (a core
// covering everything gives the same field) but the snapshot of that state was refused on restore. Both are
// now capped at the largest float: the state must save, restore and keep its hash.
TEST(HardFailure, SaturatedScalarsKeepTheSnapshotRestorable) {
    Settings s;
    s.threads = 1;
    s.mollify = 100.0f;
    std::vector<VortonDesc> v;
    std::vector<Vec3> t;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            for (int k = 0; k < 5; ++k) {
                const Vec3 x{1e37f * float(i - 2), 1e37f * float(j - 2), 1e37f * float(k - 2)};
                VortonDesc d;
                d.position = x;
                d.vorticity = {0.0f, 0.0f, 1.0f};
                v.push_back(d);
                t.push_back(x * 10.0f);
            }
    Status st;
    auto sim = Simulation::Create(s, &st);
    ASSERT_TRUE(sim) << st.message;
    ASSERT_TRUE(sim->AddVortons(v).ok());
    ASSERT_TRUE(sim->AddTracers(t).ok());
    BodyDesc b;
    b.mode = BodyMode::Fixed;
    b.position = {5e36f, 5e36f, 5e36f};
    ASSERT_TRUE(sim->AddBody(b).ok());
    const StepStatus r = sim->Step(1.0f / 30);
    ASSERT_TRUE(r.ok()) << r.status.message;
    ExpectSnapshotRoundTrip(*sim);
}
