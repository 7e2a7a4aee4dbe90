// SPDX-License-Identifier: MIT
// Simulation settings: every field has a working default, units and a typical value.
// Validate() reports the first bad field by name and value; Simulation::Create calls it.
#pragma once

#include <cstdint>
#include <string>

#include "vorton/math.h"
#include "vorton/status.h"

namespace vorton {

/// How velocity is computed from vorticity (SPEC §3). Names match the CLI (`--velocity`).
enum class VelocityMethod {
    DirectVortons,  ///< "direct-vortons": O(N^2) sum at each vorton; the smooth accuracy baseline.
    DirectGrid,     ///< "direct-grid": O(N*M) sum at grid points, interpolated to particles.
    TreeGrid,       ///< "tree-grid": treecode at grid points, interpolated (reference default).
    TreeVortons,    ///< "tree-vortons": treecode evaluated at each vorton.
    Poisson,        ///< "poisson": multigrid solve of lap(A) = -omega, u = curl(A).
};

/// Time integrator for advection. Names match the CLI (`--integrator`).
enum class Integrator {
    Euler,     ///< "euler": x += u dt (the reference). One velocity evaluation per step.
    Midpoint,  ///< "midpoint": second order (explicit midpoint); two velocity evaluations per step.
    /// "vorton-midpoint": explicit midpoint for the vortons (the second evaluation at the vortons only, on a
    /// grid fitted to them), Euler for the tracers with the step's first field. The vortons' motion is
    /// second order for about the cost of Euler when tracers dominate; the tracers, which feed nothing
    /// back but the body impulses, stay first order.
    VortonMidpoint,
};

/// Treecode leaf layer content (`--leaf`).
enum class LeafMode {
    Super,     ///< "super": supervortons also in the finest layer (reference; fastest).
    Original,  ///< "original": the original vortons of a leaf cell (smooth, slower).
};

/// Boundary condition of the Poisson solver (`--poisson-bc`).
enum class PoissonBoundary {
    Tight,      ///< "tight": A = 0 on the tight box ("ring in a box").
    Expanded,   ///< "expanded": box grown by half its size per side, A = 0 there (the seed).
    FreeSpace,  ///< "free-space": Dirichlet A from the vortons (treecode), no box influence.
};

/// Particle-in-cell regrid of the sources for grid-evaluated methods (`--regrid`).
enum class Regrid {
    None,  ///< "none": sources are the vortons themselves.
    Pic,   ///< "pic": splat vorticity to the grid, one temporary source per grid point.
};

/// Subgrid-scale model of the remesh (src/particles/remesh_sfs.h).
enum class SfsModel {
    Smagorinsky,  ///< "smagorinsky": nu_t = (C h)^2 |S| (Smagorinsky 1963).
    Wale,         ///< "wale": nu_t = (C h)^2 OP_WALE (Nicoud & Ducros 1999): zero in pure shear and rotation.
    /// "vms": the Smagorinsky nu_t acting on the small scales only (variational multiscale, Hughes, Mazzei &
    /// Jansen 2000): the lattice-scale part of the field diffuses, a resolved core barely does.
    Vms,
};

/// Combustion constants (SPEC §6; premixed toy model, unlimited oxygen).
struct CombustionSettings {
    float activationTemperature = 301.5f;  ///< T_a in K (Arrhenius); typical 301.5.
    float combustionRate = 2.0f;           ///< A_c in 1/s, fuel -> flame; typical 2.
    float smokeTemperature = 2000.0f;      ///< T_s in K, flame -> smoke falls off above it; typical 2000.
    float smokeRate = 5.0f;                ///< A_s in 1/s, flame -> smoke; typical 5.
    float heatOfCombustion = 10000.0f;     ///< G in J/kg per unit fuel mass fraction; typical 1e4.
    float specificHeat = 1000.0f;          ///< c_p in J/(kg K); typical 1000 (air ~1005).
};

/// Settings of one simulation. Defaults reproduce the reference (SPEC §2) with the fixes applied.
/// A new field must also be added to the snapshot's settings check (src/core/snapshot.cpp, SettingsFields).
struct Settings {
    // --- Velocity from vorticity -----------------------------------------------------------------
    VelocityMethod velocityMethod = VelocityMethod::TreeGrid;  ///< Typical: TreeGrid (fast, smooth with mollify).
    /// Auto-mollification length scale L (dimensionless, in grid cells): each step vortons are spread to
    /// core radius max(L * cbrt(cell volume), r), circulation conserved. 0 disables ("off"). Typical 2.
    float mollify = 2.0f;
    /// Treecode opening criterion: a cell is used whole when (cell size / distance) < theta. 0 = exact.
    /// Typical 0.5 (about 1 % error); 1 is coarse, 0.2 is tight.
    float theta = 0.5f;
    LeafMode leaf = LeafMode::Super;                        ///< Treecode leaf content. Typical Super.
    PoissonBoundary poissonBoundary = PoissonBoundary::FreeSpace;  ///< Typical FreeSpace.
    float poissonTolerance = 1e-4f;  ///< Multigrid stops when |residual| / |rhs| < this. Typical 1e-4.
    int poissonMaxCycles = 30;       ///< Cap on V-cycles per solve. Typical 30.
    Regrid regrid = Regrid::None;    ///< PIC regrid of sources for grid methods. Typical None.
    Integrator integrator = Integrator::VortonMidpoint;  ///< Typical VortonMidpoint; Euler is the article's (UseClassicDevices).

