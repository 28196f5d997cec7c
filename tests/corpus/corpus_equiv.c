/*
 * The encoding sets: one trial stored in several C3D variants.
 *
 * sample_01 (Eb015 pi/pr/si/sr/vi/vr) and sample_08 (EB015PI, TESTAPI..D):
 *   verified with the independent Python decoder: the integer files carry
 *   identical words, the float files identical floats, |float - int*scale|
 *   <= 1.02e-4 (< |POINT:SCALE| = 0.0833), identical fourth words (so
 *   residuals, camera masks and the invalid pattern: 226 invalid
 *   point-frames), identical analog words; the five sample_08 files equal
 *   Eb015pi word for word; all 37 parameters equal apart from the sign of
 *   POINT:SCALE and POINT:DATA_START (20 in TESTB/C/D).
 *
 * sample_02 (pc/sgi/dec x int/real): verified with the same decoder:
 *   - pc_int == sgi_int word for word; pc_real == sgi_real == dec_real;
 *   - dec_int is NOT identical to the other integer files: in 58
 *     point-frames a coordinate differs by one unit (dec_int is
 *     round(real/scale), pc_int/sgi_int are off by up to 0.99996 units) and
 *     in 96 point-frames its fourth word is larger by 256, i.e. its camera
 *     mask is larger by one (residual byte equal).  Its coordinates are
 *     within 0.00044 units of the float files; pc_int's within 1 unit;
 *   - the float files' fourth words equal pc_int's (masks and residuals);
 *   - 228 invalid point-frames, same pattern in all six;
 *   - identical analog words in all six;
 *   - 43 parameters, equal apart from the sign of POINT:SCALE;
 *   - header events: 9 (RHS STRT RMS LHS RTO LMS STOP LTO EOF) except
 *     dec_int, which has 8 (no EOF) -- a genuine difference of that file.
 */
#include "corpus.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct loaded {
    const char *rel;
    c3d_file *f;
    c3d_info in;
    const float *xyz, *res, *w4, *araw;
    const uint8_t *cam;
    const double *aphys;
} loaded;

static int load(corpus_ctx *cx, const char *rel, loaded *l)
{
    memset(l, 0, sizeof *l);
    l->rel = rel;
    corpus_set_file(cx, rel);
    l->f = corpus_open(cx, rel, 0);
    if (l->f == NULL) return 0;
    if (!CX_CHECK(cx, c3d_file_info(l->f, &l->in) == C3D_OK, "c3d_file_info")) {
        c3d_close(l->f);
        l->f = NULL;
        return 0;
    }
    l->xyz = c3d_points(l->f);
    l->res = c3d_residuals(l->f);
    l->w4 = c3d_point_word4(l->f);
    l->cam = c3d_cameras(l->f);
    l->araw = c3d_analog_raw(l->f);
    l->aphys = c3d_analog_physical(l->f);
    int ok = CX_CHECK(cx, l->xyz && l->res && l->w4 && l->cam && l->araw && l->aphys,
                      "data arrays missing");
    if (!ok) {
        c3d_close(l->f);
        l->f = NULL;
    }
    return ok;
}

typedef struct pstats {
    size_t coord_diff; /* point-frames whose xyz differ at all */
    size_t coord_over; /* ... by more than the tolerance */
    double coord_max;
    size_t mask_diff, mask_plus1, res_diff, w4_diff, w4_plus256, nan_diff, invalid;
} pstats;

