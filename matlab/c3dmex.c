/* Errors, arguments and small output helpers of the MEX binding. */
#include "c3dmex.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *c3dmex_status_id(c3d_status st)
{
    switch (st) {
    case C3D_ERR_IO: return "libc3d:open";
    case C3D_ERR_NOMEM: return "libc3d:nomem";
    case C3D_ERR_TOO_LARGE:
    case C3D_ERR_TRUNCATED:
    case C3D_ERR_NOT_C3D:
    case C3D_ERR_BAD_PROCESSOR:
    case C3D_ERR_BAD_HEADER:
    case C3D_ERR_BAD_PARAMETERS:
    case C3D_ERR_BAD_DATA: return "libc3d:format";
    case C3D_ERR_INVALID_ARG:
    case C3D_ERR_RANGE:
    case C3D_ERR_TYPE: return "libc3d:args";
    case C3D_ERR_NOT_FOUND: return "libc3d:notfound";
    case C3D_ERR_NO_DATA: return "libc3d:nodata";
    case C3D_ERR_EXISTS: return "libc3d:exists";
    case C3D_ERR_MANAGED: return "libc3d:managed";
    case C3D_ERR_ENCODE:
    case C3D_ERR_INEXACT: return "libc3d:encode";
    case C3D_ERR_UNSUPPORTED: return "libc3d:unsupported";
    case C3D_ERR_LINKED: return "libc3d:write";
    default: return "libc3d:error";
    }
}

void c3dmex_fail(c3d_file *a, c3d_file *b, const char *id, const char *fmt, ...)
{
    char msg[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    c3d_close(a);
    c3d_close(b);
    const char *text = msg;
#if defined(C3DMEX_OCTAVE)
    /* Octave puts "NAME: " in front of a MEX function's error itself */
    const char *name = mexFunctionName();
    size_t n = name ? strlen(name) : 0;
    if (n && strncmp(msg, name, n) == 0 && msg[n] == ':' && msg[n + 1] == ' ') text = msg + n + 2;
#endif
    mexErrMsgIdAndTxt(id, "%s", text);
    /* not reached: mexErrMsgIdAndTxt returns to the interpreter */
    for (;;) {}
}

void c3dmex_fail_status(c3d_file *a, c3d_file *b, const char *fn, const char *path, c3d_status st,
                        const c3d_error *err, const char *what)
{
    char where[64] = "";
    char param[80] = "";
    const char *message = err && err->message ? err->message : c3d_strerror(st);
    const char *id = c3dmex_status_id(st);
    if (!what) what = "";
    if (st == C3D_ERR_IO && err && err->sys_errno != 0)
        c3dmex_fail(a, b, id, "%s: %s: %s%s", fn, path,
                    *what ? what : "cannot open: ", strerror(err->sys_errno));
    if (err && err->param[0])
        snprintf(param, sizeof param, " [%.*s]", (int)sizeof err->param, err->param);
    if (err && err->offset)
        snprintf(where, sizeof where, " (offset %llu)", (unsigned long long)err->offset);
    c3dmex_fail(a, b, id, "%s: %s: %s%s%s%s", fn, path, what, message, param, where);
}

char *c3dmex_string_arg(const mxArray *a, const char *fn, const char *what)
{
    if (!a || !mxIsChar(a) || (mxGetM(a) > 1))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: %s must be a character row vector", fn, what);
    char *s = mxArrayToString(a);
    if (!s) c3dmex_fail(NULL, NULL, "libc3d:nomem", "%s: out of memory", fn);
    return s;
}

double c3dmex_scalar_arg(const mxArray *a, const char *fn, const char *what)
{
    if (!a || mxGetNumberOfElements(a) != 1 || mxIsComplex(a) ||
        !(mxIsNumeric(a) || mxIsLogical(a)))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: %s must be a real scalar", fn, what);
    return mxGetScalar(a);
}

int c3dmex_strieq(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b)) return 0;
    return *a == *b;
}

void c3dmex_options(int nrhs, const mxArray *prhs[], int first, c3dmex_option *opts, size_t nopts,
                    const char *fn)
{
    for (size_t k = 0; k < nopts; k++) opts[k].value = NULL;
    if ((nrhs - first) % 2 != 0)
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: options come in name/value pairs", fn);
    for (int i = first; i < nrhs; i += 2) {
        char *name = c3dmex_string_arg(prhs[i], fn, "an option name");
        size_t k = 0;
        while (k < nopts && !c3dmex_strieq(name, opts[k].name)) k++;
        if (k == nopts) c3dmex_fail(NULL, NULL, "libc3d:args", "%s: unknown option '%s'", fn, name);
        opts[k].value = prhs[i + 1];
        mxFree(name);
    }
}

