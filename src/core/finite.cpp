// SPDX-License-Identifier: MIT
// Finiteness checks of the state (see finite.h).
#include "core/finite.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/diagnostics.h"

namespace vorton::detail {

namespace {

constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();

bool FiniteBody(const BodyInfo& b) {
    const BodyDesc& d = b.desc;
    const Quat& q = d.orientation;
    return IsFinite(d.position) && IsFinite(d.velocity) && IsFinite(d.angularVelocity) && std::isfinite(q.w) &&
           std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(d.temperature) &&
           IsFinite(b.impulse.linear) && IsFinite(b.impulse.angular);
}

}  // namespace

// The first non-finite value in the groups ("vorton vorticity #3", "body #1 state"), or "" when finite.
std::string FirstNonFiniteItem(const Simulation::Impl& sim, unsigned groups) {
    struct Item {
        unsigned group;
        const char* name;
        const std::vector<float>* a;
    };
    const Item items[] = {
        {kCheckMotion, "vorton position", &sim.pos.x}, {kCheckMotion, "vorton position", &sim.pos.y},
        {kCheckMotion, "vorton position", &sim.pos.z}, {kCheckMotion, "vorton velocity", &sim.vel.x},
        {kCheckMotion, "vorton velocity", &sim.vel.y}, {kCheckMotion, "vorton velocity", &sim.vel.z},
        {kCheckStrength, "vorton vorticity", &sim.vort.x}, {kCheckStrength, "vorton vorticity", &sim.vort.y},
        {kCheckStrength, "vorton vorticity", &sim.vort.z}, {kCheckStrength, "vorton temperature", &sim.temperature},
        {kCheckStrength, "vorton fuel", &sim.fuel}, {kCheckStrength, "vorton flame", &sim.flame},
        {kCheckTracerPos, "tracer position", &sim.tracerPos.x}, {kCheckTracerPos, "tracer position", &sim.tracerPos.y},
        {kCheckTracerPos, "tracer position", &sim.tracerPos.z}, {kCheckTracerVel, "tracer velocity", &sim.tracerVel.x},
        {kCheckTracerVel, "tracer velocity", &sim.tracerVel.y}, {kCheckTracerVel, "tracer velocity", &sim.tracerVel.z},
        {kCheckAges, "vorton age", &sim.vortonAge}, {kCheckAges, "vorton lifetime", &sim.vortonLifetime},
        {kCheckAges, "tracer age", &sim.tracerAge}, {kCheckAges, "tracer lifetime", &sim.tracerLifetime},
        {kCheckScalars, "tracer temperature", &sim.tracerTemperature}, {kCheckScalars, "tracer fuel", &sim.tracerFuel},
        {kCheckScalars, "tracer flame", &sim.tracerFlame}, {kCheckScalars, "tracer smoke", &sim.tracerSmoke},
    };
    // The lowest index over the components of one named quantity.
    std::size_t first = kNone;
    for (std::size_t k = 0; k < sizeof items / sizeof items[0]; ++k) {
        const Item& it = items[k];
        if (!(groups & it.group)) continue;
        first = std::min(first, FirstNonFinite(*it.a));
        const bool last = k + 1 == sizeof items / sizeof items[0] || std::strcmp(items[k + 1].name, it.name) != 0;
        if (last && first != kNone) return std::string(it.name) + " #" + std::to_string(first);
        if (last) first = kNone;
    }
    if (groups & kCheckBodies)
        for (const BodyInfo& b : sim.bodies)
            if (!FiniteBody(b)) return "body #" + std::to_string(b.handle.id) + " state";
    return {};
}

}  // namespace vorton::detail
