/*
 * Writer, edits of opened files: every kind of edit on files built with
 * c3dgen (DEC integer, Intel float) and on sample files, then save, check
 * the saved bytes against the layout rules with our own decoding (header
 * copies, block count, DATA_START, padding, exact next offsets), check that
 * records the edit did not concern kept their bytes, reopen and compare
 * with what was put in.  Also the refusals of integer storage (C3D_ERR_ENCODE
 * with the target untouched) and the POINT:SCALE choice after edits.
 */
#include "test_write_common.h"

#include <stdlib.h>
#include <unistd.h>

typedef struct base {
    const char *name;
    uint8_t *bytes;
    size_t size;
    int is_wg;                /* built by wg_new: values known by formula */
    const char *int_param;    /* an unlocked int16 scalar */
    const char *str_param;    /* a char parameter */
    const char *group_rm;     /* a group to remove */
    const char *param_rm;     /* a parameter to remove */
    const char *lock_param;   /* unlocked -> locked */
    const char *unlock_param; /* locked -> unlocked */
    const char *desc_param;
} base;

static c3d_file *open_base(test_ctx *t, const base *b)
{
    return OPEN_MEM(b->bytes, b->size, NULL);
}

typedef struct saved {
    uint8_t *bytes;
    size_t n;
    c3d_file *f; /* reopened */
    wt_layout lay;
} saved;

static void saved_free(saved *s)
{
    c3d_close(s->f);
    free(s->bytes);
    memset(s, 0, sizeof *s);
}

/* Save with no options, check the layout and the untouched records, reopen.
 * skip: the parameters the edit concerns (NULL-terminated).  Returns 1 when
 * the reopened handle is in s->f. */
static int save_check(test_ctx *t, const base *b, const c3d_file *f, const char *const *skip,
                      const char *what, saved *s)
{
    memset(s, 0, sizeof *s);
    void *out = NULL;
    size_t n = 0;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_save_memory(f, NULL, &out, &n, &err);
    if (!CHECK_MSG(st == C3D_OK, "%s / %s: save: %s \"%s\"", b->name, what, c3d_strerror(st),
                   err.message ? err.message : ""))
        return 0;
    s->bytes = malloc(n);
    if (s->bytes) memcpy(s->bytes, out, n);
    s->n = n;
    c3d_free(out);
    if (s->bytes == NULL) return 0;
    char label[256];
    snprintf(label, sizeof label, "%s / %s", b->name, what);
    WT_CHECK_LAYOUT_FROM(s->bytes, n, b->bytes, b->size, label, &s->lay);
    if (skip != NULL) WT_SAME_RECORDS(b->bytes, b->size, s->bytes, n, skip, label);
    s->f = OPEN_MEM(s->bytes, n, NULL);
    return s->f != NULL;
}

/* Points of b (index j, frame k) against a (map[j], frame0 + k); map NULL:
 * the same index. */
static void same_points_at(test_ctx *t, const c3d_file *a, const c3d_file *b, const long *map,
                           size_t nb_points, uint32_t frame0, uint32_t bframe0, uint32_t nframes,
                           const char *what)
{
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    const float *xa = c3d_points(a), *xb = c3d_points(b);
    const float *ra = c3d_residuals(a), *rb = c3d_residuals(b);
    const uint8_t *ca = c3d_cameras(a), *cb = c3d_cameras(b);
    if (!CHECK_MSG(xa && xb && ra && rb && ca && cb, "%s: point arrays", what)) return;
    size_t bad = 0;
    for (uint32_t k = 0; k < nframes; k++)
        for (size_t j = 0; j < nb_points; j++) {
            long src = map ? map[j] : (long)j;
            if (src < 0) continue;
            size_t ka = (size_t)(frame0 + k) * ia.points + (size_t)src;
            size_t kb = (size_t)(bframe0 + k) * ib.points + j;
            int same = ra[ka] == rb[kb] && ca[ka] == cb[kb];
            for (int i = 0; i < 3; i++) {
                float x = xa[3 * ka + (size_t)i], y = xb[3 * kb + (size_t)i];
                same = same && (x == y || (isnan(x) && isnan(y)));
            }
            if (!same && bad++ < 3)
                CHECK_MSG(0, "%s: frame %u point %zu (was %ld) changed", what, k, j, src);
        }
    CHECK_MSG(bad == 0, "%s: %zu point entries changed", what, bad);
}

static void same_points(test_ctx *t, const c3d_file *a, const c3d_file *b, const long *map,
                        size_t nb_points, uint32_t frame0, uint32_t nframes, const char *what)
{
    same_points_at(t, a, b, map, nb_points, frame0, 0, nframes, what);
}

static void same_analog_at(test_ctx *t, const c3d_file *a, const c3d_file *b, const long *map,
                           size_t nb_ch, uint64_t sample0, uint64_t bsample0, uint64_t nsamples,
                           const char *what)
{
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    const float *ra = c3d_analog_raw(a), *rb = c3d_analog_raw(b);
    if (nsamples == 0 || nb_ch == 0) return;
    if (!CHECK_MSG(ra && rb, "%s: analog arrays", what)) return;
    size_t bad = 0;
    for (uint64_t s = 0; s < nsamples; s++)
        for (size_t c = 0; c < nb_ch; c++) {
            long src = map ? map[c] : (long)c;
            if (src < 0) continue;
            float x = ra[(sample0 + s) * ia.analog_channels + (size_t)src];
            float y = rb[(bsample0 + s) * ib.analog_channels + c];
            if (x != y && bad++ < 3)
                CHECK_MSG(0, "%s: sample %llu channel %zu (was %ld): %g -> %g", what,
                          (unsigned long long)s, c, src, (double)x, (double)y);
        }
    CHECK_MSG(bad == 0, "%s: %zu analog samples changed", what, bad);
}

static void same_analog(test_ctx *t, const c3d_file *a, const c3d_file *b, const long *map,
                        size_t nb_ch, uint64_t sample0, uint64_t nsamples, const char *what)
{
    same_analog_at(t, a, b, map, nb_ch, sample0, 0, nsamples, what);
}

/* For the c3dgen bases: point j of b is generator point gp[j]. */
static void wg_points_are(test_ctx *t, const c3d_file *b, const int *gp, size_t n, int frame0,
                          const char *what)
{
    c3d_info in;
    c3d_file_info(b, &in);
    const float *x = c3d_points(b), *r = c3d_residuals(b);
    const uint8_t *c = c3d_cameras(b);
    if (!CHECK_MSG(x && r && c, "%s: no points", what)) return;
    size_t bad = 0;
    for (uint32_t f = 0; f < in.frames; f++)
        for (size_t j = 0; j < n; j++) {
            int p = gp[j], gf = frame0 + (int)f;
            if (p < 0) continue;
            size_t k = (size_t)f * in.points + j;
            if (!wg_valid(p, gf)) {
                bad += !(r[k] < 0 && isnan(x[3 * k]));
                continue;
            }
            bad += x[3 * k] != wg_x(p, gf) || x[3 * k + 1] != wg_y(p, gf) ||
                   x[3 * k + 2] != wg_z(p, gf) || r[k] != wg_residual_byte(p) * WG_SCALE ||
                   c[k] != wg_cameras(p);
        }
    CHECK_MSG(bad == 0, "%s: %zu point values differ from the generator's", what, bad);
}

static void wg_analog_is(test_ctx *t, const c3d_file *b, const int *gc, size_t n, int frame0,
                         const char *what)
{
    c3d_info in;
    c3d_file_info(b, &in);
    const float *raw = c3d_analog_raw(b);
    if (!CHECK_MSG(raw != NULL, "%s: no analog", what)) return;
    size_t bad = 0;
    for (uint64_t s = 0; s < c3d_analog_samples(b); s++)
        for (size_t j = 0; j < n; j++)
            if (gc[j] >= 0)
                bad += raw[s * in.analog_channels + j] !=
                       (float)wg_raw(gc[j], (long)s + (long)frame0 * WG_SPF);
    CHECK_MSG(bad == 0, "%s: %zu analog samples differ from the generator's", what, bad);
}

/* Our own decoding of an int16 array parameter of the saved bytes. */
static int saved_ints(test_ctx *t, const saved *s, const char *group, const char *name, long *out,
                      size_t cap, size_t *n)
{
    wt_params p;
    *n = 0;
    if (!CHECK(wt_parse(s->bytes, s->n, &p) == 0)) return 0;
    const wt_rec *r = wt_find(&p, group, name);
    int ok = r != NULL && r->type == 2;
    for (size_t i = 0; ok && i < r->data_size / 2 && i < cap; i++)
        out[(*n)++] = (long)wt_num(s->bytes, &p, r, i);
    wt_params_free(&p);
    return ok;
}

#define SKIP_LIST(...) ((const char *const[]){__VA_ARGS__, NULL})

/* ---- parameters ------------------------------------------------------------ */

