/*
 * Data section and everything resolved from it: points (int and float, all
 * processors), residuals, cameras, the raw fourth word, analog raw and
 * physical values, label continuation, frame counts, truncation, the three
 * ways to open, the allocator, events and error reporting.
 */
#include "example.h"
#include "testutil.h"

#include <unistd.h>

static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
static const char *const proc_names[3] = {"intel", "dec", "mips"};

static uint8_t *example_bytes(int proc, int storage, size_t *size)
{
    c3dgen *g = example_new(proc, storage);
    uint8_t *bytes = c3dgen_build(g, size);
    c3dgen_free(g);
    return bytes;
}

/* ------------------------------------------------------------------------ */
/* The example file in all six encodings                                    */
/* ------------------------------------------------------------------------ */

static void check_example_points(test_ctx *t, const c3d_file *f)
{
    const float *xyz = c3d_points(f);
    const float *res = c3d_residuals(f);
    const uint8_t *cam = c3d_cameras(f);
    const float *w4 = c3d_point_word4(f);
    REQUIRE(xyz != NULL && res != NULL && cam != NULL && w4 != NULL);
    for (int fr = 0; fr < EXAMPLE_FRAMES; fr++) {
        for (int p = 0; p < EXAMPLE_POINTS; p++) {
            size_t i = (size_t)fr * EXAMPLE_POINTS + (size_t)p;
            if (example_point_valid(p, fr)) {
                CHECK_NEAR(xyz[3 * i + 0], example_x(p, fr), 1e-3);
                CHECK_NEAR(xyz[3 * i + 1], example_y(p, fr), 1e-3);
                CHECK_NEAR(xyz[3 * i + 2], example_z(p, fr), 1e-3);
                CHECK_NEAR(res[i], example_residual_byte(p) * 0.1, 1e-5);
                CHECK_EQ_UINT(cam[i], (unsigned)example_camera_mask(p));
            } else {
                CHECK_MSG(isnan(xyz[3 * i]) && isnan(xyz[3 * i + 1]) && isnan(xyz[3 * i + 2]),
                          "frame %d point %d: invalid point not NaN (%g %g %g)", fr, p,
                          (double)xyz[3 * i], (double)xyz[3 * i + 1], (double)xyz[3 * i + 2]);
                CHECK_EQ_DBL(res[i], -1.0);
                CHECK_EQ_UINT(cam[i], 0);
            }
            /* as stored: the int16 value, or the float holding it */
            CHECK_EQ_DBL(w4[i], (double)example_word4(p, fr));
        }
    }
}

static void check_example_analog(test_ctx *t, const c3d_file *f)
{
    CHECK_EQ_UINT(c3d_analog_samples(f), EXAMPLE_FRAMES * EXAMPLE_SAMPLES_PER_FRAME);
    const float *raw = c3d_analog_raw(f);
    const double *phys = c3d_analog_physical(f);
    REQUIRE(raw != NULL && phys != NULL);
    for (long s = 0; s < EXAMPLE_FRAMES * EXAMPLE_SAMPLES_PER_FRAME; s++) {
        long r0 = example_analog_raw(0, s), r1 = example_analog_raw(1, s);
        CHECK_EQ_DBL(raw[2 * s], (double)r0);
        CHECK_EQ_DBL(raw[2 * s + 1], (double)r1);
        CHECK_NEAR(phys[2 * s], (double)(r0 - 0) * 2.0 * 0.5, 1e-9);
        CHECK_NEAR(phys[2 * s + 1], (double)(r1 - 2048) * (double)0.001f * 0.5, 1e-9);
    }
    c3d_channel_scaling sc;
    CHECK_EQ_INT(c3d_analog_scaling(f, 1, &sc), C3D_OK);
    CHECK_EQ_DBL(sc.offset, 2048.0);
    CHECK_NEAR(sc.scale, 0.001, 1e-9);
    CHECK_EQ_DBL(sc.gen_scale, 0.5);
    CHECK(c3d_analog_scaling(f, 2, &sc) != C3D_OK);
}

static void check_example_info(test_ctx *t, const c3d_file *f, int proc, int storage, size_t size)
{
    c3d_info info;
    REQUIRE(c3d_file_info(f, &info) == C3D_OK);
    CHECK_EQ_INT(info.processor, proc);
    CHECK_EQ_INT(info.storage, storage);
    CHECK_EQ_INT(info.analog_format, C3D_ANALOG_SIGNED);
    CHECK_EQ_UINT(info.points, 3);
    CHECK_EQ_UINT(info.analog_channels, 2);
    CHECK_EQ_UINT(info.samples_per_frame, 4);
    CHECK_EQ_UINT(info.frames, 10);
    CHECK_EQ_UINT(info.frames_declared, 10);
    CHECK_EQ_UINT(info.first_frame, 1);
    CHECK_EQ_UINT(info.last_frame, 10);
    CHECK_EQ_DBL(info.point_rate, 100.0);
    CHECK_EQ_DBL(info.analog_rate, 400.0);
    CHECK_EQ_DBL(info.point_scale, storage == C3DGEN_INT ? (double)0.1f : (double)-0.1f);
    CHECK_EQ_DBL(info.gen_scale, 0.5);
    CHECK_EQ_UINT(info.parameter_block, 2);
    CHECK_EQ_UINT(info.parameter_blocks, 2);
    CHECK_EQ_UINT(info.data_start, 4);
    CHECK_EQ_UINT(info.force_plates, 0);
    CHECK_EQ_UINT(info.events, 3);
    CHECK_EQ_UINT(info.file_size, size);
}

static void check_example_labels(test_ctx *t, const c3d_file *f)
{
    CHECK_EQ_STR(c3d_point_label(f, 0), "LASI");
    CHECK_EQ_STR(c3d_point_label(f, 2), "LHEE");
    CHECK(c3d_point_label(f, 3) == NULL);
    CHECK_EQ_STR(c3d_point_description(f, 1), "right asis");
    CHECK_EQ_STR(c3d_point_description(f, 2), "left heel");
    CHECK_EQ_STR(c3d_kind_units(f, C3D_KIND_MARKER), "mm");
    CHECK_EQ_STR(c3d_analog_label(f, 0), "FZ1");
    CHECK_EQ_STR(c3d_analog_label(f, 1), "EMG1");
    CHECK(c3d_analog_label(f, 2) == NULL);
    CHECK_EQ_STR(c3d_analog_description(f, 0), "vertical force");
    CHECK_EQ_STR(c3d_analog_description(f, 1), "emg");
    CHECK_EQ_STR(c3d_analog_unit(f, 0), "N");
    CHECK_EQ_STR(c3d_analog_unit(f, 1), "V");
    CHECK_EQ_INT(c3d_point_index(f, "rasi"), 1);
    CHECK_EQ_INT(c3d_point_index(f, "LHEE"), 2);
    CHECK_EQ_INT(c3d_point_index(f, "NOPE"), -1);
    CHECK_EQ_INT(c3d_analog_index(f, "emg1"), 1);
    CHECK_EQ_INT(c3d_analog_index(f, "FZ1"), 0);
    CHECK_EQ_INT(c3d_analog_index(f, "FZ"), -1);
    CHECK_NO_DIAG(f, C3D_DIAG_LABEL_GENERATED);
}

