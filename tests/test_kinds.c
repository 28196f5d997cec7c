/*
 * Point kinds, their units, subjects and unit conversion (src/kinds.c):
 * files made from nothing with kind lists and subjects; conversion that
 * never touches angles or scalars; point edits that keep the lists in
 * step; and the Vicon samples (sample_09 PlugInC3D / PolygonC3D,
 * sample_04 sub_labels), whose expected kinds are derived here from the
 * parameters with the generic parameter API and pinned by count.
 */
#include "testutil.h"

#include <sys/stat.h>

/* ---- helpers ---------------------------------------------------------------- */

static c3d_file *new_file(test_ctx *t, const char *units)
{
    c3d_new_options o = C3D_NEW_OPTIONS_INIT;
    o.point_rate = 100.0;
    o.point_units = units;
    c3d_file *f = NULL;
    c3d_status st = c3d_new(&f, &o, NULL);
    CHECK_MSG(st == C3D_OK && f, "c3d_new: %s", c3d_strerror(st));
    return st == C3D_OK ? f : NULL;
}

static int add_points(test_ctx *t, c3d_file *f, const char *const *labels, size_t n)
{
    int ok = 1;
    for (size_t i = 0; i < n; i++)
        ok &= CHECK_MSG(c3d_add_point(f, labels[i], "", NULL) == C3D_OK, "add %s", labels[i]);
    return ok;
}

static int set_strings(test_ctx *t, c3d_file *f, const char *name, const char *const *s, size_t n)
{
    return CHECK_MSG(c3d_set_param_strings(f, name, s, n) == C3D_OK, "set %s", name);
}

static int set_int(test_ctx *t, c3d_file *f, const char *name, double v)
{
    return CHECK_MSG(c3d_set_param_numbers(f, name, C3D_TYPE_INT16, &v, 1) == C3D_OK, "set %s",
                     name);
}

static c3d_kind kind_of(const c3d_file *f, const char *label)
{
    c3d_kind k = C3D_KIND_COUNT;
    long i = c3d_point_index(f, label);
    if (i < 0 || c3d_point_kind(f, (size_t)i, &k) != C3D_OK) return C3D_KIND_COUNT;
    return k;
}

static const char *unit_of(const c3d_file *f, const char *label)
{
    long i = c3d_point_index(f, label);
    return i < 0 ? NULL : c3d_point_unit(f, (size_t)i);
}

/* String list entries of one parameter (no continuations in these files). */
static size_t param_strings(const c3d_file *f, const char *name, const char **out, size_t cap)
{
    const c3d_param *p = c3d_find_param(f, name);
    size_t n = p && c3d_param_type(p) == C3D_TYPE_CHAR ? c3d_param_elements(p) : 0;
    for (size_t i = 0; i < n && i < cap; i++) out[i] = c3d_param_string(p, i);
    return n;
}

static int list_holds(const c3d_file *f, const char *name, const char *s)
{
    const char *items[64];
    size_t n = param_strings(f, name, items, 64);
    for (size_t i = 0; i < n && i < 64; i++)
        if (strcmp(items[i], s) == 0) return 1;
    return 0;
}

/* The bulk answer equals the per-point answer for every point. */
static void check_bulk_agrees(test_ctx *t, const c3d_file *f)
{
    c3d_info info;
    c3d_file_info(f, &info);
    c3d_kind *bulk = calloc(info.points + 1u, sizeof *bulk);
    REQUIRE(bulk != NULL);
    CHECK(c3d_point_kinds(f, bulk, info.points) == C3D_OK);
    for (size_t i = 0; i < info.points; i++) {
        c3d_kind k;
        CHECK(c3d_point_kind(f, i, &k) == C3D_OK);
        CHECK_MSG(k == bulk[i], "point %zu %s: single %s, bulk %s", i, c3d_point_label(f, i),
                  c3d_kind_name(k), c3d_kind_name(bulk[i]));
    }
    free(bulk);
}

static c3d_file *reopen(test_ctx *t, const c3d_file *f)
{
    void *bytes = NULL;
    size_t n = 0;
    if (!CHECK(c3d_save_memory(f, NULL, &bytes, &n, NULL) == C3D_OK)) return NULL;
    c3d_file *g = OPEN_MEM(bytes, n, NULL);
    c3d_free(bytes);
    return g;
}

/* ---- a file made from nothing ------------------------------------------------- */

static const char *const gait_labels[] = {
    "LASI",         "PELO",        "LHipAngles", "LKneeAngles", "LAnkleForce",
    "LAnkleMoment", "LAnklePower", "Speed",      "Reaction1",   "Both"};
enum { NGAIT = sizeof gait_labels / sizeof gait_labels[0] };

