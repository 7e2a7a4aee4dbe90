// SPDX-License-Identifier: MIT
// Jerk regressions (SPEC §8, seed article part 12, Figures 9 and 10): on the ring scene, the mean |jerk| of
// the vortons over a fixed window of steps, per velocity method.
//   * tree-grid and direct-grid without mollification are jerky: >= 3x direct-vortons (the seed: 5-30x);
//   * tree-grid with auto-mollification L = 2 tracks direct-vortons: within [0.5, 2]x (the seed's Fig. 10);
//   * a larger length scale is smoother still: jerk(L = 5) < jerk(L = 2).
// Measured (4088 vortons, steps 10..60, mean jerk_mean in m/s^3): direct-vortons 11.36; tree-grid off 51.4
// (4.5x), direct-grid off 42.3 (3.7x), tree-grid L = 2 14.3 (1.26x), L = 5 7.85; tree-vortons off: super
// leaves 27.3 (2.4x), original leaves 11.5 (1.01x). The seed: 4.7x for tree-grid off, 6x tree-vortons.
// These compare methods in the seed's pipeline (Euler, no remeshing); the last test holds the library
// defaults to the jerk of the converged motion.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>

#include "scene.h"
#include "test_util.h"

using namespace vorton;

namespace {

constexpr int kFirstStep = 10, kLastStep = 60;  // window (inclusive); jerk is valid from step 4

struct Config {
    VelocityMethod method;
    float mollify;
    LeafMode leaf = LeafMode::Super;
    /// The seed's pipeline (Euler, none of the long-run devices: UseClassicDevices), as in its figures; else
    /// the library defaults (vorton-midpoint, remeshing every 5 steps: the jerk is valid between remeshes).
    bool classic = true;
    Integrator integrator = Integrator::Euler;  ///< With classic.
    int refine = 1;  ///< dt = scene dt / refine, the window the same span of time.
};

// Mean over steps kFirstStep..kLastStep of the per-step ensemble mean |jerk| on the ring scene
// (scenes/ring.json: R = 1, delta = 0.2, Gamma = 4, 4000 vortons, dt = 1/30), without tracers.
double WindowJerk(const Config& c) {
    io::Scene scene;
    const Status st = io::LoadScene("ring", &scene);
    EXPECT_TRUE(st.ok()) << st.message;
    if (c.classic) {
        UseClassicDevices(&scene.settings);
        scene.settings.integrator = c.integrator;
    }
    scene.settings.velocityMethod = c.method;
    scene.settings.mollify = c.mollify;
    scene.settings.leaf = c.leaf;
    scene.settings.threads = 2;
    scene.tracers.clear();
    Status cs;
    auto sim = io::CreateSimulation(scene, 4000, 0, &cs);
    EXPECT_TRUE(sim) << cs.message;
    if (!sim) return 0.0;
    double sum = 0;
    int count = 0;
    for (int k = 1; k <= kLastStep * c.refine; ++k) {
        const StepStatus r = sim->Step(scene.dt / float(c.refine));
        EXPECT_TRUE(r.ok()) << r.status.message;
        if (!r.ok()) return 0.0;
        if (k < kFirstStep * c.refine) continue;
        const Diagnostics d = sim->ComputeDiagnostics();
        // A remesh starts the vortons' history again: the defaults' jerk is valid on 1 step of 5.
        if (c.classic) {
            EXPECT_TRUE(d.jerkValid) << "step " << k;
        }
        if (!d.jerkValid) continue;
        sum += d.jerkMean;
        ++count;
    }
    EXPECT_GT(count, 0);
    const double j = count > 0 ? sum / count : 0.0;
    std::printf("JERK method=%s mollify=%g leaf=%s pipeline=%s integrator=%s dt=1/%d vortons=%zu steps=%d..%d "
                "valid=%d jerk_mean=%.6g\n",
                ToString(c.method), c.mollify, ToString(c.leaf), c.classic ? "classic" : "defaults",
                ToString(sim->GetSettings().integrator), int(std::lround(c.refine / scene.dt)), sim->VortonCount(),
                kFirstStep * c.refine, kLastStep * c.refine, count, j);
    return j;
}

class Jerk : public ::testing::Test {
protected:
    static double Get(const Config& c) {
        const std::string key = std::string(ToString(c.method)) + "/" + std::to_string(c.mollify) + "/" +
                                ToString(c.leaf) + "/" + std::to_string(c.classic) + ToString(c.integrator) + "/" +
                                std::to_string(c.refine);
        static std::map<std::string, double> cache;
        auto it = cache.find(key);
        if (it != cache.end()) return it->second;
        return cache[key] = WindowJerk(c);
    }
    static double Baseline() { return Get({VelocityMethod::DirectVortons, 0.0f}); }
};

}  // namespace

