/*
 * libc3d — read C3D motion-capture files exactly.
 *
 * This is the only public header of the library and its authoritative
 * reference.  Conventions used throughout:
 *
 *  - Every fallible call returns a c3d_status (C3D_OK == 0).
 *  - A c3d_file handle owns every array and string it hands out; they stay
 *    valid until c3d_close().  Nothing is freed by the caller unless stated.
 *  - The library has no global or static mutable state.  Distinct handles may
 *    be used from distinct threads at the same time; one handle must not be
 *    used from two threads at once without the caller's own locking.
 *  - The library never prints.  Everything it tolerated in a file is listed
 *    as a diagnostic (c3d_diagnostic_count / c3d_diagnostic_at).
 *  - Indices are 0-based unless a name says otherwise ("frame number" is the
 *    file's own 1-based numbering, "channel" in CLI output is 1-based).  An
 *    index or range beyond what the file holds gives C3D_ERR_RANGE; a NULL
 *    or malformed argument C3D_ERR_INVALID_ARG.
 *
 * Units: point coordinates and residuals are in POINT:UNITS (normally mm);
 * analog physical values are in each channel's ANALOG:UNITS; times in seconds.
 */
#ifndef C3D_H
#define C3D_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What the shared library exports: the library is built with hidden
 * visibility and C3D_BUILDING_LIBRARY, so only the functions declared here
 * are in its dynamic symbol table. */
#if defined(C3D_BUILDING_LIBRARY) && defined(__GNUC__)
#define C3D_API __attribute__((visibility("default")))
#else
#define C3D_API
#endif

#define C3D_VERSION_MAJOR  1
#define C3D_VERSION_MINOR  1
#define C3D_VERSION_PATCH  0
#define C3D_VERSION_STRING "1.1.0"

/* ------------------------------------------------------------------------ */
/* Status codes and errors                                                  */
/* ------------------------------------------------------------------------ */

typedef enum c3d_status {
    C3D_OK = 0,
    C3D_ERR_INVALID_ARG,    /* NULL or out-of-range argument from the caller */
    C3D_ERR_IO,             /* the operating system or a callback failed      */
    C3D_ERR_NOMEM,          /* the allocator returned NULL                    */
    C3D_ERR_TOO_LARGE,      /* a size computed from the file overflows        */
    C3D_ERR_TRUNCATED,      /* the file ends inside a structure it needs      */
    C3D_ERR_NOT_C3D,        /* header key byte is not 0x50                    */
    C3D_ERR_BAD_PROCESSOR,  /* parameter processor byte is not 84, 85 or 86   */
    C3D_ERR_BAD_HEADER,     /* header fields that cannot be used              */
    C3D_ERR_BAD_PARAMETERS, /* parameter section that cannot be parsed        */
    C3D_ERR_BAD_DATA,       /* data section that cannot be located or decoded */
    C3D_ERR_NOT_FOUND,      /* no such parameter, group, point or channel     */
    C3D_ERR_TYPE,           /* parameter has a type the call cannot convert   */
    C3D_ERR_RANGE,          /* element index beyond the parameter's elements  */
    C3D_ERR_NO_DATA,        /* data arrays were not decoded (params-only open)*/
    C3D_ERR_EXISTS,         /* a group, parameter or label of that name exists */
    C3D_ERR_MANAGED,        /* parameter kept by the library; use its own call */
    C3D_ERR_ENCODE,         /* a value cannot be stored in the chosen encoding */
    C3D_ERR_UNSUPPORTED,    /* a documented feature this version cannot do  */
    C3D_ERR_INEXACT,        /* the change would lose information; not done  */
    C3D_ERR_LINKED,         /* the save target has other hard links         */
    C3D_STATUS_COUNT
} c3d_status;

/* A static English description of a status code; never NULL. */
C3D_API const char *c3d_strerror(c3d_status code);
/* The code's identifier without C3D_ / C3D_ERR_ ("OK", "TRUNCATED", ...);
 * "UNKNOWN" for other values.  Never NULL. */
C3D_API const char *c3d_status_name(c3d_status code);

/* Filled by a failed open: what went wrong and where. */
typedef struct c3d_error {
    c3d_status code;
    const char *message; /* static string, never NULL after a failed open */
    uint64_t offset;     /* byte offset in the file where the problem lies */
    char param[64];      /* "GROUP:PARAMETER" involved, or "" */
    /* errno of the system call that failed (C3D_ERR_IO from c3d_open_path or
     * c3d_save_path: ENOENT, EISDIR, EACCES, ...), 0 otherwise. */
    int sys_errno;
} c3d_error;

/* ------------------------------------------------------------------------ */
/* Allocator and I/O callbacks                                              */
/* ------------------------------------------------------------------------ */

/* A caller-supplied allocator.  All three functions must be set; ctx is
 * passed back unchanged.  realloc(ctx, NULL, n) must behave like malloc. */
typedef struct c3d_allocator {
    void *(*malloc)(void *ctx, size_t size);
    void *(*realloc)(void *ctx, void *ptr, size_t size);
    void (*free)(void *ctx, void *ptr);
    void *ctx;
} c3d_allocator;

/* Caller I/O for c3d_open_io.  read returns the number of bytes read (0 at
 * end of file) or a negative value on error; seek moves to an absolute byte
 * offset and returns 0 on success; size returns the total length or a
 * negative value on error. */
typedef struct c3d_io {
    int64_t (*read)(void *ctx, void *buf, size_t n);
    int (*seek)(void *ctx, uint64_t offset);
    int64_t (*size)(void *ctx);
    void *ctx;
} c3d_io;

enum c3d_open_flags {
    C3D_OPEN_PARAMS_ONLY = 1u << 0, /* read header and parameters, no data */
    /* Refuse anything that deviates from the spec: the first diagnostic a
     * lenient open would report becomes the error (its code mapped to a
     * status, its offset and a static message). */
    C3D_OPEN_STRICT = 1u << 1,
    /* With C3D_OPEN_PARAMS_ONLY (ignored otherwise, and by the stream
     * opens): the data section is also read through once, a chunk at a
     * time into buffers reused, for the diagnostics a full open finds in
     * its values (fourth words, non-finite coordinates) and the rotation
     * summary; no data array is kept, so memory does not grow with the
     * file (added in 1.1).  What c3dtool info uses. */
    C3D_OPEN_SCAN_DATA = 1u << 2
};

/* The initialiser of an options struct: its size set, the rest 0 (the
 * designated form keeps compilers' missing-initialiser warnings quiet). */
#ifdef __cplusplus
#define C3D__OPTIONS_INIT(type)                                                                    \
    {                                                                                              \
        sizeof(type)                                                                               \
    }
#else
#define C3D__OPTIONS_INIT(type)                                                                    \
    {                                                                                              \
        .size = sizeof(type)                                                                       \
    }
#endif

/* Options structs (c3d_open_options, c3d_new_options, c3d_save_options,
 * c3d_force_options, c3d_filter_options, c3d_fill_options,
 * c3d_gait_options) begin with their size, so that a later version can add
 * members at the end and still read a program built against this one.
 * Start from the struct's C3D_*_OPTIONS_INIT (every other member 0, the
 * documented default) and set what you need.  A struct whose size member
 * is not one the library knows is refused with C3D_ERR_INVALID_ARG; NULL
 * means every default. */
typedef struct c3d_open_options {
    size_t size;                    /* sizeof(c3d_open_options): C3D_OPEN_OPTIONS_INIT */
    const c3d_allocator *allocator; /* NULL: the C library's malloc family */
    unsigned flags;                 /* c3d_open_flags */
    /* Threads decoding the data section (0 and 1: the calling thread only;
     * no thread is created).  Large files only: a share under 1 MiB of data
     * per thread is not worth a thread.  The arrays are bit-identical
     * whatever the count.  The allocator is only called from the calling
     * thread; c3d_io callbacks are called from the decoding threads, one
     * call at a time. */
    unsigned threads;
    /* Derived arrays (c3d_derived bits) the open makes in its decoding
     * pass, as c3d_prepare would after it, but without a second pass over
     * the stored values (0: each on its getter's first call).  An array
     * that cannot be allocated fails the open with C3D_ERR_NOMEM.  Added
     * in 1.1: a struct of the 1.0 size (without it) is still read. */
    unsigned derived;
} c3d_open_options;
#define C3D_OPEN_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_open_options)

/* ------------------------------------------------------------------------ */
/* Opening and closing                                                      */
/* ------------------------------------------------------------------------ */

typedef struct c3d_file c3d_file;

/* The three doors share one core.  options and err may be NULL.  On success
 * *out is a new handle; on failure *out is NULL and err (if given) says why.
 * c3d_open_memory reads the buffer only during the call (the buffer is not
 * kept).  c3d_open_io uses the callbacks only during the call. */
C3D_API c3d_status c3d_open_path(c3d_file **out, const char *path, const c3d_open_options *options,
                                 c3d_error *err);
C3D_API c3d_status c3d_open_memory(c3d_file **out, const void *data, size_t size,
                                   const c3d_open_options *options, c3d_error *err);
C3D_API c3d_status c3d_open_io(c3d_file **out, const c3d_io *io, const c3d_open_options *options,
                               c3d_error *err);

/* Frees the handle and everything it owns.  c3d_close(NULL) does nothing. */
C3D_API void c3d_close(c3d_file *file);

