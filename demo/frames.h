// SPDX-License-Identifier: MIT
// Glue between a running Simulation and the offscreen renderer (demo/render): what a frame shows
// (FrameInput from the simulation's spans), where the camera looks (bounds that start at the scene's
// initial extent and grow smoothly when particles leave it), and where frames go (an output directory
// checked before anything is simulated; PNGs written atomically as DIR/frame_00000.png).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/renderer.h"
#include "vorton/vorton.h"

namespace vorton::demo {

/// Axis-aligned box in metres.
struct Box {
    float min[3] = {-1.0f, -1.0f, -1.0f};
    float max[3] = {1.0f, 1.0f, 1.0f};
    bool empty = false;  ///< Nothing to frame yet (an emitter scene before its first step).
};

/// Robust extent of the particles: per axis the 0.2 % and 99.8 % quantiles over vortons and tracers
/// (so a few particles flung far away do not zoom the camera out), padded by 5 % of the largest
/// extent, with every side at least 10 % of the largest extent (flat scenes stay visible), and with
/// `includeBodies` grown to hold every body with a margin. `includeTracers` = false uses the vortons
/// only. Deterministic: quantiles are order statistics. Box::empty when there is nothing at all.
Box ParticleBounds(const Simulation& sim, bool includeTracers, bool includeBodies);
/// The same rule for arbitrary points given per axis (the vectors are reordered).
Box RobustBounds(std::vector<float> (&coords)[3]);

/// The box the camera frames. Starts at the scene's initial bounds, bodies included (or, for a scene
/// that starts empty, at the first non-empty bounds); each Update() grows a target box
/// to cover the particles' current robust bounds (it never shrinks, so the view does not jitter; bodies
/// do not grow it, so a projectile may leave the picture while its wake stays framed), and
/// the framed box eases towards the target by a fixed fraction per step. A pure function of the
/// sequence of states, hence deterministic for any thread count.
class ViewBounds {
public:
    void Reset(const Box& initial);
    void Update(const Box& particles);
    const Box& Current() const { return mCurrent; }

private:
    Box mTarget, mCurrent;
};

/// Which particles get a path line, followed through emission and kill-by-age. The renderer's own
/// subset picks particle indices, but emitter scenes compact their arrays stably when particles die,
/// so an index names a different particle after a death and its line would jump across the scene.
/// This class keeps `slots` particles by identity instead: without ages (no emitter) indices never
/// change and slot s follows particle s * stride; with ages, consecutive states are aligned (survivors
/// keep their order and are one step older, newborns are appended), positions break ties inside a batch
/// of the same age, a slot whose particle died is refilled from newborns (at most slots/32 per step, so
/// the tracked ages stay spread), and the refilled slot is absent for one frame so no line joins two
/// particles. Deterministic: integer bookkeeping and exact comparisons on the state.
class PathSubset {
public:
    explicit PathSubset(int slots) : mSlot(std::size_t(std::max(1, slots)), -1) {}
    /// Call once at the start and after every step. `time` is Simulation::Time(); `replaced`: the step
    /// remeshed the population (StepStatus::remeshed), so each slot moves to the new particle nearest to
    /// its old one.
    void Update(const Vec3Span& pos, const Span<const float>& ages, double time, bool replaced = false);
    int Slots() const { return int(mSlot.size()); }
    /// Index of the slot's particle now, or -1 (no particle, or refilled this step: absent).
    int Index(int slot) const { return mFresh[std::size_t(slot)] ? -1 : mSlot[std::size_t(slot)]; }
    /// Gathered positions, NaN where Index() is -1: push these to the renderer's history.
    const std::vector<float>& X() const { return mXyz[0]; }
    const std::vector<float>& Y() const { return mXyz[1]; }
    const std::vector<float>& Z() const { return mXyz[2]; }

private:
    std::vector<int> mSlot;
    std::vector<std::uint8_t> mFresh;
    std::vector<float> mXyz[3];
    std::vector<float> mPrevAge, mPrevPos[3];
    double mPrevTime = 0.0;
    bool mStarted = false;
};

/// Borrows the simulation's spans for one frame (valid until the next Step). Tracer scalars and
/// bodies are filled in when the simulation provides them.
render::FrameInput MakeFrameInput(const Simulation& sim, const Box& bounds);

/// The frames directory: created with its parents and probed (a file is created and removed) before
/// anything is simulated, so an unwritable path fails early and leaves nothing behind.
class FrameDir {
public:
    /// Creates `dir` (and missing parents). On failure returns InvalidArgument naming the flag and
    /// the path, and removes the directories it created.
    Status Prepare(const std::string& dir);
    /// Removes the directories Prepare created if nothing was written into them (setup failed later).
    void DiscardIfEmpty();
    const std::string& Path() const { return mDir; }
    /// DIR/name.
    std::string File(const std::string& name) const;
    /// Writes `image` as DIR/name via a temporary file and a rename, so a crash or a full disk never
    /// leaves a truncated PNG under the final name.
    Status WriteImage(const render::Image& image, const std::string& name);
    int Written() const { return mWritten; }

private:
    std::string mDir;
    std::vector<std::string> mCreated;  // Directories Prepare made, outermost first.
    int mWritten = 0;
};

/// "frame_00012.png".
std::string FrameName(int index);

class VideoWriter;  // video.h
/// Where rendered frames go: PNGs in a directory, a video (ffmpeg), or both; null = not used.
struct FrameSinks {
    FrameDir* dir = nullptr;
    VideoWriter* video = nullptr;
};

/// Owns the GL context, the renderer and the camera state of the run loop. Created before the first
/// step (so a missing OSMesa fails before simulating); fed once per step.
class FrameRecorder {
public:
    struct Config {
        int width = 640, height = 480;
        int every = 1;          ///< Render the initial state and every every-th step.
        int pathlines = 256;    ///< Tracked vortons and tracked tracers (0 = no path lines).
        int pathLength = 32;    ///< Steps of history per path line.
        bool orbit = true;      ///< Camera orbits (0.5 degree per frame) or stays fixed.
        int totalSteps = 0;     ///< For the overlay ("step 12/300").
        float ambientTemperature = 300.0f;  ///< K: the cold end of the fire palette.
        std::string caption;    ///< Left part of the overlay, e.g. "ring  tree-grid".
    };
    /// Nullptr + *status on failure (no OSMesa context).
    static std::unique_ptr<FrameRecorder> Create(const Config& config, Status* status);

    /// Records the initial state: initial bounds, history, frame 0.
    Status Begin(const Simulation& sim, const FrameSinks& out);
    /// After each step: history every step, a frame every `every` steps; `remeshed` from the step's
    /// StepStatus (the vorton path lines follow the remesh by position).
    Status AfterStep(const Simulation& sim, int stepsDone, const FrameSinks& out, bool remeshed = false);

private:
    explicit FrameRecorder(int slots) : mVortonSlots(slots), mTracerSlots(slots) {}
    void Track(const Simulation& sim, bool remeshed = false);
    void PermuteTracers(render::FrameInput* in);
    Status RenderAndWrite(const Simulation& sim, int stepsDone, const FrameSinks& out);

    Config mConfig;
    std::unique_ptr<render::GLContext> mContext;
    std::unique_ptr<render::SceneRenderer> mRenderer;
    render::RenderOptions mOptions;
    ViewBounds mView;
    PathSubset mVortonSlots, mTracerSlots;
    std::vector<float> mPerm[7];  // Reordered tracer arrays (PermuteTracers).
    int mFrame = 0;
};

}  // namespace vorton::demo
