// SPDX-License-Identifier: MIT
// Scene file parser (nlohmann-json). Strict: unknown keys and bad values are errors naming the JSON path.
#include "scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

namespace vorton::io {

namespace {

using nlohmann::json;

// Error with a JSON path: thrown inside the parser only, converted to a Status at the boundary.
struct PathError {
    std::string message;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) { throw PathError{path + ": " + what}; }

std::string Show(const json& v) {
    std::string s = v.dump();
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// Reader over one JSON object: every key must be consumed, so a typo is reported.
class Obj {
public:
    Obj(const json& j, std::string path) : mJ(j), mPath(std::move(path)) {
        if (!j.is_object()) Fail(mPath, "expected an object, got " + Show(j));
    }
    ~Obj() noexcept(false) {
        if (std::uncaught_exceptions()) return;
        for (auto it = mJ.begin(); it != mJ.end(); ++it)
            if (!mUsed.count(it.key())) Fail(mPath + "." + it.key(), "unknown key");
    }
    bool Has(const std::string& k) const { return mJ.contains(k); }
    const json* Get(const std::string& k) {
        mUsed.insert(k);
        auto it = mJ.find(k);
        return it == mJ.end() ? nullptr : &*it;
    }
    std::string Path(const std::string& k) const { return mPath + "." + k; }

    double Number(const std::string& k, double def, double lo, double hi) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_number()) Fail(Path(k), "expected a number, got " + Show(*v));
        const double d = v->get<double>();
        if (!std::isfinite(d) || d < lo || d > hi) {
            char b[160];
            std::snprintf(b, sizeof b, "value %s out of range [%g, %g]", Show(*v).c_str(), lo, hi);
            Fail(Path(k), b);
        }
        return d;
    }
    long Int(const std::string& k, long def, long lo, long hi) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_number_integer()) Fail(Path(k), "expected an integer, got " + Show(*v));
        const long i = v->get<long>();
        if (i < lo || i > hi) Fail(Path(k), "value " + Show(*v) + " out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
        return i;
    }
    bool Bool(const std::string& k, bool def) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_boolean()) Fail(Path(k), "expected true or false, got " + Show(*v));
        return v->get<bool>();
    }
    std::string String(const std::string& k, const std::string& def) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_string()) Fail(Path(k), "expected a string, got " + Show(*v));
        return v->get<std::string>();
    }
    Vec3 Vector(const std::string& k, Vec3 def) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_array() || v->size() != 3) Fail(Path(k), "expected [x, y, z], got " + Show(*v));
        Vec3 r;
        for (int a = 0; a < 3; ++a) {
            const json& e = (*v)[a];
            if (!e.is_number() || !std::isfinite(e.get<double>()))
                Fail(Path(k) + "[" + std::to_string(a) + "]", "expected a finite number, got " + Show(e));
            r[a] = e.get<float>();
        }
        return r;
    }
    template <class E>
    E Enum(const std::string& k, E def) {
        const json* v = Get(k);
        if (!v) return def;
        if (!v->is_string()) Fail(Path(k), "expected a name, got " + Show(*v));
        E e;
        if (!Parse(v->get<std::string>(), &e)) Fail(Path(k), "unknown name " + Show(*v));
        return e;
    }

private:
    const json& mJ;
    std::string mPath;
    std::set<std::string> mUsed;
};

constexpr double kBig = 1e30;

void ParseCombustion(const json& j, const std::string& path, Settings* s) {
    s->combustion = true;
    s->heat = true;
    if (j.is_boolean()) {
        s->combustion = j.get<bool>();
        return;
    }
    Obj o(j, path);
    CombustionSettings& c = s->combustionConstants;
    c.activationTemperature = float(o.Number("activation_temperature", c.activationTemperature, 1e-6, kBig));
    c.combustionRate = float(o.Number("combustion_rate", c.combustionRate, 0, kBig));
    c.smokeTemperature = float(o.Number("smoke_temperature", c.smokeTemperature, 1e-6, kBig));
    c.smokeRate = float(o.Number("smoke_rate", c.smokeRate, 0, kBig));
    c.heatOfCombustion = float(o.Number("heat_of_combustion", c.heatOfCombustion, 0, kBig));
    c.specificHeat = float(o.Number("specific_heat", c.specificHeat, 1e-6, kBig));
}

