/* Parameter edits: create, replace and remove groups and parameters, and
 * write lists across continuation parameters (LABELS, LABELS2, ...). */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define LIST_MAX 255u /* array dimensions are bytes */

/* Spec 2.2: 7-bit names; ':' separates group and parameter. */
static bool valid_name(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 127) return false;
    for (size_t i = 0; i < n; i++)
        if (s[i] <= ' ' || s[i] >= 0x7F || s[i] == ':') return false;
    return true;
}

static char *upper_dup(const c3d_alloc *al, const char *s)
{
    char *d = c3d__strndup(al, s, strlen(s));
    if (d)
        for (char *c = d; *c; c++)
            if (*c >= 'a' && *c <= 'z') *c = (char)(*c - 32);
    return d;
}

static bool id_in_use(const c3d_file *f, int id)
{
    const c3d_group *g = f->groups.items;
    const c3d_param *p = f->params.items;
    for (size_t i = 0; i < f->groups.count; i++)
        if (g[i].id == id) return true;
    for (size_t i = 0; i < f->params.count; i++)
        if (p[i].group_id == id) return true;
    return false;
}

c3d_group *c3d__add_group(c3d_file *f, const char *name, const char *description, c3d_status *st)
{
    if (!valid_name(name)) {
        *st = C3D_ERR_INVALID_ARG;
        return NULL;
    }
    if (c3d_find_group(f, name)) {
        *st = C3D_ERR_EXISTS;
        return NULL;
    }
    int id = 1;
    while (id <= 127 && id_in_use(f, id)) id++;
    if (id > 127) {
        *st = C3D_ERR_TOO_LARGE;
        return NULL;
    }
    char *n = upper_dup(&f->al, name);
    char *d =
        c3d__strndup(&f->al, description ? description : "", description ? strlen(description) : 0);
    c3d_group *g = n && d ? c3d__vec_push(&f->al, &f->groups, sizeof *g) : NULL;
    if (!g) {
        c3d__free(&f->al, n);
        c3d__free(&f->al, d);
        *st = C3D_ERR_NOMEM;
        return NULL;
    }
    g->name = n;
    g->description = d;
    g->id = id;
    g->seq = f->next_seq++;
    if (c3d__groups_pushed(f) != C3D_OK) {
        f->groups.count--;
        f->next_seq--;
        c3d__free(&f->al, n);
        c3d__free(&f->al, d);
        *st = C3D_ERR_NOMEM;
        return NULL;
    }
    f->edited_params = true;
    *st = C3D_OK;
    return g;
}

static size_t type_bytes(c3d_type t)
{
    return t == C3D_TYPE_CHAR ? 1u : (size_t)t;
}

/* Fills the value fields of p (data, sizes, strings) from host-order data. */
static c3d_status set_values(c3d_file *f, c3d_param *p, c3d_type type, int ndims, const int *dims,
                             const void *data)
{
    if (type != C3D_TYPE_CHAR && type != C3D_TYPE_BYTE && type != C3D_TYPE_INT16 &&
        type != C3D_TYPE_FLOAT)
        return C3D_ERR_INVALID_ARG;
    if (ndims < 0 || ndims > C3D_MAX_DIMS || (ndims && !dims)) return C3D_ERR_INVALID_ARG;
    size_t size = type_bytes(type), elements = 1;
    for (int i = 0; i < ndims; i++) {
        if (dims[i] < 0 || dims[i] > 255) return C3D_ERR_RANGE;
        size *= (size_t)dims[i];
        if (type != C3D_TYPE_CHAR || i > 0) elements *= (size_t)dims[i];
    }
    if (size && !data) return C3D_ERR_INVALID_ARG;
    p->type = type;
    p->ndims = ndims;
    for (int i = 0; i < C3D_MAX_DIMS; i++) p->dims[i] = i < ndims ? dims[i] : 0;
    p->data_size = size;
    p->elements = elements;
    p->data = c3d__malloc(&f->al, size);
    if (!p->data) return C3D_ERR_NOMEM;
    if (size) memcpy(p->data, data, size);
    if (type != C3D_TYPE_CHAR) return C3D_OK;
    size_t len = ndims >= 1 ? (size_t)dims[0] : 1;
    p->strings = c3d__calloc(&f->al, elements ? elements : 1, sizeof *p->strings);
    if (!p->strings) return C3D_ERR_NOMEM;
    for (size_t i = 0; i < elements; i++) {
        const char *s = (const char *)p->data + i * len;
        size_t n = len;
        const char *nul = memchr(s, '\0', n);
        if (nul) n = (size_t)(nul - s);
        while (n > 0 && s[n - 1] == ' ') n--;
        p->strings[i] = c3d__strndup(&f->al, s, n);
        if (!p->strings[i]) return C3D_ERR_NOMEM;
    }
    return C3D_OK;
}

