/* Streams: the header and parameters parsed once by the open core (as a
 * parameters-only handle), then frames decoded on request by the frame
 * decoder (decode.c), reading only the bytes a request needs. */
#include "c3d_internal.h"
#include "decode.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Read-ahead window for path and callback streams: small enough to stay
 * in a core's cache with the caller's buffers between two reads (a 128 MB
 * float file streamed frame by frame: 16.0 ms with 256 KiB, 20.8 with
 * 1 MiB). */
#define WINDOW_BYTES ((size_t)256 << 10)
/* Between the spans of two frames a request needs, a gap at least this
 * large is skipped (one read per frame) rather than read through: a read
 * costs about as much as copying some tens of kilobytes. */
#define SKIP_GAP ((size_t)64 << 10)

struct c3d_stream {
    c3d_alloc al;
    c3d_file *file; /* parameters-only handle */
    c3d_source src;
    c3d_io io;      /* the caller's callbacks, kept */
    int fd;         /* owned (path door), or -1 */
    uint8_t *owned; /* a pipe read whole (path door), or NULL */
    c3d_codec codec;
    uint8_t *scratch;
    size_t scratch_cap;
    uint8_t *window;
    size_t window_cap;
    uint64_t win_off; /* file bytes [win_off, win_off + win_len) */
    size_t win_len;
};

static void stream_free(c3d_stream *s)
{
    c3d_alloc al = s->al;
    c3d_close(s->file);
    if (s->fd >= 0) close(s->fd);
    c3d__free(&al, s->owned);
    c3d__free(&al, s->scratch);
    c3d__free(&al, s->window);
    c3d__free(&al, s);
}

void c3d_stream_close(c3d_stream *s)
{
    if (s) stream_free(s);
}

static c3d_stream *stream_new(const c3d_open_options *opt)
{
    c3d_alloc al;
    c3d__alloc_init(&al, opt ? opt->allocator : NULL);
    c3d_stream *s = c3d__calloc(&al, 1, sizeof *s);
    if (!s) return NULL;
    s->al = al;
    s->fd = -1;
    s->src.fd = -1;
    s->src.al = &s->al;
    return s;
}

/* Parses the header and parameters from s->src and sets up the decoder. */
static c3d_status stream_start(c3d_stream **out, c3d_stream *s, const c3d_open_options *opt,
                               c3d_error *err)
{
    c3d_status st = c3d__open_params(&s->file, &s->src, opt, err);
    if (st != C3D_OK) {
        stream_free(s);
        return st;
    }
    s->src.al = &s->al; /* the open core pointed it at the handle's copy */
    c3d__codec_init(&s->codec, s->file);
    s->codec.prefetch = s->src.mem != NULL; /* the caller's bytes, not a window just read */
    s->scratch_cap = c3d__decode_scratch_size(&s->codec);
    s->scratch = c3d__malloc(&s->al, s->scratch_cap);
    if (!s->scratch) {
        stream_free(s);
        return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    }
    *out = s;
    return C3D_OK;
}

c3d_status c3d_stream_open_memory(c3d_stream **out, const void *data, size_t size,
                                  const c3d_open_options *opt, c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    if (!out || (!data && size))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL stream pointer or buffer", 0, NULL);
    *out = NULL;
    c3d_stream *s = stream_new(opt);
    if (!s) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    s->src.mem = data;
    s->src.size = size;
    return stream_start(out, s, opt, err);
}

c3d_status c3d_stream_open_io(c3d_stream **out, const c3d_io *io, const c3d_open_options *opt,
                              c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    if (!out || !io || !io->read || !io->seek || !io->size)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL stream pointer or incomplete callbacks", 0,
                         NULL);
    *out = NULL;
    int64_t size = io->size(io->ctx);
    if (size < 0) return c3d__fail(err, C3D_ERR_IO, "size callback failed", 0, NULL);
    c3d_stream *s = stream_new(opt);
    if (!s) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    s->io = *io;
    s->src.io = &s->io;
    s->src.size = (uint64_t)size;
    return stream_start(out, s, opt, err);
}

