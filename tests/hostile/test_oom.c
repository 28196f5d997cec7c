/*
 * Out of memory: the caller's allocator fails its Nth call, N = 1, 2, ...
 * until the operation succeeds, for open (memory and callback doors,
 * params-only, strict), reads that allocate (audit, integer plan, force
 * plates) and edits (c3d_set_param, c3d_add_point, c3d_cut_frames,
 * c3d_add_event and a few more).  Each injected failure must give
 * C3D_ERR_NOMEM, leave the handle usable (walked and saved again) and leak
 * nothing: the allocator counts live blocks (ASan and valgrind look too).
 * test_write_fs.c does the same for save; not repeated here.
 */
#include "example.h"
#include "hostile.h"

#define MAX_STEPS 200000u

typedef struct input {
    const char *name;
    uint8_t *bytes;
    size_t size;
} input;

/* The example with its first point named in POINT:ANGLES and a second
 * point in POINT:MOMENTS: c3d_remove_point then edits the kind lists too,
 * and must be all or nothing with them. */
static uint8_t *with_kind_lists(const uint8_t *bytes, size_t size, size_t *out_size)
{
    c3d_file *f = NULL;
    void *out = NULL;
    uint8_t *copy = NULL;
    if (c3d_open_memory(&f, bytes, size, NULL, NULL) != C3D_OK) return NULL;
    /* copies: an edit frees the labels the handle handed out */
    char a0[64] = "", a1[64] = "";
    const char *angle = a0, *moment = a1;
    snprintf(a0, sizeof a0, "%s", c3d_point_label(f, 0) ? c3d_point_label(f, 0) : "");
    snprintf(a1, sizeof a1, "%s", c3d_point_label(f, 1) ? c3d_point_label(f, 1) : "");
    if (a0[0] && a1[0] && c3d_set_param_strings(f, "POINT:ANGLES", &angle, 1) == C3D_OK &&
        c3d_set_param_strings(f, "POINT:MOMENTS", &moment, 1) == C3D_OK &&
        c3d_save_memory(f, NULL, &out, out_size, NULL) == C3D_OK) {
        copy = malloc(*out_size);
        if (copy) memcpy(copy, out, *out_size);
    }
    c3d_free(out);
    c3d_close(f);
    return copy;
}

static size_t load_inputs(input *in, size_t cap)
{
    size_t n = 0;
    static const int kinds[2][2] = {{C3DGEN_INTEL, C3DGEN_INT}, {C3DGEN_DEC, C3DGEN_FLOAT}};
    static const char *const names[2] = {"example intel int", "example dec float"};
    for (int i = 0; i < 2 && n < cap; i++, n++) {
        c3dgen *g = example_new(kinds[i][0], kinds[i][1]);
        in[n].name = names[i];
        in[n].bytes = c3dgen_build(g, &in[n].size);
        c3dgen_free(g);
    }
    if (n < cap && (in[n].bytes = with_kind_lists(in[0].bytes, in[0].size, &in[n].size)) != NULL)
        in[n++].name = "example with kind lists";
    /* small real files when present: many parameters, force plates */
    static const char *const samples[] = {"sample_16/basketball.c3d", "sample_10/TYPE-2.C3D"};
    for (size_t i = 0; i < 2 && n < cap && hz_have_samples() && !hz_quick(); i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", samples_dir(), samples[i]);
        if ((in[n].bytes = hz_read_file(path, &in[n].size)) != NULL) in[n++].name = samples[i];
    }
    return n;
}

static void free_inputs(input *in, size_t n)
{
    for (size_t i = 0; i < n; i++) free(in[i].bytes);
}

/* ---- open ---------------------------------------------------------------------- */

enum door { DOOR_MEMORY, DOOR_IO, DOOR_PARAMS_ONLY, DOOR_DERIVED, DOOR_STRICT };
static const char *const door_names[] = {"memory", "io", "params-only", "derived", "strict"};