c3d_status c3d__put_param(c3d_file *f, const char *group, const char *name, c3d_type type,
                          int ndims, const int *dims, const void *data, const char *description)
{
    if (!valid_name(group) || !valid_name(name)) return C3D_ERR_INVALID_ARG;
    c3d_status st = C3D_OK;
    c3d_group *g = c3d__group_mut(f, group);
    if (!g && !(g = c3d__add_group(f, group, NULL, &st))) return st;
    c3d_param np;
    memset(&np, 0, sizeof np);
    st = set_values(f, &np, type, ndims, dims, data);
    c3d_param *old = c3d__param_mut(f, group, name);
    const char *desc = description ? description : old ? old->description : "";
    np.description = c3d__strndup(&f->al, desc, strlen(desc));
    np.name = old ? c3d__strndup(&f->al, old->name, strlen(old->name)) : upper_dup(&f->al, name);
    if (st == C3D_OK && (!np.description || !np.name)) st = C3D_ERR_NOMEM;
    if (st != C3D_OK) {
        c3d__free_param(&f->al, &np);
        return st;
    }
    if (old) {
        np.group_id = old->group_id;
        np.group_name = old->group_name;
        np.locked = old->locked;
        np.offset = old->offset;
        np.seq = old->seq;
        c3d__free_param(&f->al, old);
        *old = np;
    } else {
        c3d_param *slot = c3d__vec_push(&f->al, &f->params, sizeof *slot);
        if (!slot) {
            c3d__free_param(&f->al, &np);
            return C3D_ERR_NOMEM;
        }
        np.group_id = g->id;
        np.group_name = g->name;
        np.seq = f->next_seq++;
        *slot = np;
        if (c3d__params_pushed(f) != C3D_OK) {
            c3d__free_param(&f->al, slot);
            f->params.count--;
            f->next_seq--;
            return C3D_ERR_NOMEM;
        }
    }
    f->edited_params = true;
    return C3D_OK;
}

c3d_status c3d__put_int16(c3d_file *f, const char *group, const char *name, int32_t v)
{
    int16_t w = (int16_t)(uint16_t)((uint32_t)v & 0xFFFFu);
    return c3d__put_param(f, group, name, C3D_TYPE_INT16, 0, NULL, &w, NULL);
}

c3d_status c3d__put_float(c3d_file *f, const char *group, const char *name, float v)
{
    return c3d__put_param(f, group, name, C3D_TYPE_FLOAT, 0, NULL, &v, NULL);
}

c3d_status c3d__remove_param(c3d_file *f, const char *group, const char *name)
{
    c3d_param *p = c3d__param_mut(f, group, name);
    if (!p) return C3D_ERR_NOT_FOUND;
    c3d_param *items = f->params.items;
    size_t i = (size_t)(p - items);
    c3d__free_param(&f->al, p);
    memmove(items + i, items + i + 1, (f->params.count - i - 1) * sizeof *items);
    f->params.count--;
    (void)c3d__params_reindex(f); /* fewer records: the table takes them */
    f->edited_params = true;
    return C3D_OK;
}

/* Removes NAME<k>, NAME<k+1>... that a shorter list no longer uses. */
static void drop_continuations(c3d_file *f, const char *group, const char *name, size_t from)
{
    char buf[160];
    for (size_t k = from;; k++) {
        c3d__continuation_name(buf, sizeof buf, name, k);
        if (c3d__remove_param(f, group, buf) != C3D_OK) break;
    }
}

