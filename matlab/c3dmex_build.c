/* The c3dwrite direction: a c3d_file holding what a c3dread-shaped struct
 * describes.  The base is t.file reopened (what the struct does not hold,
 * header fields and rotations, comes from there) or a new file; every
 * part of t that differs from the base is applied with the library's edit
 * calls, in an order where the arrays have the last word: layout, then
 * parameters, then labels, data, first frame and events.  Parts equal to
 * the base are not touched, so an unedited struct saves the base's bytes. */
#include "c3dmex.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

enum { CHUNK_VALUES = 1 << 18 }; /* floats per converted block */

typedef struct builder {
    const char *fn;
    const mxArray *t;
    c3d_file *f;
    c3d_time_base base;
    /* t's layout */
    size_t np, nch, nf, spf;
    const mxArray *labels, *points, *residuals, *cameras;
    const mxArray *analog_labels, *analog, *analog_raw;
    uint32_t *pmap, *cmap; /* t's point / channel i -> the file's index */
    int channels_changed;
} builder;

#define FAIL(b, id, ...) c3dmex_fail((b)->f, NULL, id, __VA_ARGS__)

static const mxArray *field(const mxArray *t, const char *name)
{
    return mxGetField(t, 0, name);
}

static void check_status(builder *b, c3d_status st, const char *what)
{
    if (st != C3D_OK) FAIL(b, c3dmex_status_id(st), "%s: %s: %s", b->fn, what, c3d_strerror(st));
}

static double info_number(const mxArray *t, const char *name, double fallback)
{
    const mxArray *info = field(t, "info");
    const mxArray *v = info && mxIsStruct(info) ? field(info, name) : NULL;
    if (!v || mxGetNumberOfElements(v) != 1 || !(mxIsNumeric(v) || mxIsLogical(v))) return fallback;
    return mxGetScalar(v);
}

/* info.NAME as a string compared with `value`; 0 when absent. */
static int info_is(const mxArray *t, const char *name, const char *value)
{
    const mxArray *info = field(t, "info");
    const mxArray *v = info && mxIsStruct(info) ? field(info, name) : NULL;
    if (!v || !mxIsChar(v)) return 0;
    char *s = mxArrayToString(v);
    int eq = s && c3dmex_strieq(s, value);
    if (s) mxFree(s);
    return eq;
}

/* ---- base ---------------------------------------------------------------- */

static c3d_file *open_base(const mxArray *t)
{
    const mxArray *file = field(t, "file");
    if (!file || !mxIsChar(file) || mxGetNumberOfElements(file) == 0) return NULL;
    char *path = mxArrayToString(file);
    c3d_file *f = NULL;
    if (path && c3d_open_path(&f, path, NULL, NULL) != C3D_OK) f = NULL;
    if (path) mxFree(path);
    return f;
}

static c3d_file *new_base(builder *b)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.processor = info_is(b->t, "processor", "dec")    ? C3D_PROC_DEC
                  : info_is(b->t, "processor", "mips") ? C3D_PROC_MIPS
                                                       : C3D_PROC_INTEL;
    o.storage = info_is(b->t, "storage", "integer") ? C3D_STORAGE_INT : C3D_STORAGE_FLOAT;
    o.point_rate = info_number(b->t, "point_rate", 100);
    if (!(o.point_rate > 0))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: info.point_rate must be positive", b->fn);
    o.samples_per_frame = (uint32_t)b->spf;
    char *units = NULL;
    const mxArray *info = field(b->t, "info");
    const mxArray *u = info && mxIsStruct(info) ? field(info, "point_units") : NULL;
    if (u && mxIsChar(u)) units = mxArrayToString(u);
    o.point_units = units && units[0] ? units : NULL;
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_new(&f, &o, &err);
    if (units) mxFree(units);
    if (st != C3D_OK) c3dmex_fail_status(NULL, NULL, b->fn, "(new file)", st, &err, NULL);
    return f;
}

/* ---- the struct's layout ------------------------------------------------- */

static int is_real_float(const mxArray *a)
{
    return a && (mxIsDouble(a) || mxIsSingle(a)) && !mxIsComplex(a);
}

static size_t dim(const mxArray *a, size_t i)
{
    if (!a || i >= (size_t)mxGetNumberOfDimensions(a)) return 1;
    return (size_t)mxGetDimensions(a)[i];
}

static const mxArray *optional(builder *b, const char *name)
{
    const mxArray *a = field(b->t, name);
    return a && !mxIsEmpty(a) ? a : NULL;
}

