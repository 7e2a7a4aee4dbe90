// SPDX-License-Identifier: MIT
// TEMPORARY placeholder until the multigrid solver lands (issue 3): direct summation at the nodes.
#include "velocity/poisson.h"

#include "velocity/direct.h"

namespace vorton::detail {

class PoissonSolver {};
void PoissonSolverDeleter::operator()(PoissonSolver* p) const { delete p; }
PoissonSolverPtr CreatePoissonSolver() { return PoissonSolverPtr(new PoissonSolver); }

PoissonReport PoissonVelocity(PoissonSolver&, const Vec3Array&, const Vec3Array&, const std::vector<float>&,
                              const SourceSet& src, const UniformGrid& grid, PoissonBoundary, float, int,
                              UniformGrid* velocityGrid, Vec3Array* velocity) {
    Vec3Array nodes;
    grid.NodePositions(&nodes);
    DirectVelocity(src, nodes, velocity);
    *velocityGrid = grid;
    return {};
}

}  // namespace vorton::detail
