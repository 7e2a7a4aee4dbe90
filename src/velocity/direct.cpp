// SPDX-License-Identifier: MIT
// Direct Biot-Savart summation (SPEC §3), explicitly laid out for auto-vectorisation across targets.
#include "velocity/direct.h"

#include <algorithm>
#include <cmath>

#include "core/parallel.h"
#include "core/simd.h"

namespace vorton::detail {

void SourceSet::resize(std::size_t n) {
    for (auto* v : {&x, &y, &z, &ax, &ay, &az, &rho2, &invRho3}) v->resize(n);
}

void SourceSet::Set(std::size_t i, Vec3 p, Vec3 a, float rho) {
    x[i] = p.x;
    y[i] = p.y;
    z[i] = p.z;
    ax[i] = a.x;
    ay[i] = a.y;
    az[i] = a.z;
    rho2[i] = rho * rho;
    invRho3[i] = 1.0f / (rho * rho * rho);
}

void BuildSources(const Vec3Array& pos, const Vec3Array& vort, const std::vector<float>& radius, float coreLength,
                  SourceSet* out) {
    const std::size_t n = pos.size();
    out->resize(n);
    ParallelChunks(n, 4096, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const float r = radius[i];
            const float s = r * r * r * (1.0f / 3.0f);  // V / (4 pi) = r^3 / 3
            out->Set(i, pos.get(i), vort.get(i) * s, std::max(coreLength, r));
        }
    });
}

namespace {

constexpr int kLanes = kKernelLanes;

// One block of 16 targets against sources [begin, end). The lane loop (AddSource16) is what the compiler
// vectorises; the order of the sum over j is the same for every lane width.
VORTON_SIMD_CLONES void Block16(
    const float* __restrict sx, const float* __restrict sy, const float* __restrict sz, const float* __restrict sax,
    const float* __restrict say, const float* __restrict saz, const float* __restrict srho2,
    const float* __restrict sinv, std::size_t begin, std::size_t end, const float* __restrict px,
    const float* __restrict py, const float* __restrict pz, float* __restrict ox, float* __restrict oy,
    float* __restrict oz) {
    Lanes16 acc;
    acc.Load(ox, oy, oz);
    for (std::size_t j = begin; j < end; ++j)
        AddSource16(px, py, pz, sx[j], sy[j], sz[j], sax[j], say[j], saz[j], srho2[j], sinv[j], acc);
    acc.Store(ox, oy, oz);
}

// Targets [b, e) in blocks of 16; a partial last block is padded with copies of its last target.
void TargetsSerial(const SourceSet& src, std::size_t sb, std::size_t se, const float* tx, const float* ty,
                   const float* tz, std::size_t b, std::size_t e, float* ux, float* uy, float* uz) {
    alignas(64) float px[kLanes], py[kLanes], pz[kLanes], ox[kLanes], oy[kLanes], oz[kLanes];
    for (std::size_t t0 = b; t0 < e; t0 += kLanes) {
        const std::size_t m = std::min<std::size_t>(kLanes, e - t0);
        for (std::size_t k = 0; k < kLanes; ++k) {
            const std::size_t t = t0 + std::min(k, m - 1);
            px[k] = tx[t];
            py[k] = ty[t];
            pz[k] = tz[t];
            ox[k] = ux[t];
            oy[k] = uy[t];
            oz[k] = uz[t];
        }
        Block16(src.x.data(), src.y.data(), src.z.data(), src.ax.data(), src.ay.data(), src.az.data(),
                src.rho2.data(), src.invRho3.data(), sb, se, px, py, pz, ox, oy, oz);
        for (std::size_t k = 0; k < m; ++k) {
            ux[t0 + k] = ox[k];
            uy[t0 + k] = oy[k];
            uz[t0 + k] = oz[k];
        }
    }
}

}  // namespace

void DirectVelocity(const SourceSet& src, const float* tx, const float* ty, const float* tz, std::size_t count,
                    float* ux, float* uy, float* uz) {
    std::fill(ux, ux + count, 0.0f);
    std::fill(uy, uy + count, 0.0f);
    std::fill(uz, uz + count, 0.0f);
    ParallelChunks(count, 64, [&](std::size_t b, std::size_t e) {
        TargetsSerial(src, 0, src.size(), tx, ty, tz, b, e, ux, uy, uz);
    });
}

void DirectVelocityRangeSerial(const SourceSet& src, std::size_t begin, std::size_t end, const float* tx,
                               const float* ty, const float* tz, std::size_t count, float* ux, float* uy, float* uz) {
    TargetsSerial(src, begin, end, tx, ty, tz, 0, count, ux, uy, uz);
}

}  // namespace vorton::detail
