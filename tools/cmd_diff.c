/* c3dtool diff: what differs between two C3D files, within a tolerance. */
#include "cli.h"
#include "param_pairs.h"

#include <inttypes.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static const char diff_help[] =
    "Usage: c3dtool diff A B [--tolerance X] [--forces] [--json]\n"
    "\n"
    "Compare two C3D files: header fields, parameters (by GROUP:NAME: type,\n"
    "dimensions, values, description), points (by label: coordinates,\n"
    "residuals, validity), analog channels (by label: physical values and\n"
    "raw samples) and events (label, context, time), over the frames both\n"
    "files number alike.  Without --json a line per kind of difference, with\n"
    "counts and at most 5 names each; nothing when the files are equal\n"
    "(but for the notes).\n"
    "The encoding (processor, storage, POINT:SCALE, POINT:DATA_START and the\n"
    "header's copies of them) is reported on a 'note:' line only: it is how\n"
    "the values are stored, not what they are.  So is the layout the writer\n"
    "repairs (POINT:USED, FRAMES, RATE, ANALOG:USED, RATE, FORMAT, ... and\n"
    "the header's points, analog_words, analog_per_frame, frame_rate): what\n"
    "it means (frames, points, analog_channels, rates) is compared in header.\n"
    "\n"
    "  --tolerance X  largest absolute difference still equal (default 0),\n"
    "                 in each quantity's own unit: POINT:UNITS for points\n"
    "                 and residuals, the channel's unit for physical analog\n"
    "                 values, counts for raw samples, seconds for event\n"
    "                 times, the value itself for parameters and header.\n"
    "  --forces       also compare the force plates' outputs (c3d_plate_forces,\n"
    "                 plates paired by number, over the samples compared):\n"
    "                 force (N), moment (N x POINT:UNITS), centre of pressure\n"
    "                 (POINT:UNITS), free moment; a plate one file has and the\n"
    "                 other lacks, or cannot model, is a difference too.\n"
    "  --json         one JSON object (schema in docs/cli.md).\n"
    "\n"
    "Exit status: 0 equal within the tolerance, 1 different, 2 usage error,\n"
    "3 a file cannot be read (the one-line error on stderr).\n";

static const cli_option diff_options[] = {{"--tolerance", 1}, {"--json", 0}, {"--forces", 0}};

/* 1 is "different" here (as for diff(1)); a file that cannot be read
 * gets a status of its own. */
enum { DIFF_EQUAL = 0, DIFF_DIFFERENT = 1, DIFF_FILE_ERROR = 3 };

#define DIFF_SHOWN 5

/* ---- the report ---------------------------------------------------------- */

/* A header or encoding field: numbers, or strings when sa is set. */
typedef struct field_diff {
    const char *field;
    double a, b;
    const char *sa, *sb;
} field_diff;

enum { PARAM_TYPE = 1, PARAM_DIMS = 2, PARAM_VALUES = 4, PARAM_DESCRIPTION = 8 };

typedef struct param_diff {
    char *name;     /* "GROUP:NAME", owned */
    unsigned what;  /* PARAM_* bits        */
    double max_abs; /* numeric values; NaN otherwise */
} param_diff;

/* A point or channel that differs. */
typedef struct series_diff {
    const char *label;       /* A's label, owned by A's handle */
    double max_abs;          /* largest |a - b| where both are valid */
    uint64_t count;          /* frames (points) or samples (analog) that differ */
    uint64_t first;          /* first frame number / sample index that differs */
    uint64_t only_a, only_b; /* points: frames valid in one file only */
    double second_max;       /* residuals (points), raw samples (analog) */
    uint64_t second_count;   /* analog: raw samples that differ */
} series_diff;

/* A force plate whose outputs differ: the largest difference of each. */
typedef struct plate_diff {
    size_t plate;          /* 1-based */
    uint64_t count, first; /* samples that differ, the first of them */
    double max[4];         /* PLATE_QUANTITIES order */
} plate_diff;

/* The plate outputs compared: names in the text and JSON reports, and
 * where each sits in a c3d_force_sample. */
#define PLATE_QUANTITIES 4
static const struct {
    const char *text, *json;
    size_t offset, n;
} plate_quantity[PLATE_QUANTITIES] = {
    {"force", "force_max_abs", offsetof(c3d_force_sample, force), 3},
    {"moment", "moment_max_abs", offsetof(c3d_force_sample, moment), 3},
    {"cop", "cop_max_abs", offsetof(c3d_force_sample, cop), 3},
    {"free moment", "free_moment_max_abs", offsetof(c3d_force_sample, free_moment), 1},
};

/* A plate one file cannot model (c3d_plate_at fails). */
typedef struct plate_unusable {
    size_t plate;        /* 1-based */
    const char *message; /* static (the library's) */
} plate_unusable;

typedef struct event_entry {
    const char *label, *context;
    double time;
} event_entry;

/* A growable array of elements of `size` bytes. */
typedef struct list {
    void *items;
    size_t count, capacity, size;
} list;

typedef struct diff_report {
    double tol;
    int failed;                  /* out of memory */
    list encoding, header;       /* field_diff   */
    list layout;                 /* field_diff: notes, not differences */
    list groups_a, groups_b;     /* const char * */
    list params_a, params_b;     /* char *, owned */
    list params;                 /* param_diff   */
    list points_a, points_b;     /* const char * */
    list points;                 /* series_diff  */
    list channels_a, channels_b; /* const char * */
    list channels;               /* series_diff  */
    list events_a, events_b;     /* event_entry  */
    uint64_t compared_frames, compared_samples;
    int analog_compared;         /* same samples per frame */
    int forces;                  /* --forces */
    list plates;                 /* plate_diff   */
    list plates_a, plates_b;     /* size_t: plates one file only has */
    list unusable_a, unusable_b; /* plate_unusable */
} diff_report;

static void list_init(list *l, size_t size)
{
    l->items = NULL;
    l->count = l->capacity = 0;
    l->size = size;
}

/* Appends a copy of item; 0, or -1 (report->failed set) without memory. */
static int list_push(diff_report *r, list *l, const void *item)
{
    if (l->count == l->capacity) {
        size_t cap = l->capacity ? l->capacity * 2u : 8u;
        void *p;
        if (cap > SIZE_MAX / l->size) {
            r->failed = 1;
            return -1;
        }
        p = realloc(l->items, cap * l->size);
        if (p == NULL) {
            r->failed = 1;
            return -1;
        }
        l->items = p;
        l->capacity = cap;
    }
    memcpy((char *)l->items + l->count * l->size, item, l->size);
    l->count++;
    return 0;
}

static const void *list_at(const list *l, size_t i)
{
    return (const char *)l->items + i * l->size;
}

