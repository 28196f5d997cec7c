/* Rotations: the ROTATION group's 6-DOF poses (C-Motion, 2019; spec 7.9).
 * Per rotation frame and segment 17 floats in the file's processor format:
 * a 4x4 local-to-lab transform stored column-major, then a reliability
 * value.  The block lives at ROTATION:DATA_START, after the point/analog
 * data; ROTATION:FRAMES frames of ROTATION:USED segments. */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define POSE_FLOATS         16u
#define STORED_FLOATS       17u /* 16 matrix values + reliability */
#define STORED_BYTES        (STORED_FLOATS * 4u)
#define CHUNK_BYTES         (1u << 20)
#define INVALID_RELIABILITY (-1.0f) /* what writers store for a missing pose */

/* ---- parameters ------------------------------------------------------------ */

static bool param_uint(const c3d_file *f, const char *name, uint32_t *out)
{
    const c3d_param *p = c3d__param(f, "ROTATION", name);
    return p && c3d_param_uint(p, 0, out) == C3D_OK;
}

static bool param_positive(const c3d_file *f, const char *name, double *out)
{
    const c3d_param *p = c3d__param(f, "ROTATION", name);
    return p && c3d_param_double(p, 0, out) == C3D_OK && isfinite(*out) && *out > 0;
}

static uint64_t param_at(const c3d_file *f, const char *name)
{
    const c3d_param *p = c3d__param(f, "ROTATION", name);
    return p ? p->offset : 0;
}

/* RATIO when given, else RATE / POINT:RATE rounded, else 1. */
static uint32_t resolve_ratio(const c3d_file *f)
{
    uint32_t r;
    double rate;
    if (param_uint(f, "RATIO", &r) && r > 0) return r;
    if (param_positive(f, "RATE", &rate) && f->info.point_rate > 0) {
        double q = floor(rate / f->info.point_rate + 0.5);
        if (q >= 1 && q <= C3D_MAX_COUNT) return (uint32_t)q;
    }
    return 1;
}

/* ---- reading ----------------------------------------------------------------- */

/* Lenient: a diagnostic (the open goes on without rotations or with fewer
 * frames); strict: the error, with its static message. */
static c3d_status problem(c3d_file *f, c3d_error *err, c3d_diagnostic_code code, c3d_status st,
                          uint64_t at, const char *param, const char *strict_msg,
                          const char *detail)
{
    if (f->flags & C3D_OPEN_STRICT) return c3d__fail(err, st, strict_msg, at, param);
    c3d__diag(f, code, at, "%s", detail);
    return C3D_OK;
}

/* Decodes frames [first, first+n) of the block at off into the arrays. */
static c3d_status decode_frames(c3d_file *f, c3d_source *src, uint64_t off, size_t first, size_t n)
{
    size_t segs = f->rot.segments, per_frame = (size_t)segs * STORED_BYTES;
    const uint8_t *view;
    c3d_status st = c3d__source_view(src, off + (uint64_t)first * per_frame, n * per_frame, &view);
    if (st != C3D_OK) return st;
    float tmp[STORED_FLOATS];
    for (size_t fr = 0; fr < n; fr++) {
        for (size_t s = 0; s < segs; s++) {
            size_t k = (first + fr) * segs + s;
            c3d__decode_f32_array(tmp, view + (fr * segs + s) * STORED_BYTES, STORED_FLOATS,
                                  f->processor);
            memcpy(f->rot.poses + k * POSE_FLOATS, tmp, POSE_FLOATS * sizeof(float));
            f->rot.reliability[k] = tmp[POSE_FLOATS];
        }
    }
    return C3D_OK;
}

static c3d_status alloc_arrays(const c3d_alloc *al, size_t frames, size_t segs, float **poses,
                               float **rel)
{
    size_t n, floats;
    *poses = *rel = NULL;
    if (!c3d__mul_size(frames, segs, &n) ||
        !c3d__mul_size(n, POSE_FLOATS * sizeof(float), &floats) || n > SIZE_MAX / sizeof(float))
        return C3D_ERR_TOO_LARGE;
    if (n == 0) return C3D_OK;
    *poses = c3d__malloc(al, floats);
    *rel = c3d__malloc(al, n * sizeof(float));
    if (*poses && *rel) return C3D_OK;
    c3d__free(al, *poses);
    c3d__free(al, *rel);
    *poses = *rel = NULL;
    return C3D_ERR_NOMEM;
}

