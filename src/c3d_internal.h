/* Internal declarations shared by the library's modules.  Not installed. */
#ifndef C3D_INTERNAL_H
#define C3D_INTERNAL_H

#include "c3d.h"
#include "c3d_testing.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define C3D_BLOCK 512u
/* Counts (points, channels, plates) are 16-bit words in the spec, read
 * unsigned; a float parameter saying more is no count. */
#define C3D_MAX_COUNT 65535u
/* Byte 1 of the header and of the first parameter block (spec 2.1, 3.1). */
#define C3D_KEY 0x50u
/* Header words 148 and 150: a label/range section, and 4-character event
 * labels (spec 10.7). */
#define C3D_LABEL_KEY 12345u

/* The header block's fields by their 1-based word number (spec 2.1), one
 * table for decoding (header.c) and encoding (write.c). */
#define WORD(n) (((n)-1) * 2)
enum c3d__header_word {
    HW_POINTS = 2,       /* points per frame                       */
    HW_ANALOG_WORDS = 3, /* analog samples per frame, all channels  */
    HW_FIRST_FRAME = 4,
    HW_LAST_FRAME = 5,
    HW_MAX_GAP = 6,
    HW_SCALE = 7, /* float, words 7-8                       */
    HW_DATA_START = 9,
    HW_ANALOG_PER_FRAME = 10, /* samples per channel per frame          */
    HW_FRAME_RATE = 11,       /* float, words 11-12                     */
    HW_LABEL_RANGE_KEY = 148,
    HW_LABEL_RANGE_BLOCK = 149,
    HW_EVENT_LABEL_KEY = 150,
    HW_EVENT_COUNT = 151,
    HW_EVENT_TIMES = 153,  /* 18 floats                              */
    HW_EVENT_STATUS = 189, /* 18 bytes                               */
    HW_EVENT_LABELS = 199  /* 18 x 4 characters                      */
};

/* Bulk loops over values (scaling, byte swapping) are written plainly and
 * auto-vectorise.  On x86-64 Linux they are also built for AVX2, chosen at
 * load time (ifunc), since the x86-64 baseline (SSE2) handles two doubles
 * an instruction.  AVX2 alone has no FMA: results are bit for bit the same. */
#if defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define C3D_NO_IFUNC 1 /* their runtime is not ready when the resolvers run */
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define C3D_NO_IFUNC 1
#endif
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && defined(__has_attribute) &&  \
    !defined(C3D_NO_IFUNC)
#if __has_attribute(target_clones)
#define C3D_WIDE_VECTORS __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef C3D_WIDE_VECTORS
#define C3D_WIDE_VECTORS
#endif

/* ---- allocation (alloc.c) ------------------------------------------------ */

typedef struct c3d_alloc {
    c3d_allocator a;
} c3d_alloc;

void c3d__alloc_init(c3d_alloc *al, const c3d_allocator *user);
void *c3d__malloc(const c3d_alloc *al, size_t n);
void *c3d__calloc(const c3d_alloc *al, size_t count, size_t size);
void *c3d__realloc(const c3d_alloc *al, void *p, size_t n);
void c3d__free(const c3d_alloc *al, void *p);
/* Blocks handed to the caller, freed by c3d_free(p) alone (alloc.c). */
void *c3d__handout_realloc(const c3d_alloc *al, void *p, size_t n);
void c3d__handout_free(void *p);
char *c3d__strndup(const c3d_alloc *al, const char *s, size_t n);
/* n bytes (rounded up to whole 2 MiB huge pages) from the C library,
 * aligned to a huge page, transparent huge pages asked for (Linux): for
 * the data arrays; released with free(). */
void *c3d__alloc_huge(size_t n);

/* Overflow-checked size arithmetic: return false on overflow. */
static inline bool c3d__mul_size(size_t a, size_t b, size_t *out)
{
    if (b != 0 && a > SIZE_MAX / b) return false;
    *out = a * b;
    return true;
}
static inline bool c3d__add_size(size_t a, size_t b, size_t *out)
{
    if (a > SIZE_MAX - b) return false;
    *out = a + b;
    return true;
}

/* A growable array of fixed-size items. */
typedef struct c3d_vec {
    void *items;
    size_t count;
    size_t cap;
} c3d_vec;

/* Returns a pointer to a new zeroed slot, or NULL when out of memory. */
void *c3d__vec_push(const c3d_alloc *al, c3d_vec *v, size_t item_size);
void c3d__vec_free(const c3d_alloc *al, c3d_vec *v);

