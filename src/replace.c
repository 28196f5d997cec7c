/* Replacing a file without damaging what is not ours: symlinks followed to
 * the file they name, special files (devices, FIFOs, descriptor paths)
 * written straight to, hard links refused unless asked, the new contents
 * in an unnamed temporary file (Linux O_TMPFILE) named only for the final
 * rename, or else in a named one with SIGINT/SIGTERM/SIGHUP held back until
 * it is renamed or removed. */
#if defined(__linux__)
#define _GNU_SOURCE /* O_TMPFILE, AT_EMPTY_PATH */
#endif
#include "c3d_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef NAME_MAX
#define NAME_MAX 255
#endif
/* POSIX's minimum for symlink hops (SYMLOOP_MAX); Linux stops at 40. */
#define MAX_LINK_HOPS 40
/* The temporary's name: a prefix of the target's, ".tmp-" and 6 letters. */
#define TEMP_SUFFIX     ".tmp-XXXXXX"
#define TEMP_SUFFIX_LEN (sizeof TEMP_SUFFIX - 1)

enum replace_kind {
    REPLACE_SPECIAL, /* written straight to the target */
    REPLACE_UNNAMED, /* O_TMPFILE, linked under temp only to be renamed */
    REPLACE_NAMED    /* temp from the start */
};

struct c3d_replacement {
    c3d_alloc al;
    c3d_fs_ops fs;
    enum replace_kind kind;
    int fd;
    char *target;     /* the file replaced: every symlink followed */
    char *dir;        /* target's folder */
    char *temp;       /* the temporary's name (a template until it has one) */
    bool temp_named;  /* temp exists in the folder */
    char fd_path[32]; /* "/proc/self/fd/N" for an unnamed temporary */
    bool signals_held;
    sigset_t old_mask;
};

/* ---- the operating system's calls (c3d_fs_ops defaults) ------------------ */

/* Like mkstemp, but created with mode 0666 so that the umask applies, as it
 * would to any new file. */
static int sys_open_temp(void *ctx, char *tmpl)
{
    (void)ctx;
    size_t n = strlen(tmpl);
    if (n < 6) return -1;
    static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
    uint64_t seed = (uint64_t)getpid() * 2654435761u ^ (uint64_t)(uintptr_t)tmpl;
    for (int attempt = 0; attempt < 100; attempt++) {
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        uint64_t r = seed ^ ((uint64_t)ts.tv_nsec << 7) ^ (uint64_t)attempt * 0x9E3779B97F4A7C15ull;
        for (size_t i = n - 6; i < n; i++, r /= 36) tmpl[i] = digits[r % 36];
        int fd = open(tmpl, O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY, 0666);
        if (fd >= 0 || errno != EEXIST) return fd;
    }
    return -1;
}
static int64_t sys_write(void *ctx, int fd, const void *buf, size_t n)
{
    (void)ctx;
    ssize_t r;
    do r = write(fd, buf, n);
    while (r < 0 && errno == EINTR);
    return r;
}
static int sys_fsync(void *ctx, int fd)
{
    (void)ctx;
    return fsync(fd);
}
static int sys_close(void *ctx, int fd)
{
    (void)ctx;
    return close(fd);
}
static int sys_rename(void *ctx, const char *a, const char *b)
{
    (void)ctx;
    return rename(a, b);
}
static int sys_unlink(void *ctx, const char *p)
{
    (void)ctx;
    return unlink(p);
}

static c3d_fs_ops resolve_fs(const c3d_fs_ops *user)
{
    c3d_fs_ops fs = {sys_open_temp, sys_write, sys_fsync, sys_close, sys_rename, sys_unlink, NULL};
    if (!user) return fs;
    fs.ctx = user->ctx;
    if (user->open_temp) fs.open_temp = user->open_temp;
    if (user->write) fs.write = user->write;
    if (user->fsync) fs.fsync = user->fsync;
    if (user->close) fs.close = user->close;
    if (user->rename) fs.rename = user->rename;
    if (user->unlink) fs.unlink = user->unlink;
    return fs;
}

/* ---- paths -------------------------------------------------------------- */