/* The frames that fit in the file from off on (a truncated block keeps its
 * whole frames, as the point data does). */
static c3d_status frames_held(c3d_file *f, c3d_error *err, uint64_t off, uint32_t declared,
                              uint32_t *held)
{
    uint64_t per_frame = (uint64_t)f->rot.segments * STORED_BYTES;
    uint64_t have = f->file_size - off, fit = have / per_frame;
    *held = declared;
    if (fit >= declared) return C3D_OK;
    char msg[160];
    snprintf(msg, sizeof msg,
             "ROTATION block holds %llu of %u frames of %u segments; the rest is missing",
             (unsigned long long)fit, declared, f->rot.segments);
    *held = (uint32_t)fit;
    return problem(f, err, C3D_DIAG_TRUNCATED_DATA, C3D_ERR_TRUNCATED, off + fit * per_frame,
                   "ROTATION:FRAMES", "strict: the ROTATION block runs past the end of the file",
                   msg);
}

/* Where the block starts: after the parameters and inside the file. */
static c3d_status locate_block(c3d_file *f, c3d_error *err, uint64_t *off, bool *usable)
{
    uint32_t ds = 0;
    char msg[160];
    uint64_t at = param_at(f, "DATA_START");
    *usable = false;
    if (!param_uint(f, "DATA_START", &ds)) {
        snprintf(msg, sizeof msg,
                 "ROTATION:USED is %u but ROTATION:DATA_START is missing; rotations ignored",
                 f->rot.segments);
        return problem(f, err, C3D_DIAG_MISSING_PARAM, C3D_ERR_BAD_PARAMETERS, param_at(f, "USED"),
                       "ROTATION:DATA_START", "strict: ROTATION:DATA_START is missing", msg);
    }
    uint32_t params_end =
        f->header.parameter_block + (f->parameter_blocks ? f->parameter_blocks : 1);
    if (ds < params_end || (uint64_t)(ds - 1) * C3D_BLOCK > f->file_size) {
        snprintf(msg, sizeof msg,
                 "ROTATION:DATA_START %u is not a block after the parameters inside the file; "
                 "rotations ignored",
                 ds);
        return problem(f, err, C3D_DIAG_BAD_VALUE, C3D_ERR_BAD_DATA, at, "ROTATION:DATA_START",
                       "strict: ROTATION:DATA_START cannot be the rotation block", msg);
    }
    *off = (uint64_t)(ds - 1) * C3D_BLOCK;
    uint64_t data_end = f->data_offset + (uint64_t)f->info.frames * f->frame_bytes;
    if (*off < data_end && *off >= f->data_offset && data_end > f->data_offset) {
        /* readable, but the same bytes cannot be both */
        snprintf(msg, sizeof msg, "ROTATION:DATA_START %u lies inside the point/analog data", ds);
        c3d_status st =
            problem(f, err, C3D_DIAG_BAD_VALUE, C3D_ERR_BAD_DATA, at, "ROTATION:DATA_START",
                    "strict: the ROTATION block overlaps the point/analog data", msg);
        if (st != C3D_OK) return st;
    }
    *usable = true;
    return C3D_OK;
}

/* FRAMES when given (int16 read unsigned, or float for long files), else
 * the point frames times the ratio. */
static uint32_t declared_frames(const c3d_file *f)
{
    const c3d_param *p = c3d__param(f, "ROTATION", "FRAMES");
    double v;
    uint32_t u;
    if (p && p->type == C3D_TYPE_INT16 && c3d_param_uint(p, 0, &u) == C3D_OK) return u;
    if (p && c3d_param_double(p, 0, &v) == C3D_OK && v >= 0 && v <= 4294967295.0 && v == floor(v))
        return (uint32_t)v;
    uint64_t n = (uint64_t)f->info.frames * f->rot.ratio;
    return n > UINT32_MAX ? UINT32_MAX : (uint32_t)n;
}

