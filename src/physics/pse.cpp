// SPDX-License-Identifier: MIT
// Particle strength exchange (SPEC §5; Degond & Mas-Gallic 1989, Cottet & Koumoutsakos "Vortex Methods"
// §5.3, Eldredge, Leonard & Colonius 2002):
//
//   d alpha_p / dt = (2 nu / sigma^2) Sum_q (V_p alpha_q - V_q alpha_p) eta_sigma(x_p - x_q),
//
// i.e. d omega_p / dt = (2 nu / sigma^2) Sum_q V_q (omega_q - omega_p) eta_sigma, with the Gaussian
// eta_sigma(x) = sigma^-3 (2 pi)^(-3/2) exp(-|x|^2 / 2 sigma^2) (SPEC: eta = zeta for the Gaussian smoothing).
// Its second moment is Int x_i x_j eta_sigma = sigma^2 delta_ij, so the operator is nu Lap + O(sigma^2 Lap^2):
// nu is the true kinematic viscosity, and for the continuous operator d/dt Int |x|^2 omega = 6 nu Int omega
// exactly (the core of a Gaussian blob grows as delta^2 = delta0^2 + 4 nu t for any sigma).
//
// Cut-off: the Gaussian is cut at c sigma (c = kPseCutoff = 3) with the taper (1 - |x|^2/(c sigma)^2)^2, which
// makes the kernel C^1 at the cut. A sharp cut makes the lattice sum of the second moment depend on which
// lattice shells fall inside (-5 % at sigma = h, c = 3, measured); with the taper the lattice sum is within
// 0.1 % of the integral for sigma >= h. The tapered kernel's second moment m(c) sigma^2 (m(3) = 0.304) is
// renormalised to sigma^2, so nu remains the true viscosity; its effective width sqrt(mu22/mu2) = 0.74 sigma
// sets the O(sigma^2) error of the operator, nu Lap + nu (0.74 sigma)^2 / 4 Lap^2.
//
// sigma = spacing of the vortons (V^(1/3) of the largest vorton): the smallest width whose lattice
// quadrature is accurate (0.3 % at sigma = 0.8 h, 12 % at sigma = r = 0.62 h; Poisson summation error
// ~ exp(-2 pi^2 sigma_eff^2 / h^2)); smaller sigma means a smaller O(sigma^2) error and fewer neighbours.
//
// Heat: the same operator with kappa on T, conserving the heat content Sum (T - T0) V.
//
// Neighbours (pse_partition.cpp): cells of edge c sigma; the targets of a cell in compact clusters of 16
// lanes, each cluster with the list of the sources of the 27 cells around that lie within the cut-off of
// its box (built once per PSE, reused by every sub-step and by the heat PSE).
//
// Determinism: a gather formulation. Every vorton sums its own exchange over its cluster's list, in a fixed
// order (the rows of the sorted partition, ascending), from a snapshot of the values; it writes only
// itself. The pair term computed from either side is the exact negative (x_q - x_p = -(x_p - x_q) in IEEE
// arithmetic), so total circulation and heat change only by the rounding of the per-vorton sums. No races,
// bits independent of the thread count and of the SIMD width (each lane sums in the same order; exp is a
// fixed polynomial so no libm variant can change the bits).
#include "physics/pse.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/simd.h"
#include "physics/pse_partition.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kTwoPiPow1p5 = 2.0 * kPi * std::sqrt(2.0 * kPi);  // (2 pi)^(3/2) without libm's pow
constexpr int kLanes = kPseLanes;

// exp(-x) for x in [0, 4.5] (cut-off c = 3): degree-6 Taylor of exp(-x/16), squared four times. Relative
// error < 1e-6 (truncation 6e-7 at x = 4.5, rounding ~16 ulp). Only + and *, so it vectorises and gives
// the same bits on every ISA (-ffp-contract=off).
inline float ExpNeg(float x) {
    const float y = x * (1.0f / 16.0f);
    float p = 1.0f - y * (1.0f / 6.0f);
    p = 1.0f - y * (1.0f / 5.0f) * p;
    p = 1.0f - y * (1.0f / 4.0f) * p;
    p = 1.0f - y * (1.0f / 3.0f) * p;
    p = 1.0f - y * (1.0f / 2.0f) * p;
    p = 1.0f - y * p;
    p = p * p;
    p = p * p;
    p = p * p;
    return p * p;
}

