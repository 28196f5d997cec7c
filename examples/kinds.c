/* kinds.c: what each point is (marker, angle, force, moment, power,
 * scalar), whose it is (SUBJECTS), and its values in other units.  The
 * file is built here, named like a Vicon model output.
 * Usage: kinds (no file needed). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "kinds: FAILED: %s\n", what);
        exit(1);
    }
}

static int near(double a, double b)
{
    return fabs(a - b) <= 1e-6 * fabs(b);
}

/* Four points of two subjects: markers, a joint angle, a joint moment. */
static c3d_file *model_output(void)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100;
    c3d_file *f;
    require(c3d_new(&f, &o, NULL) == C3D_OK, "new");
    const char *points[4] = {"Ann:LASI", "Ann:LKneeAngles", "Bo:RASI", "Ann:LHipMoment"};
    for (int p = 0; p < 4; p++) require(c3d_add_point(f, points[p], "", NULL) == C3D_OK, "point");
    require(c3d_set_frame_count(f, 1) == C3D_OK, "frames");
    float xyz[4 * 3] = {250, 100, 900, 12, -3, 1.5f, -250, 100, 900, 65000, 800, -40};
    require(c3d_set_point_data(f, 0, 1, NULL, 0, xyz, NULL, NULL) == C3D_OK, "data");
    /* The lists name a point with or without its subject's prefix. */
    const char *angles[1] = {"LKneeAngles"}, *moments[1] = {"Ann:LHipMoment"};
    const char *names[2] = {"Ann", "Bo"}, *prefixes[2] = {"Ann:", "Bo:"};
    double yes = 1;
    require(c3d_set_param_strings(f, "POINT:ANGLES", angles, 1) == C3D_OK &&
                c3d_set_param_strings(f, "POINT:MOMENTS", moments, 1) == C3D_OK &&
                c3d_set_param_string(f, "POINT:ANGLE_UNITS", "deg") == C3D_OK &&
                c3d_set_param_string(f, "POINT:MOMENT_UNITS", "Nmm") == C3D_OK &&
                c3d_set_param_strings(f, "SUBJECTS:NAMES", names, 2) == C3D_OK &&
                c3d_set_param_strings(f, "SUBJECTS:LABEL_PREFIXES", prefixes, 2) == C3D_OK &&
                c3d_set_param_numbers(f, "SUBJECTS:USES_PREFIXES", C3D_TYPE_INT16, &yes, 1) ==
                    C3D_OK,
            "kind lists and subjects");
    return f;
}

int main(void)
{
    c3d_file *f = model_output();
    for (size_t p = 0; p < 4; p++) {
        long s = c3d_point_subject(f, p);
        c3d_kind kind = C3D_KIND_OTHER;
        c3d_point_kind(f, p, &kind);
        printf("%-16s %-7s %-4s subject %s, \"%s\"\n", c3d_point_label(f, p), c3d_kind_name(kind),
               c3d_point_unit(f, p), s < 0 ? "-" : c3d_subject_name(f, (size_t)s),
               c3d_point_label_unprefixed(f, p));
    }
    c3d_kind kinds[4], k;
    require(c3d_point_kinds(f, kinds, 4) == C3D_OK && kinds[0] == C3D_KIND_MARKER &&
                kinds[1] == C3D_KIND_ANGLE && kinds[2] == C3D_KIND_MARKER &&
                kinds[3] == C3D_KIND_MOMENT,
            "kinds");
    require(c3d_point_kind(f, 1, &k) == C3D_OK && k == C3D_KIND_ANGLE &&
                strcmp(c3d_kind_name(k), "angle") == 0,
            "one kind");
    require(c3d_kind_from_name("MOMENT", &k) == C3D_OK && k == C3D_KIND_MOMENT, "by name");
    require(strcmp(c3d_point_unit(f, 3), "Nmm") == 0 &&
                strcmp(c3d_kind_units(f, C3D_KIND_ANGLE), "deg") == 0,
            "units");

    /* Subjects by the longest prefix a label starts with. */
    require(c3d_subject_count(f) == 2 && c3d_subject_index(f, "bo") == 1 &&
                strcmp(c3d_subject_prefix(f, 1), "Bo:") == 0,
            "subjects");
    require(c3d_point_subject(f, 2) == 1 && c3d_point_subject(f, 3) == 0, "whose");
    require(strcmp(c3d_point_label_unprefixed(f, 2), "RASI") == 0, "unprefixed");
    uint32_t ann_markers[4];
    size_t n;
    require(c3d_points_of_kind(f, C3D_KIND_MARKER, "Ann", ann_markers, 4, &n) == C3D_OK && n == 1 &&
                ann_markers[0] == 0,
            "Ann's markers");

    /* Units: mm -> m, N mm -> N m, angles kept. */
    double factor;
    require(c3d_unit_factor(C3D_KIND_MARKER, "mm", "in", &factor) == C3D_OK &&
                near(factor, 1 / 25.4),
            "mm/in");
    require(c3d_unit_factor(C3D_KIND_MOMENT, "Nmm", "N.m", &factor) == C3D_OK &&
                near(factor, 0.001),
            "Nmm/Nm");
    c3d_unit_target si = {0};
    si.length = "m";
    si.moment = "Nm";
    require(c3d_point_factor(f, 3, &si, &factor, NULL) == C3D_OK && near(factor, 0.001), "factor");
    float out[4 * 3];
    require(c3d_copy_points_converted(f, 0, 1, NULL, 0, &si, out, NULL, NULL) == C3D_OK, "copy");
    require(near(out[0], 0.25) && out[3] == 12 && near(out[9], 65.0), "converted values");
    c3d_close(f);
    puts("kinds: ok");
    return 0;
}
