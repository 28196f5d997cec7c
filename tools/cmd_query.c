/* c3dtool query: one SQL statement over a catalogue (c3dtool index), read
 * only, as CSV or as a list of paths. */
#define _POSIX_C_SOURCE 200809L
#include "catalogue.h"
#include "cli.h"

#include <sqlite3.h>
#include <string.h>

static const char query_help[] =
    "Usage: c3dtool query CATALOGUE \"SQL\" [--list]\n"
    "\n"
    "Run one SQL statement over a catalogue made by c3dtool index, through a\n"
    "read-only connection, and print its result as CSV: a header row of the\n"
    "column names, then one row per result row (NULL as an empty cell).\n"
    "Tables and columns: docs/catalogue.md.\n"
    "\n"
    "  --list  print only the result's 'path' column (else its first),\n"
    "          one value a line, unquoted: for\n"
    "          c3dtool query cat.sqlite \"...\" --list | xargs -d '\\n' c3dtool info\n";

static const cli_option query_options[] = {{"--list", 0}};

static void print_cell(FILE *out, sqlite3_stmt *s, int col)
{
    switch (sqlite3_column_type(s, col)) {
    case SQLITE_NULL: break;
    case SQLITE_INTEGER: fprintf(out, "%lld", (long long)sqlite3_column_int64(s, col)); break;
    case SQLITE_FLOAT: csv_number(out, sqlite3_column_double(s, col)); break;
    default: csv_field(out, (const char *)sqlite3_column_text(s, col), NULL); break;
    }
}

static int list_column(sqlite3_stmt *s)
{
    int i, n = sqlite3_column_count(s);
    for (i = 0; i < n; i++)
        if (cli_strcaseeq(sqlite3_column_name(s, i), "path")) return i;
    return 0;
}

static int run_query(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0], *sql = args->positional[1], *tail = NULL;
    int list = cli_value(args, "--list") != NULL;
    sqlite3 *db = NULL;
    sqlite3_stmt *s = NULL;
    char msg[300];
    int rc, i, ncol, col;
    if (cat_open_read(path, &db, msg, sizeof msg) != 0) return cli_error(path, "%s", msg);
    if (sqlite3_prepare_v2(db, sql, -1, &s, &tail) != SQLITE_OK || s == NULL) {
        rc = cli_error(path, "query: %s",
                       s == NULL && sqlite3_errcode(db) == SQLITE_OK ? "no SQL statement"
                                                                     : sqlite3_errmsg(db));
        sqlite3_finalize(s);
        sqlite3_close(db);
        return rc;
    }
    while (tail != NULL && (*tail == ' ' || *tail == '\n' || *tail == '\t' || *tail == ';')) tail++;
    if (tail != NULL && *tail != '\0') {
        sqlite3_finalize(s);
        sqlite3_close(db);
        return cli_usage_error("query: one SQL statement only (found more after '%.20s')", sql);
    }
    ncol = sqlite3_column_count(s);
    col = list_column(s);
    if (!list) {
        for (i = 0; i < ncol; i++) {
            csv_field(out, sqlite3_column_name(s, i), NULL);
            fputc(i + 1 < ncol ? ',' : '\n', out);
        }
    }
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        if (list) {
            const unsigned char *v = sqlite3_column_text(s, col);
            if (v != NULL) fprintf(out, "%s\n", (const char *)v);
            continue;
        }
        for (i = 0; i < ncol; i++) {
            print_cell(out, s, i);
            fputc(i + 1 < ncol ? ',' : '\n', out);
        }
    }
    if (rc != SQLITE_DONE)
        rc = cli_error(path, "query: %s", sqlite3_errmsg(db));
    else
        rc = CLI_OK;
    sqlite3_finalize(s);
    sqlite3_close(db);
    return rc;
}

const cli_command cmd_query = {"query",
                               "run SQL over a catalogue made by index",
                               query_help,
                               query_options,
                               sizeof query_options / sizeof query_options[0],
                               2,
                               2,
                               run_query};
