// SPDX-License-Identifier: MIT
// Free-space boundary potential: direct sum near, block multipoles far (see poisson_boundary.h).
#include "velocity/poisson_boundary.h"

#include <algorithm>
#include <cmath>

#include "core/ieee_math.h"
#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kLeafCells = 2;  // Leaf block edge in grid cells (~8 vortons per leaf at one vorton per cell).


}  // namespace

void FreeSpacePotential::Build(const SourceSet& src, const UniformGrid& grid) {
    mGrid = grid;
    mActive = 0;
    for (int a = 0; a < 3; ++a) mActive += grid.Collapsed(a) ? 0 : 1;
    const std::size_t n = src.size();
    int leaf[3];
    for (int a = 0; a < 3; ++a) {
        const int cells = std::max(1, grid.nodes[a] - 1);
        leaf[a] = grid.Collapsed(a) ? 1 : (cells + kLeafCells - 1) / kLeafCells;
        mBlockSize[a] = grid.Collapsed(a) ? 0.0 : double(kLeafCells) * grid.cell[a];
    }
    if (mActive < 3) {
        // 2-D / 1-D: few boundary nodes; the direct sum over all sources (one "leaf") is cheap.
        leaf[0] = leaf[1] = leaf[2] = 1;
    }
    const std::size_t leaves = std::size_t(leaf[0]) * leaf[1] * leaf[2];

    // Stable counting sort of the sources by leaf block (source order inside a leaf).
    // Leaf of each source in parallel (each writes its own entry), then the serial stable count/scatter.
    mLeafOf.resize(n);
    mStart.assign(leaves + 1, 0);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t p = b; p < e; ++p) {
            const float pos[3] = {src.x[p], src.y[p], src.z[p]};
            std::size_t id = 0, stride = 1;
            for (int a = 0; a < 3; ++a) {
                int i = 0;
                if (leaf[a] > 1) {
                    const double t = (double(pos[a]) - double(grid.min[a])) / mBlockSize[a];
                    i = CellIndex(t, leaf[a]);
                }
                id += std::size_t(i) * stride;
                stride *= std::size_t(leaf[a]);
            }
            mLeafOf[p] = std::uint32_t(id);
        }
    });
    for (std::size_t p = 0; p < n; ++p) ++mStart[mLeafOf[p] + 1];
    for (std::size_t l = 0; l < leaves; ++l) mStart[l + 1] += mStart[l];
    mFill.assign(mStart.begin(), mStart.end() - 1);
    mOrder.resize(n);
    for (std::size_t p = 0; p < n; ++p) mOrder[mFill[mLeafOf[p]]++] = std::uint32_t(p);
    for (auto* v : {&mX, &mY, &mZ, &mAx, &mAy, &mAz, &mRho2, &mInvRho2, &mHalfInvRho}) v->resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t o = b; o < e; ++o) {
            const std::uint32_t p = mOrder[o];
            mX[o] = src.x[p];
            mY[o] = src.y[p];
            mZ[o] = src.z[p];
            mAx[o] = src.ax[p];
            mAy[o] = src.ay[p];
            mAz[o] = src.az[p];
            const float rho2 = src.rho2[p];
            mRho2[o] = rho2;
            mInvRho2[o] = rho2 > 0.0f ? 1.0f / rho2 : 0.0f;
            mHalfInvRho[o] = rho2 > 0.0f ? 0.5f / std::sqrt(rho2) : 0.0f;
        }
    });
    if (mActive < 3) {
        mLevelCount = 0;
        return;
    }

    // Level sizes: leaves, then halve (rounding up) until one block.
    std::size_t levels = 1;
    for (int m[3] = {leaf[0], leaf[1], leaf[2]}; m[0] > 1 || m[1] > 1 || m[2] > 1; ++levels)
        for (int& v : m) v = (v + 1) / 2;
    // Levels beyond the count keep their buffers for when the grid grows again.
    if (mLevels.size() < levels) mLevels.resize(levels);
    mLevelCount = levels;
    for (std::size_t l = 0; l < levels; ++l) {
        Level& L = mLevels[l];
        for (int a = 0; a < 3; ++a) L.n[a] = l == 0 ? leaf[a] : (mLevels[l - 1].n[a] + 1) / 2;
        L.blocks.resize(std::size_t(L.n[0]) * L.n[1] * L.n[2]);
    }

    auto centre = [&](std::size_t l, int i, int j, int k, double* c) {
        const double scale = double(std::size_t(1) << l);
        const int idx[3] = {i, j, k};
        for (int a = 0; a < 3; ++a) c[a] = double(grid.min[a]) + (idx[a] + 0.5) * mBlockSize[a] * scale;
    };

    // Leaf moments: each block gathers its own sources in sorted order.
    {
        Level& L = mLevels[0];
        ParallelChunks(L.blocks.size(), 256, [&](std::size_t b, std::size_t e) {
            for (std::size_t id = b; id < e; ++id) {
                Block& B = L.blocks[id];
                const int i = int(id % std::size_t(L.n[0])), j = int((id / std::size_t(L.n[0])) % std::size_t(L.n[1])),
                          k = int(id / (std::size_t(L.n[0]) * L.n[1]));
                double ctr[3];
                centre(0, i, j, k, ctr);
                B = Block{{ctr[0], ctr[1], ctr[2]}, 0.0, 0.0, mStart[id + 1] - mStart[id], {}, {}, {}};
                for (std::uint32_t o = mStart[id]; o < mStart[id + 1]; ++o) {
                    const double y[3] = {mX[o] - B.c[0], mY[o] - B.c[1], mZ[o] - B.c[2]};
                    const double a[3] = {mAx[o], mAy[o], mAz[o]};
                    const double yy[6] = {y[0] * y[0], y[1] * y[1], y[2] * y[2], y[0] * y[1], y[0] * y[2], y[1] * y[2]};
                    for (int c = 0; c < 3; ++c) {
                        B.m[c] += a[c];
                        for (int q = 0; q < 3; ++q) B.d[c][q] += a[c] * y[q];
                        for (int q = 0; q < 6; ++q) B.q[c][q] += a[c] * yy[q];
                    }
                    B.radius = std::max(B.radius, std::sqrt(yy[0] + yy[1] + yy[2]));
                    B.rhoMax = std::max(B.rhoMax, std::sqrt(double(mRho2[o])));
                }
            }
        });
    }
    // Parents: children's moments shifted to the parent centre (t = c_child - c_parent), fixed child order.
    for (std::size_t l = 1; l < levels; ++l) {
        const Level& C = mLevels[l - 1];
        Level& P = mLevels[l];
        ParallelChunks(P.blocks.size(), 64, [&](std::size_t b, std::size_t e) {
            for (std::size_t id = b; id < e; ++id) {
                Block& B = P.blocks[id];
                const int i = int(id % std::size_t(P.n[0])), j = int((id / std::size_t(P.n[0])) % std::size_t(P.n[1])),
                          k = int(id / (std::size_t(P.n[0]) * P.n[1]));
                double c[3];
                centre(l, i, j, k, c);
                B = Block{{c[0], c[1], c[2]}, 0.0, 0.0, 0, {}, {}, {}};
                for (int dk = 0; dk < 2; ++dk)
                    for (int dj = 0; dj < 2; ++dj)
                        for (int di = 0; di < 2; ++di) {
                            const int ci = 2 * i + di, cj = 2 * j + dj, ck = 2 * k + dk;
                            if (ci >= C.n[0] || cj >= C.n[1] || ck >= C.n[2]) continue;
                            const Block& K = C.blocks[std::size_t(ci) + std::size_t(C.n[0]) * (cj + std::size_t(C.n[1]) * ck)];
                            if (K.count == 0) continue;
                            const double t[3] = {K.c[0] - c[0], K.c[1] - c[1], K.c[2] - c[2]};
                            const int qi[6] = {0, 1, 2, 0, 0, 1}, qj[6] = {0, 1, 2, 1, 2, 2};
                            for (int a = 0; a < 3; ++a) {
                                B.m[a] += K.m[a];
                                for (int q = 0; q < 3; ++q) B.d[a][q] += K.d[a][q] + K.m[a] * t[q];
                                for (int q = 0; q < 6; ++q)
                                    B.q[a][q] += K.q[a][q] + K.d[a][qi[q]] * t[qj[q]] + t[qi[q]] * K.d[a][qj[q]] +
                                                 K.m[a] * t[qi[q]] * t[qj[q]];
                            }
                            B.radius = std::max(B.radius, std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) + K.radius);
                            B.rhoMax = std::max(B.rhoMax, K.rhoMax);
                            B.count += K.count;
                        }
            }
        });
    }
    // Far-field records in float: centre, then per component c (offset 3 + 11 c): monopole m, dipole d (3),
    // scaled quadrupole 1.5 q_ii / 3 q_ij (6) and -tr(q)/2, so that
    //   A_c += m / R + (d.R - tr/2) / R^3 + (1.5 q_ii R_i^2 + 3 q_ij R_i R_j) / R^5.
    for (std::size_t l = 0; l < levels; ++l) {
        Level& L = mLevels[l];
        L.records.resize(L.blocks.size() * std::size_t(kRecord));
        ParallelChunks(L.blocks.size(), 256, [&](std::size_t b, std::size_t e) {
            for (std::size_t id = b; id < e; ++id) {
                const Block& B = L.blocks[id];
                float* r = &L.records[id * std::size_t(kRecord)];
                for (int a = 0; a < 3; ++a) r[a] = float(B.c[a]);
                for (int c = 0; c < 3; ++c) {
                    float* o = r + 3 + 11 * c;
                    o[0] = float(B.m[c]);
                    for (int a = 0; a < 3; ++a) o[1 + a] = float(B.d[c][a]);
                    for (int q = 0; q < 3; ++q) o[4 + q] = float(1.5 * B.q[c][q]);
                    for (int q = 3; q < 6; ++q) o[4 + q] = float(3.0 * B.q[c][q]);
                    o[10] = float(-0.5 * (B.q[c][0] + B.q[c][1] + B.q[c][2]));
                }
                for (int q = 36; q < kRecord; ++q) r[q] = 0.0f;
            }
        });
    }
}

