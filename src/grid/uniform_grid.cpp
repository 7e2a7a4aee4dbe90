// SPDX-License-Identifier: MIT
// Uniform grid fitting, trilinear interpolation/splatting and the central-difference Jacobian.
#include "grid/uniform_grid.h"

#include <algorithm>
#include <limits>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

int NextPow2(double x) {
    int n = 1;
    while (n < x && n < (1 << 20)) n <<= 1;
    return n;
}

// Robust allowed range along one axis: the box spanned by the 1 % and 99 % quantiles, widened by 4x its
// width on both sides; everything for fewer than 64 values. A stray particle 1e6 units away is outside.
void AllowedRange(float* scratch, std::size_t n, float* allowLo, float* allowHi) {
    if (n < 64) {
        *allowLo = -std::numeric_limits<float>::infinity();
        *allowHi = std::numeric_limits<float>::infinity();
        return;
    }
    const std::size_t i0 = n / 100, i1 = n - 1 - n / 100;
    std::nth_element(scratch, scratch + i0, scratch + n);
    const float q0 = scratch[i0];
    // Everything after i0 is >= q0 now: the upper quantile is in that part.
    std::nth_element(scratch + i0 + 1, scratch + i1, scratch + n);
    const float q1 = scratch[i1];
    const float w = std::max(q1 - q0, 1e-6f * (std::fabs(q0) + std::fabs(q1)) + 1e-30f);
    *allowLo = q0 - 4.0f * w;
    *allowHi = q1 + 4.0f * w;
}

// Quantiles are estimated from at most this many points (a fixed stride through the points, so the
// sample depends only on the input): the allowed box is 9x the quantile box, and the 1 % quantile of 4096
// samples is within 0.2 % of rank of the exact one, plenty. (nth_element is branchy: with 16384 samples
// the selection alone cost 0.4 ms per step of the 256k-tracer reference load.)
constexpr std::size_t kQuantileSample = 4096;

// Bounding box of the points inside the allowed box: 16 lanes of min/max per leaf, a deterministic parallel
// reduction (min/max are exact, so the result is the serial one for any thread count). A tracer-heavy step
// reads 3 MB here when the tracers' box is not known.
Bounds BulkBox(const Vec3Array& p, const float allowLo[3], const float allowHi[3]) {
    constexpr int kLanes = LaneBounds16::kLanes;
    return ReduceHalving<Bounds>(
        0, p.size(), 16384,
        [&](std::size_t b, std::size_t e) {
            LaneBounds16 lanes;
            const float *px = p.x.data(), *py = p.y.data(), *pz = p.z.data();
            auto lane = [&](std::size_t i, int l) {
                const float x = px[i], y = py[i], z = pz[i];
                const bool in = (x >= allowLo[0]) & (x <= allowHi[0]) & (y >= allowLo[1]) & (y <= allowHi[1]) &
                                (z >= allowLo[2]) & (z <= allowHi[2]);
                lanes.Add(l, x, y, z, in);
            };
            std::size_t i = b;
            for (; i + kLanes <= e; i += kLanes)
                for (int l = 0; l < kLanes; ++l) lane(i + l, l);
            for (int l = 0; i < e; ++i, ++l) lane(i, l);
            return lanes.Fold();
        },
        [](Bounds l, const Bounds& r) {
            l.Merge(r);
            return l;
        });
}

}  // namespace

double UniformGrid::CellMeasure(int* activeAxes) const {
    double m = 1.0;
    int active = 0;
    for (int a = 0; a < 3; ++a)
        if (!Collapsed(a)) {
            m *= cell[a];
            ++active;
        }
    if (activeAxes) *activeAxes = active;
    return active ? m : 0.0;
}

void UniformGrid::NodePositions(Vec3Array* out) const {
    out->resize(NodeCount());
    ParallelChunks(std::size_t(nodes[2]), 1, [&](std::size_t kb, std::size_t ke) {
        for (int k = int(kb); k < int(ke); ++k)
            for (int j = 0; j < nodes[1]; ++j)
                for (int i = 0; i < nodes[0]; ++i) out->set(Index(i, j, k), NodePosition(i, j, k));
    });
}

