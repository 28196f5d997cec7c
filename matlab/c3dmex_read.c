/* The c3dread struct: an open file's summary, arrays, labels, events,
 * parameters and diagnostics as MATLAB values.  The library's arrays are
 * row-major ([frame][point][xyz], [sample][channel]); MATLAB's are
 * column-major, so each is transposed once, by blocks that stay in cache. */
#include "c3dmex.h"

#include <math.h>
#include <string.h>

enum { BLOCK = 256 }; /* frames or samples per transposed block */

static mxArray *info_struct(const c3d_file *f, const c3d_info *in)
{
    static const char *fields[] = {
        "processor",       "storage",           "analog_format", "frames",       "frames_declared",
        "first_frame",     "last_frame",        "point_rate",    "analog_rate",  "points",
        "analog_channels", "samples_per_frame", "events",        "force_plates", "point_scale",
        "gen_scale",       "point_units",       "diagnostics",   "file_size"};
    mxArray *s = mxCreateStructMatrix(1, 1, (int)(sizeof fields / sizeof fields[0]), fields);
    mxSetField(s, 0, "processor", mxCreateString(c3d_processor_name(in->processor)));
    mxSetField(s, 0, "storage", mxCreateString(c3d_storage_name(in->storage)));
    mxSetField(s, 0, "analog_format", mxCreateString(c3d_analog_format_name(in->analog_format)));
    mxSetField(s, 0, "frames", c3dmex_double(in->frames));
    mxSetField(s, 0, "frames_declared", c3dmex_double(in->frames_declared));
    mxSetField(s, 0, "first_frame", c3dmex_double(in->first_frame));
    mxSetField(s, 0, "last_frame", c3dmex_double(in->last_frame));
    mxSetField(s, 0, "point_rate", c3dmex_double(in->point_rate));
    mxSetField(s, 0, "analog_rate", c3dmex_double(in->analog_rate));
    mxSetField(s, 0, "points", c3dmex_double(in->points));
    mxSetField(s, 0, "analog_channels", c3dmex_double(in->analog_channels));
    mxSetField(s, 0, "samples_per_frame", c3dmex_double(in->samples_per_frame));
    mxSetField(s, 0, "events", c3dmex_double(in->events));
    mxSetField(s, 0, "force_plates", c3dmex_double(in->force_plates));
    mxSetField(s, 0, "point_scale", c3dmex_double(in->point_scale));
    mxSetField(s, 0, "gen_scale", c3dmex_double(in->gen_scale));
    mxSetField(s, 0, "point_units", mxCreateString(c3d_kind_units(f, C3D_KIND_MARKER)));
    mxSetField(s, 0, "diagnostics", c3dmex_double((double)c3d_diagnostic_count(f)));
    mxSetField(s, 0, "file_size", c3dmex_double((double)in->file_size));
    return s;
}

/* frames x points x 3 double from float[frames][points][3]. */
static mxArray *points_array(const c3d_info *in, const float *xyz)
{
    size_t nf = xyz ? in->frames : 0, np = xyz ? in->points : 0;
    mwSize dims[3] = {(mwSize)nf, (mwSize)in->points, 3};
    mxArray *a = c3dmex_numeric(3, dims, mxDOUBLE_CLASS);
    double *out = mxGetData(a);
    for (size_t f0 = 0; f0 < nf; f0 += BLOCK) {
        size_t f1 = f0 + BLOCK < nf ? f0 + BLOCK : nf;
        for (size_t p = 0; p < np; p++)
            for (size_t k = 0; k < 3; k++) {
                double *col = out + nf * (p + np * k);
                const float *src = xyz + 3 * p + k;
                for (size_t f = f0; f < f1; f++) col[f] = src[3 * np * f];
            }
    }
    return a;
}

/* rows x cols of `cls` from row-major float[rows][cols] (NULL: zeros). */
static mxArray *float_matrix(size_t rows, size_t cols, const float *src, mxClassID cls)
{
    mxArray *a = c3dmex_matrix(rows, cols, cls);
    if (!src) return a;
    for (size_t r0 = 0; r0 < rows; r0 += BLOCK) {
        size_t r1 = r0 + BLOCK < rows ? r0 + BLOCK : rows;
        for (size_t c = 0; c < cols; c++) {
            if (cls == mxDOUBLE_CLASS) {
                double *col = (double *)mxGetData(a) + rows * c;
                for (size_t r = r0; r < r1; r++) col[r] = src[r * cols + c];
            } else {
                float *col = (float *)mxGetData(a) + rows * c;
                for (size_t r = r0; r < r1; r++) col[r] = src[r * cols + c];
            }
        }
    }
    return a;
}

