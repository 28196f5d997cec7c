/* c3dtool analog: analog samples as CSV. */
#include "cli.h"

#include <inttypes.h>
#include <math.h>
#include <string.h>

static const char analog_help[] =
    "Usage: c3dtool analog FILE [--raw|--physical] [--layout wide|long]\n"
    "                           [--channels C1,C2,...]\n"
    "\n"
    "Write the analog samples as CSV on stdout, in physical units\n"
    "((raw - ANALOG:OFFSET) * ANALOG:SCALE * ANALOG:GEN_SCALE) unless --raw.\n"
    "  wide (default): sample,time,<label>,...\n"
    "  long:           sample,channel,label,value\n"
    "sample counts from 0, channel from 1; time = (first_frame - 1) /\n"
    "point_rate + sample / analog_rate in seconds, the base of EVENT:TIMES\n"
    "(--time trial: sample / analog_rate).\n"
    "\n"
    "  --raw                 the samples as stored, without scaling\n"
    "                        (c3d_analog_raw).\n"
    "  --physical            physical values (c3d_analog_physical): the\n"
    "                        default, spelled out.\n"
    "  --channels C1,C2,...  only these channels, in this order, each a label\n"
    "                        (case-insensitive) or a 1-based index.\n";

static const cli_option analog_options[] = {
    {"--raw", 0}, {"--layout", 1}, {"--channels", 1}, {"--physical", 0}};

typedef struct analog_view {
    const double *physical; /* exactly one of these is used */
    const float *raw;
    uint32_t nchannels;
} analog_view;

static double sample_value(const analog_view *v, uint64_t sample, uint32_t ch)
{
    uint64_t at = sample * v->nchannels + ch;
    return v->raw ? (double)v->raw[at] : v->physical[at];
}

static void write_wide(FILE *out, const c3d_file *file, const analog_view *v,
                       const cli_selection *sel, uint64_t samples, double rate, double origin)
{
    uint64_t s;
    size_t k;
    fputs("sample,time", out);
    for (k = 0; k < sel->count; k++) {
        fputc(',', out);
        csv_field(out, c3d_analog_label(file, sel->index[k]), NULL);
    }
    fputc('\n', out);
    for (s = 0; s < samples; s++) {
        fprintf(out, "%" PRIu64 ",", s);
        csv_number(out, cli_row_time(origin, s, rate));
        for (k = 0; k < sel->count; k++) {
            fputc(',', out);
            csv_number(out, sample_value(v, s, sel->index[k]));
        }
        fputc('\n', out);
    }
}

static void write_long(FILE *out, const c3d_file *file, const analog_view *v,
                       const cli_selection *sel, uint64_t samples)
{
    uint64_t s;
    size_t k;
    fputs("sample,channel,label,value\n", out);
    for (s = 0; s < samples; s++) {
        for (k = 0; k < sel->count; k++) {
            fprintf(out, "%" PRIu64 ",%" PRIu32 ",", s, sel->index[k] + 1u);
            csv_field(out, c3d_analog_label(file, sel->index[k]), NULL);
            fputc(',', out);
            csv_number(out, sample_value(v, s, sel->index[k]));
            fputc('\n', out);
        }
    }
}

static int run_analog(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *layout = cli_value(args, "--layout");
    const char *list = cli_value(args, "--channels");
    int wide, rc;
    uint64_t samples;
    c3d_file *file;
    c3d_info info;
    cli_selection sel;
    analog_view view;

    if (cli_layout(layout, &wide) != CLI_OK) return CLI_USAGE;
    if (cli_value(args, "--raw") && cli_value(args, "--physical"))
        return cli_usage_error("--raw and --physical exclude each other");
    if (cli_open_info(&args->reading, path, 0, &file, &info) != CLI_OK) return CLI_FAIL;
    samples = c3d_analog_samples(file);
    view.nchannels = info.analog_channels;
    view.raw = NULL;
    view.physical = NULL;
    if (cli_value(args, "--raw"))
        view.raw = c3d_analog_raw(file);
    else
        view.physical = c3d_analog_physical(file);
    if (samples > 0 && info.analog_channels > 0 && view.raw == NULL && view.physical == NULL) {
        c3d_close(file);
        return cli_file_error(path, 0, "no analog data");
    }
    if (info.analog_channels == 0) samples = 0;
    rc = cli_select(file, path, list, info.analog_channels, "channel", c3d_analog_index,
                    "ANALOG:LABELS", &sel);
    if (rc == 0 && sel.count == 0)
        rc = cli_error(path, "no analog channel to write: the file has none "
                             "(ANALOG:USED is 0)");
    else if (rc == 0 && samples == 0)
        rc = cli_error(path, "no analog sample to write: the file holds %s",
                       info.frames == 0 ? "no frame" : "no sample per frame");
    if (rc != 0) {
        cli_selection_free(&sel);
        c3d_close(file);
        return rc;
    }
    if (wide)
        write_wide(out, file, &view, &sel, samples, info.analog_rate,
                   cli_time_origin(&args->reading, file));
    else
        write_long(out, file, &view, &sel, samples);
    cli_selection_free(&sel);
    c3d_close(file);
    return CLI_OK;
}

const cli_command cmd_analog = {"analog",
                                "analog samples as CSV (physical units or --raw)",
                                analog_help,
                                analog_options,
                                sizeof analog_options / sizeof analog_options[0],
                                1,
                                1,
                                run_analog};
