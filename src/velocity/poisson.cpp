// SPDX-License-Identifier: MIT
// Vector Poisson velocity solver (SPEC §3; seed article part 12, "differential velocity solver", Figure 8):
//
//   omega_node = Sum_p w_node(x_p) alpha_p / V_cell     (trilinear splat of alpha = omega V: circulation kept)
//   lap(A) = -omega_node                                (7-point Laplacian, multigrid V-cycle, multigrid.h)
//   u = curl(A)                                         (central differences, 2nd-order one-sided at faces)
//
// Auto-mollification (SPEC §3) carries over: the splatted field is smoothed by a discrete Gaussian so that
// each vorton's spread (splat + filter) has the second moment of the mollified core of kernel.h, a ball of
// radius rho; with L = 2 this brings the 4k ring from 5.3 % to 3.0 % rms of direct-vortons at the same L.
// Boundary modes: tight (A = 0 on the fitted box: the seed's "ring in a box"), expanded (the box grown by
// half its size per side with the same node counts, A = 0 there; the velocity lives on that grid) and
// free-space (Dirichlet A = 1/(4 pi) Sum alpha G from the vortons, poisson_boundary.h), which removes the
// box's influence. Collapsed axes (2-D scenes) drop out of the Laplacian and the curl; the layer then acts
// as line vortices of unit depth (2-D Green's function), unlike the 3-D kernels of the other methods.
#include "velocity/poisson.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/simd.h"
#include "velocity/multigrid.h"
#include "velocity/poisson_boundary.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098461;
// Opening angle of the boundary treecode: quadrupole error ~ theta^3 per block; on the ring's boundary
// values measured 6e-4 to 1e-3 relative rms (tests/unit/test_poisson.cpp). The ring's velocity at the
// vortons and its jerk are unchanged to 3 digits against theta = 0 (the grid's own error is ~3 %); the
// velocity at face nodes far from all vorticity is the most sensitive (blob test: 0.3 % error with exact
// boundary values, 2.6 % at theta = 0.4, 3.9 % at 0.5). theta = 0.5 costs 60 % of theta = 0.4 and 30 % of 0.3.
constexpr double kBoundaryTheta = 0.5;
// Boundary tile edge in nodes (tile = kTileSide^2 <= FreeSpacePotential::kTile targets). Measured at 64k
// vortons: 4 x 4 tiles cost 20 % fewer instructions than 8 x 8 (the longer lists of big tiles outweigh
// the sharing).
constexpr int kTileSide = 4;

// d A / d x_a at node index i of n (spacing h) as (w0 A[i + o0] + w1 A[i + o1] + w2 A[i + o2]) * scale:
// central inside, second-order one-sided at the faces, first order when the axis has only two nodes.
struct Difference {
    int o[3];
    double w[3];
    double scale;
};
Difference DifferenceAt(int i, int n, double h) {
    if (n == 2) return i == 0 ? Difference{{0, 1, 1}, {-1, 1, 0}, 1.0 / h} : Difference{{-1, 0, 0}, {-1, 1, 0}, 1.0 / h};
    if (i == 0) return {{0, 1, 2}, {-3, 4, -1}, 0.5 / h};
    if (i == n - 1) return {{0, -1, -2}, {3, -4, 1}, 0.5 / h};
    return {{-1, 1, 1}, {-1, 1, 0}, 0.5 / h};
}

// out[i] = (wa a[i] + wb b[i] + wc c[i]) * scale on a row (vectorised, same order at every width).
VORTON_SIMD_CLONES void RowDifference(
    const double* __restrict a, const double* __restrict b, const double* __restrict c, double wa, double wb,
    double wc, double scale, double* __restrict out, int len) {
    for (int i = 0; i < len; ++i) out[i] = (wa * a[i] + wb * b[i] + wc * c[i]) * scale;
}

