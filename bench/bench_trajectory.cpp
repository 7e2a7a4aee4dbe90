// SPDX-License-Identifier: MIT
// vorton-bench trajectory: the end-to-end error a user sees against the cost of a step (issue 14).
//   ring      (scenes/ring.json: R = 1, Gaussian delta = 0.2, Gamma = 4, nu = 0): centroid speed over
//             0.5-10 s (--quick: 0.5-3 s) against Saffman (0.997 m/s), max |E/E0 - 1| over that window;
//   thin-ring the same ring with delta = 0.15 (delta/R = 0.15) and 8000 vortons;
//   leapfrog  (scenes/leapfrog.json): pass-throughs and their period (trajectory_measure.h) against a
//             converged reference run (direct-vortons, midpoint, dt = 1/120) computed first, or read back
//             from the --csv FILE of an earlier run with the same end time (its row has role=reference).
// Every run starts from vorton-demo's defaults (PrepareDemoScene); a row's `params` are vorton-demo setting
// flags (ApplySetting: the CLI option names, ';'-separated) set on top, so a new setting is one line of
// kDevices. For leapfrog rows the measured pass-throughs follow the settings after " | " (passes=N
// at=T1/T2/... period=P, the pass-through times in s), and a failed run's status after another " | ".
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "bench_common.h"
#include "soak_checks.h"
#include "trajectory_measure.h"

