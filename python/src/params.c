/*
 * Parameters: groups and parameters in file order, values as numpy arrays
 * (shape = the stored dimensions, Fortran order, the first dimension
 * varying fastest as in the file) or lists of str, and the parameter edits.
 */
#include "pyc3d.h"

#include <string.h>

static int parse_type(PyObject *obj, c3d_type *out)
{
    if (PyUnicode_Check(obj)) {
        const char *s = PyUnicode_AsUTF8(obj);
        if (s == NULL) return -1;
        static const struct {
            const char *n;
            c3d_type t;
        } names[] = {
            {"char", C3D_TYPE_CHAR},
            {"byte", C3D_TYPE_BYTE},
            {"int16", C3D_TYPE_INT16},
            {"float", C3D_TYPE_FLOAT},
        };
        for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
            if (strcmp(s, names[i].n) == 0) {
                *out = names[i].t;
                return 0;
            }
        }
    } else if (PyLong_Check(obj)) {
        long v = PyLong_AsLong(obj);
        if (v == -1 && PyErr_Occurred()) return -1;
        if (v == C3D_TYPE_CHAR || v == C3D_TYPE_BYTE || v == C3D_TYPE_INT16 ||
            v == C3D_TYPE_FLOAT) {
            *out = (c3d_type)v;
            return 0;
        }
    }
    PyErr_Format(PyExc_ValueError, "unknown parameter type %R ('char', 'byte', 'int16', 'float')",
                 obj);
    return -1;
}

/* The value of a parameter: list of str (char) or a numpy array copy. */
static PyObject *param_value(const c3d_param *p)
{
    c3d_type t = c3d_param_type(p);
    size_t n = c3d_param_elements(p);
    if (t == C3D_TYPE_CHAR) {
        PyObject *list = PyList_New((Py_ssize_t)n);
        for (size_t i = 0; list != NULL && i < n; i++) {
            PyObject *u = pyc3d_str(c3d_param_string(p, i));
            if (u == NULL) {
                Py_CLEAR(list);
                break;
            }
            PyList_SET_ITEM(list, (Py_ssize_t)i, u);
        }
        return list;
    }
    int nd = c3d_param_ndims(p);
    npy_intp dims[C3D_MAX_DIMS];
    for (int i = 0; i < nd; i++) dims[i] = c3d_param_dim(p, i);
    int typenum = t == C3D_TYPE_BYTE ? NPY_UINT8 : t == C3D_TYPE_INT16 ? NPY_INT16 : NPY_FLOAT32;
    PyObject *arr = PyArray_New(&PyArray_Type, nd, dims, typenum, NULL, NULL, 0, 1, NULL);
    if (arr == NULL) return NULL;
    size_t size = c3d_param_data_size(p);
    const void *data = c3d_param_data(p);
    if (size > (size_t)PyArray_NBYTES((PyArrayObject *)arr))
        size = (size_t)PyArray_NBYTES((PyArrayObject *)arr);
    if (size && data) memcpy(PyArray_DATA((PyArrayObject *)arr), data, size);
    return arr;
}

/* (group, name, type, dims, description, locked, offset, group_id, value) */
static PyObject *param_tuple(const c3d_param *p)
{
    int nd = c3d_param_ndims(p);
    PyObject *dims = PyTuple_New(nd);
    for (int i = 0; dims != NULL && i < nd; i++) {
        PyObject *d = PyLong_FromLong(c3d_param_dim(p, i));
        if (d == NULL) {
            Py_CLEAR(dims);
            break;
        }
        PyTuple_SET_ITEM(dims, i, d);
    }
    PyObject *g = pyc3d_str(c3d_param_group_name(p)), *n = pyc3d_str(c3d_param_name(p)),
             *desc = pyc3d_str(c3d_param_description(p)), *v = param_value(p), *r = NULL;
    if (dims && g && n && desc && v)
        r = Py_BuildValue("(OOsOOOKiO)", g, n, c3d_type_name(c3d_param_type(p)), dims, desc,
                          c3d_param_locked(p) ? Py_True : Py_False,
                          (unsigned long long)c3d_param_offset(p), c3d_param_group_id(p), v);
    Py_XDECREF(dims);
    Py_XDECREF(g);
    Py_XDECREF(n);
    Py_XDECREF(desc);
    Py_XDECREF(v);
    return r;
}

/* (name, id, description, locked, offset) */
static PyObject *group_tuple(const c3d_group *g)
{
    PyObject *n = pyc3d_str(c3d_group_name(g)), *d = pyc3d_str(c3d_group_description(g)), *r = NULL;
    if (n && d)
        r = Py_BuildValue("(OiOOK)", n, c3d_group_id(g), d,
                          c3d_group_locked(g) ? Py_True : Py_False,
                          (unsigned long long)c3d_group_offset(g));
    Py_XDECREF(n);
    Py_XDECREF(d);
    return r;
}

