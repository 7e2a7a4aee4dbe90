// SPDX-License-Identifier: MIT
// The simulation object and its step: the pipeline of SPEC §2, one stage per file.
#include "vorton/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "bodies/bodies.h"
#include "core/diagnostics.h"
#include "core/fp_env.h"
#include "core/parallel.h"
#include "core/simulation_impl.h"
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

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

// A stage's output is checked before the next stage runs, so a NaN is reported where it appears.
Status CheckFinite(const Simulation::Impl& sim, const char* stage) {
    struct Item {
        const char* name;
        std::size_t index;
    };
    const Item items[] = {{"vorton position", detail::FirstNonFinite(sim.pos)},
                          {"vorton vorticity", detail::FirstNonFinite(sim.vort)},
                          {"vorton velocity", detail::FirstNonFinite(sim.vel)},
                          {"vorton temperature", detail::FirstNonFinite(sim.temperature)},
                          {"vorton fuel", detail::FirstNonFinite(sim.fuel)},
                          {"vorton flame", detail::FirstNonFinite(sim.flame)},
                          {"tracer position", detail::FirstNonFinite(sim.tracerPos)},
                          {"tracer velocity", detail::FirstNonFinite(sim.tracerVel)}};
    for (const Item& it : items)
        if (it.index != kNone)
            return {StatusCode::NonFinite, "non-finite " + std::string(it.name) + " #" + std::to_string(it.index) +
                                               " at step " + std::to_string(sim.step + 1) + " after stage '" + stage + "'"};
    return {};
}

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
    for (std::size_t i = 0; i < count; ++i)
        if (!IsFinite(p[i])) return Status::Invalid("tracers[" + std::to_string(i) + "].position is not finite");
    if (s.settings.maxTracers && s.tracerPos.size() + count > s.settings.maxTracers)
        return {StatusCode::CapacityReached, "tracers: " + std::to_string(s.tracerPos.size() + count) +
                                                 " exceed settings.maxTracers = " + std::to_string(s.settings.maxTracers)};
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
    s.times = PhaseTimes{};
    detail::ScopedFpEnv fpEnv;  // the calling thread computes under the same environment as the workers
    s.arena->execute([&] {
        auto stage = [&](const char* name) {
            if (result.ok()) result.status = CheckFinite(s, name);
            return result.ok();
        };
        // 1-2. Grid, mollification and velocity from vorticity at vortons, nodes and tracers.
        detail::EvaluateVelocity(s, s.pos, &s.tracerPos, &s.vel, &s.tracerVel);
        if (!stage("velocity")) return;
        // 3-5. Physics stages in pipeline order (src/physics). A disabled stage is skipped entirely: no
        // time, no buffers (pay for what you use).
        const Settings& set = s.settings;
        auto physics = [&](bool enabled, int phase, const char* name, auto&& run) {
            if (!enabled) return true;
            detail::PhaseTimer timer;
            run();
            s.times.ms[phase] += timer.Lap();
            return stage(name);
        };
        if (!physics(set.stretching, kPhaseStretching, "stretching", [&] { detail::Stretch(s, dt); })) return;
        if (!physics(set.buoyancy && set.buoyancyGain != 0.0f, kPhaseBaroclinic, "baroclinic",
                     [&] { detail::Baroclinic(s, dt); }))
            return;
        if (!physics(set.combustion, kPhaseCombustion, "combustion", [&] { detail::Combust(s, dt); })) return;
        const bool pse = set.viscosity > 0.0f;
        if (!physics(pse, kPhasePse, "pse", [&] { detail::DiffuseVorticity(s, dt); })) return;
        if (!physics(set.heat && set.diffusivity > 0.0f, kPhaseHeat, "heat", [&] { detail::DiffuseHeat(s, dt, pse); }))
            return;
        // 6. Advection of vortons and tracers.
        detail::Advect(s, dt);
        if (!stage("advection")) return;
        // 7. Fluid-body interaction, then body update (src/bodies; timed as kPhaseBodies inside).
        if (result.ok()) result.status = detail::StepBodies(s, dt);
        if (!stage("bodies")) return;
        // Jerk metric from the new positions (SPEC §8).
        detail::UpdateJerk(s, dt);
        // 8. Emit and kill particles (particles/emitters.h), then sample the tracer scalars for rendering.
        detail::PhaseTimer emitTimer;
        detail::EmitAndKill(s, dt, &result.capacityReached);
        detail::SampleTracerScalars(s);
        s.times.ms[kPhaseEmit] += emitTimer.Lap();
        if (!stage("emit")) return;
    });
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
