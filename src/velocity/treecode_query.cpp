// SPDX-License-Identifier: MIT
// Treecode query (SPEC §3): velocity at targets from the pyramid built in treecode.cpp.
//
// Targets are sorted by the Morton key of their leaf cell and cut into compact blocks of at most kBlock
// targets (equal runs of a cell of that target pyramid). For each block the tree is walked from the root;
// a cell is used whole when
//   size < theta * d  and  bmax < d,
// where size is the longest side of the box of the cell's sources, bmax the radius of that box about the
// centroid c and d the distance from c to the box of the block's targets (<= the distance to each target,
// so every target sees at least the per-target criterion size / |x - c| < theta). Otherwise the cell is
// opened. A leaf that is not accepted gives its supervorton (LeafMode::Super, the reference; the seed
// explains that this near-field self-influence is what keeps tree-vortons jerky) or its original vortons
// (LeafMode::Original). A cell holding a single source is that source exactly and is taken as is.
// theta = 0: nothing is used whole, and the leaves give their original vortons in either leaf mode, so the
// result is direct summation in another order (float round-off only).
//
// The accepted cells and original vortons of a block are gathered into small lists and summed by
// vectorised kernels (16 targets per SIMD block, target_clones AVX-512/AVX2/default, no FMA contraction);
// each lane sums the list in walk order, which depends only on the block, so the bits never depend on the
// thread count or the ISA. The monopole kernel has exactly the operation order of the direct kernel.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <oneapi/tbb/task_arena.h>

#include "core/parallel.h"
#include "core/simd.h"
#include "velocity/kernel.h"
#include "velocity/treecode_internal.h"

