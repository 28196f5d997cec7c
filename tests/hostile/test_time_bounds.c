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
 *
 * Parameter lookups (c3d__param, c3d_find_param, c3d_find_group) were a
 * pass over the list; they are hashed, made at open and kept by edits: a
 * few slots per lookup (c3d__param_probed).  c3dtool diff paired
 * parameters with a pass over the other file per parameter (5.8 s for
 * `diff A A` on a 126 KB file of 9000 parameters); it sorts them
 * (tools/param_pairs.c, comparisons counted).
 *
 * The kind lists POINT:TYPE_GROUPS names were each checked against the
 * pairs before them (pairs^2 / 2 comparisons, a 3-dimensional TYPE_GROUPS
 * holds 32 512 pairs); one hash of the names now, each probe counted.
 * Renaming or removing a point asked, for every list entry naming it,
 * every point's subject (entries x points x subjects steps): whether some
 * point still answers to the old name is found once.
 */
#include "c3d_internal.h"
#include "c3dgen.h"
#include "param_pairs.h"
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
            if (m[i] != (long)i ||
                (i % 97 == 0 && c3d_point_index(f, c3d_point_label(f, i)) != m[i]))
                wrong++;
        CHECK_MSG(wrong == 0, "%zu of %zu labels paired wrongly", wrong, n);
        CHECK(c3d_analog_match(f, f, NULL, 0) == C3D_OK);
        CHECK(c3d_point_match(f, NULL, m, n) == C3D_ERR_INVALID_ARG);
        free(m);
        c3d_close(f);
        free(bytes);
    }
    printf("    work: %llu steps to pair 510 labels, %llu for 2040\n", (unsigned long long)work[0],
           (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 8u * 2040u, "%llu steps for 2040 labels", (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 6u * work[0], "work grew %.1f-fold for 4-fold counts",
              (double)work[1] / (double)work[0]);
}

/* A file of n parameters TEST:P0 .. TEST:P<n-1> (int16 i), every tenth
 * repeated (a duplicate record: lookups find the first). */
static uint8_t *many_params(size_t n, size_t *size)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_group(g, 2, "TEST", "");
    c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_param_float(g, "POINT", "SCALE", -1.0);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_int(g, "POINT", "FRAMES", 1);
    c3dgen_param_data_start(g);
    for (size_t i = 0; i < n; i++) {
        char name[32];
        snprintf(name, sizeof name, "P%zu", i);
        c3dgen_param_int(g, "TEST", name, (long)i);
        if (i % 10 == 0) c3dgen_param_int(g, "TEST", name, -1);
    }
    c3dgen_set_data(g, 1, 0, 0, 1);
    uint8_t *bytes = c3dgen_build(g, size);
    c3dgen_free(g);
    return bytes;
}

/* Probes of looking every parameter up by name; checks each answer. */
static uint64_t lookup_probes(test_ctx *t, const c3d_file *f, size_t n, const char *group)
{
    uint64_t total = 0;
    size_t wrong = 0;
    for (size_t i = 0; i < n; i++) {
        char name[32];
        size_t probes = 0;
        int32_t v = -2;
        snprintf(name, sizeof name, (i & 1) ? "p%zu" : "P%zu", i); /* case does not matter */
        const c3d_param *p = c3d__param_probed(f, group, name, &probes);
        if (!p || c3d_param_int(p, 0, &v) != C3D_OK || v != (int32_t)i) wrong++;
        total += probes;
    }
    CHECK_MSG(wrong == 0, "%zu of %zu lookups found the wrong parameter", wrong, n);
    CHECK(c3d__param(f, group, "NOPE") == NULL);
    return total;
}

