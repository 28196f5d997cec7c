/* The catalogue's schema and one trial's rows (see catalogue.h). */
#define _POSIX_C_SOURCE 200809L
#include "catalogue.h"

#include "cli.h"

#include <math.h>
#include <sqlite3.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define CAT_SCHEMA_VERSION "1"
/* |F| at or above it: the plate is loaded (the unloaded threshold of
 * c3dtool export and forces) */
#define CAT_LOAD_THRESHOLD_N 10.0

/* Tables; children go with their trial (ON DELETE CASCADE). */
static const char schema[] =
    "CREATE TABLE IF NOT EXISTS catalogue (key TEXT PRIMARY KEY, value TEXT);"
    "CREATE TABLE IF NOT EXISTS trials ("
    " id INTEGER PRIMARY KEY, path TEXT NOT NULL UNIQUE, size INTEGER, mtime REAL,"
    " mtime_ns INTEGER, sha256 TEXT, error TEXT, processor TEXT, storage TEXT,"
    " frames INTEGER, frames_declared INTEGER, first_frame INTEGER, last_frame INTEGER,"
    " point_rate REAL, analog_rate REAL, points INTEGER, channels INTEGER,"
    " samples_per_frame INTEGER, plates INTEGER, events INTEGER, subjects INTEGER,"
    " diagnostics INTEGER, point_units TEXT, manufacturer_company TEXT,"
    " manufacturer_software TEXT, manufacturer_version TEXT, trial_start_field INTEGER,"
    " trial_end_field INTEGER, data_read INTEGER, indexed_at TEXT);"
    "CREATE TABLE IF NOT EXISTS points (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, idx INTEGER, label TEXT, description TEXT, kind TEXT, unit TEXT,"
    " subject TEXT);"
    "CREATE TABLE IF NOT EXISTS channels (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, idx INTEGER, label TEXT, description TEXT, unit TEXT, scale REAL,"
    " offset REAL, gen_scale REAL);"
    "CREATE TABLE IF NOT EXISTS events (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, idx INTEGER, label TEXT, context TEXT, description TEXT,"
    " subject TEXT, time REAL, frame INTEGER, source TEXT);"
    "CREATE TABLE IF NOT EXISTS plates (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, number INTEGER, type INTEGER, corners TEXT, origin TEXT,"
    " loaded TEXT, loaded_frames INTEGER, error TEXT);"
    "CREATE TABLE IF NOT EXISTS diagnostics (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, idx INTEGER, code TEXT, offset INTEGER, message TEXT);"
    "CREATE TABLE IF NOT EXISTS parameters (trial INTEGER NOT NULL REFERENCES trials(id)"
    " ON DELETE CASCADE, grp TEXT, name TEXT, type TEXT, dims TEXT, value TEXT,"
    " description TEXT, locked INTEGER);"
    "CREATE INDEX IF NOT EXISTS points_trial ON points(trial);"
    "CREATE INDEX IF NOT EXISTS channels_trial ON channels(trial);"
    "CREATE INDEX IF NOT EXISTS events_trial ON events(trial);"
    "CREATE INDEX IF NOT EXISTS plates_trial ON plates(trial);"
    "CREATE INDEX IF NOT EXISTS diagnostics_trial ON diagnostics(trial);"
    "CREATE INDEX IF NOT EXISTS parameters_trial ON parameters(trial);"
    "INSERT OR IGNORE INTO catalogue VALUES ('schema_version', '" CAT_SCHEMA_VERSION "');";

enum {
    ST_FIND,
    ST_UNDER,
    ST_DELETE,
    ST_TRIAL,
    ST_TOUCH,
    ST_POINT,
    ST_CHANNEL,
    ST_EVENT,
    ST_PLATE,
    ST_DIAG,
    ST_PARAM,
    ST_BEGIN,
    ST_COMMIT,
    ST_COUNT
};

