/*
 * Self-check of the test builder against the spec, without libc3d: the
 * bytes it writes are decoded here by hand (a second, tiny decoder) and
 * compared with known bit patterns and the example's formulas.
 */
#include "c3dgen.h"
#include "example.h"
#include "test.h"

#include <stdlib.h>

static unsigned rd16(const uint8_t *p, int proc)
{
    return proc == C3DGEN_MIPS ? (unsigned)(p[0] << 8 | p[1]) : (unsigned)(p[1] << 8 | p[0]);
}

static int rds16(const uint8_t *p, int proc)
{
    unsigned u = rd16(p, proc);
    return u >= 0x8000u ? (int)u - 65536 : (int)u;
}

static float rdf(const uint8_t *p, int proc)
{
    uint8_t b[4];
    if (proc == C3DGEN_MIPS) {
        b[0] = p[3];
        b[1] = p[2];
        b[2] = p[1];
        b[3] = p[0];
    } else if (proc == C3DGEN_DEC) {
        b[0] = p[2];
        b[1] = p[3];
        b[2] = p[0];
        b[3] = p[1];
    } else {
        memcpy(b, p, 4);
    }
    uint32_t u = (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
    float f;
    memcpy(&f, &u, 4);
    return proc == C3DGEN_DEC ? f / 4.0f : f;
}

static void test_float_patterns(test_ctx *t)
{
    uint8_t b[4];
    const uint8_t intel[4] = {0x00, 0x00, 0x48, 0x42};
    const uint8_t mips[4] = {0x42, 0x48, 0x00, 0x00};
    const uint8_t dec[4] = {0x48, 0x43, 0x00, 0x00};
    c3dgen_put_f32(b, 50.0, C3DGEN_INTEL);
    CHECK_EQ_MEM(b, intel, 4);
    c3dgen_put_f32(b, 50.0, C3DGEN_MIPS);
    CHECK_EQ_MEM(b, mips, 4);
    c3dgen_put_f32(b, 50.0, C3DGEN_DEC);
    CHECK_EQ_MEM(b, dec, 4);
    const uint8_t zero[4] = {0, 0, 0, 0};
    c3dgen_put_f32(b, 0.0, C3DGEN_DEC);
    CHECK_EQ_MEM(b, zero, 4);
    /* DEC -1.0: IEEE(-4.0) = C0 80 00 00 -> words swapped, LE: 80 C0 00 00 */
    const uint8_t decm1[4] = {0x80, 0xC0, 0x00, 0x00};
    c3dgen_put_f32(b, -1.0, C3DGEN_DEC);
    CHECK_EQ_MEM(b, decm1, 4);
    c3dgen_put_u16(b, -1, C3DGEN_MIPS);
    CHECK(b[0] == 0xFF && b[1] == 0xFF);
    c3dgen_put_u16(b, 0x1234, C3DGEN_MIPS);
    CHECK(b[0] == 0x12 && b[1] == 0x34);
    c3dgen_put_u16(b, 0x1234, C3DGEN_DEC);
    CHECK(b[0] == 0x34 && b[1] == 0x12);
    c3dgen_put_u16(b, 65535, C3DGEN_INTEL);
    CHECK(b[0] == 0xFF && b[1] == 0xFF);
}

/* Walk the parameter records the way the spec describes them. */
typedef struct walked {
    int records, groups;
    size_t end;      /* offset after the last record */
    long data_start; /* POINT:DATA_START */
    int saw_event_times;
} walked;

static walked walk(test_ctx *t, const uint8_t *f, size_t size, int proc)
{
    walked w = {0, 0, 0, -1, 0};
    size_t base = (size_t)(f[0] - 1) * 512;
    size_t pos = base + 4;
    while (pos + 4 < size) {
        int n = (int8_t)f[pos];
        int id = (int8_t)f[pos + 1];
        if (n < 0) n = -n;
        if (!CHECK(n > 0)) break;
        char name[128];
        memcpy(name, f + pos + 2, (size_t)n);
        name[n] = '\0';
        size_t off_pos = pos + 2 + (size_t)n;
        unsigned next = rd16(f + off_pos, proc);
        w.records++;
        if (id < 0) {
            w.groups++;
            size_t m = f[off_pos + 2];
            w.end = off_pos + 3 + m;
        } else {
            int type = (int8_t)f[off_pos + 2];
            int nd = f[off_pos + 3];
            size_t count = 1;
            for (int i = 0; i < nd; i++) count *= f[off_pos + 4 + i];
            size_t data = off_pos + 4 + (size_t)nd;
            size_t m = f[data + count * (size_t)abs(type)];
            w.end = data + count * (size_t)abs(type) + 1 + m;
            if (id == 1 && strcmp(name, "DATA_START") == 0)
                w.data_start = (long)rd16(f + data, proc);
            if (id == 4 && strcmp(name, "TIMES") == 0) {
                CHECK_EQ_INT(nd, 2);
                CHECK_NEAR(rdf(f + data + 12, proc), 0.07, 1e-7);
                w.saw_event_times = 1;
            }
        }
        if (next == 0) break;
        CHECK_EQ_UINT(off_pos + next, w.end); /* exact next-offset */
        pos = off_pos + next;
    }
    return w;
}

static void check_example(test_ctx *t, int proc, int storage)
{
    c3dgen *g = example_new(proc, storage);
    size_t size;
    uint8_t *f = c3dgen_build(g, &size);
    const c3dgen_layout *L = c3dgen_get_layout(g);
    CHECK_EQ_UINT(size % 512, 0);
    CHECK_EQ_UINT(f[0], 2);
    CHECK_EQ_UINT(f[1], 0x50);
    CHECK_EQ_UINT(rd16(f + 2, proc), 3);
    CHECK_EQ_UINT(rd16(f + 4, proc), 8);
    CHECK_EQ_UINT(rd16(f + 6, proc), 1);
    CHECK_EQ_UINT(rd16(f + 8, proc), 10);
    CHECK_NEAR(rdf(f + 12, proc), storage == C3DGEN_INT ? 0.1 : -0.1, 1e-7);
    CHECK_EQ_UINT(rd16(f + 16, proc), L->data_start);
    CHECK_EQ_UINT(rd16(f + 18, proc), 4);
    CHECK_NEAR(rdf(f + 20, proc), 100.0, 0);
    CHECK_EQ_UINT(rd16(f + 298, proc), 12345);
    CHECK_EQ_INT(rds16(f + 300, proc), 1);
    CHECK_NEAR(rdf(f + 304, proc), 0.03, 1e-8);
    CHECK_EQ_UINT(f[376], 1);
    CHECK(memcmp(f + 396, "RHS1", 4) == 0);

    const uint8_t *ps = f + 512;
    CHECK_EQ_UINT(ps[0], 1);
    CHECK_EQ_UINT(ps[1], 0x50);
    CHECK_EQ_UINT(ps[2], L->param_blocks);
    CHECK_EQ_UINT(ps[3], (unsigned)proc);

    walked w = walk(t, f, size, proc);
    CHECK_EQ_INT(w.groups, 5);
    CHECK_EQ_INT(w.records, 5 + 8 + 10 + 1 + 7 + 2);
    CHECK_EQ_INT(w.data_start, (long)L->data_start);
    CHECK(w.saw_event_times);
    CHECK(w.end <= 512 + 512 * (size_t)L->param_blocks);
    CHECK(w.end > 512 + 512 * (size_t)(L->param_blocks - 1));

    size_t word = storage == C3DGEN_INT ? 2 : 4;
    CHECK_EQ_UINT(L->frame_bytes, word * (4 * 3 + 2 * 4));
    CHECK_EQ_UINT(L->data_offset, (L->data_start - 1) * 512u);
    for (int fr = 0; fr < EXAMPLE_FRAMES; fr++) {
        const uint8_t *d = f + L->data_offset + (size_t)fr * L->frame_bytes;
        for (int p = 0; p < EXAMPLE_POINTS; p++) {
            double v[4];
            for (int k = 0; k < 4; k++) {
                const uint8_t *q = d + ((size_t)p * 4 + (size_t)k) * word;
                v[k] = storage == C3DGEN_INT ? (double)rds16(q, proc) : (double)rdf(q, proc);
            }
            double s = storage == C3DGEN_INT ? 0.1 : 1.0;
            if (example_point_valid(p, fr)) {
                CHECK_NEAR(v[0] * s, example_x(p, fr), 1e-4);
                CHECK_NEAR(v[1] * s, example_y(p, fr), 1e-4);
                CHECK_NEAR(v[2] * s, example_z(p, fr), 1e-4);
            } else {
                CHECK(v[0] == 0 && v[1] == 0 && v[2] == 0);
            }
            CHECK_EQ_INT((long)v[3], example_word4(p, fr));
        }
        for (int j = 0; j < 4; j++)
            for (int c = 0; c < 2; c++) {
                const uint8_t *q = d + (12 + (size_t)j * 2 + (size_t)c) * word;
                double raw = storage == C3DGEN_INT ? (double)rds16(q, proc) : (double)rdf(q, proc);
                CHECK_EQ_INT((long)raw, example_analog_raw(c, fr * 4 + j));
            }
    }
    CHECK_EQ_UINT(size, (L->data_offset + 10 * L->frame_bytes + 511) / 512 * 512);
    free(f);
    c3dgen_free(g);
}

static void test_example_all_encodings(test_ctx *t)
{
    const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    for (int i = 0; i < 3; i++) {
        check_example(t, procs[i], C3DGEN_INT);
        check_example(t, procs[i], C3DGEN_FLOAT);
    }
}

static void test_layout_knobs(test_ctx *t)
{
    c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
    c3dgen_group(g, 1, "POINT", "");
    int used = c3dgen_param_int(g, "POINT", "USED", 0);
    c3dgen_lock(g, used);
    c3dgen_param_data_start(g);
    g->param_block = 3;
    g->gap_blocks = 2;
    g->param_blocks = 9;
    size_t size;
    uint8_t *f = c3dgen_build(g, &size);
    CHECK_EQ_UINT(f[0], 3);
    CHECK_EQ_UINT(f[1024 + 2], 9); /* block count as forced */
    CHECK_EQ_UINT(c3dgen_get_layout(g)->data_start, 3 + 1 + 2);
    CHECK_EQ_UINT(c3dgen_record_offset(g, 0), 1024 + 4);
    CHECK_EQ_UINT(c3dgen_record_offset(g, used), 1024 + 4 + 2 + 5 + 3);
    CHECK_EQ_INT((int8_t)f[c3dgen_record_offset(g, used)], -4);  /* locked */
    CHECK_EQ_INT((int8_t)f[c3dgen_record_offset(g, 0) + 1], -1); /* group id */
    CHECK_EQ_UINT(size, 5u * 512); /* header, 1 empty, params, 2 gap */
    free(f);
    c3dgen_free(g);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_float_patterns);
    TEST_RUN(&t, test_example_all_encodings);
    TEST_RUN(&t, test_layout_knobs);
    return test_finish(&t);
}
