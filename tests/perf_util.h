/*
 * Helpers for the stream and thread tests (test_stream.c, test_threads.c):
 * the files they read (c3dgen files with every quirk the decoder handles,
 * files made through the library's writer in the six encodings, the c3d.org
 * samples), the three doors, comparisons of decoded arrays and a counting
 * allocator (test_lazy.c, test_scan.c).
 * Header-only, no global state.
 */
#ifndef C3D_PERF_UTIL_H
#define C3D_PERF_UTIL_H

#include "testutil.h"

#include <dirent.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- a counting allocator that can be told to fail ------------------------- */

typedef struct pu_counting {
    atomic_size_t calls; /* malloc and realloc calls */
    atomic_size_t live;  /* bytes held now */
    atomic_size_t peak;
    atomic_size_t fail_from; /* sizes of at least this many bytes fail (0: none) */
} pu_counting;

/* Each block carries its size in front (16 bytes keep the alignment). */
static inline void *pu_count_malloc(void *ctx, size_t n)
{
    pu_counting *c = ctx;
    atomic_fetch_add(&c->calls, 1);
    size_t limit = atomic_load(&c->fail_from);
    if (limit && n >= limit) return NULL;
    unsigned char *p = malloc(n + 16);
    if (!p) return NULL;
    memcpy(p, &n, sizeof n);
    size_t now = atomic_fetch_add(&c->live, n) + n, peak = atomic_load(&c->peak);
    while (now > peak && !atomic_compare_exchange_weak(&c->peak, &peak, now)) {}
    return p + 16;
}

static inline void pu_count_free(void *ctx, void *ptr)
{
    pu_counting *c = ctx;
    if (!ptr) return;
    unsigned char *p = (unsigned char *)ptr - 16;
    size_t n;
    memcpy(&n, p, sizeof n);
    atomic_fetch_sub(&c->live, n);
    free(p);
}

static inline void *pu_count_realloc(void *ctx, void *ptr, size_t n)
{
    if (!ptr) return pu_count_malloc(ctx, n);
    unsigned char *q = pu_count_malloc(ctx, n);
    if (!q) return NULL;
    size_t old;
    memcpy(&old, (unsigned char *)ptr - 16, sizeof old);
    memcpy(q, ptr, old < n ? old : n);
    pu_count_free(ctx, ptr);
    return q;
}

static inline c3d_allocator pu_counting_allocator(pu_counting *c)
{
    c3d_allocator al = {pu_count_malloc, pu_count_realloc, pu_count_free, c};
    return al;
}

/* ---- a small deterministic generator ---------------------------------- */

static inline uint32_t pu_rand(uint64_t *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return (uint32_t)(*s >> 33);
}

/* ---- files ------------------------------------------------------------- */

typedef struct pu_file {
    char name[160];
    uint8_t *bytes;
    size_t size;
} pu_file;

typedef struct pu_files {
    pu_file *items;
    size_t count, cap;
} pu_files;

static inline void pu_add(pu_files *fs, const char *name, uint8_t *bytes, size_t size)
{
    if (fs->count == fs->cap) {
        fs->cap = fs->cap ? 2 * fs->cap : 16;
        fs->items = realloc(fs->items, fs->cap * sizeof *fs->items);
        if (fs->items == NULL) abort();
    }
    pu_file *f = &fs->items[fs->count++];
    size_t len = strlen(name) < sizeof f->name - 1 ? strlen(name) : sizeof f->name - 1;
    memcpy(f->name, name, len); /* names are short; a long one is cut */
    f->name[len] = '\0';
    f->bytes = bytes;
    f->size = size;
}

static inline void pu_free_files(pu_files *fs)
{
    for (size_t i = 0; i < fs->count; i++) free(fs->items[i].bytes);
    free(fs->items);
    memset(fs, 0, sizeof *fs);
}

enum {
    PU_QUIRK_INVALID_COORDS = 1, /* invalid points with non-zero coordinates   */
    PU_QUIRK_WORD4 = 2,          /* float fourth words holding an int16 word   */
    PU_QUIRK_DEC_PATTERNS = 4,   /* DEC floats with exponents 0 (non-zero), 1, 2 */
    PU_QUIRK_NAN = 8,            /* a valid point with a NaN coordinate        */
    PU_QUIRK_UNSIGNED = 16,      /* ANALOG:FORMAT UNSIGNED                      */
    PU_QUIRK_TRUNCATED = 32      /* the data section ends early               */
};

