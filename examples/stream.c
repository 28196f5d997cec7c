/* stream.c: any range of frames and any subset of points and channels read
 * on request with constant memory; the values equal a full open's.
 * Usage: stream FILE (the example file of mkexample). */
#include <c3d.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "stream: FAILED: %s\n", what);
        exit(1);
    }
}

/* Bits equal, NaN included. */
static int same_floats(const float *a, const float *b, size_t n)
{
    return memcmp(a, b, n * sizeof *a) == 0;
}

/* c3d_io over a buffer in memory. */
typedef struct buffer_reader {
    const unsigned char *data;
    size_t size, pos;
} buffer_reader;

static int64_t buffer_read(void *ctx, void *buf, size_t n)
{
    buffer_reader *r = ctx;
    size_t left = r->size - r->pos, k = n < left ? n : left;
    memcpy(buf, r->data + r->pos, k);
    r->pos += k;
    return (int64_t)k;
}

static int buffer_seek(void *ctx, uint64_t offset)
{
    buffer_reader *r = ctx;
    if (offset > r->size) return -1;
    r->pos = (size_t)offset;
    return 0;
}

static int64_t buffer_size(void *ctx)
{
    return (int64_t)((buffer_reader *)ctx)->size;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: stream FILE\n");
        return 2;
    }
    c3d_stream *s;
    c3d_error err;
    if (c3d_stream_open_path(&s, argv[1], NULL, &err) != C3D_OK) {
        fprintf(stderr, "%s: %s\n", argv[1], err.message);
        return 1;
    }
    c3d_info info;
    c3d_stream_info(s, &info);
    const c3d_file *params = c3d_stream_file(s); /* labels, parameters, events */
    uint32_t lasi = (uint32_t)c3d_point_index(params, "LASI");
    uint32_t emg = (uint32_t)c3d_analog_index(params, "EMG1");
    require(c3d_points(params) == NULL && c3d_event_count(params) == 3, "parameters only");

    /* Frame by frame: LASI and EMG1 (samples_per_frame values a frame). */
    c3d_file *full;
    require(c3d_open_path(&full, argv[1], NULL, &err) == C3D_OK, "full open");
    size_t np = info.points, nc = info.analog_channels, spf = info.samples_per_frame;
    for (uint32_t i = 0; i < info.frames; i++) {
        float xyz[3], residual;
        double emg_v[16];
        require(spf <= 16, "samples per frame");
        require(c3d_stream_read(
                    s, i, 1, &lasi, 1, &emg, 1,
                    &(c3d_stream_out){.xyz = xyz, .residual = &residual, .analog_phys = emg_v}) ==
                    C3D_OK,
                "read");
        printf("frame %u: LASI x %.1f, EMG1 %.4f V\n", info.first_frame + i, xyz[0], emg_v[0]);
        require(fabs(xyz[0] - (100.0 + i)) < 1e-3, "LASI x = 100 + frame index"); /* EXAMPLE.md */
        require(same_floats(xyz, c3d_points(full) + (i * np + lasi) * 3, 3) &&
                    residual == c3d_residuals(full)[i * np + lasi],
                "points equal the full open's");
        for (size_t k = 0; k < spf; k++)
            require(emg_v[k] == c3d_analog_physical(full)[(i * spf + k) * nc + emg], "analog");
    }
    /* Frames 3..6, every point (NULL), raw analog and cameras only. */
    uint8_t cameras[4 * 3];
    float raw[4 * 4 * 2];
    require(np * 4 <= sizeof cameras && spf * nc * 4 <= sizeof raw / sizeof *raw, "sizes");
    c3d_stream_out out = {0};
    out.cameras = cameras;
    out.analog_raw = raw;
    require(c3d_stream_read(s, 3, 4, NULL, 0, NULL, 0, &out) == C3D_OK, "read frames");
    require(memcmp(cameras, c3d_cameras(full) + 3 * np, 4 * np) == 0 &&
                same_floats(raw, c3d_analog_raw(full) + 3 * spf * nc, 4 * spf * nc),
            "cameras, raw");
    require(c3d_stream_read(s, info.frames, 1, NULL, 0, NULL, 0, &out) == C3D_ERR_RANGE,
            "beyond the last frame");
    c3d_stream_close(s);

    /* From memory (the buffer must outlive the stream) and through callbacks. */
    void *bytes;
    size_t size;
    require(c3d_save_memory(full, NULL, &bytes, &size, &err) == C3D_OK, "bytes");
    float last[3];
    require(c3d_stream_open_memory(&s, bytes, size, NULL, &err) == C3D_OK &&
                c3d_stream_read(s, 9, 1, &lasi, 1, NULL, 0, &(c3d_stream_out){.xyz = last}) ==
                    C3D_OK &&
                same_floats(last, c3d_points(full) + (9 * np + lasi) * 3, 3),
            "memory stream");
    c3d_stream_close(s);
    buffer_reader reader = {bytes, size, 0};
    c3d_io io = {buffer_read, buffer_seek, buffer_size, &reader};
    require(c3d_stream_open_io(&s, &io, NULL, &err) == C3D_OK &&
                c3d_stream_read(s, 9, 1, &lasi, 1, NULL, 0, &(c3d_stream_out){.xyz = last}) ==
                    C3D_OK &&
                same_floats(last, c3d_points(full) + (9 * np + lasi) * 3, 3),
            "io stream");
    c3d_stream_close(s);
    c3d_free(bytes);
    c3d_close(full);
    puts("stream: ok");
    return 0;
}
