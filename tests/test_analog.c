/*
 * Analog integrity (include/c3d.h, "Analog scaling"): the per-channel
 * scaling table, GEN_SCALE and channel SCALE/OFFSET edits in keep-physical
 * and rescale mode, the integer plan, the audit and raw reconstruction.
 *
 * Expectations are independent of the code under test: synthetic files are
 * built with the independent builder (tests/support/c3dgen.h) or the
 * writer API from known ADC counts, so every finding and every value is
 * known before the library sees the file; expected values are computed here
 * from the formula of spec section 5,
 *     physical = ((raw - OFFSET) * SCALE) * GEN_SCALE   (double, left to right)
 * The findings pinned on the c3d.org samples (07, 25, 02) were checked one
 * by one against the decoded samples (see the comment above each table).
 *
 * Tolerance of keep-physical edits: SCALE is a float32 parameter, so a
 * compensated SCALE' is within one float32 step of s * g / g'; physical
 * values then stay within ANALOG_REL_TOL (2^-22, i.e. two float32 ulps)
 * relative, and bit-identical wherever the library reports exact.
 */
#include "testutil.h"

#include <dirent.h>
#include <float.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>

#define ANALOG_REL_TOL (1.0 / 4194304.0) /* 2^-22 */
#define TEST_PI        3.14159265358979323846

/* ------------------------------------------------------------------------ */
/* Small helpers                                                            */
/* ------------------------------------------------------------------------ */

static uint32_t lcg_next(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8; /* 24 bits */
}

/* Uniform integer in [-amp, amp]. */
static int noise_int(uint32_t *s, int amp)
{
    return (int)(lcg_next(s) % (uint32_t)(2 * amp + 1)) - amp;
}

static double uniform01(uint32_t *s)
{
    return (double)lcg_next(s) / 16777216.0;
}

static double sine(double cycles, uint32_t i, uint32_t n)
{
    return sin(2.0 * TEST_PI * cycles * (double)i / (double)n);
}

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Same value, NaN equal to NaN (bit-identical for finite doubles). */
static int same_double(double a, double b)
{
    return (isnan(a) && isnan(b)) || a == b;
}

static double *copy_doubles(const double *v, size_t n)
{
    double *d = malloc((n ? n : 1) * sizeof *d);
    if (d && n) memcpy(d, v, n * sizeof *d);
    return d;
}

static float *copy_floats(const float *v, size_t n)
{
    float *d = malloc((n ? n : 1) * sizeof *d);
    if (d && n) memcpy(d, v, n * sizeof *d);
    return d;
}

static int sample_dir_exists(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

#define NEED_SAMPLES()                                                                             \
    do {                                                                                           \
        if (!sample_dir_exists())                                                                  \
            SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());                      \
    } while (0)

static c3d_file *open_sample(test_ctx *t, const char *rel)
{
    char path[1024];
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    snprintf(path, sizeof path, "%s/%s", samples_dir(), rel);
    t->checks++;
    if (c3d_open_path(&f, path, NULL, &err) != C3D_OK) {
        TEST_FAIL_("cannot open %s: %s", path, err.message ? err.message : "?");
        return NULL;
    }
    return f;
}

/* The handle saved with `options` (NULL: own encoding) and opened again. */
static c3d_file *save_reopen(test_ctx *t, const c3d_file *f, const c3d_save_options *options)
{
    void *bytes = NULL;
    size_t size = 0;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_save_memory(f, options, &bytes, &size, &err);
    CHECK_MSG(st == C3D_OK, "save failed: %s (%s) [%s]", c3d_strerror(st),
              err.message ? err.message : "", err.param);
    if (st != C3D_OK) return NULL;
    c3d_file *g = OPEN_MEM(bytes, size, NULL);
    c3d_free(bytes);
    return g;
}

/* ------------------------------------------------------------------------ */
/* Synthetic files with the independent builder                             */
/* ------------------------------------------------------------------------ */

#define SYN_MAXCH  8
#define SYN_FRAMES 100u
#define SYN_SPF    10u
#define SYN_N      (SYN_FRAMES * SYN_SPF) /* samples per channel */

typedef struct synth {
    int proc, storage;  /* C3DGEN_* */
    int bits;           /* ANALOG:BITS; 0: absent */
    const char *format; /* ANALOG:FORMAT; NULL: absent */
    double gen;         /* ANALOG:GEN_SCALE */
    int nch;
    const char *label[SYN_MAXCH];
    const char *unit[SYN_MAXCH];
    double scale[SYN_MAXCH], offset[SYN_MAXCH];
    int nscale, noffset;        /* stored list lengths; 0: nch */
    double v[SYN_N][SYN_MAXCH]; /* stored samples */
} synth;

static synth *synth_new(int proc, int storage, int bits, const char *format, double gen, int nch)
{
    synth *s = calloc(1, sizeof *s);
    if (s == NULL) abort();
    s->proc = proc;
    s->storage = storage;
    s->bits = bits;
    s->format = format;
    s->gen = gen;
    s->nch = nch;
    for (int c = 0; c < nch; c++) {
        s->label[c] = "";
        s->unit[c] = "V";
        s->scale[c] = 1.0;
    }
    return s;
}

static void synth_channel(synth *s, int c, const char *label, const char *unit, double offset,
                          double scale)
{
    s->label[c] = label;
    s->unit[c] = unit;
    s->offset[c] = offset;
    s->scale[c] = scale;
}

static c3d_file *synth_open(test_ctx *t, const synth *s)
{
    c3dgen *g = c3dgen_new(s->proc, s->storage);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", g->point_rate);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", (long)SYN_FRAMES);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", s->nch);
    c3dgen_param_float(g, "ANALOG", "RATE", g->point_rate * SYN_SPF);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", s->gen);
    c3dgen_param_floats(g, "ANALOG", "SCALE", s->nscale ? s->nscale : s->nch, s->scale);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", s->noffset ? s->noffset : s->nch, s->offset);
    c3dgen_param_strings(g, "ANALOG", "LABELS", s->nch, s->label, 0);
    c3dgen_param_strings(g, "ANALOG", "UNITS", s->nch, s->unit, 4);
    if (s->bits) c3dgen_param_int(g, "ANALOG", "BITS", s->bits);
    if (s->format) c3dgen_param_string(g, "ANALOG", "FORMAT", s->format);
    c3dgen_set_data(g, SYN_FRAMES, 0, (uint32_t)s->nch, SYN_SPF);
    for (uint32_t i = 0; i < SYN_N; i++)
        for (int c = 0; c < s->nch; c++)
            c3dgen_analog(g, i / SYN_SPF, i % SYN_SPF, (uint32_t)c, s->v[i][c]);
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    return f;
}

/* ------------------------------------------------------------------------ */
/* Expected findings                                                        */
/* ------------------------------------------------------------------------ */

/* channel: 1-based as in documentation, 0 = the whole file. */
typedef struct want_finding {
    c3d_audit_code code;
    int channel;
} want_finding;

typedef struct wantset {
    size_t n;
    want_finding w[160];
} wantset;

static void want_add(wantset *s, c3d_audit_code code, int first, int last)
{
    for (int c = first; c <= last && s->n < sizeof s->w / sizeof s->w[0]; c++) {
        s->w[s->n].code = code;
        s->w[s->n].channel = c;
        s->n++;
    }
}

static void want_one(wantset *s, c3d_audit_code code, int channel)
{
    want_add(s, code, channel, channel);
}

static int in_set(const wantset *s, c3d_audit_code code, int channel)
{
    for (size_t i = 0; s && i < s->n; i++)
        if (s->w[i].code == code && s->w[i].channel == channel) return 1;
    return 0;
}

static const c3d_finding *find_finding(const c3d_finding *x, size_t n, c3d_audit_code code,
                                       int channel)
{
    for (size_t i = 0; i < n; i++)
        if (x[i].code == code && x[i].channel + 1 == channel) return &x[i];
    return NULL;
}

static int finding_value(const c3d_finding *x, const char *name, double *out)
{
    for (size_t k = 0; x && k < x->nvalues && k < C3D_AUDIT_MAX_VALUES; k++)
        if (x->value_names[k] && strcmp(x->value_names[k], name) == 0) {
            *out = x->values[k];
            return 1;
        }
    return 0;
}

/* Every finding in `must` is present; every finding present is in `must`
 * or `may` (may: a judgement call either way, see the callers). */
static void check_findings(test_ctx *t, const char *what, const c3d_finding *x, size_t n,
                           const wantset *must, const wantset *may)
{
    for (size_t i = 0; i < must->n; i++) {
        t->checks++;
        if (!find_finding(x, n, must->w[i].code, must->w[i].channel))
            TEST_FAIL_("%s: missing %s on %s %d", what, c3d_audit_name(must->w[i].code),
                       must->w[i].channel ? "channel" : "file", must->w[i].channel);
    }
    for (size_t i = 0; i < n; i++) {
        int ch = (int)(x[i].channel + 1);
        t->checks++;
        if (!in_set(must, x[i].code, ch) && !in_set(may, x[i].code, ch))
            TEST_FAIL_("%s: unexpected %s on %s %d: %s", what, c3d_audit_name(x[i].code),
                       ch ? "channel" : "file", ch, x[i].message);
    }
}

static void audit_expect(test_ctx *t, const char *what, const c3d_file *f, const wantset *must,
                         const wantset *may)
{
    c3d_finding *x = NULL;
    size_t n = 0;
    c3d_status st = c3d_audit(f, &x, &n);
    CHECK_MSG(st == C3D_OK, "%s: c3d_audit: %s", what, c3d_strerror(st));
    if (st != C3D_OK) return;
    check_findings(t, what, x, n, must, may);
    c3d_free(x);
}

/* ------------------------------------------------------------------------ */
/* Scaling table, raw and physical access                                   */
/* ------------------------------------------------------------------------ */