static size_t chunks_for(size_t n)
{
    return n == 0 ? 1 : (n + LIST_MAX - 1) / LIST_MAX;
}

/* The strings copied into one block: items may point into NAME itself,
 * which the first part's write replaces before the later parts are
 * written (a list growing past 255 entries). */
static char **copy_strings(const c3d_alloc *al, char *const *items, size_t n)
{
    size_t total = 0, at = 0, bytes;
    for (size_t i = 0; i < n; i++)
        if (!c3d__add_size(total, strlen(items[i]) + 1, &total)) return NULL;
    if (!c3d__mul_size(n, sizeof(char *), &bytes) || !c3d__add_size(bytes, total + 1, &bytes))
        return NULL;
    char **copy = c3d__malloc(al, bytes);
    if (!copy) return NULL;
    char *pool = (char *)(copy + n);
    for (size_t i = 0; i < n; i++) {
        size_t len = strlen(items[i]) + 1;
        memcpy(pool + at, items[i], len);
        copy[i] = pool + at;
        at += len;
    }
    return copy;
}

c3d_status c3d__put_string_list(c3d_file *f, const char *group, const char *name,
                                char *const *items, size_t n)
{
    char pname[160];
    size_t chunks = chunks_for(n);
    char **copy = NULL;
    if (chunks > 1) {
        copy = copy_strings(&f->al, items, n);
        if (!copy) return C3D_ERR_NOMEM;
        items = copy;
    }
    c3d_status st = C3D_OK;
    for (size_t k = 0; k < chunks && st == C3D_OK; k++) {
        size_t first = k * LIST_MAX, count = n - first < LIST_MAX ? n - first : LIST_MAX;
        size_t len = 1;
        for (size_t i = 0; i < count; i++) {
            size_t l = strlen(items[first + i]);
            if (l > len) len = l;
        }
        if (len > 255) {
            st = C3D_ERR_RANGE;
            break;
        }
        char *buf = c3d__malloc(&f->al, len * count);
        if (!buf) {
            st = C3D_ERR_NOMEM;
            break;
        }
        memset(buf, ' ', len * count);
        for (size_t i = 0; i < count; i++) {
            const char *s = items[first + i];
            memcpy(buf + i * len, s, strlen(s));
        }
        int dims[2] = {(int)len, (int)count};
        c3d__continuation_name(pname, sizeof pname, name, k + 1);
        st = c3d__put_param(f, group, pname, C3D_TYPE_CHAR, 2, dims, buf, NULL);
        c3d__free(&f->al, buf);
    }
    c3d__free(&f->al, copy);
    if (st != C3D_OK) return st;
    drop_continuations(f, group, name, chunks + 1);
    return C3D_OK;
}

/* Converts a number to the stored type; int16 takes -32768..65535 (values
 * above 32767 are unsigned patterns, as in ANALOG:OFFSET of UNSIGNED data). */
static bool convert_number(c3d_type type, double v, void *out)
{
    if (type == C3D_TYPE_FLOAT) {
        if (isnan(v) || fabs(v) > 3.4028234663852886e38) return false;
        float fv = (float)v;
        memcpy(out, &fv, sizeof fv);
        return true;
    }
    if (v != floor(v)) return false;
    if (type == C3D_TYPE_INT16) {
        if (v < INT16_MIN || v > UINT16_MAX) return false;
        int16_t w = (int16_t)(uint16_t)((uint32_t)(int32_t)v & 0xFFFFu);
        memcpy(out, &w, sizeof w);
        return true;
    }
    if (type == C3D_TYPE_BYTE) {
        if (v < -128.0 || v > 255.0) return false;
        uint8_t b = (uint8_t)((int)v & 0xFF);
        memcpy(out, &b, 1);
        return true;
    }
    return false;
}

