/*
 * Zero-lag low-pass Butterworth filtering (c3d.h "Processing"): the design
 * of order N as SciPy's butter() makes it (analog prototype poles on the
 * unit circle, cut-off pre-warped, bilinear transform), run forward and
 * backward as filtfilt() does (odd reflection of 3 (N + 1) samples at each
 * end, each pass started from the steady state lfilter_zi() gives).  A thin
 * layer over the public API for points and channels.  docs/processing.md.
 */
#include "c3d_internal.h"

#include <math.h>
#include <string.h>

#define FILTER_MAX_ORDER     8
#define FILTER_DEFAULT_ORDER 2

typedef struct butter {
    int n; /* order: n + 1 coefficients */
    double b[FILTER_MAX_ORDER + 1];
    double a[FILTER_MAX_ORDER + 1]; /* a[0] = 1 */
    double zi[FILTER_MAX_ORDER];    /* steady state for a unit step */
} butter;

/* ---- design ---------------------------------------------------------------- */

typedef struct cplx {
    double re, im;
} cplx;

static cplx c_mul(cplx x, cplx y)
{
    return (cplx){x.re * y.re - x.im * y.im, x.re * y.im + x.im * y.re};
}

static cplx c_div(cplx x, cplx y)
{
    double d = y.re * y.re + y.im * y.im;
    return (cplx){(x.re * y.re + x.im * y.im) / d, (x.im * y.re - x.re * y.im) / d};
}

/* zi of lfilter_zi: (I - companion(a)^T) zi = b[1:] - a[1:] b[0], solved by
 * Gaussian elimination with partial pivoting (n <= 8 unknowns). */
static bool steady_state(butter *d)
{
    int n = d->n, i, j, k;
    double m[FILTER_MAX_ORDER][FILTER_MAX_ORDER + 1];
    for (i = 0; i < n; i++) {
        for (j = 0; j < n; j++) m[i][j] = (i == j) ? 1.0 : 0.0;
        m[i][0] += d->a[i + 1];
        if (i + 1 < n) m[i][i + 1] -= 1.0;
        m[i][n] = d->b[i + 1] - d->a[i + 1] * d->b[0];
    }
    for (k = 0; k < n; k++) {
        int p = k;
        for (i = k + 1; i < n; i++)
            if (fabs(m[i][k]) > fabs(m[p][k])) p = i;
        if (m[p][k] == 0.0) return false;
        if (p != k)
            for (j = 0; j <= n; j++) {
                double t = m[k][j];
                m[k][j] = m[p][j], m[p][j] = t;
            }
        for (i = k + 1; i < n; i++) {
            double f = m[i][k] / m[k][k];
            for (j = k; j <= n; j++) m[i][j] -= f * m[k][j];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        double s = m[i][n];
        for (j = i + 1; j < n; j++) s -= m[i][j] * d->zi[j];
        d->zi[i] = s / m[i][i];
    }
    return true;
}

static c3d_status design(double cutoff, double rate, int order, butter *d, c3d_error *err)
{
    if (order == 0) order = FILTER_DEFAULT_ORDER;
    if (order < 1 || order > FILTER_MAX_ORDER)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "filter order must be 1 to 8", 0, NULL);
    if (!(rate > 0) || !isfinite(rate))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "sampling rate is not a positive number", 0,
                         NULL);
    double wn = cutoff / (rate / 2.0);
    if (!(wn > 0.0) || !(wn < 1.0))
        return c3d__fail(err, C3D_ERR_INVALID_ARG,
                         "cut-off must be above 0 and below the Nyquist frequency (rate / 2)", 0,
                         NULL);
    const double pi = 3.14159265358979323846;
    double warped = 4.0 * tan(pi * wn / 2.0); /* 2 fs tan(pi Wn / fs), fs = 2 */
    cplx poly[FILTER_MAX_ORDER + 1] = {{1.0, 0.0}};
    cplx den = {1.0, 0.0};
    double gain = 1.0;
    for (int k = 0; k < order; k++) {
        double m = (double)(-order + 1 + 2 * k);
        cplx p = {-cos(pi * m / (2.0 * order)) * warped, -sin(pi * m / (2.0 * order)) * warped};
        cplx four_minus = {4.0 - p.re, -p.im};
        cplx z = c_div((cplx){4.0 + p.re, p.im}, four_minus); /* bilinear, fs2 = 4 */
        den = c_mul(den, four_minus);
        gain *= warped;
        for (int i = k + 1; i >= 1; i--) { /* poly *= (x - z) */
            cplx t = c_mul(z, poly[i - 1]);
            poly[i].re -= t.re, poly[i].im -= t.im;
        }
    }
    gain *= c_div((cplx){1.0, 0.0}, den).re;
    d->n = order;
    double binom = 1.0; /* b = gain x poly of N zeros at -1: binomial coefficients */
    for (int i = 0; i <= order; i++) {
        d->a[i] = poly[i].re;
        d->b[i] = gain * binom;
        binom = binom * (double)(order - i) / (double)(i + 1);
    }
    if (!steady_state(d))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "filter design is singular", 0, NULL);
    return C3D_OK;
}