TEST_F(Jerk, TreeGridWithoutMollificationIsJerky) {
    const double base = Baseline(), j = Get({VelocityMethod::TreeGrid, 0.0f});
    std::printf("jerk ratio tree-grid (mollify off) / direct-vortons = %.3g\n", j / base);
    EXPECT_GE(j, 3.0 * base);
}

TEST_F(Jerk, DirectGridWithoutMollificationIsJerky) {
    const double base = Baseline(), j = Get({VelocityMethod::DirectGrid, 0.0f});
    std::printf("jerk ratio direct-grid (mollify off) / direct-vortons = %.3g\n", j / base);
    EXPECT_GE(j, 3.0 * base);
}

TEST_F(Jerk, TreeGridWithAutoMollifyTwoTracksDirectVortons) {
    const double base = Baseline(), j = Get({VelocityMethod::TreeGrid, 2.0f});
    std::printf("jerk ratio tree-grid (L = 2) / direct-vortons = %.3g\n", j / base);
    EXPECT_GE(j, 0.5 * base);
    EXPECT_LE(j, 2.0 * base);
}

TEST_F(Jerk, LargerMollificationIsSmoother) {
    const double j2 = Get({VelocityMethod::TreeGrid, 2.0f}), j5 = Get({VelocityMethod::TreeGrid, 5.0f});
    std::printf("jerk tree-grid L = 5 / L = 2 = %.3g\n", j5 / j2);
    EXPECT_LT(j5, j2);
}

TEST_F(Jerk, TreeVortonsSuperLeavesAreJerkierThanOriginalLeaves) {
    // The seed: supervortons in the leaf layer act on nearby vortons like self-influence, so tree-vortons
    // stays jerky; original vortons in the leaves make it smooth. Measured: super / original = 2.4,
    // original / direct-vortons = 1.01 (4000 vortons, no mollification); bounds 1.5x and [0.5, 2]x.
    const double sup = Get({VelocityMethod::TreeVortons, 0.0f, LeafMode::Super});
    const double orig = Get({VelocityMethod::TreeVortons, 0.0f, LeafMode::Original});
    std::printf("jerk ratio tree-vortons super / original = %.3g, original / direct-vortons = %.3g\n", sup / orig,
                orig / Baseline());
    EXPECT_GE(sup, 1.5 * orig);
    EXPECT_GE(orig, 0.5 * Baseline());
    EXPECT_LE(orig, 2.0 * Baseline());
}

TEST_F(Jerk, DefaultsHaveTheJerkOfTheConvergedMotion) {
    // The jerk of the vortons is physical too: a vorton turning about the core at Omega has |jerk| = r Omega^3.
    // The converged motion (direct-vortons with the same mollified core, L = 2, explicit midpoint, dt / 4,
    // no remeshing: its jerk is the same at dt / 2, 46.4) is the reference. Euler at the scene's dt damps the core's turning (its energy
    // loss) and so shows about a quarter of that jerk; the defaults (tree-grid L = 2, vorton-midpoint,
    // remeshing) must show the converged jerk within [0.5, 2]x, not the noise of a jerky method (>= 3x the
    // smooth one, the tests above). Measured: reference 46.4, defaults 60.4 (1.30x), the classic pipeline's
    // Euler (tree-grid L = 2) 14.3 (0.31x).
    const double ref = Get({VelocityMethod::DirectVortons, 2.0f, LeafMode::Super, true, Integrator::Midpoint, 4});
    Config defaults{VelocityMethod::TreeGrid, 2.0f};
    defaults.classic = false;
    const double d = Get(defaults);
    std::printf("jerk ratio defaults / converged = %.3g, classic euler tree-grid L = 2 / converged = %.3g\n",
                d / ref, Get({VelocityMethod::TreeGrid, 2.0f}) / ref);
    EXPECT_GE(d, 0.5 * ref);
    EXPECT_LE(d, 2.0 * ref);
}
