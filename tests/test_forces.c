/*
 * Force platforms (src/forces.c): the plate model, and force, moments,
 * centre of pressure and free moment in the lab.
 *
 * Analytic part: synthetic plates of every supported type (1, 2, 3, 4, 6,
 * 7), rotated and translated in the lab, loaded with known forces at known
 * points and a known free moment.  The channels are generated here from
 * the plate equations (docs/forces.md), written with the library's writer
 * API, saved and read back; the outputs must give back the load.  The
 * expected outputs are computed from the load alone (P x F + T n), not
 * with the library's formulas.
 *
 * Sample part: the c3d.org files, read in place from C3D_SAMPLES (env) or
 * C3D_SAMPLES_DIR; skipped (77) without them.  Pinned values were computed
 * independently from the physical analog values.
 */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ------------------------------------------------------------------------ */
/* Small linear algebra                                                     */
/* ------------------------------------------------------------------------ */

static void v_cross(const double a[3], const double b[3], double o[3])
{
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2],
           z = a[0] * b[1] - a[1] * b[0];
    o[0] = x, o[1] = y, o[2] = z;
}

static double v_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static double v_norm(const double a[3])
{
    return sqrt(v_dot(a, a));
}

/* lab = R v, R[i][k] = lab component i of plate axis k */
static void r_apply(double R[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
}

static void r_apply_t(double R[3][3], const double v[3], double o[3])
{
    for (int k = 0; k < 3; k++) o[k] = R[0][k] * v[0] + R[1][k] * v[1] + R[2][k] * v[2];
}

/* Rz(c) Ry(b) Rx(a) */
static void rotation(double a, double b, double c, double R[3][3])
{
    double ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b), cc = cos(c), sc = sin(c);
    double Rx[3][3] = {{1, 0, 0}, {0, ca, -sa}, {0, sa, ca}};
    double Ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
    double Rz[3][3] = {{cc, -sc, 0}, {sc, cc, 0}, {0, 0, 1}};
    double T[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[i][j] = 0;
            for (int k = 0; k < 3; k++) T[i][j] += Ry[i][k] * Rx[k][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (int k = 0; k < 3; k++) R[i][j] += Rz[i][k] * T[k][j];
        }
}

/* x = A^-1 b for an n x n row-major A (Gauss-Jordan, partial pivoting). */
static int solve(int n, const double *A, const double *b, double *x)
{
    double M[12][13];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i][j] = A[i * n + j];
        M[i][n] = b[i];
    }
    for (int c = 0; c < n; c++) {
        int p = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(M[r][c]) > fabs(M[p][c])) p = r;
        if (M[p][c] == 0) return -1;
        for (int j = 0; j <= n; j++) {
            double t = M[c][j];
            M[c][j] = M[p][j];
            M[p][j] = t;
        }
        for (int r = 0; r < n; r++) {
            if (r == c) continue;
            double f = M[r][c] / M[c][c];
            for (int j = c; j <= n; j++) M[r][j] -= f * M[c][j];
        }
    }
    for (int i = 0; i < n; i++) x[i] = M[i][n] / M[i][i];
    return 0;
}

/* ------------------------------------------------------------------------ */
/* Synthetic plates                                                         */
/* ------------------------------------------------------------------------ */

typedef struct synth_plate {
    int type;
    double R[3][3];       /* plate axes in the lab (columns)              */
    double centre[3];     /* lab, centre of the working surface           */
    double half[2];       /* half sizes along plate x and y               */
    double origin[3];     /* ORIGIN as the reader should use it           */
    int flip_origin;      /* store ORIGIN with the known sign error       */
    double cal[144];      /* row-major n x n for types 4, 6, 7            */
    double scale, offset; /* ANALOG:SCALE / OFFSET of its channels        */
    double bias[12];      /* added to each channel in every sample        */
    int negate_ab;        /* types 3, 6, 7: store ORIGIN x, y negated     */
} synth_plate;

/* A load: ground reaction force (lab) at a point of the surface, plus a
 * free moment about the outward normal. */
typedef struct load {
    double F[3]; /* lab, N */
    double u, v; /* point on the surface: centre + u x + v y    */
    double Tn;   /* N mm about the outward normal               */
} load;

static uint32_t outputs_of(int type)
{
    switch (type) {
    case 1:
    case 2:
    case 4: return 6;
    case 3:
    case 7: return 8;
    case 6: return 12;
    default: return 0;
    }
}

static int uses_sensors(int type)
{
    return type == 3 || type == 6 || type == 7;
}

/* Vector from the plate origin to the surface centre (plate frame). */
static void o_to_c(const synth_plate *p, double r[3])
{
    r[0] = uses_sensors(p->type) ? 0 : p->origin[0];
    r[1] = uses_sensors(p->type) ? 0 : p->origin[1];
    r[2] = p->origin[2];
}

static void load_point(synth_plate *p, const load *l, double P[3])
{
    double loc[3] = {l->u, l->v, 0}, w[3];
    r_apply(p->R, loc, w);
    for (int i = 0; i < 3; i++) P[i] = p->centre[i] + w[i];
}

/* The plate outputs (physical, before the bias) for a load. */
static void plate_outputs(synth_plate *p, const load *l, int twist_seed, double *out)
{
    double F[3], r[3], q[3], M[3];
    r_apply_t(p->R, l->F, F);
    o_to_c(p, r);
    double Tz = -l->Tn; /* the plate z axis points into the plate */
    q[0] = r[0] + l->u, q[1] = r[1] + l->v, q[2] = r[2]; /* CoP from the origin */
    v_cross(q, F, M);
    M[2] += Tz;
    double a = p->origin[0], b = p->origin[1];
    double w = 0.013 * F[2] * (1 + twist_seed), s = 0.21 * F[0] - 3.0 * twist_seed;
    double f[12];
    switch (p->type) {
    case 1:
        out[0] = F[0], out[1] = F[1], out[2] = F[2];
        out[3] = l->u + r[0], out[4] = l->v + r[1], out[5] = Tz;
        return;
    case 2:
    case 4:
        for (int i = 0; i < 3; i++) f[i] = F[i], f[3 + i] = M[i];
        break;
    case 3:
    case 7:
    case 6: {
        /* vertical: sum, Mx = b(fz1+fz2-fz3-fz4), My = a(-fz1+fz2+fz3-fz4),
         * and a free "twist" fz1-fz2+fz3-fz4 = w; horizontal: fx34-fx12 = s */
        double S = F[2], U = M[0] / b, V = M[1] / a;
        double fz[4] = {(S + U - V + w) / 4, (S + U + V - w) / 4, (S - U + V + w) / 4,
                        (S - U - V - w) / 4};
        double fx12 = (F[0] - s) / 2, fx34 = (F[0] + s) / 2;
        double h = (M[2] - b * s) / a;
        double fy14 = (F[1] + h) / 2, fy23 = (F[1] - h) / 2;
        if (p->type == 6) {
            double fx[4] = {fx12 / 2, fx12 / 2, fx34 / 2, fx34 / 2};
            double fy[4] = {fy14 / 2, fy23 / 2, fy23 / 2, fy14 / 2};
            for (int k = 0; k < 4; k++)
                f[3 * k] = fx[k], f[3 * k + 1] = fy[k], f[3 * k + 2] = fz[k];
        } else {
            f[0] = fx12, f[1] = fx34, f[2] = fy14, f[3] = fy23;
            for (int k = 0; k < 4; k++) f[4 + k] = fz[k];
        }
        break;
    }
    default: return;
    }
    uint32_t n = outputs_of(p->type);
    if (p->type == 4 || p->type == 6 || p->type == 7) {
        if (solve((int)n, p->cal, f, out) != 0) abort();
    } else {
        memcpy(out, f, n * sizeof *out);
    }
}

/* Expected outputs from the load alone. */
static void expected(synth_plate *p, const load *l, double length, c3d_force_sample *e)
{
    double P[3], n[3], r[3], rl[3], O[3], d[3], m[3];
    load_point(p, l, P);
    for (int i = 0; i < 3; i++) n[i] = -p->R[i][2];
    o_to_c(p, r);
    r_apply(p->R, r, rl);
    for (int i = 0; i < 3; i++) O[i] = p->centre[i] - rl[i], d[i] = P[i] - O[i];
    v_cross(P, l->F, m);
    for (int i = 0; i < 3; i++) e->moment_lab[i] = (m[i] + l->Tn * n[i]) * length;
    v_cross(d, l->F, m);
    for (int i = 0; i < 3; i++) e->moment[i] = (m[i] + l->Tn * n[i]) * length;
    for (int i = 0; i < 3; i++) e->force[i] = l->F[i], e->cop[i] = P[i] * length;
    e->free_moment = l->Tn * length;
}

/* A file with the given plates, `frames` frames of `spf` samples, loads
 * per sample from loadfn, one extra non-plate channel; saved to memory
 * and opened again through the reader. */
typedef void (*load_fn)(int plate, uint64_t sample, load *l);

typedef struct synth_file {
    synth_plate *plates;
    int nplates;
    uint32_t frames, spf;
    load_fn loads;
    int zero[2];       /* FORCE_PLATFORM:ZERO, or -1,-1 for none       */
    const char *units; /* POINT:UNITS                                  */
    int by_row;        /* store CAL_MATRIX row by row + MATRIX_STORE   */
    double gen_scale;
    int channel_rows; /* > 0: CHANNEL with these rows, columns of
                             * consecutive channels (as EVaRT writes it)    */
    int plain_labels; /* channel labels "A<n>" that name no plate     */
} synth_file;

