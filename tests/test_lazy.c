/*
 * Derived arrays (residuals, camera masks, physical analog values) made on
 * their getter's first call, or by the open's pass when asked for there: an open allocates only the stored values; the
 * arrays made later equal the frame decoder's (a stream of the same bytes);
 * concurrent first calls make each array once; an allocation failure gives
 * NULL / C3D_ERR_NOMEM and a usable handle; edits give the same arrays
 * whether the derived ones were made before or after them; points with NaN
 * or infinite coordinates read residual -1 and cameras 0.
 */
#include "perf_util.h"

#include <pthread.h>

/* An open through the counting allocator; derived: c3d_open_options.derived,
 * threads its threads. */
static c3d_status open_derived(const pu_file *pf, pu_counting *c, unsigned derived,
                               unsigned threads, c3d_file **out)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    c3d_allocator al = pu_counting_allocator(c);
    o.allocator = &al;
    o.derived = derived;
    o.threads = threads;
    return c3d_open_memory(out, pf->bytes, pf->size, &o, NULL);
}

static c3d_status open_counted(const pu_file *pf, pu_counting *c, c3d_file **out)
{
    return open_derived(pf, c, 0, 0, out);
}

static pu_file make_file(int proc, int storage, uint32_t frames, unsigned quirks, uint64_t seed)
{
    pu_file pf;
    memset(&pf, 0, sizeof pf);
    snprintf(pf.name, sizeof pf.name, "proc %d storage %d quirks %u", proc, storage, quirks);
    pf.bytes = pu_build(proc, storage, frames, 40, 40, 4, quirks, seed, &pf.size);
    return pf;
}

/* ---- the frame decoder's values, from a stream ------------------------------- */

typedef struct decoded {
    size_t npts, nana;
    float *res;
    uint8_t *cam;
    double *phys;
} decoded;

static int stream_values(const pu_file *pf, decoded *d)
{
    c3d_stream *s = NULL;
    if (c3d_stream_open_memory(&s, pf->bytes, pf->size, NULL, NULL) != C3D_OK) return -1;
    c3d_info in;
    c3d_stream_info(s, &in);
    d->npts = (size_t)in.frames * in.points;
    d->nana = (size_t)in.frames * in.samples_per_frame * in.analog_channels;
    d->res = malloc(d->npts * sizeof *d->res + 1);
    d->cam = malloc(d->npts + 1);
    d->phys = malloc(d->nana * sizeof *d->phys + 1);
    c3d_stream_out o = {NULL, d->res, d->cam, NULL, NULL, d->phys};
    c3d_status st = c3d_stream_read(s, 0, in.frames, NULL, 0, NULL, 0, &o);
    c3d_stream_close(s);
    return st == C3D_OK && d->res && d->cam && d->phys ? 0 : -1;
}

static void free_decoded(decoded *d)
{
    free(d->res);
    free(d->cam);
    free(d->phys);
}

static int same_as_decoder(const c3d_file *f, const decoded *d)
{
    const float *res = c3d_residuals(f);
    const uint8_t *cam = c3d_cameras(f);
    const double *phys = c3d_analog_physical(f);
    return res && cam && phys && pu_same(res, d->res, d->npts * sizeof *res) &&
           pu_same(cam, d->cam, d->npts) && pu_same(phys, d->phys, d->nana * sizeof *phys);
}

/* ---- tests ------------------------------------------------------------------ */

/* An open holds the stored values only: a float file's arrays are about the
 * file's size; the derived arrays come on the first getter call and equal
 * the decoder's, in every encoding, with the quirks that touch them. */
