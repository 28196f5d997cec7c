/* Point kinds (markers and model outputs), their units, subjects, and the
 * unit conversion of point data.
 *
 * Everything here is derived on each call from the parameters, the master
 * copy, so it can never disagree with them after an edit.  The kind lists
 * are POINT:ANGLES, FORCES, MOMENTS, POWERS, SCALARS (each with its
 * continuations NAME2, NAME3 ...) and the lists POINT:TYPE_GROUPS names:
 * (list parameter, type name) pairs, a Vicon convention.  The type name
 * also names the units parameter: POINT:<TYPE>_UNITS. */
#include "kinds.h"

#include <stdio.h>
#include <string.h>

/* ---- string lists across continuations ------------------------------------ */

/* Walks the strings of GROUP:NAME, NAME2, NAME3 ... in order. */
typedef struct entry_iter {
    const c3d_file *f;
    const char *group, *name;
    int part; /* 1-based continuation being read */
    const c3d_param *p;
    size_t i; /* next string of p */
} entry_iter;

static void iter_start(entry_iter *it, const c3d_file *f, const char *group, const char *name)
{
    memset(it, 0, sizeof *it);
    it->f = f;
    it->group = group;
    it->name = name;
}

static const char *iter_next(entry_iter *it)
{
    for (;;) {
        if (it->p && it->i < it->p->elements && it->p->type == C3D_TYPE_CHAR)
            return it->p->strings[it->i++];
        it->p = c3d__continuation(it->f, it->group, it->name, (size_t)++it->part);
        it->i = 0;
        if (!it->p) return NULL;
    }
}

static size_t list_length(const c3d_file *f, const char *group, const char *name)
{
    entry_iter it;
    size_t n = 0;
    iter_start(&it, f, group, name);
    while (iter_next(&it)) n++;
    return n;
}

/* Entry k, a whole parameter (continuation) at a time: looping over the
 * entries of a list stays linear. */
static const char *list_entry(const c3d_file *f, const char *group, const char *name, size_t k)
{
    for (size_t part = 1;; part++) {
        const c3d_param *p = c3d__continuation(f, group, name, part);
        if (!p) return NULL;
        size_t n = p->type == C3D_TYPE_CHAR ? p->elements : 0;
        if (k < n) return p->strings[k];
        k -= n;
    }
}

/* ---- kind names ------------------------------------------------------------ */

static const char *const kind_names[C3D_KIND_COUNT] = {"marker", "angle",  "force", "moment",
                                                       "power",  "scalar", "other"};
/* The type names of TYPE_GROUPS, which also name the units parameters. */
static const char *const type_names[C3D_KIND_COUNT] = {"MARKER", "ANGLE",  "FORCE", "MOMENT",
                                                       "POWER",  "SCALAR", NULL};
/* The lists a file may hold without TYPE_GROUPS, and their kinds. */
static const struct {
    const char *list;
    c3d_kind kind;
} standard_lists[] = {{"ANGLES", C3D_KIND_ANGLE},
                      {"FORCES", C3D_KIND_FORCE},
                      {"MOMENTS", C3D_KIND_MOMENT},
                      {"POWERS", C3D_KIND_POWER},
                      {"SCALARS", C3D_KIND_SCALAR}};
#define NSTANDARD (sizeof standard_lists / sizeof standard_lists[0])

const char *c3d_kind_name(c3d_kind kind)
{
    return kind >= 0 && kind < C3D_KIND_COUNT ? kind_names[kind] : "unknown";
}

c3d_status c3d_kind_from_name(const char *name, c3d_kind *out)
{
    if (!name || !out) return C3D_ERR_INVALID_ARG;
    for (int k = 0; k < C3D_KIND_COUNT; k++)
        if (c3d__strcaseeq(name, kind_names[k])) {
            *out = (c3d_kind)k;
            return C3D_OK;
        }
    return C3D_ERR_NOT_FOUND;
}

static c3d_kind kind_of_type(const char *type)
{
    for (int k = 0; k < C3D_KIND_OTHER; k++)
        if (c3d__strcaseeq(type, type_names[k])) return (c3d_kind)k;
    return C3D_KIND_OTHER;
}

/* ---- the kind lists ---------------------------------------------------------- */

typedef struct kind_list {
    const char *name; /* POINT parameter holding the labels */
    const char *type; /* type name (units: POINT:<type>_UNITS), NULL if none */
    c3d_kind kind;
} kind_list;

static const c3d_param *type_groups(const c3d_file *f)
{
    const c3d_param *p = c3d__param(f, "POINT", "TYPE_GROUPS");
    return p && p->type == C3D_TYPE_CHAR ? p : NULL;
}

/* The kind lists of a file, each once: the TYPE_GROUPS pairs with a name
 * (the first pair naming a list decides its type, and TYPE_GROUPS decides
 * over the standard meaning of ANGLES and the rest), then the standard
 * lists no pair names.  The names are hashed: a 3-dimensional TYPE_GROUPS
 * holds up to 32 512 pairs, and checking each against the pairs before it
 * was quadratic. */
typedef struct kind_lists {
    kind_list *items; /* `standard` without TYPE_GROUPS, else allocated */
    size_t count;
    kind_list standard[NSTANDARD];
} kind_lists;

static void kind_lists_free(const c3d_file *f, kind_lists *l)
{
    if (l->items != l->standard) c3d__free(&f->al, l->items);
    l->items = NULL;
    l->count = 0;
}

static void count_work(const c3d_file *f, uint64_t n);

