/*
 * c3dgen — see c3dgen.h.  Deliberately shares no code with libc3d.
 */
#include "c3dgen.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------------ */
/* Small helpers                                                            */
/* ------------------------------------------------------------------------ */

static void die(const char *what)
{
    fprintf(stderr, "c3dgen: %s\n", what);
    abort();
}

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n ? n : 1, size ? size : 1);
    if (p == NULL) die("out of memory");
    return p;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *p = xcalloc(n, 1);
    memcpy(p, s, n);
    return p;
}

/* ------------------------------------------------------------------------ */
/* Encoders                                                                 */
/* ------------------------------------------------------------------------ */

void c3dgen_put_u16(uint8_t *p, long v, int proc)
{
    if (v < -32768 || v > 65535) die("16-bit value out of range");
    unsigned u = (unsigned)(v < 0 ? v + 65536 : v);
    uint8_t lo = (uint8_t)(u & 0xFFu), hi = (uint8_t)(u >> 8);
    if (proc == C3DGEN_MIPS) {
        p[0] = hi;
        p[1] = lo;
    } else { /* Intel and DEC store integers low byte first */
        p[0] = lo;
        p[1] = hi;
    }
}

static uint32_t float_bits(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    return b;
}

void c3dgen_put_f32(uint8_t *p, double v, int proc)
{
    float f = (float)v;
    uint32_t b = float_bits(f);
    if (proc == C3DGEN_MIPS) {
        p[0] = (uint8_t)(b >> 24);
        p[1] = (uint8_t)(b >> 16);
        p[2] = (uint8_t)(b >> 8);
        p[3] = (uint8_t)b;
        return;
    }
    if (proc == C3DGEN_DEC) {
        /* VAX F-floating: value = 0.1f * 2^(e-128), IEEE = 1.f * 2^(e-127):
         * the same sign and fraction bits with the exponent field 2 higher,
         * stored as two little-endian 16-bit words, high word first
         * (spec section 3: "x4, word swap"). */
        if (isnan(f) || isinf(f)) die("NaN/Inf has no DEC representation");
        uint32_t e = (b >> 23) & 0xFFu;
        if (e == 0u) {
            b = 0; /* zero (DEC has one) or IEEE denormal, written as 0 */
        } else {
            if (e + 2u > 255u) die("value out of DEC range");
            b = (b & 0x807FFFFFu) | (e + 2u) << 23;
        }
        p[0] = (uint8_t)(b >> 16);
        p[1] = (uint8_t)(b >> 24);
        p[2] = (uint8_t)b;
        p[3] = (uint8_t)(b >> 8);
        return;
    }
    p[0] = (uint8_t)b;
    p[1] = (uint8_t)(b >> 8);
    p[2] = (uint8_t)(b >> 16);
    p[3] = (uint8_t)(b >> 24);
}

void c3dgen_put_header_u16(uint8_t *file, int word, long v, int proc)
{
    if (word < 1 || word > 256) die("header word out of range");
    c3dgen_put_u16(file + 2 * (word - 1), v, proc);
}

void c3dgen_put_header_f32(uint8_t *file, int word, double v, int proc)
{
    if (word < 1 || word > 255) die("header word out of range");
    c3dgen_put_f32(file + 2 * (word - 1), v, proc);
}

/* ------------------------------------------------------------------------ */
/* Records                                                                  */
/* ------------------------------------------------------------------------ */

typedef struct record {
    int is_group;
    int id; /* positive */
    char *name;
    char *desc;
    int locked;
    int type;
    int ndims;
    int dims[7];
    size_t count; /* number of values (or chars) */
    double *values;
    char *chars;
    int has_next;
    long next;
    uint64_t offset;
} record;

struct c3dgen_records {
    record *items;
    int n, cap;
    int data_start_rec; /* -1 if none */
    c3dgen_layout layout;
};