static c3d_file *make_gait(test_ctx *t)
{
    c3d_file *f = new_file(t, "mm");
    if (!f) return NULL;
    static const char *const angles[] = {"LHipAngles", "LKneeAngles", "Both"};
    static const char *const forces[] = {"LAnkleForce", "Both"};
    static const char *const moments[] = {"LAnkleMoment"};
    static const char *const powers[] = {"LAnklePower"};
    static const char *const scalars[] = {"Speed"};
    static const char *const reactions[] = {"Reaction1"};
    int ok = add_points(t, f, gait_labels, NGAIT);
    ok &= set_strings(t, f, "POINT:ANGLES", angles, 3);
    ok &= set_strings(t, f, "POINT:FORCES", forces, 2);
    ok &= set_strings(t, f, "POINT:MOMENTS", moments, 1);
    ok &= set_strings(t, f, "POINT:POWERS", powers, 1);
    ok &= set_strings(t, f, "POINT:SCALARS", scalars, 1);
    ok &= set_strings(t, f, "POINT:REACTIONS", reactions, 1);
    /* TYPE_GROUPS as Vicon writes it: char (20, 2, n), pairs in order */
    static const char *const pairs[] = {"ANGLES",  "ANGLE",  "FORCES",    "FORCE",
                                        "MOMENTS", "MOMENT", "POWERS",    "POWER",
                                        "SCALARS", "SCALAR", "REACTIONS", "REACTION"};
    char tg[20 * 12];
    memset(tg, ' ', sizeof tg);
    for (int i = 0; i < 12; i++) memcpy(tg + 20 * i, pairs[i], strlen(pairs[i]));
    int dims[3] = {20, 2, 6};
    ok &= CHECK(c3d_set_param(f, "POINT:TYPE_GROUPS", C3D_TYPE_CHAR, 3, dims, tg, NULL) == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:ANGLE_UNITS", "deg") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:FORCE_UNITS", "N") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:MOMENT_UNITS", "Nmm") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:POWER_UNITS", "W") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:SCALAR_UNITS", "mm") == C3D_OK);
    ok &= CHECK(c3d_set_param_string(f, "POINT:REACTION_UNITS", "N") == C3D_OK);
    if (!ok) {
        c3d_close(f);
        return NULL;
    }
    return f;
}

/* label, kind, unit: what the lists above say, by the documented rule */
static const struct {
    const char *label;
    c3d_kind kind;
    const char *unit;
} gait_expect[NGAIT] = {
    {"LASI", C3D_KIND_MARKER, "mm"}, /* in no list                    */
    {"PELO", C3D_KIND_MARKER, "mm"}, /* a computed position: no list  */
    {"LHipAngles", C3D_KIND_ANGLE, "deg"}, {"LKneeAngles", C3D_KIND_ANGLE, "deg"},
    {"LAnkleForce", C3D_KIND_FORCE, "N"},  {"LAnkleMoment", C3D_KIND_MOMENT, "Nmm"},
    {"LAnklePower", C3D_KIND_POWER, "W"},  {"Speed", C3D_KIND_SCALAR, "mm"},
    {"Reaction1", C3D_KIND_OTHER, "N"}, /* type REACTION: unknown kind, own units */
    {"Both", C3D_KIND_OTHER, ""},       /* ANGLES and FORCES: ambiguous  */
};

static void check_gait(test_ctx *t, const c3d_file *f)
{
    size_t per_kind[C3D_KIND_COUNT] = {0};
    for (size_t i = 0; i < NGAIT; i++) {
        c3d_kind k = kind_of(f, gait_expect[i].label);
        CHECK_MSG(k == gait_expect[i].kind, "%s: kind %s, expected %s", gait_expect[i].label,
                  c3d_kind_name(k), c3d_kind_name(gait_expect[i].kind));
        CHECK_EQ_STR(unit_of(f, gait_expect[i].label), gait_expect[i].unit);
        per_kind[gait_expect[i].kind]++;
    }
    check_bulk_agrees(t, f);
    for (int k = 0; k < C3D_KIND_COUNT; k++) {
        uint32_t idx[NGAIT];
        size_t n = 99;
        CHECK(c3d_points_of_kind(f, (c3d_kind)k, NULL, idx, NGAIT, &n) == C3D_OK);
        CHECK_EQ_UINT(n, per_kind[k]);
        for (size_t j = 0; j < n && j < NGAIT; j++) {
            c3d_kind got;
            CHECK(c3d_point_kind(f, idx[j], &got) == C3D_OK && got == (c3d_kind)k);
            CHECK(j == 0 || idx[j] > idx[j - 1]); /* file order */
        }
    }
    CHECK_EQ_STR(c3d_kind_units(f, C3D_KIND_MOMENT), "Nmm");
    CHECK_EQ_STR(c3d_kind_units(f, C3D_KIND_MARKER), "mm");
    CHECK(c3d_kind_units(f, C3D_KIND_COUNT) == NULL);
}

