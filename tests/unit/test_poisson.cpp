// SPDX-License-Identifier: MIT
// Poisson path (SPEC §3): the multigrid solver of lap(A) = f converges at second order on manufactured
// solutions (anisotropic cells, nonzero Dirichlet values, 2-D collapsed grids), each V-cycle cuts the
// residual by a bounded factor, the free-space boundary sum matches the direct sum, and the full
// splat / solve / curl path reproduces the far field of known vorticity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <oneapi/tbb/task_arena.h>

#include "test_util.h"
#include "velocity/direct.h"
#include "velocity/multigrid.h"
#include "velocity/poisson.h"
#include "velocity/poisson_boundary.h"

using namespace vorton;
using namespace vorton::detail;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Solved {
    double maxError = 0;
    MultigridResult result;
    std::vector<double> history;
};

// Solves three manufactured problems at once on [0, L]^3 with `cells` per axis (0 = collapsed axis):
//   c = 0: A = prod sin(pi x_a / L_a), A = 0 on the faces;
//   c = 1: a Gaussian bump with its exact (nonzero) boundary values;
//   c = 2: like c = 0 with the opposite sign.
// Returns the max nodal error of component 0 or 1 (`which`).
Solved Manufactured(const int cells[3], const double L[3], int which, double tol = 1e-10, int cap = 40,
                    double relaxation = 1.2) {
    int nodes[3];
    double h[3];
    for (int a = 0; a < 3; ++a) {
        nodes[a] = cells[a] > 0 ? cells[a] + 1 : 1;
        h[a] = cells[a] > 0 ? L[a] / cells[a] : 0.0;
    }
    Multigrid mg;
    mg.Configure(nodes, h);
    mg.relaxation = relaxation;
    const double s2 = 0.05;
    std::vector<double> exact[2];
    for (auto& e : exact) e.resize(mg.NodeCount());
    for (int k = 0; k < nodes[2]; ++k)
        for (int j = 0; j < nodes[1]; ++j)
            for (int i = 0; i < nodes[0]; ++i) {
                const std::size_t x = std::size_t(i) + std::size_t(nodes[0]) * (j + std::size_t(nodes[1]) * k);
                const int idx[3] = {i, j, k};
                double sine = 1.0, k2 = 0.0, r2 = 0.0;
                bool face = false;
                int active = 0;
                for (int a = 0; a < 3; ++a) {
                    if (nodes[a] == 1) continue;
                    ++active;
                    const double X = idx[a] * h[a];
                    sine *= std::sin(kPi * X / L[a]);
                    k2 += (kPi / L[a]) * (kPi / L[a]);
                    r2 += (X - 0.45 * L[a]) * (X - 0.45 * L[a]);
                    face = face || idx[a] == 0 || idx[a] == nodes[a] - 1;
                }
                const double g = std::exp(-r2 / s2);
                const double lapG = g * (4.0 * r2 / (s2 * s2) - 2.0 * active / s2);
                exact[0][x] = sine;
                exact[1][x] = g;
                mg.Rhs(0)[x] = -k2 * sine;
                mg.Rhs(1)[x] = lapG;
                mg.Rhs(2)[x] = k2 * sine;
                mg.Solution(0)[x] = 0.0;
                mg.Solution(1)[x] = face ? g : 0.0;
                mg.Solution(2)[x] = 0.0;
            }
    Solved s;
    s.result = mg.Solve(tol, cap);
    s.history = mg.History();
    for (std::size_t x = 0; x < mg.NodeCount(); ++x)
        s.maxError = std::max(s.maxError, std::fabs(mg.Solution(which)[x] - exact[which][x]));
    return s;
}

// Observed order log2(e(h) / e(h/2)) over successive refinements; prints the table.
std::vector<double> Orders(const char* name, const int base[3], const double L[3], int which, int levels) {
    std::vector<double> errors, orders;
    for (int r = 0; r < levels; ++r) {
        int cells[3];
        for (int a = 0; a < 3; ++a) cells[a] = base[a] << r;
        const Solved s = Manufactured(cells, L, which);
        EXPECT_TRUE(s.result.converged) << name << " refinement " << r;
        errors.push_back(s.maxError);
        if (r > 0) orders.push_back(std::log2(errors[r - 1] / errors[r]));
        std::printf("%s cells %dx%dx%d: max error %.4e cycles %d residual %.2e%s\n", name, cells[0], cells[1],
                    cells[2], s.maxError, s.result.cycles, s.result.residual,
                    r > 0 ? (" order " + std::to_string(orders.back())).c_str() : "");
    }
    return orders;
}

}  // namespace