/* A pool for opening many files one after another.  An open allocates the
 * decoded arrays (about twice the file's size for float files); the system
 * hands that memory out as zeroed pages, which costs about as much as the
 * decoding itself.  With c3d_open_options.allocator = c3d_pool_allocator(p)
 * the large blocks (1 MiB and more) a c3d_close frees are kept and given to
 * the next open that fits them (a block of n to 2n bytes for n); smaller
 * ones go to malloc.  At most max_bytes of free blocks are kept (0: 1 GiB;
 * the oldest go first).  One pool may serve handles on several threads.
 * c3d_pool_free releases the kept blocks; blocks of handles still open are
 * released when they close, the pool itself with the last of them. */
typedef struct c3d_pool c3d_pool;
typedef struct c3d_pool_stats {
    uint64_t reused;    /* large blocks handed out again              */
    uint64_t allocated; /* large blocks taken from the system         */
    size_t kept_blocks; /* free large blocks kept now                 */
    size_t kept_bytes;  /* ... and their bytes                        */
    size_t outstanding; /* blocks of any size handed out, not freed   */
} c3d_pool_stats;
C3D_API c3d_pool *c3d_pool_new(size_t max_bytes);                /* NULL: out of memory */
C3D_API const c3d_allocator *c3d_pool_allocator(c3d_pool *pool); /* NULL for NULL */
C3D_API void c3d_pool_info(c3d_pool *pool, c3d_pool_stats *out);
C3D_API void c3d_pool_free(c3d_pool *pool); /* NULL: nothing       */

/* ------------------------------------------------------------------------ */
/* File summary                                                             */
/* ------------------------------------------------------------------------ */

typedef enum c3d_processor {
    C3D_PROC_INTEL = 84, /* little-endian integers, IEEE floats          */
    C3D_PROC_DEC = 85,   /* little-endian integers, VAX F-floating floats */
    C3D_PROC_MIPS = 86   /* big-endian integers and IEEE floats           */
} c3d_processor;

typedef enum c3d_storage {
    C3D_STORAGE_INT = 1,  /* POINT:SCALE > 0: every data value is int16   */
    C3D_STORAGE_FLOAT = 2 /* POINT:SCALE < 0: every data value is float32 */
} c3d_storage;

typedef enum c3d_analog_format {
    C3D_ANALOG_SIGNED = 0,  /* two's complement samples (default)       */
    C3D_ANALOG_UNSIGNED = 1 /* ANALOG:FORMAT "UNSIGNED": offset binary   */
} c3d_analog_format;

/* What a reader needs to know, resolved from parameters (the master copy)
 * with the header as fallback.  Filled by c3d_file_info. */
typedef struct c3d_info {
    c3d_processor processor;
    c3d_storage storage;
    c3d_analog_format analog_format;
    uint32_t points;            /* POINT:USED                              */
    uint32_t analog_channels;   /* ANALOG:USED                             */
    uint32_t samples_per_frame; /* analog samples per channel per frame    */
    uint32_t frames;            /* frames decoded (what the file holds)    */
    uint32_t frames_declared;   /* frame count the parameters declare      */
    uint32_t first_frame;       /* file's own number of its first frame    */
    uint32_t last_frame;        /* first_frame + frames - 1 (or first - 1) */
    double point_rate;          /* Hz                                      */
    double analog_rate;         /* Hz                                      */
    double point_scale;         /* POINT:SCALE as stored (sign = storage)  */
    double gen_scale;           /* ANALOG:GEN_SCALE (1.0 when absent)      */
    uint32_t parameter_block;   /* 1-based first parameter block           */
    uint32_t parameter_blocks;  /* block count declared in the parameters  */
    uint32_t data_start;        /* 1-based first data block used           */
    uint32_t force_plates;      /* FORCE_PLATFORM:USED (0 when absent)     */
    uint32_t events;            /* header events + EVENT group events      */
    uint64_t file_size;         /* bytes                                   */
} c3d_info;

C3D_API c3d_status c3d_file_info(const c3d_file *file, c3d_info *info);

/* Names used by c3dtool and the bindings, for output and for parsing
 * options: "intel" "dec" "mips"; "integer" "float"; "signed" "unsigned";
 * "unknown" for any other value.  Never NULL. */
C3D_API const char *c3d_processor_name(c3d_processor processor);
C3D_API const char *c3d_storage_name(c3d_storage storage);
C3D_API const char *c3d_analog_format_name(c3d_analog_format format);

/* ------------------------------------------------------------------------ */
/* Header block (block 1), every field                                      */
/* ------------------------------------------------------------------------ */

#define C3D_HEADER_EVENTS 18

typedef struct c3d_header {
    uint8_t parameter_block;                 /* byte 0: first parameter block (1-based) */
    uint8_t key;                             /* byte 1: 0x50                            */
    uint16_t points;                         /* word 2                                  */
    uint16_t analog_words;                   /* word 3: channels x samples per frame    */
    uint16_t first_frame;                    /* word 4                                  */
    uint16_t last_frame;                     /* word 5                                  */
    uint16_t max_gap;                        /* word 6: max interpolation gap           */
    float scale;                             /* words 7-8: POINT:SCALE copy             */
    uint16_t data_start;                     /* word 9                                  */
    uint16_t analog_per_frame;               /* word 10: samples per channel per frame  */
    float frame_rate;                        /* words 11-12                             */
    uint16_t label_range_key;                /* word 148: 12345 if a label/range section*/
    uint16_t label_range_block;              /* word 149                                */
    uint16_t event_label_key;                /* word 150: 12345 = 4-character labels    */
    int16_t event_count;                     /* word 151: 0..18 in a valid file         */
    float event_times[C3D_HEADER_EVENTS];    /* words 153-188, seconds     */
    uint8_t event_status[C3D_HEADER_EVENTS]; /* words 189-197, 1 = shown   */
    char event_labels[C3D_HEADER_EVENTS][5]; /* words 199-234: the 4 bytes as
                                               * stored (spaces kept), NUL added */
    /* The block exactly as stored.  Reserved words (13-147, 152, 198,
     * 235-256) are kept here: bytes 24-293, 302-303, 394-395, 468-511. */
    uint8_t raw[512];
} c3d_header;

/* Pointer into the handle; never NULL for an open file. */
C3D_API const c3d_header *c3d_file_header(const c3d_file *file);

/* ------------------------------------------------------------------------ */
/* Parameter section                                                        */
/* ------------------------------------------------------------------------ */

typedef enum c3d_type {
    C3D_TYPE_CHAR = -1,
    C3D_TYPE_BYTE = 1,
    C3D_TYPE_INT16 = 2,
    C3D_TYPE_FLOAT = 4
} c3d_type;

#define C3D_MAX_DIMS 7

/* "char", "byte", "int16", "float"; "unknown" otherwise.  Never NULL. */
C3D_API const char *c3d_type_name(c3d_type type);

typedef struct c3d_group c3d_group;
typedef struct c3d_param c3d_param;

/* Groups and parameters in file order (all of them, known or not). */
C3D_API size_t c3d_group_count(const c3d_file *file);
C3D_API const c3d_group *c3d_group_at(const c3d_file *file, size_t index);
C3D_API size_t c3d_param_count(const c3d_file *file);
C3D_API const c3d_param *c3d_param_at(const c3d_file *file, size_t index);

/* Groups and parameters together in file order: record i is either a group
 * (*group set, *param NULL) or a parameter (the other way round). */
C3D_API size_t c3d_record_count(const c3d_file *file);
C3D_API c3d_status c3d_record_at(const c3d_file *file, size_t index, const c3d_group **group,
                                 const c3d_param **param);

/* Case-insensitive lookup.  "GROUP:PARAM" for parameters, "GROUP" for groups.
 * NULL when absent.  With duplicated groups the first match wins. */
C3D_API const c3d_param *c3d_find_param(const c3d_file *file, const char *name);
C3D_API const c3d_group *c3d_find_group(const c3d_file *file, const char *name);

C3D_API const char *c3d_group_name(const c3d_group *group);        /* as stored */
C3D_API const char *c3d_group_description(const c3d_group *group); /* "" if none */
C3D_API int c3d_group_id(const c3d_group *group);                  /* 1..127    */
C3D_API int c3d_group_locked(const c3d_group *group);
C3D_API uint64_t c3d_group_offset(const c3d_group *group); /* file byte */

C3D_API const char *c3d_param_name(const c3d_param *param); /* as stored */
/* Name of the owning group, "" when no group record has the parameter's id. */
C3D_API const char *c3d_param_group_name(const c3d_param *param);
C3D_API const char *c3d_param_description(const c3d_param *param);
C3D_API int c3d_param_group_id(const c3d_param *param); /* 1..127    */
C3D_API int c3d_param_locked(const c3d_param *param);
C3D_API uint64_t c3d_param_offset(const c3d_param *param); /* file byte */
C3D_API c3d_type c3d_param_type(const c3d_param *param);
C3D_API int c3d_param_ndims(const c3d_param *param);      /* 0..7      */
C3D_API int c3d_param_dim(const c3d_param *param, int i); /* 0 if i out of range */
/* Bytes of value data (|type| x product of dims). */
C3D_API size_t c3d_param_data_size(const c3d_param *param);

/* Elements: for char parameters, the strings (product of dims 2..D, or 1
 * when D <= 1; none when D >= 3 and the string length, dim 1, is 0: a
 * diagnostic says so); for other types, the numbers (product of all dims,
 * 1 for scalars). */
C3D_API size_t c3d_param_elements(const c3d_param *param);

/* Element i as a number.  Bytes read unsigned, int16 signed; use
 * c3d_param_uint for counts stored as int16 (read as uint16).
 * Char parameters return C3D_ERR_TYPE. */