/* A c3dgen file of the given shape; values from seed; quirks as above. */
static inline uint8_t *pu_build(int proc, int storage, uint32_t frames, uint32_t points,
                                uint32_t channels, uint32_t spf, unsigned quirks, uint64_t seed,
                                size_t *size)
{
    c3dgen *g = c3dgen_new(proc, storage);
    int is_float = storage == C3DGEN_FLOAT;
    c3dgen_group(g, 1, "POINT", "points");
    c3dgen_param_int(g, "POINT", "USED", (long)points);
    c3dgen_param_float(g, "POINT", "SCALE", is_float ? -0.05 : 0.05);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    if (frames < 65535)
        c3dgen_param_int(g, "POINT", "FRAMES", (long)frames);
    else
        c3dgen_param_float(g, "POINT", "FRAMES", (double)frames);
    c3dgen_group(g, 2, "ANALOG", "analog");
    c3dgen_param_int(g, "ANALOG", "USED", (long)channels);
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0 * spf);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 0.5);
    if (channels) {
        double *sc = malloc(channels * sizeof *sc), *off = malloc(channels * sizeof *off);
        if (!sc || !off) abort();
        for (uint32_t c = 0; c < channels; c++) {
            sc[c] = 0.001 * (double)(c + 1) + (c % 3 ? 0.0 : 1.0 / 3.0);
            off[c] = (quirks & PU_QUIRK_UNSIGNED) ? 32768.0 + c : (double)((int)(c % 7) - 3);
        }
        c3dgen_param_floats(g, "ANALOG", "SCALE", (int)(channels < 255 ? channels : 255), sc);
        c3dgen_param_ints(g, "ANALOG", "OFFSET", (int)(channels < 255 ? channels : 255), off);
        free(sc);
        free(off);
    }
    if (quirks & PU_QUIRK_UNSIGNED) c3dgen_param_string(g, "ANALOG", "FORMAT", "UNSIGNED");
    c3dgen_set_data(g, frames, points, channels, spf);
    uint64_t s = seed;
    for (uint32_t f = 0; f < frames; f++) {
        for (uint32_t p = 0; p < points; p++) {
            uint32_t r = pu_rand(&s);
            double x, y, z;
            if (is_float) {
                x = ((int)(r % 20001u) - 10000) * 0.125;
                y = ((int)(pu_rand(&s) % 20001u) - 10000) * 0.37;
                z = ((int)(pu_rand(&s) % 4001u)) * 0.5;
            } else {
                x = (int)(r % 60001u) - 30000;
                y = (int)(pu_rand(&s) % 60001u) - 30000;
                z = (int)(pu_rand(&s) % 30001u);
            }
            double w4 = (double)(((pu_rand(&s) & 0x7Fu) << 8) | (pu_rand(&s) & 0xFFu));
            if (r % 13u == 0) { /* invalid */
                w4 = (r & 64) ? -1.0 : (is_float ? 65535.0 : -1.0);
                if (!(quirks & PU_QUIRK_INVALID_COORDS)) x = y = z = 0.0;
            }
            if ((quirks & PU_QUIRK_WORD4) && is_float && r % 29u == 1)
                w4 = 1.0e38; /* an int16 word in the float's first half */
            if ((quirks & PU_QUIRK_NAN) && is_float && proc != C3DGEN_DEC && r % 97u == 2 &&
                w4 >= 0)
                y = NAN;
            c3dgen_point(g, f, p, x, y, z, w4);
        }
        for (uint32_t k = 0; k < spf; k++)
            for (uint32_t c = 0; c < channels; c++) {
                uint32_t r = pu_rand(&s);
                double v;
                if (is_float)
                    v = ((int)(r % 2000001u) - 1000000) / 64.0;
                else if (quirks & PU_QUIRK_UNSIGNED)
                    v = (double)(r % 65536u);
                else
                    v = (int)(r % 65536u) - 32768;
                c3dgen_analog(g, f, k, c, v);
            }
    }
    uint8_t *bytes = c3dgen_build(g, size);
    const c3dgen_layout *l = c3dgen_get_layout(g);
    if ((quirks & PU_QUIRK_DEC_PATTERNS) && proc == C3DGEN_DEC && is_float && frames) {
        /* exponent 1, exponent 2, exponent 0 with mantissa bits; in points
         * and in analog samples of a few frames */
        static const uint8_t pat[3][4] = {
            {0x80, 0x00, 0x12, 0x34}, {0x00, 0x01, 0x00, 0x80}, {0x00, 0x00, 0x56, 0x78}};
        for (uint32_t f = 0; f < frames; f += 7) {
            uint8_t *fb = bytes + l->data_offset + (uint64_t)f * l->frame_bytes;
            for (int k = 0; k < 3; k++) {
                size_t words = (size_t)(l->frame_bytes / 4);
                size_t w = (f * 5u + (unsigned)k * 11u) % words;
                if (w % 4 == 3 && w < (size_t)points * 4) w--; /* not a fourth word */
                memcpy(fb + 4 * w, pat[k], 4);
            }
        }
    }
    if ((quirks & PU_QUIRK_TRUNCATED) && frames > 2)
        *size = (size_t)(l->data_offset + (frames - 2) * l->frame_bytes + l->frame_bytes / 2);
    c3dgen_free(g);
    return bytes;
}

