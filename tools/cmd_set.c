/* c3dtool set: edit parameters (GROUP:PARAM=VALUE) and save. */
#include "cli.h"

#include <stdlib.h>
#include <string.h>

static const char set_help[] =
    "Usage: c3dtool set FILE GROUP:PARAM=VALUE... [-o OUT] [--force]\n"
    "                  [--break-links] [--no-wait]\n"
    "\n"
    "Set parameters, then save FILE in place (atomically) or to OUT.\n"
    "VALUE is one value or a comma list (an array); in a value '\\,' is a\n"
    "comma and '\\\\' a backslash.  The new value keeps the parameter's\n"
    "type (int16, float, byte or char): numbers must be numbers that fit,\n"
    "char values are strings (a list gives a string array).  A new\n"
    "parameter (and its group, if missing) is created: int16 when every\n"
    "value is an integer in -32768..32767, float when every value is a\n"
    "number, char otherwise.  An array of as many values as before keeps\n"
    "its dimensions.  Layout parameters (POINT:USED, POINT:FRAMES,\n"
    "POINT:SCALE, POINT:RATE, ANALOG:USED, ...) are refused: they change\n"
    "with the data (see convert and cut).  Nothing is written when any\n"
    "assignment fails.\n"
    "\n"
    "  -o OUT    write OUT instead of replacing FILE.\n"
    "  --force   also change locked parameters (and parameters of locked\n"
    "            groups); the lock flags are kept.\n"
    "  --break-links  replace the file even when it has other hard links\n"
    "            (they keep the old contents); without it that is an error.\n"
    "  --no-wait  an edit in place holds a lock on FILE and waits for\n"
    "            another edit's; fail at once instead.\n";

static const cli_option set_options[] = {{"-o", 1}, {"--force", 0}, CLI_EDIT_OPTIONS};

/* VALUE split on unescaped commas, escapes resolved. */
typedef struct value_list {
    const char **items;
    size_t n;
    char *text;
} value_list;

static void value_list_free(value_list *v)
{
    free(v->items);
    free(v->text);
    v->items = NULL;
    v->text = NULL;
    v->n = 0;
}

static int split_values(const char *value, value_list *out)
{
    size_t len = strlen(value), commas = 0, i;
    char *w;

    for (i = 0; i < len; i++) {
        if (value[i] == '\\' && (value[i + 1] == ',' || value[i + 1] == '\\'))
            i++;
        else if (value[i] == ',')
            commas++;
    }
    out->n = 0;
    out->text = malloc(len + 1u);
    out->items = malloc((commas + 1u) * sizeof *out->items);
    if (out->text == NULL || out->items == NULL) {
        value_list_free(out);
        return -1;
    }
    w = out->text;
    out->items[out->n++] = w;
    for (i = 0; i < len; i++) {
        if (value[i] == '\\' && (value[i + 1] == ',' || value[i + 1] == '\\')) {
            *w++ = value[++i];
        } else if (value[i] == ',') {
            *w++ = '\0';
            out->items[out->n++] = w;
        } else {
            *w++ = value[i];
        }
    }
    *w = '\0';
    return 0;
}

/* "GROUP:PARAM=VALUE": checks the form; the name is the text before '='. */
static int check_assignment(const char *a)
{
    const char *eq = strchr(a, '='), *colon = strchr(a, ':');
    if (eq == NULL || colon == NULL || colon > eq || colon == a || colon + 1 == eq)
        return cli_usage_error("'%s' is not of the form GROUP:PARAM=VALUE", a);
    return CLI_OK;
}

/* The type a new parameter gets from its values. */
static c3d_type infer_type(const value_list *v)
{
    c3d_type type = C3D_TYPE_INT16;
    size_t i;
    for (i = 0; i < v->n; i++) {
        double d;
        int integer;
        if (cli_parse_number(v->items[i], strlen(v->items[i]), &d, &integer) != 0)
            return C3D_TYPE_CHAR;
        if (!integer || d < -32768.0 || d > 32767.0) type = C3D_TYPE_FLOAT;
    }
    return type;
}

/* Sets numbers, keeping the old dimensions when the element count is the
 * same (c3d_set_param_numbers writes a scalar or a 1-D array). */
static c3d_status set_numbers(c3d_file *file, const char *name, c3d_type type, const double *values,
                              size_t n, int ndims, const int *dims, size_t old_elements)
{
    const c3d_param *q;
    void *copy;
    size_t size;
    c3d_status st = c3d_set_param_numbers(file, name, type, values, n);

    if (st != C3D_OK || old_elements != n || ndims == (n == 1 ? 0 : 1)) return st;
    q = c3d_find_param(file, name);
    if (q == NULL) return C3D_ERR_NOT_FOUND;
    size = c3d_param_data_size(q);
    copy = malloc(size ? size : 1u);
    if (copy == NULL) return C3D_ERR_NOMEM;
    memcpy(copy, c3d_param_data(q), size);
    st = c3d_set_param(file, name, type, ndims, dims, copy, NULL);
    free(copy);
    return st;
}