/* Whether `name` is in the table already (then false), else put. */
static bool put_new_name(const c3d_file *f, const char **slots, size_t mask, const char *name)
{
    size_t i = (size_t)c3d__hash_nocase(name) & mask, probes = 1;
    while (slots[i] && !c3d__strcaseeq(slots[i], name)) {
        i = (i + 1) & mask;
        probes++;
    }
    count_work(f, probes);
    if (slots[i]) return false;
    slots[i] = name;
    return true;
}

static c3d_status kind_lists_make(const c3d_file *f, kind_lists *out)
{
    const c3d_param *tg = type_groups(f);
    size_t pairs = tg ? tg->elements / 2 : 0, cap = 16;
    out->items = NULL;
    out->count = 0;
    if (pairs == 0) { /* the standard lists, distinct: no allocation */
        out->items = out->standard;
        for (size_t k = 0; k < NSTANDARD; k++) {
            kind_list *l = &out->items[out->count++];
            l->name = standard_lists[k].list;
            l->kind = standard_lists[k].kind;
            l->type = type_names[l->kind];
        }
        return C3D_OK;
    }
    while (cap < 2 * (pairs + NSTANDARD) + 2) cap *= 2;
    const char **names = c3d__calloc(&f->al, cap, sizeof *names);
    out->items = c3d__calloc(&f->al, pairs + NSTANDARD, sizeof *out->items);
    if (!names || !out->items) {
        c3d__free(&f->al, names);
        kind_lists_free(f, out);
        return C3D_ERR_NOMEM;
    }
    for (size_t k = 0; k < pairs; k++) {
        const char *name = tg->strings[2 * k];
        if (!name[0] || !put_new_name(f, names, cap - 1, name)) continue;
        kind_list *l = &out->items[out->count++];
        l->name = name;
        l->type = tg->strings[2 * k + 1];
        l->kind = kind_of_type(l->type);
    }
    for (size_t k = 0; k < NSTANDARD; k++) {
        if (!put_new_name(f, names, cap - 1, standard_lists[k].list)) continue;
        kind_list *l = &out->items[out->count++];
        l->name = standard_lists[k].list;
        l->kind = standard_lists[k].kind;
        l->type = type_names[l->kind];
    }
    c3d__free(&f->al, names);
    return C3D_OK;
}

/* ---- subjects ------------------------------------------------------------------ */

size_t c3d_subject_count(const c3d_file *f)
{
    if (!f) return 0;
    size_t names = list_length(f, "SUBJECTS", "NAMES");
    uint32_t used;
    const c3d_param *u = c3d__param(f, "SUBJECTS", "USED");
    if (u && c3d_param_uint(u, 0, &used) == C3D_OK && used < names) return used;
    return names;
}

const char *c3d_subject_name(const c3d_file *f, size_t s)
{
    if (!f || s >= c3d_subject_count(f)) return NULL;
    return list_entry(f, "SUBJECTS", "NAMES", s);
}

const char *c3d_subject_prefix(const c3d_file *f, size_t s)
{
    if (!f || s >= c3d_subject_count(f)) return NULL;
    const char *p = list_entry(f, "SUBJECTS", "LABEL_PREFIXES", s);
    return p ? p : "";
}

long c3d_subject_index(const c3d_file *f, const char *name)
{
    size_t n = c3d_subject_count(f);
    entry_iter it;
    const char *e;
    iter_start(&it, f, "SUBJECTS", "NAMES");
    for (size_t s = 0; name && s < n && (e = iter_next(&it)) != NULL; s++)
        if (c3d__strcaseeq(e, name)) return (long)s;
    return -1;
}

/* ---- which subject a label belongs to ------------------------------------------ */

/* Work of the lookups below (list entries visited, prefix comparisons,
 * hash probes), counted on the handle for the tests of the time bounds
 * (c3d__work_done).  A handle is used by one thread at a time. */
static void count_work(const c3d_file *f, uint64_t n)
{
    ((c3d_file *)(uintptr_t)f)->work += n;
}

/* Every subject's prefix, hashed: the subject of a label is then found
 * with one probe per distinct prefix length instead of a pass over the
 * subjects (files declare up to 65535 subjects over 65535 points). */
typedef struct prefix_slot {
    const char *prefix; /* NULL: free */
    size_t len;
    long subject; /* the first subject with this prefix */
} prefix_slot;

typedef struct subject_index {
    bool uses_prefixes;
    size_t count;
    prefix_slot *slots;
    size_t mask;
    size_t nlengths;
    size_t lengths[256]; /* distinct prefix lengths, longest first (a char
                          * element holds at most 255 bytes) */
} subject_index;

static uint64_t hash_span(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++) {
        unsigned c = (unsigned char)s[i];
        if (c >= 'a' && c <= 'z') c -= 32;
        h = (h ^ c) * 1099511628211ull;
    }
    return h;
}

static bool span_eq_nocase(const char *a, const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        int x = (unsigned char)a[i], y = (unsigned char)b[i];
        if (x >= 'a' && x <= 'z') x -= 32;
        if (y >= 'a' && y <= 'z') y -= 32;
        if (x != y) return false;
    }
    return true;
}

static prefix_slot *prefix_find(const c3d_file *f, const subject_index *ix, const char *s, size_t n)
{
    size_t i = (size_t)hash_span(s, n) & ix->mask, probes = 1;
    while (ix->slots[i].prefix &&
           !(ix->slots[i].len == n && span_eq_nocase(ix->slots[i].prefix, s, n))) {
        i = (i + 1) & ix->mask;
        probes++;
    }
    count_work(f, probes);
    return &ix->slots[i];
}