    // --- Fluid -------------------------------------------------------------------------------------
    /// Kinematic viscosity nu in m^2/s for PSE diffusion of vorticity; 0 disables the stage. Typical 0.01.
    float viscosity = 0.01f;
    bool stretching = true;    ///< Vortex stretching and tilting, (grad u)^T omega. Typical true.
    /// Stability device for stretching: per step the relative change of |omega| is capped at
    /// stretchLimit (dimensionless, |grad u| dt); 0 disables the cap. Typical 0.5.
    float stretchLimit = 0.5f;
    Vec3 ambientVelocity{0.0f, 0.0f, 0.0f};  ///< Uniform wind / free stream in m/s added to u.
    Vec3 gravity{0.0f, 0.0f, -10.0f};        ///< Gravity g in m/s^2. Typical (0,0,-10).
    float ambientDensity = 1.0f;             ///< rho0 in kg/m^3. Typical 1.
    float ambientTemperature = 300.0f;       ///< T0 in K. Typical 300.
    /// Fluid volume (m^3) one tracer stands for; a tracer's mass is ambientDensity * tracerVolume, which
    /// sets how hard tracers push on bodies (SPEC §7). 0 = automatic: the volume of the box around the
    /// tracers at the first step with bodies, divided by their count. Typical: box volume / tracer count.
    float tracerVolume = 0.0f;

    // --- Heat, buoyancy, combustion (pay for what you use: each is off unless enabled) ----------------
    bool heat = false;         ///< Per-vorton temperature channel and heat PSE. Typical false.
    float diffusivity = 1e-4f; ///< Thermal diffusivity kappa in m^2/s. Typical 1e-4.
    bool buoyancy = false;     ///< Baroclinic generation (grad rho x g)/rho0. Needs heat or density.
    float buoyancyGain = 1.0f; ///< Explicit gain on the baroclinic term (the reference hard-coded 10). Typical 1.
    bool combustion = false;   ///< Fuel/flame/smoke channels and heat release (implies heat).
    CombustionSettings combustionConstants;

    // --- Long-run regularity (docs/robustness.md) ---------------------------------------------------
    /// Remesh the vortons every remeshInterval steps: strengths redistributed onto a lattice with the M4'
    /// kernel (src/particles/remesh.h), restoring the overlap and regularity that Lagrangian distortion
    /// destroys. 0 disables (UseClassicDevices: then most scenes turn non-finite within two minutes,
    /// docs/robustness.md). Typical 5.
    int remeshInterval = 5;
    /// Lattice spacing of the remesh in m; 0 = automatic: the spacing whose cell holds one vorton's volume,
    /// cbrt(mean 4/3 pi r^3). Typical 0.
    float remeshSpacing = 0.0f;
    /// Population control of the remesh: a lattice node is dropped when, in every channel (vorticity, heat,
    /// fuel, flame), its magnitude is below this fraction of the channel's magnitude-weighted mean
    /// magnitude (Sum m^2 / Sum m: the typical value of the nodes that carry the channel, insensitive to
    /// a spike and to a faint halo). In [0, 0.1]. Typical 1e-3.
    float remeshThreshold = 1e-2f;
    /// Population control of the remesh, second rule: in every channel the weakest nodes whose magnitudes
    /// sum to at most this fraction of the channel's total are dropped too (a halo of many faint nodes
    /// that each pass the threshold). In [0, 0.1]. Typical 1e-2.
    float remeshDropFraction = 1e-2f;
    /// Growth cap of the remesh: the vortons a remesh leaves are capped by a budget of remeshGrowth times
    /// the vortons the first remesh found (raised when emitters or AddVortons bring more, never by a remesh);
    /// beyond it the lattice coarsens (spacing x cbrt(kept / budget)), so a spreading flow keeps its cost
    /// and loses resolution instead (src/particles/remesh.h). 0 disables; else in [1, 8]. Typical 2.
    float remeshGrowth = 2.0f;
    /// Lattice filter of the remesh, s in [0, 1]: the lattice-scale (Nyquist) mode of the remeshed
    /// vorticity is multiplied by 1 - s per axis, a mode of wavenumber k by 1 - s sin^4(k h / 2)
    /// (src/particles/remesh.h). 0 disables. Typical 0.5.
    float remeshFilter = 0.5f;
    /// Smagorinsky constant C_s of the subgrid-scale eddy viscosity nu_t = (C_s h)^2 |S| applied to the
    /// vorticity at each remesh (src/particles/remesh_sfs.h; needs remeshing). 0 disables. Typical 0.17.
    float smagorinsky = 0.17f;
    /// Which eddy viscosity the SFS model uses; smagorinsky is its constant C (C_s = 0.17 for Smagorinsky,
    /// C_w = 0.5 for WALE, the Smagorinsky constant for VMS). Typical Smagorinsky.
    SfsModel sfsModel = SfsModel::Smagorinsky;
    /// Pedrizzetti relaxation of the vorticity's direction towards the curl of the velocity field, per step,
    /// magnitude kept (src/physics/relaxation.h; needs a method with node velocities, not direct-vortons).
    /// In [0, 1]; 0 disables. Typical 0.3.
    float relaxation = 0.3f;

