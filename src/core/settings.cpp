// SPDX-License-Identifier: MIT
// Settings validation and the names shared by the CLI and scene files.
#include <cmath>
#include <cstdio>
#include <cstring>

#include "vorton/settings.h"

namespace vorton {

namespace {

std::string Num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

// Each check returns an error naming the field and the value when the condition fails.
struct Checker {
    Status status;
    void Require(bool ok, const char* field, double value, const char* expect) {
        if (!status.ok() || ok) return;
        status = Status::Invalid(std::string("settings.") + field + " = " + Num(value) + ": " + expect);
    }
    void Finite(const char* field, double v) { Require(std::isfinite(v), field, v, "must be finite"); }
    void NonNegative(const char* field, double v) { Require(std::isfinite(v) && v >= 0, field, v, "must be finite and >= 0"); }
    void Positive(const char* field, double v) { Require(std::isfinite(v) && v > 0, field, v, "must be finite and > 0"); }
    void Vec(const char* field, Vec3 v) {
        for (int a = 0; a < 3; ++a) {
            const std::string f = std::string(field) + "[" + char('0' + a) + "]";
            Require(std::isfinite(v[a]), f.c_str(), v[a], "must be finite");
        }
    }
};

template <class E, std::size_t N>
const char* NameOf(E v, const char* const (&names)[N]) {
    const auto i = std::size_t(v);
    return i < N ? names[i] : "unknown";
}
template <class E, std::size_t N>
bool ParseName(const std::string& s, E* out, const char* const (&names)[N]) {
    for (std::size_t i = 0; i < N; ++i)
        if (s == names[i]) {
            *out = E(i);
            return true;
        }
    return false;
}

const char* const kMethods[] = {"direct-vortons", "direct-grid", "tree-grid", "tree-vortons", "poisson"};
const char* const kIntegrators[] = {"euler", "midpoint", "vorton-midpoint"};
const char* const kLeaves[] = {"super", "original"};
const char* const kBoundaries[] = {"tight", "expanded", "free-space"};
const char* const kRegrids[] = {"none", "pic"};
const char* const kSfsModels[] = {"smagorinsky", "wale", "vms"};

}  // namespace

void UseLongRunDevices(Settings* s) {
    s->integrator = Integrator::VortonMidpoint;
    s->remeshInterval = 5;
    s->remeshGrowth = 2.0f;
    s->smagorinsky = 0.17f;
    s->relaxation = 0.3f;  // skipped by direct-vortons, which has no node field (Settings::relaxation)
}

void UseClassicDevices(Settings* s) {
    s->integrator = Integrator::Euler;
    s->remeshInterval = 0;
    s->remeshGrowth = 0.0f;
    s->smagorinsky = 0.0f;
    s->relaxation = 0.0f;
}

Status Validate(const Settings& s) {
    Checker c;
    c.Require(int(s.velocityMethod) >= 0 && int(s.velocityMethod) < 5, "velocityMethod", int(s.velocityMethod), "unknown method");
    c.Require(int(s.integrator) >= 0 && int(s.integrator) < 3, "integrator", int(s.integrator), "unknown integrator");
    c.Require(int(s.leaf) >= 0 && int(s.leaf) < 2, "leaf", int(s.leaf), "unknown leaf mode");
    c.Require(int(s.poissonBoundary) >= 0 && int(s.poissonBoundary) < 3, "poissonBoundary", int(s.poissonBoundary), "unknown boundary");
    c.Require(int(s.regrid) >= 0 && int(s.regrid) < 2, "regrid", int(s.regrid), "unknown regrid");
    c.Require(int(s.sfsModel) >= 0 && int(s.sfsModel) <= int(SfsModel::Vms), "sfsModel", int(s.sfsModel), "unknown SFS model");
    c.Require(std::isfinite(s.mollify) && s.mollify >= 0 && s.mollify <= 100, "mollify", s.mollify, "must be in [0, 100] (0 = off)");
    c.Require(std::isfinite(s.theta) && s.theta >= 0 && s.theta <= 2, "theta", s.theta, "must be in [0, 2]");
    c.Require(std::isfinite(s.poissonTolerance) && s.poissonTolerance > 0 && s.poissonTolerance < 1, "poissonTolerance",
              s.poissonTolerance, "must be in (0, 1)");
    c.Require(s.poissonMaxCycles >= 1 && s.poissonMaxCycles <= 1000, "poissonMaxCycles", s.poissonMaxCycles, "must be in [1, 1000]");
    c.NonNegative("viscosity", s.viscosity);
    c.NonNegative("stretchLimit", s.stretchLimit);
    c.Require(s.remeshInterval >= 0 && s.remeshInterval <= 1000000, "remeshInterval", s.remeshInterval,
              "must be in [0, 1e6] steps (0 = off)");
    c.NonNegative("remeshSpacing", s.remeshSpacing);
    c.Require(std::isfinite(s.remeshThreshold) && s.remeshThreshold >= 0 && s.remeshThreshold <= 0.1f,
              "remeshThreshold", s.remeshThreshold, "must be in [0, 0.1]");
    c.Require(std::isfinite(s.remeshDropFraction) && s.remeshDropFraction >= 0 && s.remeshDropFraction <= 0.1f,
              "remeshDropFraction", s.remeshDropFraction, "must be in [0, 0.1]");
    c.Require(std::isfinite(s.remeshGrowth) && (s.remeshGrowth == 0 || (s.remeshGrowth >= 1 && s.remeshGrowth <= 8)),
              "remeshGrowth", s.remeshGrowth, "must be 0 (off) or in [1, 8]");
    c.Require(std::isfinite(s.remeshFilter) && s.remeshFilter >= 0 && s.remeshFilter <= 1, "remeshFilter",
              s.remeshFilter, "must be in [0, 1] (0 = off)");
    c.Require(std::isfinite(s.smagorinsky) && s.smagorinsky >= 0 && s.smagorinsky <= 1, "smagorinsky", s.smagorinsky,
              "must be in [0, 1] (0 = off)");
    c.Require(std::isfinite(s.relaxation) && s.relaxation >= 0 && s.relaxation <= 1, "relaxation", s.relaxation,
              "must be in [0, 1] (0 = off)");
    c.Vec("ambientVelocity", s.ambientVelocity);
    c.Vec("gravity", s.gravity);
    c.Positive("ambientDensity", s.ambientDensity);
    c.Positive("ambientTemperature", s.ambientTemperature);
    c.NonNegative("tracerVolume", s.tracerVolume);
    c.NonNegative("diffusivity", s.diffusivity);
    c.Finite("buoyancyGain", s.buoyancyGain);
    c.Require(!s.buoyancy || s.heat, "buoyancy", 1, "requires settings.heat (density comes from temperature)");
    c.Require(!s.combustion || s.heat, "combustion", 1, "requires settings.heat (heat release)");
    const CombustionSettings& k = s.combustionConstants;
    c.Positive("combustionConstants.activationTemperature", k.activationTemperature);
    c.NonNegative("combustionConstants.combustionRate", k.combustionRate);
    c.Positive("combustionConstants.smokeTemperature", k.smokeTemperature);
    c.NonNegative("combustionConstants.smokeRate", k.smokeRate);
    c.NonNegative("combustionConstants.heatOfCombustion", k.heatOfCombustion);
    c.Positive("combustionConstants.specificHeat", k.specificHeat);
    c.Require(s.threads >= 0 && s.threads <= 256, "threads", s.threads, "must be in [0, 256] (0 = hardware)");
    c.Positive("substepCfl", s.substepCfl);
    c.Positive("substepGradient", s.substepGradient);
    c.Require(s.maxSubsteps >= 1 && s.maxSubsteps <= 1024, "maxSubsteps", s.maxSubsteps, "must be in [1, 1024]");
    // Particle indices are 32-bit; a fixed capacity is reserved up front, so keep it to what can exist.
    c.Require(s.maxVortons <= (1u << 30), "maxVortons", s.maxVortons, "must be <= 2^30 (0 = unlimited)");
    c.Require(s.maxTracers <= (1u << 30), "maxTracers", s.maxTracers, "must be <= 2^30 (0 = unlimited)");
    return c.status;
}

const char* ToString(VelocityMethod m) { return NameOf(m, kMethods); }
const char* ToString(Integrator m) { return NameOf(m, kIntegrators); }
const char* ToString(LeafMode m) { return NameOf(m, kLeaves); }
const char* ToString(PoissonBoundary m) { return NameOf(m, kBoundaries); }
const char* ToString(Regrid m) { return NameOf(m, kRegrids); }
const char* ToString(SfsModel m) { return NameOf(m, kSfsModels); }
bool Parse(const std::string& n, VelocityMethod* o) { return ParseName(n, o, kMethods); }
bool Parse(const std::string& n, Integrator* o) { return ParseName(n, o, kIntegrators); }
bool Parse(const std::string& n, LeafMode* o) { return ParseName(n, o, kLeaves); }
bool Parse(const std::string& n, PoissonBoundary* o) { return ParseName(n, o, kBoundaries); }
bool Parse(const std::string& n, Regrid* o) { return ParseName(n, o, kRegrids); }
bool Parse(const std::string& n, SfsModel* o) { return ParseName(n, o, kSfsModels); }

}  // namespace vorton
