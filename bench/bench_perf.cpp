// SPDX-License-Identifier: MIT
// vorton-bench perf: ratios against this machine's own limits, each measured in the same run (issue 8):
//   direct_flops_fraction_of_peak  direct-kernel FLOP rate / add+mul peak (a throughput loop below)
//   tracer_bandwidth_fraction      tracer advection bytes/s / large-memcpy bandwidth
//   speedup_2_threads              whole-step 1-thread / 2-thread time on the reference load
//   ms_step_*                      median ms per step of the reference and scale loads (tree-grid, mollify 2)
//   ms_step_solver_<N>k[_method]   the vorton solver alone at 4k, 16k, 64k: tree-grid, Poisson free-space,
//                                  tree-vortons with original leaves
//   ms_pse_<N>k, ms_stretching_16k median ms of the PSE and stretching phases in the tree-grid solver loads
//   bytes_per_vorton/_tracer       particle storage per particle (capacity, without render history)
// CSV: metric,value,unit,target
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "bench_common.h"
#include "core/simd.h"
#include "simulation/simulation_impl.h"
#include "vorton/vorton.h"

namespace vorton::bench {

namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// Peak add+mul throughput: 16 independent accumulator vectors, x = x * m + a (a separate mul and add: the
// library is built without FMA contraction, so this is the peak its kernels can reach). GCC vector types
// keep the accumulators in registers; target_clones picks the widest ISA as for the direct kernel.
typedef float V16 __attribute__((vector_size(64)));
VORTON_SIMD_CLONES double PeakLoop(long iterations, float* sink) {
    constexpr int kAcc = 16, kLanes = 16;
    V16 x0 = {}, x1, x2, x3, x4, x5, x6, x7, x8, x9, x10, x11, x12, x13, x14, x15;
    for (int l = 0; l < kLanes; ++l) x0[l] = 1.0f + 0.001f * l;
    x1 = x0 * 1.01f; x2 = x0 * 1.02f; x3 = x0 * 1.03f; x4 = x0 * 1.04f; x5 = x0 * 1.05f; x6 = x0 * 1.06f;
    x7 = x0 * 1.07f; x8 = x0 * 1.08f; x9 = x0 * 1.09f; x10 = x0 * 1.1f; x11 = x0 * 1.11f; x12 = x0 * 1.12f;
    x13 = x0 * 1.13f; x14 = x0 * 1.14f; x15 = x0 * 1.15f;
    const float m = 0.99999f, add = 1e-6f;
    for (long it = 0; it < iterations; ++it) {
#define VORTON_STEP(v) v = v * m + add;
        VORTON_STEP(x0) VORTON_STEP(x1) VORTON_STEP(x2) VORTON_STEP(x3) VORTON_STEP(x4) VORTON_STEP(x5)
        VORTON_STEP(x6) VORTON_STEP(x7) VORTON_STEP(x8) VORTON_STEP(x9) VORTON_STEP(x10) VORTON_STEP(x11)
        VORTON_STEP(x12) VORTON_STEP(x13) VORTON_STEP(x14) VORTON_STEP(x15)
#undef VORTON_STEP
    }
    const V16 sum = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7 + x8 + x9 + x10 + x11 + x12 + x13 + x14 + x15;
    float s = 0;
    for (int l = 0; l < kLanes; ++l) s += sum[l];
    *sink = s;
    return 2.0 * kAcc * kLanes * double(iterations);  // flops
}

double PeakFlops() {
    float sink = 0;
    PeakLoop(1000000, &sink);  // warm-up
    double best = 0;
    for (int r = 0; r < 3; ++r) {
        const double t0 = Now();
        const double flops = PeakLoop(20000000, &sink);
        best = std::max(best, flops / (Now() - t0));
    }
    return best;
}

double CopyBandwidth() {
    const std::size_t bytes = std::size_t(256) << 20;  // 256 MiB: far beyond the caches
    std::vector<char> a(bytes, 1), b(bytes, 2);
    double best = 0;
    for (int r = 0; r < 3; ++r) {
        const double t0 = Now();
        std::memcpy(b.data(), a.data(), bytes);
        best = std::max(best, 2.0 * double(bytes) / (Now() - t0));  // read + write
    }
    return best + 0.0 * b[bytes / 2];
}

// The perf rows time the classic pipeline (Euler, none of the long-run devices: one velocity evaluation per
// step, as the article's sample and issue 16's solver targets), unless `defaults`: the library defaults.
std::unique_ptr<Simulation> Ring(int vortons, int tracers, int threads, bool fireBodies,
                                 VelocityMethod method = VelocityMethod::TreeGrid, LeafMode leaf = LeafMode::Super,
                                 bool defaults = false) {
    Settings s;
    if (!defaults) UseClassicDevices(&s);
    s.velocityMethod = method;
    s.leaf = leaf;
    s.poissonBoundary = PoissonBoundary::FreeSpace;
    s.mollify = 2.0f;
    s.threads = threads;
    s.viscosity = 0.01f;
    s.stretching = true;
    s.trackJerk = false;
    if (fireBodies) {
        s.heat = true;
        s.buoyancy = true;
        s.combustion = true;
    }
    RingDesc ring;
    ring.count = vortons;
    std::vector<VortonDesc> v;
    MakeRing(ring, s.ambientTemperature, &v);
    if (fireBodies)
        for (auto& d : v) {
            d.fuel = 0.5f;
            d.temperature = 600.0f;
        }
    std::vector<Vec3> t;
    MakeTracerBox({-1.5f, -1.5f, -0.5f}, {1.5f, 1.5f, 0.5f}, tracers, &t);
    Status st;
    auto sim = Simulation::Create(s, &st);
    if (!sim) {
        std::fprintf(stderr, "vorton-bench: %s\n", st.message.c_str());
        return nullptr;
    }
    sim->AddVortons(v);
    sim->AddTracers(t);
    if (fireBodies)
        for (float x : {-0.6f, 0.6f}) {
            BodyDesc b;
            b.position = {x, 0.0f, 0.5f};
            b.radius = 0.2f;
            b.mass = 0.05f;
            sim->AddBody(b);
        }
    return sim;
}

double Median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t m = v.size();
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

// Median ms per step over `steps` after `warm` warm-up steps (the median: a shared 2-vCPU machine has
// neighbours, and one preempted step must not move the figure); optionally the mean phase times and the
// median of each phase over the steps.
double MsPerStep(Simulation& sim, int warm, int steps, PhaseTimes* phases = nullptr, PhaseTimes* medians = nullptr) {
    for (int k = 0; k < warm; ++k) sim.Step(1.0f / 30.0f);
    std::vector<double> ms(std::size_t(std::max(steps, 1)));
    std::vector<double> phase[PhaseTimes::kCount];
    for (int k = 0; k < steps; ++k) {
        const double t0 = Now();
        sim.Step(1.0f / 30.0f);
        ms[std::size_t(k)] = 1e3 * (Now() - t0);
        for (int p = 0; p < PhaseTimes::kCount; ++p) {
            if (phases) phases->ms[p] += sim.LastPhaseTimes().ms[p] / steps;
            if (medians) phase[p].push_back(sim.LastPhaseTimes().ms[p]);
        }
    }
    if (medians)
        for (int p = 0; p < PhaseTimes::kCount; ++p) medians->ms[p] = phase[p].empty() ? 0.0 : Median(phase[p]);
    return Median(ms);
}

// MsPerStep of two simulations stepped alternately; the mean phase times of the second in *phases. With
// `mean`, the mean ms per step instead of the median (a pipeline with periodic work, the remesh every k
// steps, costs its mean: the median leaves those steps out).
void MsPerStepAlternating(Simulation& a, Simulation& b, int warm, int steps, double* msA, double* msB,
                          PhaseTimes* phases, bool mean = false) {
    for (int k = 0; k < warm; ++k) {
        a.Step(1.0f / 30.0f);
        b.Step(1.0f / 30.0f);
    }
    std::vector<double> ta(std::size_t(std::max(steps, 1))), tb(ta.size());
    for (int k = 0; k < steps; ++k) {
        double t0 = Now();
        a.Step(1.0f / 30.0f);
        ta[std::size_t(k)] = 1e3 * (Now() - t0);
        t0 = Now();
        b.Step(1.0f / 30.0f);
        tb[std::size_t(k)] = 1e3 * (Now() - t0);
        for (int p = 0; p < PhaseTimes::kCount; ++p) phases->ms[p] += b.LastPhaseTimes().ms[p] / steps;
    }
    auto average = [](const std::vector<double>& v) {
        double sum = 0.0;
        for (double x : v) sum += x;
        return sum / double(v.size());
    };
    *msA = mean ? average(ta) : Median(ta);
    *msB = mean ? average(tb) : Median(tb);
}

void Row(const char* metric, double value, const char* unit, const char* target) {
    std::printf("%s,%.6g,%s,%s\n", metric, value, unit, target);
    std::fflush(stdout);
}

// One comment line with the mean ms of each phase (PhaseTimes::Name order).
void PrintPhases(const char* load, const PhaseTimes& ph) {
    std::printf("# %s phases:", load);
    for (int p = 0; p < PhaseTimes::kCount; ++p) std::printf(" %s=%.2f", PhaseTimes::Name(p), ph.ms[p]);
    std::printf("\n");
}

}  // namespace

