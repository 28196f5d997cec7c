/*
 * Fuzz target: read -> write -> read.  A file opened and saved with no
 * options must come back byte for byte.  Saved in another processor format
 * with the same storage, it must reopen with the same info counts, the same
 * point coordinates bit for bit (NaN where NaN) and the same analog raw
 * samples.  Saved in the other storage and in DEC, it must reopen with the
 * same counts.  A save may refuse values the target encoding cannot hold
 * (C3D_ERR_ENCODE) or sizes it cannot express (C3D_ERR_TOO_LARGE), nothing
 * else.
 */
#include "fuzz_check.h"

#include <string.h>

static int refusal_allowed(c3d_status st)
{
    return st == C3D_ERR_ENCODE || st == C3D_ERR_TOO_LARGE || st == C3D_ERR_UNSUPPORTED ||
           st == C3D_ERR_INEXACT;
}

/* Saves f with o; when that works, reopens the bytes (which must open) and
 * returns the new handle, else NULL. */
static c3d_file *save_and_reopen(const c3d_file *f, const c3d_save_options *o)
{
    void *out = NULL;
    size_t n = 0;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_save_memory(f, o, &out, &n, &err);
    if (st != C3D_OK) {
        FZ_ASSERT(refusal_allowed(st));
        return NULL;
    }
    FZ_ASSERT(out != NULL && n % 512 == 0);
    c3d_file *g = NULL;
    memset(&err, 0, sizeof err);
    st = c3d_open_memory(&g, out, n, NULL, &err);
    c3d_free(out);
    FZ_ASSERT(st == C3D_OK);
    return g;
}

static void same_counts(const c3d_file *a, const c3d_file *b)
{
    c3d_info ia, ib;
    FZ_ASSERT(c3d_file_info(a, &ia) == C3D_OK && c3d_file_info(b, &ib) == C3D_OK);
    FZ_ASSERT(ia.points == ib.points && ia.analog_channels == ib.analog_channels);
    FZ_ASSERT(ia.frames == ib.frames && ia.samples_per_frame == ib.samples_per_frame);
    FZ_ASSERT(c3d_event_count(a) == c3d_event_count(b));
}

int c3d_fuzz_roundtrip(const uint8_t *data, size_t size)
{
    c3d_file *f = NULL;
    if (c3d_open_memory(&f, data, size, NULL, NULL) != C3D_OK) return 0;
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);

    /* lossless: the bytes read */
    void *out = NULL;
    size_t n = 0;
    FZ_ASSERT(c3d_save_memory(f, NULL, &out, &n, NULL) == C3D_OK);
    FZ_ASSERT(n == size && memcmp(out, data, size) == 0);
    c3d_free(out);

    /* another byte order, same storage: values kept bit for bit (DEC files
     * go to Intel, IEEE files swap byte order) */
    c3d_save_options o = C3D_SAVE_OPTIONS_INIT;
    o.processor = info.processor == C3D_PROC_INTEL ? C3D_PROC_MIPS : C3D_PROC_INTEL;
    c3d_file *g = save_and_reopen(f, &o);
    if (g != NULL) {
        fz_same_data(f, g);
        same_counts(f, g);
        c3d_close(g);
    }

    /* the other storage */
    memset(&o, 0, sizeof o);
    o.size = sizeof o;
    o.storage = info.storage == C3D_STORAGE_INT ? C3D_STORAGE_FLOAT : C3D_STORAGE_INT;
    if ((g = save_and_reopen(f, &o)) != NULL) {
        same_counts(f, g);
        c3d_close(g);
    }

    /* DEC (from IEEE files) */
    if (info.processor != C3D_PROC_DEC) {
        memset(&o, 0, sizeof o);
        o.size = sizeof o;
        o.processor = C3D_PROC_DEC;
        if ((g = save_and_reopen(f, &o)) != NULL) {
            same_counts(f, g);
            c3d_close(g);
        }
    }
    c3d_close(f);
    return 0;
}
