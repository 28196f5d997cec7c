/*
 * Gait events (c3d.h "Processing"): foot strikes and foot offs from the
 * force plates or from the foot markers (Zeni, Richards and Higginson,
 * "Two simple methods for determining gait events during treadmill and
 * overground walking using kinematic data", Gait & Posture 27 (2008)
 * 710-714).  A thin layer over the public API; docs/processing.md.
 */
#include "c3d_internal.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GAIT_DEFAULT_THRESHOLD    20.0 /* N */
#define GAIT_DEFAULT_MIN_DURATION 0.05 /* s */
#define ZENI_HALF_WINDOW          0.25 /* s: an extremum is one within +-0.25 s */

/* ---- markers by label -------------------------------------------------------- */

static const char *const left_heel[] = {"LHEE", "LHEEL", "LHL", "LCAL", "LEFTHEEL", NULL};
static const char *const right_heel[] = {"RHEE", "RHEEL", "RHL", "RCAL", "RIGHTHEEL", NULL};
static const char *const left_toe[] = {"LTOE", "LMT2", "LTOE2", "LMET", "LEFTTOE", NULL};
static const char *const right_toe[] = {"RTOE", "RMT2", "RTOE2", "RMET", "RIGHTTOE", NULL};
static const char *const sacrum[] = {"SACR", "SACRUM", "VSAC", "SAC", NULL};
static const char *const left_psis[] = {"LPSI", "LPSIS", NULL};
static const char *const right_psis[] = {"RPSI", "RPSIS", NULL};

/* label without its subject prefix (up to the last ':'), spaces, '_' and
 * '-', in upper case, compared with names. */
static bool label_matches(const char *label, const char *const *names)
{
    char key[64];
    size_t n = 0;
    const char *colon = strrchr(label, ':');
    for (const char *p = colon ? colon + 1 : label; *p && n + 1 < sizeof key; p++)
        if (*p != ' ' && *p != '_' && *p != '-') key[n++] = (char)toupper((unsigned char)*p);
    key[n] = '\0';
    for (size_t i = 0; names[i]; i++)
        if (strcmp(key, names[i]) == 0) return true;
    return false;
}

static long find_marker(const c3d_file *f, uint32_t points, const char *const *names)
{
    for (uint32_t p = 0; p < points; p++)
        if (label_matches(c3d_point_label(f, p), names)) return (long)p;
    return -1;
}

/* ---- the event list ------------------------------------------------------------ */

typedef struct event_list {
    const c3d_alloc *al;
    c3d_gait_event *v;
    size_t n, cap;
    bool failed;
} event_list;

static void push(event_list *l, int strike, int side, double frame, double rate, uint32_t plate)
{
    if (l->failed) return;
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 32;
        c3d_gait_event *v = c3d__realloc(l->al, l->v, cap * sizeof *v);
        if (!v) {
            l->failed = true;
            return;
        }
        l->v = v, l->cap = cap;
    }
    l->v[l->n++] = (c3d_gait_event){strike, side, frame, (frame - 1.0) / rate, plate};
}

static int by_frame(const void *a, const void *b)
{
    const c3d_gait_event *x = a, *y = b;
    return (x->frame > y->frame) - (x->frame < y->frame);
}

/* One foot on two plates at once gives two strikes (and two offs) within a
 * few samples: one event of the kind and foot within MERGE_S is kept, the
 * first strike and the last off.  The list is in time order. */
#define MERGE_S 0.1
static void merge_doubles(event_list *l, double rate)
{
    size_t kept = 0;
    for (size_t i = 0; i < l->n; i++) {
        c3d_gait_event e = l->v[i];
        c3d_gait_event *twin = NULL;
        for (size_t j = kept; j > 0 && e.frame - l->v[j - 1].frame <= MERGE_S * rate; j--)
            if (e.side != 0 && l->v[j - 1].strike == e.strike && l->v[j - 1].side == e.side) {
                twin = &l->v[j - 1];
                break;
            }
        if (twin == NULL)
            l->v[kept++] = e;
        else if (!e.strike)
            *twin = e; /* the last off */
    }
    l->n = kept;
}