C3D_API c3d_status c3d_param_double(const c3d_param *param, size_t i, double *out);
C3D_API c3d_status c3d_param_int(const c3d_param *param, size_t i, int32_t *out);
C3D_API c3d_status c3d_param_uint(const c3d_param *param, size_t i, uint32_t *out);

/* String i of a char parameter, trailing spaces and NULs removed,
 * NUL-terminated, owned by the handle.  NULL if not char or out of range. */
C3D_API const char *c3d_param_string(const c3d_param *param, size_t i);

/* Whole array copied out, converted: n is the capacity of out; the number
 * of elements copied is min(n, elements).  Returns C3D_ERR_TYPE for char. */
C3D_API c3d_status c3d_param_doubles(const c3d_param *param, double *out, size_t n);

/* Value bytes converted to host order: int16_t[], float[], uint8_t[] or
 * char[] (not NUL-terminated).  Length c3d_param_data_size(). */
C3D_API const void *c3d_param_data(const c3d_param *param);

/* ------------------------------------------------------------------------ */
/* Labels resolved across continuation parameters (LABELS, LABELS2, ...)    */
/* ------------------------------------------------------------------------ */

/* Never NULL for a valid index: a missing label is generated ("POINT12",
 * "ANALOG3", 1-based) and reported as a diagnostic.  NULL if out of range. */
C3D_API const char *c3d_point_label(const c3d_file *file, size_t point);
C3D_API const char *c3d_point_description(const c3d_file *file, size_t point);
C3D_API const char *c3d_analog_label(const c3d_file *file, size_t channel);
C3D_API const char *c3d_analog_description(const c3d_file *file, size_t channel);
C3D_API const char *c3d_analog_unit(const c3d_file *file, size_t channel); /* "" */

/* Index of a point / channel by label (case-insensitive, trimmed), or -1. */
C3D_API long c3d_point_index(const c3d_file *file, const char *label);
C3D_API long c3d_analog_index(const c3d_file *file, const char *label);
/* c3d_point_index (c3d_analog_index) in `file` of every point (channel)
 * label of `other`: out[i] for other's item i, i < min(cap, its count), -1
 * when file has no such label.  Time linear in both counts (file's labels
 * hashed), where a loop of c3d_point_index calls is quadratic. */
C3D_API c3d_status c3d_point_match(const c3d_file *file, const c3d_file *other, long *out,
                                   size_t cap);
C3D_API c3d_status c3d_analog_match(const c3d_file *file, const c3d_file *other, long *out,
                                    size_t cap);

/* ------------------------------------------------------------------------ */
/* Point kinds, their units, and subjects                                   */
/* ------------------------------------------------------------------------ */
/* Vicon and others store model outputs (joint angles, forces, moments,
 * powers, scalars) as points and name them in POINT:ANGLES, FORCES,
 * MOMENTS, POWERS and SCALARS (each with continuations NAME2, NAME3 ...);
 * POINT:TYPE_GROUPS, when present, lists (list parameter, type name)
 * pairs such as ("ANGLES", "ANGLE") and may add lists of other names.
 *
 * The rule: a point named in a list gets that list's kind (the type name
 * ANGLE, FORCE, MOMENT, POWER, SCALAR or MARKER; TYPE_GROUPS decides over
 * the standard meaning of a list name).  A point named in no list is a
 * marker: residuals and camera masks are per frame and do not decide, so
 * points a model computed as positions (joint centres, segment axes such
 * as PELO) stay markers, lengths in POINT:UNITS.  A point is "other" when
 * the only lists naming it have a type this library does not know, or
 * when lists of two different kinds name it (ambiguous).  An entry names
 * a point when it equals the label, or the label without its subject's
 * prefix (case-insensitive, like labels).
 *
 * Units: markers in POINT:UNITS; the others in POINT:<TYPE>_UNITS
 * (ANGLE_UNITS, FORCE_UNITS, MOMENT_UNITS, POWER_UNITS, SCALAR_UNITS);
 * "" when the parameter is absent.
 *
 * Subjects come from SUBJECTS:NAMES, LABEL_PREFIXES and USES_PREFIXES
 * (count: the NAMES entries, at most SUBJECTS:USED when present).  With
 * prefixes in use (USES_PREFIXES non-zero; when absent, any non-blank
 * prefix) a point belongs to the subject with the longest non-blank prefix
 * its label starts with and is longer than (case-insensitive); other
 * points belong to no subject.  Without prefixes every point belongs to
 * the only subject when there is exactly one, else to none.
 *
 * Everything is derived from the parameters on each call, so it always
 * agrees with them after edits.  c3d_point_kind and c3d_point_unit read
 * the lists for one point; c3d_point_kinds and c3d_points_of_kind answer
 * for every point in time linear in the points plus the list entries.
 * Returned strings belong to the handle and stay valid until the next
 * edit of the file.
 *
 * Edits keep the lists in step: c3d_set_point_label renames the point in
 * every kind list (in the form the entry had, full or without prefix);
 * c3d_remove_point removes its entries unless another point still answers
 * to them.  c3d_add_point gives a marker unless a list already names the
 * new label.  After C3D_ERR_NOMEM a list may hold one extra, stale entry,
 * never one less. */

typedef enum c3d_kind {
    C3D_KIND_ANY = -1,   /* c3d_points_of_kind: no filter on the kind   */
    C3D_KIND_MARKER = 0, /* positions in POINT:UNITS                    */
    C3D_KIND_ANGLE,
    C3D_KIND_FORCE,
    C3D_KIND_MOMENT,
    C3D_KIND_POWER,
    C3D_KIND_SCALAR,
    C3D_KIND_OTHER,
    C3D_KIND_COUNT
} c3d_kind;

/* "marker", "angle", "force", "moment", "power", "scalar", "other";
 * "unknown" for anything else.  Never NULL. */
C3D_API const char *c3d_kind_name(c3d_kind kind);
/* The inverse, case-insensitive; C3D_ERR_NOT_FOUND for other names. */
C3D_API c3d_status c3d_kind_from_name(const char *name, c3d_kind *out);

C3D_API c3d_status c3d_point_kind(const c3d_file *file, size_t point, c3d_kind *out);
/* The kinds of points [0, min(cap, points)). */
C3D_API c3d_status c3d_point_kinds(const c3d_file *file, c3d_kind *out, size_t cap);
/* Indices of the points of `kind` (C3D_KIND_ANY: all) belonging to
 * `subject` (a name, case-insensitive; NULL: any subject; "": points of no
 * subject), in file order.  *count receives how many match; the first
 * min(cap, *count) are written.  An unknown subject: C3D_ERR_NOT_FOUND. */
C3D_API c3d_status c3d_points_of_kind(const c3d_file *file, c3d_kind kind, const char *subject,
                                      uint32_t *out, size_t cap, size_t *count);

/* The point's units (see above); NULL when point is out of range. */
C3D_API const char *c3d_point_unit(const c3d_file *file, size_t point);
/* A kind's units parameter (C3D_KIND_OTHER: ""); NULL for a bad kind. */
C3D_API const char *c3d_kind_units(const c3d_file *file, c3d_kind kind);

C3D_API size_t c3d_subject_count(const c3d_file *file);
/* SUBJECTS:NAMES[s] / LABEL_PREFIXES[s] ("" when missing); NULL beyond. */
C3D_API const char *c3d_subject_name(const c3d_file *file, size_t subject);
C3D_API const char *c3d_subject_prefix(const c3d_file *file, size_t subject);
/* Index of a subject by name (case-insensitive), or -1. */
C3D_API long c3d_subject_index(const c3d_file *file, const char *name);
/* The point's subject, or -1 (none, or point out of range).  Time linear
 * in the subjects: for every point use c3d_point_subjects. */
C3D_API long c3d_point_subject(const c3d_file *file, size_t point);
/* The subjects of points [0, min(cap, points)) (-1: none) into subjects
 * and the lengths of their prefixes (what c3d_point_label_unprefixed
 * skips) into prefix_lengths; either may be NULL.  Time linear in the
 * points plus the subjects (a hash of the prefixes). */
C3D_API c3d_status c3d_point_subjects(const c3d_file *file, long *subjects, size_t *prefix_lengths,
                                      size_t cap);
/* The label without its subject's prefix (a pointer into the label; the
 * label itself when it has none); NULL when point is out of range. */
C3D_API const char *c3d_point_label_unprefixed(const c3d_file *file, size_t point);

/* Unit conversion.  Understood (case-insensitive, blanks trimmed):
 * lengths mm cm dm m in inch ft; forces N kN lbf; moments a force and a
 * length with or without a separator (Nmm, N.mm, N*mm, N mm, N-mm, N·mm,
 * Nm, kNm ...); powers W kW; any of these per the same denominator
 * ("Nmm/kg" -> "Nm/kg").  *factor multiplies values in `from` to give
 * values in `to`.  kind selects the table (C3D_KIND_MARKER: lengths);
 * angles, scalars and other points are never converted
 * (C3D_ERR_INVALID_ARG); a unit not understood, or different
 * denominators, give C3D_ERR_UNSUPPORTED. */
C3D_API c3d_status c3d_unit_factor(c3d_kind kind, const char *from, const char *to, double *factor);

/* Target units for converted copies: NULL or "" keeps a quantity as
 * stored.  Angles, scalars and other points are always kept. */
typedef struct c3d_unit_target {
    const char *length; /* markers (from POINT:UNITS) and residuals      */
    const char *force;  /* force points (from POINT:FORCE_UNITS)         */
    const char *moment; /* moment points (from POINT:MOMENT_UNITS)       */
    const char *power;  /* power points (from POINT:POWER_UNITS)         */
} c3d_unit_target;

