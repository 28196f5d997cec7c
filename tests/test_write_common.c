/*
 * Support for the writer tests: see test_write_common.h.
 */
#include "test_write_common.h"

#include <dirent.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ------------------------------------------------------------------------ */
/* Files and folders                                                        */
/* ------------------------------------------------------------------------ */

uint8_t *wt_read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) return NULL;
    size_t cap = 1 << 16, n = 0;
    uint8_t *buf = malloc(cap);
    while (buf != NULL) {
        if (n == cap) {
            uint8_t *bigger = realloc(buf, cap * 2);
            if (bigger == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        if (got == 0) break;
        n += got;
    }
    fclose(fp);
    *size = n;
    return buf;
}

int wt_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

char *wt_make_temp_dir(void)
{
    const char *base = getenv("TMPDIR");
    if (base == NULL || base[0] == '\0') base = "/tmp";
    size_t n = strlen(base) + 32;
    char *tmpl = malloc(n);
    if (tmpl == NULL) return NULL;
    snprintf(tmpl, n, "%s/c3d-wtest-XXXXXX", base);
    if (mkdtemp(tmpl) == NULL) {
        free(tmpl);
        return NULL;
    }
    return tmpl;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

size_t wt_list_dir(const char *dir, char *buf, size_t cap)
{
    char *names[256];
    size_t n = 0;
    if (cap) buf[0] = '\0';
    DIR *d = opendir(dir);
    if (d == NULL) return 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        if (n < 256) {
            size_t len = strlen(e->d_name) + 1;
            names[n] = malloc(len);
            if (names[n] == NULL) break;
            memcpy(names[n], e->d_name, len);
        }
        n++;
    }
    closedir(d);
    size_t kept = n < 256 ? n : 256;
    qsort(names, kept, sizeof names[0], cmp_str);
    size_t used = 0;
    for (size_t i = 0; i < kept; i++) {
        size_t len = strlen(names[i]);
        if (used + len + 2 < cap) {
            if (used) buf[used++] = '\n';
            memcpy(buf + used, names[i], len);
            used += len;
            buf[used] = '\0';
        }
        free(names[i]);
    }
    return n;
}

void wt_remove_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (d != NULL) {
        struct dirent *e;
        while ((e = readdir(d)) != NULL) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            char path[4096];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
        closedir(d);
    }
    rmdir(dir);
}

int wt_have_samples(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

void wt_sample_path(char *buf, size_t cap, const char *rel)
{
    snprintf(buf, cap, "%s/%s", samples_dir(), rel);
}

static int ends_c3d(const char *name)
{
    size_t n = strlen(name);
    if (n < 4) return 0;
    const char *e = name + n - 4;
    return e[0] == '.' && (e[1] == 'c' || e[1] == 'C') && e[2] == '3' &&
           (e[3] == 'd' || e[3] == 'D');
}

typedef struct name_list {
    char **items;
    size_t n, cap;
} name_list;

static void list_push(name_list *l, const char *s)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? l->cap * 2 : 64;
        char **items = realloc(l->items, cap * sizeof *items);
        if (items == NULL) return;
        l->items = items;
        l->cap = cap;
    }
    size_t len = strlen(s) + 1;
    char *copy = malloc(len);
    if (copy == NULL) return;
    memcpy(copy, s, len);
    l->items[l->n++] = copy;
}

static void walk(name_list *l, const char *root, const char *rel, int depth)
{
    char path[4096];
    if (rel[0])
        snprintf(path, sizeof path, "%s/%s", root, rel);
    else
        snprintf(path, sizeof path, "%s", root);
    DIR *d = opendir(path);
    if (d == NULL) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char sub[4096], full[8192];
        if (rel[0])
            snprintf(sub, sizeof sub, "%s/%s", rel, e->d_name);
        else
            snprintf(sub, sizeof sub, "%s", e->d_name);
        snprintf(full, sizeof full, "%s/%s", root, sub);
        struct stat st;
        if (stat(full, &st) != 0) continue;
        if (S_ISDIR(st.st_mode) && depth < 4)
            walk(l, root, sub, depth + 1);
        else if (S_ISREG(st.st_mode) && ends_c3d(e->d_name))
            list_push(l, sub);
    }
    closedir(d);
}

size_t wt_list_samples(char ***out)
{
    name_list l = {NULL, 0, 0};
    walk(&l, samples_dir(), "", 0);
    if (l.n) qsort(l.items, l.n, sizeof l.items[0], cmp_str);
    *out = l.items;
    return l.n;
}

void wt_free_list(char **list, size_t n)
{
    for (size_t i = 0; i < n; i++) free(list[i]);
    free(list);
}

/* ------------------------------------------------------------------------ */
/* Independent decoding (spec sections 1-3)                                 */
/* ------------------------------------------------------------------------ */

uint16_t wt_u16(const uint8_t *p, int proc)
{
    if (proc == C3DGEN_MIPS) return (uint16_t)((p[0] << 8) | p[1]);
    return (uint16_t)(p[0] | (p[1] << 8));
}

