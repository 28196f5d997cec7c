/*
 * The File type: lifetime and locking of the handle, opening, the summary
 * (c3d_file_info, the header), zero-copy data arrays, labels, events and
 * diagnostics.
 */
#include "pyc3d.h"

#include <string.h>

/* ---- ArrayOwner: the base object of every exported array ---------------- */

typedef struct {
    PyObject_HEAD FileObject *file; /* strong reference */
    const char *name;               /* "points", "analog", ... (static) */
} OwnerObject;

static void free_handle(FileObject *self)
{
    if (self->file != NULL) {
        c3d_file *f = self->file;
        self->file = NULL;
        c3d_close(f);
    }
}

static void owner_dealloc(OwnerObject *o)
{
    FileObject *f = o->file;
    if (f != NULL) {
        f->exports--;
        /* close() was called while views lived: free the handle now. */
        if (f->exports == 0 && f->closed) free_handle(f);
        Py_DECREF(f);
    }
    PyObject_Free(o);
}

static PyObject *owner_repr(OwnerObject *o)
{
    return PyUnicode_FromFormat("<libc3d array owner %s of %R>", o->name, (PyObject *)o->file);
}

static PyObject *owner_get_name(OwnerObject *o, void *closure)
{
    (void)closure;
    return PyUnicode_FromString(o->name);
}

static PyMemberDef owner_members[] = {
    {"file", T_OBJECT, offsetof(OwnerObject, file), READONLY,
     "the libc3d.File whose handle owns the memory"},
    {"base", T_OBJECT, offsetof(OwnerObject, file), READONLY,
     "the same as file (so that a .base chain reaches the File)"},
    {NULL, 0, 0, 0, NULL},
};

static PyGetSetDef owner_getset[] = {
    {"name", (getter)owner_get_name, NULL, "which array", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject pyc3d_OwnerType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "libc3d.ArrayOwner",
    .tp_basicsize = sizeof(OwnerObject),
    .tp_dealloc = (destructor)owner_dealloc,
    .tp_repr = (reprfunc)owner_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Keeps a libc3d.File alive while numpy views of its data exist.",
    .tp_members = owner_members,
    .tp_getset = owner_getset,
};

/* A read-only numpy view of memory owned by the handle.  Called with the
 * handle held. */
static PyObject *make_view(FileObject *self, const char *name, const void *data, int nd,
                           npy_intp *dims, int typenum)
{
    npy_intp total = 1;
    for (int i = 0; i < nd; i++) total *= dims[i];
    if (data == NULL || total == 0) {
        if (self->params_only)
            return pyc3d_raise(C3D_ERR_NO_DATA, name, "the file was opened with params_only=True",
                               -1, NULL);
        /* No such data (0 frames, points or channels): an empty array. */
        return PyArray_ZEROS(nd, dims, typenum, 0);
    }
    OwnerObject *o = PyObject_New(OwnerObject, &pyc3d_OwnerType);
    if (o == NULL) return NULL;
    Py_INCREF(self);
    o->file = self;
    o->name = name;
    self->exports++;
    PyObject *arr = PyArray_New(&PyArray_Type, nd, dims, typenum, NULL, (void *)(uintptr_t)data, 0,
                                NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED, NULL);
    if (arr == NULL) {
        Py_DECREF(o);
        return NULL;
    }
    if (PyArray_SetBaseObject((PyArrayObject *)arr, (PyObject *)o) < 0) {
        Py_DECREF(arr); /* o was stolen either way */
        return NULL;
    }
    return arr;
}

/* ---- locking -------------------------------------------------------------- */

static int check_open(FileObject *self)
{
    if (self->closed || self->file == NULL) {
        PyErr_SetString(PyExc_ValueError, "I/O operation on closed file");
        return -1;
    }
    return 0;
}

int pyc3d_enter(FileObject *self)
{
    if (check_open(self) < 0) return -1;
    unsigned long me = PyThread_get_thread_ident();
    if (self->owner == me) {
        PyErr_SetString(PyExc_RuntimeError, "re-entrant call on a libc3d.File");
        return -1;
    }
    if (!PyThread_acquire_lock(self->lock, NOWAIT_LOCK)) {
        Py_BEGIN_ALLOW_THREADS PyThread_acquire_lock(self->lock, WAIT_LOCK);
        Py_END_ALLOW_THREADS
    }
    self->owner = me;
    if (check_open(self) < 0) { /* closed while we waited */
        pyc3d_leave(self);
        return -1;
    }
    return 0;
}

int pyc3d_enter_edit(FileObject *self)
{
    if (pyc3d_enter(self) < 0) return -1;
    if (self->exports > 0) {
        pyc3d_leave(self);
        PyErr_Format(PyExc_BufferError,
                     "cannot edit the file while %zd numpy array(s) viewing its data are alive "
                     "(an edit may move the data); delete them or take copies first",
                     self->exports);
        return -1;
    }
    return 0;
}

void pyc3d_leave(FileObject *self)
{
    self->owner = 0;
    PyThread_release_lock(self->lock);
}

/* ---- lifetime ------------------------------------------------------------- */

PyObject *pyc3d_file_wrap(PyTypeObject *type, c3d_file *file, int params_only)
{
    FileObject *self = (FileObject *)type->tp_alloc(type, 0);
    if (self == NULL) {
        c3d_close(file);
        return NULL;
    }
    self->lock = PyThread_allocate_lock();
    if (self->lock == NULL) {
        c3d_close(file);
        Py_DECREF(self);
        return PyErr_NoMemory();
    }
    self->file = file;
    self->params_only = params_only;
    return (PyObject *)self;
}

/* No GC support of its own (it holds no Python references); a Python
 * subclass adds it with its __dict__, and subtype_dealloc clears the dict
 * and releases the heap type around this. */
static void file_dealloc(FileObject *self)
{
    if (self->weakreflist != NULL) PyObject_ClearWeakRefs((PyObject *)self);
    free_handle(self);
    if (self->lock != NULL) PyThread_free_lock(self->lock);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static unsigned open_flags(int params_only, int strict)
{
    return (params_only ? (unsigned)C3D_OPEN_PARAMS_ONLY : 0u) |
           (strict ? (unsigned)C3D_OPEN_STRICT : 0u);
}

/* File._open_path(path, params_only=False, strict=False, pool=None) */
static PyObject *file_open_path(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"path", "params_only", "strict", "pool", NULL};
    PyObject *path = NULL, *pool = Py_None;
    int params_only = 0, strict = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "O&|ppO:_open_path", kwlist, PyUnicode_FSConverter,
                                     &path, &params_only, &strict, &pool))
        return NULL;
    c3d_open_options o = {sizeof(c3d_open_options), pyc3d_pool_allocator(pool),
                          open_flags(params_only, strict)};
    if (o.allocator == NULL) {
        Py_DECREF(path);
        return NULL;
    }
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    const char *p = PyBytes_AS_STRING(path);
    Py_BEGIN_ALLOW_THREADS st = c3d_open_path(&f, p, &o, &err);
    Py_END_ALLOW_THREADS if (st != C3D_OK)
    {
        pyc3d_raise_err(p, &err, st);
        Py_DECREF(path);
        return NULL;
    }
    Py_DECREF(path);
    return pyc3d_file_wrap(type, f, params_only);
}