static c3d_file *build(test_ctx *t, const synth_file *s)
{
    c3d_new_options no = C3D_NEW_OPTIONS_INIT;
    no.point_rate = 50;
    no.samples_per_frame = s->spf;
    no.storage = C3D_STORAGE_FLOAT;
    no.gen_scale = s->gen_scale;
    no.point_units = s->units;
    c3d_file *f = NULL;
    if (!CHECK(c3d_new(&f, &no, NULL) == C3D_OK)) return NULL;
    double gen = s->gen_scale != 0 ? s->gen_scale : 1.0;
    uint32_t total = 0, first[8];
    char label[32];
    for (int k = 0; k < s->nplates; k++) {
        first[k] = total;
        for (uint32_t j = 0; j < outputs_of(s->plates[k].type); j++) {
            if (s->plain_labels)
                snprintf(label, sizeof label, "A%u", total + 1);
            else
                snprintf(label, sizeof label, "P%dC%u", k + 1, j + 1);
            CHECK(c3d_add_analog(f, label, "", "", s->plates[k].offset, s->plates[k].scale, NULL) ==
                  C3D_OK);
            total++;
        }
    }
    CHECK(c3d_add_analog(f, "EMG", "not a plate channel", "V", 0, 1, NULL) == C3D_OK);
    total++;
    CHECK(c3d_set_frame_count(f, s->frames) == C3D_OK);
    uint64_t samples = (uint64_t)s->frames * s->spf;
    float *raw = calloc(samples * total, sizeof *raw);
    for (uint64_t smp = 0; smp < samples; smp++) {
        for (int k = 0; k < s->nplates; k++) {
            synth_plate *p = &s->plates[k];
            double out[12];
            load l;
            s->loads(k, smp, &l);
            plate_outputs(p, &l, (int)(smp % 3), out);
            for (uint32_t j = 0; j < outputs_of(p->type); j++)
                raw[smp * total + first[k] + j] =
                    (float)((out[j] + p->bias[j]) / (p->scale * gen) + p->offset);
        }
        raw[smp * total + total - 1] = (float)(1000.0 + (double)smp); /* EMG: never baselined */
    }
    CHECK(c3d_set_analog_raw(f, 0, samples, NULL, 0, raw) == C3D_OK);
    free(raw);

    /* FORCE_PLATFORM */
    int np = s->nplates, rows = 6;
    for (int k = 0; k < np; k++)
        if ((int)outputs_of(s->plates[k].type) > rows) rows = (int)outputs_of(s->plates[k].type);
    if (s->channel_rows > 0) rows = s->channel_rows;
    double used = np;
    CHECK(c3d_set_param_numbers(f, "FORCE_PLATFORM:USED", C3D_TYPE_INT16, &used, 1) == C3D_OK);
    int16_t types[8], chans[8 * 12];
    float corners[8 * 12], origin[8 * 3];
    memset(chans, 0, sizeof chans);
    int caln = 0;
    for (int k = 0; k < np; k++) {
        synth_plate *p = &s->plates[k];
        types[k] = (int16_t)p->type;
        for (uint32_t j = 0; j < outputs_of(p->type) && (int)j < rows; j++)
            chans[k * rows + (int)j] =
                (int16_t)(s->channel_rows > 0 ? k * rows + (int)j + 1 : (int)(first[k] + j + 1));
        static const double qx[4] = {1, -1, -1, 1}, qy[4] = {1, 1, -1, -1};
        for (int c = 0; c < 4; c++) {
            load l = {{0, 0, 0}, qx[c] * p->half[0], qy[c] * p->half[1], 0};
            double P[3];
            load_point(p, &l, P);
            for (int i = 0; i < 3; i++) corners[k * 12 + c * 3 + i] = (float)P[i];
        }
        for (int i = 0; i < 3; i++) {
            double o = p->origin[i];
            if (p->flip_origin && (i == 2 || !uses_sensors(p->type))) o = -o;
            if (p->negate_ab && i < 2) o = -o;
            origin[k * 3 + i] = (float)o;
        }
        if (p->type == 4 || p->type == 6 || p->type == 7) caln = (int)outputs_of(p->type);
    }
    int d1[1] = {np}, d2[2] = {rows, np}, d3[3] = {3, 4, np}, d2o[2] = {3, np};
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:TYPE", C3D_TYPE_INT16, 1, d1, types, NULL) == C3D_OK);
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CHANNEL", C3D_TYPE_INT16, 2, d2, chans, NULL) == C3D_OK);
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CORNERS", C3D_TYPE_FLOAT, 3, d3, corners, NULL) ==
          C3D_OK);
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:ORIGIN", C3D_TYPE_FLOAT, 2, d2o, origin, NULL) ==
          C3D_OK);
    if (s->zero[0] >= 0) {
        int16_t z[2] = {(int16_t)s->zero[0], (int16_t)s->zero[1]};
        int dz[1] = {2};
        CHECK(c3d_set_param(f, "FORCE_PLATFORM:ZERO", C3D_TYPE_INT16, 1, dz, z, NULL) == C3D_OK);
    }
    if (caln) {
        size_t nn = (size_t)caln * (size_t)caln;
        float *cal = calloc(nn * (size_t)np, sizeof *cal);
        for (int k = 0; k < np; k++)
            if ((int)outputs_of(s->plates[k].type) == caln)
                for (int r = 0; r < caln; r++)
                    for (int c = 0; c < caln; c++)
                        cal[(size_t)k * nn + (size_t)(s->by_row ? r * caln + c : c * caln + r)] =
                            (float)s->plates[k].cal[r * caln + c];
        int dc[3] = {caln, caln, np};
        CHECK(c3d_set_param(f, "FORCE_PLATFORM:CAL_MATRIX", C3D_TYPE_FLOAT, 3, dc, cal, NULL) ==
              C3D_OK);
        free(cal);
        if (s->by_row)
            CHECK(c3d_set_param_string(f, "FORCE_PLATFORM:MATRIX_STORE", "BYROW") == C3D_OK);
    }
    /* through the writer and the reader */
    void *bytes = NULL;
    size_t size = 0;
    c3d_file *g = NULL;
    if (CHECK(c3d_save_memory(f, NULL, &bytes, &size, NULL) == C3D_OK))
        g = OPEN_MEM(bytes, size, NULL);
    c3d_free(bytes);
    c3d_close(f);
    return g;
}

/* The stored CAL values are float: the test's matrix is rounded the same
 * way so that the generated channels match what the reader applies. */
static void make_cal(synth_plate *p, unsigned seed)
{
    uint32_t n = outputs_of(p->type);
    for (uint32_t r = 0; r < n; r++)
        for (uint32_t c = 0; c < n; c++) {
            double v = (r == c) ? 1.5 + 0.25 * (double)((r + seed) % 4)
                                : 0.02 * sin((double)(r * 7 + c * 3 + seed));
            if (p->type == 4 && r >= 3 && c >= 3 && r == c) v *= 1000; /* N mm per unit */
            p->cal[r * n + c] = (double)(float)v;
        }
}

static void synth_default(synth_plate *p, int type, unsigned k)
{
    memset(p, 0, sizeof *p);
    p->type = type;
    rotation(0.03 + 0.2 * k, -0.05 + 0.1 * k, 0.4 + 1.1 * k, p->R);
    p->centre[0] = 300.0 + 650.0 * k;
    p->centre[1] = -120.0 + 40.0 * k;
    p->centre[2] = 15.0 - 7.0 * k;
    p->half[0] = 200 + 10.0 * k;
    p->half[1] = 300 - 20.0 * k;
    if (uses_sensors(type)) {
        p->origin[0] = 120 + k, p->origin[1] = 210 - k, p->origin[2] = -48.5;
    } else if (type == 1) {
        p->origin[0] = 2.5, p->origin[1] = -1.5, p->origin[2] = -12;
    } else {
        p->origin[0] = 1.2, p->origin[1] = -0.8, p->origin[2] = -41.0 + k;
    }
    if (type == 4 || type == 6 || type == 7) make_cal(p, k);
    p->scale = 0.25 + 0.125 * k;
    p->offset = 3.0 * k;
}

/* A walking-like load: the CoP moves, forces change, a free moment. */
static void walk_load(int plate, uint64_t s, load *l)
{
    double ph = (double)s * 0.37 + plate;
    l->F[0] = 80 * sin(ph) + 10 * plate;
    l->F[1] = -35 * cos(1.3 * ph);
    l->F[2] = 650 + 200 * sin(0.7 * ph);
    l->u = 150 * sin(0.5 * ph);
    l->v = 220 * cos(0.4 * ph) - 30;
    l->Tn = 4000 * sin(ph + 0.3);
}

/* |a - b| <= tol for three components */
#define CHECK_VEC(a, b, tol, what, plate, smp)                                                     \
    do {                                                                                           \
        for (int i_ = 0; i_ < 3; i_++)                                                             \
            CHECK_MSG(fabs((a)[i_] - (b)[i_]) <= (tol),                                            \
                      "%s[%d] type %d sample %llu: got %.9g, expected %.9g (tol %g)", what, i_,    \
                      plate, (unsigned long long)(smp), (a)[i_], (b)[i_], (double)(tol));          \
    } while (0)

/* Compare every output of every sample with the load. */
static void check_plate(test_ctx *t, c3d_file *f, synth_plate *p, int k, load_fn loads,
                        uint64_t samples, unsigned flags, double length)
{
    c3d_force_sample *out = calloc(samples, sizeof *out);
    c3d_force_options o = {sizeof(c3d_force_options), flags, 0};
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_plate_forces(f, (size_t)k, &o, 0, samples, out, &err);
    CHECK_MSG(st == C3D_OK, "plate %d type %d: %s [%s]", k + 1, p->type, err.message, err.param);
    if (st == C3D_OK) {
        for (uint64_t s = 0; s < samples; s++) {
            load l;
            c3d_force_sample e;
            loads(k, s, &l);
            expected(p, &l, length, &e);
            double Fm = v_norm(e.force), Mm = v_norm(e.moment) + v_norm(e.moment_lab);
            /* float channels: ~1e-7 relative, a few times over for the
             * calibration matrices */
            CHECK_VEC(out[s].force, e.force, 2e-6 * Fm, "force", p->type, s);
            CHECK_VEC(out[s].moment, e.moment, 2e-6 * Mm, "moment", p->type, s);
            CHECK_VEC(out[s].moment_lab, e.moment_lab, 2e-6 * Mm, "moment_lab", p->type, s);
            double nz[3] = {p->R[0][2], p->R[1][2], p->R[2][2]};
            if (fabs(v_dot(l.F, nz)) < 10) { /* unloaded: no CoP */
                CHECK(isnan(out[s].cop[0]) && isnan(out[s].cop[1]) && isnan(out[s].cop[2]));
                CHECK(isnan(out[s].free_moment));
                continue;
            }
            CHECK_VEC(out[s].cop, e.cop, 2e-4 * length, "cop", p->type, s);
            CHECK_MSG(fabs(out[s].free_moment - e.free_moment) <= 0.05 * length,
                      "free moment type %d sample %llu: got %.9g expected %.9g", p->type,
                      (unsigned long long)s, out[s].free_moment, e.free_moment);
        }
    }
    free(out);
}

static void test_every_type(test_ctx *t)
{
    static const int types[] = {1, 2, 3, 4, 6, 7};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        synth_plate p[2];
        synth_default(&p[0], types[i], 0);
        synth_default(&p[1], types[i], 1);
        synth_file s = {p, 2, 6, 4, walk_load, {-1, -1}, "mm", 0, 0.5};
        c3d_file *f = build(t, &s);
        REQUIRE(f != NULL);
        CHECK_EQ_UINT(c3d_plate_count(f), 2);
        for (int k = 0; k < 2; k++) {
            c3d_plate m;
            c3d_error err;
            REQUIRE(c3d_plate_at(f, (size_t)k, &m, &err) == C3D_OK);
            CHECK_EQ_INT(m.type, types[i]);
            CHECK_EQ_UINT(m.nchannels, outputs_of(types[i]));
            CHECK_EQ_INT(m.origin_repaired, 0);
            CHECK_EQ_UINT(m.cal_size, (types[i] == 4 || types[i] == 6 || types[i] == 7)
                                          ? outputs_of(types[i])
                                          : 0);
            CHECK_VEC(m.centre, p[k].centre, 1e-4, "centre", types[i], 0);
            for (int a = 0; a < 3; a++) {
                double col[3] = {p[k].R[0][a], p[k].R[1][a], p[k].R[2][a]};
                CHECK_VEC(m.axes[a], col, 1e-6, "axis", types[i], a);
            }
            check_plate(t, f, &p[k], k, walk_load, 24, 0, 1.0);
            check_plate(t, f, &p[k], k, walk_load, 24, C3D_FORCES_SI, 0.001);
        }
        c3d_close(f);
    }
}

