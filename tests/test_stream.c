/*
 * Streams (c3d_stream_*): every read, through every door (path, memory,
 * callbacks), over ranges and subsets of points and channels, gives
 * exactly the values of a full open.  Files: c3dgen files with the quirks
 * the decoder handles, writer-made trials in the six encodings, shapes
 * whose frames are larger than the gap a stream skips (one read per
 * frame), and the c3d.org samples (when present).
 */
#include "perf_util.h"

typedef enum door { DOOR_MEMORY, DOOR_PATH, DOOR_IO, DOOR_COUNT } door;
static const char *const door_names[DOOR_COUNT] = {"memory", "path", "io"};

typedef struct opened {
    c3d_stream *s;
    pu_io io;
    char path[512];
} opened;

static c3d_status open_door(door d, const pu_file *pf, size_t io_chunk, opened *o)
{
    memset(o, 0, sizeof *o);
    c3d_error err;
    switch (d) {
    case DOOR_MEMORY: return c3d_stream_open_memory(&o->s, pf->bytes, pf->size, NULL, &err);
    case DOOR_PATH:
        if (pu_temp_file(pf->bytes, pf->size, o->path, sizeof o->path) != 0) return C3D_ERR_IO;
        return c3d_stream_open_path(&o->s, o->path, NULL, &err);
    default: {
        o->io.bytes = pf->bytes;
        o->io.size = pf->size;
        o->io.chunk = io_chunk;
        c3d_io io = pu_io_of(&o->io);
        return c3d_stream_open_io(&o->s, &io, NULL, &err);
    }
    }
}

static void close_door(opened *o)
{
    c3d_stream_close(o->s);
    if (o->path[0]) unlink(o->path);
}

/* Buffers for one read of nframes x np points and nc channels. */
typedef struct bufs {
    c3d_stream_out out;
} bufs;

static void bufs_alloc(bufs *b, size_t nframes, size_t np, size_t rows_nc)
{
    b->out.xyz = malloc((3 * nframes * np + 1) * sizeof(float));
    b->out.residual = malloc((nframes * np + 1) * sizeof(float));
    b->out.cameras = malloc(nframes * np + 1);
    b->out.word4 = malloc((nframes * np + 1) * sizeof(float));
    b->out.analog_raw = malloc((nframes * rows_nc + 1) * sizeof(float));
    b->out.analog_phys = malloc((nframes * rows_nc + 1) * sizeof(double));
    if (!b->out.xyz || !b->out.residual || !b->out.cameras || !b->out.word4 || !b->out.analog_raw ||
        !b->out.analog_phys)
        abort();
}

static void bufs_free(bufs *b)
{
    free(b->out.xyz);
    free(b->out.residual);
    free(b->out.cameras);
    free(b->out.word4);
    free(b->out.analog_raw);
    free(b->out.analog_phys);
}

/* The read of frames [first, first + n) with the selection agrees with the
 * full open's arrays, output by output (only those given in `mask`: bit 0
 * xyz, 1 residual, 2 cameras, 3 word4, 4 raw, 5 physical). */
