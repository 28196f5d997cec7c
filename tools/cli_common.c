/* Argument parsing, error lines and selections shared by all commands. */
#define _POSIX_C_SOURCE 200809L /* flockfile: error lines whole under --jobs */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static const char cli_flag_given[] = "";

const char cli_reading_help[] =
    "\n"
    "Options of every command that reads a C3D file:\n"
    "  --strict            a file the library had to repair (truncated data,\n"
    "                      missing parameters, generated labels, ...: the\n"
    "                      diagnostics c3dtool info lists) is an error:\n"
    "                      status 1, nothing written, OUT left as it was.\n"
    "  --no-warnings       no warning line on stderr for such a file (by\n"
    "                      default one line per file: c3dtool: FILE: warning:\n"
    "                      N repairs: ... (c3dtool info FILE lists them)).\n"
    "  --time capture|trial  the time base of every output, events included:\n"
    "                      capture (default): frame n at (n - 1) /\n"
    "                      point_rate, the base of EVENT:TIMES, so an event\n"
    "                      time finds its row; trial: seconds from the\n"
    "                      file's first frame.\n";

/* --strict, --no-warnings, --time: the options of every reading command.
 * Returns 1 when arg[0..name_len) is one of them (handled, *i moved past a
 * separate value), 0 when not, or CLI_USAGE + 2 after a usage error. */
static int reading_option(const cli_command *command, int argc, char **argv, int *i,
                          size_t name_len, const char *eq, cli_reading *r)
{
    const char *arg = argv[*i], *value;
    if (command->no_input) return 0;
    if ((name_len == 8 && strncmp(arg, "--strict", 8) == 0) ||
        (name_len == 13 && strncmp(arg, "--no-warnings", 13) == 0)) {
        if (eq) {
            cli_usage_error("option '%.*s' takes no value", (int)name_len, arg);
            return CLI_USAGE + 2;
        }
        if (arg[2] == 's')
            r->strict = 1;
        else
            r->no_warnings = 1;
        return 1;
    }
    if (!(name_len == 6 && strncmp(arg, "--time", 6) == 0)) return 0;
    if (eq) {
        value = eq + 1;
    } else if (*i + 1 < argc) {
        value = argv[++*i];
    } else {
        cli_usage_error("option '--time' needs a value");
        return CLI_USAGE + 2;
    }
    if (strcmp(value, "trial") == 0) {
        r->time_base = C3D_TIME_TRIAL;
    } else if (strcmp(value, "capture") == 0) {
        r->time_base = C3D_TIME_CAPTURE;
    } else {
        cli_usage_error("--time must be capture or trial, not '%s'", value);
        return CLI_USAGE + 2;
    }
    return 1;
}

const char *cli_value(const cli_parsed *args, const char *name)
{
    size_t i;
    for (i = 0; i < args->command->noptions; i++)
        if (strcmp(args->command->options[i].name, name) == 0) return args->values[i];
    return NULL;
}

/* Finds the option whose name is the text before '=' (or all of arg). */
static long find_option(const cli_command *command, const char *arg, size_t name_len)
{
    size_t i;
    for (i = 0; i < command->noptions; i++) {
        const char *name = command->options[i].name;
        if (strlen(name) == name_len && strncmp(name, arg, name_len) == 0) return (long)i;
    }
    return -1;
}

size_t cli_count(const cli_parsed *args, const char *name)
{
    size_t i, n = 0;
    for (i = 0; i < args->noccurrences; i++)
        if (strcmp(args->command->options[args->occurrences[i].option].name, name) == 0) n++;
    return n;
}

const char *cli_value_at(const cli_parsed *args, const char *name, size_t k)
{
    size_t i;
    for (i = 0; i < args->noccurrences; i++)
        if (strcmp(args->command->options[args->occurrences[i].option].name, name) == 0 && k-- == 0)
            return args->occurrences[i].value;
    return NULL;
}

