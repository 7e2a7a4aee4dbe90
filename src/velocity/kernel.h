// SPDX-License-Identifier: MIT
// The Biot-Savart kernel of SPEC §3 with auto-mollification.
//
//   u(x) += (V_p / 4 pi) omega_p x s K(|s|),   s = x - x_p,   K = 1/|s|^3 outside the core, 1/rho^3 inside,
//
// with V_p = 4/3 pi r_p^3 and core radius rho_p = max(L h, r_p) (h = cell size): auto-mollification keeps
// V_p (so circulation is unchanged) and only enlarges rho (equivalently R = max(h/r, 1), C = R^-3).
// At s = 0 the cross product is exactly zero, so a vorton never moves itself.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "core/arrays.h"

namespace vorton::detail {

/// Sources prepared for the kernel (structure of arrays): a = omega V / (4 pi) = omega r^3 / 3.
struct SourceSet {
    std::vector<float> x, y, z;     ///< Position.
    std::vector<float> ax, ay, az;  ///< Strength / 4 pi.
    std::vector<float> rho2;        ///< Core radius squared.
    std::vector<float> invRho3;     ///< 1 / rho^3.

    std::size_t size() const { return x.size(); }
    void resize(std::size_t n);
    void Set(std::size_t i, Vec3 p, Vec3 a, float rho);
};

/// Fills `out` from vortons: strength omega r^3 / 3 and core radius max(coreLength, r).
void BuildSources(const Vec3Array& pos, const Vec3Array& vort, const std::vector<float>& radius, float coreLength,
                  SourceSet* out);

/// Scalar kernel (reference for tests and for short loops). Same operation order as the SIMD loop.
inline Vec3 KernelVelocity(Vec3 target, Vec3 src, Vec3 a, float rho2, float invRho3) {
    const float dx = target.x - src.x, dy = target.y - src.y, dz = target.z - src.z;
    const float d2 = dx * dx + dy * dy + dz * dz;
    const float far = 1.0f / (d2 * std::sqrt(d2));
    const float k = d2 < rho2 ? invRho3 : far;
    const float cx = a.y * dz - a.z * dy;
    const float cy = a.z * dx - a.x * dz;
    const float cz = a.x * dy - a.y * dx;
    return {cx * k, cy * k, cz * k};
}

/// Targets per SIMD block of the vectorised kernels (direct.cpp, treecode_query.cpp).
constexpr int kKernelLanes = 16;

/// Accumulators of one block of 16 targets (what the vectorised kernels keep in registers).
struct Lanes16 {
    float x[kKernelLanes], y[kKernelLanes], z[kKernelLanes];
    void Load(const float* ox, const float* oy, const float* oz) {
        for (int k = 0; k < kKernelLanes; ++k) {
            x[k] = ox[k];
            y[k] = oy[k];
            z[k] = oz[k];
        }
    }
    void Store(float* ox, float* oy, float* oz) const {
        for (int k = 0; k < kKernelLanes; ++k) {
            ox[k] = x[k];
            oy[k] = y[k];
            oz[k] = z[k];
        }
    }
};

/// One source (position xj, strength a, core rho2, 1/rho^3) added to 16 targets: per lane exactly
/// KernelVelocity's operations, so every ISA and lane width gives its bits. Always inlined into the
/// target_clones callers, where the lane loop is vectorised for each ISA.
__attribute__((always_inline)) inline void AddSource16(const float* __restrict px, const float* __restrict py,
                                                       const float* __restrict pz, float xj, float yj, float zj,
                                                       float ax, float ay, float az, float rho2, float inv,
                                                       Lanes16& acc) {
    for (int k = 0; k < kKernelLanes; ++k) {
        const float dx = px[k] - xj, dy = py[k] - yj, dz = pz[k] - zj;
        const float d2 = dx * dx + dy * dy + dz * dz;
        const float far = 1.0f / (d2 * std::sqrt(d2));
        const float kk = d2 < rho2 ? inv : far;
        const float cx = ay * dz - az * dy;
        const float cy = az * dx - ax * dz;
        const float cz = ax * dy - ay * dx;
        acc.x[k] += cx * kk;
        acc.y[k] += cy * kk;
        acc.z[k] += cz * kk;
    }
}

}  // namespace vorton::detail