static void report_init(diff_report *r, double tol)
{
    memset(r, 0, sizeof *r);
    r->tol = tol;
    list_init(&r->encoding, sizeof(field_diff));
    list_init(&r->header, sizeof(field_diff));
    list_init(&r->layout, sizeof(field_diff));
    list_init(&r->groups_a, sizeof(const char *));
    list_init(&r->groups_b, sizeof(const char *));
    list_init(&r->params_a, sizeof(char *));
    list_init(&r->params_b, sizeof(char *));
    list_init(&r->params, sizeof(param_diff));
    list_init(&r->points_a, sizeof(const char *));
    list_init(&r->points_b, sizeof(const char *));
    list_init(&r->points, sizeof(series_diff));
    list_init(&r->channels_a, sizeof(const char *));
    list_init(&r->channels_b, sizeof(const char *));
    list_init(&r->channels, sizeof(series_diff));
    list_init(&r->events_a, sizeof(event_entry));
    list_init(&r->events_b, sizeof(event_entry));
    list_init(&r->plates, sizeof(plate_diff));
    list_init(&r->plates_a, sizeof(size_t));
    list_init(&r->plates_b, sizeof(size_t));
    list_init(&r->unusable_a, sizeof(plate_unusable));
    list_init(&r->unusable_b, sizeof(plate_unusable));
}

static void free_owned_strings(list *l)
{
    size_t i;
    for (i = 0; i < l->count; i++) free(*(char *const *)list_at(l, i));
}

static void report_free(diff_report *r)
{
    size_t i;
    list *all[] = {&r->encoding,  &r->header,     &r->layout,     &r->groups_a, &r->groups_b,
                   &r->params_a,  &r->params_b,   &r->params,     &r->points_a, &r->points_b,
                   &r->points,    &r->channels_a, &r->channels_b, &r->channels, &r->events_a,
                   &r->events_b,  &r->plates,     &r->plates_a,   &r->plates_b, &r->unusable_a,
                   &r->unusable_b};
    free_owned_strings(&r->params_a);
    free_owned_strings(&r->params_b);
    for (i = 0; i < r->params.count; i++) free(((const param_diff *)list_at(&r->params, i))->name);
    for (i = 0; i < sizeof all / sizeof all[0]; i++) free(all[i]->items);
}

/* Everything but the encoding and layout notes counts as a difference. */
static int report_differs(const diff_report *r)
{
    return r->header.count || r->groups_a.count || r->groups_b.count || r->params_a.count ||
           r->params_b.count || r->params.count || r->points_a.count || r->points_b.count ||
           r->points.count || r->channels_a.count || r->channels_b.count || r->channels.count ||
           r->events_a.count || r->events_b.count || r->plates.count || r->plates_a.count ||
           r->plates_b.count || r->unusable_a.count || r->unusable_b.count;
}

/* ---- numbers ------------------------------------------------------------- */

/* Equal within tol; NaN equals only NaN (an invalid point, a missing value). */
static int within(double a, double b, double tol)
{
    if (a == b) return 1;
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
    return fabs(a - b) <= tol;
}

/* |a - b| when both are numbers, else 0 (a validity change, counted apart). */
static double abs_diff(double a, double b)
{
    if (isnan(a) || isnan(b) || a == b) return 0.0;
    return fabs(a - b);
}

/* ---- header and encoding ------------------------------------------------- */

static void number_field(diff_report *r, list *l, const char *field, double a, double b)
{
    field_diff d;
    if (within(a, b, l == &r->header ? r->tol : 0.0)) return;
    d.field = field;
    d.a = a;
    d.b = b;
    d.sa = d.sb = NULL;
    list_push(r, l, &d);
}

static void string_field(diff_report *r, list *l, const char *field, const char *a, const char *b)
{
    field_diff d;
    if (strcmp(a, b) == 0) return;
    d.field = field;
    d.a = d.b = NAN;
    d.sa = a;
    d.sb = b;
    list_push(r, l, &d);
}

static double param_number(const c3d_file *file, const char *name)
{
    const c3d_param *p = c3d_find_param(file, name);
    double v;
    if (p == NULL || c3d_param_double(p, 0, &v) != C3D_OK) return NAN;
    return v;
}

/* The encoding: how values are stored (notes, not differences). */
static void compare_encoding(diff_report *r, const c3d_file *a, const c3d_info *ia,
                             const c3d_file *b, const c3d_info *ib)
{
    const c3d_header *ha = c3d_file_header(a), *hb = c3d_file_header(b);
    string_field(r, &r->encoding, "processor", c3d_processor_name(ia->processor),
                 c3d_processor_name(ib->processor));
    string_field(r, &r->encoding, "storage", c3d_storage_name(ia->storage),
                 c3d_storage_name(ib->storage));
    number_field(r, &r->encoding, "POINT:SCALE", param_number(a, "POINT:SCALE"),
                 param_number(b, "POINT:SCALE"));
    number_field(r, &r->encoding, "POINT:DATA_START", param_number(a, "POINT:DATA_START"),
                 param_number(b, "POINT:DATA_START"));
    number_field(r, &r->encoding, "header.scale", (double)ha->scale, (double)hb->scale);
    number_field(r, &r->encoding, "header.data_start", ha->data_start, hb->data_start);
    number_field(r, &r->encoding, "header.parameter_block", ha->parameter_block,
                 hb->parameter_block);
    number_field(r, &r->encoding, "parameter_blocks", ia->parameter_blocks, ib->parameter_blocks);
    number_field(r, &r->encoding, "header.label_range_block", ha->label_range_block,
                 hb->label_range_block);
}

static const char *format_name(c3d_analog_format f)
{
    return f == C3D_ANALOG_UNSIGNED ? "unsigned" : "signed";
}

/* What the layout means (the model's counts and rates) is compared; the
 * header words that store it are layout notes (the writer repairs them:
 * analog_words 16 -> 112 when ANALOG:USED says 112 channels). */
static void compare_header(diff_report *r, const c3d_file *a, const c3d_info *ia, const c3d_file *b,
                           const c3d_info *ib)
{
    const c3d_header *ha = c3d_file_header(a), *hb = c3d_file_header(b);
    list *l = &r->header;
    number_field(r, l, "frames", ia->frames, ib->frames);
    number_field(r, l, "points", ia->points, ib->points);
    number_field(r, l, "analog_channels", ia->analog_channels, ib->analog_channels);
    number_field(r, l, "samples_per_frame", ia->samples_per_frame, ib->samples_per_frame);
    number_field(r, l, "point_rate", ia->point_rate, ib->point_rate);
    number_field(r, l, "analog_rate", ia->analog_rate, ib->analog_rate);
    string_field(r, l, "analog_format", format_name(ia->analog_format),
                 format_name(ib->analog_format));
    number_field(r, l, "first_frame", ha->first_frame, hb->first_frame);
    number_field(r, l, "last_frame", ha->last_frame, hb->last_frame);
    number_field(r, l, "max_gap", ha->max_gap, hb->max_gap);
    number_field(r, l, "label_range_key", ha->label_range_key, hb->label_range_key);
    number_field(r, l, "event_label_key", ha->event_label_key, hb->event_label_key);
    number_field(r, l, "event_count", ha->event_count, hb->event_count);
    l = &r->layout;
    number_field(r, l, "header.points", ha->points, hb->points);
    number_field(r, l, "header.analog_words", ha->analog_words, hb->analog_words);
    number_field(r, l, "header.analog_per_frame", ha->analog_per_frame, hb->analog_per_frame);
    number_field(r, l, "header.frame_rate", (double)ha->frame_rate, (double)hb->frame_rate);
}

