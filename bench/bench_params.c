/* bench_params FILE [REPEAT]: median time of an open for the header and
 * parameters only (C3D_OPEN_PARAMS_ONLY), which must not depend on the
 * size of the data section. */
#include "bench_util.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_params FILE [REPEAT]\n");
        return 2;
    }
    int repeat = argc > 2 ? atoi(argv[2]) : 51;
    if (repeat < 1 || repeat > 64) repeat = 51;
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.flags = C3D_OPEN_PARAMS_ONLY;
    double t[64];
    bu_reset_peak();
    for (int i = 0; i < repeat; i++) {
        c3d_file *f;
        c3d_error err;
        double t0 = bu_now();
        c3d_status st = c3d_open_path(&f, argv[1], &o, &err);
        if (st != C3D_OK) bu_fail(argv[1], st, &err);
        c3d_close(f);
        t[i] = bu_now() - t0;
    }
    printf("file %s\nbytes %llu\nparams_only_ms %.4f\npeak_rss_MB %.1f\n", argv[1],
           (unsigned long long)bu_file_size(argv[1]), bu_median(t, repeat) * 1e3, bu_peak_mb());
    return 0;
}
