/* The file model: counts, rates, storage, labels and analog scaling resolved
 * from the parameters (the master copy) with the header as the fallback. */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static bool first_uint(const c3d_file *f, const char *g, const char *n, uint32_t *out)
{
    const c3d_param *p = c3d__param(f, g, n);
    return p && c3d_param_uint(p, 0, out) == C3D_OK;
}

static bool first_double(const c3d_file *f, const char *g, const char *n, double *out)
{
    const c3d_param *p = c3d__param(f, g, n);
    return p && c3d_param_double(p, 0, out) == C3D_OK && isfinite(*out);
}

static uint64_t param_offset(const c3d_file *f, const char *g, const char *n)
{
    const c3d_param *p = c3d__param(f, g, n);
    return p ? p->offset : 0;
}

/* Visits NAME, NAME2, NAME3 ... in order while they exist. */
typedef c3d_status (*continuation_fn)(c3d_file *f, const c3d_param *p, void *ctx);

static c3d_status each_continuation(c3d_file *f, const char *group, const char *name,
                                    continuation_fn fn, void *ctx)
{
    for (size_t k = 1; k <= C3D_MAX_CONTINUATIONS; k++) {
        const c3d_param *p = c3d__continuation(f, group, name, k);
        if (!p) break;
        c3d_status st = fn(f, p, ctx);
        if (st != C3D_OK) return st;
    }
    return C3D_OK;
}

/* ---- string lists ---------------------------------------------------------- */

typedef struct list_ctx {
    c3d_labels *out;
    size_t want;
} list_ctx;

static c3d_status append_strings(c3d_file *f, const c3d_param *p, void *vctx)
{
    list_ctx *ctx = vctx;
    if (p->type != C3D_TYPE_CHAR) return C3D_OK;
    for (size_t i = 0; i < p->elements && ctx->out->count < ctx->want; i++) {
        ctx->out->items[ctx->out->count] =
            c3d__strndup(&f->al, p->strings[i], strlen(p->strings[i]));
        if (!ctx->out->items[ctx->out->count]) return C3D_ERR_NOMEM;
        ctx->out->count++;
    }
    return C3D_OK;
}

/* A set of labels compared case-insensitively (open addressing): finding
 * repeats must stay linear, a file may declare C3D_MAX_COUNT labels. */
typedef struct label_set {
    const char **slots;
    unsigned *next; /* per slot: the next _k suffix to try for that label */
    size_t cap;
} label_set;

/* Adds s; false when an equal label is already there. */
static bool set_add(label_set *set, const char *s)
{
    size_t i = (size_t)(c3d__hash_nocase(s) & (set->cap - 1));
    while (set->slots[i]) {
        if (c3d__strcaseeq(set->slots[i], s)) return false;
        i = (i + 1) & (set->cap - 1);
    }
    set->slots[i] = s;
    return true;
}

/* Slot of s, or cap when absent. */
static size_t set_find(const label_set *set, const char *s)
{
    size_t i = (size_t)(c3d__hash_nocase(s) & (set->cap - 1));
    for (; set->slots[i]; i = (i + 1) & (set->cap - 1))
        if (c3d__strcaseeq(set->slots[i], s)) return i;
    return set->cap;
}

/* A label equal to an earlier one becomes LABEL_2, LABEL_3... */
static c3d_status suffix_duplicates(c3d_file *f, c3d_labels *l, const char *group, const char *name)
{
    label_set set = {NULL, NULL, 16};
    while (set.cap < 2 * l->count + 2) set.cap *= 2;
    set.slots = c3d__calloc(&f->al, set.cap, sizeof *set.slots);
    set.next = c3d__calloc(&f->al, set.cap, sizeof *set.next);
    if (!set.slots || !set.next) {
        c3d__free(&f->al, set.slots);
        c3d__free(&f->al, set.next);
        return C3D_ERR_NOMEM;
    }
    /* pass 1: the first of each name keeps it */
    bool *repeat = c3d__calloc(&f->al, l->count ? l->count : 1, sizeof *repeat);
    if (!repeat) {
        c3d__free(&f->al, set.slots);
        c3d__free(&f->al, set.next);
        return C3D_ERR_NOMEM;
    }
    size_t renamed = 0;
    for (size_t i = 0; i < l->count; i++)
        if (!set_add(&set, l->items[i])) {
            repeat[i] = true;
            renamed++;
        }
    c3d_status st = C3D_OK;
    for (size_t i = 0; i < l->count && renamed && st == C3D_OK; i++) {
        if (!repeat[i]) continue;
        char buf[300];
        /* each label remembers its last suffix: n repeats cost n probes */
        size_t base = set_find(&set, l->items[i]);
        unsigned k = base < set.cap && set.next[base] ? set.next[base] : 2;
        for (;; k++) {
            snprintf(buf, sizeof buf, "%s_%u", l->items[i], k);
            if (set_find(&set, buf) == set.cap) break;
        }
        if (base < set.cap) set.next[base] = k + 1;
        char *d = c3d__strndup(&f->al, buf, strlen(buf));
        if (!d) {
            st = C3D_ERR_NOMEM;
            break;
        }
        c3d__free(&f->al, l->items[i]);
        l->items[i] = d;
        set_add(&set, d); /* at most count entries: the table stays half empty */
    }
    c3d__free(&f->al, set.slots);
    c3d__free(&f->al, set.next);
    c3d__free(&f->al, repeat);
    if (st == C3D_OK && renamed)
        c3d__diag(f, C3D_DIAG_DUPLICATE, param_offset(f, group, name),
                  "%s:%s: %zu repeated label(s) given a _2, _3... suffix", group, name, renamed);
    return st;
}

