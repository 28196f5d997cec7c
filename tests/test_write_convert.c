/*
 * Writer, change of encoding: every sample file saved in each of the six
 * encodings (Intel / DEC / SGI-MIPS x integer / float), checked byte by
 * byte against the layout rules and read back: the same parameters in the
 * same order (layout parameters equal to the new layout), points within one
 * POINT:SCALE unit when integer storage is involved (identical float to
 * float), the same invalid / residual / camera pattern, identical analog
 * raw samples and events.  Conversions the data cannot survive are refused
 * with C3D_ERR_ENCODE: the list of refused integer conversions is pinned.
 */
#include "test_write_common.h"

#include <stdlib.h>

static const c3d_processor procs[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
static const char *const proc_names[3] = {"intel", "dec", "mips"};

/* Float files whose analog samples are not integers in the 16-bit range
 * (raw ADC counts); integer storage must refuse them.  Not in the list:
 * sample_07/16bitanalog.c3d, whose counts 0..65535 around OFFSET 32767 are
 * read as offset binary (no ANALOG:FORMAT, spec 5), so they fit uint16. */
static const char *const int_refused[] = {
    "sample_13/Dance.c3d",
    "sample_13/Dance1.c3d",
    "sample_13/golfswing.c3d",
    "sample_13/golfswing1.c3d",
    "sample_15/FP1.C3D",
    "sample_15/FP2.C3D",
    "sample_22/BKINtechnologies.c3d",
    "sample_24/MotionMonitorC3D.c3d",
    "sample_25/analogfpscale03.c3d",
    "sample_25/analogfpscale04.c3d",
    "sample_28/dynamic.C3D",
    "sample_28/standing.C3D",
    "sample_28/type1.C3D",
    "sample_30/admarche2.c3d",
    "sample_30/emgwl.c3d",
    "sample_33/bigparlove.c3d",
    "sample_35/Mega Electronics Isokinetic EMG Angle Torque Sample File.c3d",
};
#define NREFUSED (sizeof int_refused / sizeof int_refused[0])

static int pinned_refused(const char *name)
{
    for (size_t i = 0; i < NREFUSED; i++)
        if (!strcmp(int_refused[i], name)) return 1;
    return 0;
}

/* DEC F-floating holds finite values with 2^-128 <= |v| < 2^127, and 0. */
static int dec_ok(double v)
{
    if (!isfinite(v)) return 0;
    double a = fabs(v);
    return a == 0.0 || (a >= ldexp(1.0, -128) && a < ldexp(1.0, 127));
}

typedef struct source_facts {
    int analog_int;   /* every raw sample an integer in the 16-bit range */
    int dec_ok;       /* every float the file holds fits DEC */
    double max_coord; /* max |coordinate| of valid points */
    double max_res;   /* largest residual */
    char dec_why[128];
} source_facts;

static void facts_of(const c3d_file *f, source_facts *sf)
{
    memset(sf, 0, sizeof *sf);
    c3d_info in;
    c3d_file_info(f, &in);
    sf->analog_int = 1;
    sf->dec_ok = 1;
    const float *raw = c3d_analog_raw(f);
    size_t na = (size_t)c3d_analog_samples(f) * in.analog_channels;
    double lo = in.analog_format == C3D_ANALOG_UNSIGNED ? 0 : -32768;
    double hi = in.analog_format == C3D_ANALOG_UNSIGNED ? 65535 : 32767;
    for (size_t i = 0; raw && i < na; i++) {
        double v = raw[i];
        if (v != floor(v) || v < lo || v > hi) sf->analog_int = 0;
        if (!dec_ok(v) && sf->dec_ok) {
            sf->dec_ok = 0;
            snprintf(sf->dec_why, sizeof sf->dec_why, "analog sample %zu = %g", i, v);
        }
    }
    const float *xyz = c3d_points(f);
    const float *res = c3d_residuals(f);
    size_t np = (size_t)in.frames * in.points;
    for (size_t k = 0; xyz && k < np; k++) {
        if (res[k] < 0) continue;
        if (res[k] > sf->max_res) sf->max_res = res[k];
        for (int i = 0; i < 3; i++) {
            double v = xyz[3 * k + (size_t)i];
            if (isfinite(v) && fabs(v) > sf->max_coord) sf->max_coord = fabs(v);
            if (!dec_ok(v) && sf->dec_ok) {
                sf->dec_ok = 0;
                snprintf(sf->dec_why, sizeof sf->dec_why, "coordinate %zu = %g", k, v);
            }
        }
    }
    for (size_t i = 0; i < c3d_param_count(f); i++) {
        const c3d_param *p = c3d_param_at(f, i);
        if (c3d_param_type(p) != C3D_TYPE_FLOAT) continue;
        const float *v = c3d_param_data(p);
        for (size_t k = 0; k < c3d_param_data_size(p) / 4; k++) {
            float x;
            memcpy(&x, v + k, sizeof x);
            if (!dec_ok(x) && sf->dec_ok) {
                sf->dec_ok = 0;
                snprintf(sf->dec_why, sizeof sf->dec_why, "%s:%s[%zu] = %g",
                         c3d_param_group_name(p), c3d_param_name(p), k, (double)x);
            }
        }
    }
    const c3d_header *h = c3d_file_header(f);
    for (int i = 0; i < C3D_HEADER_EVENTS; i++)
        if (!dec_ok(h->event_times[i]) && sf->dec_ok) {
            sf->dec_ok = 0;
            snprintf(sf->dec_why, sizeof sf->dec_why, "header event time %d = %g", i,
                     (double)h->event_times[i]);
        }
    if (!dec_ok(h->frame_rate) && sf->dec_ok) {
        sf->dec_ok = 0;
        snprintf(sf->dec_why, sizeof sf->dec_why, "header rate %g", (double)h->frame_rate);
    }
}

/* Points, residuals, cameras and analog of b against a. */
static void compare_data(test_ctx *t, const c3d_file *a, const c3d_file *b, double tol, double rtol,
                         const char *what)
{
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    size_t np = (size_t)ia.frames * ia.points;
    const float *xa = c3d_points(a), *xb = c3d_points(b);
    const float *ra = c3d_residuals(a), *rb = c3d_residuals(b);
    const uint8_t *ca = c3d_cameras(a), *cb = c3d_cameras(b);
    if (np && !CHECK_MSG(xa && xb && ra && rb && ca && cb, "%s: point arrays missing", what))
        return;
    size_t bad_xyz = 0, bad_pattern = 0, bad_res = 0, bad_cam = 0;
    double worst_res = 0;
    for (size_t k = 0; k < np; k++) {
        int va = ra[k] >= 0, vb = rb[k] >= 0;
        if (va != vb) {
            if (bad_pattern++ < 3)
                CHECK_MSG(0, "%s: point entry %zu valid %d -> %d", what, k, va, vb);
            continue;
        }
        if (!va) {
            if (!(isnan(xb[3 * k]) && isnan(xb[3 * k + 1]) && isnan(xb[3 * k + 2]))) bad_pattern++;
            continue;
        }
        for (int i = 0; i < 3; i++) {
            double x = xa[3 * k + (size_t)i], y = xb[3 * k + (size_t)i];
            int ok = tol == 0 ? (x == y) : fabs(x - y) <= tol + 1e-6 * fabs(x);
            if (!ok && bad_xyz++ < 3)
                CHECK_MSG(0, "%s: coordinate %zu.%d %.9g -> %.9g (tolerance %g)", what, k, i, x, y,
                          tol);
        }
        double dr = fabs((double)ra[k] - (double)rb[k]);
        int rok = rtol == 0 ? ra[k] == rb[k] : dr <= rtol + 1e-6 * fabs((double)ra[k]);
        if (!rok) {
            if (dr > worst_res) worst_res = dr;
            if (bad_res++ < 3)
                CHECK_MSG(0, "%s: residual %zu %.9g -> %.9g (tolerance %g)", what, k, (double)ra[k],
                          (double)rb[k], rtol);
        }
        if (ca[k] != cb[k] && bad_cam++ < 3)
            CHECK_MSG(0, "%s: cameras %zu 0x%02x -> 0x%02x", what, k, ca[k], cb[k]);
    }
    CHECK_MSG(bad_xyz == 0, "%s: %zu coordinates off", what, bad_xyz);
    CHECK_MSG(bad_pattern == 0, "%s: %zu entries changed validity", what, bad_pattern);
    CHECK_MSG(bad_res == 0, "%s: %zu residuals off (worst by %g)", what, bad_res, worst_res);
    CHECK_MSG(bad_cam == 0, "%s: %zu camera masks changed", what, bad_cam);

    CHECK_EQ_UINT(c3d_analog_samples(b), c3d_analog_samples(a));
    size_t na = (size_t)c3d_analog_samples(a) * ia.analog_channels;
    const float *aa = c3d_analog_raw(a), *ab = c3d_analog_raw(b);
    if (na && CHECK_MSG(aa && ab, "%s: analog arrays missing", what)) {
        size_t bad = 0;
        for (size_t i = 0; i < na; i++)
            if (aa[i] != ab[i] && bad++ < 3)
                CHECK_MSG(0, "%s: analog raw %zu %.9g -> %.9g", what, i, (double)aa[i],
                          (double)ab[i]);
        CHECK_MSG(bad == 0, "%s: %zu analog samples changed", what, bad);
    }
}

typedef struct tally {
    size_t converted, refused_int, refused_dec, skipped;
} tally;

static void convert_one(test_ctx *t, const char *name, const uint8_t *bytes, size_t size,
                        const c3d_file *a, const source_facts *sf, int pi, c3d_storage storage,
                        tally *tl, int *int_refusals)
{
    char what[512];
    (void)size;
    snprintf(what, sizeof what, "%s -> %s %s", name, proc_names[pi],
             storage == C3D_STORAGE_INT ? "int" : "float");
    c3d_info ia;
    c3d_file_info(a, &ia);
    int from_ieee = ia.processor != C3D_PROC_DEC;
    int expect_int_refusal = storage == C3D_STORAGE_INT && !sf->analog_int;
    int expect_dec_refusal = procs[pi] == C3D_PROC_DEC && from_ieee && !sf->dec_ok;

    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.processor = procs[pi];
    o.storage = storage;
    void *out = NULL;
    size_t n = 0;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_save_memory(a, &o, &out, &n, &err);
    if (expect_int_refusal || expect_dec_refusal) {
        CHECK_MSG(st == C3D_ERR_ENCODE, "%s: expected C3D_ERR_ENCODE (%s), got %s", what,
                  expect_int_refusal ? "analog samples not 16-bit integers" : sf->dec_why,
                  c3d_strerror(st));
        if (st == C3D_OK) c3d_free(out);
        if (expect_int_refusal) {
            tl->refused_int++;
            if (st == C3D_ERR_ENCODE) (*int_refusals)++;
        } else {
            tl->refused_dec++;
        }
        return;
    }
    if (!CHECK_MSG(st == C3D_OK, "%s: save failed: %s \"%s\" (%s)", what, c3d_strerror(st),
                   err.message ? err.message : "", err.param))
        return;
    tl->converted++;
    const uint8_t *nb = out;
    if (procs[pi] == ia.processor && storage == ia.storage) {
        /* no change of encoding: the original bytes, damaged or not */
        CHECK_MSG(n == size && memcmp(nb, bytes, size) == 0,
                  "%s: saving in the file's own encoding changed the bytes", what);
        c3d_free(out);
        return;
    }
    wt_layout lay;
    WT_CHECK_LAYOUT(nb, n, what, &lay);
    CHECK_MSG(lay.proc == (int)procs[pi], "%s: processor byte %d", what, lay.proc);
    CHECK_MSG(lay.storage == (int)storage, "%s: POINT:SCALE %g gives the wrong storage", what,
              (double)lay.scale);
    CHECK_MSG(lay.points == ia.points && lay.analog == ia.analog_channels &&
                  lay.frames == ia.frames,
              "%s: layout %u points %u channels %u frames, source %u/%u/%u", what, lay.points,
              lay.analog, (unsigned)lay.frames, ia.points, ia.analog_channels, ia.frames);
    if (ia.analog_channels)
        CHECK_MSG(lay.samples_per_frame == ia.samples_per_frame, "%s: %u samples per frame, was %u",
                  what, lay.samples_per_frame, ia.samples_per_frame);
    CHECK_MSG(lay.rate == (double)(float)ia.point_rate, "%s: rate %g, was %g", what, lay.rate,
              ia.point_rate);

    /* POINT:SCALE policy */
    double src = fabs(ia.point_scale), s;
    if (storage == C3D_STORAGE_INT) {
        if (ia.storage == C3D_STORAGE_INT && src > 0)
            s = src; /* integer data always fit their own scale */
        else
            s = sf->max_coord > 0 ? sf->max_coord / 32000.0 : (src > 0 ? src : 1.0);
        /* spec 4.2: max|coordinate| / 32000 — but no finer than the largest
         * residual allows, since the residual byte holds residual / SCALE up
         * to 255 (else residuals would be clipped silently) */
        if (!(ia.storage == C3D_STORAGE_INT && src > 0) && sf->max_res / 255.0 > s)
            s = sf->max_res / 255.0;
        CHECK_MSG(lay.scale == (float)s, "%s: POINT:SCALE %.9g, expected %.9g", what,
                  (double)lay.scale, (double)(float)s);
    } else {
        s = src > 0 ? src : 1.0;
        CHECK_MSG(lay.scale == -(float)s, "%s: POINT:SCALE %.9g, expected %.9g", what,
                  (double)lay.scale, -(double)(float)s);
    }
    double unit = fabs((double)lay.scale);

    /* header words the writer must keep (spec 10.13, 10.14) */
    int sp = (int)ia.processor, tp = (int)procs[pi];
    CHECK_MSG(memcmp(bytes + 24, nb + 24, 270) == 0 && memcmp(bytes + 468, nb + 468, 44) == 0,
              "%s: reserved header words changed", what);
    CHECK_MSG(wt_hword(bytes, 4, sp) == wt_hword(nb, 4, tp) &&
                  wt_hword(bytes, 6, sp) == wt_hword(nb, 6, tp) &&
                  wt_hword(bytes, 148, sp) == wt_hword(nb, 148, tp) &&
                  wt_hword(bytes, 149, sp) == wt_hword(nb, 149, tp) &&
                  wt_hword(bytes, 150, sp) == wt_hword(nb, 150, tp) &&
                  wt_hword(bytes, 151, sp) == wt_hword(nb, 151, tp),
              "%s: header words 4/6/148-151 changed", what);

    /* private blocks before and after the parameter section are kept
     * (spec 1: "extra blocks may sit between"; 10.12: preserve) */
    if (lay.ok && bytes[0] > 2) {
        size_t pre = (size_t)(bytes[0] - 2) * 512;
        CHECK_MSG(nb[0] == bytes[0] && n >= 512 + pre && !memcmp(nb + 512, bytes + 512, pre),
                  "%s: the %zu bytes before the parameters (block %d) not kept", what, pre,
                  bytes[0]);
    }
    wt_params sp_params;
    memset(&sp_params, 0, sizeof sp_params);
    if (lay.ok && wt_parse(bytes, size, &sp_params) == 0) {
        /* the original's sections: records end at sp_params.end; the
         * section is the larger of the declared and the needed blocks */
        size_t declared_end = sp_params.start + (size_t)sp_params.blocks * 512;
        size_t needed_end = (sp_params.end + 511) / 512 * 512;
        size_t sec_end = declared_end > needed_end ? declared_end : needed_end;
        size_t data_at = (size_t)(ia.data_start ? ia.data_start - 1 : 0) * 512;
        if (data_at > sec_end) {
            size_t gap = data_at - sec_end, dst_at = (size_t)(lay.data_start - 1) * 512;
            CHECK_MSG(dst_at >= gap && dst_at <= n &&
                          !memcmp(nb + dst_at - gap, bytes + sec_end, gap),
                      "%s: the %zu private bytes after the parameters not kept before the data",
                      what, gap);
        }
    }
    wt_params_free(&sp_params);

    c3d_file *b = NULL;
    st = c3d_open_memory(&b, nb, n, NULL, &err);
    if (CHECK_MSG(st == C3D_OK, "%s: reopen failed: %s", what, c3d_strerror(st))) {
        c3d_info ib;
        c3d_file_info(b, &ib);
        CHECK_MSG(ib.frames == ia.frames && ib.frames_declared == ia.frames,
                  "%s: %u frames (%u declared), source decoded %u", what, ib.frames,
                  ib.frames_declared, ia.frames);
        CHECK_MSG(ib.first_frame == ia.first_frame, "%s: first frame %u, was %u", what,
                  ib.first_frame, ia.first_frame);
        /* offset-binary data inferred without ANALOG:FORMAT: the writer may
         * declare it (and only then) */
        int inferred =
            ia.analog_format == C3D_ANALOG_UNSIGNED && c3d_find_param(a, "ANALOG:FORMAT") == NULL;
        const char *const with_format[] = {"POINT:USED",  "POINT:SCALE",   "POINT:DATA_START",
                                           "POINT:RATE",  "POINT:FRAMES",  "ANALOG:USED",
                                           "ANALOG:RATE", "ANALOG:FORMAT", NULL};
        wt_compare_params(t, a, b, inferred ? with_format : wt_layout_params, what);
        const c3d_param *fmt = c3d_find_param(b, "ANALOG:FORMAT");
        if (inferred && fmt != NULL)
            CHECK_MSG(c3d_param_string(fmt, 0) && !strcmp(c3d_param_string(fmt, 0), "UNSIGNED"),
                      "%s: ANALOG:FORMAT added as \"%s\"", what, c3d_param_string(fmt, 0));
        CHECK_MSG(ib.analog_format == ia.analog_format, "%s: analog format %d, was %d", what,
                  (int)ib.analog_format, (int)ia.analog_format);
        int exact = storage == C3D_STORAGE_FLOAT;
        int same_scale = (float)unit == (float)src;
        compare_data(t, a, b, exact ? 0.0 : unit, exact && same_scale ? 0.0 : unit, what);
        wt_compare_events(t, a, b, what);
        c3d_close(b);
    }
    c3d_free(out);
}

static void test_convert_every_sample(test_ctx *t)
{
    if (!wt_have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    char **list = NULL;
    size_t n = wt_list_samples(&list);
    tally tl = {0, 0, 0, 0};
    int int_refusals_seen[256] = {0};
    size_t refused_files = 0;
    for (size_t i = 0; i < n && i < 256; i++) {
        char path[4096];
        wt_sample_path(path, sizeof path, list[i]);
        size_t size = 0;
        uint8_t *bytes = wt_read_file(path, &size);
        if (!CHECK_MSG(bytes != NULL, "cannot read %s", path)) continue;
        c3d_file *a = NULL;
        if (!CHECK_MSG(c3d_open_memory(&a, bytes, size, NULL, NULL) == C3D_OK, "open %s",
                       list[i])) {
            free(bytes);
            continue;
        }
        source_facts sf;
        facts_of(a, &sf);
        /* the pinned list and the data agree */
        CHECK_MSG(pinned_refused(list[i]) == !sf.analog_int,
                  "%s: pinned as %s integer conversion, but its analog samples %s 16-bit "
                  "integers",
                  list[i], pinned_refused(list[i]) ? "refusing" : "allowing",
                  sf.analog_int ? "are" : "are not");
        for (int pi = 0; pi < 3; pi++)
            for (int s = 1; s <= 2; s++)
                convert_one(t, list[i], bytes, size, a, &sf, pi, (c3d_storage)s, &tl,
                            &int_refusals_seen[i]);
        if (!sf.analog_int) {
            refused_files++;
            CHECK_MSG(int_refusals_seen[i] == 3,
                      "%s: integer conversion refused for %d of 3 processors", list[i],
                      int_refusals_seen[i]);
        }
        c3d_close(a);
        free(bytes);
    }
    CHECK_MSG(refused_files == NREFUSED, "%zu files refuse integer storage, %zu pinned",
              refused_files, (size_t)NREFUSED);
    printf("    %zu conversions written and checked, %zu refused for integer storage "
           "(%zu files), %zu refused for DEC\n",
           tl.converted, tl.refused_int, refused_files, tl.refused_dec);
    wt_free_list(list, n);
}

/* The generated file in every encoding converted to every other one: the
 * values must be exactly c3dgen's inputs (all multiples of the scale). */
static void test_convert_generated(test_ctx *t)
{
    for (int sp = 0; sp < 3; sp++)
        for (int ss = 1; ss <= 2; ss++) {
            size_t size = 0;
            uint8_t *bytes = wg_build((int)procs[sp], ss, &size);
            c3d_file *a = OPEN_MEM(bytes, size, NULL);
            if (a == NULL) {
                free(bytes);
                continue;
            }
            for (int tp = 0; tp < 3; tp++)
                for (int ts = 1; ts <= 2; ts++) {
                    char what[128];
                    snprintf(what, sizeof what, "wg %s/%d -> %s/%d", proc_names[sp], ss,
                             proc_names[tp], ts);
                    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
                    o.processor = procs[tp];
                    o.storage = (c3d_storage)ts;
                    o.point_scale = WG_SCALE;
                    void *out = NULL;
                    size_t n = 0;
                    if (!CHECK_MSG(c3d_save_memory(a, &o, &out, &n, NULL) == C3D_OK, "%s: save",
                                   what))
                        continue;
                    wt_layout lay;
                    WT_CHECK_LAYOUT(out, n, what, &lay);
                    CHECK_MSG(lay.scale == (float)(ts == 1 ? WG_SCALE : -WG_SCALE), "%s: scale %g",
                              what, (double)lay.scale);
                    c3d_file *b = OPEN_MEM(out, n, NULL);
                    if (b != NULL) {
                        const float *xyz = c3d_points(b), *res = c3d_residuals(b);
                        const uint8_t *cam = c3d_cameras(b);
                        const float *raw = c3d_analog_raw(b);
                        REQUIRE(xyz && res && cam && raw);
                        size_t bad = 0;
                        for (int f = 0; f < WG_FRAMES; f++)
                            for (int p = 0; p < WG_POINTS; p++) {
                                size_t k = (size_t)f * WG_POINTS + (size_t)p;
                                if (!wg_valid(p, f)) {
                                    bad += !(res[k] < 0 && isnan(xyz[3 * k]));
                                    continue;
                                }
                                bad += xyz[3 * k] != wg_x(p, f) || xyz[3 * k + 1] != wg_y(p, f) ||
                                       xyz[3 * k + 2] != wg_z(p, f) ||
                                       res[k] != wg_residual_byte(p) * WG_SCALE ||
                                       cam[k] != wg_cameras(p);
                            }
                        for (long s = 0; s < WG_FRAMES * WG_SPF; s++)
                            for (int c = 0; c < WG_CHANNELS; c++)
                                bad +=
                                    raw[(size_t)s * WG_CHANNELS + (size_t)c] != (float)wg_raw(c, s);
                        CHECK_MSG(bad == 0, "%s: %zu values differ from the generator's", what,
                                  bad);
                        wt_compare_params(t, a, b, wt_layout_params, what);
                        wt_compare_events(t, a, b, what);
                        c3d_close(b);
                    }
                    c3d_free(out);
                }
            c3d_close(a);
            free(bytes);
        }
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_convert_generated);
    TEST_RUN(&t, test_convert_every_sample);
    return test_finish(&t);
}
