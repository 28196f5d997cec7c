/* Parameter section: group and parameter records in file order, following
 * the "next" offsets, with typed getters over the decoded values. */
#include "c3d_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The block-count byte cannot say more than 255 blocks; records that run
 * past an understated count are still read up to that bound. */
#define MAX_PARAM_BYTES (255u * C3D_BLOCK)

typedef struct cursor {
    const uint8_t *p; /* section bytes */
    size_t len;       /* bytes available in the section view */
    uint64_t base;    /* file offset of p[0] */
} cursor;

static bool has(const cursor *c, size_t pos, size_t n)
{
    return pos <= c->len && n <= c->len - pos;
}

void c3d__free_param(const c3d_alloc *al, c3d_param *p)
{
    c3d__free(al, p->name);
    c3d__free(al, p->description);
    c3d__free(al, p->data);
    if (p->strings) {
        for (size_t i = 0; i < p->elements; i++) c3d__free(al, p->strings[i]);
        c3d__free(al, p->strings);
    }
}

static void index_free(c3d_file *f, c3d_name_index *ix);

void c3d__free_params(c3d_file *f)
{
    c3d_group *g = f->groups.items;
    for (size_t i = 0; i < f->groups.count; i++) {
        c3d__free(&f->al, g[i].name);
        c3d__free(&f->al, g[i].description);
    }
    c3d_param *p = f->params.items;
    for (size_t i = 0; i < f->params.count; i++) c3d__free_param(&f->al, &p[i]);
    c3d__vec_free(&f->al, &f->groups);
    c3d__vec_free(&f->al, &f->params);
    c3d__free(&f->al, f->param_image);
    f->param_image = NULL;
    index_free(f, &f->param_index);
    index_free(f, &f->group_index);
}

/* Right-trims spaces and NULs; a NUL inside the name also ends it. */
static size_t trimmed_length(const char *s, size_t n)
{
    const char *nul = memchr(s, '\0', n);
    if (nul) n = (size_t)(nul - s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\0')) n--;
    return n;
}

static size_t type_size(c3d_type t)
{
    return t == C3D_TYPE_CHAR ? 1u : (size_t)t;
}

static bool valid_type(int t)
{
    return t == C3D_TYPE_CHAR || t == C3D_TYPE_BYTE || t == C3D_TYPE_INT16 || t == C3D_TYPE_FLOAT;
}

static c3d_status make_strings(const c3d_alloc *al, c3d_param *p)
{
    size_t len = p->ndims >= 1 ? (size_t)p->dims[0] : 1;
    p->strings = c3d__calloc(al, p->elements ? p->elements : 1, sizeof *p->strings);
    if (!p->strings) return C3D_ERR_NOMEM;
    for (size_t i = 0; i < p->elements; i++) {
        const char *s = (const char *)p->data + i * len;
        p->strings[i] = c3d__strndup(al, s, len ? trimmed_length(s, len) : 0);
        if (!p->strings[i]) return C3D_ERR_NOMEM;
    }
    return C3D_OK;
}

static c3d_status decode_values(c3d_file *f, c3d_param *p, const uint8_t *src)
{
    p->data = c3d__malloc(&f->al, p->data_size);
    if (!p->data) return C3D_ERR_NOMEM;
    size_t n = p->data_size / type_size(p->type);
    if (p->type == C3D_TYPE_INT16)
        c3d__decode_i16_array(p->data, src, n, f->processor);
    else if (p->type == C3D_TYPE_FLOAT)
        c3d__decode_f32_array(p->data, src, n, f->processor);
    else if (p->data_size)
        memcpy(p->data, src, p->data_size);
    if (p->type == C3D_TYPE_CHAR) return make_strings(&f->al, p);
    return C3D_OK;
}

static void count_elements(c3d_param *p)
{
    size_t n = 1;
    int first = p->type == C3D_TYPE_CHAR ? 1 : 0; /* char: dim 1 is the string length */
    for (int i = first; i < p->ndims; i++) n *= (size_t)p->dims[i];
    p->elements = n;
}

/* Reads the description at pos; returns false when it does not fit. */
static bool read_description(const c3d_alloc *al, const cursor *c, size_t pos, char **out,
                             size_t *end, c3d_status *st)
{
    *st = C3D_OK;
    if (!has(c, pos, 1)) return false;
    size_t m = c->p[pos];
    if (!has(c, pos + 1, m)) return false;
    *out = c3d__strndup(al, (const char *)c->p + pos + 1, m);
    if (!*out) *st = C3D_ERR_NOMEM;
    *end = pos + 1 + m;
    return true;
}

typedef struct record {
    size_t pos; /* section offset of the record */
    int id;     /* signed id byte */
    bool locked;
    const char *name;
    size_t name_len;
    size_t next_word; /* section offset of the next-offset word */
    uint16_t next;    /* value of the next-offset word */
} record;

static c3d_status add_group(c3d_file *f, const cursor *c, const record *r, size_t *end)
{
    c3d_group *g = c3d__vec_push(&f->al, &f->groups, sizeof *g);
    if (!g) return C3D_ERR_NOMEM;
    g->id = -r->id;
    g->locked = r->locked;
    g->offset = c->base + r->pos;
    g->name = c3d__strndup(&f->al, r->name, trimmed_length(r->name, r->name_len));
    if (!g->name) return C3D_ERR_NOMEM;
    c3d_status st;
    if (!read_description(&f->al, c, r->next_word + 2, &g->description, end, &st)) {
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, g->offset,
                  "group %s: description runs past the readable parameter bytes", g->name);
        *end = c->len;
    }
    if (st != C3D_OK) return st;
    g->seq = f->next_seq++;
    g->raw = c->p + r->pos;
    g->raw_len = *end - r->pos;
    if (!g->description) g->description = c3d__strndup(&f->al, "", 0);
    return g->description ? C3D_OK : C3D_ERR_NOMEM;
}