static void test_open_holds_stored_values(test_ctx *t)
{
    static const int procs[] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    for (int i = 0; i < 3; i++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            unsigned quirks = PU_QUIRK_INVALID_COORDS | PU_QUIRK_WORD4 | PU_QUIRK_NAN;
            pu_file pf = make_file(procs[i], storage, 3000, quirks, 11u + (unsigned)i);
            REQUIRE(pf.bytes != NULL);
            pu_counting c = {0};
            c3d_file *f = NULL;
            REQUIRE(open_counted(&pf, &c, &f) == C3D_OK);
            c3d_info in;
            c3d_file_info(f, &in);
            size_t npts = (size_t)in.frames * in.points;
            size_t nana = (size_t)in.frames * in.samples_per_frame * in.analog_channels;
            size_t stored = npts * 16 + nana * 4; /* xyz + fourth word, raw analog */
            size_t held = atomic_load(&c.live);
            int quirky_words = storage == C3DGEN_FLOAT; /* PU_QUIRK_WORD4: made at open */
            size_t derived_pts = npts * 5;
            /* besides: the stored bytes of invalid points' coordinates (1 in
             * 13) and NaN ones (1 in 97), 24 bytes each in a doubling vector */
            size_t exceptions = 2 * 24 * (npts / 13 + npts / 97);
            CHECK_MSG(held < stored + (quirky_words ? derived_pts : 0) + exceptions + (256u << 10),
                      "%s: open holds %zu bytes for %zu stored", pf.name, held, stored);
            decoded d = {0};
            REQUIRE(stream_values(&pf, &d) == 0);
            CHECK_MSG(same_as_decoder(f, &d), "%s: derived arrays differ from the decoder's",
                      pf.name);
            size_t after = atomic_load(&c.live);
            CHECK_MSG(after >= held + nana * 8 + (quirky_words ? 0 : derived_pts),
                      "%s: getters made %zu bytes", pf.name, after - held);
            free_decoded(&d);
            c3d_close(f);
            free(pf.bytes);
        }
}

typedef struct racer {
    const c3d_file *f;
    atomic_int *go;
    const float *res;
    const uint8_t *cam;
    const double *phys;
    int order;
} racer;

static void *race(void *arg)
{
    racer *r = arg;
    while (!atomic_load(r->go)) {}
    /* different threads ask in different orders */
    if (r->order & 1) {
        r->phys = c3d_analog_physical(r->f);
        r->res = c3d_residuals(r->f);
    } else {
        r->res = c3d_residuals(r->f);
        r->phys = c3d_analog_physical(r->f);
    }
    r->cam = c3d_cameras(r->f);
    return NULL;
}

/* Eight threads call the getters of one fresh handle at once: each array is
 * made once (one allocation each), every thread sees the same pointers and
 * the values are the decoder's. */
static void test_concurrent_first_calls(test_ctx *t)
{
    pu_file pf = make_file(C3DGEN_INTEL, C3DGEN_FLOAT, 20000, PU_QUIRK_NAN, 5);
    REQUIRE(pf.bytes != NULL);
    decoded d = {0};
    REQUIRE(stream_values(&pf, &d) == 0);
    for (int round = 0; round < 5; round++) {
        pu_counting c = {0};
        c3d_file *f = NULL;
        REQUIRE(open_counted(&pf, &c, &f) == C3D_OK);
        size_t calls = atomic_load(&c.calls);
        atomic_int go = 0;
        racer r[8];
        pthread_t th[8];
        for (int i = 0; i < 8; i++) {
            r[i] = (racer){f, &go, NULL, NULL, NULL, i};
            REQUIRE(pthread_create(&th[i], NULL, race, &r[i]) == 0);
        }
        atomic_store(&go, 1);
        for (int i = 0; i < 8; i++) pthread_join(th[i], NULL);
        CHECK_MSG(atomic_load(&c.calls) - calls == 3, "round %d: %zu allocations, not 3", round,
                  atomic_load(&c.calls) - calls);
        for (int i = 0; i < 8; i++)
            CHECK(r[i].res && r[i].res == r[0].res && r[i].cam == r[0].cam &&
                  r[i].phys == r[0].phys);
        CHECK(same_as_decoder(f, &d));
        c3d_close(f);
    }
    free_decoded(&d);
    free(pf.bytes);
}

/* A derived array that cannot be allocated: NULL, C3D_ERR_NOMEM from
 * c3d_prepare, the stored arrays and copy-outs as before; once memory is
 * there again the same call makes the array. */
