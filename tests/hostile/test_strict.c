/*
 * Strict mode: C3D_OPEN_STRICT refuses every sample file whose lenient open
 * reports diagnostics, with an error at the first diagnostic's offset, and
 * opens the clean ones to the same data.  The same for the example (clean)
 * and c3dgen files damaged on purpose.  Without the samples only the
 * generated files are checked.
 */
#include "example.h"
#include "hostile.h"

typedef struct tally {
    size_t clean, refused;
} tally;

static void check_file(test_ctx *t, tally *ty, const char *name, const uint8_t *bytes, size_t size,
                       unsigned flags)
{
    c3d_open_options lo = {sizeof(c3d_open_options), NULL, flags},
                     so = {sizeof(c3d_open_options), NULL, flags | C3D_OPEN_STRICT};
    c3d_file *lenient = NULL, *strict = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status lst = c3d_open_memory(&lenient, bytes, size, &lo, NULL);
    c3d_status sst = c3d_open_memory(&strict, bytes, size, &so, &err);
    if (lst != C3D_OK) {
        CHECK_MSG(sst == lst, "%s: lenient open %s, strict %s", name, c3d_strerror(lst),
                  c3d_strerror(sst));
        c3d_close(strict);
        return;
    }
    size_t nd = c3d_diagnostic_count(lenient);
    if (nd == 0) {
        ty->clean++;
        if (CHECK_MSG(sst == C3D_OK, "%s: clean file refused in strict mode: %s \"%s\" at %llu",
                      name, c3d_strerror(sst), err.message ? err.message : "",
                      (unsigned long long)err.offset))
            fz_same_data(lenient, strict);
    } else {
        ty->refused++;
        c3d_diagnostic d;
        c3d_diagnostic_at(lenient, 0, &d);
        CHECK_MSG(sst != C3D_OK && strict == NULL && err.code == sst && err.message != NULL,
                  "%s: strict open gave %s despite %zu diagnostics (first: %s)", name,
                  c3d_strerror(sst), nd, d.message);
        CHECK_MSG(sst == C3D_OK || err.offset == d.offset,
                  "%s: strict error at %llu, first diagnostic at %llu (%s)", name,
                  (unsigned long long)err.offset, (unsigned long long)d.offset, d.message);
    }
    c3d_close(strict);
    c3d_close(lenient);
}

static void test_generated(test_ctx *t)
{
    tally ty = {0, 0};
    c3dgen *g = example_new(C3DGEN_DEC, C3DGEN_FLOAT);
    size_t size;
    uint8_t *b = c3dgen_build(g, &size);
    check_file(t, &ty, "example", b, size, 0);
    CHECK_EQ_UINT(ty.clean, 1);
    /* header point count disagreeing with POINT:USED */
    c3dgen_put_header_u16(b, 2, 7, C3DGEN_DEC);
    check_file(t, &ty, "example, header word 2 changed", b, size, 0);
    free(b);
    /* records past the declared block count, a parameter without group */
    g->param_blocks = 1;
    b = c3dgen_build(g, &size);
    check_file(t, &ty, "example, parameter block count 1", b, size, 0);
    check_file(t, &ty, "example, parameter block count 1 (params only)", b, size,
               C3D_OPEN_PARAMS_ONLY);
    free(b);
    c3dgen_free(g);
    g = example_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_param_raw(g, 99, "ORPHAN", C3DGEN_BYTE, 0, NULL, (const double[]){1}, NULL, NULL);
    b = c3dgen_build(g, &size);
    check_file(t, &ty, "example with an orphan parameter", b, size, 0);
    /* the data section cut short */
    check_file(t, &ty, "example cut in the data", b, size - 700, 0);
    free(b);
    c3dgen_free(g);
    CHECK_MSG(ty.refused >= 4, "only %zu damaged files refused", ty.refused);
}

static void test_samples(test_ctx *t)
{
    HZ_NEED_SAMPLES();
    char **list = NULL;
    size_t n = hz_find_c3d(samples_dir(), &list, 0);
    tally ty = {0, 0};
    for (size_t i = 0; i < n; i++) {
        size_t size = 0;
        uint8_t *b = hz_read_file(list[i], &size);
        if (!CHECK_MSG(b != NULL, "cannot read %s", list[i])) continue;
        check_file(t, &ty, hz_rel(list[i]), b, size, 0);
        check_file(t, &ty, hz_rel(list[i]), b, size, C3D_OPEN_PARAMS_ONLY);
        free(b);
    }
    printf("  %zu sample files: %zu opens clean in strict mode, %zu refused at the first "
           "diagnostic\n",
           n, ty.clean, ty.refused);
    CHECK(n > 0 && ty.refused > 0);
    hz_free_list(list, n);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_generated);
    TEST_RUN(&t, test_samples);
    return test_finish(&t);
}
