/* c3dtool export: a C3D file to TRC, MOT/STO, CSV, JSON or MAT.
 * Parses the options into an export_request and hands it to the writer of
 * the format (export_*.c). */
#include "export.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char export_help[] =
    "Usage: c3dtool export IN OUT [--format trc|mot|sto|csv|json|mat]\n"
    "                      [--frames A:B] [--points L1,L2,...] [--channels C1,C2,...]\n"
    "                      [--rotate NAME|AXES] [--units mm|m|...]\n"
    "                      [--analog | --forces] [--rate analog|point] [--all-points]\n"
    "                      [--plates N1,N2,...] [--threshold NEWTONS]\n"
    "                      [--zero A:B|auto]\n"
    "                      [--mat-version 5|7.3] [--break-links]\n"
    "\n"
    "Write IN's data to OUT in the format of OUT's extension (or --format).\n"
    "OUT is written through a temporary file renamed over it: on any error\n"
    "it is left as it was.  Nothing is printed on success.  OUT '-' is\n"
    "standard output (not for mat); a device or FIFO is written straight\n"
    "to; an OUT with other hard links is refused unless --break-links.\n"
    "  trc       OpenSim marker file (PathFileType 4) of the selected points;\n"
    "            Frame# is the file's own frame number, Time = (frame -\n"
    "            first_frame) / point_rate; missing markers are empty cells.\n"
    "            Lengths in POINT:UNITS unless --units.  Markers only (not\n"
    "            the model outputs POINT:ANGLES, FORCES, MOMENTS, POWERS,\n"
    "            SCALARS name) unless --all-points or --points.\n"
    "  mot, sto  OpenSim storage file: every force plate's ground reaction\n"
    "            (ground_force_vx..pz, ground_torque_x..z; the first plate\n"
    "            unprefixed, then 1_, 2_, ...), forces in N, the centre of\n"
    "            pressure in m (or --units), the free moment about it as a\n"
    "            torque in N x that length; 0 while a plate is unloaded.  One\n"
    "            row per analog sample.  --analog: the selected channels.\n"
    "  csv       the points (frame,time,<label>_X,...), --analog channels\n"
    "            (sample,time,<label>,...) or --forces plate outputs\n"
    "            (sample,time,FP1_fx,...,FP1_tz,...).\n"
    "  json      the summary, the selection, every group and parameter, and\n"
    "            the events.\n"
    "  mat       MATLAB file (needs a c3dtool built with libmatio).\n"
    "\n"
    "  --frames A:B          frames A to B inclusive, in the file's numbering\n"
    "                        (A: and :B leave one end open).\n"
    "  --points L1,L2,...    points by label or 1-based index, in this order.\n"
    "  --channels C1,C2,...  analog channels by label or 1-based index.\n"
    "  --rotate NAME|AXES    output axes from the lab's: zup-to-yup (OpenSim's\n"
    "                        Y-up frame from a Z-up lab: x,z,-y), yup-to-zup\n"
    "                        (x,-z,y), none; or three signed lab axes, e.g.\n"
    "                        x,z,-y (a rotation: no reflection).  Applied to\n"
    "                        points, forces, moments and centres of pressure.\n"
    "  --units U             output length unit: mm, cm, dm, m, in or ft.\n"
    "  --analog              mot/sto/csv: analog channels (physical values).\n"
    "  --forces              csv: force plate outputs.\n"
    "  --plates N1,N2,...    mot/sto and csv --forces: these plates (1-based,\n"
    "                        FORCE_PLATFORM order), in this order; in mot/sto\n"
    "                        the first one listed is unprefixed, the next 1_,\n"
    "                        ...; csv keeps each plate's number (FP2_fx).\n"
    "                        An unusable plate is left out with a warning\n"
    "                        line; no usable plate: an error.\n"
    "  --threshold NEWTONS   mot/sto and csv --forces: a plate is unloaded\n"
    "                        (no centre of pressure; 0 in mot/sto) while its\n"
    "                        normal force is below NEWTONS (default 10).\n"
    "  --zero A:B|auto       mot/sto and csv --forces: baseline from frames\n"
    "                        A to B, or each plate's quietest unloaded 0.1 s\n"
    "                        (auto, reported), not FORCE_PLATFORM:ZERO.\n"
    "  --rate analog|point   rows per analog sample (default) or per frame,\n"
    "                        each frame's samples averaged.\n"
    "  --mat-version 5|7.3   MAT file version (default 5).\n"
    "  --all-points          trc: model outputs too.\n"
    "--units and --rotate apply to markers only: model outputs are written\n"
    "as stored.\n";