/* Returns C3D_OK with *end = 0 when the record is malformed and was skipped. */
static c3d_status add_param(c3d_file *f, const cursor *c, const record *r, size_t *end)
{
    size_t pos = r->next_word + 2;
    uint64_t at = c->base + r->pos;
    *end = 0;
    if (!has(c, pos, 2)) return C3D_OK;
    int type = (int8_t)c->p[pos];
    int ndims = c->p[pos + 1];
    if (!valid_type(type) || ndims > C3D_MAX_DIMS || !has(c, pos + 2, (size_t)ndims)) {
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, at,
                  "parameter %.*s: invalid type %d or %d dimensions; record skipped",
                  (int)r->name_len, r->name, type, ndims);
        return C3D_OK;
    }
    size_t data_size = type_size((c3d_type)type);
    for (int i = 0; i < ndims; i++) data_size *= c->p[pos + 2 + i]; /* <= 4*255^7 fits */
    size_t data_pos = pos + 2 + (size_t)ndims;
    if (!has(c, data_pos, data_size)) {
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, at,
                  "parameter %.*s: %zu data bytes run past the parameter section; record skipped",
                  (int)r->name_len, r->name, data_size);
        return C3D_OK;
    }
    c3d_param *p = c3d__vec_push(&f->al, &f->params, sizeof *p);
    if (!p) return C3D_ERR_NOMEM;
    p->group_id = r->id;
    p->group_name = "";
    p->locked = r->locked;
    p->offset = at;
    p->type = (c3d_type)type;
    p->ndims = ndims;
    for (int i = 0; i < ndims; i++) p->dims[i] = c->p[pos + 2 + i];
    p->data_size = data_size;
    count_elements(p);
    if (p->type == C3D_TYPE_CHAR && ndims >= 3 && p->dims[0] == 0 && p->elements) {
        /* strings of length 0 in 2+ dims hold no byte: (0, 255, 255, 255)
         * would be 16 million empty strings from a record of a few bytes */
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, at,
                  "parameter %.*s: %zu strings of length 0 in %d dims; read as no strings",
                  (int)r->name_len, r->name, p->elements, ndims - 1);
        p->elements = 0;
    }
    p->name = c3d__strndup(&f->al, r->name, trimmed_length(r->name, r->name_len));
    if (!p->name) return C3D_ERR_NOMEM;
    c3d_status st = decode_values(f, p, c->p + data_pos);
    if (st != C3D_OK) return st;
    if (!read_description(&f->al, c, data_pos + data_size, &p->description, end, &st)) {
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, at,
                  "parameter %s: description runs past the readable parameter bytes", p->name);
        *end = c->len;
    }
    if (st != C3D_OK) return st;
    p->seq = f->next_seq++;
    p->raw = c->p + r->pos;
    p->raw_len = *end - r->pos;
    if (!p->description) p->description = c3d__strndup(&f->al, "", 0);
    return p->description ? C3D_OK : C3D_ERR_NOMEM;
}

