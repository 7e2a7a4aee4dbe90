/* SPDX-License-Identifier: MIT */
/* Test of the C API (include/vorton/vorton_c.h), written in C11 and compiled as C: what a C binding
 * (Unity P/Invoke, Godot GDExtension) sees. Checks: defaults, bad input returns an error string naming
 * the field, the ring scene loads, steps and gives the same state hash on 1 and 2 threads and the same
 * hash as the C++ API (vorton-demo --hash, which runs io::CreateSimulation + Simulation::Step), spans,
 * the analytic far field of one vorton, a host-driven kinematic body, diagnostics and the phase profile.
 * Prints one line per failed check and "N passed, N failed" at the end. */
#define _POSIX_C_SOURCE 200809L /* popen */

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vorton/vorton_c.h"

static int g_passed = 0;
static int g_failed = 0;

#define CHECK(cond, ...)                                                  \
    do {                                                                  \
        if (cond) {                                                       \
            ++g_passed;                                                   \
        } else {                                                          \
            ++g_failed;                                                   \
            printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);        \
            printf(__VA_ARGS__);                                          \
            printf("\n");                                                 \
        }                                                                 \
    } while (0)

/* The status is `expected` and the error string contains `needle` (the field name). */
static void ExpectError(vorton_status got, vorton_status expected, const char* needle, const char* what) {
    const char* e = vorton_last_error();
    CHECK(got == expected, "%s: status %s, expected %s (message \"%s\")", what, vorton_status_name(got),
          vorton_status_name(expected), e);
    CHECK(e != NULL && strstr(e, needle) != NULL, "%s: message \"%s\" does not name \"%s\"", what, e, needle);
}

static void TestDefaults(void) {
    vorton_settings s;
    vorton_settings_default(&s);
    CHECK(s.struct_size == sizeof(vorton_settings), "struct_size %u", (unsigned)s.struct_size);
    /* The documented defaults of vorton::Settings (settings.h). */
    CHECK(s.velocity_method == VORTON_VELOCITY_TREE_GRID, "velocity_method %d", (int)s.velocity_method);
    CHECK(s.viscosity == 0.01f && s.mollify == 2.0f && s.gravity[2] == -10.0f, "nu %g L %g g %g",
          (double)s.viscosity, (double)s.mollify, (double)s.gravity[2]);
    CHECK(s.stretching == 1 && s.heat == 0 && s.track_jerk == 1, "booleans %d %d %d", (int)s.stretching,
          (int)s.heat, (int)s.track_jerk);
    /* The long-run configuration (vorton::UseLongRunDevices) is the default. */
    CHECK(s.integrator == VORTON_INTEGRATOR_VORTON_MIDPOINT && s.remesh_interval == 5 && s.remesh_growth == 2.0f &&
              s.smagorinsky == 0.17f && s.relaxation == 0.3f && s.sfs_model == VORTON_SFS_SMAGORINSKY,
          "long-run defaults %d %d %g %g %g %d", (int)s.integrator, (int)s.remesh_interval, (double)s.remesh_growth,
          (double)s.smagorinsky, (double)s.relaxation, (int)s.sfs_model);
    CHECK(vorton_abi_version() == VORTON_C_ABI_VERSION, "abi %u", (unsigned)vorton_abi_version());
    CHECK(strlen(vorton_version()) > 0, "empty version");
    CHECK(strcmp(vorton_status_name(VORTON_OK), "ok") == 0, "status name %s", vorton_status_name(VORTON_OK));
}

