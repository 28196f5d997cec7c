/*
 * Walk every accessor of an open handle and check what c3d.h promises.
 * Sizes are bounded by what the handle holds (which the library bounds by
 * the input), so the walks stay quick on fuzzer-sized inputs.
 */
#include "fuzz_check.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* Per-parameter element walk limit: every element of small parameters, the
 * first ones of big arrays (the getters are O(1) each). */
#define FZ_MAX_ELEMENTS  4096u
#define FZ_MAX_PLATES    8u
#define FZ_FORCE_SAMPLES 16u
/* Label lookups are linear: check the first ones and the last. */
#define FZ_MAX_LOOKUPS 64u

static char fz_context[512];

void fz_set_context(const char *what)
{
    snprintf(fz_context, sizeof fz_context, "%s", what ? what : "");
}

void fz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: broken promise: %s%s%s\n", file, line, what,
            fz_context[0] ? " -- in " : "", fz_context);
    fflush(stderr);
    if (getenv("FZ_KEEP_GOING") == NULL) abort();
}

static size_t bounded_strlen(const char *s, size_t cap)
{
    size_t n = 0;
    while (n < cap && s[n] != '\0') n++;
    return n;
}

/* A lookup key the API can find back: non-empty, no ':' (the separator). */
static int usable_name(const char *s)
{
    return s[0] != '\0' && strchr(s, ':') == NULL;
}

void fz_check_failed_open(c3d_status st, const c3d_file *f, const c3d_error *err)
{
    FZ_ASSERT(st > C3D_OK && st < C3D_STATUS_COUNT);
    FZ_ASSERT(f == NULL);
    FZ_ASSERT(err->code == st);
    FZ_ASSERT(err->message != NULL);
    FZ_ASSERT(bounded_strlen(err->param, sizeof err->param) < sizeof err->param);
    FZ_ASSERT(c3d_strerror(st) != NULL);
}

/* ---- parameters ------------------------------------------------------------ */

static void walk_numbers(const c3d_param *p, size_t n)
{
    size_t lim = n < FZ_MAX_ELEMENTS ? n : FZ_MAX_ELEMENTS;
    double *all = malloc((lim ? lim : 1) * sizeof *all);
    FZ_ASSERT(all != NULL);
    FZ_ASSERT(c3d_param_doubles(p, all, lim) == C3D_OK);
    for (size_t i = 0; i < lim; i++) {
        double d;
        int32_t si;
        uint32_t u;
        FZ_ASSERT(c3d_param_double(p, i, &d) == C3D_OK);
        FZ_ASSERT(memcmp(&d, &all[i], sizeof d) == 0 || (isnan(d) && isnan(all[i])));
        c3d_status st = c3d_param_int(p, i, &si);
        FZ_ASSERT(st == C3D_OK || st == C3D_ERR_RANGE);
        st = c3d_param_uint(p, i, &u);
        FZ_ASSERT(st == C3D_OK || st == C3D_ERR_RANGE);
        FZ_ASSERT(c3d_param_string(p, i) == NULL);
    }
    free(all);
    double d;
    FZ_ASSERT(c3d_param_double(p, n, &d) == C3D_ERR_RANGE);
}

static void walk_strings(const c3d_param *p, size_t n)
{
    size_t width = c3d_param_ndims(p) >= 1 ? (size_t)c3d_param_dim(p, 0) : c3d_param_data_size(p);
    size_t lim = n < FZ_MAX_ELEMENTS ? n : FZ_MAX_ELEMENTS;
    for (size_t i = 0; i < lim; i++) {
        const char *s = c3d_param_string(p, i);
        FZ_ASSERT(s != NULL);
        FZ_ASSERT(strlen(s) <= width);
    }
    FZ_ASSERT(c3d_param_string(p, n) == NULL);
    double d;
    FZ_ASSERT(c3d_param_double(p, 0, &d) == C3D_ERR_TYPE);
    FZ_ASSERT(c3d_param_doubles(p, &d, 1) == C3D_ERR_TYPE);
}