/* Spec 2.2 asks for letters, digits and '_'; vendors also use other
 * printable ASCII ("ALt-Colour", "$bodymass").  Control or 8-bit bytes mean
 * the bytes are not a record (junk after the last record, a bad pointer). */
static bool name_char(int c, size_t i)
{
    return (c > ' ' && c < 0x7F) || (i > 0 && (c == ' ' || c == 0));
}

static bool plausible_record(const cursor *c, size_t pos)
{
    if (!has(c, pos, 2)) return false;
    int nlen = (int8_t)c->p[pos], id = (int8_t)c->p[pos + 1];
    /* ids are 1..127 (groups store -1..-127): an id byte of 0x80 is junk */
    if (nlen == 0 || id == 0 || id == -128 || nlen == -128) return false;
    size_t n = (size_t)(nlen < 0 ? -nlen : nlen);
    if (!has(c, pos + 2, n + 2)) return false;
    for (size_t i = 0; i < n; i++)
        if (!name_char(c->p[pos + 2 + i], i)) return false;
    if (id < 0) return true;
    size_t tail = pos + 4 + n;
    return has(c, tail, 2) && valid_type((int8_t)c->p[tail]) && c->p[tail + 1] <= C3D_MAX_DIMS;
}

/* Zero bytes (or the end of the section) where a record could start. */
static bool at_terminator(const cursor *c, size_t pos)
{
    return !has(c, pos, 2) || c->p[pos] == 0 || c->p[pos + 1] == 0;
}

typedef enum record_kind { RECORD_OK, RECORD_END, RECORD_JUNK } record_kind;

/* Reads the fixed prefix of a record at pos. */
static record_kind read_record(c3d_file *f, const cursor *c, size_t pos, record *r)
{
    if (at_terminator(c, pos)) return RECORD_END; /* zero padding ends the records */
    if (!plausible_record(c, pos)) return RECORD_JUNK;
    size_t n = (size_t)abs((int8_t)c->p[pos]);
    r->pos = pos;
    r->id = (int8_t)c->p[pos + 1];
    r->locked = (int8_t)c->p[pos] < 0;
    r->name = (const char *)c->p + pos + 2;
    r->name_len = n;
    r->next_word = pos + 2 + n;
    r->next = c3d_decode_u16(c->p + r->next_word, f->processor);
    return RECORD_OK;
}

/* A record whose own next offset leads to another record (or the end):
 * two in a row are not a chance pattern in junk. */
static bool chained_record(const c3d_file *f, const cursor *c, size_t pos)
{
    if (!plausible_record(c, pos)) return false;
    size_t word = pos + 2 + (size_t)abs((int8_t)c->p[pos]);
    uint16_t next = c3d_decode_u16(c->p + word, f->processor);
    return next != 0 && plausible_record(c, word + next);
}

/* After junk at pos: the next chained record inside the declared section. */
static size_t resync(const c3d_file *f, const cursor *c, size_t pos, size_t declared_bytes)
{
    size_t limit = declared_bytes < c->len ? declared_bytes : c->len;
    for (size_t p = pos + 1; p + 4 <= limit; p++)
        if (chained_record(f, c, p)) return p;
    return 0;
}

/* Where the record after r starts.  The next offset is the rule, but when it
 * leads to bytes that are no record while the record's own length leads to
 * one, the pointer is broken (seen: a byte-swapped offset) and the length
 * wins. */
static size_t next_position(c3d_file *f, const cursor *c, const record *r, size_t end)
{
    size_t by_pointer = r->next_word + r->next;
    if (end == 0 || by_pointer == end || plausible_record(c, by_pointer)) {
        if (end != 0 && end > by_pointer)
            c3d__diag(f, C3D_DIAG_PARAM_RECORD, c->base + r->pos,
                      "record %.*s is longer than its next offset (%u) allows", (int)r->name_len,
                      r->name, (unsigned)r->next);
        return by_pointer;
    }
    if (plausible_record(c, end) || at_terminator(c, end)) {
        c3d__diag(f, C3D_DIAG_PARAM_RECORD, c->base + r->next_word,
                  "record %.*s: next offset %u leads to no record; continued after the record",
                  (int)r->name_len, r->name, (unsigned)r->next);
        return end;
    }
    return by_pointer;
}

#define MAX_RESYNCS 8

