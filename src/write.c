/* Serialising a handle into C3D bytes: header block, parameter section and
 * data section, in any of the six encodings.  With no edit and no change of
 * encoding the original bytes come back; otherwise the output is made
 * consistent (spec section 10). */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- output buffer --------------------------------------------------------- */

static bool ob_reserve(c3d_outbuf *o, size_t extra)
{
    size_t need;
    if (o->st != C3D_OK) return false;
    if (!c3d__add_size(o->len, extra, &need)) {
        o->st = C3D_ERR_TOO_LARGE;
        return false;
    }
    if (need <= o->cap) return true;
    size_t cap = o->cap ? o->cap : 4096;
    while (cap < need) cap = cap > SIZE_MAX / 2 ? need : cap * 2;
    uint8_t *p = c3d__handout_realloc(o->al, o->p, cap); /* c3d_save_memory hands it out */
    if (!p) {
        o->st = C3D_ERR_NOMEM;
        return false;
    }
    o->p = p;
    o->cap = cap;
    return true;
}

static uint8_t *ob_append(c3d_outbuf *o, size_t n)
{
    if (!ob_reserve(o, n)) return NULL;
    uint8_t *at = o->p + o->len;
    o->len += n;
    return at;
}

static void ob_put(c3d_outbuf *o, const void *data, size_t n)
{
    uint8_t *at = ob_append(o, n);
    if (at && n) memcpy(at, data, n);
}

static void ob_zero(c3d_outbuf *o, size_t n)
{
    uint8_t *at = ob_append(o, n);
    if (at && n) memset(at, 0, n);
}

static void ob_pad_block(c3d_outbuf *o)
{
    size_t rem = o->len % C3D_BLOCK;
    if (rem) ob_zero(o, C3D_BLOCK - rem);
}

/* ---- the plan: target encoding and layout ---------------------------------- */

typedef struct plan {
    c3d_processor proc;
    c3d_storage storage;
    double scale;        /* POINT:SCALE as written (negative for float) */
    bool same_encoding;  /* processor, storage and scale as read        */
    bool verbatim_word4; /* the word4 array holds the words to write    */
    bool use_exceptions; /* restore stored bytes decoding cannot give   */
    size_t frame_bytes;
    uint32_t param_block; /* 1-based first parameter block               */
    uint32_t data_start;
    uint32_t rotation_start; /* ROTATION:DATA_START: the block after the data */
} plan;

static c3d_status fail(c3d_error *err, c3d_status st, const char *msg, const char *param)
{
    return c3d__fail(err, st, msg, 0, param);
}

/* Largest residual of a valid point. */
static double max_residual(const c3d_file *f)
{
    double m = 0;
    size_t n = (size_t)f->info.frames * f->info.points;
    for (size_t i = 0; f->residuals && i < n; i++)
        if (f->residuals[i] > m) m = f->residuals[i];
    return m;
}

/* Most negative and most positive finite coordinate. */
static void coordinate_range(const c3d_file *f, double *lo, double *hi)
{
    *lo = *hi = 0;
    size_t n = (size_t)f->info.frames * f->info.points * 3;
    for (size_t i = 0; f->points && i < n; i++) {
        double v = f->points[i];
        if (!isfinite(v)) continue;
        if (v < *lo) *lo = v;
        if (v > *hi) *hi = v;
    }
}

static bool fits_int16(double lo, double hi, double s)
{
    return floor(hi / s + 0.5) <= 32767.0 && floor(lo / s + 0.5) >= -32768.0;
}

/* The data's extremes, computed only when a decision needs them (each is
 * a pass over every point). */
typedef struct extremes {
    const c3d_file *f;
    bool have_range, have_residual;
    double lo, hi, maxc, maxr;
} extremes;

static void need_range(extremes *e)
{
    if (e->have_range) return;
    coordinate_range(e->f, &e->lo, &e->hi);
    e->maxc = fmax(-e->lo, e->hi);
    e->have_range = true;
}

static double need_residual(extremes *e)
{
    if (!e->have_residual) e->maxr = max_residual(e->f);
    e->have_residual = true;
    return e->maxr;
}

/* Spec 4.2: SCALE ~ max|coordinate| / 32000 unless the caller fixes it;
 * an integer file keeps its own scale while the data fit. */
