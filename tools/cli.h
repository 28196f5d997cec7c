/*
 * c3dtool internals shared by the command files.
 *
 * The CLI is a thin presentation layer over include/c3d.h: every value it
 * prints comes from the library and every edit is a library call; these
 * helpers only parse arguments, report errors in the one-line contract
 * format, and format CSV / JSON / text.
 * There is no global mutable state: everything travels in arguments.
 */
#ifndef C3DTOOL_CLI_H
#define C3DTOOL_CLI_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "c3d.h"

/* Exit statuses (the contract): 0 success, 1 file/data error, 2 usage. */
enum { CLI_OK = 0, CLI_FAIL = 1, CLI_USAGE = 2 };

#define CLI_MAX_OPTIONS 16
/* cli_command.max_positional for commands taking any number of arguments. */
#define CLI_UNLIMITED ((size_t)-1)

/* One option a command accepts, e.g. {"--layout", 1}. */
typedef struct cli_option {
    const char *name;
    int takes_value;
} cli_option;

/* A command: its name, help text and the function that runs it. */
typedef struct cli_parsed cli_parsed;
typedef struct cli_command {
    const char *name;
    const char *summary; /* one line for `c3dtool --help`          */
    const char *help;    /* full text for `c3dtool COMMAND --help` */
    const cli_option *options;
    size_t noptions;
    size_t npositional;    /* minimum number of positional arguments  */
    size_t max_positional; /* maximum (CLI_UNLIMITED: no maximum)     */
    int (*run)(const cli_parsed *args, FILE *out);
    /* 1 for a command that reads no C3D file (synth): it takes none of the
     * reading options (cli_reading) */
    int no_input;
} cli_command;

/* The options every command that reads a file takes, whatever its own
 * (parsed by cli_parse, listed by cli_reading_help):
 *   --strict       a file the library repaired is an error
 *   --no-warnings  no warning lines
 *   --time capture|trial  the time base of every output */
typedef struct cli_reading {
    int strict;
    int no_warnings;
    c3d_time_base time_base; /* C3D_TIME_CAPTURE unless --time trial */
} cli_reading;

/* The help paragraph of those options, printed after a reading command's
 * own help text. */
extern const char cli_reading_help[];

/* One option given on the command line, in command-line order. */
typedef struct cli_occurrence {
    size_t option;     /* index into command->options */
    const char *value; /* "" for a flag               */
} cli_occurrence;

/* Arguments after parsing; values[i] belongs to command->options[i] and is
 * NULL when the option was not given ("" for a given flag); an option given
 * more than once keeps its last value there, and every occurrence is in
 * occurrences[].  The arrays are owned by the parse: cli_parsed_free. */
struct cli_parsed {
    const cli_command *command;
    const char **positional;
    size_t npositional;
    const char *values[CLI_MAX_OPTIONS];
    cli_occurrence *occurrences;
    size_t noccurrences;
    cli_reading reading; /* --strict, --no-warnings, --time */
};

/* Value of the option named `name` (NULL if absent). */
const char *cli_value(const cli_parsed *args, const char *name);
/* Number of times the option `name` was given, and the k-th value. */
size_t cli_count(const cli_parsed *args, const char *name);
const char *cli_value_at(const cli_parsed *args, const char *name, size_t k);

/* Parses argv[first..argc) for `command`.  Returns CLI_OK, or CLI_USAGE
 * (CLI_FAIL when out of memory) after printing the error line; on failure
 * nothing is left to free.  *help is set when --help was seen. */
int cli_parse(const cli_command *command, int argc, char **argv, int first, cli_parsed *out,
              int *help);
void cli_parsed_free(cli_parsed *args);

