/* c3dtool export to .csv: the points (the wide layout of c3dtool points),
 * --analog channels, or --forces the plate outputs, with the request's
 * frames, selection, units and axes. */
#include "export_text.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>

static void write_points(FILE *out, const export_request *req, const c3d_info *info,
                         const float *xyz, const unsigned char *position)
{
    uint64_t row;
    size_t k;
    fputs("frame,time", out);
    for (k = 0; k < req->points.count; k++) {
        const char *label = c3d_point_label(req->file, req->points.index[k]);
        csv_xyz_fields(out, label);
    }
    fputc('\n', out);
    for (row = req->frame_lo; row < req->frame_end; row++) {
        fprintf(out, "%" PRIu64 ",", (uint64_t)info->first_frame + row);
        csv_number(out, cli_row_time(req->time_origin, row, info->point_rate));
        for (k = 0; k < req->points.count; k++) {
            const float *p = xyz + (row * info->points + req->points.index[k]) * 3u;
            double v[3];
            int c;
            export_point_value(req, p, position[k], v); /* NaN stays NaN: an empty cell */
            for (c = 0; c < 3; c++) {
                fputc(',', out);
                csv_number(out, v[c]);
            }
        }
        fputc('\n', out);
    }
}

static void write_analog(FILE *out, const export_request *req, const c3d_info *info,
                         const double *physical)
{
    export_row_range r;
    uint64_t row;
    size_t k;
    export_rows(req, info, &r);
    fputs(r.per_frame ? "frame,time" : "sample,time", out);
    for (k = 0; k < req->channels.count; k++) {
        fputc(',', out);
        csv_field(out, c3d_analog_label(req->file, req->channels.index[k]), NULL);
    }
    fputc('\n', out);
    for (row = r.first; row < r.first + r.count; row++) {
        fprintf(out, "%" PRIu64 ",", r.number_base + row);
        csv_number(out, export_row_time(&r, row));
        for (k = 0; k < req->channels.count; k++) {
            fputc(',', out);
            csv_number(out, export_analog_value(&r, physical, info, row, req->channels.index[k]));
        }
        fputc('\n', out);
    }
}

#define NFORCE_COLUMNS 10
static const char *const force_columns[NFORCE_COLUMNS] = {"fx", "fy",   "fz",   "mx",   "my",
                                                          "mz", "copx", "copy", "copz", "tz"};

static void write_force_chunk(FILE *out, const export_plates *p, uint64_t first, uint64_t n)
{
    uint64_t i;
    size_t k;
    int c;
    for (i = 0; i < n; i++) {
        fprintf(out, "%" PRIu64 ",", p->rows.number_base + first + i);
        csv_number(out, export_row_time(&p->rows, first + i));
        for (k = 0; k < p->nplates; k++) {
            export_load l;
            double v[NFORCE_COLUMNS];
            export_plate_load(p, k, (size_t)i, &l);
            for (c = 0; c < 3; c++) {
                v[c] = l.force[c];
                v[3 + c] = l.moment[c];
                v[6 + c] = l.loaded ? l.cop[c] : NAN;
            }
            v[9] = l.loaded ? l.free_moment : NAN;
            for (c = 0; c < NFORCE_COLUMNS; c++) {
                fputc(',', out);
                csv_number(out, v[c]);
            }
        }
        fputc('\n', out);
    }
}

static int write_forces(cli_output *o, const export_request *req, const c3d_info *info)
{
    export_plates p;
    uint64_t first, end;
    size_t k;
    int c, rc = CLI_OK;

    if (export_plates_open(&p, req, info) != CLI_OK) return CLI_FAIL;
    fputs(p.rows.per_frame ? "frame,time" : "sample,time", o->fp);
    for (k = 0; k < p.nplates; k++)
        for (c = 0; c < NFORCE_COLUMNS; c++)
            fprintf(o->fp, ",FP%u_%s", (unsigned)p.number[k] + 1u, force_columns[c]);
    fputc('\n', o->fp);
    end = p.rows.first + p.rows.count;
    if (p.nplates == 0) end = p.rows.first;
    for (first = p.rows.first; first < end && rc == CLI_OK; first += EXPORT_CHUNK) {
        uint64_t n = end - first < EXPORT_CHUNK ? end - first : EXPORT_CHUNK;
        rc = export_plates_chunk(&p, first, n);
        if (rc == CLI_OK) write_force_chunk(o->fp, &p, first, n);
    }
    export_plates_free(&p);
    return rc;
}

int export_csv(const export_request *req)
{
    c3d_info info;
    cli_output o;
    const float *xyz;
    const double *physical;
    int rc = CLI_OK;

    if (c3d_file_info(req->file, &info) != C3D_OK)
        return cli_file_error(req->in_path, 0, "cannot read the file summary");
    xyz = c3d_points(req->file);
    physical = c3d_analog_physical(req->file);
    if (!req->analog && !req->forces && xyz == NULL && req->points.count > 0 &&
        req->frame_end > req->frame_lo)
        return cli_file_error(req->in_path, 0, "no point data");
    if (req->analog && physical == NULL && req->channels.count > 0 &&
        req->frame_end > req->frame_lo && info.samples_per_frame > 0)
        return cli_file_error(req->in_path, 0, "no analog data");
    if (cli_output_open(&o, req->out_path, req->save_flags) != CLI_OK) return CLI_FAIL;
    if (req->forces)
        rc = write_forces(&o, req, &info);
    else if (req->analog)
        write_analog(o.fp, req, &info, physical);
    else {
        unsigned char *position = export_position_flags(req);
        if (position == NULL)
            rc = CLI_FAIL;
        else
            write_points(o.fp, req, &info, xyz, position);
        free(position);
    }
    if (rc != CLI_OK) {
        cli_output_abort(&o);
        return rc;
    }
    return cli_output_commit(&o);
}
