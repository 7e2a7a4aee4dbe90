/* SPDX-License-Identifier: MIT */
/* The Vorton C API: a flat C interface over vorton::Simulation for engines that bind from C (Unity
 * P/Invoke, Godot GDExtension, Rust/Zig FFI). Link vorton::vorton_c (shared library libvorton_c).
 *
 * Conventions (docs/api.md, "C API"):
 *  - Every function that can fail returns a vorton_status (VORTON_OK = 0). On failure,
 *    vorton_last_error() gives a message naming the field (C spelling, e.g. "settings.viscosity = -1:
 *    must be finite and >= 0") or the argument and the bad value. No C++ exception ever crosses this
 *    boundary: everything is caught and turned into a status.
 *  - Types are fixed width; booleans are int32_t 0/1 (anything else is rejected, never clamped); vectors
 *    are float[3] (x, y, z), quaternions float[4] (w, x, y, z). Units: m, s, m/s, 1/s, K, kg.
 *  - Structs that have a *_default() initialiser carry struct_size: always start from the initialiser,
 *    then change fields; a struct_size mismatch (header and library of different versions) is an error.
 *  - Spans point into the simulation's own arrays (structure of arrays) and stay valid until the next
 *    mutating call on that simulation (step, add, remove, set, destroy).
 *  - One vorton_sim may be used by one thread at a time; different vorton_sim are independent. The library
 *    runs its parallel work in a TBB task arena it owns with settings.threads workers; results are
 *    bit-identical for any thread count.
 */
#ifndef VORTON_VORTON_C_H
#define VORTON_VORTON_C_H

#include <stddef.h>
#include <stdint.h>

#if defined(_WIN32)
#if defined(VORTON_C_BUILD)
#define VORTON_C_API __declspec(dllexport)
#else
#define VORTON_C_API __declspec(dllimport)
#endif
#else
#define VORTON_C_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/** Bumped whenever a struct layout or a function signature of this header changes. */
#define VORTON_C_ABI_VERSION 2

/* ---- Status ------------------------------------------------------------------------------------ */
typedef int32_t vorton_status;
enum {
    VORTON_OK = 0,
    VORTON_ERROR_INVALID_ARGUMENT = 1, /**< A field or argument has a bad value (message names it). */
    VORTON_ERROR_CAPACITY_REACHED = 2, /**< settings.max_vortons / max_tracers stopped an insertion. */
    VORTON_ERROR_NON_FINITE = 3,       /**< The state became non-finite (message names step and stage). */
    VORTON_ERROR_IO = 4,               /**< A file could not be read. */
    VORTON_ERROR_OUT_OF_MEMORY = 5,    /**< An allocation failed. */
    VORTON_ERROR_INTERNAL = 6          /**< Unexpected internal error (a bug: please report the message). */
};

/** Message of the last call on the calling thread that returned a status: "" after VORTON_OK. The
 * pointer stays valid until the next vorton_* call on this thread. Never NULL. */
VORTON_C_API const char* vorton_last_error(void);
/** Constant name of a status ("ok", "invalid-argument", ...). Never NULL. */
VORTON_C_API const char* vorton_status_name(vorton_status status);
/** Library version "major.minor.patch" and VORTON_C_ABI_VERSION of the library that is loaded. */
VORTON_C_API const char* vorton_version(void);
VORTON_C_API uint32_t vorton_abi_version(void);

