/*
 * Saves never damage what is not ours (c3d_save_path, c3d_replace_*): a
 * symlink stays a link and the file it names is replaced (relative links
 * and chains of them too, and a dangling link gets its file); a FIFO or a
 * device is written straight to, never renamed over; a target with other
 * hard links is refused with C3D_ERR_LINKED and every name keeps its bytes,
 * unless C3D_SAVE_BREAK_LINKS; a 255-byte file name can be saved; the mode
 * of a replaced file is kept; a save killed by SIGKILL leaves nothing
 * behind (the unnamed temporary), and SIGTERM arriving while a named
 * temporary exists acts only once it is gone.
 */
#include "example.h"
#include "test_write_common.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static const uint8_t before[] = "the target as it was before the save";

typedef struct fixture {
    c3d_file *file;
    void *want; /* the bytes a save writes */
    size_t want_n;
    uint8_t *source;
    char *dir;
} fixture;

static int setup(test_ctx *t, fixture *fx)
{
    memset(fx, 0, sizeof *fx);
    c3dgen *g = example_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    size_t n = 0;
    fx->source = c3dgen_build(g, &n);
    c3dgen_free(g);
    fx->file = OPEN_MEM(fx->source, n, NULL);
    if (fx->file == NULL) return 0;
    CHECK(c3d_save_memory(fx->file, NULL, &fx->want, &fx->want_n, NULL) == C3D_OK);
    fx->dir = wt_make_temp_dir();
    return fx->dir != NULL && fx->want != NULL;
}

static void teardown(fixture *fx)
{
    if (fx->dir) {
        wt_remove_dir(fx->dir);
        free(fx->dir);
    }
    c3d_free(fx->want);
    c3d_close(fx->file);
    free(fx->source);
}

static int holds(const char *path, const void *bytes, size_t n)
{
    size_t got = 0;
    uint8_t *b = wt_read_file(path, &got);
    int same = b != NULL && got == n && memcmp(b, bytes, n) == 0;
    free(b);
    return same;
}

static int is_link(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0 && S_ISLNK(sb.st_mode);
}

static c3d_status save(const fixture *fx, const char *path, unsigned flags)
{
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.flags = flags;
    c3d_error err;
    memset(&err, 0, sizeof err);
    return c3d_save_path(fx->file, path, &o, &err);
}

static void test_symlinks_followed(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char real[4096], link1[4096], link2[4096], dangling[4096], listing[1024];
    snprintf(real, sizeof real, "%s/real.c3d", fx.dir);
    snprintf(link1, sizeof link1, "%s/link.c3d", fx.dir);
    snprintf(link2, sizeof link2, "%s/link2.c3d", fx.dir);
    snprintf(dangling, sizeof dangling, "%s/dangling.c3d", fx.dir);
    REQUIRE(c3dgen_write_file(real, before, sizeof before) == 0);
    REQUIRE(symlink("real.c3d", link1) == 0); /* relative to its folder */
    REQUIRE(symlink(link1, link2) == 0);      /* a chain, absolute */
    CHECK_EQ_INT(save(&fx, link2, 0), C3D_OK);
    CHECK_MSG(is_link(link1) && is_link(link2), "a link was replaced by a file");
    CHECK_MSG(holds(real, fx.want, fx.want_n), "the file the links name was not saved");
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 3);

    REQUIRE(symlink("new.c3d", dangling) == 0);
    CHECK_EQ_INT(save(&fx, dangling, 0), C3D_OK);
    snprintf(real, sizeof real, "%s/new.c3d", fx.dir);
    CHECK_MSG(is_link(dangling) && holds(real, fx.want, fx.want_n),
              "a dangling link did not get its file");

    /* a loop of links is an error, and nothing is created */
    char loop_a[4096], loop_b[4096];
    snprintf(loop_a, sizeof loop_a, "%s/loop_a", fx.dir);
    snprintf(loop_b, sizeof loop_b, "%s/loop_b", fx.dir);
    REQUIRE(symlink("loop_b", loop_a) == 0 && symlink("loop_a", loop_b) == 0);
    CHECK_EQ_INT(save(&fx, loop_a, 0), C3D_ERR_IO);
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 7);
    teardown(&fx);
}

