/*
 * Edits over the writer API: labels, points and channels, frames, data,
 * events; analog scaling edits and the audit.  Each method is one library
 * call (c3d_set_*, c3d_add_*, ...); arguments are converted before the
 * handle is taken, so no Python code runs while it is held.
 */
#include "pyc3d.h"

#include <math.h>
#include <string.h>

#define METH_KW(f) (PyCFunction)(void (*)(void))(f)

static PyObject *done_edit(FileObject *self, c3d_status st, const char *what)
{
    pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_edit_failed(st, what);
    Py_RETURN_NONE;
}

static PyObject *done_index(FileObject *self, c3d_status st, const char *what, size_t index)
{
    pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_edit_failed(st, what);
    return PyLong_FromSize_t(index);
}

/* ---- labels, descriptions, units ------------------------------------------ */

enum text_kind { T_POINT_LABEL, T_POINT_DESC, T_ANALOG_LABEL, T_ANALOG_DESC, T_ANALOG_UNIT };

static PyObject *set_text(FileObject *self, PyObject *args, int kind, const char *what)
{
    PyObject *which, *text_o;
    if (!PyArg_ParseTuple(args, "OU", &which, &text_o)) return NULL;
    const char *text = pyc3d_utf8(text_o, "text");
    if (text == NULL || pyc3d_enter_edit(self) < 0) return NULL;
    size_t i;
    int r = kind <= T_POINT_DESC ? pyc3d_point_arg(self, which, &i)
                                 : pyc3d_channel_arg(self, which, &i);
    if (r < 0) {
        pyc3d_leave(self);
        return NULL;
    }
    c3d_status st;
    switch (kind) {
    case T_POINT_LABEL: st = c3d_set_point_label(self->file, i, text); break;
    case T_POINT_DESC: st = c3d_set_point_description(self->file, i, text); break;
    case T_ANALOG_LABEL: st = c3d_set_analog_label(self->file, i, text); break;
    case T_ANALOG_DESC: st = c3d_set_analog_description(self->file, i, text); break;
    default: st = c3d_set_analog_unit(self->file, i, text); break;
    }
    return done_edit(self, st, what);
}

static PyObject *f_set_point_label(FileObject *s, PyObject *a)
{
    return set_text(s, a, T_POINT_LABEL, "set_point_label");
}
static PyObject *f_set_point_description(FileObject *s, PyObject *a)
{
    return set_text(s, a, T_POINT_DESC, "set_point_description");
}
static PyObject *f_set_analog_label(FileObject *s, PyObject *a)
{
    return set_text(s, a, T_ANALOG_LABEL, "set_analog_label");
}
static PyObject *f_set_analog_description(FileObject *s, PyObject *a)
{
    return set_text(s, a, T_ANALOG_DESC, "set_analog_description");
}
static PyObject *f_set_analog_unit(FileObject *s, PyObject *a)
{
    return set_text(s, a, T_ANALOG_UNIT, "set_analog_unit");
}

/* ---- points and channels --------------------------------------------------- */

static PyObject *f_add_point(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"label", "description", NULL};
    PyObject *label_o, *desc_o = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "U|U:add_point", kwlist, &label_o, &desc_o))
        return NULL;
    const char *label = pyc3d_utf8(label_o, "label"), *desc = "";
    if (label == NULL || (desc_o && (desc = pyc3d_utf8(desc_o, "description")) == NULL))
        return NULL;
    if (pyc3d_enter_edit(self) < 0) return NULL;
    size_t index = 0;
    c3d_status st = c3d_add_point(self->file, label, desc, &index);
    return done_index(self, st, "add_point", index);
}

static PyObject *f_remove_point(FileObject *self, PyObject *arg)
{
    if (pyc3d_enter_edit(self) < 0) return NULL;
    size_t i;
    if (pyc3d_point_arg(self, arg, &i) < 0) {
        pyc3d_leave(self);
        return NULL;
    }
    return done_edit(self, c3d_remove_point(self->file, i), "remove_point");
}