/* Two plates of different types in one file (CHANNEL rows = 8, unused 0). */
static void test_mixed_types(test_ctx *t)
{
    synth_plate p[2];
    synth_default(&p[0], 2, 0);
    synth_default(&p[1], 3, 1);
    synth_file s = {p, 2, 5, 2, walk_load, {0, 0}, "mm", 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    check_plate(t, f, &p[0], 0, walk_load, 10, 0, 1.0);
    check_plate(t, f, &p[1], 1, walk_load, 10, 0, 1.0);
    c3d_close(f);
}

/* CAL_MATRIX stored row by row, with MATRIX_STORE = "BYROW". */
static void test_matrix_store(test_ctx *t)
{
    synth_plate p[1];
    synth_default(&p[0], 4, 2);
    synth_file s = {p, 1, 3, 2, walk_load, {-1, -1}, "mm", 1, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    check_plate(t, f, &p[0], 0, walk_load, 6, 0, 1.0);
    c3d_close(f);
}

/* A positive ORIGIN z is repaired: types 1, 2, 4 negate the vector, types
 * 3, 6, 7 only z (x and y are sensor half-distances). */
static void test_origin_repair(test_ctx *t)
{
    static const int types[] = {1, 2, 3, 4, 6, 7};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        synth_plate p[1];
        synth_default(&p[0], types[i], 1);
        p[0].flip_origin = 1;
        synth_file s = {p, 1, 3, 2, walk_load, {-1, -1}, "mm", 0, 0};
        c3d_file *f = build(t, &s);
        REQUIRE(f != NULL);
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
        CHECK_EQ_INT(m.origin_repaired, 1);
        CHECK_VEC(m.origin, p[0].origin, 1e-5, "origin", types[i], 0);
        check_plate(t, f, &p[0], 0, walk_load, 6, 0, 1.0);
        c3d_close(f);
    }
}

/* Unloaded for the first frames, then loaded; a constant bias on every
 * plate channel (different per plate and channel). */
static void step_load(int plate, uint64_t s, load *l)
{
    if (s < 8) {
        memset(l, 0, sizeof *l);
        return;
    }
    walk_load(plate, s, l);
}

static void test_baseline(test_ctx *t)
{
    synth_plate p[2];
    synth_default(&p[0], 2, 0);
    synth_default(&p[1], 4, 1);
    for (int k = 0; k < 2; k++)
        for (int j = 0; j < 12; j++)
            p[k].bias[j] = 5.0 + 3.0 * j - 11.0 * k + (j >= 3 ? (k ? 40 : 400) : 0);
    /* ZERO 1,2: frames 1-2 = samples 0-7 at 4 samples per frame */
    synth_file s = {p, 2, 6, 4, step_load, {1, 2}, "mm", 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    c3d_plate m;
    REQUIRE(c3d_plate_at(f, 1, &m, NULL) == C3D_OK);
    CHECK_EQ_UINT(m.zero[0], 1);
    CHECK_EQ_UINT(m.zero[1], 2);
    check_plate(t, f, &p[0], 0, step_load, 24, 0, 1.0);
    check_plate(t, f, &p[1], 1, step_load, 24, 0, 1.0);

    /* Without the baseline the bias shows (plate 1, type 2: F = R bias). */
    c3d_force_sample out[24];
    c3d_force_options o = {sizeof(c3d_force_options), C3D_FORCES_NO_BASELINE, 0};
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 24, out, NULL) == C3D_OK);
    double want[3];
    r_apply(p[0].R, p[0].bias, want);
    CHECK_VEC(out[0].force, want, 1e-4, "unbaselined force", 2, 0);

    /* The analog data themselves are untouched, the EMG channel included. */
    const double *phys = c3d_analog_physical(f);
    c3d_info info;
    c3d_file_info(f, &info);
    REQUIRE(phys != NULL);
    CHECK_NEAR(phys[0 * info.analog_channels + 0], p[0].bias[0], 1e-4);
    CHECK_NEAR(phys[5 * info.analog_channels + info.analog_channels - 1], 1005.0, 1e-9);

    /* ZERO 0,2 means frames 1..2 */
    c3d_close(f);
    s.zero[0] = 0;
    f = build(t, &s);
    REQUIRE(f != NULL);
    REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
    CHECK_EQ_UINT(m.zero[0], 1);
    CHECK_EQ_UINT(m.zero[1], 2);
    check_plate(t, f, &p[0], 0, step_load, 24, 0, 1.0);
    c3d_close(f);
}

/* A light load: CoP and free moment NaN under the threshold. */
static void light_load(int plate, uint64_t s, load *l)
{
    walk_load(plate, s, l);
    if (s % 2) {
        l->F[0] = 0.5, l->F[1] = -0.25, l->F[2] = 4.0;
    }
}

static void test_threshold(test_ctx *t)
{
    synth_plate p[1];
    synth_default(&p[0], 2, 0);
    synth_file s = {p, 1, 4, 2, light_load, {-1, -1}, "mm", 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    c3d_force_sample out[8];
    REQUIRE(c3d_plate_forces(f, 0, NULL, 0, 8, out, NULL) == C3D_OK);
    for (int i = 0; i < 8; i++) {
        load l;
        c3d_force_sample e;
        light_load(0, (uint64_t)i, &l);
        expected(&p[0], &l, 1.0, &e);
        CHECK_VEC(out[i].force, e.force, 1e-3, "force", 2, i);
        CHECK_VEC(out[i].moment_lab, e.moment_lab, 1e-1, "moment_lab", 2, i);
        if (i % 2) {
            CHECK(isnan(out[i].cop[0]) && isnan(out[i].cop[1]) && isnan(out[i].cop[2]));
            CHECK(isnan(out[i].free_moment));
        } else {
            CHECK(!isnan(out[i].cop[0]) && !isnan(out[i].free_moment));
        }
    }
    /* with a 1 N threshold the light samples have a CoP */
    c3d_force_options o = {sizeof(c3d_force_options), 0, 1.0};
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 8, out, NULL) == C3D_OK);
    load l;
    c3d_force_sample e;
    light_load(0, 1, &l);
    expected(&p[0], &l, 1.0, &e);
    CHECK_VEC(out[1].cop, e.cop, 0.05, "light cop", 2, 1);
    CHECK_NEAR(out[1].free_moment, e.free_moment, 0.5);
    o.cop_threshold = -1;
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &o, 0, 8, out, NULL), C3D_ERR_INVALID_ARG);
    c3d_close(f);
}

/* C3D_FORCES_POINT_RATE: force and moments averaged per frame; CoP and
 * free moment from the averages (the averaged force system). */
static void test_point_rate(test_ctx *t)
{
    synth_plate p[1];
    synth_default(&p[0], 3, 1);
    synth_file s = {p, 1, 5, 4, walk_load, {-1, -1}, "mm", 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    c3d_force_sample per[20], fr[5];
    c3d_force_options o = {sizeof(c3d_force_options), C3D_FORCES_POINT_RATE, 0};
    REQUIRE(c3d_plate_forces(f, 0, NULL, 0, 20, per, NULL) == C3D_OK);
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 5, fr, NULL) == C3D_OK);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &o, 0, 6, fr, NULL), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &o, 5, 1, fr, NULL), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &o, 5, 0, fr, NULL), C3D_OK);
    c3d_plate m;
    REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
    double n[3] = {-m.axes[2][0], -m.axes[2][1], -m.axes[2][2]};
    for (int k = 0; k < 5; k++) {
        double F[3] = {0, 0, 0}, M[3] = {0, 0, 0}, ML[3] = {0, 0, 0};
        for (int j = 0; j < 4; j++)
            for (int i = 0; i < 3; i++) {
                F[i] += per[4 * k + j].force[i] / 4;
                M[i] += per[4 * k + j].moment[i] / 4;
                ML[i] += per[4 * k + j].moment_lab[i] / 4;
            }
        CHECK_VEC(fr[k].force, F, 1e-6, "frame force", 3, k);
        CHECK_VEC(fr[k].moment, M, 1e-4, "frame moment", 3, k);
        CHECK_VEC(fr[k].moment_lab, ML, 1e-3, "frame moment_lab", 3, k);
        /* the CoP with the free moment reproduces the moment about the lab origin */
        double c[3], rebuilt[3];
        v_cross(fr[k].cop, fr[k].force, c);
        for (int i = 0; i < 3; i++) rebuilt[i] = c[i] + fr[k].free_moment * n[i];
        CHECK_VEC(rebuilt, ML, 1e-3, "frame force system", 3, k);
        double d[3] = {fr[k].cop[0] - m.centre[0], fr[k].cop[1] - m.centre[1],
                       fr[k].cop[2] - m.centre[2]};
        CHECK_NEAR(v_dot(d, n), 0.0, 1e-6);
    }
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Repairs: CHANNEL laid end to end, Kistler sensor offsets                 */
/* ------------------------------------------------------------------------ */

/* How many diagnostics of the file hold `text`. */
static int diagnostics_with(const c3d_file *f, const char *text)
{
    int n = 0;
    for (size_t i = 0; i < c3d_diagnostic_count(f); i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) == C3D_OK && strstr(d.message, text)) n++;
    }
    return n;
}

/* EVaRT-like: plates of types 3, 3, 2, 2 (8 + 8 + 6 + 6 channels) with a
 * CHANNEL of 6 rows, each column six consecutive channels (1-6, 7-12,
 * 13-18, 19-24); the labels P1.., P2.., P3.., P4.. confirm the layout. */
static void test_channel_layout(test_ctx *t)
{
    synth_plate p[4];
    static const int types[4] = {3, 3, 2, 2};
    static const uint32_t starts[4] = {0, 8, 16, 22};
    for (unsigned k = 0; k < 4; k++) synth_default(&p[k], types[k], k);
    synth_file s = {p, 4, 4, 2, walk_load, {-1, -1}, "mm", 0, 0, 6, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(diagnostics_with(f, "FORCE_PLATFORM:CHANNEL has 6 rows"), 1);
    CHECK_EQ_INT(diagnostics_with(f, "from channel 1 (28 channels)"), 1);
    for (int k = 0; k < 4; k++) {
        c3d_plate m;
        c3d_error err;
        memset(&err, 0, sizeof err);
        c3d_status st = c3d_plate_at(f, (size_t)k, &m, &err);
        CHECK_MSG(st == C3D_OK, "plate %d: %s", k + 1, err.message);
        if (st != C3D_OK) continue;
        CHECK_EQ_UINT(m.nchannels, outputs_of(types[k]));
        for (uint32_t j = 0; j < m.nchannels; j++) CHECK_EQ_UINT(m.channels[j], starts[k] + j);
        /* plates 3 and 4 included: they read their own channels (Fz ~650 N) */
        check_plate(t, f, &p[k], k, walk_load, 8, 0, 1.0);
    }
    c3d_close(f);

    /* The same file with labels that name no plate: plates 1 and 2 (type 3
     * needs 8 rows) are unusable, each with its own error; plates 3 and 4
     * keep the channels CHANNEL gives them; no repair, no diagnostic. */
    s.plain_labels = 1;
    f = build(t, &s);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(diagnostics_with(f, "FORCE_PLATFORM:CHANNEL"), 0);
    for (size_t k = 0; k < 2; k++) {
        c3d_plate m;
        c3d_error err;
        memset(&err, 0, sizeof err);
        CHECK_EQ_INT(c3d_plate_at(f, k, &m, &err), C3D_ERR_BAD_PARAMETERS);
        CHECK_EQ_STR(err.param, "FORCE_PLATFORM:CHANNEL");
    }
    c3d_plate m;
    REQUIRE(c3d_plate_at(f, 2, &m, NULL) == C3D_OK);
    CHECK_EQ_UINT(m.channels[0], 12);
    REQUIRE(c3d_plate_at(f, 3, &m, NULL) == C3D_OK);
    CHECK_EQ_UINT(m.channels[0], 18);
    c3d_close(f);

    /* one label out of order (channel 20, plate 3's, names plate 4): no repair */
    s.plain_labels = 0;
    f = build(t, &s);
    REQUIRE(f != NULL);
    REQUIRE(c3d_set_analog_label(f, 19, "P4C9") == C3D_OK);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_ERR_BAD_PARAMETERS);
    REQUIRE(c3d_set_analog_label(f, 19, "P3C4") == C3D_OK);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    c3d_close(f);
}

