// SPDX-License-Identifier: MIT
// The simulation object: creation, adding particles and emitters, read access. The step is in step.cpp.
#include "vorton/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <new>
#include <string>
#include <vector>

#include "core/fp_env.h"
#include "simulation/diagnostics.h"
#include "simulation/simulation_impl.h"
#include "velocity/direct.h"

namespace vorton {

namespace {

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

// Particle indices are 32-bit (outlier lists, partitions): the most particles of one kind that can exist.
constexpr std::size_t kMaxParticles = std::size_t(1) << 30;

}  // namespace

const char* PhaseTimes::Name(int i) {
    static const char* const names[kCount] = {"grid",       "tree", "velocity",       "stretching",
                                              "baroclinic", "combustion", "pse",            "heat",
                                              "advect_vortons", "advect_tracers", "bodies", "emit",
                                              "remesh"};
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
    impl->vortons.Configure(settings);
    impl->tracers.Configure(settings);
    // A fixed capacity is reserved up front, so no per-particle array (nor a span over it) moves during a
    // step: appends below the capacity never reallocate.
    try {
        impl->vortons.Reserve(settings.maxVortons);
        impl->tracers.Reserve(settings.maxTracers);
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
    if (s.settings.maxVortons && s.vortons.Count() + count > s.settings.maxVortons)
        return {StatusCode::CapacityReached, "vortons: " + std::to_string(s.vortons.Count() + count) +
                                                 " exceed settings.maxVortons = " + std::to_string(s.settings.maxVortons)};
    if (count > kMaxParticles - s.vortons.Count())
        return {StatusCode::CapacityReached, "vortons: count " + std::to_string(count) + " exceeds the limit of 2^30 vortons"};
    // The channels the description has; the others (age, lifetime) take their fill values.
    detail::VortonSet& vs = s.vortons;
    const std::size_t base = vs.Append(count, /*external=*/true);
    for (std::size_t i = 0; i < count; ++i) {
        vs.pos.set(base + i, v[i].position);
        vs.vort.set(base + i, v[i].vorticity);
        vs.radius[base + i] = v[i].radius;
        if (vs.Has(vs.kTemperature))
            vs.temperature[base + i] = v[i].temperature > 0 ? v[i].temperature : s.settings.ambientTemperature;
        if (vs.Has(vs.kFuel)) vs.fuel[base + i] = v[i].fuel;
        if (vs.Has(vs.kFlame)) vs.flame[base + i] = v[i].flame;
    }
    // The velocities are unknown until the next evaluation: all zero (as AddVortons always did).
    vs.vel.assign(vs.Count(), 0.0f);
    // Once set, the remesh's growth budget grows with what the host adds (particles/remesh.h).
    if (s.remeshState.budget > 0 && s.settings.remeshGrowth > 0)
        s.remeshState.budget += std::uint64_t(std::ceil(double(s.settings.remeshGrowth) * double(count)));
    return {};
}

Status Simulation::AddTracers(const Vec3* p, std::size_t count) {
    Impl& s = *mImpl;
    if (!p && count > 0) return Status::Invalid("tracers: null pointer with count " + std::to_string(count));
    for (std::size_t i = 0; i < count; ++i)
        if (!IsFinite(p[i])) return Status::Invalid("tracers[" + std::to_string(i) + "].position is not finite");
    if (s.settings.maxTracers && s.tracers.Count() + count > s.settings.maxTracers)
        return {StatusCode::CapacityReached, "tracers: " + std::to_string(s.tracers.Count() + count) +
                                                 " exceed settings.maxTracers = " + std::to_string(s.settings.maxTracers)};
    if (count > kMaxParticles - s.tracers.Count())
        return {StatusCode::CapacityReached, "tracers: count " + std::to_string(count) + " exceeds the limit of 2^30 tracers"};
    // Velocity 0 until the next evaluation; the scalars ambient (fill values) until the end of the next step.
    const std::size_t base = s.tracers.Append(count, /*external=*/true);
    for (std::size_t i = 0; i < count; ++i) s.tracers.pos.set(base + i, p[i]);
    return {};
}

const Settings& Simulation::GetSettings() const { return mImpl->settings; }
std::size_t Simulation::VortonCount() const { return mImpl->vortons.Count(); }
std::size_t Simulation::TracerCount() const { return mImpl->tracers.Count(); }
std::uint64_t Simulation::StepIndex() const { return mImpl->step; }
double Simulation::Time() const { return mImpl->time; }
Vec3Span Simulation::VortonPositions() const { return mImpl->vortons.pos.view(); }
Vec3Span Simulation::VortonVorticity() const { return mImpl->vortons.vort.view(); }
Span<const float> Simulation::VortonRadii() const { return {mImpl->vortons.radius.data(), mImpl->vortons.radius.size()}; }
Vec3Span Simulation::VortonVelocities() const { return mImpl->vortons.vel.view(); }
Vec3Span Simulation::TracerPositions() const { return mImpl->tracers.pos.view(); }
Vec3Span Simulation::TracerVelocities() const { return mImpl->tracers.vel.view(); }
std::uint64_t Simulation::StateHash() const { return detail::HashState(*mImpl); }
Diagnostics Simulation::ComputeDiagnostics() const { return detail::ComputeDiagnostics(*mImpl); }
const PhaseTimes& Simulation::LastPhaseTimes() const { return mImpl->log.times; }
Span<const float> Simulation::VortonAges() const { return {mImpl->vortons.age.data(), mImpl->vortons.age.size()}; }
Span<const float> Simulation::TracerAges() const { return {mImpl->tracers.age.data(), mImpl->tracers.age.size()}; }

TracerScalarSpans Simulation::TracerScalars() const {
    const detail::TracerSet& t = mImpl->tracers;
    auto span = [](const std::vector<float>& v) { return Span<const float>(v.data(), v.size()); };
    return {span(t.temperature), span(t.fuel), span(t.flame), span(t.smoke)};
}

// --- Emitters (particles/emitters.h runs them) ----------------------------------------------------------

Status Simulation::AddEmitter(const EmitterDesc& desc, EmitterHandle* handle) {
    Impl& s = *mImpl;
    Status st = Validate(desc);
    if (!st.ok()) return st;
    // The age channels exist from the first emitter on (pay for what you use): age 0, lifetime 0 = never dies.
    s.vortons.EnableAges();
    s.tracers.EnableAges();
    detail::EmitterState em;
    em.id = s.emitters.nextId++;
    em.desc = desc;
    s.emitters.items.push_back(em);
    if (handle) handle->id = em.id;
    return {};
}

Status Simulation::RemoveEmitter(EmitterHandle handle) {
    std::vector<detail::EmitterState>& items = mImpl->emitters.items;
    for (auto it = items.begin(); it != items.end(); ++it)
        if (it->id == handle.id) {
            items.erase(it);  // order of the others is kept (they run in insertion order)
            return {};
        }
    return Status::Invalid("emitter handle " + std::to_string(handle.id) + ": no such emitter");
}

std::size_t Simulation::EmitterCount() const { return mImpl->emitters.items.size(); }

void Simulation::SampleVelocity(const Vec3* points, std::size_t count, Vec3* out) const {
    const Impl& s = *mImpl;
    if (count == 0 || !points || !out) return;
    detail::SourceSet src;
    detail::Vec3Array t, u;
    t.resize(count);
    for (std::size_t i = 0; i < count; ++i) t.set(i, points[i]);
    s.arena->execute([&] {
        detail::BuildSources(s.vortons.pos, s.vortons.vort, s.vortons.radius, s.velocity.coreLength, &src);
        detail::DirectVelocity(src, t, &u);
    });
    for (std::size_t i = 0; i < count; ++i) out[i] = u.get(i) + s.settings.ambientVelocity;
}

namespace {

float CoreLengthOf(const Settings& settings, const detail::Vec3Array& vortons, const std::vector<float>& radius,
                   const detail::Vec3Array& tracers) {
    if (vortons.size() == 0) return 0.0f;
    const detail::Vec3Array* t = tracers.size() > 0 ? &tracers : nullptr;
    return detail::MollifiedCoreLength(settings, detail::FitVelocityGrid(vortons, radius, t, nullptr));
}

}  // namespace

float Simulation::KernelCoreLength() const {
    const Impl& s = *mImpl;
    return s.arena->execute([&] { return CoreLengthOf(s.settings, s.vortons.pos, s.vortons.radius, s.tracers.pos); });
}

float Simulation::KernelCoreLength(const Settings& settings, const std::vector<VortonDesc>& vortons,
                                   const std::vector<Vec3>& tracers) {
    detail::Vec3Array v, t;
    std::vector<float> radius(vortons.size());
    v.resize(vortons.size());
    t.resize(tracers.size());
    for (std::size_t i = 0; i < vortons.size(); ++i) {
        v.set(i, vortons[i].position);
        radius[i] = vortons[i].radius;
    }
    for (std::size_t i = 0; i < tracers.size(); ++i) t.set(i, tracers[i]);
    return CoreLengthOf(settings, v, radius, t);
}

}  // namespace vorton
