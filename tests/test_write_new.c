/*
 * Writer, files made from nothing: c3d_new, points and channels, frames,
 * data, events and extra groups/parameters; saved in all six encodings and
 * read back with exactly the values put in.  Also the large cases: more
 * than 65535 frames (POINT:FRAMES as float, LONG_FRAMES, TRIAL fields,
 * header words 4/5) and more than 255 points and channels (LABELS full to
 * 255, then LABELS2 ..., the same for DESCRIPTIONS, SCALE, OFFSET, UNITS).
 */
#include "test_write_common.h"

#include <stdlib.h>

static const c3d_processor procs[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
static const char *const proc_names[3] = {"intel", "dec", "mips"};

/* ---- the small file ---------------------------------------------------------- */

#define NP   5
#define NC   3
#define SPF  4
#define NF   20
#define RATE 100.0
#define GEN  0.5

static const double ch_offset[NC] = {0, 2048, -100};
static const double ch_scale[NC] = {1.0, 0.01, -2.5};
static const char *const ch_units[NC] = {"N", "V", "deg"};

/* multiples of 0.25, so exact in integer storage at that scale */
static float px(int p, int f)
{
    return (float)(f * 1.25 + p * 100.0 - 300.0);
}
static float py(int p, int f)
{
    return (float)(-f * 0.5 + p * 7.75);
}
static float pz(int p, int f)
{
    return (float)(1500.0 - f - p * 0.25);
}
static int pvalid(int p, int f)
{
    return !(p == 3 && (f == 7 || f == 8));
}
static float pres(int p)
{
    return (float)((p + 1) * 0.5);
}
static uint8_t pcam(int p)
{
    return (uint8_t)(p * 3 + 1);
}
static float araw(int c, long s)
{
    return (float)((c * 7 + s * 13) % 4000 - 2000);
}

static void make_event(c3d_event *e, c3d_event_source src, const char *label, double time,
                       int status)
{
    memset(e, 0, sizeof *e);
    e->source = src;
    e->label = label;
    e->context = "";
    e->description = "";
    e->subject = "";
    e->time = time;
    e->status = status;
}

static c3d_file *make_small(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = RATE;
    o.samples_per_frame = SPF;
    o.gen_scale = GEN;
    o.point_units = "cm";
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_new(&f, &o, &err);
    if (!CHECK_MSG(st == C3D_OK && f, "c3d_new: %s", c3d_strerror(st))) return NULL;
    int ok = 1;
    for (int p = 0; p < NP; p++) {
        char label[16], desc[32];
        snprintf(label, sizeof label, "MK%d", p);
        snprintf(desc, sizeof desc, "marker number %d", p);
        size_t idx = 99;
        ok &= CHECK(c3d_add_point(f, label, desc, &idx) == C3D_OK);
        CHECK_EQ_UINT(idx, (unsigned)p);
    }
    for (int c = 0; c < NC; c++) {
        char label[16], desc[32];
        snprintf(label, sizeof label, "AN%d", c + 1);
        snprintf(desc, sizeof desc, "analog channel %d", c + 1);
        size_t idx = 99;
        ok &= CHECK(c3d_add_analog(f, label, desc, ch_units[c], ch_offset[c], ch_scale[c], &idx) ==
                    C3D_OK);
        CHECK_EQ_UINT(idx, (unsigned)c);
    }
    ok &= CHECK(c3d_set_frame_count(f, NF) == C3D_OK);
    float xyz[NF * NP * 3], res[NF * NP];
    uint8_t cam[NF * NP];
    for (int fr = 0; fr < NF; fr++)
        for (int p = 0; p < NP; p++) {
            size_t k = (size_t)fr * NP + (size_t)p;
            xyz[3 * k] = pvalid(p, fr) ? px(p, fr) : NAN;
            xyz[3 * k + 1] = py(p, fr);
            xyz[3 * k + 2] = pz(p, fr);
            res[k] = pres(p);
            cam[k] = pcam(p);
        }
    ok &= CHECK(c3d_set_point_data(f, 0, NF, NULL, 0, xyz, res, cam) == C3D_OK);
    float raw[NF * SPF * NC];
    for (long s = 0; s < NF * SPF; s++)
        for (int c = 0; c < NC; c++) raw[(size_t)s * NC + (size_t)c] = araw(c, s);
    ok &= CHECK(c3d_set_analog_raw(f, 0, NF * SPF, NULL, 0, raw) == C3D_OK);

    c3d_event e;
    make_event(&e, C3D_EVENT_HEADER, "RHS1", 0.25, 1);
    ok &= CHECK(c3d_add_event(f, &e, NULL) == C3D_OK);
    make_event(&e, C3D_EVENT_HEADER, "LTO", 0.5, 0);
    ok &= CHECK(c3d_add_event(f, &e, NULL) == C3D_OK);
    make_event(&e, C3D_EVENT_PARAMETER, "Foot Strike", 0.3125, 1);
    e.context = "Right";
    e.description = "heel contact";
    e.subject = "Bob";
    e.icon_id = 3;
    ok &= CHECK(c3d_add_event(f, &e, NULL) == C3D_OK);
    make_event(&e, C3D_EVENT_PARAMETER, "Foot Off", 75.5, 1);
    e.context = "Left";
    e.subject = "Bob";
    e.icon_id = 2;
    ok &= CHECK(c3d_add_event(f, &e, NULL) == C3D_OK);

    ok &= CHECK(c3d_add_group(f, "SUBJECTS", "who was measured") == C3D_OK);
    double used = 2;
    ok &= CHECK(c3d_set_param_numbers(f, "SUBJECTS:USED", C3D_TYPE_INT16, &used, 1) == C3D_OK);
    const char *names[2] = {"Bob", "Alice"};
    ok &= CHECK(c3d_set_param_strings(f, "SUBJECTS:NAMES", names, 2) == C3D_OK);
    double w[2] = {72.5, 60.25};
    ok &= CHECK(c3d_set_param_numbers(f, "SUBJECTS:WEIGHTS", C3D_TYPE_FLOAT, w, 2) == C3D_OK);
    uint8_t bytes[6] = {0, 1, 2, 200, 254, 255};
    int d23[2] = {2, 3};
    ok &=
        CHECK(c3d_set_param(f, "mygrp:bytes", C3D_TYPE_BYTE, 2, d23, bytes, "six bytes") == C3D_OK);
    float cube[8] = {1, -2, 3.5f, -4.25f, 1e-20f, 1e20f, 0, -0.125f};
    int d222[3] = {2, 2, 2};
    ok &= CHECK(c3d_set_param(f, "MYGRP:CUBE", C3D_TYPE_FLOAT, 3, d222, cube, NULL) == C3D_OK);
    int16_t i16[3] = {-32768, 0, 32767};
    int d3[1] = {3};
    ok &= CHECK(c3d_set_param(f, "MYGRP:I16", C3D_TYPE_INT16, 1, d3, i16, "ints") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "MANUFACTURER:SOFTWARE", "libc3d writer test") == C3D_OK);
    ok &= CHECK(c3d_set_locked(f, "SUBJECTS:NAMES", 1) == C3D_OK);
    ok &= CHECK(c3d_set_locked(f, "MYGRP", 1) == C3D_OK);
    ok &= CHECK(c3d_set_description(f, "MYGRP", "my group") == C3D_OK);
    if (!ok) {
        c3d_close(f);
        return NULL;
    }
    return f;
}