int16_t wt_i16(const uint8_t *p, int proc)
{
    uint16_t u = wt_u16(p, proc);
    return u >= 0x8000u ? (int16_t)(-(int32_t)(0x10000u - u)) : (int16_t)u;
}

float wt_f32(const uint8_t *p, int proc)
{
    uint32_t u;
    float f;
    if (proc == C3DGEN_MIPS) {
        u = ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | p[3];
    } else if (proc == C3DGEN_DEC) {
        /* spec 3: reorder b2 b3 b0 b1 as IEEE little-endian, divide by 4;
         * exponent 0 is zero */
        u = (uint32_t)p[2] | ((uint32_t)p[3] << 8) | ((uint32_t)p[0] << 16) |
            ((uint32_t)p[1] << 24);
        if (((u >> 23) & 0xFFu) == 0) return 0.0f;
        memcpy(&f, &u, sizeof f);
        return (float)((double)f / 4.0);
    } else {
        u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
            ((uint32_t)p[3] << 24);
    }
    memcpy(&f, &u, sizeof f);
    return f;
}

uint16_t wt_hword(const uint8_t *file, int word, int proc)
{
    return wt_u16(file + 2 * (word - 1), proc);
}

float wt_hfloat(const uint8_t *file, int word, int proc)
{
    return wt_f32(file + 2 * (word - 1), proc);
}

static int name_eq(const char *a, const char *b)
{
    for (;; a++, b++) {
        char x = *a, y = *b;
        if (x >= 'a' && x <= 'z') x = (char)(x - 32);
        if (y >= 'a' && y <= 'z') y = (char)(y - 32);
        if (x != y) return 0;
        if (x == '\0') return 1;
    }
}

int wt_parse(const uint8_t *f, size_t size, wt_params *out)
{
    memset(out, 0, sizeof *out);
    out->exact = 1;
    if (size < 512 || f[0] == 0) {
        snprintf(out->error, sizeof out->error, "no header or parameter block 0");
        return -1;
    }
    out->start = (size_t)(f[0] - 1) * 512;
    if (out->start + 4 > size) {
        snprintf(out->error, sizeof out->error, "parameter block beyond the file");
        return -1;
    }
    out->blocks = f[out->start + 2];
    out->proc = f[out->start + 3];
    int proc = out->proc;
    size_t cap = 0, pos = out->start + 4;
    for (;;) {
        if (out->count > 100000 || pos + 4 > size) {
            snprintf(out->error, sizeof out->error, "record at %zu beyond the file", pos);
            return -1;
        }
        int nlen = (int8_t)f[pos], id = (int8_t)f[pos + 1];
        int n = nlen < 0 ? -nlen : nlen;
        if (out->count > 0 && (nlen == 0 || id == 0)) {
            /* a zero byte instead of a last next offset of 0: the walk
             * ends (as readers do), but the chain was not exact */
            snprintf(out->error, sizeof out->error,
                     "record at %zu: name length %d id %d instead of a last next offset 0", pos,
                     nlen, id);
            out->exact = 0;
            out->end = pos;
            break;
        }
        if (n == 0 || n > 127 || id == 0) {
            snprintf(out->error, sizeof out->error, "record at %zu: name length %d id %d", pos,
                     nlen, id);
            return -1;
        }
        if (out->count == cap) {
            cap = cap ? cap * 2 : 64;
            wt_rec *r = realloc(out->rec, cap * sizeof *r);
            if (r == NULL) return -1;
            out->rec = r;
        }
        wt_rec *r = &out->rec[out->count];
        memset(r, 0, sizeof *r);
        r->offset = pos;
        r->is_group = id < 0;
        r->id = id < 0 ? -id : id;
        r->locked = nlen < 0;
        if (pos + 2 + (size_t)n + 3 > size) {
            snprintf(out->error, sizeof out->error, "record at %zu truncated", pos);
            return -1;
        }
        memcpy(r->name, f + pos + 2, (size_t)n);
        r->name[n] = '\0';
        r->next_word = pos + 2 + (size_t)n;
        r->next = wt_u16(f + r->next_word, proc);
        size_t q = r->next_word + 2;
        if (!r->is_group) {
            if (q + 2 > size) {
                snprintf(out->error, sizeof out->error, "parameter %s truncated", r->name);
                return -1;
            }
            r->type = (int8_t)f[q];
            r->ndims = f[q + 1];
            if (r->ndims > 7 || !(r->type == -1 || r->type == 1 || r->type == 2 || r->type == 4)) {
                snprintf(out->error, sizeof out->error, "parameter %s: type %d dims %d", r->name,
                         r->type, r->ndims);
                return -1;
            }
            q += 2;
            if (q + (size_t)r->ndims > size) {
                snprintf(out->error, sizeof out->error, "parameter %s truncated", r->name);
                return -1;
            }
            size_t t = (size_t)(r->type < 0 ? -r->type : r->type);
            for (int i = 0; i < r->ndims; i++) {
                r->dims[i] = f[q + (size_t)i];
                t *= (size_t)r->dims[i];
            }
            q += (size_t)r->ndims;
            r->data = q;
            r->data_size = t;
            q += t;
        }
        if (q + 1 > size) {
            snprintf(out->error, sizeof out->error, "record %s truncated", r->name);
            return -1;
        }
        size_t m = f[q];
        if (q + 1 + m > size) {
            snprintf(out->error, sizeof out->error, "record %s description truncated", r->name);
            return -1;
        }
        memcpy(r->desc, f + q + 1, m);
        r->desc[m] = '\0';
        r->length = q + 1 + m - pos;
        out->count++;
        if (r->next == 0) {
            out->end = pos + r->length;
            break;
        }
        if (r->next_word + r->next != pos + r->length) {
            if (out->exact)
                snprintf(out->error, sizeof out->error,
                         "record %s at %zu: next offset %u lands at %zu, record ends at %zu",
                         r->name, pos, (unsigned)r->next, r->next_word + r->next, pos + r->length);
            out->exact = 0;
        }
        pos = r->next_word + r->next;
    }
    /* owning group names */
    for (size_t i = 0; i < out->count; i++) {
        wt_rec *r = &out->rec[i];
        if (r->is_group) continue;
        for (size_t k = 0; k < out->count; k++)
            if (out->rec[k].is_group && out->rec[k].id == r->id) {
                memcpy(r->group, out->rec[k].name, sizeof r->group);
                break;
            }
    }
    return 0;
}

