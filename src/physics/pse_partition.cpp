// SPDX-License-Identifier: MIT
// Neighbour search of the PSE (pse.cpp, SPEC §5): which sources each target's exchange visits.
//
// Cells: edge = the cut-off c sigma, keys x-fastest over FitGrid's robust box (vortons outside clamped into
// the border cells: clamping only brings cells closer, so no neighbour is dropped), sorted by a stable LSD
// radix sort, so that the 3 cells i-1..i+1 of a row (j, k) are one contiguous run of slots.
//
// Clusters (BuildClusters below): the targets of a cell in compact groups of kPseLanes, each with the list
// of the sources of the cell's 9 rows within the cut-off of the group's box. The lists leave out only
// pairs whose weight is exactly 0, so the exchange gives the same bits as over all 27 cells; on the 16k
// ring the kernel evaluates 351 lane-pairs per vorton instead of 658 (87 are inside the cut-off).
#include "physics/pse_partition.h"

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "core/parallel.h"
#include "core/radix_sort.h"
#include "core/simd.h"
#include "grid/uniform_grid.h"
#include "physics/pse.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLanes = kPseLanes;

// The slots [b, e) of the 9 rows (dj, dk) of the three cells i-1..i+1 around every occupied cell (one
// contiguous key range per row; empty rows have b = e), in row order: the neighbour runs every exchange
// pass of this PSE reuses (the positions do not move between sub-steps, nor before the heat PSE).
void BuildNeighbourRuns(PsePartition* p) {
    const std::size_t cells = p->cellKey.size();
    p->rowRun.resize(18 * cells);
    const std::uint64_t* keys = p->cellKey.data();
    ParallelChunks(cells, 64, [&](std::size_t cb, std::size_t ce) {
        // The keys ascend with c, so each row's bounds only move forward: one binary search per row and
        // chunk, then a merge walk (the same slots as a binary search per cell: 0.4 -> 0.1 ms, 16k ring).
        int r = 0;
        for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj, ++r) {
                const std::int64_t off = std::int64_t(p->nx) * (dj + std::int64_t(p->ny) * dk);
                std::size_t first = 0, last = 0;
                for (std::size_t c = cb; c < ce; ++c) {
                    const std::uint64_t lo = std::uint64_t(std::int64_t(keys[c]) + off - 1);
                    const std::uint64_t hi = std::uint64_t(std::int64_t(keys[c]) + off + 1);
                    if (c == cb) {
                        first = std::size_t(std::lower_bound(keys, keys + cells, lo) - keys);
                        last = first;
                    }
                    while (first < cells && keys[first] < lo) ++first;
                    if (last < first) last = first;
                    while (last < cells && keys[last] <= hi) ++last;
                    p->rowRun[18 * c + 2 * r] = p->cellStart[first];
                    p->rowRun[18 * c + 2 * r + 1] = p->cellStart[last];
                }
            }
    });
}

// Clusters of targets. A cell of edge c sigma holds ~20 vortons; its 27-cell neighbourhood is 27 (c sigma)^3,
// of which the cut-off ball is 4/27 pi: 85 % of the pairs a cell-against-cells exchange evaluates have a
// zero weight (the 16k ring: 658 lane-pairs per vorton for 87 inside the cut-off). So the targets of a cell
// are split into compact groups of at most kLanes (k-d bisection along the longest side of their box), and
// each group gets the list of the sources of the cell's 9 rows that lie within the cut-off of the group's
// box, in the rows' order (351 lane-pairs per vorton on that ring after a few steps).
// A source left out has weight exactly 0 for every target of the group: the box distance is computed with
// the kernel's own operations and rounding is monotone, so |fl(x_p - x_q)| >= fl(box - x_q) per axis and
// the box's taper t = 1 - d^2 / cut^2 is >= the pair's. Adding a zero term never changes a float sum (an
// accumulator that starts at +0 never becomes -0), so the sums are the same bits as the exchange over all
// 27 cells (finite values). Built once per PSE, reused by every pass.
// A cell with more than kMaxCulledClusters clusters (vortons packed far denser than their radii say) shares
// one list of all its rows' sources between its clusters, which bounds the lists by
// kMaxCulledClusters (27 n + kCullPad cells) entries.
constexpr std::uint32_t kMaxCulledClusters = 8;
/// The snapshot's geometry arrays have this many extra slots, so that CullRow reads whole vectors.
constexpr std::size_t kCullPad = 16;

