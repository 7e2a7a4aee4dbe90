// SPDX-License-Identifier: MIT
// The per-step uniform grid (SPEC §2.1): fitted around the particles, power-of-two cells with a total
// close to the vorton count, a margin of one vorton radius, zero-extent axes collapsed (2-D scenes).
// Provides trilinear interpolation and splatting (the same weights, so splatting conserves totals) and a
// central-difference Jacobian (one-sided at the faces), all exact on linear fields.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/arrays.h"
#include "core/parallel.h"
#include "vorton/math.h"

namespace vorton::detail {

/// One axis of a trilinear stencil from t = (x - min) / cell (in cells): the lower node
/// clamp(floor(t), 0, top) with top = nodes - 2, and the fraction clamp(t - i, 0, 1). floor commutes with
/// the integer clamp and t >= 0 after it, so truncation is floor (no libm call; vectorises); the operand
/// order sends a NaN t to node 0. Shared by StencilAt and the vectorised sampler (velocity, tracer scalars).
inline int StencilNode(float t, float top) { return int(std::max(0.0f, std::min(t, top))); }
inline float StencilFraction(float t, int i) { return std::min(std::max(t - float(i), 0.0f), 1.0f); }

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
    bool Contains(Vec3 p) const {
        const Vec3 mx = Max();
        for (int a = 0; a < 3; ++a)
            if (!Collapsed(a) && !(p[a] >= min[a] && p[a] <= mx[a])) return false;
        return true;
    }
    /// Stencil of p; p must be inside (Contains), coordinates are clamped against round-off. Inline: it
    /// is the inner loop of every particle-grid transfer (tracer sampling is most of a tracer-heavy step).
    Stencil StencilAt(Vec3 p) const {
        const std::size_t axisStride[3] = {1, std::size_t(nodes[0]), std::size_t(nodes[0]) * std::size_t(nodes[1])};
        std::size_t base = 0, stride[3];
        float f[3];
        for (int a = 0; a < 3; ++a) {
            if (Collapsed(a)) {  // the "upper" node is the same node, with weight 0
                stride[a] = 0;
                f[a] = 0.0f;
                continue;
            }
            const float t = (p[a] - min[a]) / cell[a];
            const int i = StencilNode(t, float(nodes[a] - 2));
            f[a] = StencilFraction(t, i);
            base += std::size_t(i) * axisStride[a];
            stride[a] = axisStride[a];
        }
        Stencil s;
        int c = 0;
        for (int dk = 0; dk < 2; ++dk)
            for (int dj = 0; dj < 2; ++dj)
                for (int di = 0; di < 2; ++di, ++c) {
                    const float wx = di ? f[0] : 1.0f - f[0];
                    const float wy = dj ? f[1] : 1.0f - f[1];
                    const float wz = dk ? f[2] : 1.0f - f[2];
                    s.index[c] = base + std::size_t(di) * stride[0] + std::size_t(dj) * stride[1] + std::size_t(dk) * stride[2];
                    s.weight[c] = wx * wy * wz;
                }
        return s;
    }
    /// Positions of all nodes in index order.
    void NodePositions(Vec3Array* out) const;
};

/// Fits the grid to the points (robustly: points beyond a wide quantile box are outliers and do not
/// stretch the grid). `targetCells` is the desired total cell count (≈ vorton count), `margin` is added on
/// every non-collapsed axis. `extraBox` (optional): the bounding box of all extra points (lo xyz, hi xyz)
/// when the caller knows it; the result is the same, without a pass over the extra points.
UniformGrid FitGrid(const Vec3Array& points, const Vec3Array* extraPoints, std::size_t targetCells, float margin,
                    const float* extraBox = nullptr);

/// Trilinear interpolation of a node field (inline: see StencilAt).
inline Vec3 Interpolate(const UniformGrid& g, const Vec3Array& field, Vec3 p) {
    const Stencil s = g.StencilAt(p);
    Vec3 r{0, 0, 0};
    for (int c = 0; c < 8; ++c) {
        const std::size_t i = s.index[c];
        const float w = s.weight[c];
        r.x += w * field.x[i];
        r.y += w * field.y[i];
        r.z += w * field.z[i];
    }
    return r;
}
/// What one InterpolateRange call found: points outside the grid, and whether a value written was not
/// finite (then the caller's finiteness check must scan the output).
struct SampleCount {
    std::size_t outside = 0;
    bool nonFinite = false;
};
/// A node field packed as x, y, z, 0 per node, so that the vectorised sampler reads a stencil corner with
/// one 16-byte load instead of three gathers (PackField: parallel, fixed chunks).
struct PackedField {
    std::vector<float> xyz0;
};
void PackField(const Vec3Array& field, PackedField* out);
/// Interpolate(g, field, p[i]) into out[i] for i in [begin, end) and points inside the grid (Contains);
/// the others are left unwritten and flagged outside[i] = 1 (inside ones 0). Vectorised across points
/// with the same per-lane arithmetic as Interpolate: the same bits on every ISA (grid_sample.cpp).
SampleCount InterpolateRange(const UniformGrid& g, const PackedField& field, const Vec3Array& p, std::size_t begin,
                             std::size_t end, Vec3Array* out, std::uint8_t* outside);
/// Channels 0..channels-1 (1 or 4) of a packed field at the points [begin, end) into out[c][i] (a null
/// out[c] is skipped), 0 outside the grid, offset0 added to channel 0 (the tracer scalars: ambient
/// temperature + excess). Vectorised like InterpolateRange. Returns true when every value written is finite.
bool InterpolateChannels(const UniformGrid& g, const PackedField& field, int channels, const Vec3Array& p,
                         std::size_t begin, std::size_t end, float* const out[4], float offset0);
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
/// Points binned by the z-slab of their trilinear stencil, for the deterministic parallel scatters (SPEC §5
/// technique): slab s writes node layers s and s + 1, so the even slabs can run in parallel, then the odd
/// ones, and no two tasks write one node. A stable counting sort (point order is kept within a slab); the
/// buffers persist across calls, so a warm step allocates nothing.
struct SlabBins {
    std::vector<std::uint32_t> start, order, fill;  ///< Points of slab s: order[start[s] .. start[s + 1]).
    std::vector<int> slabOf;
    void Build(const UniformGrid& g, const Vec3Array& pos);
    /// body(p) for every point p, slab by slab in even/odd phases (parallel over the slabs of a phase).
    template <class Body>
    void ForEachPhased(const Body& body) const {
        const int slabs = int(start.size()) - 1;
        for (int phase = 0; phase < 2; ++phase) {
            const std::size_t count = std::size_t((slabs - phase + 1) / 2);
            ParallelChunks(count, 1, [&](std::size_t b, std::size_t e) {
                for (std::size_t t = b; t < e; ++t) {
                    const std::size_t slab = 2 * t + std::size_t(phase);
                    for (std::uint32_t o = start[slab]; o < start[slab + 1]; ++o) body(order[o]);
                }
            });
        }
    }
};
/// Deterministic parallel splat of 3-vectors (accumulates into field, sized here) over SlabBins.
void SplatVec3(const UniformGrid& g, const Vec3Array& pos, const Vec3Array& values, Vec3Array* field,
               SlabBins* bins);

}  // namespace vorton::detail