/* ---- Settings (mirror of vorton::Settings, include/vorton/settings.h) ------------------------- */
enum { /* settings.velocity_method */
    VORTON_VELOCITY_DIRECT_VORTONS = 0, /**< O(N^2) sum at the vortons: the smooth accuracy baseline. */
    VORTON_VELOCITY_DIRECT_GRID = 1,    /**< O(N M) sum at grid points, interpolated. */
    VORTON_VELOCITY_TREE_GRID = 2,      /**< Treecode at grid points, interpolated (default). */
    VORTON_VELOCITY_TREE_VORTONS = 3,   /**< Treecode at the vortons. */
    VORTON_VELOCITY_POISSON = 4         /**< Multigrid vector Poisson solve, u = curl A. */
};
enum { VORTON_INTEGRATOR_EULER = 0, VORTON_INTEGRATOR_MIDPOINT = 1, VORTON_INTEGRATOR_VORTON_MIDPOINT = 2 };
enum { VORTON_SFS_SMAGORINSKY = 0, VORTON_SFS_WALE = 1, VORTON_SFS_VMS = 2 };
enum { VORTON_LEAF_SUPER = 0, VORTON_LEAF_ORIGINAL = 1 };
enum { VORTON_POISSON_TIGHT = 0, VORTON_POISSON_EXPANDED = 1, VORTON_POISSON_FREE_SPACE = 2 };
enum { VORTON_REGRID_NONE = 0, VORTON_REGRID_PIC = 1 };

typedef struct vorton_settings {
    uint32_t struct_size;           /**< sizeof(vorton_settings); set by vorton_settings_default. */
    /* Velocity from vorticity */
    int32_t velocity_method;        /**< VORTON_VELOCITY_*. Typical TREE_GRID. */
    float mollify;                  /**< Auto-mollification length L in grid cells; 0 = off. Typical 2. */
    float theta;                    /**< Treecode opening criterion (cell size / distance), [0, 2]. Typical 0.5. */
    int32_t leaf;                   /**< VORTON_LEAF_*. Typical SUPER. */
    int32_t poisson_boundary;       /**< VORTON_POISSON_*. Typical FREE_SPACE. */
    float poisson_tolerance;        /**< Multigrid relative residual target, (0, 1). Typical 1e-4. */
    int32_t poisson_max_cycles;     /**< V-cycles per solve, [1, 1000]. Typical 30. */
    int32_t regrid;                 /**< VORTON_REGRID_*. Typical NONE. */
    int32_t integrator;             /**< VORTON_INTEGRATOR_*. Typical VORTON_MIDPOINT (the default). */
    /* Fluid */
    float viscosity;                /**< Kinematic viscosity nu (m^2/s), >= 0; 0 disables PSE. Typical 0.01. */
    int32_t stretching;             /**< 0/1: vortex stretching and tilting. Typical 1. */
    float stretch_limit;            /**< Cap on |grad u| dt per step, >= 0; 0 = no cap. Typical 0.5. */
    float ambient_velocity[3];      /**< Uniform wind (m/s) added to u. */
    float gravity[3];               /**< g (m/s^2). Typical (0, 0, -10). */
    float ambient_density;          /**< rho0 (kg/m^3), > 0. Typical 1. */
    float ambient_temperature;      /**< T0 (K), > 0. Typical 300. */
    float tracer_volume;            /**< Fluid volume (m^3) per tracer for body impulses; 0 = automatic. */
    /* Heat, buoyancy, combustion (each off unless enabled) */
    int32_t heat;                   /**< 0/1: temperature channel and heat PSE. */
    float diffusivity;              /**< Thermal diffusivity kappa (m^2/s), >= 0. Typical 1e-4. */
    int32_t buoyancy;               /**< 0/1: baroclinic generation (needs heat). */
    float buoyancy_gain;            /**< Explicit gain on the baroclinic term. Typical 1. */
    int32_t combustion;             /**< 0/1: fuel/flame/smoke channels and heat release (needs heat). */
    float activation_temperature;   /**< T_a (K), > 0. Typical 301.5. */
    float combustion_rate;          /**< A_c (1/s), fuel -> flame, >= 0. Typical 2. */
    float smoke_temperature;        /**< T_s (K), > 0. Typical 2000. */
    float smoke_rate;               /**< A_s (1/s), flame -> smoke, >= 0. Typical 5. */
    float heat_of_combustion;       /**< G (J/kg per unit fuel fraction), >= 0. Typical 1e4. */
    float specific_heat;            /**< c_p (J/(kg K)), > 0. Typical 1000. */
    /* Stability: adaptive sub-stepping (off by default) */
    int32_t adaptive_substeps;      /**< 0/1: split a step when a limit below would be exceeded. */
    float substep_cfl;              /**< Grid cells a vorton may cross per sub-step. Typical 2. */
    float substep_gradient;         /**< Limit on |grad u| dt per sub-step. Typical 1. */
    int32_t max_substeps;           /**< Cap on sub-steps per step, [1, 1024]. Typical 16. */
    /* Execution */
    int32_t threads;                /**< Worker threads of the simulation's arena; 0 = all cores. Typical 2. */
    uint32_t max_vortons;           /**< Capacity; 0 = unlimited. */
    uint32_t max_tracers;           /**< Capacity; 0 = unlimited. */
    int32_t track_jerk;             /**< 0/1: keep 3 past positions per vorton to report jerk. Typical 1. */
    /* Long-run regularity (the defaults; all 0 with VORTON_INTEGRATOR_EULER: the classic pipeline) */
    int32_t remesh_interval;        /**< Remesh onto the M4' lattice every K steps, [0, 1e6]; 0 = off. Typical 5. */
    float remesh_spacing;           /**< Lattice spacing (m), >= 0; 0 = from the vorton volume. Typical 0. */
    float remesh_threshold;         /**< Drop nodes below this fraction of the typical node, [0, 0.1]. Typical 1e-2. */
    float remesh_drop_fraction;     /**< Drop the weakest tail summing to this fraction, [0, 0.1]. Typical 1e-2. */
    float remesh_growth;            /**< Growth cap g (x the first count), 0 or [1, 8]; 0 = off. Typical 2. */
    float remesh_filter;            /**< Lattice filter s in [0, 1]. Typical 0.5. */
    float smagorinsky;              /**< SFS eddy-viscosity constant at each remesh, [0, 1]; 0 = off. Typical 0.17. */
    int32_t sfs_model;              /**< VORTON_SFS_*. Typical SMAGORINSKY. */
    float relaxation;               /**< Pedrizzetti relaxation towards curl u per step, [0, 1]. Typical 0.3. */
} vorton_settings;

