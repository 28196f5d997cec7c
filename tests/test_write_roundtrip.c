/*
 * Writer, lossless round trip: a file opened and saved with no edit (and no
 * change of encoding) gives back the original bytes exactly — through
 * c3d_save_memory, c3d_save_io and c3d_save_path — for every sample file,
 * damaged ones included, and for deliberately odd files built with c3dgen.
 */
#include "test_write_common.h"

#include <stdlib.h>
#include <unistd.h>

typedef struct collect {
    uint8_t *p;
    size_t n, cap;
    size_t calls;
} collect;

/* A sequential writer taking at most 1000 bytes per call. */
static int64_t collect_write(void *ctx, const void *buf, size_t n)
{
    collect *c = ctx;
    c->calls++;
    if (n > 1000) n = 1000;
    if (c->n + n > c->cap) {
        size_t cap = c->cap ? c->cap : 4096;
        while (cap < c->n + n) cap *= 2;
        uint8_t *p = realloc(c->p, cap);
        if (p == NULL) return -1;
        c->p = p;
        c->cap = cap;
    }
    memcpy(c->p + c->n, buf, n);
    c->n += n;
    return (int64_t)n;
}

static size_t first_diff(const uint8_t *a, size_t na, const uint8_t *b, size_t nb)
{
    size_t n = na < nb ? na : nb;
    for (size_t i = 0; i < n; i++)
        if (a[i] != b[i]) return i;
    return n;
}

#define CHECK_SAME_BYTES(a, na, b, nb, ...)                                                        \
    do {                                                                                           \
        int same_ = (na) == (nb) && memcmp((a), (b), (na)) == 0;                                   \
        if (!CHECK_MSG(same_, __VA_ARGS__))                                                        \
            fprintf(stderr, "    sizes %zu vs %zu, first difference at byte %zu\n", (size_t)(na),  \
                    (size_t)(nb), first_diff((a), (na), (b), (nb)));                               \
    } while (0)

/* c3d_save_path with the system's calls but no disk flush (the round trip
 * of 61 files need not wait for the disk; test_write_fs covers fsync). */
static int no_fsync(void *ctx, int fd)
{
    (void)ctx;
    (void)fd;
    return 0;
}

/* Every door of the writer reproduces `bytes` from a handle opened on them.
 * Returns 1 when all did.  quick: skip the disk flush of c3d_save_path. */
static int roundtrip_bytes(test_ctx *t, const uint8_t *bytes, size_t size, const char *name,
                           const char *dir, int quick)
{
    int before = t->failures;
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, bytes, size, NULL, &err);
    if (!CHECK_MSG(st == C3D_OK, "%s: open failed: %s (%s)", name, c3d_strerror(st),
                   err.message ? err.message : ""))
        return 0;

    void *out = NULL;
    size_t n = 0;
    st = c3d_save_memory(f, NULL, &out, &n, &err);
    CHECK_MSG(st == C3D_OK, "%s: save_memory: %s", name, c3d_strerror(st));
    if (st == C3D_OK) {
        CHECK_SAME_BYTES(bytes, size, (const uint8_t *)out, n,
                         "%s: save_memory(NULL options) differs from the original", name);
        c3d_free(out);
    }

    /* options naming the file's own encoding are still "no change" */
    c3d_info info;
    c3d_file_info(f, &info);
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.processor = info.processor;
    so.storage = info.storage;
    st = c3d_save_memory(f, &so, &out, &n, &err);
    CHECK_MSG(st == C3D_OK, "%s: save_memory(own encoding): %s", name, c3d_strerror(st));
    if (st == C3D_OK) {
        CHECK_SAME_BYTES(bytes, size, (const uint8_t *)out, n,
                         "%s: save_memory(own processor and storage) differs", name);
        c3d_free(out);
    }

    collect c = {NULL, 0, 0, 0};
    c3d_writer w = {collect_write, &c};
    st = c3d_save_io(f, &w, NULL, &err);
    CHECK_MSG(st == C3D_OK, "%s: save_io: %s", name, c3d_strerror(st));
    if (st == C3D_OK) {
        CHECK_SAME_BYTES(bytes, size, c.p, c.n, "%s: save_io differs from the original", name);
        CHECK_MSG(size <= 1000 || c.calls > 1, "%s: save_io did not continue after a short write",
                  name);
    }
    free(c.p);

    if (dir != NULL) {
        char path[4096];
        snprintf(path, sizeof path, "%s/roundtrip.c3d", dir);
        c3d_fs_ops fs;
        memset(&fs, 0, sizeof fs);
        fs.fsync = no_fsync;
        c3d_save_options po = C3D_SAVE_OPTIONS_INIT;
        st = c3d__save_path_fs(f, path, quick ? &po : NULL, quick ? &fs : NULL, &err);
        CHECK_MSG(st == C3D_OK, "%s: save_path: %s (%s)", name, c3d_strerror(st),
                  err.message ? err.message : "");
        size_t rn = 0;
        uint8_t *back = st == C3D_OK ? wt_read_file(path, &rn) : NULL;
        if (st == C3D_OK && CHECK_MSG(back != NULL, "%s: saved file unreadable", name))
            CHECK_SAME_BYTES(bytes, size, back, rn, "%s: save_path file differs", name);
        free(back);
        unlink(path);
        char listing[1024];
        size_t left = wt_list_dir(dir, listing, sizeof listing);
        CHECK_MSG(left == 0, "%s: folder not empty after the save: %s", name, listing);
    }
    c3d_close(f);
    return t->failures == before;
}