static PyObject *f_add_analog(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"label", "description", "unit", "offset", "scale", NULL};
    PyObject *label_o, *desc_o = NULL, *unit_o = NULL;
    double offset = 0.0, scale = 1.0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "U|UUdd:add_analog", kwlist, &label_o, &desc_o,
                                     &unit_o, &offset, &scale))
        return NULL;
    const char *label = pyc3d_utf8(label_o, "label"), *desc = "", *unit = "";
    if (label == NULL || (desc_o && (desc = pyc3d_utf8(desc_o, "description")) == NULL) ||
        (unit_o && (unit = pyc3d_utf8(unit_o, "unit")) == NULL))
        return NULL;
    if (pyc3d_enter_edit(self) < 0) return NULL;
    size_t index = 0;
    c3d_status st = c3d_add_analog(self->file, label, desc, unit, offset, scale, &index);
    return done_index(self, st, "add_analog", index);
}

static PyObject *f_remove_analog(FileObject *self, PyObject *arg)
{
    if (pyc3d_enter_edit(self) < 0) return NULL;
    size_t i;
    if (pyc3d_channel_arg(self, arg, &i) < 0) {
        pyc3d_leave(self);
        return NULL;
    }
    return done_edit(self, c3d_remove_analog(self->file, i), "remove_analog");
}

/* ---- frames and rates ------------------------------------------------------ */

static PyObject *f_set_frame_count(FileObject *self, PyObject *arg)
{
    uint32_t n;
    if (pyc3d_as_u32(arg, &n, "frames") < 0 || pyc3d_enter_edit(self) < 0) return NULL;
    return done_edit(self, c3d_set_frame_count(self->file, n), "set_frame_count");
}

static PyObject *f_set_first_frame(FileObject *self, PyObject *arg)
{
    uint32_t n;
    if (pyc3d_as_u32(arg, &n, "first_frame") < 0 || pyc3d_enter_edit(self) < 0) return NULL;
    return done_edit(self, c3d_set_first_frame(self->file, n), "set_first_frame");
}

static PyObject *f_cut_frames(FileObject *self, PyObject *args)
{
    PyObject *a, *b;
    uint32_t first, n;
    if (!PyArg_ParseTuple(args, "OO:cut_frames", &a, &b) ||
        pyc3d_as_u32(a, &first, "first_index") < 0 || pyc3d_as_u32(b, &n, "count") < 0 ||
        pyc3d_enter_edit(self) < 0)
        return NULL;
    return done_edit(self, c3d_cut_frames(self->file, first, n), "cut_frames");
}

static PyObject *f_set_rates(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"point_rate", "samples_per_frame", NULL};
    double rate;
    PyObject *spf_o = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "d|O:set_rates", kwlist, &rate, &spf_o)) return NULL;
    uint32_t spf = 0;
    int keep = spf_o == Py_None;
    if (!keep && pyc3d_as_u32(spf_o, &spf, "samples_per_frame") < 0) return NULL;
    if (pyc3d_enter_edit(self) < 0) return NULL;
    if (keep) {
        c3d_info info;
        c3d_file_info(self->file, &info);
        spf = info.samples_per_frame;
    }
    return done_edit(self, c3d_set_rates(self->file, rate, spf), "set_rates");
}

/* ---- data ------------------------------------------------------------------ */

/* A C-contiguous array of the given type (converted copy when needed). */
static PyArrayObject *as_array(PyObject *obj, int typenum, int min_nd, int max_nd)
{
    return (PyArrayObject *)PyArray_FromAny(
        obj, PyArray_DescrFromType(typenum), min_nd, max_nd,
        NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED | NPY_ARRAY_FORCECAST, NULL);
}

/* Index list (points or channels) from a sequence of ints or labels; the
 * handle is held. */
static int index_list(FileObject *self, PyObject *seq_o, uint32_t **out, size_t *n, int analog)
{
    PyObject *seq = PySequence_Fast(seq_o, "a sequence of indices or labels is needed");
    if (seq == NULL) return -1;
    *n = (size_t)PySequence_Fast_GET_SIZE(seq);
    *out = PyMem_Malloc((*n ? *n : 1) * sizeof **out);
    if (*out == NULL) {
        Py_DECREF(seq);
        PyErr_NoMemory();
        return -1;
    }
    for (size_t i = 0; i < *n; i++) {
        size_t k;
        PyObject *item = PySequence_Fast_GET_ITEM(seq, (Py_ssize_t)i);
        if ((analog ? pyc3d_channel_arg(self, item, &k) : pyc3d_point_arg(self, item, &k)) < 0) {
            PyMem_Free(*out);
            *out = NULL;
            Py_DECREF(seq);
            return -1;
        }
        (*out)[i] = k > UINT32_MAX ? UINT32_MAX : (uint32_t)k;
    }
    Py_DECREF(seq);
    return 0;
}

