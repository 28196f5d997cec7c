/*
 * Corpus test over the c3d.org sample files: shared declarations.
 *
 * The expected numbers in corpus_table.c, corpus_spot.c and corpus_equiv.c
 * were NOT captured from libc3d.  They come from the sample READMEs where
 * those give figures, and otherwise from a throw-away Python decoder written
 * from shared/spec/C3D-FORMAT.md (struct-level decoding of the header,
 * parameter records and data words).  That decoder is deliberately not part
 * of the repository; each table says how its numbers were checked.
 *
 * Self-contained on purpose (no dependency on the other tests' helpers).
 */
#ifndef C3D_CORPUS_H
#define C3D_CORPUS_H

#include "c3d.h"

#include <stddef.h>
#include <stdint.h>

typedef struct corpus_ctx {
    const char *dir;   /* sample directory */
    const char *where; /* current file (relative name) for messages */
    long checks;
    long failures;
    long quiet_after; /* stop printing after this many failures per file */
    long file_failures;
} corpus_ctx;

#if defined(__GNUC__) || defined(__clang__)
#define CORPUS_PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define CORPUS_PRINTF(a, b)
#endif

/* Records a failure (always counted; printed unless the file already printed
 * ctx->quiet_after failures).  Returns 0 so it can be used in expressions. */
int corpus_fail(corpus_ctx *cx, const char *file, int line, const char *fmt, ...)
    CORPUS_PRINTF(4, 5);

#define CX_FAIL(cx, ...) corpus_fail((cx), __FILE__, __LINE__, __VA_ARGS__)

/* Each evaluates to 1 when the check holds. */
#define CX_CHECK(cx, cond, ...) ((cx)->checks++, (cond) ? 1 : CX_FAIL((cx), __VA_ARGS__))

int corpus_eq_u(corpus_ctx *cx, const char *file, int line, const char *what,
                unsigned long long got, unsigned long long expected);
int corpus_eq_i(corpus_ctx *cx, const char *file, int line, const char *what, long long got,
                long long expected);
/* |got - expected| <= tol; NaN expected matches only NaN. */
int corpus_near(corpus_ctx *cx, const char *file, int line, const char *what, double got,
                double expected, double tol);
int corpus_eq_str(corpus_ctx *cx, const char *file, int line, const char *what, const char *got,
                  const char *expected);

#define CX_EQ_U(cx, what, got, exp)                                                                \
    corpus_eq_u((cx), __FILE__, __LINE__, (what), (unsigned long long)(got),                       \
                (unsigned long long)(exp))
#define CX_EQ_I(cx, what, got, exp)                                                                \
    corpus_eq_i((cx), __FILE__, __LINE__, (what), (long long)(got), (long long)(exp))
#define CX_NEAR(cx, what, got, exp, tol)                                                           \
    corpus_near((cx), __FILE__, __LINE__, (what), (double)(got), (double)(exp), (double)(tol))
#define CX_EQ_STR(cx, what, got, exp) corpus_eq_str((cx), __FILE__, __LINE__, (what), (got), (exp))

/* Set the file that messages refer to (resets the per-file print budget). */
void corpus_set_file(corpus_ctx *cx, const char *rel);

/* dir + "/" + rel in a static-free caller buffer; returns buf. */
char *corpus_path(const corpus_ctx *cx, const char *rel, char *buf, size_t size);

/* Whole file into a malloc'd buffer; NULL on failure. */
uint8_t *corpus_read_file(const char *path, size_t *size);

/* Open the sample `rel` through c3d_open_path; a failure is a test failure
 * (prints the error) and returns NULL. */
c3d_file *corpus_open(corpus_ctx *cx, const char *rel, unsigned flags);

/* The three doors.  Each fills *err and returns the status. */
c3d_status corpus_open_path(const char *path, unsigned flags, c3d_file **out, c3d_error *err);
c3d_status corpus_open_memory(const uint8_t *bytes, size_t size, unsigned flags, c3d_file **out,
                              c3d_error *err);
/* c3d_open_io over a memory buffer whose read callback returns at most
 * `chunk` bytes per call (short reads are legal for c3d_io). */
c3d_status corpus_open_io(const uint8_t *bytes, size_t size, size_t chunk, unsigned flags,
                          c3d_file **out, c3d_error *err);

size_t corpus_diag_count(const c3d_file *f, c3d_diagnostic_code code);
void corpus_print_diags(const c3d_file *f);
const char *corpus_diag_name(int code);

/* The test groups (each file of the corpus test provides one or more). */
void corpus_test_table(corpus_ctx *cx);
void corpus_test_doors(corpus_ctx *cx);
void corpus_test_equiv_sample01(corpus_ctx *cx);
void corpus_test_equiv_sample02(corpus_ctx *cx);
void corpus_test_spot_points(corpus_ctx *cx);
void corpus_test_spot_analog(corpus_ctx *cx);
void corpus_test_events(corpus_ctx *cx);
void corpus_test_labels_params(corpus_ctx *cx);

/* Relative names of all sample files (the table rows), for other groups. */
size_t corpus_file_count(void);
const char *corpus_file_at(size_t i);

#endif /* C3D_CORPUS_H */