static void test_param_lookup_hashed(test_ctx *t)
{
    size_t counts[2] = {1000, 4000};
    uint64_t probes[2];
    for (int k = 0; k < 2; k++) {
        size_t n = counts[k], size = 0;
        uint8_t *bytes = many_params(n, &size);
        c3d_file *f = OPEN_MEM(bytes, size, NULL);
        REQUIRE(f != NULL);
        CHECK_EQ_UINT(c3d_param_count(f), 5u + n + (n + 9) / 10);
        probes[k] = lookup_probes(t, f, n, "test");
        CHECK(c3d_find_group(f, "Test") == c3d_group_at(f, 1));
        CHECK(c3d_find_param(f, "TEST:P7") == c3d__param(f, "TEST", "P7"));
        if (k == 1) {
            /* edits keep the table: added, replaced, removed, and a failed
             * multi-parameter edit given back */
            int16_t v = 5;
            CHECK(c3d_set_param(f, "NEW:Q1", C3D_TYPE_INT16, 0, NULL, &v, NULL) == C3D_OK);
            CHECK(c3d_find_param(f, "new:q1") != NULL);
            CHECK(c3d_find_group(f, "NEW") != NULL);
            CHECK(c3d_remove_param(f, "TEST:P3") == C3D_OK);
            CHECK(c3d_find_param(f, "TEST:P3") == NULL);
            CHECK(c3d_find_param(f, "TEST:P3999") != NULL);
            CHECK(c3d_remove_param(f, "TEST:P0") == C3D_OK); /* the duplicate is found now */
            const c3d_param *dup = c3d_find_param(f, "TEST:P0");
            int32_t dv = 0;
            CHECK(dup != NULL && c3d_param_int(dup, 0, &dv) == C3D_OK && dv == -1);
            CHECK(c3d_remove_group(f, "NEW") == C3D_OK);
            CHECK(c3d_find_param(f, "NEW:Q1") == NULL && c3d_find_group(f, "NEW") == NULL);
            size_t before = 0;
            CHECK(c3d__param_probed(f, "TEST", "P3998", &before) != NULL && before <= 8);
        }
        c3d_close(f);
        free(bytes);
    }
    printf("    probes: %llu to look up 1000 parameters, %llu for 4000\n",
           (unsigned long long)probes[0], (unsigned long long)probes[1]);
    /* a pass over the list took n^2 / 2 (8 000 000 for 4000) */
    CHECK_MSG(probes[1] <= 4u * 4000u, "%llu probes for 4000 lookups",
              (unsigned long long)probes[1]);
    CHECK_MSG(probes[1] <= 6u * probes[0], "probes grew %.1f-fold for 4-fold counts",
              (double)probes[1] / (double)probes[0]);
}

/* c3dtool diff's pairing: every parameter with its namesake, duplicates in
 * order, in about n log n comparisons. */