// Float order that is total (NaN included): a valid comparator for any input.
inline std::int32_t OrderKey(float v) {
    std::int32_t i;
    std::memcpy(&i, &v, sizeof i);
    return i < 0 ? std::int32_t(0x80000000u ^ ~std::uint32_t(i)) : i;
}

// Splits the slots [lo, hi) into groups of kLanes (all full but the last), each compact: halves along the
// longest side of the box, at a multiple of kLanes.
void SplitCluster(const PsePartition& p, std::uint32_t* lo, std::uint32_t* hi) {
    const std::size_t m = std::size_t(hi - lo);
    if (m <= std::size_t(kLanes)) return;
    const std::vector<float>* axis[3] = {&p.x, &p.y, &p.z};
    float bmin[3], bmax[3];
    for (int a = 0; a < 3; ++a) bmin[a] = bmax[a] = (*axis[a])[*lo];
    for (const std::uint32_t* s = lo; s < hi; ++s)
        for (int a = 0; a < 3; ++a) {
            bmin[a] = std::min(bmin[a], (*axis[a])[*s]);
            bmax[a] = std::max(bmax[a], (*axis[a])[*s]);
        }
    int a = 0;
    for (int b = 1; b < 3; ++b)
        if (bmax[b] - bmin[b] > bmax[a] - bmin[a]) a = b;
    const std::vector<float>& v = *axis[a];
    const std::size_t blocks = (m + kLanes - 1) / kLanes, half = (blocks / 2) * kLanes;
    // Only the split matters (and only for speed: a cluster's list leaves out zero-weight sources only, so
    // the sums do not depend on how the targets are grouped).
    std::nth_element(lo, lo + half, hi,
                     [&](std::uint32_t i, std::uint32_t j) { return OrderKey(v[i]) < OrderKey(v[j]); });
    SplitCluster(p, lo, lo + half);
    SplitCluster(p, lo + half, hi);
}

