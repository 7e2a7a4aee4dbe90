// SPDX-License-Identifier: MIT
// Remeshing (SPEC §2 step 9): every Settings::remeshInterval steps the vortons' strengths are redistributed
// onto a regular lattice with the moment-conserving M4' kernel (Monaghan 1985; Koumoutsakos & Leonard 1995;
// Cottet & Koumoutsakos, "Vortex Methods", ch. 7):
//
//   alpha_n = Sum_p alpha_p W((x_n - x_p) / h),   W(x, y, z) = M4'(x) M4'(y) M4'(z),
//   M4'(t) = 1 - 5/2 t^2 + 3/2 |t|^3           for |t| < 1,
//            1/2 (2 - |t|)^2 (1 - |t|)          for 1 <= |t| < 2,   0 beyond,
//
// which conserves the moments 0, 1 and 2 of the distribution (circulation, linear impulse, and the second
// moment that sets a vortex core's size), so a remesh neither moves nor thickens a core. Lattice nodes sit
// at x_n = h (i, j, k), fixed in space; h is Settings::remeshSpacing or, when that is 0, the spacing whose
// cell holds one vorton's volume, cbrt(mean 4/3 pi r^3). Every new vorton has radius h (3/4pi)^(1/3), so
// V = h^3 and omega_n = alpha_n / h^3. Heat above ambient, fuel and flame mass are remeshed the same way
// (conserved), the velocity (for the VortonVelocities span) and the ages as weighted means.
//
// Population control: in each channel the weakest nodes whose magnitudes sum to at most
// Settings::remeshThreshold of the channel's total are dropped (sorted by magnitude, ties by lattice
// key). A fraction of the total, not of the peak, keeps the rule independent of how peaked the flow is:
// a threshold relative to the current peak either lets the population run away or throws the flow away
// (../shared/notes/long-runs.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/particle_sets.h"
#include "velocity/velocity_stage.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Scratch of the remesh, kept across remeshes (no allocation in steady state), and the replacement
/// population it builds (VortonSet::MakeReplacement / Replace).
struct RemeshScratch {
    struct Keyed {
        std::uint64_t key;
        std::uint32_t id;
        bool operator<(const Keyed& o) const { return key < o.key || (key == o.key && id < o.id); }
    };
    struct NodeSum {
        double a[3] = {0, 0, 0};                    ///< alpha = omega V
        double heat = 0, fuel = 0, flame = 0;       ///< (T - T0) V, Y_f V, Y_l V
        double w = 0, vel[3] = {0, 0, 0}, age = 0;  ///< |W|-weighted means
        double wLife = 0, life = 0;                 ///< over mortal vortons only
    };
    std::vector<std::int64_t> base;   ///< Per vorton and axis: first lattice node of its support.
    std::vector<float> weights;       ///< Per vorton: 4 M4' weights per axis, then its volume.
    std::vector<Keyed> sorted;        ///< Vortons by support cell.
    std::vector<std::uint64_t> cellKey, nodeKey;
    std::vector<std::uint32_t> cellStart, order, index;
    struct Ranked {
        double value;
        std::uint32_t id;
        bool operator<(const Ranked& o) const { return value < o.value || (value == o.value && id < o.id); }
    };
    std::vector<Ranked> ranked;
    std::vector<NodeSum> sums;
    std::vector<std::uint8_t> keep;
    std::vector<std::array<double, 3>> filtered;
    std::vector<float> strain;        ///< |S| per lattice node (the SFS model, remesh_sfs.h).
    VortonSet next;                   ///< The population being built.
};

/// Result of one remesh (for tests and the demo's stats).
struct RemeshReport {
    bool ran = false;
    float spacing = 0.0f;             ///< h (m).
    std::size_t before = 0;           ///< Vortons before.
    std::size_t nodes = 0;            ///< Lattice nodes touched.
    std::size_t after = 0;            ///< Vortons after (nodes kept).
    std::size_t skipped = 0;          ///< Vortons left as they were (beyond the addressable lattice).
};

/// Runs the remesh when step (the index of the step being completed, from 0) calls for it: every
/// remeshInterval steps. Returns what it did.
/// vc (may be null): the step's velocity context, whose node Jacobian gives the SFS model its strain; dt:
/// the step (the SFS model acts over remeshInterval steps of it).
RemeshReport RemeshIfDue(const Settings& settings, std::uint64_t step, float dt, VelocityContext* vc,
                         VortonSet& vortons, RemeshScratch& scratch);

/// Runs the remesh now (tests).
RemeshReport Remesh(const Settings& settings, VortonSet& vortons, RemeshScratch& scratch, float sfsTime = 0.0f,
                    VelocityContext* vc = nullptr);

/// M4' (exposed for tests).
float M4Prime(float t);

}  // namespace vorton::detail
