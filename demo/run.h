// SPDX-License-Identifier: MIT
// The demo's run loop: load the scene, apply flags, step, write stats/frames, print the hash.
#pragma once

#include <string>

#include "cli.h"

namespace vorton::demo {

/// Returns the process exit code (0, 2 invalid input, 3 non-finite).
int Run(const Options& options);

/// Loads the scene named by the options (default scene when empty) and applies the flags.
Status PrepareScene(const Options& options, io::Scene* scene);

/// The default scene of `vorton-demo` with no arguments.
const char* DefaultScene();

/// --every when not given: 1, or the smallest K that keeps a long run at <= 150 frames (+ frame 0).
int AutoEvery(int steps);

/// "tree-grid mollify 2", "direct-vortons": the velocity method and its mollification.
std::string MethodCaption(const Settings& settings);

/// --fps of --video, or its default 30 / every ("30/2"): real time at the usual dt = 1/30 s.
std::string VideoFps(const Options& options, int every);

/// The command that plots a --stats file (tools/plot_stats.py), printed after a --stats run.
std::string PlotCommand(const std::string& statsPath);

/// "frames/" for "frames" or "frames/": how the demo names a directory in its messages.
std::string DirLabel(const std::string& dir);

}  // namespace vorton::demo
