// SPDX-License-Identifier: MIT
// Trilinear sampling of a node field at many particles (see uniform_grid.h, InterpolateRange): the inner
// loop of every tracer-heavy step. Vectorised across particles in blocks of 16 with per-lane arithmetic
// identical to UniformGrid::StencilAt + Interpolate, so the bits equal the scalar path on every ISA.
#include <algorithm>
#include <cstdint>

#include "grid/uniform_grid.h"

namespace vorton::detail {

namespace {

constexpr int kLanes = 16;

struct GridConstants {
    float min[3], cell[3], max[3], top[3];
    int stride[3];   // node index stride per axis (0 on a collapsed axis)
    int offset[8];   // index offset of the 8 stencil corners from the base node (c = di + 2 dj + 4 dk)
    bool collapsed[3];
};

GridConstants Constants(const UniformGrid& g) {
    GridConstants k{};
    const Vec3 mx = g.Max();
    const int axisStride[3] = {1, g.nodes[0], g.nodes[0] * g.nodes[1]};
    for (int a = 0; a < 3; ++a) {
        k.collapsed[a] = g.Collapsed(a);
        k.min[a] = g.min[a];
        k.cell[a] = k.collapsed[a] ? 1.0f : g.cell[a];
        k.max[a] = mx[a];
        k.top[a] = float(g.nodes[a] - 2);
        k.stride[a] = k.collapsed[a] ? 0 : axisStride[a];
    }
    for (int c = 0; c < 8; ++c) k.offset[c] = (c & 1) * k.stride[0] + ((c >> 1) & 1) * k.stride[1] + (c >> 2) * k.stride[2];
    return k;
}

// 16 points (p*[0..15]) -> out*[l] for the inside ones, outside[l] = 1 for the others (l < count).
__attribute__((target_clones("avx512f", "avx2", "default"))) void SampleBlock16(
    const GridConstants& k, const float* __restrict fx, const float* __restrict fy, const float* __restrict fz,
    const float* __restrict px, const float* __restrict py, const float* __restrict pz, int count,
    float* __restrict ox, float* __restrict oy, float* __restrict oz, std::uint8_t* __restrict outside) {
    float f[3][kLanes];
    int base[kLanes], in[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        base[l] = 0;
        in[l] = 1;
    }
    const float* p[3] = {px, py, pz};
    for (int a = 0; a < 3; ++a) {
        if (k.collapsed[a]) {
            for (int l = 0; l < kLanes; ++l) f[a][l] = 0.0f;
            continue;
        }
        const float lo = k.min[a], hi = k.max[a], cell = k.cell[a], top = k.top[a];
        const int stride = k.stride[a];
        for (int l = 0; l < kLanes; ++l) in[l] &= int(p[a][l] >= lo) & int(p[a][l] <= hi);
        for (int l = 0; l < kLanes; ++l) {
            const float t = (p[a][l] - lo) / cell;
            const int i = StencilNode(t, top);
            f[a][l] = StencilFraction(t, i);
            base[l] += i * stride;
        }
    }
    float rx[kLanes], ry[kLanes], rz[kLanes];
    for (int l = 0; l < kLanes; ++l) rx[l] = ry[l] = rz[l] = 0.0f;
    for (int c = 0; c < 8; ++c) {
        const bool di = c & 1, dj = (c >> 1) & 1, dk = c >> 2;
        const int off = k.offset[c];
        for (int l = 0; l < kLanes; ++l) {
            const float wx = di ? f[0][l] : 1.0f - f[0][l];
            const float wy = dj ? f[1][l] : 1.0f - f[1][l];
            const float wz = dk ? f[2][l] : 1.0f - f[2][l];
            const float w = wx * wy * wz;
            const int idx = base[l] + off;
            rx[l] += w * fx[idx];
            ry[l] += w * fy[idx];
            rz[l] += w * fz[idx];
        }
    }
    for (int l = 0; l < count; ++l) {
        outside[l] = std::uint8_t(!in[l]);
        if (in[l]) {
            ox[l] = rx[l];
            oy[l] = ry[l];
            oz[l] = rz[l];
        }
    }
}

}  // namespace

void InterpolateRange(const UniformGrid& g, const Vec3Array& field, const Vec3Array& p, std::size_t begin,
                      std::size_t end, Vec3Array* out, std::uint8_t* outside) {
    if (g.NodeCount() >= (std::size_t(1) << 31)) {  // int indices below; a grid this large never fits anyway
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 x = p.get(i);
            outside[i] = !g.Contains(x);
            if (!outside[i]) out->set(i, Interpolate(g, field, x));
        }
        return;
    }
    const GridConstants k = Constants(g);
    std::size_t i = begin;
    for (; i + kLanes <= end; i += kLanes)
        SampleBlock16(k, field.x.data(), field.y.data(), field.z.data(), &p.x[i], &p.y[i], &p.z[i], kLanes,
                      &out->x[i], &out->y[i], &out->z[i], &outside[i]);
    if (i == end) return;
    // Tail: padded copies (padding at the grid's first node, which is inside and never stored).
    float px[kLanes], py[kLanes], pz[kLanes], ox[kLanes], oy[kLanes], oz[kLanes];
    std::uint8_t flags[kLanes];
    const int count = int(end - i);
    for (int l = 0; l < kLanes; ++l) {
        px[l] = l < count ? p.x[i + l] : g.min.x;
        py[l] = l < count ? p.y[i + l] : g.min.y;
        pz[l] = l < count ? p.z[i + l] : g.min.z;
    }
    SampleBlock16(k, field.x.data(), field.y.data(), field.z.data(), px, py, pz, count, ox, oy, oz, flags);
    for (int l = 0; l < count; ++l) {
        outside[i + l] = flags[l];
        if (!flags[l]) out->set(i + l, {ox[l], oy[l], oz[l]});
    }
}

}  // namespace vorton::detail