static void test_scaling_table(test_ctx *t)
{
    /* 16-bit unsigned (offset binary), declared. */
    synth *s = synth_new(C3DGEN_MIPS, C3DGEN_INT, 16, "UNSIGNED", 0.5, 2);
    synth_channel(s, 0, "FZ", "N", 32768, 0.25);
    synth_channel(s, 1, "EMG", "mV", 40000, -2.0);
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] = 32768 + (double)(i % 100) * 300.0;
        s->v[i][1] = 65535 - (double)i;
    }
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
        CHECK_EQ_DBL(cs.offset, 32768.0);
        CHECK_EQ_DBL(cs.scale, 0.25);
        CHECK_EQ_DBL(cs.gen_scale, 0.5);
        CHECK_EQ_DBL(cs.factor, 0.125);
        CHECK_EQ_STR(cs.label, "FZ");
        CHECK_EQ_STR(cs.unit, "N");
        CHECK_EQ_INT(cs.bits, 16);
        CHECK_EQ_INT(cs.format, C3D_ANALOG_UNSIGNED);
        CHECK(cs.format_declared);
        CHECK_EQ_INT(c3d_analog_scaling(f, 1, &cs), C3D_OK);
        CHECK_EQ_DBL(cs.offset, 40000.0); /* 0x9C40 read unsigned */
        CHECK_EQ_DBL(cs.factor, -1.0);
        CHECK_EQ_STR(cs.unit, "mV");
        CHECK_EQ_INT(c3d_analog_scaling(f, 2, &cs), C3D_ERR_RANGE);
        CHECK_EQ_INT(c3d_analog_scaling(NULL, 0, &cs), C3D_ERR_INVALID_ARG);
        CHECK_EQ_INT(c3d_analog_scaling(f, 0, NULL), C3D_ERR_INVALID_ARG);

        /* raw and physical are two separate calls */
        const float *raw = c3d_analog_raw(f);
        const double *phys = c3d_analog_physical(f);
        REQUIRE(raw != NULL && phys != NULL);
        float *praw = malloc(SYN_N * 2 * sizeof *praw);
        double *pphys = malloc(SYN_N * 2 * sizeof *pphys);
        float *pf32 = malloc(SYN_N * 2 * sizeof *pf32);
        REQUIRE(praw && pphys && pf32);
        CHECK_EQ_INT(c3d_copy_analog_raw(f, 0, SYN_N, NULL, 0, praw), C3D_OK);
        CHECK_EQ_INT(c3d_copy_analog_physical(f, 0, SYN_N, NULL, 0, pphys), C3D_OK);
        CHECK_EQ_INT(c3d_copy_analog_physical_f32(f, 0, SYN_N, NULL, 0, pf32), C3D_OK);
        size_t bad_raw = 0, bad_phys = 0, bad_f32 = 0;
        for (uint32_t i = 0; i < SYN_N; i++)
            for (int c = 0; c < 2; c++) {
                double want = ((s->v[i][c] - s->offset[c]) * s->scale[c]) * 0.5;
                bad_raw +=
                    praw[i * 2 + c] != (float)s->v[i][c] || raw[i * 2 + c] != praw[i * 2 + c];
                bad_phys += pphys[i * 2 + c] != want || phys[i * 2 + c] != want;
                bad_f32 += pf32[i * 2 + c] != (float)want;
            }
        CHECK_EQ_UINT(bad_raw, 0);
        CHECK_EQ_UINT(bad_phys, 0);
        CHECK_EQ_UINT(bad_f32, 0);
        /* one channel, a range */
        uint32_t sel = 1;
        float one[3];
        CHECK_EQ_INT(c3d_copy_analog_physical_f32(f, 10, 3, &sel, 1, one), C3D_OK);
        CHECK_EQ_DBL(one[0], (float)(((65535.0 - 10) - 40000.0) * -2.0 * 0.5));
        CHECK_EQ_DBL(one[2], (float)(((65535.0 - 12) - 40000.0) * -2.0 * 0.5));
        CHECK_EQ_INT(c3d_copy_analog_physical_f32(f, SYN_N - 1, 2, &sel, 1, one), C3D_ERR_RANGE);
        sel = 2;
        CHECK_EQ_INT(c3d_copy_analog_physical_f32(f, 0, 1, &sel, 1, one), C3D_ERR_RANGE);
        free(praw);
        free(pphys);
        free(pf32);
        c3d_close(f);
    }
    free(s);
}

/* More than 255 channels: SCALE2, OFFSET2, UNITS2, LABELS2 continue the lists. */
static void test_scaling_table_continuation(test_ctx *t)
{
    enum { NC = 300 };
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_param_float(g, "POINT", "SCALE", 0.1);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 2);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", NC);
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 0.25);
    c3dgen_param_int(g, "ANALOG", "BITS", 14);
    double scale[NC], offset[NC];
    static char names[NC][8], units[NC][8];
    const char *lp[NC], *up[NC];
    for (int c = 0; c < NC; c++) {
        scale[c] = 0.5 + c; /* exact in float */
        offset[c] = 1000 + c;
        snprintf(names[c], sizeof names[c], "C%d", c + 1);
        snprintf(units[c], sizeof units[c], "u%d", c % 7);
        lp[c] = names[c];
        up[c] = units[c];
    }
    c3dgen_param_floats(g, "ANALOG", "SCALE", 255, scale);
    c3dgen_param_floats(g, "ANALOG", "SCALE2", NC - 255, scale + 255);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", 255, offset);
    c3dgen_param_ints(g, "ANALOG", "OFFSET2", NC - 255, offset + 255);
    c3dgen_param_strings(g, "ANALOG", "LABELS", 255, lp, 0);
    c3dgen_param_strings(g, "ANALOG", "LABELS2", NC - 255, lp + 255, 0);
    c3dgen_param_strings(g, "ANALOG", "UNITS", 255, up, 0);
    c3dgen_param_strings(g, "ANALOG", "UNITS2", NC - 255, up + 255, 0);
    c3dgen_set_data(g, 2, 0, NC, 1);
    for (uint32_t c = 0; c < NC; c++) {
        c3dgen_analog(g, 0, 0, c, 1000.0 + c + 4);
        c3dgen_analog(g, 1, 0, c, 1000.0 + c - 8);
    }
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);
    static const size_t probe[] = {0, 254, 255, 256, 299};
    for (size_t i = 0; i < sizeof probe / sizeof probe[0]; i++) {
        size_t c = probe[i];
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, c, &cs), C3D_OK);
        CHECK_EQ_DBL(cs.offset, 1000.0 + (double)c);
        CHECK_EQ_DBL(cs.scale, 0.5 + (double)c);
        CHECK_EQ_DBL(cs.factor, (0.5 + (double)c) * 0.25);
        CHECK_EQ_STR(cs.label, names[c]);
        CHECK_EQ_STR(cs.unit, units[c]);
        CHECK_EQ_INT(cs.bits, 14);
        CHECK_EQ_INT(cs.format, C3D_ANALOG_SIGNED);
        CHECK(!cs.format_declared);
        const double *phys = c3d_analog_physical(f);
        REQUIRE(phys != NULL);
        CHECK_EQ_DBL(phys[c], (4.0 * (0.5 + (double)c)) * 0.25);
        CHECK_EQ_DBL(phys[NC + c], (-8.0 * (0.5 + (double)c)) * 0.25);
    }
    /* GEN_SCALE / 2 keeping physical values doubles SCALE and SCALE2 */
    size_t inexact = 99;
    CHECK_EQ_INT(c3d_set_gen_scale(f, 0.125, C3D_SCALE_KEEP_PHYSICAL, &inexact), C3D_OK);
    CHECK_EQ_UINT(inexact, 0);
    for (size_t i = 0; i < sizeof probe / sizeof probe[0]; i++) {
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, probe[i], &cs), C3D_OK);
        CHECK_EQ_DBL(cs.scale, 2 * (0.5 + (double)probe[i]));
    }
    const c3d_param *s2 = c3d_find_param(f, "ANALOG:SCALE2");
    CHECK(s2 != NULL && c3d_param_elements(s2) == NC - 255);
    /* the continuations make the lists complete */
    c3d_finding *x = NULL;
    size_t n = 0;
    CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
    CHECK(find_finding(x, n, C3D_AUDIT_SHORT_SCALE_LIST, 0) == NULL);
    c3d_free(x);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Audit of synthetic files: every finding known in advance                 */
/* ------------------------------------------------------------------------ */

#define GEN16_10V 0.00030517578125  /* 20 V / 2^16 */
#define GEN16_5V  0.000152587890625 /* 10 V / 2^16 */
#define LSB12_10V 0.0048828125      /* 20 V / 2^12 */
#define LSB12_5V  0.00244140625     /* 10 V / 2^12 */
#define LSB14_10V 0.001220703125    /* 20 V / 2^14 */
#define LSB14_5V  0.0006103515625   /* 10 V / 2^14 */

/* Three independent sines (3, 7 and 11 cycles per file): no clipping, no
 * correlation between neighbours. */
static void fill_clean(synth *s, int first, int n, double amp, double centre)
{
    static const double cycles[] = {3, 7, 11, 13, 17, 19, 23, 29};
    uint32_t seed = 12345;
    for (uint32_t i = 0; i < SYN_N; i++)
        for (int c = first; c < first + n; c++)
            s->v[i][c] = centre + floor(amp * (0.8 + 0.05 * c) * sine(cycles[c], i, SYN_N) + 0.5) +
                         noise_int(&seed, 2);
}

static void test_audit_clean_16bit(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", GEN16_10V, 3);
    synth_channel(s, 0, "A", "V", 0, 1);
    synth_channel(s, 1, "B", "V", 0, 1);
    synth_channel(s, 2, "C", "V", 0, 1);
    fill_clean(s, 0, 3, 10000, 0);
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        audit_expect(t, "clean 16-bit +/-10 V", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double g;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        CHECK(k != NULL && finding_value(k, "gen_scale", &g) && g == (double)(float)GEN16_10V);
        CHECK(k == NULL || k->channel == -1);
        c3d_free(x);
        c3d_close(f);
    }
    /* the same without ANALOG:BITS */
    s->bits = 0;
    f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
        audit_expect(t, "16-bit without BITS", f, &must, NULL);
        c3d_close(f);
    }
    free(s);
}

/* 12-bit offset binary (OFFSET 2048, counts 0..4095), +/-5 V; channel 3
 * clipped at both rails of the ADC (0 and 4095). */
static void test_audit_12bit_offset_binary(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_MIPS, C3DGEN_INT, 12, NULL, 1.0, 3);
    for (int c = 0; c < 3; c++)
        synth_channel(s, c, c == 0 ? "A" : c == 1 ? "B" : "CLIP", "V", 2048, LSB12_5V);
    fill_clean(s, 0, 2, 1500, 2048);
    size_t at_rails = 0;
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][2] = clampd(2048 + floor(2600 * sine(5, i, SYN_N) + 0.5), 0, 4095);
        at_rails += s->v[i][2] == 0 || s->v[i][2] == 4095;
    }
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_CLIPPED, 3);
        audit_expect(t, "12-bit offset binary", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double v;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_CLIPPED, 3);
        CHECK_MSG(k == NULL || (finding_value(k, "samples", &v) && v == (double)at_rails),
                  "CLIPPED samples: want %zu", at_rails);
        c3d_free(x);
        c3d_close(f);
    }
    free(s);
}

/* 14-bit two's complement, +/-10 V: a ghost, a clipped, a constant and a
 * noise-only channel among two real ones. */
