/* c3dtool index: a lab's folders of C3D files into an SQLite catalogue
 * (catalogue.c), again and again: only files that changed are read. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "catalogue.h"
#include "cli.h"
#include "progress.h"
#include "sha256.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <pthread.h>
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static const char index_help[] =
    "Usage: c3dtool index DIR... -o CATALOGUE.sqlite [--full] [--jobs N] [--quiet]\n"
    "\n"
    "Catalogue every C3D file (*.c3d, any case) under the folders DIR (or\n"
    "the files given) in the SQLite database CATALOGUE: tables trials,\n"
    "points, channels, events, plates, diagnostics and parameters\n"
    "(docs/catalogue.md).  Parameters only are read, and the data of files\n"
    "with force plates (their loaded intervals); trials.data_read says which.\n"
    "Diagnostics about data values need the data: --full reads every file's.\n"
    "Paths are stored absolute.\n"
    "Run it again to bring the catalogue up to date: a file whose size and\n"
    "mtime are unchanged is not read; one whose content hash (SHA-256) is\n"
    "unchanged only gets its new size and mtime; rows of files that are gone\n"
    "from the folders are removed.  Trials are written in batches, one\n"
    "transaction each (WAL mode): a reader never sees half a trial.  A file\n"
    "that cannot be read becomes a trials row with its error.  Prints\n"
    "  N added, M updated, K removed, U unchanged\n"
    "and, when some could not be read, 'E unreadable' on a second line.\n"
    "\n"
    "  -o CATALOGUE  the database (created when missing)\n"
    "  --full        decode every file's data (every diagnostic; slower)\n"
    "  --jobs N      read N files at a time (default 1)\n"
    "  --quiet       no progress bar\n";

static const cli_option index_options[] = {{"-o", 1}, {"--full", 0}, {"--jobs", 1}, {"--quiet", 0}};

/* Files above it are hashed by reading in chunks and opened by path; smaller
 * ones are read once into memory for both. */
#define WHOLE_READ_MAX ((size_t)64 << 20)
#define BATCH          256

typedef enum job_action { ACT_NONE, ACT_TOUCH, ACT_PUT } job_action;

/* One file to look at again: what the catalogue had, what the disk says. */
typedef struct job {
    const char *path;
    int known; /* the catalogue has a row for it */
    int full;  /* decode the data whatever the file holds */
    int64_t id;
    cat_stamp old_stamp, stamp;
    job_action action;
    c3d_file *file; /* ACT_PUT, NULL when unreadable */
    int data_read;  /* file was opened with its data */
    char error[300];
} job;

typedef struct path_list {
    char **v;
    size_t n, cap;
} path_list;

/* ---- walking the folders ----------------------------------------------- */

static int push_path(path_list *l, const char *p)
{
    char *copy;
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 256;
        char **v = realloc(l->v, cap * sizeof *v);
        if (v == NULL) return -1;
        l->v = v, l->cap = cap;
    }
    if ((copy = strdup(p)) == NULL) return -1;
    l->v[l->n++] = copy;
    return 0;
}

static int is_c3d_name(const char *name)
{
    size_t n = strlen(name);
    return n > 4 && cli_strcaseeq(name + n - 4, ".c3d");
}

/* Every C3D file under dir (symbolic links to files followed, to folders
 * not: no loop). */
static int walk(const char *dir, path_list *out)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int rc = 0;
    if (d == NULL) return cli_error(dir, "cannot read the folder: %s", strerror(errno));
    while (rc == 0 && (e = readdir(d)) != NULL) {
        struct stat st;
        char *p;
        size_t n;
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        n = strlen(dir) + strlen(e->d_name) + 2;
        if ((p = malloc(n)) == NULL) {
            rc = -1;
            break;
        }
        snprintf(p, n, "%s%s%s", dir, dir[strlen(dir) - 1] == '/' ? "" : "/", e->d_name);
        if (lstat(p, &st) == 0) {
            if (S_ISDIR(st.st_mode))
                rc = walk(p, out) == CLI_OK ? 0 : -1;
            else if (is_c3d_name(e->d_name) && (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)))
                rc = push_path(out, p);
        }
        free(p);
    }
    closedir(d);
    return rc == 0 ? CLI_OK : CLI_FAIL;
}

