/*
 * Number formats: c3d_decode_* / c3d_encode_* for Intel, DEC and MIPS,
 * checked on known bit patterns and against the independent encoder in
 * tests/support/c3dgen.c.
 */
#include "c3d.h"
#include "c3dgen.h"
#include "test.h"

#include <float.h>
#include <stdint.h>

static const c3d_processor procs[3] = {C3D_PROC_INTEL, C3D_PROC_DEC, C3D_PROC_MIPS};

static float from_bits(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static uint32_t to_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

/* Deterministic PRNG, state owned by the caller. */
static uint32_t xorshift32(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return *s = x;
}

static void test_i16_decode(test_ctx *t)
{
    const uint8_t b1[2] = {0x34, 0x12};
    CHECK_EQ_INT(c3d_decode_i16(b1, C3D_PROC_INTEL), 0x1234);
    CHECK_EQ_INT(c3d_decode_i16(b1, C3D_PROC_DEC), 0x1234);
    CHECK_EQ_INT(c3d_decode_i16(b1, C3D_PROC_MIPS), 0x3412);
    const uint8_t m1[2] = {0xFF, 0xFF};
    for (int i = 0; i < 3; i++) {
        CHECK_EQ_INT(c3d_decode_i16(m1, procs[i]), -1);
        CHECK_EQ_UINT(c3d_decode_u16(m1, procs[i]), 65535);
    }
    const uint8_t neg[2] = {0x00, 0x80}; /* LE 0x8000 */
    CHECK_EQ_INT(c3d_decode_i16(neg, C3D_PROC_INTEL), -32768);
    CHECK_EQ_UINT(c3d_decode_u16(neg, C3D_PROC_INTEL), 32768);
    CHECK_EQ_INT(c3d_decode_i16(neg, C3D_PROC_MIPS), 128);
    const uint8_t be[2] = {0x80, 0x01}; /* BE 0x8001 */
    CHECK_EQ_INT(c3d_decode_i16(be, C3D_PROC_MIPS), -32767);
    CHECK_EQ_UINT(c3d_decode_u16(be, C3D_PROC_MIPS), 0x8001);
    CHECK_EQ_UINT(c3d_decode_u16(be, C3D_PROC_DEC), 0x0180);
    const uint8_t z[2] = {0, 0};
    CHECK_EQ_INT(c3d_decode_i16(z, C3D_PROC_MIPS), 0);
}

static void test_i16_encode(test_ctx *t)
{
    const int16_t values[] = {0, 1, -1, 32767, -32768, 0x1234, -1234};
    for (int i = 0; i < 3; i++) {
        for (size_t k = 0; k < sizeof values / sizeof values[0]; k++) {
            uint8_t mine[2], lib[2];
            c3dgen_put_u16(mine, values[k], (int)procs[i]);
            c3d_encode_i16(lib, values[k], procs[i]);
            CHECK_EQ_MEM(lib, mine, 2);
            CHECK_EQ_INT(c3d_decode_i16(lib, procs[i]), values[k]);
        }
        uint8_t b[2];
        c3d_encode_u16(b, 65535, procs[i]);
        CHECK(b[0] == 0xFF && b[1] == 0xFF);
        c3d_encode_u16(b, 40000, procs[i]);
        CHECK_EQ_UINT(c3d_decode_u16(b, procs[i]), 40000);
        CHECK_EQ_INT(c3d_decode_i16(b, procs[i]), 40000 - 65536);
    }
    uint8_t b[2];
    c3d_encode_u16(b, 0xABCD, C3D_PROC_MIPS);
    CHECK(b[0] == 0xAB && b[1] == 0xCD);
    c3d_encode_u16(b, 0xABCD, C3D_PROC_DEC);
    CHECK(b[0] == 0xCD && b[1] == 0xAB);
}

static void test_f32_known_patterns(test_ctx *t)
{
    /* Spec section 3: 50.0 */
    const uint8_t intel50[4] = {0x00, 0x00, 0x48, 0x42};
    const uint8_t mips50[4] = {0x42, 0x48, 0x00, 0x00};
    const uint8_t dec50[4] = {0x48, 0x43, 0x00, 0x00};
    CHECK_EQ_DBL(c3d_decode_f32(intel50, C3D_PROC_INTEL), 50.0);
    CHECK_EQ_DBL(c3d_decode_f32(mips50, C3D_PROC_MIPS), 50.0);
    CHECK_EQ_DBL(c3d_decode_f32(dec50, C3D_PROC_DEC), 50.0);
    uint8_t b[4];
    CHECK_EQ_INT(c3d_encode_f32(b, 50.0f, C3D_PROC_INTEL), C3D_OK);
    CHECK_EQ_MEM(b, intel50, 4);
    CHECK_EQ_INT(c3d_encode_f32(b, 50.0f, C3D_PROC_MIPS), C3D_OK);
    CHECK_EQ_MEM(b, mips50, 4);
    CHECK_EQ_INT(c3d_encode_f32(b, 50.0f, C3D_PROC_DEC), C3D_OK);
    CHECK_EQ_MEM(b, dec50, 4);

    /* +-1: IEEE 3F800000 / BF800000; DEC 1.0 = IEEE(4.0)=40800000 swapped */
    const uint8_t intel1[4] = {0x00, 0x00, 0x80, 0x3F};
    const uint8_t mipsm1[4] = {0xBF, 0x80, 0x00, 0x00};
    const uint8_t dec1[4] = {0x80, 0x40, 0x00, 0x00};
    const uint8_t decm1[4] = {0x80, 0xC0, 0x00, 0x00};
    CHECK_EQ_DBL(c3d_decode_f32(intel1, C3D_PROC_INTEL), 1.0);
    CHECK_EQ_DBL(c3d_decode_f32(mipsm1, C3D_PROC_MIPS), -1.0);
    CHECK_EQ_DBL(c3d_decode_f32(dec1, C3D_PROC_DEC), 1.0);
    CHECK_EQ_DBL(c3d_decode_f32(decm1, C3D_PROC_DEC), -1.0);
    CHECK_EQ_INT(c3d_encode_f32(b, -1.0f, C3D_PROC_DEC), C3D_OK);
    CHECK_EQ_MEM(b, decm1, 4);

    /* DEC -0.1: the POINT:SCALE of float files.  IEEE(-0.4) = BECCCCCD */
    const uint8_t decm01[4] = {0xCC, 0xBE, 0xCD, 0xCC};
    CHECK_EQ_DBL(c3d_decode_f32(decm01, C3D_PROC_DEC), -0.1f);
    CHECK_EQ_INT(c3d_encode_f32(b, -0.1f, C3D_PROC_DEC), C3D_OK);
    CHECK_EQ_MEM(b, decm01, 4);

    /* Zero */
    const uint8_t zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < 3; i++) {
        float z = c3d_decode_f32(zero, procs[i]);
        CHECK_EQ_DBL(z, 0.0);
        CHECK(!signbit(z));
        memset(b, 0xAA, 4);
        CHECK_EQ_INT(c3d_encode_f32(b, 0.0f, procs[i]), C3D_OK);
        CHECK_EQ_MEM(b, zero, 4);
    }
    /* DEC exponent field 0 is zero whatever the mantissa bits say */
    const uint8_t dec_dirty0[4] = {0x12, 0x00, 0x34, 0x56};
    CHECK_EQ_DBL(c3d_decode_f32(dec_dirty0, C3D_PROC_DEC), 0.0);
    /* DEC has one zero: -0.0 encodes as all zero bytes */
    CHECK_EQ_INT(c3d_encode_f32(b, -0.0f, C3D_PROC_DEC), C3D_OK);
    CHECK_EQ_MEM(b, zero, 4);
}