namespace vorton::bench {

namespace {

// Stability-device settings to sweep, one line each (vorton-demo setting flags, ';'-separated, applied in
// order); "classic" (the seed's pipeline, no long-run device) is swept over every method x integrator x dt.
// The other lines run on the default method (tree-grid) with their own integrator, at both dt: one line
// per device or configuration; "long-run" is the library defaults.
const char* const kDevices[] = {
    "classic",
    "classic;core-accounting=on",
    "classic;integrator=vorton-midpoint;remesh=5",
    "classic;integrator=vorton-midpoint;relaxation=0.3",
    "long-run",
    "long-run;core-accounting=off",
    "long-run;smagorinsky=0",
    "long-run;sfs-model=vms;smagorinsky=0.45",
};

const char* const kMethods[] = {"tree-grid", "direct-vortons", "poisson", "tree-vortons"};

// Every integrator the build offers, in enum order (ToString/Parse round trip), so new ones appear here.
std::vector<std::string> Integrators() {
    std::vector<std::string> out;
    for (int i = 0; i < 64; ++i) {
        const Integrator m = Integrator(i);
        Integrator back;
        const std::string name = ToString(m);
        if (!Parse(name, &back) || back != m) break;
        out.push_back(name);
    }
    return out;
}

struct Row {
    std::string scene, method, params;
    long vortons = -1;  // -1: as in the scene
    float dt = 1.0f / 30.0f;
};

std::vector<Row> Sweep(bool quick) {
    std::vector<Row> rows;
    const std::vector<long> ringCounts = quick ? std::vector<long>{4000} : std::vector<long>{4000, 16000};
    auto add = [&](const char* method, const std::string& params, float dt) {
        for (const long n : ringCounts) rows.push_back({"ring", method, params, n, dt});
        rows.push_back({"thin-ring", method, params, 8000, dt});
        rows.push_back({"leapfrog", method, params, -1, dt});
    };
    for (const char* method : kMethods)
        for (const std::string& integrator : Integrators())
            for (const float dt : {1.0f / 30.0f, 1.0f / 60.0f})
                add(method, std::string(kDevices[0]) + ";integrator=" + integrator, dt);
    for (const char* device : kDevices)
        if (device != kDevices[0])
            for (const float dt : {1.0f / 30.0f, 1.0f / 60.0f}) add("tree-grid", device, dt);
    return rows;
}

Status Configure(const Row& row, io::Scene* scene) {
    Status st = PrepareTrajectoryScene(row.scene, 1, scene);
    if (!st.ok()) return st;
    if (!(st = ApplySetting("velocity", row.method, scene)).ok()) return st;
    if (!(st = ApplySettings(row.params, scene)).ok()) return st;
    return Validate(scene->settings);
}

std::string Num(double v) {
    if (!std::isfinite(v)) return "nan";
    char b[32];
    std::snprintf(b, sizeof b, "%.5g", v);
    return b;
}

std::string PassInfo(const TrajectoryRun& r) {
    std::string at;
    for (const double t : r.passTimes) at += (at.empty() ? "" : "/") + Num(t);
    return " | passes=" + std::to_string(r.passTimes.size()) + " at=" + (at.empty() ? "none" : at) +
           " period=" + Num(r.period);
}

// The reference period cached in an earlier CSV (a leapfrog row whose params contain role=reference and
// the same end time), or NaN.
double CachedReference(const std::string& csv, const std::string& key) {
    std::ifstream f(csv);
    for (std::string line; std::getline(f, line);) {
        if (line.rfind("leapfrog,", 0) != 0 || line.find(key) == std::string::npos) continue;
        // The measured period is the last "period=" of the params (the key's own "period=2(t2-t1)" names it).
        const std::size_t p = line.rfind("period=");
        if (p != std::string::npos) return std::strtod(line.c_str() + p + 7, nullptr);
    }
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

int RunTrajectory(const BenchArgs& a) {
    const bool quick = a.quick;
    const int threads = a.threads > 0 ? a.threads : 1;
    const double tStart = 0.5, tEnd = quick ? 3.0 : 10.0;
    const double leapEnd = quick ? 12.0 : 30.0;
    const int maxPasses = quick ? 3 : 5;
    const double saffman02 = SaffmanSpeed(4.0, 1.0, 0.2), saffman015 = SaffmanSpeed(4.0, 1.0, 0.15);
    std::printf(
        "# trajectory: ring window %.2g-%.2g s (Saffman %.4f m/s; thin %.4f m/s), "
        "leapfrog up to %.3g s or %d pass-throughs, %d thread(s)\n",
        tStart, tEnd, saffman02, saffman015, leapEnd, maxPasses, threads);

    // The converged leapfrog reference first (cached in the CSV of an earlier run with the same length).
    Row ref{"leapfrog", "direct-vortons", "classic;integrator=midpoint", -1, 1.0f / 120.0f};
    const std::string refKey =
        "role=reference;t_end=" + Num(leapEnd) + ";max_passes=" + std::to_string(maxPasses) + ";period=2(t2-t1)";
    std::string refLine;
    double refPeriod =
        a.csv.empty() ? std::numeric_limits<double>::quiet_NaN() : CachedReference(a.csv, refKey);
    io::Scene scene;
    Status st;
    if (std::isfinite(refPeriod)) {
        // The engine may have changed since: a stale reference is only avoided by removing the file.
        std::printf("# leapfrog reference period %.5g s (cached in %s; remove the file to recompute)\n",
                    refPeriod, a.csv.c_str());
        std::ifstream f(a.csv);
        for (std::string line; std::getline(f, line);)
            if (line.rfind("leapfrog,", 0) == 0 && line.find(refKey) != std::string::npos) refLine = line;
    } else {
        if (!(st = Configure(ref, &scene)).ok()) {
            std::fprintf(stderr, "vorton-bench: %s\n", st.message.c_str());
            return 2;
        }
        scene.settings.threads = threads;
        const TrajectoryRun r = MeasureLeapfrog(scene, ref.dt, leapEnd, maxPasses);
        refPeriod = r.period;
        std::printf("# leapfrog reference: %s after %d steps, %zu pass-throughs, period %.5g s\n",
                    r.status.c_str(), r.steps, r.passTimes.size(), r.period);
        refLine = "leapfrog," + ref.method + "," + ref.params + ";" + refKey + PassInfo(r) + "," +
                  std::to_string(r.vortons) + "," + Num(ref.dt) + "," + std::to_string(r.steps) + "," +
                  Num(r.msStep) + ",nan," + Num(r.energyDrift) + "," +
                  (std::isfinite(r.period) ? "0" : "nan");
    }

    const char* header = "scene,method,params,vortons,dt,steps,ms_step,speed_error,energy_drift,period_error";
    // The CSV is written as the rows come (after the cache was read), so an interrupted run keeps its rows.
    std::ofstream csv;
    if (!a.csv.empty()) {
        csv.open(a.csv);
        if (!csv) {
            std::fprintf(stderr, "vorton-bench: --csv %s: cannot open for writing\n", a.csv.c_str());
            return 2;
        }
        csv << header << "\n" << refLine << "\n" << std::flush;
    }
    std::printf("%s\n%s\n", header, refLine.c_str());
    std::fflush(stdout);
    for (const Row& row : Sweep(quick)) {
        if (!(st = Configure(row, &scene)).ok()) {
            std::fprintf(stderr, "vorton-bench: %s %s %s: %s\n", row.scene.c_str(), row.method.c_str(),
                         row.params.c_str(), st.message.c_str());
            return 2;
        }
        scene.settings.threads = threads;
        TrajectoryRun r;
        std::string speedError = "nan", periodError = "nan", params = row.params;
        if (row.scene == "leapfrog") {
            r = MeasureLeapfrog(scene, row.dt, leapEnd, maxPasses);
            periodError = Num(r.period / refPeriod - 1.0);
            params += PassInfo(r);
        } else {
            r = MeasureRing(scene, row.vortons, row.dt, tStart, tEnd);
            const double u = row.scene == "thin-ring" ? saffman015 : saffman02;
            if (r.status == "ok") speedError = Num(r.speed / u - 1.0);
        }
        if (r.status != "ok") params += " | " + r.status;
        const std::string line = row.scene + "," + row.method + "," + params + "," +
                                 std::to_string(r.vortons) + "," + Num(row.dt) + "," +
                                 std::to_string(r.steps) + "," + Num(r.msStep) + "," + speedError + "," +
                                 Num(r.energyDrift) + "," + periodError;
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
        if (csv.is_open()) csv << line << "\n" << std::flush;
    }
    return 0;
}

}  // namespace vorton::bench