/** Fills *out with the library defaults (the same as vorton::Settings{}), struct_size included. */
VORTON_C_API void vorton_settings_default(vorton_settings* out);

/* ---- Creation and destruction -------------------------------------------------------------------- */
typedef struct vorton_sim vorton_sim; /**< Opaque simulation handle. */

/** Validates *settings and creates an empty simulation in *out_sim (NULL on error). */
VORTON_C_API vorton_status vorton_create(const vorton_settings* settings, vorton_sim** out_sim);
/** Destroys a simulation; NULL is ignored. Invalidates every span taken from it. */
VORTON_C_API void vorton_destroy(vorton_sim* sim);
/** Copies the settings in use (after a scene load: the scene's settings). */
VORTON_C_API vorton_status vorton_get_settings(const vorton_sim* sim, vorton_settings* out);

/* ---- Scene files (JSON, docs/scene-format.md) ---------------------------------------------------- */
typedef struct vorton_scene_options {
    uint32_t struct_size; /**< sizeof(vorton_scene_options); set by vorton_scene_options_default. */
    int32_t threads;      /**< -1 = the scene's value (default); else settings.threads (0 = all cores). */
    int64_t vorton_count; /**< 0 = the scene's counts (default); > 0 rescales the distributions to ~N. */
    int64_t tracer_count; /**< -1 = the scene's counts (default); >= 0 rescales (0 = no tracers). */
} vorton_scene_options;

typedef struct vorton_scene_info {
    float dt;       /**< The scene's time step (s). */
    int32_t steps;  /**< The scene's default run length (steps). */
    char name[64];  /**< The scene's name, NUL-terminated (truncated to 63 bytes). */
} vorton_scene_info;