static void walk_param(const c3d_file *f, const c3d_param *p)
{
    const char *name = c3d_param_name(p), *group = c3d_param_group_name(p);
    FZ_ASSERT(name != NULL && group != NULL && c3d_param_description(p) != NULL);
    int gid = c3d_param_group_id(p);
    FZ_ASSERT(gid >= 1 && gid <= 127);
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);
    FZ_ASSERT(c3d_param_offset(p) < info.file_size || info.file_size == 0);
    c3d_type type = c3d_param_type(p);
    FZ_ASSERT(type == C3D_TYPE_CHAR || type == C3D_TYPE_BYTE || type == C3D_TYPE_INT16 ||
              type == C3D_TYPE_FLOAT);
    int nd = c3d_param_ndims(p);
    FZ_ASSERT(nd >= 0 && nd <= C3D_MAX_DIMS);
    size_t product = 1, tail = 1;
    for (int i = 0; i < nd; i++) {
        int d = c3d_param_dim(p, i);
        FZ_ASSERT(d >= 0 && d <= 255);
        product *= (size_t)d;
        if (i > 0) tail *= (size_t)d;
    }
    FZ_ASSERT(c3d_param_dim(p, -1) == 0 && c3d_param_dim(p, nd) == 0);
    size_t width = type == C3D_TYPE_CHAR ? 1 : (size_t)type;
    FZ_ASSERT(c3d_param_data_size(p) == width * product);
    size_t n = c3d_param_elements(p);
    if (type == C3D_TYPE_CHAR) /* no strings of length 0 in 2+ dims */
        FZ_ASSERT(n == (nd <= 1 ? 1 : nd >= 3 && c3d_param_dim(p, 0) == 0 ? 0 : tail));
    else
        FZ_ASSERT(n == product);
    if (c3d_param_data_size(p) > 0) {
        const uint8_t *bytes = c3d_param_data(p);
        FZ_ASSERT(bytes != NULL);
        volatile uint8_t last = bytes[c3d_param_data_size(p) - 1]; /* ASan: in bounds */
        (void)last;
    }
    if (type == C3D_TYPE_CHAR)
        walk_strings(p, n);
    else
        walk_numbers(p, n);
    if (group[0] != '\0' && usable_name(group) && usable_name(name)) {
        char key[600];
        snprintf(key, sizeof key, "%s:%s", group, name);
        const c3d_param *q = c3d_find_param(f, key);
        FZ_ASSERT(q != NULL);
        FZ_ASSERT(strcasecmp(c3d_param_name(q), name) == 0);
    }
}

void fz_walk_params(const c3d_file *f)
{
    FZ_ASSERT(f != NULL);
    const c3d_header *h = c3d_file_header(f);
    FZ_ASSERT(h != NULL && h->raw[1] == 0x50 && h->key == 0x50);
    FZ_ASSERT(h->event_count >= -32768);
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);
    FZ_ASSERT(info.processor == C3D_PROC_INTEL || info.processor == C3D_PROC_DEC ||
              info.processor == C3D_PROC_MIPS);
    FZ_ASSERT(info.storage == C3D_STORAGE_INT || info.storage == C3D_STORAGE_FLOAT);
    FZ_ASSERT(info.frames <= info.frames_declared);

    size_t ng = c3d_group_count(f), np = c3d_param_count(f), nr = c3d_record_count(f);
    FZ_ASSERT(nr == ng + np);
    for (size_t i = 0; i < ng; i++) {
        const c3d_group *g = c3d_group_at(f, i);
        FZ_ASSERT(g != NULL);
        const char *name = c3d_group_name(g);
        FZ_ASSERT(name != NULL && c3d_group_description(g) != NULL);
        FZ_ASSERT(c3d_group_id(g) >= 1 && c3d_group_id(g) <= 127);
        FZ_ASSERT(c3d_group_offset(g) < info.file_size || info.file_size == 0);
        if (usable_name(name)) {
            const c3d_group *q = c3d_find_group(f, name);
            FZ_ASSERT(q != NULL && strcasecmp(c3d_group_name(q), name) == 0);
        }
    }
    FZ_ASSERT(c3d_group_at(f, ng) == NULL);
    for (size_t i = 0; i < np; i++) {
        const c3d_param *p = c3d_param_at(f, i);
        FZ_ASSERT(p != NULL);
        walk_param(f, p);
    }
    FZ_ASSERT(c3d_param_at(f, np) == NULL);

    /* records: the merge of both lists, each in its own order */
    size_t gi = 0, pi = 0;
    for (size_t i = 0; i < nr; i++) {
        const c3d_group *g = NULL;
        const c3d_param *p = NULL;
        FZ_ASSERT(c3d_record_at(f, i, &g, &p) == C3D_OK);
        FZ_ASSERT((g == NULL) != (p == NULL));
        if (g != NULL)
            FZ_ASSERT(gi < ng && g == c3d_group_at(f, gi++));
        else
            FZ_ASSERT(pi < np && p == c3d_param_at(f, pi++));
    }
    const c3d_group *g;
    const c3d_param *p;
    FZ_ASSERT(c3d_record_at(f, nr, &g, &p) == C3D_ERR_RANGE);
}