/* The factor c3d_copy_points_converted applies to one point (1 when kept).
 * A target not understood: C3D_ERR_INVALID_ARG; the file's unit missing or
 * not convertible to it: C3D_ERR_UNSUPPORTED; err (may be NULL) names the
 * units parameter. */
C3D_API c3d_status c3d_point_factor(const c3d_file *file, size_t point, const c3d_unit_target *to,
                                    double *factor, c3d_error *err);
/* c3d_copy_points with each point's coordinates multiplied by its factor
 * (NaN stays NaN) and residuals >= 0 by the length factor (residuals are
 * lengths in POINT:UNITS for every kind; -1 stays).  Only the kinds of
 * the selected points need convertible units; on failure nothing is
 * written. */
C3D_API c3d_status c3d_copy_points_converted(const c3d_file *file, uint32_t first_index,
                                             uint32_t nframes, const uint32_t *points,
                                             size_t npoints, const c3d_unit_target *to,
                                             float *out_xyz, float *out_residual, c3d_error *err);

/* ------------------------------------------------------------------------ */
/* Events: header events and the EVENT group behind one list                */
/* ------------------------------------------------------------------------ */

typedef enum c3d_event_source {
    C3D_EVENT_HEADER = 0,   /* header block words 150-234     */
    C3D_EVENT_PARAMETER = 1 /* EVENT group parameters         */
} c3d_event_source;

typedef struct c3d_event {
    c3d_event_source source;
    const char *label;   /* never NULL ("" if none) */
    const char *context; /* EVENT:CONTEXTS, "" for header events */
    const char *description;
    const char *subject;
    double time; /* seconds: header time, or 60*min + s */
    /* Frame number in the file's own numbering.  Header event times count
     * from the first stored frame (first_frame + round(t*rate)); EVENT group
     * times are capture-absolute (round(t*rate) + 1). */
    int64_t frame;
    int32_t icon_id; /* EVENT:ICON_IDS, 0 if none */
    int status;      /* header display flag byte; 1 for EVENT group */
} c3d_event;

/* "header", "parameter"; "unknown" otherwise.  Never NULL. */
C3D_API const char *c3d_event_source_name(c3d_event_source source);

C3D_API size_t c3d_event_count(const c3d_file *file);
/* Strings in *out are owned by the handle. */
C3D_API c3d_status c3d_event_at(const c3d_file *file, size_t index, c3d_event *out);

/* ------------------------------------------------------------------------ */
/* One time base for frames, samples and events                             */
/* ------------------------------------------------------------------------ */

typedef enum c3d_time_base {
    /* capture time: the frame numbered n is at (n - 1) / POINT:RATE, the base
     * of EVENT:TIMES, so an event's time finds its frame in any output */
    C3D_TIME_CAPTURE = 0,
    /* trial time: seconds from the file's first frame */
    C3D_TIME_TRIAL = 1
} c3d_time_base;

/* The time of the file's first frame (frame index 0, analog sample 0) in
 * that base: (first_frame - 1) / POINT:RATE in capture time, 0 in trial
 * time; NaN when POINT:RATE is not positive (or file is NULL).  Frame
 * index i is at origin + i / point_rate, analog sample s (counted from 0
 * over the file) at origin + s / analog_rate. */
C3D_API double c3d_time_origin(const c3d_file *file, c3d_time_base base);
/* An event's time in that base: EVENT group times are capture times,
 * header event times count from the first frame; NaN for NULL
 * arguments or a point rate that is not positive. */
C3D_API double c3d_event_time(const c3d_file *file, const c3d_event *event, c3d_time_base base);

/* ------------------------------------------------------------------------ */
/* Diagnostics: everything the reader tolerated                             */
/* ------------------------------------------------------------------------ */

typedef enum c3d_diagnostic_code {
    C3D_DIAG_HEADER_MISMATCH = 1, /* header copy disagrees with parameter  */
    C3D_DIAG_PARAM_BLOCKS,        /* records beyond the declared block count */
    C3D_DIAG_PARAM_RECORD,        /* a malformed record was skipped/stopped */
    C3D_DIAG_PARAM_ORPHAN,        /* parameter whose group id has no group */
    C3D_DIAG_MISSING_PARAM,       /* required parameter missing, header used */
    C3D_DIAG_BAD_VALUE,           /* parameter value unusable, fallback used */
    C3D_DIAG_TRUNCATED_DATA,      /* data section shorter than the count   */
    C3D_DIAG_LABEL_GENERATED,     /* missing or blank label replaced       */
    C3D_DIAG_EVENTS,              /* header or EVENT group events anomaly  */
    C3D_DIAG_DATA_VALUE,          /* non-finite or odd values in the data  */
    C3D_DIAG_DUPLICATE            /* duplicate group, parameter or label   */
} c3d_diagnostic_code;

typedef struct c3d_diagnostic {
    c3d_diagnostic_code code;
    uint64_t offset;     /* file byte offset concerned */
    const char *message; /* owned by the handle, one line, no newline */
} c3d_diagnostic;

/* Stable upper-case name of a code ("HEADER_MISMATCH"); never NULL. */
C3D_API const char *c3d_diagnostic_name(c3d_diagnostic_code code);

C3D_API size_t c3d_diagnostic_count(const c3d_file *file);
C3D_API c3d_status c3d_diagnostic_at(const c3d_file *file, size_t index, c3d_diagnostic *out);
/* Index of the diagnostic that matters most to a reader of the data, the
 * one a one-line warning should name: missing frames (TRUNCATED_DATA)
 * first, then DATA_VALUE, LABEL_GENERATED, MISSING_PARAM, BAD_VALUE,
 * HEADER_MISMATCH, EVENTS, PARAM_RECORD, DUPLICATE, PARAM_BLOCKS,
 * PARAM_ORPHAN; the first in file order among equals.
 * c3d_diagnostic_count(file) when there is none (0 for NULL). */
C3D_API size_t c3d_diagnostic_principal(const c3d_file *file);

/* ------------------------------------------------------------------------ */
/* Data arrays, owned by the handle, contiguous                             */
/* ------------------------------------------------------------------------ */
/* NULL when the file has no such data (0 frames, 0 points, 0 channels) or
 * was opened with C3D_OPEN_PARAMS_ONLY.
 *
 * An open decodes the stored values once: points (xyz), the fourth words
 * and the raw analog samples.  The arrays derived from them (residuals,
 * camera masks, physical analog values) are computed on the first call of
 * their getter, once: any number of threads may call getters on one shared
 * handle at once (no lock after the first call).  A derived getter returns
 * NULL also when that first computation cannot allocate its array; the
 * handle stays usable, and c3d_prepare computes them up front with a
 * c3d_error instead.  Edits keep computed derived arrays up to date; a
 * layout edit (points, channels, frames) replaces every array. */

/* Derived arrays, for c3d_prepare. */
typedef enum c3d_derived {
    C3D_DERIVED_RESIDUALS = 1u << 0,       /* c3d_residuals            */
    C3D_DERIVED_CAMERAS = 1u << 1,         /* c3d_cameras              */
    C3D_DERIVED_ANALOG_PHYSICAL = 1u << 2, /* c3d_analog_physical      */
    C3D_DERIVED_ALL = (1u << 3) - 1u
} c3d_derived;

/* Computes the derived arrays of the mask what (c3d_derived bits) that are
 * not computed yet.  C3D_ERR_NOMEM (err filled) leaves the handle as it
 * was; C3D_ERR_INVALID_ARG for a NULL handle or unknown bits.  Thread-safe
 * like the getters. */
C3D_API c3d_status c3d_prepare(const c3d_file *file, unsigned what, c3d_error *err);

/* float[frames][points][3]; invalid points are NaN. */
C3D_API const float *c3d_points(const c3d_file *file);
/* float[frames][points]; residual in POINT:UNITS, -1 for invalid points
 * and for points whose coordinates are NaN or infinite (derived). */
C3D_API const float *c3d_residuals(const c3d_file *file);
/* uint8[frames][points]; bit k = camera k+1 (7 cameras), 0 for invalid
 * (derived, as residuals). */
C3D_API const uint8_t *c3d_cameras(const c3d_file *file);
/* float[frames][points]; the fourth word exactly as stored: the int16 value
 * in integer files, the float value in float files (e.g. 65535.0, -1.0). */
C3D_API const float *c3d_point_word4(const c3d_file *file);

/* Total analog samples per channel = frames x samples_per_frame. */
C3D_API uint64_t c3d_analog_samples(const c3d_file *file);
/* float[samples][channels]: the samples as stored (int16, uint16 for
 * UNSIGNED data, or float), exactly representable in float. */
C3D_API const float *c3d_analog_raw(const c3d_file *file);
/* double[samples][channels]: (raw - OFFSET[c]) * SCALE[c] * GEN_SCALE
 * (derived). */
C3D_API const double *c3d_analog_physical(const c3d_file *file);

/* Copy-out for a range of frames and a subset of points (points == NULL:
 * all points, npoints ignored).  out_xyz holds nframes*npoints*3 floats,
 * out_residual nframes*npoints (either may be NULL). */
C3D_API c3d_status c3d_copy_points(const c3d_file *file, uint32_t first_index, uint32_t nframes,
                                   const uint32_t *points, size_t npoints, float *out_xyz,
                                   float *out_residual);

/* Copy-out of analog samples [first_sample, first_sample+nsamples) for a
 * subset of channels (channels == NULL: all).  out has nsamples*nchannels. */
