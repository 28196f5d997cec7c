/* f = c3dforces(path_or_struct [, 'zero', [a b] | 'auto'] [, 'si', true]
 *               [, 'point_rate', true] [, 'time', 'capture'|'trial'])
 * One struct per plate: c3d_plate_at and c3d_plate_forces, lab frame. */
#include "c3dmex.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const char fn[] = "c3dforces";

enum { CHUNK = 4096 }; /* samples computed per library call */

static const char *fields[] = {"plate",  "type", "channels", "corners", "origin", "force",
                               "moment", "cop",  "tz",       "time",    "zero",   "error"};

typedef struct request {
    c3d_force_options options;
    c3d_time_base base;
    int has_zero_frames;
    double zero[2]; /* frame numbers, the file's numbering */
} request;

static void parse(int nrhs, const mxArray *prhs[], request *rq)
{
    c3dmex_option opts[] = {{"zero", NULL}, {"si", NULL}, {"point_rate", NULL}, {"time", NULL}};
    c3dmex_options(nrhs, prhs, 1, opts, 4, fn);
    memset(rq, 0, sizeof *rq);
    if (opts[0].value) {
        const mxArray *z = opts[0].value;
        if (mxIsChar(z)) {
            char *s = c3dmex_string_arg(z, fn, "'zero'");
            if (c3dmex_strieq(s, "auto"))
                rq->options.zero = C3D_ZERO_AUTO;
            else if (c3dmex_strieq(s, "none"))
                rq->options.flags |= C3D_FORCES_NO_BASELINE;
            else if (!c3dmex_strieq(s, "file"))
                c3dmex_fail(NULL, NULL, "libc3d:args",
                            "%s: 'zero' must be [first last] frames, 'auto', 'file' or 'none'", fn);
            mxFree(s);
        } else {
            if (!mxIsDouble(z) || mxIsComplex(z) || mxGetNumberOfElements(z) != 2)
                c3dmex_fail(NULL, NULL, "libc3d:args", "%s: 'zero' must be [first last] frames",
                            fn);
            const double *v = mxGetData(z);
            if (!(v[0] >= 1 && v[1] >= v[0] && v[0] == floor(v[0]) && v[1] == floor(v[1])))
                c3dmex_fail(NULL, NULL, "libc3d:args",
                            "%s: 'zero' frames must be whole numbers, 1 <= first <= last", fn);
            rq->has_zero_frames = 1;
            rq->zero[0] = v[0];
            rq->zero[1] = v[1];
            rq->options.zero = C3D_ZERO_FRAMES;
        }
    }
    if (opts[1].value && c3dmex_scalar_arg(opts[1].value, fn, "'si'") != 0)
        rq->options.flags |= C3D_FORCES_SI;
    if (opts[2].value && c3dmex_scalar_arg(opts[2].value, fn, "'point_rate'") != 0)
        rq->options.flags |= C3D_FORCES_POINT_RATE;
    rq->base = c3dmex_time_base(opts[3].value, fn);
}

/* n x 3 columns of one of the vectors of c3d_force_sample. */
static void put3(double *col, size_t n, size_t row, const double v[3])
{
    for (int k = 0; k < 3; k++) col[row + n * (size_t)k] = v[k];
}

static void plate_geometry(mxArray *s, mwIndex i, const c3d_plate *pl)
{
    mxArray *ch = mxCreateDoubleMatrix(1, pl->nchannels, mxREAL);
    for (uint32_t k = 0; k < pl->nchannels; k++)
        ((double *)mxGetData(ch))[k] = pl->channels[k] + 1.0;
    mxArray *corners = mxCreateDoubleMatrix(4, 3, mxREAL); /* row k: corner k */
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 3; c++) ((double *)mxGetData(corners))[r + 4 * c] = pl->corners[r][c];
    mxArray *origin = mxCreateDoubleMatrix(1, 3, mxREAL);
    memcpy(mxGetData(origin), pl->origin, sizeof pl->origin);
    mxSetField(s, i, "type", c3dmex_double(pl->type));
    mxSetField(s, i, "channels", ch);
    mxSetField(s, i, "corners", corners);
    mxSetField(s, i, "origin", origin);
}

/* The plate's outputs; the library's message in *msg on failure. */
static c3d_status plate_outputs(const c3d_file *f, size_t plate, const request *rq, uint64_t n,
                                mxArray *s, mwIndex i, c3d_error *err)
{
    mxArray *force = c3dmex_matrix((size_t)n, 3, mxDOUBLE_CLASS);
    mxArray *moment = c3dmex_matrix((size_t)n, 3, mxDOUBLE_CLASS);
    mxArray *cop = c3dmex_matrix((size_t)n, 3, mxDOUBLE_CLASS);
    mxArray *tz = c3dmex_matrix((size_t)n, 1, mxDOUBLE_CLASS);
    c3d_force_sample *buf = mxMalloc(CHUNK * sizeof *buf);
    c3d_status st = C3D_OK;
    for (uint64_t s0 = 0; s0 < n && st == C3D_OK; s0 += CHUNK) {
        uint64_t m = n - s0 < CHUNK ? n - s0 : CHUNK;
        st = c3d_plate_forces(f, plate, &rq->options, s0, m, buf, err);
        for (uint64_t r = 0; st == C3D_OK && r < m; r++) {
            put3(mxGetData(force), n, s0 + r, buf[r].force);
            put3(mxGetData(moment), n, s0 + r, buf[r].moment);
            put3(mxGetData(cop), n, s0 + r, buf[r].cop);
            ((double *)mxGetData(tz))[s0 + r] = buf[r].free_moment;
        }
    }
    mxFree(buf);
    if (st != C3D_OK) {
        mxDestroyArray(force);
        mxDestroyArray(moment);
        mxDestroyArray(cop);
        mxDestroyArray(tz);
        return st;
    }
    mxSetField(s, i, "force", force);
    mxSetField(s, i, "moment", moment);
    mxSetField(s, i, "cop", cop);
    mxSetField(s, i, "tz", tz);
    c3d_plate_zero zero;
    c3d_error zerr;
    if (c3d_plate_baseline(f, plate, &rq->options, &zero, &zerr) == C3D_OK && zero.has_window) {
        c3d_info in;
        c3d_file_info(f, &in);
        mxArray *w = mxCreateDoubleMatrix(1, 2, mxREAL);
        ((double *)mxGetData(w))[0] = (double)zero.frames[0] + in.first_frame;
        ((double *)mxGetData(w))[1] = (double)zero.frames[1] + in.first_frame;
        mxSetField(s, i, "zero", w);
    }
    return C3D_OK;
}

