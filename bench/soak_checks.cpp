// SPDX-License-Identifier: MIT
#include "soak_checks.h"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

#include "cli.h"  // demo::ApplyOptions: the demo's defaults beyond the scene file

namespace vorton::bench {

bool IsForced(const io::Scene& scene) {
    const Settings& s = scene.settings;
    return !scene.bodies.empty() || !scene.emitters.empty() || s.buoyancy || s.combustion;
}

Status PrepareDemoScene(const std::string& name, int threads, io::Scene* scene) {
    Status st = io::LoadScene(name, scene);
    if (!st.ok()) return st;
    // Exactly what vorton-demo does with no flags (adaptive sub-stepping on, ...), plus --threads.
    demo::Options o;
    o.settings.emplace_back(demo::FindSettingFlag("threads"), std::to_string(threads));
    return demo::ApplyOptions(o, scene, false);
}

Status ApplySetting(const std::string& key, const std::string& value, io::Scene* scene) {
    const demo::SettingFlag* f = demo::FindSettingFlag(key);
    if (!f) return Status::Invalid(key + "=" + value + ": not a vorton-demo setting flag");
    // A switch (--heat, --long-run) takes no value: "key" or "key=" sets it.
    if (!f->value && !value.empty()) return Status::Invalid(key + "=" + value + ": a switch takes no value");
    return f->apply("--" + key, value, scene);
}

Status ApplySettings(const std::string& list, io::Scene* scene) {
    std::stringstream in(list);
    for (std::string kv; std::getline(in, kv, ';');) {
        if (kv.empty()) continue;
        const std::size_t eq = kv.find('=');
        const Status st = eq == std::string::npos ? ApplySetting(kv, "", scene)
                                                  : ApplySetting(kv.substr(0, eq), kv.substr(eq + 1), scene);
        if (!st.ok()) return st;
    }
    return Status::Ok();
}

namespace {

double Ratio(double a, double b) {
    return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

std::string StepFailure(StatusCode c, int step) {
    const char* name = "Unknown";
    switch (c) {
        case StatusCode::Ok:
            name = "ok";
            break;
        case StatusCode::InvalidArgument:
            name = "Invalid";
            break;
        case StatusCode::CapacityReached:
            name = "CapacityReached";
            break;
        case StatusCode::NonFinite:
            name = "NonFinite";
            break;
        case StatusCode::IoError:
            name = "IoError";
            break;
    }
    return std::string(name) + "(" + std::to_string(step) + ")";
}

SoakResult RunSoak(const std::string& name, const SoakRun& run,
                   const std::function<void(const SoakSample&)>& onSample, const SoakBounds& bounds) {
    SoakResult r;
    r.scene = name;
    r.stepsRequested = run.steps;
    io::Scene scene;
    Status st = PrepareDemoScene(name, run.threads, &scene);
    if (st.ok()) st = ApplySettings(run.settings, &scene);
    if (st.ok()) st = Validate(scene.settings);
    std::unique_ptr<Simulation> sim;
    if (st.ok()) sim = io::CreateSimulation(scene, run.vortons, run.tracers, &st);
    if (!sim) {
        r.status = "Invalid(0)";
        r.message = st.message;
        return r;
    }
    r.forced = IsForced(scene);
    double maxSpeed = 0, maxEnergy = -std::numeric_limits<double>::infinity(), maxEnstrophy = 0, msSum = 0;
    for (int k = 1; k <= run.steps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const StepStatus ss = sim->Step(scene.dt);
        msSum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (!ss.ok()) {
            // The failed state is not measured: the library leaves it as the failing stage left it.
            r.status = StepFailure(ss.status.code, k);
            r.message = ss.status.message;
            break;
        }
        r.stepsCompleted = k;
        const Diagnostics d = sim->ComputeDiagnostics();
        if (k == 1) {
            r.energy0 = d.energy;
            r.enstrophy0 = d.enstrophy;
        }
        maxSpeed = std::max(maxSpeed, d.maxSpeed);
        if (sim->Time() <= bounds.speedWindow + 1e-9) r.speedReference = maxSpeed;
        maxEnergy = std::max(maxEnergy, d.energy);
        maxEnstrophy = std::max(maxEnstrophy, d.enstrophy);
        if (onSample && run.seriesEvery > 0 && (k == 1 || k % run.seriesEvery == 0))
            onSample({sim->StepIndex(), sim->Time(), d.energy, d.enstrophy, d.maxSpeed, sim->VortonCount()});
    }
    r.vortonsFinal = sim->VortonCount();
    r.msStepMean = r.stepsCompleted > 0 ? msSum / r.stepsCompleted : 0.0;
    r.maxSpeedRatio = Ratio(maxSpeed, r.speedReference);
    // 1 + (max E - E0) / |E0|: max E / E0 for a positive E0. Saffman's E = Sum u . (x cross alpha) is
    // negative for some vorticity fields that are not closed loops (crossed-tubes); the rise is then measured
    // against the magnitude, so "never above 1.1" still means "never more than 10 % of E0 above E0".
    r.energyRatio = 1.0 + Ratio(maxEnergy - r.energy0, std::abs(r.energy0));
    r.maxEnstrophyRatio = Ratio(maxEnstrophy, r.enstrophy0);
    return r;
}

std::vector<std::string> CheckSoak(const SoakResult& r, const SoakBounds& b) {
    std::vector<std::string> fail;
    char line[256];
    if (r.status != "ok")
        fail.push_back("status " + r.status + " after " + std::to_string(r.stepsCompleted) +
                       " steps: " + r.message);
    else if (r.stepsCompleted < r.stepsRequested)
        fail.push_back("completed " + std::to_string(r.stepsCompleted) + " of " +
                       std::to_string(r.stepsRequested) + " steps");
    // NaN ratios (nothing moved in the first 10 s, or no positive initial energy) fail: the check cannot
    // pass.
    if (!(r.maxSpeedRatio <= b.maxSpeedRatio)) {
        std::snprintf(line, sizeof line, "max speed ratio %.3g above %.3g (first-10-s max %.3g m/s)",
                      r.maxSpeedRatio, b.maxSpeedRatio, r.speedReference);
        fail.push_back(line);
    }
    if (!r.forced && !(r.energyRatio <= b.energyRatio)) {
        std::snprintf(line, sizeof line, "energy ratio %.4g above %.3g (unforced scene, E0 = %.4g)",
                      r.energyRatio, b.energyRatio, r.energy0);
        fail.push_back(line);
    }
    return fail;
}

const char* SoakCsvHeader() {
    return "scene,steps_completed,status,max_speed_ratio,energy_ratio,max_enstrophy_ratio,vortons_final,ms_"
           "step_mean";
}

std::string SoakCsvLine(const SoakResult& r) {
    char b[512];
    std::snprintf(b, sizeof b, "%s,%d,%s,%.6g,%.6g,%.6g,%zu,%.4g", r.scene.c_str(), r.stepsCompleted,
                  r.status.c_str(), r.maxSpeedRatio, r.energyRatio, r.maxEnstrophyRatio, r.vortonsFinal,
                  r.msStepMean);
    return b;
}

}  // namespace vorton::bench
