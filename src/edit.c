/* Edits of the model: points, channels, frames, data and events.  Each edit
 * reshapes the handle's arrays and writes the parameters it concerns. */
#include "c3d_internal.h"
#include "kinds.h"

#include <math.h>
#include <string.h>

/* ---- helpers --------------------------------------------------------------- */

static float invalid_word4(void)
{
    return -1.0f;
}

/* The fourth word for a valid point, in the form the word4 array holds. */
static float make_word4(const c3d_file *f, float residual, uint8_t cameras)
{
    double s = f->word4_scale > 0 ? f->word4_scale : 1.0;
    double r = residual > 0 ? floor(residual / s + 0.5) : 0.0;
    if (r > 255) r = 255;
    return (float)(((cameras & 0x7F) << 8) | (int)r);
}

static char **copy_list(c3d_file *f, const c3d_labels *l, size_t extra)
{
    char **items = c3d__calloc(&f->al, l->count + extra + 1, sizeof *items);
    if (items) memcpy(items, l->items, l->count * sizeof *items);
    return items; /* strings still owned by the model */
}

static bool label_taken(const c3d_labels *l, const char *label, size_t except)
{
    for (size_t i = 0; i < l->count; i++)
        if (i != except && c3d__strcaseeq(l->items[i], label)) return true;
    return false;
}

/* Writes one entry of a POINT or ANALOG string list, keeping the others
 * (the model is derived again by the caller). */
static c3d_status put_list_entry(c3d_file *f, const char *group, const char *name,
                                 const c3d_labels *l, size_t index, const char *value)
{
    char **items = copy_list(f, l, 0);
    if (!items) return C3D_ERR_NOMEM;
    items[index] = (char *)(uintptr_t)value;
    c3d_status st = c3d__put_string_list(f, group, name, items, l->count);
    c3d__free(&f->al, items);
    return st;
}

/* The same as a whole edit: all of it, or (out of memory) none of it. */
static c3d_status set_list_entry(c3d_file *f, const char *group, const char *name,
                                 const c3d_labels *l, size_t index, const char *value)
{
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    return c3d__param_undo_finish(f, &u, put_list_entry(f, group, name, l, index, value));
}

static bool text_ok(const char *s)
{
    return s && strlen(s) <= 255;
}

static c3d_status edit_set_point_label(c3d_file *f, size_t i, const char *label)
{
    if (!f || !text_ok(label) || !label[0]) return C3D_ERR_INVALID_ARG;
    if (i >= f->info.points) return C3D_ERR_RANGE;
    if (label_taken(&f->point_labels, label, i)) return C3D_ERR_EXISTS;
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    /* the kind lists (POINT:ANGLES ...) follow the new name (kinds.c) */
    const char *cur = c3d_point_label(f, i);
    char *old = c3d__strndup(&f->al, cur, strlen(cur));
    c3d_status st = old ? c3d__kinds_add_alias(f, i, label) : C3D_ERR_NOMEM;
    if (st == C3D_OK) st = put_list_entry(f, "POINT", "LABELS", &f->point_labels, i, label);
    if (st == C3D_OK) st = c3d__kinds_drop_renamed(f, old, i, label);
    c3d__free(&f->al, old);
    return c3d__param_undo_finish(f, &u, st);
}

static c3d_status edit_set_point_description(c3d_file *f, size_t i, const char *text)
{
    if (!f || !text_ok(text)) return C3D_ERR_INVALID_ARG;
    if (i >= f->info.points) return C3D_ERR_RANGE;
    return set_list_entry(f, "POINT", "DESCRIPTIONS", &f->point_descriptions, i, text);
}

static c3d_status edit_set_analog_label(c3d_file *f, size_t i, const char *label)
{
    if (!f || !text_ok(label) || !label[0]) return C3D_ERR_INVALID_ARG;
    if (i >= f->info.analog_channels) return C3D_ERR_RANGE;
    if (label_taken(&f->analog_labels, label, i)) return C3D_ERR_EXISTS;
    return set_list_entry(f, "ANALOG", "LABELS", &f->analog_labels, i, label);
}

static c3d_status edit_set_analog_description(c3d_file *f, size_t i, const char *text)
{
    if (!f || !text_ok(text)) return C3D_ERR_INVALID_ARG;
    if (i >= f->info.analog_channels) return C3D_ERR_RANGE;
    return set_list_entry(f, "ANALOG", "DESCRIPTIONS", &f->analog_descriptions, i, text);
}

