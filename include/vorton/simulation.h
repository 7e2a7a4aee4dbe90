// SPDX-License-Identifier: MIT
// The vorton simulation: vortons carry vorticity, induce velocity (Biot-Savart), and move themselves and
// passive tracers. One Step() runs the pipeline of SPEC §2; see docs/architecture.md.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include "vorton/body.h"
#include "vorton/emitter.h"
#include "vorton/math.h"
#include "vorton/settings.h"
#include "vorton/span.h"
#include "vorton/status.h"


namespace vorton {

/// One vortex particle to add. Vorticity omega (1/s), not angular velocity (omega/2).
struct VortonDesc {
    Vec3 position;        ///< m.
    Vec3 vorticity;       ///< 1/s. Strength alpha = omega * 4/3 pi r^3.
    float radius = 0.1f;  ///< m, > 0. Typical: lattice spacing * 0.62 (volume-equivalent sphere).
    float temperature = 0.0f;  ///< K; 0 means ambient. Used only when Settings::heat.
    float fuel = 0.0f;         ///< Fuel mass fraction in [0,1]. Used only when Settings::combustion.
    float flame = 0.0f;        ///< Flame mass fraction in [0,1]; smoke = 1 - fuel - flame.
};

/// Invariants and measures of the current state (SPEC §9), summed in double, deterministically.
struct Diagnostics {
    double totalVorticity[3] = {0, 0, 0};  ///< Sum alpha (m^3/s).
    double linearImpulse[3] = {0, 0, 0};   ///< I = 1/2 Sum x cross alpha.
    double angularImpulse[3] = {0, 0, 0};  ///< A = 1/3 Sum x cross (x cross alpha).
    double enstrophy = 0;                  ///< Sum |omega|^2 V.
    double energy = 0;                     ///< E = Sum u . (x cross alpha) (Saffman), rho = 1.
    double maxSpeed = 0;                   ///< max |u| over vortons and tracers (m/s).
    double centroid[3] = {0, 0, 0};        ///< |omega|-weighted vorton centroid (m).
    double jerkMean = 0;                   ///< Ensemble mean |jerk| over vortons (m/s^3); valid if jerkValid.
    double jerkRms = 0;                    ///< RMS |jerk| over vortons.
    bool jerkValid = false;                ///< False until four positions exist.
    // Heat and combustion channels (valid when hasHeat / hasFuel, i.e. Settings::heat / ::combustion).
    bool hasHeat = false;                  ///< The temperature channel exists.
    double totalHeat = 0;                  ///< rho0 c_p Sum (T - T0) V (J): heat above ambient; PSE conserves it.
    double maxTemperature = 0;             ///< max T over vortons (K).
    bool hasFuel = false;                  ///< The fuel/flame channels exist.
    double fuelMass = 0;                   ///< rho0 Sum Y_f V (kg, Boussinesq parcel mass rho0 V).
};

/// Per-phase timings of the last step (milliseconds of wall time; for profiling only). With tracers and Euler
/// steps the tracers' sampling ("velocity") and advection ("advect_tracers") run alongside stretching to
/// heat, so those phases overlap in time and their sum can exceed the step.
struct PhaseTimes {
    static constexpr int kCount = 13;
    double ms[kCount] = {};
    static const char* Name(int i);  ///< "grid", "tree", "velocity", "stretching", ...
};

/// Tracer scalars sampled from the grids for rendering (SPEC §6), one value per tracer in id order. A span
/// is empty when its channel does not exist: temperature (K) needs Settings::heat; fuel, flame and smoke
/// mass fractions need Settings::combustion. Updated at the end of every step; tracers added between
/// steps read ambient values until the next step.
struct TracerScalarSpans {
    Span<const float> temperature, fuel, flame, smoke;
};

/// Result of Step(): ok, or what went wrong (capacity, non-finite state naming step and stage).
struct StepStatus {
    Status status;
    int substeps = 1;  ///< Equal sub-steps the step was split into (Settings::adaptiveSubsteps); 1 otherwise.
    /// An emitter was stopped this step by Settings::maxVortons / maxTracers (the status stays Ok).
    bool capacityReached = false;
    /// The vortons were remeshed this step (Settings::remeshInterval): the population was replaced, so a
    /// vorton index names a new particle (follow vorticity by position, not by index, across it).
    bool remeshed = false;
    bool ok() const { return status.ok(); }
};

class Simulation {
public:
    /// Validates `settings`; on error returns nullptr and fills *status. With `hostArena` all parallel
    /// work runs in the host's arena (which must outlive the simulation); otherwise the simulation owns an
    /// arena with settings.threads workers. The library never changes TBB's process-wide limits (that
    /// is the application's call).
    static std::unique_ptr<Simulation> Create(const Settings& settings, Status* status,
                                              tbb::task_arena* hostArena = nullptr);
    ~Simulation();
    Simulation(const Simulation&) = delete;
    Simulation& operator=(const Simulation&) = delete;

    /// Adds vortons (all or nothing: on error nothing is added). Ids are assigned in order.
    Status AddVortons(const VortonDesc* vortons, std::size_t count);
    Status AddVortons(const std::vector<VortonDesc>& v) { return AddVortons(v.data(), v.size()); }
    /// Adds passive tracers at rest (all or nothing).
    Status AddTracers(const Vec3* positions, std::size_t count);
    Status AddTracers(const std::vector<Vec3>& p) { return AddTracers(p.data(), p.size()); }