static void read_layout(builder *b, const c3d_info *base)
{
    b->labels = field(b->t, "point_labels");
    b->points = optional(b, "points");
    b->residuals = optional(b, "residuals");
    b->cameras = optional(b, "cameras");
    b->analog_labels = field(b->t, "analog_labels");
    b->analog = optional(b, "analog");
    b->analog_raw = optional(b, "analog_raw");
    if (b->labels && !mxIsCell(b->labels))
        FAIL(b, "libc3d:args", "%s: point_labels must be a cell array of strings", b->fn);
    if (b->analog_labels && !mxIsCell(b->analog_labels))
        FAIL(b, "libc3d:args", "%s: analog_labels must be a cell array of strings", b->fn);
    if (b->points && (!is_real_float(b->points) || mxGetNumberOfDimensions(b->points) > 3 ||
                      dim(b->points, 2) != 3))
        FAIL(b, "libc3d:args", "%s: points must be a real frames x points x 3 array", b->fn);
    b->np = b->labels   ? mxGetNumberOfElements(b->labels)
            : b->points ? dim(b->points, 1)
                        : (base ? base->points : 0);
    b->nch = b->analog_labels ? mxGetNumberOfElements(b->analog_labels)
             : b->analog      ? dim(b->analog, 1)
             : b->analog_raw  ? dim(b->analog_raw, 1)
                              : (base ? base->analog_channels : 0);
    if (b->points && dim(b->points, 1) != b->np)
        FAIL(b, "libc3d:args", "%s: points has %zu columns for %zu point labels", b->fn,
             dim(b->points, 1), b->np);
    size_t rows = b->analog ? dim(b->analog, 0) : b->analog_raw ? dim(b->analog_raw, 0) : 0;
    if (b->points)
        b->nf = dim(b->points, 0);
    else if (b->np == 0 && b->nch && rows && base && base->samples_per_frame)
        b->nf = rows / base->samples_per_frame;
    else
        b->nf = (size_t)info_number(b->t, "frames", base ? base->frames : 0);
    b->spf = base ? base->samples_per_frame : (size_t)info_number(b->t, "samples_per_frame", 0);
    if (b->nch && b->nf && rows) {
        if (rows % b->nf != 0)
            FAIL(b, "libc3d:args",
                 "%s: %zu analog rows are not a whole number per frame (%zu frames)", b->fn, rows,
                 b->nf);
        b->spf = rows / b->nf;
    }
    if (b->nch && b->nf && !rows)
        FAIL(b, "libc3d:args", "%s: analog is empty for %zu channels", b->fn, b->nch);
    const mxArray *arrays[] = {b->analog, b->analog_raw};
    for (int k = 0; k < 2; k++) {
        const mxArray *a = arrays[k];
        if (!a) continue;
        if (!is_real_float(a) || mxGetNumberOfDimensions(a) != 2 || dim(a, 1) != b->nch ||
            dim(a, 0) != b->nf * b->spf)
            FAIL(b, "libc3d:args", "%s: %s must be a real %zu x %zu matrix", b->fn,
                 k ? "analog_raw" : "analog", b->nf * b->spf, b->nch);
    }
    if (b->residuals && (!is_real_float(b->residuals) || dim(b->residuals, 0) != b->nf ||
                         dim(b->residuals, 1) != b->np))
        FAIL(b, "libc3d:args", "%s: residuals must be a real %zu x %zu matrix", b->fn, b->nf,
             b->np);
    if (b->cameras &&
        (!mxIsUint8(b->cameras) || dim(b->cameras, 0) != b->nf || dim(b->cameras, 1) != b->np))
        FAIL(b, "libc3d:args", "%s: cameras must be a uint8 %zu x %zu matrix", b->fn, b->nf, b->np);
    if (b->nf > UINT32_MAX || b->np > UINT32_MAX || b->nch > UINT32_MAX || b->spf > UINT32_MAX)
        FAIL(b, "libc3d:args", "%s: the arrays are too large for a C3D file", b->fn);
}

/* ---- points and channels by label ---------------------------------------- */

typedef const char *(*label_of)(const c3d_file *, size_t);

/* t's labels are the file's in the same places, but for new names: a
 * relabel, t's item i is the file's item i. */
static int renames_only(const builder *b, char **want, size_t n, size_t have, label_of get)
{
    if (n != have) return 0;
    for (size_t i = 0; i < n; i++) {
        const char *now = get(b->f, i);
        if (now && c3dmex_strieq(want[i], now)) continue;
        for (size_t j = 0; j < have; j++) {
            const char *other = get(b->f, j);
            if (other && c3dmex_strieq(want[i], other)) return 0; /* moved, not renamed */
        }
    }
    return 1;
}

/* A relabel keeps the places; otherwise the file's items whose label t
 * lacks are removed and t's new labels added at the end (the others keep
 * the file's order). */
static uint32_t *match_items(builder *b, const mxArray *labels, size_t n, size_t have, label_of get,
                             c3d_status (*remove)(c3d_file *, size_t),
                             void (*add)(builder *, size_t), int *relaid)
{
    *relaid = 0;
    uint32_t *map = mxMalloc((n ? n : 1) * sizeof *map);
    char **want = mxMalloc((n ? n : 1) * sizeof *want);
    for (size_t i = 0; i < n; i++) want[i] = c3dmex_cell_string(labels, i);
    if (!labels || renames_only(b, want, n, have, get)) {
        for (size_t i = 0; i < n; i++) {
            map[i] = (uint32_t)i;
            mxFree(want[i]);
        }
        mxFree(want);
        return map;
    }
    *relaid = 1;
    long *match = mxMalloc((have ? have : 1) * sizeof *match); /* file item -> t item */
    unsigned char *used = mxCalloc(n ? n : 1, 1);
    for (size_t j = 0; j < have; j++) {
        match[j] = -1;
        const char *label = get(b->f, j);
        for (size_t i = 0; label && i < n && match[j] < 0; i++)
            if (!used[i] && c3dmex_strieq(want[i], label)) {
                match[j] = (long)i;
                used[i] = 1;
            }
    }
    for (size_t j = have; j-- > 0;)
        if (match[j] < 0) check_status(b, remove(b->f, j), "removing an item");
    size_t kept = 0;
    for (size_t j = 0; j < have; j++)
        if (match[j] >= 0) map[match[j]] = (uint32_t)kept++;
    for (size_t i = 0; i < n; i++)
        if (!used[i]) {
            add(b, i);
            map[i] = (uint32_t)kept++;
        }
    for (size_t i = 0; i < n; i++) mxFree(want[i]);
    mxFree(want);
    mxFree(match);
    mxFree(used);
    return map;
}