static int check_read(test_ctx *t, const char *what, c3d_stream *s, const c3d_file *full,
                      uint32_t first, uint32_t n, const uint32_t *pts, size_t npts,
                      const uint32_t *chs, size_t nchs, unsigned mask)
{
    c3d_info in;
    c3d_file_info(full, &in);
    size_t np = pts ? npts : in.points, nc = chs ? nchs : in.analog_channels;
    size_t spf = in.samples_per_frame;
    bufs b;
    bufs_alloc(&b, n, np, spf * nc);
    c3d_stream_out o = {mask & 1 ? b.out.xyz : NULL,         mask & 2 ? b.out.residual : NULL,
                        mask & 4 ? b.out.cameras : NULL,     mask & 8 ? b.out.word4 : NULL,
                        mask & 16 ? b.out.analog_raw : NULL, mask & 32 ? b.out.analog_phys : NULL};
    c3d_status st = c3d_stream_read(s, first, n, pts, npts, chs, nchs, &o);
    int ok = CHECK_MSG(st == C3D_OK, "%s: read %u+%u: %s", what, first, n, c3d_strerror(st));
    const float *P = c3d_points(full), *R = c3d_residuals(full), *W = c3d_point_word4(full);
    const uint8_t *C = c3d_cameras(full);
    const float *AR = c3d_analog_raw(full);
    const double *AP = c3d_analog_physical(full);
    for (uint32_t f = 0; ok && f < n; f++) {
        for (size_t i = 0; ok && i < np; i++) {
            size_t k = (size_t)(first + f) * in.points + (pts ? pts[i] : i), j = f * np + i;
            ok = (!(mask & 1) || memcmp(o.xyz + 3 * j, P + 3 * k, 12) == 0) &&
                 (!(mask & 2) || memcmp(o.residual + j, R + k, 4) == 0) &&
                 (!(mask & 4) || o.cameras[j] == C[k]) &&
                 (!(mask & 8) || memcmp(o.word4 + j, W + k, 4) == 0);
            CHECK_MSG(ok, "%s: frame %u point %zu differs", what, first + f,
                      pts ? (size_t)pts[i] : i);
        }
        for (size_t r = 0; ok && r < spf; r++)
            for (size_t i = 0; ok && i < nc; i++) {
                size_t sample = ((size_t)first + f) * spf + r;
                size_t k = sample * in.analog_channels + (chs ? chs[i] : i);
                size_t j = ((size_t)f * spf + r) * nc + i;
                ok = (!(mask & 16) || memcmp(o.analog_raw + j, AR + k, 4) == 0) &&
                     (!(mask & 32) || memcmp(o.analog_phys + j, AP + k, 8) == 0);
                CHECK_MSG(ok, "%s: sample %zu channel %zu differs", what, sample,
                          chs ? (size_t)chs[i] : i);
            }
    }
    bufs_free(&b);
    return ok;
}

/* A random selection of up to max indices below limit (repeats allowed). */
static size_t random_selection(uint64_t *seed, uint32_t limit, uint32_t *out, size_t max)
{
    if (limit == 0) return 0;
    size_t n = 1 + pu_rand(seed) % max;
    for (size_t i = 0; i < n; i++) out[i] = pu_rand(seed) % limit;
    return n;
}