static void test_example_all_encodings(test_ctx *t)
{
    const int storages[2] = {C3DGEN_INT, C3DGEN_FLOAT};
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 2; k++) {
            size_t size;
            uint8_t *bytes = example_bytes(procs[i], storages[k], &size);
            c3d_file *f = OPEN_MEM(bytes, size, NULL);
            if (f != NULL) {
                int before = t->failures;
                check_example_info(t, f, procs[i], storages[k], size);
                check_example_points(t, f);
                check_example_analog(t, f);
                check_example_labels(t, f);
                if (t->failures != before)
                    fprintf(stderr, "  (in example %s %s)\n", proc_names[i],
                            storages[k] == C3DGEN_INT ? "int" : "float");
                CHECK_EQ_UINT(c3d_diagnostic_count(f), 0);
                if (c3d_diagnostic_count(f) != 0) print_diags(f);
            }
            c3d_close(f);
            free(bytes);
        }
    }
}

static void test_copy_out(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_INTEL, C3DGEN_FLOAT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    free(bytes);
    REQUIRE(f != NULL);
    const uint32_t pts[2] = {2, 0};
    float xyz[3 * 2 * 3], res[3 * 2];
    CHECK_EQ_INT(c3d_copy_points(f, 2, 3, pts, 2, xyz, res), C3D_OK);
    for (int k = 0; k < 3; k++) {
        int fr = 2 + k;
        for (int j = 0; j < 2; j++) {
            int p = (int)pts[j];
            const float *v = xyz + (k * 2 + j) * 3;
            if (example_point_valid(p, fr)) {
                CHECK_NEAR(v[0], example_x(p, fr), 1e-4);
                CHECK_NEAR(v[2], example_z(p, fr), 1e-4);
                CHECK_NEAR(res[k * 2 + j], example_residual_byte(p) * 0.1, 1e-5);
            } else {
                CHECK(isnan(v[0]));
                CHECK_EQ_DBL(res[k * 2 + j], -1.0);
            }
        }
    }
    float allxyz[3 * 3];
    CHECK_EQ_INT(c3d_copy_points(f, 9, 1, NULL, 0, allxyz, NULL), C3D_OK);
    CHECK_NEAR(allxyz[3], example_x(1, 9), 1e-4);
    CHECK(c3d_copy_points(f, 9, 2, NULL, 0, allxyz, NULL) != C3D_OK);
    const uint32_t badpt[1] = {3};
    CHECK(c3d_copy_points(f, 0, 1, badpt, 1, allxyz, NULL) != C3D_OK);

    const uint32_t ch[1] = {1};
    double phys[5];
    float raw[5 * 2];
    CHECK_EQ_INT(c3d_copy_analog_physical(f, 5, 5, ch, 1, phys), C3D_OK);
    for (int s = 0; s < 5; s++)
        CHECK_NEAR(phys[s], (double)(example_analog_raw(1, 5 + s) - 2048) * 0.001f * 0.5, 1e-9);
    CHECK_EQ_INT(c3d_copy_analog_raw(f, 35, 5, NULL, 0, raw), C3D_OK);
    CHECK_EQ_DBL(raw[0], (double)example_analog_raw(0, 35));
    CHECK_EQ_DBL(raw[9], (double)example_analog_raw(1, 39));
    CHECK(c3d_copy_analog_raw(f, 36, 5, NULL, 0, raw) != C3D_OK);
    c3d_close(f);
}