static int cmp_paths(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static void free_paths(path_list *l)
{
    size_t i;
    for (i = 0; i < l->n; i++) free(l->v[i]);
    free(l->v);
}

/* ---- reading one file (worker threads) --------------------------------- */

static int read_whole(const char *path, size_t size, uint8_t **out)
{
    FILE *fp = fopen(path, "rb");
    uint8_t *b = malloc(size ? size : 1);
    size_t got = 0;
    if (fp != NULL && b != NULL) got = fread(b, 1, size, fp);
    if (fp != NULL) fclose(fp);
    if (fp == NULL || b == NULL || got != size) {
        free(b);
        return -1;
    }
    *out = b;
    return 0;
}

static int hash_by_chunks(const char *path, char hex[65])
{
    FILE *fp = fopen(path, "rb");
    static const size_t chunk = (size_t)1 << 20;
    uint8_t *b = malloc(chunk);
    sha256_ctx c;
    size_t n;
    int rc = -1;
    if (fp != NULL && b != NULL) {
        sha256_init(&c);
        while ((n = fread(b, 1, chunk, fp)) > 0) sha256_update(&c, b, n);
        if (!ferror(fp)) {
            sha256_hex(&c, hex);
            rc = 0;
        }
    }
    if (fp != NULL) fclose(fp);
    free(b);
    return rc;
}

static void set_open_error(job *j, c3d_status st, const c3d_error *err)
{
    if (err->message && err->message[0])
        snprintf(j->error, sizeof j->error, "%s (offset %llu)", err->message,
                 (unsigned long long)err->offset);
    else
        snprintf(j->error, sizeof j->error, "%s", c3d_strerror(st));
}

/* Opens the file (parameters only, the data too when its columns need
 * them) from bytes in memory, or from its path when bytes is NULL. */
static void open_trial(job *j, const uint8_t *bytes)
{
    c3d_open_options o = {sizeof(c3d_open_options), NULL, j->full ? 0u : C3D_OPEN_PARAMS_ONLY, 0};
    c3d_error err;
    c3d_status st;
    memset(&err, 0, sizeof err);
    st = bytes ? c3d_open_memory(&j->file, bytes, (size_t)j->stamp.size, &o, &err)
               : c3d_open_path(&j->file, j->path, &o, &err);
    j->data_read = st == C3D_OK && j->full;
    if (st == C3D_OK && !j->full && cat_needs_data(j->file)) {
        c3d_file *full = NULL;
        o.flags = 0;
        st = bytes ? c3d_open_memory(&full, bytes, (size_t)j->stamp.size, &o, &err)
                   : c3d_open_path(&full, j->path, &o, &err);
        if (st == C3D_OK) {
            c3d_close(j->file);
            j->file = full;
            j->data_read = 1;
        }
        st = C3D_OK; /* parameters are there: catalogue them without loads */
    }
    if (st != C3D_OK) set_open_error(j, st, &err);
}

static void do_job(job *j)
{
    uint8_t *bytes = NULL;
    int hashed;
    j->action = ACT_PUT;
    if ((uint64_t)j->stamp.size <= WHOLE_READ_MAX) {
        hashed = read_whole(j->path, (size_t)j->stamp.size, &bytes) == 0;
        if (hashed) {
            sha256_ctx c;
            sha256_init(&c);
            sha256_update(&c, bytes, (size_t)j->stamp.size);
            sha256_hex(&c, j->stamp.sha256);
        }
    } else {
        hashed = hash_by_chunks(j->path, j->stamp.sha256) == 0;
    }
    if (!hashed) {
        snprintf(j->error, sizeof j->error, "cannot read the file: %s", strerror(errno));
        j->stamp.sha256[0] = '\0';
    } else if (j->known && strcmp(j->stamp.sha256, j->old_stamp.sha256) == 0) {
        j->action = ACT_TOUCH; /* same content, new size/mtime stamp */
    } else {
        open_trial(j, bytes);
    }
    free(bytes);
}

typedef struct job_queue {
    job *jobs;
    size_t n, next;
    pthread_mutex_t lock;
} job_queue;

static void *worker(void *arg)
{
    job_queue *q = arg;
    for (;;) {
        size_t i;
        pthread_mutex_lock(&q->lock);
        i = q->next < q->n ? q->next++ : q->n;
        pthread_mutex_unlock(&q->lock);
        if (i >= q->n) return NULL;
        do_job(&q->jobs[i]);
    }
}

/* The jobs through `threads` threads, the calling one among them. */
static void run_jobs(job *jobs, size_t n, unsigned threads)
{
    job_queue q;
    pthread_t t[64];
    unsigned k, started = 0;
    q.jobs = jobs, q.n = n, q.next = 0;
    pthread_mutex_init(&q.lock, NULL);
    for (k = 1; k < threads && k < 64 && k < n; k++)
        if (pthread_create(&t[started], NULL, worker, &q) == 0) started++;
    worker(&q);
    for (k = 0; k < started; k++) pthread_join(t[k], NULL);
    pthread_mutex_destroy(&q.lock);
}

/* ---- the run ------------------------------------------------------------ */

typedef struct counts {
    size_t added, updated, removed, unchanged, unreadable;
} counts;

static int stamp_of(const char *path, cat_stamp *s)
{
    struct stat st;
    if (stat(path, &st) != 0) return -1;
    s->size = (int64_t)st.st_size;
    s->mtime_ns = (int64_t)st.st_mtim.tv_sec * 1000000000 + (int64_t)st.st_mtim.tv_nsec;
    s->sha256[0] = '\0';
    return 0;
}

/* Applies a batch of read files to the catalogue in one transaction. */
static int write_batch(cat_writer *w, job *jobs, size_t n, counts *c, const char *db_path)
{
    size_t i;
    int rc = 0;
    if (cat_begin(w) != 0) return cli_error(db_path, "%s", cat_error(w));
    for (i = 0; i < n && rc == 0; i++) {
        job *j = &jobs[i];
        if (j->action == ACT_TOUCH) {
            rc = cat_touch_trial(w, j->id, &j->stamp);
            c->unchanged++;
        } else if (j->action == ACT_PUT) {
            rc = cat_put_trial(w, j->path, &j->stamp, j->file, j->data_read,
                               j->file ? NULL : j->error);
            if (j->known)
                c->updated++;
            else
                c->added++;
            if (j->file == NULL) c->unreadable++;
        }
    }
    if (rc == 0 && cat_commit(w) != 0) rc = -1;
    if (rc != 0) {
        cat_rollback(w);
        return cli_error(db_path, "%s", cat_error(w));
    }
    return CLI_OK;
}

static void close_files(job *jobs, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        c3d_close(jobs[i].file);
        jobs[i].file = NULL;
    }
}

