/*
 * Reads through c3d_io: callbacks that return one byte at a time give
 * exactly what c3d_open_memory gives (same data, parameters, diagnostics,
 * events, and the same bytes saved back); a callback failing at call N
 * (read or seek), N = 1, 2, ... until the open succeeds, gives C3D_ERR_IO
 * every time — not TRUNCATED, not a crash, nothing leaked.  Misbehaving
 * callbacks (size fails, read returns more than asked) give C3D_ERR_IO.
 */
#include "example.h"
#include "hostile.h"

typedef struct input {
    char name[300];
    uint8_t *bytes;
    size_t size;
} input;

#define MAX_INPUTS 16

static size_t load_inputs(input *in)
{
    size_t n = 0;
    static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    for (int p = 0; p < 3; p++)
        for (int s = 0; s < 2; s++, n++) {
            c3dgen *g = example_new(procs[p], s ? C3DGEN_FLOAT : C3DGEN_INT);
            snprintf(in[n].name, sizeof in[n].name, "example proc %d %s", procs[p],
                     s ? "float" : "int");
            in[n].bytes = c3dgen_build(g, &in[n].size);
            c3dgen_free(g);
        }
    static const char *const samples[] = {
        "sample_16/basketball.c3d", "sample_10/TYPE-2.C3D", "sample_30/admarche2.c3d",
        "sample_18/bad_parameter_section.c3d", "sample_02/sgi_real.c3d"};
    for (size_t i = 0; i < sizeof samples / sizeof samples[0] && hz_have_samples() && !hz_quick();
         i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", samples_dir(), samples[i]);
        if ((in[n].bytes = hz_read_file(path, &in[n].size)) != NULL)
            snprintf(in[n++].name, sizeof in[0].name, "%s", samples[i]);
    }
    return n;
}

static void free_inputs(input *in, size_t n)
{
    for (size_t i = 0; i < n; i++) free(in[i].bytes);
}

/* Everything observable is the same. */
static void check_same(test_ctx *t, const c3d_file *a, const c3d_file *b, int saves,
                       const char *what)
{
    fz_same_data(a, b);
    CHECK_MSG(memcmp(c3d_file_header(a)->raw, c3d_file_header(b)->raw, 512) == 0, "%s: header",
              what);
    CHECK_MSG(c3d_record_count(a) == c3d_record_count(b), "%s: records", what);
    for (size_t i = 0; i < c3d_param_count(a) && i < c3d_param_count(b); i++) {
        const c3d_param *p = c3d_param_at(a, i), *q = c3d_param_at(b, i);
        CHECK_MSG(strcmp(c3d_param_name(p), c3d_param_name(q)) == 0 &&
                      c3d_param_data_size(p) == c3d_param_data_size(q) &&
                      memcmp(c3d_param_data(p), c3d_param_data(q), c3d_param_data_size(p)) == 0,
                  "%s: parameter %zu differs", what, i);
    }
    size_t nd = c3d_diagnostic_count(a);
    CHECK_MSG(nd == c3d_diagnostic_count(b), "%s: %zu vs %zu diagnostics", what, nd,
              c3d_diagnostic_count(b));
    for (size_t i = 0; i < nd && i < c3d_diagnostic_count(b); i++) {
        c3d_diagnostic x, y;
        c3d_diagnostic_at(a, i, &x);
        c3d_diagnostic_at(b, i, &y);
        CHECK_MSG(x.code == y.code && x.offset == y.offset && !strcmp(x.message, y.message),
                  "%s: diagnostic %zu: \"%s\" vs \"%s\"", what, i, x.message, y.message);
    }
    CHECK_MSG(c3d_event_count(a) == c3d_event_count(b), "%s: events", what);
    if (!saves) return; /* params-only handles do not save */
    void *sa = NULL, *sb = NULL;
    size_t na = 0, nb = 0;
    if (CHECK(c3d_save_memory(a, NULL, &sa, &na, NULL) == C3D_OK) &&
        CHECK(c3d_save_memory(b, NULL, &sb, &nb, NULL) == C3D_OK))
        CHECK_MSG(na == nb && memcmp(sa, sb, na) == 0, "%s: saved bytes differ", what);
    c3d_free(sa);
    c3d_free(sb);
}