/* ---- from forces ------------------------------------------------------------------- */

static double dist2(const double *a, const float *b)
{
    double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
    return dx * dx + dy * dy + dz * dz;
}

/* 'L' or 'R': the foot whose heel (else toe) marker is nearest cop in frame
 * index fr; 0 when neither is visible. */
static int foot_on(const c3d_file *f, const c3d_info *in, uint32_t fr, const double cop[3])
{
    const float *xyz = c3d_points(f);
    if (!xyz || fr >= in->frames || isnan(cop[0])) return 0;
    const char *const *sets[2][2] = {{left_heel, right_heel}, {left_toe, right_toe}};
    for (int s = 0; s < 2; s++) {
        double best[2] = {INFINITY, INFINITY};
        for (int side = 0; side < 2; side++) {
            long p = find_marker(f, in->points, sets[s][side]);
            if (p < 0) continue;
            const float *v = xyz + 3 * ((size_t)fr * in->points + (size_t)p);
            if (!isnan(v[0])) best[side] = dist2(cop, v);
        }
        if (isfinite(best[0]) || isfinite(best[1])) return best[0] <= best[1] ? 'L' : 'R';
    }
    return 0;
}

/* Sample position (fractional) where v crosses thr between k - 1 and k. */
static double crossing(const double *v, size_t k, double thr)
{
    double a = v[k - 1], b = v[k];
    return (double)(k - 1) + (a == b ? 1.0 : (thr - a) / (b - a));
}

/* Whether v stays on the same side of thr as v[k] for `hold` samples. */
static bool holds(const double *v, size_t n, size_t k, size_t hold, double thr, bool above)
{
    for (size_t i = k; i < n && i < k + hold; i++)
        if ((v[i] >= thr) != above) return false;
    return true;
}

static c3d_status plate_events(const c3d_file *f, const c3d_info *in, size_t plate, double thr,
                               size_t hold, c3d_force_sample *buf, double *normal, size_t n,
                               event_list *l, c3d_error *err)
{
    c3d_plate p;
    c3d_status st = c3d_plate_forces(f, plate, NULL, 0, n, buf, err);
    if (st != C3D_OK || c3d_plate_at(f, plate, &p, err) != C3D_OK) return st;
    for (size_t k = 0; k < n; k++) {
        const double *F = buf[k].force;
        normal[k] = fabs(F[0] * p.axes[2][0] + F[1] * p.axes[2][1] + F[2] * p.axes[2][2]);
    }
    double spf = (double)in->samples_per_frame;
    bool loaded = normal[0] >= thr; /* loaded from the start: no strike */
    int side = 0;
    for (size_t k = 1; k < n; k++) {
        bool above = normal[k] >= thr;
        if (above == loaded || !holds(normal, n, k, hold, thr, above)) continue;
        double frame = in->first_frame + crossing(normal, k, thr) / spf;
        if (above) { /* the foot on: the side from the CoP a little later */
            size_t mid = k + hold / 2 < n ? k + hold / 2 : n - 1;
            side = foot_on(f, in, (uint32_t)(mid / in->samples_per_frame), buf[mid].cop);
        }
        push(l, above, side, frame, in->point_rate, (uint32_t)plate + 1);
        loaded = above;
    }
    return C3D_OK;
}

