/* Audit of a file's analog scaling: findings on pre-scaled data, ADC grids
 * (found by reconstruct.c), implausible factors, clipping, dead channels. */
#include "c3d_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *c3d_audit_name(c3d_audit_code code)
{
    static const char *const names[C3D_AUDIT_CODE_COUNT] = {
        [C3D_AUDIT_PRESCALED] = "PRESCALED",
        [C3D_AUDIT_ADC_GRID] = "ADC_GRID",
        [C3D_AUDIT_RAW_RECOVERABLE] = "RAW_RECOVERABLE",
        [C3D_AUDIT_GEN_SCALE_KNOWN] = "GEN_SCALE_KNOWN",
        [C3D_AUDIT_IMPLAUSIBLE_SCALE] = "IMPLAUSIBLE_SCALE",
        [C3D_AUDIT_BITS_MISSING] = "BITS_MISSING",
        [C3D_AUDIT_BITS_EXCEEDED] = "BITS_EXCEEDED",
        [C3D_AUDIT_UNSIGNED_OFFSETS] = "UNSIGNED_OFFSETS",
        [C3D_AUDIT_OFFSET_RANGE] = "OFFSET_RANGE",
        [C3D_AUDIT_CLIPPED] = "CLIPPED",
        [C3D_AUDIT_DEAD_CHANNEL] = "DEAD_CHANNEL",
        [C3D_AUDIT_SCALE_ZERO] = "SCALE_ZERO",
        [C3D_AUDIT_NON_FINITE] = "NON_FINITE",
        [C3D_AUDIT_SHORT_SCALE_LIST] = "SHORT_SCALE_LIST",
    };
    if ((int)code <= 0 || code >= C3D_AUDIT_CODE_COUNT) return "UNKNOWN";
    return names[code];
}

/* ---- findings ---------------------------------------------------------------- */

typedef struct auditor {
    const c3d_file *f;
    c3d_vec out; /* c3d_finding */
    c3d_status st;
    int bits; /* ANALOG:BITS, 0 when absent */
} auditor;

