/*
 * Values that make no sense are diagnosed at open, with a documented
 * fallback, and strict mode refuses them (before, each of these opened
 * with no diagnostic and strict mode accepted it):
 *   POINT:RATE 0, negative, 1e-30, 1e30, NaN  -> BAD_VALUE, header rate used
 *   header frame rate disagreeing with POINT:RATE, or NaN -> HEADER_MISMATCH
 *   ANALOG:RATE 0 or negative (with channels) -> BAD_VALUE, point rate x
 *                                               samples per frame used
 *   header first frame after its last frame   -> BAD_VALUE
 *   POINT:FRAMES 1 while the header says 1..89 and the data hold 89
 *   frames                                    -> HEADER_MISMATCH, 89 read
 *   FORCE_PLATFORM:CHANNEL 0 (or beyond ANALOG:USED) for a plate output,
 *   a CORNERS coordinate NaN                  -> BAD_VALUE, one for all the
 *                                               plates so named; those plates
 *                                               are not modelled, the others are
 * Event times beyond a float are refused by c3d_add_event (C3D_ERR_RANGE).
 */
#include "c3dgen.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct spec {
    double point_rate;  /* POINT:RATE (NAN: the parameter holds NaN) */
    double header_rate; /* header words 11-12 */
    double analog_rate; /* ANALOG:RATE; 0 leaves it at 2 x point rate */
    int analog_bad;     /* write analog_rate as given, even 0 or negative */
    long point_frames;  /* POINT:FRAMES; 0: the frame count */
    long first, last;   /* header frame range; 0: 1..frames */
    uint32_t frames;
    double gen_scale; /* ANALOG:GEN_SCALE; 0: 1.0 (set gen_zero for 0) */
    int gen_zero;
    double scale; /* ANALOG:SCALE[0]; 0: 1.0 */
    int bits;     /* ANALOG:BITS; 0: none (bits_given for 0) */
    int bits_given;
    double header_event; /* one header event at this time; 0: none */
    double group_event;  /* one EVENT group event at this time (seconds); 0: none */
    int trial;           /* write TRIAL fields trial_start..trial_end (low words) */
    long trial_start, trial_end;
} spec;

static uint8_t *build(const spec *s, size_t *size)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    uint32_t frames = s->frames ? s->frames : 10;
    g->point_rate = s->header_rate;
    if (s->first) g->first_frame = s->first;
    if (s->last) g->last_frame = s->last;
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "POINT", "USED", 2);
    c3dgen_param_float(g, "POINT", "SCALE", -0.1);
    c3dgen_param_float(g, "POINT", "RATE", s->point_rate);
    c3dgen_param_int(g, "POINT", "FRAMES", s->point_frames ? s->point_frames : (long)frames);
    c3dgen_param_data_start(g);
    static const char *const labels[] = {"A", "B"};
    c3dgen_param_strings(g, "POINT", "LABELS", 2, labels, 0);
    c3dgen_param_int(g, "ANALOG", "USED", 1);
    c3dgen_param_float(
        g, "ANALOG", "RATE",
        s->analog_bad
            ? s->analog_rate
            : 2.0 * (isfinite(s->point_rate) && s->point_rate > 0 ? s->point_rate : 100.0));
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE",
                       s->gen_zero           ? 0.0
                       : s->gen_scale != 0.0 ? s->gen_scale
                                             : 1.0);
    static const char *const channel[] = {"EMG"};
    static const double zero[] = {0.0};
    double scale[1] = {s->scale != 0.0 ? s->scale : 1.0};
    c3dgen_param_strings(g, "ANALOG", "LABELS", 1, channel, 0);
    c3dgen_param_floats(g, "ANALOG", "SCALE", 1, scale);
    if (s->bits || s->bits_given) c3dgen_param_int(g, "ANALOG", "BITS", s->bits);
    if (s->header_event != 0.0) /* NaN is patched in after the build */
        c3dgen_header_event(g, "HEEL", isnan(s->header_event) ? 0.5 : s->header_event, 1);
    if (s->trial) {
        double lo[2] = {(double)s->trial_start, s->trial_start < 0 ? -1.0 : 0.0};
        double hi[2] = {(double)s->trial_end, s->trial_end < 0 ? -1.0 : 0.0};
        c3dgen_group(g, 4, "TRIAL", "");
        c3dgen_param_ints(g, "TRIAL", "ACTUAL_START_FIELD", 2, lo);
        c3dgen_param_ints(g, "TRIAL", "ACTUAL_END_FIELD", 2, hi);
    }
    if (s->group_event != 0.0) {
        static const char *const ev_label[] = {"Foot Strike"};
        double times[2] = {0.0, s->group_event};
        c3dgen_group(g, 3, "EVENT", "");
        c3dgen_param_int(g, "EVENT", "USED", 1);
        int dims[2] = {2, 1};
        c3dgen_param_raw(g, 3, "TIMES", C3DGEN_FLOAT32, 2, dims, times, NULL, "");
        c3dgen_param_strings(g, "EVENT", "LABELS", 1, ev_label, 0);
    }
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 1, zero);
    c3dgen_set_data(g, frames, 2, 1, 2);
    for (uint32_t f = 0; f < frames; f++) c3dgen_point(g, f, 0, f, 1, 2, 0);
    uint8_t *b = c3dgen_build(g, size);
    if (isnan(s->header_event))
        c3dgen_put_header_f32(b, 153, NAN, C3DGEN_INTEL); /* the first event time */
    c3dgen_free(g);
    return b;
}