static void subject_index_free(const c3d_file *f, subject_index *ix)
{
    c3d__free(&f->al, ix->slots);
    ix->slots = NULL;
}

/* SUBJECTS:USES_PREFIXES when present; otherwise whether any subject has
 * a non-blank prefix. */
static c3d_status subject_index_build(const c3d_file *f, subject_index *ix)
{
    memset(ix, 0, sizeof *ix);
    ix->count = c3d_subject_count(f);
    int32_t v;
    const c3d_param *up = c3d__param(f, "SUBJECTS", "USES_PREFIXES");
    bool told = up && c3d_param_int(up, 0, &v) == C3D_OK;
    size_t cap = 16, bytes;
    while (cap < ix->count * 2 + 1) {
        if (cap > SIZE_MAX / 4) return C3D_ERR_TOO_LARGE;
        cap *= 2;
    }
    if (!c3d__mul_size(cap, sizeof *ix->slots, &bytes)) return C3D_ERR_TOO_LARGE;
    ix->slots = c3d__calloc(&f->al, cap, sizeof *ix->slots);
    if (!ix->slots) return C3D_ERR_NOMEM;
    ix->mask = cap - 1;
    bool any = false, has_len[256] = {false};
    entry_iter it;
    const char *p;
    iter_start(&it, f, "SUBJECTS", "LABEL_PREFIXES");
    for (size_t s = 0; s < ix->count && (p = iter_next(&it)) != NULL; s++) {
        size_t n = strlen(p);
        count_work(f, 1);
        if (n == 0 || n > 255) continue;
        any = true;
        prefix_slot *slot = prefix_find(f, ix, p, n);
        if (!slot->prefix) *slot = (prefix_slot){p, n, (long)s};
        has_len[n] = true;
    }
    ix->uses_prefixes = told ? v != 0 : any;
    for (size_t n = 255; n > 0; n--)
        if (has_len[n]) ix->lengths[ix->nlengths++] = n;
    return C3D_OK;
}

/* The subject a label belongs to, and the length of its prefix.  With
 * prefixes: the subject with the longest non-blank prefix the label starts
 * with and is longer than (the first such subject).  Without: the only
 * subject, when there is one. */
static long indexed_subject(const c3d_file *f, const subject_index *ix, const char *label,
                            size_t *prefix_len)
{
    *prefix_len = 0;
    if (!label) return -1;
    if (!ix->uses_prefixes) return ix->count == 1 ? 0 : -1;
    size_t len = strlen(label);
    for (size_t k = 0; k < ix->nlengths; k++) {
        size_t n = ix->lengths[k];
        if (n >= len) continue;
        const prefix_slot *slot = prefix_find(f, ix, label, n);
        if (slot->prefix) {
            *prefix_len = n;
            return slot->subject;
        }
    }
    return -1;
}

static bool starts_with_nocase(const char *s, const char *prefix)
{
    for (; *prefix; s++, prefix++) {
        int a = (unsigned char)*s, b = (unsigned char)*prefix;
        if (a >= 'a' && a <= 'z') a -= 32;
        if (b >= 'a' && b <= 'z') b -= 32;
        if (a != b) return false; /* also at the end of s */
    }
    return true;
}

/* The same for one label without an index: one pass over the subjects
 * (no allocation), for the one-point calls. */
static long subject_of_label(const c3d_file *f, const char *label, size_t *prefix_len)
{
    size_t n = c3d_subject_count(f), best_len = 0, len;
    long best = -1;
    *prefix_len = 0;
    if (!label) return -1;
    int32_t v;
    const c3d_param *up = c3d__param(f, "SUBJECTS", "USES_PREFIXES");
    bool told = up && c3d_param_int(up, 0, &v) == C3D_OK, any = false;
    if (told && v == 0) return n == 1 ? 0 : -1;
    len = strlen(label);
    entry_iter it;
    const char *p;
    iter_start(&it, f, "SUBJECTS", "LABEL_PREFIXES");
    for (size_t s = 0; s < n && (p = iter_next(&it)) != NULL; s++) {
        size_t pl = strlen(p);
        count_work(f, 1);
        any = any || pl > 0;
        if (pl > 0 && pl < len && pl > best_len && starts_with_nocase(label, p)) {
            best = (long)s;
            best_len = pl;
        }
    }
    if (!told && !any) return n == 1 ? 0 : -1;
    *prefix_len = best_len;
    return best;
}

long c3d_point_subject(const c3d_file *f, size_t point)
{
    size_t len;
    return f && point < f->info.points ? subject_of_label(f, c3d_point_label(f, point), &len) : -1;
}

c3d_status c3d_point_subjects(const c3d_file *f, long *subjects, size_t *prefix_lengths, size_t cap)
{
    if (!f || (!subjects && !prefix_lengths && cap)) return C3D_ERR_INVALID_ARG;
    subject_index ix;
    c3d_status st = subject_index_build(f, &ix);
    for (size_t i = 0; st == C3D_OK && i < cap && i < f->info.points; i++) {
        size_t len;
        long s = indexed_subject(f, &ix, c3d_point_label(f, i), &len);
        if (subjects) subjects[i] = s;
        if (prefix_lengths) prefix_lengths[i] = len;
    }
    subject_index_free(f, &ix);
    return st;
}