/* File._open_memory(buffer, params_only=False, strict=False, pool=None) */
static PyObject *file_open_memory(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"data", "params_only", "strict", "pool", NULL};
    Py_buffer view;
    PyObject *pool = Py_None;
    int params_only = 0, strict = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "y*|ppO:_open_memory", kwlist, &view, &params_only,
                                     &strict, &pool))
        return NULL;
    c3d_open_options o = {sizeof(c3d_open_options), pyc3d_pool_allocator(pool),
                          open_flags(params_only, strict)};
    if (o.allocator == NULL) {
        PyBuffer_Release(&view);
        return NULL;
    }
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st;
    Py_BEGIN_ALLOW_THREADS st = c3d_open_memory(&f, view.buf, (size_t)view.len, &o, &err);
    Py_END_ALLOW_THREADS PyBuffer_Release(&view);
    if (st != C3D_OK) return pyc3d_raise_err("<memory>", &err, st);
    return pyc3d_file_wrap(type, f, params_only);
}

/* File._new(point_rate, samples_per_frame=0, processor=None, storage=None,
 *           gen_scale=0.0, point_units=None) */
static PyObject *file_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"point_rate", "samples_per_frame", "processor", "storage",
                             "gen_scale",  "point_units",       NULL};
    double rate, gen_scale = 0.0;
    PyObject *spf = NULL, *proc = Py_None, *storage = Py_None, *units = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "d|OOOdO:new", kwlist, &rate, &spf, &proc, &storage,
                                     &gen_scale, &units))
        return NULL;
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.allocator = &pyc3d_allocator;
    o.point_rate = rate;
    o.gen_scale = gen_scale;
    if (spf != NULL && spf != Py_None &&
        pyc3d_as_u32(spf, &o.samples_per_frame, "samples_per_frame") < 0)
        return NULL;
    if (pyc3d_parse_processor(proc, &o.processor) < 0 ||
        pyc3d_parse_storage(storage, &o.storage) < 0)
        return NULL;
    if (units != Py_None && (o.point_units = pyc3d_utf8(units, "point_units")) == NULL) return NULL;
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_new(&f, &o, &err);
    if (st != C3D_OK) return pyc3d_raise_err("new", &err, st);
    return pyc3d_file_wrap(type, f, 0);
}

static PyObject *file_close(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (self->closed) Py_RETURN_NONE;
    if (pyc3d_enter(self) < 0) return NULL;
    self->closed = 1;
    if (self->exports == 0) free_handle(self);
    pyc3d_leave(self);
    Py_RETURN_NONE;
}

static PyObject *file_enter_ctx(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (check_open(self) < 0) return NULL;
    return Py_NewRef(self);
}

static PyObject *file_exit_ctx(FileObject *self, PyObject *args)
{
    (void)args;
    return file_close(self, NULL);
}

static PyObject *file_get_closed(FileObject *self, void *closure)
{
    (void)closure;
    return PyBool_FromLong(self->closed);
}

static PyObject *file_get_exports(FileObject *self, void *closure)
{
    (void)closure;
    return PyLong_FromSsize_t(self->exports);
}

static PyObject *file_get_freed(FileObject *self, void *closure)
{
    (void)closure;
    return PyBool_FromLong(self->file == NULL);
}

/* ---- summary: c3d_file_info ----------------------------------------------- */

enum info_field {
    I_PROCESSOR,
    I_STORAGE,
    I_ANALOG_FORMAT,
    I_POINTS,
    I_CHANNELS,
    I_SPF,
    I_FRAMES,
    I_FRAMES_DECLARED,
    I_FIRST,
    I_LAST,
    I_POINT_RATE,
    I_ANALOG_RATE,
    I_POINT_SCALE,
    I_GEN_SCALE,
    I_PARAM_BLOCK,
    I_PARAM_BLOCKS,
    I_DATA_START,
    I_PLATES,
    I_EVENTS,
    I_FILE_SIZE,
    I_COUNT
};

static const char *const info_keys[I_COUNT] = {
    "processor",         "storage",     "analog_format",   "points",      "analog_channels",
    "samples_per_frame", "frames",      "frames_declared", "first_frame", "last_frame",
    "point_rate",        "analog_rate", "point_scale",     "gen_scale",   "parameter_block",
    "parameter_blocks",  "data_start",  "force_plates",    "events",      "file_size",
};