C3D_API c3d_status c3d_copy_analog_physical(const c3d_file *file, uint64_t first_sample,
                                            uint64_t nsamples, const uint32_t *channels,
                                            size_t nchannels, double *out);
C3D_API c3d_status c3d_copy_analog_raw(const c3d_file *file, uint64_t first_sample,
                                       uint64_t nsamples, const uint32_t *channels,
                                       size_t nchannels, float *out);

/* ------------------------------------------------------------------------ */
/* Rotations: 6-DOF segment poses (ROTATION group, C-Motion 2019)           */
/* ------------------------------------------------------------------------ */
/* Per rotation frame and segment a 4x4 local-to-lab transform, stored
 * column-major (m[0..3] = first column; m[12], m[13], m[14] = translation),
 * and one reliability value.  Always float in the file, in its own block
 * at ROTATION:DATA_START.  A pose is valid when its reliability is >= 0 and
 * its 16 values are finite (writers mark missing poses with reliability
 * -1, ezc3d also with NaN values).  Nothing is read with
 * C3D_OPEN_PARAMS_ONLY; a block the file cannot hold is a diagnostic
 * (strict open: the error).  Saves keep the block consistent with the
 * point data: it follows the point/analog data, and ROTATION:USED, FRAMES,
 * RATE, RATIO and DATA_START are written from what the handle holds. */

C3D_API size_t c3d_rotation_count(const c3d_file *file);    /* segments (0: none) */
C3D_API uint32_t c3d_rotation_frames(const c3d_file *file); /* rotation frames    */
C3D_API double c3d_rotation_rate(const c3d_file *file);     /* Hz                 */
C3D_API uint32_t c3d_rotation_ratio(const c3d_file *file);  /* RATE / POINT:RATE  */
/* ROTATION:LABELS (+LABELS2...) entry i; "" when missing, NULL beyond. */
C3D_API const char *c3d_rotation_label(const c3d_file *file, size_t segment);
/* float[frames][segments][16] column-major; NULL without rotations. */
C3D_API const float *c3d_rotations(const c3d_file *file);
/* float[frames][segments]; NULL without rotations. */
C3D_API const float *c3d_rotation_reliability(const c3d_file *file);
/* 1 when the pose is valid, 0 when invalid or out of range. */
C3D_API int c3d_rotation_valid(const c3d_file *file, uint32_t frame, size_t segment);
/* Copy-out of rotation frames [first, first+nframes) and segments
 * [seg0, seg0+nseg): out_poses holds nframes*nseg*16 floats, out_reliability
 * nframes*nseg (either may be NULL). */
C3D_API c3d_status c3d_copy_rotations(const c3d_file *file, uint32_t first, uint32_t nframes,
                                      size_t seg0, size_t nseg, float *out_poses,
                                      float *out_reliability);
/* Replaces the rotations: nseg labels (unique, 1..255 characters), frames
 * rotation frames at rate Hz (rate / POINT:RATE must be a whole number, the
 * RATIO), poses[frames][nseg][16] column-major, reliability[frames][nseg]
 * (NULL: 0 for poses with finite values, -1 otherwise).  nseg 0 removes
 * them.  On failure the handle is unchanged. */
C3D_API c3d_status c3d_set_rotations(c3d_file *file, const char *const *labels, size_t nseg,
                                     uint32_t frames, double rate, const float *poses,
                                     const float *reliability);
/* Removes the rotations and the ROTATION group. */
C3D_API c3d_status c3d_remove_rotations(c3d_file *file);

/* ------------------------------------------------------------------------ */
/* Analog scaling                                                           */
/* ------------------------------------------------------------------------ */
/* Raw samples are what the ADC recorded; physical values are
 * ((raw - OFFSET[c]) * SCALE[c]) * GEN_SCALE.  The calls below keep the two
 * apart: none of them changes physical values unless the caller chose a
 * mode that says so. */

typedef struct c3d_channel_scaling {
    double offset;            /* ANALOG:OFFSET[c] (unsigned for UNSIGNED data) */
    double scale;             /* ANALOG:SCALE[c]                              */
    double gen_scale;         /* ANALOG:GEN_SCALE                             */
    double factor;            /* scale * gen_scale: physical units per count  */
    const char *label;        /* owned by the handle                          */
    const char *unit;         /* ANALOG:UNITS[c], "" if none                  */
    int bits;                 /* ANALOG:BITS, 0 when absent                   */
    c3d_analog_format format; /* as used for reading                          */
    int format_declared;      /* ANALOG:FORMAT present (else default/inferred)*/
} c3d_channel_scaling;

C3D_API c3d_status c3d_analog_scaling(const c3d_file *file, size_t channel,
                                      c3d_channel_scaling *out);

/* Physical values as float, same selection rules as c3d_copy_analog_physical. */
C3D_API c3d_status c3d_copy_analog_physical_f32(const c3d_file *file, uint64_t first_sample,
                                                uint64_t nsamples, const uint32_t *channels,
                                                size_t nchannels, float *out);

typedef enum c3d_scale_mode {
    C3D_SCALE_KEEP_PHYSICAL = 1, /* compensate so every physical value stays  */
    C3D_SCALE_RESCALE = 2        /* raw samples kept, physical values change  */
} c3d_scale_mode;

/* GEN_SCALE: KEEP_PHYSICAL sets SCALE[c] = SCALE[c] * old / new for every
 * channel (of the float neighbours, the one that keeps the most values
 * bit-identical); *inexact (may be NULL) receives the number of channels for
 * which some physical value is not bit-identical afterwards (0 = exact;
 * always 0 for power-of-two ratios).  Values that change stay within 2^-22
 * relative (SCALE is a float).  RESCALE leaves SCALE and the raw samples
 * alone: physical values change by new / old. */
C3D_API c3d_status c3d_set_gen_scale(c3d_file *file, double gen_scale, c3d_scale_mode mode,
                                     size_t *inexact);
/* One channel's SCALE / OFFSET.  KEEP_PHYSICAL re-expresses the raw samples
 * (raw' = offset' + (raw - offset) * scale / scale'); in integer storage
 * this must give integers in range or the call fails with C3D_ERR_INEXACT
 * and changes nothing.  *inexact counts samples not bit-identical. */
C3D_API c3d_status c3d_set_channel_scale(c3d_file *file, size_t channel, double scale,
                                         c3d_scale_mode mode, size_t *inexact);
C3D_API c3d_status c3d_set_channel_offset(c3d_file *file, size_t channel, double offset,
                                          c3d_scale_mode mode, size_t *inexact);

/* Integer analog: per channel the OFFSET and SCALE that hold the current
 * physical values in 16-bit counts with no clipping and the least loss. */
typedef struct c3d_int_analog {
    double offset;    /* new ANALOG:OFFSET                            */
    double scale;     /* new ANALOG:SCALE (GEN_SCALE kept)            */
    double max_error; /* largest |physical change|, channel units     */
    int exact;        /* every physical value kept to the last bit    */
} c3d_int_analog;

/* out has one entry per channel. */
C3D_API c3d_status c3d_plan_int_analog(const c3d_file *file, c3d_int_analog *out);
/* Applies the plan: raw samples become the integers, OFFSET/SCALE the
 * plan's.  Refused with C3D_ERR_INEXACT (nothing changed) when a channel
 * would lose more than max_error physical units (0: only exact plans). */
C3D_API c3d_status c3d_make_int_analog(c3d_file *file, double max_error, c3d_error *err);

/* Audit of a file's analog scaling. */
typedef enum c3d_audit_code {
    C3D_AUDIT_PRESCALED = 1,     /* GEN_SCALE and every SCALE 1.0 in float data */
    C3D_AUDIT_ADC_GRID,          /* samples lie on a quantisation grid          */
    C3D_AUDIT_RAW_RECOVERABLE,   /* raw integers can be rebuilt exactly         */
    C3D_AUDIT_GEN_SCALE_KNOWN,   /* GEN_SCALE matches a known ADC               */
    C3D_AUDIT_IMPLAUSIBLE_SCALE, /* factor implies a range beyond any ADC      */
    C3D_AUDIT_BITS_MISSING,      /* ANALOG:BITS absent                          */
    C3D_AUDIT_BITS_EXCEEDED,     /* samples beyond 2^BITS                       */
    C3D_AUDIT_UNSIGNED_OFFSETS,  /* offsets say unsigned, FORMAT does not       */
    C3D_AUDIT_OFFSET_RANGE,      /* OFFSET outside the ADC range                */
    C3D_AUDIT_CLIPPED,           /* runs of samples at the ADC rails            */
    C3D_AUDIT_DEAD_CHANNEL,      /* constant, or noise with no sensor           */
    C3D_AUDIT_SCALE_ZERO,        /* SCALE 0: every physical value is 0          */
    C3D_AUDIT_NON_FINITE,        /* NaN or infinite samples or factors          */
    C3D_AUDIT_SHORT_SCALE_LIST,  /* fewer SCALE/OFFSET values than ANALOG:USED  */
    C3D_AUDIT_CODE_COUNT
} c3d_audit_code;

#define C3D_AUDIT_MAX_VALUES 4

typedef struct c3d_finding {
    c3d_audit_code code;
    long channel; /* 0-based, -1 for the whole file        */
    char message[200];
    size_t nvalues;
    const char *value_names[C3D_AUDIT_MAX_VALUES]; /* static strings         */
    double values[C3D_AUDIT_MAX_VALUES];
} c3d_finding;

