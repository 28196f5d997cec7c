/* Raw ADC counts rebuilt from pre-scaled float data: the quantisation grid
 * of a channel's physical values, whether integer counts with an OFFSET and
 * a float SCALE give every value back to the last bit, and the rebuild
 * itself (c3d_reconstruct_raw).  The audit reports what this finds. */
#include "c3d_internal.h"

#include <math.h>
#include <stdlib.h>

static float raw_at(const c3d_file *f, uint64_t s, size_t c)
{
    return f->analog_raw[s * f->info.analog_channels + c];
}

/* ---- the grid ---------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Least-squares step over the levels within `span` of the lowest value. */
static double refine_step(const double *u, size_t m, double q, double span)
{
    double sxy = 0, sxx = 0;
    for (size_t j = 0; j < m && u[j] - u[0] <= span; j++) {
        double k = floor((u[j] - u[0]) / q + 0.5);
        sxy += (u[j] - u[0]) * k;
        sxx += k * k;
    }
    return sxx > 0 ? sxy / sxx : q;
}

/* Steps tried: the smallest gap between distinct values, divided by 1..8.
 * The step is refined over a window of levels that grows eightfold at a
 * time, so the level numbers stay right across the whole range. */
static bool fit_step(const double *u, size_t m, double gap, double tol, c3d_grid *g)
{
    double range = u[m - 1] - u[0];
    for (int div = 1; div <= 8; div++) {
        double q = gap / div;
        if (q < 4 * tol) break; /* finer than float precision can tell */
        for (double span = 64 * q;; span *= 8) {
            q = refine_step(u, m, q, span);
            if (span >= range) break;
        }
        bool ok = true;
        double kmax = 0;
        for (size_t j = 0; j < m && ok; j++) {
            double k = floor((u[j] - u[0]) / q + 0.5);
            ok = fabs(u[j] - (u[0] + k * q)) <= tol;
            if (k > kmax) kmax = k;
        }
        if (ok && kmax < 65536.0) { /* no ADC has more levels */
            g->found = true;
            g->step = q;
            g->base = u[0];
            g->levels = kmax + 1;
            double b = u[0] / q;
            g->through_zero = fabs(b - floor(b + 0.5)) * q <= tol;
            return true;
        }
    }
    return false;
}

c3d_status c3d__find_grid(const c3d_file *f, size_t c, c3d_grid *out)
{
    c3d_grid g = {false, 0, 0, 0, false};
    *out = g;
    size_t n = (size_t)f->analog_samples;
    double *u = c3d__malloc(&f->al, (n ? n : 1) * sizeof *u);
    if (!u) return C3D_ERR_NOMEM;
    size_t m = 0;
    double vmax = 0;
    for (size_t s = 0; s < n; s++) {
        double v = c3d__physical_at(f, s, c);
        if (!isfinite(v)) continue;
        u[m++] = v;
        if (fabs(v) > vmax) vmax = fabs(v);
    }
    qsort(u, m, sizeof *u, cmp_double);
    size_t k = 0;
    for (size_t j = 0; j < m; j++)
        if (k == 0 || u[j] != u[k - 1]) u[k++] = u[j];
    double gap = INFINITY;
    for (size_t j = 1; j < k; j++)
        if (u[j] - u[j - 1] < gap) gap = u[j] - u[j - 1];
    /* float32 data: a value is known to about 2^-24 of the largest one; a
     * step must stand well above that to be told from rounding */
    double tol = vmax * ldexp(1, -22);
    if (k >= 3 && isfinite(gap) && gap > tol) fit_step(u, k, gap, tol, &g);
    c3d__free(&f->al, u);
    *out = g;
    return C3D_OK;
}

/* Counts, OFFSET and SCALE that give back every sample of channel c to the
 * last float32 bit, or false. */
/* The OFFSET nearest 0 that puts counts [kbase, ktop] inside [lo, hi],
 * within the range an OFFSET can hold; false when none does. */
static bool offset_for(double kbase, double ktop, double lo, double hi, bool uns, double *offset)
{
    double omin = lo - kbase, omax = hi - ktop;
    double plo = uns ? 0 : INT16_MIN,
           phi = uns ? UINT16_MAX : INT16_MAX; /* int16 OFFSET, or its uint16 reading */
    if (omin < plo) omin = plo;
    if (omax > phi) omax = phi;
    omin = ceil(omin);
    omax = floor(omax);
    if (omin > omax) return false;
    *offset = omin > 0 ? omin : omax < 0 ? omax : 0.0;
    return true;
}

