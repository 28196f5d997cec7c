/*
 * Memory bounded by the input: files built with c3dgen that declare huge
 * counts (65535 points, channels and samples per frame, 4e9 frames through
 * POINT:LONG_FRAMES, 65535 events or plates, a parameter declaring more
 * bytes than the file has) in a few blocks must open (or fail cleanly) with
 * a peak allocation of at most BOUND_FACTOR x the file size + BOUND_SLACK,
 * measured through the caller's allocator, with a number of allocations
 * linear in the file size and the declared counts (work, not seconds: no
 * check here depends on the machine's speed; the alarm of hostile.h only
 * ends a hang).
 * A capped allocator (refuses past N live bytes) gives C3D_ERR_NOMEM
 * cleanly for every cap below what the open needs.
 */
#include "example.h"
#include "hostile.h"

#include <math.h>

/* Decoded arrays take up to 6 bytes per stored byte (an int16 analog
 * sample becomes a float and a double); on top a constant: the data
 * section is decoded through one 1 MiB buffer, and parameters and
 * diagnostics take a little.  Known limit: the model keeps a label,
 * description, unit, OFFSET and SCALE for every declared point and channel
 * (labels generated when the file has none), whatever the file length:
 * for 65535 points and 65535 channels that is about 6 MiB, a constant
 * (the counts are 16-bit) but not one the file length bounds.  Generating
 * missing labels on demand would remove it. */
#define BOUND_FACTOR 8u
#define BOUND_SLACK  (8u * 1024u * 1024u)
/* Allocations: a few per declared point and channel (label, description,
 * unit; at most 65535 of each kind) and per stored byte, never a product of
 * two counts. */
#define CALLS_PER_DECLARED 4u
#define CALLS_PER_BYTE     1u
#define CALLS_SLACK        1000u
#define CALLS_BOUND(size)  (CALLS_PER_DECLARED * 2u * 65535u + CALLS_PER_BYTE * (size) + CALLS_SLACK)

static void base(c3dgen *g, long points, long channels, long spf, double frames)
{
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", points);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", g->point_rate);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", frames > 65535 ? 65535 : (long)frames);
    if (frames > 65535) c3dgen_param_float(g, "POINT", "LONG_FRAMES", frames);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", channels);
    c3dgen_param_float(g, "ANALOG", "RATE", g->point_rate * (double)spf);
}

/* A file with `blocks` blocks of data section (zero bytes: valid points at
 * the origin, zero samples) after the parameters. */
static uint8_t *build_with_data(c3dgen *g, size_t blocks, size_t *size)
{
    size_t n;
    uint8_t *b = c3dgen_build(g, &n);
    uint8_t *big = calloc(n + blocks * 512, 1);
    if (big != NULL) memcpy(big, b, n);
    free(b);
    *size = n + blocks * 512;
    return big;
}

typedef struct crafted {
    const char *name;
    uint8_t *bytes;
    size_t size;
} crafted;

