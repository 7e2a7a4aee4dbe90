/* SPDX-License-Identifier: MIT */
/* The same through the installed C API (libvorton_c): a C11 program that an engine binding mirrors. */
#include <inttypes.h>
#include <stdio.h>

#include <vorton/vorton_c.h>

int main(void) {
    vorton_settings s;
    vorton_sim* sim = NULL;
    vorton_vorton_desc v;
    float tracer[3] = {0.5f, 0.0f, 0.0f};
    uint64_t hash = 0;
    int k;
    vorton_settings_default(&s);
    s.threads = 2;
    if (vorton_create(&s, &sim) != VORTON_OK) {
        fprintf(stderr, "consumer_c: %s\n", vorton_last_error());
        return 1;
    }
    vorton_vorton_desc_default(&v);
    v.vorticity[2] = 10.0f; /* one vorton spinning about z; the tracer beside it circles */
    if (vorton_add_vortons(sim, &v, 1) != VORTON_OK || vorton_add_tracers(sim, tracer, 1) != VORTON_OK) {
        fprintf(stderr, "consumer_c: %s\n", vorton_last_error());
        vorton_destroy(sim);
        return 1;
    }
    for (k = 0; k < 10; ++k) {
        if (vorton_step(sim, 1.0f / 30.0f, NULL) != VORTON_OK) {
            fprintf(stderr, "consumer_c: %s\n", vorton_last_error());
            vorton_destroy(sim);
            return 1;
        }
    }
    vorton_state_hash(sim, &hash);
    printf("consumer_c: vorton %s (C ABI %u), %zu vorton, %zu tracer, state-hash %016" PRIx64 "\n", vorton_version(),
           (unsigned)vorton_abi_version(), vorton_vorton_count(sim), vorton_tracer_count(sim), hash);
    vorton_destroy(sim);
    return 0;
}
