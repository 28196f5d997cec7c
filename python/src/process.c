/* Processing (c3d.h "Processing"): gap filling and zero-lag filtering of a
 * handle, and the filter on a plain array.  Thin wrappers: the work is the
 * library's. */
#include "pyc3d.h"

#include <stdlib.h>

/* A sequence of indices as uint32 (NULL for None: "all"); *n its length. */
static int index_list(PyObject *obj, uint32_t **out, size_t *n, const char *what)
{
    *out = NULL;
    *n = 0;
    if (obj == NULL || obj == Py_None) return 0;
    PyObject *seq = PySequence_Fast(obj, what);
    if (seq == NULL) return -1;
    Py_ssize_t len = PySequence_Fast_GET_SIZE(seq);
    *out = malloc((size_t)(len > 0 ? len : 1) * sizeof **out);
    if (*out == NULL) {
        Py_DECREF(seq);
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t i = 0; i < len; i++) {
        if (pyc3d_as_u32(PySequence_Fast_GET_ITEM(seq, i), &(*out)[i], what) < 0) {
            Py_DECREF(seq);
            free(*out);
            *out = NULL;
            return -1;
        }
    }
    *n = (size_t)len;
    Py_DECREF(seq);
    return 0;
}

static PyObject *failed(c3d_status st, const c3d_error *err, const char *what)
{
    if (st == C3D_ERR_NOMEM) return PyErr_NoMemory();
    return pyc3d_raise_err(what, err, st);
}

/* _filter(analog: bool, indices or None, cutoff, order) */
static PyObject *f_filter(FileObject *self, PyObject *args)
{
    int analog, order;
    PyObject *sel_o;
    double cutoff;
    if (!PyArg_ParseTuple(args, "pOdi:_filter", &analog, &sel_o, &cutoff, &order)) return NULL;
    uint32_t *sel;
    size_t n;
    if (index_list(sel_o, &sel, &n, "indices") < 0) return NULL;
    if (pyc3d_enter_edit(self) < 0) {
        free(sel);
        return NULL;
    }
    c3d_filter_options o = {sizeof(c3d_filter_options), cutoff, order};
    c3d_error err = {0};
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = analog ? c3d_filter_analog(self->file, sel, n, &o, &err)
                                       : c3d_filter_points(self->file, sel, n, &o, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    free(sel);
    if (st != C3D_OK) return failed(st, &err, analog ? "filter_analog" : "filter_points");
    Py_RETURN_NONE;
}

/* _fill_gaps(point, method, max_gap, donor, segment) -> (gaps, filled, frames, longest_left) */
static PyObject *f_fill_gaps(FileObject *self, PyObject *args)
{
    unsigned int point, method, max_gap, donor;
    PyObject *seg_o;
    if (!PyArg_ParseTuple(args, "IIIIO:_fill_gaps", &point, &method, &max_gap, &donor, &seg_o))
        return NULL;
    uint32_t *seg;
    size_t nseg;
    if (index_list(seg_o, &seg, &nseg, "segment") < 0) return NULL;
    if (pyc3d_enter_edit(self) < 0) {
        free(seg);
        return NULL;
    }
    c3d_fill_options o = {
        sizeof(c3d_fill_options), (c3d_fill_method)method, max_gap, donor, seg, nseg};
    c3d_fill_report r;
    c3d_error err = {0};
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_fill_gaps(self->file, point, &o, &r, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    free(seg);
    if (st != C3D_OK) return failed(st, &err, "fill_gaps");
    return Py_BuildValue("(IIII)", r.gaps, r.gaps_filled, r.frames_filled, r.longest_left);
}

/* _detect_gait_events(markers: bool, threshold, min_duration)
 *   -> [(strike, side, frame, time, plate)] */
static PyObject *f_detect_gait_events(FileObject *self, PyObject *args)
{
    int markers;
    double threshold, min_duration;
    if (!PyArg_ParseTuple(args, "pdd:_detect_gait_events", &markers, &threshold, &min_duration))
        return NULL;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_gait_options o = {sizeof(c3d_gait_options), markers ? C3D_GAIT_MARKERS : C3D_GAIT_FORCES,
                          threshold, min_duration};
    c3d_error err = {0};
    c3d_gait_event *ev = NULL;
    size_t n = 0, got = 0;
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_detect_gait_events(self->file, &o, NULL, 0, &n, &err);
    if (st == C3D_OK && n > 0) {
        ev = malloc(n * sizeof *ev);
        st = ev ? c3d_detect_gait_events(self->file, &o, ev, n, &got, &err) : C3D_ERR_NOMEM;
    }
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    if (st != C3D_OK) {
        free(ev);
        return failed(st, &err, "detect_gait_events");
    }
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list && i < n; i++) {
        char side[2] = {(char)ev[i].side, 0};
        PyObject *t = Py_BuildValue("(isddI)", ev[i].strike, side, ev[i].frame, ev[i].time,
                                    (unsigned)ev[i].plate);
        if (t == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, t);
    }
    free(ev);
    return list;
}

PyMethodDef pyc3d_process_methods[] = {
    {"_detect_gait_events", (PyCFunction)f_detect_gait_events, METH_VARARGS,
     "_detect_gait_events(markers, threshold, min_duration): c3d_detect_gait_events"},
    {"_filter", (PyCFunction)f_filter, METH_VARARGS,
     "_filter(analog, indices, cutoff, order): c3d_filter_points / c3d_filter_analog"},
    {"_fill_gaps", (PyCFunction)f_fill_gaps, METH_VARARGS,
     "_fill_gaps(point, method, max_gap, donor, segment): c3d_fill_gaps"},
    {NULL, NULL, 0, NULL},
};

/* filtfilt(x, rate, cutoff, order): a new float64 array, c3d_filtfilt of the
 * 1-D array x. */
PyObject *pyc3d_filtfilt(PyObject *mod, PyObject *args)
{
    PyObject *x_o;
    double rate, cutoff;
    int order;
    (void)mod;
    if (!PyArg_ParseTuple(args, "Oddi:filtfilt", &x_o, &rate, &cutoff, &order)) return NULL;
    PyArrayObject *x = (PyArrayObject *)PyArray_FROMANY(x_o, NPY_FLOAT64, 1, 1, NPY_ARRAY_IN_ARRAY);
    if (x == NULL) return NULL;
    npy_intp n = PyArray_DIM(x, 0);
    PyArrayObject *y = (PyArrayObject *)PyArray_SimpleNew(1, &n, NPY_FLOAT64);
    if (y == NULL) {
        Py_DECREF(x);
        return NULL;
    }
    c3d_filter_options o = {sizeof(c3d_filter_options), cutoff, order};
    c3d_error err = {0};
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_filtfilt((const double *)PyArray_DATA(x), (size_t)n, rate, &o,
                                             (double *)PyArray_DATA(y), &err);
    Py_END_ALLOW_THREADS Py_DECREF(x);
    if (st != C3D_OK) {
        Py_DECREF(y);
        if (st == C3D_ERR_INVALID_ARG)
            return PyErr_Format(PyExc_ValueError, "%s", err.message ? err.message : "bad argument");
        return failed(st, &err, "filtfilt");
    }
    return (PyObject *)y;
}
