/* Number formats: Intel (little-endian IEEE), DEC (little-endian integers,
 * VAX F-floating) and SGI/MIPS (big-endian IEEE).  No pointer casts of file
 * bytes: everything goes through explicit byte assembly and memcpy. */
#include "c3d_internal.h"
#include "numfmt.h"

#include <math.h>
#include <string.h>

#define le16          c3d__le16
#define be16          c3d__be16
#define le32          c3d__le32
#define be32          c3d__be32
#define bits_to_float c3d__bits_to_float
#define float_to_bits c3d__float_to_bits
#define dec_to_float  c3d__dec_to_float

int16_t c3d_decode_i16(const uint8_t *p, c3d_processor proc)
{
    return (int16_t)c3d_decode_u16(p, proc);
}

uint16_t c3d_decode_u16(const uint8_t *p, c3d_processor proc)
{
    return proc == C3D_PROC_MIPS ? be16(p) : le16(p);
}

float c3d_decode_f32(const uint8_t *p, c3d_processor proc)
{
    switch (proc) {
    case C3D_PROC_DEC: return dec_to_float(p);
    case C3D_PROC_MIPS: return bits_to_float(be32(p));
    default: return bits_to_float(le32(p));
    }
}

void c3d_encode_u16(uint8_t *p, uint16_t v, c3d_processor proc)
{
    if (proc == C3D_PROC_MIPS) {
        p[0] = (uint8_t)(v >> 8);
        p[1] = (uint8_t)v;
    } else {
        p[0] = (uint8_t)v;
        p[1] = (uint8_t)(v >> 8);
    }
}

void c3d_encode_i16(uint8_t *p, int16_t v, c3d_processor proc)
{
    c3d_encode_u16(p, (uint16_t)v, proc);
}

static c3d_status float_to_dec(uint8_t *p, float v)
{
    if (!isfinite(v)) return C3D_ERR_RANGE;
    if (v == 0.0f) {
        memset(p, 0, 4);
        return C3D_OK;
    }
    /* The stored bits are those of 4v read as IEEE: the exponent field grows
     * by 2 (up to 255, which DEC allows); an IEEE denormal is exact as 4v
     * while that is a normal float. */
    uint32_t u = float_to_bits(v);
    uint32_t exp = (u >> 23) & 0xFFu;
    if (exp >= 254) return C3D_ERR_RANGE; /* 4v beyond the DEC range */
    if (exp >= 1) {
        u += 2u << 23;
    } else {
        u = float_to_bits(v * 4.0f);
        if (((u >> 23) & 0xFFu) == 0) return C3D_ERR_RANGE; /* below 2^-128 */
    }
    p[0] = (uint8_t)(u >> 16);
    p[1] = (uint8_t)(u >> 24);
    p[2] = (uint8_t)u;
    p[3] = (uint8_t)(u >> 8);
    return C3D_OK;
}

c3d_status c3d_encode_f32(uint8_t *p, float v, c3d_processor proc)
{
    if (proc == C3D_PROC_DEC) return float_to_dec(p, v);
    if (isnan(v) || isinf(v)) {
        /* IEEE can hold them, but C3D data must be finite. */
        return C3D_ERR_RANGE;
    }
    uint32_t u = float_to_bits(v);
    if (proc == C3D_PROC_MIPS) {
        p[0] = (uint8_t)(u >> 24);
        p[1] = (uint8_t)(u >> 16);
        p[2] = (uint8_t)(u >> 8);
        p[3] = (uint8_t)u;
    } else {
        p[0] = (uint8_t)u;
        p[1] = (uint8_t)(u >> 8);
        p[2] = (uint8_t)(u >> 16);
        p[3] = (uint8_t)(u >> 24);
    }
    return C3D_OK;
}

/* ---- bulk conversions: branch-free loops the compiler vectorises ----------- */

static inline bool host_little_endian(void)
{
    const uint16_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1;
}

