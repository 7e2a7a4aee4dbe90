// SPDX-License-Identifier: MIT
// Multigrid V-cycle for lap(A) = f with Dirichlet faces (see multigrid.h for the equations and sources).
#include "velocity/multigrid.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

namespace {

// Grid nodes per parallel chunk: large enough to amortise scheduling, small enough to balance 2-16 threads.
constexpr std::size_t kNodesPerChunk = 4096;

// An axis is coarsened only while its cell is at most this factor longer than the shortest coarsenable
// cell (semi-coarsening keeps coarse cells near-isotropic, where point red-black smoothing works well).
constexpr double kAnisotropyLimit = 1.5;

bool Coarsenable(int nodes) {
    const int cells = nodes - 1;
    return nodes > 1 && cells >= 4 && cells % 2 == 0;
}

}  // namespace

void Multigrid::Configure(const int nodes[3], const double cell[3]) {
    // Level 0, then halve axes until none can be halved.
    int n[3] = {nodes[0], nodes[1], nodes[2]};
    double h[3] = {cell[0], cell[1], cell[2]};
    bool coarsened[3] = {false, false, false};
    std::size_t l = 0;
    for (;; ++l) {
        if (mLevels.size() <= l) mLevels.emplace_back();
        Level& L = mLevels[l];
        const bool sameSize = L.n[0] == n[0] && L.n[1] == n[1] && L.n[2] == n[2] && L.count > 0;
        for (int a = 0; a < 3; ++a) {
            L.n[a] = n[a];
            L.h[a] = n[a] > 1 ? h[a] : 0.0;
            L.coarsened[a] = coarsened[a];
            L.w[a] = n[a] > 1 ? 1.0 / (h[a] * h[a]) : 0.0;
            L.lo[a] = n[a] > 1 ? 1 : 0;
            L.hi[a] = n[a] > 1 ? n[a] - 2 : 0;
        }
        L.stride[0] = 1;
        L.stride[1] = std::size_t(n[0]);
        L.stride[2] = std::size_t(n[0]) * std::size_t(n[1]);
        L.count = L.stride[2] * std::size_t(n[2]);
        const double diag = 2.0 * (L.w[0] + L.w[1] + L.w[2]);
        L.invDiag = diag > 0 ? 1.0 / diag : 0.0;
        const int ix = L.hi[0] - L.lo[0] + 1, jy = L.hi[1] - L.lo[1] + 1, kz = L.hi[2] - L.lo[2] + 1;
        L.rows = (ix > 0 && jy > 0 && kz > 0) ? std::size_t(jy) * std::size_t(kz) : 0;
        L.rowChunk = std::max<std::size_t>(1, kNodesPerChunk / std::size_t(std::max(ix, 1)));
        if (!sameSize)
            for (int c = 0; c < kComponents; ++c) {
                // Capacity is kept when a size comes back; coarse boundaries of u must read as zero.
                L.u[c].assign(L.count, 0.0);
                L.f[c].resize(L.count);
                L.r[c].resize(L.count);
            }

        bool can[3];
        double hmin = 0.0;
        bool any = false;
        for (int a = 0; a < 3; ++a) {
            can[a] = Coarsenable(n[a]);
            if (can[a] && (!any || h[a] < hmin)) hmin = h[a];
            any = any || can[a];
        }
        if (!any || l > 60) break;
        for (int a = 0; a < 3; ++a) {
            coarsened[a] = can[a] && h[a] <= kAnisotropyLimit * hmin;
            if (coarsened[a]) {
                n[a] = (n[a] - 1) / 2 + 1;
                h[a] *= 2.0;
            }
        }
    }
    // Levels beyond the count are kept (with their buffers) for when the grid grows again.
    mCount = l + 1;
    // Row scratch per chunk: long enough for this level's rows and for the finer level's (restriction).
    for (std::size_t q = 0; q < mCount; ++q) {
        Level& L = mLevels[q];
        L.scratchRow = std::size_t(std::max(L.n[0], q > 0 ? mLevels[q - 1].n[0] : 0)) + 8;
        const std::size_t chunks = L.rows ? (L.rows + L.rowChunk - 1) / L.rowChunk : 0;
        if (L.scratch.size() < chunks * L.scratchRow) L.scratch.resize(chunks * L.scratchRow);
    }
    const Level& top = mLevels[0];
    mActive = top.rows > 0 && top.invDiag > 0;
    // The coarsest level is tiny (usually one interior node, solved exactly by one sweep); sweeps grow
    // with the square of its interior width for grids that could not be coarsened.
    const Level& c = mLevels[mCount - 1];
    int width = 1;
    for (int a = 0; a < 3; ++a) width = std::max(width, c.hi[a] - c.lo[a] + 1);
    mCoarseSweeps = std::clamp(2 * width * width, 2, 1000);
    if (mZeros.size() < std::size_t(top.n[0]) + 8) mZeros.assign(std::size_t(top.n[0]) + 8, 0.0);
    const std::size_t chunks = top.rows ? (top.rows + top.rowChunk - 1) / top.rowChunk : 0;
    if (mPartial.size() < chunks * 2 * kComponents) mPartial.resize(chunks * 2 * kComponents);
}

