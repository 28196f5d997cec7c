/* Creating a file from nothing: the minimum parameter set of spec 7.10. */
#include "c3d_internal.h"

#include <math.h>
#include <string.h>

static c3d_status empty_list(c3d_file *f, const char *group, const char *name)
{
    return c3d__put_string_list(f, group, name, NULL, 0);
}

static c3d_status minimum_parameters(c3d_file *f, const c3d_new_options *o)
{
    double rate = o->point_rate;
    const char *units = o->point_units ? o->point_units : "mm";
    int ulen[1] = {(int)strlen(units)};
    c3d_status st = C3D_OK;
    c3d__add_group(f, "POINT", "3-D point parameters", &st);
    if (st == C3D_OK) c3d__add_group(f, "ANALOG", "Analog data parameters", &st);
    if (st == C3D_OK) c3d__add_group(f, "FORCE_PLATFORM", "Force platform parameters", &st);
    if (st == C3D_OK) st = c3d__put_int16(f, "POINT", "USED", 0);
    if (st == C3D_OK) st = c3d__put_float(f, "POINT", "SCALE", (float)f->info.point_scale);
    if (st == C3D_OK) st = c3d__put_float(f, "POINT", "RATE", (float)rate);
    if (st == C3D_OK) st = c3d__put_int16(f, "POINT", "DATA_START", 2);
    if (st == C3D_OK) st = c3d__put_int16(f, "POINT", "FRAMES", 0);
    if (st == C3D_OK) st = empty_list(f, "POINT", "LABELS");
    if (st == C3D_OK) st = empty_list(f, "POINT", "DESCRIPTIONS");
    if (st == C3D_OK) st = c3d__put_param(f, "POINT", "UNITS", C3D_TYPE_CHAR, 1, ulen, units, NULL);
    if (st == C3D_OK) st = c3d__put_int16(f, "ANALOG", "USED", 0);
    if (st == C3D_OK)
        st = c3d__put_float(f, "ANALOG", "RATE", (float)(rate * o->samples_per_frame));
    if (st == C3D_OK) st = c3d__put_float(f, "ANALOG", "GEN_SCALE", (float)f->info.gen_scale);
    if (st == C3D_OK) st = c3d__put_number_list(f, "ANALOG", "SCALE", C3D_TYPE_FLOAT, NULL, 0);
    if (st == C3D_OK) st = c3d__put_number_list(f, "ANALOG", "OFFSET", C3D_TYPE_INT16, NULL, 0);
    if (st == C3D_OK) st = empty_list(f, "ANALOG", "LABELS");
    if (st == C3D_OK) st = empty_list(f, "ANALOG", "DESCRIPTIONS");
    if (st == C3D_OK) st = empty_list(f, "ANALOG", "UNITS");
    if (st == C3D_OK) st = c3d__put_int16(f, "FORCE_PLATFORM", "USED", 0);
    return st;
}

c3d_status c3d_new(c3d_file **out, const c3d_new_options *o, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(o)) {
        if (out) *out = NULL;
        return c3d__options_error(err);
    }
    if (!out || !o)
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL handle pointer or options", 0, NULL);
    *out = NULL;
    if (!(o->point_rate > 0) || !isfinite(o->point_rate) || o->samples_per_frame > C3D_MAX_COUNT ||
        (o->processor && (o->processor < C3D_PROC_INTEL || o->processor > C3D_PROC_MIPS)) ||
        (o->storage && o->storage != C3D_STORAGE_INT && o->storage != C3D_STORAGE_FLOAT) ||
        (o->point_units && strlen(o->point_units) > 255))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "invalid options for a new file", 0, NULL);
    c3d_alloc al;
    c3d__alloc_init(&al, o->allocator);
    c3d_file *f = c3d__calloc(&al, 1, sizeof *f);
    if (!f) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    f->al = al;
    c3d__derived_init(f);
    f->processor = o->processor ? o->processor : C3D_PROC_INTEL;
    c3d_info *in = &f->info;
    in->processor = f->processor;
    in->storage = o->storage ? o->storage : C3D_STORAGE_FLOAT;
    in->point_scale = 0; /* chosen from the data when saved */
    in->gen_scale = o->gen_scale != 0 ? o->gen_scale : 1.0;
    in->samples_per_frame = o->samples_per_frame;
    in->point_rate = o->point_rate;
    in->analog_rate = o->point_rate * o->samples_per_frame;
    in->first_frame = 1;
    in->parameter_block = 2;
    f->header.parameter_block = 2;
    f->header.key = C3D_KEY;
    f->header.event_label_key = C3D_LABEL_KEY; /* spec 10.7 */
    f->header.frame_rate = (float)o->point_rate;
    f->header.first_frame = 1;
    for (int i = 0; i < C3D_HEADER_EVENTS; i++) memset(f->header.event_labels[i], ' ', 4);
    c3d_status st = minimum_parameters(f, o);
    if (st == C3D_OK) st = c3d__update_frame_bytes(f);
    if (st == C3D_OK) st = c3d__refresh_model(f);
    if (st != C3D_OK) {
        c3d_close(f);
        return c3d__fail(err, st, NULL, 0, NULL);
    }
    *out = f;
    return C3D_OK;
}