static void check_small_params(test_ctx *t, const c3d_file *b, const char *what)
{
    char buf[64];
    (void)buf;
    CHECK_MSG(c3d_find_group(b, "MANUFACTURER") != NULL, "%s: MANUFACTURER group", what);
    const c3d_group *g = c3d_find_group(b, "MYGRP");
    if (CHECK_MSG(g != NULL, "%s: MYGRP made by c3d_set_param", what)) {
        CHECK(c3d_group_locked(g) == 1);
        CHECK_EQ_STR(c3d_group_description(g), "my group");
        CHECK_EQ_STR(c3d_group_name(g), "MYGRP");
    }
    g = c3d_find_group(b, "SUBJECTS");
    if (CHECK(g != NULL)) {
        CHECK_EQ_STR(c3d_group_description(g), "who was measured");
        CHECK(c3d_group_locked(g) == 0);
    }
    const c3d_param *p = c3d_find_param(b, "SUBJECTS:USED");
    if (CHECK(p != NULL)) {
        CHECK_EQ_INT(c3d_param_type(p), C3D_TYPE_INT16);
        CHECK_EQ_INT(c3d_param_ndims(p), 0);
        int32_t v = 0;
        CHECK(c3d_param_int(p, 0, &v) == C3D_OK && v == 2);
    }
    p = c3d_find_param(b, "SUBJECTS:NAMES");
    if (CHECK(p != NULL)) {
        CHECK_EQ_INT(c3d_param_type(p), C3D_TYPE_CHAR);
        CHECK_EQ_INT(c3d_param_ndims(p), 2);
        CHECK_EQ_INT(c3d_param_dim(p, 0), 5);
        CHECK_EQ_INT(c3d_param_dim(p, 1), 2);
        CHECK_EQ_STR(c3d_param_string(p, 0), "Bob");
        CHECK_EQ_STR(c3d_param_string(p, 1), "Alice");
        CHECK(c3d_param_locked(p) == 1);
    }
    p = c3d_find_param(b, "SUBJECTS:WEIGHTS");
    if (CHECK(p != NULL)) {
        double v[2] = {0, 0};
        CHECK_EQ_INT(c3d_param_type(p), C3D_TYPE_FLOAT);
        CHECK(c3d_param_doubles(p, v, 2) == C3D_OK);
        CHECK_EQ_DBL(v[0], 72.5);
        CHECK_EQ_DBL(v[1], 60.25);
    }
    p = c3d_find_param(b, "MYGRP:BYTES");
    if (CHECK(p != NULL)) {
        static const uint8_t want[6] = {0, 1, 2, 200, 254, 255};
        CHECK_EQ_INT(c3d_param_type(p), C3D_TYPE_BYTE);
        CHECK(c3d_param_ndims(p) == 2 && c3d_param_dim(p, 0) == 2 && c3d_param_dim(p, 1) == 3);
        CHECK(c3d_param_data_size(p) == 6 && !memcmp(c3d_param_data(p), want, 6));
        CHECK_EQ_STR(c3d_param_description(p), "six bytes");
        CHECK_EQ_STR(c3d_param_name(p), "BYTES");
    }
    p = c3d_find_param(b, "MYGRP:CUBE");
    if (CHECK(p != NULL)) {
        static const float want[8] = {1, -2, 3.5f, -4.25f, 1e-20f, 1e20f, 0, -0.125f};
        CHECK(c3d_param_ndims(p) == 3 && c3d_param_dim(p, 2) == 2);
        double v[8];
        CHECK(c3d_param_doubles(p, v, 8) == C3D_OK);
        for (int i = 0; i < 8; i++) CHECK_EQ_DBL(v[i], (double)want[i]);
    }
    p = c3d_find_param(b, "MYGRP:I16");
    if (CHECK(p != NULL)) {
        int32_t v;
        CHECK(c3d_param_int(p, 0, &v) == C3D_OK && v == -32768);
        CHECK(c3d_param_int(p, 2, &v) == C3D_OK && v == 32767);
    }
    p = c3d_find_param(b, "MANUFACTURER:SOFTWARE");
    if (CHECK(p != NULL)) CHECK_EQ_STR(c3d_param_string(p, 0), "libc3d writer test");
    /* spec 7.10: the minimum parameter set */
    static const char *const needed[] = {
        "POINT:USED",         "POINT:DATA_START", "POINT:FRAMES",        "POINT:SCALE",
        "POINT:RATE",         "POINT:LABELS",     "POINT:DESCRIPTIONS",  "POINT:UNITS",
        "ANALOG:USED",        "ANALOG:RATE",      "ANALOG:GEN_SCALE",    "ANALOG:SCALE",
        "ANALOG:OFFSET",      "ANALOG:LABELS",    "ANALOG:DESCRIPTIONS", "ANALOG:UNITS",
        "FORCE_PLATFORM:USED"};
    for (size_t i = 0; i < sizeof needed / sizeof needed[0]; i++)
        CHECK_MSG(c3d_find_param(b, needed[i]) != NULL, "%s: %s missing", what, needed[i]);
}