/* ---- labels, events, diagnostics --------------------------------------------- */

static void walk_labels(const c3d_file *f, const c3d_info *info)
{
    FZ_ASSERT(c3d_kind_units(f, C3D_KIND_MARKER) != NULL);
    for (size_t i = 0; i < info->points; i++) {
        const char *l = c3d_point_label(f, i);
        FZ_ASSERT(l != NULL && c3d_point_description(f, i) != NULL);
        if (l[0] != '\0' && (i < FZ_MAX_LOOKUPS || i + 1 == info->points))
            FZ_ASSERT(c3d_point_index(f, l) >= 0);
    }
    FZ_ASSERT(c3d_point_label(f, info->points) == NULL);
    for (size_t i = 0; i < info->analog_channels; i++) {
        const char *l = c3d_analog_label(f, i);
        FZ_ASSERT(l != NULL && c3d_analog_description(f, i) != NULL);
        FZ_ASSERT(c3d_analog_unit(f, i) != NULL);
        if (l[0] != '\0' && (i < FZ_MAX_LOOKUPS || i + 1 == info->analog_channels))
            FZ_ASSERT(c3d_analog_index(f, l) >= 0);
        c3d_channel_scaling sc;
        FZ_ASSERT(c3d_analog_scaling(f, i, &sc) == C3D_OK);
        c3d_channel_scaling cs;
        FZ_ASSERT(c3d_analog_scaling(f, i, &cs) == C3D_OK);
        FZ_ASSERT(cs.label != NULL && cs.unit != NULL);
    }
    FZ_ASSERT(c3d_analog_label(f, info->analog_channels) == NULL);
    c3d_channel_scaling sc;
    FZ_ASSERT(c3d_analog_scaling(f, info->analog_channels, &sc) != C3D_OK);
}

static void walk_events(const c3d_file *f, const c3d_info *info)
{
    size_t n = c3d_event_count(f);
    FZ_ASSERT(n == info->events);
    for (size_t i = 0; i < n; i++) {
        c3d_event e;
        FZ_ASSERT(c3d_event_at(f, i, &e) == C3D_OK);
        FZ_ASSERT(e.label != NULL && e.context != NULL && e.description != NULL &&
                  e.subject != NULL);
        FZ_ASSERT(e.source == C3D_EVENT_HEADER || e.source == C3D_EVENT_PARAMETER);
        if (e.source == C3D_EVENT_HEADER) FZ_ASSERT(strlen(e.label) <= 4);
    }
    c3d_event e;
    FZ_ASSERT(c3d_event_at(f, n, &e) == C3D_ERR_RANGE);
}

static void walk_diagnostics(const c3d_file *f, const c3d_info *info)
{
    size_t n = c3d_diagnostic_count(f);
    for (size_t i = 0; i < n; i++) {
        c3d_diagnostic d;
        FZ_ASSERT(c3d_diagnostic_at(f, i, &d) == C3D_OK);
        FZ_ASSERT(d.message != NULL && strchr(d.message, '\n') == NULL);
        FZ_ASSERT(c3d_diagnostic_name(d.code) != NULL);
        FZ_ASSERT(d.code >= C3D_DIAG_HEADER_MISMATCH && d.code <= C3D_DIAG_DUPLICATE);
        /* a data section that starts beyond the end is reported where it
         * would start */
        FZ_ASSERT(d.offset <= info->file_size || d.code == C3D_DIAG_TRUNCATED_DATA);
    }
    c3d_diagnostic d;
    FZ_ASSERT(c3d_diagnostic_at(f, n, &d) != C3D_OK);
}

/* ---- data arrays and copy-out ------------------------------------------------- */