static PyObject *info_value(const c3d_info *in, int field)
{
    switch (field) {
    case I_PROCESSOR: return PyUnicode_FromString(c3d_processor_name(in->processor));
    case I_STORAGE: return PyUnicode_FromString(c3d_storage_name(in->storage));
    case I_ANALOG_FORMAT:
        return PyUnicode_FromString(in->analog_format == C3D_ANALOG_UNSIGNED ? "unsigned"
                                                                             : "signed");
    case I_POINTS: return PyLong_FromUnsignedLong(in->points);
    case I_CHANNELS: return PyLong_FromUnsignedLong(in->analog_channels);
    case I_SPF: return PyLong_FromUnsignedLong(in->samples_per_frame);
    case I_FRAMES: return PyLong_FromUnsignedLong(in->frames);
    case I_FRAMES_DECLARED: return PyLong_FromUnsignedLong(in->frames_declared);
    case I_FIRST: return PyLong_FromUnsignedLong(in->first_frame);
    case I_LAST: return PyLong_FromUnsignedLong(in->last_frame);
    case I_POINT_RATE: return PyFloat_FromDouble(in->point_rate);
    case I_ANALOG_RATE: return PyFloat_FromDouble(in->analog_rate);
    case I_POINT_SCALE: return PyFloat_FromDouble(in->point_scale);
    case I_GEN_SCALE: return PyFloat_FromDouble(in->gen_scale);
    case I_PARAM_BLOCK: return PyLong_FromUnsignedLong(in->parameter_block);
    case I_PARAM_BLOCKS: return PyLong_FromUnsignedLong(in->parameter_blocks);
    case I_DATA_START: return PyLong_FromUnsignedLong(in->data_start);
    case I_PLATES: return PyLong_FromUnsignedLong(in->force_plates);
    case I_EVENTS: return PyLong_FromUnsignedLong(in->events);
    case I_FILE_SIZE: return PyLong_FromUnsignedLongLong(in->file_size);
    }
    PyErr_SetString(PyExc_SystemError, "bad info field");
    return NULL;
}

static int get_info(FileObject *self, c3d_info *info)
{
    if (pyc3d_enter(self) < 0) return -1;
    c3d_status st = c3d_file_info(self->file, info);
    pyc3d_leave(self);
    if (st != C3D_OK) {
        pyc3d_raise(st, "c3d_file_info", NULL, -1, NULL);
        return -1;
    }
    return 0;
}

static PyObject *file_get_info_field(FileObject *self, void *closure)
{
    c3d_info info;
    if (get_info(self, &info) < 0) return NULL;
    return info_value(&info, (int)(intptr_t)closure);
}

/* info() -> dict of every c3d_info field */
static PyObject *file_info(FileObject *self, PyObject *unused)
{
    (void)unused;
    c3d_info info;
    if (get_info(self, &info) < 0) return NULL;
    PyObject *d = PyDict_New();
    for (int i = 0; d != NULL && i < I_COUNT; i++) {
        PyObject *v = info_value(&info, i);
        if (v == NULL || PyDict_SetItemString(d, info_keys[i], v) < 0) Py_CLEAR(d);
        Py_XDECREF(v);
    }
    return d;
}

static int dict_put(PyObject *d, const char *key, PyObject *v)
{
    if (v == NULL) return -1;
    int r = PyDict_SetItemString(d, key, v);
    Py_DECREF(v);
    return r;
}

/* header() -> dict of every c3d_header field (raw: the 512 bytes) */
static PyObject *file_header(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_header h = *c3d_file_header(self->file);
    pyc3d_leave(self);
    PyObject *d = PyDict_New();
    if (d == NULL) return NULL;
    PyObject *times = PyList_New(C3D_HEADER_EVENTS), *status = PyList_New(C3D_HEADER_EVENTS),
             *labels = PyList_New(C3D_HEADER_EVENTS);
    int ok = times && status && labels;
    for (int i = 0; ok && i < C3D_HEADER_EVENTS; i++) {
        PyObject *t = PyFloat_FromDouble((double)h.event_times[i]);
        PyObject *s = PyLong_FromLong(h.event_status[i]);
        PyObject *l = pyc3d_str_n(h.event_labels[i], strnlen(h.event_labels[i], 4));
        if (!t || !s || !l) {
            Py_XDECREF(t);
            Py_XDECREF(s);
            Py_XDECREF(l);
            ok = 0;
            break;
        }
        PyList_SET_ITEM(times, i, t);
        PyList_SET_ITEM(status, i, s);
        PyList_SET_ITEM(labels, i, l);
    }
    if (!ok || dict_put(d, "parameter_block", PyLong_FromLong(h.parameter_block)) < 0 ||
        dict_put(d, "key", PyLong_FromLong(h.key)) < 0 ||
        dict_put(d, "points", PyLong_FromLong(h.points)) < 0 ||
        dict_put(d, "analog_words", PyLong_FromLong(h.analog_words)) < 0 ||
        dict_put(d, "first_frame", PyLong_FromLong(h.first_frame)) < 0 ||
        dict_put(d, "last_frame", PyLong_FromLong(h.last_frame)) < 0 ||
        dict_put(d, "max_gap", PyLong_FromLong(h.max_gap)) < 0 ||
        dict_put(d, "scale", PyFloat_FromDouble((double)h.scale)) < 0 ||
        dict_put(d, "data_start", PyLong_FromLong(h.data_start)) < 0 ||
        dict_put(d, "analog_per_frame", PyLong_FromLong(h.analog_per_frame)) < 0 ||
        dict_put(d, "frame_rate", PyFloat_FromDouble((double)h.frame_rate)) < 0 ||
        dict_put(d, "label_range_key", PyLong_FromLong(h.label_range_key)) < 0 ||
        dict_put(d, "label_range_block", PyLong_FromLong(h.label_range_block)) < 0 ||
        dict_put(d, "event_label_key", PyLong_FromLong(h.event_label_key)) < 0 ||
        dict_put(d, "event_count", PyLong_FromLong(h.event_count)) < 0 ||
        dict_put(d, "event_times", Py_NewRef(times)) < 0 ||
        dict_put(d, "event_status", Py_NewRef(status)) < 0 ||
        dict_put(d, "event_labels", Py_NewRef(labels)) < 0 ||
        dict_put(d, "raw", PyBytes_FromStringAndSize((const char *)h.raw, sizeof h.raw)) < 0)
        Py_CLEAR(d);
    Py_XDECREF(times);
    Py_XDECREF(status);
    Py_XDECREF(labels);
    return d;
}