/* ---- parameters ---------------------------------------------------------- */

/* Parameters that describe the data section's layout.  The writer
 * repairs them (POINT:FRAMES to the frames it writes, ANALOG:FORMAT and
 * POINT:RATE added, a scalar for a 1-element RATE): what they mean is
 * compared as the header's frames, points, analog_channels, rates and
 * analog_format, and a difference in them is a layout note. */
static const char *const layout_params[] = {"POINT:USED",
                                            "POINT:FRAMES",
                                            "POINT:RATE",
                                            "POINT:LONG_FRAMES",
                                            "ANALOG:USED",
                                            "ANALOG:RATE",
                                            "ANALOG:FORMAT",
                                            "TRIAL:ACTUAL_START_FIELD",
                                            "TRIAL:ACTUAL_END_FIELD"};

/* The layout parameter p is (a static name), or NULL. */
static const char *layout_name(const c3d_param *p)
{
    size_t i, glen = strlen(c3d_param_group_name(p));
    for (i = 0; i < sizeof layout_params / sizeof layout_params[0]; i++) {
        const char *full = layout_params[i];
        char group[16];
        size_t len = (size_t)(strchr(full, ':') - full);
        if (len != glen || len >= sizeof group) continue;
        memcpy(group, full, len);
        group[len] = '\0';
        if (cli_strcaseeq(group, c3d_param_group_name(p)) &&
            cli_strcaseeq(full + len + 1, c3d_param_name(p)))
            return full;
    }
    return NULL;
}

/* A layout parameter's note: its first value in each file ("absent",
 * text as text). */
static void layout_note(diff_report *r, const char *name, const c3d_param *x, const c3d_param *y)
{
    field_diff d;
    const c3d_param *side[2];
    int k;
    side[0] = x;
    side[1] = y;
    d.field = name;
    d.a = d.b = NAN;
    d.sa = d.sb = NULL;
    for (k = 0; k < 2; k++) {
        const c3d_param *p = side[k];
        const char *text = NULL;
        double v = NAN;
        if (p == NULL)
            text = "absent";
        else if (c3d_param_type(p) == C3D_TYPE_CHAR)
            text = c3d_param_string(p, 0) ? c3d_param_string(p, 0) : "";
        else
            c3d_param_double(p, 0, &v);
        if (k == 0) {
            d.a = v;
            d.sa = text;
        } else {
            d.b = v;
            d.sb = text;
        }
    }
    /* a number and a text: both as text */
    if ((d.sa == NULL) != (d.sb == NULL)) {
        if (d.sa == NULL)
            d.sa = "a number";
        else
            d.sb = "a number";
    }
    list_push(r, &r->layout, &d);
}

static int is_encoding_param(const c3d_param *p)
{
    return cli_strcaseeq(c3d_param_group_name(p), "POINT") &&
           (cli_strcaseeq(c3d_param_name(p), "SCALE") ||
            cli_strcaseeq(c3d_param_name(p), "DATA_START"));
}

static char *param_full_name(const c3d_param *p)
{
    const char *g = c3d_param_group_name(p), *n = c3d_param_name(p);
    size_t lg = strlen(g), ln = strlen(n);
    char *s = malloc(lg + ln + 2u);
    if (s == NULL) return NULL;
    memcpy(s, g, lg);
    s[lg] = ':';
    memcpy(s + lg + 1u, n, ln + 1u);
    return s;
}

static int same_dims(const c3d_param *x, const c3d_param *y)
{
    int i, nd = c3d_param_ndims(x);
    if (nd != c3d_param_ndims(y)) return 0;
    for (i = 0; i < nd; i++)
        if (c3d_param_dim(x, i) != c3d_param_dim(y, i)) return 0;
    return 1;
}

/* Values of two parameters of the same element count: strings exactly,
 * numbers within the tolerance (*max_abs: the largest difference). */
static int same_values(const c3d_param *x, const c3d_param *y, double tol, double *max_abs)
{
    size_t i, n = c3d_param_elements(x);
    int same = 1, xs = c3d_param_type(x) == C3D_TYPE_CHAR;
    *max_abs = NAN;
    if (xs != (c3d_param_type(y) == C3D_TYPE_CHAR)) return 0;
    if (xs) {
        for (i = 0; i < n; i++) {
            const char *s = c3d_param_string(x, i), *t = c3d_param_string(y, i);
            if (strcmp(s ? s : "", t ? t : "") != 0) return 0;
        }
        return 1;
    }
    *max_abs = 0.0;
    for (i = 0; i < n; i++) {
        double u = NAN, v = NAN;
        c3d_param_double(x, i, &u);
        c3d_param_double(y, i, &v);
        if (!within(u, v, tol)) same = 0;
        if (abs_diff(u, v) > *max_abs) *max_abs = abs_diff(u, v);
    }
    return same;
}

static void compare_param(diff_report *r, const c3d_param *x, const c3d_param *y)
{
    param_diff d;
    d.what = 0;
    d.max_abs = NAN;
    if (c3d_param_type(x) != c3d_param_type(y)) d.what |= PARAM_TYPE;
    if (!same_dims(x, y)) d.what |= PARAM_DIMS;
    if (c3d_param_elements(x) != c3d_param_elements(y) || !same_values(x, y, r->tol, &d.max_abs))
        d.what |= PARAM_VALUES;
    if (strcmp(c3d_param_description(x), c3d_param_description(y)) != 0)
        d.what |= PARAM_DESCRIPTION;
    if (d.what == 0) return;
    if (layout_name(x) != NULL) {
        layout_note(r, layout_name(x), x, y);
        return;
    }
    d.name = param_full_name(x);
    if (d.name == NULL || list_push(r, &r->params, &d) != 0) {
        free(d.name);
        r->failed = 1;
    }
}

/* Parameters of `own` with no partner (partner[i] < 0) go to `only`
 * (layout parameters to the layout notes; own_is_a: which side). */
static void params_missing(diff_report *r, const c3d_file *own, const long *partner, list *only,
                           int own_is_a)
{
    size_t i, n = c3d_param_count(own);
    for (i = 0; i < n; i++) {
        const c3d_param *p = c3d_param_at(own, i);
        char *name;
        if (partner[i] >= 0 || is_encoding_param(p)) continue;
        if (layout_name(p) != NULL) {
            layout_note(r, layout_name(p), own_is_a ? p : NULL, own_is_a ? NULL : p);
            continue;
        }
        name = param_full_name(c3d_param_at(own, i));
        if (name == NULL || list_push(r, only, &name) != 0) {
            free(name);
            r->failed = 1;
        }
    }
}

