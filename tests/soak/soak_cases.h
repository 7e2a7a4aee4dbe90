// SPDX-License-Identifier: MIT
// The soak label's scenes (tests/soak/): one row per built-in scene, shared by the defaults' soak
// (test_soak.cpp, DISABLED until the defaults meet issue 14) and the long-run configuration's
// (test_soak_long_run.cpp, enabled).
#pragma once

#include <ostream>

namespace soak {

struct SoakCase {
    const char* scene;
    int steps;
    long vortons, tracers;  // -1: as in the scene (emitter-only scenes start empty)
};

// steps >= 3000 (issue 14: "every built-in scene for >= 3000 steps"); counts about 1/3 of the scene's.
inline const SoakCase kCases[] = {
    {"candle", 3000, -1, -1},
    {"crossed-tubes", 3000, 1000, 2000},
    {"fire-lifts-ball", 3000, 1000, 2000},
    {"flow-past-ball", 3000, -1, -1},
    {"heavy-ball", 3000, 1000, 2000},
    {"hot-ball", 3000, 1000, 2000},
    {"jet-ring", 3000, -1, -1},
    {"large-flame", 3000, -1, -1},
    {"leapfrog", 3000, 2000, 2000},
    {"light-under-heavy", 3000, 1000, 2000},
    {"plume", 3000, -1, -1},
    {"projectile-spiral", 3000, 1000, 2000},
    {"projectile", 3000, 1000, 2000},
    {"ring", 3000, 1500, 2000},
    {"sphere-in-tube", 3000, 1000, 2000},
    {"spinning-sphere", 3000, 1000, 2000},
    {"stratified-ball", 3000, 1200, 2000},
    {"vortex-sheet", 3000, 1000, 2000},
    {"vortex-tube", 3000, 1000, 2000},
};

inline void PrintTo(const SoakCase& c, std::ostream* os) {
    *os << c.scene;
}

}  // namespace soak
