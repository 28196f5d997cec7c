/* c3dtool forces: force platform outputs in the lab frame as CSV; and the
 * plate lines of c3dtool info. */
#include "cli.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char forces_help[] =
    "Usage: c3dtool forces FILE [--plate N1,N2,...] [--point-rate] [--si]\n"
    "                           [--zero A:B|auto] [--layout wide|long]\n"
    "\n"
    "Write each force platform's outputs in the lab frame as CSV on stdout,\n"
    "one row per analog sample (per frame with --point-rate):\n"
    "  wide (default): sample,time,FP1_fx,FP1_fy,FP1_fz,FP1_mx,FP1_my,FP1_mz,\n"
    "                  FP1_copx,FP1_copy,FP1_copz,FP1_tz,FP2_fx,...\n"
    "  long:           sample,plate,fx,fy,fz,mx,my,mz,copx,copy,copz,tz\n"
    "                  one row per sample and plate.\n"
    "sample counts from 0 (time = (first_frame - 1) / point_rate + sample /\n"
    "analog_rate); with --point-rate it is the file's own frame number\n"
    "(time = (frame - 1) / point_rate).  --time trial: seconds from the\n"
    "first frame.  plate counts from 1.\n"
    "  fx,fy,fz        ground reaction force (exerted on the subject), N\n"
    "  mx,my,mz        its moment about the plate origin, lab axes\n"
    "  copx,copy,copz  centre of pressure on the plate surface\n"
    "  tz              free moment about the surface's outward normal\n"
    "Lengths are in POINT:UNITS, moments in N x POINT:UNITS.  The centre of\n"
    "pressure and tz are empty cells while the plate's normal force is\n"
    "below 10 N.  The baseline (FORCE_PLATFORM:ZERO) is removed.\n"
    "See docs/forces.md for the formulas of each plate type.\n"
    "A plate that cannot be computed is left out with the stderr line\n"
    "  c3dtool: FILE: warning: plate N skipped: REASON [PARAMETER]\n"
    "and the command fails only when no plate is left.  A file without a\n"
    "baseline (ZERO absent or 0,0) whose unloaded plate reads more than\n"
    "10 N gives a warning line naming the plate.\n"
    "\n"
    "  --plate N1,N2,... only these plates (1-based), in this order.\n"
    "  --point-rate  one row per frame: the analog samples of each frame\n"
    "                averaged.\n"
    "  --si          lengths in m, moments in N m.\n"
    "  --zero A:B    baseline: each plate channel's mean over frames A to B\n"
    "                (the file's numbering) instead of FORCE_PLATFORM:ZERO;\n"
    "                the file is not changed.\n"
    "  --zero auto   baseline: each plate's quietest unloaded window of at\n"
    "                least 0.1 s, reported on stderr with its frames.\n";

static const cli_option forces_options[] = {
    {"--plate", 1}, {"--point-rate", 0}, {"--si", 0}, {"--layout", 1}, {"--zero", 1}};

#define FORCES_CHUNK 1024u

#define NCOLUMNS 10
static const char *const column_names[NCOLUMNS] = {"fx", "fy",   "fz",   "mx",   "my",
                                                   "mz", "copx", "copy", "copz", "tz"};

static void sample_values(const c3d_force_sample *s, double v[NCOLUMNS])
{
    int i;
    for (i = 0; i < 3; i++) {
        v[i] = s->force[i];
        v[3 + i] = s->moment[i];
        v[6 + i] = s->cop[i];
    }
    v[9] = s->free_moment;
}

static void write_header(FILE *out, int wide, const uint32_t *plates, size_t nplates)
{
    size_t k;
    int c;
    if (!wide) {
        fputs("sample,plate,fx,fy,fz,mx,my,mz,copx,copy,copz,tz\n", out);
        return;
    }
    fputs("sample,time", out);
    for (k = 0; k < nplates; k++)
        for (c = 0; c < NCOLUMNS; c++)
            fprintf(out, ",FP%" PRIu32 "_%s", plates[k] + 1u, column_names[c]);
    fputc('\n', out);
}

typedef struct forces_run {
    const char *path;
    const c3d_file *file;
    const c3d_force_options *options; /* [nplates] */
    const uint32_t *plates;
    size_t nplates;
    uint64_t rows;        /* samples or frames */
    uint64_t number_base; /* added to the row index in the first column */
    double rate;          /* rows per second */
    double origin;        /* time of row 0 (--time) */
    int wide;
    c3d_force_sample *buf; /* nplates x FORCES_CHUNK */
} forces_run;

