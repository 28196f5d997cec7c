/* edit.c: parameters, labels, points, channels, frames and data changed in
 * memory; the parameters follow every edit.
 * Usage: edit FILE (the example file of mkexample). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "edit: FAILED: %s\n", what);
        exit(1);
    }
}

static uint32_t used(const c3d_file *f, const char *name)
{
    uint32_t n = 0;
    require(c3d_param_uint(c3d_find_param(f, name), 0, &n) == C3D_OK, name);
    return n;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: edit FILE\n");
        return 2;
    }
    c3d_file *f;
    c3d_error err;
    if (c3d_open_path(&f, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    /* Parameters: a new group, numbers, strings, raw typed data. */
    require(c3d_add_group(f, "SUBJECTS", "who was measured") == C3D_OK, "add group");
    require(c3d_add_group(f, "subjects", NULL) == C3D_ERR_EXISTS, "names are unique");
    const char *names[2] = {"Ann", "Bo"};
    require(c3d_set_param_strings(f, "SUBJECTS:NAMES", names, 2) == C3D_OK, "strings");
    require(c3d_set_param_string(f, "SUBJECTS:MARKER_SET", "PlugInGait") == C3D_OK, "string");
    double mass[2] = {61.5, 80};
    require(c3d_set_param_numbers(f, "SUBJECTS:MASS", C3D_TYPE_FLOAT, mass, 2) == C3D_OK,
            "numbers");
    int dims[2] = {2, 2};
    int16_t leg[4] = {880, 885, 910, 905}; /* left, right leg length of each, mm */
    require(c3d_set_param(f, "SUBJECTS:LEG_LENGTH", C3D_TYPE_INT16, 2, dims, leg,
                          "left, right (mm)") == C3D_OK,
            "typed data");
    require(c3d_set_description(f, "SUBJECTS:MASS", "kg") == C3D_OK &&
                c3d_set_locked(f, "SUBJECTS:NAMES", 1) == C3D_OK,
            "description, lock");
    const c3d_param *p = c3d_find_param(f, "SUBJECTS:NAMES");
    require(c3d_param_dim(p, 0) == 3 && strcmp(c3d_param_string(p, 1), "Bo") == 0 &&
                c3d_param_locked(p),
            "NAMES as char (3, 2), locked");
    require(strcmp(c3d_param_description(c3d_find_param(f, "SUBJECTS:MASS")), "kg") == 0,
            "description");
    require(c3d_remove_param(f, "SUBJECTS:MARKER_SET") == C3D_OK &&
                c3d_find_param(f, "SUBJECTS:MARKER_SET") == NULL,
            "remove parameter");
    /* Layout parameters only change through the calls that change the layout. */
    double frames = 20;
    require(c3d_set_param_numbers(f, "POINT:FRAMES", C3D_TYPE_INT16, &frames, 1) == C3D_ERR_MANAGED,
            "POINT:FRAMES is managed");

    /* Labels and units: LABELS and UNITS are rewritten at once. */
    require(c3d_set_point_label(f, 0, "L_ASIS") == C3D_OK &&
                c3d_set_point_description(f, 0, "left anterior superior iliac spine") == C3D_OK,
            "point label");
    require(strcmp(c3d_param_string(c3d_find_param(f, "POINT:LABELS"), 0), "L_ASIS") == 0,
            "POINT:LABELS follows");
    require(c3d_set_analog_label(f, 0, "Fz") == C3D_OK &&
                c3d_set_analog_description(f, 0, "plate 1 vertical") == C3D_OK &&
                c3d_set_analog_unit(f, 1, "mV") == C3D_OK,
            "channel label and unit");
    require(strcmp(c3d_analog_unit(f, 1), "mV") == 0 && c3d_analog_index(f, "FZ") == 0,
            "channel follows");

    /* Points and channels: add, fill, remove. */
    size_t heel;
    require(c3d_add_point(f, "RHEE", "right heel", &heel) == C3D_OK && heel == 3 &&
                used(f, "POINT:USED") == 4,
            "add point");
    require(isnan(c3d_points(f)[3 * heel]), "a new point is invalid");
    float xyz[10 * 3], res[10];
    for (uint32_t i = 0; i < 10; i++) {
        xyz[3 * i] = 400.0f + (float)i;
        xyz[3 * i + 1] = 250.0f;
        xyz[3 * i + 2] = i == 5 ? NAN : 50.0f; /* NaN: invalid in frame index 5 */
        res[i] = 0.5f;
    }
    uint32_t pick = (uint32_t)heel;
    require(c3d_set_point_data(f, 0, 10, &pick, 1, xyz, res, NULL) == C3D_OK, "point data");
    require(c3d_points(f)[(2 * 4 + heel) * 3] == 402.0f && c3d_residuals(f)[5 * 4 + heel] == -1,
            "point data stored");
    require(c3d_remove_point(f, 1) == C3D_OK && used(f, "POINT:USED") == 3 &&
                c3d_point_index(f, "RASI") == -1 && c3d_point_index(f, "RHEE") == 2,
            "remove point");
    size_t trig;
    require(c3d_add_analog(f, "TRIG", "trigger", "V", 0, 0.01, &trig) == C3D_OK && trig == 2 &&
                used(f, "ANALOG:USED") == 3,
            "add channel");
    float pulse[4] = {0, 500, 500, 0};
    uint32_t ch = (uint32_t)trig;
    require(c3d_set_analog_raw(f, 8, 4, &ch, 1, pulse) == C3D_OK, "analog data");
    require(c3d_analog_physical(f)[9 * 3 + trig] == 500 * (double)0.01f * 0.5, "physical");
    require(c3d_remove_analog(f, 1) == C3D_OK && used(f, "ANALOG:USED") == 2, "remove channel");

    /* Frames: keep frame indices 2..7, number them from 101, grow to 8. */
    require(c3d_cut_frames(f, 2, 6) == C3D_OK, "cut");
    c3d_info info;
    c3d_file_info(f, &info);
    require(info.frames == 6 && info.first_frame == 3 && c3d_points(f)[0] == 102.0f, "cut frames");
    require(c3d_set_first_frame(f, 101) == C3D_OK && c3d_set_frame_count(f, 8) == C3D_OK, "grow");
    c3d_file_info(f, &info);
    require(info.frames == 8 && info.first_frame == 101 && info.last_frame == 108 &&
                used(f, "POINT:FRAMES") == 8 && isnan(c3d_points(f)[7 * 3 * 3]),
            "new frames");
    /* Rates: 200 Hz points; samples per frame stay (the file has samples). */
    require(c3d_set_rates(f, 200, 4) == C3D_OK, "rates");
    c3d_file_info(f, &info);
    require(info.point_rate == 200 && info.analog_rate == 800, "analog rate follows");
    require(c3d_remove_group(f, "SUBJECTS") == C3D_OK && c3d_find_group(f, "SUBJECTS") == NULL,
            "remove group");
    c3d_close(f);
    puts("edit: ok");
    return 0;
}