// Appends to list the slots q in [b, e) within the cut-off of the box [lo, hi] (see above), in order;
// returns how many. The distance test is branch-free (vectorised in blocks of 64); the append is too.
#if defined(__x86_64__) && defined(__GNUC__)
// The same with AVX-512 (compress of the kept slots, 16 per instruction): the same list, bit for bit (the
// same IEEE operations; vmaxps returns its second operand for a NaN, which is put second so that a NaN is
// kept as in CullRow). It stores whole vectors of 16 slots, up to 15 past the list's end (the lists are
// padded). 3.9 -> 3.2 ms for the 16k ring's PSE on one thread (the scalar append is the bottleneck).
#if !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // gcc 12: _mm512_undefined_ps inside _mm512_max_ps
#endif
__attribute__((target("avx512f"))) std::uint32_t CullRow512(const float* x, const float* y, const float* z,
                                                            std::uint32_t b, std::uint32_t e, const float* lo,
                                                            const float* hi, float invCut2, std::uint32_t* list) {
    const __m512 lx = _mm512_set1_ps(lo[0]), ly = _mm512_set1_ps(lo[1]), lz = _mm512_set1_ps(lo[2]);
    const __m512 hx = _mm512_set1_ps(hi[0]), hy = _mm512_set1_ps(hi[1]), hz = _mm512_set1_ps(hi[2]);
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.0f), ic = _mm512_set1_ps(invCut2);
    const __m512i step = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
    std::uint32_t n = 0;
    for (std::uint32_t q0 = b; q0 < e; q0 += 16) {
        const __m512 sx = _mm512_loadu_ps(x + q0), sy = _mm512_loadu_ps(y + q0), sz = _mm512_loadu_ps(z + q0);
        const __m512 dx = _mm512_add_ps(_mm512_max_ps(zero, _mm512_sub_ps(lx, sx)), _mm512_max_ps(zero, _mm512_sub_ps(sx, hx)));
        const __m512 dy = _mm512_add_ps(_mm512_max_ps(zero, _mm512_sub_ps(ly, sy)), _mm512_max_ps(zero, _mm512_sub_ps(sy, hy)));
        const __m512 dz = _mm512_add_ps(_mm512_max_ps(zero, _mm512_sub_ps(lz, sz)), _mm512_max_ps(zero, _mm512_sub_ps(sz, hz)));
        const __m512 d2 = _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)), _mm512_mul_ps(dz, dz));
        const __m512 t = _mm512_sub_ps(one, _mm512_mul_ps(d2, ic));
        __mmask16 keep = __mmask16(~_mm512_cmp_ps_mask(t, zero, _CMP_LE_OQ));
        if (e - q0 < 16) keep &= __mmask16((1u << (e - q0)) - 1u);
        const __m512i slots = _mm512_add_epi32(_mm512_set1_epi32(int(q0)), step);
        _mm512_storeu_si512(list + n, _mm512_maskz_compress_epi32(keep, slots));
        n += std::uint32_t(__builtin_popcount(keep));
    }
    return n;
}
#if !defined(__clang__)
#pragma GCC diagnostic pop
#endif
#endif

VORTON_SIMD_CLONES std::uint32_t CullRow(const float* __restrict x, const float* __restrict y,
                                         const float* __restrict z, std::uint32_t b, std::uint32_t e,
                                         const float* lo, const float* hi, float invCut2,
                                         std::uint32_t* __restrict list) {
    const float lx = lo[0], ly = lo[1], lz = lo[2], hx = hi[0], hy = hi[1], hz = hi[2];
    std::uint32_t n = 0;
    for (std::uint32_t q0 = b; q0 < e; q0 += 64) {
        const std::uint32_t m = std::min<std::uint32_t>(64, e - q0);
        const std::uint32_t mv = (m + 15) & ~15u;  // whole vectors: the snapshot is padded (kCullPad)
        std::int32_t keep[64];
        for (std::uint32_t i = 0; i < mv; ++i) {
            const float sx = x[q0 + i], sy = y[q0 + i], sz = z[q0 + i];
            // max(lo - s, 0) + max(s - hi, 0): the distance to the box along the axis (one term is 0).
            const float dx = std::max(lx - sx, 0.0f) + std::max(sx - hx, 0.0f);
            const float dy = std::max(ly - sy, 0.0f) + std::max(sy - hy, 0.0f);
            const float dz = std::max(lz - sz, 0.0f) + std::max(sz - hz, 0.0f);
            const float d2 = dx * dx + dy * dy + dz * dz;
            keep[i] = !(1.0f - d2 * invCut2 <= 0.0f);  // a NaN is kept
        }
        for (std::uint32_t i = 0; i < m; ++i) {
            list[n] = q0 + i;
            n += std::uint32_t(keep[i]);
        }
    }
    return n;
}

using CullRowFn = std::uint32_t (*)(const float*, const float*, const float*, std::uint32_t, std::uint32_t,
                                    const float*, const float*, float, std::uint32_t*);

CullRowFn PickCullRow() {
#if defined(__x86_64__) && defined(__GNUC__)
    if (__builtin_cpu_supports("avx512f")) return CullRow512;
#endif
    return CullRow;
}

