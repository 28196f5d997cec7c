/* Opening and closing: three doors (path, memory, callbacks), one core. */
#include "c3d_internal.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void free_diags(c3d_file *f)
{
    c3d_diag_item *d = f->diags.items;
    for (size_t i = 0; i < f->diags.count; i++) c3d__free(&f->al, d[i].message);
    c3d__vec_free(&f->al, &f->diags);
}

void c3d_close(c3d_file *f)
{
    if (!f) return;
    c3d__free_params(f);
    c3d__free_model(f);
    c3d__free_events(f);
    c3d__free_rotations(f);
    free_diags(f);
    c3d__free(&f->al, f->points);
    c3d__free(&f->al, f->residuals);
    c3d__free(&f->al, f->cameras);
    c3d__free(&f->al, f->word4);
    c3d__free(&f->al, f->analog_raw);
    c3d__free(&f->al, f->analog_phys);
    c3d__free(&f->al, f->pre_data);
    c3d__free(&f->al, f->tail);
    c3d__vec_free(&f->al, &f->exceptions);
    c3d__derived_free(f);
    c3d_alloc al = f->al;
    c3d__free(&al, f);
}

/* Copies [off, off+n) of the file (clamped to its end) into *out. */
static c3d_status copy_range(c3d_file *f, c3d_source *src, uint64_t off, uint64_t end,
                             uint8_t **out, size_t *len)
{
    if (end > f->file_size) end = f->file_size;
    *len = 0;
    if (off >= end) return C3D_OK;
    const uint8_t *view;
    size_t n = (size_t)(end - off);
    c3d_status st = c3d__source_view(src, off, n, &view);
    if (st != C3D_OK) return st;
    *out = c3d__malloc(&f->al, n);
    if (!*out) return C3D_ERR_NOMEM;
    memcpy(*out, view, n);
    *len = n;
    return C3D_OK;
}

/* What a byte-exact save needs besides the decoded values: the bytes between
 * the header and the data, and those after the last frame. */
static c3d_status keep_original(c3d_file *f, c3d_source *src)
{
    f->has_original = true;
    f->orig_processor = f->processor;
    f->orig_storage = f->info.storage;
    f->orig_scale = f->info.point_scale;
    f->word4_scale = f->info.point_scale < 0 ? -f->info.point_scale : f->info.point_scale;
    if (f->flags & C3D_OPEN_PARAMS_ONLY) return C3D_OK;
    c3d_status st = copy_range(f, src, C3D_BLOCK, f->data_offset, &f->pre_data, &f->pre_data_len);
    if (st != C3D_OK) return st;
    uint64_t end = f->data_offset + (uint64_t)f->info.frames * f->frame_bytes;
    return copy_range(f, src, end, f->file_size, &f->tail, &f->tail_len);
}

static c3d_status read_structure(c3d_file *f, c3d_source *src, c3d_error *err)
{
    const uint8_t *view;
    uint8_t raw[C3D_BLOCK];
    if (src->size < C3D_BLOCK)
        return c3d__fail(err, C3D_ERR_TRUNCATED, "file is shorter than the 512-byte header",
                         src->size, NULL);
    c3d_status st = c3d__source_view(src, 0, C3D_BLOCK, &view);
    if (st != C3D_OK) return c3d__fail(err, st, "cannot read the header", 0, NULL);
    memcpy(raw, view, sizeof raw);
    if (raw[1] != C3D_KEY)
        return c3d__fail(err, C3D_ERR_NOT_C3D, "header byte 1 is not the C3D key 0x50", 1, NULL);
    st = c3d__parse_params(f, src, raw[0], err);
    if (st != C3D_OK) return st;
    c3d__decode_header(&f->header, raw, f->processor);
    st = c3d__build_model(f, err);
    if (st == C3D_OK) c3d__plate_diagnostics(f); /* forces.c reads the model: after it */
    if (st == C3D_OK) st = c3d__read_data(f, src, err);
    if (st == C3D_OK) st = c3d__read_rotations(f, src, err);
    if (st == C3D_OK && (st = c3d__collect_events(f)) != C3D_OK) c3d__fail(err, st, NULL, 0, NULL);
    if (st == C3D_OK && (st = keep_original(f, src)) != C3D_OK) c3d__fail(err, st, NULL, 0, NULL);
    return st;
}

/* Strict mode: the first thing a lenient open tolerated is the error. */
static c3d_status strict_refusal(const c3d_file *f, c3d_error *err)
{
    const c3d_diag_item *d = f->diags.items;
    static const struct {
        c3d_status st;
        const char *msg;
    } map[] = {
        [C3D_DIAG_HEADER_MISMATCH] = {C3D_ERR_BAD_HEADER,
                                      "strict: a header copy disagrees with the parameters"},
        [C3D_DIAG_PARAM_BLOCKS] = {C3D_ERR_BAD_PARAMETERS,
                                   "strict: parameter records run past the declared block count"},
        [C3D_DIAG_PARAM_RECORD] = {C3D_ERR_BAD_PARAMETERS, "strict: malformed parameter record"},
        [C3D_DIAG_PARAM_ORPHAN] = {C3D_ERR_BAD_PARAMETERS, "strict: parameter without its group"},
        [C3D_DIAG_MISSING_PARAM] = {C3D_ERR_BAD_PARAMETERS,
                                    "strict: a required parameter is missing"},
        [C3D_DIAG_BAD_VALUE] = {C3D_ERR_BAD_PARAMETERS, "strict: a parameter value is unusable"},
        [C3D_DIAG_TRUNCATED_DATA] = {C3D_ERR_TRUNCATED,
                                     "strict: data section shorter than the frame count"},
        [C3D_DIAG_LABEL_GENERATED] = {C3D_ERR_BAD_PARAMETERS, "strict: missing or blank labels"},
        [C3D_DIAG_EVENTS] = {C3D_ERR_BAD_PARAMETERS, "strict: inconsistent events"},
        [C3D_DIAG_DATA_VALUE] = {C3D_ERR_BAD_DATA,
                                 "strict: values in the data section outside the spec"},
        [C3D_DIAG_DUPLICATE] = {C3D_ERR_BAD_PARAMETERS,
                                "strict: duplicate group, parameter or label"},
    };
    size_t k = (size_t)d[0].code;
    if (k >= sizeof map / sizeof map[0] || !map[k].msg)
        return c3d__fail(err, C3D_ERR_BAD_PARAMETERS, "strict: the file deviates from the spec",
                         d[0].offset, NULL);
    return c3d__fail(err, map[k].st, map[k].msg, d[0].offset, NULL);
}