/* _records() -> [("group", index) | ("param", index)], file order; the
 * indices are those of _group_at / _param_at. */
static PyObject *file_records(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_file *f = self->file;
    size_t n = c3d_record_count(f), ng = c3d_group_count(f), np_ = c3d_param_count(f);
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        const c3d_group *g = NULL;
        const c3d_param *p = NULL;
        PyObject *t = NULL;
        c3d_status st = c3d_record_at(f, i, &g, &p);
        if (st != C3D_OK) {
            pyc3d_raise(st, "c3d_record_at", NULL, -1, NULL);
        } else {
            /* Index of the record among its kind (pointer identity). */
            size_t k = 0;
            if (g != NULL) {
                while (k < ng && c3d_group_at(f, k) != g) k++;
                t = Py_BuildValue("(sn)", "group", (Py_ssize_t)k);
            } else {
                while (k < np_ && c3d_param_at(f, k) != p) k++;
                t = Py_BuildValue("(sn)", "param", (Py_ssize_t)k);
            }
        }
        if (t == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, t);
    }
    pyc3d_leave(self);
    return list;
}

/* _param_count() -> c3d_param_count */
static PyObject *file_param_count(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_param_count(self->file);
    pyc3d_leave(self);
    return PyLong_FromSize_t(n);
}

static PyObject *file_group_count(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_group_count(self->file);
    pyc3d_leave(self);
    return PyLong_FromSize_t(n);
}

static PyObject *file_param_at(FileObject *self, PyObject *arg)
{
    size_t i;
    if (pyc3d_as_size(arg, &i, "index") < 0 || pyc3d_enter(self) < 0) return NULL;
    const c3d_param *p = c3d_param_at(self->file, i);
    PyObject *r = p ? param_tuple(p) : pyc3d_raise(C3D_ERR_RANGE, "c3d_param_at", NULL, -1, NULL);
    pyc3d_leave(self);
    return r;
}

static PyObject *file_group_at(FileObject *self, PyObject *arg)
{
    size_t i;
    if (pyc3d_as_size(arg, &i, "index") < 0 || pyc3d_enter(self) < 0) return NULL;
    const c3d_group *g = c3d_group_at(self->file, i);
    PyObject *r = g ? group_tuple(g) : pyc3d_raise(C3D_ERR_RANGE, "c3d_group_at", NULL, -1, NULL);
    pyc3d_leave(self);
    return r;
}

/* _param(name) -> tuple or None (c3d_find_param) */
static PyObject *file_find_param(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL || pyc3d_enter(self) < 0) return NULL;
    const c3d_param *p = c3d_find_param(self->file, name);
    PyObject *r = p ? param_tuple(p) : Py_NewRef(Py_None);
    pyc3d_leave(self);
    return r;
}

/* _group(name) -> tuple or None (c3d_find_group) */
static PyObject *file_find_group(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL || pyc3d_enter(self) < 0) return NULL;
    const c3d_group *g = c3d_find_group(self->file, name);
    PyObject *r = g ? group_tuple(g) : Py_NewRef(Py_None);
    pyc3d_leave(self);
    return r;
}

/* _group_params(name) -> [param tuple, ...] of the group, file order */
static PyObject *file_group_params(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL || pyc3d_enter(self) < 0) return NULL;
    PyObject *list = NULL;
    const c3d_group *g = c3d_find_group(self->file, name);
    if (g == NULL) {
        pyc3d_raise(C3D_ERR_NOT_FOUND, name, "no such group", -1, NULL);
        goto done;
    }
    int id = c3d_group_id(g);
    list = PyList_New(0);
    size_t n = c3d_record_count(self->file);
    for (size_t i = 0; list != NULL && i < n; i++) {
        const c3d_group *rg;
        const c3d_param *p;
        if (c3d_record_at(self->file, i, &rg, &p) != C3D_OK || p == NULL ||
            c3d_param_group_id(p) != id)
            continue;
        PyObject *t = param_tuple(p);
        if (t == NULL || PyList_Append(list, t) < 0) Py_CLEAR(list);
        Py_XDECREF(t);
    }
done:
    pyc3d_leave(self);
    return list;
}

/* ---- edits ---------------------------------------------------------------- */

static PyObject *edit_result(FileObject *self, c3d_status st, const char *what)
{
    pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_edit_failed(st, what);
    Py_RETURN_NONE;
}