c3dgen *c3dgen_new(int proc, int storage)
{
    if (proc != C3DGEN_INTEL && proc != C3DGEN_DEC && proc != C3DGEN_MIPS) die("bad processor");
    if (storage != C3DGEN_INT && storage != C3DGEN_FLOAT) die("bad storage");
    c3dgen *g = xcalloc(1, sizeof *g);
    g->proc = proc;
    g->storage = storage;
    g->param_block = 2;
    g->param_hdr[0] = 0x01;
    g->param_hdr[1] = 0x50;
    g->key = 0x50;
    g->point_scale = storage == C3DGEN_INT ? 0.1 : -0.1;
    g->point_rate = 100.0;
    g->first_frame = 1;
    g->last_frame = -1;
    g->event_label_key = 12345;
    g->rec = xcalloc(1, sizeof *g->rec);
    g->rec->data_start_rec = -1;
    return g;
}

static void free_data(c3dgen *g)
{
    free(g->point_values);
    free(g->analog_values);
    g->point_values = NULL;
    g->analog_values = NULL;
}

void c3dgen_free(c3dgen *g)
{
    if (g == NULL) return;
    for (int i = 0; i < g->rec->n; i++) {
        record *r = &g->rec->items[i];
        free(r->name);
        free(r->desc);
        free(r->values);
        free(r->chars);
    }
    free(g->rec->items);
    free(g->rec);
    free_data(g);
    free(g);
}

static record *new_record(c3dgen *g, int *index)
{
    c3dgen_records *rs = g->rec;
    if (rs->n == rs->cap) {
        int cap = rs->cap ? 2 * rs->cap : 16;
        record *items = realloc(rs->items, (size_t)cap * sizeof *items);
        if (items == NULL) die("out of memory");
        rs->items = items;
        rs->cap = cap;
    }
    *index = rs->n;
    record *r = &rs->items[rs->n++];
    memset(r, 0, sizeof *r);
    return r;
}

static record *get_record(c3dgen *g, int index)
{
    if (index < 0 || index >= g->rec->n) die("bad record index");
    return &g->rec->items[index];
}

static void check_name(const char *name)
{
    size_t n = strlen(name);
    if (n < 1 || n > 127) die("name length must be 1..127");
}

int c3dgen_group(c3dgen *g, int id, const char *name, const char *description)
{
    if (id < 1 || id > 127) die("group id must be 1..127");
    check_name(name);
    int index;
    record *r = new_record(g, &index);
    r->is_group = 1;
    r->id = id;
    r->name = xstrdup(name);
    r->desc = xstrdup(description ? description : "");
    return index;
}

int c3dgen_param_raw(c3dgen *g, int group_id, const char *name, int type, int ndims,
                     const int *dims, const double *values, const char *chars,
                     const char *description)
{
    if (group_id < 1 || group_id > 127) die("group id must be 1..127");
    if (type != C3DGEN_CHAR && type != C3DGEN_BYTE && type != C3DGEN_INT16 &&
        type != C3DGEN_FLOAT32)
        die("bad parameter type");
    if (ndims < 0 || ndims > 7) die("ndims must be 0..7");
    check_name(name);
    size_t count = 1;
    for (int i = 0; i < ndims; i++) {
        if (dims[i] < 0 || dims[i] > 255) die("dimension must be 0..255");
        count *= (size_t)dims[i];
    }
    int index;
    record *r = new_record(g, &index);
    r->id = group_id;
    r->name = xstrdup(name);
    r->desc = xstrdup(description ? description : "");
    r->type = type;
    r->ndims = ndims;
    for (int i = 0; i < ndims; i++) r->dims[i] = dims[i];
    r->count = count;
    if (type == C3DGEN_CHAR) {
        r->chars = xcalloc(count, 1);
        if (count && chars == NULL) die("char parameter without chars");
        if (count) memcpy(r->chars, chars, count);
    } else {
        r->values = xcalloc(count, sizeof *r->values);
        if (count && values == NULL) die("numeric parameter without values");
        if (count) memcpy(r->values, values, count * sizeof *values);
    }
    return index;
}

static int group_id_of(const c3dgen *g, const char *group)
{
    for (int i = 0; i < g->rec->n; i++) {
        const record *r = &g->rec->items[i];
        if (r->is_group && strcmp(r->name, group) == 0) return r->id;
    }
    fprintf(stderr, "c3dgen: group %s not declared\n", group);
    abort();
}

