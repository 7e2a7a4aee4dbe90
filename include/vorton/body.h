// SPDX-License-Identifier: MIT
// Rigid bodies immersed in the fluid (SPEC §7): spheres and oriented boxes with two-way coupling.
//
// Modes: Dynamic bodies are integrated by the engine (mass, inertia, gravity and buoyancy, semi-implicit
// Euler); Kinematic bodies are driven by the host game's physics engine (it sets pose and velocities with
// Simulation::SetBodyState before a step, the engine moves the body with those velocities during the step
// and never changes them, and the host reads back the impulse the fluid applied); Fixed bodies never move
// (a fixed body may spin in place: its angular velocity is a surface velocity, its pose stays).
//
// Coupling per step (pipeline step 7, after advection; see docs/scene-format.md "bodies"):
//  * the body's own rotation (vorticity 2 Omega over its volume, weight `spin`) induces flow around it;
//  * vortons within boundaryThickness * r of the surface are moved out to one vorton radius from the
//    contact point, perpendicular to the relative flow, and their vorticity is blended (gain) towards the
//    value whose induced velocity cancels the relative flow at the contact point (no-through, no-slip);
//    the change of the fluid's vortical impulse rho0/2 s x alpha and angular impulse rho0/3 s x (s x alpha)
//    (s from the body centre; SPEC §9) goes to the body, so both are conserved exactly (the impulse
//    theorem: this is where drag and Magnus lift come from);
//  * tracers inside or on a body are projected to its surface and take the surface velocity; their momentum
//    change (tracer mass rho0 * Settings::tracerVolume) goes to the body as linear and angular impulse;
//  * heat: touching vortons relax towards the body temperature at `conductivity` (1/s) times the sim dt.
#pragma once

#include <cstdint>
#include <string>

#include "vorton/math.h"
#include "vorton/status.h"

namespace vorton {

enum class BodyShape {
    Sphere,  ///< "sphere": centre and radius.
    Box,     ///< "box": centre, half extents (body frame) and orientation.
};

enum class BodyMode {
    Dynamic,    ///< "dynamic": integrated by the engine (gravity, buoyancy, fluid impulses).
    Kinematic,  ///< "kinematic": moved by the host (SetBodyState); impulses are only reported.
    Fixed,      ///< "fixed": never moves; may spin in place (surface velocity); impulses only reported.
};

/// Opaque handle of a body (passed by value; ids are never reused).
struct BodyHandle {
    std::uint32_t id = 0;  ///< 0 = invalid.
    bool valid() const { return id != 0; }
};

/// Description of a body. Every field has a working default; Validate names the bad field.
struct BodyDesc {
    BodyShape shape = BodyShape::Sphere;
    BodyMode mode = BodyMode::Dynamic;
    Vec3 position{0.0f, 0.0f, 0.0f};  ///< Centre (m).
    /// Body-to-world rotation, unit quaternion (w, x, y, z); normalised when added. Matters for boxes.
    Quat orientation;
    float radius = 0.2f;                 ///< Sphere radius (m), > 0. Typical 0.2 (the reference ball).
    Vec3 halfExtents{0.2f, 0.2f, 0.2f};  ///< Box half extents along the body axes (m), each > 0.
    /// Mass (kg), > 0. Neutrally buoyant at rho0 * volume (0.0335 kg for R = 0.2 at rho0 = 1). Typical 0.02.
    float mass = 1.0f;
    Vec3 velocity{0.0f, 0.0f, 0.0f};  ///< Linear velocity of the centre (m/s). Zero for fixed bodies.
    /// Angular velocity Omega (rad/s, the true rotation rate; the vorticity of solid rotation is 2 Omega).
    Vec3 angularVelocity{0.0f, 0.0f, 0.0f};
    float temperature = 0.0f;  ///< K; 0 = ambient (Settings::ambientTemperature). Used with Settings::heat.
    /// Heat capacity (J/K), >= 0; 0 = infinite: the body holds its temperature (a heater or a cooler).
    /// Typical mass * 500 (steel 460, stone 800 J/(kg K)).
    float heatCapacity = 0.0f;
    /// Rate (1/s) at which a touching vorton's temperature relaxes to the body's:
    /// dT = (T_body - T) (1 - exp(-conductivity dt)), limited so that body and fluid never cross. >= 0,
    /// 0 = insulated. Typical 2 (a touching parcel takes half a second to heat up).
    float conductivity = 2.0f;

