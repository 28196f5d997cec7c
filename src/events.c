/* Events: the header's event table and the EVENT group, behind one list. */
#include "c3d_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

static c3d_status push_event(c3d_file *f, const c3d_event *ev, const char *text[4])
{
    c3d_event_item *it = c3d__vec_push(&f->al, &f->events, sizeof *it);
    if (!it) return C3D_ERR_NOMEM;
    for (int k = 0; k < 4; k++) {
        it->owned[k] = c3d__strndup(&f->al, text[k], strlen(text[k]));
        if (!it->owned[k]) return C3D_ERR_NOMEM;
    }
    it->ev = *ev;
    it->ev.label = it->owned[0];
    it->ev.context = it->owned[1];
    it->ev.description = it->owned[2];
    it->ev.subject = it->owned[3];
    return C3D_OK;
}

static int64_t frame_at(double t, double rate, int64_t frame_of_zero)
{
    if (!(rate > 0) || !isfinite(t) || fabs(t * rate) > 9.0e15) return frame_of_zero;
    return (int64_t)llround(t * rate) + frame_of_zero;
}

/* Times that are NaN or infinite place an event nowhere: one diagnostic
 * per list; the events are kept with the time as stored and the frame of
 * time 0. */
static void note_nonfinite(c3d_file *f, size_t bad, size_t first, const char *list, uint64_t at)
{
    if (bad)
        c3d__diag(f, C3D_DIAG_EVENTS, at,
                  "%zu %s event time(s) are not finite numbers (first: event %zu); kept at the "
                  "frame of time 0",
                  bad, list, first + 1);
}

/* Header times count from the first stored frame (time 0.0). */
static c3d_status header_events(c3d_file *f)
{
    const c3d_header *h = &f->header;
    int n = h->event_count;
    if (n == 0) return C3D_OK;
    if (n < 0 || n > C3D_HEADER_EVENTS) {
        c3d__diag(f, C3D_DIAG_EVENTS, 300,
                  "header event count %d is outside 0..18; header events ignored", n);
        return C3D_OK;
    }
    if (h->event_label_key != C3D_LABEL_KEY)
        c3d__diag(f, C3D_DIAG_EVENTS, 298, "header events without the 4-character label key 12345");
    size_t bad = 0, first_bad = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(h->event_times[i]) && bad++ == 0) first_bad = (size_t)i;
        char label[5];
        size_t len = 4;
        memcpy(label, h->event_labels[i], 5);
        while (len > 0 && (label[len - 1] == ' ' || label[len - 1] == '\0')) len--;
        label[len] = '\0';
        c3d_event ev = {0};
        ev.source = C3D_EVENT_HEADER;
        ev.time = h->event_times[i];
        ev.frame = frame_at(ev.time, f->info.point_rate, f->info.first_frame);
        ev.status = h->event_status[i];
        const char *text[4] = {label, "", "", ""};
        c3d_status st = push_event(f, &ev, text);
        if (st != C3D_OK) return st;
    }
    note_nonfinite(f, bad, first_bad, "header", 304); /* word 153: the first time */
    return C3D_OK;
}

/* EVENT:TIMES (2, USED): minutes then seconds; capture-absolute, so frame 1
 * is time 0 whatever the first stored frame is. */
static c3d_status group_events(c3d_file *f)
{
    const c3d_param *used = c3d__param(f, "EVENT", "USED");
    const c3d_param *times = c3d__param(f, "EVENT", "TIMES");
    uint32_t n;
    if (!used || c3d_param_uint(used, 0, &n) != C3D_OK || n == 0) return C3D_OK;
    if (!times || times->type == C3D_TYPE_CHAR || times->elements < 2 * (size_t)n) {
        c3d__diag(f, C3D_DIAG_EVENTS, used->offset,
                  "EVENT:USED is %u but EVENT:TIMES does not hold %u times; EVENT group ignored", n,
                  n);
        return C3D_OK;
    }
    const c3d_param *labels = c3d__param(f, "EVENT", "LABELS");
    const c3d_param *contexts = c3d__param(f, "EVENT", "CONTEXTS");
    const c3d_param *descriptions = c3d__param(f, "EVENT", "DESCRIPTIONS");
    const c3d_param *subjects = c3d__param(f, "EVENT", "SUBJECTS");
    const c3d_param *icons = c3d__param(f, "EVENT", "ICON_IDS");
    if (!icons) icons = c3d__param(f, "EVENT", "ICONS_IDS"); /* Motion Analysis spelling */
    size_t bad = 0, first_bad = 0;
    for (uint32_t i = 0; i < n; i++) {
        double minutes = 0, seconds = 0;
        c3d_param_double(times, 2 * (size_t)i, &minutes);
        c3d_param_double(times, 2 * (size_t)i + 1, &seconds);
        c3d_event ev = {0};
        ev.source = C3D_EVENT_PARAMETER;
        ev.time = 60.0 * minutes + seconds;
        if (!isfinite(ev.time) && bad++ == 0) first_bad = i;
        ev.frame = frame_at(ev.time, f->info.point_rate, 1);
        ev.status = 1;
        int32_t icon = 0;
        if (icons && c3d_param_int(icons, i, &icon) == C3D_OK) ev.icon_id = icon;
        const char *text[4] = {
            c3d__param_string_or_empty(labels, i), c3d__param_string_or_empty(contexts, i),
            c3d__param_string_or_empty(descriptions, i), c3d__param_string_or_empty(subjects, i)};
        c3d_status st = push_event(f, &ev, text);
        if (st != C3D_OK) return st;
    }
    note_nonfinite(f, bad, first_bad, "EVENT:TIMES", times->offset);
    return C3D_OK;
}

void c3d__free_events(c3d_file *f)
{
    c3d_event_item *ev = f->events.items;
    for (size_t i = 0; i < f->events.count; i++)
        for (int k = 0; k < 4; k++) c3d__free(&f->al, ev[i].owned[k]);
    c3d__vec_free(&f->al, &f->events);
}

c3d_status c3d__collect_events(c3d_file *f)
{
    c3d_status st = header_events(f);
    if (st == C3D_OK) st = group_events(f);
    f->info.events = (uint32_t)f->events.count;
    return st;
}

size_t c3d_event_count(const c3d_file *f)
{
    return f ? f->events.count : 0;
}

c3d_status c3d_event_at(const c3d_file *f, size_t i, c3d_event *out)
{
    if (!f || !out) return C3D_ERR_INVALID_ARG;
    if (i >= f->events.count) return C3D_ERR_RANGE;
    *out = ((const c3d_event_item *)f->events.items)[i].ev;
    return C3D_OK;
}
