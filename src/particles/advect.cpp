// SPDX-License-Identifier: MIT
// Advection of vortons and tracers. Euler uses the velocity of the step's first evaluation; midpoint
// evaluates again at x + u dt/2 (second order) and moves with that velocity.
#include "particles/advect.h"

#include <algorithm>
#include <cstdint>

#include "core/finite.h"
#include "core/parallel.h"
#include "core/timer.h"
#include "velocity/velocity_stage.h"

namespace vorton::detail {

namespace {

constexpr int kLanes = LaneBounds16::kLanes;

struct AxpyResult {
    std::uint32_t bad = 0;
    Bounds box;
};

// One leaf of Axpy: positions, the finiteness flag and (WithBox) 16 lanes of min/max, all in one pass.
// InPlace: the positions are read from o* (x is out), otherwise from x* (distinct arrays), so that every
// pointer can be __restrict and the loop vectorises.
template <bool WithBox, bool InPlace>
void AxpyRange(const float* __restrict x0, const float* __restrict y0, const float* __restrict z0,
               const float* __restrict ux, const float* __restrict uy, const float* __restrict uz, float s,
               float* __restrict ox, float* __restrict oy, float* __restrict oz, std::size_t b, std::size_t e,
               AxpyResult* r) {
    const float* xx = InPlace ? ox : x0;
    const float* xy = InPlace ? oy : y0;
    const float* xz = InPlace ? oz : z0;
    LaneBounds16 lanes;
    std::uint32_t bad = 0;
    for (std::size_t i0 = b; i0 < e; i0 += kLanes) {
        const int m = int(std::min<std::size_t>(kLanes, e - i0));
        for (int l = 0; l < m; ++l) {
            const std::size_t i = i0 + std::size_t(l);
            const float px = xx[i] + ux[i] * s, py = xy[i] + uy[i] * s, pz = xz[i] + uz[i] * s;
            ox[i] = px;
            oy[i] = py;
            oz[i] = pz;
            bad |= NonFiniteBit(px) | NonFiniteBit(py) | NonFiniteBit(pz);
            if constexpr (WithBox) lanes.Add(l, px, py, pz);
        }
    }
    r->bad = bad;
    if constexpr (WithBox) r->box = lanes.Fold();
}

}  // namespace

bool Axpy(const Vec3Array& x, const Vec3Array& u, float s, Vec3Array* out, float* box) {
    const std::size_t n = x.size();
    out->resize(n);
    // The finiteness of what is written is checked in the same pass (NonFiniteBit), and with `box` its
    // bounding box is taken (exact min/max): the values are in registers, a separate scan would read the
    // arrays again. out may be x (in place): each item is read before it is written.
    const bool inPlace = out == &x;
    auto leaf = [&](std::size_t b, std::size_t e) {
        AxpyResult r;
        auto run = [&](auto kernel) {
            kernel(inPlace ? nullptr : x.x.data(), inPlace ? nullptr : x.y.data(), inPlace ? nullptr : x.z.data(),
                   u.x.data(), u.y.data(), u.z.data(), s, out->x.data(), out->y.data(), out->z.data(), b, e, &r);
        };
        if (box)
            inPlace ? run(AxpyRange<true, true>) : run(AxpyRange<true, false>);
        else
            inPlace ? run(AxpyRange<false, true>) : run(AxpyRange<false, false>);
        return r;
    };
    const AxpyResult r = ReduceHalving<AxpyResult>(0, n, 8192, leaf, [](AxpyResult l, const AxpyResult& q) {
        l.bad |= q.bad;
        l.box.Merge(q.box);
        return l;
    });
    if (box)
        for (int a = 0; a < 3; ++a) {
            box[a] = r.box.lo[a];
            box[3 + a] = r.box.hi[a];
        }
    return r.bad == 0;
}

void Advect(const Settings& settings, VelocityContext& vc, StageLog& log, VortonSet& vortons, TracerSet& tracers,
            float dt) {
    if (settings.integrator == Integrator::Midpoint) {
        // Predictor to the half step, then velocity there (vorticity as updated by this step's physics).
        Axpy(vortons.pos, vortons.vel, 0.5f * dt, &vortons.midPos);
        Axpy(tracers.pos, tracers.vel, 0.5f * dt, &tracers.midPos);
        EvaluateVelocity(settings, vortons, {vortons.midPos, &vortons.vel, &tracers.midPos, &tracers.vel}, vc, log);
    }
    MoveVortons(settings, vc, log, vortons, tracers, dt);
    log.verifiedFinite = AdvectTracers(tracers, dt, &log.times.ms[kPhaseAdvectTracers]) ? unsigned(kCheckTracerPos) : 0u;
}

void MoveVortons(const Settings& settings, VelocityContext& vc, StageLog& log, VortonSet& vortons,
                 TracerSet& tracers, float dt) {
    if (settings.integrator == Integrator::VortonMidpoint) {
        // The vortons only: the grid still covers the tracers (the same fit, hence the same mollified core,
        // as the step's first evaluation), which keep that evaluation's velocity (Euler).
        Axpy(vortons.pos, vortons.vel, 0.5f * dt, &vortons.midPos);
        EvaluateVelocity(settings, vortons, {vortons.midPos, &vortons.vel, &tracers.pos, &tracers.vel, &tracers.box},
                         vc, log, /*deferTracers=*/true);
    }
    AdvectVortons(vortons, dt, log);
}

void AdvectVortons(VortonSet& vortons, float dt, StageLog& log) {
    PhaseTimer timer;
    Axpy(vortons.pos, vortons.vel, dt, &vortons.pos);
    log.times.ms[kPhaseAdvectVortons] += timer.Lap();
}

bool AdvectTracers(TracerSet& tracers, float dt, double* ms) {
    PhaseTimer timer;
    const bool finite = Axpy(tracers.pos, tracers.vel, dt, &tracers.pos, tracers.box.box);
    tracers.box.valid = finite && tracers.Count() > 0;
    *ms += timer.Lap();
    return finite;
}

}  // namespace vorton::detail