static void TestBadSettings(void) {
    vorton_settings s;
    vorton_sim* sim = (vorton_sim*)&s; /* must be reset to NULL on failure */
    vorton_settings_default(&s);
    s.viscosity = -1.0f;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.viscosity = -1", "viscosity");
    CHECK(sim == NULL, "out_sim not reset on failure");

    /* C++ names (stretchLimit, combustionConstants.smokeRate) come back in C spelling. */
    vorton_settings_default(&s);
    s.stretch_limit = -2.0f;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.stretch_limit", "stretch_limit");
    vorton_settings_default(&s);
    s.smoke_rate = -1.0f;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.smoke_rate", "smoke_rate");
    vorton_settings_default(&s);
    s.remesh_interval = -1;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.remesh_interval = -1",
                "remesh_interval");
    vorton_settings_default(&s);
    s.sfs_model = 7;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.sfs_model = 7", "sfs_model");
    vorton_settings_default(&s);
    s.velocity_method = 9;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.velocity_method = 9",
                "velocity_method");
    vorton_settings_default(&s);
    s.heat = 2; /* booleans are 0/1, never clamped */
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.heat = 2", "heat");
    vorton_settings_default(&s);
    s.ambient_velocity[1] = NAN;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.ambient_velocity[1]",
                "ambient_velocity");
    vorton_settings_default(&s);
    s.struct_size = 12;
    ExpectError(vorton_create(&s, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings.struct_size = 12", "struct_size");
    ExpectError(vorton_create(NULL, &sim), VORTON_ERROR_INVALID_ARGUMENT, "settings is NULL", "NULL settings");
    ExpectError(vorton_create(&s, NULL), VORTON_ERROR_INVALID_ARGUMENT, "out_sim is NULL", "NULL out_sim");
    ExpectError(vorton_step(NULL, 0.1f, NULL), VORTON_ERROR_INVALID_ARGUMENT, "sim is NULL", "NULL sim");
    CHECK(vorton_vorton_count(NULL) == 0, "count of NULL sim");
    vorton_destroy(NULL); /* ignored */
}

static void TestBadScene(void) {
    vorton_sim* sim = NULL;
    vorton_scene_options o;
    ExpectError(vorton_load_scene("/nonexistent/dir/scene.json", NULL, &sim, NULL), VORTON_ERROR_IO,
                "/nonexistent/dir/scene.json", "missing file");
    CHECK(sim == NULL, "sim set on failure");
    ExpectError(vorton_load_scene("no-such-scene", NULL, &sim, NULL), VORTON_ERROR_INVALID_ARGUMENT,
                "name_or_path = no-such-scene", "unknown built-in");
    vorton_scene_options_default(&o);
    o.threads = -5;
    ExpectError(vorton_load_scene("ring", &o, &sim, NULL), VORTON_ERROR_INVALID_ARGUMENT, "options.threads = -5",
                "threads");
    vorton_scene_options_default(&o);
    o.struct_size = 4;
    ExpectError(vorton_load_scene("ring", &o, &sim, NULL), VORTON_ERROR_INVALID_ARGUMENT, "options.struct_size",
                "options struct_size");
}

/* Loads the ring scene (by path), steps `steps` times on `threads` threads, returns the hash. */
static uint64_t RunRing(int threads, int steps, vorton_scene_info* info, double* centroid_z) {
    vorton_scene_options o;
    vorton_sim* sim = NULL;
    uint64_t h = 0;
    uint64_t h0 = 0;
    int k;
    vorton_scene_options_default(&o);
    o.threads = threads;
    vorton_status st = vorton_load_scene(VORTON_TEST_SCENE_DIR "/ring.json", &o, &sim, info);
    CHECK(st == VORTON_OK && sim != NULL, "load ring: %s", vorton_last_error());
    if (!sim) return 0;
    CHECK(vorton_state_hash(sim, &h0) == VORTON_OK, "hash: %s", vorton_last_error());
    for (k = 0; k < steps; ++k) {
        vorton_step_result r;
        st = vorton_step(sim, info->dt, &r);
        if (st != VORTON_OK) break;
    }
    CHECK(st == VORTON_OK, "step %d: %s", k + 1, vorton_last_error());
    CHECK(vorton_step_index(sim) == (uint64_t)steps, "step index %" PRIu64, vorton_step_index(sim));
    CHECK(vorton_state_hash(sim, &h) == VORTON_OK, "hash: %s", vorton_last_error());
    CHECK(h != h0, "the state did not change in %d steps", steps);
    {
        vorton_diagnostics d;
        CHECK(vorton_get_diagnostics(sim, &d) == VORTON_OK, "diagnostics: %s", vorton_last_error());
        *centroid_z = d.centroid[2];
    }
    vorton_destroy(sim);
    return h;
}

/* The C++ API's hash of the same run: vorton-demo loads the scene with io::LoadScene and steps it with
 * Simulation::Step. Returns 0 when the demo is not built (then the check is skipped, and said so). */
static uint64_t DemoHash(int steps) {
    char cmd[1024];
    char line[256];
    uint64_t h = 0;
    FILE* p;
    if (strlen(VORTON_DEMO_EXE) == 0) return 0;
    snprintf(cmd, sizeof cmd, "\"%s\" --scene ring --steps %d --hash --no-render --quiet", VORTON_DEMO_EXE, steps);
    p = popen(cmd, "r");
    if (!p) return 0;
    while (fgets(line, sizeof line, p)) {
        unsigned long long v;
        if (sscanf(line, "state-hash: %llx", &v) == 1) h = (uint64_t)v;
    }
    pclose(p);
    return h;
}

static void TestRingScene(void) {
    /* 10 steps of the 4000-vorton ring: long enough that every stage has run on a moving state. */
    const int steps = 10;
    vorton_scene_info info;
    double z1 = 0, z2 = 0;
    const uint64_t h1 = RunRing(1, steps, &info, &z1);
    const uint64_t h2 = RunRing(2, steps, &info, &z2);
    uint64_t hd;
    CHECK(strcmp(info.name, "ring") == 0 && info.dt > 0 && info.steps > 0, "scene info %s %g %d", info.name,
          (double)info.dt, (int)info.steps);
    /* Determinism contract: bit-identical for any thread count. */
    CHECK(h1 == h2 && h1 != 0, "1 thread %016" PRIx64 " vs 2 threads %016" PRIx64, h1, h2);
    hd = DemoHash(steps);
    if (hd == 0) {
        printf("note: vorton-demo not built; C++ reference hash not compared\n");
    } else {
        CHECK(hd == h1, "C API %016" PRIx64 " vs C++ API (vorton-demo) %016" PRIx64, h1, hd);
    }
    {
        /* The ring travels along +z at U = Gamma/(4 pi R) [ln(8R/delta) - 0.558] = 4/(4 pi) (ln 40 - 0.558)
         * = 0.997 m/s (SPEC §9, Gaussian core; ring.json: Gamma 4, R 1, delta 0.2). The band [0.5, 1.5] U
         * is deliberately loose (the solver's accuracy is tested elsewhere): it catches a C layer that does
         * not step, steps with the wrong dt or reads the wrong array. */
        const double u = 4.0 / (4.0 * 3.14159265358979) * (log(8.0 / 0.2) - 0.558);
        const double expect = u * steps * (double)info.dt;
        CHECK(z1 > 0.5 * expect && z1 < 1.5 * expect, "centroid z %g after %d steps, expected ~%g", z1, steps, expect);
    }
    printf("ring: %d steps, state-hash %016" PRIx64 " (1 and 2 threads%s)\n", steps, h1,
           hd ? ", = vorton-demo --hash" : "");
}

static void TestManualSimulation(void) {
    vorton_settings s;
    vorton_sim* sim = NULL;
    vorton_vorton_desc v;
    vorton_vec3_span pos;
    vorton_float_span radii;
    float tracers[6] = {1.0f, 0.0f, 0.0f, 0.0f, 2.0f, 0.0f};
    float xyz[6] = {0};
    size_t n = 0;
    vorton_settings_default(&s);
    s.velocity_method = VORTON_VELOCITY_DIRECT_VORTONS;
    s.viscosity = 0.0f;
    s.threads = 2;
    CHECK(vorton_create(&s, &sim) == VORTON_OK && sim, "create: %s", vorton_last_error());
    if (!sim) return;
    CHECK(strcmp(vorton_last_error(), "") == 0, "error string not cleared: %s", vorton_last_error());

    vorton_vorton_desc_default(&v);
    v.vorticity[2] = 1.0f;
    v.radius = 0.1f;
    CHECK(vorton_add_vortons(sim, &v, 1) == VORTON_OK, "add vorton: %s", vorton_last_error());
    v.radius = -1.0f;
    ExpectError(vorton_add_vortons(sim, &v, 1), VORTON_ERROR_INVALID_ARGUMENT, "vortons[0].radius = -1", "radius");
    CHECK(vorton_add_tracers(sim, tracers, 2) == VORTON_OK, "add tracers: %s", vorton_last_error());
    CHECK(vorton_vorton_count(sim) == 1 && vorton_tracer_count(sim) == 2, "counts %zu %zu", vorton_vorton_count(sim),
          vorton_tracer_count(sim));

    {
        /* Far field of one vorton, |s| = 1 m outside the core: u = (V/4pi) omega x s / |s|^3 with
         * V = 4/3 pi r^3, i.e. omega r^3 / 3 = 1e-3/3 m/s along +y at s = (1, 0, 0) (SPEC §3). */
        const float p[3] = {1.0f, 0.0f, 0.0f};
        float u[3] = {0};
        CHECK(vorton_sample_velocity(sim, p, 1, u) == VORTON_OK, "sample: %s", vorton_last_error());
        CHECK(fabs(u[1] - 1e-3 / 3) < 1e-6 && fabs(u[0]) < 1e-9 && fabs(u[2]) < 1e-9, "u = (%g, %g, %g)",
              (double)u[0], (double)u[1], (double)u[2]);
    }
    CHECK(vorton_step(sim, 0.1f, NULL) == VORTON_OK, "step: %s", vorton_last_error());
    ExpectError(vorton_step(sim, 0.0f, NULL), VORTON_ERROR_INVALID_ARGUMENT, "dt = 0", "dt");
    ExpectError(vorton_step(sim, NAN, NULL), VORTON_ERROR_INVALID_ARGUMENT, "dt", "dt NaN");

    /* A single vorton induces no velocity at its own centre (SPEC §9: it stays put, to round-off). */
    CHECK(vorton_get_vec3(sim, VORTON_VORTON_POSITIONS, &pos) == VORTON_OK && pos.count == 1, "span: %s",
          vorton_last_error());
    if (pos.count == 1)
        CHECK(fabs(pos.x[0]) < 1e-6 && fabs(pos.y[0]) < 1e-6 && fabs(pos.z[0]) < 1e-6, "vorton moved to (%g, %g, %g)",
              (double)pos.x[0], (double)pos.y[0], (double)pos.z[0]);
    CHECK(vorton_get_floats(sim, VORTON_VORTON_RADII, &radii) == VORTON_OK && radii.count == 1 &&
              radii.data[0] == 0.1f, "radii: %s", vorton_last_error());
    CHECK(vorton_get_floats(sim, VORTON_TRACER_TEMPERATURE, &radii) == VORTON_OK && radii.count == 0 &&
              radii.data == NULL, "temperature span without heat has %zu values", radii.count);
    ExpectError(vorton_get_vec3(sim, 99, &pos), VORTON_ERROR_INVALID_ARGUMENT, "which = 99", "which");

    /* Euler advection, x += u dt: the tracer at (1, 0, 0) moved by exactly the reported tracer velocity
     * times dt (to float round-off), and along +y like the analytic field omega x s (tracers sample the
     * velocity grid, so the value itself is the grid's, not the far-field formula's). */
    CHECK(vorton_copy_vec3_interleaved(sim, VORTON_TRACER_POSITIONS, xyz, 2, &n) == VORTON_OK && n == 2,
          "copy: %s", vorton_last_error());
    {
        vorton_vec3_span vel;
        CHECK(vorton_get_vec3(sim, VORTON_TRACER_VELOCITIES, &vel) == VORTON_OK && vel.count == 2, "velocities: %s",
              vorton_last_error());
        if (vel.count == 2)
            CHECK(vel.y[0] > 0.0f && fabs(xyz[1] - 0.1f * vel.y[0]) <= 1e-6 * fabs(0.1f * vel.y[0]) &&
                      xyz[0] == 1.0f + 0.1f * vel.x[0],
                  "tracer 0 at (%g, %g, %g), velocity (%g, %g, %g)", (double)xyz[0], (double)xyz[1], (double)xyz[2],
                  (double)vel.x[0], (double)vel.y[0], (double)vel.z[0]);
    }
    CHECK(vorton_copy_vec3_interleaved(sim, VORTON_TRACER_POSITIONS, xyz, 1, &n) == VORTON_OK && n == 2,
          "short copy reports %zu", n);

    {
        int32_t count = 0;
        double ms[32];
        CHECK(vorton_last_phase_times(sim, ms, 32, &count) == VORTON_OK && count > 0 && count <= 32, "phases %d",
              (int)count);
        CHECK(strlen(vorton_phase_name(0)) > 0 && strcmp(vorton_phase_name(-1), "") == 0, "phase names");
    }
    {
        vorton_settings back;
        CHECK(vorton_get_settings(sim, &back) == VORTON_OK && back.velocity_method == VORTON_VELOCITY_DIRECT_VORTONS &&
                  back.threads == 2, "settings round trip");
    }
    vorton_destroy(sim);

    /* Capacity: all or nothing, reported as CAPACITY_REACHED naming the C field. */
    vorton_settings_default(&s);
    s.max_vortons = 1;
    CHECK(vorton_create(&s, &sim) == VORTON_OK, "create: %s", vorton_last_error());
    if (sim) {
        vorton_vorton_desc two[2];
        vorton_vorton_desc_default(&two[0]);
        vorton_vorton_desc_default(&two[1]);
        ExpectError(vorton_add_vortons(sim, two, 2), VORTON_ERROR_CAPACITY_REACHED, "settings.max_vortons",
                    "capacity");
        CHECK(vorton_vorton_count(sim) == 0, "partial insert");
        vorton_destroy(sim);
    }
}

static void TestKinematicBody(void) {
    vorton_settings s;
    vorton_sim* sim = NULL;
    vorton_body_desc d;
    vorton_body body = 0;
    vorton_body_state state;
    vorton_body_impulse imp;
    float tracers[3 * 64];
    int i;
    vorton_settings_default(&s);
    s.velocity_method = VORTON_VELOCITY_DIRECT_VORTONS;
    CHECK(vorton_create(&s, &sim) == VORTON_OK, "create: %s", vorton_last_error());
    if (!sim) return;
    for (i = 0; i < 64; ++i) { /* a 4x4x4 lattice of tracers around the origin */
        tracers[3 * i] = -0.3f + 0.2f * (float)(i % 4);
        tracers[3 * i + 1] = -0.3f + 0.2f * (float)((i / 4) % 4);
        tracers[3 * i + 2] = -0.3f + 0.2f * (float)(i / 16);
    }
    CHECK(vorton_add_tracers(sim, tracers, 64) == VORTON_OK, "tracers: %s", vorton_last_error());

    vorton_body_desc_default(&d);
    d.radius = -1.0f;
    ExpectError(vorton_add_body(sim, &d, &body), VORTON_ERROR_INVALID_ARGUMENT, "body.radius = -1", "body radius");
    vorton_body_desc_default(&d);
    d.mode = 7;
    ExpectError(vorton_add_body(sim, &d, &body), VORTON_ERROR_INVALID_ARGUMENT, "body.mode = 7", "body mode");
    vorton_body_desc_default(&d);
    d.mode = VORTON_BODY_KINEMATIC;
    d.radius = 0.25f;
    d.position[0] = -1.0f;
    CHECK(vorton_add_body(sim, &d, &body) == VORTON_OK && body != 0, "add body: %s", vorton_last_error());
    CHECK(vorton_body_count(sim) == 1, "body count %zu", vorton_body_count(sim));

    /* The host drives the body across the tracers at 1 m/s along +x, 20 steps of 0.05 s. */
    unsigned totalContacts = 0;
    double totalImpulseX = 0.0;
    for (i = 0; i < 20; ++i) {
        CHECK(vorton_get_body_state(sim, body, &state) == VORTON_OK, "get state: %s", vorton_last_error());
        state.position[0] = -1.0f + 0.05f * (float)i;
        state.velocity[0] = 1.0f;
        CHECK(vorton_set_body_state(sim, body, &state) == VORTON_OK, "set state: %s", vorton_last_error());
        CHECK(vorton_step(sim, 0.05f, NULL) == VORTON_OK, "step: %s", vorton_last_error());
        CHECK(vorton_get_body_impulse(sim, body, &imp) == VORTON_OK, "impulse: %s", vorton_last_error());
        totalContacts += imp.tracer_contacts;
        totalImpulseX += imp.linear[0];
    }
    /* A kinematic body moves by the host's velocity * dt during the step and nothing else. */
    CHECK(vorton_get_body_state(sim, body, &state) == VORTON_OK, "get state: %s", vorton_last_error());
    CHECK(fabs(state.position[0] - (-1.0f + 0.05f * 19 + 0.05f)) < 1e-5 && state.velocity[0] == 1.0f,
          "body at x = %g, v = %g", (double)state.position[0], (double)state.velocity[0]);
    CHECK(vorton_get_body_impulse(sim, body, &imp) == VORTON_OK, "impulse: %s", vorton_last_error());
    /* The sphere (R 0.25) sweeps through the tracer lattice in fluid without vorticity: its displacement
     * (potential) flow moves the tracers aside, so by d'Alembert it feels no drag. The impulse read back
     * through C must be finite and ~0 (measured exactly 0; 1e-3 N s is far below the 0.05 N s a single
     * tracer-volume of fluid stopped at 1 m/s would give). */
    CHECK(totalImpulseX == totalImpulseX && fabs(totalImpulseX) < 1e-3, "contacts %u, impulse x %g", totalContacts,
          totalImpulseX);
    state.temperature = 0.0f;
    ExpectError(vorton_set_body_state(sim, body, &state), VORTON_ERROR_INVALID_ARGUMENT, "body.temperature",
                "body temperature");
    CHECK(vorton_remove_body(sim, body) == VORTON_OK && vorton_body_count(sim) == 0, "remove: %s", vorton_last_error());
    ExpectError(vorton_remove_body(sim, body), VORTON_ERROR_INVALID_ARGUMENT, "unknown body", "removed body");
    vorton_destroy(sim);
}

int main(void) {
    TestDefaults();
    TestBadSettings();
    TestBadScene();
    TestRingScene();
    TestManualSimulation();
    TestKinematicBody();
    printf("%d passed, %d failed\n", g_passed, g_failed);
    return g_failed == 0 ? 0 : 1;
}