static int compute_chunk(const forces_run *r, uint64_t first, uint64_t n)
{
    size_t k;
    for (k = 0; k < r->nplates; k++) {
        c3d_error err;
        c3d_status st;
        memset(&err, 0, sizeof err);
        st = c3d_plate_forces(r->file, r->plates[k], &r->options[k], first, n,
                              r->buf + k * FORCES_CHUNK, &err);
        if (st != C3D_OK) return cli_status_error(r->path, err.offset, "", st, &err);
    }
    return CLI_OK;
}

static void write_chunk(FILE *out, const forces_run *r, uint64_t first, uint64_t n)
{
    uint64_t i;
    size_t k;
    int c;
    for (i = 0; i < n; i++) {
        uint64_t row = first + i;
        if (r->wide) {
            fprintf(out, "%" PRIu64 ",", r->number_base + row);
            csv_number(out, cli_row_time(r->origin, row, r->rate));
        }
        for (k = 0; k < r->nplates; k++) {
            double v[NCOLUMNS];
            sample_values(r->buf + k * FORCES_CHUNK + i, v);
            if (!r->wide)
                fprintf(out, "%" PRIu64 ",%" PRIu32, r->number_base + row, r->plates[k] + 1u);
            for (c = 0; c < NCOLUMNS; c++) {
                fputc(',', out);
                csv_number(out, v[c]);
            }
            if (!r->wide) fputc('\n', out);
        }
        if (r->wide) fputc('\n', out);
    }
}

static uint64_t used_offset(const c3d_file *file)
{
    const c3d_param *used = c3d_find_param(file, "FORCE_PLATFORM:USED");
    return used ? c3d_param_offset(used) : cli_param_section_offset(file);
}

/* --plate: the listed plates, each one of the file's (a file error
 * otherwise); wanted->index NULL without the option. */
static int wanted_plates(const char *path, const c3d_file *file, const char *list,
                         cli_selection *wanted)
{
    size_t count = c3d_plate_count(file), k;
    int rc;
    memset(wanted, 0, sizeof *wanted);
    if (list == NULL) return CLI_OK;
    rc = cli_parse_plate_list("--plate", list, 0, wanted);
    for (k = 0; rc == CLI_OK && k < wanted->count; k++)
        if (wanted->index[k] >= count)
            rc = cli_file_error(path, used_offset(file),
                                "no force plate %" PRIu32 " (FORCE_PLATFORM:USED is %zu)",
                                wanted->index[k] + 1u, count);
    if (rc != CLI_OK) cli_selection_free(wanted);
    return rc;
}

static int run_forces(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *plate_arg = cli_value(args, "--plate");
    int wide, rc;
    uint64_t first;
    c3d_file *file;
    c3d_info info;
    c3d_force_options base;
    cli_selection wanted, probe;
    cli_plate_set set;
    cli_zero zero;
    forces_run r;

    if (cli_layout(cli_value(args, "--layout"), &wide) != CLI_OK) return CLI_USAGE;
    if (cli_parse_zero(cli_value(args, "--zero"), &zero) != CLI_OK) return CLI_USAGE;
    /* the list's syntax is a usage error before the file is opened */
    if (plate_arg != NULL && cli_parse_plate_list("--plate", plate_arg, 0, &probe) != CLI_OK)
        return CLI_USAGE;
    if (plate_arg != NULL) cli_selection_free(&probe);
    if (cli_open_info(&args->reading, path, 0, &file, &info) != CLI_OK) return CLI_FAIL;
    if (c3d_plate_count(file) == 0) { /* an empty selection is an error, as in every command */
        c3d_close(file);
        return cli_error(path, "no force plates (FORCE_PLATFORM:USED is 0)");
    }
    if (wanted_plates(path, file, plate_arg, &wanted) != CLI_OK) {
        c3d_close(file);
        return CLI_FAIL;
    }
    memset(&base, 0, sizeof base);
    base.size = sizeof base;
    if (cli_value(args, "--si")) base.flags |= C3D_FORCES_SI;
    if (cli_value(args, "--point-rate")) base.flags |= C3D_FORCES_POINT_RATE;
    /* Every plate written is checked before anything is written. */
    rc = cli_plate_set_open(&set, path, file, &base, &zero, &wanted);
    cli_selection_free(&wanted);
    if (rc != CLI_OK) {
        c3d_close(file);
        return rc;
    }
    memset(&r, 0, sizeof r);
    r.path = path;
    r.file = file;
    r.plates = set.index;
    r.options = set.options;
    r.nplates = set.count;
    r.wide = wide;
    if (base.flags & C3D_FORCES_POINT_RATE) {
        r.rows = info.samples_per_frame > 0 ? info.frames : 0;
        r.number_base = info.first_frame;
        r.rate = info.point_rate;
    } else {
        r.rows = c3d_analog_samples(file);
        r.rate = info.analog_rate;
    }
    r.origin = cli_time_origin(&args->reading, file);
    if (r.nplates == 0 || info.analog_channels == 0) r.rows = 0;
    r.buf = malloc((r.nplates + 1u) * FORCES_CHUNK * sizeof *r.buf);
    if (r.buf == NULL) rc = cli_file_error(path, 0, "out of memory");
    /* The first chunk is computed before the header: a file whose plates
     * cannot be computed prints only the error line. */
    first = 0;
    do {
        uint64_t n = r.rows - first < FORCES_CHUNK ? r.rows - first : FORCES_CHUNK;
        if (rc != CLI_OK || (n > 0 && (rc = compute_chunk(&r, first, n)) != CLI_OK)) break;
        if (first == 0) write_header(out, wide, set.index, r.nplates);
        write_chunk(out, &r, first, n);
        first += n;
    } while (first < r.rows);
    cli_plate_set_free(&set);
    free(r.buf);
    c3d_close(file);
    return rc;
}