int c3dgen_param_int(c3dgen *g, const char *group, const char *name, long v)
{
    double d = (double)v;
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_INT16, 0, NULL, &d, NULL, NULL);
}

int c3dgen_param_byte(c3dgen *g, const char *group, const char *name, long v)
{
    double d = (double)v;
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_BYTE, 0, NULL, &d, NULL, NULL);
}

int c3dgen_param_float(c3dgen *g, const char *group, const char *name, double v)
{
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_FLOAT32, 0, NULL, &v, NULL,
                            NULL);
}

int c3dgen_param_ints(c3dgen *g, const char *group, const char *name, int n, const double *v)
{
    int dims[1] = {n};
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_INT16, 1, dims, v, NULL, NULL);
}

int c3dgen_param_floats(c3dgen *g, const char *group, const char *name, int n, const double *v)
{
    int dims[1] = {n};
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_FLOAT32, 1, dims, v, NULL, NULL);
}

int c3dgen_param_string(c3dgen *g, const char *group, const char *name, const char *s)
{
    int dims[1] = {(int)strlen(s)};
    return c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_CHAR, 1, dims, NULL, s, NULL);
}

int c3dgen_param_strings(c3dgen *g, const char *group, const char *name, int n,
                         const char *const *s, int width)
{
    if (width == 0)
        for (int i = 0; i < n; i++)
            if ((int)strlen(s[i]) > width) width = (int)strlen(s[i]);
    size_t total = (size_t)width * (size_t)n;
    char *buf = xcalloc(total, 1);
    memset(buf, ' ', total);
    for (int i = 0; i < n; i++) {
        size_t len = strlen(s[i]);
        if (len > (size_t)width) len = (size_t)width;
        memcpy(buf + (size_t)i * (size_t)width, s[i], len);
    }
    int dims[2] = {width, n};
    int index =
        c3dgen_param_raw(g, group_id_of(g, group), name, C3DGEN_CHAR, 2, dims, NULL, buf, NULL);
    free(buf);
    return index;
}

int c3dgen_param_data_start(c3dgen *g)
{
    int index = c3dgen_param_int(g, "POINT", "DATA_START", 0);
    g->rec->data_start_rec = index;
    return index;
}

void c3dgen_lock(c3dgen *g, int index)
{
    get_record(g, index)->locked = 1;
}

void c3dgen_describe(c3dgen *g, int index, const char *description)
{
    record *r = get_record(g, index);
    free(r->desc);
    r->desc = xstrdup(description);
}

void c3dgen_set_next(c3dgen *g, int index, long next)
{
    record *r = get_record(g, index);
    r->has_next = 1;
    r->next = next;
}

uint64_t c3dgen_record_offset(const c3dgen *g, int index)
{
    if (index < 0 || index >= g->rec->n) die("bad record index");
    return g->rec->items[index].offset;
}

void c3dgen_header_event(c3dgen *g, const char *label, double time, int status)
{
    if (g->nevents >= 18) die("at most 18 header events");
    c3dgen_event *e = &g->events[g->nevents++];
    memset(e->label, 0, sizeof e->label);
    strncpy(e->label, label, 4);
    e->time = time;
    e->status = status;
}

/* ------------------------------------------------------------------------ */
/* Data                                                                     */
/* ------------------------------------------------------------------------ */

void c3dgen_set_data(c3dgen *g, uint32_t frames, uint32_t points, uint32_t channels,
                     uint32_t samples_per_frame)
{
    free_data(g);
    g->frames = frames;
    g->points = points;
    g->channels = channels;
    g->samples_per_frame = samples_per_frame;
    g->point_values = xcalloc((size_t)frames * points * 4, sizeof(double));
    g->analog_values = xcalloc((size_t)frames * samples_per_frame * channels, sizeof(double));
}

void c3dgen_point(c3dgen *g, uint32_t f, uint32_t p, double x, double y, double z, double w4)
{
    if (f >= g->frames || p >= g->points) die("point index out of range");
    double *v = g->point_values + ((size_t)f * g->points + p) * 4;
    v[0] = x;
    v[1] = y;
    v[2] = z;
    v[3] = w4;
}