// Sources idx[0..count) (sorted slots) of the snapshot against the target lanes; acc[c][k] +=
// V_q eta_t (f_q - f_p) with the tapered kernel eta_t = exp(-d^2 / 2 sigma^2) (1 - d^2 / (c sigma)^2)^2
// (normalisation in the caller). With S, also acc[C][k] += V_q eta_t (the exchange's diagonal, for the
// crowding check).
template <int C, bool S = false>
inline __attribute__((always_inline)) void PseBody(const float* __restrict sx, const float* __restrict sy,
                                                   const float* __restrict sz, const float* __restrict sv,
                                                   const float* const* sf, const std::uint32_t* __restrict idx,
                                                   std::size_t count, const float* __restrict px,
                                                   const float* __restrict py, const float* __restrict pz,
                                                   const float (*pf)[kLanes],
                                                   float inv2s2, float invCut2, float (*acc)[kLanes]) {
    const float xmax = 0.5f * kPseCutoff * kPseCutoff;
    float a[C][kLanes], ws[kLanes];
    for (int c = 0; c < C; ++c)
        for (int k = 0; k < kLanes; ++k) a[c][k] = acc[c][k];
    if constexpr (S)
        for (int k = 0; k < kLanes; ++k) ws[k] = acc[C][k];
    // Two sources per iteration: their weights are independent (two dependency chains of the exp polynomial
    // in flight), and each lane still adds source j before source j + 1, so the sums are unchanged. Written
    // out by hand: with the weight in a helper function, or U sources in arrays, gcc 12 emits slower code
    // (measured: 4.9 ms and not vectorised at all, against 4.4 ms for this form; 16k ring, 1 thread).
    std::size_t j = 0;
    for (; j + 1 < count; j += 2) {
        const std::uint32_t q0 = idx[j], q1 = idx[j + 1];
        const float x0 = sx[q0], y0 = sy[q0], z0 = sz[q0], v0 = sv[q0];
        const float x1 = sx[q1], y1 = sy[q1], z1 = sz[q1], v1 = sv[q1];
        float f0[C], f1[C];
        for (int c = 0; c < C; ++c) {
            f0[c] = sf[c][q0];
            f1[c] = sf[c][q1];
        }
        for (int k = 0; k < kLanes; ++k) {
            const float dx0 = px[k] - x0, dy0 = py[k] - y0, dz0 = pz[k] - z0;
            const float dx1 = px[k] - x1, dy1 = py[k] - y1, dz1 = pz[k] - z1;
            const float d20 = dx0 * dx0 + dy0 * dy0 + dz0 * dz0;
            const float d21 = dx1 * dx1 + dy1 * dy1 + dz1 * dz1;
            const float t0 = 1.0f - d20 * invCut2, t1 = 1.0f - d21 * invCut2;
            const float w0 = t0 > 0.0f ? v0 * ExpNeg(std::min(d20 * inv2s2, xmax)) * (t0 * t0) : 0.0f;
            const float w1 = t1 > 0.0f ? v1 * ExpNeg(std::min(d21 * inv2s2, xmax)) * (t1 * t1) : 0.0f;
            for (int c = 0; c < C; ++c) a[c][k] += w0 * (f0[c] - pf[c][k]);
            if constexpr (S) ws[k] += w0;
            for (int c = 0; c < C; ++c) a[c][k] += w1 * (f1[c] - pf[c][k]);
            if constexpr (S) ws[k] += w1;
        }
    }
    for (; j < count; ++j) {
        const std::uint32_t q = idx[j];
        const float xj = sx[q], yj = sy[q], zj = sz[q], vj = sv[q];
        float fj[C];
        for (int c = 0; c < C; ++c) fj[c] = sf[c][q];
        for (int k = 0; k < kLanes; ++k) {
            const float dx = px[k] - xj, dy = py[k] - yj, dz = pz[k] - zj;
            const float d2 = dx * dx + dy * dy + dz * dz;
            const float t = 1.0f - d2 * invCut2;
            const float w = t > 0.0f ? vj * ExpNeg(std::min(d2 * inv2s2, xmax)) * (t * t) : 0.0f;
            for (int c = 0; c < C; ++c) a[c][k] += w * (fj[c] - pf[c][k]);
            if constexpr (S) ws[k] += w;
        }
    }
    for (int c = 0; c < C; ++c)
        for (int k = 0; k < kLanes; ++k) acc[c][k] = a[c][k];
    if constexpr (S)
        for (int k = 0; k < kLanes; ++k) acc[C][k] = ws[k];
}

