/*
 * Fuzz target: the header block.  The input's first 512 bytes (zero padded)
 * replace block 1 of a fixed, valid file built with c3dgen (the example: a
 * parameter section at block 2 and a data section); byte 512, when present,
 * picks the example's encoding.  Whatever the header says, the open must
 * succeed or fail cleanly, and c3d_file_header must give back the block as
 * stored with its words decoded in the file's processor format.
 */
#include "fuzz_check.h"
#include "example.h"

#include <stdlib.h>
#include <string.h>

#define FZ_TEMPLATES 6

typedef struct fz_template {
    uint8_t *bytes;
    size_t size;
} fz_template;

/* Built on first use and kept for the process (a fuzzer's lifetime). */
static const fz_template *template_for(unsigned which)
{
    static fz_template t[FZ_TEMPLATES];
    static const int procs[3] = {C3DGEN_INTEL, C3DGEN_DEC, C3DGEN_MIPS};
    fz_template *e = &t[which % FZ_TEMPLATES];
    if (e->bytes == NULL) {
        c3dgen *g =
            example_new(procs[which % 3], which % FZ_TEMPLATES < 3 ? C3DGEN_INT : C3DGEN_FLOAT);
        e->bytes = c3dgen_build(g, &e->size);
        c3dgen_free(g);
    }
    return e;
}

int c3d_fuzz_header(const uint8_t *data, size_t size)
{
    const fz_template *tp = template_for(size > 512 ? data[512] : 0);
    uint8_t *file = malloc(tp->size);
    FZ_ASSERT(file != NULL);
    memcpy(file, tp->bytes, tp->size);
    memset(file, 0, 512);
    memcpy(file, data, size < 512 ? size : 512);

    c3d_file *f = NULL;
    c3d_error err;
    memset(&err, 0, sizeof err);
    c3d_status st = c3d_open_memory(&f, file, tp->size, NULL, &err);
    if (st != C3D_OK) {
        fz_check_failed_open(st, f, &err);
        free(file);
        return 0;
    }
    const c3d_header *h = c3d_file_header(f);
    FZ_ASSERT(memcmp(h->raw, file, 512) == 0);
    c3d_info info;
    FZ_ASSERT(c3d_file_info(f, &info) == C3D_OK);
    c3d_processor p = info.processor;
    FZ_ASSERT(h->parameter_block == file[0]);
    FZ_ASSERT(h->points == c3d_decode_u16(file + 2, p));
    FZ_ASSERT(h->analog_words == c3d_decode_u16(file + 4, p));
    FZ_ASSERT(h->first_frame == c3d_decode_u16(file + 6, p));
    FZ_ASSERT(h->last_frame == c3d_decode_u16(file + 8, p));
    FZ_ASSERT(h->data_start == c3d_decode_u16(file + 16, p));
    FZ_ASSERT(h->analog_per_frame == c3d_decode_u16(file + 18, p));
    FZ_ASSERT(h->label_range_key == c3d_decode_u16(file + 294, p));
    FZ_ASSERT(h->event_label_key == c3d_decode_u16(file + 298, p));
    FZ_ASSERT(h->event_count == c3d_decode_i16(file + 300, p));
    for (int i = 0; i < C3D_HEADER_EVENTS; i++) {
        FZ_ASSERT(memcmp(h->event_labels[i], file + 396 + 4 * i, 4) == 0);
        FZ_ASSERT(h->event_labels[i][4] == '\0');
    }
    fz_walk_all(f);
    fz_check_strict(file, tp->size, 0, f);
    c3d_close(f);
    free(file);
    return 0;
}
