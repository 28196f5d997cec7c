/* The frame decoder: stored frames (X Y Z + fourth word per point, then the
 * analog samples) to float and double arrays.  Whole frames go through
 * branch-free loops over host-order words (converted in bulk first when the
 * file's byte order or float format is not the host's); subsets of points
 * and channels decode only the records asked for. */
#include "decode.h"
#include "numfmt.h"

#include <math.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#define C3D_SSE2 1
#endif

static bool host_little_endian(void)
{
    const uint16_t one = 1;
    uint8_t b;
    memcpy(&b, &one, 1);
    return b == 1;
}

void c3d__codec_init(c3d_codec *c, const c3d_file *f)
{
    memset(c, 0, sizeof *c);
    c->proc = f->processor;
    c->is_float = f->info.storage == C3D_STORAGE_FLOAT;
    c->unsigned_analog = f->info.analog_format == C3D_ANALOG_UNSIGNED;
    bool file_le = c->proc != C3D_PROC_MIPS;
    c->host_words = file_le == host_little_endian() && !(c->is_float && c->proc == C3D_PROC_DEC);
    c->points = f->info.points;
    c->channels = f->info.analog_channels;
    c->samples = f->info.samples_per_frame;
    c->word = c->is_float ? 4 : 2;
    c->point_bytes = (size_t)c->points * 4 * c->word;
    c->analog_values = (size_t)c->channels * c->samples;
    c->frame_bytes = f->frame_bytes;
    c->scale = f->info.point_scale;
    c->abs_scale = fabs(c->scale);
    c->scale_f = (float)c->scale;
    c->abs_scale_f = (float)c->abs_scale;
    /* int16 x a float-exact scale is exact in double, so one rounding to
     * float gives what float arithmetic gives */
    c->float_scale = (double)c->scale_f == c->scale;
    c->residual_mul = true;
    for (int k = 0; k < 256; k++) {
        c->residual_lut[k] = (float)(k * c->abs_scale);
        if (c3d__float_to_bits(c->residual_lut[k]) != c3d__float_to_bits((float)k * c->abs_scale_f))
            c->residual_mul = false;
    }
    c->offset = f->analog_offset;
    c->ascale = f->analog_scale;
    c->gen_scale = f->info.gen_scale;
}

/* ---- scratch layout ------------------------------------------------------- */

#define ALIGN_UP(n) (((n) + 63u) & ~(size_t)63u)

typedef struct scratch_map {
    uint8_t *words; /* one frame converted to host words */
    float *xyz, *residual, *word4, *raw;
    uint8_t *cameras;
    double *phys;
} scratch_map;

static size_t scratch_layout(const c3d_codec *c, uint8_t *base, scratch_map *m)
{
    size_t np = c->points, na = c->analog_values, off = 0;
#define TAKE(field, type, count)                                                                   \
    do {                                                                                           \
        if (m) m->field = (type *)(void *)(base + off);                                            \
        off += ALIGN_UP((count) * sizeof(type));                                                   \
    } while (0)
    TAKE(words, uint8_t, c->frame_bytes);
    TAKE(xyz, float, 3 * np);
    TAKE(residual, float, np);
    TAKE(word4, float, np);
    TAKE(cameras, uint8_t, np);
    TAKE(raw, float, na);
    TAKE(phys, double, na);
#undef TAKE
    return off + 64;
}

size_t c3d__decode_scratch_size(const c3d_codec *c)
{
    return scratch_layout(c, NULL, NULL);
}

/* ---- one value ------------------------------------------------------------ */

