// SPDX-License-Identifier: MIT
// vorton-bench speed-error: for each velocity method and setting, the cost of a step against the error of
// the velocity it advects with, and its jerk (SPEC §8, the seed's Figures 9-10).
//   error reference: direct summation in double precision at the same vorton positions with the vortons'
//   own (unmollified) cores; grid methods are sampled by interpolation exactly as the simulation does
//   (we read the velocity the Euler step advected with).
//   jerk_ratio: mean jerk over the same window divided by that of direct-vortons (mollify=off).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "bench_common.h"
#include "simulation/simulation_impl.h"
#include "scene.h"

namespace vorton::bench {

namespace {

struct Config {
    std::string method;  // CLI name
    std::string params;  // CLI option names, ';'-separated
};

// The settings sweep: every method, a theta sweep, L in {off, 1, 2, 5}, PIC regrid, leaf modes, Poisson bcs.
std::vector<Config> Sweep() {
    return {
        {"direct-vortons", "mollify=off"},
        {"direct-vortons", "mollify=2"},
        {"direct-grid", "mollify=off"},
        {"direct-grid", "mollify=2"},
        {"direct-grid", "mollify=off;regrid=pic"},
        {"tree-grid", "mollify=off;theta=0.5"},
        {"tree-grid", "mollify=1;theta=0.5"},
        {"tree-grid", "mollify=2;theta=0.25"},
        {"tree-grid", "mollify=2;theta=0.5"},
        {"tree-grid", "mollify=2;theta=1"},
        {"tree-grid", "mollify=1;theta=1"},
        {"tree-grid", "mollify=5;theta=0.5"},
        {"tree-grid", "mollify=2;theta=0.5;leaf=original"},
        {"tree-grid", "mollify=off;theta=0.5;regrid=pic"},
        {"tree-vortons", "mollify=off;theta=0.5"},
        {"tree-vortons", "mollify=off;theta=0.25"},
        {"tree-vortons", "mollify=off;theta=0.1;leaf=original"},
        {"tree-vortons", "mollify=off;theta=0.2;leaf=original"},
        {"tree-vortons", "mollify=off;theta=0.3;leaf=original"},
        {"tree-vortons", "mollify=off;theta=0.5;leaf=original"},
        {"poisson", "mollify=2;poisson-bc=tight"},
        {"poisson", "mollify=2;poisson-bc=expanded"},
        {"poisson", "mollify=2;poisson-bc=free-space"},
    };
}

bool Apply(const Config& c, Settings* s) {
    if (!Parse(c.method, &s->velocityMethod)) return false;
    std::size_t start = 0;
    while (start < c.params.size()) {
        std::size_t end = c.params.find(';', start);
        if (end == std::string::npos) end = c.params.size();
        const std::string kv = c.params.substr(start, end - start);
        const std::size_t eq = kv.find('=');
        const std::string k = kv.substr(0, eq), v = kv.substr(eq + 1);
        if (k == "mollify") s->mollify = v == "off" ? 0.0f : std::stof(v);
        else if (k == "theta") s->theta = std::stof(v);
        else if (k == "leaf") Parse(v, &s->leaf);
        else if (k == "regrid") Parse(v, &s->regrid);
        else if (k == "poisson-bc") Parse(v, &s->poissonBoundary);
        else return false;
        start = end + 1;
    }
    return true;
}

// Direct Biot-Savart sum in double with each vorton's own core (the accuracy reference).
std::vector<double> ReferenceVelocity(const std::vector<VortonDesc>& v, int threads) {
    const std::size_t n = v.size();
    std::vector<double> u(3 * n, 0.0);
    tbb::task_arena arena(threads);
    arena.execute([&] {
        tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
            double acc[3] = {0, 0, 0};
            const double xi[3] = {v[i].position.x, v[i].position.y, v[i].position.z};
            for (std::size_t j = 0; j < n; ++j) {
                const double s[3] = {xi[0] - v[j].position.x, xi[1] - v[j].position.y, xi[2] - v[j].position.z};
                const double d2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
                if (d2 == 0) continue;
                const double r = v[j].radius, rho2 = r * r;
                const double k = d2 < rho2 ? 1.0 / (rho2 * r) : 1.0 / (d2 * std::sqrt(d2));
                const double a[3] = {v[j].vorticity.x * r * r * r / 3, v[j].vorticity.y * r * r * r / 3,
                                     v[j].vorticity.z * r * r * r / 3};
                acc[0] += (a[1] * s[2] - a[2] * s[1]) * k;
                acc[1] += (a[2] * s[0] - a[0] * s[2]) * k;
                acc[2] += (a[0] * s[1] - a[1] * s[0]) * k;
            }
            for (int c = 0; c < 3; ++c) u[3 * i + c] = acc[c];
        });
    });
    return u;
}