/* The damaged and odd samples: each must open and come back byte for byte. */
static const char *const damaged[] = {
    "sample_13/Dance.c3d",     /* DATA_START 0, 0-length strings, float OFFSET */
    "sample_13/golfswing.c3d", /* same */
    "sample_13/Dance1.c3d",    /* partly corrected */
    "sample_13/golfswing1.c3d",
    "sample_15/FP1.C3D", /* no FORCE_PLATFORM group */
    "sample_15/FP2.C3D",
    "sample_16/giant.c3d",                 /* all points invalid, duplicate labels */
    "sample_18/bad_parameter_section.c3d", /* corrupt parameter section */
    "sample_20/phasespace_sample.c3d",     /* no parameters at all */
    "sample_21/sample21.c3d",              /* rates that contradict the data */
    "sample_24/MotionMonitorC3D.c3d",      /* blank labels */
    "sample_28/dynamic.C3D",               /* POINT:RATE, DATA_START missing */
    "sample_28/standing.C3D",
    "sample_06/MACsample.c3d",  /* odd group and parameter names */
    "sample_08/TESTBPI.c3d",    /* parameters at block 11 */
    "sample_08/TESTCPI.c3d",    /* private blocks after the parameters */
    "sample_08/TESTDPI.c3d",    /* both */
    "sample_33/bigparlove.c3d", /* DATA_START 188, duplicated group */
};
#define NDAMAGED (sizeof damaged / sizeof damaged[0])

/* The samples folder as laid out for the project (see each README.txt). */
#define EXPECTED_SAMPLES 61