c3d_status c3d_stream_open_path(c3d_stream **out, const char *path, const c3d_open_options *opt,
                                c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    if (!out || !path)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL stream pointer or path", 0, NULL);
    *out = NULL;
    c3d_stream *s = stream_new(opt);
    if (!s) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    s->fd = open(path, O_RDONLY);
    if (s->fd < 0) {
        int e = errno;
        stream_free(s);
        return c3d__fail_errno(err, "cannot open the file", e);
    }
    struct stat sb;
    bool have_stat = fstat(s->fd, &sb) == 0;
    if (have_stat && S_ISDIR(sb.st_mode)) {
        stream_free(s); /* closes s->fd */
        return c3d__fail_errno(err, "cannot open the file", EISDIR);
    }
    if (have_stat && S_ISREG(sb.st_mode) && sb.st_size > 0) {
        s->src.fd = s->fd;
        s->src.size = (uint64_t)sb.st_size;
    } else {
        size_t len = 0;
        c3d_status st = c3d__slurp_fd(s->fd, &s->al, &s->owned, &len);
        int read_errno = errno;
        close(s->fd);
        s->fd = -1;
        if (st != C3D_OK) {
            stream_free(s);
            return st == C3D_ERR_IO ? c3d__fail_errno(err, "cannot read the file", read_errno)
                                    : c3d__fail(err, st, "cannot read the file", 0, NULL);
        }
        s->src.mem = s->owned;
        s->src.size = len;
    }
    return stream_start(out, s, opt, err);
}

c3d_status c3d_stream_info(const c3d_stream *s, c3d_info *info)
{
    if (!s) return C3D_ERR_INVALID_ARG;
    return c3d_file_info(s->file, info);
}

const c3d_file *c3d_stream_file(const c3d_stream *s)
{
    return s ? s->file : NULL;
}

/* ---- reading ---------------------------------------------------------------- */

static bool in_range(const uint32_t *idx, size_t n, uint32_t limit)
{
    for (size_t i = 0; i < n; i++)
        if (idx[i] >= limit) return false;
    return true;
}

/* dst advanced by k frames. */
static c3d_frames_dst advance(const c3d_frames_dst *d, size_t k, size_t np, size_t rows_nc)
{
    c3d_frames_dst a = *d;
    if (a.xyz) a.xyz += 3 * k * np;
    if (a.residual) a.residual += k * np;
    if (a.cameras) a.cameras += k * np;
    if (a.word4) a.word4 += k * np;
    if (a.analog_raw) a.analog_raw += k * rows_nc;
    if (a.analog_phys) a.analog_phys += k * rows_nc;
    return a;
}

static c3d_status ensure_window(c3d_stream *s, size_t need)
{
    if (s->window_cap >= need) return C3D_OK;
    size_t cap = need > WINDOW_BYTES ? need : WINDOW_BYTES;
    uint8_t *w = c3d__realloc(&s->al, s->window, cap);
    if (!w) return C3D_ERR_NOMEM;
    s->window = w;
    s->window_cap = cap;
    s->win_len = 0;
    return C3D_OK;
}

/* Reading through (the gaps are small): whole runs of frames through the
 * read-ahead window, which serves frame-by-frame reading from memory. */
static c3d_status read_through(c3d_stream *s, uint64_t first, size_t n, size_t lo, size_t hi,
                               const c3d_frames_dst *d, size_t np, size_t rows_nc)
{
    const c3d_file *f = s->file;
    size_t fb = f->frame_bytes;
    uint64_t data_end = f->data_offset + (uint64_t)f->info.frames * fb;
    c3d_status st = ensure_window(s, hi - lo);
    if (st != C3D_OK) return st;
    for (size_t k = 0; k < n;) {
        uint64_t start = f->data_offset + (first + k) * fb + lo;
        if (!(start >= s->win_off && start + (hi - lo) <= s->win_off + s->win_len)) {
            size_t len =
                data_end - start < s->window_cap ? (size_t)(data_end - start) : s->window_cap;
            const uint8_t *b;
            s->win_len = 0;
            st = c3d__source_read(&s->src, start, len, s->window, &b);
            if (st != C3D_OK) return st;
            s->win_off = start;
            s->win_len = len;
        }
        /* frames of the request wholly in the window */
        size_t room = s->win_len - (size_t)(start - s->win_off), m = 1;
        if (room >= hi - lo) m = 1 + (room - (hi - lo)) / fb;
        if (m > n - k) m = n - k;
        c3d_frames_dst dk = advance(d, k, np, rows_nc);
        c3d_tally t = {0, false};
        c3d__decode_frames(&s->codec, s->window + (start - s->win_off), m, fb, lo, &dk, &t,
                           s->scratch);
        k += m;
    }
    return C3D_OK;
}