static inline uint32_t load32(const uint8_t *p)
{
    uint32_t u;
    memcpy(&u, p, sizeof u);
    return u;
}

static inline uint32_t swap32(uint32_t u)
{
    return (u >> 24) | ((u >> 8) & 0xFF00u) | ((u << 8) & 0xFF0000u) | (u << 24);
}

static inline uint16_t load16(const uint8_t *p)
{
    uint16_t u;
    memcpy(&u, p, sizeof u);
    return u;
}

static inline uint16_t swap16(uint16_t u)
{
    return (uint16_t)((u >> 8) | (u << 8));
}

/* The 32 bits at p in the order the file says: little-endian (Intel, DEC)
 * or big-endian (MIPS). */
static inline uint32_t file32(const uint8_t *p, bool big)
{
    uint32_t u = load32(p);
    return big == host_little_endian() ? swap32(u) : u;
}

/* DEC words in IEEE layout: the little-endian 32 bits with the halves swapped. */
static inline uint32_t dec32(const uint8_t *p)
{
    uint32_t u = file32(p, false);
    return (u >> 16) | (u << 16);
}

C3D_WIDE_VECTORS
static uint32_t dec_array(float *restrict dst, const uint8_t *restrict src, size_t n)
{
    uint32_t special = 0;
    for (size_t i = 0; i < n; i++) {
        uint32_t u = dec32(src + 4 * i);
        uint32_t exp = (u >> 23) & 0xFFu;
        float normal = bits_to_float(u - (2u << 23)); /* exact divide by 4 */
        float tiny = bits_to_float(u) * 0.25f;        /* an IEEE denormal  */
        float v = exp > 2 ? normal : tiny;
        dst[i] = exp == 0 ? 0.0f : v; /* no DEC denormals  */
        special |= (uint32_t)((exp == 0) & (u != 0)) | (uint32_t)(exp - 1u < 2u);
    }
    return special;
}

void c3d__decode_f32_array(float *dst, const uint8_t *src, size_t n, c3d_processor proc)
{
    (void)c3d__decode_f32_check(dst, src, n, proc);
}

C3D_WIDE_VECTORS
static void swap_f32_array(float *restrict dst, const uint8_t *restrict src, size_t n)
{
    for (size_t i = 0; i < n; i++) dst[i] = bits_to_float(swap32(load32(src + 4 * i)));
}

C3D_WIDE_VECTORS
static void swap_i16_array(int16_t *restrict dst, const uint8_t *restrict src, size_t n)
{
    for (size_t i = 0; i < n; i++) dst[i] = (int16_t)swap16(load16(src + 2 * i));
}

bool c3d__decode_f32_check(float *restrict dst, const uint8_t *restrict src, size_t n,
                           c3d_processor proc)
{
    if (proc == C3D_PROC_DEC) return dec_array(dst, src, n) != 0;
    bool big = proc == C3D_PROC_MIPS;
    if (big != host_little_endian()) {
        if (n) memcpy(dst, src, n * 4);
        return false;
    }
    swap_f32_array(dst, src, n);
    return false;
}

void c3d__decode_i16_array(int16_t *restrict dst, const uint8_t *restrict src, size_t n,
                           c3d_processor proc)
{
    bool big = proc == C3D_PROC_MIPS;
    if (big != host_little_endian()) {
        if (n) memcpy(dst, src, n * 2);
        return;
    }
    swap_i16_array(dst, src, n);
}

void c3d__encode_bits32_array(uint8_t *restrict dst, const void *restrict src, size_t n,
                              bool big_endian)
{
    if (big_endian != host_little_endian()) {
        if (n) memcpy(dst, src, n * 4);
        return;
    }
    const uint8_t *s = src;
    for (size_t i = 0; i < n; i++) {
        uint32_t u = swap32(load32(s + 4 * i));
        memcpy(dst + 4 * i, &u, sizeof u);
    }
}
