/* The names of the public enums, spelled once for the CLI, the bindings
 * and any caller: lower-case words for values a user types or reads
 * (processor, storage, type, kind).  The status codes' names are in
 * status.c, in one table with their messages. */
#include "c3d_internal.h"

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
