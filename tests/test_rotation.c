/*
 * ROTATION data (spec 7.9): 6-DOF segment poses read, edited and written.
 * No sample file has a ROTATION block, so every file here is made from
 * nothing: by c3dgen (independent of the library) with the rotation block
 * appended by hand, and by c3d_new + c3d_set_rotations.  Expected poses
 * come from the formulas below, not from the library.
 */
#include "testutil.h"

#include <stdbool.h>

static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
static const char *const proc_names[3] = {"intel", "dec", "mips"};
static const char *const seg_labels[3] = {"PELVIS_4X4", "THIGH_4X4", "SHANK_4X4"};

#define POINT_RATE 100.0

typedef struct spec {
    int proc, storage;
    uint32_t frames, points, channels, spf, segs, ratio;
} spec;

/* ---- the poses: a turn about z and a translation per frame and segment ---- */

static bool pose_invalid(uint32_t fr, uint32_t s)
{
    return fr == 3 && s == 1;
}

/* Column-major element i of the pose (frame fr, segment s). */
static float pose_value(uint32_t fr, uint32_t s, int i)
{
    double a = 0.1 * (fr + 1) + 0.5 * s;
    float c = (float)cos(a), sn = (float)sin(a);
    switch (i) {
    case 0: return c;
    case 1: return sn;
    case 4: return -sn;
    case 5: return c;
    case 10: return 1.0f;
    case 12: return 10.0f * (float)fr + (float)s; /* tx */
    case 13: return -5.5f * (float)fr - 0.125f;   /* ty (never -0: DEC has no -0) */
    case 14: return 1000.0f + 0.25f * (float)s;   /* tz */
    case 15: return 1.0f;
    default: return 0.0f;
    }
}

static float reliability_value(uint32_t fr, uint32_t s)
{
    return pose_invalid(fr, s) ? -1.0f : 0.25f * (float)fr + 0.5f * (float)s;
}

/* ---- an independent file: c3dgen + the rotation block by hand ----------- */

typedef struct built {
    uint8_t *bytes;
    size_t size;
    uint32_t rot_block;   /* ROTATION:DATA_START written */
    uint64_t ds_value_at; /* byte offset of that int16 value */
    uint64_t frames_value_at, used_value_at;
} built;

/* Offset of the value of a scalar parameter record (name of len n). */
static uint64_t value_at(const c3dgen *g, int rec, size_t n)
{
    return c3dgen_record_offset(g, rec) + 2 + n + 2 + 2;
}