static int apply(c3d_file *file, const char *path, const char *assignment, int force)
{
    const char *eq = strchr(assignment, '=');
    size_t name_len = (size_t)(eq - assignment);
    char *name = malloc(name_len + 1u);
    const c3d_param *p;
    const c3d_group *g;
    value_list v = {NULL, 0, NULL};
    c3d_type type;
    int ndims = 0, dims[C3D_MAX_DIMS], d, rc = CLI_OK;
    size_t old_elements = 0, i;
    uint64_t offset;
    c3d_status st;
    double *numbers = NULL;

    if (name == NULL || split_values(eq + 1, &v) != 0) {
        free(name);
        return cli_file_error(path, 0, "out of memory");
    }
    memcpy(name, assignment, name_len);
    name[name_len] = '\0';
    p = c3d_find_param(file, name);
    *strchr(name, ':') = '\0';
    g = c3d_find_group(file, name);
    name[strlen(name)] = ':';
    offset = p ? c3d_param_offset(p) : g ? c3d_group_offset(g) : cli_param_section_offset(file);
    if (!force && p != NULL && c3d_param_locked(p)) {
        rc = cli_file_error(path, offset, "%s is locked (use --force)", name);
        goto done;
    }
    if (!force && g != NULL && c3d_group_locked(g)) {
        rc = cli_file_error(path, offset, "group %s is locked (use --force)", c3d_group_name(g));
        goto done;
    }
    if (p != NULL) {
        type = c3d_param_type(p);
        ndims = c3d_param_ndims(p);
        for (d = 0; d < ndims; d++) dims[d] = c3d_param_dim(p, d);
        old_elements = c3d_param_elements(p);
    } else {
        type = infer_type(&v);
    }
    if (type == C3D_TYPE_CHAR) {
        if (v.n == 1 && ndims <= 1)
            st = c3d_set_param_string(file, name, v.items[0]);
        else
            st = c3d_set_param_strings(file, name, v.items, v.n);
    } else {
        numbers = malloc(v.n * sizeof *numbers);
        if (numbers == NULL) {
            rc = cli_file_error(path, 0, "out of memory");
            goto done;
        }
        for (i = 0; i < v.n; i++) {
            int integer;
            if (cli_parse_number(v.items[i], strlen(v.items[i]), &numbers[i], &integer) != 0) {
                rc = cli_file_error(path, offset, "%s is %s: '%s' is not a number", name,
                                    c3d_type_name(type), v.items[i]);
                goto done;
            }
        }
        st = set_numbers(file, name, type, numbers, v.n, ndims, dims, old_elements);
    }
    if (st == C3D_ERR_ENCODE)
        rc = cli_file_error(path, offset,
                            "cannot set %s: a value does not "
                            "fit its type %s",
                            name, c3d_type_name(type));
    else if (st != C3D_OK) {
        char what[300];
        snprintf(what, sizeof what, "set %s", name);
        rc = cli_edit_error(path, offset, st, what);
    }
done:
    free(numbers);
    value_list_free(&v);
    free(name);
    return rc;
}

static int run_set(const cli_parsed *args, FILE *out)
{
    const char *path = args->positional[0];
    const char *target = cli_value(args, "-o");
    int force = cli_value(args, "--force") != NULL;
    c3d_file *file;
    cli_edit_lock lock;
    size_t i;
    int rc = CLI_OK;

    (void)out;
    for (i = 1; i < args->npositional; i++)
        if (check_assignment(args->positional[i]) != CLI_OK) return CLI_USAGE;
    if (target != NULL && target[0] == '\0') return cli_usage_error("-o wants a file name");
    if (cli_lock_edit(&lock, args, path, target) != CLI_OK) return CLI_FAIL;
    if (cli_open(&args->reading, path, 0, &file) != CLI_OK) {
        cli_unlock_edit(&lock);
        return CLI_FAIL;
    }
    for (i = 1; i < args->npositional && rc == CLI_OK; i++)
        rc = apply(file, path, args->positional[i], force);
    if (rc == CLI_OK) rc = cli_save_for(args, file, target ? target : path, NULL);
    c3d_close(file);
    cli_unlock_edit(&lock);
    return rc;
}

const cli_command cmd_set = {"set",
                             "edit parameters (GROUP:PARAM=VALUE), in place or to -o OUT",
                             set_help,
                             set_options,
                             sizeof set_options / sizeof set_options[0],
                             2,
                             CLI_UNLIMITED,
                             run_set};
