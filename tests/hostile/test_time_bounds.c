/*
 * Time bounded by the input's size, measured as work, not time: the steps
 * the subject and prefix lookups take on a handle (c3d__work_done, counted
 * in src/kinds.c) for files declaring many subjects over many points.
 * Before, every point's subject walked the subject list once per subject
 * (c3d_subject_prefix itself walked the list): points x subjects^2 steps,
 * 12-60 s for `c3dtool info` on a 47 KB file.  Now c3d_point_subjects,
 * c3d_point_kinds and c3d_points_of_kind hash the prefixes once: the work
 * is at most a small constant times (points + subjects), and grows 4-fold
 * (not 16- or 64-fold) when both counts do.  The answers agree with the
 * one-point calls.
 */
#include "c3d_internal.h"
#include "c3dgen.h"
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

/* A file of n points (labels "P<s>:M<i>", s = i % n) and n subjects with
 * prefixes "P<s>:", the lists laid out as 3-dimensional char arrays
 * (width x 255 x n/255) as the hostile files had them. */
static uint8_t *many_subjects(size_t n, size_t *size)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    const int width = 16;
    char *labels = malloc(n * (size_t)width), *names = malloc(n * (size_t)width),
         *prefixes = malloc(n * (size_t)width);
    for (size_t i = 0; i < n; i++) {
        char buf[64];
        snprintf(buf, sizeof buf, "P%zu:M%zu", (i * 7u) % n, i);
        memset(labels + i * (size_t)width, ' ', (size_t)width);
        memcpy(labels + i * (size_t)width, buf, strlen(buf));
        snprintf(buf, sizeof buf, "Subject%zu", i);
        memset(names + i * (size_t)width, ' ', (size_t)width);
        memcpy(names + i * (size_t)width, buf, strlen(buf));
        snprintf(buf, sizeof buf, "P%zu:", i);
        memset(prefixes + i * (size_t)width, ' ', (size_t)width);
        memcpy(prefixes + i * (size_t)width, buf, strlen(buf));
    }
    int dims[3] = {width, 255, (int)(n / 255)};
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_group(g, 2, "SUBJECTS", "");
    c3dgen_param_int(g, "POINT", "USED", (long)n);
    c3dgen_param_float(g, "POINT", "SCALE", -1.0);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_int(g, "POINT", "FRAMES", 1);
    c3dgen_param_data_start(g);
    c3dgen_param_raw(g, 1, "LABELS", C3DGEN_CHAR, 3, dims, NULL, labels, "");
    c3dgen_param_int(g, "SUBJECTS", "USED", (long)n);
    c3dgen_param_int(g, "SUBJECTS", "USES_PREFIXES", 1);
    c3dgen_param_raw(g, 2, "NAMES", C3DGEN_CHAR, 3, dims, NULL, names, "");
    c3dgen_param_raw(g, 2, "LABEL_PREFIXES", C3DGEN_CHAR, 3, dims, NULL, prefixes, "");
    c3dgen_set_data(g, 1, (uint32_t)n, 0, 1);
    uint8_t *bytes = c3dgen_build(g, size);
    c3dgen_free(g);
    free(labels);
    free(names);
    free(prefixes);
    return bytes;
}