static c3d_status open_door(enum door d, const input *in, hz_alloc *a, c3d_file **f, c3d_error *err)
{
    c3d_allocator al = hz_allocator(a);
    c3d_open_options o = {sizeof(c3d_open_options), &al, 0};
    if (d == DOOR_PARAMS_ONLY) o.flags = C3D_OPEN_PARAMS_ONLY;
    if (d == DOOR_STRICT) o.flags = C3D_OPEN_STRICT;
    if (d == DOOR_DERIVED) o.derived = C3D_DERIVED_ALL; /* made by the open's pass */
    if (d == DOOR_IO) {
        fz_mem_io m;
        c3d_io io = fz_mem_io_init(&m, in->bytes, in->size, 4096);
        return c3d_open_io(f, &io, &o, err);
    }
    return c3d_open_memory(f, in->bytes, in->size, &o, err);
}

static void test_open_nomem(test_ctx *t)
{
    input in[5];
    size_t n = load_inputs(in, 5);
    for (size_t i = 0; i < n; i++) {
        for (int d = DOOR_MEMORY; d <= DOOR_STRICT; d++) {
            size_t nth, failures = 0;
            int done = 0;
            for (nth = 1; nth < MAX_STEPS && !done; nth++) {
                hz_alloc a;
                memset(&a, 0, sizeof a);
                a.fail_at = nth;
                c3d_file *f = NULL;
                c3d_error err;
                memset(&err, 0, sizeof err);
                c3d_status st = open_door((enum door)d, &in[i], &a, &f, &err);
                if (a.failed == 0) {
                    done = 1;
                    /* the strict door may refuse a damaged file for its own reasons */
                    CHECK_MSG(st == C3D_OK || d == DOOR_STRICT, "%s (%s): open %s", in[i].name,
                              door_names[d], c3d_strerror(st));
                    a.fail_at = 0; /* the walk allocates too (audit) */
                    if (st == C3D_OK && d != DOOR_PARAMS_ONLY) fz_walk_all(f);
                } else {
                    failures++;
                    CHECK_MSG(st == C3D_ERR_NOMEM && f == NULL && err.code == C3D_ERR_NOMEM &&
                                  err.message != NULL,
                              "%s (%s), allocation %zu failing: open gave %s", in[i].name,
                              door_names[d], nth, c3d_strerror(st));
                }
                c3d_close(f);
                CHECK_MSG(a.live == 0 && a.bad_frees == 0,
                          "%s (%s), allocation %zu failing: %zu blocks leaked, %zu bad frees",
                          in[i].name, door_names[d], nth, a.live, a.bad_frees);
                if (t->failures > 20) break;
            }
            CHECK_MSG(done, "%s (%s): open never succeeded", in[i].name, door_names[d]);
            CHECK(failures > 0);
            printf("  %-26s %-11s %5zu allocations failed in turn\n", in[i].name, door_names[d],
                   failures);
        }
    }
    free_inputs(in, n);
}

/* ---- reads that allocate, and edits ---------------------------------------------- */

typedef c3d_status (*operation)(c3d_file *f);

static c3d_status op_audit(c3d_file *f)
{
    c3d_finding *fi = NULL;
    size_t n = 0;
    c3d_status st = c3d_audit(f, &fi, &n);
    if (st == C3D_OK) c3d_free(fi);
    return st;
}

static c3d_status op_plan_int(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    c3d_int_analog plan[64];
    if (info.analog_channels > 64) return C3D_OK;
    c3d_status st = c3d_plan_int_analog(f, plan);
    return st == C3D_ERR_NOMEM ? st : C3D_OK; /* other refusals are not this test's */
}

#ifdef FZ_HAVE_PLATES
static c3d_status op_plates(c3d_file *f)
{
    for (size_t i = 0; i < c3d_plate_count(f) && i < 4; i++) {
        c3d_force_sample out[8];
        c3d_status st = c3d_plate_forces(f, i, NULL, 0, 8, out, NULL);
        if (st == C3D_ERR_NOMEM) return st;
    }
    return C3D_OK;
}
#endif