void c3dgen_analog(c3dgen *g, uint32_t f, uint32_t s, uint32_t c, double raw)
{
    if (f >= g->frames || s >= g->samples_per_frame || c >= g->channels)
        die("analog index out of range");
    g->analog_values[((size_t)f * g->samples_per_frame + s) * g->channels + c] = raw;
}

/* ------------------------------------------------------------------------ */
/* Build                                                                    */
/* ------------------------------------------------------------------------ */

static size_t record_size(const record *r)
{
    size_t n = strlen(r->name), m = strlen(r->desc);
    if (r->is_group) return 2 + n + 2 + 1 + m;
    return 2 + n + 2 + 2 + (size_t)r->ndims + r->count * (size_t)abs(r->type) + 1 + m;
}

static size_t write_record(const c3dgen *g, const record *r, uint8_t *p, int last)
{
    size_t n = strlen(r->name), m = strlen(r->desc);
    if (m > 255) die("description longer than 255");
    size_t size = record_size(r);
    int len = (int)n;
    p[0] = (uint8_t)(r->locked ? 256 - len : len); /* negative = locked */
    p[1] = (uint8_t)(r->is_group ? 256 - r->id : r->id);
    memcpy(p + 2, r->name, n);
    /* next-offset counts from the offset word itself */
    long next = last ? 0 : (long)(size - 2 - n);
    if (r->has_next) next = r->next;
    c3dgen_put_u16(p + 2 + n, next, g->proc);
    uint8_t *q = p + 4 + n;
    if (!r->is_group) {
        *q++ = (uint8_t)(r->type < 0 ? 256 + r->type : r->type);
        *q++ = (uint8_t)r->ndims;
        for (int i = 0; i < r->ndims; i++) *q++ = (uint8_t)r->dims[i];
        for (size_t i = 0; i < r->count; i++) {
            switch (r->type) {
            case C3DGEN_CHAR: *q++ = (uint8_t)r->chars[i]; break;
            case C3DGEN_BYTE: {
                long v = lround(r->values[i]);
                if (v < -128 || v > 255) die("byte value out of range");
                *q++ = (uint8_t)(v < 0 ? v + 256 : v);
                break;
            }
            case C3DGEN_INT16:
                c3dgen_put_u16(q, lround(r->values[i]), g->proc);
                q += 2;
                break;
            default:
                c3dgen_put_f32(q, r->values[i], g->proc);
                q += 4;
                break;
            }
        }
    }
    *q++ = (uint8_t)m;
    memcpy(q, r->desc, m);
    return size;
}

static void put_value(const c3dgen *g, uint8_t *p, double v)
{
    if (g->storage == C3DGEN_INT)
        c3dgen_put_u16(p, lround(v), g->proc);
    else
        c3dgen_put_f32(p, v, g->proc);
}