VORTON_C_API void vorton_scene_options_default(vorton_scene_options* out);
/** Loads a scene file (a path: contains '/' or ends in ".json") or a built-in scene by name ("ring"; the
 * built-in directory can be overridden with the environment variable VORTON_SCENES) and creates the
 * simulation with its settings, particles and emitters/bodies. options may be NULL (defaults); out_info
 * may be NULL. */
VORTON_C_API vorton_status vorton_load_scene(const char* name_or_path, const vorton_scene_options* options,
                                             vorton_sim** out_sim, vorton_scene_info* out_info);

/* ---- Particles ----------------------------------------------------------------------------------- */
typedef struct vorton_vorton_desc {
    float position[3];  /**< m. */
    float vorticity[3]; /**< omega (1/s), not angular velocity; strength alpha = omega 4/3 pi r^3. */
    float radius;       /**< r (m), > 0. Typical lattice spacing * 0.62. */
    float temperature;  /**< K; 0 = ambient. Used only with settings.heat. */
    float fuel;         /**< Fuel mass fraction [0, 1]. Used only with settings.combustion. */
    float flame;        /**< Flame mass fraction [0, 1]; smoke = 1 - fuel - flame. */
} vorton_vorton_desc;

/** Zero position and vorticity, radius 0.1 m, ambient temperature, no fuel or flame. */
VORTON_C_API void vorton_vorton_desc_default(vorton_vorton_desc* out);
/** Adds `count` vortons (all or nothing); ids follow in order. */
VORTON_C_API vorton_status vorton_add_vortons(vorton_sim* sim, const vorton_vorton_desc* vortons, size_t count);
/** Adds `count` passive tracers at rest; xyz holds 3 * count floats (x0, y0, z0, x1, ...), m. */
VORTON_C_API vorton_status vorton_add_tracers(vorton_sim* sim, const float* xyz, size_t count);

/* ---- Stepping -------------------------------------------------------------------------------------- */
typedef struct vorton_step_result {
    int32_t substeps;         /**< Sub-steps taken (1 unless the engine sub-stepped). */
    int32_t capacity_reached; /**< 1 when an emitter was stopped by max_vortons / max_tracers (still OK). */
    int32_t remeshed;         /**< 1 when the vortons were remeshed: vorton indices name new particles. */
} vorton_step_result;

/** Advances by dt seconds (finite, > 0). out may be NULL. VORTON_ERROR_NON_FINITE names the step and the
 * stage that produced a non-finite value. */
VORTON_C_API vorton_status vorton_step(vorton_sim* sim, float dt, vorton_step_result* out);

/** Counters; 0 for a NULL sim. */
VORTON_C_API size_t vorton_vorton_count(const vorton_sim* sim);
VORTON_C_API size_t vorton_tracer_count(const vorton_sim* sim);
VORTON_C_API uint64_t vorton_step_index(const vorton_sim* sim); /**< Steps taken so far. */
VORTON_C_API double vorton_time(const vorton_sim* sim);         /**< Simulated time (s). */

/* ---- Read-only spans ----------------------------------------------------------------------------- */
typedef struct vorton_vec3_span {
    const float* x; /**< count values each (structure of arrays). NULL when count is 0. */
    const float* y;
    const float* z;
    size_t count;
} vorton_vec3_span;

typedef struct vorton_float_span {
    const float* data; /**< NULL when count is 0. */
    size_t count;
} vorton_float_span;

enum { /* vorton_get_vec3 `which` */
    VORTON_VORTON_POSITIONS = 0,  /**< m. */
    VORTON_VORTON_VORTICITY = 1,  /**< 1/s. */
    VORTON_VORTON_VELOCITIES = 2, /**< m/s, the velocity of the last step's advection. */
    VORTON_TRACER_POSITIONS = 3,  /**< m. */
    VORTON_TRACER_VELOCITIES = 4  /**< m/s. */
};
enum { /* vorton_get_floats `which`; a channel that does not exist gives an empty span */
    VORTON_VORTON_RADII = 0,        /**< m. */
    VORTON_VORTON_AGES = 1,         /**< s; empty until an emitter exists. */
    VORTON_TRACER_AGES = 2,         /**< s; empty until an emitter exists. */
    VORTON_TRACER_TEMPERATURE = 3,  /**< K; needs settings.heat. */
    VORTON_TRACER_FUEL = 4,         /**< Mass fraction; needs settings.combustion. */
    VORTON_TRACER_FLAME = 5,        /**< Mass fraction; needs settings.combustion. */
    VORTON_TRACER_SMOKE = 6         /**< Mass fraction; needs settings.combustion. */
};

