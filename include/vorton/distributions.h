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
    /// Core accounting (Gaussian profile): the velocity kernel spreads each vorton over a ball of radius
    /// rho = max(kernelCore, vorton radius) (src/velocity/kernel.h), which adds (2/5) rho^2 to the core's
    /// second moment d^2. With accountCore the strengths follow exp(-d^2/delta_s^2), delta_s^2 = delta^2 -
    /// (2/5) rho^2 (at least (delta / 2)^2 and (1.5 hs)^2, hs the lattice spacing), on the same lattice, so
    /// the induced field has core delta.
    /// kernelCore: the mollified core length of the first step (Simulation::KernelCoreLength), >= 0.
    bool accountCore = false;
    float kernelCore = 0.0f;
};

/// Isolated Gaussian blob omega = w0 exp(-d^2/delta^2) (and optional temperature excess), lattice-sampled.
struct GaussianBlobDesc {
    Vec3 center{0, 0, 0};
    float radius = 0.5f;              ///< delta in m.
    Vec3 vorticity{0, 0, 0};          ///< Peak vorticity (1/s).
    float temperatureExcess = 0.0f;   ///< Peak excess over ambient (K).
    /// Peak relative density excess rho'/rho0 (dimensionless, > -1), same Gaussian profile. When non-zero
    /// it sets the temperature instead of temperatureExcess: rho = rho0 T0 / T (SPEC §6), so
    /// T = T0 / (1 + excess f). Positive = heavy (cold), negative = light (hot). Typical +-0.3.
    float densityExcess = 0.0f;
    int count = 4000;
};

/// A plane vortex sheet: a shear layer of thickness t across which the velocity jumps by `velocityJump`
/// (u above minus u below, tangential), so omega = n x dU / t inside it and Sum omega V = n x dU * area.
/// The layer is displaced along the normal by perturbation * sin(2 pi x / wavelength), x along dU, to seed
/// the Kelvin-Helmholtz roll-up. Vortons on a lattice: about `count` of them.
struct SheetDesc {
    Vec3 center{0, 0, 0};
    Vec3 normal{0, 0, 1};          ///< Non-zero; normalised internally.
    Vec3 velocityJump{1, 0, 0};    ///< dU in m/s; its normal component is removed; non-zero. Typical 1.
    float length = 2.0f;           ///< Extent along dU in m.
    float width = 2.0f;            ///< Extent along n x dU in m.
    float thickness = 0.1f;        ///< Layer thickness t in m. Typical length / 20.
    float perturbation = 0.0f;     ///< Amplitude of the normal displacement in m. Typical thickness.
    float wavelength = 1.0f;       ///< m, > 0. Typical length / 2.
    int count = 2000;
};

/// A straight vortex tube (column) of circulation Gamma along `axis`, core radius delta (Gaussian
/// omega ~ exp(-d^2/delta^2) cut at 2.5 delta, or uniform inside delta), normalised so that the discrete
/// circulation of every cross-section is Gamma exactly. The centre line can be displaced sideways by
/// perturbation * sin(2 pi s / wavelength) (s along the axis), with the vorticity along the displaced
/// centre line, to excite Kelvin waves.
struct TubeDesc {
    Vec3 center{0, 0, 0};
    Vec3 axis{0, 0, 1};        ///< Non-zero; normalised internally.
    float coreRadius = 0.2f;   ///< delta in m.
    float length = 4.0f;       ///< m.
    RingProfile profile = RingProfile::Gaussian;
    float circulation = 4.0f;  ///< Gamma in m^2/s.
    float perturbation = 0.0f; ///< m.
    float wavelength = 1.0f;   ///< m, > 0.
    int count = 2000;
    /// Core accounting, as for RingDesc.
    bool accountCore = false;
    float kernelCore = 0.0f;
};

/// Vortons with random vorticity in a box (the projectile scenes' seed slab).
struct NoiseBoxDesc {
    Vec3 min{-1, -1, -1}, max{1, 1, 1};
    int count = 1000;
    float magnitude = 1.0f;  ///< Max |omega component| (1/s).
    std::uint64_t seed = 1;
    /// Temperature of the box's fluid in K; 0 = ambient. Layers of boxes make a stratified fluid (with
    /// Settings::heat, rho = rho0 T0 / T). Typical 270..330.
    float temperature = 0.0f;
};

/// Each Make* validates its description (message names the field and value) and appends to *out.
Status MakeRing(const RingDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
Status MakeGaussianBlob(const GaussianBlobDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
Status MakeNoiseBox(const NoiseBoxDesc& d, std::vector<VortonDesc>* out);
Status MakeSheet(const SheetDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
Status MakeTube(const TubeDesc& d, float ambientTemperature, std::vector<VortonDesc>* out);
/// Tracers on a regular lattice filling [min, max] with about `count` points.
Status MakeTracerBox(Vec3 min, Vec3 max, int count, std::vector<Vec3>* out);

}  // namespace vorton
