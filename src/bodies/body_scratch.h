// SPDX-License-Identifier: MIT
// Scratch buffers of the body stage (src/bodies), kept in Simulation::Impl across steps so that the stage
// allocates nothing after warm-up. Empty while a simulation has no bodies.
#pragma once

#include <cstdint>
#include <vector>

#include "core/arrays.h"

namespace vorton::detail {

/// Bodies whose tracer contact candidates the body-flow pass marks (bits of a byte per tracer).
constexpr std::size_t kMaskedBodies = 8;

/// One body's flow (body_flow.cpp) as plain constants for the vectorised particle loop: spin strength,
/// velocity relative to the ambient flow, spin and displacement switches, centre, R_e^3 and R_e^3 / 2.
struct BodyFlowConstants {
    float sx0, sy0, sz0, ux0, uy0, uz0, spin, displace, cx, cy, cz, re3, half;
};

struct BodyScratch {
    std::vector<std::uint8_t> touching;   ///< Per vorton: inside the boundary band of the current body.
    std::vector<std::uint32_t> contacts;  ///< Touching vortons in id order.
    Vec3Array contactPoint;               ///< Closest surface point per contact.
    Vec3Array contactVelocity;            ///< Fluid velocity there (without the vorton's own field).
    float sheetShare = 1.0f;              ///< Fraction of its cross-section each contact sheds (<= 1).
    std::vector<std::uint32_t> direct;    ///< Contacts whose velocity needs direct summation.
    Vec3Array directPoint, directVelocity;
    std::vector<std::uint8_t> tracerTouching;   ///< Per tracer: inside or on the current body (sweep).
    std::vector<std::uint32_t> tracerContacts;  ///< Touching tracers in id order.
    std::vector<std::uint8_t> tracerMask;       ///< Per tracer: bit b = candidate of body b (b < 8).
    std::vector<std::uint32_t> movedTracers;    ///< Tracers the collisions moved so far this step.
    std::vector<std::uint32_t> candidates, chunkCounts;
    std::vector<BodyFlowConstants> flows;  ///< The bodies that induce a flow this step.
    std::vector<Vec3> flowCentre;          ///< Centres of the first kMaskedBodies bodies (contact candidates).
    std::vector<float> flowReach2;         ///< Their (bounding radius + clearance)^2.
    bool tracersFinite = false;  ///< Every tracer position and velocity the stage wrote so far is finite.
};

/// Linear response of the fluid's impulse on a body to the body's velocities X = (v, Omega):
/// (J, L) = c + A X (N s and N m s about the centre), accumulated over the vorton and tracer contacts.
/// The body stage solves (M - A) X = M X* + c for the end-of-step velocities (implicit coupling).
struct BodyLinearization {
    double A[6][6] = {};
    double c[6] = {};
};

}  // namespace vorton::detail
