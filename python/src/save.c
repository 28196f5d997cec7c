/*
 * Saving (c3d_save_path, c3d_save_memory) and force platforms
 * (c3d_plate_at, c3d_plate_forces).  The GIL is released while the
 * library writes or computes.
 */
#include "pyc3d.h"

#include <string.h>

#define METH_KW(f) (PyCFunction)(void (*)(void))(f)

static int save_options(PyObject *proc, PyObject *storage, double scale, c3d_save_options *o)
{
    memset(o, 0, sizeof *o);
    o->size = sizeof *o;
    if (pyc3d_parse_processor(proc, &o->processor) < 0 ||
        pyc3d_parse_storage(storage, &o->storage) < 0)
        return -1;
    o->point_scale = scale;
    return 0;
}

/* save(path, processor=None, storage=None, point_scale=0.0,
 *      break_links=False): atomic */
static PyObject *f_save(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"path", "processor", "storage", "point_scale", "break_links", NULL};
    PyObject *path = NULL, *proc = Py_None, *storage = Py_None;
    double scale = 0.0;
    int break_links = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|OOdp:save", kwlist, PyUnicode_FSConverter, &path,
                                     &proc, &storage, &scale, &break_links))
        return NULL;
    c3d_save_options o;
    if (save_options(proc, storage, scale, &o) < 0 || pyc3d_enter(self) < 0) {
        Py_DECREF(path);
        return NULL;
    }
    if (break_links) o.flags = C3D_SAVE_BREAK_LINKS;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    const char *p = PyBytes_AS_STRING(path);
    Py_BEGIN_ALLOW_THREADS st = c3d_save_path(self->file, p, &o, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    PyObject *r = st == C3D_OK ? Py_NewRef(Py_None) : pyc3d_raise_err(p, &err, st);
    Py_DECREF(path);
    return r;
}

/* to_bytes(processor=None, storage=None, point_scale=0.0) -> bytes */
static PyObject *f_to_bytes(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"processor", "storage", "point_scale", NULL};
    PyObject *proc = Py_None, *storage = Py_None;
    double scale = 0.0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOd:to_bytes", kwlist, &proc, &storage, &scale))
        return NULL;
    c3d_save_options o;
    if (save_options(proc, storage, scale, &o) < 0 || pyc3d_enter(self) < 0) return NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    void *out = NULL;
    size_t size = 0;
    Py_BEGIN_ALLOW_THREADS st = c3d_save_memory(self->file, &o, &out, &size, &err);
    Py_END_ALLOW_THREADS PyObject *r;
    if (st != C3D_OK)
        r = pyc3d_raise_err("to_bytes", &err, st);
    else if (size > (size_t)PY_SSIZE_T_MAX)
        r = PyErr_NoMemory();
    else
        r = PyBytes_FromStringAndSize(out, (Py_ssize_t)size);
    if (out != NULL) c3d_free(out);
    pyc3d_leave(self);
    return r;
}

/* ---- force platforms ------------------------------------------------------- */

static PyObject *vec3(const double *v)
{
    return Py_BuildValue("(ddd)", v[0], v[1], v[2]);
}

/* A float64 array of the given shape filled from v (row-major). */
static PyObject *matrix(const double *v, int nd, npy_intp *dims)
{
    PyObject *a = PyArray_EMPTY(nd, dims, NPY_FLOAT64, 0);
    if (a != NULL)
        memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)PyArray_NBYTES((PyArrayObject *)a));
    return a;
}

