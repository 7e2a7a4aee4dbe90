// SPDX-License-Identifier: MIT
// The SFS eddy viscosity of the remesh lattice (particles/remesh_sfs.h): the face-flux form keeps every
// channel's total, with holes in the lattice too; on a Fourier mode the Smagorinsky update is the discrete
// Laplacian's symbol -4 k sin^2(k h / 2); the small-scale (vms) form multiplies it by the small-scale part of
// the (1, 2, 1) / 4 filter, sin^2(k h / 2): the same at the lattice scale, 16x weaker on a core of two
// spacings. Bounds: rounding of sums of O(100) doubles (1e-12 relative), or the exact symbols to 1e-12.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "particles/remesh_sfs.h"

using namespace vorton;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A lattice box nx x ny x nz with every node present except those `hole` rejects; strain |S| = 1 everywhere.
template <class Hole, class Field>
detail::RemeshScratch Lattice(int nx, int ny, int nz, Hole hole, Field field) {
    detail::RemeshScratch rs;
    rs.span[0] = std::uint64_t(nx);
    rs.span[1] = std::uint64_t(ny);
    rs.span[2] = std::uint64_t(nz);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                if (hole(i, j, k)) continue;
                rs.nodeKey.push_back(rs.Key(i, j, k));
                detail::RemeshScratch::NodeSum s;
                field(i, j, k, &s);
                rs.sums.push_back(s);
                rs.strain.push_back(1.0f);
            }
    return rs;  // keys ascending (k, j, i order): the binary-search lookup of NodeIndex applies
}

struct Totals {
    double a[3] = {0, 0, 0}, heat = 0;
};

Totals Sum(const detail::RemeshScratch& rs) {
    Totals t;
    for (const auto& s : rs.sums) {
        for (int c = 0; c < 3; ++c) t.a[c] += s.a[c];
        t.heat += s.heat;
    }
    return t;
}

// Deterministic pseudo-random values in [-1, 1].
double Hash(int i, int j, int k, int c) {
    std::uint32_t x = std::uint32_t(i * 73856093) ^ std::uint32_t(j * 19349663) ^ std::uint32_t(k * 83492791) ^
                      std::uint32_t(c * 2654435761u);
    x ^= x >> 13;
    x *= 0x5bd1e995u;
    x ^= x >> 15;
    return double(x % 20001u) / 10000.0 - 1.0;
}

}  // namespace

TEST(RemeshSfs, EveryModelKeepsTheTotalsWithHolesInTheLattice) {
    for (const bool small : {false, true}) {
        auto rs = Lattice(
            9, 8, 7, [](int i, int j, int k) { return (i * 7 + j * 3 + k) % 5 == 0; },
            [](int i, int j, int k, detail::RemeshScratch::NodeSum* s) {
                for (int c = 0; c < 3; ++c) s->a[c] = Hash(i, j, k, c);
                s->heat = Hash(i, j, k, 3);
            });
        const Totals before = Sum(rs);
        const auto first = rs.sums[17];
        // (C h)^2 dt |S| / h^2 = 0.05 per face: below the 1/12 cap, so the update is the plain flux form.
        detail::SubgridDiffusion(rs, rs.span, 0.1, 0.05 / (0.5 * 0.5), 0.5, true, small);
        const Totals after = Sum(rs);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(after.a[c], before.a[c], 1e-12 * 400) << "small " << small;
        EXPECT_NEAR(after.heat, before.heat, 1e-12 * 400) << "small " << small;
        EXPECT_NE(rs.sums[17].a[0], first.a[0]) << "the update changed nothing";
    }
}

TEST(RemeshSfs, SmallScaleFormActsOnTheLatticeScaleAndSparesAResolvedCore) {
    const int nx = 64, ny = 5, nz = 5;
    const double coefficient = 0.05;  // per face, below the cap
    for (const double kh : {kPi, 0.5}) {
        auto mode = [&](int i, int, int, detail::RemeshScratch::NodeSum* s) { s->a[2] = std::cos(kh * i); };
        auto none = [](int, int, int) { return false; };
        auto smag = Lattice(nx, ny, nz, none, mode), vms = Lattice(nx, ny, nz, none, mode);
        const double h = 0.1, cs = 0.5, dtr = coefficient / (cs * cs);
        detail::SubgridDiffusion(smag, smag.span, h, dtr, cs, false, false);
        detail::SubgridDiffusion(vms, vms.span, h, dtr, cs, false, true);
        const double s2 = std::sin(0.5 * kh) * std::sin(0.5 * kh);
        // The centre line (j = k = 2) away from the x ends: every node the stencils read is present.
        for (int i = 4; i < nx - 4; ++i) {
            const std::size_t q = std::size_t((2 * ny + 2) * nx + i);
            const double v = std::cos(kh * i);
            const double dSmag = smag.sums[q].a[2] - v, dVms = vms.sums[q].a[2] - v;
            EXPECT_NEAR(dSmag, -4.0 * coefficient * s2 * v, 1e-12) << "kh " << kh << " i " << i;
            EXPECT_NEAR(dVms, -4.0 * coefficient * s2 * s2 * v, 1e-12) << "kh " << kh << " i " << i;
        }
    }
}