static mxArray *time_column(const c3d_file *f, const c3d_info *in, const request *rq, uint64_t n)
{
    int frames = (rq->options.flags & C3D_FORCES_POINT_RATE) != 0;
    double rate = frames ? in->point_rate : in->analog_rate;
    double origin = c3d_time_origin(f, rq->base);
    mxArray *a = c3dmex_matrix((size_t)n, 1, mxDOUBLE_CLASS);
    double *t = mxGetData(a);
    for (uint64_t i = 0; i < n; i++) t[i] = rate > 0 ? origin + (double)i / rate : NAN;
    return a;
}

static mxArray *forces(c3d_file *f, const char *path, const request *rq_in)
{
    request rq = *rq_in;
    c3d_info in;
    c3d_file_info(f, &in);
    size_t plates = c3d_plate_count(f);
    if (plates == 0)
        c3dmex_fail(f, NULL, "libc3d:notfound",
                    "%s: %s: no force plates (FORCE_PLATFORM:USED is 0)", fn, path);
    if (rq.has_zero_frames) {
        if (rq.zero[0] < in.first_frame || rq.zero[1] > (double)in.first_frame + in.frames - 1)
            c3dmex_fail(f, NULL, "libc3d:args",
                        "%s: %s: 'zero' frames %g:%g outside the file (%u to %u)", fn, path,
                        rq.zero[0], rq.zero[1], in.first_frame, in.first_frame + in.frames - 1);
        rq.options.zero_frames[0] = (uint64_t)(rq.zero[0] - in.first_frame);
        rq.options.zero_frames[1] = (uint64_t)(rq.zero[1] - in.first_frame);
    }
    uint64_t n = (rq.options.flags & C3D_FORCES_POINT_RATE) ? in.frames : c3d_analog_samples(f);
    mxArray *s =
        mxCreateStructMatrix(1, (mwSize)plates, (int)(sizeof fields / sizeof fields[0]), fields);
    for (size_t p = 0; p < plates; p++) {
        mwIndex i = (mwIndex)p;
        c3d_plate pl;
        c3d_error err;
        memset(&err, 0, sizeof err);
        mxSetField(s, i, "plate", c3dmex_double((double)p + 1));
        c3d_status st = c3d_plate_at(f, p, &pl, &err);
        if (st == C3D_OK) plate_geometry(s, i, &pl);
        if (st == C3D_OK) st = plate_outputs(f, p, &rq, n, s, i, &err);
        if (st == C3D_OK) {
            mxSetField(s, i, "time", time_column(f, &in, &rq, n));
            mxSetField(s, i, "error", mxCreateString(""));
            continue;
        }
        char msg[256];
        const char *m = err.message ? err.message : c3d_strerror(st);
        if (err.param[0])
            snprintf(msg, sizeof msg, "%s [%.*s]", m, (int)sizeof err.param, err.param);
        else
            snprintf(msg, sizeof msg, "%s", m);
        mxSetField(s, i, "error", mxCreateString(msg));
#if defined(C3DMEX_OCTAVE)
        /* Octave names the function in front of a MEX warning itself */
        mexWarnMsgIdAndTxt("libc3d:plate", "%s: plate %zu skipped: %s", path, p + 1, msg);
#else
        mexWarnMsgIdAndTxt("libc3d:plate", "%s: %s: plate %zu skipped: %s", fn, path, p + 1, msg);
#endif
    }
    return s;
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    (void)nlhs;
    if (nrhs < 1)
        c3dmex_fail(NULL, NULL, "libc3d:args",
                    "%s: usage: f = c3dforces(path_or_struct [, 'zero', [a b]])", fn);
    request rq;
    parse(nrhs, prhs, &rq);
    c3d_file *f;
    char *path;
    if (mxIsStruct(prhs[0])) {
        c3dmex_build_options bo = {fn};
        f = c3dmex_build(prhs[0], &bo);
        path = mxMalloc(9);
        memcpy(path, "(struct)", 9);
    } else {
        path = c3dmex_string_arg(prhs[0], fn, "the path or struct");
        f = c3dmex_open(fn, path, 0, 0);
    }
    plhs[0] = forces(f, path, &rq);
    c3d_close(f);
    mxFree(path);
}
