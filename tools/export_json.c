/* c3dtool export to .json: the file's summary, what the export selected,
 * every group and parameter with its values, and the events. */
#include "export_text.h"

#include <inttypes.h>

static void write_metadata(FILE *out, const export_request *req, const c3d_info *info)
{
    const char *units = c3d_kind_units(req->file, C3D_KIND_MARKER);
    fputs("\"metadata\":{\"processor\":", out);
    json_string(out, c3d_processor_name(info->processor));
    fputs(",\"storage\":", out);
    json_string(out, c3d_storage_name(info->storage));
    fprintf(out,
            ",\"frames\":%" PRIu32 ",\"first_frame\":%" PRIu32 ",\"last_frame\":%" PRIu32
            ",\"point_rate\":",
            info->frames, info->first_frame, info->last_frame);
    json_number(out, info->point_rate);
    fputs(",\"analog_rate\":", out);
    json_number(out, info->analog_rate);
    fprintf(out,
            ",\"points\":%" PRIu32 ",\"analog_channels\":%" PRIu32 ",\"samples_per_frame\":%" PRIu32
            ",\"force_plates\":%" PRIu32 ",\"events\":%zu,\"point_units\":",
            info->points, info->analog_channels, info->samples_per_frame, info->force_plates,
            c3d_event_count(req->file));
    json_string(out, units);
    fputs(",\"point_scale\":", out);
    json_number(out, info->point_scale);
    fputs(",\"gen_scale\":", out);
    json_number(out, info->gen_scale);
    fputc('}', out);
}

static void write_selection(FILE *out, const export_request *req, const c3d_info *info)
{
    size_t k;
    uint64_t n = req->frame_end - req->frame_lo;
    if (n > 0)
        fprintf(out, ",\n\"export\":{\"first_frame\":%" PRIu64 ",\"last_frame\":%" PRIu64,
                (uint64_t)info->first_frame + req->frame_lo,
                (uint64_t)info->first_frame + req->frame_end - 1u);
    else /* no frame in the range */
        fputs(",\n\"export\":{\"first_frame\":null,\"last_frame\":null", out);
    fprintf(out, ",\"frames\":%" PRIu64 ",\"points\":[", n);
    for (k = 0; k < req->points.count; k++) {
        if (k) fputc(',', out);
        json_string(out, c3d_point_label(req->file, req->points.index[k]));
    }
    fputs("],\"channels\":[", out);
    for (k = 0; k < req->channels.count; k++) {
        if (k) fputc(',', out);
        json_string(out, c3d_analog_label(req->file, req->channels.index[k]));
    }
    fputs("]}", out);
}

static void write_groups(FILE *out, const c3d_file *file)
{
    size_t i, n = c3d_group_count(file);
    fputs(",\n\"groups\":[", out);
    for (i = 0; i < n; i++) {
        const c3d_group *g = c3d_group_at(file, i);
        fputs(i ? ",\n{\"name\":" : "\n{\"name\":", out);
        json_string(out, c3d_group_name(g));
        fprintf(out, ",\"id\":%d,\"locked\":%s,\"description\":", c3d_group_id(g),
                c3d_group_locked(g) ? "true" : "false");
        json_string(out, c3d_group_description(g));
        fputc('}', out);
    }
    fputc(']', out);
}

static void write_values(FILE *out, const c3d_param *p)
{
    size_t i, n = c3d_param_elements(p);
    fputc('[', out);
    for (i = 0; i < n; i++) {
        double v = 0.0;
        if (i) fputc(',', out);
        if (c3d_param_type(p) == C3D_TYPE_CHAR) {
            json_string(out, c3d_param_string(p, i));
        } else if (c3d_param_double(p, i, &v) == C3D_OK) {
            json_number(out, v);
        } else {
            fputs("null", out);
        }
    }
    fputc(']', out);
}

static void write_parameters(FILE *out, const c3d_file *file)
{
    size_t i, n = c3d_param_count(file);
    fputs(",\n\"parameters\":[", out);
    for (i = 0; i < n; i++) {
        const c3d_param *p = c3d_param_at(file, i);
        int d, nd = c3d_param_ndims(p);
        fputs(i ? ",\n{\"group\":" : "\n{\"group\":", out);
        json_string(out, c3d_param_group_name(p));
        fputs(",\"name\":", out);
        json_string(out, c3d_param_name(p));
        fputs(",\"type\":", out);
        json_string(out, c3d_type_name(c3d_param_type(p)));
        fputs(",\"dimensions\":[", out);
        for (d = 0; d < nd; d++) fprintf(out, "%s%d", d ? "," : "", c3d_param_dim(p, d));
        fputs("],\"values\":", out);
        write_values(out, p);
        fputs(",\"description\":", out);
        json_string(out, c3d_param_description(p));
        fprintf(out, ",\"locked\":%s}", c3d_param_locked(p) ? "true" : "false");
    }
    fputc(']', out);
}

static void write_events(FILE *out, const c3d_file *file, c3d_time_base time_base)
{
    size_t i, n = c3d_event_count(file);
    fputs(",\n\"events\":[", out);
    for (i = 0; i < n; i++) {
        c3d_event e;
        if (c3d_event_at(file, i, &e) != C3D_OK) continue;
        fputs(i ? ",\n{\"source\":" : "\n{\"source\":", out);
        json_string(out, e.source == C3D_EVENT_HEADER ? "header" : "parameter");
        fputs(",\"label\":", out);
        json_string(out, e.label);
        fputs(",\"context\":", out);
        json_string(out, e.context);
        fputs(",\"time\":", out);
        json_number(out, c3d_event_time(file, &e, time_base));
        fprintf(out, ",\"frame\":%" PRId64 ",\"description\":", e.frame);
        json_string(out, e.description);
        fputs(",\"subject\":", out);
        json_string(out, e.subject);
        fprintf(out, ",\"icon_id\":%" PRId32 ",\"status\":%d}", e.icon_id, e.status);
    }
    fputc(']', out);
}

int export_json(const export_request *req)
{
    c3d_info info;
    cli_output o;

    if (c3d_file_info(req->file, &info) != C3D_OK)
        return cli_file_error(req->in_path, 0, "cannot read the file summary");
    if (cli_output_open(&o, req->out_path, req->save_flags) != CLI_OK) return CLI_FAIL;
    fputc('{', o.fp);
    write_metadata(o.fp, req, &info);
    write_selection(o.fp, req, &info);
    write_groups(o.fp, req->file);
    write_parameters(o.fp, req->file);
    write_events(o.fp, req->file, req->time_base);
    fputs("}\n", o.fp);
    return cli_output_commit(&o);
}