void FreeSpacePotential::DirectScalar(std::size_t b, std::size_t e, const double x[3], double acc[3]) const {
    // Lower-dimensional Green's functions (x 4 pi, matching a = alpha / 4 pi): 2-D -2 ln d, 1-D -2 pi d,
    // the distance taken over the active axes and softened by the core.
    for (std::size_t p = b; p < e; ++p) {
        const double ps[3] = {mX[p], mY[p], mZ[p]};
        double d2 = mRho2[p];
        for (int a = 0; a < 3; ++a)
            if (!mGrid.Collapsed(a)) d2 += (x[a] - ps[a]) * (x[a] - ps[a]);
        const double g = mActive == 2 ? -Log(d2) : mActive == 1 ? -2.0 * kPi * std::sqrt(d2) : 0.0;
        acc[0] += mAx[p] * g;
        acc[1] += mAy[p] * g;
        acc[2] += mAz[p] * g;
    }
}

namespace {

constexpr int kLanes = 16;  // Targets per SIMD block (a tile holds up to kTile = 4 blocks).
constexpr int kBatch = 64;  // Accepted blocks gathered before one vectorised pass.

// Near field: 16 targets against sorted sources [b, e), the core-consistent Green's function.
VORTON_SIMD_CLONES void Near16(
    const float* __restrict sx, const float* __restrict sy, const float* __restrict sz, const float* __restrict sax,
    const float* __restrict say, const float* __restrict saz, const float* __restrict srho2,
    const float* __restrict sinv2, const float* __restrict shalf, std::size_t b, std::size_t e,
    const float* __restrict px, const float* __restrict py, const float* __restrict pz, float* __restrict ox,
    float* __restrict oy, float* __restrict oz) {
    float accx[kLanes], accy[kLanes], accz[kLanes];
    for (int k = 0; k < kLanes; ++k) {
        accx[k] = ox[k];
        accy[k] = oy[k];
        accz[k] = oz[k];
    }
    for (std::size_t j = b; j < e; ++j) {
        const float xj = sx[j], yj = sy[j], zj = sz[j], ax = sax[j], ay = say[j], az = saz[j];
        const float rho2 = srho2[j], inv2 = sinv2[j], half = shalf[j];
        for (int k = 0; k < kLanes; ++k) {
            const float dx = px[k] - xj, dy = py[k] - yj, dz = pz[k] - zj;
            const float d2 = dx * dx + dy * dy + dz * dz;
            const float far = 1.0f / std::sqrt(d2);
            const float core = (3.0f - d2 * inv2) * half;
            const float g = d2 >= rho2 ? far : core;
            accx[k] += ax * g;
            accy[k] += ay * g;
            accz[k] += az * g;
        }
    }
    for (int k = 0; k < kLanes; ++k) {
        ox[k] = accx[k];
        oy[k] = accy[k];
        oz[k] = accz[k];
    }
}

// Far field: 16 targets against `count` accepted blocks (float records, layout in Build).
VORTON_SIMD_CLONES void Far16(
    const float* const* __restrict list, int count, const float* __restrict px, const float* __restrict py,
    const float* __restrict pz, float* __restrict ox, float* __restrict oy, float* __restrict oz) {
    float acc[3][kLanes];
    for (int k = 0; k < kLanes; ++k) {
        acc[0][k] = ox[k];
        acc[1][k] = oy[k];
        acc[2][k] = oz[k];
    }
    for (int j = 0; j < count; ++j) {
        const float* __restrict f = list[j];
        for (int k = 0; k < kLanes; ++k) {
            const float rx = px[k] - f[0], ry = py[k] - f[1], rz = pz[k] - f[2];
            const float r2 = rx * rx + ry * ry + rz * rz;
            const float inv = 1.0f / std::sqrt(r2);
            const float inv2 = inv * inv, inv3 = inv * inv2, inv5 = inv3 * inv2;
            const float xx = rx * rx, yy = ry * ry, zz = rz * rz, xy = rx * ry, xz = rx * rz, yz = ry * rz;
            for (int c = 0; c < 3; ++c) {
                const float* o = f + 3 + 11 * c;
                const float dip = o[1] * rx + o[2] * ry + o[3] * rz + o[10];
                const float quad = o[4] * xx + o[5] * yy + o[6] * zz + o[7] * xy + o[8] * xz + o[9] * yz;
                acc[c][k] += o[0] * inv + dip * inv3 + quad * inv5;
            }
        }
    }
    for (int k = 0; k < kLanes; ++k) {
        ox[k] = acc[0][k];
        oy[k] = acc[1][k];
        oz[k] = acc[2][k];
    }
}

}  // namespace