/* "c3dtool: message" on stderr; returns CLI_USAGE. */
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* "c3dtool: FILE: message (offset N)" on stderr; returns CLI_FAIL. */
int cli_file_error(const char *path, uint64_t offset, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* "c3dtool: FILE: message" on stderr, for a problem no byte of the file
 * locates (a name that is not there, an empty selection, a file that
 * cannot be opened); returns CLI_FAIL. */
int cli_error(const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Opens path with the given c3d_open_flags; on failure prints the error
 * line and returns CLI_FAIL with *out NULL.  A file the library repaired
 * (it has diagnostics) gives its warning line (cli_opened). */
int cli_open(const cli_reading *reading, const char *path, unsigned flags, c3d_file **out);
/* cli_open through an allocator (NULL: the library's), e.g. a c3d_pool's
 * for a command going through many files. */
int cli_open_with(const cli_reading *reading, const char *path, unsigned flags,
                  const c3d_allocator *alloc, c3d_file **out);
/* cli_open, then c3d_file_info into *info. */
int cli_open_info(const cli_reading *reading, const char *path, unsigned flags, c3d_file **out,
                  c3d_info *info);
/* The error line of a failed open: the system's reason for a path that
 * cannot be read ("cannot open: No such file or directory"), else the
 * library's message at its offset.  Returns CLI_FAIL. */
int cli_open_error(const char *path, c3d_status st, const c3d_error *err);
/* What every open does once the file is open: when the library repaired
 * it, one line "c3dtool: FILE: warning: N repairs: <the principal
 * diagnostic> (c3dtool info FILE lists them)" (none with --no-warnings);
 * with --strict the error line instead, *file closed and set to NULL and
 * CLI_FAIL returned.  CLI_OK otherwise. */
int cli_opened(const cli_reading *reading, const char *path, c3d_file **file);

/* For any other problem a command works around (a skipped force plate,
 * ...): "c3dtool: FILE: warning: MESSAGE" on stderr (nothing with
 * --no-warnings), CLI_OK; with --strict it is an error instead: the error
 * line "c3dtool: FILE: refused (--strict): MESSAGE (offset N)" and
 * CLI_FAIL, and the command must then write nothing. */
int cli_warning(const cli_reading *reading, const char *path, uint64_t offset, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* --time: the base of every time printed (reading NULL: capture time), the
 * time of the file's first frame and first analog sample in it
 * (c3d_time_origin), and origin + row / rate (NaN when the rate is not
 * positive): the time of frame index row, or of analog sample row. */
c3d_time_base cli_time_base(const cli_reading *reading);
double cli_time_origin(const cli_reading *reading, const c3d_file *file);
double cli_row_time(double origin, uint64_t row, double rate);

/* Whether --strict was given (reading may be NULL: no). */
int cli_strict(const cli_reading *reading);

/* --layout: NULL or "wide" sets *wide = 1, "long" *wide = 0; anything else
 * is a usage error (returns CLI_USAGE). */
int cli_layout(const char *value, int *wide);

/* Byte offset of the parameter section, for errors about lookups in it. */
uint64_t cli_param_section_offset(const c3d_file *file);

/* Parses a non-negative decimal integer that fits in uint64.  0 on success. */
int cli_parse_u64(const char *s, size_t len, uint64_t *out);

/* An empty selection of frames is an error (every command alike):
 * "no frame in 1:3: the file holds frames 705 to 1044", or "no frame to
 * write: the file holds none" when count is 0.  what: "frame", "rotation
 * frame".  Returns CLI_FAIL. */
int cli_no_frame(const char *path, const char *range, const char *what, uint64_t first,
                 uint64_t count);

/* Parses "A:B", "A:", ":B" or "A" into an inclusive [lo, hi] (an open end
 * gives 0 or UINT64_MAX).  0 on success, -1 when malformed or A > B. */
int cli_parse_frames(const char *s, uint64_t *lo, uint64_t *hi);

/* A decimal number as written on a command line: optional sign, digits with
 * an optional fraction, optional exponent (no hex, inf or nan); leading and
 * trailing blanks allowed.  Returns 0 and sets *out (and *integer: 1 when
 * written without fraction or exponent) on success, -1 otherwise. */
int cli_parse_number(const char *s, size_t len, double *out, int *integer);

/* --storage: "int" or "integer" (the word info prints) and "float"; a
 * usage error (CLI_USAGE) otherwise. */
int cli_parse_storage(const char *value, c3d_storage *out);

/* ASCII case-insensitive comparison: 1 when equal, else 0. */
int cli_strcaseeq(const char *a, const char *b);

/* Saves `file` to path with c3d_save_path (atomic) and the given options
 * (NULL: the file's own encoding); on failure prints the error line for
 * path and returns CLI_FAIL. */
int cli_save(const c3d_file *file, const char *path, const c3d_save_options *options);
/* The error line of a failed save or replacement of path (a target with
 * other hard links names --break-links); returns CLI_FAIL. */
int cli_save_error(const char *path, c3d_status st, const c3d_error *err);

/* ---- the writing commands' policy (cli_edit.c) ------------------------- */

/* --break-links and --no-wait, for the option tables of the commands that
 * write files (CLI_EDIT_OPTIONS) or only replace outputs (CLI_OUT_OPTIONS). */
#define CLI_OUT_OPTIONS                                                                            \
    {                                                                                              \
        "--break-links", 0                                                                         \
    }
#define CLI_EDIT_OPTIONS                                                                           \
    {"--break-links", 0},                                                                          \
    {                                                                                              \
        "--no-wait", 0                                                                             \
    }
/* c3d_save_options.flags for the options given (C3D_SAVE_BREAK_LINKS). */
unsigned cli_save_flags(const cli_parsed *args);
/* cli_save with options (NULL: the file's own encoding) and the flags of
 * the options given. */
int cli_save_for(const cli_parsed *args, const c3d_file *file, const char *path,
                 const c3d_save_options *options);

/* An in-place edit (out NULL, or the same file as in) holds an advisory
 * lock (flock) on the file from before it is read until after it is
 * replaced, so that two editors never lose each other's change: the second
 * waits, or fails at once with --no-wait.  For another OUT nothing is
 * locked.  CLI_OK, or CLI_FAIL after the error line. */
typedef struct cli_edit_lock {
    int fd;
} cli_edit_lock;
int cli_lock_edit(cli_edit_lock *lock, const cli_parsed *args, const char *in, const char *out);
void cli_unlock_edit(cli_edit_lock *lock);

/* "cannot WHAT: <c3d_strerror(st)>" error line for an edit the library
 * refused; returns CLI_FAIL. */
int cli_edit_error(const char *path, uint64_t offset, c3d_status st, const char *what);
/* The error line for a failed library call, "PREFIXMESSAGE [PARAM]" at
 * offset: err's message (c3d_strerror(st) when it has none) and the
 * GROUP:PARAM it names, if any.  Returns CLI_FAIL. */
int cli_status_error(const char *path, uint64_t offset, const char *prefix, c3d_status st,
                     const c3d_error *err);

/* ---- names that are not there ---------------------------------------- */

#define CLI_HINT_MAX 512
/* "; did you mean X?" ("X or Y?", "X, Y or Z?") into out: the names, among
 * name_at(ctx, 0..n), nearest `name` in case-insensitive edit distance
 * (at most 1 edit for a name of up to 4 characters, else 2); "" when none
 * is that near.  cap: CLI_HINT_MAX. */
void cli_suggest(const char *name, size_t n, const char *(*name_at)(const void *, size_t),
                 const void *ctx, char *out, size_t cap);
/* "c3dtool: FILE: no KIND 'NAME'; did you mean LASI?" (kind "point" or
 * "channel"; the hint from the file's labels, cli_suggest); CLI_FAIL. */
int cli_no_label(const c3d_file *file, const char *path, const char *kind, const char *name);

/* Offset of parameter `name` when the file has it, else of the parameter
 * section (for error lines about a parameter). */
uint64_t cli_param_offset(const c3d_file *file, const char *name);

/* A selection of 0-based indices resolved from a "L1,L2,..." list. */
typedef struct cli_selection {
    uint32_t *index;
    size_t count;
} cli_selection;

/* Resolves a comma-separated list of labels (case-insensitive, first
 * preference) or 1-based indices against `total` items; list NULL selects
 * all of them in order.  kind is "point" or "channel"; lookup is
 * c3d_point_index or c3d_analog_index; labels_param is no longer used
 * (an unknown item's error line has no offset: cli_no_label).  Prints an
 * error line and returns non-zero on failure. */
int cli_select(const c3d_file *file, const char *path, const char *list, uint32_t total,
               const char *kind, long (*lookup)(const c3d_file *, const char *),
               const char *labels_param, cli_selection *out);
void cli_selection_free(cli_selection *sel);

/* ---- atomic text output (cli_output.c) ------------------------------- */

/* An output written atomically: a temporary file beside `path`, renamed
 * over it by cli_output_commit; cli_output_abort (or a failed
 * commit) removes the temporary file and leaves `path` untouched.  The
 * rules of c3d_save_path apply (symlinks followed, special files written
 * straight to, hard links refused without C3D_SAVE_BREAK_LINKS in flags);
 * "-" is standard output. */
typedef struct cli_output {
    FILE *fp;
    const char *path;
    c3d_replacement *replacement;
} cli_output;
/* CLI_OK, or CLI_FAIL after printing the error line for path. */
int cli_output_open(cli_output *o, const char *path, unsigned flags);
/* Flushes, fsyncs, closes and renames; CLI_OK or CLI_FAIL (error line). */
int cli_output_commit(cli_output *o);
void cli_output_abort(cli_output *o);

/* ---- Numbers ------------------------------------------------------------- */

/* Every number c3dtool prints (CSV, TRC, MOT, JSON, info, params): the
 * shortest decimal that reads back (strtof) to the same float as v
 * ((float)v: the data are float32; 0.03, not 0.0299999993), in %g form
 * with the integer digits written out below 1e9 (1000, not 1e+03).  NaN
 * and infinities as %.9g gives them, doubles beyond the float range with
 * %.17g.  buf holds CLI_NUMBER_MAX bytes; returns buf. */
#define CLI_NUMBER_MAX 40
const char *cli_number_text(double v, char *buf, size_t cap);
void cli_put_number(FILE *out, double v);

/* ---- CSV (RFC 4180, '\n' line ends) ---------------------------------- */

/* Writes s (followed by suffix, may be NULL) as one RFC 4180 field, made
 * safe as text_clean does (so CR and LF never end a row), quoted when it
 * contains a comma or a double quote; a field starting with = + - or @ is
 * quoted and prefixed with ' so that a spreadsheet shows it as text
 * instead of running it as a formula. */
void csv_field(FILE *out, const char *s, const char *suffix);
/* A file-controlled string (label, unit, description, value) made safe for
 * a text file: control characters (C0, DEL, C1) become '?', bytes that are
 * not UTF-8 are read as Latin-1 and written as UTF-8, `quote` (0: none) is
 * doubled.  NULL writes nothing. */
void text_clean(FILE *out, const char *s, int quote);
/* ",<label>_X,<label>_Y,<label>_Z": a point's header cells. */
void csv_xyz_fields(FILE *out, const char *label);
/* cli_put_number; an empty field for NaN. */
void csv_number(FILE *out, double v);

/* ---- JSON -------------------------------------------------------------- */

/* Decodes the UTF-8 sequence at s (RFC 3629: no overlong forms, no
 * surrogates, nothing above U+10FFFF); returns its length and sets *cp, or
 * 0 when s[0] does not start a valid sequence. */
size_t cli_utf8_decode(const unsigned char *s, uint32_t *cp);
/* A JSON string literal.  Valid UTF-8 passes through; every byte that is
 * not part of a valid UTF-8 sequence is taken as Latin-1 and written as
 * \u00XX; control characters are escaped. */
void json_string(FILE *out, const char *s);
/* cli_put_number, or null for NaN and infinities (JSON has no such numbers). */
void json_number(FILE *out, double v);

/* ---- Text -------------------------------------------------------------- */

/* s with control characters (and DEL) written as '?', so that a label,
 * message or file name stays on its one line of text output. */
void text_one_line(FILE *out, const char *s);
/* s in double quotes with \" \\ and \xNN for control bytes. */
void text_quoted(FILE *out, const char *s);
/* cli_put_number */
void text_number(FILE *out, double v);

/* ---- Names of enumerations (presentation) ------------------------------ */

/* ---- Force platforms (cli_plates.c) ---------------------------------- */

/* The one door for warnings about force plates: "c3dtool: FILE: warning:
 * MESSAGE" on stderr.  Returns CLI_OK; a caller stops with CLI_FAIL when
 * it returns that (warnings made errors). */
int cli_plate_warning(const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* "N1,N2,...": 1-based plate numbers, none twice, each <= max (0: no
 * bound) into 0-based out->index.  CLI_OK, or CLI_USAGE after the error
 * line naming `option`. */
int cli_parse_plate_list(const char *option, const char *list, uint64_t max, cli_selection *out);

/* --zero: NULL (the file's FORCE_PLATFORM:ZERO), "auto" or "A:B" (frames
 * in the file's numbering). */
typedef struct cli_zero {
    int source;      /* c3d_zero_source */
    uint64_t lo, hi; /* C3D_ZERO_FRAMES: the file's frame numbers */
} cli_zero;
/* CLI_OK, or CLI_USAGE after the error line. */
int cli_parse_zero(const char *value, cli_zero *out);

/* The usable plates of a selection and each one's options. */
typedef struct cli_plate_set {
    size_t count;
    uint32_t *index;            /* 0-based plates, in output order    */
    c3d_force_options *options; /* per plate: baseline settled        */
} cli_plate_set;

/* The plates of `wanted` (NULL or index NULL: every plate) that can be
 * computed with `base` and --zero: each one that cannot gives the warning
 * "plate N skipped: REASON [PARAM]"; with none left, one error line
 * "no usable force plate: plate N: REASON [PARAM]; ..." and CLI_FAIL.
 * --zero auto's window is reported once per plate on stderr; a file
 * without a baseline whose unloaded plate reads more than the threshold
 * gives a warning.  --zero frames outside the file: an error line. */
int cli_plate_set_open(cli_plate_set *set, const char *path, const c3d_file *file,
                       const c3d_force_options *base, const cli_zero *zero,
                       const cli_selection *wanted);
void cli_plate_set_free(cli_plate_set *set);

/* ---- Force platforms (cmd_forces.c) --------------------------------- */

/* c3dtool info's plate entries: text lines "plate: N ..." and the JSON
 * member ,"plates":[...] (written after "diagnostics"). */
void cli_plates_text(FILE *out, const c3d_file *file);
void cli_plates_json(FILE *out, const c3d_file *file);

/* ---- Rotations (cmd_rotations.c) ---------------------------------- */

/* c3dtool info's rotation entries, only for a file with rotations: text
 * lines rotation_segments/rate/ratio/frames and "rotation: N LABEL", the
 * JSON member ,"rotations":{...} (written after "plates"). */
void cli_rotations_text(FILE *out, const c3d_file *file);
void cli_rotations_json(FILE *out, const c3d_file *file);

/* ---- Point kinds and subjects (cmd_points.c) --------------------------- */

/* c3dtool info's entries: "point_kinds: marker N, angle N, ..." and
 * "point_kind_units: angle deg, ..." for a file with kind lists (POINT:
 * ANGLES ... TYPE_GROUPS); "subjects: N", per subject "subject: N NAME",
 * "subject_prefix: N PREFIX", "subject_points: N P", then
 * "points_without_subject: P" for a file with subjects.  JSON: the members
 * ,"point_kinds":{...},"point_kind_units":{...} and ,"subjects":[{"name",
 * "prefix","points"}],"points_without_subject":P, under the same rules. */
void cli_kinds_text(FILE *out, const c3d_file *file);
void cli_kinds_json(FILE *out, const c3d_file *file);

/* ---- Commands ---------------------------------------------------------- */
extern const cli_command cmd_info;
extern const cli_command cmd_params;
extern const cli_command cmd_get;
extern const cli_command cmd_points;
extern const cli_command cmd_analog;
extern const cli_command cmd_events;
extern const cli_command cmd_forces;
extern const cli_command cmd_convert;
extern const cli_command cmd_set;
extern const cli_command cmd_cut;
extern const cli_command cmd_rename;
extern const cli_command cmd_scale;
extern const cli_command cmd_audit;
extern const cli_command cmd_diff;
extern const cli_command cmd_plot;
extern const cli_command cmd_view; /* cmd_view.c: the browser viewer page */
extern const cli_command cmd_rotations;
extern const cli_command cmd_synth;
extern const cli_command cmd_bench;
/* c3dtool events detect IN [OUT] (cmd_events_detect.c), called by events. */
int cli_events_detect(const cli_parsed *args, FILE *out);
extern const cli_command cmd_fill;
extern const cli_command cmd_filter;
extern const cli_command cmd_index; /* cmd_index.c, or cmd_nocatalogue.c */
extern const cli_command cmd_query; /* cmd_query.c, or cmd_nocatalogue.c */

/* ---- Many files, several at a time (cli_jobs.c) ----------------------- */

/* --jobs N (1 to 256; NULL: 1); a usage error otherwise. */
int cli_jobs_option(const char *value, unsigned *jobs);
/* Runs each(path, out, ctx) for paths[0..n), up to `jobs` at a time on
 * threads.  Each file's output goes to memory and is written to out in the
 * order of paths (with one job, or one file, straight to out); error lines
 * go to stderr as they happen.  Returns the largest status of the calls. */
typedef int (*cli_job_fn)(const char *path, FILE *out, void *ctx);
/* For commands going through many files: the C library keeps freed memory
 * for the next file rather than returning it to the system (glibc; a no-op
 * elsewhere). */
void cli_reuse_freed_memory(void);
/* The files through each, with a progress bar (tools/progress.h) labelled
 * `label` on stderr while several files are worked through, unless quiet or
 * stderr is not a terminal. */
int cli_run_jobs(const char *const *paths, size_t n, unsigned jobs, cli_job_fn each, void *ctx,
                 FILE *out, const char *label, int quiet);
/* What a command over FILE... tells each file's call (its ctx). */
typedef struct cli_batch {
    const cli_reading *reading; /* the command's --strict, --no-warnings, --time */
    int json;                   /* --json given */
    int several;                /* more than one FILE: each output says which file */
    c3d_pool *pool;             /* several files, full opens: the arrays of a file done
                      * go to the next (NULL: the library's allocator) */
} cli_batch;
/* A command's FILE... arguments through cli_run_jobs with its --jobs and
 * --quiet options (the bar labelled with the command's name), each call
 * given a cli_batch; pooled: make b.pool for several files. */
int cli_each_file(const cli_parsed *args, cli_job_fn each, FILE *out, const char *label,
                  int pooled);
/* "file: PATH" on a line of its own: what starts each file's text output
 * when a command is given several files. */
void cli_file_heading(FILE *out, const char *path);

#endif /* C3DTOOL_CLI_H */
