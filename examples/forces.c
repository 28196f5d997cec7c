/* forces.c: a type-2 force plate (FX FY FZ MX MY MZ) described in the
 * FORCE_PLATFORM group, its model and its ground reaction, centre of
 * pressure and free moment in the lab.  The file is built here: a level
 * 600 x 400 mm plate in a Z-up lab, loaded at a known point.
 * Usage: forces (no file needed; docs/forces.md has the formulas). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#define FRAMES 10

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "forces: FAILED: %s\n", what);
        exit(1);
    }
}

static int near(double a, double b)
{
    return fabs(a - b) <= 1e-6 * (1 + fabs(b));
}

/* The plate: corners in quadrant order (+x+y, -x+y, -x-y, +x-y of the
 * plate, whose z points down into it), origin 40 mm below the surface. */
static void describe_plate(c3d_file *f)
{
    static const float corners[4][3] = {{600, 0, 0}, {0, 0, 0}, {0, 400, 0}, {600, 400, 0}};
    static const float origin[3] = {0, 0, -40};
    static const int16_t type = 2, channels[6] = {1, 2, 3, 4, 5, 6};
    double one = 1;
    int d_channel[2] = {6, 1}, d_corners[3] = {3, 4, 1}, d_origin[2] = {3, 1}, d_type[1] = {1};
    require(c3d_set_param_numbers(f, "FORCE_PLATFORM:USED", C3D_TYPE_INT16, &one, 1) == C3D_OK &&
                c3d_set_param(f, "FORCE_PLATFORM:TYPE", C3D_TYPE_INT16, 1, d_type, &type, NULL) ==
                    C3D_OK &&
                c3d_set_param(f, "FORCE_PLATFORM:CHANNEL", C3D_TYPE_INT16, 2, d_channel, channels,
                              NULL) == C3D_OK &&
                c3d_set_param(f, "FORCE_PLATFORM:CORNERS", C3D_TYPE_FLOAT, 3, d_corners, corners,
                              NULL) == C3D_OK &&
                c3d_set_param(f, "FORCE_PLATFORM:ORIGIN", C3D_TYPE_FLOAT, 2, d_origin, origin,
                              NULL) == C3D_OK,
            "FORCE_PLATFORM parameters");
}

/* Frame i: nothing for i < 2, then FZ = -100 i N (the plate pushes up, -z)
 * applied at (+100, +50) mm from the centre in plate axes: MX = 50 FZ,
 * MY = -100 FZ about the centre (F x r is 0 for a vertical force), and a
 * twist MZ = 2000 N mm about the plate's downward z. */
static c3d_file *loaded_plate(void)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100;
    o.samples_per_frame = 1;
    c3d_file *f;
    require(c3d_new(&f, &o, NULL) == C3D_OK, "new");
    const char *names[6] = {"FX", "FY", "FZ", "MX", "MY", "MZ"};
    for (int c = 0; c < 6; c++)
        require(c3d_add_analog(f, names[c], "", c < 3 ? "N" : "Nmm", 0, 1, NULL) == C3D_OK,
                "channel");
    require(c3d_set_frame_count(f, FRAMES) == C3D_OK, "frames");
    float samples[FRAMES][6] = {{0}};
    for (int i = 2; i < FRAMES; i++) {
        samples[i][2] = -100.0f * (float)i;
        samples[i][3] = 50 * samples[i][2];
        samples[i][4] = -100 * samples[i][2];
        samples[i][5] = 2000;
    }
    require(c3d_set_analog_raw(f, 0, FRAMES, NULL, 0, &samples[0][0]) == C3D_OK, "samples");
    describe_plate(f);
    return f;
}

int main(void)
{
    c3d_file *f = loaded_plate();
    c3d_error err;
    require(c3d_plate_count(f) == 1, "one plate");
    c3d_plate plate;
    if (c3d_plate_at(f, 0, &plate, &err) != C3D_OK) {
        fprintf(stderr, "plate 1: %s [%s]\n", err.message, err.param);
        return 1;
    }
    printf("type %d, centre %g %g %g, z axis %g %g %g\n", plate.type, plate.centre[0],
           plate.centre[1], plate.centre[2], plate.axes[2][0], plate.axes[2][1], plate.axes[2][2]);
    require(plate.type == 2 && plate.nchannels == 6 && plate.channels[5] == 5, "model");
    require(near(plate.centre[0], 300) && near(plate.centre[1], 200) && near(plate.axes[0][0], 1) &&
                near(plate.axes[1][1], -1) && near(plate.axes[2][2], -1),
            "plate frame");

    c3d_force_sample out[FRAMES];
    c3d_force_options fo = C3D_FORCE_OPTIONS_INIT;
    fo.flags = C3D_FORCES_POINT_RATE; /* one value per frame; CoP above 10 N */
    require(c3d_plate_forces(f, 0, &fo, 0, FRAMES, out, &err) == C3D_OK, "forces");
    for (int i = 0; i < FRAMES; i++) {
        const c3d_force_sample *s = &out[i];
        printf("frame %d: F %g %g %g N, CoP %g %g mm, Tz %g N mm\n", i + 1, s->force[0],
               s->force[1], s->force[2], s->cop[0], s->cop[1], s->free_moment);
        if (i < 2) {
            require(s->force[2] == 0 && isnan(s->cop[0]), "unloaded: no CoP");
            continue;
        }
        /* The lab sees the reaction upward, at centre + (100, -50, 0); the
         * free moment is about the upward normal (-2000 N mm); the moment
         * about the lab origin is cop x force + free moment along z. */
        double fz = 100.0 * i;
        require(near(s->force[0], 0) && near(s->force[1], 0) && near(s->force[2], fz), "force");
        require(near(s->cop[0], 400) && near(s->cop[1], 150) && near(s->cop[2], 0), "CoP");
        require(near(s->free_moment, -2000), "free moment");
        require(near(s->moment_lab[0], 150 * fz) && near(s->moment_lab[1], -400 * fz) &&
                    near(s->moment_lab[2], -2000),
                "moment about the lab origin");
    }
    /* In SI: CoP in metres, moments in N m. */
    fo.flags |= C3D_FORCES_SI;
    require(c3d_plate_forces(f, 0, &fo, 9, 1, out, &err) == C3D_OK, "SI");
    require(near(out[0].cop[0], 0.4) && near(out[0].moment_lab[0], 150 * 900 / 1000.0) &&
                near(out[0].free_moment, -2.0),
            "SI");
    c3d_close(f);
    puts("forces: ok");
    return 0;
}