static void test_special_files_written_straight(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char fifo[4096];
    snprintf(fifo, sizeof fifo, "%s/pipe", fx.dir);
    REQUIRE(mkfifo(fifo, 0600) == 0);
    char copy[4096];
    snprintf(copy, sizeof copy, "%s/pipe.out", fx.dir);
    pid_t reader = fork(); /* what the FIFO's reader gets, into a file */
    if (reader == 0) {
        int in = open(fifo, O_RDONLY), out = open(copy, O_WRONLY | O_CREAT | O_TRUNC, 0600);
        char buf[4096];
        ssize_t n;
        while (in >= 0 && out >= 0 && (n = read(in, buf, sizeof buf)) > 0)
            if (write(out, buf, (size_t)n) != n) _exit(1);
        _exit(0);
    }
    REQUIRE(reader > 0);
    CHECK_EQ_INT(save(&fx, fifo, 0), C3D_OK);
    int status = 0;
    CHECK(waitpid(reader, &status, 0) == reader && WIFEXITED(status) && WEXITSTATUS(status) == 0);
    CHECK_MSG(holds(copy, fx.want, fx.want_n), "the FIFO's reader did not get the saved bytes");
    struct stat sb;
    CHECK_MSG(lstat(fifo, &sb) == 0 && S_ISFIFO(sb.st_mode), "the FIFO was replaced");

    /* a device: /dev/null stays the device (as root the old save renamed
     * a regular file over it) */
    CHECK_EQ_INT(save(&fx, "/dev/null", 0), C3D_OK);
    CHECK_MSG(stat("/dev/null", &sb) == 0 && S_ISCHR(sb.st_mode), "/dev/null is no device now");
    /* a folder is refused */
    CHECK_EQ_INT(save(&fx, fx.dir, 0), C3D_ERR_IO);
    char listing[256];
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 2);
    teardown(&fx);
}

static void test_hard_links_refused(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char a[4096], b[4096], listing[256];
    snprintf(a, sizeof a, "%s/a.c3d", fx.dir);
    snprintf(b, sizeof b, "%s/b.c3d", fx.dir);
    REQUIRE(c3dgen_write_file(a, before, sizeof before) == 0);
    REQUIRE(link(a, b) == 0);
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    CHECK_EQ_INT(c3d_save_path(fx.file, a, &o, &err), C3D_ERR_LINKED);
    CHECK_EQ_INT(err.code, C3D_ERR_LINKED);
    CHECK_MSG(holds(a, before, sizeof before) && holds(b, before, sizeof before),
              "a refused save changed a name");
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 2);
    CHECK_EQ_INT(save(&fx, a, C3D_SAVE_BREAK_LINKS), C3D_OK);
    CHECK_MSG(holds(a, fx.want, fx.want_n), "--break-links: the target was not saved");
    CHECK_MSG(holds(b, before, sizeof before), "--break-links: the other name changed");
    struct stat sb;
    CHECK(stat(a, &sb) == 0 && sb.st_nlink == 1);
    teardown(&fx);
}

static void test_long_name_and_mode(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char name[256], path[4096], listing[1024];
    memset(name, 'n', 251);
    memcpy(name + 251, ".c3d", 5); /* 255 bytes: NAME_MAX */
    snprintf(path, sizeof path, "%s/%s", fx.dir, name);
    CHECK_EQ_INT(save(&fx, path, 0), C3D_OK);
    CHECK(holds(path, fx.want, fx.want_n));
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 1);
    /* replaced again: its mode stays */
    REQUIRE(chmod(path, 0640) == 0);
    CHECK_EQ_INT(save(&fx, path, 0), C3D_OK);
    struct stat sb;
    CHECK(stat(path, &sb) == 0 && (sb.st_mode & 07777) == 0640);
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 1);
    teardown(&fx);
}

/* ---- signals -------------------------------------------------------------- */

typedef struct kill_plan {
    int sig;
    int calls;
} kill_plan;

/* A write hook that signals its own process in the middle of the save. */
static int64_t write_then_signal(void *ctx, int fd, const void *buf, size_t n)
{
    kill_plan *k = ctx;
    if (++k->calls == 2) raise(k->sig);
    if (n > 100) n = 100;
    return (int64_t)write(fd, buf, n);
}

/* In a child: save path with the write hook signalling sig; returns how the
 * child ended (the raw wait status). */
static int save_in_child(const fixture *fx, const char *path, int sig)
{
    pid_t pid = fork();
    if (pid == 0) {
        kill_plan k = {sig, 0};
        c3d_fs_ops fs;
        memset(&fs, 0, sizeof fs);
        fs.write = write_then_signal;
        fs.ctx = &k;
        c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
        c3d_status st = c3d__save_path_fs(fx->file, path, &o, &fs, NULL);
        _exit(st == C3D_OK ? 0 : 3);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) != pid) return -1;
    return status;
}