static int same_float(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b));
}

static int same_double(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0 || (isnan(a) && isnan(b));
}

static void walk_points(const c3d_file *f, const c3d_info *info)
{
    size_t n = (size_t)info->frames * info->points;
    const float *xyz = c3d_points(f), *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
    const uint8_t *cam = c3d_cameras(f);
    if (n == 0) {
        float dummy;
        FZ_ASSERT(c3d_copy_points(f, 0, 0, NULL, 0, &dummy, &dummy) == C3D_OK);
        return;
    }
    FZ_ASSERT(xyz != NULL && res != NULL && w4 != NULL && cam != NULL);
    for (size_t k = 0; k < n; k++) {
        /* invalid: NaN coordinates, or NaN or infinite ones kept as stored */
        if (res[k] == -1.0f)
            FZ_ASSERT(
                !(isfinite(xyz[3 * k]) && isfinite(xyz[3 * k + 1]) && isfinite(xyz[3 * k + 2])) &&
                cam[k] == 0);
        FZ_ASSERT(cam[k] < 0x80);
        volatile float last = w4[k];
        (void)last;
    }
    float *cx = malloc(n * 3 * sizeof *cx), *cr = malloc(n * sizeof *cr);
    FZ_ASSERT(cx != NULL && cr != NULL);
    FZ_ASSERT(c3d_copy_points(f, 0, info->frames, NULL, 0, cx, cr) == C3D_OK);
    FZ_ASSERT(memcmp(cx, xyz, n * 3 * sizeof *cx) == 0);
    FZ_ASSERT(memcmp(cr, res, n * sizeof *cr) == 0);
    free(cx);
    free(cr);
    /* a subset in reverse order, one frame from the end */
    uint32_t sel[3];
    size_t ns = info->points < 3 ? info->points : 3;
    for (size_t i = 0; i < ns; i++) sel[i] = info->points - 1 - (uint32_t)i;
    float sx[9], sr[3];
    uint32_t fr = info->frames - 1;
    FZ_ASSERT(c3d_copy_points(f, fr, 1, sel, ns, sx, sr) == C3D_OK);
    for (size_t i = 0; i < ns; i++) {
        size_t k = (size_t)fr * info->points + sel[i];
        FZ_ASSERT(same_float(sx[3 * i], xyz[3 * k]) && same_float(sx[3 * i + 2], xyz[3 * k + 2]));
        FZ_ASSERT(same_float(sr[i], res[k]));
    }
    FZ_ASSERT(c3d_copy_points(f, info->frames, 1, NULL, 0, sx, NULL) == C3D_ERR_RANGE);
    uint32_t bad = info->points;
    FZ_ASSERT(c3d_copy_points(f, 0, 1, &bad, 1, sx, NULL) == C3D_ERR_RANGE);
}

static void walk_analog(const c3d_file *f, const c3d_info *info)
{
    uint64_t samples = c3d_analog_samples(f);
    FZ_ASSERT(samples == (uint64_t)info->frames * info->samples_per_frame);
    size_t a = info->analog_channels, n = (size_t)samples * a;
    const float *raw = c3d_analog_raw(f);
    const double *phys = c3d_analog_physical(f);
    if (n == 0) return;
    FZ_ASSERT(raw != NULL && phys != NULL);
    for (size_t c = 0; c < a; c++) {
        c3d_channel_scaling sc;
        FZ_ASSERT(c3d_analog_scaling(f, c, &sc) == C3D_OK);
        for (size_t s = 0; s < samples; s++) {
            double want = (((double)raw[s * a + c] - sc.offset) * sc.scale) * sc.gen_scale;
            FZ_ASSERT(same_double(phys[s * a + c], want));
        }
    }
    float *cr = malloc(n * sizeof *cr), *cf = malloc(n * sizeof *cf);
    double *cp = malloc(n * sizeof *cp);
    FZ_ASSERT(cr != NULL && cf != NULL && cp != NULL);
    FZ_ASSERT(c3d_copy_analog_raw(f, 0, samples, NULL, 0, cr) == C3D_OK);
    FZ_ASSERT(memcmp(cr, raw, n * sizeof *cr) == 0);
    FZ_ASSERT(c3d_copy_analog_physical(f, 0, samples, NULL, 0, cp) == C3D_OK);
    for (size_t k = 0; k < n; k++) FZ_ASSERT(same_double(cp[k], phys[k]));
    FZ_ASSERT(c3d_copy_analog_physical_f32(f, 0, samples, NULL, 0, cf) == C3D_OK);
    for (size_t k = 0; k < n; k++)
        if (fabs(phys[k]) <= FLT_MAX) FZ_ASSERT(same_float(cf[k], (float)phys[k]));
    free(cr);
    free(cf);
    free(cp);
    uint32_t last = (uint32_t)(a - 1);
    float r1;
    double p1;
    FZ_ASSERT(c3d_copy_analog_raw(f, samples - 1, 1, &last, 1, &r1) == C3D_OK);
    FZ_ASSERT(same_float(r1, raw[n - 1]));
    FZ_ASSERT(c3d_copy_analog_physical(f, samples - 1, 1, &last, 1, &p1) == C3D_OK);
    FZ_ASSERT(same_double(p1, phys[n - 1]));
    FZ_ASSERT(c3d_copy_analog_raw(f, samples, 1, NULL, 0, &r1) == C3D_ERR_RANGE);
    uint32_t bad = (uint32_t)a;
    FZ_ASSERT(c3d_copy_analog_raw(f, 0, 1, &bad, 1, &r1) == C3D_ERR_RANGE);
}

