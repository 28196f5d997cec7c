/*
 * Every sample file through every door: c3d_open_path, c3d_open_memory
 * (buffer scribbled over after the call: it must not be kept) and
 * c3d_open_io (short reads of 1000 bytes), plus C3D_OPEN_PARAMS_ONLY.
 * All must agree with each other; a refused file must be refused the same
 * way by each door with a message and an offset inside the file.
 */
#include "corpus.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define IO_CHUNK 1000

static int same_str(const char *a, const char *b)
{
    if (a == NULL || b == NULL) return a == b;
    return strcmp(a, b) == 0;
}

static void cmp_info(corpus_ctx *cx, const char *door, const c3d_info *a, const c3d_info *b)
{
#define F(field)                                                                                   \
    CX_CHECK(cx, a->field == b->field, "%s: info." #field " differs from open_path", door)
    F(processor);
    F(storage);
    F(analog_format);
    F(points);
    F(analog_channels);
    F(samples_per_frame);
    F(frames);
    F(frames_declared);
    F(first_frame);
    F(last_frame);
    F(point_rate);
    F(analog_rate);
    F(point_scale);
    F(gen_scale);
    F(parameter_block);
    F(parameter_blocks);
    F(data_start);
    F(force_plates);
    F(events);
    F(file_size);
#undef F
}

static void cmp_params(corpus_ctx *cx, const char *door, const c3d_file *a, const c3d_file *b)
{
    char what[96];
    snprintf(what, sizeof what, "%s: group count", door);
    size_t ng = c3d_group_count(a);
    if (!CX_EQ_U(cx, what, c3d_group_count(b), ng)) return;
    for (size_t i = 0; i < ng; i++) {
        const c3d_group *ga = c3d_group_at(a, i), *gb = c3d_group_at(b, i);
        if (!CX_CHECK(cx, ga != NULL && gb != NULL, "%s: group %zu NULL", door, i)) return;
        CX_CHECK(cx,
                 same_str(c3d_group_name(ga), c3d_group_name(gb)) &&
                     same_str(c3d_group_description(ga), c3d_group_description(gb)) &&
                     c3d_group_id(ga) == c3d_group_id(gb) &&
                     c3d_group_locked(ga) == c3d_group_locked(gb) &&
                     c3d_group_offset(ga) == c3d_group_offset(gb),
                 "%s: group %zu differs", door, i);
    }
    snprintf(what, sizeof what, "%s: parameter count", door);
    size_t np = c3d_param_count(a);
    if (!CX_EQ_U(cx, what, c3d_param_count(b), np)) return;
    for (size_t i = 0; i < np; i++) {
        const c3d_param *pa = c3d_param_at(a, i), *pb = c3d_param_at(b, i);
        if (!CX_CHECK(cx, pa != NULL && pb != NULL, "%s: param %zu NULL", door, i)) return;
        int same = same_str(c3d_param_name(pa), c3d_param_name(pb)) &&
                   same_str(c3d_param_group_name(pa), c3d_param_group_name(pb)) &&
                   same_str(c3d_param_description(pa), c3d_param_description(pb)) &&
                   c3d_param_group_id(pa) == c3d_param_group_id(pb) &&
                   c3d_param_locked(pa) == c3d_param_locked(pb) &&
                   c3d_param_offset(pa) == c3d_param_offset(pb) &&
                   c3d_param_type(pa) == c3d_param_type(pb) &&
                   c3d_param_ndims(pa) == c3d_param_ndims(pb) &&
                   c3d_param_data_size(pa) == c3d_param_data_size(pb) &&
                   c3d_param_elements(pa) == c3d_param_elements(pb);
        for (int d = 0; same && d < C3D_MAX_DIMS; d++)
            same = c3d_param_dim(pa, d) == c3d_param_dim(pb, d);
        if (same && c3d_param_data_size(pa) > 0) {
            const void *da = c3d_param_data(pa), *db = c3d_param_data(pb);
            same = da != NULL && db != NULL && memcmp(da, db, c3d_param_data_size(pa)) == 0;
        }
        if (!CX_CHECK(cx, same, "%s: parameter %zu (%s:%s) differs", door, i,
                      c3d_param_group_name(pa), c3d_param_name(pa)))
            return;
    }
}

static void cmp_events(corpus_ctx *cx, const char *door, const c3d_file *a, const c3d_file *b)
{
    char what[96];
    snprintf(what, sizeof what, "%s: event count", door);
    size_t n = c3d_event_count(a);
    if (!CX_EQ_U(cx, what, c3d_event_count(b), n)) return;
    for (size_t i = 0; i < n; i++) {
        c3d_event ea, eb;
        memset(&ea, 0, sizeof ea);
        memset(&eb, 0, sizeof eb);
        int ok = c3d_event_at(a, i, &ea) == C3D_OK && c3d_event_at(b, i, &eb) == C3D_OK;
        ok = ok && ea.source == eb.source && same_str(ea.label, eb.label) &&
             same_str(ea.context, eb.context) && same_str(ea.description, eb.description) &&
             same_str(ea.subject, eb.subject) && ea.time == eb.time && ea.frame == eb.frame &&
             ea.icon_id == eb.icon_id && ea.status == eb.status;
        if (!CX_CHECK(cx, ok, "%s: event %zu differs", door, i)) return;
    }
}

static void cmp_diags(corpus_ctx *cx, const char *door, const c3d_file *a, const c3d_file *b)
{
    char what[96];
    snprintf(what, sizeof what, "%s: diagnostic count", door);
    size_t n = c3d_diagnostic_count(a);
    if (!CX_EQ_U(cx, what, c3d_diagnostic_count(b), n)) return;
    for (size_t i = 0; i < n; i++) {
        c3d_diagnostic da, db;
        memset(&da, 0, sizeof da);
        memset(&db, 0, sizeof db);
        int ok = c3d_diagnostic_at(a, i, &da) == C3D_OK && c3d_diagnostic_at(b, i, &db) == C3D_OK &&
                 da.code == db.code && da.offset == db.offset && same_str(da.message, db.message);
        if (!CX_CHECK(cx, ok, "%s: diagnostic %zu differs", door, i)) return;
    }
}

static void cmp_labels(corpus_ctx *cx, const char *door, const c3d_file *a, const c3d_file *b,
                       const c3d_info *in)
{
    for (uint32_t p = 0; p < in->points; p++)
        if (!CX_CHECK(cx,
                      same_str(c3d_point_label(a, p), c3d_point_label(b, p)) &&
                          same_str(c3d_point_description(a, p), c3d_point_description(b, p)),
                      "%s: point %u label/description differs", door, p))
            return;
    for (uint32_t c = 0; c < in->analog_channels; c++) {
        c3d_channel_scaling sa, sb;
        memset(&sa, 0, sizeof sa);
        memset(&sb, 0, sizeof sb);
        c3d_status s1 = c3d_analog_scaling(a, c, &sa), s2 = c3d_analog_scaling(b, c, &sb);
        if (!CX_CHECK(cx,
                      same_str(c3d_analog_label(a, c), c3d_analog_label(b, c)) &&
                          same_str(c3d_analog_unit(a, c), c3d_analog_unit(b, c)) && s1 == s2 &&
                          sa.offset == sb.offset && sa.scale == sb.scale &&
                          sa.gen_scale == sb.gen_scale,
                      "%s: channel %u label/unit/scaling differs", door, c))
            return;
    }
    CX_CHECK(cx, same_str(c3d_kind_units(a, C3D_KIND_MARKER), c3d_kind_units(b, C3D_KIND_MARKER)),
             "%s: point units differ", door);
}

static void cmp_block(corpus_ctx *cx, const char *door, const char *what, const void *a,
                      const void *b, size_t bytes)
{
    if (a == NULL || b == NULL) {
        CX_CHECK(cx, a == b, "%s: %s NULL in one door only", door, what);
        return;
    }
    CX_CHECK(cx, memcmp(a, b, bytes) == 0, "%s: %s differ from open_path", door, what);
}

static void cmp_arrays(corpus_ctx *cx, const char *door, const c3d_file *a, const c3d_file *b,
                       const c3d_info *in)
{
    size_t pf = (size_t)in->frames * in->points;
    size_t as = (size_t)c3d_analog_samples(a) * in->analog_channels;
    cmp_block(cx, door, "points", c3d_points(a), c3d_points(b), pf * 3 * sizeof(float));
    cmp_block(cx, door, "residuals", c3d_residuals(a), c3d_residuals(b), pf * sizeof(float));
    cmp_block(cx, door, "cameras", c3d_cameras(a), c3d_cameras(b), pf);
    cmp_block(cx, door, "word4", c3d_point_word4(a), c3d_point_word4(b), pf * sizeof(float));
    cmp_block(cx, door, "analog raw", c3d_analog_raw(a), c3d_analog_raw(b), as * sizeof(float));
    cmp_block(cx, door, "analog physical", c3d_analog_physical(a), c3d_analog_physical(b),
              as * sizeof(double));
}

static void cmp_files(corpus_ctx *cx, const char *door, const c3d_file *ref, const c3d_file *f,
                      int arrays)
{
    c3d_info ia, ib;
    memset(&ia, 0, sizeof ia);
    memset(&ib, 0, sizeof ib);
    if (!CX_CHECK(cx, c3d_file_info(ref, &ia) == C3D_OK && c3d_file_info(f, &ib) == C3D_OK,
                  "%s: c3d_file_info", door))
        return;
    cmp_info(cx, door, &ia, &ib);
    CX_CHECK(cx, c3d_analog_samples(ref) == c3d_analog_samples(f),
             "%s: c3d_analog_samples %llu vs %llu from open_path", door,
             (unsigned long long)c3d_analog_samples(f),
             (unsigned long long)c3d_analog_samples(ref));
    const c3d_header *ha = c3d_file_header(ref), *hb = c3d_file_header(f);
    if (CX_CHECK(cx, ha != NULL && hb != NULL, "%s: header NULL", door))
        CX_CHECK(cx,
                 memcmp(ha->raw, hb->raw, sizeof ha->raw) == 0 &&
                     ha->event_count == hb->event_count && ha->scale == hb->scale &&
                     ha->frame_rate == hb->frame_rate,
                 "%s: header differs", door);
    cmp_params(cx, door, ref, f);
    cmp_events(cx, door, ref, f);
    cmp_labels(cx, door, ref, f, &ia);
    if (arrays) {
        cmp_diags(cx, door, ref, f);
        cmp_arrays(cx, door, ref, f, &ia);
    }
}

static void check_params_only(corpus_ctx *cx, const char *door, const c3d_file *ref,
                              const c3d_file *f)
{
    cmp_files(cx, door, ref, f, 0);
    CX_CHECK(cx,
             c3d_points(f) == NULL && c3d_residuals(f) == NULL && c3d_cameras(f) == NULL &&
                 c3d_point_word4(f) == NULL && c3d_analog_raw(f) == NULL &&
                 c3d_analog_physical(f) == NULL,
             "%s: params-only open has data arrays", door);
    c3d_info in;
    memset(&in, 0, sizeof in);
    if (c3d_file_info(f, &in) == C3D_OK && in.frames > 0 && in.points > 0) {
        float xyz[3];
        CX_EQ_I(cx, "params-only c3d_copy_points status",
                c3d_copy_points(f, 0, 1, NULL, 0, xyz, NULL), C3D_ERR_NO_DATA);
    }
    if (c3d_file_info(f, &in) == C3D_OK && in.frames > 0 && in.analog_channels > 0 &&
        in.samples_per_frame > 0) {
        uint32_t ch = 0;
        double v;
        CX_EQ_I(cx, "params-only c3d_copy_analog_physical status",
                c3d_copy_analog_physical(f, 0, 1, &ch, 1, &v), C3D_ERR_NO_DATA);
    }
}

static void check_refusal(corpus_ctx *cx, const char *door, c3d_status st, const c3d_error *e,
                          c3d_status ref_st, const c3d_error *ref, size_t size)
{
    CX_EQ_I(cx, door, st, ref_st);
    CX_EQ_I(cx, "error.code", e->code, st);
    CX_CHECK(cx, e->message != NULL && e->message[0] != '\0', "%s: no error message", door);
    CX_CHECK(cx, e->offset == ref->offset, "%s: error offset %llu vs %llu", door,
             (unsigned long long)e->offset, (unsigned long long)ref->offset);
    CX_CHECK(cx, e->offset > 0 && e->offset <= size,
             "%s: error offset %llu is not a meaningful position in a %zu-byte file", door,
             (unsigned long long)e->offset, size);
}

static void check_file(corpus_ctx *cx, const char *rel)
{
    char path[4096];
    corpus_set_file(cx, rel);
    corpus_path(cx, rel, path, sizeof path);
    size_t size = 0;
    uint8_t *bytes = corpus_read_file(path, &size);
    if (!CX_CHECK(cx, bytes != NULL, "cannot read %s", path)) return;

    c3d_file *fp = NULL, *fm = NULL, *fi = NULL, *pp = NULL, *pm = NULL;
    c3d_error ep, em, ei, epp, epm;
    c3d_status sp = corpus_open_path(path, 0, &fp, &ep);

    uint8_t *copy = malloc(size ? size : 1);
    if (!CX_CHECK(cx, copy != NULL, "out of memory")) {
        free(bytes);
        c3d_close(fp);
        return;
    }
    memcpy(copy, bytes, size);
    c3d_status sm = corpus_open_memory(copy, size, 0, &fm, &em);
    memset(copy, 0xA5, size); /* the handle must not refer to the buffer */
    c3d_status si = corpus_open_io(bytes, size, IO_CHUNK, 0, &fi, &ei);
    c3d_status spp = corpus_open_path(path, C3D_OPEN_PARAMS_ONLY, &pp, &epp);
    memcpy(copy, bytes, size);
    c3d_status spm = corpus_open_memory(copy, size, C3D_OPEN_PARAMS_ONLY, &pm, &epm);
    memset(copy, 0x5A, size);

    if (sp == C3D_OK) {
        CX_CHECK(cx, fp != NULL, "open_path OK but NULL handle");
        CX_EQ_I(cx, "open_memory status", sm, C3D_OK);
        CX_EQ_I(cx, "open_io status", si, C3D_OK);
        CX_EQ_I(cx, "open_path PARAMS_ONLY status", spp, C3D_OK);
        CX_EQ_I(cx, "open_memory PARAMS_ONLY status", spm, C3D_OK);
        if (fp && fm) cmp_files(cx, "open_memory", fp, fm, 1);
        if (fp && fi) cmp_files(cx, "open_io", fp, fi, 1);
        if (fp && pp) check_params_only(cx, "open_path PARAMS_ONLY", fp, pp);
        if (fp && pm) check_params_only(cx, "open_memory PARAMS_ONLY", fp, pm);
    } else {
        /* The table expects every sample to open: report the refusal. */
        CX_FAIL(cx, "refused: %s (status %d) \"%s\" at offset %llu param \"%s\"", c3d_strerror(sp),
                (int)sp, ep.message ? ep.message : "(null)", (unsigned long long)ep.offset,
                ep.param);
        CX_CHECK(cx, fp == NULL, "failed open_path left a handle");
        check_refusal(cx, "open_memory", sm, &em, sp, &ep, size);
        check_refusal(cx, "open_io", si, &ei, sp, &ep, size);
        check_refusal(cx, "open_path", sp, &ep, sp, &ep, size);
    }
    c3d_close(fp);
    c3d_close(fm);
    c3d_close(fi);
    c3d_close(pp);
    c3d_close(pm);
    free(copy);
    free(bytes);
}

void corpus_test_doors(corpus_ctx *cx)
{
    for (size_t i = 0; i < corpus_file_count(); i++) check_file(cx, corpus_file_at(i));
}