static void add_point(builder *b, size_t i)
{
    char *label = c3dmex_cell_string(b->labels, i);
    char *desc = c3dmex_cell_string(field(b->t, "point_descriptions"), i);
    c3d_status st = c3d_add_point(b->f, label, desc, NULL);
    if (st != C3D_OK)
        FAIL(b, c3dmex_status_id(st), "%s: adding point '%s': %s", b->fn, label, c3d_strerror(st));
    mxFree(label);
    mxFree(desc);
}

/* A new channel's SCALE: 1 in float storage; in integer storage the
 * counts of the largest physical value stay within 16 bits. */
static double new_channel_scale(builder *b, size_t i)
{
    c3d_info in;
    c3d_file_info(b->f, &in);
    if (in.storage != C3D_STORAGE_INT || !b->analog) return 1.0;
    size_t rows = dim(b->analog, 0);
    double peak = 0;
    for (size_t r = 0; r < rows; r++) {
        double v = mxIsDouble(b->analog) ? ((const double *)mxGetData(b->analog))[rows * i + r]
                                         : ((const float *)mxGetData(b->analog))[rows * i + r];
        if (isfinite(v) && fabs(v) > peak) peak = fabs(v);
    }
    /* the GEN_SCALE the file has once t.parameters is applied */
    double g = in.gen_scale;
    const mxArray *params = field(b->t, "parameters");
    const mxArray *analog = params && mxIsStruct(params) ? field(params, "ANALOG") : NULL;
    const mxArray *gen = analog && mxIsStruct(analog) ? field(analog, "GEN_SCALE") : NULL;
    if (gen && mxGetNumberOfElements(gen) == 1 && mxIsNumeric(gen)) g = mxGetScalar(gen);
    if (!(g != 0 && isfinite(g))) g = 1.0;
    return peak > 0 ? peak / (32000.0 * fabs(g)) : 1.0;
}

static void add_channel(builder *b, size_t i)
{
    char *label = c3dmex_cell_string(b->analog_labels, i);
    char *desc = c3dmex_cell_string(field(b->t, "analog_descriptions"), i);
    char *unit = c3dmex_cell_string(field(b->t, "analog_units"), i);
    c3d_status st = c3d_add_analog(b->f, label, desc, unit, 0.0, new_channel_scale(b, i), NULL);
    if (st != C3D_OK)
        FAIL(b, c3dmex_status_id(st), "%s: adding channel '%s': %s", b->fn, label,
             c3d_strerror(st));
    mxFree(label);
    mxFree(desc);
    mxFree(unit);
}

static void apply_layout(builder *b)
{
    c3d_info in;
    c3d_file_info(b->f, &in);
    double rate = info_number(b->t, "point_rate", in.point_rate);
    if (b->spf != in.samples_per_frame || rate != in.point_rate) {
        /* the samples per frame change only without analog samples */
        if (b->spf != in.samples_per_frame && c3d_analog_samples(b->f) > 0)
            check_status(b, c3d_set_frame_count(b->f, 0), "changing the samples per frame");
        check_status(b, c3d_set_rates(b->f, rate, (uint32_t)b->spf), "setting the rates");
    }
    int points_relaid;
    b->pmap = match_items(b, b->labels, b->np, in.points, c3d_point_label, c3d_remove_point,
                          add_point, &points_relaid);
    b->cmap = match_items(b, b->analog_labels, b->nch, in.analog_channels, c3d_analog_label,
                          c3d_remove_analog, add_channel, &b->channels_changed);
    b->channels_changed |= b->nch != in.analog_channels;
    c3d_file_info(b->f, &in);
    if (b->nf != in.frames)
        check_status(b, c3d_set_frame_count(b->f, (uint32_t)b->nf), "setting the frames");
}

/* ---- parameters ---------------------------------------------------------- */

/* Parameters the struct's arrays stand for: taken from them, not from
 * t.parameters (a stale copy would undo an edit of the arrays). */
static int name_is(const char *name, const char *stem)
{
    size_t n = strlen(stem);
    if (strlen(name) < n) return 0;
    for (size_t i = 0; i < n; i++)
        if ((name[i] | 32) != (stem[i] | 32)) return 0;
    for (const char *p = name + n; *p; p++)
        if (*p < '0' || *p > '9') return 0; /* continuations: LABELS2, ... */
    return 1;
}

static int owned(const builder *b, const char *group, const char *name)
{
    if (c3dmex_strieq(group, "EVENT")) return field(b->t, "events") != NULL;
    if (c3dmex_strieq(group, "POINT"))
        return name_is(name, "LABELS") || name_is(name, "DESCRIPTIONS");
    if (c3dmex_strieq(group, "ANALOG"))
        return name_is(name, "LABELS") || name_is(name, "DESCRIPTIONS") || name_is(name, "UNITS") ||
               (b->channels_changed && (name_is(name, "SCALE") || name_is(name, "OFFSET")));
    return 0;
}

static int same_strings(const mxArray *a, const mxArray *b)
{
    size_t n = mxIsCell(a) ? mxGetNumberOfElements(a) : 1;
    if ((mxIsCell(b) ? mxGetNumberOfElements(b) : 1) != n) return 0;
    int same = 1;
    for (size_t i = 0; i < n && same; i++) {
        char *x = c3dmex_cell_string(a, i), *y = c3dmex_cell_string(b, i);
        same = strcmp(x, y) == 0;
        mxFree(x);
        mxFree(y);
    }
    return same;
}

