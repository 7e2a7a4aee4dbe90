// SPDX-License-Identifier: MIT
// Channel presence of the two particle kinds (core/particle_sets.h).
#include "core/particle_sets.h"

namespace vorton::detail {

void VortonSet::Configure(const Settings& s) {
    for (int c : {kPosition, kVelocity, kVorticity, kRadius}) SetPresent(c, true);
    SetPresent(kTemperature, s.heat, s.ambientTemperature);
    SetPresent(kHeatResidual, s.heat);
    SetPresent(kFuel, s.combustion);
    SetPresent(kFlame, s.combustion);
    for (int c : {kHistory0, kHistory1, kHistory2}) SetPresent(c, s.trackJerk);
    SetPresent(kMidpoint, s.integrator != Integrator::Euler);
}

void VortonSet::EnableAges() {
    SetPresent(kAge, true);
    SetPresent(kLifetime, true);
}

void TracerSet::Configure(const Settings& s) {
    SetPresent(kPosition, true);
    SetPresent(kVelocity, true);
    SetPresent(kTemperature, s.heat, s.ambientTemperature);
    for (int c : {kFuel, kFlame, kSmoke}) SetPresent(c, s.combustion);
    SetPresent(kMidpoint, s.integrator == Integrator::Midpoint);
}

void TracerSet::EnableAges() {
    SetPresent(kAge, true);
    SetPresent(kLifetime, true);
}

}  // namespace vorton::detail
