/*
 * Replays stored inputs through every fuzz target without libFuzzer:
 *   fuzz_replay FILE|DIR...
 * Folders are walked recursively (names starting with '.' and README files
 * skipped).  Registered with ctest over tests/regressions/, so every crash
 * the fuzzers ever found is re-run by `make test` (and under the sanitizers
 * and valgrind in CI).  A broken promise aborts; the file being replayed is
 * printed first.
 */
#include "fuzz_check.h"

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Each input gets at most this many seconds per target (environment
 * FUZZ_REPLAY_TIMEOUT overrides; valgrind needs more): an input that takes
 * longer is a hang, reported as a failure naming the input. */
#define FZ_DEFAULT_TIMEOUT 10

static char current[4400];

static void on_alarm(int sig)
{
    (void)sig;
    static const char msg[] = "HANG: time bound exceeded in ";
    ssize_t r = write(2, msg, sizeof msg - 1);
    r = write(2, current, strlen(current));
    r = write(2, "\n", 1);
    (void)r;
    _exit(3);
}

typedef int (*fz_target)(const uint8_t *, size_t);

static const struct {
    const char *name;
    fz_target fn;
} targets[] = {
    {"header", c3d_fuzz_header},
    {"params", c3d_fuzz_params},
    {"open", c3d_fuzz_open},
    {"roundtrip", c3d_fuzz_roundtrip},
};

static unsigned timeout_seconds = FZ_DEFAULT_TIMEOUT;

static int replay_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        fprintf(stderr, "cannot open %s\n", path);
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    uint8_t *buf = malloc(cap);
    for (;;) {
        if (buf == NULL) {
            fclose(fp);
            return -1;
        }
        n += fread(buf + n, 1, cap - n, fp);
        if (n < cap) break;
        uint8_t *nb = realloc(buf, cap * 2);
        if (nb == NULL) free(buf);
        buf = nb;
        cap *= 2;
    }
    fclose(fp);
    /* an exact-size copy, so that ASan and valgrind see a read past the end */
    uint8_t *exact = malloc(n ? n : 1);
    if (exact == NULL) {
        free(buf);
        return -1;
    }
    memcpy(exact, buf, n);
    free(buf);
    for (size_t i = 0; i < sizeof targets / sizeof targets[0]; i++) {
        snprintf(current, sizeof current, "%s: %s", targets[i].name, path);
        fprintf(stderr, "%s\n", current);
        alarm(timeout_seconds);
        targets[i].fn(exact, n);
        alarm(0);
    }
    free(exact);
    return 1;
}

static int is_skipped(const char *name)
{
    return name[0] == '.' || strncmp(name, "README", 6) == 0;
}

static int cmp_names(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Returns the number of files replayed, -1 on an error. */
static int replay_path(const char *path)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        fprintf(stderr, "no such file or folder: %s\n", path);
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) return replay_file(path);
    DIR *d = opendir(path);
    if (d == NULL) return -1;
    char **names = NULL;
    size_t count = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (is_skipped(e->d_name)) continue;
        if (count == cap) {
            cap = cap ? cap * 2 : 64;
            char **nn = realloc(names, cap * sizeof *nn);
            if (nn == NULL) break;
            names = nn;
        }
        size_t len = strlen(path) + strlen(e->d_name) + 2;
        names[count] = malloc(len);
        if (names[count] == NULL) break;
        snprintf(names[count], len, "%s/%s", path, e->d_name);
        count++;
    }
    closedir(d);
    if (count > 0) qsort(names, count, sizeof *names, cmp_names);
    int total = 0;
    for (size_t i = 0; i < count; i++) {
        int r = replay_path(names[i]);
        if (r < 0)
            total = -1;
        else if (total >= 0)
            total += r;
        free(names[i]);
    }
    free(names);
    return total;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: fuzz_replay FILE|DIR...\n");
        return 2;
    }
    const char *env = getenv("FUZZ_REPLAY_TIMEOUT");
    if (env != NULL && atoi(env) > 0) timeout_seconds = (unsigned)atoi(env);
    signal(SIGALRM, on_alarm);
    int total = 0;
    for (int i = 1; i < argc; i++) {
        int r = replay_path(argv[i]);
        if (r < 0) return 1;
        total += r;
    }
    printf("%d inputs replayed through %zu fuzz targets: no crash, every promise kept\n", total,
           sizeof targets / sizeof targets[0]);
    return 0;
}