c3d_status c3d__read_rotations(c3d_file *f, c3d_source *src, c3d_error *err)
{
    uint32_t used;
    bool summary = (f->flags & C3D_OPEN_PARAMS_ONLY) != 0;
    if (summary && !(f->flags & C3D_OPEN_SCAN_DATA)) return C3D_OK;
    if (!param_uint(f, "USED", &used) || used == 0) return C3D_OK;
    f->rot.in_file = true;
    if (used > C3D_MAX_COUNT) /* an int16 count read unsigned cannot be more */
        return problem(f, err, C3D_DIAG_BAD_VALUE, C3D_ERR_BAD_PARAMETERS, param_at(f, "USED"),
                       "ROTATION:USED", "strict: ROTATION:USED is unusable",
                       "ROTATION:USED is out of range; rotations ignored");
    f->rot.segments = used;
    f->rot.ratio = resolve_ratio(f);
    double rate;
    f->rot.rate = param_positive(f, "RATE", &rate) ? rate : f->info.point_rate * f->rot.ratio;
    uint64_t off;
    bool usable;
    c3d_status st = locate_block(f, err, &off, &usable);
    uint32_t frames = 0;
    if (st == C3D_OK && usable) st = frames_held(f, err, off, declared_frames(f), &frames);
    if (st != C3D_OK || !usable) {
        f->rot.segments = 0;
        return st;
    }
    if (summary) { /* the checks and the summary of a full open, no poses */
        f->rot.frames = frames;
        f->rot.described = true;
        return C3D_OK;
    }
    st = alloc_arrays(&f->al, frames, used, &f->rot.poses, &f->rot.reliability);
    if (st != C3D_OK)
        return c3d__fail(err, st, st == C3D_ERR_TOO_LARGE ? "ROTATION block too large" : NULL, off,
                         "ROTATION:FRAMES");
    f->rot.frames = frames;
    size_t per_frame = (size_t)used * STORED_BYTES;
    size_t chunk = per_frame >= CHUNK_BYTES ? 1 : CHUNK_BYTES / per_frame;
    for (size_t fr = 0; fr < frames && st == C3D_OK; fr += chunk)
        st = decode_frames(f, src, off, fr, frames - fr < chunk ? frames - fr : chunk);
    if (st != C3D_OK)
        return c3d__fail(err, st, "cannot read the ROTATION block", off, "ROTATION:DATA_START");
    f->rot.present = true;
    return C3D_OK;
}

void c3d__free_rotations(c3d_file *f)
{
    c3d__free(&f->al, f->rot.poses);
    c3d__free(&f->al, f->rot.reliability);
    f->rot.poses = f->rot.reliability = NULL;
}

/* ---- writing ----------------------------------------------------------------- */

bool c3d__rotation_bytes(const c3d_file *f, size_t *bytes)
{
    size_t n;
    *bytes = 0;
    if (!f->rot.present) return true;
    return c3d__mul_size(f->rot.frames, f->rot.segments, &n) &&
           c3d__mul_size(n, STORED_BYTES, bytes);
}

static bool pose_finite(const float *m)
{
    for (unsigned i = 0; i < POSE_FLOATS; i++)
        if (!isfinite(m[i])) return false;
    return true;
}

static bool pose_valid(float reliability, const float *m)
{
    return reliability >= 0 && pose_finite(m);
}

/* DEC has no NaN or infinity: an invalid pose with such values is written
 * as zeros with a negative reliability (what it means stays the same). */
static c3d_status encode_dec_pose(uint8_t *b, const float *m, float rel)
{
    bool blank = !pose_valid(rel, m) && (!pose_finite(m) || !isfinite(rel));
    if (blank && !(isfinite(rel) && rel < 0)) rel = INVALID_RELIABILITY;
    for (unsigned i = 0; i < POSE_FLOATS; i++)
        if (c3d_encode_f32(b + 4 * i, blank ? 0.0f : m[i], C3D_PROC_DEC) != C3D_OK)
            return C3D_ERR_ENCODE;
    return c3d_encode_f32(b + 4 * POSE_FLOATS, rel, C3D_PROC_DEC) == C3D_OK ? C3D_OK
                                                                            : C3D_ERR_ENCODE;
}