    /// Adds an emitter (validated; message names the field). It runs at the end of every following step
    /// (SPEC §2 step 8), after the emitters added before it. Adding the first emitter creates the particle
    /// age channels; particles present then start at age 0 and never die (lifetime 0).
    Status AddEmitter(const EmitterDesc& desc, EmitterHandle* handle = nullptr);
    /// Removes an emitter; the particles it emitted stay (and still die at their age). InvalidArgument for
    /// an unknown handle.
    Status RemoveEmitter(EmitterHandle handle);
    std::size_t EmitterCount() const;

    /// Adds a rigid body (validated; message names the field). Bodies interact with the fluid in pipeline
    /// step 7 of every following step, in the order they were added. *handle (may be null) receives its id.
    Status AddBody(const BodyDesc& desc, BodyHandle* handle = nullptr);
    /// Removes a body; InvalidArgument for an unknown handle.
    Status RemoveBody(BodyHandle handle);
    /// Sets pose, velocities and temperature (validated, orientation normalised). For kinematic bodies this
    /// is the host's per-step drive: the state at the start of the next step, which then moves the body by
    /// velocity * dt and reports the fluid's impulse. Dynamic and fixed bodies accept it as a teleport
    /// (fixed bodies need zero velocity).
    Status SetBodyState(BodyHandle handle, const BodyState& state);
    Status GetBodyState(BodyHandle handle, BodyState* state) const;
    /// Impulse and angular impulse the fluid applied to the body during the last step (and the heat).
    Status GetBodyImpulse(BodyHandle handle, BodyImpulse* impulse) const;
    std::size_t BodyCount() const;
    /// All bodies in id order (shape, pose, last impulse), for rendering. Valid until the next mutating call.
    Span<const BodyInfo> Bodies() const;

    /// Advances by dt seconds (dt > 0, finite; with Settings::adaptiveSubsteps split into StepStatus::substeps
    /// equal sub-steps). Never throws. A non-finite value is reported as NonFinite naming the step, sub-step
    /// and stage where it appeared, not propagated: the state stays as that stage left it (for inspection),
    /// and further steps return the same error until RestoreSnapshot replaces the state. Out of memory
    /// mid-step is reported the same way (CapacityReached).
    StepStatus Step(float dt);

    const Settings& GetSettings() const;
    std::size_t VortonCount() const;
    std::size_t TracerCount() const;
    std::uint64_t StepIndex() const;  ///< Steps taken so far.
    double Time() const;              ///< Simulated seconds.

    // Read-only views, valid until the next mutating call.
    Vec3Span VortonPositions() const;
    Vec3Span VortonVorticity() const;
    Span<const float> VortonRadii() const;
    Vec3Span VortonVelocities() const;  ///< Velocity used by the last step's advection (m/s).
    Vec3Span TracerPositions() const;
    Vec3Span TracerVelocities() const;
    /// Ages in s since birth (emitted particles) or since the first AddEmitter (others); empty while the
    /// simulation has never had an emitter.
    Span<const float> VortonAges() const;
    Span<const float> TracerAges() const;
    TracerScalarSpans TracerScalars() const;

    /// Velocity induced at arbitrary points by the current vortons (direct sum, mollified as last step).
    /// Does nothing when points or out is null.
    void SampleVelocity(const Vec3* points, std::size_t count, Vec3* out) const;

    /// The auto-mollified core length L h that a velocity evaluation of the current particles would give
    /// (the grid around vortons and tracers, Settings::mollify; 0 when it is off): each vorton's kernel core
    /// is max(this, its radius). Scene builders pass it to RingDesc/TubeDesc::kernelCore (core accounting).
    float KernelCoreLength() const;
    /// The same for particles not yet added to a simulation (no simulation is created).
    static float KernelCoreLength(const Settings& settings, const std::vector<VortonDesc>& vortons,
                                  const std::vector<Vec3>& tracers);

    /// 64-bit FNV-1a hash over the raw bytes of the whole state in id order.
    std::uint64_t StateHash() const;

    /// Saves the complete state (everything that influences future steps: vortons and their channels,
    /// tracers with ages and scalars, bodies, emitters with carry-over and counters, step, time, jerk
    /// history) as a versioned binary snapshot into *out (replaced; vorton/snapshot.h, docs/robustness.md).
    /// NonFinite (CapacityReached) when a failed step left the state non-finite (inconsistent).
    Status SaveSnapshot(std::vector<std::uint8_t>* out) const;
    /// Replaces the whole state by a snapshot saved from a simulation with the same settings (the thread
    /// count may differ); stepping on is bit-identical to the uninterrupted run. All or nothing: a truncated,
    /// corrupted, foreign-version or incompatible snapshot returns InvalidArgument naming the problem (for
    /// settings: the field and both values) and leaves the simulation unchanged.
    Status RestoreSnapshot(const std::uint8_t* data, std::size_t size);
    Diagnostics ComputeDiagnostics() const;
    const PhaseTimes& LastPhaseTimes() const;

    struct Impl;  ///< Private (src/simulation/simulation_impl.h).
    Impl& GetImpl() { return *mImpl; }
    const Impl& GetImpl() const { return *mImpl; }

private:
    explicit Simulation(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> mImpl;
};

}  // namespace vorton
