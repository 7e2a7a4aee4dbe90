// SPDX-License-Identifier: MIT
// The C API (include/vorton/vorton_c.h) over vorton::Simulation and the scene loader (io/scene.h).
// Every entry point catches everything: no C++ exception crosses the C boundary. Errors are reported as a
// status plus a thread-local message that names the C field ("settings.stretch_limit = -1: ...").
#include "vorton/vorton_c.h"

#include <cctype>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <string>
#include <vector>

#include "capi_internal.h"
#include "scene.h"

#ifndef VORTON_VERSION_STRING
#define VORTON_VERSION_STRING "unknown"
#endif

namespace vorton::capi {

thread_local std::string tLastError;

vorton_status Fail(vorton_status code, std::string message) {
    tLastError = std::move(message);
    return code;
}

vorton_status Succeed() {
    tLastError.clear();
    return VORTON_OK;
}

// C++ messages name C++ fields ("settings.stretchLimit", "settings.combustionConstants.smokeRate",
// "body.halfExtents[1]"); the C caller knows them as snake_case struct fields ("settings.stretch_limit",
// "settings.smoke_rate", "body.half_extents[1]"). Rewrites every "settings." / "body." path in the message.
std::string ToCFieldNames(const std::string& message) {
    std::string out;
    std::size_t i = 0;
    while (i < message.size()) {
        std::size_t n = 0;
        for (const char* prefix : {"settings.", "body."}) {
            const std::size_t len = std::strlen(prefix);
            const bool wordStart = i == 0 || !std::isalnum(static_cast<unsigned char>(message[i - 1]));
            if (wordStart && message.compare(i, len, prefix) == 0) n = len;
        }
        if (n == 0) {
            out += message[i++];
            continue;
        }
        out.append(message, i, n);
        i += n;
        if (message.compare(i, 20, "combustionConstants.") == 0) i += 20;  // Flattened in vorton_settings.
        for (; i < message.size() && (std::isalnum(static_cast<unsigned char>(message[i])) || message[i] == '_'); ++i) {
            const unsigned char c = static_cast<unsigned char>(message[i]);
            if (std::isupper(c)) {
                out += '_';
                out += char(std::tolower(c));
            } else {
                out += char(c);
            }
        }
    }
    return out;
}

vorton_status FromStatus(const Status& s) {
    switch (s.code) {
        case StatusCode::Ok: return Succeed();
        case StatusCode::InvalidArgument: return Fail(VORTON_ERROR_INVALID_ARGUMENT, ToCFieldNames(s.message));
        case StatusCode::CapacityReached: return Fail(VORTON_ERROR_CAPACITY_REACHED, ToCFieldNames(s.message));
        case StatusCode::NonFinite: return Fail(VORTON_ERROR_NON_FINITE, ToCFieldNames(s.message));
        case StatusCode::IoError: return Fail(VORTON_ERROR_IO, ToCFieldNames(s.message));
    }
    return Fail(VORTON_ERROR_INTERNAL, "unknown status: " + s.message);
}

// Records a message without letting an allocation failure escape (used inside catch handlers).
vorton_status FailNoThrow(vorton_status code, const char* function, const char* what) noexcept {
    try {
        tLastError = std::string(function) + ": " + what;
    } catch (...) {
        tLastError.clear();  // Out of memory even for the message: the status still tells.
    }
    return code;
}
vorton_status NullArgument(const char* function, const char* argument) {
    return Fail(VORTON_ERROR_INVALID_ARGUMENT, std::string(function) + ": " + argument + " is NULL");
}

vorton_status StructSizeMismatch(const char* name, std::uint32_t got, std::size_t expected) {
    return Fail(VORTON_ERROR_INVALID_ARGUMENT, std::string(name) + ".struct_size = " + std::to_string(got) +
                                                   ": expected " + std::to_string(expected) +
                                                   " (initialise with the *_default() function; header and "
                                                   "library versions differ?)");
}

vorton::Vec3 V(const float a[3]) { return {a[0], a[1], a[2]}; }
void Put(vorton::Vec3 v, float a[3]) {
    a[0] = v.x;
    a[1] = v.y;
    a[2] = v.z;
}
vorton::Quat Q(const float a[4]) { return {a[0], a[1], a[2], a[3]}; }
void Put(vorton::Quat q, float a[4]) {
    a[0] = q.w;
    a[1] = q.x;
    a[2] = q.y;
    a[3] = q.z;
}

bool BoolField(const char* field, std::int32_t value, bool* out, std::string* error) {
    if (value != 0 && value != 1) {
        *error = std::string(field) + " = " + std::to_string(value) + ": expected 0 or 1";
        return false;
    }
    *out = value == 1;
    return true;
}

vorton_status ToCpp(const vorton_settings& c, vorton::Settings* s) {
    if (c.struct_size != sizeof(vorton_settings))
        return StructSizeMismatch("settings", c.struct_size, sizeof(vorton_settings));
    std::string e;
    const bool ok =
        EnumField("settings.velocity_method", c.velocity_method, 5, &s->velocityMethod, &e) &&
        EnumField("settings.leaf", c.leaf, 2, &s->leaf, &e) &&
        EnumField("settings.poisson_boundary", c.poisson_boundary, 3, &s->poissonBoundary, &e) &&
        EnumField("settings.regrid", c.regrid, 2, &s->regrid, &e) &&
        EnumField("settings.integrator", c.integrator, 3, &s->integrator, &e) &&
        BoolField("settings.stretching", c.stretching, &s->stretching, &e) &&
        BoolField("settings.heat", c.heat, &s->heat, &e) && BoolField("settings.buoyancy", c.buoyancy, &s->buoyancy, &e) &&
        BoolField("settings.combustion", c.combustion, &s->combustion, &e) &&
        BoolField("settings.adaptive_substeps", c.adaptive_substeps, &s->adaptiveSubsteps, &e) &&
        BoolField("settings.track_jerk", c.track_jerk, &s->trackJerk, &e) &&
        EnumField("settings.sfs_model", c.sfs_model, 3, &s->sfsModel, &e);
    if (!ok) return Fail(VORTON_ERROR_INVALID_ARGUMENT, e);
    s->mollify = c.mollify;
    s->theta = c.theta;
    s->poissonTolerance = c.poisson_tolerance;
    s->poissonMaxCycles = c.poisson_max_cycles;
    s->viscosity = c.viscosity;
    s->stretchLimit = c.stretch_limit;
    s->ambientVelocity = V(c.ambient_velocity);
    s->gravity = V(c.gravity);
    s->ambientDensity = c.ambient_density;
    s->ambientTemperature = c.ambient_temperature;
    s->tracerVolume = c.tracer_volume;
    s->diffusivity = c.diffusivity;
    s->buoyancyGain = c.buoyancy_gain;
    vorton::CombustionSettings& k = s->combustionConstants;
    k.activationTemperature = c.activation_temperature;
    k.combustionRate = c.combustion_rate;
    k.smokeTemperature = c.smoke_temperature;
    k.smokeRate = c.smoke_rate;
    k.heatOfCombustion = c.heat_of_combustion;
    k.specificHeat = c.specific_heat;
    s->substepCfl = c.substep_cfl;
    s->substepGradient = c.substep_gradient;
    s->maxSubsteps = c.max_substeps;
    s->threads = c.threads;
    s->maxVortons = c.max_vortons;
    s->maxTracers = c.max_tracers;
    s->remeshInterval = c.remesh_interval;
    s->remeshSpacing = c.remesh_spacing;
    s->remeshThreshold = c.remesh_threshold;
    s->remeshDropFraction = c.remesh_drop_fraction;
    s->remeshGrowth = c.remesh_growth;
    s->remeshFilter = c.remesh_filter;
    s->smagorinsky = c.smagorinsky;
    s->relaxation = c.relaxation;
    return FromStatus(vorton::Validate(*s));  // Names the first bad numeric field (C spelling).
}

void ToC(const vorton::Settings& s, vorton_settings* c) {
    std::memset(c, 0, sizeof *c);
    c->struct_size = sizeof(vorton_settings);
    c->velocity_method = std::int32_t(s.velocityMethod);
    c->mollify = s.mollify;
    c->theta = s.theta;
    c->leaf = std::int32_t(s.leaf);
    c->poisson_boundary = std::int32_t(s.poissonBoundary);
    c->poisson_tolerance = s.poissonTolerance;
    c->poisson_max_cycles = s.poissonMaxCycles;
    c->regrid = std::int32_t(s.regrid);
    c->integrator = std::int32_t(s.integrator);
    c->viscosity = s.viscosity;
    c->stretching = s.stretching ? 1 : 0;
    c->stretch_limit = s.stretchLimit;
    Put(s.ambientVelocity, c->ambient_velocity);
    Put(s.gravity, c->gravity);
    c->ambient_density = s.ambientDensity;
    c->ambient_temperature = s.ambientTemperature;
    c->tracer_volume = s.tracerVolume;
    c->heat = s.heat ? 1 : 0;
    c->diffusivity = s.diffusivity;
    c->buoyancy = s.buoyancy ? 1 : 0;
    c->buoyancy_gain = s.buoyancyGain;
    c->combustion = s.combustion ? 1 : 0;
    const vorton::CombustionSettings& k = s.combustionConstants;
    c->activation_temperature = k.activationTemperature;
    c->combustion_rate = k.combustionRate;
    c->smoke_temperature = k.smokeTemperature;
    c->smoke_rate = k.smokeRate;
    c->heat_of_combustion = k.heatOfCombustion;
    c->specific_heat = k.specificHeat;
    c->adaptive_substeps = s.adaptiveSubsteps ? 1 : 0;
    c->substep_cfl = s.substepCfl;
    c->substep_gradient = s.substepGradient;
    c->max_substeps = s.maxSubsteps;
    c->threads = s.threads;
    c->max_vortons = s.maxVortons;
    c->max_tracers = s.maxTracers;
    c->track_jerk = s.trackJerk ? 1 : 0;
    c->remesh_interval = s.remeshInterval;
    c->remesh_spacing = s.remeshSpacing;
    c->remesh_threshold = s.remeshThreshold;
    c->remesh_drop_fraction = s.remeshDropFraction;
    c->remesh_growth = s.remeshGrowth;
    c->remesh_filter = s.remeshFilter;
    c->smagorinsky = s.smagorinsky;
    c->sfs_model = std::int32_t(s.sfsModel);
    c->relaxation = s.relaxation;
}

vorton_status CheckSim(const vorton_sim* sim, const char* function) {
    if (!sim || !sim->sim) return NullArgument(function, "sim");
    return VORTON_OK;
}

vorton::Vec3Span Vec3Array(const vorton::Simulation& s, std::int32_t which, bool* ok) {
    *ok = true;
    switch (which) {
        case VORTON_VORTON_POSITIONS: return s.VortonPositions();
        case VORTON_VORTON_VORTICITY: return s.VortonVorticity();
        case VORTON_VORTON_VELOCITIES: return s.VortonVelocities();
        case VORTON_TRACER_POSITIONS: return s.TracerPositions();
        case VORTON_TRACER_VELOCITIES: return s.TracerVelocities();
        default: *ok = false; return {};
    }
}

vorton_status BadWhich(const char* function, std::int32_t which, int count) {
    return Fail(VORTON_ERROR_INVALID_ARGUMENT, std::string(function) + ": which = " + std::to_string(which) +
                                                   ": expected 0.." + std::to_string(count - 1));
}

}  // namespace vorton::capi