static c3d_status parse_records(c3d_file *f, const cursor *c, size_t declared_bytes)
{
    size_t pos = 4;
    bool past_declared = false;
    int resyncs = 0;
    record r;
    for (;;) {
        record_kind kind = read_record(f, c, pos, &r);
        if (kind == RECORD_END) break;
        if (kind == RECORD_JUNK) {
            size_t next = resyncs < MAX_RESYNCS ? resync(f, c, pos, declared_bytes) : 0;
            if (!next) {
                c3d__diag(f, C3D_DIAG_PARAM_RECORD, c->base + pos,
                          "bytes at this offset are not a parameter record; reading stopped");
                break;
            }
            c3d__diag(f, C3D_DIAG_PARAM_RECORD, c->base + pos,
                      "bytes at this offset are not a parameter record; %zu bytes skipped",
                      next - pos);
            resyncs++;
            pos = next;
            continue;
        }
        size_t end = 0;
        c3d_status st = r.id < 0 ? add_group(f, c, &r, &end) : add_param(f, c, &r, &end);
        if (st != C3D_OK) return st;
        if (end > f->param_span) f->param_span = end;
        if (end > declared_bytes && !past_declared) {
            past_declared = true;
            c3d__diag(f, C3D_DIAG_PARAM_BLOCKS, c->base + r.pos,
                      "parameter records continue past the declared %u block(s)",
                      (unsigned)(declared_bytes / C3D_BLOCK));
        }
        if (r.next == 0) break; /* spec: offset 0 marks the last record */
        pos = next_position(f, c, &r, end);
    }
    return C3D_OK;
}

static void attach_groups(c3d_file *f)
{
    c3d_param *p = f->params.items;
    const c3d_group *g = f->groups.items;
    const char *name_of_id[128] = {NULL}; /* the first group record with the id */
    bool reported[129] = {false};
    for (size_t j = f->groups.count; j-- > 0;)
        if (g[j].id > 0 && g[j].id < 128) name_of_id[g[j].id] = g[j].name;
    for (size_t i = 0; i < f->params.count; i++) {
        if (p[i].group_id > 0 && p[i].group_id < 128 && name_of_id[p[i].group_id])
            p[i].group_name = name_of_id[p[i].group_id];
        if (!p[i].group_name[0] && !reported[p[i].group_id]) {
            reported[p[i].group_id] = true;
            c3d__diag(
                f, C3D_DIAG_PARAM_ORPHAN, p[i].offset,
                "parameters of group id %d (first: %s) have no group record; kept without a group",
                p[i].group_id, p[i].name);
        }
    }
}

static int casecmp(const char *a, const char *b)
{
    for (;; a++, b++) {
        int ca = (unsigned char)*a, cb = (unsigned char)*b;
        if (ca >= 'a' && ca <= 'z') ca -= 32;
        if (cb >= 'a' && cb <= 'z') cb -= 32;
        if (ca != cb || !ca) return ca - cb;
    }
}

static int by_group_and_name(const void *x, const void *y)
{
    const c3d_param *a = *(const c3d_param *const *)x, *b = *(const c3d_param *const *)y;
    if (a->group_id != b->group_id) return a->group_id - b->group_id;
    int c = casecmp(a->name, b->name);
    return c ? c : (a->seq > b->seq) - (a->seq < b->seq);
}

/* Duplicates are kept and addressable (lookups find the first); say so.
 * Parameters are sorted by group and name so that this stays n log n. */
