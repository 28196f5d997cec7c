/* Event edits: add, change and remove events in the header's table or the
 * EVENT group (the parameters are the master copy; events.c reads them). */
#include "c3d_internal.h"

#include <float.h>
#include <math.h>
#include <string.h>

static size_t header_event_count(const c3d_file *f)
{
    int n = f->header.event_count;
    return n > 0 && n <= C3D_HEADER_EVENTS ? (size_t)n : 0;
}

static c3d_status check_event(const c3d_event *ev)
{
    if (!ev || !isfinite(ev->time)) return C3D_ERR_INVALID_ARG;
    /* Times are stored as 32-bit floats (header seconds; EVENT minutes and
     * seconds): a time beyond FLT_MAX would be stored as infinity. */
    if (fabs(ev->time) > FLT_MAX) return C3D_ERR_RANGE;
    if (ev->source != C3D_EVENT_HEADER && ev->source != C3D_EVENT_PARAMETER)
        return C3D_ERR_INVALID_ARG;
    const char *texts[4] = {ev->label, ev->context, ev->description, ev->subject};
    for (int k = 0; k < 4; k++)
        if (texts[k] && strlen(texts[k]) > 255) return C3D_ERR_RANGE;
    if (ev->source == C3D_EVENT_HEADER && ev->label && strlen(ev->label) > 4) return C3D_ERR_RANGE;
    return C3D_OK;
}

/* Header table slot i <- ev (spec 8.1: 4 characters, space padded). */
static void put_header_event(c3d_file *f, size_t i, const c3d_event *ev)
{
    c3d_header *h = &f->header;
    const char *label = ev->label ? ev->label : "";
    memset(h->event_labels[i], ' ', 4);
    memcpy(h->event_labels[i], label, strlen(label));
    h->event_labels[i][4] = '\0';
    h->event_times[i] = (float)ev->time;
    h->event_status[i] = (uint8_t)ev->status; /* display flag as given (1 = shown) */
}

static c3d_status edit_header_event(c3d_file *f, size_t index, const c3d_event *ev, bool insert)
{
    c3d_header *h = &f->header;
    size_t n = header_event_count(f);
    if (insert) {
        if (n >= C3D_HEADER_EVENTS) return C3D_ERR_TOO_LARGE;
        index = n++;
    }
    if (ev) {
        put_header_event(f, index, ev);
    } else { /* remove: later entries move up */
        for (size_t i = index; i + 1 < n; i++) {
            memcpy(h->event_labels[i], h->event_labels[i + 1], 5);
            h->event_times[i] = h->event_times[i + 1];
            h->event_status[i] = h->event_status[i + 1];
        }
        n--;
        memset(h->event_labels[n], ' ', 4);
        h->event_times[n] = 0.0f;
        h->event_status[n] = 0;
    }
    h->event_count = (int16_t)n;
    h->event_label_key = C3D_LABEL_KEY;
    f->edited_header = true;
    return C3D_OK;
}

/* The EVENT group as parallel lists, read from the parameters. */
typedef struct event_table {
    size_t n;
    char **labels, **contexts, **descriptions, **subjects;
    double *times; /* 2 per event: minutes, seconds */
    double *icons, *flags;
} event_table;

static void table_free(c3d_file *f, event_table *t)
{
    c3d__free(&f->al, t->labels);
    c3d__free(&f->al, t->contexts);
    c3d__free(&f->al, t->descriptions);
    c3d__free(&f->al, t->subjects);
    c3d__free(&f->al, t->times);
    c3d__free(&f->al, t->icons);
    c3d__free(&f->al, t->flags);
}

static void fill_strings(char **out, const c3d_param *p, size_t n)
{
    for (size_t i = 0; i < n; i++) out[i] = (char *)(uintptr_t)c3d__param_string_or_empty(p, i);
}

static void fill_numbers(double *out, const c3d_param *p, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!p || c3d_param_double(p, i, &out[i]) != C3D_OK) out[i] = 0;
}