void wt_params_free(wt_params *p)
{
    free(p->rec);
    p->rec = NULL;
    p->count = 0;
}

const wt_rec *wt_find(const wt_params *p, const char *group, const char *name)
{
    for (size_t i = 0; i < p->count; i++)
        if (!p->rec[i].is_group && name_eq(p->rec[i].group, group) && name_eq(p->rec[i].name, name))
            return &p->rec[i];
    return NULL;
}

double wt_num(const uint8_t *file, const wt_params *p, const wt_rec *r, size_t i)
{
    const uint8_t *d = file + r->data;
    switch (r->type) {
    case 1: return d[i];
    case 2: return wt_i16(d + 2 * i, p->proc);
    case 4: return wt_f32(d + 4 * i, p->proc);
    default: return NAN;
    }
}

unsigned wt_unum(const uint8_t *file, const wt_params *p, const wt_rec *r, size_t i)
{
    if (r->type == 2) return wt_u16(file + r->data + 2 * i, p->proc);
    return (unsigned)wt_num(file, p, r, i);
}

const char *wt_str(const uint8_t *file, const wt_rec *r, size_t i, char *buf, size_t cap)
{
    size_t len = r->ndims >= 1 ? (size_t)r->dims[0] : 1;
    size_t off = i * len;
    buf[0] = '\0';
    if (r->type != -1 || off + len > r->data_size || len + 1 > cap) return buf;
    memcpy(buf, file + r->data + off, len);
    buf[len] = '\0';
    while (len > 0 && (buf[len - 1] == ' ' || buf[len - 1] == '\0')) buf[--len] = '\0';
    return buf;
}

/* ------------------------------------------------------------------------ */
/* Layout rules (spec section 10)                                           */
/* ------------------------------------------------------------------------ */

#define LCHECK(cond, ...)                                                                          \
    do {                                                                                           \
        t->checks++;                                                                               \
        if (!(cond)) {                                                                             \
            ok = 0;                                                                                \
            test_failf(t, file, line, "%s: ", what);                                               \
            fprintf(stderr, "    ");                                                               \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
        }                                                                                          \
    } while (0)

static const wt_rec *scalar(const wt_params *p, const char *g, const char *n)
{
    const wt_rec *r = wt_find(p, g, n);
    if (r == NULL || r->type == -1 || r->data_size < (size_t)(r->type)) return NULL;
    return r;
}

