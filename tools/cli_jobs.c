/* Commands over many files, several at a time (--jobs N): worker threads
 * take the files in turn, each file's output is kept in memory and written
 * out in the order the files were given. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "progress.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#define CLI_MAX_JOBS 256u

int cli_jobs_option(const char *value, unsigned *jobs)
{
    uint64_t v;
    *jobs = 1;
    if (value == NULL) return CLI_OK;
    if (cli_parse_u64(value, strlen(value), &v) != 0 || v < 1 || v > CLI_MAX_JOBS)
        return cli_usage_error("--jobs wants a number from 1 to %u, not '%s'", CLI_MAX_JOBS, value);
    *jobs = (unsigned)v;
    return CLI_OK;
}

void cli_reuse_freed_memory(void)
{
#if defined(__GLIBC__)
    /* blocks up to 32 MiB from the heap, and freed memory kept there: the
     * next file's arrays reuse it instead of new pages (each costing a page
     * fault, and with several threads a TLB shootdown when returned) */
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

typedef struct job_slot {
    char *buf;
    size_t len;
    int rc;
    int done;
} job_slot;

typedef struct job_runner {
    const char *const *paths;
    size_t n, next;
    cli_job_fn each;
    void *ctx;
    job_slot *slots;
    size_t finished; /* slots done, for the progress bar */
    int waiting;     /* the writer sleeps on ready */
    pthread_mutex_t lock;
    pthread_cond_t ready;
} job_runner;

/* Takes the next file not yet taken; returns 0 when none is left. */
static int take_file(job_runner *r, size_t *i)
{
    pthread_mutex_lock(&r->lock);
    *i = r->next < r->n ? r->next++ : r->n;
    pthread_mutex_unlock(&r->lock);
    return *i < r->n;
}

/* File i into its slot (its output in memory). */
static void do_file(job_runner *r, size_t i)
{
    char *buf = NULL;
    size_t len = 0;
    int rc;
    FILE *mem = open_memstream(&buf, &len);
    if (mem == NULL) {
        rc = cli_file_error(r->paths[i], 0, "out of memory");
    } else {
        flockfile(mem); /* its own: every character written without a lock's atomics */
        rc = r->each(r->paths[i], mem, r->ctx);
        funlockfile(mem);
        if (fclose(mem) != 0 && rc == CLI_OK) rc = cli_file_error(r->paths[i], 0, "out of memory");
    }
    pthread_mutex_lock(&r->lock);
    r->slots[i].buf = buf;
    r->slots[i].len = len;
    r->slots[i].rc = rc;
    r->slots[i].done = 1;
    r->finished++;
    if (r->waiting) /* only the writer waits, and only at the end */
        pthread_cond_signal(&r->ready);
    pthread_mutex_unlock(&r->lock);
}

static void *job_worker(void *arg)
{
    job_runner *r = arg;
    size_t i;
    while (take_file(r, &i)) do_file(r, i);
    return NULL;
}

/* Output on the bar's terminal: the bar is taken off the line while a
 * file's output is written (a memory stream or a file has no terminal). */
static int on_terminal(FILE *out)
{
    int fd = fileno(out);
    return fd >= 0 && isatty(fd);
}

/* One file after the other straight to out; the bar is off the line while
 * a file is worked on, so its output and error lines never land on it. */
static int run_in_turn(const char *const *paths, size_t n, cli_job_fn each, void *ctx, FILE *out,
                       progress_bar *bar)
{
    size_t i;
    int worst = CLI_OK;
    for (i = 0; i < n; i++) {
        int rc;
        progress_clear(bar);
        rc = each(paths[i], out, ctx);
        fflush(out);
        progress_set(bar, i + 1u);
        if (rc > worst) worst = rc;
    }
    return worst;
}

static size_t finished_count(job_runner *r)
{
    size_t n;
    pthread_mutex_lock(&r->lock);
    n = r->finished;
    pthread_mutex_unlock(&r->lock);
    return n;
}