/* The value in t equals the value c3dread gives for the stored one. */
static int same_value(const mxArray *a, const mxArray *stored)
{
    if (mxIsChar(stored) || mxIsCell(stored)) {
        if (!(mxIsChar(a) || mxIsCell(a)) || mxIsCell(a) != mxIsCell(stored)) return 0;
        if (mxGetNumberOfDimensions(a) != mxGetNumberOfDimensions(stored)) return 0;
        if (mxIsCell(a) && memcmp(mxGetDimensions(a), mxGetDimensions(stored),
                                  mxGetNumberOfDimensions(a) * sizeof(mwSize)) != 0)
            return 0;
        return same_strings(a, stored);
    }
    if (mxGetClassID(a) != mxGetClassID(stored) ||
        mxGetNumberOfDimensions(a) != mxGetNumberOfDimensions(stored) ||
        memcmp(mxGetDimensions(a), mxGetDimensions(stored),
               mxGetNumberOfDimensions(a) * sizeof(mwSize)) != 0)
        return 0;
    size_t bytes = mxGetNumberOfElements(a) * mxGetElementSize(a);
    return bytes == 0 || memcmp(mxGetData(a), mxGetData(stored), bytes) == 0;
}

/* C3D dims of a numeric value: a scalar none (or one when the stored
 * parameter had one), a vector one, else MATLAB's. */
static int numeric_dims(const mxArray *v, const c3d_param *old, int *dims)
{
    size_t nd = mxGetNumberOfDimensions(v), n = mxGetNumberOfElements(v);
    const mwSize *d = mxGetDimensions(v);
    if (old && c3d_param_type(old) != C3D_TYPE_CHAR && c3d_param_ndims(old) > 0) {
        /* as many values as stored: the stored shape (ORIGIN 3 x 1 stays
         * two-dimensional) */
        size_t count = 1;
        for (int i = 0; i < c3d_param_ndims(old); i++) count *= (size_t)c3d_param_dim(old, i);
        if (count == n) {
            for (int i = 0; i < c3d_param_ndims(old); i++) dims[i] = c3d_param_dim(old, i);
            return c3d_param_ndims(old);
        }
    }
    if (n == 1 && (!old || c3d_param_ndims(old) == 0)) return 0;
    if (nd == 2 && (d[0] == 1 || d[1] == 1)) {
        dims[0] = (int)n;
        return 1;
    }
    if (nd > C3D_MAX_DIMS) return -1;
    for (size_t i = 0; i < nd; i++) dims[i] = d[i] > 255 ? 256 : (int)d[i];
    return (int)nd;
}

static c3d_type numeric_type(const mxArray *v, const c3d_param *old)
{
    if (mxIsInt16(v)) return C3D_TYPE_INT16;
    if (mxIsUint8(v) || mxIsLogical(v)) return C3D_TYPE_BYTE;
    if (mxIsSingle(v)) return C3D_TYPE_FLOAT;
    if (old && c3d_param_type(old) != C3D_TYPE_CHAR) return c3d_param_type(old);
    return C3D_TYPE_FLOAT;
}

/* The value as the bytes c3d_set_param takes; NULL (message in msg) when
 * a number does not fit the type. */
static void *numeric_data(const mxArray *v, c3d_type type, char *msg, size_t size)
{
    size_t n = mxGetNumberOfElements(v);
    size_t w = type == C3D_TYPE_INT16 ? 2 : type == C3D_TYPE_BYTE ? 1 : 4;
    unsigned char *out = mxMalloc(n * w + 1);
    for (size_t i = 0; i < n; i++) {
        double x;
        if (mxIsDouble(v))
            x = ((const double *)mxGetData(v))[i];
        else if (mxIsSingle(v))
            x = ((const float *)mxGetData(v))[i];
        else if (mxIsInt16(v))
            x = ((const int16_t *)mxGetData(v))[i];
        else if (mxIsUint8(v) || mxIsLogical(v))
            x = ((const uint8_t *)mxGetData(v))[i];
        else if (mxIsInt32(v))
            x = ((const int32_t *)mxGetData(v))[i];
        else if (mxIsUint16(v))
            x = ((const uint16_t *)mxGetData(v))[i];
        else {
            snprintf(msg, size, "unsupported class %s", mxGetClassName(v));
            return NULL;
        }
        if (type == C3D_TYPE_FLOAT) {
            if (!isfinite(x) || fabs(x) > FLT_MAX) {
                snprintf(msg, size, "%g is not a finite float", x);
                return NULL;
            }
            float fv = (float)x;
            memcpy(out + 4 * i, &fv, 4);
        } else if (type == C3D_TYPE_INT16) {
            if (x != floor(x) || x < -32768 || x > 32767) {
                snprintf(msg, size, "%g does not fit an int16", x);
                return NULL;
            }
            int16_t iv = (int16_t)x;
            memcpy(out + 2 * i, &iv, 2);
        } else {
            if (x != floor(x) || x < 0 || x > 255) {
                snprintf(msg, size, "%g does not fit a byte", x);
                return NULL;
            }
            out[i] = (unsigned char)x;
        }
    }
    return out;
}

/* Strings (a char row, a char matrix's rows or a cell's strings) as a C3D
 * char array: dims {longest, shape...}. */