static void test_audit_14bit_dead_and_clipped(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_DEC, C3DGEN_INT, 14, "SIGNED", 1.0, 6);
    static const char *names[6] = {"SIG1", "GHOST", "CLIP", "CONST", "NOISE", "SIG2"};
    for (int c = 0; c < 6; c++) synth_channel(s, c, names[c], "V", 0, LSB14_10V);
    uint32_t seed = 99;
    size_t at_rails = 0;
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] = floor(6000 * sine(3, i, SYN_N) + 0.5);
        s->v[i][1] = floor(0.3 * s->v[i][0] + 0.5) + noise_int(&seed, 1);
        s->v[i][2] = clampd(floor(9500 * sine(5, i, SYN_N) + 0.5), -8192, 8191);
        at_rails += s->v[i][2] == -8192 || s->v[i][2] == 8191;
        s->v[i][3] = 123;
        s->v[i][4] = noise_int(&seed, 2);
        s->v[i][5] = floor(4000 * cos(2 * TEST_PI * 13 * i / (double)SYN_N) + 0.5);
    }
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_DEAD_CHANNEL, 2);
        want_one(&must, C3D_AUDIT_CLIPPED, 3);
        want_one(&must, C3D_AUDIT_DEAD_CHANNEL, 4);
        want_one(&must, C3D_AUDIT_DEAD_CHANNEL, 5);
        audit_expect(t, "14-bit dead/clipped", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double v;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_CLIPPED, 3);
        CHECK_MSG(k == NULL || (finding_value(k, "samples", &v) && v == (double)at_rails),
                  "CLIPPED samples: want %zu", at_rails);
        k = find_finding(x, n, C3D_AUDIT_DEAD_CHANNEL, 4);
        CHECK_MSG(k == NULL || (finding_value(k, "value", &v) && v == 123.0), "constant 123");
        c3d_free(x);
        c3d_close(f);
    }
    free(s);
}

/* 16-bit offset binary, +/-5 V: declared UNSIGNED (no UNSIGNED_OFFSETS
 * finding), then the same offsets without ANALOG:FORMAT. */
static void test_audit_16bit_unsigned(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "UNSIGNED", 1.0, 2);
    synth_channel(s, 0, "A", "V", 32768, GEN16_5V);
    synth_channel(s, 1, "CLIP", "V", 32768, GEN16_5V);
    size_t at_rails = 0;
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] = 32768 + floor(20000 * sine(3, i, SYN_N) + 0.5);
        s->v[i][1] = clampd(32768 + floor(40000 * sine(7, i, SYN_N) + 0.5), 0, 65535);
        at_rails += s->v[i][1] == 0 || s->v[i][1] == 65535;
    }
    CHECK(at_rails > 0); /* the CLIPPED finding below has samples to find */
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_CLIPPED, 2);
        audit_expect(t, "16-bit UNSIGNED declared", f, &must, NULL);
        const double *phys = c3d_analog_physical(f);
        REQUIRE(phys != NULL);
        CHECK_EQ_DBL(phys[0], ((s->v[0][0] - 32768.0) * (double)(float)GEN16_5V) * 1.0);
        c3d_close(f);
    }
    /* offsets at 0x8000 without FORMAT; GEN_SCALE the +/-5 V 16-bit LSB */
    s->format = NULL;
    s->gen = GEN16_5V;
    s->nch = 1;
    s->scale[0] = 1.0;
    f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_UNSIGNED_OFFSETS, 0);
        audit_expect(t, "16-bit unsigned offsets without FORMAT", f, &must, NULL);
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
        CHECK_EQ_INT(cs.format, C3D_ANALOG_UNSIGNED);
        CHECK(!cs.format_declared);
        CHECK_EQ_DBL(cs.offset, 32768.0);
        c3d_close(f);
    }
    free(s);
}

/* ANALOG:BITS 12 over 16-bit data; OFFSET outside a 12-bit ADC. */
static void test_audit_bits_and_offsets(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 12, NULL, GEN16_10V, 2);
    synth_channel(s, 0, "WIDE", "V", 0, 1);
    synth_channel(s, 1, "NARROW", "V", 0, 1);
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] = floor(20000 * sine(3, i, SYN_N) + 0.5);
        s->v[i][1] = floor(1500 * sine(7, i, SYN_N) + 0.5);
    }
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_BITS_EXCEEDED, 1);
        audit_expect(t, "BITS exceeded", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double lo, hi, b;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_BITS_EXCEEDED, 1);
        CHECK(k == NULL ||
              (finding_value(k, "low", &lo) && finding_value(k, "high", &hi) &&
               finding_value(k, "bits", &b) && lo == -20000 && hi == 20000 && b == 12));
        c3d_free(x);
        c3d_close(f);
    }
    free(s);

    /* 12-bit ADC: counts -2048..2047 or 0..4095; OFFSET 5000 and -3000 fit
     * neither, 2048 does. */
    s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 12, NULL, 1.0, 3);
    synth_channel(s, 0, "HIGH", "V", 5000, LSB12_10V);
    synth_channel(s, 1, "MID", "V", 2048, LSB12_10V);
    synth_channel(s, 2, "LOW", "V", -3000, LSB12_10V);
    fill_clean(s, 0, 3, 1000, 0);
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] += 2048;
        s->v[i][1] += 2048;
    }
    f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_OFFSET_RANGE, 1);
        want_one(&must, C3D_AUDIT_OFFSET_RANGE, 3);
        audit_expect(t, "OFFSET out of range", f, &must, NULL);
        c3d_close(f);
    }
    free(s);
}

/* SCALE 0, an unknown GEN_SCALE, implausible factors. */
static void test_audit_factors(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", 0.5, 3);
    synth_channel(s, 0, "FX", "N", 0, 0.01);
    synth_channel(s, 1, "FY", "N", 0, 0.0);
    synth_channel(s, 2, "FZ", "N", 0, -0.02);
    fill_clean(s, 0, 3, 8000, 0);
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_SCALE_ZERO, 2);
        audit_expect(t, "SCALE 0", f, &must, NULL);
        const double *phys = c3d_analog_physical(f);
        REQUIRE(phys != NULL);
        CHECK_EQ_DBL(phys[1], 0.0);
        c3d_close(f);
    }
    free(s);

    /* 1 V per count (65536 V over 16 bits) and 1000 N per count (65 MN)
     * are beyond any sensor; 0.3 mV and 0.5 N per count are not. */
    s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", 1.0, 4);
    synth_channel(s, 0, "V1", "V", 0, 1.0);
    synth_channel(s, 1, "V2", "V", 0, GEN16_10V);
    synth_channel(s, 2, "F1", "N", 0, 1000.0);
    synth_channel(s, 3, "F2", "N", 0, 0.5);
    fill_clean(s, 0, 4, 8000, 0);
    f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_IMPLAUSIBLE_SCALE, 1);
        want_one(&must, C3D_AUDIT_IMPLAUSIBLE_SCALE, 3);
        audit_expect(t, "implausible factors", f, &must, NULL);
        c3d_close(f);
    }
    free(s);
}

/* Float file of raw counts with NaN samples (not pre-scaled). */
static void test_audit_non_finite(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 16, "SIGNED", GEN16_10V, 2);
    synth_channel(s, 0, "A", "V", 0, 1);
    synth_channel(s, 1, "B", "V", 0, 1);
    fill_clean(s, 0, 2, 8000, 0);
    static const uint32_t nan_at[] = {100, 101, 500, 700, SYN_N - 1};
    for (size_t k = 0; k < 5; k++) s->v[nan_at[k]][0] = NAN;
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_NON_FINITE, 1);
        audit_expect(t, "NaN samples", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double v;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_NON_FINITE, 1);
        CHECK(k == NULL || (finding_value(k, "samples", &v) && v == 5.0));
        c3d_free(x);
        c3d_close(f);
    }
    free(s);
}

/* Non-finite factors: a NaN SCALE on one channel, then an infinite
 * GEN_SCALE. */
static void test_audit_non_finite_factors(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", 0.5, 2);
    synth_channel(s, 0, "A", "N", 0, 0.01);
    synth_channel(s, 1, "B", "N", 0, NAN);
    fill_clean(s, 0, 2, 8000, 0);
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_NON_FINITE, 2);
        audit_expect(t, "NaN SCALE", f, &must, NULL);
        c3d_close(f);
    }
    s->scale[1] = 0.02;
    s->gen = INFINITY;
    f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_NON_FINITE, 0);
        audit_expect(t, "infinite GEN_SCALE", f, &must, NULL);
        c3d_close(f);
    }
    free(s);
}

static void test_audit_short_lists(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", 1.0, 4);
    for (int c = 0; c < 4; c++)
        synth_channel(s, c, c == 0 ? "A" : c == 1 ? "B" : c == 2 ? "C" : "D", "", 0, GEN16_10V);
    s->nscale = 2;
    s->noffset = 3;
    fill_clean(s, 0, 4, 8000, 0);
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_SHORT_SCALE_LIST, 0);
        audit_expect(t, "short SCALE/OFFSET", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0, lists = 0;
        int seen2 = 0, seen3 = 0;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        for (size_t i = 0; i < n; i++) {
            double v, ch;
            if (x[i].code != C3D_AUDIT_SHORT_SCALE_LIST) continue;
            lists++;
            if (finding_value(&x[i], "values", &v) && finding_value(&x[i], "channels", &ch) &&
                ch == 4) {
                seen2 |= v == 2;
                seen3 |= v == 3;
            }
        }
        CHECK_EQ_UINT(lists, 2); /* SCALE (2 of 4) and OFFSET (3 of 4) */
        CHECK(seen2 && seen3);
        c3d_free(x);
        /* the padding the spec's readers use: SCALE 1.0, OFFSET 0 */
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, 3, &cs), C3D_OK);
        CHECK_EQ_DBL(cs.scale, 1.0);
        CHECK_EQ_DBL(cs.offset, 0.0);
        c3d_close(f);
    }
    free(s);
}

/* Pre-scaled float data (SCALE = GEN_SCALE = 1): 12-, 14- and an odd-step
 * grid channel, and one channel on no grid at all. */
static void fill_prescaled(synth *s, int32_t k12[SYN_N], int32_t k14[SYN_N], int32_t kodd[SYN_N],
                           float odd_step)
{
    uint32_t seed = 4242;
    for (uint32_t i = 0; i < SYN_N; i++) {
        k12[i] = (int32_t)clampd(floor(1800 * sine(3, i, SYN_N) + 0.5) + noise_int(&seed, 2), -2048,
                                 2047);
        k14[i] = (int32_t)floor(7000 * sine(11, i, SYN_N) + 0.5);
        kodd[i] = (int32_t)floor(20000 * sine(5, i, SYN_N) + 0.5) + noise_int(&seed, 3);
        s->v[i][0] = (float)((double)k12[i] * LSB12_10V);
        s->v[i][1] = (float)(3.7 * sine(7, i, SYN_N) + 0.01 * uniform01(&seed));
        s->v[i][2] = (float)((double)k14[i] * LSB14_5V);
        s->v[i][3] = (float)((double)kodd[i] * (double)odd_step);
    }
}

