/*
 * c3dtool export to MATLAB .mat files through libmatio (HAVE_MATIO).
 *
 * The file holds one struct variable, c3d (docs/cli.md, "export .mat"):
 * points frames x 3 x points, residuals frames x points, analog and
 * analog_raw samples x channels, labels as cell rows of char, events as
 * fields of cells and vectors, forces as a 1 x plates struct array, and
 * parameters as a struct of groups holding a field per parameter.
 * MATLAB arrays are column-major: element (i, j, k) of an I x J x K array
 * is at i + I * (j + J * k), which is how every array below is filled.
 */
#define _POSIX_C_SOURCE 200809L /* open, getpid, unlink: the temporary file */
#include "export.h"

#ifndef HAVE_MATIO
int export_mat(const export_request *req)
{
    return cli_file_error(req->out_path, 0,
                          "MAT export needs libmatio (this c3dtool was built without it)");
}
#else

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <matio.h>

/* MATLAB's namelengthmax: longer identifiers are not valid names. */
#define MAT_NAME_MAX            63
#define FORCE_CHUNK             4096u

/* ---- sizes --------------------------------------------------------------- */

/* a * b * c elements of `size` bytes, 0 when that overflows size_t. */
static int checked_count(size_t a, size_t b, size_t c, size_t size, size_t *out)
{
    size_t n = a;
    if (b != 0 && n > SIZE_MAX / b) return -1;
    n *= b;
    if (c != 0 && n > SIZE_MAX / c) return -1;
    n *= c;
    if (size != 0 && n > SIZE_MAX / size) return -1;
    *out = n;
    return 0;
}

/* An array of n doubles (at least one, so that 0 is not a NULL). */
static double *alloc_doubles(size_t a, size_t b, size_t c)
{
    size_t n;
    if (checked_count(a, b, c, sizeof(double), &n) != 0) return NULL;
    return malloc(n == 0 ? sizeof(double) : n * sizeof(double));
}

/* ---- variables ----------------------------------------------------------- */

/* A double array of the given dimensions; data copied (NULL: empty). */
static matvar_t *mat_doubles(int rank, size_t *dims, const double *data)
{
    size_t n = 1;
    int i;
    for (i = 0; i < rank; i++) n *= dims[i];
    return Mat_VarCreate(NULL, MAT_C_DOUBLE, MAT_T_DOUBLE, rank, dims,
                         n == 0 ? NULL : (void *)(uintptr_t)data, 0);
}

static matvar_t *mat_matrix(size_t rows, size_t cols, const double *data)
{
    size_t dims[2];
    dims[0] = rows;
    dims[1] = cols;
    return mat_doubles(2, dims, data);
}

static matvar_t *mat_scalar(double v)
{
    return mat_matrix(1, 1, &v);
}

/* A char row vector (1 x strlen(s)). */
/* s as valid UTF-8 (a byte that is no UTF-8 read as Latin-1, the rule of
 * the JSON output); *chars gets the number of characters.  NULL when out
 * of memory. */
static char *utf8_of(const char *str, size_t *chars)
{
    const unsigned char *s = (const unsigned char *)str;
    size_t k = 0, n = 0;
    unsigned char *u = malloc(2u * strlen(str) + 1u); /* a byte gives at most 2 */
    if (u == NULL) return NULL;
    while (*s) {
        uint32_t cp;
        size_t used = cli_utf8_decode(s, &cp);
        if (used == 0) {
            u[k++] = (unsigned char)(0xc0u | (*s >> 6));
            u[k++] = (unsigned char)(0x80u | (*s & 0x3fu));
            used = 1;
        } else {
            memcpy(u + k, s, used);
            k += used;
        }
        s += used;
        n++;
    }
    u[k] = '\0';
    *chars = n;
    return (char *)u;
}

/* A char row vector.  Plain ASCII is stored as bytes; anything else as
 * UTF-8 declared with its character count (miUTF8 in v5, which MATLAB,
 * Octave and SciPy read; matio turns it into UTF-16 for v7.3).  Declaring
 * the byte length, as before, gave files SciPy refused ("buffer is too
 * small for requested array"). */
