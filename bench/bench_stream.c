/* bench_stream FILE: a stream read frame by frame, every point and
 * channel (coordinates, residuals, physical analog values); the time and
 * the peak resident memory, which must not grow with the file. */
#include "bench_util.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: bench_stream FILE\n");
        return 2;
    }
    bu_reset_peak();
    double t0 = bu_now();
    c3d_stream *s;
    c3d_error err;
    c3d_status st = c3d_stream_open_path(&s, argv[1], NULL, &err);
    if (st != C3D_OK) bu_fail(argv[1], st, &err);
    c3d_info in;
    c3d_stream_info(s, &in);
    float *xyz = malloc((3u * in.points + 1) * sizeof *xyz);
    float *res = malloc((in.points + 1u) * sizeof *res);
    double *phys = malloc(((size_t)in.samples_per_frame * in.analog_channels + 1) * sizeof *phys);
    double sum = 0;
    for (uint32_t fr = 0; fr < in.frames; fr++) {
        st = c3d_stream_read(s, fr, 1, NULL, 0, NULL, 0,
                             &(c3d_stream_out){.xyz = xyz, .residual = res, .analog_phys = phys});
        if (st != C3D_OK) bu_fail("read", st, NULL);
        if (in.analog_channels) sum += phys[0];
    }
    c3d_stream_close(s);
    double ms = (bu_now() - t0) * 1e3;
    uint64_t size = bu_file_size(argv[1]);
    printf("file %s\nbytes %llu\nframes %u\nstream_ms %.3f\nstream_MBps %.1f\npeak_rss_MB %.1f\n"
           "checksum %.6g\n",
           argv[1], (unsigned long long)size, in.frames, ms, (double)size / ms / 1e3, bu_peak_mb(),
           sum);
    free(xyz);
    free(res);
    free(phys);
    return 0;
}
