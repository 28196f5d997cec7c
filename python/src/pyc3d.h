/*
 * _libc3d: the CPython extension over include/c3d.h.  Declarations shared
 * by its source files.
 *
 *   _libc3d.c  module, C3DError, strings and enum names
 *   file.c     the File type: open/new/close, locking, summary, arrays
 *              (zero-copy views), labels, events, diagnostics
 *   params.c   parameters: read and edit
 *   edit.c     points, channels, frames, data, events; analog scaling, audit
 *   save.c     save, to_bytes, force platforms
 *   pool.c     the Pool type (c3d_pool for many opens)
 *   process.c  gap filling, filtering, gait events
 *
 * The binding holds no C3D logic: every value comes from a library call
 * and every edit is one.
 */
#ifndef PYC3D_H
#define PYC3D_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <structmember.h>

#define NPY_NO_DEPRECATED_API  NPY_1_7_API_VERSION
#define PY_ARRAY_UNIQUE_SYMBOL pyc3d_ARRAY_API
#ifndef PYC3D_IMPORT_ARRAY
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include "c3d.h"

/* The Python object behind libc3d.File.
 *
 * Locking: one handle must not be used from two threads at once, and the
 * GIL is released while the library works (open, save, forces, audit...),
 * so every method holds `lock` while it touches the handle.
 *
 * Exports: the data arrays are read-only numpy views into the handle.
 * Each view's base is an ArrayOwner that holds a reference to the File and
 * counts in `exports`; edits (which may move or free the arrays) are
 * refused with BufferError while exports > 0, and close() with live
 * exports marks the file closed but frees the handle when the last view
 * goes. */
typedef struct {
    PyObject_HEAD c3d_file *file; /* NULL once freed */
    PyThread_type_lock lock;
    unsigned long owner; /* thread id holding `lock`, 0 when free */
    Py_ssize_t exports;  /* live ArrayOwner objects */
    int closed;
    int params_only;
    PyObject *weakreflist;
} FileObject;

extern PyTypeObject pyc3d_FileType;
extern PyTypeObject pyc3d_OwnerType;
extern PyTypeObject pyc3d_PoolType;
typedef struct pyc3d_Pool {
    PyObject_HEAD c3d_pool *pool;
} pyc3d_Pool;
/* The allocator for an open: pool's (a libc3d.Pool), or PyMem_Raw's for
 * None; NULL with TypeError set for anything else. */
const c3d_allocator *pyc3d_pool_allocator(PyObject *pool);
extern PyObject *pyc3d_Error;               /* libc3d.C3DError */
extern const c3d_allocator pyc3d_allocator; /* PyMem_Raw*: seen by tracemalloc */

/* ---- _libc3d.c ---------------------------------------------------------- */

/* Raises C3DError(code, message, offset, param); returns NULL.  message
 * NULL: c3d_strerror(code).  offset < 0: unknown (None). */
PyObject *pyc3d_raise(c3d_status code, const char *what, const char *message, long long offset,
                      const char *param);
/* From a filled c3d_error. */
PyObject *pyc3d_raise_err(const char *what, const c3d_error *err, c3d_status code);

/* A library string as str: valid UTF-8 passes, any other byte is read as
 * Latin-1 (the rule c3dtool's JSON output follows).  NULL gives "". */
PyObject *pyc3d_str(const char *s);
PyObject *pyc3d_str_n(const char *s, size_t n);

/* UTF-8 bytes of a str argument, with no NUL inside; the pointer lives as
 * long as the str.  NULL with TypeError/ValueError set. */
const char *pyc3d_utf8(PyObject *obj, const char *what);

/* Enum arguments: None or a name or the number. 0 = "the file's own". */
int pyc3d_parse_processor(PyObject *obj, c3d_processor *out);
int pyc3d_parse_storage(PyObject *obj, c3d_storage *out);
int pyc3d_parse_scale_mode(PyObject *obj, c3d_scale_mode *out);

/* Non-negative integer argument that fits the target. */
int pyc3d_as_size(PyObject *obj, size_t *out, const char *what);
int pyc3d_as_u32(PyObject *obj, uint32_t *out, const char *what);
int pyc3d_as_u64(PyObject *obj, uint64_t *out, const char *what);

/* ---- file.c ------------------------------------------------------------- */

/* Take the handle for one call: ValueError on a closed file, RuntimeError
 * on a re-entrant call from the same thread; waits (GIL released) while
 * another thread holds it.  pyc3d_enter_edit also refuses (BufferError)
 * while data arrays are exported.  Every successful enter is paired with
 * pyc3d_leave. */
int pyc3d_enter(FileObject *self);
int pyc3d_enter_edit(FileObject *self);
void pyc3d_leave(FileObject *self);

/* Point / channel argument: an int index, or a label (case-insensitive,
 * c3d_point_index / c3d_analog_index).  Called with the handle held. */
int pyc3d_point_arg(FileObject *self, PyObject *obj, size_t *out);
int pyc3d_channel_arg(FileObject *self, PyObject *obj, size_t *out);

/* A File (or subclass) around a new handle. */
PyObject *pyc3d_file_wrap(PyTypeObject *type, c3d_file *file, int params_only);

/* ---- method tables of the other files ----------------------------------- */
extern PyMethodDef pyc3d_param_methods[];
extern PyMethodDef pyc3d_edit_methods[];
extern PyMethodDef pyc3d_save_methods[];
extern PyMethodDef pyc3d_process_methods[]; /* process.c */
/* libc3d._libc3d.filtfilt (process.c) */
PyObject *pyc3d_filtfilt(PyObject *mod, PyObject *args);

/* Raise for a failed edit status: C3DError naming the call. */
PyObject *pyc3d_edit_failed(c3d_status st, const char *what);

#endif /* PYC3D_H */
