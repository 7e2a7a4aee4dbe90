// SPDX-License-Identifier: MIT
// Baroclinic generation (SPEC §6; part 4 of the article series "Fluid Simulation for Video Games"):
//
//   D omega / Dt = (1/rho^2) grad rho x grad p  ~  (grad rho x g) / rho0      (hydrostatic grad p = rho0 g),
//
// times an explicit gain (Settings::buoyancyGain, default 1; the reference hard-coded 10). With
// rho = rho0 T0 / T (ideal gas at fixed pressure), hot fluid is light and rises.
//
// Budget (the validation check): with b = rho' g / rho0, Int x cross (grad rho' x g) dV = 2 g Int rho' dV
// (integration by parts), so the linear impulse I = 1/2 Sum x cross alpha obeys dI/dt = gain Int b dV.
//
// Density grid: rho'_p V_p / V_cell splatted trilinearly to the nodes of this step's grid (the splat
// conserves Int rho' dV), gradient by central differences (one-sided at the faces), interpolated back with
// the same trilinear weights. On a collapsed axis (2-D scene) the cell thickness is the vorton spacing.
#include "physics/baroclinic.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;

// Deterministic parallel scalar splat over SlabBins (particles binned by the z-cell of their stencil with a
// stable counting sort, slabs processed in even, then odd phases, so no two tasks write the same node layer).
void SplatSlabs(const UniformGrid& g, const Vec3Array& pos, PhysicsScratch& ps) {
    ps.density.assign(g.NodeCount(), 0.0f);
    ps.densityBins.Build(g, pos);
    ps.densityBins.ForEachPhased([&](std::uint32_t p) {
        const float v = ps.splatValue[p];
        if (v == 0.0f) return;
        const Stencil st = g.StencilAt(pos.get(p));
        for (int c = 0; c < 8; ++c) ps.density[st.index[c]] += st.weight[c] * v;
    });
}

// grad rho' at every node: central differences, one-sided at the faces, zero on collapsed axes.
void NodeGradient(const UniformGrid& g, PhysicsScratch& ps) {
    const std::size_t n = g.NodeCount();
    for (auto& v : ps.gradRho) v.resize(n);
    ParallelChunks(std::size_t(g.nodes[2]), 1, [&](std::size_t kb, std::size_t ke) {
        for (int k = int(kb); k < int(ke); ++k)
            for (int j = 0; j < g.nodes[1]; ++j)
                for (int i = 0; i < g.nodes[0]; ++i) {
                    const int idx[3] = {i, j, k};
                    const std::size_t c = g.Index(i, j, k);
                    for (int b = 0; b < 3; ++b) {
                        if (g.Collapsed(b)) {
                            ps.gradRho[b][c] = 0.0f;
                            continue;
                        }
                        int lo[3] = {i, j, k}, hi[3] = {i, j, k};
                        lo[b] = std::max(idx[b] - 1, 0);
                        hi[b] = std::min(idx[b] + 1, g.nodes[b] - 1);
                        const float d = ps.density[g.Index(hi[0], hi[1], hi[2])] - ps.density[g.Index(lo[0], lo[1], lo[2])];
                        ps.gradRho[b][c] = d / (float(hi[b] - lo[b]) * g.cell[b]);
                    }
                }
    });
}

}  // namespace

void BuoyancyForceIntegral(const Settings& s, const VortonSet& vs, double out[3]) {
    out[0] = out[1] = out[2] = 0.0;
    if (vs.temperature.size() != vs.pos.size()) return;
    double m = 0.0;
    for (std::size_t i = 0; i < vs.pos.size(); ++i) {
        const double r = vs.radius[i];
        m += double(DensityDeviation(vs.temperature[i], s.ambientDensity, s.ambientTemperature)) * kFourThirdsPi * r * r * r;
    }
    for (int a = 0; a < 3; ++a) out[a] = double(s.buoyancyGain) * double(s.gravity[a]) * m / double(s.ambientDensity);
}

void Baroclinic(const Settings& s, const UniformGrid& g, VortonSet& vs, PhysicsScratch& ps, float dt) {
    const std::size_t n = vs.pos.size();
    if (n == 0 || vs.temperature.size() != n) return;
    if (g.NodeCount() < 2) return;  // every vorton at one point: no gradient
    // Cell volume; a collapsed axis counts with the vorton spacing as thickness.
    const float rmax = *std::max_element(vs.radius.begin(), vs.radius.end());
    const double spacing = Cbrt(kFourThirdsPi) * rmax;
    double cellVolume = 1.0;
    for (int a = 0; a < 3; ++a) cellVolume *= g.Collapsed(a) ? spacing : double(g.cell[a]);
    const float invCell = float(1.0 / cellVolume);
    const float rho0 = s.ambientDensity, t0 = s.ambientTemperature;
    ps.splatValue.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const float r = vs.radius[i];
            const float v = float(kFourThirdsPi) * r * r * r;
            ps.splatValue[i] = g.Contains(vs.pos.get(i)) ? DensityDeviation(vs.temperature[i], rho0, t0) * v * invCell : 0.0f;
        }
    });
    SplatSlabs(g, vs.pos, ps);
    NodeGradient(g, ps);
    // d omega = dt gain (grad rho x g) / rho0 at the vortons.
    const float scale = dt * s.buoyancyGain / rho0;
    const Vec3 grav = s.gravity;
    ParallelChunks(n, kParticleChunk, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const Vec3 x = vs.pos.get(i);
            if (!g.Contains(x)) continue;
            const Stencil st = g.StencilAt(x);
            Vec3 grad{0, 0, 0};
            for (int c = 0; c < 8; ++c) {
                const float w = st.weight[c];
                grad.x += w * ps.gradRho[0][st.index[c]];
                grad.y += w * ps.gradRho[1][st.index[c]];
                grad.z += w * ps.gradRho[2][st.index[c]];
            }
            vs.vort.add(i, Cross(grad, grav) * scale);
        }
    });
}

}  // namespace vorton::detail