/* Groups of `own` that `other` lacks go to `only`; POINT and ANALOG, which
 * the writer adds to a file without them, to the layout notes (their
 * parameters are compared one by one). */
static void groups_missing(diff_report *r, const c3d_file *own, const c3d_file *other, list *only,
                           int own_is_a)
{
    size_t i, n = c3d_group_count(own);
    for (i = 0; i < n; i++) {
        const char *name = c3d_group_name(c3d_group_at(own, i));
        if (c3d_find_group(other, name) != NULL) continue;
        if (cli_strcaseeq(name, "POINT") || cli_strcaseeq(name, "ANALOG")) {
            field_diff d;
            d.field = cli_strcaseeq(name, "POINT") ? "group POINT" : "group ANALOG";
            d.a = d.b = NAN;
            d.sa = own_is_a ? "present" : "absent";
            d.sb = own_is_a ? "absent" : "present";
            list_push(r, &r->layout, &d);
            continue;
        }
        list_push(r, only, &name);
    }
}

/* Parameters pair by GROUP:NAME, duplicates in order (param_pairs.c:
 * sorted, not a pass over b per parameter of a). */
static void compare_params(diff_report *r, const c3d_file *a, const c3d_file *b)
{
    size_t i, n = c3d_param_count(a);
    long *a_to_b = malloc((n + 1u) * sizeof *a_to_b);
    long *b_to_a = malloc((c3d_param_count(b) + 1u) * sizeof *b_to_a);
    groups_missing(r, a, b, &r->groups_a, 1);
    groups_missing(r, b, a, &r->groups_b, 0);
    if (a_to_b == NULL || b_to_a == NULL || cli_pair_params(a, b, a_to_b, b_to_a, NULL) != 0) {
        r->failed = 1;
        free(a_to_b);
        free(b_to_a);
        return;
    }
    params_missing(r, a, a_to_b, &r->params_a, 1);
    params_missing(r, b, b_to_a, &r->params_b, 0);
    for (i = 0; i < n; i++) {
        const c3d_param *x = c3d_param_at(a, i);
        if (a_to_b[i] >= 0 && !is_encoding_param(x))
            compare_param(r, x, c3d_param_at(b, (size_t)a_to_b[i]));
    }
    free(a_to_b);
    free(b_to_a);
}

/* ---- labels -------------------------------------------------------------- */

/* Points or channels: their labels, and the library's lookup by label
 * (case-insensitive; the library makes repeated labels unique, LABEL_2...). */
typedef struct item_kind {
    const char *(*label)(const c3d_file *file, size_t i);
    /* out[i]: the item of file with other's label i, or -1 (hashed: a
     * file may declare 65535 points) */
    c3d_status (*match)(const c3d_file *file, const c3d_file *other, long *out, size_t cap);
} item_kind;

static const item_kind points_kind = {c3d_point_label, c3d_point_match};
static const item_kind channels_kind = {c3d_analog_label, c3d_analog_match};

/* For each of own's nown items, the item of `other` with its label (-1:
 * none); NULL after marking the report failed. */
static long *match_items(diff_report *r, const c3d_file *own, size_t nown, const c3d_file *other,
                         const item_kind *kind)
{
    long *m = malloc((nown + 1u) * sizeof *m);
    if (m == NULL || kind->match(other, own, m, nown) != C3D_OK) {
        free(m);
        r->failed = 1;
        return NULL;
    }
    return m;
}

static void labels_missing(diff_report *r, const c3d_file *own, size_t nown, const long *match,
                           const item_kind *kind, list *only)
{
    size_t i;
    for (i = 0; match != NULL && i < nown; i++)
        if (match[i] < 0) {
            const char *name = kind->label(own, i);
            list_push(r, only, &name);
        }
}

/* ---- points -------------------------------------------------------------- */

/* The frames both files number alike: rows [row_a, row_a + n) of A are
 * rows [row_b, row_b + n) of B. */
typedef struct overlap {
    uint64_t row_a, row_b, n, first_frame;
} overlap;

static overlap common_frames(const c3d_info *ia, const c3d_info *ib)
{
    overlap o;
    uint64_t lo = ia->first_frame > ib->first_frame ? ia->first_frame : ib->first_frame;
    uint64_t end_a = (uint64_t)ia->first_frame + ia->frames;
    uint64_t end_b = (uint64_t)ib->first_frame + ib->frames;
    uint64_t end = end_a < end_b ? end_a : end_b;
    o.first_frame = lo;
    o.n = end > lo ? end - lo : 0;
    o.row_a = lo - ia->first_frame;
    o.row_b = lo - ib->first_frame;
    return o;
}

static void compare_point(diff_report *r, const overlap *o, const c3d_file *a, const c3d_info *ia,
                          size_t pa, const c3d_file *b, const c3d_info *ib, size_t pb)
{
    const float *xa = c3d_points(a), *xb = c3d_points(b);
    const float *ra = c3d_residuals(a), *rb = c3d_residuals(b);
    series_diff d;
    uint64_t k;
    memset(&d, 0, sizeof d);
    d.label = c3d_point_label(a, pa);
    for (k = 0; k < o->n; k++) {
        uint64_t at_a = (o->row_a + k) * ia->points + pa;
        uint64_t at_b = (o->row_b + k) * ib->points + pb;
        const float *p = xa + at_a * 3u, *q = xb + at_b * 3u;
        int valid_a = !isnan(p[0]), valid_b = !isnan(q[0]), differs = 0, c;
        if (valid_a != valid_b) {
            if (valid_a)
                d.only_a++;
            else
                d.only_b++;
            differs = 1;
        } else if (valid_a) {
            double dr = abs_diff((double)ra[at_a], (double)rb[at_b]);
            for (c = 0; c < 3; c++) {
                double dc = abs_diff((double)p[c], (double)q[c]);
                if (!within((double)p[c], (double)q[c], r->tol)) differs = 1;
                if (dc > d.max_abs) d.max_abs = dc;
            }
            if (!within((double)ra[at_a], (double)rb[at_b], r->tol)) differs = 1;
            if (dr > d.second_max) d.second_max = dr;
        }
        if (differs) {
            if (d.count == 0) d.first = o->first_frame + k;
            d.count++;
        }
    }
    if (d.count > 0) list_push(r, &r->points, &d);
}

static void compare_points(diff_report *r, const c3d_file *a, const c3d_info *ia, const c3d_file *b,
                           const c3d_info *ib)
{
    overlap o = common_frames(ia, ib);
    size_t i;
    long *ab = match_items(r, a, ia->points, b, &points_kind);
    long *ba = match_items(r, b, ib->points, a, &points_kind);
    labels_missing(r, a, ia->points, ab, &points_kind, &r->points_a);
    labels_missing(r, b, ib->points, ba, &points_kind, &r->points_b);
    r->compared_frames = o.n;
    if (ab != NULL && o.n > 0 && c3d_points(a) != NULL && c3d_points(b) != NULL &&
        c3d_residuals(a) != NULL && c3d_residuals(b) != NULL)
        for (i = 0; i < ia->points; i++)
            if (ab[i] >= 0) compare_point(r, &o, a, ia, i, b, ib, (size_t)ab[i]);
    free(ab);
    free(ba);
}

