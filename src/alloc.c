/* Allocation through the caller's allocator, and a growable array. */
#if defined(__linux__) && !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE /* madvise flags beyond POSIX */
#endif
#include "c3d_internal.h"

#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

/* The data arrays of a large file are hundreds of megabytes that are
 * written once, right away.  Backed by 4 KiB pages every page costs a fault;
 * asking for transparent huge pages (where the system offers them on
 * request) makes that 512 times fewer.  Only the library's own default
 * allocator does this; a caller's allocator is left alone. */
#define HUGE_MIN  (4u << 20)
#define HUGE_PAGE ((size_t)2 << 20)

static void *advise_huge(void *p, size_t n)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (p && n >= HUGE_PAGE) {
        uintptr_t a = ((uintptr_t)p + 4095u) & ~(uintptr_t)4095u;
        uintptr_t b = ((uintptr_t)p + n) & ~(uintptr_t)4095u;
        if (b > a) (void)madvise((void *)a, b - a, MADV_HUGEPAGE);
    }
#else
    (void)n;
#endif
    return p;
}

/* Large blocks start on a huge-page boundary and fill their last huge
 * page: a block that straddles boundaries keeps 4 KiB pages at both ends. */
void *c3d__alloc_huge(size_t n)
{
    if (n > SIZE_MAX - HUGE_PAGE) return NULL;
    void *p = NULL;
    size_t whole = (n + HUGE_PAGE - 1) & ~(HUGE_PAGE - 1);
    if (posix_memalign(&p, HUGE_PAGE, whole ? whole : HUGE_PAGE) != 0) return NULL;
    return advise_huge(p, whole);
}

static void *std_malloc(void *ctx, size_t n)
{
    (void)ctx;
    return n < HUGE_MIN ? malloc(n) : c3d__alloc_huge(n);
}
static void *std_realloc(void *ctx, void *p, size_t n)
{
    if (!p) return std_malloc(ctx, n);
    (void)ctx;
    return n < HUGE_MIN ? realloc(p, n) : advise_huge(realloc(p, n), n);
}
static void std_free(void *ctx, void *p)
{
    (void)ctx;
    free(p);
}

void c3d__alloc_init(c3d_alloc *al, const c3d_allocator *user)
{
    if (user && user->malloc && user->realloc && user->free) {
        al->a = *user;
    } else {
        al->a.malloc = std_malloc;
        al->a.realloc = std_realloc;
        al->a.free = std_free;
        al->a.ctx = NULL;
    }
}

void *c3d__malloc(const c3d_alloc *al, size_t n)
{
    return al->a.malloc(al->a.ctx, n ? n : 1);
}

void *c3d__calloc(const c3d_alloc *al, size_t count, size_t size)
{
    size_t n;
    if (!c3d__mul_size(count, size, &n)) return NULL;
    void *p = c3d__malloc(al, n);
    if (p) memset(p, 0, n);
    return p;
}

void *c3d__realloc(const c3d_alloc *al, void *p, size_t n)
{
    return al->a.realloc(al->a.ctx, p, n ? n : 1);
}

void c3d__free(const c3d_alloc *al, void *p)
{
    if (p) al->a.free(al->a.ctx, p);
}

/* ---- blocks handed to the caller ------------------------------------------- */

/* A block the caller frees with c3d_free (c3d_save_memory, c3d_audit)
 * starts with a copy of the allocator that made it, so that freeing needs
 * no handle and the block outlives c3d_close.  The head is 64 bytes, which
 * keeps the caller's part as aligned as the allocator's own blocks. */
typedef union handout_head {
    c3d_allocator a;
    unsigned char pad[64];
} handout_head;

void *c3d__handout_realloc(const c3d_alloc *al, void *p, size_t n)
{
    if (n > SIZE_MAX - sizeof(handout_head)) return NULL;
    handout_head *h = p ? (handout_head *)p - 1 : NULL;
    handout_head *g = c3d__realloc(al, h, sizeof *h + n);
    if (!g) return NULL;
    g->a = al->a;
    return g + 1;
}

void c3d__handout_free(void *p)
{
    if (!p) return;
    handout_head *h = (handout_head *)p - 1;
    c3d_allocator a = h->a;
    a.free(a.ctx, h);
}

void c3d_free(void *p)
{
    c3d__handout_free(p);
}

char *c3d__strndup(const c3d_alloc *al, const char *s, size_t n)
{
    char *d = c3d__malloc(al, n + 1);
    if (!d) return NULL;
    if (n) memcpy(d, s, n);
    d[n] = '\0';
    return d;
}

void *c3d__vec_push(const c3d_alloc *al, c3d_vec *v, size_t item_size)
{
    if (v->count == v->cap) {
        size_t cap = v->cap ? v->cap * 2 : 16, bytes;
        if (!c3d__mul_size(cap, item_size, &bytes)) return NULL;
        void *items = c3d__realloc(al, v->items, bytes);
        if (!items) return NULL;
        v->items = items;
        v->cap = cap;
    }
    uint8_t *slot = (uint8_t *)v->items + v->count * item_size;
    memset(slot, 0, item_size);
    v->count++;
    return slot;
}

void c3d__vec_free(const c3d_alloc *al, c3d_vec *v)
{
    c3d__free(al, v->items);
    v->items = NULL;
    v->count = v->cap = 0;
}
