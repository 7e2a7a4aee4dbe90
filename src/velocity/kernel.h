// SPDX-License-Identifier: MIT
// The Biot-Savart kernel of SPEC §3 with auto-mollification.
//
//   u(x) += (V_p / 4 pi) omega_p x s K(|s|),   s = x - x_p,   K = 1/|s|^3 outside the core, 1/rho^3 inside,
//
// with V_p = 4/3 pi r_p^3 and core radius rho_p = max(L h, r_p) (h = cell size): auto-mollification keeps
// V_p (so circulation is unchanged) and only enlarges rho (equivalently R = max(h/r, 1), C = R^-3).
// At s = 0 the cross product is exactly zero, so a vorton never moves itself.
#pragma once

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

}  // namespace vorton::detail
