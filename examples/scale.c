/* scale.c: analog scale factors changed without touching the physical values
 * (or on purpose changing them), the audit of a file's scaling, and raw
 * counts rebuilt for pre-scaled float data.
 * Usage: scale FILE (the example file of mkexample). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "scale: FAILED: %s\n", what);
        exit(1);
    }
}

static double *copy_physical(const c3d_file *f, size_t n)
{
    double *copy = malloc(n * sizeof *copy);
    require(copy != NULL, "malloc");
    memcpy(copy, c3d_analog_physical(f), n * sizeof *copy);
    return copy;
}

/* A float copy of f whose samples are the physical values themselves
 * (SCALE 1, OFFSET 0, GEN_SCALE 1): what many exporters write. */
static c3d_file *prescaled_copy(const c3d_file *f, size_t n)
{
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.storage = C3D_STORAGE_FLOAT;
    void *bytes;
    size_t size;
    c3d_file *g;
    require(c3d_save_memory(f, &so, &bytes, &size, NULL) == C3D_OK, "save as float");
    require(c3d_open_memory(&g, bytes, size, NULL, NULL) == C3D_OK, "reopen");
    c3d_free(bytes);
    float *values = malloc(n * sizeof *values);
    require(values != NULL, "malloc");
    require(c3d_copy_analog_physical_f32(g, 0, c3d_analog_samples(g), NULL, 0, values) == C3D_OK,
            "physical values");
    for (size_t c = 0; c < 2; c++) {
        require(c3d_set_channel_scale(g, c, 1.0, C3D_SCALE_RESCALE, NULL) == C3D_OK &&
                    c3d_set_channel_offset(g, c, 0.0, C3D_SCALE_RESCALE, NULL) == C3D_OK,
                "unit scale");
    }
    require(c3d_set_gen_scale(g, 1.0, C3D_SCALE_RESCALE, NULL) == C3D_OK, "GEN_SCALE 1");
    require(c3d_set_analog_raw(g, 0, c3d_analog_samples(g), NULL, 0, values) == C3D_OK, "samples");
    free(values);
    return g;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: scale FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    size_t n = (size_t)c3d_analog_samples(f) * 2; /* 2 channels */
    c3d_channel_scaling cs;
    require(c3d_analog_scaling(f, 0, &cs) == C3D_OK, "scaling");
    printf("%s: %g %s per count, %d bits\n", cs.label, cs.factor, cs.unit, cs.bits);
    require(cs.factor == 1.0 && cs.bits == 16 && cs.format == C3D_ANALOG_SIGNED, "FZ1 scaling");

    /* GEN_SCALE 0.5 -> 0.25 keeping every physical value: SCALE doubles. */
    double *before = copy_physical(f, n);
    size_t inexact;
    require(c3d_set_gen_scale(f, 0.25, C3D_SCALE_KEEP_PHYSICAL, &inexact) == C3D_OK && inexact == 0,
            "gen scale");
    require(memcmp(before, c3d_analog_physical(f), n * sizeof *before) == 0, "kept");
    c3d_analog_scaling(f, 0, &cs);
    require(cs.scale == 4.0 && cs.gen_scale == 0.25, "compensated SCALE");

    /* EMG1's OFFSET 2048 -> 2000: the raw counts move by -48. */
    require(c3d_set_channel_offset(f, 1, 2000, C3D_SCALE_KEEP_PHYSICAL, &inexact) == C3D_OK &&
                inexact == 0,
            "offset");
    for (size_t s = 0; s < n / 2; s++)
        require(c3d_analog_raw(f)[2 * s + 1] == 2048 + 3.0f * (float)(s % 7) - 48, "moved");
    require(memcmp(before, c3d_analog_physical(f), n * sizeof *before) == 0, "kept");

    /* A corrected calibration: FZ1's SCALE 4 -> 6 changes its values by 1.5. */
    require(c3d_set_channel_scale(f, 0, 6.0, C3D_SCALE_RESCALE, NULL) == C3D_OK, "rescale");
    for (size_t s = 0; s < n / 2; s++)
        require(c3d_analog_physical(f)[2 * s] == 1.5 * before[2 * s], "rescaled");

    /* EMG1 at 2^-10 V per count: its values are exact in float (below). */
    require(c3d_set_channel_scale(f, 1, 1.0 / 1024, C3D_SCALE_RESCALE, NULL) == C3D_OK, "EMG1");

    /* Pre-scaled float data: the audit says so and EMG1's counts come back
     * (FZ1's values are whole numbers already: nothing to rebuild). */
    c3d_file *g = prescaled_copy(f, n);
    c3d_finding *findings;
    size_t count;
    require(c3d_audit(g, &findings, &count) == C3D_OK, "audit");
    int prescaled = 0, recoverable = 0;
    for (size_t i = 0; i < count; i++) {
        printf("%s channel %ld: %s\n", c3d_audit_name(findings[i].code), findings[i].channel,
               findings[i].message);
        prescaled |= findings[i].code == C3D_AUDIT_PRESCALED;
        recoverable |= findings[i].code == C3D_AUDIT_RAW_RECOVERABLE && findings[i].channel == 1;
    }
    c3d_free(findings);
    require(prescaled && recoverable, "PRESCALED and EMG1 RAW_RECOVERABLE found");
    double *pre = copy_physical(g, n);
    size_t rebuilt;
    require(c3d_reconstruct_raw(g, &rebuilt) == C3D_OK, "reconstruct");
    require(rebuilt == 1, "one channel rebuilt");
    for (size_t s = 0; s < n / 2; s++) {
        float emg_count = c3d_analog_raw(g)[2 * s + 1];
        require(emg_count == floorf(emg_count), "EMG1 counts are integers");
    }
    for (size_t i = 0; i < n; i++)
        require(c3d_analog_physical(g)[i] == pre[i], "reconstruct keeps every value");
    c3d_close(g);

    /* The same data planned for integer storage, then converted. */
    g = prescaled_copy(f, n);
    c3d_int_analog plan[2];
    require(c3d_plan_int_analog(g, plan) == C3D_OK, "plan");
    double worst = fmax(plan[0].max_error, plan[1].max_error);
    for (size_t c = 0; c < 2; c++)
        printf("channel %zu: OFFSET %g SCALE %g, max error %g%s\n", c, plan[c].offset,
               plan[c].scale, plan[c].max_error, plan[c].exact ? " (exact)" : "");
    require(c3d_make_int_analog(g, worst, &err) == C3D_OK, "make int");
    for (size_t i = 0; i < n; i++) {
        float r = c3d_analog_raw(g)[i];
        require(r == floorf(r) && fabs(r) <= 32768, "16-bit counts");
        require(fabs(c3d_analog_physical(g)[i] - pre[i]) <= worst, "within the plan's error");
    }
    c3d_close(g);
    free(pre);
    free(before);
    c3d_close(f);
    puts("scale: ok");
    return 0;
}