/* Joins GROUP:NAME, NAME2... into exactly `want` strings; missing ones get
 * `fallback` (NULL: ""), numbered from 1. Returns the count found in file. */
static c3d_status build_list(c3d_file *f, c3d_labels *out, const char *group, const char *name,
                             size_t want, const char *fallback, size_t *found)
{
    out->items = c3d__calloc(&f->al, want ? want : 1, sizeof *out->items);
    if (!out->items) return C3D_ERR_NOMEM;
    out->count = 0;
    list_ctx ctx = {out, want};
    c3d_status st = each_continuation(f, group, name, append_strings, &ctx);
    if (st != C3D_OK) return st;
    *found = out->count;
    out->count = want; /* slots beyond those found are NULL until filled */
    size_t generated = 0;
    for (size_t i = 0; i < want; i++) {
        if (out->items[i] && out->items[i][0]) continue;
        char buf[32] = "";
        if (fallback) snprintf(buf, sizeof buf, "%s%zu", fallback, i + 1);
        c3d__free(&f->al, out->items[i]);
        out->items[i] = c3d__strndup(&f->al, buf, strlen(buf));
        if (!out->items[i]) return C3D_ERR_NOMEM;
        if (fallback) generated++;
    }
    if (fallback) { /* labels are lookup keys: make repeated ones unique */
        c3d_status dst = suffix_duplicates(f, out, group, name);
        if (dst != C3D_OK) return dst;
    }
    if (generated)
        c3d__diag(f, C3D_DIAG_LABEL_GENERATED, param_offset(f, group, name),
                  "%s:%s: %zu of %zu labels missing or blank; named %s<n>", group, name, generated,
                  want, fallback);
    return C3D_OK;
}

static void free_list(const c3d_alloc *al, c3d_labels *l)
{
    if (l->items)
        for (size_t i = 0; i < l->count; i++) c3d__free(al, l->items[i]);
    c3d__free(al, l->items);
    l->items = NULL;
    l->count = 0;
}

/* ---- number lists ---------------------------------------------------------- */

typedef struct num_ctx {
    double *out;
    size_t count, want;
    bool unsigned16;
} num_ctx;

static c3d_status append_numbers(c3d_file *f, const c3d_param *p, void *vctx)
{
    (void)f;
    num_ctx *ctx = vctx;
    for (size_t i = 0; i < p->elements && ctx->count < ctx->want; i++) {
        double v;
        if (ctx->unsigned16) {
            uint32_t u;
            if (c3d_param_uint(p, i, &u) == C3D_OK)
                v = u;
            else if (c3d_param_double(p, i, &v) != C3D_OK)
                return C3D_OK;
        } else if (c3d_param_double(p, i, &v) != C3D_OK) {
            return C3D_OK; /* char parameter: ignored, padded below */
        }
        ctx->out[ctx->count++] = v;
    }
    return C3D_OK;
}

static c3d_status build_numbers(c3d_file *f, double **out, const char *name, size_t want,
                                double pad, bool unsigned16)
{
    *out = c3d__calloc(&f->al, want ? want : 1, sizeof **out);
    if (!*out) return C3D_ERR_NOMEM;
    num_ctx ctx = {*out, 0, want, unsigned16};
    c3d_status st = each_continuation(f, "ANALOG", name, append_numbers, &ctx);
    if (st != C3D_OK) return st;
    if (ctx.count < want) {
        c3d__diag(f, C3D_DIAG_MISSING_PARAM, param_offset(f, "ANALOG", name),
                  "ANALOG:%s has %zu of %zu channel values; the rest taken as %g", name, ctx.count,
                  want, pad);
        for (size_t i = ctx.count; i < want; i++) (*out)[i] = pad;
    }
    return C3D_OK;
}

/* Spec 5: without ANALOG:FORMAT, 16-bit data may still be offset binary.
 * Signed data with every zero offset beyond half of full scale make no
 * sense; offsets like 32767 and -32768 (0x8000) are mid-scale unsigned. */
typedef struct mid_ctx {
    size_t count;
    bool mid;
} mid_ctx;

static c3d_status check_mid_scale(c3d_file *f, const c3d_param *p, void *vctx)
{
    (void)f;
    mid_ctx *ctx = vctx;
    for (size_t i = 0; i < p->elements; i++) {
        double v;
        if (c3d_param_double(p, i, &v) != C3D_OK || fabs(v) < 16384.0) ctx->mid = false;
        ctx->count++;
    }
    return C3D_OK;
}

static bool offsets_mid_scale(c3d_file *f)
{
    size_t a = f->info.analog_channels;
    if (!a || !c3d__param(f, "ANALOG", "OFFSET")) return false;
    mid_ctx ctx = {0, true};
    each_continuation(f, "ANALOG", "OFFSET", check_mid_scale, &ctx);
    return ctx.mid && ctx.count >= a;
}