void ParseSimulation(const json& j, Scene* scene) {
    Obj o(j, "$.simulation");
    Settings& s = scene->settings;
    scene->dt = float(o.Number("dt", scene->dt, 1e-9, 1e3));
    if (o.Get("dt") && !(scene->dt > 0)) Fail("$.simulation.dt", "must be > 0");
    scene->steps = int(o.Int("steps", scene->steps, 0, 100000000));
    s.velocityMethod = o.Enum("velocity", s.velocityMethod);
    // The presets (vorton::UseLongRunDevices, the defaults; vorton::UseClassicDevices) first: the keys below
    // override them.
    const bool longRun = o.Bool("long_run", false), classic = o.Bool("classic", false);
    if (longRun && classic) Fail("$.simulation.classic", "true together with long_run: choose one preset");
    if (longRun) UseLongRunDevices(&s);
    if (classic) UseClassicDevices(&s);
    if (const json* c = o.Get("core_accounting")) {
        if (c->is_boolean())
            scene->coreAccounting = c->get<bool>() ? Scene::CoreAccounting::On : Scene::CoreAccounting::Off;
        else if (c->is_string() && c->get<std::string>() == "auto")
            scene->coreAccounting = Scene::CoreAccounting::Auto;
        else
            Fail("$.simulation.core_accounting", "expected true, false or \"auto\", got " + Show(*c));
    }
    if (const json* m = o.Get("mollify")) {
        if (m->is_string() && m->get<std::string>() == "off")
            s.mollify = 0.0f;
        else if (m->is_number() && std::isfinite(m->get<double>()) && m->get<double>() > 0 && m->get<double>() <= 100)
            s.mollify = m->get<float>();
        else
            Fail("$.simulation.mollify", "expected a number in (0, 100] or \"off\", got " + Show(*m));
    }
    s.theta = float(o.Number("theta", s.theta, 0, 2));
    s.leaf = o.Enum("leaf", s.leaf);
    s.poissonBoundary = o.Enum("poisson_bc", s.poissonBoundary);
    s.poissonTolerance = float(o.Number("poisson_tolerance", s.poissonTolerance, 1e-12, 0.999));
    s.poissonMaxCycles = int(o.Int("poisson_max_cycles", s.poissonMaxCycles, 1, 1000));
    s.regrid = o.Enum("regrid", s.regrid);
    s.integrator = o.Enum("integrator", s.integrator);
    s.viscosity = float(o.Number("viscosity", s.viscosity, 0, kBig));
    s.stretching = o.Bool("stretching", s.stretching);
    s.stretchLimit = float(o.Number("stretch_limit", s.stretchLimit, 0, kBig));
    s.remeshInterval = int(o.Int("remesh_interval", s.remeshInterval, 0, 1000000));
    s.remeshSpacing = float(o.Number("remesh_spacing", s.remeshSpacing, 0, kBig));
    s.remeshThreshold = float(o.Number("remesh_threshold", s.remeshThreshold, 0, 0.1));
    s.remeshFilter = float(o.Number("remesh_filter", s.remeshFilter, 0, 1));
    s.remeshDropFraction = float(o.Number("remesh_drop_fraction", s.remeshDropFraction, 0, 0.1));
    s.remeshGrowth = float(o.Number("remesh_growth", s.remeshGrowth, 0, 8));
    s.smagorinsky = float(o.Number("smagorinsky", s.smagorinsky, 0, 1));
    s.sfsModel = o.Enum("sfs_model", s.sfsModel);
    s.relaxation = float(o.Number("relaxation", s.relaxation, 0, 1));
    s.ambientVelocity = o.Vector("ambient_velocity", s.ambientVelocity);
    s.gravity = o.Vector("gravity", s.gravity);
    s.ambientDensity = float(o.Number("ambient_density", s.ambientDensity, 1e-12, kBig));
    s.ambientTemperature = float(o.Number("ambient_temperature", s.ambientTemperature, 1e-6, kBig));
    const bool heatGiven = o.Has("heat");
    s.heat = o.Bool("heat", s.heat);
    const bool heatAsked = s.heat;
    s.diffusivity = float(o.Number("diffusivity", s.diffusivity, 0, kBig));
    if (const json* b = o.Get("buoyancy")) {
        // "buoyancy": gain (number) or true/false. Buoyancy needs temperature, so it enables heat.
        if (b->is_boolean()) {
            s.buoyancy = b->get<bool>();
        } else if (b->is_number() && std::isfinite(b->get<double>())) {
            s.buoyancy = true;
            s.buoyancyGain = b->get<float>();
        } else {
            Fail("$.simulation.buoyancy", "expected a gain (number) or true/false, got " + Show(*b));
        }
        if (s.buoyancy) s.heat = true;
    }
    if (const json* c = o.Get("combustion")) ParseCombustion(*c, "$.simulation.combustion", &s);
    // Buoyancy and combustion switch heat on; an explicit "heat": false contradicts them (never silently).
    if (heatGiven && !heatAsked && s.heat)
        Fail("$.simulation.heat", "false contradicts buoyancy/combustion, which need the temperature channel");
    s.threads = int(o.Int("threads", s.threads, 0, 256));
    s.maxVortons = std::uint32_t(o.Int("max_vortons", s.maxVortons, 0, 1L << 30));
    s.maxTracers = std::uint32_t(o.Int("max_tracers", s.maxTracers, 0, 1L << 30));
    s.trackJerk = o.Bool("track_jerk", s.trackJerk);
    s.tracerVolume = float(o.Number("tracer_volume", s.tracerVolume, 0, kBig));
    // Adaptive sub-stepping (docs/robustness.md); vorton-demo turns it on unless --substeps off.
    s.adaptiveSubsteps = o.Bool("adaptive_substeps", s.adaptiveSubsteps);
    s.substepCfl = float(o.Number("substep_cfl", s.substepCfl, 1e-6, 1e6));
    s.substepGradient = float(o.Number("substep_gradient", s.substepGradient, 1e-6, 1e6));
    s.maxSubsteps = int(o.Int("max_substeps", s.maxSubsteps, 1, 1024));
}

