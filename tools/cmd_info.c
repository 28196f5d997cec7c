/* c3dtool info: the file summary (c3d_file_info) and its diagnostics. */
#include "cli.h"

#include <inttypes.h>

static const char info_help[] =
    "Usage: c3dtool info FILE... [--json] [--jobs N] [--quiet]\n"
    "\n"
    "Print a summary of FILE, one 'key: value' line each:\n"
    "  processor (intel|dec|mips), storage (integer|float), analog_format\n"
    "  (signed|unsigned), frames, frames_declared, first_frame, last_frame,\n"
    "  point_rate, analog_rate, points, analog_channels, samples_per_frame,\n"
    "  events, force_plates, point_scale (POINT:SCALE), gen_scale\n"
    "  (ANALOG:GEN_SCALE), point_units, diagnostics (their count), then one\n"
    "  'diagnostic: CODE NAME offset N: MESSAGE' line per diagnostic, at\n"
    "  most 10 of one code: the rest are counted in one\n"
    "  'diagnostics_not_shown: CODE NAME N' line per code (--json lists all).\n"
    "Then one line per force plate (FORCE_PLATFORM:USED of them):\n"
    "  'plate: N type T channels C1,... corners X,Y,Z X,Y,Z X,Y,Z X,Y,Z\n"
    "  origin X,Y,Z' (channels 1-based; origin after the sign repair, then\n"
    "  ' origin_repaired' when its z was positive), or 'plate: N unusable:\n"
    "  MESSAGE [PARAMETER]', at most 10 of those: the rest are counted in\n"
    "  one 'plates_not_shown: N unusable' line (--json lists all).\n"
    "For a file with kind lists (POINT:ANGLES, FORCES, MOMENTS, POWERS,\n"
    "  SCALARS, TYPE_GROUPS): 'point_kinds: marker N, angle N, force N,\n"
    "  moment N, power N, scalar N, other N' and 'point_kind_units: angle\n"
    "  deg, ...' (the *_UNITS present).  For a file with subjects\n"
    "  (SUBJECTS:NAMES): 'subjects: N', per subject 'subject: N NAME',\n"
    "  'subject_prefix: N PREFIX', 'subject_points: N P', then\n"
    "  'points_without_subject: P'.\n"
    "\n"
    "  --json   one JSON object with the same keys; \"diagnostics\" is an\n"
    "           array of {\"code\", \"name\", \"offset\", \"message\"};\n"
    "           \"plates\" an array of {\"plate\", \"type\", \"channels\",\n"
    "           \"corners\", \"origin\", \"origin_repaired\"} or {\"plate\",\n"
    "           \"error\", \"param\"}; \"point_kinds\" and\n"
    "           \"point_kind_units\" objects, \"subjects\" an array of\n"
    "           {\"name\", \"prefix\", \"points\"} and\n"
    "           \"points_without_subject\", under the same rules.\n"
    "  --jobs N  with several files, read N at a time (the output keeps\n"
    "            the files' order).\n"
    "  --quiet   no progress bar (one is shown on stderr over several files\n"
    "            when stderr is a terminal).\n"
    "With several files each file's lines start with 'file: PATH' (text),\n"
    "or each file is one JSON object on its own line whose first member is\n"
    "\"file\".  The exit status is 1 if any file could not be read.\n";

static const cli_option info_options[] = {{"--json", 0}, {"--jobs", 1}, {"--quiet", 0}};

/* The library's stable name, in lower case (the output contract). */
static const char *diag_name(c3d_diagnostic_code code, char *buf, size_t cap)
{
    const char *name = c3d_diagnostic_name(code);
    size_t i = 0;
    for (; name[i] && i + 1 < cap; i++)
        buf[i] = (char)(name[i] >= 'A' && name[i] <= 'Z' ? name[i] + 32 : name[i]);
    buf[i] = '\0';
    return buf;
}

static const char *format_name(c3d_analog_format f)
{
    return f == C3D_ANALOG_UNSIGNED ? "unsigned" : "signed";
}

/* The summary as (key, kind, value) rows so text and JSON stay in step. */
enum field_kind { F_STRING, F_UINT, F_REAL };
typedef struct info_field {
    const char *key;
    enum field_kind kind;
    const char *s;
    uint64_t u;
    double d;
} info_field;

#define NFIELDS 18

static void fill_fields(const c3d_file *file, const c3d_info *in, info_field f[NFIELDS])
{
    size_t n = 0;
#define FS(k, v) (f[n].key = (k), f[n].kind = F_STRING, f[n].s = (v), n++)
#define FU(k, v) (f[n].key = (k), f[n].kind = F_UINT, f[n].u = (v), n++)
#define FD(k, v) (f[n].key = (k), f[n].kind = F_REAL, f[n].d = (v), n++)
    FS("processor", c3d_processor_name(in->processor));
    FS("storage", c3d_storage_name(in->storage));
    FS("analog_format", format_name(in->analog_format));
    FU("frames", in->frames);
    FU("frames_declared", in->frames_declared);
    FU("first_frame", in->first_frame);
    FU("last_frame", in->last_frame);
    FD("point_rate", in->point_rate);
    FD("analog_rate", in->analog_rate);
    FU("points", in->points);
    FU("analog_channels", in->analog_channels);
    FU("samples_per_frame", in->samples_per_frame);
    FU("events", in->events);
    FU("force_plates", in->force_plates);
    FD("point_scale", in->point_scale);
    FD("gen_scale", in->gen_scale);
    FS("point_units", c3d_kind_units(file, C3D_KIND_MARKER));
    FU("diagnostics", c3d_diagnostic_count(file));
#undef FS
#undef FU
#undef FD
}