/* Types 3, 6, 7 with ORIGIN x, y stored negative: |a|, |b| are used (a
 * negative sign would mirror the CoP through the plate centre), with a
 * diagnostic naming the plate. */
static void test_sensor_offsets(test_ctx *t)
{
    static const int types[] = {3, 6, 7};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        synth_plate p[2];
        synth_default(&p[0], types[i], 0);
        synth_default(&p[1], types[i], 1);
        p[1].negate_ab = 1;
        synth_file s = {p, 2, 4, 2, walk_load, {-1, -1}, "mm", 0, 0, 0, 0};
        c3d_file *f = build(t, &s);
        REQUIRE(f != NULL);
        CHECK_EQ_INT(diagnostics_with(f, "ORIGIN of plate 2"), 1);
        CHECK_EQ_INT(diagnostics_with(f, "ORIGIN of plate 1"), 0);
        CHECK_EQ_INT(diagnostics_with(f, "negative sensor offset (a -121, b -209)"), 1);
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 1, &m, NULL) == C3D_OK);
        CHECK_NEAR(m.origin[0], 121.0, 1e-4);
        CHECK_NEAR(m.origin[1], 209.0, 1e-4);
        CHECK_EQ_INT(m.origin_repaired, 0);
        check_plate(t, f, &p[0], 0, walk_load, 8, 0, 1.0);
        check_plate(t, f, &p[1], 1, walk_load, 8, 0, 1.0);
        c3d_close(f);
    }
    /* a type-2 plate's ORIGIN x, y are a direction: kept as stored */
    synth_plate q[1];
    synth_default(&q[0], 2, 0);
    synth_file s2 = {q, 1, 2, 2, walk_load, {-1, -1}, "mm", 0, 0, 0, 0};
    c3d_file *f = build(t, &s2);
    REQUIRE(f != NULL);
    c3d_plate m;
    REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
    CHECK_NEAR(m.origin[1], -0.8, 1e-6);
    CHECK_EQ_INT(diagnostics_with(f, "negative sensor offset"), 0);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Baseline options: --zero A:B and --zero auto                             */
/* ------------------------------------------------------------------------ */

/* 30 frames of 4 samples at 50 Hz: unloaded frames 0-6 (noise +-2 N) and
 * 20-29 (noise +-0.2 N), loaded in between. */
static double rest_noise(uint64_t s)
{
    return (double)((s * 7u) % 5u) / 2.0 - 1.0;
}

static void rest_load(int plate, uint64_t s, load *l)
{
    uint64_t frame = s / 4;
    if (frame >= 7 && frame < 20) {
        walk_load(plate, s, l);
        return;
    }
    memset(l, 0, sizeof *l);
    l->F[2] = rest_noise(s) * (frame < 7 ? 2.0 : 0.2);
}

/* As rest_load with a light, changing load in the rests (+-20 N per frame). */
static void shaky_load(int plate, uint64_t s, load *l)
{
    rest_load(plate, s, l);
    uint64_t frame = s / 4;
    if (frame < 7 || frame >= 20) l->F[2] = 20.0 * (double)(frame % 2) + 5.0;
}

static void test_zero_options(test_ctx *t)
{
    synth_plate p[1];
    synth_default(&p[0], 2, 0);
    memset(&p[0].R, 0, sizeof p[0].R); /* level, Z up: plate z points down */
    p[0].R[0][0] = 1, p[0].R[1][1] = -1, p[0].R[2][2] = -1;
    /* unloaded, the plate reads (25, 22, -71) N in plate axes */
    p[0].bias[0] = 25, p[0].bias[1] = 22, p[0].bias[2] = -71;
    synth_file s = {p, 1, 30, 4, rest_load, {0, 0}, "mm", 0, 0, 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    c3d_force_sample out[120], ref[120];
    c3d_plate_zero z;

    /* ZERO 0,0: no baseline; the offset shows in every sample */
    c3d_force_options o = {sizeof(c3d_force_options), 0, 0, C3D_ZERO_FILE, {0, 0}};
    REQUIRE(c3d_plate_baseline(f, 0, &o, &z, NULL) == C3D_OK);
    CHECK_EQ_INT(z.has_window, 0);
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 120, out, NULL) == C3D_OK);
    CHECK_NEAR(out[100].force[2], 71.0, 0.25); /* lab z = -plate z */
    CHECK(!isnan(out[100].cop[0]));            /* a CoP on an unloaded plate */

    /* auto: the quiet window at the end, 5 frames (0.1 s at 50 Hz) */
    o.zero = C3D_ZERO_AUTO;
    REQUIRE(c3d_plate_baseline(f, 0, &o, &z, NULL) == C3D_OK);
    CHECK_EQ_INT(z.has_window, 1);
    CHECK_EQ_UINT(z.frames[1] - z.frames[0] + 1, 5);
    CHECK_MSG(z.frames[0] >= 20 && z.frames[1] <= 29, "auto window %llu-%llu",
              (unsigned long long)z.frames[0], (unsigned long long)z.frames[1]);
    CHECK_NEAR(z.force[0], 25.0, 0.25);
    CHECK_NEAR(z.force[1], -22.0, 0.25);
    CHECK_NEAR(z.force[2], 71.0, 0.25);
    CHECK_NEAR(z.normal_force, 71.0, 0.25);
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 120, out, NULL) == C3D_OK);
    for (uint64_t i = 0; i < 120; i++) {
        load l;
        c3d_force_sample e;
        rest_load(0, i, &l);
        expected(&p[0], &l, 1.0, &e);
        CHECK_VEC(out[i].force, e.force, 0.25, "auto-baselined force", 2, i);
        if (i >= 28 && i < 80) CHECK_VEC(out[i].cop, e.cop, 1.0, "auto-baselined cop", 2, i);
        if (i >= 80) CHECK(isnan(out[i].cop[0]) && isnan(out[i].free_moment));
    }
    /* the same as the window given explicitly */
    c3d_force_options ex = {
        sizeof(c3d_force_options), 0, 0, C3D_ZERO_FRAMES, {z.frames[0], z.frames[1]}};
    REQUIRE(c3d_plate_forces(f, 0, &ex, 0, 120, ref, NULL) == C3D_OK);
    CHECK(memcmp(out, ref, sizeof out) == 0);

    /* frames 0-4 (the noisier rest): within the noise of the load */
    ex.zero_frames[0] = 0, ex.zero_frames[1] = 4;
    REQUIRE(c3d_plate_baseline(f, 0, &ex, &z, NULL) == C3D_OK);
    CHECK_EQ_UINT(z.frames[0], 0);
    CHECK_EQ_UINT(z.frames[1], 4);
    REQUIRE(c3d_plate_forces(f, 0, &ex, 0, 120, out, NULL) == C3D_OK);
    load l;
    c3d_force_sample e;
    rest_load(0, 50, &l);
    expected(&p[0], &l, 1.0, &e);
    CHECK_VEC(out[50].force, e.force, 2.5, "frames 0-4 baseline", 2, 50);
    /* per frame, the same window */
    ex.flags = C3D_FORCES_POINT_RATE;
    REQUIRE(c3d_plate_forces(f, 0, &ex, 0, 30, ref, NULL) == C3D_OK);
    CHECK_NEAR(ref[25].force[2], 0.0, 2.5);

    /* errors */
    ex.flags = 0;
    ex.zero_frames[1] = 30;
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &ex, 0, 1, out, NULL), C3D_ERR_RANGE);
    ex.zero_frames[0] = 5, ex.zero_frames[1] = 4;
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &ex, 0, 1, out, NULL), C3D_ERR_INVALID_ARG);
    ex.zero = 7;
    CHECK_EQ_INT(c3d_plate_baseline(f, 0, &ex, &z, NULL), C3D_ERR_INVALID_ARG);
    /* C3D_FORCES_NO_BASELINE wins over any source */
    c3d_force_options nb = {
        sizeof(c3d_force_options), C3D_FORCES_NO_BASELINE, 0, C3D_ZERO_AUTO, {0, 0}};
    REQUIRE(c3d_plate_baseline(f, 0, &nb, &z, NULL) == C3D_OK);
    CHECK_EQ_INT(z.has_window, 0);
    c3d_close(f);

    /* a trial shorter than 0.1 s: no auto window */
    s.frames = 4;
    f = build(t, &s);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_plate_baseline(f, 0, &o, &z, NULL), C3D_ERR_NO_DATA);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &o, 0, 1, out, NULL), C3D_ERR_NO_DATA);
    c3d_close(f);

    /* a plate loaded throughout (650 +- 200 N): no unloaded window */
    synth_plate w[1];
    synth_default(&w[0], 2, 0);
    synth_file sw = {w, 1, 30, 4, walk_load, {0, 0}, "mm", 0, 0, 0, 0};
    f = build(t, &sw);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_plate_baseline(f, 0, &o, &z, NULL), C3D_ERR_NOT_FOUND);
    c3d_close(f);

    /* an offset against the load (lab -71 N while the load is up): the
     * windows across the load's onset average near 0 N but are not
     * steady; the rests are found all the same */
    p[0].bias[2] = 71;
    s.frames = 30;
    f = build(t, &s);
    REQUIRE(f != NULL);
    REQUIRE(c3d_plate_baseline(f, 0, &o, &z, NULL) == C3D_OK);
    CHECK_MSG(z.frames[0] >= 20 && z.frames[1] <= 29, "auto window %llu-%llu",
              (unsigned long long)z.frames[0], (unsigned long long)z.frames[1]);
    CHECK_NEAR(z.normal_force, -71.0, 0.25);
    REQUIRE(c3d_plate_forces(f, 0, &o, 0, 120, out, NULL) == C3D_OK);
    for (uint64_t i = 0; i < 120; i += 7) {
        rest_load(0, i, &l);
        expected(&p[0], &l, 1.0, &e);
        CHECK_VEC(out[i].force, e.force, 0.25, "auto-baselined force (offset against the load)", 2,
                  i);
    }
    c3d_close(f);
    p[0].bias[2] = -71;

    /* rests that are not steady (+-20 N): no unloaded window either */
    synth_plate q[1];
    synth_default(&q[0], 2, 0);
    synth_file sq = {q, 1, 30, 4, shaky_load, {0, 0}, "mm", 0, 0, 0, 0};
    f = build(t, &sq);
    REQUIRE(f != NULL);
    CHECK_EQ_INT(c3d_plate_baseline(f, 0, &o, &z, NULL), C3D_ERR_NOT_FOUND);
    c3d_close(f);

    /* a file ZERO is reported as its window (frames 1..2 = indices 0..1) */
    s.frames = 30;
    s.zero[0] = 1, s.zero[1] = 2;
    f = build(t, &s);
    REQUIRE(f != NULL);
    REQUIRE(c3d_plate_baseline(f, 0, NULL, &z, NULL) == C3D_OK);
    CHECK_EQ_INT(z.has_window, 1);
    CHECK_EQ_UINT(z.frames[0], 0);
    CHECK_EQ_UINT(z.frames[1], 1);
    c3d_close(f);
}

