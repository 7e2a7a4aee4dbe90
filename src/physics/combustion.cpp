// SPDX-License-Identifier: MIT
// Combustion (SPEC §6; part 4 of "Fluid Simulation for Video Games"), premixed toy model:
//
//   dY_f/dt = -k_c Y_f,            k_c = A_c exp(-T_a / T)        (Arrhenius, fuel -> flame)
//   dY_l/dt =  k_c Y_f - k_s Y_l,  k_s = A_s exp(-(T / T_s)^2)    (flame -> smoke)
//   dT      =  G dY_f / c_p                                       (heat release; the reference
//                                                                  multiplied by c_p, SPEC Fix)
//
// Update with the rates frozen at the start of the step, as exact decay factors so that the mass fractions
// stay in [0, 1] for any dt: Y_f' = Y_f e^(-k_c dt); the burnt fuel dY = Y_f - Y_f' becomes flame in the
// middle of the step (Strang split of the flame decay: half a step of decay, add dY, half a step of decay).
// Nothing depends on gravity, so the model works with g = 0 (the reference skipped it there).
#include "physics/combustion.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"

namespace vorton::detail {

Reactants React(Reactants in, const CombustionSettings& k, float dt) {
    Reactants out = in;
    if (!(in.temperature > 0.0f)) return out;
    const double t = in.temperature;
    const double kc = double(k.combustionRate) * Exp(-double(k.activationTemperature) / t);
    const double ts = t / double(k.smokeTemperature);
    const double ks = double(k.smokeRate) * Exp(-ts * ts);
    const double fuel = in.fuel, flame = in.flame;
    const double fuelNew = fuel * Exp(-kc * dt);
    const double burnt = fuel - fuelNew;
    const double half = Exp(-0.5 * ks * dt);
    const double flameNew = (flame * half + burnt) * half;
    out.fuel = float(fuelNew);
    // Round-off guard: the float sum must not exceed the old one (smoke never decreases).
    out.flame = std::min(float(flameNew), std::max(0.0f, (in.fuel + in.flame) - out.fuel));
    out.temperature = float(t + double(k.heatOfCombustion) * burnt / double(k.specificHeat));
    return out;
}

void Combust(const Settings& settings, VortonSet& vs, float dt) {
    const std::size_t n = vs.pos.size();
    if (n == 0 || vs.fuel.size() != n || vs.flame.size() != n || vs.temperature.size() != n) return;
    const CombustionSettings& k = settings.combustionConstants;
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            if (vs.fuel[i] == 0.0f && vs.flame[i] == 0.0f) continue;  // nothing to react (exact no-op)
            const Reactants r = React({vs.fuel[i], vs.flame[i], vs.temperature[i]}, k, dt);
            vs.fuel[i] = r.fuel;
            vs.flame[i] = r.flame;
            vs.temperature[i] = r.temperature;
        }
    });
}

}  // namespace vorton::detail
