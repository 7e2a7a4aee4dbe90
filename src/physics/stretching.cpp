// SPDX-License-Identifier: MIT
// Vortex stretching and tilting (SPEC §4), transpose form at the TRUE rate (the reference halved it):
//
//   d omega_a / dt = Sum_b omega_b d u_b / d x_a .
//
// The transpose form conserves total vorticity Sum alpha with a symmetric kernel: for the velocity
// u(x) = Sum_q (a_q x s) K(|s|), s = x - x_q, the term of pair (p, q) in Sum_p V_p (grad u(x_p))^T omega_p is
// V_p V_q/(4 pi) [K (omega_p x omega_q) + K'(omega_p . (omega_q x s)) s/|s|], odd under p <-> q, so the pairs
// cancel (Cottet & Koumoutsakos, "Vortex Methods", §1.3; Winckelmans & Leonard 1993).
//
// Jacobian sources:
//  * direct-vortons: the analytic gradient of the same mollified plug kernel the velocity stage sums
//    (K = 1/|s|^3 outside the core rho, 1/rho^3 inside; K' = -3/|s|^4 outside, 0 inside), summed directly
//    at the vortons: O(N^2), like the velocity itself.
//  * direct-grid, tree-grid, poisson and tree-vortons: central differences of the node velocity
//    (NodeJacobian), interpolated trilinearly to the vortons. For tree-vortons the analytic at-vorton sum
//    would be O(N^2) and defeat the treecode, so the grid Jacobian is used (documented choice); the grid
//    resolves the mollified core (L h = 2 cells) so the difference is small. Vortons outside the grid
//    (outliers) always use the analytic sum.
//
// Stability device (Settings::stretchLimit, 0 = off): |Delta omega| <= stretchLimit |omega| per step. Since
// |Delta omega| <= |grad u| dt |omega|, the cap acts only where the CFL-like number |grad u| dt exceeds
// the limit (under-resolved close encounters), where explicit Euler over-amplifies by 1 + |grad u| dt.
#include "physics/stretching.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

Vec3 StretchUpdate(Vec3 omega, Vec3 rate, float dt, float limit, bool* capped) {
    Vec3 d = rate * dt;
    bool hit = false;
    if (limit > 0.0f) {
        const float d2 = Dot(d, d);
        const float cap = limit * Length(omega);
        if (d2 > cap * cap) {
            d = d * (cap / std::sqrt(d2));
            hit = true;
        }
    }
    if (capped) *capped = hit;
    return omega + d;
}

namespace {

constexpr int kLanes = 16;

// 16 targets against sources [0, n). Every lane sums the sources in index order, so the bits do not
// depend on the vector width the clone uses.
VORTON_SIMD_CLONES void StretchBlock16(
    const float* __restrict sx, const float* __restrict sy, const float* __restrict sz,
    const float* __restrict swx, const float* __restrict swy, const float* __restrict swz,
    const float* __restrict ss, const float* __restrict srho2, const float* __restrict sinv, std::size_t n,
    const float* __restrict px, const float* __restrict py, const float* __restrict pz,
    const float* __restrict pwx, const float* __restrict pwy, const float* __restrict pwz, float* __restrict ox,
    float* __restrict oy, float* __restrict oz) {
    float accx[kLanes] = {}, accy[kLanes] = {}, accz[kLanes] = {};
    for (std::size_t j = 0; j < n; ++j) {
        const float xj = sx[j], yj = sy[j], zj = sz[j];
        const float wxj = swx[j], wyj = swy[j], wzj = swz[j];
        const float sj = ss[j], rho2 = srho2[j], inv = sinv[j];
        for (int k = 0; k < kLanes; ++k) {
            const float dx = px[k] - xj, dy = py[k] - yj, dz = pz[k] - zj;
            const float d2 = dx * dx + dy * dy + dz * dz;
            const bool inside = d2 < rho2;
            const float far = 1.0f / (d2 * std::sqrt(d2));
            const float kk = inside ? inv : far;
            const float gg = inside ? 0.0f : -3.0f * far / d2;
            // omega_j x d (the velocity direction) and its projection on the target vorticity.
            const float cx = wyj * dz - wzj * dy;
            const float cy = wzj * dx - wxj * dz;
            const float cz = wxj * dy - wyj * dx;
            const float wc = pwx[k] * cx + pwy[k] * cy + pwz[k] * cz;
            // omega_p x omega_j: exactly zero for the vorton itself (products commute).
            const float tx = pwy[k] * wzj - pwz[k] * wyj;
            const float ty = pwz[k] * wxj - pwx[k] * wzj;
            const float tz = pwx[k] * wyj - pwy[k] * wxj;
            const float g = gg * wc;
            accx[k] += sj * (kk * tx + g * dx);
            accy[k] += sj * (kk * ty + g * dy);
            accz[k] += sj * (kk * tz + g * dz);
        }
    }
    for (int k = 0; k < kLanes; ++k) {
        ox[k] = accx[k];
        oy[k] = accy[k];
        oz[k] = accz[k];
    }
}

}  // namespace

