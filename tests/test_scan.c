/*
 * C3D_OPEN_SCAN_DATA: a parameters-only open that reads the data section
 * through for the diagnostics of its values.  It reports exactly the
 * diagnostics and summary of a full open (every encoding with the quirks
 * that give such diagnostics, an integer file whose POINT:SCALE overflows,
 * the sample files), through every door, and its memory does not grow
 * with the file.
 */
#include "perf_util.h"

/* ---- comparing a scan with a full open ------------------------------------------ */

enum door { DOOR_MEMORY, DOOR_PATH, DOOR_IO };

static c3d_status open_door(enum door door, const pu_file *pf, unsigned flags, pu_counting *pa,
                            c3d_file **out)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    c3d_allocator al = pa ? pu_counting_allocator(pa) : (c3d_allocator){0};
    o.allocator = pa ? &al : NULL;
    o.flags = flags;
    if (door == DOOR_IO) {
        pu_io m = {pf->bytes, pf->size, 0, 7, 0, 0}; /* 7-byte reads */
        c3d_io io = pu_io_of(&m);
        return c3d_open_io(out, &io, &o, NULL);
    }
    if (door == DOOR_PATH) {
        char path[256];
        if (pu_temp_file(pf->bytes, pf->size, path, sizeof path) != 0) return C3D_ERR_IO;
        c3d_status st = c3d_open_path(out, path, &o, NULL);
        remove(path);
        return st;
    }
    return c3d_open_memory(out, pf->bytes, pf->size, &o, NULL);
}

/* Same diagnostics (code, offset, message, in order), same summary and the
 * same rotation summary; why says the first difference. */
static int same_report(const c3d_file *a, const c3d_file *b, char *why, size_t cap)
{
    size_t n = c3d_diagnostic_count(a);
    if (n != c3d_diagnostic_count(b)) {
        snprintf(why, cap, "%zu diagnostics against %zu", n, c3d_diagnostic_count(b));
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        c3d_diagnostic x, y;
        if (c3d_diagnostic_at(a, i, &x) != C3D_OK || c3d_diagnostic_at(b, i, &y) != C3D_OK ||
            x.code != y.code || x.offset != y.offset || strcmp(x.message, y.message) != 0) {
            snprintf(why, cap, "diagnostic %zu differs", i);
            return 0;
        }
    }
    c3d_info ia, ib;
    c3d_file_info(a, &ia);
    c3d_file_info(b, &ib);
    if (ia.frames != ib.frames || ia.points != ib.points ||
        ia.analog_channels != ib.analog_channels || ia.analog_format != ib.analog_format) {
        snprintf(why, cap, "summaries differ");
        return 0;
    }
    size_t segs = c3d_rotation_count(a);
    if (segs != c3d_rotation_count(b) || c3d_rotation_frames(a) != c3d_rotation_frames(b) ||
        c3d_rotation_ratio(a) != c3d_rotation_ratio(b)) {
        snprintf(why, cap, "rotation summaries differ");
        return 0;
    }
    for (size_t s = 0; s < segs; s++) {
        const char *la = c3d_rotation_label(a, s), *lb = c3d_rotation_label(b, s);
        if ((la == NULL) != (lb == NULL) || (la && strcmp(la, lb) != 0)) {
            snprintf(why, cap, "rotation label %zu differs", s);
            return 0;
        }
    }
    return 1;
}

/* A full open against a scan of pf through door; 1 when they agree. */
static int check_scan(test_ctx *t, const pu_file *pf, enum door door)
{
    static const char *const doors[] = {"memory", "path", "io"};
    c3d_file *full = NULL, *scan = NULL;
    c3d_status a = open_door(door, pf, 0, NULL, &full);
    c3d_status b = open_door(door, pf, C3D_OPEN_PARAMS_ONLY | C3D_OPEN_SCAN_DATA, NULL, &scan);
    int ok = 1;
    CHECK_MSG(a == b, "%s (%s): full open %s, scan %s", pf->name, doors[door], c3d_strerror(a),
              c3d_strerror(b));
    if (a == C3D_OK && b == C3D_OK) {
        char why[128] = "";
        ok = same_report(full, scan, why, sizeof why);
        CHECK_MSG(ok, "%s (%s): %s", pf->name, doors[door], why);
        CHECK(c3d_points(scan) == NULL && c3d_analog_raw(scan) == NULL &&
              c3d_rotations(scan) == NULL);
    }
    c3d_close(full);
    c3d_close(scan);
    return ok && a == b;
}

static size_t count_code(const c3d_file *f, c3d_diagnostic_code code)
{
    size_t k = 0;
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK && d.code == code) k++;
    }
    return k;
}

/* ---- tests ------------------------------------------------------------------ */

/* Every encoding with invalid points' coordinates, int16 fourth words and
 * NaN coordinates (the two value diagnostics), through the three doors;
 * and a short data section. */
