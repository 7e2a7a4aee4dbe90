// SPDX-License-Identifier: MIT
// Smagorinsky eddy viscosity on the remesh lattice (formula and sources in remesh_sfs.h). A gather: every
// node sums its own six face fluxes from a copy of the strengths (each face flux is computed identically
// from either side, so they cancel in the total), in parallel over nodes; no races, no thread dependence.
#include "particles/remesh_sfs.h"

#include <algorithm>
#include <array>

#include "core/parallel.h"

namespace vorton::detail {

namespace {
// Turbulent Prandtl (and Schmidt) number of the eddy diffusivity of heat, fuel and flame: kappa_t = nu_t /
// Pr_t. 0.7 is the usual constant of Smagorinsky LES of buoyant flows (e.g. Eidson 1985; Deardorff 1972
// used 1/3 to 1); between 0.3 and 1 in the literature.
constexpr double kTurbulentPrandtl = 0.7;
using NodeSum = RemeshScratch::NodeSum;
}  // namespace

namespace {

// The small-scale part of every channel (vorticity strength, heat, fuel, flame) of the lattice nodes:
// v' = v - F v with F the tensor-product (1, 2, 1) / 4 filter, applied as one pass per axis (absent nodes
// read 0: the field ends there). Its symbol is 1 - prod_axes cos^2(k h / 2): 1 at the lattice scale, 0.06 for
// a core of two spacings (k h ~ 0.5). Gathers into copies: no races.
void SmallScalePart(RemeshScratch& rs, const std::uint64_t span[3], bool scalars) {
    const std::size_t m = rs.nodeKey.size();
    const std::uint64_t stride[3] = {1, span[0], span[0] * span[1]};
    rs.small.resize(m);
    rs.smallPass.resize(m);
    ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            const NodeSum& sq = rs.sums[q];
            rs.small[q] = {sq.a[0], sq.a[1], sq.a[2], scalars ? sq.heat : 0.0, scalars ? sq.fuel : 0.0,
                           scalars ? sq.flame : 0.0};
        }
    });
    for (int ax = 0; ax < 3; ++ax) {
        if (rs.flat[ax]) continue;  // a planar sheet: F is the identity across it
        ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
            for (std::size_t q = b; q < e; ++q) {
                const std::uint64_t key = rs.nodeKey[q];
                const std::uint64_t coord = (key / stride[ax]) % span[ax];
                const std::int64_t lo = coord > 0 ? rs.NodeIndex(key - stride[ax]) : -1;
                const std::int64_t hi = coord + 1 < span[ax] ? rs.NodeIndex(key + stride[ax]) : -1;
                std::array<double, 6> out;
                for (int c = 0; c < 6; ++c) {
                    const double l = lo >= 0 ? rs.small[std::size_t(lo)][c] : 0.0;
                    const double r = hi >= 0 ? rs.small[std::size_t(hi)][c] : 0.0;
                    out[c] = 0.25 * l + 0.5 * rs.small[q][c] + 0.25 * r;
                }
                rs.smallPass[q] = out;
            }
        });
        rs.small.swap(rs.smallPass);
    }
    // rs.small holds F v: v' = v - F v.
    ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            const NodeSum& sq = rs.sums[q];
            const double v[6] = {sq.a[0], sq.a[1], sq.a[2], scalars ? sq.heat : 0.0, scalars ? sq.fuel : 0.0,
                                 scalars ? sq.flame : 0.0};
            for (int c = 0; c < 6; ++c) rs.small[q][c] = v[c] - rs.small[q][c];
        }
    });
}

}  // namespace

void SubgridDiffusion(RemeshScratch& rs, const std::uint64_t span[3], double h, double dtr, double cs, bool scalars,
                      bool smallScales) {
    const std::size_t m = rs.nodeKey.size();
    if (m == 0 || !(cs > 0) || !(dtr > 0)) return;
    const std::uint64_t stride[3] = {1, span[0], span[0] * span[1]};
    const double scale = cs * cs * h * h * dtr / (h * h);  // (C_s h)^2 dt_r / h^2, times |S|
    constexpr double kCap = 1.0 / 12.0;
    if (smallScales) SmallScalePart(rs, span, scalars);
    // The field the fluxes diffuse: the whole of it, or its small-scale part (vms).
    auto field = [&](std::size_t q, int c) {
        if (smallScales) return rs.small[q][c];
        const NodeSum& n = rs.sums[q];
        return c < 3 ? n.a[c] : c == 3 ? n.heat : c == 4 ? n.fuel : n.flame;
    };
    rs.filtered.resize(m);
    if (scalars) rs.filteredScalars.resize(m);
    ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            const std::uint64_t key = rs.nodeKey[q];
            const NodeSum& sq = rs.sums[q];
            std::array<double, 3> d = {0.0, 0.0, 0.0}, ds = {0.0, 0.0, 0.0};
            for (int ax = 0; ax < 3; ++ax) {
                if (rs.flat[ax]) continue;  // no flux off a planar sheet
                const std::uint64_t coord = (key / stride[ax]) % span[ax];
                for (int side = -1; side <= 1; side += 2) {
                    if ((side < 0 && coord == 0) || (side > 0 && coord + 1 >= span[ax])) continue;
                    const std::uint64_t nk = side < 0 ? key - stride[ax] : key + stride[ax];
                    const std::int64_t found = rs.NodeIndex(nk);
                    if (found < 0) continue;  // no flux to an absent node
                    const std::size_t o = std::size_t(found);
                    const double nu = scale * 0.5 * (double(rs.strain[q]) + double(rs.strain[o]));
                    const double k = std::min(kCap, nu);
                    for (int c = 0; c < 3; ++c) d[c] += k * (field(o, c) - field(q, c));
                    if (scalars) {
                        const double ks = std::min(kCap, nu / kTurbulentPrandtl);
                        for (int c = 0; c < 3; ++c) ds[c] += ks * (field(o, 3 + c) - field(q, 3 + c));
                    }
                }
            }
            rs.filtered[q] = {sq.a[0] + d[0], sq.a[1] + d[1], sq.a[2] + d[2]};
            if (scalars) rs.filteredScalars[q] = {sq.heat + ds[0], sq.fuel + ds[1], sq.flame + ds[2]};
        }
    });
    ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            NodeSum& sq = rs.sums[q];
            for (int c = 0; c < 3; ++c) sq.a[c] = rs.filtered[q][c];
            if (scalars) {
                sq.heat = rs.filteredScalars[q][0];
                sq.fuel = rs.filteredScalars[q][1];
                sq.flame = rs.filteredScalars[q][2];
            }
        }
    });
}

}  // namespace vorton::detail
