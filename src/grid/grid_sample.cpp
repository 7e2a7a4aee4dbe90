// SPDX-License-Identifier: MIT
// Trilinear sampling of a node field at many particles (see uniform_grid.h, InterpolateRange): the inner
// loop of every tracer-heavy step. Vectorised across particles in blocks of 16 with per-lane arithmetic
// identical to UniformGrid::StencilAt + Interpolate, so the bits equal the scalar path on every ISA.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "grid/uniform_grid.h"

#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

namespace {

constexpr int kLanes = 16;
typedef float V4 __attribute__((vector_size(16)));  // x, y, z, 0 of one packed node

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

// One axis of the stencil for 16 lanes (StencilNode / StencilFraction, as StencilAt): node index times the
// axis stride added to base, fraction in f, and the inside test folded into in. The loop vectorises
// because the library is built with -fno-trapping-math (the float selects may then be if-converted).
inline __attribute__((always_inline)) void StencilAxis16(const float* __restrict p, float lo, float hi, float cell,
                                                         float top, int stride, float* __restrict f,
                                                         int* __restrict base, int* __restrict in) {
    for (int l = 0; l < kLanes; ++l) {
        const float x = p[l];
        in[l] &= int(x >= lo) & int(x <= hi);
        const float t = (x - lo) / cell;
        const int i = StencilNode(t, top);
        f[l] = StencilFraction(t, i);
        base[l] += i * stride;
    }
}

// The 4 channels of a packed field (4 floats per node) at 16 points (p*[0..15]), into r. Each lane sums its
// 8 corners in Stencil order (c = di + 2 dj + 4 dk) from 0, exactly as Interpolate does: corner weights
// across the lanes (vectorised), then per lane one 16-byte load per corner, the channels side by side.
// Returns the inside flags in `in`.
template <class Emit>
inline __attribute__((always_inline)) void SampleCore16(const GridConstants& k, const float* __restrict field,
                                                        const float* __restrict px, const float* __restrict py,
                                                        const float* __restrict pz, int* __restrict in,
                                                        const Emit& emit) {
    alignas(64) float f[3][kLanes];
    alignas(64) int base[kLanes];
    for (int l = 0; l < kLanes; ++l) {
        base[l] = 0;
        in[l] = 1;
    }
    const float* p[3] = {px, py, pz};
    for (int a = 0; a < 3; ++a) {
        if (k.collapsed[a])
            for (int l = 0; l < kLanes; ++l) f[a][l] = 0.0f;
        else
            StencilAxis16(p[a], k.min[a], k.max[a], k.cell[a], k.top[a], k.stride[a], f[a], base, in);
    }
    alignas(64) float w[8][kLanes];
    for (int c = 0; c < 8; ++c)
        for (int l = 0; l < kLanes; ++l) {
            const float wx = c & 1 ? f[0][l] : 1.0f - f[0][l];
            const float wy = (c >> 1) & 1 ? f[1][l] : 1.0f - f[1][l];
            const float wz = c >> 2 ? f[2][l] : 1.0f - f[2][l];
            w[c][l] = wx * wy * wz;
        }
    int off[8];
    for (int c = 0; c < 8; ++c) off[c] = 4 * k.offset[c];
    for (int l = 0; l < kLanes; ++l) {
        const float* node = field + 4 * std::size_t(unsigned(base[l]));
        V4 acc = {0.0f, 0.0f, 0.0f, 0.0f};
#pragma GCC unroll 8
        for (int c = 0; c < 8; ++c) {
            V4 v;
            std::memcpy(&v, node + off[c], sizeof v);
            acc += w[c][l] * v;
        }
        emit(l, acc);
    }
}

// Velocity: 16 points -> out*[l] for the inside ones, outside[l] = 1 for the others (l < count). Returns the
// number of outside points and, in bit 8, whether a value written was not finite (the finiteness check of
// the sampled velocity, done here while the values are in registers instead of in a pass of its own).
VORTON_SIMD_CLONES unsigned SampleBlock16(
    const GridConstants& k, const float* __restrict field, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, int count, float* __restrict ox, float* __restrict oy, float* __restrict oz,
    std::uint8_t* __restrict outside) {
    alignas(64) int in[kLanes];
    typedef std::uint32_t U4 __attribute__((vector_size(16)));
    U4 badLanes = {0, 0, 0, 0};
    // Each lane's velocity is stored straight from its register, and its finiteness tested there as a
    // vector (no staging array read back as vectors, which store-to-load forwarding cannot serve).
    SampleCore16(k, field, px, py, pz, in, [&](int l, V4 acc) {
        if (l >= count || !in[l]) return;
        U4 bits;
        std::memcpy(&bits, &acc, sizeof bits);
        badLanes |= (U4)((bits & 0x7f800000u) == 0x7f800000u);
        ox[l] = acc[0];
        oy[l] = acc[1];
        oz[l] = acc[2];
    });
    unsigned outs = 0;
    for (int l = 0; l < count; ++l) {
        outside[l] = std::uint8_t(!in[l]);
        outs += unsigned(!in[l]);
    }
    const unsigned bad = (badLanes[0] | badLanes[1] | badLanes[2]) != 0;  // lane 3 is the packed 0
    return outs | bad << 8;
}

// Scalars: channels 0..C-1 of 16 points into out[c][0..count) (null: skipped), 0 outside the grid, with
// offset0 added to channel 0. Returns 1 when a value written is not finite.
template <int C>
inline __attribute__((always_inline)) std::uint32_t ScalarBlock16(
    const GridConstants& k, const float* __restrict field, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, int count, float* const* out, float offset0) {
    alignas(64) float r[4][kLanes];
    alignas(64) int in[kLanes];
    SampleCore16(k, field, px, py, pz, in, [&r](int l, V4 acc) {
        for (int ch = 0; ch < 4; ++ch) r[ch][l] = acc[ch];
    });
    std::uint32_t bad = 0;
    for (int c = 0; c < C; ++c) {
        float* __restrict o = out[c];
        if (!o) continue;
        for (int l = 0; l < count; ++l) {
            const float v = in[l] ? r[c][l] : 0.0f;
            o[l] = c == 0 ? offset0 + v : v;
            bad |= NonFiniteBit(o[l]);
        }
    }
    return bad;
}

// The two channel counts the tracer scalars use, cloned per ISA (clang does not clone function templates).
VORTON_SIMD_CLONES std::uint32_t ScalarBlock16x1(
    const GridConstants& k, const float* __restrict field, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, int count, float* const* out, float offset0) {
    return ScalarBlock16<1>(k, field, px, py, pz, count, out, offset0);
}
VORTON_SIMD_CLONES std::uint32_t ScalarBlock16x4(
    const GridConstants& k, const float* __restrict field, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, int count, float* const* out, float offset0) {
    return ScalarBlock16<4>(k, field, px, py, pz, count, out, offset0);
}

// Pads a partial block of points with copies of the grid's first node (inside; results never stored).
struct TailBlock {
    alignas(64) float x[kLanes], y[kLanes], z[kLanes];
    TailBlock(const UniformGrid& g, const Vec3Array& p, std::size_t i, int count) {
        for (int l = 0; l < kLanes; ++l) {
            x[l] = l < count ? p.x[i + std::size_t(l)] : g.min.x;
            y[l] = l < count ? p.y[i + std::size_t(l)] : g.min.y;
            z[l] = l < count ? p.z[i + std::size_t(l)] : g.min.z;
        }
    }
};

}  // namespace