static void test_roundtrip_every_sample(test_ctx *t)
{
    if (!wt_have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    char **list = NULL;
    size_t n = wt_list_samples(&list);
    CHECK_MSG(n == EXPECTED_SAMPLES, "found %zu sample files, expected %d", n, EXPECTED_SAMPLES);
    char *dir = wt_make_temp_dir();
    REQUIRE(dir != NULL);
    int ok_damaged[NDAMAGED] = {0};
    size_t exact = 0;
    for (size_t i = 0; i < n; i++) {
        char path[4096];
        wt_sample_path(path, sizeof path, list[i]);
        size_t size = 0;
        uint8_t *bytes = wt_read_file(path, &size);
        if (!CHECK_MSG(bytes != NULL, "cannot read %s", path)) continue;
        int ok = roundtrip_bytes(t, bytes, size, list[i], dir, i >= 3);
        free(bytes);

        /* the path door of the reader too */
        c3d_file *f = NULL;
        if (CHECK_MSG(c3d_open_path(&f, path, NULL, NULL) == C3D_OK, "%s: open_path", list[i])) {
            void *out = NULL;
            size_t on = 0;
            uint8_t *again = wt_read_file(path, &size);
            if (CHECK(c3d_save_memory(f, NULL, &out, &on, NULL) == C3D_OK) && again) {
                if (!CHECK_MSG(on == size && memcmp(out, again, size) == 0,
                               "%s: opened from its path, saved bytes differ", list[i]))
                    ok = 0;
                c3d_free(out);
            }
            free(again);
            c3d_close(f);
        }
        if (ok) exact++;
        for (size_t k = 0; k < NDAMAGED; k++)
            if (!strcmp(list[i], damaged[k])) ok_damaged[k] = ok;
    }
    for (size_t k = 0; k < NDAMAGED; k++)
        CHECK_MSG(ok_damaged[k], "damaged sample %s not reproduced exactly (or not found)",
                  damaged[k]);
    CHECK_MSG(exact == n, "%zu of %zu samples reproduced exactly", exact, n);
    printf("    %zu of %zu sample files reproduced byte for byte\n", exact, n);
    wt_remove_dir(dir);
    free(dir);
    wt_free_list(list, n);
}

/* ---- odd files built with c3dgen: always run -------------------------------- */

static void check_gen(test_ctx *t, c3dgen *g, const char *name, void (*patch)(uint8_t *, size_t *))
{
    size_t size = 0;
    uint8_t *b = c3dgen_build(g, &size);
    if (patch) patch(b, &size);
    roundtrip_bytes(t, b, size, name, NULL, 1);
    free(b);
}

static void patch_reserved(uint8_t *b, size_t *n)
{
    (void)n;
    for (int i = 24; i < 294; i++) b[i] = (uint8_t)(i * 7 + 1); /* reserved words 13-147 */
    b[302] = 0xAB;                                              /* word 152 */
    b[394] = 0xCD;                                              /* word 198 */
    for (int i = 468; i < 512; i++) b[i] = (uint8_t)(255 - i);  /* words 235-256 */
}

static void patch_header_copies(uint8_t *b, size_t *n)
{
    (void)n;
    /* header POINT:SCALE, rate, last frame disagree with the parameters */
    c3dgen_put_header_f32(b, 7, 0.3, C3DGEN_INTEL);
    c3dgen_put_header_f32(b, 11, 61.0, C3DGEN_INTEL);
    c3dgen_put_header_u16(b, 5, 999, C3DGEN_INTEL);
    c3dgen_put_header_u16(b, 6, 10, C3DGEN_INTEL);
}

static void patch_tail(uint8_t *b, size_t *n)
{
    /* junk in the padding after the last frame */
    b[*n - 1] = 0xEE;
    b[*n - 7] = 0x11;
}

static void patch_truncate(uint8_t *b, size_t *n)
{
    (void)b;
    *n -= 300; /* a partial last frame, size no longer a multiple of 512 */
}

static void test_roundtrip_odd_generated_files(test_ctx *t)
{
    static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    char name[128];
    /* the plain file, all six encodings */
    for (int p = 0; p < 3; p++)
        for (int s = 1; s <= 2; s++) {
            c3dgen *g = wg_new(procs[p], s);
            snprintf(name, sizeof name, "wg proc %d storage %d", procs[p], s);
            check_gen(t, g, name, NULL);
            c3dgen_free(g);
        }
    c3dgen *g = wg_new(C3DGEN_INTEL, C3DGEN_INT);
    check_gen(t, g, "reserved header words", patch_reserved);
    check_gen(t, g, "header copies disagreeing", patch_header_copies);
    check_gen(t, g, "junk after the data", patch_tail);
    check_gen(t, g, "truncated last frame", patch_truncate);
    {
        /* declares one more parameter block than the records need, with
         * junk at its end */
        size_t size = 0;
        uint8_t *b = c3dgen_build(g, &size);
        free(b);
        int need = (int)c3dgen_get_layout(g)->param_blocks;
        g->param_blocks = need + 1;
        g->data_start = 2 + need + 1;
        b = c3dgen_build(g, &size);
        b[512 + 512 * (size_t)(need + 1) - 1] = 0x77;
        roundtrip_bytes(t, b, size, "junk in a declared parameter block", NULL, 1);
        free(b);
        g->param_blocks = 0;
        g->data_start = 0;
    }
    g->gap_blocks = 2; /* private blocks between parameters and data */
    check_gen(t, g, "gap blocks", NULL);
    g->gap_blocks = 0;
    g->param_block = 4; /* parameters after two unused blocks */
    check_gen(t, g, "parameters at block 4", NULL);
    g->param_block = 2;
    g->param_hdr[0] = 0;
    g->param_hdr[1] = 0; /* TESTAPI style */
    check_gen(t, g, "parameter header bytes 0-1 zero", NULL);
    g->param_hdr[0] = 1;
    g->param_hdr[1] = 0x50;
    g->event_label_key = 0;
    g->label_range_key = 1000; /* junk seen in samples */
    check_gen(t, g, "odd words 148/150", NULL);
    /* invalid points with non-zero stored coordinates, odd fourth words */
    c3dgen_point(g, 3, 2, 123, -456, 789, -1);
    c3dgen_point(g, 4, 2, 1, 2, 3, -32768);
    c3dgen_point(g, 5, 1, 10, 20, 30, 0x7FFF);
    check_gen(t, g, "odd stored point words (int)", NULL);
    c3dgen_free(g);

    g = wg_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_point(g, 3, 2, 1.5, 2.5, 3.5, -1);    /* invalid with coordinates */
    c3dgen_point(g, 4, 2, 0, 0, 0, 65535.0);     /* reads as -1: invalid */
    c3dgen_point(g, 5, 1, 10, 20, 30, 15888.75); /* fractional fourth word */
    c3dgen_point(g, 6, 1, -0.0, 20, 30, -0.0);   /* negative zeros */
    check_gen(t, g, "odd stored point words (float)", NULL);
    c3dgen_free(g);

    g = wg_new(C3DGEN_DEC, C3DGEN_FLOAT);
    c3dgen_point(g, 3, 2, 7, 8, 9, -1);
    check_gen(t, g, "DEC float invalid point with coordinates", NULL);
    {
        size_t size = 0;
        uint8_t *b = c3dgen_build(g, &size);
        /* a DEC "dirty zero" (exponent 0, mantissa bits set) in point 0 x */
        const c3dgen_layout *L = c3dgen_get_layout(g);
        uint8_t *x = b + L->data_offset;
        x[0] = 0x12;
        x[1] = 0x00;
        x[2] = 0x34;
        x[3] = 0x56;
        roundtrip_bytes(t, b, size, "DEC dirty zero", NULL, 1);
        free(b);
    }
    c3dgen_free(g);
}

/* Two groups with one id (seen in a fuzzed file): the reader gives the id's
 * parameters to the first, ANALOG; the POINT parameters a rebuild adds
 * must not be read back as ANALOG's (they were: 29 points came back as 29
 * channels). */
static void test_shared_group_id(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_group(g, 1, "ANALOG", "");
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0); /* no ANALOG:USED */
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_set_data(g, 4, 3, 0, 1);
    for (uint32_t fr = 0; fr < 4; fr++)
        for (uint32_t p = 0; p < 3; p++)
            c3dgen_point(g, fr, p, fr + 0.5, p * 2.0 + 1, -1.0 - fr, 0);
    size_t size = 0;
    uint8_t *b = c3dgen_build(g, &size);
    c3d_file *f = NULL;
    c3d_error err;
    REQUIRE(c3d_open_memory(&f, b, size, NULL, &err) == C3D_OK);
    int said = 0;
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        c3d_diagnostic_at(f, i, &d);
        said |= d.code == C3D_DIAG_DUPLICATE &&
                strstr(d.message, "has the id 1 of group ANALOG") != NULL;
    }
    CHECK_MSG(said, "no diagnostic for POINT sharing ANALOG's id");
    static const c3d_processor to[2] = {C3D_PROC_MIPS, C3D_PROC_DEC};
    for (int k = 0; k < 2; k++) {
        c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
        so.processor = to[k];
        void *out = NULL;
        size_t n = 0;
        REQUIRE(c3d_save_memory(f, &so, &out, &n, &err) == C3D_OK);
        c3d_file *back = NULL;
        REQUIRE(c3d_open_memory(&back, out, n, NULL, &err) == C3D_OK);
        c3d_info a, z;
        c3d_file_info(f, &a);
        c3d_file_info(back, &z);
        CHECK_EQ_INT(z.points, a.points);
        CHECK_EQ_INT(z.analog_channels, 0);
        CHECK_EQ_INT(z.frames, a.frames);
        CHECK(memcmp(c3d_points(back), c3d_points(f), 4 * 3 * 3 * sizeof(float)) == 0);
        c3d_close(back);
        c3d_free(out);
    }
    c3d_close(f);
    free(b);
    c3dgen_free(g);
}

