/* bench_decode FILE [REPEAT [THREADS [path|memory]]]: median time of
 * c3d_open_* + full decode + c3d_close, against memcpy of the file's bytes;
 * peak resident memory against the arrays an open hands out (the stored
 * values: no derived array is asked for). */
#include "bench_util.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_decode FILE [REPEAT [THREADS [path|memory]]]\n");
        return 2;
    }
    const char *path = argv[1];
    int repeat = argc > 2 ? atoi(argv[2]) : 5;
    unsigned threads = argc > 3 ? (unsigned)atoi(argv[3]) : 1;
    int memory = argc > 4 && strcmp(argv[4], "memory") == 0;
    if (repeat < 1 || repeat > 64) repeat = 5;
    size_t size = (size_t)bu_file_size(path);
    uint8_t *bytes = memory ? bu_load(path, &size) : NULL;
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.threads = threads;
    double t[64], ct[64];
    c3d_info info;
    bu_reset_peak();
    for (int i = 0; i < repeat; i++) {
        c3d_file *f;
        c3d_error err;
        double t0 = bu_now(), c0 = bu_cpu();
        c3d_status st =
            memory ? c3d_open_memory(&f, bytes, size, &o, &err) : c3d_open_path(&f, path, &o, &err);
        if (st != C3D_OK) bu_fail(path, st, &err);
        c3d_file_info(f, &info);
        c3d_close(f);
        t[i] = bu_now() - t0;
        ct[i] = bu_cpu() - c0;
    }
    double peak = bu_peak_mb();
    double ms = bu_median(t, repeat) * 1e3, cms = bu_median(ct, repeat) * 1e3, ccopy;
    free(bytes);
    double copy = bu_memcpy_cpu(size, repeat, &ccopy) * 1e3;
    ccopy *= 1e3;
    printf("file %s\nbytes %zu\nfrom %s\nthreads %u\ndecode_ms %.3f\ndecode_MBps %.1f\n"
           "memcpy_ms %.3f\nmemcpy_MBps %.1f\nratio_to_memcpy %.4f\narrays_MB %.1f\n"
           "peak_rss_MB %.1f\npeak_minus_arrays_MB %.1f\ndecode_cpu_ms %.3f\nmemcpy_cpu_ms %.3f\n"
           "ratio_cpu %.4f\n",
           path, size, memory ? "memory" : "path", threads, ms, (double)size / ms / 1e3, copy,
           (double)size / copy / 1e3, copy / ms, bu_arrays_mb(&info, 0), peak,
           peak - bu_arrays_mb(&info, 0), cms, ccopy, ccopy / cms);
    return 0;
}