static void test_audit_prescaled(test_ctx *t)
{
    static int32_t k12[SYN_N], k14[SYN_N], kodd[SYN_N];
    const float odd_step = 0.0123f;
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 0, NULL, 1.0, 4);
    synth_channel(s, 0, "V12", "V", 0, 1);
    synth_channel(s, 1, "FREE", "V", 0, 1);
    synth_channel(s, 2, "V14", "V", 0, 1);
    synth_channel(s, 3, "ODD", "N", 0, 1);
    fill_prescaled(s, k12, k14, kodd, odd_step);
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_PRESCALED, 0);
        want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
        want_one(&must, C3D_AUDIT_ADC_GRID, 1);
        want_one(&must, C3D_AUDIT_RAW_RECOVERABLE, 1);
        want_one(&must, C3D_AUDIT_ADC_GRID, 3);
        want_one(&must, C3D_AUDIT_RAW_RECOVERABLE, 3);
        want_one(&must, C3D_AUDIT_ADC_GRID, 4);
        want_one(&must, C3D_AUDIT_RAW_RECOVERABLE, 4);
        audit_expect(t, "pre-scaled grids", f, &must, NULL);
        c3d_finding *x = NULL;
        size_t n = 0;
        double v;
        CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
        const c3d_finding *k = find_finding(x, n, C3D_AUDIT_ADC_GRID, 1);
        CHECK_MSG(k == NULL ||
                      (finding_value(k, "step", &v) && fabs(v - LSB12_10V) <= 1e-6 * LSB12_10V),
                  "12-bit grid step %.9g", k && finding_value(k, "step", &v) ? v : -1.0);
        k = find_finding(x, n, C3D_AUDIT_RAW_RECOVERABLE, 1);
        CHECK(k == NULL || (finding_value(k, "scale", &v) && v == LSB12_10V));
        CHECK(k == NULL || (finding_value(k, "offset", &v) && v == 0));
        k = find_finding(x, n, C3D_AUDIT_RAW_RECOVERABLE, 3);
        CHECK(k == NULL || (finding_value(k, "scale", &v) && v == LSB14_5V));
        c3d_free(x);
        c3d_close(f);
    }
    free(s);
}

/* A unipolar 16-bit ADC (0..8 V, 2^-13 V per count) pre-scaled without
 * subtracting its offset: counts 40000..50000 exceed int16, but OFFSET
 * -32768 holds them as -32768..32767 counts exactly. */
static void test_audit_prescaled_unipolar(test_ctx *t)
{
    static int32_t k[SYN_N];
    const double step = 1.0 / 8192.0;
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 0, NULL, 1.0, 1);
    synth_channel(s, 0, "UNI", "V", 0, 1);
    uint32_t seed = 31;
    for (uint32_t i = 0; i < SYN_N; i++) {
        k[i] = 45000 + (int32_t)floor(4990 * sine(3, i, SYN_N) + 0.5) + noise_int(&seed, 3);
        s->v[i][0] = (double)k[i] * step; /* exact in float32 */
    }
    c3d_file *f = synth_open(t, s);
    free(s);
    REQUIRE(f != NULL);
    wantset must = {0};
    want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
    want_one(&must, C3D_AUDIT_PRESCALED, 0);
    want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
    want_one(&must, C3D_AUDIT_ADC_GRID, 1);
    want_one(&must, C3D_AUDIT_RAW_RECOVERABLE, 1);
    audit_expect(t, "unipolar pre-scaled", f, &must, NULL);
    size_t rebuilt = 0;
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &rebuilt), C3D_OK);
    CHECK_EQ_UINT(rebuilt, 1);
    c3d_channel_scaling cs;
    CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
    const float *r = c3d_analog_raw(f);
    const double *p = c3d_analog_physical(f);
    size_t wrong = 0;
    for (uint32_t i = 0; rebuilt == 1 && i < SYN_N; i++)
        wrong +=
            r[i] != floorf(r[i]) || r[i] < -32768 || r[i] > 32767 || p[i] != (double)k[i] * step;
    CHECK_EQ_UINT(wrong, 0);
    /* any OFFSET that puts the counts in range is right: -32768 - min(k)
     * up to 32767 - max(k), within int16 */
    int32_t kmin = k[0], kmax = k[0];
    for (uint32_t i = 1; i < SYN_N; i++) {
        if (k[i] < kmin) kmin = k[i];
        if (k[i] > kmax) kmax = k[i];
    }
    CHECK(rebuilt == 0 ||
          (cs.offset >= -32768 && cs.offset + kmin >= -32768 && cs.offset + kmax <= 32767));
    c3d_close(f);
}

/* No analog channels: nothing to audit, edits are no-ops. */
static void test_no_channels(test_ctx *t)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 50;
    o.samples_per_frame = 1;
    c3d_file *f = NULL;
    REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
    c3d_finding *x = NULL;
    size_t n = 99;
    CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
    CHECK_EQ_UINT(n, 0);
    c3d_free(x);
    size_t inexact = 99;
    CHECK_EQ_INT(c3d_set_gen_scale(f, 0.5, C3D_SCALE_KEEP_PHYSICAL, &inexact), C3D_OK);
    CHECK_EQ_UINT(inexact, 0);
    CHECK_EQ_INT(c3d_plan_int_analog(f, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_make_int_analog(f, 0, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &inexact), C3D_OK);
    CHECK_EQ_UINT(inexact, 0);
    CHECK_EQ_INT(c3d_audit(NULL, &x, &n), C3D_ERR_INVALID_ARG);
    CHECK_EQ_STR(c3d_audit_name(C3D_AUDIT_SHORT_SCALE_LIST), "SHORT_SCALE_LIST");
    CHECK_EQ_STR(c3d_audit_name(C3D_AUDIT_PRESCALED), "PRESCALED");
    c3d_close(f);
}

/* Float32 values in [3, 3.03) whose gaps are random whole numbers (7..40)
 * of float32 steps: the only common step is the float format's own, so
 * there is no ADC grid to report. */
static void test_audit_no_grid_near_float_precision(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 16, NULL, 1.0, 1);
    synth_channel(s, 0, "ANGLE", "rad", 0, 1);
    uint32_t seed = 777;
    double ulp = ldexp(1.0, -22); /* float32 step in [2, 4) */
    double v = 3.0;
    for (uint32_t i = 0; i < SYN_N; i++) {
        v += (7 + (int)(lcg_next(&seed) % 34u)) * ulp;
        s->v[i][0] = (i % 2) ? v : 6.0305 - v; /* both ends of [3, 3.03) */
    }
    for (uint32_t i = 0; i < SYN_N; i++) s->v[i][0] = (float)s->v[i][0];
    c3d_file *f = synth_open(t, s);
    if (f != NULL) {
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_PRESCALED, 0);
        audit_expect(t, "no grid near float precision", f, &must, NULL);
        c3d_close(f);
    }
    free(s);
}

/* ------------------------------------------------------------------------ */
/* GEN_SCALE edits over every sample file                                   */
/* ------------------------------------------------------------------------ */

typedef struct snapshot {
    size_t a;
    uint64_t n;
    double g;
    float *raw;
    double *phys, *scale, *offset;
} snapshot;

static int take_snapshot(const c3d_file *f, snapshot *s)
{
    c3d_info info;
    memset(s, 0, sizeof *s);
    if (c3d_file_info(f, &info) != C3D_OK) return 0;
    s->a = info.analog_channels;
    s->n = c3d_analog_samples(f);
    s->g = info.gen_scale;
    if (!s->a || !s->n || !c3d_analog_raw(f) || !c3d_analog_physical(f)) return 0;
    s->raw = copy_floats(c3d_analog_raw(f), (size_t)s->n * s->a);
    s->phys = copy_doubles(c3d_analog_physical(f), (size_t)s->n * s->a);
    s->scale = malloc(s->a * sizeof *s->scale);
    s->offset = malloc(s->a * sizeof *s->offset);
    if (!s->raw || !s->phys || !s->scale || !s->offset) abort();
    for (size_t c = 0; c < s->a; c++) {
        c3d_channel_scaling cs;
        if (c3d_analog_scaling(f, c, &cs) != C3D_OK) return 0;
        s->scale[c] = cs.scale;
        s->offset[c] = cs.offset;
    }
    return 1;
}

static void free_snapshot(snapshot *s)
{
    free(s->raw);
    free(s->phys);
    free(s->scale);
    free(s->offset);
    memset(s, 0, sizeof *s);
}

/* Channels whose physical values are not all bit-identical to the snapshot,
 * and the largest relative change. */
static size_t changed_channels(const c3d_file *f, const snapshot *s, double *worst_rel)
{
    const double *p = c3d_analog_physical(f);
    size_t bad = 0;
    *worst_rel = 0;
    for (size_t c = 0; c < s->a; c++) {
        int differs = 0;
        for (uint64_t i = 0; i < s->n; i++) {
            double was = s->phys[i * s->a + c], now = p[i * s->a + c];
            if (same_double(was, now)) continue;
            differs = 1;
            double rel = was != 0 ? fabs(now - was) / fabs(was) : INFINITY;
            if (!(rel <= *worst_rel)) *worst_rel = rel;
        }
        bad += (size_t)differs;
    }
    return bad;
}

static size_t raw_changes(const c3d_file *f, const snapshot *s)
{
    const float *r = c3d_analog_raw(f);
    size_t bad = 0;
    for (size_t i = 0; i < (size_t)s->n * s->a; i++)
        bad += memcmp(&r[i], &s->raw[i], sizeof r[i]) != 0;
    return bad;
}