/* Compare the point arrays of a and b; tolerance on coordinates. */
static int cmp_points(corpus_ctx *cx, const loaded *a, const loaded *b, double tol, pstats *s)
{
    memset(s, 0, sizeof *s);
    if (!CX_CHECK(cx, a->in.points == b->in.points && a->in.frames == b->in.frames,
                  "%s vs %s: shapes differ (%u x %u vs %u x %u)", a->rel, b->rel, a->in.frames,
                  a->in.points, b->in.frames, b->in.points))
        return 0;
    size_t n = (size_t)a->in.frames * a->in.points;
    for (size_t i = 0; i < n; i++) {
        int na = isnan(a->xyz[3 * i]), nb = isnan(b->xyz[3 * i]);
        if (na) s->invalid++;
        if (na != nb) {
            s->nan_diff++;
            continue;
        }
        if (a->res[i] != b->res[i] &&
            !(fabs((double)a->res[i] - (double)b->res[i]) <= 1e-6 * fabs((double)a->res[i])))
            s->res_diff++;
        if (a->cam[i] != b->cam[i]) {
            s->mask_diff++;
            if (b->cam[i] == a->cam[i] + 1) s->mask_plus1++;
        }
        if (a->w4[i] != b->w4[i]) {
            s->w4_diff++;
            if (b->w4[i] == a->w4[i] + 256.0f) s->w4_plus256++;
        }
        if (na) continue;
        int differs = 0;
        for (int k = 0; k < 3; k++) {
            double d = fabs((double)a->xyz[3 * i + (size_t)k] - (double)b->xyz[3 * i + (size_t)k]);
            if (d > 0) differs = 1;
            if (d > s->coord_max) s->coord_max = d;
            if (!(d <= tol)) {
                if (s->coord_over == 0)
                    CX_FAIL(cx,
                            "%s vs %s: frame index %zu point %zu coordinate %d: %.9g vs %.9g "
                            "(tolerance %.9g)",
                            a->rel, b->rel, i / a->in.points, i % a->in.points, k,
                            (double)a->xyz[3 * i + (size_t)k], (double)b->xyz[3 * i + (size_t)k],
                            tol);
                s->coord_over++;
            }
        }
        s->coord_diff += (size_t)differs;
    }
    cx->checks++;
    if (s->coord_over > 0)
        CX_FAIL(cx, "%s vs %s: %zu point-frames beyond tolerance (max diff %.9g)", a->rel, b->rel,
                s->coord_over, s->coord_max);
    return 1;
}

static void cmp_analog(corpus_ctx *cx, const loaded *a, const loaded *b)
{
    if (!CX_CHECK(cx,
                  a->in.analog_channels == b->in.analog_channels &&
                      c3d_analog_samples(a->f) == c3d_analog_samples(b->f),
                  "%s vs %s: analog shapes differ", a->rel, b->rel))
        return;
    size_t n = (size_t)c3d_analog_samples(a->f) * a->in.analog_channels;
    size_t raw_diff = 0, phys_diff = 0, first = n;
    for (size_t i = 0; i < n; i++) {
        if (a->araw[i] != b->araw[i]) {
            raw_diff++;
            if (first == n) first = i;
        }
        double pa = a->aphys[i], pb = b->aphys[i];
        if (!(fabs(pa - pb) <= 1e-12 * fabs(pa))) phys_diff++;
    }
    CX_CHECK(cx, raw_diff == 0,
             "%s vs %s: %zu raw analog values differ (first at %zu: %.9g vs %.9g)", a->rel, b->rel,
             raw_diff, first, first < n ? (double)a->araw[first] : 0.0,
             first < n ? (double)b->araw[first] : 0.0);
    CX_CHECK(cx, phys_diff == 0, "%s vs %s: %zu physical analog values differ", a->rel, b->rel,
             phys_diff);
}

/* Parameters of b equal those of a, by name, except the listed ones. */
static void cmp_param_sets(corpus_ctx *cx, const loaded *a, const loaded *b, size_t count,
                           const char *const *skip)
{
    CX_EQ_U(cx, "parameter count", c3d_param_count(a->f), count);
    CX_CHECK(cx, c3d_param_count(b->f) == count, "%s: %zu parameters, expected %zu (as %s)", b->rel,
             c3d_param_count(b->f), count, a->rel);
    for (size_t i = 0; i < c3d_param_count(a->f); i++) {
        const c3d_param *pa = c3d_param_at(a->f, i);
        char name[160];
        snprintf(name, sizeof name, "%s:%s", c3d_param_group_name(pa), c3d_param_name(pa));
        int skipped = 0;
        for (const char *const *s = skip; s && *s; s++)
            if (strcmp(*s, name) == 0) skipped = 1;
        if (skipped) continue;
        const c3d_param *pb = c3d_find_param(b->f, name);
        if (!CX_CHECK(cx, pb != NULL, "%s: parameter %s missing (present in %s)", b->rel, name,
                      a->rel))
            continue;
        int same = c3d_param_type(pa) == c3d_param_type(pb) &&
                   c3d_param_ndims(pa) == c3d_param_ndims(pb) &&
                   c3d_param_elements(pa) == c3d_param_elements(pb);
        for (int d = 0; same && d < c3d_param_ndims(pa); d++)
            same = c3d_param_dim(pa, d) == c3d_param_dim(pb, d);
        size_t ne = c3d_param_elements(pa);
        if (same && c3d_param_type(pa) == C3D_TYPE_CHAR) {
            for (size_t e = 0; same && e < ne; e++) {
                const char *sa = c3d_param_string(pa, e), *sb = c3d_param_string(pb, e);
                same = sa && sb && strcmp(sa, sb) == 0;
            }
        } else if (same && ne > 0) {
            double *va = calloc(ne, sizeof *va), *vb = calloc(ne, sizeof *vb);
            same = va && vb && c3d_param_doubles(pa, va, ne) == C3D_OK &&
                   c3d_param_doubles(pb, vb, ne) == C3D_OK && memcmp(va, vb, ne * sizeof *va) == 0;
            free(va);
            free(vb);
        }
        CX_CHECK(cx, same, "%s vs %s: parameter %s differs", a->rel, b->rel, name);
    }
}

