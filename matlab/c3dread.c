/* t = c3dread(path [, 'strict', true] [, 'time', 'capture'|'trial'] [, 'stream', true]
 *             [, 'threads', n]) */
#include "c3dmex.h"

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    static const char fn[] = "c3dread";
    c3dmex_option opts[] = {{"strict", NULL}, {"time", NULL}, {"threads", NULL}, {"stream", NULL}};
    (void)nlhs;
    if (nrhs < 1)
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: usage: t = c3dread(path [, 'strict', true])",
                    fn);
    char *path = c3dmex_string_arg(prhs[0], fn, "the path");
    c3dmex_options(nrhs, prhs, 1, opts, 4, fn);
    int strict = opts[0].value ? c3dmex_scalar_arg(opts[0].value, fn, "'strict'") != 0 : 0;
    c3d_time_base base = c3dmex_time_base(opts[1].value, fn);
    double threads = opts[2].value ? c3dmex_scalar_arg(opts[2].value, fn, "'threads'") : 0;
    if (!(threads >= 0 && threads <= 64))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: 'threads' must be 0 to 64", fn);
    /* 'stream', true: no whole-file array in the library, but only the
     * header's and parameters' repairs listed (a full open also finds the
     * data values' own); 'strict' and 'threads' are the full open's */
    int stream = opts[3].value ? c3dmex_scalar_arg(opts[3].value, fn, "'stream'") != 0 : 0;
    if (stream && !strict && threads <= 1) {
        c3d_stream *s = c3dmex_open_stream(fn, path);
        plhs[0] = c3dmex_stream_struct(s, path, base);
        c3d_stream_close(s);
        mxFree(path);
        return;
    }
    c3d_file *f = c3dmex_open(fn, path, strict, (unsigned)threads);
    plhs[0] = c3dmex_file_struct(f, path, base);
    c3d_close(f);
    mxFree(path);
}