/* The whole battery for one file through one door. */
static void check_file_door(test_ctx *t, const pu_file *pf, door d, size_t io_chunk, int thorough)
{
    c3d_file *full = NULL;
    c3d_error err;
    if (c3d_open_memory(&full, pf->bytes, pf->size, NULL, &err) != C3D_OK)
        return; /* files a full open refuses are not streams' business */
    opened o;
    c3d_status st = open_door(d, pf, io_chunk, &o);
    char what[300];
    snprintf(what, sizeof what, "%s (%s)", pf->name, door_names[d]);
    if (!CHECK_MSG(st == C3D_OK, "%s: stream open: %s", what, c3d_strerror(st))) {
        close_door(&o);
        c3d_close(full);
        return;
    }
    c3d_info a, b;
    c3d_file_info(full, &a);
    c3d_stream_info(o.s, &b);
    CHECK_MSG(a.frames == b.frames && a.points == b.points &&
                  a.analog_channels == b.analog_channels &&
                  a.samples_per_frame == b.samples_per_frame && a.processor == b.processor &&
                  a.storage == b.storage && a.first_frame == b.first_frame,
              "%s: stream info differs from the full open's", what);
    const c3d_file *pf_handle = c3d_stream_file(o.s);
    CHECK(pf_handle != NULL && c3d_points(pf_handle) == NULL);
    if (a.points) CHECK_EQ_STR(c3d_point_label(pf_handle, 0), c3d_point_label(full, 0));

    int ok = check_read(t, what, o.s, full, 0, a.frames, NULL, 0, NULL, 0, 63);
    /* frame by frame, every output */
    for (uint32_t f = 0; ok && f < a.frames; f += thorough ? 1u : 1u + a.frames / 50u)
        ok = check_read(t, what, o.s, full, f, 1, NULL, 0, NULL, 0, 63);
    /* backwards, in pairs (the read-ahead window going the other way) */
    for (int64_t f = a.frames; ok && f >= 2; f -= thorough ? 2 : 2 + a.frames / 20)
        ok = check_read(t, what, o.s, full, (uint32_t)(f - 2), 2, NULL, 0, NULL, 0, 63);
    uint64_t seed = 0x5eed0000u + (uint64_t)d * 977u + pf->size;
    uint32_t pts[16], chs[16];
    for (int round = 0; ok && round < (thorough ? 24 : 6) && a.frames; round++) {
        uint32_t first = pu_rand(&seed) % a.frames;
        uint32_t n = 1 + pu_rand(&seed) % (a.frames - first);
        size_t np = random_selection(&seed, a.points, pts, 16);
        size_t nc = random_selection(&seed, a.analog_channels, chs, 16);
        unsigned mask = 1 + pu_rand(&seed) % 63u;
        ok = check_read(t, what, o.s, full, first, n, np ? pts : NULL, np, nc ? chs : NULL, nc,
                        mask) &&
             check_read(t, what, o.s, full, first, n, NULL, 0, nc ? chs : NULL, nc, 32) &&
             check_read(t, what, o.s, full, first, n, np ? pts : NULL, np, NULL, 0, 3);
    }
    /* a selection naming every point (last first) reads them all */
    if (ok && a.points && a.points <= 4096) {
        uint32_t *all = malloc(a.points * sizeof *all);
        for (uint32_t i = 0; all && i < a.points; i++) all[a.points - 1 - i] = i;
        if (all) ok = check_read(t, what, o.s, full, 0, a.frames, all, a.points, NULL, 0, 15);
        free(all);
    }
    /* ranges and indices out of bounds; nothing to read */
    float dummy[8];
    CHECK_EQ_INT(
        c3d_stream_read(o.s, a.frames, 1, NULL, 0, NULL, 0, &(c3d_stream_out){.xyz = dummy}),
        C3D_ERR_RANGE);
    CHECK_EQ_INT(
        c3d_stream_read(o.s, 0, a.frames + 1, NULL, 0, NULL, 0, &(c3d_stream_out){.xyz = dummy}),
        C3D_ERR_RANGE);
    uint32_t bad = a.points;
    CHECK_EQ_INT(c3d_stream_read(o.s, 0, 0, &bad, 1, NULL, 0, &(c3d_stream_out){.xyz = dummy}),
                 C3D_ERR_RANGE);
    bad = a.analog_channels;
    CHECK_EQ_INT(c3d_stream_read(o.s, 0, 0, NULL, 0, &bad, 1, &(c3d_stream_out){0}), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_stream_read(o.s, 0, a.frames, NULL, 0, NULL, 0, &(c3d_stream_out){0}), C3D_OK);
    CHECK_EQ_INT(c3d_stream_read(o.s, 0, 0, NULL, 0, NULL, 0, NULL), C3D_ERR_INVALID_ARG);
    close_door(&o);
    c3d_close(full);
}

static void check_files(test_ctx *t, const pu_files *fs, int thorough)
{
    for (size_t i = 0; i < fs->count; i++)
        for (int d = 0; d < DOOR_COUNT; d++)
            check_file_door(t, &fs->items[i], (door)d, d == DOOR_IO ? 1000 + i % 7 : 0, thorough);
}

static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};

