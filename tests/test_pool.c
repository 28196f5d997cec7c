/*
 * c3d_pool: opens through a pool give the same handles as opens without
 * one; the arrays a close frees are handed to the next open of the same
 * shape (the pool's counts and the arrays' addresses say so); a smaller
 * file takes a kept block of up to twice its need, a much smaller one a
 * new block; at most max_bytes of free blocks are kept; handles still
 * open when the pool is freed stay usable and release the pool when the
 * last closes; edits that grow arrays through the pool's realloc keep the
 * values; two threads sharing one pool open and close files in turn.
 */
#include "perf_util.h"

#include <pthread.h>

static c3d_status open_pooled(const pu_file *pf, c3d_pool *pool, c3d_file **out)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.allocator = c3d_pool_allocator(pool);
    c3d_status st = c3d_open_memory(out, pf->bytes, pf->size, &o, NULL);
    /* the derived arrays too, so that every array of the handle is made */
    if (st == C3D_OK) st = c3d_prepare(*out, C3D_DERIVED_ALL, NULL);
    return st;
}

static pu_file make_file(uint32_t frames, uint32_t points, unsigned seed)
{
    pu_file pf;
    memset(&pf, 0, sizeof pf);
    snprintf(pf.name, sizeof pf.name, "synthetic %u frames", frames);
    pf.bytes = pu_build(C3DGEN_INTEL, C3DGEN_FLOAT, frames, points, 16, 4, 0, seed, &pf.size);
    return pf;
}

static c3d_pool_stats stats_of(c3d_pool *pool)
{
    c3d_pool_stats s;
    c3d_pool_info(pool, &s);
    return s;
}

/* Same values as without a pool; the second open of the same shape gets
 * the first one's blocks back. */