void FreeSpacePotential::Tile(const float* tx, const float* ty, const float* tz, std::uint32_t b, std::uint32_t e,
                              double theta, double* ax, double* ay, double* az) const {
    const std::uint32_t m = e - b;
    if (m == 0) return;
    // Targets in groups of 16 lanes; lanes beyond the tile repeat its last target (results discarded).
    const int groups = int((m + kLanes - 1) / kLanes);
    alignas(64) float px[kTile], py[kTile], pz[kTile], ox[kTile] = {}, oy[kTile] = {}, oz[kTile] = {};
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (std::uint32_t k = 0; k < std::uint32_t(groups * kLanes); ++k) {
        const std::uint32_t t = b + std::min(k, m - 1);
        px[k] = tx[t];
        py[k] = ty[t];
        pz[k] = tz[t];
        const double p[3] = {tx[t], ty[t], tz[t]};
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], p[a]);
            hi[a] = std::max(hi[a], p[a]);
        }
    }
    if (mLevelCount == 0) {
        for (std::uint32_t k = 0; k < m; ++k) {
            const double x[3] = {px[k], py[k], pz[k]};
            double acc[3] = {0, 0, 0};
            DirectScalar(0, mX.size(), x, acc);
            ax[b + k] = acc[0];
            ay[b + k] = acc[1];
            az[b + k] = acc[2];
        }
        return;
    }
    // The interaction list is gathered in batches (accepted blocks; leaf source ranges) and each batch is
    // applied to every lane group, so each target sums in list order, which depends only on the tile.
    const float* list[kBatch];
    std::uint32_t near[kBatch][2];
    int batch = 0, nearCount = 0;
    auto flushFar = [&] {
        for (int q = 0; q < groups; ++q) {
            const int o = q * kLanes;
            Far16(list, batch, px + o, py + o, pz + o, ox + o, oy + o, oz + o);
        }
        batch = 0;
    };
    auto flushNear = [&] {
        for (int q = 0; q < groups; ++q) {
            const int o = q * kLanes;
            for (int r = 0; r < nearCount; ++r)
                Near16(mX.data(), mY.data(), mZ.data(), mAx.data(), mAy.data(), mAz.data(), mRho2.data(),
                       mInvRho2.data(), mHalfInvRho.data(), near[r][0], near[r][1], px + o, py + o, pz + o, ox + o,
                       oy + o, oz + o);
        }
        nearCount = 0;
    };
    // Walk from the root with an explicit stack; children pushed in fixed order. A block is used whole when
    // its radius < theta * (distance from its centre to the tile's box) and the box clears its cores.
    struct Item {
        std::uint32_t level, id;
    };
    Item stack[8 * 64 + 8];
    int top = 0;
    stack[top++] = {std::uint32_t(mLevelCount - 1), 0};
    while (top > 0) {
        const Item it = stack[--top];
        const Level& L = mLevels[it.level];
        const Block& B = L.blocks[it.id];
        if (B.count == 0) continue;
        double d2 = 0.0;
        for (int a = 0; a < 3; ++a) {
            const double g = std::max({lo[a] - B.c[a], B.c[a] - hi[a], 0.0});
            d2 += g * g;
        }
        const double d = std::sqrt(d2);
        if (theta > 0 && B.radius < theta * d && d > B.radius + B.rhoMax) {
            list[batch] = &L.records[std::size_t(it.id) * std::size_t(kRecord)];
            if (++batch == kBatch) flushFar();
            continue;
        }
        if (it.level == 0) {
            near[nearCount][0] = mStart[it.id];
            near[nearCount][1] = mStart[it.id + 1];
            if (++nearCount == kBatch) flushNear();
            continue;
        }
        const int i = int(it.id % std::uint32_t(L.n[0])), j = int((it.id / std::uint32_t(L.n[0])) % std::uint32_t(L.n[1])),
                  k = int(it.id / (std::uint32_t(L.n[0]) * std::uint32_t(L.n[1])));
        const Level& C = mLevels[it.level - 1];
        for (int dk = 1; dk >= 0; --dk)
            for (int dj = 1; dj >= 0; --dj)
                for (int di = 1; di >= 0; --di) {
                    const int ci = 2 * i + di, cj = 2 * j + dj, ck = 2 * k + dk;
                    if (ci >= C.n[0] || cj >= C.n[1] || ck >= C.n[2]) continue;
                    stack[top++] = {it.level - 1, std::uint32_t(ci + C.n[0] * (cj + C.n[1] * ck))};
                }
    }
    if (batch > 0) flushFar();
    if (nearCount > 0) flushNear();
    for (std::uint32_t k = 0; k < m; ++k) {
        ax[b + k] = ox[k];
        ay[b + k] = oy[k];
        az[b + k] = oz[k];
    }
}

void FreeSpacePotential::Evaluate(const float* tx, const float* ty, const float* tz,
                                  const std::vector<std::uint32_t>& tileStart, double theta, double* ax, double* ay,
                                  double* az) const {
    const std::size_t tiles = tileStart.empty() ? 0 : tileStart.size() - 1;
    ParallelChunks(tiles, 2, [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e; ++t) Tile(tx, ty, tz, tileStart[t], tileStart[t + 1], theta, ax, ay, az);
    });
}

}  // namespace vorton::detail