// u = curl A on the row (j, k): the six derivatives as rows (scratch: 6 rows of nx), then the differences.
void CurlRow(const UniformGrid& g, const double* const A[3], int j, int k, double* scratch, Vec3Array* velocity) {
    const int nx = g.nodes[0];
    const std::size_t base = g.Index(0, j, k);
    const std::size_t stride[3] = {1, std::size_t(nx), std::size_t(nx) * std::size_t(g.nodes[1])};
    const int idx[3] = {0, j, k};
    // d[c][a] = d A_c / d x_a for the five (c, a) pairs the curl needs, c != a.
    double* d[3][3] = {};
    int slot = 0;
    for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) {
            if (a == c) continue;
            double* out = d[c][a] = scratch + std::size_t(slot++) * std::size_t(nx);
            const double* row = A[c] + base;
            if (g.Collapsed(a) || g.nodes[a] < 2) {
                std::fill(out, out + nx, 0.0);
            } else if (a == 0) {
                for (int i : {0, nx - 1}) {
                    const Difference D = DifferenceAt(i, nx, g.cell[0]);
                    out[i] = (D.w[0] * row[i + D.o[0]] + D.w[1] * row[i + D.o[1]] + D.w[2] * row[i + D.o[2]]) * D.scale;
                }
                if (nx > 2) RowDifference(row, row + 2, row + 2, -1.0, 1.0, 0.0, 0.5 / g.cell[0], out + 1, nx - 2);
            } else {
                const Difference D = DifferenceAt(idx[a], g.nodes[a], g.cell[a]);
                const std::ptrdiff_t s = std::ptrdiff_t(stride[a]);
                RowDifference(row + D.o[0] * s, row + D.o[1] * s, row + D.o[2] * s, D.w[0], D.w[1], D.w[2], D.scale, out,
                              nx);
            }
        }
    float* ux = velocity->x.data() + base;
    float* uy = velocity->y.data() + base;
    float* uz = velocity->z.data() + base;
    for (int i = 0; i < nx; ++i) {
        ux[i] = float(d[2][1][i] - d[1][2][i]);
        uy[i] = float(d[0][2][i] - d[2][0][i]);
        uz[i] = float(d[1][0][i] - d[0][1][i]);
    }
}

// Auto-mollification on the grid. A mollified vorton is a uniform ball of radius rho (the core of
// kernel.h), whose per-axis variance is rho^2 / 5; the trilinear splat already spreads it with variance
// h^2 / 6 per axis. The remainder t = (rho^2/5 - h^2/6) / h^2 (in cells^2) is applied as the discrete
// Gaussian kernel w_n = exp(-t) I_n(t) (Lindeberg's scale-space kernel: exact variance t, sums to one so
// circulation is kept, continuous in t so the field does not jump as the grid changes).
// For t > 600 the sampled Gaussian is used (I_n(t) overflows near t = 709 and exp(-t) I_n(t) became NaN;
// the two kernels agree to ~1/(8t) there). The half width is capped at kMaxHalf taps: a core far wider
// than any grid (t = inf, found by fuzzing) gets a flat kernel instead of an undefined int conversion.
constexpr int kMaxHalf = 1 << 12;
int GaussianTaps(double t, std::vector<double>* w) {
    if (!(t > 1e-12)) return -1;
    const double reach = std::ceil(3.0 * std::sqrt(t));
    const int half = std::max(1, reach < double(kMaxHalf) ? int(reach) : kMaxHalf);
    w->resize(std::size_t(2 * half + 1));
    // e^-t I_n(t) by Miller's recurrence (core/ieee_math.h: no libm, the same bits everywhere), into the
    // upper half of w and then mirrored.
    double* bessel = w->data() + half;
    if (t <= 600.0) ScaledBesselI(t, half, bessel);
    double sum = 0.0;
    for (int q = -half; q <= half; ++q) {
        const int n = q < 0 ? -q : q;
        const double v = t > 600.0 ? Exp(-0.5 * double(q) * double(q) / t) : bessel[n];
        (*w)[std::size_t(q + half)] = v;
        sum += v;
    }
    for (double& v : *w) v /= sum;
    return half;
}

