// SPDX-License-Identifier: MIT
// Shared helpers of the test suite: building standard simulations, comparing states bit for bit,
// running the CLI.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vorton/vorton.h"

namespace vorton::test {

/// Settings for a scene-free test of a stage: inviscid, no stretching unless asked, the classic pipeline (Euler,
/// none of the long-run devices: UseClassicDevices), the given method.
Settings BasicSettings(VelocityMethod method, int threads = 1);

/// A Gaussian ring R = 1, delta = 0.2, Gamma = 4 along +z through the origin with ~count vortons.
std::vector<VortonDesc> StandardRing(int count, float coreRadius = 0.2f, float circulation = 4.0f);

/// Creates a simulation or fails the current test.
std::unique_ptr<Simulation> MakeSim(const Settings& s, const std::vector<VortonDesc>& vortons,
                                    const std::vector<Vec3>& tracers = {});

/// True when every float of the state spans (positions, vorticity, radii, tracer positions/velocities)
/// is bit-identical; on failure *where names the first difference.
bool SameState(const Simulation& a, const Simulation& b, std::string* where);

/// Translation speed of a ring centred on the z axis moving along z: the circulation-weighted mean axial
/// velocity of its vortons, weights |alpha_p| / rho_p (circulation carried per vorton in a meridional
/// cross-section; with exact stretching it is conserved along trajectories, so this is the speed of the
/// vorticity centroid of a steadily translating ring). The |omega|-weighted centroid of a run without
/// stretching moves slower by Gamma/(8 pi R) for a uniform core (the swirl through the core correlates
/// with the missing stretching), so tests use this definition.
double RingSpeed(const Simulation& sim);

/// Result of running the demo executable.
struct CliResult {
    int exitCode = -1;
    std::string out, err;
};
/// Runs vorton-demo with the given argument string (shell-quoted by the caller).
CliResult RunCli(const std::string& args);
/// Last line of a multi-line string.
std::string LastLine(const std::string& s);

/// Prints "VALIDATION case=... expected=... measured=... error=... tolerance=..." for docs/validation.md.
void ReportValidation(const std::string& name, double expected, double measured, double tolerance);

}  // namespace vorton::test
