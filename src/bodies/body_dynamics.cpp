// SPDX-License-Identifier: MIT
// Body dynamics (SPEC §1, §7; article part 9 for buoyancy on bodies):
//
//   buoyancy and gravity  F = g (m - rho_bar V)   (the Fix: applied to every dynamic body whenever gravity
//                                                  is on; the reference did it in one scene only)
//   semi-implicit Euler   v* = v + dt F / m,  x' = x + dt v*,  q' = q + dt/2 (0, Omega) q (renormalised),
//                         then the fluid's impulses:  v' = v* + J / m,  Omega' = Omega + R I^-1 R^T L
//
// rho_bar is the mean fluid density at sample points through the body (the centre and six points at R/2
// for a sphere, the centre and the eight points at +-h/2 for a box). The density is the density grid's
// construction evaluated at each sample point as if it were a node: rho'_p V_p / V_cell spread with the
// trilinear (tent) weights of one grid cell, rho' = rho0 (T0 / T - 1) (ideal gas at fixed pressure), i.e.
//   rho(x) = rho0 + Sum_p rho'_p V_p prod_a max(0, 1 - |x_a - x_pa| / h_a) / (h_x h_y h_z),
// which equals the local rho' on a uniform lattice of vortons and rho0 where there are none. Without the
// heat channel the fluid is uniform and rho_bar = rho0. The gyroscopic term Omega x I Omega and the added
// mass of the displaced fluid are not modelled (documented in docs/scene-format.md).
#include <algorithm>
#include <cmath>

#include "bodies/bodies.h"
#include "bodies/body_geometry.h"
#include "core/parallel.h"

namespace vorton::detail {

namespace {

constexpr double kFourThirdsPi = 4.18879020478639098;
constexpr int kMaxSamples = 9;

struct DensitySums {
    double rho[kMaxSamples] = {};
};

int SamplePoints(const BodyDesc& b, Vec3 (&out)[kMaxSamples]) {
    out[0] = b.position;
    if (b.shape == BodyShape::Sphere) {
        const float h = 0.5f * b.radius;
        const Vec3 axes[3] = {{h, 0, 0}, {0, h, 0}, {0, 0, h}};
        for (int a = 0; a < 3; ++a) {
            out[1 + 2 * a] = b.position + axes[a];
            out[2 + 2 * a] = b.position - axes[a];
        }
        return 7;
    }
    const Vec3 h = b.halfExtents * 0.5f;
    for (int k = 0; k < 8; ++k) {
        const Vec3 local{(k & 1) ? h.x : -h.x, (k & 2) ? h.y : -h.y, (k & 4) ? h.z : -h.z};
        out[1 + k] = b.position + Rotate(b.orientation, local);
    }
    return 9;
}

}  // namespace

double SampleBodyDensity(const Simulation::Impl& sim, const BodyDesc& body) {
    const Settings& s = sim.settings;
    const std::size_t n = sim.pos.size();
    if (!s.heat || n == 0 || sim.temperature.size() != n) return s.ambientDensity;
    Vec3 pts[kMaxSamples];
    const int np = SamplePoints(body, pts);
    // Kernel widths: the cells of this step's grid; a collapsed axis (or no grid yet) uses the spacing of
    // the largest vortons, as the density grid of the baroclinic stage does.
    const float rmax = *std::max_element(sim.radius.begin(), sim.radius.end());
    const float spacing = float(std::cbrt(kFourThirdsPi)) * rmax;
    const UniformGrid& g = sim.velocity.grid;
    float h[3];
    for (int a = 0; a < 3; ++a) h[a] = (!g.Collapsed(a) && g.cell[a] > 0.0f) ? g.cell[a] : spacing;
    const double invCell = 1.0 / (double(h[0]) * h[1] * h[2]);
    const float rho0 = s.ambientDensity, t0 = s.ambientTemperature;
    const DensitySums sums = ReduceHalving<DensitySums>(
        0, n, 2048,
        [&](std::size_t b, std::size_t e) {
            DensitySums d;
            for (std::size_t i = b; i < e; ++i) {
                const float t = sim.temperature[i];
                const double dev = double(rho0) * (double(t0) / t - 1.0);
                if (dev == 0.0) continue;
                const double r = sim.radius[i];
                const double mass = dev * kFourThirdsPi * r * r * r * invCell;
                const Vec3 x = sim.pos.get(i);
                for (int k = 0; k < np; ++k) {
                    double w = 1.0;
                    for (int a = 0; a < 3 && w > 0.0; ++a) w *= std::max(0.0, 1.0 - std::fabs(double(x[a]) - pts[k][a]) / h[a]);
                    if (w > 0.0) d.rho[k] += mass * w;
                }
            }
            return d;
        },
        [](const DensitySums& a, const DensitySums& b) {
            DensitySums r;
            for (int k = 0; k < kMaxSamples; ++k) r.rho[k] = a.rho[k] + b.rho[k];
            return r;
        });
    double mean = 0.0;
    for (int k = 0; k < np; ++k) mean += sums.rho[k];
    return double(rho0) + mean / np;
}

void AdvanceBody(const Simulation::Impl& sim, BodyDesc* b, float dt) {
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