uint8_t *c3dgen_build(c3dgen *g, size_t *size_out)
{
    c3dgen_records *rs = g->rec;
    c3dgen_layout *L = &rs->layout;
    if (g->param_block < 2 || g->param_block > 255) die("param_block must be 2..255");

    size_t param_bytes = 4;
    for (int i = 0; i < rs->n; i++) param_bytes += record_size(&rs->items[i]);
    L->param_block = (uint32_t)g->param_block;
    L->param_blocks = (uint32_t)((param_bytes + C3DGEN_BLOCK - 1) / C3DGEN_BLOCK);
    L->data_start = g->data_start ? (uint32_t)g->data_start
                                  : L->param_block + L->param_blocks + (uint32_t)g->gap_blocks;
    if (L->data_start > 65535) die("data start beyond 65535");
    if (rs->data_start_rec >= 0) rs->items[rs->data_start_rec].values[0] = (double)L->data_start;

    size_t words = g->storage == C3DGEN_INT ? 2 : 4;
    L->frame_bytes =
        words * (4u * (uint64_t)g->points + (uint64_t)g->channels * g->samples_per_frame);
    L->data_offset = (uint64_t)(L->data_start - 1) * C3DGEN_BLOCK;
    uint64_t end = L->data_offset + L->frame_bytes * g->frames;
    uint64_t param_end =
        (uint64_t)(L->param_block - 1) * C3DGEN_BLOCK + (uint64_t)L->param_blocks * C3DGEN_BLOCK;
    if (param_end > end) end = param_end;
    L->size = (end + C3DGEN_BLOCK - 1) / C3DGEN_BLOCK * C3DGEN_BLOCK;

    uint8_t *f = xcalloc((size_t)L->size, 1);

    /* Header block */
    int pr = g->proc;
    f[0] = (uint8_t)g->param_block;
    f[1] = g->key;
    c3dgen_put_header_u16(f, 2, (long)g->points, pr);
    c3dgen_put_header_u16(f, 3, (long)(g->channels * g->samples_per_frame), pr);
    c3dgen_put_header_u16(f, 4, g->first_frame, pr);
    long last = g->last_frame;
    if (last < 0) {
        last = g->first_frame + (long)g->frames - 1;
        if (last > 65535) last = 65535;
    }
    c3dgen_put_header_u16(f, 5, last, pr);
    c3dgen_put_header_u16(f, 6, g->max_gap, pr);
    c3dgen_put_header_f32(f, 7, g->point_scale, pr);
    c3dgen_put_header_u16(f, 9, (long)L->data_start, pr);
    c3dgen_put_header_u16(f, 10, (long)g->samples_per_frame, pr);
    c3dgen_put_header_f32(f, 11, g->point_rate, pr);
    c3dgen_put_header_u16(f, 148, g->label_range_key, pr);
    c3dgen_put_header_u16(f, 149, g->label_range_block, pr);
    c3dgen_put_header_u16(f, 150, g->event_label_key, pr);
    c3dgen_put_header_u16(f, 151, g->nevents, pr);
    for (int i = 0; i < g->nevents; i++) {
        const c3dgen_event *e = &g->events[i];
        c3dgen_put_f32(f + 304 + 4 * i, e->time, pr);
        f[376 + i] = (uint8_t)e->status;
        uint8_t *lab = f + 396 + 4 * i;
        memset(lab, ' ', 4);
        memcpy(lab, e->label, strlen(e->label));
    }

    /* Parameter section */
    uint8_t *ps = f + (size_t)(L->param_block - 1) * C3DGEN_BLOCK;
    ps[0] = g->param_hdr[0];
    ps[1] = g->param_hdr[1];
    ps[2] = (uint8_t)(g->param_blocks ? g->param_blocks : (int)L->param_blocks);
    ps[3] = (uint8_t)(g->processor_byte ? g->processor_byte : g->proc);
    size_t pos = 4;
    for (int i = 0; i < rs->n; i++) {
        record *r = &rs->items[i];
        r->offset = (uint64_t)(ps - f) + pos;
        pos += write_record(g, r, ps + pos, i == rs->n - 1);
    }

    /* Data section */
    uint8_t *d = f + L->data_offset;
    for (uint32_t fr = 0; fr < g->frames; fr++) {
        for (uint32_t p = 0; p < g->points; p++) {
            const double *v = g->point_values + ((size_t)fr * g->points + p) * 4;
            for (int k = 0; k < 4; k++) {
                put_value(g, d, v[k]);
                d += words;
            }
        }
        const double *a = g->analog_values + (size_t)fr * g->samples_per_frame * g->channels;
        for (size_t k = 0; k < (size_t)g->samples_per_frame * g->channels; k++) {
            put_value(g, d, a[k]);
            d += words;
        }
    }

    *size_out = (size_t)L->size;
    return f;
}

const c3dgen_layout *c3dgen_get_layout(const c3dgen *g)
{
    return &g->rec->layout;
}

int c3dgen_write_file(const char *path, const uint8_t *bytes, size_t size)
{
    FILE *fp = fopen(path, "wb");
    if (fp == NULL) return -1;
    size_t w = fwrite(bytes, 1, size, fp);
    int rc = fclose(fp);
    return (w == size && rc == 0) ? 0 : -1;
}
