/*
 * The fixed example file; see EXAMPLE.md.  Changing anything here changes
 * the CLI's golden output: update EXAMPLE.md and tests/golden together.
 */
#include "example.h"

#include <math.h>
#include <stddef.h>

const char *const example_point_labels[EXAMPLE_POINTS] = {"LASI", "RASI", "LHEE"};
const char *const example_analog_labels[EXAMPLE_CHANNELS] = {"FZ1", "EMG1"};
static const char *const point_descriptions[EXAMPLE_POINTS] = {"left asis", "right asis",
                                                               "left heel"};
static const char *const analog_descriptions[EXAMPLE_CHANNELS] = {"vertical force", "emg"};
static const char *const analog_units[EXAMPLE_CHANNELS] = {"N", "V"};

double example_x(int p, int f)
{
    return 100.0 * (p + 1) + f;
}
double example_y(int p, int f)
{
    return 200.0 + 10.0 * p - 0.5 * f;
}
double example_z(int p, int f)
{
    (void)p;
    return 1000.0 + 2.5 * f;
}
int example_point_valid(int p, int f)
{
    return !(p == 2 && (f == 3 || f == 4));
}
int example_residual_byte(int p)
{
    return 10 + p;
}
int example_camera_mask(int p)
{
    return 0x05 << p;
}

int example_word4(int p, int f)
{
    if (!example_point_valid(p, f)) return -1;
    return example_camera_mask(p) << 8 | example_residual_byte(p);
}

long example_analog_raw(int c, long s)
{
    return c == 0 ? 10 * s - 50 : 2048 + 3 * (s % 7);
}

c3dgen *example_new(int proc, int storage)
{
    c3dgen *g = c3dgen_new(proc, storage);
    const int is_int = storage == C3DGEN_INT;
    const double scale = is_int ? 0.1 : -0.1;
    g->point_scale = scale;
    g->point_rate = EXAMPLE_POINT_RATE;
    g->first_frame = 1;

    c3dgen_group(g, 1, "POINT", "3D point data");
    c3dgen_param_int(g, "POINT", "USED", EXAMPLE_POINTS);
    c3dgen_param_float(g, "POINT", "SCALE", scale);
    c3dgen_param_float(g, "POINT", "RATE", EXAMPLE_POINT_RATE);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", EXAMPLE_FRAMES);
    c3dgen_param_strings(g, "POINT", "LABELS", EXAMPLE_POINTS, example_point_labels, 0);
    c3dgen_param_strings(g, "POINT", "DESCRIPTIONS", EXAMPLE_POINTS, point_descriptions, 0);
    c3dgen_param_string(g, "POINT", "UNITS", "mm");

    c3dgen_group(g, 2, "ANALOG", "analog data");
    c3dgen_param_int(g, "ANALOG", "USED", EXAMPLE_CHANNELS);
    c3dgen_param_strings(g, "ANALOG", "LABELS", EXAMPLE_CHANNELS, example_analog_labels, 0);
    c3dgen_param_strings(g, "ANALOG", "DESCRIPTIONS", EXAMPLE_CHANNELS, analog_descriptions, 0);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 0.5);
    const double ascale[EXAMPLE_CHANNELS] = {2.0, 0.001};
    c3dgen_param_floats(g, "ANALOG", "SCALE", EXAMPLE_CHANNELS, ascale);
    const double aoffset[EXAMPLE_CHANNELS] = {0, 2048};
    c3dgen_param_ints(g, "ANALOG", "OFFSET", EXAMPLE_CHANNELS, aoffset);
    c3dgen_param_strings(g, "ANALOG", "UNITS", EXAMPLE_CHANNELS, analog_units, 0);
    c3dgen_param_float(g, "ANALOG", "RATE", EXAMPLE_ANALOG_RATE);
    c3dgen_param_string(g, "ANALOG", "FORMAT", "SIGNED");
    c3dgen_param_int(g, "ANALOG", "BITS", 16);

    c3dgen_group(g, 3, "FORCE_PLATFORM", "force platforms");
    c3dgen_param_int(g, "FORCE_PLATFORM", "USED", 0);

    c3dgen_group(g, 4, "EVENT", "events");
    c3dgen_param_int(g, "EVENT", "USED", 2);
    const char *const contexts[] = {"Right", "Left"};
    const char *const labels[] = {"Foot Strike", "Foot Off"};
    const char *const descriptions[] = {"heel contact", "toe off"};
    const char *const subjects[] = {"Ex", "Ex"};
    c3dgen_param_strings(g, "EVENT", "CONTEXTS", 2, contexts, 0);
    c3dgen_param_strings(g, "EVENT", "LABELS", 2, labels, 0);
    c3dgen_param_strings(g, "EVENT", "DESCRIPTIONS", 2, descriptions, 0);
    const int tdims[2] = {2, 2};
    const double times[4] = {0.0, 0.02, 0.0, 0.07};
    c3dgen_param_raw(g, 4, "TIMES", C3DGEN_FLOAT32, 2, tdims, times, NULL, NULL);
    c3dgen_param_strings(g, "EVENT", "SUBJECTS", 2, subjects, 0);
    const double icons[2] = {1, 2};
    c3dgen_param_ints(g, "EVENT", "ICON_IDS", 2, icons);

    c3dgen_group(g, 5, "MANUFACTURER", "file creator");
    c3dgen_param_string(g, "MANUFACTURER", "COMPANY", "libc3d");
    c3dgen_param_string(g, "MANUFACTURER", "SOFTWARE", "mkexample");

    c3dgen_header_event(g, "RHS1", 0.03, 1);
    g->event_label_key = 12345;

    c3dgen_set_data(g, EXAMPLE_FRAMES, EXAMPLE_POINTS, EXAMPLE_CHANNELS, EXAMPLE_SAMPLES_PER_FRAME);
    for (int f = 0; f < EXAMPLE_FRAMES; f++) {
        for (int p = 0; p < EXAMPLE_POINTS; p++) {
            double w4 = example_word4(p, f);
            if (!example_point_valid(p, f)) {
                c3dgen_point(g, (uint32_t)f, (uint32_t)p, 0, 0, 0, w4);
            } else if (is_int) {
                /* stored = value / SCALE; all example values are exact */
                c3dgen_point(g, (uint32_t)f, (uint32_t)p, round(example_x(p, f) / 0.1),
                             round(example_y(p, f) / 0.1), round(example_z(p, f) / 0.1), w4);
            } else {
                c3dgen_point(g, (uint32_t)f, (uint32_t)p, example_x(p, f), example_y(p, f),
                             example_z(p, f), w4);
            }
        }
        for (int j = 0; j < EXAMPLE_SAMPLES_PER_FRAME; j++) {
            long s = (long)f * EXAMPLE_SAMPLES_PER_FRAME + j;
            for (int c = 0; c < EXAMPLE_CHANNELS; c++)
                c3dgen_analog(g, (uint32_t)f, (uint32_t)j, (uint32_t)c,
                              (double)example_analog_raw(c, s));
        }
    }
    return g;
}
