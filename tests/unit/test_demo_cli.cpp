// SPDX-License-Identifier: MIT
// vorton-demo's command line as a user meets it (issue 17): every flag of --help either takes effect or
// is an error (exit 2) that says why; --video makes a movie ffprobe agrees with; --version, --list-scenes;
// the tools/plot_stats.py command the demo prints after a --stats run works.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <unistd.h>

#include "scene.h"
#include "test_util.h"

namespace fs = std::filesystem;
using vorton::test::CliResult;
using vorton::test::RunCli;

namespace {

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string Scratch(const std::string& what) {
    return "/tmp/vorton_test_cli_" + std::to_string(::getpid()) + "_" + what;
}

// Runs a shell command, returns its stdout (stderr discarded) and exit code.
std::string Shell(const std::string& cmd, int* code = nullptr) {
    std::string out;
    if (FILE* p = ::popen((cmd + " 2>/dev/null").c_str(), "r")) {
        char buf[512];
        while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
        const int st = ::pclose(p);
        if (code) *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    }
    return out;
}

bool Have(const std::string& program) { return Shell("command -v " + program).size() > 0; }

std::string Hash(const CliResult& r) { return vorton::test::LastLine(r.out); }

std::size_t CountFiles(const std::string& dir) {
    std::size_t n = 0;
    std::error_code ec;
    for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); ++it) ++n;
    return n;
}

// Width and height from a PNG's IHDR (bytes 16..23, big-endian).
std::pair<int, int> PngSize(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    unsigned char h[24] = {};
    f.read(reinterpret_cast<char*>(h), 24);
    if (!f || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
    auto be = [&](int o) { return int(h[o]) << 24 | int(h[o + 1]) << 16 | int(h[o + 2]) << 8 | int(h[o + 3]); };
    return {be(16), be(20)};
}

// A small, quick ring run: 300 vortons, 200 tracers, 3 steps (about 0.1 s). A flag may be given once only,
// so the cases that set --steps, --vortons or --tracers themselves start from kRing without it.
const std::string kRing = "--scene ring --quiet";
const std::string kCounts = " --vortons 300 --tracers 200";
const std::string kBase = kRing + kCounts + " --steps 3";
const std::string kSim = kBase + " --no-render --hash";

}  // namespace