int wt_check_layout(test_ctx *t, const char *file, int line, const uint8_t *b, size_t size,
                    const char *what, wt_layout *out, const uint8_t *orig, size_t orig_size)
{
    int ok = 1;
    wt_layout lay;
    memset(&lay, 0, sizeof lay);
    LCHECK(size >= 1024, "file of %zu bytes", size);
    if (size < 1024) {
        if (out) *out = lay;
        return 0;
    }
    LCHECK(size % 512 == 0, "file size %zu is not a multiple of 512", size);
    LCHECK(b[1] == 0x50, "header byte 1 is 0x%02x, not 0x50", b[1]);
    wt_params p;
    int pr = wt_parse(b, size, &p);
    LCHECK(pr == 0 && p.exact, "parameter chain: %s", p.error);
    if (pr != 0) {
        wt_params_free(&p);
        if (out) *out = lay;
        return 0;
    }
    int proc = p.proc;
    lay.proc = proc;
    lay.param_block = b[0];
    lay.param_blocks = p.blocks;
    LCHECK(proc >= 84 && proc <= 86, "processor byte %d", proc);
    size_t need = (p.end - p.start + 511) / 512;
    LCHECK((size_t)p.blocks == need, "parameter block count %d, records need %zu", p.blocks, need);
    size_t sec_end = p.start + (size_t)p.blocks * 512;
    int pad_ok = 1;
    for (size_t i = p.end; i < sec_end && i < size; i++)
        if (b[i] != 0) pad_ok = 0;
    LCHECK(pad_ok, "parameter section padding after the last record is not all 0x00");

    const wt_rec *used = scalar(&p, "POINT", "USED"), *sc = scalar(&p, "POINT", "SCALE"),
                 *ds = scalar(&p, "POINT", "DATA_START"), *rate = scalar(&p, "POINT", "RATE"),
                 *fr = scalar(&p, "POINT", "FRAMES"), *aused = scalar(&p, "ANALOG", "USED");
    LCHECK(used && used->type == 2, "POINT:USED missing or not int16");
    LCHECK(sc && sc->type == 4, "POINT:SCALE missing or not float");
    LCHECK(ds && ds->type == 2, "POINT:DATA_START missing or not int16");
    LCHECK(rate && rate->type == 4, "POINT:RATE missing or not float");
    LCHECK(fr != NULL, "POINT:FRAMES missing");
    LCHECK(aused && aused->type == 2, "ANALOG:USED missing or not int16");
    if (!(used && sc && ds && rate && fr && aused)) {
        wt_params_free(&p);
        if (out) *out = lay;
        return 0;
    }
    lay.points = wt_unum(b, &p, used, 0);
    lay.scale = (float)wt_num(b, &p, sc, 0);
    lay.data_start = wt_unum(b, &p, ds, 0);
    lay.rate = wt_num(b, &p, rate, 0);
    lay.analog = wt_unum(b, &p, aused, 0);
    /* spec 6.2 / 10.5: FRAMES uint16 below 65535, float from 65535 on */
    if (fr->type == 2) {
        lay.frames = wt_unum(b, &p, fr, 0);
        LCHECK(lay.frames < 65535, "POINT:FRAMES int16 holding %u", (unsigned)lay.frames);
    } else {
        double v = wt_num(b, &p, fr, 0);
        LCHECK(fr->type == 4 && v >= 65535 && v == floor(v),
               "POINT:FRAMES of type %d holds %g (float only from 65535 frames)", fr->type, v);
        lay.frames = v >= 0 && v < 4294967296.0 ? (uint32_t)v : 0;
        const wt_rec *lf = scalar(&p, "POINT", "LONG_FRAMES");
        if (lf)
            LCHECK(wt_num(b, &p, lf, 0) == v, "POINT:LONG_FRAMES %g vs FRAMES %g",
                   wt_num(b, &p, lf, 0), v);
    }
    lay.samples_per_frame = wt_hword(b, 10, proc);
    if (lay.analog > 0) {
        const wt_rec *ar = scalar(&p, "ANALOG", "RATE");
        LCHECK(ar && ar->type == 4, "ANALOG:RATE missing or not float");
        if (ar) {
            double arate = wt_num(b, &p, ar, 0);
            double want = lay.rate * lay.samples_per_frame;
            LCHECK(fabs(arate - want) <= 1e-6 * fabs(want) + 1e-9,
                   "ANALOG:RATE %g != POINT:RATE %g x header word 10 (%u)", arate, lay.rate,
                   lay.samples_per_frame);
        }
    }
    /* header copies (spec 10.1, 10.2) */
    LCHECK(wt_hword(b, 2, proc) == lay.points, "header word 2 = %u, POINT:USED = %u",
           wt_hword(b, 2, proc), lay.points);
    unsigned long words = (unsigned long)lay.analog * lay.samples_per_frame;
    LCHECK(wt_hword(b, 3, proc) == (words > 65535 ? 65535 : words),
           "header word 3 = %u, ANALOG:USED %u x samples %u", wt_hword(b, 3, proc), lay.analog,
           lay.samples_per_frame);
    LCHECK(wt_hfloat(b, 7, proc) == lay.scale, "header words 7-8 = %.9g, POINT:SCALE = %.9g",
           (double)wt_hfloat(b, 7, proc), (double)lay.scale);
    LCHECK(wt_hword(b, 9, proc) == lay.data_start, "header word 9 = %u, DATA_START = %u",
           wt_hword(b, 9, proc), lay.data_start);
    LCHECK((double)wt_hfloat(b, 11, proc) == lay.rate,
           "header words 11-12 = %.9g, POINT:RATE = %.9g", (double)wt_hfloat(b, 11, proc),
           lay.rate);
    LCHECK(lay.scale != 0.0f, "POINT:SCALE is 0");
    lay.storage = lay.scale > 0 ? 1 : 2;
    lay.first_frame = wt_hword(b, 4, proc);
    lay.last_frame = wt_hword(b, 5, proc);
    /* spec 10.3: data after the parameters, on a block boundary */
    LCHECK(lay.data_start >= lay.param_block + (unsigned)p.blocks,
           "DATA_START %u inside the parameter section (block %u + %d blocks)", lay.data_start,
           lay.param_block, p.blocks);
    lay.frame_bytes = (4 * (size_t)lay.points + (size_t)lay.analog * lay.samples_per_frame) *
                      (lay.storage == 2 ? 4u : 2u);
    uint64_t data_end = (uint64_t)(lay.data_start ? lay.data_start - 1 : 0) * 512 +
                        (uint64_t)lay.frames * lay.frame_bytes;
    uint64_t want_size = (data_end + 511) / 512 * 512;
    /* bytes kept from the original after the last frame (same offsets, the
     * data where they were) may make the file longer than the layout needs */
    int kept_tail = orig != NULL && size > want_size && size <= orig_size && data_end <= size &&
                    memcmp(b + data_end, orig + data_end, size - data_end) == 0;
    LCHECK(size == want_size || kept_tail,
           "file is %zu bytes; DATA_START %u + %u frames x %zu bytes gives %llu", size,
           lay.data_start, (unsigned)lay.frames, lay.frame_bytes, (unsigned long long)want_size);
    if (size == want_size) {
        int tail_ok = 1, kept = orig != NULL && orig_size >= size;
        for (uint64_t i = data_end; i < size; i++) {
            if (b[i] != 0) tail_ok = 0;
            if (kept && b[i] != orig[i]) kept = 0;
        }
        LCHECK(tail_ok || kept,
               "padding after the last frame is neither 0x00 nor the original's bytes");
    }
    wt_params_free(&p);
    lay.ok = ok;
    if (out) *out = lay;
    return ok;
}

