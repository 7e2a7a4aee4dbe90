// SPDX-License-Identifier: MIT
#include "trajectory_measure.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "soak_checks.h"

namespace vorton::bench {

double SaffmanSpeed(double circulation, double radius, double coreRadius) {
    return circulation / (4.0 * M_PI * radius) * (std::log(8.0 * radius / coreRadius) - 0.558);
}

Status PrepareTrajectoryScene(const std::string& name, int threads, io::Scene* scene) {
    const bool thin = name == "thin-ring";
    Status st = PrepareDemoScene(thin ? "ring" : name, threads, scene);
    if (!st.ok() || !thin) return st;
    // Issue 14: "A thinner ring (delta/R = 0.15, 8000 vortons)".
    scene->vortons.at(0).ring.coreRadius = 0.15f;
    scene->vortons.at(0).ring.count = 8000;
    scene->name = name;
    return st;
}

namespace {

struct Axis {
    double o[3], a[3];  // origin and unit direction of travel
};

Axis RingAxis(const io::VortonDistribution& d) {
    Axis ax{{d.ring.center.x, d.ring.center.y, d.ring.center.z},
            {d.ring.axis.x, d.ring.axis.y, d.ring.axis.z}};
    const double n = std::sqrt(ax.a[0] * ax.a[0] + ax.a[1] * ax.a[1] + ax.a[2] * ax.a[2]);
    for (double& c : ax.a) c /= n;
    return ax;
}

// Creates the simulation without tracers; fills run->status on failure.
std::unique_ptr<Simulation> Create(const io::Scene& scene, long vortons, TrajectoryRun* run) {
    io::Scene s = scene;
    s.tracers.clear();
    Status st;
    auto sim = io::CreateSimulation(s, vortons, -1, &st);
    if (!sim)
        run->status = "Invalid(0): " + st.message;
    else
        run->vortons = sim->VortonCount();
    return sim;
}

// One timed step; false (and run->status set) when it failed.
bool TimedStep(Simulation& sim, float dt, TrajectoryRun* run, double* msSum) {
    const auto t0 = std::chrono::steady_clock::now();
    const StepStatus ss = sim.Step(dt);
    *msSum += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!ss.ok()) {
        run->status = StepFailure(ss.status.code, run->steps + 1);
        return false;
    }
    ++run->steps;
    return true;
}

double Along(const double c[3], const Axis& ax) {
    return (c[0] - ax.o[0]) * ax.a[0] + (c[1] - ax.o[1]) * ax.a[1] + (c[2] - ax.o[2]) * ax.a[2];
}

// Ring membership per vorton: by id while the population is unchanged; when the count changes (remeshing,
// merging, splitting), every new vorton takes the label of the nearest vorton of the previous step.
struct RingLabels {
    std::vector<std::uint8_t> label;
    std::vector<float> px, py, pz;  // positions of the previous step

    void Update(const Simulation& sim) {
        const Vec3Span p = sim.VortonPositions();
        const std::size_t n = p.size();
        if (n != label.size()) {
            std::vector<std::uint8_t> next(n, 0);
            for (std::size_t i = 0; i < n; ++i) {
                double best = std::numeric_limits<double>::infinity();
                for (std::size_t j = 0; j < px.size(); ++j) {
                    const double dx = p.x[i] - px[j], dy = p.y[i] - py[j], dz = p.z[i] - pz[j];
                    const double d2 = dx * dx + dy * dy + dz * dz;
                    if (d2 < best) {
                        best = d2;
                        next[i] = label[j];
                    }
                }
            }
            label.swap(next);
        }
        px.assign(p.x.begin(), p.x.end());
        py.assign(p.y.begin(), p.y.end());
        pz.assign(p.z.begin(), p.z.end());
    }

    // |alpha|-weighted axial position of each ring's vortons.
    void Axial(const Simulation& sim, const Axis& ax, double s[2]) const {
        const Vec3Span p = sim.VortonPositions(), w = sim.VortonVorticity();
        const Span<const float> r = sim.VortonRadii();
        double sw[2] = {0, 0}, ss[2] = {0, 0};
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double wm =
                std::sqrt(double(w.x[i]) * w.x[i] + double(w.y[i]) * w.y[i] + double(w.z[i]) * w.z[i]);
            const double a = wm * double(r[i]) * r[i] * r[i];  // |alpha| up to the constant 4/3 pi
            const double c[3] = {p.x[i], p.y[i], p.z[i]};
            sw[label[i]] += a;
            ss[label[i]] += a * Along(c, ax);
        }
        for (int k = 0; k < 2; ++k) s[k] = sw[k] > 0 ? ss[k] / sw[k] : 0.0;
    }
};

}  // namespace

