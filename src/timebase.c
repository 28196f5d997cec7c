/* The time base of every output: capture time (EVENT:TIMES) or trial time. */
#include "c3d_internal.h"

#include <math.h>

/* (first_frame - 1) / rate: a frame numbered n is at (n - 1) / POINT:RATE
 * in capture time, the rule EVENT:TIMES follows (frame = round(t x rate) + 1). */
static double capture_origin(const c3d_file *file)
{
    double rate = file->info.point_rate;
    if (!(rate > 0.0) || !isfinite(rate)) return NAN;
    return ((double)file->info.first_frame - 1.0) / rate;
}

double c3d_time_origin(const c3d_file *file, c3d_time_base base)
{
    if (!file) return NAN;
    double origin = capture_origin(file);
    if (base == C3D_TIME_TRIAL) return isnan(origin) ? NAN : 0.0;
    return origin;
}

double c3d_event_time(const c3d_file *file, const c3d_event *event, c3d_time_base base)
{
    if (!file || !event) return NAN;
    /* header event times count from the first stored frame (spec 5.3) */
    if (event->source == C3D_EVENT_HEADER)
        return base == C3D_TIME_TRIAL ? event->time : event->time + capture_origin(file);
    return base == C3D_TIME_TRIAL ? event->time - capture_origin(file) : event->time;
}