static void report_duplicates(c3d_file *f)
{
    const c3d_group *g = f->groups.items;
    const c3d_group *first_of_id[128] = {NULL};
    for (size_t i = 0; i < f->groups.count; i++) {
        const c3d_group *same = c3d_find_group(f, g[i].name); /* the first of the name */
        if (same && same != &g[i])
            c3d__diag(f, C3D_DIAG_DUPLICATE, g[i].offset,
                      "group %s appears again (ids %d and %d); both kept, lookups find the first",
                      g[i].name, same->id, g[i].id);
    }
    for (size_t i = 0; i < f->groups.count; i++) {
        if (g[i].id <= 0 || g[i].id >= 128) continue;
        const c3d_group *first = first_of_id[g[i].id];
        if (!first)
            first_of_id[g[i].id] = &g[i];
        else if (!c3d__strcaseeq(g[i].name, first->name))
            c3d__diag(f, C3D_DIAG_DUPLICATE, g[i].offset,
                      "group %s has the id %d of group %s; the id's parameters go with %s",
                      g[i].name, g[i].id, first->name, first->name);
    }
    size_t n = f->params.count;
    const c3d_param **order = c3d__calloc(&f->al, n ? n : 1, sizeof *order);
    if (!order) {
        f->diag_oom = true;
        return;
    }
    for (size_t i = 0; i < n; i++) order[i] = (const c3d_param *)f->params.items + i;
    qsort(order, n, sizeof *order, by_group_and_name);
    size_t repeats = 0;
    const c3d_param *first = NULL;
    for (size_t i = 1; i < n; i++)
        if (order[i]->group_id == order[i - 1]->group_id &&
            !casecmp(order[i]->name, order[i - 1]->name)) {
            if (!first || order[i]->seq < first->seq) first = order[i];
            repeats++;
        }
    c3d__free(&f->al, order);
    if (repeats)
        c3d__diag(
            f, C3D_DIAG_DUPLICATE, first->offset,
            "%zu parameter records repeat an earlier one (first: %s:%s); all kept, lookups find "
            "the first",
            repeats, first->group_name, first->name);
}

c3d_status c3d__parse_params(c3d_file *f, c3d_source *src, uint32_t block, c3d_error *err)
{
    uint64_t base = (uint64_t)(block - 1) * C3D_BLOCK;
    const uint8_t *head;
    if (block == 0)
        return c3d__fail(err, C3D_ERR_BAD_HEADER, "header names parameter block 0", 0, NULL);
    c3d_status vs = c3d__source_view(src, base, 4, &head);
    if (vs == C3D_ERR_TRUNCATED)
        return c3d__fail(err, vs, "parameter section lies beyond the end of the file", base, NULL);
    if (vs != C3D_OK) return c3d__fail(err, vs, "cannot read the parameter section", base, NULL);
    int proc = head[3];
    f->parameter_blocks = head[2];
    if (proc < C3D_PROC_INTEL || proc > C3D_PROC_MIPS)
        return c3d__fail(err, C3D_ERR_BAD_PROCESSOR,
                         "processor byte is not 84 (Intel), 85 (DEC) or 86 (MIPS)", base + 3, NULL);
    f->processor = (c3d_processor)proc;

    uint64_t avail = src->size - base;
    size_t len = (size_t)(avail < MAX_PARAM_BYTES ? avail : MAX_PARAM_BYTES);
    const uint8_t *view;
    c3d_status st = c3d__source_view(src, base, len, &view);
    if (st != C3D_OK) return c3d__fail(err, st, NULL, base, NULL);
    /* Parsed from a copy that the handle keeps: records are written back
     * from it byte for byte. */
    f->param_image = c3d__malloc(&f->al, len);
    if (!f->param_image) return c3d__fail(err, C3D_ERR_NOMEM, NULL, base, NULL);
    memcpy(f->param_image, view, len);
    f->param_image_len = len;
    cursor c = {f->param_image, len, base};
    st = parse_records(f, &c, (size_t)f->parameter_blocks * C3D_BLOCK);
    if (st != C3D_OK) return c3d__fail(err, st, NULL, base, NULL);
    attach_groups(f);
    st = c3d__params_reindex(f);
    if (st != C3D_OK) return c3d__fail(err, st, NULL, base, NULL);
    report_duplicates(f);
    return C3D_OK;
}

/* ---- public accessors ---------------------------------------------------- */

int c3d__strcaseeq(const char *a, const char *b)
{
    for (;; a++, b++) {
        int ca = (unsigned char)*a, cb = (unsigned char)*b;
        if (ca >= 'a' && ca <= 'z') ca -= 32;
        if (cb >= 'a' && cb <= 'z') cb -= 32;
        if (ca != cb) return 0;
        if (!ca) return 1;
    }
}

uint64_t c3d__hash_nocase(const char *s)
{
    uint64_t h = 1469598103934665603u;
    for (; *s; s++) {
        unsigned c = (unsigned char)*s;
        if (c >= 'a' && c <= 'z') c -= 32;
        h = (h ^ c) * 1099511628211u;
    }
    return h;
}

size_t c3d_group_count(const c3d_file *f)
{
    return f ? f->groups.count : 0;
}
size_t c3d_param_count(const c3d_file *f)
{
    return f ? f->params.count : 0;
}