static void gen_scale_on_file(test_ctx *t, const char *path, size_t *files, size_t *inexact_files)
{
    c3d_file *f = NULL;
    snapshot s;
    if (c3d_open_path(&f, path, NULL, NULL) != C3D_OK) return; /* the deliberately broken sample */
    if (!take_snapshot(f, &s)) {
        c3d_close(f);
        return;
    }
    (*files)++;
    double worst;
    size_t inexact = 12345;

    /* 1. a power of two: every SCALE doubles exactly, nothing may change */
    double g1 = s.g / 2;
    c3d_status st = c3d_set_gen_scale(f, g1, C3D_SCALE_KEEP_PHYSICAL, &inexact);
    CHECK_MSG(st == C3D_OK, "%s: GEN_SCALE / 2: %s", path, c3d_strerror(st));
    CHECK_MSG(inexact == 0, "%s: GEN_SCALE / 2 reported %zu inexact channels", path, inexact);
    size_t bad = changed_channels(f, &s, &worst);
    CHECK_MSG(bad == 0, "%s: GEN_SCALE / 2 changed %zu channels (worst %g)", path, bad, worst);
    CHECK_MSG(raw_changes(f, &s) == 0, "%s: GEN_SCALE / 2 changed raw samples", path);
    c3d_info info;
    c3d_file_info(f, &info);
    CHECK_MSG(info.gen_scale == g1, "%s: GEN_SCALE %.9g, want %.9g", path, info.gen_scale, g1);
    c3d_close(f);

    /* 2. a factor no float32 SCALE can compensate exactly everywhere */
    REQUIRE(c3d_open_path(&f, path, NULL, NULL) == C3D_OK);
    double g2 = (float)(s.g * 0.3);
    inexact = 12345;
    st = c3d_set_gen_scale(f, g2, C3D_SCALE_KEEP_PHYSICAL, &inexact);
    CHECK_MSG(st == C3D_OK, "%s: GEN_SCALE x 0.3: %s", path, c3d_strerror(st));
    bad = changed_channels(f, &s, &worst);
    CHECK_MSG(inexact == bad, "%s: reported %zu inexact channels, %zu changed", path, inexact, bad);
    CHECK_MSG(worst <= ANALOG_REL_TOL, "%s: physical value changed by %g relative", path, worst);
    CHECK_MSG(raw_changes(f, &s) == 0, "%s: keep-physical changed raw samples", path);
    *inexact_files += bad != 0;
    for (size_t c = 0; c < s.a; c++) {
        c3d_channel_scaling cs;
        c3d_analog_scaling(f, c, &cs);
        double want = s.scale[c] * s.g, got = cs.scale * cs.gen_scale;
        CHECK_MSG(cs.gen_scale == g2 && cs.scale == (float)cs.scale &&
                      fabs(got - want) <= ANALOG_REL_TOL * fabs(want),
                  "%s channel %zu: SCALE %.9g x GEN_SCALE %.9g, want factor %.9g", path, c + 1,
                  cs.scale, cs.gen_scale, want);
    }
    /* what the handle holds is what a save writes */
    c3d_file *g = save_reopen(t, f, NULL);
    if (g != NULL) {
        const double *p1 = c3d_analog_physical(f), *p2 = c3d_analog_physical(g);
        size_t differ = 0;
        for (size_t i = 0; p1 && p2 && i < (size_t)s.n * s.a; i++)
            differ += !same_double(p1[i], p2[i]);
        CHECK_MSG(p1 && p2 && differ == 0, "%s: %zu physical values differ after save", path,
                  differ);
        c3d_close(g);
    }
    c3d_close(f);

    /* 3. rescale: raw and SCALE kept, physical x (new / old) */
    REQUIRE(c3d_open_path(&f, path, NULL, NULL) == C3D_OK);
    inexact = 12345;
    st = c3d_set_gen_scale(f, g2, C3D_SCALE_RESCALE, &inexact);
    CHECK_MSG(st == C3D_OK, "%s: rescale: %s", path, c3d_strerror(st));
    CHECK_EQ_UINT(inexact, 0);
    CHECK_MSG(raw_changes(f, &s) == 0, "%s: rescale changed raw samples", path);
    const double *p = c3d_analog_physical(f);
    size_t wrong = 0, off_ratio = 0;
    for (size_t c = 0; c < s.a; c++) {
        c3d_channel_scaling cs;
        c3d_analog_scaling(f, c, &cs);
        CHECK_MSG(cs.scale == s.scale[c] && cs.offset == s.offset[c],
                  "%s: rescale changed channel %zu", path, c + 1);
        for (uint64_t i = 0; i < s.n; i++) {
            size_t k = (size_t)i * s.a + c;
            double want = (((double)s.raw[k] - s.offset[c]) * s.scale[c]) * g2;
            wrong += !same_double(p[k], want);
            if (s.phys[k] != 0 && isfinite(s.phys[k]) &&
                fabs(p[k] / s.phys[k] - g2 / s.g) > 4 * DBL_EPSILON * fabs(g2 / s.g))
                off_ratio++;
        }
    }
    CHECK_MSG(wrong == 0, "%s: rescale: %zu values not ((raw - OFFSET) * SCALE) * GEN_SCALE'", path,
              wrong);
    CHECK_MSG(off_ratio == 0, "%s: rescale: %zu values not changed by new/old", path, off_ratio);
    c3d_close(f);
    free_snapshot(&s);
}

static int is_c3d_name(const char *name)
{
    size_t n = strlen(name);
    if (n < 4) return 0;
    const char *e = name + n - 4;
    return e[0] == '.' && (e[1] | 0x20) == 'c' && e[2] == '3' && (e[3] | 0x20) == 'd';
}

static void test_gen_scale_every_sample(test_ctx *t)
{
    NEED_SAMPLES();
    DIR *top = opendir(samples_dir());
    REQUIRE(top != NULL);
    size_t files = 0, inexact_files = 0;
    struct dirent *d;
    while ((d = readdir(top)) != NULL) {
        if (d->d_name[0] == '.') continue;
        char sub[1024];
        snprintf(sub, sizeof sub, "%s/%s", samples_dir(), d->d_name);
        DIR *dir = opendir(sub);
        if (dir == NULL) continue;
        struct dirent *e;
        while ((e = readdir(dir)) != NULL) {
            if (!is_c3d_name(e->d_name)) continue;
            char path[2048];
            snprintf(path, sizeof path, "%s/%s", sub, e->d_name);
            gen_scale_on_file(t, path, &files, &inexact_files);
        }
        closedir(dir);
    }
    closedir(top);
    printf("  %zu sample files with analog data, %zu not bit-identical at GEN_SCALE x 0.3\n", files,
           inexact_files);
    CHECK(files >= 30);
}

/* GEN_SCALE argument checks. */
static void test_gen_scale_arguments(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, "SIGNED", GEN16_10V, 1);
    synth_channel(s, 0, "A", "V", 0, 1);
    fill_clean(s, 0, 1, 1000, 0);
    c3d_file *f = synth_open(t, s);
    free(s);
    REQUIRE(f != NULL);
    size_t n;
    CHECK_EQ_INT(c3d_set_gen_scale(f, 0.0, C3D_SCALE_KEEP_PHYSICAL, &n), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_gen_scale(f, NAN, C3D_SCALE_RESCALE, &n), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_gen_scale(f, 1.0, (c3d_scale_mode)0, &n), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_set_gen_scale(NULL, 1.0, C3D_SCALE_RESCALE, &n), C3D_ERR_INVALID_ARG);
    c3d_info info;
    c3d_file_info(f, &info);
    CHECK_EQ_DBL(info.gen_scale, (float)GEN16_10V);
    /* NULL inexact is allowed */
    CHECK_EQ_INT(c3d_set_gen_scale(f, GEN16_5V, C3D_SCALE_KEEP_PHYSICAL, NULL), C3D_OK);
    c3d_channel_scaling cs;
    CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, 2.0);
    CHECK_EQ_DBL(cs.gen_scale, GEN16_5V);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* One channel's SCALE and OFFSET                                           */
/* ------------------------------------------------------------------------ */

enum { CH_FRAMES = 50, CH_SPF = 4, CH_N = CH_FRAMES * CH_SPF };

/* Channels A (OFFSET 10, SCALE 0.5), B (-20, 0.25), C (0, 1, counts up to
 * +/-20000), GEN_SCALE 0.125. */