typedef struct outcome {
    double point_rate, analog_rate, gen_scale, scale;
    uint32_t frames;
    size_t bad_value, mismatch, events;
    int strict_refuses;
} outcome;

static void show_diags(const c3d_file *f)
{
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK)
            printf("    diagnostic: %s %s\n", c3d_diagnostic_name(d.code), d.message);
    }
}

static outcome open_spec(test_ctx *t, const spec *s)
{
    outcome o;
    memset(&o, 0, sizeof o);
    size_t size = 0;
    uint8_t *b = build(s, &size);
    c3d_file *f = OPEN_MEM(b, size, NULL);
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        o.point_rate = info.point_rate;
        o.analog_rate = info.analog_rate;
        o.frames = info.frames;
        o.bad_value = diag_count(f, C3D_DIAG_BAD_VALUE);
        o.mismatch = diag_count(f, C3D_DIAG_HEADER_MISMATCH);
        o.events = diag_count(f, C3D_DIAG_EVENTS);
        o.gen_scale = info.gen_scale;
        c3d_channel_scaling cs;
        if (c3d_analog_scaling(f, 0, &cs) == C3D_OK) o.scale = cs.scale;
        if (getenv("VALUES_VERBOSE")) show_diags(f);
        c3d_close(f);
    }
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = C3D_OPEN_STRICT;
    c3d_file *sf = NULL;
    o.strict_refuses = c3d_open_memory(&sf, b, size, &opt, NULL) != C3D_OK;
    c3d_close(sf);
    free(b);
    return o;
}

static void test_point_rates(test_ctx *t)
{
    static const double bad[] = {0.0, -100.0, 1e-30, 1e30, NAN};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        spec s = {bad[i], 50.0, 0, 0, 0, 0, 0, 0};
        outcome o = open_spec(t, &s);
        CHECK_MSG(o.bad_value >= 1 && o.point_rate == 50.0,
                  "POINT:RATE %g: %zu BAD_VALUE, rate %g (want the header's 50)", bad[i],
                  o.bad_value, o.point_rate);
        CHECK_MSG(o.strict_refuses, "POINT:RATE %g: strict mode accepted it", bad[i]);
    }
    /* both unusable: diagnosed, POINT:RATE kept */
    spec both = {-1.0, 0.0, 0, 0, 0, 0, 0, 0};
    outcome o = open_spec(t, &both);
    CHECK(o.bad_value >= 1 && o.point_rate == -1.0 && o.strict_refuses);
}

