/*
 * Shared helpers of the bench/ programs: a clock, medians, peak resident
 * memory, buffers that page faults do not slow down, a memcpy baseline.
 * The programs print `key value` lines; they are run by `make bench`
 * (bench/run.sh) and never by the test suite.
 */
#ifndef C3D_BENCH_UTIL_H
#define C3D_BENCH_UTIL_H

#define _POSIX_C_SOURCE 200809L
#if defined(__linux__)
#define _DEFAULT_SOURCE
#endif

#include "c3d.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

static inline double bu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* CPU time of the process (all its threads), seconds: less disturbed than
 * wall time when other work shares the cores. */
static inline double bu_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static inline int bu_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static inline double bu_median(double *t, int n)
{
    qsort(t, (size_t)n, sizeof *t, bu_cmp);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Peak resident memory: VmHWM, reset by writing 5 to /proc/self/clear_refs. */
static inline void bu_reset_peak(void)
{
    FILE *f = fopen("/proc/self/clear_refs", "w");
    if (f) {
        fputs("5", f);
        fclose(f);
    }
}

static inline double bu_peak_mb(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    if (f) {
        while (fgets(line, sizeof line, f)) {
            unsigned long kb;
            if (sscanf(line, "VmHWM: %lu kB", &kb) == 1) {
                fclose(f);
                return (double)kb * 1024.0 / 1e6;
            }
        }
        fclose(f);
    }
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? (double)ru.ru_maxrss * 1024.0 / 1e6 : 0.0;
}

/* A buffer on a huge-page boundary with huge pages asked for (what the
 * library's default allocator does for its arrays), touched. */
static inline void *bu_buffer(size_t n)
{
    const size_t huge = (size_t)2 << 20;
    size_t whole = (n + huge - 1) / huge * huge;
    void *p = NULL;
    if (posix_memalign(&p, huge, whole ? whole : huge) != 0) return NULL;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, whole ? whole : huge, MADV_HUGEPAGE);
#endif
    memset(p, 0, n);
    return p;
}

static inline uint8_t *bu_load(const char *path, size_t *size)
{
    struct stat sb;
    FILE *f = fopen(path, "rb");
    if (!f || fstat(fileno(f), &sb) != 0) {
        fprintf(stderr, "%s: %s\n", path, strerror(errno));
        exit(1);
    }
    *size = (size_t)sb.st_size;
    uint8_t *b = bu_buffer(*size);
    if (!b || fread(b, 1, *size, f) != *size) {
        fprintf(stderr, "%s: cannot read\n", path);
        exit(1);
    }
    fclose(f);
    return b;
}

static inline uint64_t bu_file_size(const char *path)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        fprintf(stderr, "%s: %s\n", path, strerror(errno));
        exit(1);
    }
    return (uint64_t)sb.st_size;
}

/* Median time of memcpy of n bytes between two buffers already touched
 * (wall; *cpu, when not NULL, gets the median CPU time). */
static inline double bu_memcpy_cpu(size_t n, int repeat, double *cpu)
{
    uint8_t *a = bu_buffer(n), *b = bu_buffer(n);
    double t[64], c[64];
    if (!a || !b) {
        fprintf(stderr, "out of memory\n");
        exit(1);
    }
    memset(a, 7, n);
    for (int i = 0; i < repeat && i < 64; i++) {
        double t0 = bu_now(), c0 = bu_cpu();
        memcpy(b, a, n);
        t[i] = bu_now() - t0;
        c[i] = bu_cpu() - c0;
    }
    volatile uint8_t sink = b[n / 2];
    (void)sink;
    free(a);
    free(b);
    if (cpu) *cpu = bu_median(c, repeat < 64 ? repeat : 64);
    return bu_median(t, repeat < 64 ? repeat : 64);
}

static inline double bu_memcpy_s(size_t n, int repeat)
{
    return bu_memcpy_cpu(n, repeat, NULL);
}

static inline void bu_fail(const char *what, c3d_status st, const c3d_error *err)
{
    fprintf(stderr, "%s: %s (%s)\n", what, c3d_strerror(st),
            err && err->message ? err->message : "");
    exit(1);
}

/* Bytes of the arrays a full open decodes: points (12), residuals (4),
 * fourth words (4), cameras (1) per point; raw (4) and physical (8) per
 * analog value. */
/* What an open hands out: xyz and the fourth word per point entry (16
 * bytes), the raw float per sample (4); with_physical adds the physical
 * doubles (8 a sample) that c3d_analog_physical makes on request. */
static inline double bu_arrays_mb(const c3d_info *in, int with_physical)
{
    double pts = (double)in->frames * in->points;
    double vals = (double)in->frames * in->samples_per_frame * in->analog_channels;
    return (pts * 16.0 + vals * (with_physical ? 12.0 : 4.0)) / 1e6;
}

#endif