static void test_nomem_on_lazy_getter(test_ctx *t)
{
    pu_file pf = make_file(C3DGEN_MIPS, C3DGEN_INT, 3000, 0, 9);
    REQUIRE(pf.bytes != NULL);
    decoded d = {0};
    REQUIRE(stream_values(&pf, &d) == 0);
    pu_counting c = {0};
    c3d_file *f = NULL;
    REQUIRE(open_counted(&pf, &c, &f) == C3D_OK);
    const float *xyz = c3d_points(f), *raw = c3d_analog_raw(f);
    REQUIRE(xyz != NULL && raw != NULL);
    atomic_store(&c.fail_from, (size_t)4096);
    CHECK(c3d_analog_physical(f) == NULL);
    CHECK(c3d_residuals(f) == NULL);
    CHECK(c3d_cameras(f) == NULL);
    c3d_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_prepare(f, C3D_DERIVED_ALL, &err), C3D_ERR_NOMEM);
    CHECK_EQ_INT(err.code, C3D_ERR_NOMEM);
    CHECK_EQ_INT(c3d_prepare(f, 1u << 7, &err), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_prepare(NULL, C3D_DERIVED_ALL, &err), C3D_ERR_INVALID_ARG);
    /* the handle is usable: stored arrays, copies, a save */
    CHECK(c3d_points(f) == xyz && c3d_analog_raw(f) == raw);
    double phys[40 * 4];
    CHECK_EQ_INT(c3d_copy_analog_physical(f, 40, 4, NULL, 0, phys), C3D_OK);
    CHECK(pu_same(phys, d.phys + 40 * 40, sizeof phys));
    atomic_store(&c.fail_from, (size_t)0);
    void *out = NULL;
    size_t n = 0;
    CHECK_EQ_INT(c3d_save_memory(f, NULL, &out, &n, NULL), C3D_OK);
    CHECK(n == pf.size && out && memcmp(out, pf.bytes, n) == 0);
    c3d_free(out);
    CHECK_EQ_INT(c3d_prepare(f, C3D_DERIVED_ALL, &err), C3D_OK);
    CHECK(same_as_decoder(f, &d));
    c3d_close(f);
    CHECK_EQ_UINT(atomic_load(&c.live), 0);
    free_decoded(&d);
    free(pf.bytes);
}

/* The edits a caller makes, the same on both handles. */
static c3d_status edit(c3d_file *f)
{
    size_t inexact = 0, idx = 0;
    float raw[10];
    for (int i = 0; i < 10; i++) raw[i] = (float)(100 * i - 300);
    uint32_t ch = 2, pt[2] = {1, 7};
    float xyz[2 * 3 * 2] = {1.5f, 2.5f, 3.5f, 4, 5, 6, NAN, 0, 0, 7, 8, 9};
    float res[4] = {1.234f, 0.5f, 2.0f, 300.0f};
    uint8_t cam[4] = {0x15, 0x7F, 3, 0x40};
    c3d_status st = c3d_set_analog_raw(f, 20, 10, &ch, 1, raw);
    if (st == C3D_OK) st = c3d_set_channel_scale(f, 1, 0.25, C3D_SCALE_KEEP_PHYSICAL, &inexact);
    if (st == C3D_OK) st = c3d_set_channel_offset(f, 3, 7, C3D_SCALE_RESCALE, &inexact);
    if (st == C3D_OK) st = c3d_set_gen_scale(f, 2.0, C3D_SCALE_RESCALE, &inexact);
    if (st == C3D_OK) st = c3d_set_point_data(f, 10, 2, pt, 2, xyz, res, cam);
    if (st == C3D_OK) st = c3d_remove_point(f, 3);
    if (st == C3D_OK) st = c3d_add_analog(f, "NEW", "", "V", 0, 0.5, &idx);
    if (st == C3D_OK) st = c3d_set_frame_count(f, 2500);
    return st;
}

/* Derived arrays made before the edits (and kept up to date by them) equal
 * those made after; physical values always follow the raw samples and the
 * current factors; set residuals and cameras are kept as given. */