static c3d_status edit_set_analog_unit(c3d_file *f, size_t i, const char *unit)
{
    if (!f || !text_ok(unit)) return C3D_ERR_INVALID_ARG;
    if (i >= f->info.analog_channels) return C3D_ERR_RANGE;
    return set_list_entry(f, "ANALOG", "UNITS", &f->analog_units, i, unit);
}

/* ---- reshaping the arrays -------------------------------------------------- */

typedef struct point_arrays {
    float *xyz, *res, *w4;
    uint8_t *cam;
} point_arrays;

/* The stored-value arrays, and the derived ones when derived is true. */
static c3d_status alloc_points(c3d_file *f, size_t n, bool derived, point_arrays *a)
{
    a->xyz = c3d__malloc(&f->al, n * 3 * sizeof(float));
    a->w4 = c3d__malloc(&f->al, n * sizeof(float));
    if (derived) {
        a->res = c3d__malloc(&f->al, n * sizeof(float));
        a->cam = c3d__malloc(&f->al, n);
    }
    if (a->xyz && a->w4 && (!derived || (a->res && a->cam))) return C3D_OK;
    c3d__free(&f->al, a->xyz);
    c3d__free(&f->al, a->res);
    c3d__free(&f->al, a->w4);
    c3d__free(&f->al, a->cam);
    return C3D_ERR_NOMEM;
}

/* ---- undo for layout edits ------------------------------------------------- */
/* A layout edit swaps in new arrays and counts, then writes parameters and
 * refreshes the model; when any of that fails, the arrays and counts the
 * handle had come back, so that counts, arrays and model always agree. */

static void free_points_of(c3d_file *f, float *xyz, float *res, float *w4, uint8_t *cam)
{
    c3d__free(&f->al, xyz);
    c3d__free(&f->al, res);
    c3d__free(&f->al, w4);
    c3d__free(&f->al, cam);
}

/* (the parameter section and header are copied first: the only step that
 * may fail, before anything has changed) */
static c3d_status arm_undo(c3d_file *f)
{
    layout_undo *u = &f->undo;
    memset(u, 0, sizeof *u);
    if (c3d__param_undo_take(f, &u->params) != C3D_OK) return C3D_ERR_NOMEM;
    u->armed = true;
    u->derived = atomic_load(&f->derived);
    u->info = f->info;
    u->frame_bytes = f->frame_bytes;
    u->analog_samples = f->analog_samples;
    return C3D_OK;
}

static void commit_undo(c3d_file *f)
{
    layout_undo *u = &f->undo;
    c3d__param_undo_drop(f, &u->params);
    if (u->points_saved) free_points_of(f, u->points, u->residuals, u->word4, u->cameras);
    if (u->analog_saved) {
        c3d__free(&f->al, u->analog_raw);
        c3d__free(&f->al, u->analog_phys);
    }
    if (u->rotations_saved) {
        c3d__free(&f->al, u->rotations.poses);
        c3d__free(&f->al, u->rotations.reliability);
    }
    memset(u, 0, sizeof *u);
}

static void roll_back(c3d_file *f)
{
    layout_undo *u = &f->undo;
    c3d__param_undo_restore(f, &u->params);
    if (u->points_saved) {
        free_points_of(f, f->points, f->residuals, f->word4, f->cameras);
        f->points = u->points;
        f->residuals = u->residuals;
        f->word4 = u->word4;
        f->cameras = u->cameras;
    }
    if (u->analog_saved) {
        c3d__free(&f->al, f->analog_raw);
        c3d__free(&f->al, f->analog_phys);
        f->analog_raw = u->analog_raw;
        f->analog_phys = u->analog_phys;
    }
    if (u->rotations_saved) {
        c3d__free_rotations(f);
        f->rot = u->rotations;
    }
    atomic_store(&f->derived, u->derived);
    f->info = u->info;
    f->frame_bytes = u->frame_bytes;
    f->analog_samples = u->analog_samples;
    memset(u, 0, sizeof *u);
}

static void install_points(c3d_file *f, point_arrays *a)
{
    layout_undo *u = &f->undo;
    if (u->armed && !u->points_saved) { /* keep the first arrays for a roll-back */
        u->points = f->points;
        u->residuals = f->residuals;
        u->word4 = f->word4;
        u->cameras = f->cameras;
        u->points_saved = true;
    } else {
        free_points_of(f, f->points, f->residuals, f->word4, f->cameras);
    }
    f->points = a->xyz;
    f->residuals = a->res;
    f->word4 = a->w4;
    f->cameras = a->cam;
}

/* New point arrays of nframes x npoints; entry (fr, j) comes from old frame
 * frame0 + fr and old point map[j] (map NULL: j), or is invalid when
 * map[j] < 0 or the old frame does not exist. */