static inline float load_f32(const uint8_t *p)
{
    float v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline int16_t load_i16(const uint8_t *p)
{
    int16_t v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline uint32_t bits(float v)
{
    return c3d__float_to_bits(v);
}

static inline uint32_t nonfinite(float v)
{
    return (bits(v) & 0x7F800000u) == 0x7F800000u;
}

static inline float stored_f32(const uint8_t *p, c3d_processor proc)
{
    switch (proc) {
    case C3D_PROC_DEC: return c3d__dec_to_float(p);
    case C3D_PROC_MIPS: return c3d__bits_to_float(c3d__be32(p));
    default: return c3d__bits_to_float(c3d__le32(p));
    }
}

static inline int16_t stored_i16(const uint8_t *p, c3d_processor proc)
{
    return (int16_t)(proc == C3D_PROC_MIPS ? c3d__be16(p) : c3d__le16(p));
}

/* Fourth word of a float file as the int16 the integer format would hold
 * (spec 4.3): truncate, take 16 bits, so 65535.0 and -1.0 both give -1.  A
 * value outside the int16/uint16 range is an int16 word some writers put in
 * the first half of the float: read that way (the caller counts it). */
static inline int16_t word4_in_range(float q)
{
    int32_t i = (int32_t)q;
    return (int16_t)(uint16_t)((uint32_t)i & 0xFFFFu);
}

static inline bool word4_ok(float q)
{
    return q >= -32768.0f && q < 65536.0f;
}

/* ---- whole frames: all points ----------------------------------------------- */

typedef struct point_out {
    float *restrict xyz;
    float *restrict residual;
    uint8_t *restrict cameras;
    float *restrict word4;
} point_out;

/* One point from its coordinates (already scaled) and fourth word. */
static inline void put_point(const c3d_codec *c, const point_out *o, size_t p, float x, float y,
                             float z, int16_t w, float w4)
{
    /* a point stored valid with NaN or infinite coordinates has no position:
     * it reads invalid (its stored words are kept for a lossless save) */
    bool inv = w < 0 || (nonfinite(x) | nonfinite(y) | nonfinite(z));
    bool gone = inv; /* no residual, no cameras (as lazy.c) */
    o->word4[p] = w4;
    o->xyz[3 * p] = inv ? NAN : x;
    o->xyz[3 * p + 1] = inv ? NAN : y;
    o->xyz[3 * p + 2] = inv ? NAN : z;
    if (!o->residual) return; /* derived arrays not asked for */
    o->residual[p] = gone ? -1.0f : c->residual_lut[w & 0xFF];
    o->cameras[p] = (uint8_t)(gone ? 0 : (w >> 8) & 0x7F);
}

#if C3D_SSE2
/* xyz of four points (lanes of x, y, z) as 12-byte records at out; more:
 * another point follows in the frame, so 16 bytes may be stored last. */
static inline void put4_xyz(float *out, bool more, __m128 x, __m128 y, __m128 z)
{
    __m128 d = _mm_setzero_ps();
    _MM_TRANSPOSE4_PS(x, y, z, d); /* now one point per register: x y z 0 */
    _mm_storeu_ps(out, x);
    _mm_storeu_ps(out + 3, y);
    _mm_storeu_ps(out + 6, z);
    if (more) {
        _mm_storeu_ps(out + 9, d);
    } else { /* the frame's last point: 12 bytes */
        _mm_storel_pi((__m64 *)(void *)(out + 9), d);
        _mm_store_ss(out + 11, _mm_movehl_ps(d, d));
    }
}

/* Four points at a time (SSE2, x86-64's baseline): the same arithmetic as
 * put_point lane by lane.  x, y, z, q hold points p..p+3; q are the fourth
 * words as floats and iw the int16 values they stand for.  Writes entries
 * p..p+3; xyz entries with one 16-byte store each, the next point's x
 * written over right after (the last point of a frame with 12 bytes, never
 * past the frame).  Returns the lanes that make the frame irregular. */
static inline int put4(const c3d_codec *c, const point_out *o, size_t p, size_t np, __m128 x,
                       __m128 y, __m128 z, __m128 q, __m128i iw)
{
    const __m128i zero = _mm_setzero_si128();
    __m128 inv = _mm_castsi128_ps(_mm_cmplt_epi32(iw, zero));
    __m128 nan = _mm_set1_ps(NAN);
    /* irregular: invalid with stored coordinates, or valid and not finite */
    __m128i any =
        _mm_or_si128(_mm_or_si128(_mm_castps_si128(x), _mm_castps_si128(y)), _mm_castps_si128(z));
    __m128i nz = _mm_andnot_si128(_mm_cmpeq_epi32(any, zero), _mm_set1_epi32(-1));
    const __m128i expo = _mm_set1_epi32(0x7F800000);
    __m128i nf =
        _mm_or_si128(_mm_or_si128(_mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(x), expo), expo),
                                  _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(y), expo), expo)),
                     _mm_cmpeq_epi32(_mm_and_si128(_mm_castps_si128(z), expo), expo));
    __m128i invi = _mm_castps_si128(inv);
    int irregular = _mm_movemask_ps(
        _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(invi, nz), _mm_andnot_si128(invi, nf))));
    /* NaN or infinite coordinates: invalid, as put_point */
    inv = _mm_or_ps(inv, _mm_castsi128_ps(nf));
    invi = _mm_castps_si128(inv);
    _mm_storeu_ps(o->word4 + p, q);
    x = _mm_or_ps(_mm_andnot_ps(inv, x), _mm_and_ps(inv, nan));
    y = _mm_or_ps(_mm_andnot_ps(inv, y), _mm_and_ps(inv, nan));
    z = _mm_or_ps(_mm_andnot_ps(inv, z), _mm_and_ps(inv, nan));
    put4_xyz(o->xyz + 3 * p, p + 4 < np, x, y, z);
    if (!o->residual) return irregular;     /* derived arrays not asked for */
    __m128i gonei = _mm_or_si128(invi, nf); /* NaN or infinite: as invalid here */
    __m128 gone = _mm_castsi128_ps(gonei);
    __m128 res = _mm_mul_ps(_mm_cvtepi32_ps(_mm_and_si128(iw, _mm_set1_epi32(0xFF))),
                            _mm_set1_ps(c->abs_scale_f));
    res = _mm_or_ps(_mm_andnot_ps(gone, res), _mm_and_ps(gone, _mm_set1_ps(-1.0f)));
    _mm_storeu_ps(o->residual + p, res);
    __m128i cam =
        _mm_andnot_si128(gonei, _mm_and_si128(_mm_srai_epi32(iw, 8), _mm_set1_epi32(0x7F)));
    cam = _mm_packs_epi32(cam, cam);
    cam = _mm_packus_epi16(cam, cam);
    int cams = _mm_cvtsi128_si32(cam);
    memcpy(o->cameras + p, &cams, 4);
    return irregular;
}

