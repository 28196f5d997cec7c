/* libc3d.Pool: a c3d_pool for opening many files in turn (the arrays a
 * closed file frees are given to the next open).  A File opened through a
 * pool keeps working after the Pool object is gone: the C pool lives on
 * until its last block is freed. */
#include "pyc3d.h"

static void pool_dealloc(pyc3d_Pool *self)
{
    c3d_pool_free(self->pool);
    self->pool = NULL;
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Pool(max_bytes=0): 0 keeps up to 1 GiB of free blocks. */
static PyObject *pool_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    static char *kwlist[] = {"max_bytes", NULL};
    Py_ssize_t max_bytes = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|n:Pool", kwlist, &max_bytes)) return NULL;
    if (max_bytes < 0) {
        PyErr_SetString(PyExc_ValueError, "max_bytes must be >= 0");
        return NULL;
    }
    pyc3d_Pool *self = (pyc3d_Pool *)type->tp_alloc(type, 0);
    if (self == NULL) return NULL;
    self->pool = c3d_pool_new((size_t)max_bytes);
    if (self->pool == NULL) {
        Py_DECREF(self);
        return PyErr_NoMemory();
    }
    return (PyObject *)self;
}

/* stats() -> dict (c3d_pool_info) */
static PyObject *pool_stats(pyc3d_Pool *self, PyObject *unused)
{
    (void)unused;
    c3d_pool_stats s;
    c3d_pool_info(self->pool, &s);
    return Py_BuildValue("{s:K,s:K,s:n,s:n,s:n}", "reused", (unsigned long long)s.reused,
                         "allocated", (unsigned long long)s.allocated, "kept_blocks",
                         (Py_ssize_t)s.kept_blocks, "kept_bytes", (Py_ssize_t)s.kept_bytes,
                         "outstanding", (Py_ssize_t)s.outstanding);
}

static PyMethodDef pool_methods[] = {
    {"stats", (PyCFunction)pool_stats, METH_NOARGS,
     "stats() -> dict: reused, allocated, kept_blocks, kept_bytes, outstanding"},
    {NULL, NULL, 0, NULL},
};

const c3d_allocator *pyc3d_pool_allocator(PyObject *pool)
{
    if (pool == NULL || pool == Py_None) return &pyc3d_allocator;
    if (!PyObject_TypeCheck(pool, &pyc3d_PoolType)) {
        PyErr_SetString(PyExc_TypeError, "pool must be a libc3d.Pool or None");
        return NULL;
    }
    return c3d_pool_allocator(((pyc3d_Pool *)pool)->pool);
}

PyTypeObject pyc3d_PoolType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_libc3d.Pool",
    .tp_basicsize = sizeof(pyc3d_Pool),
    .tp_dealloc = (destructor)pool_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "Pool(max_bytes=0): blocks of closed files handed to the next open (c3d_pool)",
    .tp_methods = pool_methods,
    .tp_new = pool_new,
};
