/*
 * Force platforms: the plate model from FORCE_PLATFORM and, per analog
 * sample (or per frame), force, moments, centre of pressure and free moment
 * in the lab frame.  A thin layer over the public API; the formulas, units
 * and sign conventions are written out in docs/forces.md.
 *
 * Pipeline for every plate type: the plate's channels (physical values,
 * minus the ZERO baseline) give, in the plate's own frame, the force F and
 * the moment M about the plate origin O, and r, the vector from O to the
 * centre of the working surface.  From these:
 *   M_c = M + F x r                 moment about the surface centre
 *   p   = (-M_c.y / F.z, M_c.x / F.z, 0)   centre of pressure (from the centre)
 *   T_z = M_c.z - (p.x F.y - p.y F.x)     free moment about the plate z axis
 * and R (columns: the plate axes in the lab, from CORNERS) takes everything
 * to the lab.
 */
#include "c3d_internal.h"

#include <math.h>
#include <string.h>

/* ---- plate types ----------------------------------------------------------- */

/* Outputs and CAL_MATRIX size of each supported type; 0 outputs: not supported. */
static void type_layout(int type, uint32_t *outputs, uint32_t *cal)
{
    *outputs = 0;
    *cal = 0;
    switch (type) {
    case 1:
    case 2: *outputs = 6; break;
    case 3: *outputs = 8; break;
    case 4:
        *outputs = 6;
        *cal = 6;
        break;
    case 6:
        *outputs = 12;
        *cal = 12;
        break;
    case 7:
        *outputs = 8;
        *cal = 8;
        break;
    default: break;
    }
}

#define UNSUPPORTED_(n) "plate type " #n " is not supported"
static const char *const unsupported_messages[] = {
    UNSUPPORTED_(0),  UNSUPPORTED_(1),  UNSUPPORTED_(2),  UNSUPPORTED_(3),  UNSUPPORTED_(4),
    UNSUPPORTED_(5),  UNSUPPORTED_(6),  UNSUPPORTED_(7),  UNSUPPORTED_(8),  UNSUPPORTED_(9),
    UNSUPPORTED_(10), UNSUPPORTED_(11), UNSUPPORTED_(12), UNSUPPORTED_(13), UNSUPPORTED_(14),
    UNSUPPORTED_(15), UNSUPPORTED_(16), UNSUPPORTED_(17), UNSUPPORTED_(18), UNSUPPORTED_(19),
    UNSUPPORTED_(20), UNSUPPORTED_(21), UNSUPPORTED_(22), UNSUPPORTED_(23), UNSUPPORTED_(24),
    UNSUPPORTED_(25), UNSUPPORTED_(26), UNSUPPORTED_(27), UNSUPPORTED_(28), UNSUPPORTED_(29),
    UNSUPPORTED_(30), UNSUPPORTED_(31)};
#undef UNSUPPORTED_

/* "plate type N is not supported" for 0 <= N < 32, else without N. */
static const char *unsupported_message(int32_t type)
{
    size_t n = sizeof unsupported_messages / sizeof unsupported_messages[0];
    if (type >= 0 && (size_t)type < n) return unsupported_messages[type];
    return "plate type is not supported";
}

/* Types 3, 6, 7: four sensors at (+-a, +-b), a, b from ORIGIN x, y. */
static bool uses_sensors(int type)
{
    return type == 3 || type == 6 || type == 7;
}

/* ---- small vector helpers ------------------------------------------------- */

