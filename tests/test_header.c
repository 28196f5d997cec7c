/*
 * Header block: every field of c3d_header in all three processor formats,
 * 18 events, reserved bytes kept raw, and header copies that disagree with
 * the parameters.
 */
#include "testutil.h"

static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};

/* A 2-point, 1-channel x 3 samples, 4-frame file with odd header fields. */
static c3dgen *odd_header_file(int proc, int storage)
{
    c3dgen *g = c3dgen_new(proc, storage);
    g->point_scale = storage == C3DGEN_INT ? 0.25 : -0.25;
    g->point_rate = 50.0;
    g->first_frame = 500;
    g->max_gap = 10;
    g->label_range_key = 12345;
    g->label_range_block = 7;
    gen_minimal(g, 2, 4);
    c3dgen_set_data(g, 4, 2, 1, 3);
    for (int i = 0; i < 18; i++) {
        char label[5];
        snprintf(label, sizeof label, "E%03d", i + 1);
        c3dgen_header_event(g, label, 0.125 * i + 0.5, i % 2);
    }
    return g;
}

/* Reserved bytes per the header doc: 24-293, 302-303, 394-395, 468-511. */
static void fill_reserved(uint8_t *f)
{
    for (int i = 24; i <= 293; i++) f[i] = (uint8_t)(i * 7 + 3);
    f[302] = 0xA5;
    f[303] = 0x5A;
    f[394] = 0x11;
    f[395] = 0x22;
    for (int i = 468; i <= 511; i++) f[i] = (uint8_t)(255 - i);
}

static void check_header(test_ctx *t, int proc, int storage)
{
    c3dgen *g = odd_header_file(proc, storage);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    fill_reserved(bytes);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f == NULL) {
        free(bytes);
        c3dgen_free(g);
        return;
    }
    const c3d_header *h = c3d_file_header(f);
    CHECK(h != NULL);
    if (h != NULL) {
        CHECK_EQ_UINT(h->parameter_block, 2);
        CHECK_EQ_UINT(h->key, 0x50);
        CHECK_EQ_UINT(h->points, 2);
        CHECK_EQ_UINT(h->analog_words, 3);
        CHECK_EQ_UINT(h->first_frame, 500);
        CHECK_EQ_UINT(h->last_frame, 503);
        CHECK_EQ_UINT(h->max_gap, 10);
        CHECK_EQ_DBL(h->scale, storage == C3DGEN_INT ? 0.25 : -0.25);
        CHECK_EQ_UINT(h->data_start, c3dgen_get_layout(g)->data_start);
        CHECK_EQ_UINT(h->analog_per_frame, 3);
        CHECK_EQ_DBL(h->frame_rate, 50.0);
        CHECK_EQ_UINT(h->label_range_key, 12345);
        CHECK_EQ_UINT(h->label_range_block, 7);
        CHECK_EQ_UINT(h->event_label_key, 12345);
        CHECK_EQ_INT(h->event_count, 18);
        for (int i = 0; i < 18; i++) {
            char label[5];
            snprintf(label, sizeof label, "E%03d", i + 1);
            CHECK_EQ_DBL(h->event_times[i], (float)(0.125 * i + 0.5));
            CHECK_EQ_UINT(h->event_status[i], (unsigned)(i % 2));
            CHECK_EQ_STR(h->event_labels[i], label);
        }
        CHECK_EQ_MEM(h->raw, bytes, 512);
    }
    c3d_info info;
    CHECK_EQ_INT(c3d_file_info(f, &info), C3D_OK);
    CHECK_EQ_UINT(info.first_frame, 500);
    CHECK_EQ_UINT(info.last_frame, 503);
    CHECK_EQ_UINT(info.frames, 4);
    CHECK_EQ_INT(info.processor, proc);
    CHECK_EQ_INT(info.storage, storage);
    CHECK_EQ_UINT(info.parameter_block, 2);
    CHECK_EQ_UINT(info.file_size, size);
    CHECK_NO_DIAG(f, C3D_DIAG_HEADER_MISMATCH);
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

static void test_every_field_all_encodings(test_ctx *t)
{
    for (int i = 0; i < 3; i++) {
        check_header(t, procs[i], C3DGEN_INT);
        check_header(t, procs[i], C3DGEN_FLOAT);
    }
}

/* The example's single header event and the big-endian word order. */
static void test_header_event_words(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_MIPS, C3DGEN_INT);
    gen_minimal(g, 0, 0);
    c3dgen_header_event(g, "RHS1", 0.03, 1);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    CHECK(bytes[298] == 0x30 && bytes[299] == 0x39); /* 12345 big-endian */
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        const c3d_header *h = c3d_file_header(f);
        CHECK_EQ_INT(h->event_count, 1);
        CHECK_EQ_DBL(h->event_times[0], 0.03f);
        CHECK_EQ_STR(h->event_labels[0], "RHS1");
        CHECK_EQ_UINT(h->event_status[0], 1);
        CHECK_EQ_DBL(h->event_times[1], 0.0);
        CHECK_EQ_UINT(h->points, 0);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

