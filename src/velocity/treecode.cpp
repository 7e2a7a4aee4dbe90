// SPDX-License-Identifier: MIT
// Treecode for the Biot-Savart sum (SPEC §3; article part 3 "supervortons", part 12 leaf-layer remark).
//
//   u(x) = sum_p a_p x (x - x_p) K(|x - x_p|),   a_p = omega_p r_p^3 / 3   (SourceSet units, 1/(4 pi) folded in)
//
// The pyramid: layer 0 is the leaf grid (the per-step UniformGrid, ~1 cell per vorton); layer l+1 halves
// every axis of layer l (an axis stops at one cell) up to a single root cell. A cell's supervorton has
//   W = sum |a_p|,  c = sum |a_p| x_p / W  (|a|-weighted centroid; equals the |omega|-weighted one when the
//   vortons share a radius, and PIC node sources carry no omega of their own),
//   A = sum a_p,  rho = max rho_p (so auto-mollification carries through),
// and optionally the dipole tensor D = sum a_p (x_p - c)^T, which gives the first-order correction
//   u(x) ~ k (A x s - w) + (3 k / |s|^2) (D s) x s,   s = x - c,  k = 1/|s|^3,  w_i = eps_ijk D_jk
// (inside the core, |s| < rho: k = 1/rho^3 and the second term vanishes, exact for the linear core law).
//
// Build (deterministic, no atomics): sources are keyed by the Morton code of their leaf cell and sorted
// with a stable LSD radix sort, so every cell of every layer owns a contiguous range of the sorted copy;
// cells are runs of equal key >> 3l, reduced bottom-up in fixed order (parallel over fixed chunks of cells).
// Sources outside the leaf grid (outliers of the robust grid fit) are kept in a list summed directly.
//
// Query: targets are sorted the same way and cut into blocks of up to kBlock targets (never across a
// layer-2 tile). For each block the tree is walked from the root; a cell is used whole when
//   size < theta * d  and  bmax < d,
// where size is the longest side of the box of the cell's sources, bmax the radius of that box about c and
// d the distance from c to the box of the block's targets (<= the distance to every target, so each target
// sees at least the per-target criterion). Otherwise the cell is opened; a leaf that is not accepted gives
// its supervorton (LeafMode::Super, the reference: this near-field self-influence is the jerk source of
// tree-vortons) or its original vortons (LeafMode::Original). At theta = 0 nothing is used whole and the
// leaves always give original vortons, so the result is direct summation in another order. A cell holding
// one source is that source exactly and is always taken as is. The accepted cells and original vortons of a
// block are gathered into small structure-of-arrays lists and summed by the vectorised direct kernel; each
// target's sum runs over the lists in walk order, which depends only on the block, never on threads.
#include "velocity/treecode.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <vector>

#include <oneapi/tbb/enumerable_thread_specific.h>

#include "core/parallel.h"
#include "velocity/direct.h"

namespace vorton::detail {

namespace {

constexpr std::size_t kBlock = 32;          // Targets per block (a multiple of the 16 SIMD lanes).
constexpr int kTileLayer = 2;               // Blocks never straddle a cell of this layer (4^3 leaf cells).
constexpr std::uint32_t kDirectMax = 8;     // Original leaves: cells with this few sources are not opened.
constexpr std::uint64_t kOutsideKey = ~std::uint64_t(0);

// Spreads the low 21 bits of v so that bit i lands on bit 3i.
std::uint64_t Spread3(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
}

// Geometry of the leaf layer: cells per axis and the Morton depth.
struct LeafGeometry {
    Vec3 min{0, 0, 0};
    float invCell[3] = {0, 0, 0};
    int cells[3] = {1, 1, 1};
    bool collapsed[3] = {true, true, true};
    int depth = 0;