static c3d_status from_forces(const c3d_file *f, const c3d_info *in, const c3d_gait_options *o,
                              event_list *l, c3d_error *err)
{
    size_t plates = c3d_plate_count(f), usable = 0;
    uint64_t samples = c3d_analog_samples(f);
    if (plates == 0)
        return c3d__fail(err, C3D_ERR_NOT_FOUND, "the file has no force plate", 0, NULL);
    c3d_status pst = c3d_prepare(f, C3D_DERIVED_ANALOG_PHYSICAL, err);
    if (pst != C3D_OK) return pst;
    if (samples < 2 || !c3d_analog_physical(f) || in->samples_per_frame == 0)
        return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no analog samples", 0, NULL);
    if (samples > SIZE_MAX / sizeof(c3d_force_sample))
        return c3d__fail(err, C3D_ERR_TOO_LARGE, "too many analog samples", 0, NULL);
    size_t n = (size_t)samples;
    double thr = o->threshold > 0 ? o->threshold : GAIT_DEFAULT_THRESHOLD;
    double dur = o->min_duration > 0 ? o->min_duration : GAIT_DEFAULT_MIN_DURATION;
    size_t hold = (size_t)ceil(dur * in->analog_rate);
    if (hold < 1) hold = 1;
    c3d_force_sample *buf = c3d__malloc(&f->al, n * sizeof *buf);
    double *normal = c3d__malloc(&f->al, n * sizeof *normal);
    c3d_status st =
        (buf && normal) ? C3D_OK : c3d__fail(err, C3D_ERR_NOMEM, "out of memory", 0, NULL);
    for (size_t i = 0; st == C3D_OK && i < plates; i++) {
        c3d_plate p;
        if (c3d_plate_at(f, i, &p, NULL) != C3D_OK) continue; /* an unusable plate: the others */
        usable++;
        st = plate_events(f, in, i, thr, hold, buf, normal, n, l, err);
    }
    c3d__free(&f->al, buf);
    c3d__free(&f->al, normal);
    if (st == C3D_OK && usable == 0)
        return c3d__fail(err, C3D_ERR_NOT_FOUND, "no force plate can be modelled", 0,
                         "FORCE_PLATFORM:TYPE");
    return st;
}

/* ---- from markers (Zeni et al. 2008) --------------------------------------------------- */

typedef struct pelvis {
    long sacr, lpsi, rpsi;
} pelvis;

static bool sacrum_at(const c3d_file *f, const c3d_info *in, const pelvis *pv, uint32_t fr,
                      double out[3])
{
    const float *xyz = c3d_points(f);
    const float *a = xyz + 3 * ((size_t)fr * in->points);
    if (pv->sacr >= 0) {
        const float *s = a + 3 * (size_t)pv->sacr;
        if (isnan(s[0])) return false;
        for (int k = 0; k < 3; k++) out[k] = s[k];
        return true;
    }
    const float *l = a + 3 * (size_t)pv->lpsi, *r = a + 3 * (size_t)pv->rpsi;
    if (isnan(l[0]) || isnan(r[0])) return false;
    for (int k = 0; k < 3; k++) out[k] = 0.5 * ((double)l[k] + r[k]);
    return true;
}

/* The walking direction: the sacrum's displacement from its first to its
 * last valid frame, as a unit vector; false when it does not move. */
static bool walking_direction(const c3d_file *f, const c3d_info *in, const pelvis *pv, double d[3])
{
    double a[3], b[3];
    uint32_t i = 0, j = in->frames;
    while (i < in->frames && !sacrum_at(f, in, pv, i, a)) i++;
    while (j > i + 1 && !sacrum_at(f, in, pv, j - 1, b)) j--;
    if (j <= i + 1) return false;
    double len = 0;
    for (int k = 0; k < 3; k++) d[k] = b[k] - a[k], len += d[k] * d[k];
    if (!(len > 0)) return false;
    for (int k = 0; k < 3; k++) d[k] /= sqrt(len);
    return true;
}

/* Extrema of (marker - sacrum) . d: the maxima (want_max) or minima, each
 * the extreme of the valid frames within +-w. */
static void extrema(const c3d_file *f, const c3d_info *in, const pelvis *pv, long marker,
                    const double d[3], bool want_max, int side, double *s, event_list *l)
{
    const float *xyz = c3d_points(f);
    uint32_t w = (uint32_t)lround(ZENI_HALF_WINDOW * in->point_rate);
    if (w < 1) w = 1;
    for (uint32_t fr = 0; fr < in->frames; fr++) {
        double sc[3];
        const float *m = xyz + 3 * ((size_t)fr * in->points + (size_t)marker);
        s[fr] = NAN;
        if (!isnan(m[0]) && sacrum_at(f, in, pv, fr, sc))
            s[fr] = ((m[0] - sc[0]) * d[0] + (m[1] - sc[1]) * d[1] + (m[2] - sc[2]) * d[2]) *
                    (want_max ? 1.0 : -1.0);
    }
    for (uint32_t fr = w; fr + w < in->frames; fr++) {
        if (isnan(s[fr])) continue;
        bool best = true;
        for (uint32_t j = fr - w; j <= fr + w && best; j++) {
            if (j == fr || isnan(s[j])) continue; /* invalid frames have no say */
            if (j < fr ? s[j] >= s[fr] : s[j] > s[fr]) best = false;
        }
        if (best) push(l, want_max, side, (double)(in->first_frame + fr), in->point_rate, 0);
    }
}

