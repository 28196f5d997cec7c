/* A pool of large blocks for opening many files one after another.  Fresh
 * memory from the system arrives as zeroed pages, one fault each: for a
 * full open that zeroing costs about as much as the decoding.  Blocks a
 * close frees are kept and handed to the next open of a similar file. */
#include "c3d_internal.h"
#include "threads.h"

#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#define POOL_MIN          ((size_t)1 << 20) /* smaller blocks go to malloc     */
#define POOL_GRAIN        ((size_t)2 << 20) /* large blocks: whole huge pages  */
#define POOL_DEFAULT_KEEP ((size_t)1 << 30)
#define HEAD              64u /* keeps the caller's alignment    */

/* In front of every block the pool hands out. */
typedef struct block_head {
    size_t cap;  /* bytes after the head */
    bool pooled; /* a large block: goes back to the free list */
} block_head;

typedef struct free_block {
    block_head *head;
    size_t cap;
} free_block;

struct c3d_pool {
    c3d_allocator allocator; /* what c3d_pool_allocator hands out */
    c3d_alloc al;            /* the C library's, for the pool itself */
    c3d_lock *lock;
    free_block *kept;
    size_t nkept, cap_kept, kept_bytes, max_bytes;
    uint64_t reused, allocated;
    bool closing; /* c3d_pool_free called: keep nothing more */
    /* 1 (the pool's own, given up by c3d_pool_free) + the blocks handed out
     * and not yet freed: whoever takes it to 0 frees the pool.  Atomic, so
     * that small blocks never take the lock. */
    atomic_size_t refs;
};

static void *data_of(block_head *h)
{
    return (uint8_t *)h + HEAD;
}

static block_head *head_of(void *p)
{
    return (block_head *)(void *)((uint8_t *)p - HEAD);
}

/* Index of the smallest kept block of n bytes or more, at most twice n
 * (a much larger one stays for a larger file); nkept when none fits. */
static size_t best_fit(const c3d_pool *pl, size_t n)
{
    size_t best = pl->nkept;
    for (size_t i = 0; i < pl->nkept; i++) {
        size_t c = pl->kept[i].cap;
        if (c >= n && c / 2 <= n && (best == pl->nkept || c < pl->kept[best].cap)) best = i;
    }
    return best;
}

static void destroy(c3d_pool *pl)
{
    for (size_t i = 0; i < pl->nkept; i++) free(pl->kept[i].head);
    c3d__free(&pl->al, pl->kept);
    c3d__lock_free(&pl->al, pl->lock);
    c3d_alloc al = pl->al;
    c3d__free(&al, pl);
}

/* The kept block best_fit chooses, taken off the list; NULL when none. */
static block_head *take_kept(c3d_pool *pl, size_t n)
{
    size_t i = best_fit(pl, n);
    if (i == pl->nkept) return NULL;
    block_head *h = pl->kept[i].head;
    pl->kept_bytes -= pl->kept[i].cap;
    pl->kept[i] = pl->kept[--pl->nkept];
    pl->reused++;
    return h;
}

static void *pool_malloc(void *ctx, size_t n)
{
    c3d_pool *pl = ctx;
    if (n > SIZE_MAX - HEAD - POOL_GRAIN) return NULL;
    bool large = n >= POOL_MIN;
    block_head *h = NULL;
    if (large) {
        c3d__lock(pl->lock);
        h = take_kept(pl, n);
        c3d__unlock(pl->lock);
    }
    if (!h) {
        /* (from the system outside the lock: it may take a while) */
        size_t cap = large ? ((n + HEAD + POOL_GRAIN - 1) & ~(POOL_GRAIN - 1)) - HEAD : n;
        h = large ? c3d__alloc_huge(HEAD + cap) : malloc(HEAD + n);
        if (!h) return NULL;
        h->cap = cap;
        h->pooled = large;
        if (large) {
            c3d__lock(pl->lock);
            pl->allocated++;
            c3d__unlock(pl->lock);
        }
    }
    atomic_fetch_add(&pl->refs, 1);
    return data_of(h);
}