    void Set(const UniformGrid& g) {
        min = g.min;
        depth = 0;
        for (int a = 0; a < 3; ++a) {
            collapsed[a] = g.Collapsed(a) || !(g.cell[a] > 0.0f);
            cells[a] = collapsed[a] ? 1 : g.nodes[a] - 1;
            invCell[a] = collapsed[a] ? 0.0f : 1.0f / g.cell[a];
            while ((1 << depth) < cells[a]) ++depth;
        }
    }
    // Morton key of the leaf cell holding p; kOutsideKey when p lies beyond the grid by over half a cell
    // (or is not finite). Points within half a cell outside are clamped into the boundary cells.
    std::uint64_t Key(float px, float py, float pz) const {
        const float p[3] = {px, py, pz};
        std::uint64_t key = 0;
        for (int a = 0; a < 3; ++a) {
            if (collapsed[a]) continue;  // collapsed axis: every coordinate belongs to the single layer
            const float t = (p[a] - min[a]) * invCell[a];
            if (!(t >= -0.5f && t <= float(cells[a]) + 0.5f)) return kOutsideKey;
            const int i = std::clamp(int(std::floor(t)), 0, cells[a] - 1);
            key |= Spread3(std::uint64_t(i)) << a;
        }
        return key;
    }
};

// Stable LSD radix sort of (key, index) by the low `bits` bits of the key, in parallel over fixed chunks
// (per-chunk histograms, offsets in (digit, chunk) order, per-chunk scatter): the result is the unique
// stable order, whatever the thread count. Keys must be < 2^bits, or kOutsideKey (mapped to 2^bits).
void RadixSort(std::vector<std::uint64_t>& key, std::vector<std::uint32_t>& idx, std::vector<std::uint64_t>& keyTmp,
               std::vector<std::uint32_t>& idxTmp, std::vector<std::uint32_t>& hist, int bits) {
    const std::size_t n = key.size();
    keyTmp.resize(n);
    idxTmp.resize(n);
    constexpr int kDigit = 11;
    constexpr std::size_t kBuckets = std::size_t(1) << kDigit, kChunk = 8192;
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    const std::uint64_t top = std::uint64_t(1) << bits;
    for (std::size_t i = 0; i < n; ++i)
        if (key[i] == kOutsideKey) key[i] = top;
    hist.resize(chunks * kBuckets);
    for (int shift = 0; shift <= bits; shift += kDigit) {
        const std::uint64_t mask = kBuckets - 1;
        ParallelChunks(chunks, 1, [&](std::size_t cb, std::size_t ce) {
            for (std::size_t c = cb; c < ce; ++c) {
                std::uint32_t* h = &hist[c * kBuckets];
                std::fill(h, h + kBuckets, 0u);
                for (std::size_t i = c * kChunk, e = std::min(n, i + kChunk); i < e; ++i) ++h[(key[i] >> shift) & mask];
            }
        });
        std::uint32_t run = 0;
        for (std::size_t d = 0; d < kBuckets; ++d)
            for (std::size_t c = 0; c < chunks; ++c) {
                const std::uint32_t k = hist[c * kBuckets + d];
                hist[c * kBuckets + d] = run;
                run += k;
            }
        ParallelChunks(chunks, 1, [&](std::size_t cb, std::size_t ce) {
            for (std::size_t c = cb; c < ce; ++c) {
                std::uint32_t* h = &hist[c * kBuckets];
                for (std::size_t i = c * kChunk, e = std::min(n, i + kChunk); i < e; ++i) {
                    const std::uint32_t o = h[(key[i] >> shift) & mask]++;
                    keyTmp[o] = key[i];
                    idxTmp[o] = idx[i];
                }
            }
        });
        key.swap(keyTmp);
        idx.swap(idxTmp);
    }
    for (std::size_t i = 0; i < n; ++i)
        if (key[i] == top) key[i] = kOutsideKey;
}

// Per-thread gather lists of one block (capacity grows, never shrinks).
struct Scratch {
    SourceSet mono;                 // Monopoles and original vortons (the direct kernel's layout).
    std::vector<float> dip[20];     // Dipole list: c(3) A(3) w(3) D(9) rho2 invRho3.
    std::size_t monoCap = 0, dipCap = 0;
    std::vector<std::uint32_t> stack;
};

// 16 targets against the dipole list. Same structure as the direct kernel: the lane loop vectorises and the
// order of the sum over j is the same for every lane width, so the bits do not depend on the ISA.
__attribute__((target_clones("avx512f", "avx2", "default"))) void DipoleBlock16(
    const float* const* __restrict L, std::size_t count, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
    float accx[16], accy[16], accz[16];
    for (int k = 0; k < 16; ++k) {
        accx[k] = ox[k];
        accy[k] = oy[k];
        accz[k] = oz[k];
    }
    for (std::size_t j = 0; j < count; ++j) {
        const float cx = L[0][j], cy = L[1][j], cz = L[2][j];
        const float ax = L[3][j], ay = L[4][j], az = L[5][j];
        const float wx = L[6][j], wy = L[7][j], wz = L[8][j];
        const float dxx = L[9][j], dxy = L[10][j], dxz = L[11][j];
        const float dyx = L[12][j], dyy = L[13][j], dyz = L[14][j];
        const float dzx = L[15][j], dzy = L[16][j], dzz = L[17][j];
        const float rho2 = L[18][j], inv = L[19][j];
        for (int k = 0; k < 16; ++k) {
            const float sx = px[k] - cx, sy = py[k] - cy, sz = pz[k] - cz;
            const float r2 = sx * sx + sy * sy + sz * sz;
            const float far = 1.0f / (r2 * std::sqrt(r2));
            const bool inside = r2 < rho2;
            const float k1 = inside ? inv : far;
            const float k3 = inside ? 0.0f : 3.0f * far / r2;
            const float qx = dxx * sx + dxy * sy + dxz * sz;
            const float qy = dyx * sx + dyy * sy + dyz * sz;
            const float qz = dzx * sx + dzy * sy + dzz * sz;
            accx[k] += (ay * sz - az * sy - wx) * k1 + (qy * sz - qz * sy) * k3;
            accy[k] += (az * sx - ax * sz - wy) * k1 + (qz * sx - qx * sz) * k3;
            accz[k] += (ax * sy - ay * sx - wz) * k1 + (qx * sy - qy * sx) * k3;
        }
    }
    for (int k = 0; k < 16; ++k) {
        ox[k] = accx[k];
        oy[k] = accy[k];
        oz[k] = accz[k];
    }
}

}  // namespace

// One cell of the pyramid as the walk reads it (one cache line).
struct alignas(64) Node {
    float cx, cy, cz;             // Centroid c.
    float size2;                  // (Longest side of the box of the cell's sources)^2.
    float bmax2;                  // (Radius of that box about c)^2, rounded up.
    float ax, ay, az;             // Summed strength A.
    float rho2, inv;              // Largest core radius squared and its 1 / rho^3.
    std::uint32_t first, nchild;  // Children [first, first + nchild), global indices; nchild = 0: leaf.
    std::uint32_t sbeg, send;     // Sources [sbeg, send) of the sorted set.
};

// Build-time moments in double (the reduction runs over children in fixed order).
struct Moments {
    double w, c[3], a[3], d[9];
    float lo[3], hi[3];
};

class TreeCode {
public:
    LeafGeometry geom;
    LeafMode leaf = LeafMode::Super;
    bool dipole = true;
    std::size_t sourceCount = 0;  // Size of the set the tree was built from.
    std::size_t inside = 0;       // Sorted sources [0, inside) are in the grid, [inside, n) are outliers.
    SourceSet sorted;             // Sources in Morton order of their leaf cell, then outliers.
    std::vector<Node> nodes;      // All layers, root first; children are contiguous in the layer below.
    std::vector<float> dten;      // Dipole tensor D per node (9 floats, row-major).
    int layers = 0;