/* Waits for slot i; the bar follows every file that finishes meanwhile. */
static void wait_for_slot(job_runner *r, size_t i, progress_bar *bar)
{
    pthread_mutex_lock(&r->lock);
    while (!r->slots[i].done) {
        size_t finished = r->finished;
        pthread_mutex_unlock(&r->lock);
        progress_set(bar, finished);
        pthread_mutex_lock(&r->lock);
        if (!r->slots[i].done && r->finished == finished) {
            r->waiting = 1;
            pthread_cond_wait(&r->ready, &r->lock);
            r->waiting = 0;
        }
    }
    pthread_mutex_unlock(&r->lock);
}

static int slot_done(job_runner *r, size_t i)
{
    int done;
    pthread_mutex_lock(&r->lock);
    done = r->slots[i].done;
    pthread_mutex_unlock(&r->lock);
    return done;
}

/* Slot i's output to out, in the files' order. */
static void write_slot(job_runner *r, size_t i, FILE *out, int shared, progress_bar *bar,
                       int *worst)
{
    if (r->slots[i].len > 0) {
        if (shared) progress_clear(bar);
        fwrite(r->slots[i].buf, 1, r->slots[i].len, out);
        if (shared) fflush(out);
    }
    free(r->slots[i].buf);
    r->slots[i].buf = NULL;
    progress_set(bar, finished_count(r));
    if (r->slots[i].rc > *worst) *worst = r->slots[i].rc;
}

int cli_run_jobs(const char *const *paths, size_t n, unsigned jobs, cli_job_fn each, void *ctx,
                 FILE *out, const char *label, int quiet)
{
    job_runner r;
    pthread_t threads[CLI_MAX_JOBS];
    progress_bar bar;
    size_t i, started = 0;
    int worst = CLI_OK, shared = on_terminal(out);

    /* a bar only for many files: one file's command is its own business */
    progress_begin(&bar, n > 1 && progress_wanted(quiet), label, PROGRESS_ITEMS, "files", n);
    if (jobs <= 1 || n <= 1) {
        worst = run_in_turn(paths, n, each, ctx, out, &bar);
        progress_end(&bar);
        return worst;
    }
    memset(&r, 0, sizeof r);
    r.paths = paths;
    r.n = n;
    r.each = each;
    r.ctx = ctx;
    r.slots = calloc(n, sizeof *r.slots);
    if (r.slots == NULL) {
        cli_usage_error("out of memory");
        return CLI_FAIL;
    }
    pthread_mutex_init(&r.lock, NULL);
    pthread_cond_init(&r.ready, NULL);
    if (jobs > n) jobs = (unsigned)n;
    /* jobs - 1 threads; this one works too, writing out each file's output
     * as soon as every earlier one is out (no thread sits idle waiting) */
    for (i = 0; i + 1 < jobs; i++)
        if (pthread_create(&threads[started], NULL, job_worker, &r) == 0) started++;
    for (i = 0;;) {
        size_t mine;
        while (i < n && slot_done(&r, i)) write_slot(&r, i++, out, shared, &bar, &worst);
        if (!take_file(&r, &mine)) break;
        do_file(&r, mine);
    }
    for (; i < n; i++) {
        wait_for_slot(&r, i, &bar);
        write_slot(&r, i, out, shared, &bar, &worst);
    }
    fflush(out);
    progress_end(&bar);
    for (i = 0; i < started; i++) pthread_join(threads[i], NULL);
    pthread_cond_destroy(&r.ready);
    pthread_mutex_destroy(&r.lock);
    free(r.slots);
    return worst;
}

int cli_each_file(const cli_parsed *args, cli_job_fn each, FILE *out, const char *label, int pooled)
{
    unsigned jobs;
    cli_batch b;
    int rc;
    if (cli_jobs_option(cli_value(args, "--jobs"), &jobs) != CLI_OK) return CLI_USAGE;
    b.reading = &args->reading;
    b.json = cli_value(args, "--json") != NULL;
    b.several = args->npositional > 1;
    b.pool = NULL;
    if (b.several) {
        cli_reuse_freed_memory();
        if (pooled && (b.pool = c3d_pool_new(0)) == NULL) return cli_usage_error("out of memory");
    }
    rc = cli_run_jobs((const char *const *)args->positional, args->npositional, jobs, each, &b, out,
                      label, cli_value(args, "--quiet") != NULL);
    c3d_pool_free(b.pool);
    return rc;
}

void cli_file_heading(FILE *out, const char *path)
{
    fputs("file: ", out);
    text_one_line(out, path);
    fputc('\n', out);
}