/* ---- data arrays ------------------------------------------------------------ */

enum array_kind {
    A_POINTS,
    A_RESIDUALS,
    A_CAMERAS,
    A_WORD4,
    A_ANALOG,
    A_ANALOG_RAW,
    A_ROTATIONS,
    A_ROTATION_RELIABILITY
};

static const char *const array_names[] = {
    "points", "residuals",  "cameras",   "point_word4",
    "analog", "analog_raw", "rotations", "rotation_reliability",
};

/* Pointer, shape and type of one of the handle's arrays (handle held). */
static int array_layout(FileObject *self, int kind, const void **data, int *nd, npy_intp *dims,
                        int *typenum)
{
    c3d_info info;
    c3d_status st = c3d_file_info(self->file, &info);
    if (st != C3D_OK) {
        pyc3d_raise(st, "c3d_file_info", NULL, -1, NULL);
        return -1;
    }
    npy_intp frames = (npy_intp)info.frames, points = (npy_intp)info.points;
    uint64_t samples = c3d_analog_samples(self->file);
    if (samples > (uint64_t)NPY_MAX_INTP) {
        PyErr_SetString(PyExc_OverflowError, "too many analog samples");
        return -1;
    }
    switch (kind) {
    case A_POINTS:
        *data = c3d_points(self->file);
        *nd = 3, dims[0] = frames, dims[1] = points, dims[2] = 3, *typenum = NPY_FLOAT32;
        break;
    case A_RESIDUALS:
        *data = c3d_residuals(self->file);
        *nd = 2, dims[0] = frames, dims[1] = points, *typenum = NPY_FLOAT32;
        break;
    case A_CAMERAS:
        *data = c3d_cameras(self->file);
        *nd = 2, dims[0] = frames, dims[1] = points, *typenum = NPY_UINT8;
        break;
    case A_WORD4:
        *data = c3d_point_word4(self->file);
        *nd = 2, dims[0] = frames, dims[1] = points, *typenum = NPY_FLOAT32;
        break;
    case A_ROTATIONS: /* [frames][segments][16]: each pose's 16 floats, column-major */
        *data = c3d_rotations(self->file);
        *nd = 4, dims[0] = (npy_intp)c3d_rotation_frames(self->file);
        dims[1] = (npy_intp)c3d_rotation_count(self->file), dims[2] = 4, dims[3] = 4;
        *typenum = NPY_FLOAT32;
        break;
    case A_ROTATION_RELIABILITY:
        *data = c3d_rotation_reliability(self->file);
        *nd = 2, dims[0] = (npy_intp)c3d_rotation_frames(self->file);
        dims[1] = (npy_intp)c3d_rotation_count(self->file), *typenum = NPY_FLOAT32;
        break;
    case A_ANALOG:
        *data = c3d_analog_physical(self->file);
        *nd = 2, dims[0] = (npy_intp)samples, dims[1] = (npy_intp)info.analog_channels;
        *typenum = NPY_FLOAT64;
        break;
    default:
        *data = c3d_analog_raw(self->file);
        *nd = 2, dims[0] = (npy_intp)samples, dims[1] = (npy_intp)info.analog_channels;
        *typenum = NPY_FLOAT32;
        break;
    }
    /* derived arrays are made on first access: NULL beside stored values
     * means that allocation failed */
    int derived = kind == A_RESIDUALS || kind == A_CAMERAS || kind == A_ANALOG;
    const void *stored = kind == A_ANALOG ? (const void *)c3d_analog_raw(self->file)
                                          : (const void *)c3d_point_word4(self->file);
    if (derived && *data == NULL && stored != NULL) {
        PyErr_NoMemory();
        return -1;
    }
    return 0;
}

static PyObject *file_get_array(FileObject *self, void *closure)
{
    int kind = (int)(intptr_t)closure, nd, typenum;
    const void *data;
    npy_intp dims[4];
    if (pyc3d_enter(self) < 0) return NULL;
    PyObject *arr = NULL;
    if (array_layout(self, kind, &data, &nd, dims, &typenum) == 0)
        arr = make_view(self, array_names[kind], data, nd, dims, typenum);
    pyc3d_leave(self);
    if (arr != NULL && kind == A_ROTATIONS) {
        /* the stored [column][row] order seen as [row][column]: still a view */
        npy_intp order[4] = {0, 1, 3, 2};
        PyArray_Dims perm = {order, 4};
        PyObject *t = PyArray_Transpose((PyArrayObject *)arr, &perm);
        Py_DECREF(arr);
        arr = t;
    }
    return arr;
}

/* _address(name) -> the handle's pointer for that array (tests prove the
 * views are not copies). */
static PyObject *file_address(FileObject *self, PyObject *arg)
{
    const char *name = pyc3d_utf8(arg, "name");
    if (name == NULL) return NULL;
    int kind = -1;
    for (int i = 0; i < (int)(sizeof array_names / sizeof array_names[0]); i++)
        if (strcmp(name, array_names[i]) == 0) kind = i;
    if (kind < 0) {
        PyErr_Format(PyExc_ValueError, "no array %R", arg);
        return NULL;
    }
    int nd, typenum;
    const void *data;
    npy_intp dims[4];
    if (pyc3d_enter(self) < 0) return NULL;
    int r = array_layout(self, kind, &data, &nd, dims, &typenum);
    pyc3d_leave(self);
    if (r < 0) return NULL;
    return PyLong_FromVoidPtr((void *)(uintptr_t)data);
}

/* analog_f32(first=0, count=None, channels=None): physical values as
 * float32, copied (c3d_copy_analog_physical_f32). */
