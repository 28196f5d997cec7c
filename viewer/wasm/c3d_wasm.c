/*
 * The WebAssembly face of libc3d: a thin layer over include/c3d.h that the
 * JS library (viewer/js/c3d.js) calls.  JS cannot read C structs safely, so
 * every struct the library fills is copied here into a flat double array
 * (the order is listed next to each function and mirrored in c3d.js), and
 * every string is returned as a pointer to NUL-terminated UTF-8 owned by
 * the handle.  Only c3dw_* names are exported: the JS side never depends
 * on the library's own function names.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "c3d.h"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#define C3DW_EXPORT EMSCRIPTEN_KEEPALIVE
#else
#define C3DW_EXPORT
#endif

/* One opened file and the result of its open. */
typedef struct c3dw {
    c3d_file *file;
    c3d_status status;
    c3d_error err;
    c3d_error plate_err; /* the last c3dw_plate / c3dw_plate_forces error */
} c3dw;

C3DW_EXPORT void *c3dw_alloc(size_t n)
{
    return malloc(n ? n : 1);
}
C3DW_EXPORT void c3dw_dealloc(void *p)
{
    free(p);
}

/* Never NULL unless out of memory: a failed open keeps its error here. */
C3DW_EXPORT c3dw *c3dw_open(const void *data, size_t size, unsigned strict)
{
    c3dw *h = calloc(1, sizeof *h);
    if (!h) return NULL;
    c3d_open_options opt = C3D_OPEN_OPTIONS_INIT;
    opt.flags = strict ? C3D_OPEN_STRICT : 0;
    h->status = c3d_open_memory(&h->file, data, size, &opt, &h->err);
    return h;
}

C3DW_EXPORT void c3dw_close(c3dw *h)
{
    if (!h) return;
    c3d_close(h->file);
    free(h);
}

C3DW_EXPORT int c3dw_status(const c3dw *h)
{
    return (int)h->status;
}
C3DW_EXPORT const char *c3dw_strerror(int code)
{
    return c3d_strerror((c3d_status)code);
}
C3DW_EXPORT const char *c3dw_error_message(const c3dw *h)
{
    return h->err.message ? h->err.message : "";
}
C3DW_EXPORT double c3dw_error_offset(const c3dw *h)
{
    return (double)h->err.offset;
}
C3DW_EXPORT const char *c3dw_error_param(const c3dw *h)
{
    return h->err.param;
}

/* out[0..19]: processor, storage, analog_format, points, analog_channels,
 * samples_per_frame, frames, frames_declared, first_frame, last_frame,
 * point_rate, analog_rate, point_scale, gen_scale, parameter_block,
 * parameter_blocks, data_start, force_plates, events, file_size. */
C3DW_EXPORT int c3dw_info(const c3dw *h, double *out)
{
    c3d_info i;
    c3d_status s = c3d_file_info(h->file, &i);
    if (s != C3D_OK) return (int)s;
    const double v[20] = {
        i.processor,         i.storage,     i.analog_format,   i.points,      i.analog_channels,
        i.samples_per_frame, i.frames,      i.frames_declared, i.first_frame, i.last_frame,
        i.point_rate,        i.analog_rate, i.point_scale,     i.gen_scale,   i.parameter_block,
        i.parameter_blocks,  i.data_start,  i.force_plates,    i.events,      (double)i.file_size};
    memcpy(out, v, sizeof v);
    return 0;
}

/* out[0..14]: parameter_block, key, points, analog_words, first_frame,
 * last_frame, max_gap, scale, data_start, analog_per_frame, frame_rate,
 * label_range_key, label_range_block, event_label_key, event_count. */
C3DW_EXPORT void c3dw_header(const c3dw *h, double *out)
{
    const c3d_header *r = c3d_file_header(h->file);
    const double v[15] = {r->parameter_block,
                          r->key,
                          r->points,
                          r->analog_words,
                          r->first_frame,
                          r->last_frame,
                          r->max_gap,
                          r->scale,
                          r->data_start,
                          r->analog_per_frame,
                          r->frame_rate,
                          r->label_range_key,
                          r->label_range_block,
                          r->event_label_key,
                          r->event_count};
    memcpy(out, v, sizeof v);
}

/* ---- parameter section ---- */