/* ---- byte source (source.c) ---------------------------------------------- */

/* Where the bytes come from.  A view is a pointer to bytes [off, off+n) of
 * the file, valid until the next fetch (callbacks) or the end of the open. */
typedef struct c3d_source {
    const uint8_t *mem; /* whole file in memory (buffer or read whole), or NULL */
    uint64_t size;
    const c3d_io *io; /* callbacks when mem is NULL and fd < 0 */
    uint8_t *scratch; /* buffer for callback and file reads */
    size_t scratch_cap;
    const c3d_alloc *al;
    int fd;           /* >= 0: a file read with pread (mem is NULL) */
    unsigned threads; /* decode threads asked for (0 and 1: none) */
} c3d_source;

/* Makes bytes [off, off+n) available; fails with C3D_ERR_TRUNCATED when the
 * range lies beyond the file, C3D_ERR_IO when a callback fails. */
c3d_status c3d__source_view(c3d_source *src, uint64_t off, size_t n, const uint8_t **out);
/* The same into the caller's buffer buf (at least n bytes; unused for a
 * source in memory, where *out points into it).  Memory and file sources
 * may be read from several threads at once; callbacks may not. */
c3d_status c3d__source_read(const c3d_source *src, uint64_t off, size_t n, uint8_t *buf,
                            const uint8_t **out);
void c3d__source_release(c3d_source *src);
/* Reads a pipe or other unmappable descriptor whole (path doors). */
c3d_status c3d__slurp_fd(int fd, const c3d_alloc *al, uint8_t **buf, size_t *len);

/* ---- numbers (numfmt.c) -------------------------------------------------- */

/* Bulk decoders used by the data section; dst and src must not overlap. */
void c3d__decode_f32_array(float *dst, const uint8_t *src, size_t n, c3d_processor proc);
void c3d__decode_i16_array(int16_t *dst, const uint8_t *src, size_t n, c3d_processor proc);
/* c3d__decode_f32_array that also says whether a DEC word had a pattern
 * decoding cannot give back (exponent 0 with other bits set, exponents 1
 * and 2); always false for IEEE formats. */
bool c3d__decode_f32_check(float *dst, const uint8_t *src, size_t n, c3d_processor proc);
/* Bulk encoders: host 32-bit patterns (uint32_t or float) / 16-bit words to
 * file byte order. */
void c3d__encode_bits32_array(uint8_t *dst, const void *src, size_t n, bool big_endian);

/* ---- diagnostics (diag.c) ------------------------------------------------ */

typedef struct c3d_diag_item {
    c3d_diagnostic_code code;
    uint64_t offset;
    char *message;
} c3d_diag_item;