static void cross3(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static double norm3(const double a[3])
{
    return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
}

/* out = sum_k axes[k] * v[k]: plate-frame vector v in the lab. */
static void to_lab(const double axes[3][3], const double v[3], double out[3])
{
    for (int i = 0; i < 3; i++) out[i] = axes[0][i] * v[0] + axes[1][i] * v[1] + axes[2][i] * v[2];
}

/* ---- parameter access ------------------------------------------------------ */

static uint64_t section_offset(const c3d_file *f)
{
    const c3d_header *h = c3d_file_header(f);
    return h && h->parameter_block ? (uint64_t)(h->parameter_block - 1u) * C3D_BLOCK : 0;
}

/* C3D_ERR_BAD_PARAMETERS naming `name`, at the parameter's offset (or the
 * parameter section's when it is missing). */
static c3d_status bad_param(const c3d_file *f, c3d_error *err, const char *name, const c3d_param *p,
                            const char *message)
{
    return c3d__fail(err, C3D_ERR_BAD_PARAMETERS, message,
                     p ? c3d_param_offset(p) : section_offset(f), name);
}

/* A numeric parameter, or NULL with the error filled in. */
static const c3d_param *numeric(const c3d_file *f, c3d_error *err, const char *name, c3d_status *st)
{
    const c3d_param *p = c3d_find_param(f, name);
    if (!p) {
        *st = bad_param(f, err, name, NULL, "force platform parameter is missing");
        return NULL;
    }
    if (c3d_param_type(p) == C3D_TYPE_CHAR) {
        *st = bad_param(f, err, name, p, "force platform parameter is not numeric");
        return NULL;
    }
    *st = C3D_OK;
    return p;
}

/* Element i as a finite double. */
static bool finite_at(const c3d_param *p, size_t i, double *out)
{
    return c3d_param_double(p, i, out) == C3D_OK && isfinite(*out);
}

/* ---- the plate model ------------------------------------------------------- */

size_t c3d_plate_count(const c3d_file *f)
{
    if (!f) return 0;
    const c3d_param *p = c3d_find_param(f, "FORCE_PLATFORM:USED");
    uint32_t n;
    if (!p || c3d_param_type(p) == C3D_TYPE_CHAR || c3d_param_uint(p, 0, &n) != C3D_OK) return 0;
    return n <= C3D_MAX_COUNT ? n : 0; /* as c3d_file_info's force_plates */
}

static c3d_status read_type(const c3d_file *f, size_t plate, int32_t *type, c3d_error *err)
{
    c3d_status st;
    const c3d_param *p = numeric(f, err, "FORCE_PLATFORM:TYPE", &st);
    if (!p) return st;
    if (c3d_param_elements(p) <= plate)
        return bad_param(f, err, "FORCE_PLATFORM:TYPE", p,
                         "fewer plate types than FORCE_PLATFORM:USED");
    if (c3d_param_int(p, plate, type) != C3D_OK)
        return bad_param(f, err, "FORCE_PLATFORM:TYPE", p, "plate type cannot be read");
    return C3D_OK;
}

/* ---- CHANNEL laid end to end ---------------------------------------------- */

/* The first run of decimal digits in s as a number; -1 when none (or huge). */
static long first_number(const char *s)
{
    while (*s && (*s < '0' || *s > '9')) s++;
    if (!*s) return -1;
    long v = 0;
    for (; *s >= '0' && *s <= '9'; s++) {
        if (v > 100000) return -1;
        v = v * 10 + (*s - '0');
    }
    return v;
}

/* Outputs of plate k's type; 0 when the type cannot be read or is not supported. */
static uint32_t plate_outputs(const c3d_param *types, size_t k)
{
    int32_t type;
    uint32_t n, cal;
    if (c3d_param_int(types, k, &type) != C3D_OK) return 0;
    type_layout(type, &n, &cal);
    return n;
}

/* Whether CHANNEL (rows x USED) is too short for the plate types and the
 * outputs of every plate laid end to end, from CHANNEL(1,1), fit ANALOG:USED
 * with every channel's label naming its plate (the first number in the
 * label is the plate number: "F1X", "F2Z4").  Some exporters (EVaRT) write
 * six rows for every plate, type-3 plates included.  *start (may be NULL)
 * receives the 1-based first channel of plate `plate`, *total the channels
 * the layout spans. */
static bool laid_end_to_end(const c3d_file *f, const c3d_param *chan, size_t rows, size_t plate,
                            uint32_t *start, uint32_t *total)
{
    const c3d_param *types = c3d_find_param(f, "FORCE_PLATFORM:TYPE");
    size_t nplates = c3d_plate_count(f);
    int32_t c;
    if (!types || c3d_param_type(types) == C3D_TYPE_CHAR || c3d_param_elements(types) < nplates ||
        c3d_param_int(chan, 0, &c) != C3D_OK || c < 1)
        return false;
    c3d_info info;
    c3d_file_info(f, &info);
    bool short_rows = false;
    uint64_t next = (uint64_t)c;
    for (size_t k = 0; k < nplates; k++) {
        uint32_t n = plate_outputs(types, k);
        if (n == 0) return false;
        if (n > rows) short_rows = true;
        if (k == plate && start) *start = (uint32_t)next;
        for (uint32_t j = 0; j < n; j++, next++) {
            if (next > info.analog_channels) return false;
            const char *label = c3d_analog_label(f, (size_t)(next - 1u));
            if (!label || first_number(label) != (long)(k + 1u)) return false;
        }
    }
    if (total) *total = (uint32_t)(next - (uint64_t)c);
    return short_rows;
}

static c3d_status read_channels(const c3d_file *f, size_t plate, c3d_plate *out, c3d_error *err)
{
    static const char name[] = "FORCE_PLATFORM:CHANNEL";
    c3d_status st;
    const c3d_param *p = numeric(f, err, name, &st);
    if (!p) return st;
    size_t rows = c3d_param_ndims(p) >= 1 ? (size_t)c3d_param_dim(p, 0) : 1;
    uint32_t start;
    if (rows > 0 && laid_end_to_end(f, p, rows, plate, &start, NULL)) {
        for (uint32_t j = 0; j < out->nchannels; j++) out->channels[j] = start - 1u + j;
        return C3D_OK;
    }
    if (rows < out->nchannels)
        return bad_param(f, err, name, p,
                         "first dimension is smaller than the plate type's output count");
    if (c3d_param_elements(p) / rows <= plate)
        return bad_param(f, err, name, p, "fewer channel columns than FORCE_PLATFORM:USED");
    c3d_info info;
    c3d_file_info(f, &info);
    for (uint32_t j = 0; j < out->nchannels; j++) {
        int32_t c;
        if (c3d_param_int(p, plate * rows + j, &c) != C3D_OK || c < 1 ||
            (uint32_t)c > info.analog_channels)
            return bad_param(f, err, name, p,
                             "a plate output's channel number is 0 or beyond ANALOG:USED");
        out->channels[j] = (uint32_t)c - 1u;
    }
    return C3D_OK;
}

static c3d_status read_corners(const c3d_file *f, size_t plate, c3d_plate *out, c3d_error *err)
{
    static const char name[] = "FORCE_PLATFORM:CORNERS";
    c3d_status st;
    const c3d_param *p = numeric(f, err, name, &st);
    if (!p) return st;
    int nd = c3d_param_ndims(p);
    if (nd < 1 || c3d_param_dim(p, 0) != 3 || (nd >= 2 && c3d_param_dim(p, 1) != 4) ||
        c3d_param_elements(p) / 12 <= plate)
        return bad_param(f, err, name, p, "dimensions are not (3,4,USED)");
    for (size_t k = 0; k < 4; k++)
        for (size_t i = 0; i < 3; i++)
            if (!finite_at(p, plate * 12 + k * 3 + i, &out->corners[k][i]))
                return bad_param(f, err, name, p, "a corner coordinate is not a finite number");
    /* Plate x: from the -x edge (corners 2, 3) to the +x edge (1, 4); y' from
     * the -y edge (3, 4) to the +y edge (1, 2); z = x cross y'; y = z cross x. */
    double(*c)[3] = out->corners, x[3], y[3], z[3];
    for (int i = 0; i < 3; i++) {
        x[i] = (c[0][i] + c[3][i]) - (c[1][i] + c[2][i]);
        y[i] = (c[0][i] + c[1][i]) - (c[2][i] + c[3][i]);
        out->centre[i] = (c[0][i] + c[1][i] + c[2][i] + c[3][i]) / 4.0;
    }
    cross3(x, y, z);
    cross3(z, x, y);
    double nx = norm3(x), ny = norm3(y), nz = norm3(z);
    if (!(nx > 0) || !(ny > 0) || !(nz > 0) || !isfinite(nx * ny * nz))
        return bad_param(f, err, name, p, "the corners do not span a plane");
    for (int i = 0; i < 3; i++) {
        out->axes[0][i] = x[i] / nx;
        out->axes[1][i] = y[i] / ny;
        out->axes[2][i] = z[i] / nz;
    }
    return C3D_OK;
}

static c3d_status read_origin(const c3d_file *f, size_t plate, c3d_plate *out, c3d_error *err)
{
    static const char name[] = "FORCE_PLATFORM:ORIGIN";
    c3d_status st;
    const c3d_param *p = numeric(f, err, name, &st);
    if (!p) return st;
    if (c3d_param_ndims(p) < 1 || c3d_param_dim(p, 0) != 3 || c3d_param_elements(p) / 3 <= plate)
        return bad_param(f, err, name, p, "dimensions are not (3,USED)");
    for (size_t i = 0; i < 3; i++)
        if (!finite_at(p, plate * 3 + i, &out->origin[i]))
            return bad_param(f, err, name, p, "an origin coordinate is not a finite number");
    /* Known sign error: a positive z (origin above the surface) is the
     * vector measured the other way.  Types 1, 2, 4: negate the vector.
     * Types 3, 6, 7: x and y are the sensor half-distances a and b, not a
     * direction; only z is negated. */
    out->origin_repaired = 0;
    if (uses_sensors(out->type)) {
        /* a and b are distances (Kistler: "sensor offset, positive values");
         * a negative sign would mirror the CoP through the plate centre */
        out->origin[0] = fabs(out->origin[0]);
        out->origin[1] = fabs(out->origin[1]);
    }
    if (out->origin[2] > 0) {
        out->origin_repaired = 1;
        /* 0 - v: a zero component stays +0 */
        if (uses_sensors(out->type)) {
            out->origin[2] = 0.0 - out->origin[2];
        } else {
            for (int i = 0; i < 3; i++) out->origin[i] = 0.0 - out->origin[i];
        }
    }
    return C3D_OK;
}

/* ASCII case-insensitive equality of a trimmed string. */
static bool same_word(const char *s, const char *word)
{
    size_t n = strlen(word);
    for (size_t i = 0; i < n; i++) {
        int a = (unsigned char)s[i], b = (unsigned char)word[i];
        if (a >= 'a' && a <= 'z') a -= 32;
        if (a != b) return false;
    }
    return s[n] == '\0';
}

static c3d_status read_cal(const c3d_file *f, size_t plate, c3d_plate *out, uint32_t n,
                           c3d_error *err)
{
    static const char name[] = "FORCE_PLATFORM:CAL_MATRIX";
    static const char store_name[] = "FORCE_PLATFORM:MATRIX_STORE";
    c3d_status st;
    const c3d_param *p = numeric(f, err, name, &st);
    if (!p) return st;
    int nd = c3d_param_ndims(p);
    size_t nn = (size_t)n * n;
    if (nd < 2 || c3d_param_dim(p, 0) != (int)n || c3d_param_dim(p, 1) != (int)n ||
        c3d_param_elements(p) / nn <= plate)
        return bad_param(f, err, name, p, "dimensions do not match the plate type (n,n,USED)");
    /* The file stores the matrix column by column (first index = row);
     * the vendor parameter MATRIX_STORE = "BYROW" says row by row. */
    bool by_row = false;
    const c3d_param *store = c3d_find_param(f, store_name);
    if (store) {
        const char *s = c3d_param_type(store) == C3D_TYPE_CHAR ? c3d_param_string(store, 0) : NULL;
        if (s && same_word(s, "BYROW"))
            by_row = true;
        else if (!s || !same_word(s, "BYCOLUMN"))
            return bad_param(f, err, store_name, store, "is neither BYROW nor BYCOLUMN");
    }
    for (uint32_t r = 0; r < n; r++)
        for (uint32_t c = 0; c < n; c++) {
            size_t at = plate * nn + (by_row ? (size_t)r * n + c : (size_t)c * n + r);
            if (!finite_at(p, at, &out->cal_matrix[r * n + c]))
                return bad_param(f, err, name, p,
                                 "a calibration matrix entry is not a finite number");
        }
    out->cal_size = n;
    return C3D_OK;
}

static c3d_status read_zero(const c3d_file *f, c3d_plate *out, c3d_error *err)
{
    static const char name[] = "FORCE_PLATFORM:ZERO";
    const c3d_param *p = c3d_find_param(f, name);
    out->zero[0] = out->zero[1] = 0;
    if (!p) return C3D_OK; /* no baseline */
    int32_t z0, z1;
    if (c3d_param_type(p) == C3D_TYPE_CHAR || c3d_param_elements(p) < 2 ||
        c3d_param_int(p, 0, &z0) != C3D_OK || c3d_param_int(p, 1, &z1) != C3D_OK)
        return bad_param(f, err, name, p, "is not two frame numbers");
    if (z0 < 0 || z1 < 0 || (z1 > 0 && z0 > z1))
        return bad_param(f, err, name, p, "baseline frames are negative or end before they start");
    if (z1 == 0) return C3D_OK; /* 0,0 (or n,0): no baseline */
    out->zero[0] = z0 == 0 ? 1u : (uint32_t)z0;
    out->zero[1] = (uint32_t)z1;
    return C3D_OK;
}

c3d_status c3d_plate_at(const c3d_file *f, size_t plate, c3d_plate *out, c3d_error *err)
{
    if (!f || !out) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or output", 0, NULL);
    memset(out, 0, sizeof *out);
    if (plate >= c3d_plate_count(f)) {
        const c3d_param *used = c3d_find_param(f, "FORCE_PLATFORM:USED");
        return c3d__fail(err, C3D_ERR_RANGE, "no such force plate (beyond FORCE_PLATFORM:USED)",
                         used ? c3d_param_offset(used) : section_offset(f), "FORCE_PLATFORM:USED");
    }
    int32_t type;
    c3d_status st = read_type(f, plate, &type, err);
    if (st != C3D_OK) return st;
    uint32_t cal;
    type_layout(type, &out->nchannels, &cal);
    if (out->nchannels == 0) {
        const c3d_param *p = c3d_find_param(f, "FORCE_PLATFORM:TYPE");
        return c3d__fail(err, C3D_ERR_UNSUPPORTED, unsupported_message(type), c3d_param_offset(p),
                         "FORCE_PLATFORM:TYPE");
    }
    out->type = (int)type;
    if ((st = read_channels(f, plate, out, err)) != C3D_OK) return st;
    if ((st = read_corners(f, plate, out, err)) != C3D_OK) return st;
    if ((st = read_origin(f, plate, out, err)) != C3D_OK) return st;
    if (cal && (st = read_cal(f, plate, out, cal, err)) != C3D_OK) return st;
    return read_zero(f, out, err);
}

/* ---- diagnostics at open --------------------------------------------------- */

/* The CHANNEL layout repair, once for the file. */
static void diagnose_channels(c3d_file *f)
{
    const c3d_param *p = c3d_find_param(f, "FORCE_PLATFORM:CHANNEL");
    if (!p || c3d_param_type(p) == C3D_TYPE_CHAR || c3d_plate_count(f) == 0) return;
    size_t rows = c3d_param_ndims(p) >= 1 ? (size_t)c3d_param_dim(p, 0) : 1;
    uint32_t start, total;
    if (rows == 0 || !laid_end_to_end(f, p, rows, 0, &start, &total)) return;
    c3d__diag(f, C3D_DIAG_BAD_VALUE, c3d_param_offset(p),
              "FORCE_PLATFORM:CHANNEL has %zu rows, fewer than the plate types need; "
              "the %zu plates' outputs laid end to end from channel %u (%u channels), "
              "as their labels name them, used",
              rows, c3d_plate_count(f), start, total);
}

/* Types 3, 6, 7 stored with a negative sensor offset a or b. */
static void diagnose_sensor_offsets(c3d_file *f)
{
    const c3d_param *types = c3d_find_param(f, "FORCE_PLATFORM:TYPE");
    const c3d_param *origin = c3d_find_param(f, "FORCE_PLATFORM:ORIGIN");
    if (!types || !origin || c3d_param_type(types) == C3D_TYPE_CHAR ||
        c3d_param_type(origin) == C3D_TYPE_CHAR || c3d_param_ndims(origin) < 1 ||
        c3d_param_dim(origin, 0) != 3)
        return;
    size_t n = c3d_plate_count(f);
    for (size_t k = 0; k < n && k < c3d_param_elements(types); k++) {
        int32_t type;
        double a, b;
        if (c3d_param_int(types, k, &type) != C3D_OK || !uses_sensors((int)type) ||
            !finite_at(origin, 3 * k, &a) || !finite_at(origin, 3 * k + 1, &b) ||
            (a >= 0 && b >= 0))
            continue;
        c3d__diag(f, C3D_DIAG_BAD_VALUE, c3d_param_offset(origin),
                  "FORCE_PLATFORM:ORIGIN of plate %zu (type %d) has a negative sensor offset "
                  "(a %g, b %g); |a| %g, |b| %g used",
                  k + 1u, (int)type, a, b, fabs(a), fabs(b));
    }
}

/* Plates whose CHANNEL names channel 0 (or one beyond ANALOG:USED) for an
 * output of their type: c3d_plate_at refuses them; said once at open for
 * all of them (a file may declare 65535 plates). */
static void diagnose_channel_numbers(c3d_file *f)
{
    const c3d_param *p = c3d_find_param(f, "FORCE_PLATFORM:CHANNEL");
    const c3d_param *types = c3d_find_param(f, "FORCE_PLATFORM:TYPE");
    if (!p || !types || c3d_param_type(p) == C3D_TYPE_CHAR ||
        c3d_param_type(types) == C3D_TYPE_CHAR)
        return;
    size_t rows = c3d_param_ndims(p) >= 1 ? (size_t)c3d_param_dim(p, 0) : 1;
    if (rows == 0 || laid_end_to_end(f, p, rows, 0, NULL, NULL)) return; /* that repair is used */
    size_t n = c3d_plate_count(f), columns = c3d_param_elements(p) / rows, bad = 0, first = 0;
    uint32_t first_row = 0;
    int32_t first_value = 0;
    for (size_t k = 0; k < n && k < columns && k < c3d_param_elements(types); k++) {
        uint32_t outputs = plate_outputs(types, k);
        if (outputs > rows) continue; /* refused for its short first dimension */
        for (uint32_t j = 0; j < outputs; j++) {
            int32_t c = 0;
            if (c3d_param_int(p, k * rows + j, &c) == C3D_OK && c >= 1 &&
                (uint32_t)c <= f->info.analog_channels)
                continue;
            if (bad++ == 0) {
                first = k;
                first_row = j;
                first_value = c;
            }
            break;
        }
    }
    if (bad)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, c3d_param_offset(p),
                  "FORCE_PLATFORM:CHANNEL names channel %d for output %u of plate %zu (0 or beyond "
                  "ANALOG:USED %u); %zu plate(s) so are not modelled (c3d_plate_at fails), the "
                  "others are",
                  (int)first_value, first_row + 1u, first + 1u, f->info.analog_channels, bad);
}

