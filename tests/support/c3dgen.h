/*
 * c3dgen — build C3D file bytes in memory, for tests.
 *
 * Written independently of libc3d (own byte-order and DEC float encoders,
 * own layout arithmetic) so that tests cross-check the reader rather than
 * compare the library with itself.  It includes no libc3d header.
 *
 * Usage:
 *   c3dgen *g = c3dgen_new(C3DGEN_INTEL, C3DGEN_INT);
 *   int point = c3dgen_group(g, 1, "POINT", "3D points");
 *   c3dgen_param_int(g, "POINT", "USED", 3);
 *   ...
 *   c3dgen_set_data(g, frames, points, channels, samples_per_frame);
 *   c3dgen_point(g, f, p, x, y, z, w4);     (stored values, see below)
 *   size_t n; uint8_t *bytes = c3dgen_build(g, &n);   (free() it)
 *   c3dgen_free(g);
 *
 * Nothing is added implicitly: tests declare every group and parameter
 * they want, in the order they want them in the file (so a parameter may
 * precede its group).  What the builder computes at build time:
 *   - header words 2, 3, 5, 9, 10 from the data shape and layout, word 4
 *     from first_frame, words 7-8 / 11-12 from point_scale / point_rate,
 *     header events from c3dgen_header_event();
 *   - every record's next-offset (exact; 0 for the last record);
 *   - parameter-section byte 2 (block count), byte 3 (processor);
 *   - the value of POINT:DATA_START when it was added with
 *     c3dgen_param_data_start().
 * Every one of these can be overridden through the public fields or patched
 * in the returned bytes with c3dgen_put_*() to make deliberately odd files.
 *
 * Stored values: for C3DGEN_INT files data values are written as 16-bit
 * words (any integer in -32768..65535; 65535 is the bit pattern 0xFFFF), for
 * C3DGEN_FLOAT files as float32.  The builder never scales.
 *
 * Errors (out of memory, misuse) abort(): this is test support.
 */
#ifndef C3DGEN_H
#define C3DGEN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Processor byte values (parameter section byte 3). */
enum { C3DGEN_INTEL = 84, C3DGEN_DEC = 85, C3DGEN_MIPS = 86 };
/* Data storage. */
enum { C3DGEN_INT = 1, C3DGEN_FLOAT = 2 };
/* Parameter element types. */
enum { C3DGEN_CHAR = -1, C3DGEN_BYTE = 1, C3DGEN_INT16 = 2, C3DGEN_FLOAT32 = 4 };

#define C3DGEN_BLOCK 512

/* ---- encoders (exposed so tests can patch bytes) ------------------------ */

/* 16-bit word: v in -32768..65535 (negative values as two's complement). */
void c3dgen_put_u16(uint8_t *p, long v, int proc);
/* float32 in the processor's format; DEC per spec section 3 (x4, word swap,
 * done on the exponent bits so that values up to 2^127 fit).  For DEC,
 * IEEE denormals are written as 0 and NaN, Inf and |v| >= 2^127 abort. */
void c3dgen_put_f32(uint8_t *p, double v, int proc);
/* Same, addressing a header word by its 1-based number. */
void c3dgen_put_header_u16(uint8_t *file, int word, long v, int proc);
void c3dgen_put_header_f32(uint8_t *file, int word, double v, int proc);

/* ---- the builder -------------------------------------------------------- */

typedef struct c3dgen_event {
    double time;
    int status;
    char label[5];
} c3dgen_event;

typedef struct c3dgen_records c3dgen_records; /* private */

typedef struct c3dgen {
    int proc;    /* C3DGEN_INTEL / DEC / MIPS                    */
    int storage; /* C3DGEN_INT / C3DGEN_FLOAT                    */

    /* Layout */
    int param_block;      /* header byte 0 and where the section goes (2) */
    int param_blocks;     /* byte 2 of the parameter section; 0 = exact   */
    int gap_blocks;       /* extra zero blocks between params and data    */
    int data_start;       /* data block; 0 = right after params (+gap)    */
    int processor_byte;   /* byte 3; 0 = proc                             */
    uint8_t param_hdr[2]; /* bytes 0-1 of the parameter section (1, 0x50) */
    uint8_t key;          /* header byte 1 (0x50)                         */

    /* Header fields the builder writes */
    double point_scale;     /* words 7-8 (default 0.1 int, -0.1 float)      */
    double point_rate;      /* words 11-12 (default 100)                    */
    long first_frame;       /* word 4 (default 1)                           */
    long last_frame;        /* word 5; -1 = first_frame + frames - 1,
                                capped at 65535                              */
    long max_gap;           /* word 6 (default 0)                           */
    long event_label_key;   /* word 150 (default 12345)                     */
    long label_range_key;   /* word 148 (default 0)                         */
    long label_range_block; /* word 149 (default 0)                         */
    int nevents;            /* header events (0..18)                        */
    c3dgen_event events[18];

    /* Data shape and stored values (c3dgen_set_data) */
    uint32_t frames, points, channels, samples_per_frame;
    double *point_values;  /* [frames][points][4]                          */
    double *analog_values; /* [frames][samples_per_frame][channels]        */

    c3dgen_records *rec; /* private */
} c3dgen;