/* set_points(xyz, residuals=None, cameras=None, first_index=0, points=None)
 * xyz: [frames, npoints, 3]; NaN marks a point invalid. */
static PyObject *f_set_points(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"xyz", "residuals", "cameras", "first_index", "points", NULL};
    PyObject *xyz_o, *res_o = Py_None, *cam_o = Py_None, *first_o = NULL, *pts_o = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|OOOO:set_points", kwlist, &xyz_o, &res_o, &cam_o,
                                     &first_o, &pts_o))
        return NULL;
    uint32_t first = 0;
    if (first_o != NULL && pyc3d_as_u32(first_o, &first, "first_index") < 0) return NULL;
    PyArrayObject *xyz = NULL, *res = NULL, *cam = NULL;
    PyObject *result = NULL;
    uint32_t *pts = NULL;
    size_t npts = 0;
    if ((xyz = as_array(xyz_o, NPY_FLOAT32, 3, 3)) == NULL) goto done;
    npy_intp *d = PyArray_DIMS(xyz);
    if (d[2] != 3) {
        PyErr_SetString(PyExc_ValueError, "xyz must have shape (frames, points, 3)");
        goto done;
    }
    if (res_o != Py_None) {
        if ((res = as_array(res_o, NPY_FLOAT32, 2, 2)) == NULL) goto done;
        if (PyArray_DIM(res, 0) != d[0] || PyArray_DIM(res, 1) != d[1]) {
            PyErr_SetString(PyExc_ValueError, "residuals must have shape (frames, points)");
            goto done;
        }
    }
    if (cam_o != Py_None) {
        if ((cam = as_array(cam_o, NPY_UINT8, 2, 2)) == NULL) goto done;
        if (PyArray_DIM(cam, 0) != d[0] || PyArray_DIM(cam, 1) != d[1]) {
            PyErr_SetString(PyExc_ValueError, "cameras must have shape (frames, points)");
            goto done;
        }
    }
    if (d[0] > (npy_intp)UINT32_MAX) {
        PyErr_SetString(PyExc_OverflowError, "too many frames");
        goto done;
    }
    if (pyc3d_enter_edit(self) < 0) goto done;
    if (pts_o != Py_None) {
        if (index_list(self, pts_o, &pts, &npts, 0) < 0) {
            pyc3d_leave(self);
            goto done;
        }
        if ((npy_intp)npts != d[1]) {
            pyc3d_leave(self);
            PyErr_SetString(PyExc_ValueError, "xyz.shape[1] must equal len(points)");
            goto done;
        }
    } else {
        c3d_info info;
        c3d_file_info(self->file, &info);
        if (d[1] != (npy_intp)info.points) {
            pyc3d_leave(self);
            PyErr_Format(PyExc_ValueError,
                         "xyz.shape[1] is %zd, the file has %u points "
                         "(give points=[...] to set some)",
                         (Py_ssize_t)d[1], info.points);
            goto done;
        }
    }
    c3d_status st =
        c3d_set_point_data(self->file, first, (uint32_t)d[0], pts, npts, PyArray_DATA(xyz),
                           res ? PyArray_DATA(res) : NULL, cam ? PyArray_DATA(cam) : NULL);
    result = done_edit(self, st, "set_points");
done:
    PyMem_Free(pts);
    Py_XDECREF(xyz);
    Py_XDECREF(res);
    Py_XDECREF(cam);
    return result;
}

