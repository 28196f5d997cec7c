/*
 * Gap filling of one point (c3d.h "Processing"): a gap is a run of invalid
 * frames with valid frames on both sides; it is filled when it is at most
 * max_gap frames long and the method has a source for every frame of it:
 *   spline   a natural cubic spline through up to SPLINE_SIDE valid frames
 *            on each side (the contiguous runs next to the gap);
 *   pattern  the donor's motion plus the offset between the two points,
 *            interpolated linearly from one end of the gap to the other;
 *   rigid    the rigid motion of at least three markers of the segment
 *            visible in the frame, fitted (least squares, Horn's quaternion
 *            form of the Kabsch problem) on the nearest frames before and
 *            after the gap where they and the point are all visible, the two
 *            estimates blended linearly across the gap.
 * Only the gap frames are written (residual 0, camera mask 0: computed);
 * valid frames are never touched.  A thin layer over the public API.
 */
#include "c3d_internal.h"

#include <math.h>
#include <string.h>

#define FILL_DEFAULT_MAX_GAP 10
#define SPLINE_SIDE          10

typedef struct track {
    const float *xyz; /* c3d_points: [frames][points][3] */
    uint32_t frames, points;
} track;

static const float *at(const track *t, uint32_t frame, uint32_t point)
{
    return t->xyz + 3 * ((size_t)frame * t->points + point);
}

static bool valid(const track *t, uint32_t frame, uint32_t point)
{
    const float *v = at(t, frame, point);
    return !isnan(v[0]) && !isnan(v[1]) && !isnan(v[2]);
}

/* ---- spline ------------------------------------------------------------------------ */

/* Natural cubic spline through (x[i], y[i]), i < n (x increasing), at u. */
static double spline_at(const double *x, const double *y, const double *m, size_t n, double u)
{
    size_t k = 0;
    while (k + 2 < n && u > x[k + 1]) k++;
    double h = x[k + 1] - x[k], a = (x[k + 1] - u) / h, b = (u - x[k]) / h;
    return a * y[k] + b * y[k + 1] +
           ((a * a * a - a) * m[k] + (b * b * b - b) * m[k + 1]) * h * h / 6.0;
}

/* Second derivatives m[0..n) of the natural spline (m[0] = m[n-1] = 0), by
 * the tridiagonal (Thomas) solve; work has n doubles. */
static void spline_moments(const double *x, const double *y, size_t n, double *m, double *work)
{
    m[0] = m[n - 1] = 0.0;
    if (n < 3) return;
    work[0] = 0.0;
    for (size_t i = 1; i + 1 < n; i++) {
        double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
        double r = 6.0 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
        double diag = 2.0 * (h0 + h1) - h0 * work[i - 1];
        work[i] = h1 / diag;
        m[i] = (r - h0 * m[i - 1]) / diag;
    }
    for (size_t i = n - 2; i >= 1; i--) m[i] -= work[i] * m[i + 1];
}

static bool fill_spline(const track *t, uint32_t p, uint32_t g0, uint32_t g1, float *out)
{
    double x[2 * SPLINE_SIDE], y[2 * SPLINE_SIDE], m[2 * SPLINE_SIDE], w[2 * SPLINE_SIDE];
    uint32_t lo = g0, hi = g1;
    size_t n = 0;
    while (lo > 0 && g0 - lo < SPLINE_SIDE && valid(t, lo - 1, p)) lo--;
    while (hi + 1 < t->frames && hi - g1 < SPLINE_SIDE && valid(t, hi + 1, p)) hi++;
    for (int k = 0; k < 3; k++) {
        n = 0;
        for (uint32_t f = lo; f < g0; f++) x[n] = f, y[n++] = at(t, f, p)[k];
        for (uint32_t f = g1 + 1; f <= hi; f++) x[n] = f, y[n++] = at(t, f, p)[k];
        spline_moments(x, y, n, m, w);
        for (uint32_t f = g0; f <= g1; f++)
            out[3 * (size_t)(f - g0) + (size_t)k] = (float)spline_at(x, y, m, n, (double)f);
    }
    return true;
}

