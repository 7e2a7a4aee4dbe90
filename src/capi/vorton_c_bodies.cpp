// SPDX-License-Identifier: MIT
// The C API's bodies (include/vorton/vorton_c.h): descriptors, add/remove, host drive, state and impulse.
#include <cstring>

#include "capi_internal.h"

using namespace vorton::capi;

namespace {

vorton_status ToCpp(const vorton_body_desc& c, vorton::BodyDesc* d) {
    if (c.struct_size != sizeof(vorton_body_desc)) return StructSizeMismatch("body", c.struct_size, sizeof(vorton_body_desc));
    std::string e;
    if (!EnumField("body.shape", c.shape, 2, &d->shape, &e) || !EnumField("body.mode", c.mode, 3, &d->mode, &e))
        return Fail(VORTON_ERROR_INVALID_ARGUMENT, e);
    d->position = V(c.position);
    d->orientation = Q(c.orientation);
    d->radius = c.radius;
    d->halfExtents = V(c.half_extents);
    d->mass = c.mass;
    d->velocity = V(c.velocity);
    d->angularVelocity = V(c.angular_velocity);
    d->temperature = c.temperature;
    d->heatCapacity = c.heat_capacity;
    d->conductivity = c.conductivity;
    d->boundaryThickness = c.boundary_thickness;
    d->boundaryGain = c.boundary_gain;
    d->spin = c.spin;
    return VORTON_OK;  // Simulation::AddBody validates the values.
}

}  // namespace

extern "C" {

void vorton_body_desc_default(vorton_body_desc* out) {
    if (!out) return;
    const vorton::BodyDesc d;
    std::memset(out, 0, sizeof *out);
    out->struct_size = sizeof(vorton_body_desc);
    out->shape = std::int32_t(d.shape);
    out->mode = std::int32_t(d.mode);
    Put(d.position, out->position);
    Put(d.orientation, out->orientation);
    out->radius = d.radius;
    Put(d.halfExtents, out->half_extents);
    out->mass = d.mass;
    Put(d.velocity, out->velocity);
    Put(d.angularVelocity, out->angular_velocity);
    out->temperature = d.temperature;
    out->heat_capacity = d.heatCapacity;
    out->conductivity = d.conductivity;
    out->boundary_thickness = d.boundaryThickness;
    out->boundary_gain = d.boundaryGain;
    out->spin = d.spin;
}

vorton_status vorton_add_body(vorton_sim* sim, const vorton_body_desc* desc, vorton_body* out_body) {
    return Guard("vorton_add_body", [&]() -> vorton_status {
        if (out_body) *out_body = 0;
        if (vorton_status st = CheckSim(sim, "vorton_add_body"); st != VORTON_OK) return st;
        if (!desc) return NullArgument("vorton_add_body", "desc");
        vorton::BodyDesc d;
        if (vorton_status st = ToCpp(*desc, &d); st != VORTON_OK) return st;
        vorton::BodyHandle h;
        const Status st = sim->sim->AddBody(d, &h);
        if (st.ok() && out_body) *out_body = h.id;
        return FromStatus(st);
    });
}

vorton_status vorton_remove_body(vorton_sim* sim, vorton_body body) {
    return Guard("vorton_remove_body", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_remove_body"); st != VORTON_OK) return st;
        return FromStatus(sim->sim->RemoveBody(vorton::BodyHandle{body}));
    });
}

vorton_status vorton_set_body_state(vorton_sim* sim, vorton_body body, const vorton_body_state* state) {
    return Guard("vorton_set_body_state", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_set_body_state"); st != VORTON_OK) return st;
        if (!state) return NullArgument("vorton_set_body_state", "state");
        vorton::BodyState s;
        s.position = V(state->position);
        s.orientation = Q(state->orientation);
        s.velocity = V(state->velocity);
        s.angularVelocity = V(state->angular_velocity);
        s.temperature = state->temperature;
        return FromStatus(sim->sim->SetBodyState(vorton::BodyHandle{body}, s));
    });
}

vorton_status vorton_get_body_state(const vorton_sim* sim, vorton_body body, vorton_body_state* out) {
    return Guard("vorton_get_body_state", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_body_state"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_body_state", "out");
        vorton::BodyState s;
        const Status st = sim->sim->GetBodyState(vorton::BodyHandle{body}, &s);
        if (!st.ok()) return FromStatus(st);
        std::memset(out, 0, sizeof *out);
        Put(s.position, out->position);
        Put(s.orientation, out->orientation);
        Put(s.velocity, out->velocity);
        Put(s.angularVelocity, out->angular_velocity);
        out->temperature = s.temperature;
        return Succeed();
    });
}

vorton_status vorton_get_body_impulse(const vorton_sim* sim, vorton_body body, vorton_body_impulse* out) {
    return Guard("vorton_get_body_impulse", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_body_impulse"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_body_impulse", "out");
        vorton::BodyImpulse b;
        const Status st = sim->sim->GetBodyImpulse(vorton::BodyHandle{body}, &b);
        if (!st.ok()) return FromStatus(st);
        std::memset(out, 0, sizeof *out);
        Put(b.linear, out->linear);
        Put(b.angular, out->angular);
        Put(b.angularFromVortons, out->angular_from_vortons);
        out->heat = b.heat;
        out->vorton_contacts = b.vortonContacts;
        out->tracer_contacts = b.tracerContacts;
        return Succeed();
    });
}

size_t vorton_body_count(const vorton_sim* sim) { return sim && sim->sim ? sim->sim->BodyCount() : 0; }

}  // extern "C"
