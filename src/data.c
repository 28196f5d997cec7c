/* The data section: frames of points (X Y Z + fourth word) followed by
 * analog samples, decoded into contiguous arrays owned by the handle. */
#include "c3d_internal.h"
#include "decode.h"
#include "numfmt.h"
#include "threads.h"

#include <math.h>
#include <string.h>

#define CHUNK_BYTES (1u << 20)
/* Below this many bytes of data per thread, more threads cost more than
 * they give. */
#define MIN_THREAD_BYTES (1u << 20)

static bool all_zero(const uint8_t *b, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (b[i]) return false;
    return true;
}

static c3d_status add_exception(c3d_file *f, uint64_t offset, const uint8_t *b, uint8_t len)
{
    c3d_exception *e = c3d__vec_push(&f->al, &f->exceptions, sizeof *e);
    if (!e) return C3D_ERR_NOMEM;
    e->offset = offset;
    e->len = len;
    memcpy(e->bytes, b, len);
    return C3D_OK;
}

/* Whether point record r (as stored) says "valid": its fourth word, from
 * the decoded value or, for a float word out of range, from the int16 in
 * its first half (as the decoder reads it). */
/* (A point that reads invalid, its xyz NaN, although its record says
 * valid has coordinates that are not finite: decode.c, put_point.) */
static bool stored_valid(const c3d_file *f, const uint8_t *r, float word4)
{
    int says = c3d__word4_says_valid(word4, f->info.storage);
    if (says >= 0) return says != 0;
    uint16_t w = f->processor == C3D_PROC_MIPS ? c3d__be16(r + 12) : c3d__le16(r + 12);
    return (int16_t)w >= 0;
}

/* Records the stored bytes a re-encoding of the decoded frames would not
 * reproduce: coordinates under invalid points (read as NaN), whole records
 * of points stored valid with NaN or infinite coordinates (read invalid)
 * and, in DEC files, non-zero patterns with exponent 0 and the two
 * exponents that map to IEEE denormals. */
static c3d_status note_exceptions(c3d_file *f, const uint8_t *b, size_t first, size_t n)
{
    size_t word = f->info.storage == C3D_STORAGE_FLOAT ? 4 : 2;
    uint32_t np = f->info.points;
    c3d_status st = C3D_OK;
    for (size_t fr = first; fr < first + n && st == C3D_OK; fr++, b += f->frame_bytes) {
        uint64_t base = (uint64_t)fr * f->frame_bytes;
        for (uint32_t p = 0; p < np && st == C3D_OK; p++) {
            const uint8_t *rec = b + (size_t)p * 4 * word;
            size_t k = fr * np + p;
            /* residuals are made on first request: xyz is NaN exactly for
             * the points that read invalid */
            if (!isnan(f->points[3 * k])) continue;
            bool nonfinite = stored_valid(f, rec, f->word4[k]);
            if (nonfinite) f->nonfinite_points++;
            if (nonfinite)
                st = add_exception(f, base + (uint64_t)p * 4 * word, rec, (uint8_t)(4 * word));
            else if (!all_zero(rec, 3 * word))
                st = add_exception(f, base + (uint64_t)p * 4 * word, rec, (uint8_t)(3 * word));
        }
        if (word != 4 || f->processor != C3D_PROC_DEC) continue;
        for (size_t i = 0; i + 4 <= f->frame_bytes && st == C3D_OK; i += 4) {
            const uint8_t *v = b + i;
            unsigned exp = ((v[1] & 0x7Fu) << 1) | (v[0] >> 7);
            if ((exp == 0 && !all_zero(v, 4)) || exp == 1 || exp == 2)
                st = add_exception(f, base + i, v, 4);
        }
    }
    return st;
}

/* Residuals and cameras for n point entries (those not there yet),
 * written by the decoding pass. */
static bool point_derived_arrays(c3d_file *f, size_t n)
{
    if (!f->residuals) f->residuals = c3d__malloc(&f->al, n * sizeof(float));
    if (!f->cameras) f->cameras = c3d__malloc(&f->al, n);
    return f->residuals && f->cameras;
}