static void test_kinds_from_nothing(test_ctx *t)
{
    c3d_file *f = make_gait(t);
    REQUIRE(f != NULL);
    check_gait(t, f);
    /* bounds */
    c3d_kind k;
    CHECK(c3d_point_kind(f, NGAIT, &k) == C3D_ERR_RANGE);
    CHECK(c3d_point_kind(f, 0, NULL) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_point_unit(f, NGAIT) == NULL);
    CHECK(c3d_point_kind(f, 2, &k) == C3D_OK);
    CHECK_EQ_STR(c3d_kind_name(k), "angle");
    size_t n;
    CHECK(c3d_points_of_kind(f, C3D_KIND_COUNT, NULL, NULL, 0, &n) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANY, NULL, NULL, 0, &n) == C3D_OK);
    CHECK_EQ_UINT(n, NGAIT);
    /* names */
    CHECK_EQ_STR(c3d_kind_name(C3D_KIND_SCALAR), "scalar");
    CHECK_EQ_STR(c3d_kind_name((c3d_kind)42), "unknown");
    CHECK(c3d_kind_from_name("MOMENT", &k) == C3D_OK && k == C3D_KIND_MOMENT);
    CHECK(c3d_kind_from_name("moments", &k) == C3D_ERR_NOT_FOUND);
    /* what a save writes gives the same kinds */
    c3d_file *g = reopen(t, f);
    if (g) check_gait(t, g);
    c3d_close(g);
    c3d_close(f);
}

/* Without TYPE_GROUPS the five standard lists still count; TYPE_GROUPS
 * decides over a list's standard meaning. */
static void test_type_groups_decide(test_ctx *t)
{
    c3d_file *f = new_file(t, "mm");
    REQUIRE(f != NULL);
    static const char *const labels[] = {"A", "B", "C"};
    static const char *const angles[] = {"A"}, *const scalars[] = {"B"}, *const mine[] = {"C"};
    REQUIRE(add_points(t, f, labels, 3));
    REQUIRE(set_strings(t, f, "POINT:ANGLES", angles, 1));
    REQUIRE(set_strings(t, f, "POINT:SCALARS", scalars, 1));
    REQUIRE(set_strings(t, f, "POINT:MINE", mine, 1));
    CHECK(kind_of(f, "A") == C3D_KIND_ANGLE);
    CHECK(kind_of(f, "B") == C3D_KIND_SCALAR);
    CHECK(kind_of(f, "C") == C3D_KIND_MARKER); /* MINE is no kind list yet */
    CHECK_EQ_STR(unit_of(f, "A"), "");         /* no ANGLE_UNITS */
    /* 2-D TYPE_GROUPS (len, 4): ANGLES now holds powers, MINE forces */
    static const char *const tg[] = {"ANGLES", "POWER", "MINE", "FORCE"};
    REQUIRE(set_strings(t, f, "POINT:TYPE_GROUPS", tg, 4));
    CHECK(kind_of(f, "A") == C3D_KIND_POWER);
    CHECK(kind_of(f, "B") == C3D_KIND_SCALAR);
    CHECK(kind_of(f, "C") == C3D_KIND_FORCE);
    check_bulk_agrees(t, f);
    c3d_close(f);
}

/* ---- subjects ------------------------------------------------------------------- */

