/* bench_write FILE ENCODING [REPEAT]: median time of c3d_save_memory (and
 * of c3d_save_path, with its fsync, to FILE.bench-save, removed after) of
 * the opened file in ENCODING (intel-float, dec-int, ...), against memcpy of
 * the bytes written. */
#include "bench_util.h"

#include <unistd.h>

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: bench_write FILE PROC-STORAGE [REPEAT]\n");
        return 2;
    }
    const char *path = argv[1], *enc = argv[2];
    int repeat = argc > 3 ? atoi(argv[3]) : 5;
    if (repeat < 1 || repeat > 64) repeat = 5;
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.processor = strncmp(enc, "dec", 3) == 0    ? C3D_PROC_DEC
                   : strncmp(enc, "mips", 4) == 0 ? C3D_PROC_MIPS
                                                  : C3D_PROC_INTEL;
    so.storage = strstr(enc, "-int") ? C3D_STORAGE_INT : C3D_STORAGE_FLOAT;
    c3d_file *f;
    c3d_error err;
    c3d_status st = c3d_open_path(&f, path, NULL, &err);
    if (st != C3D_OK) bu_fail(path, st, &err);
    double t[64], tp[64];
    size_t size = 0;
    char out[4096];
    snprintf(out, sizeof out, "%s.bench-save", path);
    for (int i = 0; i < repeat; i++) {
        void *buf;
        double t0 = bu_now();
        st = c3d_save_memory(f, &so, &buf, &size, &err);
        if (st != C3D_OK) bu_fail("save", st, &err);
        c3d_free(buf);
        t[i] = bu_now() - t0;
        t0 = bu_now();
        st = c3d_save_path(f, out, &so, &err);
        if (st != C3D_OK) bu_fail("save_path", st, &err);
        tp[i] = bu_now() - t0;
    }
    unlink(out);
    c3d_close(f);
    double ms = bu_median(t, repeat) * 1e3, pms = bu_median(tp, repeat) * 1e3;
    double copy = bu_memcpy_s(size, repeat) * 1e3;
    printf("file %s\nencoding %s\nbytes %zu\nwrite_ms %.3f\nwrite_MBps %.1f\nsave_path_ms %.3f\n"
           "memcpy_ms %.3f\nratio_to_memcpy %.4f\n",
           path, enc, size, ms, (double)size / ms / 1e3, pms, copy, copy / ms);
    return 0;
}