/* ---- analog -------------------------------------------------------------- */

static void compare_channel(diff_report *r, const overlap *o, const c3d_file *a, const c3d_info *ia,
                            size_t ca, const c3d_file *b, const c3d_info *ib, size_t cb)
{
    const double *pa = c3d_analog_physical(a), *pb = c3d_analog_physical(b);
    const float *wa = c3d_analog_raw(a), *wb = c3d_analog_raw(b);
    uint64_t spf = ia->samples_per_frame, n = o->n * spf, s;
    uint64_t sa = o->row_a * spf, sb = o->row_b * spf;
    series_diff d;
    memset(&d, 0, sizeof d);
    d.label = c3d_analog_label(a, ca);
    for (s = 0; s < n; s++) {
        uint64_t at_a = (sa + s) * ia->analog_channels + ca;
        uint64_t at_b = (sb + s) * ib->analog_channels + cb;
        double u = pa[at_a], v = pb[at_b];
        double ru = (double)wa[at_a], rv = (double)wb[at_b];
        if (!within(u, v, r->tol)) {
            if (d.count == 0) d.first = sa + s;
            d.count++;
        }
        if (abs_diff(u, v) > d.max_abs) d.max_abs = abs_diff(u, v);
        if (!within(ru, rv, r->tol)) d.second_count++;
        if (abs_diff(ru, rv) > d.second_max) d.second_max = abs_diff(ru, rv);
    }
    if (d.count > 0 || d.second_count > 0) list_push(r, &r->channels, &d);
}

static void compare_analog(diff_report *r, const c3d_file *a, const c3d_info *ia, const c3d_file *b,
                           const c3d_info *ib)
{
    overlap o = common_frames(ia, ib);
    size_t i;
    long *ab = match_items(r, a, ia->analog_channels, b, &channels_kind);
    long *ba = match_items(r, b, ib->analog_channels, a, &channels_kind);
    labels_missing(r, a, ia->analog_channels, ab, &channels_kind, &r->channels_a);
    labels_missing(r, b, ib->analog_channels, ba, &channels_kind, &r->channels_b);
    free(ba);
    /* samples pair up only at the same number per frame */
    r->analog_compared = ia->samples_per_frame == ib->samples_per_frame;
    if (!r->analog_compared || ab == NULL) {
        free(ab);
        return;
    }
    r->compared_samples = o.n * ia->samples_per_frame;
    if (r->compared_samples == 0 || c3d_analog_physical(a) == NULL ||
        c3d_analog_physical(b) == NULL || c3d_analog_raw(a) == NULL || c3d_analog_raw(b) == NULL) {
        free(ab);
        return;
    }
    for (i = 0; i < ia->analog_channels; i++) {
        long j = ab[i];
        if (j >= 0) compare_channel(r, &o, a, ia, i, b, ib, (size_t)j);
    }
    free(ab);
}

/* ---- force plates --------------------------------------------------------- */

#define PLATE_CHUNK 4096u

/* Largest |x - y| over n components, and whether any is beyond tol (NaN
 * pairs only with NaN: a CoP defined in one file only differs). */
static int vector_differs(const double *x, const double *y, size_t n, double tol, double *max)
{
    size_t i;
    int differs = 0;
    for (i = 0; i < n; i++) {
        if (!within(x[i], y[i], tol)) differs = 1;
        if (abs_diff(x[i], y[i]) > *max) *max = abs_diff(x[i], y[i]);
    }
    return differs;
}

static void compare_plate(diff_report *r, const c3d_file *a, uint64_t sa, const c3d_file *b,
                          uint64_t sb, uint64_t n, size_t plate)
{
    c3d_force_sample *x = malloc(PLATE_CHUNK * sizeof *x), *y = malloc(PLATE_CHUNK * sizeof *y);
    plate_diff d;
    uint64_t done = 0;
    memset(&d, 0, sizeof d);
    d.plate = plate + 1u;
    if (x == NULL || y == NULL) {
        r->failed = 1;
        n = 0;
    }
    while (done < n) {
        size_t want = n - done < PLATE_CHUNK ? (size_t)(n - done) : PLATE_CHUNK, i;
        if (c3d_plate_forces(a, plate, NULL, sa + done, want, x, NULL) != C3D_OK ||
            c3d_plate_forces(b, plate, NULL, sb + done, want, y, NULL) != C3D_OK) {
            r->failed = 1; /* (both plates were usable: memory) */
            break;
        }
        for (i = 0; i < want; i++) {
            int differs = 0, q;
            for (q = 0; q < PLATE_QUANTITIES; q++) {
                const double *u =
                    (const double *)(const void *)((const char *)&x[i] + plate_quantity[q].offset);
                const double *v =
                    (const double *)(const void *)((const char *)&y[i] + plate_quantity[q].offset);
                differs |= vector_differs(u, v, plate_quantity[q].n, r->tol, &d.max[q]);
            }
            if (differs && d.count++ == 0) d.first = sa + done + i;
        }
        done += want;
    }
    free(x);
    free(y);
    if (d.count > 0) list_push(r, &r->plates, &d);
}

/* NULL when plate i of file can be modelled, else why not (static). */
static const char *plate_problem(const c3d_file *file, size_t i)
{
    c3d_plate p;
    c3d_error err;
    memset(&err, 0, sizeof err);
    if (c3d_plate_at(file, i, &p, &err) == C3D_OK) return NULL;
    return err.message ? err.message : "unusable plate";
}

static void compare_forces(diff_report *r, const c3d_file *a, const c3d_info *ia, const c3d_file *b,
                           const c3d_info *ib)
{
    overlap o = common_frames(ia, ib);
    size_t na = c3d_plate_count(a), nb = c3d_plate_count(b), i;
    uint64_t spf = ia->samples_per_frame;
    for (i = nb; i < na; i++) list_push(r, &r->plates_a, &(size_t){i + 1u});
    for (i = na; i < nb; i++) list_push(r, &r->plates_b, &(size_t){i + 1u});
    for (i = 0; i < na && i < nb; i++) {
        const char *pa = plate_problem(a, i), *pb = plate_problem(b, i);
        /* a plate unusable in both files for the same reason is no
         * difference: the two files say the same thing about it */
        if ((pa || pb) && !(pa && pb && strcmp(pa, pb) == 0)) {
            if (pa) list_push(r, &r->unusable_a, &(plate_unusable){i + 1u, pa});
            if (pb) list_push(r, &r->unusable_b, &(plate_unusable){i + 1u, pb});
        }
        /* outputs pair up only at the same samples per frame */
        if (!pa && !pb && r->analog_compared && o.n > 0)
            compare_plate(r, a, o.row_a * spf, b, o.row_b * spf, o.n * spf, i);
    }
}