static void edit_set_param(test_ctx *t, const base *b)
{
    if (!b->int_param) return;
    c3d_file *f = open_base(t, b);
    if (!f) return;
    char full[128];
    snprintf(full, sizeof full, "%s", b->int_param);
    c3d_info in;
    c3d_file_info(f, &in);
    const c3d_param *old = c3d_find_param(f, full);
    REQUIRE(old != NULL);
    char desc[256];
    snprintf(desc, sizeof desc, "%s", c3d_param_description(old));
    /* same type and shape */
    int16_t v = 4321;
    CHECK_EQ_INT(c3d_set_param(f, full, C3D_TYPE_INT16, 0, NULL, &v, NULL), C3D_OK);
    saved s;
    if (save_check(t, b, f, SKIP_LIST(full, "POINT:DATA_START"), "set param (same type)", &s)) {
        const c3d_param *p = c3d_find_param(s.f, full);
        int32_t got = 0;
        CHECK(p && c3d_param_int(p, 0, &got) == C3D_OK && got == 4321);
        CHECK(p && c3d_param_type(p) == C3D_TYPE_INT16 && c3d_param_ndims(p) == 0);
        CHECK_MSG(p && !strcmp(c3d_param_description(p), desc),
                  "%s: description not kept (NULL keeps the old one)", b->name);
        same_points(t, f, s.f, NULL, in.points, 0, in.frames, "set param");
        same_analog(t, f, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(f), "set param");
        saved_free(&s);
    }
    /* new type and dims, new description */
    float fv[6] = {1.5f, 2.5f, -3.0f, 4.0f, 1e-3f, -1e6f};
    int d23[2] = {2, 3};
    CHECK_EQ_INT(c3d_set_param(f, full, C3D_TYPE_FLOAT, 2, d23, fv, "now floats"), C3D_OK);
    if (save_check(t, b, f, SKIP_LIST(full, "POINT:DATA_START"), "set param (new type)", &s)) {
        const c3d_param *p = c3d_find_param(s.f, full);
        if (CHECK(p != NULL)) {
            CHECK_EQ_INT(c3d_param_type(p), C3D_TYPE_FLOAT);
            CHECK(c3d_param_ndims(p) == 2 && c3d_param_dim(p, 0) == 2 && c3d_param_dim(p, 1) == 3);
            double got[6];
            CHECK(c3d_param_doubles(p, got, 6) == C3D_OK);
            for (int i = 0; i < 6; i++) CHECK_EQ_DBL(got[i], (double)fv[i]);
            CHECK_EQ_STR(c3d_param_description(p), "now floats");
        }
        /* our decoding of the record */
        wt_params wp;
        if (CHECK(wt_parse(s.bytes, s.n, &wp) == 0)) {
            char g[64], n[64];
            sscanf(full, "%63[^:]:%63s", g, n);
            const wt_rec *r = wt_find(&wp, g, n);
            CHECK(r && r->type == 4 && r->ndims == 2 && r->dims[0] == 2 && r->dims[1] == 3 &&
                  wt_num(s.bytes, &wp, r, 5) == -1e6 && !strcmp(r->desc, "now floats"));
        }
        wt_params_free(&wp);
        saved_free(&s);
    }
    /* a string list */
    if (b->str_param) {
        const char *strs[3] = {"one", "three", "fifteen chars!!"};
        CHECK_EQ_INT(c3d_set_param_strings(f, b->str_param, strs, 3), C3D_OK);
        if (save_check(t, b, f, SKIP_LIST(full, b->str_param, "POINT:DATA_START"),
                       "set param (string list)", &s)) {
            const c3d_param *p = c3d_find_param(s.f, b->str_param);
            if (CHECK(p != NULL)) {
                CHECK(c3d_param_type(p) == C3D_TYPE_CHAR && c3d_param_ndims(p) == 2 &&
                      c3d_param_dim(p, 0) == 15 && c3d_param_dim(p, 1) == 3);
                CHECK_EQ_STR(c3d_param_string(p, 0), "one");
                CHECK_EQ_STR(c3d_param_string(p, 2), "fifteen chars!!");
            }
            saved_free(&s);
        }
        CHECK_EQ_INT(c3d_set_param_string(f, b->str_param, "single"), C3D_OK);
        if (save_check(t, b, f, SKIP_LIST(full, b->str_param, "POINT:DATA_START"),
                       "set param (one string)", &s)) {
            const c3d_param *p = c3d_find_param(s.f, b->str_param);
            if (CHECK(p != NULL)) {
                CHECK(c3d_param_ndims(p) == 1 && c3d_param_dim(p, 0) == 6);
                CHECK_EQ_STR(c3d_param_string(p, 0), "single");
            }
            saved_free(&s);
        }
    }
    /* numbers that do not fit the type */
    double big = 70000;
    CHECK_EQ_INT(c3d_set_param_numbers(f, full, C3D_TYPE_INT16, &big, 1), C3D_ERR_ENCODE);
    double half = 0.5;
    CHECK_EQ_INT(c3d_set_param_numbers(f, full, C3D_TYPE_BYTE, &half, 1), C3D_ERR_ENCODE);
    c3d_close(f);
}

static void edit_managed(test_ctx *t, const base *b)
{
    c3d_file *f = open_base(t, b);
    if (!f) return;
    static const char *const managed[] = {
        "POINT:USED",        "POINT:FRAMES", "POINT:DATA_START",         "POINT:SCALE",
        "POINT:LONG_FRAMES", "ANALOG:USED",  "TRIAL:ACTUAL_START_FIELD", "TRIAL:ACTUAL_END_FIELD",
        "point:used",        "Analog:Used"};
    int16_t v = 3;
    double d = 3;
    const char *s1 = "x";
    for (size_t i = 0; i < sizeof managed / sizeof managed[0]; i++) {
        CHECK_MSG(c3d_set_param(f, managed[i], C3D_TYPE_INT16, 0, NULL, &v, NULL) ==
                      C3D_ERR_MANAGED,
                  "%s: c3d_set_param(%s) not refused with C3D_ERR_MANAGED", b->name, managed[i]);
        CHECK_MSG(c3d_set_param_numbers(f, managed[i], C3D_TYPE_INT16, &d, 1) == C3D_ERR_MANAGED,
                  "%s: c3d_set_param_numbers(%s) not refused", b->name, managed[i]);
        CHECK_MSG(c3d_set_param_strings(f, managed[i], &s1, 1) == C3D_ERR_MANAGED,
                  "%s: c3d_set_param_strings(%s) not refused", b->name, managed[i]);
        CHECK_MSG(c3d_set_param_string(f, managed[i], s1) == C3D_ERR_MANAGED,
                  "%s: c3d_set_param_string(%s) not refused", b->name, managed[i]);
        CHECK_MSG(c3d_remove_param(f, managed[i]) == C3D_ERR_MANAGED,
                  "%s: c3d_remove_param(%s) not refused", b->name, managed[i]);
    }
    /* refused edits change nothing: the save is still the original */
    void *out = NULL;
    size_t n = 0;
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        CHECK_MSG(n == b->size && !memcmp(out, b->bytes, n),
                  "%s: refused edits changed the saved bytes", b->name);
        c3d_free(out);
    }
    /* malformed names */
    CHECK_EQ_INT(c3d_set_param(f, "NOCOLON", C3D_TYPE_INT16, 0, NULL, &v, NULL),
                 C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_param(f, ":X", C3D_TYPE_INT16, 0, NULL, &v, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_param(f, "G:", C3D_TYPE_INT16, 0, NULL, &v, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_remove_param(f, "NOSUCH:PARAM"), C3D_ERR_NOT_FOUND);
    CHECK_EQ_INT(c3d_remove_group(f, "NOSUCHGROUP"), C3D_ERR_NOT_FOUND);
    c3d_close(f);
}

static void edit_groups(test_ctx *t, const base *b)
{
    c3d_file *f = open_base(t, b);
    if (!f) return;
    size_t ng = c3d_group_count(f), np = c3d_param_count(f);
    CHECK_EQ_INT(c3d_add_group(f, "NewGrp", "a new group"), C3D_OK);
    CHECK_EQ_INT(c3d_add_group(f, "NEWGRP", "again"), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_add_group(f, "POINT", ""), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_add_group(f, "BAD NAME", ""), C3D_ERR_INVALID_ARG);
    double vals[3] = {1.25, -2, 1e10};
    CHECK_EQ_INT(c3d_set_param_numbers(f, "NEWGRP:VALUES", C3D_TYPE_FLOAT, vals, 3), C3D_OK);
    double one = 9;
    CHECK_EQ_INT(c3d_set_param_numbers(f, "OTHERGRP:ONE", C3D_TYPE_BYTE, &one, 1), C3D_OK);
    saved s;
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "add groups and parameters", &s)) {
        /* the writer may add required layout parameters a file lacks
         * (POINT:RATE in sample_34) */
        size_t missing = 0;
        for (size_t i = 0; wt_layout_params[i]; i++)
            missing += c3d_find_param(f, wt_layout_params[i]) == NULL &&
                       (strncmp(wt_layout_params[i], "ANALOG:RATE", 11) != 0);
        CHECK_EQ_UINT(c3d_group_count(s.f), ng + 2);
        CHECK_MSG(c3d_param_count(s.f) >= np + 2 && c3d_param_count(s.f) <= np + 2 + missing,
                  "%s: %zu parameters after adding 2 to %zu", b->name, c3d_param_count(s.f), np);
        const c3d_group *g = c3d_find_group(s.f, "NEWGRP");
        if (CHECK(g != NULL)) {
            CHECK_EQ_STR(c3d_group_name(g), "NEWGRP"); /* stored in upper case */
            CHECK_EQ_STR(c3d_group_description(g), "a new group");
            CHECK(c3d_group_locked(g) == 0);
            int id = c3d_group_id(g);
            for (size_t i = 0; i < ng; i++)
                CHECK_MSG(c3d_group_id(c3d_group_at(s.f, i)) != id || c3d_group_at(s.f, i) == g,
                          "%s: new group id %d already used", b->name, id);
        }
        CHECK(c3d_find_group(s.f, "OTHERGRP") != NULL);
        const c3d_param *p = c3d_find_param(s.f, "NEWGRP:VALUES");
        if (CHECK(p != NULL)) {
            double got[3];
            CHECK(c3d_param_doubles(p, got, 3) == C3D_OK && got[0] == 1.25 && got[1] == -2 &&
                  got[2] == 1e10);
            CHECK_EQ_INT(c3d_param_group_id(p), c3d_group_id(c3d_find_group(s.f, "NEWGRP")));
        }
        p = c3d_find_param(s.f, "OTHERGRP:ONE");
        CHECK(p && c3d_param_type(p) == C3D_TYPE_BYTE && c3d_param_ndims(p) == 0);
        /* everything that was there is still there, in order, and the data */
        wt_compare_params(t, f, s.f, wt_layout_params, "add groups"); /* f holds the edit */
        c3d_info in;
        c3d_file_info(f, &in);
        same_points(t, f, s.f, NULL, in.points, 0, in.frames, "add groups");
        saved_free(&s);
    }
    c3d_close(f);

    if (!b->group_rm) return;
    f = open_base(t, b);
    if (!f) return;
    const c3d_group *g = c3d_find_group(f, b->group_rm);
    REQUIRE(g != NULL);
    int id = c3d_group_id(g);
    size_t owned = 0;
    for (size_t i = 0; i < c3d_param_count(f); i++)
        owned += c3d_param_group_id(c3d_param_at(f, i)) == id;
    CHECK(owned > 0);
    ng = c3d_group_count(f);
    np = c3d_param_count(f);
    CHECK_EQ_INT(c3d_remove_group(f, b->group_rm), C3D_OK);
    CHECK(c3d_find_group(f, b->group_rm) == NULL);
    char rm_all[128];
    snprintf(rm_all, sizeof rm_all, "%s:*", b->group_rm);
    if (save_check(t, b, f, SKIP_LIST(b->group_rm, rm_all, "POINT:DATA_START"), "remove group",
                   &s)) {
        CHECK_EQ_UINT(c3d_group_count(s.f), ng - 1);
        CHECK_EQ_UINT(c3d_param_count(s.f), np - owned);
        CHECK(c3d_find_group(s.f, b->group_rm) == NULL);
        wt_params wp;
        if (CHECK(wt_parse(s.bytes, s.n, &wp) == 0)) {
            size_t left = 0;
            for (size_t i = 0; i < wp.count; i++) left += wp.rec[i].id == id;
            CHECK_MSG(left == 0, "%s: %zu records with the removed group's id left", b->name, left);
        }
        wt_params_free(&wp);
        saved_free(&s);
    }
    CHECK_EQ_INT(c3d_remove_group(f, "POINT"), C3D_ERR_MANAGED);
    c3d_close(f);

    if (!b->param_rm) return;
    f = open_base(t, b);
    if (!f) return;
    np = c3d_param_count(f);
    CHECK_EQ_INT(c3d_remove_param(f, b->param_rm), C3D_OK);
    CHECK_EQ_INT(c3d_remove_param(f, b->param_rm), C3D_ERR_NOT_FOUND);
    if (save_check(t, b, f, SKIP_LIST(b->param_rm, "POINT:DATA_START"), "remove param", &s)) {
        CHECK_EQ_UINT(c3d_param_count(s.f), np - 1);
        CHECK(c3d_find_param(s.f, b->param_rm) == NULL);
        saved_free(&s);
    }
    c3d_close(f);
}