namespace {

// Row kernels: contiguous loops that the compiler vectorises; every element follows the same operation
// order at any vector width, so the bits are identical on every ISA (-ffp-contract=off).
// Gauss-Seidel update of every other node of a row: u[2m] = (wx (W + E) + wy (S + N) + wz (B + T) - f) / diag.
// All neighbours are of the other colour, so the written elements are never read through the other
// pointers (w = u - 1, e = u + 1 read only odd offsets; s, n, b, t are other rows): restrict is valid and
// the strided loop vectorises.
VORTON_SIMD_CLONES void RowRelax(
    const double* __restrict w, const double* __restrict e, const double* __restrict s, const double* __restrict n,
    const double* __restrict b, const double* __restrict t, const double* __restrict f, double* __restrict u,
    int count, double wx, double wy, double wz, double inv) {
    for (int m = 0; m < count; ++m) {
        const int i = 2 * m;
        u[i] = (wx * (w[i] + e[i]) + wy * (s[i] + n[i]) + wz * (b[i] + t[i]) - f[i]) * inv;
    }
}

// The same with over-relaxation: u += omega (GS value - u) (red-black SOR smoothing, Yavneh 1996).
VORTON_SIMD_CLONES void RowRelaxOver(
    const double* __restrict w, const double* __restrict e, const double* __restrict s, const double* __restrict n,
    const double* __restrict b, const double* __restrict t, const double* __restrict f, double* __restrict u,
    int count, double wx, double wy, double wz, double inv, double omega) {
    for (int m = 0; m < count; ++m) {
        const int i = 2 * m;
        const double gs = (wx * (w[i] + e[i]) + wy * (s[i] + n[i]) + wz * (b[i] + t[i]) - f[i]) * inv;
        u[i] = u[i] + omega * (gs - u[i]);
    }
}

// r = f - L u on a row.
VORTON_SIMD_CLONES void RowResidual(
    const double* __restrict c, const double* __restrict w, const double* __restrict e, const double* __restrict s,
    const double* __restrict n, const double* __restrict b, const double* __restrict t, const double* __restrict f,
    double* __restrict r, int len, double wx, double wy, double wz, double diag) {
    for (int i = 0; i < len; ++i)
        r[i] = f[i] - (wx * (w[i] + e[i]) + wy * (s[i] + n[i]) + wz * (b[i] + t[i]) - diag * c[i]);
}

// Sum of squares in 8 fixed lanes (acc[k] += v[i]^2 for i = k mod 8), lanes summed by the caller.
constexpr int kNormLanes = 8;
VORTON_SIMD_CLONES void RowSquares(const double* __restrict v, int len,
                                                                              double* __restrict acc) {
    int i = 0;
    for (; i + kNormLanes <= len; i += kNormLanes)
        for (int k = 0; k < kNormLanes; ++k) acc[k] += v[i + k] * v[i + k];
    for (int k = 0; i < len; ++i, ++k) acc[k] += v[i] * v[i];
}

// out[i] += w * in[i].
VORTON_SIMD_CLONES void RowAxpy(double w, const double* __restrict in,
                                                                           double* __restrict out, int len) {
    for (int i = 0; i < len; ++i) out[i] += w * in[i];
}

// u[2m] += 0.5 (c[m] + c[m + 1]) (odd fine nodes of a row, u pointing at the first one).
VORTON_SIMD_CLONES void RowMidpoints(const double* __restrict c,
                                                                                double* __restrict u, int count) {
    for (int m = 0; m < count; ++m) u[2 * m] += 0.5 * (c[m] + c[m + 1]);
}

// u[2m] += c[m] (even fine nodes, u pointing at the first one).
VORTON_SIMD_CLONES void RowAxpyStrided(const double* __restrict c,
                                                                                  double* __restrict u, int count) {
    for (int m = 0; m < count; ++m) u[2 * m] += c[m];
}

}  // namespace