/* Text output shows at most this many diagnostics of one code, then one
 * 'diagnostics_not_shown: CODE NAME N' line (a 43 KB file can carry tens of
 * thousands of them); --json lists them all. */
#define DIAGS_SHOWN_PER_CODE 10u
#define DIAG_CODES           64

static void print_diagnostics_text(FILE *out, const c3d_file *file)
{
    size_t i, n = c3d_diagnostic_count(file), seen[DIAG_CODES] = {0};
    int code;
    for (i = 0; i < n; i++) {
        c3d_diagnostic d;
        char name[32];
        if (c3d_diagnostic_at(file, i, &d) != C3D_OK) continue;
        code = (int)d.code >= 0 && (int)d.code < DIAG_CODES ? (int)d.code : 0;
        if (seen[code]++ >= DIAGS_SHOWN_PER_CODE) continue;
        fprintf(out, "diagnostic: %d %s offset %" PRIu64 ": ", (int)d.code,
                diag_name(d.code, name, sizeof name), d.offset);
        text_one_line(out, d.message);
        fputc('\n', out);
    }
    for (code = 0; code < DIAG_CODES; code++) {
        char name[32];
        if (seen[code] > DIAGS_SHOWN_PER_CODE)
            fprintf(out, "diagnostics_not_shown: %d %s %zu\n", code,
                    diag_name((c3d_diagnostic_code)code, name, sizeof name),
                    seen[code] - DIAGS_SHOWN_PER_CODE);
    }
}

static void print_text(FILE *out, const c3d_file *file, const info_field *f, const char *path)
{
    size_t i;
    if (path != NULL) cli_file_heading(out, path);
    for (i = 0; i < NFIELDS; i++) {
        fprintf(out, "%s: ", f[i].key);
        if (f[i].kind == F_STRING)
            text_one_line(out, f[i].s);
        else if (f[i].kind == F_UINT)
            fprintf(out, "%" PRIu64, f[i].u);
        else
            text_number(out, f[i].d);
        fputc('\n', out);
    }
    print_diagnostics_text(out, file);
    cli_plates_text(out, file);
    cli_rotations_text(out, file);
    cli_kinds_text(out, file);
}

static void print_json(FILE *out, const c3d_file *file, const info_field *f, const char *path)
{
    size_t i, n = c3d_diagnostic_count(file), written = 0;
    fputc('{', out);
    if (path != NULL) {
        json_string(out, "file");
        fputc(':', out);
        json_string(out, path);
        fputc(',', out);
    }
    for (i = 0; i + 1 < NFIELDS; i++) { /* the last field is the array */
        json_string(out, f[i].key);
        fputc(':', out);
        if (f[i].kind == F_STRING)
            json_string(out, f[i].s);
        else if (f[i].kind == F_UINT)
            fprintf(out, "%" PRIu64, f[i].u);
        else
            json_number(out, f[i].d);
        fputc(',', out);
    }
    fputs("\"diagnostics\":[", out);
    for (i = 0; i < n; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(file, i, &d) != C3D_OK) continue;
        if (written++ > 0) fputc(',', out);
        char name[32];
        fprintf(out, "{\"code\":%d,\"name\":", (int)d.code);
        json_string(out, diag_name(d.code, name, sizeof name));
        fprintf(out, ",\"offset\":%" PRIu64 ",\"message\":", d.offset);
        json_string(out, d.message);
        fputc('}', out);
    }
    fputc(']', out);
    cli_plates_json(out, file);
    cli_rotations_json(out, file);
    cli_kinds_json(out, file);
    fputs("}\n", out);
}

static int info_file(const char *path, FILE *out, void *vctx)
{
    const cli_batch *ctx = vctx;
    c3d_file *file;
    c3d_info info;
    c3d_status st;
    info_field fields[NFIELDS];

    /* the warning line of a repaired file sends the user here (c3dtool
     * info FILE lists them), so the repairs found in the data values are
     * listed too: a scan of the data section, which keeps no array */
    if (cli_open_with(ctx->reading, path, C3D_OPEN_PARAMS_ONLY | C3D_OPEN_SCAN_DATA,
                      c3d_pool_allocator(ctx->pool), &file) != CLI_OK)
        return CLI_FAIL;
    st = c3d_file_info(file, &info);
    if (st != C3D_OK) {
        c3d_close(file);
        return cli_file_error(path, 0, "%s", c3d_strerror(st));
    }
    fill_fields(file, &info, fields);
    if (ctx->json)
        print_json(out, file, fields, ctx->several ? path : NULL);
    else
        print_text(out, file, fields, ctx->several ? path : NULL);
    c3d_close(file);
    return CLI_OK;
}

static int run_info(const cli_parsed *args, FILE *out)
{
    return cli_each_file(args, info_file, out, "info", 1);
}

const cli_command cmd_info = {"info",
                              "summary: encoding, counts, rates, scales, diagnostics",
                              info_help,
                              info_options,
                              sizeof info_options / sizeof info_options[0],
                              1,
                              CLI_UNLIMITED,
                              run_info};
