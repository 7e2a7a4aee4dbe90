// SPDX-License-Identifier: MIT
// Diagnostics in double precision, summed by deterministic recursive halving (SPEC §12).
//   total vorticity  Sum alpha,            linear impulse  I = 1/2 Sum x cross alpha,
//   angular impulse  A = 1/3 Sum x cross (x cross alpha),   enstrophy  Sum |omega|^2 V,
//   energy           E = Sum u . (x cross alpha)  (Saffman, "Vortex Dynamics" §3.2, fluid at rest at infinity).
#include "simulation/diagnostics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

#include "core/finite.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;

struct Sums {
    double w[3] = {0, 0, 0}, li[3] = {0, 0, 0}, ai[3] = {0, 0, 0}, cen[3] = {0, 0, 0};
    double enstrophy = 0, energy = 0, weight = 0, maxSpeed = 0;
};

Sums CombineSums(const Sums& a, const Sums& b) {
    Sums r;
    for (int k = 0; k < 3; ++k) {
        r.w[k] = a.w[k] + b.w[k];
        r.li[k] = a.li[k] + b.li[k];
        r.ai[k] = a.ai[k] + b.ai[k];
        r.cen[k] = a.cen[k] + b.cen[k];
    }
    r.enstrophy = a.enstrophy + b.enstrophy;
    r.energy = a.energy + b.energy;
    r.weight = a.weight + b.weight;
    r.maxSpeed = std::max(a.maxSpeed, b.maxSpeed);
    return r;
}

void CrossD(const double a[3], const double b[3], double out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

double MaxSpeed(const Vec3Array& u, std::size_t b, std::size_t e) {
    double m = 0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, double(Length(u.get(i))));
    return m;
}

}  // namespace