/* Float records of points p..p+3 (x y z q each). */
static inline int float4(const c3d_codec *c, const uint8_t *w, const point_out *o, size_t p,
                         size_t np, uint32_t *bad)
{
    __m128 x = _mm_loadu_ps((const float *)(const void *)(w + 16 * p));
    __m128 y = _mm_loadu_ps((const float *)(const void *)(w + 16 * p + 16));
    __m128 z = _mm_loadu_ps((const float *)(const void *)(w + 16 * p + 32));
    __m128 q = _mm_loadu_ps((const float *)(const void *)(w + 16 * p + 48));
    _MM_TRANSPOSE4_PS(x, y, z, q);
    __m128 ok =
        _mm_and_ps(_mm_cmpge_ps(q, _mm_set1_ps(-32768.0f)), _mm_cmplt_ps(q, _mm_set1_ps(65536.0f)));
    int okm = _mm_movemask_ps(ok);
    if (okm != 0xF) /* rare: fourth words out of range */
        *bad +=
            (uint32_t)(4 - ((okm & 1) + ((okm >> 1) & 1) + ((okm >> 2) & 1) + ((okm >> 3) & 1)));
    __m128i i = _mm_cvttps_epi32(_mm_and_ps(q, ok));
    __m128i iw = _mm_srai_epi32(_mm_slli_epi32(i, 16), 16); /* (int16)(uint16)i */
    return put4(c, o, p, np, x, y, z, q, iw);
}