/* ---- running it ---------------------------------------------------------------- */

/* One pass (direct form II transposed) over v[0..n) in the given direction,
 * started from zi scaled by the first sample it meets. */
static void one_pass(const butter *d, double *v, size_t n, bool backward)
{
    double z[FILTER_MAX_ORDER];
    int order = d->n;
    double first = backward ? v[n - 1] : v[0];
    for (int i = 0; i < order; i++) z[i] = d->zi[i] * first;
    for (size_t k = 0; k < n; k++) {
        size_t at = backward ? n - 1 - k : k;
        double x = v[at], y = d->b[0] * x + z[0];
        for (int i = 0; i + 1 < order; i++) z[i] = d->b[i + 1] * x + z[i + 1] - d->a[i + 1] * y;
        z[order - 1] = d->b[order] * x - d->a[order] * y;
        v[at] = y;
    }
}

/* x[0..n) through the filter into y, with ext (n + 2 edge doubles) as the
 * padded work area. */
static void run_filtfilt(const butter *d, const double *x, size_t n, double *ext, double *y)
{
    size_t edge = (size_t)(3 * (d->n + 1));
    if (n <= edge) edge = n - 1; /* short runs: as much reflection as they have */
    for (size_t i = 0; i < edge; i++) {
        ext[i] = 2.0 * x[0] - x[edge - i];
        ext[edge + n + i] = 2.0 * x[n - 1] - x[n - 2 - i];
    }
    memcpy(ext + edge, x, n * sizeof *x);
    one_pass(d, ext, n + 2 * edge, false);
    one_pass(d, ext, n + 2 * edge, true);
    memcpy(y, ext + edge, n * sizeof *y);
}

/* Room for n samples and the longest padding at each end. */
static double *work_area(const c3d_alloc *al, size_t n, int order, c3d_error *err)
{
    size_t bytes, len = n + 2 * (size_t)(3 * (order + 1));
    double *w = NULL;
    if (len < n || !c3d__mul_size(len, sizeof *w, &bytes) || (w = c3d__malloc(al, bytes)) == NULL)
        c3d__fail(err, C3D_ERR_NOMEM, "out of memory for the filter", 0, NULL);
    return w;
}

c3d_status c3d_filtfilt(const double *x, size_t n, double rate, const c3d_filter_options *o,
                        double *y, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if ((!x || !y) && n) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL samples", 0, NULL);
    if (!o) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL filter options", 0, NULL);
    butter d;
    c3d_status st = design(o->cutoff, rate, o->order, &d, err);
    if (st != C3D_OK || n == 0) return st;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return c3d__fail(err, C3D_ERR_INVALID_ARG, "a sample is not finite", 0, NULL);
    c3d_alloc al;
    c3d__alloc_init(&al, NULL);
    double *ext = work_area(&al, n, d.n, err);
    if (!ext) return C3D_ERR_NOMEM;
    run_filtfilt(&d, x, n, ext, y);
    c3d__free(&al, ext);
    return C3D_OK;
}