/* Plates with a corner coordinate that is not a finite number: refused by
 * c3d_plate_at, said once at open. */
static void diagnose_corners(c3d_file *f)
{
    const c3d_param *p = c3d_find_param(f, "FORCE_PLATFORM:CORNERS");
    if (!p || c3d_param_type(p) != C3D_TYPE_FLOAT || c3d_param_ndims(p) < 1 ||
        c3d_param_dim(p, 0) != 3 || (c3d_param_ndims(p) >= 2 && c3d_param_dim(p, 1) != 4))
        return;
    size_t n = c3d_plate_count(f), bad = 0, first = 0;
    double first_value = 0;
    for (size_t k = 0; k < n && k < c3d_param_elements(p) / 12; k++)
        for (size_t i = 0; i < 12; i++) {
            double v = 0;
            if (finite_at(p, 12 * k + i, &v)) continue;
            c3d_param_double(p, 12 * k + i, &v);
            if (bad++ == 0) {
                first = k;
                first_value = v;
            }
            break;
        }
    if (bad)
        c3d__diag(f, C3D_DIAG_BAD_VALUE, c3d_param_offset(p),
                  "FORCE_PLATFORM:CORNERS of plate %zu holds %g, not a finite coordinate; %zu "
                  "plate(s) so are not modelled (c3d_plate_at fails), the others are",
                  first + 1u, first_value, bad);
}