VortonDistribution ParseVortonDist(const json& j, const std::string& path, float ambientT, float ambientDensity) {
    Obj o(j, path);
    VortonDistribution d;
    const std::string type = o.String("type", "");
    if (type == "ring") {
        d.type = VortonDistribution::Type::Ring;
        RingDesc& r = d.ring;
        r.center = o.Vector("center", r.center);
        r.axis = o.Vector("axis", r.axis);
        if (Length(r.axis) == 0) Fail(o.Path("axis"), "must be non-zero");
        r.radius = float(o.Number("radius", r.radius, 1e-9, kBig));
        r.coreRadius = float(o.Number("core_radius", r.coreRadius, 1e-9, kBig));
        if (!(r.coreRadius < r.radius)) Fail(o.Path("core_radius"), "must be smaller than radius");
        const std::string prof = o.String("profile", "gaussian");
        if (prof == "gaussian")
            r.profile = RingProfile::Gaussian;
        else if (prof == "uniform")
            r.profile = RingProfile::Uniform;
        else
            Fail(o.Path("profile"), "unknown profile \"" + prof + "\" (gaussian or uniform)");
        r.circulation = float(o.Number("circulation", r.circulation, -kBig, kBig));
        r.count = int(o.Int("count", r.count, 1, 50000000));
    } else if (type == "single") {
        d.type = VortonDistribution::Type::Single;
        const json* list = o.Get("vortons");
        if (!list || !list->is_array()) Fail(o.Path("vortons"), "expected a list of vortons");
        for (std::size_t i = 0; i < list->size(); ++i) {
            Obj v((*list)[i], o.Path("vortons") + "[" + std::to_string(i) + "]");
            VortonDesc vd;
            vd.position = v.Vector("position", vd.position);
            vd.vorticity = v.Vector("vorticity", vd.vorticity);
            vd.radius = float(v.Number("radius", vd.radius, 1e-12, kBig));
            vd.temperature = float(v.Number("temperature", ambientT, 1e-6, kBig));
            vd.fuel = float(v.Number("fuel", 0, 0, 1));
            vd.flame = float(v.Number("flame", 0, 0, 1));
            d.singles.push_back(vd);
        }
    } else if (type == "gaussian-blob") {
        d.type = VortonDistribution::Type::GaussianBlob;
        GaussianBlobDesc& b = d.blob;
        b.center = o.Vector("center", b.center);
        b.radius = float(o.Number("radius", b.radius, 1e-9, kBig));
        b.vorticity = o.Vector("vorticity", b.vorticity);
        b.temperatureExcess = float(o.Number("temperature", 0, -kBig, kBig));
        // "density": peak rho' in kg/m^3, stored relative to rho0 (heavy = cold: T = T0 / (1 + rho'/rho0 f)).
        const double rho0 = ambientDensity;
        b.densityExcess = float(o.Number("density", 0, -rho0 * (1 - 1e-6), kBig) / rho0);
        if (o.Has("density") && o.Has("temperature")) Fail(o.Path("density"), "give temperature or density, not both");
        b.count = int(o.Int("count", b.count, 1, 50000000));
    } else if (type == "noise-box") {
        d.type = VortonDistribution::Type::NoiseBox;
        NoiseBoxDesc& n = d.noise;
        n.min = o.Vector("min", n.min);
        n.max = o.Vector("max", n.max);
        n.count = int(o.Int("count", n.count, 1, 50000000));
        n.magnitude = float(o.Number("magnitude", n.magnitude, 0, kBig));
        n.seed = std::uint64_t(o.Int("seed", 1, 0, 1L << 62));
        n.temperature = float(o.Number("temperature", 0, 0, kBig));
    } else if (type == "sheet") {
        d.type = VortonDistribution::Type::Sheet;
        SheetDesc& sh = d.sheet;
        sh.center = o.Vector("center", sh.center);
        sh.normal = o.Vector("normal", sh.normal);
        if (Length(sh.normal) == 0) Fail(o.Path("normal"), "must be non-zero");
        sh.velocityJump = o.Vector("velocity_jump", sh.velocityJump);
        const Vec3 n = sh.normal / Length(sh.normal);
        if (!(Length(sh.velocityJump - n * Dot(sh.velocityJump, n)) > 0))
            Fail(o.Path("velocity_jump"), "must have a non-zero component along the sheet");
        sh.length = float(o.Number("length", sh.length, 1e-9, kBig));
        sh.width = float(o.Number("width", sh.width, 1e-9, kBig));
        sh.thickness = float(o.Number("thickness", sh.thickness, 1e-9, kBig));
        sh.perturbation = float(o.Number("perturbation", sh.perturbation, 0, kBig));
        sh.wavelength = float(o.Number("wavelength", sh.wavelength, 1e-9, kBig));
        sh.count = int(o.Int("count", sh.count, 1, 50000000));
    } else if (type == "tube") {
        d.type = VortonDistribution::Type::Tube;
        TubeDesc& t = d.tube;
        t.center = o.Vector("center", t.center);
        t.axis = o.Vector("axis", t.axis);
        if (Length(t.axis) == 0) Fail(o.Path("axis"), "must be non-zero");
        t.coreRadius = float(o.Number("core_radius", t.coreRadius, 1e-9, kBig));
        t.length = float(o.Number("length", t.length, 1e-9, kBig));
        const std::string prof = o.String("profile", "gaussian");
        if (prof == "gaussian")
            t.profile = RingProfile::Gaussian;
        else if (prof == "uniform")
            t.profile = RingProfile::Uniform;
        else
            Fail(o.Path("profile"), "unknown profile \"" + prof + "\" (gaussian or uniform)");
        t.circulation = float(o.Number("circulation", t.circulation, -kBig, kBig));
        t.perturbation = float(o.Number("perturbation", t.perturbation, 0, kBig));
        t.wavelength = float(o.Number("wavelength", t.wavelength, 1e-9, kBig));
        t.count = int(o.Int("count", t.count, 1, 50000000));
    } else {
        Fail(o.Path("type"), type.empty() ? "missing distribution type" : "unknown distribution type \"" + type + "\"");
    }
    return d;
}