    // Build scratch.
    std::vector<std::uint64_t> key, keyTmp;
    std::vector<std::uint32_t> idx, idxTmp, hist;
    std::vector<std::uint64_t> layerKey[2];
    std::vector<std::uint32_t> layerStart[64];  // Per layer: run starts in the layer below (or the sources).
    std::vector<std::size_t> layerOffset;
    std::vector<Moments> mom;

    // Query scratch (TreeVelocity is not reentrant on one tree).
    mutable std::vector<std::uint64_t> tkey, tkeyTmp;
    mutable std::vector<std::uint32_t> tidx, tidxTmp, thist, blockStart;
    mutable tbb::enumerable_thread_specific<Scratch> scratch;
    mutable std::atomic<std::uint64_t> statMono{0}, statDip{0}, statOrig{0};
    mutable std::size_t statBlocks = 0;

    void Build(const SourceSet& src, const UniformGrid& grid, LeafMode mode);
    void Query(float theta, const Vec3Array& targets, Vec3Array* u) const;

private:
    void ReduceLeaf(std::size_t g, std::uint32_t b, std::uint32_t e);
    void ReduceParent(std::size_t g);
    void Finish(std::size_t g);
    void WalkBlock(Scratch& s, const float* px, const float* py, const float* pz, std::size_t m, float theta2,
                   bool original, float* ox, float* oy, float* oz) const;
};

void TreeCodeDeleter::operator()(TreeCode* t) const { delete t; }
TreeCodePtr CreateTreeCode() { return TreeCodePtr(new TreeCode); }

void TreeCode::ReduceLeaf(std::size_t g, std::uint32_t b, std::uint32_t e) {
    Moments& m = mom[g];
    const SourceSet& s = sorted;
    m = Moments{};
    float r2 = 0, iv = s.invRho3[b];
    for (int a = 0; a < 3; ++a) m.lo[a] = m.hi[a] = (a == 0 ? s.x : a == 1 ? s.y : s.z)[b];
    for (std::uint32_t i = b; i < e; ++i) {
        const double a0 = s.ax[i], a1 = s.ay[i], a2 = s.az[i];
        const double wi = std::sqrt(a0 * a0 + a1 * a1 + a2 * a2);
        const float p[3] = {s.x[i], s.y[i], s.z[i]};
        m.w += wi;
        for (int a = 0; a < 3; ++a) {
            m.c[a] += wi * p[a];
            m.lo[a] = std::min(m.lo[a], p[a]);
            m.hi[a] = std::max(m.hi[a], p[a]);
        }
        m.a[0] += a0;
        m.a[1] += a1;
        m.a[2] += a2;
        if (s.rho2[i] > r2) {
            r2 = s.rho2[i];
            iv = s.invRho3[i];
        }
    }
    if (m.w > 0) {
        for (double& c : m.c) c /= m.w;
    } else {  // No vorticity at all: the plain mean keeps the centroid among the sources.
        for (std::uint32_t i = b; i < e; ++i) {
            m.c[0] += s.x[i];
            m.c[1] += s.y[i];
            m.c[2] += s.z[i];
        }
        for (double& c : m.c) c /= double(e - b);
    }
    if (dipole)
        for (std::uint32_t i = b; i < e; ++i) {
            const double d[3] = {s.x[i] - m.c[0], s.y[i] - m.c[1], s.z[i] - m.c[2]};
            const double a[3] = {s.ax[i], s.ay[i], s.az[i]};
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) m.d[r * 3 + c] += a[r] * d[c];
        }
    Node& n = nodes[g];
    n.rho2 = r2;
    n.inv = iv;
    n.first = n.nchild = 0;
    n.sbeg = b;
    n.send = e;
}