TEST(Multigrid, SecondOrderOnAnisotropicBox) {
    // Cells of 1 x 2 x 1 aspect (y is coarser): the 7-point Laplacian is second order, so the max nodal
    // error must fall by 4x per halving of h. Measured orders 2.01, 2.01, 2.00 (the O(h^4) terms fade);
    // [1.9, 2.1] catches a first-order boundary or stencil bug (order 1) with a wide margin.
    const int base[3] = {8, 8, 4};
    const double L[3] = {1.0, 2.0, 0.5};
    for (double p : Orders("sine", base, L, 0, 4)) {
        EXPECT_GT(p, 1.9);
        EXPECT_LT(p, 2.1);
    }
}

TEST(Multigrid, SecondOrderWithDirichletValues) {
    // A Gaussian bump whose exact values are imposed on the faces (the free-space mode's situation).
    // Measured orders 2.03, 1.99 from 16^3 (at 8^3 cells the bump of width 0.22 is not yet resolved: 1.74).
    const int base[3] = {16, 16, 16};
    const double L[3] = {1.0, 1.0, 1.0};
    for (double p : Orders("gaussian", base, L, 1, 3)) {
        EXPECT_GT(p, 1.8);
        EXPECT_LT(p, 2.2);
    }
}

TEST(Multigrid, SecondOrderOnCollapsedAxis) {
    // 2-D grid (z collapsed): the Laplacian drops z; same second order.
    const int base[3] = {8, 16, 0};
    const double L[3] = {1.0, 2.0, 0.0};
    for (double p : Orders("sine-2d", base, L, 0, 4)) {
        EXPECT_GT(p, 1.9);
        EXPECT_LT(p, 2.1);
    }
}

TEST(Multigrid, ResidualFallsByBoundedFactorPerCycle) {
    // V(2,2) red-black Gauss-Seidel with full weighting: the textbook 3-D Poisson factor is ~0.1 per cycle
    // (Trottenberg, Oosterlee & Schueller, "Multigrid", ch. 2-3); measured 0.075-0.107 here (anisotropic
    // cells included) with plain Gauss-Seidel, and 0.021-0.039 with the default over-relaxation 1.2. Bounds
    // 0.2 and 0.1 are 2-2.5x the measurements, independent of the grid size (h-independent convergence is
    // the point of multigrid: plain Gauss-Seidel on 65^2 x 33 nodes gives ~0.999 per sweep), and the second
    // fails if the over-relaxation is lost.
    for (double omega : {1.0, 1.2})
        for (int r = 1; r <= 3; ++r) {
            const int cells[3] = {8 << r, 8 << r, 4 << r};
            const double L[3] = {1.0, 2.0, 0.5};
            const Solved s = Manufactured(cells, L, 0, 1e-9, 40, omega);
            ASSERT_TRUE(s.result.converged);
            ASSERT_GE(s.history.size(), 4u);
            // history[0]: initial, [1]: after the full-multigrid start and a pre-smoothing, then one entry
            // per complete cycle.
            double worst = 0;
            for (std::size_t c = 2; c < s.history.size(); ++c) worst = std::max(worst, s.history[c] / s.history[c - 1]);
            std::printf("omega %.1f cells %dx%dx%d: cycles %d final residual %.2e worst factor per cycle %.3f\n",
                        omega, cells[0], cells[1], cells[2], s.result.cycles, s.result.residual, worst);
            EXPECT_LT(worst, omega == 1.0 ? 0.2 : 0.1);
            // Tolerance 1e-9 from ~1: measured 8 cycles (plain) and 5-6 (over-relaxed), full-multigrid start
            // included.
            EXPECT_LE(s.result.cycles, omega == 1.0 ? 10 : 8);
            EXPECT_LT(s.result.residual, 1e-9);
        }
}