/* Reads n = EVENT:USED events; room for one more. */
static c3d_status table_read(c3d_file *f, event_table *t)
{
    uint32_t used = 0;
    const c3d_param *u = c3d__param(f, "EVENT", "USED");
    if (u) c3d_param_uint(u, 0, &used);
    const c3d_param *times = c3d__param(f, "EVENT", "TIMES");
    if (!times || times->type == C3D_TYPE_CHAR || times->elements < 2 * (size_t)used) used = 0;
    t->n = used;
    size_t cap = (size_t)used + 1;
    t->labels = c3d__calloc(&f->al, cap, sizeof(char *));
    t->contexts = c3d__calloc(&f->al, cap, sizeof(char *));
    t->descriptions = c3d__calloc(&f->al, cap, sizeof(char *));
    t->subjects = c3d__calloc(&f->al, cap, sizeof(char *));
    t->times = c3d__calloc(&f->al, 2 * cap, sizeof(double));
    t->icons = c3d__calloc(&f->al, cap, sizeof(double));
    t->flags = c3d__calloc(&f->al, cap, sizeof(double));
    if (!t->labels || !t->contexts || !t->descriptions || !t->subjects || !t->times || !t->icons ||
        !t->flags)
        return C3D_ERR_NOMEM;
    fill_strings(t->labels, c3d__param(f, "EVENT", "LABELS"), used);
    fill_strings(t->contexts, c3d__param(f, "EVENT", "CONTEXTS"), used);
    fill_strings(t->descriptions, c3d__param(f, "EVENT", "DESCRIPTIONS"), used);
    fill_strings(t->subjects, c3d__param(f, "EVENT", "SUBJECTS"), used);
    fill_numbers(t->times, times, 2 * (size_t)used);
    const c3d_param *icons = c3d__param(f, "EVENT", "ICON_IDS");
    fill_numbers(t->icons, icons ? icons : c3d__param(f, "EVENT", "ICONS_IDS"), used);
    fill_numbers(t->flags, c3d__param(f, "EVENT", "GENERIC_FLAGS"), used);
    return C3D_OK;
}

static void table_set(event_table *t, size_t i, const c3d_event *ev)
{
    t->labels[i] = (char *)(uintptr_t)(ev->label ? ev->label : "");
    t->contexts[i] = (char *)(uintptr_t)(ev->context ? ev->context : "");
    t->descriptions[i] = (char *)(uintptr_t)(ev->description ? ev->description : "");
    t->subjects[i] = (char *)(uintptr_t)(ev->subject ? ev->subject : "");
    double minutes = floor(ev->time / 60.0);
    if (minutes < 0) minutes = 0;
    t->times[2 * i] = minutes; /* spec 8.2: minutes, then seconds */
    t->times[2 * i + 1] = ev->time - 60.0 * minutes;
    t->icons[i] = ev->icon_id;
}

static void table_remove(event_table *t, size_t i)
{
    size_t tail = t->n - i - 1;
    memmove(t->labels + i, t->labels + i + 1, tail * sizeof(char *));
    memmove(t->contexts + i, t->contexts + i + 1, tail * sizeof(char *));
    memmove(t->descriptions + i, t->descriptions + i + 1, tail * sizeof(char *));
    memmove(t->subjects + i, t->subjects + i + 1, tail * sizeof(char *));
    memmove(t->times + 2 * i, t->times + 2 * i + 2, 2 * tail * sizeof(double));
    memmove(t->icons + i, t->icons + i + 1, tail * sizeof(double));
    memmove(t->flags + i, t->flags + i + 1, tail * sizeof(double));
    t->n--;
}

static c3d_status table_write(c3d_file *f, const event_table *t)
{
    size_t n = t->n;
    c3d_status st = c3d__put_int16(f, "EVENT", "USED", (int32_t)n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "EVENT", "LABELS", t->labels, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "EVENT", "CONTEXTS", t->contexts, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "EVENT", "DESCRIPTIONS", t->descriptions, n);
    if (st == C3D_OK) st = c3d__put_string_list(f, "EVENT", "SUBJECTS", t->subjects, n);
    if (st == C3D_OK) {
        float *tv = c3d__malloc(&f->al, 2 * (n ? n : 1) * sizeof(float));
        if (!tv) return C3D_ERR_NOMEM;
        for (size_t i = 0; i < 2 * n; i++) tv[i] = (float)t->times[i];
        int dims[2] = {2, (int)n};
        st = c3d__put_param(f, "EVENT", "TIMES", C3D_TYPE_FLOAT, 2, dims, tv, NULL);
        c3d__free(&f->al, tv);
    }
    const char *icon_name =
        c3d__param(f, "EVENT", "ICON_IDS") || !c3d__param(f, "EVENT", "ICONS_IDS") ? "ICON_IDS"
                                                                                   : "ICONS_IDS";
    if (st == C3D_OK) st = c3d__put_number_list(f, "EVENT", icon_name, C3D_TYPE_INT16, t->icons, n);
    if (st == C3D_OK && c3d__param(f, "EVENT", "GENERIC_FLAGS"))
        st = c3d__put_number_list(f, "EVENT", "GENERIC_FLAGS", C3D_TYPE_INT16, t->flags, n);
    return st;
}

