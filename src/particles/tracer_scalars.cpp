// SPDX-License-Identifier: MIT
// Tracer scalars for rendering (SPEC §6: "tracers receive fuel/flame/smoke/temperature from grids").
// Each vorton p carries a scalar s_p (temperature excess T_p - T0, fuel, flame, smoke = 1 - fuel - flame)
// over its volume V_p = 4/3 pi r_p^3. Trilinear splat to the nodes n of a grid fitted around the vortons:
//     W_n = Sum_p w_np V_p,   S_n = Sum_p w_np V_p s_p,   s_n = S_n / max(W_n, V_cell / 2)
// i.e. the volume-weighted mean where the vortons fill at least half a cell's volume (so mass fractions
// stay in [0, 1] and temperatures within the vortons' range) fading to ambient where they fill less (the
// edge of a plume, fluid without vortons). The grid has about one cell per 8 vortons, so a cell is one to
// two vorton spacings wide: on a finer grid the trilinear splat of a lattice aliases (nodes between
// lattice points receive little volume), while for cells of 1..2 spacings the filled fraction of the
// interior stays above 0.7 (the worst case, 1.5 spacings, is 0.89^3), safely above the one half that
// switches to the mean. The tracers interpolate s_n trilinearly; outside the grid they see ambient
// values. The splat runs over z-slabs in even/odd phases (SPEC §5 technique), so no two tasks write one
// node and the bits do not depend on the thread count.
#include "particles/tracer_scalars.h"

#include <algorithm>
#include <cmath>

#include "core/finite.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr float kFourThirdsPi = 4.18879020478639098f;

enum Channel { kVolume = 0, kTemperature, kFuel, kFlame, kSmoke };

// Splats `channels` per-vorton value arrays into the node arrays (zeroed here).
void SplatChannels(TracerScalarGrid& g, const Vec3Array& pos, int channels) {
    const UniformGrid& grid = g.grid;
    for (int c = 0; c < channels; ++c) g.node[c].assign(grid.NodeCount(), 0.0f);
    g.bins.Build(grid, pos);
    g.bins.ForEachPhased([&](std::uint32_t p) {
        if (g.values[kVolume][p] == 0.0f) return;  // outlier outside the grid
        const Stencil st = grid.StencilAt(pos.get(p));
        for (int c = 0; c < channels; ++c) {
            const float v = g.values[c][p];
            for (int q = 0; q < 8; ++q) g.node[c][st.index[q]] += st.weight[q] * v;
        }
    });
}

}  // namespace

bool HasTracerScalars(const Settings& s) {
    return s.heat || s.combustion;
}

void SampleTracerScalars(const Settings& set, const VortonSet& vs, TracerSet& ts, TracerScalarGrid& g,
                         StageLog& log) {
    if (!HasTracerScalars(set)) return;
    const bool heat = set.heat, comb = set.combustion;
    const float t0 = set.ambientTemperature;
    const std::size_t nt = ts.Count(), nv = vs.Count();
    if (heat) ts.temperature.resize(nt);
    if (comb) {
        ts.fuel.resize(nt);
        ts.flame.resize(nt);
        ts.smoke.resize(nt);
    }
    if (nt == 0) return;
    const int channels = comb ? 5 : 2;

    // Grid around the vortons (about one cell per 8 vortons, robust to outliers, margin of one radius). An
    // axis on which the vortons have no extent gets one cell of two radii, so the blobs keep a volume.
    bool haveGrid = nv > 0;
    if (haveGrid) {
        const float rmax = *std::max_element(vs.radius.begin(), vs.radius.end());
        g.grid = FitGrid(vs.pos, nullptr, std::max<std::size_t>(nv / 8, 1), rmax);
        for (int a = 0; a < 3; ++a)
            if (g.grid.Collapsed(a)) {
                g.grid.min[a] -= rmax;
                g.grid.cell[a] = 2.0f * rmax;
                g.grid.nodes[a] = 2;
            }
        // Per-vorton splat values V * s (zero for vortons outside the fitted box: they are outliers).
        for (int c = 0; c < channels; ++c) g.values[c].resize(nv);
        ParallelChunks(nv, kParticleChunk, [&](std::size_t b, std::size_t e) {
            for (std::size_t p = b; p < e; ++p) {
                const float r = vs.radius[p];
                const float v = g.grid.Contains(vs.pos.get(p)) ? kFourThirdsPi * r * r * r : 0.0f;
                g.values[kVolume][p] = v;
                g.values[kTemperature][p] = heat ? v * (vs.temperature[p] - t0) : 0.0f;
                if (comb) {
                    g.values[kFuel][p] = v * vs.fuel[p];
                    g.values[kFlame][p] = v * vs.flame[p];
                    g.values[kSmoke][p] = v * std::max(0.0f, 1.0f - vs.fuel[p] - vs.flame[p]);
                }
            }
        });
        SplatChannels(g, vs.pos, channels);
        // s_n = S_n / max(W_n, V_cell / 2), packed 4 per node (temperature excess, fuel, flame, smoke; 0 for a
        // channel the scene lacks) for the vectorised sampler.
        const float fullVolume = 0.5f * g.grid.cell[0] * g.grid.cell[1] * g.grid.cell[2];
        g.packed.xyz0.resize(g.grid.NodeCount() * 4);
        float* packed = g.packed.xyz0.data();
        ParallelChunks(g.grid.NodeCount(), 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t n = b; n < e; ++n) {
                const float inv = 1.0f / std::max(g.node[kVolume][n], fullVolume);
                for (int c = 1; c < TracerScalarGrid::kMaxChannels; ++c)
                    packed[4 * n + std::size_t(c - 1)] = c < channels ? g.node[c][n] * inv : 0.0f;
            }
        });
    }

    // Interpolation at the tracers (ambient outside the grid, and everywhere without vortons).
    float* out[4] = {heat ? ts.temperature.data() : nullptr, comb ? ts.fuel.data() : nullptr,
                     comb ? ts.flame.data() : nullptr, comb ? ts.smoke.data() : nullptr};
    if (!haveGrid) {
        for (int c = 0; c < 4; ++c)
            if (out[c]) std::fill(out[c], out[c] + nt, c == 0 ? t0 : 0.0f);
        return;
    }
    // The finiteness of the values is checked as they are written (the emit stage then skips the scan).
    auto leaf = [&](std::size_t b, std::size_t e) {
        return InterpolateChannels(g.grid, g.packed, comb ? 4 : 1, ts.pos, b, e, out, t0);
    };
    const bool finite = ReduceHalving<bool>(0, nt, 8192, leaf, [](bool l, bool r) { return l && r; });
    if (finite) log.verifiedFinite |= kCheckScalars;
}

}  // namespace vorton::detail