/* An integer file whose POINT:SCALE (3.4e36) makes the scaled coordinates
 * overflow the float (found by fuzz_roundtrip): the unchanged save is still
 * the bytes read; another byte order cannot hold the infinite values and
 * says so. */
static c3dgen *huge_scale_file(void)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    g->point_scale = 3.4e36;
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 2);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 3);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", 0);
    c3dgen_set_data(g, 3, 2, 0, 1);
    for (uint32_t fr = 0; fr < 3; fr++) {
        c3dgen_point(g, fr, 0, 32767, -32768, 1, 0); /* 1.1e41: infinite as float */
        c3dgen_point(g, fr, 1, 0, 1, 0, 0);          /* 3.4e36: finite */
    }
    return g;
}

static void test_overflowing_scale(test_ctx *t)
{
    c3dgen *g = huge_scale_file();
    size_t size = 0;
    uint8_t *b = c3dgen_build(g, &size);
    roundtrip_bytes(t, b, size, "POINT:SCALE 3.4e36, integer", NULL, 1);
    c3d_file *f = NULL;
    c3d_error err;
    REQUIRE(c3d_open_memory(&f, b, size, NULL, &err) == C3D_OK);
    /* point 0 has no finite position: it reads invalid, its words stay */
    CHECK(isnan(c3d_points(f)[0]) && isnan(c3d_points(f)[1]) && isnan(c3d_points(f)[2]));
    CHECK(c3d_residuals(f)[0] == -1.0f && c3d_cameras(f)[0] == 0);
    CHECK(c3d_point_word4(f)[0] == 0.0f);
    CHECK(c3d_residuals(f)[1] == 0.0f && isfinite(c3d_points(f)[4]));
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    so.processor = C3D_PROC_MIPS;
    void *out = NULL;
    size_t n = 0;
    /* another encoding: the point is written invalid, the finite one kept */
    CHECK_EQ_INT(c3d_save_memory(f, &so, &out, &n, &err), C3D_OK);
    c3d_file *back = NULL;
    REQUIRE(c3d_open_memory(&back, out, n, NULL, &err) == C3D_OK);
    for (uint32_t fr = 0; fr < 3; fr++) {
        CHECK(c3d_residuals(back)[2 * fr] == -1.0f && c3d_point_word4(back)[2 * fr] == -1.0f);
        CHECK(c3d_points(back)[6 * fr + 4] == c3d_points(f)[6 * fr + 4]);
    }
    c3d_close(back);
    c3d_free(out);
    c3d_close(f);
    free(b);
    c3dgen_free(g);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_roundtrip_odd_generated_files);
    TEST_RUN(&t, test_shared_group_id);
    TEST_RUN(&t, test_overflowing_scale);
    TEST_RUN(&t, test_roundtrip_every_sample);
    return test_finish(&t);
}
