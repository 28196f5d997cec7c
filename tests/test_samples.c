/*
 * The c3d.org sample files, read in place from C3D_SAMPLES (environment)
 * or C3D_SAMPLES_DIR (build setting, default <repo>/../shared/c3d-samples).
 * Without them every test here is skipped (exit 77) with a message.
 */
#include "testutil.h"

#include <dirent.h>
#include <sys/stat.h>

static int have_samples(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

#define NEED_SAMPLES()                                                                             \
    do {                                                                                           \
        if (!have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());     \
    } while (0)

static c3d_file *open_sample(test_ctx *t, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", samples_dir(), rel);
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_path(&f, path, NULL, &err);
    CHECK_MSG(st == C3D_OK, "open %s: %s \"%s\" at %llu", rel, c3d_strerror(st),
              err.message ? err.message : "", (unsigned long long)err.offset);
    return st == C3D_OK ? f : NULL;
}

/* Files that hold the same data in different encodings must decode to the
 * same numbers: within one scale unit, and identically within a storage
 * kind when `exact` (sample_02's writer rounded a few values differently
 * per variant: the stored words differ by one). */
static void compare_set(test_ctx *t, const char *const *names, const int *is_int, int n, int exact)
{
    c3d_file *files[6] = {NULL};
    for (int i = 0; i < n; i++) files[i] = open_sample(t, names[i]);
    for (int i = 1; i < n; i++) {
        c3d_file *a = files[0], *b = files[i];
        if (a == NULL || b == NULL) continue;
        c3d_info ia, ib;
        c3d_file_info(a, &ia);
        c3d_file_info(b, &ib);
        CHECK_EQ_UINT(ib.points, ia.points);
        CHECK_EQ_UINT(ib.frames, ia.frames);
        CHECK_EQ_UINT(ib.analog_channels, ia.analog_channels);
        CHECK_EQ_UINT(c3d_param_count(b), c3d_param_count(a));
        if (ib.points != ia.points || ib.frames != ia.frames) continue;
        const float *pa = c3d_points(a), *pb = c3d_points(b);
        if (pa == NULL || pb == NULL) {
            CHECK(pa == NULL && pb == NULL);
            continue;
        }
        double tol = exact && is_int[0] == is_int[i] ? 1e-4 : fabs(ia.point_scale) * 1.01;
        size_t nv = (size_t)ia.frames * ia.points * 3, bad = 0;
        for (size_t k = 0; k < nv; k++) {
            if (isnan(pa[k]) != isnan(pb[k]) ||
                (!isnan(pa[k]) && fabs(pa[k] - pb[k]) > tol + 1e-6 * fabs(pa[k]))) {
                if (bad++ < 3)
                    CHECK_MSG(0, "%s vs %s: value %zu: %g vs %g", names[0], names[i], k,
                              (double)pa[k], (double)pb[k]);
            }
        }
        CHECK_MSG(bad == 0, "%s vs %s: %zu of %zu point values differ", names[0], names[i], bad,
                  nv);
        const float *ca = c3d_analog_raw(a), *cb = c3d_analog_raw(b);
        if (ca != NULL && cb != NULL) {
            size_t na = (size_t)c3d_analog_samples(a) * ia.analog_channels;
            size_t abad = 0;
            for (size_t k = 0; k < na; k++) abad += fabs(ca[k] - cb[k]) > (exact ? 1e-3 : 1.001);
            CHECK_MSG(abad == 0, "%s vs %s: %zu of %zu analog samples differ", names[0], names[i],
                      abad, na);
        }
    }
    for (int i = 0; i < n; i++) c3d_close(files[i]);
}

static void test_sample01_six_variants(test_ctx *t)
{
    NEED_SAMPLES();
    const char *const names[6] = {"sample_01/Eb015pi.c3d", "sample_01/Eb015vi.c3d",
                                  "sample_01/Eb015si.c3d", "sample_01/Eb015pr.c3d",
                                  "sample_01/Eb015vr.c3d", "sample_01/Eb015sr.c3d"};
    const int is_int[6] = {1, 1, 1, 0, 0, 0};
    compare_set(t, names, is_int, 6, 1);
    c3d_file *f = open_sample(t, "sample_01/Eb015vr.c3d");
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_INT(info.processor, C3D_PROC_DEC);
        CHECK_EQ_INT(info.storage, C3D_STORAGE_FLOAT);
        c3d_close(f);
    }
}

