/*
 * Writer, failures: the atomic save through injected file-system calls
 * (c3d__save_path_fs, c3d_testing.h) failing at every write / fsync / close / rename /
 * temporary-file creation in turn — the target stays byte-identical and no
 * temporary file remains — and the caller's allocator: every block freed,
 * and an allocator failing the Nth allocation (N = 1, 2, ... until the
 * whole sequence succeeds) makes open, edit and save return C3D_ERR_NOMEM
 * cleanly (run under ASan for leaks and crashes).
 */
#include "test_write_common.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* ---- injected file-system calls ---------------------------------------------- */

enum { OP_OPEN, OP_WRITE, OP_FSYNC, OP_CLOSE, OP_RENAME, OP_UNLINK, OP_COUNT };
static const char *const op_names[OP_COUNT] = {"open_temp", "write",  "fsync",
                                               "close",     "rename", "unlink"};

typedef struct faults {
    int fail_op; /* OP_* whose call number fail_at fails; -1 none */
    int fail_at;
    int calls[OP_COUNT];
    int injected;
    int open_fds;    /* temp files opened and not yet closed */
    size_t chunk;    /* at most this many bytes per write */
    char temp[4096]; /* the temporary file's name */
} faults;

static int hit(faults *f, int op)
{
    f->calls[op]++;
    if (op == f->fail_op && f->calls[op] == f->fail_at) {
        f->injected++;
        return 1;
    }
    return 0;
}

static int fs_open_temp(void *ctx, char *tmpl)
{
    faults *f = ctx;
    if (hit(f, OP_OPEN)) {
        errno = EACCES;
        return -1;
    }
    int fd = mkstemp(tmpl);
    if (fd >= 0) {
        f->open_fds++;
        snprintf(f->temp, sizeof f->temp, "%s", tmpl);
    }
    return fd;
}

static int64_t fs_write(void *ctx, int fd, const void *buf, size_t n)
{
    faults *f = ctx;
    if (hit(f, OP_WRITE)) {
        errno = ENOSPC;
        return -1;
    }
    if (n > f->chunk) n = f->chunk;
    return (int64_t)write(fd, buf, n);
}

static int fs_fsync(void *ctx, int fd)
{
    faults *f = ctx;
    if (hit(f, OP_FSYNC)) {
        errno = EIO;
        return -1;
    }
    (void)fd; /* durability is not under test here: skip the disk flush */
    return 0;
}

static int fs_close(void *ctx, int fd)
{
    faults *f = ctx;
    int failed = hit(f, OP_CLOSE);
    int r = close(fd); /* the descriptor is gone either way, as with EIO */
    if (r == 0) f->open_fds--;
    if (failed) {
        errno = EIO;
        return -1;
    }
    return r;
}

static int fs_rename(void *ctx, const char *from, const char *to)
{
    faults *f = ctx;
    if (hit(f, OP_RENAME)) {
        errno = EXDEV;
        return -1;
    }
    return rename(from, to);
}

static int fs_unlink(void *ctx, const char *path)
{
    faults *f = ctx;
    hit(f, OP_UNLINK);
    return unlink(path);
}

static c3d_fs_ops ops_for(faults *f)
{
    c3d_fs_ops o;
    o.open_temp = fs_open_temp;
    o.write = fs_write;
    o.fsync = fs_fsync;
    o.close = fs_close;
    o.rename = fs_rename;
    o.unlink = fs_unlink;
    o.ctx = f;
    return o;
}

static int file_is(const char *path, const uint8_t *bytes, size_t n)
{
    size_t got = 0;
    uint8_t *b = wt_read_file(path, &got);
    int same = b != NULL && got == n && memcmp(b, bytes, n) == 0;
    free(b);
    return same;
}