/* _plate(i) -> dict (c3d_plate_at) */
static PyObject *f_plate(FileObject *self, PyObject *arg)
{
    size_t i;
    if (pyc3d_as_size(arg, &i, "plate") < 0 || pyc3d_enter(self) < 0) return NULL;
    c3d_plate p;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_plate_at(self->file, i, &p, &err);
    pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_raise_err("plate", &err, st);
    uint32_t nc = p.nchannels < C3D_PLATE_MAX_CHANNELS ? p.nchannels : C3D_PLATE_MAX_CHANNELS;
    PyObject *chans = PyTuple_New(nc);
    for (uint32_t k = 0; chans != NULL && k < nc; k++) {
        PyObject *c = PyLong_FromUnsignedLong(p.channels[k]);
        if (c == NULL) {
            Py_CLEAR(chans);
            break;
        }
        PyTuple_SET_ITEM(chans, k, c);
    }
    npy_intp cd[2] = {4, 3}, ad[2] = {3, 3}, md[2] = {p.cal_size, p.cal_size};
    if (p.cal_size > C3D_PLATE_MAX_CHANNELS) md[0] = md[1] = 0;
    PyObject *corners = matrix(&p.corners[0][0], 2, cd), *axes = matrix(&p.axes[0][0], 2, ad);
    PyObject *cal = p.cal_size ? matrix(p.cal_matrix, 2, md) : Py_NewRef(Py_None);
    PyObject *origin = vec3(p.origin), *centre = vec3(p.centre), *d = NULL;
    if (chans && corners && axes && cal && origin && centre)
        d = Py_BuildValue("{sisOsOsOsOsOs(kk)sOsO}", "type", p.type, "channels", chans, "corners",
                          corners, "origin", origin, "origin_repaired",
                          p.origin_repaired ? Py_True : Py_False, "cal_matrix", cal, "zero",
                          (unsigned long)p.zero[0], (unsigned long)p.zero[1], "centre", centre,
                          "axes", axes);
    Py_XDECREF(chans);
    Py_XDECREF(corners);
    Py_XDECREF(axes);
    Py_XDECREF(cal);
    Py_XDECREF(origin);
    Py_XDECREF(centre);
    return d;
}

_Static_assert(sizeof(c3d_force_sample) == 13 * sizeof(double), "c3d_force_sample is 13 doubles");
_Static_assert(offsetof(c3d_force_sample, moment) == 3 * sizeof(double), "layout");
_Static_assert(offsetof(c3d_force_sample, moment_lab) == 6 * sizeof(double), "layout");
_Static_assert(offsetof(c3d_force_sample, cop) == 9 * sizeof(double), "layout");
_Static_assert(offsetof(c3d_force_sample, free_moment) == 12 * sizeof(double), "layout");

/* The numpy dtype matching c3d_force_sample, so the library writes
 * straight into the result array. */
static PyArray_Descr *force_dtype(void)
{
    static PyArray_Descr *cached;
    if (cached != NULL) {
        Py_INCREF(cached);
        return cached;
    }
    PyObject *spec =
        Py_BuildValue("[(ss(i))(ss(i))(ss(i))(ss(i))(ss)]", "force", "f8", 3, "moment", "f8", 3,
                      "moment_lab", "f8", 3, "cop", "f8", 3, "free_moment", "f8");
    if (spec == NULL) return NULL;
    PyArray_Descr *d = NULL;
    int ok = PyArray_DescrConverter(spec, &d);
    Py_DECREF(spec);
    if (!ok) return NULL;
    if (d->elsize != (int)sizeof(c3d_force_sample)) {
        Py_DECREF(d);
        PyErr_SetString(PyExc_SystemError, "force dtype does not match c3d_force_sample");
        return NULL;
    }
    cached = d;
    Py_INCREF(cached);
    return d;
}

/* zero (c3d_zero_source) and its frame indices, checked. */
static int zero_options(int zero, PyObject *zf_o, PyObject *zl_o, c3d_force_options *o)
{
    o->zero = zero;
    if ((zf_o && pyc3d_as_u64(zf_o, &o->zero_frames[0], "zero_first") < 0) ||
        (zl_o && pyc3d_as_u64(zl_o, &o->zero_frames[1], "zero_last") < 0))
        return -1;
    return 0;
}

/* _plate_baseline(plate, flags=0, cop_threshold=0.0, zero=0, zero_first=0,
 * zero_last=0) -> None (no baseline) or (first, last, (fx, fy, fz), normal)
 * (c3d_plate_baseline; frame indices 0-based) */
static PyObject *f_plate_baseline(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"plate",     "flags", "cop_threshold", "zero", "zero_first",
                             "zero_last", NULL};
    PyObject *plate_o, *zf_o = NULL, *zl_o = NULL;
    unsigned int flags = 0;
    double threshold = 0.0;
    int zero = 0;
    size_t plate;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|IdiOO:_plate_baseline", kwlist, &plate_o, &flags,
                                     &threshold, &zero, &zf_o, &zl_o))
        return NULL;
    c3d_force_options o = {sizeof(c3d_force_options), flags, threshold, 0, {0, 0}};
    if (pyc3d_as_size(plate_o, &plate, "plate") < 0 || zero_options(zero, zf_o, zl_o, &o) < 0 ||
        pyc3d_enter(self) < 0)
        return NULL;
    c3d_plate_zero z;
    c3d_error err;
    c3d_status st;
    memset(&err, 0, sizeof err);
    Py_BEGIN_ALLOW_THREADS st = c3d_plate_baseline(self->file, plate, &o, &z, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_raise_err("plate_baseline", &err, st);
    if (!z.has_window) Py_RETURN_NONE;
    return Py_BuildValue("(KK(ddd)d)", (unsigned long long)z.frames[0],
                         (unsigned long long)z.frames[1], z.force[0], z.force[1], z.force[2],
                         z.normal_force);
}