static built build_file(const spec *sp)
{
    built b = {0};
    c3dgen *g = c3dgen_new(sp->proc, sp->storage);
    g->point_scale = sp->storage == C3DGEN_INT ? 0.5 : -0.5;
    g->point_rate = POINT_RATE;
    c3dgen_group(g, 1, "POINT", "");
    c3dgen_param_int(g, "POINT", "USED", sp->points);
    c3dgen_param_float(g, "POINT", "SCALE", g->point_scale);
    c3dgen_param_float(g, "POINT", "RATE", POINT_RATE);
    c3dgen_param_data_start(g);
    c3dgen_param_int(g, "POINT", "FRAMES", sp->frames);
    const char *plabels[4] = {"P1", "P2", "P3", "P4"};
    c3dgen_param_strings(g, "POINT", "LABELS", (int)sp->points, plabels, 0);
    c3dgen_group(g, 2, "ANALOG", "");
    c3dgen_param_int(g, "ANALOG", "USED", sp->channels);
    c3dgen_param_float(g, "ANALOG", "RATE", POINT_RATE * sp->spf);
    c3dgen_param_float(g, "ANALOG", "GEN_SCALE", 1.0);
    double ones[4] = {1, 1, 1, 1}, zeros[4] = {0, 0, 0, 0};
    const char *alabels[4] = {"A1", "A2", "A3", "A4"};
    c3dgen_param_floats(g, "ANALOG", "SCALE", (int)sp->channels, ones);
    c3dgen_param_ints(g, "ANALOG", "OFFSET", (int)sp->channels, zeros);
    c3dgen_param_strings(g, "ANALOG", "LABELS", (int)sp->channels, alabels, 0);
    c3dgen_group(g, 3, "ROTATION", "6-DOF poses");
    int used = c3dgen_param_int(g, "ROTATION", "USED", sp->segs);
    int ds = c3dgen_param_int(g, "ROTATION", "DATA_START", 0);
    c3dgen_param_float(g, "ROTATION", "RATE", POINT_RATE * sp->ratio);
    c3dgen_param_int(g, "ROTATION", "RATIO", sp->ratio);
    int frames = c3dgen_param_int(g, "ROTATION", "FRAMES", sp->frames * sp->ratio);
    c3dgen_param_strings(g, "ROTATION", "LABELS", (int)sp->segs, seg_labels, 0);
    c3dgen_set_data(g, sp->frames, sp->points, sp->channels, sp->spf);
    for (uint32_t fr = 0; fr < sp->frames; fr++) {
        for (uint32_t p = 0; p < sp->points; p++)
            c3dgen_point(g, fr, p, 10.0 * fr + p, -20.0 - p, 30.0 + fr, 0);
        for (uint32_t s = 0; s < sp->spf; s++)
            for (uint32_t c = 0; c < sp->channels; c++)
                c3dgen_analog(g, fr, s, c, (double)(3 * fr + s + 7 * c));
    }
    size_t n;
    uint8_t *bytes = c3dgen_build(g, &n);
    b.rot_block = (uint32_t)(n / C3DGEN_BLOCK + 1);
    b.ds_value_at = value_at(g, ds, 10);
    b.frames_value_at = value_at(g, frames, 6);
    b.used_value_at = value_at(g, used, 4);
    c3dgen_put_u16(bytes + b.ds_value_at, (long)b.rot_block, sp->proc);
    size_t rot_frames = (size_t)sp->frames * sp->ratio, block = rot_frames * sp->segs * 68;
    size_t total = n + (block + C3DGEN_BLOCK - 1) / C3DGEN_BLOCK * C3DGEN_BLOCK;
    bytes = realloc(bytes, total);
    memset(bytes + n, 0, total - n);
    uint8_t *p = bytes + n;
    for (uint32_t fr = 0; fr < rot_frames; fr++)
        for (uint32_t s = 0; s < sp->segs; s++) {
            bool blank = pose_invalid(fr, s);
            for (int i = 0; i < 16; i++, p += 4) /* invalid: NaN (ezc3d's way), DEC: zeros */
                c3dgen_put_f32(p,
                               blank ? (sp->proc == C3DGEN_DEC ? 0.0 : NAN) : pose_value(fr, s, i),
                               sp->proc);
            c3dgen_put_f32(p, reliability_value(fr, s), sp->proc);
            p += 4;
        }
    c3dgen_free(g);
    b.bytes = bytes;
    b.size = total;
    return b;
}

static spec default_spec(int proc, int storage)
{
    spec sp = {proc, storage, 3, 2, 2, 2, 2, 2};
    return sp;
}

/* ---- checks ------------------------------------------------------------- */

