/* c3dtool rotations: the ROTATION group's segment poses as CSV, and the
 * rotation lines of c3dtool info. */
#include "cli.h"

#include <inttypes.h>
#include <math.h>
#include <string.h>

static const char rotations_help[] =
    "Usage: c3dtool rotations FILE [--layout wide|long] [--frames A:B]\n"
    "\n"
    "Write the 6-DOF segment poses of the ROTATION group as CSV on stdout:\n"
    "per rotation frame and segment the 3x3 rotation (r<row><column>) and\n"
    "the translation of the 4x4 local-to-lab transform, and the reliability.\n"
    "  long:           frame,segment,label,r11,r21,r31,r12,r22,r32,r13,r23,\n"
    "                  r33,tx,ty,tz,reliability\n"
    "  wide (default): frame,<label>_r11,...,<label>_tz,<label>_reliability\n"
    "                  for each segment\n"
    "frame is the rotation frame's number: (first_frame - 1) * RATIO + 1 for\n"
    "the first (the point frame number when ROTATION:RATIO is 1); segment\n"
    "counts from 1.  An invalid pose (reliability < 0 or values not finite)\n"
    "has empty matrix fields and its stored reliability.  A file without\n"
    "rotations gives the header line only.\n"
    "\n"
    "  --frames A:B  rotation frames A to B inclusive (A:, :B and A too).\n";

static const cli_option rotations_options[] = {{"--layout", 1}, {"--frames", 1}};

/* Column-major positions of r11 r21 r31 r12 r22 r32 r13 r23 r33 tx ty tz. */
static const int pose_index[12] = {0, 1, 2, 4, 5, 6, 8, 9, 10, 12, 13, 14};
static const char *const pose_names[12] = {"r11", "r21", "r31", "r12", "r22", "r32",
                                           "r13", "r23", "r33", "tx",  "ty",  "tz"};

typedef struct rot_view {
    const c3d_file *file;
    const float *poses, *reliability;
    uint32_t segments;
    uint64_t first_number; /* number of rotation frame 0 */
} rot_view;

/* The 12 fields and the reliability of one pose, each after a comma. */
static void write_pose(FILE *out, const rot_view *v, uint32_t fr, uint32_t s)
{
    size_t k = (size_t)fr * v->segments + s;
    int valid = c3d_rotation_valid(v->file, fr, s);
    int i;
    for (i = 0; i < 12; i++) {
        fputc(',', out);
        if (valid) csv_number(out, v->poses[16 * k + (size_t)pose_index[i]]);
    }
    fputc(',', out);
    csv_number(out, v->reliability[k]);
}

static void write_long(FILE *out, const rot_view *v, uint32_t lo, uint32_t end)
{
    uint32_t fr, s;
    fputs("frame,segment,label,r11,r21,r31,r12,r22,r32,r13,r23,r33,tx,ty,tz,reliability\n", out);
    for (fr = lo; fr < end; fr++)
        for (s = 0; s < v->segments; s++) {
            fprintf(out, "%" PRIu64 ",%" PRIu32 ",", v->first_number + fr, s + 1u);
            csv_field(out, c3d_rotation_label(v->file, s), NULL);
            write_pose(out, v, fr, s);
            fputc('\n', out);
        }
}

static void write_wide(FILE *out, const rot_view *v, uint32_t lo, uint32_t end)
{
    uint32_t fr, s;
    int i;
    char suffix[16];
    fputs("frame", out);
    for (s = 0; s < v->segments; s++) {
        const char *label = c3d_rotation_label(v->file, s);
        for (i = 0; i < 12; i++) {
            fputc(',', out);
            snprintf(suffix, sizeof suffix, "_%s", pose_names[i]);
            csv_field(out, label, suffix);
        }
        fputc(',', out);
        csv_field(out, label, "_reliability");
    }
    fputc('\n', out);
    for (fr = lo; fr < end; fr++) {
        fprintf(out, "%" PRIu64, v->first_number + fr);
        for (s = 0; s < v->segments; s++) write_pose(out, v, fr, s);
        fputc('\n', out);
    }
}