static c3d_status put_numbers(c3d_file *f, const char *group, const char *name, c3d_type type,
                              int ndims, const double *values, size_t n)
{
    size_t size = type_bytes(type);
    if (type == C3D_TYPE_CHAR) return C3D_ERR_TYPE;
    uint8_t *buf = c3d__malloc(&f->al, size * n);
    if (!buf) return C3D_ERR_NOMEM;
    for (size_t i = 0; i < n; i++) {
        if (!convert_number(type, values[i], buf + i * size)) {
            c3d__free(&f->al, buf);
            return C3D_ERR_ENCODE;
        }
    }
    int dims[1] = {(int)n};
    c3d_status st = c3d__put_param(f, group, name, type, ndims, dims, buf, NULL);
    c3d__free(&f->al, buf);
    return st;
}

c3d_status c3d__put_number_list(c3d_file *f, const char *group, const char *name, c3d_type type,
                                const double *values, size_t n)
{
    char pname[160];
    size_t chunks = chunks_for(n);
    for (size_t k = 0; k < chunks; k++) {
        size_t first = k * LIST_MAX, count = n - first < LIST_MAX ? n - first : LIST_MAX;
        c3d__continuation_name(pname, sizeof pname, name, k + 1);
        c3d_status st = put_numbers(f, group, pname, type, 1, values + first, count);
        if (st != C3D_OK) return st;
    }
    drop_continuations(f, group, name, chunks + 1);
    return C3D_OK;
}

/* ---- public calls ---------------------------------------------------------- */

/* Parameters that describe the layout change only with the layout. */
static bool managed(const char *group, const char *name)
{
    static const char *const list[][2] = {
        {"POINT", "USED"},
        {"POINT", "FRAMES"},
        {"POINT", "DATA_START"},
        {"POINT", "SCALE"},
        {"POINT", "LONG_FRAMES"},
        {"POINT", "RATE"},
        {"ANALOG", "USED"},
        {"ANALOG", "RATE"},
        {"TRIAL", "ACTUAL_START_FIELD"},
        {"TRIAL", "ACTUAL_END_FIELD"},
        /* the rotation block's shape: c3d_set_rotations */
        {"ROTATION", "USED"},
        {"ROTATION", "FRAMES"},
        {"ROTATION", "DATA_START"},
        {"ROTATION", "RATIO"},
    };
    for (size_t i = 0; i < sizeof list / sizeof list[0]; i++)
        if (c3d__strcaseeq(group, list[i][0]) && c3d__strcaseeq(name, list[i][1])) return true;
    return false;
}

/* Splits "GROUP:PARAM"; false when malformed. */
static bool split_name(const char *full, char group[128], const char **param)
{
    const char *colon = full ? strchr(full, ':') : NULL;
    if (!colon || colon == full || (size_t)(colon - full) > 127 || !colon[1]) return false;
    memcpy(group, full, (size_t)(colon - full));
    group[colon - full] = '\0';
    *param = colon + 1;
    return true;
}

/* A parameter edit is one step for the caller: the edit, then the model
 * derived again; when either fails the section is given back as it was
 * (c3d__param_undo_take / c3d__param_undo_finish). */

static c3d_status edit_add_group(c3d_file *f, const char *name, const char *description)
{
    if (!f || !name) return C3D_ERR_INVALID_ARG;
    c3d_status st;
    c3d__add_group(f, name, description, &st);
    return st;
}

static c3d_status edit_remove_group(c3d_file *f, const char *name)
{
    if (!f || !name) return C3D_ERR_INVALID_ARG;
    c3d_group *g = c3d__group_mut(f, name);
    if (!g) return C3D_ERR_NOT_FOUND;
    if (c3d__strcaseeq(g->name, "POINT") || c3d__strcaseeq(g->name, "ANALOG"))
        return C3D_ERR_MANAGED;
    int id = g->id;
    c3d_param *p = f->params.items;
    size_t keep = 0;
    for (size_t i = 0; i < f->params.count; i++) {
        if (p[i].group_id == id)
            c3d__free_param(&f->al, &p[i]);
        else
            p[keep++] = p[i];
    }
    f->params.count = keep;
    c3d_group *items = f->groups.items;
    size_t i = (size_t)(g - items);
    c3d__free(&f->al, g->name);
    c3d__free(&f->al, g->description);
    memmove(items + i, items + i + 1, (f->groups.count - i - 1) * sizeof *items);
    f->groups.count--;
    (void)c3d__params_reindex(f); /* fewer records: the table takes them */
    f->edited_params = true;
    return c3d__refresh_model(f);
}