/* Reads b back and compares with the inputs.  coord_tol / res_tol: 0 for
 * exact. */
static void check_small(test_ctx *t, const c3d_file *b, double coord_tol, double res_tol,
                        const char *what)
{
    c3d_info in;
    CHECK(c3d_file_info(b, &in) == C3D_OK);
    CHECK_EQ_UINT(in.points, NP);
    CHECK_EQ_UINT(in.analog_channels, NC);
    CHECK_EQ_UINT(in.samples_per_frame, SPF);
    CHECK_EQ_UINT(in.frames, NF);
    CHECK_EQ_UINT(in.first_frame, 1);
    CHECK_EQ_UINT(in.last_frame, NF);
    CHECK_EQ_DBL(in.point_rate, RATE);
    CHECK_EQ_DBL(in.analog_rate, RATE * SPF);
    CHECK_EQ_DBL(in.gen_scale, GEN);
    CHECK_EQ_UINT(in.events, 4);
    CHECK_EQ_STR(c3d_kind_units(b, C3D_KIND_MARKER), "cm");
    for (int p = 0; p < NP; p++) {
        char label[16], desc[32];
        snprintf(label, sizeof label, "MK%d", p);
        snprintf(desc, sizeof desc, "marker number %d", p);
        CHECK_EQ_STR(c3d_point_label(b, (size_t)p), label);
        CHECK_EQ_STR(c3d_point_description(b, (size_t)p), desc);
    }
    for (int c = 0; c < NC; c++) {
        char label[16], desc[32];
        snprintf(label, sizeof label, "AN%d", c + 1);
        snprintf(desc, sizeof desc, "analog channel %d", c + 1);
        CHECK_EQ_STR(c3d_analog_label(b, (size_t)c), label);
        CHECK_EQ_STR(c3d_analog_description(b, (size_t)c), desc);
        CHECK_EQ_STR(c3d_analog_unit(b, (size_t)c), ch_units[c]);
        c3d_channel_scaling sc;
        if (CHECK(c3d_analog_scaling(b, (size_t)c, &sc) == C3D_OK)) {
            CHECK_EQ_DBL(sc.offset, ch_offset[c]);
            CHECK_EQ_DBL(sc.scale, (double)(float)ch_scale[c]);
            CHECK_EQ_DBL(sc.gen_scale, GEN);
        }
    }
    const float *xyz = c3d_points(b), *res = c3d_residuals(b);
    const uint8_t *cam = c3d_cameras(b);
    REQUIRE(xyz && res && cam);
    size_t bad = 0;
    for (int fr = 0; fr < NF; fr++)
        for (int p = 0; p < NP; p++) {
            size_t k = (size_t)fr * NP + (size_t)p;
            if (!pvalid(p, fr)) {
                bad += !(isnan(xyz[3 * k]) && isnan(xyz[3 * k + 1]) && res[k] < 0 && cam[k] == 0);
                continue;
            }
            float want[3] = {px(p, fr), py(p, fr), pz(p, fr)};
            for (int i = 0; i < 3; i++)
                bad += !(fabs((double)xyz[3 * k + (size_t)i] - want[i]) <= coord_tol);
            bad += !(fabs((double)res[k] - pres(p)) <= res_tol);
            bad += cam[k] != pcam(p);
        }
    CHECK_MSG(bad == 0, "%s: %zu point values differ from the input", what, bad);
    const float *raw = c3d_analog_raw(b);
    const double *phys = c3d_analog_physical(b);
    REQUIRE(raw && phys);
    bad = 0;
    for (long s = 0; s < NF * SPF; s++)
        for (int c = 0; c < NC; c++) {
            size_t k = (size_t)s * NC + (size_t)c;
            bad += raw[k] != araw(c, s);
            double want = ((double)araw(c, s) - ch_offset[c]) * (double)(float)ch_scale[c] * GEN;
            bad += !(fabs(phys[k] - want) <= 1e-9 * (1 + fabs(want)));
        }
    CHECK_MSG(bad == 0, "%s: %zu analog values differ from the input", what, bad);

    c3d_event e;
    if (CHECK(c3d_event_at(b, 0, &e) == C3D_OK)) {
        CHECK_EQ_INT(e.source, C3D_EVENT_HEADER);
        CHECK_EQ_STR(e.label, "RHS1");
        CHECK_EQ_DBL(e.time, 0.25);
        CHECK_EQ_INT(e.frame, 26);
        CHECK_EQ_INT(e.status, 1);
    }
    if (CHECK(c3d_event_at(b, 1, &e) == C3D_OK)) {
        CHECK_EQ_INT(e.source, C3D_EVENT_HEADER);
        CHECK_EQ_STR(e.label, "LTO");
        CHECK_EQ_DBL(e.time, 0.5);
        CHECK_EQ_INT(e.frame, 51);
        CHECK_EQ_INT(e.status, 0);
    }
    if (CHECK(c3d_event_at(b, 2, &e) == C3D_OK)) {
        CHECK_EQ_INT(e.source, C3D_EVENT_PARAMETER);
        CHECK_EQ_STR(e.label, "Foot Strike");
        CHECK_EQ_STR(e.context, "Right");
        CHECK_EQ_STR(e.description, "heel contact");
        CHECK_EQ_STR(e.subject, "Bob");
        CHECK_EQ_DBL(e.time, 0.3125);
        CHECK_EQ_INT(e.frame, 32);
        CHECK_EQ_INT(e.icon_id, 3);
    }
    if (CHECK(c3d_event_at(b, 3, &e) == C3D_OK)) {
        CHECK_EQ_INT(e.source, C3D_EVENT_PARAMETER);
        CHECK_EQ_STR(e.label, "Foot Off");
        CHECK_EQ_STR(e.context, "Left");
        CHECK_EQ_DBL(e.time, 75.5);
        CHECK_EQ_INT(e.frame, 7551);
        CHECK_EQ_INT(e.icon_id, 2);
    }
    check_small_params(t, b, what);
}

