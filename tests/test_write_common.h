/*
 * Shared support for the writer tests (test_write_*.c).
 *
 * The checks here decode saved bytes on their own (own byte order and DEC
 * float decoding, own parameter-record walk), so that the writer is judged
 * against the format rules of C3D-FORMAT.md sections 1-8 and 10, not
 * against what the library reads back.
 */
#ifndef C3D_TEST_WRITE_COMMON_H
#define C3D_TEST_WRITE_COMMON_H

#include "testutil.h"
#include "c3d_testing.h" /* c3d__save_path_fs: the file-system hooks */

#include <stddef.h>
#include <stdint.h>

/* ---- files and folders ---------------------------------------------------- */

/* Whole file into malloc'd memory (caller frees); NULL on failure. */
uint8_t *wt_read_file(const char *path, size_t *size);
/* 1 when a regular file exists at path. */
int wt_exists(const char *path);
/* A fresh folder under $TMPDIR or /tmp (caller frees the string). */
char *wt_make_temp_dir(void);
/* Names of the entries of a folder (not "." or ".."), sorted, joined with
 * '\n' into buf; returns the number of entries. */
size_t wt_list_dir(const char *dir, char *buf, size_t cap);
/* Removes the files of a folder, then the folder. */
void wt_remove_dir(const char *dir);

/* Every *.c3d (any case) under the samples folder, as paths relative to it,
 * sorted.  Returns the count; *out is malloc'd (free with wt_free_list). */
size_t wt_list_samples(char ***out);
void wt_free_list(char **list, size_t n);
int wt_have_samples(void);
/* "folder/name.c3d" -> full path in buf. */
void wt_sample_path(char *buf, size_t cap, const char *rel);

/* ---- independent decoding --------------------------------------------------- */

uint16_t wt_u16(const uint8_t *p, int proc);
int16_t wt_i16(const uint8_t *p, int proc);
float wt_f32(const uint8_t *p, int proc);
/* Header word n (1-based) of a file. */
uint16_t wt_hword(const uint8_t *file, int word, int proc);
float wt_hfloat(const uint8_t *file, int word, int proc);

typedef struct wt_rec {
    int is_group;
    int id; /* positive group id (of the group, or owning group) */
    int locked;
    char name[128];
    char group[128];  /* for parameters: owning group's name, "" if none */
    size_t offset;    /* file offset of the record */
    size_t length;    /* bytes the record's fields occupy */
    size_t next_word; /* file offset of the next-offset word */
    uint16_t next;    /* stored next offset */
    int type;         /* parameters: -1, 1, 2, 4 */
    int ndims;
    int dims[7];
    size_t data; /* file offset of the value bytes */
    size_t data_size;
    char desc[256];
} wt_rec;

typedef struct wt_params {
    int proc;     /* parameter section byte 3 */
    size_t start; /* file offset of the section */
    int blocks;   /* byte 2 */
    size_t end;   /* file offset just after the last record */
    size_t count;
    wt_rec *rec;     /* malloc'd */
    int exact;       /* every next offset lands on the next record; last 0 */
    char error[256]; /* first problem found, "" if none */
} wt_params;

/* Walks the parameter section of a whole file in memory (follows the next
 * offsets).  Returns 0 when the walk finished on a record with next 0 or
 * (exact = 0 then) on a zero name-length or id byte. */
int wt_parse(const uint8_t *file, size_t size, wt_params *out);
void wt_params_free(wt_params *p);
const wt_rec *wt_find(const wt_params *p, const char *group, const char *name);
/* Element i of a numeric parameter (int16 read signed, bytes unsigned). */
double wt_num(const uint8_t *file, const wt_params *p, const wt_rec *r, size_t i);
/* int16 element i read unsigned. */
unsigned wt_unum(const uint8_t *file, const wt_params *p, const wt_rec *r, size_t i);
/* String i of a char parameter (dim 1 = length), trailing blanks removed. */
const char *wt_str(const uint8_t *file, const wt_rec *r, size_t i, char *buf, size_t cap);

/* What a consistent file says about itself (filled by wt_check_layout). */
typedef struct wt_layout {
    int ok; /* all layout checks passed */
    int proc;
    int storage; /* 1 int, 2 float */
    unsigned points, analog, samples_per_frame;
    uint32_t frames;
    float scale;
    double rate;
    unsigned data_start;
    unsigned param_block;
    int param_blocks;
    size_t frame_bytes;
    uint16_t first_frame, last_frame; /* header words 4, 5 */
} wt_layout;

/* Every consistency rule of spec section 10 that can be checked from the
 * bytes: header copies, block count, exact next offsets, 0x00 padding,
 * DATA_START after the parameters, file size.  Failures are test failures
 * labelled with `what`. */
#define WT_CHECK_LAYOUT(bytes, size, what, out)                                                    \
    wt_check_layout(t, __FILE__, __LINE__, (bytes), (size), (what), (out), NULL, 0)