static const char *const statements[ST_COUNT] = {
    "SELECT id, size, mtime_ns, sha256 FROM trials WHERE path = ?1",
    "SELECT path FROM trials WHERE path = ?1 OR substr(path, 1, length(?2)) = ?2",
    "DELETE FROM trials WHERE path = ?1",
    "INSERT INTO trials (path, size, mtime, mtime_ns, sha256, error, processor, storage,"
    " frames, frames_declared, first_frame, last_frame, point_rate, analog_rate, points,"
    " channels, samples_per_frame, plates, events, subjects, diagnostics, point_units,"
    " manufacturer_company, manufacturer_software, manufacturer_version,"
    " trial_start_field, trial_end_field, indexed_at, data_read) VALUES (?1, ?2, ?3, ?4, ?5,"
    " ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23,"
    " ?24, ?25, ?26, ?27, ?28, ?29)",
    "UPDATE trials SET size = ?2, mtime = ?3, mtime_ns = ?4 WHERE id = ?1",
    "INSERT INTO points VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)",
    "INSERT INTO channels VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    "INSERT INTO events VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
    "INSERT INTO plates VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    "INSERT INTO diagnostics VALUES (?1, ?2, ?3, ?4, ?5)",
    "INSERT INTO parameters VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)",
    "BEGIN IMMEDIATE",
    "COMMIT",
};

/* A growing text buffer for the JSON columns. */
typedef struct strbuf {
    char *s;
    size_t len, cap;
    int failed;
} strbuf;

struct cat_writer {
    sqlite3 *db;
    sqlite3_stmt *st[ST_COUNT];
    strbuf text;
    strbuf utf8;              /* bind_text's conversions */
    c3d_force_sample *forces; /* one plate's frames, reused */
    size_t forces_cap;
    char message[256];
};

/* ---- text ------------------------------------------------------------ */

static void sb_reset(strbuf *b)
{
    b->len = 0;
    b->failed = 0;
}

static void sb_add(strbuf *b, const char *s, size_t n)
{
    if (b->failed) return;
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        char *p;
        while (cap < b->len + n + 1) cap *= 2;
        if ((p = realloc(b->s, cap)) == NULL) {
            b->failed = 1;
            return;
        }
        b->s = p, b->cap = cap;
    }
    memcpy(b->s + b->len, s, n);
    b->len += n;
    b->s[b->len] = '\0';
}