static c3d_status reshape_points(c3d_file *f, size_t nframes, size_t npoints, size_t frame0,
                                 const long *map)
{
    size_t total, oldp = f->info.points, oldf = f->info.frames;
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_ERR_NO_DATA;
    if (!c3d__mul_size(nframes, npoints, &total) || total > SIZE_MAX / 12) return C3D_ERR_TOO_LARGE;
    point_arrays a = {0};
    /* residuals and cameras made before (or set) go along; else they are
     * made from the fourth words when asked for */
    bool derived = c3d__has_derived(f, C3D_DERIVED_RESIDUALS | C3D_DERIVED_CAMERAS);
    if (total == 0) {
        install_points(f, &a);
        return C3D_OK;
    }
    c3d_status st = alloc_points(f, total, derived, &a);
    if (st != C3D_OK) return st;
    for (size_t fr = 0; fr < nframes; fr++) {
        for (size_t j = 0; j < npoints; j++) {
            size_t k = fr * npoints + j;
            long src = map ? map[j] : (long)j;
            size_t ofr = frame0 + fr;
            if (src < 0 || ofr >= oldf || (size_t)src >= oldp || !f->points) {
                a.xyz[3 * k] = a.xyz[3 * k + 1] = a.xyz[3 * k + 2] = NAN;
                if (derived) {
                    a.res[k] = -1.0f;
                    a.cam[k] = 0;
                }
                a.w4[k] = invalid_word4();
                continue;
            }
            size_t o = ofr * oldp + (size_t)src;
            memcpy(a.xyz + 3 * k, f->points + 3 * o, 3 * sizeof(float));
            if (derived) {
                a.res[k] = f->residuals[o];
                a.cam[k] = f->cameras[o];
            }
            a.w4[k] = f->word4[o];
        }
    }
    install_points(f, &a);
    return C3D_OK;
}

/* Same for analog: nsamples_per_frame fixed; channel map as above. */
static c3d_status reshape_analog(c3d_file *f, size_t nframes, size_t nch, size_t frame0,
                                 const long *map)
{
    size_t n = f->info.samples_per_frame, oldc = f->info.analog_channels;
    uint64_t old_samples = f->analog_samples;
    size_t samples, total;
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_ERR_NO_DATA;
    if (!c3d__mul_size(nframes, n, &samples) || !c3d__mul_size(samples, nch, &total) ||
        total > SIZE_MAX / 8)
        return C3D_ERR_TOO_LARGE;
    float *raw = NULL;
    if (total && !(raw = c3d__malloc(&f->al, total * sizeof(float)))) return C3D_ERR_NOMEM;
    for (size_t s = 0; s < samples; s++) {
        uint64_t os = (uint64_t)frame0 * n + s;
        for (size_t c = 0; c < nch; c++) {
            long src = map ? map[c] : (long)c;
            bool have = src >= 0 && (size_t)src < oldc && os < old_samples && f->analog_raw;
            raw[s * nch + c] = have ? f->analog_raw[os * oldc + (size_t)src] : 0.0f;
        }
    }
    layout_undo *u = &f->undo;
    if (u->armed && !u->analog_saved) {
        u->analog_raw = f->analog_raw;
        u->analog_phys = f->analog_phys;
        u->analog_saved = true;
    } else {
        c3d__free(&f->al, f->analog_raw);
        c3d__free(&f->al, f->analog_phys);
    }
    f->analog_raw = raw;
    f->analog_phys = NULL; /* made again from the new raw samples when asked for */
    c3d__set_derived(f, C3D_DERIVED_ANALOG_PHYSICAL, false);
    f->analog_samples = samples;
    return C3D_OK;
}

static void layout_changed(c3d_file *f)
{
    f->edited_layout = true;
    f->edited_data = true;
    c3d__vec_free(&f->al, &f->exceptions);
}

/* ---- points and channels ------------------------------------------------- */

static c3d_status write_point_lists(c3d_file *f, char **labels, char **descriptions, size_t n)
{
    c3d_status st = c3d__put_int16(f, "POINT", "USED", (int32_t)n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "POINT", "LABELS", labels, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "POINT", "DESCRIPTIONS", descriptions, n);
    return st;
}

static c3d_status finish_layout(c3d_file *f, c3d_status st)
{
    if (st == C3D_OK) st = c3d__update_frame_bytes(f);
    if (st == C3D_OK) st = c3d__refresh_model(f);
    if (st == C3D_OK)
        commit_undo(f);
    else if (f->undo.armed)
        roll_back(f); /* the model kept its old state too */
    return st;
}