static c3d_status open_core(c3d_file **out, c3d_source *src, const c3d_open_options *opt,
                            c3d_alloc *al, c3d_error *err)
{
    c3d_file *f = c3d__calloc(al, 1, sizeof *f);
    if (!f) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    f->al = *al;
    c3d__derived_init(f);
    f->flags = opt ? opt->flags : 0;
    f->open_derived = c3d__open_derived(opt);
    f->file_size = src->size;
    src->threads = opt ? opt->threads : 0;
    src->al = &f->al;
    c3d_status st = read_structure(f, src, err);
    c3d__source_release(src);
    if (st == C3D_OK && f->diag_oom) st = c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    if (st == C3D_OK && (f->flags & C3D_OPEN_STRICT) && f->diags.count) st = strict_refusal(f, err);
    if (st != C3D_OK) {
        c3d_close(f);
        return st;
    }
    *out = f;
    return C3D_OK;
}

c3d_status c3d__open_params(c3d_file **out, c3d_source *src, const c3d_open_options *opt,
                            c3d_error *err)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT; /* (opt may be of the 1.0 size) */
    if (opt) {
        o.allocator = opt->allocator;
        o.flags = opt->flags;
        o.threads = opt->threads;
    }
    o.flags |= C3D_OPEN_PARAMS_ONLY;
    o.flags &= ~(unsigned)C3D_OPEN_SCAN_DATA; /* streams read the data on request */
    *out = NULL;
    c3d_alloc al;
    c3d__alloc_init(&al, o.allocator);
    return open_core(out, src, &o, &al, err);
}

static bool start(c3d_file **out, c3d_alloc *al, const c3d_open_options *opt)
{
    if (!out) return false;
    *out = NULL;
    c3d__alloc_init(al, opt ? opt->allocator : NULL);
    return true;
}

c3d_status c3d_open_memory(c3d_file **out, const void *data, size_t size,
                           const c3d_open_options *opt, c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    c3d_alloc al;
    if (!start(out, &al, opt) || (!data && size))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL handle pointer or buffer", 0, NULL);
    c3d_source src = {.mem = data, .size = size, .al = &al, .fd = -1};
    return open_core(out, &src, opt, &al, err);
}

c3d_status c3d_open_io(c3d_file **out, const c3d_io *io, const c3d_open_options *opt,
                       c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    c3d_alloc al;
    if (!start(out, &al, opt) || !io || !io->read || !io->seek || !io->size)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL handle pointer or incomplete callbacks", 0,
                         NULL);
    int64_t size = io->size(io->ctx);
    if (size < 0) return c3d__fail(err, C3D_ERR_IO, "size callback failed", 0, NULL);
    c3d_source src = {.size = (uint64_t)size, .io = io, .al = &al, .fd = -1};
    return open_core(out, &src, opt, &al, err);
}

c3d_status c3d_open_path(c3d_file **out, const char *path, const c3d_open_options *opt,
                         c3d_error *err)
{
    if (C3D__OPEN_OPTIONS_BAD(opt)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    c3d_alloc al;
    if (!start(out, &al, opt) || !path)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL handle pointer or path", 0, NULL);
    int fd = open(path, O_RDONLY);
    if (fd < 0) return c3d__fail_errno(err, "cannot open the file", errno);
    struct stat sb;
    c3d_status st;
    bool have_stat = fstat(fd, &sb) == 0;
    if (have_stat && S_ISDIR(sb.st_mode)) {
        close(fd);
        return c3d__fail_errno(err, "cannot open the file", EISDIR);
    }
    if (have_stat && S_ISREG(sb.st_mode) && sb.st_size > 0) {
        /* Read with pread in chunks, straight into the decoder: the file is
         * read once and never held whole in memory (no mapping either:
         * page faults on a mapping cost more than the copy of a read). */
#ifdef POSIX_FADV_SEQUENTIAL
        (void)posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
        c3d_source src = {.size = (uint64_t)sb.st_size, .al = &al, .fd = fd};
        st = open_core(out, &src, opt, &al, err);
        close(fd);
        return st;
    }
    uint8_t *buf = NULL;
    size_t len = 0;
    st = c3d__slurp_fd(fd, &al, &buf, &len);
    int read_errno = errno;
    close(fd);
    if (st == C3D_ERR_IO) return c3d__fail_errno(err, "cannot read the file", read_errno);
    if (st != C3D_OK) return c3d__fail(err, st, "cannot read the file", 0, NULL);
    c3d_source src = {.mem = buf, .size = len, .al = &al, .fd = -1};
    st = open_core(out, &src, opt, &al, err);
    c3d__free(&al, buf);
    return st;
}