static void test_subjects(test_ctx *t)
{
    c3d_file *f = new_file(t, "mm");
    REQUIRE(f != NULL);
    static const char *const labels[] = {"Bob:LASI", "Ann:LASI", "Bob:LHipAngles", "Ann:LHipAngles",
                                         "Bob:",     "Bo",       "bob:RASI",       "LASI"};
    static const char *const names[] = {"Bob", "Ann"}, *const prefixes[] = {"Bob:", "Ann:"};
    static const char *const angles[] = {"LHipAngles"}; /* written without prefix */
    REQUIRE(add_points(t, f, labels, 8));
    REQUIRE(set_int(t, f, "SUBJECTS:USED", 2));
    REQUIRE(set_strings(t, f, "SUBJECTS:NAMES", names, 2));
    REQUIRE(set_strings(t, f, "SUBJECTS:LABEL_PREFIXES", prefixes, 2));
    REQUIRE(set_int(t, f, "SUBJECTS:USES_PREFIXES", 1));
    REQUIRE(set_strings(t, f, "POINT:ANGLES", angles, 1));

    CHECK_EQ_UINT(c3d_subject_count(f), 2);
    CHECK_EQ_STR(c3d_subject_name(f, 1), "Ann");
    CHECK_EQ_STR(c3d_subject_prefix(f, 0), "Bob:");
    CHECK(c3d_subject_name(f, 2) == NULL && c3d_subject_prefix(f, 2) == NULL);
    CHECK_EQ_INT(c3d_subject_index(f, "ann"), 1);
    CHECK_EQ_INT(c3d_subject_index(f, "Eve"), -1);
    /* subject, bare label, per point */
    static const long want_subject[8] = {0, 1, 0, 1, -1, -1, 0, -1};
    static const char *const want_bare[8] = {"LASI", "LASI", "LHipAngles", "LHipAngles",
                                             "Bob:", "Bo",   "RASI",       "LASI"};
    for (size_t i = 0; i < 8; i++) {
        CHECK_MSG(c3d_point_subject(f, i) == want_subject[i], "%s: subject %ld", labels[i],
                  c3d_point_subject(f, i));
        CHECK_EQ_STR(c3d_point_label_unprefixed(f, i), want_bare[i]);
    }
    CHECK_EQ_INT(c3d_point_subject(f, 8), -1);
    CHECK(c3d_point_label_unprefixed(f, 8) == NULL);
    /* the bare list entry names both subjects' points */
    CHECK(kind_of(f, "Bob:LHipAngles") == C3D_KIND_ANGLE);
    CHECK(kind_of(f, "Ann:LHipAngles") == C3D_KIND_ANGLE);
    CHECK(kind_of(f, "Bob:LASI") == C3D_KIND_MARKER);
    check_bulk_agrees(t, f);

    uint32_t idx[8];
    size_t n = 0;
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANGLE, "ANN", idx, 8, &n) == C3D_OK);
    CHECK(n == 1 && idx[0] == 3);
    CHECK(c3d_points_of_kind(f, C3D_KIND_MARKER, "Bob", idx, 8, &n) == C3D_OK);
    CHECK(n == 2 && idx[0] == 0 && idx[1] == 6);
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANY, "", idx, 8, &n) == C3D_OK); /* no subject */
    CHECK(n == 3 && idx[0] == 4 && idx[1] == 5 && idx[2] == 7);
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANY, NULL, idx, 2, &n) == C3D_OK); /* cap < count */
    CHECK(n == 8 && idx[0] == 0 && idx[1] == 1);
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANY, "Eve", idx, 8, &n) == C3D_ERR_NOT_FOUND);

    /* the longest prefix wins */
    static const char *const names3[] = {"Bob", "Ann", "BobL"};
    static const char *const prefixes3[] = {"Bob:", "Ann:", "Bob:L"};
    REQUIRE(set_int(t, f, "SUBJECTS:USED", 3));
    REQUIRE(set_strings(t, f, "SUBJECTS:NAMES", names3, 3));
    REQUIRE(set_strings(t, f, "SUBJECTS:LABEL_PREFIXES", prefixes3, 3));
    CHECK_EQ_INT(c3d_point_subject(f, 0), 2);
    CHECK_EQ_STR(c3d_point_label_unprefixed(f, 0), "ASI");
    CHECK_EQ_INT(c3d_point_subject(f, 6), 0);
    /* USED caps the names */
    REQUIRE(set_int(t, f, "SUBJECTS:USED", 1));
    CHECK_EQ_UINT(c3d_subject_count(f), 1);
    CHECK_EQ_INT(c3d_point_subject(f, 1), -1);
    /* prefixes not in use, one subject: every point is that subject's */
    REQUIRE(set_int(t, f, "SUBJECTS:USES_PREFIXES", 0));
    for (size_t i = 0; i < 8; i++) {
        CHECK_EQ_INT(c3d_point_subject(f, i), 0);
        CHECK_EQ_STR(c3d_point_label_unprefixed(f, i), labels[i]);
    }
    CHECK(kind_of(f, "Bob:LHipAngles") == C3D_KIND_MARKER); /* the bare entry names nothing now */
    c3d_close(f);

    /* no SUBJECTS group */
    f = new_file(t, "mm");
    REQUIRE(f != NULL);
    REQUIRE(add_points(t, f, labels, 1));
    CHECK_EQ_UINT(c3d_subject_count(f), 0);
    CHECK_EQ_INT(c3d_point_subject(f, 0), -1);
    CHECK_EQ_STR(c3d_point_label_unprefixed(f, 0), "Bob:LASI");
    c3d_close(f);
}

/* ---- unit conversion ------------------------------------------------------------- */

static void check_factor(test_ctx *t, c3d_kind kind, const char *from, const char *to, double want)
{
    double got = -1;
    c3d_status st = c3d_unit_factor(kind, from, to, &got);
    CHECK_MSG(st == C3D_OK && fabs(got - want) <= 1e-12 * fabs(want),
              "%s -> %s: %s, factor %.17g, expected %.17g", from, to, c3d_strerror(st), got, want);
}

static void test_unit_factors(test_ctx *t)
{
    double f;
    check_factor(t, C3D_KIND_MARKER, "mm", "m", 1e-3);
    check_factor(t, C3D_KIND_MARKER, "m", "mm", 1e3);
    check_factor(t, C3D_KIND_MARKER, "cm", "in", 1.0 / 2.54);
    check_factor(t, C3D_KIND_MARKER, "ft", "in", 12.0);
    check_factor(t, C3D_KIND_MARKER, " MM ", "m", 1e-3);
    check_factor(t, C3D_KIND_MARKER, "mm", "mm", 1.0);
    CHECK(c3d_unit_factor(C3D_KIND_MARKER, "dm", "cm", &f) == C3D_OK && fabs(f - 10.0) < 1e-12);
    check_factor(t, C3D_KIND_FORCE, "N", "kN", 1e-3);
    check_factor(t, C3D_KIND_FORCE, "lbf", "N", 4.4482216152605);
    check_factor(t, C3D_KIND_MOMENT, "Nmm", "Nm", 1e-3);
    check_factor(t, C3D_KIND_MOMENT, "N.mm", "N\xc2\xb7m", 1e-3);
    check_factor(t, C3D_KIND_MOMENT, "N m", "N*mm", 1e3);
    check_factor(t, C3D_KIND_MOMENT, "kNm", "Nmm", 1e6);
    check_factor(t, C3D_KIND_MOMENT, "N-m", "Nm", 1.0);
    check_factor(t, C3D_KIND_MOMENT, "Nmm/kg", "Nm/kg", 1e-3);
    check_factor(t, C3D_KIND_POWER, "W", "kW", 1e-3);
    check_factor(t, C3D_KIND_POWER, "W/kg", "W/kg", 1.0);
    /* refused */
    CHECK(c3d_unit_factor(C3D_KIND_MOMENT, "Nmm/kg", "Nm", &f) == C3D_ERR_UNSUPPORTED);
    CHECK(c3d_unit_factor(C3D_KIND_MARKER, "furlong", "m", &f) == C3D_ERR_UNSUPPORTED);
    CHECK(c3d_unit_factor(C3D_KIND_MARKER, "", "m", &f) == C3D_ERR_UNSUPPORTED);
    CHECK(c3d_unit_factor(C3D_KIND_MARKER, "mm", "N", &f) == C3D_ERR_UNSUPPORTED);
    CHECK(c3d_unit_factor(C3D_KIND_FORCE, "Nmm", "N", &f) == C3D_ERR_UNSUPPORTED);
    CHECK(c3d_unit_factor(C3D_KIND_ANGLE, "deg", "deg", &f) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_unit_factor(C3D_KIND_SCALAR, "mm", "m", &f) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_unit_factor(C3D_KIND_OTHER, "N", "kN", &f) == C3D_ERR_INVALID_ARG);
    CHECK(c3d_unit_factor(C3D_KIND_MARKER, NULL, "m", &f) == C3D_ERR_INVALID_ARG);
}