/* Gives up one reference; the last one frees the pool. */
static void release(c3d_pool *pl)
{
    if (atomic_fetch_sub(&pl->refs, 1) == 1) destroy(pl);
}

/* Keeps h for a later open, making room under max_bytes by releasing the
 * oldest kept blocks; a block larger than max_bytes is released. */
static void keep(c3d_pool *pl, block_head *h)
{
    if (pl->closing || h->cap > pl->max_bytes) {
        free(h);
        return;
    }
    while (pl->nkept && pl->kept_bytes + h->cap > pl->max_bytes) {
        free(pl->kept[0].head);
        pl->kept_bytes -= pl->kept[0].cap;
        memmove(pl->kept, pl->kept + 1, --pl->nkept * sizeof *pl->kept);
    }
    if (pl->nkept == pl->cap_kept) {
        size_t cap = pl->cap_kept ? 2 * pl->cap_kept : 16, bytes;
        free_block *k =
            c3d__mul_size(cap, sizeof *k, &bytes) ? c3d__realloc(&pl->al, pl->kept, bytes) : NULL;
        if (!k) {
            free(h); /* nowhere to note it: back to the system */
            return;
        }
        pl->kept = k;
        pl->cap_kept = cap;
    }
    pl->kept[pl->nkept++] = (free_block){h, h->cap};
    pl->kept_bytes += h->cap;
}

static void pool_free(void *ctx, void *p)
{
    c3d_pool *pl = ctx;
    if (!p) return;
    block_head *h = head_of(p);
    if (h->pooled) {
        c3d__lock(pl->lock);
        keep(pl, h);
        c3d__unlock(pl->lock);
    } else {
        free(h);
    }
    release(pl);
}

static void *pool_realloc(void *ctx, void *p, size_t n)
{
    if (!p) return pool_malloc(ctx, n);
    block_head *h = head_of(p);
    if (h->cap >= n) return p;
    if (!h->pooled && n < POOL_MIN) {
        if (n > SIZE_MAX - HEAD) return NULL;
        block_head *g = realloc(h, HEAD + n);
        if (!g) return NULL;
        g->cap = n;
        return data_of(g);
    }
    void *q = pool_malloc(ctx, n);
    if (!q) return NULL;
    memcpy(q, p, h->cap);
    pool_free(ctx, p);
    return q;
}

c3d_pool *c3d_pool_new(size_t max_bytes)
{
    c3d_alloc al;
    c3d__alloc_init(&al, NULL);
    c3d_pool *pl = c3d__calloc(&al, 1, sizeof *pl);
    if (!pl) return NULL;
    pl->al = al;
    pl->lock = c3d__lock_new(&al);
    if (!pl->lock) {
        c3d__free(&al, pl);
        return NULL;
    }
    pl->max_bytes = max_bytes ? max_bytes : POOL_DEFAULT_KEEP;
    pl->allocator = (c3d_allocator){pool_malloc, pool_realloc, pool_free, pl};
    atomic_init(&pl->refs, 1);
    return pl;
}

const c3d_allocator *c3d_pool_allocator(c3d_pool *pool)
{
    return pool ? &pool->allocator : NULL;
}

void c3d_pool_info(c3d_pool *pool, c3d_pool_stats *out)
{
    if (!out) return;
    memset(out, 0, sizeof *out);
    if (!pool) return;
    c3d__lock(pool->lock);
    out->reused = pool->reused;
    out->allocated = pool->allocated;
    out->kept_blocks = pool->nkept;
    out->kept_bytes = pool->kept_bytes;
    c3d__unlock(pool->lock);
    out->outstanding = atomic_load(&pool->refs) - 1; /* (the pool's own reference) */
}

void c3d_pool_free(c3d_pool *pool)
{
    if (!pool) return;
    c3d__lock(pool->lock);
    for (size_t i = 0; i < pool->nkept; i++) free(pool->kept[i].head);
    pool->nkept = pool->kept_bytes = 0;
    pool->closing = true;
    c3d__unlock(pool->lock);
    release(pool);
}