static c3d_status allocate(c3d_file *f, size_t frames)
{
    size_t pts, samples, vals;
    if (!c3d__mul_size(frames, f->info.points, &pts) ||
        !c3d__mul_size(frames, f->info.samples_per_frame, &samples) ||
        !c3d__mul_size(samples, f->info.analog_channels, &vals) || pts > SIZE_MAX / 12 ||
        vals > SIZE_MAX / 8)
        return C3D_ERR_TOO_LARGE;
    f->analog_samples = samples;
    if (pts) {
        f->points = c3d__malloc(&f->al, pts * 3 * sizeof(float));
        f->word4 = c3d__malloc(&f->al, pts * sizeof(float));
        if (!f->points || !f->word4) return C3D_ERR_NOMEM;
    }
    if (vals) {
        f->analog_raw = c3d__malloc(&f->al, vals * sizeof(float));
        if (!f->analog_raw) return C3D_ERR_NOMEM;
    }
    /* derived arrays asked for at open: written by the same pass */
    if (pts && (f->open_derived & C3D__POINT_DERIVED) && !point_derived_arrays(f, pts))
        return C3D_ERR_NOMEM;
    if (vals && (f->open_derived & C3D_DERIVED_ANALOG_PHYSICAL)) {
        f->analog_phys = c3d__malloc(&f->al, vals * sizeof(double));
        if (!f->analog_phys) return C3D_ERR_NOMEM;
    }
    return C3D_OK;
}

/* Frames the data section really holds, reporting a short section. */
static size_t available_frames(c3d_file *f)
{
    uint32_t declared = f->info.frames_declared;
    if (f->frame_bytes == 0) return declared;
    uint64_t have = f->file_size > f->data_offset ? f->file_size - f->data_offset : 0;
    uint64_t fit = have / f->frame_bytes;
    if (fit >= declared) return declared;
    c3d__diag(f, C3D_DIAG_TRUNCATED_DATA, f->data_offset + fit * f->frame_bytes,
              "data section holds %llu of %u frames; the rest is missing", (unsigned long long)fit,
              declared);
    return (size_t)fit;
}

/* ---- decoding, on one thread or several ------------------------------------ */

/* One thread's share: frames [first, first + count). */
typedef struct part {
    size_t first, count;
    uint8_t *scratch; /* c3d__decode_scratch_size bytes          */
    uint8_t *buf;     /* read buffer, NULL for memory sources    */
    bool *irregular;  /* per chunk, when exceptions are deferred */
    uint64_t bad_word4;
    c3d_status st;
    uint64_t fail_offset;
} part;

typedef struct job {
    c3d_file *f;
    const c3d_source *src;
    const c3d_codec *codec;
    size_t per_chunk;  /* frames per read */
    c3d_lock *io_lock; /* callbacks are never called from two threads at once */
    part *parts;
    size_t nparts;
} job;

static c3d_frames_dst rows_from(c3d_file *f, size_t frame)
{
    size_t k = frame * f->info.points,
           a = (size_t)f->info.analog_channels * f->info.samples_per_frame;
    c3d_frames_dst d = {0};
    if (f->points) {
        d.xyz = f->points + 3 * k;
        d.word4 = f->word4 + k;
    }
    if (f->residuals) { /* asked for at open, or the stored bytes explain them */
        d.residual = f->residuals + k;
        d.cameras = f->cameras + k;
    }
    if (f->analog_raw) d.analog_raw = f->analog_raw + frame * a;
    if (f->analog_phys) d.analog_phys = f->analog_phys + frame * a;
    return d;
}