// out[i] += w * in[i] on a row (vectorised; the same per-element order at every width).
VORTON_SIMD_CLONES void RowAxpy(float w, const float* __restrict in,
                                                                           float* __restrict out, int len) {
    for (int i = 0; i < len; ++i) out[i] += w * in[i];
}

// One separable pass of the mollification filter along `axis`: out = sum_q w_q in(shifted by q nodes), in
// tap order, taps beyond the box dropped. Gather form (every node written by one task).
void FilterAxis(const UniformGrid& g, int axis, const std::vector<double>& taps, int half, const Vec3Array& in,
                Vec3Array* out) {
    const std::size_t stride[3] = {1, std::size_t(g.nodes[0]), std::size_t(g.nodes[0]) * std::size_t(g.nodes[1])};
    const int nx = g.nodes[0];
    const std::size_t rows = std::size_t(g.nodes[1]) * std::size_t(g.nodes[2]);
    out->resize(g.NodeCount());
    const std::vector<float>* src[3] = {&in.x, &in.y, &in.z};
    std::vector<float>* dst[3] = {&out->x, &out->y, &out->z};
    ParallelChunks(rows, std::max<std::size_t>(1, 4096 / std::size_t(nx)), [&](std::size_t rb, std::size_t re) {
        for (std::size_t row = rb; row < re; ++row) {
            const int idx[3] = {0, int(row % std::size_t(g.nodes[1])), int(row / std::size_t(g.nodes[1]))};
            const std::size_t base = row * std::size_t(nx);
            for (int c = 0; c < 3; ++c) {
                float* o = dst[c]->data() + base;
                const float* i0 = src[c]->data() + base;
                std::fill(o, o + nx, 0.0f);
                for (int q = -half; q <= half; ++q) {
                    const float w = float(taps[std::size_t(q + half)]);
                    if (axis == 0) {
                        const int b = std::max(0, -q), e = std::min(nx, nx - q);
                        if (e > b) RowAxpy(w, i0 + b + q, o + b, e - b);
                    } else {
                        const int t = idx[axis] + q;
                        if (t < 0 || t >= g.nodes[axis]) continue;
                        RowAxpy(w, i0 + std::ptrdiff_t(q) * std::ptrdiff_t(stride[axis]), o, nx);
                    }
                }
            }
        }
    });
}

}  // namespace

class PoissonSolver {
public:
    Multigrid mg;
    FreeSpacePotential boundary;
    Vec3Array alpha, nodeAlpha;
    SlabBins splatBins;
    std::vector<std::size_t> boundaryIndex;  ///< Nodes on a face of a non-collapsed axis, in tiles.
    std::vector<std::uint32_t> tileStart;    ///< Tile t = boundaryIndex[tileStart[t] .. tileStart[t+1]).
    std::vector<std::uint8_t> taken;         ///< Scratch of the tiling: node already in a tile.
    Vec3Array boundaryPos;
    std::vector<double> boundaryA[3];
    int boundaryNodes[3] = {0, 0, 0};        ///< Node counts boundaryIndex was built for.
    std::vector<double> taps;               ///< Mollification filter taps (one axis).
    Vec3Array filtered;                     ///< Ping-pong buffer of the filter passes.
    std::vector<double> curlScratch;        ///< Derivative rows of the curl, per parallel chunk.
};

void PoissonSolverDeleter::operator()(PoissonSolver* p) const { delete p; }
PoissonSolverPtr CreatePoissonSolver() { return PoissonSolverPtr(new PoissonSolver); }

UniformGrid ExpandedGrid(const UniformGrid& grid) {
    UniformGrid g = grid;
    for (int a = 0; a < 3; ++a) {
        if (grid.Collapsed(a)) continue;
        const float extent = grid.cell[a] * float(grid.nodes[a] - 1);
        g.min[a] = grid.min[a] - 0.5f * extent;
        g.cell[a] = 2.0f * grid.cell[a];
    }
    return g;
}