Diagnostics ComputeDiagnostics(const Simulation::Impl& sim) {
    Diagnostics d;
    const std::size_t n = sim.vortons.pos.size();
    const bool haveVel = sim.vortons.vel.size() == n;
    auto leaf = [&](std::size_t b, std::size_t e) {
        Sums s;
        for (std::size_t i = b; i < e; ++i) {
            const double r = sim.vortons.radius[i];
            const double v = kFourThirdsPi * r * r * r;
            const double x[3] = {sim.vortons.pos.x[i], sim.vortons.pos.y[i], sim.vortons.pos.z[i]};
            const double w[3] = {sim.vortons.vort.x[i], sim.vortons.vort.y[i], sim.vortons.vort.z[i]};
            const double a[3] = {w[0] * v, w[1] * v, w[2] * v};
            double xa[3], xxa[3];
            CrossD(x, a, xa);
            CrossD(x, xa, xxa);
            const double wmag = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
            for (int k = 0; k < 3; ++k) {
                s.w[k] += a[k];
                s.li[k] += 0.5 * xa[k];
                s.ai[k] += xxa[k] / 3.0;
                s.cen[k] += wmag * x[k];
            }
            s.weight += wmag;
            s.enstrophy += wmag * wmag * v;
            if (haveVel) {
                const double u[3] = {sim.vortons.vel.x[i], sim.vortons.vel.y[i], sim.vortons.vel.z[i]};
                s.energy += u[0] * xa[0] + u[1] * xa[1] + u[2] * xa[2];
                s.maxSpeed = std::max(s.maxSpeed, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
            }
        }
        return s;
    };
    const Sums s = sim.arena->execute([&] { return ReduceHalving<Sums>(0, n, 2048, leaf, CombineSums); });
    for (int k = 0; k < 3; ++k) {
        d.totalVorticity[k] = s.w[k];
        d.linearImpulse[k] = s.li[k];
        d.angularImpulse[k] = s.ai[k];
        d.centroid[k] = s.weight > 0 ? s.cen[k] / s.weight : 0.0;
    }
    d.enstrophy = s.enstrophy;
    d.energy = s.energy;
    double tmax = 0;
    if (sim.tracers.vel.size() == sim.tracers.pos.size() && sim.tracers.vel.size() > 0)
        tmax = sim.arena->execute([&] {
            return ReduceHalving<double>(0, sim.tracers.vel.size(), 8192,
                                         [&](std::size_t b, std::size_t e) { return MaxSpeed(sim.tracers.vel, b, e); },
                                         [](double a, double b) { return std::max(a, b); });
        });
    d.maxSpeed = std::max(s.maxSpeed, tmax);
    d.jerkMean = sim.jerk.jerkMean;
    d.jerkRms = sim.jerk.jerkRms;
    d.jerkValid = sim.jerk.jerkValid;
    // Heat content above ambient, peak temperature and fuel mass (only when the channels exist).
    d.hasHeat = sim.vortons.temperature.size() == n && sim.settings.heat;
    d.hasFuel = sim.vortons.fuel.size() == n && sim.settings.combustion;
    if (d.hasHeat && n > 0) {
        struct H {
            double heat = 0, tmax = 0, fuel = 0;
        };
        const double t0 = sim.settings.ambientTemperature;
        const H h = sim.arena->execute([&] {
            return ReduceHalving<H>(
                0, n, 2048,
                [&](std::size_t b, std::size_t e) {
                    H r;
                    r.tmax = sim.vortons.temperature[b];
                    for (std::size_t i = b; i < e; ++i) {
                        const double rr = sim.vortons.radius[i];
                        const double v = kFourThirdsPi * rr * rr * rr;
                        r.heat += (double(sim.vortons.temperature[i]) - t0) * v;
                        r.tmax = std::max(r.tmax, double(sim.vortons.temperature[i]));
                        if (d.hasFuel) r.fuel += double(sim.vortons.fuel[i]) * v;
                    }
                    return r;
                },
                [](const H& a, const H& b) { return H{a.heat + b.heat, std::max(a.tmax, b.tmax), a.fuel + b.fuel}; });
        });
        const double rho0 = sim.settings.ambientDensity;
        d.totalHeat = rho0 * double(sim.settings.combustionConstants.specificHeat) * h.heat;
        d.maxTemperature = h.tmax;
        d.fuelMass = rho0 * h.fuel;
    }
    return d;
}

void UpdateJerk(Simulation::Impl& sim, float dt) {
    const std::size_t n = sim.vortons.pos.size();
    if (!sim.settings.trackJerk) return;
    if (sim.vortons.hist[0].size() != n) sim.vortons.historyCount = 0;  // particles were added or removed: restart history
    sim.jerk.jerkValid = false;
    if (sim.vortons.historyCount >= 3 && n > 0) {
        const double inv = 1.0 / (double(dt) * dt * dt);
        struct J {
            double sum = 0, sum2 = 0;
        };
        const J j = ReduceHalving<J>(
            0, n, 2048,
            [&](std::size_t b, std::size_t e) {
                J r;
                for (std::size_t i = b; i < e; ++i) {
                    double m2 = 0;
                    for (int a = 0; a < 3; ++a) {
                        const std::vector<float>* c[4] = {
                            a == 0 ? &sim.vortons.pos.x : a == 1 ? &sim.vortons.pos.y : &sim.vortons.pos.z,
                            a == 0 ? &sim.vortons.hist[0].x : a == 1 ? &sim.vortons.hist[0].y : &sim.vortons.hist[0].z,
                            a == 0 ? &sim.vortons.hist[1].x : a == 1 ? &sim.vortons.hist[1].y : &sim.vortons.hist[1].z,
                            a == 0 ? &sim.vortons.hist[2].x : a == 1 ? &sim.vortons.hist[2].y : &sim.vortons.hist[2].z};
                        const double d3 = double((*c[0])[i]) - 3.0 * (*c[1])[i] + 3.0 * (*c[2])[i] - (*c[3])[i];
                        m2 += d3 * d3;
                    }
                    const double m = std::sqrt(m2) * inv;
                    r.sum += m;
                    r.sum2 += m * m;
                }
                return r;
            },
            [](const J& a, const J& b) { return J{a.sum + b.sum, a.sum2 + b.sum2}; });
        sim.jerk.jerkMean = j.sum / double(n);
        sim.jerk.jerkRms = std::sqrt(j.sum2 / double(n));
        sim.jerk.jerkValid = true;
    }
    // Shift history: hist[2] <- hist[1] <- hist[0] <- pos (swap buffers, no allocation after warm-up).
    std::swap(sim.vortons.hist[2], sim.vortons.hist[1]);
    std::swap(sim.vortons.hist[1], sim.vortons.hist[0]);
    sim.vortons.hist[0].resize(n);
    std::copy(sim.vortons.pos.x.begin(), sim.vortons.pos.x.end(), sim.vortons.hist[0].x.begin());
    std::copy(sim.vortons.pos.y.begin(), sim.vortons.pos.y.end(), sim.vortons.hist[0].y.begin());
    std::copy(sim.vortons.pos.z.begin(), sim.vortons.pos.z.end(), sim.vortons.hist[0].z.begin());
    sim.vortons.historyCount = std::min(sim.vortons.historyCount + 1, 3);
}

namespace {

struct Fnv {
    std::uint64_t h = 1469598103934665603ull;
    void Bytes(const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) {
            h ^= b[i];
            h *= 1099511628211ull;
        }
    }
    template <class T>
    void Value(const T& v) {
        Bytes(&v, sizeof v);
    }
};

// Per particle in id order, the hashed channels of the set in table order (core/particle_sets.h).
template <class Set>
void HashParticles(Fnv& f, const Set& set) {
    const std::size_t n = set.Count();
    f.Value(std::uint64_t(n));
    const float* columns[3 * Set::kCount];
    int k = 0;
    set.ForEachPresent([&](int, const ChannelInfo& info, ChannelArrays a) {
        if (!info.hashed || a.size() != n) return;
        for (int j = 0; j < a.components; ++j) columns[k++] = a.c[j]->data();
    });
    for (std::size_t i = 0; i < n; ++i)
        for (int j = 0; j < k; ++j) f.Value(columns[j][i]);
}

}  // namespace