void cli_parsed_free(cli_parsed *args)
{
    free(args->positional);
    free(args->occurrences);
    args->positional = NULL;
    args->occurrences = NULL;
    args->npositional = args->noccurrences = 0;
}

static int parse_failed(cli_parsed *out, int rc)
{
    cli_parsed_free(out);
    return rc;
}

int cli_parse(const cli_command *command, int argc, char **argv, int first, cli_parsed *out,
              int *help)
{
    int i, options_done = 0;
    size_t room = argc > first ? (size_t)(argc - first) : 0u;

    memset(out, 0, sizeof *out);
    out->command = command;
    *help = 0;
    out->positional = malloc((room + 1u) * sizeof *out->positional);
    out->occurrences = malloc((room + 1u) * sizeof *out->occurrences);
    if (out->positional == NULL || out->occurrences == NULL) {
        cli_parsed_free(out);
        cli_usage_error("out of memory");
        return CLI_FAIL;
    }
    for (i = first; i < argc; i++) {
        const char *arg = argv[i];
        if (!options_done && strcmp(arg, "--") == 0) {
            options_done = 1;
        } else if (!options_done && strcmp(arg, "--help") == 0) {
            *help = 1;
        } else if (!options_done && arg[0] == '-' && arg[1] != '\0') {
            const char *eq = strchr(arg, '=');
            size_t name_len = eq ? (size_t)(eq - arg) : strlen(arg);
            long k = find_option(command, arg, name_len);
            int common =
                k < 0 ? reading_option(command, argc, argv, &i, name_len, eq, &out->reading) : 0;
            if (common == 1) continue;
            if (common != 0) return parse_failed(out, CLI_USAGE);
            if (k < 0)
                return parse_failed(
                    out, cli_usage_error("unknown option '%.*s' for %s (try 'c3dtool %s --help')",
                                         (int)name_len, arg, command->name, command->name));
            if (command->options[k].takes_value) {
                if (eq) {
                    out->values[k] = eq + 1;
                } else if (i + 1 < argc) {
                    out->values[k] = argv[++i];
                } else {
                    return parse_failed(out, cli_usage_error("option '%s' needs a value", arg));
                }
            } else {
                if (eq)
                    return parse_failed(
                        out, cli_usage_error("option '%.*s' takes no value", (int)name_len, arg));
                out->values[k] = cli_flag_given;
            }
            out->occurrences[out->noccurrences].option = (size_t)k;
            out->occurrences[out->noccurrences].value = out->values[k];
            out->noccurrences++;
        } else {
            if (out->npositional >= command->max_positional) {
                if (*help) continue;
                return parse_failed(
                    out, cli_usage_error("unexpected argument '%s' for %s", arg, command->name));
            }
            out->positional[out->npositional++] = arg;
        }
    }
    if (!*help && out->npositional < command->npositional)
        return parse_failed(out, cli_usage_error("missing %s for %s (try 'c3dtool %s --help')",
                                                 out->npositional == 0 ? "FILE" : "argument",
                                                 command->name, command->name));
    return CLI_OK;
}

static void put_formatted(const char *fmt, va_list ap)
{
    char buf[1024];
    vsnprintf(buf, sizeof buf, fmt, ap);
    text_one_line(stderr, buf);
}

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    flockfile(stderr);
    fputs("c3dtool: ", stderr);
    va_start(ap, fmt);
    put_formatted(fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    funlockfile(stderr);
    return CLI_USAGE;
}

int cli_file_error(const char *path, uint64_t offset, const char *fmt, ...)
{
    va_list ap;
    flockfile(stderr);
    fputs("c3dtool: ", stderr);
    text_one_line(stderr, path);
    fputs(": ", stderr);
    va_start(ap, fmt);
    put_formatted(fmt, ap);
    va_end(ap);
    fprintf(stderr, " (offset %llu)\n", (unsigned long long)offset);
    funlockfile(stderr);
    return CLI_FAIL;
}

