/* Progress bars on stderr for long jobs, and a c3d_io that moves one. */
#define _POSIX_C_SOURCE 200809L /* pread, fstat, isatty */
#include "progress.h"
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* The whole line stays under 80 columns: label (12) + bar + counts. */
#define BAR_CELLS  30
#define LINE_WIDTH 78

int progress_wanted(int quiet)
{
    return !quiet && isatty(STDERR_FILENO);
}

void progress_begin(progress_bar *bar, int show, const char *label, progress_unit unit,
                    const char *items, uint64_t total)
{
    bar->term = show && total > 0 ? stderr : NULL;
    bar->label = label ? label : "";
    bar->items = items ? items : "";
    bar->unit = unit;
    bar->total = total;
    bar->done = 0;
    bar->drawn = -1;
}

static int per_mille(const progress_bar *bar)
{
    /* done <= total; the division first keeps done * 1000 from overflowing */
    if (bar->total >= UINT64_MAX / 1000u) return (int)(bar->done / (bar->total / 1000u + 1u));
    return (int)(bar->done * 1000u / bar->total);
}

static void format_counts(const progress_bar *bar, char *buf, size_t cap)
{
    if (bar->unit == PROGRESS_BYTES)
        snprintf(buf, cap, "%.1f/%.1f MB", (double)bar->done / 1e6, (double)bar->total / 1e6);
    else
        snprintf(buf, cap, "%llu/%llu %s", (unsigned long long)bar->done,
                 (unsigned long long)bar->total, bar->items);
}

static void draw(progress_bar *bar, int pm)
{
    char cells[BAR_CELLS + 1], counts[48];
    int filled = pm * BAR_CELLS / 1000, i;

    for (i = 0; i < BAR_CELLS; i++) cells[i] = i < filled ? '#' : '-';
    cells[BAR_CELLS] = '\0';
    format_counts(bar, counts, sizeof counts);
    /* '\r' first: the line is rewritten in place, never scrolled */
    fprintf(bar->term, "\r%-.12s [%s] %3d%% %-.28s", bar->label, cells, pm / 10, counts);
    fflush(bar->term);
    bar->drawn = pm;
}

void progress_set(progress_bar *bar, uint64_t done)
{
    int pm;
    if (bar->term == NULL) return;
    bar->done = done < bar->total ? done : bar->total;
    pm = per_mille(bar);
    if (pm != bar->drawn) draw(bar, pm);
}

void progress_add(progress_bar *bar, uint64_t n)
{
    if (bar->term != NULL)
        progress_set(bar, n < bar->total - bar->done ? bar->done + n : bar->total);
}

void progress_clear(progress_bar *bar)
{
    if (bar->term == NULL || bar->drawn < 0) return;
    /* blanks over the line rather than an escape sequence: any terminal */
    fprintf(bar->term, "\r%*s\r", LINE_WIDTH, "");
    fflush(bar->term);
    bar->drawn = -1;
}

void progress_end(progress_bar *bar)
{
    progress_clear(bar);
    bar->term = NULL;
}

/* ---- c3d_io over a file descriptor ------------------------------------ */

/* Largest read handed to pread at once, so the bar moves while one big
 * data section is read (the library asks again for the rest). */
#define READ_STEP ((size_t)4 << 20)

static int64_t reader_read(void *ctx, void *buf, size_t n)
{
    progress_reader *r = ctx;
    ssize_t got;
    if (n > READ_STEP) n = READ_STEP;
    if (r->pos > (uint64_t)INT64_MAX) return -1;
    do got = pread(r->fd, buf, n, (off_t)r->pos);
    while (got < 0 && errno == EINTR);
    if (got < 0) return -1;
    r->pos += (uint64_t)got;
    if (r->bar != NULL) progress_add(r->bar, (uint64_t)got);
    return (int64_t)got;
}

static int reader_seek(void *ctx, uint64_t offset)
{
    progress_reader *r = ctx;
    r->pos = offset;
    return 0;
}

static int64_t reader_size(void *ctx)
{
    const progress_reader *r = ctx;
    return r->size <= (uint64_t)INT64_MAX ? (int64_t)r->size : -1;
}

int progress_reader_open(progress_reader *r, const char *path, progress_bar *bar, c3d_io *io)
{
    struct stat st;
    memset(r, 0, sizeof *r);
    r->fd = open(path, O_RDONLY);
    if (r->fd < 0) return -1;
    if (fstat(r->fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size < 0) {
        int e = errno;
        close(r->fd);
        r->fd = -1;
        errno = e;
        return -1;
    }
    r->size = (uint64_t)st.st_size;
    r->bar = bar;
    io->read = reader_read;
    io->seek = reader_seek;
    io->size = reader_size;
    io->ctx = r;
    return 0;
}

void progress_reader_close(progress_reader *r)
{
    if (r->fd >= 0) close(r->fd);
    r->fd = -1;
}

int progress_open(const cli_reading *reading, const char *path, unsigned flags, const char *label,
                  int quiet, uint64_t min_bytes, c3d_file **out)
{
    progress_reader reader;
    progress_bar bar;
    c3d_open_options options;
    c3d_error err;
    c3d_io io;
    c3d_status st;

    *out = NULL;
    if (!progress_wanted(quiet) || progress_reader_open(&reader, path, &bar, &io) != 0)
        return cli_open(reading, path, flags, out); /* its error line for a bad path */
    if (reader.size < min_bytes) {
        progress_reader_close(&reader);
        return cli_open(reading, path, flags, out);
    }
    progress_begin(&bar, 1, label, PROGRESS_BYTES, NULL, reader.size);
    memset(&options, 0, sizeof options);
    options.size = sizeof options;
    memset(&err, 0, sizeof err);
    options.flags = flags;
    st = c3d_open_io(out, &io, &options, &err);
    progress_end(&bar);
    progress_reader_close(&reader);
    if (st == C3D_OK && *out != NULL) return cli_opened(reading, path, out);
    *out = NULL;
    return cli_open_error(path, st, &err);
}