#define CF 4
/* distinct values per point, frame and axis; some not representable after
 * scaling, so the expected value is computed the way the doc says */
static float val(size_t p, size_t fr, int c)
{
    return (float)(1000.5 * (double)(p + 1) + 10.25 * (double)fr + c * 0.3);
}

static void test_convert_points(test_ctx *t)
{
    c3d_file *f = make_gait(t);
    REQUIRE(f != NULL);
    REQUIRE(c3d_set_frame_count(f, CF) == C3D_OK);
    float xyz[CF * NGAIT * 3], res[CF * NGAIT];
    for (size_t fr = 0; fr < CF; fr++)
        for (size_t p = 0; p < NGAIT; p++) {
            size_t k = fr * NGAIT + p;
            for (int c = 0; c < 3; c++) xyz[3 * k + c] = val(p, fr, c);
            res[k] = 2.0f;
        }
    xyz[3 * (1 * NGAIT + 0)] = NAN; /* LASI invalid in frame 1 */
    REQUIRE(c3d_set_point_data(f, 0, CF, NULL, 0, xyz, res, NULL) == C3D_OK);

    const float *stored = c3d_points(f);
    const float *stored_res = c3d_residuals(f);
    REQUIRE(stored != NULL && stored_res != NULL);
    c3d_unit_target to = {"m", "kN", "N.m", NULL};
    float out[CF * NGAIT * 3], out_res[CF * NGAIT];
    c3d_error err;
    memset(&err, 0, sizeof err);
    REQUIRE(c3d_copy_points_converted(f, 0, CF, NULL, 0, &to, out, out_res, &err) == C3D_OK);
    /* per point: markers /1000, forces /1000, moments /1000; the angles,
     * the power (target NULL), the scalar (in mm!), other: untouched */
    static const double factor[NGAIT] = {1e-3, 1e-3, 1, 1, 1e-3, 1e-3, 1, 1, 1, 1};
    for (size_t fr = 0; fr < CF; fr++)
        for (size_t p = 0; p < NGAIT; p++) {
            size_t k = fr * NGAIT + p;
            for (int c = 0; c < 3; c++) {
                float s = stored[3 * k + c], o = out[3 * k + c];
                if (isnan(s)) {
                    CHECK(isnan(o));
                } else if (factor[p] == 1) {
                    CHECK_MSG(memcmp(&s, &o, sizeof s) == 0, "%s frame %zu: %.9g became %.9g",
                              gait_labels[p], fr, (double)s, (double)o);
                } else {
                    CHECK_EQ_DBL(o, (float)((double)s * factor[p]));
                }
            }
            float r = stored_res[k];
            CHECK_EQ_DBL(out_res[k], r < 0 ? r : (float)(r * 1e-3));
        }
    double pf;
    CHECK(c3d_point_factor(f, 5, &to, &pf, NULL) == C3D_OK && fabs(pf - 1e-3) < 1e-15);
    CHECK(c3d_point_factor(f, 2, &to, &pf, NULL) == C3D_OK && pf == 1.0);
    CHECK(c3d_point_factor(f, NGAIT, &to, &pf, NULL) == C3D_ERR_RANGE);

    /* a selection, one frame */
    uint32_t sel[2] = {5, 2};
    float one[2 * 3];
    REQUIRE(c3d_copy_points_converted(f, 2, 1, sel, 2, &to, one, NULL, NULL) == C3D_OK);
    CHECK_EQ_DBL(one[0], (float)((double)stored[3 * (2 * NGAIT + 5)] * 1e-3));
    CHECK_EQ_DBL(one[3], stored[3 * (2 * NGAIT + 2)]);

    /* a target not understood: nothing written, err names the parameter */
    float sentinel[CF * NGAIT * 3];
    for (size_t i = 0; i < CF * NGAIT * 3; i++) sentinel[i] = out[i] = 7.0f;
    c3d_unit_target bad = {"parsec", NULL, NULL, NULL};
    CHECK(c3d_copy_points_converted(f, 0, CF, NULL, 0, &bad, out, NULL, &err) ==
          C3D_ERR_INVALID_ARG);
    CHECK_EQ_STR(err.param, "POINT:UNITS");
    CHECK_EQ_MEM(out, sentinel, sizeof out);
    /* the file's moment unit not understood: refused for moment points only */
    REQUIRE(c3d_set_param_string(f, "POINT:MOMENT_UNITS", "foo") == C3D_OK);
    CHECK(c3d_copy_points_converted(f, 0, CF, NULL, 0, &to, out, NULL, &err) ==
          C3D_ERR_UNSUPPORTED);
    CHECK_EQ_STR(err.param, "POINT:MOMENT_UNITS");
    CHECK_EQ_MEM(out, sentinel, sizeof out);
    uint32_t no_moment[3] = {0, 2, 4};
    CHECK(c3d_copy_points_converted(f, 0, 1, no_moment, 3, &to, out, NULL, &err) == C3D_OK);
    CHECK(c3d_copy_points_converted(f, 0, CF + 1, NULL, 0, &to, out, NULL, &err) == C3D_ERR_RANGE);
    uint32_t beyond[1] = {NGAIT};
    CHECK(c3d_copy_points_converted(f, 0, 1, beyond, 1, &to, out, NULL, &err) == C3D_ERR_RANGE);
    c3d_close(f);
}