const c3d_group *c3d_group_at(const c3d_file *f, size_t i)
{
    return f && i < f->groups.count ? (const c3d_group *)f->groups.items + i : NULL;
}
const c3d_param *c3d_param_at(const c3d_file *f, size_t i)
{
    return f && i < f->params.count ? (const c3d_param *)f->params.items + i : NULL;
}

size_t c3d_record_count(const c3d_file *f)
{
    return f ? f->groups.count + f->params.count : 0;
}

/* Both lists are kept in file order (seq ascending): merge them. */
c3d_status c3d_record_at(const c3d_file *f, size_t index, const c3d_group **group,
                         const c3d_param **param)
{
    if (!f || !group || !param) return C3D_ERR_INVALID_ARG;
    if (index >= c3d_record_count(f)) return C3D_ERR_RANGE;
    const c3d_group *g = f->groups.items;
    const c3d_param *p = f->params.items;
    size_t gi = 0, pi = 0;
    for (size_t k = 0;; k++) {
        bool take_group = pi == f->params.count || (gi < f->groups.count && g[gi].seq < p[pi].seq);
        if (k == index) {
            *group = take_group ? &g[gi] : NULL;
            *param = take_group ? NULL : &p[pi];
            return C3D_OK;
        }
        if (take_group)
            gi++;
        else
            pi++;
    }
}

/* ---- lookup tables ---------------------------------------------------------- */

/* Lookups by name are hashed: a file holds up to about 10 000 records in
 * its 255 parameter blocks, and passes over the list per lookup made
 * pairing or the kind lists quadratic in that count. */

static uint64_t hash_more(uint64_t h, const char *s)
{
    for (; *s; s++) {
        unsigned c = (unsigned char)*s;
        if (c >= 'a' && c <= 'z') c -= 32;
        h = (h ^ c) * 1099511628211u;
    }
    return h;
}

static uint64_t param_key(const char *group, const char *name)
{
    uint64_t h = hash_more(1469598103934665603u, group);
    return hash_more((h ^ 0x100u) * 1099511628211u, name); /* a byte no name holds */
}

static uint64_t group_key(const char *name)
{
    return hash_more(1469598103934665603u, name);
}

static void index_free(c3d_file *f, c3d_name_index *ix)
{
    c3d__free(&f->al, ix->slots);
    memset(ix, 0, sizeof *ix);
}

/* Slot i + 1 into the first free slot from the key's: equal names are
 * met along a probe path in the order they were put, so the first record
 * of a name (the one lookups find) is put first. */
static void index_put(c3d_name_index *ix, uint64_t key, size_t i)
{
    size_t s = (size_t)key & ix->mask;
    while (ix->slots[s]) s = (s + 1) & ix->mask;
    ix->slots[s] = (uint32_t)(i + 1);
    ix->count = i + 1;
}

/* An empty table for n records at most half full: the one there is when
 * it is large enough (no allocation: removals and undo cannot fail here),
 * else a new one; out of memory leaves the old table as it was. */
static c3d_status index_fit(c3d_file *f, c3d_name_index *ix, size_t n)
{
    size_t cap = 16;
    if (n >= UINT32_MAX / 4) return C3D_ERR_TOO_LARGE;
    if (ix->slots && 2 * n + 2 <= ix->mask + 1) {
        memset(ix->slots, 0, (ix->mask + 1) * sizeof *ix->slots);
        ix->count = 0;
        return C3D_OK;
    }
    while (cap < 2 * n + 2) cap *= 2;
    uint32_t *slots = c3d__calloc(&f->al, cap, sizeof *slots);
    if (!slots) return C3D_ERR_NOMEM;
    index_free(f, ix);
    ix->slots = slots;
    ix->mask = cap - 1;
    return C3D_OK;
}

static c3d_status params_index_build(c3d_file *f)
{
    const c3d_param *p = f->params.items;
    c3d_status st = index_fit(f, &f->param_index, f->params.count);
    if (st != C3D_OK) return st;
    for (size_t i = 0; i < f->params.count; i++)
        index_put(&f->param_index, param_key(p[i].group_name, p[i].name), i);
    f->param_index.count = f->params.count;
    return C3D_OK;
}

static c3d_status groups_index_build(c3d_file *f)
{
    const c3d_group *g = f->groups.items;
    c3d_status st = index_fit(f, &f->group_index, f->groups.count);
    if (st != C3D_OK) return st;
    for (size_t i = 0; i < f->groups.count; i++)
        index_put(&f->group_index, group_key(g[i].name), i);
    f->group_index.count = f->groups.count;
    return C3D_OK;
}