/* set_analog_raw(raw, first_sample=0, channels=None); raw: [samples, nch] */
static PyObject *f_set_analog_raw(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"raw", "first_sample", "channels", NULL};
    PyObject *raw_o, *first_o = NULL, *ch_o = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|OO:set_analog_raw", kwlist, &raw_o, &first_o,
                                     &ch_o))
        return NULL;
    uint64_t first = 0;
    if (first_o != NULL && pyc3d_as_u64(first_o, &first, "first_sample") < 0) return NULL;
    PyArrayObject *raw = as_array(raw_o, NPY_FLOAT32, 2, 2);
    if (raw == NULL) return NULL;
    PyObject *result = NULL;
    uint32_t *ch = NULL;
    size_t nch = 0;
    npy_intp *d = PyArray_DIMS(raw);
    if (pyc3d_enter_edit(self) < 0) goto done;
    if (ch_o != Py_None) {
        if (index_list(self, ch_o, &ch, &nch, 1) < 0) {
            pyc3d_leave(self);
            goto done;
        }
        if ((npy_intp)nch != d[1]) {
            pyc3d_leave(self);
            PyErr_SetString(PyExc_ValueError, "raw.shape[1] must equal len(channels)");
            goto done;
        }
    } else {
        c3d_info info;
        c3d_file_info(self->file, &info);
        if (d[1] != (npy_intp)info.analog_channels) {
            pyc3d_leave(self);
            PyErr_Format(PyExc_ValueError,
                         "raw.shape[1] is %zd, the file has %u channels "
                         "(give channels=[...] to set some)",
                         (Py_ssize_t)d[1], info.analog_channels);
            goto done;
        }
    }
    c3d_status st =
        c3d_set_analog_raw(self->file, first, (uint64_t)d[0], ch, nch, PyArray_DATA(raw));
    result = done_edit(self, st, "set_analog_raw");
done:
    PyMem_Free(ch);
    Py_DECREF(raw);
    return result;
}

/* ---- events ---------------------------------------------------------------- */

/* Strings of an event being built; each holds a reference to bytes. */
typedef struct {
    PyObject *own[4];
} event_strings;

static void event_strings_clear(event_strings *s)
{
    for (int i = 0; i < 4; i++) Py_CLEAR(s->own[i]);
}

/* UTF-8 of obj (str) kept in s->own[k], or of the existing text. */
static int event_text(event_strings *s, int k, PyObject *obj, const char *existing,
                      const char **out, const char *what)
{
    if (obj != NULL && obj != Py_None) {
        if (pyc3d_utf8(obj, what) == NULL) return -1;
        s->own[k] = PyUnicode_AsUTF8String(obj);
    } else {
        s->own[k] = PyBytes_FromString(existing ? existing : "");
    }
    if (s->own[k] == NULL) return -1;
    *out = PyBytes_AS_STRING(s->own[k]);
    return 0;
}

static int parse_source(PyObject *obj, c3d_event_source *out)
{
    if (obj == NULL || obj == Py_None) return 1; /* not given */
    const char *s = PyUnicode_Check(obj) ? PyUnicode_AsUTF8(obj) : NULL;
    if (s != NULL && strcmp(s, "header") == 0) {
        *out = C3D_EVENT_HEADER;
        return 0;
    }
    if (s != NULL && (strcmp(s, "event") == 0 || strcmp(s, "parameter") == 0)) {
        *out = C3D_EVENT_PARAMETER;
        return 0;
    }
    if (!PyErr_Occurred())
        PyErr_Format(PyExc_ValueError, "event source must be 'header' or 'event', not %R", obj);
    return -1;
}

static char *event_kwlist[] = {"label",  "time",    "context", "description", "subject",
                               "source", "icon_id", "status",  NULL};

/* add_event(label, time, context='', description='', subject='',
 *           source='event', icon_id=0, status=1) -> index */
static PyObject *f_add_event(FileObject *self, PyObject *args, PyObject *kw)
{
    PyObject *label = NULL, *ctx = NULL, *desc = NULL, *subj = NULL, *src = NULL;
    double time;
    int icon = 0, status = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "Od|OOOOii:add_event", event_kwlist, &label, &time,
                                     &ctx, &desc, &subj, &src, &icon, &status))
        return NULL;
    c3d_event ev;
    memset(&ev, 0, sizeof ev);
    ev.source = C3D_EVENT_PARAMETER;
    ev.time = time;
    ev.icon_id = icon;
    ev.status = status;
    if (parse_source(src, &ev.source) < 0) return NULL;
    event_strings s = {{NULL, NULL, NULL, NULL}};
    PyObject *result = NULL;
    if (event_text(&s, 0, label, "", &ev.label, "label") < 0 ||
        event_text(&s, 1, ctx, "", &ev.context, "context") < 0 ||
        event_text(&s, 2, desc, "", &ev.description, "description") < 0 ||
        event_text(&s, 3, subj, "", &ev.subject, "subject") < 0)
        goto done;
    if (pyc3d_enter_edit(self) < 0) goto done;
    size_t index = 0;
    c3d_status st = c3d_add_event(self->file, &ev, &index);
    result = done_index(self, st, "add_event", index);
