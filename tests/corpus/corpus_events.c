/*
 * Events, labels and parameter-section checks on named samples.
 *
 * All expected values decoded by the independent Python decoder (not
 * committed): EVENT:LABELS / CONTEXTS / SUBJECTS / ICON_IDS / TIMES
 * (time = 60 * TIMES[0,i] + TIMES[1,i] in double from the stored float32s;
 * EVENT frame = round(time * POINT:RATE) + 1), header words 151-234 (header
 * event frame = first_frame + round(time * rate)); labels = the stored
 * strings with trailing blanks removed; parameter counts and offsets by
 * walking the parameter records.
 */
#include "corpus.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct event_spot {
    const char *label, *context, *subject;
    double time;
    int64_t frame;
    int32_t icon;
} event_spot;

/* gait-pig.c3d: EVENT:USED 9, POINT:RATE 50, no header events.
 * Event 0: time*rate = 28.49999964 (float32 time in double) -> frame 29. */
static const event_spot gait_pig[] = {
    {"Foot Strike", "Left", "A22", 0.5699999928474426, 29, 1},
    {"Foot Off", "Left", "A22", 1.152500033378601, 59, 2},
    {"Foot Strike", "Right", "A22", 1.0362499952316284, 53, 1},
    {"Foot Off", "Right", "A22", 1.6112500429153442, 82, 2},
    {"Foot Strike", "Left", "A22", 1.5199999809265137, 77, 1},
    {"Foot Strike", "Left", "A22", 2.4800000190734863, 125, 1},
    {"Foot Off", "Left", "A22", 2.119999885559082, 107, 2},
    {"Foot Strike", "Right", "A22", 2.0, 101, 1},
    {"Foot Off", "Right", "A22", 2.5999999046325684, 131, 2},
};

/* gait-pig-nz.c3d: EVENT:USED 7, 120 Hz, capture-absolute times (file
 * frames 300..600); SUBJECTS blank. */
static const event_spot gait_pig_nz[] = {
    {"Foot Strike", "Right", "", 3.133333444595337, 377, 1},
    {"Foot Off", "Right", "", 3.808333396911621, 458, 2},
    {"Foot Strike", "Right", "", 4.224999904632568, 508, 1},
    {"Foot Off", "Left", "", 3.258333444595337, 392, 2},
    {"Foot Strike", "Left", "", 3.633333444595337, 437, 1},
    {"Foot Strike", "Left", "", 4.7208333015441895, 567, 1},
    {"Foot Off", "Left", "", 4.3416666984558105, 522, 2},
};

static const char FOOT_STRIKE_DESC[] =
    "The moment any part of the foot first contacts the floor during a gait cycle.";

static void check_event_group(corpus_ctx *cx, const char *rel, const event_spot *ev, size_t n)
{
    corpus_set_file(cx, rel);
    c3d_file *f = corpus_open(cx, rel, 0);
    if (f == NULL) return;
    CX_EQ_U(cx, "c3d_event_count", c3d_event_count(f), n);
    size_t k = 0;
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        memset(&e, 0, sizeof e);
        if (!CX_CHECK(cx, c3d_event_at(f, i, &e) == C3D_OK, "c3d_event_at(%zu)", i)) continue;
        if (!CX_CHECK(cx, e.source == C3D_EVENT_PARAMETER, "event %zu is not from EVENT", i))
            continue;
        if (k >= n) break;
        char what[64];
        const event_spot *x = &ev[k];
        snprintf(what, sizeof what, "EVENT %zu label", k);
        CX_EQ_STR(cx, what, e.label, x->label);
        snprintf(what, sizeof what, "EVENT %zu context", k);
        CX_EQ_STR(cx, what, e.context, x->context);
        snprintf(what, sizeof what, "EVENT %zu subject", k);
        CX_EQ_STR(cx, what, e.subject, x->subject);
        snprintf(what, sizeof what, "EVENT %zu time", k);
        CX_NEAR(cx, what, e.time, x->time, 0.0);
        snprintf(what, sizeof what, "EVENT %zu frame", k);
        CX_EQ_I(cx, what, e.frame, x->frame);
        snprintf(what, sizeof what, "EVENT %zu icon id", k);
        CX_EQ_I(cx, what, e.icon_id, x->icon);
        snprintf(what, sizeof what, "EVENT %zu status", k);
        CX_EQ_I(cx, what, e.status, 1);
        if (strcmp(x->label, "Foot Strike") == 0) {
            snprintf(what, sizeof what, "EVENT %zu description", k);
            CX_EQ_STR(cx, what, e.description, FOOT_STRIKE_DESC);
        }
        k++;
    }
    CX_EQ_U(cx, "EVENT-group events listed", k, n);
    c3d_close(f);
}