static void test_param_pairing_sorted(test_ctx *t)
{
    size_t counts[2] = {1000, 4000};
    uint64_t work[2];
    for (int k = 0; k < 2; k++) {
        size_t n = counts[k], size = 0, wrong = 0;
        uint8_t *bytes = many_params(n, &size);
        c3d_file *a = OPEN_MEM(bytes, size, NULL), *b = OPEN_MEM(bytes, size, NULL);
        REQUIRE(a != NULL && b != NULL);
        int16_t v = 1;
        CHECK(c3d_set_param(b, "EXTRA:ONLY_B", C3D_TYPE_INT16, 0, NULL, &v, NULL) == C3D_OK);
        size_t na = c3d_param_count(a), nb = c3d_param_count(b);
        long *ab = malloc(na * sizeof *ab), *ba = malloc(nb * sizeof *ba);
        work[k] = 0;
        REQUIRE(cli_pair_params(a, b, ab, ba, &work[k]) == 0);
        for (size_t i = 0; i < na; i++)
            if (ab[i] != (long)i || ba[i] != (long)i) wrong++;
        CHECK_MSG(wrong == 0, "%zu of %zu parameters paired wrongly", wrong, na);
        CHECK(ba[nb - 1] == -1);
        free(ab);
        free(ba);
        c3d_close(a);
        c3d_close(b);
        free(bytes);
    }
    printf("    comparisons: %llu to pair 1000 parameters, %llu for 4000\n",
           (unsigned long long)work[0], (unsigned long long)work[1]);
    /* 2n items: 2n log2(2n) is about 103 000 for 4000 (a pass per
     * parameter: 8 000 000) */
    CHECK_MSG(work[1] <= 2u * 8800u * 14u, "%llu comparisons for 4000 parameters",
              (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 6u * work[0], "comparisons grew %.1f-fold for 4-fold counts",
              (double)work[1] / (double)work[0]);
}

/* Three points; POINT:TYPE_GROUPS of `pairs` pairs (a char array
 * 8 x 255 x m) naming lists L0 .. L<pairs/2 - 1> twice each, type ANGLE
 * then FORCE (the first pair decides); POINT:L0 names point 0. */
static uint8_t *many_type_groups(size_t pairs, size_t *size)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    const int width = 8;
    size_t n = 2 * pairs;
    char *tg = malloc(n * (size_t)width);
    for (size_t k = 0; k < pairs; k++) {
        char name[32];
        snprintf(name, sizeof name, "L%zu", k % (pairs / 2));
        memset(tg + 2 * k * (size_t)width, ' ', 2 * (size_t)width);
        memcpy(tg + 2 * k * (size_t)width, name, strlen(name));
        memcpy(tg + (2 * k + 1) * (size_t)width, k < pairs / 2 ? "ANGLE" : "FORCE", 5);
    }
    int dims[3] = {width, 255, (int)(n / 255)};
    const char *labels[3] = {"A", "B", "C"};
    const char *l0[1] = {"A"};
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", 3);
    c3dgen_param_float(g, "POINT", "SCALE", -1.0);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_int(g, "POINT", "FRAMES", 1);
    c3dgen_param_data_start(g);
    c3dgen_param_strings(g, "POINT", "LABELS", 3, labels, 0);
    c3dgen_param_raw(g, 1, "TYPE_GROUPS", C3DGEN_CHAR, 3, dims, NULL, tg, "");
    c3dgen_param_strings(g, "POINT", "L0", 1, l0, 0);
    c3dgen_set_data(g, 1, 3, 0, 1);
    uint8_t *bytes = c3dgen_build(g, size);
    c3dgen_free(g);
    free(tg);
    return bytes;
}

/* An allocator that refuses everything once *refuse is set. */
static void *refusing_malloc(void *ctx, size_t n)
{
    return *(int *)ctx ? NULL : malloc(n);
}
static void *refusing_realloc(void *ctx, void *p, size_t n)
{
    return *(int *)ctx ? NULL : realloc(p, n);
}
static void plain_free(void *ctx, void *p)
{
    (void)ctx;
    free(p);
}

/* Without memory for the hash the one-point calls still answer (the
 * pairs checked against the pairs before them). */
static void test_type_groups_without_memory(test_ctx *t)
{
    size_t size = 0;
    int refuse = 0;
    uint8_t *bytes = many_type_groups(510, &size);
    c3d_allocator al = {refusing_malloc, refusing_realloc, plain_free, &refuse};
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.allocator = &al;
    c3d_file *f = NULL;
    REQUIRE(c3d_open_memory(&f, bytes, size, &opt, NULL) == C3D_OK);
    c3d_kind k = C3D_KIND_OTHER, all[3];
    refuse = 1;
    CHECK(c3d_point_kind(f, 0, &k) == C3D_OK && k == C3D_KIND_ANGLE);
    CHECK(c3d_point_unit(f, 0) != NULL);
    CHECK(c3d_point_kinds(f, all, 3) == C3D_ERR_NOMEM);
    refuse = 0;
    c3d_close(f);
    free(bytes);
}

