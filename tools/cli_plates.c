/* The force plates a command computes (forces, export, plot): the plate
 * list options, the baseline option --zero, and which plates are usable.
 * An unusable plate is skipped with a warning line; the command fails
 * only when no plate is left. */
#define _POSIX_C_SOURCE 200809L /* flockfile: whole lines under --jobs */
#include "cli.h"

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* "c3dtool: FILE: " and the formatted text on one line of stderr. */
static void put_line(const char *path, const char *kind, const char *fmt, va_list ap)
{
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    flockfile(stderr);
    fputs("c3dtool: ", stderr);
    text_one_line(stderr, path);
    fputs(": ", stderr);
    fputs(kind, stderr);
    text_one_line(stderr, buf);
    fputc('\n', stderr);
    funlockfile(stderr);
}

int cli_plate_warning(const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put_line(path, "warning: ", fmt, ap);
    va_end(ap);
    return CLI_OK;
}

/* Information the user asked for (--zero auto's window). */
static void plate_note(const char *path, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void plate_note(const char *path, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    put_line(path, "", fmt, ap);
    va_end(ap);
}

int cli_parse_plate_list(const char *option, const char *list, uint64_t max, cli_selection *out)
{
    size_t n = 1, k = 0;
    const char *s;
    memset(out, 0, sizeof *out);
    for (s = list; *s; s++) n += *s == ',';
    out->index = malloc(n * sizeof *out->index);
    if (out->index == NULL) return cli_usage_error("out of memory");
    s = list;
    for (k = 0; k < n; k++) {
        size_t len = strcspn(s, ","), j;
        uint64_t v;
        if (cli_parse_u64(s, len, &v) != 0 || v < 1 || (max > 0 && v > max) || v > UINT32_MAX) {
            cli_selection_free(out);
            if (max > 0)
                return cli_usage_error("%s: '%.*s' is not a plate number from 1 to %" PRIu64,
                                       option, (int)len, s, max);
            return cli_usage_error("%s must list plate numbers from 1, not '%s'", option, list);
        }
        for (j = 0; j < k; j++)
            if (out->index[j] == v - 1u) {
                cli_selection_free(out);
                return cli_usage_error("%s lists plate %" PRIu64 " twice", option, v);
            }
        out->index[k] = (uint32_t)(v - 1u);
        s += len + (s[len] == ',');
    }
    out->count = n;
    return CLI_OK;
}

int cli_parse_zero(const char *value, cli_zero *out)
{
    memset(out, 0, sizeof *out);
    out->source = C3D_ZERO_FILE;
    if (value == NULL) return CLI_OK;
    if (strcmp(value, "auto") == 0) {
        out->source = C3D_ZERO_AUTO;
        return CLI_OK;
    }
    if (strchr(value, ':') == NULL || cli_parse_frames(value, &out->lo, &out->hi) != 0 ||
        out->lo == 0 || out->hi == UINT64_MAX)
        return cli_usage_error("--zero wants auto or frames A:B with A <= B, not '%s'", value);
    out->source = C3D_ZERO_FRAMES;
    return CLI_OK;
}

/* --zero A:B (the file's numbering) as frame indices; a file error line
 * when the frames are not in the file. */
static int zero_indices(const char *path, const c3d_info *info, const cli_zero *zero,
                        uint64_t out[2])
{
    uint64_t last = info->first_frame + (uint64_t)info->frames; /* one past */
    if (zero->lo < info->first_frame || zero->hi >= last)
        return cli_file_error(path, 0,
                              "--zero %" PRIu64 ":%" PRIu64 " is outside the file's frames %" PRIu64
                              ":%" PRIu64,
                              zero->lo, zero->hi, (uint64_t)info->first_frame, last - 1u);
    out[0] = zero->lo - info->first_frame;
    out[1] = zero->hi - info->first_frame;
    return CLI_OK;
}

/* " [PARAM]" of an error, or "". */
static const char *param_suffix(const c3d_error *err, char *buf, size_t size)
{
    if (err->param[0] == '\0') return "";
    snprintf(buf, size, " [%s]", err->param);
    return buf;
}

static const char *reason(const c3d_error *err, c3d_status st)
{
    return err->message ? err->message : c3d_strerror(st);
}

/* The warning for a file without a baseline whose plate reads a load while
 * unloaded: the quietest unloaded window's reading over the threshold. */
static int check_unbaselined(const char *path, const c3d_file *file, size_t plate,
                             const c3d_force_options *o, const c3d_info *info)
{
    c3d_force_options probe = *o;
    c3d_plate_zero z;
    const c3d_param *zp = c3d_find_param(file, "FORCE_PLATFORM:ZERO");
    double threshold = o->cop_threshold > 0 ? o->cop_threshold : 10.0;
    char zero_text[64];
    int32_t z0 = 0, z1 = 0;

    if (o->flags & C3D_FORCES_NO_BASELINE) return CLI_OK;
    if (c3d_plate_baseline(file, plate, o, &z, NULL) != C3D_OK || z.has_window) return CLI_OK;
    probe.zero = C3D_ZERO_AUTO;
    if (c3d_plate_baseline(file, plate, &probe, &z, NULL) != C3D_OK || !z.has_window ||
        !(fabs(z.normal_force) > threshold))
        return CLI_OK;
    if (zp != NULL && c3d_param_int(zp, 0, &z0) == C3D_OK && c3d_param_int(zp, 1, &z1) == C3D_OK)
        snprintf(zero_text, sizeof zero_text, "FORCE_PLATFORM:ZERO is %" PRId32 ",%" PRId32, z0,
                 z1);
    else
        snprintf(zero_text, sizeof zero_text, "there is no FORCE_PLATFORM:ZERO");
    return cli_plate_warning(path,
                             "plate %zu reads %.3g N unloaded (frames %" PRIu64 ":%" PRIu64
                             ") and %s: no baseline removed (see --zero)",
                             plate + 1u, z.normal_force, info->first_frame + z.frames[0],
                             info->first_frame + z.frames[1], zero_text);
}

/* Settles plate k's baseline in *o: --zero A:B as indices, --zero auto as
 * the window found once (reported), else the file's ZERO (checked). */
static c3d_status settle_baseline(const char *path, const c3d_file *file, size_t plate,
                                  const cli_zero *zero, const uint64_t frames[2],
                                  const c3d_info *info, c3d_force_options *o, c3d_error *err,
                                  int *rc)
{
    c3d_plate_zero z;
    c3d_status st;
    *rc = CLI_OK;
    if (zero->source == C3D_ZERO_FRAMES) {
        o->zero = C3D_ZERO_FRAMES;
        o->zero_frames[0] = frames[0];
        o->zero_frames[1] = frames[1];
        return C3D_OK;
    }
    if (zero->source != C3D_ZERO_AUTO) {
        *rc = check_unbaselined(path, file, plate, o, info);
        return C3D_OK;
    }
    o->zero = C3D_ZERO_AUTO;
    st = c3d_plate_baseline(file, plate, o, &z, err);
    if (st != C3D_OK || !z.has_window) /* no window: C3D_FORCES_NO_BASELINE */
        return st;
    /* the search ran once: every chunk uses its window */
    o->zero = C3D_ZERO_FRAMES;
    o->zero_frames[0] = z.frames[0];
    o->zero_frames[1] = z.frames[1];
    plate_note(path,
               "plate %zu baseline: frames %" PRIu64 ":%" PRIu64 " (--zero auto; %.3g N unloaded)",
               plate + 1u, info->first_frame + z.frames[0], info->first_frame + z.frames[1],
               z.normal_force);
    return C3D_OK;
}

/* Whether plate k can be computed: its model, its baseline, one row. */
static c3d_status probe_plate(const c3d_file *file, size_t plate, const c3d_force_options *o,
                              const c3d_info *info, c3d_error *err)
{
    c3d_plate model;
    c3d_force_sample one;
    uint64_t rows = (o->flags & C3D_FORCES_POINT_RATE) ? info->frames : c3d_analog_samples(file);
    c3d_status st = c3d_plate_at(file, plate, &model, err);
    if (st != C3D_OK || info->analog_channels == 0 || info->samples_per_frame == 0) return st;
    return c3d_plate_forces(file, plate, o, 0, rows > 0 ? 1u : 0u, &one, err);
}

/* The error line when no plate is left: every plate's reason, one line. */
static int none_usable(const char *path, const cli_selection *wanted, const c3d_error *errs,
                       const c3d_status *sts)
{
    char line[900], param[80];
    size_t k, used = 0;
    line[0] = '\0';
    for (k = 0; k < wanted->count && used < sizeof line; k++) {
        int w = snprintf(line + used, sizeof line - used, "%splate %" PRIu32 ": %s%s",
                         k ? "; " : "", wanted->index[k] + 1u, reason(&errs[k], sts[k]),
                         param_suffix(&errs[k], param, sizeof param));
        if (w < 0) break;
        used += (size_t)w;
    }
    return cli_file_error(path, wanted->count ? errs[0].offset : 0, "no usable force plate: %s",
                          line);
}

/* Warning lines for at most this many skipped plates, then one counting
 * the rest (a file can declare 65535 plates). */
#define SKIPPED_PLATES_SHOWN 10u

int cli_plate_set_open(cli_plate_set *set, const char *path, const c3d_file *file,
                       const c3d_force_options *base, const cli_zero *zero,
                       const cli_selection *wanted)
{
    cli_selection all = {NULL, 0};
    const cli_selection *w = wanted;
    c3d_error *errs = NULL;
    c3d_status *sts = NULL;
    c3d_info info;
    uint64_t frames[2] = {0, 0};
    size_t k, skipped = 0;
    int rc = CLI_OK;

    memset(set, 0, sizeof *set);
    c3d_file_info(file, &info);
    if (zero->source == C3D_ZERO_FRAMES && zero_indices(path, &info, zero, frames) != CLI_OK)
        return CLI_FAIL;
    if (w == NULL || w->index == NULL) {
        all.count = c3d_plate_count(file);
        all.index = malloc((all.count + 1u) * sizeof *all.index);
        if (all.index == NULL) return cli_file_error(path, 0, "out of memory");
        for (k = 0; k < all.count; k++) all.index[k] = (uint32_t)k;
        w = &all;
    }
    set->index = malloc((w->count + 1u) * sizeof *set->index);
    set->options = malloc((w->count + 1u) * sizeof *set->options);
    errs = calloc(w->count + 1u, sizeof *errs);
    sts = calloc(w->count + 1u, sizeof *sts);
    if (set->index == NULL || set->options == NULL || errs == NULL || sts == NULL)
        rc = cli_file_error(path, 0, "out of memory");
    for (k = 0; k < w->count && rc == CLI_OK; k++) {
        size_t plate = w->index[k];
        c3d_force_options o = *base;
        c3d_plate model;
        sts[k] = c3d_plate_at(file, plate, &model, &errs[k]);
        if (sts[k] == C3D_OK)
            sts[k] = settle_baseline(path, file, plate, zero, frames, &info, &o, &errs[k], &rc);
        if (sts[k] == C3D_OK && rc == CLI_OK)
            sts[k] = probe_plate(file, plate, &o, &info, &errs[k]);
        if (sts[k] == C3D_OK && rc == CLI_OK) {
            set->index[set->count] = (uint32_t)plate;
            set->options[set->count++] = o;
        }
    }
    /* none left: one error line with every reason; else a warning each */
    if (rc == CLI_OK && set->count == 0 && w->count > 0) rc = none_usable(path, w, errs, sts);
    for (k = 0; k < w->count && rc == CLI_OK; k++)
        if (sts[k] != C3D_OK && skipped++ < SKIPPED_PLATES_SHOWN) {
            char param[80];
            rc = cli_plate_warning(path, "plate %" PRIu32 " skipped: %s%s", w->index[k] + 1u,
                                   reason(&errs[k], sts[k]),
                                   param_suffix(&errs[k], param, sizeof param));
        }
    if (rc == CLI_OK && skipped > SKIPPED_PLATES_SHOWN)
        rc = cli_plate_warning(path, "%zu more plates skipped (c3dtool info lists them)",
                               skipped - SKIPPED_PLATES_SHOWN);
    free(errs);
    free(sts);
    free(all.index);
    if (rc != CLI_OK) cli_plate_set_free(set);
    return rc;
}

void cli_plate_set_free(cli_plate_set *set)
{
    free(set->index);
    free(set->options);
    memset(set, 0, sizeof *set);
}
