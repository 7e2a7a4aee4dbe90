// SPDX-License-Identifier: MIT
// Remeshing onto a lattice with M4' (formulas and sources in remesh.h).
//
// Deterministic and race-free by a gather: vortons are sorted by the first lattice node of their support
// (key, then id), and every node sums the vortons of the 4 x 4 x 4 cells that reach it, cells and vortons
// in ascending order, in parallel over nodes. Nothing depends on the thread count.
#include "particles/remesh.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <oneapi/tbb/parallel_sort.h>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "grid/uniform_grid.h"
#include "particles/remesh_sfs.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
// Per axis at most 2^20 lattice nodes: keys fit 60 bits. When the vortons span more (a stray vorton a
// million spacings away), those outside the velocity grid are left as they are and the bulk is remeshed
// (RemeshReport::skipped counts them; all of them when even the bulk spans more).
constexpr std::int64_t kMaxSpan = std::int64_t(1) << 20;

using NodeSum = RemeshScratch::NodeSum;
// Dense key -> index tables when the lattice box has at most kDenseFactor nodes per node of the support
// cells (at least kDenseMin, at most kDenseMax: 2 x 128 MB of int32 would be too much to clear).
constexpr std::uint64_t kDenseMin = std::uint64_t(1) << 16, kDenseFactor = 16, kDenseMax = std::uint64_t(1) << 24;

}  // namespace

float M4Prime(float t) {
    const float a = std::fabs(t);
    if (a < 1.0f) return 1.0f - 2.5f * a * a + 1.5f * a * a * a;
    if (a < 2.0f) return 0.5f * (2.0f - a) * (2.0f - a) * (1.0f - a);
    return 0.0f;
}

RemeshReport RemeshIfDue(const Settings& set, std::uint64_t step, float dt, VelocityContext* vc,
                         VortonSet& vortons, RemeshScratch& rs, RemeshState* state, double emitted,
                         const SolidTest* solid) {
    const int k = set.remeshInterval;
    if (k <= 0 || (step + 1) % std::uint64_t(k) != 0) return {};
    return Remesh(set, vortons, rs, float(k) * dt, vc, state, emitted, solid);
}

namespace {

/// Smagorinsky's rate |S| = sqrt(2 S_ij S_ij), S the symmetric part of the velocity gradient J (1/s).
double SmagorinskyRate(const float* J) {
    double ss = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double sij = 0.5 * (double(J[3 * i + j]) + double(J[3 * j + i]));
            ss += sij * sij;
        }
    return std::sqrt(2.0 * ss);
}

/// WALE's rate (Nicoud & Ducros 1999), OP = (Sd:Sd)^(3/2) / ((S:S)^(5/2) + (Sd:Sd)^(5/4)), Sd the traceless
/// symmetric part of g^2 (g = J): zero in pure shear and in pure rotation, so a laminar vortex core gets
/// no eddy viscosity while a three-dimensional, disordered field does (1/s; square roots only: the same
/// bits on every platform).
double WaleRate(const float* J) {
    double g[9], g2[9];
    for (int k = 0; k < 9; ++k) g[k] = J[k];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double acc = 0;
            for (int k = 0; k < 3; ++k) acc += g[3 * i + k] * g[3 * k + j];
            g2[3 * i + j] = acc;
        }
    const double tr = (g2[0] + g2[4] + g2[8]) / 3.0;
    double ss = 0, dd = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const double sij = 0.5 * (g[3 * i + j] + g[3 * j + i]);
            const double dij = 0.5 * (g2[3 * i + j] + g2[3 * j + i]) - (i == j ? tr : 0.0);
            ss += sij * sij;
            dd += dij * dij;
        }
    const double den = ss * ss * std::sqrt(ss) + dd * std::sqrt(std::sqrt(dd));
    return den > 0 ? dd * std::sqrt(dd) / den : 0.0;
}