static void test_events(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_DEC, C3DGEN_INT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    free(bytes);
    REQUIRE(f != NULL);
    REQUIRE(c3d_event_count(f) == 3);
    int seen = 0;
    for (size_t i = 0; i < 3; i++) {
        c3d_event e;
        REQUIRE(c3d_event_at(f, i, &e) == C3D_OK);
        REQUIRE(e.label != NULL && e.context != NULL && e.description != NULL && e.subject != NULL);
        if (strcmp(e.label, "RHS1") == 0) {
            seen |= 1;
            CHECK_EQ_INT(e.source, C3D_EVENT_HEADER);
            CHECK_NEAR(e.time, 0.03, 1e-7);
            CHECK_EQ_INT(e.frame, 1 + 3);
            CHECK_EQ_INT(e.status, 1);
            CHECK_EQ_STR(e.context, "");
        } else if (strcmp(e.label, "Foot Strike") == 0) {
            seen |= 2;
            CHECK_EQ_INT(e.source, C3D_EVENT_PARAMETER);
            CHECK_EQ_STR(e.context, "Right");
            CHECK_EQ_STR(e.description, "heel contact");
            CHECK_EQ_STR(e.subject, "Ex");
            CHECK_NEAR(e.time, 0.02, 1e-7);
            CHECK_EQ_INT(e.frame, 3);
            CHECK_EQ_INT(e.icon_id, 1);
            CHECK_EQ_INT(e.status, 1);
        } else if (strcmp(e.label, "Foot Off") == 0) {
            seen |= 4;
            CHECK_EQ_STR(e.context, "Left");
            CHECK_EQ_STR(e.description, "toe off");
            CHECK_NEAR(e.time, 0.07, 1e-7);
            CHECK_EQ_INT(e.frame, 8);
            CHECK_EQ_INT(e.icon_id, 2);
        } else {
            CHECK_MSG(0, "unexpected event label \"%s\"", e.label);
        }
    }
    CHECK_EQ_INT(seen, 7);
    c3d_event e;
    CHECK(c3d_event_at(f, 3, &e) != C3D_OK);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* The fourth word                                                          */
/* ------------------------------------------------------------------------ */

static void test_word4_float(test_ctx *t)
{
    for (int i = 0; i < 3; i++) {
        c3dgen *g = c3dgen_new(procs[i], C3DGEN_FLOAT);
        g->point_scale = -0.25;
        gen_minimal(g, 5, 1);
        c3dgen_set_data(g, 1, 5, 0, 0);
        c3dgen_point(g, 0, 0, 1, 2, 3, 65535.0);         /* = int16 -1: invalid */
        c3dgen_point(g, 0, 1, 1, 2, 3, -1.0);            /* invalid */
        c3dgen_point(g, 0, 2, 1, 2, 3, 15888.0);         /* 0x3E10: mask 62, res 16 */
        c3dgen_point(g, 0, 3, 1, 2, 3, 0.0);             /* valid, computed */
        c3dgen_point(g, 0, 4, -7.5, 0.125, 1e4, 0x7F05); /* 7 cameras, res 5 */
        c3d_file *f = OPEN_GEN(g);
        c3dgen_free(g);
        if (f == NULL) continue;
        const float *xyz = c3d_points(f), *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
        const uint8_t *cam = c3d_cameras(f);
        if (xyz && res && w4 && cam) {
            CHECK_EQ_DBL(w4[0], 65535.0);
            CHECK_EQ_DBL(w4[1], -1.0);
            CHECK_EQ_DBL(w4[2], 15888.0);
            CHECK_EQ_DBL(w4[3], 0.0);
            CHECK(isnan(xyz[0]) && isnan(xyz[2]));
            CHECK(isnan(xyz[3]) && isnan(xyz[5]));
            CHECK_EQ_DBL(res[0], -1.0);
            CHECK_EQ_DBL(res[1], -1.0);
            CHECK_EQ_UINT(cam[0], 0);
            CHECK_EQ_UINT(cam[1], 0);
            CHECK_EQ_DBL(xyz[6], 1.0);
            CHECK_EQ_DBL(res[2], 16 * 0.25);
            CHECK_EQ_UINT(cam[2], 62);
            CHECK_EQ_DBL(res[3], 0.0);
            CHECK_EQ_UINT(cam[3], 0);
            CHECK_EQ_DBL(xyz[9], 1.0);
            CHECK_EQ_DBL(xyz[12], -7.5);
            CHECK_EQ_DBL(xyz[13], 0.125);
            CHECK_EQ_DBL(xyz[14], 1e4);
            CHECK_EQ_DBL(res[4], 5 * 0.25);
            CHECK_EQ_UINT(cam[4], 0x7F);
        } else {
            CHECK_MSG(0, "point arrays missing (%s)", proc_names[i]);
        }
        c3d_close(f);
    }
}

/* Points stored valid with NaN or infinite coordinates read invalid
 * (residual -1, cameras 0, NaN xyz) from the handle and from a stream,
 * with one DATA_VALUE diagnostic; the stored words come back on a save in
 * the same encoding, and another encoding writes them invalid. */
static void test_nonfinite_points_invalid(test_ctx *t)
{
    for (int i = 0; i < 2; i++) { /* Intel and MIPS: IEEE NaN and infinity */
        int proc = i == 0 ? C3DGEN_INTEL : C3DGEN_MIPS;
        c3dgen *g = c3dgen_new(proc, C3DGEN_FLOAT);
        g->point_scale = -0.25;
        gen_minimal(g, 3, 2);
        c3dgen_set_data(g, 2, 3, 0, 0);
        for (uint32_t fr = 0; fr < 2; fr++) {
            c3dgen_point(g, fr, 0, 1, NAN, 3, 0x0305);      /* valid word, NaN y  */
            c3dgen_point(g, fr, 1, INFINITY, 2, 3, 0x0102); /* valid word, +inf x */
            c3dgen_point(g, fr, 2, 4, 5, 6, 0x0201);        /* valid, finite      */
        }
        size_t size = 0;
        uint8_t *bytes = c3dgen_build(g, &size);
        c3dgen_free(g);
        c3d_file *f = OPEN_MEM(bytes, size, NULL);
        if (f == NULL) {
            free(bytes);
            continue;
        }
        const float *xyz = c3d_points(f), *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
        const uint8_t *cam = c3d_cameras(f);
        for (uint32_t fr = 0; fr < 2; fr++)
            for (uint32_t p = 0; p < 2; p++) {
                size_t k = fr * 3 + p;
                CHECK(isnan(xyz[3 * k]) && isnan(xyz[3 * k + 1]) && isnan(xyz[3 * k + 2]));
                CHECK_EQ_DBL(res[k], -1.0);
                CHECK_EQ_UINT(cam[k], 0);
                CHECK_EQ_DBL(w4[k], p == 0 ? 0x0305 : 0x0102); /* the stored word */
            }
        CHECK_EQ_DBL(xyz[6], 4.0);
        CHECK_EQ_DBL(res[2], 0.25);
        CHECK_EQ_UINT(cam[2], 2);
        size_t nd = c3d_diagnostic_count(f), hits = 0;
        for (size_t d = 0; d < nd; d++) {
            c3d_diagnostic dg;
            if (c3d_diagnostic_at(f, d, &dg) == C3D_OK && dg.code == C3D_DIAG_DATA_VALUE &&
                strstr(dg.message, "4 point records stored valid") != NULL)
                hits++;
        }
        CHECK_EQ_UINT(hits, 1);
        CHECK_EQ_UINT(c3d_diagnostic_principal(f), 0);

        /* a stream reads them the same way */
        c3d_stream *s = NULL;
        c3d_error err;
        REQUIRE(c3d_stream_open_memory(&s, bytes, size, NULL, &err) == C3D_OK);
        float sx[2 * 3 * 3], sr[2 * 3];
        REQUIRE(c3d_stream_read(s, 0, 2, NULL, 0, NULL, 0,
                                &(c3d_stream_out){.xyz = sx, .residual = sr}) == C3D_OK);
        CHECK(isnan(sx[1]) && isnan(sx[3]) && sr[0] == -1.0f && sr[1] == -1.0f);
        CHECK_EQ_DBL(sx[6], 4.0);
        c3d_stream_close(s);

        /* same encoding: byte for byte */
        void *out = NULL;
        size_t n = 0;
        REQUIRE(c3d_save_memory(f, NULL, &out, &n, &err) == C3D_OK);
        CHECK(n == size && memcmp(out, bytes, n) == 0);
        c3d_free(out);
        /* another processor: invalid points */
        c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
        so.processor = proc == C3DGEN_INTEL ? C3D_PROC_MIPS : C3D_PROC_INTEL;
        REQUIRE(c3d_save_memory(f, &so, &out, &n, &err) == C3D_OK);
        c3d_file *back = OPEN_MEM(out, n, NULL);
        if (back != NULL) {
            CHECK_EQ_DBL(c3d_residuals(back)[0], -1.0);
            CHECK_EQ_DBL(c3d_residuals(back)[4], -1.0);
            CHECK_EQ_DBL(c3d_point_word4(back)[0], -1.0);
            CHECK_EQ_DBL(c3d_points(back)[6], 4.0);
            CHECK_EQ_UINT(c3d_diagnostic_count(back), 0);
            c3d_close(back);
        }
        c3d_free(out);
        c3d_close(f);
        free(bytes);
    }
}

static void test_word4_int(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_MIPS, C3DGEN_INT);
    g->point_scale = 0.5;
    gen_minimal(g, 3, 1);
    c3dgen_set_data(g, 1, 3, 0, 0);
    c3dgen_point(g, 0, 0, 10, -20, 30, -32768); /* any negative: invalid */
    c3dgen_point(g, 0, 1, 10, -20, 30, 0x7FFF); /* mask 127, res 255 */
    c3dgen_point(g, 0, 2, -32768, 32767, 0, 0x0003);
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);
    const float *xyz = c3d_points(f), *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
    const uint8_t *cam = c3d_cameras(f);
    if (xyz && res && w4 && cam) {
        CHECK(isnan(xyz[0]));
        CHECK_EQ_DBL(res[0], -1.0);
        CHECK_EQ_DBL(w4[0], -32768.0);
        CHECK_EQ_DBL(xyz[3], 5.0);
        CHECK_EQ_DBL(xyz[4], -10.0);
        CHECK_EQ_DBL(res[1], 255 * 0.5);
        CHECK_EQ_UINT(cam[1], 127);
        CHECK_EQ_DBL(w4[1], 32767.0);
        CHECK_EQ_DBL(xyz[6], -16384.0);
        CHECK_EQ_DBL(xyz[7], 16383.5);
        CHECK_EQ_DBL(res[2], 1.5);
        CHECK_EQ_UINT(cam[2], 0);
    } else {
        CHECK_MSG(0, "point arrays missing");
    }
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Analog formats and scaling                                               */
/* ------------------------------------------------------------------------ */

