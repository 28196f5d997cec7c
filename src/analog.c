/* Analog scaling: the per-channel table, scale-factor edits that either keep
 * every physical value or say they change it, and the integer plan that
 * puts float analog data into 16-bit counts without clipping. */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- the table ------------------------------------------------------------- */

c3d_status c3d_analog_scaling(const c3d_file *f, size_t ch, c3d_channel_scaling *out)
{
    if (!f || !out) return C3D_ERR_INVALID_ARG;
    if (ch >= f->info.analog_channels) return C3D_ERR_RANGE;
    out->offset = f->analog_offset[ch];
    out->scale = f->analog_scale[ch];
    out->gen_scale = f->info.gen_scale;
    out->factor = out->scale * out->gen_scale;
    out->label = c3d_analog_label(f, ch);
    out->unit = c3d_analog_unit(f, ch);
    uint32_t bits = 0;
    const c3d_param *b = c3d__param(f, "ANALOG", "BITS");
    out->bits = b && c3d_param_uint(b, 0, &bits) == C3D_OK && bits <= 64 ? (int)bits : 0;
    out->format = f->info.analog_format;
    out->format_declared = c3d__param(f, "ANALOG", "FORMAT") != NULL;
    return C3D_OK;
}

/* ---- helpers ----------------------------------------------------------------- */

static double physical(double raw, double offset, double scale, double gen)
{
    return ((raw - offset) * scale) * gen; /* the one formula, left to right */
}

/* Samples of channel c whose physical value would not stay bit-identical
 * with factors (offset, scale, gen) and the raw samples as they are. */
static size_t mismatches(const c3d_file *f, size_t c, double offset, double scale, double gen)
{
    size_t a = f->info.analog_channels, n = 0;
    for (uint64_t s = 0; f->analog_raw && s < f->analog_samples; s++) {
        double v = physical(f->analog_raw[s * a + c], offset, scale, gen);
        if (v != c3d__physical_at(f, s, c) && !(isnan(v) && isnan(c3d__physical_at(f, s, c)))) n++;
    }
    return n;
}

static c3d_status put_scales(c3d_file *f, const double *scales)
{
    return c3d__put_number_list(f, "ANALOG", "SCALE", C3D_TYPE_FLOAT, scales,
                                f->info.analog_channels);
}

static c3d_status put_offsets(c3d_file *f, const double *offsets)
{
    const c3d_param *op = c3d__param(f, "ANALOG", "OFFSET");
    c3d_type t = op && op->type == C3D_TYPE_FLOAT ? C3D_TYPE_FLOAT : C3D_TYPE_INT16;
    return c3d__put_number_list(f, "ANALOG", "OFFSET", t, offsets, f->info.analog_channels);
}

static double *copy_doubles(c3d_file *f, const double *v, size_t n)
{
    double *d = c3d__calloc(&f->al, n ? n : 1, sizeof *d);
    if (d && n) memcpy(d, v, n * sizeof *d);
    return d;
}

/* ---- GEN_SCALE --------------------------------------------------------------- */

/* The float SCALE' that keeps channel c's physical values: s*g/g' rounded,
 * or one of its float neighbours when that matches more samples. */
static double compensated_scale(const c3d_file *f, size_t c, double g_new, size_t *bad)
{
    double s = f->analog_scale[c], g = f->info.gen_scale;
    float best = (float)(s * g / g_new);
    if (!f->analog_raw) {
        *bad = 0;
        return best;
    }
    float candidates[3] = {best, nextafterf(best, -INFINITY), nextafterf(best, INFINITY)};
    size_t best_bad = SIZE_MAX;
    for (int k = 0; k < 3; k++) {
        size_t m = mismatches(f, c, f->analog_offset[c], candidates[k], g_new);
        if (m < best_bad) {
            best_bad = m;
            best = candidates[k];
        }
        if (m == 0) break;
    }
    *bad = best_bad;
    return best;
}