static void check_header_events(corpus_ctx *cx, const loaded *l, const char *const *labels,
                                size_t n)
{
    const c3d_header *h = c3d_file_header(l->f);
    corpus_set_file(cx, l->rel);
    CX_EQ_I(cx, "header.event_count", h->event_count, (long long)n);
    size_t got = 0;
    for (size_t i = 0; i < c3d_event_count(l->f); i++) {
        c3d_event e;
        if (c3d_event_at(l->f, i, &e) != C3D_OK || e.source != C3D_EVENT_HEADER) continue;
        if (got < n) CX_EQ_STR(cx, "header event label", e.label, labels[got]);
        got++;
    }
    CX_EQ_U(cx, "header events in the event list", got, n);
}

static void close_all(loaded *l, size_t n)
{
    for (size_t i = 0; i < n; i++) c3d_close(l[i].f);
}

void corpus_test_equiv_sample01(corpus_ctx *cx)
{
    static const char *const files[] = {
        "sample_01/Eb015pi.c3d", "sample_01/Eb015pr.c3d", "sample_01/Eb015si.c3d",
        "sample_01/Eb015sr.c3d", "sample_01/Eb015vi.c3d", "sample_01/Eb015vr.c3d",
        "sample_08/EB015PI.c3d", "sample_08/TESTAPI.c3d", "sample_08/TESTBPI.c3d",
        "sample_08/TESTCPI.c3d", "sample_08/TESTDPI.c3d",
    };
    enum { N = sizeof files / sizeof files[0] };
    static const char *const skip_scale[] = {"POINT:SCALE", NULL};
    static const char *const skip_scale_ds[] = {"POINT:SCALE", "POINT:DATA_START", NULL};
    static const char *const hev[] = {"RIC", "RHS", "RTO"};
    loaded l[N];
    int ok = 1;
    for (size_t i = 0; i < N; i++) ok &= load(cx, files[i], &l[i]);
    if (!ok) {
        close_all(l, N);
        return;
    }
    const loaded *pi = &l[0], *pr = &l[1];
    const double scale = fabs(pi->in.point_scale);
    for (size_t i = 1; i < N; i++) {
        corpus_set_file(cx, l[i].rel);
        pstats s;
        int int_a = pi->in.storage == C3D_STORAGE_INT, int_b = l[i].in.storage == C3D_STORAGE_INT;
        /* same storage: identical; integer vs float: within one scale unit */
        double tol = int_a == int_b ? 0.0 : scale;
        if (cmp_points(cx, pi, &l[i], tol, &s)) {
            CX_EQ_U(cx, "invalid-pattern differences", s.nan_diff, 0);
            CX_EQ_U(cx, "invalid point-frames", s.invalid, 226);
            CX_EQ_U(cx, "residual differences", s.res_diff, 0);
            CX_EQ_U(cx, "camera-mask differences", s.mask_diff, 0);
            CX_EQ_U(cx, "fourth-word differences", s.w4_diff, 0);
        }
        /* float vs float: identical */
        if (!int_b && i != 1) {
            if (cmp_points(cx, pr, &l[i], 0.0, &s))
                CX_EQ_U(cx, "coordinate differences to Eb015pr", s.coord_diff, 0);
        }
        cmp_analog(cx, pi, &l[i]);
        cmp_param_sets(cx, pi, &l[i], 37, i >= 8 ? skip_scale_ds : skip_scale);
        const c3d_param *sc = c3d_find_param(l[i].f, "POINT:SCALE");
        double v = 0;
        if (CX_CHECK(cx, sc && c3d_param_double(sc, 0, &v) == C3D_OK, "POINT:SCALE"))
            CX_NEAR(cx, "POINT:SCALE", v,
                    int_b ? (double)0.0833333358168602f : (double)-0.0833333358168602f, 0.0);
        check_header_events(cx, &l[i], hev, 3);
    }
    check_header_events(cx, pi, hev, 3);
    close_all(l, N);
}