static c3d_status choose_scale(const c3d_file *f, const c3d_save_options *o, plan *pl,
                               c3d_error *err)
{
    double orig = fabs(f->info.point_scale);
    extremes e = {f, false, false, 0, 0, 0, 0};
    double s;
    if (o && o->point_scale > 0) {
        s = o->point_scale;
    } else if (pl->storage == C3D_STORAGE_INT) {
        bool keep = false;
        if (f->info.storage == C3D_STORAGE_INT && orig > 0) {
            need_range(&e);
            keep = fits_int16(e.lo, e.hi, orig);
        }
        if (!keep) need_range(&e);
        s = keep ? orig : e.maxc > 0 ? e.maxc / 32000.0 : orig > 0 ? orig : 1.0;
        /* the residual byte holds residual / |SCALE| up to 255: a scale too
         * fine for the largest residual would clip it */
        if (!keep && need_residual(&e) / 255.0 > s) s = e.maxr / 255.0;
    } else if (orig > 0) {
        s = orig;
    } else {
        need_range(&e);
        s = e.maxc > 0 ? e.maxc / 32000.0 : 1.0;
    }
    s = (double)(float)s; /* the file holds a float */
    if (!(s > 0) || !isfinite(s))
        return fail(err, C3D_ERR_ENCODE, "POINT:SCALE must be positive", "POINT:SCALE");
    if (pl->storage == C3D_STORAGE_INT) {
        need_range(&e);
        if (!fits_int16(e.lo, e.hi, s))
            return fail(err, C3D_ERR_ENCODE,
                        "point coordinates do not fit int16 at this POINT:SCALE", "POINT:SCALE");
    }
    if (!(f->info.storage == pl->storage && (float)s == (float)orig) &&
        floor(need_residual(&e) / s + 0.5) > 255.0)
        return fail(err, C3D_ERR_ENCODE, "residuals do not fit their byte at this POINT:SCALE",
                    "POINT:SCALE");
    pl->scale = pl->storage == C3D_STORAGE_FLOAT ? -s : s;
    return C3D_OK;
}

static c3d_status make_plan(const c3d_file *f, const c3d_save_options *o, plan *pl, c3d_error *err)
{
    memset(pl, 0, sizeof *pl);
    pl->proc = o && o->processor ? o->processor : f->processor;
    pl->storage = o && o->storage ? o->storage : f->info.storage;
    if (pl->proc < C3D_PROC_INTEL || pl->proc > C3D_PROC_MIPS ||
        (pl->storage != C3D_STORAGE_INT && pl->storage != C3D_STORAGE_FLOAT))
        return fail(err, C3D_ERR_INVALID_ARG, "unknown processor or storage in save options", NULL);
    c3d_status st = choose_scale(f, o, pl, err);
    if (st != C3D_OK) return st;
    pl->same_encoding = f->has_original && pl->proc == f->orig_processor &&
                        pl->storage == f->orig_storage && (float)pl->scale == (float)f->orig_scale;
    pl->verbatim_word4 = pl->storage == f->info.storage &&
                         (float)fabs(pl->scale) == (float)f->word4_scale &&
                         (pl->storage == C3D_STORAGE_INT || pl->proc == f->processor);
    pl->use_exceptions = pl->same_encoding && !f->edited_layout;
    size_t word = pl->storage == C3D_STORAGE_FLOAT ? 4 : 2, analog, words;
    if (!c3d__mul_size(f->info.analog_channels, f->info.samples_per_frame, &analog) ||
        !c3d__add_size((size_t)f->info.points * 4, analog, &words) ||
        !c3d__mul_size(words, word, &pl->frame_bytes))
        return fail(err, C3D_ERR_TOO_LARGE, "frame size overflows", NULL);
    return C3D_OK;
}

/* ---- number encoding --------------------------------------------------------- */

/* IEEE targets copy the bits (NaN payloads kept); DEC refuses what it cannot hold. */
static bool put_f32(uint8_t *p, float v, c3d_processor proc)
{
    if (proc != C3D_PROC_DEC && !isfinite(v)) {
        uint32_t u;
        memcpy(&u, &v, sizeof u);
        for (int i = 0; i < 4; i++) {
            int shift = proc == C3D_PROC_MIPS ? 8 * (3 - i) : 8 * i;
            p[i] = (uint8_t)(u >> shift);
        }
        return true;
    }
    return c3d_encode_f32(p, v, proc) == C3D_OK;
}

/* ---- data section ------------------------------------------------------------ */

/* The fourth word of point k as the file stores it, unless the point reads
 * invalid while that word says valid (NaN or infinite coordinates): then
 * the canonical invalid word, so that the written point stays invalid (a
 * lossless save puts the stored record back through the exceptions). */
/* Point k reads invalid (a negative fourth word, or NaN or infinite
 * coordinates): its coordinates are written as 0.  The residuals are made
 * before encoding (c3d__derive). */
static bool reads_invalid(const c3d_file *f, size_t k)
{
    return f->residuals[k] < 0;
}

static float verbatim_word4(const c3d_file *f, size_t k)
{
    float w = f->word4[k];
    if (reads_invalid(f, k) && c3d__word4_says_valid(w, f->info.storage) == 1) return -1.0f;
    return w;
}

static int16_t canonical_word4(const c3d_file *f, size_t k, double abs_scale)
{
    if (reads_invalid(f, k)) return -1;
    double r = floor(f->residuals[k] / abs_scale + 0.5);
    if (r > 255) r = 255;
    if (r < 0) r = 0;
    return (int16_t)(((f->cameras[k] & 0x7F) << 8) | (int)r);
}

typedef struct data_ctx {
    const c3d_file *f;
    const plan *pl;
    c3d_error *err;
    char where[96];
} data_ctx;

static c3d_status point_error(data_ctx *c, size_t fr, size_t p, const char *msg)
{
    (void)fr;
    snprintf(c->where, sizeof c->where, "POINT:LABELS %s", c3d_point_label(c->f, p));
    return fail(c->err, C3D_ERR_ENCODE, msg, c->where);
}

/* Whether the stored bytes at `offset` of the data are restored after
 * encoding (exceptions are kept in file order). */
