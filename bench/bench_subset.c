/* bench_subset FILE point|channel INDEX [REPEAT [path|memory]]: one point
 * (or one channel) over all frames through a stream, against a full open
 * and decode of the same file through the same door. */
#include "bench_util.h"

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: bench_subset FILE point|channel INDEX [REPEAT [path|memory]]\n");
        return 2;
    }
    const char *path = argv[1];
    int channel = strcmp(argv[2], "channel") == 0;
    uint32_t index = (uint32_t)strtoul(argv[3], NULL, 10);
    int repeat = argc > 4 ? atoi(argv[4]) : 5;
    int memory = argc > 5 && strcmp(argv[5], "memory") == 0;
    if (repeat < 1 || repeat > 64) repeat = 5;
    size_t size = (size_t)bu_file_size(path);
    uint8_t *bytes = memory ? bu_load(path, &size) : NULL;
    double t[64], full[64];
    c3d_info in;
    for (int i = 0; i < repeat; i++) {
        c3d_error err;
        double t0 = bu_now();
        c3d_stream *s;
        c3d_status st = memory ? c3d_stream_open_memory(&s, bytes, size, NULL, &err)
                               : c3d_stream_open_path(&s, path, NULL, &err);
        if (st != C3D_OK) bu_fail(path, st, &err);
        c3d_stream_info(s, &in);
        size_t n = channel ? (size_t)in.frames * in.samples_per_frame : (size_t)in.frames;
        float *xyz = channel ? NULL : malloc(n * 3 * sizeof *xyz + 1);
        double *phys = channel ? malloc(n * sizeof *phys + 1) : NULL;
        st = channel ? c3d_stream_read(s, 0, in.frames, NULL, 0, &index, 1,
                                       &(c3d_stream_out){.analog_phys = phys})
                     : c3d_stream_read(s, 0, in.frames, &index, 1, NULL, 0,
                                       &(c3d_stream_out){.xyz = xyz});
        if (st != C3D_OK) bu_fail("stream read", st, NULL);
        c3d_stream_close(s);
        free(xyz);
        free(phys);
        t[i] = bu_now() - t0;
        c3d_file *f;
        t0 = bu_now();
        st = memory ? c3d_open_memory(&f, bytes, size, NULL, &err)
                    : c3d_open_path(&f, path, NULL, &err);
        if (st != C3D_OK) bu_fail(path, st, &err);
        c3d_close(f);
        full[i] = bu_now() - t0;
    }
    double ms = bu_median(t, repeat) * 1e3, fms = bu_median(full, repeat) * 1e3;
    printf("file %s\nbytes %zu\nfrom %s\nsubset %s %u of %u\nsubset_ms %.3f\nfull_decode_ms %.3f\n"
           "subset_over_full %.4f\n",
           path, size, memory ? "memory" : "path", channel ? "channel" : "point", index,
           channel ? in.analog_channels : in.points, ms, fms, ms / fms);
    free(bytes);
    return 0;
}