/* Looks at every walked file; reads again, in batches, those that changed. */
static int index_files(cat_writer *w, const path_list *files, unsigned threads, int full, counts *c,
                       const char *db_path, int quiet)
{
    job *jobs = calloc(BATCH, sizeof *jobs);
    size_t i, n = 0;
    int rc = CLI_OK;
    progress_bar bar;
    if (jobs == NULL) return cli_usage_error("out of memory");
    progress_begin(&bar, progress_wanted(quiet) && files->n > 1, "index", PROGRESS_ITEMS, "files",
                   files->n);
    for (i = 0; i <= files->n && rc == CLI_OK; i++) {
        progress_set(&bar, i);
        if (i < files->n) {
            job *j = &jobs[n];
            int found;
            memset(j, 0, sizeof *j);
            j->path = files->v[i];
            j->full = full;
            if (stamp_of(j->path, &j->stamp) != 0) continue; /* gone since the walk */
            found = cat_find(w, j->path, &j->id, &j->old_stamp);
            if (found < 0) {
                rc = cli_error(db_path, "%s", cat_error(w));
                break;
            }
            j->known = found;
            if (found && j->old_stamp.size == j->stamp.size &&
                j->old_stamp.mtime_ns == j->stamp.mtime_ns) {
                c->unchanged++;
                continue;
            }
            n++;
        }
        if (n == BATCH || (i == files->n && n > 0)) {
            run_jobs(jobs, n, threads);
            rc = write_batch(w, jobs, n, c, db_path);
            close_files(jobs, n);
            n = 0;
        }
    }
    close_files(jobs, n);
    free(jobs);
    progress_end(&bar);
    return rc;
}