VORTON_C_API vorton_status vorton_get_vec3(const vorton_sim* sim, int32_t which, vorton_vec3_span* out);
VORTON_C_API vorton_status vorton_get_floats(const vorton_sim* sim, int32_t which, vorton_float_span* out);
/** Copies a vec3 array interleaved (x0, y0, z0, x1, ...) into out_xyz (room for `capacity` vectors, i.e.
 * 3 * capacity floats), e.g. straight into a vertex buffer. *out_count receives the number of vectors
 * available; fewer than that are written when capacity is smaller (not an error). */
VORTON_C_API vorton_status vorton_copy_vec3_interleaved(const vorton_sim* sim, int32_t which, float* out_xyz,
                                                        size_t capacity, size_t* out_count);
/** Velocity (m/s) induced at `count` points (xyz interleaved, m) by the current vortons (direct sum). */
VORTON_C_API vorton_status vorton_sample_velocity(const vorton_sim* sim, const float* xyz, size_t count,
                                                  float* out_velocity_xyz);

/* ---- Rigid bodies (include/vorton/body.h) ---------------------------------------------------------- */
enum { VORTON_BODY_SPHERE = 0, VORTON_BODY_BOX = 1 };
enum {
    VORTON_BODY_DYNAMIC = 0,   /**< Integrated by the engine (gravity, buoyancy, fluid impulses). */
    VORTON_BODY_KINEMATIC = 1, /**< Driven by the host with vorton_set_body_state; impulses reported. */
    VORTON_BODY_FIXED = 2      /**< Never moves (may spin in place). */
};
typedef uint32_t vorton_body; /**< Body handle; 0 is invalid, ids are never reused. */

typedef struct vorton_body_desc {
    uint32_t struct_size;       /**< sizeof(vorton_body_desc); set by vorton_body_desc_default. */
    int32_t shape;              /**< VORTON_BODY_SPHERE or VORTON_BODY_BOX. */
    int32_t mode;               /**< VORTON_BODY_DYNAMIC / KINEMATIC / FIXED. */
    float position[3];          /**< Centre (m). */
    float orientation[4];       /**< Body-to-world unit quaternion (w, x, y, z). */
    float radius;               /**< Sphere radius (m), > 0. Typical 0.2. */
    float half_extents[3];      /**< Box half extents (m), each > 0. */
    float mass;                 /**< kg, > 0. Typical 0.02. */
    float velocity[3];          /**< m/s. */
    float angular_velocity[3];  /**< rad/s (true rotation rate). */
    float temperature;          /**< K; 0 = ambient. */
    float heat_capacity;        /**< J/K, >= 0; 0 = infinite (holds its temperature). */
    float conductivity;         /**< 1/s, >= 0; 0 = insulated. Typical 2. */
    float boundary_thickness;   /**< Vortons within this many radii of the surface are treated. Typical 1.2. */
    float boundary_gain;        /**< Fraction of the way to no-slip per step, [0, 1]. Typical 0.1. */
    float spin;                 /**< Weight of the body's solid-rotation vorticity, [0, 10]. Typical 0. */
} vorton_body_desc;

typedef struct vorton_body_state {
    float position[3];         /**< m. */
    float orientation[4];      /**< (w, x, y, z), normalised by vorton_set_body_state. */
    float velocity[3];         /**< m/s. */
    float angular_velocity[3]; /**< rad/s. */
    float temperature;         /**< K (> 0 for vorton_set_body_state). */
} vorton_body_state;