/* ---- edits keep the lists in step ---------------------------------------------- */

static void test_edits_keep_lists(test_ctx *t)
{
    c3d_file *f = make_gait(t);
    REQUIRE(f != NULL);
    /* rename: in place in ANGLES, kind and units follow */
    long hip = c3d_point_index(f, "LHipAngles");
    REQUIRE(hip >= 0);
    REQUIRE(c3d_set_point_label(f, (size_t)hip, "LHipAnglesNew") == C3D_OK);
    const char *items[8];
    size_t n = param_strings(f, "POINT:ANGLES", items, 8);
    CHECK(n == 3 && strcmp(items[0], "LHipAnglesNew") == 0 &&
          strcmp(items[1], "LKneeAngles") == 0 && strcmp(items[2], "Both") == 0);
    CHECK(kind_of(f, "LHipAnglesNew") == C3D_KIND_ANGLE);
    CHECK_EQ_STR(unit_of(f, "LHipAnglesNew"), "deg");
    /* a point in two lists is renamed in both */
    REQUIRE(c3d_set_point_label(f, (size_t)c3d_point_index(f, "Both"), "Both2") == C3D_OK);
    CHECK(list_holds(f, "POINT:ANGLES", "Both2") && list_holds(f, "POINT:FORCES", "Both2"));
    CHECK(!list_holds(f, "POINT:ANGLES", "Both") && !list_holds(f, "POINT:FORCES", "Both"));
    /* a list named only by TYPE_GROUPS too */
    REQUIRE(c3d_set_point_label(f, (size_t)c3d_point_index(f, "Reaction1"), "R1") == C3D_OK);
    CHECK(list_holds(f, "POINT:REACTIONS", "R1") && !list_holds(f, "POINT:REACTIONS", "Reaction1"));
    CHECK(kind_of(f, "R1") == C3D_KIND_OTHER);
    /* a marker renamed touches no list */
    REQUIRE(c3d_set_point_label(f, 0, "RASI") == C3D_OK);
    CHECK(kind_of(f, "RASI") == C3D_KIND_MARKER);
    /* remove: the entry goes, the others stay in order */
    REQUIRE(c3d_remove_point(f, (size_t)c3d_point_index(f, "LKneeAngles")) == C3D_OK);
    n = param_strings(f, "POINT:ANGLES", items, 8);
    CHECK(n == 2 && strcmp(items[0], "LHipAnglesNew") == 0 && strcmp(items[1], "Both2") == 0);
    REQUIRE(c3d_remove_point(f, (size_t)c3d_point_index(f, "LAnkleMoment")) == C3D_OK);
    CHECK_EQ_UINT(param_strings(f, "POINT:MOMENTS", items, 8), 0);
    /* a new point of a removed name is a marker */
    REQUIRE(c3d_add_point(f, "LAnkleMoment", "", NULL) == C3D_OK);
    CHECK(kind_of(f, "LAnkleMoment") == C3D_KIND_MARKER);
    check_bulk_agrees(t, f);
    /* and all of it survives a save */
    c3d_file *g = reopen(t, f);
    if (g) {
        CHECK(kind_of(g, "LHipAnglesNew") == C3D_KIND_ANGLE);
        CHECK(kind_of(g, "Both2") == C3D_KIND_OTHER);
        CHECK(kind_of(g, "LAnkleMoment") == C3D_KIND_MARKER);
        CHECK(kind_of(g, "LKneeAngles") == C3D_KIND_COUNT); /* gone */
        n = param_strings(g, "POINT:ANGLES", items, 8);
        CHECK_EQ_UINT(n, 2);
    }
    c3d_close(g);
    c3d_close(f);
}