/* ---- counts and rates ------------------------------------------------------ */

/* (C3D_MAX_COUNT: beyond it, the per-point and per-channel state would
 * follow a count no file of this format holds) */
static uint32_t resolve_u16(c3d_file *f, const char *g, const char *n, uint32_t header_value,
                            const char *what, uint64_t header_offset)
{
    uint32_t v;
    bool have = first_uint(f, g, n, &v);
    if (have && v > C3D_MAX_COUNT) {
        c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, g, n),
                  "%s:%s is %u, more than a 16-bit count; header %s %u used", g, n, v, what,
                  header_value);
        return header_value;
    }
    if (have) {
        if (v != header_value)
            c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, param_offset(f, g, n),
                      "%s:%s is %u but the header %s is %u; parameter used", g, n, v, what,
                      header_value);
        return v;
    }
    c3d__diag(f, C3D_DIAG_MISSING_PARAM, header_offset, "%s:%s missing; header %s %u used", g, n,
              what, header_value);
    return header_value;
}

static void resolve_scale(c3d_file *f)
{
    double s;
    double h = f->header.scale;
    if (first_double(f, "POINT", "SCALE", &s) && s != 0.0) {
        if ((float)s != f->header.scale)
            c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, param_offset(f, "POINT", "SCALE"),
                      "POINT:SCALE is %g but the header copy is %g; parameter used", s, h);
    } else {
        c3d__diag(f, C3D_DIAG_MISSING_PARAM, 12, "POINT:SCALE missing or zero; header %g used", h);
        s = h;
    }
    if (s == 0 || !isfinite(s)) {
        /* a zero factor would erase every coordinate: read the stored
         * integers as they are */
        c3d__diag(f, C3D_DIAG_BAD_VALUE, 12, "POINT:SCALE and its header copy are 0; 1.0 used");
        s = 1.0;
    }
    f->info.point_scale = s;
    f->info.storage = s < 0 ? C3D_STORAGE_FLOAT : C3D_STORAGE_INT;
}

/* A usable data start lies after the parameter block and inside the file. */
static bool data_start_ok(const c3d_file *f, uint32_t ds)
{
    return ds > f->header.parameter_block && (uint64_t)(ds - 1) * C3D_BLOCK <= f->file_size;
}

static void resolve_data_start(c3d_file *f)
{
    uint32_t ds = 0, hs = f->header.data_start;
    uint64_t at = param_offset(f, "POINT", "DATA_START");
    if (!first_uint(f, "POINT", "DATA_START", &ds)) {
        c3d__diag(f, C3D_DIAG_MISSING_PARAM, 16, "POINT:DATA_START missing; header value %u used",
                  hs);
        ds = hs;
    } else if (ds == 0) {
        c3d__diag(f, C3D_DIAG_BAD_VALUE, at, "POINT:DATA_START is 0; header value %u used", hs);
        ds = hs;
    } else if (ds != hs) {
        if (!data_start_ok(f, ds) && data_start_ok(f, hs)) {
            c3d__diag(f, C3D_DIAG_BAD_VALUE, at,
                      "POINT:DATA_START %u cannot be the data block; header value %u used", ds, hs);
            ds = hs;
        } else {
            c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, at,
                      "POINT:DATA_START is %u but the header says %u; parameter used", ds, hs);
        }
    }
    if (ds <= f->header.parameter_block) {
        /* neither copy can be the data block (0, or the header itself): the
         * data would follow the parameter section */
        uint32_t after =
            f->header.parameter_block + (f->parameter_blocks ? f->parameter_blocks : 1);
        c3d__diag(f, C3D_DIAG_BAD_VALUE, at ? at : 16,
                  "data start block %u is not after the parameters; block %u used", ds, after);
        ds = after;
    }
    f->info.data_start = ds;
}

/* Samples per channel per frame: ANALOG:RATE / POINT:RATE when integral,
 * else the header's word 10, else header word 3 / channels. */
static uint32_t resolve_samples_per_frame(c3d_file *f, uint32_t channels)
{
    const c3d_header *h = &f->header;
    uint32_t from_header = h->analog_per_frame;
    if (!from_header && channels) from_header = h->analog_words / channels;
    double ar, pr;
    if (channels && first_double(f, "ANALOG", "RATE", &ar) &&
        first_double(f, "POINT", "RATE", &pr) && pr > 0 && ar > 0) {
        double r = ar / pr, n = floor(r + 0.5);
        if (n >= 1 && n <= C3D_MAX_COUNT && fabs(r - n) <= 1e-4 * n) {
            if ((uint32_t)n != from_header)
                c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, param_offset(f, "ANALOG", "RATE"),
                          "ANALOG:RATE / POINT:RATE = %u samples per frame, header says %u; "
                          "parameters used",
                          (unsigned)n, from_header);
            return (uint32_t)n;
        }
        c3d__diag(
            f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", "RATE"),
            "ANALOG:RATE / POINT:RATE = %g is not an integer; header's %u samples per frame used",
            r, from_header);
    }
    return from_header;
}