/* _set_param_raw(name, type, dims, data, description=None) -> c3d_set_param;
 * data: host-order bytes, |type| x product(dims). */
static PyObject *file_set_param_raw(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"name", "type", "dims", "data", "description", NULL};
    PyObject *name_o, *type_o, *dims_o, *desc_o = Py_None;
    Py_buffer data;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "UOOy*|O:_set_param_raw", kwlist, &name_o, &type_o,
                                     &dims_o, &data, &desc_o))
        return NULL;
    PyObject *result = NULL, *seq = NULL;
    c3d_type type;
    int dims[C3D_MAX_DIMS];
    const char *name = pyc3d_utf8(name_o, "name"), *desc = NULL;
    if (name == NULL || parse_type(type_o, &type) < 0) goto done;
    if (desc_o != Py_None && (desc = pyc3d_utf8(desc_o, "description")) == NULL) goto done;
    if ((seq = PySequence_Fast(dims_o, "dims must be a sequence")) == NULL) goto done;
    Py_ssize_t nd = PySequence_Fast_GET_SIZE(seq);
    if (nd > C3D_MAX_DIMS) {
        PyErr_Format(PyExc_ValueError, "at most %d dimensions", C3D_MAX_DIMS);
        goto done;
    }
    size_t expect = type == C3D_TYPE_CHAR ? 1u : (size_t)type;
    for (Py_ssize_t i = 0; i < nd; i++) {
        long d = PyLong_AsLong(PySequence_Fast_GET_ITEM(seq, i));
        if (d == -1 && PyErr_Occurred()) goto done;
        if (d < 0 || d > 255) {
            pyc3d_raise(C3D_ERR_RANGE, name, "a parameter dimension must be 0..255", -1, NULL);
            goto done;
        }
        dims[i] = (int)d;
        expect *= (size_t)d;
    }
    if ((size_t)data.len != expect) {
        PyErr_Format(PyExc_ValueError, "data holds %zd bytes, the type and dimensions need %zu",
                     data.len, expect);
        goto done;
    }
    if (pyc3d_enter_edit(self) < 0) goto done;
    result = edit_result(self, c3d_set_param(self->file, name, type, (int)nd, dims, data.buf, desc),
                         name);
done:
    Py_XDECREF(seq);
    PyBuffer_Release(&data);
    return result;
}

/* _set_param_numbers(name, type, values) -> c3d_set_param_numbers */
static PyObject *file_set_param_numbers(FileObject *self, PyObject *args)
{
    PyObject *name_o, *type_o, *vals_o;
    if (!PyArg_ParseTuple(args, "UOO:_set_param_numbers", &name_o, &type_o, &vals_o)) return NULL;
    c3d_type type;
    const char *name = pyc3d_utf8(name_o, "name");
    if (name == NULL || parse_type(type_o, &type) < 0) return NULL;
    PyObject *seq = PySequence_Fast(vals_o, "values must be a sequence");
    if (seq == NULL) return NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    double *v = PyMem_Malloc((size_t)(n ? n : 1) * sizeof *v);
    PyObject *result = NULL;
    if (v == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++) {
        v[i] = PyFloat_AsDouble(PySequence_Fast_GET_ITEM(seq, i));
        if (v[i] == -1.0 && PyErr_Occurred()) goto done;
    }
    if (pyc3d_enter_edit(self) < 0) goto done;
    result = edit_result(self, c3d_set_param_numbers(self->file, name, type, v, (size_t)n), name);
done:
    PyMem_Free(v);
    Py_DECREF(seq);
    return result;
}

/* _set_param_strings(name, [str, ...]) -> c3d_set_param_strings */
static PyObject *file_set_param_strings(FileObject *self, PyObject *args)
{
    PyObject *name_o, *vals_o;
    if (!PyArg_ParseTuple(args, "UO:_set_param_strings", &name_o, &vals_o)) return NULL;
    const char *name = pyc3d_utf8(name_o, "name");
    if (name == NULL) return NULL;
    PyObject *seq = PySequence_Fast(vals_o, "values must be a sequence of str");
    if (seq == NULL) return NULL;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(seq);
    const char **v = PyMem_Malloc((size_t)(n ? n : 1) * sizeof *v);
    PyObject *result = NULL;
    if (v == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    for (Py_ssize_t i = 0; i < n; i++)
        if ((v[i] = pyc3d_utf8(PySequence_Fast_GET_ITEM(seq, i), "value")) == NULL) goto done;
    if (pyc3d_enter_edit(self) < 0) goto done;
    result = edit_result(self, c3d_set_param_strings(self->file, name, v, (size_t)n), name);
done:
    PyMem_Free(v);
    Py_DECREF(seq);
    return result;
}

/* _set_param_string(name, str) -> c3d_set_param_string */
static PyObject *file_set_param_string(FileObject *self, PyObject *args)
{
    PyObject *name_o, *val_o;
    if (!PyArg_ParseTuple(args, "UU:_set_param_string", &name_o, &val_o)) return NULL;
    const char *name = pyc3d_utf8(name_o, "name"), *v = pyc3d_utf8(val_o, "value");
    if (name == NULL || v == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_set_param_string(self->file, name, v), name);
}

static PyObject *file_remove_param(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_remove_param(self->file, name), name);
}