static c3d_status edit_set_gen_scale(c3d_file *f, double g_new, c3d_scale_mode mode,
                                     size_t *inexact)
{
    if (!f || !isfinite(g_new) || g_new == 0 || (float)g_new == 0) return C3D_ERR_INVALID_ARG;
    if (mode != C3D_SCALE_KEEP_PHYSICAL && mode != C3D_SCALE_RESCALE) return C3D_ERR_INVALID_ARG;
    g_new = (float)g_new; /* the parameter is a float */
    size_t a = f->info.analog_channels, bad_channels = 0;
    c3d_param_undo u; /* SCALE without GEN_SCALE would change physical values */
    c3d_status st = c3d__param_undo_take(f, &u);
    if (st != C3D_OK) return st;
    if (mode == C3D_SCALE_KEEP_PHYSICAL && a) {
        double *scales = copy_doubles(f, f->analog_scale, a);
        if (!scales) st = C3D_ERR_NOMEM;
        for (size_t c = 0; scales && c < a; c++) {
            size_t bad;
            scales[c] = compensated_scale(f, c, g_new, &bad);
            if (bad) bad_channels++;
        }
        if (st == C3D_OK) st = put_scales(f, scales);
        c3d__free(&f->al, scales);
    }
    if (st == C3D_OK) st = c3d__put_float(f, "ANALOG", "GEN_SCALE", (float)g_new);
    st = c3d__param_undo_finish(f, &u, st);
    if (st == C3D_OK && inexact) *inexact = mode == C3D_SCALE_KEEP_PHYSICAL ? bad_channels : 0;
    return st;
}

/* ---- one channel's SCALE or OFFSET -------------------------------------------- */

static bool integer_storage(const c3d_file *f)
{
    return f->info.storage == C3D_STORAGE_INT;
}

static void raw_limits(const c3d_file *f, double *lo, double *hi)
{
    bool uns = f->info.analog_format == C3D_ANALOG_UNSIGNED;
    *lo = uns ? 0.0 : -32768.0;
    *hi = uns ? 65535.0 : 32767.0;
}

/* New raw samples of channel c: offset' + (raw - offset) * ratio.  In
 * integer storage they must be integers in range, else C3D_ERR_INEXACT. */
static c3d_status rebuilt_raw(const c3d_file *f, size_t c, double offset, double ratio,
                              double new_offset, float *out)
{
    size_t a = f->info.analog_channels;
    double lo, hi;
    raw_limits(f, &lo, &hi);
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double v = new_offset + ((double)f->analog_raw[s * a + c] - offset) * ratio;
        if (integer_storage(f) && (v != floor(v) || v < lo || v > hi)) return C3D_ERR_INEXACT;
        if (!isfinite(v) || fabs(v) > 3.4e38) return C3D_ERR_INEXACT;
        out[s] = (float)v;
    }
    return C3D_OK;
}

typedef struct channel_change {
    size_t c;
    double offset, scale; /* new values */
    c3d_scale_mode mode;
} channel_change;

