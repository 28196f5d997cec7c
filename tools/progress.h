/*
 * c3dtool progress bars: one line on stderr, redrawn in place, for long
 * jobs (many files, large files).  Shown only when stderr is a terminal
 * and --quiet was not given, so piped or redirected output never holds a
 * progress byte.  A bar belongs to one thread: the caller draws it from
 * the thread that owns the terminal line (cli_jobs.c: the main thread).
 */
#ifndef C3DTOOL_PROGRESS_H
#define C3DTOOL_PROGRESS_H

#include <stdint.h>
#include <stdio.h>

#include "c3d.h"
#include "cli.h"

/* What the counts are: files (n/N files) or bytes (shown as MB). */
typedef enum progress_unit { PROGRESS_ITEMS, PROGRESS_BYTES } progress_unit;

typedef struct progress_bar {
    FILE *term;        /* stderr while the bar is shown, NULL: off   */
    const char *label; /* e.g. "info", "plot"                        */
    const char *items; /* item name for PROGRESS_ITEMS ("files")     */
    progress_unit unit;
    uint64_t total, done;
    int drawn; /* per mille last drawn, -1: nothing on screen */
} progress_bar;

/* 1 when a bar should be shown: not quiet and stderr is a terminal. */
int progress_wanted(int quiet);

/* Starts a bar of `total` (0: nothing is ever drawn).  show is the answer
 * of progress_wanted (or 0 for a job too small to be worth a bar). */
void progress_begin(progress_bar *bar, int show, const char *label, progress_unit unit,
                    const char *items, uint64_t total);
/* Sets the count done (clamped to total); redraws when the bar moved by at
 * least 1/1000 or was cleared. */
void progress_set(progress_bar *bar, uint64_t done);
void progress_add(progress_bar *bar, uint64_t n);
/* Erases the line (before other output goes to the terminal); the next
 * progress_set draws it again. */
void progress_clear(progress_bar *bar);
/* Erases the line and turns the bar off. */
void progress_end(progress_bar *bar);

/* ---- Reading a file with a bar: a c3d_io over a file descriptor ------- */

/* Reads of a file that move a bar by the bytes read (the library's
 * c3d_open_io door).  The bar must only be drawn from one thread: open
 * with threads <= 1. */
typedef struct progress_reader {
    int fd;
    uint64_t pos, size;
    progress_bar *bar;
} progress_reader;

/* Opens path for reading into *r and fills *io; the bar (may be NULL) gets
 * total = the file size.  Returns 0, or -1 with errno set. */
int progress_reader_open(progress_reader *r, const char *path, progress_bar *bar, c3d_io *io);
void progress_reader_close(progress_reader *r);

/* Opens path like cli_open (same error line on failure) through a
 * progress_reader: a bar labelled `label` while a file of at least
 * min_bytes is read, when progress_wanted(quiet). */
int progress_open(const cli_reading *reading, const char *path, unsigned flags, const char *label,
                  int quiet, uint64_t min_bytes, c3d_file **out);

#endif /* C3DTOOL_PROGRESS_H */