c3d_status c3d__encode_rotations(const c3d_file *f, c3d_processor proc, uint8_t *out,
                                 c3d_error *err)
{
    size_t segs = f->rot.segments, n = (size_t)f->rot.frames * segs;
    bool big = proc == C3D_PROC_MIPS;
    float tmp[STORED_FLOATS];
    for (size_t k = 0; k < n; k++, out += STORED_BYTES) {
        const float *m = f->rot.poses + k * POSE_FLOATS;
        if (proc == C3D_PROC_DEC) {
            if (encode_dec_pose(out, m, f->rot.reliability[k]) == C3D_OK) continue;
            char where[96];
            snprintf(where, sizeof where, "ROTATION:LABELS %s", c3d_rotation_label(f, k % segs));
            return c3d__fail(err, C3D_ERR_ENCODE,
                             "rotation value cannot be stored in this float format", 0, where);
        }
        memcpy(tmp, m, POSE_FLOATS * sizeof(float));
        tmp[POSE_FLOATS] = f->rot.reliability[k];
        c3d__encode_bits32_array(out, tmp, STORED_FLOATS,
                                 big); /* IEEE: the bits, NaN payloads kept */
    }
    return C3D_OK;
}

/* ---- accessors --------------------------------------------------------------- */

/* The summary (count, frames, rate, ratio, labels) is known: poses held,
 * or a C3D_OPEN_SCAN_DATA open described them. */
static bool rot_known(const c3d_file *f)
{
    return f->rot.present || f->rot.described;
}

size_t c3d_rotation_count(const c3d_file *f)
{
    return f && rot_known(f) ? f->rot.segments : 0;
}
uint32_t c3d_rotation_frames(const c3d_file *f)
{
    return f && rot_known(f) ? f->rot.frames : 0;
}
double c3d_rotation_rate(const c3d_file *f)
{
    return f && rot_known(f) ? f->rot.rate : 0.0;
}
uint32_t c3d_rotation_ratio(const c3d_file *f)
{
    return f && rot_known(f) ? f->rot.ratio : 0;
}
const float *c3d_rotations(const c3d_file *f)
{
    return f && f->rot.present ? f->rot.poses : NULL;
}
const float *c3d_rotation_reliability(const c3d_file *f)
{
    return f && f->rot.present ? f->rot.reliability : NULL;
}

/* Entry i of LABELS, LABELS2, ... (255 a parameter when split). */
const char *c3d_rotation_label(const c3d_file *f, size_t i)
{
    if (!f || !rot_known(f) || i >= f->rot.segments) return NULL;
    size_t seen = 0;
    for (size_t k = 1; k <= C3D_MAX_CONTINUATIONS; k++) {
        const c3d_param *p = c3d__continuation(f, "ROTATION", "LABELS", k);
        if (!p) break;
        if (p->type != C3D_TYPE_CHAR) continue;
        if (i < seen + p->elements) return p->strings[i - seen];
        seen += p->elements;
    }
    return "";
}

int c3d_rotation_valid(const c3d_file *f, uint32_t frame, size_t seg)
{
    if (!f || !f->rot.present || frame >= f->rot.frames || seg >= f->rot.segments) return 0;
    size_t k = (size_t)frame * f->rot.segments + seg;
    return pose_valid(f->rot.reliability[k], f->rot.poses + k * POSE_FLOATS);
}

c3d_status c3d_copy_rotations(const c3d_file *f, uint32_t first, uint32_t nframes, size_t seg0,
                              size_t nseg, float *out_poses, float *out_rel)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    uint32_t frames = c3d_rotation_frames(f);
    size_t segs = c3d_rotation_count(f);
    if (first > frames || nframes > frames - first || seg0 > segs || nseg > segs - seg0)
        return C3D_ERR_RANGE;
    for (size_t fr = 0; fr < nframes; fr++) {
        size_t k = (size_t)(first + fr) * segs + seg0, o = fr * nseg;
        if (out_poses && nseg)
            memcpy(out_poses + o * POSE_FLOATS, f->rot.poses + k * POSE_FLOATS,
                   (size_t)nseg * POSE_FLOATS * sizeof(float));
        if (out_rel && nseg)
            memcpy(out_rel + o, f->rot.reliability + k, (size_t)nseg * sizeof(float));
    }
    return C3D_OK;
}

/* ---- edits ------------------------------------------------------------------- */

/* Spec 6.2's rule for POINT:FRAMES, applied to ROTATION:FRAMES. */
c3d_status c3d__write_rotation_frames(c3d_file *f)
{
    if (!f->rot.present) return C3D_OK;
    uint32_t n = f->rot.frames;
    return n < C3D_MAX_COUNT ? c3d__put_int16(f, "ROTATION", "FRAMES", (int32_t)n)
                             : c3d__put_float(f, "ROTATION", "FRAMES", (float)n);
}