static c3d_status edit_set_param(c3d_file *f, const char *name, c3d_type type, int ndims,
                                 const int *dims, const void *data, const char *description)
{
    char group[128];
    const char *param;
    if (!f || !split_name(name, group, &param)) return C3D_ERR_INVALID_ARG;
    if (managed(group, param)) return C3D_ERR_MANAGED;
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    return c3d__param_undo_finish(
        f, &u, c3d__put_param(f, group, param, type, ndims, dims, data, description));
}

static c3d_status edit_set_param_numbers(c3d_file *f, const char *name, c3d_type type,
                                         const double *values, size_t n)
{
    char group[128];
    const char *param;
    if (!f || !split_name(name, group, &param) || (!values && n)) return C3D_ERR_INVALID_ARG;
    if (n > 255) return C3D_ERR_RANGE;
    if (managed(group, param)) return C3D_ERR_MANAGED;
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    return c3d__param_undo_finish(f, &u,
                                  put_numbers(f, group, param, type, n == 1 ? 0 : 1, values, n));
}

static c3d_status edit_set_param_strings(c3d_file *f, const char *name, const char *const *strings,
                                         size_t n)
{
    char group[128];
    const char *param;
    if (!f || !split_name(name, group, &param) || (!strings && n)) return C3D_ERR_INVALID_ARG;
    if (n > 255) return C3D_ERR_RANGE;
    if (managed(group, param)) return C3D_ERR_MANAGED;
    size_t len = 1;
    for (size_t i = 0; i < n; i++) {
        if (!strings[i]) return C3D_ERR_INVALID_ARG;
        size_t l = strlen(strings[i]);
        if (l > len) len = l;
    }
    if (len > 255) return C3D_ERR_RANGE;
    char *buf = c3d__malloc(&f->al, len * (n ? n : 1));
    if (!buf) return C3D_ERR_NOMEM;
    memset(buf, ' ', len * (n ? n : 1));
    for (size_t i = 0; i < n; i++) memcpy(buf + i * len, strings[i], strlen(strings[i]));
    int dims[2] = {(int)len, (int)n};
    c3d_param_undo u;
    c3d_status st = c3d__param_undo_take(f, &u);
    if (st == C3D_OK) {
        st = c3d__put_param(f, group, param, C3D_TYPE_CHAR, 2, dims, buf, NULL);
        st = c3d__param_undo_finish(f, &u, st);
    }
    c3d__free(&f->al, buf);
    return st;
}

static c3d_status edit_set_param_string(c3d_file *f, const char *name, const char *s)
{
    char group[128];
    const char *param;
    if (!f || !s || !split_name(name, group, &param)) return C3D_ERR_INVALID_ARG;
    if (managed(group, param)) return C3D_ERR_MANAGED;
    size_t len = strlen(s);
    if (len > 255) return C3D_ERR_RANGE;
    int dims[1] = {(int)len};
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    return c3d__param_undo_finish(f, &u,
                                  c3d__put_param(f, group, param, C3D_TYPE_CHAR, 1, dims, s, NULL));
}

static c3d_status edit_remove_param(c3d_file *f, const char *name)
{
    char group[128];
    const char *param;
    if (!f || !split_name(name, group, &param)) return C3D_ERR_INVALID_ARG;
    if (managed(group, param)) return C3D_ERR_MANAGED;
    c3d_param_undo u;
    if (c3d__param_undo_take(f, &u) != C3D_OK) return C3D_ERR_NOMEM;
    return c3d__param_undo_finish(f, &u, c3d__remove_param(f, group, param));
}

static c3d_status edit_set_locked(c3d_file *f, const char *name, int locked)
{
    char group[128];
    const char *param;
    if (!f || !name) return C3D_ERR_INVALID_ARG;
    if (!strchr(name, ':')) {
        c3d_group *g = c3d__group_mut(f, name);
        if (!g) return C3D_ERR_NOT_FOUND;
        g->locked = locked != 0;
        g->raw = NULL;
    } else {
        if (!split_name(name, group, &param)) return C3D_ERR_INVALID_ARG;
        c3d_param *p = c3d__param_mut(f, group, param);
        if (!p) return C3D_ERR_NOT_FOUND;
        p->locked = locked != 0;
        p->raw = NULL;
    }
    f->edited_params = true;
    return C3D_OK;
}