static mxArray *cameras_matrix(size_t rows, size_t cols, const uint8_t *src)
{
    mxArray *a = c3dmex_matrix(rows, cols, mxUINT8_CLASS);
    uint8_t *out = mxGetData(a);
    for (size_t r = 0; src && r < rows; r++)
        for (size_t c = 0; c < cols; c++) out[rows * c + r] = src[r * cols + c];
    return a;
}

/* samples x channels physical values, copied out a block at a time. */
static mxArray *analog_physical(const c3d_file *f, uint64_t samples, size_t nch, int *failed)
{
    mxArray *a = c3dmex_matrix((size_t)samples, nch, mxDOUBLE_CLASS);
    double *out = mxGetData(a);
    double *block = nch ? mxMalloc(BLOCK * nch * sizeof *block) : NULL;
    *failed = 0;
    for (uint64_t s0 = 0; nch && s0 < samples; s0 += BLOCK) {
        uint64_t n = samples - s0 < BLOCK ? samples - s0 : BLOCK;
        if (c3d_copy_analog_physical(f, s0, n, NULL, nch, block) != C3D_OK) {
            *failed = 1;
            break;
        }
        for (size_t c = 0; c < nch; c++) {
            double *col = out + samples * c + s0;
            for (uint64_t r = 0; r < n; r++) col[r] = block[r * nch + c];
        }
    }
    if (block) mxFree(block);
    return a;
}

typedef const char *(*indexed_string)(const c3d_file *, size_t);

static mxArray *strings_of(const c3d_file *f, size_t n, indexed_string get)
{
    mxArray *c = c3dmex_cellstr(n);
    for (size_t i = 0; i < n; i++) {
        const char *s = get(f, i);
        mxSetCell(c, (mwIndex)i, mxCreateString(s ? s : ""));
    }
    return c;
}

static mxArray *events_struct(const c3d_file *f, c3d_time_base base)
{
    static const char *fields[] = {"source", "label", "context", "description", "subject",
                                   "time",   "frame", "icon_id", "status"};
    size_t n = c3d_event_count(f);
    mxArray *s = mxCreateStructMatrix((mwSize)n, 1, 9, fields);
    for (size_t i = 0; i < n; i++) {
        c3d_event ev;
        if (c3d_event_at(f, i, &ev) != C3D_OK) continue;
        mwIndex k = (mwIndex)i;
        mxSetField(s, k, "source",
                   mxCreateString(ev.source == C3D_EVENT_HEADER ? "header" : "event"));
        mxSetField(s, k, "label", mxCreateString(ev.label));
        mxSetField(s, k, "context", mxCreateString(ev.context ? ev.context : ""));
        mxSetField(s, k, "description", mxCreateString(ev.description ? ev.description : ""));
        mxSetField(s, k, "subject", mxCreateString(ev.subject ? ev.subject : ""));
        mxSetField(s, k, "time", c3dmex_double(c3d_event_time(f, &ev, base)));
        mxSetField(s, k, "frame", c3dmex_double((double)ev.frame));
        mxSetField(s, k, "icon_id", c3dmex_double(ev.icon_id));
        mxSetField(s, k, "status", c3dmex_double(ev.status));
    }
    return s;
}

static mxArray *diagnostics_struct(const c3d_file *f)
{
    static const char *fields[] = {"code", "name", "offset", "message"};
    size_t n = c3d_diagnostic_count(f);
    mxArray *s = mxCreateStructMatrix((mwSize)n, 1, 4, fields);
    for (size_t i = 0; i < n; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) != C3D_OK) continue;
        mwIndex k = (mwIndex)i;
        mxSetField(s, k, "code", c3dmex_double(d.code));
        mxSetField(s, k, "name", mxCreateString(c3d_diagnostic_name(d.code)));
        mxSetField(s, k, "offset", c3dmex_double((double)d.offset));
        mxSetField(s, k, "message", mxCreateString(d.message ? d.message : ""));
    }
    return s;
}

/* MATLAB dims of a parameter: C3D's first dimension varies fastest, as
 * MATLAB's does, so the values keep their order.  A scalar is 1 x 1, one
 * dimension a row. */