static c3d_status edit_add_point(c3d_file *f, const char *label, const char *description,
                                 size_t *index)
{
    if (!f || !text_ok(label) || !label[0] || (description && !text_ok(description)))
        return C3D_ERR_INVALID_ARG;
    if (f->info.points >= C3D_MAX_COUNT) return C3D_ERR_TOO_LARGE;
    if (label_taken(&f->point_labels, label, SIZE_MAX)) return C3D_ERR_EXISTS;
    size_t p = f->info.points;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    long *map = c3d__malloc(&f->al, (p + 1) * sizeof *map);
    char **labels = copy_list(f, &f->point_labels, 1);
    char **descs = copy_list(f, &f->point_descriptions, 1);
    c3d_status st = map && labels && descs ? C3D_OK : C3D_ERR_NOMEM;
    if (st == C3D_OK) {
        for (size_t i = 0; i < p; i++) map[i] = (long)i;
        map[p] = -1;
        labels[p] = (char *)(uintptr_t)label;
        descs[p] = (char *)(uintptr_t)(description ? description : "");
        st = reshape_points(f, f->info.frames, p + 1, 0, map);
    }
    if (st == C3D_OK) {
        f->info.points = (uint32_t)(p + 1);
        layout_changed(f);
        st = write_point_lists(f, labels, descs, p + 1);
    }
    c3d__free(&f->al, map);
    c3d__free(&f->al, labels);
    c3d__free(&f->al, descs);
    st = finish_layout(f, st);
    if (st == C3D_OK && index) *index = p;
    return st;
}

/* The point leaves the kind lists too (kinds.c), unless another point
 * still answers to its entries: inside the undo, so all or nothing. */
static c3d_status remove_point_data(c3d_file *f, size_t point, const char *label)
{
    size_t p = f->info.points;
    if (point >= p) return C3D_ERR_RANGE;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    c3d_status dropped = c3d__kinds_drop_renamed(f, label, point, NULL);
    if (dropped != C3D_OK) return finish_layout(f, dropped);
    long *map = c3d__malloc(&f->al, p * sizeof *map);
    char **labels = copy_list(f, &f->point_labels, 0);
    char **descs = copy_list(f, &f->point_descriptions, 0);
    c3d_status st = map && labels && descs ? C3D_OK : C3D_ERR_NOMEM;
    if (st == C3D_OK) {
        for (size_t i = 0, j = 0; i < p; i++)
            if (i != point) {
                map[j] = (long)i;
                labels[j] = f->point_labels.items[i];
                descs[j] = f->point_descriptions.items[i];
                j++;
            }
        st = reshape_points(f, f->info.frames, p - 1, 0, map);
    }
    if (st == C3D_OK) {
        f->info.points = (uint32_t)(p - 1);
        layout_changed(f);
        st = write_point_lists(f, labels, descs, p - 1);
    }
    c3d__free(&f->al, map);
    c3d__free(&f->al, labels);
    c3d__free(&f->al, descs);
    return finish_layout(f, st);
}

static c3d_status edit_remove_point(c3d_file *f, size_t point)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    const char *label = c3d_point_label(f, point);
    if (!label) return C3D_ERR_RANGE;
    char *gone = c3d__strndup(&f->al, label, strlen(label));
    c3d_status st = gone ? remove_point_data(f, point, gone) : C3D_ERR_NOMEM;
    c3d__free(&f->al, gone);
    return st;
}

typedef struct channel_lists {
    char **labels, **descs, **units;
    double *offset, *scale;
} channel_lists;

static c3d_status channel_lists_alloc(c3d_file *f, channel_lists *l, size_t extra)
{
    size_t a = f->info.analog_channels;
    l->labels = copy_list(f, &f->analog_labels, extra);
    l->descs = copy_list(f, &f->analog_descriptions, extra);
    l->units = copy_list(f, &f->analog_units, extra);
    l->offset = c3d__calloc(&f->al, a + extra + 1, sizeof(double));
    l->scale = c3d__calloc(&f->al, a + extra + 1, sizeof(double));
    if (!l->labels || !l->descs || !l->units || !l->offset || !l->scale) return C3D_ERR_NOMEM;
    memcpy(l->offset, f->analog_offset, a * sizeof(double));
    memcpy(l->scale, f->analog_scale, a * sizeof(double));
    return C3D_OK;
}

static void channel_lists_free(c3d_file *f, channel_lists *l)
{
    c3d__free(&f->al, l->labels);
    c3d__free(&f->al, l->descs);
    c3d__free(&f->al, l->units);
    c3d__free(&f->al, l->offset);
    c3d__free(&f->al, l->scale);
}