/// The automatic lattice spacing: the cell of one mean vorton volume, cbrt(mean 4/3 pi r^3).
double AutoSpacing(const VortonSet& s) {
    const double sumR3 = ReduceHalving<double>(
        0, s.Count(), 4096,
        [&](std::size_t b, std::size_t e) {
            double acc = 0;
            for (std::size_t i = b; i < e; ++i) acc += double(s.radius[i]) * s.radius[i] * s.radius[i];
            return acc;
        },
        [](double a, double c) { return a + c; });
    return Cbrt(4.0 / 3.0 * kPi * sumR3 / double(s.Count()));  // own IEEE-only cbrt: same bits everywhere
}

/// The lattice of spacing h: box, support cells, nodes, M4' weights and node sums, then the
/// lattice filter and the SFS model, into rs, from the vortons with outside[i] == 0 (all when outside is
/// empty). False when they span more than the addressable lattice.
bool BuildLattice(const Settings& set, const VortonSet& s, RemeshScratch& rs, double h, float sfsTime,
                  VelocityContext* vc, const std::vector<std::uint8_t>& outside) {
    const std::size_t n = s.Count();
    const bool heat = s.Has(VortonSet::kTemperature), fuel = s.Has(VortonSet::kFuel), ages = s.HasAges();
    const float hf = float(h);
    const float invH = 1.0f / hf;

    // First node of each vorton's support per axis: floor(x / h) - 1 (M4' reaches 2 spacings each way).
    rs.base.resize(3 * n);
    struct Box {
        std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX}, hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
        float pmin[3] = {INFINITY, INFINITY, INFINITY}, pmax[3] = {-INFINITY, -INFINITY, -INFINITY};
    };
    const Box box = ReduceHalving<Box>(
        0, n, 4096,
        [&](std::size_t b, std::size_t e) {
            Box bx;
            for (std::size_t i = b; i < e; ++i) {
                const float p[3] = {s.pos.x[i], s.pos.y[i], s.pos.z[i]};
                for (int a = 0; a < 3; ++a) {
                    const double t = std::floor(double(p[a] * invH));
                    // Out of any addressable range: clamp, the span test below refuses the remesh.
                    const std::int64_t c = t < -4e15 ? std::int64_t(-4e15) : t > 4e15 ? std::int64_t(4e15) : std::int64_t(t);
                    rs.base[3 * i + a] = c - 1;
                    if (!outside.empty() && outside[i]) continue;
                    bx.lo[a] = std::min(bx.lo[a], c - 1);
                    bx.hi[a] = std::max(bx.hi[a], c - 1);
                    bx.pmin[a] = std::min(bx.pmin[a], p[a]);
                    bx.pmax[a] = std::max(bx.pmax[a], p[a]);
                }
            }
            return bx;
        },
        [](Box l, const Box& r) {
            for (int a = 0; a < 3; ++a) {
                l.lo[a] = std::min(l.lo[a], r.lo[a]);
                l.hi[a] = std::max(l.hi[a], r.hi[a]);
                l.pmin[a] = std::min(l.pmin[a], r.pmin[a]);
                l.pmax[a] = std::max(l.pmax[a], r.pmax[a]);
            }
            return l;
        });
    // A flat axis: every vorton at one coordinate (a planar sheet). The lattice is 2-D there: the vortons
    // keep that coordinate, and neither the filter nor the SFS model spreads them off the plane.
    for (int a = 0; a < 3; ++a) {
        rs.flat[a] = box.pmin[a] == box.pmax[a];
        rs.flatAt[a] = box.pmin[a];
    }
    std::uint64_t* span = rs.span;
    for (int a = 0; a < 3; ++a) {
        const std::int64_t sp = box.hi[a] - box.lo[a] + 4;
        if (sp > kMaxSpan) return false;
        span[a] = std::uint64_t(sp);
        rs.lo[a] = box.lo[a];
        rs.hi[a] = box.hi[a];
    }
    auto keyOf = [&](std::int64_t i, std::int64_t j, std::int64_t k) { return rs.Key(i, j, k); };
    auto nodeOf = [&](std::uint64_t key) { return rs.NodeOf(key); };

    // Vortons sorted by support cell (key, then id: a total order, so any sort gives the same result).
    if (outside.empty()) {
        rs.sorted.resize(n);
        ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i)
                rs.sorted[i] = {keyOf(rs.base[3 * i], rs.base[3 * i + 1], rs.base[3 * i + 2]), std::uint32_t(i)};
        });
    } else {
        rs.sorted.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (!outside[i])
                rs.sorted.push_back({keyOf(rs.base[3 * i], rs.base[3 * i + 1], rs.base[3 * i + 2]), std::uint32_t(i)});
    }
    const std::size_t inLattice = rs.sorted.size();
    if (inLattice == 0) return false;
    tbb::parallel_sort(rs.sorted.begin(), rs.sorted.end());
    rs.cellKey.clear();
    rs.cellStart.clear();
    for (std::size_t i = 0; i < inLattice; ++i)
        if (i == 0 || rs.sorted[i].key != rs.sorted[i - 1].key) {
            rs.cellKey.push_back(rs.sorted[i].key);
            rs.cellStart.push_back(std::uint32_t(i));
        }
    rs.cellStart.push_back(std::uint32_t(inLattice));
    const std::size_t cells = rs.cellKey.size();

    // The lattice nodes any vorton reaches: each support cell's 4 x 4 x 4 nodes, in key order. A box of at
    // most kDenseFactor nodes per support-cell node gets dense key -> index tables (O(1) lookups below);
    // a larger one (a stray vorton far from the rest) sorts the keys and searches them.
    const std::uint64_t total = span[0] * span[1] * span[2];
    rs.dense = total <= std::max<std::uint64_t>(kDenseMin, kDenseFactor * 64 * cells) && total <= kDenseMax;
    auto forCellNodes = [&](std::size_t c, auto&& f) {
        const std::uint32_t p = rs.sorted[rs.cellStart[c]].id;
        const std::int64_t i0 = rs.base[3 * p], j0 = rs.base[3 * p + 1], k0 = rs.base[3 * p + 2];
        for (int dk = 0; dk < 4; ++dk)
            for (int dj = 0; dj < 4; ++dj)
                for (int di = 0; di < 4; ++di) f(keyOf(i0 + di, j0 + dj, k0 + dk));
    };
    if (rs.dense) {
        rs.cellAt.assign(total, -1);
        rs.nodeAt.assign(total, -1);
        for (std::size_t c = 0; c < cells; ++c) {
            rs.cellAt[rs.cellKey[c]] = std::int32_t(c);
            forCellNodes(c, [&](std::uint64_t key) { rs.nodeAt[key] = 0; });
        }
        rs.nodeKey.clear();
        for (std::uint64_t key = 0; key < total; ++key)
            if (rs.nodeAt[key] == 0) {
                rs.nodeAt[key] = std::int32_t(rs.nodeKey.size());
                rs.nodeKey.push_back(key);
            }
    } else {
        rs.nodeKey.resize(64 * cells);
        ParallelChunks(cells, 1024, [&](std::size_t b, std::size_t e) {
            for (std::size_t c = b; c < e; ++c) {
                std::size_t o = 64 * c;
                forCellNodes(c, [&](std::uint64_t key) { rs.nodeKey[o++] = key; });
            }
        });
        tbb::parallel_sort(rs.nodeKey.begin(), rs.nodeKey.end());
        rs.nodeKey.erase(std::unique(rs.nodeKey.begin(), rs.nodeKey.end()), rs.nodeKey.end());
    }
    const std::size_t m = rs.nodeKey.size();

    // The 4 M4' weights per axis of every vorton (node base + 0..3), and its volume.
    rs.weights.resize(13 * n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float x[3] = {s.pos.x[p], s.pos.y[p], s.pos.z[p]};
            for (int a = 0; a < 3; ++a)
                for (int d = 0; d < 4; ++d)
                    rs.weights[13 * p + 4 * a + d] =
                        rs.flat[a] ? (d == 1 ? 1.0f : 0.0f) : M4Prime((float(rs.base[3 * p + a] + d) * hf - x[a]) * invH);
            const float r = s.radius[p];
            rs.weights[13 * p + 12] = float(4.0 / 3.0 * kPi) * r * r * r;
        }
    });

    // Node sums, plane by plane of nodes (k): plane k takes the vortons whose support starts at k-3..k, a
    // contiguous range of the sorted vortons, each adding to its 16 nodes of the plane. Every node thus
    // sums its vortons in sorted order (support cell key, then id), as a gather over the 64 support cells
    // around it would, with the same products: the same bits, without 64 cell lookups per node (a remesh
    // of the 2000-vorton ring of the reference load: 2.0 -> 1.57 ms). Planes are independent: no races.
    rs.sums.assign(m, {});
    const float T0 = set.ambientTemperature;
    const std::uint64_t plane = span[0] * span[1];
    auto firstSorted = [&](std::uint64_t key) {  // first sorted vorton whose support cell key is >= key
        return std::size_t(std::lower_bound(rs.sorted.begin(), rs.sorted.begin() + std::ptrdiff_t(inLattice), key,
                                            [](const RemeshScratch::Keyed& v, std::uint64_t k) { return v.key < k; }) -
                           rs.sorted.begin());
    };
    ParallelChunks(std::size_t(span[2]), 1, [&](std::size_t kb, std::size_t ke) {
        for (std::size_t kp = kb; kp < ke; ++kp) {
            const std::int64_t k = std::int64_t(kp) + rs.lo[2];
            const std::size_t v0 = firstSorted(kp >= 3 ? (kp - 3) * plane : 0), v1 = firstSorted((kp + 1) * plane);
            for (std::size_t sl = v0; sl < v1; ++sl) {
                const std::uint32_t p = rs.sorted[sl].id;
                const float* wp = &rs.weights[13 * p];
                const std::int64_t i0 = rs.base[3 * p], j0 = rs.base[3 * p + 1];
                const float wk = wp[8 + (k - rs.base[3 * p + 2])];
                const double vol = wp[12];
                for (int dj = 0; dj < 4; ++dj)
                    for (int di = 0; di < 4; ++di) {
                        const float w = wp[di] * wp[4 + dj] * wk;
                        if (w == 0.0f) continue;
                        NodeSum& sum = rs.sums[std::size_t(rs.NodeIndex(keyOf(i0 + di, j0 + dj, k)))];
                        const double vw = double(w) * vol;  // V_p W
                        sum.a[0] += vw * s.vort.x[p];
                        sum.a[1] += vw * s.vort.y[p];
                        sum.a[2] += vw * s.vort.z[p];
                        if (heat) sum.heat += vw * double(s.temperature[p] - T0);
                        if (fuel) {
                            sum.fuel += vw * s.fuel[p];
                            sum.flame += vw * s.flame[p];
                        }
                        const double aw = std::fabs(double(w));
                        sum.w += aw;
                        sum.vel[0] += aw * s.vel.x[p];
                        sum.vel[1] += aw * s.vel.y[p];
                        sum.vel[2] += aw * s.vel.z[p];
                        if (ages) {
                            sum.age += aw * s.age[p];
                            if (s.lifetime[p] > 0.0f) {
                                sum.wLife += aw;
                                sum.life += aw * s.lifetime[p];
                            }
                        }
                    }
            }
        }
    });

    // Lattice filter (Settings::remeshFilter = s): per axis omega_n -= (s / 16) delta^4 omega_n, the
    // fourth difference (1, -4, 6, -4, 1) along the axis, absent nodes reading 0. It multiplies a mode of
    // wavenumber k by 1 - s sin^4(k h / 2): the lattice-scale noise (k h = pi) by 1 - s, a core of two
    // spacings (k h ~ 0.5) by 1 - 0.0024 s, so it removes the particle-scale noise that stretching
    // amplifies (docs/robustness.md) and barely touches the resolved flow. A gather into a copy: no races.
    if (set.remeshFilter > 0.0f) {
        const double c = double(set.remeshFilter) / 16.0;
        const std::uint64_t stride[3] = {1, span[0], span[0] * span[1]};
        for (int ax = 0; ax < 3; ++ax) {
            if (rs.flat[ax]) continue;
            rs.filtered.resize(m);
            ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
                for (std::size_t q = b; q < e; ++q) {
                    const std::uint64_t key = rs.nodeKey[q];
                    const std::uint64_t coord = (key / stride[ax]) % span[ax];
                    double nb[3][5];
                    for (int d = -2; d <= 2; ++d) {
                        const std::int64_t cd = std::int64_t(coord) + d;
                        const NodeSum* hit = nullptr;
                        if (d == 0) {
                            hit = &rs.sums[q];
                        } else if (cd >= 0 && cd < std::int64_t(span[ax])) {
                            const std::uint64_t nk = std::uint64_t(std::int64_t(key) + d * std::int64_t(stride[ax]));
                            const std::int64_t o = rs.NodeIndex(nk);
                            if (o >= 0) hit = &rs.sums[std::size_t(o)];
                        }
                        for (int comp = 0; comp < 3; ++comp) nb[comp][d + 2] = hit ? hit->a[comp] : 0.0;
                    }
                    std::array<double, 3> out;
                    for (int comp = 0; comp < 3; ++comp) {
                        const double* v = nb[comp];
                        out[comp] = v[2] - c * (v[0] - 4.0 * v[1] + 6.0 * v[2] - 4.0 * v[3] + v[4]);
                    }
                    rs.filtered[q] = out;
                }
            });
            ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
                for (std::size_t q = b; q < e; ++q)
                    for (int comp = 0; comp < 3; ++comp) rs.sums[q].a[comp] = rs.filtered[q][comp];
            });
        }
    }

    // Subgrid-scale eddy viscosity (remesh_sfs.h), |S| from the node Jacobian at each lattice node.
    if (set.smagorinsky > 0.0f && sfsTime > 0.0f) {
        rs.strain.resize(m);
        if (vc && vc->hasNodeVelocity && !vc->hasNodeJacobian) {
            NodeJacobian(vc->velocityGrid, vc->nodeVelocity, vc->nodeJacobian);
            vc->hasNodeJacobian = true;
        }
        const bool jac = vc && vc->hasNodeJacobian;
        ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
            float J[9];
            for (std::size_t q = b; q < e; ++q) {
                const std::uint64_t key = rs.nodeKey[q];
                const RemeshScratch::Node nd = nodeOf(key);
                const Vec3 x = rs.NodePosition(nd, hf);
                if (jac && vc->velocityGrid.Contains(x)) {
                    InterpolateJacobian(vc->velocityGrid, vc->nodeJacobian, x, J);
                    rs.strain[q] = float(set.sfsModel == SfsModel::Wale ? WaleRate(J) : SmagorinskyRate(J));
                } else {
                    const double* a = rs.sums[q].a;
                    rs.strain[q] = float(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / (h * h * h));
                }
            }
        });
        SubgridDiffusion(rs, span, h, double(sfsTime), double(set.smagorinsky), heat || fuel,
                         set.sfsModel == SfsModel::Vms);
    }
    return true;
}