static void test_quirky_files(test_ctx *t)
{
    pu_files fs = {0};
    char name[128];
    for (int p = 0; p < 3; p++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            size_t size;
            unsigned all =
                PU_QUIRK_INVALID_COORDS | PU_QUIRK_WORD4 | PU_QUIRK_DEC_PATTERNS | PU_QUIRK_NAN;
            uint8_t *b = pu_build(procs[p], storage, 40, 7, 5, 3, all, 11u + (unsigned)p, &size);
            snprintf(name, sizeof name, "quirks proc %d storage %d", procs[p], storage);
            pu_add(&fs, name, b, size);
            b = pu_build(procs[p], storage, 30, 3, 4, 2,
                         PU_QUIRK_UNSIGNED | PU_QUIRK_TRUNCATED | PU_QUIRK_INVALID_COORDS, 5,
                         &size);
            snprintf(name, sizeof name, "unsigned truncated proc %d storage %d", procs[p], storage);
            pu_add(&fs, name, b, size);
            b = pu_build(procs[p], storage, 25, 0, 3, 4, 0, 7, &size);
            snprintf(name, sizeof name, "analog only proc %d storage %d", procs[p], storage);
            pu_add(&fs, name, b, size);
            b = pu_build(procs[p], storage, 25, 6, 0, 1, PU_QUIRK_INVALID_COORDS, 8, &size);
            snprintf(name, sizeof name, "points only proc %d storage %d", procs[p], storage);
            pu_add(&fs, name, b, size);
        }
    check_files(t, &fs, 1);
    pu_free_files(&fs);
}

static void test_writer_six_encodings(test_ctx *t)
{
    static const c3d_processor wp[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};
    pu_files fs = {0};
    char name[128];
    for (int p = 0; p < 3; p++)
        for (int s = C3D_STORAGE_INT; s <= C3D_STORAGE_FLOAT; s++) {
            size_t size;
            uint8_t *b = pu_written(wp[p], (c3d_storage)s, 60, 9, 6, 4, 100u + (unsigned)p, &size);
            snprintf(name, sizeof name, "written %s %s",
                     p == 0   ? "intel"
                     : p == 1 ? "dec"
                              : "mips",
                     s == C3D_STORAGE_INT ? "int" : "float");
            pu_add(&fs, name, b, size);
        }
    check_files(t, &fs, 1);
    pu_free_files(&fs);
}

/* Frames larger than the skipped gap (one read per frame for a subset),
 * and a file several read-ahead windows long. */
static void test_large_shapes(test_ctx *t)
{
    pu_files fs = {0};
    size_t size;
    uint8_t *b =
        pu_build(C3DGEN_MIPS, C3DGEN_FLOAT, 12, 6000, 40, 50, PU_QUIRK_INVALID_COORDS, 21, &size);
    pu_add(&fs, "wide frames mips float", b, size);
    b = pu_build(C3DGEN_DEC, C3DGEN_INT, 10, 9000, 0, 1, 0, 22, &size);
    pu_add(&fs, "wide frames dec int", b, size);
    b = pu_build(C3DGEN_INTEL, C3DGEN_FLOAT, 3000, 40, 12, 5, PU_QUIRK_WORD4, 23, &size);
    pu_add(&fs, "long intel float", b, size);
    check_files(t, &fs, 0);
    pu_free_files(&fs);
}

static void test_samples(test_ctx *t)
{
    pu_files fs = {0};
    if (pu_add_samples(&fs) == 0) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    printf("  %zu sample files\n", fs.count);
    check_files(t, &fs, 0);
    pu_free_files(&fs);
}