/* Our own decoding of the saved bytes: header events, EVENT group, labels,
 * analog arrays, lock flags, new-file header bytes. */
static void check_small_bytes(test_ctx *t, const uint8_t *b, size_t n, const char *what)
{
    wt_params p;
    if (!CHECK_MSG(wt_parse(b, n, &p) == 0, "%s: %s", what, p.error)) {
        wt_params_free(&p);
        return;
    }
    int proc = p.proc;
    CHECK_MSG(b[0] == 2, "%s: parameters at block %d", what, b[0]);
    CHECK_MSG(b[p.start] == 0x01 && b[p.start + 1] == 0x50,
              "%s: new file's parameter header bytes 0-1 are %02x %02x (spec 10.8: 01 50)", what,
              b[p.start], b[p.start + 1]);
    /* header events (spec 8.1, 10.7) */
    CHECK_MSG(wt_hword(b, 150, proc) == 12345, "%s: word 150 = %u", what, wt_hword(b, 150, proc));
    CHECK_MSG(wt_hword(b, 151, proc) == 2, "%s: word 151 = %u", what, wt_hword(b, 151, proc));
    CHECK_MSG(wt_f32(b + 304, proc) == 0.25f && wt_f32(b + 308, proc) == 0.5f,
              "%s: header event times %g %g", what, (double)wt_f32(b + 304, proc),
              (double)wt_f32(b + 308, proc));
    CHECK_MSG(b[376] == 1 && b[377] == 0, "%s: header event status bytes %d %d", what, b[376],
              b[377]);
    CHECK_MSG(!memcmp(b + 396, "RHS1LTO ", 8), "%s: header event labels \"%.8s\"", what,
              (const char *)b + 396);
    CHECK_EQ_UINT(wt_hword(b, 4, proc), 1);
    CHECK_EQ_UINT(wt_hword(b, 5, proc), NF);
    char buf[300];
    const wt_rec *r = wt_find(&p, "POINT", "LABELS");
    if (CHECK_MSG(r && r->type == -1 && r->ndims == 2 && r->dims[1] == NP, "%s: POINT:LABELS",
                  what))
        CHECK_EQ_STR(wt_str(b, r, 4, buf, sizeof buf), "MK4");
    r = wt_find(&p, "POINT", "UNITS");
    if (CHECK(r != NULL)) CHECK_EQ_STR(wt_str(b, r, 0, buf, sizeof buf), "cm");
    r = wt_find(&p, "ANALOG", "OFFSET");
    if (CHECK_MSG(r && r->type == 2 && r->ndims == 1 && r->dims[0] == NC, "%s: ANALOG:OFFSET",
                  what))
        for (int c = 0; c < NC; c++) CHECK_EQ_DBL(wt_num(b, &p, r, (size_t)c), ch_offset[c]);
    r = wt_find(&p, "ANALOG", "SCALE");
    if (CHECK_MSG(r && r->type == 4 && r->dims[0] == NC, "%s: ANALOG:SCALE", what))
        for (int c = 0; c < NC; c++)
            CHECK_EQ_DBL(wt_num(b, &p, r, (size_t)c), (double)(float)ch_scale[c]);
    r = wt_find(&p, "ANALOG", "GEN_SCALE");
    if (CHECK(r && r->type == 4)) CHECK_EQ_DBL(wt_num(b, &p, r, 0), GEN);
    r = wt_find(&p, "EVENT", "USED");
    if (CHECK(r != NULL)) CHECK_EQ_UINT(wt_unum(b, &p, r, 0), 2);
    r = wt_find(&p, "EVENT", "TIMES");
    if (CHECK_MSG(r && r->type == 4 && r->ndims == 2 && r->dims[0] == 2 && r->dims[1] == 2,
                  "%s: EVENT:TIMES (2,2)", what)) {
        CHECK_EQ_DBL(wt_num(b, &p, r, 0), 0);
        CHECK_EQ_DBL(wt_num(b, &p, r, 1), 0.3125);
        CHECK_EQ_DBL(wt_num(b, &p, r, 2), 1);
        CHECK_EQ_DBL(wt_num(b, &p, r, 3), 15.5);
    }
    r = wt_find(&p, "EVENT", "CONTEXTS");
    if (CHECK(r != NULL)) CHECK_EQ_STR(wt_str(b, r, 1, buf, sizeof buf), "Left");
    r = wt_find(&p, "SUBJECTS", "NAMES");
    if (CHECK(r != NULL)) CHECK_MSG(r->locked, "%s: SUBJECTS:NAMES lock flag not stored", what);
    for (size_t i = 0; i < p.count; i++)
        if (p.rec[i].is_group && !strcmp(p.rec[i].name, "MYGRP"))
            CHECK_MSG(p.rec[i].locked && !strcmp(p.rec[i].desc, "my group"),
                      "%s: MYGRP record lock %d desc \"%s\"", what, p.rec[i].locked, p.rec[i].desc);
    wt_params_free(&p);
}