void BuildClusters(PsePartition* p, float sigma) {
    static const CullRowFn cullRow = PickCullRow();
    const float cut = kPseCutoff * sigma;
    const float invCut2 = 1.0f / (cut * cut);  // as Exchange's
    const std::size_t cells = p->cellKey.size();
    auto capacity = [&](std::size_t c) {
        std::size_t total = 0;
        for (int r = 0; r < 9; ++r) total += p->rowRun[18 * c + 2 * r + 1] - p->rowRun[18 * c + 2 * r];
        return total;
    };
    p->cellCluster.resize(cells + 1);
    p->cellCluster[0] = 0;
    for (std::size_t c = 0; c < cells; ++c)
        p->cellCluster[c + 1] =
            p->cellCluster[c] + std::uint32_t((p->cellStart[c + 1] - p->cellStart[c] + kLanes - 1) / kLanes);
    const std::size_t clusters = p->cellCluster[cells];
    p->listStart.resize(clusters);
    p->listCount.resize(clusters);
    // List layout: a culled cell reserves its capacity (+ kCullPad) per cluster, a shared one once. Beyond
    // 2^32 entries (tens of millions of vortons) every cell shares (at most 27 n entries).
    std::uint32_t maxCulled = kMaxCulledClusters;
    auto layout = [&]() {
        std::size_t total = 0;
        for (std::size_t c = 0; c < cells; ++c) {
            const std::uint32_t k0 = p->cellCluster[c], k1 = p->cellCluster[c + 1];
            const std::size_t cap = capacity(c);
            const bool culled = k1 - k0 <= maxCulled;
            const std::size_t stride = cap + kCullPad;  // CullRow512 stores whole vectors past the list's end
            for (std::uint32_t k = k0; k < k1; ++k) {
                p->listStart[k] = std::uint32_t(total + (culled ? (k - k0) * stride : 0));
                p->listCount[k] = std::uint32_t(cap);
            }
            total += culled ? (k1 - k0) * stride : cap;
        }
        return total;
    };
    const std::size_t kMaxEntries = std::numeric_limits<std::uint32_t>::max();
    std::size_t total = layout();
    if (total > kMaxEntries) {
        maxCulled = 0;
        total = layout();
    }
    if (total > kMaxEntries) throw std::length_error("PSE neighbour lists exceed 2^32 entries");
    p->clusterList.resize(total);
    p->clusterSlot.resize(p->order.size());
    ParallelChunks(cells, 16, [&](std::size_t cb, std::size_t ce) {
        for (std::size_t c = cb; c < ce; ++c) {
            const std::uint32_t tb = p->cellStart[c], te = p->cellStart[c + 1];
            std::uint32_t* slots = p->clusterSlot.data();
            for (std::uint32_t t = tb; t < te; ++t) slots[t] = t;
            const std::uint32_t* rows = &p->rowRun[18 * c];
            const std::uint32_t k0 = p->cellCluster[c], k1 = p->cellCluster[c + 1];
            if (k1 - k0 > maxCulled) {  // shared list: every source of the 9 rows
                std::uint32_t* out = &p->clusterList[p->listStart[k0]];
                for (int r = 0; r < 9; ++r)
                    for (std::uint32_t q = rows[2 * r]; q < rows[2 * r + 1]; ++q) *out++ = q;
                continue;
            }
            SplitCluster(*p, slots + tb, slots + te);
            for (std::uint32_t k = k0; k < k1; ++k) {
                const std::uint32_t* g = slots + tb + std::size_t(k - k0) * kLanes;
                const std::size_t m = std::min<std::size_t>(kLanes, te - (tb + std::size_t(k - k0) * kLanes));
                float lo[3] = {p->x[g[0]], p->y[g[0]], p->z[g[0]]}, hi[3] = {lo[0], lo[1], lo[2]};
                for (std::size_t i = 1; i < m; ++i) {
                    const float q[3] = {p->x[g[i]], p->y[g[i]], p->z[g[i]]};
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = std::min(lo[a], q[a]);
                        hi[a] = std::max(hi[a], q[a]);
                    }
                }
                std::uint32_t* list = &p->clusterList[p->listStart[k]];
                std::uint32_t n = 0;
                for (int r = 0; r < 9; ++r)
                    n += cullRow(p->x.data(), p->y.data(), p->z.data(), rows[2 * r], rows[2 * r + 1], lo, hi, invCut2,
                                 list + n);
                p->listCount[k] = n;
            }
        }
    });
}