static int record_locked(test_ctx *t, const saved *s, const char *full)
{
    wt_params p;
    int locked = -1;
    if (wt_parse(s->bytes, s->n, &p) == 0) {
        const char *colon = strchr(full, ':');
        for (size_t i = 0; i < p.count; i++) {
            const wt_rec *r = &p.rec[i];
            if (colon == NULL && r->is_group && !strcmp(r->name, full)) locked = r->locked;
        }
        if (colon) {
            char g[64];
            size_t gl = (size_t)(colon - full);
            memcpy(g, full, gl);
            g[gl] = '\0';
            const wt_rec *r = wt_find(&p, g, colon + 1);
            if (r) locked = r->locked;
        }
    }
    wt_params_free(&p);
    CHECK_MSG(locked >= 0, "record %s not found", full);
    return locked;
}

static void edit_locks(test_ctx *t, const base *b)
{
    if (!b->lock_param || !b->unlock_param || !b->desc_param) return;
    c3d_file *f = open_base(t, b);
    if (!f) return;
    CHECK(c3d_param_locked(c3d_find_param(f, b->lock_param)) == 0);
    CHECK(c3d_param_locked(c3d_find_param(f, b->unlock_param)) == 1);
    CHECK_EQ_INT(c3d_set_locked(f, b->lock_param, 1), C3D_OK);
    CHECK_EQ_INT(c3d_set_locked(f, b->unlock_param, 0), C3D_OK);
    CHECK_EQ_INT(c3d_set_locked(f, "POINT", 1), C3D_OK);
    CHECK_EQ_INT(c3d_set_locked(f, "NOSUCH:THING", 1), C3D_ERR_NOT_FOUND);
    saved s;
    if (save_check(t, b, f, SKIP_LIST(b->lock_param, b->unlock_param, "POINT", "POINT:DATA_START"),
                   "lock/unlock", &s)) {
        CHECK_MSG(c3d_param_locked(c3d_find_param(s.f, b->lock_param)) == 1, "%s: %s not locked",
                  b->name, b->lock_param);
        CHECK_MSG(c3d_param_locked(c3d_find_param(s.f, b->unlock_param)) == 0,
                  "%s: %s still locked", b->name, b->unlock_param);
        CHECK(c3d_group_locked(c3d_find_group(s.f, "POINT")) == 1);
        CHECK_MSG(record_locked(t, &s, b->lock_param) == 1, "%s: lock sign not stored", b->name);
        CHECK_MSG(record_locked(t, &s, b->unlock_param) == 0, "%s: lock sign not cleared", b->name);
        CHECK(record_locked(t, &s, "POINT") == 1);
        saved_free(&s);
    }
    CHECK_EQ_INT(c3d_set_locked(f, b->lock_param, 0), C3D_OK);
    CHECK_EQ_INT(c3d_set_locked(f, b->unlock_param, 1), C3D_OK);
    CHECK_EQ_INT(c3d_set_locked(f, "POINT", 0), C3D_OK);
    /* back as they were: the records are byte-identical again */
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "lock and unlock back", &s))
        saved_free(&s);

    CHECK_EQ_INT(c3d_set_description(f, b->desc_param, "a new description"), C3D_OK);
    CHECK_EQ_INT(c3d_set_description(f, "POINT", "points, described anew"), C3D_OK);
    CHECK_EQ_INT(c3d_set_description(f, "NOSUCH", "x"), C3D_ERR_NOT_FOUND);
    if (save_check(t, b, f, SKIP_LIST(b->desc_param, "POINT", "POINT:DATA_START"), "descriptions",
                   &s)) {
        CHECK_EQ_STR(c3d_param_description(c3d_find_param(s.f, b->desc_param)),
                     "a new description");
        CHECK_EQ_STR(c3d_group_description(c3d_find_group(s.f, "POINT")), "points, described anew");
        saved_free(&s);
    }
    c3d_close(f);
}

/* ---- points and channels ---------------------------------------------------- */

static void edit_labels(test_ctx *t, const base *b)
{
    c3d_file *f = open_base(t, b);
    if (!f) return;
    c3d_info in;
    c3d_file_info(f, &in);
    if (in.points < 3 || in.analog_channels < 2) {
        c3d_close(f);
        return;
    }
    char l0[64], a1[64];
    snprintf(l0, sizeof l0, "%s", c3d_point_label(f, 0));
    snprintf(a1, sizeof a1, "%s", c3d_analog_label(f, 1));
    CHECK_EQ_INT(c3d_set_point_label(f, 1, "RENAMED"), C3D_OK);
    CHECK_EQ_INT(c3d_set_point_label(f, 2, l0), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_set_point_label(f, 2, "renamed"), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_set_point_label(f, in.points, "X"), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_set_point_description(f, 2, "described point"), C3D_OK);
    CHECK_EQ_INT(c3d_set_analog_label(f, 0, "FORCE"), C3D_OK);
    CHECK_EQ_INT(c3d_set_analog_label(f, 0, a1), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_set_analog_label(f, in.analog_channels, "X"), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_set_analog_unit(f, 1, "kV"), C3D_OK);
    CHECK_EQ_INT(c3d_set_analog_description(f, 1, "described channel"), C3D_OK);
    saved s;
    if (save_check(t, b, f,
                   SKIP_LIST("POINT:LABELS", "POINT:DESCRIPTIONS", "ANALOG:LABELS", "ANALOG:UNITS",
                             "ANALOG:DESCRIPTIONS", "POINT:DATA_START"),
                   "rename point and channel", &s)) {
        CHECK_EQ_STR(c3d_point_label(s.f, 0), l0);
        CHECK_EQ_STR(c3d_point_label(s.f, 1), "RENAMED");
        CHECK_EQ_STR(c3d_point_description(s.f, 2), "described point");
        CHECK_EQ_INT(c3d_point_index(s.f, "RENAMED"), 1);
        CHECK_EQ_STR(c3d_analog_label(s.f, 0), "FORCE");
        CHECK_EQ_STR(c3d_analog_label(s.f, 1), a1);
        CHECK_EQ_STR(c3d_analog_unit(s.f, 1), "kV");
        CHECK_EQ_STR(c3d_analog_description(s.f, 1), "described channel");
        for (size_t i = 3; i < in.points; i++)
            CHECK_EQ_STR(c3d_point_label(s.f, i), c3d_point_label(f, i));
        if (b->is_wg) {
            for (int i = 3; i < WG_POINTS; i++)
                CHECK_EQ_STR(c3d_point_label(s.f, (size_t)i), wg_point_labels[i]);
            CHECK_EQ_STR(c3d_analog_unit(s.f, 2), wg_analog_units[2]);
        }
        same_points(t, f, s.f, NULL, in.points, 0, in.frames, "rename");
        same_analog(t, f, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(f), "rename");
        saved_free(&s);
    }
    c3d_close(f);
}

static void edit_points(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    c3d_info in;
    c3d_file_info(a, &in);
    size_t idx = 0;
    CHECK_EQ_INT(c3d_add_point(f, "NEWPT", "a new point", &idx), C3D_OK);
    CHECK_EQ_UINT(idx, in.points);
    CHECK_EQ_INT(c3d_add_point(f, "newpt", NULL, NULL), C3D_ERR_EXISTS);
    saved s;
    if (save_check(
            t, b, f,
            SKIP_LIST("POINT:USED", "POINT:LABELS", "POINT:DESCRIPTIONS", "POINT:DATA_START"),
            "add point", &s)) {
        CHECK_EQ_UINT(s.lay.points, in.points + 1);
        CHECK_EQ_STR(c3d_point_label(s.f, idx), "NEWPT");
        CHECK_EQ_STR(c3d_point_description(s.f, idx), "a new point");
        const float *r = c3d_residuals(s.f);
        size_t invalid = 0;
        for (uint32_t fr = 0; r && fr < in.frames; fr++)
            invalid += r[(size_t)fr * (in.points + 1) + idx] < 0;
        CHECK_MSG(invalid == in.frames, "%s: new point valid in %u frames", b->name,
                  in.frames - (unsigned)invalid);
        same_points(t, a, s.f, NULL, in.points, 0, in.frames, "add point");
        same_analog(t, a, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(a), "add point");
        if (b->is_wg) {
            int gp[WG_POINTS + 1] = {0, 1, 2, 3, -1};
            wg_points_are(t, s.f, gp, WG_POINTS + 1, 0, "add point");
        }
        saved_free(&s);
    }
    c3d_close(f);

    if (in.points < 2) {
        c3d_close(a);
        return;
    }
    f = open_base(t, b);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_remove_point(f, 1), C3D_OK);
    CHECK_EQ_INT(c3d_remove_point(f, in.points), C3D_ERR_RANGE);
    if (save_check(
            t, b, f,
            SKIP_LIST("POINT:USED", "POINT:LABELS", "POINT:DESCRIPTIONS", "POINT:DATA_START"),
            "remove point", &s)) {
        CHECK_EQ_UINT(s.lay.points, in.points - 1);
        long map[512] = {0};
        size_t n = in.points - 1 < 512 ? in.points - 1 : 512;
        for (size_t j = 0; j < n; j++) map[j] = j == 0 ? 0 : (long)j + 1;
        same_points(t, a, s.f, map, n, 0, in.frames, "remove point");
        for (size_t j = 1; j < n; j++)
            CHECK_EQ_STR(c3d_point_label(s.f, j), c3d_point_label(a, j + 1));
        same_analog(t, a, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(a), "remove point");
        if (b->is_wg) {
            int gp[WG_POINTS - 1] = {0, 2, 3};
            wg_points_are(t, s.f, gp, WG_POINTS - 1, 0, "remove point");
        }
        saved_free(&s);
    }
    c3d_close(f);
    c3d_close(a);
}