void KernelStretchRate(const SourceSet& src, const Vec3Array& svort, const std::vector<float>& sscale,
                       const Vec3Array& tpos, const Vec3Array& tvort, Vec3Array* rate) {
    const std::size_t count = tpos.size();
    rate->resize(count);
    ParallelChunks(count, 64, [&](std::size_t b, std::size_t e) {
        alignas(64) float px[kLanes], py[kLanes], pz[kLanes], wx[kLanes], wy[kLanes], wz[kLanes];
        alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes];
        for (std::size_t t0 = b; t0 < e; t0 += kLanes) {
            const std::size_t m = std::min<std::size_t>(kLanes, e - t0);
            for (std::size_t k = 0; k < std::size_t(kLanes); ++k) {
                const std::size_t t = t0 + std::min(k, m - 1);  // pad a partial block with its last target
                px[k] = tpos.x[t];
                py[k] = tpos.y[t];
                pz[k] = tpos.z[t];
                wx[k] = tvort.x[t];
                wy[k] = tvort.y[t];
                wz[k] = tvort.z[t];
            }
            StretchBlock16(src.x.data(), src.y.data(), src.z.data(), svort.x.data(), svort.y.data(), svort.z.data(),
                           sscale.data(), src.rho2.data(), src.invRho3.data(), src.size(), px, py, pz, wx, wy, wz,
                           ox, oy, oz);
            for (std::size_t k = 0; k < m; ++k) rate->set(t0 + k, {ox[k], oy[k], oz[k]});
        }
    });
}

void Stretch(const Settings& settings, VelocityContext& vc, VortonSet& vs, PhysicsScratch& ps, float dt) {
    const std::size_t n = vs.pos.size();
    ps.stretchCapped = 0;
    ps.curlValid = false;
    if (n == 0) return;
    ps.strength.resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const float r = vs.radius[i];
            ps.strength[i] = r * r * r * (1.0f / 3.0f);  // V / (4 pi), as in BuildSources
        }
    });
    const bool analytic = settings.velocityMethod == VelocityMethod::DirectVortons || !vc.hasNodeVelocity ||
                          vc.sources.size() != n;
    if (analytic) {
        // The sources were built this step from the same positions and vorticity.
        KernelStretchRate(vc.sources, vs.vort, ps.strength, vs.pos, vs.vort, &ps.stretchRate);
    } else {
        NodeJacobian(vc.velocityGrid, vc.nodeVelocity, vc.nodeJacobian);
        vc.hasNodeJacobian = true;
        ps.stretchRate.resize(n);
        ps.outsideFlag.assign(n, 0);
        const bool curl = settings.relaxation > 0.0f;  // the relaxation reads the same Jacobian's curl
        if (curl) ps.curl.resize(n);
        ParallelChunks(n, kParticleChunk, [&](std::size_t b, std::size_t e) {
            float jac[9];
            for (std::size_t i = b; i < e; ++i) {
                const Vec3 x = vs.pos.get(i);
                if (!vc.velocityGrid.Contains(x)) {
                    ps.outsideFlag[i] = 1;
                    continue;
                }
                InterpolateJacobian(vc.velocityGrid, vc.nodeJacobian, x, jac);
                ps.stretchRate.set(i, StretchRate(jac, vs.vort.get(i)));
                if (curl) ps.curl.set(i, {jac[7] - jac[5], jac[2] - jac[6], jac[3] - jac[1]});
            }
        });
        ps.curlValid = curl;
        ps.outside.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (ps.outsideFlag[i]) ps.outside.push_back(std::uint32_t(i));
        if (!ps.outside.empty()) {
            const std::size_t m = ps.outside.size();
            ps.outsidePos.resize(m);
            ps.outsideVort.resize(m);
            for (std::size_t o = 0; o < m; ++o) {
                ps.outsidePos.set(o, vs.pos.get(ps.outside[o]));
                ps.outsideVort.set(o, vs.vort.get(ps.outside[o]));
            }
            KernelStretchRate(vc.sources, vs.vort, ps.strength, ps.outsidePos, ps.outsideVort, &ps.outsideRate);
            for (std::size_t o = 0; o < m; ++o) ps.stretchRate.set(ps.outside[o], ps.outsideRate.get(o));
        }
    }
    // Apply with the cap; the count of capped vortons is a deterministic reduction.
    const float limit = settings.stretchLimit;
    ps.stretchCapped = ReduceHalving<std::size_t>(
        0, n, 4096,
        [&](std::size_t b, std::size_t e) {
            std::size_t capped = 0;
            for (std::size_t i = b; i < e; ++i) {
                bool hit = false;
                vs.vort.set(i, StretchUpdate(vs.vort.get(i), ps.stretchRate.get(i), dt, limit, &hit));
                capped += hit ? 1 : 0;
            }
            return capped;
        },
        [](std::size_t a, std::size_t c) { return a + c; });
}

}  // namespace vorton::detail