void TreeCode::ReduceParent(std::size_t g) {
    Node& n = nodes[g];
    Moments& m = mom[g];
    m = Moments{};
    const std::uint32_t c0 = n.first, c1 = c0 + n.nchild;
    float r2 = 0, iv = nodes[c0].inv;
    for (int a = 0; a < 3; ++a) {
        m.lo[a] = mom[c0].lo[a];
        m.hi[a] = mom[c0].hi[a];
    }
    for (std::uint32_t c = c0; c < c1; ++c) {
        const Moments& k = mom[c];
        m.w += k.w;
        for (int a = 0; a < 3; ++a) {
            m.c[a] += k.w * k.c[a];
            m.a[a] += k.a[a];
            m.lo[a] = std::min(m.lo[a], k.lo[a]);
            m.hi[a] = std::max(m.hi[a], k.hi[a]);
        }
        if (nodes[c].rho2 > r2) {
            r2 = nodes[c].rho2;
            iv = nodes[c].inv;
        }
    }
    if (m.w > 0) {
        for (double& c : m.c) c /= m.w;
    } else {
        double cnt = 0;
        for (std::uint32_t c = c0; c < c1; ++c) {
            const double k = double(nodes[c].send - nodes[c].sbeg);
            for (int a = 0; a < 3; ++a) m.c[a] += k * mom[c].c[a];
            cnt += k;
        }
        for (double& c : m.c) c /= cnt;
    }
    // Parallel-axis shift of the children's dipole tensors: D = sum_k D_k + A_k (c_k - c)^T.
    if (dipole)
        for (std::uint32_t c = c0; c < c1; ++c) {
            const Moments& k = mom[c];
            const double d[3] = {k.c[0] - m.c[0], k.c[1] - m.c[1], k.c[2] - m.c[2]};
            for (int r = 0; r < 3; ++r)
                for (int q = 0; q < 3; ++q) m.d[r * 3 + q] += k.d[r * 3 + q] + k.a[r] * d[q];
        }
    n.rho2 = r2;
    n.inv = iv;
    n.sbeg = nodes[c0].sbeg;
    n.send = nodes[c1 - 1].send;
}