/* ANALOG group for `channels` channels sampled spf times per frame. */
static void analog_group(c3dgen *g, int channels, int spf, const double *scale,
                         const double *offset, const char *format, double gen)
{
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", channels);
    c3dgen_param_float(g, "ANALOG", "RATE", g->point_rate * spf);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", gen);
    c3dgen_param_floats(g, "ANALOG", "SCALE", channels, scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", channels, offset);
    if (format != NULL) c3dgen_param_string(g, "ANALOG", "FORMAT", format);
}

static void point_group_no_points(c3dgen *g, int frames)
{
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", g->point_rate);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", frames);
}

static void test_analog_unsigned(test_ctx *t)
{
    for (int i = 0; i < 3; i++) {
        c3dgen *g = c3dgen_new(procs[i], C3DGEN_INT);
        point_group_no_points(g, 3);
        const double scale[2] = {0.5, -2.0};
        const double offset[2] = {32768, 40000}; /* stored 0x8000, 0x9C40 */
        analog_group(g, 2, 1, scale, offset, "UNSIGNED", 0.25);
        c3dgen_set_data(g, 3, 0, 2, 1);
        const double samples[3][2] = {{0, 65535}, {32768, 40000}, {65535, 1}};
        for (uint32_t fr = 0; fr < 3; fr++)
            for (uint32_t c = 0; c < 2; c++) c3dgen_analog(g, fr, 0, c, samples[fr][c]);
        c3d_file *f = OPEN_GEN(g);
        c3dgen_free(g);
        if (f == NULL) continue;
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_INT(info.analog_format, C3D_ANALOG_UNSIGNED);
        CHECK_EQ_UINT(info.points, 0);
        CHECK(c3d_points(f) == NULL);
        c3d_channel_scaling sc;
        CHECK_EQ_INT(c3d_analog_scaling(f, 0, &sc), C3D_OK);
        CHECK_EQ_DBL(sc.offset, 32768.0);
        CHECK_EQ_INT(c3d_analog_scaling(f, 1, &sc), C3D_OK);
        CHECK_EQ_DBL(sc.offset, 40000.0);
        const float *raw = c3d_analog_raw(f);
        const double *phys = c3d_analog_physical(f);
        if (raw != NULL && phys != NULL) {
            for (int fr = 0; fr < 3; fr++)
                for (int c = 0; c < 2; c++) {
                    CHECK_EQ_DBL(raw[fr * 2 + c], samples[fr][c]);
                    CHECK_NEAR(phys[fr * 2 + c], (samples[fr][c] - offset[c]) * scale[c] * 0.25,
                               1e-9);
                }
        } else {
            CHECK_MSG(0, "analog arrays missing (%s)", proc_names[i]);
        }
        c3d_close(f);
    }
}

static void test_analog_signed_float(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_DEC, C3DGEN_FLOAT);
    point_group_no_points(g, 2);
    const double scale[1] = {0.01};
    const double offset[1] = {-100};
    analog_group(g, 1, 2, scale, offset, NULL, 2.0);
    c3dgen_set_data(g, 2, 0, 1, 2);
    c3dgen_analog(g, 0, 0, 0, -32768);
    c3dgen_analog(g, 0, 1, 0, 1024.5);
    c3dgen_analog(g, 1, 0, 0, 0);
    c3dgen_analog(g, 1, 1, 0, 32767);
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);
    c3d_info info;
    c3d_file_info(f, &info);
    CHECK_EQ_INT(info.analog_format, C3D_ANALOG_SIGNED);
    CHECK_EQ_UINT(info.samples_per_frame, 2);
    CHECK_EQ_UINT(c3d_analog_samples(f), 4);
    const float *raw = c3d_analog_raw(f);
    const double *phys = c3d_analog_physical(f);
    if (raw != NULL && phys != NULL) {
        const double want[4] = {-32768, 1024.5, 0, 32767};
        for (int s = 0; s < 4; s++) {
            CHECK_EQ_DBL(raw[s], want[s]);
            CHECK_NEAR(phys[s], (want[s] + 100) * (double)0.01f * 2.0, 1e-9);
        }
    } else {
        CHECK_MSG(0, "analog arrays missing");
    }
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* More than 255 points and channels: LABELS2, SCALE2, ...                  */
/* ------------------------------------------------------------------------ */

