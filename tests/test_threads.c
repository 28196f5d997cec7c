/*
 * Threaded decoding (c3d_open_options.threads): the handle is bit-identical
 * to a one-thread open, arrays, diagnostics and saved bytes alike (the
 * bytes a lossless save restores are found by the threads too), through
 * every door, for files large enough to be split (each thread gets at
 * least 1 MiB of data) and small ones (no thread); failures inside a
 * thread's share are reported like the one-thread open's.
 */
#include "perf_util.h"

typedef enum door { DOOR_MEMORY, DOOR_PATH, DOOR_IO, DOOR_COUNT } door;
static const char *const door_names[DOOR_COUNT] = {"memory", "path", "io"};

static c3d_status open_with(door d, const pu_file *pf, const char *path, unsigned threads,
                            unsigned long fail_at, c3d_file **out, c3d_error *err)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.threads = threads;
    memset(err, 0, sizeof *err);
    if (d == DOOR_MEMORY) return c3d_open_memory(out, pf->bytes, pf->size, &o, err);
    if (d == DOOR_PATH) return c3d_open_path(out, path, &o, err);
    pu_io m = {pf->bytes, pf->size, 0, 0, 0, fail_at};
    c3d_io io = pu_io_of(&m);
    return c3d_open_io(out, &io, &o, err);
}

static int same_saves(const c3d_file *a, const c3d_file *b)
{
    void *x = NULL, *y = NULL;
    size_t nx = 0, ny = 0;
    c3d_status sa = c3d_save_memory(a, NULL, &x, &nx, NULL);
    c3d_status sb = c3d_save_memory(b, NULL, &y, &ny, NULL);
    int ok = sa == sb && (sa != C3D_OK || (nx == ny && memcmp(x, y, nx) == 0));
    c3d_free(x);
    c3d_free(y);
    return ok;
}

static void check_threads(test_ctx *t, const pu_file *pf, const unsigned *counts, size_t ncounts)
{
    c3d_file *ref = NULL;
    c3d_error err;
    if (c3d_open_memory(&ref, pf->bytes, pf->size, NULL, &err) != C3D_OK) return;
    /* the saved bytes of an unedited file are the file's own */
    void *saved = NULL;
    size_t nsaved = 0;
    if (c3d_save_memory(ref, NULL, &saved, &nsaved, NULL) == C3D_OK)
        CHECK_MSG(nsaved == pf->size && memcmp(saved, pf->bytes, nsaved) == 0,
                  "%s: lossless save differs from the file", pf->name);
    c3d_free(saved);
    char path[512];
    REQUIRE(pu_temp_file(pf->bytes, pf->size, path, sizeof path) == 0);
    for (int d = 0; d < DOOR_COUNT; d++)
        for (size_t k = 0; k < ncounts; k++) {
            c3d_file *f = NULL;
            c3d_status st = open_with((door)d, pf, path, counts[k], 0, &f, &err);
            if (!CHECK_MSG(st == C3D_OK, "%s (%s, %u threads): %s", pf->name, door_names[d],
                           counts[k], c3d_strerror(st)))
                continue;
            char why[300];
            CHECK_MSG(pu_same_handles(ref, f, why, sizeof why), "%s (%s, %u threads): %s", pf->name,
                      door_names[d], counts[k], why);
            CHECK_MSG(same_saves(ref, f), "%s (%s, %u threads): saved bytes differ", pf->name,
                      door_names[d], counts[k]);
            c3d_close(f);
        }
    unlink(path);
    c3d_close(ref);
}

static const unsigned counts[] = {0, 1, 2, 3, 8};
#define NCOUNTS (sizeof counts / sizeof counts[0])

static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};

/* Files of 4-6 MiB: split across up to 4-6 threads. */
static void test_large_quirky(test_ctx *t)
{
    for (int p = 0; p < 3; p++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            size_t size;
            unsigned quirks =
                PU_QUIRK_INVALID_COORDS | PU_QUIRK_WORD4 | PU_QUIRK_DEC_PATTERNS | PU_QUIRK_NAN;
            uint32_t frames = storage == C3DGEN_FLOAT ? 2500 : 5000;
            pu_file pf;
            pf.bytes =
                pu_build(procs[p], storage, frames, 30, 16, 5, quirks, 31u + (unsigned)p, &size);
            pf.size = size;
            snprintf(pf.name, sizeof pf.name, "large quirky proc %d storage %d", procs[p], storage);
            check_threads(t, &pf, counts, NCOUNTS);
            free(pf.bytes);
        }
}