// Components of a spread must be >= 0.
Vec3 Spread(Obj& o, const std::string& k) {
    const Vec3 v = o.Vector(k, Vec3{0, 0, 0});
    for (int a = 0; a < 3; ++a)
        if (v[a] < 0) Fail(o.Path(k) + "[" + std::to_string(a) + "]", "a spread must be >= 0");
    return v;
}

EmitterDesc ParseEmitter(const json& j, const std::string& path, int index, float ambientT) {
    Obj o(j, path);
    EmitterDesc e;
    const std::string type = o.String("type", "");
    if (!Parse(type, &e.type))
        Fail(o.Path("type"), type.empty() ? "missing emitter type (tracer or vorton)"
                                          : "unknown emitter type \"" + type + "\" (tracer or vorton)");
    e.rate = float(o.Number("rate", e.rate, 0, 1e9));
    e.maxAge = float(o.Number("max_age", e.maxAge, 0, kBig));
    e.period = float(o.Number("period", e.period, 0, kBig));
    e.duty = float(o.Number("duty", e.duty, 0, 1));
    if (!(e.duty > 0)) Fail(o.Path("duty"), "must be > 0");
    e.seed = std::uint64_t(o.Int("seed", index + 1, 0, 1L << 62));
    const std::string shape = o.String("shape", "box");
    if (!Parse(shape, &e.shape)) Fail(o.Path("shape"), "unknown shape \"" + shape + "\" (box or ring)");
    if (e.shape == EmitterShape::Box) {
        e.min = o.Vector("min", e.min);
        e.max = o.Vector("max", e.max);
        for (int a = 0; a < 3; ++a)
            if (e.max[a] < e.min[a]) Fail(o.Path("max"), "must be >= min on every axis");
    } else {
        e.center = o.Vector("center", e.center);
        e.axis = o.Vector("axis", e.axis);
        if (Length(e.axis) == 0) Fail(o.Path("axis"), "must be non-zero");
        e.ringRadius = float(o.Number("ring_radius", e.ringRadius, 1e-9, kBig));
        e.ringWidth = float(o.Number("ring_width", e.ringWidth, 0, kBig));
        if (!(e.ringWidth < 2 * e.ringRadius)) Fail(o.Path("ring_width"), "must be < 2 ring_radius");
        e.ringHeight = float(o.Number("ring_height", e.ringHeight, 0, kBig));
    }
    e.velocity = o.Vector("velocity", e.velocity);
    e.velocitySpread = Spread(o, "velocity_spread");
    if (e.type == EmitterType::Vorton) {
        e.vorticity = o.Vector("vorticity", e.vorticity);
        e.vorticitySpread = Spread(o, "vorticity_spread");
        e.radius = float(o.Number("radius", e.radius, 1e-9, kBig));
        e.temperature = float(o.Number("temperature", ambientT, 1e-6, kBig));
        e.temperatureSpread = float(o.Number("temperature_spread", 0, 0, kBig));
        if (!(e.temperatureSpread < e.temperature)) Fail(o.Path("temperature_spread"), "must be < temperature");
        e.fuel = float(o.Number("fuel", 0, 0, 1));
        e.fuelSpread = float(o.Number("fuel_spread", 0, 0, 1));
        if (e.fuel - e.fuelSpread < 0 || e.fuel + e.fuelSpread > 1) Fail(o.Path("fuel_spread"), "fuel +- fuel_spread must stay in [0, 1]");
        e.flame = float(o.Number("flame", 0, 0, 1));
        e.flameSpread = float(o.Number("flame_spread", 0, 0, 1));
        if (e.flame - e.flameSpread < 0 || e.fuel + e.fuelSpread + e.flame + e.flameSpread > 1)
            Fail(o.Path("flame_spread"), "flame - flame_spread must be >= 0 and fuel + fuel_spread + flame + flame_spread <= 1");
    }
    const Status st = Validate(e);  // backstop: the library's own checks
    if (!st.ok()) Fail(path, st.message);
    return e;
}