static void edit_channels(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    c3d_info in;
    c3d_file_info(a, &in);
    if (in.analog_channels < 2) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    size_t idx = 0;
    CHECK_EQ_INT(c3d_add_analog(f, "NEWCH", "new channel", "mV", 5, 0.125, &idx), C3D_OK);
    CHECK_EQ_UINT(idx, in.analog_channels);
    saved s;
    static const char *const chan_params[] = {"ANALOG:USED",
                                              "ANALOG:LABELS",
                                              "ANALOG:DESCRIPTIONS",
                                              "ANALOG:UNITS",
                                              "ANALOG:SCALE",
                                              "ANALOG:OFFSET",
                                              "ANALOG:GEN_SCALE",
                                              "POINT:DATA_START",
                                              "FORCE_PLATFORM:CHANNEL",
                                              NULL};
    if (save_check(t, b, f, chan_params, "add channel", &s)) {
        CHECK_EQ_UINT(s.lay.analog, in.analog_channels + 1);
        CHECK_EQ_STR(c3d_analog_label(s.f, idx), "NEWCH");
        CHECK_EQ_STR(c3d_analog_unit(s.f, idx), "mV");
        c3d_channel_scaling sc;
        CHECK(c3d_analog_scaling(s.f, idx, &sc) == C3D_OK && sc.offset == 5 && sc.scale == 0.125);
        for (size_t c = 0; c < in.analog_channels; c++) {
            c3d_channel_scaling x, y;
            c3d_analog_scaling(a, c, &x);
            c3d_analog_scaling(s.f, c, &y);
            CHECK_MSG(x.offset == y.offset && x.scale == y.scale && x.gen_scale == y.gen_scale,
                      "%s: channel %zu scaling changed", b->name, c);
        }
        const float *raw = c3d_analog_raw(s.f);
        size_t nonzero = 0;
        for (uint64_t k = 0; raw && k < c3d_analog_samples(s.f); k++)
            nonzero += raw[k * (in.analog_channels + 1) + idx] != 0;
        CHECK_MSG(nonzero == 0, "%s: new channel has %zu non-zero samples", b->name, nonzero);
        same_analog(t, a, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(a), "add channel");
        same_points(t, a, s.f, NULL, in.points, 0, in.frames, "add channel");
        if (b->is_wg) {
            int gc[WG_CHANNELS + 1] = {0, 1, 2, -1};
            wg_analog_is(t, s.f, gc, WG_CHANNELS + 1, 0, "add channel");
        }
        saved_free(&s);
    }
    c3d_close(f);

    /* removal, FORCE_PLATFORM:CHANNEL renumbered (spec 9.1: 1-based) */
    for (size_t rm = 0; rm < 2; rm++) {
        size_t ch = rm == 0 ? 1 : in.analog_channels - 1;
        f = open_base(t, b);
        REQUIRE(f != NULL);
        long before[64];
        size_t nb = 0;
        const c3d_param *pc = c3d_find_param(a, "FORCE_PLATFORM:CHANNEL");
        for (size_t i = 0; pc && i < c3d_param_elements(pc) && i < 64; i++) {
            int32_t v = 0;
            c3d_param_int(pc, i, &v);
            before[nb++] = v;
        }
        CHECK_EQ_INT(c3d_remove_analog(f, ch), C3D_OK);
        CHECK_EQ_INT(c3d_remove_analog(f, in.analog_channels), C3D_ERR_RANGE);
        char what[64];
        snprintf(what, sizeof what, "remove channel %zu", ch);
        if (save_check(t, b, f, chan_params, what, &s)) {
            CHECK_EQ_UINT(s.lay.analog, in.analog_channels - 1);
            long map[512];
            size_t n = in.analog_channels - 1;
            for (size_t j = 0; j < n && j < 512; j++) map[j] = j < ch ? (long)j : (long)j + 1;
            same_analog(t, a, s.f, map, n, 0, c3d_analog_samples(a), what);
            same_points(t, a, s.f, NULL, in.points, 0, in.frames, what);
            for (size_t j = 0; j < n; j++) {
                CHECK_EQ_STR(c3d_analog_label(s.f, j), c3d_analog_label(a, (size_t)map[j]));
                c3d_channel_scaling x, y;
                c3d_analog_scaling(a, (size_t)map[j], &x);
                c3d_analog_scaling(s.f, j, &y);
                CHECK_MSG(x.offset == y.offset && x.scale == y.scale,
                          "%s: %s scaling of channel %zu wrong", b->name, what, j);
            }
            if (nb) {
                long after[64];
                size_t na = 0;
                if (CHECK(saved_ints(t, &s, "FORCE_PLATFORM", "CHANNEL", after, 64, &na))) {
                    CHECK_EQ_UINT(na, nb);
                    long gone = (long)ch + 1;
                    for (size_t i = 0; i < na && i < nb; i++) {
                        long want = before[i] == gone  ? 0
                                    : before[i] > gone ? before[i] - 1
                                                       : before[i];
                        CHECK_MSG(after[i] == want,
                                  "%s: %s: FORCE_PLATFORM:CHANNEL[%zu] = %ld, expected %ld "
                                  "(was %ld)",
                                  b->name, what, i, after[i], want, before[i]);
                    }
                }
            }
            if (b->is_wg && rm == 0) {
                int gc[2] = {0, 2};
                wg_analog_is(t, s.f, gc, 2, 0, what);
                long want[6] = {2, 0, 1, 2, 0, 1}, got[6];
                size_t ng2 = 0;
                if (saved_ints(t, &s, "FORCE_PLATFORM", "CHANNEL", got, 6, &ng2) && ng2 == 6)
                    CHECK_MSG(!memcmp(want, got, sizeof want),
                              "wg: CHANNEL after removing channel 2: %ld %ld %ld %ld %ld %ld",
                              got[0], got[1], got[2], got[3], got[4], got[5]);
            }
            saved_free(&s);
        }
        c3d_close(f);
    }
    c3d_close(a);
}

/* ---- frames and data --------------------------------------------------------- */

static void edit_cut_frames(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    c3d_info in;
    c3d_file_info(a, &in);
    uint32_t first = 3, n = in.frames > 10 ? in.frames / 2 : in.frames - 3;
    CHECK_EQ_INT(c3d_cut_frames(f, in.frames, 1), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_cut_frames(f, first, in.frames), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_cut_frames(f, first, n), C3D_OK);
    saved s;
    if (save_check(t, b, f,
                   SKIP_LIST("POINT:FRAMES", "POINT:DATA_START", "POINT:LONG_FRAMES",
                             "TRIAL:ACTUAL_START_FIELD", "TRIAL:ACTUAL_END_FIELD"),
                   "cut frames", &s)) {
        c3d_info out;
        c3d_file_info(s.f, &out);
        CHECK_EQ_UINT(s.lay.frames, n);
        CHECK_EQ_UINT(out.frames, n);
        CHECK_EQ_UINT(out.first_frame, in.first_frame + first);
        CHECK_EQ_UINT(out.last_frame, in.first_frame + first + n - 1);
        CHECK_MSG(s.lay.first_frame == in.first_frame + first &&
                      s.lay.last_frame == in.first_frame + first + n - 1,
                  "%s: header words 4/5 = %u/%u, expected %u/%u", b->name, s.lay.first_frame,
                  s.lay.last_frame, in.first_frame + first, in.first_frame + first + n - 1);
        same_points(t, a, s.f, NULL, in.points, first, n, "cut frames");
        same_analog(t, a, s.f, NULL, in.analog_channels, (uint64_t)first * in.samples_per_frame,
                    (uint64_t)n * in.samples_per_frame, "cut frames");
        CHECK_EQ_UINT(c3d_analog_samples(s.f), (uint64_t)n * in.samples_per_frame);
        if (b->is_wg) {
            int gp[WG_POINTS] = {0, 1, 2, 3}, gc[WG_CHANNELS] = {0, 1, 2};
            wg_points_are(t, s.f, gp, WG_POINTS, (int)first, "cut frames");
            wg_analog_is(t, s.f, gc, WG_CHANNELS, (int)first, "cut frames");
        }
        /* TRIAL fields, where the file has them, follow (spec 6.2: two
         * words, low first) */
        if (c3d_find_param(a, "TRIAL:ACTUAL_START_FIELD")) {
            long st[2] = {0, 0}, en[2] = {0, 0};
            size_t k1 = 0, k2 = 0;
            uint32_t want_first = in.first_frame + first, want_last = want_first + n - 1;
            if (CHECK(saved_ints(t, &s, "TRIAL", "ACTUAL_START_FIELD", st, 2, &k1) &&
                      saved_ints(t, &s, "TRIAL", "ACTUAL_END_FIELD", en, 2, &k2)))
                CHECK_MSG(k1 == 2 && k2 == 2 &&
                              (uint32_t)((st[0] & 0xFFFF) | ((st[1] & 0xFFFF) << 16)) ==
                                  want_first &&
                              (uint32_t)((en[0] & 0xFFFF) | ((en[1] & 0xFFFF) << 16)) == want_last,
                          "%s: TRIAL fields %ld,%ld / %ld,%ld after the cut, expected %u / %u",
                          b->name, st[0], st[1], en[0], en[1], want_first, want_last);
        }
        /* events stay on their frames (header times count from the first
         * stored frame; EVENT group times are capture-absolute) */
        CHECK_EQ_UINT(c3d_event_count(s.f), c3d_event_count(a));
        for (size_t i = 0; i < c3d_event_count(a) && i < c3d_event_count(s.f); i++) {
            c3d_event x, y;
            c3d_event_at(a, i, &x);
            c3d_event_at(s.f, i, &y);
            CHECK_MSG(x.frame == y.frame && !strcmp(x.label, y.label),
                      "%s: event %zu \"%s\" frame %lld -> \"%s\" %lld", b->name, i, x.label,
                      (long long)x.frame, y.label, (long long)y.frame);
        }
        saved_free(&s);
    }
    /* first frame renumbered explicitly */
    CHECK_EQ_INT(c3d_set_first_frame(f, 0), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_first_frame(f, 100), C3D_OK);
    if (save_check(t, b, f,
                   SKIP_LIST("POINT:FRAMES", "POINT:DATA_START", "POINT:LONG_FRAMES",
                             "TRIAL:ACTUAL_START_FIELD", "TRIAL:ACTUAL_END_FIELD"),
                   "set first frame", &s)) {
        CHECK_MSG(s.lay.first_frame == 100 && s.lay.last_frame == 100 + n - 1,
                  "%s: header words 4/5 = %u/%u, expected 100/%u", b->name, s.lay.first_frame,
                  s.lay.last_frame, 100 + n - 1);
        saved_free(&s);
    }
    /* grow again: new frames invalid, analog 0 */
    CHECK_EQ_INT(c3d_set_frame_count(f, n + 4), C3D_OK);
    if (save_check(t, b, f,
                   SKIP_LIST("POINT:FRAMES", "POINT:DATA_START", "POINT:LONG_FRAMES",
                             "TRIAL:ACTUAL_START_FIELD", "TRIAL:ACTUAL_END_FIELD"),
                   "grow frames", &s)) {
        CHECK_EQ_UINT(s.lay.frames, n + 4);
        const float *r = c3d_residuals(s.f);
        const float *raw = c3d_analog_raw(s.f);
        size_t bad = 0;
        for (uint32_t fr = n; fr < n + 4; fr++) {
            for (size_t p = 0; r && p < in.points; p++) bad += !(r[(size_t)fr * in.points + p] < 0);
            for (size_t k = 0; raw && k < (size_t)in.samples_per_frame * in.analog_channels; k++)
                bad += raw[(size_t)fr * in.samples_per_frame * in.analog_channels + k] != 0;
        }
        CHECK_MSG(bad == 0, "%s: %zu values of the added frames not invalid/0", b->name, bad);
        same_points(t, a, s.f, NULL, in.points, first, n, "grow frames");
        saved_free(&s);
    }
    c3d_close(f);
    c3d_close(a);
}