/* "PRESCALED", "ADC_GRID", ... ; never NULL. */
C3D_API const char *c3d_audit_name(c3d_audit_code code);
/* *out is allocated with the file's allocator (release with c3d_free). */
C3D_API c3d_status c3d_audit(const c3d_file *file, c3d_finding **out, size_t *count);
/* Pre-scaled float data whose audit says RAW_RECOVERABLE become raw counts
 * with the recovered OFFSET/SCALE (physical values unchanged to the last
 * bit); *channels (may be NULL) receives how many channels were rebuilt. */
C3D_API c3d_status c3d_reconstruct_raw(c3d_file *file, size_t *channels);

/* ------------------------------------------------------------------------ */
/* Force platforms                                                          */
/* ------------------------------------------------------------------------ */
/* Outputs are in the lab frame.  force is the ground reaction: the force the
 * plate exerts on the subject (upward while standing on a level plate).
 * Lengths in POINT:UNITS, forces in N, moments in N x POINT:UNITS; with
 * C3D_FORCES_SI lengths in m and moments in N m.  Each plate type's
 * formulas and sign conventions are documented in docs/forces.md. */

#define C3D_PLATE_MAX_CHANNELS 12

typedef struct c3d_plate {
    int type;                                  /* FORCE_PLATFORM:TYPE                 */
    uint32_t nchannels;                        /* outputs of this type (6, 8 or 12)   */
    uint32_t channels[C3D_PLATE_MAX_CHANNELS]; /* 0-based analog channels     */
    double corners[4][3];                      /* lab, POINT:UNITS (CORNERS order)    */
    double origin[3];                          /* plate frame, after sign repair      */
    int origin_repaired;                       /* stored ORIGIN z was > 0: negated    */
    uint32_t cal_size;                         /* n of the n x n CAL_MATRIX, 0: none  */
    double cal_matrix[C3D_PLATE_MAX_CHANNELS * C3D_PLATE_MAX_CHANNELS]; /* row-major */
    uint32_t zero[2];  /* baseline frames (ZERO); 0,0: none   */
    double centre[3];  /* lab: centre of the working surface  */
    double axes[3][3]; /* axes[k]: plate axis k in lab, unit  */
} c3d_plate;

/* FORCE_PLATFORM:USED (0 when absent). */
C3D_API size_t c3d_plate_count(const c3d_file *file);
/* Model of plate i.  Missing or inconsistent parameters (channel numbers
 * beyond ANALOG:USED, wrong dimensions) fail with C3D_ERR_BAD_PARAMETERS
 * naming the parameter in err; a type without a confirmed definition with
 * C3D_ERR_UNSUPPORTED ("plate type N is not supported").  The error is
 * that plate's own: the other plates of the file are unaffected.  Two
 * repairs, each listed as a diagnostic at open: a CHANNEL with fewer rows
 * than a type needs, where the plates' outputs laid end to end fit
 * ANALOG:USED and the channel labels name the plates in that order, is
 * read as that layout; types 3, 6, 7 use |ORIGIN x| and |ORIGIN y|. */
C3D_API c3d_status c3d_plate_at(const c3d_file *file, size_t plate, c3d_plate *out, c3d_error *err);

enum c3d_force_flags {
    C3D_FORCES_SI = 1u << 0,          /* metres and N m                      */
    C3D_FORCES_NO_BASELINE = 1u << 1, /* ignore FORCE_PLATFORM:ZERO          */
    C3D_FORCES_POINT_RATE = 1u << 2   /* average the analog samples per frame */
};

/* Where a plate's baseline comes from (c3d_force_options.zero); none of
 * them edits the file.  C3D_FORCES_NO_BASELINE overrides all three. */
enum c3d_zero_source {
    C3D_ZERO_FILE = 0, /* FORCE_PLATFORM:ZERO; none when absent, 0,0 or n,0 */
    C3D_ZERO_FRAMES,   /* frame indices zero_frames[0]..zero_frames[1] (0-based, inclusive) */
    C3D_ZERO_AUTO      /* the quietest unloaded window of >= 0.1 s (docs/forces.md) */
};

typedef struct c3d_force_options {
    size_t size;             /* sizeof(c3d_force_options): C3D_FORCE_OPTIONS_INIT */
    unsigned flags;          /* c3d_force_flags */
    double cop_threshold;    /* N; |normal force| below it: CoP and free moment NaN; 0: 10 N */
    int zero;                /* c3d_zero_source; 0 (zeroed struct): FORCE_PLATFORM:ZERO */
    uint64_t zero_frames[2]; /* C3D_ZERO_FRAMES: first and last frame index */
} c3d_force_options;
#define C3D_FORCE_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_force_options)

typedef struct c3d_force_sample {
    double force[3];      /* N                                          */
    double moment[3];     /* about the plate origin (lab axes)          */
    double moment_lab[3]; /* about the lab origin                       */
    double cop[3];        /* centre of pressure on the surface; NaN if unloaded */
    double free_moment;   /* about the plate normal through the CoP     */
} c3d_force_sample;

/* Samples [first, first + n) of plate i: analog samples, or frames with
 * C3D_FORCES_POINT_RATE.  options may be NULL. */
C3D_API c3d_status c3d_plate_forces(const c3d_file *file, size_t plate,
                                    const c3d_force_options *options, uint64_t first, uint64_t n,
                                    c3d_force_sample *out, c3d_error *err);

/* The baseline window of a plate (c3d_plate_baseline). */
typedef struct c3d_plate_zero {
    int has_window;      /* 0: no baseline is removed (frames and force unset) */
    uint64_t frames[2];  /* first and last frame index of the window (0-based) */
    double force[3];     /* lab, N: mean plate force over the window, no baseline */
    double normal_force; /* its component along the outward normal, N */
} c3d_plate_zero;

/* The window whose mean c3d_plate_forces removes from plate i with these
 * options (options->zero; NULL: FORCE_PLATFORM:ZERO) and what the plate
 * reads there before any baseline: with C3D_ZERO_AUTO the window chosen,
 * so a caller can report it; with C3D_ZERO_AUTO on a file without ZERO, a
 * plate that reads more than the threshold unloaded.  Errors as
 * c3d_plate_forces (C3D_ERR_RANGE for zero_frames beyond the data,
 * C3D_ERR_NO_DATA without analog samples or for a trial shorter than the
 * 0.1 s auto window, C3D_ERR_NOT_FOUND for a plate loaded throughout).
 * C3D_ZERO_AUTO searches the whole trial on every call: for many calls
 * pass the window found here as C3D_ZERO_FRAMES. */
C3D_API c3d_status c3d_plate_baseline(const c3d_file *file, size_t plate,
                                      const c3d_force_options *options, c3d_plate_zero *out,
                                      c3d_error *err);

/* ------------------------------------------------------------------------ */
/* Creating and editing                                                     */
/* ------------------------------------------------------------------------ */
/* Parameters are the master copy: every edit below updates the parameters
 * it concerns at once (POINT:USED, LABELS, LABELS2..., EVENT:*), so lookups
 * and c3d_file_info always agree with what a save will write.  Parameters
 * that describe the layout (POINT:USED, FRAMES, DATA_START, SCALE,
 * LONG_FRAMES, ANALOG:USED, TRIAL:ACTUAL_START_FIELD/END_FIELD) change only
 * through the calls that change the layout; c3d_set_param refuses them with
 * C3D_ERR_MANAGED.  Lock flags are kept and are the caller's to respect. */

typedef struct c3d_new_options {
    size_t size;                    /* sizeof(c3d_new_options): C3D_NEW_OPTIONS_INIT */
    const c3d_allocator *allocator; /* NULL: the C library's              */
    c3d_processor processor;        /* 0: Intel                           */
    c3d_storage storage;            /* 0: float                           */
    double point_rate;              /* Hz, > 0                            */
    uint32_t samples_per_frame;     /* analog samples per channel per frame */
    double gen_scale;               /* 0: 1.0                             */
    const char *point_units;        /* NULL: "mm"                         */
} c3d_new_options;
#define C3D_NEW_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_new_options)

/* A file with no points, channels or frames and the minimum parameter set
 * (POINT, ANALOG, FORCE_PLATFORM groups). */
C3D_API c3d_status c3d_new(c3d_file **out, const c3d_new_options *options, c3d_error *err);

/* Why the last edit of the file failed: every call below that changes a
 * handle (those with a non-const c3d_file and no c3d_error argument) keeps
 * its outcome here, code C3D_OK when it succeeded (or before any edit);
 * message names the call and the parameter, param the parameter.  Valid
 * until the next edit or c3d_close; NULL for NULL.  Calls that only read a
 * handle keep nothing (many threads may read one handle at once): their
 * status is the whole answer (RANGE, INVALID_ARG, NO_DATA, TYPE, ...). */
C3D_API const c3d_error *c3d_last_error(const c3d_file *file);

/* Groups and parameters.  Names are "GROUP" / "GROUP:PARAM", 7-bit, stored
 * in upper case; a missing group is created by c3d_set_param. */
C3D_API c3d_status c3d_add_group(c3d_file *file, const char *name, const char *description);
C3D_API c3d_status c3d_remove_group(c3d_file *file, const char *name); /* and its parameters */
/* data: host-order values like c3d_param_data (int16_t, float, uint8_t,
 * char), |type| x product(dims) bytes.  description NULL keeps the old one. */
C3D_API c3d_status c3d_set_param(c3d_file *file, const char *name, c3d_type type, int ndims,
                                 const int *dims, const void *data, const char *description);
/* One-dimensional numbers (a scalar when n == 1), converted to `type`
 * (byte, int16 or float); C3D_ERR_ENCODE when a value does not fit,
 * C3D_ERR_RANGE for more than 255 values (array dimensions are bytes). */