// One rigid body of "bodies" (docs/scene-format.md): shape sphere|box, mode dynamic|kinematic|fixed.
BodyDesc ParseBody(const json& j, const std::string& path) {
    Obj o(j, path);
    BodyDesc b;
    const std::string shape = o.String("shape", "sphere");
    if (!Parse(shape, &b.shape)) Fail(o.Path("shape"), "unknown shape \"" + shape + "\" (sphere or box)");
    const std::string mode = o.String("mode", "dynamic");
    if (!Parse(mode, &b.mode)) Fail(o.Path("mode"), "unknown mode \"" + mode + "\" (dynamic, kinematic or fixed)");
    b.position = o.Vector("center", b.position);
    if (b.shape == BodyShape::Sphere) {
        b.radius = float(o.Number("radius", b.radius, 1e-9, kBig));
        if (o.Has("half_extents")) Fail(o.Path("half_extents"), "a sphere has a radius, not half_extents");
        if (o.Has("orientation")) Fail(o.Path("orientation"), "a sphere has no orientation (boxes only)");
    } else {
        if (o.Has("radius")) Fail(o.Path("radius"), "a box has half_extents, not a radius");
        b.halfExtents = o.Vector("half_extents", b.halfExtents);
        for (int a = 0; a < 3; ++a)
            if (!(b.halfExtents[a] > 0)) Fail(o.Path("half_extents") + "[" + std::to_string(a) + "]", "must be > 0");
        if (const json* q = o.Get("orientation")) {
            if (!q->is_array() || q->size() != 4) Fail(o.Path("orientation"), "expected [w, x, y, z], got " + Show(*q));
            float c[4];
            for (int a = 0; a < 4; ++a) {
                const json& e = (*q)[a];
                if (!e.is_number() || !std::isfinite(e.get<double>()))
                    Fail(o.Path("orientation") + "[" + std::to_string(a) + "]", "expected a finite number, got " + Show(e));
                c[a] = e.get<float>();
            }
            if (!(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3] > 1e-12f))
                Fail(o.Path("orientation"), "must be a non-zero quaternion [w, x, y, z]");
            b.orientation = Quat{c[0], c[1], c[2], c[3]};
        }
    }
    b.mass = float(o.Number("mass", b.mass, 1e-12, kBig));
    b.velocity = o.Vector("velocity", b.velocity);
    if (b.mode == BodyMode::Fixed && !(b.velocity == Vec3{0, 0, 0}))
        Fail(o.Path("velocity"), "a fixed body must have zero velocity (use mode kinematic to move it)");
    b.angularVelocity = o.Vector("angular_velocity", b.angularVelocity);
    b.temperature = float(o.Number("temperature", 0, 0, kBig));
    b.heatCapacity = float(o.Number("heat_capacity", b.heatCapacity, 0, kBig));
    b.conductivity = float(o.Number("conductivity", b.conductivity, 0, kBig));
    b.boundaryThickness = float(o.Number("boundary_thickness", b.boundaryThickness, 1e-6, 10));
    b.boundaryGain = float(o.Number("boundary_gain", b.boundaryGain, 0, 1));
    b.spin = float(o.Number("spin", b.spin, 0, 10));
    const Status st = Validate(b);  // backstop: the library's own checks
    if (!st.ok()) Fail(path, st.message);
    return b;
}

