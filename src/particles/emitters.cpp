// SPDX-License-Identifier: MIT
// Emit/kill stage (SPEC §2 step 8).
//   carry-over:  c += rate dt;  n = floor(c);  c -= n        (double; the rate is exact on average)
//   birth time:  particle j of n is born tau_j = dt (n - j - U_j) / n before the end of the step (so id
//                order is birth order) and moved by its template velocity over tau_j; a steady emitter
//                gives a stream, not puffs
//   randomness:  U = Uniform01(seed, step, emission index, stream)   (src/core/rng.h)
// Everything is a pure function of the emitter state and the step, so the emitted particles are the same
// for any thread count. Kill by age compacts every channel of the set stably (ids = emission order).
#include "particles/emitters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "core/particle_sets.h"

namespace vorton {

namespace {

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

const char* const kTypes[] = {"tracer", "vorton"};
const char* const kShapes[] = {"box", "ring"};

}  // namespace

const char* ToString(EmitterType t) {
    return std::size_t(t) < 2 ? kTypes[std::size_t(t)] : "unknown";
}
const char* ToString(EmitterShape s) {
    return std::size_t(s) < 2 ? kShapes[std::size_t(s)] : "unknown";
}
bool Parse(const std::string& name, EmitterType* out) {
    for (std::size_t i = 0; i < 2; ++i)
        if (name == kTypes[i]) {
            *out = EmitterType(i);
            return true;
        }
    return false;
}
bool Parse(const std::string& name, EmitterShape* out) {
    for (std::size_t i = 0; i < 2; ++i)
        if (name == kShapes[i]) {
            *out = EmitterShape(i);
            return true;
        }
    return false;
}

Status Validate(const EmitterDesc& d) {
    Status st;
    auto require = [&](bool ok, const char* field, double v, const char* expect) {
        if (st.ok() && !ok)
            st = Status::Invalid(std::string("emitter.") + field + " = " + Num(v) + ": " + expect);
    };
    auto vec = [&](const char* field, Vec3 v) {
        for (int a = 0; a < 3; ++a) {
            const std::string f = std::string(field) + "[" + char('0' + a) + "]";
            require(std::isfinite(v[a]), f.c_str(), v[a], "must be finite");
        }
    };
    auto spread = [&](const char* field, Vec3 v) {
        for (int a = 0; a < 3; ++a) {
            const std::string f = std::string(field) + "[" + char('0' + a) + "]";
            require(std::isfinite(v[a]) && v[a] >= 0, f.c_str(), v[a], "must be finite and >= 0");
        }
    };
    require(d.type == EmitterType::Tracer || d.type == EmitterType::Vorton, "type", int(d.type),
            "unknown type");
    require(d.shape == EmitterShape::Box || d.shape == EmitterShape::Ring, "shape", int(d.shape),
            "unknown shape");
    require(std::isfinite(d.rate) && d.rate >= 0 && d.rate <= 1e9f, "rate", d.rate,
            "must be in [0, 1e9] particles/s");
    require(std::isfinite(d.maxAge) && d.maxAge >= 0, "maxAge", d.maxAge,
            "must be finite and >= 0 s (0 = never)");
    require(std::isfinite(d.period) && d.period >= 0, "period", d.period,
            "must be finite and >= 0 s (0 = always on)");
    require(std::isfinite(d.duty) && d.duty > 0 && d.duty <= 1, "duty", d.duty, "must be in (0, 1]");
    vec("min", d.min);
    vec("max", d.max);
    for (int a = 0; a < 3; ++a) {
        const std::string f = std::string("max[") + char('0' + a) + "]";
        require(!(d.max[a] < d.min[a]), f.c_str(), d.max[a], "must be >= min on every axis");
    }
    vec("center", d.center);
    vec("axis", d.axis);
    require(!(d.shape == EmitterShape::Ring && Length(d.axis) == 0), "axis", 0, "must be non-zero");
    require(std::isfinite(d.ringRadius) && d.ringRadius > 0, "ringRadius", d.ringRadius,
            "must be finite and > 0");
    require(std::isfinite(d.ringWidth) && d.ringWidth >= 0 && d.ringWidth < 2 * d.ringRadius, "ringWidth",
            d.ringWidth, "must be in [0, 2 ringRadius)");
    require(std::isfinite(d.ringHeight) && d.ringHeight >= 0, "ringHeight", d.ringHeight,
            "must be finite and >= 0");
    vec("velocity", d.velocity);
    spread("velocitySpread", d.velocitySpread);
    vec("vorticity", d.vorticity);
    spread("vorticitySpread", d.vorticitySpread);
    require(std::isfinite(d.radius) && d.radius > 0, "radius", d.radius, "must be finite and > 0");
    require(std::isfinite(d.temperature) && d.temperature >= 0, "temperature", d.temperature,
            "must be finite and >= 0 K (0 = ambient)");
    require(std::isfinite(d.temperatureSpread) && d.temperatureSpread >= 0 &&
                (d.temperature == 0 || d.temperatureSpread < d.temperature),
            "temperatureSpread", d.temperatureSpread, "must be >= 0 and < temperature");
    require(std::isfinite(d.fuelSpread) && d.fuelSpread >= 0, "fuelSpread", d.fuelSpread,
            "must be finite and >= 0");
    require(std::isfinite(d.flameSpread) && d.flameSpread >= 0, "flameSpread", d.flameSpread,
            "must be finite and >= 0");
    require(std::isfinite(d.fuel) && d.fuel - d.fuelSpread >= 0 && d.fuel + d.fuelSpread <= 1, "fuel", d.fuel,
            "fuel +- fuelSpread must stay in [0, 1]");
    require(std::isfinite(d.flame) && d.flame - d.flameSpread >= 0 &&
                d.fuel + d.fuelSpread + d.flame + d.flameSpread <= 1,
            "flame", d.flame,
            "flame - flameSpread must be >= 0 and fuel + fuelSpread + flame + flameSpread <= 1");
    return st;
}

namespace detail {

namespace {

// Random streams of one emitted particle (one counter-based draw each).
enum Stream : std::uint64_t {
    kPos0 = 0,
    kPos1,
    kPos2,
    kBirth,
    kVel0,
    kVel1,
    kVel2,
    kVort0,
    kVort1,
    kVort2,
    kTemperature,
    kFuel,
    kFlame,
};

constexpr double kTwoPi = 6.28318530717958647692;

struct Frame {
    Vec3 e1, e2, axis;
};

Frame RingFrame(Vec3 axis) {
    Frame f;
    f.axis = axis / Length(axis);
    const Vec3 helper = std::fabs(f.axis.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    f.e1 = Cross(helper, f.axis);
    f.e1 = f.e1 / Length(f.e1);
    f.e2 = Cross(f.axis, f.e1);
    return f;
}

// Birth point and the local frame (tangential, radial, axial) that vector templates are given in.
struct Birth {
    Vec3 position, t, r, a;
};

Birth SampleBirth(const EmitterDesc& d, const Frame& frame, std::uint64_t step, std::uint64_t index) {
    const std::uint64_t seed = d.seed;
    Birth b;
    if (d.shape == EmitterShape::Box) {
        const Vec3 ext = d.max - d.min;
        b.position = {d.min.x + ext.x * Uniform01(seed, step, index, kPos0),
                      d.min.y + ext.y * Uniform01(seed, step, index, kPos1),
                      d.min.z + ext.z * Uniform01(seed, step, index, kPos2)};
        b.t = {1, 0, 0};
        b.r = {0, 1, 0};
        b.a = {0, 0, 1};
        return b;
    }
    // Ring: uniform in the annulus area (r^2 uniform between the inner and outer radius).
    const double ri = double(d.ringRadius) - 0.5 * d.ringWidth, ro = double(d.ringRadius) + 0.5 * d.ringWidth;
    const double rad = std::sqrt(ri * ri + (ro * ro - ri * ri) * Uniform01(seed, step, index, kPos0));
    const double phi = kTwoPi * Uniform01(seed, step, index, kPos1);
    const float h = d.ringHeight * (Uniform01(seed, step, index, kPos2) - 0.5f);
    double sinPhi, cosPhi;
    detail::SinCos(phi, &sinPhi, &cosPhi);
    const float c = float(cosPhi), s = float(sinPhi);
    b.r = frame.e1 * c + frame.e2 * s;
    b.t = frame.e2 * c - frame.e1 * s;
    b.a = frame.axis;
    b.position = d.center + b.r * float(rad) + b.a * h;
    return b;
}

// Template + spread * U(-1, 1) per component, in the birth frame (world axes for boxes).
Vec3 SampleVector(Vec3 value, Vec3 spread, const Birth& b, std::uint64_t seed, std::uint64_t step,
                  std::uint64_t index, std::uint64_t stream) {
    const Vec3 v{value.x + spread.x * UniformSigned(seed, step, index, stream),
                 value.y + spread.y * UniformSigned(seed, step, index, stream + 1),
                 value.z + spread.z * UniformSigned(seed, step, index, stream + 2)};
    return b.t * v.x + b.r * v.y + b.a * v.z;
}

// age += dt in parallel; marks particles whose age reached a positive lifetime. Returns true if any died.
bool AgeAndMark(std::vector<float>& age, const std::vector<float>& lifetime, float dt,
                std::vector<std::uint8_t>* dead) {
    const std::size_t n = age.size();
    dead->assign(n, 0);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            age[i] += dt;
            (*dead)[i] = std::uint8_t(lifetime[i] > 0.0f && age[i] >= lifetime[i]);
        }
    });
    return std::find(dead->begin(), dead->end(), std::uint8_t(1)) != dead->end();
}

void EmitTracers(TracerSet& t, const EmitterState& em, std::uint64_t step, std::size_t count, float dt) {
    const EmitterDesc& d = em.desc;
    const std::size_t base = t.Append(count);  // channels the emitter does not set keep their fill values
    const Frame frame = RingFrame(d.axis);
    ParallelChunks(count, kParticleChunk, [&](std::size_t b, std::size_t e) {
        for (std::size_t j = b; j < e; ++j) {
            const std::uint64_t index = em.emitted + j;
            const Birth birth = SampleBirth(d, frame, step, index);
            const float tau =
                dt * ((float(count - j) - Uniform01(d.seed, step, index, kBirth)) / float(count));
            const Vec3 v = SampleVector(d.velocity, d.velocitySpread, birth, d.seed, step, index, kVel0);
            t.pos.set(base + j, birth.position + v * tau);
            t.vel.set(base + j, v);
            t.age[base + j] = tau;
            t.lifetime[base + j] = d.maxAge;
        }
    });
}

void EmitVortons(const Settings& set, VortonSet& vs, const EmitterState& em, std::uint64_t step, std::size_t count,
                 float dt) {
    const EmitterDesc& d = em.desc;
    const std::size_t base = vs.Append(count);  // a new vorton has no heat rounding residual yet (fill 0)
    const bool heat = vs.Has(vs.kTemperature), combustion = vs.Has(vs.kFuel);
    const Frame frame = RingFrame(d.axis);
    const float t0 = d.temperature > 0.0f ? d.temperature : set.ambientTemperature;
    ParallelChunks(count, kParticleChunk, [&](std::size_t b, std::size_t e) {
        for (std::size_t j = b; j < e; ++j) {
            const std::uint64_t index = em.emitted + j;
            const std::size_t i = base + j;
            const Birth birth = SampleBirth(d, frame, step, index);
            const float tau =
                dt * ((float(count - j) - Uniform01(d.seed, step, index, kBirth)) / float(count));
            const Vec3 v = SampleVector(d.velocity, d.velocitySpread, birth, d.seed, step, index, kVel0);
            vs.pos.set(i, birth.position + v * tau);
            vs.vel.set(i, v);
            vs.vort.set(i, SampleVector(d.vorticity, d.vorticitySpread, birth, d.seed, step, index, kVort0));
            vs.radius[i] = d.radius;
            vs.age[i] = tau;
            vs.lifetime[i] = d.maxAge;
            if (heat) vs.temperature[i] = t0 + d.temperatureSpread * UniformSigned(d.seed, step, index, kTemperature);
            if (combustion) {
                const float fuel = d.fuel + d.fuelSpread * UniformSigned(d.seed, step, index, kFuel);
                const float flame = d.flame + d.flameSpread * UniformSigned(d.seed, step, index, kFlame);
                vs.fuel[i] = fuel;
                vs.flame[i] = std::min(flame, 1.0f - fuel);  // only guards round-off: Validate bounds the sum by 1
            }
        }
    });
}

}  // namespace