static void run_part(void *ctx, size_t index)
{
    job *j = ctx;
    part *p = &j->parts[index];
    c3d_file *f = j->f;
    size_t fb = f->frame_bytes;
    for (size_t done = 0, chunk = 0; done < p->count; done += j->per_chunk, chunk++) {
        size_t n = p->count - done < j->per_chunk ? p->count - done : j->per_chunk;
        size_t frame = p->first + done;
        uint64_t off = f->data_offset + (uint64_t)frame * fb;
        const uint8_t *b;
        c3d__lock(j->io_lock);
        c3d_status st = c3d__source_read(j->src, off, n * fb, p->buf, &b);
        c3d__unlock(j->io_lock);
        if (st != C3D_OK) {
            p->st = st;
            p->fail_offset = off;
            return;
        }
        c3d_tally t = {0, false};
        c3d_frames_dst d = rows_from(f, frame);
        c3d__decode_frames(j->codec, b, n, fb, 0, &d, &t, p->scratch);
        p->bad_word4 += t.bad_word4;
        if (!t.irregular) continue;
        if (p->irregular) {
            p->irregular[chunk] = true; /* noted after the threads are joined */
        } else if ((st = note_exceptions(f, b, frame, n)) != C3D_OK) {
            p->st = st;
            p->fail_offset = off;
            return;
        }
    }
}

static void free_parts(c3d_file *f, part *parts, size_t n)
{
    for (size_t i = 0; parts && i < n; i++) {
        c3d__free(&f->al, parts[i].scratch);
        c3d__free(&f->al, parts[i].buf);
        c3d__free(&f->al, parts[i].irregular);
    }
    c3d__free(&f->al, parts);
}

/* Number of threads worth starting for this much data. */
static size_t thread_count(const c3d_source *src, size_t frames, size_t frame_bytes)
{
    size_t want = src->threads > 1 ? src->threads : 1;
    uint64_t bytes = (uint64_t)frames * frame_bytes;
    uint64_t most = bytes / MIN_THREAD_BYTES;
    if (most < 1) most = 1;
    if (want > most) want = (size_t)most;
    if (want > frames) want = frames ? frames : 1;
    return want;
}

/* Exceptions of the chunks the threads found irregular, in file order. */
static c3d_status note_deferred(job *j, c3d_error *err)
{
    c3d_file *f = j->f;
    size_t fb = f->frame_bytes;
    for (size_t i = 0; i < j->nparts; i++) {
        part *p = &j->parts[i];
        for (size_t done = 0, chunk = 0; done < p->count; done += j->per_chunk, chunk++) {
            if (!p->irregular[chunk]) continue;
            size_t n = p->count - done < j->per_chunk ? p->count - done : j->per_chunk;
            size_t frame = p->first + done;
            uint64_t off = f->data_offset + (uint64_t)frame * fb;
            const uint8_t *b;
            c3d_status st = c3d__source_read(j->src, off, n * fb, p->buf, &b);
            if (st != C3D_OK) return c3d__fail(err, st, "cannot read the data section", off, NULL);
            st = note_exceptions(f, b, frame, n);
            if (st != C3D_OK) return c3d__fail(err, st, NULL, off, NULL);
        }
    }
    return C3D_OK;
}