static void test_new_small_all_encodings(test_ctx *t)
{
    c3d_file *f = make_small(t);
    REQUIRE(f != NULL);
    for (int pi = 0; pi < 3; pi++)
        for (int s = 1; s <= 2; s++)
            for (int fixed = 0; fixed < 2; fixed++) {
                char what[128];
                snprintf(what, sizeof what, "new file %s %s scale %s", proc_names[pi],
                         s == 1 ? "int" : "float", fixed ? "0.25" : "auto");
                c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
                o.processor = procs[pi];
                o.storage = (c3d_storage)s;
                o.point_scale = fixed ? 0.25 : 0;
                void *out = NULL;
                size_t n = 0;
                c3d_error err;
                memset(&err, 0, sizeof err);
                c3d_status st = c3d_save_memory(f, &o, &out, &n, &err);
                if (!CHECK_MSG(st == C3D_OK, "%s: save: %s \"%s\"", what, c3d_strerror(st),
                               err.message ? err.message : ""))
                    continue;
                wt_layout lay;
                WT_CHECK_LAYOUT(out, n, what, &lay);
                CHECK_MSG(lay.proc == (int)procs[pi] && lay.storage == s, "%s: encoding %d/%d",
                          what, lay.proc, lay.storage);
                /* max |coordinate| of valid points is 1500 (z of point 0, frame 0) */
                double s_auto = 1500.0 / 32000.0;
                double scale = fixed ? 0.25 : s_auto;
                CHECK_MSG(fabs((double)lay.scale) == (double)(float)scale,
                          "%s: |POINT:SCALE| %.9g, expected %.9g", what, (double)lay.scale,
                          (double)(float)scale);
                CHECK_EQ_UINT(lay.points, NP);
                CHECK_EQ_UINT(lay.analog, NC);
                CHECK_EQ_UINT(lay.samples_per_frame, SPF);
                CHECK_EQ_UINT(lay.frames, NF);
                check_small_bytes(t, out, n, what);
                c3d_file *b = OPEN_MEM(out, n, NULL);
                if (b != NULL) {
                    /* float storage keeps coordinates exactly; integer storage
                     * within half a scale unit (all exact at 0.25); residuals
                     * are a byte times the scale in both */
                    double ct = s == 2 || fixed ? 0.0 : scale / 2 * 1.0001;
                    double rt = fixed ? 0.0 : scale / 2 * 1.0001;
                    check_small(t, b, ct, rt, what);
                    c3d_close(b);
                }
                c3d_free(out);
            }
    c3d_close(f);
}

/* The new-file encoding options: c3d_new with DEC integer, saved with no
 * options, is DEC integer. */
static void test_new_file_own_encoding(test_ctx *t)
{
    for (int pi = 0; pi < 3; pi++)
        for (int s = 1; s <= 2; s++) {
            c3d_new_options o = C3D_NEW_OPTIONS_INIT;
            o.point_rate = 60;
            o.processor = procs[pi];
            o.storage = (c3d_storage)s;
            c3d_file *f = NULL;
            if (!CHECK(c3d_new(&f, &o, NULL) == C3D_OK)) continue;
            c3d_info in;
            c3d_file_info(f, &in);
            CHECK_EQ_INT(in.processor, procs[pi]);
            CHECK_EQ_INT(in.storage, s);
            CHECK_EQ_UINT(in.points, 0);
            CHECK_EQ_UINT(in.frames, 0);
            CHECK(c3d_add_point(f, "A", NULL, NULL) == C3D_OK);
            CHECK(c3d_set_frame_count(f, 3) == C3D_OK);
            float xyz[9] = {1, 2, 3, 4, 5, 6, NAN, 0, 0};
            CHECK(c3d_set_point_data(f, 0, 3, NULL, 0, xyz, NULL, NULL) == C3D_OK);
            void *out = NULL;
            size_t n = 0;
            if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
                char what[64];
                snprintf(what, sizeof what, "new %s/%d, no options", proc_names[pi], s);
                wt_layout lay;
                WT_CHECK_LAYOUT(out, n, what, &lay);
                CHECK_EQ_INT(lay.proc, procs[pi]);
                CHECK_EQ_INT(lay.storage, s);
                CHECK_EQ_UINT(lay.frames, 3);
                CHECK_MSG(fabs((double)lay.scale) == (double)(float)(6.0 / 32000.0),
                          "%s: |scale| %.9g, expected max|coord|/32000 = %.9g", what,
                          (double)lay.scale, 6.0 / 32000.0);
                c3d_file *b = OPEN_MEM(out, n, NULL);
                if (b) {
                    const float *p = c3d_points(b);
                    const float *r = c3d_residuals(b);
                    double tol = s == 1 ? 6.0 / 32000.0 : 0.0;
                    REQUIRE(p && r);
                    for (int i = 0; i < 6; i++) CHECK_NEAR(p[i], xyz[i], tol);
                    CHECK(isnan(p[6]) && r[2] < 0);
                    CHECK(r[0] == 0 && r[1] == 0);
                    CHECK_EQ_STR(c3d_point_label(b, 0), "A");
                    CHECK_EQ_STR(c3d_kind_units(b, C3D_KIND_MARKER), "mm");
                    c3d_close(b);
                }
                c3d_free(out);
            }
            c3d_close(f);
        }
}

static void test_new_empty_file(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 120;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
    void *out = NULL;
    size_t n = 0;
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "empty new file", &lay);
        CHECK_EQ_UINT(lay.frames, 0);
        CHECK_EQ_UINT(lay.points, 0);
        CHECK_EQ_DBL(lay.rate, 120);
        c3d_file *b = OPEN_MEM(out, n, NULL);
        if (b) {
            c3d_info in;
            c3d_file_info(b, &in);
            CHECK_EQ_UINT(in.frames, 0);
            CHECK_EQ_UINT(in.points, 0);
            CHECK_EQ_UINT(in.analog_channels, 0);
            CHECK_EQ_UINT(c3d_event_count(b), 0);
            c3d_close(b);
        }
        c3d_free(out);
    }
    c3d_close(f);
}