static c3d_status apply_channel_change(c3d_file *f, const channel_change *ch, size_t *inexact)
{
    size_t a = f->info.analog_channels, c = ch->c;
    double old_off = f->analog_offset[c], old_scale = f->analog_scale[c], g = f->info.gen_scale;
    float *raw = NULL, *old_raw = NULL;
    double *before = NULL;
    uint32_t sel = (uint32_t)c;
    bool raw_set = false;
    size_t bad = 0;
    /* the raw samples, OFFSET and SCALE change together or not at all */
    c3d_param_undo u;
    c3d_status st = c3d__param_undo_take(f, &u);
    if (st != C3D_OK) return st;
    if (ch->mode == C3D_SCALE_KEEP_PHYSICAL && f->analog_raw && f->analog_samples) {
        raw = c3d__malloc(&f->al, (size_t)f->analog_samples * sizeof *raw);
        old_raw = c3d__malloc(&f->al, (size_t)f->analog_samples * sizeof *old_raw);
        before = c3d__malloc(&f->al, (size_t)f->analog_samples * sizeof *before);
        if (!raw || !old_raw || !before) st = C3D_ERR_NOMEM;
        if (st == C3D_OK) st = rebuilt_raw(f, c, old_off, old_scale / ch->scale, ch->offset, raw);
        for (uint64_t s = 0; st == C3D_OK && s < f->analog_samples; s++) {
            before[s] = c3d__physical_at(f, s, c);
            old_raw[s] = f->analog_raw[s * a + c];
        }
        if (st == C3D_OK) st = c3d_set_analog_raw(f, 0, f->analog_samples, &sel, 1, raw);
        raw_set = st == C3D_OK;
    }
    double *offsets = copy_doubles(f, f->analog_offset, a),
           *scales = copy_doubles(f, f->analog_scale, a);
    if (st == C3D_OK && (!offsets || !scales)) st = C3D_ERR_NOMEM;
    if (st == C3D_OK) {
        offsets[c] = ch->offset;
        scales[c] = (float)ch->scale;
        st = put_offsets(f, offsets);
    }
    if (st == C3D_OK) st = put_scales(f, scales);
    st = c3d__param_undo_finish(f, &u, st);
    /* (on failure the model kept the old factors: the old raw samples give
     * the old physical values back exactly) */
    if (st != C3D_OK && raw_set)
        (void)c3d_set_analog_raw(f, 0, f->analog_samples, &sel, 1, old_raw);
    for (uint64_t s = 0; st == C3D_OK && before && s < f->analog_samples; s++)
        if (c3d__physical_at(f, s, c) != before[s]) bad++;
    (void)g;
    if (st == C3D_OK && inexact) *inexact = bad;
    c3d__free(&f->al, raw);
    c3d__free(&f->al, old_raw);
    c3d__free(&f->al, before);
    c3d__free(&f->al, offsets);
    c3d__free(&f->al, scales);
    return st;
}

static c3d_status check_change(const c3d_file *f, size_t c, c3d_scale_mode mode)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (mode != C3D_SCALE_KEEP_PHYSICAL && mode != C3D_SCALE_RESCALE) return C3D_ERR_INVALID_ARG;
    if (c >= f->info.analog_channels) return C3D_ERR_RANGE;
    return C3D_OK;
}

static c3d_status edit_set_channel_scale(c3d_file *f, size_t c, double scale, c3d_scale_mode mode,
                                         size_t *inexact)
{
    c3d_status st = check_change(f, c, mode);
    if (st != C3D_OK) return st;
    if (!isfinite(scale) || (float)scale == 0) return C3D_ERR_INVALID_ARG;
    channel_change ch = {c, f->analog_offset[c], (float)scale, mode};
    return apply_channel_change(f, &ch, inexact);
}

static c3d_status edit_set_channel_offset(c3d_file *f, size_t c, double offset, c3d_scale_mode mode,
                                          size_t *inexact)
{
    c3d_status st = check_change(f, c, mode);
    if (st != C3D_OK) return st;
    const c3d_param *op = c3d__param(f, "ANALOG", "OFFSET");
    bool float_param = op && op->type == C3D_TYPE_FLOAT;
    if (!isfinite(offset) ||
        (!float_param && (offset != floor(offset) || offset < INT16_MIN || offset > UINT16_MAX)))
        return C3D_ERR_ENCODE;
    channel_change ch = {c, offset, f->analog_scale[c], mode};
    return apply_channel_change(f, &ch, inexact);
}

/* ---- integer plan ------------------------------------------------------------ */

static bool all_integers_in_range(const c3d_file *f, size_t c)
{
    size_t a = f->info.analog_channels;
    double lo, hi;
    raw_limits(f, &lo, &hi);
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double v = f->analog_raw[s * a + c];
        if (!(v >= lo && v <= hi) || v != floor(v)) return false;
    }
    return true;
}