// Every flag of --help has a case here; a new flag without a case fails this test.
TEST(DemoCli, EveryHelpFlagTakesEffectOrSaysWhy) {
    const CliResult help = RunCli("--help");
    if (help.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    ASSERT_EQ(help.exitCode, 0);
    std::set<std::string> helpFlags;
    const std::regex flagAtLineStart(R"(\n  (--[a-z-]+))");
    for (std::sregex_iterator it(help.out.begin(), help.out.end(), flagAtLineStart), end; it != end; ++it)
        helpFlags.insert((*it)[1]);
    // The parser's own tables generate --help; 36 flags when this test was written (grows with new flags).
    EXPECT_GE(helpFlags.size(), 36u) << help.out;

    const std::string baseline = Hash(RunCli(kSim));
    ASSERT_EQ(baseline.rfind("state-hash: ", 0), 0u) << baseline;
    const std::string heatBase = "--scene hot-ball --vortons 300 --tracers 200 --steps 3 --quiet --no-render --hash";
    const std::string heatBaseline = Hash(RunCli(heatBase));
    const std::string dir = Scratch("flags");
    fs::remove_all(dir);
    fs::create_directories(dir);

    std::set<std::string> covered;
    // The flag changes the state hash of the small ring run (against `against`, the plain run's hash).
    auto changesHash = [&](const std::string& flag, const std::string& args, const std::string& base = kSim,
                           const std::string* against = nullptr) {
        covered.insert(flag);
        const CliResult r = RunCli(base + " " + args);
        EXPECT_EQ(r.exitCode, 0) << args << ": " << r.err;
        EXPECT_NE(Hash(r), against ? *against : baseline) << args << ": same hash as without the flag";
    };
    // The flag is refused on this run, with a message naming it and the reason.
    auto refused = [&](const std::string& args, const std::string& expect, const std::string& base = kSim) {
        const CliResult r = RunCli(base + " " + args);
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.out << r.err;
        EXPECT_TRUE(Contains(r.err, expect)) << args << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one-line message: " << r.err;
    };
    auto other = [&](const std::string& flag) { covered.insert(flag); };

    // --- Simulation flags (SettingFlags): each changes the hash, or is refused where it cannot act. ---
    changesHash("--steps", "--steps 4", kRing + kCounts + " --no-render --hash");
    changesHash("--dt", "--dt 0.02");
    changesHash("--velocity", "--velocity direct-vortons");
    changesHash("--mollify", "--mollify off");
    changesHash("--theta", "--theta 0.2");
    refused("--theta 0.2 --velocity poisson", "--theta 0.2: velocity is poisson");
    changesHash("--leaf", "--leaf original");
    refused("--leaf original --velocity direct-vortons", "--leaf original: velocity is direct-vortons");
    const std::string poisson = Hash(RunCli(kSim + " --velocity poisson"));
    changesHash("--poisson-bc", "--velocity poisson --poisson-bc tight", kSim, &poisson);
    refused("--poisson-bc tight", "--poisson-bc tight: velocity is tree-grid; only poisson");
    changesHash("--regrid", "--regrid pic");
    refused("--regrid pic --velocity tree-vortons", "--regrid pic: velocity is tree-vortons");
    // The presets: the defaults are the long-run configuration, so --long-run acts on a scene that chose
    // otherwise (here the classic pipeline, scene key "classic") and is refused where it would do nothing.
    changesHash("--classic", "--classic");  // vorton::UseClassicDevices
    refused("--classic --long-run", "--classic and --long-run: choose one preset");
    refused("--long-run", "--long-run: the scene already runs the long-run configuration (the defaults)");
    {
        const std::string file = dir + "/classic_ring.json";
        std::ofstream(file) << R"({"name": "classic-ring", "simulation": {"dt": 0.033333333, "classic": true},
            "vortons": [{"type": "ring", "radius": 1.0, "core_radius": 0.2, "profile": "gaussian",
                         "circulation": 4.0, "count": 300}],
            "tracers": [{"type": "box", "min": [-1.5, -1.5, -0.4], "max": [1.5, 1.5, 0.4], "count": 200}]})";
        const std::string classic = "--scene " + file + " --quiet --steps 3 --no-render --hash";
        const std::string classicHash = Hash(RunCli(classic));
        changesHash("--long-run", "--long-run", classic, &classicHash);
        refused("--classic", "--classic: the scene already runs the classic pipeline", classic);
    }
    {
        // At the scene's 4000 vortons (at 300 the core is already within 1.5 lattice spacings: nothing to
        // account for, distributions.cpp); auto is on with remeshing (the defaults), so "off" acts.
        const std::string full = kRing + " --tracers 200 --steps 1 --no-render --hash";
        const std::string fullHash = Hash(RunCli(full));
        changesHash("--core-accounting", "--core-accounting off", full, &fullHash);
    }
    refused("--core-accounting sideways", "--core-accounting sideways: expected on, off or auto");
    refused("--core-accounting on", "--core-accounting on: the scene has no Gaussian ring or tube",
            "--scene projectile --quiet --no-render --steps 1 --vortons 300 --tracers 200");
    changesHash("--integrator", "--integrator midpoint");
    changesHash("--integrator", "--integrator euler");  // the defaults: vorton-midpoint
    changesHash("--remesh", "--remesh 1");
    {
        const std::string remeshBase = kSim + " --remesh 1";
        const std::string remeshHash = Hash(RunCli(remeshBase));
        changesHash("--remesh-spacing", "--remesh-spacing 0.2", remeshBase, &remeshHash);
        changesHash("--remesh-threshold", "--remesh-threshold 0.05", remeshBase, &remeshHash);
        changesHash("--remesh-drop", "--remesh-drop 0.05", remeshBase, &remeshHash);
        changesHash("--remesh-filter", "--remesh-filter 1", remeshBase, &remeshHash);
        changesHash("--remesh-growth", "--remesh-growth 1", remeshBase, &remeshHash);
        changesHash("--smagorinsky", "--smagorinsky 0.3", remeshBase, &remeshHash);  // default 0.17
        refused("--remesh-filter 1", "--remesh-filter 1: remeshing is off in this scene; turn it on with --remesh K",
                kSim + " --remesh 0");
        const std::string sfsBase = remeshBase + " --smagorinsky 0.5";
        const std::string sfsHash = Hash(RunCli(sfsBase));
        changesHash("--sfs-model", "--sfs-model wale", sfsBase, &sfsHash);
        changesHash("--sfs-model", "--sfs-model vms", sfsBase, &sfsHash);
        refused("--sfs-model wale", "--sfs-model wale: the SFS model is off in this scene", remeshBase + " --smagorinsky 0");
    }
    changesHash("--relaxation", "--relaxation 0.5");  // default 0.3
    refused("--relaxation 0.3 --velocity direct-vortons", "--relaxation 0.3: velocity is direct-vortons");
    changesHash("--viscosity", "--viscosity 0.1");
    changesHash("--heat", "--heat");  // the temperature channel is part of the state
    changesHash("--diffusivity", "--diffusivity 0.5", heatBase, &heatBaseline);
    refused("--diffusivity 0.1", "--diffusivity 0.1: heat is off in this scene; turn it on with --heat");
    changesHash("--buoyancy", "--buoyancy 2", heatBase, &heatBaseline);
    changesHash("--gravity", "--gravity 0,0,-20", heatBase, &heatBaseline);
    refused("--gravity 0,0,-20", "--gravity 0,0,-20: gravity acts through buoyancy and dynamic bodies");
    {
        // dt 0.3 is ~5x the ring's CFL limit, so the demo's default (auto) sub-steps and "off" does not.
        covered.insert("--substeps");
        const std::string auto_ = Hash(RunCli(kSim + " --dt 0.3"));
        EXPECT_NE(Hash(RunCli(kSim + " --dt 0.3 --substeps off")), auto_);
        EXPECT_NE(Hash(RunCli(kSim + " --dt 0.3 --substeps 1")), auto_);  // auto takes 2 here
    }
    {
        // --threads changes the worker count, never the bits (docs/determinism.md): same hash, exit 0.
        other("--threads");
        const CliResult r = RunCli(kSim + " --threads 1");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(Hash(r), baseline);
    }

    // --- Scene and counts ---
    changesHash("--scene", "--scene leapfrog", "--vortons 300 --tracers 200 --steps 3 --quiet --no-render --hash");
    changesHash("--vortons", "--vortons 400", kRing + " --tracers 200 --steps 3 --no-render --hash");
    changesHash("--tracers", "--tracers 300", kRing + " --vortons 300 --steps 3 --no-render --hash");
    refused("--scene plume --vortons 100", "--vortons 100: this scene has no vorton distribution to rescale", "--steps 1 --no-render");
    refused("--scene plume --tracers 100", "--tracers 100: this scene has no tracer box", "--steps 1 --no-render");

    // --- Output ---
    {
        other("--hash");
        other("--quiet");
        const CliResult loud = RunCli("--scene ring --vortons 300 --tracers 200 --steps 3 --no-render");
        EXPECT_TRUE(Contains(loud.err + loud.out, "steps in")) << loud.out << loud.err;  // the summary line
        const CliResult quiet = RunCli(kSim);
        EXPECT_EQ(quiet.err, "");
        EXPECT_EQ(quiet.out, baseline + "\n");  // --hash: the hash line is all there is
    }
    {
        other("--stats");
        const std::string stats = dir + "/run.jsonl";
        const CliResult r = RunCli(kBase + " --no-render --stats " + stats);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        std::ifstream f(stats);
        int lines = 0;
        for (std::string l; std::getline(f, l);) ++lines;
        EXPECT_EQ(lines, 3);  // one line per step
    }
    {
        other("--save-every");
        other("--restore");
        const std::string snaps = dir + "/snaps";
        const std::string sim = kRing + kCounts + " --no-render --hash";
        const CliResult full = RunCli(sim + " --steps 4 --save-every 2 " + snaps);
        EXPECT_EQ(full.exitCode, 0) << full.err;
        EXPECT_TRUE(fs::exists(snaps + "/snapshot_000002.vsnap"));
        const CliResult resumed = RunCli(sim + " --steps 2 --restore " + snaps + "/snapshot_000002.vsnap");
        EXPECT_EQ(resumed.exitCode, 0) << resumed.err;
        EXPECT_EQ(Hash(resumed), Hash(full));
    }

    // --- Rendering: frames, their count and size, path lines, camera ---
    const std::string render = kBase + " --size 64x48";
    {
        other("--frames");
        other("--every");
        other("--size");
        const CliResult r = RunCli(render + " --frames " + dir + "/f1");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(CountFiles(dir + "/f1"), 4u);  // initial state + 3 steps
        EXPECT_EQ(PngSize(dir + "/f1/frame_00003.png"), std::make_pair(64, 48));
        EXPECT_EQ(RunCli(render + " --every 3 --frames " + dir + "/f3").exitCode, 0);
        EXPECT_EQ(CountFiles(dir + "/f3"), 2u);  // initial state + step 3
        refused("--size 64x48", "--size 64x48: no effect with --no-render");
        refused("--frames " + dir + "/nf", "--frames " + dir + "/nf: no effect with --no-render");
        refused("--every 2", "--every 2: no effect with --no-render");
        EXPECT_FALSE(fs::exists(dir + "/nf"));
    }
    auto sameLastFrame = [&](const std::string& a, const std::string& b) {
        RunCli(render + " --frames " + dir + "/pa " + a);
        RunCli(render + " --frames " + dir + "/pb " + b);
        const bool same = Shell("cmp -s " + dir + "/pa/frame_00003.png " + dir + "/pb/frame_00003.png && echo same") ==
                          "same\n";
        fs::remove_all(dir + "/pa");
        fs::remove_all(dir + "/pb");
        return same;
    };
    other("--pathlines");
    EXPECT_FALSE(sameLastFrame("", "--pathlines 0"));
    refused("--pathlines 0", "--pathlines 0: no effect with --no-render");
    other("--camera");
    EXPECT_FALSE(sameLastFrame("--camera orbit", "--camera fixed"));
    refused("--camera fixed", "--camera fixed: no effect with --no-render");

    // --- Video (the movie itself is checked by DemoVideo below) ---
    other("--video");
    other("--fps");
    other("--no-render");
    refused("--video " + dir + "/v.mp4", "--video " + dir + "/v.mp4: no effect with --no-render");
    refused("--video " + dir + "/v.avi", "expected a file ending in .mp4, .webm or .gif", kBase);
    refused("--fps 24", "--fps 24: sets the frame rate of --video", kBase);

    // --- --compare and its keys: each key as its flag; the flags --compare has no use for are refused ---
    {
        other("--compare");
        const std::string cmp = "--scene ring --vortons 300 --steps 3 --quiet --size 64x48 --frames " + dir + "/cmp";
        const CliResult r = RunCli(cmp + " --compare tree-grid,tree-grid:theta=0.2,poisson:poisson-bc=tight");
        EXPECT_EQ(r.exitCode, 0) << r.err;
        EXPECT_EQ(PngSize(dir + "/cmp/compare.png"), std::make_pair(3 * 64, 48));
        refused("--compare poisson:theta=0.2", "--compare poisson:theta=0.2: --theta 0.2: velocity is poisson", cmp);
        refused("--compare tree-grid:poisson-bc=tight", "velocity is tree-grid; only poisson", cmp);
        refused("--compare direct-vortons:leaf=original", "velocity is direct-vortons", cmp);
        refused("--compare tree-grid:diffusivity=0.1", "heat is off in this scene", cmp);
        refused("--compare tree-grid:velocity=poisson", "the entry's method sets the velocity", cmp);
        refused("--compare tree-grid:gravity=0", "gravity=0: unknown setting", cmp);
        // A flag as the base of every entry must act in at least one of them.
        refused("--theta 0.3 --compare tree-grid:theta=0.2,tree-grid:theta=0.1", "--theta 0.3: every --compare entry sets theta", cmp);
        refused("--theta 0.3 --compare poisson,direct-vortons", "--theta 0.3: velocity is poisson", cmp);
        EXPECT_EQ(RunCli(cmp + " --theta 0.3 --compare poisson,tree-grid").exitCode, 0);
        for (const char* f : {"--every 2", "--camera fixed", "--tracers 100", "--velocity poisson", "--stats x.jsonl"})
            refused(std::string(f) + " --compare tree-grid,poisson", std::string(f) + ": ", cmp);
    }

    // --- Information flags: alone only ---
    other("--help");
    other("--version");
    other("--list-scenes");
    for (const char* f : {"--help", "--version", "--list-scenes"}) {
        EXPECT_EQ(RunCli(f).exitCode, 0) << f;
        refused(f, std::string(f) + ": give it alone");
    }
    refused("--steps 5", "--steps: given twice");

    for (const std::string& f : helpFlags) EXPECT_TRUE(covered.count(f)) << f << " is in --help but has no case here";
    fs::remove_all(dir);
}