/* A rate a capture can have.  The spec names no limits; 1e-3..1e6 Hz
 * spans slow sensors to fast analog boards, and keeps 0, negative and
 * absurd values (1e-30, 1e30) from placing events and times. */
static bool plausible_rate(double r)
{
    return isfinite(r) && r >= 1e-3 && r <= 1e6;
}

/* POINT:RATE, checked against its header copy (word 11-12, a float). */
static void resolve_point_rate(c3d_file *f)
{
    double r, h = (double)f->header.frame_rate;
    uint64_t at = param_offset(f, "POINT", "RATE");
    if (!first_double(f, "POINT", "RATE", &r)) {
        f->info.point_rate = h;
        if (at)
            c3d__diag(f, C3D_DIAG_BAD_VALUE, at,
                      "POINT:RATE is not a finite number; header rate %g used", h);
        else
            c3d__diag(f, C3D_DIAG_MISSING_PARAM, 20, "POINT:RATE missing; header rate %g used", h);
        if (!plausible_rate(h))
            c3d__diag(f, C3D_DIAG_BAD_VALUE, 20, "header frame rate %g is not a usable rate", h);
        return;
    }
    f->info.point_rate = r;
    if (!plausible_rate(r)) {
        if (plausible_rate(h)) f->info.point_rate = h;
        c3d__diag(f, C3D_DIAG_BAD_VALUE, at,
                  plausible_rate(h)
                      ? "POINT:RATE is %g Hz, not a usable rate; header rate %g used"
                      : "POINT:RATE is %g Hz and the header rate %g; neither is a usable "
                        "rate, POINT:RATE kept",
                  r, h);
    } else if ((float)r != f->header.frame_rate) {
        c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, 20,
                  "header frame rate %g disagrees with POINT:RATE %g; parameter used", h, r);
    }
}

static void resolve_rates(c3d_file *f)
{
    double r;
    resolve_point_rate(f);
    if (first_double(f, "ANALOG", "RATE", &r) && (plausible_rate(r) || !f->info.analog_channels)) {
        f->info.analog_rate = r;
    } else if (c3d__param(f, "ANALOG", "RATE") && f->info.analog_channels) {
        f->info.analog_rate = f->info.point_rate * f->info.samples_per_frame;
        c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", "RATE"),
                  "ANALOG:RATE is not a usable rate; %g Hz from the point rate used",
                  f->info.analog_rate);
    } else {
        f->info.analog_rate = f->info.point_rate * f->info.samples_per_frame;
        if (f->info.analog_channels)
            c3d__diag(f, C3D_DIAG_MISSING_PARAM, 0,
                      "ANALOG:RATE missing; %g Hz from the point rate used", f->info.analog_rate);
    }
}

/* TRIAL:ACTUAL_*_FIELD: two int16 words, low word first, one uint32. */
static bool trial_field(const c3d_file *f, const char *name, uint32_t *out)
{
    const c3d_param *p = c3d__param(f, "TRIAL", name);
    uint32_t lo, hi;
    if (!p || p->type != C3D_TYPE_INT16 || p->elements < 2) return false;
    if (c3d_param_uint(p, 0, &lo) != C3D_OK || c3d_param_uint(p, 1, &hi) != C3D_OK) return false;
    *out = lo | (hi << 16);
    return true;
}

/* POINT:LONG_FRAMES: a float (C-Motion), or two int16 words forming a uint32. */
static bool long_frames(const c3d_file *f, double *out)
{
    const c3d_param *p = c3d__param(f, "POINT", "LONG_FRAMES");
    uint32_t lo, hi;
    if (!p || p->type == C3D_TYPE_CHAR) return false;
    if (p->type == C3D_TYPE_INT16 && p->elements >= 2 && c3d_param_uint(p, 0, &lo) == C3D_OK &&
        c3d_param_uint(p, 1, &hi) == C3D_OK) {
        *out = (double)(lo | (hi << 16));
        return true;
    }
    return c3d_param_double(p, 0, out) == C3D_OK && *out >= 0 && *out <= 4294967295.0;
}

/* TRIAL:ACTUAL_START_FIELD / END_FIELD, when both are there, name the
 * frames first_frame..first_frame + frames - 1 (they decide only for
 * C3D_MAX_COUNT frames): frame 0, an end before the start or another range is
 * diagnosed; the fields are then not used. */
static void check_trial(c3d_file *f, uint32_t frames)
{
    uint32_t start, end;
    if (!trial_field(f, "ACTUAL_START_FIELD", &start) || !trial_field(f, "ACTUAL_END_FIELD", &end))
        return;
    uint64_t at = param_offset(f, "TRIAL", "ACTUAL_START_FIELD");
    if (start == 0 || end < start)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, at,
                  "TRIAL:ACTUAL_START_FIELD..END_FIELD %u..%u is no frame "
                  "range; not used",
                  start, end);
    else if (frames != C3D_MAX_COUNT && (start != f->info.first_frame || end - start + 1 != frames))
        c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, at,
                  "TRIAL fields %u..%u disagree with frames %u..%u; "
                  "not used",
                  start, end, f->info.first_frame,
                  (uint32_t)(f->info.first_frame + (frames ? frames - 1 : 0)));
}

