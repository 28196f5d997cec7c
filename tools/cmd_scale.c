/* c3dtool scale: change ANALOG:GEN_SCALE or one channel's SCALE / OFFSET,
 * keeping the physical values (c3d_set_gen_scale, c3d_set_channel_scale,
 * c3d_set_channel_offset with C3D_SCALE_KEEP_PHYSICAL) or the raw samples
 * (C3D_SCALE_RESCALE), and save. */
#include "cli.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

static const char scale_help[] =
    "Usage: c3dtool scale IN OUT --keep-physical|--rescale\n"
    "                     [--gen-scale X] [--channel N [--scale X] [--offset X]]...\n"
    "                     [--break-links] [--no-wait]\n"
    "\n"
    "Change the analog scale factors of IN and write the result to OUT (the\n"
    "library's atomic save, in IN's own encoding).  Exactly one mode:\n"
    "  --keep-physical  every physical value stays the same: a new GEN_SCALE\n"
    "                   is compensated in each channel's SCALE; a new SCALE\n"
    "                   or OFFSET re-expresses the channel's raw samples\n"
    "                   (refused when integer storage cannot hold them\n"
    "                   exactly; nothing is written then).\n"
    "  --rescale        the raw samples stay; physical values change.\n"
    "\n"
    "  --gen-scale X    new ANALOG:GEN_SCALE (X != 0).\n"
    "  --channel N      the channel the following --scale / --offset change:\n"
    "                   a label (case-insensitive) or a 1-based index.  Give\n"
    "                   several --channel groups to change several channels.\n"
    "  --scale X        new ANALOG:SCALE of that channel (X != 0).\n"
    "  --offset X       new ANALOG:OFFSET of that channel (an integer).\n"
    "  --break-links    replace OUT even when it has other hard links (they\n"
    "                   keep the old contents); without it that is an error.\n"
    "  --no-wait        an edit in place (OUT is IN) holds a lock on the file\n"
    "                   and waits for another one's; fail at once instead.\n"
    "GEN_SCALE changes first, then the channels in command-line order.\n"
    "With --keep-physical one line per change on stderr says how many\n"
    "channels (GEN_SCALE) or samples (SCALE, OFFSET) could not stay\n"
    "bit-identical, e.g.\n"
    "  c3dtool: keep-physical: GEN_SCALE 1 -> 0.5: 0 of 40 channels not bit-identical\n";

static const cli_option scale_options[] = {
    {"--keep-physical", 0}, {"--rescale", 0}, {"--gen-scale", 1}, {"--channel", 1},
    {"--scale", 1},         {"--offset", 1},  CLI_EDIT_OPTIONS};

enum edit_kind { EDIT_GEN_SCALE, EDIT_SCALE, EDIT_OFFSET };

typedef struct scale_edit {
    enum edit_kind kind;
    const char *channel; /* as given (EDIT_SCALE, EDIT_OFFSET) */
    double value;
    /* filled when applied */
    size_t index; /* 0-based channel */
    double old_value;
    size_t inexact, total;
} scale_edit;

static int parse_value(const char *option, const char *text, int nonzero, double *out)
{
    int integer;
    if (cli_parse_number(text, strlen(text), out, &integer) != 0 || (nonzero && *out == 0.0))
        return cli_usage_error("%s wants a%s number, not '%s'", option, nonzero ? " non-zero" : "",
                               text);
    return CLI_OK;
}

/* The command line as a list of edits; usage errors for everything the
 * library need not see. */