static void edit_data(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    c3d_info in;
    c3d_file_info(a, &in);
    if (in.points < 4 || in.frames < 6) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    /* frames 2..4, points {3, 0}; entry (frame 3, point 0) invalid by NaN;
     * values multiples of the file's scale so that they are exact */
    double s = fabs(in.point_scale);
    uint32_t pts[2] = {3, 0};
    float xyz[3 * 2 * 3], res[3 * 2];
    uint8_t cam[3 * 2];
    for (int k = 0; k < 6; k++) {
        xyz[3 * k] = (float)(s * (100 + k));
        xyz[3 * k + 1] = (float)(-s * (200 + 3 * k));
        xyz[3 * k + 2] = (float)(s * 7 * k);
        res[k] = (float)(s * (k + 1));
        cam[k] = (uint8_t)(0x40 | k);
    }
    xyz[3 * 3 + 1] = NAN; /* frame 3, point 0 */
    CHECK_EQ_INT(c3d_set_point_data(f, 2, 3, pts, 2, xyz, res, cam), C3D_OK);
    CHECK_EQ_INT(c3d_set_point_data(f, in.frames - 1, 2, pts, 2, xyz, res, cam), C3D_ERR_RANGE);
    uint32_t badp[1] = {in.points};
    CHECK_EQ_INT(c3d_set_point_data(f, 0, 1, badp, 1, xyz, res, cam), C3D_ERR_RANGE);
    /* analog samples 4..9 of channels {1, 0} */
    float raw[6 * 2];
    for (int k = 0; k < 12; k++) raw[k] = (float)(1000 + 17 * k);
    uint32_t chs[2] = {1, 0};
    int have_analog = in.analog_channels >= 2 && c3d_analog_samples(a) >= 10;
    if (have_analog) CHECK_EQ_INT(c3d_set_analog_raw(f, 4, 6, chs, 2, raw), C3D_OK);
    saved sv;
    /* data edits leave every parameter record as it was */
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "replace data", &sv)) {
        const float *x = c3d_points(sv.f), *r = c3d_residuals(sv.f);
        const uint8_t *c = c3d_cameras(sv.f);
        REQUIRE(x && r && c);
        size_t bad = 0;
        for (int fr = 0; fr < 3; fr++)
            for (int j = 0; j < 2; j++) {
                int k = fr * 2 + j;
                size_t e = (size_t)(2 + fr) * in.points + pts[j];
                if (k == 3) {
                    bad += !(r[e] < 0 && isnan(x[3 * e]) && c[e] == 0);
                    continue;
                }
                bad += x[3 * e] != xyz[3 * k] || x[3 * e + 1] != xyz[3 * k + 1] ||
                       x[3 * e + 2] != xyz[3 * k + 2] || r[e] != res[k] || c[e] != cam[k];
            }
        CHECK_MSG(bad == 0, "%s: %zu replaced point values not read back", b->name, bad);
        /* the rest unchanged */
        long map[2048];
        size_t np = in.points < 2048 ? in.points : 2048;
        for (size_t j = 0; j < np; j++) map[j] = j == 0 || j == 3 ? -1 : (long)j;
        same_points(t, a, sv.f, map, np, 0, in.frames, "replace data (other points)");
        same_points(t, a, sv.f, NULL, in.points, 0, 2, "replace data (frames 0-1)");
        same_points_at(t, a, sv.f, NULL, in.points, 5, 5, in.frames - 5,
                       "replace data (frames 5-)");
        if (have_analog) {
            const float *ar = c3d_analog_raw(sv.f);
            size_t abad = 0;
            for (int sm = 0; sm < 6; sm++)
                for (int j = 0; j < 2; j++)
                    abad += ar[(size_t)(4 + sm) * in.analog_channels + chs[j]] != raw[sm * 2 + j];
            CHECK_MSG(abad == 0, "%s: %zu replaced analog samples not read back", b->name, abad);
            same_analog(t, a, sv.f, NULL, in.analog_channels, 0, 4, "replace analog (before)");
            same_analog_at(t, a, sv.f, NULL, in.analog_channels, 10, 10, c3d_analog_samples(a) - 10,
                           "replace analog (after)");
            long amap[256];
            size_t na = in.analog_channels < 256 ? in.analog_channels : 256;
            for (size_t j = 0; j < na; j++) amap[j] = j < 2 ? -1 : (long)j;
            same_analog(t, a, sv.f, amap, na, 0, c3d_analog_samples(a), "replace analog (others)");
        }
        saved_free(&sv);
    }
    float bad_raw = INFINITY;
    if (have_analog) CHECK_EQ_INT(c3d_set_analog_raw(f, 0, 1, chs, 1, &bad_raw), C3D_ERR_ENCODE);
    c3d_close(f);
    c3d_close(a);
}

/* ---- events ---------------------------------------------------------------- */

static void check_header_events(test_ctx *t, const saved *s, const char *const *labels,
                                const float *times, int n, const char *what)
{
    int proc = s->lay.proc;
    CHECK_MSG(wt_hword(s->bytes, 151, proc) == n, "%s: header word 151 = %u, expected %d", what,
              wt_hword(s->bytes, 151, proc), n);
    CHECK_MSG(wt_hword(s->bytes, 150, proc) == 12345, "%s: word 150 = %u", what,
              wt_hword(s->bytes, 150, proc));
    for (int i = 0; i < n; i++) {
        char l[5] = "    ";
        memcpy(l, labels[i], strlen(labels[i]));
        CHECK_MSG(!memcmp(s->bytes + 396 + 4 * i, l, 4), "%s: header event %d label \"%.4s\"", what,
                  i, (const char *)s->bytes + 396 + 4 * i);
        CHECK_MSG(wt_f32(s->bytes + 304 + 4 * i, proc) == times[i],
                  "%s: header event %d time %.9g, expected %.9g", what, i,
                  (double)wt_f32(s->bytes + 304 + 4 * i, proc), (double)times[i]);
    }
}

static void check_group_events(test_ctx *t, const saved *s, const char *const *labels,
                               const double *times, int n, const char *what)
{
    wt_params p;
    if (!CHECK(wt_parse(s->bytes, s->n, &p) == 0)) return;
    const wt_rec *u = wt_find(&p, "EVENT", "USED"), *l = wt_find(&p, "EVENT", "LABELS"),
                 *tm = wt_find(&p, "EVENT", "TIMES"), *cx = wt_find(&p, "EVENT", "CONTEXTS");
    if (CHECK_MSG(u && l && tm && cx, "%s: EVENT parameters missing", what)) {
        CHECK_MSG(wt_unum(s->bytes, &p, u, 0) == (unsigned)n, "%s: EVENT:USED %u, expected %d",
                  what, wt_unum(s->bytes, &p, u, 0), n);
        CHECK_MSG(l->ndims == 2 && l->dims[1] == n, "%s: EVENT:LABELS has %d entries", what,
                  l->dims[1]);
        CHECK_MSG(cx->ndims == 2 && cx->dims[1] == n, "%s: EVENT:CONTEXTS has %d entries", what,
                  cx->dims[1]);
        CHECK_MSG(tm->ndims == 2 && tm->dims[0] == 2 && tm->dims[1] == n,
                  "%s: EVENT:TIMES not (2, %d)", what, n);
        char buf[300];
        for (int i = 0; i < n && l->dims[1] == n && tm->dims[1] == n; i++) {
            CHECK_EQ_STR(wt_str(s->bytes, l, (size_t)i, buf, sizeof buf), labels[i]);
            double tt = 60 * wt_num(s->bytes, &p, tm, 2 * (size_t)i) +
                        wt_num(s->bytes, &p, tm, 2 * (size_t)i + 1);
            CHECK_MSG(fabs(tt - times[i]) < 1e-6, "%s: EVENT:TIMES %d = %.9g, expected %.9g", what,
                      i, tt, times[i]);
        }
    }
    wt_params_free(&p);
}

