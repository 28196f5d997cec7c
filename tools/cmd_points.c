/* c3dtool points: 3D point data as CSV. */
#include "cli.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char points_help[] =
    "Usage: c3dtool points FILE [--layout wide|long] [--frames A:B]\n"
    "                           [--points L1,L2,...] [--kind KIND]\n"
    "                           [--subject NAME] [--strip-prefix]\n"
    "\n"
    "Write the 3D point data as CSV on stdout.\n"
    "  wide (default): frame,time,<label>_X,<label>_Y,<label>_Z,...\n"
    "                  invalid points have empty cells.\n"
    "  long:           frame,point,label,x,y,z,residual,cameras\n"
    "                  one row per frame and point; point counts from 1;\n"
    "                  invalid points have empty x,y,z and residual -1;\n"
    "                  cameras is the camera mask (bit k = camera k+1).\n"
    "frame is the file's own frame number; time = (frame - 1) / point_rate\n"
    "in seconds, the base of EVENT:TIMES (--time trial: (frame -\n"
    "first_frame) / point_rate).\n"
    "\n"
    "  --frames A:B        frames A to B inclusive, in the file's numbering;\n"
    "                      A: and :B leave one end open, A alone is A:A.\n"
    "                      A range with none of the file's frames is an\n"
    "                      error.\n"
    "  --points L1,L2,...  only these points, in this order, each a label\n"
    "                      (case-insensitive) or a 1-based index.\n"
    "  --kind KIND         only points of this kind: marker, angle, force,\n"
    "                      moment, power, scalar or other (POINT:ANGLES,\n"
    "                      FORCES, MOMENTS, POWERS, SCALARS, TYPE_GROUPS;\n"
    "                      points in no list are markers).\n"
    "  --subject NAME      only points of this subject (SUBJECTS:NAMES,\n"
    "                      case-insensitive; '' for points of no subject).\n"
    "  --strip-prefix      labels without their subject's prefix\n"
    "                      (SUBJECTS:LABEL_PREFIXES): Bob:LASI prints LASI.\n"
    "--kind and --subject keep the matching points of the --points list\n"
    "(or of all points), in that order.\n";

static const cli_option points_options[] = {{"--layout", 1},  {"--frames", 1},
                                            {"--points", 1},  {"--kind", 1},
                                            {"--subject", 1}, {"--strip-prefix", 0}};

/* The label a column or row shows: in full, or without its prefix
 * (strip: every point's prefix length, from c3d_point_subjects). */
static const char *shown_label(const c3d_file *file, uint32_t point, const size_t *strip)
{
    const char *label = c3d_point_label(file, point);
    return strip != NULL && label != NULL ? label + strip[point] : label;
}

static const char *subject_name_at(const void *file, size_t i)
{
    return c3d_subject_name(file, i);
}

/* "no subject 'NAME' (SUBJECTS:NAMES); did you mean Matt?" */
static int no_subject(const c3d_file *file, const char *path, const char *subject)
{
    char hint[CLI_HINT_MAX];
    cli_suggest(subject, c3d_subject_count(file), subject_name_at, file, hint, sizeof hint);
    return cli_error(path, "no subject '%s' (SUBJECTS:NAMES)%s", subject, hint);
}

/* --kind / --subject: keeps the selected points that match, in order.
 * kind C3D_KIND_ANY and subject NULL keep everything. */
static int filter_points(const c3d_file *file, const char *path, c3d_kind kind, const char *subject,
                         cli_selection *sel)
{
    size_t i, kept = 0;
    long want = -1;
    c3d_kind *kinds;
    long *of;
    c3d_info info;

    if (kind == C3D_KIND_ANY && subject == NULL) return 0;
    if (subject != NULL && subject[0] != '\0' && (want = c3d_subject_index(file, subject)) < 0)
        return no_subject(file, path, subject);
    c3d_file_info(file, &info);
    kinds = malloc(((size_t)info.points + 1u) * sizeof *kinds);
    of = malloc(((size_t)info.points + 1u) * sizeof *of);
    if (kinds == NULL || of == NULL || c3d_point_kinds(file, kinds, info.points) != C3D_OK ||
        c3d_point_subjects(file, of, NULL, info.points) != C3D_OK) {
        free(kinds);
        free(of);
        return cli_file_error(path, 0, "out of memory");
    }
    for (i = 0; i < sel->count; i++) {
        uint32_t p = sel->index[i];
        if (kind != C3D_KIND_ANY && kinds[p] != kind) continue;
        if (subject != NULL && of[p] != want) continue;
        sel->index[kept++] = p;
    }
    sel->count = kept;
    free(kinds);
    free(of);
    return 0;
}