static const char *unprefixed(const c3d_file *f, const char *label)
{
    size_t len;
    subject_of_label(f, label, &len);
    return label + len;
}

const char *c3d_point_label_unprefixed(const c3d_file *f, size_t point)
{
    if (!f || point >= f->info.points) return NULL;
    return unprefixed(f, c3d_point_label(f, point));
}

/* ---- the kind of one point ------------------------------------------------------ */

/* A list entry names a point when it equals the label, or the label
 * without its subject's prefix (lists written either way are read). */
static bool entry_names(const char *entry, const char *label, const char *bare)
{
    return c3d__strcaseeq(entry, label) || (bare != label && c3d__strcaseeq(entry, bare));
}

/* What the lists say so far about one label. */
typedef struct kind_vote {
    bool listed;
    c3d_kind kind;
    const char *type; /* NULL when lists of different types name the point */
} kind_vote;

static void vote(kind_vote *v, c3d_kind kind, const char *type)
{
    if (!v->listed) {
        v->listed = true;
        v->kind = kind;
        v->type = type;
        return;
    }
    if (v->kind != kind) v->kind = C3D_KIND_OTHER; /* named in lists of two kinds */
    if (v->type && (!type || !c3d__strcaseeq(v->type, type))) v->type = NULL;
}

/* Votes of the lists naming `label`, or `bare` (its unprefixed form). */
static void vote_list(const c3d_file *f, const kind_list *l, const char *label, const char *bare,
                      kind_vote *v)
{
    entry_iter it;
    const char *e;
    iter_start(&it, f, "POINT", l->name);
    while ((e = iter_next(&it)) != NULL)
        if (entry_names(e, label, bare)) {
            vote(v, l->kind, l->type);
            return;
        }
}

/* Whether a TYPE_GROUPS pair before `before` names `list`. */
static bool named_before(const c3d_param *tg, const char *list, size_t before)
{
    for (size_t k = 0; tg && k < tg->elements / 2 && k < before; k++)
        if (c3d__strcaseeq(tg->strings[2 * k], list)) return true;
    return false;
}

/* The lists without their hash (no memory for it): each pair checked
 * against the pairs before it, pairs^2 steps, but the one-point calls
 * still answer. */
static void label_kind_unhashed(const c3d_file *f, const char *label, const char *bare,
                                kind_vote *v)
{
    const c3d_param *tg = type_groups(f);
    size_t pairs = tg ? tg->elements / 2 : 0;
    for (size_t k = 0; k < pairs + NSTANDARD; k++) {
        kind_list l;
        if (k < pairs) {
            l.name = tg->strings[2 * k];
            l.type = tg->strings[2 * k + 1];
            l.kind = kind_of_type(l.type);
            if (!l.name[0] || named_before(tg, l.name, k)) continue;
        } else {
            l.name = standard_lists[k - pairs].list;
            l.kind = standard_lists[k - pairs].kind;
            l.type = type_names[l.kind];
            if (named_before(tg, l.name, pairs)) continue;
        }
        vote_list(f, &l, label, bare, v);
    }
}

static kind_vote label_kind(const c3d_file *f, const char *label)
{
    kind_vote v = {false, C3D_KIND_MARKER, NULL};
    const char *bare = unprefixed(f, label);
    kind_lists lists;
    if (kind_lists_make(f, &lists) != C3D_OK) {
        label_kind_unhashed(f, label, bare, &v);
        return v;
    }
    for (size_t k = 0; k < lists.count; k++) vote_list(f, &lists.items[k], label, bare, &v);
    kind_lists_free(f, &lists);
    return v;
}

c3d_status c3d_point_kind(const c3d_file *f, size_t point, c3d_kind *out)
{
    if (!f || !out) return C3D_ERR_INVALID_ARG;
    if (point >= f->info.points) return C3D_ERR_RANGE;
    *out = label_kind(f, c3d_point_label(f, point)).kind;
    return C3D_OK;
}

/* POINT:<type>_UNITS, "" when absent or not text. */
static const char *type_units(const c3d_file *f, const char *type)
{
    char name[160];
    if (!type || !type[0]) return "";
    snprintf(name, sizeof name, "%s_UNITS", type);
    const c3d_param *p = c3d__param(f, "POINT", name);
    const char *s = p ? c3d_param_string(p, 0) : NULL;
    return s ? s : "";
}

const char *c3d_kind_units(const c3d_file *f, c3d_kind kind)
{
    if (!f || kind < 0 || kind >= C3D_KIND_COUNT) return NULL;
    if (kind == C3D_KIND_MARKER) return c3d__length_units(f);
    return type_units(f, type_names[kind]);
}

const char *c3d_point_unit(const c3d_file *f, size_t point)
{
    if (!f || point >= f->info.points) return NULL;
    kind_vote v = label_kind(f, c3d_point_label(f, point));
    if (v.kind == C3D_KIND_MARKER) return c3d__length_units(f);
    /* a list typed MARKER in TYPE_GROUPS still holds lengths */
    return v.kind == C3D_KIND_OTHER ? type_units(f, v.type) : c3d_kind_units(f, v.kind);
}

/* ---- every point at once: a table of list entries ------------------------------ */

typedef struct entry_slot {
    const char *key; /* the entry as stored (not owned) */
    c3d_kind kind;
} entry_slot;

typedef struct entry_table {
    entry_slot *slots;
    size_t mask;
} entry_table;