static void sb_printf(strbuf *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
static void sb_printf(strbuf *b, const char *fmt, ...)
{
    char tmp[64];
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (n > 0) sb_add(b, tmp, (size_t)n < sizeof tmp ? (size_t)n : sizeof tmp - 1);
}

/* A JSON number; null for NaN and infinities (JSON has no such numbers). */
static void sb_json_number(strbuf *b, double v)
{
    if (isfinite(v))
        sb_printf(b, "%.9g", v);
    else
        sb_add(b, "null", 4);
}

/* A JSON string: valid UTF-8 kept, other bytes as Latin-1 \u00XX, control
 * characters escaped (the rules of json_string). */
static void sb_json_string(strbuf *b, const char *s)
{
    const unsigned char *p = (const unsigned char *)(s ? s : "");
    sb_add(b, "\"", 1);
    while (*p) {
        uint32_t cp;
        size_t n = *p >= 0x80 ? cli_utf8_decode(p, &cp) : 1;
        if (*p == '"' || *p == '\\') {
            sb_add(b, "\\", 1);
            sb_add(b, (const char *)p, 1);
        } else if (*p < 0x20 || *p == 0x7f || n == 0) {
            sb_printf(b, "\\u%04x", (unsigned)*p);
            n = 1;
        } else {
            sb_add(b, (const char *)p, n);
        }
        p += n;
    }
    sb_add(b, "\"", 1);
}

/* ---- database ---------------------------------------------------------- */

static int db_fail(sqlite3 *db, char *msg, size_t msg_size, const char *what)
{
    snprintf(msg, msg_size, "%s: %s", what, db ? sqlite3_errmsg(db) : "out of memory");
    return -1;
}

static int open_db(const char *path, int flags, sqlite3 **db, char *msg, size_t msg_size)
{
    *db = NULL;
    if (sqlite3_open_v2(path, db, flags, NULL) != SQLITE_OK) {
        db_fail(*db, msg, msg_size, "cannot open the catalogue");
        sqlite3_close(*db);
        *db = NULL;
        return -1;
    }
    /* concurrent readers during an index run: wait for a lock, not fail */
    sqlite3_busy_timeout(*db, 10000);
    return 0;
}

int cat_open_write(const char *path, sqlite3 **db, char *msg, size_t msg_size)
{
    if (open_db(path, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, db, msg, msg_size) != 0)
        return -1;
    if (sqlite3_exec(*db,
                     "PRAGMA journal_mode = WAL; PRAGMA foreign_keys = ON;"
                     "PRAGMA synchronous = NORMAL;",
                     NULL, NULL, NULL) != SQLITE_OK ||
        sqlite3_exec(*db, schema, NULL, NULL, NULL) != SQLITE_OK) {
        db_fail(*db, msg, msg_size, "cannot set up the catalogue");
        sqlite3_close(*db);
        *db = NULL;
        return -1;
    }
    return 0;
}

int cat_open_read(const char *path, sqlite3 **db, char *msg, size_t msg_size)
{
    return open_db(path, SQLITE_OPEN_READONLY, db, msg, msg_size);
}

cat_writer *cat_writer_new(sqlite3 *db, char *msg, size_t msg_size)
{
    cat_writer *w = calloc(1, sizeof *w);
    size_t i;
    if (w == NULL) {
        snprintf(msg, msg_size, "out of memory");
        return NULL;
    }
    w->db = db;
    for (i = 0; i < ST_COUNT; i++) {
        if (sqlite3_prepare_v2(db, statements[i], -1, &w->st[i], NULL) != SQLITE_OK) {
            db_fail(db, msg, msg_size, "cannot prepare the catalogue's statements");
            cat_writer_free(w);
            return NULL;
        }
    }
    return w;
}

void cat_writer_free(cat_writer *w)
{
    size_t i;
    if (w == NULL) return;
    for (i = 0; i < ST_COUNT; i++) sqlite3_finalize(w->st[i]);
    free(w->text.s);
    free(w->utf8.s);
    free(w->forces);
    free(w);
}

const char *cat_error(const cat_writer *w)
{
    return w->message;
}

static int fail(cat_writer *w, const char *what)
{
    snprintf(w->message, sizeof w->message, "%s: %s", what, sqlite3_errmsg(w->db));
    return -1;
}

/* Runs a prepared statement that returns no row, then resets it. */
static int step_done(cat_writer *w, int which, const char *what)
{
    sqlite3_stmt *s = w->st[which];
    int rc = sqlite3_step(s);
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    return rc == SQLITE_DONE ? 0 : fail(w, what);
}

/* s as valid UTF-8: SQLite's TEXT is UTF-8 and its readers (Python's
 * sqlite3 among them) refuse anything else.  Bytes that are not part of a
 * valid sequence are taken as Latin-1, as c3dtool's JSON takes them
 * (vendors write labels in Latin-1 or CP1252: "re. H\xfcfte"). */
static const char *as_utf8(strbuf *b, const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    uint32_t cp;
    while (*p && (*p < 0x80 || cli_utf8_decode(p, &cp) > 0))
        p += *p < 0x80 ? 1 : cli_utf8_decode(p, &cp);
    if (*p == '\0') return s;
    sb_reset(b);
    for (p = (const unsigned char *)s; *p;) {
        size_t n = *p < 0x80 ? 1 : cli_utf8_decode(p, &cp);
        if (n == 0) {
            char two[2] = {(char)(0xC0 | (*p >> 6)), (char)(0x80 | (*p & 0x3F))};
            sb_add(b, two, 2);
            p++;
        } else {
            sb_add(b, (const char *)p, n);
            p += n;
        }
    }
    return b->failed ? "" : b->s;
}

static void bind_text(cat_writer *w, sqlite3_stmt *s, int i, const char *v)
{
    if (v == NULL)
        sqlite3_bind_null(s, i);
    else
        sqlite3_bind_text(s, i, as_utf8(&w->utf8, v), -1, SQLITE_TRANSIENT);
}

/* A real; NULL for NaN (SQLite stores NaN as NULL anyway: say so). */
static void bind_real(sqlite3_stmt *s, int i, double v)
{
    if (isnan(v))
        sqlite3_bind_null(s, i);
    else
        sqlite3_bind_double(s, i, v);
}

int cat_begin(cat_writer *w)
{
    return step_done(w, ST_BEGIN, "cannot begin a transaction");
}

int cat_commit(cat_writer *w)
{
    return step_done(w, ST_COMMIT, "cannot commit");
}

void cat_rollback(cat_writer *w)
{
    sqlite3_exec(w->db, "ROLLBACK", NULL, NULL, NULL);
}

int cat_find(cat_writer *w, const char *path, int64_t *id, cat_stamp *stamp)
{
    sqlite3_stmt *s = w->st[ST_FIND];
    int rc, found = 0;
    sqlite3_bind_text(s, 1, path, -1, SQLITE_STATIC);
    rc = sqlite3_step(s);
    if (rc == SQLITE_ROW) {
        const unsigned char *h = sqlite3_column_text(s, 3);
        *id = sqlite3_column_int64(s, 0);
        stamp->size = sqlite3_column_int64(s, 1);
        stamp->mtime_ns = sqlite3_column_int64(s, 2);
        snprintf(stamp->sha256, sizeof stamp->sha256, "%s", h ? (const char *)h : "");
        found = 1;
    }
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) return fail(w, "cannot look the file up");
    return found;
}