static int parse_edits(const cli_parsed *args, scale_edit *edits, size_t *n, c3d_scale_mode *mode)
{
    size_t i, count = 0;
    const char *channel = NULL;
    int group_scale = 0, group_offset = 0, gen = 0;
    int keep = cli_value(args, "--keep-physical") != NULL;
    int rescale = cli_value(args, "--rescale") != NULL;

    if (keep == rescale)
        return cli_usage_error("scale wants exactly one of --keep-physical "
                               "and --rescale");
    *mode = keep ? C3D_SCALE_KEEP_PHYSICAL : C3D_SCALE_RESCALE;
    for (i = 0; i < args->noccurrences; i++) {
        const char *name = args->command->options[args->occurrences[i].option].name;
        const char *value = args->occurrences[i].value;
        scale_edit *e = &edits[count];
        if (strcmp(name, "--gen-scale") == 0) {
            if (gen++) return cli_usage_error("--gen-scale given twice");
            e->kind = EDIT_GEN_SCALE;
            e->channel = NULL;
            if (parse_value(name, value, 1, &e->value) != CLI_OK) return CLI_USAGE;
            count++;
        } else if (strcmp(name, "--channel") == 0) {
            if (channel != NULL && !group_scale && !group_offset)
                return cli_usage_error("--channel %s wants --scale or "
                                       "--offset",
                                       channel);
            if (value[0] == '\0')
                return cli_usage_error("--channel wants a label or a "
                                       "1-based index");
            channel = value;
            group_scale = group_offset = 0;
        } else if (strcmp(name, "--scale") == 0 || strcmp(name, "--offset") == 0) {
            int is_scale = name[2] == 's';
            if (channel == NULL) return cli_usage_error("%s needs a --channel before it", name);
            if (is_scale ? group_scale++ : group_offset++)
                return cli_usage_error("%s given twice for --channel %s", name, channel);
            e->kind = is_scale ? EDIT_SCALE : EDIT_OFFSET;
            e->channel = channel;
            if (parse_value(name, value, is_scale, &e->value) != CLI_OK) return CLI_USAGE;
            count++;
        }
    }
    if (channel != NULL && !group_scale && !group_offset)
        return cli_usage_error("--channel %s wants --scale or --offset", channel);
    if (count == 0)
        return cli_usage_error("scale wants --gen-scale or --channel N with "
                               "--scale / --offset");
    /* GEN_SCALE first: a channel's SCALE given on the command line is then
     * the SCALE the file gets. */
    for (i = 0; i < count; i++)
        if (edits[i].kind == EDIT_GEN_SCALE && i > 0) {
            scale_edit g = edits[i];
            memmove(edits + 1, edits, i * sizeof *edits);
            edits[0] = g;
            break;
        }
    *n = count;
    return CLI_OK;
}

static int resolve_channel(const c3d_file *file, const char *path, const char *name, uint32_t total,
                           size_t *out)
{
    long found = c3d_analog_index(file, name);
    uint64_t number;
    if (found < 0 && cli_parse_u64(name, strlen(name), &number) == 0 && number >= 1 &&
        number <= total)
        found = (long)(number - 1u);
    if (found < 0 || (uint64_t)found >= total) return cli_no_label(file, path, "channel", name);
    *out = (size_t)found;
    return CLI_OK;
}