TrajectoryRun MeasureRing(const io::Scene& scene, long vortons, float dt, double tStart, double tEnd) {
    TrajectoryRun run;
    auto sim = Create(scene, vortons, &run);
    if (!sim) return run;
    const Axis ax = RingAxis(scene.vortons.at(0));
    double msSum = 0, c0 = 0, t0 = 0, e0 = 0;
    bool started = false;
    while (sim->Time() < tEnd - 0.5 * dt) {
        if (!TimedStep(*sim, dt, &run, &msSum)) break;
        const Diagnostics d = sim->ComputeDiagnostics();
        if (!started && sim->Time() >= tStart - 0.5 * dt) {
            started = true;
            c0 = Along(d.centroid, ax);
            t0 = sim->Time();
            e0 = d.energy;
        } else if (started) {
            run.speed = (Along(d.centroid, ax) - c0) / (sim->Time() - t0);
            run.energyDrift = std::max(run.energyDrift, std::abs(d.energy / e0 - 1.0));
        }
    }
    run.msStep = run.steps > 0 ? msSum / run.steps : 0;
    return run;
}

TrajectoryRun MeasureLeapfrog(const io::Scene& scene, float dt, double tEnd, int maxPasses) {
    TrajectoryRun run;
    run.period = std::numeric_limits<double>::quiet_NaN();
    auto sim = Create(scene, -1, &run);
    if (!sim) return run;
    const Axis ax = RingAxis(scene.vortons.at(0));
    // The first ring's vortons come first (ids in distribution order, io::BuildParticles).
    RingLabels rings;
    {
        io::Scene first = scene;
        first.vortons.resize(1);
        first.tracers.clear();
        std::vector<VortonDesc> v;
        std::vector<Vec3> t;
        io::BuildParticles(first, -1, -1, &v, &t);
        rings.label.assign(sim->VortonCount(), 1);
        std::fill(rings.label.begin(), rings.label.begin() + std::min(v.size(), rings.label.size()), 0);
        rings.Update(*sim);
    }
    double gapPrev = 0;
    {
        double s0[2];
        rings.Axial(*sim, ax, s0);
        gapPrev = s0[0] - s0[1];
    }
    const double hysteresis = 0.5 * scene.vortons[0].ring.coreRadius;
    int side = gapPrev > 0 ? 1 : -1;
    double lastCross = 0;
    double msSum = 0, e0 = 0, tPrev = 0;
    while (sim->Time() < tEnd - 0.5 * dt) {
        if (!TimedStep(*sim, dt, &run, &msSum)) break;
        const Diagnostics d = sim->ComputeDiagnostics();
        if (run.steps == 1)
            e0 = d.energy;
        else
            run.energyDrift = std::max(run.energyDrift, std::abs(d.energy / e0 - 1.0));
        // A diverging state still crosses the axial order, at random: stop counting before that (growth, not
        // Euler's steady loss of energy, marks it).
        if (run.steps > 1 && !(d.energy / e0 <= 1.0 + kDivergedEnergyGrowth && d.energy / e0 > 0.0)) {
            run.status = "Diverged(" + std::to_string(run.steps) + ")";
            break;
        }
        rings.Update(*sim);
        double sr[2];
        rings.Axial(*sim, ax, sr);
        const double gap = sr[0] - sr[1], t = sim->Time();
        // Hysteresis: side by side at a pass-through, the order may flicker for a few steps; a pass counts
        // once the gap exceeds half a core radius on the other side, at its last zero crossing.
        if ((gap < 0) != (gapPrev < 0)) lastCross = tPrev + (t - tPrev) * gapPrev / (gapPrev - gap);
        if (std::abs(gap) > hysteresis && (gap > 0) != (side > 0)) {
            run.passTimes.push_back(lastCross);
            side = gap > 0 ? 1 : -1;
        }
        gapPrev = gap;
        tPrev = t;
        if (maxPasses > 0 && int(run.passTimes.size()) >= maxPasses) break;
    }
    const std::size_t n = run.passTimes.size();
    if (n >= 2) run.period = 2.0 * (run.passTimes[1] - run.passTimes[0]);
    run.msStep = run.steps > 0 ? msSum / run.steps : 0;
    return run;
}

}  // namespace vorton::bench