static void test_fault_injection(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_MIPS, C3DGEN_FLOAT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    REQUIRE(f != NULL);
    /* an edit, so that the new content differs from anything on disk */
    CHECK(c3d_set_param_string(f, "WTEST:NOTE", "saved under faults") == C3D_OK);
    void *want = NULL;
    size_t want_n = 0;
    REQUIRE(c3d_save_memory(f, NULL, &want, &want_n, NULL) == C3D_OK);

    char *dir = wt_make_temp_dir();
    REQUIRE(dir != NULL);
    char target[4096];
    snprintf(target, sizeof target, "%s/target.c3d", dir);
    static const uint8_t before[] = "the target as it was before the save";
    size_t total_failures = 0;
    static const int ops[] = {OP_OPEN, OP_WRITE, OP_FSYNC, OP_CLOSE, OP_RENAME};
    for (size_t oi = 0; oi < sizeof ops / sizeof ops[0]; oi++) {
        int op = ops[oi];
        int succeeded = 0;
        for (int nth = 1; nth <= 200 && !succeeded; nth++) {
            REQUIRE(c3dgen_write_file(target, before, sizeof before) == 0);
            faults fl;
            memset(&fl, 0, sizeof fl);
            fl.fail_op = op;
            fl.fail_at = nth;
            fl.chunk = 1000; /* several writes per save */
            c3d_fs_ops fs = ops_for(&fl);
            c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
            c3d_error err;
            memset(&err, 0, sizeof err);
            c3d_status st = c3d__save_path_fs(f, target, &o, &fs, &err);
            char listing[2048];
            size_t entries = wt_list_dir(dir, listing, sizeof listing);
            if (fl.injected) {
                total_failures++;
                CHECK_MSG(st == C3D_ERR_IO, "%s #%d failing: save returned %s, expected IO",
                          op_names[op], nth, c3d_strerror(st));
                CHECK_MSG(err.code == C3D_ERR_IO && err.message != NULL,
                          "%s #%d failing: error not filled", op_names[op], nth);
                CHECK_MSG(file_is(target, before, sizeof before),
                          "%s #%d failing: the target changed", op_names[op], nth);
                CHECK_MSG(entries == 1 && !strcmp(listing, "target.c3d"),
                          "%s #%d failing: folder holds: %s", op_names[op], nth, listing);
                if (fl.temp[0])
                    CHECK_MSG(!wt_exists(fl.temp), "%s #%d failing: temporary %s left",
                              op_names[op], nth, fl.temp);
            } else {
                succeeded = 1;
                CHECK_MSG(st == C3D_OK, "no fault (%s calls %d): save returned %s", op_names[op],
                          fl.calls[op], c3d_strerror(st));
                CHECK_MSG(file_is(target, want, want_n), "saved target differs from save_memory");
                CHECK_MSG(entries == 1, "after a good save the folder holds: %s", listing);
                CHECK_MSG(fl.calls[OP_WRITE] >= 3, "only %d write calls", fl.calls[OP_WRITE]);
                CHECK_EQ_INT(fl.calls[OP_FSYNC], 1);
                CHECK_EQ_INT(fl.calls[OP_RENAME], 1);
            }
            CHECK_MSG(fl.open_fds == 0, "%s #%d: %d temporary file descriptors not closed",
                      op_names[op], nth, fl.open_fds);
            /* temp file in the target's folder */
            if (fl.temp[0])
                CHECK_MSG(!strncmp(fl.temp, dir, strlen(dir)) &&
                              strchr(fl.temp + strlen(dir) + 1, '/') == NULL,
                          "temporary file %s not beside the target", fl.temp);
        }
        CHECK_MSG(succeeded, "%s: never succeeded", op_names[op]);
    }
    CHECK_MSG(total_failures >= 8, "only %zu injected failures", total_failures);

    /* a target in a folder that does not exist */
    char missing[4096];
    snprintf(missing, sizeof missing, "%s/no/such/folder/x.c3d", dir);
    c3d_error err;
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_save_path(f, missing, NULL, &err), C3D_ERR_IO);
    CHECK_EQ_INT(err.code, C3D_ERR_IO);
    CHECK(err.message != NULL);
    char listing[2048];
    CHECK_MSG(wt_list_dir(dir, listing, sizeof listing) == 1, "folder holds: %s", listing);
    /* a target that is a folder: the rename fails, nothing is left */
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/afolder", dir);
    REQUIRE(mkdir(sub, 0755) == 0);
    char inside[4200];
    snprintf(inside, sizeof inside, "%s/keep", sub);
    REQUIRE(c3dgen_write_file(inside, before, sizeof before) == 0);
    CHECK_EQ_INT(c3d_save_path(f, sub, NULL, NULL), C3D_ERR_IO);
    CHECK(file_is(inside, before, sizeof before));
    CHECK_MSG(wt_list_dir(dir, listing, sizeof listing) == 2, "folder holds: %s", listing);
    unlink(inside);
    rmdir(sub);
    /* invalid arguments */
    CHECK_EQ_INT(c3d_save_path(f, "", NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_save_path(NULL, target, NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_save_memory(f, NULL, NULL, NULL, NULL), C3D_ERR_INVALID_ARG);

    c3d_free(want);
    c3d_close(f);
    wt_remove_dir(dir);
    free(dir);
    free(bytes);
}

/* A writer callback that fails: c3d_save_io reports C3D_ERR_IO. */
typedef struct wctx {
    int calls, fail_at;
} wctx;

static int64_t failing_write(void *ctx, const void *buf, size_t n)
{
    wctx *w = ctx;
    (void)buf;
    if (++w->calls == w->fail_at) return -1;
    return (int64_t)(n < 700 ? n : 700);
}

static void test_save_io_failures(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_INTEL, C3DGEN_INT, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    REQUIRE(f != NULL);
    for (int nth = 1; nth < 50; nth++) {
        wctx w = {0, nth};
        c3d_writer wr = {failing_write, &w};
        c3d_status st = c3d_save_io(f, &wr, NULL, NULL);
        if (w.calls < nth) {
            CHECK_EQ_INT(st, C3D_OK);
            break;
        }
        CHECK_MSG(st == C3D_ERR_IO, "write #%d failing: %s", nth, c3d_strerror(st));
    }
    c3d_close(f);
    free(bytes);
}

/* ---- allocator ---------------------------------------------------------------- */

/* The edits the NOMEM sweep runs, in order; returns the first failure. */
static c3d_status edit_sequence(c3d_file *f)
{
    c3d_status st;
    double v[3] = {1, 2, 3};
    const char *strs[2] = {"ab", "cde"};
    c3d_event e;
    memset(&e, 0, sizeof e);
    e.label = "EV1";
    e.context = e.description = e.subject = "";
    e.time = 0.1;
    if ((st = c3d_set_param_numbers(f, "NEW:NUMS", C3D_TYPE_FLOAT, v, 3)) != C3D_OK) return st;
    if ((st = c3d_set_param_strings(f, "NEW:STRS", strs, 2)) != C3D_OK) return st;
    if ((st = c3d_add_group(f, "ANOTHER", "another group")) != C3D_OK) return st;
    if ((st = c3d_set_description(f, "ANOTHER", "described")) != C3D_OK) return st;
    if ((st = c3d_add_point(f, "NEWP", "new point", NULL)) != C3D_OK) return st;
    if ((st = c3d_set_point_label(f, 0, "FIRST")) != C3D_OK) return st;
    if ((st = c3d_add_analog(f, "NEWA", "new channel", "V", 1, 0.5, NULL)) != C3D_OK) return st;
    if ((st = c3d_set_analog_unit(f, 0, "kN")) != C3D_OK) return st;
    e.source = C3D_EVENT_HEADER;
    if ((st = c3d_add_event(f, &e, NULL)) != C3D_OK) return st;
    e.source = C3D_EVENT_PARAMETER;
    e.label = "group event";
    if ((st = c3d_add_event(f, &e, NULL)) != C3D_OK) return st;
    if ((st = c3d_remove_event(f, 0)) != C3D_OK) return st;
    if ((st = c3d_remove_analog(f, 1)) != C3D_OK) return st;
    if ((st = c3d_remove_point(f, 1)) != C3D_OK) return st;
    if ((st = c3d_cut_frames(f, 1, 8)) != C3D_OK) return st;
    if ((st = c3d_set_frame_count(f, 10)) != C3D_OK) return st;
    float xyz[3] = {1, 2, 3};
    uint32_t p0[1] = {0};
    if ((st = c3d_set_point_data(f, 0, 1, p0, 1, xyz, NULL, NULL)) != C3D_OK) return st;
    if ((st = c3d_remove_group(f, "WTEST")) != C3D_OK) return st;
    if ((st = c3d_remove_param(f, "NEW:STRS")) != C3D_OK) return st;
    return C3D_OK;
}

static void test_allocator_sees_everything(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_DEC, C3DGEN_INT, &size);
    char *dir = wt_make_temp_dir();
    REQUIRE(dir != NULL);
    char path[4096];
    snprintf(path, sizeof path, "%s/alloc.c3d", dir);
    wt_alloc a;
    memset(&a, 0, sizeof a);
    c3d_allocator al = wt_allocator(&a);
    c3d_open_options oo = {sizeof(c3d_open_options), &al, 0};
    c3d_file *f = NULL;
    REQUIRE(c3d_open_memory(&f, bytes, size, &oo, NULL) == C3D_OK);
    CHECK(a.calls > 0 && a.live > 0);
    CHECK_EQ_INT(edit_sequence(f), C3D_OK);
    size_t live = a.live;
    void *out = NULL;
    size_t n = 0;
    REQUIRE(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK);
    CHECK_MSG(a.live == live + 1, "save_memory's buffer not from the allocator (%zu -> %zu live)",
              live, a.live);
    WT_CHECK_LAYOUT(out, n, "after the edit sequence", NULL);
    c3d_free(out);
    CHECK_EQ_UINT(a.live, live);
    CHECK_EQ_INT(c3d_save_path(f, path, NULL, NULL), C3D_OK);
    CHECK_EQ_UINT(a.live, live);
    c3d_close(f);
    CHECK_MSG(a.live == 0, "%zu blocks not freed after close", a.live);
    CHECK_EQ_UINT(a.bad_frees, 0);

    /* the path door and c3d_new */
    memset(&a, 0, sizeof a);
    REQUIRE(c3d_open_path(&f, path, &oo, NULL) == C3D_OK);
    c3d_close(f);
    CHECK_EQ_UINT(a.live, 0);
    c3d_new_options no = C3D_NEW_OPTIONS_INIT;
    no.allocator = &al;
    no.point_rate = 100;
    no.samples_per_frame = 2;
    REQUIRE(c3d_new(&f, &no, NULL) == C3D_OK);
    CHECK(c3d_add_point(f, "P", NULL, NULL) == C3D_OK);
    CHECK(c3d_add_analog(f, "A", NULL, NULL, 0, 1, NULL) == C3D_OK);
    CHECK(c3d_set_frame_count(f, 5) == C3D_OK);
    if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) c3d_free(out);
    c3d_close(f);
    CHECK_EQ_UINT(a.live, 0);
    CHECK_EQ_UINT(a.bad_frees, 0);
    CHECK(a.calls > 0);
    wt_remove_dir(dir);
    free(dir);
    free(bytes);
}

