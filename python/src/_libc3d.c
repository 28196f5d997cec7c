/*
 * _libc3d: module init, libc3d.C3DError, string conversion and enum names.
 * See pyc3d.h for the layout of the extension.
 */
#define PYC3D_IMPORT_ARRAY
#include "pyc3d.h"

#include <stdio.h>
#include <string.h>

PyObject *pyc3d_Error;             /* the class raised */
static PyObject *pyc3d_Error_base; /* _libc3d.C3DError */

/* ---- allocator: PyMem_Raw* (thread-safe without the GIL, and traced by
 * tracemalloc, so a test can see the handle's memory come and go) -------- */

static void *raw_malloc(void *ctx, size_t n)
{
    (void)ctx;
    return PyMem_RawMalloc(n);
}
static void *raw_realloc(void *ctx, void *p, size_t n)
{
    (void)ctx;
    return PyMem_RawRealloc(p, n);
}
static void raw_free(void *ctx, void *p)
{
    (void)ctx;
    PyMem_RawFree(p);
}

const c3d_allocator pyc3d_allocator = {raw_malloc, raw_realloc, raw_free, NULL};

/* ---- status names --------------------------------------------------------- */

/* ---- errors -------------------------------------------------------------- */

PyObject *pyc3d_raise(c3d_status code, const char *what, const char *message, long long offset,
                      const char *param)
{
    if (message == NULL) message = c3d_strerror(code);
    PyObject *msg = pyc3d_str(message);
    PyObject *off = offset >= 0 ? PyLong_FromLongLong(offset) : Py_NewRef(Py_None);
    PyObject *par = pyc3d_str(param ? param : "");
    PyObject *wh = pyc3d_str(what ? what : "");
    PyObject *args = NULL;
    if (msg && off && par && wh) args = Py_BuildValue("(iOOOO)", (int)code, msg, off, par, wh);
    if (args) {
        PyErr_SetObject(pyc3d_Error, args);
        Py_DECREF(args);
    }
    Py_XDECREF(msg);
    Py_XDECREF(off);
    Py_XDECREF(par);
    Py_XDECREF(wh);
    return NULL;
}

/* A failed system call: C3DError(code, "cannot open: <strerror>", None, "",
 * what, errno), which libc3d/__init__.py makes a FileNotFoundError,
 * IsADirectoryError, PermissionError (or OSError) that is also a
 * C3DError; raised as that instance, whatever class it chose. */
static PyObject *raise_system(const char *what, const c3d_error *err)
{
    char message[256];
    snprintf(message, sizeof message, "cannot open: %s", strerror(err->sys_errno));
    PyObject *args = Py_BuildValue("(isOssi)", (int)err->code, message, Py_None, "",
                                   what ? what : "", err->sys_errno);
    PyObject *inst = args ? PyObject_CallObject(pyc3d_Error, args) : NULL;
    Py_XDECREF(args);
    if (inst != NULL) {
        PyErr_SetObject((PyObject *)Py_TYPE(inst), inst);
        Py_DECREF(inst);
    }
    return NULL;
}

PyObject *pyc3d_raise_err(const char *what, const c3d_error *err, c3d_status code)
{
    if (err->code == C3D_ERR_IO && err->sys_errno != 0) return raise_system(what, err);
    if (err->code != C3D_OK && err->message != NULL)
        return pyc3d_raise(err->code, what, err->message, (long long)err->offset, err->param);
    return pyc3d_raise(code, what, NULL, -1, NULL);
}

PyObject *pyc3d_edit_failed(c3d_status st, const char *what)
{
    if (st == C3D_ERR_NOMEM) return PyErr_NoMemory();
    return pyc3d_raise(st, what, NULL, -1, NULL);
}

/* ---- strings -------------------------------------------------------------- */

/* Length of the valid UTF-8 sequence at s (at most `left` bytes), 0 when s
 * does not start one (RFC 3629: no overlong forms, surrogates or values
 * above U+10FFFF). */
static size_t utf8_sequence(const unsigned char *s, size_t left)
{
    unsigned char c = s[0], lo = 0x80, hi = 0xbf;
    size_t n;
    if (c < 0x80) return 1;
    if (c >= 0xc2 && c <= 0xdf)
        n = 2;
    else if (c >= 0xe0 && c <= 0xef)
        n = 3;
    else if (c >= 0xf0 && c <= 0xf4)
        n = 4;
    else
        return 0;
    if (n > left) return 0;
    if (c == 0xe0)
        lo = 0xa0;
    else if (c == 0xed)
        hi = 0x9f;
    else if (c == 0xf0)
        lo = 0x90;
    else if (c == 0xf4)
        hi = 0x8f;
    if (s[1] < lo || s[1] > hi) return 0;
    for (size_t i = 2; i < n; i++)
        if (s[i] < 0x80 || s[i] > 0xbf) return 0;
    return n;
}

