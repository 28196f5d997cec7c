/* c3dtool audit: the library's audit of the analog scaling (c3d_audit). */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char audit_help[] =
    "Usage: c3dtool audit FILE... [--json] [--jobs N] [--quiet]\n"
    "\n"
    "Audit the analog scaling of FILE (c3d_audit): pre-scaled data,\n"
    "quantisation grids, recoverable raw counts, known GEN_SCALE values,\n"
    "implausible factors, ANALOG:BITS missing or exceeded, unsigned offsets,\n"
    "offsets out of range, clipping, dead and ghost channels, SCALE 0,\n"
    "non-finite values, short SCALE/OFFSET lists.\n"
    "Findings about the whole file come first, then those of each channel\n"
    "in channel order:\n"
    "  file:\n"
    "    CODE: message\n"
    "  channel N \"LABEL\":\n"
    "    CODE: message\n"
    "N counts from 1.  A file without findings prints 'no findings'.\n"
    "Findings are not errors: the status is 0 whenever FILE can be read.\n"
    "\n"
    "  --json   a JSON list of objects {\"channel\": N or null, \"code\":\n"
    "           \"CODE\", \"message\": \"...\", NAME: number, ...}, one per\n"
    "           finding, in the same order; NAME are the finding's values\n"
    "           (e.g. \"samples\", \"step\"), non-finite numbers null.\n"
    "  --jobs N  with several files, read N at a time (the output keeps\n"
    "            the files' order).\n"
    "  --quiet   no progress bar (one is shown on stderr over several files\n"
    "            when stderr is a terminal).\n"
    "With several files each file's text starts with a line 'file: PATH';\n"
    "with --json each file is one line, {\"file\": PATH, \"findings\": [...]}.\n"
    "The exit status is 1 if any file could not be read.\n";

static const cli_option audit_options[] = {{"--json", 0}, {"--jobs", 1}, {"--quiet", 0}};

/* Sort key: file-level findings (-1) first, then by channel; the library's
 * order is kept among equal keys. */
typedef struct ordered {
    const c3d_finding *finding;
    size_t position;
} ordered;

static int compare_findings(const void *a, const void *b)
{
    const ordered *x = a, *y = b;
    if (x->finding->channel != y->finding->channel)
        return x->finding->channel < y->finding->channel ? -1 : 1;
    return x->position < y->position ? -1 : x->position > y->position;
}

static int reserved_key(const char *name)
{
    return strcmp(name, "channel") == 0 || strcmp(name, "code") == 0 ||
           strcmp(name, "message") == 0;
}

/* The list; with path (several files) on one line as {"file", "findings"}. */
static void print_json(FILE *out, const ordered *list, size_t n, const char *path)
{
    size_t i, k;
    if (path != NULL) {
        fputs("{\"file\":", out);
        json_string(out, path);
        fputs(",\"findings\":", out);
    }
    fputc('[', out);
    for (i = 0; i < n; i++) {
        const c3d_finding *x = list[i].finding;
        if (path != NULL)
            fputs(i ? "," : "", out);
        else
            fputs(i ? ",\n" : "\n", out);
        fputs("{\"channel\":", out);
        if (x->channel < 0)
            fputs("null", out);
        else
            fprintf(out, "%ld", x->channel + 1);
        fputs(",\"code\":", out);
        json_string(out, c3d_audit_name(x->code));
        fputs(",\"message\":", out);
        json_string(out, x->message);
        for (k = 0; k < x->nvalues && k < C3D_AUDIT_MAX_VALUES; k++) {
            if (x->value_names[k] == NULL || reserved_key(x->value_names[k])) continue;
            fputc(',', out);
            json_string(out, x->value_names[k]);
            fputc(':', out);
            json_number(out, x->values[k]);
        }
        fputc('}', out);
    }
    if (path != NULL)
        fputs("]}\n", out);
    else
        fputs(n ? "\n]\n" : "]\n", out);
}

static void print_text(FILE *out, const c3d_file *file, const ordered *list, size_t n)
{
    size_t i;
    long group = -2;
    if (n == 0) {
        fputs("no findings\n", out);
        return;
    }
    for (i = 0; i < n; i++) {
        const c3d_finding *x = list[i].finding;
        if (x->channel != group) {
            group = x->channel;
            if (group < 0) {
                fputs("file:\n", out);
            } else {
                fprintf(out, "channel %ld ", group + 1);
                text_quoted(out, c3d_analog_label(file, (size_t)group));
                fputs(":\n", out);
            }
        }
        fprintf(out, "  %s: ", c3d_audit_name(x->code));
        text_one_line(out, x->message);
        fputc('\n', out);
    }
}

static int audit_file(const char *path, FILE *out, void *vctx)
{
    const cli_batch *ctx = vctx;
    c3d_file *file;
    c3d_finding *findings = NULL;
    ordered *list;
    size_t n = 0, i;
    c3d_status st;

    if (cli_open_with(ctx->reading, path, 0, c3d_pool_allocator(ctx->pool), &file) != CLI_OK)
        return CLI_FAIL;
    st = c3d_audit(file, &findings, &n);
    if (st != C3D_OK) {
        c3d_close(file);
        return cli_file_error(path, 0, "cannot audit: %s", c3d_strerror(st));
    }
    list = malloc((n ? n : 1u) * sizeof *list);
    if (list == NULL) {
        c3d_free(findings);
        c3d_close(file);
        return cli_file_error(path, 0, "out of memory");
    }
    for (i = 0; i < n; i++) {
        list[i].finding = &findings[i];
        list[i].position = i;
    }
    qsort(list, n, sizeof *list, compare_findings);
    if (ctx->json) {
        print_json(out, list, n, ctx->several ? path : NULL);
    } else {
        if (ctx->several) cli_file_heading(out, path);
        print_text(out, file, list, n);
    }
    free(list);
    c3d_free(findings);
    c3d_close(file);
    return CLI_OK;
}

static int run_audit(const cli_parsed *args, FILE *out)
{
    return cli_each_file(args, audit_file, out, "audit", 1);
}

const cli_command cmd_audit = {"audit",
                               "audit the analog scaling (findings per file and channel)",
                               audit_help,
                               audit_options,
                               sizeof audit_options / sizeof audit_options[0],
                               1,
                               CLI_UNLIMITED,
                               run_audit};