/* The arrays being replaced: kept by an armed undo, else freed. */
static void retire_arrays(c3d_file *f)
{
    layout_undo *u = &f->undo;
    if (u->armed && !u->rotations_saved) {
        u->rotations = f->rot;
        u->rotations_saved = true;
    } else {
        c3d__free_rotations(f);
    }
}

static void blank_pose(float *m, float *rel)
{
    for (unsigned i = 0; i < POSE_FLOATS; i++) m[i] = NAN;
    *rel = INVALID_RELIABILITY;
}

c3d_status c3d__reshape_rotations(c3d_file *f, size_t frame0, uint32_t n)
{
    if (!f->rot.present) return C3D_OK;
    uint64_t want = (uint64_t)n * f->rot.ratio, src0 = (uint64_t)frame0 * f->rot.ratio;
    if (want > UINT32_MAX) return C3D_ERR_TOO_LARGE;
    size_t segs = f->rot.segments;
    float *poses, *rel;
    c3d_status st = alloc_arrays(&f->al, (size_t)want, segs, &poses, &rel);
    if (st != C3D_OK) return st;
    for (size_t fr = 0; fr < want; fr++) {
        uint64_t from = src0 + fr;
        for (size_t s = 0; s < segs; s++) {
            size_t k = fr * segs + s;
            if (from >= f->rot.frames) {
                blank_pose(poses + k * POSE_FLOATS, rel + k);
                continue;
            }
            size_t o = (size_t)from * segs + s;
            memcpy(poses + k * POSE_FLOATS, f->rot.poses + o * POSE_FLOATS,
                   POSE_FLOATS * sizeof(float));
            rel[k] = f->rot.reliability[o];
        }
    }
    retire_arrays(f);
    f->rot.poses = poses;
    f->rot.reliability = rel;
    f->rot.frames = (uint32_t)want;
    return C3D_OK;
}

static int label_cmp(const void *a, const void *b)
{
    const unsigned char *x = *(const unsigned char *const *)a,
                        *y = *(const unsigned char *const *)b;
    for (;; x++, y++) {
        int cx = *x >= 'a' && *x <= 'z' ? *x - 32 : *x, cy = *y >= 'a' && *y <= 'z' ? *y - 32 : *y;
        if (cx != cy || !cx) return cx - cy;
    }
}

/* Labels are lookup keys: present, 1..255 characters, unique (ASCII case
 * folded, as the other label lists). */
static c3d_status check_labels(const c3d_file *f, const char *const *labels, size_t n)
{
    if (n && !labels) return C3D_ERR_INVALID_ARG;
    for (size_t i = 0; i < n; i++)
        if (!labels[i] || !labels[i][0] || strlen(labels[i]) > 255) return C3D_ERR_INVALID_ARG;
    if (n < 2) return C3D_OK;
    const char **sorted = c3d__malloc(&f->al, n * sizeof *sorted);
    if (!sorted) return C3D_ERR_NOMEM;
    memcpy(sorted, labels, n * sizeof *sorted);
    qsort(sorted, n, sizeof *sorted, label_cmp);
    c3d_status st = C3D_OK;
    for (size_t i = 1; i < n && st == C3D_OK; i++)
        if (label_cmp(&sorted[i - 1], &sorted[i]) == 0) st = C3D_ERR_EXISTS;
    c3d__free(&f->al, sorted);
    return st;
}

/* Spec 7.9: the rotation rate is a whole multiple of POINT:RATE. */
static c3d_status ratio_for(const c3d_file *f, double rate, uint32_t *ratio)
{
    if (!(rate > 0) || !isfinite(rate)) return C3D_ERR_INVALID_ARG;
    double pr = f->info.point_rate;
    if (!(pr > 0)) {
        *ratio = 1;
        return C3D_OK;
    }
    double q = floor(rate / pr + 0.5);
    if (q < 1 || q > C3D_MAX_COUNT || fabs(q * pr - rate) > 1e-6 * rate) return C3D_ERR_INVALID_ARG;
    *ratio = (uint32_t)q;
    return C3D_OK;
}