/* Entries without the prefix are shared by the subjects' points. */
static void test_edits_with_prefixes(test_ctx *t)
{
    c3d_file *f = new_file(t, "mm");
    REQUIRE(f != NULL);
    static const char *const labels[] = {"Bob:LHipAngles", "Ann:LHipAngles", "Bob:LKneeAngles"};
    static const char *const names[] = {"Bob", "Ann"}, *const prefixes[] = {"Bob:", "Ann:"};
    static const char *const angles[] = {"LHipAngles", "Bob:LKneeAngles"};
    REQUIRE(add_points(t, f, labels, 3));
    REQUIRE(set_strings(t, f, "SUBJECTS:NAMES", names, 2));
    REQUIRE(set_strings(t, f, "SUBJECTS:LABEL_PREFIXES", prefixes, 2));
    REQUIRE(set_strings(t, f, "POINT:ANGLES", angles, 2));
    /* renaming Bob's hip: Ann still answers to "LHipAngles", so it stays
     * and the bare new name joins it; the full-form entry is renamed in full */
    REQUIRE(c3d_set_point_label(f, 0, "Bob:RHipAngles") == C3D_OK);
    REQUIRE(c3d_set_point_label(f, 2, "Bob:LKnee") == C3D_OK);
    const char *items[8];
    size_t n = param_strings(f, "POINT:ANGLES", items, 8);
    CHECK(n == 3 && strcmp(items[0], "LHipAngles") == 0 && strcmp(items[1], "RHipAngles") == 0 &&
          strcmp(items[2], "Bob:LKnee") == 0);
    for (size_t i = 0; i < 3; i++) {
        c3d_kind k;
        CHECK(c3d_point_kind(f, i, &k) == C3D_OK && k == C3D_KIND_ANGLE);
    }
    /* removing Ann's hip: nobody answers to "LHipAngles" now */
    REQUIRE(c3d_remove_point(f, 1) == C3D_OK);
    n = param_strings(f, "POINT:ANGLES", items, 8);
    CHECK(n == 2 && strcmp(items[0], "RHipAngles") == 0 && strcmp(items[1], "Bob:LKnee") == 0);
    c3d_close(f);
}

/* ---- the Vicon samples ------------------------------------------------------------- */

static int have_samples(void)
{
    struct stat st;
    return stat(samples_dir(), &st) == 0 && S_ISDIR(st.st_mode);
}

static c3d_file *open_sample(test_ctx *t, const char *rel)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", samples_dir(), rel);
    c3d_file *f = NULL;
    c3d_status st = c3d_open_path(&f, path, NULL, NULL);
    CHECK_MSG(st == C3D_OK, "open %s: %s", rel, c3d_strerror(st));
    return st == C3D_OK ? f : NULL;
}

/* The expected kind of a label, found here with the parameter API alone:
 * the five lists, compared in full and without the given prefix. */
static c3d_kind expected_kind(const c3d_file *f, const char *label, const char *prefix)
{
    static const char *const lists[] = {"POINT:ANGLES", "POINT:FORCES", "POINT:MOMENTS",
                                        "POINT:POWERS", "POINT:SCALARS"};
    static const c3d_kind kinds[] = {C3D_KIND_ANGLE, C3D_KIND_FORCE, C3D_KIND_MOMENT,
                                     C3D_KIND_POWER, C3D_KIND_SCALAR};
    size_t pl = strlen(prefix);
    const char *bare = pl && strncmp(label, prefix, pl) == 0 ? label + pl : label;
    c3d_kind found = C3D_KIND_MARKER;
    int hits = 0;
    for (int l = 0; l < 5; l++) {
        const c3d_param *p = c3d_find_param(f, lists[l]);
        size_t n = p ? c3d_param_elements(p) : 0;
        for (size_t i = 0; i < n; i++) {
            const char *e = c3d_param_string(p, i);
            if (strcmp(e, label) == 0 || strcmp(e, bare) == 0) {
                found = kinds[l];
                hits++;
                break;
            }
        }
    }
    return hits > 1 ? C3D_KIND_OTHER : found;
}

typedef struct sample_expect {
    const char *path;
    size_t points;
    size_t per_kind[C3D_KIND_COUNT]; /* pinned from the listing (c3dtool params) */
    const char *subject, *prefix;
    size_t with_subject;
} sample_expect;