struct Row {
    double msVelocity = 0, msStep = 0, rms = 0, max = 0, jerk = 0;
};

Row Measure(const io::Scene& scene, const Settings& settings, const std::vector<VortonDesc>& v,
            const std::vector<Vec3>& t, const std::vector<double>& ref, int steps, int jerkWindow) {
    Row row;
    Status st;
    auto sim = Simulation::Create(settings, &st);
    if (!sim) {
        std::fprintf(stderr, "vorton-bench: %s\n", st.message.c_str());
        return row;
    }
    sim->AddVortons(v);
    sim->AddTracers(t);
    // First step: velocity at the initial positions, compared with the reference.
    sim->Step(scene.dt);
    const Vec3Span u = sim->VortonVelocities();
    double e2 = 0, r2 = 0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double d[3] = {u.x[i] - ref[3 * i], u.y[i] - ref[3 * i + 1], u.z[i] - ref[3 * i + 2]};
        const double e = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        e2 += e;
        r2 += ref[3 * i] * ref[3 * i] + ref[3 * i + 1] * ref[3 * i + 1] + ref[3 * i + 2] * ref[3 * i + 2];
        row.max = std::max(row.max, e);
    }
    const double rmsRef = std::sqrt(r2 / double(v.size()));
    row.rms = std::sqrt(e2 / double(v.size())) / rmsRef;
    row.max = std::sqrt(row.max) / rmsRef;
    int jerkSamples = 0;
    for (int k = 1; k < steps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        sim->Step(scene.dt);
        row.msStep += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const PhaseTimes& pt = sim->LastPhaseTimes();
        row.msVelocity += pt.ms[kPhaseGrid] + pt.ms[kPhaseTree] + pt.ms[kPhaseVelocity];
        const Diagnostics d = sim->ComputeDiagnostics();
        if (d.jerkValid && k < jerkWindow) {  // the same window for every method (jerk decays in time)
            row.jerk += d.jerkMean;
            ++jerkSamples;
        }
    }
    row.msStep /= std::max(1, steps - 1);
    row.msVelocity /= std::max(1, steps - 1);
    row.jerk = jerkSamples ? row.jerk / jerkSamples : 0.0;
    return row;
}

}  // namespace

