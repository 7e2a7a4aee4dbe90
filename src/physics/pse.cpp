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
// Determinism: a gather formulation. Every vorton sums its own exchange over the vortons of the 27
// cells around its cell, in a fixed order (rows of the sorted partition, found once per PSE and reused by
// every sub-step and by the heat PSE), from a snapshot of the values; it writes only itself. The pair term computed from either side is the exact negative
// (x_q - x_p = -(x_p - x_q) in IEEE arithmetic), so total circulation and heat change only by the
// rounding of the per-vorton sums. No races, bits independent of the thread count and of the SIMD width
// (targets of one cell in blocks of 16, each lane summing in the same order; exp is a fixed polynomial
// so no libm variant can change the bits).
#include "physics/pse.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kTwoPiPow1p5 = 2.0 * kPi * std::sqrt(2.0 * kPi);  // (2 pi)^(3/2) without libm's pow
constexpr int kLanes = 16;
constexpr int kRadixBits = 11;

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

// Sources [b, e) of the sorted snapshot against 16 target lanes; acc[c][k] += V_q eta_t (f_q - f_p) with
// the tapered kernel eta_t = exp(-d^2 / 2 sigma^2) (1 - d^2 / (c sigma)^2)^2 (normalisation in the caller).
// With S, also acc[C][k] += V_q eta_t (the exchange's diagonal, for the crowding check).
template <int C, bool S = false>
inline __attribute__((always_inline)) void PseBody(const float* __restrict sx, const float* __restrict sy,
                                                   const float* __restrict sz, const float* __restrict sv,
                                                   const float* const* sf, std::size_t b, std::size_t e,
                                                   const float* __restrict px, const float* __restrict py,
                                                   const float* __restrict pz, const float (*pf)[kLanes],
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
    std::size_t j = b;
    for (; j + 1 < e; j += 2) {
        const float x0 = sx[j], y0 = sy[j], z0 = sz[j], v0 = sv[j];
        const float x1 = sx[j + 1], y1 = sy[j + 1], z1 = sz[j + 1], v1 = sv[j + 1];
        float f0[C], f1[C];
        for (int c = 0; c < C; ++c) {
            f0[c] = sf[c][j];
            f1[c] = sf[c][j + 1];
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
    for (; j < e; ++j) {
        const float xj = sx[j], yj = sy[j], zj = sz[j], vj = sv[j];
        float fj[C];
        for (int c = 0; c < C; ++c) fj[c] = sf[c][j];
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
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf, std::size_t b,
    std::size_t e, const float* px, const float* py, const float* pz, const float (*pf)[kLanes], float inv2s2,
    float invCut2, float (*acc)[kLanes]) {
    PseBody<3>(sx, sy, sz, sv, sf, b, e, px, py, pz, pf, inv2s2, invCut2, acc);
}

VORTON_SIMD_CLONES void PseBlock1(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf, std::size_t b,
    std::size_t e, const float* px, const float* py, const float* pz, const float (*pf)[kLanes], float inv2s2,
    float invCut2, float (*acc)[kLanes]) {
    PseBody<1>(sx, sy, sz, sv, sf, b, e, px, py, pz, pf, inv2s2, invCut2, acc);
}

// The same with the kernel sum in acc[C] (first sub-step of a PSE only).
VORTON_SIMD_CLONES void PseBlock3S(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf, std::size_t b,
    std::size_t e, const float* px, const float* py, const float* pz, const float (*pf)[kLanes], float inv2s2,
    float invCut2, float (*acc)[kLanes]) {
    PseBody<3, true>(sx, sy, sz, sv, sf, b, e, px, py, pz, pf, inv2s2, invCut2, acc);
}

VORTON_SIMD_CLONES void PseBlock1S(
    const float* sx, const float* sy, const float* sz, const float* sv, const float* const* sf, std::size_t b,
    std::size_t e, const float* px, const float* py, const float* pz, const float (*pf)[kLanes], float inv2s2,
    float invCut2, float (*acc)[kLanes]) {
    PseBody<1, true>(sx, sy, sz, sv, sf, b, e, px, py, pz, pf, inv2s2, invCut2, acc);
}

// Stable LSD radix sort of (key, order) by key.
void RadixSort(PsePartition* p, int bits) {
    const std::size_t n = p->key.size();
    p->keyTmp.resize(n);
    p->orderTmp.resize(n);
    const std::uint32_t buckets = 1u << kRadixBits;
    for (int shift = 0; shift < bits; shift += kRadixBits) {
        p->count.assign(buckets + 1, 0);
        for (std::size_t i = 0; i < n; ++i) ++p->count[((p->key[i] >> shift) & (buckets - 1)) + 1];
        for (std::uint32_t d = 0; d < buckets; ++d) p->count[d + 1] += p->count[d];
        for (std::size_t i = 0; i < n; ++i) {
            const std::uint32_t slot = p->count[(p->key[i] >> shift) & (buckets - 1)]++;
            p->keyTmp[slot] = p->key[i];
            p->orderTmp[slot] = p->order[i];
        }
        p->key.swap(p->keyTmp);
        p->order.swap(p->orderTmp);
    }
}

// The slots [b, e) of the 9 rows (dj, dk) of the three cells i-1..i+1 around every occupied cell (one
// contiguous key range per row; empty rows have b = e), in row order: the neighbour runs every exchange
// pass of this PSE reuses (the positions do not move between sub-steps, nor before the heat PSE).
void BuildNeighbourRuns(PsePartition* p) {
    const std::size_t cells = p->cellKey.size();
    p->rowRun.resize(18 * cells);
    ParallelChunks(cells, 64, [&](std::size_t cb, std::size_t ce) {
        for (std::size_t c = cb; c < ce; ++c) {
            const std::uint64_t key = p->cellKey[c];
            std::uint32_t* run = &p->rowRun[18 * c];
            for (int dk = -1; dk <= 1; ++dk)
                for (int dj = -1; dj <= 1; ++dj, run += 2) {
                    const std::int64_t off = std::int64_t(p->nx) * (dj + std::int64_t(p->ny) * dk);
                    const std::uint64_t lo = std::uint64_t(std::int64_t(key) + off - 1);
                    const std::uint64_t hi = std::uint64_t(std::int64_t(key) + off + 1);
                    const auto first = std::lower_bound(p->cellKey.begin(), p->cellKey.end(), lo);
                    const auto last = std::upper_bound(first, p->cellKey.end(), hi);
                    run[0] = p->cellStart[std::size_t(first - p->cellKey.begin())];
                    run[1] = p->cellStart[std::size_t(last - p->cellKey.begin())];
                }
        }
    });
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
            const std::uint32_t* rows = &p.rowRun[18 * c];
            const std::size_t tb = p.cellStart[c], te = p.cellStart[c + 1];
            for (std::size_t t0 = tb; t0 < te; t0 += kLanes) {
                const std::size_t m = std::min<std::size_t>(kLanes, te - t0);
                for (std::size_t k = 0; k < std::size_t(kLanes); ++k) {
                    const std::size_t t = t0 + std::min(k, m - 1);  // pad with the last target
                    px[k] = p.x[t];
                    py[k] = p.y[t];
                    pz[k] = p.z[t];
                    for (int ch = 0; ch < C; ++ch) {
                        pf[ch][k] = sf[ch][t];
                        acc[ch][k] = 0.0f;
                    }
                    acc[C][k] = 0.0f;
                }
                for (int r = 0; r < 9; ++r)
                    if (rows[2 * r] < rows[2 * r + 1])
                        run(p.x.data(), p.y.data(), p.z.data(), p.vol.data(), sf, rows[2 * r], rows[2 * r + 1], px, py,
                            pz, pf, inv2s2, invCut2, acc);
                for (std::size_t k = 0; k < m; ++k) {
                    for (int ch = 0; ch < C; ++ch) out[ch][t0 + k] = acc[ch][k];
                    best = std::max(best, acc[C][k]);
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

// Snapshot of positions and volumes in sorted order.
void SnapshotGeometry(const VortonSet& vs, PsePartition* p) {
    const std::size_t n = p->order.size();
    for (auto* v : {&p->x, &p->y, &p->z, &p->vol}) v->resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            const std::uint32_t id = p->order[s];
            p->x[s] = vs.pos.x[id];
            p->y[s] = vs.pos.y[id];
            p->z[s] = vs.pos.z[id];
            const float r = vs.radius[id];
            p->vol[s] = float(4.0 / 3.0 * kPi) * r * r * r;
        }
    });
}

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
    auto substeps = [&](double crowd) {
        const double want = std::ceil(double(dt) * rate * (crowd > 1.5 ? crowd : 1.0) / kPseMaxStep);
        return want >= kPseMaxSubsteps ? int(kPseMaxSubsteps) : std::max(1, int(want));
    };
    // coef = h (2 kappa / (m sigma^2)) sigma^-3 (2 pi)^(-3/2): the tapered kernel's second moment m sigma^2
    // is renormalised to sigma^2 so that kappa (nu) is the true diffusivity (viscosity).
    auto coefFor = [&](int sub) {
        const double h = double(dt) / sub;
        return float(h * rate / (PseSecondMoment(kPseCutoff) * double(sigma) * sigma * sigma * kTwoPiPow1p5));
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
    BuildPsePartition(vs.pos, kPseCutoff * ps.pseSigma, &ps.pse);
    SnapshotGeometry(vs, &ps.pse);
    BuildNeighbourRuns(&ps.pse);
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

void BuildPsePartition(const Vec3Array& pos, float cell, PsePartition* p) {
    const std::size_t n = pos.size();
    p->cell = cell;
    p->key.resize(n);
    p->order.resize(n);
    p->cellKey.clear();
    p->cellStart.clear();
    if (n == 0) return;
    // Robust bounds (FitGrid's quantile box: a stray vorton far away does not stretch it). Vortons outside
    // are clamped into the border cells, which only adds distance tests there, never drops a neighbour;
    // likewise extents beyond 2^20 cells per axis.
    const UniformGrid box = FitGrid(pos, nullptr, 1, 0.0f);
    double lo[3], hi[3];
    const std::vector<float>* axis[3] = {&pos.x, &pos.y, &pos.z};
    for (int a = 0; a < 3; ++a) {
        lo[a] = box.min[a];
        hi[a] = box.Max()[a];
    }
    const double inv = 1.0 / double(cell);
    std::uint64_t dims[3];
    // Cells per axis, at most 2^20 + 1 (NaN from an infinite box: 1; CellIndex never converts it to int).
    for (int a = 0; a < 3; ++a) dims[a] = std::uint64_t(CellIndex((hi[a] - lo[a]) * inv, (1 << 20) + 1)) + 3;
    p->nx = dims[0];
    p->ny = dims[1];
    p->nz = dims[2];
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            std::uint64_t c[3];
            for (int a = 0; a < 3; ++a) {
                c[a] = 1 + std::uint64_t(CellIndex((double((*axis[a])[i]) - lo[a]) * inv, int(dims[a] - 2)));
            }
            p->key[i] = c[0] + dims[0] * (c[1] + dims[1] * c[2]);
            p->order[i] = std::uint32_t(i);
        }
    });
    const double total = double(dims[0]) * double(dims[1]) * double(dims[2]);
    int bits = 1;  // ceil(log2(total)) without libm: total < 2^63
    while (bits < 63 && double(std::uint64_t(1) << bits) < total) ++bits;
    RadixSort(p, bits);
    for (std::size_t s = 0; s < n; ++s)
        if (s == 0 || p->key[s] != p->key[s - 1]) {
            p->cellKey.push_back(p->key[s]);
            p->cellStart.push_back(std::uint32_t(s));
        }
    p->cellStart.push_back(std::uint32_t(n));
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
