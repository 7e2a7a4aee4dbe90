// SPDX-License-Identifier: MIT
// Particle emitters (SPEC §2 step 8): sources of tracers or vortons at a steady rate, with templates and
// spreads for the emitted values, and a maximum age after which the emitted particles are removed.
//
// Determinism: each step an emitter adds rate * dt to a carry-over (in double) and emits floor(carry)
// particles; the carry keeps the fraction, so rate 7.5/s at dt = 0.1 s emits 0,1,1,0,1,1,... and exactly
// 7 in the first 10 steps (0.5 left over). Every random number is a pure function of (seed, step,
// emission index, stream) (src/core/rng.h), so the emitted particles are the same for any thread count.
#pragma once

#include <cstdint>
#include <string>

#include "vorton/math.h"
#include "vorton/status.h"

namespace vorton {

/// What an emitter produces.
enum class EmitterType {
    Tracer,  ///< "tracer": passive tracers (rendering smoke, dye).
    Vorton,  ///< "vorton": vortex particles with vorticity and scalar channels (jets, plumes, flames).
};

/// Where the particles are born.
enum class EmitterShape {
    Box,   ///< "box": uniform in the axis-aligned box [min, max] (a zero extent gives a plane or line).
    Ring,  ///< "ring": uniform in an annulus of radius ringRadius around `axis` through `center`, radial
           ///< width ringWidth and axial height ringHeight (a nozzle lip). Vector templates are then given
           ///< in the local frame (tangential, radial, axial) of the birth point.
};

/// Description of one emitter. Every field has a working default; Validate names the bad field.
struct EmitterDesc {
    EmitterType type = EmitterType::Tracer;
    /// Particles per second (>= 0). Fractions carry over between steps. Typical 100..5000 (tracers),
    /// 20..500 (vortons).
    float rate = 100.0f;
    /// Kill age in s: emitted particles are removed once their age reaches this value; 0 = never.
    /// Typical 2..10 s.
    float maxAge = 0.0f;
    /// Pulsed emission: when period > 0 the emitter is on while fmod(t, period) < duty * period (t = the
    /// simulated time at the start of the step). period 0 = always on. Typical 1 s, duty 0.2 (ring trains).
    float period = 0.0f;
    float duty = 1.0f;  ///< Fraction of the period that emits, in (0, 1].

    EmitterShape shape = EmitterShape::Box;
    Vec3 min{-0.1f, -0.1f, -0.1f};  ///< Box shape: lower corner (m).
    Vec3 max{0.1f, 0.1f, 0.1f};     ///< Box shape: upper corner (m), >= min on every axis.
    Vec3 center{0.0f, 0.0f, 0.0f};  ///< Ring shape: centre (m).
    Vec3 axis{0.0f, 0.0f, 1.0f};    ///< Ring shape: axis (normalised internally, non-zero).
    float ringRadius = 0.5f;        ///< Ring shape: mean radius (m), > 0.
    float ringWidth = 0.1f;         ///< Ring shape: radial width (m), in [0, 2 ringRadius).
    float ringHeight = 0.0f;        ///< Ring shape: axial height (m), >= 0.

    /// Initial velocity (m/s) +- spread per component (uniform). Emission times are spread uniformly over
    /// the step and each particle is moved by velocity * (time since birth), so a steady emitter gives a
    /// continuous stream rather than puffs; the value is reported by Tracer/VortonVelocities until the
    /// next step, which samples the flow again (particles are advected by the flow, not by this value).
    Vec3 velocity{0.0f, 0.0f, 0.0f};
    Vec3 velocitySpread{0.0f, 0.0f, 0.0f};

    // --- Vorton emitters only -----------------------------------------------------------------------
    Vec3 vorticity{0.0f, 0.0f, 0.0f};        ///< Vorticity omega (1/s) of emitted vortons.
    Vec3 vorticitySpread{0.0f, 0.0f, 0.0f};  ///< +- per component (1/s), >= 0.
    float radius = 0.1f;                     ///< Vorton radius r (m), > 0. Typical: spacing * 0.62.
    float temperature = 0.0f;                ///< K; 0 = ambient (Settings::ambientTemperature). Needs heat.
    float temperatureSpread = 0.0f;          ///< +- K; temperature - spread must stay > 0.
    float fuel = 0.0f;  ///< Fuel mass fraction; fuel +- spread within [0, 1]. Needs combustion.
    float fuelSpread = 0.0f;
    float flame = 0.0f;  ///< Flame mass fraction; worst-case fuel + flame <= 1.
    float flameSpread = 0.0f;

    /// Seed of the counter-based generator (with the step and the emission index). Typical: 1, 2, ...
    std::uint64_t seed = 1;
};

/// Opaque handle of an emitter added to a simulation (passed by value; ids are never reused).
struct EmitterHandle {
    std::uint32_t id = 0;  ///< 0 = invalid.
    bool valid() const { return id != 0; }
};

/// Checks every field; returns InvalidArgument naming the first bad field ("emitter.rate = -1: ...").
/// Simulation::AddEmitter calls it.
Status Validate(const EmitterDesc& desc);

/// Names used by scene files ("tracer"/"vorton", "box"/"ring"); Parse* return false for an unknown name.
const char* ToString(EmitterType t);
const char* ToString(EmitterShape s);
bool Parse(const std::string& name, EmitterType* out);
bool Parse(const std::string& name, EmitterShape* out);

}  // namespace vorton