static void test_header_rate(test_ctx *t)
{
    static const double header[] = {60.0, NAN, 0.0, 1e38};
    for (size_t i = 0; i < sizeof header / sizeof header[0]; i++) {
        spec s = {100.0, header[i], 0, 0, 0, 0, 0, 0};
        outcome o = open_spec(t, &s);
        CHECK_MSG(o.mismatch == 1 && o.point_rate == 100.0 && o.strict_refuses,
                  "header rate %g: %zu HEADER_MISMATCH, rate %g, strict %d", header[i], o.mismatch,
                  o.point_rate, o.strict_refuses);
    }
    spec same = {100.0, 100.0, 0, 0, 0, 0, 0, 0};
    outcome o = open_spec(t, &same);
    CHECK(o.mismatch == 0 && o.bad_value == 0 && !o.strict_refuses);
}

static void test_analog_rate(test_ctx *t)
{
    static const double bad[] = {0.0, -200.0};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        spec s = {100.0, 100.0, bad[i], 1, 0, 0, 0, 0};
        outcome o = open_spec(t, &s);
        CHECK_MSG(o.bad_value >= 1 && o.analog_rate == 200.0 && o.strict_refuses,
                  "ANALOG:RATE %g: %zu BAD_VALUE, analog rate %g", bad[i], o.bad_value,
                  o.analog_rate);
    }
}

static void test_frames(test_ctx *t)
{
    /* POINT:FRAMES 1 on an 89-frame file whose header says 1..89 */
    spec lost = {100.0, 100.0, 0, 0, 1, 0, 0, 89};
    outcome o = open_spec(t, &lost);
    CHECK_MSG(o.frames == 89 && o.mismatch == 1 && o.strict_refuses,
              "POINT:FRAMES 1 of 89: %u frames read, %zu HEADER_MISMATCH", o.frames, o.mismatch);
    /* a POINT:FRAMES beyond what the header says is not shortened */
    spec fine = {100.0, 100.0, 0, 0, 0, 0, 0, 20};
    o = open_spec(t, &fine);
    CHECK(o.frames == 20 && o.mismatch == 0 && !o.strict_refuses);
    /* header first frame after the last */
    spec reversed = {100.0, 100.0, 0, 0, 10, 50, 20, 10};
    o = open_spec(t, &reversed);
    CHECK_MSG(o.bad_value == 1 && o.frames == 10 && o.strict_refuses,
              "header 50..20: %zu BAD_VALUE, %u frames", o.bad_value, o.frames);
}

static void test_analog_scaling(test_ctx *t)
{
    spec gen = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0};
    outcome o = open_spec(t, &gen);
    CHECK_MSG(o.bad_value == 1 && o.gen_scale == 1.0 && o.strict_refuses,
              "GEN_SCALE 0: %zu BAD_VALUE, gen_scale %g", o.bad_value, o.gen_scale);
    spec nan_scale = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, NAN, 0, 0, 0, 0};
    o = open_spec(t, &nan_scale);
    CHECK_MSG(o.bad_value == 1 && isnan(o.scale) && o.strict_refuses,
              "SCALE NaN: %zu BAD_VALUE, scale %g", o.bad_value, o.scale);
    static const int bad_bits[] = {0, 1, 64, 255};
    for (size_t i = 0; i < sizeof bad_bits / sizeof bad_bits[0]; i++) {
        spec b = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, bad_bits[i], 1, 0, 0};
        o = open_spec(t, &b);
        CHECK_MSG(o.bad_value == 1 && o.strict_refuses, "ANALOG:BITS %d: %zu BAD_VALUE",
                  bad_bits[i], o.bad_value);
    }
    spec good = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 16, 1, 0, 0};
    o = open_spec(t, &good);
    CHECK(o.bad_value == 0 && !o.strict_refuses);
}

static void test_event_times(test_ctx *t)
{
    spec header = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, NAN, 0};
    outcome o = open_spec(t, &header);
    CHECK_MSG(o.events == 1 && o.strict_refuses, "header event time NaN: %zu EVENTS", o.events);
    spec group = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, NAN};
    o = open_spec(t, &group);
    CHECK_MSG(o.events == 1 && o.strict_refuses, "EVENT:TIMES NaN: %zu EVENTS", o.events);
    spec fine = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.5, 0.25};
    o = open_spec(t, &fine);
    CHECK(o.events == 0 && !o.strict_refuses);
}

