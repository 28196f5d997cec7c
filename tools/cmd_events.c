/* c3dtool events: header events and EVENT group events as CSV; with
 * --add / --remove, an edited copy of the file. */
#include "cli.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

static const char events_help[] =
    "Usage: c3dtool events FILE... [--jobs N] [--quiet]\n"
    "       c3dtool events FILE [--add LABEL@TIME[:CONTEXT]]...\n"
    "                           [--remove LABEL]... -o OUT\n"
    "                           [--break-links] [--no-wait]\n"
    "       c3dtool events detect IN [OUT] [--from forces|markers]\n"
    "                           [--threshold NEWTONS] [--replace]\n"
    "\n"
    "Without --add or --remove, write the events as CSV on stdout:\n"
    "  source,label,context,time,frame,description\n"
    "source is 'header' (header block events) or 'event' (EVENT group);\n"
    "time is in seconds, capture time (EVENT:TIMES as stored; a header\n"
    "event's time plus (first_frame - 1) / point_rate), the time base of\n"
    "every output; --time trial: seconds from the first frame.  frame is in\n"
    "the file's own numbering.\n"
    "With several files one table of them all, in the files' order, with a\n"
    "first column more:\n"
    "  file,source,label,context,time,frame,description\n"
    "  --jobs N  with several files, read N at a time\n"
    "  --quiet   no progress bar (one is shown on stderr over several files\n"
    "            when stderr is a terminal)\n"
    "The exit status is 1 if any file could not be read.\n"
    "\n"
    "With them, write FILE with its events edited to OUT (OUT may be FILE;\n"
    "the save is atomic) and print nothing:\n"
    "  --remove LABEL             remove every event (header or EVENT group)\n"
    "                             whose label is LABEL, matched without\n"
    "                             regard to case; a label no event has is an\n"
    "                             error.  All removals come first.\n"
    "  --add LABEL@TIME[:CONTEXT] then add an EVENT group event at TIME\n"
    "                             seconds (>= 0, from the start of the\n"
    "                             capture), with CONTEXT (e.g. Left, Right,\n"
    "                             General; empty if not given).  LABEL ends\n"
    "                             at the last '@'.\n"
    "  -o OUT                     the file to write (required).\n"
    "  --break-links              replace OUT even when it has other hard\n"
    "                             links (they keep the old contents);\n"
    "                             without it that is an error.\n"
    "  --no-wait                  an edit in place (OUT is FILE) holds a\n"
    "                             lock on the file and waits for another\n"
    "                             one's; fail at once instead.\n"
    "Editing takes one FILE.\n"
    "\n"
    "events detect finds foot strikes and foot offs in IN's data: --from\n"
    "forces (default when IN has force plates) where a plate's normal force\n"
    "crosses --threshold (default 20 N) for at least 0.05 s, the foot being\n"
    "the one whose heel marker is nearest the centre of pressure; --from\n"
    "markers (Zeni et al. 2008) at the heel's forward-most and the toe's\n"
    "backward-most positions relative to the sacrum along the walking\n"
    "direction (markers LHEE/RHEE, LTOE/RTOE, SACR or LPSI+RPSI, prefixes\n"
    "and case ignored).  Labels 'Foot Strike' / 'Foot Off', contexts\n"
    "'Left' / 'Right' ('General' when the foot is unknown).  Without OUT\n"
    "they are printed as the CSV above; with OUT they are added to IN's\n"
    "events as EVENT group events and written to OUT (--replace: the Foot\n"
    "Strike / Foot Off events IN has are removed first).\n";

static const cli_option events_options[] = {{"--add", 1},       {"--remove", 1},  {"-o", 1},
                                            {"--jobs", 1},      {"--quiet", 0},   {"--from", 1},
                                            {"--threshold", 1}, {"--replace", 0}, CLI_EDIT_OPTIONS};

/* "LABEL@TIME[:CONTEXT]" split in place into a copy; 0 on success. */
typedef struct event_spec {
    char *text; /* owns the strings below */
    const char *label;
    const char *context;
    double time;
} event_spec;

static int parse_event_spec(const char *arg, event_spec *out)
{
    size_t len = strlen(arg);
    char *at, *colon;
    int integer;

    out->text = malloc(len + 1u);
    if (out->text == NULL) return -1;
    memcpy(out->text, arg, len + 1u);
    at = strrchr(out->text, '@');
    if (at == NULL || at == out->text) return -1;
    *at = '\0';
    colon = strchr(at + 1, ':');
    if (colon != NULL) *colon = '\0';
    if (cli_parse_number(at + 1, strlen(at + 1), &out->time, &integer) != 0 || !(out->time >= 0.0))
        return -1;
    out->label = out->text;
    out->context = colon ? colon + 1 : "";
    return 0;
}

/* Is the event's label one of the --remove labels? */
static int removed(const cli_parsed *args, const char *label)
{
    size_t k, n = cli_count(args, "--remove");
    for (k = 0; k < n; k++)
        if (cli_strcaseeq(label, cli_value_at(args, "--remove", k))) return 1;
    return 0;
}

/* The label of event i (one at a time). */

static const char *event_label_at(const void *file, size_t i)
{
    c3d_event e;
    return c3d_event_at(file, i, &e) == C3D_OK ? e.label : NULL;
}

/* "no event 'NAME'; did you mean Foot Strike?" */
static int no_event(const c3d_file *file, const char *path, const char *label)
{
    char hint[CLI_HINT_MAX];
    cli_suggest(label, c3d_event_count(file), event_label_at, file, hint, sizeof hint);
    return cli_error(path, "no event '%s'%s", label, hint);
}