/* Largest |physical change| of channel c with the plan applied (infinite
 * when a count would fall outside the 16-bit range). */
static double plan_error(const c3d_file *f, size_t c, const c3d_int_analog *p, bool *exact)
{
    double g = f->info.gen_scale, worst = 0, lo, hi;
    raw_limits(f, &lo, &hi);
    *exact = true;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double want = c3d__physical_at(f, s, c);
        double k = floor(want / ((double)p->scale * g) + p->offset + 0.5);
        if (!(k >= lo && k <= hi)) {
            *exact = false;
            return INFINITY;
        }
        double got = physical(k, p->offset, p->scale, g);
        double e = fabs(got - want);
        if ((float)got != (float)want) *exact = false;
        if (e > worst) worst = e;
    }
    return worst;
}

/* The OFFSET nearest 0 that puts counts [kbase, ktop] inside the raw
 * range, within what an OFFSET can hold (int16, or its uint16 reading). */
static bool offset_for(const c3d_file *f, double kbase, double ktop, double *offset)
{
    double lo, hi;
    raw_limits(f, &lo, &hi);
    double omin = lo - kbase, omax = hi - ktop;
    if (omin < lo) omin = lo;
    if (omax > hi) omax = hi;
    omin = ceil(omin);
    omax = floor(omax);
    if (omin > omax) return false;
    /* OFFSET 0 when the counts then keep clear of the limits; otherwise the
     * middle of what fits, so no count sits on a rail */
    double margin = (hi - lo) / 128.0;
    bool zero_ok = kbase >= lo + margin && ktop <= hi - margin && omin <= 0 && omax >= 0;
    *offset = zero_ok ? 0.0 : floor((omin + omax) / 2.0);
    return true;
}

/* Least loss without clipping: the smallest step for which the counts of
 * [lo, hi] fit the 16-bit range with an OFFSET that fits too.  Values far
 * from 0 against their spread need a step of about max|v| / 65536, since
 * OFFSET itself is 16-bit. */
static void spread_plan(const c3d_file *f, size_t c, c3d_int_analog *p)
{
    double lo = INFINITY, hi = -INFINITY, g = f->info.gen_scale;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double v = c3d__physical_at(f, s, c);
        if (v < lo) lo = v;
        if (v > hi) hi = v;
    }
    if (!isfinite(lo) || !isfinite(hi)) lo = hi = 0;
    double m = fmax(fmax(-lo, hi), 0.0);
    /* 65000 of the 65536 counts: a margin keeps every count off the rails,
     * where it would look clipped */
    double step = fmax(hi - lo, m) / 65000.0;
    if (step == 0) step = 1.0; /* all zero: any factor holds them */
    for (int tries = 0; tries < 200; tries++, step *= 1.0005) {
        p->scale = (float)(step / g);
        double t = (double)p->scale * g;
        if (t == 0 || !isfinite(t)) continue;
        if (offset_for(f, floor(lo / t + 0.5), floor(hi / t + 0.5), &p->offset)) return;
    }
}

c3d_status c3d_plan_int_analog(const c3d_file *f, c3d_int_analog *out)
{
    if (!f || (!out && f->info.analog_channels)) return C3D_ERR_INVALID_ARG;
    if (f->info.analog_channels && f->analog_samples && !f->analog_raw) return C3D_ERR_NO_DATA;
    for (size_t c = 0; c < f->info.analog_channels; c++) {
        c3d_int_analog *p = &out[c];
        if (all_integers_in_range(f, c)) { /* already counts: nothing to change */
            p->offset = f->analog_offset[c];
            p->scale = f->analog_scale[c];
            p->max_error = 0;
            p->exact = 1;
            continue;
        }
        c3d_status st;
        double off, scale;
        if (c3d__grid_counts(f, c, &off, &scale, &st)) { /* on an ADC grid: exact */
            p->offset = off;
            p->scale = scale;
            p->max_error = 0;
            p->exact = 1;
            continue;
        }
        if (st != C3D_OK) return st;
        spread_plan(f, c, p);
        if ((double)p->scale * f->info.gen_scale == 0 ||
            !isfinite((double)p->scale * f->info.gen_scale)) {
            /* a zero factor: every physical value is 0 whatever the counts */
            p->offset = 0;
            p->max_error = 0;
            p->exact = 1;
            continue;
        }
        bool exact;
        p->max_error = plan_error(f, c, p, &exact);
        p->exact = exact;
    }
    return C3D_OK;
}