/* The same, for a file saved from an opened one (orig): bytes after the
 * last frame may also be the original's bytes at the same offsets (kept, as
 * the writer keeps what it does not understand, even whole blocks), else
 * they must be 0x00 up to the next 512-byte boundary. */
#define WT_CHECK_LAYOUT_FROM(bytes, size, orig, orig_size, what, out)                              \
    wt_check_layout(t, __FILE__, __LINE__, (bytes), (size), (what), (out), (orig), (orig_size))
int wt_check_layout(test_ctx *t, const char *file, int line, const uint8_t *bytes, size_t size,
                    const char *what, wt_layout *out, const uint8_t *orig, size_t orig_size);

/* Records of `a` and `b` (walked with wt_parse) with the same kind, group
 * and name have identical bytes apart from the next offset, except the
 * parameters named in `skip` ("GROUP:NAME", NULL-terminated list; "GROUP:*"
 * skips a whole group's parameters).  Returns the number compared. */
#define WT_SAME_RECORDS(a, na, b, nb, skip, what)                                                  \
    wt_same_records(t, __FILE__, __LINE__, (a), (na), (b), (nb), (skip), (what))
size_t wt_same_records(test_ctx *t, const char *file, int line, const uint8_t *a, size_t na,
                       const uint8_t *b, size_t nb, const char *const *skip, const char *what);

/* ---- comparisons through the API ------------------------------------------- */

/* The parameters of b equal those of a: same groups and parameters in the
 * same order, names, ids, lock flags, descriptions, types, dims and values
 * (floats compared as numbers).  Parameters named in `layout` ("GROUP:NAME",
 * NULL-terminated) may differ in type and value (the caller checks them
 * against the layout); parameters from that list missing in a may be
 * appended at the end of b. */
void wt_compare_params(test_ctx *t, const c3d_file *a, const c3d_file *b, const char *const *layout,
                       const char *what);
/* Events identical (source, label, context, description, subject, time,
 * frame, icon, status). */
void wt_compare_events(test_ctx *t, const c3d_file *a, const c3d_file *b, const char *what);

/* The layout-managed parameters of spec 10 / the writer's overrides. */
extern const char *const wt_layout_params[];

/* ---- allocation ------------------------------------------------------------ */

typedef struct wt_alloc {
    size_t live;      /* blocks not yet freed */
    size_t calls;     /* malloc + realloc calls */
    size_t fail_at;   /* fail call number fail_at (1-based); 0 = never */
    size_t failed;    /* how many calls were failed */
    size_t bad_frees; /* frees of pointers this allocator did not hand out */
} wt_alloc;

/* An allocator over ctx (a wt_alloc); every block carries a header so that
 * foreign or double frees are counted in bad_frees. */
c3d_allocator wt_allocator(wt_alloc *ctx);

#endif

/* ---- the writer tests' own c3dgen file ------------------------------------- */
/* 4 points, 3 channels at 2 samples per frame, 12 frames at 50 Hz, first
 * frame 1, |POINT:SCALE| 0.25 (all coordinates multiples of 0.25, so exact
 * in integer storage); point 2 invalid in frames 3 and 4; FORCE_PLATFORM
 * with CHANNEL (6,1) = 3,2,1,3,2,1; two header events; two EVENT group
 * events; a group WTEST with one parameter of each type (WTEST:LOCKED
 * locked, WTEST:I16 described). */
#define WG_POINTS    4
#define WG_CHANNELS  3
#define WG_SPF       2
#define WG_FRAMES    12
#define WG_RATE      50.0
#define WG_SCALE     0.25
#define WG_GEN_SCALE 0.5

double wg_x(int p, int f);
double wg_y(int p, int f);
double wg_z(int p, int f);
int wg_valid(int p, int f);
int wg_residual_byte(int p); /* residual = byte x 0.25 */
int wg_cameras(int p);
long wg_raw(int c, long s); /* raw count of channel c at sample s */
extern const char *const wg_point_labels[WG_POINTS];
extern const char *const wg_point_descs[WG_POINTS];
extern const char *const wg_analog_labels[WG_CHANNELS];
extern const char *const wg_analog_units[WG_CHANNELS];
extern const double wg_offset[WG_CHANNELS];
extern const double wg_scale[WG_CHANNELS];
extern const int wg_plate_channels[6];
/* header events: label, time, status */
extern const char *const wg_hev_labels[2];
extern const double wg_hev_times[2];
/* EVENT group events */
extern const char *const wg_gev_labels[2];
extern const char *const wg_gev_contexts[2];
extern const double wg_gev_times[2]; /* seconds (stored as minutes 0 + s) */

c3dgen *wg_new(int proc, int storage);
uint8_t *wg_build(int proc, int storage, size_t *size);
