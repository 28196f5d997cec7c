/* Threads for the decoder: run tasks on several threads, and a mutex.
 * Internal, not installed. */
#ifndef C3D_THREADS_H
#define C3D_THREADS_H

#include "c3d_internal.h"

typedef void (*c3d__task_fn)(void *ctx, size_t index);

/* Runs fn(ctx, i) for i in [0, n): task 0 (of each batch of 64) on the
 * calling thread, the others on new threads, all joined before the call
 * returns.  A task whose thread cannot be created runs on the caller. */
void c3d__run_tasks(size_t n, c3d__task_fn fn, void *ctx);

typedef struct c3d_lock c3d_lock;

c3d_lock *c3d__lock_new(const c3d_alloc *al); /* NULL when out of memory */
void c3d__lock_free(const c3d_alloc *al, c3d_lock *l);
void c3d__lock(c3d_lock *l); /* NULL: nothing */
void c3d__unlock(c3d_lock *l);

#endif
