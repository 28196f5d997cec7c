/* The names of the public enums, spelled once for the CLI, the bindings
 * and any caller: lower-case words for values a user types or reads
 * (processor, storage, type, kind), upper-case identifiers for codes. */
#include "c3d_internal.h"

static const char *const status_names[C3D_STATUS_COUNT] = {
    [C3D_OK] = "OK",
    [C3D_ERR_INVALID_ARG] = "INVALID_ARG",
    [C3D_ERR_IO] = "IO",
    [C3D_ERR_NOMEM] = "NOMEM",
    [C3D_ERR_TOO_LARGE] = "TOO_LARGE",
    [C3D_ERR_TRUNCATED] = "TRUNCATED",
    [C3D_ERR_NOT_C3D] = "NOT_C3D",
    [C3D_ERR_BAD_PROCESSOR] = "BAD_PROCESSOR",
    [C3D_ERR_BAD_HEADER] = "BAD_HEADER",
    [C3D_ERR_BAD_PARAMETERS] = "BAD_PARAMETERS",
    [C3D_ERR_BAD_DATA] = "BAD_DATA",
    [C3D_ERR_NOT_FOUND] = "NOT_FOUND",
    [C3D_ERR_TYPE] = "TYPE",
    [C3D_ERR_RANGE] = "RANGE",
    [C3D_ERR_NO_DATA] = "NO_DATA",
    [C3D_ERR_EXISTS] = "EXISTS",
    [C3D_ERR_MANAGED] = "MANAGED",
    [C3D_ERR_ENCODE] = "ENCODE",
    [C3D_ERR_UNSUPPORTED] = "UNSUPPORTED",
    [C3D_ERR_INEXACT] = "INEXACT",
    [C3D_ERR_LINKED] = "LINKED",
};

const char *c3d_status_name(c3d_status code)
{
    if ((int)code < 0 || code >= C3D_STATUS_COUNT || !status_names[code]) return "UNKNOWN";
    return status_names[code];
}

const char *c3d_processor_name(c3d_processor processor)
{
    switch (processor) {
    case C3D_PROC_INTEL: return "intel";
    case C3D_PROC_DEC: return "dec";
    case C3D_PROC_MIPS: return "mips";
    }
    return "unknown";
}

const char *c3d_storage_name(c3d_storage storage)
{
    switch (storage) {
    case C3D_STORAGE_INT: return "integer";
    case C3D_STORAGE_FLOAT: return "float";
    }
    return "unknown";
}

const char *c3d_analog_format_name(c3d_analog_format format)
{
    switch (format) {
    case C3D_ANALOG_SIGNED: return "signed";
    case C3D_ANALOG_UNSIGNED: return "unsigned";
    }
    return "unknown";
}

const char *c3d_type_name(c3d_type type)
{
    switch (type) {
    case C3D_TYPE_CHAR: return "char";
    case C3D_TYPE_BYTE: return "byte";
    case C3D_TYPE_INT16: return "int16";
    case C3D_TYPE_FLOAT: return "float";
    }
    return "unknown";
}

const char *c3d_event_source_name(c3d_event_source source)
{
    switch (source) {
    case C3D_EVENT_HEADER: return "header";
    case C3D_EVENT_PARAMETER: return "parameter";
    }
    return "unknown";
}