static void test_f32_extremes(test_ctx *t)
{
    uint8_t b[4];
    /* tiny and huge in IEEE formats: exact round trip */
    const float ieee_values[] = {FLT_MIN, FLT_MAX,      -FLT_MAX,  1e-30f,
                                 1e30f,   FLT_TRUE_MIN, -123.456f, 65535.0f};
    for (size_t k = 0; k < sizeof ieee_values / sizeof ieee_values[0]; k++) {
        const c3d_processor ieee[2] = {C3D_PROC_INTEL, C3D_PROC_MIPS};
        for (int i = 0; i < 2; i++) {
            CHECK_EQ_INT(c3d_encode_f32(b, ieee_values[k], ieee[i]), C3D_OK);
            CHECK_EQ_UINT(to_bits(c3d_decode_f32(b, ieee[i])), to_bits(ieee_values[k]));
        }
    }
    /* IEEE can hold infinity; the header allows refusing it (NaN and
     * infinity are listed as "no representation"), but a success must
     * write the right bits. */
    const uint8_t inf_le[4] = {0x00, 0x00, 0x80, 0x7F};
    memset(b, 0xAA, 4);
    c3d_status st = c3d_encode_f32(b, INFINITY, C3D_PROC_INTEL);
    CHECK(st == C3D_OK || st == C3D_ERR_RANGE);
    if (st == C3D_OK)
        CHECK_EQ_MEM(b, inf_le, 4);
    else
        CHECK(b[0] == 0xAA && b[3] == 0xAA);
    CHECK(isinf(c3d_decode_f32(inf_le, C3D_PROC_INTEL)));

    /* DEC: tiny and large values inside its range round trip exactly; the
     * range ends just below 2^127 (exponent field 255 is a number in DEC) */
    const float dec_ok[] = {1e-30f, 3e-38f,   3e37f,        -3e37f, FLT_MAX / 4.0f * 0.99f,
                            1e38f,  -1.7e38f, 1.7014117e38f};
    for (size_t k = 0; k < sizeof dec_ok / sizeof dec_ok[0]; k++) {
        CHECK_EQ_INT(c3d_encode_f32(b, dec_ok[k], C3D_PROC_DEC), C3D_OK);
        CHECK_EQ_UINT(to_bits(c3d_decode_f32(b, C3D_PROC_DEC)), to_bits(dec_ok[k]));
    }
    /* DEC: no NaN, no infinity, nothing >= 2^127 */
    const float dec_bad[] = {NAN,      INFINITY,      -INFINITY,      FLT_MAX,
                             -FLT_MAX, 1.7014118e38f, -1.7014118e38f, 3e38f};
    for (size_t k = 0; k < sizeof dec_bad / sizeof dec_bad[0]; k++) {
        memset(b, 0xAA, 4);
        CHECK_EQ_INT(c3d_encode_f32(b, dec_bad[k], C3D_PROC_DEC), C3D_ERR_RANGE);
        CHECK_MSG(b[0] == 0xAA && b[1] == 0xAA && b[2] == 0xAA && b[3] == 0xAA,
                  "encode of %g wrote bytes on C3D_ERR_RANGE", (double)dec_bad[k]);
    }
}

