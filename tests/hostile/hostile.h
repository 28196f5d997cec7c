/*
 * Support for the hostile-input tests (header-only, no global state): an
 * allocator that counts, caps and fails on demand, the sample files, a
 * per-case time bound.
 */
#ifndef C3D_HOSTILE_H
#define C3D_HOSTILE_H

#include "fuzz_check.h"
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ---- allocator ------------------------------------------------------------ */

typedef struct hz_alloc {
    size_t calls;   /* malloc + realloc calls                              */
    size_t fail_at; /* fail call number fail_at (1-based); 0 = never       */
    size_t cap;     /* refuse a block that would take live bytes past cap; 0 = none */
    size_t failed;  /* calls refused                                       */
    size_t live;    /* blocks not freed                                    */
    size_t live_bytes, peak_bytes;
    size_t bad_frees; /* pointers this allocator did not hand out            */
} hz_alloc;

typedef union hz_head {
    struct {
        unsigned magic;
        size_t size;
    } h;
    max_align_t align;
} hz_head;

#define HZ_MAGIC 0xC3DA110Cu

static inline int hz_refuse(hz_alloc *a, size_t old, size_t n)
{
    a->calls++;
    if ((a->fail_at && a->calls == a->fail_at) ||
        (a->cap && n > old && a->live_bytes - old + n > a->cap)) {
        a->failed++;
        return 1;
    }
    return 0;
}

static inline void hz_account(hz_alloc *a, size_t old, size_t n)
{
    a->live_bytes = a->live_bytes - old + n;
    if (a->live_bytes > a->peak_bytes) a->peak_bytes = a->live_bytes;
}

static inline void *hz_malloc(void *ctx, size_t n)
{
    hz_alloc *a = ctx;
    if (hz_refuse(a, 0, n) || n > SIZE_MAX - sizeof(hz_head)) return NULL;
    hz_head *b = malloc(sizeof *b + n);
    if (b == NULL) return NULL;
    b->h.magic = HZ_MAGIC;
    b->h.size = n;
    a->live++;
    hz_account(a, 0, n);
    return b + 1;
}

static inline void hz_free(void *ctx, void *p)
{
    hz_alloc *a = ctx;
    if (p == NULL) return;
    hz_head *b = (hz_head *)p - 1;
    if (b->h.magic != HZ_MAGIC) {
        a->bad_frees++;
        return;
    }
    b->h.magic = 0;
    a->live--;
    hz_account(a, b->h.size, 0);
    free(b);
}

static inline void *hz_realloc(void *ctx, void *p, size_t n)
{
    hz_alloc *a = ctx;
    if (p == NULL) return hz_malloc(ctx, n);
    hz_head *b = (hz_head *)p - 1;
    if (b->h.magic != HZ_MAGIC) {
        a->bad_frees++;
        return NULL;
    }
    size_t old = b->h.size;
    if (hz_refuse(a, old, n) || n > SIZE_MAX - sizeof(hz_head)) return NULL;
    hz_head *nb = realloc(b, sizeof *nb + n);
    if (nb == NULL) return NULL;
    nb->h.size = n;
    hz_account(a, old, n);
    return nb + 1;
}

static inline c3d_allocator hz_allocator(hz_alloc *a)
{
    c3d_allocator al = {hz_malloc, hz_realloc, hz_free, a};
    return al;
}

/* ---- files ------------------------------------------------------------------ */

static inline uint8_t *hz_read_file(const char *path, size_t *size)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) return NULL;
    uint8_t *b = NULL;
    if (fseek(fp, 0, SEEK_END) == 0) {
        long n = ftell(fp);
        if (n >= 0 && fseek(fp, 0, SEEK_SET) == 0 && (b = malloc((size_t)n + 1)) != NULL) {
            *size = fread(b, 1, (size_t)n, fp);
            if (*size != (size_t)n) {
                free(b);
                b = NULL;
            }
        }
    }
    fclose(fp);
    return b;
}

static inline int hz_have_samples(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

#define HZ_NEED_SAMPLES()                                                                          \
    do {                                                                                           \
        if (!hz_have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());  \
    } while (0)

static inline int hz_is_c3d(const char *name)
{
    size_t n = strlen(name);
    return n > 4 && name[n - 4] == '.' && (name[n - 3] | 0x20) == 'c' && name[n - 2] == '3' &&
           (name[n - 1] | 0x20) == 'd';
}

static inline int hz_cmp(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every *.c3d under dir (recursively), full paths, sorted; append to
 * *list (malloc'd strings).  Returns the new count. */
static inline size_t hz_find_c3d(const char *dir, char ***list, size_t n)
{
    DIR *d = opendir(dir);
    if (d == NULL) return n;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            n = hz_find_c3d(path, list, n);
        } else if (hz_is_c3d(e->d_name)) {
            char **l = realloc(*list, (n + 1) * sizeof *l);
            if (l == NULL) break;
            *list = l;
            l[n] = malloc(strlen(path) + 1);
            if (l[n] == NULL) break;
            memcpy(l[n], path, strlen(path) + 1);
            n++;
        }
    }
    closedir(d);
    if (n > 1) qsort(*list, n, sizeof **list, hz_cmp);
    return n;
}

static inline void hz_free_list(char **list, size_t n)
{
    for (size_t i = 0; i < n; i++) free(list[i]);
    free(list);
}

/* HOSTILE_QUICK set in the environment: the generated files only, no
 * sample files (the valgrind pass in CI; the native and ASan runs read the
 * samples). */
static inline int hz_quick(void)
{
    return getenv("HOSTILE_QUICK") != NULL;
}

/* The path relative to the samples folder, for messages. */
static inline const char *hz_rel(const char *path)
{
    size_t n = strlen(samples_dir());
    return strncmp(path, samples_dir(), n) == 0 && path[n] == '/' ? path + n + 1 : path;
}

/* ---- time bound --------------------------------------------------------------- */

static inline double hz_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static inline void hz_on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "HANG: a case exceeded its time bound (see the last case above)\n";
    ssize_t r = write(2, msg, sizeof msg - 1);
    (void)r;
    _exit(1);
}

/* Seconds a case may take (a hang guard, not a benchmark): 20, or the
 * environment's HOSTILE_CASE_SECONDS (slower under valgrind). */
static inline unsigned hz_case_seconds(void)
{
    const char *e = getenv("HOSTILE_CASE_SECONDS");
    return e != NULL && atoi(e) > 0 ? (unsigned)atoi(e) : 20u;
}

static inline void hz_arm(void)
{
    signal(SIGALRM, hz_on_alarm);
    alarm(hz_case_seconds());
}

static inline void hz_disarm(void)
{
    alarm(0);
}

#endif