/* ---- pattern ------------------------------------------------------------------------ */

static bool fill_pattern(const track *t, uint32_t p, uint32_t donor, uint32_t g0, uint32_t g1,
                         float *out)
{
    uint32_t a = g0 - 1, b = g1 + 1;
    for (uint32_t f = a; f <= b; f++)
        if (!valid(t, f, donor)) return false;
    for (int k = 0; k < 3; k++) {
        double o0 = (double)at(t, a, p)[k] - at(t, a, donor)[k];
        double o1 = (double)at(t, b, p)[k] - at(t, b, donor)[k];
        for (uint32_t f = g0; f <= g1; f++) {
            double w = (double)(f - a) / (double)(b - a);
            out[3 * (size_t)(f - g0) + (size_t)k] =
                (float)(at(t, f, donor)[k] + o0 + (o1 - o0) * w);
        }
    }
    return true;
}

/* ---- rigid ------------------------------------------------------------------------------ */

/* Largest eigenvalue's eigenvector of a symmetric 4 x 4 matrix (Jacobi). */
static void top_eigenvector(double a[4][4], double v[4])
{
    double e[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0.0;
        for (int i = 0; i < 4; i++)
            for (int j = i + 1; j < 4; j++) off += a[i][j] * a[i][j];
        if (off < 1e-300) break;
        for (int p = 0; p < 4; p++)
            for (int q = p + 1; q < 4; q++) {
                if (a[p][q] == 0.0) continue;
                double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                double tt = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(tt * tt + 1.0), s = tt * c;
                for (int k = 0; k < 4; k++) { /* a = J^T a J */
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq, a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; k++) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk, a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 4; k++) {
                    double ekp = e[k][p], ekq = e[k][q];
                    e[k][p] = c * ekp - s * ekq, e[k][q] = s * ekp + c * ekq;
                }
            }
    }
    int best = 0;
    for (int i = 1; i < 4; i++)
        if (a[i][i] > a[best][best]) best = i;
    for (int i = 0; i < 4; i++) v[i] = e[i][best];
}

/* The rotation r and centroids ca, cb that best take points a[] onto b[]
 * (n >= 3): b ~ r (a - ca) + cb. */
static void rigid_fit(const double (*a)[3], const double (*b)[3], size_t n, double r[3][3],
                      double ca[3], double cb[3])
{
    double s[3][3] = {{0}};
    for (int k = 0; k < 3; k++) {
        ca[k] = cb[k] = 0.0;
        for (size_t i = 0; i < n; i++) ca[k] += a[i][k] / (double)n, cb[k] += b[i][k] / (double)n;
    }
    for (size_t i = 0; i < n; i++)
        for (int j = 0; j < 3; j++)
            for (int k = 0; k < 3; k++) s[j][k] += (a[i][j] - ca[j]) * (b[i][k] - cb[k]);
    double m[4][4] = {
        {s[0][0] + s[1][1] + s[2][2], s[1][2] - s[2][1], s[2][0] - s[0][2], s[0][1] - s[1][0]},
        {s[1][2] - s[2][1], s[0][0] - s[1][1] - s[2][2], s[0][1] + s[1][0], s[2][0] + s[0][2]},
        {s[2][0] - s[0][2], s[0][1] + s[1][0], -s[0][0] + s[1][1] - s[2][2], s[1][2] + s[2][1]},
        {s[0][1] - s[1][0], s[2][0] + s[0][2], s[1][2] + s[2][1], -s[0][0] - s[1][1] + s[2][2]}};
    double q[4];
    top_eigenvector(m, q);
    double w = q[0], x = q[1], y = q[2], z = q[3];
    r[0][0] = w * w + x * x - y * y - z * z, r[0][1] = 2 * (x * y - w * z),
    r[0][2] = 2 * (x * z + w * y);
    r[1][0] = 2 * (x * y + w * z), r[1][1] = w * w - x * x + y * y - z * z,
    r[1][2] = 2 * (y * z - w * x);
    r[2][0] = 2 * (x * z - w * y), r[2][1] = 2 * (y * z + w * x),
    r[2][2] = w * w - x * x - y * y + z * z;
}