TEST(DemoCli, VersionAndListScenes) {
    const CliResult v = RunCli("--version");
    if (v.exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    EXPECT_EQ(v.exitCode, 0);
    const vorton::BuildInfo b = vorton::GetBuildInfo();
    EXPECT_TRUE(Contains(v.out, std::string("vorton ") + b.version)) << v.out;
    EXPECT_TRUE(Contains(v.out, b.compiler)) << v.out;
    EXPECT_TRUE(Contains(v.out, std::string(b.buildType) + " build")) << v.out;
    EXPECT_TRUE(Contains(v.out, std::string("kernels:    ") + b.kernelIsa)) << v.out;
    const std::set<std::string> isas = {"avx512f", "avx2", "default"};
    EXPECT_TRUE(isas.count(b.kernelIsa)) << b.kernelIsa;

    const CliResult l = RunCli("--list-scenes");
    EXPECT_EQ(l.exitCode, 0) << l.err;
    for (const std::string& name : vorton::io::BuiltinScenes()) {
        vorton::io::Scene scene;
        ASSERT_TRUE(vorton::io::LoadScene(name, &scene).ok()) << name;
        EXPECT_FALSE(scene.description.empty()) << name << ": every built-in scene has a description";
        EXPECT_TRUE(Contains(l.out, name + " ")) << name;
        EXPECT_TRUE(Contains(l.out, scene.description)) << name;
    }
}

// A short movie per container, checked with ffprobe: frame count and size.
TEST(DemoVideo, MoviesHaveTheFramesAndTheSize) {
    if (RunCli("--help").exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    if (!Have("ffmpeg") || !Have("ffprobe")) GTEST_SKIP() << "ffmpeg/ffprobe not installed (tools/setup-debian.sh)";
    const std::string dir = Scratch("video");
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* ext : {"mp4", "webm", "gif"}) {
        const std::string file = dir + "/ring." + ext;
        // 6 steps rendered every 2nd step: frames at steps 0, 2, 4, 6 -> 4 frames, 15 fps by default (30/2).
        const CliResult r = RunCli("--scene ring" + kCounts + " --steps 6 --every 2 --size 96x64 --frames " + dir + "/png --video " + file);
        ASSERT_EQ(r.exitCode, 0) << ext << ": " << r.err;
        EXPECT_TRUE(Contains(r.out, "wrote 4 frames (96x64, 30/2 fps) to " + file)) << r.out;
        const std::string probe = Shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                        "stream=nb_read_frames,width,height -of csv=p=0 " + file);
        EXPECT_EQ(probe, "96,64,4\n") << ext;
        if (std::string(ext) == "mp4") {
            const std::string rate = Shell("ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate "
                                           "-of csv=p=0 " + file);
            EXPECT_EQ(rate, "15/1\n");
        }
    }
    // PNG frames too, because --frames was given (with --video alone, none are written).
    EXPECT_EQ(CountFiles(dir + "/png"), 4u);
    const CliResult only = RunCli("--scene ring" + kCounts + " --steps 2 --size 96x64 --fps 24 --video " + dir + "/only.mp4");
    EXPECT_EQ(only.exitCode, 0) << only.err;
    EXPECT_EQ(Shell("ffprobe -v error -select_streams v:0 -show_entries stream=r_frame_rate -of csv=p=0 " + dir +
                    "/only.mp4"),
              "24/1\n");
    EXPECT_FALSE(Contains(only.out, " to frames/")) << only.out;  // no PNG frames without --frames
    EXPECT_TRUE(Contains(only.out, "wrote 3 frames (96x64, 24 fps)")) << only.out;
    // yuv420p needs even sizes: refused before anything runs.
    const CliResult odd = RunCli(kBase + " --size 95x64 --video " + dir + "/odd.mp4");
    EXPECT_EQ(odd.exitCode, 2);
    EXPECT_TRUE(Contains(odd.err, "--video " + dir + "/odd.mp4: mp4 (yuv420p) needs an even width and height")) << odd.err;
    fs::remove_all(dir);
}