static c3d_finding *add(auditor *au, c3d_audit_code code, long channel, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static c3d_finding *add(auditor *au, c3d_audit_code code, long channel, const char *fmt, ...)
{
    if (au->st != C3D_OK) return NULL;
    c3d_finding *x = c3d__vec_push(&au->f->al, &au->out, sizeof *x);
    if (!x) {
        au->st = C3D_ERR_NOMEM;
        return NULL;
    }
    x->code = code;
    x->channel = channel;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(x->message, sizeof x->message, fmt, ap);
    va_end(ap);
    return x;
}

static void value(c3d_finding *x, const char *name, double v)
{
    if (x && x->nvalues < C3D_AUDIT_MAX_VALUES) {
        x->value_names[x->nvalues] = name;
        x->values[x->nvalues++] = v;
    }
}

/* ---- per-channel statistics --------------------------------------------------- */

typedef struct stats {
    double lo, hi; /* raw range over finite samples */
    size_t non_finite;
    bool integral;  /* every finite raw sample an integer */
    double lag1;    /* lag-1 autocorrelation of raw */
    size_t clipped; /* samples in runs >= 3 at a rail */
} stats;

static float raw_at(const c3d_file *f, uint64_t s, size_t c)
{
    return f->analog_raw[s * f->info.analog_channels + c];
}

/* A value at an ADC limit, far from the channel's zero (OFFSET): both the
 * two's complement and the offset-binary limits of the ADC count, for
 * ANALOG:BITS or, when absent, for 12-, 14- and 16-bit ADCs. */
static bool at_rail(const auditor *au, size_t c, double v)
{
    int widths[3] = {au->bits, 0, 0}, n = 1;
    if (au->bits <= 0 || au->bits > 16) {
        widths[0] = 12;
        widths[1] = 14;
        widths[2] = 16;
        n = 3;
    }
    double offset = au->f->analog_offset[c];
    for (int i = 0; i < n; i++) {
        double half = ldexp(1, widths[i] - 1), full = ldexp(1, widths[i]);
        double limits[4] = {-half, half - 1, 0, full - 1};
        for (int k = 0; k < 4; k++)
            if (v == limits[k] && fabs(v - offset) >= half / 2) return true;
    }
    return v == 32767.0 || v == -32768.0 || v == -32767.0;
}

/* Samples inside runs of 3 or more equal samples at the channel's own
 * extreme, where that extreme is an ADC rail or the int16 limit. */
static size_t clipped_samples(const auditor *au, size_t c, double lo, double hi)
{
    const c3d_file *f = au->f;
    size_t total = 0, run = 0;
    double prev = NAN;
    for (uint64_t s = 0; s <= f->analog_samples; s++) {
        double v = s < f->analog_samples ? raw_at(f, s, c) : NAN;
        if (v == prev) {
            run++;
            continue;
        }
        if (run >= 3 && (prev == lo || prev == hi) && at_rail(au, c, prev)) total += run;
        run = 1;
        prev = v;
    }
    return total;
}

static stats channel_stats(const auditor *au, size_t c)
{
    const c3d_file *f = au->f;
    stats st = {INFINITY, -INFINITY, 0, true, 0, 0};
    double sum = 0, n = 0;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double v = raw_at(f, s, c);
        if (!isfinite(v)) {
            st.non_finite++;
            continue;
        }
        if (v < st.lo) st.lo = v;
        if (v > st.hi) st.hi = v;
        if (v != floor(v)) st.integral = false;
        sum += v;
        n++;
    }
    if (n > 2) {
        double mean = sum / n, num = 0, den = 0, prev = NAN;
        for (uint64_t s = 0; s < f->analog_samples; s++) {
            double v = raw_at(f, s, c);
            if (!isfinite(v)) continue;
            den += (v - mean) * (v - mean);
            if (isfinite(prev)) num += (v - mean) * (prev - mean);
            prev = v;
        }
        st.lag1 = den > 0 ? num / den : 1.0;
    }
    st.clipped = st.integral || fabs(st.hi) >= 32767 || fabs(st.lo) >= 32767
                     ? clipped_samples(au, c, st.lo, st.hi)
                     : 0;
    return st;
}

/* ---- the checks ------------------------------------------------------------- */

static bool all_scales_one(const c3d_file *f)
{
    for (size_t c = 0; c < f->info.analog_channels; c++)
        if (f->analog_scale[c] != 1.0) return false;
    return true;
}

static bool is_float_data(const c3d_file *f)
{
    return f->info.storage == C3D_STORAGE_FLOAT;
}

