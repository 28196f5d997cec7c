/* rotations.c: 6-DOF segment poses (the ROTATION group): set, saved, read
 * back, copied out.  The file is built here.
 * Usage: rotations (no file needed). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FRAMES   5
#define SEGMENTS 2

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "rotations: FAILED: %s\n", what);
        exit(1);
    }
}

/* Column-major 4x4 local-to-lab transform: a turn of `angle` about the lab
 * z axis, then a translation (m[12], m[13], m[14]). */
static void pose(float m[16], double angle, float x, float y, float z)
{
    memset(m, 0, 16 * sizeof *m);
    m[0] = (float)cos(angle); /* first column: the segment's x axis */
    m[1] = (float)sin(angle);
    m[4] = -(float)sin(angle); /* second column: its y axis */
    m[5] = (float)cos(angle);
    m[10] = 1;
    m[12] = x;
    m[13] = y;
    m[14] = z;
    m[15] = 1;
}

int main(void)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100;
    c3d_file *f;
    require(c3d_new(&f, &o, NULL) == C3D_OK && c3d_set_frame_count(f, FRAMES) == C3D_OK, "new");
    static float poses[FRAMES][SEGMENTS][16], reliability[FRAMES][SEGMENTS];
    for (int i = 0; i < FRAMES; i++) {
        pose(poses[i][0], 0.1 * i, 0, 0, 900);           /* pelvis turning */
        pose(poses[i][1], 0, 100.0f * (float)i, 0, 500); /* thigh moving along x */
        reliability[i][0] = reliability[i][1] = 1;
    }
    reliability[3][1] = -1; /* the thigh is not tracked in frame index 3 */
    const char *labels[SEGMENTS] = {"PELVIS", "RTHIGH"};
    require(c3d_set_rotations(f, labels, SEGMENTS, FRAMES, 100, &poses[0][0][0],
                              &reliability[0][0]) == C3D_OK,
            "set");

    /* Saved and opened again: the block follows the point data. */
    void *bytes;
    size_t size;
    c3d_file *g;
    require(c3d_save_memory(f, NULL, &bytes, &size, NULL) == C3D_OK, "save");
    require(c3d_open_memory(&g, bytes, size, NULL, NULL) == C3D_OK, "reopen");
    c3d_free(bytes);
    printf("%zu segments, %u frames at %g Hz (ratio %u): %s, %s\n", c3d_rotation_count(g),
           c3d_rotation_frames(g), c3d_rotation_rate(g), c3d_rotation_ratio(g),
           c3d_rotation_label(g, 0), c3d_rotation_label(g, 1));
    require(c3d_rotation_count(g) == SEGMENTS && c3d_rotation_frames(g) == FRAMES &&
                c3d_rotation_rate(g) == 100 && c3d_rotation_ratio(g) == 1,
            "counts");
    require(strcmp(c3d_rotation_label(g, 1), "RTHIGH") == 0 && c3d_rotation_label(g, 2) == NULL,
            "labels");
    /* Poses are stored as floats: read back bit for bit. */
    require(memcmp(c3d_rotations(g), poses, sizeof poses) == 0 &&
                memcmp(c3d_rotation_reliability(g), reliability, sizeof reliability) == 0,
            "poses");
    require(c3d_rotation_valid(g, 2, 1) && !c3d_rotation_valid(g, 3, 1) &&
                !c3d_rotation_valid(g, FRAMES, 0),
            "validity");
    /* The thigh's origin in frames 1..3: the translation column. */
    float part[3][16];
    require(c3d_copy_rotations(g, 1, 3, 1, 1, &part[0][0], NULL) == C3D_OK, "copy");
    for (int i = 0; i < 3; i++) require(part[i][12] == 100.0f * (float)(i + 1), "translation");
    require(c3d_remove_rotations(g) == C3D_OK && c3d_rotation_count(g) == 0 &&
                c3d_rotations(g) == NULL && c3d_find_group(g, "ROTATION") == NULL,
            "remove");
    c3d_close(g);
    c3d_close(f);
    puts("rotations: ok");
    return 0;
}