void Multigrid::Smooth(Level& L, int sweeps, double omega) {
    const int ny = L.hi[1] - L.lo[1] + 1, len = L.hi[0] - L.lo[0] + 1;
    // Offsets along a collapsed axis are 0 (with weight 0), so the same loop serves 1-D, 2-D and 3-D.
    const std::size_t ox = L.n[0] > 1 ? 1 : 0, oy = L.n[1] > 1 ? L.stride[1] : 0, oz = L.n[2] > 1 ? L.stride[2] : 0;
    for (int sweep = 0; sweep < sweeps; ++sweep)
        for (int colour = 0; colour < 2; ++colour)
            ParallelChunks(L.rows, L.rowChunk, [&](std::size_t rb, std::size_t re) {
                for (std::size_t row = rb; row < re; ++row) {
                    const int j = L.lo[1] + int(row % std::size_t(ny)), k = L.lo[2] + int(row / std::size_t(ny));
                    const int first = (L.lo[0] + j + k + colour) & 1;  // Offset of the first node of this colour.
                    const int count = (len - first + 1) / 2;
                    if (count <= 0) continue;
                    const std::size_t x0 = std::size_t(L.lo[0] + first) + std::size_t(j) * L.stride[1] +
                                           std::size_t(k) * L.stride[2];
                    for (int c = 0; c < kComponents; ++c) {
                        double* u = L.u[c].data() + x0;
                        // A collapsed axis reads a row of zeros (weight 0), never the written row itself.
                        const double* z = mZeros.data();
                        const double* w = ox ? u - 1 : z;
                        const double* e = ox ? u + 1 : z;
                        const double* sn[2] = {oy ? u - oy : z, oy ? u + oy : z};
                        const double* bt[2] = {oz ? u - oz : z, oz ? u + oz : z};
                        const double* f = L.f[c].data() + x0;
                        if (omega == 1.0)
                            RowRelax(w, e, sn[0], sn[1], bt[0], bt[1], f, u, count, L.w[0], L.w[1], L.w[2], L.invDiag);
                        else
                            RowRelaxOver(w, e, sn[0], sn[1], bt[0], bt[1], f, u, count, L.w[0], L.w[1], L.w[2], L.invDiag,
                                         omega);
                    }
                }
            });
}