static c3d_status decode_all(c3d_file *f, const c3d_source *src, size_t frames, uint64_t *bad,
                             c3d_error *err)
{
    c3d_codec codec;
    c3d__codec_init(&codec, f);
    codec.want_irregular = true;
    size_t fb = f->frame_bytes;
    /* a path or io source decodes from a read buffer just filled (in the
     * cache); a memory source from the caller's bytes */
    codec.prefetch = src->mem != NULL;
    job j = {f, src, &codec, CHUNK_BYTES / fb ? CHUNK_BYTES / fb : 1, NULL, NULL, 0};
    j.nparts = thread_count(src, frames, fb);
    j.parts = c3d__calloc(&f->al, j.nparts, sizeof *j.parts);
    if (!j.parts) return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    c3d_status st = C3D_OK;
    size_t per_part = frames / j.nparts, extra = frames % j.nparts, at = 0;
    size_t chunk_frames = j.per_chunk < frames ? j.per_chunk : frames;
    for (size_t i = 0; i < j.nparts && st == C3D_OK; i++) {
        part *p = &j.parts[i];
        p->first = at;
        p->count = per_part + (i < extra ? 1 : 0);
        at += p->count;
        p->scratch = c3d__malloc(&f->al, c3d__decode_scratch_size(&codec));
        if (!p->scratch) st = C3D_ERR_NOMEM;
        if (st == C3D_OK && !src->mem && !(p->buf = c3d__malloc(&f->al, chunk_frames * fb)))
            st = C3D_ERR_NOMEM;
        if (st == C3D_OK && j.nparts > 1 &&
            !(p->irregular = c3d__calloc(&f->al, p->count / j.per_chunk + 1, sizeof(bool))))
            st = C3D_ERR_NOMEM;
    }
    if (st == C3D_OK && j.nparts > 1 && !src->mem && src->fd < 0 &&
        !(j.io_lock = c3d__lock_new(&f->al)))
        st = C3D_ERR_NOMEM;
    if (st != C3D_OK) {
        free_parts(f, j.parts, j.nparts);
        return c3d__fail(err, st, NULL, 0, NULL);
    }
    if (j.nparts > 1)
        c3d__run_tasks(j.nparts, run_part, &j);
    else
        run_part(&j, 0);
    c3d__lock_free(&f->al, j.io_lock);
    uint64_t bad_word4 = 0;
    for (size_t i = 0; i < j.nparts && st == C3D_OK; i++) {
        part *p = &j.parts[i];
        bad_word4 += p->bad_word4;
        if (p->st == C3D_ERR_NOMEM)
            st = c3d__fail(err, p->st, NULL, p->fail_offset, NULL);
        else if (p->st != C3D_OK)
            st = c3d__fail(err, p->st, "cannot read the data section", p->fail_offset, NULL);
    }
    if (st == C3D_OK && j.nparts > 1) st = note_deferred(&j, err);
    free_parts(f, j.parts, j.nparts);
    *bad = bad_word4;
    return st;
}

/* Fourth words holding an int16 word in a float's first half (a writer's
 * quirk): their residuals and cameras come from the stored bytes, so the
 * frames are decoded again with those arrays, made now. */
static c3d_status decode_with_stored_words(c3d_file *f, const c3d_source *src, size_t frames,
                                           c3d_error *err)
{
    if (!point_derived_arrays(f, frames * f->info.points))
        return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    c3d__vec_free(&f->al, &f->exceptions);
    f->nonfinite_points = 0;
    uint64_t bad;
    return decode_all(f, src, frames, &bad, err); /* (c3d__read_data marks them made) */
}

/* The diagnostics of the data values, from a full open or a scan. */
static void report_values(c3d_file *f, uint64_t bad_word4)
{
    if (bad_word4)
        c3d__diag(f, C3D_DIAG_DATA_VALUE, f->data_offset,
                  "%llu float fourth point words hold an int16 word instead of a number; read as "
                  "that word",
                  (unsigned long long)bad_word4);
    if (f->nonfinite_points)
        c3d__diag(f, C3D_DIAG_DATA_VALUE, f->data_offset,
                  "%llu point record%s stored valid with NaN or infinite coordinates; read as "
                  "invalid, stored words kept",
                  (unsigned long long)f->nonfinite_points, f->nonfinite_points == 1 ? "" : "s");
}

/* Records of n frames at b (decoded into xyz and word4, frame-relative)
 * stored valid and read invalid: not finite. */
static uint64_t count_nonfinite(const c3d_file *f, const uint8_t *b, size_t n, const float *xyz,
                                const float *word4)
{
    size_t word = f->info.storage == C3D_STORAGE_FLOAT ? 4 : 2, np = f->info.points;
    uint64_t count = 0;
    for (size_t fr = 0; fr < n; fr++, b += f->frame_bytes)
        for (size_t p = 0; p < np; p++) {
            size_t k = fr * np + p;
            if (isnan(xyz[3 * k]) && stored_valid(f, b + p * 4 * word, word4[k])) count++;
        }
    return count;
}