/* op: insert (index ignored), replace (ev set) or remove (ev NULL). */
static c3d_status edit_group_event(c3d_file *f, size_t index, const c3d_event *ev, bool insert)
{
    event_table t = {0};
    c3d_status st = table_read(f, &t);
    if (st == C3D_OK && t.n >= 255 && insert) st = C3D_ERR_TOO_LARGE;
    if (st == C3D_OK && !insert && index >= t.n) st = C3D_ERR_RANGE;
    if (st == C3D_OK) {
        if (insert)
            table_set(&t, t.n++, ev);
        else if (ev)
            table_set(&t, index, ev);
        else
            table_remove(&t, index);
        st = table_write(f, &t);
    }
    table_free(f, &t);
    return st;
}

/* The event lists live in several parameters (and the header): an edit that
 * fails part way gives all of them back as they were (c3d__param_undo_*). */
static c3d_status edit_add_event(c3d_file *f, const c3d_event *ev, size_t *index)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    c3d_status st = check_event(ev);
    if (st != C3D_OK) return st;
    size_t nh = header_event_count(f);
    c3d_param_undo u;
    if ((st = c3d__param_undo_take(f, &u)) != C3D_OK) return st;
    if (ev->source == C3D_EVENT_HEADER) {
        st = c3d__param_undo_finish(f, &u, edit_header_event(f, 0, ev, true));
        if (st == C3D_OK && index) *index = nh;
        return st;
    }
    st = c3d__param_undo_finish(f, &u, edit_group_event(f, 0, ev, true));
    if (st == C3D_OK && index) *index = f->events.count - 1;
    return st;
}

static c3d_status edit_set_event(c3d_file *f, size_t index, const c3d_event *ev)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    c3d_status st = check_event(ev);
    if (st != C3D_OK) return st;
    if (index >= f->events.count) return C3D_ERR_RANGE;
    size_t nh = header_event_count(f);
    bool in_header = index < nh;
    if (in_header != (ev->source == C3D_EVENT_HEADER)) return C3D_ERR_INVALID_ARG;
    c3d_param_undo u;
    if ((st = c3d__param_undo_take(f, &u)) != C3D_OK) return st;
    if (in_header) return c3d__param_undo_finish(f, &u, edit_header_event(f, index, ev, false));
    return c3d__param_undo_finish(f, &u, edit_group_event(f, index - nh, ev, false));
}

static c3d_status edit_remove_event(c3d_file *f, size_t index)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    if (index >= f->events.count) return C3D_ERR_RANGE;
    size_t nh = header_event_count(f);
    c3d_param_undo u;
    c3d_status st = c3d__param_undo_take(f, &u);
    if (st != C3D_OK) return st;
    if (index < nh) return c3d__param_undo_finish(f, &u, edit_header_event(f, index, NULL, false));
    return c3d__param_undo_finish(f, &u, edit_group_event(f, index - nh, NULL, false));
}

/* ---- the public edits: each outcome kept for c3d_last_error ---------------- */

c3d_status c3d_add_event(c3d_file *file, const c3d_event *event, size_t *index)
{
    return c3d__edited(file, edit_add_event(file, event, index), "c3d_add_event", NULL);
}

c3d_status c3d_set_event(c3d_file *file, size_t index, const c3d_event *event)
{
    return c3d__edited(file, edit_set_event(file, index, event), "c3d_set_event", NULL);
}

c3d_status c3d_remove_event(c3d_file *file, size_t index)
{
    return c3d__edited(file, edit_remove_event(file, index), "c3d_remove_event", NULL);
}