static void test_sample02_six_variants(test_ctx *t)
{
    NEED_SAMPLES();
    const char *const names[6] = {"sample_02/pc_int.c3d",   "sample_02/dec_int.c3d",
                                  "sample_02/sgi_int.c3d",  "sample_02/pc_real.c3d",
                                  "sample_02/dec_real.c3d", "sample_02/sgi_real.c3d"};
    const int is_int[6] = {1, 1, 1, 0, 0, 0};
    compare_set(t, names, is_int, 6, 0);
    c3d_file *f = open_sample(t, "sample_02/sgi_real.c3d");
    if (f != NULL) {
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_INT(info.processor, C3D_PROC_MIPS);
        CHECK(info.events > 0); /* header events, per the README */
        c3d_close(f);
    }
}

/* Every sample: opens (or fails with a status and message), and what it
 * reports is consistent with its own parameters. */
static void check_any(test_ctx *t, const char *path, int *opened)
{
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_path(&f, path, NULL, &err);
    if (st != C3D_OK) {
        CHECK(f == NULL);
        CHECK_EQ_INT(err.code, st);
        CHECK(err.message != NULL);
        printf("  %s: not opened: %s (%s)\n", path, c3d_strerror(st),
               err.message ? err.message : "");
        return;
    }
    (*opened)++;
    c3d_info info;
    CHECK_EQ_INT(c3d_file_info(f, &info), C3D_OK);
    const c3d_param *used = c3d_find_param(f, "POINT:USED");
    uint32_t u;
    /* the reader may prefer the header's count when POINT:USED does not fit
     * the data (sample_27), but then it must say so */
    if (used != NULL && c3d_param_uint(used, 0, &u) == C3D_OK && u != info.points)
        CHECK_MSG(diag_count(f, C3D_DIAG_HEADER_MISMATCH) > 0,
                  "%s: POINT:USED %u, info.points %u, no diagnostic", path, u, info.points);
    CHECK_MSG(info.last_frame + 1 == info.first_frame + info.frames,
              "%s: first %u last %u frames %u", path, info.first_frame, info.last_frame,
              info.frames);
    for (size_t p = 0; p < info.points; p++)
        if (!CHECK(c3d_point_label(f, p) != NULL)) break;
    for (size_t c = 0; c < info.analog_channels; c++)
        if (!CHECK(c3d_analog_label(f, c) != NULL)) break;
    if (info.frames > 0 && info.points > 0) CHECK(c3d_points(f) != NULL);
    if (info.frames > 0 && info.analog_channels > 0 && info.samples_per_frame > 0)
        CHECK(c3d_analog_physical(f) != NULL);
    CHECK_EQ_UINT(c3d_event_count(f), info.events);
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        CHECK(c3d_event_at(f, i, &e) == C3D_OK && e.label != NULL);
    }
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        CHECK(c3d_diagnostic_at(f, i, &d) == C3D_OK && d.message != NULL &&
              strchr(d.message, '\n') == NULL);
    }
    printf("  %s: %u points %u channels %u frames, %zu diagnostics\n", path, info.points,
           info.analog_channels, info.frames, c3d_diagnostic_count(f));
    c3d_close(f);
}

static int is_c3d_name(const char *name)
{
    size_t n = strlen(name);
    if (n < 4) return 0;
    const char *e = name + n - 4;
    return e[0] == '.' && (e[1] | 0x20) == 'c' && e[2] == '3' && (e[3] | 0x20) == 'd';
}

static void test_every_sample_opens(test_ctx *t)
{
    NEED_SAMPLES();
    DIR *top = opendir(samples_dir());
    REQUIRE(top != NULL);
    int files = 0, opened = 0;
    struct dirent *d;
    while ((d = readdir(top)) != NULL) {
        if (d->d_name[0] == '.') continue;
        char sub[1024];
        snprintf(sub, sizeof sub, "%s/%s", samples_dir(), d->d_name);
        DIR *dir = opendir(sub);
        if (dir == NULL) continue;
        struct dirent *e;
        while ((e = readdir(dir)) != NULL) {
            if (!is_c3d_name(e->d_name)) continue;
            char path[2048];
            snprintf(path, sizeof path, "%s/%s", sub, e->d_name);
            files++;
            check_any(t, path, &opened);
        }
        closedir(dir);
    }
    closedir(top);
    printf("  %d sample files, %d opened\n", files, opened);
    CHECK(files >= 50);
    /* all but the deliberately broken parameter section should open */
    CHECK_MSG(opened >= files - 1, "only %d of %d sample files opened", opened, files);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_sample01_six_variants);
    TEST_RUN(&t, test_sample02_six_variants);
    TEST_RUN(&t, test_every_sample_opens);
    return test_finish(&t);
}