namespace vorton::detail {

namespace {

constexpr std::size_t kBlock = 128;      // Targets per block (a multiple of the 16 SIMD lanes); measured best
                                         // of 32..256 on the ring (walk cost vs list length).
static_assert(kBlock <= 256, "block lanes are indexed by std::uint8_t");
constexpr std::uint32_t kDirectMax = 8;  // Original leaves: cells with this few sources are not opened.
constexpr int kLanes = kKernelLanes;

// 16 targets against a list of sources (supervortons or vortons): the direct kernel of SPEC §3.
VORTON_SIMD_CLONES void MonoBlock16(
    const TreeSource* __restrict L, std::size_t count, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
    Lanes16 acc;
    acc.Load(ox, oy, oz);
    for (std::size_t j = 0; j < count; ++j)
        AddSource16(px, py, pz, L[j].x, L[j].y, L[j].z, L[j].ax, L[j].ay, L[j].az, L[j].rho2, L[j].inv, acc);
    acc.Store(ox, oy, oz);
}

// 16 targets against dipole-corrected supervortons:
//   u += k1 (A x s - w) + k3 (D s) x s,   k1 = 1/|s|^3 (1/rho^3 inside the core), k3 = 3/|s|^5 (0 inside).
VORTON_SIMD_CLONES void DipoleBlock16(
    const TreeDipole* __restrict L, std::size_t count, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
    Lanes16 acc;
    acc.Load(ox, oy, oz);
    for (std::size_t j = 0; j < count; ++j) {
        const TreeDipole& c = L[j];
        const float cx = c.cx, cy = c.cy, cz = c.cz, ax = c.ax, ay = c.ay, az = c.az;
        const float wx = c.wx, wy = c.wy, wz = c.wz, rho2 = c.rho2, inv = c.inv;
        const float dxx = c.d[0], dxy = c.d[1], dxz = c.d[2], dyx = c.d[3], dyy = c.d[4], dyz = c.d[5];
        const float dzx = c.d[6], dzy = c.d[7], dzz = c.d[8];
        for (int k = 0; k < kLanes; ++k) {
            const float sx = px[k] - cx, sy = py[k] - cy, sz = pz[k] - cz;
            const float r2 = sx * sx + sy * sy + sz * sz;
            const float far = 1.0f / (r2 * std::sqrt(r2));
            const bool in = r2 < rho2;
            const float k1 = in ? inv : far;
            const float k3 = in ? 0.0f : 3.0f * far / r2;
            const float qx = dxx * sx + dxy * sy + dxz * sz;
            const float qy = dyx * sx + dyy * sy + dyz * sz;
            const float qz = dzx * sx + dzy * sy + dzz * sz;
            acc.x[k] += (ay * sz - az * sy - wx) * k1 + (qy * sz - qz * sy) * k3;
            acc.y[k] += (az * sx - ax * sz - wy) * k1 + (qz * sx - qx * sz) * k3;
            acc.z[k] += (ax * sy - ay * sx - wz) * k1 + (qx * sy - qy * sx) * k3;
        }
    }
    acc.Store(ox, oy, oz);
}

}  // namespace

void TreeCode::WalkBlock(TreeScratch& s, const float* px, const float* py, const float* pz, std::size_t m,
                         float theta2, bool original) const {
    // Box of the block's targets.
    float lo[3] = {px[0], py[0], pz[0]}, hi[3] = {px[0], py[0], pz[0]};
    for (std::size_t k = 1; k < m; ++k) {
        lo[0] = std::min(lo[0], px[k]);
        hi[0] = std::max(hi[0], px[k]);
        lo[1] = std::min(lo[1], py[k]);
        hi[1] = std::max(hi[1], py[k]);
        lo[2] = std::min(lo[2], pz[k]);
        hi[2] = std::max(hi[2], pz[k]);
    }
    std::vector<TreeSource>& L = s.mono;
    std::vector<TreeDipole>& D = s.dip;
    D.clear();
    if (!dipole && !original) {
        WalkSuper(s, lo, hi, theta2);
        return;
    }
    L.clear();
    std::size_t originals = 0;
    auto pushSources = [&](std::uint32_t b, std::uint32_t count) {
        L.insert(L.end(), sorted.begin() + b, sorted.begin() + b + count);
        originals += count;
    };
    // Decides one cell: used whole, given as its sources, or opened (pushed on the stack).
    auto visit = [&](std::uint32_t g) {
        const TreeNode& c = nodes[g];
        const std::uint32_t count = c.Count();
        if (count == 1) {  // one source: the cell is that source exactly
            L.push_back(payload[g]);
            return;
        }
        const float e0 = std::max(std::max(lo[0] - c.cx, c.cx - hi[0]), 0.0f);
        const float e1 = std::max(std::max(lo[1] - c.cy, c.cy - hi[1]), 0.0f);
        const float e2 = std::max(std::max(lo[2] - c.cz, c.cz - hi[2]), 0.0f);
        const float d2 = e0 * e0 + e1 * e1 + e2 * e2;
        if (c.size2 < theta2 * d2 && c.bmax2 < d2) {
            if (dipole)
                D.push_back(dipoles[g]);
            else
                L.push_back(payload[g]);
        } else if (c.Kids() == 0) {
            if (original)
                pushSources(c.sbeg, count);
            else
                L.push_back(payload[g]);
        } else if (original && count <= kDirectMax) {
            pushSources(c.sbeg, count);
        } else {
            __builtin_prefetch(&nodes[c.first]);  // the children are read when this cell is popped
            s.stack.push_back(g);
        }
    };
    s.stack.clear();
    if (!nodes.empty()) visit(0);  // no nodes: every source is an outlier (summed below)
    while (!s.stack.empty()) {
        const TreeNode& c = nodes[s.stack.back()];
        s.stack.pop_back();
        for (std::uint32_t ch = c.first, end = c.first + c.Kids(); ch < end; ++ch) visit(ch);
    }
    // Outliers of the grid fit: always summed directly.
    if (inside < sorted.size()) pushSources(std::uint32_t(inside), std::uint32_t(sorted.size() - inside));
    s.monoCount = L.size();
    s.statMono += L.size();
    s.statDip += D.size();
    s.statOrig += originals;
}

// The acceptance test of cells g .. g + 7 into acc[k] (lanes beyond the cells read padding): the scalar
// test lane by lane over the field arrays, which the compiler vectorises (same operations, same decisions).
void TreeCode::Accepted8(std::uint32_t g, const float lo[3], const float hi[3], float theta2,
                         std::int32_t* __restrict acc) const {
    const float* __restrict cx = geometry[0].data() + g;
    const float* __restrict cy = geometry[1].data() + g;
    const float* __restrict cz = geometry[2].data() + g;
    const float* __restrict size2 = geometry[3].data() + g;
    const float* __restrict bmax2 = geometry[4].data() + g;
    for (int k = 0; k < 8; ++k) {
        const float e0 = std::max(std::max(lo[0] - cx[k], cx[k] - hi[0]), 0.0f);
        const float e1 = std::max(std::max(lo[1] - cy[k], cy[k] - hi[1]), 0.0f);
        const float e2 = std::max(std::max(lo[2] - cz[k], cz[k] - hi[2]), 0.0f);
        const float d2 = e0 * e0 + e1 * e1 + e2 * e2;
        acc[k] = std::int32_t(size2[k] < theta2 * d2) & std::int32_t(bmax2[k] < d2);
    }
}

// The reference configuration (supervorton leaves, no dipole terms): every cell visited is either taken as
// its supervorton (one source, accepted, or a leaf) or opened. The children of an opened cell are tested 8 at
// once (Accepted8) and each entry written unconditionally (kept or overwritten), without branches on the
// acceptance tests; the decisions and their order are those of the general walk (same lists, same bits).
// s.mono's size serves as its capacity here (never shrunk: no re-initialisation per block).
void TreeCode::WalkSuper(TreeScratch& s, const float lo[3], const float hi[3], float theta2) const {
    std::vector<TreeSource>& L = s.mono;
    std::vector<std::uint32_t>& stack = s.stack;
    std::size_t n = 0, top = 0;
    auto room = [](auto& v, std::size_t need) {  // to the reserved capacity first (no allocation)
        if (need > v.size()) v.resize(std::max(std::max(2 * v.size(), need), v.capacity()));
    };
    // Whether cell g is taken whole (one source, accepted, or a leaf) rather than opened.
    auto take = [&](std::uint32_t g) {
        const TreeNode& c = nodes[g];
        const float e0 = std::max(std::max(lo[0] - c.cx, c.cx - hi[0]), 0.0f);
        const float e1 = std::max(std::max(lo[1] - c.cy, c.cy - hi[1]), 0.0f);
        const float e2 = std::max(std::max(lo[2] - c.cz, c.cz - hi[2]), 0.0f);
        const float d2 = e0 * e0 + e1 * e1 + e2 * e2;
        return c.Count() == 1 || (c.size2 < theta2 * d2 && c.bmax2 < d2) || c.Kids() == 0;
    };
    // Appends g to the list or the stack (the slot of the other is written and not kept).
    auto place = [&](std::uint32_t g, bool whole) {
        __builtin_prefetch(&nodes[nodes[g].first]);  // read when this cell is popped (if opened)
        L[n] = payload[g];
        n += whole;
        stack[top] = g;
        top += !whole;
    };
    room(L, 1);
    room(stack, 1);
    if (!nodes.empty()) place(0, take(0));  // no nodes: every source is an outlier (summed below)
    while (top > 0) {
        const TreeNode& c = nodes[stack[--top]];
        room(L, n + 8);
        room(stack, top + 8);
        // The children (contiguous; at most 8: runs of equal key >> 3 in the layer below) tested 8 lanes at
        // once, then appended in child order.
        const std::uint32_t first = c.first, kids = c.Kids();
        std::int32_t acc[8];
        Accepted8(first, lo, hi, theta2, acc);
        for (std::uint32_t k = 0; k < kids; ++k) {
            const TreeNode& ch = nodes[first + k];
            place(first + k, (acc[k] | int(ch.Count() == 1) | int(ch.Kids() == 0)) != 0);
        }
    }
    // Outliers of the grid fit: always summed directly.
    const std::size_t outliers = sorted.size() - inside;
    room(L, n + outliers);
    std::copy(sorted.begin() + std::ptrdiff_t(inside), sorted.end(), L.begin() + std::ptrdiff_t(n));
    n += outliers;
    s.monoCount = n;
    s.statMono += n;
    s.statOrig += outliers;
}

void TreeCode::SumBlock(const TreeScratch& s, const float* px, const float* py, const float* pz, std::size_t m,
                        float* ox, float* oy, float* oz) const {
    const std::vector<TreeSource>& L = s.mono;
    const std::vector<TreeDipole>& D = s.dip;
    for (std::size_t k0 = 0; k0 < m; k0 += kLanes) {
        MonoBlock16(L.data(), s.monoCount, px + k0, py + k0, pz + k0, ox + k0, oy + k0, oz + k0);
        if (!D.empty()) DipoleBlock16(D.data(), D.size(), px + k0, py + k0, pz + k0, ox + k0, oy + k0, oz + k0);
    }
}

void TreeCode::Query(float theta, const Vec3Array& targets, const std::uint8_t* need, const UniformGrid* nodesOf,
                     Vec3Array* u) const {
    const std::size_t m = targets.size();
    u->resize(m);
    stats = TreeStats{};
    if (m == 0) return;
    if (sorted.empty()) {
        u->assign(m, 0.0f);
        return;
    }
    // 1. Sort the targets by leaf cell so that blocks are compact (targets beyond the grid sort last).
    tkey.resize(m);
    tidx.resize(m);
    if (nodesOf && nodesOf->NodeCount() == m) {
        // Grid nodes: a node's coordinate on axis a depends on its index on that axis only (NodePosition),
        // and so do Key's bits for that axis: one table per axis, combined per node.
        const UniformGrid& g = *nodesOf;
        for (int a = 0; a < 3; ++a) {
            axisKey[a].resize(std::size_t(g.nodes[a]));
            for (int i = 0; i < g.nodes[a]; ++i) {
                const int at[3] = {a == 0 ? i : 0, a == 1 ? i : 0, a == 2 ? i : 0};
                axisKey[a][std::size_t(i)] = geom.AxisKey(a, g.NodePosition(at[0], at[1], at[2])[a]);
            }
        }
        const std::size_t n0 = std::size_t(g.nodes[0]), n1 = std::size_t(g.nodes[1]);
        ParallelChunks(std::size_t(g.nodes[2]), 1, [&](std::size_t kb, std::size_t ke) {
            for (std::size_t k = kb; k < ke; ++k)
                for (std::size_t j = 0; j < n1; ++j) {
                    const std::uint64_t kz = axisKey[2][k], ky = axisKey[1][j];
                    const std::size_t row = n0 * (j + n1 * k);
                    for (std::size_t i = 0; i < n0; ++i) {
                        const std::uint64_t kx = axisKey[0][i];
                        const bool out = kx == kOutsideKey || ky == kOutsideKey || kz == kOutsideKey;
                        tkey[row + i] = out ? kOutsideKey : kx | ky | kz;
                        tidx[row + i] = std::uint32_t(row + i);
                    }
                }
        });
    } else {
        ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
            geom.Keys(targets.x.data(), targets.y.data(), targets.z.data(), b, e, tkey.data());
            for (std::size_t i = b; i < e; ++i) tidx[i] = std::uint32_t(i);
        });
    }
    RadixSortKeys(tkey, tidx, tkeyTmp, tidxTmp, thist, 3 * geom.depth);
    // 2. Blocks: for the first target not yet in a block, the smallest cell of the target pyramid whose
    // remaining targets number at least kBlock (or all that are left) is cut into equal runs of at most
    // kBlock consecutive targets, so that blocks are compact and full whatever the target density.
    blockStart.clear();
    for (std::size_t i = 0; i < m;) {
        std::size_t end = m;
        // The run of level l contains that of level l - 1, so each level's scan resumes where the previous
        // one stopped (the same runs as rescanning from i + 1, in O(kBlock) per block instead of O(kBlock
        // depth): this loop is serial).
        std::size_t e = i + 1;
        if (tkey[i] != kOutsideKey)  // beyond the grid: plain runs of the remaining targets
            for (int l = 0; l <= geom.depth; ++l) {
                const std::uint64_t k = tkey[i] >> (3 * l);
                while (e < m && e - i < kBlock && (tkey[e] >> (3 * l)) == k) ++e;
                if (e - i == kBlock) {  // this cell still holds >= kBlock targets from i: find its end
                    while (e < m && (tkey[e] >> (3 * l)) == k) ++e;
                    end = e;
                    break;
                }
                if (e == m || l == geom.depth) {
                    end = e;
                    break;
                }
            }
        const std::size_t n = end - i, parts = (n + kBlock - 1) / kBlock;
        for (std::size_t p = 0; p < parts; ++p) blockStart.push_back(std::uint32_t(i + p * n / parts));
        i = end;
    }
    blockStart.push_back(std::uint32_t(m));
    const std::size_t blocks = blockStart.size() - 1;
    const float theta2 = theta * theta;
    const bool original = leaf == LeafMode::Original || theta <= 0.0f;
    const std::size_t slots = std::size_t(std::max(tbb::this_task_arena::max_concurrency(), 1));
    if (scratch.size() < slots) scratch.resize(slots);
    for (TreeScratch& s : scratch) {
        s.statMono = s.statDip = s.statOrig = 0;
        s.mono.reserve(reserveMono);
        s.dip.reserve(reserveDip);
        s.stack.reserve(reserveStack);
    }
    // 3. Walk and sum, parallel over fixed chunks of blocks; each block writes only its own targets.
    ParallelChunks(blocks, 4, [&](std::size_t b, std::size_t e) {
        // A thread that has never joined an arena (index -1) runs a single chunk inline, alone.
        const std::size_t slot = std::size_t(std::max(tbb::this_task_arena::current_thread_index(), 0));
        if (slot >= scratch.size()) throw std::logic_error("TreeCode::Query: arena slot beyond max_concurrency");
        TreeScratch& s = scratch[slot];
        alignas(64) float px[kBlock], py[kBlock], pz[kBlock], ox[kBlock], oy[kBlock], oz[kBlock];
        std::uint8_t lane[kBlock];
        for (std::size_t blk = b; blk < e; ++blk) {
            const std::size_t t0 = blockStart[blk], cnt = blockStart[blk + 1] - t0;
            if (cnt > kBlock) throw std::logic_error("TreeCode::Query: block beyond kBlock targets");
            // The targets that are read (all without a mask), in block order; the others get 0.
            std::size_t live = 0;
            for (std::size_t k = 0; k < cnt; ++k) {
                const std::uint32_t t = tidx[t0 + k];
                if (!need || need[t]) {
                    lane[live++] = std::uint8_t(k);
                } else {
                    u->x[t] = 0.0f;
                    u->y[t] = 0.0f;
                    u->z[t] = 0.0f;
                }
            }
            if (live == 0) continue;
            for (std::size_t k = 0; k < cnt; ++k) {
                const std::uint32_t t = tidx[t0 + k];
                px[k] = targets.x[t];
                py[k] = targets.y[t];
                pz[k] = targets.z[t];
            }
            // The walk sees the box of all the block's targets, as a full evaluation does, so each live
            // target sums the same list in the same order: the same bits as without the mask.
            WalkBlock(s, px, py, pz, cnt, theta2, original);
            // Live targets packed to the front (lane[k] >= k: in place), padded to whole SIMD blocks with
            // copies of the last one (results discarded); each lane's sum depends on its own target only.
            for (std::size_t k = 0; k < kBlock; ++k) {
                const std::size_t from = k < live ? lane[k] : live - 1;
                px[k] = px[from];
                py[k] = py[from];
                pz[k] = pz[from];
                ox[k] = oy[k] = oz[k] = 0.0f;
            }
            SumBlock(s, px, py, pz, live, ox, oy, oz);
            for (std::size_t k = 0; k < live; ++k) {
                const std::uint32_t t = tidx[t0 + lane[k]];
                u->x[t] = ox[k];
                u->y[t] = oy[k];
                u->z[t] = oz[k];
            }
        }
    });
    stats.blocks = blocks;
    for (const TreeScratch& s : scratch) {
        reserveMono = std::max(reserveMono, s.mono.capacity());
        reserveDip = std::max(reserveDip, s.dip.capacity());
        reserveStack = std::max(reserveStack, s.stack.capacity());
        stats.monopoles += s.statMono;
        stats.dipoles += s.statDip;
        stats.originals += s.statOrig;
    }
}

}  // namespace vorton::detail