typedef struct scan_buffers {
    uint8_t *read, *scratch;
    float *xyz, *word4;
} scan_buffers;

static void scan_free(c3d_file *f, scan_buffers *sb)
{
    c3d__free(&f->al, sb->read);
    c3d__free(&f->al, sb->scratch);
    c3d__free(&f->al, sb->xyz);
    c3d__free(&f->al, sb->word4);
}

/* IEEE float records (Intel, MIPS) of n frames at b, checked without
 * decoding them: fourth words out of range (*bad) and records that say
 * valid with a coordinate not finite (*nonfinite), as decode.c reads them.
 * The exponent bits of all four words are looked at as stored: a float
 * is infinite or NaN when its 8 exponent bits are all set, in either byte
 * order (only the mask's place differs). */
static inline uint32_t word_at(const uint8_t *p, bool be)
{
    return be ? c3d__be32(p) : c3d__le32(p);
}

/* 1 when record r's x, y or z is infinite or NaN (all 8 exponent bits set) */
static inline uint32_t xyz_nonfinite(const uint8_t *r, bool be)
{
    const uint32_t e = 0x7F800000u;
    uint32_t x = (word_at(r, be) & e) == e, y = (word_at(r + 4, be) & e) == e,
             z = (word_at(r + 8, be) & e) == e;
    return x | y | z;
}

static inline void check_records(const c3d_file *f, const uint8_t *b, size_t n, bool be,
                                 uint64_t *bad, uint64_t *nonfinite)
{
    size_t np = f->info.points;
    uint64_t out_of_range = 0;
    for (size_t fr = 0; fr < n; fr++, b += f->frame_bytes) {
        uint32_t any_nonfinite = 0;
        for (size_t p = 0; p < np; p++) {
            const uint8_t *r = b + 16 * p;
            float q = c3d__bits_to_float(word_at(r + 12, be));
            out_of_range += !(q >= -32768.0f && q < 65536.0f);
            any_nonfinite |= xyz_nonfinite(r, be);
        }
        if (!any_nonfinite) continue;
        for (size_t p = 0; p < np; p++) { /* rare: which of them say valid */
            const uint8_t *r = b + 16 * p;
            if (xyz_nonfinite(r, be) && stored_valid(f, r, c3d__bits_to_float(word_at(r + 12, be))))
                ++*nonfinite;
        }
    }
    *bad += out_of_range;
}

static void check_ieee_points(const c3d_file *f, const uint8_t *b, size_t n, uint64_t *bad,
                              uint64_t *nonfinite)
{
    if (f->processor == C3D_PROC_MIPS)
        check_records(f, b, n, true, bad, nonfinite);
    else
        check_records(f, b, n, false, bad, nonfinite);
}

/* Whether decoding can find anything to report: IEEE floats are checked
 * by check_ieee_points; integer words times a POINT:SCALE that keeps
 * 32767 finite cannot give a non-finite coordinate, nor a fourth word out
 * of range. */
static bool scan_needs_decoding(const c3d_file *f)
{
    if (f->info.storage == C3D_STORAGE_FLOAT) return f->processor == C3D_PROC_DEC;
    return !(fabs(f->info.point_scale) * 32768.0 < 3.0e38);
}

/* C3D_OPEN_SCAN_DATA: the frames read a chunk at a time into a buffer
 * reused, for the diagnostics of the values (only points give any). */
