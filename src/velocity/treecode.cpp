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
// With |a| weights and locally aligned vorticity (a vortex tube) D is nearly zero, so the plain
// supervorton is already second order there; the dipole matters for cells holding turning vorticity.
//
// Build (deterministic, no atomics): sources are keyed by the Morton code of their leaf cell and sorted
// with a stable radix sort, so every cell of every layer owns a contiguous range of the sorted copy;
// cells are runs of equal key >> 3l, reduced bottom-up in fixed order (parallel over fixed chunks of cells).
// Sources outside the leaf grid (outliers of the robust grid fit) are kept in a list summed directly.
// The query (walk, opening criterion, leaf modes) is in treecode_query.cpp.
#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/simd.h"
#include "velocity/direct.h"
#include "velocity/treecode_internal.h"

namespace vorton::detail {

namespace {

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

// Keys of n <= kKeyBlock points (LeafGeometry::Keys): Key's arithmetic axis by axis over arrays, so that it
// vectorises (integer results: the same on every ISA). A point outside on some axis is computed with t = 0
// there (no out-of-range float-to-int conversion) and then replaced by kOutsideKey.
constexpr std::size_t kKeyBlock = 256;
struct KeyAxis {
    float min, inv, hi;
    int top;
    bool collapsed;
};
VORTON_SIMD_CLONES void KeyBlock(const float* px, const float* py, const float* pz, const KeyAxis* axes,
                                 std::size_t n, std::uint64_t* __restrict key) {
    std::uint32_t bad[kKeyBlock];
    for (std::size_t i = 0; i < n; ++i) {
        key[i] = 0;
        bad[i] = 0;
    }
    const float* p[3] = {px, py, pz};
    for (int a = 0; a < 3; ++a) {
        const KeyAxis ax = axes[a];
        if (ax.collapsed) continue;
        const float* __restrict q = p[a];
        for (std::size_t i = 0; i < n; ++i) {
            const float t = (q[i] - ax.min) * ax.inv;
            const bool ok = (t >= -0.5f) & (t <= ax.hi);
            const float tc = ok ? t : 0.0f;
            const int ti = int(tc);
            const int c = std::min(std::max(ti - int(float(ti) > tc), 0), ax.top);
            key[i] |= Spread3(std::uint64_t(c)) << a;
            bad[i] |= std::uint32_t(!ok);
        }
    }
    for (std::size_t i = 0; i < n; ++i) key[i] = bad[i] ? kOutsideKey : key[i];
}

}  // namespace

void LeafGeometry::Keys(const float* x, const float* y, const float* z, std::size_t begin, std::size_t end,
                        std::uint64_t* key) const {
    KeyAxis axes[3];
    for (int a = 0; a < 3; ++a) axes[a] = {min[a], invCell[a], float(cells[a]) + 0.5f, cells[a] - 1, collapsed[a]};
    for (std::size_t b = begin; b < end; b += kKeyBlock)
        KeyBlock(x + b, y + b, z + b, axes, std::min(kKeyBlock, end - b), key + b);
}

void LeafGeometry::Set(const UniformGrid& g) {
    depth = 0;
    for (int a = 0; a < 3; ++a) {
        min[a] = g.min[a];
        collapsed[a] = g.Collapsed(a) || !(g.cell[a] > 0.0f);
        cells[a] = collapsed[a] ? 1 : g.nodes[a] - 1;
        invCell[a] = collapsed[a] ? 0.0f : 1.0f / g.cell[a];
        while ((1 << depth) < cells[a]) ++depth;
    }
}

std::uint64_t LeafGeometry::AxisKey(int a, float p) const {
    if (collapsed[a]) return 0;  // a collapsed axis has one layer of cells: every coordinate belongs
    const float t = (p - min[a]) * invCell[a];
    // Within half a cell outside the grid: clamped into the boundary cell (cell boxes come from the
    // sources themselves, so this only loosens nothing); further out, or NaN: an outlier.
    if (!(t >= -0.5f && t <= float(cells[a]) + 0.5f)) return kOutsideKey;
    // floor(t) without the libm call (t is finite and small here): truncate, then step down below 0.
    const int ti = int(t);
    const int i = std::clamp(ti - int(float(ti) > t), 0, cells[a] - 1);
    return Spread3(std::uint64_t(i)) << a;
}

std::uint64_t LeafGeometry::Key(float px, float py, float pz) const {
    const float p[3] = {px, py, pz};
    std::uint64_t key = 0;
    for (int a = 0; a < 3; ++a) {
        const std::uint64_t k = AxisKey(a, p[a]);
        if (k == kOutsideKey) return kOutsideKey;
        key |= k;
    }
    return key;
}

void TreeCodeDeleter::operator()(TreeCode* t) const { delete t; }
TreeCodePtr CreateTreeCode() { return TreeCodePtr(new TreeCode); }

void TreeCode::ReduceLeaf(std::size_t g, std::uint32_t b, std::uint32_t e) {
    TreeMoments& m = mom[g];
    m = TreeMoments{};
    float r2 = 0, iv = sorted[b].inv;
    m.lo[0] = m.hi[0] = sorted[b].x;
    m.lo[1] = m.hi[1] = sorted[b].y;
    m.lo[2] = m.hi[2] = sorted[b].z;
    for (std::uint32_t i = b; i < e; ++i) {
        const TreeSource& s = sorted[i];
        const double a0 = s.ax, a1 = s.ay, a2 = s.az;
        const double wi = std::sqrt(a0 * a0 + a1 * a1 + a2 * a2);
        const float p[3] = {s.x, s.y, s.z};
        m.w += wi;
        for (int a = 0; a < 3; ++a) {
            m.c[a] += wi * p[a];
            m.lo[a] = std::min(m.lo[a], p[a]);
            m.hi[a] = std::max(m.hi[a], p[a]);
        }
        m.a[0] += a0;
        m.a[1] += a1;
        m.a[2] += a2;
        if (s.rho2 > r2) {
            r2 = s.rho2;
            iv = s.inv;
        }
    }
    if (m.w > 0) {
        for (double& c : m.c) c /= m.w;
    } else {  // No vorticity at all: the plain mean keeps the centroid among the sources.
        for (std::uint32_t i = b; i < e; ++i) {
            m.c[0] += sorted[i].x;
            m.c[1] += sorted[i].y;
            m.c[2] += sorted[i].z;
        }
        for (double& c : m.c) c /= double(e - b);
    }
    if (dipole)
        for (std::uint32_t i = b; i < e; ++i) {
            const TreeSource& s = sorted[i];
            const double d[3] = {s.x - m.c[0], s.y - m.c[1], s.z - m.c[2]};
            const double a[3] = {s.ax, s.ay, s.az};
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) m.d[r * 3 + c] += a[r] * d[c];
        }
    TreeNode& n = nodes[g];
    payload[g].rho2 = r2;
    payload[g].inv = iv;
    n.first = 0;
    n.sbeg = b;
    n.countKids = (e - b) << 4;
}