static void test_trial_fields(test_ctx *t)
{
    static const long bad[][2] = {{0, 0}, {-1, -1}, {32767, 32767}, {5, 2}, {1, 99}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        spec s = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, bad[i][0], bad[i][1]};
        outcome o = open_spec(t, &s);
        CHECK_MSG(o.bad_value + o.mismatch == 1 && o.frames == 10 && o.strict_refuses,
                  "TRIAL %ld..%ld: %zu diagnostics, %u frames", bad[i][0], bad[i][1],
                  o.bad_value + o.mismatch, o.frames);
    }
    spec good = {100.0, 100.0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 10};
    outcome o = open_spec(t, &good);
    CHECK(o.bad_value == 0 && o.mismatch == 0 && !o.strict_refuses);
}

static void test_event_time_beyond_float(test_ctx *t)
{
    spec s = {100.0, 100.0, 0, 0, 0, 0, 0, 0};
    size_t size = 0;
    uint8_t *b = build(&s, &size);
    c3d_file *f = OPEN_MEM(b, size, NULL);
    REQUIRE(f != NULL);
    c3d_event e;
    memset(&e, 0, sizeof e);
    e.source = C3D_EVENT_PARAMETER;
    e.label = "Huge";
    e.context = e.description = e.subject = "";
    e.time = 1e300;
    CHECK_EQ_INT(c3d_add_event(f, &e, NULL), C3D_ERR_RANGE);
    e.source = C3D_EVENT_HEADER;
    CHECK_EQ_INT(c3d_add_event(f, &e, NULL), C3D_ERR_RANGE);
    e.time = 3e38;
    CHECK_EQ_INT(c3d_add_event(f, &e, NULL), C3D_OK);
    CHECK_EQ_UINT(c3d_event_count(f), 1);
    c3d_close(f);
    free(b);
}

/* n type-2 plates (6 channels each, ANALOG:USED 12 for the first two,
 * later plates reuse them); bad_channel: plate 2's third channel number
 * (0: as made; 13 is beyond ANALOG:USED), nan_corner: plate 1's first coordinate NaN;
 * all_bad: every plate's first channel 0. */
static uint8_t *build_plates(size_t n, int bad_channel, int nan_corner, int all_bad, size_t *size)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_group(g, 3, "FORCE_PLATFORM", "");
    c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_param_float(g, "POINT", "SCALE", -0.1);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_int(g, "POINT", "FRAMES", 4);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "ANALOG", "USED", 12);
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 1.0);
    double ones[12], zeros[12];
    for (int i = 0; i < 12; i++) ones[i] = 1.0, zeros[i] = 0.0;
    c3dgen_param_floats(g, "ANALOG", "SCALE", 12, ones);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 12, zeros);
    static const char *const labels[12] = {"F1X", "F1Y", "F1Z", "M1X", "M1Y", "M1Z",
                                           "F2X", "F2Y", "F2Z", "M2X", "M2Y", "M2Z"};
    c3dgen_param_strings(g, "ANALOG", "LABELS", 12, labels, 0);
    double *types = malloc(n * sizeof *types), *chan = malloc(6 * n * sizeof *chan),
           *corners = malloc(12 * n * sizeof *corners), *origin = malloc(3 * n * sizeof *origin);
    static const double unit[12] = {1, 1, 0, -1, 1, 0, -1, -1, 0, 1, -1, 0};
    for (size_t k = 0; k < n; k++) {
        types[k] = 2;
        for (int j = 0; j < 6; j++) chan[6 * k + (size_t)j] = (double)((k % 2) * 6 + (size_t)j + 1);
        if (all_bad) chan[6 * k] = 0;
        for (int i = 0; i < 12; i++)
            corners[12 * k + (size_t)i] = 100.0 * unit[i] + 300.0 * (double)k;
        origin[3 * k] = origin[3 * k + 1] = 0.0;
        origin[3 * k + 2] = -40.0;
    }
    if (bad_channel) chan[6 + 2] = bad_channel;
    if (nan_corner) corners[0] = NAN;
    int cdims[2] = {6, (int)n}, kdims[3] = {3, 4, (int)n}, odims[2] = {3, (int)n},
        tdims[1] = {(int)n};
    c3dgen_param_int(g, "FORCE_PLATFORM", "USED", (long)n);
    c3dgen_param_raw(g, 3, "TYPE", C3DGEN_INT16, 1, tdims, types, NULL, "");
    c3dgen_param_raw(g, 3, "CHANNEL", C3DGEN_INT16, 2, cdims, chan, NULL, "");
    c3dgen_param_raw(g, 3, "CORNERS", C3DGEN_FLOAT32, 3, kdims, corners, NULL, "");
    c3dgen_param_raw(g, 3, "ORIGIN", C3DGEN_FLOAT32, 2, odims, origin, NULL, "");
    c3dgen_set_data(g, 4, 0, 12, 1);
    uint8_t *b = c3dgen_build(g, size);
    c3dgen_free(g);
    free(types);
    free(chan);
    free(corners);
    free(origin);
    return b;
}