/* Work of the bulk calls on a file of n points and n subjects. */
static uint64_t bulk_work(test_ctx *t, size_t n, int check_agreement)
{
    size_t size = 0;
    uint8_t *bytes = many_subjects(n, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f == NULL) {
        free(bytes);
        return UINT64_MAX;
    }
    CHECK_EQ_UINT(c3d_subject_count(f), n);
    long *subjects = calloc(n, sizeof *subjects);
    size_t *lens = calloc(n, sizeof *lens);
    c3d_kind *kinds = calloc(n, sizeof *kinds);
    uint32_t *of = calloc(n, sizeof *of);
    uint64_t before = c3d__work_done(f);
    CHECK(c3d_point_subjects(f, subjects, lens, n) == C3D_OK);
    CHECK(c3d_point_kinds(f, kinds, n) == C3D_OK);
    size_t count = 0;
    CHECK(c3d_points_of_kind(f, C3D_KIND_MARKER, "Subject3", of, n, &count) == C3D_OK);
    uint64_t work = c3d__work_done(f) - before;
    /* point i has prefix P<(7i) % n>: */
    size_t wrong = 0;
    for (size_t i = 0; i < n; i++) {
        char want[32];
        int w = snprintf(want, sizeof want, "P%zu:", (i * 7u) % n);
        if (subjects[i] != (long)((i * 7u) % n) || lens[i] != (size_t)w) wrong++;
    }
    CHECK_MSG(wrong == 0, "%zu of %zu points got the wrong subject", wrong, n);
    CHECK_EQ_UINT(count, 1); /* the one point whose prefix is P3: */
    CHECK(c3d_point_subjects(f, NULL, NULL, 1) == C3D_ERR_INVALID_ARG);
    if (check_agreement)
        for (size_t i = 0; i < n; i++) {
            CHECK(c3d_point_subject(f, i) == subjects[i]);
            CHECK(c3d_point_label_unprefixed(f, i) == c3d_point_label(f, i) + lens[i]);
        }
    free(subjects);
    free(lens);
    free(kinds);
    free(of);
    c3d_close(f);
    free(bytes);
    return work;
}

static void test_subjects_linear(test_ctx *t)
{
    uint64_t small = bulk_work(t, 255u * 2u, 1), large = bulk_work(t, 255u * 8u, 0);
    REQUIRE(small != UINT64_MAX && large != UINT64_MAX);
    printf("    work: %llu steps for 510 points x 510 subjects, %llu for 2040 x 2040\n",
           (unsigned long long)small, (unsigned long long)large);
    /* three bulk calls, each one pass over the subjects and a few probes
     * per point (one per distinct prefix length, here 4) */
    CHECK_MSG(large <= 3u * 16u * 2040u, "%llu steps for 2040 points and subjects",
              (unsigned long long)large);
    CHECK_MSG(large <= 6u * small, "work grew %.1f-fold for 4-fold counts",
              (double)large / (double)small);
}

/* Pairing two files' points by label (c3dtool diff): one hash of the
 * labels, not a c3d_point_index per label (23-26 s for diff A A on a file
 * declaring 65535 points). */
static void test_label_match_linear(test_ctx *t)
{
    uint64_t work[2];
    size_t counts[2] = {510, 2040};
    for (int k = 0; k < 2; k++) {
        size_t n = counts[k], size = 0, wrong = 0;
        uint8_t *bytes = many_subjects(n, &size);
        c3d_file *f = OPEN_MEM(bytes, size, NULL);
        REQUIRE(f != NULL);
        long *m = calloc(n, sizeof *m);
        uint64_t before = c3d__work_done(f);
        CHECK(c3d_point_match(f, f, m, n) == C3D_OK);
        work[k] = c3d__work_done(f) - before;
        for (size_t i = 0; i < n; i++)
            if (m[i] != (long)i || (i % 97 == 0 && c3d_point_index(f, c3d_point_label(f, i)) != m[i]))
                wrong++;
        CHECK_MSG(wrong == 0, "%zu of %zu labels paired wrongly", wrong, n);
        CHECK(c3d_analog_match(f, f, NULL, 0) == C3D_OK);
        CHECK(c3d_point_match(f, NULL, m, n) == C3D_ERR_INVALID_ARG);
        free(m);
        c3d_close(f);
        free(bytes);
    }
    printf("    work: %llu steps to pair 510 labels, %llu for 2040\n",
           (unsigned long long)work[0], (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 8u * 2040u, "%llu steps for 2040 labels", (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 6u * work[0], "work grew %.1f-fold for 4-fold counts",
              (double)work[1] / (double)work[0]);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_subjects_linear);
    TEST_RUN(&t, test_label_match_linear);
    return test_finish(&t);
}