/// Population control: marks rs.keep (a node stays when, in some channel, it is above the threshold and
/// outside the droppable tail) and returns the count kept.
std::size_t MarkKept(const Settings& set, bool heat, bool fuel, float hf, const SolidTest* solid, RemeshScratch& rs,
                     std::size_t* inside) {
    const std::size_t m = rs.nodeKey.size();
    rs.keep.assign(m, 0);
    auto markKept = [&](auto magnitude) {
        rs.ranked.resize(m);
        ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t q = b; q < e; ++q) rs.ranked[q] = {magnitude(rs.sums[q]), std::uint32_t(q)};
        });
        // Totals in node order (serial: deterministic), the reference Sum m^2 / Sum m.
        double m1 = 0, m2 = 0;
        for (std::size_t q = 0; q < m; ++q) {
            m1 += rs.ranked[q].value;
            m2 += rs.ranked[q].value * rs.ranked[q].value;
        }
        if (!(m1 > 0)) return;
        const double cut = double(set.remeshThreshold) * (m2 / m1);
        // Ascending magnitude, ties by node (lattice key order): a total order, so any sort agrees.
        tbb::parallel_sort(rs.ranked.begin(), rs.ranked.end());
        const double budget = double(set.remeshDropFraction) * m1;
        double dropped = 0;
        std::size_t q = 0;
        for (; q < m; ++q) {
            const double v = rs.ranked[q].value;
            if (v >= cut && dropped + v > budget) break;
            dropped += v;
        }
        for (; q < m; ++q) rs.keep[rs.ranked[q].id] = 1;
    };
    markKept([](const NodeSum& v) { return std::sqrt(v.a[0] * v.a[0] + v.a[1] * v.a[1] + v.a[2] * v.a[2]); });
    if (heat) markKept([](const NodeSum& v) { return std::fabs(v.heat); });
    if (fuel) {
        markKept([](const NodeSum& v) { return std::fabs(v.fuel); });
        markKept([](const NodeSum& v) { return std::fabs(v.flame); });
    }
    // Nodes inside a body are dropped (RemeshIfDue, `solid`); a pure test of the node position: no order.
    *inside = 0;
    if (solid && *solid)
        for (std::size_t q = 0; q < m; ++q) {
            if (!rs.keep[q]) continue;
            const RemeshScratch::Node nd = rs.NodeOf(rs.nodeKey[q]);
            if ((*solid)(Vec3{float(nd.i) * hf, float(nd.j) * hf, float(nd.k) * hf})) {
                rs.keep[q] = 0;
                ++*inside;
            }
        }
    std::size_t kept = 0;
    for (std::size_t q = 0; q < m; ++q) kept += rs.keep[q];
    return kept;
}

}  // namespace

