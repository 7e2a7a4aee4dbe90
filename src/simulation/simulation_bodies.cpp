// SPDX-License-Identifier: MIT
// The body API of Simulation (AddBody, RemoveBody, SetBodyState, GetBodyState, GetBodyImpulse, Bodies) and
// the validation of body descriptions. Bodies are kept in id order (ids are never reused), so every loop
// over them has one fixed order.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "bodies/body_geometry.h"
#include "simulation/simulation_impl.h"
#include "vorton/body.h"
#include "vorton/simulation.h"

namespace vorton {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

Status Bad(const std::string& field, double v, const char* expect) {
    return Status::Invalid("body." + field + " = " + Num(v) + ": " + expect);
}

Status CheckVec(const char* field, Vec3 v) {
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(v[a]))
            return Bad(std::string(field) + "[" + char('0' + a) + "]", v[a], "must be finite");
    return {};
}

Status CheckQuat(const char* field, Quat q) {
    const float c[4] = {q.w, q.x, q.y, q.z};
    for (int a = 0; a < 4; ++a)
        if (!std::isfinite(c[a]))
            return Bad(std::string(field) + "[" + char('0' + a) + "]", c[a], "must be finite");
    const double n = double(q.w) * q.w + double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z;
    if (!(n > 1e-12)) return Bad(field, std::sqrt(n), "must be a non-zero quaternion [w, x, y, z]");
    return {};
}

const char* const kShapes[] = {"sphere", "box"};
const char* const kModes[] = {"dynamic", "kinematic", "fixed"};

}  // namespace

Status Validate(const BodyDesc& d) {
    if (!(int(d.shape) >= 0 && int(d.shape) < 2)) return Bad("shape", int(d.shape), "unknown shape");
    if (!(int(d.mode) >= 0 && int(d.mode) < 3)) return Bad("mode", int(d.mode), "unknown mode");
    Status st = CheckVec("position", d.position);
    if (st.ok()) st = CheckQuat("orientation", d.orientation);
    if (st.ok()) st = CheckVec("velocity", d.velocity);
    if (st.ok()) st = CheckVec("angularVelocity", d.angularVelocity);
    if (st.ok()) st = CheckVec("halfExtents", d.halfExtents);
    if (!st.ok()) return st;
    if (d.shape == BodyShape::Sphere && !(std::isfinite(d.radius) && d.radius > 0))
        return Bad("radius", d.radius, "must be finite and > 0");
    if (d.shape == BodyShape::Box)
        for (int a = 0; a < 3; ++a)
            if (!(d.halfExtents[a] > 0))
                return Bad(std::string("halfExtents[") + char('0' + a) + "]", d.halfExtents[a],
                           "must be > 0");
    if (!(std::isfinite(d.mass) && d.mass > 0)) return Bad("mass", d.mass, "must be finite and > 0");
    if (!(std::isfinite(d.temperature) && d.temperature >= 0))
        return Bad("temperature", d.temperature, "must be finite and >= 0 K (0 = ambient)");
    if (!(std::isfinite(d.heatCapacity) && d.heatCapacity >= 0))
        return Bad("heatCapacity", d.heatCapacity, "must be finite and >= 0 J/K (0 = infinite)");
    if (!(std::isfinite(d.conductivity) && d.conductivity >= 0))
        return Bad("conductivity", d.conductivity, "must be finite and >= 0 1/s");
    if (!(d.boundaryThickness > 0 && d.boundaryThickness <= 10))
        return Bad("boundaryThickness", d.boundaryThickness, "must be in (0, 10] vorton radii");
    if (!(d.boundaryGain >= 0 && d.boundaryGain <= 1))
        return Bad("boundaryGain", d.boundaryGain, "must be in [0, 1]");
    if (!(d.spin >= 0 && d.spin <= 10)) return Bad("spin", d.spin, "must be in [0, 10]");
    if (d.mode == BodyMode::Fixed && !(d.velocity == Vec3{0, 0, 0}))
        return Status::Invalid(
            "body.velocity: a fixed body must have zero velocity (use mode kinematic to move it)");
    return {};
}

double BodyVolume(const BodyDesc& d) {
    if (d.shape == BodyShape::Sphere) return 4.0 / 3.0 * kPi * double(d.radius) * d.radius * d.radius;
    return 8.0 * double(d.halfExtents.x) * d.halfExtents.y * d.halfExtents.z;
}