static PyObject *file_add_group(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"name", "description", NULL};
    PyObject *name_o, *desc_o = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "U|U:add_group", kwlist, &name_o, &desc_o))
        return NULL;
    const char *name = pyc3d_utf8(name_o, "name"), *desc = "";
    if (name == NULL || (desc_o && (desc = pyc3d_utf8(desc_o, "description")) == NULL)) return NULL;
    if (pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_add_group(self->file, name, desc), name);
}

static PyObject *file_remove_group(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_remove_group(self->file, name), name);
}

static PyObject *file_set_locked(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"name", "locked", NULL};
    PyObject *name_o;
    int locked = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "U|p:set_locked", kwlist, &name_o, &locked))
        return NULL;
    const char *name = pyc3d_utf8(name_o, "name");
    if (name == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_set_locked(self->file, name, locked), name);
}

static PyObject *file_set_description(FileObject *self, PyObject *args)
{
    PyObject *name_o, *desc_o;
    if (!PyArg_ParseTuple(args, "UU:set_description", &name_o, &desc_o)) return NULL;
    const char *name = pyc3d_utf8(name_o, "name"), *desc = pyc3d_utf8(desc_o, "description");
    if (name == NULL || desc == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    return edit_result(self, c3d_set_description(self->file, name, desc), name);
}

#define METH_KW(f) (PyCFunction)(void (*)(void))(f)

PyMethodDef pyc3d_param_methods[] = {
    {"_records", (PyCFunction)file_records, METH_NOARGS,
     "_records() -> [('group'|'param', index)] in file order"},
    {"_param_count", (PyCFunction)file_param_count, METH_NOARGS, NULL},
    {"_group_count", (PyCFunction)file_group_count, METH_NOARGS, NULL},
    {"_param_at", (PyCFunction)file_param_at, METH_O,
     "_param_at(i) -> (group, name, type, dims, description, locked, offset, group_id, value)"},
    {"_group_at", (PyCFunction)file_group_at, METH_O,
     "_group_at(i) -> (name, id, description, locked, offset)"},
    {"_param", (PyCFunction)file_find_param, METH_O, "_param('GROUP:NAME') -> tuple or None"},
    {"_group", (PyCFunction)file_find_group, METH_O, "_group('GROUP') -> tuple or None"},
    {"_group_params", (PyCFunction)file_group_params, METH_O,
     "_group_params('GROUP') -> [param tuple, ...]"},
    {"_set_param_raw", METH_KW(file_set_param_raw), METH_VARARGS | METH_KEYWORDS,
     "_set_param_raw(name, type, dims, data, description=None) (c3d_set_param)"},
    {"_set_param_numbers", (PyCFunction)file_set_param_numbers, METH_VARARGS,
     "_set_param_numbers(name, type, values) (c3d_set_param_numbers)"},
    {"_set_param_strings", (PyCFunction)file_set_param_strings, METH_VARARGS,
     "_set_param_strings(name, strings) (c3d_set_param_strings)"},
    {"_set_param_string", (PyCFunction)file_set_param_string, METH_VARARGS,
     "_set_param_string(name, s) (c3d_set_param_string)"},
    {"remove_param", (PyCFunction)file_remove_param, METH_O,
     "remove_param('GROUP:NAME') (c3d_remove_param)"},
    {"add_group", METH_KW(file_add_group), METH_VARARGS | METH_KEYWORDS,
     "add_group(name, description='') (c3d_add_group)"},
    {"remove_group", (PyCFunction)file_remove_group, METH_O,
     "remove_group(name): the group and its parameters (c3d_remove_group)"},
    {"set_locked", METH_KW(file_set_locked), METH_VARARGS | METH_KEYWORDS,
     "set_locked(name, locked=True): 'GROUP' or 'GROUP:NAME' (c3d_set_locked)"},
    {"set_description", (PyCFunction)file_set_description, METH_VARARGS,
     "set_description(name, text): 'GROUP' or 'GROUP:NAME' (c3d_set_description)"},
    {NULL, NULL, 0, NULL},
};