static void test_encodings(test_ctx *t)
{
    static const int procs[] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    for (int i = 0; i < 3; i++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++)
            for (unsigned trunc = 0; trunc <= PU_QUIRK_TRUNCATED; trunc += PU_QUIRK_TRUNCATED) {
                unsigned quirks = PU_QUIRK_INVALID_COORDS | PU_QUIRK_WORD4 | PU_QUIRK_NAN |
                                  PU_QUIRK_DEC_PATTERNS | trunc;
                pu_file pf;
                memset(&pf, 0, sizeof pf);
                snprintf(pf.name, sizeof pf.name, "proc %d storage %d quirks %u", procs[i], storage,
                         quirks);
                pf.bytes =
                    pu_build(procs[i], storage, 3000, 40, 8, 4, quirks, 7u + (unsigned)i, &pf.size);
                REQUIRE(pf.bytes != NULL);
                for (int d = DOOR_MEMORY; d <= DOOR_IO; d++) check_scan(t, &pf, (enum door)d);
                if (storage == C3DGEN_FLOAT && procs[i] != C3DGEN_DEC) {
                    /* the test sees the diagnostics it compares */
                    c3d_file *f = NULL;
                    REQUIRE(open_door(DOOR_MEMORY, &pf, C3D_OPEN_PARAMS_ONLY | C3D_OPEN_SCAN_DATA,
                                      NULL, &f) == C3D_OK);
                    CHECK_MSG(count_code(f, C3D_DIAG_DATA_VALUE) == 2,
                              "%s: %zu value diagnostics, not 2", pf.name,
                              count_code(f, C3D_DIAG_DATA_VALUE));
                    c3d_close(f);
                }
                free(pf.bytes);
            }
}

/* Integer words times a POINT:SCALE so large that a coordinate overflows
 * float: the full open reads those points invalid and says so; the scan
 * must decode such a file too. */
static void test_integer_overflow(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 1, "POINT", "points");
    c3dgen_param_int(g, "POINT", "USED", 3);
    c3dgen_param_float(g, "POINT", "SCALE", 1.0e36);
    c3dgen_param_float(g, "POINT", "RATE", 100.0);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", 4);
    c3dgen_set_data(g, 4, 3, 0, 0);
    for (uint32_t f = 0; f < 4; f++) {
        c3dgen_point(g, f, 0, 1, 2, 3, 0);
        c3dgen_point(g, f, 1, 30000, 2, 3, 0); /* 3e40: not a float */
        c3dgen_point(g, f, 2, 0, 0, 0, -1);
    }
    pu_file pf;
    memset(&pf, 0, sizeof pf);
    snprintf(pf.name, sizeof pf.name, "integer overflow");
    pf.bytes = c3dgen_build(g, &pf.size);
    c3dgen_free(g);
    REQUIRE(pf.bytes != NULL);
    check_scan(t, &pf, DOOR_MEMORY);
    c3d_file *f = NULL;
    REQUIRE(open_door(DOOR_MEMORY, &pf, C3D_OPEN_PARAMS_ONLY | C3D_OPEN_SCAN_DATA, NULL, &f) ==
            C3D_OK);
    CHECK_EQ_UINT(count_code(f, C3D_DIAG_DATA_VALUE), 1);
    c3d_close(f);
    free(pf.bytes);
}

/* The scan holds about one chunk whatever the file's size (the full open
 * of the same 30 MB holds all of it); without C3D_OPEN_PARAMS_ONLY the
 * flag changes nothing. */
static void test_memory_bounded(test_ctx *t)
{
    pu_file pf;
    memset(&pf, 0, sizeof pf);
    snprintf(pf.name, sizeof pf.name, "large");
    pf.bytes = pu_build(C3DGEN_INTEL, C3DGEN_FLOAT, 30000, 60, 20, 4, PU_QUIRK_NAN, 3, &pf.size);
    REQUIRE(pf.bytes != NULL);
    for (int d = DOOR_MEMORY; d <= DOOR_IO; d++) {
        pu_counting pa = {0};
        c3d_file *f = NULL;
        REQUIRE(open_door((enum door)d, &pf, C3D_OPEN_PARAMS_ONLY | C3D_OPEN_SCAN_DATA, &pa, &f) ==
                C3D_OK);
        CHECK_MSG(atomic_load(&pa.peak) < ((size_t)3 << 20),
                  "door %d: the scan of %zu bytes peaked at %zu", d, pf.size,
                  atomic_load(&pa.peak));
        CHECK(count_code(f, C3D_DIAG_DATA_VALUE) == 1);
        c3d_close(f);
        CHECK_EQ_UINT(atomic_load(&pa.live), 0);
    }
    pu_counting pa = {0};
    c3d_file *f = NULL;
    REQUIRE(open_door(DOOR_MEMORY, &pf, C3D_OPEN_SCAN_DATA, &pa, &f) == C3D_OK);
    CHECK(c3d_points(f) != NULL && atomic_load(&pa.peak) > pf.size);
    c3d_close(f);
    free(pf.bytes);
}

static void test_samples(test_ctx *t)
{
    pu_files fs = {0};
    if (pu_add_samples(&fs) == 0) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    size_t agree = 0;
    for (size_t i = 0; i < fs.count; i++) agree += (size_t)check_scan(t, &fs.items[i], DOOR_PATH);
    printf("  %zu of %zu sample files: the scan reports what a full open does\n", agree, fs.count);
    pu_free_files(&fs);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_encodings);
    TEST_RUN(&t, test_integer_overflow);
    TEST_RUN(&t, test_memory_bounded);
    TEST_RUN(&t, test_samples);
    return test_finish(&t);
}