/* ------------------------------------------------------------------------ */
/* Errors                                                                   */
/* ------------------------------------------------------------------------ */

static c3d_file *one_plate_file(test_ctx *t, int type)
{
    synth_plate p[1];
    synth_default(&p[0], type, 0);
    synth_file s = {p, 1, 2, 2, walk_load, {1, 1}, "mm", 0, 0};
    return build(t, &s);
}

#define CHECK_PLATE_ERR(f, want_, param_name)                                                      \
    do {                                                                                           \
        c3d_plate m_;                                                                              \
        c3d_error e_;                                                                              \
        memset(&e_, 0, sizeof e_);                                                                 \
        c3d_status st_ = c3d_plate_at((f), 0, &m_, &e_);                                           \
        CHECK_EQ_INT(st_, (want_));                                                                \
        CHECK_EQ_INT(e_.code, (want_));                                                            \
        CHECK_EQ_STR(e_.param, (param_name));                                                      \
        CHECK(e_.message != NULL && e_.message[0] != '\0');                                        \
        const c3d_param *p_ = c3d_find_param((f), (param_name));                                   \
        if (p_) CHECK_EQ_UINT(e_.offset, c3d_param_offset(p_));                                    \
        c3d_force_sample o_;                                                                       \
        CHECK_EQ_INT(c3d_plate_forces((f), 0, NULL, 0, 1, &o_, NULL), (want_));                    \
    } while (0)

static void set_i16(test_ctx *t, c3d_file *f, const char *name, int ndims, const int *dims,
                    const int16_t *v)
{
    CHECK(c3d_set_param(f, name, C3D_TYPE_INT16, ndims, dims, v, NULL) == C3D_OK);
}

static void test_errors(test_ctx *t)
{
    c3d_file *f = one_plate_file(t, 2);
    REQUIRE(f != NULL);
    c3d_plate m;
    c3d_error err;
    c3d_force_sample out[4];
    /* plate index */
    CHECK_EQ_INT(c3d_plate_at(f, 1, &m, &err), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_plate_at(NULL, 0, &m, &err), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_plate_at(f, 0, NULL, &err), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, NULL, 0, 1, NULL, NULL), C3D_ERR_INVALID_ARG);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, NULL, 0, 5, out, NULL), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, NULL, 4, 1, out, NULL), C3D_ERR_RANGE);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, NULL, 3, 1, out, NULL), C3D_OK);

    /* channel 0, channel beyond ANALOG:USED, too few rows */
    int d2[2] = {6, 1}, d25[2] = {5, 1};
    int16_t ch[6] = {1, 2, 0, 4, 5, 6};
    set_i16(t, f, "FORCE_PLATFORM:CHANNEL", 2, d2, ch);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CHANNEL");
    ch[2] = 8; /* 6 plate channels + EMG = 7 */
    set_i16(t, f, "FORCE_PLATFORM:CHANNEL", 2, d2, ch);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CHANNEL");
    ch[2] = 7; /* the EMG channel: allowed (a plate may use any channel) */
    set_i16(t, f, "FORCE_PLATFORM:CHANNEL", 2, d2, ch);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    /* too few rows; laid end to end from channel 2 the outputs would reach
     * the EMG channel, whose label names no plate: not repaired */
    ch[0] = 2;
    set_i16(t, f, "FORCE_PLATFORM:CHANNEL", 2, d25, ch);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CHANNEL");
    ch[0] = 1;
    ch[2] = 3;
    set_i16(t, f, "FORCE_PLATFORM:CHANNEL", 2, d2, ch);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);

    /* CORNERS: wrong dimensions, degenerate, missing */
    float corners[12] = {0};
    int d3[3] = {3, 3, 1}, d34[3] = {3, 4, 1};
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CORNERS", C3D_TYPE_FLOAT, 3, d3, corners, NULL) ==
          C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CORNERS");
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CORNERS", C3D_TYPE_FLOAT, 3, d34, corners, NULL) ==
          C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CORNERS");
    CHECK(c3d_remove_param(f, "FORCE_PLATFORM:CORNERS") == C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CORNERS");
    c3d_close(f);

    /* ORIGIN: missing, wrong dimensions */
    f = one_plate_file(t, 2);
    REQUIRE(f != NULL);
    float origin[3] = {0, 0, -40};
    int d1[1] = {2};
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:ORIGIN", C3D_TYPE_FLOAT, 1, d1, origin, NULL) == C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:ORIGIN");
    CHECK(c3d_remove_param(f, "FORCE_PLATFORM:ORIGIN") == C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:ORIGIN");
    c3d_close(f);

    /* ZERO that ends before it starts; ZERO beyond the data */
    f = one_plate_file(t, 2);
    REQUIRE(f != NULL);
    int dz[1] = {2};
    int16_t z[2] = {5, 3};
    set_i16(t, f, "FORCE_PLATFORM:ZERO", 1, dz, z);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:ZERO");
    z[0] = 30, z[1] = 40;
    set_i16(t, f, "FORCE_PLATFORM:ZERO", 1, dz, z);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, NULL, 0, 1, out, &err), C3D_ERR_BAD_PARAMETERS);
    CHECK_EQ_STR(err.param, "FORCE_PLATFORM:ZERO");
    c3d_force_options nb = {sizeof(c3d_force_options), C3D_FORCES_NO_BASELINE, 0};
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &nb, 0, 1, out, NULL), C3D_OK);
    /* 1,0 and 0,0: no baseline */
    z[0] = 1, z[1] = 0;
    set_i16(t, f, "FORCE_PLATFORM:ZERO", 1, dz, z);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    CHECK_EQ_UINT(m.zero[0], 0);
    CHECK_EQ_UINT(m.zero[1], 0);

    /* SI needs a known length unit */
    CHECK(c3d_set_param_string(f, "POINT:UNITS", "furlong") == C3D_OK);
    c3d_force_options si = {sizeof(c3d_force_options), C3D_FORCES_SI, 0};
    memset(&err, 0, sizeof err);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &si, 0, 1, out, &err), C3D_ERR_UNSUPPORTED);
    CHECK_EQ_STR(err.param, "POINT:UNITS");
    CHECK(c3d_set_param_string(f, "POINT:UNITS", "m") == C3D_OK);
    CHECK_EQ_INT(c3d_plate_forces(f, 0, &si, 0, 1, out, &err), C3D_OK);

    /* TYPE: types without a confirmed definition, unknown types */
    static const struct {
        int16_t type;
        const char *message;
    } unsupported[] = {
        {5, "plate type 5 is not supported"},   {11, "plate type 11 is not supported"},
        {12, "plate type 12 is not supported"}, {21, "plate type 21 is not supported"},
        {0, "plate type 0 is not supported"},   {99, "plate type is not supported"},
        {-3, "plate type is not supported"},
    };
    int dt[1] = {1};
    for (size_t i = 0; i < sizeof unsupported / sizeof unsupported[0]; i++) {
        set_i16(t, f, "FORCE_PLATFORM:TYPE", 1, dt, &unsupported[i].type);
        CHECK_PLATE_ERR(f, C3D_ERR_UNSUPPORTED, "FORCE_PLATFORM:TYPE");
        memset(&err, 0, sizeof err);
        c3d_plate_at(f, 0, &m, &err);
        CHECK_EQ_STR(err.message, unsupported[i].message);
    }
    /* TYPE 4 needs CAL_MATRIX (6,6,USED) */
    int16_t four = 4;
    set_i16(t, f, "FORCE_PLATFORM:TYPE", 1, dt, &four);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CAL_MATRIX");
    float cal[36] = {0};
    int dc[3] = {6, 5, 1};
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CAL_MATRIX", C3D_TYPE_FLOAT, 3, dc, cal, NULL) ==
          C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:CAL_MATRIX");
    dc[1] = 6;
    CHECK(c3d_set_param(f, "FORCE_PLATFORM:CAL_MATRIX", C3D_TYPE_FLOAT, 3, dc, cal, NULL) ==
          C3D_OK);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    CHECK_EQ_UINT(m.cal_size, 6);
    CHECK(c3d_set_param_string(f, "FORCE_PLATFORM:MATRIX_STORE", "SIDEWAYS") == C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:MATRIX_STORE");
    CHECK(c3d_set_param_string(f, "FORCE_PLATFORM:MATRIX_STORE", "bycolumn") == C3D_OK);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_OK);
    /* TYPE missing */
    CHECK(c3d_remove_param(f, "FORCE_PLATFORM:TYPE") == C3D_OK);
    CHECK_PLATE_ERR(f, C3D_ERR_BAD_PARAMETERS, "FORCE_PLATFORM:TYPE");
    c3d_close(f);

    /* USED absent or 0: no plates */
    f = one_plate_file(t, 1);
    REQUIRE(f != NULL);
    double zero = 0;
    CHECK(c3d_set_param_numbers(f, "FORCE_PLATFORM:USED", C3D_TYPE_INT16, &zero, 1) == C3D_OK);
    CHECK_EQ_UINT(c3d_plate_count(f), 0);
    CHECK_EQ_INT(c3d_plate_at(f, 0, &m, NULL), C3D_ERR_RANGE);
    CHECK(c3d_remove_param(f, "FORCE_PLATFORM:USED") == C3D_OK);
    CHECK_EQ_UINT(c3d_plate_count(f), 0);
    c3d_close(f);
    CHECK_EQ_UINT(c3d_plate_count(NULL), 0);
}

/* A params-only handle has the model but no samples. */
static void test_params_only(test_ctx *t)
{
    synth_plate p[1];
    synth_default(&p[0], 2, 0);
    synth_file s = {p, 1, 2, 2, walk_load, {-1, -1}, "mm", 0, 0};
    c3d_file *f = build(t, &s);
    REQUIRE(f != NULL);
    void *bytes = NULL;
    size_t size = 0;
    REQUIRE(c3d_save_memory(f, NULL, &bytes, &size, NULL) == C3D_OK);
    c3d_open_options oo = {sizeof(c3d_open_options), NULL, C3D_OPEN_PARAMS_ONLY};
    c3d_file *g = OPEN_MEM(bytes, size, &oo);
    c3d_free(bytes);
    c3d_close(f);
    REQUIRE(g != NULL);
    c3d_plate m;
    CHECK_EQ_INT(c3d_plate_at(g, 0, &m, NULL), C3D_OK);
    c3d_force_sample out[1];
    CHECK_EQ_INT(c3d_plate_forces(g, 0, NULL, 0, 1, out, NULL), C3D_ERR_NO_DATA);
    c3d_close(g);
}

/* ------------------------------------------------------------------------ */
/* The c3d.org samples                                                      */
/* ------------------------------------------------------------------------ */