static void add_names(c3dgen *g, const char *group, const char *param, const char *fmt, int first,
                      int n)
{
    char(*buf)[12] = calloc((size_t)n, sizeof *buf);
    const char **ptr = calloc((size_t)n, sizeof *ptr);
    if (buf == NULL || ptr == NULL) abort();
    for (int i = 0; i < n; i++) {
        snprintf(buf[i], sizeof buf[i], fmt, first + i + 1);
        ptr[i] = buf[i];
    }
    c3dgen_param_strings(g, group, param, n, (const char *const *)ptr, 0);
    free(ptr);
    free(buf);
}

static void test_continuation_parameters(test_ctx *t)
{
    enum { NP = 300, NC = 260 };
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    g->point_scale = 1.0;
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", NP);
    c3dgen_param_float(g, "POINT", "SCALE", 1.0);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 2);
    add_names(g, "POINT", "LABELS", "M%03d", 0, 255);
    add_names(g, "POINT", "DESCRIPTIONS", "desc %d", 0, 255);
    add_names(g, "POINT", "LABELS2", "M%03d", 255, NP - 255);
    add_names(g, "POINT", "DESCRIPTIONS2", "desc %d", 255, NP - 255);

    double scale[255], offset[255];
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", NC);
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 1.0);
    for (int i = 0; i < 255; i++) {
        scale[i] = 1.0;
        offset[i] = 0;
    }
    c3dgen_param_floats(g, "ANALOG", "SCALE", 255, scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 255, offset);
    for (int i = 0; i < NC - 255; i++) {
        scale[i] = 0.5 * (i + 1);
        offset[i] = 10 * (i + 1);
    }
    c3dgen_param_floats(g, "ANALOG", "SCALE2", NC - 255, scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET2", NC - 255, offset);
    add_names(g, "ANALOG", "LABELS", "A%03d", 0, 255);
    add_names(g, "ANALOG", "LABELS2", "A%03d", 255, NC - 255);
    add_names(g, "ANALOG", "UNITS", "u%d", 0, 255);
    add_names(g, "ANALOG", "UNITS2", "u%d", 255, NC - 255);

    c3dgen_set_data(g, 2, NP, NC, 1);
    for (uint32_t fr = 0; fr < 2; fr++) {
        for (uint32_t p = 0; p < NP; p++) c3dgen_point(g, fr, p, p, fr, 1, 1);
        for (uint32_t c = 0; c < NC; c++) c3dgen_analog(g, fr, 0, c, 100 + c + fr);
    }
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);
    CHECK_EQ_STR(c3d_point_label(f, 254), "M255");
    CHECK_EQ_STR(c3d_point_label(f, 255), "M256");
    CHECK_EQ_STR(c3d_point_label(f, 299), "M300");
    CHECK(c3d_point_label(f, 300) == NULL);
    CHECK_EQ_STR(c3d_point_description(f, 280), "desc 281");
    CHECK_EQ_INT(c3d_point_index(f, "m290"), 289);
    CHECK_EQ_STR(c3d_analog_label(f, 259), "A260");
    CHECK_EQ_STR(c3d_analog_unit(f, 256), "u257");
    CHECK_EQ_INT(c3d_analog_index(f, "A256"), 255);
    c3d_channel_scaling sc;
    CHECK_EQ_INT(c3d_analog_scaling(f, 257, &sc), C3D_OK);
    CHECK_EQ_DBL(sc.scale, 1.5);
    CHECK_EQ_DBL(sc.offset, 30.0);
    CHECK_EQ_INT(c3d_analog_scaling(f, 10, &sc), C3D_OK);
    CHECK_EQ_DBL(sc.scale, 1.0);
    const float *xyz = c3d_points(f);
    if (xyz != NULL) {
        CHECK_EQ_DBL(xyz[(NP + 299) * 3], 299.0);
        CHECK_EQ_DBL(xyz[(NP + 299) * 3 + 1], 1.0);
    }
    const double *phys = c3d_analog_physical(f);
    if (phys != NULL) {
        CHECK_NEAR(phys[NC + 257], (100.0 + 257 + 1 - 30) * 1.5, 1e-9);
        CHECK_NEAR(phys[NC + 3], 100.0 + 3 + 1, 1e-9);
    }
    CHECK_NO_DIAG(f, C3D_DIAG_LABEL_GENERATED);
    c3d_close(f);
}

static void test_generated_labels(test_ctx *t)
{
    /* 12 points with 2 labels (one blank), 3 channels without labels */
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 12);
    c3dgen_param_float(g, "POINT", "SCALE", 0.1);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 1);
    const char *const two[2] = {"A", "  "}; /* second is blank */
    c3dgen_param_strings(g, "POINT", "LABELS", 2, two, 2);
    const double ones[3] = {1, 1, 1}, zeros[3] = {0, 0, 0};
    analog_group(g, 3, 1, ones, zeros, NULL, 1.0);
    c3dgen_set_data(g, 1, 12, 3, 1);
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);
    CHECK_EQ_STR(c3d_point_label(f, 0), "A");
    CHECK_EQ_STR(c3d_point_label(f, 1), "POINT2");
    CHECK_EQ_STR(c3d_point_label(f, 11), "POINT12");
    CHECK_EQ_STR(c3d_analog_label(f, 2), "ANALOG3");
    CHECK_DIAG(f, C3D_DIAG_LABEL_GENERATED);
    CHECK_EQ_INT(c3d_point_index(f, "POINT12"), 11);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Frame counts                                                             */
/* ------------------------------------------------------------------------ */

/* 1 point, frame f stored as x = f % 30000. */
static c3dgen *frames_file(int proc, uint32_t frames)
{
    c3dgen *g = c3dgen_new(proc, C3DGEN_INT);
    g->point_scale = 1.0;
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 1);
    c3dgen_param_float(g, "POINT", "SCALE", 1.0);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_set_data(g, frames, 1, 0, 0);
    for (uint32_t fr = 0; fr < frames; fr++) c3dgen_point(g, fr, 0, fr % 30000, 1, 2, 0);
    return g;
}

