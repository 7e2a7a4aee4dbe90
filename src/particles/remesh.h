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
// Population control: in each channel a node below Settings::remeshThreshold of the typical node value
// (Sum m^2 / Sum m) is dropped unless the dropped nodes would then sum to more than remeshDropFraction of
// the channel's total (sorted by magnitude, ties by lattice key). Fractions of the typical value and of
// the total, not of the peak, keep the rule independent of how peaked the flow is: a threshold relative
// to the current peak either lets the population run away or throws the flow away
// (../shared/notes/long-runs.md).
//
// Growth cap (Settings::remeshGrowth = g): a remesh may leave at most B + g E vortons: B = g N at the first
// remesh (N the vortons found), raised by g n when AddVortons adds n; E = Sum over vorton emitters of
// rate x duty x min(maxAge, t) (t the simulated time; t alone for immortal vortons), the population the
// emitters would keep alive without remeshing. Never raised by a remesh itself. When the lattice would keep
// more, its spacing grows by cbrt(kept / allowed) and the remesh is redone (at most twice; then the
// weakest nodes go); the coarser spacing is kept as a floor for later remeshes (RemeshState::spacing). A flow that spreads (a mixing layer, a plume, a turbulent
// cloud) so keeps its vorton count and cost, and loses resolution instead: the lattice, the cores and the
// SFS filter width coarsen together, as in an LES whose grid follows a fixed budget. Moments 0-2 stay
// conserved at every spacing; only dropping would lose circulation.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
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
    std::vector<std::array<double, 3>> filtered, filteredScalars;
    std::vector<std::array<double, 6>> small, smallPass;  ///< Small-scale part of the SFS model (vms).
    std::vector<float> strain;        ///< |S| per lattice node (the SFS model, remesh_sfs.h).
    std::vector<std::uint8_t> outside;  ///< Per vorton: 1 = left out of the lattice (an outlier), or empty.
    VortonSet next;                   ///< The population being built.

    /// The lattice box of the current remesh: node (i, j, k) has key ((k - lo_z) span_y + j - lo_y) span_x
    /// + i - lo_x.
    std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    std::uint64_t span[3] = {1, 1, 1};
    std::uint64_t Key(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return (std::uint64_t(k - lo[2]) * span[1] + std::uint64_t(j - lo[1])) * span[0] + std::uint64_t(i - lo[0]);
    }
    struct Node {
        std::int64_t i, j, k;
    };
    Node NodeOf(std::uint64_t key) const {
        return Node{std::int64_t(key % span[0]) + lo[0], std::int64_t((key / span[0]) % span[1]) + lo[1],
                    std::int64_t(key / (span[0] * span[1])) + lo[2]};
    }
    /// Per axis: every vorton of this remesh at one coordinate, flatAt (a planar sheet; the lattice is 2-D).
    bool flat[3] = {false, false, false};
    float flatAt[3] = {0.0f, 0.0f, 0.0f};
    /// Position of a node: (i h, j h, k h), the sheet's coordinate on a flat axis.
    Vec3 NodePosition(const Node& n, float h) const {
        return {flat[0] ? flatAt[0] : float(n.i) * h, flat[1] ? flatAt[1] : float(n.j) * h,
                flat[2] ? flatAt[2] : float(n.k) * h};
    }
    /// Key -> index of the lattice node (nodeKey) or support cell (cellKey), -1 when absent: a dense
    /// table over the box when the box is small (the common case: O(1) lookups), a binary search otherwise.
    bool dense = false;
    std::vector<std::int32_t> nodeAt, cellAt;
    std::int64_t NodeIndex(std::uint64_t key) const { return Find(nodeAt, nodeKey, key); }
    std::int64_t CellIndex(std::uint64_t key) const { return Find(cellAt, cellKey, key); }

private:
    std::int64_t Find(const std::vector<std::int32_t>& table, const std::vector<std::uint64_t>& keys,
                      std::uint64_t key) const {
        if (dense) return table[key];
        const auto it = std::lower_bound(keys.begin(), keys.end(), key);
        return it != keys.end() && *it == key ? std::int64_t(it - keys.begin()) : -1;
    }
};

/// State of the growth cap (Settings::remeshGrowth), part of the simulation's state (saved by the snapshot).
struct RemeshState {
    /// g times the vortons of the first remesh, plus g times those AddVortons brought since; 0 = not yet set.
    std::uint64_t budget = 0;
    /// The spacing the cap coarsened the lattice to (0 = never): later remeshes use at least this spacing,
    /// so a coarsened lattice stays coarse while an emitter adds small vortons (no refine-coarsen cycle).
    double spacing = 0.0;
};

/// Result of one remesh (for tests and the demo's stats).
struct RemeshReport {
    bool ran = false;
    float spacing = 0.0f;             ///< h (m).
    std::size_t before = 0;           ///< Vortons before.
    std::size_t nodes = 0;            ///< Lattice nodes touched.
    std::size_t after = 0;            ///< Vortons after (nodes kept).
    std::size_t skipped = 0;          ///< Vortons left as they were (beyond the addressable lattice).
    std::size_t solid = 0;            ///< Lattice nodes dropped because they lie inside a body.
    int coarsened = 0;                ///< Times the lattice was coarsened by the growth cap (remeshGrowth).
};

/// Runs the remesh when step (the index of the step being completed, from 0) calls for it: every
/// remeshInterval steps. Returns what it did.
/// vc (may be null): the step's velocity context, whose node Jacobian gives the SFS model its strain; dt:
/// the step (the SFS model acts over remeshInterval steps of it).
/// state: the growth cap's state (may be null: no cap); emitted: E above, the emitters' natural population.
/// solid (may be null): true for a point inside a rigid body; no new vorton is placed there (a lattice node
/// inside a body is dropped with its strength: the body stage would otherwise push a layer of them out
/// through the surface every remesh, and its impulse with them).
using SolidTest = std::function<bool(const Vec3&)>;
RemeshReport RemeshIfDue(const Settings& settings, std::uint64_t step, float dt, VelocityContext* vc,
                         VortonSet& vortons, RemeshScratch& scratch, RemeshState* state, double emitted,
                         const SolidTest* solid = nullptr);

/// Runs the remesh now (tests). state (may be null: no growth cap), emitted, solid: as for RemeshIfDue.
RemeshReport Remesh(const Settings& settings, VortonSet& vortons, RemeshScratch& scratch, float sfsTime = 0.0f,
                    VelocityContext* vc = nullptr, RemeshState* state = nullptr, double emitted = 0.0,
                    const SolidTest* solid = nullptr);

/// M4' (exposed for tests).
float M4Prime(float t);

}  // namespace vorton::detail
