// SPDX-License-Identifier: MIT
// Initial particle distributions (scene building blocks), usable from the API and from scene files.
#pragma once

#include <cstdint>
#include <vector>

#include "vorton/math.h"
#include "vorton/simulation.h"
#include "vorton/status.h"

namespace vorton {

enum class RingProfile { Gaussian, Uniform };

/// A vortex ring: vortons on a cubic lattice inside the torus tube, vorticity along the ring tangent,
/// normalised so that the discrete circulation equals `circulation` exactly.
struct RingDesc {
    Vec3 center{0, 0, 0};     ///< m.
    Vec3 axis{0, 0, 1};       ///< Direction of travel (normalised internally).
    float radius = 1.0f;      ///< Ring radius R in m. Typical 1.
    float coreRadius = 0.2f;  ///< Core radius delta in m (Gaussian: omega ~ exp(-d^2/delta^2)). Typical R/5.
    RingProfile profile = RingProfile::Gaussian;
    float circulation = 4.0f;  ///< Gamma in m^2/s. Typical 1..10.
    int count = 4000;          ///< Approximate number of vortons (> 0).
};

/// Isolated Gaussian blob omega = w0 exp(-d^2/delta^2) (and optional temperature excess), lattice-sampled.
struct GaussianBlobDesc {
    Vec3 center{0, 0, 0};
    float radius = 0.5f;              ///< delta in m.
    Vec3 vorticity{0, 0, 0};          ///< Peak vorticity (1/s).
    float temperatureExcess = 0.0f;   ///< Peak excess over ambient (K).
    int count = 4000;
};

/// Vortons with random vorticity in a box (the projectile scenes' seed slab).
struct NoiseBoxDesc {
    Vec3 min{-1, -1, -1}, max{1, 1, 1};
    int count = 1000;
    float magnitude = 1.0f;  ///< Max |omega component| (1/s).
    std::uint64_t seed = 1;
};

/// Each Make* validates its description (message names the field and value) and appends to *out.
Status MakeRing(const RingDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
Status MakeGaussianBlob(const GaussianBlobDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
Status MakeNoiseBox(const NoiseBoxDesc& d, std::vector<VortonDesc>* out);
/// Tracers on a regular lattice filling [min, max] with about `count` points.
Status MakeTracerBox(Vec3 min, Vec3 max, int count, std::vector<Vec3>* out);

}  // namespace vorton