static PyObject *file_analog_f32(FileObject *self, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"first", "count", "channels", NULL};
    PyObject *first_o = NULL, *count_o = Py_None, *ch_o = Py_None;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOO:analog_f32", kwlist, &first_o, &count_o,
                                     &ch_o))
        return NULL;
    uint64_t first = 0, count = 0;
    if (first_o != NULL && pyc3d_as_u64(first_o, &first, "first") < 0) return NULL;
    if (count_o != Py_None && pyc3d_as_u64(count_o, &count, "count") < 0) return NULL;
    PyObject *seq = NULL;
    if (ch_o != Py_None && (seq = PySequence_Fast(ch_o, "channels must be a sequence")) == NULL)
        return NULL;
    if (pyc3d_enter(self) < 0) {
        Py_XDECREF(seq);
        return NULL;
    }
    PyObject *result = NULL;
    uint32_t *chans = NULL;
    c3d_info info;
    c3d_status st = c3d_file_info(self->file, &info);
    size_t nch = info.analog_channels;
    uint64_t samples = c3d_analog_samples(self->file);
    if (st != C3D_OK) {
        pyc3d_raise(st, "c3d_file_info", NULL, -1, NULL);
        goto done;
    }
    if (seq != NULL) {
        nch = (size_t)PySequence_Fast_GET_SIZE(seq);
        chans = PyMem_Malloc((nch ? nch : 1) * sizeof *chans);
        if (chans == NULL) {
            PyErr_NoMemory();
            goto done;
        }
        for (size_t i = 0; i < nch; i++) {
            size_t c;
            if (pyc3d_channel_arg(self, PySequence_Fast_GET_ITEM(seq, (Py_ssize_t)i), &c) < 0)
                goto done;
            chans[i] = (uint32_t)c;
        }
    }
    if (count_o == Py_None) count = first <= samples ? samples - first : 0;
    if (count > (uint64_t)NPY_MAX_INTP) {
        PyErr_SetString(PyExc_OverflowError, "count is too large");
        goto done;
    }
    npy_intp dims[2] = {(npy_intp)count, (npy_intp)nch};
    result = PyArray_EMPTY(2, dims, NPY_FLOAT32, 0);
    if (result == NULL) goto done;
    float *out = PyArray_DATA((PyArrayObject *)result);
    Py_BEGIN_ALLOW_THREADS st =
        c3d_copy_analog_physical_f32(self->file, first, count, chans, seq ? nch : 0, out);
    Py_END_ALLOW_THREADS if (st != C3D_OK)
    {
        Py_CLEAR(result);
        pyc3d_raise(st, "analog_f32", NULL, -1, NULL);
    }
done:
    pyc3d_leave(self);
    PyMem_Free(chans);
    Py_XDECREF(seq);
    return result;
}

/* ---- labels ----------------------------------------------------------------- */

enum label_kind {
    L_POINT_LABELS,
    L_POINT_DESCRIPTIONS,
    L_POINT_KINDS,
    L_POINT_UNITS,
    L_ANALOG_LABELS,
    L_ANALOG_DESCRIPTIONS,
    L_ANALOG_UNITS,
    L_ROTATION_LABELS
};

static PyObject *file_get_labels(FileObject *self, void *closure)
{
    int kind = (int)(intptr_t)closure;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_info info;
    c3d_status st = c3d_file_info(self->file, &info);
    PyObject *list = NULL;
    c3d_kind *kinds = NULL; /* every point's kind in one pass over the lists */
    if (st != C3D_OK) {
        pyc3d_raise(st, "c3d_file_info", NULL, -1, NULL);
        goto done;
    }
    size_t n = kind <= L_POINT_UNITS       ? info.points
               : kind == L_ROTATION_LABELS ? c3d_rotation_count(self->file)
                                           : info.analog_channels;
    if (kind == L_POINT_KINDS || kind == L_POINT_UNITS) {
        kinds = PyMem_Malloc((n + 1) * sizeof *kinds);
        if (kinds == NULL) {
            PyErr_NoMemory();
            goto done;
        }
        st = c3d_point_kinds(self->file, kinds, n);
        if (st != C3D_OK) {
            pyc3d_raise(st, "c3d_point_kinds", NULL, -1, NULL);
            goto done;
        }
    }
    list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        const char *s;
        switch (kind) {
        case L_POINT_LABELS: s = c3d_point_label(self->file, i); break;
        case L_POINT_DESCRIPTIONS: s = c3d_point_description(self->file, i); break;
        case L_POINT_KINDS: s = c3d_kind_name(kinds[i]); break;
        case L_POINT_UNITS: /* a kind's units; an unknown list type's own */
            s = kinds[i] == C3D_KIND_OTHER ? c3d_point_unit(self->file, i)
                                           : c3d_kind_units(self->file, kinds[i]);
            break;
        case L_ANALOG_LABELS: s = c3d_analog_label(self->file, i); break;
        case L_ANALOG_DESCRIPTIONS: s = c3d_analog_description(self->file, i); break;
        case L_ROTATION_LABELS: s = c3d_rotation_label(self->file, i); break;
        default: s = c3d_analog_unit(self->file, i); break;
        }
        PyObject *u = pyc3d_str(s);
        if (u == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, u);
    }
done:
    PyMem_Free(kinds);
    pyc3d_leave(self);
    return list;
}

static PyObject *file_get_units(FileObject *self, void *closure)
{
    (void)closure;
    if (pyc3d_enter(self) < 0) return NULL;
    PyObject *u = pyc3d_str(c3d_kind_units(self->file, C3D_KIND_MARKER));
    pyc3d_leave(self);
    return u;
}

/* {"name", "prefix", "points": []} of subject s; the points are added by
 * file_get_subjects in one pass over c3d_point_subjects. */