using namespace vorton::capi;

extern "C" {

const char* vorton_last_error(void) { return tLastError.c_str(); }

const char* vorton_status_name(vorton_status status) {
    switch (status) {
        case VORTON_OK: return "ok";
        case VORTON_ERROR_INVALID_ARGUMENT: return "invalid-argument";
        case VORTON_ERROR_CAPACITY_REACHED: return "capacity-reached";
        case VORTON_ERROR_NON_FINITE: return "non-finite";
        case VORTON_ERROR_IO: return "io-error";
        case VORTON_ERROR_OUT_OF_MEMORY: return "out-of-memory";
        case VORTON_ERROR_INTERNAL: return "internal-error";
        default: return "unknown-status";
    }
}

const char* vorton_version(void) { return VORTON_VERSION_STRING; }
uint32_t vorton_abi_version(void) { return VORTON_C_ABI_VERSION; }

void vorton_settings_default(vorton_settings* out) {
    if (out) ToC(vorton::Settings{}, out);
}

vorton_status vorton_create(const vorton_settings* settings, vorton_sim** out_sim) {
    return Guard("vorton_create", [&]() -> vorton_status {
        if (!out_sim) return NullArgument("vorton_create", "out_sim");
        *out_sim = nullptr;
        if (!settings) return NullArgument("vorton_create", "settings");
        vorton::Settings s;
        if (vorton_status st = ToCpp(*settings, &s); st != VORTON_OK) return st;
        Status status;
        auto sim = std::make_unique<vorton_sim>();
        sim->sim = vorton::Simulation::Create(s, &status);
        if (!sim->sim) return FromStatus(status.ok() ? Status::Invalid("vorton_create: creation failed") : status);
        *out_sim = sim.release();
        return Succeed();
    });
}

void vorton_destroy(vorton_sim* sim) {
    try {
        delete sim;
    } catch (...) {
        // Destructors do not throw; nothing may escape the C boundary all the same.
    }
}

vorton_status vorton_get_settings(const vorton_sim* sim, vorton_settings* out) {
    return Guard("vorton_get_settings", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_settings"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_settings", "out");
        ToC(sim->sim->GetSettings(), out);
        return Succeed();
    });
}