static c3d_status write_channel_lists(c3d_file *f, const channel_lists *l, size_t n)
{
    c3d_status st = c3d__put_int16(f, "ANALOG", "USED", (int32_t)n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "ANALOG", "LABELS", l->labels, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "ANALOG", "DESCRIPTIONS", l->descs, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "ANALOG", "UNITS", l->units, n);
    if (st == C3D_OK) st = c3d__put_number_list(f, "ANALOG", "SCALE", C3D_TYPE_FLOAT, l->scale, n);
    /* OFFSET keeps the type it has (some writers store it as float). */
    const c3d_param *op = c3d__param(f, "ANALOG", "OFFSET");
    c3d_type otype = op && op->type == C3D_TYPE_FLOAT ? C3D_TYPE_FLOAT : C3D_TYPE_INT16;
    if (st == C3D_OK) st = c3d__put_number_list(f, "ANALOG", "OFFSET", otype, l->offset, n);
    if (st == C3D_OK && !c3d__param(f, "ANALOG", "GEN_SCALE"))
        st = c3d__put_float(f, "ANALOG", "GEN_SCALE", (float)f->info.gen_scale);
    return st;
}

static c3d_status edit_add_analog(c3d_file *f, const char *label, const char *description,
                                  const char *unit, double offset, double scale, size_t *index)
{
    if (!f || !text_ok(label) || !label[0] || (description && !text_ok(description)) ||
        (unit && !text_ok(unit)) || !isfinite(scale))
        return C3D_ERR_INVALID_ARG;
    if (offset != floor(offset) || offset < INT16_MIN || offset > UINT16_MAX) return C3D_ERR_ENCODE;
    size_t a = f->info.analog_channels;
    if (a >= C3D_MAX_COUNT) return C3D_ERR_TOO_LARGE;
    if (label_taken(&f->analog_labels, label, SIZE_MAX)) return C3D_ERR_EXISTS;
    channel_lists l = {0};
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    long *map = c3d__malloc(&f->al, (a + 1) * sizeof *map);
    c3d_status st = map ? channel_lists_alloc(f, &l, 1) : C3D_ERR_NOMEM;
    if (st == C3D_OK) {
        for (size_t i = 0; i < a; i++) map[i] = (long)i;
        map[a] = -1;
        l.labels[a] = (char *)(uintptr_t)label;
        l.descs[a] = (char *)(uintptr_t)(description ? description : "");
        l.units[a] = (char *)(uintptr_t)(unit ? unit : "");
        l.offset[a] = offset;
        l.scale[a] = scale;
        st = reshape_analog(f, f->info.frames, a + 1, 0, map);
    }
    if (st == C3D_OK) {
        f->info.analog_channels = (uint32_t)(a + 1);
        layout_changed(f);
        st = write_channel_lists(f, &l, a + 1);
    }
    channel_lists_free(f, &l);
    c3d__free(&f->al, map);
    st = finish_layout(f, st);
    if (st == C3D_OK && index) *index = a;
    return st;
}

/* FORCE_PLATFORM:CHANNEL numbers (1-based) follow a removed channel. */
static c3d_status renumber_plate_channels(c3d_file *f, size_t removed)
{
    c3d_param *p = c3d__param_mut(f, "FORCE_PLATFORM", "CHANNEL");
    if (!p || p->type != C3D_TYPE_INT16) return C3D_OK;
    int16_t *v = p->data;
    long gone = (long)removed + 1;
    for (size_t i = 0; i < p->elements; i++) {
        long c = (uint16_t)v[i];
        if (c == gone)
            v[i] = 0;
        else if (c > gone)
            v[i] = (int16_t)(c - 1);
    }
    p->raw = NULL;
    return C3D_OK;
}

static c3d_status edit_remove_analog(c3d_file *f, size_t ch)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    size_t a = f->info.analog_channels;
    if (ch >= a) return C3D_ERR_RANGE;
    channel_lists l = {0};
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    long *map = c3d__malloc(&f->al, a * sizeof *map);
    c3d_status st = map ? channel_lists_alloc(f, &l, 0) : C3D_ERR_NOMEM;
    if (st == C3D_OK) {
        for (size_t i = 0, j = 0; i < a; i++)
            if (i != ch) {
                map[j] = (long)i;
                l.labels[j] = f->analog_labels.items[i];
                l.descs[j] = f->analog_descriptions.items[i];
                l.units[j] = f->analog_units.items[i];
                l.offset[j] = f->analog_offset[i];
                l.scale[j] = f->analog_scale[i];
                j++;
            }
        st = reshape_analog(f, f->info.frames, a - 1, 0, map);
    }
    if (st == C3D_OK) {
        f->info.analog_channels = (uint32_t)(a - 1);
        layout_changed(f);
        st = write_channel_lists(f, &l, a - 1);
    }
    if (st == C3D_OK) st = renumber_plate_channels(f, ch);
    channel_lists_free(f, &l);
    c3d__free(&f->al, map);
    return finish_layout(f, st);
}