/* _forces(plate, flags=0, cop_threshold=0.0, first=0, count=None, zero=0,
 * zero_first=0, zero_last=0) -> structured array (force, moment,
 * moment_lab, cop, free_moment) */
static PyObject *f_forces(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"plate", "flags",      "cop_threshold", "first", "count",
                             "zero",  "zero_first", "zero_last",     NULL};
    PyObject *plate_o, *first_o = NULL, *count_o = Py_None, *zf_o = NULL, *zl_o = NULL;
    unsigned int flags = 0;
    double threshold = 0.0;
    int zero = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|IdOOiOO:_forces", kwlist, &plate_o, &flags,
                                     &threshold, &first_o, &count_o, &zero, &zf_o, &zl_o))
        return NULL;
    size_t plate;
    uint64_t first = 0, count = 0;
    c3d_force_options o = {sizeof(c3d_force_options), flags, threshold, 0, {0, 0}};
    if (pyc3d_as_size(plate_o, &plate, "plate") < 0 ||
        (first_o && pyc3d_as_u64(first_o, &first, "first") < 0) ||
        (count_o != Py_None && pyc3d_as_u64(count_o, &count, "count") < 0) ||
        zero_options(zero, zf_o, zl_o, &o) < 0)
        return NULL;
    PyArray_Descr *dt = force_dtype();
    if (dt == NULL) return NULL;
    if (pyc3d_enter(self) < 0) {
        Py_DECREF(dt);
        return NULL;
    }
    if (count_o == Py_None) {
        c3d_info info;
        c3d_file_info(self->file, &info);
        uint64_t total =
            (flags & C3D_FORCES_POINT_RATE) ? info.frames : c3d_analog_samples(self->file);
        count = first <= total ? total - first : 0;
    }
    if (count > (uint64_t)NPY_MAX_INTP) {
        pyc3d_leave(self);
        Py_DECREF(dt);
        PyErr_SetString(PyExc_OverflowError, "count is too large");
        return NULL;
    }
    npy_intp dims[1] = {(npy_intp)count};
    PyObject *arr = PyArray_Empty(1, dims, dt, 0); /* steals dt */
    if (arr == NULL) {
        pyc3d_leave(self);
        return NULL;
    }
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    c3d_force_sample *out = PyArray_DATA((PyArrayObject *)arr);
    Py_BEGIN_ALLOW_THREADS st = c3d_plate_forces(self->file, plate, &o, first, count, out, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    if (st != C3D_OK) {
        Py_DECREF(arr);
        return pyc3d_raise_err("forces", &err, st);
    }
    return arr;
}

static PyObject *f_plate_total(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_plate_count(self->file);
    pyc3d_leave(self);
    return PyLong_FromSize_t(n);
}

PyMethodDef pyc3d_save_methods[] = {
    {"save", METH_KW(f_save), METH_VARARGS | METH_KEYWORDS,
     "save(path, processor=None, storage=None, point_scale=0.0, break_links=False): atomic write\n"
     "(c3d_save_path); processor 'intel'|'dec'|'mips', storage 'int'|'float', None: the file's\n"
     "own; a path with other hard links raises C3DError ERR_LINKED unless break_links"},
    {"to_bytes", METH_KW(f_to_bytes), METH_VARARGS | METH_KEYWORDS,
     "to_bytes(processor=None, storage=None, point_scale=0.0) -> bytes (c3d_save_memory)"},
    {"_plate", (PyCFunction)f_plate, METH_O, "_plate(i) -> dict (c3d_plate_at)"},
    {"_plate_count", (PyCFunction)f_plate_total, METH_NOARGS, "c3d_plate_count"},
    {"_plate_baseline", METH_KW(f_plate_baseline), METH_VARARGS | METH_KEYWORDS,
     "_plate_baseline(plate, flags=0, cop_threshold=0.0, zero=0, zero_first=0, zero_last=0)"
     " -> None or (first, last, force, normal_force)"},
    {"_forces", METH_KW(f_forces), METH_VARARGS | METH_KEYWORDS,
     "_forces(plate, flags=0, cop_threshold=0.0, first=0, count=None) -> structured array"},
    {NULL, NULL, 0, NULL},
};
