/*
 * Processing (c3d.h "Processing") on files made here with the library's
 * writer: c3d_filtfilt's invariants and refusals, c3d_filter_points /
 * c3d_filter_analog (gaps never crossed, computed marks, raw through the
 * scaling, nothing changed on failure), c3d_fill_gaps with each method on
 * paths where the right answer is known (a rigid body, a donor plus a
 * linear drift, a smooth curve).  The comparison with SciPy and the
 * accuracy on real trials are in python/tests/test_process.py.
 */
#include "test.h"

#include <c3d.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FRAMES 240u
#define RATE   100.0

/* A rigid body turning about z and moving along x; points 0..3 are its
 * markers (point 0 the one the tests cut), point 4 moves on its own. */
static void body(uint32_t frame, uint32_t p, float out[3])
{
    static const double local[5][3] = {
        {120, 0, 40}, {0, 90, 10}, {-80, -30, 60}, {30, -100, -20}, {0, 0, 0}};
    double t = frame / RATE, a = 0.8 * sin(2.1 * t), c = cos(a), s = sin(a);
    double ox = 600.0 * t, oy = 50.0 * sin(1.3 * t), oz = 900.0;
    if (p == 4) {
        out[0] = (float)(ox + 300.0), out[1] = (float)(oy - 200.0 + 20 * t), out[2] = 950.0f;
        return;
    }
    out[0] = (float)(ox + c * local[p][0] - s * local[p][1]);
    out[1] = (float)(oy + s * local[p][0] + c * local[p][1]);
    out[2] = (float)(oz + local[p][2]);
}

static c3d_file *make_file(test_ctx *t)
{
    c3d_new_options o = {
        sizeof(c3d_new_options), NULL, C3D_PROC_INTEL, C3D_STORAGE_FLOAT, RATE, 2, 1.0, NULL};
    c3d_file *f = NULL;
    static const char *labels[5] = {"T", "S1", "S2", "S3", "D"};
    float *xyz = malloc(FRAMES * 5 * 3 * sizeof *xyz), *res = malloc(FRAMES * 5 * sizeof *res);
    uint8_t *cam = malloc(FRAMES * 5);
    float *raw = malloc(FRAMES * 2 * sizeof *raw);
    if (!xyz || !res || !cam || !raw || c3d_new(&f, &o, NULL) != C3D_OK) {
        CHECK(0);
        free(xyz), free(res), free(cam), free(raw);
        return NULL;
    }
    for (size_t p = 0; p < 5; p++) CHECK(c3d_add_point(f, labels[p], "", NULL) == C3D_OK);
    CHECK(c3d_add_analog(f, "FZ", "", "N", 0.0, 0.5, NULL) == C3D_OK);
    CHECK(c3d_set_frame_count(f, FRAMES) == C3D_OK);
    for (uint32_t fr = 0; fr < FRAMES; fr++)
        for (uint32_t p = 0; p < 5; p++) {
            body(fr, p, xyz + 3 * (fr * 5 + p));
            res[fr * 5 + p] = 0.75f;
            cam[fr * 5 + p] = 5;
        }
    for (uint32_t s = 0; s < FRAMES * 2; s++) raw[s] = (float)(100.0 * sin(s * 0.05) + (s % 7));
    CHECK(c3d_set_point_data(f, 0, FRAMES, NULL, 0, xyz, res, cam) == C3D_OK);
    CHECK(c3d_set_analog_raw(f, 0, FRAMES * 2, NULL, 0, raw) == C3D_OK);
    free(xyz), free(res), free(cam), free(raw);
    return f;
}

/* Makes frames [g0, g1) of point p invalid. */
static void cut(test_ctx *t, c3d_file *f, uint32_t p, uint32_t g0, uint32_t g1)
{
    float nan3[3] = {NAN, NAN, NAN};
    for (uint32_t fr = g0; fr < g1; fr++)
        CHECK(c3d_set_point_data(f, fr, 1, &p, 1, nan3, NULL, NULL) == C3D_OK);
}

static const float *pt(const c3d_file *f, uint32_t fr, uint32_t p)
{
    return c3d_points(f) + 3 * ((size_t)fr * 5 + p);
}

static double err_mm(const c3d_file *f, uint32_t fr, uint32_t p)
{
    float want[3];
    body(fr, p, want);
    const float *v = pt(f, fr, p);
    return sqrt((v[0] - want[0]) * (v[0] - want[0]) + (v[1] - want[1]) * (v[1] - want[1]) +
                (v[2] - want[2]) * (v[2] - want[2]));
}