static c3d_status from_markers(const c3d_file *f, const c3d_info *in, event_list *l, c3d_error *err)
{
    if (!c3d_points(f) || in->frames == 0)
        return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no point data", 0, NULL);
    pelvis pv = {find_marker(f, in->points, sacrum), find_marker(f, in->points, left_psis),
                 find_marker(f, in->points, right_psis)};
    if (pv.sacr < 0 && (pv.lpsi < 0 || pv.rpsi < 0))
        return c3d__fail(err, C3D_ERR_NOT_FOUND, "no sacrum marker (SACR, or LPSI and RPSI)", 0,
                         "POINT:LABELS");
    long feet[2][2] = {
        {find_marker(f, in->points, left_heel), find_marker(f, in->points, left_toe)},
        {find_marker(f, in->points, right_heel), find_marker(f, in->points, right_toe)}};
    if ((feet[0][0] < 0 || feet[0][1] < 0) && (feet[1][0] < 0 || feet[1][1] < 0))
        return c3d__fail(err, C3D_ERR_NOT_FOUND, "no heel and toe markers (LHEE/LTOE or RHEE/RTOE)",
                         0, "POINT:LABELS");
    double d[3];
    if (!walking_direction(f, in, &pv, d))
        return c3d__fail(err, C3D_ERR_NOT_FOUND, "the sacrum does not move: no walking direction",
                         0, NULL);
    double *s = c3d__malloc(&f->al, (size_t)in->frames * sizeof *s);
    if (!s) return c3d__fail(err, C3D_ERR_NOMEM, "out of memory", 0, NULL);
    for (int side = 0; side < 2; side++) {
        if (feet[side][0] < 0 || feet[side][1] < 0) continue;
        int name = side ? 'R' : 'L';
        extrema(f, in, &pv, feet[side][0], d, true, name, s, l);  /* heel forward-most: strike */
        extrema(f, in, &pv, feet[side][1], d, false, name, s, l); /* toe backward-most: off   */
    }
    c3d__free(&f->al, s);
    return C3D_OK;
}

c3d_status c3d_detect_gait_events(const c3d_file *f, const c3d_gait_options *o, c3d_gait_event *out,
                                  size_t cap, size_t *count, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !o || !count || (!out && cap))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file, options or count", 0, NULL);
    *count = 0;
    c3d_info in;
    c3d_file_info(f, &in);
    if (!(in.point_rate > 0))
        return c3d__fail(err, C3D_ERR_BAD_PARAMETERS, "no point rate", 0, "POINT:RATE");
    event_list l = {&f->al, NULL, 0, 0, false};
    c3d_status st = o->source == C3D_GAIT_MARKERS ? from_markers(f, &in, &l, err)
                    : o->source == C3D_GAIT_FORCES
                        ? from_forces(f, &in, o, &l, err)
                        : c3d__fail(err, C3D_ERR_INVALID_ARG, "unknown event source", 0, NULL);
    if (st == C3D_OK && l.failed) st = c3d__fail(err, C3D_ERR_NOMEM, "out of memory", 0, NULL);
    if (st == C3D_OK) {
        qsort(l.v, l.n, sizeof *l.v, by_frame);
        if (o->source == C3D_GAIT_FORCES) merge_doubles(&l, in.point_rate);
        for (size_t i = 0; i < l.n && i < cap; i++) out[i] = l.v[i];
        *count = l.n;
    }
    c3d__free(&f->al, l.v);
    return st;
}