UniformGrid FitGrid(const Vec3Array& points, const Vec3Array* extra, std::size_t targetCells, float margin,
                    const float* extraBox) {
    UniformGrid g;
    const std::size_t n = points.size() + (extra ? extra->size() : 0);
    if (n == 0) return g;
    float lo[3], hi[3], allowLo[3], allowHi[3];
    const std::size_t stride = (n + kQuantileSample - 1) / kQuantileSample;
    // The three axes are independent: selected in parallel (the selection is serial, branchy work).
    auto axisRange = [&](int a) {
        const std::vector<float>* axis[2] = {a == 0 ? &points.x : a == 1 ? &points.y : &points.z,
                                             extra ? (a == 0 ? &extra->x : a == 1 ? &extra->y : &extra->z) : nullptr};
        // Every stride-th point of the concatenation points ++ extra: at most kQuantileSample, on the stack
        // (no allocation in a step).
        float scratch[kQuantileSample];
        std::size_t m = 0;
        for (std::size_t i = 0; i < n; i += stride)
            scratch[m++] = i < points.size() ? (*axis[0])[i] : (*axis[1])[i - points.size()];
        AllowedRange(scratch, m, &allowLo[a], &allowHi[a]);
    };
    if (n >= 4 * kQuantileSample)
        tbb::parallel_invoke([&] { axisRange(0); }, [&] { axisRange(1); }, [&] { axisRange(2); });
    else
        for (int a = 0; a < 3; ++a) axisRange(a);
    // The box of the bulk: the points inside the allowed range on every axis. (Per-axis bounds would keep
    // an outlier's in-range coordinates: a vorton at (1e6, 0, 0) pinned the z range of a ring rising
    // along z at z = 0, so the cells grew with the ring's travel and the mollification with them.)
    Bounds box = BulkBox(points, allowLo, allowHi);
    // The extra points' box is known: when it lies in the allowed range every extra point does, and it is
    // their bulk box (without reading them).
    bool known = extra && extraBox && extra->size() > 0;
    for (int a = 0; a < 3 && known; ++a) known = extraBox[a] >= allowLo[a] && extraBox[3 + a] <= allowHi[a];
    if (known) {
        Bounds e;
        for (int a = 0; a < 3; ++a) {
            e.lo[a] = extraBox[a];
            e.hi[a] = extraBox[3 + a];
        }
        box.Merge(e);
    } else if (extra) {
        box.Merge(BulkBox(*extra, allowLo, allowHi));
    }
    if (box.Empty()) {
        // Every point is outlying on some axis (cannot happen with >= 64 points per axis in one cloud, but
        // keep a valid box): all of them.
        constexpr float kInf = Bounds::kInf;
        const float everyLo[3] = {-kInf, -kInf, -kInf}, everyHi[3] = {kInf, kInf, kInf};
        box = BulkBox(points, everyLo, everyHi);
        if (extra) box.Merge(BulkBox(*extra, everyLo, everyHi));
    }
    for (int a = 0; a < 3; ++a) {
        lo[a] = box.lo[a];
        hi[a] = box.hi[a];
    }
    const float maxExtent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    bool active[3];
    double measure = 1.0;
    int activeCount = 0;
    float ext[3];
    for (int a = 0; a < 3; ++a) {
        // An axis with no extent (all particles in one plane) collapses: the scene is 2-D there.
        active[a] = (hi[a] - lo[a]) > 1e-6f * maxExtent && maxExtent > 0.0f;
        if (active[a]) {
            lo[a] -= margin;
            hi[a] += margin;
            ext[a] = hi[a] - lo[a];
            measure *= ext[a];
            ++activeCount;
        } else {
            ext[a] = 0.0f;
        }
    }
    g.min = {lo[0], lo[1], lo[2]};
    if (activeCount == 0) {
        // Every particle at one point: a single node; interpolation returns that node's value.
        for (int a = 0; a < 3; ++a) {
            g.nodes[a] = 1;
            g.cell[a] = 0.0f;
        }
        return g;
    }
    const double cells = double(std::max<std::size_t>(targetCells, 1));
    const double h = RootN(measure / cells, activeCount);
    int dims[3];
    for (int a = 0; a < 3; ++a) dims[a] = active[a] ? NextPow2(std::max(1.0, std::ceil(ext[a] / h))) : 1;
    // Reference rule: halve all axes while the total is at least 8x the target.
    while (double(dims[0]) * dims[1] * dims[2] >= 8.0 * cells && (dims[0] > 1 || dims[1] > 1 || dims[2] > 1))
        for (int a = 0; a < 3; ++a) dims[a] = std::max(1, dims[a] / 2);
    for (int a = 0; a < 3; ++a) {
        if (active[a]) {
            dims[a] = std::max(dims[a], 1);
            g.nodes[a] = dims[a] + 1;
            g.cell[a] = ext[a] / float(dims[a]);
        } else {
            g.nodes[a] = 1;
            g.cell[a] = 0.0f;
        }
    }
    return g;
}

float InterpolateScalar(const UniformGrid& g, const std::vector<float>& field, Vec3 p) {
    const Stencil s = g.StencilAt(p);
    float r = 0.0f;
    for (int c = 0; c < 8; ++c) r += s.weight[c] * field[s.index[c]];
    return r;
}