static void resolve_frames(c3d_file *f)
{
    const c3d_header *h = &f->header;
    uint32_t frames, start = 0, end = 0;
    double lf;
    f->info.first_frame = h->first_frame;
    if (!first_uint(f, "POINT", "FRAMES", &frames)) {
        frames =
            h->last_frame >= h->first_frame ? (uint32_t)(h->last_frame - h->first_frame + 1) : 0;
        c3d__diag(f, C3D_DIAG_MISSING_PARAM,
                  param_offset(f, "POINT", "FRAMES") ? param_offset(f, "POINT", "FRAMES") : 6,
                  "POINT:FRAMES missing or unusable; header range %u..%u used", h->first_frame,
                  h->last_frame);
    }
    if (frames == C3D_MAX_COUNT) {
        bool have_trial = trial_field(f, "ACTUAL_START_FIELD", &start) &&
                          trial_field(f, "ACTUAL_END_FIELD", &end) && end >= start;
        if (long_frames(f, &lf)) {
            frames = (uint32_t)lf;
            if (have_trial && end - start + 1 != frames)
                c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "POINT", "LONG_FRAMES"),
                          "POINT:LONG_FRAMES %u and TRIAL fields %u..%u disagree; LONG_FRAMES used",
                          frames, start, end);
        } else if (have_trial) {
            frames = end - start + 1;
        }
        if (have_trial) f->info.first_frame = start;
    }
    check_trial(f, frames);
    f->info.frames_declared = frames;
}

/* A NaN or infinite OFFSET or SCALE makes every physical value of its
 * channel NaN: diagnosed once per parameter; the value is kept as stored
 * (the raw samples stay readable, c3d_audit names the channels). */
static void note_nonfinite(c3d_file *f, const double *v, size_t n, const char *name)
{
    size_t bad = 0, first = 0;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]) && bad++ == 0) first = i;
    if (bad)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", name),
                  "ANALOG:%s has %zu value(s) that are not finite numbers (first: channel %zu); "
                  "their physical values are NaN",
                  name, bad, first + 1);
}

/* ANALOG:BITS is an ADC's resolution: 0, 1 or more than 32 bits is none
 * (the audit then works as without BITS). */
static void check_bits(c3d_file *f)
{
    const c3d_param *b = c3d__param(f, "ANALOG", "BITS");
    double bits;
    if (!b || !f->info.analog_channels || c3d_param_double(b, 0, &bits) != C3D_OK) return;
    if (!(bits >= 2 && bits <= 32))
        c3d__diag(f, C3D_DIAG_BAD_VALUE, b->offset,
                  "ANALOG:BITS is %g, not an ADC resolution (2..32); ignored", bits);
}

static c3d_status resolve_analog(c3d_file *f)
{
    const char *fmt = NULL;
    const c3d_param *p = c3d__param(f, "ANALOG", "FORMAT");
    if (p) fmt = c3d_param_string(p, 0);
    bool declared = fmt && c3d__strcaseeq(fmt, "UNSIGNED");
    /* decided once, when the file is read: a later OFFSET edit must not
     * change how every other channel is read */
    bool first_time = !f->format_decided;
    f->format_decided = true;
    if (first_time) f->inferred_unsigned = !p && offsets_mid_scale(f);
    if (first_time && f->inferred_unsigned)
        c3d__diag(
            f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", "OFFSET"),
            "ANALOG:FORMAT missing; every ANALOG:OFFSET sits at 16-bit mid-scale, so the data "
            "are taken as UNSIGNED (offset binary) and OFFSET read unsigned");
    f->info.analog_format =
        declared || f->inferred_unsigned ? C3D_ANALOG_UNSIGNED : C3D_ANALOG_SIGNED;
    double g;
    const c3d_param *gp = c3d__param(f, "ANALOG", "GEN_SCALE");
    f->info.gen_scale = 1.0;
    bool have_gen = first_double(f, "ANALOG", "GEN_SCALE", &g);
    if (have_gen && (g != 0.0 || !f->info.analog_channels))
        f->info.gen_scale = g; /* 0 with no channels scales nothing */
    else if (have_gen)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, gp->offset,
                  "ANALOG:GEN_SCALE is 0: every physical value would be 0; 1.0 used");
    else if (gp)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, gp->offset,
                  "ANALOG:GEN_SCALE is not a finite number; 1.0 used");
    else if (f->info.analog_channels)
        c3d__diag(f, C3D_DIAG_MISSING_PARAM, 0, "ANALOG:GEN_SCALE missing; 1.0 used");
    size_t a = f->info.analog_channels;
    bool uns = f->info.analog_format == C3D_ANALOG_UNSIGNED;
    /* Some writers spell the parameter ANALOG:OFFSETS. */
    const char *offset_name = "OFFSET";
    if (!c3d__param(f, "ANALOG", "OFFSET") && c3d__param(f, "ANALOG", "OFFSETS")) {
        offset_name = "OFFSETS";
        c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", "OFFSETS"),
                  "ANALOG:OFFSET missing; ANALOG:OFFSETS used in its place");
    }
    c3d_status st = build_numbers(f, &f->analog_offset, offset_name, a, 0.0, uns);
    if (st == C3D_OK) st = build_numbers(f, &f->analog_scale, "SCALE", a, 1.0, false);
    if (st == C3D_OK) {
        note_nonfinite(f, f->analog_offset, a, offset_name);
        note_nonfinite(f, f->analog_scale, a, "SCALE");
        check_bits(f);
    }
    return st;
}