/* proc: C3DGEN_INTEL/DEC/MIPS; storage: C3DGEN_INT/C3DGEN_FLOAT. */
c3dgen *c3dgen_new(int proc, int storage);
void c3dgen_free(c3dgen *g);

/* A group record; id is the positive group number (stored negated).
 * Returns the record index (for c3dgen_lock, c3dgen_record_offset ...). */
int c3dgen_group(c3dgen *g, int id, const char *name, const char *description);

/* A parameter record with an explicit group id (need not exist), any type
 * and dims.  values: for numeric types the numbers as doubles (product of
 * dims of them, 1 for ndims = 0; bytes as 0..255 or -128..127, int16 as
 * -32768..65535); for C3DGEN_CHAR pass chars instead (product of dims bytes).
 * Returns the record index. */
int c3dgen_param_raw(c3dgen *g, int group_id, const char *name, int type, int ndims,
                     const int *dims, const double *values, const char *chars,
                     const char *description);

/* Conveniences: the group is looked up by name among groups already added
 * (abort if absent).  Return the record index. */
int c3dgen_param_int(c3dgen *g, const char *group, const char *name, long v);
int c3dgen_param_float(c3dgen *g, const char *group, const char *name, double v);
int c3dgen_param_ints(c3dgen *g, const char *group, const char *name, int n, const double *v);
int c3dgen_param_floats(c3dgen *g, const char *group, const char *name, int n, const double *v);
int c3dgen_param_byte(c3dgen *g, const char *group, const char *name, long v);
/* char (len): one string, dims (strlen) */
int c3dgen_param_string(c3dgen *g, const char *group, const char *name, const char *s);
/* char (width, n): n strings padded with spaces; width 0 = longest. */
int c3dgen_param_strings(c3dgen *g, const char *group, const char *name, int n,
                         const char *const *s, int width);
/* int16 POINT:DATA_START whose value the builder fills in. */
int c3dgen_param_data_start(c3dgen *g);

/* Record tweaks. */
void c3dgen_lock(c3dgen *g, int record);
void c3dgen_describe(c3dgen *g, int record, const char *description);
/* Force the stored next-offset of a record (instead of the exact one). */
void c3dgen_set_next(c3dgen *g, int record, long next);
/* Byte offset of a record in the file, valid after c3dgen_build(). */
uint64_t c3dgen_record_offset(const c3dgen *g, int record);

/* Header event (appended; at most 18). */
void c3dgen_header_event(c3dgen *g, const char *label, double time, int status);

/* Data: allocate zeroed arrays for the shape.  Replaces earlier data. */
void c3dgen_set_data(c3dgen *g, uint32_t frames, uint32_t points, uint32_t channels,
                     uint32_t samples_per_frame);
/* Stored values of point p in frame f (all 0-based). */
void c3dgen_point(c3dgen *g, uint32_t f, uint32_t p, double x, double y, double z, double w4);
/* Stored raw sample of channel c, sample s within frame f. */
void c3dgen_analog(c3dgen *g, uint32_t f, uint32_t s, uint32_t c, double raw);

/* Layout results, valid after c3dgen_build(). */
typedef struct c3dgen_layout {
    uint32_t param_block;  /* 1-based */
    uint32_t param_blocks; /* exact count of blocks the records need */
    uint32_t data_start;   /* 1-based */
    uint64_t data_offset;  /* byte offset of frame 0 */
    uint64_t frame_bytes;
    uint64_t size; /* file size (multiple of 512) */
} c3dgen_layout;

/* Encode the file.  Returns malloc'd bytes (caller frees), *size set.
 * May be called repeatedly (e.g. after changing fields). */
uint8_t *c3dgen_build(c3dgen *g, size_t *size);
const c3dgen_layout *c3dgen_get_layout(const c3dgen *g);

/* Write bytes to a file; 0 on success. */
int c3dgen_write_file(const char *path, const uint8_t *bytes, size_t size);

#ifdef __cplusplus
}
#endif
#endif /* C3DGEN_H */
