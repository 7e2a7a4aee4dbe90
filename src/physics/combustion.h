// SPDX-License-Identifier: MIT
// Stage 4b of the step (SPEC §6): premixed toy combustion with unlimited oxygen, per vorton,
//
//   fuel -> flame at A_c exp(-T_a / T) Y_f,   flame -> smoke at A_s exp(-(T / T_s)^2) Y_l,
//   heat release dT = G dY_f / c_p,           smoke = 1 - fuel - flame (implicit).
//
// Independent of gravity (the reference skipped it when g = 0). See combustion.cpp.
#pragma once

#include "core/particle_sets.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// State of one vorton's reaction.
struct Reactants {
    float fuel = 0.0f;         ///< Y_f in [0, 1].
    float flame = 0.0f;        ///< Y_l in [0, 1 - Y_f].
    float temperature = 0.0f;  ///< T in K (> 0).
};

/// One step of the reaction of one vorton (exact exponential decay factors, see combustion.cpp): keeps
/// 0 <= fuel, 0 <= flame, fuel + flame <= (old fuel + old flame), so smoke = 1 - fuel - flame never decreases.
Reactants React(Reactants in, const CombustionSettings& k, float dt);

/// The stage over all vortons (parallel over fixed chunks; each vorton writes only itself).
void Combust(const Settings& settings, VortonSet& vortons, float dt);

}  // namespace vorton::detail