void TreeCode::ReduceParent(std::size_t g) {
    TreeNode& n = nodes[g];
    TreeMoments& m = mom[g];
    m = TreeMoments{};
    const std::uint32_t c0 = n.first, c1 = c0 + n.Kids();
    float r2 = 0, iv = payload[c0].inv;
    for (int a = 0; a < 3; ++a) {
        m.lo[a] = mom[c0].lo[a];
        m.hi[a] = mom[c0].hi[a];
    }
    std::uint32_t count = 0;
    for (std::uint32_t c = c0; c < c1; ++c) {
        const TreeMoments& k = mom[c];
        m.w += k.w;
        for (int a = 0; a < 3; ++a) {
            m.c[a] += k.w * k.c[a];
            m.a[a] += k.a[a];
            m.lo[a] = std::min(m.lo[a], k.lo[a]);
            m.hi[a] = std::max(m.hi[a], k.hi[a]);
        }
        if (payload[c].rho2 > r2) {
            r2 = payload[c].rho2;
            iv = payload[c].inv;
        }
        count += nodes[c].Count();
    }
    if (m.w > 0) {
        for (double& c : m.c) c /= m.w;
    } else {
        for (std::uint32_t c = c0; c < c1; ++c)
            for (int a = 0; a < 3; ++a) m.c[a] += double(nodes[c].Count()) * mom[c].c[a];
        for (double& c : m.c) c /= double(count);
    }
    // Parallel-axis shift of the children's dipole tensors: D = sum_k D_k + A_k (c_k - c)^T.
    if (dipole)
        for (std::uint32_t c = c0; c < c1; ++c) {
            const TreeMoments& k = mom[c];
            const double d[3] = {k.c[0] - m.c[0], k.c[1] - m.c[1], k.c[2] - m.c[2]};
            for (int r = 0; r < 3; ++r)
                for (int q = 0; q < 3; ++q) m.d[r * 3 + q] += k.d[r * 3 + q] + k.a[r] * d[q];
        }
    payload[g].rho2 = r2;
    payload[g].inv = iv;
    n.sbeg = nodes[c0].sbeg;
    n.countKids = count << 4 | n.Kids();
}