// Float values used by the walk: centroid, strength, size and enclosing radius.
void TreeCode::Finish(std::size_t g) {
    const Moments& m = mom[g];
    Node& n = nodes[g];
    n.cx = float(m.c[0]);
    n.cy = float(m.c[1]);
    n.cz = float(m.c[2]);
    n.ax = float(m.a[0]);
    n.ay = float(m.a[1]);
    n.az = float(m.a[2]);
    for (int q = 0; q < 9; ++q) dten[9 * g + q] = float(m.d[q]);
    double side = 0, r2 = 0;
    for (int a = 0; a < 3; ++a) {
        side = std::max(side, double(m.hi[a]) - m.lo[a]);
        const double e = std::max(m.c[a] - m.lo[a], m.hi[a] - m.c[a]);
        r2 += e * e;
    }
    n.size2 = float(side * side);
    // Rounded up so that the float test in the walk never accepts a target inside the sphere of the box.
    n.bmax2 = float(r2 * (1.0 + 1e-5));
}

void TreeCode::Build(const SourceSet& src, const UniformGrid& grid, LeafMode mode) {
    leaf = mode;
    geom.Set(grid);
    const std::size_t n = src.size();
    sourceCount = n;
    // 1. Morton keys of the leaf cells; outliers sort last.
    key.resize(n);
    idx.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            key[i] = geom.Key(src.x[i], src.y[i], src.z[i]);
            idx[i] = std::uint32_t(i);
        }
    });
    RadixSort(key, idx, keyTmp, idxTmp, hist, 3 * geom.depth);
    sorted.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const std::uint32_t j = idx[i];
            sorted.x[i] = src.x[j];
            sorted.y[i] = src.y[j];
            sorted.z[i] = src.z[j];
            sorted.ax[i] = src.ax[j];
            sorted.ay[i] = src.ay[j];
            sorted.az[i] = src.az[j];
            sorted.rho2[i] = src.rho2[j];
            sorted.invRho3[i] = src.invRho3[j];
        }
    });
    inside = std::size_t(std::lower_bound(key.begin(), key.end(), kOutsideKey) - key.begin());
    layers = 0;
    nodes.clear();
    if (inside == 0) return;

    // 2. Cells of every layer: runs of equal key >> 3l (the Morton order makes them contiguous).
    std::vector<std::uint64_t>* cur = &layerKey[0];
    std::vector<std::uint64_t>* next = &layerKey[1];
    cur->clear();
    layerStart[0].clear();
    for (std::size_t i = 0; i < inside; ++i)
        if (i == 0 || key[i] != key[i - 1]) {
            cur->push_back(key[i]);
            layerStart[0].push_back(std::uint32_t(i));
        }
    layerStart[0].push_back(std::uint32_t(inside));
    layers = 1;
    while (cur->size() > 1 && layers <= geom.depth) {
        next->clear();
        std::vector<std::uint32_t>& st = layerStart[layers];
        st.clear();
        for (std::size_t i = 0; i < cur->size(); ++i) {
            const std::uint64_t k = (*cur)[i] >> 3;
            if (i == 0 || k != next->back()) {
                next->push_back(k);
                st.push_back(std::uint32_t(i));
            }
        }
        st.push_back(std::uint32_t(cur->size()));
        std::swap(cur, next);
        ++layers;
    }
    layerOffset.assign(layers, 0);
    std::size_t total = 0;
    for (int l = layers - 1; l >= 0; --l) {
        layerOffset[l] = total;
        total += layerStart[l].size() - 1;
    }
    nodes.resize(total);
    mom.resize(total);
    dten.resize(9 * total);

    // 3. Bottom-up reduction, each layer in parallel over fixed chunks of cells.
    {
        const std::vector<std::uint32_t>& st = layerStart[0];
        const std::size_t off = layerOffset[0];
        ParallelChunks(st.size() - 1, 256, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) ReduceLeaf(off + c, st[c], st[c + 1]);
        });
    }
    for (int l = 1; l < layers; ++l) {
        const std::vector<std::uint32_t>& st = layerStart[l];
        const std::size_t off = layerOffset[l], childOff = layerOffset[l - 1];
        ParallelChunks(st.size() - 1, 256, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) {
                nodes[off + c].first = std::uint32_t(childOff + st[c]);
                nodes[off + c].nchild = st[c + 1] - st[c];
                ReduceParent(off + c);
            }
        });
    }
    ParallelChunks(total, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t g = b; g < e; ++g) Finish(g);
    });
}