TEST(Multigrid, ConvergesOnGridsThatDoNotCoarsenEvenly) {
    // Cell counts that are not powers of two stop coarsening early (12 -> 6 -> 3, 10 -> 5, 7 never);
    // the coarsest level is then solved by more sweeps, and the V-cycle must still converge. Measured:
    // 5 cycles to 1e-9 and a max error of 1.2e-2; cap 10 cycles.
    const int cells[3] = {12, 10, 7};
    const double L[3] = {1.2, 1.0, 0.7};
    const Solved s = Manufactured(cells, L, 0, 1e-9, 40);
    std::printf("cells 12x10x7: cycles %d residual %.2e max error %.3e\n", s.result.cycles, s.result.residual,
                s.maxError);
    EXPECT_TRUE(s.result.converged);
    EXPECT_LE(s.result.cycles, 10);
    // Discretisation error of the sine at h = 0.1: O(pi^2 h^2 / 4) ~ 2.5e-2; bound 5e-2.
    EXPECT_LT(s.maxError, 5e-2);
}

TEST(Multigrid, ReportsCapWhenNotConverged) {
    const int cells[3] = {32, 32, 16};
    const double L[3] = {1.0, 2.0, 0.5};
    const Solved s = Manufactured(cells, L, 0, 1e-12, 2);
    EXPECT_FALSE(s.result.converged);
    EXPECT_EQ(s.result.cycles, 2);
    EXPECT_GT(s.result.residual, 1e-12);
}

TEST(FreeSpacePotential, MatchesDirectSumAndCoreLaw) {
    // theta = 0 is the exact direct sum; the core law is G = 1/d outside rho, (3 - d^2/rho^2)/(2 rho) inside.
    Vec3Array pos, vort;
    pos.push_back({0, 0, 0});
    vort.push_back({1, 2, 3});
    SourceSet src;
    BuildSources(pos, vort, {0.1f}, 0.5f, &src);
    UniformGrid g;
    g.min = {-1, -1, -1};
    g.cell[0] = g.cell[1] = g.cell[2] = 0.25f;
    g.nodes[0] = g.nodes[1] = g.nodes[2] = 9;
    FreeSpacePotential fs;
    fs.Build(src, g);
    const float tx[2] = {0.3f, 1.0f}, ty[2] = {0, 0}, tz[2] = {0, 0};
    const std::vector<std::uint32_t> tiles = {0, 2};
    double ax[2], ay[2], az[2];
    fs.Evaluate(tx, ty, tz, tiles, 0.0, ax, ay, az);
    const double a = 2.0 * 0.001 / 3.0;  // a_y = omega_y r^3 / 3
    EXPECT_NEAR(ay[0], a * (3.0 - 0.09 / 0.25) / (2.0 * 0.5), 1e-6 * a);
    EXPECT_NEAR(ay[1], a * 1.0, 1e-6 * a);
}

TEST(FreeSpacePotential, TreecodeAgreesWithDirectOnRingBoundary) {
    // Boundary values of the 4k ring with the default opening angle (0.5) against theta = 0: measured
    // 1.03e-3 relative rms on the z = min face (4.9e-4 at theta = 0.4: quadrupole error ~ theta^3, with
    // cancellation between the ring's opposite sides); the bound 2e-3 is 2x that.
    const auto ring = test::StandardRing(4000);
    Vec3Array pos, vort;
    std::vector<float> rad;
    for (const auto& v : ring) {
        pos.push_back(v.position);
        vort.push_back(v.vorticity);
        rad.push_back(v.radius);
    }
    const UniformGrid g = FitGrid(pos, nullptr, pos.size(), rad[0]);
    SourceSet src;
    BuildSources(pos, vort, rad, 2.0f * g.cell[0], &src);
    Vec3Array targets;
    std::vector<std::uint32_t> tiles = {0};
    // Tiles of 4 x 4 nodes on the z = min face.
    for (int tj = 0; tj < g.nodes[1]; tj += 4)
        for (int ti = 0; ti < g.nodes[0]; ti += 4) {
            for (int j = tj; j < std::min(tj + 4, g.nodes[1]); ++j)
                for (int i = ti; i < std::min(ti + 4, g.nodes[0]); ++i) targets.push_back(g.NodePosition(i, j, 0));
            tiles.push_back(std::uint32_t(targets.size()));
        }
    FreeSpacePotential fs;
    fs.Build(src, g);
    const std::size_t n = targets.size();
    std::vector<double> t[3], e[3];
    for (int c = 0; c < 3; ++c) {
        t[c].resize(n);
        e[c].resize(n);
    }
    fs.Evaluate(targets.x.data(), targets.y.data(), targets.z.data(), tiles, 0.5, t[0].data(), t[1].data(), t[2].data());
    fs.Evaluate(targets.x.data(), targets.y.data(), targets.z.data(), tiles, 0.0, e[0].data(), e[1].data(), e[2].data());
    double d2 = 0, r2 = 0;
    for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < n; ++i) {
            d2 += (t[c][i] - e[c][i]) * (t[c][i] - e[c][i]);
            r2 += e[c][i] * e[c][i];
        }
    const double rel = std::sqrt(d2 / r2);
    std::printf("boundary potential: %zu nodes, treecode vs direct relative rms %.2e\n", n, rel);
    EXPECT_LT(rel, 2e-3);
    EXPECT_GT(r2, 0.0);
}