static void param_dims(const c3d_param *p, int first, mwSize *dims, mwSize *ndims)
{
    int nd = c3d_param_ndims(p);
    *ndims = 0;
    if (nd - first <= 0) {
        dims[0] = dims[1] = 1;
        *ndims = 2;
        return;
    }
    if (nd - first == 1) {
        dims[0] = 1;
        dims[1] = (mwSize)c3d_param_dim(p, first);
        *ndims = 2;
        return;
    }
    for (int i = first; i < nd; i++) dims[(*ndims)++] = (mwSize)c3d_param_dim(p, i);
}

/* A parameter's value typed as stored: char as a string (one dimension or
 * none) or a cell of strings (shaped by dimensions 2..D), bytes uint8,
 * int16 int16, floats single. */
mxArray *c3dmex_param_value(const c3d_param *p)
{
    mwSize dims[C3D_MAX_DIMS + 1], nd;
    c3d_type type = c3d_param_type(p);
    if (type == C3D_TYPE_CHAR) {
        if (c3d_param_ndims(p) <= 1) {
            const char *s = c3d_param_string(p, 0);
            return mxCreateString(s ? s : "");
        }
        param_dims(p, 1, dims, &nd);
        if (nd == 2 && dims[0] == 1) { /* strings as a column, like the labels */
            dims[0] = dims[1];
            dims[1] = 1;
        }
        mxArray *c = mxCreateCellArray(nd, dims);
        size_t n = mxGetNumberOfElements(c), have = c3d_param_elements(p);
        for (size_t i = 0; i < n; i++) {
            const char *s = i < have ? c3d_param_string(p, i) : "";
            mxSetCell(c, (mwIndex)i, mxCreateString(s ? s : ""));
        }
        return c;
    }
    mxClassID cls = type == C3D_TYPE_BYTE    ? mxUINT8_CLASS
                    : type == C3D_TYPE_INT16 ? mxINT16_CLASS
                                             : mxSINGLE_CLASS;
    param_dims(p, 0, dims, &nd);
    mxArray *a = mxCreateNumericArray(nd, dims, cls, mxREAL);
    size_t bytes = mxGetNumberOfElements(a) * mxGetElementSize(a);
    const void *data = c3d_param_data(p);
    if (data && bytes && bytes <= c3d_param_data_size(p)) memcpy(mxGetData(a), data, bytes);
    return a;
}

/* struct GROUP -> struct PARAM -> value; the first of duplicated names. */
static mxArray *parameters_struct(const c3d_file *f)
{
    mxArray *s = mxCreateStructMatrix(1, 1, 0, NULL);
    char field[64];
    for (size_t g = 0; g < c3d_group_count(f); g++) {
        c3dmex_field_name(c3d_group_name(c3d_group_at(f, g)), field, sizeof field);
        if (mxGetFieldNumber(s, field) < 0) {
            mxAddField(s, field);
            mxSetField(s, 0, field, mxCreateStructMatrix(1, 1, 0, NULL));
        }
    }
    for (size_t i = 0; i < c3d_param_count(f); i++) {
        const c3d_param *p = c3d_param_at(f, i);
        const char *gname = c3d_param_group_name(p);
        if (!gname || !gname[0]) continue; /* orphan: no group to put it in */
        c3dmex_field_name(gname, field, sizeof field);
        mxArray *group = mxGetField(s, 0, field);
        if (!group) continue;
        c3dmex_field_name(c3d_param_name(p), field, sizeof field);
        if (mxGetFieldNumber(group, field) >= 0) continue;
        mxAddField(group, field);
        mxSetField(group, 0, field, c3dmex_param_value(p));
    }
    return s;
}

static mxArray *time_vector(uint64_t n, double origin, double rate)
{
    mxArray *a = c3dmex_matrix((size_t)n, 1, mxDOUBLE_CLASS);
    double *t = mxGetData(a);
    for (uint64_t i = 0; i < n; i++) t[i] = rate > 0 ? origin + (double)i / rate : NAN;
    return a;
}

static mxArray *time_struct(const c3d_file *f, const c3d_info *in, uint64_t analog_samples,
                            c3d_time_base base)
{
    static const char *fields[] = {"points", "analog", "base"};
    mxArray *s = mxCreateStructMatrix(1, 1, 3, fields);
    double origin = c3d_time_origin(f, base);
    mxSetField(s, 0, "points", time_vector(in->frames, origin, in->point_rate));
    mxSetField(s, 0, "analog", time_vector(analog_samples, origin, in->analog_rate));
    mxSetField(s, 0, "base", mxCreateString(base == C3D_TIME_TRIAL ? "trial" : "capture"));
    return s;
}