static void check_frames(test_ctx *t, c3dgen *g, uint32_t want, const char *what)
{
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", 0);
    c3d_file *f = OPEN_GEN(g);
    if (f == NULL) {
        fprintf(stderr, "  (%s)\n", what);
        return;
    }
    c3d_info info;
    c3d_file_info(f, &info);
    int before = t->failures;
    CHECK_EQ_UINT(info.frames, want);
    CHECK_EQ_UINT(info.frames_declared, want);
    CHECK_EQ_UINT(info.last_frame, info.first_frame + want - 1);
    const float *xyz = c3d_points(f);
    CHECK(xyz != NULL);
    if (xyz != NULL && info.frames == want)
        CHECK_EQ_DBL(xyz[(size_t)(want - 1) * 3], (double)((want - 1) % 30000));
    CHECK_NO_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
    if (t->failures != before) fprintf(stderr, "  (%s)\n", what);
    c3d_close(f);
}

static void test_frames_float(test_ctx *t)
{
    c3dgen *g = frames_file(C3DGEN_MIPS, 7);
    c3dgen_param_float(g, "POINT", "FRAMES", 7.0);
    check_frames(t, g, 7, "POINT:FRAMES as float");
    c3dgen_free(g);
}

static void test_frames_long_frames(test_ctx *t)
{
    c3dgen *g = frames_file(C3DGEN_INTEL, 70000);
    c3dgen_param_int(g, "POINT", "FRAMES", 65535); /* int16 -1 read unsigned */
    c3dgen_param_float(g, "POINT", "LONG_FRAMES", 70000.0);
    check_frames(t, g, 70000, "FRAMES 65535 + LONG_FRAMES");
    c3dgen_free(g);
}

static void test_frames_trial_fields(test_ctx *t)
{
    c3dgen *g = frames_file(C3DGEN_DEC, 70000);
    c3dgen_param_int(g, "POINT", "FRAMES", 65535);
    c3dgen_group(g, 3, "TRIAL", "");
    /* first 1, last 70000 = 1 * 65536 + 4464: low word first */
    const double start[2] = {1, 0}, end[2] = {4464, 1};
    c3dgen_param_ints(g, "TRIAL", "ACTUAL_START_FIELD", 2, start);
    c3dgen_param_ints(g, "TRIAL", "ACTUAL_END_FIELD", 2, end);
    check_frames(t, g, 70000, "FRAMES 65535 + TRIAL fields");
    c3dgen_free(g);
}

static void test_frames_65535_alone(test_ctx *t)
{
    c3dgen *g = frames_file(C3DGEN_INTEL, 65535);
    c3dgen_param_int(g, "POINT", "FRAMES", 65535);
    check_frames(t, g, 65535, "FRAMES 65535 alone");
    c3dgen_free(g);
}

static void test_frames_unsigned_int16(test_ctx *t)
{
    c3dgen *g = frames_file(C3DGEN_MIPS, 40000);
    c3dgen_param_int(g, "POINT", "FRAMES", 40000); /* negative as int16 */
    check_frames(t, g, 40000, "FRAMES 40000 as int16");
    c3dgen_free(g);
}

/* ------------------------------------------------------------------------ */
/* Truncation, gaps, missing DATA_START                                     */
/* ------------------------------------------------------------------------ */

