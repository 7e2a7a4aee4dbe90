// SPDX-License-Identifier: MIT
// Body dynamics (SPEC §1, §7; article part 9 for buoyancy on bodies):
//
//   buoyancy and gravity  F = g (m - rho_bar V)   (the Fix: applied to every dynamic body whenever gravity
//                                                  is on; the reference did it in one scene only)
//   semi-implicit Euler   v* = v + dt F / m,  x' = x + dt v*,  q' = q + dt/2 (0, Omega) q (renormalised),
//                         then the fluid's impulses:  v' = v* + J / m,  Omega' = Omega + R I^-1 R^T L
//
// rho_bar is the density of the fluid the body displaces. The body itself holds no vortons (the boundary
// condition keeps them out), so the density is sampled in the fluid just around it, one grid cell beyond
// the surface on both sides of every axis (six points: the centres of the faces of a box, the poles of a
// sphere along x, y, z); for a stratification that varies linearly across the body the mean of opposite
// points is the value at the centre. At each point the density is the density grid's construction
// evaluated there as if it were a node, rho' = rho0 (T0 / T - 1) (ideal gas at fixed pressure) spread with
// the trilinear (tent) weights W of one grid cell, normalised by the local vorton volume fraction when that
// exceeds 1 (so that the displaced fluid counts as fluid, not as a hole) and diluted where vortons are
// sparse:
//   rho(x) = rho0 + Sum_p rho'_p V_p W(x - x_p) / max(1, Sum_p V_p W(x - x_p)),
//   W(s) = prod_a max(0, 1 - |s_a| / h_a) / (h_x h_y h_z).
// It equals the local rho' on a uniform lattice of vortons and rho0 where there are none. Without the heat
// channel the fluid is uniform and rho_bar = rho0. The gyroscopic term Omega x I Omega and the added
// mass of the displaced fluid are not modelled (documented in docs/scene-format.md).
#include <algorithm>
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/ieee_math.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;
constexpr int kSamples = 6;

struct DensitySums {
    double rho[kSamples] = {};     // Sum rho'_p V_p W
    double volume[kSamples] = {};  // Sum V_p W (local vorton volume fraction)
};

// One cell beyond the surface along +-x, +-y, +-z (the body axes for a box).
void SamplePoints(const BodyDesc& b, float cell, Vec3 (&out)[kSamples]) {
    for (int a = 0; a < 3; ++a) {
        const float reach = (b.shape == BodyShape::Sphere ? b.radius : b.halfExtents[a]) + cell;
        Vec3 e{0, 0, 0};
        e[a] = reach;
        const Vec3 w = b.shape == BodyShape::Sphere ? e : Rotate(b.orientation, e);
        out[2 * a] = b.position + w;
        out[2 * a + 1] = b.position - w;
    }
}

}  // namespace

double SampleBodyDensity(const BodyStage& sim, const BodyDesc& body) {
    const Settings& s = sim.settings;
    const std::size_t n = sim.vortons.pos.size();
    if (!s.heat || n == 0 || sim.vortons.temperature.size() != n) return s.ambientDensity;
    // Kernel widths: the cells of this step's grid; a collapsed axis (or no grid yet) uses the spacing of
    // the largest vortons, as the density grid of the baroclinic stage does.
    const float rmax = *std::max_element(sim.vortons.radius.begin(), sim.vortons.radius.end());
    const float spacing = float(Cbrt(kFourThirdsPi)) * rmax;
    const UniformGrid& g = sim.velocity.grid;
    float h[3];
    for (int a = 0; a < 3; ++a) h[a] = (!g.Collapsed(a) && g.cell[a] > 0.0f) ? g.cell[a] : spacing;
    Vec3 pts[kSamples];
    SamplePoints(body, std::max({h[0], h[1], h[2]}), pts);
    const double invCell = 1.0 / (double(h[0]) * h[1] * h[2]);
    const float rho0 = s.ambientDensity, t0 = s.ambientTemperature;
    const DensitySums sums = ReduceHalving<DensitySums>(
        0, n, 2048,
        [&](std::size_t b, std::size_t e) {
            DensitySums d;
            for (std::size_t i = b; i < e; ++i) {
                const float t = sim.vortons.temperature[i];
                const double dev = double(rho0) * (double(t0) / t - 1.0);
                const double r = sim.vortons.radius[i];
                const double vol = kFourThirdsPi * r * r * r * invCell;
                const Vec3 x = sim.vortons.pos.get(i);
                for (int k = 0; k < kSamples; ++k) {
                    double w = 1.0;
                    for (int a = 0; a < 3 && w > 0.0; ++a)
                        w *= std::max(0.0, 1.0 - std::fabs(double(x[a]) - pts[k][a]) / h[a]);
                    if (w > 0.0) {
                        d.rho[k] += dev * vol * w;
                        d.volume[k] += vol * w;
                    }
                }
            }
            return d;
        },
        [](const DensitySums& a, const DensitySums& b) {
            DensitySums r;
            for (int k = 0; k < kSamples; ++k) {
                r.rho[k] = a.rho[k] + b.rho[k];
                r.volume[k] = a.volume[k] + b.volume[k];
            }
            return r;
        });
    double mean = 0.0;
    for (int k = 0; k < kSamples; ++k) mean += sums.rho[k] / std::max(1.0, sums.volume[k]);
    return double(rho0) + mean / kSamples;
}

void AdvanceBody(const BodyStage& sim, BodyDesc* b, float dt) {
    if (b->mode == BodyMode::Fixed) return;
    if (b->mode == BodyMode::Dynamic) {
        const Vec3 g = sim.settings.gravity;
        if (!(g == Vec3{0, 0, 0})) {
            const double rhoBar = SampleBodyDensity(sim, *b);
            // a = g (m - rho_bar V) / m: heavier than the displaced fluid sinks, lighter rises.
            const float excess = float((double(b->mass) - rhoBar * BodyVolume(*b)) / b->mass);
            b->velocity = b->velocity + g * (excess * dt);
        }
    }
    b->position = b->position + b->velocity * dt;
    b->orientation = IntegrateOrientation(b->orientation, b->angularVelocity, dt);
}

}  // namespace vorton::detail