/* ---- points ------------------------------------------------------------------------ */

/* Coordinate k of one point over every frame, each valid run filtered on its
 * own (a run is frames whose xyz is not NaN). */
static void filter_point(const butter *d, float *xyz, uint32_t frames, double *x, double *ext)
{
    uint32_t f = 0;
    while (f < frames) {
        if (isnan(xyz[3 * (size_t)f])) {
            f++;
            continue;
        }
        uint32_t end = f;
        while (end < frames && !isnan(xyz[3 * (size_t)end])) end++;
        size_t n = end - f;
        for (int k = 0; k < 3; k++) {
            for (size_t i = 0; i < n; i++) x[i] = xyz[3 * (f + i) + (size_t)k];
            run_filtfilt(d, x, n, ext, x);
            for (size_t i = 0; i < n; i++) xyz[3 * (f + i) + (size_t)k] = (float)x[i];
        }
        f = end;
    }
}

static c3d_status check_selection(const uint32_t *sel, size_t nsel, uint32_t total, c3d_error *err,
                                  const char *what)
{
    for (size_t i = 0; sel && i < nsel; i++)
        if (sel[i] >= total) return c3d__fail(err, C3D_ERR_INVALID_ARG, what, 0, NULL);
    return C3D_OK;
}

c3d_status c3d_filter_points(c3d_file *f, const uint32_t *points, size_t npoints,
                             const c3d_filter_options *o, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !o) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or options", 0, NULL);
    c3d_info in;
    c3d_file_info(f, &in);
    if (!points) npoints = in.points;
    c3d_status st =
        check_selection(points, npoints, in.points, err, "point index beyond POINT:USED");
    butter d;
    if (st == C3D_OK) st = design(o->cutoff, in.point_rate, o->order, &d, err);
    if (st != C3D_OK || npoints == 0 || in.frames == 0) return st;
    if (!c3d_points(f))
        return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no point data", 0, NULL);
    size_t cells, bytes, frames = in.frames;
    float *xyz = NULL, *one = NULL; /* every selected point; one point's frames */
    double *x = NULL, *ext = NULL;
    if (!c3d__mul_size(frames, npoints, &cells) || !c3d__mul_size(cells, 3 * sizeof *xyz, &bytes) ||
        !(xyz = c3d__malloc(&f->al, bytes)) ||
        !(one = c3d__malloc(&f->al, frames * 3 * sizeof *one)) ||
        !(x = c3d__malloc(&f->al, frames * sizeof *x)) ||
        !(ext = work_area(&f->al, frames, d.n, err))) {
        c3d__free(&f->al, xyz);
        c3d__free(&f->al, one);
        c3d__free(&f->al, x);
        return c3d__fail(err, C3D_ERR_NOMEM, "out of memory for the filter", 0, NULL);
    }
    st = c3d_copy_points(f, 0, in.frames, points, npoints, xyz, NULL);
    for (size_t p = 0; st == C3D_OK && p < npoints; p++) {
        for (size_t fr = 0; fr < frames; fr++)
            memcpy(one + 3 * fr, xyz + 3 * (fr * npoints + p), 3 * sizeof *one);
        filter_point(&d, one, in.frames, x, ext);
        for (size_t fr = 0; fr < frames; fr++)
            memcpy(xyz + 3 * (fr * npoints + p), one + 3 * fr, 3 * sizeof *one);
    }
    /* residual NULL: 0 for valid points (computed), cameras NULL: 0 */
    if (st == C3D_OK) st = c3d_set_point_data(f, 0, in.frames, points, npoints, xyz, NULL, NULL);
    c3d__free(&f->al, xyz);
    c3d__free(&f->al, one);
    c3d__free(&f->al, x);
    c3d__free(&f->al, ext);
    return st;
}