static c3d_status edit_set_description(c3d_file *f, const char *name, const char *description)
{
    char group[128];
    const char *param;
    if (!f || !name || !description) return C3D_ERR_INVALID_ARG;
    size_t n = strlen(description);
    if (n > 255) return C3D_ERR_RANGE;
    char *d = c3d__strndup(&f->al, description, n);
    if (!d) return C3D_ERR_NOMEM;
    char **slot;
    const uint8_t **raw;
    if (!strchr(name, ':')) {
        c3d_group *g = c3d__group_mut(f, name);
        slot = g ? &g->description : NULL;
        raw = g ? &g->raw : NULL;
    } else {
        c3d_param *p = split_name(name, group, &param) ? c3d__param_mut(f, group, param) : NULL;
        slot = p ? &p->description : NULL;
        raw = p ? &p->raw : NULL;
    }
    if (!slot) {
        c3d__free(&f->al, d);
        return C3D_ERR_NOT_FOUND;
    }
    c3d__free(&f->al, *slot);
    *slot = d;
    *raw = NULL;
    f->edited_params = true;
    return C3D_OK;
}

/* ---- undo of multi-parameter edits ------------------------------------------- */

static void free_groups_params(const c3d_alloc *al, c3d_vec *groups, c3d_vec *params)
{
    c3d_group *g = groups->items;
    for (size_t i = 0; i < groups->count; i++) {
        c3d__free(al, g[i].name);
        c3d__free(al, g[i].description);
    }
    c3d_param *p = params->items;
    for (size_t i = 0; i < params->count; i++) c3d__free_param(al, &p[i]);
    c3d__vec_free(al, groups);
    c3d__vec_free(al, params);
}

static void *dup_bytes(const c3d_alloc *al, const void *src, size_t n, bool *ok)
{
    if (!src) return NULL;
    void *d = c3d__malloc(al, n);
    if (d && n) memcpy(d, src, n);
    if (!d) *ok = false;
    return d;
}

/* A deep copy of p whose group_name points into the copied groups. */
static bool copy_param(const c3d_alloc *al, const c3d_param *p, const c3d_vec *from_groups,
                       const c3d_vec *to_groups, c3d_param *out)
{
    bool ok = true;
    *out = *p;
    out->name = dup_bytes(al, p->name, strlen(p->name) + 1, &ok);
    out->description = dup_bytes(al, p->description, strlen(p->description) + 1, &ok);
    out->data = dup_bytes(al, p->data, p->data_size, &ok);
    out->strings = NULL;
    if (ok && p->strings) {
        out->strings = c3d__calloc(al, p->elements ? p->elements : 1, sizeof *out->strings);
        ok = out->strings != NULL;
        for (size_t i = 0; ok && i < p->elements; i++)
            out->strings[i] = dup_bytes(al, p->strings[i], strlen(p->strings[i]) + 1, &ok);
    }
    const c3d_group *fg = from_groups->items, *tg = to_groups->items;
    for (size_t i = 0; i < from_groups->count; i++)
        if (p->group_name == fg[i].name) out->group_name = tg[i].name;
    if (!ok) {
        if (!out->strings) out->elements = 0; /* (the strings were never made) */
        c3d__free_param(al, out);
    }
    return ok;
}