/* ---- frames ---------------------------------------------------------------- */

/* TRIAL:ACTUAL_*_FIELD: a uint32 frame number as two int16 words, low first. */
static c3d_status put_trial_field(c3d_file *f, const char *name, uint32_t v)
{
    int16_t w[2] = {(int16_t)(uint16_t)(v & 0xFFFFu), (int16_t)(uint16_t)(v >> 16)};
    int dims[1] = {2};
    return c3d__put_param(f, "TRIAL", name, C3D_TYPE_INT16, 1, dims, w, NULL);
}

/* Spec 6.2: FRAMES as uint16 below C3D_MAX_COUNT, else as float, with LONG_FRAMES
 * and the TRIAL fields for readers that look there. */
static c3d_status write_frame_params(c3d_file *f)
{
    uint32_t n = f->info.frames;
    c3d_status st = n < C3D_MAX_COUNT ? c3d__put_int16(f, "POINT", "FRAMES", (int32_t)n)
                                      : c3d__put_float(f, "POINT", "FRAMES", (float)n);
    if (st == C3D_OK && (n >= C3D_MAX_COUNT || c3d__param(f, "POINT", "LONG_FRAMES")))
        st = c3d__put_float(f, "POINT", "LONG_FRAMES", (float)n);
    bool trial =
        c3d__param(f, "TRIAL", "ACTUAL_START_FIELD") || c3d__param(f, "TRIAL", "ACTUAL_END_FIELD");
    if (st == C3D_OK && (n >= C3D_MAX_COUNT || trial)) {
        uint32_t first = f->info.first_frame;
        st = put_trial_field(f, "ACTUAL_START_FIELD", first);
        if (st == C3D_OK) st = put_trial_field(f, "ACTUAL_END_FIELD", n ? first + n - 1 : first);
    }
    if (st == C3D_OK) st = c3d__write_rotation_frames(f);
    return st;
}

static void set_frame_numbers(c3d_file *f, uint32_t first, uint32_t n)
{
    f->info.first_frame = first;
    f->info.frames = f->info.frames_declared = n;
    f->info.last_frame = n ? first + n - 1 : (first ? first - 1 : 0);
}

static c3d_status reshape_frames(c3d_file *f, size_t frame0, uint32_t n)
{
    c3d_status st = reshape_points(f, n, f->info.points, frame0, NULL);
    if (st == C3D_OK) st = reshape_analog(f, n, f->info.analog_channels, frame0, NULL);
    if (st == C3D_OK) st = c3d__reshape_rotations(f, frame0, n); /* frames x RATIO */
    return st;
}

static c3d_status edit_set_frame_count(c3d_file *f, uint32_t n)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_ERR_NO_DATA;
    if ((uint64_t)f->info.first_frame + n > 0xFFFFFFFFull) return C3D_ERR_RANGE;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    c3d_status st = reshape_frames(f, 0, n);
    if (st != C3D_OK) return finish_layout(f, st);
    layout_changed(f);
    set_frame_numbers(f, f->info.first_frame, n);
    return finish_layout(f, write_frame_params(f));
}

static c3d_status edit_set_first_frame(c3d_file *f, uint32_t first)
{
    if (!f || first == 0) return C3D_ERR_INVALID_ARG;
    if ((uint64_t)first + f->info.frames > 0xFFFFFFFFull) return C3D_ERR_RANGE;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    set_frame_numbers(f, first, f->info.frames);
    f->edited_header = true;
    return finish_layout(f, write_frame_params(f));
}

static c3d_status edit_cut_frames(c3d_file *f, uint32_t first_index, uint32_t n)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_ERR_NO_DATA;
    if (first_index > f->info.frames || n > f->info.frames - first_index) return C3D_ERR_RANGE;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    c3d_status st = reshape_frames(f, first_index, n);
    if (st != C3D_OK) return finish_layout(f, st);
    layout_changed(f);
    /* Header event times count from the first stored frame: keep them on
     * their frames.  EVENT group times are capture-absolute: unchanged. */
    if (first_index && f->info.point_rate > 0)
        for (int i = 0; i < C3D_HEADER_EVENTS; i++)
            f->header.event_times[i] -= (float)(first_index / f->info.point_rate);
    f->edited_header = true;
    set_frame_numbers(f, f->info.first_frame + first_index, n);
    return finish_layout(f, write_frame_params(f));
}