done:
    event_strings_clear(&s);
    return result;
}

/* set_event(index, label=None, time=None, ...): fields not given are kept */
static PyObject *f_set_event(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"index",   "label",  "time",    "context", "description",
                             "subject", "source", "icon_id", "status",  NULL};
    PyObject *index_o, *label = NULL, *time_o = NULL, *ctx = NULL, *desc = NULL, *subj = NULL,
                       *src = NULL, *icon_o = NULL, *status_o = NULL;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O|OOOOOOOO:set_event", kwlist, &index_o, &label,
                                     &time_o, &ctx, &desc, &subj, &src, &icon_o, &status_o))
        return NULL;
    size_t index;
    if (pyc3d_as_size(index_o, &index, "index") < 0) return NULL;
    double time = 0;
    long icon = 0, status = 0;
    if (time_o && time_o != Py_None && (time = PyFloat_AsDouble(time_o)) == -1.0 &&
        PyErr_Occurred())
        return NULL;
    if (icon_o && icon_o != Py_None && (icon = PyLong_AsLong(icon_o)) == -1 && PyErr_Occurred())
        return NULL;
    if (status_o && status_o != Py_None && (status = PyLong_AsLong(status_o)) == -1 &&
        PyErr_Occurred())
        return NULL;
    c3d_event_source source = C3D_EVENT_PARAMETER;
    int src_given = parse_source(src, &source);
    if (src_given < 0) return NULL;
    for (int k = 0; k < 5; k++) {
        PyObject *o = k == 0 ? label : k == 1 ? ctx : k == 2 ? desc : k == 3 ? subj : NULL;
        if (o != NULL && o != Py_None && pyc3d_utf8(o, "event text") == NULL) return NULL;
    }
    if (pyc3d_enter_edit(self) < 0) return NULL;
    c3d_event old, ev;
    event_strings s = {{NULL, NULL, NULL, NULL}};
    c3d_status st = c3d_event_at(self->file, index, &old);
    if (st != C3D_OK) {
        pyc3d_leave(self);
        return pyc3d_edit_failed(st, "set_event");
    }
    ev = old;
    /* Copies of the old texts: the edit may free the handle's strings. */
    if (event_text(&s, 0, label, old.label, &ev.label, "label") < 0 ||
        event_text(&s, 1, ctx, old.context, &ev.context, "context") < 0 ||
        event_text(&s, 2, desc, old.description, &ev.description, "description") < 0 ||
        event_text(&s, 3, subj, old.subject, &ev.subject, "subject") < 0) {
        pyc3d_leave(self);
        event_strings_clear(&s);
        return NULL;
    }
    if (time_o && time_o != Py_None) ev.time = time;
    if (icon_o && icon_o != Py_None) ev.icon_id = (int32_t)icon;
    if (status_o && status_o != Py_None) ev.status = (int)status;
    if (src_given == 0) ev.source = source;
    st = c3d_set_event(self->file, index, &ev);
    PyObject *r = done_edit(self, st, "set_event");
    event_strings_clear(&s);
    return r;
}

static PyObject *f_remove_event(FileObject *self, PyObject *arg)
{
    size_t i;
    if (pyc3d_as_size(arg, &i, "index") < 0 || pyc3d_enter_edit(self) < 0) return NULL;
    return done_edit(self, c3d_remove_event(self->file, i), "remove_event");
}

/* ---- analog scaling ---------------------------------------------------------- */

/* set_gen_scale(gen_scale, mode) -> channels not bit-identical (keep_physical) */
static PyObject *f_set_gen_scale(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"gen_scale", "mode", NULL};
    double g;
    PyObject *mode_o = NULL;
    c3d_scale_mode mode;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "dO:set_gen_scale", kwlist, &g, &mode_o) ||
        pyc3d_parse_scale_mode(mode_o, &mode) < 0 || pyc3d_enter_edit(self) < 0)
        return NULL;
    size_t inexact = 0;
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_set_gen_scale(self->file, g, mode, &inexact);
    Py_END_ALLOW_THREADS return done_index(self, st, "set_gen_scale", inexact);
}