static void test_new_refusals(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    c3d_file *f = (c3d_file *)&o;
    CHECK_EQ_INT(c3d_new(&f, &o, NULL), C3D_ERR_INVALID_ARG); /* rate 0 */
    CHECK(f == NULL);
    o.point_rate = 50;
    o.samples_per_frame = 2;
    REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
    CHECK_EQ_INT(c3d_add_point(f, "X1", NULL, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_add_point(f, "X1", NULL, NULL), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_add_point(f, "x1", NULL, NULL), C3D_ERR_EXISTS); /* labels: no case */
    CHECK_EQ_INT(c3d_add_analog(f, "C1", NULL, NULL, 0, 1, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_add_analog(f, "C1", NULL, NULL, 0, 1, NULL), C3D_ERR_EXISTS);
    CHECK_EQ_INT(c3d_add_analog(f, "C2", NULL, NULL, 0.5, 1, NULL), C3D_ERR_ENCODE);
    CHECK_EQ_INT(c3d_add_analog(f, "C3", NULL, NULL, 70000, 1, NULL), C3D_ERR_ENCODE);
    CHECK_EQ_UINT(c3d_find_param(f, "ANALOG:USED") != NULL, 1);
    c3d_info in;
    c3d_file_info(f, &in);
    CHECK_EQ_UINT(in.analog_channels, 1);
    c3d_event e;
    make_event(&e, C3D_EVENT_HEADER, "TOOLONG", 0.1, 1);
    CHECK_MSG(c3d_add_event(f, &e, NULL) != C3D_OK, "a 7-character header event label");
    make_event(&e, C3D_EVENT_HEADER, "E", 0.1, 1);
    for (int i = 0; i < 18; i++) {
        char l[5];
        snprintf(l, sizeof l, "E%d", i);
        e.label = l;
        CHECK(c3d_add_event(f, &e, NULL) == C3D_OK);
    }
    e.label = "E18";
    CHECK_MSG(c3d_add_event(f, &e, NULL) != C3D_OK, "a 19th header event");
    CHECK_EQ_UINT(c3d_event_count(f), 18);
    /* samples per frame change only while there are no analog samples */
    CHECK(c3d_set_frame_count(f, 2) == C3D_OK);
    CHECK(c3d_set_rates(f, 50, 3) != C3D_OK);
    c3d_close(f);
}

/* ---- more than 65535 frames ------------------------------------------------- */

#define BIGF 70000u

static void test_new_70000_frames(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 1000;
    o.samples_per_frame = 1;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
    CHECK(c3d_add_point(f, "P1", "", NULL) == C3D_OK);
    CHECK(c3d_add_point(f, "P2", "", NULL) == C3D_OK);
    CHECK(c3d_add_analog(f, "A1", "", "V", 0, 1, NULL) == C3D_OK);
    REQUIRE(c3d_set_frame_count(f, BIGF) == C3D_OK);
    float *xyz = malloc(sizeof(float) * BIGF * 2 * 3);
    float *raw = malloc(sizeof(float) * BIGF);
    REQUIRE(xyz && raw);
    for (uint32_t fr = 0; fr < BIGF; fr++) {
        for (int p = 0; p < 2; p++) {
            float *v = xyz + ((size_t)fr * 2 + (size_t)p) * 3;
            v[0] = (float)(fr % 4000) * 0.5f - 1000.0f;
            v[1] = (float)p * 10.0f + (float)(fr / 4000);
            v[2] = (float)(fr % 7);
        }
        raw[fr] = (float)((long)(fr % 60000) - 30000);
    }
    CHECK(c3d_set_point_data(f, 0, BIGF, NULL, 0, xyz, NULL, NULL) == C3D_OK);
    CHECK(c3d_set_analog_raw(f, 0, BIGF, NULL, 0, raw) == C3D_OK);
    for (int pi = 0; pi < 3; pi++)
        for (int s = 1; s <= 2; s++) {
            char what[64];
            snprintf(what, sizeof what, "70000 frames %s %s", proc_names[pi],
                     s == 1 ? "int" : "float");
            c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
            so.processor = procs[pi];
            so.storage = (c3d_storage)s;
            so.point_scale = 0.5;
            void *out = NULL;
            size_t n = 0;
            if (!CHECK_MSG(c3d_save_memory(f, &so, &out, &n, NULL) == C3D_OK, "%s: save", what))
                continue;
            const uint8_t *b = out;
            wt_layout lay;
            WT_CHECK_LAYOUT(b, n, what, &lay);
            CHECK_EQ_UINT(lay.frames, BIGF);
            /* spec 6.2 / 10.5 */
            CHECK_MSG(lay.first_frame == 1 && lay.last_frame == 65535,
                      "%s: header words 4/5 = %u/%u, expected 1/65535", what, lay.first_frame,
                      lay.last_frame);
            wt_params p;
            if (CHECK(wt_parse(b, n, &p) == 0)) {
                const wt_rec *r = wt_find(&p, "POINT", "FRAMES");
                CHECK_MSG(r && r->type == 4 && r->ndims == 0 && wt_num(b, &p, r, 0) == BIGF,
                          "%s: POINT:FRAMES not a float holding 70000", what);
                r = wt_find(&p, "POINT", "LONG_FRAMES");
                CHECK_MSG(r && r->type == 4 && wt_num(b, &p, r, 0) == BIGF,
                          "%s: POINT:LONG_FRAMES missing or wrong", what);
                r = wt_find(&p, "TRIAL", "ACTUAL_START_FIELD");
                CHECK_MSG(r && r->type == 2 && r->ndims == 1 && r->dims[0] == 2 &&
                              wt_unum(b, &p, r, 0) == 1 && wt_unum(b, &p, r, 1) == 0,
                          "%s: TRIAL:ACTUAL_START_FIELD missing or not (1, 0)", what);
                r = wt_find(&p, "TRIAL", "ACTUAL_END_FIELD");
                CHECK_MSG(r && r->type == 2 && r->ndims == 1 && r->dims[0] == 2 &&
                              wt_unum(b, &p, r, 0) == (BIGF & 0xFFFFu) &&
                              wt_unum(b, &p, r, 1) == (BIGF >> 16),
                          "%s: TRIAL:ACTUAL_END_FIELD missing or not (4464, 1)", what);
            }
            wt_params_free(&p);
            c3d_file *back = OPEN_MEM(b, n, NULL);
            if (back) {
                c3d_info in;
                c3d_file_info(back, &in);
                CHECK_EQ_UINT(in.frames, BIGF);
                CHECK_EQ_UINT(in.frames_declared, BIGF);
                CHECK_EQ_UINT(in.last_frame, BIGF);
                const float *px2 = c3d_points(back);
                const float *ar = c3d_analog_raw(back);
                REQUIRE(px2 && ar);
                size_t bad = 0;
                for (size_t i = 0; i < (size_t)BIGF * 6; i++) bad += px2[i] != xyz[i];
                for (size_t i = 0; i < BIGF; i++) bad += ar[i] != raw[i];
                CHECK_MSG(bad == 0, "%s: %zu values differ", what, bad);
                c3d_close(back);
            }
            c3d_free(out);
        }
    /* back below the limit: FRAMES an int16 again */
    CHECK(c3d_set_frame_count(f, 65534) == C3D_OK);
    void *out = NULL;
    size_t n = 0;
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "65534 frames", &lay);
        CHECK_EQ_UINT(lay.frames, 65534);
        CHECK_EQ_UINT(lay.last_frame, 65534);
        c3d_free(out);
    }
    /* exactly 65535: float (spec 10.5: uint16 only below 65535) */
    CHECK(c3d_set_frame_count(f, 65535) == C3D_OK);
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        wt_layout lay;
        WT_CHECK_LAYOUT(out, n, "65535 frames", &lay);
        CHECK_EQ_UINT(lay.frames, 65535);
        wt_params p;
        if (CHECK(wt_parse(out, n, &p) == 0)) {
            const wt_rec *r = wt_find(&p, "POINT", "FRAMES");
            CHECK_MSG(r && r->type == 4, "65535 frames: POINT:FRAMES not float");
        }
        wt_params_free(&p);
        c3d_free(out);
    }
    free(xyz);
    free(raw);
    c3d_close(f);
}