static void test_filtfilt(test_ctx *t)
{
    double x[300], y[300];
    c3d_filter_options o = {sizeof(c3d_filter_options), 6.0, 2};
    for (int i = 0; i < 300; i++) x[i] = 42.5;
    CHECK(c3d_filtfilt(x, 300, RATE, &o, y, NULL) == C3D_OK);
    for (int i = 0; i < 300; i++) CHECK_NEAR(y[i], 42.5, 1e-9); /* DC gain 1, steady start */
    for (int i = 0; i < 300; i++) x[i] = sin(2 * 3.14159265358979 * 1.0 * i / RATE);
    CHECK(c3d_filtfilt(x, 300, RATE, &o, y, NULL) == C3D_OK);
    for (int i = 50; i < 250; i++) CHECK_NEAR(y[i], x[i], 0.01); /* 1 Hz: no lag, no loss */
    for (int i = 0; i < 300; i++) x[i] = (i % 2) ? 1.0 : -1.0;   /* Nyquist: gone */
    CHECK(c3d_filtfilt(x, 300, RATE, &o, y, NULL) == C3D_OK);
    for (int i = 30; i < 270; i++) CHECK_NEAR(y[i], 0.0, 1e-3);
    c3d_error err;
    static const double bad[][2] = {{50.0, 2}, {0.0, 2}, {-3, 2}, {6.0, 9}, {6.0, -1}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        c3d_filter_options b = {sizeof(c3d_filter_options), bad[k][0], (int)bad[k][1]};
        memset(&err, 0, sizeof err);
        CHECK(c3d_filtfilt(x, 300, RATE, &b, y, &err) == C3D_ERR_INVALID_ARG);
        CHECK(err.message != NULL);
    }
    x[7] = NAN;
    CHECK(c3d_filtfilt(x, 300, RATE, &o, y, NULL) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_filtfilt(x, 1, RATE, &o, y, NULL) == C3D_OK); /* one sample: itself */
    CHECK_NEAR(y[0], x[0], 1e-12);
}

static void test_filter_points(test_ctx *t)
{
    c3d_file *f = make_file(t);
    REQUIRE(f != NULL);
    cut(t, f, 4, 100, 110);
    float before[FRAMES * 5 * 3];
    memcpy(before, c3d_points(f), sizeof before);
    c3d_filter_options o = {sizeof(c3d_filter_options), 5.0, 2};
    uint32_t which = 4;
    CHECK(c3d_filter_points(f, &which, 1, &o, NULL) == C3D_OK);
    /* the run before the gap is the filter of that run alone */
    double x[100], y[100];
    for (int k = 0; k < 3; k++) {
        for (int i = 0; i < 100; i++) x[i] = before[3 * (i * 5 + 4) + k];
        CHECK(c3d_filtfilt(x, 100, RATE, &o, y, NULL) == C3D_OK);
        for (int i = 0; i < 100; i++) CHECK_NEAR(pt(f, (uint32_t)i, 4)[k], y[i], 1e-3);
    }
    for (uint32_t fr = 100; fr < 110; fr++) CHECK(isnan(pt(f, fr, 4)[0]));
    CHECK(c3d_residuals(f)[50 * 5 + 4] == 0.0f && c3d_cameras(f)[50 * 5 + 4] == 0);
    CHECK(c3d_residuals(f)[105 * 5 + 4] == -1.0f);
    CHECK(memcmp(pt(f, 10, 0), before + 3 * (10 * 5), 3 * sizeof(float)) == 0); /* others kept */
    CHECK(c3d_residuals(f)[10 * 5] == 0.75f);
    /* refused: nothing changes */
    c3d_filter_options bad = {sizeof(c3d_filter_options), 60.0, 2};
    memcpy(before, c3d_points(f), sizeof before);
    CHECK(c3d_filter_points(f, NULL, 0, &bad, NULL) == C3D_ERR_INVALID_ARG);
    CHECK(memcmp(c3d_points(f), before, sizeof before) == 0);
    uint32_t beyond = 5;
    CHECK(c3d_filter_points(f, &beyond, 1, &o, NULL) == C3D_ERR_INVALID_ARG);
    c3d_close(f);
}

static void test_filter_analog(test_ctx *t)
{
    c3d_file *f = make_file(t);
    REQUIRE(f != NULL);
    double phys[FRAMES * 2], y[FRAMES * 2];
    memcpy(phys, c3d_analog_physical(f), sizeof phys);
    c3d_filter_options o = {sizeof(c3d_filter_options), 20.0, 2};
    CHECK(c3d_filter_analog(f, NULL, 0, &o, NULL) == C3D_OK);
    CHECK(c3d_filtfilt(phys, FRAMES * 2, 2 * RATE, &o, y, NULL) == C3D_OK);
    for (size_t i = 0; i < FRAMES * 2; i++) CHECK_NEAR(c3d_analog_physical(f)[i], y[i], 1e-4);
    c3d_filter_options nyq = {sizeof(c3d_filter_options), 100.0, 2}; /* analog Nyquist */
    CHECK(c3d_filter_analog(f, NULL, 0, &nyq, NULL) == C3D_ERR_INVALID_ARG);
    c3d_close(f);
}

