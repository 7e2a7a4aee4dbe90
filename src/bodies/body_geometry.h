// SPDX-License-Identifier: MIT
// Geometry of the rigid bodies (SPEC §7): quaternion rotation, the closest surface point with its outward
// normal and signed distance (spheres and oriented boxes), surface velocity, volume and inertia.
//
//   sphere: d = |x - c| - R, n = (x - c)/|x - c|, contact = c + R n
//   box:    p = R^T (x - c); outside: contact = clamp(p, -h, h), n = (p - contact)/|p - contact|;
//           inside (or on the surface): the nearest face, d = -(h_a - |p_a|) on the axis of smallest gap
//   surface velocity at a point q:  v + Omega x (q - c)
//   inertia (body frame): sphere 2/5 m R^2; box m/3 (h_b^2 + h_c^2) about axis a
// Every function is a pure function of its arguments (no state), shared by the coupling stages.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "vorton/body.h"
#include "vorton/math.h"

namespace vorton::detail {

inline Quat Normalized(Quat q) {
    float n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
    if (!(n2 < std::numeric_limits<float>::infinity() && n2 > 1e-30f)) {
        // The squares overflowed (a body spun up to 1e25 rad/s: found by fuzzing, it normalised to the zero
        // quaternion, which a snapshot then refused) or underflowed: rescale by the largest component first.
        // Non-finite components stay non-finite, for the per-stage check to report.
        const float m = std::max({std::fabs(q.w), std::fabs(q.x), std::fabs(q.y), std::fabs(q.z)});
        if (m > 0.0f && m < std::numeric_limits<float>::infinity()) {
            q = {q.w / m, q.x / m, q.y / m, q.z / m};
            n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
        }
    }
    const float n = std::sqrt(n2);
    return {q.w / n, q.x / n, q.y / n, q.z / n};
}

/// Rotates v by the unit quaternion q (body to world): v' = v + 2 w (u x v) + 2 u x (u x v), u = (x, y, z).
inline Vec3 Rotate(Quat q, Vec3 v) {
    const Vec3 u{q.x, q.y, q.z};
    const Vec3 t = Cross(u, v) * 2.0f;
    return v + t * q.w + Cross(u, t);
}
/// Inverse rotation (world to body).
inline Vec3 RotateInverse(Quat q, Vec3 v) {
    return Rotate(Quat{q.w, -q.x, -q.y, -q.z}, v);
}

/// One step of q' = q + dt/2 (0, Omega) q, renormalised (Omega in world axes, rad/s).
inline Quat IntegrateOrientation(Quat q, Vec3 w, float dt) {
    const float h = 0.5f * dt;
    const Quat d{-(w.x * q.x + w.y * q.y + w.z * q.z), w.x * q.w + w.y * q.z - w.z * q.y,
                 w.y * q.w + w.z * q.x - w.x * q.z, w.z * q.w + w.x * q.y - w.y * q.x};
    return Normalized(Quat{q.w + h * d.w, q.x + h * d.x, q.y + h * d.y, q.z + h * d.z});
}

/// Closest point of the surface to x, outward normal there, signed distance (negative inside).
struct SurfacePoint {
    Vec3 contact;
    Vec3 normal;
    float distance = 0.0f;
};

inline SurfacePoint QuerySurface(const BodyDesc& b, Vec3 x) {
    SurfacePoint sp;
    const Vec3 d = x - b.position;
    if (b.shape == BodyShape::Sphere) {
        const float len = Length(d);
        // A point exactly at the centre has no direction: use +z (any fixed choice is deterministic).
        sp.normal = len > 0.0f ? d / len : Vec3{0.0f, 0.0f, 1.0f};
        sp.contact = b.position + sp.normal * b.radius;
        sp.distance = len - b.radius;
        return sp;
    }
    const Vec3 p = RotateInverse(b.orientation, d);
    const Vec3 h = b.halfExtents;
    const bool within = std::fabs(p.x) <= h.x && std::fabs(p.y) <= h.y && std::fabs(p.z) <= h.z;
    Vec3 c, n;
    if (within) {
        // Inside or on the surface: the face with the smallest gap (lowest axis on ties).
        int axis = 0;
        float gap = h.x - std::fabs(p.x);
        for (int a = 1; a < 3; ++a) {
            const float g = h[a] - std::fabs(p[a]);
            if (g < gap) {
                gap = g;
                axis = a;
            }
        }
        const float s = p[axis] < 0.0f ? -1.0f : 1.0f;
        c = p;
        c[axis] = s * h[axis];
        n = Vec3{0.0f, 0.0f, 0.0f};
        n[axis] = s;
        sp.distance = -gap;
    } else {
        c = Vec3{std::clamp(p.x, -h.x, h.x), std::clamp(p.y, -h.y, h.y), std::clamp(p.z, -h.z, h.z)};
        const Vec3 e = p - c;
        const float len = Length(e);
        n = e / len;
        sp.distance = len;
    }
    sp.contact = b.position + Rotate(b.orientation, c);
    sp.normal = Rotate(b.orientation, n);
    return sp;
}

/// Radius of the sphere around the centre that contains the body (for early rejection).
inline float BoundingRadius(const BodyDesc& b) {
    return b.shape == BodyShape::Sphere ? b.radius : Length(b.halfExtents);
}

/// Distance particles are kept outside the surface: well above float round-off at the body's coordinates,
/// far below any physical length (1e-4 of the body size).
inline float Clearance(const BodyDesc& b) {
    const float size = b.shape == BodyShape::Sphere
                           ? b.radius
                           : std::max({b.halfExtents.x, b.halfExtents.y, b.halfExtents.z});
    const float coord = std::max({std::fabs(b.position.x), std::fabs(b.position.y), std::fabs(b.position.z)});
    return 1e-4f * size + 4e-7f * (coord + size);
}

inline Vec3 SurfaceVelocity(const BodyDesc& b, Vec3 point) {
    return b.velocity + Cross(b.angularVelocity, point - b.position);
}

/// Surface area (m^2).
inline double SurfaceArea(const BodyDesc& b) {
    if (b.shape == BodyShape::Sphere) return 4.0 * 3.14159265358979323846 * double(b.radius) * b.radius;
    const Vec3 h = b.halfExtents;
    return 8.0 * (double(h.x) * h.y + double(h.y) * h.z + double(h.x) * h.z);
}

/// Principal moments of inertia in the body frame (kg m^2).
inline Vec3 PrincipalInertia(const BodyDesc& b) {
    const float m = b.mass;
    if (b.shape == BodyShape::Sphere) {
        const float i = 0.4f * m * b.radius * b.radius;
        return {i, i, i};
    }
    const Vec3 h = b.halfExtents;
    return {m / 3.0f * (h.y * h.y + h.z * h.z), m / 3.0f * (h.x * h.x + h.z * h.z),
            m / 3.0f * (h.x * h.x + h.y * h.y)};
}

/// Omega change from an angular impulse L (world axes): R I^-1 R^T L.
inline Vec3 AngularVelocityChange(const BodyDesc& b, Vec3 L) {
    const Vec3 i = PrincipalInertia(b);
    const Vec3 lb = RotateInverse(b.orientation, L);
    return Rotate(b.orientation, Vec3{lb.x / i.x, lb.y / i.y, lb.z / i.z});
}

}  // namespace vorton::detail