static void test_truncated_data(test_ctx *t)
{
    c3dgen *g = example_new(C3DGEN_INTEL, C3DGEN_INT);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    const c3dgen_layout *L = c3dgen_get_layout(g);
    size_t cut = (size_t)(L->data_offset + 6 * L->frame_bytes);
    c3d_file *f = OPEN_MEM(bytes, cut, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(info.frames, 6);
        CHECK_EQ_UINT(info.frames_declared, 10);
        CHECK_EQ_UINT(info.last_frame, 6);
        CHECK_EQ_UINT(c3d_analog_samples(f), 24);
        CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
        const float *xyz = c3d_points(f);
        if (xyz != NULL) CHECK_NEAR(xyz[(5 * 3 + 1) * 3], example_x(1, 5), 1e-3);
        const float *raw = c3d_analog_raw(f);
        if (raw != NULL) CHECK_EQ_DBL(raw[23 * 2], (double)example_analog_raw(0, 23));
    }
    c3d_close(f);
    /* cut inside frame 7: at least the 6 whole frames, at most 7 */
    f = OPEN_MEM(bytes, cut + 5, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK(info.frames == 6 || info.frames == 7);
        CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
    }
    c3d_close(f);
    /* no data at all */
    f = OPEN_MEM(bytes, (size_t)L->data_offset, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(info.frames, 0);
        CHECK(c3d_points(f) == NULL);
        CHECK(c3d_analog_raw(f) == NULL);
        CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

static void test_gap_blocks_before_data(test_ctx *t)
{
    c3dgen *g = example_new(C3DGEN_MIPS, C3DGEN_FLOAT);
    g->gap_blocks = 3;
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    /* junk in the private blocks must not be read as data */
    size_t gap_start = (size_t)(c3dgen_get_layout(g)->data_start - 4) * 512;
    memset(bytes + gap_start, 0x7E, 3 * 512);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(info.data_start, 2 + 2 + 3);
        check_example_points(t, f);
        check_example_analog(t, f);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

static void test_missing_data_start(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 1);
    c3dgen_param_float(g, "POINT", "SCALE", 0.1);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_int(g, "POINT", "FRAMES", 2);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", 0);
    g->gap_blocks = 1;
    c3dgen_set_data(g, 2, 1, 0, 0);
    c3dgen_point(g, 1, 0, 10, 20, 30, 0);
    c3d_file *f = OPEN_GEN(g);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(info.data_start, 4); /* header word 9 */
        CHECK_DIAG(f, C3D_DIAG_MISSING_PARAM);
        const float *xyz = c3d_points(f);
        if (xyz != NULL) CHECK_NEAR(xyz[3 + 2], 3.0, 1e-5);
    }
    c3d_close(f);
    c3dgen_free(g);
}

/* ------------------------------------------------------------------------ */
/* Three doors, one core                                                    */
/* ------------------------------------------------------------------------ */

typedef struct mem_io {
    const uint8_t *data;
    size_t size, pos;
    size_t chunk;     /* hand out at most this many bytes a read, 0 = all */
    int fail_read_at; /* fail the n-th read (1-based), 0 = never */
    int fail_seek;
    int fail_size;
    int reads;
} mem_io;

static int64_t mem_read(void *ctx, void *buf, size_t n)
{
    mem_io *m = ctx;
    m->reads++;
    if (m->fail_read_at && m->reads >= m->fail_read_at) return -1;
    size_t left = m->pos < m->size ? m->size - m->pos : 0;
    if (n > left) n = left;
    if (m->chunk && n > m->chunk) n = m->chunk;
    memcpy(buf, m->data + m->pos, n);
    m->pos += n;
    return (int64_t)n;
}

static int mem_seek(void *ctx, uint64_t offset)
{
    mem_io *m = ctx;
    if (m->fail_seek || offset > m->size) return -1;
    m->pos = (size_t)offset;
    return 0;
}

static int64_t mem_size(void *ctx)
{
    mem_io *m = ctx;
    return m->fail_size ? -1 : (int64_t)m->size;
}

static void compare_files(test_ctx *t, const c3d_file *a, const c3d_file *b, const char *what)
{
    int before = t->failures;
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    CHECK_EQ_MEM(&ia, &ib, sizeof ia);
    CHECK_EQ_MEM(c3d_file_header(a)->raw, c3d_file_header(b)->raw, 512);
    CHECK_EQ_UINT(c3d_param_count(a), c3d_param_count(b));
    CHECK_EQ_UINT(c3d_group_count(a), c3d_group_count(b));
    CHECK_EQ_UINT(c3d_diagnostic_count(a), c3d_diagnostic_count(b));
    CHECK_EQ_UINT(c3d_event_count(a), c3d_event_count(b));
    size_t np = (size_t)ia.frames * ia.points;
    size_t na = (size_t)c3d_analog_samples(a) * ia.analog_channels;
    if (c3d_points(a) && c3d_points(b)) {
        CHECK_EQ_MEM(c3d_points(a), c3d_points(b), np * 3 * sizeof(float));
        CHECK_EQ_MEM(c3d_residuals(a), c3d_residuals(b), np * sizeof(float));
        CHECK_EQ_MEM(c3d_cameras(a), c3d_cameras(b), np);
        CHECK_EQ_MEM(c3d_point_word4(a), c3d_point_word4(b), np * sizeof(float));
    } else {
        CHECK(c3d_points(a) == NULL && c3d_points(b) == NULL);
    }
    if (c3d_analog_raw(a) && c3d_analog_raw(b)) {
        CHECK_EQ_MEM(c3d_analog_raw(a), c3d_analog_raw(b), na * sizeof(float));
        CHECK_EQ_MEM(c3d_analog_physical(a), c3d_analog_physical(b), na * sizeof(double));
    }
    for (size_t i = 0; i < c3d_param_count(a) && i < c3d_param_count(b); i++) {
        const c3d_param *pa = c3d_param_at(a, i), *pb = c3d_param_at(b, i);
        CHECK_EQ_STR(c3d_param_name(pa), c3d_param_name(pb));
        CHECK_EQ_UINT(c3d_param_data_size(pa), c3d_param_data_size(pb));
        if (c3d_param_data_size(pa) == c3d_param_data_size(pb) && c3d_param_data_size(pa))
            CHECK_EQ_MEM(c3d_param_data(pa), c3d_param_data(pb), c3d_param_data_size(pa));
    }
    if (t->failures != before) fprintf(stderr, "  (%s)\n", what);
}

static void test_memory_path_io_identical(test_ctx *t)
{
    char path[64];
    snprintf(path, sizeof path, "test_data_%ld.c3d", (long)getpid());
    const int storages[2] = {C3DGEN_INT, C3DGEN_FLOAT};
    for (int i = 0; i < 3; i++) {
        for (int k = 0; k < 2; k++) {
            size_t size;
            uint8_t *bytes = example_bytes(procs[i], storages[k], &size);
            /* a truncated copy too, so diagnostics are compared */
            size_t sizes[2] = {size, size - 300};
            for (int s = 0; s < 2; s++) {
                c3d_file *fm = OPEN_MEM(bytes, sizes[s], NULL);
                REQUIRE(c3dgen_write_file(path, bytes, sizes[s]) == 0);
                c3d_file *fp = NULL;
                c3d_error err;
                CHECK_EQ_INT(c3d_open_path(&fp, path, NULL, &err), C3D_OK);
                mem_io m = {bytes, sizes[s], 0, 0, 0, 0, 0, 0};
                c3d_io io = {mem_read, mem_seek, mem_size, &m};
                c3d_file *fi = NULL;
                CHECK_EQ_INT(c3d_open_io(&fi, &io, NULL, &err), C3D_OK);
                if (fm && fp && fi) {
                    compare_files(t, fm, fp, "memory vs path");
                    compare_files(t, fm, fi, "memory vs io");
                }
                c3d_close(fm);
                c3d_close(fp);
                c3d_close(fi);
            }
            free(bytes);
        }
    }
    remove(path);
}

/* read() may return fewer bytes than asked, like read(2). */
static void test_io_short_reads(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_MIPS, C3DGEN_INT, &size);
    c3d_file *fm = OPEN_MEM(bytes, size, NULL);
    mem_io m = {bytes, size, 0, 7, 0, 0, 0, 0};
    c3d_io io = {mem_read, mem_seek, mem_size, &m};
    c3d_file *fi = NULL;
    c3d_error err;
    CHECK_EQ_INT(c3d_open_io(&fi, &io, NULL, &err), C3D_OK);
    if (fm && fi) compare_files(t, fm, fi, "memory vs io with 7-byte reads");
    c3d_close(fm);
    c3d_close(fi);
    free(bytes);
}