static void test_f32_random_round_trip(test_ctx *t)
{
    uint32_t state = 0x12345678u;
    int dec_checked = 0;
    for (int n = 0; n < 200000; n++) {
        uint32_t bits = xorshift32(&state);
        unsigned exp = (bits >> 23) & 0xFFu;
        if (exp == 0xFFu) continue; /* NaN / Inf */
        float v = from_bits(bits);
        uint8_t lib[4], mine[4];
        for (int i = 0; i < 3; i++) {
            c3d_processor p = procs[i];
            if (p == C3D_PROC_DEC && (exp == 0 || exp > 253))
                continue; /* outside DEC's range (or denormal) */
            if (c3d_encode_f32(lib, v, p) != C3D_OK) {
                CHECK_MSG(0, "encode %a proc %d failed", (double)v, (int)p);
                return;
            }
            c3dgen_put_f32(mine, v, (int)p);
            if (memcmp(lib, mine, 4) != 0) {
                CHECK_MSG(0,
                          "encode %a proc %d: bytes %02x%02x%02x%02x, expected "
                          "%02x%02x%02x%02x",
                          (double)v, (int)p, lib[0], lib[1], lib[2], lib[3], mine[0], mine[1],
                          mine[2], mine[3]);
                return;
            }
            float back = c3d_decode_f32(lib, p);
            if (to_bits(back) != bits) {
                CHECK_MSG(0, "round trip %a proc %d gave %a", (double)v, (int)p, (double)back);
                return;
            }
            dec_checked += p == C3D_PROC_DEC;
        }
    }
    CHECK(dec_checked > 150000);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_i16_decode);
    TEST_RUN(&t, test_i16_encode);
    TEST_RUN(&t, test_f32_known_patterns);
    TEST_RUN(&t, test_f32_extremes);
    TEST_RUN(&t, test_f32_random_round_trip);
    return test_finish(&t);
}