static PyObject *channel_edit(FileObject *self, PyObject *args, PyObject *kw, int offset)
{
    static char *kwlist_s[] = {"channel", "scale", "mode", NULL};
    static char *kwlist_o[] = {"channel", "offset", "mode", NULL};
    PyObject *ch_o, *mode_o = NULL;
    double v;
    c3d_scale_mode mode;
    if (!PyArg_ParseTupleAndKeywords(args, kw,
                                     offset ? "OdO:set_channel_offset" : "OdO:set_channel_scale",
                                     offset ? kwlist_o : kwlist_s, &ch_o, &v, &mode_o) ||
        pyc3d_parse_scale_mode(mode_o, &mode) < 0 || pyc3d_enter_edit(self) < 0)
        return NULL;
    size_t c;
    if (pyc3d_channel_arg(self, ch_o, &c) < 0) {
        pyc3d_leave(self);
        return NULL;
    }
    size_t inexact = 0;
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = offset ? c3d_set_channel_offset(self->file, c, v, mode, &inexact)
                                       : c3d_set_channel_scale(self->file, c, v, mode, &inexact);
    Py_END_ALLOW_THREADS return done_index(
        self, st, offset ? "set_channel_offset" : "set_channel_scale", inexact);
}

static PyObject *f_set_channel_scale(FileObject *s, PyObject *a, PyObject *k)
{
    return channel_edit(s, a, k, 0);
}
static PyObject *f_set_channel_offset(FileObject *s, PyObject *a, PyObject *k)
{
    return channel_edit(s, a, k, 1);
}

/* plan_int_analog() -> [(offset, scale, max_error, exact), ...] */
static PyObject *f_plan_int_analog(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_info info;
    c3d_file_info(self->file, &info);
    size_t n = info.analog_channels;
    c3d_int_analog *plan = PyMem_RawMalloc((n ? n : 1) * sizeof *plan);
    PyObject *list = NULL;
    if (plan == NULL) {
        PyErr_NoMemory();
        goto done;
    }
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_plan_int_analog(self->file, plan);
    Py_END_ALLOW_THREADS if (st != C3D_OK)
    {
        pyc3d_raise(st, "plan_int_analog", NULL, -1, NULL);
        goto done;
    }
    list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        PyObject *t = Py_BuildValue("(dddO)", plan[i].offset, plan[i].scale, plan[i].max_error,
                                    plan[i].exact ? Py_True : Py_False);
        if (t == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, t);
    }
done:
    pyc3d_leave(self);
    PyMem_RawFree(plan);
    return list;
}

static PyObject *f_make_int_analog(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"max_error", NULL};
    double max_error = 0.0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|d:make_int_analog", kwlist, &max_error) ||
        pyc3d_enter_edit(self) < 0)
        return NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_make_int_analog(self->file, max_error, &err);
    Py_END_ALLOW_THREADS pyc3d_leave(self);
    if (st != C3D_OK) return pyc3d_raise_err("make_int_analog", &err, st);
    Py_RETURN_NONE;
}

static PyObject *f_reconstruct_raw(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter_edit(self) < 0) return NULL;
    size_t n = 0;
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_reconstruct_raw(self->file, &n);
    Py_END_ALLOW_THREADS return done_index(self, st, "reconstruct_raw", n);
}

/* _audit() -> [(code, name, channel, message, ((value_name, value), ...)), ...] */
static PyObject *f_audit(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_finding *findings = NULL;
    size_t n = 0;
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_audit(self->file, &findings, &n);
    Py_END_ALLOW_THREADS PyObject *list = NULL;
    if (st != C3D_OK) {
        pyc3d_raise(st, "audit", NULL, -1, NULL);
        goto done;
    }
    list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        const c3d_finding *fd = &findings[i];
        size_t nv = fd->nvalues < C3D_AUDIT_MAX_VALUES ? fd->nvalues : C3D_AUDIT_MAX_VALUES;
        PyObject *vals = PyTuple_New((Py_ssize_t)nv), *msg = pyc3d_str(fd->message), *t = NULL;
        for (size_t k = 0; vals != NULL && k < nv; k++) {
            PyObject *pair =
                Py_BuildValue("(sd)", fd->value_names[k] ? fd->value_names[k] : "", fd->values[k]);
            if (pair == NULL) {
                Py_CLEAR(vals);
                break;
            }
            PyTuple_SET_ITEM(vals, (Py_ssize_t)k, pair);
        }
        if (vals && msg)
            t = Py_BuildValue("(islOO)", (int)fd->code, c3d_audit_name(fd->code), fd->channel, msg,
                              vals);
        Py_XDECREF(vals);
        Py_XDECREF(msg);
        if (t == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, t);
    }