// Float values used by the walk and the kernels.
void TreeCode::Finish(std::size_t g) {
    const TreeMoments& m = mom[g];
    TreeNode& n = nodes[g];
    TreeSource& p = payload[g];
    if (n.Count() == 1) {
        p = sorted[n.sbeg];  // one source: the cell is that source exactly (bit for bit)
    } else {
        p.x = float(m.c[0]);
        p.y = float(m.c[1]);
        p.z = float(m.c[2]);
        p.ax = float(m.a[0]);
        p.ay = float(m.a[1]);
        p.az = float(m.a[2]);
    }
    n.cx = p.x;
    n.cy = p.y;
    n.cz = p.z;
    double side = 0, r2 = 0;
    for (int a = 0; a < 3; ++a) {
        side = std::max(side, double(m.hi[a]) - m.lo[a]);
        const double e = std::max(m.c[a] - m.lo[a], m.hi[a] - m.c[a]);
        r2 += e * e;
    }
    n.size2 = float(side * side);
    // Rounded up so that the float test in the walk never accepts a target inside the sphere of the box.
    n.bmax2 = float(r2 * (1.0 + 1e-5));
    geometry[0][g] = n.cx;
    geometry[1][g] = n.cy;
    geometry[2][g] = n.cz;
    geometry[3][g] = n.size2;
    geometry[4][g] = n.bmax2;
    if (dipole) {
        TreeDipole& d = dipoles[g];
        d.cx = p.x;
        d.cy = p.y;
        d.cz = p.z;
        d.ax = p.ax;
        d.ay = p.ay;
        d.az = p.az;
        for (int q = 0; q < 9; ++q) d.d[q] = float(m.d[q]);
        // w = eps D: w_x = D_yz - D_zy, w_y = D_zx - D_xz, w_z = D_xy - D_yx.
        d.wx = float(m.d[5] - m.d[7]);
        d.wy = float(m.d[6] - m.d[2]);
        d.wz = float(m.d[1] - m.d[3]);
        d.rho2 = p.rho2;
        d.inv = p.inv;
    }
}

void TreeCode::Build(const SourceSet& src, const UniformGrid& grid, LeafMode mode) {
    leaf = mode;
    geom.Set(grid);
    const std::size_t n = src.size();
    sourceCount = n;
    // 1. Morton keys of the leaf cells, stable sort; outliers last.
    key.resize(n);
    idx.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        geom.Keys(src.x.data(), src.y.data(), src.z.data(), b, e, key.data());
        for (std::size_t i = b; i < e; ++i) idx[i] = std::uint32_t(i);
    });
    RadixSortKeys(key, idx, keyTmp, idxTmp, hist, 3 * geom.depth);
    sorted.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const std::uint32_t j = idx[i];
            sorted[i] = {src.x[j], src.y[j], src.z[j], src.ax[j], src.ay[j], src.az[j], src.rho2[j], src.invRho3[j]};
        }
    });
    inside = std::size_t(std::lower_bound(key.begin(), key.end(), kOutsideKey) - key.begin());
    layers = 0;
    if (inside == 0) {
        nodes.clear();
        return;
    }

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
    ResizeWithHeadroom(nodes, total);  // every field of every node is written below: no clearing
    ResizeWithHeadroom(payload, total);
    ResizeWithHeadroom(mom, total);
    ResizeWithHeadroom(dipoles, dipole ? total : 0);
    // The walk's copy of the geometry by field, padded with zeros for its 8-wide loads of sibling runs.
    for (std::vector<float>& f : geometry) {
        ResizeWithHeadroom(f, total + kGeometryPad);
        std::fill(f.begin() + std::ptrdiff_t(total), f.end(), 0.0f);
    }

    // 3. Bottom-up reduction, each layer in parallel over fixed chunks of cells.
    {
        const std::vector<std::uint32_t>& st = layerStart[0];
        const std::size_t off = layerOffset[0];
        ParallelChunks(st.size() - 1, 512, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) ReduceLeaf(off + c, st[c], st[c + 1]);
        });
    }
    for (int l = 1; l < layers; ++l) {
        const std::vector<std::uint32_t>& st = layerStart[l];
        const std::size_t off = layerOffset[l], childOff = layerOffset[l - 1];
        ParallelChunks(st.size() - 1, 512, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) {
                nodes[off + c].first = std::uint32_t(childOff + st[c]);
                nodes[off + c].countKids = st[c + 1] - st[c];
                ReduceParent(off + c);
            }
        });
    }
    ParallelChunks(total, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t g = b; g < e; ++g) Finish(g);
    });
}

void BuildTree(TreeCode& tree, const SourceSet& src, const UniformGrid& grid, LeafMode leaf) {
    tree.Build(src, grid, leaf);
}

void TreeVelocity(const TreeCode& tree, const SourceSet& src, float theta, const Vec3Array& targets, Vec3Array* u,
                  const std::uint8_t* need, const UniformGrid* nodesOf) {
    if (src.size() != tree.sourceCount) {  // Defensive: the tree belongs to another source set.
        DirectVelocity(src, targets, u);
        return;
    }
    tree.Query(theta, targets, need, nodesOf, u);
}

TreeStats GetTreeStats(const TreeCode& tree) {
    TreeStats s = tree.stats;
    s.nodes = tree.nodes.size();
    s.layers = tree.layers;
    return s;
}

void SetTreeDipole(TreeCode& tree, bool enabled) { tree.dipole = enabled; }

}  // namespace vorton::detail
