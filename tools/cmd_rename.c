/* c3dtool rename: rename points and analog channels by label. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char rename_help[] =
    "Usage: c3dtool rename IN OUT OLD=NEW... [--break-links] [--no-wait]\n"
    "\n"
    "Write IN to OUT with points and analog channels renamed.  OLD is a\n"
    "label, matched without regard to case; a label that names both a\n"
    "point and a channel renames both.  The renames are applied in order\n"
    "(A=TMP B=A TMP=B swaps two labels).  An OLD that names no point and\n"
    "no channel, or a NEW that another point (channel) already has, is an\n"
    "error and nothing is written.  Data are not changed.\n"
    "\n"
    "  --break-links  replace OUT even when it has other hard links (they\n"
    "                 keep the old contents); without it that is an error.\n"
    "  --no-wait      an edit in place (OUT is IN) holds a lock on the file\n"
    "                 and waits for another one's; fail at once instead.\n";

static const cli_option rename_options[] = {CLI_EDIT_OPTIONS};

/* Label i of the points, then of the channels. */
static const char *label_at(const void *vfile, size_t i)
{
    const c3d_file *file = vfile;
    c3d_info info;
    if (c3d_file_info(file, &info) != C3D_OK) return NULL;
    return i < info.points ? c3d_point_label(file, i) : c3d_analog_label(file, i - info.points);
}

static int no_point_or_channel(const c3d_file *file, const char *path, const char *old)
{
    char hint[CLI_HINT_MAX];
    c3d_info info;
    if (c3d_file_info(file, &info) != C3D_OK) memset(&info, 0, sizeof info);
    cli_suggest(old, (size_t)info.points + info.analog_channels, label_at, file, hint, sizeof hint);
    return cli_error(path, "no point or channel '%s'%s", old, hint);
}

static int rename_one(c3d_file *file, const char *path, const char *pair)
{
    const char *eq = strchr(pair, '=');
    size_t n = (size_t)(eq - pair);
    char *old = malloc(n + 1u);
    const char *label = eq + 1;
    long point, channel;
    c3d_status st = C3D_OK;
    int rc = CLI_OK;
    char what[600];

    if (old == NULL) return cli_file_error(path, 0, "out of memory");
    memcpy(old, pair, n);
    old[n] = '\0';
    point = c3d_point_index(file, old);
    channel = c3d_analog_index(file, old);
    if (point < 0 && channel < 0) {
        rc = no_point_or_channel(file, path, old);
    } else {
        if (point >= 0) {
            st = c3d_set_point_label(file, (size_t)point, label);
            if (st != C3D_OK) {
                snprintf(what, sizeof what, "rename point %s to %s", old, label);
                rc = cli_edit_error(path, cli_param_offset(file, "POINT:LABELS"), st, what);
            }
        }
        if (rc == CLI_OK && channel >= 0) {
            st = c3d_set_analog_label(file, (size_t)channel, label);
            if (st != C3D_OK) {
                snprintf(what, sizeof what, "rename channel %s to %s", old, label);
                rc = cli_edit_error(path, cli_param_offset(file, "ANALOG:LABELS"), st, what);
            }
        }
    }
    free(old);
    return rc;
}

static int run_rename(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    c3d_file *file;
    cli_edit_lock lock;
    size_t i;
    int rc = CLI_OK;

    (void)out;
    for (i = 2; i < args->npositional; i++) {
        const char *a = args->positional[i], *eq = strchr(a, '=');
        if (eq == NULL || eq == a || eq[1] == '\0')
            return cli_usage_error("'%s' is not of the form OLD=NEW", a);
    }
    if (cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (cli_open(&args->reading, in, 0, &file) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    for (i = 2; i < args->npositional && rc == CLI_OK; i++)
        rc = rename_one(file, in, args->positional[i]);
    if (rc == CLI_OK) rc = cli_save_for(args, file, path, NULL);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_rename = {"rename",
                                "rename points and analog channels (OLD=NEW)",
                                rename_help,
                                rename_options,
                                sizeof rename_options / sizeof rename_options[0],
                                3,
                                CLI_UNLIMITED,
                                run_rename};