typedef struct plate_outcome {
    size_t bad_value, usable;
    int strict_refuses;
} plate_outcome;

static plate_outcome open_plates(test_ctx *t, size_t n, int bad_channel, int nan_corner,
                                 int all_bad)
{
    plate_outcome o = {0, 0, 0};
    size_t size = 0;
    uint8_t *b = build_plates(n, bad_channel, nan_corner, all_bad, &size);
    c3d_file *f = OPEN_MEM(b, size, NULL);
    if (f != NULL) {
        o.bad_value = diag_count(f, C3D_DIAG_BAD_VALUE);
        for (size_t k = 0; k < c3d_plate_count(f); k++) {
            c3d_plate p;
            o.usable += c3d_plate_at(f, k, &p, NULL) == C3D_OK;
        }
        if (getenv("VALUES_VERBOSE")) show_diags(f);
        c3d_close(f);
    }
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = C3D_OPEN_STRICT;
    c3d_file *sf = NULL;
    o.strict_refuses = c3d_open_memory(&sf, b, size, &opt, NULL) != C3D_OK;
    c3d_close(sf);
    free(b);
    return o;
}

static void test_plate_values(test_ctx *t)
{
    plate_outcome o = open_plates(t, 2, 0, 0, 0);
    CHECK_MSG(o.bad_value == 0 && o.usable == 2 && !o.strict_refuses,
              "good plates: %zu BAD_VALUE, %zu usable", o.bad_value, o.usable);
    o = open_plates(t, 2, 13, 0, 0);
    CHECK_MSG(o.bad_value == 1 && o.usable == 1 && o.strict_refuses,
              "CHANNEL 13 of 12: %zu BAD_VALUE, %zu usable", o.bad_value, o.usable);
    o = open_plates(t, 2, 0, 1, 0);
    CHECK_MSG(o.bad_value == 1 && o.usable == 1 && o.strict_refuses,
              "CORNERS NaN: %zu BAD_VALUE, %zu usable", o.bad_value, o.usable);
    /* 200 plates, every one naming channel 0: one diagnostic for all */
    o = open_plates(t, 200, 0, 0, 1);
    CHECK_MSG(o.bad_value == 1 && o.usable == 0 && o.strict_refuses,
              "CHANNEL 0 on 200 plates: %zu BAD_VALUE, %zu usable", o.bad_value, o.usable);
    o = open_plates(t, 200, 0, 0, 0);
    CHECK_MSG(o.bad_value == 0 && o.usable == 200, "200 good plates: %zu BAD_VALUE, %zu usable",
              o.bad_value, o.usable);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_point_rates);
    TEST_RUN(&t, test_header_rate);
    TEST_RUN(&t, test_analog_rate);
    TEST_RUN(&t, test_frames);
    TEST_RUN(&t, test_analog_scaling);
    TEST_RUN(&t, test_event_times);
    TEST_RUN(&t, test_trial_fields);
    TEST_RUN(&t, test_event_time_beyond_float);
    TEST_RUN(&t, test_plate_values);
    return test_finish(&t);
}
