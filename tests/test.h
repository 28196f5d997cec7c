/*
 * Minimal unit-test support: no global state.  Each test is a function
 * taking `test_ctx *t`; the CHECK macros use that `t`.
 *
 *   static void test_something(test_ctx *t) { CHECK_EQ_INT(1 + 1, 2); }
 *   int main(void) { test_ctx t = TEST_INIT; TEST_RUN(&t, test_something);
 *                    return test_finish(&t); }
 *
 * A failed CHECK prints file:line, the expression and the values, marks
 * the test failed and continues; REQUIRE also returns from the test
 * function.  test_finish() returns 1 if anything failed, 77 (ctest
 * SKIP_RETURN_CODE) if every test skipped, else 0.
 */
#ifndef C3D_TEST_H
#define C3D_TEST_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

typedef struct test_ctx {
    const char *name; /* current test */
    int checks;
    int failures;    /* in the whole run */
    int test_failed; /* in the current test */
    int tests, failed_tests, skipped_tests, current_skipped;
} test_ctx;

#define TEST_INIT                                                                                  \
    {                                                                                              \
        NULL, 0, 0, 0, 0, 0, 0, 0                                                                  \
    }

#if defined(__GNUC__) || defined(__clang__)
#define TEST_PRINTF_(f, a) __attribute__((format(printf, f, a)))
#else
#define TEST_PRINTF_(f, a)
#endif

/* Records a failure at file:line and prints the message; returns 0. */
static inline int test_fail_at(test_ctx *t, const char *file, int line)
{
    t->failures++;
    t->test_failed = 1;
    fprintf(stderr, "%s:%d: FAIL in %s: ", file, line, t->name ? t->name : "?");
    return 0;
}

TEST_PRINTF_(4, 5)
static inline int test_failf(test_ctx *t, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    test_fail_at(t, file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 0;
}

/* Counts a check; on failure records it with the message.  Returns ok. */
TEST_PRINTF_(5, 6)
static inline int test_check(test_ctx *t, int ok, const char *file, int line, const char *fmt, ...)
{
    va_list ap;
    t->checks++;
    if (ok) return 1;
    test_fail_at(t, file, line);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    return 0;
}

#define TEST_FAIL_(...) test_failf(t, __FILE__, __LINE__, __VA_ARGS__)

/* CHECK and CHECK_MSG evaluate to 1 on success, 0 on failure. */
#define CHECK(cond)          test_check(t, (cond) ? 1 : 0, __FILE__, __LINE__, "%s", #cond)
#define CHECK_MSG(cond, ...) test_check(t, (cond) ? 1 : 0, __FILE__, __LINE__, __VA_ARGS__)

#define CHECK_EQ_INT(a, b)                                                                         \
    do {                                                                                           \
        long long a_ = (long long)(a), b_ = (long long)(b);                                        \
        t->checks++;                                                                               \
        if (a_ != b_) TEST_FAIL_("%s == %s: got %lld, expected %lld", #a, #b, a_, b_);             \
    } while (0)

#define CHECK_EQ_UINT(a, b)                                                                        \
    do {                                                                                           \
        unsigned long long a_ = (unsigned long long)(a);                                           \
        unsigned long long b_ = (unsigned long long)(b);                                           \
        t->checks++;                                                                               \
        if (a_ != b_) TEST_FAIL_("%s == %s: got %llu, expected %llu", #a, #b, a_, b_);             \
    } while (0)

/* |a - b| <= tol; NaN never matches (use CHECK(isnan(x)) for NaN). */
#define CHECK_NEAR(a, b, tol)                                                                      \
    do {                                                                                           \
        double a_ = (double)(a), b_ = (double)(b);                                                 \
        t->checks++;                                                                               \
        if (!(fabs(a_ - b_) <= (double)(tol)))                                                     \
            TEST_FAIL_("%s == %s (tol %g): got %.9g, expected %.9g", #a, #b, (double)(tol), a_,    \
                       b_);                                                                        \
    } while (0)

/* Exact floating equality (bit-identical values other than NaN). */
#define CHECK_EQ_DBL(a, b) CHECK_NEAR(a, b, 0.0)

#define CHECK_EQ_STR(a, b)                                                                         \
    do {                                                                                           \
        const char *a_ = (a), *b_ = (b);                                                           \
        t->checks++;                                                                               \
        if (a_ == NULL || b_ == NULL || strcmp(a_, b_) != 0)                                       \
            TEST_FAIL_("%s == %s: got \"%s\", expected \"%s\"", #a, #b, a_ ? a_ : "(null)",        \
                       b_ ? b_ : "(null)");                                                        \
    } while (0)

#define CHECK_EQ_MEM(a, b, n)                                                                      \
    do {                                                                                           \
        t->checks++;                                                                               \
        if (memcmp((a), (b), (n)) != 0)                                                            \
            TEST_FAIL_("%s == %s (%zu bytes) differ", #a, #b, (size_t)(n));                        \
    } while (0)

/* Stop the current test when cond is false (e.g. before dereferencing). */
#define REQUIRE(cond)                                                                              \
    do {                                                                                           \
        if (!CHECK(cond)) return;                                                                  \
    } while (0)

/* Mark the current test skipped, with a reason, and return from it. */
#define SKIP(...)                                                                                  \
    do {                                                                                           \
        printf("SKIP: %s: ", t->name);                                                             \
        printf(__VA_ARGS__);                                                                       \
        putchar('\n');                                                                             \
        t->current_skipped = 1;                                                                    \
        return;                                                                                    \
    } while (0)

#define TEST_RUN(ctx, fn)                                                                          \
    do {                                                                                           \
        test_ctx *tc_ = (ctx);                                                                     \
        tc_->name = #fn;                                                                           \
        tc_->test_failed = 0;                                                                      \
        tc_->current_skipped = 0;                                                                  \
        tc_->tests++;                                                                              \
        fn(tc_);                                                                                   \
        if (tc_->test_failed)                                                                      \
            tc_->failed_tests++;                                                                   \
        else if (tc_->current_skipped)                                                             \
            tc_->skipped_tests++;                                                                  \
        printf("%-4s %s\n",                                                                        \
               tc_->test_failed       ? "FAIL"                                                     \
               : tc_->current_skipped ? "SKIP"                                                     \
                                      : "ok",                                                      \
               #fn);                                                                               \
        fflush(stdout);                                                                            \
    } while (0)

static inline int test_finish(const test_ctx *t)
{
    printf("%d tests, %d failed, %d skipped, %d checks, %d failed checks\n", t->tests,
           t->failed_tests, t->skipped_tests, t->checks, t->failures);
    if (t->failures) return 1;
    if (t->tests > 0 && t->skipped_tests == t->tests) return 77;
    return 0;
}

#endif /* C3D_TEST_H */
