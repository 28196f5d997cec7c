/* c3dtool cut: keep a range of frames. */
#include "cli.h"

#include <inttypes.h>

static const char cut_help[] =
    "Usage: c3dtool cut IN OUT --frames A:B [--break-links] [--no-wait]\n"
    "\n"
    "Write to OUT the frames A to B (inclusive) of IN, in IN's own frame\n"
    "numbering; OUT numbers them A to B as well (its first frame is A).\n"
    "Point and analog data of those frames are kept as they are; header\n"
    "event times are moved with the first frame, EVENT group times (which\n"
    "count from the start of the capture) are kept.\n"
    "\n"
    "  --frames A:B   required; A: and :B leave one end open (the file's\n"
    "                 first or last frame), A alone is A:A.  Frames the\n"
    "                 file does not hold are an error.\n"
    "  --break-links  replace OUT even when it has other hard links (they\n"
    "                 keep the old contents); without it that is an error.\n"
    "  --no-wait      an edit in place (OUT is IN) holds a lock on the file\n"
    "                 and waits for another one's; fail at once instead.\n";

static const cli_option cut_options[] = {{"--frames", 1}, CLI_EDIT_OPTIONS};

static int run_cut(const cli_parsed *args, FILE *out)
{
    const char *in = args->positional[0], *path = args->positional[1];
    const char *frames = cli_value(args, "--frames");
    uint64_t lo, hi;
    c3d_file *file;
    c3d_info info;
    c3d_status st;
    cli_edit_lock lock;
    int rc;

    (void)out;
    if (frames == NULL) return cli_usage_error("cut needs --frames A:B");
    if (cli_parse_frames(frames, &lo, &hi) != 0)
        return cli_usage_error("--frames wants A:B with A <= B, not '%s'", frames);
    if (cli_lock_edit(&lock, args, in, path) != CLI_OK) return CLI_FAIL;
    if (cli_open_info(&args->reading, in, 0, &file, &info) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    if (lo == 0) lo = info.first_frame;
    if (hi == UINT64_MAX) hi = info.last_frame;
    if (info.frames == 0 || lo < info.first_frame || hi > info.last_frame || lo > hi) {
        rc = cli_file_error(in, cli_param_offset(file, "POINT:FRAMES"),
                            "frames %s are not all in the file (it holds "
                            "frames %" PRIu32 ":%" PRIu32 ")",
                            frames, info.first_frame, info.last_frame);
        c3d_close(file);
        cli_unlock_edit(&lock);
        return rc;
    }
    st = c3d_cut_frames(file, (uint32_t)(lo - info.first_frame), (uint32_t)(hi - lo + 1u));
    if (st != C3D_OK)
        rc = cli_edit_error(in, cli_param_offset(file, "POINT:FRAMES"), st, "cut the frames");
    else
        rc = cli_save_for(args, file, path, NULL);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_cut = {"cut",
                             "keep frames A:B (the file's own numbering)",
                             cut_help,
                             cut_options,
                             sizeof cut_options / sizeof cut_options[0],
                             2,
                             2,
                             run_cut};
