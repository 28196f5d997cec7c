/* c3dtool params / get: the parameter section as stored. */
#include "cli.h"

#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

static const char params_help[] =
    "Usage: c3dtool params FILE... [--json] [--jobs N] [--quiet]\n"
    "\n"
    "List every group and parameter in file order.  Text form, one line each:\n"
    "  GROUP group locked|unlocked \"DESCRIPTION\"\n"
    "  GROUP:PARAM TYPE (DIMS) locked|unlocked \"DESCRIPTION\" = V1, V2, ...\n"
    "TYPE is char, byte, int16 or float; strings are quoted and trimmed;\n"
    "numbers are the shortest text that reads back to the same float.  A\n"
    "parameter whose group id matches no group is named #ID:PARAM.\n"
    "\n"
    "  --json   {\"groups\": [...], \"parameters\": [...]}, in file order;\n"
    "           a group has name, id, locked, description, offset; a\n"
    "           parameter name, group, parameter, group_id, type,\n"
    "           dimensions, locked, description, offset, values.  Bytes\n"
    "           that are not UTF-8 are read as Latin-1 and written as\n"
    "           \\u00XX.\n"
    "  --jobs N  with several files, read N at a time (the output keeps\n"
    "            the files' order).\n"
    "  --quiet   no progress bar (one is shown on stderr over several files\n"
    "            when stderr is a terminal).\n"
    "With several files each file's text starts with a line 'file: PATH';\n"
    "with --json each file is one line, {\"file\": PATH, \"groups\": [...],\n"
    "\"parameters\": [...]}.  The exit status is 1 if any file could not be\n"
    "read.\n";

static const char get_help[] =
    "Usage: c3dtool get FILE GROUP:PARAM\n"
    "\n"
    "Print the value(s) of one parameter, one per line: strings trimmed,\n"
    "numbers in their shortest form.  The name is matched\n"
    "case-insensitively.  An unknown parameter is an error (status 1).\n";

static const cli_option params_options[] = {{"--json", 0}, {"--jobs", 1}, {"--quiet", 0}};

/* "GROUP:PARAM", or "#ID:PARAM" for an orphan parameter. */
static void print_param_name(FILE *out, const c3d_param *p, int json)
{
    char name[300];
    const char *group = c3d_param_group_name(p);
    if (group[0] != '\0')
        snprintf(name, sizeof name, "%s:%s", group, c3d_param_name(p));
    else
        snprintf(name, sizeof name, "#%d:%s", c3d_param_group_id(p), c3d_param_name(p));
    if (json)
        json_string(out, name);
    else
        text_one_line(out, name);
}

/* Writes value i of p; style 0 text, 1 JSON, 2 bare (for get). */
static void print_value(FILE *out, const c3d_param *p, size_t i, int style)
{
    if (c3d_param_type(p) == C3D_TYPE_CHAR) {
        const char *s = c3d_param_string(p, i);
        if (style == 1)
            json_string(out, s);
        else if (style == 0)
            text_quoted(out, s);
        else
            text_one_line(out, s);
    } else {
        double v = 0.0;
        if (c3d_param_double(p, i, &v) != C3D_OK) v = 0.0;
        if (style == 1)
            json_number(out, v);
        else
            text_number(out, v);
    }
}

static void print_dims(FILE *out, const c3d_param *p, char open, char close)
{
    int d, n = c3d_param_ndims(p);
    fputc(open, out);
    for (d = 0; d < n; d++) fprintf(out, "%s%d", d ? "," : "", c3d_param_dim(p, d));
    fputc(close, out);
}

static void text_group(FILE *out, const c3d_group *g)
{
    text_one_line(out, c3d_group_name(g));
    fprintf(out, " group %s ", c3d_group_locked(g) ? "locked" : "unlocked");
    text_quoted(out, c3d_group_description(g));
    fputc('\n', out);
}

static void text_param(FILE *out, const c3d_param *p)
{
    size_t i, n = c3d_param_elements(p);
    print_param_name(out, p, 0);
    fprintf(out, " %s ", c3d_type_name(c3d_param_type(p)));
    print_dims(out, p, '(', ')');
    fprintf(out, " %s ", c3d_param_locked(p) ? "locked" : "unlocked");
    text_quoted(out, c3d_param_description(p));
    fputs(" =", out);
    for (i = 0; i < n; i++) {
        fputs(i ? ", " : " ", out);
        print_value(out, p, i, 0);
    }
    fputc('\n', out);
}

/* Groups and parameters interleaved by file offset (both lists are in
 * file order already). */
static void print_text(FILE *out, const c3d_file *file)
{
    size_t ng = c3d_group_count(file), np = c3d_param_count(file);
    size_t gi = 0, pi = 0;
    while (gi < ng || pi < np) {
        const c3d_group *g = gi < ng ? c3d_group_at(file, gi) : NULL;
        const c3d_param *p = pi < np ? c3d_param_at(file, pi) : NULL;
        if (g != NULL && (p == NULL || c3d_group_offset(g) <= c3d_param_offset(p))) {
            text_group(out, g);
            gi++;
        } else if (p != NULL) {
            text_param(out, p);
            pi++;
        } else {
            break;
        }
    }
}