typedef struct point_view {
    const float *xyz;
    const float *residual;
    const uint8_t *cameras;
    uint32_t npoints;
} point_view;

static void write_wide(FILE *out, const c3d_file *file, const point_view *v,
                       const cli_selection *sel, uint32_t first_frame, double rate, double origin,
                       uint64_t row_lo, uint64_t row_end, const size_t *strip)
{
    uint64_t row;
    size_t k;
    fputs("frame,time", out);
    for (k = 0; k < sel->count; k++) {
        const char *label = shown_label(file, sel->index[k], strip);
        csv_xyz_fields(out, label);
    }
    fputc('\n', out);
    for (row = row_lo; row < row_end; row++) {
        fprintf(out, "%" PRIu64 ",", (uint64_t)first_frame + row);
        csv_number(out, cli_row_time(origin, row, rate));
        for (k = 0; k < sel->count; k++) {
            const float *p = v->xyz + (row * v->npoints + sel->index[k]) * 3u;
            int c;
            for (c = 0; c < 3; c++) {
                fputc(',', out);
                csv_number(out, (double)p[c]);
            }
        }
        fputc('\n', out);
    }
}

static void write_long(FILE *out, const c3d_file *file, const point_view *v,
                       const cli_selection *sel, uint32_t first_frame, uint64_t row_lo,
                       uint64_t row_end, const size_t *strip)
{
    uint64_t row;
    size_t k;
    fputs("frame,point,label,x,y,z,residual,cameras\n", out);
    for (row = row_lo; row < row_end; row++) {
        for (k = 0; k < sel->count; k++) {
            uint64_t at = row * v->npoints + sel->index[k];
            const float *p = v->xyz + at * 3u;
            int c;
            fprintf(out, "%" PRIu64 ",%" PRIu32 ",", (uint64_t)first_frame + row,
                    sel->index[k] + 1u);
            csv_field(out, shown_label(file, sel->index[k], strip), NULL);
            for (c = 0; c < 3; c++) {
                fputc(',', out);
                csv_number(out, (double)p[c]);
            }
            fputc(',', out);
            csv_number(out, (double)v->residual[at]);
            fprintf(out, ",%u\n", (unsigned)v->cameras[at]);
        }
    }
}

/* A selection of no point is an error, with its reason. */
static int no_point_selected(const char *path, const c3d_info *info, const char *kind,
                             const char *subject)
{
    if (info->points == 0)
        return cli_error(path, "no point to write: the file has none (POINT:USED is 0)");
    return cli_error(path, "no point selected: none is%s%s%s%s%s", kind ? " of kind " : "",
                     kind ? kind : "", kind && subject ? " and" : "", subject ? " of subject " : "",
                     subject ? (subject[0] ? subject : "'' (no subject)") : "");
}