static void event_of(c3d_event *e, c3d_event_source src, const char *label, double time)
{
    memset(e, 0, sizeof *e);
    e->source = src;
    e->label = label;
    e->context = src == C3D_EVENT_PARAMETER ? "General" : "";
    e->description = "";
    e->subject = "";
    e->time = time;
    e->status = 1;
}

/* A sample file with header events and no EVENT group: the group is made,
 * the header events stay. */
static void edit_events_sample(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f || c3d_find_group(a, "EVENT") != NULL || c3d_event_count(a) < 2) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    size_t nh = c3d_event_count(a);
    c3d_event e;
    event_of(&e, C3D_EVENT_PARAMETER, "Foot Strike", 1.5);
    e.subject = "Pat";
    CHECK_EQ_INT(c3d_add_event(f, &e, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_remove_event(f, 0), C3D_OK); /* the first header event */
    saved s;
    if (save_check(t, b, f, SKIP_LIST("EVENT:*", "EVENT", "POINT:DATA_START"), "sample events",
                   &s)) {
        CHECK_EQ_UINT(c3d_event_count(s.f), nh);
        CHECK_EQ_UINT(wt_hword(s.bytes, 151, s.lay.proc), nh - 1);
        for (size_t i = 1; i < nh; i++) {
            c3d_event x, y;
            c3d_event_at(a, i, &x);
            c3d_event_at(s.f, i - 1, &y);
            CHECK_MSG(!strcmp(x.label, y.label) && x.time == y.time && x.frame == y.frame,
                      "%s: header event %zu \"%s\" became \"%s\"", b->name, i, x.label, y.label);
        }
        const char *labels[1] = {"Foot Strike"};
        double times[1] = {1.5};
        check_group_events(t, &s, labels, times, 1, "sample events");
        c3d_event y;
        if (CHECK(c3d_event_at(s.f, nh - 1, &y) == C3D_OK)) {
            CHECK_EQ_STR(y.label, "Foot Strike");
            CHECK_EQ_STR(y.subject, "Pat");
            CHECK_EQ_INT(y.source, C3D_EVENT_PARAMETER);
        }
        saved_free(&s);
    }
    c3d_close(f);
    c3d_close(a);
}

static void edit_events(test_ctx *t, const base *b)
{
    if (!b->is_wg) {
        edit_events_sample(t, b);
        return;
    }
    c3d_file *f = open_base(t, b);
    if (!f) return;
    static const char *const event_params[] = {"EVENT:*", "POINT:DATA_START", NULL};
    c3d_event e;
    saved s;
    /* header: add, change, remove */
    event_of(&e, C3D_EVENT_HEADER, "LHS2", 0.2);
    size_t idx = 99;
    CHECK_EQ_INT(c3d_add_event(f, &e, &idx), C3D_OK);
    CHECK_EQ_UINT(idx, 2);
    CHECK_EQ_UINT(c3d_event_count(f), 5);
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "add header event", &s)) {
        const char *labels[3] = {"RHS1", "LTO1", "LHS2"};
        float times[3] = {(float)wg_hev_times[0], (float)wg_hev_times[1], 0.2f};
        check_header_events(t, &s, labels, times, 3, "add header event");
        CHECK_EQ_UINT(c3d_event_count(s.f), 5);
        c3d_event x;
        if (CHECK(c3d_event_at(s.f, 2, &x) == C3D_OK)) {
            CHECK_EQ_STR(x.label, "LHS2");
            CHECK_EQ_INT(x.source, C3D_EVENT_HEADER);
            CHECK_EQ_INT(x.frame, 1 + 10); /* first frame + round(0.2 * 50) */
        }
        saved_free(&s);
    }
    event_of(&e, C3D_EVENT_HEADER, "RTO1", 0.1);
    CHECK_EQ_INT(c3d_set_event(f, 0, &e), C3D_OK);
    event_of(&e, C3D_EVENT_PARAMETER, "wrong list", 0.1);
    CHECK_EQ_INT(c3d_set_event(f, 0, &e), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_event(f, 99, &e), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_remove_event(f, 1), C3D_OK); /* LTO1 */
    CHECK_EQ_INT(c3d_remove_event(f, 99), C3D_ERR_RANGE);
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "change/remove header event", &s)) {
        const char *labels[2] = {"RTO1", "LHS2"};
        float times[2] = {0.1f, 0.2f};
        check_header_events(t, &s, labels, times, 2, "change/remove header event");
        /* the unused slot is cleared */
        CHECK_MSG(!memcmp(s.bytes + 396 + 8, "    ", 4) || s.bytes[396 + 8] == 0,
                  "slot 3 label not cleared");
        CHECK_EQ_UINT(c3d_event_count(s.f), 4);
        saved_free(&s);
    }
    /* EVENT group: add, change, remove */
    event_of(&e, C3D_EVENT_PARAMETER, "Foot Strike 2", 0.16);
    e.icon_id = 5;
    e.subject = "Ann";
    CHECK_EQ_INT(c3d_add_event(f, &e, &idx), C3D_OK);
    CHECK_EQ_UINT(idx, 4);
    if (save_check(t, b, f, event_params, "add group event", &s)) {
        const char *labels[3] = {wg_gev_labels[0], wg_gev_labels[1], "Foot Strike 2"};
        double times[3] = {(double)(float)wg_gev_times[0], (double)(float)wg_gev_times[1],
                           (double)(float)0.16};
        check_group_events(t, &s, labels, times, 3, "add group event");
        c3d_event x;
        if (CHECK(c3d_event_at(s.f, 4, &x) == C3D_OK)) {
            CHECK_EQ_STR(x.label, "Foot Strike 2");
            CHECK_EQ_STR(x.context, "General");
            CHECK_EQ_STR(x.subject, "Ann");
            CHECK_EQ_INT(x.icon_id, 5);
            CHECK_EQ_INT(x.frame, 9); /* round(0.16 * 50) + 1 */
        }
        if (CHECK(c3d_event_at(s.f, 2, &x) == C3D_OK)) {
            CHECK_EQ_STR(x.label, wg_gev_labels[0]);
            CHECK_EQ_STR(x.context, wg_gev_contexts[0]);
            CHECK_EQ_INT(x.icon_id, 1);
        }
        saved_free(&s);
    }
    event_of(&e, C3D_EVENT_PARAMETER, "Changed", 61.25);
    CHECK_EQ_INT(c3d_set_event(f, 2, &e), C3D_OK);
    CHECK_EQ_INT(c3d_remove_event(f, 3), C3D_OK); /* Foot Off */
    if (save_check(t, b, f, event_params, "change/remove group event", &s)) {
        const char *labels[2] = {"Changed", "Foot Strike 2"};
        double times[2] = {61.25, (double)(float)0.16};
        check_group_events(t, &s, labels, times, 2, "change/remove group event");
        check_header_events(t, &s, (const char *const[]){"RTO1", "LHS2"},
                            (const float[]){0.1f, 0.2f}, 2, "header events kept");
        CHECK_EQ_UINT(c3d_event_count(s.f), 4);
        c3d_event x;
        if (CHECK(c3d_event_at(s.f, 2, &x) == C3D_OK)) {
            CHECK_EQ_STR(x.label, "Changed");
            CHECK_EQ_DBL(x.time, 61.25);
        }
        /* EVENT:TIMES minutes, then seconds (spec 8.2) */
        wt_params p;
        if (CHECK(wt_parse(s.bytes, s.n, &p) == 0)) {
            const wt_rec *r = wt_find(&p, "EVENT", "TIMES");
            if (CHECK(r != NULL))
                CHECK_MSG(wt_num(s.bytes, &p, r, 0) == 1 && wt_num(s.bytes, &p, r, 1) == 1.25,
                          "EVENT:TIMES[.,0] = %g %g, expected 1 1.25", wt_num(s.bytes, &p, r, 0),
                          wt_num(s.bytes, &p, r, 1));
        }
        wt_params_free(&p);
        saved_free(&s);
    }
    /* remove everything */
    while (c3d_event_count(f) > 0)
        if (!CHECK(c3d_remove_event(f, 0) == C3D_OK)) break;
    if (save_check(t, b, f, event_params, "remove all events", &s)) {
        CHECK_EQ_UINT(c3d_event_count(s.f), 0);
        CHECK_EQ_UINT(wt_hword(s.bytes, 151, s.lay.proc), 0);
        check_group_events(t, &s, NULL, NULL, 0, "remove all events");
        saved_free(&s);
    }
    c3d_close(f);
}

/* ---- the parameter section grows ------------------------------------------ */

