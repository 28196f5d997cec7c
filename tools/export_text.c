/* c3dtool export: what the text writers share (axes, units). */
#define _POSIX_C_SOURCE 200809L /* fdopen, fsync */
#include "export_text.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

void export_rotate(const export_request *req, const double v[3], double out[3])
{
    int i;
    for (i = 0; i < 3; i++)
        out[i] = req->axes[i][0] * v[0] + req->axes[i][1] * v[1] + req->axes[i][2] * v[2];
}

/* Metres per `unit`, by the library's length table (c3d_unit_factor), so
 * that --units and the library's SI outputs agree; 0 when not a length. */
int export_unit_metres(const char *unit, double *metres)
{
    return unit != NULL && c3d_unit_factor(C3D_KIND_MARKER, unit, "m", metres) == C3D_OK;
}

/* ---- rows of analog samples and plate outputs -------------------------- */

void export_rows(const export_request *req, const c3d_info *info, export_row_range *out)
{
    uint64_t spf = info->samples_per_frame;
    uint64_t frames = req->frame_end - req->frame_lo;
    out->per_frame = req->per_frame;
    out->origin = req->time_origin;
    if (req->per_frame) {
        out->first = req->frame_lo;
        out->count = frames;
        out->rate = info->point_rate;
        out->number_base = info->first_frame;
    } else {
        out->first = req->frame_lo * spf; /* both below 2^32: no overflow */
        out->count = frames * spf;
        out->rate = info->analog_rate;
        out->number_base = 0;
    }
    if (spf == 0 || info->analog_channels == 0) out->count = 0;
}

double export_row_time(const export_row_range *r, uint64_t row)
{
    return cli_row_time(r->origin, row, r->rate);
}

double export_analog_value(const export_row_range *r, const double *physical, const c3d_info *info,
                           uint64_t row, uint32_t channel)
{
    uint64_t spf = info->samples_per_frame, s;
    double sum = 0.0;
    if (!r->per_frame) return physical[row * info->analog_channels + channel];
    for (s = 0; s < spf; s++) sum += physical[(row * spf + s) * info->analog_channels + channel];
    return sum / (double)spf;
}

int export_plates_open(export_plates *p, const export_request *req, const c3d_info *info)
{
    c3d_force_options base;
    size_t k;
    memset(p, 0, sizeof *p);
    p->req = req;
    export_rows(req, info, &p->rows);
    memset(&base, 0, sizeof base);
    base.size = sizeof base;
    if (req->per_frame) base.flags |= C3D_FORCES_POINT_RATE;
    base.cop_threshold = req->threshold;
    if (cli_plate_set_open(&p->set, req->in_path, req->file, &base, &req->zero, &req->plates) !=
        CLI_OK)
        return CLI_FAIL;
    p->nplates = p->set.count;
    p->number = p->set.index;
    p->options = p->set.options;
    p->plates = malloc((p->nplates + 1u) * sizeof *p->plates);
    p->buf = malloc((p->nplates + 1u) * EXPORT_CHUNK * sizeof *p->buf);
    if (p->plates == NULL || p->buf == NULL) {
        export_plates_free(p);
        return cli_file_error(req->in_path, 0, "out of memory");
    }
    for (k = 0; k < p->nplates; k++) /* usable: checked by the set */
        c3d_plate_at(req->file, p->number[k], &p->plates[k], NULL);
    return CLI_OK;
}

int export_plates_chunk(export_plates *p, uint64_t first, uint64_t n)
{
    size_t k;
    for (k = 0; k < p->nplates; k++) {
        c3d_error err;
        c3d_status st;
        memset(&err, 0, sizeof err);
        st = c3d_plate_forces(p->req->file, p->number[k], &p->options[k], first, n,
                              p->buf + k * EXPORT_CHUNK, &err);
        if (st != C3D_OK) return cli_status_error(p->req->in_path, err.offset, "", st, &err);
    }
    return CLI_OK;
}

void export_plate_load(const export_plates *p, size_t plate, size_t i, export_load *out)
{
    const export_request *req = p->req;
    const c3d_force_sample *s = p->buf + plate * EXPORT_CHUNK + i;
    const double *z = p->plates[plate].axes[2];
    double scaled[3], normal[3];
    int c;

    export_rotate(req, s->force, out->force);
    for (c = 0; c < 3; c++) scaled[c] = s->moment[c] * req->length_factor;
    export_rotate(req, scaled, out->moment);
    out->loaded = !isnan(s->cop[0]);
    for (c = 0; c < 3; c++) scaled[c] = s->cop[c] * req->length_factor;
    export_rotate(req, scaled, out->cop);
    out->free_moment = s->free_moment * req->length_factor;
    /* The free moment acts along the outward normal, -z of the plate
     * (whose z points down into it, docs/forces.md). */
    for (c = 0; c < 3; c++) normal[c] = -z[c] * out->free_moment;
    export_rotate(req, normal, out->torque);
}

void export_plates_free(export_plates *p)
{
    cli_plate_set_free(&p->set);
    free(p->plates);
    free(p->buf);
    p->number = NULL;
    p->options = NULL;
    p->plates = NULL;
    p->buf = NULL;
}

void export_tsv_text(FILE *out, const char *s)
{
    text_clean(out, s, 0); /* tabs, CR and LF become '?' with the controls */
}

const char *export_base_name(const char *path)
{
    const char *slash = strrchr(path, '/');
    return slash ? slash + 1 : path;
}

unsigned char *export_position_flags(const export_request *req)
{
    unsigned char *flags = malloc(req->points.count + 1u);
    c3d_info info;
    size_t npoints = c3d_file_info(req->file, &info) == C3D_OK ? info.points : 0, k;
    /* every point's kind in one pass over the lists (not one pass a point) */
    c3d_kind *kinds = malloc((npoints + 1u) * sizeof *kinds);
    int known;
    if (flags == NULL || kinds == NULL) {
        free(flags);
        free(kinds);
        cli_file_error(req->in_path, 0, "out of memory");
        return NULL;
    }
    known = c3d_point_kinds(req->file, kinds, npoints) == C3D_OK;
    for (k = 0; k < req->points.count; k++)
        /* Model outputs (angles, forces, moments, powers, scalars) are no
         * positions: neither --units nor --rotate applies to them. */
        flags[k] = !known || kinds[req->points.index[k]] == C3D_KIND_MARKER;
    free(kinds);
    return flags;
}

void export_point_value(const export_request *req, const float *p, int position, double out[3])
{
    double lab[3];
    int c;
    if (!position) {
        for (c = 0; c < 3; c++) out[c] = (double)p[c];
        return;
    }
    for (c = 0; c < 3; c++) lab[c] = (double)p[c] * req->length_factor;
    export_rotate(req, lab, out);
}