static c3d_status resolve_labels(c3d_file *f)
{
    size_t found, p = f->info.points, a = f->info.analog_channels;
    c3d_status st = build_list(f, &f->point_labels, "POINT", "LABELS", p, "POINT", &found);
    if (st == C3D_OK)
        st = build_list(f, &f->point_descriptions, "POINT", "DESCRIPTIONS", p, NULL, &found);
    if (st == C3D_OK)
        st = build_list(f, &f->analog_labels, "ANALOG", "LABELS", a, "ANALOG", &found);
    if (st == C3D_OK)
        st = build_list(f, &f->analog_descriptions, "ANALOG", "DESCRIPTIONS", a, NULL, &found);
    if (st == C3D_OK) st = build_list(f, &f->analog_units, "ANALOG", "UNITS", a, NULL, &found);
    if (st != C3D_OK) return st;
    const c3d_param *u = c3d__param(f, "POINT", "UNITS");
    const char *units = u ? c3d_param_string(u, 0) : NULL;
    f->point_units = c3d__strndup(&f->al, units ? units : "", units ? strlen(units) : 0);
    return f->point_units ? C3D_OK : C3D_ERR_NOMEM;
}

static bool frame_size(const c3d_file *f, uint32_t points, size_t *bytes)
{
    size_t words, analog;
    size_t word = f->info.storage == C3D_STORAGE_FLOAT ? 4 : 2;
    return c3d__mul_size(f->info.analog_channels, f->info.samples_per_frame, &analog) &&
           c3d__add_size((size_t)points * 4, analog, &words) && c3d__mul_size(words, word, bytes);
}

static uint64_t frames_that_fit(const c3d_file *f, uint32_t points)
{
    size_t bytes;
    uint64_t off = (uint64_t)(f->info.data_start ? f->info.data_start - 1 : 0) * C3D_BLOCK;
    if (!frame_size(f, points, &bytes) || bytes == 0 || off > f->file_size) return 0;
    return (f->file_size - off) / bytes;
}

/* The header's frame range against POINT:FRAMES: a first frame after the
 * last is diagnosed (the count then comes from POINT:FRAMES alone); a
 * POINT:FRAMES below the header's range while the data section holds the
 * whole range would drop frames that are there (a writer that did not
 * update it): the range is taken, as the point count is arbitrated. */
static void arbitrate_frames(c3d_file *f)
{
    const c3d_header *h = &f->header;
    uint32_t declared = f->info.frames_declared;
    if (h->last_frame < h->first_frame) {
        c3d__diag(f, C3D_DIAG_BAD_VALUE, 6, "header first frame %u is after its last frame %u",
                  h->first_frame, h->last_frame);
        return;
    }
    uint32_t range = h->last_frame - h->first_frame + 1;
    if (declared >= range || declared == C3D_MAX_COUNT || f->info.first_frame != h->first_frame ||
        !c3d__param(f, "POINT", "FRAMES"))
        return;
    if (frames_that_fit(f, f->info.points) >= range) {
        f->info.frames_declared = range;
        c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, param_offset(f, "POINT", "FRAMES"),
                  "POINT:FRAMES is %u but the header says frames %u..%u and the data section "
                  "holds them; header range used",
                  declared, h->first_frame, h->last_frame);
    }
}

/* POINT:USED and header word 2 disagree: take the one the data section
 * length supports (parameters first). */
static void arbitrate_points(c3d_file *f)
{
    uint32_t param = f->info.points, header = f->header.points;
    uint32_t frames = f->info.frames_declared;
    if (param == header || !c3d__param(f, "POINT", "USED")) return;
    if (frames_that_fit(f, param) < frames && frames_that_fit(f, header) >= frames) {
        f->info.points = header;
        c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, param_offset(f, "POINT", "USED"),
                  "POINT:USED %u does not fit the data section, header's %u points do; header used",
                  param, header);
    }
}

c3d_status c3d__update_frame_bytes(c3d_file *f)
{
    return frame_size(f, f->info.points, &f->frame_bytes) ? C3D_OK : C3D_ERR_TOO_LARGE;
}

static c3d_status compute_frame_bytes(c3d_file *f, c3d_error *err)
{
    if (!frame_size(f, f->info.points, &f->frame_bytes))
        return c3d__fail(err, C3D_ERR_TOO_LARGE, "frame size overflows", 0, NULL);
    f->data_offset = (uint64_t)(f->info.data_start ? f->info.data_start - 1 : 0) * C3D_BLOCK;
    return C3D_OK;
}