static bool restored(const c3d_file *f, const plan *pl, uint64_t offset)
{
    if (!pl->use_exceptions) return false;
    const c3d_exception *e = f->exceptions.items;
    size_t lo = 0, hi = f->exceptions.count;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (e[mid].offset < offset)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < f->exceptions.count && e[lo].offset == offset;
}

static c3d_status encode_points(data_ctx *c, uint8_t *b, size_t fr)
{
    const c3d_file *f = c->f;
    const plan *pl = c->pl;
    double s = fabs(pl->scale);
    size_t np = f->info.points;
    for (size_t p = 0; p < np; p++) {
        size_t k = fr * np + p;
        const float *v = f->points + 3 * k;
        bool invalid = reads_invalid(f, k);
        if (pl->storage == C3D_STORAGE_INT) {
            int16_t w =
                pl->verbatim_word4 ? (int16_t)verbatim_word4(f, k) : canonical_word4(f, k, s);
            for (int i = 0; i < 3; i++) {
                double x = invalid ? 0.0 : floor(v[i] / s + 0.5);
                if (!(x >= -32768.0 && x <= 32767.0) && !isfinite(v[i]) &&
                    restored(f, pl, (uint64_t)fr * pl->frame_bytes + 8 * p))
                    x = 0.0; /* an overflowed product: its stored words come back */
                if (!(x >= -32768.0 && x <= 32767.0))
                    return point_error(c, fr, p,
                                       "point coordinate does not fit int16 at this POINT:SCALE");
                c3d_encode_i16(b + 2 * i, (int16_t)x, pl->proc);
            }
            c3d_encode_i16(b + 6, w, pl->proc);
            b += 8;
        } else {
            float w = pl->verbatim_word4 ? verbatim_word4(f, k) : (float)canonical_word4(f, k, s);
            for (int i = 0; i < 3; i++)
                if (!put_f32(b + 4 * i, invalid ? 0.0f : v[i], pl->proc))
                    return point_error(c, fr, p,
                                       "point coordinate cannot be stored in this float format");
            if (!put_f32(b + 12, w, pl->proc))
                return point_error(c, fr, p,
                                   "fourth point word cannot be stored in this float format");
            b += 16;
        }
    }
    return C3D_OK;
}

static c3d_status analog_error(data_ctx *c, size_t ch, const char *msg)
{
    snprintf(c->where, sizeof c->where, "ANALOG:LABELS %s", c3d_analog_label(c->f, ch));
    return fail(c->err, C3D_ERR_ENCODE, msg, c->where);
}

static c3d_status encode_analog(data_ctx *c, uint8_t *b, size_t fr)
{
    const c3d_file *f = c->f;
    const plan *pl = c->pl;
    size_t a = f->info.analog_channels, n = (size_t)a * f->info.samples_per_frame;
    if (n == 0) return C3D_OK; /* channels declared, no samples: analog_raw is NULL */
    const float *raw = f->analog_raw + fr * n;
    bool uns = f->info.analog_format == C3D_ANALOG_UNSIGNED;
    double lo = uns ? 0.0 : (double)INT16_MIN, hi = uns ? (double)UINT16_MAX : (double)INT16_MAX;
    for (size_t i = 0; i < n; i++) {
        if (pl->storage == C3D_STORAGE_INT) {
            double v = raw[i];
            /* integer storage keeps raw ADC counts: never round or clip */
            if (!(v >= lo && v <= hi) || v != floor(v))
                return analog_error(c, i % a,
                                    "analog sample is not an integer in the 16-bit range; "
                                    "choose integer scaling first");
            c3d_encode_u16(b + 2 * i, (uint16_t)(int32_t)v, pl->proc);
        } else if (!put_f32(b + 4 * i, raw[i], pl->proc)) {
            return analog_error(c, i % a, "analog sample cannot be stored in this float format");
        }
    }
    return C3D_OK;
}

static void apply_exceptions(const c3d_file *f, uint8_t *data, size_t len)
{
    const c3d_exception *e = f->exceptions.items;
    for (size_t i = 0; i < f->exceptions.count; i++)
        if (e[i].offset + e[i].len <= len) memcpy(data + e[i].offset, e[i].bytes, e[i].len);
}

/* IEEE float targets hold every float (NaN and infinities by their bits,
 * as put_f32 does), so a frame cannot fail: its words are assembled in
 * host order and written out in bulk. */
static void encode_ieee_float_frame(const c3d_file *f, const plan *pl, uint8_t *b, size_t fr,
                                    float *tmp)
{
    size_t np = f->info.points, na = (size_t)f->info.analog_channels * f->info.samples_per_frame;
    double s = fabs(pl->scale);
    for (size_t p = 0; p < np; p++) {
        size_t k = fr * np + p;
        const float *v = f->points + 3 * k;
        bool invalid = reads_invalid(f, k);
        tmp[4 * p] = invalid ? 0.0f : v[0];
        tmp[4 * p + 1] = invalid ? 0.0f : v[1];
        tmp[4 * p + 2] = invalid ? 0.0f : v[2];
        tmp[4 * p + 3] =
            pl->verbatim_word4 ? verbatim_word4(f, k) : (float)canonical_word4(f, k, s);
    }
    bool big = pl->proc == C3D_PROC_MIPS;
    if (np) c3d__encode_bits32_array(b, tmp, 4 * np, big);
    if (na) c3d__encode_bits32_array(b + 16 * np, f->analog_raw + fr * na, na, big);
}