static c3d_file *channel_file(test_ctx *t, c3d_storage storage, float raw[CH_N][3])
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.storage = storage;
    o.point_rate = 100;
    o.samples_per_frame = CH_SPF;
    o.gen_scale = 0.125;
    c3d_file *f = NULL;
    CHECK_EQ_INT(c3d_new(&f, &o, NULL), C3D_OK);
    if (f == NULL) return NULL;
    CHECK_EQ_INT(c3d_add_analog(f, "A", "", "V", 10, 0.5, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_add_analog(f, "B", "", "N", -20, 0.25, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_add_analog(f, "C", "", "N", 0, 1, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_frame_count(f, CH_FRAMES), C3D_OK);
    for (int i = 0; i < CH_N; i++) {
        raw[i][0] = (float)(10 + (i % 200) - 100);
        raw[i][1] = (float)(-20 + 3 * (i % 50));
        raw[i][2] = (float)floor(20000 * sine(3, (uint32_t)i, CH_N) + 0.5);
    }
    CHECK_EQ_INT(c3d_set_analog_raw(f, 0, CH_N, NULL, 0, &raw[0][0]), C3D_OK);
    return f;
}

static size_t param_bytes_differ(const c3d_file *f, const char *name, const void *bytes,
                                 size_t size)
{
    const c3d_param *p = c3d_find_param(f, name);
    if (p == NULL || c3d_param_data_size(p) != size) return 1;
    return memcmp(c3d_param_data(p), bytes, size) != 0;
}

/* Refused edits change nothing: raw, physical, SCALE and OFFSET bytes. */
typedef struct frozen {
    snapshot s;
    void *scale_bytes, *offset_bytes;
    size_t scale_size, offset_size;
} frozen;

static void freeze(const c3d_file *f, frozen *z)
{
    take_snapshot(f, &z->s);
    const c3d_param *sp = c3d_find_param(f, "ANALOG:SCALE"),
                    *op = c3d_find_param(f, "ANALOG:OFFSET");
    z->scale_size = sp ? c3d_param_data_size(sp) : 0;
    z->offset_size = op ? c3d_param_data_size(op) : 0;
    z->scale_bytes = malloc(z->scale_size + 1);
    z->offset_bytes = malloc(z->offset_size + 1);
    if (sp) memcpy(z->scale_bytes, c3d_param_data(sp), z->scale_size);
    if (op) memcpy(z->offset_bytes, c3d_param_data(op), z->offset_size);
}

static void check_frozen(test_ctx *t, const c3d_file *f, frozen *z, const char *what)
{
    double worst;
    CHECK_MSG(changed_channels(f, &z->s, &worst) == 0, "%s: physical values changed", what);
    CHECK_MSG(raw_changes(f, &z->s) == 0, "%s: raw samples changed", what);
    CHECK_MSG(!param_bytes_differ(f, "ANALOG:SCALE", z->scale_bytes, z->scale_size),
              "%s: ANALOG:SCALE changed", what);
    CHECK_MSG(!param_bytes_differ(f, "ANALOG:OFFSET", z->offset_bytes, z->offset_size),
              "%s: ANALOG:OFFSET changed", what);
    free_snapshot(&z->s);
    free(z->scale_bytes);
    free(z->offset_bytes);
}

static void test_channel_edits_integer(test_ctx *t)
{
    static float raw[CH_N][3];
    c3d_file *f = channel_file(t, C3D_STORAGE_INT, raw);
    REQUIRE(f != NULL);
    snapshot s;
    REQUIRE(take_snapshot(f, &s));
    double worst;

    /* SCALE 0.5 -> 0.25 keeping physical values: raw' = 10 + (raw - 10) * 2 */
    size_t inexact = 12345;
    CHECK_EQ_INT(c3d_set_channel_scale(f, 0, 0.25, C3D_SCALE_KEEP_PHYSICAL, &inexact), C3D_OK);
    CHECK_EQ_UINT(inexact, 0);
    const float *r = c3d_analog_raw(f);
    size_t wrong = 0;
    for (int i = 0; i < CH_N; i++) {
        wrong += r[i * 3 + 0] != 10 + (raw[i][0] - 10) * 2;
        wrong += r[i * 3 + 1] != raw[i][1] || r[i * 3 + 2] != raw[i][2];
    }
    CHECK_EQ_UINT(wrong, 0);
    CHECK_EQ_UINT(changed_channels(f, &s, &worst), 0);
    c3d_channel_scaling cs;
    CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, 0.25);
    CHECK_EQ_DBL(cs.offset, 10.0);
    c3d_file *g = save_reopen(t, f, NULL);
    if (g != NULL) {
        CHECK_EQ_UINT(changed_channels(g, &s, &worst), 0);
        c3d_close(g);
    }

    /* 0.25 -> 0.75: raw' = 10 + (raw - 10) / 3 is not an integer: refused */
    frozen z;
    freeze(f, &z);
    inexact = 12345;
    CHECK_EQ_INT(c3d_set_channel_scale(f, 0, 0.75, C3D_SCALE_KEEP_PHYSICAL, &inexact),
                 C3D_ERR_INEXACT);
    check_frozen(t, f, &z, "SCALE ratio 1/3");

    /* C: SCALE 1 -> 0.5 doubles counts up to 40000: beyond int16, refused */
    freeze(f, &z);
    CHECK_EQ_INT(c3d_set_channel_scale(f, 2, 0.5, C3D_SCALE_KEEP_PHYSICAL, &inexact),
                 C3D_ERR_INEXACT);
    check_frozen(t, f, &z, "SCALE doubling beyond int16");

    /* B: OFFSET -20 -> -10: raw' = raw + 10 */
    inexact = 12345;
    CHECK_EQ_INT(c3d_set_channel_offset(f, 1, -10, C3D_SCALE_KEEP_PHYSICAL, &inexact), C3D_OK);
    CHECK_EQ_UINT(inexact, 0);
    r = c3d_analog_raw(f);
    wrong = 0;
    for (int i = 0; i < CH_N; i++) wrong += r[i * 3 + 1] != raw[i][1] + 10;
    CHECK_EQ_UINT(wrong, 0);
    CHECK_EQ_UINT(changed_channels(f, &s, &worst), 0);
    CHECK_EQ_INT(c3d_analog_scaling(f, 1, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.offset, -10.0);

    /* C: OFFSET 0 -> 20000 would need counts up to 40000: refused */
    freeze(f, &z);
    CHECK_EQ_INT(c3d_set_channel_offset(f, 2, 20000, C3D_SCALE_KEEP_PHYSICAL, &inexact),
                 C3D_ERR_INEXACT);
    check_frozen(t, f, &z, "OFFSET beyond int16");
    /* a fractional OFFSET cannot be stored in the int16 parameter */
    freeze(f, &z);
    CHECK(c3d_set_channel_offset(f, 2, 0.5, C3D_SCALE_KEEP_PHYSICAL, &inexact) != C3D_OK);
    check_frozen(t, f, &z, "fractional OFFSET");
    /* SCALE 0 is refused */
    freeze(f, &z);
    CHECK(c3d_set_channel_scale(f, 2, 0.0, C3D_SCALE_KEEP_PHYSICAL, &inexact) != C3D_OK);
    check_frozen(t, f, &z, "SCALE 0");
    CHECK_EQ_INT(c3d_set_channel_scale(f, 3, 1.0, C3D_SCALE_KEEP_PHYSICAL, &inexact),
                 C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_set_channel_offset(f, 3, 1.0, C3D_SCALE_RESCALE, &inexact), C3D_ERR_RANGE);
    free_snapshot(&s);

    /* rescale: raw kept, physical follow the new factor */
    REQUIRE(take_snapshot(f, &s));
    CHECK_EQ_INT(c3d_set_channel_scale(f, 2, 0.5, C3D_SCALE_RESCALE, &inexact), C3D_OK);
    CHECK_EQ_INT(c3d_set_channel_offset(f, 1, 7, C3D_SCALE_RESCALE, &inexact), C3D_OK);
    CHECK_EQ_UINT(raw_changes(f, &s), 0);
    const double *p = c3d_analog_physical(f);
    wrong = 0;
    for (int i = 0; i < CH_N; i++) {
        wrong += p[i * 3 + 2] != ((double)s.raw[i * 3 + 2] * 0.5) * 0.125;
        wrong += p[i * 3 + 1] != (((double)s.raw[i * 3 + 1] - 7) * 0.25) * 0.125;
        wrong += p[i * 3 + 0] != s.phys[i * 3 + 0];
    }
    CHECK_EQ_UINT(wrong, 0);
    free_snapshot(&s);
    c3d_close(f);
}

/* Float storage holds any re-expressed sample: a ratio of 5/3 is done and
 * the samples whose physical value moved are counted. */
static void test_channel_edits_float(test_ctx *t)
{
    static float raw[CH_N][3];
    c3d_file *f = channel_file(t, C3D_STORAGE_FLOAT, raw);
    REQUIRE(f != NULL);
    snapshot s;
    REQUIRE(take_snapshot(f, &s));
    size_t inexact = 12345;
    double s_new = (float)0.3;
    CHECK_EQ_INT(c3d_set_channel_scale(f, 0, 0.3, C3D_SCALE_KEEP_PHYSICAL, &inexact), C3D_OK);
    const double *p = c3d_analog_physical(f);
    const float *r = c3d_analog_raw(f);
    size_t moved = 0, far = 0, wrong_raw = 0;
    for (int i = 0; i < CH_N; i++) {
        double was = s.phys[i * 3], now = p[i * 3];
        moved += !same_double(was, now);
        /* the sample is the float nearest offset + (raw - offset) * ratio */
        double want_raw = 10 + ((double)raw[i][0] - 10) * (0.5 / s_new);
        wrong_raw += fabs((double)r[i * 3] - want_raw) > fabs(want_raw) * ldexp(1, -24);
        double lsb = fabs((double)r[i * 3]) * ldexp(1, -23) * s_new * 0.125;
        far += fabs(now - was) > lsb + 1e-300;
    }
    CHECK_MSG(inexact == moved, "reported %zu inexact samples, %zu moved", inexact, moved);
    CHECK_EQ_UINT(wrong_raw, 0);
    CHECK_EQ_UINT(far, 0);
    c3d_channel_scaling cs;
    CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, s_new);
    free_snapshot(&s);
    c3d_close(f);
}

/* Offset binary inferred (no ANALOG:FORMAT, every OFFSET at 0x8000): an
 * edit of one channel's OFFSET must not change how the other channels, or
 * the edited one, are read, in the handle or after a save. */
static void test_channel_offset_inferred_unsigned(test_ctx *t)
{
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_INT, 16, NULL, GEN16_10V, 2);
    synth_channel(s, 0, "A", "V", 32768, 1);
    synth_channel(s, 1, "B", "V", 32768, 1);
    for (uint32_t i = 0; i < SYN_N; i++) {
        s->v[i][0] = 32768 + floor(20000 * sine(3, i, SYN_N) + 0.5);
        s->v[i][1] = 32768 + floor(9000 * sine(7, i, SYN_N) + 0.5);
    }
    c3d_file *f = synth_open(t, s);
    REQUIRE(f != NULL);
    c3d_info info;
    c3d_file_info(f, &info);
    REQUIRE(info.analog_format == C3D_ANALOG_UNSIGNED);
    size_t inexact = 99;
    /* B: OFFSET 32768 -> 1000, rescale: only B's physical values change */
    CHECK_EQ_INT(c3d_set_channel_offset(f, 1, 1000, C3D_SCALE_RESCALE, &inexact), C3D_OK);
    for (int pass = 0; pass < 2; pass++) {
        c3d_file *g = pass == 0 ? f : save_reopen(t, f, NULL);
        if (g == NULL) break;
        const char *where = pass == 0 ? "in the handle" : "after save";
        const double *p = c3d_analog_physical(g);
        REQUIRE(p != NULL);
        size_t wrong_a = 0, wrong_b = 0;
        for (uint32_t i = 0; i < SYN_N; i++) {
            wrong_a += p[i * 2 + 0] != ((s->v[i][0] - 32768) * 1.0) * (double)(float)GEN16_10V;
            wrong_b += p[i * 2 + 1] != ((s->v[i][1] - 1000) * 1.0) * (double)(float)GEN16_10V;
        }
        CHECK_MSG(wrong_a == 0, "%s: %zu physical values of the untouched channel A changed", where,
                  wrong_a);
        CHECK_MSG(wrong_b == 0, "%s: %zu physical values of B are not (raw - 1000) x factor", where,
                  wrong_b);
        c3d_channel_scaling cs;
        c3d_analog_scaling(g, 0, &cs);
        CHECK_MSG(cs.format == C3D_ANALOG_UNSIGNED && cs.offset == 32768,
                  "%s: channel A read %s with OFFSET %g", where,
                  cs.format == C3D_ANALOG_UNSIGNED ? "unsigned" : "signed", cs.offset);
        if (g != f) c3d_close(g);
    }
    c3d_close(f);
    free(s);
}

/* ------------------------------------------------------------------------ */
/* The c3d.org samples: audit findings pinned                               */
/* ------------------------------------------------------------------------ */

static void audit_sample(test_ctx *t, const char *rel, const wantset *must, const wantset *may)
{
    c3d_file *f = open_sample(t, rel);
    if (f == NULL) return;
    audit_expect(t, rel, f, must, may);
    c3d_close(f);
}

/* sample_07 (16-bit, float storage of raw counts, OFFSET 32767/-32768 i.e.
 * offset binary without ANALOG:FORMAT, no BITS):
 *  - NU1-4 (13-16) and CH35-39 (35-39) hold 32768 in every sample: constant;
 *  - those and LFSW/RFSW (33, 34) have SCALE 1 V per count: 65536 V over
 *    16 bits, beyond any ADC;
 *  - no sample sits at a rail, every sample is an integer count.
 * A judgement either way (not pinned): EMG2 (18) follows EMG1 with
 * correlation 0.97 (possible crosstalk ghost); the moment channels' factor
 * of ~4.5 "Nm" per count (~300 kNm full scale) is generous but the unit
 * may be mislabelled. */
static void test_audit_sample07(test_ctx *t)
{
    NEED_SAMPLES();
    wantset must = {0}, may = {0};
    want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
    want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
    want_one(&must, C3D_AUDIT_UNSIGNED_OFFSETS, 0);
    want_add(&must, C3D_AUDIT_IMPLAUSIBLE_SCALE, 13, 16);
    want_add(&must, C3D_AUDIT_IMPLAUSIBLE_SCALE, 33, 39);
    want_add(&must, C3D_AUDIT_DEAD_CHANNEL, 13, 16);
    want_add(&must, C3D_AUDIT_DEAD_CHANNEL, 35, 39);
    want_one(&may, C3D_AUDIT_DEAD_CHANNEL, 18);
    want_add(&may, C3D_AUDIT_IMPLAUSIBLE_SCALE, 4, 6);
    want_add(&may, C3D_AUDIT_IMPLAUSIBLE_SCALE, 10, 12);
    audit_sample(t, "sample_07/16bitanalog.c3d", &must, &may);
}