static int have_samples(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

#define NEED_SAMPLES()                                                                             \
    do {                                                                                           \
        if (!have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());     \
    } while (0)

static c3d_file *open_sample(test_ctx *t, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", samples_dir(), rel);
    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_path(&f, path, NULL, &err);
    CHECK_MSG(st == C3D_OK, "open %s: %s", rel, err.message ? err.message : "");
    return st == C3D_OK ? f : NULL;
}

/* Every output of one plate, all samples; NULL on failure. */
static c3d_force_sample *all_forces(test_ctx *t, c3d_file *f, size_t plate, uint64_t *n)
{
    *n = c3d_analog_samples(f);
    c3d_force_sample *out = calloc(*n ? *n : 1, sizeof *out);
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_plate_forces(f, plate, NULL, 0, *n, out, &err);
    CHECK_MSG(st == C3D_OK, "plate %zu: %s [%s]", plate + 1, err.message ? err.message : "",
              err.param);
    if (st != C3D_OK) {
        free(out);
        return NULL;
    }
    return out;
}

/* Force, moment about the plate origin, moment about the lab origin, CoP
 * and free moment at chosen samples, computed independently. */
typedef struct pin {
    const char *file;
    int plate;
    int sample;
    double v[13];
} pin;

static const pin pins[] = {
    {"sample_10/TYPE-2.C3D",
     0,
     1194,
     {-57.7402381, -9.45088242, 381.175819, -8131.60182, 5527.47287, -1178.77745, 88113.4555,
      -80176.5234, 11275.4075, 210.241758, 231.145983, 0.652733156, -84.0468519}},
    {"sample_10/TYPE-2.C3D",
     0,
     1596,
     {55.8090247, -10.2935518, 365.294895, -2385.76122, -28540.8923, -1666.53658, 89803.9672,
      -114761.773, -18180.6955, 314.282841, 245.818038, 0.728246029, -1226.74886}},
    {"sample_10/TYPE-2.C3D",
     0,
     1644,
     {84.891844, -9.32185941, 398.247886, -3601.4096, -32357.1278, -1000.08504, 96974.5748,
      -127240.367, -24660.1454, 319.661848, 243.485299, 0.723326525, -1010.39071}},
    {"sample_10/TYPE-4.C3D",
     0,
     1193,
     {-61.5310285, -9.99940379, 379.665112, -10614.5119, 7322.11498, -1134.65073, 85227.5486,
      -77894.3809, 12153.7612, 205.060646, 224.464544, 0.631987188, 392.712801}},
    {"sample_10/TYPE-4.C3D",
     0,
     1595,
     {58.0106754, -12.3745332, 358.200381, -3784.22262, -33727.3819, -2017.57083, 86531.1729,
      -118394.572, -19569.1268, 330.654589, 241.545731, 0.721344046, -1465.20568}},
    {"sample_10/TYPE-4.C3D",
     0,
     1644,
     {89.652994, -11.1155976, 390.878992, -5556.94257, -38328.0618, -1251.56624, 93085.7433,
      -131688.521, -26531.4345, 337.077724, 238.123175, 0.713651382, -1436.16455}},
    {"sample_10/TYPE-2a.c3d",
     0,
     1826,
     {-25.9401649, -49.9060773, 527.956945, 66743.4601, -40643.9828, 3086.85608, 186971.351,
      -173419.2, -3556.78973, 328.47224, 354.141285, 0, 3649.48791}},
    {"sample_10/TYPE-2a.c3d",
     0,
     1848,
     {-3.93246552, -45.7986772, 490.136146, 61346.2826, -39848.638, 570.606962, 172982.218,
      -163896.164, -10124.8053, 334.389059, 352.926875, 0, 3801.89847}},
    {"sample_10/TYPE-2a.c3d",
     0,
     2082,
     {14.877534, -9.01877696, 416.635348, 49178.1005, -53170.6632, -3037.59932, 145236.69,
      -159324.796, -8765.61876, 382.408255, 348.594257, 0, -130.541101}},
    {"sample_10/TYPE-2a.c3d",
     1,
     2226,
     {-17.5147496, 28.1570019, 588.222063, -53399.5079, -18267.0459, -3727.96697, 139011.571,
      -465698.08, 23418.8358, 791.704544, 236.324986, 0, -3012.36348}},
    {"sample_10/TYPE-2a.c3d",
     1,
     2252,
     {0.086849996, 34.0424418, 544.220933, -52818.7628, -20799.1744, -1752.26796, 125550.908,
      -435477.578, 24158.4847, 800.185277, 230.698417, 0, -3061.73982}},
    {"sample_10/TYPE-2a.c3d",
     1,
     2484,
     {12.6858896, 16.3861222, 422.316166, -49624.665, -50171.8644, 5479.53599, 88349.0784,
      -372518.07, 13842.1915, 882.083376, 209.20127, 0, 2042.16977}},
    {"sample_10/TYPE-4a.c3d",
     0,
     1826,
     {-26.1010242, -51.0033029, 527.114971, 66776.2832, -40826.9368, 2807.10716, 186766.659,
      -173382.541, -4077.35279, 328.927369, 354.318639, 0, 3450.95008}},
    {"sample_10/TYPE-4a.c3d",
     0,
     1848,
     {-4.08643755, -46.36927, 488.939068, 61374.2446, -40085.1154, 343.728259, 172710.98,
      -163823.313, -10460.6431, 335.05875, 353.236204, 0, 3632.30884}},
    {"sample_10/TYPE-4a.c3d",
     0,
     2083,
     {14.0531492, -8.69648064, 414.108502, 48695.7169, -53071.7488, -3391.86745, 144182.131,
      -158553.511, -8847.45438, 382.879149, 348.174767, 0, -624.801312}},
    {"sample_10/TYPE-4a.c3d",
     1,
     2226,
     {-16.8216411, 29.5492965, 588.62518, -53332.9765, -18035.4644, -4179.56009, 139270.376,
      -465804.155, 23802.8553, 791.342556, 236.602818, 0, -3560.80827}},
    {"sample_10/TYPE-4a.c3d",
     1,
     2252,
     {0.671279131, 35.4371139, 544.704281, -52788.5429, -20564.151, -2123.52982, 125799.581,
      -435636.561, 24659.9678, 799.767096, 230.950234, 0, -3526.43785}},
    {"sample_10/TYPE-4a.c3d",
     1,
     2484,
     {12.6489405, 18.1666061, 422.718194, -49788.2988, -49965.5182, 5231.32859, 88394.4448,
      -372616.427, 14962.6501, 881.477145, 209.109629, 0, 1594.21729}},
    {"sample_10/TYPE-3.c3d",
     0,
     173,
     {-36.8732793, -28.4552795, 674.513587, 118623.038, 30907.9674, 9223.00463, 317091.36,
      -371425.011, 3099.60028, 550.656084, 470.10374, 0, 1434.40651}},
    {"sample_10/TYPE-3.c3d",
     0,
     176,
     {-20.4764796, -27.0888794, 724.289585, 129749.437, 27277.2474, 7153.88466, 343213.902,
      -406676.959, -3041.39158, 561.483924, 473.862815, 0, 2465.53645}},
    {"sample_10/TYPE-3.c3d",
     0,
     207,
     {51.942719, -25.7224795, 634.009588, 123600.638, -26188.0315, -9617.699, 310254.529,
      -413108.018, -40607.5333, 651.58008, 489.353056, 0, 1571.05024}},
    {"sample_10/TYPE-3.c3d",
     1,
     125,
     {-4.65551991, -4.34807992, 139.787597, -4826.3199, 22273.2956, 132.150397, 36461.1218,
      -5214.01638, 652.207105, 37.2995636, 260.832309, 0, -399.92142}},
    {"sample_10/TYPE-3.c3d",
     1,
     148,
     {30.4804794, 35.5703193, 657.067588, -27664.7195, 95707.5342, -4712.71352, 172062.558,
      -38784.5118, -6697.07275, 59.0266702, 261.864321, 0, -814.920216}},
    {"sample_10/TYPE-3.c3d",
     1,
     155,
     {48.8292791, 35.8631193, 577.035589, -22979.9195, 76382.7345, -3514.18554, 152887.379,
      -43956.1404, -10917.1015, 76.1757876, 264.953119, 0, -711.53307}},
    {"sample_10/TYPE-3.c3d",
     2,
     268,
     {4.31298601, -12.9431446, 405.614587, 61663.2098, 67399.9962, 2199.43646, 182351.235,
      -692488.645, -23331.8799, 1707.25774, 449.567744, 0, 704.383382}},
    {"sample_10/TYPE-3.c3d",
     2,
     279,
     {21.8398615, -37.827161, 727.120842, 114720.099, 106476.917, 6941.97131, 330485.263,
      -1256294.01, -70434.4887, 1727.7651, 454.512157, 0, 4848.44252}},
    {"sample_10/TYPE-3.c3d",
     2,
     297,
     {40.3977296, -21.5834281, 564.932419, 84798.4811, 59399.9966, -2818.02795, 252748.249,
      -1000334.33, -55315.4384, 1770.71504, 447.395548, 0, 976.426887}},
    {"sample_10/TYPE-3.c3d",
     3,
     223,
     {-3.78620273, 22.6244615, 468.344461, -5243.16982, 56405.3955, -2295.39699, 129751.999,
      -516243.577, 26459.0666, 1102.27326, 277.043949, 0, 471.782962}},
    {"sample_10/TYPE-3.c3d",
     3,
     231,
     {13.391939, 42.3131926, 787.653114, -14676.159, 84004.3657, -6226.35209, 212509.733,
      -879777.503, 41685.892, 1116.96061, 269.801172, 0, -1963.11664}},
    {"sample_10/TYPE-3.c3d",
     3,
     253,
     {47.7482224, 30.0077357, 600.887675, -24266.3646, 14222.8784, 1424.9712, 148968.233,
      -722381.685, 24444.5663, 1202.19088, 247.91361, 0, 206.974177}},
    {"sample_27/kyowadengyo.c3d",
     0,
     24,
     {-36.0448843, -101.371923, 786.82658, -12113.8891, 193286.878, -40346.5776, -646443.394,
      -41589.6374, -99666.1517, 52.8574383, -821.583066, 0, -64694.025}},
    {"sample_27/kyowadengyo.c3d",
     0,
     26,
     {-40.2268875, -73.6895902, 709.207577, -2473.3292, 171014.524, -34377.8689, -573652.718,
      -40440.3757, -88746.7097, 57.0219171, -808.864339, 0, -52006.6932}},
    {"sample_27/kyowadengyo.c3d",
     0,
     44,
     {-25.4903049, 87.7257027, 618.942005, 40526.3611, 142954.309, 14509.43, -453014.042,
      -41899.8575, 20383.9162, 67.6959346, -731.916784, 0, 33102.0248}},
    {"sample_27/kyowadengyo.c3d",
     1,
     82,
     {-8.14932826, -31.7635648, 281.062776, 108084.66, 72372.6393, -11509.9207, 107052.344,
      -11681.3403, -21038.9901, 41.5613211, 380.884105, 0, -22822.804}},
    {"sample_27/kyowadengyo.c3d",
     1,
     84,
     {-30.023841, -38.9014445, 301.26652, 117092.822, 77579.8334, -21311.9728, 115828.525,
      -11824.3479, -32982.4061, 39.2487949, 384.471944, 0, -42998.8958}},
    {"sample_27/kyowadengyo.c3d",
     1,
     88,
     {-33.2406811, -26.410155, 160.730525, 62353.9512, 40355.2311, -19097.387, 61495.6212,
      -6783.60435, -27020.4335, 42.2048291, 382.60076, 0, -38623.7073}},
    {"sample_27/kyowadengyo.c3d",
     2,
     89,
     {-18.1781881, -44.8059965, 548.491138, -172185.54, 132203.502, -18641.7668, 266248.158,
      -31753.0484, -17504.6589, 57.8916343, 485.419252, 0, -23734.809}},
    {"sample_27/kyowadengyo.c3d",
     2,
     105,
     {-24.0211771, 56.2204519, 586.831354, -164585.099, 140749.768, 6531.89826, 307880.811,
      -34518.9498, 42663.0179, 58.8226065, 524.64956, 0, 26753.2844}},
    {"sample_27/kyowadengyo.c3d",
     2,
     106,
     {-25.1032121, 68.4867323, 582.041783, -162515.499, 139975.34, 9454.26137, 306507.829,
      -33821.3401, 50133.0572, 58.1080966, 526.607949, 0, 32933.8725}},
    {"sample_28/type1.C3D",
     0,
     91,
     {-115.012979, 731.664304, -29.5549293, -23993.0223, -6486.83778, -76953.8035, -172607.48,
      -21355.6972, 133284.488, 182.038419, 0.801375882, 235.879815, 393.414032}},
    {"sample_28/type1.C3D",
     0,
     94,
     {-80.4202009, 671.153086, -24.6189345, -22483.3029, -4273.58118, -65546.3015, -158805.25,
      -13534.7252, 127288.727, 189.559343, 0.779027877, 236.590231, 825.167114}},
    {"sample_28/type1.C3D",
     0,
     120,
     {82.2543258, 617.318062, -4.07644054, -21152.8498, 826.541929, 471.861215, -146528.332,
      18702.7418, 177740.556, 288.003112, 0.514845357, 237.350794, -1994.43335}},
    {"sample_03/gait-pig.c3d",
     0,
     571,
     {-66.1671985, -16.8505774, 661.686849, 8102.32171, -2362.62804, 1019.38513, 402159.841,
      -463202.199, 28688.4695, 700.032349, 607.779709, 0, 269.338062}},
    {"sample_03/gait-pig.c3d",
     0,
     797,
     {66.0549507, -17.5468539, 712.757026, 20353.5849, -81859.1525, -8207.50655, 444848.737,
      -583622.981, -59900.2736, 818.824592, 624.123959, 0, -4306.0008}},
    {"sample_03/gait-pig.c3d",
     0,
     800,
     {70.0290125, -16.5484325, 714.175642, 20378.3092, -82240.7975, -8300.70748, 445758.643,
      -585153.159, -61664.8573, 819.340683, 624.158284, 0, -4396.86508}},
    {"sample_03/gait-pig.c3d",
     1,
     935,
     {-96.7902642, 18.8355698, 676.737596, -52291.0238, -68322.0642, -7229.3403, 372805.495,
      -921168.6, 77307.1998, 1361.19023, 550.886337, 0, -1652.02788}},
    {"sample_03/gait-pig.c3d",
     1,
     943,
     {-86.380108, 24.4249106, 672.431679, -52697.1152, -67965.468, -5692.33248, 369894.44,
      -915728.349, 79386.9976, 1361.81619, 550.084791, 0, -1391.62489}},
    {"sample_03/gait-pig.c3d",
     1,
     1166,
     {68.6154634, 7.05866329, 633.678429, -59046.9488, -125681.281, 9677.74573, 338631.467,
      -929836.919, -24425.7111, 1467.36401, 534.390082, 0, 1884.08356}},
    {"sample_25/analogfpscale03.c3d",
     1,
     1290,
     {-18.2756842, -8.35335269, 508.251708, -1155.16059, 1384.94102, -14.3453916, 127198.592,
      -115614.471, 2678.05146, 227.474831, 250.266925, 0, 4.42965477}},
    {"sample_25/analogfpscale03.c3d",
     1,
     1383,
     {-18.0931444, 0.306335556, 605.63098, -421.867655, 1320.45797, -9.08847838, 152954.948,
      -138250.37, 4643.61997, 228.274931, 252.554695, 0, 4.18266509}},
    {"sample_25/analogfpscale03.c3d",
     1,
     1754,
     {-26.7741275, 41.7877648, 569.455138, 3603.31145, 1959.8669, 45.067351, 149561.537,
      -128864.056, 16507.7224, 226.293605, 262.639719, 0, 19.4690867}},
    {"sample_02/pc_int.c3d",
     0,
     194,
     {55.3695237, -71.1522985, 824.402613, 183.694677, 83229.5601, 7985.56709, 1231854.24,
      -158687.762, -95616.7061, 192.449159, 1494.29064, -0.574427517, 814.657326}},
    {"sample_02/pc_int.c3d",
     0,
     195,
     {52.8114634, -66.7210059, 822.910327, 2580.97244, 83675.4808, 7248.44884, 1232116.37,
      -157750.038, -91233.3836, 191.660479, 1497.31537, -0.575000334, 629.813941}},
    {"sample_02/pc_int.c3d",
     0,
     252,
     {45.0879607, 89.8234109, 729.217605, 86339.9116, 67851.9265, -12062.187, 1179152.51,
      -146048.498, -53283.6627, 200.249165, 1616.95439, -0.500023192, 1634.45536}},
    {"sample_02/pc_int.c3d",
     1,
     97,
     {-51.7096526, -114.787316, 843.018602, -49009.4952, -25478.1337, -3839.61931, 692675.995,
      -264711.865, 9079.78852, 313.996542, 821.65853, 0.00606300404, 2634.94057}},
    {"sample_02/pc_int.c3d",
     1,
     101,
     {-46.8557601, -109.878694, 821.663421, -34523.4935, -28737.2363, -3377.9149, 688413.556,
      -261981.223, 6656.87556, 318.832591, 837.821246, 0.0432692194, 2433.04127}},
    {"sample_02/pc_int.c3d",
     1,
     157,
     {-44.026306, 59.6483281, 724.423394, 39655.5588, -28408.6078, 6798.45582, 680149.068,
      -233995.253, 62651.7914, 322.983954, 938.905596, 0.294519382, 2049.80049}},
};

static void check_pin(test_ctx *t, const pin *p, const c3d_force_sample *s)
{
    double got[13];
    for (int i = 0; i < 3; i++) {
        got[i] = s->force[i];
        got[3 + i] = s->moment[i];
        got[6 + i] = s->moment_lab[i];
        got[9 + i] = s->cop[i];
    }
    got[12] = s->free_moment;
    static const char *const names[13] = {"fx",  "fy",  "fz",   "mx",   "my",   "mz", "mlx",
                                          "mly", "mlz", "copx", "copy", "copz", "tz"};
    for (int i = 0; i < 13; i++) {
        /* the reference read the physical values printed with %.9g */
        double tol = (i == 12 ? 1e-4 : 2e-6) * (fabs(p->v[i]) > 1 ? fabs(p->v[i]) : 1) +
                     (i == 12 ? 0.05 : (i >= 3 && i < 9 ? 0.01 : 1e-4));
        CHECK_MSG(fabs(got[i] - p->v[i]) <= tol, "%s plate %d sample %d %s: got %.9g, pinned %.9g",
                  p->file, p->plate + 1, p->sample, names[i], got[i], p->v[i]);
    }
}

static void test_sample_pins(test_ctx *t)
{
    NEED_SAMPLES();
    for (size_t i = 0; i < sizeof pins / sizeof pins[0]; i++) {
        c3d_file *f = open_sample(t, pins[i].file);
        if (!f) continue;
        c3d_force_sample s;
        c3d_error err;
        memset(&err, 0, sizeof err);
        c3d_status st =
            c3d_plate_forces(f, (size_t)pins[i].plate, NULL, (uint64_t)pins[i].sample, 1, &s, &err);
        CHECK_MSG(st == C3D_OK, "%s: %s", pins[i].file, err.message ? err.message : "");
        if (st == C3D_OK) check_pin(t, &pins[i], &s);
        c3d_close(f);
    }
}

/* The CoP lies inside the plate's corners while the plate carries more
 * than min_fz (in the plate's own x, y, with a margin). */
static void check_inside(test_ctx *t, const char *rel, double min_fz, double margin)
{
    c3d_file *f = open_sample(t, rel);
    if (!f) return;
    size_t np = c3d_plate_count(f);
    for (size_t k = 0; k < np; k++) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, k, &m, NULL) == C3D_OK);
        uint64_t n;
        c3d_force_sample *out = all_forces(t, f, k, &n);
        if (!out) continue;
        double hx = 0, hy = 0;
        for (int i = 0; i < 3; i++) {
            hx += (m.corners[0][i] - m.corners[1][i]) * m.axes[0][i] / 2;
            hy += (m.corners[0][i] - m.corners[3][i]) * m.axes[1][i] / 2;
        }
        uint64_t stance = 0, outside = 0;
        double worst = -1e9;
        for (uint64_t s = 0; s < n; s++) {
            double fz = v_dot(out[s].force, m.axes[2]);
            if (fabs(fz) <= min_fz) continue;
            stance++;
            double d[3] = {out[s].cop[0] - m.centre[0], out[s].cop[1] - m.centre[1],
                           out[s].cop[2] - m.centre[2]};
            double x = fabs(v_dot(d, m.axes[0])) - fabs(hx),
                   y = fabs(v_dot(d, m.axes[1])) - fabs(hy);
            double w = x > y ? x : y;
            if (w > worst) worst = w;
            if (w > margin) outside++;
            CHECK(fabs(v_dot(d, m.axes[2])) < 1e-6); /* on the surface */
        }
        CHECK_MSG(outside == 0,
                  "%s plate %zu: %llu of %llu stance samples have the CoP outside "
                  "the corners (worst by %.1f mm)",
                  rel, k + 1, (unsigned long long)outside, (unsigned long long)stance, worst);
        free(out);
    }
    c3d_close(f);
}