static PyObject *subject_entry(const c3d_file *f, size_t s, PyObject *pts)
{
    PyObject *d = PyDict_New();
    int ok = d != NULL && pts != NULL;
    ok = ok && dict_put(d, "name", pyc3d_str(c3d_subject_name(f, s))) == 0 &&
         dict_put(d, "prefix", pyc3d_str(c3d_subject_prefix(f, s))) == 0 &&
         dict_put(d, "points", Py_NewRef(pts)) == 0;
    if (!ok) Py_CLEAR(d);
    return d;
}

/* [{"name", "prefix", "points": [indices]}] from SUBJECTS (c3d.h), in
 * time linear in the points plus the subjects. */
static PyObject *file_get_subjects(FileObject *self, void *closure)
{
    (void)closure;
    if (pyc3d_enter(self) < 0) return NULL;
    c3d_info info;
    c3d_file_info(self->file, &info);
    size_t n = c3d_subject_count(self->file);
    long *of = PyMem_Calloc((size_t)info.points + 1u, sizeof *of);
    PyObject **pts = PyMem_Calloc(n + 1u, sizeof *pts);
    PyObject *list = of && pts ? PyList_New((Py_ssize_t)n) : PyErr_NoMemory();
    if (list != NULL && c3d_point_subjects(self->file, of, NULL, info.points) != C3D_OK) {
        Py_CLEAR(list);
        PyErr_NoMemory();
    }
    for (size_t s = 0; list != NULL && s < n; s++) {
        PyObject *d = (pts[s] = PyList_New(0)) ? subject_entry(self->file, s, pts[s]) : NULL;
        if (d == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)s, d);
    }
    for (size_t i = 0; list != NULL && i < info.points; i++) {
        if (of[i] < 0 || (size_t)of[i] >= n) continue;
        PyObject *k = PyLong_FromSize_t(i);
        if (k == NULL || PyList_Append(pts[of[i]], k) != 0) Py_CLEAR(list);
        Py_XDECREF(k);
    }
    for (size_t s = 0; pts && s < n; s++) Py_XDECREF(pts[s]);
    PyMem_Free(pts);
    PyMem_Free(of);
    pyc3d_leave(self);
    return list;
}

static int label_arg(FileObject *self, PyObject *obj, size_t *out, int analog)
{
    if (PyUnicode_Check(obj)) {
        const char *s = pyc3d_utf8(obj, analog ? "channel" : "point");
        if (s == NULL) return -1;
        long i = analog ? c3d_analog_index(self->file, s) : c3d_point_index(self->file, s);
        if (i < 0) {
            char msg[200];
            PyOS_snprintf(msg, sizeof msg, "no %s labelled '%.150s'", analog ? "channel" : "point",
                          s);
            pyc3d_raise(C3D_ERR_NOT_FOUND, analog ? "channel" : "point", msg, -1, NULL);
            return -1;
        }
        *out = (size_t)i;
        return 0;
    }
    return pyc3d_as_size(obj, out, analog ? "channel" : "point");
}

int pyc3d_point_arg(FileObject *self, PyObject *obj, size_t *out)
{
    return label_arg(self, obj, out, 0);
}

int pyc3d_channel_arg(FileObject *self, PyObject *obj, size_t *out)
{
    return label_arg(self, obj, out, 1);
}

/* point_index(label) / analog_index(label) -> int (C3DError NOT_FOUND) */
static PyObject *index_common(FileObject *self, PyObject *arg, int analog)
{
    if (!PyUnicode_Check(arg)) {
        PyErr_SetString(PyExc_TypeError, "label must be str");
        return NULL;
    }
    if (pyc3d_enter(self) < 0) return NULL;
    size_t i;
    int r = label_arg(self, arg, &i, analog);
    pyc3d_leave(self);
    return r < 0 ? NULL : PyLong_FromSize_t(i);
}

static PyObject *file_point_index(FileObject *self, PyObject *arg)
{
    return index_common(self, arg, 0);
}
static PyObject *file_analog_index(FileObject *self, PyObject *arg)
{
    return index_common(self, arg, 1);
}

/* analog_scaling(channel) -> (offset, scale, gen_scale) */
static PyObject *file_analog_scaling(FileObject *self, PyObject *arg)
{
    if (pyc3d_enter(self) < 0) return NULL;
    size_t c;
    PyObject *r = NULL;
    if (pyc3d_channel_arg(self, arg, &c) == 0) {
        c3d_channel_scaling s;
        c3d_status st = c3d_analog_scaling(self->file, c, &s);
        if (st != C3D_OK)
            pyc3d_raise(st, "analog_scaling", NULL, -1, NULL);
        else
            r = Py_BuildValue("(ddd)", s.offset, s.scale, s.gen_scale);
    }
    pyc3d_leave(self);
    return r;
}

/* channel_scaling(channel) -> dict (c3d_channel_scaling) */
static PyObject *file_channel_scaling(FileObject *self, PyObject *arg)
{
    if (pyc3d_enter(self) < 0) return NULL;
    size_t c;
    PyObject *r = NULL;
    if (pyc3d_channel_arg(self, arg, &c) == 0) {
        c3d_channel_scaling s;
        c3d_status st = c3d_analog_scaling(self->file, c, &s);
        if (st != C3D_OK) {
            pyc3d_raise(st, "channel_scaling", NULL, -1, NULL);
        } else {
            PyObject *label = pyc3d_str(s.label), *unit = pyc3d_str(s.unit);
            if (label && unit)
                r = Py_BuildValue("{sdsdsdsdsOsOsiss,sO}", "offset", s.offset, "scale", s.scale,
                                  "gen_scale", s.gen_scale, "factor", s.factor, "label", label,
                                  "unit", unit, "bits", s.bits, "format",
                                  s.format == C3D_ANALOG_UNSIGNED ? "unsigned" : "signed",
                                  "format_declared", s.format_declared ? Py_True : Py_False);
            Py_XDECREF(label);
            Py_XDECREF(unit);
        }
    }
    pyc3d_leave(self);
    return r;
}

/* ---- events and diagnostics ------------------------------------------------- */