c3d_status c3d__param_undo_take(c3d_file *f, c3d_param_undo *u)
{
    memset(u, 0, sizeof *u);
    const c3d_group *g = f->groups.items;
    const c3d_param *p = f->params.items;
    size_t bytes;
    bool ok = true;
    if (f->groups.count) {
        if (!c3d__mul_size(f->groups.count, sizeof *g, &bytes) ||
            !(u->groups.items = c3d__calloc(&f->al, f->groups.count, sizeof *g)))
            return C3D_ERR_NOMEM;
        u->groups.cap = f->groups.count;
        for (size_t i = 0; ok && i < f->groups.count; i++) {
            c3d_group *c = (c3d_group *)u->groups.items + i;
            *c = g[i];
            c->name = dup_bytes(&f->al, g[i].name, strlen(g[i].name) + 1, &ok);
            c->description = dup_bytes(&f->al, g[i].description, strlen(g[i].description) + 1, &ok);
            u->groups.count = i + 1;
        }
    }
    if (ok && f->params.count) {
        if (!(u->params.items = c3d__calloc(&f->al, f->params.count, sizeof *p))) ok = false;
        u->params.cap = f->params.count;
        for (size_t i = 0; ok && i < f->params.count; i++) {
            ok =
                copy_param(&f->al, &p[i], &f->groups, &u->groups, (c3d_param *)u->params.items + i);
            if (ok) u->params.count = i + 1;
        }
    }
    if (!ok) {
        free_groups_params(&f->al, &u->groups, &u->params);
        return C3D_ERR_NOMEM;
    }
    u->header = f->header;
    u->next_seq = f->next_seq;
    u->edited_params = f->edited_params;
    u->edited_header = f->edited_header;
    u->taken = true;
    return C3D_OK;
}

void c3d__param_undo_restore(c3d_file *f, c3d_param_undo *u)
{
    if (!u->taken) return;
    free_groups_params(&f->al, &f->groups, &f->params);
    f->groups = u->groups;
    f->params = u->params;
    f->header = u->header;
    f->next_seq = u->next_seq;
    f->edited_params = u->edited_params;
    f->edited_header = u->edited_header;
    memset(u, 0, sizeof *u);
    /* the count before the edit, which the tables held: no allocation */
    (void)c3d__params_reindex(f);
}

void c3d__param_undo_drop(c3d_file *f, c3d_param_undo *u)
{
    if (u->taken) free_groups_params(&f->al, &u->groups, &u->params);
    memset(u, 0, sizeof *u);
}

c3d_status c3d__param_undo_finish(c3d_file *f, c3d_param_undo *u, c3d_status st)
{
    if (st == C3D_OK) st = c3d__refresh_model(f);
    if (st == C3D_OK)
        c3d__param_undo_drop(f, u);
    else
        c3d__param_undo_restore(f, u);
    return st;
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_add_group(c3d_file *file, const char *name, const char *description)
{
    return c3d__edited(file, edit_add_group(file, name, description), "c3d_add_group", name);
}

c3d_status c3d_remove_group(c3d_file *file, const char *name)
{
    return c3d__edited(file, edit_remove_group(file, name), "c3d_remove_group", name);
}

c3d_status c3d_set_param(c3d_file *file, const char *name, c3d_type type, int ndims,
                         const int *dims, const void *data, const char *description)
{
    return c3d__edited(file, edit_set_param(file, name, type, ndims, dims, data, description),
                       "c3d_set_param", name);
}

c3d_status c3d_set_param_numbers(c3d_file *file, const char *name, c3d_type type,
                                 const double *values, size_t n)
{
    return c3d__edited(file, edit_set_param_numbers(file, name, type, values, n),
                       "c3d_set_param_numbers", name);
}

c3d_status c3d_set_param_strings(c3d_file *file, const char *name, const char *const *strings,
                                 size_t n)
{
    return c3d__edited(file, edit_set_param_strings(file, name, strings, n),
                       "c3d_set_param_strings", name);
}

c3d_status c3d_set_param_string(c3d_file *file, const char *name, const char *s)
{
    return c3d__edited(file, edit_set_param_string(file, name, s), "c3d_set_param_string", name);
}

c3d_status c3d_remove_param(c3d_file *file, const char *name)
{
    return c3d__edited(file, edit_remove_param(file, name), "c3d_remove_param", name);
}

c3d_status c3d_set_locked(c3d_file *file, const char *name, int locked)
{
    return c3d__edited(file, edit_set_locked(file, name, locked), "c3d_set_locked", name);
}

c3d_status c3d_set_description(c3d_file *file, const char *name, const char *description)
{
    return c3d__edited(file, edit_set_description(file, name, description), "c3d_set_description",
                       name);
}
