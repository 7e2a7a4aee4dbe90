// SPDX-License-Identifier: MIT
// Snapshots and replay (vorton/snapshot.h, docs/robustness.md): restore-then-step is bit-identical to the
// uninterrupted run over scenes with bodies, emitters, heat, combustion and sub-stepping; truncated,
// corrupted, foreign-version and incompatible snapshots are rejected with a clear message and leave the
// simulation unchanged; the demo's --save-every / --restore reproduce the uninterrupted hash.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::unique_ptr<Simulation> FromScene(const std::string& name, int threads, bool substeps, long vortons = 300,
                                      long tracers = 800) {
    io::Scene scene;
    Status st = io::LoadScene(name, &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    scene.settings.threads = threads;
    scene.settings.adaptiveSubsteps = substeps;
    auto sim = io::CreateSimulation(scene, vortons, tracers, &st);
    EXPECT_TRUE(sim) << name << ": " << st.message;
    return sim;
}

float SceneDt(const std::string& name) {
    io::Scene scene;
    EXPECT_TRUE(io::LoadScene(name, &scene).ok());
    return scene.dt;
}

std::vector<std::uint8_t> Save(const Simulation& sim) {
    std::vector<std::uint8_t> data;
    const Status st = sim.SaveSnapshot(&data);
    EXPECT_TRUE(st.ok()) << st.message;
    return data;
}

// Rewrites the header checksum after a deliberate edit (so the check behind it is reached).
void Reseal(std::vector<std::uint8_t>& d) {
    std::uint64_t h = 1469598103934665603ull;
    auto fnv = [&](const std::uint8_t* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            h ^= p[i];
            h *= 1099511628211ull;
        }
    };
    fnv(d.data(), 40);
    fnv(d.data() + 48, d.size() - 48);
    for (int i = 0; i < 8; ++i) d[40 + i] = std::uint8_t(h >> (8 * i));
}

}  // namespace

TEST(Snapshot, RestoreThenStepIsBitIdenticalAcrossScenes) {
    // ring: tree-grid + stretching; candle: vorton and tracer emitters, heat, combustion, kill by age;
    // projectile: a dynamic spinning body; hot-ball: body heat exchange; jet-ring: pulsed vorton emitter.
    // The uninterrupted run uses 2 threads, the restored one 1 (the thread count may differ).
    for (const char* name : {"ring", "candle", "projectile", "hot-ball", "jet-ring"}) {
        for (bool substeps : {false, true}) {
            const float dt = SceneDt(name);
            auto a = FromScene(name, 2, substeps);
            for (int k = 0; k < 6; ++k) ASSERT_TRUE(a->Step(dt).ok()) << name;
            const std::vector<std::uint8_t> snap = Save(*a);
            std::vector<std::uint64_t> expected;
            for (int k = 0; k < 6; ++k) {
                ASSERT_TRUE(a->Step(dt).ok()) << name;
                expected.push_back(a->StateHash());
            }
            // Into a fresh simulation of the same scene (whose own initial state is replaced).
            auto b = FromScene(name, 1, substeps);
            const Status st = b->RestoreSnapshot(snap.data(), snap.size());
            ASSERT_TRUE(st.ok()) << name << ": " << st.message;
            EXPECT_EQ(b->StepIndex(), 6u);
            for (int k = 0; k < 6; ++k) {
                ASSERT_TRUE(b->Step(dt).ok()) << name;
                EXPECT_EQ(b->StateHash(), expected[k]) << name << (substeps ? " substeps" : "") << " step " << 7 + k;
            }
            std::string where;
            EXPECT_TRUE(test::SameState(*a, *b, &where)) << name << ": " << where;
            EXPECT_EQ(a->EmitterCount(), b->EmitterCount());
            EXPECT_EQ(a->BodyCount(), b->BodyCount());
        }
    }
}