static const cli_option export_options[] = {
    {"--format", 1},    {"--frames", 1},      {"--points", 1},     {"--channels", 1},
    {"--rotate", 1},    {"--units", 1},       {"--analog", 0},     {"--forces", 0},
    {"--rate", 1},      {"--mat-version", 1}, {"--all-points", 0}, {"--plates", 1},
    {"--threshold", 1}, {"--zero", 1},        CLI_OUT_OPTIONS};

typedef struct format_name {
    const char *name;
    export_format format;
} format_name;

static const format_name format_names[] = {{"trc", EXPORT_TRC},   {"mot", EXPORT_MOT},
                                           {"sto", EXPORT_MOT},   {"csv", EXPORT_CSV},
                                           {"json", EXPORT_JSON}, {"mat", EXPORT_MAT}};

static int find_format(const char *name, export_format *out)
{
    size_t i;
    for (i = 0; i < sizeof format_names / sizeof format_names[0]; i++)
        if (cli_strcaseeq(name, format_names[i].name)) {
            *out = format_names[i].format;
            return 0;
        }
    return -1;
}

/* --format, else the extension of OUT's last path component. */
static int choose_format(const char *option, const char *out_path, export_format *out)
{
    const char *slash, *dot;
    if (option != NULL) {
        if (find_format(option, out) != 0)
            return cli_usage_error("unknown export format '%s' "
                                   "(trc, mot, sto, csv, json, mat)",
                                   option);
        return CLI_OK;
    }
    slash = strrchr(out_path, '/');
    dot = strrchr(slash ? slash + 1 : out_path, '.');
    if (dot == NULL || dot[1] == '\0')
        return cli_usage_error("cannot tell the format of '%s': give it an "
                               "extension or --format",
                               out_path);
    if (find_format(dot + 1, out) != 0)
        return cli_usage_error("unknown export format '%s' "
                               "(trc, mot, sto, csv, json, mat)",
                               dot + 1);
    return CLI_OK;
}

/* ---- --rotate ----------------------------------------------------------- */

typedef struct named_rotation {
    const char *name;
    const char *axes;
} named_rotation;

static const named_rotation named_rotations[] = {
    {"none", "x,y,z"},
    /* OpenSim's ground frame is Y up, X forward; a Z-up lab's vertical
     * becomes Y and its Y (left) becomes -Z. */
    {"zup-to-yup", "x,z,-y"},
    {"yup-to-zup", "x,-z,y"} /* the inverse: back to a Z-up lab */
};

