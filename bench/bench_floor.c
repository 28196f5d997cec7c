/* bench_floor FILE [REPEAT]: what a full open of FILE through the path
 * door cannot go below on this machine: reading the file with pread in
 * 1 MiB chunks (what c3d_open_path does), and the system handing out the
 * size of the arrays of an open plus its physical values in fresh memory (huge pages asked for, as the
 * library's default allocator does; one byte written per 4 KiB, so the
 * time is the kernel zeroing pages), against memcpy of the file's bytes;
 * and how memory bandwidth grows from one thread to two (memset of the
 * arrays' size, already touched, split in halves). */
#include "bench_util.h"

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

typedef struct half {
    uint8_t *p;
    size_t n;
} half;

static void *fill(void *arg)
{
    half *h = arg;
    memset(h->p, 0x5A, h->n);
    return NULL;
}

/* Median wall time of memset of n bytes with one or two threads. */
static double memset_s(uint8_t *p, size_t n, int threads, int repeat)
{
    double t[64];
    for (int i = 0; i < repeat; i++) {
        half h[2] = {{p, threads == 2 ? n / 2 : n}, {p + n / 2, n - n / 2}};
        pthread_t th;
        double t0 = bu_now();
        if (threads == 2 && pthread_create(&th, NULL, fill, &h[1]) == 0) {
            fill(&h[0]);
            pthread_join(th, NULL);
        } else {
            h[0].n = n;
            fill(&h[0]);
        }
        t[i] = bu_now() - t0;
    }
    return bu_median(t, repeat);
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_floor FILE [REPEAT]\n");
        return 2;
    }
    const char *path = argv[1];
    int repeat = argc > 2 ? atoi(argv[2]) : 5;
    if (repeat < 1 || repeat > 64) repeat = 5;
    c3d_file *f;
    c3d_error err;
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.flags = C3D_OPEN_PARAMS_ONLY;
    c3d_status st = c3d_open_path(&f, path, &o, &err);
    if (st != C3D_OK) bu_fail(path, st, &err);
    c3d_info in;
    c3d_file_info(f, &in);
    c3d_close(f);
    size_t arrays = (size_t)(bu_arrays_mb(&in, 1) * 1e6);
    size_t size = (size_t)bu_file_size(path), chunk = (size_t)1 << 20;
    uint8_t *buf = bu_buffer(chunk);
    double tr[64], tz[64];
    for (int i = 0; i < repeat; i++) {
        int fd = open(path, O_RDONLY);
        if (fd < 0 || !buf) {
            fprintf(stderr, "%s: cannot read\n", path);
            return 1;
        }
        double t0 = bu_now();
        for (size_t off = 0; off < size; off += chunk)
            if (pread(fd, buf, chunk, (off_t)off) < 0) {
                fprintf(stderr, "%s: read error\n", path);
                return 1;
            }
        tr[i] = bu_now() - t0;
        close(fd);
        t0 = bu_now();
        const size_t huge = (size_t)2 << 20;
        void *p = NULL;
        size_t whole = (arrays + huge - 1) / huge * huge;
        if (posix_memalign(&p, huge, whole ? whole : huge) != 0) {
            fprintf(stderr, "out of memory\n");
            return 1;
        }
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, whole ? whole : huge, MADV_HUGEPAGE);
#endif
        for (size_t k = 0; k < arrays; k += 4096) ((volatile uint8_t *)p)[k] = 1;
        free(p);
        tz[i] = bu_now() - t0;
    }
    free(buf);
    double r = bu_median(tr, repeat) * 1e3, z = bu_median(tz, repeat) * 1e3;
    double c = bu_memcpy_s(size, repeat) * 1e3;
    uint8_t *big = bu_buffer(arrays);
    double m1 = big ? memset_s(big, arrays, 1, repeat) * 1e3 : 0.0;
    double m2 = big ? memset_s(big, arrays, 2, repeat) * 1e3 : 0.0;
    free(big);
    printf("memset_1_thread_ms %.3f\nmemset_2_threads_ms %.3f\nmemset_speedup %.3f\n", m1, m2,
           m2 > 0 ? m1 / m2 : 0.0);
    printf(
        "file %s\nbytes %zu\npread_ms %.3f\npread_MBps %.1f\narrays_MB %.1f\nfresh_arrays_ms %.3f\n"
        "fresh_MBps %.1f\nmemcpy_ms %.3f\nfloor_ratio_to_memcpy %.4f\n",
        path, size, r, (double)size / r / 1e3, (double)arrays / 1e6, z, (double)arrays / z / 1e3, c,
        c / (r + z));
    return 0;
}
