// SPDX-License-Identifier: MIT
#include "run.h"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "compare.h"
#include "frames.h"
#include "progress.h"
#include "stats.h"
#include "video.h"

namespace vorton::demo {

// The seed's start-up scene (SPEC §10): a spinning ball shot through a slab of seed vortons and tracers.
const char* DefaultScene() { return "projectile"; }

int AutoEvery(int steps) {
    // About 150 frames at most: a few seconds of video, and the default run stays quick.
    constexpr int kTargetFrames = 150;
    return steps > kTargetFrames ? (steps + kTargetFrames - 1) / kTargetFrames : 1;
}

std::string MethodCaption(const Settings& s) {
    std::string c = ToString(s.velocityMethod);
    if (s.velocityMethod != VelocityMethod::DirectVortons && s.velocityMethod != VelocityMethod::TreeVortons) {
        char b[32];
        if (s.mollify > 0)
            std::snprintf(b, sizeof b, " mollify %g", double(s.mollify));
        else
            std::snprintf(b, sizeof b, " mollify off");
        c += b;
    }
    return c;
}

std::string VideoFps(const Options& o, int every) {
    if (!o.fps.empty()) return o.fps;
    return every == 1 ? "30" : "30/" + std::to_string(every);
}

std::string PlotCommand(const std::string& statsPath) {
    // The script of this source tree when it is there (a build run in place), else the path in a checkout.
    std::string script = std::string(VORTON_SOURCE_DIR) + "/tools/plot_stats.py";
    if (!std::filesystem::exists(script)) script = "tools/plot_stats.py";
    const std::filesystem::path p(statsPath);
    const std::string png = (p.parent_path() / p.stem()).string() + ".png";
    return "python3 " + script + " " + statsPath + " -o " + png;
}

std::string DirLabel(const std::string& dir) { return !dir.empty() && dir.back() == '/' ? dir : dir + "/"; }

namespace {

std::string SnapshotPath(const std::string& dir, std::uint64_t step) {
    char name[48];
    std::snprintf(name, sizeof name, "snapshot_%06" PRIu64 ".vsnap", step);
    return DirLabel(dir) + name;
}

Status PrepareSnapshotDir(const std::string& dir) {
    // Created (with its parents) and probed before the first step, so a bad directory fails fast.
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!std::filesystem::is_directory(dir, ec)) return Status::Invalid("--save-every: " + dir + ": not a directory");
    const std::string probe = DirLabel(dir) + ".vorton-probe-" + std::to_string(long(getpid()));
    std::ofstream f(probe, std::ios::binary);
    const bool ok = f && (f << "x") && f.flush();
    f.close();
    std::remove(probe.c_str());
    if (!ok) return Status::Invalid("--save-every: " + dir + ": not writable");
    return {};
}

}  // namespace

Status PrepareScene(const Options& o, io::Scene* scene) {
    Status st = io::LoadScene(o.scene.empty() ? DefaultScene() : o.scene, scene);
    if (!st.ok()) return st;
    // --compare checks the flags' effect per entry (CheckBaseFlags): the entries change the method.
    return ApplyOptions(o, scene, o.compare.empty());
}