void c3d__plate_diagnostics(c3d_file *f)
{
    diagnose_channels(f);
    diagnose_channel_numbers(f);
    diagnose_corners(f);
    diagnose_sensor_offsets(f);
}

/* ---- forces ---------------------------------------------------------------- */

/* Metres per POINT:UNITS, for C3D_FORCES_SI. */
static c3d_status length_factor(const c3d_file *f, double *factor, c3d_error *err)
{
    static const struct {
        const char *unit;
        double metres;
    } units[] = {{"MM", 0.001}, {"CM", 0.01},   {"DM", 0.1},
                 {"M", 1.0},    {"IN", 0.0254}, {"FT", 0.3048}};
    const char *u = c3d_kind_units(f, C3D_KIND_MARKER);
    for (size_t i = 0; u && i < sizeof units / sizeof units[0]; i++)
        if (same_word(u, units[i].unit)) {
            *factor = units[i].metres;
            return C3D_OK;
        }
    const c3d_param *p = c3d_find_param(f, "POINT:UNITS");
    return c3d__fail(err, C3D_ERR_UNSUPPORTED,
                     "POINT:UNITS is not a length unit the SI option knows (mm, cm, dm, m, in, ft)",
                     p ? c3d_param_offset(p) : section_offset(f), "POINT:UNITS");
}