typedef struct segment {
    const uint32_t *markers;
    size_t n;
} segment;

/* The nearest frame from `from` stepping by `dir` (until the trial's edge)
 * where p and every marker visible in `frame` are valid; -1 if none. */
static long reference_frame(const track *t, uint32_t p, const segment *seg, uint32_t frame,
                            long from, int dir)
{
    for (long r = from; r >= 0 && r < (long)t->frames; r += dir) {
        if (!valid(t, (uint32_t)r, p)) continue;
        bool all = true;
        for (size_t i = 0; i < seg->n && all; i++)
            if (valid(t, frame, seg->markers[i]) && !valid(t, (uint32_t)r, seg->markers[i]))
                all = false;
        if (all) return r;
    }
    return -1;
}

/* p at `frame` from reference frame r: the visible markers' rigid motion
 * from r to frame applied to p at r. */
static bool predict(const track *t, uint32_t p, const segment *seg, uint32_t frame, uint32_t r,
                    double out[3])
{
    double a[64][3], b[64][3], rot[3][3], ca[3], cb[3];
    size_t n = 0;
    for (size_t i = 0; i < seg->n && n < 64; i++) {
        uint32_t s = seg->markers[i];
        if (!valid(t, frame, s) || !valid(t, r, s)) continue;
        for (int k = 0; k < 3; k++) a[n][k] = at(t, r, s)[k], b[n][k] = at(t, frame, s)[k];
        n++;
    }
    if (n < 3) return false;
    rigid_fit((const double(*)[3])a, (const double(*)[3])b, n, rot, ca, cb);
    const float *pr = at(t, r, p);
    for (int j = 0; j < 3; j++) {
        out[j] = cb[j];
        for (int k = 0; k < 3; k++) out[j] += rot[j][k] * ((double)pr[k] - ca[k]);
    }
    return true;
}

static bool fill_rigid(const track *t, uint32_t p, const segment *seg, uint32_t g0, uint32_t g1,
                       float *out)
{
    for (uint32_t f = g0; f <= g1; f++) {
        size_t seen = 0;
        for (size_t i = 0; i < seg->n; i++) seen += valid(t, f, seg->markers[i]);
        if (seen < 3) return false;
        long r0 = reference_frame(t, p, seg, f, (long)g0 - 1, -1);
        long r1 = reference_frame(t, p, seg, f, (long)g1 + 1, 1);
        double e0[3], e1[3];
        bool ok0 = r0 >= 0 && predict(t, p, seg, f, (uint32_t)r0, e0);
        bool ok1 = r1 >= 0 && predict(t, p, seg, f, (uint32_t)r1, e1);
        if (!ok0 && !ok1) return false;
        double w = ok0 && ok1 ? (double)((long)f - r0) / (double)(r1 - r0) : ok1 ? 1.0 : 0.0;
        for (int k = 0; k < 3; k++)
            out[3 * (size_t)(f - g0) + (size_t)k] =
                (float)((ok0 ? e0[k] : 0.0) * (1.0 - w) + (ok1 ? e1[k] : 0.0) * w);
    }
    return true;
}

/* ---- the gaps of one point ---------------------------------------------------------------- */

typedef struct gap {
    uint32_t first, count;
} gap;

