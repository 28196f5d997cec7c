/* c3dtool bench: how fast the library opens, decodes, streams and saves a
 * file, against a plain memory copy of the same bytes.  Prints numbers;
 * never part of a timed test. */
#define _POSIX_C_SOURCE 200809L
#if defined(__linux__)
#define _DEFAULT_SOURCE /* MADV_HUGEPAGE */
#endif
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static const char bench_help[] =
    "Usage: c3dtool bench FILE... [--repeat N] [--threads T] [--from DOOR]\n"
    "                             [--params-only | --stream | --points L\n"
    "                              | --channels L | --write ENCODING]\n"
    "                             [--reuse] [--jobs N] [--quiet]\n"
    "\n"
    "Time the library on each FILE (median of N runs, default 5) and print\n"
    "'key value' lines, in this order:\n"
    "  file, bytes (file size), mode, from, threads, alloc, repeat,\n"
    "  decode_ms        median wall time of the operation (below)\n"
    "  decode_MBps      bytes / decode_ms (10^6 bytes per second)\n"
    "  memcpy_ms        median time of memcpy of the file's bytes between\n"
    "                   two buffers already in memory\n"
    "  memcpy_MBps      bytes / memcpy_ms\n"
    "  ratio_to_memcpy  memcpy_ms / decode_ms\n"
    "  peak_rss_MB      peak resident memory of the process while timing\n"
    "                   (10^6 bytes; process-wide, so with --jobs > 1 it\n"
    "                   covers the files timed at the same time)\n"
    "  floor_ms         what the operation cannot go below, measured in the\n"
    "                   same run (median): reading the file with pread in\n"
    "                   1 MiB chunks (doors path and io), plus, for full\n"
    "                   without --reuse, the first touch of as many fresh\n"
    "                   bytes as the open writes (points, fourth words, raw\n"
    "                   and physical analog)\n"
    "  ratio_to_floor   floor_ms / decode_ms (write_ms with --write)\n"
    "  memset_speedup   memset of those bytes (already touched) on one\n"
    "                   thread over the same on two: the memory bandwidth a\n"
    "                   second thread adds, the bound of --threads 2\n"
    "  store_floor_ms   full only (else floor_ms): floor_ms plus storing\n"
    "                   every one of those bytes once with ordinary stores\n"
    "                   (into fresh memory as floor_ms touches it, or into\n"
    "                   memory already touched with --reuse): what a decoder\n"
    "                   that writes each output byte once cannot go below\n"
    "  ratio_to_store_floor  store_floor_ms / decode_ms\n"
    "With --write the two decode_ keys are write_ms and write_MBps.\n"
    "\n"
    "Operations (mode):\n"
    "  full         open and decode everything (points to float arrays,\n"
    "               raw analog and the physical values, made by the same\n"
    "               pass: c3d_open_options.derived), then close (default)\n"
    "  params-only  --params-only: open for header and parameters only\n"
    "  stream       --stream: a stream read frame by frame, every point\n"
    "               and channel\n"
    "  points       --points L: a stream read of points L (labels or\n"
    "               1-based numbers, comma-separated) over all frames\n"
    "  channels     --channels L: the same for analog channels (both\n"
    "               options together: both)\n"
    "  write        --write ENCODING: save the opened file to memory in\n"
    "               ENCODING (intel-float, dec-int, mips-float, ...);\n"
    "               bytes is then the size written\n"
    "  --from DOOR  path (default), memory (the file read into memory\n"
    "               first, not timed) or io (c3d_io callbacks on a file\n"
    "               descriptor)\n"
    "  --threads T  c3d_open_options.threads for full and write\n"
    "  --reuse      open through a c3d_pool: the blocks of 1 MiB and more\n"
    "               a close frees are handed to the next open, so the\n"
    "               decoder's own speed is measured, without the system\n"
    "               zeroing fresh memory for every open (alloc reuse;\n"
    "               default: the library's allocator, alloc default)\n"
    "  --jobs N     bench N files at a time (output in the files' order)\n"
    "  --quiet      no progress bar (one is shown on stderr over several\n"
    "               files when stderr is a terminal)\n";

static const cli_option bench_options[] = {{"--repeat", 1},      {"--threads", 1}, {"--from", 1},
                                           {"--params-only", 0}, {"--stream", 0},  {"--points", 1},
                                           {"--channels", 1},    {"--write", 1},   {"--jobs", 1},
                                           {"--reuse", 0},       {"--quiet", 0}};