C3D_API c3d_status c3d_set_param_numbers(c3d_file *file, const char *name, c3d_type type,
                                         const double *values, size_t n);
/* n strings as char (longest length, n); one string as char (length).
 * At most 255 strings of at most 255 characters, else C3D_ERR_RANGE. */
C3D_API c3d_status c3d_set_param_strings(c3d_file *file, const char *name,
                                         const char *const *strings, size_t n);
C3D_API c3d_status c3d_set_param_string(c3d_file *file, const char *name, const char *s);
C3D_API c3d_status c3d_remove_param(c3d_file *file, const char *name);
/* name is "GROUP" or "GROUP:PARAM". */
C3D_API c3d_status c3d_set_locked(c3d_file *file, const char *name, int locked);
C3D_API c3d_status c3d_set_description(c3d_file *file, const char *name, const char *description);

/* Points and channels. */
C3D_API c3d_status c3d_set_point_label(c3d_file *file, size_t point, const char *label);
C3D_API c3d_status c3d_set_point_description(c3d_file *file, size_t point, const char *text);
C3D_API c3d_status c3d_set_analog_label(c3d_file *file, size_t channel, const char *label);
C3D_API c3d_status c3d_set_analog_description(c3d_file *file, size_t channel, const char *text);
C3D_API c3d_status c3d_set_analog_unit(c3d_file *file, size_t channel, const char *unit);
/* A new point, invalid in every frame; *index (may be NULL) gets its index. */
C3D_API c3d_status c3d_add_point(c3d_file *file, const char *label, const char *description,
                                 size_t *index);
C3D_API c3d_status c3d_remove_point(c3d_file *file, size_t point);
/* A new channel, raw samples 0, with its OFFSET and SCALE. */
C3D_API c3d_status c3d_add_analog(c3d_file *file, const char *label, const char *description,
                                  const char *unit, double offset, double scale, size_t *index);
C3D_API c3d_status c3d_remove_analog(c3d_file *file, size_t channel);

/* Frames.  c3d_set_frame_count grows (new frames: invalid points, analog 0)
 * or shrinks the data; c3d_cut_frames keeps frame indices
 * [first_index, first_index + nframes) and renumbers the first frame. */
C3D_API c3d_status c3d_set_frame_count(c3d_file *file, uint32_t nframes);
/* first_frame >= 1 (frame numbers start at 1), else C3D_ERR_INVALID_ARG. */
C3D_API c3d_status c3d_set_first_frame(c3d_file *file, uint32_t first_frame);
C3D_API c3d_status c3d_cut_frames(c3d_file *file, uint32_t first_index, uint32_t nframes);
/* Point rate and analog samples per frame; the samples per frame change
 * only while the file has no analog samples. */
C3D_API c3d_status c3d_set_rates(c3d_file *file, double point_rate, uint32_t samples_per_frame);

/* Replace data.  Same selection rules as the copy-out calls.  NaN in any of
 * x, y, z marks the point invalid; residual NULL means 0 (valid points),
 * cameras NULL means 0. */
C3D_API c3d_status c3d_set_point_data(c3d_file *file, uint32_t first_index, uint32_t nframes,
                                      const uint32_t *points, size_t npoints, const float *xyz,
                                      const float *residual, const uint8_t *cameras);
C3D_API c3d_status c3d_set_analog_raw(c3d_file *file, uint64_t first_sample, uint64_t nsamples,
                                      const uint32_t *channels, size_t nchannels, const float *raw);

/* Events: the source field picks the list (header: label of at most 4
 * characters, at most 18 events).  The frame field is ignored (time rules).
 * A time that is not finite is C3D_ERR_INVALID_ARG; one a 32-bit float
 * cannot hold (|time| > FLT_MAX, e.g. 1e300) is C3D_ERR_RANGE. */
C3D_API c3d_status c3d_add_event(c3d_file *file, const c3d_event *event, size_t *index);
C3D_API c3d_status c3d_set_event(c3d_file *file, size_t index, const c3d_event *event);
C3D_API c3d_status c3d_remove_event(c3d_file *file, size_t index);

/* ------------------------------------------------------------------------ */
/* Processing: gap filling and zero-lag filtering, as edits of the file     */
/* ------------------------------------------------------------------------ */
/* The first steps of a gait pipeline, on the public data: valid samples are
 * never changed by a fill, a filter never runs across a gap, and filled or
 * filtered points keep the C3D convention for computed points (residual 0,
 * camera mask 0).  Methods, references and limits: docs/processing.md. */

typedef struct c3d_filter_options {
    size_t size;   /* sizeof(c3d_filter_options): C3D_FILTER_OPTIONS_INIT */
    double cutoff; /* Hz, the cut-off of each pass's design (> 0, below Nyquist) */
    int order;     /* Butterworth order of each pass, 1..8; 0: 2 (4th order zero-lag) */
} c3d_filter_options;
#define C3D_FILTER_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_filter_options)

/* Zero-lag low-pass Butterworth of x[0..n) sampled at rate Hz into y (x == y
 * allowed): the digital design of order N (bilinear transform, cut-off
 * pre-warped), run forward then backward over the signal padded at each end
 * by 3 (N + 1) samples of its odd reflection (fewer when n is shorter: n - 1),
 * each pass started from the filter's steady state for the first sample.
 * The same numbers as SciPy's filtfilt(*butter(N, cutoff / (rate / 2)), x).
 * C3D_ERR_INVALID_ARG for a cut-off at or above Nyquist, an order out of
 * range, a non-finite sample; C3D_ERR_NOMEM. */
C3D_API c3d_status c3d_filtfilt(const double *x, size_t n, double rate,
                                const c3d_filter_options *options, double *y, c3d_error *err);

/* The points (NULL: all) filtered in place at POINT:RATE, each coordinate of
 * each run of valid frames on its own; filtered samples get residual 0 and
 * camera mask 0.  Analog channels (NULL: all) at the analog rate, physical
 * values, written back as raw samples raw = OFFSET + physical / (SCALE x
 * GEN_SCALE) (rounded to the nearest count, clamped to the ADC's range, in
 * integer storage).  On failure nothing is changed. */
C3D_API c3d_status c3d_filter_points(c3d_file *file, const uint32_t *points, size_t npoints,
                                     const c3d_filter_options *options, c3d_error *err);
C3D_API c3d_status c3d_filter_analog(c3d_file *file, const uint32_t *channels, size_t nchannels,
                                     const c3d_filter_options *options, c3d_error *err);

typedef enum c3d_fill_method {
    C3D_FILL_SPLINE = 0,  /* cubic spline through the valid frames around the gap */
    C3D_FILL_PATTERN = 1, /* the donor's motion, the offset to it interpolated   */
    C3D_FILL_RIGID = 2    /* the segment's rigid motion (least squares, Kabsch) */
} c3d_fill_method;

typedef struct c3d_fill_options {
    size_t size; /* sizeof(c3d_fill_options): C3D_FILL_OPTIONS_INIT */
    c3d_fill_method method;
    uint32_t max_gap;        /* longest gap filled, frames; 0: 10            */
    size_t donor;            /* C3D_FILL_PATTERN: the donor point (0-based)  */
    const uint32_t *segment; /* C3D_FILL_RIGID: other markers of the segment */
    size_t nsegment;         /* at least 3                                   */
} c3d_fill_options;
#define C3D_FILL_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_fill_options)

typedef struct c3d_fill_report {
    uint32_t gaps; /* runs of invalid frames between valid ones    */
    uint32_t gaps_filled;
    uint32_t frames_filled;
    uint32_t longest_left; /* frames of the longest gap left invalid, 0: none */
} c3d_fill_report;

/* Fills the gaps of one point: every run of invalid frames with valid frames
 * on both sides, at most max_gap long, that the method has a source for
 * (pattern: the donor valid over the gap and at its ends; rigid: three
 * segment markers visible in the frame, fitted on the nearest frames where
 * all are visible).  Runs at the start or end of the trial stay invalid.
 * report may be NULL.  On failure nothing is changed. */
C3D_API c3d_status c3d_fill_gaps(c3d_file *file, size_t point, const c3d_fill_options *options,
                                 c3d_fill_report *report, c3d_error *err);

/* Gait events: foot strikes and foot offs found in the data (not edits:
 * c3d_add_event stores them).  From forces: where a plate's force normal to
 * its surface rises through (strike) or falls through (off) the threshold
 * and stays past it for min_duration, at analog precision; the foot is the
 * one whose heel (else toe) marker is nearest the centre of pressure at the
 * strike.  From markers (Zeni et al. 2008): strikes at the maxima and offs
 * at the minima of the heel's and the toe's position relative to the
 * sacrum along the walking direction (the sacrum's displacement over the
 * trial).  Markers are found by their labels, prefixes and case ignored:
 * LHEE/RHEE, LTOE/RTOE, SACR (or the mean of LPSI and RPSI), with common
 * spellings (docs/processing.md). */
typedef enum c3d_gait_source { C3D_GAIT_FORCES = 0, C3D_GAIT_MARKERS = 1 } c3d_gait_source;

typedef struct c3d_gait_options {
    size_t size; /* sizeof(c3d_gait_options): C3D_GAIT_OPTIONS_INIT */
    c3d_gait_source source;
    double threshold;    /* N, forces: 0 means 20 N                          */
    double min_duration; /* s, forces: a contact shorter is ignored; 0: 0.05 */
} c3d_gait_options;
#define C3D_GAIT_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_gait_options)