static bool same_bits(float a, float b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* Rotation frames [0, n) of f equal expected frames [from, from + n);
 * beyond `have` expected frames the poses are invalid (frames an edit
 * added).  zeros: invalid poses went through DEC (zeros) rather than NaN;
 * ZEROS_ADDED: the added ones too. */
#define ZEROS_ADDED 2
static void check_poses_from(test_ctx *t, const c3d_file *f, uint32_t segs, uint32_t n,
                             uint32_t from, uint32_t have, int zeros)
{
    CHECK_EQ_UINT(c3d_rotation_count(f), segs);
    CHECK_EQ_UINT(c3d_rotation_frames(f), n);
    const float *m = c3d_rotations(f), *rel = c3d_rotation_reliability(f);
    REQUIRE(n == 0 || (m != NULL && rel != NULL));
    int bad = 0;
    for (uint32_t fr = 0; fr < n; fr++)
        for (uint32_t s = 0; s < segs; s++) {
            size_t k = (size_t)fr * segs + s;
            uint32_t e = from + fr;
            int before = bad;
            if (e >= have || pose_invalid(e, s)) {
                bad += c3d_rotation_valid(f, fr, s) != 0 || rel[k] != -1.0f;
                for (int i = 0; i < 16; i++)
                    bad += (e < have ? zeros & 1 : zeros & ZEROS_ADDED) ? m[16 * k + i] != 0.0f
                                                                        : !isnan(m[16 * k + i]);
            } else {
                bad += c3d_rotation_valid(f, fr, s) != 1 ||
                       !same_bits(rel[k], reliability_value(e, s));
                for (int i = 0; i < 16; i++)
                    if (!same_bits(m[16 * k + i], pose_value(e, s, i))) {
                        if (bad < 3)
                            fprintf(stderr, "  element %d: %.9g, expected %.9g\n", i, m[16 * k + i],
                                    pose_value(e, s, i));
                        bad++;
                    }
            }
            if (bad != before && before < 3)
                fprintf(
                    stderr,
                    "  rotation frame %u segment %u: r11 %.9g tx %.9g reliability %.9g valid %d\n",
                    fr, s, m[16 * k], m[16 * k + 12], rel[k], c3d_rotation_valid(f, fr, s));
        }
    CHECK_MSG(bad == 0, "%d rotation values differ from the expected ones", bad);
}

static void check_poses(test_ctx *t, const c3d_file *f, const spec *sp, bool zeros)
{
    uint32_t n = sp->frames * sp->ratio;
    check_poses_from(t, f, sp->segs, n, 0, n, zeros);
    CHECK_NEAR(c3d_rotation_rate(f), POINT_RATE * sp->ratio, 1e-9);
    CHECK_EQ_UINT(c3d_rotation_ratio(f), sp->ratio);
    for (uint32_t s = 0; s < sp->segs; s++) CHECK_EQ_STR(c3d_rotation_label(f, s), seg_labels[s]);
    CHECK(c3d_rotation_label(f, sp->segs) == NULL);
}

static uint32_t param_u(const c3d_file *f, const char *name)
{
    const c3d_param *p = c3d_find_param(f, name);
    uint32_t v = 0;
    if (!p || c3d_param_uint(p, 0, &v) != C3D_OK) return UINT32_MAX;
    return v;
}

/* Saved bytes: the rotation block starts in the block right after the
 * point/analog data (computed here from the header and counts) and
 * ROTATION:DATA_START says so; the file ends with the block, padded. */
static void check_layout(test_ctx *t, const uint8_t *bytes, size_t size, const c3d_file *g)
{
    c3d_info in;
    c3d_file_info(g, &in);
    uint32_t ds = c3d_decode_u16(bytes + 16, in.processor); /* header word 9 */
    size_t word = in.storage == C3D_STORAGE_FLOAT ? 4 : 2;
    size_t frame_bytes =
        ((size_t)in.points * 4 + (size_t)in.analog_channels * in.samples_per_frame) * word;
    size_t data_blocks = (in.frames * frame_bytes + 511) / 512;
    uint32_t want = ds + (uint32_t)data_blocks;
    CHECK_EQ_UINT(param_u(g, "ROTATION:DATA_START"), want);
    size_t block = (size_t)c3d_rotation_frames(g) * c3d_rotation_count(g) * 68;
    CHECK_EQ_UINT(size, (size_t)(want - 1) * 512 + (block + 511) / 512 * 512);
    CHECK_EQ_UINT(param_u(g, "ROTATION:USED"), c3d_rotation_count(g));
    CHECK_EQ_UINT(param_u(g, "ROTATION:FRAMES"), c3d_rotation_frames(g));
    CHECK_EQ_UINT(param_u(g, "ROTATION:RATIO"), c3d_rotation_ratio(g));
    /* the first stored float is the first pose's r11, in the file's format */
    if (block && c3d_rotations(g))
        CHECK(same_bits(c3d_decode_f32(bytes + (size_t)(want - 1) * 512, in.processor),
                        c3d_rotations(g)[0]));
}

/* Save f (opts may be NULL), check the layout, reopen. */
static c3d_file *save_reopen(test_ctx *t, const c3d_file *f, const c3d_save_options *opts,
                             uint8_t **out, size_t *out_size)
{
    void *mem = NULL;
    size_t n = 0;
    c3d_error err = {0};
    c3d_status st = c3d_save_memory(f, opts, &mem, &n, &err);
    CHECK_MSG(st == C3D_OK, "save: %s %s %s", c3d_strerror(st), err.message ? err.message : "",
              err.param);
    if (st != C3D_OK) return NULL;
    c3d_file *g = OPEN_MEM(mem, n, NULL);
    if (g) CHECK_EQ_UINT(c3d_diagnostic_count(g), 0);
    if (g && c3d_rotation_count(g)) check_layout(t, mem, n, g);
    if (out) {
        *out = malloc(n);
        memcpy(*out, mem, n);
        *out_size = n;
    }
    c3d_free(mem);
    return g;
}

/* ---- reading and byte-exact round trips ---------------------------------- */

static void test_read_every_encoding(test_ctx *t)
{
    for (int i = 0; i < 3; i++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            spec sp = default_spec(procs[i], storage);
            built b = build_file(&sp);
            c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
            if (f) {
                CHECK_MSG(c3d_diagnostic_count(f) == 0, "%s/%d: diagnostics", proc_names[i],
                          storage);
                print_diags(f);
                check_poses(t, f, &sp, procs[i] == C3DGEN_DEC);
                /* unedited: the bytes come back */
                void *mem = NULL;
                size_t n = 0;
                CHECK(c3d_save_memory(f, NULL, &mem, &n, NULL) == C3D_OK);
                CHECK_EQ_UINT(n, b.size);
                if (n == b.size) CHECK_EQ_MEM(mem, b.bytes, n);
                c3d_free(mem);
                c3d_close(f);
            }
            free(b.bytes);
        }
}

/* Every encoding to every other: poses bit-exact (DEC has no NaN: invalid
 * poses become zeros with reliability -1 there, and stay so). */
static void test_convert_every_encoding(test_ctx *t)
{
    for (int i = 0; i < 3; i++)
        for (int storage = C3DGEN_INT; storage <= C3DGEN_FLOAT; storage++) {
            spec sp = default_spec(procs[i], storage);
            built b = build_file(&sp);
            c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
            for (int j = 0; f && j < 3; j++)
                for (int ts = C3D_STORAGE_INT; ts <= C3D_STORAGE_FLOAT; ts++) {
                    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
                    o.processor = (c3d_processor)procs[j];
                    o.storage = (c3d_storage)ts;
                    c3d_file *g = save_reopen(t, f, &o, NULL, NULL);
                    if (!g) continue;
                    c3d_info in;
                    c3d_file_info(g, &in);
                    CHECK_EQ_INT(in.processor, procs[j]);
                    check_poses(t, g, &sp, procs[i] == C3DGEN_DEC || procs[j] == C3DGEN_DEC);
                    c3d_close(g);
                }
            c3d_close(f);
            free(b.bytes);
        }
}

static void test_params_only(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
    built b = build_file(&sp);
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.flags = C3D_OPEN_PARAMS_ONLY;
    c3d_file *f = OPEN_MEM(b.bytes, b.size, &o);
    if (f) {
        CHECK_EQ_UINT(c3d_rotation_count(f), 0);
        CHECK(c3d_rotations(f) == NULL);
        CHECK_EQ_UINT(param_u(f, "ROTATION:USED"), 2);
        c3d_close(f);
    }
    free(b.bytes);
}

static void test_copy_out(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_MIPS, C3DGEN_FLOAT);
    built b = build_file(&sp);
    c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
    if (f) {
        float m[3 * 16], rel[3];
        REQUIRE(c3d_copy_rotations(f, 2, 3, 1, 1, m, rel) == C3D_OK);
        for (uint32_t fr = 0; fr < 3; fr++) {
            if (pose_invalid(2 + fr, 1)) {
                CHECK(isnan(m[16 * fr]) && rel[fr] == -1.0f);
                continue;
            }
            CHECK(same_bits(rel[fr], reliability_value(2 + fr, 1)));
            for (int i = 0; i < 16; i++) CHECK(same_bits(m[16 * fr + i], pose_value(2 + fr, 1, i)));
        }
        CHECK(c3d_copy_rotations(f, 5, 2, 0, 1, m, rel) == C3D_ERR_RANGE);
        CHECK(c3d_copy_rotations(f, 0, 1, 1, 2, m, rel) == C3D_ERR_RANGE);
        CHECK(c3d_copy_rotations(f, 6, 0, 0, 2, NULL, NULL) == C3D_OK);
        CHECK_EQ_INT(c3d_rotation_valid(f, 6, 0), 0);
        CHECK_EQ_INT(c3d_rotation_valid(f, 0, 2), 0);
        c3d_close(f);
    }
    free(b.bytes);
}