static c3d_status check_options(const c3d_fill_options *o, size_t point, uint32_t points,
                                c3d_error *err)
{
    if (point >= points)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "point index beyond POINT:USED", 0, NULL);
    switch (o->method) {
    case C3D_FILL_SPLINE: return C3D_OK;
    case C3D_FILL_PATTERN:
        if (o->donor >= points || o->donor == point)
            return c3d__fail(err, C3D_ERR_INVALID_ARG,
                             "the donor must be another point of the file", 0, NULL);
        return C3D_OK;
    case C3D_FILL_RIGID:
        if (!o->segment || o->nsegment < 3)
            return c3d__fail(err, C3D_ERR_INVALID_ARG,
                             "a rigid fill needs three other markers of the segment", 0, NULL);
        for (size_t i = 0; i < o->nsegment; i++)
            if (o->segment[i] >= points || o->segment[i] == point)
                return c3d__fail(err, C3D_ERR_INVALID_ARG,
                                 "segment markers must be other points of the file", 0, NULL);
        return C3D_OK;
    }
    return c3d__fail(err, C3D_ERR_INVALID_ARG, "unknown fill method", 0, NULL);
}

static bool fill_one(const track *t, uint32_t p, const c3d_fill_options *o, gap g, float *out)
{
    uint32_t g1 = g.first + g.count - 1;
    switch (o->method) {
    case C3D_FILL_PATTERN:
        return fill_pattern(t, p, (uint32_t)o->donor, g.first, g1, out); /* checked */
    case C3D_FILL_RIGID: {
        segment seg = {o->segment, o->nsegment};
        return fill_rigid(t, p, &seg, g.first, g1, out);
    }
    default: return fill_spline(t, p, g.first, g1, out);
    }
}

c3d_status c3d_fill_gaps(c3d_file *f, size_t index, const c3d_fill_options *o,
                         c3d_fill_report *report, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    c3d_fill_report rep = {0};
    if (report) *report = rep;
    if (!f || !o) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or options", 0, NULL);
    c3d_info in;
    c3d_file_info(f, &in);
    c3d_status st = check_options(o, index, in.points, err);
    if (st != C3D_OK || in.frames == 0) return st;
    uint32_t point = (uint32_t)index; /* below POINT:USED */
    track t = {c3d_points(f), in.frames, in.points};
    if (!t.xyz) return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no point data", 0, NULL);
    uint32_t max_gap = o->max_gap ? o->max_gap : FILL_DEFAULT_MAX_GAP;
    size_t bytes;
    float *filled = NULL; /* the filled frames of every gap, in order */
    gap *gaps = NULL;
    size_t ngaps = 0, nfilled = 0;
    if (!c3d__mul_size(in.frames, 3 * sizeof *filled, &bytes) ||
        !(filled = c3d__malloc(&f->al, bytes)) ||
        !(gaps = c3d__malloc(&f->al, ((size_t)in.frames / 2 + 1) * sizeof *gaps))) {
        c3d__free(&f->al, filled);
        return c3d__fail(err, C3D_ERR_NOMEM, "out of memory for the fill", 0, NULL);
    }
    uint32_t fr = 0;
    while (fr < in.frames && !valid(&t, fr, point)) fr++; /* leading invalid frames: no gap */
    while (fr < in.frames) {
        if (valid(&t, fr, point)) {
            fr++;
            continue;
        }
        gap g = {fr, 0};
        while (fr < in.frames && !valid(&t, fr, point)) fr++;
        if (fr == in.frames) break; /* trailing invalid frames: no gap */
        g.count = fr - g.first;
        rep.gaps++;
        if (g.count <= max_gap && fill_one(&t, point, o, g, filled + 3 * nfilled)) {
            gaps[ngaps++] = g;
            nfilled += g.count;
            rep.gaps_filled++;
            rep.frames_filled += g.count;
        } else if (g.count > rep.longest_left) {
            rep.longest_left = g.count;
        }
    }
    /* the gap frames only: residual 0 and camera mask 0 (computed points) */
    size_t done = 0;
    for (size_t i = 0; i < ngaps && st == C3D_OK; i++) {
        st = c3d_set_point_data(f, gaps[i].first, gaps[i].count, &point, 1, filled + 3 * done, NULL,
                                NULL);
        done += gaps[i].count;
    }
    c3d__free(&f->al, filled);
    c3d__free(&f->al, gaps);
    if (st != C3D_OK) return c3d__fail(err, st, "the filled frames could not be stored", 0, NULL);
    if (report) *report = rep;
    return C3D_OK;
}