static void test_io_failures(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_INTEL, C3DGEN_INT, &size);
    /* fail the n-th read, n = 1, 2, ... until the open no longer needs it */
    int failed = 0;
    for (int n = 1; n <= 200; n++) {
        mem_io m = {bytes, size, 0, 100, n, 0, 0, 0};
        c3d_io io = {mem_read, mem_seek, mem_size, &m};
        c3d_file *f = NULL;
        c3d_error err;
        memset(&err, 0, sizeof err);
        c3d_status st = c3d_open_io(&f, &io, NULL, &err);
        if (st == C3D_OK) {
            c3d_close(f);
            break;
        }
        failed++;
        CHECK_MSG(st == C3D_ERR_IO, "read %d failing: status %s", n, c3d_strerror(st));
        CHECK(f == NULL);
        CHECK_EQ_INT(err.code, st);
        CHECK(err.message != NULL && err.message[0] != '\0');
    }
    CHECK(failed >= 1);
    /* a failing size() */
    mem_io m2 = {bytes, size, 0, 0, 0, 0, 1, 0};
    c3d_io io2 = {mem_read, mem_seek, mem_size, &m2};
    c3d_file *f = (c3d_file *)&m2;
    c3d_error err;
    CHECK_EQ_INT(c3d_open_io(&f, &io2, NULL, &err), C3D_ERR_IO);
    CHECK(f == NULL);
    CHECK_EQ_INT(err.code, C3D_ERR_IO);
    /* a failing seek(): an error if the reader seeks at all */
    mem_io m3 = {bytes, size, 0, 0, 0, 1, 0, 0};
    c3d_io io3 = {mem_read, mem_seek, mem_size, &m3};
    c3d_status st = c3d_open_io(&f, &io3, NULL, &err);
    CHECK(st == C3D_OK || st == C3D_ERR_IO);
    c3d_close(f);
    /* all three callbacks are required */
    c3d_io incomplete = {mem_read, NULL, mem_size, &m3};
    f = (c3d_file *)&m3;
    CHECK_EQ_INT(c3d_open_io(&f, &incomplete, NULL, &err), C3D_ERR_INVALID_ARG);
    CHECK(f == NULL);
    free(bytes);
}

/* ------------------------------------------------------------------------ */
/* Allocator                                                                */
/* ------------------------------------------------------------------------ */

typedef struct counting_alloc {
    long live;      /* blocks not yet freed */
    long calls;     /* malloc + realloc calls */
    long fail_at;   /* fail the n-th call (1-based), 0 = never */
    long bad_frees; /* frees of pointers we never handed out */
} counting_alloc;

static void *ca_malloc(void *ctx, size_t size)
{
    counting_alloc *a = ctx;
    a->calls++;
    if (a->fail_at && a->calls == a->fail_at) return NULL;
    void *p = malloc(size ? size : 1);
    if (p != NULL) a->live++;
    return p;
}

static void ca_free(void *ctx, void *ptr)
{
    counting_alloc *a = ctx;
    if (ptr == NULL) return;
    if (a->live <= 0) a->bad_frees++;
    a->live--;
    free(ptr);
}

static void *ca_realloc(void *ctx, void *ptr, size_t size)
{
    counting_alloc *a = ctx;
    if (ptr == NULL) return ca_malloc(ctx, size);
    a->calls++;
    if (a->fail_at && a->calls == a->fail_at) return NULL;
    return realloc(ptr, size ? size : 1);
}

static void test_custom_allocator(test_ctx *t)
{
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_DEC, C3DGEN_FLOAT, &size);
    counting_alloc a = {0, 0, 0, 0};
    c3d_allocator al = {ca_malloc, ca_realloc, ca_free, &a};
    c3d_open_options opt = {sizeof(c3d_open_options), &al, 0};
    c3d_file *f = OPEN_MEM(bytes, size, &opt);
    CHECK(a.calls > 0);
    CHECK(a.live > 0);
    if (f != NULL) {
        check_example_points(t, f);
        c3d_close(f);
    }
    CHECK_EQ_INT(a.live, 0);
    CHECK_EQ_INT(a.bad_frees, 0);
    long needed = a.calls;

    /* Out of memory at every allocation in turn: an error, no leak. */
    int successes = 0;
    for (long n = 1; n <= needed; n++) {
        counting_alloc b = {0, 0, n, 0};
        c3d_allocator bl = {ca_malloc, ca_realloc, ca_free, &b};
        c3d_open_options bopt = {sizeof(c3d_open_options), &bl, 0};
        c3d_file *g = NULL;
        c3d_error err;
        c3d_status st = c3d_open_memory(&g, bytes, size, &bopt, &err);
        if (st == C3D_OK) {
            successes++; /* an allocation the reader could do without */
            c3d_close(g);
        } else {
            CHECK_MSG(st == C3D_ERR_NOMEM, "alloc %ld failing: status %s", n, c3d_strerror(st));
            CHECK(g == NULL);
            CHECK_EQ_INT(err.code, C3D_ERR_NOMEM);
        }
        CHECK_MSG(b.live == 0, "alloc %ld failing: %ld blocks leaked", n, b.live);
        CHECK_EQ_INT(b.bad_frees, 0);
    }
    CHECK(successes < needed);
    free(bytes);
}

static void test_close_null_and_bad_args(test_ctx *t)
{
    c3d_close(NULL);
    c3d_info info;
    CHECK_EQ_INT(c3d_file_info(NULL, &info), C3D_ERR_INVALID_ARG);
    CHECK(c3d_points(NULL) == NULL);
    CHECK_EQ_UINT(c3d_diagnostic_count(NULL), 0);
    CHECK(c3d_find_param(NULL, "POINT:USED") == NULL);
    size_t size;
    uint8_t *bytes = example_bytes(C3DGEN_INTEL, C3DGEN_INT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    free(bytes);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_file_info(f, NULL), C3D_ERR_INVALID_ARG);
    c3d_diagnostic d;
    CHECK(c3d_diagnostic_at(f, 0, &d) != C3D_OK); /* none in the example */
    CHECK(c3d_find_param(f, NULL) == NULL);
    c3d_close(f);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_example_all_encodings);
    TEST_RUN(&t, test_copy_out);
    TEST_RUN(&t, test_events);
    TEST_RUN(&t, test_word4_float);
    TEST_RUN(&t, test_word4_int);
    TEST_RUN(&t, test_nonfinite_points_invalid);
    TEST_RUN(&t, test_analog_unsigned);
    TEST_RUN(&t, test_analog_signed_float);
    TEST_RUN(&t, test_continuation_parameters);
    TEST_RUN(&t, test_generated_labels);
    TEST_RUN(&t, test_frames_float);
    TEST_RUN(&t, test_frames_long_frames);
    TEST_RUN(&t, test_frames_trial_fields);
    TEST_RUN(&t, test_frames_65535_alone);
    TEST_RUN(&t, test_frames_unsigned_int16);
    TEST_RUN(&t, test_truncated_data);
    TEST_RUN(&t, test_gap_blocks_before_data);
    TEST_RUN(&t, test_missing_data_start);
    TEST_RUN(&t, test_memory_path_io_identical);
    TEST_RUN(&t, test_io_short_reads);
    TEST_RUN(&t, test_io_failures);
    TEST_RUN(&t, test_custom_allocator);
    TEST_RUN(&t, test_close_null_and_bad_args);
    return test_finish(&t);
}