namespace {

inline void Grow(SourceSet& s, std::size_t* cap, std::size_t need) {
    if (need <= *cap) return;
    *cap = std::max<std::size_t>(need, 2 * *cap + 256);
    s.resize(*cap);
}

}  // namespace

void TreeCode::WalkBlock(Scratch& s, const float* px, const float* py, const float* pz, std::size_t m, float theta2,
                         bool original, float* ox, float* oy, float* oz) const {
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
    std::size_t nm = 0, nd = 0, no = 0;
    SourceSet& L = s.mono;
    auto pushNode = [&](const Node& c) {
        Grow(L, &s.monoCap, nm + 1);
        L.x[nm] = c.cx;
        L.y[nm] = c.cy;
        L.z[nm] = c.cz;
        L.ax[nm] = c.ax;
        L.ay[nm] = c.ay;
        L.az[nm] = c.az;
        L.rho2[nm] = c.rho2;
        L.invRho3[nm] = c.inv;
        ++nm;
    };
    auto pushSources = [&](std::uint32_t b, std::uint32_t e) {
        const std::size_t k = e - b;
        Grow(L, &s.monoCap, nm + k);
        std::memcpy(&L.x[nm], &sorted.x[b], k * sizeof(float));
        std::memcpy(&L.y[nm], &sorted.y[b], k * sizeof(float));
        std::memcpy(&L.z[nm], &sorted.z[b], k * sizeof(float));
        std::memcpy(&L.ax[nm], &sorted.ax[b], k * sizeof(float));
        std::memcpy(&L.ay[nm], &sorted.ay[b], k * sizeof(float));
        std::memcpy(&L.az[nm], &sorted.az[b], k * sizeof(float));
        std::memcpy(&L.rho2[nm], &sorted.rho2[b], k * sizeof(float));
        std::memcpy(&L.invRho3[nm], &sorted.invRho3[b], k * sizeof(float));
        nm += k;
    };
    auto pushDipole = [&](std::uint32_t g) {
        if (nd + 1 > s.dipCap) {
            s.dipCap = std::max<std::size_t>(nd + 1, 2 * s.dipCap + 64);
            for (auto& v : s.dip) v.resize(s.dipCap);
        }
        const Node& c = nodes[g];
        const float* d = &dten[9 * g];
        // w = eps D: w_x = D_yz - D_zy, w_y = D_zx - D_xz, w_z = D_xy - D_yx.
        const float vals[20] = {c.cx, c.cy, c.cz, c.ax, c.ay, c.az, d[5] - d[7], d[6] - d[2], d[1] - d[3], d[0],
                                d[1], d[2], d[3], d[4], d[5], d[6], d[7], d[8], c.rho2, c.inv};
        for (int q = 0; q < 20; ++q) s.dip[q][nd] = vals[q];
        ++nd;
    };
    // Decides one cell: used whole, given as sources, or opened (pushed on the stack).
    auto visit = [&](std::uint32_t g) {
        const Node& c = nodes[g];
        const std::uint32_t count = c.send - c.sbeg;
        if (count == 1) {  // One source: the cell is that source exactly.
            pushSources(c.sbeg, c.send);
            return;
        }
        const float e0 = std::max(std::max(lo[0] - c.cx, c.cx - hi[0]), 0.0f);
        const float e1 = std::max(std::max(lo[1] - c.cy, c.cy - hi[1]), 0.0f);
        const float e2 = std::max(std::max(lo[2] - c.cz, c.cz - hi[2]), 0.0f);
        const float d2 = e0 * e0 + e1 * e1 + e2 * e2;
        if (c.size2 < theta2 * d2 && c.bmax2 < d2) {
            if (dipole)
                pushDipole(g);
            else
                pushNode(c);
        } else if (c.nchild == 0) {
            if (original) {
                pushSources(c.sbeg, c.send);
                no += count;
            } else {
                pushNode(c);
            }
        } else if (original && count <= kDirectMax) {
            pushSources(c.sbeg, c.send);
            no += count;
        } else {
            s.stack.push_back(g);
        }
    };
    s.stack.clear();
    visit(0);
    while (!s.stack.empty()) {
        const Node& c = nodes[s.stack.back()];
        s.stack.pop_back();
        for (std::uint32_t ch = c.first, end = c.first + c.nchild; ch < end; ++ch) visit(ch);
    }
    // Outliers of the grid fit: always summed directly.
    if (inside < sorted.size()) pushSources(std::uint32_t(inside), std::uint32_t(sorted.size()));

    DirectVelocityRangeSerial(L, 0, nm, px, py, pz, m, ox, oy, oz);
    if (nd) {
        const float* D[20];
        for (int q = 0; q < 20; ++q) D[q] = s.dip[q].data();
        for (std::size_t k0 = 0; k0 < m; k0 += 16) DipoleBlock16(D, nd, px + k0, py + k0, pz + k0, ox + k0, oy + k0, oz + k0);
    }
    statMono.fetch_add(nm, std::memory_order_relaxed);
    statDip.fetch_add(nd, std::memory_order_relaxed);
    statOrig.fetch_add(no, std::memory_order_relaxed);
}