/* Length of the folder part of path ("" for a bare name). */
static size_t folder_length(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? (size_t)(slash - path) + 1u : 0u;
}

/* A copy of path's folder ("." for a bare name, "/" for the root). */
static char *folder_of(const c3d_alloc *al, const char *path)
{
    size_t n = folder_length(path);
    if (n == 0) return c3d__strndup(al, ".", 1);
    return c3d__strndup(al, path, n > 1 ? n - 1 : 1);
}

/* The file path names once every symlink is followed (the last link's
 * destination when it dangles: a new file is made there).  *through_proc
 * is set when a hop goes through /proc (/dev/stdout, /dev/fd/N): such
 * magic links name descriptors, not paths to rename over. */
static c3d_status follow_links(const c3d_alloc *al, const char *path, char **out,
                               bool *through_proc)
{
    char *cur = c3d__strndup(al, path, strlen(path));
    if (!cur) return C3D_ERR_NOMEM;
    *through_proc = strncmp(path, "/proc/", 6) == 0;
    for (int hop = 0;; hop++) {
        struct stat sb;
        if (lstat(cur, &sb) != 0 || !S_ISLNK(sb.st_mode)) break;
        if (hop == MAX_LINK_HOPS) {
            c3d__free(al, cur);
            return C3D_ERR_IO;
        }
        size_t room = sb.st_size > 0 ? (size_t)sb.st_size + 1u : (size_t)PATH_MAX;
        char *dest = c3d__malloc(al, room);
        if (!dest) {
            c3d__free(al, cur);
            return C3D_ERR_NOMEM;
        }
        ssize_t got = readlink(cur, dest, room);
        if (got < 0 || (size_t)got >= room) { /* gone or grown meanwhile */
            c3d__free(al, dest);
            break;
        }
        dest[got] = '\0';
        size_t keep = dest[0] == '/' ? 0 : folder_length(cur), len = (size_t)got, total;
        char *next = c3d__add_size(keep, len, &total) && c3d__add_size(total, 1, &total)
                         ? c3d__malloc(al, total)
                         : NULL;
        if (!next) {
            c3d__free(al, dest);
            c3d__free(al, cur);
            return C3D_ERR_NOMEM;
        }
        memcpy(next, cur, keep);
        memcpy(next + keep, dest, len + 1u);
        c3d__free(al, dest);
        c3d__free(al, cur);
        cur = next;
        if (strncmp(cur, "/proc/", 6) == 0) *through_proc = true;
    }
    *out = cur;
    return C3D_OK;
}

/* "FOLDER/NAME.tmp-XXXXXX" with NAME cut so that the whole last component
 * fits NAME_MAX: a valid target name of 255 bytes still gets a temporary. */
static char *temp_template(const c3d_alloc *al, const char *target)
{
    size_t dir = folder_length(target), base = strlen(target) - dir;
    if (base > NAME_MAX - TEMP_SUFFIX_LEN) base = NAME_MAX - TEMP_SUFFIX_LEN;
    char *t = c3d__malloc(al, dir + base + TEMP_SUFFIX_LEN + 1u);
    if (!t) return NULL;
    memcpy(t, target, dir + base);
    memcpy(t + dir + base, TEMP_SUFFIX, TEMP_SUFFIX_LEN + 1u);
    return t;
}

/* ---- signals ------------------------------------------------------------ */

/* While a named temporary exists, the signals that end a program by
 * default wait: the temporary is renamed or removed before they act. */
static void hold_signals(c3d_replacement *r)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    r->signals_held = pthread_sigmask(SIG_BLOCK, &set, &r->old_mask) == 0;
}

static void release_signals(c3d_replacement *r)
{
    if (r->signals_held) pthread_sigmask(SIG_SETMASK, &r->old_mask, NULL);
    r->signals_held = false;
}

/* ---- the temporary ------------------------------------------------------ */

/* A replaced file keeps its owner (where permitted) and permissions. */
static void keep_owner_and_mode(int fd, const struct stat *old)
{
    if (fchown(fd, old->st_uid, old->st_gid) != 0) errno = 0; /* not permitted: it stays ours */
    (void)fchmod(fd, old->st_mode & 07777);
}