// Without ffmpeg (an empty PATH), --video is an exit-2 error naming the missing program, before any step.
TEST(DemoVideo, MissingFfmpegIsNamed) {
    const std::string exe = VORTON_DEMO_EXE;
    if (exe.empty()) GTEST_SKIP() << "vorton-demo not built";
    const std::string dir = Scratch("noffmpeg");
    fs::create_directories(dir);
    int code = 0;
    const std::string err = Shell("PATH=" + dir + " " + exe + " " + kBase + " --video " + dir + "/x.mp4 2>&1 >/dev/null; "
                                  "echo \"exit=$?\"", &code);
    EXPECT_TRUE(Contains(err, "--video " + dir + "/x.mp4: the program ffmpeg is not installed")) << err;
    EXPECT_TRUE(Contains(err, "exit=2")) << err;
    EXPECT_FALSE(fs::exists(dir + "/x.mp4"));
    fs::remove_all(dir);
}

// After a --stats run the demo prints the plot command; running it writes the PNG (8x10 in at 100 dpi).
TEST(DemoTools, PlotStatsCommandWorks) {
    if (RunCli("--help").exitCode == -1) GTEST_SKIP() << "vorton-demo not built";
    if (Shell("/usr/bin/python3 -c 'import matplotlib; print(1)'") != "1\n")
        GTEST_SKIP() << "python3-matplotlib not installed (tools/setup-debian.sh)";
    const std::string dir = Scratch("plot");
    fs::create_directories(dir);
    const CliResult r = RunCli("--scene ring --vortons 300 --tracers 200 --steps 4 --no-render --stats " + dir + "/a.jsonl");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const std::string prefix = "vorton-demo: plot the run with: ";
    const std::size_t at = r.out.find(prefix);
    ASSERT_NE(at, std::string::npos) << r.out;
    const std::string cmd = r.out.substr(at + prefix.size(), r.out.find('\n', at) - at - prefix.size());
    EXPECT_TRUE(Contains(cmd, "tools/plot_stats.py " + dir + "/a.jsonl -o " + dir + "/a.png")) << cmd;
    RunCli("--scene ring --vortons 300 --tracers 200 --steps 4 --no-render --quiet --viscosity 0.1 --stats " + dir + "/b.jsonl");
    int code = -1;
    Shell(cmd + " " + dir + "/b.jsonl", &code);  // two runs overlaid
    EXPECT_EQ(code, 0) << cmd;
    EXPECT_EQ(PngSize(dir + "/a.png"), std::make_pair(800, 1000));
    fs::remove_all(dir);
}