int cat_paths_under(cat_writer *w, const char *root, void (*each)(const char *, void *), void *ctx)
{
    sqlite3_stmt *s = w->st[ST_UNDER];
    size_t n = strlen(root);
    char *prefix = malloc(n + 2);
    int rc;
    if (prefix == NULL) {
        snprintf(w->message, sizeof w->message, "out of memory");
        return -1;
    }
    memcpy(prefix, root, n + 1);
    if (n == 0 || root[n - 1] != '/') memcpy(prefix + n, "/", 2);
    sqlite3_bind_text(s, 1, root, -1, SQLITE_STATIC);
    sqlite3_bind_text(s, 2, prefix, -1, SQLITE_STATIC);
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) each((const char *)sqlite3_column_text(s, 0), ctx);
    sqlite3_reset(s);
    sqlite3_clear_bindings(s);
    free(prefix);
    return rc == SQLITE_DONE ? 0 : fail(w, "cannot list the catalogued files");
}

int cat_remove_trial(cat_writer *w, const char *path)
{
    sqlite3_bind_text(w->st[ST_DELETE], 1, path, -1, SQLITE_STATIC);
    return step_done(w, ST_DELETE, "cannot remove a trial");
}

int cat_touch_trial(cat_writer *w, int64_t id, const cat_stamp *stamp)
{
    sqlite3_stmt *s = w->st[ST_TOUCH];
    sqlite3_bind_int64(s, 1, id);
    sqlite3_bind_int64(s, 2, stamp->size);
    sqlite3_bind_double(s, 3, (double)stamp->mtime_ns * 1e-9);
    sqlite3_bind_int64(s, 4, stamp->mtime_ns);
    return step_done(w, ST_TOUCH, "cannot update a trial");
}

/* ---- one trial ---------------------------------------------------------- */

/* Parameter GROUP:NAME as text (strings joined by a space, numbers by a
 * comma), or NULL when the file has none. */
static const char *param_text(cat_writer *w, const c3d_file *f, const char *name)
{
    const c3d_param *p = c3d_find_param(f, name);
    size_t i, n;
    if (p == NULL || (n = c3d_param_elements(p)) == 0) return NULL;
    sb_reset(&w->text);
    for (i = 0; i < n; i++) {
        if (c3d_param_type(p) == C3D_TYPE_CHAR) {
            const char *s = c3d_param_string(p, i);
            if (i) sb_add(&w->text, " ", 1);
            sb_add(&w->text, s ? s : "", s ? strlen(s) : 0);
        } else {
            double v = 0.0;
            c3d_param_double(p, i, &v);
            if (i) sb_add(&w->text, ",", 1);
            sb_printf(&w->text, "%.9g", v);
        }
    }
    return w->text.failed ? NULL : w->text.s;
}