/* out = CAL v (n x n, row-major). */
static void apply_cal(const c3d_plate *p, const double *v, double *out)
{
    uint32_t n = p->cal_size;
    for (uint32_t r = 0; r < n; r++) {
        double s = 0;
        for (uint32_t c = 0; c < n; c++) s += p->cal_matrix[r * n + c] * v[c];
        out[r] = s;
    }
}

/* Vector from the plate origin to the surface centre, plate frame. */
static void origin_to_centre(const c3d_plate *p, double r[3])
{
    bool sensors = uses_sensors(p->type);
    r[0] = sensors ? 0.0 : p->origin[0];
    r[1] = sensors ? 0.0 : p->origin[1];
    r[2] = p->origin[2];
}

/* One sample of the plate's outputs (baseline removed) as force and moment
 * about the plate origin, plate frame. */
static void plate_load(const c3d_plate *p, const double *v, double F[3], double M[3])
{
    double w[C3D_PLATE_MAX_CHANNELS];
    if (p->cal_size) {
        apply_cal(p, v, w);
        v = w;
    }
    double a = p->origin[0], b = p->origin[1];
    switch (p->type) {
    case 1: { /* FX FY FZ PX PY TZ: CoP (from the origin) and free moment */
        double q[3] = {v[3], v[4], p->origin[2]};
        F[0] = v[0], F[1] = v[1], F[2] = v[2];
        cross3(q, F, M);
        M[2] += v[5];
        break;
    }
    case 2:
    case 4: /* FX FY FZ MX MY MZ */
        for (int i = 0; i < 3; i++) F[i] = v[i], M[i] = v[3 + i];
        break;
    case 3:
    case 7: { /* FX12 FX34 FY14 FY23 FZ1 FZ2 FZ3 FZ4; sensor k at quadrant k */
        double fx12 = v[0], fx34 = v[1], fy14 = v[2], fy23 = v[3];
        double fz1 = v[4], fz2 = v[5], fz3 = v[6], fz4 = v[7];
        F[0] = fx12 + fx34;
        F[1] = fy14 + fy23;
        F[2] = fz1 + fz2 + fz3 + fz4;
        M[0] = b * (fz1 + fz2 - fz3 - fz4);
        M[1] = a * (-fz1 + fz2 + fz3 - fz4);
        M[2] = b * (fx34 - fx12) + a * (fy14 - fy23);
        break;
    }
    case 6: { /* FX1 FY1 FZ1 ... FX4 FY4 FZ4; sensor k at quadrant k */
        static const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
        F[0] = F[1] = F[2] = M[0] = M[1] = M[2] = 0;
        for (int k = 0; k < 4; k++) {
            double x = sx[k] * a, y = sy[k] * b;
            const double *fk = v + 3 * k;
            F[0] += fk[0], F[1] += fk[1], F[2] += fk[2];
            M[0] += y * fk[2];
            M[1] -= x * fk[2];
            M[2] += x * fk[1] - y * fk[0];
        }
        break;
    }
    default: F[0] = F[1] = F[2] = M[0] = M[1] = M[2] = NAN; break;
    }
}