/* ---- edits keep the rotations -------------------------------------------- */

typedef c3d_status (*edit_fn)(c3d_file *f);

static c3d_status edit_label(c3d_file *f)
{
    return c3d_set_point_label(f, 0, "RENAMED");
}
static c3d_status edit_add_point(c3d_file *f)
{
    return c3d_add_point(f, "NEW", "", NULL);
}
static c3d_status edit_remove_point(c3d_file *f)
{
    return c3d_remove_point(f, 1);
}
static c3d_status edit_remove_analog(c3d_file *f)
{
    return c3d_remove_analog(f, 0);
}
static c3d_status edit_add_analog(c3d_file *f)
{
    return c3d_add_analog(f, "NEWCH", "", "V", 0, 0.5, NULL);
}
static c3d_status edit_point_data(c3d_file *f)
{
    float xyz[3] = {1.5f, 2.5f, 3.5f};
    uint32_t p = 1;
    return c3d_set_point_data(f, 1, 1, &p, 1, xyz, NULL, NULL);
}
static c3d_status edit_analog_data(c3d_file *f)
{
    float raw[2] = {11, 12};
    return c3d_set_analog_raw(f, 0, 1, NULL, 0, raw);
}

static void test_edits_keep_rotations(test_ctx *t)
{
    static const struct {
        const char *name;
        edit_fn fn;
    } edits[] = {
        {"label", edit_label},
        {"add point", edit_add_point},
        {"remove point", edit_remove_point},
        {"remove analog", edit_remove_analog},
        {"add analog", edit_add_analog},
        {"point data", edit_point_data},
        {"analog data", edit_analog_data},
    };
    for (int i = 0; i < 3; i++)
        for (size_t e = 0; e < sizeof edits / sizeof edits[0]; e++) {
            spec sp = default_spec(procs[i], C3DGEN_FLOAT);
            built b = build_file(&sp);
            c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
            if (!f) continue;
            CHECK_MSG(edits[e].fn(f) == C3D_OK, "%s on %s", edits[e].name, proc_names[i]);
            uint8_t *out = NULL;
            size_t n = 0;
            c3d_file *g = save_reopen(t, f, NULL, &out, &n);
            if (g) {
                check_poses(t, g, &sp, procs[i] == C3DGEN_DEC);
                /* the same processor: the rotation block is the bytes read */
                size_t block = (size_t)sp.frames * sp.ratio * sp.segs * 68;
                size_t at = (size_t)(param_u(g, "ROTATION:DATA_START") - 1) * 512;
                CHECK_MSG(at + block <= n &&
                              memcmp(out + at, b.bytes + (size_t)(b.rot_block - 1) * 512, block) ==
                                  0,
                          "%s on %s: rotation block bytes changed", edits[e].name, proc_names[i]);
                c3d_close(g);
            }
            free(out);
            c3d_close(f);
            free(b.bytes);
        }
}