static int skipped(const wt_rec *r, const char *const *skip)
{
    for (size_t i = 0; skip && skip[i]; i++) {
        const char *colon = strchr(skip[i], ':');
        if (colon == NULL) {
            if (r->is_group && name_eq(r->name, skip[i])) return 1;
            continue;
        }
        if (r->is_group) continue;
        char g[128];
        size_t gl = (size_t)(colon - skip[i]);
        if (gl >= sizeof g) continue;
        memcpy(g, skip[i], gl);
        g[gl] = '\0';
        if (name_eq(r->group, g) && (!strcmp(colon + 1, "*") || name_eq(r->name, colon + 1)))
            return 1;
    }
    return 0;
}

size_t wt_same_records(test_ctx *t, const char *file, int line, const uint8_t *a, size_t na,
                       const uint8_t *b, size_t nb, const char *const *skip, const char *what)
{
    wt_params pa, pb;
    int ra = wt_parse(a, na, &pa), rb = wt_parse(b, nb, &pb);
    size_t compared = 0;
    t->checks++;
    if (ra != 0 || rb != 0) {
        test_failf(t, file, line, "%s: cannot walk parameters (%s / %s)", what, pa.error, pb.error);
        wt_params_free(&pa);
        wt_params_free(&pb);
        return 0;
    }
    char *taken = calloc(pb.count + 1, 1);
    for (size_t i = 0; i < pa.count && taken; i++) {
        const wt_rec *r = &pa.rec[i];
        if (skipped(r, skip)) continue;
        const wt_rec *m = NULL;
        for (size_t k = 0; k < pb.count; k++) {
            const wt_rec *c = &pb.rec[k];
            if (!taken[k] && c->is_group == r->is_group && name_eq(c->name, r->name) &&
                (r->is_group || name_eq(c->group, r->group))) {
                m = c;
                taken[k] = 1;
                break;
            }
        }
        t->checks++;
        if (m == NULL) {
            test_failf(t, file, line, "%s: record %s%s%s missing after the save", what, r->group,
                       r->is_group ? "" : ":", r->name);
            continue;
        }
        size_t head = r->next_word - r->offset; /* bytes before the next word */
        int same =
            m->length == r->length && memcmp(a + r->offset, b + m->offset, head) == 0 &&
            memcmp(a + r->offset + head + 2, b + m->offset + head + 2, r->length - head - 2) == 0;
        if (!same)
            test_failf(t, file, line, "%s: record %s%s%s changed (%zu -> %zu bytes)", what,
                       r->group, r->is_group ? "" : ":", r->name, r->length, m->length);
        compared++;
    }
    free(taken);
    wt_params_free(&pa);
    wt_params_free(&pb);
    return compared;
}

/* ------------------------------------------------------------------------ */
/* Comparisons through the API                                              */
/* ------------------------------------------------------------------------ */

const char *const wt_layout_params[] = {
    "POINT:USED",   "POINT:SCALE", "POINT:DATA_START", "POINT:RATE",
    "POINT:FRAMES", "ANALOG:USED", "ANALOG:RATE",      NULL};

static int in_list(const char *group, const char *name, const char *const *list)
{
    char full[300];
    snprintf(full, sizeof full, "%s:%s", group, name);
    for (size_t i = 0; list && list[i]; i++)
        if (name_eq(full, list[i])) return 1;
    return 0;
}

/* Record i in file order as "group NAME" / "param GROUP:NAME". */
static void record_name(const c3d_file *f, size_t i, char *buf, size_t cap)
{
    const c3d_group *g = NULL;
    const c3d_param *p = NULL;
    if (c3d_record_at(f, i, &g, &p) != C3D_OK)
        snprintf(buf, cap, "(no record %zu)", i);
    else if (g)
        snprintf(buf, cap, "group %s", c3d_group_name(g));
    else
        snprintf(buf, cap, "param %s:%s", c3d_param_group_name(p), c3d_param_name(p));
}

