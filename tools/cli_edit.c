/* The writing commands' policy: --break-links, and the advisory lock that
 * serialises in-place edits of one file (--no-wait). */
#define _POSIX_C_SOURCE 200809L
#define _DEFAULT_SOURCE /* flock */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

unsigned cli_save_flags(const cli_parsed *args)
{
    return cli_value(args, "--break-links") != NULL ? C3D_SAVE_BREAK_LINKS : 0u;
}

int cli_save_for(const cli_parsed *args, const c3d_file *file, const char *path,
                 const c3d_save_options *options)
{
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    if (options != NULL) o = *options;
    o.flags |= cli_save_flags(args);
    return cli_save(file, path, &o);
}

static int same_file(const struct stat *a, const struct stat *b)
{
    return a->st_dev == b->st_dev && a->st_ino == b->st_ino;
}

/* Out names the file in names (both existing, symlinks followed). */
static int is_in_place(const char *in, const char *out)
{
    struct stat a, b;
    if (out == NULL) return 1;
    return stat(in, &a) == 0 && stat(out, &b) == 0 && same_file(&a, &b);
}

int cli_lock_edit(cli_edit_lock *lock, const cli_parsed *args, const char *in, const char *out)
{
    int how = LOCK_EX;

    lock->fd = -1;
    if (!is_in_place(in, out)) return CLI_OK;
    if (cli_value(args, "--no-wait") != NULL) how |= LOCK_NB;
    for (;;) {
        struct stat held, now;
        int fd = open(in, O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
        int r;
        if (fd < 0) return CLI_OK; /* the open that follows says why */
        do r = flock(fd, how);
        while (r != 0 && errno == EINTR);
        if (r != 0) {
            int e = errno;
            close(fd);
            if (e == EWOULDBLOCK)
                return cli_file_error(in, 0,
                                      "another edit of this file is "
                                      "under way (--no-wait)");
            return CLI_OK; /* no locks on this file system: edit unlocked */
        }
        /* The editor before us replaced the file: lock the new one. */
        if (fstat(fd, &held) == 0 && stat(in, &now) == 0 && same_file(&held, &now)) {
            lock->fd = fd;
            return CLI_OK;
        }
        close(fd);
    }
}

void cli_unlock_edit(cli_edit_lock *lock)
{
    if (lock->fd >= 0) close(lock->fd); /* releases the lock */
    lock->fd = -1;
}