/* A cut keeps rotation frames [first * RATIO, (first + n) * RATIO). */
static void test_cut_frames(test_ctx *t)
{
    for (int i = 0; i < 3; i++) {
        spec sp = default_spec(procs[i], C3DGEN_INT);
        sp.frames = 4;
        built b = build_file(&sp);
        c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
        if (!f) continue;
        bool dec = procs[i] == C3DGEN_DEC;
        REQUIRE(c3d_cut_frames(f, 1, 2) == C3D_OK);
        check_poses_from(t, f, sp.segs, 4, 2, 8, dec);
        CHECK_EQ_UINT(param_u(f, "ROTATION:FRAMES"), 4);
        c3d_file *g = save_reopen(t, f, NULL, NULL, NULL);
        if (g) {
            check_poses_from(t, g, sp.segs, 4, 2, 8, dec);
            c3d_info in;
            c3d_file_info(g, &in);
            CHECK_EQ_UINT(in.frames, 2);
            c3d_close(g);
        }
        /* growing: the new rotation frames are invalid */
        REQUIRE(c3d_set_frame_count(f, 3) == C3D_OK);
        check_poses_from(t, f, sp.segs, 6, 2, 6, dec);
        g = save_reopen(t, f, NULL, NULL, NULL);
        if (g) {
            check_poses_from(t, g, sp.segs, 6, 2, 6, dec ? 1 | ZEROS_ADDED : 0);
            c3d_close(g);
        }
        c3d_close(f);
        free(b.bytes);
    }
}

/* An allocator that fails after a number of allocations. */
typedef struct budget {
    long left;
} budget;
static void *b_malloc(void *ctx, size_t n)
{
    budget *b = ctx;
    if (b->left-- <= 0) return NULL;
    return malloc(n ? n : 1);
}
static void *b_realloc(void *ctx, void *p, size_t n)
{
    budget *b = ctx;
    if (b->left-- <= 0) return NULL;
    return realloc(p, n ? n : 1);
}
static void b_free(void *ctx, void *p)
{
    (void)ctx;
    free(p);
}

/* Out of memory anywhere in a cut: the handle keeps its frames and poses. */
static void test_cut_transactional(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
    built b = build_file(&sp);
    int failed = 0, done = 0;
    for (long k = 0; k < 400 && !done; k++) {
        budget bud = {1000000};
        c3d_allocator al = {b_malloc, b_realloc, b_free, &bud};
        c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
        o.allocator = &al;
        c3d_file *f = OPEN_MEM(b.bytes, b.size, &o);
        if (!f) break;
        bud.left = k;
        c3d_status st = c3d_cut_frames(f, 1, 1);
        bud.left = 1000000;
        if (st == C3D_OK) {
            done = 1;
            check_poses_from(t, f, sp.segs, 2, 2, 6, false);
        } else {
            failed++;
            c3d_info in;
            c3d_file_info(f, &in);
            CHECK_EQ_UINT(in.frames, sp.frames);
            check_poses(t, f, &sp, false);
        }
        c3d_close(f);
    }
    CHECK(done);
    CHECK(failed > 0);
    free(b.bytes);
}

/* ---- made from nothing ---------------------------------------------------- */