static void test_short_reads(test_ctx *t)
{
    input in[MAX_INPUTS];
    size_t n = load_inputs(in);
    for (size_t i = 0; i < n; i++) {
        static const unsigned flags[2] = {0, C3D_OPEN_PARAMS_ONLY};
        for (int k = 0; k < 2; k++) {
            c3d_open_options o = {sizeof(c3d_open_options), NULL, flags[k]};
            c3d_file *a = NULL, *b = NULL;
            c3d_status sa = c3d_open_memory(&a, in[i].bytes, in[i].size, &o, NULL);
            fz_mem_io m;
            c3d_io io = fz_mem_io_init(&m, in[i].bytes, in[i].size, 1);
            hz_arm();
            c3d_status sb = c3d_open_io(&b, &io, &o, NULL);
            hz_disarm();
            char what[400];
            snprintf(what, sizeof what, "%.300s%s, 1-byte reads", in[i].name,
                     k ? " (params only)" : "");
            CHECK_MSG(sa == C3D_OK && sb == C3D_OK, "%s: memory %s, io %s", what, c3d_strerror(sa),
                      c3d_strerror(sb));
            if (sa == C3D_OK && sb == C3D_OK) check_same(t, a, b, k == 0, what);
            if (i == 0 && k == 0) printf("  %s: %lu callback calls\n", what, m.calls);
            c3d_close(a);
            c3d_close(b);
        }
    }
    free_inputs(in, n);
}

static void test_failing_calls(test_ctx *t)
{
    input in[MAX_INPUTS];
    size_t n = load_inputs(in);
    for (size_t i = 0; i < n; i++) {
        /* 1-byte reads on the examples (every call of a 1-byte reader is
         * too many for the big files, and for valgrind) */
        size_t chunk = hz_quick() ? 64 : in[i].size <= 4096 ? 1 : 4096;
        unsigned long nth, failures = 0;
        int done = 0;
        for (nth = 1; !done && nth < 1000000; nth++) {
            hz_alloc a;
            memset(&a, 0, sizeof a);
            c3d_allocator al = hz_allocator(&a);
            c3d_open_options o = {sizeof(c3d_open_options), &al, 0};
            fz_mem_io m;
            c3d_io io = fz_mem_io_init(&m, in[i].bytes, in[i].size, chunk);
            m.fail_at = nth;
            c3d_file *f = NULL;
            c3d_error err;
            memset(&err, 0, sizeof err);
            c3d_status st = c3d_open_io(&f, &io, &o, &err);
            if (!m.failed) {
                done = 1;
                CHECK_MSG(st == C3D_OK, "%s: open without failure: %s", in[i].name,
                          c3d_strerror(st));
            } else {
                failures++;
                CHECK_MSG(st == C3D_ERR_IO && f == NULL && err.code == C3D_ERR_IO &&
                              err.message != NULL,
                          "%s: callback call %lu failing gave %s (\"%s\")", in[i].name, nth,
                          c3d_strerror(st), err.message ? err.message : "");
            }
            c3d_close(f);
            CHECK_MSG(a.live == 0, "%s: call %lu failing: %zu blocks leaked", in[i].name, nth,
                      a.live);
            if (t->failures > 20) break;
        }
        CHECK_MSG(done, "%s: never opened", in[i].name);
        printf("  %-36s %6lu failing calls, each C3D_ERR_IO\n", in[i].name, failures);
    }
    free_inputs(in, n);
}

static int64_t size_fails(void *ctx)
{
    (void)ctx;
    return -1;
}

static int64_t size_lies(void *ctx)
{
    return (int64_t)((fz_mem_io *)ctx)->size + 1000;
}

static int64_t read_too_much(void *ctx, void *buf, size_t n)
{
    (void)ctx;
    memset(buf, 0, n);
    return (int64_t)n + 1;
}

static void test_misbehaving_callbacks(test_ctx *t)
{
    c3dgen *g = example_new(C3DGEN_INTEL, C3DGEN_INT);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3dgen_free(g);
    fz_mem_io m;
    c3d_io io = fz_mem_io_init(&m, bytes, size, 512);
    io.size = size_fails;
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_open_io(&f, &io, NULL, &err), C3D_ERR_IO);
    CHECK(f == NULL && err.code == C3D_ERR_IO);
    io = fz_mem_io_init(&m, bytes, size, 512);
    io.read = read_too_much;
    CHECK_EQ_INT(c3d_open_io(&f, &io, NULL, &err), C3D_ERR_IO);
    CHECK(f == NULL);
    /* a file shorter than its size says: the end comes early */
    io = fz_mem_io_init(&m, bytes, size, 512);
    io.size = size_lies;
    c3d_status st = c3d_open_io(&f, &io, NULL, &err);
    CHECK_MSG(st == C3D_OK || st == C3D_ERR_TRUNCATED || st == C3D_ERR_IO, "short file: %s",
              c3d_strerror(st));
    c3d_close(f);
    free(bytes);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_short_reads);
    TEST_RUN(&t, test_failing_calls);
    TEST_RUN(&t, test_misbehaving_callbacks);
    return test_finish(&t);
}
