// SPDX-License-Identifier: MIT
// Treecode (SPEC §3): a pyramid of grids, each layer half the previous down to one cell; each cell holds a
// supervorton (|omega|-weighted centroid, summed strength). Query with an opening criterion
// (cell size / distance < theta uses the cell whole), leaves as supervortons or original vortons.
//
// theta = 0 is exact: no cell is ever used whole, so every leaf is opened down to its original vortons,
// whatever the leaf mode (the result equals direct summation up to float round-off of the sum order).
#pragma once

#include <cstdint>
#include <memory>

#include "grid/uniform_grid.h"
#include "velocity/kernel.h"
#include "vorton/settings.h"

namespace vorton::detail {

class TreeCode;  // Private to treecode.cpp; persistent buffers reused across steps.

struct TreeCodeDeleter {
    void operator()(TreeCode* t) const;
};
using TreeCodePtr = std::unique_ptr<TreeCode, TreeCodeDeleter>;
TreeCodePtr CreateTreeCode();

/// Rebuilds the pyramid for `src` (deterministically) over the leaf grid `grid`.
void BuildTree(TreeCode& tree, const SourceSet& src, const UniformGrid& grid, LeafMode leaf);
/// Velocity at targets (overwrites u), parallel over fixed chunks of targets. `src` must be the set the
/// tree was built from. Not reentrant on the same tree (it reuses the tree's scratch buffers).
/// need (optional, one flag per target): only the targets with need[t] != 0 are evaluated, the others
/// get 0; each evaluated target gets exactly the bits of an evaluation without the mask (the targets are
/// grouped and each group's interaction list chosen as if every target were evaluated).
/// nodesOf (optional): the targets are the nodes of that grid in index order (UniformGrid::NodePositions),
/// which lets their leaf keys come from one table per axis (the same keys).
void TreeVelocity(const TreeCode& tree, const SourceSet& src, float theta, const Vec3Array& targets, Vec3Array* u,
                  const std::uint8_t* need = nullptr, const UniformGrid* nodesOf = nullptr);

/// Counters of the last TreeVelocity call (for the benchmark and tests; never influence results).
struct TreeStats {
    std::size_t nodes = 0;            ///< Non-empty cells over all layers.
    int layers = 0;                   ///< Layers of the pyramid (leaf layer .. single root cell).
    std::size_t blocks = 0;           ///< Target blocks walked.
    std::uint64_t monopoles = 0;      ///< Sum over blocks of monopole-list lengths (supervortons + vortons).
    std::uint64_t dipoles = 0;        ///< Sum over blocks of dipole-corrected supervortons.
    std::uint64_t originals = 0;      ///< Of monopoles: original vortons.
};
TreeStats GetTreeStats(const TreeCode& tree);

/// Far-field correction of accepted cells: the dipole term of the multipole expansion about the centroid.
/// Off by default: on the ring it cut the error at theta 0.5 only from 0.9 % to 0.7 % for 1.7x the time,
/// while theta 0.3 without it reaches 0.4 % at the same cost. Takes effect at the next BuildTree.
void SetTreeDipole(TreeCode& tree, bool enabled);

}  // namespace vorton::detail