static void test_sample_cop_inside(test_ctx *t)
{
    NEED_SAMPLES();
    static const char *const files[] = {
        "sample_10/TYPE-2.C3D",          "sample_10/TYPE-4.C3D", "sample_10/TYPE-3.c3d",
        "sample_27/kyowadengyo.c3d",     "sample_28/type1.C3D",  "sample_03/gait-pig.c3d",
        "sample_25/analogfpscale03.c3d", "sample_02/pc_int.c3d"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) check_inside(t, files[i], 50, 0);
    /* TYPE-2a / TYPE-4a: plate 1's first ~7 ms of contact (heel strike,
     * Fz 60-160 N with a large shear) put the CoP up to 135 mm outside; past
     * 160 N it is inside. */
    check_inside(t, "sample_10/TYPE-2a.c3d", 160, 0);
    check_inside(t, "sample_10/TYPE-4a.c3d", 160, 0);
}

/* TYPE-2 / TYPE-4 pairs: the same raw data described with the diagonal of
 * the sensitivity matrix (TYPE-2) and with the full CAL_MATRIX (TYPE-4).
 * Their difference is the cross-talk the full matrix corrects (CAL v minus
 * its diagonal part) plus whatever the two files' channel gains disagree. */
static void compare_pair(test_ctx *t, const char *two, const char *four, double gain_tol_f,
                         double gain_tol_m, double *worst_f, double *worst_m)
{
    c3d_file *a = open_sample(t, two), *b = open_sample(t, four);
    *worst_f = *worst_m = 0;
    if (a && b) {
        size_t np = c3d_plate_count(b);
        c3d_info info;
        c3d_file_info(b, &info);
        const double *phys = c3d_analog_physical(b);
        for (size_t k = 0; k < np && phys; k++) {
            c3d_plate m;
            REQUIRE(c3d_plate_at(b, k, &m, NULL) == C3D_OK);
            CHECK_EQ_INT(m.type, 4);
            uint64_t n, n2;
            c3d_force_sample *fa = all_forces(t, a, k, &n2), *fb = all_forces(t, b, k, &n);
            if (fa && fb && n == n2) {
                /* baseline of the TYPE-4 channels, frames ZERO[0]..ZERO[1] */
                double base[6] = {0};
                uint64_t s0 = (m.zero[0] - 1u) * (uint64_t)info.samples_per_frame;
                uint64_t s1 = (uint64_t)m.zero[1] * info.samples_per_frame;
                for (int j = 0; j < 6; j++) {
                    for (uint64_t s = s0; s < s1; s++)
                        base[j] += phys[s * info.analog_channels + m.channels[j]];
                    base[j] /= (double)(s1 - s0);
                }
                for (uint64_t s = 0; s < n; s++) {
                    if (fabs(fa[s].force[0] * m.axes[2][0] + fa[s].force[1] * m.axes[2][1] +
                             fa[s].force[2] * m.axes[2][2]) <= 50)
                        continue;
                    double v[6], xt[6];
                    for (int j = 0; j < 6; j++)
                        v[j] = phys[s * info.analog_channels + m.channels[j]] - base[j];
                    for (int r = 0; r < 6; r++) {
                        xt[r] = 0;
                        for (int c = 0; c < 6; c++)
                            if (c != r) xt[r] += m.cal_matrix[r * 6 + c] * v[c];
                    }
                    double dF[3], dM[3];
                    for (int i = 0; i < 3; i++) {
                        dF[i] = fb[s].force[i] - fa[s].force[i];
                        dM[i] = fb[s].moment[i] - fa[s].moment[i];
                    }
                    double ef = (v_norm(dF) - v_norm(xt)) / v_norm(fa[s].force);
                    double em = (v_norm(dM) - v_norm(xt + 3)) / v_norm(fa[s].moment);
                    if (ef > *worst_f) *worst_f = ef;
                    if (em > *worst_m) *worst_m = em;
                }
                CHECK_MSG(*worst_f <= gain_tol_f,
                          "%s vs %s plate %zu: force differs by %.4f of |F| "
                          "beyond the cross-talk",
                          two, four, k + 1, *worst_f);
                CHECK_MSG(*worst_m <= gain_tol_m,
                          "%s vs %s plate %zu: moment differs by %.4f of |M| "
                          "beyond the cross-talk",
                          two, four, k + 1, *worst_m);
            }
            free(fa);
            free(fb);
        }
    }
    c3d_close(a);
    c3d_close(b);
}