c3d_status c3d__build_model(c3d_file *f, c3d_error *err)
{
    const c3d_header *h = &f->header;
    c3d_info *in = &f->info;
    in->processor = f->processor;
    in->parameter_block = h->parameter_block;
    in->parameter_blocks = f->parameter_blocks;
    in->file_size = f->file_size;
    in->points = resolve_u16(f, "POINT", "USED", h->points, "point count", 2);
    uint32_t channels;
    bool have_channels = first_uint(f, "ANALOG", "USED", &channels);
    if (have_channels && channels <= C3D_MAX_COUNT) {
        in->analog_channels = channels;
    } else {
        in->analog_channels = h->analog_per_frame ? h->analog_words / h->analog_per_frame : 0;
        if (have_channels)
            c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "ANALOG", "USED"),
                      "ANALOG:USED is %u, more than a 16-bit count; %u channels from the header",
                      channels, in->analog_channels);
        else
            c3d__diag(f, C3D_DIAG_MISSING_PARAM, 4,
                      "ANALOG:USED missing; %u channels from the header", in->analog_channels);
    }
    in->samples_per_frame = resolve_samples_per_frame(f, in->analog_channels);
    if (in->analog_channels &&
        (uint64_t)in->analog_channels * in->samples_per_frame != h->analog_words &&
        (uint64_t)in->analog_channels * in->samples_per_frame <= C3D_MAX_COUNT)
        c3d__diag(f, C3D_DIAG_HEADER_MISMATCH, 4,
                  "header says %u analog samples per frame, parameters give %u x %u",
                  h->analog_words, in->analog_channels, in->samples_per_frame);
    resolve_scale(f);
    resolve_data_start(f);
    resolve_rates(f);
    resolve_frames(f);
    arbitrate_points(f);
    arbitrate_frames(f);
    uint32_t fp;
    in->force_plates = first_uint(f, "FORCE_PLATFORM", "USED", &fp) ? fp : 0;
    if (in->force_plates > C3D_MAX_COUNT) {
        c3d__diag(f, C3D_DIAG_BAD_VALUE, param_offset(f, "FORCE_PLATFORM", "USED"),
                  "FORCE_PLATFORM:USED is %u, more than a 16-bit count; no plates taken",
                  in->force_plates);
        in->force_plates = 0;
    }
    c3d_status st = resolve_analog(f);
    if (st == C3D_OK) st = resolve_labels(f);
    if (st != C3D_OK) return c3d__fail(err, st, NULL, 0, NULL);
    return compute_frame_bytes(f, err);
}

void c3d__free_model(c3d_file *f)
{
    free_list(&f->al, &f->point_labels);
    free_list(&f->al, &f->point_descriptions);
    free_list(&f->al, &f->analog_labels);
    free_list(&f->al, &f->analog_descriptions);
    free_list(&f->al, &f->analog_units);
    c3d__free(&f->al, f->point_units);
    c3d__free(&f->al, f->analog_offset);
    c3d__free(&f->al, f->analog_scale);
    f->point_units = NULL;
    f->analog_offset = f->analog_scale = NULL;
}

/* The parts of the handle the model owns, moved aside while a new model is
 * built: an edit that runs out of memory leaves the old one in place. */
typedef struct model_state {
    c3d_labels point_labels, point_descriptions, analog_labels, analog_descriptions, analog_units;
    char *point_units;
    double *analog_offset, *analog_scale;
    c3d_info info;
    c3d_vec events;
} model_state;

static void take_model(c3d_file *f, model_state *m)
{
    m->point_labels = f->point_labels;
    m->point_descriptions = f->point_descriptions;
    m->analog_labels = f->analog_labels;
    m->analog_descriptions = f->analog_descriptions;
    m->analog_units = f->analog_units;
    m->point_units = f->point_units;
    m->analog_offset = f->analog_offset;
    m->analog_scale = f->analog_scale;
    m->info = f->info;
    m->events = f->events;
    memset(&f->point_labels, 0, sizeof f->point_labels);
    memset(&f->point_descriptions, 0, sizeof f->point_descriptions);
    memset(&f->analog_labels, 0, sizeof f->analog_labels);
    memset(&f->analog_descriptions, 0, sizeof f->analog_descriptions);
    memset(&f->analog_units, 0, sizeof f->analog_units);
    f->point_units = NULL;
    f->analog_offset = f->analog_scale = NULL;
    memset(&f->events, 0, sizeof f->events);
}

static void put_model(c3d_file *f, model_state *m)
{
    f->point_labels = m->point_labels;
    f->point_descriptions = m->point_descriptions;
    f->analog_labels = m->analog_labels;
    f->analog_descriptions = m->analog_descriptions;
    f->analog_units = m->analog_units;
    f->point_units = m->point_units;
    f->analog_offset = m->analog_offset;
    f->analog_scale = m->analog_scale;
    f->info = m->info;
    f->events = m->events;
}

c3d_status c3d__refresh_model(c3d_file *f)
{
    model_state old;
    take_model(f, &old);
    f->quiet = true;
    resolve_rates(f);
    c3d_status st = resolve_analog(f);
    if (st == C3D_OK) st = resolve_labels(f);
    f->quiet = false;
    if (st == C3D_OK) st = c3d__collect_events(f);
    if (st != C3D_OK) { /* keep the model the handle had */
        c3d__free_model(f);
        c3d__free_events(f);
        put_model(f, &old);
        return st;
    }
    model_state done;
    take_model(f, &done);
    put_model(f, &old);
    c3d__free_model(f);
    c3d__free_events(f);
    put_model(f, &done);
    uint32_t fp;
    f->info.force_plates = first_uint(f, "FORCE_PLATFORM", "USED", &fp) ? fp : 0;
    if (f->analog_phys) c3d__compute_physical(f, f->analog_phys); /* made before: kept up to date */
    return C3D_OK;
}