static matvar_t *mat_string(const char *s)
{
    size_t dims[2], i, n = 0;
    char *u;
    matvar_t *v;
    dims[0] = 1;
    dims[1] = strlen(s);
    for (i = 0; i < dims[1] && (unsigned char)s[i] < 0x80; i++)
        ;
    if (i == dims[1])
        return Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UINT8, 2, dims,
                             dims[1] == 0 ? NULL : (void *)(uintptr_t)s, 0);
    u = utf8_of(s, &n);
    if (u == NULL) return NULL;
    dims[1] = n;
    v = Mat_VarCreate(NULL, MAT_C_CHAR, MAT_T_UTF8, 2, dims, u, 0);
    free(u);
    return v;
}

/* An empty cell array of the given dimensions, filled by set_cell. */
static matvar_t *mat_cell(int rank, size_t *dims)
{
    return Mat_VarCreate(NULL, MAT_C_CELL, MAT_T_CELL, rank, dims, NULL, 0);
}

/* Puts value (owned from here on) in cell i; -1 when value is NULL. */
static int set_cell(matvar_t *cell, size_t i, matvar_t *value)
{
    if (value == NULL) return -1;
    Mat_VarSetCell(cell, (int)i, value);
    return 0;
}

typedef const char *(*string_at_fn)(const c3d_file *file, size_t i);

/* A 1 x n cell of char: string_at(file, index[k]) (index NULL: k). */
static matvar_t *mat_cellstr(const c3d_file *file, string_at_fn string_at, const uint32_t *index,
                             size_t n)
{
    size_t dims[2], k;
    matvar_t *cell;
    dims[0] = 1;
    dims[1] = n;
    cell = mat_cell(2, dims);
    if (cell == NULL) return NULL;
    for (k = 0; k < n; k++) {
        const char *s = string_at(file, index ? index[k] : k);
        if (set_cell(cell, k, mat_string(s ? s : "")) != 0) {
            Mat_VarFree(cell);
            return NULL;
        }
    }
    return cell;
}

/* A 1 x 1 struct with no fields yet (name: NULL but for the variable). */
static matvar_t *mat_named_struct(const char *name)
{
    size_t dims[2] = {1, 1};
    return Mat_VarCreateStruct2(name, 2, dims, NULL);
}

static matvar_t *mat_struct(void)
{
    return mat_named_struct(NULL);
}

/* Adds field `name` = value (owned from here on) to element i of s. */
static int set_field(matvar_t *s, const char *name, size_t i, matvar_t *value)
{
    if (value == NULL) return -1;
    if (Mat_VarGetStructFieldByName(s, name, 0) == NULL && Mat_VarAddStructField(s, name) != 0) {
        Mat_VarFree(value);
        return -1;
    }
    if (Mat_VarSetStructFieldByName(s, name, i, value) == NULL &&
        Mat_VarGetStructFieldByName(s, name, i) != value) {
        Mat_VarFree(value);
        return -1;
    }
    return 0;
}

/* ---- MATLAB names -------------------------------------------------------- */

/* C3D group and parameter names become MATLAB identifiers: a character
 * other than a letter, digit or '_' becomes '_', a name not starting with
 * a letter gets an 'x' in front, the result is cut at 63 characters, and
 * a name already taken in the same struct gets _2, _3, ... */