const cli_command cmd_forces = {"forces",
                                "force platforms: force, moments, CoP, free moment (CSV)",
                                forces_help,
                                forces_options,
                                sizeof forces_options / sizeof forces_options[0],
                                1,
                                1,
                                run_forces};

/* ---- c3dtool info: one entry per plate -------------------------------- */

static void put_triple_text(FILE *out, const double v[3])
{
    text_number(out, v[0]);
    fputc(',', out);
    text_number(out, v[1]);
    fputc(',', out);
    text_number(out, v[2]);
}

static void put_triple_json(FILE *out, const double v[3])
{
    fputc('[', out);
    json_number(out, v[0]);
    fputc(',', out);
    json_number(out, v[1]);
    fputc(',', out);
    json_number(out, v[2]);
    fputc(']', out);
}

/* Text output shows at most this many unusable plates, then counts the
 * rest on one 'plates_not_shown: N unusable' line (a 2 KB file can declare
 * 65535 plates: 5.3 MB of lines); --json lists them all. */
#define UNUSABLE_PLATES_SHOWN 10u

void cli_plates_text(FILE *out, const c3d_file *file)
{
    size_t i, n = c3d_plate_count(file), unusable = 0;
    for (i = 0; i < n; i++) {
        c3d_plate p;
        c3d_error err;
        uint32_t j;
        int k;
        memset(&err, 0, sizeof err);
        if (c3d_plate_at(file, i, &p, &err) != C3D_OK) {
            if (unusable++ >= UNUSABLE_PLATES_SHOWN) continue;
            fprintf(out, "plate: %zu unusable: ", i + 1u);
            text_one_line(out, err.message ? err.message : "unknown error");
            if (err.param[0] != '\0') {
                fputs(" [", out);
                text_one_line(out, err.param);
                fputc(']', out);
            }
            fputc('\n', out);
            continue;
        }
        fprintf(out, "plate: %zu type %d channels ", i + 1u, p.type);
        for (j = 0; j < p.nchannels; j++)
            fprintf(out, "%s%" PRIu32, j ? "," : "", p.channels[j] + 1u);
        fputs(" corners", out);
        for (k = 0; k < 4; k++) {
            fputc(' ', out);
            put_triple_text(out, p.corners[k]);
        }
        fputs(" origin ", out);
        put_triple_text(out, p.origin);
        if (p.origin_repaired) fputs(" origin_repaired", out);
        fputc('\n', out);
    }
    if (unusable > UNUSABLE_PLATES_SHOWN)
        fprintf(out, "plates_not_shown: %zu unusable\n", unusable - UNUSABLE_PLATES_SHOWN);
}

void cli_plates_json(FILE *out, const c3d_file *file)
{
    size_t i, n = c3d_plate_count(file);
    fputs(",\"plates\":[", out);
    for (i = 0; i < n; i++) {
        c3d_plate p;
        c3d_error err;
        uint32_t j;
        int k;
        memset(&err, 0, sizeof err);
        fprintf(out, "%s{\"plate\":%zu,", i ? "," : "", i + 1u);
        if (c3d_plate_at(file, i, &p, &err) != C3D_OK) {
            fputs("\"error\":", out);
            json_string(out, err.message ? err.message : "unknown error");
            fputs(",\"param\":", out);
            json_string(out, err.param);
            fputc('}', out);
            continue;
        }
        fprintf(out, "\"type\":%d,\"channels\":[", p.type);
        for (j = 0; j < p.nchannels; j++)
            fprintf(out, "%s%" PRIu32, j ? "," : "", p.channels[j] + 1u);
        fputs("],\"corners\":[", out);
        for (k = 0; k < 4; k++) {
            if (k) fputc(',', out);
            put_triple_json(out, p.corners[k]);
        }
        fputs("],\"origin\":", out);
        put_triple_json(out, p.origin);
        fprintf(out, ",\"origin_repaired\":%s}", p.origin_repaired ? "true" : "false");
    }
    fputc(']', out);
}