typedef struct header_event {
    const char *label;
    double time;
    int64_t frame;
} header_event;

/* sample_02 (50 Hz, first frame 1); times are the stored float32s. */
static const header_event s02[] = {
    {"RHS", 0.3799999952316284, 20},  {"STRT", 0.6800000071525574, 35},
    {"RMS", 0.7200000286102295, 37},  {"LHS", 0.8399999737739563, 43},
    {"RTO", 0.9200000166893005, 47},  {"LMS", 1.159999966621399, 59},
    {"STOP", 1.2000000476837158, 61}, {"LTO", 1.399999976158142, 71},
    {"EOF", 1.7599999904632568, 89},
};

/* sample_01 / sample_08 (50 Hz, first frame 1). */
static const header_event s01[] = {
    {"RIC", 2.7200000286102295, 137},
    {"RHS", 5.400000095367432, 271},
    {"RTO", 7.320000171661377, 367},
};

static void check_header_events(corpus_ctx *cx, const char *rel, const header_event *ev, size_t n)
{
    corpus_set_file(cx, rel);
    c3d_file *f = corpus_open(cx, rel, 0);
    if (f == NULL) return;
    const c3d_header *h = c3d_file_header(f);
    CX_EQ_U(cx, "header.event_label_key", h->event_label_key, 12345);
    CX_EQ_I(cx, "header.event_count", h->event_count, (long long)n);
    size_t k = 0;
    for (size_t i = 0; i < c3d_event_count(f) && k < n; i++) {
        c3d_event e;
        memset(&e, 0, sizeof e);
        if (c3d_event_at(f, i, &e) != C3D_OK || e.source != C3D_EVENT_HEADER) continue;
        char what[64];
        snprintf(what, sizeof what, "header event %zu label", k);
        CX_EQ_STR(cx, what, e.label, ev[k].label);
        snprintf(what, sizeof what, "header event %zu time", k);
        CX_NEAR(cx, what, e.time, ev[k].time, 0.0);
        snprintf(what, sizeof what, "header event %zu frame", k);
        CX_EQ_I(cx, what, e.frame, ev[k].frame);
        snprintf(what, sizeof what, "header event %zu status", k);
        CX_EQ_I(cx, what, e.status, 1);
        snprintf(what, sizeof what, "header event %zu context", k);
        CX_EQ_STR(cx, what, e.context, "");
        snprintf(what, sizeof what, "header.event_times[%zu]", k);
        CX_NEAR(cx, what, h->event_times[k], ev[k].time, 0.0);
        snprintf(what, sizeof what, "header.event_status[%zu]", k);
        CX_EQ_U(cx, what, h->event_status[k], 1);
        k++;
    }
    CX_EQ_U(cx, "header events listed", k, n);
    c3d_close(f);
}

void corpus_test_events(corpus_ctx *cx)
{
    check_event_group(cx, "sample_03/gait-pig.c3d", gait_pig, sizeof gait_pig / sizeof gait_pig[0]);
    check_event_group(cx, "sample_03/gait-pig-nz.c3d", gait_pig_nz,
                      sizeof gait_pig_nz / sizeof gait_pig_nz[0]);
    static const char *const s02_files[] = {"sample_02/pc_int.c3d", "sample_02/pc_real.c3d",
                                            "sample_02/sgi_int.c3d", "sample_02/sgi_real.c3d",
                                            "sample_02/dec_real.c3d"};
    for (size_t i = 0; i < sizeof s02_files / sizeof s02_files[0]; i++)
        check_header_events(cx, s02_files[i], s02, 9);
    check_header_events(cx, "sample_02/dec_int.c3d", s02, 8); /* genuinely 8: no EOF */
    check_header_events(cx, "sample_01/Eb015vr.c3d", s01, 3);
    check_header_events(cx, "sample_08/TESTBPI.c3d", s01, 3);
}

/* ------------------------------------------------------------------------ */