static c3d_status scan_data(c3d_file *f, const c3d_source *src, size_t frames, c3d_error *err)
{
    size_t fb = f->frame_bytes, np = f->info.points;
    if (!frames || !fb || !np) return C3D_OK;
    bool ieee = f->info.storage == C3D_STORAGE_FLOAT && f->processor != C3D_PROC_DEC;
    if (!ieee && !scan_needs_decoding(f)) return C3D_OK;
    c3d_codec codec;
    c3d__codec_init(&codec, f);
    codec.want_irregular = true;
    size_t per = CHUNK_BYTES / fb ? CHUNK_BYTES / fb : 1;
    if (per > frames) per = frames;
    scan_buffers sb = {NULL, NULL, NULL, NULL};
    /* per x np x 12 cannot overflow: it is at most 1.5 x per x fb (8 bytes
     * or more a point), a chunk in memory or one frame of the file */
    if (!ieee) {
        sb.scratch = c3d__malloc(&f->al, c3d__decode_scratch_size(&codec));
        sb.xyz = c3d__malloc(&f->al, per * np * 3 * sizeof(float));
        sb.word4 = c3d__malloc(&f->al, per * np * sizeof(float));
    }
    if (!src->mem) sb.read = c3d__malloc(&f->al, per * fb);
    if ((!ieee && (!sb.scratch || !sb.xyz || !sb.word4)) || (!src->mem && !sb.read)) {
        scan_free(f, &sb);
        return c3d__fail(err, C3D_ERR_NOMEM, NULL, 0, NULL);
    }
    uint64_t bad_word4 = 0;
    c3d_status st = C3D_OK;
    for (size_t done = 0; done < frames && st == C3D_OK; done += per) {
        size_t n = frames - done < per ? frames - done : per;
        uint64_t off = f->data_offset + (uint64_t)done * fb;
        const uint8_t *b;
        st = c3d__source_read(src, off, n * fb, sb.read, &b);
        if (st != C3D_OK) {
            st = c3d__fail(err, st, "cannot read the data section", off, NULL);
            break;
        }
        if (ieee) {
            check_ieee_points(f, b, n, &bad_word4, &f->nonfinite_points);
            continue;
        }
        c3d_frames_dst d = {0};
        d.xyz = sb.xyz;
        d.word4 = sb.word4;
        c3d_tally t = {0, false};
        c3d__decode_frames(&codec, b, n, fb, 0, &d, &t, sb.scratch);
        bad_word4 += t.bad_word4;
        if (t.irregular) f->nonfinite_points += count_nonfinite(f, b, n, sb.xyz, sb.word4);
    }
    scan_free(f, &sb);
    if (st == C3D_OK) report_values(f, bad_word4);
    return st;
}

c3d_status c3d__read_data(c3d_file *f, c3d_source *src, c3d_error *err)
{
    size_t frames = available_frames(f);
    f->info.frames = (uint32_t)frames;
    f->info.last_frame = frames ? f->info.first_frame + f->info.frames - 1
                                : (f->info.first_frame ? f->info.first_frame - 1 : 0);
    f->analog_samples = (uint64_t)frames * f->info.samples_per_frame;
    if (f->flags & C3D_OPEN_PARAMS_ONLY)
        return f->flags & C3D_OPEN_SCAN_DATA ? scan_data(f, src, frames, err) : C3D_OK;
    c3d_status st = allocate(f, frames);
    if (st != C3D_OK) return c3d__fail(err, st, NULL, f->data_offset, NULL);
    uint64_t bad_word4 = 0;
    if (frames && f->frame_bytes && (st = decode_all(f, src, frames, &bad_word4, err)) != C3D_OK)
        return st;
    if (bad_word4 && f->points && (st = decode_with_stored_words(f, src, frames, err)) != C3D_OK)
        return st;
    if (f->residuals) c3d__set_derived(f, C3D__POINT_DERIVED, true);
    if (f->analog_phys) c3d__set_derived(f, C3D_DERIVED_ANALOG_PHYSICAL, true);
    report_values(f, bad_word4);
    return C3D_OK;
}

/* ---- public accessors ------------------------------------------------------ */

const float *c3d_points(const c3d_file *f)
{
    return f ? f->points : NULL;
}
const float *c3d_point_word4(const c3d_file *f)
{
    return f ? f->word4 : NULL;
}
uint64_t c3d_analog_samples(const c3d_file *f)
{
    return f ? f->analog_samples : 0;
}
const float *c3d_analog_raw(const c3d_file *f)
{
    return f ? f->analog_raw : NULL;
}