TEST(Snapshot, RollbackIntoTheSameSimulation) {
    auto sim = FromScene("candle", 2, true);
    const float dt = SceneDt("candle");
    for (int k = 0; k < 4; ++k) ASSERT_TRUE(sim->Step(dt).ok());
    const std::vector<std::uint8_t> snap = Save(*sim);
    const std::uint64_t at4 = sim->StateHash();
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(sim->Step(dt).ok());
    const std::uint64_t at9 = sim->StateHash();
    ASSERT_TRUE(sim->RestoreSnapshot(snap.data(), snap.size()).ok());
    EXPECT_EQ(sim->StateHash(), at4);
    for (int k = 0; k < 5; ++k) ASSERT_TRUE(sim->Step(dt).ok());
    EXPECT_EQ(sim->StateHash(), at9);
    // Saving twice gives the same bytes.
    EXPECT_EQ(Save(*sim), Save(*sim));
}

TEST(Snapshot, DamagedSnapshotsAreRejectedAndChangeNothing) {
    auto src = FromScene("projectile", 1, false);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(src->Step(1.0f / 30).ok());
    const std::vector<std::uint8_t> good = Save(*src);
    auto sim = FromScene("projectile", 1, false);
    ASSERT_TRUE(sim->Step(1.0f / 30).ok());
    const std::uint64_t before = sim->StateHash();
    auto rejected = [&](const std::vector<std::uint8_t>& d, const char* expect) {
        const Status st = sim->RestoreSnapshot(d.data(), d.size());
        EXPECT_EQ(st.code, StatusCode::InvalidArgument) << expect;
        EXPECT_TRUE(Contains(st.message, expect)) << "expected '" << expect << "' in: " << st.message;
        EXPECT_EQ(sim->StateHash(), before) << st.message;
    };
    // Truncated anywhere: in the header, in the payload, one byte short.
    for (std::size_t n : {std::size_t(0), std::size_t(7), std::size_t(47), std::size_t(48), good.size() / 3,
                          good.size() - 1})
        rejected(std::vector<std::uint8_t>(good.begin(), good.begin() + long(n)), "truncated");
    std::vector<std::uint8_t> d = good;
    d.push_back(0);
    rejected(d, "trailing bytes");
    // Corrupted: a flipped bit in the header or anywhere in the payload.
    d = good;
    d[0] ^= 1;
    rejected(d, "bad magic");
    for (std::size_t at : {std::size_t(60), good.size() / 2, good.size() - 3}) {
        d = good;
        d[at] ^= 0x10;
        rejected(d, "checksum mismatch");
    }
    // Another version, another layout (the checksum made valid again so the check behind it is reached).
    d = good;
    d[8] = 2;
    Reseal(d);
    rejected(d, "version 2 is not supported");
    d = good;
    d[16] ^= 1;
    Reseal(d);
    rejected(d, "layout differs");
    // Still restorable afterwards.
    ASSERT_TRUE(sim->RestoreSnapshot(good.data(), good.size()).ok());
    EXPECT_EQ(sim->StateHash(), src->StateHash());
}

