// SPDX-License-Identifier: MIT
// Camera framing and the matrix maths behind it.
#include <algorithm>
#include <cmath>

#include "camera_math.h"

namespace vorton::render {
namespace {

constexpr float kPi = 3.14159265358979323846f;
float Rad(float deg) {
    return deg * (kPi / 180.0f);
}

}  // namespace

namespace detail {

float Dot3(const float a[3], const float b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
float Length3(const float a[3]) {
    return std::sqrt(Dot3(a, a));
}

namespace {

void Cross3(const float a[3], const float b[3], float out[3]) {
    out[0] = a[1] * b[2] - a[2] * b[1];
    out[1] = a[2] * b[0] - a[0] * b[2];
    out[2] = a[0] * b[1] - a[1] * b[0];
}

bool Normalize3(float v[3]) {
    const float len = Length3(v);
    if (!(len > 1e-20f)) return false;
    v[0] /= len;
    v[1] /= len;
    v[2] /= len;
    return true;
}

}  // namespace

Basis MakeBasis(int upAxis) {
    if (upAxis < 0 || upAxis > 2) upAxis = 2;
    Basis b{};
    // Cyclic choice keeps (a, b, up) right-handed: z-up -> (x, y, z), y-up -> (z, x, y), x-up -> (y, z, x).
    b.up[upAxis] = 1.0f;
    b.a[(upAxis + 1) % 3] = 1.0f;
    b.b[(upAxis + 2) % 3] = 1.0f;
    return b;
}

void EyePosition(const Camera& cam, const Basis& basis, float eye[3]) {
    const float pitch = Rad(std::clamp(cam.pitch, -89.0f, 89.0f));
    const float yaw = Rad(cam.yaw);
    const float cp = std::cos(pitch), sp = std::sin(pitch);
    const float cy = std::cos(yaw), sy = std::sin(yaw);
    const float d = cam.distance > 1e-6f ? cam.distance : 1e-6f;
    for (int i = 0; i < 3; ++i) {
        const float dir = cp * (cy * basis.a[i] + sy * basis.b[i]) + sp * basis.up[i];
        eye[i] = cam.target[i] + d * dir;
    }
}

void LookAt(const float eye[3], const float target[3], const float up[3], float m[16]) {
    float f[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
    if (!Normalize3(f)) f[0] = 1.0f, f[1] = f[2] = 0.0f;
    float s[3];
    Cross3(f, up, s);
    if (!Normalize3(s)) {
        // Looking along the up axis: any perpendicular "right" works; pick a stable one.
        const float alt[3] = {up[1], up[2], up[0]};
        Cross3(f, alt, s);
        Normalize3(s);
    }
    float u[3];
    Cross3(s, f, u);
    const float rows[3][3] = {{s[0], s[1], s[2]}, {u[0], u[1], u[2]}, {-f[0], -f[1], -f[2]}};
    for (int c = 0; c < 3; ++c) {
        for (int r = 0; r < 3; ++r) m[c * 4 + r] = rows[r][c];
        m[c * 4 + 3] = 0.0f;
    }
    for (int r = 0; r < 3; ++r) m[12 + r] = -Dot3(rows[r], eye);
    m[15] = 1.0f;
}

void Perspective(float fovYDeg, float aspect, float zNear, float zFar, float m[16]) {
    const float f = 1.0f / std::tan(Rad(std::clamp(fovYDeg, 1.0f, 170.0f)) * 0.5f);
    std::fill(m, m + 16, 0.0f);
    m[0] = f / (aspect > 0.0f ? aspect : 1.0f);
    m[5] = f;
    m[10] = (zFar + zNear) / (zNear - zFar);
    m[11] = -1.0f;
    m[14] = 2.0f * zFar * zNear / (zNear - zFar);
}

void QuatMatrix(const float q[4], float m[16]) {
    float w = q[0], x = q[1], y = q[2], z = q[3];
    const float n = std::sqrt(w * w + x * x + y * y + z * z);
    if (!(n > 1e-12f) || !std::isfinite(n)) {
        w = 1.0f, x = y = z = 0.0f;
    } else {
        w /= n, x /= n, y /= n, z /= n;
    }
    std::fill(m, m + 16, 0.0f);
    // Column-major: m[col * 4 + row].
    m[0] = 1.0f - 2.0f * (y * y + z * z);
    m[1] = 2.0f * (x * y + w * z);
    m[2] = 2.0f * (x * z - w * y);
    m[4] = 2.0f * (x * y - w * z);
    m[5] = 1.0f - 2.0f * (x * x + z * z);
    m[6] = 2.0f * (y * z + w * x);
    m[8] = 2.0f * (x * z + w * y);
    m[9] = 2.0f * (y * z - w * x);
    m[10] = 1.0f - 2.0f * (x * x + y * y);
    m[15] = 1.0f;
}

}  // namespace detail

Camera FrameBounds(const float mn[3], const float mx[3], float fovYDeg, float yawDeg, float pitchDeg) {
    Camera cam;
    float half[3];
    for (int i = 0; i < 3; ++i) {
        const float lo = std::isfinite(mn[i]) ? mn[i] : 0.0f;
        const float hi = std::isfinite(mx[i]) ? mx[i] : 0.0f;
        cam.target[i] = 0.5f * (lo + hi);
        half[i] = 0.5f * std::fabs(hi - lo);
    }
    const float radius = std::max(detail::Length3(half), 1e-3f);
    cam.fovYDeg = std::clamp(fovYDeg, 1.0f, 170.0f);
    cam.yaw = yawDeg;
    cam.pitch = std::clamp(pitchDeg, -89.0f, 89.0f);
    // The sphere of this radius subtends exactly the vertical fov at distance r / sin(fov / 2);
    // 5% extra leaves a margin for point sprites and line widths at the edge.
    cam.distance = 1.05f * radius / std::sin(Rad(cam.fovYDeg) * 0.5f);
    return cam;
}

Camera CameraForFrame(const Camera& base, CameraMode mode, int frameIndex, float orbitDegPerFrame) {
    Camera cam = base;
    if (mode == CameraMode::Orbit) {
        // Compute in double so long orbits do not drift from accumulated float error.
        double yaw = static_cast<double>(base.yaw) + static_cast<double>(frameIndex) * orbitDegPerFrame;
        yaw = std::fmod(yaw, 360.0);
        if (yaw < 0.0) yaw += 360.0;
        cam.yaw = static_cast<float>(yaw);
    }
    return cam;
}

}  // namespace vorton::render
