/* c3dtool convert: write a copy in another (or the same) encoding. */
#include "cli.h"
#include "progress.h"

#include <stdlib.h>
#include <string.h>

static const char convert_help[] =
    "Usage: c3dtool convert IN OUT [--processor intel|dec|mips]\n"
    "                              [--storage int|float] [--scale S]\n"
    "                              [--accept-loss] [--quiet]\n"
    "                              [--break-links] [--no-wait]\n"
    "\n"
    "Write IN to OUT through the library's atomic save.  Without an option\n"
    "the file's own encoding is kept, and an unedited file is copied byte\n"
    "for byte.\n"
    "\n"
    "  --processor P  intel (little-endian, IEEE), dec (little-endian, VAX\n"
    "                 floats) or mips (big-endian, IEEE).\n"
    "  --storage S    int or integer (16-bit integers scaled by POINT:SCALE)\n"
    "                 or float.\n"
    "  --scale S      POINT:SCALE magnitude to use (S > 0); without it an\n"
    "                 integer file keeps its scale while the data fit, else\n"
    "                 max|coordinate|/32000 is used.  In float storage the\n"
    "                 scale only sets the residual unit.\n"
    "  --accept-loss  integer storage of analog samples that are not integer\n"
    "                 counts (pre-scaled floats): accept the loss of the\n"
    "                 safe integer conversion (c3d_make_int_analog) and say\n"
    "                 on stderr each changed channel's largest error.\n"
    "  --quiet        no progress bar (one is shown on stderr while an IN of\n"
    "                 16 MiB or more is read, when stderr is a terminal).\n"
    "  --break-links  replace OUT even when it has other hard links (they\n"
    "                 keep the old contents); without it that is an error.\n"
    "  --no-wait      an edit in place (OUT is IN) holds a lock on the file\n"
    "                 and waits for another one's; fail at once instead.\n"
    "Integer storage re-expresses such analog samples as counts with a new\n"
    "OFFSET/SCALE per channel (no clipping, the least resolution lost); when\n"
    "a physical value would change, convert fails unless --accept-loss.\n"
    "A value the target encoding cannot hold (a coordinate beyond 16 bits,\n"
    "an analog sample that is not an integer) is an error: nothing is\n"
    "written, and OUT is left as it was.\n";

static const cli_option convert_options[] = {{"--processor", 1}, {"--storage", 1},
                                             {"--scale", 1},     {"--accept-loss", 0},
                                             {"--quiet", 0},     CLI_EDIT_OPTIONS};

/* Integer storage: analog samples that are not integer counts go through
 * the library's integer plan first.  *lossy gets the plan (NULL when the
 * analog data needed no change), for the notes printed after the save. */
static int int_analog(c3d_file *file, const char *in, const char *out, int accept,
                      c3d_int_analog **lossy)
{
    c3d_info info;
    c3d_channel_scaling cs;
    c3d_int_analog *plan;
    c3d_error err;
    c3d_status st;
    size_t c, changed = 0, inexact = 0, worst = 0;
    double limit = 0.0;

    *lossy = NULL;
    if (c3d_file_info(file, &info) != C3D_OK || info.analog_channels == 0) return CLI_OK;
    plan = calloc(info.analog_channels, sizeof *plan);
    if (plan == NULL) return cli_file_error(in, 0, "out of memory");
    st = c3d_plan_int_analog(file, plan);
    for (c = 0; st == C3D_OK && c < info.analog_channels; c++) {
        st = c3d_analog_scaling(file, c, &cs);
        if (st == C3D_OK && (cs.offset != plan[c].offset || cs.scale != plan[c].scale)) changed++;
        if (!plan[c].exact) {
            if (inexact++ == 0 || plan[c].max_error > plan[worst].max_error) worst = c;
            if (plan[c].max_error > limit) limit = plan[c].max_error;
        }
    }
    if (st != C3D_OK) {
        free(plan);
        return cli_edit_error(in, 0, st, "plan integer analog");
    }
    if (changed == 0) {
        free(plan);
        return CLI_OK;
    }
    if (inexact && !accept) {
        int rc = cli_file_error(out, 0,
                                "cannot write: analog samples are not integer counts; as "
                                "integers %zu channel(s) would change, by up to %.9g %s (use "
                                "--accept-loss) [ANALOG:LABELS %s]",
                                inexact, plan[worst].max_error, c3d_analog_unit(file, worst),
                                c3d_analog_label(file, worst));
        free(plan);
        return rc;
    }
    memset(&err, 0, sizeof err);
    st = c3d_make_int_analog(file, limit, &err);
    if (st != C3D_OK) {
        int rc = cli_status_error(out, 0, "cannot write: ", st, &err);
        free(plan);
        return rc;
    }
    *lossy = plan;
    return CLI_OK;
}

static void loss_notes(const c3d_file *file, const c3d_int_analog *plan)
{
    c3d_info info;
    size_t c;
    if (plan == NULL || c3d_file_info(file, &info) != C3D_OK) return;
    for (c = 0; c < info.analog_channels; c++) {
        if (plan[c].exact) continue;
        fprintf(stderr, "c3dtool: accept-loss: channel %zu ", c + 1u);
        text_quoted(stderr, c3d_analog_label(file, c));
        fprintf(stderr, ": max error %.9g %s (OFFSET %.9g, SCALE %.9g)\n", plan[c].max_error,
                c3d_analog_unit(file, c), plan[c].offset, plan[c].scale);
    }
}

static int run_convert(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    const char *processor = cli_value(args, "--processor");
    const char *storage = cli_value(args, "--storage");
    const char *scale = cli_value(args, "--scale");
    c3d_save_options options;
    c3d_file *file;
    c3d_info info;
    c3d_int_analog *lossy = NULL;
    cli_edit_lock lock;
    int rc, integer;

    (void)out;
    memset(&options, 0, sizeof options);
    options.size = sizeof options;
    if (processor != NULL) {
        if (strcmp(processor, "intel") == 0)
            options.processor = C3D_PROC_INTEL;
        else if (strcmp(processor, "dec") == 0)
            options.processor = C3D_PROC_DEC;
        else if (strcmp(processor, "mips") == 0)
            options.processor = C3D_PROC_MIPS;
        else
            return cli_usage_error("--processor must be intel, dec or mips, not '%s'", processor);
    }
    if (storage != NULL) {
        if (cli_parse_storage(storage, &options.storage) != CLI_OK) return CLI_USAGE;
    }
    if (scale != NULL &&
        (cli_parse_number(scale, strlen(scale), &options.point_scale, &integer) != 0 ||
         !(options.point_scale > 0.0)))
        return cli_usage_error("--scale wants a positive number, not '%s'", scale);
    if (cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (progress_open(&args->reading, in, 0, "convert", cli_value(args, "--quiet") != NULL,
                      (uint64_t)16 << 20, &file) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    rc = CLI_OK;
    if (c3d_file_info(file, &info) == C3D_OK &&
        (options.storage ? options.storage : info.storage) == C3D_STORAGE_INT)
        rc = int_analog(file, in, path, cli_value(args, "--accept-loss") != NULL, &lossy);
    if (rc == CLI_OK) rc = cli_save_for(args, file, path, &options);
    if (rc == CLI_OK) loss_notes(file, lossy);
    free(lossy);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_convert = {"convert",
                                 "copy to another encoding (processor, storage, scale)",
                                 convert_help,
                                 convert_options,
                                 sizeof convert_options / sizeof convert_options[0],
                                 2,
                                 2,
                                 run_convert};
