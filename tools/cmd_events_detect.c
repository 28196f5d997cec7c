/* c3dtool events detect: foot strikes and foot offs found in the data
 * (c3d_detect_gait_events), printed as the events CSV or stored as EVENT
 * group events. */
#include "cli.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define LABEL_STRIKE "Foot Strike"
#define LABEL_OFF    "Foot Off"

static const char *side_name(int side)
{
    return side == 'L' ? "Left" : side == 'R' ? "Right" : "General";
}

static void describe(const c3d_gait_event *e, char *buf, size_t n)
{
    if (e->plate)
        snprintf(buf, n, "detected from force plate %u", (unsigned)e->plate);
    else
        snprintf(buf, n, "detected from markers");
}

static void print_events(FILE *out, const c3d_gait_event *ev, size_t n)
{
    size_t i;
    fputs("source,label,context,time,frame,description\n", out);
    for (i = 0; i < n; i++) {
        char desc[64];
        describe(&ev[i], desc, sizeof desc);
        fprintf(out, "event,%s,%s,", ev[i].strike ? LABEL_STRIKE : LABEL_OFF,
                side_name(ev[i].side));
        csv_number(out, ev[i].time);
        fprintf(out, ",%.0f,%s\n", floor(ev[i].frame + 0.5), desc);
    }
}

/* Removes the gait events already there (--replace). */
static c3d_status remove_gait_events(c3d_file *file)
{
    size_t i = c3d_event_count(file);
    while (i-- > 0) {
        c3d_event e;
        if (c3d_event_at(file, i, &e) == C3D_OK &&
            (cli_strcaseeq(e.label, LABEL_STRIKE) || cli_strcaseeq(e.label, LABEL_OFF))) {
            c3d_status st = c3d_remove_event(file, i);
            if (st != C3D_OK) return st;
        }
    }
    return C3D_OK;
}

static c3d_status add_events(c3d_file *file, const c3d_gait_event *ev, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        char desc[64];
        c3d_event e;
        c3d_status st;
        memset(&e, 0, sizeof e);
        describe(&ev[i], desc, sizeof desc);
        e.source = C3D_EVENT_PARAMETER;
        e.label = ev[i].strike ? LABEL_STRIKE : LABEL_OFF;
        e.context = side_name(ev[i].side);
        e.description = desc;
        e.subject = "";
        e.time = ev[i].time;
        if ((st = c3d_add_event(file, &e, NULL)) != C3D_OK) return st;
    }
    return C3D_OK;
}

int cli_events_detect(const cli_parsed *args, FILE *out)
{
    const char *from = cli_value(args, "--from"), *thr = cli_value(args, "--threshold");
    const char *in, *path;
    c3d_gait_options o = {sizeof(c3d_gait_options), C3D_GAIT_FORCES, 0.0, 0.0};
    c3d_gait_event *ev = NULL;
    size_t n = 0, got = 0;
    c3d_file *file;
    c3d_error err;
    c3d_status st;
    cli_edit_lock lock = {-1};
    int rc, integer;

    if (args->npositional < 2 || args->npositional > 3)
        return cli_usage_error("events detect IN [OUT] --from forces|markers");
    in = args->positional[1];
    path = args->npositional == 3 ? args->positional[2] : NULL;
    if (cli_count(args, "--add") || cli_count(args, "--remove") || cli_value(args, "-o"))
        return cli_usage_error("events detect takes IN [OUT], not --add, --remove or -o");
    if (cli_value(args, "--replace") && path == NULL)
        return cli_usage_error("events detect --replace needs OUT");
    if (from != NULL && strcmp(from, "markers") == 0)
        o.source = C3D_GAIT_MARKERS;
    else if (from != NULL && strcmp(from, "forces") != 0)
        return cli_usage_error("--from wants forces or markers, not '%s'", from);
    if (thr &&
        (cli_parse_number(thr, strlen(thr), &o.threshold, &integer) != 0 || !(o.threshold > 0)))
        return cli_usage_error("--threshold wants newtons above 0, not '%s'", thr);
    if (path && cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (cli_open(&args->reading, in, 0, &file) != CLI_OK) {
        if (path) cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    if (from == NULL && c3d_plate_count(file) == 0)
        o.source = C3D_GAIT_MARKERS; /* no plates: the markers */
    memset(&err, 0, sizeof err);
    st = c3d_detect_gait_events(file, &o, NULL, 0, &n, &err);
    if (st == C3D_OK && n > 0) {
        if ((ev = malloc(n * sizeof *ev)) == NULL) {
            c3d_close(file);
            return cli_usage_error("out of memory");
        }
        st = c3d_detect_gait_events(file, &o, ev, n, &got, &err);
    }
    if (st != C3D_OK)
        rc = cli_status_error(in, 0, "cannot detect events: ", st, &err);
    else if (n == 0)
        rc = cli_error(in, "no foot strike or foot off found %s",
                       o.source == C3D_GAIT_MARKERS ? "from the markers" : "from the forces");
    else if (path == NULL) {
        print_events(out, ev, n);
        rc = CLI_OK;
    } else {
        st = cli_value(args, "--replace") ? remove_gait_events(file) : C3D_OK;
        if (st == C3D_OK) st = add_events(file, ev, n);
        rc = st == C3D_OK ? cli_save_for(args, file, path, NULL)
                          : cli_edit_error(in, 0, st, "store the events");
    }
    free(ev);
    c3d_close(file);
    if (path) cli_unlock_edit(&lock);
    return rc;
}