static entry_slot *table_find(const entry_table *t, const char *key)
{
    size_t i = (size_t)c3d__hash_nocase(key) & t->mask;
    while (t->slots[i].key && !c3d__strcaseeq(t->slots[i].key, key)) i = (i + 1) & t->mask;
    return &t->slots[i];
}

static size_t total_entries(const c3d_file *f, const kind_lists *lists)
{
    size_t n = 0;
    for (size_t k = 0; k < lists->count; k++) n += list_length(f, "POINT", lists->items[k].name);
    return n;
}

static c3d_status table_fill(const c3d_file *f, entry_table *t, const kind_lists *lists)
{
    size_t n = total_entries(f, lists), cap = 16, bytes;
    while (cap < n * 2 + 1) {
        if (cap > SIZE_MAX / 4) return C3D_ERR_TOO_LARGE;
        cap *= 2;
    }
    if (!c3d__mul_size(cap, sizeof *t->slots, &bytes)) return C3D_ERR_TOO_LARGE;
    t->slots = c3d__calloc(&f->al, cap, sizeof *t->slots);
    if (!t->slots) return C3D_ERR_NOMEM;
    t->mask = cap - 1;
    for (size_t k = 0; k < lists->count; k++) {
        const kind_list *l = &lists->items[k];
        entry_iter it;
        const char *e;
        iter_start(&it, f, "POINT", l->name);
        while ((e = iter_next(&it)) != NULL) {
            entry_slot *s = table_find(t, e);
            if (!s->key) {
                s->key = e;
                s->kind = l->kind;
            } else if (s->kind != l->kind) {
                s->kind = C3D_KIND_OTHER;
            }
        }
    }
    return C3D_OK;
}

static c3d_status table_build(const c3d_file *f, entry_table *t)
{
    kind_lists lists;
    c3d_status st = kind_lists_make(f, &lists);
    t->slots = NULL;
    if (st == C3D_OK) st = table_fill(f, t, &lists);
    kind_lists_free(f, &lists);
    return st;
}

static c3d_kind table_kind(const c3d_file *f, const entry_table *t, const subject_index *ix,
                           const char *label)
{
    kind_vote v = {false, C3D_KIND_MARKER, NULL};
    size_t len;
    indexed_subject(f, ix, label, &len);
    const char *bare = label ? label + len : label;
    const entry_slot *s = table_find(t, label);
    if (s->key) vote(&v, s->kind, NULL);
    if (bare != label && (s = table_find(t, bare))->key) vote(&v, s->kind, NULL);
    return v.kind;
}

c3d_status c3d_point_kinds(const c3d_file *f, c3d_kind *out, size_t cap)
{
    if (!f || (!out && cap)) return C3D_ERR_INVALID_ARG;
    entry_table t;
    subject_index ix;
    c3d_status st = table_build(f, &t);
    if (st != C3D_OK) return st;
    st = subject_index_build(f, &ix);
    for (size_t i = 0; st == C3D_OK && i < cap && i < f->info.points; i++)
        out[i] = table_kind(f, &t, &ix, c3d_point_label(f, i));
    subject_index_free(f, &ix);
    c3d__free(&f->al, t.slots);
    return st;
}

c3d_status c3d_points_of_kind(const c3d_file *f, c3d_kind kind, const char *subject, uint32_t *out,
                              size_t cap, size_t *count)
{
    if (!f || !count || (!out && cap) || kind < C3D_KIND_ANY || kind >= C3D_KIND_COUNT)
        return C3D_ERR_INVALID_ARG;
    long want = -1;
    if (subject && subject[0] && (want = c3d_subject_index(f, subject)) < 0)
        return C3D_ERR_NOT_FOUND;
    entry_table t = {NULL, 0};
    subject_index ix;
    c3d_status st = kind != C3D_KIND_ANY ? table_build(f, &t) : C3D_OK;
    if (st != C3D_OK) return st;
    st = subject_index_build(f, &ix);
    size_t n = 0;
    for (size_t i = 0; st == C3D_OK && i < f->info.points; i++) {
        const char *label = c3d_point_label(f, i);
        size_t len;
        if (subject && indexed_subject(f, &ix, label, &len) != want) continue;
        if (kind != C3D_KIND_ANY && table_kind(f, &t, &ix, label) != kind) continue;
        if (n < cap) out[n] = (uint32_t)i;
        n++;
    }
    subject_index_free(f, &ix);
    c3d__free(&f->al, t.slots);
    if (st == C3D_OK) *count = n;
    return st;
}

/* ---- units ---------------------------------------------------------------------- */

typedef struct unit_def {
    const char *name;
    double factor; /* in the SI unit */
} unit_def;

/* Unit names are compared without regard to case ("MM" and "M" appear in
 * old files); the tables hold no pair that differs only in case. */
static const unit_def length_units[] = {{"mm", 1e-3},   {"cm", 1e-2},     {"dm", 1e-1},  {"m", 1.0},
                                        {"in", 0.0254}, {"inch", 0.0254}, {"ft", 0.3048}};
static const unit_def force_units[] = {{"N", 1.0}, {"kN", 1e3}, {"lbf", 4.4482216152605}};
static const unit_def power_units[] = {{"W", 1.0}, {"kW", 1e3}};

#define NUNITS(t) (sizeof t / sizeof t[0])

/* Trimmed [s, s+len) compared with a table entry. */
static bool span_eq(const char *s, size_t len, const char *name)
{
    size_t n = strlen(name);
    if (n != len) return false;
    for (size_t i = 0; i < n; i++) {
        int a = (unsigned char)s[i], b = (unsigned char)name[i];
        if (a >= 'a' && a <= 'z') a -= 32;
        if (b >= 'a' && b <= 'z') b -= 32;
        if (a != b) return false;
    }
    return true;
}