// Snapshot of positions and volumes in sorted order.
void SnapshotGeometry(const VortonSet& vs, PsePartition* p) {
    const std::size_t n = p->order.size();
    for (auto* v : {&p->x, &p->y, &p->z, &p->vol}) v->resize(n + kCullPad);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            const std::uint32_t id = p->order[s];
            p->x[s] = vs.pos.x[id];
            p->y[s] = vs.pos.y[id];
            p->z[s] = vs.pos.z[id];
            const float r = vs.radius[id];
            p->vol[s] = float(4.0 / 3.0 * kPi) * r * r * r;
        }
    });
}

}  // namespace

void BuildPsePartition(const Vec3Array& pos, float cell, PsePartition* p) {
    const std::size_t n = pos.size();
    p->cell = cell;
    p->key.resize(n);
    p->order.resize(n);
    p->cellKey.clear();
    p->cellStart.clear();
    if (n == 0) return;
    // Robust bounds (FitGrid's quantile box: a stray vorton far away does not stretch it). Vortons outside
    // are clamped into the border cells, which only adds distance tests there, never drops a neighbour;
    // likewise extents beyond 2^20 cells per axis.
    const UniformGrid box = FitGrid(pos, nullptr, 1, 0.0f);
    double lo[3], hi[3];
    const std::vector<float>* axis[3] = {&pos.x, &pos.y, &pos.z};
    for (int a = 0; a < 3; ++a) {
        lo[a] = box.min[a];
        hi[a] = box.Max()[a];
    }
    const double inv = 1.0 / double(cell);
    std::uint64_t dims[3];
    // Cells per axis, at most 2^20 + 1 (NaN from an infinite box: 1; CellIndex never converts it to int).
    for (int a = 0; a < 3; ++a) dims[a] = std::uint64_t(CellIndex((hi[a] - lo[a]) * inv, (1 << 20) + 1)) + 3;
    p->nx = dims[0];
    p->ny = dims[1];
    p->nz = dims[2];
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            std::uint64_t c[3];
            for (int a = 0; a < 3; ++a) {
                c[a] = 1 + std::uint64_t(CellIndex((double((*axis[a])[i]) - lo[a]) * inv, int(dims[a] - 2)));
            }
            p->key[i] = c[0] + dims[0] * (c[1] + dims[1] * c[2]);
            p->order[i] = std::uint32_t(i);
        }
    });
    const double total = double(dims[0]) * double(dims[1]) * double(dims[2]);
    int bits = 1;  // ceil(log2(total)) without libm: total < 2^63
    while (bits < 63 && double(std::uint64_t(1) << bits) < total) ++bits;
    RadixSortKeys(p->key, p->order, p->keyTmp, p->orderTmp, p->count, bits);
    for (std::size_t s = 0; s < n; ++s)
        if (s == 0 || p->key[s] != p->key[s - 1]) {
            p->cellKey.push_back(p->key[s]);
            p->cellStart.push_back(std::uint32_t(s));
        }
    p->cellStart.push_back(std::uint32_t(n));
}

void BuildPseNeighbours(const VortonSet& vs, float sigma, PsePartition* p) {
    BuildPsePartition(vs.pos, kPseCutoff * sigma, p);
    SnapshotGeometry(vs, p);
    BuildNeighbourRuns(p);
    BuildClusters(p, sigma);
}

}  // namespace vorton::detail