RemeshReport Remesh(const Settings& set, VortonSet& s, RemeshScratch& rs, float sfsTime, VelocityContext* vc,
                    RemeshState* state, double emitted, const SolidTest* solid) {
    RemeshReport rep;
    const std::size_t n = s.Count();
    rep.before = n;
    if (n == 0) return rep;
    const bool heat = s.Has(VortonSet::kTemperature), fuel = s.Has(VortonSet::kFuel), ages = s.HasAges();
    // Spacing: given, or the cell of one mean vorton volume; coarsened while the growth cap is exceeded.
    double h = set.remeshSpacing > 0 ? double(set.remeshSpacing) : AutoSpacing(s);
    std::size_t allowed = SIZE_MAX;
    const bool capped = set.remeshGrowth > 0 && state;
    if (capped) {
        const double g = set.remeshGrowth;
        if (state->budget == 0) state->budget = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(g * double(n))));
        allowed = std::size_t(std::min(4e18, double(state->budget) + std::ceil(g * std::max(0.0, emitted))));
        h = std::max(h, state->spacing);
    }
    std::size_t kept = 0;
    rs.outside.clear();
    for (int attempt = 0;; ++attempt) {
        if (!BuildLattice(set, s, rs, h, sfsTime, vc, rs.outside)) {
            // Spread beyond the addressable lattice (a stray vorton far from the rest): the vortons outside
            // the velocity grid, which the grid fit already left to direct summation as outliers, stay as
            // they are and the bulk is remeshed; when that fails too, nobody is.
            if (rs.outside.empty() && vc && vc->grid.NodeCount() > 0) {
                rs.outside.resize(n);
                std::size_t out = 0;
                for (std::size_t i = 0; i < n; ++i) {
                    rs.outside[i] = vc->grid.Contains(s.pos.get(i)) ? 0 : 1;
                    out += rs.outside[i];
                }
                if (out > 0 && out < n) {
                    --attempt;
                    continue;
                }
            }
            rep.skipped = n;
            return rep;
        }
        kept = MarkKept(set, heat, fuel, float(h), solid, rs, &rep.solid);
        if (kept <= allowed || attempt == 2) break;
        // 2 % beyond the estimate: the kept count falls a little slower than the cell volume grows.
        h *= Cbrt(double(kept) / double(allowed)) * 1.02;
        ++rep.coarsened;
    }
    if (capped && rep.coarsened > 0) state->spacing = h;
    const float hf = float(h), T0 = set.ambientTemperature;
    rep.spacing = hf;
    const std::size_t m = rs.nodeKey.size();
    rep.nodes = m;
    // A fixed capacity (or the growth cap after the last coarsening) bounds the population: the weakest
    // kept nodes (by vorticity) go first.
    std::size_t outliers = 0;
    for (std::uint8_t f : rs.outside) outliers += f;
    rep.skipped = outliers;
    const std::size_t cap = std::min<std::size_t>(
        set.maxVortons ? set.maxVortons - std::min<std::size_t>(outliers, set.maxVortons) : SIZE_MAX, allowed);
    if (kept > cap) {
        rs.order.clear();
        for (std::size_t q = 0; q < m; ++q)
            if (rs.keep[q]) rs.order.push_back(std::uint32_t(q));
        auto mag = [&](std::uint32_t q) {
            const NodeSum& v = rs.sums[q];
            return v.a[0] * v.a[0] + v.a[1] * v.a[1] + v.a[2] * v.a[2];
        };
        std::sort(rs.order.begin(), rs.order.end(), [&](std::uint32_t a, std::uint32_t c) {
            const double ma = mag(a), mc = mag(c);
            return ma < mc || (ma == mc && a < c);
        });
        for (std::size_t t = 0; t < kept - cap; ++t) rs.keep[rs.order[t]] = 0;
        kept = cap;
    }

    // The new vortons, in lattice key order, written over the old arrays (within the reserved capacity).
    rs.index.clear();
    for (std::size_t q = 0; q < m; ++q)
        if (rs.keep[q]) rs.index.push_back(std::uint32_t(q));
    const float radius = float(h * Cbrt(3.0 / (4.0 * kPi)));
    // Volume of the new vortons in the units the kernels use (4/3 pi r^3 with the float radius), so that
    // omega V reproduces alpha.
    const double newVol = 4.0 / 3.0 * kPi * double(radius) * radius * radius;
    s.MakeReplacement(rs.next, kept + outliers);
    VortonSet& o = rs.next;
    if (outliers > 0) {  // after the lattice's vortons, as they were (every state channel)
        std::size_t t = kept;
        for (std::size_t i = 0; i < n; ++i) {
            if (!rs.outside[i]) continue;
            o.ForEachPresent([&](int c, const ChannelInfo& info, ChannelArrays a) {
                if (info.kind != ChannelKind::kState) return;
                const ChannelArrays from = s.Arrays(c);
                for (int k = 0; k < a.components; ++k) (*a.c[k])[t] = (*from.c[k])[i];
            });
            ++t;
        }
    }
    ParallelChunks(kept, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e; ++t) {
            const std::uint32_t q = rs.index[t];
            const std::uint64_t key = rs.nodeKey[q];
            const auto [i, j, k] = rs.NodeOf(key);
            const NodeSum& v = rs.sums[q];
            o.pos.set(t, rs.NodePosition({i, j, k}, hf));
            o.vort.set(t, {float(v.a[0] / newVol), float(v.a[1] / newVol), float(v.a[2] / newVol)});
            o.radius[t] = radius;
            const double iw = v.w > 0 ? 1.0 / v.w : 0.0;
            o.vel.set(t, {float(v.vel[0] * iw), float(v.vel[1] * iw), float(v.vel[2] * iw)});
            if (heat) o.temperature[t] = std::max(float(T0 + v.heat / newVol), 1e-3f * T0);
            if (fuel) {
                const float f = std::clamp(float(v.fuel / newVol), 0.0f, 1.0f);
                o.fuel[t] = f;
                o.flame[t] = std::clamp(float(v.flame / newVol), 0.0f, 1.0f - f);
            }
            if (ages) {
                o.age[t] = float(v.age * iw);
                o.lifetime[t] = v.wLife > 0 ? float(v.life / v.wLife) : 0.0f;
            }
        }
    });
    s.Replace(rs.next);  // the heat residual and the jerk history restart (their remesh policy)
    rep.ran = true;
    rep.after = kept + outliers;
    return rep;
}

}  // namespace vorton::detail
