// SPDX-License-Identifier: MIT
// The demo's run loop: load the scene, apply flags, step, write stats/frames, print the hash.
#pragma once

#include "cli.h"

namespace vorton::demo {

/// Returns the process exit code (0, 2 invalid input, 3 non-finite).
int Run(const Options& options);

/// Loads the scene named by the options (default scene when empty) and applies the flags.
Status PrepareScene(const Options& options, io::Scene* scene);

/// The default scene of `vorton-demo` with no arguments.
const char* DefaultScene();

}  // namespace vorton::demo