static c3d_status write_rotation_params(c3d_file *f, const char *const *labels, uint32_t nseg)
{
    char **items = c3d__calloc(&f->al, nseg ? nseg : 1, sizeof *items);
    if (!items) return C3D_ERR_NOMEM;
    for (uint32_t i = 0; i < nseg; i++) items[i] = (char *)(uintptr_t)labels[i];
    c3d_status st = c3d__put_int16(f, "ROTATION", "USED", (int32_t)nseg);
    if (st == C3D_OK) st = c3d__put_string_list(f, "ROTATION", "LABELS", items, nseg);
    for (uint32_t i = 0; i < nseg; i++) items[i] = (char *)(uintptr_t) "";
    if (st == C3D_OK && !c3d__param(f, "ROTATION", "DESCRIPTIONS"))
        st = c3d__put_string_list(f, "ROTATION", "DESCRIPTIONS", items, nseg);
    c3d__free(&f->al, items);
    if (st == C3D_OK) st = c3d__put_float(f, "ROTATION", "RATE", (float)f->rot.rate);
    if (st == C3D_OK) st = c3d__put_int16(f, "ROTATION", "RATIO", (int32_t)f->rot.ratio);
    if (st == C3D_OK &&
        !c3d__param(f, "ROTATION", "DATA_START")) /* the save writes the real value */
        st = c3d__put_int16(f, "ROTATION", "DATA_START", 0);
    if (st == C3D_OK) st = c3d__write_rotation_frames(f);
    return st;
}

static void fill_poses(c3d_rotation_data *r, const float *poses, const float *rel)
{
    size_t n = (size_t)r->frames * r->segments;
    if (n) memcpy(r->poses, poses, n * POSE_FLOATS * sizeof(float));
    for (size_t k = 0; k < n; k++)
        r->reliability[k] = rel                                    ? rel[k]
                            : pose_finite(poses + k * POSE_FLOATS) ? 0.0f
                                                                   : INVALID_RELIABILITY;
}

static c3d_status edit_set_rotations(c3d_file *f, const char *const *labels, size_t count,
                                     uint32_t frames, double rate, const float *poses,
                                     const float *reliability)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (count == 0) return c3d_remove_rotations(f);
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_ERR_NO_DATA;
    if (count > C3D_MAX_COUNT) return C3D_ERR_TOO_LARGE;
    uint32_t nseg = (uint32_t)count;
    if (frames && !poses) return C3D_ERR_INVALID_ARG;
    c3d_rotation_data r = {0};
    c3d_status st = ratio_for(f, rate, &r.ratio);
    if (st == C3D_OK) st = check_labels(f, labels, nseg);
    if (st == C3D_OK) st = alloc_arrays(&f->al, frames, nseg, &r.poses, &r.reliability);
    if (st != C3D_OK) return st;
    r.present = true;
    r.in_file = f->rot.in_file;
    r.segments = nseg;
    r.frames = frames;
    r.rate = rate;
    fill_poses(&r, poses, reliability);
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) {
        c3d__free(&f->al, r.poses);
        c3d__free(&f->al, r.reliability);
        return C3D_ERR_NOMEM;
    }
    c3d_rotation_data old = f->rot;
    f->rot = r;
    st = write_rotation_params(f, labels, nseg);
    if (st != C3D_OK) { /* the arrays and ROTATION parameters the handle had come back */
        c3d__param_undo_restore(f, &u);
        c3d__free_rotations(f);
        f->rot = old;
        return st;
    }
    c3d__param_undo_drop(f, &u);
    c3d__free(&f->al, old.poses);
    c3d__free(&f->al, old.reliability);
    return C3D_OK;
}

static c3d_status edit_remove_rotations(c3d_file *f)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (c3d_find_group(f, "ROTATION")) {
        c3d_status st = c3d_remove_group(f, "ROTATION");
        if (st != C3D_OK) return st;
    }
    c3d__free_rotations(f);
    bool in_file = f->rot.in_file;
    memset(&f->rot, 0, sizeof f->rot);
    f->rot.in_file = in_file;
    return C3D_OK;
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_set_rotations(c3d_file *file, const char *const *labels, size_t nseg,
                             uint32_t frames, double rate, const float *poses,
                             const float *reliability)
{
    return c3d__edited(file,
                       edit_set_rotations(file, labels, nseg, frames, rate, poses, reliability),
                       "c3d_set_rotations", NULL);
}

c3d_status c3d_remove_rotations(c3d_file *file)
{
    return c3d__edited(file, edit_remove_rotations(file), "c3d_remove_rotations", NULL);
}
