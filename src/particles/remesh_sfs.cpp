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

void SubgridDiffusion(RemeshScratch& rs, const std::uint64_t span[3], double h, double dtr, double cs, bool scalars) {
    const std::size_t m = rs.nodeKey.size();
    if (m == 0 || !(cs > 0) || !(dtr > 0)) return;
    const std::uint64_t stride[3] = {1, span[0], span[0] * span[1]};
    const double scale = cs * cs * h * h * dtr / (h * h);  // (C_s h)^2 dt_r / h^2, times |S|
    constexpr double kCap = 1.0 / 12.0;
    rs.filtered.resize(m);
    if (scalars) rs.filteredScalars.resize(m);
    ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            const std::uint64_t key = rs.nodeKey[q];
            const NodeSum& sq = rs.sums[q];
            const double* aq = sq.a;
            std::array<double, 3> d = {0.0, 0.0, 0.0}, ds = {0.0, 0.0, 0.0};
            for (int ax = 0; ax < 3; ++ax) {
                const std::uint64_t coord = (key / stride[ax]) % span[ax];
                for (int side = -1; side <= 1; side += 2) {
                    if ((side < 0 && coord == 0) || (side > 0 && coord + 1 >= span[ax])) continue;
                    const std::uint64_t nk = side < 0 ? key - stride[ax] : key + stride[ax];
                    const std::int64_t found = rs.NodeIndex(nk);
                    if (found < 0) continue;  // no flux to an absent node
                    const std::size_t o = std::size_t(found);
                    const double nu = scale * 0.5 * (double(rs.strain[q]) + double(rs.strain[o]));
                    const double k = std::min(kCap, nu);
                    const NodeSum& so = rs.sums[o];
                    for (int c = 0; c < 3; ++c) d[c] += k * (so.a[c] - aq[c]);
                    if (scalars) {
                        const double ks = std::min(kCap, nu / kTurbulentPrandtl);
                        ds[0] += ks * (so.heat - sq.heat);
                        ds[1] += ks * (so.fuel - sq.fuel);
                        ds[2] += ks * (so.flame - sq.flame);
                    }
                }
            }
            rs.filtered[q] = {aq[0] + d[0], aq[1] + d[1], aq[2] + d[2]};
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