typedef struct gone_ctx {
    const path_list *files;
    path_list gone;
    int failed;
} gone_ctx;

static void note_if_gone(const char *path, void *vctx)
{
    gone_ctx *g = vctx;
    if (bsearch(&path, g->files->v, g->files->n, sizeof *g->files->v, cmp_paths) == NULL &&
        push_path(&g->gone, path) != 0)
        g->failed = 1;
}

/* Removes the rows of catalogued files under the roots that the walk did
 * not find. */
static int remove_gone(cat_writer *w, const path_list *roots, const path_list *files, counts *c,
                       const char *db_path)
{
    gone_ctx g;
    size_t i;
    int rc = 0;
    memset(&g, 0, sizeof g);
    g.files = files;
    for (i = 0; i < roots->n && rc == 0; i++)
        rc = cat_paths_under(w, roots->v[i], note_if_gone, &g);
    if (rc == 0 && g.failed) {
        free_paths(&g.gone);
        return cli_usage_error("out of memory");
    }
    if (rc == 0 && g.gone.n > 0) {
        rc = cat_begin(w);
        for (i = 0; i < g.gone.n && rc == 0; i++) rc = cat_remove_trial(w, g.gone.v[i]);
        if (rc == 0) rc = cat_commit(w);
        c->removed += g.gone.n;
    }
    free_paths(&g.gone);
    return rc == 0 ? CLI_OK : cli_error(db_path, "%s", cat_error(w));
}

/* Each DIR (or file) made absolute; folders walked, files taken as given. */
static int collect(const cli_parsed *args, path_list *roots, path_list *files)
{
    size_t i;
    for (i = 0; i < args->npositional; i++) {
        char real[PATH_MAX];
        struct stat st;
        const char *arg = args->positional[i];
        if (realpath(arg, real) == NULL || stat(real, &st) != 0)
            return cli_error(arg, "cannot open: %s", strerror(errno));
        if (push_path(roots, real) != 0) return cli_usage_error("out of memory");
        if (S_ISDIR(st.st_mode)) {
            if (walk(real, files) != CLI_OK) return CLI_FAIL;
        } else if (push_path(files, real) != 0) {
            return cli_usage_error("out of memory");
        }
    }
    qsort(files->v, files->n, sizeof *files->v, cmp_paths);
    return CLI_OK;
}

static int run_index(const cli_parsed *args, FILE *out)
{
    const char *db_path = cli_value(args, "-o");
    path_list roots = {0}, files = {0};
    sqlite3 *db = NULL;
    cat_writer *w = NULL;
    counts c = {0};
    unsigned jobs;
    char msg[300];
    int rc;
    if (db_path == NULL || db_path[0] == '\0')
        return cli_usage_error("index: -o CATALOGUE is required");
    if (cli_jobs_option(cli_value(args, "--jobs"), &jobs) != CLI_OK) return CLI_USAGE;
    rc = collect(args, &roots, &files);
    if (rc == CLI_OK && cat_open_write(db_path, &db, msg, sizeof msg) != 0)
        rc = cli_error(db_path, "%s", msg);
    if (rc == CLI_OK && (w = cat_writer_new(db, msg, sizeof msg)) == NULL)
        rc = cli_error(db_path, "%s", msg);
    if (rc == CLI_OK)
        rc = index_files(w, &files, jobs, cli_value(args, "--full") != NULL, &c, db_path,
                         cli_value(args, "--quiet") != NULL);
    if (rc == CLI_OK) rc = remove_gone(w, &roots, &files, &c, db_path);
    if (rc == CLI_OK) {
        fprintf(out, "%zu added, %zu updated, %zu removed, %zu unchanged\n", c.added, c.updated,
                c.removed, c.unchanged);
        if (c.unreadable > 0) fprintf(out, "%zu unreadable\n", c.unreadable);
    }
    cat_writer_free(w);
    sqlite3_close(db);
    free_paths(&roots);
    free_paths(&files);
    return rc;
}

const cli_command cmd_index = {"index",
                               "catalogue folders of C3D files in an SQLite database",
                               index_help,
                               index_options,
                               sizeof index_options / sizeof index_options[0],
                               1,
                               CLI_UNLIMITED,
                               run_index};