/* ---- events -------------------------------------------------------------- */

static int same_event(const c3d_event *x, const c3d_event *y, double tol)
{
    return strcmp(x->label, y->label) == 0 && strcmp(x->context, y->context) == 0 &&
           within(x->time, y->time, tol);
}

/* Events of `own` with no unpaired equal event in `other` go to `only`. */
static void events_missing(diff_report *r, const c3d_file *own, const c3d_file *other, list *only)
{
    size_t n = c3d_event_count(own), m = c3d_event_count(other), i, j;
    unsigned char *used = calloc(m + 1u, 1);
    if (used == NULL) {
        r->failed = 1;
        return;
    }
    for (i = 0; i < n; i++) {
        c3d_event x, y;
        int found = 0;
        if (c3d_event_at(own, i, &x) != C3D_OK) continue;
        for (j = 0; j < m && !found; j++)
            if (!used[j] && c3d_event_at(other, j, &y) == C3D_OK && same_event(&x, &y, r->tol)) {
                used[j] = 1;
                found = 1;
            }
        if (!found) {
            event_entry e;
            e.label = x.label;
            e.context = x.context;
            e.time = x.time;
            list_push(r, only, &e);
        }
    }
    free(used);
}

/* ---- text output --------------------------------------------------------- */

static void text_field_value(FILE *out, const field_diff *d, int b)
{
    if (d->sa != NULL)
        text_quoted(out, b ? d->sb : d->sa);
    else
        text_number(out, b ? d->b : d->a);
}

static void text_fields(FILE *out, const char *kind, const list *l, const char *what)
{
    size_t i;
    if (l->count == 0) return;
    fprintf(out, "%s: %zu %s%s differ%s:", kind, l->count, what, l->count == 1 ? "" : "s",
            l->count == 1 ? "s" : "");
    for (i = 0; i < l->count && i < DIFF_SHOWN; i++) {
        const field_diff *d = list_at(l, i);
        fprintf(out, "%s %s ", i ? "," : "", d->field);
        text_field_value(out, d, 0);
        fputs(" vs ", out);
        text_field_value(out, d, 1);
    }
    if (l->count > DIFF_SHOWN) fprintf(out, ", and %zu more", l->count - DIFF_SHOWN);
    fputc('\n', out);
}

/* " only in A (N): n1, n2, ..." for a list of names. */
static void text_names(FILE *out, const char *side, const list *l, int owned)
{
    size_t i;
    if (l->count == 0) return;
    fprintf(out, "; only in %s (%zu):", side, l->count);
    for (i = 0; i < l->count && i < DIFF_SHOWN; i++) {
        const char *s = owned ? *(char *const *)list_at(l, i) : *(const char *const *)list_at(l, i);
        fputs(i ? ", " : " ", out);
        text_one_line(out, s); /* labels and names come from the files */
    }
    if (l->count > DIFF_SHOWN) fprintf(out, ", and %zu more", l->count - DIFF_SHOWN);
}

static void text_param_what(FILE *out, const param_diff *d)
{
    static const char *const names[] = {"type", "dimensions", "values", "description"};
    unsigned bit;
    int first = 1;
    fputs(" (", out);
    for (bit = 0; bit < 4; bit++)
        if (d->what & (1u << bit)) {
            fprintf(out, "%s%s", first ? "" : " ", names[bit]);
            first = 0;
        }
    if ((d->what & PARAM_VALUES) && !isnan(d->max_abs) && d->max_abs > 0.0) {
        fputs(" by ", out);
        text_number(out, d->max_abs);
    }
    fputc(')', out);
}

static void text_params(FILE *out, const diff_report *r)
{
    size_t i;
    if (!r->params.count && !r->params_a.count && !r->params_b.count && !r->groups_a.count &&
        !r->groups_b.count)
        return;
    fprintf(out, "parameters: %zu differ", r->params.count);
    for (i = 0; i < r->params.count && i < DIFF_SHOWN; i++) {
        const param_diff *d = list_at(&r->params, i);
        fputs(i ? ", " : ": ", out);
        text_one_line(out, d->name);
        text_param_what(out, d);
    }
    if (r->params.count > DIFF_SHOWN) fprintf(out, ", and %zu more", r->params.count - DIFF_SHOWN);
    text_names(out, "A", &r->params_a, 1);
    text_names(out, "B", &r->params_b, 1);
    if (r->groups_a.count || r->groups_b.count) {
        fputs("; groups", out);
        text_names(out, "A", &r->groups_a, 0);
        text_names(out, "B", &r->groups_b, 0);
    }
    fputc('\n', out);
}

/* compared: the frames or samples compared, or UINT64_MAX when the values
 * could not be paired at all. */
static void text_series(FILE *out, const char *kind, const char *unit_word, const list *changed,
                        const list *only_a, const list *only_b, uint64_t compared)
{
    size_t i;
    if (compared == UINT64_MAX) {
        fprintf(out, "%s: values not compared (samples per frame differ)", kind);
        text_names(out, "A", only_a, 0);
        text_names(out, "B", only_b, 0);
        fputc('\n', out);
        return;
    }
    if (!changed->count && !only_a->count && !only_b->count) return;
    fprintf(out, "%s: %zu differ over %" PRIu64 " %s", kind, changed->count, compared, unit_word);
    for (i = 0; i < changed->count && i < DIFF_SHOWN; i++) {
        const series_diff *d = list_at(changed, i);
        fputs(i ? ", " : ": ", out);
        text_one_line(out, d->label);
        fprintf(out, " (%" PRIu64 " %s from %" PRIu64 ", max ",
                d->count ? d->count : d->second_count, unit_word, d->first);
        text_number(out, d->count ? d->max_abs : d->second_max);
        if (d->only_a || d->only_b)
            fprintf(out, ", valid only in A %" PRIu64 ", only in B %" PRIu64, d->only_a, d->only_b);
        if (!d->count) fputs(", raw only", out);
        fputc(')', out);
    }
    if (changed->count > DIFF_SHOWN) fprintf(out, ", and %zu more", changed->count - DIFF_SHOWN);
    text_names(out, "A", only_a, 0);
    text_names(out, "B", only_b, 0);
    fputc('\n', out);
}

static void text_events(FILE *out, const diff_report *r)
{
    const list *sides[2] = {&r->events_a, &r->events_b};
    int s;
    size_t i;
    if (!r->events_a.count && !r->events_b.count) return;
    fputs("events:", out);
    for (s = 0; s < 2; s++) {
        const list *l = sides[s];
        if (l->count == 0) continue;
        fprintf(out, "%s only in %s (%zu):", s && r->events_a.count ? ";" : "", s ? "B" : "A",
                l->count);
        for (i = 0; i < l->count && i < DIFF_SHOWN; i++) {
            const event_entry *e = list_at(l, i);
            fputs(i ? ", " : " ", out);
            text_quoted(out, e->label);
            if (e->context[0] != '\0') {
                fputc('/', out);
                text_quoted(out, e->context);
            }
            fputs(" at ", out);
            text_number(out, e->time);
        }
        if (l->count > DIFF_SHOWN) fprintf(out, ", and %zu more", l->count - DIFF_SHOWN);
    }
    fputc('\n', out);
}