static void test_edits_after_lazy(test_ctx *t)
{
    pu_file pf = make_file(C3DGEN_INTEL, C3DGEN_FLOAT, 2000, PU_QUIRK_NAN, 3);
    REQUIRE(pf.bytes != NULL);
    c3d_file *early = NULL, *late = NULL;
    REQUIRE(c3d_open_memory(&early, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    REQUIRE(c3d_open_memory(&late, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    REQUIRE(c3d_prepare(early, C3D_DERIVED_ALL, NULL) == C3D_OK);
    c3d_file *at_open = NULL; /* derived arrays made by the open's pass */
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.derived = C3D_DERIVED_ALL;
    REQUIRE(c3d_open_memory(&at_open, pf.bytes, pf.size, &o, NULL) == C3D_OK);
    const double *phys = c3d_analog_physical(early);
    CHECK_EQ_INT(c3d_set_channel_scale(early, 0, 0.125, C3D_SCALE_RESCALE, NULL), C3D_OK);
    CHECK(c3d_analog_physical(early) == phys); /* updated in place */
    float r = 1234.0f;
    uint32_t two = 2;
    CHECK_EQ_INT(c3d_set_analog_raw(early, 5, 1, &two, 1, &r), C3D_OK);
    CHECK_EQ_INT(c3d_set_analog_raw(late, 5, 1, &two, 1, &r), C3D_OK);
    c3d_channel_scaling s2;
    REQUIRE(c3d_analog_scaling(early, 2, &s2) == C3D_OK);
    CHECK_EQ_DBL(phys[5 * 40 + 2], ((1234.0 - s2.offset) * s2.scale) * s2.gen_scale);
    CHECK_EQ_INT(c3d_set_channel_scale(late, 0, 0.125, C3D_SCALE_RESCALE, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_channel_scale(at_open, 0, 0.125, C3D_SCALE_RESCALE, NULL), C3D_OK);
    CHECK_EQ_INT(c3d_set_analog_raw(at_open, 5, 1, &two, 1, &r), C3D_OK);
    CHECK_EQ_INT(edit(early), C3D_OK);
    CHECK_EQ_INT(edit(late), C3D_OK);
    CHECK_EQ_INT(edit(at_open), C3D_OK);
    char why[256] = "";
    CHECK_MSG(pu_same_handles(early, late, why, sizeof why), "edited handles differ: %s", why);
    CHECK_MSG(pu_same_handles(at_open, late, why, sizeof why), "derived at open, edited: %s", why);
    c3d_close(at_open);
    c3d_info in;
    c3d_file_info(late, &in);
    const float *res = c3d_residuals(late), *raw = c3d_analog_raw(late);
    const uint8_t *cam = c3d_cameras(late);
    const double *ph = c3d_analog_physical(late);
    REQUIRE(res && cam && raw && ph);
    /* point 7 is index 6 after removing point 3; frame 10 */
    CHECK_EQ_DBL(res[10 * in.points + 1], 1.234f);
    CHECK_EQ_UINT(cam[10 * in.points + 1], 0x15);
    CHECK_EQ_DBL(res[11 * in.points + 6], 300.0f);
    CHECK_EQ_DBL(res[11 * in.points + 1], -1.0f); /* NaN given: invalid */
    size_t a = in.analog_channels, bad = 0;
    double off[64], sc[64];
    REQUIRE(a <= 64);
    for (size_t c = 0; c < a; c++) {
        c3d_channel_scaling as;
        REQUIRE(c3d_analog_scaling(late, c, &as) == C3D_OK);
        off[c] = as.offset;
        sc[c] = as.scale;
    }
    for (uint64_t s = 0; s < c3d_analog_samples(late); s++)
        for (size_t c = 0; c < a; c++)
            if (ph[s * a + c] != (((double)raw[s * a + c] - off[c]) * sc[c]) * in.gen_scale) bad++;
    CHECK_MSG(bad == 0, "%zu physical values do not follow raw and factors", bad);
    c3d_close(early);
    c3d_close(late);
    free(pf.bytes);
}

/* Issue 14's rule: a valid point whose stored coordinates are NaN or
 * infinite reads residual -1 and cameras 0, from the getters and from a
 * stream alike; its stored words come back in a lossless save. */
static void test_nonfinite_points_invalid(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_group(g, 1, "POINT", "points");
    c3dgen_param_int(g, "POINT", "USED", 4);
    c3dgen_param_float(g, "POINT", "SCALE", -0.1);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 2);
    c3dgen_set_data(g, 2, 4, 0, 0);
    double w = (double)((5 << 8) | 20); /* cameras 5, residual 20 units */
    for (uint32_t f = 0; f < 2; f++) {
        c3dgen_point(g, f, 0, 1, 2, 3, w);
        c3dgen_point(g, f, 1, INFINITY, 2, 3, w);
        c3dgen_point(g, f, 2, 1, NAN, 3, w);
        c3dgen_point(g, f, 3, 1, 2, -INFINITY, w);
    }
    pu_file pf;
    memset(&pf, 0, sizeof pf);
    snprintf(pf.name, sizeof pf.name, "non-finite points");
    pf.bytes = c3dgen_build(g, &pf.size);
    c3dgen_free(g);
    REQUIRE(pf.bytes != NULL);
    c3d_file *f = NULL;
    REQUIRE(c3d_open_memory(&f, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    const float *res = c3d_residuals(f), *w4 = c3d_point_word4(f);
    const uint8_t *cam = c3d_cameras(f);
    REQUIRE(res && cam && w4);
    for (int k = 0; k < 8; k++) {
        int finite = k % 4 == 0;
        CHECK_MSG(res[k] == (finite ? 2.0f : -1.0f), "entry %d: residual %g", k, (double)res[k]);
        CHECK_MSG(cam[k] == (finite ? 5 : 0), "entry %d: cameras %u", k, cam[k]);
        CHECK_EQ_DBL(w4[k], w); /* the stored word */
    }
    decoded d = {0};
    REQUIRE(stream_values(&pf, &d) == 0);
    CHECK(pu_same(res, d.res, 8 * sizeof *res) && pu_same(cam, d.cam, 8));
    void *out = NULL;
    size_t n = 0;
    CHECK_EQ_INT(c3d_save_memory(f, NULL, &out, &n, NULL), C3D_OK);
    CHECK(n == pf.size && out && memcmp(out, pf.bytes, n) == 0);
    c3d_free(out);
    free_decoded(&d);
    c3d_close(f);
    free(pf.bytes);
}

/* Derived arrays asked for at open (c3d_open_options.derived) are made by
 * the decoding pass: equal to the decoder's and to those a lazy handle
 * makes, on one thread and on three, in every encoding; the getters and
 * c3d_prepare then allocate nothing; only the arrays asked for are made. */
static void test_derived_at_open(test_ctx *t)
{
    static const int procs[] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    for (int i = 0; i < 3; i++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            unsigned quirks = PU_QUIRK_INVALID_COORDS | PU_QUIRK_WORD4 | PU_QUIRK_NAN;
            /* 12000 frames of 40 points and 40 x 4 samples: 8 MB or more,
             * enough for three threads */
            pu_file pf = make_file(procs[i], storage, 12000, quirks, 31u + (unsigned)i);
            REQUIRE(pf.bytes != NULL);
            decoded d = {0};
            REQUIRE(stream_values(&pf, &d) == 0);
            for (unsigned threads = 1; threads <= 3; threads += 2) {
                pu_counting c = {0};
                c3d_file *f = NULL;
                REQUIRE(open_derived(&pf, &c, C3D_DERIVED_ALL, threads, &f) == C3D_OK);
                size_t calls = atomic_load(&c.calls);
                CHECK_MSG(same_as_decoder(f, &d), "%s, %u threads: derived at open differ", pf.name,
                          threads);
                CHECK_EQ_INT(c3d_prepare(f, C3D_DERIVED_ALL, NULL), C3D_OK);
                CHECK_MSG(atomic_load(&c.calls) == calls, "%s: getters allocated after the open",
                          pf.name);
                c3d_file *lazy = NULL;
                REQUIRE(c3d_open_memory(&lazy, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
                char why[256] = "";
                CHECK_MSG(pu_same_handles(f, lazy, why, sizeof why), "%s: %s", pf.name, why);
                c3d_close(lazy);
                c3d_close(f);
            }
            /* physical only: the point arrays stay lazy */
            pu_counting c = {0};
            c3d_file *f = NULL;
            REQUIRE(open_derived(&pf, &c, C3D_DERIVED_ANALOG_PHYSICAL, 1, &f) == C3D_OK);
            size_t calls = atomic_load(&c.calls);
            CHECK(c3d_analog_physical(f) != NULL && atomic_load(&c.calls) == calls);
            if (storage == C3DGEN_INT) /* (float files: made at open for PU_QUIRK_WORD4) */
                CHECK_MSG(c3d_residuals(f) != NULL && atomic_load(&c.calls) > calls,
                          "%s: residuals made at open without being asked for", pf.name);
            CHECK(same_as_decoder(f, &d));
            c3d_close(f);
            free_decoded(&d);
            free(pf.bytes);
        }
}

/* An open that cannot allocate a derived array it was asked for fails with
 * C3D_ERR_NOMEM and leaves nothing allocated. */
static void test_derived_at_open_nomem(test_ctx *t)
{
    pu_file pf = make_file(C3DGEN_INTEL, C3DGEN_INT, 3000, 0, 13);
    REQUIRE(pf.bytes != NULL);
    c3d_file *probe = NULL;
    REQUIRE(c3d_open_memory(&probe, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    size_t samples = (size_t)c3d_analog_samples(probe) * 40;
    c3d_close(probe);
    pu_counting c = {0};
    /* the physical doubles are the one block this large */
    atomic_store(&c.fail_from, samples * sizeof(double));
    c3d_file *f = (c3d_file *)&c;
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    c3d_allocator al = pu_counting_allocator(&c);
    o.allocator = &al;
    o.derived = C3D_DERIVED_ANALOG_PHYSICAL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_open_memory(&f, pf.bytes, pf.size, &o, &err), C3D_ERR_NOMEM);
    CHECK(f == NULL && err.code == C3D_ERR_NOMEM);
    CHECK_EQ_UINT(atomic_load(&c.live), 0);
    o.derived = 0; /* the same limit without asking: the open succeeds */
    CHECK_EQ_INT(c3d_open_memory(&f, pf.bytes, pf.size, &o, &err), C3D_OK);
    CHECK(f != NULL && c3d_analog_physical(f) == NULL);
    c3d_close(f);
    free(pf.bytes);
}

/* c3d_open_options of the 1.0 size (before derived) are still read, and
 * their derived member, which 1.0 did not have, is not; a size no version
 * had is refused. */
static void test_open_options_sizes(test_ctx *t)
{
    pu_file pf = make_file(C3DGEN_INTEL, C3DGEN_FLOAT, 200, 0, 17);
    REQUIRE(pf.bytes != NULL);
    pu_counting c = {0};
    c3d_allocator al = pu_counting_allocator(&c);
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.allocator = &al;
    o.size = offsetof(c3d_open_options, derived);
    o.derived = C3D_DERIVED_ALL; /* past the 1.0 struct's end: not read */
    c3d_file *f = NULL;
    REQUIRE(c3d_open_memory(&f, pf.bytes, pf.size, &o, NULL) == C3D_OK);
    size_t calls = atomic_load(&c.calls);
    CHECK(c3d_analog_physical(f) != NULL && atomic_load(&c.calls) == calls + 1);
    c3d_close(f);
    c3d_stream *s = NULL;
    CHECK_EQ_INT(c3d_stream_open_memory(&s, pf.bytes, pf.size, &o, NULL), C3D_OK);
    c3d_stream_close(s);
    /* a block of exactly the 1.0 size: a read past it is ASan's to see */
    c3d_open_options *old = malloc(offsetof(c3d_open_options, derived));
    REQUIRE(old != NULL);
    memcpy(old, &o, offsetof(c3d_open_options, derived));
    CHECK_EQ_INT(c3d_open_memory(&f, pf.bytes, pf.size, old, NULL), C3D_OK);
    c3d_close(f);
    CHECK_EQ_INT(c3d_stream_open_memory(&s, pf.bytes, pf.size, old, NULL), C3D_OK);
    c3d_stream_close(s);
    free(old);
    c3d_error err;
    memset(&err, 0, sizeof err);
    o.size = sizeof o + 8;
    CHECK_EQ_INT(c3d_open_memory(&f, pf.bytes, pf.size, &o, &err), C3D_ERR_INVALID_ARG);
    CHECK(f == NULL && err.code == C3D_ERR_INVALID_ARG);
    o.size = offsetof(c3d_open_options, threads);
    CHECK_EQ_INT(c3d_stream_open_memory(&s, pf.bytes, pf.size, &o, NULL), C3D_ERR_INVALID_ARG);
    CHECK(s == NULL);
    free(pf.bytes);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_open_holds_stored_values);
    TEST_RUN(&t, test_concurrent_first_calls);
    TEST_RUN(&t, test_nomem_on_lazy_getter);
    TEST_RUN(&t, test_edits_after_lazy);
    TEST_RUN(&t, test_nonfinite_points_invalid);
    TEST_RUN(&t, test_derived_at_open);
    TEST_RUN(&t, test_derived_at_open_nomem);
    TEST_RUN(&t, test_open_options_sizes);
    return test_finish(&t);
}
