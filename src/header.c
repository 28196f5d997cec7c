/* The 512-byte header block.  Only bytes 0 and 1 are independent of the
 * processor format, which is known only from the parameter section. */
#include "c3d_internal.h"

#include <string.h>

/* 1-based word number -> byte offset */
#define WORD(n) (((n) - 1) * 2)

void c3d__decode_header(c3d_header *h, const uint8_t *raw, c3d_processor proc) {
    memset(h, 0, sizeof *h);
    memcpy(h->raw, raw, sizeof h->raw);
    h->parameter_block = raw[0];
    h->key = raw[1];
    h->points = c3d_decode_u16(raw + WORD(2), proc);
    h->analog_words = c3d_decode_u16(raw + WORD(3), proc);
    h->first_frame = c3d_decode_u16(raw + WORD(4), proc);
    h->last_frame = c3d_decode_u16(raw + WORD(5), proc);
    h->max_gap = c3d_decode_u16(raw + WORD(6), proc);
    h->scale = c3d_decode_f32(raw + WORD(7), proc);
    h->data_start = c3d_decode_u16(raw + WORD(9), proc);
    h->analog_per_frame = c3d_decode_u16(raw + WORD(10), proc);
    h->frame_rate = c3d_decode_f32(raw + WORD(11), proc);
    h->label_range_key = c3d_decode_u16(raw + WORD(148), proc);
    h->label_range_block = c3d_decode_u16(raw + WORD(149), proc);
    h->event_label_key = c3d_decode_u16(raw + WORD(150), proc);
    h->event_count = c3d_decode_i16(raw + WORD(151), proc);
    for (int i = 0; i < C3D_HEADER_EVENTS; i++) {
        h->event_times[i] = c3d_decode_f32(raw + WORD(153) + 4 * i, proc);
        h->event_status[i] = raw[WORD(189) + i];
        memcpy(h->event_labels[i], raw + WORD(199) + 4 * i, 4);
        h->event_labels[i][4] = '\0';
    }
}

const c3d_header *c3d_file_header(const c3d_file *file) {
    return file ? &file->header : NULL;
}