/* A trial made through the writer API, saved in the given encoding. */
static inline uint8_t *pu_written(c3d_processor proc, c3d_storage storage, uint32_t frames,
                                  uint32_t points, uint32_t channels, uint32_t spf, uint64_t seed,
                                  size_t *size)
{
    c3d_new_options no;
    memset(&no, 0, sizeof no);
    no.size = sizeof no;
    no.processor = proc;
    no.storage = storage;
    no.point_rate = 120.0;
    no.samples_per_frame = spf;
    no.gen_scale = 1.0;
    c3d_file *f = NULL;
    if (c3d_new(&f, &no, NULL) != C3D_OK) abort();
    char label[32];
    for (uint32_t p = 0; p < points; p++) {
        snprintf(label, sizeof label, "M%u", p + 1);
        if (c3d_add_point(f, label, NULL, NULL) != C3D_OK) abort();
    }
    for (uint32_t c = 0; c < channels; c++) {
        snprintf(label, sizeof label, "A%u", c + 1);
        if (c3d_add_analog(f, label, NULL, "V", (double)((int)c % 5 - 2), 10.0 / 32768.0 * (c + 1),
                           NULL) != C3D_OK)
            abort();
    }
    if (c3d_set_frame_count(f, frames) != C3D_OK) abort();
    size_t np = (size_t)frames * points;
    float *xyz = malloc((3 * np + 1) * sizeof *xyz), *res = malloc((np + 1) * sizeof *res);
    uint8_t *cam = malloc(np + 1);
    uint64_t ns = (uint64_t)frames * spf;
    float *raw = malloc(((size_t)ns * channels + 1) * sizeof *raw);
    if (!xyz || !res || !cam || !raw) abort();
    uint64_t s = seed;
    for (size_t i = 0; i < np; i++) {
        uint32_t r = pu_rand(&s);
        if (r % 11u == 0) {
            xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = NAN;
        } else {
            xyz[3 * i] = (float)((int)(r % 40001u) - 20000) * 0.0625f;
            xyz[3 * i + 1] = (float)((int)(pu_rand(&s) % 40001u) - 20000) * 0.0625f;
            xyz[3 * i + 2] = (float)(pu_rand(&s) % 30001u) * 0.0625f;
        }
        res[i] = (float)(pu_rand(&s) % 200u) * 0.0625f;
        cam[i] = (uint8_t)(pu_rand(&s) & 0x7F);
    }
    for (size_t i = 0; i < (size_t)ns * channels; i++)
        raw[i] = (float)((int)(pu_rand(&s) % 60001u) - 30000);
    if ((np && c3d_set_point_data(f, 0, frames, NULL, 0, xyz, res, cam) != C3D_OK) ||
        (ns && channels && c3d_set_analog_raw(f, 0, ns, NULL, 0, raw) != C3D_OK))
        abort();
    c3d_save_options so;
    memset(&so, 0, sizeof so);
    so.size = sizeof so;
    so.processor = proc;
    so.storage = storage;
    void *out = NULL;
    c3d_error err;
    if (c3d_save_memory(f, &so, &out, size, &err) != C3D_OK) {
        fprintf(stderr, "save: %s\n", err.message ? err.message : "?");
        abort();
    }
    uint8_t *copy = malloc(*size);
    if (!copy) abort();
    memcpy(copy, out, *size);
    c3d_free(out);
    c3d_close(f);
    free(xyz);
    free(res);
    free(cam);
    free(raw);
    return copy;
}

static inline int pu_is_c3d_name(const char *name)
{
    size_t n = strlen(name);
    if (n < 4) return 0;
    const char *e = name + n - 4;
    return e[0] == '.' && (e[1] | 0x20) == 'c' && e[2] == '3' && (e[3] | 0x20) == 'd';
}

static inline uint8_t *pu_read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = malloc(n > 0 ? (size_t)n : 1u);
    if (b && n > 0 && fread(b, 1, (size_t)n, f) != (size_t)n) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *size = n > 0 ? (size_t)n : 0;
    return b;
}