/* Plate-frame force and moment about the origin to the lab outputs. */
static void finish(const c3d_plate *p, const double F[3], const double M[3], double threshold,
                   double length, c3d_force_sample *out)
{
    double r[3], Fr[3], Mc[3], olab[3], rl[3], om[3];
    origin_to_centre(p, r);
    cross3(F, r, Fr);
    for (int i = 0; i < 3; i++) Mc[i] = M[i] + Fr[i];
    to_lab(p->axes, F, out->force);
    to_lab(p->axes, M, out->moment);
    to_lab(p->axes, r, rl);
    for (int i = 0; i < 3; i++) olab[i] = p->centre[i] - rl[i];
    cross3(olab, out->force, om);
    for (int i = 0; i < 3; i++) {
        out->moment_lab[i] = (out->moment[i] + om[i]) * length;
        out->moment[i] *= length;
    }
    if (fabs(F[2]) >= threshold) {
        double cop[3] = {-Mc[1] / F[2], Mc[0] / F[2], 0.0}, cl[3];
        double tz = Mc[2] - (cop[0] * F[1] - cop[1] * F[0]);
        to_lab(p->axes, cop, cl);
        for (int i = 0; i < 3; i++) out->cop[i] = (p->centre[i] + cl[i]) * length;
        /* about the outward normal (-z: the plate z axis points into the plate) */
        out->free_moment = -tz * length;
    } else {
        out->cop[0] = out->cop[1] = out->cop[2] = NAN;
        out->free_moment = NAN;
    }
    /* x + 0.0 turns -0 (a zero load rotated) into +0 */
    for (int i = 0; i < 3; i++) {
        out->force[i] += 0.0;
        out->moment[i] += 0.0;
        out->moment_lab[i] += 0.0;
        out->cop[i] += 0.0;
    }
    out->free_moment += 0.0;
}

/* ---- baseline ----------------------------------------------------------- */

/* Where the analog samples are and how they are grouped in frames. */
typedef struct sample_view {
    const double *phys; /* c3d_analog_physical */
    size_t stride;      /* ANALOG:USED */
    uint64_t spf;       /* samples per frame */
    uint64_t frames;
    double point_rate;
} sample_view;

/* A baseline window, frame indices first..last (0-based, inclusive). */
typedef struct zero_window {
    bool has;
    uint64_t first, last;
} zero_window;

/* Mean plate-frame force of frame `frame`, no baseline. */
static void frame_force(const c3d_plate *p, const sample_view *sv, uint64_t frame, double F[3])
{
    F[0] = F[1] = F[2] = 0;
    for (uint64_t k = 0; k < sv->spf; k++) {
        double v[C3D_PLATE_MAX_CHANNELS], Fk[3], Mk[3];
        const double *row = sv->phys + (frame * sv->spf + k) * sv->stride;
        for (uint32_t j = 0; j < p->nchannels; j++) v[j] = row[p->channels[j]];
        plate_load(p, v, Fk, Mk);
        for (int c = 0; c < 3; c++) F[c] += Fk[c];
    }
    for (int c = 0; c < 3; c++) F[c] /= (double)sv->spf;
}

/* Sums over a sliding window of frames: force components shifted by a
 * reference (frame 0) so that the squares keep their precision. */
typedef struct window_sums {
    double ref[3], s1[3], s2[3];
} window_sums;

static void window_add(window_sums *w, const double F[3], double sign)
{
    for (int c = 0; c < 3; c++) {
        double d = F[c] - w->ref[c];
        w->s1[c] += sign * d;
        w->s2[c] += sign * d * d;
    }
}

/* Slides a window of n frames over the trial; calls visit(ctx, first
 * frame, sums) for every complete window. */
static void slide(const c3d_plate *p, const sample_view *sv, uint64_t n,
                  void (*visit)(void *ctx, uint64_t first, const window_sums *w), void *ctx)
{
    window_sums w;
    memset(&w, 0, sizeof w);
    frame_force(p, sv, 0, w.ref);
    for (uint64_t i = 0; i < sv->frames; i++) {
        double F[3];
        frame_force(p, sv, i, F);
        window_add(&w, F, 1.0);
        if (i >= n) {
            frame_force(p, sv, i - n, F);
            window_add(&w, F, -1.0);
        }
        if (i + 1u >= n) visit(ctx, i + 1u - n, &w);
    }
}

typedef struct auto_search {
    double n;          /* frames per window */
    double threshold;  /* N */
    double least;      /* the least |mean normal force| of a steady window */
    double least_mean; /* that window's mean (signed) */
    double most;       /* the largest |mean| of any window */
    double lo, hi;     /* the lowest and highest mean normal force */
    double best_var;   /* the quietest unloaded window so far */
    uint64_t best;
} auto_search;

static double window_mean(const window_sums *w, double n, int c)
{
    return w->ref[c] + w->s1[c] / n;
}