std::uint64_t HashState(const Simulation::Impl& sim) {
    Fnv f;
    f.Value(sim.step);
    f.Value(sim.time);
    HashParticles(f, sim.vortons);
    HashParticles(f, sim.tracers);
    // Emitters: the carry-over and the emission counters decide every future emission (nothing for a
    // simulation without emitters, so its hash is unchanged).
    if (!sim.emitters.items.empty()) f.Value(std::uint64_t(sim.emitters.items.size()));
    for (const EmitterState& e : sim.emitters.items) {
        f.Value(e.id);
        f.Value(e.carry);
        f.Value(e.emitted);
    }
    // Bodies (src/bodies) in id order: pose, velocities, temperature, the last step's impulse and heat
    // (nothing for a scene without bodies, so its hash is unchanged).
    if (!sim.bodies.empty()) f.Value(std::uint64_t(sim.bodies.size()));
    for (const BodyInfo& b : sim.bodies) {
        const BodyDesc& d = b.desc;
        const Quat& q = d.orientation;
        const float v[] = {d.position.x, d.position.y, d.position.z, q.w, q.x, q.y, q.z,
                           d.velocity.x, d.velocity.y, d.velocity.z, d.angularVelocity.x, d.angularVelocity.y,
                           d.angularVelocity.z, d.temperature, b.impulse.linear.x, b.impulse.linear.y,
                           b.impulse.linear.z, b.impulse.angular.x, b.impulse.angular.y, b.impulse.angular.z};
        f.Value(b.handle.id);
        for (float x : v) f.Value(x);
        f.Value(b.heatTotal);
    }
    return f.h;
}

namespace {

bool FiniteBody(const BodyInfo& b) {
    const BodyDesc& d = b.desc;
    const Quat& q = d.orientation;
    return IsFinite(d.position) && IsFinite(d.velocity) && IsFinite(d.angularVelocity) && std::isfinite(q.w) &&
           std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(d.temperature) &&
           IsFinite(b.impulse.linear) && IsFinite(b.impulse.angular);
}


template <class Set>
std::string FirstNonFiniteIn(const Set& set, unsigned group) {
    std::string found;
    set.ForEachChannel([&](int, const ChannelInfo& info, ChannelArrays a) {
        if (!found.empty() || info.check != group) return;
        std::size_t first = std::numeric_limits<std::size_t>::max();
        for (int k = 0; k < a.components; ++k) first = std::min(first, FirstNonFinite(*a.c[k]));
        if (first != std::numeric_limits<std::size_t>::max())
            found = std::string(Set::kKind) + " " + info.name + " #" + std::to_string(first);
    });
    return found;
}

}  // namespace

std::string FirstNonFiniteItem(const Simulation::Impl& sim, unsigned groups) {
    // The order of the report when several quantities are non-finite: group by group, vortons first, the
    // channels of a set in table order; a quantity's index is the lowest over its components.
    for (unsigned group : {kCheckMotion, kCheckStrength, kCheckTracerPos, kCheckTracerVel, kCheckAges, kCheckScalars}) {
        if (!(groups & group)) continue;
        std::string item = FirstNonFiniteIn(sim.vortons, group);
        if (item.empty()) item = FirstNonFiniteIn(sim.tracers, group);
        if (!item.empty()) return item;
    }
    if (groups & kCheckBodies)
        for (const BodyInfo& b : sim.bodies)
            if (!FiniteBody(b)) return "body #" + std::to_string(b.handle.id) + " state";
    return {};
}

}  // namespace vorton::detail