static void text_plate_numbers(FILE *out, const char *what, const list *l, int *first)
{
    size_t i;
    if (l->count == 0) return;
    fprintf(out, "%s%s:", *first ? ": " : "; ", what);
    for (i = 0; i < l->count; i++)
        fprintf(out, "%s%zu", i ? ", " : " plate ", *(const size_t *)list_at(l, i));
    *first = 0;
}

static void text_plates_unusable(FILE *out, const char *side, const list *l, int *first)
{
    size_t i;
    for (i = 0; i < l->count; i++) {
        const plate_unusable *u = list_at(l, i);
        fprintf(out, "%sunusable in %s: plate %zu (", *first ? ": " : "; ", side, u->plate);
        text_one_line(out, u->message);
        fputc(')', out);
        *first = 0;
    }
}

static void text_forces(FILE *out, const diff_report *r)
{
    size_t i;
    int first = 1;
    if (!r->forces || !(r->plates.count || r->plates_a.count || r->plates_b.count ||
                        r->unusable_a.count || r->unusable_b.count))
        return;
    fprintf(out, "forces: %zu differ", r->plates.count);
    if (r->analog_compared)
        fprintf(out, " over %" PRIu64 " samples", r->compared_samples);
    else
        fputs(" (not compared: samples per frame differ)", out);
    for (i = 0; i < r->plates.count && i < DIFF_SHOWN; i++) {
        const plate_diff *d = list_at(&r->plates, i);
        int q;
        fprintf(out, "%splate %zu (%" PRIu64 " samples from %" PRIu64 ", max", i ? ", " : ": ",
                d->plate, d->count, d->first);
        for (q = 0; q < PLATE_QUANTITIES; q++) {
            fprintf(out, "%s %s ", q ? "," : "", plate_quantity[q].text);
            text_number(out, d->max[q]);
        }
        fputc(')', out);
        first = 0;
    }
    if (r->plates.count > DIFF_SHOWN) fprintf(out, ", and %zu more", r->plates.count - DIFF_SHOWN);
    text_plate_numbers(out, "only in A", &r->plates_a, &first);
    text_plate_numbers(out, "only in B", &r->plates_b, &first);
    text_plates_unusable(out, "A", &r->unusable_a, &first);
    text_plates_unusable(out, "B", &r->unusable_b, &first);
    fputc('\n', out);
}

static void print_text(FILE *out, const diff_report *r)
{
    text_fields(out, "header", &r->header, "field");
    text_params(out, r);
    text_series(out, "points", "frames", &r->points, &r->points_a, &r->points_b,
                r->compared_frames);
    text_series(out, "analog", "samples", &r->channels, &r->channels_a, &r->channels_b,
                r->analog_compared ? r->compared_samples : UINT64_MAX);
    text_events(out, r);
    text_forces(out, r);
    /* how the values are stored: said, but not a difference */
    if (r->encoding.count > 0) text_fields(out, "note: encoding", &r->encoding, "field");
    /* layout parameters the writer repairs, their meaning compared above */
    if (r->layout.count > 0) text_fields(out, "note: layout", &r->layout, "field");
}

/* ---- JSON output --------------------------------------------------------- */

static void json_fields(FILE *out, const list *l)
{
    size_t i;
    fputc('[', out);
    for (i = 0; i < l->count; i++) {
        const field_diff *d = list_at(l, i);
        fputs(i ? ",{\"field\":" : "{\"field\":", out);
        json_string(out, d->field);
        fputs(",\"a\":", out);
        if (d->sa)
            json_string(out, d->sa);
        else
            json_number(out, d->a);
        fputs(",\"b\":", out);
        if (d->sb)
            json_string(out, d->sb);
        else
            json_number(out, d->b);
        fputc('}', out);
    }
    fputc(']', out);
}

static void json_names(FILE *out, const list *l, int owned)
{
    size_t i;
    fputc('[', out);
    for (i = 0; i < l->count; i++) {
        if (i) fputc(',', out);
        json_string(out,
                    owned ? *(char *const *)list_at(l, i) : *(const char *const *)list_at(l, i));
    }
    fputc(']', out);
}

static void json_params(FILE *out, const diff_report *r)
{
    static const char *const names[] = {"type", "dimensions", "values", "description"};
    size_t i;
    unsigned bit;
    fputs("{\"changed\":[", out);
    for (i = 0; i < r->params.count; i++) {
        const param_diff *d = list_at(&r->params, i);
        int first = 1;
        fputs(i ? ",{\"name\":" : "{\"name\":", out);
        json_string(out, d->name);
        fputs(",\"what\":[", out);
        for (bit = 0; bit < 4; bit++)
            if (d->what & (1u << bit)) {
                fprintf(out, "%s\"%s\"", first ? "" : ",", names[bit]);
                first = 0;
            }
        fputs("],\"max_abs\":", out);
        json_number(out, d->max_abs);
        fputc('}', out);
    }
    fputs("],\"only_a\":", out);
    json_names(out, &r->params_a, 1);
    fputs(",\"only_b\":", out);
    json_names(out, &r->params_b, 1);
    fputs(",\"groups_only_a\":", out);
    json_names(out, &r->groups_a, 0);
    fputs(",\"groups_only_b\":", out);
    json_names(out, &r->groups_b, 0);
    fputc('}', out);
}

static void json_series(FILE *out, const list *changed, const list *only_a, const list *only_b,
                        int analog, uint64_t compared)
{
    size_t i;
    fprintf(out, "{\"compared\":%" PRIu64 ",\"changed\":[", compared);
    for (i = 0; i < changed->count; i++) {
        const series_diff *d = list_at(changed, i);
        fputs(i ? ",{\"label\":" : "{\"label\":", out);
        json_string(out, d->label);
        fputs(",\"max_abs\":", out);
        json_number(out, d->max_abs);
        if (analog) {
            fprintf(out, ",\"samples\":%" PRIu64 ",\"first_sample\":%" PRIu64 ",\"raw_max_abs\":",
                    d->count, d->first);
            json_number(out, d->second_max);
            fprintf(out, ",\"raw_samples\":%" PRIu64 "}", d->second_count);
        } else {
            fprintf(out,
                    ",\"frames\":%" PRIu64 ",\"first_frame\":%" PRIu64 ",\"valid_only_a\":%" PRIu64
                    ",\"valid_only_b\":%" PRIu64 ",\"residual_max_abs\":",
                    d->count, d->first, d->only_a, d->only_b);
            json_number(out, d->second_max);
            fputc('}', out);
        }
    }
    fputs("],\"only_a\":", out);
    json_names(out, only_a, 0);
    fputs(",\"only_b\":", out);
    json_names(out, only_b, 0);
}