    // --- Vorton boundary condition (SPEC §7; the reference's constants) --------------------------------
    /// Vortons closer to the surface than boundaryThickness * r (r = vorton radius) are treated. In (0, 10].
    /// Typical 1.2 (the reference); above ~1.2 the shed layer gets thick and can trap vortons.
    float boundaryThickness = 1.2f;
    /// Temporal gain: fraction of the way to the no-slip vorticity a vorton moves per step, in [0, 1].
    /// Typical 0.1 (the reference; larger values shed more abruptly and can be unstable).
    float boundaryGain = 0.1f;
    /// Spin term: weight of the body's own vorticity (2 Omega over its volume, solid rotation) in the flow,
    /// in [0, 10]. 1 (typical) is physical: the body's vorticity induces (V/4pi) 2 Omega x s/|s|^3 around it,
    /// and with the shed boundary layer the fluid swirls with the body. 0 is the reference: a spinning body
    /// induces nothing itself and can only shed counter-rotating vorticity (the fluid swirls against it).
    float spin = 1.0f;
};

/// Pose and velocities of a body (SetBodyState / GetBodyState).
struct BodyState {
    Vec3 position{0.0f, 0.0f, 0.0f};         ///< Centre (m).
    Quat orientation;                        ///< Body to world (normalised by SetBodyState).
    Vec3 velocity{0.0f, 0.0f, 0.0f};         ///< m/s.
    Vec3 angularVelocity{0.0f, 0.0f, 0.0f};  ///< rad/s.
    float temperature = 0.0f;                ///< K (> 0 for SetBodyState).
};

/// What the fluid did to a body during the last step (zero before the first step).
struct BodyImpulse {
    /// Linear impulse (N s): vorton boundary condition (-rho0 dI) plus tracer collisions (-Sum dp).
    Vec3 linear{0.0f, 0.0f, 0.0f};
    /// Angular impulse about the body centre (N m s): vorton boundary condition (-rho0 dA) plus tracers.
    Vec3 angular{0.0f, 0.0f, 0.0f};
    Vec3 linearFromVortons{0.0f, 0.0f, 0.0f};   ///< The vorton part of `linear` (N s).
    Vec3 angularFromVortons{0.0f, 0.0f, 0.0f};  ///< The vorton part of `angular` (N m s).
    double heat = 0.0;  ///< Heat (J) that flowed from the body into the fluid (negative: into the body).
    std::uint32_t vortonContacts = 0;  ///< Vortons treated by the boundary condition.
    std::uint32_t tracerContacts = 0;  ///< Tracers projected to the surface.
};

/// One body as the simulation holds it (Simulation::Bodies(), for rendering and inspection): the current
/// state lives in desc (position, orientation, velocities, temperature), the last step's impulse beside it.
struct BodyInfo {
    BodyHandle handle;
    BodyDesc desc;
    BodyImpulse impulse;
    double heatTotal = 0.0;  ///< Heat (J) given to the fluid since the body was added (energy bookkeeping).
};

/// Checks every field; InvalidArgument naming the first bad field ("body.mass = -1: must be ...").
Status Validate(const BodyDesc& desc);
/// Volume (m^3) of the body's shape.
double BodyVolume(const BodyDesc& desc);

/// Names used by scene files ("sphere"/"box", "dynamic"/"kinematic"/"fixed").
const char* ToString(BodyShape s);
const char* ToString(BodyMode m);
bool Parse(const std::string& name, BodyShape* out);
bool Parse(const std::string& name, BodyMode* out);

}  // namespace vorton
