/* Byte sources: a memory span (a caller's buffer or a file read whole), a
 * file read with pread, or caller callbacks.
 * The parser asks for views of byte ranges; every range is checked against
 * the file length before a byte is touched. */
#include "c3d_internal.h"

#include <errno.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

static c3d_status read_exact(const c3d_io *io, uint64_t off, uint8_t *buf, size_t n)
{
    if (io->seek(io->ctx, off) != 0) return C3D_ERR_IO;
    size_t got = 0;
    while (got < n) {
        int64_t r = io->read(io->ctx, buf + got, n - got);
        if (r < 0) return C3D_ERR_IO;
        if (r == 0) return C3D_ERR_TRUNCATED;
        if ((uint64_t)r > n - got) return C3D_ERR_IO; /* callback overran the buffer */
        got += (size_t)r;
    }
    return C3D_OK;
}

/* pread until n bytes came or the file ends (it may have shrunk). */
static c3d_status pread_exact(int fd, uint64_t off, uint8_t *buf, size_t n)
{
    size_t got = 0;
    while (got < n) {
        if (off + got > (uint64_t)INT64_MAX) return C3D_ERR_IO;
        ssize_t r = pread(fd, buf + got, n - got, (off_t)(off + got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) return C3D_ERR_IO;
        if (r == 0) return C3D_ERR_TRUNCATED;
        got += (size_t)r;
    }
    return C3D_OK;
}

c3d_status c3d__source_read(const c3d_source *src, uint64_t off, size_t n, uint8_t *buf,
                            const uint8_t **out)
{
    if (off > src->size || n > src->size - off) return C3D_ERR_TRUNCATED;
    if (src->mem) {
        *out = src->mem + off;
        return C3D_OK;
    }
    c3d_status st =
        src->fd >= 0 ? pread_exact(src->fd, off, buf, n) : read_exact(src->io, off, buf, n);
    if (st != C3D_OK) return st;
    *out = buf;
    return C3D_OK;
}

c3d_status c3d__source_view(c3d_source *src, uint64_t off, size_t n, const uint8_t **out)
{
    if (off > src->size || n > src->size - off) return C3D_ERR_TRUNCATED;
    if (src->mem) {
        *out = src->mem + off;
        return C3D_OK;
    }
    if (n > src->scratch_cap) {
        uint8_t *p = c3d__realloc(src->al, src->scratch, n);
        if (!p) return C3D_ERR_NOMEM;
        src->scratch = p;
        src->scratch_cap = n;
    }
    return c3d__source_read(src, off, n, src->scratch, out);
}

void c3d__source_release(c3d_source *src)
{
    c3d__free(src->al, src->scratch);
    src->scratch = NULL;
    src->scratch_cap = 0;
}

/* Reads a file that cannot be pread (a pipe) whole into memory. */
c3d_status c3d__slurp_fd(int fd, const c3d_alloc *al, uint8_t **buf, size_t *len)
{
    size_t cap = (size_t)1 << 16, n = 0;
    uint8_t *b = c3d__malloc(al, cap);
    if (!b) return C3D_ERR_NOMEM;
    for (;;) {
        if (n == cap) {
            uint8_t *nb = cap <= SIZE_MAX / 2 ? c3d__realloc(al, b, cap * 2) : NULL;
            if (!nb) {
                c3d__free(al, b);
                return C3D_ERR_NOMEM;
            }
            b = nb;
            cap *= 2;
        }
        ssize_t r = read(fd, b + n, cap - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            int e = errno; /* the caller reports it */
            c3d__free(al, b);
            errno = e;
            return C3D_ERR_IO;
        }
        if (r == 0) break;
        n += (size_t)r;
    }
    *buf = b;
    *len = n;
    return C3D_OK;
}