static void check_file(auditor *au)
{
    const c3d_file *f = au->f;
    double g = f->info.gen_scale;
    static const struct {
        double value;
        const char *meaning;
    } known[] = {
        {1.0, "1.0: no common factor; each SCALE carries the whole conversion"},
        {0.0003052, "0.0003052: one bit of a 16-bit ADC over +/-10 V"},
        {0.00030517578125, "0.00030518: one bit of a 16-bit ADC over +/-10 V"},
        {0.000152587890625, "0.00015259: one bit of a 16-bit ADC over +/-5 V"},
        {0.0048828125, "0.0048828: one bit of a 12-bit ADC over +/-10 V"},
        {0.00244140625, "0.0024414: one bit of a 12-bit ADC over +/-5 V"},
        {0.0625, "0.0625: keeps 12-bit SCALE values valid for 16-bit samples"},
    };
    /* the model falls back to 1.0 for a non-finite GEN_SCALE: look at the
     * parameter itself */
    double stored;
    const c3d_param *gp = c3d__param(f, "ANALOG", "GEN_SCALE");
    if (gp && c3d_param_double(gp, 0, &stored) == C3D_OK && !isfinite(stored)) {
        c3d_finding *x = add(au, C3D_AUDIT_NON_FINITE, -1, "ANALOG:GEN_SCALE is not finite");
        value(x, "gen_scale", stored);
        g = stored;
    }
    for (size_t i = 0; i < sizeof known / sizeof known[0]; i++)
        if (fabs(g - known[i].value) <= 1e-4 * known[i].value) {
            c3d_finding *x =
                add(au, C3D_AUDIT_GEN_SCALE_KNOWN, -1, "ANALOG:GEN_SCALE %s", known[i].meaning);
            value(x, "gen_scale", g);
            break;
        }
    if (is_float_data(f) && g == 1.0 && all_scales_one(f))
        add(au, C3D_AUDIT_PRESCALED, -1,
            "GEN_SCALE and every SCALE are 1.0 in a float file: the samples are pre-scaled and "
            "the raw ADC counts cannot be recovered from the parameters");
    if (!c3d__param(f, "ANALOG", "BITS"))
        add(au, C3D_AUDIT_BITS_MISSING, -1, "ANALOG:BITS is missing (the spec says to assume 12)");
    if (f->inferred_unsigned ||
        (!c3d__param(f, "ANALOG", "FORMAT") && f->info.analog_format == C3D_ANALOG_UNSIGNED))
        add(au, C3D_AUDIT_UNSIGNED_OFFSETS, -1,
            "ANALOG:FORMAT is missing but the offsets sit at 16-bit mid-scale (0x8000): the data "
            "are "
            "offset binary (read as UNSIGNED)");
}

static size_t list_length(const c3d_file *f, const char *name)
{
    size_t n = 0;
    for (size_t k = 1; k <= C3D_MAX_CONTINUATIONS; k++) {
        const c3d_param *p = c3d__continuation(f, "ANALOG", name, k);
        if (!p) break;
        n += p->elements;
    }
    return n;
}

static void check_lists(auditor *au)
{
    const c3d_file *f = au->f;
    size_t a = f->info.analog_channels;
    const char *names[2] = {"SCALE", "OFFSET"};
    for (int i = 0; i < 2; i++) {
        size_t n = list_length(f, names[i]);
        if (n >= a) continue;
        c3d_finding *x = add(au, C3D_AUDIT_SHORT_SCALE_LIST, -1,
                             "ANALOG:%s holds %zu values for %zu channels; the rest read as %s",
                             names[i], n, a, i == 0 ? "1.0" : "0");
        value(x, "values", (double)n);
        value(x, "channels", (double)a);
    }
}

/* Full-scale range a factor implies, against what any sensor in that unit
 * could produce. */
static double plausible_limit(const char *unit)
{
    static const struct {
        const char *unit;
        double limit;
    } table[] = {
        {"V", 1e3},   {"mV", 1e6},   {"uV", 1e9}, {"N", 1e6}, {"Nm", 1e6},  {"N.m", 1e6},
        {"Nmm", 1e9}, {"N.mm", 1e9}, {"mm", 1e7}, {"m", 1e4}, {"deg", 1e6}, {"g", 1e5},
    };
    for (size_t i = 0; i < sizeof table / sizeof table[0]; i++)
        if (c3d__strcaseeq(unit, table[i].unit)) return table[i].limit;
    return 1e9;
}

/* Integer storage, or float samples that are all whole numbers. */
static bool holds_counts(const c3d_file *f, size_t c)
{
    if (f->info.storage == C3D_STORAGE_INT) return true;
    for (uint64_t s = 0; f->analog_raw && s < f->analog_samples; s++) {
        float v = raw_at(f, s, c);
        if (v != floorf(v)) return false;
    }
    return f->analog_raw != NULL;
}