static int apply_edit(c3d_file *file, const char *path, scale_edit *e, c3d_scale_mode mode)
{
    c3d_info info;
    c3d_channel_scaling cs;
    c3d_status st;
    const char *param;
    char what[160];

    st = c3d_file_info(file, &info);
    if (st != C3D_OK) return cli_file_error(path, 0, "%s", c3d_strerror(st));
    e->inexact = 0;
    if (e->kind == EDIT_GEN_SCALE) {
        e->old_value = info.gen_scale;
        e->total = info.analog_channels;
        st = c3d_set_gen_scale(file, e->value, mode, &e->inexact);
        if (st != C3D_OK)
            return cli_edit_error(path, cli_param_offset(file, "ANALOG:GEN_SCALE"), st,
                                  "set GEN_SCALE");
        if (c3d_file_info(file, &info) == C3D_OK)
            e->value = info.gen_scale; /* as stored (a float) */
        return CLI_OK;
    }
    if (resolve_channel(file, path, e->channel, info.analog_channels, &e->index) != CLI_OK)
        return CLI_FAIL;
    st = c3d_analog_scaling(file, e->index, &cs);
    if (st != C3D_OK) return cli_file_error(path, 0, "%s", c3d_strerror(st));
    e->total = (size_t)c3d_analog_samples(file);
    if (e->kind == EDIT_SCALE) {
        param = "ANALOG:SCALE";
        e->old_value = cs.scale;
        st = c3d_set_channel_scale(file, e->index, e->value, mode, &e->inexact);
    } else {
        param = "ANALOG:OFFSET";
        e->old_value = cs.offset;
        st = c3d_set_channel_offset(file, e->index, e->value, mode, &e->inexact);
    }
    if (st == C3D_OK) {
        if (c3d_analog_scaling(file, e->index, &cs) == C3D_OK)
            e->value = e->kind == EDIT_SCALE ? cs.scale : cs.offset;
        return CLI_OK;
    }
    snprintf(what, sizeof what, "set %s of channel %zu (%s) to %.9g", param + 7, e->index + 1u,
             c3d_analog_label(file, e->index), e->value);
    if (st == C3D_ERR_INEXACT)
        return cli_file_error(path, cli_param_offset(file, param),
                              "cannot %s keeping physical values: the raw "
                              "samples would not be integers in range (use "
                              "--rescale, or another value)",
                              what);
    if (st == C3D_ERR_ENCODE)
        return cli_file_error(path, cli_param_offset(file, param),
                              "cannot %s: the value does not fit %s", what, param);
    return cli_edit_error(path, cli_param_offset(file, param), st, what);
}

static void report(const c3d_file *file, const scale_edit *e)
{
    fputs("c3dtool: keep-physical: ", stderr);
    if (e->kind == EDIT_GEN_SCALE) {
        fprintf(stderr,
                "GEN_SCALE %.9g -> %.9g: %zu of %zu channels not "
                "bit-identical\n",
                e->old_value, e->value, e->inexact, e->total);
        return;
    }
    fprintf(stderr, "channel %zu ", e->index + 1u);
    text_quoted(stderr, c3d_analog_label(file, e->index));
    fprintf(stderr, " %s %.9g -> %.9g: %zu of %zu samples not bit-identical\n",
            e->kind == EDIT_SCALE ? "SCALE" : "OFFSET", e->old_value, e->value, e->inexact,
            e->total);
}

static int run_scale(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    scale_edit *edits;
    size_t n = 0, i;
    c3d_scale_mode mode;
    c3d_file *file;
    cli_edit_lock lock = {-1};
    int rc;

    (void)out;
    edits = calloc(args->noccurrences + 1u, sizeof *edits);
    if (edits == NULL) return cli_file_error(in, 0, "out of memory");
    rc = parse_edits(args, edits, &n, &mode);
    if (rc == CLI_OK && path[0] == '\0') rc = cli_usage_error("scale wants an output file name");
    if (rc == CLI_OK) rc = cli_lock_edit(&lock, args, in, path);
    if (rc == CLI_OK) rc = cli_open(&args->reading, in, 0, &file);
    if (rc != CLI_OK) {
        cli_unlock_edit(&lock);
        free(edits);
        return rc;
    }
    for (i = 0; i < n && rc == CLI_OK; i++) rc = apply_edit(file, in, &edits[i], mode);
    if (rc == CLI_OK) rc = cli_save_for(args, file, path, NULL);
    cli_unlock_edit(&lock);
    for (i = 0; rc == CLI_OK && mode == C3D_SCALE_KEEP_PHYSICAL && i < n; i++)
        report(file, &edits[i]);
    c3d_close(file);
    free(edits);
    return rc;
}

const cli_command cmd_scale = {
    "scale",
    "change GEN_SCALE or a channel's SCALE/OFFSET (keep physical or rescale)",
    scale_help,
    scale_options,
    sizeof scale_options / sizeof scale_options[0],
    2,
    2,
    run_scale};