static c3d_status encode_data(const c3d_file *f, const plan *pl, uint8_t *out, c3d_error *err)
{
    data_ctx c = {f, pl, err, ""};
    size_t point_bytes = (size_t)f->info.points * (pl->storage == C3D_STORAGE_FLOAT ? 16 : 8);
    if (pl->storage == C3D_STORAGE_FLOAT && pl->proc != C3D_PROC_DEC) {
        float *tmp = c3d__malloc(&f->al, point_bytes);
        if (!tmp) return fail(err, C3D_ERR_NOMEM, NULL, NULL);
        for (size_t fr = 0; fr < f->info.frames; fr++)
            encode_ieee_float_frame(f, pl, out + fr * pl->frame_bytes, fr, tmp);
        c3d__free(&f->al, tmp);
        if (pl->use_exceptions) apply_exceptions(f, out, (size_t)f->info.frames * pl->frame_bytes);
        return C3D_OK;
    }
    for (size_t fr = 0; fr < f->info.frames; fr++) {
        uint8_t *b = out + fr * pl->frame_bytes;
        c3d_status st = encode_points(&c, b, fr);
        if (st == C3D_OK && f->info.analog_channels) st = encode_analog(&c, b + point_bytes, fr);
        if (st != C3D_OK) return st;
    }
    if (pl->use_exceptions) apply_exceptions(f, out, (size_t)f->info.frames * pl->frame_bytes);
    return C3D_OK;
}

/* ---- parameter section ------------------------------------------------------- */

/* Values the layout dictates, written over (or added to) the parameters. */
typedef struct override {
    const char *group, *name;
    c3d_type type;
    double value;
} override;

static size_t make_overrides(const c3d_file *f, const plan *pl, override *ov)
{
    size_t n = 0;
    const c3d_info *in = &f->info;
    ov[n++] = (override){"POINT", "USED", C3D_TYPE_INT16, in->points};
    ov[n++] = (override){"POINT", "SCALE", C3D_TYPE_FLOAT, pl->scale};
    ov[n++] = (override){"POINT", "DATA_START", C3D_TYPE_INT16, pl->data_start};
    ov[n++] = (override){"POINT", "RATE", C3D_TYPE_FLOAT, in->point_rate};
    ov[n++] = (override){"POINT", "FRAMES",
                         in->frames < C3D_MAX_COUNT ? C3D_TYPE_INT16 : C3D_TYPE_FLOAT, in->frames};
    ov[n++] = (override){"ANALOG", "USED", C3D_TYPE_INT16, in->analog_channels};
    if (in->analog_channels)
        ov[n++] =
            (override){"ANALOG", "RATE", C3D_TYPE_FLOAT, in->point_rate * in->samples_per_frame};
    const c3d_rotation_data *r = &f->rot;
    if (r->present) {
        ov[n++] = (override){"ROTATION", "USED", C3D_TYPE_INT16, r->segments};
        ov[n++] = (override){"ROTATION", "DATA_START", C3D_TYPE_INT16, pl->rotation_start};
        ov[n++] =
            (override){"ROTATION", "FRAMES",
                       r->frames < C3D_MAX_COUNT ? C3D_TYPE_INT16 : C3D_TYPE_FLOAT, r->frames};
        ov[n++] = (override){"ROTATION", "RATE", C3D_TYPE_FLOAT, r->rate};
        ov[n++] = (override){"ROTATION", "RATIO", C3D_TYPE_INT16, r->ratio};
    } else if (r->in_file && c3d_find_group(f, "ROTATION")) { /* a block not read is not written */
        ov[n++] = (override){"ROTATION", "USED", C3D_TYPE_INT16, 0};
    }
    return n;
}

/* The value an existing record already holds equals the override. */
static bool holds(const c3d_param *p, const override *o)
{
    double v;
    if (!p || p->type != o->type || p->ndims != 0) return false;
    if (o->type == C3D_TYPE_INT16) {
        uint32_t u;
        return c3d_param_uint(p, 0, &u) == C3D_OK && u == (uint32_t)o->value;
    }
    return c3d_param_double(p, 0, &v) == C3D_OK && (float)v == (float)o->value;
}

typedef struct emitter {
    const c3d_file *f;
    const plan *pl;
    c3d_outbuf *o;
    size_t last_next_word; /* position of the previous record's next word */
    bool any;
    c3d_error *err;
    int *gid; /* the id each group is written with */
} emitter;

/* Points the previous record's next offset at the record starting now. */
static void link_previous(emitter *e)
{
    if (!e->any || e->o->st != C3D_OK) return;
    size_t off = e->o->len - e->last_next_word;
    c3d_encode_u16(e->o->p + e->last_next_word, (uint16_t)off, e->pl->proc);
}

static void begin_record(emitter *e, const char *name, bool locked, int id)
{
    size_t n = strlen(name);
    link_previous(e);
    uint8_t head[2] = {(uint8_t)(locked ? -(int)n : (int)n), (uint8_t)(int8_t)id};
    ob_put(e->o, head, 2);
    ob_put(e->o, name, n);
    e->last_next_word = e->o->len;
    ob_zero(e->o, 2); /* next offset, set by the following record (0 if last) */
    e->any = true;
}

