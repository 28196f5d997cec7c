/*
 * Helpers shared by the library tests (header-only, no global state).
 */
#ifndef C3D_TESTUTIL_H
#define C3D_TESTUTIL_H

#include "c3d.h"
#include "c3dgen.h"
#include "test.h"

#include <stdlib.h>

/* Open bytes from memory; a failed open is a test failure (returns NULL). */
#define OPEN_MEM(bytes, size, options) open_mem_(t, __FILE__, __LINE__, (bytes), (size), (options))

static inline c3d_file *open_mem_(test_ctx *t, const char *file, int line, const uint8_t *bytes,
                                  size_t size, const c3d_open_options *options)
{
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    t->checks++;
    c3d_status st = c3d_open_memory(&f, bytes, size, options, &err);
    if (st != C3D_OK || f == NULL) {
        test_fail_at(t, file, line);
        fprintf(stderr, "open failed: %s (code %d) \"%s\" at offset %llu param \"%s\"\n",
                c3d_strerror(st), (int)st, err.message ? err.message : "",
                (unsigned long long)err.offset, err.param);
        c3d_close(f);
        return NULL;
    }
    return f;
}

/* Build g and open the result from memory. */
#define OPEN_GEN(g) open_gen_(t, __FILE__, __LINE__, (g))

static inline c3d_file *open_gen_(test_ctx *t, const char *file, int line, c3dgen *g)
{
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3d_file *f = open_mem_(t, file, line, bytes, size, NULL);
    free(bytes);
    return f;
}

/* Number of diagnostics with the given code. */
static inline size_t diag_count(const c3d_file *f, c3d_diagnostic_code code)
{
    size_t n = 0, total = c3d_diagnostic_count(f);
    for (size_t i = 0; i < total; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK && d.code == code) n++;
    }
    return n;
}

static inline void print_diags(const c3d_file *f)
{
    size_t total = c3d_diagnostic_count(f);
    for (size_t i = 0; i < total; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK)
            fprintf(stderr, "  diag %d @%llu: %s\n", (int)d.code, (unsigned long long)d.offset,
                    d.message ? d.message : "(null)");
    }
}

#define CHECK_DIAG(f, code)                                                                        \
    do {                                                                                           \
        t->checks++;                                                                               \
        if (diag_count((f), (code)) == 0) {                                                        \
            TEST_FAIL_("expected a diagnostic %s; have:", #code);                                  \
            print_diags(f);                                                                        \
        }                                                                                          \
    } while (0)

#define CHECK_NO_DIAG(f, code)                                                                     \
    do {                                                                                           \
        t->checks++;                                                                               \
        if (diag_count((f), (code)) != 0) {                                                        \
            TEST_FAIL_("unexpected diagnostic %s; have:", #code);                                  \
            print_diags(f);                                                                        \
        }                                                                                          \
    } while (0)

/* The minimal parameter set for points-only (or empty) files:
 * POINT group 1 with USED, SCALE, RATE, DATA_START, FRAMES, LABELS (P1..),
 * ANALOG group 2 with USED 0.  Call c3dgen_set_data yourself. */
static inline void gen_minimal(c3dgen *g, int points, int frames)
{
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", points);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", g->point_rate);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", frames);
    if (points > 0) {
        char names[64][8];
        const char *ptr[64];
        for (int i = 0; i < points && i < 64; i++) {
            snprintf(names[i], sizeof names[i], "P%d", i + 1);
            ptr[i] = names[i];
        }
        c3dgen_param_strings(g, "POINT", "LABELS", points < 64 ? points : 64, ptr, 4);
    }
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", 0);
}

static inline const char *samples_dir(void)
{
    const char *env = getenv("C3D_SAMPLES");
    if (env != NULL && env[0] != '\0') return env;
#ifdef C3D_SAMPLES_DIR
    return C3D_SAMPLES_DIR;
#else
    return "../shared/c3d-samples";
#endif
}

#endif /* C3D_TESTUTIL_H */
