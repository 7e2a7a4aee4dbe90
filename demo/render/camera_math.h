// SPDX-License-Identifier: MIT
// Internal: small column-major matrix helpers for the fixed-function pipeline (we avoid GLU so the
// library links only OSMesa and libpng). Not part of the public API.
#pragma once

#include "renderer.h"

namespace vorton::render::detail {

/// Axis-aligned basis for an up axis: `up` = e[upAxis], and two ground axes a, b such that
/// (a, b, up) is right-handed. yaw 0 looks from +a towards the target.
struct Basis {
    float a[3], b[3], up[3];
};
Basis MakeBasis(int upAxis);

/// Eye position for a camera (yaw/pitch in degrees around target).
void EyePosition(const Camera& cam, const Basis& basis, float eye[3]);

/// gluLookAt / gluPerspective equivalents producing column-major 4x4 matrices.
void LookAt(const float eye[3], const float target[3], const float up[3], float m[16]);
void Perspective(float fovYDeg, float aspect, float zNear, float zFar, float m[16]);

/// Rotation matrix (column-major 4x4) for quaternion w, x, y, z; normalised first, identity if ~0.
void QuatMatrix(const float q[4], float m[16]);

float Dot3(const float a[3], const float b[3]);
float Length3(const float a[3]);

}  // namespace vorton::render::detail