/* Integer records of points p..p+3 (a b d q int16 each). */
static inline int int4(const c3d_codec *c, const uint8_t *w, const point_out *o, size_t p,
                       size_t np)
{
    __m128i v0 = _mm_loadu_si128((const __m128i *)(const void *)(w + 8 * p));
    __m128i v1 = _mm_loadu_si128((const __m128i *)(const void *)(w + 8 * p + 16));
    __m128i t0 = _mm_unpacklo_epi16(v0, v1), t1 = _mm_unpackhi_epi16(v0, v1);
    __m128i u0 = _mm_unpacklo_epi16(t0, t1), u1 = _mm_unpackhi_epi16(t0, t1);
    __m128i a = _mm_srai_epi32(_mm_unpacklo_epi16(u0, u0), 16);
    __m128i b = _mm_srai_epi32(_mm_unpackhi_epi16(u0, u0), 16);
    __m128i d = _mm_srai_epi32(_mm_unpacklo_epi16(u1, u1), 16);
    __m128i q = _mm_srai_epi32(_mm_unpackhi_epi16(u1, u1), 16);
    __m128 s = _mm_set1_ps(c->scale_f);
    __m128 x = _mm_mul_ps(_mm_cvtepi32_ps(a), s), y = _mm_mul_ps(_mm_cvtepi32_ps(b), s),
           z = _mm_mul_ps(_mm_cvtepi32_ps(d), s);
    int irr = put4(c, o, p, np, x, y, z, _mm_cvtepi32_ps(q), q);
    /* invalid points with stored coordinates: the int16 words, not the
     * products, say whether they were zero (put4 looked at the products) */
    __m128i inv = _mm_cmplt_epi32(q, _mm_setzero_si128());
    __m128i any = _mm_or_si128(_mm_or_si128(a, b), d);
    __m128i nz = _mm_andnot_si128(_mm_cmpeq_epi32(any, _mm_setzero_si128()), _mm_set1_epi32(-1));
    return irr | _mm_movemask_ps(_mm_castsi128_ps(_mm_and_si128(inv, nz)));
}
#endif

/* Float points from host words w; stored are the bytes as in the file (for
 * the fourth-word quirk).  Returns whether the frame is irregular. */
static bool float_points(const c3d_codec *c, const uint8_t *restrict w, const uint8_t *stored,
                         const point_out *o, c3d_tally *t)
{
    size_t np = c->points, p = 0;
    uint32_t bad = 0, irregular = 0;
#if C3D_SSE2
    if (c->residual_mul)
        for (; p + 4 <= np; p += 4) irregular |= (uint32_t)float4(c, w, o, p, np, &bad);
#endif
    for (; p < np; p++) {
        const uint8_t *r = w + 16 * p;
        float x = load_f32(r), y = load_f32(r + 4), z = load_f32(r + 8), q = load_f32(r + 12);
        uint32_t ok = word4_ok(q);
        int16_t iw = word4_in_range(ok ? q : 0.0f);
        bad += !ok;
        uint32_t inv = iw < 0;
        irregular |= (inv & ((bits(x) | bits(y) | bits(z)) != 0)) |
                     ((inv ^ 1u) & (nonfinite(x) | nonfinite(y) | nonfinite(z)));
        put_point(c, o, p, x, y, z, iw, q);
    }
    if (bad) {
        /* rare: fourth words holding an int16 word; redo those points */
        for (p = 0; p < np; p++) {
            const uint8_t *r = w + 16 * p;
            float q = load_f32(r + 12);
            if (word4_ok(q)) continue;
            float x = load_f32(r), y = load_f32(r + 4), z = load_f32(r + 8);
            int16_t iw = stored_i16(stored + 16 * p + 12, c->proc);
            uint32_t inv = iw < 0;
            irregular |= (inv & ((bits(x) | bits(y) | bits(z)) != 0)) |
                         ((inv ^ 1u) & (nonfinite(x) | nonfinite(y) | nonfinite(z)));
            put_point(c, o, p, x, y, z, iw, q);
        }
        t->bad_word4 += bad;
    }
    return irregular != 0;
}