static void test_type_groups_linear(test_ctx *t)
{
    size_t counts[2] = {510, 2040};
    uint64_t work[2];
    for (int k = 0; k < 2; k++) {
        size_t size = 0;
        uint8_t *bytes = many_type_groups(counts[k], &size);
        c3d_file *f = OPEN_MEM(bytes, size, NULL);
        REQUIRE(f != NULL);
        c3d_kind kinds[3] = {C3D_KIND_OTHER, C3D_KIND_OTHER, C3D_KIND_OTHER}, one = C3D_KIND_OTHER;
        uint64_t before = c3d__work_done(f);
        CHECK(c3d_point_kinds(f, kinds, 3) == C3D_OK);
        CHECK(c3d_point_kind(f, 0, &one) == C3D_OK);
        work[k] = c3d__work_done(f) - before;
        CHECK(kinds[0] == C3D_KIND_ANGLE && one == C3D_KIND_ANGLE); /* the first pair decides */
        CHECK(kinds[1] == C3D_KIND_MARKER && kinds[2] == C3D_KIND_MARKER);
        c3d_close(f);
        free(bytes);
    }
    printf("    work: %llu steps for 510 TYPE_GROUPS pairs, %llu for 2040\n",
           (unsigned long long)work[0], (unsigned long long)work[1]);
    /* two calls, each a probe or two per pair, every one counted
     * (pairwise: 2 x 2 080 000 comparisons, uncounted) */
    CHECK_MSG(work[0] >= 2u * 510u, "%llu steps counted for 510 pairs",
              (unsigned long long)work[0]);
    CHECK_MSG(work[1] <= 2u * 4u * 2040u + 200u, "%llu steps for 2040 pairs",
              (unsigned long long)work[1]);
    CHECK_MSG(work[1] <= 6u * work[0], "work grew %.1f-fold for 4-fold counts",
              (double)work[1] / (double)work[0]);
}

/* Renaming a point that a list names 255 times, among n points and n
 * subjects (many_subjects; POINT:ANGLES added). */
static uint64_t rename_work(test_ctx *t, size_t n)
{
    size_t size = 0;
    uint8_t *bytes = many_subjects(n, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    free(bytes);
    if (f == NULL) return UINT64_MAX;
    const char *first = c3d_point_label(f, 0);
    char **entries = malloc(255 * sizeof *entries);
    for (size_t i = 0; i < 255; i++) entries[i] = (char *)(uintptr_t)first;
    uint64_t work = UINT64_MAX;
    char *old = strdup(first);
    if (c3d__put_string_list(f, "POINT", "ANGLES", entries, 255) == C3D_OK) {
        c3d_kind k = C3D_KIND_OTHER;
        uint64_t before = c3d__work_done(f);
        CHECK(c3d_set_point_label(f, 0, "Renamed") == C3D_OK);
        work = c3d__work_done(f) - before;
        CHECK(c3d_point_kind(f, 0, &k) == C3D_OK && k == C3D_KIND_ANGLE);
        /* the old name went: no point answers to it */
        const c3d_param *angles = c3d_find_param(f, "POINT:ANGLES");
        size_t renamed = 0, stale = 0;
        for (size_t i = 0; angles && i < c3d_param_elements(angles); i++) {
            renamed += strcmp(c3d_param_string(angles, i), "Renamed") == 0;
            stale += strcmp(c3d_param_string(angles, i), old) == 0;
        }
        CHECK_MSG(renamed == 1 && stale == 0, "ANGLES: %zu renamed, %zu old entries", renamed,
                  stale);
    }
    free(old);
    free(entries);
    c3d_close(f);
    return work;
}

static void test_rename_linear(test_ctx *t)
{
    uint64_t small = rename_work(t, 510), large = rename_work(t, 2040);
    REQUIRE(small != UINT64_MAX && large != UINT64_MAX);
    printf("    work: %llu steps to rename among 510 points x 510 subjects, %llu for 2040\n",
           (unsigned long long)small, (unsigned long long)large);
    /* 255 entries x points x subjects was 1 061 000 000 steps for 2040 */
    CHECK_MSG(large <= 64u * 2040u, "%llu steps for 2040", (unsigned long long)large);
    CHECK_MSG(large <= 6u * small, "work grew %.1f-fold for 4-fold counts",
              (double)large / (double)small);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_type_groups_linear);
    TEST_RUN(&t, test_type_groups_without_memory);
    TEST_RUN(&t, test_rename_linear);
    TEST_RUN(&t, test_param_lookup_hashed);
    TEST_RUN(&t, test_param_pairing_sorted);
    TEST_RUN(&t, test_subjects_linear);
    TEST_RUN(&t, test_label_match_linear);
    return test_finish(&t);
}