void vorton_scene_options_default(vorton_scene_options* out) {
    if (!out) return;
    std::memset(out, 0, sizeof *out);
    out->struct_size = sizeof(vorton_scene_options);
    out->threads = -1;
    out->vorton_count = 0;
    out->tracer_count = -1;
}

vorton_status vorton_load_scene(const char* name_or_path, const vorton_scene_options* options, vorton_sim** out_sim,
                                vorton_scene_info* out_info) {
    return Guard("vorton_load_scene", [&]() -> vorton_status {
        if (!out_sim) return NullArgument("vorton_load_scene", "out_sim");
        *out_sim = nullptr;
        if (!name_or_path) return NullArgument("vorton_load_scene", "name_or_path");
        vorton_scene_options o;
        vorton_scene_options_default(&o);
        if (options) {
            if (options->struct_size != sizeof(vorton_scene_options))
                return StructSizeMismatch("options", options->struct_size, sizeof(vorton_scene_options));
            o = *options;
        }
        if (o.threads < -1 || o.threads > 256)
            return Fail(VORTON_ERROR_INVALID_ARGUMENT,
                        "options.threads = " + std::to_string(o.threads) + ": expected -1 (scene) or 0..256");
        if (o.vorton_count < 0)
            return Fail(VORTON_ERROR_INVALID_ARGUMENT,
                        "options.vorton_count = " + std::to_string(o.vorton_count) + ": expected >= 0 (0 = scene)");
        if (o.tracer_count < -1)
            return Fail(VORTON_ERROR_INVALID_ARGUMENT,
                        "options.tracer_count = " + std::to_string(o.tracer_count) + ": expected >= -1 (-1 = scene)");
        vorton::io::Scene scene;
        Status st = vorton::io::LoadScene(name_or_path, &scene);
        if (!st.ok()) {
            // The loader reports an unreadable file as InvalidArgument naming "--scene <path>" (its CLI
            // spelling); in the C API that is an I/O error naming the argument.
            if (st.message.find("cannot read file") != std::string::npos)
                return Fail(VORTON_ERROR_IO, std::string("vorton_load_scene: name_or_path = \"") + name_or_path +
                                                 "\": cannot read file");
            if (st.message.compare(0, 8, "--scene ") == 0) st.message = "name_or_path = " + st.message.substr(8);
            return FromStatus(st);
        }
        if (o.threads >= 0) scene.settings.threads = o.threads;
        auto sim = std::make_unique<vorton_sim>();
        sim->sim = vorton::io::CreateSimulation(scene, long(o.vorton_count), long(o.tracer_count), &st);
        if (!sim->sim) return FromStatus(st.ok() ? Status::Invalid("vorton_load_scene: creation failed") : st);
        if (out_info) {
            std::memset(out_info, 0, sizeof *out_info);
            out_info->dt = scene.dt;
            out_info->steps = scene.steps;
            std::strncpy(out_info->name, scene.name.c_str(), sizeof out_info->name - 1);
        }
        *out_sim = sim.release();
        return Succeed();
    });
}