TEST(Snapshot, SettingsMustMatchExceptThreads) {
    auto src = FromScene("ring", 2, false);
    ASSERT_TRUE(src->Step(1.0f / 30).ok());
    const std::vector<std::uint8_t> snap = Save(*src);
    struct Case {
        void (*edit)(io::Scene&);
        const char* expect;
    };
    const Case cases[] = {
        {[](io::Scene& s) { s.settings.viscosity = 0.02f; }, "settings.viscosity differs (snapshot 0, simulation 0.0199999996)"},
        {[](io::Scene& s) { s.settings.velocityMethod = VelocityMethod::Poisson; }, "settings.velocityMethod differs"},
        {[](io::Scene& s) { s.settings.maxVortons = 100000; }, "settings.maxVortons differs"},
        {[](io::Scene& s) { s.settings.adaptiveSubsteps = true; }, "settings.adaptiveSubsteps differs"},
        {[](io::Scene& s) { s.settings.gravity.z = -9.81f; }, "settings.gravity[2] differs"},
    };
    for (const Case& c : cases) {
        io::Scene scene;
        ASSERT_TRUE(io::LoadScene("ring", &scene).ok());
        c.edit(scene);
        Status st;
        auto sim = io::CreateSimulation(scene, 300, 800, &st);
        ASSERT_TRUE(sim) << st.message;
        const std::uint64_t before = sim->StateHash();
        st = sim->RestoreSnapshot(snap.data(), snap.size());
        EXPECT_EQ(st.code, StatusCode::InvalidArgument);
        EXPECT_TRUE(Contains(st.message, c.expect)) << st.message;
        EXPECT_EQ(sim->StateHash(), before);
    }
    auto eight = FromScene("ring", 8, false);
    EXPECT_TRUE(eight->RestoreSnapshot(snap.data(), snap.size()).ok());
    EXPECT_EQ(eight->StateHash(), src->StateHash());
}

TEST(Snapshot, FixedCapacityKeepsItsAddressesAcrossRestore) {
    Settings s = test::BasicSettings(VelocityMethod::TreeGrid);
    s.maxVortons = 2000;
    s.maxTracers = 5000;
    auto sim = test::MakeSim(s, test::StandardRing(500), std::vector<Vec3>(100, Vec3{0.1f, 0.2f, 0.3f}));
    ASSERT_TRUE(sim->Step(0.03f).ok());
    const std::vector<std::uint8_t> snap = Save(*sim);
    const float* px = sim->VortonPositions().x.data();
    const float* tx = sim->TracerPositions().x.data();
    ASSERT_TRUE(sim->Step(0.03f).ok());
    ASSERT_TRUE(sim->RestoreSnapshot(snap.data(), snap.size()).ok());
    EXPECT_EQ(sim->VortonPositions().x.data(), px);
    EXPECT_EQ(sim->TracerPositions().x.data(), tx);
}

TEST(Snapshot, NonFiniteStateIsNotSavedAndRestoreRecovers) {
    Settings s = test::BasicSettings(VelocityMethod::DirectVortons);
    s.stretching = true;
    s.stretchLimit = 0.0f;
    std::vector<VortonDesc> v = test::StandardRing(200);
    auto sim = test::MakeSim(s, v);
    ASSERT_TRUE(sim->Step(0.01f).ok());
    const std::vector<std::uint8_t> good = Save(*sim);
    const std::uint64_t h = sim->StateHash();
    // 1e30 vorticity: the stretching rate overflows float (omega^2 ~ 1e60).
    VortonDesc hot = v[0];
    hot.vorticity = {1e30f, 0.0f, 1e30f};
    hot.position = {0.9f, 0.1f, 0.05f};
    ASSERT_TRUE(sim->AddVortons(&hot, 1).ok());
    const StepStatus bad = sim->Step(0.01f);
    ASSERT_EQ(bad.status.code, StatusCode::NonFinite) << bad.status.message;
    std::vector<std::uint8_t> out;
    EXPECT_EQ(sim->SaveSnapshot(&out).code, StatusCode::NonFinite);
    EXPECT_EQ(sim->Step(0.01f).status.code, StatusCode::NonFinite);  // refuses to compute on NaN
    ASSERT_TRUE(sim->RestoreSnapshot(good.data(), good.size()).ok());
    EXPECT_EQ(sim->StateHash(), h);
    EXPECT_TRUE(sim->Step(0.01f).ok());
}