/* Skipping the gaps: each frame's span read on its own. */
static c3d_status read_spans(c3d_stream *s, uint64_t first, size_t n, size_t lo, size_t hi,
                             const c3d_frames_dst *d, size_t np, size_t rows_nc)
{
    const c3d_file *f = s->file;
    size_t span = hi - lo, per = WINDOW_BYTES / span ? WINDOW_BYTES / span : 1;
    c3d_status st = ensure_window(s, per * span);
    if (st != C3D_OK) return st;
    s->win_len = 0; /* the window holds spans, not a run of the file */
    for (size_t k = 0; k < n; k += per) {
        size_t m = n - k < per ? n - k : per;
        for (size_t j = 0; j < m; j++) {
            const uint8_t *b;
            uint64_t off = f->data_offset + (first + k + j) * f->frame_bytes + lo;
            st = c3d__source_read(&s->src, off, span, s->window + j * span, &b);
            if (st != C3D_OK) return st;
        }
        c3d_frames_dst dk = advance(d, k, np, rows_nc);
        c3d_tally t = {0, false};
        c3d__decode_frames(&s->codec, s->window, m, span, lo, &dk, &t, s->scratch);
    }
    return C3D_OK;
}

c3d_status c3d_stream_read(c3d_stream *s, uint32_t first, uint32_t nframes, const uint32_t *points,
                           size_t npoints, const uint32_t *channels, size_t nchannels,
                           const c3d_stream_out *out)
{
    if (!s || !out) return C3D_ERR_INVALID_ARG;
    const c3d_file *f = s->file;
    const c3d_info *in = &f->info;
    if (first > in->frames || nframes > in->frames - first) return C3D_ERR_RANGE;
    if (points && !in_range(points, npoints, in->points)) return C3D_ERR_RANGE;
    if (channels && !in_range(channels, nchannels, in->analog_channels)) return C3D_ERR_RANGE;
    c3d_frames_dst d = {
        out->xyz,        out->residual,           out->cameras, out->word4,
        out->analog_raw, out->analog_phys,        points,       points ? npoints : 0,
        channels,        channels ? nchannels : 0};
    size_t np = points ? npoints : in->points, nc = channels ? nchannels : in->analog_channels;
    size_t rows_nc = (size_t)in->samples_per_frame * nc;
    size_t lo, hi;
    c3d__frame_span(&s->codec, &d, &lo, &hi);
    if (nframes == 0 || hi == lo || f->frame_bytes == 0) return C3D_OK;
    if (s->src.mem) {
        const uint8_t *b;
        uint64_t off = f->data_offset + (uint64_t)first * f->frame_bytes + lo;
        size_t len = ((size_t)nframes - 1) * f->frame_bytes + (hi - lo);
        c3d_status st = c3d__source_read(&s->src, off, len, NULL, &b);
        if (st != C3D_OK) return st;
        c3d_tally t = {0, false};
        c3d__decode_frames(&s->codec, b, nframes, f->frame_bytes, lo, &d, &t, s->scratch);
        return C3D_OK;
    }
    if (f->frame_bytes - (hi - lo) >= SKIP_GAP)
        return read_spans(s, first, nframes, lo, hi, &d, np, rows_nc);
    return read_through(s, first, nframes, lo, hi, &d, np, rows_nc);
}