/* sample_25 03/04 (Vicon Nexus, float, SCALE = GEN_SCALE = 1):
 *  - pre-scaled; no BITS;
 *  - the voltage channels 13-16, 21, 22, 25-28 lie on a grid of
 *    ~1.5259e-7 V (10-20 levels, residual < 0.1 % of the step, far above
 *    float32 resolution); 17-20, 23, 24 only differ by float32 steps
 *    (values near -3.6 V): no ADC grid;
 *  - 04 only: the idle second plate's Fx2, Fy2, Fz2, Mz2 (7, 8, 9, 12) lie
 *    on grids of 0.0114, 0.0115, 0.0448 N and 0.016 Nmm; in 03 no plate
 *    channel is on a grid;
 *  - no raw reconstruction is trustworthy: the grids do not pass through 0
 *    within the precision of the fitted step (channel 13 admits one exact
 *    float32 reading through 0, 9765 steps from the data, which 11 levels
 *    cannot confirm: a judgement, not pinned);
 *  - whether a channel of a few LSB of float noise is dead is a judgement
 *    for pre-scaled data (not pinned).
 * 04i (DEC integer copy of 04): the voltage channels rounded to constant
 * counts (13-28) with 1 V per count (implausible); Fx2 constant -1; Mx1
 * wraps around at +/-32768 (no code describes a wrap; nothing at a rail). */
static void test_audit_sample25(test_ctx *t)
{
    NEED_SAMPLES();
    for (int k = 0; k < 2; k++) {
        wantset must = {0}, may = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        want_one(&must, C3D_AUDIT_PRESCALED, 0);
        want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
        want_add(&must, C3D_AUDIT_ADC_GRID, 13, 16);
        want_add(&must, C3D_AUDIT_ADC_GRID, 21, 22);
        want_add(&must, C3D_AUDIT_ADC_GRID, 25, 28);
        /* plate 2's Fx, Fy, Fz and Mz lie on a grid in both trials (03: 780
         * to 957 distinct values, each within 0.2 % of a step of 0.0114 N,
         * 0.0115 N, 0.0448 N, 0.0160 Nmm; checked outside the library) */
        want_add(&must, C3D_AUDIT_ADC_GRID, 7, 9);
        want_one(&must, C3D_AUDIT_ADC_GRID, 12);
        if (k == 1) want_add(&may, C3D_AUDIT_DEAD_CHANNEL, 7, 12);
        want_one(&may, C3D_AUDIT_RAW_RECOVERABLE, 13);
        want_add(&may, C3D_AUDIT_DEAD_CHANNEL, 13, 28);
        audit_sample(t, k == 0 ? "sample_25/analogfpscale03.c3d" : "sample_25/analogfpscale04.c3d",
                     &must, &may);
    }
    wantset must = {0}, may = {0};
    want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
    want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
    want_add(&must, C3D_AUDIT_IMPLAUSIBLE_SCALE, 13, 28);
    want_add(&must, C3D_AUDIT_DEAD_CHANNEL, 13, 28);
    want_one(&must, C3D_AUDIT_DEAD_CHANNEL, 7);
    /* Fx1 (-3..0), Fy2 (-1/0 noise), Fz2 (-26..-23), Mz2 (2/3): a few counts */
    want_one(&may, C3D_AUDIT_DEAD_CHANNEL, 1);
    want_add(&may, C3D_AUDIT_DEAD_CHANNEL, 8, 9);
    want_one(&may, C3D_AUDIT_DEAD_CHANNEL, 12);
    audit_sample(t, "sample_25/analogfpscale04i.c3d", &must, &may);
}

/* sample_02 (AMASS/Vicon 370, 12-bit counts with OFFSET 2048, GEN_SCALE
 * 0.5, no BITS): channels 7, 8, 15 and 16 are unconnected ADC inputs that
 * follow their neighbour (correlation 0.97-0.997); no plate uses them.
 * Identical in all six encodings. */
static void test_audit_sample02(test_ctx *t)
{
    NEED_SAMPLES();
    static const char *const files[] = {"pc_int",   "pc_real", "dec_int",
                                        "dec_real", "sgi_int", "sgi_real"};
    for (size_t i = 0; i < 6; i++) {
        char rel[64];
        snprintf(rel, sizeof rel, "sample_02/%s.c3d", files[i]);
        wantset must = {0}, may = {0};
        want_one(&must, C3D_AUDIT_BITS_MISSING, 0);
        want_add(&must, C3D_AUDIT_DEAD_CHANNEL, 7, 8);
        want_add(&must, C3D_AUDIT_DEAD_CHANNEL, 15, 16);
        /* moment factors of ~120 ntmm per count: plausibility depends on
         * the bits assumed */
        want_add(&may, C3D_AUDIT_IMPLAUSIBLE_SCALE, 4, 6);
        want_add(&may, C3D_AUDIT_IMPLAUSIBLE_SCALE, 12, 14);
        audit_sample(t, rel, &must, &may);
    }
}

/* ------------------------------------------------------------------------ */
/* Float analog to integer storage                                          */
/* ------------------------------------------------------------------------ */

/* Longest run of equal samples at +/-32767 or -32768 in channel c. */
static size_t rail_run(const float *raw, size_t a, uint64_t n, size_t c)
{
    size_t best = 0, run = 0;
    for (uint64_t i = 0; i < n; i++) {
        float v = raw[i * a + c];
        int rail = v == 32767.0f || v == -32767.0f || v == -32768.0f;
        run = rail && i > 0 && raw[(i - 1) * a + c] == v ? run + 1 : (size_t)rail;
        if (run > best) best = run;
    }
    return best;
}

static void test_int_analog_sample25_04(test_ctx *t)
{
    NEED_SAMPLES();
    c3d_file *f = open_sample(t, "sample_25/analogfpscale04.c3d");
    REQUIRE(f != NULL);
    snapshot s;
    REQUIRE(take_snapshot(f, &s));
    size_t a = s.a;
    c3d_int_analog *plan = calloc(a, sizeof *plan);
    REQUIRE(plan != NULL);
    CHECK_EQ_INT(c3d_plan_int_analog(f, plan), C3D_OK);
    double accept = 0;
    for (size_t c = 0; c < a; c++) {
        if (plan[c].max_error > accept) accept = plan[c].max_error;
        /* the least resolution lost: a step of at most max(range, max|v|)
         * / 65000 is always possible with an int16 OFFSET */
        double lo = INFINITY, hi = -INFINITY;
        for (uint64_t i = 0; i < s.n; i++) {
            double v = s.phys[i * a + c];
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
        double bound = 0.5 * fmax(hi - lo, fmax(fabs(lo), fabs(hi))) / 65000.0;
        CHECK_MSG(plan[c].max_error <= bound, "04 channel %zu: plan max_error %.9g > %.9g", c + 1,
                  plan[c].max_error, bound);
        CHECK_MSG(plan[c].offset >= -32768 && plan[c].offset <= 32767 &&
                      plan[c].offset == floor(plan[c].offset),
                  "04 channel %zu: plan OFFSET %.9g is not an int16 (signed data)", c + 1,
                  plan[c].offset);
    }
    /* Mx1 spans -48401..40676 Nmm: it cannot be exact */
    CHECK(!plan[3].exact && plan[3].max_error > 0);
    /* without accepting a loss: refused, nothing changed */
    c3d_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_make_int_analog(f, 0, &err), C3D_ERR_INEXACT);
    CHECK_EQ_UINT(raw_changes(f, &s), 0);
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_make_int_analog(f, accept, &err);
    CHECK_MSG(st == C3D_OK, "make_int_analog(%.9g): %s", accept, c3d_strerror(st));
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.processor = C3D_PROC_DEC;
    so.storage = C3D_STORAGE_INT;
    c3d_file *g = st == C3D_OK ? save_reopen(t, f, &so) : NULL;
    if (g != NULL) {
        c3d_info info;
        c3d_file_info(g, &info);
        CHECK_EQ_INT(info.storage, C3D_STORAGE_INT);
        CHECK_EQ_INT(info.processor, C3D_PROC_DEC);
        const double *p = c3d_analog_physical(g);
        const float *r = c3d_analog_raw(g);
        REQUIRE(p != NULL && r != NULL && c3d_analog_samples(g) == s.n);
        for (size_t c = 0; c < a; c++) {
            size_t beyond = 0;
            double worst = 0;
            for (uint64_t i = 0; i < s.n; i++) {
                double e = fabs(p[i * a + c] - (double)(float)s.phys[i * a + c]);
                worst = e > worst ? e : worst;
                beyond += !(e <= plan[c].max_error * (1 + 1e-9) + 1e-300);
            }
            CHECK_MSG(beyond == 0,
                      "04 -> int channel %zu: %zu values beyond max_error %.9g (worst %.9g)", c + 1,
                      beyond, plan[c].max_error, worst);
            CHECK_MSG(rail_run(r, a, s.n, c) < 2, "04 -> int channel %zu sits at the int16 limit",
                      c + 1);
        }
        /* Mx1 keeps its sign where 04i wrapped it */
        size_t flips = 0;
        for (uint64_t i = 0; i < s.n; i++) {
            double was = s.phys[i * a + 3], now = p[i * a + 3];
            flips += fabs(was) > 1 && (was > 0) != (now > 0);
        }
        CHECK_EQ_UINT(flips, 0);
        c3d_close(g);
    }
    free(plan);
    free_snapshot(&s);
    c3d_close(f);
}

