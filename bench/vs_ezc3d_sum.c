/* vs_ezc3d_sum FILE: the sums bench/vs_ezc3d.cpp prints for ezc3d, made
 * from libc3d's arrays in the same order (frame, point, x y z; sample,
 * channel), so bench/vs_ezc3d.sh can check that both read the same values.
 * Points must match exactly (both widen the stored float to double).
 * ezc3d's analog value is (raw - |OFFSET|) * SCALE * GEN_SCALE with the
 * subtraction in float, so beside the spec's sum this prints one made from
 * libc3d's raw samples by that rule: that one must match exactly. */
#include "bench_util.h"

#include <math.h>

typedef struct sums {
    double point_sum;
    size_t point_nan;
    double analog_sum;
    double analog_sum_ezc3d_rule;
} sums;

static void sum_points(const float *xyz, size_t n, sums *s)
{
    for (size_t i = 0; i < n; i++) {
        if (isnan(xyz[i]))
            s->point_nan++;
        else
            s->point_sum += (double)xyz[i];
    }
}

static void sum_analog(const double *v, size_t n, sums *s)
{
    for (size_t i = 0; i < n; i++) s->analog_sum += v[i];
}

/* ezc3d drops the sign of ANALOG:OFFSET and subtracts it from the float
 * sample in float arithmetic, then multiplies by SCALE and GEN_SCALE. */
static int sum_analog_ezc3d_rule(const c3d_file *f, const float *raw, uint64_t nsamples, size_t nch,
                                 sums *s)
{
    float *offset = malloc(nch * sizeof *offset);
    double *scale = malloc(nch * sizeof *scale);
    double gen = 1.0;
    int ok = offset && scale;
    for (size_t c = 0; ok && c < nch; c++) {
        c3d_channel_scaling sc;
        ok = c3d_analog_scaling(f, c, &sc) == C3D_OK;
        if (!ok) break;
        offset[c] = (float)fabs(sc.offset);
        scale[c] = sc.scale;
        gen = sc.gen_scale;
    }
    for (uint64_t i = 0; ok && i < nsamples; i++)
        for (size_t c = 0; c < nch; c++)
            s->analog_sum_ezc3d_rule += (double)(raw[i * nch + c] - offset[c]) * scale[c] * gen;
    free(offset);
    free(scale);
    return ok;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: vs_ezc3d_sum FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    c3d_status st = c3d_open_path(&f, argv[1], NULL, &err);
    if (st != C3D_OK) bu_fail(argv[1], st, &err);
    st = c3d_prepare(f, C3D_DERIVED_ANALOG_PHYSICAL, &err);
    if (st != C3D_OK) bu_fail(argv[1], st, &err);
    c3d_info info;
    c3d_file_info(f, &info);
    sums s = {0.0, 0, 0.0, 0.0};
    size_t ncoord = (size_t)info.frames * info.points * 3;
    size_t nanalog = (size_t)c3d_analog_samples(f) * info.analog_channels;
    if (ncoord) sum_points(c3d_points(f), ncoord, &s);
    if (nanalog) {
        sum_analog(c3d_analog_physical(f), nanalog, &s);
        if (!sum_analog_ezc3d_rule(f, c3d_analog_raw(f), c3d_analog_samples(f),
                                   info.analog_channels, &s)) {
            fprintf(stderr, "vs_ezc3d_sum: %s: no analog scaling or no memory\n", argv[1]);
            return 1;
        }
    }
    printf("libc3d_frames %u\nlibc3d_points %u\nlibc3d_channels %u\nlibc3d_subframes %u\n"
           "libc3d_point_sum %.17g\nlibc3d_point_nan %zu\nlibc3d_analog_sum %.17g\n"
           "libc3d_analog_sum_ezc3d_rule %.17g\n",
           info.frames, info.points, info.analog_channels, info.samples_per_frame, s.point_sum,
           s.point_nan, s.analog_sum, s.analog_sum_ezc3d_rule);
    c3d_close(f);
    return 0;
}