C3DW_EXPORT size_t c3dw_group_count(const c3dw *h)
{
    return c3d_group_count(h->file);
}
C3DW_EXPORT const char *c3dw_group_name(const c3dw *h, size_t i)
{
    return c3d_group_name(c3d_group_at(h->file, i));
}
C3DW_EXPORT const char *c3dw_group_description(const c3dw *h, size_t i)
{
    return c3d_group_description(c3d_group_at(h->file, i));
}
C3DW_EXPORT int c3dw_group_id(const c3dw *h, size_t i)
{
    return c3d_group_id(c3d_group_at(h->file, i));
}
C3DW_EXPORT int c3dw_group_locked(const c3dw *h, size_t i)
{
    return c3d_group_locked(c3d_group_at(h->file, i));
}

C3DW_EXPORT size_t c3dw_param_count(const c3dw *h)
{
    return c3d_param_count(h->file);
}
C3DW_EXPORT const char *c3dw_param_name(const c3dw *h, size_t i)
{
    return c3d_param_name(c3d_param_at(h->file, i));
}
C3DW_EXPORT const char *c3dw_param_group_name(const c3dw *h, size_t i)
{
    return c3d_param_group_name(c3d_param_at(h->file, i));
}
C3DW_EXPORT const char *c3dw_param_description(const c3dw *h, size_t i)
{
    return c3d_param_description(c3d_param_at(h->file, i));
}

/* out[0..10]: group id, locked, type, ndims, dims[0..6]. */
C3DW_EXPORT void c3dw_param_shape(const c3dw *h, size_t i, double *out)
{
    const c3d_param *p = c3d_param_at(h->file, i);
    out[0] = c3d_param_group_id(p);
    out[1] = c3d_param_locked(p);
    out[2] = c3d_param_type(p);
    out[3] = c3d_param_ndims(p);
    for (int d = 0; d < C3D_MAX_DIMS; d++) out[4 + d] = c3d_param_dim(p, d);
}

C3DW_EXPORT size_t c3dw_param_elements(const c3dw *h, size_t i)
{
    return c3d_param_elements(c3d_param_at(h->file, i));
}
/* Numbers of a numeric parameter into out (capacity n); -1 for char. */
C3DW_EXPORT int c3dw_param_numbers(const c3dw *h, size_t i, double *out, size_t n)
{
    return c3d_param_doubles(c3d_param_at(h->file, i), out, n) == C3D_OK ? 0 : -1;
}
C3DW_EXPORT const char *c3dw_param_string(const c3dw *h, size_t i, size_t k)
{
    const char *s = c3d_param_string(c3d_param_at(h->file, i), k);
    return s ? s : "";
}

/* ---- labels and kinds ---- */

C3DW_EXPORT const char *c3dw_point_label(const c3dw *h, size_t i)
{
    return c3d_point_label(h->file, i);
}
C3DW_EXPORT const char *c3dw_point_description(const c3dw *h, size_t i)
{
    return c3d_point_description(h->file, i);
}
C3DW_EXPORT const char *c3dw_point_units(const c3dw *h)
{
    return c3d_kind_units(h->file, C3D_KIND_MARKER);
}
C3DW_EXPORT const char *c3dw_point_unit(const c3dw *h, size_t i)
{
    const char *u = c3d_point_unit(h->file, i);
    return u ? u : "";
}
C3DW_EXPORT const char *c3dw_point_kind(const c3dw *h, size_t i)
{
    c3d_kind k;
    return c3d_point_kind(h->file, i, &k) == C3D_OK ? c3d_kind_name(k) : "";
}
C3DW_EXPORT const char *c3dw_analog_label(const c3dw *h, size_t i)
{
    return c3d_analog_label(h->file, i);
}
C3DW_EXPORT const char *c3dw_analog_description(const c3dw *h, size_t i)
{
    return c3d_analog_description(h->file, i);
}
C3DW_EXPORT const char *c3dw_analog_unit(const c3dw *h, size_t i)
{
    return c3d_analog_unit(h->file, i);
}

/* ---- data arrays (pointers into the handle; NULL when absent) ---- */

C3DW_EXPORT const float *c3dw_points(const c3dw *h)
{
    return c3d_points(h->file);
}
C3DW_EXPORT const float *c3dw_residuals(const c3dw *h)
{
    return c3d_residuals(h->file);
}
C3DW_EXPORT double c3dw_analog_samples(const c3dw *h)
{
    return (double)c3d_analog_samples(h->file);
}
C3DW_EXPORT const float *c3dw_analog_raw(const c3dw *h)
{
    return c3d_analog_raw(h->file);
}
C3DW_EXPORT const double *c3dw_analog_physical(const c3dw *h)
{
    return c3d_analog_physical(h->file);
}

/* ---- events and time base ---- */

C3DW_EXPORT size_t c3dw_event_count(const c3dw *h)
{
    return c3d_event_count(h->file);
}