/* ---- audit, integer plan, force plates ------------------------------------------ */

static void walk_audit(const c3d_file *f, const c3d_info *info)
{
    c3d_finding *fi = NULL;
    size_t n = 0;
    c3d_status st = c3d_audit(f, &fi, &n);
    FZ_ASSERT(st == C3D_OK);
    for (size_t i = 0; i < n; i++) {
        FZ_ASSERT(fi[i].code >= C3D_AUDIT_PRESCALED && fi[i].code < C3D_AUDIT_CODE_COUNT);
        FZ_ASSERT(c3d_audit_name(fi[i].code) != NULL);
        FZ_ASSERT(fi[i].channel >= -1 && fi[i].channel < (long)info->analog_channels);
        FZ_ASSERT(bounded_strlen(fi[i].message, sizeof fi[i].message) < sizeof fi[i].message);
        FZ_ASSERT(fi[i].nvalues <= C3D_AUDIT_MAX_VALUES);
        for (size_t k = 0; k < fi[i].nvalues; k++) FZ_ASSERT(fi[i].value_names[k] != NULL);
    }
    c3d_free(fi);

    if (info->analog_channels > 0) {
        c3d_int_analog *plan = malloc(info->analog_channels * sizeof *plan);
        FZ_ASSERT(plan != NULL);
        st = c3d_plan_int_analog(f, plan);
        FZ_ASSERT(st >= C3D_OK && st < C3D_STATUS_COUNT);
        free(plan);
    }
}

#ifdef FZ_HAVE_PLATES
static void walk_plates(const c3d_file *f, const c3d_info *info)
{
    size_t n = c3d_plate_count(f);
    for (size_t i = 0; i < n && i < FZ_MAX_PLATES; i++) {
        c3d_plate pl;
        c3d_error err;
        memset(&err, 0, sizeof err);
        c3d_status st = c3d_plate_at(f, i, &pl, &err);
        if (st != C3D_OK) {
            FZ_ASSERT(st < C3D_STATUS_COUNT && err.code == st && err.message != NULL);
            continue;
        }
        FZ_ASSERT(pl.nchannels <= C3D_PLATE_MAX_CHANNELS);
        for (uint32_t k = 0; k < pl.nchannels; k++)
            FZ_ASSERT(pl.channels[k] < info->analog_channels);
        FZ_ASSERT(pl.cal_size <= C3D_PLATE_MAX_CHANNELS);
        uint64_t samples = c3d_analog_samples(f);
        uint64_t ns = samples < FZ_FORCE_SAMPLES ? samples : FZ_FORCE_SAMPLES;
        c3d_force_sample out[FZ_FORCE_SAMPLES];
        c3d_force_options o = {sizeof(c3d_force_options), 0, 0};
        st = c3d_plate_forces(f, i, &o, 0, ns, out, &err);
        FZ_ASSERT(st < C3D_STATUS_COUNT);
        if (st != C3D_OK) FZ_ASSERT(err.code == st && err.message != NULL);
        o.flags = C3D_FORCES_SI | C3D_FORCES_POINT_RATE | C3D_FORCES_NO_BASELINE;
        uint64_t nf = info->frames < FZ_FORCE_SAMPLES ? info->frames : FZ_FORCE_SAMPLES;
        st = c3d_plate_forces(f, i, &o, 0, nf, out, &err);
        FZ_ASSERT(st < C3D_STATUS_COUNT);
    }
    c3d_plate pl;
    FZ_ASSERT(c3d_plate_at(f, n, &pl, NULL) != C3D_OK);
}
#endif