static void json_group(FILE *out, const c3d_group *g)
{
    fputs("{\"name\":", out);
    json_string(out, c3d_group_name(g));
    fprintf(out, ",\"id\":%d,\"locked\":%s,\"description\":", c3d_group_id(g),
            c3d_group_locked(g) ? "true" : "false");
    json_string(out, c3d_group_description(g));
    fprintf(out, ",\"offset\":%" PRIu64 "}", c3d_group_offset(g));
}

static void json_param(FILE *out, const c3d_param *p)
{
    size_t i, n = c3d_param_elements(p);
    fputs("{\"name\":", out);
    print_param_name(out, p, 1);
    fputs(",\"group\":", out);
    json_string(out, c3d_param_group_name(p));
    fputs(",\"parameter\":", out);
    json_string(out, c3d_param_name(p));
    fprintf(out, ",\"group_id\":%d,\"type\":\"%s\",\"dimensions\":", c3d_param_group_id(p),
            c3d_type_name(c3d_param_type(p)));
    print_dims(out, p, '[', ']');
    fprintf(out, ",\"locked\":%s,\"description\":", c3d_param_locked(p) ? "true" : "false");
    json_string(out, c3d_param_description(p));
    fprintf(out, ",\"offset\":%" PRIu64 ",\"values\":[", c3d_param_offset(p));
    for (i = 0; i < n; i++) {
        if (i) fputc(',', out);
        print_value(out, p, i, 1);
    }
    fputs("]}", out);
}

/* The object; with path (several files) on one line, "file" first. */
static void print_json(FILE *out, const c3d_file *file, const char *path)
{
    size_t i, ng = c3d_group_count(file), np = c3d_param_count(file);
    const char *first = path ? "" : "\n", *next = path ? "," : ",\n";
    fputc('{', out);
    if (path != NULL) {
        fputs("\"file\":", out);
        json_string(out, path);
        fputc(',', out);
    }
    fputs("\"groups\":[", out);
    for (i = 0; i < ng; i++) {
        fputs(i ? next : first, out);
        json_group(out, c3d_group_at(file, i));
    }
    fputs(path ? "],\"parameters\":[" : "],\n\"parameters\":[", out);
    for (i = 0; i < np; i++) {
        fputs(i ? next : first, out);
        json_param(out, c3d_param_at(file, i));
    }
    fputs("]}\n", out);
}

static int params_file(const char *path, FILE *out, void *vctx)
{
    const cli_batch *ctx = vctx;
    c3d_file *file;
    if (cli_open(ctx->reading, path, C3D_OPEN_PARAMS_ONLY, &file) != CLI_OK) return CLI_FAIL;
    if (ctx->json) {
        print_json(out, file, ctx->several ? path : NULL);
    } else {
        if (ctx->several) cli_file_heading(out, path);
        print_text(out, file);
    }
    c3d_close(file);
    return CLI_OK;
}

static int run_params(const cli_parsed *args, FILE *out)
{
    return cli_each_file(args, params_file, out, "params", 0);
}

/* "GROUP:PARAM" of parameter i, into the caller's buffer (one at a time). */
typedef struct param_names {
    const c3d_file *file;
    char buf[300];
} param_names;

static const char *param_name_at(const void *vctx, size_t i)
{
    param_names *ctx = (param_names *)(uintptr_t)vctx;
    const c3d_param *p = c3d_param_at(ctx->file, i);
    if (p == NULL) return NULL;
    snprintf(ctx->buf, sizeof ctx->buf, "%s:%s", c3d_param_group_name(p), c3d_param_name(p));
    return ctx->buf;
}

/* "no parameter NAME; did you mean POINT:RATE?" (no offset: a name is no
 * place in the file). */
static int no_parameter(const c3d_file *file, const char *path, const char *name)
{
    param_names names;
    char hint[CLI_HINT_MAX];
    memset(&names, 0, sizeof names);
    names.file = file;
    cli_suggest(name, c3d_param_count(file), param_name_at, &names, hint, sizeof hint);
    return cli_error(path, "no parameter %s%s", name, hint);
}

static int run_get(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0], *name = args->positional[1];
    c3d_file *file;
    const c3d_param *p;
    size_t i, n;

    if (strchr(name, ':') == NULL)
        return cli_usage_error("'%s' is not of the form GROUP:PARAM", name);
    if (cli_open(&args->reading, path, C3D_OPEN_PARAMS_ONLY, &file) != CLI_OK) return CLI_FAIL;
    p = c3d_find_param(file, name);
    if (p == NULL) {
        int rc = no_parameter(file, path, name);
        c3d_close(file);
        return rc;
    }
    n = c3d_param_elements(p);
    for (i = 0; i < n; i++) {
        print_value(out, p, i, 2);
        fputc('\n', out);
    }
    c3d_close(file);
    return CLI_OK;
}

const cli_command cmd_params = {"params",
                                "every group and parameter in file order",
                                params_help,
                                params_options,
                                sizeof params_options / sizeof params_options[0],
                                1,
                                CLI_UNLIMITED,
                                run_params};

const cli_command cmd_get = {
    "get", "the value(s) of one parameter, one per line", get_help, NULL, 0, 2, 2, run_get};
