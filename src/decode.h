/* The frame decoder: stored frames to the library's arrays.  One
 * implementation behind the full open (data.c, threads.c) and the frame
 * iterator (stream.c).  Internal, not installed. */
#ifndef C3D_DECODE_H
#define C3D_DECODE_H

#include "c3d_internal.h"

/* Everything a decode needs from the model, resolved once. */
typedef struct c3d_codec {
    c3d_processor proc;
    bool is_float;
    bool unsigned_analog;
    bool host_words;     /* stored words read as host words (no conversion) */
    bool float_scale;    /* |POINT:SCALE| is exactly a float: float arithmetic */
    bool want_irregular; /* report frames a lossless save must patch       */
    bool prefetch;       /* frames in memory far larger than the caches    */
    uint32_t points, channels, samples;
    size_t word;          /* 2 or 4 bytes                                   */
    size_t point_bytes;   /* points x 4 words                               */
    size_t analog_values; /* channels x samples                             */
    size_t frame_bytes;
    double scale, abs_scale;
    float scale_f, abs_scale_f;
    float residual_lut[256]; /* byte x |scale| as the double path rounds it  */
    bool residual_mul;       /* ... and as float arithmetic gives it           */
    const double *offset;    /* per channel */
    const double *ascale;    /* per channel */
    double gen_scale;
} c3d_codec;

void c3d__codec_init(c3d_codec *c, const c3d_file *f);

/* Where decoded values go.  Point arrays hold rows of npoints (all points
 * when points is NULL), analog arrays rows of nchannels (all channels when
 * channels is NULL); any array may be NULL.  Row 0 is the first frame
 * decoded. */
typedef struct c3d_frames_dst {
    float *xyz;          /* [frame][point][3] */
    float *residual;     /* [frame][point]    */
    uint8_t *cameras;    /* [frame][point]    */
    float *word4;        /* [frame][point]    */
    float *analog_raw;   /* [sample][channel] */
    double *analog_phys; /* [sample][channel] */
    const uint32_t *points;
    size_t npoints;
    const uint32_t *channels;
    size_t nchannels;
} c3d_frames_dst;

/* What a decode saw. */
typedef struct c3d_tally {
    uint64_t bad_word4; /* float fourth words out of the int16 range       */
    bool irregular;     /* (want_irregular) a frame a lossless save patches */
} c3d_tally;

/* Bytes of scratch c3d__decode_frames needs. */
size_t c3d__decode_scratch_size(const c3d_codec *c);

/* Decodes n frames.  Frame k's stored bytes [base, base + len) are at
 * bytes + k * stride (base = 0, stride = frame_bytes for whole frames); the
 * records the destination asks for must lie in that span.  scratch holds
 * c3d__decode_scratch_size bytes. */
void c3d__decode_frames(const c3d_codec *c, const uint8_t *bytes, size_t n, size_t stride,
                        size_t base, const c3d_frames_dst *dst, c3d_tally *t, uint8_t *scratch);

/* ---- byte spans a selection needs (stream.c) -------------------------------- */

/* Smallest [lo, hi) of a frame holding the point records and analog words
 * dst asks for; lo = hi = 0 when it asks for nothing. */
void c3d__frame_span(const c3d_codec *c, const c3d_frames_dst *dst, size_t *lo, size_t *hi);

#endif