int RunPerf(bool quick) {
    std::printf("metric,value,unit,target\n");
    const int steps = quick ? 5 : 40;

    // 1. Direct kernel against the add/mul peak (same run, same core count: 1 thread each).
    const double peak = PeakFlops();
    {
        Settings s;
        s.velocityMethod = VelocityMethod::DirectVortons;
        s.threads = 1;
        s.viscosity = 0;
        s.stretching = false;
        s.trackJerk = false;
        RingDesc ring;
        ring.count = 8000;
        std::vector<VortonDesc> v;
        MakeRing(ring, 300, &v);
        Status st;
        auto sim = Simulation::Create(s, &st);
        sim->AddVortons(v);
        PhaseTimes ph;
        MsPerStep(*sim, 1, quick ? 2 : 5, &ph);
        // 26 flops per interaction: 3 sub, 3 mul + 2 add (d^2), sqrt, mul, div, 6 mul + 3 sub (cross),
        // 3 mul (x K), 3 add (accumulate); the core test and select are not counted.
        const double inter = double(v.size()) * double(v.size());
        const double flops = 26.0 * inter / (ph.ms[kPhaseVelocity] * 1e-3);
        std::printf("# peak add/mul %.3g GFLOP/s per core, direct kernel %.3g GFLOP/s (%.3g interactions/s)\n",
                    peak * 1e-9, flops * 1e-9, inter / (ph.ms[kPhaseVelocity] * 1e-3));
        Row("direct_flops_fraction_of_peak", flops / peak, "ratio", ">=0.25");
    }

    // 2. Tracer advection (x += u dt over SoA arrays: 36 bytes moved per tracer) against memcpy.
    {
        const double bw = CopyBandwidth();
        auto sim = Ring(1000, quick ? 500000 : 1000000, 1, false);
        PhaseTimes ph;
        MsPerStep(*sim, 1, steps, &ph);
        const double bytes = 36.0 * double(sim->TracerCount());
        const double rate = bytes / (ph.ms[kPhaseAdvectTracers] * 1e-3);
        std::printf("# memcpy %.3g GB/s, tracer advection %.3g GB/s (1 thread)\n", bw * 1e-9, rate * 1e-9);
        Row("tracer_bandwidth_fraction", rate / bw, "ratio", ">=0.5");
    }

    // 3. Reference load (the article sample's ring: ~1000 vortons + 256 000 tracers), 1 and 2 threads.
    // The two runs step alternately (1 thread, then 2, then 1 ...), so that both see the same state of a
    // shared machine (its speed drifts by tens of percent within a minute); medians of each.
    double ms1 = 0, ms2 = 0;
    {
        auto sim1 = Ring(1000, 256000, 1, false);
        auto sim2 = Ring(1000, 256000, 2, false);
        PhaseTimes ph;
        MsPerStepAlternating(*sim1, *sim2, 2, 2 * steps, &ms1, &ms2, &ph);
        PrintPhases("reference load (2 threads)", ph);
        Row("speedup_2_threads", ms1 / ms2, "ratio", ">=1.7");
        Row("ms_step_reference_load", ms2, "ms", "<=6");
    }
    // The library defaults (the long-run devices: vorton-midpoint, remeshing, SFS, relaxation) on the same
    // load against the classic pipeline, alternating, 2 threads (issue 14's cost target: <= 1.25x). In the
    // steady state a game pays for: after 60 steps (the remeshed population has grown to its cap, ~2x the
    // vortons, by step ~45), the mean over whole remesh periods (the remesh steps included).
    {
        auto classic = Ring(1000, 256000, 2, false);
        auto defaults = Ring(1000, 256000, 2, false, VelocityMethod::TreeGrid, LeafMode::Super, true);
        const int period = std::max(1, defaults->GetSettings().remeshInterval);
        double msClassic = 0, msDefaults = 0;
        PhaseTimes ph;
        MsPerStepAlternating(*classic, *defaults, 60, (quick ? 4 : 16) * period, &msClassic, &msDefaults, &ph, true);
        PrintPhases("defaults on the reference load (2 threads, mean)", ph);
        Row("ms_step_reference_load_defaults", msDefaults, "ms", "report");
        Row("defaults_cost_ratio_reference_load", msDefaults / msClassic, "ratio", "<=1.25");
    }
    {
        auto sim = Ring(1000, 256000, 2, true);
        PhaseTimes ph;
        Row("ms_step_reference_load_fire_bodies", MsPerStep(*sim, 2, steps, &ph), "ms", "<=6");
        PrintPhases("fire+bodies", ph);
    }
    // Body coupling (issue 5): 50k tracers and 4 bodies (dynamic sphere, spinning fixed sphere, kinematic
    // sphere moved by the host each step, dynamic box) against the same load without bodies.
    {
        auto plain = Ring(1000, 50000, 2, false);
        const double msPlain = MsPerStep(*plain, 2, steps);
        auto sim = Ring(1000, 50000, 2, false);
        BodyDesc b[4];
        b[0].position = {0.0f, 0.0f, 0.3f};
        b[0].mass = 0.02f;
        b[1].mode = BodyMode::Fixed;
        b[1].position = {0.9f, 0.0f, 0.0f};
        b[1].angularVelocity = {0.0f, 0.0f, 20.0f};
        b[2].mode = BodyMode::Kinematic;
        b[2].position = {-0.9f, 0.0f, -0.2f};
        b[2].velocity = {0.0f, 0.0f, 0.5f};
        b[3].shape = BodyShape::Box;
        b[3].position = {0.0f, 0.9f, 0.0f};
        b[3].halfExtents = {0.15f, 0.1f, 0.2f};
        b[3].mass = 0.5f;
        BodyHandle kinematic;
        for (int k = 0; k < 4; ++k) sim->AddBody(b[k], k == 2 ? &kinematic : nullptr);
        for (int k = 0; k < 2; ++k) sim->Step(1.0f / 30.0f);
        double total = 0, bodies = 0;
        for (int k = 0; k < steps; ++k) {
            BodyState d;  // the host drives its body each frame (the engine then moves it by v dt)
            sim->GetBodyState(kinematic, &d);
            d.velocity = {0.0f, 0.0f, 0.5f};
            sim->SetBodyState(kinematic, d);
            const double t0 = Now();
            sim->Step(1.0f / 30.0f);
            total += Now() - t0;
            bodies += sim->LastPhaseTimes().ms[kPhaseBodies];
        }
        const double msBodies = 1e3 * total / steps;
        std::printf("# body coupling, 1000 vortons + 50k tracers, 2 threads: %.3g ms/step without bodies, %.3g with 4, "
                    "bodies phase %.3g ms\n", msPlain, msBodies, bodies / steps);
        Row("ms_bodies_phase_50k_tracers_4_bodies", bodies / steps, "ms", "report");
        Row("body_coupling_step_ratio", msBodies / msPlain, "ratio", "report");
    }
    // 4. The vorton solver alone (no tracers) at 4k, 16k and 64k vortons: tree-grid (with the PSE and
    // stretching phases, medians over the steps), Poisson free-space and tree-vortons with original leaves
    // (issue 16's three methods). Row names without a suffix are tree-grid.
    for (int n : {4000, 16000, 64000}) {
        const int solverSteps = quick ? 3 : 10;
        auto sim = Ring(n, 0, 2, false);
        char name[64];
        std::snprintf(name, sizeof name, "ms_step_solver_%dk", n / 1000);
        PhaseTimes ph, med;
        Row(name, MsPerStep(*sim, 1, solverSteps, &ph, &med), "ms",
            n == 4000 ? "<=0.7" : n == 16000 ? "<=7.4" : "<=64");
        PrintPhases(name, ph);
        if (n != 4000) {
            std::snprintf(name, sizeof name, "ms_pse_%dk", n / 1000);
            Row(name, med.ms[kPhasePse], "ms", n == 16000 ? "<=1" : "<=4");
        }
        if (n == 16000) Row("ms_stretching_16k", med.ms[kPhaseStretching], "ms", "<=0.5");
        // The same with the Poisson solver (free-space boundary, mollify 2): at 64k vortons its velocity error
        // is below 3 % (docs/results/speed_error.csv), so it is the fast path there.
        auto poisson = Ring(n, 0, 2, false, VelocityMethod::Poisson);
        std::snprintf(name, sizeof name, "ms_step_solver_%dk_poisson_free_space", n / 1000);
        PhaseTimes pp;
        Row(name, MsPerStep(*poisson, 1, solverSteps, &pp), "ms",
            n == 4000 ? "report" : n == 16000 ? "<=7.4" : "<=64");
        PrintPhases(name, pp);
        // Tree-vortons with the original vortons in the leaves (the accurate treecode; issue 16 compares it
        // with the article sample's tree-vortons: 1.76 / 7.8 / 42.0 ms at 4k / 16k / 64k on this machine class).
        auto tree = Ring(n, 0, 2, false, VelocityMethod::TreeVortons, LeafMode::Original);
        std::snprintf(name, sizeof name, "ms_step_solver_%dk_tree_vortons", n / 1000);
        PhaseTimes pt;
        Row(name, MsPerStep(*tree, 1, solverSteps, &pt), "ms", n == 4000 ? "<1.76" : n == 16000 ? "<7.8" : "<42");
        PrintPhases(name, pt);
    }
    // 5. Scale loads.
    {
        auto sim = Ring(16000, 500000, 2, false);
        Row("ms_step_scale_16k_500k", MsPerStep(*sim, 1, quick ? 3 : 10), "ms", "runs");
    }
    {
        auto sim = Ring(64000, 1000000, 2, false);
        Row("ms_step_scale_64k_1m", MsPerStep(*sim, 1, quick ? 2 : 5), "ms", "runs");
        // 6. Memory per particle: capacities of the per-particle arrays the core keeps.
        const auto& im = sim->GetImpl();
        std::size_t vb = im.vortons.pos.bytes() + im.vortons.vort.bytes() + im.vortons.vel.bytes() + im.vortons.radius.capacity() * 4;
        for (const auto& h : im.vortons.hist) vb += h.bytes();
        vb += (im.vortons.temperature.capacity() + im.vortons.fuel.capacity() + im.vortons.flame.capacity() + im.vortons.age.capacity() +
               im.vortons.lifetime.capacity()) * 4;
        std::size_t tb = im.tracers.pos.bytes() + im.tracers.vel.bytes() +
                         (im.tracers.age.capacity() + im.tracers.lifetime.capacity()) * 4;
        Row("bytes_per_vorton", double(vb) / double(im.vortons.pos.size()), "B", "<=64");
        Row("bytes_per_tracer", double(tb) / double(im.tracers.pos.size()), "B", "<=32");
    }
    return 0;
}

}  // namespace vorton::bench