void Multigrid::Residual(Level& L, double* r2, double* f2) {
    const int ny = L.hi[1] - L.lo[1] + 1, len = L.hi[0] - L.lo[0] + 1;
    const std::size_t ox = L.n[0] > 1 ? 1 : 0, oy = L.n[1] > 1 ? L.stride[1] : 0, oz = L.n[2] > 1 ? L.stride[2] : 0;
    const double diag = 2.0 * (L.w[0] + L.w[1] + L.w[2]);
    const bool norms = r2 != nullptr, fnorms = f2 != nullptr;
    ParallelChunks(L.rows, L.rowChunk, [&](std::size_t rb, std::size_t re) {
        double sr[kComponents][kNormLanes] = {}, sf[kComponents][kNormLanes] = {};
        for (std::size_t row = rb; row < re; ++row) {
            const int j = L.lo[1] + int(row % std::size_t(ny)), k = L.lo[2] + int(row / std::size_t(ny));
            const std::size_t x0 = std::size_t(L.lo[0]) + std::size_t(j) * L.stride[1] + std::size_t(k) * L.stride[2];
            for (int c = 0; c < kComponents; ++c) {
                const double* u = L.u[c].data() + x0;
                const double* f = L.f[c].data() + x0;
                double* r = L.r[c].data() + x0;
                RowResidual(u, u - ox, u + ox, u - oy, u + oy, u - oz, u + oz, f, r, len, L.w[0], L.w[1], L.w[2], diag);
                if (norms) RowSquares(r, len, sr[c]);
                if (fnorms) RowSquares(f, len, sf[c]);
            }
        }
        if (norms) {
            double* p = &mPartial[(rb / L.rowChunk) * 2 * kComponents];
            for (int c = 0; c < kComponents; ++c) {
                p[c] = p[kComponents + c] = 0.0;
                for (int k = 0; k < kNormLanes; ++k) {
                    p[c] += sr[c][k];
                    p[kComponents + c] += sf[c][k];
                }
            }
        }
    });
    if (!norms) return;
    // Chunk partials summed in chunk order: the same bits for every thread count.
    const std::size_t chunks = (L.rows + L.rowChunk - 1) / L.rowChunk;
    for (int c = 0; c < kComponents; ++c) {
        r2[c] = 0;
        if (f2) f2[c] = 0;
    }
    for (std::size_t q = 0; q < chunks; ++q)
        for (int c = 0; c < kComponents; ++c) {
            r2[c] += mPartial[q * 2 * kComponents + c];
            if (f2) f2[c] += mPartial[q * 2 * kComponents + kComponents + c];
        }
}

void Multigrid::Restrict(const Level& fine, Level& coarse, bool rhs) {
    // Full weighting, separably: the (1/4, 1/2, 1/4)^2 combination of fine rows (identity along an axis that
    // is not halved) into one fine-length row, then (1/4, 1/2, 1/4) along x.
    const int ny = coarse.hi[1] - coarse.lo[1] + 1;
    const int sj = coarse.coarsened[1] ? 1 : 0, sk = coarse.coarsened[2] ? 1 : 0;
    const bool cx = coarse.coarsened[0];
    const int flen = fine.n[0];
    static const double kW[3] = {0.25, 0.5, 0.25};
    ParallelChunks(coarse.rows, coarse.rowChunk, [&](std::size_t rb, std::size_t re) {
        double* tmp = &coarse.scratch[(rb / coarse.rowChunk) * coarse.scratchRow];
        for (std::size_t row = rb; row < re; ++row) {
            const int J = coarse.lo[1] + int(row % std::size_t(ny)), K = coarse.lo[2] + int(row / std::size_t(ny));
            const int fj = sj ? 2 * J : J, fk = sk ? 2 * K : K;
            const std::size_t cbase = std::size_t(J) * coarse.stride[1] + std::size_t(K) * coarse.stride[2];
            for (int c = 0; c < kComponents; ++c) {
                std::fill(tmp, tmp + flen, 0.0);
                for (int dk = -sk; dk <= sk; ++dk)
                    for (int dj = -sj; dj <= sj; ++dj) {
                        const double w = (sk ? kW[dk + 1] : 1.0) * (sj ? kW[dj + 1] : 1.0);
                        const std::size_t fbase = std::size_t(fj + dj) * fine.stride[1] + std::size_t(fk + dk) * fine.stride[2];
                        RowAxpy(w, (rhs ? fine.f[c] : fine.r[c]).data() + fbase, tmp, flen);
                    }
                double* cf = coarse.f[c].data() + cbase;
                double* cu = coarse.u[c].data() + cbase;
                for (int I = coarse.lo[0]; I <= coarse.hi[0]; ++I) {
                    cf[I] = cx ? 0.25 * tmp[2 * I - 1] + 0.5 * tmp[2 * I] + 0.25 * tmp[2 * I + 1] : tmp[I];
                    cu[I] = 0.0;
                }
            }
        }
    });
}