static bool int_points(const c3d_codec *c, const uint8_t *restrict w, const point_out *o)
{
    size_t np = c->points, p = 0;
    uint32_t irregular = 0;
    if (c->float_scale) {
        float s = c->scale_f;
#if C3D_SSE2
        if (c->residual_mul)
            for (; p + 4 <= np; p += 4) irregular |= (uint32_t)int4(c, w, o, p, np);
#endif
        for (; p < np; p++) {
            const uint8_t *r = w + 8 * p;
            int16_t a = load_i16(r), b = load_i16(r + 2), d = load_i16(r + 4), q = load_i16(r + 6);
            float x = (float)a * s, y = (float)b * s, z = (float)d * s;
            uint32_t inv = q < 0;
            irregular |= (inv & ((a | b | d) != 0)) |
                         ((inv ^ 1u) & (nonfinite(x) | nonfinite(y) | nonfinite(z)));
            put_point(c, o, p, x, y, z, q, (float)q);
        }
    } else {
        double s = c->scale;
        for (; p < np; p++) {
            const uint8_t *r = w + 8 * p;
            int16_t a = load_i16(r), b = load_i16(r + 2), d = load_i16(r + 4), q = load_i16(r + 6);
            float x = (float)(a * s), y = (float)(b * s), z = (float)(d * s);
            uint32_t inv = q < 0;
            irregular |= (inv & ((a | b | d) != 0)) |
                         ((inv ^ 1u) & (nonfinite(x) | nonfinite(y) | nonfinite(z)));
            put_point(c, o, p, x, y, z, q, (float)q);
        }
    }
    return irregular != 0;
}

/* ---- one point of a subset ---------------------------------------------------- */

/* Point record r into entry i of the outputs the caller gave (any NULL). */
static void one_point(const c3d_codec *c, const uint8_t *r, const point_out *o, size_t i,
                      c3d_tally *t)
{
    float x, y, z, w4;
    int16_t w;
    if (c->is_float) {
        x = stored_f32(r, c->proc);
        y = stored_f32(r + 4, c->proc);
        z = stored_f32(r + 8, c->proc);
        w4 = stored_f32(r + 12, c->proc);
        if (word4_ok(w4)) {
            w = word4_in_range(w4);
        } else {
            w = stored_i16(r + 12, c->proc);
            t->bad_word4++;
        }
    } else {
        int16_t a = stored_i16(r, c->proc), b = stored_i16(r + 2, c->proc),
                d = stored_i16(r + 4, c->proc);
        w = stored_i16(r + 6, c->proc);
        w4 = (float)w;
        if (c->float_scale) {
            x = (float)a * c->scale_f;
            y = (float)b * c->scale_f;
            z = (float)d * c->scale_f;
        } else {
            x = (float)(a * c->scale);
            y = (float)(b * c->scale);
            z = (float)(d * c->scale);
        }
    }
    bool inv = w < 0 || (nonfinite(x) | nonfinite(y) | nonfinite(z)); /* as put_point */
    bool gone = inv;
    if (o->word4) o->word4[i] = w4;
    if (o->xyz) {
        o->xyz[3 * i] = inv ? NAN : x;
        o->xyz[3 * i + 1] = inv ? NAN : y;
        o->xyz[3 * i + 2] = inv ? NAN : z;
    }
    if (o->residual) o->residual[i] = gone ? -1.0f : c->residual_lut[w & 0xFF];
    if (o->cameras) o->cameras[i] = (uint8_t)(gone ? 0 : (w >> 8) & 0x7F);
}

