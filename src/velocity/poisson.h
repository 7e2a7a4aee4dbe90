// SPDX-License-Identifier: MIT
// Vector Poisson path (SPEC §3): splat -omega V / V_cell to the grid, solve lap(A) = -omega for each
// component with a multigrid V-cycle (red-black Gauss-Seidel, residual restriction, prolongation),
// u = curl(A) by central differences. Boundaries: tight (A = 0), expanded (box grown by half its size per
// side), free-space (Dirichlet A = 1/(4 pi) Sum alpha / |x - x_p|, mollified, from the sources).
#pragma once

#include <memory>

#include "grid/uniform_grid.h"
#include "velocity/kernel.h"
#include "vorton/settings.h"

namespace vorton::detail {

class PoissonSolver;  // Private to poisson.cpp; persistent multigrid levels reused across steps.

struct PoissonSolverDeleter {
    void operator()(PoissonSolver* p) const;
};
using PoissonSolverPtr = std::unique_ptr<PoissonSolver, PoissonSolverDeleter>;
PoissonSolverPtr CreatePoissonSolver();

struct PoissonReport {
    int cycles = 0;          ///< V-cycles used (max over the 3 components).
    float residual = 0.0f;   ///< Final relative residual |r| / |rhs| (max over components).
    bool converged = false;  ///< residual < tolerance within the cycle cap.
};

/// Solves on `grid` (Tight/FreeSpace) or on the grid grown by half its size per side (Expanded);
/// *velocityGrid receives the grid the velocity lives on and *velocity the node velocities.
/// `pos`/`vort`/`radius` are the vortons (splatted as sources), `src` serves the free-space boundary.
PoissonReport PoissonVelocity(PoissonSolver& solver, const Vec3Array& pos, const Vec3Array& vort,
                              const std::vector<float>& radius, const SourceSet& src, const UniformGrid& grid,
                              PoissonBoundary bc, float tolerance, int maxCycles, UniformGrid* velocityGrid,
                              Vec3Array* velocity);
/// The same with an explicit opening angle for the free-space boundary sum (0 = exact direct sum; the
/// overload above uses 0.5). For tests and benchmarks.
PoissonReport PoissonVelocity(PoissonSolver& solver, const Vec3Array& pos, const Vec3Array& vort,
                              const std::vector<float>& radius, const SourceSet& src, const UniformGrid& grid,
                              PoissonBoundary bc, float tolerance, int maxCycles, double boundaryTheta,
                              UniformGrid* velocityGrid, Vec3Array* velocity);

/// The grid grown by half its extent on each side of every non-collapsed axis, same node counts (so cells
/// twice as long): the domain of the `expanded` boundary mode.
UniformGrid ExpandedGrid(const UniformGrid& grid);

}  // namespace vorton::detail