void TreeCode::Query(float theta, const Vec3Array& targets, Vec3Array* u) const {
    const std::size_t m = targets.size();
    u->resize(m);
    statMono = statDip = statOrig = 0;
    statBlocks = 0;
    if (m == 0) return;
    if (sorted.size() == 0) {
        u->assign(m, 0.0f);
        return;
    }
    // 1. Sort the targets by leaf cell so that blocks are compact (targets beyond the grid sort last).
    tkey.resize(m);
    tidx.resize(m);
    ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            tkey[i] = geom.Key(targets.x[i], targets.y[i], targets.z[i]);
            tidx[i] = std::uint32_t(i);
        }
    });
    RadixSort(tkey, tidx, tkeyTmp, tidxTmp, thist, 3 * geom.depth);
    // 2. Blocks: up to kBlock consecutive targets within one tile of layer kTileLayer.
    const int tileShift = 3 * std::min(kTileLayer, geom.depth);
    blockStart.clear();
    for (std::size_t i = 0; i < m; ++i)
        if (i == 0 || i - blockStart.back() == kBlock || (tkey[i] >> tileShift) != (tkey[i - 1] >> tileShift))
            blockStart.push_back(std::uint32_t(i));
    blockStart.push_back(std::uint32_t(m));
    const std::size_t blocks = blockStart.size() - 1;
    statBlocks = blocks;
    const float theta2 = theta * theta;
    const bool original = leaf == LeafMode::Original || theta <= 0.0f;
    // 3. Walk and sum, parallel over fixed chunks of blocks; each block writes only its own targets.
    ParallelChunks(blocks, 4, [&](std::size_t b, std::size_t e) {
        Scratch& s = scratch.local();
        alignas(64) float px[kBlock], py[kBlock], pz[kBlock], ox[kBlock], oy[kBlock], oz[kBlock];
        for (std::size_t blk = b; blk < e; ++blk) {
            const std::size_t t0 = blockStart[blk], cnt = blockStart[blk + 1] - t0;
            for (std::size_t k = 0; k < kBlock; ++k) {
                // Pad to whole SIMD blocks with copies of the last target (results discarded).
                const std::uint32_t t = tidx[t0 + std::min(k, cnt - 1)];
                px[k] = targets.x[t];
                py[k] = targets.y[t];
                pz[k] = targets.z[t];
                ox[k] = oy[k] = oz[k] = 0.0f;
            }
            WalkBlock(s, px, py, pz, cnt, theta2, original, ox, oy, oz);
            for (std::size_t k = 0; k < cnt; ++k) {
                const std::uint32_t t = tidx[t0 + k];
                u->x[t] = ox[k];
                u->y[t] = oy[k];
                u->z[t] = oz[k];
            }
        }
    });
}

void BuildTree(TreeCode& tree, const SourceSet& src, const UniformGrid& grid, LeafMode leaf) {
    tree.Build(src, grid, leaf);
}

void TreeVelocity(const TreeCode& tree, const SourceSet& src, float theta, const Vec3Array& targets, Vec3Array* u) {
    if (src.size() != tree.sourceCount) {  // Defensive: never read beyond the tree's sources.
        DirectVelocity(src, targets, u);
        return;
    }
    tree.Query(theta, targets, u);
}

TreeStats GetTreeStats(const TreeCode& tree) {
    TreeStats s;
    s.nodes = tree.nodes.size();
    s.layers = tree.layers;
    s.blocks = tree.statBlocks;
    s.monopoles = tree.statMono;
    s.dipoles = tree.statDip;
    s.originals = tree.statOrig;
    return s;
}

void SetTreeDipole(TreeCode& tree, bool enabled) { tree.dipole = enabled; }

}  // namespace vorton::detail