/* ---- public accessors ------------------------------------------------------ */

c3d_status c3d_file_info(const c3d_file *f, c3d_info *info)
{
    if (!f || !info) return C3D_ERR_INVALID_ARG;
    *info = f->info;
    return C3D_OK;
}

/* Entry i of a list for `count` items.  After an edit that ran out of
 * memory the list may be shorter than the count; those entries read "". */
static const char *list_at(const c3d_labels *l, size_t i, size_t count)
{
    if (i < l->count && l->items[i]) return l->items[i];
    return i < count ? "" : NULL;
}

const char *c3d_point_label(const c3d_file *f, size_t i)
{
    return f ? list_at(&f->point_labels, i, f->info.points) : NULL;
}
const char *c3d_point_description(const c3d_file *f, size_t i)
{
    return f ? list_at(&f->point_descriptions, i, f->info.points) : NULL;
}
const char *c3d__length_units(const c3d_file *f)
{
    return f ? (f->point_units ? f->point_units : "") : NULL;
}
const char *c3d_analog_label(const c3d_file *f, size_t i)
{
    return f ? list_at(&f->analog_labels, i, f->info.analog_channels) : NULL;
}
const char *c3d_analog_description(const c3d_file *f, size_t i)
{
    return f ? list_at(&f->analog_descriptions, i, f->info.analog_channels) : NULL;
}
const char *c3d_analog_unit(const c3d_file *f, size_t i)
{
    return f ? list_at(&f->analog_units, i, f->info.analog_channels) : NULL;
}

static long index_of(const c3d_labels *l, const char *label)
{
    if (!label) return -1;
    size_t n = strlen(label);
    while (n > 0 && label[n - 1] == ' ') n--;
    for (size_t i = 0; i < l->count; i++) {
        const char *s = l->items[i];
        if (strlen(s) != n) continue;
        size_t k = 0;
        while (k < n) {
            int a = (unsigned char)s[k], b = (unsigned char)label[k];
            if (a >= 'a' && a <= 'z') a -= 32;
            if (b >= 'a' && b <= 'z') b -= 32;
            if (a != b) break;
            k++;
        }
        if (k == n) return (long)i;
    }
    return -1;
}

long c3d_point_index(const c3d_file *f, const char *label)
{
    return f ? index_of(&f->point_labels, label) : -1;
}
long c3d_analog_index(const c3d_file *f, const char *label)
{
    return f ? index_of(&f->analog_labels, label) : -1;
}

/* index_of for every label of `want` at once: file's labels hashed (first
 * of equal ones kept), one probe sequence per label.  Steps are counted on
 * `file` (c3d__work_done). */
static c3d_status match_labels(const c3d_file *file, const c3d_labels *have, const c3d_labels *want,
                               long *out, size_t cap)
{
    size_t slots = 16, n = cap < want->count ? cap : want->count;
    while (slots < 2 * have->count + 2) {
        if (slots > SIZE_MAX / 4) return C3D_ERR_TOO_LARGE;
        slots *= 2;
    }
    long *table = c3d__malloc(&file->al, slots * sizeof *table);
    if (!table) return C3D_ERR_NOMEM;
    for (size_t i = 0; i < slots; i++) table[i] = -1;
    uint64_t steps = 0;
    for (size_t i = 0; i < have->count; i++) {
        size_t k = (size_t)c3d__hash_nocase(have->items[i]) & (slots - 1);
        for (; table[k] >= 0; k = (k + 1) & (slots - 1), steps++)
            if (c3d__strcaseeq(have->items[table[k]], have->items[i])) break;
        if (table[k] < 0) table[k] = (long)i;
        steps++;
    }
    for (size_t i = 0; i < n; i++) {
        size_t k = (size_t)c3d__hash_nocase(want->items[i]) & (slots - 1);
        out[i] = -1;
        for (; table[k] >= 0; k = (k + 1) & (slots - 1), steps++)
            if (c3d__strcaseeq(have->items[table[k]], want->items[i])) {
                out[i] = table[k];
                break;
            }
        steps++;
    }
    ((c3d_file *)(uintptr_t)file)->work += steps;
    c3d__free(&file->al, table);
    return C3D_OK;
}

c3d_status c3d_point_match(const c3d_file *file, const c3d_file *other, long *out, size_t cap)
{
    if (!file || !other || (!out && cap)) return C3D_ERR_INVALID_ARG;
    return match_labels(file, &file->point_labels, &other->point_labels, out, cap);
}

c3d_status c3d_analog_match(const c3d_file *file, const c3d_file *other, long *out, size_t cap)
{
    if (!file || !other || (!out && cap)) return C3D_ERR_INVALID_ARG;
    return match_labels(file, &file->analog_labels, &other->analog_labels, out, cap);
}