/* Every sample file (sub-folders of the samples directory); 0 if none. */
static inline size_t pu_add_samples(pu_files *fs)
{
    size_t added = 0;
    DIR *top = opendir(samples_dir());
    if (top == NULL) return 0;
    struct dirent *d;
    while ((d = readdir(top)) != NULL) {
        if (d->d_name[0] == '.') continue;
        char sub[1024];
        snprintf(sub, sizeof sub, "%s/%s", samples_dir(), d->d_name);
        DIR *dir = opendir(sub);
        if (dir == NULL) continue;
        struct dirent *e;
        while ((e = readdir(dir)) != NULL) {
            if (!pu_is_c3d_name(e->d_name)) continue;
            char path[2048], name[600];
            snprintf(path, sizeof path, "%s/%s", sub, e->d_name);
            snprintf(name, sizeof name, "%s/%s", d->d_name, e->d_name);
            size_t size;
            uint8_t *b = pu_read_file(path, &size);
            if (b) {
                pu_add(fs, name, b, size);
                added++;
            }
        }
        closedir(dir);
    }
    closedir(top);
    return added;
}

/* ---- doors -------------------------------------------------------------- */

/* c3d_io over bytes in memory: reads of at most `chunk` bytes (0: any),
 * and a failure at read call `fail_at` (0: never). */
typedef struct pu_io {
    const uint8_t *bytes;
    size_t size, pos, chunk;
    unsigned long reads, fail_at;
} pu_io;

static inline int64_t pu_io_read(void *ctx, void *buf, size_t n)
{
    pu_io *m = ctx;
    if (m->fail_at && ++m->reads >= m->fail_at) return -1;
    if (m->pos >= m->size) return 0;
    size_t left = m->size - m->pos;
    if (n > left) n = left;
    if (m->chunk && n > m->chunk) n = m->chunk;
    memcpy(buf, m->bytes + m->pos, n);
    m->pos += n;
    return (int64_t)n;
}

static inline int pu_io_seek(void *ctx, uint64_t off)
{
    pu_io *m = ctx;
    if (off > m->size) return -1;
    m->pos = (size_t)off;
    return 0;
}

static inline int64_t pu_io_size(void *ctx)
{
    return (int64_t)((pu_io *)ctx)->size;
}

static inline c3d_io pu_io_of(pu_io *m)
{
    c3d_io io = {pu_io_read, pu_io_seek, pu_io_size, m};
    return io;
}

/* A temporary file holding bytes; path filled (free nothing, unlink it). */
static inline int pu_temp_file(const uint8_t *bytes, size_t size, char *path, size_t cap)
{
    const char *dir = getenv("TMPDIR");
    snprintf(path, cap, "%s/c3dperf-XXXXXX", dir && dir[0] ? dir : "/tmp");
    int fd = mkstemp(path);
    if (fd < 0) return -1;
    size_t done = 0;
    while (done < size) {
        ssize_t w = write(fd, bytes + done, size - done);
        if (w <= 0) {
            close(fd);
            unlink(path);
            return -1;
        }
        done += (size_t)w;
    }
    close(fd);
    return 0;
}

/* ---- comparisons -------------------------------------------------------- */

static inline int pu_same(const void *a, const void *b, size_t n)
{
    if (n == 0) return 1;
    if (a == NULL || b == NULL) return a == b;
    return memcmp(a, b, n) == 0;
}

/* Every array and diagnostic of two handles, bit for bit. */
static inline int pu_same_handles(const c3d_file *a, const c3d_file *b, char *why, size_t cap)
{
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    if (memcmp(&ia, &ib, sizeof ia) != 0) {
        snprintf(why, cap, "info differs");
        return 0;
    }
    size_t k = (size_t)ia.frames * ia.points;
    size_t v = (size_t)c3d_analog_samples(a) * ia.analog_channels;
    const char *what = !pu_same(c3d_points(a), c3d_points(b), 12 * k)            ? "points"
                       : !pu_same(c3d_residuals(a), c3d_residuals(b), 4 * k)     ? "residuals"
                       : !pu_same(c3d_cameras(a), c3d_cameras(b), k)             ? "cameras"
                       : !pu_same(c3d_point_word4(a), c3d_point_word4(b), 4 * k) ? "word4"
                       : !pu_same(c3d_analog_raw(a), c3d_analog_raw(b), 4 * v)   ? "analog raw"
                       : !pu_same(c3d_analog_physical(a), c3d_analog_physical(b), 8 * v)
                           ? "analog physical"
                           : NULL;
    if (what) {
        snprintf(why, cap, "%s differ", what);
        return 0;
    }
    size_t nd = c3d_diagnostic_count(a);
    if (nd != c3d_diagnostic_count(b)) {
        snprintf(why, cap, "%zu vs %zu diagnostics", nd, c3d_diagnostic_count(b));
        return 0;
    }
    for (size_t i = 0; i < nd; i++) {
        c3d_diagnostic da, db;
        c3d_diagnostic_at(a, i, &da);
        c3d_diagnostic_at(b, i, &db);
        if (da.code != db.code || da.offset != db.offset || strcmp(da.message, db.message)) {
            snprintf(why, cap, "diagnostic %zu differs: %s / %s", i, da.message, db.message);
            return 0;
        }
    }
    return 1;
}

#endif