static size_t make_files(crafted *c)
{
    size_t n = 0;
    c3dgen *g;

    g = c3dgen_new(C3DGEN_MIPS, C3DGEN_FLOAT);
    base(g, 2, 1, 65535, 4e9);
    c[n].name = "ANALOG:USED 1 x 65535 samples per frame, FRAMES 4e9";
    c[n].bytes = build_with_data(g, 8, &c[n].size);
    c3dgen_free(g), n++;

    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    base(g, 1, 0, 1, 4e9);
    c[n].name = "1 point, FRAMES 4e9, 100 data blocks";
    c[n].bytes = build_with_data(g, 100, &c[n].size);
    c3dgen_free(g), n++;

    g = c3dgen_new(C3DGEN_DEC, C3DGEN_INT);
    base(g, 0, 1, 1, 4e9);
    c[n].name = "1 channel at 1 sample per frame, FRAMES 4e9, 100 data blocks";
    c[n].bytes = build_with_data(g, 100, &c[n].size);
    c3dgen_free(g), n++;

    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    base(g, 1, 0, 1, 1);
    c3dgen_group(g, 3, "EVENT", "");
    c3dgen_param_int(g, "EVENT", "USED", 65535);
    c3dgen_group(g, 4, "FORCE_PLATFORM", "");
    c3dgen_param_int(g, "FORCE_PLATFORM", "USED", 65535);
    c[n].name = "EVENT:USED 65535, FORCE_PLATFORM:USED 65535, no arrays";
    c[n].bytes = build_with_data(g, 1, &c[n].size);
    c3dgen_free(g), n++;

    /* a parameter whose dims declare 255 x 255 x 255 floats: the record
     * runs past the section and the file */
    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    base(g, 1, 0, 1, 1);
    c3dgen_group(g, 3, "BIG", "");
    int dims[3] = {1, 1, 1};
    double one = 1;
    int r = c3dgen_param_raw(g, 3, "CUBE", C3DGEN_FLOAT32, 3, dims, &one, NULL, NULL);
    size_t size;
    uint8_t *b = c3dgen_build(g, &size);
    size_t at =
        (size_t)c3dgen_record_offset(g, r) + 2 + 4 + 2 + 2; /* nlen id "CUBE" next type ndims */
    b[at] = b[at + 1] = b[at + 2] = 255;
    c[n].name = "a parameter declaring 66 MB of values";
    c[n].bytes = b;
    c[n].size = size;
    c3dgen_free(g), n++;

    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    base(g, 65535, 0, 1, 4e9);
    c[n].name = "POINT:USED 65535, FRAMES 4e9, 8 data blocks";
    c[n].bytes = build_with_data(g, 8, &c[n].size);
    c3dgen_free(g), n++;

    /* no POINT or ANALOG group: the header's counts are used */
    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 5, "OTHER", "");
    c3dgen_param_int(g, "OTHER", "X", 1);
    b = c3dgen_build(g, &size);
    c3dgen_put_header_u16(b, 2, 65535, C3DGEN_INTEL); /* points */
    c3dgen_put_header_u16(b, 3, 65535, C3DGEN_INTEL); /* analog words per frame */
    c3dgen_put_header_u16(b, 10, 1, C3DGEN_INTEL);    /* samples per frame */
    c3dgen_put_header_u16(b, 5, 65535, C3DGEN_INTEL); /* last frame */
    c[n].name = "parameters without POINT/ANALOG, header counts 65535";
    c[n].bytes = b;
    c[n].size = size;
    c3dgen_free(g), n++;

    /* counts beyond 16 bits, as float parameters: 662700032 channels made a
     * 7 KB fuzzed file allocate 5.3 GB (and 24 GB before it was killed) */
    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_float(g, "POINT", "USED", 7e8);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 3);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_float(g, "ANALOG", "USED", 662700032.0);
    c3dgen_param_float(g, "ANALOG", "RATE", 100.0);
    c3dgen_group(g, 3, "FORCE_PLATFORM", "");
    c3dgen_param_float(g, "FORCE_PLATFORM", "USED", 4e9);
    c[n].name = "POINT:USED 7e8, ANALOG:USED 6.6e8, FORCE_PLATFORM:USED 4e9 as floats";
    c[n].bytes = build_with_data(g, 2, &c[n].size);
    c3dgen_free(g), n++;

    /* the slowest to open (labels generated for every point and channel)
     * come last: the time bound ends the test at the first hang */
    /* every count at its largest with no labels (slowest to open) */
    g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    base(g, 65535, 65535, 65535, 4e9);
    c[n].name = "POINT:USED, ANALOG:USED, samples per frame 65535, FRAMES 4e9, no labels";
    c[n].bytes = build_with_data(g, 0, &c[n].size);
    c3dgen_free(g), n++;
    return n;
}

static void test_peak_bounded_by_input(test_ctx *t)
{
    crafted c[16];
    size_t n = make_files(c);
    for (size_t i = 0; i < n; i++) {
        hz_alloc a;
        memset(&a, 0, sizeof a);
        c3d_allocator al = hz_allocator(&a);
        c3d_open_options o = {sizeof(c3d_open_options), &al, 0};
        c3d_file *f = NULL;
        c3d_error err;
        memset(&err, 0, sizeof err);
        fz_set_context(c[i].name);
        printf("  %-72s %7zu bytes: ", c[i].name, c[i].size);
        fflush(stdout);
        double t0 = hz_now();
        hz_arm();
        c3d_status st = c3d_open_memory(&f, c[i].bytes, c[i].size, &o, &err);
        hz_disarm();
        double dt = hz_now() - t0;
        size_t bound = BOUND_FACTOR * c[i].size + BOUND_SLACK;
        printf("%s, peak %zu bytes (%.1f x size), %zu allocations, %.2f s\n",
               st == C3D_OK ? "opened" : c3d_strerror(st), a.peak_bytes,
               (double)a.peak_bytes / (double)c[i].size, a.calls, dt);
        CHECK_MSG(a.peak_bytes <= bound, "%s: peak allocation %zu > bound %zu", c[i].name,
                  a.peak_bytes, bound);
        CHECK_MSG(a.calls <= CALLS_BOUND(c[i].size), "%s: %zu allocations > bound %zu", c[i].name,
                  a.calls, (size_t)CALLS_BOUND(c[i].size));
        if (st == C3D_OK) {
            a.peak_bytes = a.live_bytes;
            fz_walk_all(f);
            CHECK_MSG(a.peak_bytes <= bound, "%s: reads (audit) peaked at %zu bytes", c[i].name,
                      a.peak_bytes);
        } else {
            fz_check_failed_open(st, f, &err);
        }
        c3d_close(f);
        CHECK_EQ_UINT(a.live, 0);
        free(c[i].bytes);
    }
    fz_set_context(NULL);
}

