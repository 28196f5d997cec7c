/* read_analog.c: analog channels, raw samples as stored, physical values
 * and the scaling between them.  Usage: read_analog FILE (the example file
 * of mkexample). */
#include <c3d.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "read_analog: FAILED: %s\n", what);
        exit(1);
    }
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: read_analog FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    c3d_info info;
    c3d_file_info(f, &info);
    uint64_t samples = c3d_analog_samples(f);    /* frames x samples per frame */
    const float *raw = c3d_analog_raw(f);        /* [samples][channels] */
    const double *phys = c3d_analog_physical(f); /* [samples][channels] */
    size_t nc = info.analog_channels;
    for (size_t c = 0; c < nc; c++) {
        c3d_channel_scaling s;
        c3d_analog_scaling(f, c, &s);
        printf("channel %zu %s (%s) in %s: (raw - %g) * %g * %g\n", c, c3d_analog_label(f, c),
               c3d_analog_description(f, c), c3d_analog_unit(f, c), s.offset, s.scale, s.gen_scale);
    }
    long fz = c3d_analog_index(f, "FZ1");
    require(samples == 40 && nc == 2 && fz == 0 && c3d_analog_index(f, "FZ9") == -1, "channels");
    require(strcmp(c3d_analog_unit(f, 1), "V") == 0, "unit");
    printf("FZ1 at %.4f s: %g N\n", 5 / info.analog_rate, phys[5 * nc + (size_t)fz]);

    /* The example's samples: FZ1 raw 10 s - 50, EMG1 raw 2048 + 3 (s mod 7);
     * OFFSET 0 and 2048, SCALE 2 and 0.001 (floats), GEN_SCALE 0.5. */
    const double scale[2] = {2.0, (double)0.001f}, offset[2] = {0, 2048};
    for (uint64_t s = 0; s < samples; s++) {
        double want_raw[2] = {10.0 * (double)s - 50, 2048 + 3.0 * (double)(s % 7)};
        for (size_t c = 0; c < 2; c++) {
            require(raw[s * nc + c] == want_raw[c], "raw sample");
            require(phys[s * nc + c] == (want_raw[c] - offset[c]) * scale[c] * 0.5,
                    "physical value");
        }
    }
    /* EMG1 alone, samples 8..11 (frame index 2), three ways. */
    uint32_t emg = 1;
    double part[4];
    float part_raw[4], part_f32[4];
    require(c3d_copy_analog_physical(f, 8, 4, &emg, 1, part) == C3D_OK &&
                c3d_copy_analog_raw(f, 8, 4, &emg, 1, part_raw) == C3D_OK &&
                c3d_copy_analog_physical_f32(f, 8, 4, &emg, 1, part_f32) == C3D_OK,
            "copies");
    for (size_t i = 0; i < 4; i++)
        require(part[i] == phys[(8 + i) * nc + 1] && part_raw[i] == raw[(8 + i) * nc + 1] &&
                    part_f32[i] == (float)part[i],
                "copies equal the arrays");
    require(c3d_copy_analog_raw(f, 38, 4, &emg, 1, part_raw) == C3D_ERR_RANGE, "range");
    c3d_close(f);
    puts("read_analog: ok");
    return 0;
}
