/* Derived arrays: residuals, camera masks and physical analog values are
 * computed from the stored values on their getter's first call, once per
 * handle, so that an open hands out only what the file stores. */
#include "c3d_internal.h"

#include <math.h>
#include <string.h>

/* Getters take a const handle; the handle itself is never a const object
 * (c3d_open and c3d_new allocate it), so its lazy part may be written. */
static c3d_file *lazy_part(const c3d_file *f)
{
    return (c3d_file *)(uintptr_t)f;
}

void c3d__derived_init(c3d_file *f)
{
    atomic_init(&f->derived, 0u);
    pthread_mutex_init(&f->derive_lock, NULL);
}

void c3d__derived_free(c3d_file *f)
{
    pthread_mutex_destroy(&f->derive_lock);
}

bool c3d__has_derived(const c3d_file *f, unsigned what)
{
    unsigned made = atomic_load_explicit(&lazy_part(f)->derived, memory_order_acquire);
    return (made & what) == what;
}

void c3d__set_derived(c3d_file *f, unsigned what, bool made)
{
    unsigned now = atomic_load_explicit(&f->derived, memory_order_relaxed);
    atomic_store_explicit(&f->derived, made ? now | what : now & ~what, memory_order_release);
}

/* Spec 4.3: the fourth word of a float file is the int16 the integer format
 * would hold, its value truncated and taken to 16 bits (65535.0 and -1.0
 * both give -1). */
int16_t c3d__fourth_word(const c3d_file *f, float word4, const uint8_t *stored)
{
    if (word4 >= -32768.0f && word4 < 65536.0f)
        return (int16_t)(uint16_t)((uint32_t)(int32_t)word4 & 0xFFFFu);
    /* an int16 word in a float's first half: an open with such words makes
     * the residual and camera arrays from the stored bytes (data.c) */
    if (!stored) return -1;
    const uint8_t *w = stored + 12;
    unsigned first = w[0], second = w[1];
    unsigned v = f->processor == C3D_PROC_MIPS ? (first << 8 | second) : (second << 8 | first);
    return (int16_t)(uint16_t)v;
}

/* Residual units times |POINT:SCALE| of the open (the scale the fourth
 * words were made with), rounded as the decoder rounds them. */
static void residual_table(const c3d_file *f, float lut[256])
{
    double s = f->word4_scale > 0 ? f->word4_scale : 1.0;
    for (int k = 0; k < 256; k++) lut[k] = (float)(k * s);
}

static bool finite_xyz(const float *v)
{
    return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
}

/* Points whose stored coordinates are NaN or infinite count as invalid, as
 * those with a negative fourth word do. */
static void point_entry(const c3d_file *f, const float *lut, size_t k, float *res, uint8_t *cam)
{
    int16_t w = c3d__fourth_word(f, f->word4[k], NULL);
    bool invalid = w < 0 || !finite_xyz(f->points + 3 * k);
    *res = invalid ? -1.0f : lut[w & 0xFF];
    *cam = (uint8_t)(invalid ? 0 : (w >> 8) & 0x7F);
}

static size_t point_entries(const c3d_file *f)
{
    return (size_t)f->info.frames * f->info.points;
}

static c3d_status make_point_arrays(c3d_file *f)
{
    size_t n = point_entries(f);
    if (!f->points || !f->word4 || n == 0) return C3D_OK;
    float *res = c3d__malloc(&f->al, n * sizeof *res);
    uint8_t *cam = c3d__malloc(&f->al, n);
    if (!res || !cam) {
        c3d__free(&f->al, res);
        c3d__free(&f->al, cam);
        return C3D_ERR_NOMEM;
    }
    float lut[256];
    residual_table(f, lut);
    for (size_t k = 0; k < n; k++) point_entry(f, lut, k, &res[k], &cam[k]);
    f->residuals = res;
    f->cameras = cam;
    return C3D_OK;
}

/* Static, like every cloned loop: clang resolves a target_clones function
 * only in its own file (a call from model.c to a cloned extern function
 * did not link in the clang fuzz build). */
C3D_WIDE_VECTORS
static void physical_rows(const c3d_file *f, double *out)
{
    size_t a = f->info.analog_channels;
    double g = f->info.gen_scale;
    const double *restrict off = f->analog_offset, *restrict sc = f->analog_scale;
    for (uint64_t s = 0; s < f->analog_samples; s++) {
        const float *restrict raw = f->analog_raw + s * a;
        double *restrict row = out + s * a;
        for (size_t c = 0; c < a; c++) row[c] = ((double)raw[c] - off[c]) * sc[c] * g;
    }
}

void c3d__compute_physical(const c3d_file *f, double *out)
{
    physical_rows(f, out);
}

static c3d_status make_physical(c3d_file *f)
{
    size_t n;
    if (!f->analog_raw || !c3d__mul_size((size_t)f->analog_samples, f->info.analog_channels, &n) ||
        n == 0)
        return C3D_OK;
    double *phys = c3d__malloc(&f->al, n * sizeof *phys);
    if (!phys) return C3D_ERR_NOMEM;
    c3d__compute_physical(f, phys);
    f->analog_phys = phys;
    return C3D_OK;
}

c3d_status c3d__derive(const c3d_file *cf, unsigned what)
{
    if (c3d__has_derived(cf, what)) return C3D_OK;
    c3d_file *f = lazy_part(cf);
    c3d_status st = C3D_OK;
    pthread_mutex_lock(&f->derive_lock);
    unsigned made = atomic_load_explicit(&f->derived, memory_order_relaxed);
    if ((what & C3D__POINT_DERIVED) && !(made & C3D__POINT_DERIVED)) {
        st = make_point_arrays(f);
        if (st == C3D_OK) made |= C3D__POINT_DERIVED;
    }
    if (st == C3D_OK && (what & C3D_DERIVED_ANALOG_PHYSICAL) &&
        !(made & C3D_DERIVED_ANALOG_PHYSICAL)) {
        st = make_physical(f);
        if (st == C3D_OK) made |= C3D_DERIVED_ANALOG_PHYSICAL;
    }
    atomic_store_explicit(&f->derived, made, memory_order_release);
    pthread_mutex_unlock(&f->derive_lock);
    return st;
}

c3d_status c3d_prepare(const c3d_file *f, unsigned what, c3d_error *err)
{
    if (!f || (what & ~(unsigned)C3D_DERIVED_ALL))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL handle or unknown c3d_derived bits", 0,
                         NULL);
    c3d_status st = c3d__derive(f, what);
    if (st != C3D_OK) return c3d__fail(err, st, "cannot allocate a derived data array", 0, NULL);
    return C3D_OK;
}

/* ---- getters ------------------------------------------------------------------ */

const float *c3d_residuals(const c3d_file *f)
{
    if (!f || c3d__derive(f, C3D_DERIVED_RESIDUALS) != C3D_OK) return NULL;
    return f->residuals;
}

const uint8_t *c3d_cameras(const c3d_file *f)
{
    if (!f || c3d__derive(f, C3D_DERIVED_CAMERAS) != C3D_OK) return NULL;
    return f->cameras;
}

const double *c3d_analog_physical(const c3d_file *f)
{
    if (!f || c3d__derive(f, C3D_DERIVED_ANALOG_PHYSICAL) != C3D_OK) return NULL;
    return f->analog_phys;
}