PyObject *pyc3d_str_n(const char *str, size_t len)
{
    if (str == NULL) return PyUnicode_FromStringAndSize("", 0);
    if (len > (size_t)PY_SSIZE_T_MAX) return PyErr_NoMemory();
    PyObject *u = PyUnicode_DecodeUTF8(str, (Py_ssize_t)len, NULL);
    if (u != NULL || !PyErr_ExceptionMatches(PyExc_UnicodeDecodeError)) return u;
    PyErr_Clear();
    /* Mixed: UTF-8 sequences decoded, other bytes as Latin-1. */
    Py_UCS4 *buf = PyMem_Malloc((len ? len : 1) * sizeof *buf);
    if (buf == NULL) return PyErr_NoMemory();
    const unsigned char *s = (const unsigned char *)str;
    size_t i = 0, n = 0;
    while (i < len) {
        size_t k = utf8_sequence(s + i, len - i);
        if (k == 0) {
            buf[n++] = s[i++];
            continue;
        }
        Py_UCS4 cp;
        if (k == 1)
            cp = s[i];
        else if (k == 2)
            cp = ((Py_UCS4)(s[i] & 0x1f) << 6) | (Py_UCS4)(s[i + 1] & 0x3f);
        else if (k == 3)
            cp = ((Py_UCS4)(s[i] & 0x0f) << 12) | ((Py_UCS4)(s[i + 1] & 0x3f) << 6) |
                 (Py_UCS4)(s[i + 2] & 0x3f);
        else
            cp = ((Py_UCS4)(s[i] & 0x07) << 18) | ((Py_UCS4)(s[i + 1] & 0x3f) << 12) |
                 ((Py_UCS4)(s[i + 2] & 0x3f) << 6) | (Py_UCS4)(s[i + 3] & 0x3f);
        buf[n++] = cp;
        i += k;
    }
    u = PyUnicode_FromKindAndData(PyUnicode_4BYTE_KIND, buf, (Py_ssize_t)n);
    PyMem_Free(buf);
    return u;
}

PyObject *pyc3d_str(const char *s)
{
    return pyc3d_str_n(s, s ? strlen(s) : 0);
}

const char *pyc3d_utf8(PyObject *obj, const char *what)
{
    Py_ssize_t n;
    if (!PyUnicode_Check(obj)) {
        PyErr_Format(PyExc_TypeError, "%s must be str, not %.100s", what, Py_TYPE(obj)->tp_name);
        return NULL;
    }
    const char *s = PyUnicode_AsUTF8AndSize(obj, &n);
    if (s == NULL) return NULL;
    if (strlen(s) != (size_t)n) {
        PyErr_Format(PyExc_ValueError, "%s must not contain NUL characters", what);
        return NULL;
    }
    return s;
}

/* ---- enums ---------------------------------------------------------------- */

typedef struct {
    const char *name;
    int value;
} enum_name;

static const enum_name processors[] = {
    {"intel", C3D_PROC_INTEL},
    {"dec", C3D_PROC_DEC},
    {"mips", C3D_PROC_MIPS},
    {"sgi", C3D_PROC_MIPS},
    {NULL, 0},
};
static const enum_name storages[] = {
    {"int", C3D_STORAGE_INT},
    {"integer", C3D_STORAGE_INT},
    {"float", C3D_STORAGE_FLOAT},
    {NULL, 0},
};
static const enum_name scale_modes[] = {
    {"keep_physical", C3D_SCALE_KEEP_PHYSICAL},
    {"rescale", C3D_SCALE_RESCALE},
    {NULL, 0},
};

static int parse_enum(PyObject *obj, const enum_name *names, int *out, const char *what,
                      int allow_none)
{
    if (obj == NULL || obj == Py_None) {
        if (!allow_none) {
            PyErr_Format(PyExc_TypeError, "%s is required", what);
            return -1;
        }
        *out = 0;
        return 0;
    }
    if (PyUnicode_Check(obj)) {
        const char *s = PyUnicode_AsUTF8(obj);
        if (s == NULL) return -1;
        for (const enum_name *e = names; e->name; e++) {
            if (PyOS_stricmp(s, e->name) == 0) {
                *out = e->value;
                return 0;
            }
        }
    } else if (PyLong_Check(obj)) {
        long v = PyLong_AsLong(obj);
        if (v == -1 && PyErr_Occurred()) return -1;
        for (const enum_name *e = names; e->name; e++) {
            if (e->value == v) {
                *out = e->value;
                return 0;
            }
        }
    }
    char list[200] = "";
    size_t len = 0;
    for (const enum_name *e = names; e->name && len < sizeof list - 40; e++)
        len += (size_t)PyOS_snprintf(list + len, sizeof list - len, "%s'%s'",
                                     e == names ? "" : ", ", e->name);
    PyErr_Format(PyExc_ValueError, "unknown %s %R (one of %s)", what, obj, list);
    return -1;
}