void vorton_vorton_desc_default(vorton_vorton_desc* out) {
    if (!out) return;
    const vorton::VortonDesc d;
    std::memset(out, 0, sizeof *out);
    Put(d.position, out->position);
    Put(d.vorticity, out->vorticity);
    out->radius = d.radius;
    out->temperature = d.temperature;
    out->fuel = d.fuel;
    out->flame = d.flame;
}

vorton_status vorton_add_vortons(vorton_sim* sim, const vorton_vorton_desc* vortons, size_t count) {
    return Guard("vorton_add_vortons", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_add_vortons"); st != VORTON_OK) return st;
        if (count == 0) return Succeed();
        if (!vortons) return NullArgument("vorton_add_vortons", "vortons");
        std::vector<vorton::VortonDesc> v(count);
        for (size_t i = 0; i < count; ++i) {
            v[i].position = V(vortons[i].position);
            v[i].vorticity = V(vortons[i].vorticity);
            v[i].radius = vortons[i].radius;
            v[i].temperature = vortons[i].temperature;
            v[i].fuel = vortons[i].fuel;
            v[i].flame = vortons[i].flame;
        }
        return FromStatus(sim->sim->AddVortons(v));
    });
}

vorton_status vorton_add_tracers(vorton_sim* sim, const float* xyz, size_t count) {
    return Guard("vorton_add_tracers", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_add_tracers"); st != VORTON_OK) return st;
        if (count == 0) return Succeed();
        if (!xyz) return NullArgument("vorton_add_tracers", "xyz");
        std::vector<vorton::Vec3> p(count);
        for (size_t i = 0; i < count; ++i) p[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
        return FromStatus(sim->sim->AddTracers(p));
    });
}