typedef struct c3d_gait_event {
    int strike;     /* 1: foot strike, 0: foot off                      */
    int side;       /* 'L', 'R', or 0 when the foot is not known        */
    double frame;   /* in the file's numbering, fractional (analog rate) */
    double time;    /* capture seconds: (frame - 1) / POINT:RATE        */
    uint32_t plate; /* 1-based plate (forces), 0 (markers)              */
} c3d_gait_event;

/* The events in time order into out[0..cap), their number in *count (out
 * may be NULL to count them).  C3D_ERR_NO_DATA without the data needed,
 * C3D_ERR_NOT_FOUND when the markers (or, from forces, any usable plate)
 * are missing. */
C3D_API c3d_status c3d_detect_gait_events(const c3d_file *file, const c3d_gait_options *options,
                                          c3d_gait_event *out, size_t cap, size_t *count,
                                          c3d_error *err);

/* ------------------------------------------------------------------------ */
/* Saving                                                                   */
/* ------------------------------------------------------------------------ */
/* A file opened and saved with no edit and no change of encoding gives back
 * the original bytes.  Otherwise the output is consistent by construction:
 * header copies, parameter block count, DATA_START, next offsets, 512-byte
 * padding.  Saving never changes the handle. */

typedef struct c3d_save_options {
    size_t size;             /* sizeof(c3d_save_options): C3D_SAVE_OPTIONS_INIT */
    c3d_processor processor; /* 0: the file's own                         */
    c3d_storage storage;     /* 0: the file's own                         */
    /* POINT:SCALE magnitude to use; 0 chooses: an integer file keeps its own
     * scale while the data fit, float storage keeps the file's |scale|,
     * otherwise max(max|coordinate| / 32000, max residual / 255) so that no
     * coordinate and no residual byte clips.  A fixed scale too fine for the
     * coordinates or residuals is refused with C3D_ERR_ENCODE. */
    double point_scale;
    unsigned flags; /* c3d_save_path only: C3D_SAVE_* bits        */
} c3d_save_options;
#define C3D_SAVE_OPTIONS_INIT C3D__OPTIONS_INIT(c3d_save_options)

/* Replace a target that has other hard links by a new file (the other
 * names keep the old contents); without it such a save is C3D_ERR_LINKED. */
#define C3D_SAVE_BREAK_LINKS 1u
/* c3d_replace_begin: a temporary named from the start (signals held back
 * meanwhile), for a library that opens the file by name several times and
 * cannot work through an unnamed file's /proc link (HDF5). */
#define C3D_REPLACE_NAMED 2u

/* Sequential writer for c3d_save_io: returns bytes written or < 0. */
typedef struct c3d_writer {
    int64_t (*write)(void *ctx, const void *buf, size_t n);
    void *ctx;
} c3d_writer;

/* Atomic: writes a temporary file in the target's folder, flushes and
 * fsyncs it, then renames it over the target.  On any failure the target is
 * untouched and the temporary file removed.  What is replaced is the file
 * the path names once every symlink is followed (the link stays a link),
 * keeping its permissions and, where permitted, its owner.  A target that
 * exists and is no regular file (a device, FIFO or socket, or a descriptor
 * path such as /dev/stdout) is written straight to, never renamed over.  A
 * target with other hard links is refused (C3D_ERR_LINKED) unless
 * options->flags has C3D_SAVE_BREAK_LINKS.  On Linux the temporary file is
 * unnamed (O_TMPFILE) until the rename, so that nothing is left behind even
 * by SIGKILL; where it must be named from the start, SIGINT, SIGTERM and
 * SIGHUP are held back (in the calling thread) until it is renamed or
 * removed.  A temporary's name is the target's cut to fit NAME_MAX plus
 * ".tmp-XXXXXX". */
C3D_API c3d_status c3d_save_path(const c3d_file *file, const char *path,
                                 const c3d_save_options *options, c3d_error *err);

/* The same replacement for a caller's own output (c3dtool's exports): write
 * the new contents to c3d_replace_fd (or open c3d_replace_write_path, a
 * path for libraries that insist on opening a name themselves; it stays
 * valid until commit or abort), then c3d_replace_commit (fsync, rename,
 * folder sync) or c3d_replace_abort (the target untouched, nothing left).
 * Both free the replacement and close the descriptor.  flags: C3D_SAVE_*. */
typedef struct c3d_replacement c3d_replacement;
C3D_API c3d_status c3d_replace_begin(const char *path, unsigned flags, c3d_replacement **out,
                                     c3d_error *err);
C3D_API int c3d_replace_fd(const c3d_replacement *replacement);
C3D_API const char *c3d_replace_write_path(const c3d_replacement *replacement);
C3D_API c3d_status c3d_replace_commit(c3d_replacement *replacement, c3d_error *err);
C3D_API void c3d_replace_abort(c3d_replacement *replacement);
/* *out is allocated with the file's allocator; release with c3d_free. */
C3D_API c3d_status c3d_save_memory(const c3d_file *file, const c3d_save_options *options,
                                   void **out, size_t *size, c3d_error *err);
C3D_API c3d_status c3d_save_io(const c3d_file *file, const c3d_writer *writer,
                               const c3d_save_options *options, c3d_error *err);
/* Frees a block the library handed out (c3d_save_memory, c3d_audit) with
 * the allocator that made it; the file need not be open any more.
 * c3d_free(NULL) does nothing. */
C3D_API void c3d_free(void *ptr);

/* ------------------------------------------------------------------------ */
/* Streaming and partial reads                                              */
/* ------------------------------------------------------------------------ */
/* A stream reads the header and parameters once, then decodes any range of
 * frames, and any subset of points and channels, on request, reading only
 * the bytes those need: from a path with pread (never the whole file; a
 * read-ahead window of about 1 MiB makes frame-by-frame reading cheap),
 * from memory in place, or through c3d_io callbacks.  Memory use does not
 * grow with the file.  Values are exactly those of a full open: xyz as
 * c3d_points, residual as c3d_residuals, analog_phys as
 * c3d_analog_physical, and so on, for every door, range and selection.
 * Threaded decoding (c3d_open_options.threads) applies to c3d_open_* only.
 * A stream is one object: use it from one thread at a time. */

typedef struct c3d_stream c3d_stream;

/* options and err may be NULL; on failure *out is NULL.  The memory door
 * reads data in place: the buffer must stay valid and unchanged until
 * c3d_stream_close.  The io door calls the callbacks until close.  A path
 * that cannot be read with pread (a pipe) is read into memory whole. */
C3D_API c3d_status c3d_stream_open_path(c3d_stream **out, const char *path,
                                        const c3d_open_options *options, c3d_error *err);
C3D_API c3d_status c3d_stream_open_memory(c3d_stream **out, const void *data, size_t size,
                                          const c3d_open_options *options, c3d_error *err);
C3D_API c3d_status c3d_stream_open_io(c3d_stream **out, const c3d_io *io,
                                      const c3d_open_options *options, c3d_error *err);
C3D_API void c3d_stream_close(c3d_stream *stream); /* NULL: nothing */

/* The summary (info.frames: the frames the data section holds). */
C3D_API c3d_status c3d_stream_info(const c3d_stream *stream, c3d_info *info);
/* The stream's parameters-only handle: parameters, labels, scaling,
 * events, diagnostics of the header and parameters (the data arrays are
 * NULL).  Owned by the stream, valid until c3d_stream_close. */
C3D_API const c3d_file *c3d_stream_file(const c3d_stream *stream);

/* Outputs of c3d_stream_read; any may be NULL (not read, and when
 * every point output is NULL no point record is read at all). */
typedef struct c3d_stream_out {
    float *xyz;          /* [nframes][npoints][3]; invalid points NaN      */
    float *residual;     /* [nframes][npoints]; -1 for invalid points      */
    uint8_t *cameras;    /* [nframes][npoints]                             */
    float *word4;        /* [nframes][npoints]                             */
    float *analog_raw;   /* [nframes * samples_per_frame][nchannels]       */
    double *analog_phys; /* [nframes * samples_per_frame][nchannels]       */
} c3d_stream_out;

/* Frames [first_index, first_index + nframes), points (NULL: all, npoints
 * ignored) and channels (NULL: all, nchannels ignored), in the order given
 * (an index may repeat).  A range beyond info.frames or an index beyond
 * the counts is C3D_ERR_RANGE; a file that shrank since the open gives
 * C3D_ERR_TRUNCATED, a failed read C3D_ERR_IO. */
C3D_API c3d_status c3d_stream_read(c3d_stream *stream, uint32_t first_index, uint32_t nframes,
                                   const uint32_t *points, size_t npoints, const uint32_t *channels,
                                   size_t nchannels, const c3d_stream_out *out);

/* ------------------------------------------------------------------------ */
/* Number formats                                                           */
/* ------------------------------------------------------------------------ */

/* Decode one stored value at p in the given processor format. */
C3D_API int16_t c3d_decode_i16(const uint8_t *p, c3d_processor proc);
C3D_API uint16_t c3d_decode_u16(const uint8_t *p, c3d_processor proc);
C3D_API float c3d_decode_f32(const uint8_t *p, c3d_processor proc);
/* Encode; returns C3D_ERR_RANGE, writing nothing, for NaN and infinities
 * (in every format: C3D values are finite) and for values outside the DEC
 * range. */
C3D_API void c3d_encode_i16(uint8_t *p, int16_t v, c3d_processor proc);
C3D_API void c3d_encode_u16(uint8_t *p, uint16_t v, c3d_processor proc);
C3D_API c3d_status c3d_encode_f32(uint8_t *p, float v, c3d_processor proc);

#ifdef __cplusplus
}
#endif
#endif /* C3D_H */
