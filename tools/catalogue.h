/*
 * The catalogue of c3dtool index / query: an SQLite database of what a lab's
 * C3D files hold (docs/catalogue.md has every table and column).  This file
 * knows the schema and how one trial becomes rows; cmd_index.c walks the
 * folders and decides which files to read again, cmd_query.c reads it.
 */
#ifndef C3DTOOL_CATALOGUE_H
#define C3DTOOL_CATALOGUE_H

#include <stdint.h>

#include "c3d.h"

typedef struct sqlite3 sqlite3;
typedef struct cat_writer cat_writer;

/* What identifies a file's version: the catalogue re-reads a file when its
 * size or mtime changed and then its content hash too. */
typedef struct cat_stamp {
    int64_t size;
    int64_t mtime_ns; /* nanoseconds since the epoch */
    char sha256[65];  /* "" when not computed        */
} cat_stamp;

/* Opens (creating it and its tables when needed) the catalogue at path for
 * writing, in WAL mode so readers never see a half-written trial.  0 on
 * success; else -1 with a message in msg. */
int cat_open_write(const char *path, sqlite3 **db, char *msg, size_t msg_size);
/* Opens an existing catalogue read-only (no table is created). */
int cat_open_read(const char *path, sqlite3 **db, char *msg, size_t msg_size);

/* Prepared statements for writing trials; NULL with a message on failure. */
cat_writer *cat_writer_new(sqlite3 *db, char *msg, size_t msg_size);
void cat_writer_free(cat_writer *w);

/* The catalogued version of path: 1 and *id, *stamp when it has one, 0 when
 * not, -1 on a database error. */
int cat_find(cat_writer *w, const char *path, int64_t *id, cat_stamp *stamp);
/* Every catalogued path under root (root itself, or root + '/' ...), for
 * removing the rows of files that are gone: calls each(path, ctx). */
int cat_paths_under(cat_writer *w, const char *root, void (*each)(const char *, void *), void *ctx);

/* Replaces path's rows (if any) by those of an open file (data_read: opened
 * with its data decoded); file NULL makes a trials row holding only the
 * stamp and error (an unreadable file).
 * Returns 0, or -1 on a database error (message in the writer). */
int cat_put_trial(cat_writer *w, const char *path, const cat_stamp *stamp, const c3d_file *file,
                  int data_read, const char *error);
/* A new size/mtime for a file whose content did not change. */
int cat_touch_trial(cat_writer *w, int64_t id, const cat_stamp *stamp);
/* Deletes path's rows (every table). */
int cat_remove_trial(cat_writer *w, const char *path);
/* Transactions around a batch of trials. */
int cat_begin(cat_writer *w);
int cat_commit(cat_writer *w);
void cat_rollback(cat_writer *w);
const char *cat_error(const cat_writer *w);

/* Whether the trial needs its data decoded for its catalogue columns (the
 * plates' loaded intervals): 1 when it has force plates. */
int cat_needs_data(const c3d_file *params_only);

#endif /* C3DTOOL_CATALOGUE_H */
