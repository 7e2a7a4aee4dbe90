// SPDX-License-Identifier: MIT
// Long-run ("soak") measurement and checks of issue 14, shared by `vorton-bench soak` and the ctest label
// `soak` (tests/soak/). A scene is prepared exactly as vorton-demo prepares it (the demo's
// demo::ApplyOptions with default options: adaptive sub-stepping on), optionally at rescaled vorton and
// tracer counts, and stepped while the diagnostics are tracked after every step.
//
// Measures (issue 14, "Targets"):
//   max_speed_ratio     = max over the run of Diagnostics::maxSpeed / its max over the first 10 s;
//   energy_ratio        = max over the run of Diagnostics::energy / the initial energy (for a negative
//                         initial energy, which Saffman's formula gives for open tubes: 1 + rise / |E0|);
//   max_enstrophy_ratio = max over the run of Diagnostics::enstrophy / the initial enstrophy.
// "Initial" is the state after the first step: Diagnostics::energy and ::maxSpeed use the velocity of the
// last step's advection, which does not exist before the first step.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scene.h"

namespace vorton::bench {

/// The targets of issue 14 ("Every built-in scene runs 18 000 steps ... with no NonFinite, with max speed
/// never above 5x its maximum over the first 10 s, and, for scenes without forcing, energy never above
/// 1.1x its initial value").
struct SoakBounds {
    double maxSpeedRatio = 5.0;  ///< Issue 14: max speed never above 5x its first-10-s maximum.
    double energyRatio = 1.1;    ///< Issue 14: unforced scenes' energy never above 1.1x the initial.
    double speedWindow = 10.0;   ///< s of simulated time that define the reference max speed.
};

/// One sample of the per-scene time series (`--series`).
struct SoakSample {
    std::uint64_t step = 0;
    double time = 0, energy = 0, enstrophy = 0, maxSpeed = 0;
    std::size_t vortons = 0;
};

struct SoakResult {
    std::string scene;
    int stepsRequested = 0;
    int stepsCompleted = 0;
    std::string status = "ok";  ///< "ok", or "NonFinite(step)", "CapacityReached(step)", "Invalid(step)", ...
    std::string message;        ///< The library's message of a failed step (names step and stage).
    bool forced = false;  ///< Bodies, emitters, buoyancy or combustion (the energy bound does not apply).
    double maxSpeedRatio = 0, energyRatio = 0, maxEnstrophyRatio = 0;
    double speedReference = 0;  ///< Max speed over the first SoakBounds::speedWindow seconds (m/s).
    double energy0 = 0, enstrophy0 = 0;
    std::size_t vortonsFinal = 0;
    double msStepMean = 0;  ///< Mean wall time of Simulation::Step (ms).
};

/// Per-scene run settings: steps and rescaled counts (-1 = the scene's own, as vorton-demo --vortons).
struct SoakRun {
    int steps = 18000;
    long vortons = -1, tracers = -1;
    int threads = 1;
    int seriesEvery = 0;  ///< > 0: call the sample callback every K steps (and at step 1).
    std::string settings;  ///< "key=value;..." vorton-demo setting flags on top of the defaults.
};

/// "NonFinite(432)": the status code's name and the step (1-based) at which it happened.
std::string StepFailure(StatusCode code, int step);

/// True when the scene has forcing: bodies, emitters, buoyancy or combustion (issue 14's "unforced").
bool IsForced(const io::Scene& scene);

/// Loads a built-in scene (or file) and applies vorton-demo's defaults beyond the scene file.
Status PrepareDemoScene(const std::string& name, int threads, io::Scene* scene);

/// Sets one vorton-demo setting flag (its name without dashes, e.g. velocity, integrator, mollify, theta)
/// on the scene, as `vorton-demo --KEY VALUE` would; the error names the flag and the value.
Status ApplySetting(const std::string& key, const std::string& value, io::Scene* scene);

/// Applies "key=value;key;..." (ApplySetting per item, a switch without a value); the error names it.
Status ApplySettings(const std::string& list, io::Scene* scene);

/// Runs the scene; stops at the first failed step. `onSample` (may be empty) receives the series.
SoakResult RunSoak(const std::string& name, const SoakRun& run,
                   const std::function<void(const SoakSample&)>& onSample = {},
                   const SoakBounds& bounds = {});

/// Issue 14's checks; returns one line per violated target (empty = pass).
std::vector<std::string> CheckSoak(const SoakResult& r, const SoakBounds& bounds = {});

/// `scene,steps_completed,status,max_speed_ratio,energy_ratio,max_enstrophy_ratio,vortons_final,ms_step_mean`.
const char* SoakCsvHeader();
std::string SoakCsvLine(const SoakResult& r);

}  // namespace vorton::bench