c3d_time_base c3dmex_time_base(const mxArray *a, const char *fn)
{
    if (!a) return C3D_TIME_CAPTURE;
    char *s = c3dmex_string_arg(a, fn, "'time'");
    c3d_time_base base = C3D_TIME_CAPTURE;
    if (c3dmex_strieq(s, "trial"))
        base = C3D_TIME_TRIAL;
    else if (!c3dmex_strieq(s, "capture"))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: 'time' must be 'capture' or 'trial'", fn);
    mxFree(s);
    return base;
}

c3d_file *c3dmex_open(const char *fn, const char *path, int strict, unsigned threads)
{
    c3d_open_options options;
    c3d_error err;
    c3d_file *f = NULL;
    memset(&options, 0, sizeof options);
    options.size = sizeof options;
    memset(&err, 0, sizeof err);
    options.flags = strict ? C3D_OPEN_STRICT : 0u;
    options.threads = threads;
    c3d_status st = c3d_open_path(&f, path, &options, &err);
    if (st == C3D_OK) return f;
    if (strict && st != C3D_ERR_IO && st != C3D_ERR_NOMEM) {
        /* a file the lenient open reads was refused for a repair */
        c3d_file *lenient = NULL;
        if (c3d_open_path(&lenient, path, NULL, NULL) == C3D_OK) {
            size_t n = c3d_diagnostic_count(lenient);
            c3d_close(lenient);
            const char *message = err.message ? err.message : c3d_strerror(st);
            c3dmex_fail(NULL, NULL, "libc3d:strict",
                        "%s: %s: refused ('strict'): %zu repair%s: %s (offset %llu)", fn, path, n,
                        n == 1 ? "" : "s", message, (unsigned long long)err.offset);
        }
    }
    c3dmex_fail_status(NULL, NULL, fn, path, st, &err, NULL);
}

c3d_stream *c3dmex_open_stream(const char *fn, const char *path)
{
    c3d_error err;
    c3d_stream *s = NULL;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_stream_open_path(&s, path, NULL, &err);
    if (st != C3D_OK) c3dmex_fail_status(NULL, NULL, fn, path, st, &err, NULL);
    return s;
}

void c3dmex_field_name(const char *name, char *out, size_t size)
{
    size_t n = 0;
    if (size < 2) return;
    if (!isalpha((unsigned char)name[0])) out[n++] = 'x';
    for (const char *p = name; *p && n + 1 < size && n < 63; p++)
        out[n++] = (isalnum((unsigned char)*p) || *p == '_') && (unsigned char)*p < 128 ? *p : '_';
    out[n] = '\0';
}

mxArray *c3dmex_double(double v)
{
    return mxCreateDoubleScalar(v);
}

static const char *class_name(mxClassID cls)
{
    switch (cls) {
    case mxSINGLE_CLASS: return "single";
    case mxUINT8_CLASS: return "uint8";
    case mxINT16_CLASS: return "int16";
    default: return "double";
    }
}

mxArray *c3dmex_numeric(mwSize ndims, const mwSize *dims, mxClassID cls)
{
#if defined(C3DMEX_OCTAVE)
    size_t n = 1;
    for (mwSize i = 0; i < ndims; i++) n *= (size_t)dims[i];
    /* small arrays: the copy costs nothing, the interpreter call does */
    if (n >= ((size_t)1 << 16) && ndims <= 7) {
        mxArray *args[8];
        int nargs = 0;
        for (mwSize i = 0; i < ndims; i++) args[nargs++] = mxCreateDoubleScalar((double)dims[i]);
        args[nargs++] = mxCreateString(class_name(cls));
        mxArray *out = NULL;
        /* trapped: out of memory falls back to mxCreate* (and its error) */
        mxArray *exception = mexCallMATLABWithTrap(1, &out, nargs, args, "zeros");
        for (int i = 0; i < nargs; i++) mxDestroyArray(args[i]);
        if (exception) {
            mxDestroyArray(exception);
            out = NULL;
        }
        if (out && mxGetClassID(out) == cls && mxGetData(out)) return out;
        if (out) mxDestroyArray(out);
    }
#endif
    (void)class_name;
    return mxCreateNumericArray(ndims, dims, cls, mxREAL);
}

mxArray *c3dmex_matrix(size_t rows, size_t cols, mxClassID cls)
{
    mwSize dims[2] = {(mwSize)rows, (mwSize)cols};
    return c3dmex_numeric(2, dims, cls);
}

mxArray *c3dmex_cellstr(size_t n)
{
    return mxCreateCellMatrix((mwSize)n, 1);
}

char *c3dmex_cell_string(const mxArray *cell, size_t i)
{
    const mxArray *e = NULL;
    if (cell && mxIsCell(cell) && i < mxGetNumberOfElements(cell)) e = mxGetCell(cell, (mwIndex)i);
    if (!e && cell && mxIsChar(cell) && i == 0) e = cell;
    char *s = e && mxIsChar(e) ? mxArrayToString(e) : NULL;
    if (!s) {
        s = mxMalloc(1);
        s[0] = '\0';
    }
    return s;
}