/* One run of open + edits + saves with allocation number `nth` failing.
 * Returns 1 when the failure was injected somewhere. */
static int nomem_run(test_ctx *t, const uint8_t *bytes, size_t size, const char *path, size_t nth,
                     size_t *where)
{
    wt_alloc a;
    memset(&a, 0, sizeof a);
    a.fail_at = nth;
    c3d_allocator al = wt_allocator(&a);
    c3d_open_options oo = {sizeof(c3d_open_options), &al, 0};
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, bytes, size, &oo, &err);
    int stage = 0;
    if (st != C3D_OK) {
        CHECK_MSG(st == C3D_ERR_NOMEM && f == NULL && err.code == C3D_ERR_NOMEM,
                  "allocation %zu failing: open returned %s", nth, c3d_strerror(st));
    } else {
        stage = 1;
        st = edit_sequence(f);
        if (st != C3D_OK) {
            CHECK_MSG(st == C3D_ERR_NOMEM, "allocation %zu failing: an edit returned %s", nth,
                      c3d_strerror(st));
        } else {
            stage = 2;
            void *out = NULL;
            size_t n = 0;
            st = c3d_save_memory(f, NULL, &out, &n, &err);
            if (st == C3D_OK) {
                c3d_free(out);
                stage = 3;
                st = c3d_save_path(f, path, NULL, &err);
                if (st != C3D_OK) {
                    CHECK_MSG(st == C3D_ERR_NOMEM, "allocation %zu failing: save_path returned %s",
                              nth, c3d_strerror(st));
                    CHECK_MSG(!wt_exists(path), "allocation %zu failing: save_path left a file",
                              nth);
                } else {
                    unlink(path);
                }
            } else {
                CHECK_MSG(st == C3D_ERR_NOMEM, "allocation %zu failing: save_memory returned %s",
                          nth, c3d_strerror(st));
            }
        }
        c3d_close(f);
    }
    *where = (size_t)stage;
    CHECK_MSG(a.live == 0, "allocation %zu failing (stage %d): %zu blocks leaked", nth, stage,
              a.live);
    CHECK_MSG(a.bad_frees == 0, "allocation %zu failing: %zu bad frees", nth, a.bad_frees);
    return a.failed > 0;
}