const char* ToString(BodyShape s) {
    return int(s) >= 0 && int(s) < 2 ? kShapes[int(s)] : "unknown";
}
const char* ToString(BodyMode m) {
    return int(m) >= 0 && int(m) < 3 ? kModes[int(m)] : "unknown";
}
bool Parse(const std::string& n, BodyShape* out) {
    for (int i = 0; i < 2; ++i)
        if (n == kShapes[i]) {
            *out = BodyShape(i);
            return true;
        }
    return false;
}
bool Parse(const std::string& n, BodyMode* out) {
    for (int i = 0; i < 3; ++i)
        if (n == kModes[i]) {
            *out = BodyMode(i);
            return true;
        }
    return false;
}

namespace {

// Bodies are sorted by id (ids grow), so a binary search finds a handle.
template <class Vector>
auto FindBody(Vector& bodies, BodyHandle h) -> decltype(bodies.data()) {
    auto it = std::lower_bound(bodies.begin(), bodies.end(), h.id,
                               [](const BodyInfo& b, std::uint32_t id) { return b.handle.id < id; });
    return it != bodies.end() && it->handle.id == h.id && h.id != 0 ? &*it : nullptr;
}

Status Unknown(BodyHandle h) {
    return Status::Invalid("body handle " + std::to_string(h.id) + ": unknown body");
}

}  // namespace

Status Simulation::AddBody(const BodyDesc& desc, BodyHandle* handle) {
    Impl& s = *mImpl;
    Status st = Validate(desc);
    if (!st.ok()) return st;
    if (s.nextBodyId == 0) return Status::Invalid("bodies: the id space is exhausted");
    BodyInfo b;
    b.handle.id = s.nextBodyId++;
    b.desc = desc;
    b.desc.orientation = detail::Normalized(desc.orientation);
    if (b.desc.temperature == 0.0f) b.desc.temperature = s.settings.ambientTemperature;
    s.bodies.push_back(b);
    if (handle) *handle = b.handle;
    return {};
}

Status Simulation::RemoveBody(BodyHandle handle) {
    Impl& s = *mImpl;
    BodyInfo* b = FindBody(s.bodies, handle);
    if (!b) return Unknown(handle);
    s.bodies.erase(s.bodies.begin() + (b - s.bodies.data()));
    return {};
}

Status Simulation::SetBodyState(BodyHandle handle, const BodyState& state) {
    Impl& s = *mImpl;
    BodyInfo* b = FindBody(s.bodies, handle);
    if (!b) return Unknown(handle);
    Status st = CheckVec("position", state.position);
    if (st.ok()) st = CheckQuat("orientation", state.orientation);
    if (st.ok()) st = CheckVec("velocity", state.velocity);
    if (st.ok()) st = CheckVec("angularVelocity", state.angularVelocity);
    if (!st.ok()) return st;
    if (!(std::isfinite(state.temperature) && state.temperature > 0))
        return Bad("temperature", state.temperature, "must be finite and > 0 K");
    if (b->desc.mode == BodyMode::Fixed && !(state.velocity == Vec3{0, 0, 0}))
        return Status::Invalid(
            "body.velocity: a fixed body must have zero velocity (use mode kinematic to move it)");
    b->desc.position = state.position;
    b->desc.orientation = detail::Normalized(state.orientation);
    b->desc.velocity = state.velocity;
    b->desc.angularVelocity = state.angularVelocity;
    b->desc.temperature = state.temperature;
    return {};
}

Status Simulation::GetBodyState(BodyHandle handle, BodyState* state) const {
    const BodyInfo* b = FindBody(std::as_const(mImpl->bodies), handle);
    if (!b) return Unknown(handle);
    if (state) {
        state->position = b->desc.position;
        state->orientation = b->desc.orientation;
        state->velocity = b->desc.velocity;
        state->angularVelocity = b->desc.angularVelocity;
        state->temperature = b->desc.temperature;
    }
    return {};
}

Status Simulation::GetBodyImpulse(BodyHandle handle, BodyImpulse* impulse) const {
    const BodyInfo* b = FindBody(std::as_const(mImpl->bodies), handle);
    if (!b) return Unknown(handle);
    if (impulse) *impulse = b->impulse;
    return {};
}

std::size_t Simulation::BodyCount() const {
    return mImpl->bodies.size();
}
Span<const BodyInfo> Simulation::Bodies() const {
    return {mImpl->bodies.data(), mImpl->bodies.size()};
}

}  // namespace vorton
