/*
 * Fuzz target: the parameter section.  Opens with C3D_OPEN_PARAMS_ONLY and
 * walks every group, parameter and record, every getter and lookup, the
 * labels and events built from them; strict mode must agree with the
 * lenient open.
 */
#include "fuzz_check.h"

#include <string.h>

int c3d_fuzz_params(const uint8_t *data, size_t size)
{
    c3d_open_options o = {sizeof(c3d_open_options), NULL, C3D_OPEN_PARAMS_ONLY};
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, data, size, &o, &err);
    if (st != C3D_OK) {
        fz_check_failed_open(st, f, &err);
        return 0;
    }
    fz_walk_params(f);
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);
    FZ_ASSERT(c3d_points(f) == NULL && c3d_analog_raw(f) == NULL && c3d_analog_physical(f) == NULL);
    for (size_t i = 0; i < info.points; i++) FZ_ASSERT(c3d_point_label(f, i) != NULL);
    for (size_t i = 0; i < info.analog_channels; i++)
        FZ_ASSERT(c3d_analog_label(f, i) != NULL && c3d_analog_unit(f, i) != NULL);
    for (size_t i = 0; i < c3d_event_count(f); i++) {
        c3d_event e;
        FZ_ASSERT(c3d_event_at(f, i, &e) == C3D_OK && e.label != NULL);
    }
    fz_check_strict(data, size, C3D_OPEN_PARAMS_ONLY, f);
    c3d_close(f);
    return 0;
}
