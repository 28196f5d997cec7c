/*
 * The 1.0 API's promises that no single module owns: options structs are
 * refused unless their size member says this version's layout; the
 * library names its enums (and every status has a name); a block handed
 * out with c3d_free goes back to the allocator that made it after the
 * handle is closed; every edit keeps its outcome for c3d_last_error.
 */
#include "c3d.h"
#include "test.h"
#include "example.h"

#include <stdlib.h>
#include <string.h>

typedef struct counting {
    size_t live, frees;
} counting;

static void *cnt_malloc(void *ctx, size_t n)
{
    counting *c = ctx;
    void *p = malloc(n);
    if (p) c->live++;
    return p;
}

static void *cnt_realloc(void *ctx, void *p, size_t n)
{
    counting *c = ctx;
    void *q = realloc(p, n);
    if (q && !p) c->live++;
    return q;
}

static void cnt_free(void *ctx, void *p)
{
    counting *c = ctx;
    if (p) {
        c->live--;
        c->frees++;
    }
    free(p);
}

static uint8_t *example_bytes(size_t *size)
{
    c3dgen *g = example_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    uint8_t *b = c3dgen_build(g, size);
    c3dgen_free(g);
    return b;
}

static void test_options_size(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(&size);
    c3d_file *f = NULL;
    c3d_error err;
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    CHECK_EQ_INT(c3d_open_memory(&f, bytes, size, &o, &err), C3D_OK);
    c3d_close(f);
    o.size = 0; /* a struct zeroed by hand, not from the initialiser */
    CHECK_EQ_INT(c3d_open_memory(&f, bytes, size, &o, &err), C3D_ERR_INVALID_ARG);
    CHECK(f == NULL);
    CHECK(err.message != NULL && strstr(err.message, "C3D_*_OPTIONS_INIT") != NULL);
    o.size = sizeof o + 8; /* a later version's struct */
    CHECK_EQ_INT(c3d_open_memory(&f, bytes, size, &o, &err), C3D_ERR_INVALID_ARG);
    c3d_new_options no = C3D_NEW_OPTIONS_INIT;
    no.point_rate = 100;
    CHECK_EQ_INT(c3d_new(&f, &no, &err), C3D_OK);
    c3d_save_options so = {0};
    void *out = NULL;
    size_t n = 0;
    CHECK_EQ_INT(c3d_save_memory(f, &so, &out, &n, &err), C3D_ERR_INVALID_ARG);
    so.size = sizeof so;
    CHECK_EQ_INT(c3d_save_memory(f, &so, &out, &n, &err), C3D_OK);
    c3d_free(out);
    c3d_force_options fo = {0};
    c3d_force_sample s;
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &fo, 0, 1, &s, &err), C3D_ERR_INVALID_ARG);
    c3d_close(f);
    free(bytes);
}

static void test_names(test_ctx *t)
{
    for (int c = 0; c < C3D_STATUS_COUNT; c++) {
        CHECK(strcmp(c3d_status_name((c3d_status)c), "UNKNOWN") != 0);
        CHECK(strcmp(c3d_strerror((c3d_status)c), "unknown status code") != 0);
    }
    CHECK_EQ_STR(c3d_status_name(C3D_ERR_TRUNCATED), "TRUNCATED");
    CHECK_EQ_STR(c3d_status_name(C3D_OK), "OK");
    CHECK_EQ_STR(c3d_status_name(C3D_STATUS_COUNT), "UNKNOWN");
    CHECK_EQ_STR(c3d_processor_name(C3D_PROC_DEC), "dec");
    CHECK_EQ_STR(c3d_storage_name(C3D_STORAGE_INT), "integer");
    CHECK_EQ_STR(c3d_analog_format_name(C3D_ANALOG_UNSIGNED), "unsigned");
    CHECK_EQ_STR(c3d_type_name(C3D_TYPE_INT16), "int16");
    CHECK_EQ_STR(c3d_event_source_name(C3D_EVENT_PARAMETER), "parameter");
    CHECK_EQ_STR(c3d_processor_name((c3d_processor)0), "unknown");
}

static void test_free_after_close(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(&size);
    counting cnt = {0, 0};
    c3d_allocator al = {cnt_malloc, cnt_realloc, cnt_free, &cnt};
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.allocator = &al;
    c3d_file *f = NULL;
    void *out = NULL;
    size_t n = 0;
    c3d_finding *findings = NULL;
    size_t nfind = 0;
    REQUIRE(c3d_open_memory(&f, bytes, size, &o, NULL) == C3D_OK);
    CHECK_EQ_INT(c3d_save_memory(f, NULL, &out, &n, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_audit(f, &findings, &nfind), C3D_OK);
    c3d_close(f);
    CHECK_EQ_INT((long long)cnt.live, 2); /* the two handed-out blocks outlive the handle */
    CHECK(n == size && memcmp(out, bytes, n) == 0);
    size_t frees = cnt.frees;
    c3d_free(out);
    c3d_free(findings);
    c3d_free(NULL);
    CHECK_EQ_INT((long long)cnt.live, 0);
    CHECK_EQ_INT((long long)(cnt.frees - frees), 2); /* through the file's allocator */
    free(bytes);
}

static void test_last_error(test_ctx *t)
{
    c3d_new_options no = C3D_NEW_OPTIONS_INIT;
    no.point_rate = 100;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &no, NULL) == C3D_OK);
    const c3d_error *e = c3d_last_error(f);
    REQUIRE(e != NULL);
    CHECK_EQ_INT(e->code, C3D_OK);
    int16_t v = 3;
    CHECK_EQ_INT(c3d_set_param(f, "POINT:USED", C3D_TYPE_INT16, 0, NULL, &v, NULL),
                 C3D_ERR_MANAGED);
    CHECK_EQ_INT(e->code, C3D_ERR_MANAGED);
    CHECK_EQ_STR(e->param, "POINT:USED");
    CHECK(e->message && strstr(e->message, "c3d_set_param POINT:USED") != NULL);
    CHECK_EQ_INT(c3d_remove_point(f, 7), C3D_ERR_RANGE);
    CHECK_EQ_INT(e->code, C3D_ERR_RANGE);
    CHECK(strstr(e->message, "c3d_remove_point") != NULL);
    CHECK_EQ_INT(c3d_add_point(f, "LASI", NULL, NULL), C3D_OK);
    CHECK_EQ_INT(e->code, C3D_OK);
    CHECK(c3d_last_error(NULL) == NULL);
    c3d_close(f);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_options_size);
    TEST_RUN(&t, test_names);
    TEST_RUN(&t, test_free_after_close);
    TEST_RUN(&t, test_last_error);
    return test_finish(&t);
}