TEST(PoissonVelocity, FreeSpaceBlobMatchesDirectField) {
    // A compact blob of vortons in free space on a box twice its fitted size: outside the blob the grid
    // velocity must match the direct Biot-Savart sum (same mollification) to the discretisation error.
    // Measured (33^3 nodes, h = 0.11 = 0.37 delta): 0.85 % rms at interior nodes and 3.7 % on the faces;
    // with exact boundary values (theta = 0) 0.56 % / 0.31 %, so the face part is the boundary treecode's
    // error (1e-3 of A) differentiated over one cell, and the interior part is the grid's (2.2 % on 17^3
    // nodes: second order). Bounds 1.5 % and 5 % flag a wrong sign, factor, boundary value or stencil.
    GaussianBlobDesc blob;
    blob.radius = 0.3f;
    blob.vorticity = {0.0f, 1.0f, 2.0f};
    blob.count = 8000;
    std::vector<VortonDesc> v;
    ASSERT_TRUE(MakeGaussianBlob(blob, 300.0f, &v).ok());
    Vec3Array pos, vort;
    std::vector<float> rad;
    for (const auto& d : v) {
        pos.push_back(d.position);
        vort.push_back(d.vorticity);
        rad.push_back(d.radius);
    }
    UniformGrid g = FitGrid(pos, nullptr, pos.size(), rad[0]);
    // Widen the box so that there are nodes well outside the blob.
    for (int a = 0; a < 3; ++a) {
        g.min[a] -= 0.5f * g.cell[a] * float(g.nodes[a] - 1);
        g.cell[a] *= 2.0f;
    }
    SourceSet src;
    BuildSources(pos, vort, rad, 2.0f * g.cell[0], &src);
    tbb::task_arena arena(2);
    arena.execute([&] {
        auto solver = CreatePoissonSolver();
        UniformGrid vg;
        Vec3Array u;
        const PoissonReport rep = PoissonVelocity(*solver, pos, vort, rad, src, g, PoissonBoundary::FreeSpace, 1e-5f,
                                                  30, &vg, &u);
        EXPECT_TRUE(rep.converged);
        EXPECT_LT(rep.residual, 1e-5f);
        Vec3Array nodes, ud;
        vg.NodePositions(&nodes);
        DirectVelocity(src, nodes, &ud);
        double d2[2] = {0, 0}, r2[2] = {0, 0};
        int count[2] = {0, 0};
        for (int k = 0; k < vg.nodes[2]; ++k)
            for (int j = 0; j < vg.nodes[1]; ++j)
                for (int i = 0; i < vg.nodes[0]; ++i) {
                    const std::size_t x = vg.Index(i, j, k);
                    if (Length(nodes.get(x)) < 3.0f * blob.radius) continue;
                    const int face = i == 0 || j == 0 || k == 0 || i == vg.nodes[0] - 1 || j == vg.nodes[1] - 1 ||
                                     k == vg.nodes[2] - 1;
                    const Vec3 d = u.get(x) - ud.get(x);
                    d2[face] += Dot(d, d);
                    r2[face] += Dot(ud.get(x), ud.get(x));
                    ++count[face];
                }
        const double inner = std::sqrt(d2[0] / r2[0]), faces = std::sqrt(d2[1] / r2[1]);
        std::printf("blob: grid %dx%dx%d, cycles %d residual %.2e, relative rms error %.4f (%d interior nodes), "
                    "%.4f (%d face nodes)\n",
                    vg.nodes[0], vg.nodes[1], vg.nodes[2], rep.cycles, rep.residual, inner, count[0], faces, count[1]);
        EXPECT_GT(count[0], 1000);
        EXPECT_LT(inner, 0.015);
        EXPECT_LT(faces, 0.05);
    });
}