static void edit_grow_section(test_ctx *t, const base *b)
{
    c3d_file *a = open_base(t, b), *f = open_base(t, b);
    if (!a || !f) {
        c3d_close(a);
        c3d_close(f);
        return;
    }
    c3d_info in;
    c3d_file_info(a, &in);
    char *text = malloc(200 * 200);
    REQUIRE(text != NULL);
    for (int i = 0; i < 200 * 200; i++) text[i] = (char)('A' + i % 26);
    int d[2] = {200, 200};
    CHECK_EQ_INT(c3d_set_param(f, "BIG:TEXT", C3D_TYPE_CHAR, 2, d, text, "40000 bytes"), C3D_OK);
    saved s;
    if (save_check(t, b, f, SKIP_LIST("POINT:DATA_START"), "grow the parameter section", &s)) {
        CHECK_MSG(s.lay.param_blocks >= (int)((40000 + 511) / 512),
                  "%s: %d parameter blocks after adding 40000 bytes", b->name, s.lay.param_blocks);
        CHECK_MSG(s.lay.data_start > in.data_start, "%s: DATA_START %u did not move (was %u)",
                  b->name, s.lay.data_start, in.data_start);
        /* no private blocks: data right after the parameters */
        if (in.data_start == in.parameter_block + in.parameter_blocks)
            CHECK_MSG(s.lay.data_start == s.lay.param_block + (unsigned)s.lay.param_blocks,
                      "%s: DATA_START %u, parameters end before block %u", b->name,
                      s.lay.data_start, s.lay.param_block + (unsigned)s.lay.param_blocks);
        same_points(t, a, s.f, NULL, in.points, 0, in.frames, "grown section");
        same_analog(t, a, s.f, NULL, in.analog_channels, 0, c3d_analog_samples(a), "grown section");
        const c3d_param *p = c3d_find_param(s.f, "BIG:TEXT");
        CHECK(p && c3d_param_data_size(p) == 40000 && !memcmp(c3d_param_data(p), text, 40000));
        saved_free(&s);
    }
    /* beyond 255 blocks: refused, not written wrong */
    CHECK_EQ_INT(c3d_set_param(f, "BIG:TEXT2", C3D_TYPE_CHAR, 2, d, text, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_param(f, "BIG:TEXT3", C3D_TYPE_CHAR, 2, d, text, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_param(f, "BIG:TEXT4", C3D_TYPE_CHAR, 2, d, text, NULL), C3D_OK);
    void *out = NULL;
    size_t n = 0;
    c3d_status st = c3d_save_memory(f, NULL, &out, &n, NULL);
    CHECK_MSG(st != C3D_OK, "%s: a 160000-byte parameter section (> 255 blocks) was saved",
              b->name);
    if (st == C3D_OK) c3d_free(out);
    free(text);
    c3d_close(f);
    c3d_close(a);
}

/* ---- rates ----------------------------------------------------------------- */

static void edit_rates(test_ctx *t, const base *b)
{
    c3d_file *f = open_base(t, b);
    if (!f) return;
    c3d_info in;
    c3d_file_info(f, &in);
    CHECK_EQ_INT(c3d_set_rates(f, 0, in.samples_per_frame), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_rates(f, 125, in.samples_per_frame), C3D_OK);
    saved s;
    if (save_check(t, b, f, SKIP_LIST("POINT:RATE", "ANALOG:RATE", "POINT:DATA_START"), "set rates",
                   &s)) {
        CHECK_EQ_DBL(s.lay.rate, 125);
        c3d_info out;
        c3d_file_info(s.f, &out);
        CHECK_EQ_DBL(out.point_rate, 125);
        if (in.analog_channels) CHECK_EQ_DBL(out.analog_rate, 125.0 * in.samples_per_frame);
        saved_free(&s);
    }
    c3d_close(f);
}

/* ---- save after edit in another encoding ---------------------------------- */

static void edit_then_convert(test_ctx *t, const base *b)
{
    c3d_file *f = open_base(t, b);
    if (!f) return;
    CHECK_EQ_INT(c3d_add_point(f, "CONVPT", "", NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_param_string(f, "CONV:NOTE", "edited then converted"), C3D_OK);
    static const c3d_processor procs[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
    for (int pi = 0; pi < 3; pi++) {
        c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
        o.processor = procs[pi];
        void *out = NULL;
        size_t n = 0;
        if (!CHECK(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_OK)) continue;
        char what[128];
        snprintf(what, sizeof what, "%s edited -> processor %d", b->name, (int)procs[pi]);
        WT_CHECK_LAYOUT(out, n, what, NULL);
        c3d_file *g = OPEN_MEM(out, n, NULL);
        if (g) {
            wt_compare_params(t, f, g, wt_layout_params, what);
            wt_compare_events(t, f, g, what);
            CHECK_EQ_STR(c3d_param_string(c3d_find_param(g, "CONV:NOTE"), 0),
                         "edited then converted");
            c3d_close(g);
        }
        c3d_free(out);
    }
    c3d_close(f);
}

/* ---- integer storage: POINT:SCALE and refusals (issue item 5) -------------- */

static void test_int_scale_choice(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_INTEL, C3DGEN_INT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    REQUIRE(f != NULL);
    /* data that still fit: the file's own scale stays */
    float xyz[3] = {100.25f, -8000.0f, 8191.75f};
    uint32_t p0[1] = {0};
    CHECK_EQ_INT(c3d_set_point_data(f, 0, 1, p0, 1, xyz, NULL, NULL), C3D_OK);
    void *out = NULL;
    size_t n = 0;
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "data within the scale", &lay);
        CHECK_MSG(lay.scale == (float)WG_SCALE, "kept scale: %.9g, expected 0.25",
                  (double)lay.scale);
        c3d_file *g = OPEN_MEM(out, n, NULL);
        if (g) {
            const float *x = c3d_points(g);
            CHECK(x && x[0] == 100.25f && x[1] == -8000.0f && x[2] == 8191.75f);
            c3d_close(g);
        }
        c3d_free(out);
    }
    /* data that no longer fit: max|coordinate| / 32000 */
    xyz[1] = -10000.0f;
    CHECK_EQ_INT(c3d_set_point_data(f, 0, 1, p0, 1, xyz, NULL, NULL), C3D_OK);
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "data beyond the scale", &lay);
        CHECK_MSG(lay.scale == (float)(10000.0 / 32000.0), "new scale %.9g, expected %.9g",
                  (double)lay.scale, 10000.0 / 32000.0);
        c3d_file *g = OPEN_MEM(out, n, NULL);
        if (g) {
            const float *x = c3d_points(g);
            double u = 10000.0 / 32000.0;
            CHECK(x != NULL);
            if (x) {
                CHECK_NEAR(x[0], 100.25, u);
                CHECK_NEAR(x[1], -10000.0, u);
                CHECK_NEAR(x[2], 8191.75, u);
            }
            c3d_close(g);
        }
        c3d_free(out);
    }
    c3d_close(f);
    free(bytes);
}

static void test_int_refusals_leave_target(test_ctx *t)
{
    char *dir = wt_make_temp_dir();
    REQUIRE(dir != NULL);
    char existing[4096], absent[4096];
    snprintf(existing, sizeof existing, "%s/existing.c3d", dir);
    snprintf(absent, sizeof absent, "%s/absent.c3d", dir);
    static const uint8_t marker[] = "previous content of the target";
    REQUIRE(c3dgen_write_file(existing, marker, sizeof marker) == 0);

    for (int s = 1; s <= 2; s++) {
        size_t size = 0;
        uint8_t *bytes = wg_build(C3DGEN_DEC, s, &size);
        c3d_file *f = OPEN_MEM(bytes, size, NULL);
        if (f == NULL) {
            free(bytes);
            continue;
        }
        /* max |coordinate| is 1234.75 + ...: at a fixed 0.01 it needs > 32767 */
        c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
        o.storage = C3D_STORAGE_INT;
        o.point_scale = 0.01;
        c3d_error err;
        memset(&err, 0, sizeof err);
        CHECK_EQ_INT(c3d_save_path(f, existing, &o, &err), C3D_ERR_ENCODE);
        CHECK_EQ_INT(err.code, C3D_ERR_ENCODE);
        CHECK(err.message != NULL);
        CHECK_EQ_INT(c3d_save_path(f, absent, &o, NULL), C3D_ERR_ENCODE);
        void *out = NULL;
        size_t n = 0;
        CHECK_EQ_INT(c3d_save_memory(f, &o, &out, &n, NULL), C3D_ERR_ENCODE);
        size_t en = 0;
        uint8_t *now = wt_read_file(existing, &en);
        CHECK_MSG(now && en == sizeof marker && !memcmp(now, marker, en),
                  "refused save changed the existing target");
        free(now);
        CHECK_MSG(!wt_exists(absent), "refused save created the target");
        char listing[1024];
        CHECK_MSG(wt_list_dir(dir, listing, sizeof listing) == 1, "refused save left files: %s",
                  listing);
        /* the same scale works where the data fit it (at 0.25) */
        o.point_scale = WG_SCALE;
        CHECK_EQ_INT(c3d_save_path(f, absent, &o, NULL), C3D_OK);
        CHECK(wt_exists(absent));
        unlink(absent);
        c3d_close(f);
        free(bytes);
    }

    /* the int16 boundary at a fixed scale of 0.1 */
    c3d_new_options no = C3D_NEW_OPTIONS_INIT;
    no.point_rate = 10;
    no.storage = C3D_STORAGE_INT;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &no, NULL) == C3D_OK);
    CHECK(c3d_add_point(f, "B", NULL, NULL) == C3D_OK);
    CHECK(c3d_set_frame_count(f, 1) == C3D_OK);
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.point_scale = 0.1;
    float fit[3] = {3276.7f, -3276.8f, 0};
    CHECK(c3d_set_point_data(f, 0, 1, NULL, 0, fit, NULL, NULL) == C3D_OK);
    void *out = NULL;
    size_t n = 0;
    if (CHECK_MSG(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_OK,
                  "3276.7 and -3276.8 fit int16 at scale 0.1")) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "int16 boundary", &lay);
        /* our decoding: the stored words are 32767 and -32768 */
        if (lay.ok) {
            const uint8_t *d = (const uint8_t *)out + (size_t)(lay.data_start - 1) * 512;
            CHECK_EQ_INT(wt_i16(d, lay.proc), 32767);
            CHECK_EQ_INT(wt_i16(d + 2, lay.proc), -32768);
        }
        c3d_free(out);
    }
    float over[3] = {3276.8f, 0, 0};
    CHECK(c3d_set_point_data(f, 0, 1, NULL, 0, over, NULL, NULL) == C3D_OK);
    CHECK_EQ_INT(c3d_save_memory(f, &o, &out, &n, NULL), C3D_ERR_ENCODE);
    CHECK_EQ_INT(c3d_save_path(f, absent, &o, NULL), C3D_ERR_ENCODE);
    CHECK(!wt_exists(absent));
    /* with the scale left to the library the same data are stored */
    o.point_scale = 0;
    if (CHECK(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_OK)) c3d_free(out);
    /* residuals: the byte holds residual / SCALE up to 255; a caller's scale
     * too fine for them is refused, never clipped */
    float small[3] = {1.0f, -1.0f, 0.5f}, res[1] = {10.0f};
    CHECK(c3d_set_point_data(f, 0, 1, NULL, 0, small, res, NULL) == C3D_OK);
    o.point_scale = 0.01; /* coordinates fit (100), residual would be 1000 */
    CHECK_MSG(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_ERR_ENCODE,
              "residual 10 at a fixed scale of 0.01 not refused");
    o.storage = C3D_STORAGE_FLOAT; /* the same byte in float files */
    CHECK_MSG(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_ERR_ENCODE,
              "residual 10 at a fixed scale of -0.01 (float) not refused");
    CHECK_EQ_INT(c3d_save_path(f, absent, &o, NULL), C3D_ERR_ENCODE);
    CHECK(!wt_exists(absent));
    o.storage = C3D_STORAGE_INT;
    o.point_scale = 0;
    if (CHECK(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "residual-limited scale", &lay);
        /* max(1 / 32000, 10 / 255) */
        CHECK_MSG(lay.scale == (float)(10.0 / 255.0), "scale %.9g, expected 10/255 = %.9g",
                  (double)lay.scale, 10.0 / 255.0);
        c3d_file *g = OPEN_MEM(out, n, NULL);
        if (g) {
            const float *r = c3d_residuals(g);
            CHECK(r != NULL);
            if (r) CHECK_NEAR(r[0], 10.0, 10.0 / 255.0);
            c3d_close(g);
        }
        c3d_free(out);
    }
    c3d_close(f);
    wt_remove_dir(dir);
    free(dir);
}