static char *char_data(const mxArray *v, int *dims, int *nd)
{
    size_t n, longest = 0;
    char **s;
    if (mxIsCell(v)) {
        n = mxGetNumberOfElements(v);
        s = mxMalloc((n ? n : 1) * sizeof *s);
        for (size_t i = 0; i < n; i++) s[i] = c3dmex_cell_string(v, i);
        size_t vd = mxGetNumberOfDimensions(v);
        const mwSize *d = mxGetDimensions(v);
        if (vd == 2 && (d[0] == 1 || d[1] == 1)) {
            dims[1] = (int)n;
            *nd = 2;
        } else {
            *nd = (int)vd + 1;
            for (size_t i = 0; i < vd && i + 1 < C3D_MAX_DIMS; i++) dims[i + 1] = (int)d[i];
        }
    } else {
        size_t rows = mxGetM(v), cols = mxGetN(v);
        n = rows;
        s = mxMalloc((n ? n : 1) * sizeof *s);
        const mxChar *c = mxGetChars(v);
        for (size_t r = 0; r < rows; r++) {
            s[r] = mxMalloc(cols + 1);
            for (size_t k = 0; k < cols; k++) s[r][k] = (char)c[r + rows * k];
            s[r][cols] = '\0';
        }
        if (rows <= 1) {
            *nd = 1;
            n = 1;
            if (rows == 0) {
                s[0] = mxMalloc(1);
                s[0][0] = '\0';
            }
        } else {
            dims[1] = (int)rows;
            *nd = 2;
        }
    }
    for (size_t i = 0; i < n; i++)
        if (strlen(s[i]) > longest) longest = strlen(s[i]);
    dims[0] = (int)(longest > 255 ? 256 : longest);
    char *out = mxMalloc(n * longest + 1);
    memset(out, ' ', n * longest + 1);
    for (size_t i = 0; i < n; i++) {
        memcpy(out + i * longest, s[i], strlen(s[i]));
        mxFree(s[i]);
    }
    mxFree(s);
    return out;
}

static void set_param(builder *b, const char *name, const mxArray *v, const c3d_param *old)
{
    int dims[C3D_MAX_DIMS + 1] = {0};
    int nd;
    c3d_type type;
    void *data;
    char msg[128] = "";
    if (mxIsChar(v) || mxIsCell(v)) {
        type = C3D_TYPE_CHAR;
        data = char_data(v, dims, &nd);
    } else if ((mxIsNumeric(v) || mxIsLogical(v)) && !mxIsComplex(v)) {
        type = numeric_type(v, old);
        nd = numeric_dims(v, old, dims);
        data = nd < 0 ? NULL : numeric_data(v, type, msg, sizeof msg);
        if (nd < 0) snprintf(msg, sizeof msg, "more than %d dimensions", C3D_MAX_DIMS);
    } else {
        data = NULL;
        type = C3D_TYPE_FLOAT;
        nd = 0;
        snprintf(msg, sizeof msg, "a %s is no parameter value", mxGetClassName(v));
    }
    if (!data) FAIL(b, "libc3d:args", "%s: parameter %s: %s", b->fn, name, msg);
    c3d_status st = c3d_set_param(b->f, name, type, nd, dims, data, NULL);
    mxFree(data);
    if (st != C3D_OK && st != C3D_ERR_MANAGED)
        FAIL(b, c3dmex_status_id(st), "%s: parameter %s: %s", b->fn, name, c3d_strerror(st));
}

/* The stored parameter t's field pair (group, param) stands for: the first
 * whose sanitized names match. */
static const c3d_param *stored_param(const c3d_file *f, const char *gfield, const char *pfield)
{
    char g[64], p[64];
    for (size_t i = 0; i < c3d_param_count(f); i++) {
        const c3d_param *q = c3d_param_at(f, i);
        c3dmex_field_name(c3d_param_group_name(q), g, sizeof g);
        c3dmex_field_name(c3d_param_name(q), p, sizeof p);
        if (strcmp(g, gfield) == 0 && strcmp(p, pfield) == 0) return q;
    }
    return NULL;
}

static const c3d_group *stored_group(const c3d_file *f, const char *gfield)
{
    char g[64];
    for (size_t i = 0; i < c3d_group_count(f); i++) {
        c3dmex_field_name(c3d_group_name(c3d_group_at(f, i)), g, sizeof g);
        if (strcmp(g, gfield) == 0) return c3d_group_at(f, i);
    }
    return NULL;
}

/* Stored parameters and groups t.parameters no longer has are removed. */
static void remove_dropped(builder *b, const mxArray *params)
{
    char g[64], p[64], name[300];
    for (size_t i = c3d_param_count(b->f); i-- > 0;) {
        const c3d_param *q = c3d_param_at(b->f, i);
        const char *gname = c3d_param_group_name(q);
        if (!gname[0] || owned(b, gname, c3d_param_name(q))) continue;
        c3dmex_field_name(gname, g, sizeof g);
        c3dmex_field_name(c3d_param_name(q), p, sizeof p);
        const mxArray *group = mxGetField(params, 0, g);
        if (!group || !mxIsStruct(group) || mxGetFieldNumber(group, p) >= 0) continue;
        if (stored_param(b->f, g, p) != q) continue; /* a duplicate: left alone */
        snprintf(name, sizeof name, "%s:%s", gname, c3d_param_name(q));
        c3d_status st = c3d_remove_param(b->f, name);
        if (st != C3D_OK && st != C3D_ERR_MANAGED && st != C3D_ERR_NOT_FOUND)
            FAIL(b, c3dmex_status_id(st), "%s: removing %s: %s", b->fn, name, c3d_strerror(st));
    }
    for (size_t i = c3d_group_count(b->f); i-- > 0;) {
        const c3d_group *gr = c3d_group_at(b->f, i);
        c3dmex_field_name(c3d_group_name(gr), g, sizeof g);
        if (mxGetFieldNumber(params, g) >= 0 || stored_group(b->f, g) != gr) continue;
        if (c3dmex_strieq(c3d_group_name(gr), "EVENT") && field(b->t, "events")) continue;
        snprintf(name, sizeof name, "%s", c3d_group_name(gr));
        c3d_status st = c3d_remove_group(b->f, name);
        if (st != C3D_OK && st != C3D_ERR_MANAGED && st != C3D_ERR_NOT_FOUND)
            FAIL(b, c3dmex_status_id(st), "%s: removing group %s: %s", b->fn, name,
                 c3d_strerror(st));
    }
}