/* Parameters are the master copy; a header that disagrees is reported. */
static void test_wrong_header_copies(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    gen_minimal(g, 2, 3);
    c3dgen_set_data(g, 3, 2, 0, 0);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3dgen_put_header_u16(bytes, 2, 7, C3DGEN_INTEL);     /* points */
    c3dgen_put_header_f32(bytes, 11, 60.0, C3DGEN_INTEL); /* rate */
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        c3d_info info;
        CHECK_EQ_INT(c3d_file_info(f, &info), C3D_OK);
        CHECK_EQ_UINT(info.points, 2);
        CHECK_EQ_DBL(info.point_rate, 100.0);
        CHECK_EQ_UINT(info.frames, 3);
        CHECK_EQ_UINT(c3d_file_header(f)->points, 7); /* header as stored */
        CHECK_DIAG(f, C3D_DIAG_HEADER_MISMATCH);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

/* The header block is decoded with the processor of the parameter
 * section, which can start at a block other than 2. */
static void test_parameter_block_not_2(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_MIPS, C3DGEN_FLOAT);
    g->param_block = 4;
    gen_minimal(g, 1, 2);
    c3dgen_set_data(g, 2, 1, 0, 0);
    c3dgen_point(g, 1, 0, 1.5, 2.5, 3.5, 0);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(c3d_file_header(f)->parameter_block, 4);
        CHECK_EQ_UINT(info.parameter_block, 4);
        CHECK_EQ_INT(info.processor, C3D_PROC_MIPS);
        CHECK_EQ_UINT(info.data_start, 5);
        CHECK_EQ_UINT(info.frames, 2);
        CHECK(c3d_find_param(f, "POINT:USED") != NULL);
        const float *xyz = c3d_points(f);
        CHECK(xyz != NULL);
        if (xyz != NULL) CHECK_EQ_DBL(xyz[3 + 1], 2.5);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

static void expect_open_error(test_ctx *t, const uint8_t *bytes, size_t size, c3d_status want,
                              int check_offset, uint64_t offset)
{
    c3d_file *f = (c3d_file *)&f; /* must be reset to NULL */
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, bytes, size, NULL, &err);
    CHECK_EQ_INT(st, want);
    CHECK(f == NULL);
    CHECK_EQ_INT(err.code, want);
    CHECK(err.message != NULL && err.message[0] != '\0');
    if (check_offset) CHECK_EQ_UINT(err.offset, offset);
    if (st == C3D_OK) c3d_close(f);
}

static void test_open_errors(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    gen_minimal(g, 0, 0);
    size_t size;
    uint8_t *good = c3dgen_build(g, &size);
    uint8_t *bytes = malloc(size);
    REQUIRE(bytes != NULL);

    memcpy(bytes, good, size);
    bytes[1] = 0x51;
    expect_open_error(t, bytes, size, C3D_ERR_NOT_C3D, 1, 1);

    memcpy(bytes, good, size);
    bytes[512 + 3] = 83;
    expect_open_error(t, bytes, size, C3D_ERR_BAD_PROCESSOR, 1, 512 + 3);
    bytes[512 + 3] = 87;
    expect_open_error(t, bytes, size, C3D_ERR_BAD_PROCESSOR, 1, 512 + 3);

    expect_open_error(t, good, 100, C3D_ERR_TRUNCATED, 0, 0);
    expect_open_error(t, good, 0, C3D_ERR_TRUNCATED, 0, 0);
    expect_open_error(t, good, 512, C3D_ERR_TRUNCATED, 0, 0); /* no params */

    /* NULL arguments */
    c3d_file *f = NULL;
    CHECK_EQ_INT(c3d_open_memory(NULL, good, size, NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_open_memory(&f, NULL, size, NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK(f == NULL);
    CHECK_EQ_INT(c3d_open_path(&f, NULL, NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_open_io(&f, NULL, NULL, NULL), C3D_ERR_INVALID_ARG);
    c3d_error err;
    CHECK_EQ_INT(c3d_open_path(&f, "/nonexistent/dir/x.c3d", NULL, &err), C3D_ERR_IO);
    CHECK_EQ_INT(err.code, C3D_ERR_IO);
    CHECK(f == NULL);

    /* c3d_strerror covers every status */
    for (int s = 0; s < C3D_STATUS_COUNT; s++) {
        const char *m = c3d_strerror((c3d_status)s);
        CHECK(m != NULL && m[0] != '\0');
    }
    CHECK(c3d_strerror((c3d_status)999) != NULL);
    free(bytes);
    free(good);
    c3dgen_free(g);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_every_field_all_encodings);
    TEST_RUN(&t, test_header_event_words);
    TEST_RUN(&t, test_wrong_header_copies);
    TEST_RUN(&t, test_parameter_block_not_2);
    TEST_RUN(&t, test_open_errors);
    return test_finish(&t);
}
