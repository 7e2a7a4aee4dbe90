// SPDX-License-Identifier: MIT
// Nodes the particles read (node_mask.h). The stencil of a point is the cell named by StencilNode on each
// axis (the lower corner, clamped to [0, nodes - 2]) and that cell's 8 corners; NodeJacobian at node c
// differences c - e_b and c + e_b (clamped to the grid) on every non-collapsed axis b.
#include "grid/node_mask.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "core/parallel.h"
#include "core/simd.h"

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

namespace {

constexpr std::size_t kMarkChunk = 4096;

struct CellAxis {
    float min, cell, top;
    std::uint32_t stride;
    bool collapsed;
};

// Stencil cell index of n <= kMarkChunk points: exactly StencilAt's lower node per axis (a NaN coordinate gives
// node 0, as there), axis by axis over arrays so that the divisions vectorise.
VORTON_SIMD_CLONES void StencilCells(const float* px, const float* py, const float* pz, std::size_t n,
                                     const CellAxis* axes, std::uint32_t* __restrict cell) {
    for (std::size_t i = 0; i < n; ++i) cell[i] = 0;
    const float* p[3] = {px, py, pz};
    for (int a = 0; a < 3; ++a) {
        const CellAxis ax = axes[a];
        if (ax.collapsed) continue;
        const float* __restrict q = p[a];
        for (std::size_t i = 0; i < n; ++i)
            cell[i] += std::uint32_t(StencilNode((q[i] - ax.min) / ax.cell, ax.top)) * ax.stride;
    }
}

}  // namespace

void NodeMask::Mark(const Vec3Array& p, bool jacobian) {
    const UniformGrid& g = mGrid;
    const std::uint8_t bit = jacobian ? 3 : 1;
    if (mCellCount > std::size_t(UINT32_MAX)) throw std::length_error("NodeMask: more than 2^32 cells");
    CellAxis axes[3];
    std::uint32_t stride = 1;
    for (int a = 0; a < 3; ++a) {
        axes[a] = {g.min[a], g.cell[a], float(g.nodes[a] - 2), stride, g.Collapsed(a)};
        stride *= std::uint32_t(mCells[a]);
    }
    ParallelChunks(p.size(), kMarkChunk, [&](std::size_t b, std::size_t e) {
        std::uint32_t cell[kMarkChunk];
        StencilCells(p.x.data() + b, p.y.data() + b, p.z.data() + b, e - b, axes, cell);
        for (std::size_t i = 0; i < e - b; ++i) {
            // Read first: a cell already marked (most, in a dense region) costs no atomic read-modify-write.
            std::atomic<std::uint8_t>& f = mCellFlags[cell[i]];
            if ((f.load(std::memory_order_relaxed) & bit) != bit) f.fetch_or(bit, std::memory_order_relaxed);
        }
    });
}

void NodeMask::Finish(std::vector<std::uint8_t>* need) {
    const UniformGrid& g = mGrid;
    const int n0 = g.nodes[0], n1 = g.nodes[1], n2 = g.nodes[2];
    const int c0 = mCells[0], c1 = mCells[1], c2 = mCells[2];
    const std::size_t nodes = g.NodeCount();
    // 1. Per node, the OR of the flags of the (up to 8) cells around it: cells i - 1 and i on each axis, those
    // in [0, cells). Separable: along x (nodes x, cells y z), then y, then z; plain bytes, contiguous rows.
    std::vector<std::uint8_t>& cx = mScratch[0];
    cx.resize(mCellCount);
    ParallelChunks(mCellCount, 1 << 14, [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c) cx[c] = mCellFlags[c].load(std::memory_order_relaxed);
    });
    std::vector<std::uint8_t>& nx = mScratch[1];
    nx.resize(std::size_t(n0) * std::size_t(c1) * std::size_t(c2));
    ParallelChunks(std::size_t(c1) * std::size_t(c2), 64, [&](std::size_t b, std::size_t e) {
        for (std::size_t r = b; r < e; ++r) {
            const std::uint8_t* in = &cx[r * std::size_t(c0)];
            std::uint8_t* out = &nx[r * std::size_t(n0)];
            for (int i = 0; i < n0; ++i) out[i] = std::uint8_t((i > 0 ? in[i - 1] : 0) | (i < c0 ? in[i] : 0));
        }
    });
    std::vector<std::uint8_t>& ny = mScratch[0];
    ny.resize(std::size_t(n0) * std::size_t(n1) * std::size_t(c2));
    ParallelChunks(std::size_t(c2), 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k)
            for (int j = 0; j < n1; ++j) {
                const std::uint8_t* lo = j > 0 ? &nx[std::size_t(n0) * (std::size_t(j - 1) + std::size_t(c1) * k)] : nullptr;
                const std::uint8_t* hi = j < c1 ? &nx[std::size_t(n0) * (std::size_t(j) + std::size_t(c1) * k)] : nullptr;
                std::uint8_t* out = &ny[std::size_t(n0) * (std::size_t(j) + std::size_t(n1) * k)];
                for (int i = 0; i < n0; ++i) out[i] = std::uint8_t((lo ? lo[i] : 0) | (hi ? hi[i] : 0));
            }
    });
    mStencilBits.resize(nodes);
    const std::size_t layer = std::size_t(n0) * std::size_t(n1);
    ParallelChunks(std::size_t(n2), 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
            const std::uint8_t* lo = k > 0 ? &ny[layer * (k - 1)] : nullptr;
            const std::uint8_t* hi = k < std::size_t(c2) ? &ny[layer * k] : nullptr;
            std::uint8_t* out = &mStencilBits[layer * k];
            for (std::size_t i = 0; i < layer; ++i) out[i] = std::uint8_t((lo ? lo[i] : 0) | (hi ? hi[i] : 0));
        }
    });
    // 2. A node is read when it is a stencil node, or a Jacobian stencil node's neighbour on some axis.
    need->resize(nodes);
    const std::uint8_t* sb = mStencilBits.data();
    ParallelChunks(std::size_t(n2), 1, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k)
            for (int j = 0; j < n1; ++j) {
                const std::size_t row = std::size_t(n0) * (std::size_t(j) + std::size_t(n1) * k);
                const std::uint8_t* s = sb + row;
                // Rows above and below on y and z (the row itself where there is none: it adds nothing new).
                const std::uint8_t* ym = j > 0 ? s - n0 : s;
                const std::uint8_t* yp = j + 1 < n1 ? s + n0 : s;
                const std::uint8_t* zm = k > 0 ? s - layer : s;
                const std::uint8_t* zp = k + 1 < std::size_t(n2) ? s + layer : s;
                std::uint8_t* out = need->data() + row;
                for (int i = 0; i < n0; ++i) {
                    const std::uint8_t xm = i > 0 ? s[i - 1] : 0, xp = i + 1 < n0 ? s[i + 1] : 0;
                    const std::uint8_t jac = std::uint8_t((xm | xp | ym[i] | yp[i] | zm[i] | zp[i]) & 2);
                    out[i] = std::uint8_t((s[i] | jac) != 0);
                }
            }
    });
}

}  // namespace vorton::detail