static void test_sigkill_leaves_nothing(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char path[4096], listing[1024];
    snprintf(path, sizeof path, "%s/target.c3d", fx.dir);
    REQUIRE(c3dgen_write_file(path, before, sizeof before) == 0);
    int status = save_in_child(&fx, path, SIGKILL);
    CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL, "the child was not killed");
    CHECK_MSG(holds(path, before, sizeof before), "the killed save changed the target");
    size_t n = wt_list_dir(fx.dir, listing, sizeof listing);
    CHECK_MSG(n == 1, "after SIGKILL the folder holds: %s", listing);
    /* SIGTERM during the save: it acts after the save (the temporary named
     * only at the end is renamed first) */
    status = save_in_child(&fx, path, SIGTERM);
    CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM, "SIGTERM did not end the child");
    n = wt_list_dir(fx.dir, listing, sizeof listing);
    CHECK_MSG(n == 1, "after SIGTERM the folder holds: %s", listing);
    teardown(&fx);
}

/* A named temporary (C3D_REPLACE_NAMED, the fallback where there is no
 * O_TMPFILE): SIGINT/SIGTERM/SIGHUP wait until it is renamed or removed. */
static void test_named_temporary_outlives_no_signal(test_ctx *t)
{
    static const int sigs[] = {SIGTERM, SIGINT, SIGHUP};
    fixture fx;
    REQUIRE(setup(t, &fx));
    char path[4096], listing[1024];
    snprintf(path, sizeof path, "%s/out.txt", fx.dir);
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        for (int commit = 0; commit < 2; commit++) {
            REQUIRE(c3dgen_write_file(path, before, sizeof before) == 0);
            pid_t pid = fork();
            if (pid == 0) {
                c3d_replacement *r = NULL;
                if (c3d_replace_begin(path, C3D_REPLACE_NAMED, &r, NULL) != C3D_OK) _exit(3);
                if (write(c3d_replace_fd(r), "new", 3) != 3) _exit(4);
                raise(sigs[i]); /* held: the temporary exists */
                if (commit)
                    c3d_replace_commit(r, NULL);
                else
                    c3d_replace_abort(r);
                _exit(5); /* not reached: the signal acts when released */
            }
            int status = 0;
            REQUIRE(pid > 0 && waitpid(pid, &status, 0) == pid);
            CHECK_MSG(WIFSIGNALED(status) && WTERMSIG(status) == sigs[i],
                      "signal %d: the child ended with status %d", sigs[i], status);
            size_t n = wt_list_dir(fx.dir, listing, sizeof listing);
            CHECK_MSG(n == 1, "signal %d, %s: the folder holds: %s", sigs[i],
                      commit ? "commit" : "abort", listing);
            CHECK(commit ? holds(path, "new", 3) : holds(path, before, sizeof before));
        }
    }
    teardown(&fx);
}

/* The public door gives what c3d_save_path gives, and abort leaves the
 * target as it was. */
static void test_replace_door(test_ctx *t)
{
    fixture fx;
    REQUIRE(setup(t, &fx));
    char path[4096], listing[1024];
    snprintf(path, sizeof path, "%s/out.csv", fx.dir);
    REQUIRE(c3dgen_write_file(path, before, sizeof before) == 0);
    c3d_replacement *r = NULL;
    REQUIRE(c3d_replace_begin(path, 0, &r, NULL) == C3D_OK);
    CHECK(write(c3d_replace_fd(r), "abc", 3) == 3);
    CHECK(c3d_replace_write_path(r) != NULL);
    c3d_replace_abort(r);
    CHECK(holds(path, before, sizeof before));
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 1);
    REQUIRE(c3d_replace_begin(path, 0, &r, NULL) == C3D_OK);
    CHECK(write(c3d_replace_fd(r), "abc", 3) == 3);
    CHECK_EQ_INT(c3d_replace_commit(r, NULL), C3D_OK);
    CHECK(holds(path, "abc", 3));
    CHECK_EQ_UINT(wt_list_dir(fx.dir, listing, sizeof listing), 1);
    CHECK_EQ_INT(c3d_replace_begin(NULL, 0, &r, NULL), C3D_ERR_INVALID_ARG);
    teardown(&fx);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_symlinks_followed);
    TEST_RUN(&t, test_special_files_written_straight);
    TEST_RUN(&t, test_hard_links_refused);
    TEST_RUN(&t, test_long_name_and_mode);
    TEST_RUN(&t, test_sigkill_leaves_nothing);
    TEST_RUN(&t, test_named_temporary_outlives_no_signal);
    TEST_RUN(&t, test_replace_door);
    return test_finish(&t);
}
