/* The 512-byte header block.  Only bytes 0 and 1 are independent of the
 * processor format, which is known only from the parameter section. */
#include "c3d_internal.h"

#include <string.h>

void c3d__decode_header(c3d_header *h, const uint8_t *raw, c3d_processor proc)
{
    memset(h, 0, sizeof *h);
    memcpy(h->raw, raw, sizeof h->raw);
    h->parameter_block = raw[0];
    h->key = raw[1];
    h->points = c3d_decode_u16(raw + WORD(HW_POINTS), proc);
    h->analog_words = c3d_decode_u16(raw + WORD(HW_ANALOG_WORDS), proc);
    h->first_frame = c3d_decode_u16(raw + WORD(HW_FIRST_FRAME), proc);
    h->last_frame = c3d_decode_u16(raw + WORD(HW_LAST_FRAME), proc);
    h->max_gap = c3d_decode_u16(raw + WORD(HW_MAX_GAP), proc);
    h->scale = c3d_decode_f32(raw + WORD(HW_SCALE), proc);
    h->data_start = c3d_decode_u16(raw + WORD(HW_DATA_START), proc);
    h->analog_per_frame = c3d_decode_u16(raw + WORD(HW_ANALOG_PER_FRAME), proc);
    h->frame_rate = c3d_decode_f32(raw + WORD(HW_FRAME_RATE), proc);
    h->label_range_key = c3d_decode_u16(raw + WORD(HW_LABEL_RANGE_KEY), proc);
    h->label_range_block = c3d_decode_u16(raw + WORD(HW_LABEL_RANGE_BLOCK), proc);
    h->event_label_key = c3d_decode_u16(raw + WORD(HW_EVENT_LABEL_KEY), proc);
    h->event_count = c3d_decode_i16(raw + WORD(HW_EVENT_COUNT), proc);
    for (int i = 0; i < C3D_HEADER_EVENTS; i++) {
        h->event_times[i] = c3d_decode_f32(raw + WORD(HW_EVENT_TIMES) + 4 * i, proc);
        h->event_status[i] = raw[WORD(HW_EVENT_STATUS) + i];
        memcpy(h->event_labels[i], raw + WORD(HW_EVENT_LABELS) + 4 * i, 4);
        h->event_labels[i][4] = '\0';
    }
}

const c3d_header *c3d_file_header(const c3d_file *file)
{
    return file ? &file->header : NULL;
}