/* TRIAL:ACTUAL_START_FIELD / ACTUAL_END_FIELD: two 16-bit words, low word
 * first (a field number beyond 65535); -1 when absent. */
static int64_t trial_field(const c3d_file *f, const char *name)
{
    const c3d_param *p = c3d_find_param(f, name);
    uint32_t lo = 0, hi = 0;
    if (p == NULL || c3d_param_type(p) == C3D_TYPE_CHAR || c3d_param_elements(p) == 0) return -1;
    int32_t v;
    if (c3d_param_int(p, 0, &v) != C3D_OK) return -1;
    lo = (uint32_t)v & 0xffffu;
    if (c3d_param_elements(p) > 1 && c3d_param_int(p, 1, &v) == C3D_OK) hi = (uint32_t)v & 0xffffu;
    return (int64_t)lo + 65536 * (int64_t)hi;
}

static char *now_utc(char buf[32])
{
    time_t t = time(NULL);
    struct tm tm;
    if (gmtime_r(&t, &tm) == NULL || strftime(buf, 32, "%Y-%m-%dT%H:%M:%SZ", &tm) == 0)
        buf[0] = '\0';
    return buf;
}

static int put_trial_row(cat_writer *w, const char *path, const cat_stamp *stamp, const c3d_file *f,
                         int data_read, const char *error)
{
    sqlite3_stmt *s = w->st[ST_TRIAL];
    char when[32];
    sqlite3_bind_text(s, 1, path, -1, SQLITE_STATIC);
    sqlite3_bind_int64(s, 2, stamp->size);
    sqlite3_bind_double(s, 3, (double)stamp->mtime_ns * 1e-9);
    sqlite3_bind_int64(s, 4, stamp->mtime_ns);
    bind_text(w, s, 5, stamp->sha256[0] ? stamp->sha256 : NULL);
    bind_text(w, s, 6, error);
    if (f != NULL) {
        c3d_info in;
        int64_t field;
        c3d_file_info(f, &in);
        bind_text(w, s, 7, c3d_processor_name(in.processor));
        bind_text(w, s, 8, c3d_storage_name(in.storage));
        sqlite3_bind_int64(s, 9, in.frames);
        sqlite3_bind_int64(s, 10, in.frames_declared);
        sqlite3_bind_int64(s, 11, in.first_frame);
        sqlite3_bind_int64(s, 12, in.last_frame);
        bind_real(s, 13, in.point_rate);
        bind_real(s, 14, in.analog_rate);
        sqlite3_bind_int64(s, 15, in.points);
        sqlite3_bind_int64(s, 16, in.analog_channels);
        sqlite3_bind_int64(s, 17, in.samples_per_frame);
        sqlite3_bind_int64(s, 18, (sqlite3_int64)c3d_plate_count(f));
        sqlite3_bind_int64(s, 19, in.events);
        sqlite3_bind_int64(s, 20, (sqlite3_int64)c3d_subject_count(f));
        sqlite3_bind_int64(s, 21, (sqlite3_int64)c3d_diagnostic_count(f));
        bind_text(w, s, 22, c3d_kind_units(f, C3D_KIND_MARKER));
        bind_text(w, s, 23, param_text(w, f, "MANUFACTURER:COMPANY"));
        bind_text(w, s, 24, param_text(w, f, "MANUFACTURER:SOFTWARE"));
        bind_text(w, s, 25, param_text(w, f, "MANUFACTURER:VERSION"));
        if ((field = trial_field(f, "TRIAL:ACTUAL_START_FIELD")) >= 0)
            sqlite3_bind_int64(s, 26, field);
        if ((field = trial_field(f, "TRIAL:ACTUAL_END_FIELD")) >= 0)
            sqlite3_bind_int64(s, 27, field);
        sqlite3_bind_int(s, 29, data_read != 0);
    }
    bind_text(w, s, 28, now_utc(when));
    return step_done(w, ST_TRIAL, "cannot add a trial");
}