static void put_description(emitter *e, const char *d)
{
    size_t n = strlen(d);
    if (n > 255) n = 255;
    uint8_t len = (uint8_t)n;
    ob_put(e->o, &len, 1);
    ob_put(e->o, d, n);
}

/* A record kept as read: copied, with its next offset set anew. */
static void emit_raw(emitter *e, const uint8_t *raw, size_t len)
{
    size_t n = (size_t)abs((int8_t)raw[0]);
    link_previous(e);
    size_t start = e->o->len;
    ob_put(e->o, raw, len);
    e->last_next_word = start + 2 + n;
    if (e->o->st == C3D_OK) memset(e->o->p + e->last_next_word, 0, 2);
    e->any = true;
}

static int written_id(const emitter *e, const c3d_group *g)
{
    return e->gid ? e->gid[g - (const c3d_group *)e->f->groups.items] : g->id;
}

static void emit_group(emitter *e, const c3d_group *g)
{
    if (g->raw && e->pl->proc == e->f->processor && written_id(e, g) == g->id) {
        emit_raw(e, g->raw, g->raw_len);
        return;
    }
    begin_record(e, g->name, g->locked, -written_id(e, g));
    put_description(e, g->description);
}

static c3d_status emit_values(emitter *e, c3d_type type, size_t data_size, const void *data,
                              const char *group, const char *name)
{
    uint8_t *at = ob_append(e->o, data_size);
    if (!at) return e->o->st;
    size_t n =
        type == C3D_TYPE_CHAR || type == C3D_TYPE_BYTE ? data_size : data_size / (size_t)type;
    if (type == C3D_TYPE_INT16) {
        for (size_t i = 0; i < n; i++)
            c3d_encode_i16(at + 2 * i, ((const int16_t *)data)[i], e->pl->proc);
    } else if (type == C3D_TYPE_FLOAT) {
        for (size_t i = 0; i < n; i++)
            if (!put_f32(at + 4 * i, ((const float *)data)[i], e->pl->proc)) {
                char full[160];
                snprintf(full, sizeof full, "%s:%s", group, name);
                return fail(e->err, C3D_ERR_ENCODE,
                            "parameter value cannot be stored in this float format", full);
            }
    } else if (data_size) {
        memcpy(at, data, data_size);
    }
    return C3D_OK;
}

static c3d_status emit_param_fields(emitter *e, const char *name, bool locked, int id,
                                    c3d_type type, int ndims, const int *dims, size_t data_size,
                                    const void *data, const char *description, const char *group)
{
    begin_record(e, name, locked, id);
    uint8_t td[2] = {(uint8_t)(int8_t)type, (uint8_t)ndims};
    ob_put(e->o, td, 2);
    for (int i = 0; i < ndims; i++) {
        uint8_t d = (uint8_t)dims[i];
        ob_put(e->o, &d, 1);
    }
    c3d_status st = emit_values(e, type, data_size, data, group, name);
    if (st != C3D_OK) return st;
    put_description(e, description);
    return e->o->st;
}

static c3d_status emit_override(emitter *e, const override *ov, int id, bool locked,
                                const char *description)
{
    int16_t w = 0;
    float v = (float)ov->value;
    if (ov->type == C3D_TYPE_INT16) {
        if (!(ov->value >= 0 && ov->value <= C3D_MAX_COUNT))
            return fail(e->err, C3D_ERR_TOO_LARGE, "value does not fit its int16 parameter",
                        ov->name);
        w = (int16_t)(uint16_t)(uint32_t)ov->value;
    }
    return emit_param_fields(e, ov->name, locked, id, ov->type, 0, NULL, (size_t)ov->type,
                             ov->type == C3D_TYPE_INT16 ? (const void *)&w : (const void *)&v,
                             description, ov->group);
}

static c3d_status emit_param(emitter *e, const c3d_param *p, const override *ov, size_t nov)
{
    for (size_t i = 0; i < nov; i++)
        if (c3d__strcaseeq(p->group_name, ov[i].group) && c3d__strcaseeq(p->name, ov[i].name) &&
            !holds(p, &ov[i]))
            return emit_override(e, &ov[i], p->group_id, p->locked, p->description);
    if (p->raw && e->pl->proc == e->f->processor) {
        emit_raw(e, p->raw, p->raw_len);
        return e->o->st;
    }
    return emit_param_fields(e, p->name, p->locked, p->group_id, p->type, p->ndims, p->dims,
                             p->data_size, p->data, p->description, p->group_name);
}

/* Records in file order: groups and parameters share one sequence. */
typedef struct rec_ref {
    uint32_t seq;
    const c3d_group *g;
    const c3d_param *p;
} rec_ref;

static int by_seq(const void *a, const void *b)
{
    uint32_t x = ((const rec_ref *)a)->seq, y = ((const rec_ref *)b)->seq;
    return x < y ? -1 : x > y;
}

