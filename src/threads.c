/* Threads for the decoder (POSIX threads).  No thread exists unless a call
 * asks for more than one; every thread is joined before the call returns. */
#include "threads.h"

#include <pthread.h>

typedef struct task_slot {
    pthread_t thread;
    c3d__task_fn fn;
    void *ctx;
    size_t index;
    bool started;
} task_slot;

static void *task_main(void *arg)
{
    task_slot *s = arg;
    s->fn(s->ctx, s->index);
    return NULL;
}

#define MAX_SLOTS 64u

void c3d__run_tasks(size_t n, c3d__task_fn fn, void *ctx)
{
    task_slot slots[MAX_SLOTS];
    size_t first = 0;
    while (first < n) {
        size_t batch = n - first < MAX_SLOTS ? n - first : MAX_SLOTS;
        /* tasks 1.. of the batch on new threads, task 0 on the caller */
        for (size_t i = 1; i < batch; i++) {
            slots[i] = (task_slot){0};
            slots[i].fn = fn;
            slots[i].ctx = ctx;
            slots[i].index = first + i;
            slots[i].started = pthread_create(&slots[i].thread, NULL, task_main, &slots[i]) == 0;
        }
        fn(ctx, first);
        for (size_t i = 1; i < batch; i++) {
            if (slots[i].started)
                pthread_join(slots[i].thread, NULL);
            else
                fn(ctx, first + i); /* no thread to be had: run it here */
        }
        first += batch;
    }
}

struct c3d_lock {
    pthread_mutex_t m;
};

c3d_lock *c3d__lock_new(const c3d_alloc *al)
{
    c3d_lock *l = c3d__malloc(al, sizeof *l);
    if (l && pthread_mutex_init(&l->m, NULL) != 0) {
        c3d__free(al, l);
        return NULL;
    }
    return l;
}

void c3d__lock_free(const c3d_alloc *al, c3d_lock *l)
{
    if (!l) return;
    pthread_mutex_destroy(&l->m);
    c3d__free(al, l);
}

void c3d__lock(c3d_lock *l)
{
    if (l) pthread_mutex_lock(&l->m);
}

void c3d__unlock(c3d_lock *l)
{
    if (l) pthread_mutex_unlock(&l->m);
}
