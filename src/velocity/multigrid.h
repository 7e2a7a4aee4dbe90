// SPDX-License-Identifier: MIT
// Geometric multigrid for three scalar Poisson problems lap(A_c) = f_c (c = x, y, z) on a node-centred
// uniform grid with Dirichlet values on the box faces (SPEC §3, Poisson path; fixes the reference's single
// Gauss-Seidel pass). 7-point Laplacian with a cell size per axis; a collapsed axis (1 node) drops out of
// the operator (2-D and 1-D scenes):
//
//   sum_a (A[i - e_a] - 2 A[i] + A[i + e_a]) / h_a^2 = f[i]   at interior nodes.
//
// V-cycle (Briggs, Henson & McCormick, "A Multigrid Tutorial", 2nd ed., ch. 3-4): red-black Gauss-Seidel
// smoothing (over-relaxed by 1.2 on 2-D/3-D grids: red-black SOR, I. Yavneh, SIAM J. Sci. Comput. 17, 1996),
// full-weighting restriction of the residual, trilinear prolongation of the correction, the coarsest level
// solved by repeated plain sweeps; the iteration starts with one full-multigrid pass. Coarsening is per axis (semi-coarsening): an axis is halved
// while it has an even number >= 4 of cells and its cell is not much longer than the shortest coarsenable
// cell, so anisotropic cells become near-isotropic on the coarse levels and the point smoother stays good.
// Determinism: within one colour the updates are independent, every loop runs over fixed chunks of grid
// rows, and norms are summed per chunk then in chunk order, so bits never depend on the thread count.
#pragma once

#include <cstddef>
#include <vector>

namespace vorton::detail {

struct MultigridResult {
    int cycles = 0;          ///< V-cycles run.
    double residual = 0.0;   ///< Final relative residual |f - L A| / |f| (L2 over interior nodes, max over c).
    bool converged = false;  ///< residual < tolerance within the cap.
};

class Multigrid {
public:
    static constexpr int kComponents = 3;

    /// Sets up the hierarchy for `nodes` per axis (1 = collapsed) and cell sizes `cell` (m). Buffers are
    /// reused: nothing is allocated when the node counts are unchanged since the last call.
    void Configure(const int nodes[3], const double cell[3]);

    /// Level-0 arrays (index i + nx (j + ny k)). Before Solve: boundary nodes of the solution hold the
    /// Dirichlet values and interior nodes the initial guess; the right-hand side is read at interior nodes.
    double* Solution(int c) { return mLevels[0].u[c].data(); }
    const double* Solution(int c) const { return mLevels[0].u[c].data(); }
    double* Rhs(int c) { return mLevels[0].f[c].data(); }
    std::size_t NodeCount() const { return mCount ? mLevels[0].count : 0; }
    int LevelCount() const { return int(mCount); }
    /// Nodes per axis of level l (for tests and reports).
    const int* LevelNodes(int l) const { return mLevels[std::size_t(l)].n; }

    /// Runs V-cycles until the relative residual of every component is below `tolerance` or `maxCycles`.
    MultigridResult Solve(double tolerance, int maxCycles);
    /// Relative residual (max over components) before the first cycle and after each cycle of the last Solve.
    const std::vector<double>& History() const { return mHistory; }

    int preSweeps = 2;   ///< Red-black sweeps before the coarse-grid correction.
    int postSweeps = 2;  ///< Red-black sweeps after it.
    bool fullMultigrid = true;
    /// Over-relaxation of the red-black smoother on 2-D and 3-D grids (1 = plain Gauss-Seidel; the
    /// coarsest level and 1-D grids always use 1). Measured per-cycle factors on the 64k ring grid:
    /// 0.135 at 1.0, 0.086 at 1.1, 0.047 at 1.2 (V(2,2)); 1.2 is also best on cubes, flat boxes and 2-D.
    double relaxation = 1.2;  ///< Start with one full-multigrid pass (counted as one cycle).

private:
    struct Level {
        int n[3] = {1, 1, 1};
        double h[3] = {0, 0, 0};
        bool coarsened[3] = {false, false, false};  ///< Axis halved relative to the finer level.
        std::size_t count = 0;
        std::size_t stride[3] = {1, 1, 1};
        int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};  ///< Interior index range (inclusive) per axis.
        double w[3] = {0, 0, 0};                   ///< 1 / h^2 (0 on a collapsed axis).
        double invDiag = 0;                        ///< 1 / sum_a 2 w_a.
        std::size_t rows = 0, rowChunk = 1;        ///< Interior (j, k) rows and rows per parallel chunk.
        std::vector<double> u[kComponents], f[kComponents], r[kComponents];
        std::vector<double> scratch;  ///< One row of scratchRow doubles per parallel chunk.
        std::size_t scratchRow = 0;
    };

    void Smooth(Level& L, int sweeps, double omega);
    /// r = f - L u at interior nodes; optional squared L2 norms of r and f per component.
    void Residual(Level& L, double* r2, double* f2);
    /// Full weighting of the fine residual (or of the fine right-hand side when `rhs`) into coarse.f; zeroes
    /// the coarse interior of u.
    void Restrict(const Level& fine, Level& coarse, bool rhs);
    void FullMultigrid();
    void ProlongAdd(const Level& coarse, Level& fine);
    void VCycle(std::size_t l);

    std::vector<Level> mLevels;    ///< [0, mCount) in use; the rest keep their buffers for reuse.
    std::size_t mCount = 0;
    std::vector<double> mPartial;  ///< Per-chunk norm partials (deterministic reduction).
    std::vector<double> mZeros;    ///< A row of zeros: the neighbours along a collapsed axis.
    std::vector<double> mHistory;
    bool mActive = false;          ///< False when there are no interior nodes or no active axis.
    int mCoarseSweeps = 1;
    double mOmega = 1.0;           ///< Relaxation of the current solve.
};

}  // namespace vorton::detail