int pyc3d_parse_processor(PyObject *obj, c3d_processor *out)
{
    int v;
    if (parse_enum(obj, processors, &v, "processor", 1) < 0) return -1;
    *out = (c3d_processor)v;
    return 0;
}

int pyc3d_parse_storage(PyObject *obj, c3d_storage *out)
{
    int v;
    if (parse_enum(obj, storages, &v, "storage", 1) < 0) return -1;
    *out = (c3d_storage)v;
    return 0;
}

int pyc3d_parse_scale_mode(PyObject *obj, c3d_scale_mode *out)
{
    int v;
    if (parse_enum(obj, scale_modes, &v, "mode", 0) < 0) return -1;
    *out = (c3d_scale_mode)v;
    return 0;
}

/* ---- integers ------------------------------------------------------------- */

int pyc3d_as_u64(PyObject *obj, uint64_t *out, const char *what)
{
    PyObject *idx = PyNumber_Index(obj);
    if (idx == NULL) return -1;
    int overflow;
    long long sv = PyLong_AsLongLongAndOverflow(idx, &overflow);
    if (sv == -1 && PyErr_Occurred()) {
        Py_DECREF(idx);
        return -1;
    }
    if (overflow < 0 || (overflow == 0 && sv < 0)) {
        Py_DECREF(idx);
        PyErr_Format(PyExc_ValueError, "%s must not be negative", what);
        return -1;
    }
    unsigned long long v = PyLong_AsUnsignedLongLong(idx);
    Py_DECREF(idx);
    if (v == (unsigned long long)-1 && PyErr_Occurred()) {
        if (PyErr_ExceptionMatches(PyExc_OverflowError)) {
            PyErr_Clear();
            PyErr_Format(PyExc_OverflowError, "%s is too large", what);
        }
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

int pyc3d_as_u32(PyObject *obj, uint32_t *out, const char *what)
{
    uint64_t v;
    if (pyc3d_as_u64(obj, &v, what) < 0) return -1;
    if (v > UINT32_MAX) {
        PyErr_Format(PyExc_OverflowError, "%s is too large", what);
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

int pyc3d_as_size(PyObject *obj, size_t *out, const char *what)
{
    uint64_t v;
    if (pyc3d_as_u64(obj, &v, what) < 0) return -1;
    if (v > SIZE_MAX) {
        PyErr_Format(PyExc_OverflowError, "%s is too large", what);
        return -1;
    }
    *out = (size_t)v;
    return 0;
}

/* ---- module functions ------------------------------------------------------ */

static PyObject *mod_strerror(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long code = PyLong_AsLong(arg);
    if (code == -1 && PyErr_Occurred()) return NULL;
    return pyc3d_str(c3d_strerror((c3d_status)code));
}

static PyObject *mod_status_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long code = PyLong_AsLong(arg);
    if (code == -1 && PyErr_Occurred()) return NULL;
    return PyUnicode_FromString(c3d_status_name((c3d_status)code));
}

static PyObject *mod_diag_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long code = PyLong_AsLong(arg);
    if (code == -1 && PyErr_Occurred()) return NULL;
    return pyc3d_str(c3d_diagnostic_name((c3d_diagnostic_code)code));
}

static PyObject *mod_audit_name(PyObject *mod, PyObject *arg)
{
    (void)mod;
    long code = PyLong_AsLong(arg);
    if (code == -1 && PyErr_Occurred()) return NULL;
    return pyc3d_str(c3d_audit_name((c3d_audit_code)code));
}

/* _set_error_class(cls): libc3d/__init__.py's C3DError (a subclass of
 * _libc3d.C3DError with attributes) becomes the class raised. */
static PyObject *mod_set_error_class(PyObject *mod, PyObject *cls)
{
    (void)mod;
    if (!PyType_Check(cls) || !PyObject_IsSubclass(cls, pyc3d_Error_base)) {
        PyErr_SetString(PyExc_TypeError, "a subclass of _libc3d.C3DError is needed");
        return NULL;
    }
    Py_INCREF(cls);
    Py_XSETREF(pyc3d_Error, cls);
    Py_RETURN_NONE;
}

static PyMethodDef module_methods[] = {
    {"_set_error_class", mod_set_error_class, METH_O, "_set_error_class(cls)"},
    {"strerror", mod_strerror, METH_O, "strerror(code) -> c3d_strerror(code)"},
    {"status_name", mod_status_name, METH_O, "status_name(code) -> 'TRUNCATED', ..."},
    {"diagnostic_name", mod_diag_name, METH_O,
     "diagnostic_name(code) -> c3d_diagnostic_name(code)"},
    {"audit_name", mod_audit_name, METH_O, "audit_name(code) -> c3d_audit_name(code)"},
    {"filtfilt", pyc3d_filtfilt, METH_VARARGS,
     "filtfilt(x, rate, cutoff, order) -> c3d_filtfilt of a 1-D array (a new array)"},
    {NULL, NULL, 0, NULL},
};

/* ---- the File type's method table, assembled from the files -------------- */

extern PyMethodDef pyc3d_file_methods[];
static PyMethodDef all_methods[160];

static int assemble_methods(void)
{
    PyMethodDef *tables[] = {pyc3d_file_methods, pyc3d_param_methods, pyc3d_edit_methods,
                             pyc3d_save_methods, pyc3d_process_methods};
    size_t n = 0;
    for (size_t t = 0; t < sizeof tables / sizeof tables[0]; t++) {
        for (PyMethodDef *m = tables[t]; m->ml_name; m++) {
            if (n + 1 >= sizeof all_methods / sizeof all_methods[0]) {
                PyErr_SetString(PyExc_SystemError, "_libc3d: method table too small");
                return -1;
            }
            all_methods[n++] = *m;
        }
    }
    memset(&all_methods[n], 0, sizeof all_methods[n]);
    pyc3d_FileType.tp_methods = all_methods;
    return 0;
}

static struct PyModuleDef moduledef = {
    PyModuleDef_HEAD_INIT,
    "_libc3d",
    "CPython binding of libc3d (include/c3d.h); use the libc3d package.",
    -1,
    module_methods,
    NULL,
    NULL,
    NULL,
    NULL,
};

PyMODINIT_FUNC PyInit__libc3d(void);

PyMODINIT_FUNC PyInit__libc3d(void)
{
    import_array();
    if (assemble_methods() < 0) return NULL;
    if (PyType_Ready(&pyc3d_FileType) < 0 || PyType_Ready(&pyc3d_OwnerType) < 0 ||
        PyType_Ready(&pyc3d_PoolType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&moduledef);
    if (m == NULL) return NULL;
    /* C3DError(code, message, offset, param, call): attributes and str()
     * are made in libc3d/__init__.py, which subclasses this. */
    pyc3d_Error_base = PyErr_NewExceptionWithDoc(
        "_libc3d.C3DError", "A libc3d call failed: args are (code, message, offset, param, call).",
        NULL, NULL);
    if (pyc3d_Error_base == NULL || PyModule_AddObjectRef(m, "C3DError", pyc3d_Error_base) < 0)
        goto fail;
    pyc3d_Error = Py_NewRef(pyc3d_Error_base);
    if (PyModule_AddObjectRef(m, "File", (PyObject *)&pyc3d_FileType) < 0 ||
        PyModule_AddObjectRef(m, "ArrayOwner", (PyObject *)&pyc3d_OwnerType) < 0 ||
        PyModule_AddObjectRef(m, "Pool", (PyObject *)&pyc3d_PoolType) < 0)
        goto fail;
    if (PyModule_AddStringConstant(m, "C3D_VERSION", C3D_VERSION_STRING) < 0) goto fail;
    for (int i = 0; i < C3D_STATUS_COUNT; i++) {
        char name[40];
        PyOS_snprintf(name, sizeof name, "%s%s", i ? "ERR_" : "", c3d_status_name((c3d_status)i));
        if (PyModule_AddIntConstant(m, name, i) < 0) goto fail;
    }
    if (PyModule_AddIntConstant(m, "FORCES_SI", C3D_FORCES_SI) < 0 ||
        PyModule_AddIntConstant(m, "FORCES_NO_BASELINE", C3D_FORCES_NO_BASELINE) < 0 ||
        PyModule_AddIntConstant(m, "FORCES_POINT_RATE", C3D_FORCES_POINT_RATE) < 0 ||
        PyModule_AddIntConstant(m, "ZERO_FILE", C3D_ZERO_FILE) < 0 ||
        PyModule_AddIntConstant(m, "ZERO_FRAMES", C3D_ZERO_FRAMES) < 0 ||
        PyModule_AddIntConstant(m, "ZERO_AUTO", C3D_ZERO_AUTO) < 0 ||
        PyModule_AddIntConstant(m, "PLATE_MAX_CHANNELS", C3D_PLATE_MAX_CHANNELS) < 0 ||
        PyModule_AddIntConstant(m, "AUDIT_CODE_COUNT", C3D_AUDIT_CODE_COUNT) < 0 ||
        PyModule_AddIntConstant(m, "HEADER_EVENTS", C3D_HEADER_EVENTS) < 0)
        goto fail;
    return m;
fail:
    Py_DECREF(m);
    return NULL;
}
