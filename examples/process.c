/* process.c: the first steps of a gait pipeline on a file: a marker's gap
 * filled by a cubic spline, the markers low-pass filtered (zero lag), the
 * result saved.  The trial is built here: a heel marker moving on a smooth
 * path at 100 Hz with 6 frames missing.
 * Usage: process [IGNORED] OUT.c3d (the last argument is the output) */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define FRAMES 200
#define RATE   100.0

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "process: FAILED: %s\n", what);
        exit(1);
    }
}

static double heel_x(int frame)
{
    return 400.0 * sin(2.0 * 3.14159265358979 * 0.8 * frame / RATE);
}

int main(int argc, char **argv)
{
    c3d_new_options o = {
        sizeof(c3d_new_options), NULL, C3D_PROC_INTEL, C3D_STORAGE_FLOAT, RATE, 0, 0.0, NULL};
    c3d_file *f;
    static float xyz[FRAMES][3];
    require(argc >= 2, "usage: process OUT.c3d");
    require(c3d_new(&f, &o, NULL) == C3D_OK, "c3d_new");
    require(c3d_add_point(f, "LHEE", "left heel", NULL) == C3D_OK, "add LHEE");
    require(c3d_set_frame_count(f, FRAMES) == C3D_OK, "frames");
    for (int i = 0; i < FRAMES; i++) {
        xyz[i][0] = (float)heel_x(i);
        xyz[i][1] = 100.0f;
        xyz[i][2] = (i >= 90 && i < 96) ? NAN : 50.0f; /* frames 91-96 lost */
    }
    require(c3d_set_point_data(f, 0, FRAMES, NULL, 0, &xyz[0][0], NULL, NULL) == C3D_OK, "points");

    /* gaps of at most 10 frames, a spline through 10 valid frames each side */
    c3d_fill_options fill = {sizeof(c3d_fill_options), C3D_FILL_SPLINE, 10, 0, NULL, 0};
    c3d_fill_report report;
    c3d_error err;
    require(c3d_fill_gaps(f, 0, &fill, &report, &err) == C3D_OK, "fill");
    printf("LHEE: %u of %u gaps filled (%u frames)\n", report.gaps_filled, report.gaps,
           report.frames_filled);
    const float *p = c3d_points(f);
    require(fabs(p[3 * 93] - heel_x(93)) < 0.5, "filled within 0.5 mm");
    require(c3d_residuals(f)[93] == 0.0f, "filled frames are computed: residual 0");

    /* 6 Hz, order 2 each way: a 4th-order zero-lag filter */
    c3d_filter_options lowpass = {sizeof(c3d_filter_options), 6.0, 2};
    require(c3d_filter_points(f, NULL, 0, &lowpass, &err) == C3D_OK, "filter");
    p = c3d_points(f);
    require(fabs(p[3 * 100] - heel_x(100)) < 1.0, "a 0.8 Hz motion passes unchanged");
    c3d_filter_options too_high = {sizeof(c3d_filter_options), 50.0, 2}; /* Nyquist of 100 Hz */
    require(c3d_filter_points(f, NULL, 0, &too_high, &err) == C3D_ERR_INVALID_ARG,
            "a cut-off at Nyquist is refused");
    printf("refused: %s\n", err.message);

    require(c3d_save_path(f, argv[argc - 1], NULL, &err) == C3D_OK, "save");
    c3d_close(f);
    return 0;
}