TEST(PoissonVelocity, ExpandedGridDoublesTheBox) {
    UniformGrid g;
    g.min = {1, 2, 3};
    g.cell[0] = 0.5f;
    g.cell[1] = 0.25f;
    g.cell[2] = 0.0f;
    g.nodes[0] = 9;
    g.nodes[1] = 17;
    g.nodes[2] = 1;
    const UniformGrid e = ExpandedGrid(g);
    EXPECT_EQ(e.nodes[0], 9);
    EXPECT_EQ(e.nodes[1], 17);
    EXPECT_EQ(e.nodes[2], 1);
    EXPECT_FLOAT_EQ(e.min.x, 1.0f - 2.0f);
    EXPECT_FLOAT_EQ(e.min.y, 2.0f - 2.0f);
    EXPECT_FLOAT_EQ(e.min.z, 3.0f);
    EXPECT_FLOAT_EQ(e.cell[0], 1.0f);
    EXPECT_FLOAT_EQ(e.cell[1], 0.5f);
    EXPECT_FLOAT_EQ(e.Max().x, g.Max().x + 2.0f);
}

TEST(PoissonVelocity, CollapsedGridGivesPlanarVortexFarField) {
    // Vortons in the plane z = 0 with vorticity along z: the grid collapses z and the Laplacian is 2-D, so
    // the layer acts as line vortices of unit depth: far field u_theta = Gamma / (2 pi r), Gamma = Sum
    // alpha_z / 1 m. Measured worst 0.76 % at 4-6 patch radii (coarse 8x cells); 3 % bound.
    std::vector<VortonDesc> v;
    const int m = 24;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < m; ++i) {
            const float x = (i - (m - 1) * 0.5f) * 0.05f, y = (j - (m - 1) * 0.5f) * 0.05f;
            if (x * x + y * y > 0.36f) continue;
            v.push_back({{x, y, 0.0f}, {0.0f, 0.0f, 2.0f}, 0.03f});
        }
    Vec3Array pos, vort;
    std::vector<float> rad;
    double gamma = 0;
    for (const auto& d : v) {
        pos.push_back(d.position);
        vort.push_back(d.vorticity);
        rad.push_back(d.radius);
        gamma += 2.0 * 4.0 / 3.0 * kPi * 0.03 * 0.03 * 0.03;
    }
    UniformGrid g = FitGrid(pos, nullptr, pos.size(), 0.03f);
    ASSERT_TRUE(g.Collapsed(2));
    // Grow the box to 8x so that the far field is sampled on the grid.
    for (int a = 0; a < 2; ++a) {
        g.min[a] -= 3.5f * g.cell[a] * float(g.nodes[a] - 1);
        g.cell[a] *= 8.0f;
    }
    SourceSet src;
    BuildSources(pos, vort, rad, 0.0f, &src);
    auto solver = CreatePoissonSolver();
    UniformGrid vg;
    Vec3Array u;
    const PoissonReport rep =
        PoissonVelocity(*solver, pos, vort, rad, src, g, PoissonBoundary::FreeSpace, 1e-6f, 30, &vg, &u);
    EXPECT_TRUE(rep.converged);
    double worst = 0;
    int count = 0;
    for (int j = 0; j < vg.nodes[1]; ++j)
        for (int i = 0; i < vg.nodes[0]; ++i) {
            const Vec3 x = vg.NodePosition(i, j, 0);
            const double r = std::sqrt(double(x.x) * x.x + double(x.y) * x.y);
            if (r < 2.4 || r > 3.6) continue;
            const Vec3 w = u.get(vg.Index(i, j, 0));
            const double ut = (-double(x.y) * w.x + double(x.x) * w.y) / r;
            worst = std::max(worst, std::fabs(ut / (gamma / (2.0 * kPi * r)) - 1.0));
            ++count;
        }
    std::printf("planar patch: %d nodes at r in [2.4, 3.6], worst relative error %.4f\n", count, worst);
    EXPECT_GT(count, 20);
    EXPECT_LT(worst, 0.03);
}