int cli_error(const char *path, const char *fmt, ...)
{
    va_list ap;
    flockfile(stderr);
    fputs("c3dtool: ", stderr);
    text_one_line(stderr, path);
    fputs(": ", stderr);
    va_start(ap, fmt);
    put_formatted(fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    funlockfile(stderr);
    return CLI_FAIL;
}

int cli_open(const cli_reading *reading, const char *path, unsigned flags, c3d_file **out)
{
    return cli_open_with(reading, path, flags, NULL, out);
}

int cli_open_error(const char *path, c3d_status st, const c3d_error *err)
{
    if (st == C3D_ERR_IO && err->sys_errno != 0)
        return cli_error(path, "cannot open: %s", strerror(err->sys_errno));
    return cli_status_error(path, err->offset, "", st, err);
}

int cli_open_with(const cli_reading *reading, const char *path, unsigned flags,
                  const c3d_allocator *alloc, c3d_file **out)
{
    c3d_open_options options;
    c3d_error err;
    c3d_status st;

    memset(&options, 0, sizeof options);
    options.size = sizeof options;
    memset(&err, 0, sizeof err);
    options.flags = flags;
    options.allocator = alloc;
    *out = NULL;
    st = c3d_open_path(out, path, &options, &err);
    if (st == C3D_OK && *out != NULL) return cli_opened(reading, path, out);
    *out = NULL;
    return cli_open_error(path, st, &err);
}

int cli_open_info(const cli_reading *reading, const char *path, unsigned flags, c3d_file **out,
                  c3d_info *info)
{
    c3d_status st;
    if (cli_open(reading, path, flags, out) != CLI_OK) return CLI_FAIL;
    st = c3d_file_info(*out, info);
    if (st != C3D_OK) {
        c3d_close(*out);
        *out = NULL;
        return cli_file_error(path, 0, "%s", c3d_strerror(st));
    }
    return CLI_OK;
}

c3d_time_base cli_time_base(const cli_reading *reading)
{
    return reading != NULL ? reading->time_base : C3D_TIME_CAPTURE;
}

double cli_time_origin(const cli_reading *reading, const c3d_file *file)
{
    return c3d_time_origin(file, cli_time_base(reading));
}

double cli_row_time(double origin, uint64_t row, double rate)
{
    return rate > 0.0 && isfinite(rate) ? origin + (double)row / rate : NAN;
}

int cli_strict(const cli_reading *reading)
{
    return reading != NULL && reading->strict;
}

/* "c3dtool: FILE: warning: MESSAGE" (the text already formatted). */
static void warning_line(const char *path, const char *message)
{
    flockfile(stderr);
    fputs("c3dtool: ", stderr);
    text_one_line(stderr, path);
    fputs(": warning: ", stderr);
    text_one_line(stderr, message);
    fputc('\n', stderr);
    funlockfile(stderr);
}

static int warn_or_refuse(const cli_reading *reading, const char *path, uint64_t offset,
                          const char *message)
{
    if (cli_strict(reading)) return cli_file_error(path, offset, "refused (--strict): %s", message);
    if (reading == NULL || !reading->no_warnings) warning_line(path, message);
    return CLI_OK;
}

int cli_warning(const cli_reading *reading, const char *path, uint64_t offset, const char *fmt, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    return warn_or_refuse(reading, path, offset, buf);
}

int cli_opened(const cli_reading *reading, const char *path, c3d_file **file)
{
    size_t n = c3d_diagnostic_count(*file);
    c3d_diagnostic d;
    int rc;

    if (n == 0 || c3d_diagnostic_at(*file, c3d_diagnostic_principal(*file), &d) != C3D_OK)
        return CLI_OK;
    rc = cli_warning(reading, path, d.offset, "%zu repair%s: %s (c3dtool info %s lists them)", n,
                     n == 1 ? "" : "s", d.message, path);
    if (rc != CLI_OK) {
        c3d_close(*file);
        *file = NULL;
    }
    return rc;
}

int cli_layout(const char *value, int *wide)
{
    if (value == NULL || strcmp(value, "wide") == 0)
        *wide = 1;
    else if (strcmp(value, "long") == 0)
        *wide = 0;
    else
        return cli_usage_error("--layout must be wide or long, not '%s'", value);
    return CLI_OK;
}

uint64_t cli_param_section_offset(const c3d_file *file)
{
    const c3d_header *h = c3d_file_header(file);
    if (h == NULL || h->parameter_block == 0) return 0;
    return (uint64_t)(h->parameter_block - 1u) * 512u;
}

int cli_parse_u64(const char *s, size_t len, uint64_t *out)
{
    uint64_t v = 0;
    size_t i;
    if (len == 0) return -1;
    for (i = 0; i < len; i++) {
        unsigned d;
        if (s[i] < '0' || s[i] > '9') return -1;
        d = (unsigned)(s[i] - '0');
        if (v > (UINT64_MAX - d) / 10u) return -1;
        v = v * 10u + d;
    }
    *out = v;
    return 0;
}

static int select_all(const char *path, uint32_t total, cli_selection *out)
{
    uint32_t i;
    out->count = 0;
    out->index = malloc(((size_t)total + 1u) * sizeof *out->index);
    if (out->index == NULL) return cli_file_error(path, 0, "out of memory");
    for (i = 0; i < total; i++) out->index[i] = i;
    out->count = total;
    return 0;
}

void cli_selection_free(cli_selection *sel)
{
    free(sel->index);
    sel->index = NULL;
    sel->count = 0;
}

int cli_select(const c3d_file *file, const char *path, const char *list, uint32_t total,
               const char *kind, long (*lookup)(const c3d_file *, const char *),
               const char *labels_param, cli_selection *out)
{
    size_t tokens = 1, len, pos = 0;
    const char *p;
    char *token;

    (void)labels_param;
    out->index = NULL;
    out->count = 0;
    if (list == NULL) return select_all(path, total, out);
    len = strlen(list);
    for (p = list; *p; p++)
        if (*p == ',') tokens++;
    out->index = malloc(tokens * sizeof *out->index);
    token = malloc(len + 1u);
    if (out->index == NULL || token == NULL) {
        free(token);
        cli_selection_free(out);
        return cli_file_error(path, 0, "out of memory");
    }
    while (pos <= len) {
        size_t end = pos, n;
        long found;
        uint64_t number;
        while (end < len && list[end] != ',') end++;
        n = end - pos;
        memcpy(token, list + pos, n);
        token[n] = '\0';
        if (n == 0) {
            free(token);
            cli_selection_free(out);
            return cli_usage_error("empty %s name in '%s'", kind, list);
        }
        found = lookup(file, token);
        if (found < 0 && cli_parse_u64(token, n, &number) == 0 && number >= 1 && number <= total)
            found = (long)(number - 1u);
        if (found < 0 || (uint64_t)found >= total) {
            int rc = cli_no_label(file, path, kind, token);
            free(token);
            cli_selection_free(out);
            return rc;
        }
        out->index[out->count++] = (uint32_t)found;
        pos = end + 1u;
    }
    free(token);
    return 0;
}

/* ---- names that are not there: the closest valid ones ------------------ */

static char upper_ascii(char c)
{
    return c >= 'a' && c <= 'z' ? (char)(c - 'a' + 'A') : c;
}

#define CLI_NAME_MAX 255u

/* Case-insensitive edit distance (insert, delete, replace: one each) of a
 * and b, or CLI_NAME_MAX + 1 when either is longer than CLI_NAME_MAX. */
static size_t edit_distance(const char *a, const char *b)
{
    size_t row[CLI_NAME_MAX + 1u], la = strlen(a), lb = strlen(b), i, j;
    if (la > CLI_NAME_MAX || lb > CLI_NAME_MAX) return CLI_NAME_MAX + 1u;
    for (j = 0; j <= lb; j++) row[j] = j;
    for (i = 1; i <= la; i++) {
        size_t diagonal = row[0];
        row[0] = i;
        for (j = 1; j <= lb; j++) {
            size_t above = row[j];
            size_t best = diagonal + (upper_ascii(a[i - 1]) == upper_ascii(b[j - 1]) ? 0u : 1u);
            if (above + 1u < best) best = above + 1u;
            if (row[j - 1] + 1u < best) best = row[j - 1] + 1u;
            row[j] = best;
            diagonal = above;
        }
    }
    return row[lb];
}

void cli_suggest(const char *name, size_t n, const char *(*name_at)(const void *, size_t),
                 const void *ctx, char *out, size_t cap)
{
    /* a typo, not another name: 1 edit in a short name, 2 in a longer one */
    size_t limit = strlen(name) <= 4 ? 1u : 2u, best = limit + 1u, i, found = 0, len = 0;
    char picked[3][CLI_NAME_MAX + 1u]; /* copies: name_at may reuse its buffer */
    out[0] = '\0';
    for (i = 0; i < n; i++) {
        const char *candidate = name_at(ctx, i);
        size_t d = candidate ? edit_distance(name, candidate) : CLI_NAME_MAX + 1u;
        size_t k;
        int seen = 0;
        if (d > best) continue;
        if (d < best) {
            best = d;
            found = 0;
        }
        for (k = 0; k < found; k++) seen |= cli_strcaseeq(picked[k], candidate);
        if (!seen && found < 3) snprintf(picked[found++], sizeof picked[0], "%s", candidate);
    }
    if (best > limit || found == 0 || cap < 32) return;
    for (i = 0; i < found; i++) {
        int w = snprintf(out + len, cap - len, "%s%s",
                         i == 0           ? "; did you mean "
                         : i + 1 == found ? " or "
                                          : ", ",
                         picked[i]);
        if (w < 0 || (size_t)w >= cap - len - 1u) {
            out[0] = '\0';
            return;
        }
        len += (size_t)w;
    }
    out[len++] = '?';
    out[len] = '\0';
}

static const char *point_name_at(const void *file, size_t i)
{
    return c3d_point_label(file, i);
}

static const char *channel_name_at(const void *file, size_t i)
{
    return c3d_analog_label(file, i);
}

int cli_no_label(const c3d_file *file, const char *path, const char *kind, const char *name)
{
    char hint[CLI_HINT_MAX];
    c3d_info info;
    int points = strcmp(kind, "point") == 0;
    if (c3d_file_info(file, &info) != C3D_OK) memset(&info, 0, sizeof info);
    cli_suggest(name, points ? info.points : info.analog_channels,
                points ? point_name_at : channel_name_at, file, hint, sizeof hint);
    return cli_error(path, "no %s '%s'%s", kind, name, hint);
}

int cli_no_frame(const char *path, const char *range, const char *what, uint64_t first,
                 uint64_t count)
{
    if (count == 0) return cli_error(path, "no %s to write: the file holds none", what);
    return cli_error(path, "no %s in %s: the file holds %ss %llu to %llu", what,
                     range ? range : "the selection", what, (unsigned long long)first,
                     (unsigned long long)(first + count - 1u));
}

int cli_parse_frames(const char *s, uint64_t *lo, uint64_t *hi)
{
    const char *colon = strchr(s, ':');
    *lo = 0;
    *hi = UINT64_MAX;
    if (colon == NULL) {
        if (cli_parse_u64(s, strlen(s), lo) != 0) return -1;
        *hi = *lo;
        return 0;
    }
    if (colon != s && cli_parse_u64(s, (size_t)(colon - s), lo) != 0) return -1;
    if (colon[1] != '\0' && cli_parse_u64(colon + 1, strlen(colon + 1), hi) != 0) return -1;
    if (colon == s && colon[1] == '\0') return -1; /* ":" alone is most likely a mistake */
    return *lo <= *hi ? 0 : -1;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t';
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

int cli_parse_number(const char *s, size_t len, double *out, int *integer)
{
    size_t b = 0, e = len, i, digits = 0;
    char buf[128];
    char *end;
    double v;

    while (b < e && is_blank(s[b])) b++;
    while (e > b && is_blank(s[e - 1])) e--;
    if (e - b == 0 || e - b >= sizeof buf) return -1;
    i = b;
    *integer = 1;
    if (s[i] == '+' || s[i] == '-') i++;
    while (i < e && is_digit(s[i])) {
        i++;
        digits++;
    }
    if (i < e && s[i] == '.') {
        *integer = 0;
        i++;
        while (i < e && is_digit(s[i])) {
            i++;
            digits++;
        }
    }
    if (digits == 0) return -1;
    if (i < e && (s[i] == 'e' || s[i] == 'E')) {
        size_t exp_digits = 0;
        *integer = 0;
        i++;
        if (i < e && (s[i] == '+' || s[i] == '-')) i++;
        while (i < e && is_digit(s[i])) {
            i++;
            exp_digits++;
        }
        if (exp_digits == 0) return -1;
    }
    if (i != e) return -1;
    memcpy(buf, s + b, e - b);
    buf[e - b] = '\0';
    v = strtod(buf, &end);
    if (*end != '\0' || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

int cli_parse_storage(const char *value, c3d_storage *out)
{
    if (strcmp(value, "int") == 0 || strcmp(value, "integer") == 0)
        *out = C3D_STORAGE_INT;
    else if (strcmp(value, "float") == 0)
        *out = C3D_STORAGE_FLOAT;
    else
        return cli_usage_error("--storage must be int (or integer, as info says) or float, "
                               "not '%s'",
                               value);
    return CLI_OK;
}

int cli_strcaseeq(const char *a, const char *b)
{
    for (;; a++, b++) {
        char x = *a, y = *b;
        if (x >= 'a' && x <= 'z') x = (char)(x - 'a' + 'A');
        if (y >= 'a' && y <= 'z') y = (char)(y - 'a' + 'A');
        if (x != y) return 0;
        if (x == '\0') return 1;
    }
}

int cli_status_error(const char *path, uint64_t offset, const char *prefix, c3d_status st,
                     const c3d_error *err)
{
    const char *message = err->message ? err->message : c3d_strerror(st);
    if (err->param[0] != '\0')
        return cli_file_error(path, offset, "%s%s [%.*s]", prefix, message, (int)sizeof err->param,
                              err->param);
    return cli_file_error(path, offset, "%s%s", prefix, message);
}

int cli_save_error(const char *path, c3d_status st, const c3d_error *err)
{
    if (st == C3D_ERR_LINKED)
        return cli_file_error(path, 0,
                              "cannot write: %s (--break-links "
                              "replaces it, the other names keep the old "
                              "contents)",
                              c3d_strerror(st));
    return cli_status_error(path, err->offset, "cannot write: ", st, err);
}

static int64_t write_stdout(void *ctx, const void *buf, size_t n)
{
    (void)ctx;
    n = fwrite(buf, 1, n, stdout);
    return n > 0 ? (int64_t)n : -1;
}

int cli_save(const c3d_file *file, const char *path, const c3d_save_options *options)
{
    c3d_error err;
    c3d_status st;

    memset(&err, 0, sizeof err);
    if (strcmp(path, "-") == 0) { /* standard output, written straight */
        c3d_writer w;
        w.write = write_stdout;
        w.ctx = NULL;
        st = c3d_save_io(file, &w, options, &err);
    } else {
        st = c3d_save_path(file, path, options, &err);
    }
    if (st == C3D_OK) return CLI_OK;
    return cli_save_error(path, st, &err);
}

int cli_edit_error(const char *path, uint64_t offset, c3d_status st, const char *what)
{
    return cli_file_error(path, offset, "cannot %s: %s", what, c3d_strerror(st));
}

uint64_t cli_param_offset(const c3d_file *file, const char *name)
{
    const c3d_param *p = c3d_find_param(file, name);
    return p ? c3d_param_offset(p) : cli_param_section_offset(file);
}