static c3d_status op_set_param(c3d_file *f)
{
    int dims[2] = {3, 2};
    int16_t v[6] = {1, -2, 3, -4, 5, -6};
    return c3d_set_param(f, "HOSTILE:TABLE", C3D_TYPE_INT16, 2, dims, v, "a new table");
}

static c3d_status op_replace_param(c3d_file *f)
{
    return c3d_set_param_string(f, "POINT:UNITS", "m");
}

static c3d_status op_add_point(c3d_file *f)
{
    return c3d_add_point(f, "NEWPOINT", "added under memory pressure", NULL);
}

static c3d_status op_add_analog(c3d_file *f)
{
    return c3d_add_analog(f, "NEWCH", "added channel", "V", 0, 0.5, NULL);
}

static c3d_status op_cut_frames(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    if (info.frames < 3) return c3d_cut_frames(f, 0, info.frames);
    return c3d_cut_frames(f, 1, info.frames - 2);
}

static c3d_status op_add_event(c3d_file *f)
{
    c3d_event e;
    memset(&e, 0, sizeof e);
    e.source = C3D_EVENT_PARAMETER;
    e.label = "Foot Strike";
    e.context = "Left";
    e.description = "added";
    e.subject = "";
    e.time = 0.02;
    return c3d_add_event(f, &e, NULL);
}

static c3d_status op_add_header_event(c3d_file *f)
{
    c3d_event e;
    memset(&e, 0, sizeof e);
    e.source = C3D_EVENT_HEADER;
    e.label = "HEV";
    e.context = "";
    e.description = "";
    e.subject = "";
    e.time = 0.02;
    c3d_status st = c3d_add_event(f, &e, NULL);
    return st == C3D_ERR_RANGE || st == C3D_ERR_TOO_LARGE ? C3D_OK : st; /* 18 already */
}

static c3d_status op_grow_frames(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return c3d_set_frame_count(f, info.frames + 5);
}

static c3d_status op_remove_point(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return info.points ? c3d_remove_point(f, 0) : C3D_OK;
}

static c3d_status op_rename_point(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return info.points ? c3d_set_point_label(f, 0, "RENAMED") : C3D_OK;
}

static c3d_status op_rename_channel(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return info.analog_channels ? c3d_set_analog_label(f, 0, "RENAMED") : C3D_OK;
}

static c3d_status op_set_unit(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return info.analog_channels ? c3d_set_analog_unit(f, 0, "mV") : C3D_OK;
}

static c3d_status op_gen_scale(c3d_file *f)
{
    return c3d_set_gen_scale(f, 0.25, C3D_SCALE_KEEP_PHYSICAL, NULL);
}

static c3d_status op_channel_scale(c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    return info.analog_channels ? c3d_set_channel_scale(f, 0, 0.5, C3D_SCALE_RESCALE, NULL)
                                : C3D_OK;
}

static c3d_status op_channel_offset_keep(c3d_file *f)
{
    c3d_info info;
    c3d_channel_scaling sc;
    c3d_file_info(f, &info);
    if (!info.analog_channels || c3d_analog_scaling(f, 0, &sc) != C3D_OK) return C3D_OK;
    /* raw samples re-expressed under a new OFFSET: the data arrays change too */
    c3d_status st = c3d_set_channel_offset(f, 0, sc.offset + 2.0, C3D_SCALE_KEEP_PHYSICAL, NULL);
    return st == C3D_ERR_NOMEM ? st : C3D_OK; /* other refusals are not this test's */
}

static c3d_status op_make_int(c3d_file *f)
{
    c3d_status st = c3d_make_int_analog(f, 0.0, NULL);
    return st == C3D_ERR_NOMEM ? st : C3D_OK; /* other refusals are not this test's */
}

static c3d_status op_set_rotations(c3d_file *f)
{
    static const char *const labels[1] = {"PELVIS"};
    c3d_info info;
    c3d_file_info(f, &info);
    float poses[16 * 4] = {0}, rel[4] = {0};
    for (int k = 0; k < 4; k++)
        poses[16 * k] = poses[16 * k + 5] = poses[16 * k + 10] = poses[16 * k + 15] = 1.0f;
    if (info.frames < 4) return C3D_OK;
    return c3d_set_rotations(f, labels, 1, 4, info.point_rate, poses, rel);
}