/* ---- header words a rewrite keeps (spec 10.13, 10.14) ------------------------- */

static void test_header_words_kept(test_ctx *t)
{
    c3dgen *g = wg_new(C3DGEN_INTEL, C3DGEN_INT);
    g->max_gap = 10;
    g->label_range_key = 12345;
    g->label_range_block = 77;
    size_t size = 0;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3dgen_free(g);
    for (int i = 24; i < 294; i++) bytes[i] = (uint8_t)(i * 7 + 1); /* words 13-147 */
    bytes[302] = 0xAB;                                              /* word 152 */
    bytes[303] = 0x01;
    bytes[394] = 0xCD;                                             /* word 198 */
    for (int i = 468; i < 512; i++) bytes[i] = (uint8_t)(255 - i); /* words 235-256 */
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    REQUIRE(f != NULL);
    CHECK(c3d_set_param_string(f, "WTEST:EXTRA", "an edit") == C3D_OK);
    CHECK(c3d_add_point(f, "HDRPT", NULL, NULL) == C3D_OK);
    static const c3d_processor procs[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
    for (int pi = 0; pi < 3; pi++) {
        c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
        o.processor = procs[pi];
        void *out = NULL;
        size_t n = 0;
        if (!CHECK(c3d_save_memory(f, &o, &out, &n, NULL) == C3D_OK)) continue;
        const uint8_t *b = out;
        int tp = (int)procs[pi];
        WT_CHECK_LAYOUT(b, n, "reserved words", NULL);
        CHECK_MSG(!memcmp(b + 24, bytes + 24, 270), "processor %d: words 13-147 not kept", tp);
        CHECK_MSG(b[302] == 0xAB && b[303] == 0x01, "processor %d: word 152 not kept", tp);
        CHECK_MSG(b[394] == 0xCD, "processor %d: word 198 not kept", tp);
        CHECK_MSG(!memcmp(b + 468, bytes + 468, 44), "processor %d: words 235-256 not kept", tp);
        CHECK_MSG(wt_hword(b, 6, tp) == 10, "processor %d: word 6 (max gap) = %u", tp,
                  wt_hword(b, 6, tp));
        CHECK_MSG(wt_hword(b, 148, tp) == 12345 && wt_hword(b, 149, tp) == 77,
                  "processor %d: words 148/149 = %u/%u", tp, wt_hword(b, 148, tp),
                  wt_hword(b, 149, tp));
        c3d_free(out);
    }
    c3d_close(f);
    free(bytes);
}

/* ---- saving leaves the handle alone; params-only handles ------------------- */

static void test_save_keeps_handle(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_DEC, C3DGEN_FLOAT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    REQUIRE(f != NULL);
    CHECK(c3d_add_point(f, "KEEP", NULL, NULL) == C3D_OK);
    void *first = NULL, *again = NULL, *other = NULL;
    size_t n1 = 0, n2 = 0, n3 = 0;
    c3d_info before, after;
    c3d_file_info(f, &before);
    REQUIRE(c3d_save_memory(f, NULL, &first, &n1, NULL) == C3D_OK);
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.processor = C3D_PROC_MIPS;
    o.storage = C3D_STORAGE_INT;
    CHECK(c3d_save_memory(f, &o, &other, &n3, NULL) == C3D_OK);
    CHECK(c3d_save_memory(f, NULL, &again, &n2, NULL) == C3D_OK);
    CHECK_MSG(first && again && n1 == n2 && !memcmp(first, again, n1),
              "a save in another encoding changed what the next save writes");
    c3d_file_info(f, &after);
    CHECK(after.processor == before.processor && after.storage == before.storage &&
          after.point_scale == before.point_scale && after.points == before.points &&
          after.frames == before.frames);
    c3d_free(first);
    c3d_free(again);
    c3d_free(other);
    c3d_free(NULL);
    c3d_close(f);

    c3d_open_options po = {sizeof(c3d_open_options), NULL, C3D_OPEN_PARAMS_ONLY};
    f = OPEN_MEM(bytes, size, &po);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_save_memory(f, NULL, &first, &n1, NULL), C3D_ERR_NO_DATA);
    CHECK_EQ_INT(c3d_set_frame_count(f, 3), C3D_ERR_NO_DATA);
    CHECK_EQ_INT(c3d_cut_frames(f, 0, 1), C3D_ERR_NO_DATA);
    char *dir = wt_make_temp_dir();
    if (dir) {
        char path[4096];
        snprintf(path, sizeof path, "%s/po.c3d", dir);
        CHECK_EQ_INT(c3d_save_path(f, path, NULL, NULL), C3D_ERR_NO_DATA);
        CHECK(!wt_exists(path));
        wt_remove_dir(dir);
        free(dir);
    }
    c3d_close(f);
    free(bytes);
}

/* ---- driver ---------------------------------------------------------------- */

typedef void (*edit_fn)(test_ctx *, const base *);

static void run_edits(test_ctx *t, base *bases, size_t nb, edit_fn fn)
{
    for (size_t i = 0; i < nb; i++)
        if (bases[i].bytes) fn(t, &bases[i]);
}

static size_t make_bases(base *b)
{
    size_t n = 0;
    static const int kinds[2][2] = {{C3DGEN_DEC, C3DGEN_INT}, {C3DGEN_INTEL, C3DGEN_FLOAT}};
    static const char *const names[2] = {"wg dec int", "wg intel float"};
    for (int k = 0; k < 2; k++) {
        memset(&b[n], 0, sizeof b[n]);
        b[n].name = names[k];
        b[n].bytes = wg_build(kinds[k][0], kinds[k][1], &b[n].size);
        b[n].is_wg = 1;
        b[n].int_param = "WTEST:I16";
        b[n].str_param = "WTEST:STRS";
        b[n].group_rm = "WTEST";
        b[n].param_rm = "WTEST:BYTES";
        b[n].lock_param = "WTEST:I16";
        b[n].unlock_param = "WTEST:LOCKED";
        b[n].desc_param = "WTEST:F23";
        n++;
    }
    if (wt_have_samples()) {
        char path[4096];
        wt_sample_path(path, sizeof path, "sample_08/EB015PI.c3d");
        memset(&b[n], 0, sizeof b[n]);
        b[n].name = "EB015PI.c3d";
        b[n].bytes = wt_read_file(path, &b[n].size);
        b[n].int_param = "SUBJECT:NUMBER";
        b[n].str_param = "SUBJECT:PROJECT";
        b[n].group_rm = "FPLOC";
        b[n].param_rm = "SUBJECT:TARGET_RADIUS";
        b[n].lock_param = "SUBJECT:NUMBER";
        b[n].unlock_param = "POINT:RATE";
        b[n].desc_param = "SUBJECT:WEIGHT";
        if (b[n].bytes) n++;
        wt_sample_path(path, sizeof path, "sample_34/Basketball.c3d"); /* TRIAL fields */
        memset(&b[n], 0, sizeof b[n]);
        b[n].name = "Basketball.c3d";
        b[n].bytes = wt_read_file(path, &b[n].size);
        if (b[n].bytes) n++;
        wt_sample_path(path, sizeof path, "sample_10/TYPE-2.C3D");
        memset(&b[n], 0, sizeof b[n]);
        b[n].name = "TYPE-2.C3D";
        b[n].bytes = wt_read_file(path, &b[n].size);
        if (b[n].bytes) n++;
    }
    return n;
}

#define EDIT_TEST(fn)                                                                              \
    static void test_##fn(test_ctx *t)                                                             \
    {                                                                                              \
        base b[5];                                                                                 \
        size_t n = make_bases(b);                                                                  \
        run_edits(t, b, n, fn);                                                                    \
        for (size_t i = 0; i < n; i++) free(b[i].bytes);                                           \
    }

EDIT_TEST(edit_set_param)
EDIT_TEST(edit_managed)
EDIT_TEST(edit_groups)
EDIT_TEST(edit_locks)
EDIT_TEST(edit_labels)
EDIT_TEST(edit_points)
EDIT_TEST(edit_channels)
EDIT_TEST(edit_cut_frames)
EDIT_TEST(edit_data)
EDIT_TEST(edit_events)
EDIT_TEST(edit_grow_section)
EDIT_TEST(edit_rates)
EDIT_TEST(edit_then_convert)

int main(void)
{
    test_ctx t = TEST_INIT;
    if (!wt_have_samples())
        printf("note: samples not found at %s; edits run on generated files only\n", samples_dir());
    TEST_RUN(&t, test_edit_set_param);
    TEST_RUN(&t, test_edit_managed);
    TEST_RUN(&t, test_edit_groups);
    TEST_RUN(&t, test_edit_locks);
    TEST_RUN(&t, test_edit_labels);
    TEST_RUN(&t, test_edit_points);
    TEST_RUN(&t, test_edit_channels);
    TEST_RUN(&t, test_edit_cut_frames);
    TEST_RUN(&t, test_edit_data);
    TEST_RUN(&t, test_edit_events);
    TEST_RUN(&t, test_edit_grow_section);
    TEST_RUN(&t, test_edit_rates);
    TEST_RUN(&t, test_edit_then_convert);
    TEST_RUN(&t, test_header_words_kept);
    TEST_RUN(&t, test_save_keeps_handle);
    TEST_RUN(&t, test_int_scale_choice);
    TEST_RUN(&t, test_int_refusals_leave_target);
    return test_finish(&t);
}