/* Subjects and kinds of every point at once (hashed: a file can declare
 * thousands of subjects over thousands of points, and a call per point
 * walked the subjects each time); a point of no single kind asks for its
 * unit on its own. */
static int put_points(cat_writer *w, int64_t id, const c3d_file *f, uint32_t n)
{
    sqlite3_stmt *s = w->st[ST_POINT];
    uint32_t i;
    int rc = 0;
    long *subjects = malloc(((size_t)n + 1u) * sizeof *subjects);
    c3d_kind *kinds = malloc(((size_t)n + 1u) * sizeof *kinds);
    if (subjects == NULL || kinds == NULL || c3d_point_subjects(f, subjects, NULL, n) != C3D_OK ||
        c3d_point_kinds(f, kinds, n) != C3D_OK) {
        free(subjects);
        free(kinds);
        snprintf(w->message, sizeof w->message, "out of memory");
        return -1;
    }
    for (i = 0; i < n && rc == 0; i++) {
        const char *unit =
            kinds[i] == C3D_KIND_OTHER ? c3d_point_unit(f, i) : c3d_kind_units(f, kinds[i]);
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, i + 1);
        bind_text(w, s, 3, c3d_point_label(f, i));
        bind_text(w, s, 4, c3d_point_description(f, i));
        bind_text(w, s, 5, c3d_kind_name(kinds[i]));
        bind_text(w, s, 6, unit);
        bind_text(w, s, 7, subjects[i] >= 0 ? c3d_subject_name(f, (size_t)subjects[i]) : NULL);
        if (step_done(w, ST_POINT, "cannot add a point") != 0) rc = -1;
    }
    free(subjects);
    free(kinds);
    return rc;
}

static int put_channels(cat_writer *w, int64_t id, const c3d_file *f, uint32_t n)
{
    sqlite3_stmt *s = w->st[ST_CHANNEL];
    uint32_t i;
    for (i = 0; i < n; i++) {
        c3d_channel_scaling sc;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, i + 1);
        bind_text(w, s, 3, c3d_analog_label(f, i));
        bind_text(w, s, 4, c3d_analog_description(f, i));
        bind_text(w, s, 5, c3d_analog_unit(f, i));
        if (c3d_analog_scaling(f, i, &sc) == C3D_OK) {
            bind_real(s, 6, sc.scale);
            bind_real(s, 7, sc.offset);
            bind_real(s, 8, sc.gen_scale);
        }
        if (step_done(w, ST_CHANNEL, "cannot add a channel") != 0) return -1;
    }
    return 0;
}

/* Event times in one base for every event: seconds of capture, the time of
 * frame n being (n - 1) / POINT:RATE (EVENT:TIMES' base); header event
 * times count from the first stored frame and are moved to it. */
static int put_events(cat_writer *w, int64_t id, const c3d_file *f, const c3d_info *in)
{
    sqlite3_stmt *s = w->st[ST_EVENT];
    size_t i, n = c3d_event_count(f);
    for (i = 0; i < n; i++) {
        c3d_event e;
        double t;
        if (c3d_event_at(f, i, &e) != C3D_OK) continue;
        t = e.time;
        if (e.source == C3D_EVENT_HEADER && in->point_rate > 0.0 && in->first_frame > 0)
            t += (double)(in->first_frame - 1) / in->point_rate;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, (sqlite3_int64)i + 1);
        bind_text(w, s, 3, e.label);
        bind_text(w, s, 4, e.context);
        bind_text(w, s, 5, e.description);
        bind_text(w, s, 6, e.subject);
        bind_real(s, 7, t);
        sqlite3_bind_int64(s, 8, e.frame);
        bind_text(w, s, 9, e.source == C3D_EVENT_HEADER ? "header" : "parameter");
        if (step_done(w, ST_EVENT, "cannot add an event") != 0) return -1;
    }
    return 0;
}