done:
    if (findings != NULL) c3d_free(findings);
    pyc3d_leave(self);
    return list;
}

PyMethodDef pyc3d_edit_methods[] = {
    {"set_point_label", (PyCFunction)f_set_point_label, METH_VARARGS,
     "set_point_label(point, label); point: index or label"},
    {"set_point_description", (PyCFunction)f_set_point_description, METH_VARARGS,
     "set_point_description(point, text)"},
    {"set_analog_label", (PyCFunction)f_set_analog_label, METH_VARARGS,
     "set_analog_label(channel, label); channel: index or label"},
    {"set_analog_description", (PyCFunction)f_set_analog_description, METH_VARARGS,
     "set_analog_description(channel, text)"},
    {"set_analog_unit", (PyCFunction)f_set_analog_unit, METH_VARARGS,
     "set_analog_unit(channel, unit)"},
    {"add_point", METH_KW(f_add_point), METH_VARARGS | METH_KEYWORDS,
     "add_point(label, description='') -> index; invalid in every frame"},
    {"remove_point", (PyCFunction)f_remove_point, METH_O, "remove_point(point)"},
    {"add_analog", METH_KW(f_add_analog), METH_VARARGS | METH_KEYWORDS,
     "add_analog(label, description='', unit='', offset=0.0, scale=1.0) -> index"},
    {"remove_analog", (PyCFunction)f_remove_analog, METH_O, "remove_analog(channel)"},
    {"set_frame_count", (PyCFunction)f_set_frame_count, METH_O,
     "set_frame_count(n): grow (invalid points, analog 0) or shrink"},
    {"set_first_frame", (PyCFunction)f_set_first_frame, METH_O, "set_first_frame(number)"},
    {"cut_frames", (PyCFunction)f_cut_frames, METH_VARARGS,
     "cut_frames(first_index, count): keep frame indices [first_index, first_index+count)"},
    {"set_rates", METH_KW(f_set_rates), METH_VARARGS | METH_KEYWORDS,
     "set_rates(point_rate, samples_per_frame=None)"},
    {"set_points", METH_KW(f_set_points), METH_VARARGS | METH_KEYWORDS,
     "set_points(xyz, residuals=None, cameras=None, first_index=0, points=None)"},
    {"set_analog_raw", METH_KW(f_set_analog_raw), METH_VARARGS | METH_KEYWORDS,
     "set_analog_raw(raw, first_sample=0, channels=None)"},
    {"add_event", METH_KW(f_add_event), METH_VARARGS | METH_KEYWORDS,
     "add_event(label, time, context='', description='', subject='', source='event', "
     "icon_id=0, status=1) -> index"},
    {"set_event", METH_KW(f_set_event), METH_VARARGS | METH_KEYWORDS,
     "set_event(index, label=None, time=None, ...): fields not given are kept"},
    {"remove_event", (PyCFunction)f_remove_event, METH_O, "remove_event(index)"},
    {"set_gen_scale", METH_KW(f_set_gen_scale), METH_VARARGS | METH_KEYWORDS,
     "set_gen_scale(gen_scale, mode) -> channels not bit-identical; mode 'keep_physical' or "
     "'rescale'"},
    {"set_channel_scale", METH_KW(f_set_channel_scale), METH_VARARGS | METH_KEYWORDS,
     "set_channel_scale(channel, scale, mode) -> samples not bit-identical"},
    {"set_channel_offset", METH_KW(f_set_channel_offset), METH_VARARGS | METH_KEYWORDS,
     "set_channel_offset(channel, offset, mode) -> samples not bit-identical"},
    {"_plan_int_analog", (PyCFunction)f_plan_int_analog, METH_NOARGS,
     "_plan_int_analog() -> [(offset, scale, max_error, exact)]"},
    {"make_int_analog", METH_KW(f_make_int_analog), METH_VARARGS | METH_KEYWORDS,
     "make_int_analog(max_error=0.0): apply the integer plan"},
    {"reconstruct_raw", (PyCFunction)f_reconstruct_raw, METH_NOARGS,
     "reconstruct_raw() -> channels rebuilt"},
    {"_audit", (PyCFunction)f_audit, METH_NOARGS,
     "_audit() -> [(code, name, channel, message, ((name, value), ...))]"},
    {NULL, NULL, 0, NULL},
};