static int run_rotations(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *frames = cli_value(args, "--frames");
    uint64_t lo = 0, hi = UINT64_MAX, row_lo, row_end;
    int wide;
    c3d_file *file;
    c3d_info info;
    rot_view v;

    if (cli_layout(cli_value(args, "--layout"), &wide) != CLI_OK) return CLI_USAGE;
    if (frames != NULL && cli_parse_frames(frames, &lo, &hi) != 0)
        return cli_usage_error("--frames wants A:B with A <= B, not '%s'", frames);
    if (cli_open_info(&args->reading, path, 0, &file, &info) != CLI_OK) return CLI_FAIL;
    v.file = file;
    v.poses = c3d_rotations(file);
    v.reliability = c3d_rotation_reliability(file);
    v.segments = (uint32_t)c3d_rotation_count(file); /* at most 65535 */
    v.first_number =
        (uint64_t)(info.first_frame ? info.first_frame - 1u : 0u) * c3d_rotation_ratio(file) + 1u;
    /* Rows [row_lo, row_end) are the rotation frames numbered in [lo, hi]. */
    row_end = v.poses ? c3d_rotation_frames(file) : 0;
    row_lo = lo > v.first_number ? lo - v.first_number : 0;
    if (hi < v.first_number)
        row_end = 0;
    else if (hi - v.first_number < row_end) /* no +1 first: hi may be UINT64_MAX */
        row_end = hi - v.first_number + 1u;
    if (row_lo > row_end) row_lo = row_end;
    if (v.segments == 0 || v.poses == NULL) {
        c3d_close(file);
        return cli_error(path, "no rotations: the file has no ROTATION group with poses");
    }
    if (row_lo == row_end) {
        int rc =
            cli_no_frame(path, frames, "rotation frame", v.first_number, c3d_rotation_frames(file));
        c3d_close(file);
        return rc;
    }
    if (wide)
        write_wide(out, &v, (uint32_t)row_lo, (uint32_t)row_end);
    else
        write_long(out, &v, (uint32_t)row_lo, (uint32_t)row_end);
    c3d_close(file);
    return CLI_OK;
}

const cli_command cmd_rotations = {
    "rotations",
    "segment poses of the ROTATION group as CSV (wide or long layout)",
    rotations_help,
    rotations_options,
    sizeof rotations_options / sizeof rotations_options[0],
    1,
    1,
    run_rotations};

/* ---- c3dtool info ------------------------------------------------------- */

void cli_rotations_text(FILE *out, const c3d_file *file)
{
    uint32_t s, n = (uint32_t)c3d_rotation_count(file); /* at most 65535 */
    if (n == 0) return;
    fprintf(out, "rotation_segments: %" PRIu32 "\nrotation_rate: ", n);
    text_number(out, c3d_rotation_rate(file));
    fprintf(out, "\nrotation_ratio: %" PRIu32 "\nrotation_frames: %" PRIu32 "\n",
            c3d_rotation_ratio(file), c3d_rotation_frames(file));
    for (s = 0; s < n; s++) {
        fprintf(out, "rotation: %" PRIu32 " ", s + 1u);
        text_one_line(out, c3d_rotation_label(file, s));
        fputc('\n', out);
    }
}

void cli_rotations_json(FILE *out, const c3d_file *file)
{
    uint32_t s, n = (uint32_t)c3d_rotation_count(file); /* at most 65535 */
    if (n == 0) return;
    fprintf(out, ",\"rotations\":{\"segments\":%" PRIu32 ",\"rate\":", n);
    json_number(out, c3d_rotation_rate(file));
    fprintf(out, ",\"ratio\":%" PRIu32 ",\"frames\":%" PRIu32 ",\"labels\":[",
            c3d_rotation_ratio(file), c3d_rotation_frames(file));
    for (s = 0; s < n; s++) {
        if (s) fputc(',', out);
        json_string(out, c3d_rotation_label(file, s));
    }
    fputs("]}", out);
}