static int run_points(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *layout = cli_value(args, "--layout");
    const char *frames = cli_value(args, "--frames");
    const char *list = cli_value(args, "--points");
    const char *kind_name = cli_value(args, "--kind");
    const char *subject = cli_value(args, "--subject");
    int strip = cli_value(args, "--strip-prefix") != NULL;
    c3d_kind kind = C3D_KIND_ANY;
    uint64_t lo = 0, hi = UINT64_MAX, row_lo, row_end;
    int wide, rc;
    c3d_file *file;
    c3d_info info;
    cli_selection sel;
    point_view view;
    size_t *prefix_len = NULL;

    if (cli_layout(layout, &wide) != CLI_OK) return CLI_USAGE;
    if (frames != NULL && cli_parse_frames(frames, &lo, &hi) != 0)
        return cli_usage_error("--frames wants A:B with A <= B, not '%s'", frames);
    if (kind_name != NULL && c3d_kind_from_name(kind_name, &kind) != C3D_OK)
        return cli_usage_error("--kind wants marker, angle, force, moment, power, "
                               "scalar or other, not '%s'",
                               kind_name);
    if (cli_open_info(&args->reading, path, 0, &file, &info) != CLI_OK) return CLI_FAIL;
    view.xyz = c3d_points(file);
    view.residual = c3d_residuals(file);
    view.cameras = c3d_cameras(file);
    view.npoints = info.points;
    if (info.frames > 0 && info.points > 0 &&
        (view.xyz == NULL || view.residual == NULL || view.cameras == NULL)) {
        c3d_close(file);
        return cli_file_error(path, 0, "no point data");
    }
    rc = cli_select(file, path, list, info.points, "point", c3d_point_index, "POINT:LABELS", &sel);
    if (rc == 0 && (rc = filter_points(file, path, kind, subject, &sel)) != 0)
        cli_selection_free(&sel);
    if (rc == 0 && strip) {
        prefix_len = malloc(((size_t)info.points + 1u) * sizeof *prefix_len);
        if (prefix_len == NULL ||
            c3d_point_subjects(file, NULL, prefix_len, info.points) != C3D_OK) {
            cli_selection_free(&sel);
            rc = cli_file_error(path, 0, "out of memory");
        }
    }
    if (rc != 0) {
        free(prefix_len);
        c3d_close(file);
        return rc;
    }
    /* Rows [row_lo, row_end) are the frames of [lo, hi] the file holds. */
    row_lo = lo > info.first_frame ? lo - info.first_frame : 0;
    row_end = info.frames;
    if (hi < info.first_frame)
        row_end = 0;
    else if (hi - info.first_frame < row_end) /* no +1 before comparing: hi may be UINT64_MAX */
        row_end = hi - info.first_frame + 1u;
    if (row_lo > row_end) row_lo = row_end;
    rc = CLI_OK;
    if (sel.count == 0)
        rc = no_point_selected(path, &info, kind_name, subject);
    else if (row_lo == row_end)
        rc = cli_no_frame(path, frames, "frame", info.first_frame, info.frames);
    if (rc != CLI_OK) {
        cli_selection_free(&sel);
        c3d_close(file);
        return rc;
    }
    if (wide)
        write_wide(out, file, &view, &sel, info.first_frame, info.point_rate,
                   cli_time_origin(&args->reading, file), row_lo, row_end, prefix_len);
    else
        write_long(out, file, &view, &sel, info.first_frame, row_lo, row_end, prefix_len);
    free(prefix_len);
    cli_selection_free(&sel);
    c3d_close(file);
    return CLI_OK;
}

const cli_command cmd_points = {"points",
                                "3D point data as CSV (wide or long layout)",
                                points_help,
                                points_options,
                                sizeof points_options / sizeof points_options[0],
                                1,
                                1,
                                run_points};

/* ---- c3dtool info's kind and subject entries ------------------------- */

static int has_kind_lists(const c3d_file *file)
{
    static const char *const lists[] = {"POINT:ANGLES", "POINT:FORCES",  "POINT:MOMENTS",
                                        "POINT:POWERS", "POINT:SCALARS", "POINT:TYPE_GROUPS"};
    size_t i;
    for (i = 0; i < sizeof lists / sizeof lists[0]; i++)
        if (c3d_find_param(file, lists[i]) != NULL) return 1;
    return 0;
}

/* Points per kind; 0 when the kinds cannot be computed (out of memory). */
static int count_kinds(const c3d_file *file, size_t per_kind[C3D_KIND_COUNT])
{
    c3d_info info;
    c3d_kind *kinds;
    size_t i;
    memset(per_kind, 0, C3D_KIND_COUNT * sizeof *per_kind);
    c3d_file_info(file, &info);
    kinds = malloc(((size_t)info.points + 1u) * sizeof *kinds);
    if (kinds == NULL || c3d_point_kinds(file, kinds, info.points) != C3D_OK) {
        free(kinds);
        return 0;
    }
    for (i = 0; i < info.points; i++) per_kind[kinds[i]]++;
    free(kinds);
    return 1;
}