PoissonReport PoissonVelocity(PoissonSolver& solver, const Vec3Array& pos, const Vec3Array& vort,
                              const std::vector<float>& radius, const SourceSet& src, const UniformGrid& grid,
                              PoissonBoundary bc, float tolerance, int maxCycles, UniformGrid* velocityGrid,
                              Vec3Array* velocity) {
    return PoissonVelocity(solver, pos, vort, radius, src, grid, bc, tolerance, maxCycles, kBoundaryTheta,
                           velocityGrid, velocity);
}

PoissonReport PoissonVelocity(PoissonSolver& solver, const Vec3Array& pos, const Vec3Array& vort,
                              const std::vector<float>& radius, const SourceSet& src, const UniformGrid& grid,
                              PoissonBoundary bc, float tolerance, int maxCycles, double boundaryTheta,
                              UniformGrid* velocityGrid, Vec3Array* velocity) {
    const UniformGrid g = bc == PoissonBoundary::Expanded ? ExpandedGrid(grid) : grid;
    *velocityGrid = g;
    const std::size_t count = g.NodeCount();
    const double cell[3] = {g.cell[0], g.cell[1], g.cell[2]};
    Multigrid& mg = solver.mg;
    mg.Configure(g.nodes, cell);

    // 1. Splat alpha = omega V (trilinear, deterministic even/odd slabs) and form f = -alpha_node / V_cell.
    const std::size_t n = pos.size();
    solver.alpha.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float r = radius[p];
            solver.alpha.set(p, vort.get(p) * float(kFourThirdsPi * double(r) * r * r));
        }
    });
    solver.nodeAlpha.assign(count, 0.0f);
    SplatVec3(g, pos, solver.alpha, &solver.nodeAlpha, &solver.splatBins);
    int active = 0;
    const double measure = g.CellMeasure(&active);
    const double invMeasure = measure > 0 ? 1.0 / measure : 0.0;
    // Mollification to the sources' mean core radius (see GaussianTaps), one separable pass per axis.
    const Vec3Array* field = &solver.nodeAlpha;
    if (active > 0 && src.size() > 0) {
        double rho2 = 0.0;
        for (float v : src.rho2) rho2 += double(v);
        rho2 /= double(src.size());
        for (int a = 0; a < 3; ++a) {
            if (g.Collapsed(a)) continue;
            const double h2 = double(g.cell[a]) * g.cell[a];
            const int half = GaussianTaps((rho2 / 5.0 - h2 / 6.0) / h2, &solver.taps);
            if (half < 0) continue;
            Vec3Array* out = field == &solver.nodeAlpha ? &solver.filtered : &solver.nodeAlpha;
            FilterAxis(g, a, solver.taps, half, *field, out);
            field = out;
        }
    }
    const std::vector<float>* na[3] = {&field->x, &field->y, &field->z};
    ParallelChunks(count, 4096, [&](std::size_t b, std::size_t e) {
        for (int c = 0; c < 3; ++c) {
            double* f = mg.Rhs(c);
            double* u = mg.Solution(c);
            for (std::size_t x = b; x < e; ++x) {
                f[x] = -double((*na[c])[x]) * invMeasure;
                u[x] = 0.0;
            }
        }
    });

    // 2. Boundary values: zero (tight, expanded) or the free-space potential of the vortons.
    if (bc == PoissonBoundary::FreeSpace && active > 0) {
        if (solver.boundaryNodes[0] != g.nodes[0] || solver.boundaryNodes[1] != g.nodes[1] ||
            solver.boundaryNodes[2] != g.nodes[2]) {
            // Boundary nodes face by face in tiles of T x T (T^2 x 1 on a line), each node once: the
            // free-space sum gives each tile one interaction list.
            solver.boundaryIndex.clear();
            solver.tileStart.assign(1, 0);
            std::vector<std::uint8_t>& taken = solver.taken;
            taken.assign(count, 0);
            for (int a = 0; a < 3; ++a) {
                if (g.Collapsed(a)) continue;
                const int ua = (a + 1) % 3, va = (a + 2) % 3;
                const int nu = g.nodes[ua], nv = g.nodes[va];
                const int su = nu == 1 ? 1 : nv == 1 ? kTileSide * kTileSide : kTileSide;
                const int sv = nv == 1 ? 1 : nu == 1 ? kTileSide * kTileSide : kTileSide;
                for (int side : {0, g.nodes[a] - 1})
                    for (int tv = 0; tv < nv; tv += sv)
                        for (int tu = 0; tu < nu; tu += su) {
                            for (int iv = tv; iv < std::min(tv + sv, nv); ++iv)
                                for (int iu = tu; iu < std::min(tu + su, nu); ++iu) {
                                    int idx[3];
                                    idx[a] = side;
                                    idx[ua] = iu;
                                    idx[va] = iv;
                                    const std::size_t x = g.Index(idx[0], idx[1], idx[2]);
                                    if (taken[x]) continue;
                                    taken[x] = 1;
                                    solver.boundaryIndex.push_back(x);
                                }
                            if (solver.boundaryIndex.size() > solver.tileStart.back())
                                solver.tileStart.push_back(std::uint32_t(solver.boundaryIndex.size()));
                        }
            }
            for (int a = 0; a < 3; ++a) solver.boundaryNodes[a] = g.nodes[a];
        }
        const std::size_t nb = solver.boundaryIndex.size();
        solver.boundaryPos.resize(nb);
        for (auto& v : solver.boundaryA) v.resize(nb);
        const std::size_t nx = std::size_t(g.nodes[0]), nxy = nx * std::size_t(g.nodes[1]);
        for (std::size_t b = 0; b < nb; ++b) {
            const std::size_t x = solver.boundaryIndex[b];
            solver.boundaryPos.set(b, g.NodePosition(int(x % nx), int((x / nx) % std::size_t(g.nodes[1])), int(x / nxy)));
        }
        solver.boundary.Build(src, g);
        solver.boundary.Evaluate(solver.boundaryPos.x.data(), solver.boundaryPos.y.data(), solver.boundaryPos.z.data(),
                                 solver.tileStart, boundaryTheta, solver.boundaryA[0].data(), solver.boundaryA[1].data(),
                                 solver.boundaryA[2].data());
        for (int c = 0; c < 3; ++c) {
            double* u = mg.Solution(c);
            for (std::size_t b = 0; b < nb; ++b) u[solver.boundaryIndex[b]] = solver.boundaryA[c][b];
        }
    }

    // 3. Multigrid.
    const MultigridResult mr = mg.Solve(double(tolerance), maxCycles);
    PoissonReport report;
    report.cycles = mr.cycles;
    report.residual = float(mr.residual);
    report.converged = mr.converged;

    // 4. u = curl A at every node.
    velocity->resize(count);
    const double* A[3] = {mg.Solution(0), mg.Solution(1), mg.Solution(2)};
    const std::size_t rows = std::size_t(g.nodes[1]) * std::size_t(g.nodes[2]);
    const std::size_t chunkRows = std::max<std::size_t>(1, 4096 / std::size_t(g.nodes[0]));
    const std::size_t scratchPerChunk = 6 * std::size_t(g.nodes[0]);
    const std::size_t chunks = (rows + chunkRows - 1) / chunkRows;
    if (solver.curlScratch.size() < chunks * scratchPerChunk) solver.curlScratch.resize(chunks * scratchPerChunk);
    ParallelChunks(rows, chunkRows, [&](std::size_t rb, std::size_t re) {
        double* scratch = &solver.curlScratch[(rb / chunkRows) * scratchPerChunk];
        for (std::size_t row = rb; row < re; ++row)
            CurlRow(g, A, int(row % std::size_t(g.nodes[1])), int(row / std::size_t(g.nodes[1])), scratch, velocity);
    });
    return report;
}

}  // namespace vorton::detail
