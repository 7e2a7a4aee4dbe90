// SPDX-License-Identifier: MIT
// Helpers of the hard-case suite (tests/hardcase, label hardcase; docs/robustness.md): every case steps at
// least 500 times, checks after every step that the step succeeded and the whole state is finite, and that
// the energy stays below twice its initial value unless the scene injects energy; each prints one line
// "HARDCASE case=... key=value ..." with its measured outcome (quoted in docs/robustness.md).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "test_util.h"

namespace vorton::hard {

constexpr int kMinSteps = 500;

inline bool Finite(Span<const float> a) {
    for (float v : a)
        if (!std::isfinite(v)) return false;
    return true;
}
inline bool Finite(const Vec3Span& a) { return Finite(a.x) && Finite(a.y) && Finite(a.z); }

/// Every float the public API exposes (particles, channels, tracers, bodies).
inline bool StateFinite(const Simulation& sim) {
    const TracerScalarSpans ts = sim.TracerScalars();
    if (!(Finite(sim.VortonPositions()) && Finite(sim.VortonVorticity()) && Finite(sim.VortonVelocities()) &&
          Finite(sim.VortonRadii()) && Finite(sim.TracerPositions()) && Finite(sim.TracerVelocities()) &&
          Finite(sim.VortonAges()) && Finite(sim.TracerAges()) && Finite(ts.temperature) && Finite(ts.fuel) &&
          Finite(ts.flame) && Finite(ts.smoke)))
        return false;
    for (const BodyInfo& b : sim.Bodies()) {
        const BodyDesc& d = b.desc;
        if (!(IsFinite(d.position) && IsFinite(d.velocity) && IsFinite(d.angularVelocity) &&
              IsFinite(b.impulse.linear) && IsFinite(b.impulse.angular)))
            return false;
    }
    return true;
}

struct Outcome {
    int steps = 0;
    double energy0 = 0, energyMaxRatio = 0;  ///< E after step 1; max |E| / |E0| (0 when E0 = 0 and E = 0).
    double energyScale = 0;                  ///< |E0|, or 1e-6 of the self-energy scale if larger.
    double maxSpeed = 0;                     ///< Largest Diagnostics::maxSpeed seen.
    int maxSubsteps = 1;
    double meanSubsteps = 0;
    int capacitySteps = 0;                   ///< Steps that reported capacityReached.
};

/// Steps `steps` times with dt. Fails the test at the first failed step or non-finite state, and (unless
/// `injects`) when |E| > 2 |E0|, E0 the energy after the first step (velocities exist from then on).
/// `each(k)` runs after step k (1-based) for case-specific checks.
inline Outcome Run(Simulation& sim, float dt, int steps, bool injects = false,
                   const std::function<void(int)>& each = {}) {
    Outcome o;
    double sub = 0;
    for (int k = 1; k <= steps; ++k) {
        const StepStatus st = sim.Step(dt);
        EXPECT_TRUE(st.ok()) << "step " << k << ": " << st.status.message;
        if (!st.ok()) return o;
        o.steps = k;
        o.maxSubsteps = std::max(o.maxSubsteps, st.substeps);
        sub += st.substeps;
        o.capacitySteps += st.capacityReached ? 1 : 0;
        const bool finite = StateFinite(sim);
        EXPECT_TRUE(finite) << "non-finite state after step " << k;
        if (!finite) return o;
        const Diagnostics d = sim.ComputeDiagnostics();
        o.maxSpeed = std::max(o.maxSpeed, d.maxSpeed);
        if (k == 1) {
            o.energy0 = d.energy;
            // The reference is |E0|, but at least 1e-6 of the vortons' self-energy scale Sum |alpha|^2 /
            // (4 pi r): Saffman's E only sees the velocity at the vortons, which for a lone vorton is
            // round-off (1e-13 with grid interpolation), and the bound is about real growth.
            const Vec3Span w = sim.VortonVorticity();
            const Span<const float> r = sim.VortonRadii();
            double self = 0;
            for (std::size_t i = 0; i < w.size(); ++i) {
                const double alpha = 4.18879 * double(r[i]) * r[i] * r[i] * Length(w[i]);
                self += alpha * alpha / (12.566 * r[i]);
            }
            o.energyScale = std::max(std::fabs(o.energy0), 1e-6 * self);
        }
        const double ratio = o.energyScale > 0 ? std::fabs(d.energy) / o.energyScale : (d.energy == 0 ? 0 : 1e300);
        o.energyMaxRatio = std::max(o.energyMaxRatio, ratio);
        if (!injects) {
            // The bound of the suite: energy never above twice its initial value.
            EXPECT_LE(ratio, 2.0) << "energy " << d.energy << " vs initial " << o.energy0 << " at step " << k;
            if (ratio > 2.0) return o;
        }
        if (each) each(k);
        if (::testing::Test::HasFatalFailure()) return o;
    }
    o.meanSubsteps = sub / steps;
    return o;
}

inline void Report(const std::string& name, const Outcome& o, const std::string& property) {
    std::printf("HARDCASE case=%s steps=%d energy_max_ratio=%.4g max_speed=%.4g substeps_max=%d substeps_mean=%.2f "
                "capacity_steps=%d %s\n",
                name.c_str(), o.steps, o.energyMaxRatio, o.maxSpeed, o.maxSubsteps, o.meanSubsteps, o.capacitySteps,
                property.c_str());
}

/// Settings of the suite: the library defaults with adaptive sub-stepping on (as vorton-demo runs).
inline Settings Robust(int threads = 2) {
    Settings s;
    s.adaptiveSubsteps = true;
    s.threads = threads;
    return s;
}

inline std::string Kv(const char* key, double v) {
    char b[96];
    std::snprintf(b, sizeof b, "%s=%.6g", key, v);
    return b;
}

}  // namespace vorton::hard