static bool lookup(const unit_def *table, size_t n, const char *s, size_t len, double *out)
{
    for (size_t i = 0; i < n; i++)
        if (span_eq(s, len, table[i].name)) {
            *out = table[i].factor;
            return true;
        }
    return false;
}

static size_t separator_len(const char *s, size_t len)
{
    if (len >= 1 && (s[0] == '.' || s[0] == '*' || s[0] == ' ' || s[0] == '-')) return 1;
    if (len >= 2 && (unsigned char)s[0] == 0xC2 && (unsigned char)s[1] == 0xB7) return 2; /* · */
    if (len >= 3 && (unsigned char)s[0] == 0xE2 && (unsigned char)s[1] == 0x8B &&
        (unsigned char)s[2] == 0x85)
        return 3; /* ⋅ */
    return 0;
}

/* A force unit followed by a length unit, with or without a separator:
 * "Nmm", "N.mm", "N·m", "N m", "kNm". */
static bool moment_factor(const char *s, size_t len, double *out)
{
    for (size_t i = 0; i < NUNITS(force_units); i++) {
        size_t fl = strlen(force_units[i].name);
        if (fl >= len || !span_eq(s, fl, force_units[i].name)) continue;
        size_t sep = separator_len(s + fl, len - fl);
        double lf;
        if (lookup(length_units, NUNITS(length_units), s + fl + sep, len - fl - sep, &lf)) {
            *out = force_units[i].factor * lf;
            return true;
        }
    }
    return false;
}

static bool unit_si(c3d_kind kind, const char *s, size_t len, double *out)
{
    switch (kind) {
    case C3D_KIND_MARKER: return lookup(length_units, NUNITS(length_units), s, len, out);
    case C3D_KIND_FORCE: return lookup(force_units, NUNITS(force_units), s, len, out);
    case C3D_KIND_MOMENT: return moment_factor(s, len, out);
    case C3D_KIND_POWER: return lookup(power_units, NUNITS(power_units), s, len, out);
    default: return false;
    }
}

/* Splits a trimmed unit at '/': "Nmm/kg" is the numerator "Nmm" per "kg". */
typedef struct unit_parts {
    const char *num, *den;
    size_t num_len, den_len;
} unit_parts;

static void trim(const char **s, size_t *len)
{
    while (*len && (**s == ' ' || **s == '\t')) (*s)++, (*len)--;
    while (*len && ((*s)[*len - 1] == ' ' || (*s)[*len - 1] == '\t')) (*len)--;
}

static unit_parts split_unit(const char *u)
{
    unit_parts p = {u, "", strlen(u), 0};
    const char *slash = strchr(u, '/');
    if (slash) {
        p.num_len = (size_t)(slash - u);
        p.den = slash + 1;
        p.den_len = strlen(p.den);
    }
    trim(&p.num, &p.num_len);
    trim(&p.den, &p.den_len);
    return p;
}

c3d_status c3d_unit_factor(c3d_kind kind, const char *from, const char *to, double *factor)
{
    if (!from || !to || !factor) return C3D_ERR_INVALID_ARG;
    /* angles, scalars and unknown types are never converted */
    if (kind != C3D_KIND_MARKER && kind != C3D_KIND_FORCE && kind != C3D_KIND_MOMENT &&
        kind != C3D_KIND_POWER)
        return C3D_ERR_INVALID_ARG;
    unit_parts a = split_unit(from), b = split_unit(to);
    double fa, fb;
    /* a per-mass (or per-anything) unit converts only to the same denominator */
    if (a.den_len != b.den_len || (a.den_len && !span_eq(a.den, a.den_len, b.den)) ||
        !unit_si(kind, a.num, a.num_len, &fa) || !unit_si(kind, b.num, b.num_len, &fb))
        return C3D_ERR_UNSUPPORTED;
    *factor = fa == fb ? 1.0 : fa / fb;
    return C3D_OK;
}

/* ---- converted point data ------------------------------------------------------ */

static const char *target_for(const c3d_unit_target *to, c3d_kind kind)
{
    switch (kind) {
    case C3D_KIND_MARKER: return to->length;
    case C3D_KIND_FORCE: return to->force;
    case C3D_KIND_MOMENT: return to->moment;
    case C3D_KIND_POWER: return to->power;
    default: return NULL;
    }
}

/* The parameter holding a kind's units, for error reports. */
static void units_param(c3d_kind kind, char *buf, size_t cap)
{
    if (kind == C3D_KIND_MARKER)
        snprintf(buf, cap, "POINT:UNITS");
    else
        snprintf(buf, cap, "POINT:%s_UNITS", type_names[kind]);
}

static c3d_status kind_factor(const c3d_file *f, c3d_kind kind, const c3d_unit_target *to,
                              double *factor, c3d_error *err)
{
    const char *target = to ? target_for(to, kind) : NULL;
    *factor = 1.0;
    if (!target || !target[0]) return C3D_OK; /* kept as stored */
    const char *from = c3d_kind_units(f, kind);
    double dummy;
    char param[64];
    units_param(kind, param, sizeof param);
    if (!unit_si(kind, split_unit(target).num, split_unit(target).num_len, &dummy))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "target unit not understood", 0, param);
    c3d_status st = c3d_unit_factor(kind, from, target, factor);
    if (st != C3D_OK)
        return c3d__fail(err, st,
                         from[0] ? "the file's unit cannot be converted to the target"
                                 : "the file gives no unit to convert from",
                         0, param);
    return C3D_OK;
}