/* Errors: a file that shrank after the open, callbacks that fail. */
static void test_errors(test_ctx *t)
{
    size_t size;
    uint8_t *b = pu_build(C3DGEN_INTEL, C3DGEN_FLOAT, 500, 20, 4, 2, 0, 3, &size);
    pu_file pf = {"shrinking", b, size};
    opened o;
    REQUIRE(open_door(DOOR_PATH, &pf, 0, &o) == C3D_OK);
    float *xyz = malloc(500 * 20 * 3 * sizeof *xyz);
    REQUIRE(xyz != NULL);
    REQUIRE(truncate(o.path, 4096) == 0);
    CHECK_EQ_INT(c3d_stream_read(o.s, 0, 500, NULL, 0, NULL, 0, &(c3d_stream_out){.xyz = xyz}),
                 C3D_ERR_TRUNCATED);
    close_door(&o);

    /* callbacks failing at read N: the open or the read fails with an I/O
     * error, nothing leaks (ASan) */
    int opened_some = 0, failed_reads = 0;
    for (unsigned long n = 1; n < 40; n++) {
        pu_io m = {b, size, 0, 65536, 0, n};
        c3d_io io = pu_io_of(&m);
        c3d_stream *s = NULL;
        c3d_status st = c3d_stream_open_io(&s, &io, NULL, NULL);
        if (st != C3D_OK) {
            CHECK_MSG(st == C3D_ERR_IO && s == NULL, "open failing at read %lu: %s", n,
                      c3d_strerror(st));
            continue;
        }
        opened_some = 1;
        st = c3d_stream_read(s, 0, 500, NULL, 0, NULL, 0, &(c3d_stream_out){.xyz = xyz});
        if (st != C3D_OK) {
            CHECK_MSG(st == C3D_ERR_IO, "read failing: %s", c3d_strerror(st));
            failed_reads = 1;
        }
        c3d_stream_close(s);
    }
    CHECK(opened_some && failed_reads);
    CHECK_EQ_INT(c3d_stream_open_memory(NULL, b, size, NULL, NULL), C3D_ERR_INVALID_ARG);
    c3d_stream *s = NULL;
    CHECK_EQ_INT(c3d_stream_open_path(&s, "/nonexistent/x.c3d", NULL, NULL), C3D_ERR_IO);
    CHECK(s == NULL);
    c3d_stream_close(NULL);
    free(xyz);
    free(b);
}

/* A path that is a pipe (no size, no pread): both path doors read it whole
 * and give the values of a memory open. */
static void test_pipe_path(test_ctx *t)
{
    size_t size;
    uint8_t *b = pu_build(C3DGEN_DEC, C3DGEN_FLOAT, 20, 5, 3, 2, PU_QUIRK_INVALID_COORDS, 9, &size);
    REQUIRE(b != NULL && size < 65536); /* fits a pipe's buffer: no writer thread needed */
    c3d_file *ref = NULL, *piped = NULL;
    c3d_error err;
    REQUIRE(c3d_open_memory(&ref, b, size, NULL, &err) == C3D_OK);
    for (int stream = 0; stream < 2; stream++) {
        int fds[2];
        REQUIRE(pipe(fds) == 0);
        REQUIRE(write(fds[1], b, size) == (ssize_t)size);
        close(fds[1]);
        char path[64];
        snprintf(path, sizeof path, "/dev/fd/%d", fds[0]);
        if (!stream) {
            CHECK_EQ_INT(c3d_open_path(&piped, path, NULL, &err), C3D_OK);
            if (piped) {
                char why[256] = "";
                CHECK(pu_same_handles(ref, piped, why, sizeof why) && "pipe open differs");
                c3d_close(piped);
            }
        } else {
            c3d_stream *s = NULL;
            CHECK_EQ_INT(c3d_stream_open_path(&s, path, NULL, &err), C3D_OK);
            if (s) {
                size_t n = 20 * 5 * 3;
                float *xyz = malloc(n * sizeof *xyz);
                REQUIRE(xyz != NULL);
                CHECK_EQ_INT(
                    c3d_stream_read(s, 0, 20, NULL, 0, NULL, 0, &(c3d_stream_out){.xyz = xyz}),
                    C3D_OK);
                CHECK(pu_same(xyz, c3d_points(ref), n * sizeof *xyz));
                free(xyz);
                c3d_stream_close(s);
            }
        }
        close(fds[0]);
    }
    c3d_close(ref);
    free(b);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_quirky_files);
    TEST_RUN(&t, test_writer_six_encodings);
    TEST_RUN(&t, test_large_shapes);
    TEST_RUN(&t, test_errors);
    TEST_RUN(&t, test_pipe_path);
    TEST_RUN(&t, test_samples);
    return test_finish(&t);
}
