// SPDX-License-Identifier: MIT
// vorton-demo's rendering end to end, through the built executable (test::RunCli): frames of the ring
// scene are real pictures of the requested size, decoded pixels are identical for 1, 2 and 4 threads,
// --compare writes one image whose panels differ, and bad output settings fail with exit code 2 before
// anything is written. Rendering is OSMesa (software), so this runs without a display.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

#include "test_util.h"

#if __has_include("render/image.h")
#include "render/image.h"
#include "render/renderer.h"
#define VORTON_HAVE_RENDER 1
#endif

namespace fs = std::filesystem;
using namespace vorton;

namespace {

bool Contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// A fresh, empty scratch path (not created) unique to this process and tag.
std::string Scratch(const std::string& tag) {
    const fs::path p = fs::temp_directory_path() / ("vorton_demo_render_" + std::to_string(long(getpid())) + "_" + tag);
    std::error_code ec;
    fs::remove_all(p, ec);
    return p.string();
}

std::vector<std::string> Listing(const std::string& dir) {
    std::vector<std::string> names;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// A small, quick ring: 600 vortons and 1500 tracers, 6 steps, frames after steps 0, 3 and 6.
const std::string kRing = "--scene ring --vortons 600 --tracers 1500 --steps 6 --every 3 --quiet";

#ifdef VORTON_HAVE_RENDER

render::Image Load(const std::string& path) {
    render::Image img;
    std::string err;
    EXPECT_TRUE(render::ReadPng(path, &img, &err)) << err;
    return img;
}

// Variance of what the demo draws when there is nothing to draw: the background gradient and the
// guides (bounds box, ground grid, axes) around the ring's bounds, rendered here with the same
// renderer at the same size. This is the "blank frame" a broken pipeline (no particles uploaded,
// wrong camera) would produce.
double BlankVariance(int w, int h) {
    std::string err;
    auto ctx = render::CreateOSMesaContext(w, h, &err);
    EXPECT_TRUE(ctx) << err;
    if (!ctx) return 0;
    render::SceneRenderer r(*ctx);
    render::FrameInput in;
    const float mn[3] = {-1.65f, -1.65f, -0.55f}, mx[3] = {1.65f, 1.65f, 0.55f};
    std::copy(mn, mn + 3, in.boundsMin);
    std::copy(mx, mx + 3, in.boundsMax);
    const render::Image img = r.Render(in, render::FrameBounds(mn, mx), render::RenderOptions());
    return render::PixelVariance(img);
}

// Pixels of the sub-rectangle [x0, x0 + w) x [y0, y1) of `a` and of `b` shifted by dx that differ by
// more than 24 (of 255) in some channel.
long DifferingPixels(const render::Image& img, int x0, int w, int dx, int y0, int y1) {
    long n = 0;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            const uint8_t* p = &img.rgba[(std::size_t(y) * img.width + x) * 4];
            const uint8_t* q = &img.rgba[(std::size_t(y) * img.width + x + dx) * 4];
            for (int c = 0; c < 3; ++c)
                if (std::abs(int(p[c]) - int(q[c])) > 24) {
                    ++n;
                    break;
                }
        }
    return n;
}

// Pixels in the fire palette's flame colours: red well above green and blue. The ring's orange vorton
// path lines (1, 0.75, 0.45) stay below the margin (r - g <= 64) and blue tracers far below; only the
// red x axis of the guides counts (17 pixels in the 200x150 ring frame).
long FlamePixels(const render::Image& img) {
    long n = 0;
    for (std::size_t i = 0; i + 3 < img.rgba.size(); i += 4) {
        const int r = img.rgba[i], g = img.rgba[i + 1], b = img.rgba[i + 2];
        n += r > 120 && r > g + 80 && r > b + 80;
    }
    return n;
}

TEST(DemoRender, RingFrameIsAPictureOfTheRequestedSize) {
    const std::string dir = Scratch("ring");
    // Without --quiet: the demo says where the frames went.
    const std::string args = kRing.substr(0, kRing.find(" --quiet"));
    const test::CliResult r = test::RunCli(args + " --size 200x150 --frames " + dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_TRUE(Contains(r.out, "wrote 3 frames (200x150) to " + dir + "/")) << r.out;
    // Frame 0 is the initial state, then one frame every 3 steps.
    EXPECT_EQ(Listing(dir), (std::vector<std::string>{"frame_00000.png", "frame_00001.png", "frame_00002.png"}));
    const render::Image img = Load(dir + "/frame_00002.png");
    ASSERT_EQ(img.width, 200);
    ASSERT_EQ(img.height, 150);
    std::printf("ring frame: %ld flame-coloured pixels (the red x axis)\n", FlamePixels(img));
    const double v = render::PixelVariance(img);
    const double blank = BlankVariance(200, 150);
    std::printf("luminance variance: ring frame %.1f, blank frame (background + guides) %.1f, uniform 0\n", v,
                blank);
    // Bound: measured 1.2e3-1.4e3 for this frame (as the physics evolved) against 89 for the blank one
    // (gradient and guide lines alone), a ratio of 14-16. 4x blank is under a third of the real
    // picture and 4x what a frame without its particles reaches; a uniform background has variance 0.
    EXPECT_GT(v, 4.0 * blank);
    EXPECT_GT(blank, 10.0);
    fs::remove_all(dir);
}

TEST(DemoRender, DecodedPixelsAreIdenticalFor1_2_4Threads) {
    std::vector<std::vector<uint64_t>> hashes;
    for (int t : {1, 2, 4}) {
        const std::string dir = Scratch("threads" + std::to_string(t));
        const test::CliResult r =
            test::RunCli(kRing + " --size 160x120 --threads " + std::to_string(t) + " --frames " + dir);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        std::vector<uint64_t> h;
        for (const std::string& name : Listing(dir)) h.push_back(render::HashPixels(Load(dir + "/" + name)));
        ASSERT_EQ(h.size(), 3u);
        hashes.push_back(h);
        fs::remove_all(dir);
    }
    for (std::size_t f = 0; f < hashes[0].size(); ++f) {
        EXPECT_EQ(hashes[1][f], hashes[0][f]) << "frame " << f << ": 2 threads vs 1";
        EXPECT_EQ(hashes[2][f], hashes[0][f]) << "frame " << f << ": 4 threads vs 1";
    }
}

TEST(DemoRender, EmitterFireAndBodyScenePixelsAreIdenticalFor1And2Threads) {
    // fire-lifts-ball: emitters (particles born and killed, so path lines follow them by identity),
    // combustion (tracers in the fire palette) and a dynamic ball.
    std::vector<uint64_t> hashes;
    for (int t : {1, 2}) {
        const std::string dir = Scratch("fire" + std::to_string(t));
        const test::CliResult r = test::RunCli("--scene fire-lifts-ball --steps 30 --every 15 --size 200x150 --quiet "
                                               "--threads " + std::to_string(t) + " --frames " + dir);
        ASSERT_EQ(r.exitCode, 0) << r.err;
        ASSERT_EQ(Listing(dir).size(), 3u);
        const render::Image img = Load(dir + "/frame_00002.png");
        hashes.push_back(render::HashPixels(img));
        if (t == 1) {
            const long flame = FlamePixels(img);
            std::printf("fire-lifts-ball: %ld flame-coloured pixels of %d\n", flame, img.width * img.height);
            // Bound: measured 259 when written, 48-68 after the scene was tamed (smaller fire, commit
            // 1abd4ef). Without the tracer scalars (blue tracers) only the red x axis would count, 17
            // pixels in the ring frame of the same size; 34 is 2x that and 0.5x the tamed flame.
            EXPECT_GT(flame, 34);
        }
        fs::remove_all(dir);
    }
    EXPECT_EQ(hashes[1], hashes[0]) << "2 threads vs 1";
}

TEST(DemoRender, CompareWritesOneImageWhosePanelsDiffer) {
    const std::string dir = Scratch("compare");
    const test::CliResult r = test::RunCli(
        "--scene ring --vortons 600 --steps 24 --size 160x120 --quiet --compare direct-vortons,tree-grid:mollify=off "
        "--frames " + dir);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    ASSERT_EQ(Listing(dir), std::vector<std::string>{"compare.png"});
    const render::Image img = Load(dir + "/compare.png");
    ASSERT_EQ(img.width, 2 * 160);
    ASSERT_EQ(img.height, 120);
    // Compare the picture area only: below the two label lines (2 x 10 px + margin at text scale 1)
    // and above the jerk strip (bottom fifth), skipping the separator column at x = 160.
    const int y0 = 28, y1 = 120 - 120 / 5 - 8;
    const long differ = DifferingPixels(img, 1, 158, 160, y0, y1);
    const long area = long(158) * (y1 - y0);
    std::printf("compare panels: %ld of %ld picture pixels differ\n", differ, area);
    // Bound: measured 433 of 9480 (4.6 %). The runs start from the same state, so only different vorton
    // paths (or a broken panel) make pixels differ; identical inputs give 0 (the renderer is
    // deterministic). 0.5 % is a ninth of the measured difference.
    EXPECT_GT(differ, area / 200);
    // Both panels are pictures, not blank: measured variance 399 and 417 against 101 for a blank frame
    // of the same size (whose guides fill more of it than the panels' do); bound at half of that.
    render::Image left = render::MakeImage(158, y1 - y0, {}), right = left;
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < 158; ++x)
            for (int c = 0; c < 4; ++c) {
                left.rgba[(std::size_t(y - y0) * 158 + x) * 4 + c] = img.rgba[(std::size_t(y) * img.width + x + 1) * 4 + c];
                right.rgba[(std::size_t(y - y0) * 158 + x) * 4 + c] =
                    img.rgba[(std::size_t(y) * img.width + x + 161) * 4 + c];
            }
    const double blank = BlankVariance(158, y1 - y0);
    std::printf("panel variance: left %.1f, right %.1f, blank %.1f\n", render::PixelVariance(left),
                render::PixelVariance(right), blank);
    EXPECT_GT(render::PixelVariance(left), 2.0 * blank);
    EXPECT_GT(render::PixelVariance(right), 2.0 * blank);
    fs::remove_all(dir);
}

#endif  // VORTON_HAVE_RENDER

TEST(DemoRender, BadOutputSettingsExitTwoAndWriteNothing) {
    // A regular file where a directory is needed: unwritable for every user, root included.
    const std::string base = Scratch("bad");
    fs::create_directories(base);
    const std::string file = base + "/not-a-dir";
    std::ofstream(file) << "x";
    struct Case {
        std::string args, expect;
    };
    const std::string fresh = base + "/fresh";
    const Case cases[] = {
        {"--frames " + file + "/sub", "--frames " + file + "/sub"},
        {"--frames " + file, "not a directory"},
        {"--size 0x0 --frames " + fresh, "--size 0x0"},
        {"--size 640 --frames " + fresh, "--size 640"},
        {"--compare direct-vortons,warp-drive --frames " + fresh, "warp-drive"},
        {"--compare tree-grid:colour=red --frames " + fresh, "colour"},
        {"--compare tree-grid:mollify=banana --frames " + fresh, "banana"},
    };
    for (const Case& c : cases) {
        // --compare draws no tracers and renders no frame sequence: kRing without --tracers and --every.
        const std::string run = c.args.rfind("--compare", 0) == 0 ? "--scene ring --vortons 600 --steps 6 --quiet" : kRing;
        const test::CliResult r = test::RunCli(run + " " + c.args);
        EXPECT_EQ(r.exitCode, 2) << c.args << "\n" << r.err;
        EXPECT_TRUE(Contains(r.err, c.expect)) << c.args << " -> " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one-line message: " << r.err;
        EXPECT_FALSE(fs::exists(fresh)) << c.args;
        EXPECT_EQ(Listing(base), std::vector<std::string>{"not-a-dir"}) << c.args;
    }
    // A read-only directory (only meaningful without root, which may write anywhere).
    if (geteuid() != 0) {
        const std::string ro = base + "/ro";
        fs::create_directories(ro);
        fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
        const test::CliResult r = test::RunCli(kRing + " --frames " + ro + "/frames");
        EXPECT_EQ(r.exitCode, 2) << r.err;
        EXPECT_TRUE(Contains(r.err, "--frames")) << r.err;
        EXPECT_TRUE(Listing(ro).empty());
        fs::permissions(ro, fs::perms::owner_all);
    }
    // --frames with --no-render could have no effect: refused (exit 2, naming both), nothing is written.
    const test::CliResult r = test::RunCli(kRing + " --no-render --frames " + fresh);
    EXPECT_EQ(r.exitCode, 2) << r.err;
    EXPECT_TRUE(Contains(r.err, "--frames " + fresh + ": no effect with --no-render")) << r.err;
    EXPECT_FALSE(fs::exists(fresh));
    fs::remove_all(base);
}

}  // namespace
