// SPDX-License-Identifier: MIT
// End-to-end trajectory measures of issue 14, shared by `vorton-bench trajectory` and tests/soak/.
//
// Ring speed: the travel along the ring's axis of the |omega|-weighted vorton centroid
// (Diagnostics::centroid) between tStart and tEnd, divided by the elapsed time, against Saffman's speed of a
// Gaussian-core ring U = Gamma / (4 pi R) (ln(8R/delta) - 0.558) (Saffman 1970; 0.997 m/s for R = 1, delta =
// 0.2, Gamma = 4). Energy drift: max over the window of |E/E0 - 1| with E = Diagnostics::energy, E0 its value
// at tStart.
//
// Leapfrog pass-throughs: each vorton belongs to one ring, by id (the first ring's vortons come first);
// when the vorton count changes (remeshing, merging, splitting: ids are not preserved) every new vorton
// takes the ring of the nearest vorton of the previous step, so the labels stay attached to the fluid.
// The rings' axial positions are the |alpha|-weighted means of their vortons; a pass-through is a sign
// change of s_A - s_B (time interpolated linearly between steps; counted once the gap exceeds half the
// first ring's core radius on the other side, so a flickering order at a slow pass counts once); the period
// is the time for both rings to pass once, 2 (t_2 - t_1) from the first two passes: in scenes/leapfrog.json
// they converge in dt (direct-vortons, midpoint: 0.352 and 1.465 s at dt 1/120, 0.351 and 1.463 s at
// 1/240) while the third does not (2.62 s at 1/120, none by 4 s at 1/240). Tried and dropped: tracking
// two core centres in the meridional plane (s, rho) by nearest-centre (2-means) assignment, which needs no
// ids: the cores are elongated and close at a pass-through, the assignment fed back on the centres, and it
// found the first pass-through 0.1 s late and missed the second (id labels: 0.41 s and 1.0 s in
// scenes/leapfrog.json).
#pragma once

#include <string>
#include <vector>

#include "scene.h"

namespace vorton::bench {

/// Saffman's translation speed of a thin Gaussian-core ring (m/s).
double SaffmanSpeed(double circulation, double radius, double coreRadius);

/// The trajectory scenes: "ring" and "leapfrog" (scenes/*.json) and "thin-ring" (the ring with delta = 0.15,
/// 8000 vortons), with vorton-demo's defaults (PrepareDemoScene).
Status PrepareTrajectoryScene(const std::string& name, int threads, io::Scene* scene);

/// Common result of one trajectory run.
struct TrajectoryRun {
    std::string status = "ok";  ///< "ok" or e.g. "NonFinite(432)".
    int steps = 0;              ///< Steps completed.
    std::size_t vortons = 0;    ///< Vortons at the start.
    double msStep = 0;          ///< Mean wall ms per Step().
    double energyDrift = 0;     ///< max |E/E0 - 1| over the window.
    // Ring:
    double speed = 0;  ///< Centroid speed over the window (m/s).
    // Leapfrog:
    std::vector<double> passTimes;  ///< Simulated times of the pass-throughs (s).
    double period = 0;              ///< 2 (t_2 - t_1); NaN with fewer than 2 passes.
};

/// Steps a ring scene (first distribution a ring) at dt up to tEnd; the window starts at tStart. `vortons`
/// rescales the count as vorton-demo --vortons (-1 = the scene's). Tracers are dropped (they cost and
/// measure nothing here).
TrajectoryRun MeasureRing(const io::Scene& scene, long vortons, float dt, double tStart, double tEnd);

/// Leapfrog runs stop as "Diverged(step)" once E/E0 exceeds 1 + this, or turns negative: the cores are no
/// longer rings (today's engine reaches E/E0 = 1e11-1e22 before turning non-finite, and its last
/// "pass-throughs" are noise). Euler's steady energy loss (-40 % over 5 s) is not divergence.
constexpr double kDivergedEnergyGrowth = 0.5;

/// Steps a two-ring scene up to tEnd (or until maxPasses pass-throughs, 0 = no limit) and records the
/// pass-throughs; the energy window starts after the first step. Stops early as "Diverged(step)" (above).
TrajectoryRun MeasureLeapfrog(const io::Scene& scene, float dt, double tEnd, int maxPasses = 0);

}  // namespace vorton::bench