static const char *kind_of(const c3d_file *f, size_t i)
{
    c3d_kind k;
    return c3d_point_kind(f, i, &k) == C3D_OK ? c3d_kind_name(k) : NULL;
}

/* The data arrays of a stream into t, a block of about 1 MiB of frames at
 * a time: the library holds no array of the whole file. */
static c3d_status stream_arrays(c3d_stream *s, const c3d_info *in, mxArray *t)
{
    size_t nf = in->frames, np = in->points, nch = in->analog_channels, spf = in->samples_per_frame;
    size_t samples = nf * spf;
    if (nch == 0 || spf == 0) nch = 0;
    mwSize pd[3] = {(mwSize)nf, (mwSize)np, 3};
    mxArray *pts = c3dmex_numeric(3, pd, mxDOUBLE_CLASS);
    mxArray *res = c3dmex_matrix(nf, np, mxDOUBLE_CLASS);
    mxArray *cam = c3dmex_matrix(nf, np, mxUINT8_CLASS);
    mxArray *phys = c3dmex_matrix(nch ? samples : 0, nch, mxDOUBLE_CLASS);
    mxArray *raw = c3dmex_matrix(nch ? samples : 0, nch, mxSINGLE_CLASS);
    mxSetField(t, 0, "points", pts);
    mxSetField(t, 0, "residuals", res);
    mxSetField(t, 0, "cameras", cam);
    mxSetField(t, 0, "analog", phys);
    mxSetField(t, 0, "analog_raw", raw);
    size_t per_frame = np * (12 + 4 + 1) + nch * spf * (4 + 8);
    if (nf == 0 || per_frame == 0) return C3D_OK;
    size_t block = ((size_t)1 << 20) / per_frame;
    if (block == 0) block = 1;
    if (block > nf) block = nf;
    c3d_stream_out out;
    memset(&out, 0, sizeof out);
    if (np) {
        out.xyz = mxMalloc(block * np * 3 * sizeof(float));
        out.residual = mxMalloc(block * np * sizeof(float));
        out.cameras = mxMalloc(block * np);
    }
    if (nch) {
        out.analog_raw = mxMalloc(block * spf * nch * sizeof(float));
        out.analog_phys = mxMalloc(block * spf * nch * sizeof(double));
    }
    double *P = mxGetData(pts), *R = mxGetData(res), *A = mxGetData(phys);
    uint8_t *C = mxGetData(cam);
    float *W = mxGetData(raw);
    c3d_status st = C3D_OK;
    for (size_t f0 = 0; f0 < nf && st == C3D_OK; f0 += block) {
        size_t n = nf - f0 < block ? nf - f0 : block;
        st = c3d_stream_read(s, (uint32_t)f0, (uint32_t)n, NULL, 0, NULL, 0, &out);
        if (st != C3D_OK) break;
        for (size_t p = 0; p < np; p++) {
            for (size_t k = 0; k < 3; k++) {
                double *col = P + nf * (p + np * k) + f0;
                const float *src = out.xyz + 3 * p + k;
                for (size_t r = 0; r < n; r++) col[r] = src[3 * np * r];
            }
            for (size_t r = 0; r < n; r++) {
                R[nf * p + f0 + r] = out.residual[r * np + p];
                C[nf * p + f0 + r] = out.cameras[r * np + p];
            }
        }
        if (nch) {
            size_t s0 = f0 * spf, m = n * spf;
            for (size_t c = 0; c < nch; c++)
                for (size_t r = 0; r < m; r++) {
                    A[samples * c + s0 + r] = out.analog_phys[r * nch + c];
                    W[samples * c + s0 + r] = out.analog_raw[r * nch + c];
                }
        }
    }
    if (out.xyz) mxFree(out.xyz);
    if (out.residual) mxFree(out.residual);
    if (out.cameras) mxFree(out.cameras);
    if (out.analog_raw) mxFree(out.analog_raw);
    if (out.analog_phys) mxFree(out.analog_phys);
    return st;
}