static void check_sample(test_ctx *t, const sample_expect *e)
{
    c3d_file *f = open_sample(t, e->path);
    if (!f) return;
    c3d_info info;
    c3d_file_info(f, &info);
    CHECK_EQ_UINT(info.points, e->points);
    size_t per_kind[C3D_KIND_COUNT] = {0}, with_subject = 0;
    static const char *const unit_param[C3D_KIND_COUNT] = {"POINT:UNITS",
                                                           "POINT:ANGLE_UNITS",
                                                           "POINT:FORCE_UNITS",
                                                           "POINT:MOMENT_UNITS",
                                                           "POINT:POWER_UNITS",
                                                           "POINT:SCALAR_UNITS",
                                                           NULL};
    for (size_t i = 0; i < info.points; i++) {
        const char *label = c3d_point_label(f, i);
        c3d_kind want = expected_kind(f, label, e->prefix), got;
        CHECK(c3d_point_kind(f, i, &got) == C3D_OK);
        CHECK_MSG(got == want, "%s %s: %s, expected %s", e->path, label, c3d_kind_name(got),
                  c3d_kind_name(want));
        per_kind[want]++;
        const c3d_param *up = c3d_find_param(f, unit_param[want]);
        CHECK_EQ_STR(c3d_point_unit(f, i), up ? c3d_param_string(up, 0) : "");
        size_t pl = strlen(e->prefix);
        int prefixed = pl ? strncmp(label, e->prefix, pl) == 0 : 1;
        with_subject += (size_t)prefixed;
        CHECK_EQ_INT(c3d_point_subject(f, i), prefixed ? 0 : -1);
        CHECK_EQ_STR(c3d_point_label_unprefixed(f, i), prefixed ? label + pl : label);
    }
    for (int k = 0; k < C3D_KIND_COUNT; k++) {
        CHECK_MSG(per_kind[k] == e->per_kind[k], "%s: %zu %s points derived, %zu pinned", e->path,
                  per_kind[k], c3d_kind_name((c3d_kind)k), e->per_kind[k]);
        size_t n = 0;
        CHECK(c3d_points_of_kind(f, (c3d_kind)k, NULL, NULL, 0, &n) == C3D_OK);
        CHECK_EQ_UINT(n, e->per_kind[k]);
    }
    CHECK_EQ_UINT(with_subject, e->with_subject);
    check_bulk_agrees(t, f);
    CHECK_EQ_UINT(c3d_subject_count(f), 1);
    CHECK_EQ_STR(c3d_subject_name(f, 0), e->subject);
    CHECK_EQ_STR(c3d_subject_prefix(f, 0), e->prefix);
    size_t n = 0;
    CHECK(c3d_points_of_kind(f, C3D_KIND_ANY, e->subject, NULL, 0, &n) == C3D_OK);
    CHECK_EQ_UINT(n, e->with_subject);
    /* the units Vicon wrote (listing): deg, N, Nmm, W; scalars in "mm" */
    CHECK_EQ_STR(c3d_kind_units(f, C3D_KIND_ANGLE), "deg");
    CHECK_EQ_STR(c3d_kind_units(f, C3D_KIND_MOMENT), "Nmm");
    /* moments to N m, angles kept to the bit */
    uint32_t sel[2];
    size_t got = 0;
    c3d_points_of_kind(f, C3D_KIND_MOMENT, NULL, &sel[0], 1, &got);
    c3d_points_of_kind(f, C3D_KIND_ANGLE, NULL, &sel[1], 1, &got);
    float out[2 * 3];
    c3d_unit_target to = {"m", "N", "Nm", "W"};
    if (CHECK(c3d_copy_points_converted(f, 10, 1, sel, 2, &to, out, NULL, NULL) == C3D_OK)) {
        const float *p = c3d_points(f) + 3 * ((size_t)10 * info.points);
        for (int c = 0; c < 3; c++) {
            float m = p[3 * sel[0] + c], a = p[3 * sel[1] + c];
            if (!isnan(m)) CHECK_EQ_DBL(out[c], (float)(m * 1e-3));
            CHECK(isnan(a) ? isnan(out[3 + c]) : memcmp(&a, &out[3 + c], sizeof a) == 0);
        }
    }
    c3d_close(f);
}

static void test_samples(test_ctx *t)
{
    if (!have_samples()) SKIP("samples not found at %s (set C3D_SAMPLES)", samples_dir());
    /* sample_09: 18 markers + 36 segment points (PELO ... RTOL) are in no
     * list; ANGLES 10, FORCES 8, MOMENTS 8, POWERS 6; subject "42798"
     * without prefixes, so every point is its */
    static const sample_expect plugin = {
        "sample_09/PlugInC3D.c3d", 86, {54, 10, 8, 8, 6, 0, 0}, "42798", "", 86};
    sample_expect polygon = plugin;
    polygon.path = "sample_09/PolygonC3D.c3d";
    /* sample_04: prefixes "Matt:" in use; 24 labels without it (N, RS ...)
     * belong to no subject; lists written with the prefix: ANGLES 10,
     * FORCES 6, MOMENTS 6, POWERS 6 */
    static const sample_expect sub = {
        "sample_04/sub_labels.c3d", 114, {86, 10, 6, 6, 6, 0, 0}, "Matt", "Matt:", 90};
    check_sample(t, &plugin);
    check_sample(t, &polygon);
    check_sample(t, &sub);
}

int main(void)
{
    test_ctx t = TEST_INIT;
    TEST_RUN(&t, test_kinds_from_nothing);
    TEST_RUN(&t, test_type_groups_decide);
    TEST_RUN(&t, test_subjects);
    TEST_RUN(&t, test_unit_factors);
    TEST_RUN(&t, test_convert_points);
    TEST_RUN(&t, test_edits_keep_lists);
    TEST_RUN(&t, test_edits_with_prefixes);
    TEST_RUN(&t, test_samples);
    return test_finish(&t);
}