static void test_sample_type2_type4(test_ctx *t)
{
    NEED_SAMPLES();
    double wf, wm;
    /* 2003 pair (after the c3d.org CAL_MATRIX correction): within the
     * cross-talk to 0.05 % / 0.08 % (measured); CAL_MATRIX applied as stored,
     * its moment rows giving N mm. */
    compare_pair(t, "sample_10/TYPE-2a.c3d", "sample_10/TYPE-4a.c3d", 0.002, 0.002, &wf, &wm);
    /* 2002 pair: the TYPE-2 file's channel gains differ from the TYPE-4
     * file's SCALE x CAL diagonal (forces -5..+1 %, moments -19..-25 %), so
     * beyond the cross-talk they differ by up to 2.0 % / 22.5 % (measured). */
    compare_pair(t, "sample_10/TYPE-2.C3D", "sample_10/TYPE-4.C3D", 0.025, 0.25, &wf, &wm);

    /* The gains themselves: TYPE-2 SCALE / (TYPE-4 SCALE x CAL[i][i]). */
    static const struct {
        const char *two, *four;
        double lo, hi;
    } pairs[] = {
        {"sample_10/TYPE-2a.c3d", "sample_10/TYPE-4a.c3d", 0.997, 1.003},
        {"sample_10/TYPE-2.C3D", "sample_10/TYPE-4.C3D", 0.74, 1.02},
    };
    for (size_t i = 0; i < 2; i++) {
        c3d_file *a = open_sample(t, pairs[i].two), *b = open_sample(t, pairs[i].four);
        if (a && b) {
            c3d_plate m;
            REQUIRE(c3d_plate_at(b, 0, &m, NULL) == C3D_OK);
            for (int j = 0; j < 6; j++) {
                c3d_channel_scaling sa, sb;
                REQUIRE(c3d_analog_scaling(a, m.channels[j], &sa) == C3D_OK);
                REQUIRE(c3d_analog_scaling(b, m.channels[j], &sb) == C3D_OK);
                double ratio =
                    (sa.scale * sa.gen_scale) / (sb.scale * sb.gen_scale * m.cal_matrix[j * 6 + j]);
                CHECK_MSG(ratio >= pairs[i].lo && ratio <= pairs[i].hi,
                          "%s/%s channel %d: gain ratio %.4f", pairs[i].two, pairs[i].four, j + 1,
                          ratio);
            }
        }
        c3d_close(a);
        c3d_close(b);
    }
}

/* Plate models of the samples: sign repair, channel mapping. */
static void test_sample_models(test_ctx *t)
{
    NEED_SAMPLES();
    c3d_file *f = open_sample(t, "sample_02/pc_int.c3d");
    if (f) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
        CHECK_EQ_INT(m.type, 2);
        CHECK_EQ_INT(m.origin_repaired, 1);
        CHECK_NEAR(m.origin[0], -4.4, 1e-5);
        CHECK_NEAR(m.origin[1], 1.9, 1e-5);
        CHECK_NEAR(m.origin[2], -21.6, 1e-5);
        REQUIRE(c3d_plate_at(f, 1, &m, NULL) == C3D_OK);
        CHECK_EQ_UINT(m.channels[0], 8);
        CHECK_EQ_UINT(m.channels[5], 13);
        c3d_close(f);
    }
    f = open_sample(t, "sample_03/gait-pig.c3d");
    if (f) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
        static const uint32_t want[6] = {16, 18, 20, 17, 19, 21};
        for (int j = 0; j < 6; j++) CHECK_EQ_UINT(m.channels[j], want[j]);
        CHECK_EQ_INT(m.origin_repaired, 1);
        CHECK_EQ_UINT(m.zero[0], 1); /* ZERO 0,10 */
        CHECK_EQ_UINT(m.zero[1], 10);
        c3d_close(f);
    }
    f = open_sample(t, "sample_10/TYPE-4.C3D");
    if (f) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
        CHECK_EQ_UINT(m.cal_size, 6);
        /* column-major in the file: CAL(4,1) is stored 4th, CAL(1,4) 19th */
        CHECK_NEAR(m.cal_matrix[3 * 6 + 0], -4.28399992, 1e-6);
        CHECK_NEAR(m.cal_matrix[0 * 6 + 3], 0.0, 1e-9);
        CHECK_NEAR(m.cal_matrix[3 * 6 + 3], 741.870972, 1e-4);
        c3d_close(f);
    }
    f = open_sample(t, "sample_28/type1.C3D");
    if (f) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, 0, &m, NULL) == C3D_OK);
        CHECK_EQ_INT(m.type, 1);
        /* a Y-up lab: the plate's z axis (into the plate) is lab -Y */
        CHECK(m.axes[2][1] < -0.999);
        c3d_close(f);
    }
}

/* sample_27: three Kyowa Dengyo type-3 plates with a positive ORIGIN z.
 * Only z is negated (a, b are half-distances): the CoP then moves
 * heel-to-toe along the walk (+Y, plate 1 before plate 3). */
static void test_sample_kyowa(test_ctx *t)
{
    NEED_SAMPLES();
    c3d_file *f = open_sample(t, "sample_27/kyowadengyo.c3d");
    if (!f) return;
    for (size_t k = 0; k < 3; k++) {
        c3d_plate m;
        REQUIRE(c3d_plate_at(f, k, &m, NULL) == C3D_OK);
        CHECK_EQ_INT(m.type, 3);
        CHECK_EQ_INT(m.origin_repaired, 1);
        CHECK_NEAR(m.origin[0], 270, 1e-9);
        CHECK_NEAR(m.origin[1], 360, 1e-9);
        CHECK_NEAR(m.origin[2], -32.5, 1e-9);
        CHECK_EQ_UINT(m.zero[1], 0); /* ZERO 0,0 */
    }
    static const size_t walked[2] = {0, 2};
    for (int i = 0; i < 2; i++) {
        uint64_t n;
        c3d_force_sample *out = all_forces(t, f, walked[i], &n);
        if (!out) continue;
        uint64_t s0 = n, s1 = 0;
        for (uint64_t s = 0; s < n; s++)
            if (fabs(out[s].force[2]) > 100) {
                if (s0 == n) s0 = s;
                s1 = s;
            }
        REQUIRE(s0 < s1);
        uint64_t len = s1 - s0;
        double early = out[s0 + len / 10].cop[1], late = out[s0 + 9 * len / 10].cop[1];
        CHECK_MSG(late - early > 50, "plate %zu: CoP y from %.1f to %.1f", walked[i] + 1, early,
                  late);
        free(out);
    }
    c3d_close(f);
}

/* The six encodings of sample_02 give the same forces (within the int /
 * float rounding of the stored samples). */
static void test_sample_encodings(test_ctx *t)
{
    NEED_SAMPLES();
    static const char *const names[] = {"sample_02/pc_int.c3d",  "sample_02/pc_real.c3d",
                                        "sample_02/dec_int.c3d", "sample_02/dec_real.c3d",
                                        "sample_02/sgi_int.c3d", "sample_02/sgi_real.c3d"};
    c3d_force_sample *ref[2] = {NULL, NULL};
    uint64_t nref = 0;
    c3d_file *f0 = open_sample(t, names[0]);
    if (!f0) return;
    for (size_t k = 0; k < 2; k++) ref[k] = all_forces(t, f0, k, &nref);
    c3d_close(f0);
    for (size_t i = 1; i < 6; i++) {
        c3d_file *f = open_sample(t, names[i]);
        if (!f) continue;
        for (size_t k = 0; k < 2; k++) {
            uint64_t n;
            c3d_force_sample *out = all_forces(t, f, k, &n);
            if (out && ref[k] && n == nref) {
                double worst = 0;
                for (uint64_t s = 0; s < n; s++)
                    for (int c = 0; c < 3; c++) {
                        double d = fabs(out[s].force[c] - ref[k][s].force[c]);
                        if (d > worst) worst = d;
                    }
                /* one count of a 1.5 N/count channel at most */
                CHECK_MSG(worst <= 1.6, "%s plate %zu: forces differ by %.3f N", names[i], k + 1,
                          worst);
            }
            free(out);
        }
        c3d_close(f);
    }
    free(ref[0]);
    free(ref[1]);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_every_type);
    TEST_RUN(&t, test_mixed_types);
    TEST_RUN(&t, test_matrix_store);
    TEST_RUN(&t, test_origin_repair);
    TEST_RUN(&t, test_baseline);
    TEST_RUN(&t, test_threshold);
    TEST_RUN(&t, test_point_rate);
    TEST_RUN(&t, test_channel_layout);
    TEST_RUN(&t, test_sensor_offsets);
    TEST_RUN(&t, test_zero_options);
    TEST_RUN(&t, test_errors);
    TEST_RUN(&t, test_params_only);
    TEST_RUN(&t, test_sample_pins);
    TEST_RUN(&t, test_sample_cop_inside);
    TEST_RUN(&t, test_sample_type2_type4);
    TEST_RUN(&t, test_sample_models);
    TEST_RUN(&t, test_sample_kyowa);
    TEST_RUN(&t, test_sample_encodings);
    return test_finish(&t);
}