static int edit_events(const cli_parsed *args)
{
    const char *path = args->positional[0], *target = cli_value(args, "-o");
    size_t nadd = cli_count(args, "--add"), nremove = cli_count(args, "--remove");
    size_t i, k, n;
    event_spec *specs;
    c3d_file *file = NULL;
    c3d_status st;
    cli_edit_lock lock = {-1};
    int rc = CLI_OK;

    if (target == NULL || target[0] == '\0')
        return cli_usage_error("events --add/--remove need -o OUT");
    specs = calloc(nadd + 1u, sizeof *specs);
    if (specs == NULL) return cli_file_error(path, 0, "out of memory");
    for (k = 0; k < nadd && rc == CLI_OK; k++) {
        const char *a = cli_value_at(args, "--add", k);
        if (parse_event_spec(a, &specs[k]) != 0)
            rc = cli_usage_error("--add wants LABEL@TIME[:CONTEXT] with TIME "
                                 ">= 0 seconds, not '%s'",
                                 a);
    }
    for (k = 0; k < nremove && rc == CLI_OK; k++)
        if (cli_value_at(args, "--remove", k)[0] == '\0')
            rc = cli_usage_error("--remove wants a label");
    if (rc == CLI_OK) rc = cli_lock_edit(&lock, args, path, target);
    if (rc == CLI_OK) rc = cli_open(&args->reading, path, 0, &file);
    /* Every --remove label must name an event of the file as read. */
    n = file ? c3d_event_count(file) : 0;
    for (k = 0; k < nremove && rc == CLI_OK; k++) {
        const char *label = cli_value_at(args, "--remove", k);
        int found = 0;
        for (i = 0; i < n && !found; i++) {
            c3d_event e;
            found = c3d_event_at(file, i, &e) == C3D_OK && cli_strcaseeq(e.label, label);
        }
        if (!found) rc = no_event(file, path, label);
    }
    /* From the end, so that the indices still to visit do not move. */
    for (i = n; i-- > 0 && rc == CLI_OK;) {
        c3d_event e;
        st = c3d_event_at(file, i, &e);
        if (st == C3D_OK && removed(args, e.label)) st = c3d_remove_event(file, i);
        if (st != C3D_OK)
            rc = cli_edit_error(path, cli_param_offset(file, "EVENT:USED"), st, "remove an event");
    }
    for (k = 0; k < nadd && rc == CLI_OK; k++) {
        c3d_event e;
        memset(&e, 0, sizeof e);
        e.source = C3D_EVENT_PARAMETER;
        e.label = specs[k].label;
        e.context = specs[k].context;
        e.description = "";
        e.subject = "";
        e.time = specs[k].time;
        e.status = 1;
        st = c3d_add_event(file, &e, NULL);
        if (st != C3D_OK) {
            char what[300];
            snprintf(what, sizeof what, "add event '%s'", specs[k].label);
            rc = cli_edit_error(path, cli_param_offset(file, "EVENT:USED"), st, what);
        }
    }
    if (rc == CLI_OK) rc = cli_save_for(args, file, target, NULL);
    c3d_close(file);
    cli_unlock_edit(&lock);
    for (k = 0; k < nadd; k++) free(specs[k].text);
    free(specs);
    return rc;
}

/* One file's events as CSV rows; with several files each row starts with
 * the file's path. */
static int events_file(const char *path, FILE *out, void *vctx)
{
    const cli_batch *b = vctx;
    c3d_file *file;
    size_t i, n;

    if (cli_open(b->reading, path, C3D_OPEN_PARAMS_ONLY, &file) != CLI_OK) return CLI_FAIL;
    if (!b->several) /* (several files: one header above them all) */
        fputs("source,label,context,time,frame,description\n", out);
    n = c3d_event_count(file);
    for (i = 0; i < n; i++) {
        c3d_event e;
        c3d_status st = c3d_event_at(file, i, &e);
        if (st != C3D_OK) {
            int rc = cli_file_error(path, 0, "event %zu: %s", i + 1u, c3d_strerror(st));
            c3d_close(file);
            return rc;
        }
        if (b->several) {
            csv_field(out, path, NULL);
            fputc(',', out);
        }
        fputs(e.source == C3D_EVENT_HEADER ? "header," : "event,", out);
        csv_field(out, e.label, NULL);
        fputc(',', out);
        csv_field(out, e.context, NULL);
        fputc(',', out);
        csv_number(out, c3d_event_time(file, &e, cli_time_base(b->reading)));
        fprintf(out, ",%" PRId64 ",", e.frame);
        csv_field(out, e.description, NULL);
        fputc('\n', out);
    }
    c3d_close(file);
    return CLI_OK;
}

static int run_events(const cli_parsed *args, FILE *out)
{
    int several = args->npositional > 1;
    unsigned jobs;

    if (strcmp(args->positional[0], "detect") == 0) return cli_events_detect(args, out);
    if (cli_value(args, "--from") || cli_value(args, "--threshold") || cli_value(args, "--replace"))
        return cli_usage_error("--from, --threshold and --replace are options of events detect");
    if (cli_count(args, "--add") || cli_count(args, "--remove")) {
        if (several)
            return cli_usage_error("events --add/--remove edits one FILE, not %zu",
                                   args->npositional);
        return edit_events(args);
    }
    if (cli_value(args, "-o") != NULL) return cli_usage_error("events -o needs --add or --remove");
    if (cli_jobs_option(cli_value(args, "--jobs"), &jobs) != CLI_OK)
        return CLI_USAGE; /* before the table's first line */
    if (several) fputs("file,source,label,context,time,frame,description\n", out);
    return cli_each_file(args, events_file, out, "events", 0);
}

const cli_command cmd_events = {"events",
                                "events as CSV; --add/--remove -o OUT edits them",
                                events_help,
                                events_options,
                                sizeof events_options / sizeof events_options[0],
                                1,
                                CLI_UNLIMITED,
                                run_events};