VORTON_SIMD_CLONES void PseBlock3(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf,
    const std::uint32_t* idx, std::size_t count, const float* px, const float* py, const float* pz,
    const float (*pf)[kLanes], float inv2s2, float invCut2, float (*acc)[kLanes]) {
    PseBody<3>(sx, sy, sz, sv, sf, idx, count, px, py, pz, pf, inv2s2, invCut2, acc);
}

VORTON_SIMD_CLONES void PseBlock1(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf,
    const std::uint32_t* idx, std::size_t count, const float* px, const float* py, const float* pz,
    const float (*pf)[kLanes], float inv2s2, float invCut2, float (*acc)[kLanes]) {
    PseBody<1>(sx, sy, sz, sv, sf, idx, count, px, py, pz, pf, inv2s2, invCut2, acc);
}

// The same with the kernel sum in acc[C] (first sub-step of a PSE only).
VORTON_SIMD_CLONES void PseBlock3S(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf,
    const std::uint32_t* idx, std::size_t count, const float* px, const float* py, const float* pz,
    const float (*pf)[kLanes], float inv2s2, float invCut2, float (*acc)[kLanes]) {
    PseBody<3, true>(sx, sy, sz, sv, sf, idx, count, px, py, pz, pf, inv2s2, invCut2, acc);
}

VORTON_SIMD_CLONES void PseBlock1S(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf,
    const std::uint32_t* idx, std::size_t count, const float* px, const float* py, const float* pz,
    const float (*pf)[kLanes], float inv2s2, float invCut2, float (*acc)[kLanes]) {
    PseBody<1, true>(sx, sy, sz, sv, sf, idx, count, px, py, pz, pf, inv2s2, invCut2, acc);
}

// One exchange pass over channels f (C = 1 or 3) of the sorted snapshot: out[c][slot] = the exchange sum
// (the caller applies the coefficient, so that a change of sub-steps needs no second pass). With maxSum,
// also *maxSum = max over targets of Sum_q V_q eta_t / sigma^3 (same pass, one more add per pair; max is
// exact in any order, so the value does not depend on the chunking).
template <int C>
void Exchange(const PsePartition& p, float sigma, std::vector<float>* out, float* maxSum = nullptr) {
    const float inv2s2 = 1.0f / (2.0f * sigma * sigma);
    const float cut = kPseCutoff * sigma;
    const float invCut2 = 1.0f / (cut * cut);
    const std::size_t cells = p.cellKey.size();
    const float* sf[3] = {p.f[0].data(), C > 1 ? p.f[1].data() : nullptr, C > 2 ? p.f[2].data() : nullptr};
    const bool sum = maxSum != nullptr;
    auto run = C == 3 ? (sum ? PseBlock3S : PseBlock3) : (sum ? PseBlock1S : PseBlock1);
    auto block = [&](std::size_t cb, std::size_t ce) {
        alignas(64) float px[kLanes], py[kLanes], pz[kLanes];
        alignas(64) float pf[3][kLanes];
        alignas(64) float acc[4][kLanes];
        float best = 0.0f;
        for (std::size_t c = cb; c < ce; ++c) {
            const std::size_t tb = p.cellStart[c], te = p.cellStart[c + 1];
            for (std::uint32_t k = p.cellCluster[c]; k < p.cellCluster[c + 1]; ++k) {
                const std::size_t t0 = tb + std::size_t(k - p.cellCluster[c]) * kLanes;
                const std::uint32_t* g = &p.clusterSlot[t0];
                const std::size_t m = std::min<std::size_t>(kLanes, te - t0);
                for (std::size_t i = 0; i < std::size_t(kLanes); ++i) {
                    const std::uint32_t t = g[std::min(i, m - 1)];  // pad with the last target
                    px[i] = p.x[t];
                    py[i] = p.y[t];
                    pz[i] = p.z[t];
                    for (int ch = 0; ch < C; ++ch) {
                        pf[ch][i] = sf[ch][t];
                        acc[ch][i] = 0.0f;
                    }
                    acc[C][i] = 0.0f;
                }
                run(p.x.data(), p.y.data(), p.z.data(), p.vol.data(), sf, &p.clusterList[p.listStart[k]],
                    p.listCount[k], px, py, pz, pf, inv2s2, invCut2, acc);
                for (std::size_t i = 0; i < m; ++i) {
                    for (int ch = 0; ch < C; ++ch) out[ch][g[i]] = acc[ch][i];
                    best = std::max(best, acc[C][i]);
                }
            }
        }
        return best;
    };
    if (sum)
        *maxSum = ReduceHalving<float>(0, cells, 8, block, [](float x, float y) { return std::max(x, y); }) /
                  (sigma * sigma * sigma);
    else
        ParallelChunks(cells, 8, [&](std::size_t cb, std::size_t ce) { block(cb, ce); });
}

