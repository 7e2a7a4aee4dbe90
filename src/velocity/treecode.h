// SPDX-License-Identifier: MIT
// Treecode (SPEC §3): a pyramid of grids, each layer half the previous down to one cell; each cell holds a
// supervorton (|omega|-weighted centroid, summed strength). Query with an opening criterion
// (cell size / distance < theta uses the cell whole), leaves as supervortons or original vortons.
#pragma once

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
/// Velocity at targets (overwrites u), parallel over fixed chunks of targets.
void TreeVelocity(const TreeCode& tree, const SourceSet& src, float theta, const Vec3Array& targets, Vec3Array* u);

}  // namespace vorton::detail