static void test_allocator_failing_nth(test_ctx *t)
{
    size_t size = 0;
    uint8_t *bytes = wg_build(C3DGEN_DEC, C3DGEN_INT, &size);
    char *dir = wt_make_temp_dir();
    REQUIRE(dir != NULL);
    char path[4096];
    snprintf(path, sizeof path, "%s/nomem.c3d", dir);
    size_t stages[4] = {0, 0, 0, 0};
    size_t nth;
    int done = 0;
    for (nth = 1; nth < 20000 && !done; nth++) {
        size_t where = 0;
        int before = t->failures;
        if (!nomem_run(t, bytes, size, path, nth, &where))
            done = 1;
        else
            stages[where]++;
        if (t->failures - before > 0 && t->failures > 20) break; /* enough said */
    }
    CHECK_MSG(done, "the sequence never completed (stopped at allocation %zu)", nth);
    printf("    %zu allocations failed in turn: %zu in open, %zu in edits, %zu in save_memory, "
           "%zu in save_path\n",
           nth - 2, stages[0], stages[1], stages[2], stages[3]);
    CHECK(stages[0] > 0 && stages[1] > 0 && stages[2] > 0);
    char listing[1024];
    CHECK_MSG(wt_list_dir(dir, listing, sizeof listing) == 0, "folder holds: %s", listing);
    wt_remove_dir(dir);
    free(dir);
    free(bytes);
}

