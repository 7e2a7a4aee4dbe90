// SPDX-License-Identifier: MIT
#include "stats.h"

#include <cmath>
#include <sstream>

namespace vorton::demo {

namespace {

std::string Num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

std::string Arr(const double (&v)[3]) { return "[" + Num(v[0]) + "," + Num(v[1]) + "," + Num(v[2]) + "]"; }
std::string Arr(Vec3 v) { return "[" + Num(v.x) + "," + Num(v.y) + "," + Num(v.z) + "]"; }

}  // namespace

std::string StatsLine(const Simulation& sim, const StepStatus& status, double msStep) {
    const Diagnostics d = sim.ComputeDiagnostics();
    std::ostringstream o;
    o << "{\"step\":" << sim.StepIndex() << ",\"time\":" << Num(sim.Time()) << ",\"vortons\":" << sim.VortonCount()
      << ",\"tracers\":" << sim.TracerCount() << ",\"total_vorticity\":" << Arr(d.totalVorticity)
      << ",\"linear_impulse\":" << Arr(d.linearImpulse) << ",\"angular_impulse\":" << Arr(d.angularImpulse)
      << ",\"enstrophy\":" << Num(d.enstrophy) << ",\"energy\":" << Num(d.energy)
      << ",\"max_speed\":" << Num(d.maxSpeed) << ",\"centroid\":" << Arr(d.centroid)
      << ",\"jerk_mean\":" << (d.jerkValid ? Num(d.jerkMean) : "null")
      << ",\"jerk_rms\":" << (d.jerkValid ? Num(d.jerkRms) : "null") << ",\"substeps\":" << status.substeps
      << ",\"capacity_reached\":" << (status.capacityReached ? "true" : "false")
      << (d.hasHeat ? ",\"total_heat\":" + Num(d.totalHeat) + ",\"max_temperature\":" + Num(d.maxTemperature) : "")
      << (d.hasFuel ? ",\"fuel_mass\":" + Num(d.fuelMass) : "")
      << ",\"ms_step\":" << Num(msStep) << ",\"ms_phases\":{";
    const PhaseTimes& t = sim.LastPhaseTimes();
    for (int i = 0; i < PhaseTimes::kCount; ++i) o << (i ? "," : "") << "\"" << PhaseTimes::Name(i) << "\":" << Num(t.ms[i]);
    o << "}";
    // Bodies: state after the step and the impulse the fluid applied during it (issue 5).
    if (sim.BodyCount() > 0) {
        o << ",\"bodies\":[";
        const Span<const BodyInfo> bodies = sim.Bodies();
        for (std::size_t i = 0; i < bodies.size(); ++i) {
            const BodyInfo& b = bodies[i];
            o << (i ? "," : "") << "{\"id\":" << b.handle.id << ",\"position\":" << Arr(b.desc.position)
              << ",\"velocity\":" << Arr(b.desc.velocity) << ",\"angular_velocity\":" << Arr(b.desc.angularVelocity)
              << ",\"temperature\":" << Num(b.desc.temperature) << ",\"impulse\":" << Arr(b.impulse.linear)
              << ",\"angular_impulse\":" << Arr(b.impulse.angular) << ",\"heat\":" << Num(b.impulse.heat) << "}";
        }
        o << "]";
    }
    o << "}";
    return o.str();
}

}  // namespace vorton::demo