static void make_poses(uint32_t frames, uint32_t segs, float *m, float *rel)
{
    for (uint32_t fr = 0; fr < frames; fr++)
        for (uint32_t s = 0; s < segs; s++) {
            size_t k = (size_t)fr * segs + s;
            for (int i = 0; i < 16; i++)
                m[16 * k + i] = pose_invalid(fr, s) ? NAN : pose_value(fr, s, i);
            rel[k] = reliability_value(fr, s);
        }
}

static void test_new_file(test_ctx *t)
{
    for (int i = 0; i < 3; i++)
        for (int storage = C3D_STORAGE_INT; storage <= C3D_STORAGE_FLOAT; storage++) {
            c3d_new_options o = C3D_NEW_OPTIONS_INIT;
            o.processor = (c3d_processor)procs[i];
            o.storage = (c3d_storage)storage;
            o.point_rate = POINT_RATE;
            c3d_file *f = NULL;
            REQUIRE(c3d_new(&f, &o, NULL) == C3D_OK);
            spec sp = {procs[i], storage, 4, 1, 0, 0, 3, 3};
            CHECK(c3d_add_point(f, "M1", "", NULL) == C3D_OK);
            CHECK(c3d_set_frame_count(f, sp.frames) == C3D_OK);
            uint32_t rf = sp.frames * sp.ratio;
            float m[12 * 3 * 16], rel[12 * 3];
            make_poses(rf, sp.segs, m, rel);
            CHECK(c3d_set_rotations(f, seg_labels, sp.segs, rf, POINT_RATE * sp.ratio, m, rel) ==
                  C3D_OK);
            check_poses(t, f, &sp, false);
            uint8_t *out = NULL;
            size_t n = 0;
            c3d_file *g = save_reopen(t, f, NULL, &out, &n);
            if (g) {
                check_poses(t, g, &sp, procs[i] == C3DGEN_DEC);
                CHECK_EQ_UINT(param_u(g, "ROTATION:USED"), 3);
                double rate = 0;
                CHECK(c3d_param_double(c3d_find_param(g, "ROTATION:RATE"), 0, &rate) == C3D_OK);
                CHECK_EQ_DBL(rate, 300.0);
                /* and that file saved unedited is itself */
                void *again = NULL;
                size_t m2 = 0;
                CHECK(c3d_save_memory(g, NULL, &again, &m2, NULL) == C3D_OK);
                CHECK(m2 == n && memcmp(again, out, n) == 0);
                c3d_free(again);
                c3d_close(g);
            }
            free(out);
            c3d_close(f);
        }
}

static void test_set_refusals(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
    built b = build_file(&sp);
    c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
    REQUIRE(f != NULL);
    float m[4 * 16] = {0}, rel[4] = {0};
    const char *dup[2] = {"A", "a"};
    const char *ok[2] = {"A", "B"};
    CHECK(c3d_set_rotations(f, ok, 2, 2, 150.0, m, rel) ==
          C3D_ERR_INVALID_ARG); /* not a multiple */
    CHECK(c3d_set_rotations(f, ok, 2, 2, -100.0, m, rel) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_set_rotations(f, ok, 2, 2, NAN, m, rel) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_set_rotations(f, dup, 2, 2, 100.0, m, rel) == C3D_ERR_EXISTS);
    CHECK(c3d_set_rotations(f, ok, 2, 2, 100.0, NULL, rel) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_set_rotations(f, NULL, 2, 2, 100.0, m, rel) == C3D_ERR_INVALID_ARG);
    check_poses(t, f, &sp, false); /* unchanged */
    CHECK(c3d_set_param_numbers(f, "ROTATION:USED", C3D_TYPE_INT16, (const double[]){1}, 1) ==
          C3D_ERR_MANAGED);
    /* reliability NULL: finite poses get 0, others -1 */
    m[16] = NAN;
    CHECK(c3d_set_rotations(f, ok, 2, 1, 100.0, m, NULL) == C3D_OK);
    CHECK_EQ_UINT(c3d_rotation_frames(f), 1);
    CHECK_EQ_UINT(c3d_rotation_ratio(f), 1);
    CHECK_EQ_INT(c3d_rotation_valid(f, 0, 0), 1);
    CHECK_EQ_INT(c3d_rotation_valid(f, 0, 1), 0);
    CHECK_EQ_STR(c3d_rotation_label(f, 1), "B");
    /* removal: no block and no group after a save */
    CHECK(c3d_remove_rotations(f) == C3D_OK);
    CHECK_EQ_UINT(c3d_rotation_count(f), 0);
    c3d_file *g = save_reopen(t, f, NULL, NULL, NULL);
    if (g) {
        CHECK(c3d_find_group(g, "ROTATION") == NULL);
        CHECK_EQ_UINT(c3d_rotation_count(g), 0);
        c3d_close(g);
    }
    c3d_close(f);
    free(b.bytes);
}