/* ---- more than 255 points and channels ------------------------------------ */

#define MANY 300

static void check_list(test_ctx *t, const uint8_t *b, const wt_params *p, const char *group,
                       const char *name, int count255, int count2, const char *fmt,
                       const char *what)
{
    char pname[64], want[64], buf[300];
    for (int part = 0; part < 2; part++) {
        snprintf(pname, sizeof pname, part ? "%s2" : "%s", name);
        const wt_rec *r = wt_find(p, group, pname);
        int n = part ? count2 : count255;
        if (!CHECK_MSG(r && r->type == -1 && r->ndims == 2 && r->dims[1] == n,
                       "%s: %s:%s missing or not (L, %d) (dims %d)", what, group, pname, n,
                       r ? r->dims[1] : -1))
            continue;
        size_t bad = 0;
        for (int i = 0; i < n; i++) {
            snprintf(want, sizeof want, fmt, part * 255 + i);
            bad += strcmp(wt_str(b, r, (size_t)i, buf, sizeof buf), want) != 0;
        }
        CHECK_MSG(bad == 0, "%s: %zu entries of %s:%s out of order", what, bad, group, pname);
    }
    snprintf(pname, sizeof pname, "%s3", name);
    CHECK_MSG(wt_find(p, group, pname) == NULL, "%s: unexpected %s:%s", what, group, pname);
}

static void check_numbers(test_ctx *t, const uint8_t *b, const wt_params *p, const char *name,
                          int type, double (*value)(int), const char *what)
{
    char pname[64];
    for (int part = 0; part < 2; part++) {
        snprintf(pname, sizeof pname, part ? "%s2" : "%s", name);
        const wt_rec *r = wt_find(p, "ANALOG", pname);
        int n = part ? MANY - 255 : 255;
        if (!CHECK_MSG(r && r->type == type && r->ndims == 1 && r->dims[0] == n,
                       "%s: ANALOG:%s missing or not (%d)", what, pname, n))
            continue;
        size_t bad = 0;
        for (int i = 0; i < n; i++) bad += wt_num(b, p, r, (size_t)i) != value(part * 255 + i);
        CHECK_MSG(bad == 0, "%s: %zu values of ANALOG:%s wrong", what, bad, pname);
    }
}

static double many_offset(int c)
{
    return c - 150;
}
static double many_scale(int c)
{
    return (double)(float)(0.001 * (c + 1));
}