static void matlab_base_name(const char *in, char out[MAT_NAME_MAX + 1])
{
    size_t n = 0;
    const unsigned char *p = (const unsigned char *)in;
    if (!((*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z'))) out[n++] = 'x';
    for (; *p != '\0' && n < MAT_NAME_MAX; p++) {
        int ok = (*p >= 'A' && *p <= 'Z') || (*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') ||
                 *p == '_';
        out[n++] = ok ? (char)*p : '_';
    }
    out[n] = '\0';
}

/* The names taken in one struct, hashed, each with the next suffix to
 * try when it is taken again: names that differ only in characters that
 * become '_' ("A-+", "A.*", ...) probed _2, _3, ... through a pass over
 * the fields each (4000 such parameters: 30 s). */
typedef struct name_entry {
    char name[MAT_NAME_MAX + 1]; /* "" = free */
    unsigned next;
} name_entry;

typedef struct name_set {
    name_entry *e;
    size_t cap, count;
} name_set;

static size_t name_slot(const name_set *t, const char *name)
{
    uint64_t h = 1469598103934665603u;
    const unsigned char *p;
    size_t i;
    for (p = (const unsigned char *)name; *p; p++) h = (h ^ *p) * 1099511628211u;
    for (i = (size_t)h & (t->cap - 1); t->e[i].name[0] != '\0' && strcmp(t->e[i].name, name) != 0;
         i = (i + 1) & (t->cap - 1))
        ;
    return i;
}

static int name_add(name_set *t, const char *name)
{
    if (2 * (t->count + 1) > t->cap) {
        name_set bigger;
        size_t i;
        bigger.cap = t->cap ? 2 * t->cap : 64;
        bigger.count = t->count;
        bigger.e = calloc(bigger.cap, sizeof *bigger.e);
        if (bigger.e == NULL) return -1;
        for (i = 0; i < t->cap; i++)
            if (t->e[i].name[0] != '\0') bigger.e[name_slot(&bigger, t->e[i].name)] = t->e[i];
        free(t->e);
        *t = bigger;
    }
    {
        name_entry *e = &t->e[name_slot(t, name)];
        strcpy(e->name, name);
        e->next = 2;
        t->count++;
    }
    return 0;
}

static int name_taken(const name_set *t, const char *name)
{
    return t->cap > 0 && t->e[name_slot(t, name)].name[0] != '\0';
}

/* out: in as a MATLAB name not yet in `taken` (then added); -1 when out of
 * memory.  A suffix tried once stays taken: the next one starts after it. */
static int matlab_unique_name(name_set *taken, const char *in, char out[MAT_NAME_MAX + 1])
{
    char base[MAT_NAME_MAX + 1];
    unsigned k;
    matlab_base_name(in, base);
    strcpy(out, base);
    if (!name_taken(taken, base)) return name_add(taken, out);
    for (k = taken->e[name_slot(taken, base)].next; name_taken(taken, out); k++) {
        char suffix[16];
        int len = snprintf(suffix, sizeof suffix, "_%u", k);
        size_t keep = strlen(base);
        if (keep > (size_t)(MAT_NAME_MAX - len)) keep = (size_t)(MAT_NAME_MAX - len);
        memcpy(out, base, keep);
        memcpy(out + keep, suffix, (size_t)len + 1u);
    }
    taken->e[name_slot(taken, base)].next = k;
    return name_add(taken, out);
}

/* A field known to be new (its name from matlab_unique_name): no search
 * of the fields by name. */
static int add_new_field(matvar_t *s, const char *name, matvar_t *value)
{
    if (value == NULL) return -1;
    if (Mat_VarAddStructField(s, name) != 0) {
        Mat_VarFree(value);
        return -1;
    }
    /* returns the field's previous value (none): check that it is set */
    Mat_VarSetStructFieldByIndex(s, Mat_VarGetNumberOfFields(s) - 1u, 0, value);
    if (Mat_VarGetStructFieldByIndex(s, Mat_VarGetNumberOfFields(s) - 1u, 0) != value) {
        Mat_VarFree(value);
        return -1;
    }
    return 0;
}

/* ---- the selection ------------------------------------------------------- */

typedef struct mat_view {
    const export_request *req;
    c3d_info info;
    uint64_t rows;         /* frames exported                     */
    uint64_t first_sample; /* analog samples of those frames      */
    uint64_t samples;
    int identity;                              /* req->axes is the identity           */
    size_t points_left_out, channels_left_out; /* a file without frames */
} mat_view;

static void rotate(const mat_view *v, const double in[3], double out[3])
{
    int i;
    if (v->identity) {
        for (i = 0; i < 3; i++) out[i] = in[i];
        return;
    }
    export_rotate(v->req, in, out);
}

static int axes_are_identity(const double axes[3][3])
{
    int i, j;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            if (axes[i][j] != (i == j ? 1.0 : 0.0)) return 0;
    return 1;
}

/* ---- points and analog --------------------------------------------------- */

/* frames x 3 x points: c3d.points(:, :, k) is point k's trajectory. */
static matvar_t *build_points(const mat_view *v)
{
    const float *xyz = c3d_points(v->req->file);
    const cli_selection *sel = &v->req->points;
    size_t dims[3], r, k;
    double *data;
    matvar_t *var;
    dims[0] = (size_t)v->rows;
    dims[1] = 3;
    dims[2] = sel->count;
    data = alloc_doubles(dims[0], 3, dims[2]);
    if (data == NULL) return NULL;
    for (k = 0; k < sel->count; k++)
        for (r = 0; r < dims[0]; r++) {
            const float *p = xyz + ((v->req->frame_lo + r) * v->info.points + sel->index[k]) * 3u;
            double lab[3], out[3];
            int c;
            for (c = 0; c < 3; c++) lab[c] = (double)p[c];
            rotate(v, lab, out);
            for (c = 0; c < 3; c++)
                data[r + dims[0] * ((size_t)c + 3u * k)] = out[c] * v->req->length_factor;
        }
    var = mat_doubles(3, dims, data);
    free(data);
    return var;
}

/* frames x points; the -1 of invalid points stays -1 (a marker, not a length). */
static matvar_t *build_residuals(const mat_view *v)
{
    const float *res = c3d_residuals(v->req->file);
    const cli_selection *sel = &v->req->points;
    size_t rows = (size_t)v->rows, r, k;
    double *data = alloc_doubles(rows, sel->count, 1);
    matvar_t *var;
    if (data == NULL) return NULL;
    for (k = 0; k < sel->count; k++)
        for (r = 0; r < rows; r++) {
            double x = (double)res[(v->req->frame_lo + r) * v->info.points + sel->index[k]];
            data[r + rows * k] = x < 0.0 ? x : x * v->req->length_factor;
        }
    var = mat_matrix(rows, sel->count, data);
    free(data);
    return var;
}

/* samples x channels of the physical (raw == 0) or raw values. */
static matvar_t *build_analog(const mat_view *v, int raw)
{
    const cli_selection *sel = &v->req->channels;
    size_t rows = (size_t)v->samples, s, k;
    double *data = alloc_doubles(rows, sel->count, 1);
    const double *phys = c3d_analog_physical(v->req->file);
    const float *stored = c3d_analog_raw(v->req->file);
    uint32_t nch = v->info.analog_channels;
    matvar_t *var;
    if (data == NULL) return NULL;
    for (k = 0; k < sel->count; k++)
        for (s = 0; s < rows; s++) {
            uint64_t at = (v->first_sample + s) * nch + sel->index[k];
            data[s + rows * k] = raw ? (double)stored[at] : phys[at];
        }
    var = mat_matrix(rows, sel->count, data);
    free(data);
    return var;
}

/* ---- events -------------------------------------------------------------- */

/* label and context (1 x n cells), time and frame (1 x n), all events. */
static matvar_t *build_events(const c3d_file *file, c3d_time_base time_base)
{
    size_t n = c3d_event_count(file), i, dims[2];
    matvar_t *s = mat_struct(), *labels, *contexts;
    double *times = alloc_doubles(n, 1, 1), *frames = alloc_doubles(n, 1, 1);
    int rc = 0;
    dims[0] = 1;
    dims[1] = n;
    labels = mat_cell(2, dims);
    contexts = mat_cell(2, dims);
    if (s == NULL || times == NULL || frames == NULL || labels == NULL || contexts == NULL) rc = -1;
    for (i = 0; rc == 0 && i < n; i++) {
        c3d_event e;
        if (c3d_event_at(file, i, &e) != C3D_OK) {
            rc = -1;
            break;
        }
        times[i] = c3d_event_time(file, &e, time_base);
        frames[i] = (double)e.frame;
        rc |= set_cell(labels, i, mat_string(e.label));
        rc |= set_cell(contexts, i, mat_string(e.context));
    }
    if (rc == 0) {
        rc |= set_field(s, "label", 0, labels);
        labels = NULL;
        rc |= set_field(s, "context", 0, contexts);
        contexts = NULL;
        rc |= set_field(s, "time", 0, mat_matrix(1, n, times));
        rc |= set_field(s, "frame", 0, mat_matrix(1, n, frames));
    }
    free(times);
    free(frames);
    if (labels) Mat_VarFree(labels);
    if (contexts) Mat_VarFree(contexts);
    if (rc != 0 && s != NULL) {
        Mat_VarFree(s);
        return NULL;
    }
    return s;
}

/* ---- forces -------------------------------------------------------------- */

typedef struct plate_arrays {
    double *force, *moment, *cop, *free_moment;
} plate_arrays;

static void free_plate_arrays(plate_arrays *a)
{
    free(a->force);
    free(a->moment);
    free(a->cop);
    free(a->free_moment);
}

/* Sample `row` of n into the samples x 3 arrays, axes and length applied. */
static void store_sample(const mat_view *v, const c3d_force_sample *s, size_t row, size_t n,
                         plate_arrays *a)
{
    double f[3], m[3], cop[3];
    double len = v->req->length_factor;
    int c;
    rotate(v, s->force, f);
    rotate(v, s->moment, m);
    rotate(v, s->cop, cop);
    for (c = 0; c < 3; c++) {
        a->force[row + n * (size_t)c] = f[c];
        a->moment[row + n * (size_t)c] = m[c] * len; /* N x length */
        a->cop[row + n * (size_t)c] = cop[c] * len;
    }
    a->free_moment[row] = s->free_moment * len;
}

/* The samples of plate p over the exported frames; on a library error
 * *message is set and the arrays stay unfilled. */
static int plate_samples(const mat_view *v, size_t p, plate_arrays *a, const char **message)
{
    size_t n = (size_t)v->samples, done = 0;
    c3d_force_sample *chunk = malloc(FORCE_CHUNK * sizeof *chunk);
    if (chunk == NULL) return -1;
    while (done < n) {
        size_t want = n - done < FORCE_CHUNK ? n - done : FORCE_CHUNK, i;
        c3d_error err;
        c3d_status st;
        memset(&err, 0, sizeof err);
        st = c3d_plate_forces(v->req->file, p, NULL, v->first_sample + done, want, chunk, &err);
        if (st != C3D_OK) {
            *message = err.message ? err.message : c3d_strerror(st);
            break;
        }
        for (i = 0; i < want; i++) store_sample(v, &chunk[i], done + i, n, a);
        done += want;
    }
    free(chunk);
    return 0;
}

/* Element `slot` of the forces struct array, for plate p: plate (its
 * 1-based number), force, moment, cop (samples x 3), free_moment
 * (samples x 1), error ("" or why the plate has no values). */
static int build_plate(const mat_view *v, matvar_t *forces, size_t slot, size_t p)
{
    size_t n = (size_t)v->samples, rows;
    plate_arrays a;
    const char *message = "";
    c3d_plate plate;
    c3d_error err;
    int rc = 0;
    memset(&err, 0, sizeof err);
    if (c3d_plate_at(v->req->file, p, &plate, &err) != C3D_OK) {
        message = err.message ? err.message : "unusable plate";
        n = 0; /* no arrays for a plate without values */
    }
    a.force = alloc_doubles(n, 3, 1);
    a.moment = alloc_doubles(n, 3, 1);
    a.cop = alloc_doubles(n, 3, 1);
    a.free_moment = alloc_doubles(n, 1, 1);
    if (!a.force || !a.moment || !a.cop || !a.free_moment) {
        free_plate_arrays(&a);
        return -1;
    }
    if (message[0] == '\0' && plate_samples(v, p, &a, &message) != 0) rc = -1;
    rows = message[0] == '\0' ? n : 0;
    if (rc == 0) {
        rc |= set_field(forces, "plate", slot, mat_scalar((double)p + 1.0));
        rc |= set_field(forces, "force", slot, mat_matrix(rows, 3, a.force));
        rc |= set_field(forces, "moment", slot, mat_matrix(rows, 3, a.moment));
        rc |= set_field(forces, "cop", slot, mat_matrix(rows, 3, a.cop));
        rc |= set_field(forces, "free_moment", slot, mat_matrix(rows, 1, a.free_moment));
        rc |= set_field(forces, "error", slot, mat_string(message));
    }
    free_plate_arrays(&a);
    return rc;
}

/* The forces struct array holds every usable plate and at most this many
 * unusable ones (in plate order); the others are counted in
 * c3d.forces_not_shown.  A 31 KB file declaring 65535 plates took over
 * 120 s for v7.3 with an element each. */
#define UNUSABLE_PLATES_WRITTEN 10u

/* The plates to write (*count of them), and how many are left out. */
static size_t *plates_to_write(const c3d_file *file, size_t *count, size_t *left_out)
{
    size_t n = c3d_plate_count(file), p, unusable = 0;
    size_t *which = malloc((n + 1u) * sizeof *which);
    *count = *left_out = 0;
    if (which == NULL) return NULL;
    for (p = 0; p < n; p++) {
        c3d_plate plate;
        if (c3d_plate_at(file, p, &plate, NULL) != C3D_OK &&
            unusable++ >= UNUSABLE_PLATES_WRITTEN) {
            (*left_out)++;
            continue;
        }
        which[(*count)++] = p;
    }
    return which;
}

static matvar_t *build_forces(const mat_view *v, size_t *left_out)
{
    static const char *const fields[] = {"plate",       "force", "moment", "cop",
                                         "free_moment", "error", NULL};
    size_t n, k, dims[2];
    size_t *which = plates_to_write(v->req->file, &n, left_out);
    matvar_t *forces;
    if (which == NULL) return NULL;
    dims[0] = 1;
    dims[1] = n;
    forces = Mat_VarCreateStruct2(NULL, 2, dims, fields);
    for (k = 0; forces != NULL && k < n; k++)
        if (build_plate(v, forces, k, which[k]) != 0) {
            Mat_VarFree(forces);
            forces = NULL;
        }
    free(which);
    return forces;
}

/* ---- parameters ---------------------------------------------------------- */

/* MATLAB dimensions of a numeric parameter: scalars 1 x 1, vectors 1 x n,
 * arrays as stored (C3D dimensions are first-fastest, as in MATLAB). */
static int numeric_dims(const c3d_param *param, size_t dims[C3D_MAX_DIMS])
{
    int nd = c3d_param_ndims(param), i;
    if (nd == 0) {
        dims[0] = dims[1] = 1;
        return 2;
    }
    if (nd == 1) {
        dims[0] = 1;
        dims[1] = (size_t)c3d_param_dim(param, 0);
        return 2;
    }
    for (i = 0; i < nd; i++) dims[i] = (size_t)c3d_param_dim(param, i);
    return nd;
}

static matvar_t *param_numbers(const c3d_param *param)
{
    size_t dims[C3D_MAX_DIMS], n = c3d_param_elements(param);
    int rank = numeric_dims(param, dims);
    double *values = alloc_doubles(n, 1, 1);
    matvar_t *var = NULL;
    if (values == NULL) return NULL;
    if (n == 0 || c3d_param_doubles(param, values, n) == C3D_OK)
        var = mat_doubles(rank, dims, values);
    free(values);
    return var;
}

/* One string (ndims <= 1) as char; several as a cell: 1 x n for a 2-D
 * parameter, dims 2..D for more. */
static matvar_t *param_strings(const c3d_param *param)
{
    int nd = c3d_param_ndims(param), i;
    size_t dims[C3D_MAX_DIMS], n = c3d_param_elements(param), k;
    int rank = 2;
    matvar_t *cell;
    if (nd <= 1) {
        const char *s = c3d_param_string(param, 0);
        return mat_string(s ? s : "");
    }
    dims[0] = 1;
    dims[1] = (size_t)c3d_param_dim(param, 1);
    if (nd > 2) {
        rank = nd - 1;
        for (i = 1; i < nd; i++) dims[i - 1] = (size_t)c3d_param_dim(param, i);
    }
    cell = mat_cell(rank, dims);
    if (cell == NULL) return NULL;
    for (k = 0; k < n; k++) {
        const char *s = c3d_param_string(param, k);
        if (set_cell(cell, k, mat_string(s ? s : "")) != 0) {
            Mat_VarFree(cell);
            return NULL;
        }
    }
    return cell;
}

static int add_group_params(const c3d_file *file, int id, matvar_t *group)
{
    size_t i, n = c3d_param_count(file);
    name_set taken = {NULL, 0, 0};
    int rc = 0;
    for (i = 0; i < n && rc == 0; i++) {
        const c3d_param *param = c3d_param_at(file, i);
        char name[MAT_NAME_MAX + 1];
        matvar_t *value;
        if (c3d_param_group_id(param) != id) continue;
        value =
            c3d_param_type(param) == C3D_TYPE_CHAR ? param_strings(param) : param_numbers(param);
        if (matlab_unique_name(&taken, c3d_param_name(param), name) != 0) {
            Mat_VarFree(value);
            rc = -1;
        } else {
            rc = add_new_field(group, name, value);
        }
    }
    free(taken.e);
    return rc;
}

/* A group whose id an earlier group record has already is not repeated:
 * the parameters are under the first (as c3d_find_group resolves it).
 * Ids are a signed byte negated (1..128); seen[] marks them. */
static int group_id_seen(const c3d_file *file, size_t g, int id, unsigned char seen[256])
{
    size_t i;
    if (id >= 0 && id < 256) {
        int was = seen[id];
        seen[id] = 1;
        return was;
    }
    for (i = 0; i < g; i++)
        if (c3d_group_id(c3d_group_at(file, i)) == id) return 1;
    return 0;
}

static matvar_t *build_parameters(const c3d_file *file)
{
    size_t g, n = c3d_group_count(file);
    matvar_t *all = mat_struct();
    name_set taken = {NULL, 0, 0};
    unsigned char seen[256] = {0};
    if (all == NULL) return NULL;
    for (g = 0; g < n && all != NULL; g++) {
        const c3d_group *group = c3d_group_at(file, g);
        int id = c3d_group_id(group);
        char name[MAT_NAME_MAX + 1];
        matvar_t *s;
        if (group_id_seen(file, g, id, seen)) continue;
        s = mat_struct();
        if (s == NULL || add_group_params(file, id, s) != 0 ||
            matlab_unique_name(&taken, c3d_group_name(group), name) != 0) {
            if (s) Mat_VarFree(s);
            Mat_VarFree(all);
            all = NULL;
        } else if (add_new_field(all, name, s) != 0) {
            Mat_VarFree(all);
            all = NULL;
        }
    }
    free(taken.e);
    return all;
}

/* ---- the c3d struct ------------------------------------------------------ */

static const char *point_label_at(const c3d_file *file, size_t i)
{
    return c3d_point_label(file, i);
}

static const char *analog_label_at(const c3d_file *file, size_t i)
{
    return c3d_analog_label(file, i);
}

static const char *analog_unit_at(const c3d_file *file, size_t i)
{
    return c3d_analog_unit(file, i);
}

static matvar_t *build_c3d(const mat_view *v)
{
    const export_request *req = v->req;
    const c3d_file *file = req->file;
    matvar_t *s = mat_named_struct("c3d");
    size_t plates_left_out = 0;
    int rc = 0;
    if (s == NULL) return NULL;
    rc |= set_field(s, "points", 0, build_points(v));
    rc |= set_field(s, "residuals", 0, build_residuals(v));
    rc |= set_field(s, "point_labels", 0,
                    mat_cellstr(file, point_label_at, req->points.index, req->points.count));
    rc |= set_field(
        s, "point_units", 0,
        mat_string(req->length_unit ? req->length_unit : c3d_kind_units(file, C3D_KIND_MARKER)));
    rc |= set_field(s, "point_rate", 0, mat_scalar(v->info.point_rate));
    rc |= set_field(s, "first_frame", 0,
                    mat_scalar((double)v->info.first_frame + (double)req->frame_lo));
    rc |= set_field(s, "analog", 0, build_analog(v, 0));
    rc |= set_field(s, "analog_raw", 0, build_analog(v, 1));
    rc |= set_field(s, "analog_labels", 0,
                    mat_cellstr(file, analog_label_at, req->channels.index, req->channels.count));
    rc |= set_field(s, "analog_units", 0,
                    mat_cellstr(file, analog_unit_at, req->channels.index, req->channels.count));
    rc |= set_field(s, "analog_rate", 0, mat_scalar(v->info.analog_rate));
    rc |= set_field(s, "events", 0, build_events(file, req->time_base));
    rc |= set_field(s, "forces", 0, build_forces(v, &plates_left_out));
    if (plates_left_out > 0)
        rc |= set_field(s, "forces_not_shown", 0, mat_scalar((double)plates_left_out));
    if (v->points_left_out > 0)
        rc |= set_field(s, "points_not_shown", 0, mat_scalar((double)v->points_left_out));
    if (v->channels_left_out > 0)
        rc |=
            set_field(s, "analog_channels_not_shown", 0, mat_scalar((double)v->channels_left_out));
    rc |= set_field(s, "parameters", 0, build_parameters(file));
    if (rc != 0) {
        Mat_VarFree(s);
        return NULL;
    }
    return s;
}

/* ---- writing ------------------------------------------------------------- */

/* matio reports through a process-wide logger (stderr by default); the
 * error line of the contract says what failed instead. */
static void quiet_matio_log(int level, char *message)
{
    (void)level;
    (void)message;
}

static int write_mat(const char *path, matvar_t *var, int version)
{
    enum mat_ft ft = version == 73 ? MAT_FT_MAT73 : MAT_FT_MAT5;
    mat_t *mat = Mat_CreateVer(path, NULL, ft);
    int rc;
    if (mat == NULL) return -1;
    rc = Mat_VarWrite(mat, var, MAT_COMPRESSION_ZLIB);
    if (Mat_Close(mat) != 0) rc = -1;
    return rc == 0 ? 0 : -1;
}

static int check_data(const export_request *req, const c3d_info *info)
{
    if (req->frame_end > info->frames || req->frame_lo > req->frame_end)
        return cli_file_error(req->in_path, 0, "frame range beyond the file");
    if (info->frames > 0 && info->points > 0 &&
        (c3d_points(req->file) == NULL || c3d_residuals(req->file) == NULL))
        return cli_file_error(req->in_path, 0, "no point data");
    if (c3d_analog_samples(req->file) > 0 && info->analog_channels > 0 &&
        (c3d_analog_physical(req->file) == NULL || c3d_analog_raw(req->file) == NULL))
        return cli_file_error(req->in_path, 0, "no analog data");
    return CLI_OK;
}

/* A file without frames holds no point or channel values: its declared
 * points and channels (65535 each in a few hundred bytes) get no column
 * and no label cell, only a count (their labels stay in parameters). */
static void leave_out_declared(export_request *local, mat_view *v)
{
    v->points_left_out = v->channels_left_out = 0;
    if (v->rows > 0) return;
    v->points_left_out = local->points.count;
    v->channels_left_out = local->channels.count;
    local->points.count = 0;
    local->channels.count = 0;
}

int export_mat(const export_request *in)
{
    export_request local = *in;
    const export_request *req = &local;
    mat_view v;
    matvar_t *var;
    c3d_replacement *r = NULL;
    c3d_error err;
    c3d_status st;
    int rc;

    if (req->mat_version != 5 && req->mat_version != 73)
        return cli_usage_error("--mat-version must be 5 or 7.3");
    /* the .mat file keeps every rate's own samples; averaging is for the
     * table formats */
    if (req->per_frame)
        return cli_usage_error("--rate point is not for mat (analog and forces "
                               "are kept at the analog rate)");
    st = c3d_file_info(req->file, &v.info);
    if (st != C3D_OK) return cli_file_error(req->in_path, 0, "%s", c3d_strerror(st));
    if (check_data(req, &v.info) != CLI_OK) return CLI_FAIL;
    v.req = req;
    v.rows = req->frame_end - req->frame_lo;
    v.first_sample = req->frame_lo * v.info.samples_per_frame;
    v.samples = v.rows * v.info.samples_per_frame;
    v.identity = axes_are_identity(req->axes);
    leave_out_declared(&local, &v);
    if (v.rows > SIZE_MAX / 4u || v.samples > SIZE_MAX / 4u)
        return cli_file_error(req->in_path, 0, "too many frames for memory");
    Mat_LogInitFunc("c3dtool", quiet_matio_log);
    var = build_c3d(&v);
    if (var == NULL) return cli_file_error(req->out_path, 0, "out of memory");
    if (strcmp(req->out_path, "-") == 0) {
        Mat_VarFree(var);
        return cli_usage_error("mat cannot be written to standard output");
    }
    /* matio opens a name itself: the replacement's path of its temporary
     * file (or of the special file written straight to) */
    memset(&err, 0, sizeof err);
    st = c3d_replace_begin(req->out_path,
                           req->save_flags | (req->mat_version == 73 ? C3D_REPLACE_NAMED : 0u), &r,
                           &err);
    if (st != C3D_OK) {
        Mat_VarFree(var);
        return cli_save_error(req->out_path, st, &err);
    }
    rc = write_mat(c3d_replace_write_path(r), var, req->mat_version);
    Mat_VarFree(var);
    if (rc != 0) {
        c3d_replace_abort(r);
        return cli_file_error(req->out_path, 0,
                              req->mat_version == 73 ? "cannot write MAT v7.3 (HDF5) file"
                                                     : "cannot write MAT file");
    }
    st = c3d_replace_commit(r, &err);
    if (st != C3D_OK) return cli_save_error(req->out_path, st, &err);
    return CLI_OK;
}

#endif /* HAVE_MATIO */