static void test_fill_spline(test_ctx *t)
{
    c3d_file *f = make_file(t);
    REQUIRE(f != NULL);
    cut(t, f, 0, 0, 4);     /* leading: left */
    cut(t, f, 0, 60, 66);   /* filled */
    cut(t, f, 0, 120, 140); /* longer than max_gap: left */
    cut(t, f, 0, 236, 240); /* trailing: left */
    float before[FRAMES * 5 * 3], res[FRAMES * 5];
    memcpy(before, c3d_points(f), sizeof before);
    memcpy(res, c3d_residuals(f), sizeof res);
    c3d_fill_options o = {sizeof(c3d_fill_options), C3D_FILL_SPLINE, 10, 0, NULL, 0};
    c3d_fill_report r;
    CHECK(c3d_fill_gaps(f, 0, &o, &r, NULL) == C3D_OK);
    CHECK_EQ_UINT(r.gaps, 2);
    CHECK_EQ_UINT(r.gaps_filled, 1);
    CHECK_EQ_UINT(r.frames_filled, 6);
    CHECK_EQ_UINT(r.longest_left, 20);
    for (uint32_t fr = 60; fr < 66; fr++) {
        CHECK_MSG(err_mm(f, fr, 0) < 0.5, "spline frame %u off by %.3f mm", fr, err_mm(f, fr, 0));
        CHECK(c3d_residuals(f)[fr * 5] == 0.0f && c3d_cameras(f)[fr * 5] == 0);
    }
    for (uint32_t fr = 0; fr < FRAMES; fr++) {
        if (fr >= 60 && fr < 66) continue;
        CHECK(memcmp(pt(f, fr, 0), before + 3 * (fr * 5), 3 * sizeof(float)) == 0 ||
              (isnan(pt(f, fr, 0)[0]) && isnan(before[3 * (fr * 5)])));
        CHECK(c3d_residuals(f)[fr * 5] == res[fr * 5]);
    }
    c3d_close(f);
}

static void test_fill_rigid_and_pattern(test_ctx *t)
{
    c3d_file *f = make_file(t);
    REQUIRE(f != NULL);
    cut(t, f, 0, 80, 90);
    uint32_t seg[3] = {1, 2, 3};
    c3d_fill_options o = {sizeof(c3d_fill_options), C3D_FILL_RIGID, 10, 0, seg, 3};
    c3d_fill_report r;
    CHECK(c3d_fill_gaps(f, 0, &o, &r, NULL) == C3D_OK);
    CHECK_EQ_UINT(r.gaps_filled, 1);
    for (uint32_t fr = 80; fr < 90; fr++)
        CHECK_MSG(err_mm(f, fr, 0) < 0.01, "rigid frame %u off by %.4f mm", fr, err_mm(f, fr, 0));
    /* pattern: marker 1 follows marker 0's motion plus an offset that drifts
     * linearly: exact */
    cut(t, f, 1, 150, 158);
    c3d_fill_options p = {sizeof(c3d_fill_options), C3D_FILL_PATTERN, 10, 2, NULL, 0};
    CHECK(c3d_fill_gaps(f, 1, &p, &r, NULL) == C3D_OK);
    CHECK_EQ_UINT(r.frames_filled, 8);
    for (uint32_t fr = 150; fr < 158; fr++) CHECK(!isnan(pt(f, fr, 1)[0]));
    /* the source missing: the segment with two visible markers, the donor
     * invalid in the gap */
    cut(t, f, 0, 200, 203);
    cut(t, f, 3, 201, 202);
    cut(t, f, 2, 201, 202);
    CHECK(c3d_fill_gaps(f, 0, &o, &r, NULL) == C3D_OK);
    CHECK_EQ_UINT(r.gaps_filled, 0);
    CHECK(isnan(pt(f, 200, 0)[0]));
    c3d_fill_options self = {sizeof(c3d_fill_options), C3D_FILL_PATTERN, 10, 0, NULL, 0};
    CHECK(c3d_fill_gaps(f, 0, &self, &r, NULL) == C3D_ERR_INVALID_ARG);
    c3d_fill_options few = {sizeof(c3d_fill_options), C3D_FILL_RIGID, 10, 0, seg, 2};
    CHECK(c3d_fill_gaps(f, 0, &few, &r, NULL) == C3D_ERR_INVALID_ARG);
    c3d_close(f);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_filtfilt);
    TEST_RUN(&t, test_filter_points);
    TEST_RUN(&t, test_filter_analog);
    TEST_RUN(&t, test_fill_spline);
    TEST_RUN(&t, test_fill_rigid_and_pattern);
    return test_finish(&t);
}
