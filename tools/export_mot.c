/* c3dtool export to .mot / .sto: an OpenSim storage file.
 *
 * Header: the name line, version=1, nRows=, nColumns= (time included),
 * inDegrees=no, endheader; then a tab-separated table whose first column
 * is time.  By default every force plate's ground reaction with the column
 * names of OpenSim's example gait files (subject01_walk1_grf.mot): for each
 * plate ground_force_vx vy vz and ground_force_px py pz, then for each
 * plate ground_torque_x y z; the first plate unprefixed, the next "1_",
 * "2_", ...  With --analog the selected channels' physical values. */
#include "export_text.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>

/* "" for the first plate, "1_" for the second, ... as OpenSim's examples. */
static void plate_prefix(FILE *out, size_t plate)
{
    if (plate > 0) fprintf(out, "%zu_", plate);
}

static void write_header(FILE *out, const export_request *req, uint64_t rows, uint64_t columns)
{
    export_tsv_text(out, export_base_name(req->out_path));
    fprintf(out, "\nversion=1\nnRows=%" PRIu64 "\nnColumns=%" PRIu64 "\ninDegrees=no\nendheader\n",
            rows, columns);
}

/* OpenSim reads numbers with strtod: NaN is spelled out, never an empty
 * cell (its reader would shift the columns). */
static void put_value(FILE *out, double v)
{
    if (isnan(v))
        fputs("\tNaN", out);
    else {
        fputc('\t', out);
        cli_put_number(out, v);
    }
}

static void write_force_labels(FILE *out, size_t nplates)
{
    static const char *const force[6] = {"vx", "vy", "vz", "px", "py", "pz"};
    static const char *const torque[3] = {"x", "y", "z"};
    size_t k;
    int c;
    fputs("time", out);
    for (k = 0; k < nplates; k++)
        for (c = 0; c < 6; c++) {
            fputc('\t', out);
            plate_prefix(out, k);
            fprintf(out, "ground_force_%s", force[c]);
        }
    for (k = 0; k < nplates; k++)
        for (c = 0; c < 3; c++) {
            fputc('\t', out);
            plate_prefix(out, k);
            fprintf(out, "ground_torque_%s", torque[c]);
        }
    fputc('\n', out);
}

/* While a plate is unloaded (normal force below the library's threshold)
 * its CoP is undefined: force, point and torque are written as 0, the
 * usual "no contact" row, because OpenSim splines every column and one NaN
 * would spoil a whole inverse-dynamics run. */
static void write_force_chunk(FILE *out, const export_plates *p, uint64_t first, uint64_t n,
                              export_load *loads)
{
    uint64_t i;
    size_t k;
    int c;
    for (i = 0; i < n; i++) {
        cli_put_number(out, export_row_time(&p->rows, first + i));
        for (k = 0; k < p->nplates; k++) {
            const export_load *l = &loads[k];
            export_plate_load(p, k, (size_t)i, &loads[k]);
            for (c = 0; c < 3; c++) put_value(out, l->loaded ? l->force[c] : 0.0);
            for (c = 0; c < 3; c++) put_value(out, l->loaded ? l->cop[c] : 0.0);
        }
        for (k = 0; k < p->nplates; k++) /* torques after every plate's forces */
            for (c = 0; c < 3; c++) put_value(out, loads[k].loaded ? loads[k].torque[c] : 0.0);
        fputc('\n', out);
    }
}

static int export_forces(const export_request *req, const c3d_info *info)
{
    export_plates p;
    cli_output o;
    export_load *loads;
    uint64_t first, end;
    int rc;

    if (c3d_plate_count(req->file) == 0)
        return cli_file_error(req->in_path, cli_param_offset(req->file, "FORCE_PLATFORM:USED"),
                              "no force plates (FORCE_PLATFORM:USED is 0); "
                              "--analog exports analog channels");
    if (export_plates_open(&p, req, info) != CLI_OK) return CLI_FAIL;
    loads = malloc((p.nplates ? p.nplates : 1) * sizeof *loads); /* one row's, each computed once */
    if (loads == NULL) {
        export_plates_free(&p);
        return cli_file_error(req->in_path, 0, "out of memory");
    }
    if (cli_output_open(&o, req->out_path, req->save_flags) != CLI_OK) {
        free(loads);
        export_plates_free(&p);
        return CLI_FAIL;
    }
    write_header(o.fp, req, p.rows.count, 1u + 9u * (uint64_t)p.nplates);
    write_force_labels(o.fp, p.nplates);
    rc = CLI_OK;
    end = p.rows.first + p.rows.count;
    for (first = p.rows.first; first < end && rc == CLI_OK; first += EXPORT_CHUNK) {
        uint64_t n = end - first < EXPORT_CHUNK ? end - first : EXPORT_CHUNK;
        rc = export_plates_chunk(&p, first, n);
        if (rc == CLI_OK) write_force_chunk(o.fp, &p, first, n, loads);
    }
    free(loads);
    export_plates_free(&p);
    if (rc != CLI_OK) {
        cli_output_abort(&o);
        return rc;
    }
    return cli_output_commit(&o);
}

static int export_analog(const export_request *req, const c3d_info *info)
{
    const double *physical = c3d_analog_physical(req->file);
    export_row_range r;
    cli_output o;
    uint64_t row;
    size_t k;

    export_rows(req, info, &r);
    if (physical == NULL && r.count > 0 && req->channels.count > 0)
        return cli_file_error(req->in_path, 0, "no analog data");
    if (cli_output_open(&o, req->out_path, req->save_flags) != CLI_OK) return CLI_FAIL;
    write_header(o.fp, req, r.count, 1u + (uint64_t)req->channels.count);
    fputs("time", o.fp);
    for (k = 0; k < req->channels.count; k++) {
        fputc('\t', o.fp);
        export_tsv_text(o.fp, c3d_analog_label(req->file, req->channels.index[k]));
    }
    fputc('\n', o.fp);
    for (row = r.first; row < r.first + r.count; row++) {
        cli_put_number(o.fp, export_row_time(&r, row));
        for (k = 0; k < req->channels.count; k++)
            put_value(o.fp, export_analog_value(&r, physical, info, row, req->channels.index[k]));
        fputc('\n', o.fp);
    }
    return cli_output_commit(&o);
}

int export_mot(const export_request *req)
{
    c3d_info info;
    double rate;

    if (c3d_file_info(req->file, &info) != C3D_OK)
        return cli_file_error(req->in_path, 0, "cannot read the file summary");
    rate = req->per_frame ? info.point_rate : info.analog_rate;
    if (!(rate > 0.0) || !isfinite(rate))
        return cli_file_error(
            req->in_path,
            cli_param_offset(req->file, req->per_frame ? "POINT:RATE" : "ANALOG:RATE"),
            "%s is %g: a storage file needs a positive rate for its time column",
            req->per_frame ? "POINT:RATE" : "ANALOG:RATE", rate);
    return req->analog ? export_analog(req, &info) : export_forces(req, &info);
}