static bool valid_selection(const uint32_t *idx, size_t n, uint32_t limit)
{
    for (size_t i = 0; i < n; i++)
        if (idx[i] >= limit) return false;
    return true;
}

c3d_status c3d_copy_points(const c3d_file *f, uint32_t first, uint32_t nframes,
                           const uint32_t *points, size_t npoints, float *out_xyz,
                           float *out_residual)
{
    if (!f) return C3D_ERR_INVALID_ARG;
    uint32_t p = f->info.points;
    if (!points) npoints = p;
    if (first > f->info.frames || nframes > f->info.frames - first) return C3D_ERR_RANGE;
    if (points && !valid_selection(points, npoints, p)) return C3D_ERR_RANGE;
    if (nframes && npoints && !f->points) return C3D_ERR_NO_DATA;
    if (out_residual && nframes && npoints && c3d__derive(f, C3D_DERIVED_RESIDUALS) != C3D_OK)
        return C3D_ERR_NOMEM;
    for (uint32_t fr = 0; fr < nframes; fr++) {
        for (size_t i = 0; i < npoints; i++) {
            size_t src = (size_t)(first + fr) * p + (points ? points[i] : i);
            size_t dst = (size_t)fr * npoints + i;
            if (out_xyz) memcpy(out_xyz + 3 * dst, f->points + 3 * src, 3 * sizeof(float));
            if (out_residual) out_residual[dst] = f->residuals[src];
        }
    }
    return C3D_OK;
}

/* The arguments every analog copy-out takes: *nch becomes the channel
 * count of the selection (all channels when ch is NULL). */
static c3d_status check_analog_copy(const c3d_file *f, uint64_t first, uint64_t n,
                                    const uint32_t *ch, size_t *nch, const void *out)
{
    if (!f || (!out && n)) return C3D_ERR_INVALID_ARG;
    if (!ch) *nch = f->info.analog_channels;
    if (first > f->analog_samples || n > f->analog_samples - first) return C3D_ERR_RANGE;
    if (ch && !valid_selection(ch, *nch, f->info.analog_channels)) return C3D_ERR_RANGE;
    if (n && f->info.analog_channels && !f->analog_raw) return C3D_ERR_NO_DATA;
    return C3D_OK;
}

c3d_status c3d_copy_analog_physical(const c3d_file *f, uint64_t first, uint64_t n,
                                    const uint32_t *ch, size_t nch, double *out)
{
    c3d_status st = check_analog_copy(f, first, n, ch, &nch, out);
    if (st != C3D_OK) return st;
    for (uint64_t s = 0; s < n; s++)
        for (size_t i = 0; i < nch; i++)
            out[s * nch + i] = c3d__physical_at(f, first + s, ch ? ch[i] : i);
    return C3D_OK;
}

/* Physical values as float: the stored doubles rounded once. */
c3d_status c3d_copy_analog_physical_f32(const c3d_file *f, uint64_t first, uint64_t n,
                                        const uint32_t *ch, size_t nch, float *out)
{
    c3d_status st = check_analog_copy(f, first, n, ch, &nch, out);
    if (st != C3D_OK) return st;
    for (uint64_t s = 0; s < n; s++)
        for (size_t i = 0; i < nch; i++)
            out[s * nch + i] = (float)c3d__physical_at(f, first + s, ch ? ch[i] : i);
    return C3D_OK;
}

c3d_status c3d_copy_analog_raw(const c3d_file *f, uint64_t first, uint64_t n, const uint32_t *ch,
                               size_t nch, float *out)
{
    c3d_status st = check_analog_copy(f, first, n, ch, &nch, out);
    if (st != C3D_OK) return st;
    size_t a = f->info.analog_channels;
    for (uint64_t s = 0; s < n; s++)
        for (size_t i = 0; i < nch; i++)
            out[s * nch + i] = f->analog_raw[(first + s) * a + (ch ? ch[i] : i)];
    return C3D_OK;
}