/* The fields of the struct c3dread returns, whichever way it reads. */
static const char *read_fields[] = {"file",
                                    "info",
                                    "points",
                                    "residuals",
                                    "cameras",
                                    "point_labels",
                                    "point_descriptions",
                                    "point_kinds",
                                    "point_units",
                                    "analog",
                                    "analog_raw",
                                    "analog_labels",
                                    "analog_descriptions",
                                    "analog_units",
                                    "events",
                                    "parameters",
                                    "diagnostics",
                                    "time"};
enum { READ_FIELDS = sizeof read_fields / sizeof read_fields[0] };

static void metadata_fields(mxArray *t, const c3d_file *f, const c3d_info *in, const char *path,
                            uint64_t analog_samples, c3d_time_base base);

mxArray *c3dmex_stream_struct(c3d_stream *s, const char *path, c3d_time_base base)
{
    c3d_info in;
    c3d_stream_info(s, &in);
    mxArray *t = mxCreateStructMatrix(1, 1, READ_FIELDS, read_fields);
    c3d_status st = stream_arrays(s, &in, t);
    if (st != C3D_OK) {
        c3d_stream_close(s);
        c3dmex_fail(NULL, NULL, c3dmex_status_id(st), "%s: %s: %s", "c3dread", path,
                    c3d_strerror(st));
    }
    metadata_fields(t, c3d_stream_file(s), &in, path, (uint64_t)in.frames * in.samples_per_frame,
                    base);
    return t;
}

/* Everything but the data arrays: the summary, labels, events,
 * parameters, diagnostics and the time vectors. */
static void metadata_fields(mxArray *t, const c3d_file *f, const c3d_info *in, const char *path,
                            uint64_t analog_samples, c3d_time_base base)
{
    size_t np = in->points;
    mxSetField(t, 0, "file", mxCreateString(path));
    mxSetField(t, 0, "info", info_struct(f, in));
    mxSetField(t, 0, "point_labels", strings_of(f, np, c3d_point_label));
    mxSetField(t, 0, "point_descriptions", strings_of(f, np, c3d_point_description));
    mxSetField(t, 0, "point_kinds", strings_of(f, np, kind_of));
    mxSetField(t, 0, "point_units", strings_of(f, np, c3d_point_unit));
    mxSetField(t, 0, "analog_labels", strings_of(f, in->analog_channels, c3d_analog_label));
    mxSetField(t, 0, "analog_descriptions",
               strings_of(f, in->analog_channels, c3d_analog_description));
    mxSetField(t, 0, "analog_units", strings_of(f, in->analog_channels, c3d_analog_unit));
    mxSetField(t, 0, "events", events_struct(f, base));
    mxSetField(t, 0, "parameters", parameters_struct(f));
    mxSetField(t, 0, "diagnostics", diagnostics_struct(f));
    mxSetField(t, 0, "time", time_struct(f, in, analog_samples, base));
}

mxArray *c3dmex_file_struct(c3d_file *f, const char *path, c3d_time_base base)
{
    c3d_info in;
    c3d_file_info(f, &in);
    uint64_t samples = c3d_analog_samples(f);
    size_t nch = c3d_analog_raw(f) ? in.analog_channels : 0;
    size_t np = in.points;
    const float *xyz = c3d_points(f);
    mxArray *t = mxCreateStructMatrix(1, 1, READ_FIELDS, read_fields);
    mxSetField(t, 0, "points", points_array(&in, xyz));
    const float *res = xyz ? c3d_residuals(f) : NULL;
    const uint8_t *cam = xyz ? c3d_cameras(f) : NULL;
    if (xyz && (!res || !cam))
        c3dmex_fail(f, NULL, "libc3d:nomem", "%s: out of memory (residuals)", path);
    mxSetField(t, 0, "residuals", float_matrix(xyz ? in.frames : 0, np, res, mxDOUBLE_CLASS));
    mxSetField(t, 0, "cameras", cameras_matrix(xyz ? in.frames : 0, np, cam));
    int failed = 0;
    mxSetField(t, 0, "analog", analog_physical(f, nch ? samples : 0, nch, &failed));
    if (failed) c3dmex_fail(f, NULL, "libc3d:error", "%s: analog values could not be copied", path);
    mxSetField(t, 0, "analog_raw",
               float_matrix(nch ? samples : 0, nch, c3d_analog_raw(f), mxSINGLE_CLASS));
    metadata_fields(t, f, &in, path, samples, base);
    return t;
}
