/*
 * mkseeds DIR: writes the small seed files the fuzzers start from (besides
 * the c3d.org samples, which fuzz/run.sh adds at run time): the example in
 * all six encodings and files built with c3dgen for what the example lacks
 * (force plates, unsigned analog, LONG_FRAMES).  Files that hang or crash
 * the library belong in tests/regressions/, not here.
 */
#include "c3dgen.h"
#include "example.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static int write_seed(const char *dir, const char *name, c3dgen *g)
{
    size_t n;
    uint8_t *bytes = c3dgen_build(g, &n);
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int r = c3dgen_write_file(path, bytes, n);
    if (r != 0) fprintf(stderr, "mkseeds: cannot write %s\n", path);
    free(bytes);
    c3dgen_free(g);
    return r;
}

static void base_params(c3dgen *g, int points, long frames, int channels, int spf)
{
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", points);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", g->point_rate);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", frames > 65535 ? 65535 : frames);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", channels);
    c3dgen_param_float(g, "ANALOG", "RATE", g->point_rate * spf);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 1.0);
}

/* Two plates, types 2 and 4, on 12 channels. */
static c3dgen *plates(void)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    base_params(g, 1, 4, 12, 2);
    double scale[12], offset[12], ch[12], corners[24], origin[6], cal[36], type[2] = {2, 4};
    for (int i = 0; i < 12; i++) {
        scale[i] = 0.5 + i;
        offset[i] = i;
        ch[i] = i + 1;
    }
    for (int i = 0; i < 24; i++)
        corners[i] = (i % 3 == 2) ? 0 : ((i / 3) % 2 ? 500 : -500) + 1000 * (i / 12);
    for (int i = 0; i < 6; i++) origin[i] = i % 3 == 2 ? -40 : 1;
    for (int i = 0; i < 36; i++) cal[i] = i % 7 == 0 ? 1 : 0.01;
    c3dgen_param_floats(g, "ANALOG", "SCALE", 12, scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 12, offset);
    c3dgen_group(g, 3, "FORCE_PLATFORM", "");
    c3dgen_param_int(g, "FORCE_PLATFORM", "USED", 2);
    c3dgen_param_ints(g, "FORCE_PLATFORM", "TYPE", 2, type);
    int cdims[2] = {6, 2}, kdims[3] = {3, 4, 2}, odims[2] = {3, 2}, mdims[2] = {6, 6};
    c3dgen_param_raw(g, 3, "CHANNEL", C3DGEN_INT16, 2, cdims, ch, NULL, NULL);
    c3dgen_param_raw(g, 3, "CORNERS", C3DGEN_FLOAT32, 3, kdims, corners, NULL, NULL);
    c3dgen_param_raw(g, 3, "ORIGIN", C3DGEN_FLOAT32, 2, odims, origin, NULL, NULL);
    c3dgen_param_raw(g, 3, "CAL_MATRIX", C3DGEN_FLOAT32, 2, mdims, cal, NULL, NULL);
    double zero[2] = {1, 2};
    c3dgen_param_ints(g, "FORCE_PLATFORM", "ZERO", 2, zero);
    c3dgen_set_data(g, 4, 1, 12, 2);
    for (uint32_t f = 0; f < 4; f++) {
        c3dgen_point(g, f, 0, f, 2.0 * f, 3.0 * f, 0);
        for (uint32_t s = 0; s < 2; s++)
            for (uint32_t c = 0; c < 12; c++) c3dgen_analog(g, f, s, c, (double)(c * 10 + f + s));
    }
    return g;
}

/* Integer storage, offset-binary analog, DEC. */
static c3dgen *unsigned_analog(void)
{
    c3dgen *g = c3dgen_new(C3DGEN_DEC, C3DGEN_INT);
    base_params(g, 2, 3, 2, 3);
    c3dgen_param_string(g, "ANALOG", "FORMAT", "UNSIGNED");
    c3dgen_param_int(g, "ANALOG", "BITS", 12);
    double off[2] = {2048, 2048}, scale[2] = {0.01, 0.02};
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 2, off);
    c3dgen_param_floats(g, "ANALOG", "SCALE", 2, scale);
    c3dgen_set_data(g, 3, 2, 2, 3);
    for (uint32_t f = 0; f < 3; f++) {
        c3dgen_point(g, f, 0, 10, 20, 30, 0x0305);
        c3dgen_point(g, f, 1, 0, 0, 0, -1);
        for (uint32_t s = 0; s < 3; s++) {
            c3dgen_analog(g, f, s, 0, 4095);
            c3dgen_analog(g, f, s, 1, f * 100 + s);
        }
    }
    return g;
}

/* More than 65535 frames declared through POINT:LONG_FRAMES, few stored. */
static c3dgen *long_frames(void)
{
    c3dgen *g = c3dgen_new(C3DGEN_MIPS, C3DGEN_FLOAT);
    base_params(g, 1, 70000, 0, 1);
    c3dgen_param_float(g, "POINT", "LONG_FRAMES", 70000);
    c3dgen_group(g, 4, "TRIAL", "");
    double field[2] = {1, 0};
    c3dgen_param_ints(g, "TRIAL", "ACTUAL_START_FIELD", 2, field);
    c3dgen_set_data(g, 2, 1, 0, 1);
    c3dgen_point(g, 0, 0, 1.5f, -2.5f, 3.25f, 0);
    c3dgen_point(g, 1, 0, 1, 2, 3, -1);
    return g;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: mkseeds DIR\n");
        return 2;
    }
    const char *dir = argv[1];
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "mkseeds: cannot create %s\n", dir);
        return 1;
    }
    static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    static const char *const proc_names[3] = {"intel", "dec", "mips"};
    int bad = 0;
    for (int p = 0; p < 3; p++)
        for (int s = 0; s < 2; s++) {
            char name[64];
            snprintf(name, sizeof name, "example-%s-%s.c3d", proc_names[p], s ? "float" : "int");
            bad |= write_seed(dir, name, example_new(procs[p], s ? C3DGEN_FLOAT : C3DGEN_INT));
        }
    bad |= write_seed(dir, "plates.c3d", plates());
    bad |= write_seed(dir, "unsigned-analog.c3d", unsigned_analog());
    bad |= write_seed(dir, "long-frames.c3d", long_frames());
    return bad ? 1 : 0;
}
