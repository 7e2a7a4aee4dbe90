// SPDX-License-Identifier: MIT
// Fuzz target: the scene-file parser. Any input must give either a valid scene or an InvalidArgument
// status naming a path, never a crash, a hang or UB; valid small scenes are also stepped.
#include <cmath>
#include <cstdint>
#include <string>

#include "scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace vorton;
    const std::string text(reinterpret_cast<const char*>(data), size);
    io::Scene scene;
    const Status st = io::ParseScene(text, "fuzz.json", &scene);
    if (!st.ok()) {
        if (st.code != StatusCode::InvalidArgument || st.message.empty()) __builtin_trap();
        return 0;
    }
    // Keep the run cheap: cap the particle counts (also what emitters may add: the first fuzz run found
    // dt = 5 s with 6000 tracers/s, 30 000 new particles a step, slow but correct), the sub-steps, a few
    // steps, one thread.
    scene.settings.threads = 1;
    Settings& s = scene.settings;
    // Vortons are capped low: 1000 vortons emitted into one small box with dt = 5 s (found by fuzzing) make
    // the PSE stage take its 1024 crowding passes over all pairs in every sub-step, correct but ~10 s under
    // ASan.
    if (s.maxVortons == 0 || s.maxVortons > 128) s.maxVortons = 128;
    if (s.maxTracers == 0 || s.maxTracers > 1000) s.maxTracers = 1000;
    if (s.maxSubsteps > 2) s.maxSubsteps = 2;
    Status cs;
    auto sim = io::CreateSimulation(scene, 100, 200, &cs);
    if (!sim) return 0;
    for (int k = 0; k < 3; ++k) {
        const StepStatus ss = sim->Step(scene.dt);
        if (!ss.ok()) break;  // reported, not crashed
    }
    (void)sim->StateHash();
    return 0;
}