static void test_new_300_points_and_channels(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100;
    o.samples_per_frame = 1;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
    for (int i = 0; i < MANY; i++) {
        char l[16], d[32], u[16];
        snprintf(l, sizeof l, "M%03d", i);
        snprintf(d, sizeof d, "marker %d", i);
        if (!CHECK(c3d_add_point(f, l, d, NULL) == C3D_OK)) break;
        snprintf(l, sizeof l, "A%03d", i);
        snprintf(d, sizeof d, "channel %d", i);
        snprintf(u, sizeof u, "U%d", i);
        if (!CHECK(c3d_add_analog(f, l, d, u, many_offset(i), many_scale(i), NULL) == C3D_OK))
            break;
    }
    REQUIRE(c3d_set_frame_count(f, 2) == C3D_OK);
    float xyz[2 * MANY * 3], raw[2 * MANY];
    for (int i = 0; i < 2 * MANY; i++) {
        xyz[3 * i] = (float)i;
        xyz[3 * i + 1] = (float)-i;
        xyz[3 * i + 2] = 0.5f * (float)i;
        raw[i] = (float)(i - 300);
    }
    CHECK(c3d_set_point_data(f, 0, 2, NULL, 0, xyz, NULL, NULL) == C3D_OK);
    CHECK(c3d_set_analog_raw(f, 0, 2, NULL, 0, raw) == C3D_OK);
    for (int pi = 0; pi < 3; pi++)
        for (int s = 1; s <= 2; s++) {
            char what[64];
            snprintf(what, sizeof what, "300x300 %s %s", proc_names[pi], s == 1 ? "int" : "float");
            c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
            so.processor = procs[pi];
            so.storage = (c3d_storage)s;
            so.point_scale = 0.5;
            void *out = NULL;
            size_t n = 0;
            if (!CHECK_MSG(c3d_save_memory(f, &so, &out, &n, NULL) == C3D_OK, "%s: save", what))
                continue;
            const uint8_t *b = out;
            wt_layout lay;
            WT_CHECK_LAYOUT(b, n, what, &lay);
            CHECK_EQ_UINT(lay.points, MANY);
            CHECK_EQ_UINT(lay.analog, MANY);
            wt_params p;
            if (CHECK(wt_parse(b, n, &p) == 0)) {
                check_list(t, b, &p, "POINT", "LABELS", 255, MANY - 255, "M%03d", what);
                check_list(t, b, &p, "POINT", "DESCRIPTIONS", 255, MANY - 255, "marker %d", what);
                check_list(t, b, &p, "ANALOG", "LABELS", 255, MANY - 255, "A%03d", what);
                check_list(t, b, &p, "ANALOG", "DESCRIPTIONS", 255, MANY - 255, "channel %d", what);
                check_list(t, b, &p, "ANALOG", "UNITS", 255, MANY - 255, "U%d", what);
                check_numbers(t, b, &p, "OFFSET", 2, many_offset, what);
                check_numbers(t, b, &p, "SCALE", 4, many_scale, what);
            }
            wt_params_free(&p);
            c3d_file *back = OPEN_MEM(b, n, NULL);
            if (back) {
                size_t bad = 0;
                for (int i = 0; i < MANY; i++) {
                    char l[16], u[16];
                    snprintf(l, sizeof l, "M%03d", i);
                    bad += strcmp(c3d_point_label(back, (size_t)i), l) != 0;
                    bad += c3d_point_index(back, l) != i;
                    snprintf(l, sizeof l, "A%03d", i);
                    bad += strcmp(c3d_analog_label(back, (size_t)i), l) != 0;
                    snprintf(u, sizeof u, "U%d", i);
                    bad += strcmp(c3d_analog_unit(back, (size_t)i), u) != 0;
                    c3d_channel_scaling sc;
                    bad += c3d_analog_scaling(back, (size_t)i, &sc) != C3D_OK ||
                           sc.offset != many_offset(i) || sc.scale != many_scale(i);
                }
                const float *bx = c3d_points(back), *br = c3d_analog_raw(back);
                REQUIRE(bx && br);
                for (int i = 0; i < 2 * MANY * 3; i++) bad += bx[i] != xyz[i];
                for (int i = 0; i < 2 * MANY; i++) bad += br[i] != raw[i];
                CHECK_MSG(bad == 0, "%s: %zu labels, units, scalings or values wrong", what, bad);
                c3d_close(back);
            }
            c3d_free(out);
        }
    /* down to 255: the continuation parameters go (LABELS full, no LABELS2) */
    for (int i = 0; i < MANY - 255; i++) {
        CHECK(c3d_remove_point(f, 0) == C3D_OK);
        CHECK(c3d_remove_analog(f, 0) == C3D_OK);
    }
    CHECK(c3d_find_param(f, "POINT:LABELS2") == NULL);
    CHECK(c3d_find_param(f, "ANALOG:SCALE2") == NULL);
    void *out = NULL;
    size_t n = 0;
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
        WT_CHECK_LAYOUT(out, n, "255x255", NULL);
        wt_params p;
        if (CHECK(wt_parse(out, n, &p) == 0)) {
            static const char *const gone[][2] = {
                {"POINT", "LABELS2"},       {"POINT", "DESCRIPTIONS2"}, {"ANALOG", "LABELS2"},
                {"ANALOG", "SCALE2"},       {"ANALOG", "OFFSET2"},      {"ANALOG", "UNITS2"},
                {"ANALOG", "DESCRIPTIONS2"}};
            for (size_t i = 0; i < sizeof gone / sizeof gone[0]; i++)
                CHECK_MSG(wt_find(&p, gone[i][0], gone[i][1]) == NULL, "255x255: %s:%s left",
                          gone[i][0], gone[i][1]);
            const wt_rec *r = wt_find(&p, "POINT", "LABELS");
            char buf[64];
            if (CHECK(r && r->dims[1] == 255)) {
                CHECK_EQ_STR(wt_str(out, r, 0, buf, sizeof buf), "M045");
                CHECK_EQ_STR(wt_str(out, r, 254, buf, sizeof buf), "M299");
            }
        }
        wt_params_free(&p);
        c3d_free(out);
    }
    c3d_close(f);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_new_small_all_encodings);
    TEST_RUN(&t, test_new_file_own_encoding);
    TEST_RUN(&t, test_new_empty_file);
    TEST_RUN(&t, test_new_refusals);
    TEST_RUN(&t, test_new_70000_frames);
    TEST_RUN(&t, test_new_300_points_and_channels);
    return test_finish(&t);
}