void PackField(const Vec3Array& field, PackedField* out) {
    const std::size_t n = field.size();
    out->xyz0.resize(4 * n);
    float* d = out->xyz0.data();
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            d[4 * i] = field.x[i];
            d[4 * i + 1] = field.y[i];
            d[4 * i + 2] = field.z[i];
            d[4 * i + 3] = 0.0f;
        }
    });
}

SampleCount InterpolateRange(const UniformGrid& g, const PackedField& field, const Vec3Array& p, std::size_t begin,
                             std::size_t end, Vec3Array* out, std::uint8_t* outside) {
    SampleCount n;
    const float* f4 = field.xyz0.data();
    if (g.NodeCount() >= (std::size_t(1) << 29)) {  // int offsets below; a grid this large never fits anyway
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3 x = p.get(i);
            outside[i] = !g.Contains(x);
            n.outside += outside[i];
            if (outside[i]) continue;
            const Stencil st = g.StencilAt(x);
            Vec3 u{0, 0, 0};
            for (int c = 0; c < 8; ++c) {
                const float* node = f4 + 4 * st.index[c];
                u.x += st.weight[c] * node[0];
                u.y += st.weight[c] * node[1];
                u.z += st.weight[c] * node[2];
            }
            out->set(i, u);
            n.nonFinite |= !IsFinite(u);
        }
        return n;
    }
    const GridConstants k = Constants(g);
    auto add = [&n](unsigned r) {
        n.outside += r & 0xffu;
        n.nonFinite |= r >> 8;
    };
    std::size_t i = begin;
    for (; i + kLanes <= end; i += kLanes)
        add(SampleBlock16(k, f4, &p.x[i], &p.y[i], &p.z[i], kLanes, &out->x[i], &out->y[i], &out->z[i], &outside[i]));
    if (i == end) return n;
    const int count = int(end - i);
    const TailBlock t(g, p, i, count);
    float ox[kLanes], oy[kLanes], oz[kLanes];
    std::uint8_t flags[kLanes];
    add(SampleBlock16(k, f4, t.x, t.y, t.z, count, ox, oy, oz, flags));
    for (int l = 0; l < count; ++l) {
        outside[i + std::size_t(l)] = flags[l];
        if (!flags[l]) out->set(i + std::size_t(l), {ox[l], oy[l], oz[l]});
    }
    return n;
}

bool InterpolateChannels(const UniformGrid& g, const PackedField& field, int channels, const Vec3Array& p,
                         std::size_t begin, std::size_t end, float* const out[4], float offset0) {
    const GridConstants k = Constants(g);
    const float* f4 = field.xyz0.data();
    std::uint32_t bad = 0;
    auto block = [&](const float* px, const float* py, const float* pz, int count, float* const* o) {
        bad |= channels == 1 ? ScalarBlock16x1(k, f4, px, py, pz, count, o, offset0)
                             : ScalarBlock16x4(k, f4, px, py, pz, count, o, offset0);
    };
    auto at = [&](std::size_t i, float** o) {
        for (int c = 0; c < 4; ++c) o[c] = c < channels && out[c] ? out[c] + i : nullptr;
    };
    float* o[4];
    std::size_t i = begin;
    for (; i + kLanes <= end; i += kLanes) {
        at(i, o);
        block(&p.x[i], &p.y[i], &p.z[i], kLanes, o);
    }
    if (i < end) {
        const int count = int(end - i);
        const TailBlock t(g, p, i, count);
        at(i, o);
        block(t.x, t.y, t.z, count, o);
    }
    return bad == 0;
}

}  // namespace vorton::detail