void wt_compare_params(test_ctx *t, const c3d_file *a, const c3d_file *b, const char *const *layout,
                       const char *what)
{
    size_t nga = c3d_group_count(a), ngb = c3d_group_count(b);
    size_t npa = c3d_param_count(a), npb = c3d_param_count(b);
    CHECK_MSG(ngb >= nga && npb >= npa, "%s: %zu/%zu groups, %zu/%zu params after save", what, ngb,
              nga, npb, npa);
    if (ngb < nga || npb < npa) return;
    for (size_t i = 0; i < nga; i++) {
        const c3d_group *ga = c3d_group_at(a, i), *gb = c3d_group_at(b, i);
        CHECK_MSG(!strcmp(c3d_group_name(ga), c3d_group_name(gb)) &&
                      c3d_group_id(ga) == c3d_group_id(gb) &&
                      c3d_group_locked(ga) == c3d_group_locked(gb) &&
                      !strcmp(c3d_group_description(ga), c3d_group_description(gb)),
                  "%s: group %zu %s (id %d lock %d) became %s (id %d lock %d)", what, i,
                  c3d_group_name(ga), c3d_group_id(ga), c3d_group_locked(ga), c3d_group_name(gb),
                  c3d_group_id(gb), c3d_group_locked(gb));
    }
    for (size_t i = nga; i < ngb; i++) {
        const char *n = c3d_group_name(c3d_group_at(b, i));
        int allowed = 0;
        for (size_t k = 0; layout && layout[k]; k++) {
            size_t gl = (size_t)(strchr(layout[k], ':') - layout[k]);
            if (strlen(n) == gl && !strncmp(n, layout[k], gl) && c3d_find_group(a, n) == NULL)
                allowed = 1;
        }
        CHECK_MSG(allowed, "%s: unexpected group %s added", what, n);
    }
    size_t bad = 0;
    for (size_t i = 0; i < npa; i++) {
        const c3d_param *pa = c3d_param_at(a, i), *pb = c3d_param_at(b, i);
        const char *g = c3d_param_group_name(pa), *n = c3d_param_name(pa);
        int same_id = !strcmp(n, c3d_param_name(pb)) && !strcmp(g, c3d_param_group_name(pb)) &&
                      c3d_param_group_id(pa) == c3d_param_group_id(pb) &&
                      c3d_param_locked(pa) == c3d_param_locked(pb) &&
                      !strcmp(c3d_param_description(pa), c3d_param_description(pb));
        if (!CHECK_MSG(same_id, "%s: param %zu %s:%s (lock %d) became %s:%s (lock %d)", what, i, g,
                       n, c3d_param_locked(pa), c3d_param_group_name(pb), c3d_param_name(pb),
                       c3d_param_locked(pb)))
            continue;
        if (in_list(g, n, layout)) continue;
        int shape = c3d_param_type(pa) == c3d_param_type(pb) &&
                    c3d_param_ndims(pa) == c3d_param_ndims(pb) &&
                    c3d_param_data_size(pa) == c3d_param_data_size(pb);
        for (int d = 0; shape && d < c3d_param_ndims(pa); d++)
            shape = c3d_param_dim(pa, d) == c3d_param_dim(pb, d);
        if (!CHECK_MSG(shape, "%s: %s:%s type/dims changed (%d/%d -> %d/%d)", what, g, n,
                       (int)c3d_param_type(pa), c3d_param_ndims(pa), (int)c3d_param_type(pb),
                       c3d_param_ndims(pb)))
            continue;
        size_t size = c3d_param_data_size(pa);
        const void *da = c3d_param_data(pa), *db = c3d_param_data(pb);
        int same = 1;
        size_t where = 0;
        if (c3d_param_type(pa) == C3D_TYPE_FLOAT) {
            for (size_t k = 0; k < size / 4 && same; k++) {
                float x, y;
                memcpy(&x, (const uint8_t *)da + 4 * k, 4);
                memcpy(&y, (const uint8_t *)db + 4 * k, 4);
                if (!(x == y || (isnan(x) && isnan(y)))) same = 0, where = k;
            }
        } else if (size) {
            same = memcmp(da, db, size) == 0;
        }
        if (!same && bad++ < 20)
            CHECK_MSG(0, "%s: %s:%s value changed (element %zu)", what, g, n, where);
    }
    for (size_t i = npa; i < npb; i++) {
        const c3d_param *pb = c3d_param_at(b, i);
        char full[300];
        snprintf(full, sizeof full, "%s:%s", c3d_param_group_name(pb), c3d_param_name(pb));
        CHECK_MSG(in_list(c3d_param_group_name(pb), c3d_param_name(pb), layout) &&
                      c3d_find_param(a, full) == NULL,
                  "%s: unexpected parameter %s added", what, full);
    }
    /* groups and parameters interleaved in the same order */
    size_t na = c3d_record_count(a), nb = c3d_record_count(b);
    CHECK_MSG(na == nga + npa && nb == ngb + npb, "%s: record counts %zu / %zu", what, na, nb);
    for (size_t i = 0; i < na && i < nb; i++) {
        char x[300], y[300];
        record_name(a, i, x, sizeof x);
        record_name(b, i, y, sizeof y);
        if (!CHECK_MSG(!strcmp(x, y), "%s: record %zu is %s, was %s", what, i, y, x)) break;
    }
}

