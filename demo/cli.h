// SPDX-License-Identifier: MIT
// Command-line options of vorton-demo. Flags override the scene file.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scene.h"

namespace vorton::demo {

struct Options {
    std::string scene;  ///< Built-in name or file; empty = default scene.
    std::optional<int> steps;
    std::optional<float> dt;
    std::optional<int> threads;
    std::optional<VelocityMethod> velocity;
    std::optional<float> mollify;  ///< 0 = off.
    long vortons = -1;             ///< -1 = as in the scene.
    long tracers = -1;
    std::optional<float> viscosity;
    std::optional<Integrator> integrator;
    std::optional<float> theta;
    std::optional<LeafMode> leaf;
    std::optional<PoissonBoundary> poissonBc;
    std::optional<Regrid> regrid;
    std::optional<float> diffusivity;
    std::optional<Vec3> gravity;
    std::optional<float> buoyancy;
    /// --substeps auto|off|N: adaptive sub-stepping, on by default in the demo ("auto": cap from the scene,
    /// N: cap N sub-steps per step; docs/robustness.md).
    bool substepsOff = false;
    std::optional<int> maxSubsteps;
    int saveEvery = 0;        ///< --save-every K DIR: a snapshot every K steps (0 = none).
    std::string saveDir;      ///< DIR of --save-every: DIR/snapshot_<step>.vsnap.
    std::string restorePath;  ///< --restore FILE: continue from a snapshot (same scene and flags).
    std::string statsPath;
    bool hash = false;
    bool noRender = false;
    bool quiet = false;
    // Rendering (demo/render).
    std::string framesDir = "frames";
    int every = 0;  ///< 0 = automatic: 1, or enough to keep a long run near 150 frames (AutoEvery).
    int width = 640, height = 480;
    int pathlines = -1;  ///< Tracked particles with a path line; -1 = automatic (256, or 40 in --compare).
    int pathLength = 32;
    std::string camera = "orbit";
    std::string compare;  ///< Comma-separated list of method[:key=value...] settings.
    bool help = false;
};

/// Parses argv; on error returns InvalidArgument naming the flag and the bad value.
Status ParseOptions(int argc, char** argv, Options* out);
/// Applies `key=value` (CLI option names without dashes) to settings, e.g. mollify=off, theta=0.3.
Status ApplyOverride(const std::string& key, const std::string& value, io::Scene* scene);
/// Applies the simulation-side flags of `o` to the scene.
Status ApplyOptions(const Options& o, io::Scene* scene);
const char* UsageText();

}  // namespace vorton::demo