// Mass of the tapered kernel, Int (2 pi)^(-3/2) exp(-rho^2/2) (1 - rho^2/c^2)^2 d^3rho (composite Simpson).
double PseMass(double c) {
    const int n = 2048;
    const double h = c / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double r = i * h, t = 1.0 - (r * r) / (c * c);
        sum += r * r * Exp(-0.5 * r * r) * t * t * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    return 4.0 * kPi / kTwoPiPow1p5 * sum * h / 3.0;
}

// Bounded work per step: a huge dt (the API accepts any finite dt) would otherwise ask for millions of
// exchange passes (a hang) and overflow the int conversion. Beyond the cap the exchange is under-resolved
// and may become non-finite, which Simulation::Step reports.
constexpr double kPseMaxSubsteps = 1024;

// Explicit sub-steps of a PSE with coefficient `diff` (nu or kappa) on channels `fields` (C of them). With
// `residual` (one channel only) the update is compensated: the rounding error of T + dT is kept per vorton
// and added to the next exchange (Fast2Sum, exact since |T| >> |dT|), so heat that a float at 300 K cannot
// hold is not lost systematically in the cold tails.
template <int C>
void DiffuseChannels(PhysicsScratch& ps, float dt, float diff, std::vector<float>* const* fields,
                     std::vector<float>* residual) {
    PsePartition& p = ps.pse;
    const std::size_t n = p.order.size();
    const float sigma = ps.pseSigma;
    const double rate = 2.0 * diff / (double(sigma) * sigma);
    // Crowding: the explicit exchange is stable while its diagonal coef Sum_q V_q eta_pq stays near the
    // lattice value (2 pi)^(3/2) mass sigma^3 that kPseMaxStep was chosen for. Vortons packed denser than a
    // lattice (1000 at one point: ~100x) multiply it and the update overshoots with growing amplitude, so
    // past 1.5x the sub-steps grow by that factor (vorton lattices measure about 1: unchanged there). The
    // first sub-step's exchange measures it; when it asks for more sub-steps, only the coefficient of that
    // pass changes (the pass returns the sum before the coefficient: coef * sum is the same product).
    static const double kLatticeSum = kTwoPiPow1p5 * PseMass(kPseCutoff);
    static const double kSecondMoment = PseSecondMoment(kPseCutoff);  // 2049 exp: ~20 us, once
    auto substeps = [&](double crowd) {
        const double want = std::ceil(double(dt) * rate * (crowd > 1.5 ? crowd : 1.0) / kPseMaxStep);
        return want >= kPseMaxSubsteps ? int(kPseMaxSubsteps) : std::max(1, int(want));
    };
    // coef = h (2 kappa / (m sigma^2)) sigma^-3 (2 pi)^(-3/2): the tapered kernel's second moment m sigma^2
    // is renormalised to sigma^2 so that kappa (nu) is the true diffusivity (viscosity).
    auto coefFor = [&](int sub) {
        const double h = double(dt) / sub;
        return float(h * rate / (kSecondMoment * double(sigma) * sigma * sigma * kTwoPiPow1p5));
    };
    int sub = substeps(1.0);
    float coef = coefFor(sub);
    std::vector<float>* delta = p.delta;
    for (int c = 0; c < C; ++c) {
        p.f[c].resize(n);
        delta[c].resize(n);
    }
    for (int it = 0; it < sub; ++it) {
        ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t s = b; s < e; ++s)
                for (int c = 0; c < C; ++c) p.f[c][s] = (*fields[c])[p.order[s]];
        });
        if (it == 0) {
            float maxSum = 0.0f;
            Exchange<C>(p, sigma, delta, &maxSum);
            const int need = substeps(double(maxSum) / kLatticeSum);
            if (need > sub) {
                sub = need;
                coef = coefFor(sub);
            }
        } else {
            Exchange<C>(p, sigma, delta);
        }
        ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
            for (std::size_t s = b; s < e; ++s) {
                const std::uint32_t id = p.order[s];
                if (residual) {
                    const float y = coef * delta[0][s] + (*residual)[id];
                    const float t = p.f[0][s] + y;
                    (*residual)[id] = y - (t - p.f[0][s]);
                    (*fields[0])[id] = t;
                } else {
                    for (int c = 0; c < C; ++c) (*fields[c])[id] = p.f[c][s] + coef * delta[c][s];
                }
            }
        });
    }
    ps.pseSubsteps = sub;
}