void Multigrid::ProlongAdd(const Level& coarse, Level& fine) {
    // Trilinear interpolation: an even fine index sits on a coarse node, an odd one halfway between two.
    // Coarse lines are combined along y and z into one coarse-length row, then interpolated along x.
    const int ny = fine.hi[1] - fine.lo[1] + 1;
    const bool cx = coarse.coarsened[0], cy = coarse.coarsened[1], cz = coarse.coarsened[2];
    const int clen = coarse.n[0];
    auto taps = [](bool halved, int i, int* idx, double* w) {
        if (!halved) {
            idx[0] = i;
            w[0] = 1.0;
            return 1;
        }
        if ((i & 1) == 0) {
            idx[0] = i / 2;
            w[0] = 1.0;
            return 1;
        }
        idx[0] = (i - 1) / 2;
        idx[1] = (i + 1) / 2;
        w[0] = w[1] = 0.5;
        return 2;
    };
    ParallelChunks(fine.rows, fine.rowChunk, [&](std::size_t rb, std::size_t re) {
        double* tmp = &fine.scratch[(rb / fine.rowChunk) * fine.scratchRow];
        for (std::size_t row = rb; row < re; ++row) {
            const int j = fine.lo[1] + int(row % std::size_t(ny)), k = fine.lo[2] + int(row / std::size_t(ny));
            int jc[2], kc[2];
            double wj[2], wk[2];
            const int nj = taps(cy, j, jc, wj), nk = taps(cz, k, kc, wk);
            const std::size_t base = std::size_t(j) * fine.stride[1] + std::size_t(k) * fine.stride[2];
            for (int c = 0; c < kComponents; ++c) {
                std::fill(tmp, tmp + clen, 0.0);
                for (int b = 0; b < nk; ++b)
                    for (int a = 0; a < nj; ++a)
                        RowAxpy(wj[a] * wk[b],
                                coarse.u[c].data() + std::size_t(jc[a]) * coarse.stride[1] + std::size_t(kc[b]) * coarse.stride[2],
                                tmp, clen);
                double* u = fine.u[c].data() + base;
                if (!cx) {
                    RowAxpy(1.0, tmp + fine.lo[0], u + fine.lo[0], fine.hi[0] - fine.lo[0] + 1);
                } else {
                    // Interior fine nodes 1 .. n-2: odd i = 2m+1 between coarse m and m+1, even i = 2m on m.
                    RowMidpoints(tmp, u + 1, (fine.hi[0] + 1) / 2);
                    RowAxpyStrided(tmp + 1, u + 2, (fine.hi[0] - 2) / 2 + 1);
                }
            }
        }
    });
}

void Multigrid::FullMultigrid() {
    // Full multigrid start (Brandt; Briggs et al. ch. 3): the right-hand side restricted to every level
    // and the Dirichlet values injected, the coarsest problem solved, then on each finer level the coarse
    // solution interpolated and improved by one V-cycle. Costs about one V-cycle and starts the iteration
    // near the discretisation error instead of at zero.
    const std::size_t levels = mCount;
    for (std::size_t l = 1; l < levels; ++l) {
        const Level& F = mLevels[l - 1];
        Level& C = mLevels[l];
        Restrict(F, C, true);
        // Boundary values by injection (coarse node I sits on fine node 2I along a halved axis).
        for (int k = 0; k < C.n[2]; ++k)
            for (int j = 0; j < C.n[1]; ++j)
                for (int i = 0; i < C.n[0]; ++i) {
                    const int idx[3] = {i, j, k};
                    bool face = false;
                    for (int a = 0; a < 3; ++a) face = face || (C.n[a] > 1 && (idx[a] == 0 || idx[a] == C.n[a] - 1));
                    if (!face) continue;
                    const std::size_t cx = std::size_t(i) + std::size_t(j) * C.stride[1] + std::size_t(k) * C.stride[2];
                    const std::size_t fx = std::size_t(C.coarsened[0] ? 2 * i : i) +
                                           std::size_t(C.coarsened[1] ? 2 * j : j) * F.stride[1] +
                                           std::size_t(C.coarsened[2] ? 2 * k : k) * F.stride[2];
                    for (int c = 0; c < kComponents; ++c) C.u[c][cx] = F.u[c][fx];
                }
    }
    Smooth(mLevels[levels - 1], mCoarseSweeps, 1.0);
    for (std::size_t l = levels - 1; l-- > 0;) {
        Level& F = mLevels[l];
        // Interior of F was zeroed by the restriction above (level 0: the caller's initial guess is
        // replaced), so ProlongAdd yields the interpolated coarse solution.
        if (l == 0)
            for (int c = 0; c < kComponents; ++c) {
                double* u = F.u[c].data();
                ParallelChunks(F.rows, F.rowChunk, [&](std::size_t rb, std::size_t re) {
                    const int ny = F.hi[1] - F.lo[1] + 1;
                    for (std::size_t row = rb; row < re; ++row) {
                        const int j = F.lo[1] + int(row % std::size_t(ny)), k = F.lo[2] + int(row / std::size_t(ny));
                        const std::size_t base = std::size_t(j) * F.stride[1] + std::size_t(k) * F.stride[2];
                        std::fill(u + base + F.lo[0], u + base + F.hi[0] + 1, 0.0);
                    }
                });
            }
        ProlongAdd(mLevels[l + 1], F);
        // The coarser levels now serve as error levels of the V-cycle: their boundaries must read zero.
        for (int c = 0; c < kComponents; ++c) std::fill(mLevels[l + 1].u[c].begin(), mLevels[l + 1].u[c].end(), 0.0);
        VCycle(l);
    }
}