TEST(Snapshot, Files) {
    auto sim = FromScene("jet-ring", 1, true);
    for (int k = 0; k < 3; ++k) ASSERT_TRUE(sim->Step(1.0f / 30).ok());
    const std::string path = "/tmp/vorton_test_snapshot_" + std::to_string(::getpid()) + ".vsnap";
    ASSERT_TRUE(SaveSnapshotFile(*sim, path).ok());
    auto other = FromScene("jet-ring", 2, true);
    const Status st = RestoreSnapshotFile(other.get(), path);
    ASSERT_TRUE(st.ok()) << st.message;
    EXPECT_EQ(other->StateHash(), sim->StateHash());
    std::remove(path.c_str());
    const Status missing = RestoreSnapshotFile(other.get(), path);
    EXPECT_EQ(missing.code, StatusCode::IoError);
    EXPECT_TRUE(Contains(missing.message, path)) << missing.message;
    EXPECT_EQ(SaveSnapshotFile(*sim, "/nonexistent-dir/x.vsnap").code, StatusCode::IoError);
}

TEST(Snapshot, FieldListsCoverTheStructs) {
    // The snapshot lists Settings, EmitterDesc, BodyDesc and BodyImpulse field by field (src/core/snapshot.cpp,
    // snapshot_format.h). A new field changes these sizes: add it to the lists, then update the sizes here.
    EXPECT_EQ(sizeof(Settings), 196u);
    EXPECT_EQ(sizeof(EmitterDesc), 168u);
    EXPECT_EQ(sizeof(BodyDesc), 104u);
    EXPECT_EQ(sizeof(BodyImpulse), 64u);
}

TEST(Snapshot, DemoSaveEveryAndRestoreReproduceTheHash) {
    const std::string dir = "/tmp/vorton_test_snapdir_" + std::to_string(::getpid());
    const std::string common = "--scene projectile --vortons 300 --tracers 500 --no-render --quiet --hash";
    const test::CliResult full = test::RunCli(common + " --steps 8 --save-every 4 " + dir);
    if (full.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    ASSERT_EQ(full.exitCode, 0) << full.err;
    const std::string snap4 = dir + "/snapshot_000004.vsnap";
    ASSERT_TRUE(std::ifstream(snap4).good());
    ASSERT_TRUE(std::ifstream(dir + "/snapshot_000008.vsnap").good());
    // 4 more steps from step 4 end where the uninterrupted 8-step run ended.
    const test::CliResult resumed = test::RunCli(common + " --steps 4 --restore " + snap4);
    ASSERT_EQ(resumed.exitCode, 0) << resumed.err;
    EXPECT_EQ(test::LastLine(resumed.out), test::LastLine(full.out));
    // Bad snapshots and contradicting flags: exit 2 with the reason.
    const test::CliResult mismatch = test::RunCli(common + " --steps 1 --viscosity 0.5 --restore " + snap4);
    EXPECT_EQ(mismatch.exitCode, 2);
    EXPECT_TRUE(Contains(mismatch.err, "settings.viscosity differs")) << mismatch.err;
    const test::CliResult missing = test::RunCli(common + " --steps 1 --restore " + dir + "/none.vsnap");
    EXPECT_EQ(missing.exitCode, 2);
    EXPECT_TRUE(Contains(missing.err, "--restore")) << missing.err;
    {
        std::ofstream f(dir + "/junk.vsnap", std::ios::binary);
        f << "not a snapshot, but long enough to hold a header of forty-eight bytes";
    }
    const test::CliResult junk = test::RunCli(common + " --steps 1 --restore " + dir + "/junk.vsnap");
    EXPECT_EQ(junk.exitCode, 2);
    EXPECT_TRUE(Contains(junk.err, "bad magic")) << junk.err;
    for (const char* args : {"--save-every 0 /tmp", "--save-every 3", "--save-every 2 /proc/vorton-no",
                             "--compare direct-vortons,tree-grid --restore x.vsnap"}) {
        const test::CliResult r = test::RunCli(common + " --steps 1 " + args);
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
        EXPECT_TRUE(Contains(r.err, "--save-every") || Contains(r.err, "--compare")) << r.err;
    }
    std::system(("rm -rf " + dir).c_str());
}
