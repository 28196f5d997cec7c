/* read_points.c: 3D points, residuals, camera masks and labels, the whole
 * arrays and a copy of a few points over a few frames.
 * Usage: read_points FILE (the example file of mkexample). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "read_points: FAILED: %s\n", what);
        exit(1);
    }
}

static int near(double a, double b)
{
    return fabs(a - b) < 1e-3;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: read_points FILE\n");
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
    const float *xyz = c3d_points(f);         /* [frames][points][3] */
    const float *residual = c3d_residuals(f); /* [frames][points]    */
    const uint8_t *cameras = c3d_cameras(f);  /* bit k: camera k + 1 */
    const float *word4 = c3d_point_word4(f);  /* fourth word as stored */
    for (uint32_t p = 0; p < info.points; p++)
        printf("point %u %s (%s), %s\n", p, c3d_point_label(f, p), c3d_point_description(f, p),
               c3d_kind_units(f, C3D_KIND_MARKER));

    long lhee = c3d_point_index(f, "lhee"); /* case-insensitive */
    require(lhee == 2 && c3d_point_index(f, "RTOE") == -1, "point index");
    require(strcmp(c3d_kind_units(f, C3D_KIND_MARKER), "mm") == 0, "units");
    for (uint32_t i = 0; i < info.frames; i++) {
        double t = i / info.point_rate; /* seconds from the first stored frame */
        const float *at = xyz + ((size_t)i * info.points + (size_t)lhee) * 3;
        if (isnan(at[0]))
            printf("%.2f s: LHEE invalid\n", t);
        else
            printf("%.2f s: LHEE %.1f %.1f %.1f\n", t, at[0], at[1], at[2]);
    }
    /* The example's values: x = 100 (p + 1) + f, y = 200 + 10 p - f / 2,
     * z = 1000 + 2.5 f, residual (10 + p) * 0.1 mm, cameras 0x05 << p;
     * LHEE (p = 2) invalid in frames f = 3 and 4 (tests/support/EXAMPLE.md). */
    for (uint32_t i = 0; i < info.frames; i++) {
        for (uint32_t p = 0; p < info.points; p++) {
            size_t k = (size_t)i * info.points + p;
            if (p == 2 && (i == 3 || i == 4)) {
                require(isnan(xyz[3 * k]) && residual[k] == -1 && cameras[k] == 0 && word4[k] == -1,
                        "invalid point");
                continue;
            }
            require(near(xyz[3 * k], 100.0 * (p + 1) + i) &&
                        near(xyz[3 * k + 1], 200 + 10.0 * p - 0.5 * i) &&
                        near(xyz[3 * k + 2], 1000 + 2.5 * i),
                    "coordinates");
            require(near(residual[k], (10 + p) * 0.1), "residual");
            require(cameras[k] == (0x05u << p), "cameras");
            require(word4[k] == (float)((0x05u << p) << 8 | (10 + p)), "fourth word");
        }
    }
    /* LHEE then LASI over frames 2..5: [4][2][3] and [4][2]. */
    uint32_t pick[2] = {(uint32_t)lhee, 0};
    float part[4 * 2 * 3], part_res[4 * 2];
    require(c3d_copy_points(f, 2, 4, pick, 2, part, part_res) == C3D_OK, "copy");
    for (uint32_t i = 0; i < 4; i++)
        for (uint32_t j = 0; j < 2; j++) {
            size_t k = (size_t)(i + 2) * info.points + pick[j];
            require(memcmp(&part[(i * 2 + j) * 3], &xyz[3 * k], 3 * sizeof(float)) == 0 &&
                        memcmp(&part_res[i * 2 + j], &residual[k], sizeof(float)) == 0,
                    "copy equals the arrays");
        }
    require(c3d_copy_points(f, 9, 2, pick, 2, part, NULL) == C3D_ERR_RANGE, "range");
    c3d_close(f);
    puts("read_points: ok");
    return 0;
}