c3d_status c3d__params_reindex(c3d_file *f)
{
    c3d_status st = params_index_build(f);
    c3d_status sg = groups_index_build(f);
    return st != C3D_OK ? st : sg;
}

/* Whether a table made for count - 1 records takes one more. */
static bool index_takes_one(const c3d_name_index *ix, size_t count)
{
    return ix->slots && ix->count + 1 == count && 2 * count + 2 <= ix->mask + 1;
}

c3d_status c3d__params_pushed(c3d_file *f)
{
    const c3d_param *p = (const c3d_param *)f->params.items + (f->params.count - 1);
    if (!index_takes_one(&f->param_index, f->params.count)) return params_index_build(f);
    index_put(&f->param_index, param_key(p->group_name, p->name), f->params.count - 1);
    return C3D_OK;
}

c3d_status c3d__groups_pushed(c3d_file *f)
{
    const c3d_group *g = (const c3d_group *)f->groups.items + (f->groups.count - 1);
    if (!index_takes_one(&f->group_index, f->groups.count)) return groups_index_build(f);
    index_put(&f->group_index, group_key(g->name), f->groups.count - 1);
    return C3D_OK;
}

static bool index_usable(const c3d_name_index *ix, size_t count)
{
    return ix->slots && ix->count == count;
}

const c3d_group *c3d_find_group(const c3d_file *f, const char *name)
{
    if (!f || !name) return NULL;
    const c3d_group *g = f->groups.items;
    const c3d_name_index *ix = &f->group_index;
    if (index_usable(ix, f->groups.count)) {
        for (size_t s = (size_t)group_key(name) & ix->mask; ix->slots[s]; s = (s + 1) & ix->mask)
            if (c3d__strcaseeq(g[ix->slots[s] - 1].name, name)) return &g[ix->slots[s] - 1];
        return NULL;
    }
    for (size_t i = 0; i < f->groups.count; i++)
        if (c3d__strcaseeq(g[i].name, name)) return &g[i];
    return NULL;
}

const char *c3d__param_string_or_empty(const c3d_param *p, size_t i)
{
    const char *s = p ? c3d_param_string(p, i) : NULL;
    return s ? s : "";
}

const c3d_param *c3d__param_probed(const c3d_file *f, const char *group, const char *name,
                                   size_t *probes)
{
    const c3d_param *p = f->params.items;
    const c3d_name_index *ix = &f->param_index;
    size_t n = 0;
    const c3d_param *found = NULL;
    if (index_usable(ix, f->params.count)) {
        for (size_t s = (size_t)param_key(group, name) & ix->mask; ix->slots[s];
             s = (s + 1) & ix->mask) {
            const c3d_param *q = &p[ix->slots[s] - 1];
            n++;
            if (c3d__strcaseeq(q->name, name) && c3d__strcaseeq(q->group_name, group)) {
                found = q;
                break;
            }
        }
    } else {
        for (size_t i = 0; i < f->params.count && !found; i++, n++)
            if (c3d__strcaseeq(p[i].name, name) && c3d__strcaseeq(p[i].group_name, group))
                found = &p[i];
    }
    if (probes) *probes = n;
    return found;
}

const c3d_param *c3d__param(const c3d_file *f, const char *group, const char *name)
{
    return c3d__param_probed(f, group, name, NULL);
}

void c3d__continuation_name(char *buf, size_t cap, const char *name, size_t k)
{
    if (k == 1)
        snprintf(buf, cap, "%s", name);
    else
        snprintf(buf, cap, "%s%zu", name, k);
}

const c3d_param *c3d__continuation(const c3d_file *f, const char *group, const char *name, size_t k)
{
    char buf[160];
    if (k < 1 || k > C3D_MAX_CONTINUATIONS) return NULL;
    c3d__continuation_name(buf, sizeof buf, name, k);
    return c3d__param(f, group, buf);
}

c3d_param *c3d__param_mut(c3d_file *f, const char *group, const char *name)
{
    return (c3d_param *)(uintptr_t)c3d__param(f, group, name);
}

c3d_group *c3d__group_mut(c3d_file *f, const char *name)
{
    return (c3d_group *)(uintptr_t)c3d_find_group(f, name);
}

