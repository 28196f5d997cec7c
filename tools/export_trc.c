/* c3dtool export to .trc: the OpenSim / SIMM marker file (PathFileType 4).
 *
 * The layout is the one OpenSim's TRCFileAdapter reads: three header
 * lines (the type line, the eight metadata keys, their values), the label
 * line (Frame#, Time, each marker name followed by two empty cells), the
 * X1 Y1 Z1 ... line, a blank line, then one tab-separated row per frame.
 * Every cell is followed by a tab, as OpenSim writes its own files: its
 * reader drops one trailing empty field, so a row whose last marker is
 * missing still has all its cells. */
#include "export_text.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void write_header(FILE *out, const export_request *req, const c3d_info *info)
{
    size_t k;
    uint64_t rows = req->frame_end - req->frame_lo;

    fputs("PathFileType\t4\t(X/Y/Z)\t", out);
    export_tsv_text(out, export_base_name(req->out_path));
    fputs("\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\t"
          "OrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
          out);
    /* OrigDataStartFrame: the Frame# of the first row, so that OpenSim's
     * t = (frame - OrigDataStartFrame) / DataRate holds for a whole file. */
    cli_put_number(out, info->point_rate);
    fputc('\t', out);
    cli_put_number(out, info->point_rate);
    fprintf(out, "\t%" PRIu64 "\t%zu\t", rows, req->points.count);
    export_tsv_text(out, req->length_unit);
    fputc('\t', out);
    cli_put_number(out, info->point_rate);
    fprintf(out, "\t%" PRIu64 "\t%" PRIu32 "\n", (uint64_t)info->first_frame + req->frame_lo,
            info->frames);
    fputs("Frame#\tTime\t", out);
    for (k = 0; k < req->points.count; k++) {
        export_tsv_text(out, c3d_point_label(req->file, req->points.index[k]));
        fputs("\t\t\t", out);
    }
    fputs("\n\t\t", out);
    for (k = 0; k < req->points.count; k++)
        fprintf(out, "X%zu\tY%zu\tZ%zu\t", k + 1u, k + 1u, k + 1u);
    fputs("\n\n", out);
}

static void write_rows(FILE *out, const export_request *req, const c3d_info *info, const float *xyz,
                       const unsigned char *position)
{
    uint64_t row;
    size_t k;
    for (row = req->frame_lo; row < req->frame_end; row++) {
        fprintf(out, "%" PRIu64 "\t", (uint64_t)info->first_frame + row);
        cli_put_number(out, cli_row_time(req->time_origin, row, info->point_rate));
        fputc('\t', out);
        for (k = 0; k < req->points.count; k++) {
            const float *p = xyz + (row * info->points + req->points.index[k]) * 3u;
            double v[3];
            if (isnan(p[0]) || isnan(p[1]) || isnan(p[2])) {
                fputs("\t\t\t", out); /* invalid: three empty cells */
                continue;
            }
            export_point_value(req, p, position[k], v);
            for (int c = 0; c < 3; c++) {
                cli_put_number(out, v[c]);
                fputc('\t', out);
            }
        }
        fputc('\n', out);
    }
}

int export_trc(const export_request *req)
{
    c3d_info info;
    const float *xyz;
    unsigned char *position;
    cli_output o;

    if (c3d_file_info(req->file, &info) != C3D_OK)
        return cli_file_error(req->in_path, 0, "cannot read the file summary");
    if (!(info.point_rate > 0.0) || !isfinite(info.point_rate))
        return cli_file_error(req->in_path, cli_param_offset(req->file, "POINT:RATE"),
                              "POINT:RATE is %g: a TRC file needs a positive frame rate",
                              info.point_rate);
    xyz = c3d_points(req->file);
    if (xyz == NULL && req->points.count > 0 && req->frame_end > req->frame_lo)
        return cli_file_error(req->in_path, 0, "no point data");
    position = export_position_flags(req);
    if (position == NULL) return CLI_FAIL;
    if (cli_output_open(&o, req->out_path, req->save_flags) != CLI_OK) {
        free(position);
        return CLI_FAIL;
    }
    write_header(o.fp, req, &info);
    write_rows(o.fp, req, &info, xyz, position); /* xyz is only read for selected points */
    free(position);
    return cli_output_commit(&o);
}