/* Cap the live bytes at 1 KiB, 2 KiB, ... until the open succeeds. */
static void cap_sweep(test_ctx *t, const char *name, const uint8_t *bytes, size_t size)
{
    size_t refusals = 0, cap;
    int opened = 0;
    for (cap = 1024; cap <= ((size_t)1 << 31) && !opened; cap *= 2) {
        hz_alloc a;
        memset(&a, 0, sizeof a);
        a.cap = cap;
        c3d_allocator al = hz_allocator(&a);
        c3d_open_options o = {sizeof(c3d_open_options), &al, 0};
        c3d_file *f = NULL;
        c3d_error err;
        memset(&err, 0, sizeof err);
        c3d_status st = c3d_open_memory(&f, bytes, size, &o, &err);
        if (st == C3D_OK) {
            opened = 1;
        } else {
            refusals++;
            CHECK_MSG(st == C3D_ERR_NOMEM && err.code == C3D_ERR_NOMEM && f == NULL,
                      "%s: cap %zu: %s", name, cap, c3d_strerror(st));
        }
        c3d_close(f);
        CHECK_MSG(a.live == 0 && a.bad_frees == 0, "%s: cap %zu: %zu blocks leaked", name, cap,
                  a.live);
    }
    CHECK_MSG(opened, "%s never opened", name);
    printf("  %-40s refused cleanly under caps up to %zu bytes\n", name, cap / 4);
}

static void test_capped_allocator(test_ctx *t)
{
    c3dgen *g = example_new(C3DGEN_MIPS, C3DGEN_FLOAT);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3dgen_free(g);
    cap_sweep(t, "example", bytes, size);
    free(bytes);
    static const char *const samples[] = {"sample_16/basketball.c3d", "sample_01/Eb015pi.c3d",
                                          "sample_25/analogfpscale04i.c3d"};
    for (size_t i = 0; i < sizeof samples / sizeof samples[0] && hz_have_samples(); i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", samples_dir(), samples[i]);
        if ((bytes = hz_read_file(path, &size)) != NULL) cap_sweep(t, samples[i], bytes, size);
        free(bytes);
    }
}

/* Float counts beyond 16 bits are refused with a diagnostic each (the
 * header's counts used, no plates), strict mode refuses the file. */
static void test_counts_beyond_16_bits(test_ctx *t)
{
    crafted c[16];
    size_t n = make_files(c), k = n;
    for (size_t i = 0; i < n; i++)
        if (strstr(c[i].name, "as floats")) k = i;
    REQUIRE(k < n);
    c3d_file *f = NULL;
    REQUIRE(c3d_open_memory(&f, c[k].bytes, c[k].size, NULL, NULL) == C3D_OK);
    c3d_info in;
    c3d_file_info(f, &in);
    CHECK(in.points <= 65535 && in.analog_channels <= 65535);
    CHECK_EQ_UINT(in.force_plates, 0);
    CHECK_EQ_UINT(c3d_plate_count(f), 0);
    int bad = 0;
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        c3d_diagnostic_at(f, i, &d);
        if (d.code == C3D_DIAG_BAD_VALUE && strstr(d.message, "more than a 16-bit count")) bad++;
    }
    CHECK_MSG(bad == 3, "%d diagnostics for the three counts", bad);
    c3d_close(f);
    c3d_open_options o = {sizeof(c3d_open_options), NULL, C3D_OPEN_STRICT, 0};
    f = NULL;
    CHECK(c3d_open_memory(&f, c[k].bytes, c[k].size, &o, NULL) != C3D_OK && f == NULL);
    for (size_t i = 0; i < n; i++) free(c[i].bytes);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_counts_beyond_16_bits);
    TEST_RUN(&t, test_capped_allocator);
    TEST_RUN(&t, test_peak_bounded_by_input);
    return test_finish(&t);
}