static void test_reuse(test_ctx *t)
{
    pu_file pf = make_file(10000, 40, 3);
    REQUIRE(pf.bytes != NULL);
    c3d_pool *pool = c3d_pool_new(0);
    REQUIRE(pool != NULL);
    c3d_file *ref = NULL, *a = NULL, *b = NULL;
    REQUIRE(c3d_open_memory(&ref, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    REQUIRE(open_pooled(&pf, pool, &a) == C3D_OK);
    char why[256] = "";
    CHECK_MSG(pu_same_handles(ref, a, why, sizeof why), "pooled open differs: %s", why);
    c3d_pool_stats s1 = stats_of(pool);
    CHECK(s1.reused == 0);
    CHECK(s1.allocated >= 5); /* points, residuals, word4, raw and physical analog */
    CHECK(s1.outstanding > s1.allocated);
    const float *points = c3d_points(a);
    const double *phys = c3d_analog_physical(a);
    c3d_close(a);
    c3d_pool_stats s2 = stats_of(pool);
    CHECK(s2.outstanding == 0);
    CHECK(s2.kept_blocks == s1.allocated);
    CHECK(s2.kept_bytes > 0);
    REQUIRE(open_pooled(&pf, pool, &b) == C3D_OK);
    c3d_pool_stats s3 = stats_of(pool);
    CHECK_MSG(s3.reused == s1.allocated, "reused %llu of %llu blocks",
              (unsigned long long)s3.reused, (unsigned long long)s1.allocated);
    CHECK(s3.allocated == s1.allocated);
    CHECK(s3.kept_blocks == 0);
    /* the same blocks again (each array the size it had before) */
    CHECK((const void *)c3d_points(b) == (const void *)points);
    CHECK((const void *)c3d_analog_physical(b) == (const void *)phys);
    CHECK_MSG(pu_same_handles(ref, b, why, sizeof why), "reused blocks give other values: %s", why);
    c3d_close(b);
    c3d_close(ref);
    c3d_pool_free(pool);
    free(pf.bytes);
}

/* A file of 15 % the frames takes none of the kept blocks (more than twice
 * its arrays: they stay for a larger file); one of 70 % takes some. */
static void test_fit(test_ctx *t)
{
    pu_file big = make_file(16000, 40, 5), mid = make_file(11200, 40, 6),
            small = make_file(2400, 40, 7);
    REQUIRE(big.bytes && mid.bytes && small.bytes);
    c3d_pool *pool = c3d_pool_new(0);
    REQUIRE(pool != NULL);
    c3d_file *f = NULL;
    REQUIRE(open_pooled(&big, pool, &f) == C3D_OK);
    c3d_close(f);
    REQUIRE(open_pooled(&small, pool, &f) == C3D_OK);
    c3d_pool_stats s = stats_of(pool);
    CHECK_MSG(s.reused == 0, "a file of 15%% the size took %llu kept blocks",
              (unsigned long long)s.reused);
    CHECK(s.allocated > 5); /* its own blocks of 1 MiB and more */
    c3d_close(f);
    REQUIRE(open_pooled(&mid, pool, &f) == C3D_OK);
    c3d_file *ref = NULL;
    REQUIRE(c3d_open_memory(&ref, mid.bytes, mid.size, NULL, NULL) == C3D_OK);
    char why[256] = "";
    CHECK_MSG(pu_same_handles(ref, f, why, sizeof why), "in larger blocks: %s", why);
    CHECK_MSG(stats_of(pool).reused > 0, "a file of 70%% the size reused no block");
    c3d_close(ref);
    c3d_close(f);
    c3d_pool_free(pool);
    free(big.bytes);
    free(mid.bytes);
    free(small.bytes);
}

/* max_bytes bounds what is kept. */
static void test_limit(test_ctx *t)
{
    pu_file pf = make_file(4000, 40, 9);
    REQUIRE(pf.bytes != NULL);
    const size_t limit = (size_t)3 << 20;
    c3d_pool *pool = c3d_pool_new(limit);
    REQUIRE(pool != NULL);
    c3d_file *f = NULL;
    REQUIRE(open_pooled(&pf, pool, &f) == C3D_OK);
    c3d_close(f);
    c3d_pool_stats s = stats_of(pool);
    CHECK_MSG(s.kept_bytes <= limit, "kept %zu bytes over a limit of %zu", s.kept_bytes, limit);
    CHECK(s.kept_blocks >= 1);
    CHECK(s.outstanding == 0);
    c3d_pool_free(pool);
    free(pf.bytes);
}

/* The pool freed under open handles: they stay usable; the last close
 * releases it (valgrind and ASan see no leak and no use after free). */
static void test_free_while_open(test_ctx *t)
{
    pu_file pf = make_file(3000, 30, 11);
    REQUIRE(pf.bytes != NULL);
    c3d_pool *pool = c3d_pool_new(0);
    REQUIRE(pool != NULL);
    c3d_file *a = NULL, *b = NULL, *ref = NULL;
    REQUIRE(open_pooled(&pf, pool, &a) == C3D_OK);
    REQUIRE(open_pooled(&pf, pool, &b) == C3D_OK);
    c3d_pool_free(pool);
    REQUIRE(c3d_open_memory(&ref, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    char why[256] = "";
    CHECK_MSG(pu_same_handles(ref, a, why, sizeof why), "after c3d_pool_free: %s", why);
    /* an edit that grows arrays goes through the freed pool's realloc */
    CHECK(c3d_set_frame_count(a, 3500) == C3D_OK);
    CHECK(c3d_set_frame_count(b, 100) == C3D_OK);
    c3d_close(a);
    CHECK(c3d_file_info(b, &(c3d_info){0}) == C3D_OK);
    c3d_close(b);
    c3d_close(ref);
    c3d_pool_free(NULL);
    CHECK(c3d_pool_allocator(NULL) == NULL);
    free(pf.bytes);
}

/* Values kept across a realloc that moves a pooled block. */
static void test_grow(test_ctx *t)
{
    pu_file pf = make_file(2000, 30, 13);
    REQUIRE(pf.bytes != NULL);
    c3d_pool *pool = c3d_pool_new(0);
    REQUIRE(pool != NULL);
    c3d_file *f = NULL, *ref = NULL;
    REQUIRE(open_pooled(&pf, pool, &f) == C3D_OK);
    REQUIRE(c3d_open_memory(&ref, pf.bytes, pf.size, NULL, NULL) == C3D_OK);
    REQUIRE(c3d_set_frame_count(f, 8000) == C3D_OK);
    REQUIRE(c3d_set_frame_count(ref, 8000) == C3D_OK);
    char why[256] = "";
    CHECK_MSG(pu_same_handles(ref, f, why, sizeof why), "grown through the pool: %s", why);
    void *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    CHECK(c3d_save_memory(f, NULL, &a, &na, NULL) == C3D_OK);
    CHECK(c3d_save_memory(ref, NULL, &b, &nb, NULL) == C3D_OK);
    CHECK(na == nb && a && b && memcmp(a, b, na) == 0);
    c3d_free(a);
    c3d_free(b);
    c3d_close(f);
    c3d_close(ref);
    c3d_pool_free(pool);
    free(pf.bytes);
}

typedef struct worker {
    const pu_file *pf;
    c3d_pool *pool;
    int failures;
} worker;

static void *open_in_turn(void *arg)
{
    worker *w = arg;
    for (int i = 0; i < 20; i++) {
        c3d_file *f = NULL;
        if (open_pooled(w->pf, w->pool, &f) != C3D_OK) {
            w->failures++;
            continue;
        }
        c3d_info in;
        if (c3d_file_info(f, &in) != C3D_OK || in.frames != 6000) w->failures++;
        c3d_close(f);
    }
    return NULL;
}

static void test_threads(test_ctx *t)
{
    pu_file pf = make_file(6000, 30, 17);
    REQUIRE(pf.bytes != NULL);
    c3d_pool *pool = c3d_pool_new(0);
    REQUIRE(pool != NULL);
    worker w[2] = {{&pf, pool, 0}, {&pf, pool, 0}};
    pthread_t th;
    REQUIRE(pthread_create(&th, NULL, open_in_turn, &w[1]) == 0);
    open_in_turn(&w[0]);
    pthread_join(th, NULL);
    CHECK(w[0].failures == 0 && w[1].failures == 0);
    c3d_pool_stats s = stats_of(pool);
    CHECK(s.outstanding == 0);
    CHECK_MSG(s.reused > 0, "40 opens of one file reused no block");
    c3d_pool_free(pool);
    free(pf.bytes);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_reuse);
    TEST_RUN(&t, test_fit);
    TEST_RUN(&t, test_limit);
    TEST_RUN(&t, test_free_while_open);
    TEST_RUN(&t, test_grow);
    TEST_RUN(&t, test_threads);
    return test_finish(&t);
}
