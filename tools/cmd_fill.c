/* c3dtool fill: the gaps of markers filled (c3d_fill_gaps). */
#include "cli.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

static const char fill_help[] =
    "Usage: c3dtool fill IN OUT [--points L1,L2,...] [--max-gap FRAMES]\n"
    "                   [--method spline|pattern|rigid] [--donor D]\n"
    "                   [--segment M1,M2,M3,...] [--break-links] [--no-wait]\n"
    "\n"
    "Write IN to OUT with the gaps of the points filled: a gap is a run of\n"
    "invalid frames with valid frames on both sides (runs at the start or\n"
    "end of the trial are left).  Filled frames get residual 0 and camera\n"
    "mask 0 (computed points); valid frames are not changed; gaps longer\n"
    "than --max-gap or without a source stay invalid.  On stderr, one line\n"
    "per point with gaps:\n"
    "  fill: LABEL: F of G gaps filled, N frames, longest gap left L frames\n"
    "\n"
    "  --points L1,...  the points (labels or 1-based indices; default: every\n"
    "                   marker, i.e. not the model outputs)\n"
    "  --max-gap N      longest gap filled, in frames (default 10)\n"
    "  --method M       spline (default): a cubic spline through up to 10\n"
    "                   valid frames on each side; pattern: the motion of\n"
    "                   the --donor marker, the offset to it interpolated\n"
    "                   across the gap; rigid: the rigid motion of at least\n"
    "                   three --segment markers visible in the frame, fitted\n"
    "                   on the nearest frames where all are visible\n"
    "  --donor D        pattern: the donor marker\n"
    "  --segment M,...  rigid: other markers of the same segment\n"
    "  --break-links    replace OUT even when it has other hard links\n"
    "  --no-wait        an edit in place (OUT is IN) waits for another\n"
    "                   editor's lock; fail at once instead\n"
    "See docs/processing.md for the methods.\n";

static const cli_option fill_options[] = {{"--points", 1}, {"--max-gap", 1}, {"--method", 1},
                                          {"--donor", 1},  {"--segment", 1}, CLI_EDIT_OPTIONS};

static int parse_method(const char *s, c3d_fill_method *m)
{
    if (s == NULL || strcmp(s, "spline") == 0)
        *m = C3D_FILL_SPLINE;
    else if (strcmp(s, "pattern") == 0)
        *m = C3D_FILL_PATTERN;
    else if (strcmp(s, "rigid") == 0)
        *m = C3D_FILL_RIGID;
    else
        return cli_usage_error("--method wants spline, pattern or rigid, not '%s'", s);
    return CLI_OK;
}

/* The markers of the file (kind marker), the default selection. */
static int markers(const c3d_file *file, uint32_t points, cli_selection *sel)
{
    uint32_t p;
    sel->count = 0;
    sel->index = malloc((points ? points : 1) * sizeof *sel->index);
    if (sel->index == NULL) return cli_usage_error("out of memory");
    for (p = 0; p < points; p++) {
        c3d_kind k;
        if (c3d_point_kind(file, p, &k) != C3D_OK || k == C3D_KIND_MARKER)
            sel->index[sel->count++] = p;
    }
    return CLI_OK;
}

static void report_line(const c3d_file *file, uint32_t p, const c3d_fill_report *r)
{
    if (r->gaps == 0) return;
    fputs("fill: ", stderr);
    text_one_line(stderr, c3d_point_label(file, p));
    fprintf(stderr,
            ": %" PRIu32 " of %" PRIu32 " gaps filled, %" PRIu32
            " frames, longest gap left %" PRIu32 " frames\n",
            r->gaps_filled, r->gaps, r->frames_filled, r->longest_left);
}

static int run_fill(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    const char *gap = cli_value(args, "--max-gap"), *donor = cli_value(args, "--donor");
    const char *segment = cli_value(args, "--segment");
    c3d_fill_options o;
    cli_selection sel = {0}, seg = {0}, don = {0};
    c3d_file *file;
    c3d_info info;
    cli_edit_lock lock;
    uint64_t max_gap = 10;
    int rc;
    size_t i;

    (void)out;
    memset(&o, 0, sizeof o);
    o.size = sizeof o;
    if (parse_method(cli_value(args, "--method"), &o.method) != CLI_OK) return CLI_USAGE;
    if (gap &&
        (cli_parse_u64(gap, strlen(gap), &max_gap) != 0 || max_gap == 0 || max_gap > UINT32_MAX))
        return cli_usage_error("--max-gap wants a number of frames (1 or more), not '%s'", gap);
    if (o.method == C3D_FILL_PATTERN && donor == NULL)
        return cli_usage_error("--method pattern needs --donor D");
    if (o.method == C3D_FILL_RIGID && segment == NULL)
        return cli_usage_error("--method rigid needs --segment M1,M2,M3");
    if (cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (cli_open_info(&args->reading, in, 0, &file, &info) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    o.max_gap = (uint32_t)max_gap;
    rc = cli_value(args, "--points")
             ? cli_select(file, in, cli_value(args, "--points"), info.points, "point",
                          c3d_point_index, "POINT:LABELS", &sel)
             : markers(file, info.points, &sel);
    if (rc == CLI_OK && donor)
        rc = cli_select(file, in, donor, info.points, "point", c3d_point_index, "POINT:LABELS",
                        &don);
    if (rc == CLI_OK && donor && don.count != 1) rc = cli_usage_error("--donor wants one marker");
    if (rc == CLI_OK && segment)
        rc = cli_select(file, in, segment, info.points, "point", c3d_point_index, "POINT:LABELS",
                        &seg);
    if (rc == CLI_OK && segment && seg.count < 3)
        rc = cli_usage_error("--segment wants at least three markers");
    if (rc == CLI_OK && sel.count == 0) rc = cli_error(in, "no point to fill");
    for (i = 0; rc == CLI_OK && i < sel.count; i++) {
        c3d_fill_report r;
        c3d_error err;
        uint32_t others[256];
        size_t n = 0, k;
        c3d_status st;
        memset(&err, 0, sizeof err);
        if (o.method == C3D_FILL_PATTERN && don.index[0] == sel.index[i])
            continue;                              /* the donor itself */
        for (k = 0; k < seg.count && n < 256; k++) /* the segment, less the point */
            if (seg.index[k] != sel.index[i]) others[n++] = seg.index[k];
        o.donor = don.count ? don.index[0] : 0;
        o.segment = others, o.nsegment = n;
        if (o.method == C3D_FILL_RIGID && n < 3)
            continue; /* a segment marker with fewer than three others */
        st = c3d_fill_gaps(file, sel.index[i], &o, &r, &err);
        if (st != C3D_OK)
            rc = cli_status_error(in, 0, "cannot fill: ", st, &err);
        else
            report_line(file, sel.index[i], &r);
    }
    if (rc == CLI_OK) rc = cli_save_for(args, file, path, NULL);
    cli_selection_free(&sel);
    cli_selection_free(&seg);
    cli_selection_free(&don);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_fill = {"fill",
                              "fill marker gaps (spline, pattern or rigid)",
                              fill_help,
                              fill_options,
                              sizeof fill_options / sizeof fill_options[0],
                              2,
                              2,
                              run_fill};