static int unused_group_id(const c3d_file *f, const int *gid, const int *extra, size_t nextra)
{
    for (int id = 1; id <= 127; id++) {
        bool used = false;
        const c3d_group *g = f->groups.items;
        const c3d_param *p = f->params.items;
        for (size_t i = 0; i < f->groups.count && !used; i++) used = g[i].id == id || gid[i] == id;
        for (size_t i = 0; i < f->params.count && !used; i++) used = p[i].group_id == id;
        for (size_t i = 0; i < nextra && !used; i++) used = extra[i] == id;
        if (!used) return id;
    }
    return 0;
}

/* Overrides whose parameter does not exist are added at the end, with
 * their group when that is missing too (e.g. a file without parameters). */
static c3d_status emit_missing(emitter *e, const override *ov, size_t nov)
{
    const c3d_file *f = e->f;
    const char *made_names[4];
    int made_ids[4];
    size_t nmade = 0;
    for (size_t i = 0; i < nov; i++) {
        if (c3d__param(f, ov[i].group, ov[i].name)) continue;
        const c3d_group *g = c3d_find_group(f, ov[i].group);
        int id = g ? written_id(e, g) : 0;
        for (size_t k = 0; k < nmade && !id; k++)
            if (!strcmp(made_names[k], ov[i].group)) id = made_ids[k];
        if (!id) {
            id = unused_group_id(f, e->gid, made_ids, nmade);
            if (!id || nmade == 4)
                return fail(e->err, C3D_ERR_TOO_LARGE, "no free group id", ov[i].group);
            made_names[nmade] = ov[i].group;
            made_ids[nmade++] = id;
            begin_record(e, ov[i].group, false, -id);
            put_description(e, "");
        }
        c3d_status st = emit_override(e, &ov[i], id, false, "");
        if (st != C3D_OK) return st;
    }
    return e->o->st;
}

/* A group whose id an earlier group already has owns none of that id's
 * parameters (the reader gives them to the first); it is written with a
 * free id, so that parameters added to it are read back in it. */
static void assign_group_ids(const c3d_file *f, int *gid)
{
    const c3d_group *g = f->groups.items;
    for (size_t i = 0; i < f->groups.count; i++) gid[i] = g[i].id;
    for (size_t i = 0; i < f->groups.count; i++) {
        bool shared = false;
        for (size_t j = 0; j < i && !shared; j++) shared = g[j].id == g[i].id;
        if (!shared) continue;
        int id = unused_group_id(f, gid, NULL, 0);
        if (id) gid[i] = id; /* no free id: written as read, as ambiguous as before */
    }
}

static c3d_status emit_record_list(emitter *e, const override *ov, size_t nov);

static c3d_status emit_records(emitter *e, const override *ov, size_t nov)
{
    const c3d_file *f = e->f;
    e->gid = c3d__calloc(&f->al, f->groups.count ? f->groups.count : 1, sizeof *e->gid);
    if (!e->gid) return fail(e->err, C3D_ERR_NOMEM, NULL, NULL);
    assign_group_ids(f, e->gid);
    c3d_status st = emit_record_list(e, ov, nov);
    c3d__free(&f->al, e->gid);
    e->gid = NULL;
    return st;
}

static c3d_status emit_record_list(emitter *e, const override *ov, size_t nov)
{
    const c3d_file *f = e->f;
    size_t n = f->groups.count + f->params.count;
    rec_ref *refs = c3d__calloc(&f->al, n ? n : 1, sizeof *refs);
    if (!refs) return fail(e->err, C3D_ERR_NOMEM, NULL, NULL);
    const c3d_group *g = f->groups.items;
    const c3d_param *p = f->params.items;
    for (size_t i = 0; i < f->groups.count; i++) refs[i] = (rec_ref){g[i].seq, &g[i], NULL};
    for (size_t i = 0; i < f->params.count; i++)
        refs[f->groups.count + i] = (rec_ref){p[i].seq, NULL, &p[i]};
    qsort(refs, n, sizeof *refs, by_seq);
    c3d_status st = C3D_OK;
    for (size_t i = 0; i < n && st == C3D_OK; i++) {
        if (refs[i].g)
            emit_group(e, refs[i].g);
        else
            st = emit_param(e, refs[i].p, ov, nov);
        if (st == C3D_OK) st = e->o->st;
    }
    c3d__free(&f->al, refs);
    if (st == C3D_OK) st = emit_missing(e, ov, nov);
    const c3d_group *ag = c3d_find_group(f, "ANALOG");
    if (st == C3D_OK && f->inferred_unsigned && ag && !c3d__param(f, "ANALOG", "FORMAT")) {
        /* the data were found to be offset binary: say so in the file */
        int dims[1] = {8};
        st = emit_param_fields(e, "FORMAT", false, written_id(e, ag), C3D_TYPE_CHAR, 1, dims, 8,
                               "UNSIGNED", "Analog data format", "ANALOG");
    }
    return st;
}