/* Channel c (0-based) is one of FORCE_PLATFORM:CHANNEL's entries. */
static bool plate_channel(const c3d_file *f, size_t c)
{
    const c3d_param *p = c3d__param(f, "FORCE_PLATFORM", "CHANNEL");
    for (size_t i = 0; p && i < p->elements; i++) {
        uint32_t v;
        if (c3d_param_uint(p, i, &v) == C3D_OK && v == c + 1) return true;
    }
    return false;
}

/* Correlation of channel c with channel c - 1 over the raw samples. */
static double neighbour_correlation(const c3d_file *f, size_t c)
{
    double ma = 0, mb = 0, sab = 0, saa = 0, sbb = 0, n = (double)f->analog_samples;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        ma += raw_at(f, s, c);
        mb += raw_at(f, s, c - 1);
    }
    ma /= n;
    mb /= n;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        double x = raw_at(f, s, c) - ma, y = raw_at(f, s, c - 1) - mb;
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    return saa > 0 && sbb > 0 ? sab / sqrt(saa * sbb) : 0.0;
}

static void check_factors(auditor *au, size_t c, bool counts)
{
    const c3d_file *f = au->f;
    double s = f->analog_scale[c], factor = s * f->info.gen_scale;
    if (s == 0)
        add(au, C3D_AUDIT_SCALE_ZERO, (long)c, "ANALOG:SCALE is 0: every physical value is 0");
    if (!isfinite(s) || !isfinite(f->analog_offset[c])) {
        c3d_finding *x =
            add(au, C3D_AUDIT_NON_FINITE, (long)c, "ANALOG:SCALE or OFFSET is not finite");
        value(x, "scale", s);
    }
    int b = au->bits > 0 && au->bits <= 32 ? au->bits : 16;
    double range = fabs(factor) * ldexp(1, b);
    const char *unit = c3d_analog_unit(f, c);
    /* the factor converts counts: meaningless for pre-scaled float samples */
    if (counts && isfinite(factor) && factor != 0 &&
        (range > plausible_limit(unit) || range < 1e-12)) {
        c3d_finding *x = add(au, C3D_AUDIT_IMPLAUSIBLE_SCALE, (long)c,
                             "SCALE x GEN_SCALE = %g %s per count spans %g %s over %d bits", factor,
                             unit, range, unit, b);
        value(x, "factor", factor);
        value(x, "full_range", range);
    }
    double lo = -ldexp(1, b - 1), hi = ldexp(1, b) - 1, o = f->analog_offset[c];
    if (isfinite(o) && (o < lo || o > hi)) {
        c3d_finding *x = add(au, C3D_AUDIT_OFFSET_RANGE, (long)c,
                             "ANALOG:OFFSET %g lies outside a %d-bit ADC", o, b);
        value(x, "offset", o);
    }
}

