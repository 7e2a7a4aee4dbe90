// SPDX-License-Identifier: MIT
// Nodes the particles read (node_mask.h). The stencil of a point is the cell named by StencilNode on each
// axis (the lower corner, clamped to [0, nodes - 2]) and that cell's 8 corners; NodeJacobian at node c
// differences c - e_b and c + e_b (clamped to the grid) on every non-collapsed axis b.
#include "grid/node_mask.h"

#include <algorithm>

#include "core/parallel.h"

namespace vorton::detail {

void NodeMask::Reset(const UniformGrid& g) {
    mGrid = g;
    mCellCount = 1;
    for (int a = 0; a < 3; ++a) {
        mCells[a] = g.Collapsed(a) ? 1 : g.nodes[a] - 1;
        mCellCount *= std::size_t(mCells[a]);
    }
    if (mCellCount > mCapacity) {
        mCapacity = mCellCount + mCellCount / 4;
        mCellFlags.reset(new std::atomic<std::uint8_t>[mCapacity]);
    }
    ParallelChunks(mCellCount, 1 << 16, [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c) mCellFlags[c].store(0, std::memory_order_relaxed);
    });
}

void NodeMask::Mark(const Vec3Array& p, bool jacobian) {
    const UniformGrid& g = mGrid;
    const std::uint8_t bit = jacobian ? 3 : 1;
    const std::size_t stride[3] = {1, std::size_t(mCells[0]), std::size_t(mCells[0]) * std::size_t(mCells[1])};
    const std::vector<float>* coord[3] = {&p.x, &p.y, &p.z};
    ParallelChunks(p.size(), 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            std::size_t cell = 0;
            for (int a = 0; a < 3; ++a) {
                if (g.Collapsed(a)) continue;
                // Exactly StencilAt's lower node (a NaN coordinate gives node 0, as there).
                const float t = ((*coord[a])[i] - g.min[a]) / g.cell[a];
                cell += std::size_t(StencilNode(t, float(g.nodes[a] - 2))) * stride[a];
            }
            // Read first: a cell already marked (most, in a dense region) costs no atomic read-modify-write.
            std::atomic<std::uint8_t>& f = mCellFlags[cell];
            if ((f.load(std::memory_order_relaxed) & bit) != bit) f.fetch_or(bit, std::memory_order_relaxed);
        }
    });
}

void NodeMask::Finish(std::vector<std::uint8_t>* need) {
    const UniformGrid& g = mGrid;
    const int n0 = g.nodes[0], n1 = g.nodes[1], n2 = g.nodes[2];
    const std::size_t nodes = g.NodeCount();
    mStencilBits.resize(nodes);
    need->resize(nodes);
    // Cells whose stencil holds node index i on an axis: i - 1 and i, those in [0, cells).
    auto cellRange = [&](int a, int i, int* lo, int* hi) {
        *lo = std::max(i - 1, 0);
        *hi = std::min(i, mCells[a] - 1);
    };
    // 1. Per node, the OR of the flags of the (up to 8) cells around it.
    ParallelChunks(std::size_t(n2), 1, [&](std::size_t kb, std::size_t ke) {
        for (int k = int(kb); k < int(ke); ++k) {
            int k0, k1, j0, j1, i0, i1;
            cellRange(2, k, &k0, &k1);
            for (int j = 0; j < n1; ++j) {
                cellRange(1, j, &j0, &j1);
                for (int i = 0; i < n0; ++i) {
                    cellRange(0, i, &i0, &i1);
                    std::uint8_t bits = 0;
                    for (int ck = k0; ck <= k1; ++ck)
                        for (int cj = j0; cj <= j1; ++cj)
                            for (int ci = i0; ci <= i1; ++ci)
                                bits |= mCellFlags[std::size_t(ci) + std::size_t(mCells[0]) * (std::size_t(cj) + std::size_t(mCells[1]) * std::size_t(ck))]
                                            .load(std::memory_order_relaxed);
                    mStencilBits[g.Index(i, j, k)] = bits;
                }
            }
        }
    });
    // 2. A node is read when it is a stencil node, or a Jacobian stencil node's neighbour on some axis.
    const std::size_t step[3] = {1, std::size_t(n0), std::size_t(n0) * std::size_t(n1)};
    ParallelChunks(std::size_t(n2), 1, [&](std::size_t kb, std::size_t ke) {
        for (int k = int(kb); k < int(ke); ++k)
            for (int j = 0; j < n1; ++j)
                for (int i = 0; i < n0; ++i) {
                    const std::size_t c = g.Index(i, j, k);
                    std::uint8_t read = mStencilBits[c] != 0;
                    const int idx[3] = {i, j, k};
                    for (int b = 0; b < 3 && !read; ++b) {
                        if (idx[b] > 0 && (mStencilBits[c - step[b]] & 2)) read = 1;
                        if (idx[b] + 1 < g.nodes[b] && (mStencilBits[c + step[b]] & 2)) read = 1;
                    }
                    (*need)[c] = read;
                }
    });
}

}  // namespace vorton::detail