static void apply_parameters(builder *b)
{
    const mxArray *params = field(b->t, "parameters");
    if (!params) return;
    if (!mxIsStruct(params) || mxGetNumberOfElements(params) != 1)
        FAIL(b, "libc3d:args", "%s: parameters must be a struct of groups", b->fn);
    remove_dropped(b, params);
    char name[300];
    for (int gi = 0; gi < mxGetNumberOfFields(params); gi++) {
        const char *gfield = mxGetFieldNameByNumber(params, gi);
        const mxArray *group = mxGetFieldByNumber(params, 0, gi);
        if (!group || !mxIsStruct(group) || mxGetNumberOfElements(group) != 1)
            FAIL(b, "libc3d:args", "%s: parameters.%s must be a struct of parameters", b->fn,
                 gfield);
        const c3d_group *g = stored_group(b->f, gfield);
        const char *gname = g ? c3d_group_name(g) : gfield;
        if (!g && mxGetNumberOfFields(group) == 0) {
            c3d_status st = c3d_add_group(b->f, gfield, "");
            if (st != C3D_OK)
                FAIL(b, c3dmex_status_id(st), "%s: group %s: %s", b->fn, gfield, c3d_strerror(st));
        }
        for (int pi = 0; pi < mxGetNumberOfFields(group); pi++) {
            const char *pfield = mxGetFieldNameByNumber(group, pi);
            const mxArray *v = mxGetFieldByNumber(group, 0, pi);
            const c3d_param *old = stored_param(b->f, gfield, pfield);
            const char *pname = old ? c3d_param_name(old) : pfield;
            if (!v || owned(b, gname, pname)) continue;
            if (old) {
                mxArray *stored = c3dmex_param_value(old);
                int same = same_value(v, stored);
                mxDestroyArray(stored);
                if (same) continue;
            }
            snprintf(name, sizeof name, "%s:%s", gname, pname);
            set_param(b, name, v, old);
        }
    }
}

/* ---- labels -------------------------------------------------------------- */

typedef c3d_status (*set_string)(c3d_file *, size_t, const char *);

static void apply_strings(builder *b, const char *fieldname, const uint32_t *map, size_t n,
                          label_of get, set_string set)
{
    const mxArray *cell = field(b->t, fieldname);
    if (!cell || !mxIsCell(cell) || mxGetNumberOfElements(cell) != n) return;
    for (size_t i = 0; i < n; i++) {
        char *s = c3dmex_cell_string(cell, i);
        const char *now = get(b->f, map[i]);
        if (!now || strcmp(now, s) != 0) {
            c3d_status st = set(b->f, map[i], s);
            if (st != C3D_OK)
                FAIL(b, c3dmex_status_id(st), "%s: %s{%zu} '%s': %s", b->fn, fieldname, i + 1, s,
                     c3d_strerror(st));
        }
        mxFree(s);
    }
}

static void apply_labels(builder *b)
{
    apply_strings(b, "point_labels", b->pmap, b->np, c3d_point_label, c3d_set_point_label);
    apply_strings(b, "point_descriptions", b->pmap, b->np, c3d_point_description,
                  c3d_set_point_description);
    apply_strings(b, "analog_labels", b->cmap, b->nch, c3d_analog_label, c3d_set_analog_label);
    apply_strings(b, "analog_descriptions", b->cmap, b->nch, c3d_analog_description,
                  c3d_set_analog_description);
    apply_strings(b, "analog_units", b->cmap, b->nch, c3d_analog_unit, c3d_set_analog_unit);
}

/* ---- data ---------------------------------------------------------------- */

static double element(const mxArray *a, size_t i)
{
    return mxIsDouble(a) ? ((const double *)mxGetData(a))[i] : ((const float *)mxGetData(a))[i];
}

static int same_float(float a, float b)
{
    return a == b || (isnan(a) && isnan(b));
}

