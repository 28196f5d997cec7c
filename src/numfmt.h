/* Inline number-format helpers shared by numfmt.c and the frame decoder
 * (decode.c).  No pointer casts of file bytes: loads go through explicit
 * byte assembly or memcpy, which compilers turn into plain (vector) loads. */
#ifndef C3D_NUMFMT_H
#define C3D_NUMFMT_H

#include <stdint.h>
#include <string.h>

static inline uint16_t c3d__le16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}
static inline uint16_t c3d__be16(const uint8_t *p)
{
    return (uint16_t)((p[0] << 8) | p[1]);
}

static inline uint32_t c3d__le32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint32_t c3d__be32(const uint8_t *p)
{
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

static inline float c3d__bits_to_float(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}
static inline uint32_t c3d__float_to_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* VAX F-float: the first little-endian word holds sign, exponent and the top
 * mantissa bits, the second the low mantissa bits; with the words swapped the
 * bits read as IEEE give 4x the value (bias 128 and 0.1f vs 1.f). */
static inline float c3d__dec_bits_to_float(uint32_t u)
{
    uint32_t exp = (u >> 23) & 0xFFu;
    if (exp == 0) return 0.0f;                              /* DEC has no denormals */
    if (exp > 2) return c3d__bits_to_float(u - (2u << 23)); /* exact divide by 4 */
    return c3d__bits_to_float(u) * 0.25f;                   /* an IEEE denormal */
}

/* The DEC word pair at p as IEEE-layout bits (the two 16-bit words swapped). */
static inline uint32_t c3d__dec_word_bits(const uint8_t *p)
{
    return (uint32_t)p[2] | ((uint32_t)p[3] << 8) | ((uint32_t)p[0] << 16) | ((uint32_t)p[1] << 24);
}

static inline float c3d__dec_to_float(const uint8_t *p)
{
    return c3d__dec_bits_to_float(c3d__dec_word_bits(p));
}

#endif