/* Builds the whole parameter section (header bytes, records, padding). */
static c3d_status build_params(const c3d_file *f, plan *pl, c3d_outbuf *sec, c3d_error *err)
{
    override ov[16];
    size_t nov = make_overrides(f, pl, ov);
    uint8_t head[4] = {0x01, C3D_KEY, 0, (uint8_t)pl->proc};
    if (f->param_image && f->param_image_len >= 2)
        memcpy(head, f->param_image, 2); /* spec: keep bytes 0-1 */
    ob_put(sec, head, 4);
    emitter e = {f, pl, sec, 0, false, err, NULL};
    c3d_status st = emit_records(&e, ov, nov);
    if (st == C3D_OK) st = sec->st;
    if (st != C3D_OK)
        return c3d__fail(err, st, err && err->code == st ? err->message : NULL, 0,
                         err && err->code == st ? err->param : NULL);
    ob_pad_block(sec);
    if (sec->st != C3D_OK) return fail(err, sec->st, NULL, NULL);
    size_t blocks = sec->len / C3D_BLOCK;
    if (blocks > 255)
        return fail(err, C3D_ERR_TOO_LARGE, "parameter section exceeds 255 blocks", NULL);
    sec->p[2] = (uint8_t)blocks;
    return C3D_OK;
}

/* Bytes between the header and the parameters, and between the parameters
 * and the data (private blocks some writers keep there), as read. */
typedef struct gaps {
    const uint8_t *before;
    size_t before_len;
    const uint8_t *after;
    size_t after_len;
} gaps;

static gaps original_gaps(const c3d_file *f)
{
    gaps g = {NULL, 0, NULL, 0};
    if (!f->has_original || !f->pre_data) return g;
    size_t pb = f->header.parameter_block >= 2 ? f->header.parameter_block : 2;
    size_t before = (pb - 2) * C3D_BLOCK;
    size_t span_blocks = (4 + f->param_span + C3D_BLOCK - 1) / C3D_BLOCK;
    if (span_blocks < f->parameter_blocks) span_blocks = f->parameter_blocks;
    size_t end = before + span_blocks * C3D_BLOCK;
    if (before <= f->pre_data_len) {
        g.before = f->pre_data;
        g.before_len = before;
    }
    if (end < f->pre_data_len) {
        g.after = f->pre_data + end;
        g.after_len = f->pre_data_len - end;
    }
    return g;
}

/* ---- header ------------------------------------------------------------------ */

static c3d_status build_header(const c3d_file *f, const plan *pl, uint8_t *h, c3d_error *err)
{
    const c3d_header *src = &f->header;
    const c3d_info *in = &f->info;
    c3d_processor p = pl->proc;
    if (f->has_original)
        memcpy(h, src->raw, C3D_BLOCK); /* reserved words kept */
    else
        memset(h, 0, C3D_BLOCK);
    h[0] = (uint8_t)pl->param_block;
    h[1] = C3D_KEY;
    uint64_t analog_words = (uint64_t)in->analog_channels * in->samples_per_frame;
    c3d_encode_u16(h + WORD(HW_POINTS), (uint16_t)in->points, p);
    c3d_encode_u16(h + WORD(HW_ANALOG_WORDS),
                   (uint16_t)(analog_words > C3D_MAX_COUNT ? C3D_MAX_COUNT : analog_words), p);
    c3d_encode_u16(h + WORD(HW_FIRST_FRAME),
                   (uint16_t)(in->first_frame > C3D_MAX_COUNT ? C3D_MAX_COUNT : in->first_frame),
                   p);
    c3d_encode_u16(h + WORD(HW_LAST_FRAME),
                   (uint16_t)(in->last_frame > C3D_MAX_COUNT ? C3D_MAX_COUNT : in->last_frame), p);
    c3d_encode_u16(h + WORD(HW_MAX_GAP), src->max_gap, p);
    c3d_encode_u16(h + WORD(HW_DATA_START), (uint16_t)pl->data_start, p);
    c3d_encode_u16(h + WORD(HW_ANALOG_PER_FRAME), (uint16_t)in->samples_per_frame, p);
    c3d_encode_u16(h + WORD(HW_LABEL_RANGE_KEY), src->label_range_key, p);
    c3d_encode_u16(h + WORD(HW_LABEL_RANGE_BLOCK), src->label_range_block, p);
    c3d_encode_u16(h + WORD(HW_EVENT_LABEL_KEY), src->event_label_key, p);
    c3d_encode_i16(h + WORD(HW_EVENT_COUNT), src->event_count, p);
    bool ok = put_f32(h + WORD(HW_SCALE), (float)pl->scale, p) &&
              put_f32(h + WORD(HW_FRAME_RATE), (float)in->point_rate, p);
    for (int i = 0; i < C3D_HEADER_EVENTS; i++) {
        ok = ok && put_f32(h + WORD(HW_EVENT_TIMES) + 4 * i, src->event_times[i], p);
        h[WORD(HW_EVENT_STATUS) + i] = src->event_status[i];
        memcpy(h + WORD(HW_EVENT_LABELS) + 4 * i, src->event_labels[i], 4);
    }
    return ok ? C3D_OK
              : fail(err, C3D_ERR_ENCODE, "a header value cannot be stored in this float format",
                     NULL);
}

/* ---- whole file ------------------------------------------------------------ */

static bool unedited(const c3d_file *f)
{
    return !f->edited_params && !f->edited_header && !f->edited_layout && !f->edited_data;
}

static c3d_status data_into(const c3d_file *f, const plan *pl, c3d_outbuf *out, c3d_error *err)
{
    size_t bytes;
    if (!c3d__mul_size(f->info.frames, pl->frame_bytes, &bytes))
        return fail(err, C3D_ERR_TOO_LARGE, "data section size overflows", NULL);
    uint8_t *at = ob_append(out, bytes);
    if (!at) return fail(err, out->st, NULL, NULL);
    return encode_data(f, pl, at, err); /* every byte of every frame is written */
}