/* c3d_new and the creation calls under a failing allocator. */
static void test_allocator_failing_new(test_ctx *t)
{
    int done = 0;
    size_t nth;
    for (nth = 1; nth < 5000 && !done; nth++) {
        wt_alloc a;
        memset(&a, 0, sizeof a);
        a.fail_at = nth;
        c3d_allocator al = wt_allocator(&a);
        c3d_new_options no = C3D_NEW_OPTIONS_INIT;
        no.allocator = &al;
        no.point_rate = 50;
        no.samples_per_frame = 2;
        c3d_file *f = NULL;
        c3d_status st = c3d_new(&f, &no, NULL);
        if (st == C3D_OK) {
            float xyz[6] = {1, 2, 3, 4, 5, 6}, raw[8] = {1, 2, 3, 4, 5, 6, 7, 8};
            c3d_event e;
            memset(&e, 0, sizeof e);
            e.source = C3D_EVENT_PARAMETER;
            e.label = "E";
            e.time = 0.5;
            if ((st = c3d_add_point(f, "P1", "d", NULL)) == C3D_OK &&
                (st = c3d_add_analog(f, "A1", "d", "V", 0, 1, NULL)) == C3D_OK &&
                (st = c3d_set_frame_count(f, 2)) == C3D_OK &&
                (st = c3d_set_point_data(f, 0, 2, NULL, 0, xyz, NULL, NULL)) == C3D_OK &&
                (st = c3d_set_analog_raw(f, 0, 4, NULL, 0, raw)) == C3D_OK &&
                (st = c3d_add_event(f, &e, NULL)) == C3D_OK) {
                void *out = NULL;
                size_t n = 0;
                st = c3d_save_memory(f, NULL, &out, &n, NULL);
                if (st == C3D_OK) c3d_free(out);
            }
            c3d_close(f);
        } else {
            CHECK(f == NULL);
        }
        CHECK_MSG(st == C3D_OK || st == C3D_ERR_NOMEM, "allocation %zu failing: %s", nth,
                  c3d_strerror(st));
        CHECK_MSG(a.live == 0, "allocation %zu failing: %zu blocks leaked", nth, a.live);
        CHECK_MSG(a.failed == 0 || st == C3D_ERR_NOMEM,
                  "allocation %zu failed but the calls reported success", nth);
        if (a.failed == 0) done = 1;
    }
    CHECK(done);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_fault_injection);
    TEST_RUN(&t, test_save_io_failures);
    TEST_RUN(&t, test_allocator_sees_everything);
    TEST_RUN(&t, test_allocator_failing_nth);
    TEST_RUN(&t, test_allocator_failing_new);
    return test_finish(&t);
}