c3d_status c3d_point_factor(const c3d_file *f, size_t point, const c3d_unit_target *to,
                            double *factor, c3d_error *err)
{
    c3d_kind kind;
    if (!factor) return C3D_ERR_INVALID_ARG;
    c3d_status st = c3d_point_kind(f, point, &kind);
    return st == C3D_OK ? kind_factor(f, kind, to, factor, err) : st;
}

/* The factor of every kind the selection holds (1 for the others). */
static c3d_status selection_factors(const c3d_file *f, const c3d_kind *kinds,
                                    const uint32_t *points, size_t n, bool residuals,
                                    const c3d_unit_target *to, double kf[C3D_KIND_COUNT],
                                    c3d_error *err)
{
    c3d_status st = C3D_OK;
    for (int k = 0; st == C3D_OK && k < C3D_KIND_COUNT; k++) {
        bool used = false;
        for (size_t i = 0; i < n && !used; i++) used = kinds[points ? points[i] : i] == (c3d_kind)k;
        kf[k] = 1.0;
        /* residuals are lengths in POINT:UNITS whatever the kind */
        if (used || (k == C3D_KIND_MARKER && residuals))
            st = kind_factor(f, (c3d_kind)k, to, &kf[k], err);
    }
    return st;
}

c3d_status c3d_copy_points_converted(const c3d_file *f, uint32_t first_index, uint32_t nframes,
                                     const uint32_t *points, size_t npoints,
                                     const c3d_unit_target *to, float *out_xyz, float *out_residual,
                                     c3d_error *err)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    size_t n = points ? npoints : f->info.points;
    /* the checks of c3d_copy_points first: its errors before ours */
    if (first_index > f->info.frames || nframes > f->info.frames - first_index)
        return C3D_ERR_RANGE;
    for (size_t i = 0; points && i < n; i++)
        if (points[i] >= f->info.points) return C3D_ERR_RANGE;
    if (nframes && n && !c3d_points(f)) return C3D_ERR_NO_DATA;
    c3d_status st;
    c3d_kind *kinds = c3d__calloc(&f->al, f->info.points ? f->info.points : 1, sizeof *kinds);
    if (!kinds) return C3D_ERR_NOMEM;
    double kf[C3D_KIND_COUNT];
    st = c3d_point_kinds(f, kinds, f->info.points);
    if (st == C3D_OK)
        st = selection_factors(f, kinds, points, n, out_residual != NULL, to, kf, err);
    if (st == C3D_OK)
        st = c3d_copy_points(f, first_index, nframes, points, npoints, out_xyz, out_residual);
    if (st == C3D_OK) {
        double length = kf[C3D_KIND_MARKER];
        for (size_t r = 0; n && r < (size_t)nframes * n; r++) {
            double s = kf[kinds[points ? points[r % n] : r % n]];
            if (out_xyz && s != 1.0)
                for (int c = 0; c < 3; c++) out_xyz[3 * r + c] = (float)(out_xyz[3 * r + c] * s);
            if (out_residual && length != 1.0 && out_residual[r] > 0)
                out_residual[r] = (float)(out_residual[r] * length);
        }
    }
    c3d__free(&f->al, kinds);
    return st;
}

/* ---- keeping the lists in step with point edits --------------------------------- */

/* A list being rebuilt: pointers into the parameters (or the caller's
 * strings); c3d__put_string_list copies them before the old ones go. */
typedef struct list_copy {
    char **items;
    size_t n, cap;
} list_copy;

static c3d_status list_push(const c3d_file *f, list_copy *l, const char *s)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 16, bytes;
        if (!c3d__mul_size(cap, sizeof *l->items, &bytes)) return C3D_ERR_TOO_LARGE;
        char **items = c3d__realloc(&f->al, l->items, bytes);
        if (!items) return C3D_ERR_NOMEM;
        l->items = items;
        l->cap = cap;
    }
    l->items[l->n++] = (char *)(uintptr_t)s;
    return C3D_OK;
}

static bool list_has(const c3d_file *f, const char *name, const char *s)
{
    entry_iter it;
    const char *e;
    iter_start(&it, f, "POINT", name);
    while ((e = iter_next(&it)) != NULL)
        if (c3d__strcaseeq(e, s)) return true;
    return false;
}

static c3d_status write_if_changed(c3d_file *f, const char *name, list_copy *l, bool changed,
                                   c3d_status st)
{
    if (st == C3D_OK && changed) st = c3d__put_string_list(f, "POINT", name, l->items, l->n);
    c3d__free(&f->al, l->items);
    return st;
}

/* The two forms a label can take in a list: in full, and without its
 * subject's prefix (bare == label when it has none). */
typedef struct label_forms {
    const char *label, *bare;
} label_forms;

/* After each entry naming `old`, the new name in the same form, unless the
 * list has it already. */
