/*
 * Parameter section: groups and parameters in file order, ids, locks,
 * types, dims, descriptions, offsets, lookup, typed getters, strings,
 * understated block counts, parameters before their group, orphans.
 */
#include "testutil.h"

enum {
    R_FIRST,
    R_POINT,
    R_USED,
    R_SCALE,
    R_RATE,
    R_DATA_START,
    R_FRAMES,
    R_ANALOG,
    R_AUSED,
    R_EXTRA,
    R_NEG,
    R_BYTES,
    R_FLOATS,
    R_STR,
    R_STRS,
    R_CUBE,
    R_CH,
    R_EMPTY,
    R_SEVEN,
    R_MIXED,
    R_LOST,
    R_DUP1,
    R_DUPX1,
    R_DUP2,
    R_DUPX2,
    R_COUNT
};

static c3dgen *params_file(int proc, int rec[R_COUNT])
{
    c3dgen *g = c3dgen_new(proc, C3DGEN_INT);
    double v;
    v = 42;
    rec[R_FIRST] = c3dgen_param_raw(g, 3, "FIRST", C3DGEN_INT16, 0, NULL, &v, NULL, "before group");
    rec[R_POINT] = c3dgen_group(g, 1, "POINT", "points");
    rec[R_USED] = c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_lock(g, rec[R_USED]);
    rec[R_SCALE] = c3dgen_param_float(g, "POINT", "SCALE", 0.1);
    rec[R_RATE] = c3dgen_param_float(g, "POINT", "RATE", 100.0);
    rec[R_DATA_START] = c3dgen_param_data_start(g);
    rec[R_FRAMES] = c3dgen_param_int(g, "POINT", "FRAMES", 0);
    rec[R_ANALOG] = c3dgen_group(g, 2, "ANALOG", "analog");
    c3dgen_lock(g, rec[R_ANALOG]);
    rec[R_AUSED] = c3dgen_param_int(g, "ANALOG", "USED", 0);

    rec[R_EXTRA] = c3dgen_group(g, 3, "EXTRA", "extra group");
    char longdesc[256];
    memset(longdesc, 'd', 255);
    longdesc[255] = '\0';
    rec[R_NEG] = c3dgen_param_int(g, "EXTRA", "NEG", -1);
    c3dgen_describe(g, rec[R_NEG], longdesc);
    const double bytes[3] = {0, 200, 255};
    int d3[1] = {3};
    rec[R_BYTES] = c3dgen_param_raw(g, 3, "BYTES", C3DGEN_BYTE, 1, d3, bytes, NULL, NULL);
    const double floats[6] = {0.5, 1.5, 2.5, -3.5, 1e10, -0.0};
    int d23[2] = {2, 3};
    rec[R_FLOATS] =
        c3dgen_param_raw(g, 3, "FLOATS", C3DGEN_FLOAT32, 2, d23, floats, NULL, "2 by 3");
    int d8[1] = {8};
    rec[R_STR] = c3dgen_param_raw(g, 3, "STR", C3DGEN_CHAR, 1, d8, NULL, "abc \0 \0\0", NULL);
    const char *const strs[3] = {"one", "two", "three"};
    rec[R_STRS] = c3dgen_param_strings(g, "EXTRA", "STRS", 3, strs, 5);
    int d222[3] = {2, 2, 2};
    rec[R_CUBE] = c3dgen_param_raw(g, 3, "CUBE", C3DGEN_CHAR, 3, d222, NULL, "abcdefgh", NULL);
    rec[R_CH] = c3dgen_param_raw(g, 3, "CH", C3DGEN_CHAR, 0, NULL, NULL, "X", NULL);
    int d0[1] = {0};
    rec[R_EMPTY] = c3dgen_param_raw(g, 3, "EMPTY", C3DGEN_INT16, 1, d0, NULL, NULL, NULL);
    int d7[7] = {1, 2, 1, 2, 1, 2, 1};
    const double seven[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    rec[R_SEVEN] = c3dgen_param_raw(g, 3, "SEVEN", C3DGEN_BYTE, 7, d7, seven, NULL, NULL);
    v = 3.0;
    rec[R_MIXED] = c3dgen_param_raw(g, 3, "Mixed", C3DGEN_FLOAT32, 0, NULL, &v, NULL, "mixed case");
    c3dgen_lock(g, rec[R_MIXED]);
    v = 5;
    rec[R_LOST] = c3dgen_param_raw(g, 9, "LOST", C3DGEN_INT16, 0, NULL, &v, NULL, NULL);
    rec[R_DUP1] = c3dgen_group(g, 10, "DUP", "first");
    v = 1;
    rec[R_DUPX1] = c3dgen_param_raw(g, 10, "X", C3DGEN_INT16, 0, NULL, &v, NULL, NULL);
    rec[R_DUP2] = c3dgen_group(g, 11, "DUP", "second");
    v = 2;
    rec[R_DUPX2] = c3dgen_param_raw(g, 11, "X", C3DGEN_INT16, 0, NULL, &v, NULL, NULL);
    return g;
}

typedef struct expect_rec {
    int is_group;
    const char *name;
    const char *group; /* owning group name for parameters */
    int id;
    int locked;
    int type;
    int ndims;
} expect_rec;

static const expect_rec expected[R_COUNT] = {
    {0, "FIRST", "EXTRA", 3, 0, C3D_TYPE_INT16, 0},
    {1, "POINT", NULL, 1, 0, 0, 0},
    {0, "USED", "POINT", 1, 1, C3D_TYPE_INT16, 0},
    {0, "SCALE", "POINT", 1, 0, C3D_TYPE_FLOAT, 0},
    {0, "RATE", "POINT", 1, 0, C3D_TYPE_FLOAT, 0},
    {0, "DATA_START", "POINT", 1, 0, C3D_TYPE_INT16, 0},
    {0, "FRAMES", "POINT", 1, 0, C3D_TYPE_INT16, 0},
    {1, "ANALOG", NULL, 2, 1, 0, 0},
    {0, "USED", "ANALOG", 2, 0, C3D_TYPE_INT16, 0},
    {1, "EXTRA", NULL, 3, 0, 0, 0},
    {0, "NEG", "EXTRA", 3, 0, C3D_TYPE_INT16, 0},
    {0, "BYTES", "EXTRA", 3, 0, C3D_TYPE_BYTE, 1},
    {0, "FLOATS", "EXTRA", 3, 0, C3D_TYPE_FLOAT, 2},
    {0, "STR", "EXTRA", 3, 0, C3D_TYPE_CHAR, 1},
    {0, "STRS", "EXTRA", 3, 0, C3D_TYPE_CHAR, 2},
    {0, "CUBE", "EXTRA", 3, 0, C3D_TYPE_CHAR, 3},
    {0, "CH", "EXTRA", 3, 0, C3D_TYPE_CHAR, 0},
    {0, "EMPTY", "EXTRA", 3, 0, C3D_TYPE_INT16, 1},
    {0, "SEVEN", "EXTRA", 3, 0, C3D_TYPE_BYTE, 7},
    {0, "Mixed", "EXTRA", 3, 1, C3D_TYPE_FLOAT, 0},
    {0, "LOST", "", 9, 0, C3D_TYPE_INT16, 0},
    {1, "DUP", NULL, 10, 0, 0, 0},
    {0, "X", "DUP", 10, 0, C3D_TYPE_INT16, 0},
    {1, "DUP", NULL, 11, 0, 0, 0},
    {0, "X", "DUP", 11, 0, C3D_TYPE_INT16, 0},
};

static void check_structure(test_ctx *t, int proc)
{
    int rec[R_COUNT];
    c3dgen *g = params_file(proc, rec);
    c3d_file *f = OPEN_GEN(g);
    if (f == NULL) {
        c3dgen_free(g);
        return;
    }
    CHECK_EQ_UINT(c3d_group_count(f), 5);
    CHECK_EQ_UINT(c3d_param_count(f), R_COUNT - 5);
    size_t gi = 0, pi = 0;
    for (int r = 0; r < R_COUNT; r++) {
        const expect_rec *e = &expected[r];
        uint64_t off = c3dgen_record_offset(g, rec[r]);
        if (e->is_group) {
            const c3d_group *grp = c3d_group_at(f, gi++);
            REQUIRE(grp != NULL);
            CHECK_EQ_STR(c3d_group_name(grp), e->name);
            CHECK_EQ_INT(c3d_group_id(grp), e->id);
            CHECK_EQ_INT(c3d_group_locked(grp) != 0, e->locked);
            CHECK_EQ_UINT(c3d_group_offset(grp), off);
        } else {
            const c3d_param *p = c3d_param_at(f, pi++);
            REQUIRE(p != NULL);
            CHECK_EQ_STR(c3d_param_name(p), e->name);
            CHECK_EQ_STR(c3d_param_group_name(p), e->group);
            CHECK_EQ_INT(c3d_param_group_id(p), e->id);
            CHECK_EQ_INT(c3d_param_locked(p) != 0, e->locked);
            CHECK_EQ_INT(c3d_param_type(p), e->type);
            CHECK_EQ_INT(c3d_param_ndims(p), e->ndims);
            CHECK_EQ_UINT(c3d_param_offset(p), off);
        }
    }
    CHECK(c3d_group_at(f, 5) == NULL);
    CHECK(c3d_param_at(f, R_COUNT - 5) == NULL);

    /* descriptions */
    CHECK_EQ_STR(c3d_group_description(c3d_group_at(f, 0)), "points");
    CHECK_EQ_STR(c3d_group_description(c3d_find_group(f, "extra")), "extra group");
    const c3d_param *neg = c3d_find_param(f, "EXTRA:NEG");
    REQUIRE(neg != NULL);
    const char *nd = c3d_param_description(neg);
    CHECK(nd != NULL && strlen(nd) == 255 && nd[0] == 'd' && nd[254] == 'd');
    CHECK_EQ_STR(c3d_param_description(c3d_find_param(f, "EXTRA:FIRST")), "before group");
    CHECK_EQ_STR(c3d_param_description(c3d_find_param(f, "POINT:USED")), "");

    /* orphan parameter */
    CHECK_DIAG(f, C3D_DIAG_PARAM_ORPHAN);
    /* only one orphan: FIRST's group comes later in the file */
    CHECK_EQ_UINT(diag_count(f, C3D_DIAG_PARAM_ORPHAN), 1);
    CHECK_NO_DIAG(f, C3D_DIAG_PARAM_BLOCKS);
    c3d_close(f);
    c3dgen_free(g);
}

static void test_structure_all_processors(test_ctx *t)
{
    check_structure(t, C3DGEN_INTEL);
    check_structure(t, C3DGEN_DEC);
    check_structure(t, C3DGEN_MIPS);
}

static void check_values(test_ctx *t, int proc)
{
    int rec[R_COUNT];
    c3dgen *g = params_file(proc, rec);
    c3d_file *f = OPEN_GEN(g);
    c3dgen_free(g);
    REQUIRE(f != NULL);

    /* lookup is case-insensitive, names are kept as stored */
    const c3d_param *used = c3d_find_param(f, "point:used");
    CHECK(used != NULL);
    CHECK(used == c3d_find_param(f, "Point:Used"));
    CHECK(used == c3d_param_at(f, 1));
    const c3d_param *mixed = c3d_find_param(f, "EXTRA:MIXED");
    REQUIRE(mixed != NULL);
    CHECK_EQ_STR(c3d_param_name(mixed), "Mixed");
    CHECK(c3d_find_param(f, "extra:mixed") == mixed);
    CHECK(c3d_find_group(f, "Analog") == c3d_group_at(f, 1));
    CHECK(c3d_find_param(f, "POINT:NOPE") == NULL);
    CHECK(c3d_find_param(f, "NOPE:USED") == NULL);
    CHECK(c3d_find_group(f, "NOPE") == NULL);
    CHECK(c3d_find_param(f, "POINT") == NULL);

    /* the first of duplicated groups wins */
    const c3d_param *dx = c3d_find_param(f, "DUP:X");
    REQUIRE(dx != NULL);
    CHECK_EQ_INT(c3d_param_group_id(dx), 10);
    CHECK_EQ_STR(c3d_group_description(c3d_find_group(f, "dup")), "first");

    /* a parameter before its group belongs to it */
    const c3d_param *first = c3d_find_param(f, "EXTRA:FIRST");
    REQUIRE(first != NULL);
    int32_t i32;
    uint32_t u32;
    double d;
    CHECK_EQ_INT(c3d_param_int(first, 0, &i32), C3D_OK);
    CHECK_EQ_INT(i32, 42);

    /* int16: signed by get_int/get_double, unsigned by get_uint */
    const c3d_param *neg = c3d_find_param(f, "EXTRA:NEG");
    REQUIRE(neg != NULL);
    CHECK_EQ_INT(c3d_param_int(neg, 0, &i32), C3D_OK);
    CHECK_EQ_INT(i32, -1);
    CHECK_EQ_INT(c3d_param_uint(neg, 0, &u32), C3D_OK);
    CHECK_EQ_UINT(u32, 65535);
    CHECK_EQ_INT(c3d_param_double(neg, 0, &d), C3D_OK);
    CHECK_EQ_DBL(d, -1.0);
    CHECK_EQ_UINT(c3d_param_elements(neg), 1);
    CHECK_EQ_UINT(c3d_param_data_size(neg), 2);
    const int16_t *raw16 = c3d_param_data(neg);
    CHECK(raw16 != NULL && raw16[0] == -1);
    CHECK_EQ_INT(c3d_param_int(neg, 1, &i32), C3D_ERR_RANGE);

    /* bytes read unsigned */
    const c3d_param *b = c3d_find_param(f, "EXTRA:BYTES");
    REQUIRE(b != NULL);
    CHECK_EQ_UINT(c3d_param_elements(b), 3);
    CHECK_EQ_INT(c3d_param_dim(b, 0), 3);
    CHECK_EQ_INT(c3d_param_dim(b, 1), 0);
    CHECK_EQ_INT(c3d_param_dim(b, -1), 0);
    CHECK_EQ_INT(c3d_param_int(b, 1, &i32), C3D_OK);
    CHECK_EQ_INT(i32, 200);
    CHECK_EQ_INT(c3d_param_uint(b, 2, &u32), C3D_OK);
    CHECK_EQ_UINT(u32, 255);
    CHECK_EQ_INT(c3d_param_double(b, 2, &d), C3D_OK);
    CHECK_EQ_DBL(d, 255.0);
    const uint8_t *raw8 = c3d_param_data(b);
    CHECK(raw8 != NULL && raw8[0] == 0 && raw8[1] == 200 && raw8[2] == 255);
    CHECK_EQ_INT(c3d_param_double(b, 3, &d), C3D_ERR_RANGE);

    /* floats, 2 x 3, column-major as stored */
    const c3d_param *fl = c3d_find_param(f, "EXTRA:FLOATS");
    REQUIRE(fl != NULL);
    CHECK_EQ_UINT(c3d_param_elements(fl), 6);
    CHECK_EQ_UINT(c3d_param_data_size(fl), 24);
    CHECK_EQ_INT(c3d_param_dim(fl, 0), 2);
    CHECK_EQ_INT(c3d_param_dim(fl, 1), 3);
    CHECK_EQ_STR(c3d_param_description(fl), "2 by 3");
    double all[8] = {9, 9, 9, 9, 9, 9, 9, 9};
    CHECK_EQ_INT(c3d_param_doubles(fl, all, 8), C3D_OK);
    const double want[6] = {0.5, 1.5, 2.5, -3.5, 1e10, 0.0};
    for (int i = 0; i < 6; i++) CHECK_NEAR(all[i], want[i], fabs(want[i]) * 1e-7);
    CHECK_EQ_DBL(all[6], 9.0); /* capacity beyond elements untouched */
    double two[2] = {0, 0};
    CHECK_EQ_INT(c3d_param_doubles(fl, two, 2), C3D_OK);
    CHECK_EQ_DBL(two[1], 1.5);
    const float *rawf = c3d_param_data(fl);
    CHECK(rawf != NULL && rawf[3] == -3.5f);
    CHECK_EQ_INT(c3d_param_double(fl, 5, &d), C3D_OK);
    CHECK_EQ_INT(c3d_param_double(fl, 6, &d), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_param_int(mixed, 0, &i32), C3D_OK);
    CHECK_EQ_INT(i32, 3);
    CHECK(c3d_param_string(fl, 0) == NULL);

    /* strings: trimmed of trailing spaces and NULs */
    const c3d_param *s = c3d_find_param(f, "EXTRA:STR");
    REQUIRE(s != NULL);
    CHECK_EQ_UINT(c3d_param_elements(s), 1);
    CHECK_EQ_STR(c3d_param_string(s, 0), "abc");
    CHECK(c3d_param_string(s, 1) == NULL);
    CHECK_EQ_UINT(c3d_param_data_size(s), 8);
    CHECK_EQ_MEM(c3d_param_data(s), "abc \0 \0\0", 8);
    CHECK_EQ_INT(c3d_param_double(s, 0, &d), C3D_ERR_TYPE);
    CHECK_EQ_INT(c3d_param_int(s, 0, &i32), C3D_ERR_TYPE);
    CHECK_EQ_INT(c3d_param_uint(s, 0, &u32), C3D_ERR_TYPE);
    CHECK_EQ_INT(c3d_param_doubles(s, all, 8), C3D_ERR_TYPE);
    const c3d_param *ss = c3d_find_param(f, "EXTRA:STRS");
    REQUIRE(ss != NULL);
    CHECK_EQ_UINT(c3d_param_elements(ss), 3);
    CHECK_EQ_STR(c3d_param_string(ss, 0), "one");
    CHECK_EQ_STR(c3d_param_string(ss, 1), "two");
    CHECK_EQ_STR(c3d_param_string(ss, 2), "three");
    CHECK(c3d_param_string(ss, 3) == NULL);
    const c3d_param *cube = c3d_find_param(f, "EXTRA:CUBE");
    REQUIRE(cube != NULL);
    CHECK_EQ_UINT(c3d_param_elements(cube), 4);
    CHECK_EQ_STR(c3d_param_string(cube, 0), "ab");
    CHECK_EQ_STR(c3d_param_string(cube, 3), "gh");
    const c3d_param *ch = c3d_find_param(f, "EXTRA:CH");
    REQUIRE(ch != NULL);
    CHECK_EQ_UINT(c3d_param_elements(ch), 1);
    CHECK_EQ_UINT(c3d_param_data_size(ch), 1);
    CHECK_EQ_STR(c3d_param_string(ch, 0), "X");

    /* zero-sized and seven-dimensional arrays */
    const c3d_param *e = c3d_find_param(f, "EXTRA:EMPTY");
    REQUIRE(e != NULL);
    CHECK_EQ_UINT(c3d_param_elements(e), 0);
    CHECK_EQ_UINT(c3d_param_data_size(e), 0);
    CHECK_EQ_INT(c3d_param_double(e, 0, &d), C3D_ERR_RANGE);
    const c3d_param *seven = c3d_find_param(f, "EXTRA:SEVEN");
    REQUIRE(seven != NULL);
    CHECK_EQ_INT(c3d_param_ndims(seven), 7);
    CHECK_EQ_INT(c3d_param_dim(seven, 5), 2);
    CHECK_EQ_INT(c3d_param_dim(seven, 7), 0);
    CHECK_EQ_UINT(c3d_param_elements(seven), 8);
    CHECK_EQ_INT(c3d_param_int(seven, 7, &i32), C3D_OK);
    CHECK_EQ_INT(i32, 8);

    /* orphan */
    const c3d_param *lost = c3d_param_at(f, R_COUNT - 5 - 3);
    REQUIRE(lost != NULL);
    CHECK_EQ_STR(c3d_param_name(lost), "LOST");
    CHECK_EQ_STR(c3d_param_group_name(lost), "");
    CHECK_EQ_INT(c3d_param_int(lost, 0, &i32), C3D_OK);
    CHECK_EQ_INT(i32, 5);
    c3d_close(f);
}

static void test_values_all_processors(test_ctx *t)
{
    check_values(t, C3DGEN_INTEL);
    check_values(t, C3DGEN_DEC);
    check_values(t, C3DGEN_MIPS);
}

/* Byte 2 says 1 block but the records run into the next blocks: all are
 * read, and the reader says so. */
static void test_understated_block_count(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    gen_minimal(g, 1, 2);
    c3dgen_group(g, 3, "MANY", "many parameters");
    for (int i = 0; i < 60; i++) {
        char name[16];
        snprintf(name, sizeof name, "P%02d", i);
        int r = c3dgen_param_int(g, "MANY", name, i * 100);
        c3dgen_describe(g, r, "a description that takes some room");
    }
    c3dgen_set_data(g, 2, 1, 0, 0);
    c3dgen_point(g, 1, 0, 10, 20, 30, 0);
    g->param_blocks = 1;
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    CHECK(c3dgen_get_layout(g)->param_blocks >= 3);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        const c3d_param *last = c3d_find_param(f, "MANY:P59");
        CHECK(last != NULL);
        int32_t v = 0;
        if (last != NULL) {
            CHECK_EQ_INT(c3d_param_int(last, 0, &v), C3D_OK);
            CHECK_EQ_INT(v, 5900);
        }
        CHECK_EQ_UINT(c3d_param_count(f), 6 + 1 + 60);
        CHECK_DIAG(f, C3D_DIAG_PARAM_BLOCKS);
        c3d_info info;
        c3d_file_info(f, &info);
        CHECK_EQ_UINT(info.parameter_blocks, 1);
        CHECK_EQ_UINT(info.frames, 2);
        const float *xyz = c3d_points(f);
        CHECK(xyz != NULL);
        if (xyz != NULL) CHECK_NEAR(xyz[3 + 2], 3.0, 1e-6);
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

/* A next-offset of 0 ends the section even if more bytes follow. */
static void test_zero_next_offset_ends_section(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_MIPS, C3DGEN_INT);
    gen_minimal(g, 0, 0);
    c3dgen_group(g, 3, "TAIL", "");
    int a = c3dgen_param_int(g, "TAIL", "A", 1);
    c3dgen_param_int(g, "TAIL", "B", 2);
    c3dgen_set_next(g, a, 0);
    c3d_file *f = OPEN_GEN(g);
    if (f != NULL) {
        CHECK(c3d_find_param(f, "TAIL:A") != NULL);
        CHECK(c3d_find_param(f, "TAIL:B") == NULL);
    }
    c3d_close(f);
    c3dgen_free(g);
}

/* Parameters-only open: parameters yes, data no. */
static void test_params_only(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    gen_minimal(g, 1, 3);
    c3dgen_set_data(g, 3, 1, 0, 0);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3d_open_options opt = {sizeof(c3d_open_options), NULL, C3D_OPEN_PARAMS_ONLY};
    c3d_file *f = OPEN_MEM(bytes, size, &opt);
    if (f != NULL) {
        CHECK(c3d_find_param(f, "POINT:FRAMES") != NULL);
        CHECK(c3d_points(f) == NULL);
        CHECK(c3d_residuals(f) == NULL);
        float xyz[3];
        CHECK_EQ_INT(c3d_copy_points(f, 0, 1, NULL, 0, xyz, NULL), C3D_ERR_NO_DATA);
        c3d_info info;
        CHECK_EQ_INT(c3d_file_info(f, &info), C3D_OK);
        CHECK_EQ_UINT(info.frames_declared, 3);
    }
    c3d_close(f);
    /* params-only open works even when the data section is cut off */
    f = OPEN_MEM(bytes, 2 * 512 + 10, &opt);
    CHECK(f != NULL);
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

/* A char array of 2+ dims whose string length is 0 holds no strings (with
 * a diagnostic): (0, 255, 255, 255) once made 16.6 million empty strings
 * from a 12-byte record (found by fuzz_roundtrip: a 6 KB file took 1.4 s to
 * open; with more dims the open failed for memory).  (0, 3) stays 3 empty
 * strings. */
static void test_zero_length_strings(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    gen_minimal(g, 1, 3);
    int d4[4] = {0, 255, 255, 255}, d7[7] = {0, 255, 255, 255, 255, 255, 255}, d2[2] = {0, 3};
    c3dgen_param_raw(g, 1, "EMPTY4", C3DGEN_CHAR, 4, d4, NULL, "", NULL);
    c3dgen_param_raw(g, 1, "EMPTY7", C3DGEN_CHAR, 7, d7, NULL, "", NULL);
    c3dgen_param_raw(g, 1, "EMPTY2", C3DGEN_CHAR, 2, d2, NULL, "", NULL);
    c3dgen_set_data(g, 3, 1, 0, 0);
    size_t size;
    uint8_t *bytes = c3dgen_build(g, &size);
    c3d_file *f = OPEN_MEM(bytes, size, NULL);
    if (f != NULL) {
        const char *names[3] = {"POINT:EMPTY4", "POINT:EMPTY7", "POINT:EMPTY2"};
        for (int i = 0; i < 3; i++) {
            const c3d_param *p = c3d_find_param(f, names[i]);
            if (CHECK(p != NULL)) {
                CHECK_EQ_UINT(c3d_param_elements(p), i == 2 ? 3 : 0);
                if (i == 2) CHECK_EQ_STR(c3d_param_string(p, 2), "");
                CHECK_EQ_UINT(c3d_param_data_size(p), 0);
                CHECK_EQ_INT(c3d_param_dim(p, 1), i == 2 ? 3 : 255);
            }
        }
        size_t said = 0;
        for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
            c3d_diagnostic d;
            c3d_diagnostic_at(f, i, &d);
            said += d.code == C3D_DIAG_PARAM_RECORD && strstr(d.message, "strings of length 0");
        }
        CHECK_EQ_UINT(said, 2);
        void *out = NULL;
        size_t n = 0;
        if (CHECK(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK)) {
            CHECK(n == size && memcmp(out, bytes, n) == 0); /* dims kept as stored */
            c3d_free(out);
        }
    }
    c3d_close(f);
    free(bytes);
    c3dgen_free(g);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_structure_all_processors);
    TEST_RUN(&t, test_values_all_processors);
    TEST_RUN(&t, test_understated_block_count);
    TEST_RUN(&t, test_zero_next_offset_ends_section);
    TEST_RUN(&t, test_params_only);
    TEST_RUN(&t, test_zero_length_strings);
    return test_finish(&t);
}