    // --- Stability: adaptive sub-stepping (docs/robustness.md) ---------------------------------------
    /// Splits a step into n equal sub-steps when the step would exceed a limit below: n is the smallest
    /// count with max|u - ambientVelocity| (dt/n) / h <= substepCfl and max|grad u| (dt/n) <= substepGradient,
    /// capped at maxSubsteps (h = smallest grid cell edge; u and grad u from the step's first velocity
    /// evaluation, so the decision depends only on the state). Off in the library, on in vorton-demo.
    bool adaptiveSubsteps = false;
    /// CFL limit: grid cells a vorton (or a body surface) may cross per sub-step. Typical 2 (the reference
    /// scenes at dt = 1/30 stay un-split: ring 1.35, leapfrog 1.6; a ball at 9 m/s splits into 4).
    float substepCfl = 2.0f;
    /// Gradient limit on |grad u| dt (dimensionless, Frobenius norm of the velocity Jacobian). Typical 1:
    /// the explicit stretching update omega (1 + lambda dt) stays monotone for every eigenvalue lambda.
    float substepGradient = 1.0f;
    /// Cap on sub-steps per step, in [1, 1024]; beyond it the step runs with maxSubsteps. Typical 16.
    int maxSubsteps = 16;

    // --- Execution ---------------------------------------------------------------------------------
    /// Worker threads of the arena the simulation owns; 0 = hardware concurrency. Ignored when the host
    /// passes its own task_arena. Results are bit-identical for any value. Typical 2.
    int threads = 0;
    /// Capacity in vortons, <= 2^30; 0 = unlimited (arrays may grow). A fixed capacity is reserved by
    /// Create, so the particle arrays (and the spans over them) never move; AddVortons beyond it returns
    /// CapacityReached and emitters stop (StepStatus::capacityReached). Typical 0 or 16384.
    std::uint32_t maxVortons = 0;
    std::uint32_t maxTracers = 0;  ///< Capacity in tracers, <= 2^30, as maxVortons. Typical 0 or 262144.
    bool trackJerk = true;         ///< Keep 3 past positions per vorton to report jerk (SPEC §8).
};

/// Checks every field; returns InvalidArgument naming the first bad field and its value.
Status Validate(const Settings& settings);

/// The long-run configuration, which the defaults are (docs/robustness.md, "Long runs"): integrator
/// VortonMidpoint, remeshInterval 5 with remeshGrowth 2, relaxation 0.3 and smagorinsky 0.17; other fields
/// unchanged. With it every built-in scene runs 18 000 steps (10 minutes at 1/30 s) without a non-finite
/// value. It is dissipative at the lattice scale (a remeshed ring moves 8 % slower than Saffman's formula
/// over 3 s) and on the reference load it costs about 2x the classic pipeline (steady state: the remeshed
/// population doubles). The relaxation needs node
/// velocities: direct-vortons without tracers runs without it.
void UseLongRunDevices(Settings* settings);

/// The classic pipeline of the seed article, without the long-run devices: integrator Euler, no remeshing
/// (remeshInterval 0, remeshGrowth 0), no SFS model (smagorinsky 0), no relaxation; other fields unchanged.
/// Cheaper and smooth over seconds, but most built-in scenes turn non-finite within two minutes of
/// simulated time and a ring moves a quarter slower than Saffman's formula (docs/robustness.md).
void UseClassicDevices(Settings* settings);

/// Names used by the CLI and scene files; Parse* return false for an unknown name.
const char* ToString(VelocityMethod m);
const char* ToString(Integrator m);
const char* ToString(LeafMode m);
const char* ToString(PoissonBoundary m);
const char* ToString(Regrid m);
const char* ToString(SfsModel m);
bool Parse(const std::string& name, VelocityMethod* out);
bool Parse(const std::string& name, Integrator* out);
bool Parse(const std::string& name, LeafMode* out);
bool Parse(const std::string& name, PoissonBoundary* out);
bool Parse(const std::string& name, Regrid* out);
bool Parse(const std::string& name, SfsModel* out);

}  // namespace vorton