/* The rotation block, in the target's float format, padded to its block. */
static c3d_status rotations_into(const c3d_file *f, const plan *pl, c3d_outbuf *out, c3d_error *err)
{
    size_t bytes;
    if (!c3d__rotation_bytes(f, &bytes))
        return fail(err, C3D_ERR_TOO_LARGE, "rotation block size overflows", NULL);
    uint8_t *at = ob_append(out, bytes);
    if (!at) return fail(err, out->st, NULL, NULL);
    c3d_status st = c3d__encode_rotations(f, pl->proc, at, err);
    if (st == C3D_OK) ob_pad_block(out);
    return st == C3D_OK && out->st != C3D_OK ? fail(err, out->st, NULL, NULL) : st;
}

static c3d_status lossless(const c3d_file *f, const plan *pl, c3d_outbuf *out, c3d_error *err)
{
    ob_put(out, f->header.raw, C3D_BLOCK);
    ob_put(out, f->pre_data, f->pre_data_len);
    if (out->st != C3D_OK) return fail(err, out->st, NULL, NULL);
    c3d_status st = data_into(f, pl, out, err);
    if (st == C3D_OK) ob_put(out, f->tail, f->tail_len);
    return st == C3D_OK ? out->st : st;
}

c3d_status c3d__serialize(const c3d_file *f, const c3d_save_options *o, c3d_outbuf *out,
                          c3d_error *err)
{
    if (f->flags & C3D_OPEN_PARAMS_ONLY)
        return fail(err, C3D_ERR_NO_DATA, "file was opened for parameters only", NULL);
    /* the encoder reads validity, residuals and cameras from their arrays */
    if (c3d__derive(f, C3D_DERIVED_RESIDUALS | C3D_DERIVED_CAMERAS) != C3D_OK)
        return fail(err, C3D_ERR_NOMEM, NULL, NULL);
    plan pl;
    c3d_status st = make_plan(f, o, &pl, err);
    if (st != C3D_OK) return st;
    if (pl.same_encoding && unedited(f)) return lossless(f, &pl, out, err);

    pl.param_block =
        f->has_original && f->header.parameter_block >= 2 ? f->header.parameter_block : 2;
    gaps g = original_gaps(f);
    c3d_outbuf sec = {NULL, 0, 0, &f->al, C3D_OK};
    /* DATA_START is a fixed-size int16: the section length does not depend
     * on its value, so build once to learn the size, then with the value. */
    pl.data_start = 0;
    st = build_params(f, &pl, &sec, err);
    if (st == C3D_OK) {
        size_t start =
            pl.param_block + sec.len / C3D_BLOCK + (g.after_len + C3D_BLOCK - 1) / C3D_BLOCK;
        if (start > C3D_MAX_COUNT)
            st = fail(err, C3D_ERR_TOO_LARGE, "data would start beyond block 65535",
                      "POINT:DATA_START");
        pl.data_start = (uint32_t)start;
        size_t data_bytes;
        if (st == C3D_OK && f->rot.present &&
            (!c3d__mul_size(f->info.frames, pl.frame_bytes, &data_bytes) ||
             start + (data_bytes + C3D_BLOCK - 1) / C3D_BLOCK > C3D_MAX_COUNT))
            st = fail(err, C3D_ERR_TOO_LARGE, "rotation data would start beyond block 65535",
                      "ROTATION:DATA_START");
        else if (st == C3D_OK && f->rot.present)
            pl.rotation_start = (uint32_t)(start + (data_bytes + C3D_BLOCK - 1) / C3D_BLOCK);
        sec.len = 0;
        if (st == C3D_OK) st = build_params(f, &pl, &sec, err);
    }
    uint8_t header[C3D_BLOCK];
    if (st == C3D_OK) st = build_header(f, &pl, header, err);
    if (st == C3D_OK) {
        ob_put(out, header, C3D_BLOCK);
        if (g.before)
            ob_put(out, g.before, g.before_len);
        else
            ob_zero(out, (pl.param_block - 2) * C3D_BLOCK);
        ob_put(out, sec.p, sec.len);
        ob_put(out, g.after, g.after_len);
        ob_pad_block(out);
        st = out->st;
    }
    c3d__handout_free(sec.p);
    if (st != C3D_OK) return err && err->code == st ? st : fail(err, st, NULL, NULL);
    st = data_into(f, &pl, out, err);
    if (st != C3D_OK) return st;
    bool same_place = f->has_original && pl.data_start == f->info.data_start;
    /* a tail holding the file's rotation block is not kept: the block is
     * written anew below, where ROTATION:DATA_START says */
    if (pl.use_exceptions && same_place && !f->rot.in_file) ob_put(out, f->tail, f->tail_len);
    ob_pad_block(out); /* spec: the file is a whole number of blocks */
    if (out->st == C3D_OK && f->rot.present) st = rotations_into(f, &pl, out, err);
    if (st != C3D_OK) return st;
    return out->st == C3D_OK ? C3D_OK : fail(err, out->st, NULL, NULL);
}