/* ---- analog ---------------------------------------------------------------------------- */

/* Raw sample for a physical value: OFFSET + v / (SCALE x GEN_SCALE), as a
 * count within the ADC's range in integer storage. */
static float raw_of(double v, const c3d_channel_scaling *s, bool integer)
{
    double r = s->offset + v / (s->scale * s->gen_scale);
    if (integer) {
        double lo = s->format == C3D_ANALOG_UNSIGNED ? 0.0 : -32768.0;
        double hi = s->format == C3D_ANALOG_UNSIGNED ? (double)UINT16_MAX : (double)INT16_MAX;
        r = nearbyint(r);
        r = r < lo ? lo : r > hi ? hi : r;
    }
    return (float)r;
}

c3d_status c3d_filter_analog(c3d_file *f, const uint32_t *channels, size_t nchannels,
                             const c3d_filter_options *o, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !o) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or options", 0, NULL);
    c3d_info in;
    c3d_file_info(f, &in);
    if (!channels) nchannels = in.analog_channels;
    c3d_status st = check_selection(channels, nchannels, in.analog_channels, err,
                                    "channel index beyond ANALOG:USED");
    butter d;
    if (st == C3D_OK) st = design(o->cutoff, in.analog_rate, o->order, &d, err);
    uint64_t samples = c3d_analog_samples(f);
    if (st != C3D_OK || nchannels == 0 || samples == 0) return st;
    if ((st = c3d_prepare(f, C3D_DERIVED_ANALOG_PHYSICAL, err)) != C3D_OK) return st;
    const double *phys = c3d_analog_physical(f);
    if (!phys) return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no analog samples", 0, NULL);
    if (samples > SIZE_MAX / 8)
        return c3d__fail(err, C3D_ERR_TOO_LARGE, "too many samples", 0, NULL);
    size_t n = (size_t)samples, cells, bytes;
    float *raw = NULL;
    double *x = NULL, *ext = NULL;
    if (!c3d__mul_size(n, nchannels, &cells) || !c3d__mul_size(cells, sizeof *raw, &bytes) ||
        !(raw = c3d__malloc(&f->al, bytes)) || !(x = c3d__malloc(&f->al, n * sizeof *x)) ||
        !(ext = work_area(&f->al, n, d.n, err))) {
        c3d__free(&f->al, raw);
        c3d__free(&f->al, x);
        return c3d__fail(err, C3D_ERR_NOMEM, "out of memory for the filter", 0, NULL);
    }
    bool integer = in.storage == C3D_STORAGE_INT;
    for (size_t k = 0; k < nchannels && st == C3D_OK; k++) {
        size_t c = channels ? channels[k] : k;
        c3d_channel_scaling s;
        st = c3d_analog_scaling(f, c, &s);
        if (st == C3D_OK && (s.scale * s.gen_scale == 0.0 || !isfinite(s.scale * s.gen_scale)))
            st = c3d__fail(err, C3D_ERR_INVALID_ARG,
                           "a channel's SCALE x GEN_SCALE is 0 or not finite:"
                           " its raw samples cannot be recomputed",
                           0, "ANALOG:SCALE");
        for (size_t i = 0; st == C3D_OK && i < n; i++) {
            x[i] = phys[i * in.analog_channels + c];
            if (!isfinite(x[i]))
                st = c3d__fail(err, C3D_ERR_BAD_DATA, "a physical analog value is not finite", 0,
                               NULL);
        }
        if (st != C3D_OK) break;
        run_filtfilt(&d, x, n, ext, x);
        for (size_t i = 0; i < n; i++) raw[i * nchannels + k] = raw_of(x[i], &s, integer);
    }
    if (st == C3D_OK) st = c3d_set_analog_raw(f, 0, samples, channels, nchannels, raw);
    c3d__free(&f->al, raw);
    c3d__free(&f->al, x);
    c3d__free(&f->al, ext);
    return st;
}