static const struct {
    const char *name;
    operation op;
    int edits;
} operations[] = {
    {"c3d_audit", op_audit, 0},
    {"c3d_plan_int_analog", op_plan_int, 0},
#ifdef FZ_HAVE_PLATES
    {"c3d_plate_forces", op_plates, 0},
#endif
    {"c3d_set_param (new group)", op_set_param, 1},
    {"c3d_set_param_string", op_replace_param, 1},
    {"c3d_add_point", op_add_point, 1},
    {"c3d_add_analog", op_add_analog, 1},
    {"c3d_cut_frames", op_cut_frames, 1},
    {"c3d_add_event", op_add_event, 1},
    {"c3d_add_event (header)", op_add_header_event, 1},
    {"c3d_set_frame_count", op_grow_frames, 1},
    {"c3d_remove_point", op_remove_point, 1},
    {"c3d_set_point_label", op_rename_point, 1},
    {"c3d_set_analog_label", op_rename_channel, 1},
    {"c3d_set_analog_unit", op_set_unit, 1},
    {"c3d_set_gen_scale", op_gen_scale, 1},
    {"c3d_set_channel_scale", op_channel_scale, 1},
    {"c3d_set_channel_offset (keep)", op_channel_offset_keep, 1},
    {"c3d_make_int_analog", op_make_int, 1},
    {"c3d_set_rotations", op_set_rotations, 1},
};

/* FNV-1a over every group and parameter as the API gives them (order,
 * names, types, dimensions, values, descriptions, locks): a failed edit must
 * leave this unchanged. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const uint8_t *b = p;
    for (size_t i = 0; i < n; i++) h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

static uint64_t params_print(const c3d_file *f)
{
    uint64_t h = 14695981039346656037ull;
    for (size_t i = 0; i < c3d_group_count(f); i++) {
        const c3d_group *g = c3d_group_at(f, i);
        const char *name = c3d_group_name(g), *desc = c3d_group_description(g);
        h = fnv(h, name, strlen(name) + 1);
        h = fnv(h, desc, strlen(desc) + 1);
    }
    for (size_t i = 0; i < c3d_param_count(f); i++) {
        const c3d_param *p = c3d_param_at(f, i);
        const char *g = c3d_param_group_name(p), *n = c3d_param_name(p),
                   *d = c3d_param_description(p);
        int meta[4 + 7] = {c3d_param_type(p), c3d_param_ndims(p), c3d_param_locked(p),
                           c3d_param_group_id(p)};
        for (int k = 0; k < 7; k++) meta[4 + k] = c3d_param_dim(p, k);
        h = fnv(h, g, strlen(g) + 1);
        h = fnv(h, n, strlen(n) + 1);
        h = fnv(h, d, strlen(d) + 1);
        h = fnv(h, meta, sizeof meta);
        if (c3d_param_data(p)) h = fnv(h, c3d_param_data(p), c3d_param_data_size(p));
    }
    return h;
}

/* The same over the data arrays: points, residuals, analog raw samples and
 * physical values (a failed scale edit must not change one of them). */
static uint64_t data_print(const c3d_file *f)
{
    c3d_info in;
    uint64_t h = 14695981039346656037ull;
    c3d_file_info(f, &in);
    size_t k = (size_t)in.frames * in.points,
           v = (size_t)c3d_analog_samples(f) * in.analog_channels;
    h = fnv(h, &in, sizeof in);
    if (c3d_points(f)) h = fnv(fnv(h, c3d_points(f), 12 * k), c3d_residuals(f), 4 * k);
    if (c3d_analog_raw(f)) h = fnv(fnv(h, c3d_analog_raw(f), 4 * v), c3d_analog_physical(f), 8 * v);
    return h;
}

/* After a refused operation the handle still works: every accessor, and a
 * save that reopens. */
