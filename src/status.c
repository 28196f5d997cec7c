/* Status codes: names, static messages and the error-filling helper. */
#include "c3d_internal.h"

#include <stdio.h>
#include <string.h>

/* Each status code's identifier (c3d_status_name) and sentence
 * (c3d_strerror), in one table. */
static const struct {
    const char *name, *message;
} statuses[C3D_STATUS_COUNT] = {
    [C3D_OK] = {"OK", "success"},
    [C3D_ERR_INVALID_ARG] = {"INVALID_ARG", "invalid argument"},
    [C3D_ERR_IO] = {"IO", "input/output error"},
    [C3D_ERR_NOMEM] = {"NOMEM", "out of memory"},
    [C3D_ERR_TOO_LARGE] = {"TOO_LARGE", "size computed from the file is too large"},
    [C3D_ERR_TRUNCATED] = {"TRUNCATED", "file is truncated"},
    [C3D_ERR_NOT_C3D] = {"NOT_C3D", "not a C3D file (header key byte is not 0x50)"},
    [C3D_ERR_BAD_PROCESSOR] = {"BAD_PROCESSOR", "unknown processor type in the parameter section"},
    [C3D_ERR_BAD_HEADER] = {"BAD_HEADER", "unusable header"},
    [C3D_ERR_BAD_PARAMETERS] = {"BAD_PARAMETERS", "unusable parameter section"},
    [C3D_ERR_BAD_DATA] = {"BAD_DATA", "unusable data section"},
    [C3D_ERR_NOT_FOUND] = {"NOT_FOUND", "not found"},
    [C3D_ERR_TYPE] = {"TYPE", "parameter type does not allow this conversion"},
    [C3D_ERR_RANGE] = {"RANGE", "index or value out of range"},
    [C3D_ERR_NO_DATA] = {"NO_DATA", "data section was not read"},
    [C3D_ERR_EXISTS] = {"EXISTS", "a group, parameter or label of that name exists"},
    [C3D_ERR_MANAGED] = {"MANAGED",
                         "parameter is kept by the library; change it through its own call"},
    [C3D_ERR_ENCODE] = {"ENCODE", "a value cannot be stored in the chosen encoding"},
    [C3D_ERR_UNSUPPORTED] = {"UNSUPPORTED", "not supported"},
    [C3D_ERR_INEXACT] = {"INEXACT", "the change would lose information and was not made"},
    [C3D_ERR_LINKED] = {"LINKED", "the target has other hard links; replacing it would split them"},
};

const char *c3d_status_name(c3d_status code)
{
    if ((int)code < 0 || code >= C3D_STATUS_COUNT || !statuses[code].name) return "UNKNOWN";
    return statuses[code].name;
}

const char *c3d_strerror(c3d_status code)
{
    if ((int)code < 0 || code >= C3D_STATUS_COUNT || !statuses[code].message)
        return "unknown status code";
    return statuses[code].message;
}

c3d_status c3d__fail(c3d_error *err, c3d_status code, const char *message, uint64_t offset,
                     const char *param)
{
    if (err) {
        err->code = code;
        err->message = message ? message : c3d_strerror(code);
        err->offset = offset;
        err->sys_errno = 0;
        err->param[0] = '\0';
        if (param) {
            size_t n = strlen(param);
            if (n >= sizeof err->param) n = sizeof err->param - 1;
            memcpy(err->param, param, n);
            err->param[n] = '\0';
        }
    }
    return code;
}

c3d_status c3d__fail_errno(c3d_error *err, const char *message, int sys_errno)
{
    c3d__fail(err, C3D_ERR_IO, message, 0, NULL);
    if (err) err->sys_errno = sys_errno;
    return C3D_ERR_IO;
}

c3d_status c3d__options_error(c3d_error *err)
{
    return c3d__fail(err, C3D_ERR_INVALID_ARG,
                     "options struct of unknown size (start from its C3D_*_OPTIONS_INIT)", 0, NULL);
}

c3d_status c3d__edited(c3d_file *f, c3d_status st, const char *call, const char *name)
{
    if (!f) return st;
    c3d_error *e = &f->last_error;
    c3d__fail(e, st, NULL, 0, name);
    if (st != C3D_OK) {
        snprintf(f->last_message, sizeof f->last_message, "%s%s%s: %s", call, name ? " " : "",
                 name ? name : "", c3d_strerror(st));
        e->message = f->last_message;
    }
    return st;
}

const c3d_error *c3d_last_error(const c3d_file *f)
{
    return f ? &f->last_error : NULL;
}