static void apply_points(builder *b)
{
    if (!b->points || b->np == 0 || b->nf == 0) return;
    size_t np = b->np, nf = b->nf;
    size_t chunk = CHUNK_VALUES / (3 * np) ? CHUNK_VALUES / (3 * np) : 1;
    float *xyz = mxMalloc(chunk * np * 3 * sizeof *xyz);
    float *res = mxMalloc(chunk * np * sizeof *res);
    uint8_t *cam = mxMalloc(chunk * np);
    for (size_t f0 = 0; f0 < nf; f0 += chunk) {
        size_t n = nf - f0 < chunk ? nf - f0 : chunk;
        for (size_t p = 0; p < np; p++)
            for (size_t r = 0; r < n; r++) {
                size_t f = f0 + r, o = r * np + p;
                int valid = 1;
                for (size_t k = 0; k < 3; k++) {
                    double v = element(b->points, f + nf * (p + np * k));
                    if (isfinite(v) && fabs(v) > FLT_MAX)
                        FAIL(b, "libc3d:encode", "%s: points(%zu,%zu,%zu) = %g is beyond a float",
                             b->fn, f + 1, p + 1, k + 1, v);
                    if (!isfinite(v)) valid = 0;
                    xyz[3 * o + k] = (float)v;
                }
                if (!valid) xyz[3 * o] = xyz[3 * o + 1] = xyz[3 * o + 2] = NAN;
                double rv = b->residuals ? element(b->residuals, f + nf * p) : 0.0;
                /* a valid point has a residual >= 0 (0: computed) */
                res[o] = valid ? (float)(rv >= 0 && isfinite(rv) ? rv : 0.0) : -1.0f;
                cam[o] =
                    valid && b->cameras ? ((const uint8_t *)mxGetData(b->cameras))[f + nf * p] : 0;
            }
        const float *now = c3d_points(b->f), *now_res = c3d_residuals(b->f);
        const uint8_t *now_cam = c3d_cameras(b->f);
        int same = now && now_res && now_cam;
        c3d_info in;
        c3d_file_info(b->f, &in);
        size_t P = in.points;
        for (size_t r = 0; same && r < n; r++)
            for (size_t p = 0; same && p < np; p++) {
                size_t o = r * np + p, s = (f0 + r) * P + b->pmap[p];
                same = same_float(xyz[3 * o], now[3 * s]) &&
                       same_float(xyz[3 * o + 1], now[3 * s + 1]) &&
                       same_float(xyz[3 * o + 2], now[3 * s + 2]) &&
                       same_float(res[o], now_res[s]) && cam[o] == now_cam[s];
            }
        if (same) continue;
        c3d_status st =
            c3d_set_point_data(b->f, (uint32_t)f0, (uint32_t)n, b->pmap, np, xyz, res, cam);
        if (st != C3D_OK)
            FAIL(b, c3dmex_status_id(st), "%s: setting the points: %s", b->fn, c3d_strerror(st));
    }
    mxFree(xyz);
    mxFree(res);
    mxFree(cam);
}

static void apply_analog(builder *b)
{
    if (!(b->analog || b->analog_raw) || b->nch == 0) return;
    c3d_info in;
    c3d_file_info(b->f, &in);
    uint64_t rows = (uint64_t)b->nf * b->spf;
    size_t nch = b->nch, A = in.analog_channels;
    int integer = in.storage == C3D_STORAGE_INT;
    c3d_channel_scaling *sc = mxMalloc(nch * sizeof *sc);
    for (size_t c = 0; c < nch; c++)
        check_status(b, c3d_analog_scaling(b->f, b->cmap[c], &sc[c]), "reading the scaling");
    size_t chunk = CHUNK_VALUES / nch ? CHUNK_VALUES / nch : 1;
    float *raw = mxMalloc(chunk * nch * sizeof *raw);
    for (uint64_t s0 = 0; s0 < rows; s0 += chunk) {
        size_t n = rows - s0 < chunk ? (size_t)(rows - s0) : chunk;
        for (size_t c = 0; c < nch; c++) {
            double factor = sc[c].scale * sc[c].gen_scale;
            for (size_t r = 0; r < n; r++) {
                size_t i = (size_t)(s0 + r) + (size_t)rows * c;
                double kept = b->analog_raw ? element(b->analog_raw, i) : sc[c].offset;
                double v = kept;
                if (b->analog) {
                    double phys = element(b->analog, i);
                    /* the stored raw sample where it gives this physical value
                     * (the library's own expression, bit for bit) */
                    double from_raw = (kept - sc[c].offset) * sc[c].scale * sc[c].gen_scale;
                    int unchanged =
                        b->analog_raw && (from_raw == phys || (isnan(from_raw) && isnan(phys)));
                    if (!unchanged && factor != 0 && isfinite(factor))
                        v = sc[c].offset + phys / factor;
                    if (!unchanged && integer) v = nearbyint(v);
                }
                if (!isfinite(v) || fabs(v) > FLT_MAX)
                    FAIL(b, "libc3d:encode", "%s: analog(%zu,%zu) gives the raw sample %g", b->fn,
                         (size_t)(s0 + r) + 1, c + 1, v);
                raw[r * nch + c] = (float)v;
            }
        }
        const float *now = c3d_analog_raw(b->f);
        int same = now != NULL;
        for (size_t r = 0; same && r < n; r++)
            for (size_t c = 0; same && c < nch; c++)
                same = same_float(raw[r * nch + c], now[(s0 + r) * A + b->cmap[c]]);
        if (same) continue;
        c3d_status st = c3d_set_analog_raw(b->f, s0, n, b->cmap, nch, raw);
        if (st != C3D_OK)
            FAIL(b, c3dmex_status_id(st), "%s: setting the analog samples: %s", b->fn,
                 c3d_strerror(st));
    }
    mxFree(raw);
    mxFree(sc);
}

/* ---- first frame and events ---------------------------------------------- */

static void apply_first_frame(builder *b)
{
    c3d_info in;
    c3d_file_info(b->f, &in);
    double first = info_number(b->t, "first_frame", in.first_frame);
    if (!(first >= 1 && first <= UINT32_MAX && first == floor(first)))
        FAIL(b, "libc3d:args", "%s: info.first_frame must be a whole number >= 1", b->fn);
    if ((uint32_t)first != in.first_frame)
        check_status(b, c3d_set_first_frame(b->f, (uint32_t)first), "setting the first frame");
}

static c3d_time_base struct_time_base(const mxArray *t)
{
    const mxArray *time = field(t, "time");
    const mxArray *base = time && mxIsStruct(time) ? field(time, "base") : NULL;
    if (!base || !mxIsChar(base)) return C3D_TIME_CAPTURE;
    char *s = mxArrayToString(base);
    c3d_time_base tb = s && c3dmex_strieq(s, "trial") ? C3D_TIME_TRIAL : C3D_TIME_CAPTURE;
    if (s) mxFree(s);
    return tb;
}