static c3d_status add_alias_in(c3d_file *f, const char *name, label_forms old, label_forms new_)
{
    list_copy l = {NULL, 0, 0};
    entry_iter it;
    const char *e;
    bool changed = false, full_done = false, bare_done = false;
    c3d_status st = C3D_OK;
    iter_start(&it, f, "POINT", name);
    while (st == C3D_OK && (e = iter_next(&it)) != NULL) {
        st = list_push(f, &l, e);
        if (st != C3D_OK) break;
        if (c3d__strcaseeq(e, old.label)) {
            if (!full_done && !list_has(f, name, new_.label)) {
                st = list_push(f, &l, new_.label);
                changed = true;
            }
            full_done = true;
        } else if (old.bare != old.label && c3d__strcaseeq(e, old.bare)) {
            if (!bare_done && !list_has(f, name, new_.bare)) {
                st = list_push(f, &l, new_.bare);
                changed = true;
            }
            bare_done = true;
        }
    }
    return write_if_changed(f, name, &l, changed, st);
}

/* What is dropped: entries naming `gone` that no point answers to any
 * more, point `point` (SIZE_MAX: none) being labelled `now` already, or
 * being removed when now is NULL.  Whether some point answers to each form
 * is found once, with the subject index (an entry per point per subject was
 * points x subjects per entry). */
typedef struct drop_ctx {
    label_forms gone;
    size_t point;
    const char *now;
    bool answers_found, label_answered, bare_answered;
} drop_ctx;

static bool answers(const char *form, const char *label, const char *bare)
{
    return entry_names(form, label, bare);
}

/* Found when an entry first names `gone` (a file with no such entry
 * allocates nothing here). */
static c3d_status find_answers(const c3d_file *f, drop_ctx *d)
{
    subject_index ix;
    c3d_status st = subject_index_build(f, &ix);
    d->label_answered = d->bare_answered = false;
    for (size_t i = 0; st == C3D_OK && i < f->info.points; i++) {
        const char *label = i == d->point ? d->now : c3d_point_label(f, i);
        size_t len = 0;
        if (!label) continue;
        indexed_subject(f, &ix, label, &len);
        d->label_answered = d->label_answered || answers(d->gone.label, label, label + len);
        d->bare_answered = d->bare_answered || answers(d->gone.bare, label, label + len);
    }
    subject_index_free(f, &ix);
    if (st == C3D_OK) d->answers_found = true;
    return st;
}

/* Entry names a form of `gone` (drop_in): whether a point answers to it. */
static bool named_by_some_point(const char *entry, const drop_ctx *d)
{
    return c3d__strcaseeq(entry, d->gone.label) ? d->label_answered : d->bare_answered;
}

static c3d_status drop_in(c3d_file *f, const char *name, drop_ctx *d)
{
    list_copy l = {NULL, 0, 0};
    entry_iter it;
    const char *e;
    bool changed = false;
    c3d_status st = C3D_OK;
    iter_start(&it, f, "POINT", name);
    while (st == C3D_OK && (e = iter_next(&it)) != NULL) {
        bool names_gone = entry_names(e, d->gone.label, d->gone.bare);
        if (names_gone && !d->answers_found && (st = find_answers(f, d)) != C3D_OK) break;
        if (names_gone && !named_by_some_point(e, d)) {
            changed = true;
            continue;
        }
        st = list_push(f, &l, e);
    }
    return write_if_changed(f, name, &l, changed, st);
}

/* The kind lists' names copied out: rewriting a list must not move what
 * the next name points into. */
typedef c3d_status (*list_fn)(c3d_file *f, const char *name, const void *ctx);

/* The names are copied first when TYPE_GROUPS gives them: rewriting a
 * list may replace the parameter they point into. */
static c3d_status each_kind_list(c3d_file *f, list_fn fn, const void *ctx)
{
    kind_lists lists;
    c3d_status st = kind_lists_make(f, &lists);
    if (st != C3D_OK) return st;
    if (lists.items == lists.standard) {
        for (size_t k = 0; st == C3D_OK && k < lists.count; k++)
            st = fn(f, lists.items[k].name, ctx);
        return st;
    }
    size_t bytes = 0, at = 0;
    for (size_t k = 0; k < lists.count; k++) bytes += strlen(lists.items[k].name) + 1;
    char *names = c3d__malloc(&f->al, bytes ? bytes : 1);
    for (size_t k = 0; names && k < lists.count; k++) {
        size_t n = strlen(lists.items[k].name) + 1;
        memcpy(names + at, lists.items[k].name, n);
        at += n;
    }
    kind_lists_free(f, &lists);
    if (!names) return C3D_ERR_NOMEM;
    for (at = 0; st == C3D_OK && at < bytes; at += strlen(names + at) + 1)
        st = fn(f, names + at, ctx);
    c3d__free(&f->al, names);
    return st;
}

typedef struct rename_ctx {
    label_forms old, new_;
} rename_ctx;

static c3d_status alias_fn(c3d_file *f, const char *name, const void *vctx)
{
    const rename_ctx *c = vctx;
    return add_alias_in(f, name, c->old, c->new_);
}

static c3d_status drop_fn(c3d_file *f, const char *name, const void *vctx)
{
    return drop_in(f, name, (drop_ctx *)(uintptr_t)vctx); /* the answers, once */
}

c3d_status c3d__kinds_add_alias(c3d_file *f, size_t point, const char *new_label)
{
    if (point >= f->info.points) return C3D_ERR_RANGE;
    const char *old = c3d_point_label(f, point); /* list writes leave labels alone */
    rename_ctx c = {{old, unprefixed(f, old)}, {new_label, unprefixed(f, new_label)}};
    return each_kind_list(f, alias_fn, &c);
}

c3d_status c3d__kinds_drop_renamed(c3d_file *f, const char *label, size_t point, const char *now)
{
    drop_ctx d = {{label, unprefixed(f, label)}, point, now, false, false, false};
    return each_kind_list(f, drop_fn, &d);
}
