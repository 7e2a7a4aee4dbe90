// SPDX-License-Identifier: MIT
// Smagorinsky eddy viscosity on the remesh lattice (formula and sources in remesh_sfs.h). A gather: every
// node sums its own six face fluxes from a copy of the strengths (each face flux is computed identically
// from either side, so they cancel in the total), in parallel over nodes; no races, no thread dependence.
#include "particles/remesh_sfs.h"

#include <algorithm>
#include <array>

#include "core/parallel.h"

namespace vorton::detail {

void SubgridDiffusion(RemeshScratch& rs, const std::uint64_t span[3], double h, double dtr, double cs) {
    const std::size_t m = rs.nodeKey.size();
    if (m == 0 || !(cs > 0) || !(dtr > 0)) return;
    const std::uint64_t stride[3] = {1, span[0], span[0] * span[1]};
    const double scale = cs * cs * h * h * dtr / (h * h);  // (C_s h)^2 dt_r / h^2, times |S|
    constexpr double kCap = 1.0 / 12.0;
    rs.filtered.resize(m);
    ParallelChunks(m, 1024, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q) {
            const std::uint64_t key = rs.nodeKey[q];
            const double* aq = rs.sums[q].a;
            std::array<double, 3> d = {0.0, 0.0, 0.0};
            for (int ax = 0; ax < 3; ++ax) {
                const std::uint64_t coord = (key / stride[ax]) % span[ax];
                for (int side = -1; side <= 1; side += 2) {
                    if ((side < 0 && coord == 0) || (side > 0 && coord + 1 >= span[ax])) continue;
                    const std::uint64_t nk = side < 0 ? key - stride[ax] : key + stride[ax];
                    const std::int64_t found = rs.NodeIndex(nk);
                    if (found < 0) continue;  // no flux to an absent node
                    const std::size_t o = std::size_t(found);
                    const double k = std::min(kCap, scale * 0.5 * (double(rs.strain[q]) + double(rs.strain[o])));
                    const double* ao = rs.sums[o].a;
                    for (int c = 0; c < 3; ++c) d[c] += k * (ao[c] - aq[c]);
                }
            }
            rs.filtered[q] = {aq[0] + d[0], aq[1] + d[1], aq[2] + d[2]};
        }
    });
    ParallelChunks(m, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t q = b; q < e; ++q)
            for (int c = 0; c < 3; ++c) rs.sums[q].a[c] = rs.filtered[q][c];
    });
}

}  // namespace vorton::detail