static int str_same(const char *a, const char *b)
{
    return strcmp(a ? a : "", b ? b : "") == 0;
}

void wt_compare_events(test_ctx *t, const c3d_file *a, const c3d_file *b, const char *what)
{
    size_t n = c3d_event_count(a);
    CHECK_MSG(c3d_event_count(b) == n, "%s: %zu events, was %zu", what, c3d_event_count(b), n);
    if (c3d_event_count(b) != n) return;
    for (size_t i = 0; i < n; i++) {
        c3d_event x, y;
        if (c3d_event_at(a, i, &x) != C3D_OK || c3d_event_at(b, i, &y) != C3D_OK) {
            CHECK_MSG(0, "%s: event %zu unreadable", what, i);
            continue;
        }
        CHECK_MSG(x.source == y.source && str_same(x.label, y.label) &&
                      str_same(x.context, y.context) && str_same(x.description, y.description) &&
                      str_same(x.subject, y.subject) && x.time == y.time && x.frame == y.frame &&
                      x.icon_id == y.icon_id && x.status == y.status,
                  "%s: event %zu \"%s\" t=%.9g f=%lld became \"%s\" t=%.9g f=%lld", what, i,
                  x.label, x.time, (long long)x.frame, y.label, y.time, (long long)y.frame);
    }
}

/* ------------------------------------------------------------------------ */
/* Counting allocator                                                       */
/* ------------------------------------------------------------------------ */

#define WT_MAGIC 0x5A3C7E19u

typedef union block_head {
    struct {
        unsigned magic;
        size_t size;
    } h;
    max_align_t align;
} block_head;

static void *wt_malloc(void *ctx, size_t n)
{
    wt_alloc *a = ctx;
    a->calls++;
    if (a->fail_at && a->calls == a->fail_at) {
        a->failed++;
        return NULL;
    }
    block_head *b = malloc(sizeof *b + n);
    if (b == NULL) return NULL;
    b->h.magic = WT_MAGIC;
    b->h.size = n;
    a->live++;
    return b + 1;
}

static void wt_free(void *ctx, void *p)
{
    wt_alloc *a = ctx;
    if (p == NULL) return;
    block_head *b = (block_head *)p - 1;
    if (b->h.magic != WT_MAGIC) {
        a->bad_frees++;
        return;
    }
    b->h.magic = 0;
    a->live--;
    free(b);
}

static void *wt_realloc(void *ctx, void *p, size_t n)
{
    wt_alloc *a = ctx;
    if (p == NULL) return wt_malloc(ctx, n);
    a->calls++;
    if (a->fail_at && a->calls == a->fail_at) {
        a->failed++;
        return NULL;
    }
    block_head *b = (block_head *)p - 1;
    if (b->h.magic != WT_MAGIC) {
        a->bad_frees++;
        return NULL;
    }
    block_head *nb = realloc(b, sizeof *nb + n);
    if (nb == NULL) return NULL;
    nb->h.size = n;
    return nb + 1;
}

c3d_allocator wt_allocator(wt_alloc *ctx)
{
    c3d_allocator al;
    al.malloc = wt_malloc;
    al.realloc = wt_realloc;
    al.free = wt_free;
    al.ctx = ctx;
    return al;
}

/* ------------------------------------------------------------------------ */
/* The writer tests' own c3dgen file                                        */
/* ------------------------------------------------------------------------ */

const char *const wg_point_labels[WG_POINTS] = {"LASI", "RASI", "LHEE", "RHEE"};
const char *const wg_point_descs[WG_POINTS] = {"left asis", "right asis", "left heel",
                                               "right heel"};
const char *const wg_analog_labels[WG_CHANNELS] = {"FZ1", "EMG2", "ACC3"};
const char *const wg_analog_units[WG_CHANNELS] = {"N", "V", "mm/s2"};
const double wg_offset[WG_CHANNELS] = {0, 100, -20};
const double wg_scale[WG_CHANNELS] = {0.5, 0.25, 2.0};
const int wg_plate_channels[6] = {3, 2, 1, 3, 2, 1};
const char *const wg_hev_labels[2] = {"RHS1", "LTO1"};
const double wg_hev_times[2] = {0.0625, 0.125};
const char *const wg_gev_labels[2] = {"Foot Strike", "Foot Off"};
const char *const wg_gev_contexts[2] = {"Right", "Left"};
const double wg_gev_times[2] = {0.03125, 0.1875};

double wg_x(int p, int f)
{
    return 10.25 * p + 3.0 * f - 200.0;
}
double wg_y(int p, int f)
{
    return -50.0 * p + 0.5 * f + 1234.75;
}
double wg_z(int p, int f)
{
    return 1000.0 + 7.75 * p - f;
}
int wg_valid(int p, int f)
{
    return !(p == 2 && (f == 3 || f == 4));
}
int wg_residual_byte(int p)
{
    return 4 + 9 * p;
}
int wg_cameras(int p)
{
    return 0x11 << (p % 3);
}
long wg_raw(int c, long s)
{
    return c * 1000L + s * 3L - 500L;
}

