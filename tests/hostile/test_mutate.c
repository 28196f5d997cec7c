/*
 * Mutation test over real files (test_robust.c does the same for the
 * example): sample files truncated at every 512-byte block boundary and at
 * random offsets, and with random bytes and 16-bit words changed (seeded,
 * so every run is the same).  Every case must open or fail with a filled
 * c3d_error; what opens is walked through every accessor with the API's
 * promises checked (fz_walk_all), and strict mode must agree with the
 * lenient open.  A case that takes longer than its time bound is a hang.
 * Skipped (77) without the sample files.
 */
#include "hostile.h"

/* Small and varied: Intel/DEC/MIPS, int/float, vendors, a size that is no
 * multiple of 512, force plates, a damaged parameter section (760 KB in
 * all: about 4600 cases, 2 s natively, 50 s under ASan at -O0). */
static const char *const files[] = {
    "sample_16/basketball.c3d", "sample_27/kyowadengyo.c3d",
    "sample_02/dec_int.c3d",    "sample_02/sgi_real.c3d",
    "sample_30/admarche2.c3d",  "sample_10/TYPE-2.C3D",
    "sample_10/TYPE-3.c3d",     "sample_18/bad_parameter_section.c3d",
};

#define RANDOM_CUTS    40
#define BYTE_MUTATIONS 250
#define WORD_MUTATIONS 100

typedef struct stats {
    long cases, opened;
    double slowest;
    char slowest_case[300];
} stats;

static uint32_t next_rand(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

/* One case: the first n bytes of buf, in an exact-size copy so that ASan
 * and valgrind see any read past the end. */
static void run_case(test_ctx *t, stats *s, const uint8_t *buf, size_t n, const char *what)
{
    uint8_t *copy = malloc(n ? n : 1);
    if (!CHECK(copy != NULL)) return;
    memcpy(copy, buf, n);
    fz_set_context(what);
    double t0 = hz_now();
    hz_arm();
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, copy, n, NULL, &err);
    if (st == C3D_OK) {
        s->opened++;
        fz_walk_all(f);
        fz_check_strict(copy, n, 0, f);
    } else {
        CHECK_MSG(f == NULL && err.code == st && err.message != NULL,
                  "%s: failed open (%s) without a filled c3d_error", what, c3d_strerror(st));
    }
    c3d_close(f);
    hz_disarm();
    double dt = hz_now() - t0;
    /* triage: HOSTILE_DUMP=DIR keeps the bytes of cases slower than 1 s */
    const char *dump = getenv("HOSTILE_DUMP");
    if (dump != NULL && dt > 1.0) {
        char path[4096];
        snprintf(path, sizeof path, "%s/slow-%ld.c3d", dump, s->cases);
        c3dgen_write_file(path, copy, n);
        printf("  slow (%.2f s): %s -> %s\n", dt, what, path);
    }
    if (dt > s->slowest) {
        s->slowest = dt;
        snprintf(s->slowest_case, sizeof s->slowest_case, "%s", what);
    }
    s->cases++;
    free(copy);
}

static void mutate_file(test_ctx *t, stats *s, const char *rel, uint32_t seed)
{
    char path[4096], what[300];
    snprintf(path, sizeof path, "%s/%s", samples_dir(), rel);
    size_t size = 0;
    uint8_t *bytes = hz_read_file(path, &size);
    if (bytes == NULL) {
        printf("  (%s absent, skipped)\n", rel);
        return;
    }
    /* where the structure is: header and parameters (the data start) */
    size_t structure = size;
    c3d_file *f = NULL;
    if (c3d_open_memory(&f, bytes, size, NULL, NULL) == C3D_OK) {
        c3d_info info;
        c3d_file_info(f, &info);
        if (info.data_start >= 2 && (size_t)(info.data_start - 1) * 512 < size)
            structure = (size_t)(info.data_start - 1) * 512;
    }
    c3d_close(f);

    for (size_t n = 0; n <= size; n += 512) {
        snprintf(what, sizeof what, "%s cut at %zu", rel, n);
        run_case(t, s, bytes, n, what);
    }
    for (int i = 0; i < RANDOM_CUTS; i++) {
        size_t n = next_rand(&seed) % (size + 1);
        snprintf(what, sizeof what, "%s cut at %zu", rel, n);
        run_case(t, s, bytes, n, what);
    }
    uint8_t *m = malloc(size);
    if (!CHECK(m != NULL)) {
        free(bytes);
        return;
    }
    for (int round = 0; round < BYTE_MUTATIONS; round++) {
        memcpy(m, bytes, size);
        int count = 1 + (int)(next_rand(&seed) % 4);
        for (int k = 0; k < count; k++) {
            size_t range = (next_rand(&seed) % 4) ? structure : size;
            size_t pos = next_rand(&seed) % range;
            uint32_t r = next_rand(&seed);
            if (r & 1)
                m[pos] = (uint8_t)(r >> 16);
            else
                m[pos] ^= (uint8_t)(1u << ((r >> 8) % 8));
        }
        snprintf(what, sizeof what, "%s byte mutation %d (seed 0x%08x)", rel, round, seed);
        run_case(t, s, m, size, what);
    }
    static const uint16_t words[] = {0, 1, 2, 255, 256, 0x7FFF, 0x8000, 0xFFFF, 0xFFFE, 12345};
    for (int round = 0; round < WORD_MUTATIONS; round++) {
        memcpy(m, bytes, size);
        size_t pos = (next_rand(&seed) % (structure / 2)) * 2;
        uint32_t r = next_rand(&seed);
        uint16_t v =
            (r & 3) ? words[(r >> 2) % (sizeof words / sizeof words[0])] : (uint16_t)(r >> 16);
        m[pos] = (uint8_t)(v & 0xFF);
        m[pos + 1] = (uint8_t)(v >> 8);
        snprintf(what, sizeof what, "%s word %zu = 0x%04x", rel, pos, v);
        run_case(t, s, m, size, what);
    }
    free(m);
    free(bytes);
}

static void test_sample_mutations(test_ctx *t)
{
    HZ_NEED_SAMPLES();
    stats s;
    memset(&s, 0, sizeof s);
    uint32_t seed = 0xC3D0A11Bu;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++)
        mutate_file(t, &s, files[i], seed + (uint32_t)i * 7919u);
    printf("  %ld cases, %ld opened; slowest %.3f s (%s)\n", s.cases, s.opened, s.slowest,
           s.slowest_case);
    CHECK(s.cases > 1000);
    CHECK(s.opened > 0);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_sample_mutations);
    return test_finish(&t);
}