static void check_samples(auditor *au, size_t c)
{
    const c3d_file *f = au->f;
    if (!f->analog_raw || !f->analog_samples) return;
    stats st = channel_stats(au, c);
    if (st.non_finite) {
        c3d_finding *x = add(au, C3D_AUDIT_NON_FINITE, (long)c, "%zu samples are NaN or infinite",
                             st.non_finite);
        value(x, "samples", (double)st.non_finite);
    }
    if (st.lo == st.hi) {
        c3d_finding *x =
            add(au, C3D_AUDIT_DEAD_CHANNEL, (long)c, "constant: every sample is %g", st.lo);
        value(x, "value", st.lo);
    } else if (st.integral && st.hi - st.lo <= 16 && st.lag1 < 0.3) {
        c3d_finding *x =
            add(au, C3D_AUDIT_DEAD_CHANNEL, (long)c,
                "noise only: %g counts wide, lag-1 autocorrelation %.2f (no sensor connected?)",
                st.hi - st.lo, st.lag1);
        value(x, "range", st.hi - st.lo);
        value(x, "lag1", st.lag1);
    }
    /* a plate's channels follow each other by physics (a moment tracks the
     * vertical force): only channels no plate uses can be ghosts */
    bool candidate = c > 0 && st.lo != st.hi && !st.non_finite && !plate_channel(f, c);
    double corr = candidate ? neighbour_correlation(f, c) : 0.0;
    if (corr >= 0.95) {
        /* a multiplexed ADC leaves the previous channel's charge on an open
         * input: the channel follows its neighbour ("ghost" signal) */
        c3d_finding *x =
            add(au, C3D_AUDIT_DEAD_CHANNEL, (long)c,
                "ghost: follows channel %zu (%s) with correlation %.3f; no sensor connected?", c,
                c3d_analog_label(f, c - 1), corr);
        value(x, "follows", (double)c);
        value(x, "correlation", corr);
    }
    if (st.clipped) {
        c3d_finding *x =
            add(au, C3D_AUDIT_CLIPPED, (long)c,
                "%zu samples sit in runs at the ADC limit (%g or %g)", st.clipped, st.lo, st.hi);
        value(x, "samples", (double)st.clipped);
        value(x, "low", st.lo);
        value(x, "high", st.hi);
    }
    if (au->bits > 0 && au->bits < 32 && st.integral && st.lo <= st.hi) {
        double lo = -ldexp(1, au->bits - 1), hi = ldexp(1, au->bits) - 1;
        if (st.lo < lo || st.hi > hi) {
            c3d_finding *x =
                add(au, C3D_AUDIT_BITS_EXCEEDED, (long)c,
                    "samples from %g to %g do not fit ANALOG:BITS = %d", st.lo, st.hi, au->bits);
            value(x, "low", st.lo);
            value(x, "high", st.hi);
            value(x, "bits", au->bits);
        }
    }
    if (st.integral || st.lo == st.hi) return; /* counts already, or nothing to learn */
    c3d_grid g;
    if ((au->st = c3d__find_grid(f, c, &g)) != C3D_OK || !g.found) return;
    c3d_finding *x = add(
        au, C3D_AUDIT_ADC_GRID, (long)c, "samples lie on a grid of step %.9g %s (%.0f levels, %s)",
        g.step, c3d_analog_unit(f, c), g.levels, g.through_zero ? "through 0" : "offset from 0");
    value(x, "step", g.step);
    value(x, "levels", g.levels);
    value(x, "bits", ceil(log2(g.levels)));
    c3d_rebuild r;
    if (c3d__recoverable(f, c, &g, &r)) {
        x = add(au, C3D_AUDIT_RAW_RECOVERABLE, (long)c,
                "raw counts can be rebuilt exactly: OFFSET %.0f, SCALE %.9g", r.offset, r.scale);
        value(x, "offset", r.offset);
        value(x, "scale", r.scale);
    }
}

c3d_status c3d_audit(const c3d_file *f, c3d_finding **out, size_t *count)
{
    if (!f || !out || !count) return C3D_ERR_INVALID_ARG;
    auditor au = {f, {NULL, 0, 0}, C3D_OK, 0};
    uint32_t bits;
    const c3d_param *b = c3d__param(f, "ANALOG", "BITS");
    if (b && c3d_param_uint(b, 0, &bits) == C3D_OK && bits >= 2 && bits <= 32) au.bits = (int)bits;
    if (f->info.analog_channels) {
        check_file(&au);
        check_lists(&au);
        for (size_t c = 0; c < f->info.analog_channels && au.st == C3D_OK; c++) {
            check_factors(&au, c, holds_counts(f, c));
            check_samples(&au, c);
        }
    }
    if (au.st != C3D_OK) {
        c3d__vec_free(&f->al, &au.out);
        return au.st;
    }
    size_t n = au.out.count, bytes = n * sizeof(c3d_finding);
    *out = c3d__handout_realloc(&f->al, NULL, bytes ? bytes : 1);
    if (*out && bytes) memcpy(*out, au.out.items, bytes);
    c3d__vec_free(&f->al, &au.out);
    if (!*out) return C3D_ERR_NOMEM;
    *count = n;
    return C3D_OK;
}