int Run(const Options& o) {
    if (!o.compare.empty()) return RunCompare(o);
    io::Scene scene;
    Status st = PrepareScene(o, &scene);
    if (!st.ok()) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    std::unique_ptr<Simulation> sim = io::CreateSimulation(scene, o.vortons, o.tracers, &st);
    if (!sim) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    // --restore: the snapshot replaces the scene's initial state; --steps more steps follow, numbered from
    // the snapshot's step. --save-every: the directory is ready before the first step.
    if (!o.restorePath.empty()) {
        st = RestoreSnapshotFile(sim.get(), o.restorePath);
        if (!st.ok()) {
            std::fprintf(stderr, "vorton-demo: --restore %s\n", st.message.c_str());
            return 2;
        }
    }
    const std::uint64_t firstStep = sim->StepIndex();
    if (o.saveEvery > 0) {
        st = PrepareSnapshotDir(o.saveDir);
        if (!st.ok()) {
            std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
            return 2;
        }
    }
    std::ofstream stats;
    if (!o.statsPath.empty()) {
        stats.open(o.statsPath);
        if (!stats) {
            std::fprintf(stderr, "vorton-demo: --stats %s: cannot open for writing\n", o.statsPath.c_str());
            return 2;
        }
    }
    // Rendering is set up completely (ffmpeg found, directory probed, GL context created) before the first
    // step, so bad output settings fail fast and leave nothing behind.
    FrameDir frames;
    std::unique_ptr<VideoWriter> video;
    FrameSinks sinks;
    std::unique_ptr<FrameRecorder> recorder;
    const int every = o.every > 0 ? o.every : AutoEvery(scene.steps);
    if (!o.noRender) {
        auto fail = [&](const Status& why) {
            if (video) {
                video->Finish();
                std::remove(video->Path().c_str());
            }
            frames.DiscardIfEmpty();
            std::fprintf(stderr, "vorton-demo: %s\n", why.message.c_str());
            return 2;
        };
        if (o.writeFrames) {
            if (!(st = frames.Prepare(o.framesDir)).ok()) return fail(st);
            sinks.dir = &frames;
        }
        FrameRecorder::Config cfg;
        cfg.width = o.width;
        cfg.height = o.height;
        cfg.every = every;
        cfg.pathlines = o.pathlines >= 0 ? o.pathlines : 256;
        cfg.pathLength = o.pathLength;
        cfg.orbit = o.camera != "fixed";
        cfg.totalSteps = scene.steps;
        cfg.ambientTemperature = sim->GetSettings().ambientTemperature;
        cfg.caption = scene.name + "  " + MethodCaption(sim->GetSettings());
        recorder = FrameRecorder::Create(cfg, &st);
        if (!recorder) return fail(st);
        // ffmpeg starts last, once everything else is ready, so a failed setup leaves no half-made movie
        // (a missing ffmpeg is still reported before the first step, and fail() removes the frames dir).
        if (!o.video.empty()) {
            video = VideoWriter::Start(o.video, o.width, o.height, VideoFps(o, every), &st);
            if (!video) return fail(st);
            sinks.video = video.get();
        }
        if (!(st = recorder->Begin(*sim, sinks)).ok()) return fail(st);
    }
    Progress progress(scene.steps, o.quiet);
    for (int k = 0; k < scene.steps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const StepStatus ss = sim->Step(scene.dt);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (ss.status.code == StatusCode::NonFinite) {
            progress.Finish();
            std::fprintf(stderr, "vorton-demo: %s\n", ss.status.message.c_str());
            return 3;
        }
        const std::uint64_t step = firstStep + std::uint64_t(k) + 1;  // == sim->StepIndex()
        if (!ss.ok()) {
            progress.Finish();
            std::fprintf(stderr, "vorton-demo: step %" PRIu64 ": %s\n", step, ss.status.message.c_str());
            return 2;
        }
        if (stats.is_open()) stats << StatsLine(*sim, ss, ms) << "\n";
        if (o.saveEvery > 0 && step % std::uint64_t(o.saveEvery) == 0) {
            st = SaveSnapshotFile(*sim, SnapshotPath(o.saveDir, step));
            if (!st.ok()) {
                progress.Finish();
                std::fprintf(stderr, "vorton-demo: --save-every: %s\n", st.message.c_str());
                return 2;
            }
        }
        if (recorder) {
            st = recorder->AfterStep(*sim, int(step), sinks, ss.remeshed);
            if (!st.ok()) {
                progress.Finish();
                std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
                return 2;
            }
        }
        progress.Update(k + 1);
    }
    progress.Finish();
    if (video && !(st = video->Finish()).ok()) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    if (!o.quiet) {
        auto plural = [](int n) { return n == 1 ? "" : "s"; };
        if (sinks.dir)
            std::printf("vorton-demo: wrote %d frame%s (%dx%d) to %s\n", frames.Written(), plural(frames.Written()),
                        o.width, o.height, DirLabel(frames.Path()).c_str());
        if (video)
            std::printf("vorton-demo: wrote %d frame%s (%dx%d, %s fps) to %s\n", video->Frames(), plural(video->Frames()),
                        o.width, o.height, VideoFps(o, every).c_str(), video->Path().c_str());
        if (stats.is_open()) std::printf("vorton-demo: plot the run with: %s\n", PlotCommand(o.statsPath).c_str());
    }
    if (o.hash) std::printf("state-hash: %016" PRIx64 "\n", sim->StateHash());
    return 0;
}

}  // namespace vorton::demo
