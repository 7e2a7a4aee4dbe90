// SPDX-License-Identifier: MIT
// The simulation object and its step: the pipeline of SPEC §2, one stage per file.
#include "vorton/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "bodies/bodies.h"
#include "core/diagnostics.h"
#include "core/finite.h"
#include "core/fp_env.h"
#include "core/parallel.h"
#include "core/simulation_impl.h"
#include "core/substeps.h"
#include "core/timer.h"
#include "particles/advect.h"
#include "physics/baroclinic.h"
#include "physics/combustion.h"
#include "physics/pse.h"
#include "physics/stretching.h"
#include "velocity/direct.h"
#include "velocity/velocity_stage.h"

namespace vorton {

namespace {

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

// NonFinite naming the item, the step (and sub-step when split) and the stage, or Ok.
Status CheckFinite(const Simulation::Impl& sim, unsigned groups, const char* stage, int sub, int subs) {
    const std::string item = detail::FirstNonFiniteItem(sim, groups);
    if (item.empty()) return {};
    std::string where = " at step " + std::to_string(sim.step + 1);
    if (subs > 1) where += " (sub-step " + std::to_string(sub + 1) + " of " + std::to_string(subs) + ")";
    return {StatusCode::NonFinite, "non-finite " + item + where + " after stage '" + stage + "'"};
}

// A fixed capacity is reserved up front, so no per-particle array (nor a span over it) moves during a
// step: push_back and resize below the capacity never reallocate.
void ReserveCapacity(Simulation::Impl& s) {
    const Settings& set = s.settings;
    const bool midpoint = set.integrator == Integrator::Midpoint;
    if (const std::size_t n = set.maxVortons) {
        for (detail::Vec3Array* a : {&s.pos, &s.vort, &s.vel, &s.hist[0], &s.hist[1], &s.hist[2]}) a->reserve(n);
        for (std::vector<float>* a : {&s.radius, &s.vortonAge, &s.vortonLifetime}) a->reserve(n);
        if (set.heat) {
            s.temperature.reserve(n);
            s.physics.heatResidual.reserve(n);
        }
        if (set.combustion) {
            s.fuel.reserve(n);
            s.flame.reserve(n);
        }
        if (midpoint) s.midPos.reserve(n);
    }
    if (const std::size_t m = set.maxTracers) {
        s.tracerPos.reserve(m);
        s.tracerVel.reserve(m);
        for (std::vector<float>* a : {&s.tracerAge, &s.tracerLifetime}) a->reserve(m);
        if (set.heat) s.tracerTemperature.reserve(m);
        if (set.combustion)
            for (std::vector<float>* a : {&s.tracerFuel, &s.tracerFlame, &s.tracerSmoke}) a->reserve(m);
        if (midpoint) s.midTracerPos.reserve(m);
    }
}

// Particle indices are 32-bit (outlier lists, partitions): the most particles of one kind that can exist.
constexpr std::size_t kMaxParticles = std::size_t(1) << 30;

}  // namespace

const char* PhaseTimes::Name(int i) {
    static const char* const names[kCount] = {"grid",       "tree", "velocity",       "stretching",
                                              "baroclinic", "combustion", "pse",            "heat",
                                              "advect_vortons", "advect_tracers", "bodies", "emit"};
    return i >= 0 && i < kCount ? names[i] : "unknown";
}

Simulation::Simulation(std::unique_ptr<Impl> impl) : mImpl(std::move(impl)) {}
Simulation::~Simulation() = default;

std::unique_ptr<Simulation> Simulation::Create(const Settings& settings, Status* status, tbb::task_arena* hostArena) {
    Status st = Validate(settings);
    if (status) *status = st;
    if (!st.ok()) return nullptr;
    auto impl = std::make_unique<Impl>();
    impl->settings = settings;
    try {
        ReserveCapacity(*impl);
    } catch (const std::bad_alloc&) {
        st = Status::Invalid("settings.maxVortons = " + std::to_string(settings.maxVortons) + ", maxTracers = " +
                             std::to_string(settings.maxTracers) + ": cannot reserve memory for the fixed capacity");
        if (status) *status = st;
        return nullptr;
    }
    if (hostArena) {
        impl->arena = hostArena;
    } else {
        const int threads = settings.threads > 0 ? settings.threads : tbb::task_arena::automatic;
        impl->ownArena = std::make_unique<tbb::task_arena>(threads);
        // Initialise under the canonical FP environment: the arena captures it for its workers.
        detail::ScopedFpEnv fpEnv;
        impl->ownArena->initialize();
        impl->arena = impl->ownArena.get();
    }
    return std::unique_ptr<Simulation>(new Simulation(std::move(impl)));
}

Status Simulation::AddVortons(const VortonDesc* v, std::size_t count) {
    Impl& s = *mImpl;
    // Validate everything first: a rejected call leaves the simulation unchanged.
    if (!v && count > 0) return Status::Invalid("vortons: null pointer with count " + std::to_string(count));
    for (std::size_t i = 0; i < count; ++i) {
        const std::string at = "vortons[" + std::to_string(i) + "].";
        if (!IsFinite(v[i].position)) return Status::Invalid(at + "position is not finite");
        if (!IsFinite(v[i].vorticity)) return Status::Invalid(at + "vorticity is not finite");
        if (!(std::isfinite(v[i].radius) && v[i].radius > 0))
            return Status::Invalid(at + "radius = " + Num(v[i].radius) + ": must be finite and > 0");
        if (!(std::isfinite(v[i].temperature) && v[i].temperature >= 0))
            return Status::Invalid(at + "temperature = " + Num(v[i].temperature) + ": must be finite and >= 0 K");
        if (!(v[i].fuel >= 0 && v[i].fuel <= 1)) return Status::Invalid(at + "fuel = " + Num(v[i].fuel) + ": must be in [0, 1]");
        if (!(v[i].flame >= 0 && v[i].flame <= 1 - v[i].fuel))
            return Status::Invalid(at + "flame = " + Num(v[i].flame) + ": must be in [0, 1 - fuel]");
    }
    if (s.settings.maxVortons && s.pos.size() + count > s.settings.maxVortons)
        return {StatusCode::CapacityReached, "vortons: " + std::to_string(s.pos.size() + count) +
                                                 " exceed settings.maxVortons = " + std::to_string(s.settings.maxVortons)};
    if (count > kMaxParticles - s.pos.size())
        return {StatusCode::CapacityReached, "vortons: count " + std::to_string(count) + " exceeds the limit of 2^30 vortons"};
    for (std::size_t i = 0; i < count; ++i) {
        s.pos.push_back(v[i].position);
        s.vort.push_back(v[i].vorticity);
        s.radius.push_back(v[i].radius);
        if (s.settings.heat)
            s.temperature.push_back(v[i].temperature > 0 ? v[i].temperature : s.settings.ambientTemperature);
        if (s.settings.combustion) {
            s.fuel.push_back(v[i].fuel);
            s.flame.push_back(v[i].flame);
        }
    }
    s.vel.assign(s.pos.size(), 0.0f);
    detail::AppendAges(s, count, 0);
    return {};
}

Status Simulation::AddTracers(const Vec3* p, std::size_t count) {
    Impl& s = *mImpl;
    if (!p && count > 0) return Status::Invalid("tracers: null pointer with count " + std::to_string(count));
    for (std::size_t i = 0; i < count; ++i)
        if (!IsFinite(p[i])) return Status::Invalid("tracers[" + std::to_string(i) + "].position is not finite");
    if (s.settings.maxTracers && s.tracerPos.size() + count > s.settings.maxTracers)
        return {StatusCode::CapacityReached, "tracers: " + std::to_string(s.tracerPos.size() + count) +
                                                 " exceed settings.maxTracers = " + std::to_string(s.settings.maxTracers)};
    if (count > kMaxParticles - s.tracerPos.size())
        return {StatusCode::CapacityReached, "tracers: count " + std::to_string(count) + " exceeds the limit of 2^30 tracers"};
    s.tracerBox.valid = false;
    for (std::size_t i = 0; i < count; ++i) s.tracerPos.push_back(p[i]);
    s.tracerVel.resize(s.tracerPos.size());
    detail::AppendAges(s, 0, count);
    detail::AppendAmbientTracerScalars(s, count);
    return {};
}

StepStatus Simulation::Step(float dt) {
    Impl& s = *mImpl;
    StepStatus result;
    if (!(std::isfinite(dt) && dt > 0)) {
        result.status = Status::Invalid("dt = " + Num(dt) + ": must be finite and > 0");
        return result;
    }
    // A failed step left non-finite values (or, out of memory, inconsistent arrays) in the state: refuse to
    // compute with them (no stage ever sees a NaN input) until RestoreSnapshot replaces the state.
    if (!s.failed.ok()) {
        result.status = {s.failed.code, "the state is unusable since an earlier step (" + s.failed.message +
                                            "); restore a snapshot to continue"};
        return result;
    }
    s.times = PhaseTimes{};
    detail::ScopedFpEnv fpEnv;  // the calling thread computes under the same environment as the workers
    // Out of memory in the middle of a step (an emitter asking for more particles than the machine holds)
    // leaves arrays of different lengths: reported, and the state refused like a non-finite one (the library
    // never throws).
    try {
        s.arena->execute([&] {
            const Settings& set = s.settings;
            int sub = 0, subs = 1;
            float h = dt;  // the (sub-)step
            auto stage = [&](const char* name, unsigned groups) {
                if (result.ok()) result.status = CheckFinite(s, groups & ~s.verifiedFinite, name, sub, subs);
                s.verifiedFinite = 0;
                return result.ok();
            };
            // 3-5. Physics stages in pipeline order (src/physics). A disabled stage is skipped entirely: no
            // time, no buffers (pay for what you use). They read and write vortons only; their finiteness
            // checks go to vortonStatus (they may run alongside the tracers' work, below).
            Status vortonStatus;
            auto physics = [&](bool enabled, int phase, const char* name, auto&& run) {
                if (!enabled) return true;
                detail::PhaseTimer timer;
                run();
                s.times.ms[phase] += timer.Lap();
                vortonStatus = CheckFinite(s, detail::kCheckStrength, name, sub, subs);
                return vortonStatus.ok();
            };
            auto vortonStages = [&] {
                const bool pse = set.viscosity > 0.0f;
                physics(set.stretching, kPhaseStretching, "stretching", [&] { detail::Stretch(s, h); }) &&
                    physics(set.buoyancy && set.buoyancyGain != 0.0f, kPhaseBaroclinic, "baroclinic",
                            [&] { detail::Baroclinic(s, h); }) &&
                    physics(set.combustion, kPhaseCombustion, "combustion", [&] { detail::Combust(s, h); }) &&
                    physics(pse, kPhasePse, "pse", [&] { detail::DiffuseVorticity(s, h); }) &&
                    physics(set.heat && set.diffusivity > 0.0f, kPhaseHeat, "heat", [&] { detail::DiffuseHeat(s, h, pse); });
            };
            // With Euler steps the tracers' whole share of a (sub-)step, sampling the node velocity and
            // moving, needs nothing the vorton stages compute: it runs alongside them (the vorton stages are
            // short loops over few vortons that leave a thread idle, the tracer passes are long), and the
            // results are checked afterwards in pipeline order. The bits are those of the serial order.
            const bool overlap = set.integrator == Integrator::Euler && s.tracerPos.size() > 0;
            const unsigned velocityChecks = detail::kCheckMotion | (overlap ? 0u : unsigned(detail::kCheckTracerVel));
            // 1-2. Grid, mollification and velocity from vorticity at vortons, nodes (and tracers).
            detail::EvaluateVelocity(s, s.pos, &s.tracerPos, &s.vel, &s.tracerVel, overlap);
            if (!stage("velocity", velocityChecks)) return;
            // Adaptive sub-stepping (core/substeps.h): stages 1-7 run subs times with dt / subs; the first
            // sub-step reuses the evaluation above. Jerk, emission and tracer scalars run once per step with dt.
            if (set.adaptiveSubsteps) subs = detail::EstimateSubsteps(s, dt).substeps;
            result.substeps = subs;
            h = subs == 1 ? dt : dt / float(subs);
            std::vector<BodyImpulse> impulses;  // summed over sub-steps (only when split)
            if (subs > 1) impulses.resize(s.bodies.size());
            for (sub = 0; sub < subs; ++sub) {
                if (sub > 0) {
                    detail::EvaluateVelocity(s, s.pos, &s.tracerPos, &s.vel, &s.tracerVel, overlap);
                    if (!stage("velocity", velocityChecks)) return;
                }
                if (overlap) {
                    // 3-5 || tracers' 5-6: sample the node velocity at the tracers, then move them.
                    bool velOk = true, posOk = false;
                    double ms[2] = {0.0, 0.0};
                    tbb::parallel_invoke(
                        [&] {
                            velOk = detail::SampleTracerVelocity(s, s.tracerPos, &s.tracerVel, &ms[0]);
                            if (velOk) posOk = detail::AdvectTracers(s, h, &ms[1]);
                        },
                        vortonStages);
                    s.times.ms[kPhaseVelocity] += ms[0];
                    s.times.ms[kPhaseAdvectTracers] += ms[1];
                    s.verifiedFinite = velOk ? unsigned(detail::kCheckTracerVel) : 0u;
                    if (!stage("velocity", detail::kCheckTracerVel)) return;
                    if (!(result.status = vortonStatus).ok()) return;
                    // 6. Advection of the vortons (the tracers moved above).
                    detail::AdvectVortons(s, h);
                    s.verifiedFinite = posOk ? unsigned(detail::kCheckTracerPos) : 0u;
                } else {
                    vortonStages();
                    if (!(result.status = vortonStatus).ok()) return;
                    // 6. Advection of vortons and tracers.
                    detail::Advect(s, h);
                }
                if (!stage("advection", detail::kCheckMotion | detail::kCheckTracerPos)) return;
                // 7. Fluid-body interaction, then body update (src/bodies; timed as kPhaseBodies inside).
                if (s.bodies.empty()) continue;
                result.status = detail::StepBodies(s, h);
                if (!stage("bodies", detail::kCheckAll & ~(detail::kCheckAges | detail::kCheckScalars))) return;
                for (std::size_t b = 0; b < impulses.size(); ++b) {
                    const BodyImpulse& i = s.bodies[b].impulse;
                    BodyImpulse& acc = impulses[b];
                    acc.linear = acc.linear + i.linear;
                    acc.angular = acc.angular + i.angular;
                    acc.linearFromVortons = acc.linearFromVortons + i.linearFromVortons;
                    acc.angularFromVortons = acc.angularFromVortons + i.angularFromVortons;
                    acc.heat += i.heat;
                    acc.vortonContacts += i.vortonContacts;
                    acc.tracerContacts += i.tracerContacts;
                }
            }
            for (std::size_t b = 0; b < impulses.size(); ++b) s.bodies[b].impulse = impulses[b];
            // Jerk metric from the new positions (SPEC §8).
            detail::UpdateJerk(s, dt);
            // 8. Emit and kill particles (particles/emitters.h), then sample the tracer scalars for rendering.
            detail::PhaseTimer emitTimer;
            detail::EmitAndKill(s, dt, &result.capacityReached);
            detail::SampleTracerScalars(s);
            s.times.ms[kPhaseEmit] += emitTimer.Lap();
            // Without emitters nothing was added or aged: only the sampled tracer scalars are new.
            if (!stage("emit", s.hasAges ? detail::kCheckAll : detail::kCheckScalars)) return;
        });
    } catch (const std::bad_alloc&) {
        result.status = {StatusCode::CapacityReached, "out of memory at step " + std::to_string(s.step + 1) +
                                                          " (" + std::to_string(s.pos.size()) + " vortons, " +
                                                          std::to_string(s.tracerPos.size()) + " tracers)"};
        s.failed = result.status;
    }
    if (result.status.code == StatusCode::NonFinite) s.failed = result.status;
    s.step += 1;
    s.time += dt;
    return result;
}

const Settings& Simulation::GetSettings() const { return mImpl->settings; }
std::size_t Simulation::VortonCount() const { return mImpl->pos.size(); }
std::size_t Simulation::TracerCount() const { return mImpl->tracerPos.size(); }
std::uint64_t Simulation::StepIndex() const { return mImpl->step; }
double Simulation::Time() const { return mImpl->time; }
Vec3Span Simulation::VortonPositions() const { return mImpl->pos.view(); }
Vec3Span Simulation::VortonVorticity() const { return mImpl->vort.view(); }
Span<const float> Simulation::VortonRadii() const { return {mImpl->radius.data(), mImpl->radius.size()}; }
Vec3Span Simulation::VortonVelocities() const { return mImpl->vel.view(); }
Vec3Span Simulation::TracerPositions() const { return mImpl->tracerPos.view(); }
Vec3Span Simulation::TracerVelocities() const { return mImpl->tracerVel.view(); }
std::uint64_t Simulation::StateHash() const { return detail::HashState(*mImpl); }
Diagnostics Simulation::ComputeDiagnostics() const { return detail::ComputeDiagnostics(*mImpl); }
const PhaseTimes& Simulation::LastPhaseTimes() const { return mImpl->times; }

void Simulation::SampleVelocity(const Vec3* points, std::size_t count, Vec3* out) const {
    const Impl& s = *mImpl;
    if (count == 0 || !points || !out) return;
    detail::SourceSet src;
    detail::Vec3Array t, u;
    t.resize(count);
    for (std::size_t i = 0; i < count; ++i) t.set(i, points[i]);
    s.arena->execute([&] {
        detail::BuildSources(s.pos, s.vort, s.radius, s.velocity.coreLength, &src);
        detail::DirectVelocity(src, t, &u);
    });
    for (std::size_t i = 0; i < count; ++i) out[i] = u.get(i) + s.settings.ambientVelocity;
}

}  // namespace vorton