vorton_status vorton_step(vorton_sim* sim, float dt, vorton_step_result* out) {
    return Guard("vorton_step", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_step"); st != VORTON_OK) return st;
        const vorton::StepStatus ss = sim->sim->Step(dt);
        if (out) {
            out->substeps = ss.substeps;
            out->capacity_reached = ss.capacityReached ? 1 : 0;
            out->remeshed = ss.remeshed ? 1 : 0;
        }
        return FromStatus(ss.status);
    });
}

size_t vorton_vorton_count(const vorton_sim* sim) { return sim && sim->sim ? sim->sim->VortonCount() : 0; }
size_t vorton_tracer_count(const vorton_sim* sim) { return sim && sim->sim ? sim->sim->TracerCount() : 0; }
uint64_t vorton_step_index(const vorton_sim* sim) { return sim && sim->sim ? sim->sim->StepIndex() : 0; }
double vorton_time(const vorton_sim* sim) { return sim && sim->sim ? sim->sim->Time() : 0.0; }

vorton_status vorton_get_vec3(const vorton_sim* sim, int32_t which, vorton_vec3_span* out) {
    return Guard("vorton_get_vec3", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_vec3"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_vec3", "out");
        *out = {nullptr, nullptr, nullptr, 0};
        bool ok = false;
        const vorton::Vec3Span s = Vec3Array(*sim->sim, which, &ok);
        if (!ok) return BadWhich("vorton_get_vec3", which, 5);
        if (s.size() > 0) *out = {s.x.data(), s.y.data(), s.z.data(), s.size()};
        return Succeed();
    });
}

vorton_status vorton_get_floats(const vorton_sim* sim, int32_t which, vorton_float_span* out) {
    return Guard("vorton_get_floats", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_floats"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_floats", "out");
        *out = {nullptr, 0};
        const vorton::Simulation& s = *sim->sim;
        vorton::Span<const float> span;
        switch (which) {
            case VORTON_VORTON_RADII: span = s.VortonRadii(); break;
            case VORTON_VORTON_AGES: span = s.VortonAges(); break;
            case VORTON_TRACER_AGES: span = s.TracerAges(); break;
            case VORTON_TRACER_TEMPERATURE: span = s.TracerScalars().temperature; break;
            case VORTON_TRACER_FUEL: span = s.TracerScalars().fuel; break;
            case VORTON_TRACER_FLAME: span = s.TracerScalars().flame; break;
            case VORTON_TRACER_SMOKE: span = s.TracerScalars().smoke; break;
            default: return BadWhich("vorton_get_floats", which, 7);
        }
        if (!span.empty()) *out = {span.data(), span.size()};
        return Succeed();
    });
}