double NaturalPopulation(const EmitterList& emitters, double time) {
    double n = 0.0;
    const double t = std::max(0.0, time);
    for (const EmitterState& e : emitters.items) {
        if (e.desc.type != EmitterType::Vorton) continue;
        const double duty = e.desc.period > 0.0f ? double(e.desc.duty) : 1.0;
        const double alive = e.desc.maxAge > 0.0f ? std::min(double(e.desc.maxAge), t) : t;
        n += double(e.desc.rate) * duty * alive;
    }
    return n;
}

void EmitAndKill(const Settings& settings, std::uint64_t step, double time, EmitterList& emitters,
                 VortonSet& vortons, TracerSet& tracers, float dt, bool* capacityReached) {
    if (!vortons.HasAges()) return;  // no emitter was ever added: nothing ages, nothing dies
    bool changed = false;
    std::vector<std::uint8_t>& dead = emitters.dead;
    if (AgeAndMark(vortons.age, vortons.lifetime, dt, &dead)) {
        vortons.Compact(dead);
        changed = true;
    }
    if (AgeAndMark(tracers.age, tracers.lifetime, dt, &dead)) {
        tracers.Compact(dead);
        changed = true;
    }
    // Without a capacity the 2^30 particles that 32-bit indices address are the limit: a huge rate * dt
    // (any finite dt is accepted) must neither overflow the conversion below nor allocate without bound.
    constexpr std::size_t kUnlimited = std::size_t(1) << 30;
    for (EmitterState& em : emitters.items) {
        const EmitterDesc& d = em.desc;
        if (d.period > 0.0f && std::fmod(time, double(d.period)) >= double(d.duty) * d.period)
            continue;  // off phase
        em.carry += double(d.rate) * double(dt);
        const double whole = std::floor(em.carry);
        em.carry -= whole;
        if (!(whole >= 1.0)) continue;
        const bool isVorton = d.type == EmitterType::Vorton;
        const std::size_t have = isVorton ? vortons.Count() : tracers.Count();
        const std::size_t cap = isVorton ? settings.maxVortons : settings.maxTracers;
        const std::size_t limit = cap == 0 ? kUnlimited : cap;
        const std::size_t room = have < limit ? limit - have : 0;
        const std::size_t count = whole < double(room) ? std::size_t(whole) : room;
        // A full simulation stops the emitter (the excess is dropped, not banked) until kills free room.
        if (double(count) < whole) *capacityReached = true;
        if (count == 0) continue;
        if (isVorton)
            EmitVortons(settings, vortons, em, step, count, dt);
        else
            EmitTracers(tracers, em, step, count, dt);
        em.emitted += count;
        changed = true;
    }
    // The vortons' own changes restarted their jerk history already; a change of the tracers alone restarts
    // it too (as this stage always did).
    if (changed) vortons.historyCount = 0;
}

}  // namespace detail

}  // namespace vorton