/* ---- hostile blocks -------------------------------------------------------- */

static c3d_status open_strict(const uint8_t *bytes, size_t size, c3d_error *err)
{
    c3d_open_options o = C3D_OPEN_OPTIONS_INIT;
    o.flags = C3D_OPEN_STRICT;
    c3d_file *f = NULL;
    c3d_status st = c3d_open_memory(&f, bytes, size, &o, err);
    c3d_close(f);
    return st;
}

/* A file that opened leniently also saves (rebuilt, in another format) and
 * reopens without complaint about the rotations. */
static void check_saves(test_ctx *t, const c3d_file *f)
{
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.processor = C3D_PROC_MIPS;
    void *mem = NULL;
    size_t n = 0;
    if (c3d_save_memory(f, &o, &mem, &n, NULL) != C3D_OK)
        return; /* e.g. garbage floats: refused, fine */
    c3d_file *g = NULL;
    CHECK(c3d_open_memory(&g, mem, n, NULL, NULL) == C3D_OK);
    if (g) {
        CHECK_EQ_UINT(c3d_rotation_count(g), c3d_rotation_count(f));
        CHECK_EQ_UINT(c3d_rotation_frames(g), c3d_rotation_frames(f));
        c3d_close(g);
    }
    c3d_free(mem);
}

static void test_truncated_block(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
    built b = build_file(&sp);
    size_t at = (size_t)(b.rot_block - 1) * 512;
    /* 300 bytes of the block: 2 whole frames of 2 x 68 bytes */
    c3d_file *f = OPEN_MEM(b.bytes, at + 300, NULL);
    if (f) {
        CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
        check_poses_from(t, f, 2, 2, 0, 6, false);
        check_saves(t, f);
        c3d_close(f);
    }
    c3d_error err = {0};
    CHECK_EQ_INT(open_strict(b.bytes, at + 300, &err), C3D_ERR_TRUNCATED);
    CHECK_EQ_STR(err.param, "ROTATION:FRAMES");
    CHECK_EQ_UINT(err.offset, at + 272);
    /* the whole block gone */
    f = OPEN_MEM(b.bytes, at, NULL);
    if (f) { /* DATA_START is the end of the file: no frame fits */
        CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
        CHECK_EQ_UINT(c3d_rotation_frames(f), 0);
        c3d_close(f);
    }
    CHECK_EQ_INT(open_strict(b.bytes, b.size, &err), C3D_OK);
    free(b.bytes);
}

static void patch_u16(built *b, uint64_t at, long v)
{
    c3dgen_put_u16(b->bytes + at, v, C3DGEN_INTEL);
}

static void test_hostile_values(test_ctx *t)
{
    static const long starts[] = {0, 1, 2, 65535, 60000, 40000};
    for (size_t i = 0; i < sizeof starts / sizeof starts[0]; i++) {
        spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
        built b = build_file(&sp);
        patch_u16(&b, b.ds_value_at, starts[i]);
        c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
        if (f) {
            CHECK_MSG(diag_count(f, C3D_DIAG_BAD_VALUE) == 1, "DATA_START %ld", starts[i]);
            CHECK_EQ_UINT(c3d_rotation_count(f), 0);
            CHECK(c3d_rotations(f) == NULL);
            /* saved anew: no block, ROTATION:USED 0 */
            c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
            o.processor = C3D_PROC_DEC;
            c3d_file *g = save_reopen(t, f, &o, NULL, NULL);
            if (g) {
                CHECK_EQ_UINT(param_u(g, "ROTATION:USED"), 0);
                c3d_close(g);
            }
            c3d_close(f);
        }
        c3d_error err = {0};
        CHECK_EQ_INT(open_strict(b.bytes, b.size, &err), C3D_ERR_BAD_DATA);
        CHECK_EQ_STR(err.param, "ROTATION:DATA_START");
        free(b.bytes);
    }
    /* FRAMES 65535 and USED 65535: more than the file holds */
    for (int which = 0; which < 2; which++) {
        spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
        built b = build_file(&sp);
        patch_u16(&b, which ? b.used_value_at : b.frames_value_at, 65535);
        c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
        if (f) {
            CHECK_DIAG(f, C3D_DIAG_TRUNCATED_DATA);
            /* FRAMES: the 7 frames of 136 bytes in the two padded blocks;
             * USED: not one frame of 65535 x 68 bytes */
            CHECK_EQ_UINT(c3d_rotation_frames(f), which ? 0 : 7);
            if (which == 0)
                CHECK(same_bits(c3d_rotations(f)[16 * 2 * 5 + 12], pose_value(5, 0, 12)));
            check_saves(t, f);
            c3d_close(f);
        }
        c3d_error err = {0};
        CHECK_EQ_INT(open_strict(b.bytes, b.size, &err), C3D_ERR_TRUNCATED);
        free(b.bytes);
    }
    /* DATA_START inside the point data: read (no crash), reported */
    spec sp = default_spec(C3DGEN_INTEL, C3DGEN_FLOAT);
    built b = build_file(&sp);
    c3d_file *probe = OPEN_MEM(b.bytes, b.size, NULL);
    if (probe) {
        c3d_info in;
        c3d_file_info(probe, &in);
        patch_u16(&b, b.ds_value_at, in.data_start);
        c3d_close(probe);
        c3d_file *f = OPEN_MEM(b.bytes, b.size, NULL);
        if (f) {
            CHECK_DIAG(f, C3D_DIAG_BAD_VALUE);
            CHECK_EQ_UINT(c3d_rotation_count(f), 2);
            c3d_close(f);
        }
        c3d_error err = {0};
        CHECK_EQ_INT(open_strict(b.bytes, b.size, &err), C3D_ERR_BAD_DATA);
    }
    free(b.bytes);
}