vorton_status vorton_copy_vec3_interleaved(const vorton_sim* sim, int32_t which, float* out_xyz, size_t capacity,
                                           size_t* out_count) {
    return Guard("vorton_copy_vec3_interleaved", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_copy_vec3_interleaved"); st != VORTON_OK) return st;
        if (capacity > 0 && !out_xyz) return NullArgument("vorton_copy_vec3_interleaved", "out_xyz");
        bool ok = false;
        const vorton::Vec3Span s = Vec3Array(*sim->sim, which, &ok);
        if (!ok) return BadWhich("vorton_copy_vec3_interleaved", which, 5);
        const size_t n = s.size() < capacity ? s.size() : capacity;
        for (size_t i = 0; i < n; ++i) {
            out_xyz[3 * i] = s.x[i];
            out_xyz[3 * i + 1] = s.y[i];
            out_xyz[3 * i + 2] = s.z[i];
        }
        if (out_count) *out_count = s.size();
        return Succeed();
    });
}

vorton_status vorton_sample_velocity(const vorton_sim* sim, const float* xyz, size_t count, float* out_velocity_xyz) {
    return Guard("vorton_sample_velocity", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_sample_velocity"); st != VORTON_OK) return st;
        if (count == 0) return Succeed();
        if (!xyz) return NullArgument("vorton_sample_velocity", "xyz");
        if (!out_velocity_xyz) return NullArgument("vorton_sample_velocity", "out_velocity_xyz");
        // vorton::Vec3 is three packed floats, but copy explicitly rather than rely on the layout.
        std::vector<vorton::Vec3> p(count), u(count);
        for (size_t i = 0; i < count; ++i) p[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
        sim->sim->SampleVelocity(p.data(), count, u.data());
        for (size_t i = 0; i < count; ++i) Put(u[i], out_velocity_xyz + 3 * i);
        return Succeed();
    });
}

vorton_status vorton_state_hash(const vorton_sim* sim, uint64_t* out_hash) {
    return Guard("vorton_state_hash", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_state_hash"); st != VORTON_OK) return st;
        if (!out_hash) return NullArgument("vorton_state_hash", "out_hash");
        *out_hash = sim->sim->StateHash();
        return Succeed();
    });
}

vorton_status vorton_get_diagnostics(const vorton_sim* sim, vorton_diagnostics* out) {
    return Guard("vorton_get_diagnostics", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_get_diagnostics"); st != VORTON_OK) return st;
        if (!out) return NullArgument("vorton_get_diagnostics", "out");
        const vorton::Diagnostics d = sim->sim->ComputeDiagnostics();
        std::memset(out, 0, sizeof *out);
        for (int a = 0; a < 3; ++a) {
            out->total_vorticity[a] = d.totalVorticity[a];
            out->linear_impulse[a] = d.linearImpulse[a];
            out->angular_impulse[a] = d.angularImpulse[a];
            out->centroid[a] = d.centroid[a];
        }
        out->enstrophy = d.enstrophy;
        out->energy = d.energy;
        out->max_speed = d.maxSpeed;
        out->jerk_mean = d.jerkMean;
        out->jerk_rms = d.jerkRms;
        out->jerk_valid = d.jerkValid ? 1 : 0;
        out->has_heat = d.hasHeat ? 1 : 0;
        out->total_heat = d.totalHeat;
        out->max_temperature = d.maxTemperature;
        out->has_fuel = d.hasFuel ? 1 : 0;
        out->fuel_mass = d.fuelMass;
        return Succeed();
    });
}

vorton_status vorton_last_phase_times(const vorton_sim* sim, double* out_ms, int32_t capacity, int32_t* out_count) {
    return Guard("vorton_last_phase_times", [&]() -> vorton_status {
        if (vorton_status st = CheckSim(sim, "vorton_last_phase_times"); st != VORTON_OK) return st;
        if (capacity < 0)
            return Fail(VORTON_ERROR_INVALID_ARGUMENT,
                        "vorton_last_phase_times: capacity = " + std::to_string(capacity) + ": expected >= 0");
        if (capacity > 0 && !out_ms) return NullArgument("vorton_last_phase_times", "out_ms");
        const vorton::PhaseTimes& t = sim->sim->LastPhaseTimes();
        const int n = vorton::PhaseTimes::kCount;
        for (int i = 0; i < n && i < capacity; ++i) out_ms[i] = t.ms[i];
        if (out_count) *out_count = n;
        return Succeed();
    });
}

const char* vorton_phase_name(int32_t i) {
    return i >= 0 && i < vorton::PhaseTimes::kCount ? vorton::PhaseTimes::Name(i) : "";
}

}  // extern "C"