typedef struct wanted_event {
    c3d_event ev;
    double time; /* in the struct's time base */
    char *strings[4];
} wanted_event;

static char *event_string(const mxArray *ev, mwIndex i, const char *name)
{
    const mxArray *v = mxGetField(ev, i, name);
    return c3dmex_cell_string(v && mxIsChar(v) ? v : NULL, 0);
}

static double event_number(builder *b, const mxArray *ev, mwIndex i, const char *name, double dflt)
{
    const mxArray *v = mxGetField(ev, i, name);
    if (!v) return dflt;
    if (mxGetNumberOfElements(v) != 1 || !(mxIsNumeric(v) || mxIsLogical(v)))
        FAIL(b, "libc3d:args", "%s: events(%zu).%s must be a number", b->fn, (size_t)i + 1, name);
    return mxGetScalar(v);
}

static void read_event(builder *b, const mxArray *evs, mwIndex i, wanted_event *w)
{
    memset(w, 0, sizeof *w);
    char *source = event_string(evs, i, "source");
    w->ev.source = c3dmex_strieq(source, "header") ? C3D_EVENT_HEADER : C3D_EVENT_PARAMETER;
    mxFree(source);
    w->strings[0] = event_string(evs, i, "label");
    w->strings[1] = event_string(evs, i, "context");
    w->strings[2] = event_string(evs, i, "description");
    w->strings[3] = event_string(evs, i, "subject");
    w->ev.label = w->strings[0];
    w->ev.context = w->strings[1];
    w->ev.description = w->strings[2];
    w->ev.subject = w->strings[3];
    w->time = event_number(b, evs, i, "time", NAN);
    w->ev.icon_id = (int32_t)event_number(b, evs, i, "icon_id", 0);
    w->ev.status = (int)event_number(b, evs, i, "status", 1);
    if (!isfinite(w->time))
        FAIL(b, "libc3d:args", "%s: events(%zu).time must be a finite number", b->fn,
             (size_t)i + 1);
}

static int same_event(const c3d_file *f, const c3d_event *now, const wanted_event *w,
                      c3d_time_base base)
{
    return now->source == w->ev.source && strcmp(now->label, w->ev.label) == 0 &&
           strcmp(now->context ? now->context : "", w->ev.context) == 0 &&
           strcmp(now->description ? now->description : "", w->ev.description) == 0 &&
           strcmp(now->subject ? now->subject : "", w->ev.subject) == 0 &&
           c3d_event_time(f, now, base) == w->time && now->icon_id == w->ev.icon_id &&
           now->status == w->ev.status;
}

static void apply_events(builder *b)
{
    const mxArray *evs = field(b->t, "events");
    if (!evs) return;
    if (!mxIsStruct(evs) && !mxIsEmpty(evs))
        FAIL(b, "libc3d:args", "%s: events must be a struct array", b->fn);
    size_t n = mxIsStruct(evs) ? mxGetNumberOfElements(evs) : 0;
    wanted_event *w = mxMalloc((n ? n : 1) * sizeof *w);
    for (size_t i = 0; i < n; i++) read_event(b, evs, (mwIndex)i, &w[i]);
    int same = c3d_event_count(b->f) == n;
    for (size_t i = 0; same && i < n; i++) {
        c3d_event now;
        same = c3d_event_at(b->f, i, &now) == C3D_OK && same_event(b->f, &now, &w[i], b->base);
    }
    if (!same) {
        for (size_t i = c3d_event_count(b->f); i-- > 0;)
            check_status(b, c3d_remove_event(b->f, i), "removing an event");
        /* stored times: header events count from the first frame, EVENT
         * group times are capture times */
        double origin = c3d_time_origin(b->f, b->base);
        double capture = c3d_time_origin(b->f, C3D_TIME_CAPTURE);
        for (size_t i = 0; i < n; i++) {
            w[i].ev.time = w[i].ev.source == C3D_EVENT_HEADER ? w[i].time - origin
                                                              : w[i].time - origin + capture;
            c3d_status st = c3d_add_event(b->f, &w[i].ev, NULL);
            if (st != C3D_OK)
                FAIL(b, c3dmex_status_id(st), "%s: events(%zu) '%s': %s", b->fn, i + 1,
                     w[i].ev.label, c3d_strerror(st));
        }
    }
    for (size_t i = 0; i < n; i++)
        for (int k = 0; k < 4; k++) mxFree(w[i].strings[k]);
    mxFree(w);
}

c3d_file *c3dmex_build(const mxArray *t, const c3dmex_build_options *opts)
{
    builder b;
    memset(&b, 0, sizeof b);
    b.fn = opts->fn;
    b.t = t;
    if (!mxIsStruct(t) || mxGetNumberOfElements(t) != 1)
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: expected a c3dread struct", b.fn);
    b.base = struct_time_base(t);
    b.f = open_base(t);
    c3d_info in;
    if (b.f) c3d_file_info(b.f, &in);
    read_layout(&b, b.f ? &in : NULL);
    if (!b.f) b.f = new_base(&b);
    apply_layout(&b);
    apply_parameters(&b);
    apply_labels(&b);
    apply_points(&b);
    apply_analog(&b);
    apply_first_frame(&b);
    apply_events(&b);
    mxFree(b.pmap);
    mxFree(b.cmap);
    return b.f;
}