const c3d_param *c3d_find_param(const c3d_file *f, const char *name)
{
    if (!f || !name) return NULL;
    const char *colon = strchr(name, ':');
    if (!colon || (size_t)(colon - name) >= 128) return NULL;
    char group[128];
    memcpy(group, name, (size_t)(colon - name));
    group[colon - name] = '\0';
    return c3d__param(f, group, colon + 1);
}

const char *c3d_group_name(const c3d_group *g)
{
    return g ? g->name : NULL;
}
const char *c3d_group_description(const c3d_group *g)
{
    return g ? g->description : NULL;
}
int c3d_group_id(const c3d_group *g)
{
    return g ? g->id : 0;
}
int c3d_group_locked(const c3d_group *g)
{
    return g ? g->locked : 0;
}
uint64_t c3d_group_offset(const c3d_group *g)
{
    return g ? g->offset : 0;
}

const char *c3d_param_name(const c3d_param *p)
{
    return p ? p->name : NULL;
}
const char *c3d_param_group_name(const c3d_param *p)
{
    return p ? p->group_name : NULL;
}
const char *c3d_param_description(const c3d_param *p)
{
    return p ? p->description : NULL;
}
int c3d_param_group_id(const c3d_param *p)
{
    return p ? p->group_id : 0;
}
int c3d_param_locked(const c3d_param *p)
{
    return p ? p->locked : 0;
}
uint64_t c3d_param_offset(const c3d_param *p)
{
    return p ? p->offset : 0;
}
c3d_type c3d_param_type(const c3d_param *p)
{
    return p ? p->type : C3D_TYPE_CHAR;
}
int c3d_param_ndims(const c3d_param *p)
{
    return p ? p->ndims : 0;
}
int c3d_param_dim(const c3d_param *p, int i)
{
    return p && i >= 0 && i < p->ndims ? p->dims[i] : 0;
}
size_t c3d_param_data_size(const c3d_param *p)
{
    return p ? p->data_size : 0;
}
size_t c3d_param_elements(const c3d_param *p)
{
    return p ? p->elements : 0;
}
const void *c3d_param_data(const c3d_param *p)
{
    return p ? p->data : NULL;
}

const char *c3d_param_string(const c3d_param *p, size_t i)
{
    if (!p || p->type != C3D_TYPE_CHAR || i >= p->elements) return NULL;
    return p->strings[i];
}

/* Element i as double; int16 read signed or unsigned as asked. */
static c3d_status element(const c3d_param *p, size_t i, bool unsigned16, double *out)
{
    if (!p || !out) return C3D_ERR_INVALID_ARG;
    if (p->type == C3D_TYPE_CHAR) return C3D_ERR_TYPE;
    if (i >= p->elements) return C3D_ERR_RANGE;
    switch (p->type) {
    case C3D_TYPE_BYTE: *out = ((const uint8_t *)p->data)[i]; break;
    case C3D_TYPE_INT16: {
        int16_t v = ((const int16_t *)p->data)[i];
        *out = unsigned16 ? (double)(uint16_t)v : (double)v;
        break;
    }
    default: *out = ((const float *)p->data)[i]; break;
    }
    return C3D_OK;
}

c3d_status c3d_param_double(const c3d_param *p, size_t i, double *out)
{
    return element(p, i, false, out);
}

c3d_status c3d_param_int(const c3d_param *p, size_t i, int32_t *out)
{
    double v;
    c3d_status st = element(p, i, false, &v);
    if (st != C3D_OK) return st;
    if (!out) return C3D_ERR_INVALID_ARG;
    if (!(v >= -2147483648.0 && v <= 2147483647.0)) return C3D_ERR_RANGE;
    *out = (int32_t)lround(v);
    return C3D_OK;
}

c3d_status c3d_param_uint(const c3d_param *p, size_t i, uint32_t *out)
{
    double v;
    c3d_status st = element(p, i, true, &v);
    if (st != C3D_OK) return st;
    if (!out) return C3D_ERR_INVALID_ARG;
    if (!(v >= 0.0 && v <= 4294967295.0)) return C3D_ERR_RANGE;
    *out = (uint32_t)llround(v);
    return C3D_OK;
}

c3d_status c3d_param_doubles(const c3d_param *p, double *out, size_t n)
{
    if (!p || (!out && n)) return C3D_ERR_INVALID_ARG;
    if (p->type == C3D_TYPE_CHAR) return C3D_ERR_TYPE;
    size_t m = n < p->elements ? n : p->elements;
    for (size_t i = 0; i < m; i++) element(p, i, false, &out[i]);
    return C3D_OK;
}
