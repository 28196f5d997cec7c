/* Diagnostics: what the reader tolerated, in the order it was found. */
#include "c3d_internal.h"

#include <stdarg.h>
#include <stdio.h>

void c3d__diag(c3d_file *f, c3d_diagnostic_code code, uint64_t offset, const char *fmt, ...)
{
    char buf[256];
    va_list ap;
    if (f->quiet) return;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0) return;
    size_t len = (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1;
    char *msg = c3d__strndup(&f->al, buf, len);
    c3d_diag_item *it = msg ? c3d__vec_push(&f->al, &f->diags, sizeof *it) : NULL;
    if (!it) { /* an open that cannot keep its report fails with NOMEM */
        c3d__free(&f->al, msg);
        f->diag_oom = true;
        return;
    }
    it->code = code;
    it->offset = offset;
    it->message = msg;
}

const char *c3d_diagnostic_name(c3d_diagnostic_code code)
{
    switch (code) {
    case C3D_DIAG_HEADER_MISMATCH: return "HEADER_MISMATCH";
    case C3D_DIAG_PARAM_BLOCKS: return "PARAM_BLOCKS";
    case C3D_DIAG_PARAM_RECORD: return "PARAM_RECORD";
    case C3D_DIAG_PARAM_ORPHAN: return "PARAM_ORPHAN";
    case C3D_DIAG_MISSING_PARAM: return "MISSING_PARAM";
    case C3D_DIAG_BAD_VALUE: return "BAD_VALUE";
    case C3D_DIAG_TRUNCATED_DATA: return "TRUNCATED_DATA";
    case C3D_DIAG_LABEL_GENERATED: return "LABEL_GENERATED";
    case C3D_DIAG_EVENTS: return "EVENTS";
    case C3D_DIAG_DATA_VALUE: return "DATA_VALUE";
    case C3D_DIAG_DUPLICATE: return "DUPLICATE";
    }
    return "UNKNOWN";
}

size_t c3d_diagnostic_count(const c3d_file *file)
{
    return file ? file->diags.count : 0;
}

c3d_status c3d_diagnostic_at(const c3d_file *file, size_t index, c3d_diagnostic *out)
{
    if (!file || !out || index >= file->diags.count) return C3D_ERR_INVALID_ARG;
    const c3d_diag_item *it = (const c3d_diag_item *)file->diags.items + index;
    out->code = it->code;
    out->offset = it->offset;
    out->message = it->message;
    return C3D_OK;
}

/* How much a diagnostic changes what a reader of the data gets: lost frames
 * first, then values read differently, invented labels, parameters taken
 * from elsewhere, and last the bookkeeping of the parameter section. */
static int diag_weight(c3d_diagnostic_code code)
{
    switch (code) {
    case C3D_DIAG_TRUNCATED_DATA: return 11;
    case C3D_DIAG_DATA_VALUE: return 10;
    case C3D_DIAG_LABEL_GENERATED: return 9;
    case C3D_DIAG_MISSING_PARAM: return 8;
    case C3D_DIAG_BAD_VALUE: return 7;
    case C3D_DIAG_HEADER_MISMATCH: return 6;
    case C3D_DIAG_EVENTS: return 5;
    case C3D_DIAG_PARAM_RECORD: return 4;
    case C3D_DIAG_DUPLICATE: return 3;
    case C3D_DIAG_PARAM_BLOCKS: return 2;
    case C3D_DIAG_PARAM_ORPHAN: return 1;
    }
    return 0;
}

size_t c3d_diagnostic_principal(const c3d_file *file)
{
    if (!file) return 0;
    const c3d_diag_item *d = file->diags.items;
    size_t best = file->diags.count;
    for (size_t i = 0; i < file->diags.count; i++)
        if (best == file->diags.count || diag_weight(d[i].code) > diag_weight(d[best].code))
            best = i;
    return best;
}