/* Float data on a 12-bit grid fit 16-bit counts exactly. */
static void test_int_analog_exact_grid(test_ctx *t)
{
    static int32_t k12[SYN_N], k14[SYN_N], kodd[SYN_N];
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 0, NULL, 1.0, 4);
    synth_channel(s, 0, "V12", "V", 0, 1);
    synth_channel(s, 1, "FREE", "V", 0, 1);
    synth_channel(s, 2, "V14", "V", 0, 1);
    synth_channel(s, 3, "ODD", "N", 0, 1);
    fill_prescaled(s, k12, k14, kodd, 0.0123f);
    s->nch = 3; /* V12, FREE, V14 */
    c3d_file *f = synth_open(t, s);
    free(s);
    REQUIRE(f != NULL);
    snapshot before;
    REQUIRE(take_snapshot(f, &before));
    c3d_int_analog plan[3];
    CHECK_EQ_INT(c3d_plan_int_analog(f, plan), C3D_OK);
    CHECK_MSG(plan[0].exact && plan[0].max_error == 0, "12-bit grid: plan exact %d, max_error %.9g",
              plan[0].exact, plan[0].max_error);
    CHECK_MSG(plan[2].exact && plan[2].max_error == 0, "14-bit grid: plan exact %d, max_error %.9g",
              plan[2].exact, plan[2].max_error);
    CHECK(!plan[1].exact && plan[1].max_error > 0);
    /* the FREE channel loses: refused unless accepted */
    CHECK_EQ_INT(c3d_make_int_analog(f, 0, NULL), C3D_ERR_INEXACT);
    CHECK_EQ_UINT(raw_changes(f, &before), 0);
    c3d_status st = c3d_make_int_analog(f, plan[1].max_error, NULL);
    CHECK_MSG(st == C3D_OK, "make_int_analog accepting FREE's loss: %s", c3d_strerror(st));
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.storage = C3D_STORAGE_INT;
    c3d_file *g = st == C3D_OK ? save_reopen(t, f, &so) : NULL;
    if (g != NULL) {
        const double *p = c3d_analog_physical(g);
        REQUIRE(p != NULL);
        size_t grid_changed = 0, free_far = 0;
        for (uint32_t i = 0; i < SYN_N; i++) {
            grid_changed += (float)p[i * 3 + 0] != (float)before.phys[i * 3 + 0];
            grid_changed += (float)p[i * 3 + 2] != (float)before.phys[i * 3 + 2];
            free_far +=
                !(fabs(p[i * 3 + 1] - before.phys[i * 3 + 1]) <= plan[1].max_error * (1 + 1e-9));
        }
        CHECK_EQ_UINT(grid_changed, 0);
        CHECK_EQ_UINT(free_far, 0);
        c3d_close(g);
    }
    free_snapshot(&before);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Reconstruction of raw counts                                             */
/* ------------------------------------------------------------------------ */

static void test_reconstruct_synthetic(test_ctx *t)
{
    static int32_t k12[SYN_N], k14[SYN_N], kodd[SYN_N];
    const float odd_step = 0.0123f;
    synth *s = synth_new(C3DGEN_INTEL, C3DGEN_FLOAT, 0, NULL, 1.0, 4);
    synth_channel(s, 0, "V12", "V", 0, 1);
    synth_channel(s, 1, "FREE", "V", 0, 1);
    synth_channel(s, 2, "V14", "V", 0, 1);
    synth_channel(s, 3, "ODD", "N", 0, 1);
    fill_prescaled(s, k12, k14, kodd, odd_step);
    c3d_file *f = synth_open(t, s);
    free(s);
    REQUIRE(f != NULL);
    snapshot before;
    REQUIRE(take_snapshot(f, &before));
    size_t rebuilt = 0;
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &rebuilt), C3D_OK);
    CHECK_EQ_UINT(rebuilt, 3);
    const float *r = c3d_analog_raw(f);
    const double *p = c3d_analog_physical(f);
    size_t wrong12 = 0, wrong14 = 0, wrongodd = 0, free_moved = 0, phys_moved = 0;
    for (uint32_t i = 0; i < SYN_N; i++) {
        wrong12 += r[i * 4 + 0] != (float)k12[i];
        wrong14 += r[i * 4 + 2] != (float)k14[i];
        wrongodd += r[i * 4 + 3] != (float)kodd[i];
        free_moved += memcmp(&r[i * 4 + 1], &before.raw[i * 4 + 1], sizeof(float)) != 0;
        for (int c = 0; c < 4; c++)
            phys_moved += (float)p[i * 4 + c] != (float)before.phys[i * 4 + c];
    }
    CHECK_EQ_UINT(wrong12, 0);
    CHECK_EQ_UINT(wrong14, 0);
    CHECK_EQ_UINT(wrongodd, 0);
    CHECK_EQ_UINT(free_moved, 0);
    CHECK_EQ_UINT(phys_moved, 0);
    c3d_channel_scaling cs;
    CHECK_EQ_INT(c3d_analog_scaling(f, 0, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, LSB12_10V);
    CHECK_EQ_DBL(cs.offset, 0);
    CHECK_EQ_INT(c3d_analog_scaling(f, 2, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, LSB14_5V);
    CHECK_EQ_INT(c3d_analog_scaling(f, 3, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, odd_step);
    CHECK_EQ_INT(c3d_analog_scaling(f, 1, &cs), C3D_OK);
    CHECK_EQ_DBL(cs.scale, 1.0);
    /* nothing left to rebuild */
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &rebuilt), C3D_OK);
    CHECK_EQ_UINT(rebuilt, 0);
    free_snapshot(&before);
    c3d_close(f);
}

/* A pre-scaled 12-bit file alone: rebuilt to the original counts, then
 * stored as integers. */
static void test_reconstruct_then_integer(test_ctx *t)
{
    static int32_t k12[SYN_N], k14[SYN_N], kodd[SYN_N];
    synth *s = synth_new(C3DGEN_DEC, C3DGEN_FLOAT, 12, NULL, 1.0, 4);
    fill_prescaled(s, k12, k14, kodd, 0.0123f);
    s->nch = 1;
    synth_channel(s, 0, "V12", "V", 0, 1);
    c3d_file *f = synth_open(t, s);
    free(s);
    REQUIRE(f != NULL);
    size_t rebuilt = 0;
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &rebuilt), C3D_OK);
    CHECK_EQ_UINT(rebuilt, 1);
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.storage = C3D_STORAGE_INT;
    c3d_file *g = save_reopen(t, f, &so);
    if (g != NULL) {
        const float *r = c3d_analog_raw(g);
        const double *p = c3d_analog_physical(g);
        REQUIRE(r != NULL && p != NULL);
        size_t wrong = 0;
        for (uint32_t i = 0; i < SYN_N; i++)
            wrong += r[i] != (float)k12[i] || p[i] != (double)k12[i] * LSB12_10V;
        CHECK_EQ_UINT(wrong, 0);
        wantset must = {0};
        want_one(&must, C3D_AUDIT_GEN_SCALE_KNOWN, 0);
        audit_expect(t, "rebuilt 12-bit in integer storage", g, &must, NULL);
        c3d_close(g);
    }
    c3d_close(f);
}

/* sample_15 (FP1, FP2) and sample_22: the voltage channels on the 12-bit
 * grids (CH00, CH01: 20/4096 V, counts 0..908; a1/a2_M*TorMSRD: 10/4096 V,
 * counts 1354..1367) are the channels rebuilt; their physical values stay
 * the same in float32 and nothing else changes. */
static void reconstruct_sample(test_ctx *t, const char *rel, int first, int last, double lsb)
{
    c3d_file *f = open_sample(t, rel);
    if (f == NULL) return;
    snapshot s;
    if (!take_snapshot(f, &s)) {
        CHECK_MSG(0, "%s: no analog data", rel);
        c3d_close(f);
        return;
    }
    c3d_finding *x = NULL;
    size_t n = 0, recoverable = 0;
    CHECK_EQ_INT(c3d_audit(f, &x, &n), C3D_OK);
    int is_rec[64] = {0};
    for (size_t i = 0; i < n; i++)
        if (x[i].code == C3D_AUDIT_RAW_RECOVERABLE && x[i].channel >= 0 && x[i].channel < 64) {
            recoverable++;
            is_rec[x[i].channel] = 1;
        }
    c3d_free(x);
    for (int c = first; c <= last; c++)
        CHECK_MSG(is_rec[c - 1], "%s: channel %d not RAW_RECOVERABLE", rel, c);
    size_t rebuilt = 0;
    CHECK_EQ_INT(c3d_reconstruct_raw(f, &rebuilt), C3D_OK);
    CHECK_EQ_UINT(rebuilt, recoverable);
    const float *r = c3d_analog_raw(f);
    const double *p = c3d_analog_physical(f);
    size_t moved = 0, not_int = 0, others = 0;
    for (size_t c = 0; c < s.a; c++)
        for (uint64_t i = 0; i < s.n; i++) {
            size_t k = (size_t)i * s.a + c;
            moved += (float)p[k] != (float)s.phys[k];
            if (c < 64 && is_rec[c])
                not_int += r[k] != floorf(r[k]);
            else
                others += memcmp(&r[k], &s.raw[k], sizeof r[k]) != 0;
        }
    CHECK_MSG(moved == 0, "%s: %zu physical values moved", rel, moved);
    CHECK_EQ_UINT(not_int, 0);
    CHECK_EQ_UINT(others, 0);
    for (int c = first; c <= last; c++) {
        c3d_channel_scaling cs;
        CHECK_EQ_INT(c3d_analog_scaling(f, (size_t)c - 1, &cs), C3D_OK);
        CHECK_MSG(cs.factor == lsb, "%s channel %d: factor %.9g, want the ADC step %.9g", rel, c,
                  cs.factor, lsb);
    }
    free_snapshot(&s);
    c3d_close(f);
}

static void test_reconstruct_samples(test_ctx *t)
{
    NEED_SAMPLES();
    reconstruct_sample(t, "sample_15/FP1.C3D", 1, 2, LSB12_10V);
    reconstruct_sample(t, "sample_15/FP2.C3D", 1, 2, LSB12_10V);
    reconstruct_sample(t, "sample_22/BKINtechnologies.c3d", 17, 20, LSB12_5V);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_scaling_table);
    TEST_RUN(&t, test_scaling_table_continuation);
    TEST_RUN(&t, test_audit_clean_16bit);
    TEST_RUN(&t, test_audit_12bit_offset_binary);
    TEST_RUN(&t, test_audit_14bit_dead_and_clipped);
    TEST_RUN(&t, test_audit_16bit_unsigned);
    TEST_RUN(&t, test_audit_bits_and_offsets);
    TEST_RUN(&t, test_audit_factors);
    TEST_RUN(&t, test_audit_non_finite);
    TEST_RUN(&t, test_audit_non_finite_factors);
    TEST_RUN(&t, test_audit_short_lists);
    TEST_RUN(&t, test_audit_prescaled);
    TEST_RUN(&t, test_audit_prescaled_unipolar);
    TEST_RUN(&t, test_audit_no_grid_near_float_precision);
    TEST_RUN(&t, test_no_channels);
    TEST_RUN(&t, test_gen_scale_arguments);
    TEST_RUN(&t, test_gen_scale_every_sample);
    TEST_RUN(&t, test_channel_edits_integer);
    TEST_RUN(&t, test_channel_edits_float);
    TEST_RUN(&t, test_channel_offset_inferred_unsigned);
    TEST_RUN(&t, test_audit_sample07);
    TEST_RUN(&t, test_audit_sample25);
    TEST_RUN(&t, test_audit_sample02);
    TEST_RUN(&t, test_int_analog_sample25_04);
    TEST_RUN(&t, test_int_analog_exact_grid);
    TEST_RUN(&t, test_reconstruct_synthetic);
    TEST_RUN(&t, test_reconstruct_then_integer);
    TEST_RUN(&t, test_reconstruct_samples);
    return test_finish(&t);
}