static void test_large_clean_and_truncated(test_ctx *t)
{
    static const c3d_processor wp[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
    for (int p = 0; p < 3; p++)
        for (int s = C3D_STORAGE_INT; s <= C3D_STORAGE_FLOAT; s++) {
            pu_file pf;
            pf.bytes =
                pu_written(wp[p], (c3d_storage)s, 3000, 40, 12, 4, 7u + (unsigned)p, &pf.size);
            snprintf(pf.name, sizeof pf.name, "written proc %d storage %d", (int)wp[p], s);
            check_threads(t, &pf, counts, NCOUNTS);
            free(pf.bytes);
        }
    pu_file pf;
    pf.bytes =
        pu_build(C3DGEN_INTEL, C3DGEN_INT, 9000, 25, 8, 4,
                 PU_QUIRK_UNSIGNED | PU_QUIRK_TRUNCATED | PU_QUIRK_INVALID_COORDS, 41, &pf.size);
    snprintf(pf.name, sizeof pf.name, "large unsigned truncated");
    check_threads(t, &pf, counts, NCOUNTS);
    free(pf.bytes);
}

static void test_samples(test_ctx *t)
{
    pu_files fs = {0};
    if (pu_add_samples(&fs) == 0) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    static const unsigned two[] = {1, 2};
    for (size_t i = 0; i < fs.count; i++) check_threads(t, &fs.items[i], two, 2);
    pu_free_files(&fs);
}

/* A read callback failing at call N, N = 1, 2, ...: with threads the open
 * fails with C3D_ERR_IO (or succeeds once N is past the last read), never
 * crashes or leaks (ASan), and the handle of a successful open is right. */
static void test_io_failures(test_ctx *t)
{
    pu_file pf;
    pf.bytes =
        pu_build(C3DGEN_MIPS, C3DGEN_FLOAT, 2000, 30, 10, 5, PU_QUIRK_INVALID_COORDS, 51, &pf.size);
    snprintf(pf.name, sizeof pf.name, "io failures");
    c3d_file *ref = NULL;
    c3d_error err;
    REQUIRE(c3d_open_memory(&ref, pf.bytes, pf.size, NULL, &err) == C3D_OK);
    int succeeded = 0;
    for (unsigned long n = 1; n < 200 && !succeeded; n++) {
        c3d_file *f = NULL;
        c3d_status st = open_with(DOOR_IO, &pf, NULL, 3, n, &f, &err);
        if (st == C3D_OK) {
            char why[300];
            CHECK_MSG(pu_same_handles(ref, f, why, sizeof why), "after %lu reads: %s", n, why);
            succeeded = 1;
        } else {
            CHECK_MSG(st == C3D_ERR_IO && f == NULL, "failing at read %lu: %s", n,
                      c3d_strerror(st));
        }
        c3d_close(f);
    }
    CHECK(succeeded);
    c3d_close(ref);
    free(pf.bytes);
}

/* Data of 64 MiB and more: the full open writes the physical values with
 * stores that bypass the cache; they equal a stream's (ordinary stores),
 * with and without threads. */
static void test_cache_bypassing_stores(test_ctx *t)
{
    pu_file pf;
    pf.bytes = pu_build(C3DGEN_INTEL, C3DGEN_FLOAT, 140000, 10, 21, 4, PU_QUIRK_INVALID_COORDS, 61,
                        &pf.size);
    snprintf(pf.name, sizeof pf.name, "67 MB");
    REQUIRE(pf.size >= ((size_t)64 << 20));
    static const unsigned some[] = {1, 2};
    check_threads(t, &pf, some, 2);
    c3d_file *f = NULL;
    c3d_stream *s = NULL;
    c3d_error err;
    REQUIRE(c3d_open_memory(&f, pf.bytes, pf.size, NULL, &err) == C3D_OK);
    REQUIRE(c3d_stream_open_memory(&s, pf.bytes, pf.size, NULL, &err) == C3D_OK);
    c3d_info in;
    c3d_file_info(f, &in);
    size_t n = (size_t)c3d_analog_samples(f) * in.analog_channels;
    double *phys = malloc(n * sizeof *phys);
    float *xyz = malloc((size_t)in.frames * in.points * 3 * sizeof *xyz);
    REQUIRE(phys != NULL && xyz != NULL);
    CHECK_EQ_INT(c3d_stream_read(s, 0, in.frames, NULL, 0, NULL, 0,
                                 &(c3d_stream_out){.xyz = xyz, .analog_phys = phys}),
                 C3D_OK);
    CHECK(memcmp(phys, c3d_analog_physical(f), n * sizeof *phys) == 0);
    CHECK(memcmp(xyz, c3d_points(f), (size_t)in.frames * in.points * 12) == 0);
    free(phys);
    free(xyz);
    c3d_stream_close(s);
    c3d_close(f);
    free(pf.bytes);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_large_quirky);
    TEST_RUN(&t, test_large_clean_and_truncated);
    TEST_RUN(&t, test_io_failures);
    TEST_RUN(&t, test_cache_bypassing_stores);
    TEST_RUN(&t, test_samples);
    return test_finish(&t);
}