static void json_triples(strbuf *b, const double *v, size_t n)
{
    size_t i;
    sb_reset(b);
    sb_add(b, "[", 1);
    for (i = 0; i < n; i++) {
        sb_add(b, i == 0 ? "" : ",", i == 0 ? 0 : 1);
        if (i % 3 == 0) sb_add(b, "[", 1);
        sb_json_number(b, v[i]);
        if (i % 3 == 2) sb_add(b, "]", 1);
    }
    sb_add(b, "]", 1);
}

/* Loaded intervals of plate i, "[[first,last],...]" in the file's frame
 * numbers: runs of frames whose |F| is at least CAT_LOAD_THRESHOLD_N.  NULL
 * when the data were not decoded. */
static const char *plate_loads(cat_writer *w, const c3d_file *f, const c3d_info *in, size_t i,
                               int64_t *loaded_frames)
{
    c3d_force_options o = {sizeof(c3d_force_options), C3D_FORCES_POINT_RATE, 0.0};
    uint32_t k, run_start = 0;
    int in_run = 0, first = 1;
    *loaded_frames = 0;
    if (c3d_analog_raw(f) == NULL && in->analog_channels > 0) return NULL;
    if (in->frames > w->forces_cap) {
        c3d_force_sample *p = realloc(w->forces, (size_t)in->frames * sizeof *p);
        if (p == NULL) return NULL;
        w->forces = p, w->forces_cap = in->frames;
    }
    if (in->frames > 0 && c3d_plate_forces(f, i, &o, 0, in->frames, w->forces, NULL) != C3D_OK)
        return NULL;
    sb_reset(&w->text);
    sb_add(&w->text, "[", 1);
    for (k = 0; k <= in->frames; k++) {
        int loaded = 0;
        if (k < in->frames) {
            const double *F = w->forces[k].force;
            loaded = sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]) >= CAT_LOAD_THRESHOLD_N;
        }
        if (loaded && !in_run) run_start = k, in_run = 1;
        if (!loaded && in_run) {
            sb_printf(&w->text, "%s[%u,%u]", first ? "" : ",", in->first_frame + run_start,
                      in->first_frame + k - 1);
            *loaded_frames += k - run_start;
            in_run = 0, first = 0;
        }
    }
    sb_add(&w->text, "]", 1);
    return w->text.failed ? NULL : w->text.s;
}

static int put_plates(cat_writer *w, int64_t id, const c3d_file *f, const c3d_info *in)
{
    sqlite3_stmt *s = w->st[ST_PLATE];
    size_t i, n = c3d_plate_count(f);
    for (i = 0; i < n; i++) {
        c3d_plate p;
        c3d_error err;
        memset(&err, 0, sizeof err);
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, (sqlite3_int64)i + 1);
        if (c3d_plate_at(f, i, &p, &err) == C3D_OK) {
            int64_t frames = 0;
            const char *loads;
            sqlite3_bind_int(s, 3, p.type);
            json_triples(&w->text, &p.corners[0][0], 12);
            bind_text(w, s, 4, w->text.failed ? NULL : w->text.s);
            json_triples(&w->text, p.origin, 3);
            bind_text(w, s, 5, w->text.failed ? NULL : w->text.s);
            if ((loads = plate_loads(w, f, in, i, &frames)) != NULL) {
                bind_text(w, s, 6, loads);
                sqlite3_bind_int64(s, 7, frames);
            }
        } else {
            const c3d_param *t = c3d_find_param(f, "FORCE_PLATFORM:TYPE");
            int32_t type;
            if (t != NULL && c3d_param_int(t, i, &type) == C3D_OK) sqlite3_bind_int(s, 3, type);
            bind_text(w, s, 8,
                      err.message && err.message[0] ? err.message : "plate cannot be modelled");
        }
        if (step_done(w, ST_PLATE, "cannot add a plate") != 0) return -1;
    }
    return 0;
}

