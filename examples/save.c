/* save.c: a new file built from nothing and saved to a path, to memory and
 * through a writer; an unchanged file saved back byte for byte.
 * Usage: save FILE OUT (FILE: the example file of mkexample; OUT is written). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FRAMES            200
#define SAMPLES_PER_FRAME 10

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "save: FAILED: %s\n", what);
        exit(1);
    }
}

/* c3d_writer appending to a stdio stream. */
static int64_t stdio_write(void *ctx, const void *buf, size_t n)
{
    return fwrite(buf, 1, n, (FILE *)ctx) == n ? (int64_t)n : -1;
}

/* A marker on a circle of radius 100 mm, one turn per second, and a
 * force channel ramping by one count per sample. */
static c3d_file *new_trial(void)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100;
    o.samples_per_frame = SAMPLES_PER_FRAME; /* analog at 1000 Hz */
    c3d_file *f;
    require(c3d_new(&f, &o, NULL) == C3D_OK, "new");
    require(c3d_add_point(f, "WAND", "calibration wand tip", NULL) == C3D_OK, "point");
    require(c3d_add_analog(f, "FZ1", "vertical force", "N", 0, 0.5, NULL) == C3D_OK, "channel");
    require(c3d_set_frame_count(f, FRAMES) == C3D_OK, "frames");
    static float xyz[FRAMES * 3], residual[FRAMES], raw[FRAMES * SAMPLES_PER_FRAME];
    for (int i = 0; i < FRAMES; i++) {
        double a = 2 * 3.14159265358979 * i / 100.0;
        xyz[3 * i] = (float)(100 * cos(a));
        xyz[3 * i + 1] = (float)(100 * sin(a));
        xyz[3 * i + 2] = 1000;
        residual[i] = 0.25f;
    }
    for (int s = 0; s < FRAMES * SAMPLES_PER_FRAME; s++) raw[s] = (float)(s - 1000);
    require(c3d_set_point_data(f, 0, FRAMES, NULL, 0, xyz, residual, NULL) == C3D_OK, "xyz");
    require(c3d_set_analog_raw(f, 0, FRAMES * SAMPLES_PER_FRAME, NULL, 0, raw) == C3D_OK, "raw");
    return f;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: save FILE OUT\n");
        return 2;
    }
    c3d_file *f = new_trial();
    /* Integer storage on a big-endian (SGI/MIPS) machine's layout; the
     * POINT:SCALE is chosen from the data (max |coordinate| / 32000). */
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.processor = C3D_PROC_MIPS;
    so.storage = C3D_STORAGE_INT;
    c3d_error err;
    if (c3d_save_path(f, argv[2], &so, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[2], err.message);
        return 1;
    }
    c3d_file *g;
    require(c3d_open_path(&g, argv[2], NULL, &err) == C3D_OK, "reopen");
    c3d_info info;
    c3d_file_info(g, &info);
    printf("%s: %u frames, %s, POINT:SCALE %g\n", argv[2], info.frames,
           info.processor == C3D_PROC_MIPS ? "MIPS" : "?", info.point_scale);
    require(info.frames == FRAMES && info.processor == C3D_PROC_MIPS &&
                info.storage == C3D_STORAGE_INT && info.analog_rate == 1000,
            "saved layout");
    require(fabs(info.point_scale - 1000.0 / 32000) < 1e-6, "scale from the data");
    /* Each coordinate within half a scale step of what was set. */
    for (size_t k = 0; k < FRAMES * 3; k++)
        require(fabs(c3d_points(g)[k] - c3d_points(f)[k]) <= info.point_scale / 2, "xyz");
    require(memcmp(c3d_analog_raw(g), c3d_analog_raw(f),
                   FRAMES * SAMPLES_PER_FRAME * sizeof(float)) == 0,
            "raw samples exact");
    c3d_close(g);

    /* Float storage into memory, and the same through a writer. */
    so.storage = C3D_STORAGE_FLOAT;
    so.processor = C3D_PROC_DEC;
    void *bytes;
    size_t size;
    require(c3d_save_memory(f, &so, &bytes, &size, &err) == C3D_OK && size % 512 == 0, "memory");
    require(c3d_open_memory(&g, bytes, size, NULL, &err) == C3D_OK, "reopen from memory");
    require(memcmp(c3d_points(g), c3d_points(f), FRAMES * 3 * sizeof(float)) == 0,
            "float storage keeps every coordinate");
    c3d_close(g);
    FILE *out = fopen(argv[2], "wb");
    require(out != NULL, "fopen");
    c3d_writer w = {stdio_write, out};
    require(c3d_save_io(f, &w, &so, &err) == C3D_OK, "writer");
    require(ftell(out) == (long)size && fclose(out) == 0, "same size through the writer");
    c3d_free(bytes);
    c3d_close(f);

    /* Opened and saved with no edit: the very same bytes. */
    FILE *in = fopen(argv[1], "rb");
    require(in != NULL, "fopen");
    static unsigned char original[1 << 16];
    size_t n = fread(original, 1, sizeof original, in);
    fclose(in);
    require(c3d_open_memory(&f, original, n, NULL, &err) == C3D_OK, "open");
    require(c3d_save_memory(f, NULL, &bytes, &size, &err) == C3D_OK, "save unchanged");
    require(size == n && memcmp(bytes, original, n) == 0, "byte for byte");
    c3d_free(bytes);
    c3d_close(f);
    puts("save: ok");
    return 0;
}