void Prepare(const VortonSet& vs, PhysicsScratch& ps) {
    ps.pseSigma = PseSigma(vs.radius);
    BuildPseNeighbours(vs, ps.pseSigma, &ps.pse);
}

}  // namespace

float PseSigma(const std::vector<float>& radius) {
    if (radius.empty()) return 0.0f;
    const float rmax = *std::max_element(radius.begin(), radius.end());
    // (4/3 pi)^(1/3) r = V^(1/3), the lattice spacing of vortons of radius r.
    return kPseSigmaPerSpacing * float(Cbrt(4.0 / 3.0 * kPi)) * rmax;
}

double PseSecondMoment(double c) {
    // m(c) = (4 pi / 3) Int_0^c r^4 (2 pi)^(-3/2) exp(-r^2/2) (1 - r^2/c^2)^2 dr (composite Simpson, 2048
    // intervals: the integrand is smooth, error < 1e-12).
    const int n = 2048;
    const double h = c / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double r = i * h, t = 1.0 - (r * r) / (c * c);
        const double f = r * r * r * r * Exp(-0.5 * r * r) * t * t;
        sum += f * (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    return 4.0 * kPi / 3.0 / kTwoPiPow1p5 * sum * h / 3.0;
}

void DiffuseVorticity(const Settings& settings, VortonSet& vs, PhysicsScratch& ps, float dt) {
    const float nu = settings.viscosity;
    if (!(nu > 0.0f) || vs.pos.size() == 0) return;
    Prepare(vs, ps);
    std::vector<float>* fields[3] = {&vs.vort.x, &vs.vort.y, &vs.vort.z};
    DiffuseChannels<3>(ps, dt, nu, fields, nullptr);
}

void DiffuseHeat(const Settings& settings, VortonSet& vs, PhysicsScratch& ps, float dt, bool reusePartition) {
    const float kappa = settings.diffusivity;
    if (!settings.heat || !(kappa > 0.0f) || vs.pos.size() == 0) return;
    if (!reusePartition || ps.pse.order.size() != vs.pos.size()) Prepare(vs, ps);
    std::vector<float>* fields[1] = {&vs.temperature};
    // The residuals follow vorton ids; after vortons were added or removed they restart from zero (a
    // stale residual would only move < 1 ulp of heat between vortons).
    std::vector<float>& res = vs.heatResidual;
    if (res.size() != vs.pos.size()) res.assign(vs.pos.size(), 0.0f);
    DiffuseChannels<1>(ps, dt, kappa, fields, &res);
}

}  // namespace vorton::detail