/* Points per subject (index count: points of no subject). */
static size_t *count_subjects(const c3d_file *file, size_t count)
{
    c3d_info info;
    size_t i, *n = calloc(count + 1u, sizeof *n);
    long *of;
    if (n == NULL) return NULL;
    c3d_file_info(file, &info);
    of = malloc(((size_t)info.points + 1u) * sizeof *of);
    if (of == NULL || c3d_point_subjects(file, of, NULL, info.points) != C3D_OK) {
        free(of);
        free(n);
        return NULL;
    }
    for (i = 0; i < info.points; i++)
        n[of[i] >= 0 && (size_t)of[i] < count ? (size_t)of[i] : count]++;
    free(of);
    return n;
}

void cli_kinds_text(FILE *out, const c3d_file *file)
{
    size_t per_kind[C3D_KIND_COUNT], s, count = c3d_subject_count(file), *n;
    int k, units = 0;
    if (has_kind_lists(file) && count_kinds(file, per_kind)) {
        fputs("point_kinds:", out);
        for (k = 0; k < C3D_KIND_COUNT; k++)
            fprintf(out, "%s %s %zu", k ? "," : "", c3d_kind_name((c3d_kind)k), per_kind[k]);
        fputc('\n', out);
        for (k = C3D_KIND_ANGLE; k < C3D_KIND_OTHER; k++) {
            const char *u = c3d_kind_units(file, (c3d_kind)k);
            if (u == NULL || u[0] == '\0') continue;
            fputs(units++ ? ", " : "point_kind_units: ", out);
            fprintf(out, "%s ", c3d_kind_name((c3d_kind)k));
            text_one_line(out, u);
        }
        if (units) fputc('\n', out);
    }
    if (count == 0 || (n = count_subjects(file, count)) == NULL) return;
    fprintf(out, "subjects: %zu\n", count);
    for (s = 0; s < count; s++) {
        fprintf(out, "subject: %zu ", s + 1u);
        text_one_line(out, c3d_subject_name(file, s));
        fprintf(out, "\nsubject_prefix: %zu ", s + 1u);
        text_one_line(out, c3d_subject_prefix(file, s));
        fprintf(out, "\nsubject_points: %zu %zu\n", s + 1u, n[s]);
    }
    fprintf(out, "points_without_subject: %zu\n", n[count]);
    free(n);
}

void cli_kinds_json(FILE *out, const c3d_file *file)
{
    size_t per_kind[C3D_KIND_COUNT], s, count = c3d_subject_count(file), *n;
    int k, units = 0;
    if (has_kind_lists(file) && count_kinds(file, per_kind)) {
        fputs(",\"point_kinds\":{", out);
        for (k = 0; k < C3D_KIND_COUNT; k++)
            fprintf(out, "%s\"%s\":%zu", k ? "," : "", c3d_kind_name((c3d_kind)k), per_kind[k]);
        fputs("},\"point_kind_units\":{", out);
        for (k = C3D_KIND_ANGLE; k < C3D_KIND_OTHER; k++) {
            const char *u = c3d_kind_units(file, (c3d_kind)k);
            if (u == NULL || u[0] == '\0') continue;
            fprintf(out, "%s\"%s\":", units++ ? "," : "", c3d_kind_name((c3d_kind)k));
            json_string(out, u);
        }
        fputc('}', out);
    }
    if (count == 0 || (n = count_subjects(file, count)) == NULL) return;
    fputs(",\"subjects\":[", out);
    for (s = 0; s < count; s++) {
        fputs(s ? ",{\"name\":" : "{\"name\":", out);
        json_string(out, c3d_subject_name(file, s));
        fputs(",\"prefix\":", out);
        json_string(out, c3d_subject_prefix(file, s));
        fprintf(out, ",\"points\":%zu}", n[s]);
    }
    fprintf(out, "],\"points_without_subject\":%zu", n[count]);
    free(n);
}
