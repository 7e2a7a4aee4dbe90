// SPDX-License-Identifier: MIT
// The two particle kinds (SPEC §1): vortons and tracers, each a ParticleSet (core/particle_set.h) over a
// struct of channels described by a table in member order. To add a channel: add the member, its id and
// its table row (the static_asserts below fail until all three agree), and set its presence in Configure;
// append, kill, gather, replace, reserve, snapshots, the state hash and the finiteness checks then cover it.
#pragma once

#include <vector>

#include "core/arrays.h"
#include "core/finite.h"
#include "core/particle_set.h"
#include "vorton/settings.h"

namespace vorton::detail {

struct VortonChannels {
    enum Id : int {
        kPosition,
        kVelocity,
        kVorticity,
        kRadius,
        kTemperature,
        kFuel,
        kFlame,
        kAge,
        kLifetime,
        kHeatResidual,
        kHistory0,
        kHistory1,
        kHistory2,
        kMidpoint,
        kCount
    };
    static constexpr ChannelKind S = ChannelKind::kState;
    static constexpr RemeshPolicy W = RemeshPolicy::kWrite, F = RemeshPolicy::kFill;
    // The hashed channels in this order are the state hash of every built-in scene: do not reorder.
    static constexpr ChannelInfo kInfo[] = {
        {"position", 3, S, true, kCheckMotion, W},
        {"velocity", 3, S, false, kCheckMotion, F},
        {"vorticity", 3, S, true, kCheckStrength, W},
        {"radius", 1, S, true, 0, W},
        {"temperature", 1, S, true, kCheckStrength, W},  // K, when settings.heat
        {"fuel", 1, S, true, kCheckStrength, W},         // mass fraction, when settings.combustion
        {"flame", 1, S, true, kCheckStrength, W},        // mass fraction, when settings.combustion
        {"age", 1, S, true, kCheckAges, F},              // s since birth, once an emitter exists
        {"lifetime", 1, S, true, kCheckAges, F},         // s, 0 = never dies, once an emitter exists
        {"heat residual", 1, ChannelKind::kCarry, false, 0, RemeshPolicy::kRestart},  // K, heat PSE
        {"history 0", 3, ChannelKind::kHistory, false, 0, RemeshPolicy::kRestart},    // jerk: newest
        {"history 1", 3, ChannelKind::kHistory, false, 0, RemeshPolicy::kRestart},
        {"history 2", 3, ChannelKind::kHistory, false, 0, RemeshPolicy::kRestart},
        {"midpoint", 3, ChannelKind::kScratch, false, 0, RemeshPolicy::kNone},  // predictor positions
    };

    Vec3Array pos, vel, vort;
    std::vector<float> radius, temperature, fuel, flame, age, lifetime;
    /// Heat PSE: per-vorton rounding residual of T (K), carried to the next step (compensated summation),
    /// because T is stored absolute in float (ulp 3e-5 K at 300 K) and small exchanges would round away.
    std::vector<float> heatResidual;
    Vec3Array hist[3];  ///< Positions after the previous three steps, hist[0] newest (jerk, SPEC §8).
    Vec3Array midPos;   ///< Midpoint predictor positions x + u dt / 2.

    template <class F>
    void Members(F&& f) {
        f(pos), f(vel), f(vort), f(radius), f(temperature), f(fuel), f(flame), f(age), f(lifetime);
        f(heatResidual), f(hist[0]), f(hist[1]), f(hist[2]), f(midPos);
    }
};
static_assert(sizeof(VortonChannels) == FloatArrays(VortonChannels::kInfo) * sizeof(std::vector<float>),
              "every member of VortonChannels needs its row in kInfo (and a call in Members)");

struct TracerChannels {
    enum Id : int { kPosition, kVelocity, kAge, kLifetime, kTemperature, kFuel, kFlame, kSmoke, kMidpoint, kCount };
    static constexpr ChannelKind S = ChannelKind::kState;
    static constexpr RemeshPolicy F = RemeshPolicy::kFill;
    static constexpr ChannelInfo kInfo[] = {
        {"position", 3, S, true, kCheckTracerPos, RemeshPolicy::kWrite},
        {"velocity", 3, S, true, kCheckTracerVel, F},
        {"age", 1, S, true, kCheckAges, F},
        {"lifetime", 1, S, true, kCheckAges, F},
        // Rendering scalars sampled from the vortons at the end of every step (particles/tracer_scalars.h).
        {"temperature", 1, S, true, kCheckScalars, F},
        {"fuel", 1, S, true, kCheckScalars, F},
        {"flame", 1, S, true, kCheckScalars, F},
        {"smoke", 1, S, true, kCheckScalars, F},
        {"midpoint", 3, ChannelKind::kScratch, false, 0, RemeshPolicy::kNone},
    };

    Vec3Array pos, vel;
    std::vector<float> age, lifetime, temperature, fuel, flame, smoke;
    Vec3Array midPos;

    template <class F>
    void Members(F&& f) {
        f(pos), f(vel), f(age), f(lifetime), f(temperature), f(fuel), f(flame), f(smoke), f(midPos);
    }
};
static_assert(sizeof(TracerChannels) == FloatArrays(TracerChannels::kInfo) * sizeof(std::vector<float>),
              "every member of TracerChannels needs its row in kInfo (and a call in Members)");

/// Vortons (id = index; kill compacts stably so id order is birth order).
class VortonSet : public ParticleSet<VortonChannels> {
public:
    static constexpr const char* kKind = "vorton";
    /// Channels per the settings: temperature and heat residual with heat, fuel and flame with combustion,
    /// the jerk history with trackJerk, the midpoint scratch with the midpoint integrator. Ages come with the
    /// first emitter (EnableAges).
    void Configure(const Settings& s);
    void EnableAges();
    bool HasAges() const { return Has(kAge); }
};

/// Tracers (passive particles).
class TracerSet : public ParticleSet<TracerChannels> {
public:
    static constexpr const char* kKind = "tracer";
    /// Channels per the settings: temperature with heat; fuel, flame and smoke with combustion; the midpoint
    /// scratch with the midpoint integrator. Ages come with the first emitter (EnableAges).
    void Configure(const Settings& s);
    void EnableAges();
    bool HasAges() const { return Has(kAge); }
};

}  // namespace vorton::detail
