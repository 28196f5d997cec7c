/*
 * The MATLAB / GNU Octave binding: what the three MEX functions share.
 * Plain MEX API only (mex.h), so that Octave's mkoctfile --mex and
 * MATLAB's mex both build it.  Every value comes from include/c3d.h.
 */
#ifndef C3DMEX_H
#define C3DMEX_H

#include <stddef.h>
#include <stdint.h>

#include "c3d.h"
#include "mex.h"

/* ---- errors ------------------------------------------------------------- */

/* "libc3d:open", "libc3d:format", ... for a status. */
const char *c3dmex_status_id(c3d_status st);

/* Raises an Octave/MATLAB error (never returns).  The handles given are
 * closed first (either may be NULL): mexErrMsgIdAndTxt does not return. */
void c3dmex_fail(c3d_file *a, c3d_file *b, const char *id, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((noreturn, format(printf, 4, 5)))
#endif
    ;

/* The error of a failed library call on `path`: "FN: PATH: message
 * [GROUP:PARAM] (offset N)", identifier from the status. */
void c3dmex_fail_status(c3d_file *a, c3d_file *b, const char *fn, const char *path, c3d_status st,
                        const c3d_error *err, const char *what)
#if defined(__GNUC__)
    __attribute__((noreturn))
#endif
    ;

/* ---- arguments ---------------------------------------------------------- */

/* A char row vector as a NUL-terminated string (mxMalloc'd, freed with the
 * call); raises libc3d:args naming `what` otherwise. */
char *c3dmex_string_arg(const mxArray *a, const char *fn, const char *what);
/* A real scalar (logical or numeric) as a double; libc3d:args otherwise. */
double c3dmex_scalar_arg(const mxArray *a, const char *fn, const char *what);
/* Name/value pairs from prhs[first..nrhs): *value of the option `name`
 * (case-insensitive), NULL when absent; an unknown name is libc3d:args. */
typedef struct c3dmex_option {
    const char *name;
    const mxArray *value;
} c3dmex_option;
void c3dmex_options(int nrhs, const mxArray *prhs[], int first, c3dmex_option *opts, size_t nopts,
                    const char *fn);

int c3dmex_strieq(const char *a, const char *b);

/* "capture" or "trial"; libc3d:args otherwise.  NULL: capture. */
c3d_time_base c3dmex_time_base(const mxArray *a, const char *fn);

/* A c3d_open_path that raises the error (libc3d:strict for a file a
 * lenient open reads but the strict open refuses). */
c3d_file *c3dmex_open(const char *fn, const char *path, int strict, unsigned threads);

/* c3d_stream_open_path, raising the error as c3dmex_open does. */
c3d_stream *c3dmex_open_stream(const char *fn, const char *path);

/* ---- building outputs --------------------------------------------------- */

/* A valid struct field name from a C3D name: letters, digits and '_'
 * kept, other bytes '_', an 'x' in front of a leading digit or '_';
 * out holds at least 64 bytes (MATLAB's limit is 63 characters). */
void c3dmex_field_name(const char *name, char *out, size_t size);
mxArray *c3dmex_double(double v);
/* A zeroed real numeric array for a large output.  Octave copies the data
 * of an mxArray made by mxCreate* into its own array when the MEX function
 * returns (twice the memory, and the time of a copy); an array Octave made
 * itself (zeros through mexCallMATLAB) is handed back as it is.  Built
 * with C3DMEX_OCTAVE (matlab/CMakeLists.txt); MATLAB keeps mxCreate*. */
mxArray *c3dmex_numeric(mwSize ndims, const mwSize *dims, mxClassID cls);
mxArray *c3dmex_matrix(size_t rows, size_t cols, mxClassID cls);
/* n x 1 cell array of strings. */
mxArray *c3dmex_cellstr(size_t n);
/* The string of element i of a cell, "" when absent or not char (an
 * mxMalloc'd copy). */
char *c3dmex_cell_string(const mxArray *cell, size_t i);

/* ---- the two directions ------------------------------------------------- */

/* The c3dread struct of an open file (fields in docs/matlab.md). */
mxArray *c3dmex_file_struct(c3d_file *f, const char *path, c3d_time_base base);
/* The same struct read through a stream, a block of frames at a time: the
 * library holds no array of the whole file.  Its diagnostics are the
 * stream's: those of the header and parameters.  Closes s on failure. */
mxArray *c3dmex_stream_struct(c3d_stream *s, const char *path, c3d_time_base base);
/* A parameter's value as c3dread gives it. */
mxArray *c3dmex_param_value(const c3d_param *p);

typedef struct c3dmex_build_options {
    const char *fn; /* the caller's name, for messages             */
} c3dmex_build_options;
/* A handle holding what struct t describes: t.file reopened as the base
 * when it reads (everything t does not hold, header fields, rotations,
 * comes from it), else a new file; then every array, label, parameter and
 * event of t that differs from the base applied through the library's
 * edit calls.  Raises the error on failure. */
c3d_file *c3dmex_build(const mxArray *t, const c3dmex_build_options *opts);

#endif
