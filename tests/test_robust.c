/*
 * Malformed input: every truncation of the example files and many
 * deterministic byte mutations.  Each open must either succeed or fail with
 * a filled c3d_error; nothing may read out of bounds or leak (run under
 * ASan/UBSan by `make asan`).  Every accessor is exercised on what opened.
 */
#include "example.h"
#include "testutil.h"

static uint32_t next_rand(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

/* Touch everything the handle hands out; returns a value so nothing is
 * optimised away. */
static double touch_all(const c3d_file *f)
{
    double acc = 0;
    c3d_info info;
    if (c3d_file_info(f, &info) != C3D_OK) return -1;
    const c3d_header *h = c3d_file_header(f);
    acc += h ? h->raw[0] : 0;
    for (size_t i = 0; i < c3d_group_count(f); i++) {
        const c3d_group *g = c3d_group_at(f, i);
        acc += (double)strlen(c3d_group_name(g)) + (double)strlen(c3d_group_description(g));
    }
    for (size_t i = 0; i < c3d_param_count(f); i++) {
        const c3d_param *p = c3d_param_at(f, i);
        acc += (double)strlen(c3d_param_name(p)) + (double)strlen(c3d_param_group_name(p));
        size_t n = c3d_param_elements(p);
        for (size_t k = 0; k < n && k < 300; k++) {
            double d;
            if (c3d_param_type(p) == C3D_TYPE_CHAR) {
                const char *s = c3d_param_string(p, k);
                acc += s ? (double)strlen(s) : 0;
            } else if (c3d_param_double(p, k, &d) == C3D_OK && isfinite(d)) {
                acc += d * 1e-9;
            }
        }
        const uint8_t *data = c3d_param_data(p);
        size_t sz = c3d_param_data_size(p);
        if (data != NULL && sz > 0) acc += data[sz - 1];
    }
    for (size_t i = 0; i < info.points; i++) {
        const char *l = c3d_point_label(f, i), *d = c3d_point_description(f, i);
        acc += (l ? (double)strlen(l) : 0) + (d ? (double)strlen(d) : 0);
    }
    for (size_t i = 0; i < info.analog_channels; i++) {
        const char *l = c3d_analog_label(f, i), *u = c3d_analog_unit(f, i);
        acc += (l ? (double)strlen(l) : 0) + (u ? (double)strlen(u) : 0);
        c3d_channel_scaling sc;
        if (c3d_analog_scaling(f, i, &sc) == C3D_OK && isfinite(sc.scale)) acc += sc.scale * 1e-9;
    }
    size_t np = (size_t)info.frames * info.points;
    const float *xyz = c3d_points(f), *res = c3d_residuals(f);
    if (xyz != NULL && np > 0) acc += isnan(xyz[3 * np - 1]) ? 1 : 0;
    if (res != NULL && np > 0) acc += isnan(res[np - 1]) ? 1 : 0;
    size_t na = (size_t)c3d_analog_samples(f) * info.analog_channels;
    const double *phys = c3d_analog_physical(f);
    if (phys != NULL && na > 0) acc += isfinite(phys[na - 1]) ? 1 : 0;
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        if (c3d_event_at(f, i, &e) == C3D_OK)
            acc += (double)strlen(e.label) + (double)strlen(e.context);
    }
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK) acc += (double)strlen(d.message);
    }
    return acc;
}

/* Open; on failure the error must be filled in.  Returns 1 if opened. */
static int try_open(test_ctx *t, const uint8_t *bytes, size_t size, const char *what, long which)
{
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, bytes, size, NULL, &err);
    if (st != C3D_OK) {
        CHECK_MSG(f == NULL && err.code == st && err.message != NULL,
                  "%s %ld: failed open (%s) without a filled c3d_error", what, which,
                  c3d_strerror(st));
        return 0;
    }
    CHECK_MSG(f != NULL, "%s %ld: C3D_OK without a handle", what, which);
    if (f != NULL) {
        volatile double sink = touch_all(f);
        (void)sink;
    }
    c3d_close(f);
    return 1;
}

static void test_every_truncation(test_ctx *t)
{
    const int storages[2] = {C3DGEN_INT, C3DGEN_FLOAT};
    for (int k = 0; k < 2; k++) {
        c3dgen *g = example_new(C3DGEN_DEC, storages[k]);
        size_t size;
        uint8_t *bytes = c3dgen_build(g, &size);
        size_t data_offset = (size_t)c3dgen_get_layout(g)->data_offset;
        c3dgen_free(g);
        int opened = 0;
        for (size_t n = 0; n <= size; n++) {
            /* an exact-size copy, so ASan sees any read past the end */
            uint8_t *copy = malloc(n ? n : 1);
            REQUIRE(copy != NULL);
            memcpy(copy, bytes, n);
            opened += try_open(t, copy, n, "truncated at", (long)n);
            free(copy);
        }
        /* Every cut inside the data section still opens (fewer frames). */
        CHECK(opened >= (int)(size - data_offset));
        free(bytes);
    }
}

static void test_mutations(test_ctx *t)
{
    const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    uint32_t seed = 0xC3D00001u;
    int opened = 0, total = 0;
    for (int i = 0; i < 3; i++) {
        c3dgen *g = example_new(procs[i], i == 1 ? C3DGEN_FLOAT : C3DGEN_INT);
        size_t size;
        uint8_t *bytes = c3dgen_build(g, &size);
        size_t params_end = 512 + 512 * (size_t)c3dgen_get_layout(g)->param_blocks;
        c3dgen_free(g);
        uint8_t *copy = malloc(size);
        REQUIRE(copy != NULL);
        for (int round = 0; round < 1500; round++) {
            memcpy(copy, bytes, size);
            int nmut = 1 + (int)(next_rand(&seed) % 8);
            for (int m = 0; m < nmut; m++) {
                /* mostly the header and parameter section, where the
                 * structure is */
                size_t range = (next_rand(&seed) % 4) ? params_end : size;
                size_t pos = next_rand(&seed) % range;
                uint32_t r = next_rand(&seed);
                uint8_t flip = (uint8_t)(1u << ((r >> 8) % 8));
                if (r & 1)
                    copy[pos] = (uint8_t)(r >> 16);
                else
                    copy[pos] ^= flip;
            }
            opened += try_open(t, copy, size, "mutation round", round);
            total++;
        }
        free(copy);
        free(bytes);
    }
    printf("  %d of %d mutated files opened\n", opened, total);
    CHECK(opened > 0);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_every_truncation);
    TEST_RUN(&t, test_mutations);
    return test_finish(&t);
}