static c3d_status edit_set_rates(c3d_file *f, double point_rate, uint32_t samples_per_frame)
{
    if (!f || !(point_rate > 0) || !isfinite(point_rate)) return C3D_ERR_INVALID_ARG;
    if (samples_per_frame != f->info.samples_per_frame && f->analog_samples &&
        f->info.analog_channels)
        return C3D_ERR_INVALID_ARG;
    if (arm_undo(f) != C3D_OK) return C3D_ERR_NOMEM;
    c3d_status st = c3d__put_float(f, "POINT", "RATE", (float)point_rate);
    if (st == C3D_OK)
        st = c3d__put_float(f, "ANALOG", "RATE", (float)(point_rate * samples_per_frame));
    if (st != C3D_OK) return finish_layout(f, st);
    if (samples_per_frame != f->info.samples_per_frame) {
        f->info.samples_per_frame = samples_per_frame;
        f->analog_samples = (uint64_t)f->info.frames * samples_per_frame;
        layout_changed(f);
        if (f->info.analog_channels)
            st = reshape_analog(f, f->info.frames, f->info.analog_channels, 0, NULL);
    }
    f->edited_header = true;
    return finish_layout(f, st);
}

/* ---- data ------------------------------------------------------------------ */

/* Removes the stored-byte exceptions inside [start, start + len) of the data
 * section: the caller replaced those values. */
static void drop_exceptions(c3d_file *f, uint64_t start, uint64_t len)
{
    c3d_exception *e = f->exceptions.items;
    size_t keep = 0;
    for (size_t i = 0; i < f->exceptions.count; i++)
        if (e[i].offset + e[i].len <= start || e[i].offset >= start + len) e[keep++] = e[i];
    f->exceptions.count = keep;
}

static size_t word_bytes(const c3d_file *f)
{
    return f->info.storage == C3D_STORAGE_FLOAT ? 4 : 2;
}

static c3d_status edit_set_point_data(c3d_file *f, uint32_t first, uint32_t nframes,
                                      const uint32_t *points, size_t npoints, const float *xyz,
                                      const float *residual, const uint8_t *cameras)
{
    if (!f || !xyz) return C3D_ERR_INVALID_ARG;
    uint32_t p = f->info.points;
    if (!points) npoints = p;
    if (first > f->info.frames || nframes > f->info.frames - first) return C3D_ERR_RANGE;
    for (size_t i = 0; points && i < npoints; i++)
        if (points[i] >= p) return C3D_ERR_RANGE;
    if (nframes && npoints && !f->points) return C3D_ERR_NO_DATA;
    /* the residuals given are kept as given, beside the fourth words */
    if (nframes && npoints && c3d__derive(f, C3D_DERIVED_RESIDUALS | C3D_DERIVED_CAMERAS) != C3D_OK)
        return C3D_ERR_NOMEM;
    size_t w = word_bytes(f);
    for (uint32_t fr = 0; fr < nframes; fr++) {
        for (size_t i = 0; i < npoints; i++) {
            size_t src = (size_t)fr * npoints + i, pt = points ? points[i] : i;
            size_t k = (size_t)(first + fr) * p + pt;
            const float *v = xyz + 3 * src;
            if (f->exceptions.count)
                drop_exceptions(f, (uint64_t)(first + fr) * f->frame_bytes + pt * 4 * w, 4 * w);
            if (isnan(v[0]) || isnan(v[1]) || isnan(v[2])) {
                f->points[3 * k] = f->points[3 * k + 1] = f->points[3 * k + 2] = NAN;
                f->residuals[k] = -1.0f;
                f->cameras[k] = 0;
                f->word4[k] = invalid_word4();
                continue;
            }
            memcpy(f->points + 3 * k, v, 3 * sizeof(float));
            f->residuals[k] = residual ? (residual[src] < 0 ? 0.0f : residual[src]) : 0.0f;
            f->cameras[k] = cameras ? (uint8_t)(cameras[src] & 0x7F) : 0;
            f->word4[k] = make_word4(f, f->residuals[k], f->cameras[k]);
        }
    }
    f->edited_data = true;
    return C3D_OK;
}