TracerDistribution ParseTracerDist(const json& j, const std::string& path) {
    Obj o(j, path);
    TracerDistribution d;
    const std::string type = o.String("type", "");
    if (type != "box") Fail(o.Path("type"), type.empty() ? "missing distribution type" : "unknown tracer distribution \"" + type + "\"");
    d.min = o.Vector("min", d.min);
    d.max = o.Vector("max", d.max);
    for (int a = 0; a < 3; ++a)
        if (d.max[a] < d.min[a]) Fail(o.Path("max"), "must be >= min on every axis");
    d.count = int(o.Int("count", d.count, 0, 100000000));
    return d;
}

}  // namespace

Status ParseScene(const std::string& text, const std::string& source, Scene* out) {
    Scene scene;
    try {
        json j;
        try {
            j = json::parse(text);
        } catch (const json::parse_error& e) {
            return Status::Invalid(source + ": malformed JSON: " + e.what());
        } catch (const json::out_of_range& e) {
            return Status::Invalid(source + ": malformed JSON (a number does not fit a double): " + e.what());
        }
        Obj root(j, "$");
        scene.name = root.String("name", scene.name);
        scene.description = root.String("description", "");
        if (const json* s = root.Get("simulation")) ParseSimulation(*s, &scene);
        const json* v = root.Get("vortons");
        if (v) {
            if (!v->is_array()) Fail("$.vortons", "expected a list of distributions");
            for (std::size_t i = 0; i < v->size(); ++i)
                scene.vortons.push_back(ParseVortonDist((*v)[i], "$.vortons[" + std::to_string(i) + "]",
                                                        scene.settings.ambientTemperature,
                                                        scene.settings.ambientDensity));
        }
        if (const json* t = root.Get("tracers")) {
            if (!t->is_array()) Fail("$.tracers", "expected a list of distributions");
            for (std::size_t i = 0; i < t->size(); ++i)
                scene.tracers.push_back(ParseTracerDist((*t)[i], "$.tracers[" + std::to_string(i) + "]"));
        }
        if (const json* b = root.Get("bodies")) {
            if (!b->is_array()) Fail("$.bodies", "expected a list of bodies");
            for (std::size_t i = 0; i < b->size(); ++i)
                scene.bodies.push_back(ParseBody((*b)[i], "$.bodies[" + std::to_string(i) + "]"));
        }
        if (const json* e = root.Get("emitters")) {
            if (!e->is_array()) Fail("$.emitters", "expected a list of emitters");
            for (std::size_t i = 0; i < e->size(); ++i)
                scene.emitters.push_back(ParseEmitter((*e)[i], "$.emitters[" + std::to_string(i) + "]", int(i),
                                                      scene.settings.ambientTemperature));
        }
    } catch (const PathError& e) {
        return Status::Invalid(source + ": " + e.message);
    } catch (const std::exception& e) {
        return Status::Invalid(source + ": " + e.what());
    }
    const Status st = Validate(scene.settings);
    if (!st.ok()) return Status::Invalid(source + ": " + st.message);
    *out = std::move(scene);
    return {};
}