static double determinant(double m[3][3])
{
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

/* One signed axis ("x", "-z", "+Y") into row `row` of m. */
static int parse_axis(const char *s, size_t len, double m[3][3], int row)
{
    double sign = 1.0;
    int axis;
    if (len > 0 && (s[0] == '-' || s[0] == '+')) {
        sign = s[0] == '-' ? -1.0 : 1.0;
        s++;
        len--;
    }
    if (len != 1) return -1;
    switch (s[0]) {
    case 'x':
    case 'X': axis = 0; break;
    case 'y':
    case 'Y': axis = 1; break;
    case 'z':
    case 'Z': axis = 2; break;
    default: return -1;
    }
    m[row][0] = m[row][1] = m[row][2] = 0.0;
    m[row][axis] = sign;
    return 0;
}

static int parse_rotation(const char *value, double m[3][3])
{
    const char *axes = value, *p;
    size_t i;
    int row;
    double det;

    for (i = 0; i < sizeof named_rotations / sizeof named_rotations[0]; i++)
        if (cli_strcaseeq(value, named_rotations[i].name)) axes = named_rotations[i].axes;
    p = axes;
    for (row = 0; row < 3; row++) {
        const char *end = strchr(p, ',');
        size_t len = end ? (size_t)(end - p) : strlen(p);
        if ((row < 2) != (end != NULL) || parse_axis(p, len, m, row) != 0)
            return cli_usage_error("--rotate wants zup-to-yup, yup-to-zup, none "
                                   "or three signed axes like x,z,-y, not '%s'",
                                   value);
        p = end ? end + 1 : p + len;
    }
    det = determinant(m);
    if (det == 0.0) return cli_usage_error("--rotate '%s' uses a lab axis twice", value);
    if (det < 0.0)
        return cli_usage_error("--rotate '%s' is a reflection (determinant -1), "
                               "not a rotation",
                               value);
    return CLI_OK;
}

/* ---- units ------------------------------------------------------------- */

/* POINT:UNITS as the file says it, "mm" (the C3D default) when absent. */
static const char *file_length_unit(const c3d_file *file)
{
    const char *units = c3d_kind_units(file, C3D_KIND_MARKER);
    return units != NULL && units[0] != '\0' ? units : "mm";
}

static int set_length_unit(export_request *req, const char *wanted)
{
    const char *from = file_length_unit(req->file);
    double from_m, to_m;

    req->length_factor = 1.0;
    req->length_unit = from;
    if (wanted == NULL || cli_strcaseeq(wanted, from)) return CLI_OK;
    if (export_unit_metres(wanted, &to_m) == 0)
        return cli_usage_error("--units wants mm, cm, dm, m, in or ft, not '%s'", wanted);
    if (export_unit_metres(from, &from_m) == 0)
        return cli_file_error(req->in_path, cli_param_offset(req->file, "POINT:UNITS"),
                              "POINT:UNITS '%s' is not a length c3dtool can convert "
                              "(mm, cm, dm, m, in, ft)",
                              from);
    req->length_factor = from_m / to_m;
    req->length_unit = wanted;
    return CLI_OK;
}

/* ---- the request ------------------------------------------------------- */

/* Whether the request writes plate outputs: mot/sto without --analog, csv
 * with --forces. */
static int writes_plates(const export_request *req)
{
    return (req->format == EXPORT_MOT && !req->analog) ||
           (req->format == EXPORT_CSV && req->forces);
}

static int parse_plate_options(const cli_parsed *args, export_request *req)
{
    const char *plates = cli_value(args, "--plates");
    const char *threshold = cli_value(args, "--threshold");
    const char *zero = cli_value(args, "--zero");
    int integer;
    if ((plates != NULL || threshold != NULL || zero != NULL) && !writes_plates(req))
        return cli_usage_error("--plates, --threshold and --zero are for mot/sto (without "
                               "--analog) and csv --forces");
    if (cli_parse_zero(zero, &req->zero) != CLI_OK) return CLI_USAGE;
    if (threshold != NULL &&
        (cli_parse_number(threshold, strlen(threshold), &req->threshold, &integer) != 0 ||
         !(req->threshold > 0.0) || !isfinite(req->threshold)))
        return cli_usage_error("--threshold wants a force in newtons > 0, not '%s'", threshold);
    return CLI_OK;
}

/* --plates "N1,N2,...": 1-based plate numbers of the file, none twice. */
static int select_plates(const export_request *req, const char *list, cli_selection *out)
{
    return cli_parse_plate_list("--plates", list, c3d_plate_count(req->file), out);
}

static int parse_options(const cli_parsed *args, export_request *req)
{
    const char *rate = cli_value(args, "--rate");
    const char *mat = cli_value(args, "--mat-version");
    const char *rotate = cli_value(args, "--rotate");
    int i;

    memset(req, 0, sizeof *req);
    req->in_path = args->positional[0];
    req->out_path = args->positional[1];
    for (i = 0; i < 3; i++) req->axes[i][i] = 1.0;
    req->length_factor = 1.0;
    req->mat_version = 5;
    if (choose_format(cli_value(args, "--format"), req->out_path, &req->format) != CLI_OK)
        return CLI_USAGE;
    req->analog = cli_value(args, "--analog") != NULL;
    req->forces = cli_value(args, "--forces") != NULL;
    if (req->analog && req->forces)
        return cli_usage_error("--analog and --forces exclude each other");
    if (cli_value(args, "--all-points") != NULL && req->format != EXPORT_TRC)
        return cli_usage_error("--all-points is for trc (the other formats take "
                               "every point unless --points)");
    if (req->forces && req->format != EXPORT_CSV && req->format != EXPORT_MAT)
        return cli_usage_error("--forces is for csv (mot and sto hold the forces "
                               "by default)");
    if (req->analog && req->format != EXPORT_MOT && req->format != EXPORT_CSV &&
        req->format != EXPORT_MAT)
        return cli_usage_error("--analog is for mot, sto and csv");
    if (rate != NULL) {
        if (strcmp(rate, "point") == 0)
            req->per_frame = 1;
        else if (strcmp(rate, "analog") != 0)
            return cli_usage_error("--rate wants analog or point, not '%s'", rate);
    }
    if (mat != NULL) {
        if (strcmp(mat, "5") == 0)
            req->mat_version = 5;
        else if (strcmp(mat, "7.3") == 0)
            req->mat_version = 73;
        else
            return cli_usage_error("--mat-version wants 5 or 7.3, not '%s'", mat);
    }
    if (rotate != NULL && parse_rotation(rotate, req->axes) != CLI_OK) return CLI_USAGE;
    return parse_plate_options(args, req);
}

/* TRC without --points: the markers only, unless --all-points (model
 * outputs such as joint angles are no marker trajectories). */
static int select_markers(export_request *req)
{
    size_t count = 0;
    c3d_status st = c3d_points_of_kind(req->file, C3D_KIND_MARKER, NULL, req->points.index,
                                       req->points.count, &count);
    if (st != C3D_OK)
        return cli_file_error(req->in_path, cli_param_offset(req->file, "POINT:LABELS"),
                              "cannot tell markers from model outputs: %s", c3d_strerror(st));
    if (count < req->points.count) req->points.count = count;
    return CLI_OK;
}

/* Rows [frame_lo, frame_end) are the frames of [lo, hi] the file holds. */
static void set_frames(export_request *req, const c3d_info *info, uint64_t lo, uint64_t hi)
{
    req->frame_lo = lo > info->first_frame ? lo - info->first_frame : 0;
    req->frame_end = info->frames;
    if (hi < info->first_frame)
        req->frame_end = 0;
    else if (hi - info->first_frame < req->frame_end) /* hi may be UINT64_MAX */
        req->frame_end = hi - info->first_frame + 1u;
    if (req->frame_lo > req->frame_end) req->frame_lo = req->frame_end;
}

/* A selection that leaves a table empty is an error, with its reason (as
 * in points, analog, forces and rotations).  JSON and MAT hold the
 * parameters and events too: only an explicit --frames range must select
 * something there. */
static int check_not_empty(const export_request *req, const c3d_info *info, const char *frames)
{
    int table = req->format != EXPORT_JSON && req->format != EXPORT_MAT;
    int points_table =
        req->format == EXPORT_TRC || (req->format == EXPORT_CSV && !req->analog && !req->forces);
    if (req->frame_lo == req->frame_end && (table || frames != NULL))
        return cli_no_frame(req->in_path, frames, "frame", info->first_frame, info->frames);
    if (points_table && req->points.count == 0) {
        if (info->points == 0)
            return cli_error(req->in_path, "no point to write: the file has none "
                                           "(POINT:USED is 0)");
        return cli_error(req->in_path,
                         "no marker to write: the file's %u points are model "
                         "outputs (POINT:ANGLES, FORCES, ...; --all-points or --points "
                         "takes them)",
                         info->points);
    }
    if (req->analog && table && req->channels.count == 0)
        return cli_error(req->in_path, "no analog channel to write: the file has none "
                                       "(ANALOG:USED is 0)");
    if (req->forces && req->format == EXPORT_CSV && info->force_plates == 0)
        return cli_error(req->in_path, "no force plates (FORCE_PLATFORM:USED is 0)");
    return CLI_OK;
}

static int dispatch(const export_request *req)
{
    switch (req->format) {
    case EXPORT_TRC: return export_trc(req);
    case EXPORT_MOT: return export_mot(req);
    case EXPORT_CSV: return export_csv(req);
    case EXPORT_JSON: return export_json(req);
    case EXPORT_MAT: return export_mat(req);
    }
    return cli_usage_error("unknown export format");
}

static int run_export(const cli_parsed *args, FILE *out)
{
    const char *frames = cli_value(args, "--frames");
    const char *units = cli_value(args, "--units");
    uint64_t lo = 0, hi = UINT64_MAX;
    export_request req;
    c3d_file *file;
    c3d_info info;
    int rc;

    (void)out;
    rc = parse_options(args, &req);
    if (rc != CLI_OK) return rc;
    req.save_flags = cli_save_flags(args);
    if (frames != NULL && cli_parse_frames(frames, &lo, &hi) != 0)
        return cli_usage_error("--frames wants A:B with A <= B, not '%s'", frames);
    if (units != NULL && export_unit_metres(units, &(double){0.0}) == 0)
        return cli_usage_error("--units wants mm, cm, dm, m, in or ft, not '%s'", units);
    if (cli_open_info(&args->reading, req.in_path, 0, &file, &info) != CLI_OK) return CLI_FAIL;
    req.file = file;
    req.time_base = cli_time_base(&args->reading);
    req.time_origin = cli_time_origin(&args->reading, file);
    set_frames(&req, &info, lo, hi);
    /* OpenSim works in metres: the storage file's lengths default to m. */
    if (units == NULL && req.format == EXPORT_MOT && !req.analog) units = "m";
    rc = set_length_unit(&req, units);
    if (rc == CLI_OK)
        rc = cli_select(file, req.in_path, cli_value(args, "--points"), info.points, "point",
                        c3d_point_index, "POINT:LABELS", &req.points);
    if (rc == CLI_OK && req.format == EXPORT_TRC && cli_value(args, "--points") == NULL &&
        cli_value(args, "--all-points") == NULL) {
        rc = select_markers(&req);
        if (rc != CLI_OK) cli_selection_free(&req.points);
    }
    if (rc == CLI_OK) {
        rc = cli_select(file, req.in_path, cli_value(args, "--channels"), info.analog_channels,
                        "channel", c3d_analog_index, "ANALOG:LABELS", &req.channels);
        if (rc != CLI_OK) cli_selection_free(&req.points);
    }
    if (rc == CLI_OK && cli_value(args, "--plates") != NULL) {
        rc = select_plates(&req, cli_value(args, "--plates"), &req.plates);
        if (rc != CLI_OK) {
            cli_selection_free(&req.points);
            cli_selection_free(&req.channels);
        }
    }
    if (rc == CLI_OK) rc = check_not_empty(&req, &info, frames);
    if (rc != CLI_OK) {
        cli_selection_free(&req.points);
        cli_selection_free(&req.channels);
        cli_selection_free(&req.plates);
    }
    if (rc == CLI_OK) {
        rc = dispatch(&req);
        cli_selection_free(&req.points);
        cli_selection_free(&req.channels);
        cli_selection_free(&req.plates);
    }
    c3d_close(file);
    return rc;
}

const cli_command cmd_export = {"export",
                                "write TRC, MOT/STO, CSV, JSON or MAT files for other tools",
                                export_help,
                                export_options,
                                sizeof export_options / sizeof export_options[0],
                                2,
                                2,
                                run_export};
