/* c3dtool's text outputs (exports, plots) written through the library's
 * safe replacement (c3d_replace_*): a temporary file beside the target,
 * flushed, synced and renamed over it; a special file (device, FIFO,
 * /dev/stdout) written straight to; "-" is standard output. */
#define _POSIX_C_SOURCE 200809L /* fdopen, dup */
#include "cli.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int cli_output_open(cli_output *o, const char *path, unsigned flags)
{
    c3d_error err;
    c3d_status st;
    int fd;

    o->fp = NULL;
    o->path = path;
    o->replacement = NULL;
    if (strcmp(path, "-") == 0) {
        o->fp = stdout;
        return CLI_OK;
    }
    memset(&err, 0, sizeof err);
    st = c3d_replace_begin(path, flags, &o->replacement, &err);
    if (st != C3D_OK) return cli_save_error(path, st, &err);
    /* the stream gets its own descriptor: the replacement's stays open
     * for the fsync and the rename */
    fd = dup(c3d_replace_fd(o->replacement));
    o->fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (o->fp == NULL) {
        int e = errno;
        if (fd >= 0) close(fd);
        c3d_replace_abort(o->replacement);
        o->replacement = NULL;
        return cli_file_error(path, 0, "cannot write: %s", strerror(e));
    }
    return CLI_OK;
}

void cli_output_abort(cli_output *o)
{
    if (o->fp != NULL && o->fp != stdout) fclose(o->fp);
    c3d_replace_abort(o->replacement);
    o->fp = NULL;
    o->replacement = NULL;
}

int cli_output_commit(cli_output *o)
{
    c3d_error err;
    c3d_status st;
    int e = 0;

    if (fflush(o->fp) != 0 || ferror(o->fp)) e = errno ? errno : EIO;
    if (o->fp == stdout) {
        o->fp = NULL;
        return e ? cli_file_error(o->path, 0, "cannot write: %s", strerror(e)) : CLI_OK;
    }
    if (fclose(o->fp) != 0 && e == 0) e = errno ? errno : EIO;
    o->fp = NULL;
    if (e != 0) {
        cli_output_abort(o);
        return cli_file_error(o->path, 0,
                              "cannot write: writing the "
                              "temporary file failed: %s",
                              strerror(e));
    }
    memset(&err, 0, sizeof err);
    st = c3d_replace_commit(o->replacement, &err);
    o->replacement = NULL;
    if (st != C3D_OK) return cli_save_error(o->path, st, &err);
    return CLI_OK;
}