enum bench_mode { M_FULL, M_PARAMS, M_STREAM, M_SUBSET, M_WRITE };
enum bench_door { D_PATH, D_MEMORY, D_IO };

typedef struct bench_opts {
    enum bench_mode mode;
    enum bench_door door;
    unsigned repeat, threads;
    int reuse;
    const char *points, *channels; /* M_SUBSET */
    const char *encoding;          /* M_WRITE */
    c3d_save_options save;
    const cli_reading *reading; /* --strict, --no-warnings */
} bench_opts;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *t, unsigned n)
{
    qsort(t, n, sizeof *t, by_value);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

/* Peak resident memory since the last reset, in bytes: VmHWM (Linux, reset
 * through /proc/self/clear_refs), else the process's maximum. */
static void reset_peak(void)
{
    FILE *f = fopen("/proc/self/clear_refs", "w");
    if (f != NULL) {
        fputs("5", f);
        fclose(f);
    }
}

static double peak_bytes(void)
{
    FILE *f = fopen("/proc/self/status", "r");
    char line[256];
    struct rusage ru;
    if (f != NULL) {
        while (fgets(line, sizeof line, f) != NULL) {
            unsigned long kb;
            if (sscanf(line, "VmHWM: %lu kB", &kb) == 1) {
                fclose(f);
                return (double)kb * 1024.0;
            }
        }
        fclose(f);
    }
    if (getrusage(RUSAGE_SELF, &ru) == 0) return (double)ru.ru_maxrss * 1024.0;
    return 0.0;
}

/* Large buffers as the library's default allocator makes them: on a
 * huge-page boundary, with huge pages asked for, so that the baseline copy
 * is not slowed by page faults the decoder's arrays do not pay either. */
static void *big_alloc(size_t n)
{
    const size_t huge = (size_t)2 << 20;
    void *p = NULL;
    size_t whole;
    if (n < huge) return malloc(n ? n : 1u);
    whole = (n + huge - 1u) & ~(huge - 1u);
    if (posix_memalign(&p, huge, whole) != 0) return NULL;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    (void)madvise(p, whole, MADV_HUGEPAGE);
#endif
    return p;
}

/* ---- c3d_io over a file descriptor ------------------------------------ */

static int64_t fd_read(void *ctx, void *buf, size_t n)
{
    ssize_t r;
    do r = read(*(int *)ctx, buf, n);
    while (r < 0 && errno == EINTR);
    return r;
}

static int fd_seek(void *ctx, uint64_t offset)
{
    return lseek(*(int *)ctx, (off_t)offset, SEEK_SET) == (off_t)-1 ? -1 : 0;
}

static int64_t fd_size(void *ctx)
{
    struct stat sb;
    return fstat(*(int *)ctx, &sb) == 0 ? (int64_t)sb.st_size : -1;
}

/* ---- the file in memory ------------------------------------------------ */

typedef struct loaded {
    uint8_t *bytes;
    size_t size;
} loaded;

static int load_file(const char *path, loaded *l)
{
    FILE *f = fopen(path, "rb");
    struct stat sb;
    size_t got = 0;
    l->bytes = NULL;
    l->size = 0;
    if (f == NULL) return cli_file_error(path, 0, "cannot open: %s", strerror(errno));
    if (fstat(fileno(f), &sb) != 0 || !S_ISREG(sb.st_mode)) {
        fclose(f);
        return cli_file_error(path, 0, "not a regular file");
    }
    l->size = (size_t)sb.st_size;
    l->bytes = big_alloc(l->size);
    if (l->bytes == NULL) {
        fclose(f);
        return cli_file_error(path, 0, "out of memory");
    }
    while (got < l->size) {
        size_t r = fread(l->bytes + got, 1, l->size - got, f);
        if (r == 0) break;
        got += r;
    }
    fclose(f);
    if (got != l->size) {
        free(l->bytes);
        l->bytes = NULL;
        return cli_file_error(path, 0, "short read");
    }
    return CLI_OK;
}

/* ---- the operations ------------------------------------------------------ */

typedef struct bench_run {
    const char *path;
    const bench_opts *o;
    const c3d_allocator *alloc; /* --reuse, else NULL */
    const loaded *mem;          /* D_MEMORY */
    uint32_t *points, *channels;
    size_t npoints, nchannels;
    c3d_file *opened; /* M_WRITE */
    size_t written;   /* M_WRITE */
} bench_run;

static int report_open(const char *path, c3d_status st, const c3d_error *err)
{
    return cli_file_error(path, err->offset, "%s", err->message ? err->message : c3d_strerror(st));
}

static int open_file(const bench_run *b, unsigned flags, unsigned threads, c3d_file **f)
{
    c3d_open_options oo = C3D_OPEN_OPTIONS_INIT;
    c3d_error err;
    c3d_status st;
    memset(&err, 0, sizeof err);
    oo.flags = flags;
    /* a full open: the physical values made by the decoding pass */
    if (b->o->mode == M_FULL && !(flags & C3D_OPEN_PARAMS_ONLY))
        oo.derived = C3D_DERIVED_ANALOG_PHYSICAL;
    oo.threads = threads;
    oo.allocator = b->alloc;
    if (b->o->door == D_MEMORY) {
        st = c3d_open_memory(f, b->mem->bytes, b->mem->size, &oo, &err);
    } else if (b->o->door == D_IO) {
        int fd = open(b->path, O_RDONLY);
        c3d_io io = {fd_read, fd_seek, fd_size, &fd};
        if (fd < 0) return cli_file_error(b->path, 0, "cannot open: %s", strerror(errno));
        st = c3d_open_io(f, &io, &oo, &err);
        close(fd);
    } else {
        st = c3d_open_path(f, b->path, &oo, &err);
    }
    return st == C3D_OK ? CLI_OK : report_open(b->path, st, &err);
}

static int open_stream(const bench_run *b, c3d_stream **s, int *fd)
{
    c3d_error err;
    c3d_status st;
    c3d_open_options oo;
    memset(&err, 0, sizeof err);
    memset(&oo, 0, sizeof oo);
    oo.size = sizeof oo;
    oo.allocator = b->alloc;
    *fd = -1;
    if (b->o->door == D_MEMORY) {
        st = c3d_stream_open_memory(s, b->mem->bytes, b->mem->size, &oo, &err);
    } else if (b->o->door == D_IO) {
        static const c3d_io proto = {fd_read, fd_seek, fd_size, NULL};
        c3d_io io = proto;
        *fd = open(b->path, O_RDONLY);
        if (*fd < 0) return cli_file_error(b->path, 0, "cannot open: %s", strerror(errno));
        io.ctx = fd;
        st = c3d_stream_open_io(s, &io, &oo, &err);
    } else {
        st = c3d_stream_open_path(s, b->path, &oo, &err);
    }
    if (st == C3D_OK) return CLI_OK;
    if (*fd >= 0) close(*fd);
    return report_open(b->path, st, &err);
}

/* A stream read: frame by frame (M_STREAM) or of the selection, in runs of
 * frames (M_SUBSET). */
#define SUBSET_RUN 4096u

static int run_stream(bench_run *b)
{
    c3d_stream *s;
    c3d_info in;
    int fd, rc = CLI_OK;
    c3d_status st = C3D_OK;
    float *xyz = NULL, *res = NULL;
    double *phys = NULL;
    size_t np, nc, run;
    uint32_t fr;

    if (open_stream(b, &s, &fd) != CLI_OK) return CLI_FAIL;
    c3d_stream_info(s, &in);
    run = b->o->mode == M_STREAM ? 1u : SUBSET_RUN;
    np = b->o->mode == M_STREAM ? in.points : b->npoints;
    nc = b->o->mode == M_STREAM ? in.analog_channels : b->nchannels;
    if (np) {
        xyz = malloc(run * np * 3u * sizeof *xyz);
        res = malloc(run * np * sizeof *res);
    }
    if (nc) phys = malloc(run * in.samples_per_frame * nc * sizeof *phys + 1u);
    if ((np && (!xyz || !res)) || (nc && !phys)) {
        rc = cli_file_error(b->path, 0, "out of memory");
    } else {
        for (fr = 0; fr < in.frames && st == C3D_OK; fr += (uint32_t)run) {
            uint32_t n = in.frames - fr < run ? in.frames - fr : (uint32_t)run;
            if (b->o->mode == M_STREAM)
                st = c3d_stream_read(
                    s, fr, n, NULL, 0, NULL, 0,
                    &(c3d_stream_out){.xyz = xyz, .residual = res, .analog_phys = phys});
            else
                st = c3d_stream_read(s, fr, n, b->points, b->npoints, b->channels, b->nchannels,
                                     &(c3d_stream_out){.xyz = np ? xyz : NULL,
                                                       .residual = np ? res : NULL,
                                                       .analog_phys = nc ? phys : NULL});
        }
        if (st != C3D_OK)
            rc = cli_file_error(b->path, 0, "stream read failed: %s", c3d_strerror(st));
    }
    free(xyz);
    free(res);
    free(phys);
    c3d_stream_close(s);
    if (fd >= 0) close(fd);
    return rc;
}

static int run_once(bench_run *b)
{
    c3d_file *f;
    c3d_error err;
    c3d_status st;
    void *out;
    size_t size;

    switch (b->o->mode) {
    case M_FULL:
    case M_PARAMS:
        if (open_file(b, b->o->mode == M_PARAMS ? C3D_OPEN_PARAMS_ONLY : 0u, b->o->threads, &f) !=
            CLI_OK)
            return CLI_FAIL;
        memset(&err, 0, sizeof err);
        /* made by the open already: this only checks that they are there */
        st = b->o->mode == M_FULL ? c3d_prepare(f, C3D_DERIVED_ANALOG_PHYSICAL, &err) : C3D_OK;
        c3d_close(f);
        if (st != C3D_OK) return cli_file_error(b->path, 0, "%s", c3d_strerror(st));
        return CLI_OK;
    case M_STREAM:
    case M_SUBSET: return run_stream(b);
    case M_WRITE:
        memset(&err, 0, sizeof err);
        st = c3d_save_memory(b->opened, &b->o->save, &out, &size, &err);
        if (st != C3D_OK)
            return cli_file_error(b->path, err.offset, "cannot save as %s: %s", b->o->encoding,
                                  err.message ? err.message : c3d_strerror(st));
        b->written = size;
        c3d_free(out);
        return CLI_OK;
    }
    return CLI_FAIL;
}

/* The selections of M_SUBSET, resolved on a parameters-only handle. */
static int resolve_subset(bench_run *b)
{
    c3d_file *f;
    c3d_info in;
    cli_selection sel;
    int rc = CLI_OK;
    if (open_file(b, C3D_OPEN_PARAMS_ONLY, 0, &f) != CLI_OK) return CLI_FAIL;
    c3d_file_info(f, &in);
    if (b->o->points) {
        rc = cli_select(f, b->path, b->o->points, in.points, "point", c3d_point_index,
                        "POINT:LABELS", &sel);
        b->points = sel.index;
        b->npoints = sel.count;
    }
    if (rc == CLI_OK && b->o->channels) {
        rc = cli_select(f, b->path, b->o->channels, in.analog_channels, "channel", c3d_analog_index,
                        "ANALOG:LABELS", &sel);
        b->channels = sel.index;
        b->nchannels = sel.count;
    }
    c3d_close(f);
    return rc;
}

/* memcpy of size bytes between two buffers already touched. */
static double memcpy_median(size_t size, unsigned repeat, const uint8_t *src)
{
    double t[64];
    unsigned i;
    uint8_t *a = big_alloc(size), *b = big_alloc(size);
    volatile uint8_t sink = 0;
    if (a == NULL || b == NULL) {
        free(a);
        free(b);
        return 0.0;
    }
    if (src)
        memcpy(a, src, size);
    else
        memset(a, 1, size);
    memset(b, 0, size);
    for (i = 0; i < repeat; i++) {
        double t0 = now_s();
        memcpy(b, a, size);
        t[i] = now_s() - t0;
        sink = (uint8_t)(sink ^ b[size ? (i * 4099u) % size : 0]);
    }
    (void)sink;
    free(a);
    free(b);
    return median(t, repeat);
}

/* Bytes a full open writes into its arrays, with the physical values:
 * xyz and fourth word per point entry, raw float and double per sample. */
static double open_bytes(const bench_run *b)
{
    c3d_file *f;
    c3d_info in;
    bench_run plain = *b;
    plain.alloc = NULL; /* (the --reuse pool is gone by now) */
    if (open_file(&plain, C3D_OPEN_PARAMS_ONLY, 0, &f) != CLI_OK) return 0.0;
    c3d_file_info(f, &in);
    c3d_close(f);
    double samples = (double)in.frames * in.samples_per_frame * in.analog_channels;
    return (double)in.frames * in.points * 16.0 + samples * 12.0;
}

/* One pass of pread over the file in 1 MiB chunks, as c3d_open_path reads. */
static double pread_s(const char *path, uint8_t *buf, size_t chunk)
{
    int fd = open(path, O_RDONLY);
    double t0 = now_s();
    if (fd < 0) return 0.0;
    for (off_t off = 0;; off += (off_t)chunk) {
        ssize_t r = pread(fd, buf, chunk, off);
        if (r <= 0) break;
    }
    t0 = now_s() - t0;
    close(fd);
    return t0;
}

/* Bytes written into each 4 KiB page of n bytes: into p (touched
 * before), or into fresh memory handed out and freed here (NULL).  One
 * byte a page times the kernel's first touch (zeroing, mapping), as the
 * open's arrays pay; 4096 a page stores every byte once with ordinary
 * stores (a memset of the whole bypasses the cache, which on pages the
 * kernel has just zeroed into it is slower). */
static double write_pages_s(uint8_t *p, size_t n, size_t per_page)
{
    double t0 = now_s();
    uint8_t *q = p ? p : big_alloc(n);
    if (q == NULL) return 0.0;
    for (size_t k = 0; k < n; k += 4096u) memset(q + k, 0x5A, n - k < per_page ? n - k : per_page);
    if (!p) free(q);
    return now_s() - t0;
}

typedef struct fill_part {
    uint8_t *p;
    size_t n;
} fill_part;

static void *fill(void *arg)
{
    fill_part *h = arg;
    memset(h->p, 0x5A, h->n);
    return NULL;
}

/* memset of n bytes already touched, on one thread or split over two. */
static double memset_s(uint8_t *p, size_t n, int threads)
{
    fill_part h[2] = {{p, threads == 2 ? n / 2 : n}, {p + n / 2, n - n / 2}};
    pthread_t th;
    double t0 = now_s();
    if (threads == 2 && pthread_create(&th, NULL, fill, &h[1]) == 0) {
        fill(&h[0]);
        pthread_join(th, NULL);
    } else {
        h[0].n = n;
        fill(&h[0]);
    }
    return now_s() - t0;
}

typedef struct floor_figures {
    double floor_s, memset_speedup, store_floor_s;
} floor_figures;

/* The floor of the operation and the second thread's memory bandwidth,
 * in the same run as the timings. */
static floor_figures measure_floor(const bench_run *b, unsigned repeat)
{
    floor_figures r = {0.0, 0.0, 0.0};
    double tf[64], t1[64], t2[64], ts[64], want = open_bytes(b);
    size_t chunk = (size_t)1 << 20, n = want > 0 && want < 1e15 ? (size_t)want : 0;
    int reads = b->o->door != D_MEMORY, touches = b->o->mode == M_FULL && !b->o->reuse;
    uint8_t *buf = malloc(chunk), *big = big_alloc(n ? n : 1u);
    if (buf == NULL || big == NULL) {
        free(buf);
        free(big);
        return r;
    }
    memset(big, 0, n ? n : 1u);
    for (unsigned i = 0; i < repeat; i++) {
        double rd = reads ? pread_s(b->path, buf, chunk) : 0.0;
        tf[i] = rd + (touches ? write_pages_s(NULL, n, 1) : 0.0);
        ts[i] =
            b->o->mode != M_FULL ? tf[i] : rd + write_pages_s(b->o->reuse ? big : NULL, n, 4096u);
    }
    /* apart from the loop above, after one untimed pass: a memset timed
     * right after fresh blocks were freed took 8.8-14 ms on one thread
     * where it takes 6.1, which made memset_speedup 2.7 instead of 1.96 */
    (void)memset_s(big, n, 1);
    for (unsigned i = 0; i < repeat; i++) {
        t1[i] = memset_s(big, n, 1);
        t2[i] = memset_s(big, n, 2);
    }
    free(buf);
    free(big);
    r.floor_s = median(tf, repeat);
    r.store_floor_s = median(ts, repeat);
    double m2 = median(t2, repeat);
    r.memset_speedup = m2 > 0 ? median(t1, repeat) / m2 : 0.0;
    return r;
}

static const char *mode_name(enum bench_mode m)
{
    switch (m) {
    case M_FULL: return "full";
    case M_PARAMS: return "params-only";
    case M_STREAM: return "stream";
    case M_SUBSET: return "points";
    case M_WRITE: return "write";
    }
    return "?";
}

static const char *door_name(enum bench_door d)
{
    return d == D_MEMORY ? "memory" : d == D_IO ? "io" : "path";
}

static int bench_file(const char *path, FILE *out, void *ctx)
{
    const bench_opts *o = ctx;
    bench_run b;
    loaded mem = {NULL, 0};
    double t[64], decode, copy, peak, bytes;
    struct stat sb;
    unsigned i;
    int rc = CLI_OK;
    char mode[64];

    c3d_pool *pl = NULL;
    memset(&b, 0, sizeof b);
    b.path = path;
    b.o = o;
    b.mem = &mem;
    if (stat(path, &sb) != 0) return cli_error(path, "cannot open: %s", strerror(errno));
    /* the repairs of the file: its warning, or the refusal of --strict
     * (one open, before the timed ones) */
    if (cli_open(o->reading, path, C3D_OPEN_PARAMS_ONLY, &b.opened) != CLI_OK) return CLI_FAIL;
    c3d_close(b.opened);
    b.opened = NULL;
    if (o->door == D_MEMORY && load_file(path, &mem) != CLI_OK) return CLI_FAIL;
    if (o->reuse && (pl = c3d_pool_new(0)) == NULL) {
        free(mem.bytes);
        return cli_file_error(path, 0, "out of memory");
    }
    b.alloc = c3d_pool_allocator(pl);
    if (o->mode == M_SUBSET) rc = resolve_subset(&b);
    if (rc == CLI_OK && o->mode == M_WRITE) rc = open_file(&b, 0, o->threads, &b.opened);
    reset_peak();
    for (i = 0; i < o->repeat && rc == CLI_OK; i++) {
        double t0 = now_s();
        rc = run_once(&b);
        t[i] = now_s() - t0;
    }
    peak = peak_bytes();
    c3d_close(b.opened);
    c3d_pool_free(pl);
    free(b.points);
    free(b.channels);
    if (rc != CLI_OK) {
        free(mem.bytes);
        return rc;
    }
    decode = median(t, o->repeat);
    bytes = o->mode == M_WRITE ? (double)b.written : (double)sb.st_size;
    copy = memcpy_median((size_t)bytes, o->repeat, o->mode == M_WRITE ? NULL : mem.bytes);
    floor_figures fl = measure_floor(&b, o->repeat);
    free(mem.bytes);
    if (o->mode == M_SUBSET)
        snprintf(mode, sizeof mode, "%s%s%s", o->points ? "points" : "",
                 o->points && o->channels ? "+" : "", o->channels ? "channels" : "");
    else if (o->mode == M_WRITE)
        snprintf(mode, sizeof mode, "write:%s", o->encoding);
    else
        snprintf(mode, sizeof mode, "%s", mode_name(o->mode));
    fputs("file ", out);
    fputs(path, out);
    fprintf(out, "\nbytes %.0f\nmode %s\nfrom %s\nthreads %u\nalloc %s\nrepeat %u\n", bytes, mode,
            door_name(o->door), o->threads, o->reuse ? "reuse" : "default", o->repeat);
    fprintf(out, "%s %.3f\n%s %.1f\n", o->mode == M_WRITE ? "write_ms" : "decode_ms", decode * 1e3,
            o->mode == M_WRITE ? "write_MBps" : "decode_MBps",
            decode > 0 ? bytes / decode / 1e6 : 0.0);
    fprintf(out, "memcpy_ms %.3f\nmemcpy_MBps %.1f\nratio_to_memcpy %.4f\npeak_rss_MB %.1f\n",
            copy * 1e3, copy > 0 ? bytes / copy / 1e6 : 0.0, decode > 0 ? copy / decode : 0.0,
            peak / 1e6);
    fprintf(out, "floor_ms %.3f\nratio_to_floor %.4f\nmemset_speedup %.3f\n", fl.floor_s * 1e3,
            decode > 0 ? fl.floor_s / decode : 0.0, fl.memset_speedup);
    fprintf(out, "store_floor_ms %.3f\nratio_to_store_floor %.4f\n", fl.store_floor_s * 1e3,
            decode > 0 ? fl.store_floor_s / decode : 0.0);
    return CLI_OK;
}

/* ---- options ------------------------------------------------------------- */

static int parse_encoding(const char *v, c3d_save_options *so)
{
    const char *dash = v ? strchr(v, '-') : NULL;
    size_t n = dash ? (size_t)(dash - v) : 0;
    memset(so, 0, sizeof *so);
    so->size = sizeof *so;
    if (dash && n == 5 && strncmp(v, "intel", 5) == 0)
        so->processor = C3D_PROC_INTEL;
    else if (dash && n == 3 && strncmp(v, "dec", 3) == 0)
        so->processor = C3D_PROC_DEC;
    else if (dash && n == 4 && strncmp(v, "mips", 4) == 0)
        so->processor = C3D_PROC_MIPS;
    if (so->processor && strcmp(dash + 1, "float") == 0)
        so->storage = C3D_STORAGE_FLOAT;
    else if (so->processor && (strcmp(dash + 1, "int") == 0 || strcmp(dash + 1, "integer") == 0))
        so->storage = C3D_STORAGE_INT;
    if (!so->storage)
        return cli_usage_error("--write wants PROCESSOR-STORAGE (intel, dec or mips; "
                               "int or float), e.g. intel-float, not '%s'",
                               v);
    return CLI_OK;
}

static int parse_uint(const char *name, const char *v, unsigned def, unsigned lo, unsigned hi,
                      unsigned *out)
{
    uint64_t x;
    *out = def;
    if (v == NULL) return CLI_OK;
    if (cli_parse_u64(v, strlen(v), &x) != 0 || x < lo || x > hi)
        return cli_usage_error("%s wants a number from %u to %u, not '%s'", name, lo, hi, v);
    *out = (unsigned)x;
    return CLI_OK;
}

static int run_bench(const cli_parsed *args, FILE *out)
{
    bench_opts o;
    unsigned jobs, modes = 0;
    const char *from = cli_value(args, "--from");

    memset(&o, 0, sizeof o);
    o.reading = &args->reading;
    if (parse_uint("--repeat", cli_value(args, "--repeat"), 5, 1, 64, &o.repeat) != CLI_OK ||
        parse_uint("--threads", cli_value(args, "--threads"), 1, 1, 64, &o.threads) != CLI_OK ||
        cli_jobs_option(cli_value(args, "--jobs"), &jobs) != CLI_OK)
        return CLI_USAGE;
    if (from == NULL || strcmp(from, "path") == 0)
        o.door = D_PATH;
    else if (strcmp(from, "memory") == 0)
        o.door = D_MEMORY;
    else if (strcmp(from, "io") == 0)
        o.door = D_IO;
    else
        return cli_usage_error("--from must be path, memory or io, not '%s'", from);
    o.reuse = cli_value(args, "--reuse") != NULL;
    o.mode = M_FULL;
    if (cli_value(args, "--params-only")) {
        o.mode = M_PARAMS;
        modes++;
    }
    if (cli_value(args, "--stream")) {
        o.mode = M_STREAM;
        modes++;
    }
    o.points = cli_value(args, "--points");
    o.channels = cli_value(args, "--channels");
    if (o.points || o.channels) {
        o.mode = M_SUBSET;
        modes++;
    }
    o.encoding = cli_value(args, "--write");
    if (o.encoding) {
        if (parse_encoding(o.encoding, &o.save) != CLI_OK) return CLI_USAGE;
        o.mode = M_WRITE;
        modes++;
    }
    if (modes > 1)
        return cli_usage_error("--params-only, --stream, --points/--channels and --write "
                               "exclude each other");
    return cli_run_jobs((const char *const *)args->positional, args->npositional, jobs, bench_file,
                        &o, out, "bench", cli_value(args, "--quiet") != NULL);
}

const cli_command cmd_bench = {"bench",
                               "time open, decode, stream and save (key value lines)",
                               bench_help,
                               bench_options,
                               sizeof bench_options / sizeof bench_options[0],
                               1,
                               CLI_UNLIMITED,
                               run_bench};