static void check_labels(corpus_ctx *cx, const c3d_file *f, const size_t *pidx,
                         const char *const *plab, size_t np, const size_t *aidx,
                         const char *const *alab, const char *const *aunit, size_t na)
{
    char what[64];
    for (size_t i = 0; i < np; i++) {
        snprintf(what, sizeof what, "point %zu label", pidx[i]);
        CX_EQ_STR(cx, what, c3d_point_label(f, pidx[i]), plab[i]);
    }
    for (size_t i = 0; i < na; i++) {
        snprintf(what, sizeof what, "channel %zu label", aidx[i]);
        CX_EQ_STR(cx, what, c3d_analog_label(f, aidx[i]), alab[i]);
        if (aunit) {
            snprintf(what, sizeof what, "channel %zu unit", aidx[i]);
            CX_EQ_STR(cx, what, c3d_analog_unit(f, aidx[i]), aunit[i]);
        }
    }
}

static int printable_name(const char *s)
{
    if (s == NULL || *s == '\0') return 0;
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || (unsigned char)*s > 0x7e) return 0;
    return 1;
}

void corpus_test_labels_params(corpus_ctx *cx)
{
    c3d_file *f;

    /* sample_01: 4-character labels; lookup is case-insensitive. */
    corpus_set_file(cx, "sample_01/Eb015vi.c3d");
    if ((f = corpus_open(cx, "sample_01/Eb015vi.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 25}, ai[] = {0, 15};
        static const char *const pl[] = {"RFT1", "pv4"}, *const al[] = {"FX1", "CH16"};
        static const char *const au[] = {"nt", "d.u."};
        check_labels(cx, f, pi, pl, 2, ai, al, au, 2);
        CX_EQ_STR(cx, "point units", c3d_kind_units(f, C3D_KIND_MARKER), "mm");
        CX_EQ_I(cx, "c3d_point_index(\"rft1\")", c3d_point_index(f, "rft1"), 0);
        CX_EQ_I(cx, "c3d_analog_index(\"ch16\")", c3d_analog_index(f, "ch16"), 15);
        CX_EQ_I(cx, "c3d_point_index(\"nosuch\")", c3d_point_index(f, "nosuch"), -1);
        c3d_close(f);
    }

    /* sample_04: subject-prefixed labels, 114 points (DEC int, 41 blocks). */
    corpus_set_file(cx, "sample_04/sub_labels.c3d");
    if ((f = corpus_open(cx, "sample_04/sub_labels.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 113}, ai[] = {0, 35};
        static const char *const pl[] = {"Matt:C7", "Matt:RHipPower"};
        static const char *const al[] = {"FX1", "EMG16"}, *const au[] = {"N", "V"};
        check_labels(cx, f, pi, pl, 2, ai, al, au, 2);
        c3d_close(f);
    }

    /* sample_24: POINT:LABELS[0] and ANALOG:LABELS[8..15] are blank:
     * generated, 1-based, per c3d.h ("POINT12", "ANALOG3"). */
    corpus_set_file(cx, "sample_24/MotionMonitorC3D.c3d");
    if ((f = corpus_open(cx, "sample_24/MotionMonitorC3D.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 1, 7}, ai[] = {7, 8, 15};
        static const char *const pl[] = {"POINT1", "M1", "M7"};
        static const char *const al[] = {"A8", "ANALOG9", "ANALOG16"};
        check_labels(cx, f, pi, pl, 3, ai, al, NULL, 3);
        CX_EQ_STR(cx, "point units", c3d_kind_units(f, C3D_KIND_MARKER), "m");
        c3d_close(f);
    }

    /* sample_20: no parameters, so every label is generated. */
    corpus_set_file(cx, "sample_20/phasespace_sample.c3d");
    if ((f = corpus_open(cx, "sample_20/phasespace_sample.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 39};
        static const char *const pl[] = {"POINT1", "POINT40"};
        check_labels(cx, f, pi, pl, 2, NULL, NULL, NULL, 0);
        CX_EQ_U(cx, "group count", c3d_group_count(f), 0);
        CX_EQ_U(cx, "parameter count", c3d_param_count(f), 0);
        CX_EQ_STR(cx, "point units", c3d_kind_units(f, C3D_KIND_MARKER), "");
        c3d_close(f);
    }

    /* sample_27: the 11 stored labels (see corpus_table.c on 11 vs 12). */
    corpus_set_file(cx, "sample_27/kyowadengyo.c3d");
    if ((f = corpus_open(cx, "sample_27/kyowadengyo.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 10}, ai[] = {0, 23};
        static const char *const pl[] = {"LSHO", "RMT5"}, *const al[] = {"1FX1", "3FZ4"};
        check_labels(cx, f, pi, pl, 2, ai, al, NULL, 2);
        c3d_close(f);
    }

    /* sample_35: the name has spaces; units include a Latin-1 degree sign
     * (byte 0xB0); POINT:DATA_START is stored as a byte; no POINT:UNITS. */
    const char *s35 = "sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d";
    corpus_set_file(cx, s35);
    if ((f = corpus_open(cx, s35, 0)) != NULL) {
        static const size_t ai[] = {0, 1, 2, 3};
        static const char *const al[] = {"Vastus medialis", "Vastus lateralis", "Angle", "Torque"};
        static const char *const au[] = {"uV", "uV", "\xb0", "Nm"};
        check_labels(cx, f, NULL, NULL, 0, ai, al, au, 4);
        CX_EQ_STR(cx, "point units", c3d_kind_units(f, C3D_KIND_MARKER), "");
        const c3d_param *p = c3d_find_param(f, "POINT:DATA_START");
        uint32_t v = 0;
        if (CX_CHECK(cx, p != NULL, "POINT:DATA_START missing")) {
            CX_EQ_I(cx, "POINT:DATA_START type", c3d_param_type(p), C3D_TYPE_BYTE);
            CX_CHECK(cx, c3d_param_uint(p, 0, &v) == C3D_OK && v == 4,
                     "POINT:DATA_START value %u, expected 4", v);
        }
        CX_EQ_U(cx, "group count", c3d_group_count(f), 2);
        CX_EQ_U(cx, "parameter count", c3d_param_count(f), 12);
        c3d_close(f);
    }

    /* sample_33: 186-block parameter section, 2947 parameters, 11 groups of
     * which two are named PROCESSING (ids 10 and 11; the first wins). */
    corpus_set_file(cx, "sample_33/bigparlove.c3d");
    if ((f = corpus_open(cx, "sample_33/bigparlove.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 156, 204}, ai[] = {0, 29};
        static const char *const pl[] = {"Sacr", "LForefootAngles", "LForefootMomentAbs"};
        /* the file labels its 5 plates' channels Fx..Mz alike: the 5th Mz
         * is reported as a duplicate and read as "Mz_5" */
        static const char *const al[] = {"Fx", "Mz_5"}, *const au[] = {"N", "Nmm"};
        check_labels(cx, f, pi, pl, 3, ai, al, au, 2);
        CX_EQ_U(cx, "group count", c3d_group_count(f), 11);
        CX_EQ_U(cx, "parameter count", c3d_param_count(f), 2947);
        const c3d_group *g = c3d_find_group(f, "processing");
        if (CX_CHECK(cx, g != NULL, "group PROCESSING not found"))
            CX_EQ_I(cx, "PROCESSING group id (first match)", c3d_group_id(g), 10);
        if (c3d_group_count(f) == 11) {
            CX_EQ_STR(cx, "group 9 name", c3d_group_name(c3d_group_at(f, 9)), "PROCESSING");
            CX_EQ_STR(cx, "group 10 name", c3d_group_name(c3d_group_at(f, 10)), "PROCESSING");
            CX_EQ_I(cx, "group 10 id", c3d_group_id(c3d_group_at(f, 10)), 11);
        }
        if (c3d_param_count(f) == 2947) {
            const c3d_param *last = c3d_param_at(f, 2946), *p1000 = c3d_param_at(f, 1000);
            double v = 0;
            CX_EQ_STR(cx, "last parameter", c3d_param_name(last), "LOffsetKneMZ");
            CX_EQ_STR(cx, "last parameter group", c3d_param_group_name(last), "PROCESSING");
            CX_EQ_U(cx, "last parameter offset", c3d_param_offset(last), 95644);
            CX_EQ_STR(cx, "parameter 1000", c3d_param_name(p1000), "LStaticOffsetFFXRot");
            CX_CHECK(cx,
                     c3d_param_double(p1000, 0, &v) == C3D_OK && v == (double)-45.707298278808594f,
                     "parameter 1000 value %.17g", v);
        }
        const c3d_param *sw = c3d_find_param(f, "MANUFACTURER:SOFTWARE");
        CX_EQ_STR(cx, "MANUFACTURER:SOFTWARE", sw ? c3d_param_string(sw, 0) : NULL, "Vicon Nexus");
        c3d_close(f);
    }

    /* sample_03/gait-pig: 36-block section, 76 parameters, last one
     * EVENT:GENERIC_FLAGS at byte 16696. */
    corpus_set_file(cx, "sample_03/gait-pig.c3d");
    if ((f = corpus_open(cx, "sample_03/gait-pig.c3d", 0)) != NULL) {
        static const size_t pi[] = {0, 76}, ai[] = {0, 29};
        static const char *const pl[] = {"A22:RKNE", "A22:RTOL"};
        static const char *const al[] = {"LFS", "MZ2"}, *const au[] = {"V", "Nm"};
        check_labels(cx, f, pi, pl, 2, ai, al, au, 2);
        CX_EQ_U(cx, "parameter count", c3d_param_count(f), 76);
        CX_EQ_U(cx, "group count", c3d_group_count(f), 9);
        size_t n = c3d_param_count(f);
        if (n > 0) {
            const c3d_param *last = c3d_param_at(f, n - 1);
            CX_EQ_STR(cx, "last parameter", c3d_param_name(last), "GENERIC_FLAGS");
            CX_EQ_STR(cx, "last parameter group", c3d_param_group_name(last), "EVENT");
            CX_EQ_U(cx, "last parameter offset", c3d_param_offset(last), 16696);
        }
        c3d_close(f);
    }

    /* sample_13/Dance: ANALOG:OFFSET is stored as float (0.0); converted. */
    corpus_set_file(cx, "sample_13/Dance.c3d");
    if ((f = corpus_open(cx, "sample_13/Dance.c3d", 0)) != NULL) {
        const c3d_param *p = c3d_find_param(f, "ANALOG:OFFSET");
        if (CX_CHECK(cx, p != NULL, "ANALOG:OFFSET missing"))
            CX_EQ_I(cx, "ANALOG:OFFSET type", c3d_param_type(p), C3D_TYPE_FLOAT);
        c3d_channel_scaling sc;
        memset(&sc, 0, sizeof sc);
        if (CX_CHECK(cx, c3d_analog_scaling(f, 7, &sc) == C3D_OK, "scaling channel 7")) {
            CX_NEAR(cx, "channel 7 offset", sc.offset, 0.0, 0.0);
            CX_NEAR(cx, "channel 7 gen_scale", sc.gen_scale, -1.0, 0.0);
        }
        c3d_close(f);
    }

    /* sample_18: only the records before the data start are real; no
     * group or parameter taken from the data bytes may appear, and the
     * five real groups with their key parameters are there. */
    corpus_set_file(cx, "sample_18/bad_parameter_section.c3d");
    if ((f = corpus_open(cx, "sample_18/bad_parameter_section.c3d", 0)) != NULL) {
        static const char *const groups[] = {"POINT", "ANALOG", "FORCE_PLATFORM", "EMG", "EVENT"};
        for (size_t i = 0; i < 5; i++)
            CX_CHECK(cx, c3d_find_group(f, groups[i]) != NULL, "group %s missing", groups[i]);
        for (size_t i = 0; i < c3d_group_count(f); i++)
            CX_CHECK(cx, printable_name(c3d_group_name(c3d_group_at(f, i))),
                     "group %zu has a garbage name (read from the data section)", i);
        for (size_t i = 0; i < c3d_param_count(f); i++)
            CX_CHECK(cx, printable_name(c3d_param_name(c3d_param_at(f, i))),
                     "parameter %zu has a garbage name (read from the data section)", i);
        const c3d_param *p = c3d_find_param(f, "EVENT:CONTEXTS");
        if (CX_CHECK(cx, p != NULL, "EVENT:CONTEXTS missing")) {
            CX_EQ_U(cx, "EVENT:CONTEXTS elements", c3d_param_elements(p), 6);
            CX_EQ_STR(cx, "EVENT:CONTEXTS[3]", c3d_param_string(p, 3), "Right");
        }
        CX_EQ_STR(cx, "point 44 label", c3d_point_label(f, 44), "P45");
        c3d_close(f);
    }

    /* No sample has LABELS2 / DESCRIPTIONS2 continuation parameters
     * (largest: 205 points in sample_33), checked over the whole corpus. */
    for (size_t i = 0; i < corpus_file_count(); i++) {
        const char *rel = corpus_file_at(i);
        corpus_set_file(cx, rel);
        f = corpus_open(cx, rel, C3D_OPEN_PARAMS_ONLY);
        if (f == NULL) continue;
        CX_CHECK(cx,
                 c3d_find_param(f, "POINT:LABELS2") == NULL &&
                     c3d_find_param(f, "ANALOG:LABELS2") == NULL,
                 "unexpected LABELS2");
        c3d_close(f);
    }
}