std::string SceneDirectory() {
    const char* env = std::getenv("VORTON_SCENES");
    return env && *env ? env : VORTON_SCENE_DIR;
}

std::vector<std::string> BuiltinScenes() {
    std::vector<std::string> names;
    if (DIR* d = opendir(SceneDirectory().c_str())) {
        while (dirent* e = readdir(d)) {
            const std::string n = e->d_name;
            if (n.size() > 5 && n.compare(n.size() - 5, 5, ".json") == 0) names.push_back(n.substr(0, n.size() - 5));
        }
        closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

Status LoadScene(const std::string& nameOrPath, Scene* out) {
    std::string path = nameOrPath;
    const bool isFile = path.find('/') != std::string::npos || (path.size() > 5 && path.compare(path.size() - 5, 5, ".json") == 0);
    if (!isFile) path = SceneDirectory() + "/" + nameOrPath + ".json";
    std::ifstream f(path);
    if (!f) {
        if (!isFile) {
            std::string list;
            for (const auto& n : BuiltinScenes()) list += (list.empty() ? "" : ", ") + n;
            return Status::Invalid("--scene " + nameOrPath + ": unknown scene (built-in: " + list + ")");
        }
        return Status::Invalid("--scene " + nameOrPath + ": cannot read file");
    }
    std::stringstream ss;
    ss << f.rdbuf();
    return ParseScene(ss.str(), path, out);
}

}  // namespace vorton::io