/* ---- analog -------------------------------------------------------------------- */

/* Physical values of one sample row: ((raw - OFFSET) * SCALE) * GEN_SCALE,
 * in double, left to right. */
C3D_WIDE_VECTORS
static void phys_row(const float *restrict raw, size_t n, const double *restrict off,
                     const double *restrict sc, double g, double *restrict out)
{
    for (size_t i = 0; i < n; i++) out[i] = ((double)raw[i] - off[i]) * sc[i] * g;
}

static void phys_rows(const c3d_codec *c, const float *restrict raw, double *restrict out)
{
    size_t a = c->channels;
    for (size_t s = 0; s < c->samples; s++)
        phys_row(raw + s * a, a, c->offset, c->ascale, c->gen_scale, out + s * a);
}

C3D_WIDE_VECTORS
static void raw_int(const uint8_t *restrict w, size_t n, bool uns, float *restrict raw)
{
    if (uns)
        for (size_t i = 0; i < n; i++) raw[i] = (float)(uint16_t)load_i16(w + 2 * i);
    else
        for (size_t i = 0; i < n; i++) raw[i] = (float)load_i16(w + 2 * i);
}

static float one_sample(const c3d_codec *c, const uint8_t *p)
{
    if (c->is_float) return stored_f32(p, c->proc);
    int16_t v = stored_i16(p, c->proc);
    return c->unsigned_analog ? (float)(uint16_t)v : (float)v;
}

/* ---- frames --------------------------------------------------------------------- */

/* Frames in memory far larger than the caches (an open from memory): the
 * frame after next is fetched while this one decodes; the hardware's own
 * prefetch, following the input and five output streams, falls behind. */
static inline void prefetch_frame(const uint8_t *frame, size_t len)
{
#if defined(__GNUC__)
    for (size_t o = 0; o < len; o += 64) __builtin_prefetch(frame + o);
#else
    (void)frame;
    (void)len;
#endif
}

void c3d__frame_span(const c3d_codec *c, const c3d_frames_dst *d, size_t *lo, size_t *hi)
{
    size_t a = SIZE_MAX, b = 0, rec = 4 * c->word;
    bool pts = (d->xyz || d->residual || d->cameras || d->word4) && c->points &&
               (!d->points || d->npoints);
    bool ana =
        (d->analog_raw || d->analog_phys) && c->analog_values && (!d->channels || d->nchannels);
    if (pts) {
        if (!d->points) {
            a = 0;
            b = c->point_bytes;
        } else {
            for (size_t i = 0; i < d->npoints; i++) {
                size_t o = d->points[i] * rec;
                if (o < a) a = o;
                if (o + rec > b) b = o + rec;
            }
        }
    }
    if (ana) {
        if (!d->channels) {
            if (c->point_bytes < a) a = c->point_bytes;
            b = c->frame_bytes;
        } else {
            uint32_t cmin = UINT32_MAX, cmax = 0;
            for (size_t i = 0; i < d->nchannels; i++) {
                if (d->channels[i] < cmin) cmin = d->channels[i];
                if (d->channels[i] > cmax) cmax = d->channels[i];
            }
            size_t first = c->point_bytes + (size_t)cmin * c->word;
            size_t last =
                c->point_bytes + ((size_t)(c->samples - 1) * c->channels + cmax + 1) * c->word;
            if (first < a) a = first;
            if (last > b) b = last;
        }
    }
    if (a == SIZE_MAX) a = b = 0;
    *lo = a;
    *hi = b;
}