static void check_usable(test_ctx *t, const c3d_file *f, const char *what)
{
    /* the label promises first, as a test failure rather than a crash */
    c3d_info info;
    c3d_file_info(f, &info);
    int ok = c3d_kind_units(f, C3D_KIND_MARKER) != NULL;
    for (size_t i = 0; i < info.points; i++)
        ok &= c3d_point_label(f, i) != NULL && c3d_point_description(f, i) != NULL;
    for (size_t i = 0; i < info.analog_channels; i++)
        ok &= c3d_analog_label(f, i) != NULL && c3d_analog_unit(f, i) != NULL &&
              c3d_analog_description(f, i) != NULL;
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        ok &= c3d_event_at(f, i, &e) == C3D_OK && e.label != NULL && e.context != NULL &&
              e.description != NULL && e.subject != NULL;
    }
    if (!CHECK_MSG(ok,
                   "%s: NULL labels, units or event strings afterwards (the handle lost "
                   "its model)",
                   what))
        return;
    fz_set_context(what);
    fz_walk_all(f);
    void *out = NULL;
    size_t n = 0;
    c3d_status st = c3d_save_memory(f, NULL, &out, &n, NULL);
    CHECK_MSG(st == C3D_OK, "%s: save after the failure gave %s", what, c3d_strerror(st));
    if (st == C3D_OK) {
        c3d_file *g = NULL;
        st = c3d_open_memory(&g, out, n, NULL, NULL);
        CHECK_MSG(st == C3D_OK, "%s: saved file does not reopen: %s", what, c3d_strerror(st));
        c3d_close(g);
        c3d_free(out);
    }
}

static void test_operations_nomem(test_ctx *t)
{
    input in[5];
    size_t n = load_inputs(in, 5);
    for (size_t i = 0; i < n; i++) {
        for (size_t k = 0; k < sizeof operations / sizeof operations[0]; k++) {
            size_t nth, failures = 0;
            int done = 0, failures_before = t->failures;
            for (nth = 1; nth < MAX_STEPS && !done; nth++) {
                hz_alloc a;
                memset(&a, 0, sizeof a);
                c3d_allocator al = hz_allocator(&a);
                c3d_open_options o = {sizeof(c3d_open_options), &al, 0};
                c3d_file *f = NULL;
                if (!CHECK(c3d_open_memory(&f, in[i].bytes, in[i].size, &o, NULL) == C3D_OK)) break;
                uint64_t print = params_print(f), data = data_print(f);
                a.fail_at = a.calls + nth;
                c3d_status st = operations[k].op(f);
                char what[200];
                snprintf(what, sizeof what, "%s on %s, allocation %zu failing", operations[k].name,
                         in[i].name, nth);
                if (a.failed == 0) {
                    done = 1;
                    CHECK_MSG(st == C3D_OK || operations[k].edits, "%s: %s", what,
                              c3d_strerror(st));
                } else {
                    failures++;
                    CHECK_MSG(st == C3D_ERR_NOMEM, "%s: gave %s", what, c3d_strerror(st));
                    a.fail_at = 0;
                    CHECK_MSG(params_print(f) == print,
                              "%s: the parameters changed although the edit failed", what);
                    CHECK_MSG(data_print(f) == data,
                              "%s: the data arrays changed although the edit failed", what);
                    check_usable(t, f, what);
                }
                c3d_close(f);
                CHECK_MSG(a.live == 0 && a.bad_frees == 0, "%s: %zu blocks leaked, %zu bad frees",
                          what, a.live, a.bad_frees);
                if (t->failures - failures_before >= 3)
                    break; /* enough said about this operation */
            }
            CHECK_MSG(done || t->failures > failures_before, "%s on %s never succeeded",
                      operations[k].name, in[i].name);
            printf("  %-26s %-26s %4zu allocations failed in turn\n", in[i].name,
                   operations[k].name, failures);
        }
    }
    fz_set_context(NULL);
    free_inputs(in, n);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_open_nomem);
    TEST_RUN(&t, test_operations_nomem);
    return test_finish(&t);
}
