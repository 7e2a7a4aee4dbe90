// SPDX-License-Identifier: MIT
#include "run.h"

#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "progress.h"
#include "stats.h"

namespace vorton::demo {

const char* DefaultScene() { return "ring"; }

Status PrepareScene(const Options& o, io::Scene* scene) {
    Status st = io::LoadScene(o.scene.empty() ? DefaultScene() : o.scene, scene);
    if (!st.ok()) return st;
    return ApplyOptions(o, scene);
}

int Run(const Options& o) {
    io::Scene scene;
    Status st = PrepareScene(o, &scene);
    if (!st.ok()) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    std::unique_ptr<Simulation> sim = io::CreateSimulation(scene, o.vortons, o.tracers, &st);
    if (!sim) {
        std::fprintf(stderr, "vorton-demo: %s\n", st.message.c_str());
        return 2;
    }
    std::ofstream stats;
    if (!o.statsPath.empty()) {
        stats.open(o.statsPath);
        if (!stats) {
            std::fprintf(stderr, "vorton-demo: --stats %s: cannot open for writing\n", o.statsPath.c_str());
            return 2;
        }
    }
    Progress progress(scene.steps, o.quiet);
    for (int k = 0; k < scene.steps; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        const StepStatus ss = sim->Step(scene.dt);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        if (ss.status.code == StatusCode::NonFinite) {
            progress.Finish();
            std::fprintf(stderr, "vorton-demo: %s\n", ss.status.message.c_str());
            return 3;
        }
        if (!ss.ok()) {
            progress.Finish();
            std::fprintf(stderr, "vorton-demo: step %d: %s\n", k + 1, ss.status.message.c_str());
            return 2;
        }
        if (stats.is_open()) stats << StatsLine(*sim, ss, ms) << "\n";
        progress.Update(k + 1);
    }
    progress.Finish();
    if (o.hash) std::printf("state-hash: %016" PRIx64 "\n", sim->StateHash());
    return 0;
}

}  // namespace vorton::demo
