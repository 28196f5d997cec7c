/* Saving: to memory, to a sequential writer, and atomically to a path. */
#include "c3d_internal.h"

#include <string.h>

static c3d_status serialize(const c3d_file *f, const c3d_save_options *o, c3d_outbuf *out,
                            c3d_error *err)
{
    out->al = &f->al;
    out->st = C3D_OK;
    c3d_status st = c3d__serialize(f, o, out, err);
    if (st != C3D_OK) {
        c3d__handout_free(out->p);
        out->p = NULL;
    }
    return st;
}

c3d_status c3d_save_memory(const c3d_file *f, const c3d_save_options *o, void **out, size_t *size,
                           c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !out || !size) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    c3d_outbuf b = {0};
    c3d_status st = serialize(f, o, &b, err);
    if (st != C3D_OK) return st;
    *out = b.p;
    *size = b.len;
    return C3D_OK;
}

c3d_status c3d_save_io(const c3d_file *f, const c3d_writer *w, const c3d_save_options *o,
                       c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !w || !w->write) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    c3d_outbuf b = {0};
    c3d_status st = serialize(f, o, &b, err);
    if (st != C3D_OK) return st;
    size_t done = 0;
    while (done < b.len && st == C3D_OK) {
        int64_t r = w->write(w->ctx, b.p + done, b.len - done);
        if (r <= 0 || (uint64_t)r > b.len - done)
            st = c3d__fail(err, C3D_ERR_IO, "write callback failed", done, NULL);
        else
            done += (size_t)r;
    }
    c3d__handout_free(b.p);
    return st;
}

/* ---- to a path: replace.c does the file system's part ------------------ */

static c3d_status write_all(const c3d_fs_ops *fs, int fd, const uint8_t *p, size_t n)
{
    while (n) {
        int64_t r = fs->write(fs->ctx, fd, p, n);
        if (r <= 0 || (uint64_t)r > n) return C3D_ERR_IO;
        p += r;
        n -= (size_t)r;
    }
    return C3D_OK;
}

c3d_status c3d_save_path(const c3d_file *f, const char *path, const c3d_save_options *o,
                         c3d_error *err)
{
    return c3d__save_path_fs(f, path, o, NULL, err);
}

c3d_status c3d__save_path_fs(const c3d_file *f, const char *path, const c3d_save_options *o,
                             const c3d_fs_ops *fs, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) return c3d__options_error(err);
    if (!f || !path || !path[0]) return c3d__fail(err, C3D_ERR_INVALID_ARG, NULL, 0, NULL);
    c3d_outbuf b = {0};
    c3d_status st =
        serialize(f, o, &b, err); /* encoding errors happen before any file is touched */
    if (st != C3D_OK) return st;
    c3d_replacement *r = NULL;
    st = c3d__replace_begin(&f->al, fs, path, o ? o->flags : 0u, &r, err);
    if (st == C3D_OK) {
        if (write_all(c3d__replace_fs(r), c3d__replace_fd(r), b.p, b.len) != C3D_OK) {
            c3d__replace_abort(r);
            st = c3d__fail(err, C3D_ERR_IO, "writing the temporary file failed", 0, NULL);
        } else {
            st = c3d__replace_commit(r, err);
        }
    }
    c3d__handout_free(b.p);
    return st;
}