static c3d_status edit_set_analog_raw(c3d_file *f, uint64_t first, uint64_t n, const uint32_t *ch,
                                      size_t nch, const float *raw)
{
    if (!f || (!raw && n)) return C3D_ERR_INVALID_ARG;
    size_t a = f->info.analog_channels;
    if (!ch) nch = a;
    if (first > f->analog_samples || n > f->analog_samples - first) return C3D_ERR_RANGE;
    for (size_t i = 0; ch && i < nch; i++)
        if (ch[i] >= a) return C3D_ERR_RANGE;
    if (n && a && !f->analog_raw) return C3D_ERR_NO_DATA;
    size_t w = word_bytes(f), per_frame = f->info.samples_per_frame;
    uint64_t analog_start = (uint64_t)f->info.points * 4 * w;
    for (uint64_t s = 0; s < n; s++) {
        uint64_t ss = first + s;
        for (size_t i = 0; i < nch; i++) {
            size_t c = ch ? ch[i] : i;
            if (!isfinite(raw[s * nch + i])) return C3D_ERR_ENCODE;
            f->analog_raw[ss * a + c] = raw[s * nch + i];
            if (f->analog_phys) f->analog_phys[ss * a + c] = c3d__physical_at(f, ss, c);
            if (f->exceptions.count && per_frame) {
                uint64_t fr = ss / per_frame, j = ss % per_frame;
                drop_exceptions(f, fr * f->frame_bytes + analog_start + (j * a + c) * w, w);
            }
        }
    }
    f->edited_data = true;
    return C3D_OK;
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_set_point_label(c3d_file *file, size_t point, const char *label)
{
    return c3d__edited(file, edit_set_point_label(file, point, label), "c3d_set_point_label", NULL);
}

c3d_status c3d_set_point_description(c3d_file *file, size_t point, const char *text)
{
    return c3d__edited(file, edit_set_point_description(file, point, text),
                       "c3d_set_point_description", NULL);
}

c3d_status c3d_set_analog_label(c3d_file *file, size_t channel, const char *label)
{
    return c3d__edited(file, edit_set_analog_label(file, channel, label), "c3d_set_analog_label",
                       NULL);
}

c3d_status c3d_set_analog_description(c3d_file *file, size_t channel, const char *text)
{
    return c3d__edited(file, edit_set_analog_description(file, channel, text),
                       "c3d_set_analog_description", NULL);
}

c3d_status c3d_set_analog_unit(c3d_file *file, size_t channel, const char *unit)
{
    return c3d__edited(file, edit_set_analog_unit(file, channel, unit), "c3d_set_analog_unit",
                       NULL);
}

c3d_status c3d_add_point(c3d_file *file, const char *label, const char *description, size_t *index)
{
    return c3d__edited(file, edit_add_point(file, label, description, index), "c3d_add_point",
                       NULL);
}

c3d_status c3d_remove_point(c3d_file *file, size_t point)
{
    return c3d__edited(file, edit_remove_point(file, point), "c3d_remove_point", NULL);
}

c3d_status c3d_add_analog(c3d_file *file, const char *label, const char *description,
                          const char *unit, double offset, double scale, size_t *index)
{
    return c3d__edited(file, edit_add_analog(file, label, description, unit, offset, scale, index),
                       "c3d_add_analog", NULL);
}

c3d_status c3d_remove_analog(c3d_file *file, size_t channel)
{
    return c3d__edited(file, edit_remove_analog(file, channel), "c3d_remove_analog", NULL);
}

c3d_status c3d_set_frame_count(c3d_file *file, uint32_t nframes)
{
    return c3d__edited(file, edit_set_frame_count(file, nframes), "c3d_set_frame_count", NULL);
}

c3d_status c3d_set_first_frame(c3d_file *file, uint32_t first_frame)
{
    return c3d__edited(file, edit_set_first_frame(file, first_frame), "c3d_set_first_frame", NULL);
}

c3d_status c3d_cut_frames(c3d_file *file, uint32_t first_index, uint32_t nframes)
{
    return c3d__edited(file, edit_cut_frames(file, first_index, nframes), "c3d_cut_frames", NULL);
}

c3d_status c3d_set_rates(c3d_file *file, double point_rate, uint32_t samples_per_frame)
{
    return c3d__edited(file, edit_set_rates(file, point_rate, samples_per_frame), "c3d_set_rates",
                       NULL);
}

c3d_status c3d_set_point_data(c3d_file *file, uint32_t first_index, uint32_t nframes,
                              const uint32_t *points, size_t npoints, const float *xyz,
                              const float *residual, const uint8_t *cameras)
{
    return c3d__edited(
        file,
        edit_set_point_data(file, first_index, nframes, points, npoints, xyz, residual, cameras),
        "c3d_set_point_data", NULL);
}

c3d_status c3d_set_analog_raw(c3d_file *file, uint64_t first_sample, uint64_t nsamples,
                              const uint32_t *channels, size_t nchannels, const float *raw)
{
    return c3d__edited(file,
                       edit_set_analog_raw(file, first_sample, nsamples, channels, nchannels, raw),
                       "c3d_set_analog_raw", NULL);
}
