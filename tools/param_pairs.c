/*
 * Pairing two files' parameters for c3dtool diff.  Both lists go into one
 * array sorted by name, then file, then position: the parameters of one
 * name are then side by side, a's in order before b's, and pair k-th with
 * k-th.  A merge sort (counted, no global state) keeps this n log n in the
 * parameter counts (a parameter section holds about 10 000); a pass over
 * the other file per parameter took seconds.
 */
#include "param_pairs.h"

#include <stdlib.h>
#include <string.h>

typedef struct entry {
    const char *group, *name;
    size_t index;
    int side; /* 0: a, 1: b */
} entry;

static int casecmp(const char *x, const char *y)
{
    for (;; x++, y++) {
        int cx = (unsigned char)*x, cy = (unsigned char)*y;
        if (cx >= 'a' && cx <= 'z') cx -= 32;
        if (cy >= 'a' && cy <= 'z') cy -= 32;
        if (cx != cy || cx == 0) return cx - cy;
    }
}

static int same_name(const entry *x, const entry *y)
{
    return casecmp(x->group, y->group) == 0 && casecmp(x->name, y->name) == 0;
}

static int before(const entry *x, const entry *y, uint64_t *count)
{
    int c = casecmp(x->group, y->group);
    (*count)++;
    if (c == 0) c = casecmp(x->name, y->name);
    if (c != 0) return c < 0;
    if (x->side != y->side) return x->side < y->side;
    return x->index < y->index;
}

/* Bottom-up merge sort of e[0..n) through tmp (n entries). */
static void sort_entries(entry *e, entry *tmp, size_t n, uint64_t *count)
{
    size_t width;
    for (width = 1; width < n; width *= 2) {
        size_t lo;
        for (lo = 0; lo < n; lo += 2 * width) {
            size_t mid = lo + width < n ? lo + width : n;
            size_t hi = lo + 2 * width < n ? lo + 2 * width : n;
            size_t i = lo, j = mid, k = lo;
            while (i < mid && j < hi) tmp[k++] = before(&e[j], &e[i], count) ? e[j++] : e[i++];
            while (i < mid) tmp[k++] = e[i++];
            while (j < hi) tmp[k++] = e[j++];
        }
        memcpy(e, tmp, n * sizeof *e);
    }
}

static void add_side(entry *e, const c3d_file *f, int side, long *partner)
{
    size_t i, n = c3d_param_count(f);
    for (i = 0; i < n; i++) {
        const c3d_param *p = c3d_param_at(f, i);
        e[i].group = c3d_param_group_name(p);
        e[i].name = c3d_param_name(p);
        e[i].index = i;
        e[i].side = side;
        partner[i] = -1;
    }
}

int cli_pair_params(const c3d_file *a, const c3d_file *b, long *a_to_b, long *b_to_a,
                    uint64_t *comparisons)
{
    size_t na = c3d_param_count(a), nb = c3d_param_count(b), n = na + nb, i = 0;
    uint64_t count = 0;
    entry *e = malloc((n + 1u) * sizeof *e), *tmp = malloc((n + 1u) * sizeof *tmp);
    if (e == NULL || tmp == NULL) {
        free(e);
        free(tmp);
        return -1;
    }
    add_side(e, a, 0, a_to_b);
    add_side(e + na, b, 1, b_to_a);
    sort_entries(e, tmp, n, &count);
    while (i < n) {
        size_t end = i + 1, first_b, k;
        while (end < n && same_name(&e[i], &e[end])) end++;
        count += end - i;
        for (first_b = i; first_b < end && e[first_b].side == 0; first_b++)
            ;
        for (k = 0; i + k < first_b && first_b + k < end; k++) {
            a_to_b[e[i + k].index] = (long)e[first_b + k].index;
            b_to_a[e[first_b + k].index] = (long)e[i + k].index;
        }
        i = end;
    }
    free(e);
    free(tmp);
    if (comparisons != NULL) *comparisons += count;
    return 0;
}