static void json_events(FILE *out, const list *l)
{
    size_t i;
    fputc('[', out);
    for (i = 0; i < l->count; i++) {
        const event_entry *e = list_at(l, i);
        fputs(i ? ",{\"label\":" : "{\"label\":", out);
        json_string(out, e->label);
        fputs(",\"context\":", out);
        json_string(out, e->context);
        fputs(",\"time\":", out);
        json_number(out, e->time);
        fputc('}', out);
    }
    fputc(']', out);
}

static void json_plate_numbers(FILE *out, const list *l)
{
    size_t i;
    fputc('[', out);
    for (i = 0; i < l->count; i++)
        fprintf(out, "%s%zu", i ? "," : "", *(const size_t *)list_at(l, i));
    fputc(']', out);
}

static void json_plates_unusable(FILE *out, const list *l)
{
    size_t i;
    fputc('[', out);
    for (i = 0; i < l->count; i++) {
        const plate_unusable *u = list_at(l, i);
        fprintf(out, "%s{\"plate\":%zu,\"message\":", i ? "," : "", u->plate);
        json_string(out, u->message);
        fputc('}', out);
    }
    fputc(']', out);
}

static void json_forces(FILE *out, const diff_report *r)
{
    size_t i;
    fprintf(out, ",\"forces\":{\"compared\":%" PRIu64 ",\"compared_values\":%s,\"changed\":[",
            r->analog_compared ? r->compared_samples : 0, r->analog_compared ? "true" : "false");
    for (i = 0; i < r->plates.count; i++) {
        const plate_diff *d = list_at(&r->plates, i);
        int q;
        fprintf(out, "%s{\"plate\":%zu,\"samples\":%" PRIu64 ",\"first_sample\":%" PRIu64,
                i ? "," : "", d->plate, d->count, d->first);
        for (q = 0; q < PLATE_QUANTITIES; q++) {
            fprintf(out, ",\"%s\":", plate_quantity[q].json);
            json_number(out, d->max[q]);
        }
        fputc('}', out);
    }
    fputs("],\"only_a\":", out);
    json_plate_numbers(out, &r->plates_a);
    fputs(",\"only_b\":", out);
    json_plate_numbers(out, &r->plates_b);
    fputs(",\"unusable_a\":", out);
    json_plates_unusable(out, &r->unusable_a);
    fputs(",\"unusable_b\":", out);
    json_plates_unusable(out, &r->unusable_b);
    fputc('}', out);
}

static void print_json(FILE *out, const diff_report *r, const char *pa, const char *pb)
{
    fputs("{\"a\":", out);
    json_string(out, pa);
    fputs(",\"b\":", out);
    json_string(out, pb);
    fprintf(out, ",\"equal\":%s,\"tolerance\":", report_differs(r) ? "false" : "true");
    json_number(out, r->tol);
    fputs(",\"encoding\":", out);
    json_fields(out, &r->encoding);
    fputs(",\"layout\":", out);
    json_fields(out, &r->layout);
    fputs(",\"header\":", out);
    json_fields(out, &r->header);
    fputs(",\"parameters\":", out);
    json_params(out, r);
    fputs(",\"points\":", out);
    json_series(out, &r->points, &r->points_a, &r->points_b, 0, r->compared_frames);
    fputs("},\"analog\":", out);
    json_series(out, &r->channels, &r->channels_a, &r->channels_b, 1, r->compared_samples);
    fprintf(out, ",\"compared_values\":%s}", r->analog_compared ? "true" : "false");
    fputs(",\"events\":{\"only_a\":", out);
    json_events(out, &r->events_a);
    fputs(",\"only_b\":", out);
    json_events(out, &r->events_b);
    fputc('}', out);
    if (r->forces) json_forces(out, r);
    fputs("}\n", out);
}

/* ---- the command --------------------------------------------------------- */

static int parse_tolerance(const char *value, double *tol)
{
    int integer;
    *tol = 0.0;
    if (value == NULL) return CLI_OK;
    if (cli_parse_number(value, strlen(value), tol, &integer) != 0 || *tol < 0.0)
        return cli_usage_error("--tolerance wants a number >= 0, not '%s'", value);
    return CLI_OK;
}

static int open_both(const cli_reading *reading, const char *pa, const char *pb, c3d_file **a,
                     c3d_info *ia, c3d_file **b, c3d_info *ib)
{
    *b = NULL;
    if (cli_open_info(reading, pa, 0, a, ia) != CLI_OK) return DIFF_FILE_ERROR;
    if (cli_open_info(reading, pb, 0, b, ib) != CLI_OK) {
        c3d_close(*a);
        *a = NULL;
        return DIFF_FILE_ERROR;
    }
    return CLI_OK;
}

static void compare_files(diff_report *r, const c3d_file *a, const c3d_info *ia, const c3d_file *b,
                          const c3d_info *ib)
{
    compare_encoding(r, a, ia, b, ib);
    compare_header(r, a, ia, b, ib);
    compare_params(r, a, b);
    compare_points(r, a, ia, b, ib);
    compare_analog(r, a, ia, b, ib);
    events_missing(r, a, b, &r->events_a);
    events_missing(r, b, a, &r->events_b);
    if (r->forces) compare_forces(r, a, ia, b, ib);
}

static int run_diff(const cli_parsed *args, FILE *out)
{
    const char *pa = args->positional[0], *pb = args->positional[1];
    int json = cli_value(args, "--json") != NULL, rc;
    double tol;
    c3d_file *a, *b;
    c3d_info ia, ib;
    diff_report r;

    if (parse_tolerance(cli_value(args, "--tolerance"), &tol) != CLI_OK) return CLI_USAGE;
    rc = open_both(&args->reading, pa, pb, &a, &ia, &b, &ib);
    if (rc != CLI_OK) return rc;
    report_init(&r, tol);
    r.forces = cli_value(args, "--forces") != NULL;
    compare_files(&r, a, &ia, b, &ib);
    if (r.failed) {
        rc = DIFF_FILE_ERROR;
        cli_file_error(pa, 0, "out of memory");
    } else {
        if (json)
            print_json(out, &r, pa, pb);
        else
            print_text(out, &r);
        rc = report_differs(&r) ? DIFF_DIFFERENT : DIFF_EQUAL;
        /* a write failure must not read as "equal" or "different" */
        if (fflush(out) != 0 || ferror(out)) {
            cli_file_error("<stdout>", 0, "write error");
            rc = DIFF_FILE_ERROR;
        }
    }
    report_free(&r);
    c3d_close(a);
    c3d_close(b);
    return rc;
}

const cli_command cmd_diff = {"diff",
                              "differences between two files, within a tolerance",
                              diff_help,
                              diff_options,
                              sizeof diff_options / sizeof diff_options[0],
                              2,
                              2,
                              run_diff};