void corpus_test_equiv_sample02(corpus_ctx *cx)
{
    static const char *const files[] = {
        "sample_02/pc_int.c3d",  "sample_02/sgi_int.c3d",  "sample_02/dec_int.c3d",
        "sample_02/pc_real.c3d", "sample_02/sgi_real.c3d", "sample_02/dec_real.c3d",
    };
    enum { N = sizeof files / sizeof files[0] };
    static const char *const skip_scale[] = {"POINT:SCALE", NULL};
    static const char *const hev[] = {"RHS", "STRT", "RMS", "LHS", "RTO",
                                      "LMS", "STOP", "LTO", "EOF"};
    loaded l[N];
    int ok = 1;
    for (size_t i = 0; i < N; i++) ok &= load(cx, files[i], &l[i]);
    if (!ok) {
        close_all(l, N);
        return;
    }
    const loaded *pc = &l[0], *sgi = &l[1], *dec = &l[2], *pcr = &l[3];
    const double scale = fabs(pc->in.point_scale);
    pstats s;

    corpus_set_file(cx, sgi->rel);
    if (cmp_points(cx, pc, sgi, 0.0, &s)) {
        CX_EQ_U(cx, "sgi_int vs pc_int coordinate differences", s.coord_diff, 0);
        CX_EQ_U(cx, "sgi_int vs pc_int invalid-pattern differences", s.nan_diff, 0);
        CX_EQ_U(cx, "sgi_int vs pc_int camera-mask differences", s.mask_diff, 0);
        CX_EQ_U(cx, "sgi_int vs pc_int residual differences", s.res_diff, 0);
        CX_EQ_U(cx, "invalid point-frames", s.invalid, 228);
    }

    /* dec_int: the genuine differences, pinned. Tolerance: one unit plus
     * float rounding of the products. */
    corpus_set_file(cx, dec->rel);
    if (cmp_points(cx, pc, dec, scale * (1.0 + 1e-5), &s)) {
        CX_EQ_U(cx, "dec_int vs pc_int point-frames with a coordinate off by one unit",
                s.coord_diff, 58);
        CX_EQ_U(cx, "dec_int vs pc_int camera masks differing", s.mask_diff, 96);
        CX_EQ_U(cx, "dec_int vs pc_int camera masks larger by one", s.mask_plus1, 96);
        CX_EQ_U(cx, "dec_int vs pc_int fourth words larger by 256", s.w4_plus256, 96);
        CX_EQ_U(cx, "dec_int vs pc_int residual differences", s.res_diff, 0);
        CX_EQ_U(cx, "dec_int vs pc_int invalid-pattern differences", s.nan_diff, 0);
    }

    for (size_t i = 3; i < N; i++) {
        corpus_set_file(cx, l[i].rel);
        if (i > 3 && cmp_points(cx, pcr, &l[i], 0.0, &s)) {
            CX_EQ_U(cx, "float files: coordinate differences", s.coord_diff, 0);
            CX_EQ_U(cx, "float files: fourth-word differences", s.w4_diff, 0);
        }
        if (cmp_points(cx, pc, &l[i], scale, &s)) {
            CX_EQ_U(cx, "vs pc_int invalid-pattern differences", s.nan_diff, 0);
            CX_EQ_U(cx, "vs pc_int camera-mask differences", s.mask_diff, 0);
            CX_EQ_U(cx, "vs pc_int residual differences", s.res_diff, 0);
            CX_EQ_U(cx, "vs pc_int fourth-word differences", s.w4_diff, 0);
            CX_EQ_U(cx, "invalid point-frames", s.invalid, 228);
        }
        /* dec_int is round(real / scale): within 0.001 unit */
        if (cmp_points(cx, dec, &l[i], scale * 1e-3, &s))
            CX_EQ_U(cx, "vs dec_int invalid-pattern differences", s.nan_diff, 0);
    }

    for (size_t i = 1; i < N; i++) {
        corpus_set_file(cx, l[i].rel);
        cmp_analog(cx, pc, &l[i]);
        cmp_param_sets(cx, pc, &l[i], 43, skip_scale);
    }
    check_header_events(cx, pc, hev, 9);
    check_header_events(cx, sgi, hev, 9);
    check_header_events(cx, dec, hev, 8); /* dec_int: 8 header events, no EOF */
    for (size_t i = 3; i < N; i++) check_header_events(cx, &l[i], hev, 9);
    close_all(l, N);
}