int RunSpeedError(bool quick, const std::string& csvPath) {
    std::FILE* csv = csvPath.empty() ? nullptr : std::fopen(csvPath.c_str(), "w");
    if (!csvPath.empty() && !csv) {
        std::fprintf(stderr, "vorton-bench: --csv %s: cannot open for writing\n", csvPath.c_str());
        return 2;
    }
    const char* header = "scene,method,params,vortons,tracers,threads,ms_velocity,ms_step,rms_rel_error,max_rel_error,jerk_mean,jerk_ratio\n";
    std::fputs(header, stdout);
    if (csv) std::fputs(header, csv);
    const int threads = 2;
    std::vector<int> sizes = {1000, 4000, 16000};
    if (!quick) sizes.push_back(64000);
    const int steps = quick ? 12 : 24;
    for (const char* sceneName : {"ring", "leapfrog"}) {
        io::Scene scene;
        Status st = io::LoadScene(sceneName, &scene);
        if (!st.ok()) {
            std::fprintf(stderr, "vorton-bench: %s\n", st.message.c_str());
            return 2;
        }
        for (int n : sizes) {
            std::vector<VortonDesc> v;
            std::vector<Vec3> t;
            io::BuildParticles(scene, n, 2 * n, &v, &t);
            const std::vector<double> ref = ReferenceVelocity(v, threads);
            double baseJerk = 0;
            for (const Config& c : Sweep()) {
                // O(N^2) methods at 64k take seconds per step: measure fewer steps there.
                const bool quadratic = c.method == "direct-vortons" || c.method == "direct-grid";
                if (quick && quadratic && n > 16000) continue;
                Settings s = scene.settings;
                s.threads = threads;
                s.viscosity = 0.0f;  // velocity solvers only: the same dynamics for every method
                s.stretching = false;
                if (!Apply(c, &s)) return 2;
                // Jerk over the first 8 steps at 64k for every method: the window direct-vortons can afford.
                const int window = n > 16000 ? std::min(steps, 8) : steps;
                const Row r = Measure(scene, s, v, t, ref, quadratic && n > 16000 ? window : steps, window);
                if (c.method == "direct-vortons" && c.params == "mollify=off") baseJerk = r.jerk;
                char line[512];
                std::snprintf(line, sizeof line, "%s,%s,%s,%zu,%zu,%d,%.4f,%.4f,%.6g,%.6g,%.6g,%.4g\n", sceneName,
                              c.method.c_str(), c.params.c_str(), v.size(), t.size(), threads, r.msVelocity, r.msStep,
                              r.rms, r.max, r.jerk, baseJerk > 0 ? r.jerk / baseJerk : 0.0);
                std::fputs(line, stdout);
                std::fflush(stdout);
                if (csv) std::fputs(line, csv);
            }
        }
    }
    if (csv) std::fclose(csv);
    return 0;
}

}  // namespace vorton::bench

namespace vorton::bench {

int RunJerkSeries(bool quick, const std::string& csvPath) {
    // Jerk over time per method (the seed's Figure 9) and per mollification length L (Figure 10), on the
    // ring scene, t = 0..8 s as in the seed.
    std::FILE* csv = csvPath.empty() ? nullptr : std::fopen(csvPath.c_str(), "w");
    if (!csvPath.empty() && !csv) {
        std::fprintf(stderr, "vorton-bench: --csv %s: cannot open for writing\n", csvPath.c_str());
        return 2;
    }
    const char* header = "scene,method,params,step,time,jerk_mean,jerk_rms\n";
    std::fputs(header, stdout);
    if (csv) std::fputs(header, csv);
    io::Scene scene;
    Status st = io::LoadScene("ring", &scene);
    if (!st.ok()) return 2;
    std::vector<VortonDesc> v;
    std::vector<Vec3> t;
    io::BuildParticles(scene, quick ? 2000 : 4000, 0, &v, &t);
    const std::vector<Config> configs = {
        {"direct-vortons", "mollify=off"},       {"direct-grid", "mollify=off"},
        {"tree-grid", "mollify=off;theta=0.5"},  {"tree-grid", "mollify=1;theta=0.5"},
        {"tree-grid", "mollify=2;theta=0.5"},    {"tree-grid", "mollify=5;theta=0.5"},
        {"tree-vortons", "mollify=off;theta=0.5"}, {"poisson", "mollify=2;poisson-bc=free-space"},
    };
    const int steps = quick ? 60 : 240;
    for (const Config& c : configs) {
        Settings s = scene.settings;
        s.threads = 2;
        s.viscosity = 0.0f;
        s.stretching = false;
        if (!Apply(c, &s)) return 2;
        auto sim = Simulation::Create(s, &st);
        if (!sim) return 2;
        sim->AddVortons(v);
        for (int k = 0; k < steps; ++k) {
            sim->Step(scene.dt);
            const Diagnostics d = sim->ComputeDiagnostics();
            if (!d.jerkValid) continue;
            char line[256];
            std::snprintf(line, sizeof line, "ring,%s,%s,%d,%.4f,%.6g,%.6g\n", c.method.c_str(), c.params.c_str(), k + 1,
                          sim->Time(), d.jerkMean, d.jerkRms);
            std::fputs(line, stdout);
            if (csv) std::fputs(line, csv);
        }
    }
    if (csv) std::fclose(csv);
    return 0;
}

}  // namespace vorton::bench