void Multigrid::VCycle(std::size_t l) {
    Level& L = mLevels[l];
    if (l + 1 == mCount) {
        Smooth(L, mCoarseSweeps, 1.0);
        return;
    }
    Smooth(L, preSweeps, mOmega);
    Residual(L, nullptr, nullptr);
    Restrict(L, mLevels[l + 1], false);
    VCycle(l + 1);
    ProlongAdd(mLevels[l + 1], L);
    Smooth(L, postSweeps, mOmega);
}

MultigridResult Multigrid::Solve(double tolerance, int maxCycles) {
    MultigridResult res;
    mHistory.clear();
    if (mHistory.capacity() < std::size_t(maxCycles) + 2) mHistory.reserve(std::size_t(maxCycles) + 2);
    if (!mActive) {
        mHistory.push_back(0.0);
        res.converged = true;
        return res;
    }
    Level& top = mLevels[0];
    int active = 0;
    for (int a = 0; a < 3; ++a) active += top.n[a] > 1 ? 1 : 0;
    mOmega = active >= 2 ? relaxation : 1.0;
    double r2[kComponents], f2[kComponents], scale[kComponents];
    Residual(top, r2, f2);
    // |f| is the scale; a problem driven only by boundary values (f = 0) is measured against its initial
    // residual instead, and a component with neither is already solved.
    for (int c = 0; c < kComponents; ++c) scale[c] = f2[c] > 0 ? f2[c] : r2[c];
    auto relative = [&]() {
        double m = 0.0;
        for (int c = 0; c < kComponents; ++c)
            if (scale[c] > 0) m = std::max(m, std::sqrt(r2[c] / scale[c]));
        return m;
    };
    double rel = relative();
    mHistory.push_back(rel);
    // The residual after each pre-smoothing serves both the restriction and the convergence test (one pass
    // fewer per cycle than testing after the post-smoothing): the solve ends after a pre-smoothing that meets
    // the tolerance, or after maxCycles complete V-cycles (and that last pre-smoothing).
    if (fullMultigrid && mCount > 1 && rel >= tolerance && maxCycles > 0) {
        FullMultigrid();
        ++res.cycles;
    }
    while (rel >= tolerance) {
        if (mCount == 1) {
            if (res.cycles == maxCycles) break;
            Smooth(top, mCoarseSweeps, 1.0);
            ++res.cycles;
            Residual(top, r2, nullptr);
            rel = relative();
            mHistory.push_back(rel);
            continue;
        }
        Smooth(top, preSweeps, mOmega);
        Residual(top, r2, nullptr);
        rel = relative();
        mHistory.push_back(rel);
        if (rel < tolerance || res.cycles == maxCycles) break;
        Restrict(top, mLevels[1], false);
        VCycle(1);
        ProlongAdd(mLevels[1], top);
        Smooth(top, postSweeps, mOmega);
        ++res.cycles;
    }
    res.residual = rel;
    res.converged = rel < tolerance;
    return res;
}

}  // namespace vorton::detail
