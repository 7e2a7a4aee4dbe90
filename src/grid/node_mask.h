// SPDX-License-Identifier: MIT
// Which nodes of the per-step grid the particles read (issue 16): the trilinear stencils of the points
// that sample the node velocity (uniform_grid.h, StencilAt / InterpolateRange), and for the points that
// also read the node Jacobian (InterpolateJacobian of NodeJacobian), every node those stencil nodes'
// central (or one-sided) differences use. A method that evaluates the velocity node by node (the
// treecode) evaluates only these nodes; each gets exactly the value it would get in a full evaluation, so
// every reader sees the same bits.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/arrays.h"
#include "grid/uniform_grid.h"

namespace vorton::detail {

class NodeMask {
public:
    /// Starts a new mask over g (no cell marked). Keeps its buffers across steps.
    void Reset(const UniformGrid& g);
    /// Marks the cells of the stencils of the points p (parallel, fixed chunks). A point outside the grid
    /// marks the boundary cell its clamped stencil names (harmless: outside points are evaluated directly).
    /// With `jacobian`, the points also read the node Jacobian there.
    void Mark(const Vec3Array& p, bool jacobian);
    /// need[n] = 1 for every node some marked point reads (directly, or through a Jacobian difference),
    /// 0 for the others; need is resized to the node count. Parallel over z layers of nodes (gather).
    void Finish(std::vector<std::uint8_t>* need);

private:
    UniformGrid mGrid;
    int mCells[3] = {1, 1, 1};  ///< Stencil base cells per axis: nodes - 1, 1 on a collapsed axis.
    std::size_t mCellCount = 0, mCapacity = 0;
    /// Per cell: bit 0 sampled, bit 1 sampled with the Jacobian. Relaxed atomic stores from the parallel
    /// marking: the result is the union of the marks whatever the order, so it does not depend on threads.
    std::unique_ptr<std::atomic<std::uint8_t>[]> mCellFlags;
    std::vector<std::uint8_t> mStencilBits;  ///< Per node: OR of the flags of the cells whose stencil holds it.
    std::vector<std::uint8_t> mScratch[2];   ///< The separable passes of Finish.
};

}  // namespace vorton::detail
