/* c3dtool filter: zero-lag low-pass Butterworth of points and channels
 * (c3d_filter_points, c3d_filter_analog). */
#include "cli.h"

#include <string.h>

static const char filter_help[] =
    "Usage: c3dtool filter IN OUT --lowpass HZ [--order N]\n"
    "                     [--points L1,L2,...|all] [--analog C1,C2,...|all]\n"
    "                     [--break-links] [--no-wait]\n"
    "\n"
    "Write IN to OUT with points and analog channels low-pass filtered by a\n"
    "zero-lag Butterworth filter: a design of order N (default 2) run\n"
    "forward then backward, so the result has order 2N, no phase lag, and\n"
    "its -3 dB point below HZ (HZ is each pass's cut-off; docs/processing.md\n"
    "gives the effective one).  Each run of valid frames of a point is\n"
    "filtered on its own (never across a gap), padded at both ends by an odd\n"
    "reflection of 3 (N + 1) samples; filtered frames get residual 0.\n"
    "Analog channels are filtered at the analog rate as physical values and\n"
    "written back as raw samples through their OFFSET, SCALE and GEN_SCALE\n"
    "(in integer storage rounded to the nearest count).  HZ must be below\n"
    "Nyquist (half the rate) of what is filtered.\n"
    "\n"
    "  --lowpass HZ      required: the cut-off of each pass\n"
    "  --order N         1 to 8 (default 2)\n"
    "  --points L,...    these points (labels or 1-based indices), or all;\n"
    "                    default: all points when --analog is not given\n"
    "  --analog C,...    these channels, or all; default: none\n"
    "  --break-links     replace OUT even when it has other hard links\n"
    "  --no-wait         an edit in place (OUT is IN) waits for another\n"
    "                    editor's lock; fail at once instead\n";

static const cli_option filter_options[] = {
    {"--lowpass", 1}, {"--order", 1}, {"--points", 1}, {"--analog", 1}, CLI_EDIT_OPTIONS};

static int select_list(const c3d_file *file, const char *in, const char *list, uint32_t total,
                       const char *kind, long (*lookup)(const c3d_file *, const char *),
                       const char *param, cli_selection *sel)
{
    return cli_select(file, in, list && strcmp(list, "all") != 0 ? list : NULL, total, kind, lookup,
                      param, sel);
}

static int run_filter(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    const char *lowpass = cli_value(args, "--lowpass"), *order = cli_value(args, "--order");
    const char *points = cli_value(args, "--points"), *analog = cli_value(args, "--analog");
    c3d_filter_options o = {sizeof(c3d_filter_options), 0.0, 2};
    cli_selection ps = {0}, cs = {0};
    c3d_file *file;
    c3d_info info;
    cli_edit_lock lock;
    c3d_error err;
    c3d_status st = C3D_OK;
    double hz;
    int integer, rc;

    (void)out;
    if (lowpass == NULL) return cli_usage_error("filter needs --lowpass HZ");
    if (cli_parse_number(lowpass, strlen(lowpass), &hz, &integer) != 0 || !(hz > 0))
        return cli_usage_error("--lowpass wants a frequency in Hz above 0, not '%s'", lowpass);
    if (order) {
        double n;
        if (cli_parse_number(order, strlen(order), &n, &integer) != 0 || !integer || n < 1 || n > 8)
            return cli_usage_error("--order wants 1 to 8, not '%s'", order);
        o.order = (int)n;
    }
    o.cutoff = hz;
    if (points == NULL && analog == NULL) points = "all";
    if (cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (cli_open_info(&args->reading, in, 0, &file, &info) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    rc = CLI_OK;
    if (points)
        rc = select_list(file, in, points, info.points, "point", c3d_point_index, "POINT:LABELS",
                         &ps);
    if (rc == CLI_OK && analog)
        rc = select_list(file, in, analog, info.analog_channels, "channel", c3d_analog_index,
                         "ANALOG:LABELS", &cs);
    memset(&err, 0, sizeof err);
    if (rc == CLI_OK && points && ps.count > 0)
        st = c3d_filter_points(file, ps.index, ps.count, &o, &err);
    if (rc == CLI_OK && st == C3D_OK && analog && cs.count > 0)
        st = c3d_filter_analog(file, cs.index, cs.count, &o, &err);
    if (rc == CLI_OK && st != C3D_OK) rc = cli_status_error(in, 0, "cannot filter: ", st, &err);
    if (rc == CLI_OK) rc = cli_save_for(args, file, path, NULL);
    cli_selection_free(&ps);
    cli_selection_free(&cs);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_filter = {"filter",
                                "zero-lag low-pass Butterworth of points and analog",
                                filter_help,
                                filter_options,
                                sizeof filter_options / sizeof filter_options[0],
                                2,
                                2,
                                run_filter};