#if defined(__linux__) && defined(O_TMPFILE)
/* An unnamed file in the target's folder: nothing is left behind even on
 * SIGKILL.  Needs /proc to be named later (linkat through the fd link). */
static int open_unnamed(c3d_replacement *r)
{
    if (access("/proc/self/fd", X_OK) != 0) return -1;
    int fd = open(r->dir, O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    if (fd >= 0) snprintf(r->fd_path, sizeof r->fd_path, "/proc/self/fd/%d", fd);
    return fd;
}

/* Gives the unnamed temporary a name beside the target, for the rename. */
static int name_unnamed(c3d_replacement *r)
{
    char *t = r->temp;
    size_t n = strlen(t);
    for (unsigned attempt = 0; attempt < 100; attempt++) {
        uint64_t v =
            ((uint64_t)getpid() << 20) ^ (uint64_t)(uintptr_t)r ^ attempt * 0x9E3779B97F4A7C15ull;
        static const char digits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
        for (size_t i = n - 6; i < n; i++, v /= 36) t[i] = digits[v % 36];
        if (linkat(AT_FDCWD, r->fd_path, AT_FDCWD, t, AT_SYMLINK_FOLLOW) == 0) {
            r->temp_named = true;
            return 0;
        }
        if (errno != EEXIST) break;
    }
    return -1;
}
#else
static int open_unnamed(c3d_replacement *r)
{
    (void)r;
    return -1;
}
static int name_unnamed(c3d_replacement *r)
{
    (void)r;
    return -1;
}
#endif

static int open_named(c3d_replacement *r)
{
    hold_signals(r);
    int fd = r->fs.open_temp(r->fs.ctx, r->temp);
    if (fd < 0)
        release_signals(r);
    else
        r->temp_named = true;
    return fd;
}

/* ---- begin, commit, abort ----------------------------------------------- */

static c3d_status fail_begin(c3d_replacement *r, c3d_error *err, c3d_status st, const char *msg)
{
    c3d__free(&r->al, r->dir);
    c3d__free(&r->al, r->temp);
    c3d__free(&r->al, r->target);
    c3d__free(&r->al, r);
    return c3d__fail(err, st, msg, 0, NULL);
}

/* A special file (device, FIFO, a descriptor path) is written as it is. */
static c3d_status open_special(c3d_replacement *r, const char *path, bool truncate, c3d_error *err)
{
    int flags = O_WRONLY | O_NOCTTY | O_CLOEXEC | (truncate ? O_TRUNC : 0);
    r->fd = open(path, flags); /* path, not target: a magic link names no path */
    if (r->fd < 0) return fail_begin(r, err, C3D_ERR_IO, "cannot open the target for writing");
    char *as_given = c3d__strndup(&r->al, path, strlen(path));
    if (!as_given) {
        close(r->fd);
        return fail_begin(r, err, C3D_ERR_NOMEM, NULL);
    }
    c3d__free(&r->al, r->target);
    r->target = as_given;
    r->kind = REPLACE_SPECIAL;
    return C3D_OK;
}

c3d_status c3d__replace_begin(const c3d_alloc *al, const c3d_fs_ops *user_fs, const char *path,
                              unsigned flags, c3d_replacement **out, c3d_error *err)
{
    *out = NULL;
    c3d_replacement *r = c3d__calloc(al, 1, sizeof *r);
    if (!r) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    r->al = *al;
    r->fs = resolve_fs(user_fs);
    r->fd = -1;
    bool through_proc = false;
    c3d_status st = follow_links(al, path, &r->target, &through_proc);
    if (st != C3D_OK) {
        c3d__free(al, r);
        return c3d__fail(err, st, st == C3D_ERR_IO ? "too many levels of symbolic links" : NULL, 0,
                         NULL);
    }
    struct stat sb;
    bool exists = stat(path, &sb) == 0;
    if (exists && S_ISDIR(sb.st_mode))
        return fail_begin(r, err, C3D_ERR_IO, "the target is a folder");
    if (exists && (!S_ISREG(sb.st_mode) || through_proc)) {
        st = open_special(r, path, S_ISREG(sb.st_mode), err);
        if (st == C3D_OK) *out = r;
        return st;
    }
    if (exists && sb.st_nlink > 1 && !(flags & C3D_SAVE_BREAK_LINKS))
        return fail_begin(r, err, C3D_ERR_LINKED, NULL);
    r->dir = folder_of(al, r->target);
    r->temp = temp_template(al, r->target);
    if (!r->dir || !r->temp) return fail_begin(r, err, C3D_ERR_NOMEM, NULL);
    bool own_temp = (!user_fs || !user_fs->open_temp) && !(flags & C3D_REPLACE_NAMED);
    r->kind = REPLACE_UNNAMED;
    r->fd = own_temp ? open_unnamed(r) : -1;
    if (r->fd < 0) {
        r->kind = REPLACE_NAMED;
        r->fd = open_named(r);
    }
    if (r->fd < 0)
        return fail_begin(r, err, C3D_ERR_IO, "cannot create a temporary file beside the target");
    if (exists) keep_owner_and_mode(r->fd, &sb);
    *out = r;
    return C3D_OK;
}

int c3d__replace_fd(const c3d_replacement *r)
{
    return r->fd;
}

const c3d_fs_ops *c3d__replace_fs(const c3d_replacement *r)
{
    return &r->fs;
}

/* The directory entry of the rename is durable only once the folder is. */
static void sync_folder(const c3d_replacement *r)
{
    int fd = open(r->dir, O_RDONLY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

static void release(c3d_replacement *r)
{
    release_signals(r);
    c3d__free(&r->al, r->dir);
    c3d__free(&r->al, r->temp);
    c3d__free(&r->al, r->target);
    c3d__free(&r->al, r);
}

void c3d__replace_abort(c3d_replacement *r)
{
    if (!r) return;
    if (r->fd >= 0) r->fs.close(r->fs.ctx, r->fd);
    if (r->temp_named) r->fs.unlink(r->fs.ctx, r->temp);
    release(r);
}

c3d_status c3d__replace_commit(c3d_replacement *r, c3d_error *err)
{
    const char *msg = NULL;
    if (r->kind == REPLACE_SPECIAL) {
        if (r->fs.close(r->fs.ctx, r->fd) != 0) msg = "closing the target failed";
        r->fd = -1;
        release(r);
        return msg ? c3d__fail(err, C3D_ERR_IO, msg, 0, NULL) : C3D_OK;
    }
    if (r->fs.fsync(r->fs.ctx, r->fd) != 0) msg = "flushing the temporary file failed";
    if (!msg && r->kind == REPLACE_UNNAMED) {
        hold_signals(r); /* the name exists from here to the rename */
        if (name_unnamed(r) != 0) msg = "cannot name the temporary file beside the target";
    }
    if (r->fs.close(r->fs.ctx, r->fd) != 0 && !msg) msg = "closing the temporary file failed";
    r->fd = -1;
    if (!msg && r->fs.rename(r->fs.ctx, r->temp, r->target) != 0)
        msg = "renaming the temporary file over the target failed";
    if (msg) {
        if (r->temp_named) r->fs.unlink(r->fs.ctx, r->temp);
    } else {
        sync_folder(r);
    }
    release(r);
    return msg ? c3d__fail(err, C3D_ERR_IO, msg, 0, NULL) : C3D_OK;
}

/* ---- public doors ------------------------------------------------------- */

c3d_status c3d_replace_begin(const char *path, unsigned flags, c3d_replacement **out,
                             c3d_error *err)
{
    if (!path || !path[0] || !out) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    c3d_alloc al;
    c3d__alloc_init(&al, NULL);
    return c3d__replace_begin(&al, NULL, path, flags, out, err);
}

int c3d_replace_fd(const c3d_replacement *r)
{
    return r ? r->fd : -1;
}

const char *c3d_replace_write_path(const c3d_replacement *r)
{
    if (!r) return NULL;
    if (r->kind == REPLACE_SPECIAL) return r->target;
    return r->kind == REPLACE_UNNAMED ? r->fd_path : r->temp;
}

c3d_status c3d_replace_commit(c3d_replacement *r, c3d_error *err)
{
    if (!r) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    return c3d__replace_commit(r, err);
}

void c3d_replace_abort(c3d_replacement *r)
{
    c3d__replace_abort(r);
}