typedef struct vorton_body_impulse {
    float linear[3];               /**< Linear impulse (N s) the fluid gave the body during the last step. */
    float angular[3];              /**< Angular impulse about the centre (N m s). */
    float angular_from_vortons[3]; /**< The vorton boundary-condition part of `angular`. */
    double heat;                   /**< Heat (J) from the body into the fluid. */
    uint32_t vorton_contacts;      /**< Vortons treated by the boundary condition. */
    uint32_t tracer_contacts;      /**< Tracers projected to the surface. */
} vorton_body_impulse;

VORTON_C_API void vorton_body_desc_default(vorton_body_desc* out);
/** Adds a body; *out_body (may be NULL) receives its handle. */
VORTON_C_API vorton_status vorton_add_body(vorton_sim* sim, const vorton_body_desc* desc, vorton_body* out_body);
VORTON_C_API vorton_status vorton_remove_body(vorton_sim* sim, vorton_body body);
/** The host's per-step drive of a kinematic body (pose and velocities at the start of the next step). */
VORTON_C_API vorton_status vorton_set_body_state(vorton_sim* sim, vorton_body body, const vorton_body_state* state);
VORTON_C_API vorton_status vorton_get_body_state(const vorton_sim* sim, vorton_body body, vorton_body_state* out);
VORTON_C_API vorton_status vorton_get_body_impulse(const vorton_sim* sim, vorton_body body,
                                                   vorton_body_impulse* out);
VORTON_C_API size_t vorton_body_count(const vorton_sim* sim);

/* ---- Hash, diagnostics, profile ----------------------------------------------------------------- */
/** 64-bit FNV-1a hash of the whole state in id order: the same value as Simulation::StateHash() and the
 * demo's --hash for the same scene and steps, on any thread count. */
VORTON_C_API vorton_status vorton_state_hash(const vorton_sim* sim, uint64_t* out_hash);

typedef struct vorton_diagnostics {
    double total_vorticity[3]; /**< Sum alpha (m^3/s). */
    double linear_impulse[3];  /**< I = 1/2 Sum x cross alpha (m^4/s). */
    double angular_impulse[3]; /**< A = 1/3 Sum x cross (x cross alpha) (m^5/s). */
    double enstrophy;          /**< Sum |omega|^2 V (m^3/s^2). */
    double energy;             /**< Sum u . (x cross alpha) (m^5/s^2, rho = 1). */
    double max_speed;          /**< max |u| over vortons and tracers (m/s). */
    double centroid[3];        /**< |omega|-weighted vorton centroid (m). */
    double jerk_mean;          /**< Mean |jerk| over vortons (m/s^3), valid when jerk_valid. */
    double jerk_rms;           /**< RMS |jerk| (m/s^3). */
    int32_t jerk_valid;        /**< 1 once four positions exist. */
    int32_t has_heat;          /**< 1 when the temperature channel exists. */
    double total_heat;         /**< rho0 c_p Sum (T - T0) V (J). */
    double max_temperature;    /**< K. */
    int32_t has_fuel;          /**< 1 when the fuel/flame channels exist. */
    double fuel_mass;          /**< rho0 Sum Y_f V (kg). */
} vorton_diagnostics;

VORTON_C_API vorton_status vorton_get_diagnostics(const vorton_sim* sim, vorton_diagnostics* out);
/** Wall time (ms) of each phase of the last step: writes min(capacity, phases) values to out_ms and the
 * number of phases to *out_count (either pointer may be NULL when capacity is 0). */
VORTON_C_API vorton_status vorton_last_phase_times(const vorton_sim* sim, double* out_ms, int32_t capacity,
                                                   int32_t* out_count);
/** Name of phase i ("grid", "tree", "velocity", ...); "" when out of range. */
VORTON_C_API const char* vorton_phase_name(int32_t i);

#ifdef __cplusplus
}
#endif

#endif /* VORTON_VORTON_C_H */