bool c3d__recoverable(const c3d_file *f, size_t c, const c3d_grid *g, c3d_rebuild *r)
{
    double gen = f->info.gen_scale, lo, hi;
    bool uns = f->info.analog_format == C3D_ANALOG_UNSIGNED;
    lo = uns ? 0 : -32768;
    hi = uns ? UINT16_MAX : INT16_MAX;
    if (!g->found || !g->through_zero || g->levels > hi - lo + 1 || gen == 0 || !isfinite(gen))
        return false;
    r->scale = (float)(g->step / gen);
    double step = r->scale * gen;
    double kbase = floor(g->base / step + 0.5), ktop = kbase + g->levels - 1;
    /* the grid passes through 0: value = step x (count - OFFSET) */
    if (!offset_for(kbase, ktop, lo, hi, uns, &r->offset)) return false;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double want = c3d__physical_at(f, s, c);
        if (!isfinite(want)) return false;
        double k = floor(want / step + 0.5) + r->offset;
        double got = ((k - r->offset) * r->scale) * gen;
        if (k < lo || k > hi || (float)got != (float)want) return false;
    }
    return true;
}

bool c3d__grid_counts(const c3d_file *f, size_t c, double *offset, double *scale, c3d_status *st)
{
    c3d_grid g;
    c3d_rebuild r;
    *st = c3d__find_grid(f, c, &g);
    if (*st != C3D_OK || !c3d__recoverable(f, c, &g, &r)) return false;
    *offset = r.offset;
    *scale = r.scale;
    return true;
}

/* ---- the rebuild ---------------------------------------------------------------- */

static c3d_status edit_reconstruct_raw(c3d_file *f, size_t *channels)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    size_t a = f->info.analog_channels, done = 0;
    if (channels) *channels = 0;
    if (!a || !f->analog_samples) return C3D_OK;
    if (!f->analog_raw) return C3D_ERR_NO_DATA;
    double *offsets = c3d__calloc(&f->al, a, sizeof *offsets);
    double *scales = c3d__calloc(&f->al, a, sizeof *scales);
    float *raw = c3d__malloc(&f->al, (size_t)f->analog_samples * sizeof *raw);
    c3d_status st = offsets && scales && raw ? C3D_OK : C3D_ERR_NOMEM;
    for (size_t c = 0; c < a && st == C3D_OK; c++) {
        offsets[c] = f->analog_offset[c];
        scales[c] = f->analog_scale[c];
        bool integral = true;
        for (uint64_t s = 0; s < f->analog_samples && integral; s++)
            integral = raw_at(f, s, c) == floor(raw_at(f, s, c));
        if (integral) continue;
        c3d_grid g;
        c3d_rebuild r;
        if ((st = c3d__find_grid(f, c, &g)) != C3D_OK) break;
        if (!c3d__recoverable(f, c, &g, &r)) continue;
        double step = r.scale * f->info.gen_scale;
        for (uint64_t s = 0; s < f->analog_samples; s++)
            raw[s] = (float)(floor(c3d__physical_at(f, s, c) / step + 0.5) + r.offset);
        uint32_t sel = (uint32_t)c;
        st = c3d_set_analog_raw(f, 0, f->analog_samples, &sel, 1, raw);
        offsets[c] = r.offset;
        scales[c] = r.scale;
        done++;
    }
    if (st == C3D_OK && done) {
        const c3d_param *op = c3d__param(f, "ANALOG", "OFFSET");
        c3d_type t = op && op->type == C3D_TYPE_FLOAT ? C3D_TYPE_FLOAT : C3D_TYPE_INT16;
        st = c3d__put_number_list(f, "ANALOG", "OFFSET", t, offsets, a);
        if (st == C3D_OK)
            st = c3d__put_number_list(f, "ANALOG", "SCALE", C3D_TYPE_FLOAT, scales, a);
        if (st == C3D_OK) st = c3d__refresh_model(f);
    }
    c3d__free(&f->al, offsets);
    c3d__free(&f->al, scales);
    c3d__free(&f->al, raw);
    if (st == C3D_OK && channels) *channels = done;
    return st;
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_reconstruct_raw(c3d_file *file, size_t *channels)
{
    return c3d__edited(file, edit_reconstruct_raw(file, channels), "c3d_reconstruct_raw", NULL);
}