static double window_var(const window_sums *w, double n, int c)
{
    double m = w->s1[c] / n, v = w->s2[c] / n - m * m;
    return v > 0 ? v : 0;
}

/* An offset is steady: a normal force varying by at most a quarter of the
 * threshold (standard deviation).  A window across a load's onset is not. */
static bool steady(const auto_search *a, const window_sums *w)
{
    double quiet = a->threshold / 4;
    return window_var(w, a->n, 2) <= quiet * quiet;
}

static void visit_least(void *ctx, uint64_t first, const window_sums *w)
{
    auto_search *a = ctx;
    double z = window_mean(w, a->n, 2), m = fabs(z);
    (void)first;
    if (steady(a, w) && m < a->least) {
        a->least = m;
        a->least_mean = z;
    }
    if (m > a->most) a->most = m;
    if (z < a->lo) a->lo = z;
    if (z > a->hi) a->hi = z;
}

static void visit_quietest(void *ctx, uint64_t first, const window_sums *w)
{
    auto_search *a = ctx;
    if (!steady(a, w) || fabs(window_mean(w, a->n, 2) - a->least_mean) > a->threshold) return;
    double var = window_var(w, a->n, 0) + window_var(w, a->n, 1) + window_var(w, a->n, 2);
    if (var < a->best_var) {
        a->best_var = var;
        a->best = first;
    }
}

/* C3D_ZERO_AUTO: among the steady windows of ceil(0.1 s) frames (see
 * steady), the least-loaded one (least |mean normal force|: an offset is
 * small against a body's weight) and those within the threshold of its
 * mean are unloaded; the one with the least force variance wins, the
 * earliest on a tie.  Loaded throughout, no window: no steady window; a
 * normal force that changes by more than twice the threshold while the
 * least-loaded window still reads more than a quarter of the most loaded
 * one; or one that changes less and reads more than ten times the
 * threshold everywhere. */
static c3d_status auto_window(const c3d_plate *p, const sample_view *sv, double threshold,
                              zero_window *out, c3d_error *err)
{
    double want = ceil(0.1 * sv->point_rate);
    if (!(want >= 1)) want = 1; /* also a NaN rate */
    if (want > (double)sv->frames)
        return c3d__fail(err, C3D_ERR_NO_DATA,
                         "the trial is shorter than the 0.1 s baseline window", 0, NULL);
    uint64_t n = (uint64_t)want;
    auto_search a = {want, threshold, INFINITY, 0, 0, INFINITY, -INFINITY, INFINITY, 0};
    slide(p, sv, n, visit_least, &a);
    bool changes = a.hi - a.lo > 2 * threshold;
    if (isfinite(a.least) && !(changes && a.least > 0.25 * a.most) &&
        !(!changes && a.least > 10 * threshold))
        slide(p, sv, n, visit_quietest, &a);
    if (!isfinite(a.best_var))
        return c3d__fail(err, C3D_ERR_NOT_FOUND,
                         "no unloaded baseline window: the plate is loaded throughout the trial", 0,
                         NULL);
    out->has = true;
    out->first = a.best;
    out->last = a.best + n - 1u;
    return C3D_OK;
}

/* The window the options select (see c3d_force_options.zero). */
static c3d_status choose_window(const c3d_file *f, const c3d_plate *p, unsigned flags, int zero,
                                const uint64_t frames[2], double threshold, const sample_view *sv,
                                zero_window *out, c3d_error *err)
{
    out->has = false;
    out->first = out->last = 0;
    if (flags & C3D_FORCES_NO_BASELINE) return C3D_OK;
    switch (zero) {
    case C3D_ZERO_FILE: {
        if (p->zero[1] == 0) return C3D_OK;
        uint64_t last =
            p->zero[1] < sv->frames ? p->zero[1] : sv->frames; /* 1-based, cut at the data */
        if (p->zero[0] > last) {
            const c3d_param *z = c3d_find_param(f, "FORCE_PLATFORM:ZERO");
            return c3d__fail(err, C3D_ERR_BAD_PARAMETERS, "baseline frames lie beyond the data",
                             z ? c3d_param_offset(z) : section_offset(f), "FORCE_PLATFORM:ZERO");
        }
        out->has = true;
        out->first = p->zero[0] - 1u;
        out->last = last - 1u;
        return C3D_OK;
    }
    case C3D_ZERO_FRAMES:
        if (frames[0] > frames[1])
            return c3d__fail(err, C3D_ERR_INVALID_ARG, "baseline frames end before they start", 0,
                             NULL);
        if (frames[1] >= sv->frames)
            return c3d__fail(err, C3D_ERR_RANGE, "baseline frames beyond the data", 0, NULL);
        out->has = true;
        out->first = frames[0];
        out->last = frames[1];
        return C3D_OK;
    case C3D_ZERO_AUTO: return auto_window(p, sv, threshold, out, err);
    default:
        return c3d__fail(err, C3D_ERR_INVALID_ARG,
                         "unknown baseline source (c3d_force_options.zero)", 0, NULL);
    }
}

/* Each plate channel's mean over the window's samples (before CAL_MATRIX). */
static void channel_means(const c3d_plate *p, const sample_view *sv, const zero_window *w,
                          double base[C3D_PLATE_MAX_CHANNELS])
{
    uint64_t s0 = w->first * sv->spf, s1 = (w->last + 1u) * sv->spf;
    for (uint32_t j = 0; j < p->nchannels; j++) {
        double s = 0;
        for (uint64_t k = s0; k < s1; k++) s += sv->phys[k * sv->stride + p->channels[j]];
        base[j] = s / (double)(s1 - s0);
    }
}

/* What every computation needs: options checked, the plate, the samples. */
typedef struct plate_setup {
    unsigned flags;
    double threshold;
    c3d_plate plate;
    c3d_info info;
    sample_view sv;
} plate_setup;