static int put_diagnostics(cat_writer *w, int64_t id, const c3d_file *f)
{
    sqlite3_stmt *s = w->st[ST_DIAG];
    size_t i, n = c3d_diagnostic_count(f);
    for (i = 0; i < n; i++) {
        c3d_diagnostic d;
        if (c3d_diagnostic_at(f, i, &d) != C3D_OK) continue;
        sqlite3_bind_int64(s, 1, id);
        sqlite3_bind_int64(s, 2, (sqlite3_int64)i + 1);
        bind_text(w, s, 3, c3d_diagnostic_name(d.code));
        sqlite3_bind_int64(s, 4, (sqlite3_int64)d.offset);
        bind_text(w, s, 5, d.message);
        if (step_done(w, ST_DIAG, "cannot add a diagnostic") != 0) return -1;
    }
    return 0;
}

/* A parameter's value as JSON: a scalar for 0 dimensions, else an array of
 * its elements (strings for char parameters: one per string). */
static const char *param_json(strbuf *b, const c3d_param *p)
{
    size_t i, n = c3d_param_elements(p);
    int scalar =
        c3d_param_ndims(p) == 0 || (c3d_param_type(p) == C3D_TYPE_CHAR && c3d_param_ndims(p) == 1);
    sb_reset(b);
    if (!scalar) sb_add(b, "[", 1);
    for (i = 0; i < n; i++) {
        if (i) sb_add(b, ",", 1);
        if (c3d_param_type(p) == C3D_TYPE_CHAR) {
            sb_json_string(b, c3d_param_string(p, i));
        } else {
            double v = 0.0;
            c3d_param_double(p, i, &v);
            sb_json_number(b, v);
        }
    }
    if (!scalar) sb_add(b, "]", 1);
    if (scalar && n == 0) sb_add(b, "null", 4);
    return b->failed ? NULL : b->s;
}

static int put_parameters(cat_writer *w, int64_t id, const c3d_file *f)
{
    sqlite3_stmt *s = w->st[ST_PARAM];
    size_t i, n = c3d_param_count(f);
    for (i = 0; i < n; i++) {
        const c3d_param *p = c3d_param_at(f, i);
        char dims[64];
        int d, nd = c3d_param_ndims(p);
        size_t used = 0;
        dims[used++] = '[';
        for (d = 0; d < nd && used < sizeof dims - 8; d++)
            used += (size_t)snprintf(dims + used, sizeof dims - used, "%s%d", d ? "," : "",
                                     c3d_param_dim(p, d));
        memcpy(dims + used, "]", 2);
        sqlite3_bind_int64(s, 1, id);
        bind_text(w, s, 2, c3d_param_group_name(p));
        bind_text(w, s, 3, c3d_param_name(p));
        bind_text(w, s, 4, c3d_type_name(c3d_param_type(p)));
        bind_text(w, s, 5, dims);
        bind_text(w, s, 6, param_json(&w->text, p));
        bind_text(w, s, 7, c3d_param_description(p));
        sqlite3_bind_int(s, 8, c3d_param_locked(p) != 0);
        if (step_done(w, ST_PARAM, "cannot add a parameter") != 0) return -1;
    }
    return 0;
}

int cat_put_trial(cat_writer *w, const char *path, const cat_stamp *stamp, const c3d_file *file,
                  int data_read, const char *error)
{
    int64_t id;
    c3d_info in;
    if (cat_remove_trial(w, path) != 0 ||
        put_trial_row(w, path, stamp, file, data_read, error) != 0)
        return -1;
    if (file == NULL) return 0;
    id = sqlite3_last_insert_rowid(w->db);
    c3d_file_info(file, &in);
    if (put_points(w, id, file, in.points) != 0 ||
        put_channels(w, id, file, in.analog_channels) != 0 || put_events(w, id, file, &in) != 0 ||
        put_plates(w, id, file, &in) != 0 || put_diagnostics(w, id, file) != 0 ||
        put_parameters(w, id, file) != 0)
        return -1;
    return 0;
}

int cat_needs_data(const c3d_file *params_only)
{
    return c3d_plate_count(params_only) > 0;
}