c3dgen *wg_new(int proc, int storage)
{
    c3dgen *g = c3dgen_new(proc, storage);
    int isint = storage == C3DGEN_INT;
    g->point_scale = isint ? WG_SCALE : -WG_SCALE;
    g->point_rate = WG_RATE;
    c3dgen_group(g, 1, "POINT", "3-D point parameters");
    c3dgen_param_int(g, "POINT", "USED", WG_POINTS);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", WG_RATE);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", WG_FRAMES);
    c3dgen_param_strings(g, "POINT", "LABELS", WG_POINTS, wg_point_labels, 0);
    c3dgen_param_strings(g, "POINT", "DESCRIPTIONS", WG_POINTS, wg_point_descs, 0);
    c3dgen_param_string(g, "POINT", "UNITS", "mm");
    c3dgen_group(g, 2, "ANALOG", "Analog data parameters");
    c3dgen_param_int(g, "ANALOG", "USED", WG_CHANNELS);
    c3dgen_param_float(g, "ANALOG", "RATE", WG_RATE * WG_SPF);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", WG_GEN_SCALE);
    c3dgen_param_floats(g, "ANALOG", "SCALE", WG_CHANNELS, wg_scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", WG_CHANNELS, wg_offset);
    c3dgen_param_strings(g, "ANALOG", "LABELS", WG_CHANNELS, wg_analog_labels, 0);
    c3dgen_param_strings(g, "ANALOG", "UNITS", WG_CHANNELS, wg_analog_units, 0);
    c3dgen_group(g, 3, "FORCE_PLATFORM", "Force platforms");
    c3dgen_param_int(g, "FORCE_PLATFORM", "USED", 1);
    double type[1] = {2}, chan[6];
    for (int i = 0; i < 6; i++) chan[i] = wg_plate_channels[i];
    c3dgen_param_ints(g, "FORCE_PLATFORM", "TYPE", 1, type);
    int d61[2] = {6, 1};
    c3dgen_param_raw(g, 3, "CHANNEL", C3DGEN_INT16, 2, d61, chan, NULL, "plate channels");
    c3dgen_group(g, 4, "EVENT", "Events");
    c3dgen_param_int(g, "EVENT", "USED", 2);
    c3dgen_param_strings(g, "EVENT", "LABELS", 2, wg_gev_labels, 0);
    c3dgen_param_strings(g, "EVENT", "CONTEXTS", 2, wg_gev_contexts, 0);
    double times[4] = {0, wg_gev_times[0], 0, wg_gev_times[1]};
    int d22[2] = {2, 2};
    c3dgen_param_raw(g, 4, "TIMES", C3DGEN_FLOAT32, 2, d22, times, NULL, NULL);
    double icons[2] = {1, 2};
    c3dgen_param_ints(g, "EVENT", "ICON_IDS", 2, icons);
    c3dgen_group(g, 5, "WTEST", "writer test group");
    int i16 = c3dgen_param_int(g, "WTEST", "I16", -1234);
    c3dgen_describe(g, i16, "an int16");
    double fl[6] = {1.5, -2.25, 1e-3, 3e5, 0, -7};
    int d23[2] = {2, 3};
    c3dgen_param_raw(g, 5, "F23", C3DGEN_FLOAT32, 2, d23, fl, NULL, "floats 2x3");
    double by[4] = {0, 127, 128, 255};
    int d4[1] = {4};
    c3dgen_param_raw(g, 5, "BYTES", C3DGEN_BYTE, 1, d4, by, NULL, NULL);
    const char *strs[2] = {"alpha", "be"};
    c3dgen_param_strings(g, "WTEST", "STRS", 2, strs, 5);
    int lk = c3dgen_param_int(g, "WTEST", "LOCKED", 7);
    c3dgen_lock(g, lk);
    for (int i = 0; i < 2; i++) c3dgen_header_event(g, wg_hev_labels[i], wg_hev_times[i], 1);

    c3dgen_set_data(g, WG_FRAMES, WG_POINTS, WG_CHANNELS, WG_SPF);
    for (int f = 0; f < WG_FRAMES; f++) {
        for (int p = 0; p < WG_POINTS; p++) {
            if (!wg_valid(p, f)) {
                c3dgen_point(g, (uint32_t)f, (uint32_t)p, 0, 0, 0, -1);
                continue;
            }
            double w4 = (double)((wg_cameras(p) << 8) | wg_residual_byte(p));
            double k = isint ? 1.0 / WG_SCALE : 1.0;
            c3dgen_point(g, (uint32_t)f, (uint32_t)p, wg_x(p, f) * k, wg_y(p, f) * k,
                         wg_z(p, f) * k, w4);
        }
        for (int s = 0; s < WG_SPF; s++)
            for (int c = 0; c < WG_CHANNELS; c++)
                c3dgen_analog(g, (uint32_t)f, (uint32_t)s, (uint32_t)c,
                              (double)wg_raw(c, (long)f * WG_SPF + s));
    }
    return g;
}

uint8_t *wg_build(int proc, int storage, size_t *size)
{
    c3dgen *g = wg_new(proc, storage);
    uint8_t *b = c3dgen_build(g, size);
    c3dgen_free(g);
    return b;
}