/* printf-style; a diagnostic that cannot be stored sets f->diag_oom. */
void c3d__diag(c3d_file *f, c3d_diagnostic_code code, uint64_t offset, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* ---- errors (status.c) --------------------------------------------------- */

/* Fills err (may be NULL) and returns code. */
c3d_status c3d__fail(c3d_error *err, c3d_status code, const char *message, uint64_t offset,
                     const char *param);
/* C3D_ERR_IO for a failed system call, keeping its errno in err->sys_errno. */
c3d_status c3d__fail_errno(c3d_error *err, const char *message, int sys_errno);

/* ---- parameters (params.c) ----------------------------------------------- */

/* Every record keeps its bytes as read (raw, into f->param_image) until an
 * edit marks it dirty; a clean record in the same processor format is
 * written back byte for byte.  seq orders groups and parameters together
 * in file order. */
struct c3d_group {
    char *name;
    char *description;
    int id; /* 1..127 (the record stores -id) */
    bool locked;
    uint64_t offset; /* file offset of the record */
    uint32_t seq;
    const uint8_t *raw;
    size_t raw_len;
};

struct c3d_param {
    char *name;
    char *description;
    const char *group_name; /* points into the group, or "" */
    int group_id;
    bool locked;
    c3d_type type;
    int ndims;
    int dims[C3D_MAX_DIMS];
    size_t elements;
    size_t data_size;
    void *data;     /* host-order values */
    char **strings; /* char params: trimmed strings, `elements` of them */
    uint64_t offset;
    uint32_t seq;
    const uint8_t *raw; /* NULL when created or edited */
    size_t raw_len;
};

/* Parses the parameter section starting at file block `block` (1-based).
 * Fills f->groups, f->params, f->processor, f->parameter_blocks. */
c3d_status c3d__parse_params(c3d_file *f, c3d_source *src, uint32_t block, c3d_error *err);
void c3d__free_params(c3d_file *f);

/* Lookup by group and parameter name (case-insensitive). */
const c3d_param *c3d__param(const c3d_file *f, const char *group, const char *name);
/* String i of a char parameter, "" when p is NULL or has no such string. */
const char *c3d__param_string_or_empty(const c3d_param *p, size_t i);
/* POINT:UNITS, "" when absent (c3d_kind_units of markers). */
const char *c3d__length_units(const c3d_file *f);

/* A caller's options struct that is neither NULL nor of this version's
 * layout (its size member not set from C3D_*_OPTIONS_INIT). */
#define C3D__OPTIONS_BAD(o) ((o) != NULL && (o)->size != sizeof *(o))
c3d_status c3d__options_error(c3d_error *err);
/* Open options are of this version or of 1.0, which ended before derived
 * (1.1): members past a struct's size are never read. */
#define C3D__OPEN_OPTIONS_BAD(o)                                                                   \
    (C3D__OPTIONS_BAD(o) && (o)->size != offsetof(c3d_open_options, derived))
static inline unsigned c3d__open_derived(const c3d_open_options *o)
{
    return o && o->size == sizeof *o ? o->derived & C3D_DERIVED_ALL : 0u;
}
/* The end of a public edit: its status st kept for c3d_last_error, with
 * the call's name and the parameter (name, may be NULL) it concerned. */
c3d_status c3d__edited(c3d_file *f, c3d_status st, const char *call, const char *name);
/* The same, also counting the slots it looked at (*probes, may be NULL): the
 * tests of the time bounds check the lookups stay O(1) on average. */
const c3d_param *c3d__param_probed(const c3d_file *f, const char *group, const char *name,
                                   size_t *probes);
/* The lookup tables of the parameters and groups (hashed by name), made
 * at open and after an edit that adds, removes or reorders records.  Only
 * growth allocates (C3D_ERR_NOMEM: the caller undoes the push); a table
 * made for another count is not used (lookups are then a pass over the
 * list).  _pushed: one record was appended. */
c3d_status c3d__params_reindex(c3d_file *f);
c3d_status c3d__params_pushed(c3d_file *f);
c3d_status c3d__groups_pushed(c3d_file *f);
/* Lists longer than 255 go on in NAME2, NAME3 ... (as LABELS2 does): the
 * k-th part's name (k = 1: NAME itself), and that part, or NULL when it is
 * absent or k is beyond C3D_MAX_CONTINUATIONS. */
#define C3D_MAX_CONTINUATIONS 256
void c3d__continuation_name(char *buf, size_t cap, const char *name, size_t k);
const c3d_param *c3d__continuation(const c3d_file *f, const char *group, const char *name,
                                   size_t k);
c3d_param *c3d__param_mut(c3d_file *f, const char *group, const char *name);
c3d_group *c3d__group_mut(c3d_file *f, const char *name);
void c3d__free_param(const c3d_alloc *al, c3d_param *p);

/* Slots of a name table: index + 1 into the list, 0 free; `count` is the
 * list length the table was made for (another length: not used). */
typedef struct c3d_name_index {
    uint32_t *slots;
    size_t mask;
    size_t count;
} c3d_name_index;

/* ---- parameter edits (params_edit.c) -------------------------------------- */

/* Creates or replaces GROUP:NAME (group created when missing); data in host
 * order; description NULL keeps the old one (or "" for a new parameter). */
c3d_status c3d__put_param(c3d_file *f, const char *group, const char *name, c3d_type type,
                          int ndims, const int *dims, const void *data, const char *description);
c3d_status c3d__put_int16(c3d_file *f, const char *group, const char *name, int32_t v);
c3d_status c3d__put_float(c3d_file *f, const char *group, const char *name, float v);
/* Lists split into NAME, NAME2, NAME3... of at most 255 entries each;
 * continuation parameters no longer needed are removed. */
c3d_status c3d__put_string_list(c3d_file *f, const char *group, const char *name,
                                char *const *items, size_t n);
c3d_status c3d__put_number_list(c3d_file *f, const char *group, const char *name, c3d_type type,
                                const double *values, size_t n);
c3d_status c3d__remove_param(c3d_file *f, const char *group, const char *name);

/* The parameter section (groups, parameters) and the header as they were
 * before an edit that rewrites several of them: taken first (the only step
 * that may fail before anything changes), given back when a later step
 * fails, dropped when the edit has succeeded. */
typedef struct c3d_param_undo {
    bool taken;
    c3d_vec groups, params;
    c3d_header header;
    uint32_t next_seq;
    bool edited_params, edited_header;
} c3d_param_undo;
c3d_status c3d__param_undo_take(c3d_file *f, c3d_param_undo *u); /* NOMEM or OK */
void c3d__param_undo_restore(c3d_file *f, c3d_param_undo *u);
void c3d__param_undo_drop(c3d_file *f, c3d_param_undo *u);
/* The end of a parameter edit: with st OK the model derived again (it
 * keeps its old state when that fails); then u dropped on success, given
 * back on failure.  Returns the edit's status. */
c3d_status c3d__param_undo_finish(c3d_file *f, c3d_param_undo *u, c3d_status st);
c3d_group *c3d__add_group(c3d_file *f, const char *name, const char *description, c3d_status *st);

/* ---- header (header.c) --------------------------------------------------- */

/* Decodes the 512 header bytes once the processor is known. */
void c3d__decode_header(c3d_header *h, const uint8_t *raw, c3d_processor proc);

/* ---- model: counts, rates, labels, scaling (model.c) ----------------------- */

typedef struct c3d_labels {
    char **items; /* count entries, each NUL-terminated, owned */
    size_t count;
} c3d_labels;

/* The force plate repairs c3d_plate_at makes, as diagnostics (forces.c). */
void c3d__plate_diagnostics(c3d_file *f);
c3d_status c3d__build_model(c3d_file *f, c3d_error *err);
void c3d__free_model(c3d_file *f);
/* After parameter edits: labels, units, rates and scaling derived again
 * (quietly) and physical analog values recomputed.  Counts are kept. */
c3d_status c3d__refresh_model(c3d_file *f);
/* frame_bytes from the current counts and storage. */
c3d_status c3d__update_frame_bytes(c3d_file *f);

/* ---- data section (data.c) ----------------------------------------------- */

c3d_status c3d__read_data(c3d_file *f, c3d_source *src, c3d_error *err);
/* Physical values of every raw sample into out (analog_samples x channels). */
void c3d__compute_physical(const c3d_file *f, double *out);

/* ---- derived arrays (lazy.c) ----------------------------------------------- */

/* Residuals, camera masks and physical analog values are derived from the
 * stored values on first request, once per handle (f->derived says which
 * are made; C3D_DERIVED_* bits).  Edits run on one thread by contract and
 * may change the arrays and the bits directly. */
void c3d__derived_init(c3d_file *f); /* at handle creation */
void c3d__derived_free(c3d_file *f); /* at close, after the arrays */
#define C3D__POINT_DERIVED (C3D_DERIVED_RESIDUALS | C3D_DERIVED_CAMERAS) /* made together */
bool c3d__has_derived(const c3d_file *f, unsigned what);
/* Computes those of what not made yet: C3D_ERR_NOMEM leaves them as they were. */
c3d_status c3d__derive(const c3d_file *f, unsigned what);
/* Marks what as made (arrays installed) or not (arrays freed) by an edit. */
void c3d__set_derived(c3d_file *f, unsigned what, bool made);
/* The int16 a fourth word stands for (sign: invalid; low byte: residual
 * units; high byte: cameras), from the word4 value; stored, when not NULL,
 * is the point's stored record (a float word out of the int16 range holds
 * an int16 word in its first two bytes). */
int16_t c3d__fourth_word(const c3d_file *f, float word4, const uint8_t *stored);

/* Stored bytes that decoding cannot give back (coordinates under invalid
 * points, DEC zero or denormal patterns): restored when the data are saved
 * in the original layout and encoding. */
typedef struct c3d_exception {
    uint64_t offset; /* from the start of the data section */
    uint8_t len;
    uint8_t bytes[16]; /* up to a whole float point record */
} c3d_exception;

/* Whether a fourth point word (as c3d_point_word4 gives it) says "valid"
 * (spec 4.3: a negative int16 marks an invalid point; a float file's word
 * is truncated to 16 bits first).  A float word outside the int16/uint16
 * range (an int16 some writers put in the float's first half) gives -1:
 * unknown from the value alone. */
static inline int c3d__word4_says_valid(float word4, c3d_storage storage)
{
    if (!(word4 >= -32768.0f && word4 < 65536.0f)) return -1;
    if (storage == C3D_STORAGE_INT) return word4 >= 0.0f;
    return (int16_t)(uint16_t)((uint32_t)(int32_t)word4 & 0xFFFFu) >= 0;
}

/* ---- writing (write.c, save.c) -------------------------------------------- */

typedef struct c3d_outbuf {
    uint8_t *p;
    size_t len, cap;
    const c3d_alloc *al;
    c3d_status st; /* first failure; later appends do nothing */
} c3d_outbuf;

/* The whole file as bytes in out (allocated with the handle's allocator). */
/* replace.c: the safe replacement of a file, under c3d_save_path and the
 * public c3d_replace_* calls; fs NULL or members NULL: the system's calls. */
c3d_status c3d__replace_begin(const c3d_alloc *al, const c3d_fs_ops *fs, const char *path,
                              unsigned flags, c3d_replacement **out, c3d_error *err);
int c3d__replace_fd(const c3d_replacement *r);
const c3d_fs_ops *c3d__replace_fs(const c3d_replacement *r);
c3d_status c3d__replace_commit(c3d_replacement *r, c3d_error *err);
void c3d__replace_abort(c3d_replacement *r);
c3d_status c3d__serialize(const c3d_file *f, const c3d_save_options *o, c3d_outbuf *out,
                          c3d_error *err);

/* ---- analog grid (reconstruct.c) ---------------------------------------- */

typedef struct c3d_grid {
    bool found;
    double step;       /* physical units per count */
    double base;       /* lowest value */
    double levels;     /* counts from the lowest to the highest value + 1 */
    bool through_zero; /* 0 lies on the grid: an integer OFFSET exists */
} c3d_grid;

typedef struct c3d_rebuild {
    double offset, scale;
} c3d_rebuild;

/* The quantisation grid of channel c's physical values (found false when
 * there is none); C3D_ERR_NOMEM. */
c3d_status c3d__find_grid(const c3d_file *f, size_t c, c3d_grid *out);
/* Integer counts with OFFSET r->offset and float SCALE r->scale give every
 * physical value of channel c back to the last bit. */
bool c3d__recoverable(const c3d_file *f, size_t c, const c3d_grid *g, c3d_rebuild *r);

/* Channel c's physical values lie exactly on an ADC grid through 0: the
 * OFFSET and SCALE that store them as counts to the last float32 bit. */
bool c3d__grid_counts(const c3d_file *f, size_t c, double *offset, double *scale, c3d_status *st);

/* ---- events (events.c) --------------------------------------------------- */

typedef struct c3d_event_item {
    c3d_event ev;   /* strings point into owned storage below */
    char *owned[4]; /* label, context, description, subject */
} c3d_event_item;

c3d_status c3d__collect_events(c3d_file *f);
void c3d__free_events(c3d_file *f);

/* ---- rotations (rotation.c) ---------------------------------------------- */

/* The ROTATION block as the handle holds it. */
typedef struct c3d_rotation_data {
    bool present;   /* poses held (read from the file or set)        */
    bool described; /* summary only (C3D_OPEN_SCAN_DATA): no poses   */
    bool in_file;   /* the file read had a block (it is in the tail)  */
    uint32_t segments, frames, ratio;
    double rate;
    float *poses;       /* [frames][segments][16], column-major           */
    float *reliability; /* [frames][segments]                             */
} c3d_rotation_data;

/* After the point data: reads the block ROTATION:USED > 0 declares. */
c3d_status c3d__read_rotations(c3d_file *f, c3d_source *src, c3d_error *err);
void c3d__free_rotations(c3d_file *f);
/* Bytes of the encoded block (0 without rotations). */
bool c3d__rotation_bytes(const c3d_file *f, size_t *bytes);
/* Encodes the block into out (c3d__rotation_bytes of them) for proc. */
c3d_status c3d__encode_rotations(const c3d_file *f, c3d_processor proc, uint8_t *out,
                                 c3d_error *err);
/* Layout edits: the rotation frames follow point frames [frame0, frame0+n)
 * (missing ones invalid); the old arrays go to the undo record. */
c3d_status c3d__reshape_rotations(c3d_file *f, size_t frame0, uint32_t n);
/* ROTATION:FRAMES written from the handle. */
c3d_status c3d__write_rotation_frames(c3d_file *f);

/* ---- opening (file.c) ----------------------------------------------------- */

/* The open core on src with C3D_OPEN_PARAMS_ONLY added to opt's flags: the
 * handle behind a stream (stream.c).  src stays usable afterwards. */
c3d_status c3d__open_params(c3d_file **out, c3d_source *src, const c3d_open_options *opt,
                            c3d_error *err);

/* ---- the handle ---------------------------------------------------------- */

/* What a layout edit replaced, kept until it has fully succeeded (edit.c). */
typedef struct layout_undo {
    bool armed, points_saved, analog_saved;
    c3d_param_undo params;
    float *points, *residuals, *word4;
    uint8_t *cameras;
    float *analog_raw;
    double *analog_phys;
    unsigned derived; /* f->derived when the arrays were saved */
    uint64_t analog_samples;
    c3d_info info;
    size_t frame_bytes;
    bool rotations_saved;
    c3d_rotation_data rotations;
} layout_undo;

struct c3d_file {
    c3d_alloc al;
    unsigned flags;
    unsigned open_derived; /* c3d_open_options.derived: made by the decoding pass */
    uint64_t file_size;
    c3d_header header;
    c3d_processor processor;
    uint32_t parameter_blocks;

    c3d_vec groups;                          /* c3d_group */
    c3d_vec params;                          /* c3d_param */
    c3d_name_index param_index, group_index; /* by name (params.c) */

    /* resolved model */
    c3d_info info;
    uint64_t data_offset; /* byte offset of frame 1 */
    size_t frame_bytes;
    c3d_labels point_labels, point_descriptions;
    c3d_labels analog_labels, analog_descriptions, analog_units;
    char *point_units;
    double *analog_offset; /* per channel */
    double *analog_scale;  /* per channel */

    /* decoded data */
    float *points;
    float *residuals;
    uint8_t *cameras;
    float *word4;
    float *analog_raw;
    double *analog_phys;
    uint64_t analog_samples;
    /* derived arrays made (C3D_DERIVED_* bits): published with release
     * order after the array, read with acquire order (lazy.c) */
    atomic_uint derived;
    pthread_mutex_t derive_lock; /* taken only while an array is made */

    c3d_rotation_data rot;

    c3d_vec events;            /* c3d_event_item */
    c3d_vec diags;             /* c3d_diag_item */
    c3d_error last_error;      /* the outcome of the last edit (c3d_last_error) */
    char last_message[200];    /* its message */
    bool quiet;                /* drop diagnostics (model refresh after edits) */
    bool diag_oom;             /* a diagnostic could not be stored */
    bool inferred_unsigned;    /* offset-binary data without ANALOG:FORMAT */
    bool format_decided;       /* the inference above is made once, on open */
    uint64_t nonfinite_points; /* valid points with NaN/Inf coordinates */

    /* what a lossless save needs */
    bool has_original; /* opened from a file (not c3d_new) */
    c3d_processor orig_processor;
    c3d_storage orig_storage;
    double orig_scale;
    uint8_t *param_image; /* parameter section bytes as read */
    size_t param_image_len;
    size_t param_span; /* bytes the records really occupy */
    uint8_t *pre_data; /* file bytes [512, data_offset) */
    size_t pre_data_len;
    uint8_t *tail; /* bytes after the last frame */
    size_t tail_len;
    c3d_vec exceptions; /* c3d_exception */
    uint32_t next_seq;
    bool edited_params, edited_header, edited_layout, edited_data;
    double word4_scale; /* |POINT:SCALE| the word4 array was made with */
    layout_undo undo;
    uint64_t work; /* steps of the label lookups (c3d__work_done) */
};

/* Steps (list entries visited, comparisons, hash probes) the subject and
 * prefix lookups of kinds.c have taken on this handle: the tests of the
 * time bounds check it against the input's size. */
static inline uint64_t c3d__work_done(const c3d_file *f)
{
    return f->work;
}

/* Channel c's physical value of raw sample s: the one formula, left to
 * right in double; the analog_phys array holds exactly these values. */
static inline double c3d__physical_at(const c3d_file *f, uint64_t s, size_t c)
{
    double raw = f->analog_raw[s * f->info.analog_channels + c];
    return ((raw - f->analog_offset[c]) * f->analog_scale[c]) * f->info.gen_scale;
}

/* Case-insensitive ASCII comparison, and a hash (FNV-1a of the upper-cased
 * bytes) that agrees with it, for the label and list-entry hash sets. */
int c3d__strcaseeq(const char *a, const char *b);
uint64_t c3d__hash_nocase(const char *s);

#endif