void c3d__decode_frames(const c3d_codec *c, const uint8_t *bytes, size_t n, size_t stride,
                        size_t base, const c3d_frames_dst *d, c3d_tally *t, uint8_t *scratch)
{
    scratch_map m;
    uint8_t *aligned = scratch + ((64 - ((uintptr_t)scratch & 63u)) & 63u);
    scratch_layout(c, aligned, &m);
    size_t np = d->points ? d->npoints : c->points;
    size_t nc = d->channels ? d->nchannels : c->channels;
    bool pts = (d->xyz || d->residual || d->cameras || d->word4) && np;
    bool derive = d->residual || d->cameras; /* both made, one maybe to scratch */
    bool ana = (d->analog_raw || d->analog_phys) && nc && c->samples;
    size_t rows = c->samples;
    for (size_t k = 0; k < n; k++) {
        const uint8_t *fb = bytes + k * stride;
        bool irregular = false;
        /* (k + 3 < n: the bytes up to the next frame's start are the caller's) */
        if (c->prefetch && k + 3 < n && !d->points && !d->channels)
            prefetch_frame(bytes + (k + 2) * stride, stride);
        if (pts) {
            /* arrays the caller did not ask for go to scratch, row after row */
            point_out o = {d->xyz ? d->xyz + 3 * k * np : m.xyz,
                           d->residual ? d->residual + k * np
                           : derive    ? m.residual
                                       : NULL,
                           d->cameras ? d->cameras + k * np
                           : derive   ? m.cameras
                                      : NULL,
                           d->word4 ? d->word4 + k * np : m.word4};
            if (d->points) {
                point_out sel = {
                    d->xyz ? d->xyz + 3 * k * np : NULL, d->residual ? d->residual + k * np : NULL,
                    d->cameras ? d->cameras + k * np : NULL, d->word4 ? d->word4 + k * np : NULL};
                for (size_t i = 0; i < np; i++)
                    one_point(c, fb + (d->points[i] * 4 * c->word - base), &sel, i, t);
            } else {
                const uint8_t *stored = fb, *w = stored; /* base is 0 here */
                if (!c->host_words) {
                    if (c->is_float)
                        irregular |= c3d__decode_f32_check((float *)(void *)m.words, stored,
                                                           c->points * 4, c->proc);
                    else
                        c3d__decode_i16_array((int16_t *)(void *)m.words, stored, c->points * 4,
                                              c->proc);
                    w = m.words;
                }
                irregular |= c->is_float ? float_points(c, w, stored, &o, t) : int_points(c, w, &o);
            }
        }
        if (ana) {
            double *phys = d->analog_phys ? d->analog_phys + k * rows * nc : NULL;
            const uint8_t *block = fb + (c->point_bytes - base);
            if (!d->channels) {
                float *raw = d->analog_raw ? d->analog_raw + k * rows * nc : m.raw;
                size_t na = c->analog_values;
                if (c->is_float) {
                    if (c->host_words) {
                        memcpy(raw, block, na * sizeof(float));
                    } else {
                        irregular |= c3d__decode_f32_check(raw, block, na, c->proc);
                    }
                } else if (c->host_words) {
                    raw_int(block, na, c->unsigned_analog, raw);
                } else {
                    c3d__decode_i16_array((int16_t *)(void *)m.words, block, na, c->proc);
                    raw_int(m.words, na, c->unsigned_analog, raw);
                }
                if (phys) phys_rows(c, raw, phys);
            } else {
                float *raw = d->analog_raw ? d->analog_raw + k * rows * nc : NULL;
                for (size_t s = 0; s < rows; s++)
                    for (size_t i = 0; i < nc; i++) {
                        uint32_t ch = d->channels[i];
                        float v = one_sample(c, block + (s * c->channels + ch) * c->word);
                        if (raw) raw[s * nc + i] = v;
                        if (phys)
                            phys[s * nc + i] =
                                ((double)v - c->offset[ch]) * c->ascale[ch] * c->gen_scale;
                    }
            }
        }
        if (irregular && c->want_irregular) t->irregular = true;
    }
}
