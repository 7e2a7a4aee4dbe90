// SPDX-License-Identifier: MIT
// The per-step uniform grid (SPEC §2.1): fitted around the particles, power-of-two cells with a total
// close to the vorton count, a margin of one vorton radius, zero-extent axes collapsed (2-D scenes).
// Provides trilinear interpolation and splatting (the same weights, so splatting conserves totals) and a
// central-difference Jacobian (one-sided at the faces), all exact on linear fields.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/arrays.h"
#include "vorton/math.h"

namespace vorton::detail {

/// Trilinear stencil of one point: 8 node indices and weights (weights sum to 1).
struct Stencil {
    std::size_t index[8];
    float weight[8];
};

struct UniformGrid {
    Vec3 min{0, 0, 0};       ///< Position of node (0,0,0).
    float cell[3] = {1, 1, 1};  ///< Cell size per axis (0 on a collapsed axis).
    int nodes[3] = {1, 1, 1};   ///< Nodes per axis = cells + 1 (1 on a collapsed axis).

    std::size_t NodeCount() const { return std::size_t(nodes[0]) * nodes[1] * nodes[2]; }
    std::size_t Index(int i, int j, int k) const { return std::size_t(i) + std::size_t(nodes[0]) * (j + std::size_t(nodes[1]) * k); }
    Vec3 NodePosition(int i, int j, int k) const {
        return {min.x + cell[0] * float(i), min.y + cell[1] * float(j), min.z + cell[2] * float(k)};
    }
    Vec3 Max() const { return NodePosition(nodes[0] - 1, nodes[1] - 1, nodes[2] - 1); }
    bool Collapsed(int axis) const { return nodes[axis] == 1; }
    /// Volume (3-D), area (2-D) or length (1-D) of one cell over the non-collapsed axes.
    double CellMeasure(int* activeAxes) const;
    /// True when p lies inside the grid box (on collapsed axes: any coordinate is accepted).
    bool Contains(Vec3 p) const;
    /// Stencil of p; p must be inside (Contains), coordinates are clamped against round-off.
    Stencil StencilAt(Vec3 p) const;
    /// Positions of all nodes in index order.
    void NodePositions(Vec3Array* out) const;
};

/// Fits the grid to the points (robustly: points beyond a wide quantile box are outliers and do not
/// stretch the grid). `targetCells` is the desired total cell count (≈ vorton count), `margin` is added on
/// every non-collapsed axis.
UniformGrid FitGrid(const Vec3Array& points, const Vec3Array* extraPoints, std::size_t targetCells, float margin);

/// Trilinear interpolation of a node field.
Vec3 Interpolate(const UniformGrid& g, const Vec3Array& field, Vec3 p);
float InterpolateScalar(const UniformGrid& g, const std::vector<float>& field, Vec3 p);

/// Jacobian J[a][b] = d u_a / d x_b at every node: central differences, one-sided at the faces,
/// zero along collapsed axes. Output: 9 arrays (row-major a*3+b), each NodeCount() long.
void NodeJacobian(const UniformGrid& g, const Vec3Array& field, std::vector<float> (&jac)[9]);
/// Trilinear interpolation of the node Jacobian at p.
void InterpolateJacobian(const UniformGrid& g, const std::vector<float> (&jac)[9], Vec3 p, float out[9]);

/// Serial trilinear splat of `values` (one per point) into `field` (accumulates). Deterministic
/// (point order). Use SplatParallel for large counts.
void SplatScalar(const UniformGrid& g, const Vec3Array& pos, const std::vector<float>& values,
                 std::vector<float>* field);
/// Deterministic parallel splat of 3-vectors: points are binned by z-slab and the slabs are processed in
/// even/odd phases so that no two tasks write the same node (SPEC §5 technique).
void SplatVec3(const UniformGrid& g, const Vec3Array& pos, const Vec3Array& values, Vec3Array* field);

}  // namespace vorton::detail