void NodeJacobian(const UniformGrid& g, const Vec3Array& field, std::vector<float> (&jac)[9]) {
    const std::size_t n = g.NodeCount();
    for (auto& j : jac) j.resize(n);
    const std::vector<float>* comp[3] = {&field.x, &field.y, &field.z};
    const int n0 = g.nodes[0], n1 = g.nodes[1], nk = g.nodes[2];
    const std::size_t step[3] = {1, std::size_t(n0), std::size_t(n0) * std::size_t(n1)};
    // d/dx_b at node c: (u[hi] - u[lo]) / ((hi - lo) h_b) with lo, hi = c -/+ 1 clamped to the grid, i.e.
    // the factor 1 / (2 h_b) inside and 1 / (1 h_b) at the faces (the same float expressions), 0 on a
    // collapsed axis. Rows of nodes along x are contiguous: each difference is one vectorisable row loop.
    float inner[3], face[3];
    for (int b = 0; b < 3; ++b) {
        inner[b] = 1.0f / (2.0f * g.cell[b]);
        face[b] = 1.0f / (1.0f * g.cell[b]);
    }
    ParallelChunks(std::size_t(nk), 1, [&](std::size_t kb, std::size_t ke) {
        for (std::size_t k = kb; k < ke; ++k)
            for (int j = 0; j < n1; ++j) {
                const std::size_t row = step[1] * std::size_t(j) + step[2] * k;
                const std::size_t rowIndex[3] = {std::size_t(0), std::size_t(j), k};
                for (int b = 0; b < 3; ++b) {
                    if (g.Collapsed(b)) {
                        for (int a = 0; a < 3; ++a) std::fill_n(jac[a * 3 + b].begin() + std::ptrdiff_t(row), n0, 0.0f);
                        continue;
                    }
                    for (int a = 0; a < 3; ++a) {
                        const float* u = comp[a]->data();
                        float* __restrict out = jac[a * 3 + b].data() + row;
                        if (b == 0) {
                            const float* r = u + row;
                            out[0] = (r[1] - r[0]) * face[0];
                            for (int i = 1; i + 1 < n0; ++i) out[i] = (r[i + 1] - r[i - 1]) * inner[0];
                            out[n0 - 1] = (r[n0 - 1] - r[n0 - 2]) * face[0];
                        } else {
                            // Rows below and above on axis b (the row itself at a face).
                            const std::size_t at = rowIndex[b], top = std::size_t(g.nodes[b]) - 1;
                            const float* lo = u + row - (at > 0 ? step[b] : 0);
                            const float* hi = u + row + (at < top ? step[b] : 0);
                            const float f = at > 0 && at < top ? inner[b] : face[b];
                            for (int i = 0; i < n0; ++i) out[i] = (hi[i] - lo[i]) * f;
                        }
                    }
                }
            }
    });
}

void InterpolateJacobian(const UniformGrid& g, const std::vector<float> (&jac)[9], Vec3 p, float out[9]) {
    const Stencil s = g.StencilAt(p);
    for (int m = 0; m < 9; ++m) {
        float r = 0.0f;
        for (int c = 0; c < 8; ++c) r += s.weight[c] * jac[m][s.index[c]];
        out[m] = r;
    }
}

void SplatScalar(const UniformGrid& g, const Vec3Array& pos, const std::vector<float>& values,
                 std::vector<float>* field) {
    field->resize(g.NodeCount(), 0.0f);
    for (std::size_t p = 0; p < pos.size(); ++p) {
        const Stencil s = g.StencilAt(pos.get(p));
        for (int c = 0; c < 8; ++c) (*field)[s.index[c]] += s.weight[c] * values[p];
    }
}

void SlabBins::Build(const UniformGrid& g, const Vec3Array& pos) {
    const std::size_t np = pos.size();
    const int slabs = std::max(1, g.nodes[2] - 1);
    start.assign(std::size_t(slabs) + 1, 0);
    order.resize(np);
    slabOf.resize(np);
    for (std::size_t p = 0; p < np; ++p) {
        int k = 0;
        if (!g.Collapsed(2)) k = CellIndex((pos.z[p] - g.min.z) / g.cell[2], slabs);
        slabOf[p] = k;
        ++start[std::size_t(k) + 1];
    }
    for (int s = 0; s < slabs; ++s) start[std::size_t(s) + 1] += start[std::size_t(s)];
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < np; ++p) order[fill[std::size_t(slabOf[p])]++] = std::uint32_t(p);
}

void SplatVec3(const UniformGrid& g, const Vec3Array& pos, const Vec3Array& values, Vec3Array* field,
               SlabBins* bins) {
    field->resize(g.NodeCount());
    bins->Build(g, pos);
    bins->ForEachPhased([&](std::uint32_t p) {
        const Stencil st = g.StencilAt(pos.get(p));
        for (int c = 0; c < 8; ++c) {
            const float w = st.weight[c];
            field->x[st.index[c]] += w * values.x[p];
            field->y[st.index[c]] += w * values.y[p];
            field->z[st.index[c]] += w * values.z[p];
        }
    });
}

}  // namespace vorton::detail