/* Every value of USED, DATA_START and FRAMES from a sweep, and truncation
 * at every 4th byte of the block: diagnostics or errors, never a crash
 * (the sanitizer build runs this too). */
static void test_sweep(test_ctx *t)
{
    spec sp = default_spec(C3DGEN_MIPS, C3DGEN_INT);
    built b = build_file(&sp);
    uint8_t *copy = malloc(b.size);
    uint64_t fields[3] = {b.used_value_at, b.ds_value_at, b.frames_value_at};
    int opened = 0;
    for (int k = 0; k < 3; k++)
        for (long v = 0; v <= 65535; v = v < 70 ? v + 1 : v * 3 + 1) {
            memcpy(copy, b.bytes, b.size);
            c3dgen_put_u16(copy + fields[k], v > 65535 ? 65535 : v, C3DGEN_MIPS);
            c3d_file *f = NULL;
            if (c3d_open_memory(&f, copy, b.size, NULL, NULL) == C3D_OK) {
                opened++;
                const float *m = c3d_rotations(f);
                size_t n = (size_t)c3d_rotation_frames(f) * c3d_rotation_count(f) * 16;
                volatile float sink = 0;
                for (size_t i = 0; m && i < n; i++) sink += m[i]; /* every element readable */
                (void)sink;
                c3d_close(f);
            }
        }
    size_t at = (size_t)(b.rot_block - 1) * 512;
    for (size_t cut = at; cut <= b.size; cut += 4) {
        c3d_file *f = NULL;
        if (c3d_open_memory(&f, b.bytes, cut, NULL, NULL) == C3D_OK) {
            opened++;
            CHECK(c3d_rotation_frames(f) <= (cut - at) / (2 * 68));
            c3d_close(f);
        }
    }
    CHECK(opened > 0);
    free(copy);
    free(b.bytes);
}

static void test_missing_data_start(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_FLOAT);
    gen_minimal(g, 1, 2);
    c3dgen_group(g, 3, "ROTATION", "");
    c3dgen_param_int(g, "ROTATION", "USED", 1);
    c3dgen_set_data(g, 2, 1, 0, 0);
    c3d_file *f = OPEN_GEN(g);
    if (f) {
        CHECK_DIAG(f, C3D_DIAG_MISSING_PARAM);
        CHECK_EQ_UINT(c3d_rotation_count(f), 0);
        c3d_close(f);
    }
    size_t n;
    uint8_t *bytes = c3dgen_build(g, &n);
    c3d_error err = {0};
    CHECK_EQ_INT(open_strict(bytes, n, &err), C3D_ERR_BAD_PARAMETERS);
    CHECK_EQ_STR(err.param, "ROTATION:DATA_START");
    free(bytes);
    c3dgen_free(g);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_read_every_encoding);
    TEST_RUN(&t, test_convert_every_encoding);
    TEST_RUN(&t, test_params_only);
    TEST_RUN(&t, test_copy_out);
    TEST_RUN(&t, test_edits_keep_rotations);
    TEST_RUN(&t, test_cut_frames);
    TEST_RUN(&t, test_cut_transactional);
    TEST_RUN(&t, test_new_file);
    TEST_RUN(&t, test_set_refusals);
    TEST_RUN(&t, test_truncated_block);
    TEST_RUN(&t, test_hostile_values);
    TEST_RUN(&t, test_sweep);
    TEST_RUN(&t, test_missing_data_start);
    return test_finish(&t);
}