c3d_status c3d_make_int_analog(c3d_file *f, double max_error, c3d_error *err)
{
    if (!f) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    size_t a = f->info.analog_channels;
    if (!a) return C3D_OK;
    c3d_int_analog *plan = c3d__calloc(&f->al, a, sizeof *plan);
    if (!plan) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    c3d_status st = c3d_plan_int_analog(f, plan);
    for (size_t c = 0; st == C3D_OK && c < a; c++)
        if (!plan[c].exact && max_error >= 0 && plan[c].max_error > max_error) {
            char where[96];
            snprintf(where, sizeof where, "ANALOG:LABELS %s", c3d_analog_label(f, c));
            st = c3d__fail(err, C3D_ERR_INEXACT,
                           "integer analog would change physical values by more than accepted", 0,
                           where);
        }
    double *offsets = NULL, *scales = NULL;
    float *raw = NULL;
    if (st == C3D_OK) {
        offsets = c3d__calloc(&f->al, a, sizeof *offsets);
        scales = c3d__calloc(&f->al, a, sizeof *scales);
        raw = c3d__calloc(&f->al, (size_t)f->analog_samples * a + 1, sizeof *raw);
        if (!offsets || !scales || !raw) st = c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    }
    if (st == C3D_OK) {
        double g = f->info.gen_scale;
        for (size_t c = 0; c < a; c++) {
            offsets[c] = plan[c].offset;
            scales[c] = plan[c].scale;
        }
        for (uint64_t s = 0; s < f->analog_samples; s++)
            for (size_t c = 0; c < a; c++) {
                size_t i = (size_t)s * a + c;
                bool keep =
                    plan[c].offset == f->analog_offset[c] && plan[c].scale == f->analog_scale[c];
                double step = (double)plan[c].scale * g;
                raw[i] =
                    keep ? f->analog_raw[i]
                    : step == 0
                        ? 0.0f
                        : (float)floor(c3d__physical_at(f, s, c) / step + plan[c].offset + 0.5);
            }
        st = c3d_set_analog_raw(f, 0, f->analog_samples, NULL, 0, raw);
        if (st == C3D_OK) st = put_offsets(f, offsets);
        if (st == C3D_OK) st = put_scales(f, scales);
        if (st == C3D_OK) st = c3d__refresh_model(f);
        if (st != C3D_OK) c3d__fail(err, st, NULL, 0, NULL);
    }
    c3d__free(&f->al, plan);
    c3d__free(&f->al, offsets);
    c3d__free(&f->al, scales);
    c3d__free(&f->al, raw);
    return st;
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_set_gen_scale(c3d_file *file, double gen_scale, c3d_scale_mode mode, size_t *inexact)
{
    return c3d__edited(file, edit_set_gen_scale(file, gen_scale, mode, inexact),
                       "c3d_set_gen_scale", NULL);
}

c3d_status c3d_set_channel_scale(c3d_file *file, size_t channel, double scale, c3d_scale_mode mode,
                                 size_t *inexact)
{
    return c3d__edited(file, edit_set_channel_scale(file, channel, scale, mode, inexact),
                       "c3d_set_channel_scale", NULL);
}

c3d_status c3d_set_channel_offset(c3d_file *file, size_t channel, double offset,
                                  c3d_scale_mode mode, size_t *inexact)
{
    return c3d__edited(file, edit_set_channel_offset(file, channel, offset, mode, inexact),
                       "c3d_set_channel_offset", NULL);
}
