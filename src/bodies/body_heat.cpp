// SPDX-License-Identifier: MIT
// Heat exchange between a body and the vortons touching it (SPEC §6-7; article part 10, with the Fix: the
// rate uses the simulation dt, the reference hard-coded 0.03 s):
//
//   touching: distance to the surface < boundaryThickness * r (the boundary layer of vorton_boundary.cpp)
//   dT_p = a (T_b - T_p),   a = min(1 - exp(-k dt), C_b / (C_b + Sum C_p))    (k = conductivity, 1/s)
//   Q = Sum C_p dT_p  (heat into the fluid, J),   T_b -= Q / C_b,   C_p = rho0 V_p c_p
//
// The first factor makes the exchange exact for a body of infinite capacity (exponential relaxation over
// dt, unconditionally stable); the second keeps body and fluid from crossing (the body moves at most to the
// capacity-weighted mean: a (1 + Sum C_p / C_b) <= 1). Q is computed from the temperature changes actually
// stored, in double, by deterministic recursive halving, so the energy bookkeeping C_b dT_b = -Q holds to
// float round-off of T_b. C_b = 0 means infinite capacity (the body holds its temperature).
#include <algorithm>
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/ieee_math.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;

bool Touching(const BodyDesc& body, float reach, Vec3 x, float r) {
    const float band = body.boundaryThickness * r;
    const Vec3 rel = x - body.position;
    const float far = reach + band;
    if (Dot(rel, rel) >= far * far) return false;
    return QuerySurface(body, x).distance < band;
}

}  // namespace

BodyExchange ExchangeHeat(BodyStage& sim, const BodyDesc& body, float dt) {
    const std::size_t n = sim.vortons.pos.size();
    if (n == 0 || sim.vortons.temperature.size() != n || !(body.conductivity > 0.0f)) return {};
    const float reach = BoundingRadius(body);
    const double cp = double(sim.settings.ambientDensity) * sim.settings.combustionConstants.specificHeat;
    auto capacity = [&](std::size_t i) {
        return cp * kFourThirdsPi * double(sim.vortons.radius[i]) * sim.vortons.radius[i] * sim.vortons.radius[i];
    };

    double a = 1.0 - Exp(-double(body.conductivity) * dt);
    if (body.heatCapacity > 0.0f) {
        // Pass 1: capacity of the touching fluid, for the no-crossing limit.
        const BodyExchange touching = ReduceHalving<BodyExchange>(
            0, n, 2048,
            [&](std::size_t b, std::size_t e) {
                BodyExchange ex;
                for (std::size_t i = b; i < e; ++i)
                    if (Touching(body, reach, sim.vortons.pos.get(i), sim.vortons.radius[i])) ex.capacity += capacity(i);
                return ex;
            },
            Combine);
        a = std::min(a, double(body.heatCapacity) / (double(body.heatCapacity) + touching.capacity));
    }
    const float af = float(a);
    const float tb = body.temperature;
    // Pass 2: relax the touching vortons, sum the heat they received.
    return ReduceHalving<BodyExchange>(
        0, n, 2048,
        [&](std::size_t b, std::size_t e) {
            BodyExchange ex;
            for (std::size_t i = b; i < e; ++i) {
                if (!Touching(body, reach, sim.vortons.pos.get(i), sim.vortons.radius[i])) continue;
                const float t0 = sim.vortons.temperature[i];
                const float t1 = t0 + (tb - t0) * af;
                sim.vortons.temperature[i] = t1;
                const double q = capacity(i) * (double(t1) - double(t0));
                ex.heat += q;
                ex.capacity += capacity(i);
                ++ex.contacts;
            }
            return ex;
        },
        Combine);
}

}  // namespace vorton::detail