/* out[0..5]: source, time, frame, icon_id, status, capture time; strings[0..3]:
 * label, context, description, subject.  Non-zero when i is out of range. */
C3DW_EXPORT int c3dw_event(const c3dw *h, size_t i, double *out, const char **strings)
{
    c3d_event e;
    if (c3d_event_at(h->file, i, &e) != C3D_OK) return -1;
    out[0] = e.source;
    out[1] = e.time;
    out[2] = (double)e.frame;
    out[3] = e.icon_id;
    out[4] = e.status;
    out[5] = c3d_event_time(h->file, &e, C3D_TIME_CAPTURE);
    strings[0] = e.label;
    strings[1] = e.context;
    strings[2] = e.description;
    strings[3] = e.subject;
    return 0;
}

/* base: 0 capture, 1 trial. */
C3DW_EXPORT double c3dw_time_origin(const c3dw *h, int base)
{
    return c3d_time_origin(h->file, base ? C3D_TIME_TRIAL : C3D_TIME_CAPTURE);
}

/* ---- diagnostics ---- */

C3DW_EXPORT size_t c3dw_diagnostic_count(const c3dw *h)
{
    return c3d_diagnostic_count(h->file);
}
/* out[0..1]: code, offset; *message and *name set.  Non-zero out of range. */
C3DW_EXPORT int c3dw_diagnostic(const c3dw *h, size_t i, double *out, const char **message,
                                const char **name)
{
    c3d_diagnostic d;
    if (c3d_diagnostic_at(h->file, i, &d) != C3D_OK) return -1;
    out[0] = d.code;
    out[1] = (double)d.offset;
    *message = d.message;
    *name = c3d_diagnostic_name(d.code);
    return 0;
}

/* ---- force plates ---- */

C3DW_EXPORT size_t c3dw_plate_count(const c3dw *h)
{
    return c3d_plate_count(h->file);
}

C3DW_EXPORT const char *c3dw_plate_error(const c3dw *h)
{
    return h->plate_err.message ? h->plate_err.message : "";
}

/* out[0..38]: type, nchannels, channels[12], corners[12], origin[3],
 * origin_repaired, centre[3], axes[9].  The status is returned. */
C3DW_EXPORT int c3dw_plate(c3dw *h, size_t plate, double *out)
{
    c3d_plate p;
    memset(&h->plate_err, 0, sizeof h->plate_err);
    c3d_status s = c3d_plate_at(h->file, plate, &p, &h->plate_err);
    if (s != C3D_OK) return (int)s;
    size_t k = 0;
    out[k++] = p.type;
    out[k++] = p.nchannels;
    for (int c = 0; c < C3D_PLATE_MAX_CHANNELS; c++) out[k++] = p.channels[c];
    for (int c = 0; c < 4; c++)
        for (int a = 0; a < 3; a++) out[k++] = p.corners[c][a];
    for (int a = 0; a < 3; a++) out[k++] = p.origin[a];
    out[k++] = p.origin_repaired;
    for (int a = 0; a < 3; a++) out[k++] = p.centre[a];
    for (int r = 0; r < 3; r++)
        for (int a = 0; a < 3; a++) out[k++] = p.axes[r][a];
    return 0;
}

/* Samples [first, first+n) of a plate as 13 doubles each: force[3],
 * moment[3], moment_lab[3], cop[3], free_moment.  point_rate: one sample
 * per frame (C3D_FORCES_POINT_RATE).  The status is returned. */
C3DW_EXPORT int c3dw_plate_forces(c3dw *h, size_t plate, int point_rate, double first, double n,
                                  double *out)
{
    c3d_force_options opt = C3D_FORCE_OPTIONS_INIT;
    opt.flags = point_rate ? C3D_FORCES_POINT_RATE : 0;
    uint64_t count = (uint64_t)n;
    c3d_force_sample *tmp = malloc((count ? count : 1) * sizeof *tmp);
    if (!tmp) return (int)C3D_ERR_NOMEM;
    memset(&h->plate_err, 0, sizeof h->plate_err);
    c3d_status s =
        c3d_plate_forces(h->file, plate, &opt, (uint64_t)first, count, tmp, &h->plate_err);
    if (s == C3D_OK) {
        for (uint64_t i = 0; i < count; i++) {
            double *o = out + i * 13;
            const c3d_force_sample *f = &tmp[i];
            for (int a = 0; a < 3; a++) {
                o[a] = f->force[a];
                o[3 + a] = f->moment[a];
                o[6 + a] = f->moment_lab[a];
                o[9 + a] = f->cop[a];
            }
            o[12] = f->free_moment;
        }
    }
    free(tmp);
    return (int)s;
}