static c3d_status setup(const c3d_file *f, size_t plate, const c3d_force_options *options,
                        plate_setup *ps, c3d_error *err)
{
    ps->flags = options ? options->flags : 0;
    ps->threshold = options ? options->cop_threshold : 0.0;
    if (!(ps->threshold >= 0) || !isfinite(ps->threshold))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "force threshold is negative or not finite", 0,
                         NULL);
    if (ps->threshold == 0) ps->threshold = 10.0;
    c3d_status st = c3d_plate_at(f, plate, &ps->plate, err);
    if (st != C3D_OK) return st;
    c3d_file_info(f, &ps->info);
    /* physical values are made on first request: NOMEM is reported as such */
    if ((st = c3d_prepare(f, C3D_DERIVED_ANALOG_PHYSICAL, err)) != C3D_OK) return st;
    ps->sv.phys = c3d_analog_physical(f);
    ps->sv.stride = ps->info.analog_channels;
    ps->sv.spf = ps->info.samples_per_frame;
    ps->sv.frames = ps->info.frames;
    ps->sv.point_rate = ps->info.point_rate;
    return C3D_OK;
}

static c3d_status no_samples(c3d_error *err)
{
    return c3d__fail(err, C3D_ERR_NO_DATA, "the file holds no analog samples", 0, NULL);
}

static bool has_samples(const c3d_file *f, const plate_setup *ps)
{
    return ps->sv.phys && ps->sv.spf > 0 && c3d_analog_samples(f) > 0;
}

c3d_status c3d_plate_baseline(const c3d_file *f, size_t plate, const c3d_force_options *options,
                              c3d_plate_zero *out, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(options)) return c3d__options_error(err);
    if (!f || !out) return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or output", 0, NULL);
    memset(out, 0, sizeof *out);
    plate_setup ps;
    c3d_status st = setup(f, plate, options, &ps, err);
    if (st != C3D_OK) return st;
    if (!has_samples(f, &ps)) return no_samples(err);
    static const uint64_t none[2] = {0, 0};
    zero_window w;
    st = choose_window(f, &ps.plate, ps.flags, options ? options->zero : C3D_ZERO_FILE,
                       options ? options->zero_frames : none, ps.threshold, &ps.sv, &w, err);
    if (st != C3D_OK || !w.has) return st;
    double F[3] = {0, 0, 0};
    for (uint64_t i = w.first; i <= w.last; i++) {
        double Fi[3];
        frame_force(&ps.plate, &ps.sv, i, Fi);
        for (int c = 0; c < 3; c++) F[c] += Fi[c];
    }
    for (int c = 0; c < 3; c++) F[c] /= (double)(w.last - w.first + 1u);
    out->has_window = 1;
    out->frames[0] = w.first;
    out->frames[1] = w.last;
    const c3d_plate *pl = &ps.plate; /* to_lab takes const axes */
    to_lab(pl->axes, F, out->force);
    out->normal_force = 0.0 - F[2]; /* the outward normal is -z */
    return C3D_OK;
}

c3d_status c3d_plate_forces(const c3d_file *f, size_t plate, const c3d_force_options *options,
                            uint64_t first, uint64_t n, c3d_force_sample *out, c3d_error *err)
{
    if (C3D__OPTIONS_BAD(options)) return c3d__options_error(err);
    if (!f || (!out && n))
        return c3d__fail(err, C3D_ERR_INVALID_ARG, "NULL file or output", 0, NULL);
    plate_setup ps;
    c3d_status st = setup(f, plate, options, &ps, err);
    if (st != C3D_OK) return st;
    const c3d_plate *p = &ps.plate;
    double length = 1.0;
    if ((ps.flags & C3D_FORCES_SI) && (st = length_factor(f, &length, err)) != C3D_OK) return st;

    uint64_t per = (ps.flags & C3D_FORCES_POINT_RATE) ? ps.info.samples_per_frame : 1;
    uint64_t count = (ps.flags & C3D_FORCES_POINT_RATE) ? ps.info.frames : c3d_analog_samples(f);
    if (first > count || n > count - first)
        return c3d__fail(err, C3D_ERR_RANGE, "samples beyond the data", 0, NULL);
    if (n == 0) return C3D_OK;
    if (!has_samples(f, &ps) || per == 0) return no_samples(err);

    static const uint64_t none[2] = {0, 0};
    zero_window w;
    double base[C3D_PLATE_MAX_CHANNELS] = {0};
    st = choose_window(f, p, ps.flags, options ? options->zero : C3D_ZERO_FILE,
                       options ? options->zero_frames : none, ps.threshold, &ps.sv, &w, err);
    if (st != C3D_OK) return st;
    if (w.has) channel_means(p, &ps.sv, &w, base);

    for (uint64_t i = 0; i < n; i++) {
        double F[3] = {0, 0, 0}, M[3] = {0, 0, 0};
        uint64_t s0 = (first + i) * per;
        for (uint64_t k = 0; k < per; k++) {
            double v[C3D_PLATE_MAX_CHANNELS], Fk[3], Mk[3];
            const double *row = ps.sv.phys + (s0 + k) * ps.sv.stride;
            for (uint32_t j = 0; j < p->nchannels; j++) v[j] = row[p->channels[j]] - base[j];
            plate_load(p, v, Fk, Mk);
            for (int c = 0; c < 3; c++) F[c] += Fk[c], M[c] += Mk[c];
        }
        for (int c = 0; c < 3; c++) F[c] /= (double)per, M[c] /= (double)per;
        finish(p, F, M, ps.threshold, length, out + i);
    }
    return C3D_OK;
}
