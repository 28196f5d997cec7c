/*
 * test_corpus: libc3d against the 61 c3d.org sample files.
 *
 * Asserts values, not just that files open.  Expected numbers come from
 * the samples' README.txt files and from an independent decoder (see
 * corpus.h); none were captured from libc3d.
 *
 * The sample directory is the compile-time C3D_SAMPLES_DIR (CMake cache
 * variable of the same name), overridden at run time by the environment
 * variable C3D_SAMPLES.  When it is absent the test prints
 * "SKIP: samples not found at <path>" and exits 77.
 *
 * Usage: test_corpus [GROUP...]   groups: table doors equiv01 equiv02
 *                                 points analog events labels
 */
#include "corpus.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#ifndef C3D_SAMPLES_DIR
#define C3D_SAMPLES_DIR "../shared/c3d-samples"
#endif

typedef struct group {
    const char *name;
    void (*run)(corpus_ctx *);
} group;

static const group groups[] = {
    {"table", corpus_test_table},
    {"doors", corpus_test_doors},
    {"equiv01", corpus_test_equiv_sample01},
    {"equiv02", corpus_test_equiv_sample02},
    {"points", corpus_test_spot_points},
    {"analog", corpus_test_spot_analog},
    {"events", corpus_test_events},
    {"labels", corpus_test_labels_params},
};

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

int main(int argc, char **argv)
{
    const char *dir = getenv("C3D_SAMPLES");
    if (dir == NULL || dir[0] == '\0') dir = C3D_SAMPLES_DIR;
    if (!is_dir(dir)) {
        printf("SKIP: samples not found at %s\n", dir);
        return 77;
    }
    /* The sample set must be the one this test describes. */
    char probe[4096];
    snprintf(probe, sizeof probe, "%s/%s", dir, "sample_01/Eb015pi.c3d");
    FILE *fp = fopen(probe, "rb");
    if (fp == NULL) {
        printf("SKIP: samples not found at %s (no sample_01/Eb015pi.c3d)\n", dir);
        return 77;
    }
    fclose(fp);

    corpus_ctx cx;
    memset(&cx, 0, sizeof cx);
    cx.dir = dir;
    cx.quiet_after = 25;

    int failed_groups = 0, ran = 0;
    for (size_t g = 0; g < sizeof groups / sizeof groups[0]; g++) {
        int selected = argc <= 1;
        for (int a = 1; a < argc; a++)
            if (strcmp(argv[a], groups[g].name) == 0) selected = 1;
        if (!selected) continue;
        long before = cx.failures, checks = cx.checks;
        groups[g].run(&cx);
        ran++;
        long nf = cx.failures - before;
        printf("%-4s %-8s (%ld checks, %ld failed)\n", nf ? "FAIL" : "ok", groups[g].name,
               cx.checks - checks, nf);
        fflush(stdout);
        failed_groups += nf != 0;
    }
    if (ran == 0) {
        fprintf(stderr, "test_corpus: no such group\n");
        return 2;
    }
    printf("%d groups, %d failed; %ld checks, %ld failed; samples at %s\n", ran, failed_groups,
           cx.checks, cx.failures, dir);
    return cx.failures ? 1 : 0;
}
