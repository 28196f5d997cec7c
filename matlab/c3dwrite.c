/* c3dwrite(t, path [, 'processor', 'intel'|'dec'|'mips'] [, 'storage', 'float'|'integer'])
 * Builds the file t describes (c3dmex_build) and saves it with the
 * library's atomic save. */
#include "c3dmex.h"

#include <string.h>

static const char fn[] = "c3dwrite";

static void encoding(const c3dmex_option *opts, c3d_save_options *so)
{
    if (opts[0].value) {
        char *s = c3dmex_string_arg(opts[0].value, fn, "'processor'");
        if (c3dmex_strieq(s, "intel"))
            so->processor = C3D_PROC_INTEL;
        else if (c3dmex_strieq(s, "dec"))
            so->processor = C3D_PROC_DEC;
        else if (c3dmex_strieq(s, "mips"))
            so->processor = C3D_PROC_MIPS;
        else
            c3dmex_fail(NULL, NULL, "libc3d:args",
                        "%s: 'processor' must be 'intel', 'dec' or 'mips'", fn);
        mxFree(s);
    }
    if (opts[1].value) {
        char *s = c3dmex_string_arg(opts[1].value, fn, "'storage'");
        if (c3dmex_strieq(s, "float"))
            so->storage = C3D_STORAGE_FLOAT;
        else if (c3dmex_strieq(s, "integer") || c3dmex_strieq(s, "int"))
            so->storage = C3D_STORAGE_INT;
        else
            c3dmex_fail(NULL, NULL, "libc3d:args", "%s: 'storage' must be 'float' or 'integer'",
                        fn);
        mxFree(s);
    }
    if (opts[2].value) so->point_scale = c3dmex_scalar_arg(opts[2].value, fn, "'point_scale'");
}

void mexFunction(int nlhs, mxArray *plhs[], int nrhs, const mxArray *prhs[])
{
    c3dmex_option opts[] = {{"processor", NULL}, {"storage", NULL}, {"point_scale", NULL}};
    (void)plhs;
    if (nrhs < 2 || nlhs > 0)
        c3dmex_fail(NULL, NULL, "libc3d:args",
                    "%s: usage: c3dwrite(t, path [, 'processor', P, 'storage', S])", fn);
    if (!mxIsStruct(prhs[0]))
        c3dmex_fail(NULL, NULL, "libc3d:args", "%s: the first argument must be a c3dread struct",
                    fn);
    char *path = c3dmex_string_arg(prhs[1], fn, "the path");
    c3dmex_options(nrhs, prhs, 2, opts, 3, fn);
    c3d_save_options so = C3D_SAVE_OPTIONS_INIT;
    encoding(opts, &so);
    c3dmex_build_options bo = {fn};
    c3d_file *f = c3dmex_build(prhs[0], &bo);
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_save_path(f, path, &so, &err);
    if (st != C3D_OK) {
        c3d_close(f);
        if (st == C3D_ERR_IO)
            c3dmex_fail(NULL, NULL, "libc3d:write", "%s: %s: cannot write: %s", fn, path,
                        err.sys_errno ? strerror(err.sys_errno) : c3d_strerror(st));
        c3dmex_fail_status(NULL, NULL, fn, path, st, &err, "cannot write: ");
    }
    c3d_close(f);
    mxFree(path);
}