void fz_walk_all(const c3d_file *f)
{
    fz_walk_params(f);
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);
    walk_labels(f, &info);
    walk_events(f, &info);
    walk_diagnostics(f, &info);
    walk_points(f, &info);
    walk_analog(f, &info);
    walk_audit(f, &info);
#ifdef FZ_HAVE_PLATES
    walk_plates(f, &info);
#endif
}

void fz_same_data(const c3d_file *a, const c3d_file *b)
{
    c3d_info ia, ib;
    FZ_ASSERT(c3d_file_info(a, &ia) == C3D_OK && c3d_file_info(b, &ib) == C3D_OK);
    FZ_ASSERT(ia.points == ib.points && ia.analog_channels == ib.analog_channels);
    FZ_ASSERT(ia.frames == ib.frames && ia.samples_per_frame == ib.samples_per_frame);
    FZ_ASSERT(ia.first_frame == ib.first_frame);
    size_t n = (size_t)ia.frames * ia.points * 3;
    const float *pa = c3d_points(a), *pb = c3d_points(b);
    FZ_ASSERT((pa == NULL) == (pb == NULL));
    for (size_t k = 0; pa != NULL && k < n; k++) FZ_ASSERT(same_float(pa[k], pb[k]));
    size_t m = (size_t)c3d_analog_samples(a) * ia.analog_channels;
    const float *ra = c3d_analog_raw(a), *rb = c3d_analog_raw(b);
    FZ_ASSERT((ra == NULL) == (rb == NULL));
    for (size_t k = 0; ra != NULL && k < m; k++) FZ_ASSERT(same_float(ra[k], rb[k]));
}

void fz_check_strict(const uint8_t *data, size_t size, unsigned flags, const c3d_file *lenient)
{
    c3d_open_options o = {sizeof(c3d_open_options), NULL, flags | C3D_OPEN_STRICT};
    c3d_file *s = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&s, data, size, &o, &err);
    if (c3d_diagnostic_count(lenient) == 0) {
        FZ_ASSERT(st == C3D_OK);
        c3d_close(s);
        return;
    }
    fz_check_failed_open(st, s, &err);
    c3d_diagnostic d;
    FZ_ASSERT(c3d_diagnostic_at(lenient, 0, &d) == C3D_OK);
    FZ_ASSERT(err.offset == d.offset);
}

/* ---- memory-backed callbacks ------------------------------------------------------ */

static int mem_fails(fz_mem_io *m)
{
    m->calls++;
    if (m->fail_at != 0 && m->calls == m->fail_at) {
        m->failed = 1;
        return 1;
    }
    return 0;
}

static int64_t mem_read(void *ctx, void *buf, size_t n)
{
    fz_mem_io *m = ctx;
    if (mem_fails(m)) return -1;
    size_t left = m->pos < m->size ? m->size - m->pos : 0;
    if (n > left) n = left;
    if (n > m->chunk) n = m->chunk;
    if (n > 0) memcpy(buf, m->data + m->pos, n);
    m->pos += n;
    return (int64_t)n;
}

static int mem_seek(void *ctx, uint64_t offset)
{
    fz_mem_io *m = ctx;
    if (mem_fails(m) || offset > m->size) return -1;
    m->pos = (size_t)offset;
    return 0;
}

static int64_t mem_size(void *ctx)
{
    fz_mem_io *m = ctx;
    return (int64_t)m->size;
}

c3d_io fz_mem_io_init(fz_mem_io *m, const uint8_t *data, size_t size, size_t chunk)
{
    memset(m, 0, sizeof *m);
    m->data = data;
    m->size = size;
    m->chunk = chunk ? chunk : 1;
    c3d_io io = {mem_read, mem_seek, mem_size, m};
    return io;
}
