/*
 * Corpus test helpers: checks, file loading, the three open doors.
 */
#include "corpus.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int corpus_fail(corpus_ctx *cx, const char *file, int line, const char *fmt, ...)
{
    cx->failures++;
    cx->file_failures++;
    if (cx->quiet_after > 0 && cx->file_failures > cx->quiet_after) {
        if (cx->file_failures == cx->quiet_after + 1)
            fprintf(stderr, "FAIL [%s] ... further failures for this file not shown\n",
                    cx->where ? cx->where : "-");
        return 0;
    }
    const char *base = strrchr(file, '/');
    fprintf(stderr, "FAIL [%s] %s:%d: ", cx->where ? cx->where : "-", base ? base + 1 : file, line);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 0;
}

int corpus_eq_u(corpus_ctx *cx, const char *file, int line, const char *what,
                unsigned long long got, unsigned long long expected)
{
    cx->checks++;
    if (got == expected) return 1;
    return corpus_fail(cx, file, line, "%s: got %llu, expected %llu", what, got, expected);
}

int corpus_eq_i(corpus_ctx *cx, const char *file, int line, const char *what, long long got,
                long long expected)
{
    cx->checks++;
    if (got == expected) return 1;
    return corpus_fail(cx, file, line, "%s: got %lld, expected %lld", what, got, expected);
}

int corpus_near(corpus_ctx *cx, const char *file, int line, const char *what, double got,
                double expected, double tol)
{
    cx->checks++;
    if (isnan(expected)) {
        if (isnan(got)) return 1;
        return corpus_fail(cx, file, line, "%s: got %.17g, expected NaN", what, got);
    }
    if (fabs(got - expected) <= tol) return 1;
    return corpus_fail(cx, file, line, "%s: got %.17g, expected %.17g (tol %g)", what, got,
                       expected, tol);
}

int corpus_eq_str(corpus_ctx *cx, const char *file, int line, const char *what, const char *got,
                  const char *expected)
{
    cx->checks++;
    if (got != NULL && expected != NULL && strcmp(got, expected) == 0) return 1;
    return corpus_fail(cx, file, line, "%s: got \"%s\", expected \"%s\"", what,
                       got ? got : "(null)", expected ? expected : "(null)");
}

void corpus_set_file(corpus_ctx *cx, const char *rel)
{
    cx->where = rel;
    cx->file_failures = 0;
}

char *corpus_path(const corpus_ctx *cx, const char *rel, char *buf, size_t size)
{
    snprintf(buf, size, "%s/%s", cx->dir, rel);
    return buf;
}

uint8_t *corpus_read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) return NULL;
    uint8_t *buf = NULL;
    size_t len = 0, cap = 0;
    for (;;) {
        if (len == cap) {
            size_t ncap = cap ? cap * 2 : 65536;
            uint8_t *nb = realloc(buf, ncap);
            if (nb == NULL) {
                free(buf);
                fclose(fp);
                return NULL;
            }
            buf = nb;
            cap = ncap;
        }
        size_t n = fread(buf + len, 1, cap - len, fp);
        len += n;
        if (n == 0) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        return NULL;
    }
    *size = len;
    return buf;
}

c3d_status corpus_open_path(const char *path, unsigned flags, c3d_file **out, c3d_error *err)
{
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = flags;
    memset(err, 0, sizeof *err);
    *out = NULL;
    return c3d_open_path(out, path, &opt, err);
}

c3d_status corpus_open_memory(const uint8_t *bytes, size_t size, unsigned flags, c3d_file **out,
                              c3d_error *err)
{
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = flags;
    memset(err, 0, sizeof *err);
    *out = NULL;
    return c3d_open_memory(out, bytes, size, &opt, err);
}

typedef struct mem_io {
    const uint8_t *bytes;
    size_t size;
    size_t pos;
    size_t chunk;
} mem_io;

static int64_t mem_read(void *ctx, void *buf, size_t n)
{
    mem_io *m = ctx;
    if (m->pos >= m->size) return 0;
    size_t left = m->size - m->pos;
    if (n > left) n = left;
    if (m->chunk > 0 && n > m->chunk) n = m->chunk;
    memcpy(buf, m->bytes + m->pos, n);
    m->pos += n;
    return (int64_t)n;
}

static int mem_seek(void *ctx, uint64_t offset)
{
    mem_io *m = ctx;
    if (offset > m->size) return -1;
    m->pos = (size_t)offset;
    return 0;
}

static int64_t mem_size(void *ctx)
{
    const mem_io *m = ctx;
    return (int64_t)m->size;
}

c3d_status corpus_open_io(const uint8_t *bytes, size_t size, size_t chunk, unsigned flags,
                          c3d_file **out, c3d_error *err)
{
    mem_io m = {bytes, size, 0, chunk};
    c3d_io io;
    io.read = mem_read;
    io.seek = mem_seek;
    io.size = mem_size;
    io.ctx = &m;
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = flags;
    memset(err, 0, sizeof *err);
    *out = NULL;
    return c3d_open_io(out, &io, &opt, err);
}

c3d_file *corpus_open(corpus_ctx *cx, const char *rel, unsigned flags)
{
    char path[4096];
    c3d_file *f = NULL;
    c3d_error err;
    corpus_path(cx, rel, path, sizeof path);
    c3d_status st = corpus_open_path(path, flags, &f, &err);
    cx->checks++;
    if (st != C3D_OK || f == NULL) {
        CX_FAIL(cx, "open failed: %s (status %d) \"%s\" at offset %llu param \"%s\"",
                c3d_strerror(st), (int)st, err.message ? err.message : "(null)",
                (unsigned long long)err.offset, err.param);
        c3d_close(f);
        return NULL;
    }
    return f;
}

size_t corpus_diag_count(const c3d_file *f, c3d_diagnostic_code code)
{
    size_t n = 0, total = c3d_diagnostic_count(f);
    for (size_t i = 0; i < total; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK && d.code == code) n++;
    }
    return n;
}

const char *corpus_diag_name(int code)
{
    switch (code) {
    case C3D_DIAG_HEADER_MISMATCH: return "HEADER_MISMATCH";
    case C3D_DIAG_PARAM_BLOCKS: return "PARAM_BLOCKS";
    case C3D_DIAG_PARAM_RECORD: return "PARAM_RECORD";
    case C3D_DIAG_PARAM_ORPHAN: return "PARAM_ORPHAN";
    case C3D_DIAG_MISSING_PARAM: return "MISSING_PARAM";
    case C3D_DIAG_BAD_VALUE: return "BAD_VALUE";
    case C3D_DIAG_TRUNCATED_DATA: return "TRUNCATED_DATA";
    case C3D_DIAG_LABEL_GENERATED: return "LABEL_GENERATED";
    case C3D_DIAG_EVENTS: return "EVENTS";
    case C3D_DIAG_DATA_VALUE: return "DATA_VALUE";
    case C3D_DIAG_DUPLICATE: return "DUPLICATE";
    default: return "?";
    }
}

void corpus_print_diags(const c3d_file *f)
{
    size_t total = c3d_diagnostic_count(f);
    for (size_t i = 0; i < total; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK)
            fprintf(stderr, "      diag %s @%llu: %s\n", corpus_diag_name((int)d.code),
                    (unsigned long long)d.offset, d.message ? d.message : "(null)");
    }
}