/* _events() -> [(source, label, context, description, subject, time, frame,
 *               icon_id, status), ...] with source "header" or "event" */
static PyObject *file_events(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_event_count(self->file);
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        c3d_event ev;
        c3d_status st = c3d_event_at(self->file, i, &ev);
        PyObject *t = NULL;
        if (st != C3D_OK) {
            pyc3d_raise(st, "c3d_event_at", NULL, -1, NULL);
        } else {
            PyObject *l = pyc3d_str(ev.label), *c = pyc3d_str(ev.context),
                     *d = pyc3d_str(ev.description), *s = pyc3d_str(ev.subject);
            if (l && c && d && s)
                t = Py_BuildValue("(sOOOOdLii)", ev.source == C3D_EVENT_HEADER ? "header" : "event",
                                  l, c, d, s, ev.time, (long long)ev.frame, (int)ev.icon_id,
                                  ev.status);
            Py_XDECREF(l);
            Py_XDECREF(c);
            Py_XDECREF(d);
            Py_XDECREF(s);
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

/* _diagnostics() -> [(code, name, offset, message), ...] */
static PyObject *file_diagnostics(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_diagnostic_count(self->file);
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        c3d_diagnostic dg;
        c3d_status st = c3d_diagnostic_at(self->file, i, &dg);
        PyObject *t = NULL;
        if (st != C3D_OK) {
            pyc3d_raise(st, "c3d_diagnostic_at", NULL, -1, NULL);
        } else {
            PyObject *msg = pyc3d_str(dg.message);
            if (msg)
                t = Py_BuildValue("(isKO)", (int)dg.code, c3d_diagnostic_name(dg.code),
                                  (unsigned long long)dg.offset, msg);
            Py_XDECREF(msg);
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

/* "capture" or "trial" -> c3d_time_base; -1 with ValueError otherwise. */
static int time_base_of(PyObject *name, c3d_time_base *out)
{
    if (PyUnicode_Check(name) && PyUnicode_CompareWithASCIIString(name, "capture") == 0)
        *out = C3D_TIME_CAPTURE;
    else if (PyUnicode_Check(name) && PyUnicode_CompareWithASCIIString(name, "trial") == 0)
        *out = C3D_TIME_TRIAL;
    else {
        PyErr_Format(PyExc_ValueError, "base must be 'capture' or 'trial', not %R", name);
        return -1;
    }
    return 0;
}

/* _time_origin(base) -> float (c3d_time_origin) */
static PyObject *file_time_origin(FileObject *self, PyObject *base)
{
    c3d_time_base b;
    if (time_base_of(base, &b) < 0 || pyc3d_enter(self) < 0) return NULL;
    double t = c3d_time_origin(self->file, b);
    pyc3d_leave(self);
    return PyFloat_FromDouble(t);
}

/* _event_times(base) -> [float] (c3d_event_time of every event, in order) */
static PyObject *file_event_times(FileObject *self, PyObject *base)
{
    c3d_time_base b;
    if (time_base_of(base, &b) < 0 || pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_event_count(self->file);
    PyObject *list = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; list != NULL && i < n; i++) {
        c3d_event ev;
        PyObject *t = c3d_event_at(self->file, i, &ev) == C3D_OK
                          ? PyFloat_FromDouble(c3d_event_time(self->file, &ev, b))
                          : pyc3d_raise(C3D_ERR_RANGE, "c3d_event_at", NULL, -1, NULL);
        if (t == NULL) {
            Py_CLEAR(list);
            break;
        }
        PyList_SET_ITEM(list, (Py_ssize_t)i, t);
    }
    pyc3d_leave(self);
    return list;
}

/* _diagnostic_principal() -> the index of the diagnostic a warning names,
 * None without diagnostics */
static PyObject *file_diagnostic_principal(FileObject *self, PyObject *unused)
{
    (void)unused;
    if (pyc3d_enter(self) < 0) return NULL;
    size_t n = c3d_diagnostic_count(self->file);
    size_t i = c3d_diagnostic_principal(self->file);
    pyc3d_leave(self);
    if (i >= n) Py_RETURN_NONE;
    return PyLong_FromSize_t(i);
}

/* ---- type ------------------------------------------------------------------ */

#define METH_KW(f) (PyCFunction)(void (*)(void))(f)

PyMethodDef pyc3d_file_methods[] = {
    {"_open_path", METH_KW(file_open_path), METH_VARARGS | METH_KEYWORDS | METH_CLASS,
     "_open_path(path, params_only=False, strict=False, pool=None) -> File (c3d_open_path)"},
    {"_open_memory", METH_KW(file_open_memory), METH_VARARGS | METH_KEYWORDS | METH_CLASS,
     "_open_memory(data, params_only=False, strict=False, pool=None) -> File (c3d_open_memory)"},
    {"_new", METH_KW(file_new), METH_VARARGS | METH_KEYWORDS | METH_CLASS,
     "_new(point_rate, samples_per_frame=0, processor=None, storage=None, gen_scale=0.0, "
     "point_units=None) -> File (c3d_new)"},
    {"close", (PyCFunction)file_close, METH_NOARGS,
     "close(): free the handle (deferred while numpy views of its data are alive)"},
    {"__enter__", (PyCFunction)file_enter_ctx, METH_NOARGS, NULL},
    {"__exit__", (PyCFunction)file_exit_ctx, METH_VARARGS, NULL},
    {"info", (PyCFunction)file_info, METH_NOARGS, "info() -> dict (c3d_file_info)"},
    {"header", (PyCFunction)file_header, METH_NOARGS, "header() -> dict (c3d_file_header)"},
    {"_address", (PyCFunction)file_address, METH_O, "_address(name) -> data pointer as int"},
    {"analog_f32", METH_KW(file_analog_f32), METH_VARARGS | METH_KEYWORDS,
     "analog_f32(first=0, count=None, channels=None) -> float32 copy of physical values"},
    {"point_index", (PyCFunction)file_point_index, METH_O, "point_index(label) -> int"},
    {"analog_index", (PyCFunction)file_analog_index, METH_O, "analog_index(label) -> int"},
    {"analog_scaling", (PyCFunction)file_analog_scaling, METH_O,
     "analog_scaling(channel) -> (offset, scale, gen_scale)"},
    {"channel_scaling", (PyCFunction)file_channel_scaling, METH_O,
     "channel_scaling(channel) -> dict (c3d_analog_scaling)"},
    {"_events", (PyCFunction)file_events, METH_NOARGS, "_events() -> list of tuples"},
    {"_diagnostics", (PyCFunction)file_diagnostics, METH_NOARGS,
     "_diagnostics() -> list of (code, name, offset, message)"},
    {"_diagnostic_principal", (PyCFunction)file_diagnostic_principal, METH_NOARGS,
     "_diagnostic_principal() -> index or None (c3d_diagnostic_principal)"},
    {"_time_origin", (PyCFunction)file_time_origin, METH_O,
     "_time_origin(base) -> float (c3d_time_origin; base 'capture' or 'trial')"},
    {"_event_times", (PyCFunction)file_event_times, METH_O,
     "_event_times(base) -> list of float (c3d_event_time)"},
    {NULL, NULL, 0, NULL},
};

#define INFO(name, field, doc)                                                                     \
    {                                                                                              \
        name, (getter)file_get_info_field, NULL, doc, (void *)(intptr_t)(field)                    \
    }
#define ARRAY(name, kind, doc)                                                                     \
    {                                                                                              \
        name, (getter)file_get_array, NULL, doc, (void *)(intptr_t)(kind)                          \
    }
#define LABELS(name, kind, doc)                                                                    \
    {                                                                                              \
        name, (getter)file_get_labels, NULL, doc, (void *)(intptr_t)(kind)                         \
    }

static PyGetSetDef file_getset[] = {
    {"closed", (getter)file_get_closed, NULL, "True after close()", NULL},
    {"_exports", (getter)file_get_exports, NULL, "number of live array owners", NULL},
    {"_freed", (getter)file_get_freed, NULL, "True once the handle is freed", NULL},
    INFO("processor", I_PROCESSOR, "'intel', 'dec' or 'mips'"),
    INFO("storage", I_STORAGE, "'int' or 'float'"),
    INFO("analog_format", I_ANALOG_FORMAT, "'signed' or 'unsigned'"),
    INFO("point_count", I_POINTS, "POINT:USED"),
    INFO("analog_count", I_CHANNELS, "ANALOG:USED"),
    INFO("samples_per_frame", I_SPF, "analog samples per channel per frame"),
    INFO("frames", I_FRAMES, "frames decoded"),
    INFO("frames_declared", I_FRAMES_DECLARED, "frames the parameters declare"),
    INFO("first_frame", I_FIRST, "the file's own number of its first frame"),
    INFO("last_frame", I_LAST, "first_frame + frames - 1"),
    INFO("point_rate", I_POINT_RATE, "Hz"),
    INFO("analog_rate", I_ANALOG_RATE, "Hz"),
    INFO("point_scale", I_POINT_SCALE, "POINT:SCALE as stored"),
    INFO("gen_scale", I_GEN_SCALE, "ANALOG:GEN_SCALE"),
    INFO("plate_count", I_PLATES, "FORCE_PLATFORM:USED"),
    INFO("event_count", I_EVENTS, "header + EVENT group events"),
    INFO("file_size", I_FILE_SIZE, "bytes"),
    ARRAY("points", A_POINTS, "float32 [frames, points, 3], NaN for invalid (zero-copy)"),
    ARRAY("residuals", A_RESIDUALS, "float32 [frames, points], -1 for invalid (zero-copy)"),
    ARRAY("cameras", A_CAMERAS, "uint8 [frames, points] camera masks (zero-copy)"),
    ARRAY("point_word4", A_WORD4, "float32 [frames, points] fourth words as stored (zero-copy)"),
    ARRAY("analog", A_ANALOG, "float64 [samples, channels] physical values (zero-copy)"),
    ARRAY("analog_raw", A_ANALOG_RAW, "float32 [samples, channels] samples as stored (zero-copy)"),
    LABELS("point_labels", L_POINT_LABELS, "list of str"),
    LABELS("point_descriptions", L_POINT_DESCRIPTIONS, "list of str"),
    LABELS("point_kinds", L_POINT_KINDS,
           "list of str: 'marker', 'angle', 'force', 'moment', 'power', 'scalar', 'other'"),
    LABELS("point_units", L_POINT_UNITS,
           "list of str: each point's units (POINT:UNITS or *_UNITS)"),
    LABELS("analog_labels", L_ANALOG_LABELS, "list of str"),
    LABELS("analog_descriptions", L_ANALOG_DESCRIPTIONS, "list of str"),
    LABELS("analog_units", L_ANALOG_UNITS, "list of str"),
    ARRAY("rotations", A_ROTATIONS,
          "float32 [frames, segments, 4, 4] ROTATION poses, [row, column] (zero-copy)"),
    ARRAY("rotation_reliability", A_ROTATION_RELIABILITY,
          "float32 [frames, segments], < 0 for an invalid pose (zero-copy)"),
    LABELS("rotation_labels", L_ROTATION_LABELS, "list of str: ROTATION:LABELS"),
    {"units", (getter)file_get_units, NULL, "POINT:UNITS", NULL},
    {"subjects", (getter)file_get_subjects, NULL,
     "list of {'name', 'prefix', 'points': [indices]} (SUBJECTS group)", NULL},
    {NULL, NULL, NULL, NULL, NULL},
};

PyTypeObject pyc3d_FileType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "libc3d._File",
    .tp_basicsize = sizeof(FileObject),
    .tp_dealloc = (destructor)file_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "An open C3D file (a c3d_file handle).  Use libc3d.open() or libc3d.new().",
    .tp_weaklistoffset = offsetof(FileObject, weakreflist),
    .tp_getset = file_getset,
};
