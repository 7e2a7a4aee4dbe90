// SPDX-License-Identifier: MIT
// Stage 1-2 of the step (SPEC §2): fit the grid, mollify, and evaluate velocity from vorticity with the
// selected method at the vortons, at the grid nodes (for tracers and stretching) and at the tracers.
#pragma once

#include <cstdint>
#include <vector>

#include "core/arrays.h"
#include "core/particle_sets.h"
#include "core/timer.h"
#include "grid/node_mask.h"
#include "grid/uniform_grid.h"
#include "velocity/kernel.h"
#include "velocity/poisson.h"
#include "velocity/treecode.h"
#include "vorton/settings.h"

namespace vorton::detail {

/// Everything the velocity stage produces in one evaluation and the later stages reuse.
struct VelocityContext {
    UniformGrid grid;  ///< Grid fitted this step (partition grid for PSE, sampling grid).
    UniformGrid velocityGrid;  ///< Grid the node velocity lives on (== grid except Poisson expanded).
    float coreLength = 0.0f;  ///< Mollified core radius L*h this step (0 when mollify is off).
    SourceSet sources;
    SourceSet picSources;  ///< One temporary source per grid node (regrid pic).
    Vec3Array picAlpha, picNodeAlpha;  ///< Scratch of the PIC splat.
    SlabBins splatBins;  ///< Scratch of the PIC splat.
    Vec3Array nodePositions;
    /// Valid when hasNodeVelocity: at every node, or (treecode methods, nodesReadAnywhere false) at the
    /// nodes the vortons and tracers read (their stencils and, when stretching or relaxation read the
    /// Jacobian at the vortons, its differences), the others 0.
    Vec3Array nodeVelocity;
    bool hasNodeVelocity = false;
    /// Set by the step before it runs (NodesReadAnywhere): a later stage reads the node velocity away from
    /// the vortons and tracers, so every node is evaluated. True by default (always correct).
    bool nodesReadAnywhere = true;
    NodeMask nodeMask;                     ///< Scratch: nodes the particles read.
    std::vector<std::uint8_t> nodeNeeded;  ///< Per node: 1 = evaluated (when the mask is in use).
    PackedField packedVelocity;  ///< nodeVelocity packed for sampling (grid methods, tracers).
    std::vector<float> nodeJacobian[9];  ///< d u_a / d x_b at nodes (stretching), when computed.
    bool hasNodeJacobian = false;
    TreeCodePtr tree;
    PoissonSolverPtr poisson;
    PoissonReport poissonReport;
    Vec3Array scratchTargets, scratchVelocity;
    std::vector<std::uint32_t> outsideIndex;  ///< Particles outside the grid (evaluated directly).
    std::vector<std::uint8_t> outsideFlags;  ///< Per particle: 1 = outside the grid (scratch, reused).
};

/// Step 1: the grid of a velocity evaluation around the vortons and the tracers (tpos may be null), about one
/// cell per vorton, with a margin of the largest vorton radius; tracerBox: their box when known, or null.
UniformGrid FitVelocityGrid(const Vec3Array& vpos, const std::vector<float>& radius, const Vec3Array* tpos,
                            const float* tracerBox);

/// Step 2: the auto-mollified core length L h of that grid (h the k-th root of its cell measure), 0 when
/// Settings::mollify is off. Each vorton's core is max(this, its radius) (kernel.h).
float MollifiedCoreLength(const Settings& s, const UniformGrid& grid);

/// Where the velocity stage evaluates and writes: the vortons' (or predictor) positions and velocities, and
/// optionally tracers with the box of their positions when it is known (used once, then cleared).
struct VelocityTargets {
    const Vec3Array& vortons;
    Vec3Array* vortonVelocity;
    const Vec3Array* tracers = nullptr;
    Vec3Array* tracerVelocity = nullptr;
    PositionBox* tracerBox = nullptr;
};

/// True when a stage after the velocity stage reads the node velocity (or its Jacobian) at points other
/// than the vortons' and tracers' own positions, so that every node must be evaluated: the bodies (fluid
/// velocity at their contact points), adaptive sub-stepping (the largest node gradient over the grid) and
/// the remesh's subgrid eddy viscosity (the Jacobian at lattice nodes).
bool NodesReadAnywhere(const Settings& settings, bool haveBodies);

/// Evaluates the velocity induced by the vortons (their vorticity and radii; at positions t.vortons, the
/// vortons possibly moved by a predictor step) into *t.vortonVelocity, and at the tracers t.tracers into
/// *t.tracerVelocity (may be null). Updates vc; adds its phase times to log and sets log.verifiedFinite.
/// With deferTracers the grid still covers the tracers but they are not sampled: SampleTracerVelocity does
/// that later (the step runs it alongside the vorton stages).
void EvaluateVelocity(const Settings& settings, const VortonSet& vortons, const VelocityTargets& t,
                      VelocityContext& vc, StageLog& log, bool deferTracers = false);

/// Step 5 of EvaluateVelocity: the node velocity of the last evaluation sampled at the tracers `tpos` into
/// *ut (outside the grid: direct summation), timed as the velocity phase into *ms. Returns true when every
/// value written is finite. Reads only the velocity context and the tracers, so it may run concurrently
/// with the vorton stages (stretching, baroclinic, combustion, PSE, heat).
bool SampleTracerVelocity(const Settings& settings, VelocityContext& vc, const Vec3Array& tpos, Vec3Array* ut,
                          double* ms);

}  // namespace vorton::detail
